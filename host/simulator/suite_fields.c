/* suite_fields.c: the suite's families of posts, free-standing walls and
 * clutter (suite_fam.h). Lengths in metres; the travel runs along +x. */
#include "host/simulator/suite_fam.h"

/* A post radius, log-uniform on 5 mm .. 10 cm: thin posts are common. */
static double post_radius(gen_rng *g)
{
    return 0.005 * exp(gen_uni(g, 0.0, log(20.0)));
}

static int start_and_goal(world_t *w, gen_rng *g, const char *model)
{
    double h = w->height;
    double sx = gen_uni(g, 0.8, 1.2), gx = w->width - gen_uni(g, 0.8, 1.2);
    return gen_robot(w, "r1", model, sx, gen_uni(g, 1.5, h - 1.5), gen_uni(g, -60.0, 60.0), gx,
                       gen_uni(g, 1.5, h - 1.5));
}

/* A row of posts across x, every gap between neighbours in [gap, gap + 0.4]. */
static int post_row(world_t *w, gen_rng *g, double x, double gap)
{
    int rc = 0;
    double y = gen_uni(g, 0.0, gap);
    /* each post moves y on by more than gap: at most height / gap posts */
    while (y < w->height && rc == 0) {
        double r = post_radius(g);
        rc |= gen_circle(w, x + gen_uni(g, -0.1, 0.1), y, r);
        y += 2 * 0.1 + gen_uni(g, gap, gap + 0.4); /* 2 * 0.1: the largest radius */
    }
    return rc;
}

/* Posts on a jittered grid over x0..x1: neighbours keep at least gap. */
static int post_field(world_t *w, gen_rng *g, double x0, double x1, double gap)
{
    double pitch = gap + 2 * 0.1 + 2 * 0.15 + gen_uni(g, 0.0, 0.6), jit = 0.15;
    int rc = 0;
    for (double x = x0; x <= x1 && rc == 0; x += pitch) {
        for (double y = gen_uni(g, 0.3, pitch); y < w->height - 0.3 && rc == 0; y += pitch) {
            if (gen_uni(g, 0.0, 1.0) < 0.75) {
                rc |= gen_circle(w, x + gen_uni(g, -jit, jit), y + gen_uni(g, -jit, jit),
                                 post_radius(g));
            }
        }
    }
    return rc;
}

int suite_fam_posts(world_t *w, gen_rng *g)
{
    w->width = gen_uni(g, 9.0, 12.0);
    w->height = gen_uni(g, 6.0, 10.0);
    double gap = gen_uni(g, 0.8, 1.2);
    int rc;
    if (gen_uni(g, 0.0, 1.0) < 0.5) {
        int rows = gen_int(g, 1, 3);
        double span = w->width - 5.0;
        rc = 0;
        for (int i = 0; i < rows; i++) {
            rc |= post_row(w, g, 2.5 + span * (i + 0.5) / rows, gap);
        }
    } else {
        rc = post_field(w, g, 2.5, w->width - 2.5, gap);
    }
    return rc | start_and_goal(w, g, SUITE_PIONEER);
}

/* One wall near x: from the bottom, from the top, or standing free, with
 * at least 1 m open at one end; a thin box or a line, a little slanted. */
static int free_wall(world_t *w, gen_rng *g, double x)
{
    double h = w->height, open = gen_uni(g, 1.0, 2.0);
    double len = gen_uni(g, 2.0, h - open);
    double y0, y1;
    switch (gen_int(g, 0, 2)) {
    case 0: y0 = 0.0; y1 = len; break;
    case 1: y0 = h - len; y1 = h; break;
    default:
        len = fmin(len, h - 2 * open);
        len = fmax(len, 1.0);
        y0 = gen_uni(g, open, h - open - len);
        y1 = y0 + len;
        break;
    }
    double slant = gen_uni(g, -0.4, 0.4);
    if (gen_int(g, 0, 1)) {
        return gen_wall(w, x - slant / 2, y0, x + slant / 2, y1);
    }
    double t = gen_uni(g, 0.03, 0.15);
    double deg = atan2(slant, y1 - y0) * (-180.0 / M_PI);
    return gen_box(w, x, (y0 + y1) / 2, t, hypot(slant, y1 - y0), deg);
}

int suite_fam_walls(world_t *w, gen_rng *g)
{
    int n = gen_int(g, 1, 3);
    w->width = 4.0 + 2.4 * n + gen_uni(g, 0.0, 2.0);
    w->height = gen_uni(g, 6.0, 10.0);
    double step = (w->width - 5.0) / n;
    int rc = 0;
    for (int i = 0; i < n; i++) {
        rc |= free_wall(w, g, 2.5 + step * (i + 0.5));
    }
    return rc | start_and_goal(w, g, SUITE_PIONEER);
}

/* One obstacle within a circle of radius rb round (cx, cy): a post, a
 * turned box or a turned polygon of 3-7 corners. */
static int clutter_item(world_t *w, gen_rng *g, double cx, double cy, double rb)
{
    double kind = gen_uni(g, 0.0, 1.0), turn = gen_uni(g, 0.0, 180.0);
    if (kind < 0.3) {
        return gen_circle(w, cx, cy, fmin(rb, gen_uni(g, 0.005, rb)));
    }
    if (kind < 0.65) {
        double a = gen_uni(g, 0.3, 1.0) * rb, b = gen_uni(g, 0.3, 1.0) * rb;
        double s = rb / hypot(a, b); /* the corners on or within the circle */
        return gen_box(w, cx, cy, 2 * a * fmin(s, 1.0), 2 * b * fmin(s, 1.0), turn);
    }
    int n = gen_int(g, 3, 7);
    double xy[14], step = 360.0 / n;
    for (int i = 0; i < n; i++) {
        /* corners at least 0.4 of a step apart, radius 0.6..1 of rb */
        double a = (turn + step * (i + gen_uni(g, 0.0, 0.6))) * (M_PI / 180.0);
        double r = rb * gen_uni(g, 0.6, 1.0);
        xy[2 * i] = cx + r * cos(a);
        xy[2 * i + 1] = cy + r * sin(a);
    }
    return gen_polygon(w, xy, n);
}

/* Clutter for a robot of the given diameter: items on a jittered grid,
 * every two of them at least diameter + 0.25 m apart, none near the start
 * or the goal. */
static int clutter(world_t *w, gen_rng *g, const char *model, double diameter)
{
    w->width = gen_uni(g, 10.0, 13.0);
    w->height = gen_uni(g, 8.0, 11.0);
    int rc = start_and_goal(w, g, model);
    const world_robot *r = &w->robot[0];
    double rmax = 0.35, jit = 0.12;
    double pitch = 2 * rmax + 2 * jit * M_SQRT2 + diameter + 0.25 + gen_uni(g, 0.0, 0.5);
    double keep = r->desc.radius + rmax + 0.6;
    for (double x = 1.8; x < w->width - 1.8 && rc == 0; x += pitch) {
        double y0 = gen_uni(g, 0.0, pitch);
        for (double y = y0; y < w->height && rc == 0; y += pitch) {
            double cx = x + gen_uni(g, -jit, jit), cy = y + gen_uni(g, -jit, jit);
            if (gen_uni(g, 0.0, 1.0) < 0.15 || hypot(cx - r->x, cy - r->y) < keep ||
                hypot(cx - r->goal_x, cy - r->goal_y) < keep) {
                continue;
            }
            rc |= clutter_item(w, g, cx, cy, gen_uni(g, 0.1, rmax));
        }
    }
    return rc;
}

int suite_fam_clutter(world_t *w, gen_rng *g)
{
    return clutter(w, g, SUITE_PIONEER, 0.564);
}

int suite_fam_clutter_lm(world_t *w, gen_rng *g)
{
    return clutter(w, g, SUITE_LABMATE, 0.968);
}
