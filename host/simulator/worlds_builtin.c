/*
 * worlds_builtin.c: the worlds compiled into the programs, as world text
 * parsed by the same parser as files (./sim --write-world NAME writes one
 * out). Passages are at least 0.8 m wide, for a Pioneer 2DX (0.38 m wide).
 *
 * Training worlds (the paper's Fig. 2): train-bg, open ground with
 * scattered obstacles, for goal seeking (train-bg2: posts and a barrier
 * across the straight way, so that avoidance must be learned); train-bl / train-br, a block with
 * corners and a recess that the robot must keep on its left / right;
 * train-bl2 / train-br2, a room with bays followed from inside, for the
 * concave corners that the block lacks.
 * Validation worlds (val-doors, val-posts, val-trap, val-bend): what the
 * test worlds ask for, doors, posts, a trap and a bent corridor, in other
 * places and sizes; the trainer's `--check val` chooses among the rules it
 * learns by them, so that the test worlds stay unseen.
 * Test worlds: open, cluttered, narrow, corridor, u-trap, crossing (Fig. 4:
 * four robots through a crossroads), head-on.
 */
#include <string.h>

#include "host/simulator/world.h"
#include "host/simulator/suite.h"
#include "host/simulator/world_gen.h"

typedef struct {
    const char *name;
    const char *summary;
    const char *text;
} builtin_t;

static const builtin_t builtins[] = {
    {"train-bg", "training BG: 10 x 10 m open ground, scattered obstacles",
     "world train-bg\n"
     "bounds 10 10\n"
     "circle 3 2.5 0.3\n"
     "box 5 3.8 1 0.6 30\n"
     "circle 7.2 2.6 0.4\n"
     "box 2.4 6 0.8 0.8\n"
     "polygon 4.2 5.6 5.2 5.3 5.5 6.1 4.6 6.5\n"
     "circle 4.5 8 0.35\n"
     "box 7.4 6.6 1.2 0.5 -20\n"
     "circle 8.6 4.6 0.25\n"
     "robot r1 pioneer2dx 1 1 45 goal 9 9\n"},
    {"train-bg2", "training BG: 10 x 10 m, posts and a 2.2 m barrier across the way",
     "world train-bg2\n"
     "bounds 10 10\n"
     "# posts on and near the straight line from the start to the goal\n"
     "circle 2.5 2.2 0.15\n"
     "circle 3.3 3.5 0.15\n"
     "circle 2 3.6 0.2\n"
     "circle 4 2.4 0.2\n"
     "# a barrier across the line, 2.2 m wide\n"
     "box 5 5 2.2 0.3 -45\n"
     "# boxes and posts off the line\n"
     "box 2.4 6.6 0.8 0.8\n"
     "box 6.8 3 1 0.6 20\n"
     "circle 7.2 7.2 0.15\n"
     "circle 6.3 8.2 0.2\n"
     "circle 8.2 6.3 0.2\n"
     "box 4.4 8.2 0.6 0.6 30\n"
     "circle 8.6 4.4 0.25\n"
     "robot r1 pioneer2dx 1 1 45 goal 9 9\n"},
    {"train-bl", "training BL: a block with corners and a recess on the robot's left",
     "world train-bl\n"
     "bounds 11 8.5\n"
     "# the block, travelled round counter-clockwise: its corners are on the left\n"
     "polygon 2 2 5.5 2 5.5 2.8 7 2.8 7 2 9 2 9 6.5 2 6.5\n"
     "box 5 6.9 1 0.8\n"
     "# the west corridor is closed: the way round is east, north, west\n"
     "wall 0 4 2 4\n"
     "robot r1 pioneer2dx 1.2 1 0 goal 3 7.5\n"},
    {"train-br", "training BR: the mirror image, the block on the robot's right",
     "world train-br\n"
     "bounds 11 8.5\n"
     "polygon 2 6.5 5.5 6.5 5.5 5.7 7 5.7 7 6.5 9 6.5 9 2 2 2\n"
     "box 5 1.6 1 0.8\n"
     "wall 0 4.5 2 4.5\n"
     "robot r1 pioneer2dx 1.2 7.5 0 goal 3 1\n"},
    {"train-bl2", "training BL: a room's walls on the robot's left, with three bays",
     "world train-bl2\n"
     "bounds 10 8\n"
     "# the room is followed from inside: concave corners at its corners and\n"
     "# beside the bays, convex ones at the bays' ends (the switch from BG in\n"
     "# a trap or at a wall meets the concave ones)\n"
     "box 5 7 2 2\n"
     "box 8.9 3 2.2 0.8\n"
     "box 0.6 5 1.2 0.8\n"
     "robot r1 pioneer2dx 6 0.9 180 goal 1 7\n"},
    {"train-br2", "training BR: the same room, its walls on the robot's right",
     "world train-br2\n"
     "bounds 10 8\n"
     "box 5 7 2 2\n"
     "box 8.9 3 2.2 0.8\n"
     "box 0.6 5 1.2 0.8\n"
     "robot r1 pioneer2dx 4 0.9 0 goal 9 7\n"},
    {"val-doors", "validation: a wall across the way with a 1 m door off the straight line",
     "world val-doors\n"
     "bounds 11 7\n"
     "box 5.5 1.75 0.15 3.5\n"
     "box 5.5 5.75 0.15 2.5\n"
     "# a post before the door\n"
     "circle 3.5 3.8 0.2\n"
     "robot r1 pioneer2dx 1 2 0 goal 10 5\n"},
    {"val-posts", "validation: 9 x 9 m, posts 1.1-1.2 m apart across the way",
     "world val-posts\n"
     "bounds 9 9\n"
     "circle 2 2.5 0.15\n"
     "circle 3.1 2 0.15\n"
     "circle 2.6 3.6 0.2\n"
     "circle 3.7 3.1 0.15\n"
     "circle 4.8 2.6 0.2\n"
     "circle 3.2 4.7 0.15\n"
     "circle 4.3 4.2 0.2\n"
     "circle 5.4 3.7 0.15\n"
     "circle 3.8 5.8 0.2\n"
     "circle 4.9 5.3 0.15\n"
     "circle 6 4.8 0.2\n"
     "circle 5.5 6.4 0.15\n"
     "circle 6.6 5.9 0.2\n"
     "circle 6.1 7.1 0.15\n"
     "circle 7.2 6.6 0.15\n"
     "box 2.2 6 0.5 0.5 20\n"
     "box 6.5 2.3 0.5 0.5 40\n"
     "robot r1 pioneer2dx 1 1 45 goal 8 8\n"},
    {"val-trap", "validation: a U 3 m wide and 2 m deep open towards the robot, the goal behind it",
     "world val-trap\n"
     "bounds 10 10\n"
     "polygon 3.5 4.5 3.7 4.5 3.7 6.3 6.3 6.3 6.3 4.5 6.5 4.5 6.5 6.5 3.5 6.5\n"
     "robot r1 pioneer2dx 4.6 1.5 80 goal 5.2 9\n"},
    {"val-bend", "validation: a 1.8 m corridor east, north, then east again",
     "world val-bend\n"
     "bounds 12 9\n"
     "box 4.5 5.4 9 7.2\n"
     "box 11.4 3.6 1.2 7.2\n"
     "robot r1 pioneer2dx 1 0.9 0 goal 11.4 8.1\n"},
    {"open", "test: 10 x 10 m with nothing in the way",
     "world open\n"
     "bounds 10 10\n"
     "robot r1 pioneer2dx 1 1 45 goal 9 9\n"},
    {"cluttered", "test: 10 x 10 m with 24 small obstacles 1.2 m apart",
     "world cluttered\n"
     "bounds 10 10\n"
     "circle 2.2 2.2 0.15\n"
     "box 3.8 2.2 0.4 0.4 15\n"
     "circle 5.4 2.2 0.15\n"
     "box 7 2.2 0.4 0.4 45\n"
     "circle 8.6 2.2 0.15\n"
     "box 2.7 3.8 0.4 0.4\n"
     "circle 4.3 3.8 0.15\n"
     "box 5.9 3.8 0.4 0.4 30\n"
     "circle 7.5 3.8 0.15\n"
     "circle 2.2 5.4 0.15\n"
     "box 3.8 5.4 0.4 0.4 60\n"
     "circle 5.4 5.4 0.15\n"
     "box 7 5.4 0.4 0.4\n"
     "circle 8.6 5.4 0.15\n"
     "box 2.7 7 0.4 0.4 15\n"
     "circle 4.3 7 0.15\n"
     "box 5.9 7 0.4 0.4\n"
     "circle 7.5 7 0.15\n"
     "circle 2.2 8.6 0.15\n"
     "box 3.8 8.6 0.4 0.4 45\n"
     "circle 5.4 8.6 0.15\n"
     "box 7 8.6 0.4 0.4\n"
     "circle 9.1 3.8 0.15\n"
     "circle 9.1 7 0.15\n"
     "robot r1 pioneer2dx 1 1 45 goal 9 9\n"},
    {"narrow", "test: two walls with 0.9 m doors, offset",
     "world narrow\n"
     "bounds 12 6\n"
     "box 4 1.25 0.1 2.5\n"
     "box 4 4.7 0.1 2.6\n"
     "box 8 2 0.1 4\n"
     "box 8 5.45 0.1 1.1\n"
     "# a 1 m gap between two pillars on the way\n"
     "box 6 1.5 0.8 1.8\n"
     "box 6 4.3 0.8 1.8\n"
     "robot r1 pioneer2dx 1 3 0 goal 11 3\n"},
    {"corridor", "test: a 1.6 m corridor with a right-angle turn and a bump",
     "world corridor\n"
     "bounds 14 8\n"
     "box 6.25 4.8 12.5 6.4\n"
     "box 6 0.15 1 0.3\n"
     "robot r1 pioneer2dx 1 0.8 0 goal 13.25 7.2\n"},
    {"u-trap", "test: a U-shaped trap open towards the robot, the goal behind it",
     "world u-trap\n"
     "bounds 12 10\n"
     "polygon 4 4 4.2 4 4.2 6.3 7.8 6.3 7.8 4 8 4 8 6.5 4 6.5\n"
     "robot r1 pioneer2dx 6 1.5 90 goal 6 9\n"},
    {"crossing", "test: four robots through a crossroads of 2.4 m corridors (Fig. 4)",
     "world crossing\n"
     "bounds 12 12\n"
     "box 2.4 2.4 4.8 4.8\n"
     "box 9.6 2.4 4.8 4.8\n"
     "box 2.4 9.6 4.8 4.8\n"
     "box 9.6 9.6 4.8 4.8\n"
     "robot r1 pioneer2dx 0.8 5.6 0 goal 11.2 5.6\n"
     "robot r2 pioneer2dx 6.4 0.8 90 goal 6.4 11.2\n"
     "robot r3 pioneer2dx 11.2 6.4 180 goal 0.8 6.4\n"
     "robot r4 pioneer2dx 5.6 11.2 -90 goal 5.6 0.8\n"},
    {"head-on", "test: two robots meeting in a 1.6 m corridor",
     "world head-on\n"
     "bounds 12 1.6\n"
     "robot a pioneer2dx 1 0.8 0 goal 11 0.8\n"
     "robot b pioneer2dx 11 0.8 180 goal 1 0.8\n"},
};

#define N_BUILTIN (sizeof builtins / sizeof builtins[0])

const char *const world_builtin_names[] = {
    "train-bg",  "train-bg2", "train-bl",  "train-br", "train-bl2", "train-br2",
    "val-doors", "val-posts", "val-trap",  "val-bend", "open",      "cluttered",
    "narrow",    "corridor",  "u-trap",    "crossing", "head-on",   NULL,
};

/* The validation worlds, in the order the trainer's checks run them. */
const char *const world_builtin_val_names[] = {
    "val-doors", "val-posts", "val-trap", "val-bend", NULL,
};

int world_builtin_is_test(const char *name)
{
    return name != NULL && strncmp(name, "train-", 6) != 0 && strncmp(name, "val-", 4) != 0;
}

static const builtin_t *find(const char *name)
{
    for (size_t i = 0; name && i < N_BUILTIN; i++) {
        if (strcmp(builtins[i].name, name) == 0) {
            return &builtins[i];
        }
    }
    return NULL;
}

const char *world_builtin_summary(const char *name)
{
    const builtin_t *b = find(name);
    int family;
    if (b == NULL && world_gen_parse_name(name, NULL)) {
        return WORLD_GEN_SUMMARY;
    }
    if (b == NULL && suite_parse_world_name(name, &family, NULL)) {
        return suite_family_summary(family);
    }
    return b ? b->summary : NULL;
}

const char *world_builtin_text(const char *name)
{
    const builtin_t *b = find(name);
    return b ? b->text : NULL;
}

int world_builtin(world_t *w, const char *name, char *err, size_t err_len)
{
    const builtin_t *b = find(name);
    uint32_t seed;
    int family;
    if (!b && world_gen_parse_name(name, &seed)) {
        world_gen_def def = world_gen_default_def();
        return world_gen(w, &def, seed, err, err_len);
    }
    if (!b && suite_parse_world_name(name, &family, &seed)) {
        return suite_world(w, family, seed, err, err_len);
    }
    if (!b) {
        world_init(w);
        if (err && err_len) {
            snprintf(err, err_len, "builtin:%s:0: no such built-in world; expected one of "
                                   "./sim --list-worlds, gen-SEED or FAMILY-SEED",
                     name ? name : "(null)");
        }
        return -1;
    }
    char fname[WORLD_NAME_MAX + 16];
    snprintf(fname, sizeof fname, "builtin:%s", b->name);
    return world_parse(w, b->text, fname, err, err_len);
}

int world_load_arg(world_t *w, const char *arg, char *err, size_t err_len)
{
    if (strchr(arg, '/') == NULL &&
        (world_builtin_text(arg) != NULL || world_gen_parse_name(arg, NULL) ||
         suite_parse_world_name(arg, NULL, NULL))) {
        return world_builtin(w, arg, err, err_len);
    }
    return world_load(w, arg, err, err_len);
}
