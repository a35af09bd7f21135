/*
 * bench_fz.c: nanoseconds per fz_eval for each block of the rule file and
 * for a 2-input 9-rule engine, next to fuzzylite 6.0 evaluating the same
 * engines (exported with rb_write_fll) on the same inputs, at resolution
 * 100 (fuzzylite's default) and at the resolution the reference tests use;
 * then nanoseconds per nav_step of the default controller with 8 sonars
 * (Pioneer-style groups) and 24 sonars (Labmate-style ring), with the
 * selector and with each base alone, against fuzzylite on that base.
 *
 * Each figure is the median of several runs; a run is many evaluations
 * over a pre-generated input array (CLOCK_MONOTONIC around the loop).
 * Timing only: nothing is asserted about it.
 *
 * Usage: bench_fz [--rules FILE] [--runs N] [--quick] [--help]
 * Exit codes: 0 done, 1 a file could not be read or an engine not
 * imported, 2 bad usage.
 */
#include <getopt.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "firmware/fuzzy/fz.h"
#include "firmware/nav/nav.h"
#include "firmware/nav/nav_rules.h"
#include "host/io/num.h"
#include "host/rules/rb.h"
#include "tests/ref/fl_ref.h"
#include "host/io/hio_clock.h"

#define N_INPUTS 4096
#define REF_RES_HIGH 20000 /* as in tests/unit/test_vs_fuzzylite.c */
#define MAX_RUNS 51

static int g_runs = 7;
static double g_target_s = 0.1; /* per run */

/* ---- timing -------------------------------------------------------------- */

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* A benchmark body: n evaluations starting at input index `start`. */
typedef void (*body_fn)(void *ctx, long n);

/* Median ns per evaluation over g_runs runs of `per_run` evaluations,
 * per_run calibrated so that a run takes about g_target_s. */
static double measure(body_fn body, void *ctx, long *per_run_out)
{
    long n = 1;
    for (;;) { /* calibrate */
        double t0 = hio_now();
        body(ctx, n);
        double dt = hio_now() - t0;
        if (dt >= g_target_s / 4 || n >= (1L << 30)) {
            n = (long)((double)n * g_target_s / (dt > 1e-9 ? dt : 1e-9));
            break;
        }
        n *= 4;
    }
    if (n < 8) {
        n = 8;
    }
    double ns[MAX_RUNS];
    for (int r = 0; r < g_runs; r++) {
        double t0 = hio_now();
        body(ctx, n);
        ns[r] = (hio_now() - t0) * 1e9 / (double)n;
    }
    qsort(ns, (size_t)g_runs, sizeof ns[0], cmp_double);
    if (per_run_out != NULL) {
        *per_run_out = n;
    }
    return ns[g_runs / 2];
}

/* ---- engines and inputs --------------------------------------------------- */

typedef struct {
    const char *label;
    const fz_engine_t *e;
    fx_q16_t *qin;  /* [N_INPUTS][n_inputs] */
    double *din;    /* the same values as doubles */
    fl_ref_t *ref;
    volatile int64_t sink;
} bench_t;

static uint64_t rng_state = 0x5EEDBE7C4ULL;

static double rng_unit(void)
{
    uint64_t z = (rng_state += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    z ^= z >> 31;
    return (double)(z >> 11) / 9007199254740992.0;
}

static void make_inputs(bench_t *b)
{
    int ni = b->e->n_inputs;
    b->qin = malloc(sizeof *b->qin * (size_t)N_INPUTS * (size_t)ni);
    b->din = malloc(sizeof *b->din * (size_t)N_INPUTS * (size_t)ni);
    if (b->qin == NULL || b->din == NULL) {
        fprintf(stderr, "bench_fz: out of memory\n");
        exit(1);
    }
    for (long k = 0; k < N_INPUTS; k++) {
        for (int i = 0; i < ni; i++) {
            const fz_var_t *v = &b->e->inputs[i];
            double lo = rb_q16_to_double(v->min), hi = rb_q16_to_double(v->max);
            fx_q16_t q = 0;
            (void)rb_q16_from_double(lo + (hi - lo) * rng_unit(), &q);
            q = fx_q16_clamp(q, v->min, v->max);
            b->qin[k * ni + i] = q;
            b->din[k * ni + i] = rb_q16_to_double(q);
        }
    }
}

static void body_ours(void *ctx, long n)
{
    bench_t *b = ctx;
    fz_work_t w;
    fx_q16_t out[FZ_MAX_OUTPUTS];
    int64_t acc = 0;
    int ni = b->e->n_inputs;
    for (long k = 0; k < n; k++) {
        long i = k % N_INPUTS;
        acc += fz_eval(b->e, &w, &b->qin[i * ni], out);
        acc += out[0];
    }
    b->sink = acc;
}

static void body_fl(void *ctx, long n)
{
    bench_t *b = ctx;
    double out[FZ_MAX_OUTPUTS];
    double acc = 0;
    int ni = b->e->n_inputs;
    for (long k = 0; k < n; k++) {
        long i = k % N_INPUTS;
        (void)fl_ref_eval(b->ref, &b->din[i * ni], out);
        acc += out[0];
    }
    b->sink = (int64_t)acc;
}

/* The 2-input 9-rule engine of the scale figure. */
static const char grid9_fcl[] =
    "FUNCTION_BLOCK grid9\n"
    "VAR_INPUT x : REAL; y : REAL; END_VAR\n"
    "VAR_OUTPUT z : REAL; END_VAR\n"
    "FUZZIFY x TERM lo := TRIAN -1 -1 0; TERM mi := TRIAN -1 0 1; TERM hi := TRIAN 0 1 1;"
    " RANGE := (-1 .. 1); END_FUZZIFY\n"
    "FUZZIFY y TERM lo := TRIAN 0 0 5; TERM mi := TRIAN 0 5 10; TERM hi := TRIAN 5 10 10;"
    " RANGE := (0 .. 10); END_FUZZIFY\n"
    "DEFUZZIFY z TERM nb := TRIAN -2 -2 -1; TERM ns := TRIAN -2 -1 0; TERM ze := TRIAN -1 0 1;"
    " TERM ps := TRIAN 0 1 2; TERM pb := TRIAN 1 2 2; METHOD : COG; DEFAULT := 0;"
    " RANGE := (-2 .. 2); END_DEFUZZIFY\n"
    "RULEBLOCK rules AND : MIN; ACT : MIN; ACCU : MAX;\n"
    " RULE 1 : IF x IS lo AND y IS lo THEN z IS nb;\n"
    " RULE 2 : IF x IS lo AND y IS mi THEN z IS ns;\n"
    " RULE 3 : IF x IS lo AND y IS hi THEN z IS ze;\n"
    " RULE 4 : IF x IS mi AND y IS lo THEN z IS ns;\n"
    " RULE 5 : IF x IS mi AND y IS mi THEN z IS ze;\n"
    " RULE 6 : IF x IS mi AND y IS hi THEN z IS ps;\n"
    " RULE 7 : IF x IS hi AND y IS lo THEN z IS ze;\n"
    " RULE 8 : IF x IS hi AND y IS mi THEN z IS ps;\n"
    " RULE 9 : IF x IS hi AND y IS hi THEN z IS pb;\n"
    "END_RULEBLOCK\nEND_FUNCTION_BLOCK\n";

static char *fll_of(const rb_block_t *blk, int resolution)
{
    char *buf = NULL;
    size_t len = 0;
    FILE *f = open_memstream(&buf, &len);
    if (f == NULL || rb_write_fll(blk, resolution, f) != 0) {
        fprintf(stderr, "bench_fz: rb_write_fll failed for block %s\n", blk->name);
        exit(1);
    }
    fclose(f);
    return buf;
}

/* Returns fuzzylite's ns per evaluation at resolution 100. */
static double bench_block(const char *label, const rb_block_t *blk, const fz_engine_t *e)
{
    bench_t *b = calloc(1, sizeof *b);
    if (b == NULL) {
        exit(1);
    }
    b->label = label;
    b->e = e;
    make_inputs(b);
    char *fll = fll_of(blk, 100);
    char err[512];
    b->ref = fl_ref_load_fll(fll, err, sizeof err);
    free(fll);
    if (b->ref == NULL) {
        fprintf(stderr, "bench_fz: %s: %s\n", label, err);
        exit(1);
    }
    double ours = measure(body_ours, b, NULL);
    double fl100 = measure(body_fl, b, NULL);
    (void)fl_ref_set_resolution(b->ref, REF_RES_HIGH);
    double flhi = measure(body_fl, b, NULL);
    printf("%-22s %3u %3u %5u %10.0f %11.0f %9.3g %13.0f %9.3g   %5.1fx faster\n", label,
           e->n_inputs, e->n_outputs, e->n_rules, ours, fl100, ours / fl100, flhi, ours / flhi,
           fl100 / ours);
    fflush(stdout);
    fl_ref_free(b->ref);
    free(b->qin);
    free(b->din);
    free(b);
    return fl100;
}

/* ---- nav_step -------------------------------------------------------------- */

#define N_FRAMES 1024

typedef struct {
    nav_ctrl_t c;
    nav_sensors_t *s; /* [N_FRAMES] */
    uint32_t t;
    volatile int64_t sink;
} nav_bench_t;

static void body_nav(void *ctx, long n)
{
    nav_bench_t *nb = ctx;
    nav_command_t cmd;
    int64_t acc = 0;
    for (long k = 0; k < n; k++) {
        nav_sensors_t *s = &nb->s[k % N_FRAMES];
        nb->t += 100;
        s->t_ms = nb->t;
        nav_step(&nb->c, s, &cmd);
        acc += cmd.left + cmd.right + (int64_t)cmd.base;
    }
    nb->sink = acc;
}

/* Sonar i heading in degrees for the two layouts (as in hal/hal_robot.c),
 * grouped by the default sectors (left 30..120, front -30..30, right
 * -120..-30, a sonar in two sectors going to the nearer centre). */
static double bench_nav(int n_sonar, const uint32_t masks[3], nav_selector_t sel, nav_base_t fixed)
{
    nav_bench_t *nb = calloc(1, sizeof *nb);
    if (nb == NULL || (nb->s = calloc(N_FRAMES, sizeof *nb->s)) == NULL) {
        fprintf(stderr, "bench_fz: out of memory\n");
        exit(1);
    }
    nav_def_t d;
    nav_default_def(&d);
    d.base[NAV_BG] = &nav_default_BG;
    d.base[NAV_BL] = &nav_default_BL;
    d.base[NAV_BR] = &nav_default_BR;
    d.selector = sel;
    d.fixed_base = fixed;
    d.groups.n_groups = 3;
    for (int g = 0; g < 3; g++) {
        d.groups.sonar_mask[g] = masks[g];
    }
    nav_status_code_t st = nav_init(&nb->c, &d);
    if (st != NAV_OK) {
        fprintf(stderr, "bench_fz: nav_init: %s\n", nav_status_code_str(st));
        exit(1);
    }
    nav_set_goal(&nb->c, FX_Q16_INT(20), FX_Q16_INT(5));
    for (int k = 0; k < N_FRAMES; k++) {
        nav_sensors_t *s = &nb->s[k];
        s->n_sonar = (uint8_t)n_sonar;
        s->n_ir = 0;
        for (int i = 0; i < n_sonar; i++) {
            double r = 0.1 + 4.9 * rng_unit();
            fx_q16_t q = 0;
            (void)rb_q16_from_double(r, &q);
            s->sonar[i] = rng_unit() < 0.15 ? NAV_NO_ECHO : q;
        }
        s->bumpers = 0;
        (void)rb_q16_from_double(4.0 * rng_unit() - 2.0, &s->x);
        (void)rb_q16_from_double(4.0 * rng_unit() - 2.0, &s->y);
        (void)rb_q16_from_double(360.0 * rng_unit() - 180.0, &s->theta_deg);
    }
    double ns = measure(body_nav, nb, NULL);
    free(nb->s);
    free(nb);
    return ns;
}

static void usage(FILE *f)
{
    fprintf(f, "usage: bench_fz [--rules FILE] [--runs N] [--quick] [--help]\n"
               "  ns per fz_eval for each block of FILE (default rules/expert.fcl) and a\n"
               "  2-input 9-rule engine, against fuzzylite 6.0 at resolution 100 and %d;\n"
               "  ns per nav_step of the compiled default controller, 8 and 24 sonars,\n"
               "  with the selector and with each base alone, against fuzzylite on that base.\n"
               "  --runs N   runs per figure, the median is shown (default 7, at most %d)\n"
               "  --quick    shorter runs (about 20 ms instead of 100 ms)\n"
               "exit codes: 0 done, 1 a file or engine could not be loaded, 2 bad usage\n",
            REF_RES_HIGH, MAX_RUNS);
}

int main(int argc, char **argv)
{
    static const struct option opts[] = {
        {"rules", required_argument, NULL, 'r'}, {"runs", required_argument, NULL, 'n'},
        {"quick", no_argument, NULL, 'q'},       {"help", no_argument, NULL, 'h'},
        {NULL, 0, NULL, 0},
    };
    const char *rules = "rules/expert.fcl";
    char range[32];
    snprintf(range, sizeof range, "an integer 1..%d", MAX_RUNS);
    for (int c; (c = getopt_long(argc, argv, "h", opts, NULL)) != -1;) {
        switch (c) {
        case 'h': usage(stdout); return 0;
        case 'r': rules = optarg; break;
        case 'n':
            if (num_opt_int("bench_fz", "--runs", optarg, 1, MAX_RUNS, range, &g_runs) != 0) {
                return 2;
            }
            break;
        case 'q': g_target_s = 0.02; break;
        default: usage(stderr); return 2;
        }
    }
    if (optind < argc) {
        fprintf(stderr, "bench_fz: unknown argument '%s'\n", argv[optind]);
        usage(stderr);
        return 2;
    }

    static rb_file_t grid, file;
    char err[RB_ERR_MAX];
    if (rb_read_fcl_text("grid9", grid9_fcl, strlen(grid9_fcl), &grid, err, sizeof err) != 0) {
        fprintf(stderr, "bench_fz: %s\n", err);
        return 1;
    }
    if (rb_read_fcl_file(rules, &file, err, sizeof err) != 0) {
        fprintf(stderr, "bench_fz: %s\n", err);
        return 1;
    }

    printf("fz_eval against fuzzylite %s (Engine::process through tests/ref/fl_ref),\n"
           "same engine (rb_write_fll) and inputs (%d uniform over the input ranges);\n"
           "ns per evaluation, median of %d runs\n\n",
           "6.0", N_INPUTS, g_runs);
    printf("%-22s %3s %3s %5s %10s %11s %9s %13s %9s\n", "engine", "in", "out", "rules", "ours ns",
           "fl@100 ns", "ours/fl", "fl@20000 ns", "ours/fl");
    (void)bench_block("2-input 9-rule", &grid.block[0], &grid.block[0].engine);
    double fl_base[RB_MAX_BLOCKS] = {0};
    for (int k = 0; k < file.n_blocks; k++) {
        char label[64];
        const char *base = strrchr(rules, '/');
        snprintf(label, sizeof label, "%s:%s", base ? base + 1 : rules, file.block[k].name);
        fl_base[k] = bench_block(label, &file.block[k], &file.block[k].engine);
    }

    /* nav_step: grouping + selector + inference + wheel speeds, with the
     * default tables compiled from rules/expert.fcl (build/gen/default_rules.c). */
    static const uint32_t pioneer[3] = {0x03u, 0x3Cu, 0xC0u};
    /* Labmate ring: sonar i at (i <= 12 ? i : i - 24) * 15 degrees. */
    static const uint32_t labmate[3] = {
        0x1F8u,                                  /* 45..120: sonars 3..8 */
        0x7u | (1u << 22) | (1u << 23),          /* -30..30: 0, 1, 2, 22, 23 */
        0x3F0000u,                               /* -120..-45: sonars 16..21 */
    };
    printf("\nnav_step (default controller, compiled expert rules), ns per step, median of %d runs;\n"
           "'selector' arbitrates as on the robot (distance memory), 'BG' etc. run one base\n"
           "(NAV_SEL_FIXED), to set against fuzzylite evaluating that same base\n\n",
           g_runs);
    static const struct {
        const char *label;
        nav_selector_t sel;
        nav_base_t base;
        const char *block;
    } modes[4] = {
        {"selector", NAV_SEL_DISTANCE, NAV_BG, NULL},
        {"BG", NAV_SEL_FIXED, NAV_BG, "BG"},
        {"BL", NAV_SEL_FIXED, NAV_BL, "BL"},
        {"BR", NAV_SEL_FIXED, NAV_BR, "BR"},
    };
    double ns[2][4];
    for (int m = 0; m < 4; m++) {
        ns[0][m] = bench_nav(8, pioneer, modes[m].sel, modes[m].base);
        ns[1][m] = bench_nav(24, labmate, modes[m].sel, modes[m].base);
    }
    printf("%-32s %10s %10s %10s %10s\n", "", modes[0].label, modes[1].label, modes[2].label,
           modes[3].label);
    const char *rows[2] = {"8 sonars, Pioneer 2DX groups", "24 sonars, Labmate ring"};
    for (int k = 0; k < 2; k++) {
        printf("%-32s %10.0f %10.0f %10.0f %10.0f\n", rows[k], ns[k][0], ns[k][1], ns[k][2],
               ns[k][3]);
    }
    /* The whole step running one base against one evaluation of that base
     * in fuzzylite (resolution 100): the step adds grouping, the goal's
     * distance and bearing, the selector and the wheels. */
    for (int m = 1; m < 4; m++) {
        double fl = 0;
        for (int k = 0; k < file.n_blocks; k++) {
            if (strcmp(file.block[k].name, modes[m].block) == 0) {
                fl = fl_base[k];
            }
        }
        if (fl > 0) {
            printf("nav_step running %s vs fuzzylite %s (%6.0f ns): 8 sonars %5.1fx faster, 24 sonars "
                   "%5.1fx faster\n",
                   modes[m].block, modes[m].block, fl, fl / ns[0][m], fl / ns[1][m]);
        }
    }
    return 0;
}
