/*
 * world.h: a simulated world: the ground's bounds, static obstacles made of
 * 2D vector primitives (walls, polygons, boxes, circles), and the robots
 * with their start poses, goals, descriptions and sensor/pose error models.
 * The text format is docs/world-format.md; world_parse reads it,
 * world_validate checks a world however it was made, world_write writes it
 * back (parse(write(w)) == w up to formatting).
 *
 * Units: a world_t holds the file's values: metres, and degrees for the
 * angles (box rotation, robot start heading). hal_robot_desc inside each
 * robot is in SI (radians), as everywhere in hal.h. The world frame is
 * x east, y north, the bounds the box (0,0)..(width,height); the simulator
 * puts walls along its four sides.
 *
 * A world_t owns its memory: world_init, then parse/copy/add, world_free.
 * All functions returning int give 0 on success and -1 on failure, with a
 * message "file:line: what was wrong, what was expected" in err (when err
 * is not NULL; at most err_len bytes including the terminator).
 */
#ifndef WORLD_H
#define WORLD_H

#include <stddef.h>
#include <stdio.h>

#include "hal/hal.h"
#include "host/simulator/geom.h"
#include "host/simulator/sim_params.h"

#ifdef __cplusplus
extern "C" {
#endif

#define WORLD_NAME_MAX 32    /* names: [A-Za-z0-9_.-], 1..31 characters */
#define WORLD_MAX_ROBOTS 64
#define WORLD_MAX_POLY 64    /* polygon vertices */
#define WORLD_MAX_OBJ 100000 /* obstacles */
#define WORLD_ERR_MAX 512    /* a comfortable size for err buffers */
#define WORLD_MIN_SIZE 0.01  /* m: shortest wall, box side, polygon edge;
                                smallest circle diameter */

typedef enum {
    WORLD_WALL = 0,    /* segment a-b (two-sided, zero thickness) */
    WORLD_POLYGON = 1, /* simple polygon v[0..n-1], either winding, convex or not */
    WORLD_BOX = 2,     /* rectangle: centre c, size w x h, rotated deg degrees CCW */
    WORLD_CIRCLE = 3,  /* disc: centre c, radius r */
} world_obj_kind;

typedef struct {
    world_obj_kind kind;
    int line;       /* the source line (0: not from a file) */
    geom_vec a, b;  /* WALL */
    geom_vec c;     /* BOX, CIRCLE */
    double w, h;    /* BOX */
    double deg;     /* BOX */
    double r;       /* CIRCLE */
    int n;          /* POLYGON: vertex count, 3..WORLD_MAX_POLY */
    geom_vec *v;    /* POLYGON: the vertices, owned by the world */
} world_obj;

typedef struct {
    char name[WORLD_NAME_MAX];
    int line;                 /* the robot line (0: not from a file) */
    double x, y, deg;         /* start pose: m, m, degrees CCW from east */
    double goal_x, goal_y;    /* m */
    hal_robot_desc desc;      /* the model's description with this world's
                                 overrides; desc.name is the robot's name */
    sim_sensor_params sensor[HAL_MAX_SENSORS]; /* per desc.sensor[i] */
    sim_pose_params pose;
} world_robot;

typedef struct {
    char name[WORLD_NAME_MAX];
    double width, height;     /* m: the bounds (0,0)..(width,height) */
    int n_obj;
    world_obj *obj;
    int n_robots;
    world_robot *robot;
    int cap_obj, cap_robots;  /* allocation, internal */
} world_t;

void world_init(world_t *w);
void world_free(world_t *w); /* back to the state of world_init */
int world_copy(world_t *dst, const world_t *src); /* dst: initialised or freed */

/* Parse world text (NUL-terminated). fname names the source in messages.
 * On failure *w is freed (empty). The result is validated. */
int world_parse(world_t *w, const char *text, const char *fname, char *err, size_t err_len);
/* Read and parse a file (at most 16 MiB). */
int world_load(world_t *w, const char *path, char *err, size_t err_len);
/* Check a world: bounds positive; obstacles not degenerate; robots' bodies
 * wholly within the bounds, clear of obstacles and of each other; goals
 * within the bounds and not inside an obstacle; descriptions and error
 * models within range. Messages name fname and the offending item's line. */
int world_validate(const world_t *w, const char *fname, char *err, size_t err_len);

/* Write the world as text (world_write: to a stream; world_to_string: a
 * malloc'd string the caller frees, NULL when out of memory). */
int world_write(const world_t *w, FILE *f);
char *world_to_string(const world_t *w);
/* Write to path with the atomic writer (host/io/aw.h: a temporary file,
 * fsync, rename; a device, FIFO or "-" in place; a link followed). 0, or
 * -1 with err "PATH: what failed: why". */
int world_save(const world_t *w, const char *path, char *err, size_t err_len);

/* Building worlds in code (each returns 0, or -1 when out of memory or
 * over a capacity). The item is copied; a polygon's vertices too. */
int world_add_obj(world_t *w, const world_obj *o);
/* A robot of the given model ("pioneer2dx", "labmate") with default error
 * models; returns its index, or -1. */
int world_add_robot(world_t *w, const char *name, const char *model, double x, double y,
                    double deg, double goal_x, double goal_y);
/* The index of the robot called name, or -1. */
int world_find_robot(const world_t *w, const char *name);

/* The outline of an obstacle for drawing and geometry: a box's 4 corners,
 * a polygon's vertices, a wall's 2 ends, a circle as `max` points on its
 * rim (max >= 3). Returns the number of points written (at most max). */
int world_obj_outline(const world_obj *o, geom_vec *out, int max);
const char *world_obj_kind_name(world_obj_kind k); /* "wall", "polygon", ... */
/* The robot's footprint in the world at its start pose (n_footprint
 * points, or a 16-gon when the footprint is a circle); returns the count. */
int world_robot_outline(const world_robot *r, geom_vec out[16]);

/* ---- built-in worlds (worlds_builtin.c) ---- */

/* The names, NULL-terminated: train-bg, train-bg2, train-bl, train-br
 * (training, the paper's Fig. 2), val-doors, val-posts, val-trap, val-bend
 * (validation: the trainer's checks), open, cluttered, narrow, corridor,
 * u-trap, crossing, head-on (testing). */
extern const char *const world_builtin_names[];
/* The validation worlds, NULL-terminated. */
extern const char *const world_builtin_val_names[];
/* Whether a built-in name is a test world (neither train-* nor val-*). */
int world_builtin_is_test(const char *name);
/* The summary of every generated world, gen-SEED (world_gen.h). */
#define WORLD_GEN_SUMMARY "generated from SEED: 1-2 barriers with 0.9-1.3 m gaps, posts (world_gen.h)"
/* One line describing the world (a built-in or gen-SEED), or NULL for an
 * unknown name. */
const char *world_builtin_summary(const char *name);
/* The world's text, or NULL. */
const char *world_builtin_text(const char *name);
/* Parse a built-in world (messages name "builtin:NAME"), or generate
 * gen-SEED with world_gen_default_def. */
int world_builtin(world_t *w, const char *name, char *err, size_t err_len);
/* A world named on a command line: a built-in name or gen-SEED (no '/' in
 * it), or else a file. */
int world_load_arg(world_t *w, const char *arg, char *err, size_t err_len);

#ifdef __cplusplus
}
#endif

#endif /* WORLD_H */
