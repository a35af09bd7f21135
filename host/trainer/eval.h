/*
 * eval.h: scoring a controller in the simulator: every robot of a world
 * driven at once by its own controller (selector on), over several seeds.
 * A run is one robot in one seed's simulation; it succeeds when the robot
 * reaches its goal with no collision within the time limit.
 */
#ifndef EVAL_H
#define EVAL_H

#include <stdint.h>
#include <stdio.h>

#include "host/control/ctl.h"
#include "host/simulator/world.h"

typedef struct {
    int seeds;           /* simulations per world (seeds 1..seeds, plus seed_base) */
    uint64_t seed_base;  /* added to each seed */
    double time_limit;   /* s of simulated time per simulation (300) */
    int selector;        /* nav_selector_t (distance) */
    double control_dt;   /* s (0.1) */
    const char *png_dir; /* a picture of each world's first run, or NULL */
    const char *frames_dir; /* frames of each world's first run, DIR/WORLD/frame-NNNNN.png */
    int frame_every;     /* control steps between frames (10; 0 means 10) */
    double px_per_m;     /* picture scale (40; 0 means 40) */
    int png_failures_only; /* png_dir: only a simulation in which a robot failed */
    int sonar_model;       /* sim_def's: SIM_SONAR_WORLD (default), _EXACT or _RAYS */
    int no_guard;          /* 1: the clearance guard off (the paper's controller) */
    int no_leave;          /* 1: the selector's DistBug leave off (the paper's) */
} eval_opts_t;

eval_opts_t eval_default_opts(void);

typedef struct {
    char world[WORLD_NAME_MAX];
    int runs;
    int successes;
    int collisions;     /* runs with at least one collision */
    int wall_collisions;  /* of those, runs with a contact with an obstacle or wall */
    int robot_collisions; /* of those, runs with a contact with another robot */
    double path_m;      /* mean path length of successful runs */
    double shortest_m;  /* mean shortest collision-free path of those runs */
    double path_ratio;  /* mean of path / shortest over those runs */
    double time_s;      /* mean time to the goal of those runs */
    double clearance_m; /* mean over runs of the smallest range reading seen */
    /* The true clearance (clearance.h: from the circle holding the footprint
     * to the nearest obstacle or robot) while a robot drives: */
    double clear_mean_m; /* mean over runs of a run's smallest */
    double clear_min_m;  /* the smallest of any run (0 in contact) */
} eval_result_t;

/* Runs that neither reached the goal nor collided: they ran out of time. */
int eval_timeouts(const eval_result_t *r);

/* What eval_world and eval_world_robots return when the pictures or frames
 * (--png, --frames, --png-failures) could not be written: the programs
 * exit 3 for it, 1 for the other errors (-1). */
#define EVAL_ERR_IO (-2)

/* Score rules on one world; name labels the result. 0, or -1 or
 * EVAL_ERR_IO with err. */
int eval_world(const world_t *w, const char *name, const ctl_rules_t *rules,
               const eval_opts_t *o, eval_result_t *out, char *err, size_t errlen);

/* The same, and per robot: robots[i] (i < the world's robot count, at most
 * max_robots of them are filled; robots may be NULL) holds robot i's figures
 * over the seeds, its "world" field the robot's name. *n_robots (may be
 * NULL) gets the world's robot count. */
int eval_world_robots(const world_t *w, const char *name, const ctl_rules_t *rules,
                      const eval_opts_t *o, eval_result_t *out, eval_result_t *robots,
                      int max_robots, int *n_robots, char *err, size_t errlen);

/* The overall figures of several results (world "overall"). */
eval_result_t eval_overall(const eval_result_t *r, int n);

/* One result as a JSON object (with "world" unless overall is set). */
void eval_print_json(FILE *f, const eval_result_t *r, int overall);
/* The same with a "robots" array: {"robot": NAME, "index": i, "runs": ...}
 * per robot (robots NULL or n_robots 0: an empty array). */
void eval_print_json_robots(FILE *f, const eval_result_t *r, const eval_result_t *robots,
                            int n_robots);
void eval_print_table(FILE *f, const eval_result_t *r, int n, const eval_result_t *overall);
/* One table row, indented under its world when indent is set (a robot). */
void eval_print_row(FILE *f, const eval_result_t *x, int indent);

#endif /* EVAL_H */
