/* learn_suite.c: the suite's train split as a stream of training worlds
 * (learn_suite.h). */
#include <stdio.h>
#include <string.h>

#include "host/trainer/learn_suite.h"

int learn_suite_parse(const char *spec, int *fam, int *n)
{
    size_t pl = strlen(LEARN_SUITE_PREFIX);
    if (strncmp(spec, LEARN_SUITE_PREFIX, pl) != 0) {
        return 0;
    }
    *n = 0;
    const char *p = spec + pl;
    while (*p != '\0') {
        const char *end = strchr(p, ',');
        size_t len = end != NULL ? (size_t)(end - p) : strlen(p);
        char name[SUITE_NAME_MAX];
        if (len == 0 || len >= sizeof name || *n == LEARN_SUITE_MAX_FAMILIES) {
            return -1;
        }
        memcpy(name, p, len);
        name[len] = '\0';
        int f = suite_family_find(name);
        for (int i = 0; i < *n; i++) {
            f = fam[i] == f ? -1 : f;
        }
        if (f < 0) {
            return -1;
        }
        fam[(*n)++] = f;
        p += len + (end != NULL ? 1u : 0u);
        if (end != NULL && *p == '\0') {
            return -1; /* a trailing comma */
        }
    }
    return *n > 0 ? 1 : -1;
}

int learn_suite_spec(nav_base_t base, const suite_def *s, int self_play, char *out, size_t len,
                     char *err, size_t errlen)
{
    static const char *const bg[] = {"doors", "posts", "clutter", "clutter-lm", "traps",
                                     "head-on", "junction", "swap", "overtake", NULL};
    static const char *const wall[] = {"walls", "corridors", "doors", "traps",
                                       "head-on", "junction", "swap", "overtake", NULL};
    const char *const *want = base == NAV_BG ? bg : wall;
    size_t at = (size_t)snprintf(out, len, "%s", LEARN_SUITE_PREFIX);
    int n = 0;
    for (int k = 0; want[k] != NULL && (self_play || k < (base == NAV_BG ? 5 : 4)); k++) {
        int f = suite_family_find(want[k]);
        for (int i = 0; i < s->n && f >= 0; i++) {
            if (s->family[i] == f && at < len) {
                at += (size_t)snprintf(out + at, len - at, "%s%s", n > 0 ? "," : "", want[k]);
                n++;
            }
        }
    }
    if (n == 0 || at >= len) {
        snprintf(err, errlen, "suite %s: %s", s->name,
                 n == 0 ? "none of the families that exercise this base" : "too many families");
        return -1;
    }
    return 0;
}
