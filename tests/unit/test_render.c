/* test_render.c: pictures (host/simulator/render.h): sizes, what is drawn
 * where, atomic saving, frames, and the ./sim run hook. PNGs are read back
 * with cairo. */
#include "test_util.h"

#include <cairo.h>
#include <dirent.h>
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "host/simulator/render.h"
#include "host/simulator/sim.h"
#include "host/simulator/sim_cmds.h"
#include "host/simulator/sim_demo.h"

/* fontconfig keeps its caches until exit, by design. */
const char *__lsan_default_suppressions(void);
const char *__lsan_default_suppressions(void)
{
    return "leak:libfontconfig\n";
}

static char tmpdir[256];

static int setup(void **state)
{
    (void)state;
    const char *base = "build/test-tmp";
    if (mkdir("build", 0755) != 0 && errno != EEXIST) {
        base = "/tmp";
    } else if (mkdir(base, 0755) != 0 && errno != EEXIST) {
        base = "/tmp";
    }
    snprintf(tmpdir, sizeof tmpdir, "%s/render.XXXXXX", base);
    return mkdtemp(tmpdir) ? 0 : -1;
}

static void rm_rf(const char *dir)
{
    DIR *d = opendir(dir);
    if (!d) {
        return;
    }
    struct dirent *e;
    char p[512];
    while ((e = readdir(d))) {
        if (strcmp(e->d_name, ".") == 0 || strcmp(e->d_name, "..") == 0) {
            continue;
        }
        snprintf(p, sizeof p, "%s/%s", dir, e->d_name);
        struct stat sb;
        if (lstat(p, &sb) == 0 && S_ISDIR(sb.st_mode)) {
            rm_rf(p);
        } else {
            unlink(p);
        }
    }
    closedir(d);
    rmdir(dir);
}

static int teardown(void **state)
{
    (void)state;
    rm_rf(tmpdir);
    return 0;
}

static void tmp_path(char *out, size_t n, const char *name)
{
    snprintf(out, n, "%s/%s", tmpdir, name);
}

/* How many entries the directory holds (besides . and ..). */
static int count_entries(const char *dir)
{
    DIR *d = opendir(dir);
    assert_non_null(d);
    int n = 0;
    struct dirent *e;
    while ((e = readdir(d))) {
        n += strcmp(e->d_name, ".") != 0 && strcmp(e->d_name, "..") != 0;
    }
    closedir(d);
    return n;
}

/* ---- reading pixels back ---- */

typedef struct {
    cairo_surface_t *s;
    int w, h, stride;
    unsigned char *data;
} image_t;

static void load(image_t *im, const char *path)
{
    im->s = cairo_image_surface_create_from_png(path);
    if (cairo_surface_status(im->s) != CAIRO_STATUS_SUCCESS) {
        fail_msg("%s: not a readable PNG (%s)", path,
                 cairo_status_to_string(cairo_surface_status(im->s)));
    }
    cairo_surface_flush(im->s);
    im->w = cairo_image_surface_get_width(im->s);
    im->h = cairo_image_surface_get_height(im->s);
    im->stride = cairo_image_surface_get_stride(im->s);
    im->data = cairo_image_surface_get_data(im->s);
}

static void unload(image_t *im)
{
    cairo_surface_destroy(im->s);
}

/* The pixel at image coordinates (px, py) as 0..1 RGB. */
static render_rgb pixel(const image_t *im, double px, double py)
{
    int x = (int)floor(px), y = (int)floor(py);
    assert_true(x >= 0 && x < im->w && y >= 0 && y < im->h);
    uint32_t v = *(const uint32_t *)(im->data + (size_t)y * (size_t)im->stride + 4 * (size_t)x);
    render_rgb c = {((v >> 16) & 0xff) / 255.0, ((v >> 8) & 0xff) / 255.0, (v & 0xff) / 255.0};
    return c;
}

static render_rgb pixel_at(const image_t *im, const render_t *r, double x, double y)
{
    double px, py;
    render_to_px(r, x, y, &px, &py);
    return pixel(im, px, py);
}

static double lum(render_rgb c)
{
    return 0.299 * c.r + 0.587 * c.g + 0.114 * c.b;
}

static void assert_colour(render_rgb got, render_rgb want, double tol)
{
    if (!(fabs(got.r - want.r) <= tol && fabs(got.g - want.g) <= tol &&
          fabs(got.b - want.b) <= tol)) {
        fail_msg("colour (%.2f %.2f %.2f), expected (%.2f %.2f %.2f) within %.2f", got.r, got.g,
                 got.b, want.r, want.g, want.b, tol);
    }
}

/* A 10 x 8 m world: a wall along y = 2 from x = 2 to 8, a 2 x 2 m box at
 * (5, 5), a circle at (8, 6.5), one robot. */
static void test_world(world_t *w)
{
    const char *text = "world pic\n"
                       "bounds 10 8\n"
                       "wall 2 2 8 2\n"
                       "box 5 5 2 2\n"
                       "circle 8 6.5 0.5\n"
                       "robot r1 pioneer2dx 1 1 0 goal 9 7\n"
                       "robot r2 pioneer2dx 1 7 0 goal 9 1\n";
    char err[WORLD_ERR_MAX];
    if (world_parse(w, text, "test", err, sizeof err) != 0) {
        fail_msg("%s", err);
    }
}

/* ---- tests ---- */

static void test_size_and_valid_png(void **state)
{
    (void)state;
    world_t w;
    test_world(&w);
    char err[WORLD_ERR_MAX] = "";
    render_t *r = render_begin(&w, 20.0, err, sizeof err);
    assert_non_null(r);
    int ew = 2 * RENDER_MARGIN_PX + 200 + RENDER_LEGEND_PX, eh = 2 * RENDER_MARGIN_PX + 160;
    assert_int_equal(render_width(r), ew);
    assert_int_equal(render_height(r), eh);
    char p[512];
    tmp_path(p, sizeof p, "size.png");
    assert_int_equal(render_save_png(r, p, err, sizeof err), 0);
    image_t im;
    load(&im, p);
    assert_int_equal(im.w, ew);
    assert_int_equal(im.h, eh);
    struct stat sb;
    assert_int_equal(stat(p, &sb), 0);
    assert_int_equal(sb.st_mode & 0777, 0644);
    unload(&im);
    assert_int_equal(count_entries(tmpdir), 1); /* no temporary file left */
    unlink(p);
    render_end(r);
    /* no robots: no legend column */
    world_t e;
    world_init(&e);
    e.width = 3.0;
    e.height = 2.0;
    r = render_begin(&e, 10.0, err, sizeof err);
    assert_non_null(r);
    assert_int_equal(render_width(r), 2 * RENDER_MARGIN_PX + 30);
    assert_int_equal(render_height(r), 2 * RENDER_MARGIN_PX + 20);
    render_end(r);
    world_free(&w);
}

static void test_bad_arguments(void **state)
{
    (void)state;
    world_t w;
    test_world(&w);
    char err[WORLD_ERR_MAX] = "";
    assert_null(render_begin(&w, 0.5, err, sizeof err));
    assert_non_null(strstr(err, "render:0: scale 0.5 px/m is out of range"));
    assert_null(render_begin(&w, NAN, err, sizeof err));
    world_t big;
    world_init(&big);
    big.width = 100.0;
    big.height = 1.0;
    assert_null(render_begin(&big, 200.0, err, sizeof err)); /* 20048 px wide */
    assert_non_null(strstr(err, "expected at most 16384 px"));
    assert_null(render_begin(NULL, 20.0, err, sizeof err));
    assert_non_null(strstr(err, "no world"));
    /* NULL handles are ignored */
    render_path(NULL, NULL, 0, 0, NULL);
    render_robot(NULL, 0, 0, 0, 0);
    render_mark_collision(NULL, 0, 0);
    render_frame_reset(NULL);
    render_end(NULL);
    assert_int_equal(render_save_png(NULL, "x.png", err, sizeof err), -1);
    world_free(&w);
}

static void test_pixels(void **state)
{
    (void)state;
    world_t w;
    test_world(&w);
    char err[WORLD_ERR_MAX] = "";
    render_t *r = render_begin(&w, 20.0, err, sizeof err);
    assert_non_null(r);
    double xy[] = {1.0, 7.5, 9.0, 7.5};
    render_path(r, xy, 2, 1, "r2 custom");
    double xy0[] = {9.5, 0.5, 9.5, 4.5};
    render_path(r, xy0, 2, 0, NULL);
    render_mark_collision(r, 3.0, 6.0);
    char p[512];
    tmp_path(p, sizeof p, "pixels.png");
    assert_int_equal(render_save_png(r, p, err, sizeof err), 0);
    image_t im;
    load(&im, p);
    /* obstacles dark, free space light */
    assert_true(lum(pixel_at(&im, r, 5.0, 2.0)) < 0.35);  /* on the wall */
    assert_true(lum(pixel_at(&im, r, 3.5, 2.0)) < 0.35);
    assert_true(lum(pixel_at(&im, r, 5.0, 5.0)) < 0.35);  /* inside the box */
    assert_true(lum(pixel_at(&im, r, 8.0, 6.5)) < 0.35);  /* inside the circle */
    assert_true(lum(pixel_at(&im, r, 2.5, 4.5)) > 0.9);   /* free */
    assert_true(lum(pixel_at(&im, r, 6.5, 3.5)) > 0.9);
    assert_true(lum(pixel_at(&im, r, 5.3, 2.3)) > 0.9);   /* just off the wall */
    /* the paths in their robots' colours */
    assert_colour(pixel_at(&im, r, 5.3, 7.5), render_robot_colour(1), 0.08);
    assert_colour(pixel_at(&im, r, 9.5, 3.3), render_robot_colour(0), 0.08);
    assert_true(render_robot_colour(0).b > render_robot_colour(0).r);
    /* the collision mark: red on its rim, white inside */
    double cx, cy;
    render_to_px(r, 3.0, 6.0, &cx, &cy);
    render_rgb red = pixel(&im, cx + 6.0, cy); /* radius max(0.12 m, 6 px), 2 px wide */
    assert_true(red.r > 0.7 && red.g < 0.3 && red.b < 0.3);
    assert_true(lum(pixel(&im, cx + 0.5, cy + 0.5)) > 0.9);
    /* the margin is grey, and y is up: the world's top row is near the image's top */
    assert_colour(pixel(&im, 2, 2), (render_rgb){0.9, 0.9, 0.9}, 0.02);
    double tx, ty, bx, by;
    render_to_px(r, 0.0, 8.0, &tx, &ty);
    render_to_px(r, 0.0, 0.0, &bx, &by);
    assert_near(ty, RENDER_MARGIN_PX, 1e-9);
    assert_near(by, RENDER_MARGIN_PX + 160, 1e-9);
    assert_near(tx, RENDER_MARGIN_PX, 1e-9);
    unload(&im);

    /* a reset frame is the bare world again */
    render_frame_reset(r);
    tmp_path(p, sizeof p, "reset.png");
    assert_int_equal(render_save_png(r, p, err, sizeof err), 0);
    load(&im, p);
    assert_true(lum(pixel_at(&im, r, 5.3, 7.5)) > 0.9);
    unload(&im);
    render_end(r);
    world_free(&w);
}

static void test_robot_and_sensors(void **state)
{
    (void)state;
    world_t w;
    test_world(&w);
    char err[WORLD_ERR_MAX] = "";
    render_t *r = render_begin(&w, 40.0, err, sizeof err);
    assert_non_null(r);
    render_start_goal(r, 0);
    render_robot(r, 1, 3.0, 6.0, M_PI / 2); /* facing north */
    /* robot 1's sonars all echo at 1 m */
    const hal_robot_desc *d = &w.robot[1].desc;
    hal_frame f;
    hal_frame_clear(&f, d);
    for (int i = 0; i < d->n_sensors; i++) {
        f.range[i] = d->sensor[i].kind == HAL_SONAR ? 1.0 : HAL_NO_ECHO;
    }
    render_sensors(r, 1, 3.0, 6.0, M_PI / 2, &f);
    char p[512];
    tmp_path(p, sizeof p, "robot.png");
    assert_int_equal(render_save_png(r, p, err, sizeof err), 0);
    image_t im;
    load(&im, p);
    /* the footprint is tinted with the robot's colour */
    render_rgb body = pixel_at(&im, r, 2.9, 5.9);
    assert_true(lum(body) < 0.95 && body.r > body.b);
    /* the goal's X centre in robot 0's colour */
    assert_colour(pixel_at(&im, r, 9.0, 7.0), render_robot_colour(0), 0.08);
    /* the start dot */
    assert_colour(pixel_at(&im, r, 1.0, 1.0), render_robot_colour(0), 0.1);
    /* the forward sonar cone tints the space ahead, nothing behind the echo */
    render_rgb ahead = pixel_at(&im, r, 3.05, 6.0 + 0.8);
    assert_true(lum(ahead) < 0.97);
    assert_true(lum(pixel_at(&im, r, 3.05, 6.0 + 1.9)) > 0.97);
    unload(&im);
    render_end(r);
    world_free(&w);
}

static void test_unwritable(void **state)
{
    (void)state;
    world_t w;
    test_world(&w);
    char err[WORLD_ERR_MAX] = "";
    render_t *r = render_begin(&w, 10.0, err, sizeof err);
    assert_non_null(r);
    /* in a directory of its own */
    char dir[512], p[600];
    tmp_path(dir, sizeof dir, "unwritable");
    assert_int_equal(mkdir(dir, 0755), 0);
    /* no such directory: nothing can be created */
    snprintf(p, sizeof p, "%s/no-such-dir/x.png", dir);
    assert_int_equal(render_save_png(r, p, err, sizeof err), -1);
    assert_non_null(strstr(err, "no-such-dir/x.png: cannot create the file: no directory"));
    /* the name is a directory: refused, nothing made */
    snprintf(p, sizeof p, "%s/adir", dir);
    assert_int_equal(mkdir(p, 0755), 0);
    assert_int_equal(render_save_png(r, p, err, sizeof err), -1);
    assert_non_null(strstr(err, "adir: is a directory; expected a file"));
    assert_int_equal(count_entries(dir), 1); /* only adir */
    assert_int_equal(count_entries(p), 0);
    rmdir(p);
    /* frames: index out of range */
    assert_int_equal(render_save_frame(r, dir, 100000, err, sizeof err), -1);
    assert_non_null(strstr(err, "expected 0..99999"));
    assert_int_equal(render_save_frame(r, dir, 7, err, sizeof err), 0);
    snprintf(p, sizeof p, "%s/frame-00007.png", dir);
    assert_int_equal(access(p, R_OK), 0);
    unlink(p);
    render_end(r);
    world_free(&w);
}

static void test_run_args(void **state)
{
    (void)state;
    render_run_t rr = RENDER_RUN_INIT;
    assert_int_equal(render_run_arg(&rr, "--world", "x"), 0);
    assert_int_equal(render_run_arg(&rr, "--png", "a.png"), 1);
    assert_string_equal(rr.png, "a.png");
    assert_int_equal(render_run_arg(&rr, "--frames", NULL), -1);
    assert_int_equal(render_run_arg(&rr, "--frame-every", "0"), -1);
    assert_int_equal(render_run_arg(&rr, "--frame-every", "5x"), -1);
    assert_int_equal(render_run_arg(&rr, "--frame-every", "5"), 1);
    assert_int_equal(rr.frame_every, 5);
    assert_int_equal(render_run_arg(&rr, "--px-per-m", "0"), -1);
    assert_int_equal(render_run_arg(&rr, "--px-per-m", "25"), 1);
    assert_near(rr.px_per_m, 25.0, 0.0);
    assert_int_equal(render_run_arg(&rr, "--frame-sensors", "all"), 1);
    /* nothing asked: the hook does nothing */
    render_run_t none = RENDER_RUN_INIT;
    render_run_step(&none, NULL);
    assert_int_equal(render_run_end(&none, NULL), 0);
}

/* Drive the crossing world's four robots with the demonstration seeker for
 * 25 steps, frames every 10: frames at steps 0, 10, 20 and the end. */
static void test_run_hook_frames(void **state)
{
    (void)state;
    world_t w;
    char err[WORLD_ERR_MAX];
    assert_int_equal(world_builtin(&w, "crossing", err, sizeof err), 0);
    sim_t *s = sim_create(&w, 1, NULL);
    assert_non_null(s);
    char dir[512], png[512];
    tmp_path(dir, sizeof dir, "frames");
    tmp_path(png, sizeof png, "run.png");
    render_run_t rr = RENDER_RUN_INIT;
    assert_int_equal(render_run_arg(&rr, "--frames", dir), 1);
    assert_int_equal(render_run_arg(&rr, "--png", png), 1);
    assert_int_equal(render_run_arg(&rr, "--frame-every", "10"), 1);
    assert_int_equal(render_run_arg(&rr, "--px-per-m", "20"), 1);
    assert_int_equal(render_run_arg(&rr, "--frame-sensors", "r1"), 1);
    for (int k = 0; k < 25; k++) {
        render_run_step(&rr, s);
        for (int i = 0; i < sim_n_robots(s); i++) {
            hal_frame f;
            sim_frame(s, i, &f);
            const world_robot *wr = sim_robot(s, i);
            hal_cmd c = sim_demo_control(&wr->desc, &f, wr->goal_x, wr->goal_y, NULL);
            sim_set_cmd(s, i, &c);
        }
        sim_step(s, 0.1);
    }
    assert_int_equal(render_run_end(&rr, s), 0);
    assert_null(rr.st);
    assert_int_equal(count_entries(dir), 4);
    char p[600];
    for (int k = 0; k < 4; k++) {
        snprintf(p, sizeof p, "%s/frame-%05d.png", dir, k);
        image_t im;
        load(&im, p);
        assert_int_equal(im.w, 2 * RENDER_MARGIN_PX + 240 + RENDER_LEGEND_PX);
        unload(&im);
    }
    /* the final picture: robot 0's trajectory runs east along y = 5.6 */
    image_t im;
    load(&im, png);
    assert_int_equal(im.h, 2 * RENDER_MARGIN_PX + 240);
    double px = RENDER_MARGIN_PX + 1.1 * 20.0, py = RENDER_MARGIN_PX + (12.0 - 5.6) * 20.0;
    render_rgb c = pixel(&im, px, py);
    assert_true(fabs(c.r - render_robot_colour(0).r) < 0.15 &&
                fabs(c.b - render_robot_colour(0).b) < 0.15);
    unload(&im);
    sim_destroy(s);
    world_free(&w);
}

/* A robot driven into a box: its collision is marked in red. */
static void test_run_hook_collision(void **state)
{
    (void)state;
    world_t w;
    char err[WORLD_ERR_MAX];
    const char *text = "world bump\nbounds 6 3\nbox 3.5 1.5 1 2.4\n"
                       "robot r1 pioneer2dx 1 1.5 0 goal 5 1.5\n";
    assert_int_equal(world_parse(&w, text, "bump", err, sizeof err), 0);
    sim_t *s = sim_create(&w, 1, NULL);
    assert_non_null(s);
    char png[512];
    tmp_path(png, sizeof png, "bump.png");
    render_run_t rr = RENDER_RUN_INIT;
    assert_int_equal(render_run_arg(&rr, "--png", png), 1);
    hal_cmd go = {0.4, 0.0};
    for (int k = 0; k < 80; k++) {
        render_run_step(&rr, s);
        sim_set_cmd(s, 0, &go);
        sim_step(s, 0.1);
    }
    assert_true(sim_collisions(s, 0) >= 1);
    assert_int_equal(render_run_end(&rr, s), 0);
    image_t im;
    load(&im, png);
    int reds = 0;
    for (int y = 0; y < im.h; y++) {
        for (int x = 0; x < im.w; x++) {
            render_rgb c = pixel(&im, x + 0.5, y + 0.5);
            reds += c.r > 0.7 && c.g < 0.25 && c.b < 0.25;
        }
    }
    assert_true(reds > 10);
    unload(&im);
    /* an unwritable --png: the hook fails */
    render_run_t bad = RENDER_RUN_INIT;
    tmp_path(png, sizeof png, "no-such-dir/x.png");
    assert_int_equal(render_run_arg(&bad, "--png", png), 1);
    render_run_step(&bad, s);
    assert_int_equal(render_run_end(&bad, s), -1);
    /* an unknown robot for --frame-sensors */
    render_run_t who = RENDER_RUN_INIT;
    char dir[512];
    tmp_path(dir, sizeof dir, "who");
    assert_int_equal(render_run_arg(&who, "--frames", dir), 1);
    assert_int_equal(render_run_arg(&who, "--frame-sensors", "nobody"), 1);
    render_run_step(&who, s);
    assert_int_equal(render_run_end(&who, s), -1);
    sim_destroy(s);
    world_free(&w);
}

/* ./sim png, through its command function. */
static int png_cmd(int n, const char **args)
{
    char *argv[16];
    assert_true(n < 16);
    for (int i = 0; i < n; i++) {
        argv[i] = (char *)args[i];
    }
    argv[n] = NULL;
    return sim_cmd_png(n, argv);
}

static void test_sim_png_command(void **state)
{
    (void)state;
    char out[512], bad[512], missing[512];
    tmp_path(out, sizeof out, "u-trap.png");
    tmp_path(bad, sizeof bad, "bad.world");
    tmp_path(missing, sizeof missing, "no-such-dir/x.png");
    FILE *f = fopen(bad, "w");
    assert_non_null(f);
    fputs("world bad\nbounds 5 5\nbox 1 1 x 2\n", f);
    fclose(f);

    const char *help[] = {"png", "--help"};
    assert_int_equal(png_cmd(2, help), SIM_EXIT_OK);
    const char *no_out[] = {"png", "--world", "u-trap"};
    assert_int_equal(png_cmd(3, no_out), SIM_EXIT_USAGE);
    const char *no_val[] = {"png", "--world", "u-trap", "-o"};
    assert_int_equal(png_cmd(4, no_val), SIM_EXIT_USAGE);
    const char *bad_scale[] = {"png", "--world", "u-trap", "-o", out, "--px-per-m", "0"};
    assert_int_equal(png_cmd(7, bad_scale), SIM_EXIT_USAGE);
    const char *bad_radius[] = {"png", "--world", "u-trap", "-o", out, "--radius", "-1"};
    assert_int_equal(png_cmd(7, bad_radius), SIM_EXIT_USAGE);
    const char *unknown[] = {"png", "--world", "u-trap", "-o", out, "--bogus", "1"};
    assert_int_equal(png_cmd(7, unknown), SIM_EXIT_USAGE);
    const char *bad_world[] = {"png", "--world", bad, "-o", out};
    assert_int_equal(png_cmd(5, bad_world), SIM_EXIT_INPUT);
    const char *no_world[] = {"png", "--world", "no-such-world", "-o", out};
    assert_int_equal(png_cmd(5, no_world), SIM_EXIT_INPUT);
    const char *unwritable[] = {"png", "--world", "u-trap", "-o", missing};
    assert_int_equal(png_cmd(5, unwritable), SIM_EXIT_IO);
    assert_int_equal(access(out, F_OK), -1);

    const char *ok[] = {"png", "--world", "u-trap", "-o", out, "--px-per-m", "20"};
    assert_int_equal(png_cmd(7, ok), SIM_EXIT_OK);
    image_t im;
    load(&im, out);
    assert_int_equal(im.w, 2 * RENDER_MARGIN_PX + 240 + RENDER_LEGEND_PX);
    assert_int_equal(im.h, 2 * RENDER_MARGIN_PX + 200);
    /* the goal's X (6, 9) in robot 0's colour */
    render_rgb c = pixel(&im, RENDER_MARGIN_PX + 6 * 20, RENDER_MARGIN_PX + 1 * 20);
    assert_colour(c, render_robot_colour(0), 0.08);
    unload(&im);
    /* no robot fits: still a picture */
    const char *wide[] = {"png", "--world", "u-trap", "-o", out, "--radius", "4"};
    assert_int_equal(png_cmd(7, wide), SIM_EXIT_OK);
    unlink(out);
    unlink(bad);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_size_and_valid_png),
        cmocka_unit_test(test_bad_arguments),
        cmocka_unit_test(test_pixels),
        cmocka_unit_test(test_robot_and_sensors),
        cmocka_unit_test(test_unwritable),
        cmocka_unit_test(test_run_args),
        cmocka_unit_test(test_run_hook_frames),
        cmocka_unit_test(test_run_hook_collision),
        cmocka_unit_test(test_sim_png_command),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
