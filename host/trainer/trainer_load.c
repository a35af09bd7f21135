/* trainer_load.c: worlds and rules from the command line's words. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "host/trainer/trainer.h"

extern const char fgctl_hand_fcl[];
extern const unsigned long fgctl_hand_fcl_len;

int trainer_load_hand_rules(ctl_rules_t *rules, rb_file_t **file, char *err, size_t errlen)
{
    const char *name = "built-in rules/expert-hand.fcl";
    *file = calloc(1, sizeof **file);
    if (*file == NULL) {
        snprintf(err, errlen, "out of memory");
        return -1;
    }
    if (rb_read_fcl_text(name, fgctl_hand_fcl, fgctl_hand_fcl_len, *file, err, errlen) != 0 ||
        ctl_rules_from_file(*file, name, rules, err, errlen) != 0) {
        free(*file);
        *file = NULL;
        return -1;
    }
    return 0;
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
    if (rb_read_fcl_file(path, f, err, errlen) != 0 ||
        ctl_rules_from_file(f, path, rules, err, errlen) != 0) {
        free(f);
        return -1;
    }
    *file = f;
    return 0;
}
