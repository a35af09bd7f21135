/* path.c: shortest paths of a disc robot (see path.h for the method). */
#include "host/simulator/path.h"

#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#define EPS_IN 1e-9      /* m: a point this far inside a piece's edge is inside */
#define EPS_SIN 1e-9     /* sine of the angle below which a tangency test is a tie */
#define CIRCLE_SIDES 24  /* a grown circle's sides (360 / PATH_ARC_STEP_DEG) */

static _Thread_local path_stats last_stats;

path_stats path_last_stats(void)
{
    return last_stats;
}

/* ---- the configuration space: grown obstacles as convex pieces ---- */

typedef struct {
    int first, n;          /* its corners: v[first .. first + n), counter-clockwise */
    double x0, y0, x1, y1; /* bounding box */
} piece_t;

typedef struct {
    geom_vec *v;   /* corners of all pieces */
    geom_vec *nrm; /* per corner i: the outward unit normal of edge i -> i+1 */
    double *off;   /* per corner i: nrm[i] . v[i] */
    int nv, cap_v;
    piece_t *pc;
    int np, cap_p;
    int oom;       /* out of memory or over PATH_MAX_VERTS */
    /* the grid over the pieces: cells of size cs from (0, 0) */
    double cs;
    int gx, gy;
    int *cell_start; /* gx * gy + 1 */
    int *cell_items;
    int *stamp;      /* per piece: the query that last tested it */
    int query;
    long tests;
} cspace_t;

static double cross3(geom_vec o, geom_vec a, geom_vec b)
{
    return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x);
}

static int grow_v(cspace_t *c, int extra)
{
    if (c->nv + extra > PATH_MAX_VERTS) {
        c->oom = 1;
        return -1;
    }
    if (c->nv + extra <= c->cap_v) {
        return 0;
    }
    int cap = c->cap_v ? c->cap_v : 256;
    while (cap < c->nv + extra) {
        cap *= 2;
    }
    geom_vec *v = realloc(c->v, (size_t)cap * sizeof *v);
    if (v) {
        c->v = v;
    }
    geom_vec *nrm = realloc(c->nrm, (size_t)cap * sizeof *nrm);
    if (nrm) {
        c->nrm = nrm;
    }
    double *off = realloc(c->off, (size_t)cap * sizeof *off);
    if (off) {
        c->off = off;
    }
    if (!v || !nrm || !off) {
        c->oom = 1;
        return -1;
    }
    c->cap_v = cap;
    return 0;
}

/* Start a piece; corners follow with add_corner, end_piece closes it. */
static int begin_piece(cspace_t *c)
{
    if (c->np == c->cap_p) {
        int cap = c->cap_p ? 2 * c->cap_p : 64;
        piece_t *p = realloc(c->pc, (size_t)cap * sizeof *p);
        if (!p) {
            c->oom = 1;
            return -1;
        }
        c->pc = p;
        c->cap_p = cap;
    }
    piece_t *p = &c->pc[c->np];
    p->first = c->nv;
    p->n = 0;
    return 0;
}

static void add_corner(cspace_t *c, double x, double y)
{
    if (c->oom || grow_v(c, 1) != 0) {
        return;
    }
    piece_t *p = &c->pc[c->np];
    if (p->n > 0) {
        geom_vec q = c->v[c->nv - 1];
        if (fabs(q.x - x) < 1e-12 && fabs(q.y - y) < 1e-12) {
            return;
        }
    }
    c->v[c->nv].x = x;
    c->v[c->nv].y = y;
    c->nv++;
    p->n++;
}

static void end_piece(cspace_t *c)
{
    if (c->oom) {
        return;
    }
    piece_t *p = &c->pc[c->np];
    geom_vec *v = &c->v[p->first];
    if (p->n >= 2 && fabs(v[0].x - v[p->n - 1].x) < 1e-12 && fabs(v[0].y - v[p->n - 1].y) < 1e-12) {
        p->n--;
        c->nv--;
    }
    if (p->n < 3) { /* degenerate (cannot happen for radius >= PATH_MIN_RADIUS): refuse */
        c->nv = p->first;
        c->oom = 1;
        return;
    }
    p->x0 = p->x1 = v[0].x;
    p->y0 = p->y1 = v[0].y;
    for (int i = 0; i < p->n; i++) {
        geom_vec a = v[i], b = v[(i + 1) % p->n];
        double dx = b.x - a.x, dy = b.y - a.y, l = hypot(dx, dy);
        geom_vec nn = {dy / l, -dx / l};
        c->nrm[p->first + i] = nn;
        c->off[p->first + i] = nn.x * a.x + nn.y * a.y;
        p->x0 = fmin(p->x0, a.x);
        p->x1 = fmax(p->x1, a.x);
        p->y0 = fmin(p->y0, a.y);
        p->y1 = fmax(p->y1, a.y);
    }
    c->np++;
}

/* Offset the convex counter-clockwise polygon v[0..n-1] (n >= 2; n == 2 is
 * a segment) by r, each corner's arc circumscribed. */
static void add_offset(cspace_t *c, const geom_vec *v, int n, double r)
{
    if (begin_piece(c) != 0) {
        return;
    }
    const double step = PATH_ARC_STEP_DEG * M_PI / 180.0;
    for (int i = 0; i < n; i++) {
        geom_vec p = v[(i + n - 1) % n], q = v[i], s = v[(i + 1) % n];
        double e1x = q.x - p.x, e1y = q.y - p.y, e2x = s.x - q.x, e2y = s.y - q.y;
        double a1 = atan2(-e1x, e1y); /* the outward normal (e1y, -e1x) */
        double phi;
        if (n == 2) {
            phi = M_PI;
        } else {
            phi = atan2(e1x * e2y - e1y * e2x, e1x * e2x + e1y * e2y);
            if (phi < 0.0) {
                phi = 0.0; /* a (numerically) reflex corner of a convex polygon */
            }
        }
        int k = (int)ceil(phi / step - 1e-9);
        if (k < 1) {
            k = 1;
        }
        double d = phi / k, rho = r / cos(0.5 * d);
        for (int j = 0; j < k; j++) {
            double a = a1 + (j + 0.5) * d;
            add_corner(c, q.x + rho * cos(a), q.y + rho * sin(a));
        }
    }
    end_piece(c);
}

static void add_circle(cspace_t *c, geom_vec ctr, double radius)
{
    if (begin_piece(c) != 0) {
        return;
    }
    double rho = radius / cos(M_PI / CIRCLE_SIDES);
    for (int j = 0; j < CIRCLE_SIDES; j++) {
        double a = 2.0 * M_PI * j / CIRCLE_SIDES;
        add_corner(c, ctr.x + rho * cos(a), ctr.y + rho * sin(a));
    }
    end_piece(c);
}

static int convex_ccw(const geom_vec *v, int n)
{
    for (int i = 0; i < n; i++) {
        geom_vec a = v[i], b = v[(i + 1) % n], d = v[(i + 2) % n];
        double l1 = hypot(b.x - a.x, b.y - a.y), l2 = hypot(d.x - b.x, d.y - b.y);
        if (cross3(a, b, d) < -1e-12 * l1 * l2) {
            return 0;
        }
    }
    return 1;
}

/* The convex hull (Andrew's monotone chain) of v[0..n-1] into out
 * (n + 1 slots), counter-clockwise; returns its size. */
static int cmp_vec(const void *pa, const void *pb)
{
    const geom_vec *a = pa, *b = pb;
    if (a->x != b->x) {
        return a->x < b->x ? -1 : 1;
    }
    return a->y < b->y ? -1 : (a->y > b->y ? 1 : 0);
}

static int hull(geom_vec *v, int n, geom_vec *out)
{
    qsort(v, (size_t)n, sizeof *v, cmp_vec);
    int k = 0;
    for (int i = 0; i < n; i++) {
        while (k >= 2 && cross3(out[k - 2], out[k - 1], v[i]) <= 0.0) {
            k--;
        }
        out[k++] = v[i];
    }
    for (int i = n - 2, t = k + 1; i >= 0; i--) {
        while (k >= t && cross3(out[k - 2], out[k - 1], v[i]) <= 0.0) {
            k--;
        }
        out[k++] = v[i];
    }
    return k > 1 ? k - 1 : k;
}

static int in_triangle(geom_vec p, geom_vec a, geom_vec b, geom_vec d)
{
    const double e = 1e-14;
    return cross3(a, b, p) >= -e && cross3(b, d, p) >= -e && cross3(d, a, p) >= -e;
}

/* A simple polygon (either winding, convex or not) grown by r. */
static void add_polygon(cspace_t *c, const geom_vec *src, int n, double r)
{
    geom_vec v[WORLD_MAX_POLY + 1], h[WORLD_MAX_POLY + 2];
    if (n < 2 || n > WORLD_MAX_POLY) {
        c->oom = 1; /* not a world_validate'd polygon: refuse rather than ignore it */
        return;
    }
    int ccw = geom_poly_area(src, n) >= 0.0;
    for (int i = 0; i < n; i++) {
        v[i] = ccw ? src[i] : src[n - 1 - i];
    }
    if (convex_ccw(v, n)) {
        add_offset(c, v, n, r);
        return;
    }
    /* ear clipping; every ear is grown as a triangle */
    int idx[WORLD_MAX_POLY], m = n;
    for (int i = 0; i < n; i++) {
        idx[i] = i;
    }
    while (m >= 3 && !c->oom) {
        int found = 0;
        for (int i = 0; i < m && !found; i++) {
            int ia = idx[(i + m - 1) % m], ib = idx[i], ic = idx[(i + 1) % m];
            geom_vec a = v[ia], b = v[ib], d = v[ic];
            double cr = cross3(a, b, d);
            double scale = hypot(b.x - a.x, b.y - a.y) * hypot(d.x - b.x, d.y - b.y);
            int ear;
            if (fabs(cr) <= 1e-12 * scale) {
                ear = 2; /* collinear: drop the middle corner */
            } else if (cr < 0.0) {
                continue;
            } else {
                ear = 1;
                for (int j = 0; j < m && ear; j++) {
                    int ij = idx[j];
                    if (ij != ia && ij != ib && ij != ic && in_triangle(v[ij], a, b, d)) {
                        ear = 0;
                    }
                }
            }
            if (!ear) {
                continue;
            }
            if (ear == 1) {
                geom_vec t[3] = {a, b, d};
                add_offset(c, t, 3, r);
            }
            memmove(&idx[i], &idx[i + 1], (size_t)(m - i - 1) * sizeof idx[0]);
            m--;
            found = 1;
        }
        if (!found) { /* numerically stuck: the hull of what is left (conservative) */
            geom_vec rest[WORLD_MAX_POLY];
            for (int j = 0; j < m; j++) {
                rest[j] = v[idx[j]];
            }
            int k = hull(rest, m, h);
            if (k >= 2) {
                add_offset(c, h, k, r);
            }
            return;
        }
    }
}

static void build(cspace_t *c, const world_t *w, double r)
{
    for (int i = 0; i < w->n_obj && !c->oom; i++) {
        const world_obj *o = &w->obj[i];
        switch (o->kind) {
        case WORLD_WALL: {
            geom_vec s[2] = {o->a, o->b};
            add_offset(c, s, 2, r);
            break;
        }
        case WORLD_BOX: {
            geom_vec b[4];
            geom_box_corners(o->c.x, o->c.y, o->w, o->h, o->deg, b);
            if (geom_poly_area(b, 4) < 0.0) { /* negative sizes: make it ccw */
                geom_vec t = b[1];
                b[1] = b[3];
                b[3] = t;
            }
            add_offset(c, b, 4, r);
            break;
        }
        case WORLD_POLYGON:
            add_polygon(c, o->v, o->n, r);
            break;
        case WORLD_CIRCLE:
            add_circle(c, o->c, o->r + r);
            break;
        default:
            break;
        }
    }
}

/* ---- the grid and the segment tests ---- */

static int cell_of(const cspace_t *c, double v, int n)
{
    double f = floor(v / c->cs);
    if (!(f >= 0.0)) {
        return 0;
    }
    return f >= n - 1 ? n - 1 : (int)f;
}

static int build_grid(cspace_t *c, double width, double height)
{
    double target = 2.0 * (c->np > 0 ? c->np : 1);
    if (target > 262144.0) {
        target = 262144.0;
    }
    c->cs = sqrt(width * height / target);
    c->cs = fmax(c->cs, fmax(width, height) / 4096.0);
    c->gx = (int)ceil(width / c->cs);
    c->gy = (int)ceil(height / c->cs);
    c->gx = c->gx < 1 ? 1 : c->gx;
    c->gy = c->gy < 1 ? 1 : c->gy;
    size_t ncell = (size_t)c->gx * (size_t)c->gy;
    c->cell_start = calloc(ncell + 1, sizeof *c->cell_start);
    c->stamp = calloc((size_t)(c->np > 0 ? c->np : 1), sizeof *c->stamp);
    if (!c->cell_start || !c->stamp) {
        return -1;
    }
    /* two passes: count, then fill; boxes widened a little against rounding */
    double m = 1e-6 * c->cs;
    long total = 0;
    for (int pass = 0; pass < 2; pass++) {
        for (int i = 0; i < c->np; i++) {
            const piece_t *p = &c->pc[i];
            int x0 = cell_of(c, p->x0 - m, c->gx), x1 = cell_of(c, p->x1 + m, c->gx);
            int y0 = cell_of(c, p->y0 - m, c->gy), y1 = cell_of(c, p->y1 + m, c->gy);
            for (int y = y0; y <= y1; y++) {
                for (int x = x0; x <= x1; x++) {
                    size_t k = (size_t)y * (size_t)c->gx + (size_t)x;
                    if (pass == 0) {
                        c->cell_start[k + 1]++;
                        total++;
                    } else {
                        c->cell_items[c->cell_start[k]++] = i;
                    }
                }
            }
        }
        if (pass == 0) {
            if (total > 50000000L) {
                return -1;
            }
            for (size_t k = 0; k < ncell; k++) {
                c->cell_start[k + 1] += c->cell_start[k];
            }
            c->cell_items = malloc((size_t)(total > 0 ? total : 1) * sizeof *c->cell_items);
            if (!c->cell_items) {
                return -1;
            }
        } else {
            /* cell_start[k] now holds the end of cell k: shift back */
            memmove(&c->cell_start[1], &c->cell_start[0], ncell * sizeof *c->cell_start);
            c->cell_start[0] = 0;
        }
    }
    return 0;
}

/* The point lies inside piece i by more than EPS_IN. */
static int inside_piece(const cspace_t *c, int i, geom_vec p)
{
    const piece_t *pc = &c->pc[i];
    if (p.x <= pc->x0 || p.x >= pc->x1 || p.y <= pc->y0 || p.y >= pc->y1) {
        return 0;
    }
    for (int k = pc->first; k < pc->first + pc->n; k++) {
        if (c->nrm[k].x * p.x + c->nrm[k].y * p.y - c->off[k] > -EPS_IN) {
            return 0;
        }
    }
    return 1;
}

/* Inside some piece other than skip. */
static int inside_any(const cspace_t *c, geom_vec p, int skip)
{
    int x = cell_of(c, p.x, c->gx), y = cell_of(c, p.y, c->gy);
    size_t k = (size_t)y * (size_t)c->gx + (size_t)x;
    for (int j = c->cell_start[k]; j < c->cell_start[k + 1]; j++) {
        int i = c->cell_items[j];
        if (i != skip && inside_piece(c, i, p)) {
            return 1;
        }
    }
    return 0;
}

/* Segment pq enters piece i's interior (Cyrus-Beck against the shrunk piece). */
static int seg_enters(cspace_t *c, int i, geom_vec p, geom_vec q, double len)
{
    const piece_t *pc = &c->pc[i];
    if (fmax(p.x, q.x) <= pc->x0 || fmin(p.x, q.x) >= pc->x1 || fmax(p.y, q.y) <= pc->y0 ||
        fmin(p.y, q.y) >= pc->y1) {
        return 0;
    }
    c->tests++;
    double t0 = 0.0, t1 = 1.0, dx = q.x - p.x, dy = q.y - p.y;
    for (int k = pc->first; k < pc->first + pc->n; k++) {
        double a = c->nrm[k].x * p.x + c->nrm[k].y * p.y - c->off[k] + EPS_IN;
        double b = c->nrm[k].x * dx + c->nrm[k].y * dy;
        /* need a + b t < 0 */
        if (fabs(b) < 1e-300) {
            if (a >= 0.0) {
                return 0;
            }
        } else if (b > 0.0) {
            t1 = fmin(t1, -a / b);
        } else {
            t0 = fmax(t0, -a / b);
        }
        if ((t1 - t0) * len <= EPS_IN) {
            return 0;
        }
    }
    return 1;
}

/* Segment pq (both ends within the grid) enters no piece. */
static int visible(cspace_t *c, geom_vec p, geom_vec q)
{
    double len = hypot(q.x - p.x, q.y - p.y);
    if (c->np == 0) {
        return 1;
    }
    if (++c->query == 0x7fffffff) {
        memset(c->stamp, 0, (size_t)c->np * sizeof *c->stamp);
        c->query = 1;
    }
    int ix = cell_of(c, p.x, c->gx), iy = cell_of(c, p.y, c->gy);
    int ex = cell_of(c, q.x, c->gx), ey = cell_of(c, q.y, c->gy);
    double dx = q.x - p.x, dy = q.y - p.y;
    int sx = dx > 0 ? 1 : (dx < 0 ? -1 : 0), sy = dy > 0 ? 1 : (dy < 0 ? -1 : 0);
    double tmx = sx ? ((ix + (sx > 0)) * c->cs - p.x) / dx : INFINITY;
    double tmy = sy ? ((iy + (sy > 0)) * c->cs - p.y) / dy : INFINITY;
    double tdx = sx ? c->cs / fabs(dx) : INFINITY, tdy = sy ? c->cs / fabs(dy) : INFINITY;
    int guard = c->gx + c->gy + 4;
    for (;;) {
        size_t k = (size_t)iy * (size_t)c->gx + (size_t)ix;
        for (int j = c->cell_start[k]; j < c->cell_start[k + 1]; j++) {
            int i = c->cell_items[j];
            if (c->stamp[i] == c->query) {
                continue;
            }
            c->stamp[i] = c->query;
            if (seg_enters(c, i, p, q, len)) {
                return 0;
            }
        }
        if ((ix == ex && iy == ey) || --guard <= 0) {
            break;
        }
        if (tmx < tmy) {
            ix += sx;
            tmx += tdx;
        } else {
            iy += sy;
            tmy += tdy;
        }
        if (ix < 0 || ix >= c->gx || iy < 0 || iy >= c->gy) {
            break;
        }
    }
    return 1;
}

static void cspace_free(cspace_t *c)
{
    free(c->v);
    free(c->nrm);
    free(c->off);
    free(c->pc);
    free(c->cell_start);
    free(c->cell_items);
    free(c->stamp);
}

/* ---- A* over the corners ---- */

typedef struct {
    double f;
    int node;
} heap_item;

typedef struct {
    heap_item *a;
    int n, cap;
} heap_t;

static int heap_push(heap_t *h, double f, int node)
{
    if (h->n == h->cap) {
        int cap = h->cap ? 2 * h->cap : 256;
        heap_item *p = realloc(h->a, (size_t)cap * sizeof *p);
        if (!p) {
            return -1;
        }
        h->a = p;
        h->cap = cap;
    }
    int i = h->n++;
    while (i > 0 && h->a[(i - 1) / 2].f > f) {
        h->a[i] = h->a[(i - 1) / 2];
        i = (i - 1) / 2;
    }
    h->a[i].f = f;
    h->a[i].node = node;
    return 0;
}

static heap_item heap_pop(heap_t *h)
{
    heap_item top = h->a[0], last = h->a[--h->n];
    int i = 0;
    for (;;) {
        int l = 2 * i + 1, m = l;
        if (l >= h->n) {
            break;
        }
        if (l + 1 < h->n && h->a[l + 1].f < h->a[l].f) {
            m = l + 1;
        }
        if (h->a[m].f >= last.f) {
            break;
        }
        h->a[i] = h->a[m];
        i = m;
    }
    if (h->n > 0) {
        h->a[i] = last;
    }
    return top;
}

typedef struct {
    geom_vec p;        /* position */
    geom_vec da, db;   /* corners only: unit vectors to the piece's previous and next corner */
    int corner;        /* 1 for a corner, 0 for the start and the goal */
} node_t;

/* The tangency tests compare sines of angles with EPS_SIN without square
 * roots: x = |a| |b| sin(angle) is "below -EPS_SIN" when x < 0 and
 * x^2 > EPS_SIN^2 |a|^2 |b|^2 (the unit vectors da, db have |b| = 1). */
static int below(double x, double l2)
{
    return x < 0.0 && x * x > EPS_SIN * EPS_SIN * l2;
}

static double cross2(geom_vec a, geom_vec b)
{
    return a.x * b.y - a.y * b.x;
}

/* Segment u -> w (direction d, squared length dl2) is tangent to w's piece
 * at w: both neighbours on one side of it (or on the line). */
static int tangent_at(const node_t *w, geom_vec d, double dl2)
{
    double s1 = cross2(d, w->da), s2 = cross2(d, w->db);
    return !((below(-s1, dl2) && below(s2, dl2)) || (below(s1, dl2) && below(-s2, dl2)));
}

/* The path parent -> u -> w (directions din, dout, squared lengths) bends
 * round u's piece, the piece on the inner side of the turn at u, or goes
 * straight on. */
static int taut_at(const node_t *u, geom_vec din, double din2, geom_vec dout, double dout2)
{
    double turn = cross2(din, dout);
    if (turn * turn <= EPS_SIN * EPS_SIN * din2 * dout2) {
        return 1;
    }
    double sg = turn > 0.0 ? 1.0 : -1.0;
    return !(below(sg * cross2(dout, u->da), dout2) || below(sg * cross2(dout, u->db), dout2) ||
             below(sg * cross2(din, u->da), din2) || below(sg * cross2(din, u->db), din2));
}

static geom_vec unit_to(geom_vec from, geom_vec to)
{
    double dx = to.x - from.x, dy = to.y - from.y, l = hypot(dx, dy);
    geom_vec u = {l > 0.0 ? dx / l : 0.0, l > 0.0 ? dy / l : 0.0};
    return u;
}

/* The search's nodes, 0 the start, 1 the goal, then the corners that are
 * free and inside the bounds; best-first over them. */
typedef struct {
    node_t *nd;
    int nn;
    double *gs;   /* [nn]: the best distance found from the start */
    int *parent;  /* [nn] */
    char *closed; /* [nn] */
    heap_t h;
} search_t;

/* The nodes: the start, the goal and every free corner of c within the
 * bounds [b0, b1] (x and y alike). 0, or -1 out of memory. */
static int search_nodes(search_t *q, const cspace_t *c, geom_vec s, geom_vec g, double bx0,
                        double by0, double bx1, double by1)
{
#define IN_BOUNDS(p) ((p).x >= bx0 && (p).x <= bx1 && (p).y >= by0 && (p).y <= by1)
    q->nd = malloc((size_t)(c->nv + 2) * sizeof *q->nd);
    if (!q->nd) {
        return -1;
    }
    node_t *nd = q->nd;
    nd[0].p = s;
    nd[1].p = g;
    nd[0].corner = nd[1].corner = 0;
    int nn = 2;
    for (int i = 0; i < c->np; i++) {
        const piece_t *p = &c->pc[i];
        for (int k = 0; k < p->n; k++) {
            geom_vec v = c->v[p->first + k];
            if (!IN_BOUNDS(v) || inside_any(c, v, i)) {
                continue;
            }
            node_t *e = &nd[nn++];
            e->p = v;
            e->da = unit_to(v, c->v[p->first + (k + p->n - 1) % p->n]);
            e->db = unit_to(v, c->v[p->first + (k + 1) % p->n]);
            e->corner = 1;
        }
    }
#undef IN_BOUNDS
    q->nn = nn;
    return 0;
}

/* Relax the edges from node u (closed now): 0, or -1 out of memory. */
static int search_expand(search_t *q, cspace_t *c, int u, geom_vec g)
{
    const node_t *nd = q->nd;
    double *gs = q->gs;
    geom_vec pu = nd[u].p, din = {0.0, 0.0};
    double din2 = 0.0;
    int check_taut = nd[u].corner && q->parent[u] >= 0;
    if (check_taut) {
        din.x = pu.x - nd[q->parent[u]].p.x;
        din.y = pu.y - nd[q->parent[u]].p.y;
        din2 = din.x * din.x + din.y * din.y;
        check_taut = din2 > 1e-24;
    }
    for (int v = 1; v < q->nn; v++) {
        if (q->closed[v]) {
            continue;
        }
        geom_vec d = {nd[v].p.x - pu.x, nd[v].p.y - pu.y};
        double dl2 = d.x * d.x + d.y * d.y;
        int moves = dl2 > 1e-24;
#ifndef PATH_NO_PRUNE /* -DPATH_NO_PRUNE: the full visibility graph, for checking */
        /* cheap first: only taut edges can be on a shortest path */
        if (moves && check_taut && !taut_at(&nd[u], din, din2, d, dl2)) {
            continue;
        }
        if (moves && nd[v].corner && !tangent_at(&nd[v], d, dl2)) {
            continue;
        }
#endif
        double ng = gs[u] + sqrt(dl2);
        if (ng >= gs[v] - 1e-12) {
            continue;
        }
        double hv = hypot(g.x - nd[v].p.x, g.y - nd[v].p.y);
        if (ng + hv >= gs[1] - 1e-12) {
            continue; /* cannot beat the goal's best */
        }
        if (moves && !visible(c, pu, nd[v].p)) {
            continue;
        }
        gs[v] = ng;
        q->parent[v] = u;
        if (heap_push(&q->h, ng + hv, v) != 0) {
            return -1;
        }
    }
    return 0;
}

/* Best-first from the start to the goal: PATH_OK, PATH_NONE or PATH_ERROR. */
static int search_run(search_t *q, cspace_t *c, geom_vec s, geom_vec g)
{
    q->gs = malloc((size_t)q->nn * sizeof *q->gs);
    q->parent = malloc((size_t)q->nn * sizeof *q->parent);
    q->closed = calloc((size_t)q->nn, 1);
    if (!q->gs || !q->parent || !q->closed) {
        return PATH_ERROR;
    }
    for (int i = 0; i < q->nn; i++) {
        q->gs[i] = INFINITY;
        q->parent[i] = -1;
    }
    q->gs[0] = 0.0;
    if (heap_push(&q->h, hypot(g.x - s.x, g.y - s.y), 0) != 0) {
        return PATH_ERROR;
    }
    while (q->h.n > 0) {
        heap_item it = heap_pop(&q->h);
        int u = it.node;
        if (q->closed[u]) {
            continue;
        }
        q->closed[u] = 1;
        last_stats.expanded++;
        if (u == 1) {
            return PATH_OK;
        }
        if (search_expand(q, c, u, g) != 0) {
            return PATH_ERROR;
        }
    }
    return PATH_NONE;
}

/* The path found: its length, its vertex count, its vertices (up to max_n). */
static void search_path(const search_t *q, double *length, double *xy_out, int *n_out, int max_n)
{
    int cnt = 0;
    for (int v = 1; v >= 0; v = q->parent[v]) {
        cnt++;
    }
    if (length) {
        *length = q->gs[1];
    }
    if (n_out) {
        *n_out = cnt;
    }
    if (xy_out) {
        int k = cnt - 1;
        for (int v = 1; v >= 0; v = q->parent[v], k--) {
            if (k < max_n) {
                xy_out[2 * k] = q->nd[v].p.x;
                xy_out[2 * k + 1] = q->nd[v].p.y;
            }
        }
    }
}

int path_shortest(const world_t *w, double radius, double sx, double sy, double gx, double gy,
                  double *length, double *xy_out, int *n_out, int max_n)
{
    memset(&last_stats, 0, sizeof last_stats);
    if (n_out) {
        *n_out = 0;
    }
    if (!w || !(radius >= PATH_MIN_RADIUS) || !isfinite(radius) || !isfinite(sx) || !isfinite(sy) ||
        !isfinite(gx) || !isfinite(gy) || !(w->width > 0.0) || !(w->height > 0.0) ||
        (xy_out && max_n < 0)) {
        return PATH_ERROR;
    }
    const double bx0 = radius - EPS_IN, by0 = radius - EPS_IN;
    const double bx1 = w->width - radius + EPS_IN, by1 = w->height - radius + EPS_IN;
    geom_vec s = {sx, sy}, g = {gx, gy};
#define IN_BOUNDS(q) ((q).x >= bx0 && (q).x <= bx1 && (q).y >= by0 && (q).y <= by1)
    if (!IN_BOUNDS(s) || !IN_BOUNDS(g)) {
        return PATH_NONE;
    }
#undef IN_BOUNDS
    cspace_t c;
    memset(&c, 0, sizeof c);
    build(&c, w, radius);
    int rc = PATH_ERROR;
    search_t q;
    memset(&q, 0, sizeof q);
    if (c.oom || build_grid(&c, w->width, w->height) != 0) {
        goto out;
    }
    last_stats.pieces = c.np;
    if (inside_any(&c, s, -1) || inside_any(&c, g, -1)) {
        rc = PATH_NONE;
        goto out;
    }
    if (search_nodes(&q, &c, s, g, bx0, by0, bx1, by1) != 0) {
        goto out;
    }
    last_stats.corners = q.nn - 2;
    rc = search_run(&q, &c, s, g);
    if (rc == PATH_OK) {
        search_path(&q, length, xy_out, n_out, max_n);
    }
out:
    last_stats.segment_tests = c.tests;
    free(q.h.a);
    free(q.nd);
    free(q.gs);
    free(q.parent);
    free(q.closed);
    cspace_free(&c);
    return rc;
}
