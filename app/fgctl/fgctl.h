/* fgctl.h: the subcommands of the fgctl program. Each returns the exit code. */
#ifndef FGCTL_H
#define FGCTL_H

#include <stddef.h>

#include "hal/hal.h"

/* Exit codes shared by every subcommand (documented in --help). */
enum {
    FGCTL_EXIT_OK = 0,
    FGCTL_EXIT_INPUT = 1,  /* bad input: a rule file, a CSV row, a world */
    FGCTL_EXIT_USAGE = 2,  /* bad command line */
    FGCTL_EXIT_IO = 3,     /* a file or device could not be read or written */
    FGCTL_EXIT_LINK = 4,   /* the robot link failed or was lost */
    FGCTL_EXIT_SIGNAL = 5, /* stopped by SIGINT or SIGTERM (the robot is stopped) */
    FGCTL_EXIT_TIME = 6,   /* --time-limit passed before the goal */
};

/* The command line of `fgctl --hal ...`, shared by every backend. */
typedef struct {
    const char *hal;        /* the backend: sim, p2os, labmate */
    const char *device;     /* the argument after the backend's name, or NULL */
    const char *robot;      /* --robot NAME (sim) */
    const char *lcm_url;    /* --lcm URL (NULL: LCM's default) */
    const char *rules;      /* --rules FILE.fcl (NULL: built in) */
    const char *log_path;   /* --log FILE */
    const char *pose_lcm;   /* --pose-lcm CHANNEL */
    const char *publish;    /* --publish URL: the live view (sim: --lcm's by default) */
    int have_goal;
    double goal_x, goal_y;  /* --goal X,Y, metres */
    double rate_hz;         /* --rate (10) */
    double time_limit;      /* --time-limit S (0: none) */
    long baud;              /* --baud (0: the backend's default) */
    const char *subclass;   /* --subclass NAME (p2os: the model's factors) */
    int selector;           /* nav_selector_t: --selector distance|bearing */
    int no_guard;           /* --guard off: the paper's controller */
    int no_leave;           /* --leave off: the paper's selector */
    int quiet;              /* --quiet */
} fgctl_args_t;

/* A backend of `fgctl --hal`: make *h from the arguments (not yet open):
 * 0, or non-zero for a bad argument. --log and --pose-lcm are not the
 * backend's: fgctl_drive.c wraps every backend in them (hal/svc/svc_hal.h).
 * goal_from_robot, when not NULL, gives
 * a goal the robot's side knows (the simulator's world file) for runs
 * without --goal. */
typedef struct {
    const char *name;
    const char *usage; /* one line for --help */
    int (*create)(const fgctl_args_t *a, hal_t *h, char *err, size_t errlen);
    int (*goal_from_robot)(hal_t *h, double *gx, double *gy);
    /* Called once open succeeded, with the backend itself (not the
     * services around it): what answered (NULL: nothing to say). */
    void (*opened)(hal_t *h, const fgctl_args_t *a);
    /* The session of a simulator's run (NULL for a real robot, whose
     * frames fgctl itself publishes for the live view: --publish). */
    const char *(*session)(hal_t *h);
} fgctl_backend_t;

int fgctl_infer(int argc, char **argv);
int fgctl_drive(int argc, char **argv);
/* The backends built into this binary, NULL-terminated. */
const fgctl_backend_t *const *fgctl_backends(void);

/* The built-in controller file (the FCL compiled in as the default). */
extern const char fgctl_default_fcl[];
extern const unsigned long fgctl_default_fcl_len;

#endif
