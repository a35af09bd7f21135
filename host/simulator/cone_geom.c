/* cone_geom.c: nearest points of shapes inside a beam (cone_geom.h). */
#include "host/simulator/cone_geom.h"

#include <math.h>

cone_wedge cone_wedge_make(double ox, double oy, double axis, double half)
{
    cone_wedge w;
    w.ox = ox;
    w.oy = oy;
    w.ax = cos(axis);
    w.ay = sin(axis);
    w.lx = cos(axis + half);
    w.ly = sin(axis + half);
    w.rx = cos(axis - half);
    w.ry = sin(axis - half);
    w.cos_half = cos(half);
    return w;
}

static double cross(double ax, double ay, double bx, double by)
{
    return ax * by - ay * bx;
}

int cone_wedge_contains_dir(const cone_wedge *w, double dx, double dy)
{
    /* left of the right edge and right of the left edge */
    return cross(w->rx, w->ry, dx, dy) >= 0.0 && cross(dx, dy, w->lx, w->ly) >= 0.0;
}

/* Clip t in [*t0, *t1] of p(t) = a + t (b - a) to f(t) = f0 + t (f1 - f0) >= 0. */
static int clip(double f0, double f1, double *t0, double *t1)
{
    if (f0 < 0.0 && f1 < 0.0) {
        return 0;
    }
    if (f0 < 0.0 || f1 < 0.0) {
        double t = f0 / (f0 - f1);
        if (f0 < 0.0) {
            *t0 = fmax(*t0, t);
        } else {
            *t1 = fmin(*t1, t);
        }
    }
    return *t0 <= *t1;
}

double cone_segment(const cone_wedge *w, double ax, double ay, double bx, double by,
                    double *cos_inc)
{
    double pax = ax - w->ox, pay = ay - w->oy, pbx = bx - w->ox, pby = by - w->oy;
    double t0 = 0.0, t1 = 1.0;
    if (!clip(cross(w->rx, w->ry, pax, pay), cross(w->rx, w->ry, pbx, pby), &t0, &t1) ||
        !clip(cross(pax, pay, w->lx, w->ly), cross(pbx, pby, w->lx, w->ly), &t0, &t1)) {
        return INFINITY;
    }
    double dx = pbx - pax, dy = pby - pay, len2 = dx * dx + dy * dy;
    double t = len2 > 0.0 ? -(pax * dx + pay * dy) / len2 : 0.0;
    int foot = t > t0 && t < t1;
    t = fmin(fmax(t, t0), t1);
    double px = pax + t * dx, py = pay + t * dy, dist = hypot(px, py);
    /* in front of the apex only (the wedge is less than a half plane) */
    if (px * w->ax + py * w->ay < 0.0) {
        return INFINITY;
    }
    int corner = (t == 0.0 && t0 == 0.0) || (t == 1.0 && t1 == 1.0);
    if (foot || corner || len2 == 0.0 || dist == 0.0) {
        *cos_inc = 1.0;
    } else { /* where the face leaves the beam's edge */
        double nx = -dy / sqrt(len2), ny = dx / sqrt(len2);
        *cos_inc = fabs(px * nx + py * ny) / dist;
    }
    return dist;
}

double cone_circle(const cone_wedge *w, double cx, double cy, double r, double *cos_inc)
{
    double vx = cx - w->ox, vy = cy - w->oy, d = hypot(vx, vy);
    if (d <= r) {
        *cos_inc = 1.0;
        return 0.0;
    }
    if (cone_wedge_contains_dir(w, vx, vy) && vx * w->ax + vy * w->ay > 0.0) {
        *cos_inc = 1.0;
        return d - r;
    }
    /* the centre lies outside the beam: the nearest point is where an edge
     * of the beam first meets the circle */
    double best = INFINITY;
    const double e[2][2] = {{w->lx, w->ly}, {w->rx, w->ry}};
    for (int k = 0; k < 2; k++) {
        double tc = vx * e[k][0] + vy * e[k][1];
        double perp2 = d * d - tc * tc, h2 = r * r - perp2;
        if (h2 < 0.0 || tc <= 0.0) {
            continue;
        }
        double t = tc - sqrt(h2);
        if (t >= 0.0 && t < best) {
            best = t;
            /* the normal at the point, (p - c) / r, against the edge's direction */
            double px = t * e[k][0] - vx, py = t * e[k][1] - vy;
            *cos_inc = fabs(px * e[k][0] + py * e[k][1]) / r;
        }
    }
    return best;
}

void cone_wedge_bounds(const cone_wedge *w, double range, double *x0, double *y0, double *x1,
                       double *y1)
{
    double px[7] = {w->ox, w->ox + range * w->lx, w->ox + range * w->rx};
    double py[7] = {w->oy, w->oy + range * w->ly, w->oy + range * w->ry};
    int n = 3;
    static const double card[4][2] = {{1, 0}, {0, 1}, {-1, 0}, {0, -1}};
    for (int k = 0; k < 4; k++) { /* the arc's extremes along x and y */
        if (cone_wedge_contains_dir(w, card[k][0], card[k][1]) &&
            card[k][0] * w->ax + card[k][1] * w->ay > 0.0) {
            px[n] = w->ox + range * card[k][0];
            py[n] = w->oy + range * card[k][1];
            n++;
        }
    }
    *x0 = *x1 = px[0];
    *y0 = *y1 = py[0];
    for (int k = 1; k < n; k++) {
        *x0 = fmin(*x0, px[k]);
        *x1 = fmax(*x1, px[k]);
        *y0 = fmin(*y0, py[k]);
        *y1 = fmax(*y1, py[k]);
    }
}
