/* world_gen_spec.c: the names of generated worlds and their ranges
 * (world_gen_spec.h), apart from the generator. */
#include "host/simulator/world_gen_spec.h"

#include "host/simulator/gen_util.h"

#include <string.h>

int world_gen_parse_name(const char *name, uint32_t *seed)
{
    size_t np = sizeof WORLD_GEN_PREFIX - 1;
    if (name == NULL || strncmp(name, WORLD_GEN_PREFIX, np) != 0) {
        return 0;
    }
    const char *d = name + np;
    uint32_t v;
    /* no leading zeros: one world, one name */
    if ((d[0] == '0' && d[1] != '\0') || gen_parse_seed(d, d + strlen(d), &v) != 0) {
        return 0;
    }
    if (seed != NULL) {
        *seed = v;
    }
    return 1;
}

int world_gen_parse_range(const char *spec, uint32_t *first, uint32_t *last)
{
    if (spec == NULL || strncmp(spec, "gen:", 4) != 0) {
        return 0;
    }
    const char *r = spec + 4, *dash = strchr(r, '-'), *end = r + strlen(r);
    uint32_t a = 1, b = 0;
    int ok = dash == NULL ? gen_parse_seed(r, end, &b) == 0 && b >= 1
                          : gen_parse_seed(r, dash, &a) == 0 && gen_parse_seed(dash + 1, end, &b) == 0 &&
                                a <= b;
    if (!ok) {
        return -1;
    }
    *first = a;
    *last = b;
    return 1;
}
