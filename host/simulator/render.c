/* render.c: pictures of worlds and runs with cairo (see render.h). */
#include "host/simulator/render.h"
#include "host/io/aw.h"
#include "host/io/num.h"

#include <cairo.h>
#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <png.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "host/simulator/path.h"

struct render {
    const world_t *w;
    double s;                 /* px per m */
    int width, height;
    cairo_matrix_t m;         /* world (m, y up) -> image (px, y down) */
    cairo_surface_t *bg;      /* the static world */
    cairo_surface_t *frame;   /* what is drawn now */
    cairo_t *cr;
    char (*label)[RENDER_LABEL_MAX]; /* per robot: the legend's text ("" = the name) */
    char caption[160];
};

static const render_rgb palette[8] = {
    {0.12, 0.47, 0.71}, /* blue */
    {1.00, 0.50, 0.05}, /* orange */
    {0.17, 0.63, 0.17}, /* green */
    {0.58, 0.40, 0.74}, /* purple */
    {0.55, 0.34, 0.29}, /* brown */
    {0.89, 0.47, 0.76}, /* pink */
    {0.74, 0.74, 0.13}, /* olive */
    {0.09, 0.75, 0.81}, /* cyan */
};

static int valid_robot(const render_t *r, int i)
{
    return r && i >= 0 && i < r->w->n_robots;
}

render_rgb render_robot_colour(int robot_index)
{
    if (robot_index < 0) {
        render_rgb grey = {0.5, 0.5, 0.5};
        return grey;
    }
    return palette[robot_index % 8];
}

static render_rgb colour_of(const render_t *r, int i)
{
    return valid_robot(r, i) ? render_robot_colour(i) : render_robot_colour(-1);
}

static void set_rgb(cairo_t *cr, render_rgb c, double alpha)
{
    cairo_set_source_rgba(cr, c.r, c.g, c.b, alpha);
}

__attribute__((format(printf, 3, 4))) static void set_err(char *err, size_t len,
                                                          const char *fmt, ...)
{
    if (err && len) {
        va_list ap;
        va_start(ap, fmt);
        vsnprintf(err, len, fmt, ap);
        va_end(ap);
    }
}

/* Line widths and sizes given in pixels, in the world's units. */
static double px(const render_t *r, double pixels)
{
    return pixels / r->s;
}

static void world_space(render_t *r)
{
    cairo_set_matrix(r->cr, &r->m);
}

static void image_space(render_t *r)
{
    cairo_identity_matrix(r->cr);
}

void render_to_px(const render_t *r, double x, double y, double *pxo, double *pyo)
{
    double u = x, v = y;
    if (r) {
        cairo_matrix_transform_point(&r->m, &u, &v);
    }
    if (pxo) {
        *pxo = u;
    }
    if (pyo) {
        *pyo = v;
    }
}

int render_width(const render_t *r)
{
    return r ? r->width : 0;
}

int render_height(const render_t *r)
{
    return r ? r->height : 0;
}

/* ---- the static world ---- */

static void obstacle_path(cairo_t *cr, const world_obj *o)
{
    geom_vec v[4];
    switch (o->kind) {
    case WORLD_BOX:
        geom_box_corners(o->c.x, o->c.y, o->w, o->h, o->deg, v);
        cairo_move_to(cr, v[0].x, v[0].y);
        for (int k = 1; k < 4; k++) {
            cairo_line_to(cr, v[k].x, v[k].y);
        }
        cairo_close_path(cr);
        break;
    case WORLD_POLYGON:
        cairo_move_to(cr, o->v[0].x, o->v[0].y);
        for (int k = 1; k < o->n; k++) {
            cairo_line_to(cr, o->v[k].x, o->v[k].y);
        }
        cairo_close_path(cr);
        break;
    case WORLD_CIRCLE:
        cairo_new_sub_path(cr);
        cairo_arc(cr, o->c.x, o->c.y, o->r, 0.0, 2.0 * M_PI);
        cairo_close_path(cr);
        break;
    default:
        break;
    }
}

static double label_step(double s)
{
    static const double steps[] = {1, 2, 5, 10, 20, 50, 100, 200, 500, 1000};
    for (size_t i = 0; i < sizeof steps / sizeof steps[0]; i++) {
        if (steps[i] * s >= 28.0) {
            return steps[i];
        }
    }
    return 1000.0;
}

static void draw_world(render_t *r)
{
    cairo_t *cr = r->cr;
    const world_t *w = r->w;
    double x0, y0, x1, y1; /* the bounds in pixels */
    render_to_px(r, 0.0, w->height, &x0, &y0);
    render_to_px(r, w->width, 0.0, &x1, &y1);

    image_space(r);
    cairo_set_source_rgb(cr, 0.90, 0.90, 0.90);
    cairo_paint(cr);
    cairo_set_source_rgb(cr, 1.0, 1.0, 1.0);
    cairo_rectangle(cr, x0, y0, x1 - x0, y1 - y0);
    cairo_fill(cr);

    /* the grid, on pixel centres so that 1 px lines stay crisp */
    cairo_set_line_width(cr, 1.0);
    for (int pass = 0; pass < 2; pass++) {
        if (pass == 0) {
            cairo_set_source_rgb(cr, 0.90, 0.90, 0.92);
        } else {
            cairo_set_source_rgb(cr, 0.80, 0.80, 0.84);
        }
        for (int k = 1; k < w->width; k++) {
            if ((k % 5 == 0) != (pass == 1)) {
                continue;
            }
            double gx = floor(x0 + k * r->s) + 0.5;
            cairo_move_to(cr, gx, y0);
            cairo_line_to(cr, gx, y1);
        }
        for (int k = 1; k < w->height; k++) {
            if ((k % 5 == 0) != (pass == 1)) {
                continue;
            }
            double gy = floor(y1 - k * r->s) + 0.5;
            cairo_move_to(cr, x0, gy);
            cairo_line_to(cr, x1, gy);
        }
        cairo_stroke(cr);
    }

    /* metre labels in the margin */
    cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
    cairo_set_font_size(cr, 10.0);
    cairo_set_source_rgb(cr, 0.35, 0.35, 0.35);
    double st = label_step(r->s);
    char t[32];
    for (double k = 0.0; k <= w->width + 1e-9; k += st) {
        cairo_text_extents_t e;
        snprintf(t, sizeof t, "%g", k);
        cairo_text_extents(cr, t, &e);
        cairo_move_to(cr, x0 + k * r->s - e.x_advance / 2.0, y1 + 14.0);
        cairo_show_text(cr, t);
    }
    for (double k = 0.0; k <= w->height + 1e-9; k += st) {
        cairo_text_extents_t e;
        snprintf(t, sizeof t, "%g", k);
        cairo_text_extents(cr, t, &e);
        cairo_move_to(cr, x0 - 4.0 - e.x_advance, y1 - k * r->s + 4.0);
        cairo_show_text(cr, t);
    }

    /* obstacles */
    world_space(r);
    cairo_set_fill_rule(cr, CAIRO_FILL_RULE_WINDING);
    cairo_set_source_rgb(cr, 0.30, 0.30, 0.33);
    for (int i = 0; i < w->n_obj; i++) {
        if (w->obj[i].kind != WORLD_WALL) {
            obstacle_path(cr, &w->obj[i]);
        }
    }
    cairo_fill_preserve(cr);
    cairo_set_line_width(cr, px(r, 1.0));
    cairo_stroke(cr);
    cairo_set_source_rgb(cr, 0.20, 0.20, 0.22);
    cairo_set_line_width(cr, fmax(px(r, 3.0), 0.04));
    cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
    for (int i = 0; i < w->n_obj; i++) {
        if (w->obj[i].kind == WORLD_WALL) {
            cairo_move_to(cr, w->obj[i].a.x, w->obj[i].a.y);
            cairo_line_to(cr, w->obj[i].b.x, w->obj[i].b.y);
        }
    }
    cairo_stroke(cr);

    /* the bounds */
    image_space(r);
    cairo_set_source_rgb(cr, 0.0, 0.0, 0.0);
    cairo_set_line_width(cr, 2.0);
    cairo_rectangle(cr, x0, y0, x1 - x0, y1 - y0);
    cairo_stroke(cr);
}

render_t *render_begin(const world_t *w, double px_per_m, char *err, size_t err_len)
{
    if (!w || !(w->width > 0.0) || !(w->height > 0.0)) {
        set_err(err, err_len, "render:0: no world or empty bounds; expected a valid world");
        return NULL;
    }
    if (!(px_per_m >= RENDER_MIN_SCALE && px_per_m <= RENDER_MAX_SCALE)) {
        set_err(err, err_len, "render:0: scale %g px/m is out of range; expected %g..%g px/m",
                px_per_m, RENDER_MIN_SCALE, RENDER_MAX_SCALE);
        return NULL;
    }
    double wd = ceil(w->width * px_per_m) + 2 * RENDER_MARGIN_PX +
                (w->n_robots > 0 ? RENDER_LEGEND_PX : 0);
    double ht = ceil(w->height * px_per_m) + 2 * RENDER_MARGIN_PX;
    if (wd > RENDER_MAX_PX || ht > RENDER_MAX_PX || wd * ht > RENDER_MAX_PIXELS) {
        set_err(err, err_len, "render:0: at %g px/m the image would be %.0f x %.0f px; expected at "
                              "most %d px a side and %d Mpx (a smaller scale)",
                px_per_m, wd, ht, RENDER_MAX_PX, RENDER_MAX_PIXELS >> 20);
        return NULL;
    }
    render_t *r = calloc(1, sizeof *r);
    if (!r) {
        set_err(err, err_len, "render:0: out of memory; expected a smaller picture");
        return NULL;
    }
    r->w = w;
    r->s = px_per_m;
    r->width = (int)wd;
    r->height = (int)ht;
    cairo_matrix_init(&r->m, px_per_m, 0.0, 0.0, -px_per_m, RENDER_MARGIN_PX,
                      RENDER_MARGIN_PX + ceil(w->height * px_per_m));
    r->label = calloc((size_t)(w->n_robots > 0 ? w->n_robots : 1), sizeof *r->label);
    r->bg = cairo_image_surface_create(CAIRO_FORMAT_RGB24, r->width, r->height);
    r->frame = cairo_image_surface_create(CAIRO_FORMAT_RGB24, r->width, r->height);
    if (!r->label || cairo_surface_status(r->bg) != CAIRO_STATUS_SUCCESS ||
        cairo_surface_status(r->frame) != CAIRO_STATUS_SUCCESS) {
        set_err(err, err_len, "render:0: out of memory; expected a smaller picture");
        render_end(r);
        return NULL;
    }
    r->cr = cairo_create(r->bg);
    draw_world(r);
    cairo_destroy(r->cr);
    cairo_surface_flush(r->bg);
    r->cr = cairo_create(r->frame);
    if (cairo_status(r->cr) != CAIRO_STATUS_SUCCESS) {
        set_err(err, err_len, "render:0: out of memory; expected a smaller picture");
        render_end(r);
        return NULL;
    }
    render_frame_reset(r);
    return r;
}

void render_end(render_t *r)
{
    if (!r) {
        return;
    }
    if (r->cr) {
        cairo_destroy(r->cr);
    }
    if (r->bg) {
        cairo_surface_destroy(r->bg);
    }
    if (r->frame) {
        cairo_surface_destroy(r->frame);
    }
    free(r->label);
    free(r);
}

void render_frame_reset(render_t *r)
{
    if (!r) {
        return;
    }
    cairo_t *cr = r->cr;
    image_space(r);
    cairo_set_operator(cr, CAIRO_OPERATOR_SOURCE);
    cairo_set_source_surface(cr, r->bg, 0.0, 0.0);
    cairo_paint(cr);
    cairo_set_operator(cr, CAIRO_OPERATOR_OVER);
    cairo_set_dash(cr, NULL, 0, 0.0);
    for (int i = 0; i < r->w->n_robots; i++) {
        r->label[i][0] = '\0';
    }
    r->caption[0] = '\0';
}

/* ---- drawing on the frame ---- */

static void set_label(render_t *r, int i, const char *label)
{
    if (valid_robot(r, i) && label) {
        snprintf(r->label[i], RENDER_LABEL_MAX, "%s", label);
    }
}

void render_label(render_t *r, int robot_index, const char *label)
{
    if (valid_robot(r, robot_index)) {
        snprintf(r->label[robot_index], RENDER_LABEL_MAX, "%s", label ? label : "");
    }
}

static void draw_path(render_t *r, const double *xy, int n, int i, const char *label, int dashed)
{
    if (!r || !xy || n < 1) {
        return;
    }
    set_label(r, i, label);
    cairo_t *cr = r->cr;
    world_space(r);
    int started = 0;
    for (int k = 0; k < n; k++) {
        double x = xy[2 * k], y = xy[2 * k + 1];
        if (!isfinite(x) || !isfinite(y)) {
            continue;
        }
        if (!started) {
            cairo_move_to(cr, x, y);
            started = 1;
        } else {
            cairo_line_to(cr, x, y);
        }
    }
    if (!started) {
        return;
    }
    set_rgb(cr, colour_of(r, i), dashed ? 0.85 : 1.0);
    cairo_set_line_width(cr, px(r, 2.0));
    cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
    cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
    if (dashed) {
        double d[2] = {px(r, 8.0), px(r, 5.0)};
        cairo_set_dash(cr, d, 2, 0.0);
        cairo_set_line_cap(cr, CAIRO_LINE_CAP_BUTT);
    }
    cairo_stroke(cr);
    cairo_set_dash(cr, NULL, 0, 0.0);
}

void render_path(render_t *r, const double *xy, int n, int robot_index, const char *label)
{
    draw_path(r, xy, n, robot_index, label, 0);
}

void render_path_dashed(render_t *r, const double *xy, int n, int robot_index, const char *label)
{
    draw_path(r, xy, n, robot_index, label, 1);
}

void render_start_goal(render_t *r, int i)
{
    if (!valid_robot(r, i)) {
        return;
    }
    const world_robot *wr = &r->w->robot[i];
    cairo_t *cr = r->cr;
    render_rgb c = colour_of(r, i);
    world_space(r);
    cairo_new_path(cr);
    cairo_arc(cr, wr->x, wr->y, fmax(0.07, px(r, 3.0)), 0.0, 2.0 * M_PI);
    set_rgb(cr, c, 1.0);
    cairo_fill_preserve(cr);
    cairo_set_source_rgb(cr, 0.0, 0.0, 0.0);
    cairo_set_line_width(cr, px(r, 1.0));
    cairo_stroke(cr);
    double h = fmax(0.15, px(r, 6.0));
    cairo_move_to(cr, wr->goal_x - h, wr->goal_y - h);
    cairo_line_to(cr, wr->goal_x + h, wr->goal_y + h);
    cairo_move_to(cr, wr->goal_x - h, wr->goal_y + h);
    cairo_line_to(cr, wr->goal_x + h, wr->goal_y - h);
    cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
    cairo_set_line_width(cr, px(r, 3.0));
    set_rgb(cr, c, 1.0);
    cairo_stroke(cr);
}

/* Distance from the robot's centre to its outline along angle a (robot
 * frame). */
static double outline_dist(const hal_robot_desc *d, double a)
{
    if (d->n_footprint < 3) {
        return d->radius;
    }
    double ux = cos(a), uy = sin(a), best = d->radius;
    for (int k = 0; k < d->n_footprint; k++) {
        const double *p = d->footprint[k], *q = d->footprint[(k + 1) % d->n_footprint];
        double ex = q[0] - p[0], ey = q[1] - p[1];
        double den = ux * ey - uy * ex;
        if (fabs(den) < 1e-12) {
            continue;
        }
        double t = (p[0] * ey - p[1] * ex) / den;     /* along the ray */
        double sp = (p[0] * uy - p[1] * ux) / den;    /* along the edge */
        if (t > 0.0 && sp >= -1e-9 && sp <= 1.0 + 1e-9 && t < best) {
            best = t;
        }
    }
    return best;
}

void render_robot(render_t *r, int i, double x, double y, double theta)
{
    if (!valid_robot(r, i) || !isfinite(x) || !isfinite(y) || !isfinite(theta)) {
        return;
    }
    const hal_robot_desc *d = &r->w->robot[i].desc;
    cairo_t *cr = r->cr;
    render_rgb c = colour_of(r, i);
    world_space(r);
    cairo_new_path(cr);
    if (d->n_footprint >= 3) {
        geom_vec v[HAL_MAX_FOOTPRINT];
        geom_transform((const double(*)[2])d->footprint, d->n_footprint, x, y, theta, v);
        cairo_move_to(cr, v[0].x, v[0].y);
        for (int k = 1; k < d->n_footprint; k++) {
            cairo_line_to(cr, v[k].x, v[k].y);
        }
        cairo_close_path(cr);
    } else {
        cairo_arc(cr, x, y, d->radius, 0.0, 2.0 * M_PI);
    }
    set_rgb(cr, c, 0.40);
    cairo_fill_preserve(cr);
    cairo_set_source_rgb(cr, 0.6 * c.r, 0.6 * c.g, 0.6 * c.b);
    cairo_set_line_width(cr, px(r, 1.5));
    cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
    cairo_stroke(cr);
    double f = outline_dist(d, 0.0);
    cairo_move_to(cr, x, y);
    cairo_line_to(cr, x + f * cos(theta), y + f * sin(theta));
    cairo_set_line_width(cr, px(r, 2.0));
    cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
    cairo_stroke(cr);
    cairo_arc(cr, x, y, px(r, 2.0), 0.0, 2.0 * M_PI);
    cairo_fill(cr);
}

void render_mark_collision(render_t *r, double x, double y)
{
    if (!r || !isfinite(x) || !isfinite(y)) {
        return;
    }
    cairo_t *cr = r->cr;
    world_space(r);
    cairo_new_path(cr);
    cairo_arc(cr, x, y, fmax(0.12, px(r, 6.0)), 0.0, 2.0 * M_PI);
    cairo_set_source_rgb(cr, 0.86, 0.08, 0.08);
    cairo_set_line_width(cr, px(r, 2.0));
    cairo_stroke(cr);
}

void render_sensors(render_t *r, int i, double x, double y, double theta, const hal_frame *f)
{
    if (!valid_robot(r, i) || !f) {
        return;
    }
    const hal_robot_desc *d = &r->w->robot[i].desc;
    cairo_t *cr = r->cr;
    render_rgb c = colour_of(r, i);
    double cs = cos(theta), sn = sin(theta);
    int n_scan = 0;
    world_space(r);
    cairo_set_line_width(cr, px(r, 1.0));
    for (int k = 0; k < d->n_sensors; k++) {
        const hal_sensor_desc *sd = &d->sensor[k];
        double sx = x + cs * sd->x - sn * sd->y, sy = y + sn * sd->x + cs * sd->y;
        double axis = theta + sd->heading;
        if (sd->kind == HAL_LASER) {
            int n = sd->n_beams;
            if (n_scan + n > HAL_MAX_SCAN) {
                n = HAL_MAX_SCAN - n_scan;
            }
            int full = fabs(sd->beam - 2.0 * M_PI) < 1e-9;
            double step = n > 1 ? (full ? sd->beam / n : sd->beam / (n - 1)) : 0.0;
            set_rgb(cr, c, 0.45);
            for (int b = 0; b < n && n_scan + b < f->n_scan; b++) {
                double rg = f->scan[n_scan + b];
                if (hal_no_echo(rg)) {
                    continue;
                }
                double a = n > 1 ? axis - 0.5 * sd->beam + step * b : axis;
                cairo_move_to(cr, sx, sy);
                cairo_line_to(cr, sx + rg * cos(a), sy + rg * sin(a));
            }
            cairo_stroke(cr);
            n_scan += n;
            continue;
        }
        if ((sd->kind != HAL_SONAR && sd->kind != HAL_IR) || k >= f->n_ranges) {
            continue;
        }
        double rg = f->range[k];
        int echo = !hal_no_echo(rg);
        double len = echo ? rg : sd->range_max;
        if (!(len > 0.0) || !isfinite(len)) {
            continue;
        }
        double half = 0.5 * sd->beam;
        cairo_new_path(cr);
        cairo_move_to(cr, sx, sy);
        if (half > 1e-4) {
            cairo_arc(cr, sx, sy, len, axis - half, axis + half);
        } else {
            cairo_line_to(cr, sx + len * cos(axis), sy + len * sin(axis));
        }
        cairo_close_path(cr);
        set_rgb(cr, c, echo ? 0.22 : 0.07);
        cairo_fill_preserve(cr);
        set_rgb(cr, c, echo ? 0.55 : 0.15);
        cairo_stroke(cr);
        if (echo && half > 1e-4) {
            cairo_new_path(cr);
            cairo_arc(cr, sx, sy, len, axis - half, axis + half);
            set_rgb(cr, c, 1.0);
            cairo_set_line_width(cr, px(r, 2.0));
            cairo_stroke(cr);
            cairo_set_line_width(cr, px(r, 1.0));
        }
    }
}

void render_caption(render_t *r, const char *text)
{
    if (r) {
        snprintf(r->caption, sizeof r->caption, "%s", text ? text : "");
    }
}

/* ---- overlays and saving ---- */

static void draw_overlays(render_t *r)
{
    cairo_t *cr = r->cr;
    const world_t *w = r->w;
    image_space(r);
    cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
    if (r->caption[0]) {
        cairo_set_font_size(cr, 12.0);
        cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
        cairo_move_to(cr, RENDER_MARGIN_PX, RENDER_MARGIN_PX - 8.0);
        cairo_show_text(cr, r->caption);
    }
    if (w->n_robots < 1) {
        return;
    }
    /* the legend: a column right of the world */
    const double row = 16.0, pad = 6.0, swatch = 18.0;
    double bx = r->width - RENDER_LEGEND_PX, by = RENDER_MARGIN_PX;
    double bw = RENDER_LEGEND_PX - RENDER_MARGIN_PX / 2.0, avail = bw - 2.0 * pad - swatch - 6.0;
    int rows = w->n_robots;
    int fit = (int)((r->height - 2.0 * RENDER_MARGIN_PX - 2.0 * pad) / row);
    if (fit < 1) {
        return;
    }
    int more = 0;
    if (rows > fit) {
        rows = fit;
        more = w->n_robots - (fit - 1);
    }
    double bh = 2.0 * pad + rows * row;
    cairo_rectangle(cr, floor(bx) + 0.5, floor(by) + 0.5, floor(bw), ceil(bh));
    cairo_set_source_rgb(cr, 1.0, 1.0, 1.0);
    cairo_fill_preserve(cr);
    cairo_set_source_rgb(cr, 0.5, 0.5, 0.5);
    cairo_set_line_width(cr, 1.0);
    cairo_stroke(cr);
    cairo_set_font_size(cr, 11.0);
    char line[RENDER_LABEL_MAX + 32];
    for (int i = 0; i < rows; i++) {
        double yy = by + pad + row * i + row / 2.0;
        if (more && i == rows - 1) {
            snprintf(line, sizeof line, "... and %d more", more);
        } else {
            snprintf(line, sizeof line, "%s", r->label[i][0] ? r->label[i] : w->robot[i].name);
            set_rgb(cr, render_robot_colour(i), 1.0);
            cairo_set_line_width(cr, 3.0);
            cairo_move_to(cr, bx + pad, floor(yy) + 0.5);
            cairo_line_to(cr, bx + pad + swatch, floor(yy) + 0.5);
            cairo_stroke(cr);
        }
        /* too wide: shorten, ending in ".." */
        cairo_text_extents_t e;
        cairo_text_extents(cr, line, &e);
        size_t len = strlen(line);
        while (e.x_advance > avail && len > 2) {
            len--;
            line[len - 2] = '.';
            line[len - 1] = '.';
            line[len] = '\0';
            cairo_text_extents(cr, line, &e);
        }
        cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
        cairo_move_to(cr, bx + pad + swatch + 6.0, yy + 4.0);
        cairo_show_text(cr, line);
    }
}

/* libpng's bytes, gathered in big pieces for the atomic writer's stream
 * (which keeps the errno of a failed write). */
typedef struct {
    FILE *f;
    int err;
    size_t n;
    unsigned char buf[65536];
} png_out;

static int flush_out(png_out *o)
{
    if (o->n > 0 && fwrite(o->buf, 1, o->n, o->f) != o->n) {
        o->err = errno;
        return -1;
    }
    o->n = 0;
    return 0;
}

static void png_write_cb(png_structp p, png_bytep data, png_size_t len)
{
    png_out *o = png_get_io_ptr(p);
    while (len > 0) {
        size_t room = sizeof o->buf - o->n;
        size_t k = len < room ? len : room;
        memcpy(o->buf + o->n, data, k);
        o->n += k;
        data += k;
        len -= k;
        if (o->n == sizeof o->buf && flush_out(o) != 0) {
            png_error(p, "write failed");
        }
    }
}

static void png_flush_cb(png_structp p)
{
    (void)p;
}

static void png_error_cb(png_structp p, png_const_charp msg)
{
    (void)msg;
    png_longjmp(p, 1);
}

static void png_warning_cb(png_structp p, png_const_charp msg)
{
    (void)p;
    (void)msg;
}

/* The surface (CAIRO_FORMAT_RGB24: 0xXXRRGGBB words) as an 8-bit RGB PNG.
 * fast: zlib level 3 and the "up" filter (frames: about 3 times faster
 * than the default), else level 6 and adaptive filters (smaller). */
static int write_png(cairo_surface_t *sf, png_out *o, int fast)
{
    int w = cairo_image_surface_get_width(sf), h = cairo_image_surface_get_height(sf);
    int stride = cairo_image_surface_get_stride(sf);
    unsigned char *data = cairo_image_surface_get_data(sf);
    png_structp p = png_create_write_struct(PNG_LIBPNG_VER_STRING, NULL, png_error_cb,
                                            png_warning_cb);
    if (!p) {
        o->err = ENOMEM;
        return -1;
    }
    png_infop info = png_create_info_struct(p);
    if (!info || setjmp(png_jmpbuf(p))) {
        png_destroy_write_struct(&p, info ? &info : NULL);
        if (!o->err) {
            o->err = ENOMEM;
        }
        return -1;
    }
    png_set_write_fn(p, o, png_write_cb, png_flush_cb);
    png_set_IHDR(p, info, (png_uint_32)w, (png_uint_32)h, 8, PNG_COLOR_TYPE_RGB,
                 PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
    png_set_compression_level(p, fast ? 3 : 6);
    png_set_filter(p, PNG_FILTER_TYPE_BASE, fast ? PNG_FILTER_UP : PNG_ALL_FILTERS);
    png_write_info(p, info);
#if __BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__
    png_set_filler(p, 0, PNG_FILLER_AFTER); /* memory B G R X: drop X, swap to R G B */
    png_set_bgr(p);
#else
    png_set_filler(p, 0, PNG_FILLER_BEFORE); /* memory X R G B */
#endif
    for (int y = 0; y < h; y++) {
        png_write_row(p, data + (size_t)y * (size_t)stride);
    }
    png_write_end(p, info);
    png_destroy_write_struct(&p, &info);
    return 0;
}

static int save_png(render_t *r, const char *path, int fast, char *err, size_t err_len)
{
    if (!r || !path || !*path) {
        set_err(err, err_len, "%s:0: no picture or no file name; expected both",
                path && *path ? path : "(none)");
        return -1;
    }
    draw_overlays(r);
    cairo_surface_flush(r->frame);
    png_out *o = malloc(sizeof *o);
    if (!o) {
        set_err(err, err_len, "%s: out of memory; expected to write the file", path);
        return -1;
    }
    aw_t *w = aw_open(path, err, err_len);
    if (!w) {
        free(o);
        return -1;
    }
    o->f = aw_file(w);
    o->err = 0;
    o->n = 0;
    int rc = 0;
    if (write_png(r->frame, o, fast) != 0 || flush_out(o) != 0) {
        /* the writer's errno when the stream failed; libpng's own otherwise */
        int e = aw_error(w) != 0 ? aw_error(w) : o->err;
        set_err(err, err_len, "%s: write failed: %s", path, strerror(e != 0 ? e : EIO));
        aw_abort(w);
        rc = -1;
    } else {
        rc = aw_commit(w, err, err_len);
    }
    free(o);
    return rc;
}

int render_save_png(render_t *r, const char *path, char *err, size_t err_len)
{
    return save_png(r, path, 0, err, err_len);
}

int render_save_frame(render_t *r, const char *dir, int index, char *err, size_t err_len)
{
    if (!dir || index < 0 || index > 99999) {
        set_err(err, err_len, "%s:0: frame index %d out of range; expected 0..99999",
                dir ? dir : "(none)", index);
        return -1;
    }
    size_t n = strlen(dir) + 32;
    char *p = malloc(n);
    if (!p) {
        set_err(err, err_len, "%s:0: out of memory; expected to write a frame", dir);
        return -1;
    }
    snprintf(p, n, "%s/frame-%05d.png", dir, index);
    int rc = save_png(r, p, 1, err, err_len);
    free(p);
    return rc;
}

/* ---- the ./sim run hook ---- */

#define TRAIL_MAX 200000   /* points per robot before the trail is thinned */
#define MARKS_MAX 10000    /* collision marks kept */

struct render_run_state {
    render_t *r;
    int n;                 /* robots */
    double **trail;        /* per robot: x, y pairs */
    int *trail_n;
    double *spacing;       /* per robot: the least distance between trail points */
    uint32_t *coll;        /* per robot: the collision count seen last */
    double *marks;         /* collision marks: x, y pairs */
    int n_marks;
    int sensors;           /* -1 none, -2 all, else a robot */
    long calls;
    int captured;
    uint64_t last_capture; /* sim_steps at the last capture */
    int frames;            /* frames written */
    int frame_written_at_last; /* the last capture was drawn as a frame */
    int failed;            /* something failed: message in err, printed once */
    char err[WORLD_ERR_MAX];
};

int render_run_arg(render_run_t *rr, const char *a, const char *v)
{
    static const char *names[] = {"--png", "--frames", "--frame-every", "--px-per-m",
                                  "--frame-sensors"};
    int which = -1;
    for (int i = 0; i < 5; i++) {
        if (a && strcmp(a, names[i]) == 0) {
            which = i;
        }
    }
    if (which < 0 || !rr) {
        return 0;
    }
    if (!v || !*v) {
        fprintf(stderr, "sim: run: %s needs a value\nusage: sim run ... %s\n", a,
                RENDER_RUN_USAGE);
        return -1;
    }
    char range[64];
    switch (which) {
    case 0:
        rr->png = v;
        break;
    case 1:
        rr->frames = v;
        break;
    case 2:
        return num_opt_int("sim: run", a, v, 1, 1000000, "1..1000000 steps", &rr->frame_every) == 0
                   ? 1
                   : -1;
    case 3:
        snprintf(range, sizeof range, "%g..%g pixels per metre", RENDER_MIN_SCALE,
                 RENDER_MAX_SCALE);
        return num_opt_double("sim: run", a, v, RENDER_MIN_SCALE, RENDER_MAX_SCALE, range,
                              &rr->px_per_m) == 0
                   ? 1
                   : -1;
    default:
        rr->sensors = v;
        break;
    }
    return 1;
}

static void run_fail(render_run_state *st, const char *msg)
{
    if (!st->failed) {
        st->failed = 1;
        snprintf(st->err, sizeof st->err, "%s", msg);
        fprintf(stderr, "sim: run: %s\n", msg);
    }
}

static void run_free(render_run_state *st)
{
    if (!st) {
        return;
    }
    render_end(st->r);
    for (int i = 0; st->trail && i < st->n; i++) {
        free(st->trail[i]);
    }
    free(st->trail);
    free(st->trail_n);
    free(st->spacing);
    free(st->coll);
    free(st->marks);
    free(st);
}

static render_run_state *run_init(render_run_t *rr, sim_t *s)
{
    render_run_state *st = calloc(1, sizeof *st);
    if (!st) {
        fprintf(stderr, "sim: run: out of memory for the pictures\n");
        return NULL;
    }
    const world_t *w = sim_world(s);
    st->n = sim_n_robots(s);
    st->sensors = -1;
    size_t n = (size_t)(st->n > 0 ? st->n : 1);
    st->trail = calloc(n, sizeof *st->trail);
    st->trail_n = calloc(n, sizeof *st->trail_n);
    st->spacing = calloc(n, sizeof *st->spacing);
    st->coll = calloc(n, sizeof *st->coll);
    st->marks = malloc(2 * MARKS_MAX * sizeof *st->marks);
    if (!st->trail || !st->trail_n || !st->spacing || !st->coll || !st->marks) {
        run_fail(st, "out of memory for the pictures");
        return st;
    }
    for (int i = 0; i < st->n; i++) {
        st->spacing[i] = 0.01;
        st->trail[i] = malloc(2 * TRAIL_MAX * sizeof **st->trail);
        if (!st->trail[i]) {
            run_fail(st, "out of memory for the trajectories");
            return st;
        }
        st->coll[i] = sim_collisions(s, i);
    }
    char err[WORLD_ERR_MAX];
    st->r = render_begin(w, rr->px_per_m, err, sizeof err);
    if (!st->r) {
        run_fail(st, err);
        return st;
    }
    if (rr->sensors) {
        st->sensors = strcmp(rr->sensors, "all") == 0 ? -2 : sim_robot_index(s, rr->sensors);
        if (st->sensors == -1) {
            snprintf(err, sizeof err, "--frame-sensors: no robot '%.64s' in world %s; expected a "
                                      "robot's name or all",
                     rr->sensors, w->name);
            run_fail(st, err);
            return st;
        }
    }
    if (rr->frames) {
        struct stat sb;
        if (mkdir(rr->frames, 0755) != 0 && errno != EEXIST) {
            snprintf(err, sizeof err, "%.400s:0: cannot create the directory (%s); expected a "
                                      "writable place for the frames",
                     rr->frames, strerror(errno));
            run_fail(st, err);
        } else if (stat(rr->frames, &sb) != 0 || !S_ISDIR(sb.st_mode)) {
            snprintf(err, sizeof err, "%.400s:0: not a directory; expected a directory for the "
                                      "frames",
                     rr->frames);
            run_fail(st, err);
        }
    }
    return st;
}

static void capture(render_run_state *st, sim_t *s)
{
    uint64_t k = sim_steps(s);
    if (st->captured && k == st->last_capture) {
        return;
    }
    st->captured = 1;
    st->last_capture = k;
    st->frame_written_at_last = 0;
    const sim_physics *ph = sim_get_physics(s);
    for (int i = 0; i < st->n; i++) {
        sim_pose p = sim_truth_pose(s, i);
        double *t = st->trail[i];
        int m = st->trail_n[i];
        if (m == 0 || hypot(p.x - t[2 * m - 2], p.y - t[2 * m - 1]) >= st->spacing[i]) {
            if (m == TRAIL_MAX) { /* thin out: every other point, coarser spacing */
                int j = 0;
                for (int q = 0; q < m; q += 2, j++) {
                    t[2 * j] = t[2 * q];
                    t[2 * j + 1] = t[2 * q + 1];
                }
                m = j;
                st->spacing[i] *= 2.0;
            }
            t[2 * m] = p.x;
            t[2 * m + 1] = p.y;
            st->trail_n[i] = m + 1;
        }
        uint32_t c = sim_collisions(s, i);
        if (c != st->coll[i]) {
            st->coll[i] = c;
            if (st->n_marks < MARKS_MAX) {
                double ang[16];
                int nc = sim_physics_contacts(ph, i, ang, 16);
                double mx = p.x, my = p.y;
                if (nc > 0) {
                    double dd = outline_dist(sim_robot_desc(s, i), ang[0] - p.theta);
                    mx += dd * cos(ang[0]);
                    my += dd * sin(ang[0]);
                }
                st->marks[2 * st->n_marks] = mx;
                st->marks[2 * st->n_marks + 1] = my;
                st->n_marks++;
            }
        }
    }
}

/* The scene now: trajectories, marks, robots (final: the shortest paths
 * too, and lengths in the legend). */
static void draw_scene(render_run_state *st, sim_t *s, int final)
{
    render_t *r = st->r;
    const world_t *w = sim_world(s);
    char label[RENDER_LABEL_MAX];
    render_frame_reset(r);
    for (int i = 0; i < st->n; i++) {
        const world_robot *wr = sim_robot(s, i);
        if (final) {
            double xy[2 * 256], len = 0.0;
            int np = 0;
            int pr = path_shortest(w, wr->desc.radius, wr->x, wr->y, wr->goal_x, wr->goal_y, &len,
                                   xy, &np, 256);
            if (pr == PATH_OK && np <= 256) {
                render_path_dashed(r, xy, np, i, NULL);
                snprintf(label, sizeof label, "%s: %.2f m, shortest %.2f m", wr->name,
                         sim_distance(s, i), len);
            } else {
                snprintf(label, sizeof label, "%s: %.2f m, no shortest path", wr->name,
                         sim_distance(s, i));
            }
        } else {
            snprintf(label, sizeof label, "%s", wr->name);
        }
        render_start_goal(r, i);
        render_path(r, st->trail[i], st->trail_n[i], i, label);
    }
    for (int k = 0; k < st->n_marks; k++) {
        render_mark_collision(r, st->marks[2 * k], st->marks[2 * k + 1]);
    }
    for (int i = 0; i < st->n; i++) {
        sim_pose p = sim_truth_pose(s, i);
        if (!final && (st->sensors == -2 || st->sensors == i)) {
            hal_frame f;
            if (sim_frame(s, i, &f) == HAL_OK) {
                render_sensors(r, i, p.x, p.y, p.theta, &f);
            }
        }
        render_robot(r, i, p.x, p.y, p.theta);
    }
    char cap[160];
    snprintf(cap, sizeof cap, "world %s   t = %.1f s   step %llu", w->name, sim_time(s),
             (unsigned long long)sim_steps(s));
    render_caption(r, cap);
}

static void write_frame(render_run_t *rr, render_run_state *st, sim_t *s)
{
    char err[WORLD_ERR_MAX];
    draw_scene(st, s, 0);
    if (render_save_frame(st->r, rr->frames, st->frames, err, sizeof err) != 0) {
        run_fail(st, err);
        return;
    }
    st->frames++;
    st->frame_written_at_last = 1;
}

void render_run_step(render_run_t *rr, sim_t *s)
{
    if (!rr || !s || (!rr->png && !rr->frames)) {
        return;
    }
    if (!rr->st) {
        rr->st = run_init(rr, s);
        if (!rr->st) {
            return;
        }
    }
    render_run_state *st = rr->st;
    if (st->failed) {
        return;
    }
    capture(st, s);
    if (rr->frames && st->calls % rr->frame_every == 0 && !st->frame_written_at_last) {
        if (st->frames > 99999) {
            run_fail(st, "more than 100000 frames; expected a larger --frame-every");
        } else {
            write_frame(rr, st, s);
        }
    }
    st->calls++;
}

int render_run_end(render_run_t *rr, sim_t *s)
{
    if (!rr || (!rr->png && !rr->frames)) {
        return 0;
    }
    if (!s) {
        run_free(rr->st);
        rr->st = NULL;
        return -1;
    }
    if (!rr->st) {
        rr->st = run_init(rr, s);
        if (!rr->st) {
            return -1;
        }
    }
    render_run_state *st = rr->st;
    int rc = 0;
    if (!st->failed) {
        capture(st, s);
        if (rr->frames && !st->frame_written_at_last && st->frames <= 99999) {
            write_frame(rr, st, s);
        }
        if (rr->frames && !st->failed) {
            printf("frames: %d written to %s/frame-00000.png .. frame-%05d.png\n", st->frames,
                   rr->frames, st->frames > 0 ? st->frames - 1 : 0);
        }
    }
    if (rr->png && !st->failed) {
        char err[WORLD_ERR_MAX];
        draw_scene(st, s, 1);
        if (render_save_png(st->r, rr->png, err, sizeof err) != 0) {
            run_fail(st, err);
        } else {
            printf("png: wrote %s\n", rr->png);
        }
    }
    rc = st->failed ? -1 : 0;
    run_free(st);
    rr->st = NULL;
    return rc;
}
