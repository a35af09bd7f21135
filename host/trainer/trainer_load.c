/* trainer_load.c: worlds and rules from the command line's words. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "host/trainer/trainer.h"

extern const char fgctl_hand_fcl[];
extern const unsigned long fgctl_hand_fcl_len;

/* The rules of the file f (read into it by the caller), which becomes the
 * caller's: both loaders end here. */
static int adopt(rb_file_t *f, int read_rc, const char *name, ctl_rules_t *rules, rb_file_t **file,
                 char *err, size_t errlen)
{
    if (read_rc != 0 || ctl_rules_from_file(f, name, rules, err, errlen) != 0) {
        free(f);
        return -1;
    }
    *file = f;
    return 0;
}

int trainer_load_hand_rules(ctl_rules_t *rules, rb_file_t **file, char *err, size_t errlen)
{
    const char *name = "built-in rules/expert-hand.fcl";
    *file = NULL;
    rb_file_t *f = calloc(1, sizeof *f);
    if (f == NULL) {
        snprintf(err, errlen, "out of memory");
        return -1;
    }
    return adopt(f, rb_read_fcl_text(name, fgctl_hand_fcl, fgctl_hand_fcl_len, f, err, errlen), name,
                 rules, file, err, errlen);
}

int trainer_load_rules(const char *path, ctl_rules_t *rules, rb_file_t **file, char *err,
                       size_t errlen)
{
    *file = NULL;
    if (path == NULL) {
        *rules = ctl_rules_default();
        return 0;
    }
    rb_file_t *f = calloc(1, sizeof *f);
    if (f == NULL) {
        snprintf(err, errlen, "out of memory");
        return -1;
    }
    return adopt(f, rb_read_fcl_file(path, f, err, errlen), path, rules, file, err, errlen);
}
