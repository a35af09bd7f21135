/*
 * render.h: pictures of worlds and runs (cairo, PNG).
 *
 *   render_t *r = render_begin(&world, 40.0);     // 40 pixels per metre
 *   render_path(r, xy, n, 0, "r1 12.3 m");        // robot 0's path
 *   render_robot(r, 0, x, y, theta);              // its footprint now
 *   render_save_png(r, "run.png", err, sizeof err);
 *   render_frame_reset(r);                        // next frame: the world only
 *   ...
 *   render_end(r);
 *
 * The picture: the world's bounds (white, outlined) inside a grey margin
 * of RENDER_MARGIN_PX, a light grid every metre (darker every 5 m) with
 * metre labels, obstacles in dark grey (walls as thick lines), x east and y
 * up. Robot i draws in render_robot_colour(i); a legend (a column right of
 * the world) names every robot of the world, or shows its label. The
 * static world is drawn once by render_begin and copied for every frame,
 * so a frame costs its own drawing plus the PNG encoding.
 *
 * The render_t keeps a pointer to the world: the world must outlive it.
 * Functions ignore a NULL render_t and out-of-range robot indices draw in
 * grey without a legend entry. Not thread-safe per render_t; separate
 * render_t's are independent.
 */
#ifndef RENDER_H
#define RENDER_H

#include <stddef.h>

#include "hal/hal.h"
#include "host/simulator/sim.h"
#include "host/simulator/world.h"

#ifdef __cplusplus
extern "C" {
#endif

#define RENDER_MARGIN_PX 24
#define RENDER_LEGEND_PX 240    /* the legend's column, when the world has robots */
#define RENDER_MIN_SCALE 1.0    /* px per m */
#define RENDER_MAX_SCALE 1000.0
#define RENDER_MAX_PX 16384     /* the largest image side */
#define RENDER_MAX_PIXELS (16 << 20) /* the largest image (two 4-byte surfaces each) */
#define RENDER_LABEL_MAX 64

typedef struct render render_t;

typedef struct {
    double r, g, b; /* 0..1 */
} render_rgb;

/* The colour of robot i (a palette of 8, repeating). */
render_rgb render_robot_colour(int robot_index);

/* A picture of the world at px_per_m (RENDER_MIN_SCALE..RENDER_MAX_SCALE):
 * 2 * RENDER_MARGIN_PX + ceil(width * px_per_m) pixels wide, plus
 * RENDER_LEGEND_PX when the world has robots, and 2 * RENDER_MARGIN_PX +
 * ceil(height * px_per_m) high. NULL for bad arguments (NULL world, scale
 * out of range, an image side above RENDER_MAX_PX or more than
 * RENDER_MAX_PIXELS pixels) or when out of memory;
 * err (may be NULL) says which. */
render_t *render_begin(const world_t *w, double px_per_m, char *err, size_t err_len);
void render_end(render_t *r);

int render_width(const render_t *r);  /* pixels */
int render_height(const render_t *r);
/* World (m) to image (pixels, origin top left, centre of pixel (i, j) at
 * (i + 0.5, j + 0.5)). */
void render_to_px(const render_t *r, double x, double y, double *px, double *py);

/* Back to the static world: paths, robots, marks, labels and the caption
 * are cleared. */
void render_frame_reset(render_t *r);

/* A path: n points x0, y0, x1, y1, ... as a polyline in robot i's colour
 * (2 px; dashed: 8 px dashes). label (may be NULL) replaces the robot's
 * name in the legend. */
void render_path(render_t *r, const double *xy, int n, int robot_index, const char *label);
void render_path_dashed(render_t *r, const double *xy, int n, int robot_index, const char *label);
/* Set robot i's legend text (NULL or "": its name). */
void render_label(render_t *r, int robot_index, const char *label);
/* Robot i's start (a dot) and goal (an X), from the world. */
void render_start_goal(render_t *r, int robot_index);
/* Robot i's footprint at a pose (m, m, rad), its heading marked by a line
 * from the centre to the front. */
void render_robot(render_t *r, int robot_index, double x, double y, double theta);
/* A collision: a red circle round (x, y). */
void render_mark_collision(render_t *r, double x, double y);
/* Robot i's range readings in frame f at the pose: sonar and IR cones out
 * to the reading (or, faint, to range_max when there is no echo), laser
 * beams as rays. */
void render_sensors(render_t *r, int robot_index, double x, double y, double theta,
                    const hal_frame *f);
/* A line of text above the world (top left), e.g. the time. NULL: none. */
void render_caption(render_t *r, const char *text);

/* Write the picture (with the legend and caption) as PNG, atomically: a
 * temporary file in the same directory, fsync, rename. 0, or -1 with
 * "path:0: what went wrong; expected ..." in err (no temporary file left). */
int render_save_png(render_t *r, const char *path, char *err, size_t err_len);
/* The same to DIR/frame-NNNNN.png (index 0..99999). */
int render_save_frame(render_t *r, const char *dir, int index, char *err, size_t err_len);

/*
 * The hook for ./sim run (sim_cmd_run.c): --png FILE (the whole run: every
 * robot's trajectory, its shortest path dashed, start, goal, final pose,
 * collisions), --frames DIR (DIR/frame-00000.png ... every N control steps,
 * DIR created when missing), --frame-every N (10), --px-per-m P (40),
 * --frame-sensors ROBOT|all (range readings on the frames). In run, whose
 * getopt_long table has RENDER_RUN_OPTIONS among its options:
 *
 *   render_run_t rr = RENDER_RUN_INIT;      // with the other options
 *   ...  case RENDER_RUN_OPT:               // getopt_long's long index li
 *            snprintf(name, sizeof name, "--%s", opts[li].name);
 *            if (render_run_arg(&rr, name, optarg) < 0) {
 *                return SIM_EXIT_USAGE;
 *            }
 *   ...  render_run_step(&rr, s);           // first thing in each control step
 *   ...  int rc = render_run_end(&rr, s) == 0 ? SIM_EXIT_OK : SIM_EXIT_INPUT;
 *                                           // after the report, before sim_destroy
 *
 * Without --png and --frames the hook does nothing. It only reads the
 * simulation (sim_frame is cached per step), so a run's results are the
 * same with and without pictures. Frames are written at steps 0, N, 2N, ...
 * and at the end; a failed write stops the frames and render_run_end
 * reports it. render_run_end frees everything (also when step was never
 * called), prints what it wrote to stdout and failures to stderr, and
 * returns 0 or -1. render_run_arg allocates nothing.
 */
typedef struct render_run_state render_run_state;
typedef struct {
    const char *png;        /* --png FILE or NULL */
    const char *frames;     /* --frames DIR or NULL */
    int frame_every;        /* control steps between frames */
    double px_per_m;
    const char *sensors;    /* --frame-sensors: a robot's name, "all", or NULL */
    render_run_state *st;   /* internal: created by the first render_run_step */
} render_run_t;
#define RENDER_RUN_INIT {NULL, NULL, 10, 40.0, NULL, NULL}
#define RENDER_RUN_USAGE \
    "[--png FILE] [--frames DIR] [--frame-every N] [--px-per-m P] [--frame-sensors ROBOT|all]"
/* The hook's options as entries of a getopt_long table (<getopt.h>), each
 * returning RENDER_RUN_OPT. */
#define RENDER_RUN_OPT 0x300
#define RENDER_RUN_OPTIONS                                                                     \
    {"png", required_argument, NULL, RENDER_RUN_OPT},                                          \
        {"frames", required_argument, NULL, RENDER_RUN_OPT},                                   \
        {"frame-every", required_argument, NULL, RENDER_RUN_OPT},                              \
        {"px-per-m", required_argument, NULL, RENDER_RUN_OPT},                                 \
        {"frame-sensors", required_argument, NULL, RENDER_RUN_OPT}

/* Option a with value v (v NULL when a was the last argument): 1 when it
 * was one of the hook's options, 0 when not, -1 when it was but v is
 * missing or bad (a message on stderr). */
int render_run_arg(render_run_t *rr, const char *a, const char *v);

void render_run_step(render_run_t *rr, sim_t *s);
int render_run_end(render_run_t *rr, sim_t *s);

/* ./sim png (sim_cmd_png.c): --world FILE|NAME -o FILE.png; see --help. */
int sim_cmd_png(int argc, char **argv);

#ifdef __cplusplus
}
#endif

#endif /* RENDER_H */
