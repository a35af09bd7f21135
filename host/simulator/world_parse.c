/*
 * world_parse.c: the world text format (docs/world-format.md) -> world_t.
 * One statement per line, whitespace-separated tokens, '#' to the end of a
 * line is a comment. Every error is "file:line: what was wrong, what was
 * expected"; the first error ends the parse. The robot statements (robot,
 * sensor, laser, pose) are in world_parse_robot.c, the helpers both use
 * (messages, numbers, names) in world_parse_util.c.
 */
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "host/simulator/world_parse_i.h"

#define MAX_TOKENS (2 * WORLD_MAX_POLY + 8)
#define MAX_LINE 8192

static int st_world(wp_ctx *c, char **tok, int n)
{
    if (n != 2) {
        return wp_count_err(c, "world", n - 1, "1", "world NAME");
    }
    if (c->world_line) {
        return wp_err(c, "a second world line (the first is line %d); expected one per file",
                    c->world_line);
    }
    if (!wp_name_ok(tok[1])) {
        return wp_err(c, "world name '%s' is not valid; expected 1..31 of A-Z a-z 0-9 _ - .",
                    tok[1]);
    }
    snprintf(c->w->name, sizeof c->w->name, "%s", tok[1]);
    c->world_line = c->line;
    return 0;
}

static int st_bounds(wp_ctx *c, char **tok, int n)
{
    static const char *usage = "bounds W H";
    double v[2];
    if (n != 3) {
        return wp_count_err(c, "bounds", n - 1, "2", usage);
    }
    if (c->bounds_line) {
        return wp_err(c, "a second bounds line (the first is line %d); expected one per file",
                    c->bounds_line);
    }
    if (wp_nums(c, tok + 1, 2, v, usage) != 0) {
        return -1;
    }
    if (!(v[0] > 0.0 && v[1] > 0.0)) {
        return wp_err(c, "bounds %g x %g is not positive; expected W > 0 and H > 0 (metres)", v[0],
                    v[1]);
    }
    c->w->width = v[0];
    c->w->height = v[1];
    c->bounds_line = c->line;
    return 0;
}

static int add_obj(wp_ctx *c, world_obj *o)
{
    o->line = c->line;
    if (world_add_obj(c->w, o) != 0) {
        return wp_err(c, "cannot add the %s (out of memory or more than %d obstacles); expected "
                       "a smaller world",
                    world_obj_kind_name(o->kind), WORLD_MAX_OBJ);
    }
    return 0;
}

static int st_wall(wp_ctx *c, char **tok, int n)
{
    static const char *usage = "wall X1 Y1 X2 Y2";
    double v[4];
    if (n != 5) {
        return wp_count_err(c, "wall", n - 1, "4", usage);
    }
    if (wp_nums(c, tok + 1, 4, v, usage) != 0) {
        return -1;
    }
    if (hypot(v[2] - v[0], v[3] - v[1]) < WORLD_MIN_SIZE) {
        return wp_err(c, "wall is shorter than 1 cm; expected two end points at least 0.01 m apart");
    }
    world_obj o = {.kind = WORLD_WALL, .a = {v[0], v[1]}, .b = {v[2], v[3]}};
    return add_obj(c, &o);
}

static int st_polygon(wp_ctx *c, char **tok, int n)
{
    static const char *usage = "polygon X1 Y1 X2 Y2 X3 Y3 ...";
    int nv = n - 1;
    if (nv % 2 != 0) {
        return wp_err(c, "polygon has %d values, an odd count; expected X Y pairs ('%s')", nv, usage);
    }
    if (nv < 6 || nv > 2 * WORLD_MAX_POLY) {
        return wp_err(c, "polygon has %d vertices; expected 3..%d ('%s')", nv / 2, WORLD_MAX_POLY,
                    usage);
    }
    double v[2 * WORLD_MAX_POLY];
    if (wp_nums(c, tok + 1, nv, v, usage) != 0) {
        return -1;
    }
    geom_vec p[WORLD_MAX_POLY];
    for (int i = 0; i < nv / 2; i++) {
        p[i].x = v[2 * i];
        p[i].y = v[2 * i + 1];
    }
    for (int i = 0; i < nv / 2; i++) {
        geom_vec a = p[i], b = p[(i + 1) % (nv / 2)];
        if (hypot(b.x - a.x, b.y - a.y) < WORLD_MIN_SIZE) {
            return wp_err(c, "polygon vertices %d and %d are closer than 1 cm; expected distinct "
                           "vertices at least 0.01 m apart",
                        i + 1, (i + 1) % (nv / 2) + 1);
        }
    }
    if (fabs(geom_poly_area(p, nv / 2)) < 1e-6) {
        return wp_err(c, "polygon has zero area; expected vertices that are not all on one line");
    }
    if (!geom_poly_simple(p, nv / 2)) {
        return wp_err(c, "polygon intersects itself (or repeats a vertex); expected a simple "
                       "polygon whose edges meet only at consecutive vertices");
    }
    world_obj o = {.kind = WORLD_POLYGON, .n = nv / 2, .v = p};
    return add_obj(c, &o);
}

static int st_box(wp_ctx *c, char **tok, int n)
{
    static const char *usage = "box CX CY W H [DEG]";
    double v[5] = {0, 0, 0, 0, 0};
    if (n != 5 && n != 6) {
        return wp_count_err(c, "box", n - 1, "4 or 5", usage);
    }
    if (wp_nums(c, tok + 1, n - 1, v, usage) != 0) {
        return -1;
    }
    if (!(v[2] >= WORLD_MIN_SIZE && v[3] >= WORLD_MIN_SIZE)) {
        return wp_err(c, "box size %g x %g is not positive (or below 1 cm); expected W, H >= 0.01",
                    v[2], v[3]);
    }
    world_obj o = {.kind = WORLD_BOX, .c = {v[0], v[1]}, .w = v[2], .h = v[3], .deg = v[4]};
    return add_obj(c, &o);
}

static int st_circle(wp_ctx *c, char **tok, int n)
{
    static const char *usage = "circle CX CY R";
    double v[3];
    if (n != 4) {
        return wp_count_err(c, "circle", n - 1, "3", usage);
    }
    if (wp_nums(c, tok + 1, 3, v, usage) != 0) {
        return -1;
    }
    if (!(v[2] >= WORLD_MIN_SIZE / 2)) {
        return wp_err(c, "circle radius %g is not positive (or below 5 mm); expected R >= 0.005",
                    v[2]);
    }
    world_obj o = {.kind = WORLD_CIRCLE, .c = {v[0], v[1]}, .r = v[2]};
    return add_obj(c, &o);
}

typedef int (*stmt_fn)(wp_ctx *, char **, int);
static const struct {
    const char *kw;
    stmt_fn fn;
} stmts[] = {
    {"world", st_world},   {"bounds", st_bounds}, {"wall", st_wall},     {"polygon", st_polygon},
    {"box", st_box},       {"circle", st_circle}, {"robot", wp_robot},   {"sensor", wp_sensor},
    {"laser", wp_laser},   {"pose", wp_pose},     {"sonar-ring", wp_sonar_ring},
};

static int statement(wp_ctx *c, char *line)
{
    char *hash = strchr(line, '#');
    if (hash) {
        *hash = '\0';
    }
    char *tok[MAX_TOKENS + 1];
    int n = 0;
    char *save = NULL;
    for (char *p = strtok_r(line, " \t\r\f\v", &save); p; p = strtok_r(NULL, " \t\r\f\v", &save)) {
        if (n == MAX_TOKENS) {
            return wp_err(c, "more than %d values on one line; expected at most %d polygon "
                           "vertices",
                        MAX_TOKENS, WORLD_MAX_POLY);
        }
        tok[n++] = p;
    }
    if (n == 0) {
        return 0;
    }
    for (size_t i = 0; i < sizeof stmts / sizeof stmts[0]; i++) {
        if (strcmp(tok[0], stmts[i].kw) == 0) {
            return stmts[i].fn(c, tok, n);
        }
    }
    return wp_err(c, "unknown keyword '%s'; expected one of world, bounds, wall, polygon, box, "
                   "circle, robot, sensor, laser, sonar-ring, pose",
                tok[0]);
}

int world_parse(world_t *w, const char *text, const char *fname, char *err, size_t err_len)
{
    wp_ctx c = {.w = w, .fname = fname ? fname : "<world>", .err = err, .err_len = err_len};
    world_init(w);
    if (err && err_len) {
        err[0] = '\0';
    }
    char *buf = malloc(MAX_LINE + 1);
    if (!buf) {
        return wp_err(&c, "out of memory; expected a smaller world");
    }
    const char *p = text ? text : "";
    int rc = 0;
    while (rc == 0 && *p) {
        const char *nl = strchr(p, '\n');
        size_t len = nl ? (size_t)(nl - p) : strlen(p);
        c.line++;
        if (len > MAX_LINE) {
            rc = wp_err(&c, "line longer than %d characters; expected shorter lines", MAX_LINE);
            break;
        }
        memcpy(buf, p, len);
        buf[len] = '\0';
        rc = statement(&c, buf);
        p = nl ? nl + 1 : p + len;
    }
    free(buf);
    if (rc == 0 && !c.world_line) {
        c.line = c.line ? c.line : 1;
        rc = wp_err(&c, "the file has no world line; expected 'world NAME'");
    }
    if (rc == 0 && !c.bounds_line) {
        c.line = c.line ? c.line : 1;
        rc = wp_err(&c, "the file has no bounds line; expected 'bounds W H'");
    }
    if (rc == 0) {
        rc = world_validate(w, c.fname, err, err_len);
    }
    if (rc != 0) {
        world_free(w);
    }
    return rc;
}

int world_load(world_t *w, const char *path, char *err, size_t err_len)
{
    world_init(w);
    FILE *f = fopen(path, "rb");
    if (!f) {
        if (err && err_len) {
            snprintf(err, err_len, "%s:0: cannot open (%s); expected a readable world file", path,
                     strerror(errno));
        }
        return -1;
    }
    size_t cap = 1 << 16, len = 0;
    char *text = malloc(cap + 1);
    size_t got;
    while (text && (got = fread(text + len, 1, cap - len, f)) > 0) {
        len += got;
        if (len == cap) {
            if (cap >= (16u << 20)) {
                free(text);
                fclose(f);
                if (err && err_len) {
                    snprintf(err, err_len, "%s:0: larger than 16 MiB; expected a smaller file",
                             path);
                }
                return -1;
            }
            char *t = realloc(text, 2 * cap + 1);
            if (!t) {
                free(text);
                text = NULL;
                break;
            }
            text = t;
            cap *= 2;
        }
    }
    int ioerr = ferror(f);
    fclose(f);
    if (!text || ioerr) {
        free(text);
        if (err && err_len) {
            snprintf(err, err_len, "%s:0: cannot read (%s); expected a readable world file", path,
                     text ? "I/O error" : "out of memory");
        }
        return -1;
    }
    text[len] = '\0';
    if (strlen(text) != len) {
        free(text);
        if (err && err_len) {
            snprintf(err, err_len, "%s:0: contains a NUL byte; expected a text file", path);
        }
        return -1;
    }
    int rc = world_parse(w, text, path, err, err_len);
    free(text);
    return rc;
}
