/* suite.c: the benchmark suite's families, names and splits (suite.h). */
#include "host/simulator/suite.h"

#include <stdio.h>
#include <string.h>

#include "host/simulator/suite_fam.h"

typedef struct {
    const char *name;
    const char *summary;
    int (*build)(world_t *w, gen_rng *g);
} family_t;

static const family_t families[] = {
    {"doors", "2-3 rooms in a row joined by doors of 0.8-1.3 m, a desk or two", suite_fam_doors},
    {"posts", "rows and fields of thin posts, radius 5 mm-10 cm, gaps from 0.8 m", suite_fam_posts},
    {"walls", "1-3 line walls with free ends across the way", suite_fam_walls},
    {"corridors", "a corridor 1.2-2.5 m wide that turns once or twice", suite_fam_corridors},
    {"traps", "a U-shaped trap or an alcove, 0.5-3 m deep, facing the start", suite_fam_traps},
    {"clutter", "irregular clutter: posts, boxes, turned polygons (Pioneer)", suite_fam_clutter},
    {"clutter-lm", "irregular clutter with wider gaps (Labmate)", suite_fam_clutter_lm},
    {"head-on", "two robots head-on in a corridor 1.6-3 m wide", suite_fam_head_on},
    {"junction", "2-4 robots crossing a junction of corridors 2-3 m wide", suite_fam_junction},
    {"swap", "4-8 robots on a circle in a room, each to the opposite side", suite_fam_swap},
    {"overtake", "a robot passing another that stops mid-corridor", suite_fam_overtake},
};
#define N_FAMILIES ((int)(sizeof families / sizeof families[0]))

int suite_n_families(void)
{
    return N_FAMILIES;
}

const char *suite_family_name(int family)
{
    return family >= 0 && family < N_FAMILIES ? families[family].name : NULL;
}

const char *suite_family_summary(int family)
{
    return family >= 0 && family < N_FAMILIES ? families[family].summary : NULL;
}

int suite_family_find(const char *name)
{
    for (int i = 0; name != NULL && i < N_FAMILIES; i++) {
        if (strcmp(families[i].name, name) == 0) {
            return i;
        }
    }
    return -1;
}

/* FNV-1a of the family's name: a family's worlds do not depend on where
 * it stands in the table. */
static uint64_t name_hash(const char *s)
{
    uint64_t h = 0xcbf29ce484222325ull;
    for (; *s; s++) {
        h = (h ^ (uint8_t)*s) * 0x100000001b3ull;
    }
    return h;
}

static int fail(world_t *w, char *err, size_t n, const char *name, const char *what)
{
    world_free(w);
    if (err != NULL && n > 0) {
        snprintf(err, n, "%s:0: %s", name, what);
    }
    return -1;
}

int suite_world(world_t *w, int family, uint32_t seed, char *err, size_t err_len)
{
    world_init(w);
    if (family < 0 || family >= N_FAMILIES) {
        return fail(w, err, err_len, "suite", "no such family; expected one of ./sim --list-worlds");
    }
    const family_t *f = &families[family];
    char name[WORLD_NAME_MAX];
    snprintf(name, sizeof name, "%s-%lu", f->name, (unsigned long)seed);
    gen_rng g = {name_hash(f->name) ^ ((uint64_t)seed * 0xd1342543de82ef95ull)};
    int quarter = gen_int(&g, 0, 3), mirror = gen_int(&g, 0, 1);
    if (f->build(w, &g) != 0) {
        return fail(w, err, err_len, name, "out of memory building the world");
    }
    w->width = gen_mm(w->width);
    w->height = gen_mm(w->height);
    gen_turn(w, quarter, mirror);
    snprintf(w->name, sizeof w->name, "%s", name);
    char why[WORLD_ERR_MAX];
    if (world_validate(w, name, why, sizeof why) != 0) {
        return fail(w, err, err_len, name, why);
    }
    return 0;
}

int suite_parse_world_name(const char *name, int *family, uint32_t *seed)
{
    const char *dash = name != NULL ? strrchr(name, '-') : NULL;
    if (dash == NULL || (size_t)(dash - name) >= WORLD_NAME_MAX) {
        return 0;
    }
    char fam[WORLD_NAME_MAX];
    memcpy(fam, name, (size_t)(dash - name));
    fam[dash - name] = '\0';
    int f = suite_family_find(fam);
    uint32_t s;
    const char *d = dash + 1;
    /* seeds from 1, no leading zeros: one world, one name */
    if (f < 0 || d[0] == '0' || gen_parse_seed(d, d + strlen(d), &s) != 0) {
        return 0;
    }
    if (family != NULL) {
        *family = f;
    }
    if (seed != NULL) {
        *seed = s;
    }
    return 1;
}

uint32_t suite_seed(suite_split split, uint32_t k)
{
    return (uint32_t)split * SUITE_SPLIT_SPAN + k + 1u;
}

int suite_split_of(uint32_t seed)
{
    if (seed == 0 || seed % SUITE_SPLIT_SPAN == 0 || seed / SUITE_SPLIT_SPAN >= SUITE_N_SPLITS) {
        return -1;
    }
    return (int)(seed / SUITE_SPLIT_SPAN);
}

static const char *const split_names[SUITE_N_SPLITS] = {"train", "validation", "test"};

const char *suite_split_name(suite_split split)
{
    return (unsigned)split < SUITE_N_SPLITS ? split_names[split] : "?";
}

int suite_split_parse(const char *name)
{
    for (int i = 0; name != NULL && i < SUITE_N_SPLITS; i++) {
        if (strcmp(name, split_names[i]) == 0) {
            return i;
        }
    }
    return name != NULL && strcmp(name, "val") == 0 ? SUITE_VALIDATION : -1;
}
