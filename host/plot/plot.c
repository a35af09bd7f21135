/*
 * plot.c: fgplot, line plots and grouped bar charts as PNG (cairo), for the
 * experiment figures (tools/experiments, docs/experiments.md).
 *
 *   fgplot line DATA.tsv -o OUT.png [--title T] [--xlabel X] [--ylabel Y]
 *                        [--ymin A] [--ymax B] [--size WxH]
 *   fgplot bar  DATA.tsv -o OUT.png [same options]
 *   fgplot sheet -o OUT.png [--cols C] [--scale F] [--title T] [--labels A,B,..]
 *                IMG.png ...
 *
 * sheet: a contact sheet, the PNGs (e.g. trainer eval --frames) scaled by F
 * (0.5) and laid out C (3) per row in the order given, each under its label
 * (--labels, comma-separated, in order; else its file name), with the title
 * above.
 *
 * DATA.tsv: tab-separated; the first line names the columns. The first
 * column is x (line: a number; bar: a category label); every other column
 * is a series, except that a column named "S:lo" or "S:hi" is the lower or
 * upper end of series S's interval (drawn as error bars). "nan", "-" or an
 * empty cell is a missing value. Exit codes: 0 done, 1 bad data
 * (FILE:LINE: what was wrong), 2 bad command line, 3 a file could not be
 * read or written.
 */
#include <cairo.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "host/io/aw.h"

#define MAX_COLS 32
#define MAX_ROWS 256
#define NAME_MAX_LEN 64

typedef struct {
    char name[NAME_MAX_LEN];
    double v[MAX_ROWS];
    int lo, hi; /* column indices of the interval, or -1 */
} column_t;

typedef struct {
    int n_cols, n_rows;
    column_t col[MAX_COLS];
    char label[MAX_ROWS][NAME_MAX_LEN]; /* the first column as text */
} table_t;

static void usage(FILE *f)
{
    fprintf(f,
            "usage: fgplot line|bar DATA.tsv -o OUT.png [--title T] [--xlabel X] [--ylabel Y]\n"
            "              [--ymin A] [--ymax B] [--size WxH]\n"
            "\n"
            "DATA.tsv: tab-separated, a header line, the first column x (bar: a category),\n"
            "the others series; columns \"S:lo\" and \"S:hi\" are series S's interval.\n"
            "Missing values: nan, - or empty. The PNG is written atomically.\n"
            "\n"
            "       fgplot sheet -o OUT.png [--cols C] [--scale F] [--title T]\n"
            "                    [--labels A,B,...] IMG.png ...\n"
            "a contact sheet: the images scaled by F (0.5), C (3) per row, each captioned\n"
            "with its label (--labels, comma-separated) or its file name.\n"
            "Exit codes: 0 done, 1 bad data, 2 bad command line, 3 read/write failure.\n");
}

static double parse_cell(const char *s, int *ok)
{
    *ok = 1;
    if (*s == '\0' || strcmp(s, "-") == 0 || strcmp(s, "nan") == 0) {
        return NAN;
    }
    char *end;
    double v = strtod(s, &end);
    if (*end != '\0' || !isfinite(v)) {
        *ok = 0;
    }
    return v;
}

/* Split line (modified in place) at tabs into at most max cells. */
static int split(char *line, char **cells, int max)
{
    int n = 0;
    char *p = line;
    for (;;) {
        if (n == max) {
            return -1;
        }
        cells[n++] = p;
        char *t = strchr(p, '\t');
        if (t == NULL) {
            break;
        }
        *t = '\0';
        p = t + 1;
    }
    return n;
}

static int read_table(const char *path, table_t *t, int numeric_x)
{
    FILE *f = fopen(path, "r");
    if (f == NULL) {
        fprintf(stderr, "%s:0: cannot read: %s\n", path, strerror(errno));
        return 3;
    }
    memset(t, 0, sizeof *t);
    char line[8192];
    int lineno = 0;
    while (fgets(line, sizeof line, f) != NULL) {
        lineno++;
        line[strcspn(line, "\r\n")] = '\0';
        if (line[0] == '\0' || line[0] == '#') {
            continue;
        }
        char *cells[MAX_COLS];
        int n = split(line, cells, MAX_COLS);
        if (n < 0) {
            fprintf(stderr, "%s:%d: more than %d columns\n", path, lineno, MAX_COLS);
            fclose(f);
            return 1;
        }
        if (t->n_cols == 0) {
            if (n < 2) {
                fprintf(stderr, "%s:%d: a header of x and at least one series expected\n", path,
                        lineno);
                fclose(f);
                return 1;
            }
            t->n_cols = n;
            for (int i = 0; i < n; i++) {
                snprintf(t->col[i].name, NAME_MAX_LEN, "%s", cells[i]);
                t->col[i].lo = t->col[i].hi = -1;
            }
            continue;
        }
        if (n != t->n_cols) {
            fprintf(stderr, "%s:%d: %d cells; expected %d as in the header\n", path, lineno, n,
                    t->n_cols);
            fclose(f);
            return 1;
        }
        if (t->n_rows == MAX_ROWS) {
            fprintf(stderr, "%s:%d: more than %d rows\n", path, lineno, MAX_ROWS);
            fclose(f);
            return 1;
        }
        snprintf(t->label[t->n_rows], NAME_MAX_LEN, "%s", cells[0]);
        for (int i = 0; i < n; i++) {
            int ok;
            if (i == 0 && !numeric_x) {
                t->col[0].v[t->n_rows] = t->n_rows;
                continue;
            }
            t->col[i].v[t->n_rows] = parse_cell(cells[i], &ok);
            if (!ok || (i == 0 && isnan(t->col[i].v[t->n_rows]))) {
                fprintf(stderr, "%s:%d: cell '%s' of column %s is not a number\n", path, lineno,
                        cells[i], t->col[i].name);
                fclose(f);
                return 1;
            }
        }
        t->n_rows++;
    }
    fclose(f);
    if (t->n_cols == 0 || t->n_rows == 0) {
        fprintf(stderr, "%s:%d: no data rows; expected a header and at least one row\n", path,
                lineno);
        return 1;
    }
    /* Attach S:lo / S:hi to S. */
    for (int i = 1; i < t->n_cols; i++) {
        char *c = strrchr(t->col[i].name, ':');
        if (c == NULL || (strcmp(c, ":lo") != 0 && strcmp(c, ":hi") != 0)) {
            continue;
        }
        size_t base = (size_t)(c - t->col[i].name);
        int found = 0;
        for (int j = 1; j < t->n_cols; j++) {
            if (strlen(t->col[j].name) == base && strncmp(t->col[j].name, t->col[i].name, base) == 0) {
                if (strcmp(c, ":lo") == 0) {
                    t->col[j].lo = i;
                } else {
                    t->col[j].hi = i;
                }
                found = 1;
            }
        }
        if (!found) {
            fprintf(stderr, "%s:1: column %s has no series %.*s\n", path, t->col[i].name, (int)base,
                    t->col[i].name);
            return 1;
        }
    }
    return 0;
}

static int is_interval(const table_t *t, int i)
{
    const char *c = strrchr(t->col[i].name, ':');
    return c != NULL && (strcmp(c, ":lo") == 0 || strcmp(c, ":hi") == 0);
}

static const double palette[][3] = {
    {0.12, 0.47, 0.71}, {1.00, 0.50, 0.05}, {0.17, 0.63, 0.17}, {0.84, 0.15, 0.16},
    {0.58, 0.40, 0.74}, {0.55, 0.34, 0.29}, {0.89, 0.47, 0.76}, {0.50, 0.50, 0.50},
};

/* A "nice" tick step for a range. */
static double nice_step(double range, int target)
{
    double raw = range / target;
    double mag = pow(10.0, floor(log10(raw)));
    double f = raw / mag;
    double s = f < 1.5 ? 1 : f < 3 ? 2 : f < 7 ? 5 : 10;
    return s * mag;
}

static void text_at(cairo_t *cr, double x, double y, const char *s, double ax, double ay)
{
    cairo_text_extents_t e;
    cairo_text_extents(cr, s, &e);
    cairo_move_to(cr, x - ax * e.width - e.x_bearing, y - ay * e.height - e.y_bearing);
    cairo_show_text(cr, s);
}

typedef struct {
    const char *title, *xlabel, *ylabel;
    double ymin, ymax; /* NAN: from the data */
    int w, h;
    int bar;
} plot_opts_t;

static void draw(cairo_t *cr, const table_t *t, const plot_opts_t *o)
{
    double L = 80, R = 190, T = 50, B = 70;
    double pw = o->w - L - R, ph = o->h - T - B;
    cairo_set_source_rgb(cr, 1, 1, 1);
    cairo_paint(cr);
    cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);

    /* Ranges. */
    double xmin = INFINITY, xmax = -INFINITY, ymin = INFINITY, ymax = -INFINITY;
    for (int r = 0; r < t->n_rows; r++) {
        xmin = fmin(xmin, t->col[0].v[r]);
        xmax = fmax(xmax, t->col[0].v[r]);
        for (int i = 1; i < t->n_cols; i++) {
            double v = t->col[i].v[r];
            if (!isnan(v)) {
                ymin = fmin(ymin, v);
                ymax = fmax(ymax, v);
            }
        }
    }
    if (!isfinite(ymin)) {
        ymin = 0;
        ymax = 1;
    }
    if (o->bar && ymin > 0) {
        ymin = 0;
    }
    if (!isnan(o->ymin)) {
        ymin = o->ymin;
    }
    if (!isnan(o->ymax)) {
        ymax = o->ymax;
    }
    if (!(ymax > ymin)) {
        ymax = ymin + 1;
    }
    if (o->bar) {
        xmin = -0.5;
        xmax = t->n_rows - 0.5;
    } else if (!(xmax > xmin)) {
        xmin -= 0.5;
        xmax += 0.5;
    }
#define PX(x) (L + ((x) - xmin) / (xmax - xmin) * pw)
#define PY(y) (T + ph - ((y) - ymin) / (ymax - ymin) * ph)

    /* Grid and y ticks. */
    cairo_set_font_size(cr, 12);
    double ys = nice_step(ymax - ymin, 6);
    for (double y = ceil(ymin / ys - 1e-9) * ys; y <= ymax + 1e-9 * ys; y += ys) {
        cairo_set_source_rgb(cr, 0.88, 0.88, 0.88);
        cairo_set_line_width(cr, 1);
        cairo_move_to(cr, L, PY(y));
        cairo_line_to(cr, L + pw, PY(y));
        cairo_stroke(cr);
        char s[32];
        snprintf(s, sizeof s, "%g", fabs(y) < 1e-12 ? 0.0 : y);
        cairo_set_source_rgb(cr, 0, 0, 0);
        text_at(cr, L - 6, PY(y), s, 1.0, 0.5);
    }
    /* x ticks. */
    if (o->bar) {
        for (int r = 0; r < t->n_rows; r++) {
            cairo_set_source_rgb(cr, 0, 0, 0);
            text_at(cr, PX(r), T + ph + 6, t->label[r], 0.5, 0.0);
        }
    } else {
        double xs = nice_step(xmax - xmin, 8);
        for (double x = ceil(xmin / xs - 1e-9) * xs; x <= xmax + 1e-9 * xs; x += xs) {
            char s[32];
            snprintf(s, sizeof s, "%g", fabs(x) < 1e-12 ? 0.0 : x);
            cairo_set_source_rgb(cr, 0.88, 0.88, 0.88);
            cairo_move_to(cr, PX(x), T);
            cairo_line_to(cr, PX(x), T + ph);
            cairo_stroke(cr);
            cairo_set_source_rgb(cr, 0, 0, 0);
            text_at(cr, PX(x), T + ph + 6, s, 0.5, 0.0);
        }
    }
    /* Axes. */
    cairo_set_source_rgb(cr, 0, 0, 0);
    cairo_set_line_width(cr, 1.5);
    cairo_rectangle(cr, L, T, pw, ph);
    cairo_stroke(cr);

    /* Series. */
    int n_series = 0;
    for (int i = 1; i < t->n_cols; i++) {
        n_series += !is_interval(t, i);
    }
    int k = 0;
    cairo_save(cr);
    cairo_rectangle(cr, L, T, pw, ph);
    cairo_clip(cr);
    for (int i = 1; i < t->n_cols; i++) {
        if (is_interval(t, i)) {
            continue;
        }
        const double *c = palette[k % 8];
        const column_t *s = &t->col[i];
        if (o->bar) {
            double group = 0.8, bw = group / n_series;
            for (int r = 0; r < t->n_rows; r++) {
                if (isnan(s->v[r])) {
                    continue;
                }
                double x0 = r - group / 2 + k * bw, base = fmax(ymin, 0.0);
                cairo_set_source_rgb(cr, c[0], c[1], c[2]);
                cairo_rectangle(cr, PX(x0), PY(s->v[r]), PX(x0 + bw) - PX(x0) - 1,
                                PY(base) - PY(s->v[r]));
                cairo_fill(cr);
            }
        } else {
            cairo_set_source_rgb(cr, c[0], c[1], c[2]);
            cairo_set_line_width(cr, 2.5);
            int pen = 0;
            for (int r = 0; r < t->n_rows; r++) {
                if (isnan(s->v[r])) {
                    pen = 0;
                    continue;
                }
                if (pen) {
                    cairo_line_to(cr, PX(t->col[0].v[r]), PY(s->v[r]));
                } else {
                    cairo_move_to(cr, PX(t->col[0].v[r]), PY(s->v[r]));
                }
                pen = 1;
            }
            cairo_stroke(cr);
            for (int r = 0; r < t->n_rows; r++) {
                if (!isnan(s->v[r])) {
                    cairo_arc(cr, PX(t->col[0].v[r]), PY(s->v[r]), 4, 0, 2 * M_PI);
                    cairo_fill(cr);
                }
            }
        }
        /* Intervals. */
        if (s->lo >= 0 && s->hi >= 0) {
            cairo_set_source_rgb(cr, c[0] * 0.6, c[1] * 0.6, c[2] * 0.6);
            cairo_set_line_width(cr, 1.5);
            for (int r = 0; r < t->n_rows; r++) {
                double lo = t->col[s->lo].v[r], hi = t->col[s->hi].v[r];
                if (isnan(lo) || isnan(hi)) {
                    continue;
                }
                double x = o->bar ? r - 0.4 + (k + 0.5) * 0.8 / n_series : t->col[0].v[r];
                double off = o->bar ? 0 : (k - (n_series - 1) / 2.0) * 0.004 * (xmax - xmin);
                x += off;
                cairo_move_to(cr, PX(x), PY(lo));
                cairo_line_to(cr, PX(x), PY(hi));
                cairo_move_to(cr, PX(x) - 4, PY(lo));
                cairo_line_to(cr, PX(x) + 4, PY(lo));
                cairo_move_to(cr, PX(x) - 4, PY(hi));
                cairo_line_to(cr, PX(x) + 4, PY(hi));
                cairo_stroke(cr);
            }
        }
        k++;
    }
    cairo_restore(cr);

    /* Legend. */
    k = 0;
    cairo_set_font_size(cr, 12);
    for (int i = 1; i < t->n_cols; i++) {
        if (is_interval(t, i)) {
            continue;
        }
        const double *c = palette[k % 8];
        double y = T + 10 + 20 * k;
        cairo_set_source_rgb(cr, c[0], c[1], c[2]);
        cairo_rectangle(cr, L + pw + 14, y - 6, 14, 12);
        cairo_fill(cr);
        cairo_set_source_rgb(cr, 0, 0, 0);
        text_at(cr, L + pw + 34, y, t->col[i].name, 0.0, 0.5);
        k++;
    }
    if (n_series > 0 && t->col[1].lo >= 0) {
        cairo_set_source_rgb(cr, 0.3, 0.3, 0.3);
        text_at(cr, L + pw + 14, T + 10 + 20 * k + 4, "bars: interval", 0.0, 0.5);
    }

    /* Labels. */
    cairo_set_source_rgb(cr, 0, 0, 0);
    cairo_set_font_size(cr, 16);
    if (o->title) {
        text_at(cr, o->w / 2.0, 14, o->title, 0.5, 0.0);
    }
    cairo_set_font_size(cr, 13);
    if (o->xlabel) {
        text_at(cr, L + pw / 2, o->h - 24, o->xlabel, 0.5, 0.5);
    }
    if (o->ylabel) {
        cairo_save(cr);
        cairo_translate(cr, 22, T + ph / 2);
        cairo_rotate(cr, -M_PI / 2);
        text_at(cr, 0, 0, o->ylabel, 0.5, 0.5);
        cairo_restore(cr);
    }
#undef PX
#undef PY
}

static cairo_status_t write_cb(void *closure, const unsigned char *data, unsigned int len)
{
    return fwrite(data, 1, len, (FILE *)closure) == len ? CAIRO_STATUS_SUCCESS
                                                         : CAIRO_STATUS_WRITE_ERROR;
}

/* Write the surface to path with the atomic writer (host/io/aw.h). */
static int save_png(cairo_surface_t *s, const char *path)
{
    char err[4200];
    aw_t *w = aw_open(path, err, sizeof err);
    if (w == NULL) {
        fprintf(stderr, "%s\n", err);
        return 3;
    }
    if (cairo_surface_write_to_png_stream(s, write_cb, aw_file(w)) != CAIRO_STATUS_SUCCESS) {
        int e = aw_error(w);
        fprintf(stderr, "%s: %s%s\n", path, e != 0 ? "write failed: " : "cannot encode the PNG",
                e != 0 ? strerror(e) : "");
        aw_abort(w);
        return 3;
    }
    if (aw_commit(w, err, sizeof err) != 0) {
        fprintf(stderr, "%s\n", err);
        return 3;
    }
    return 0;
}

#define SHEET_MAX 64
#define SHEET_PAD 8
#define SHEET_CAPTION 18

static int sheet(int argc, char **argv)
{
    const char *out = NULL, *title = NULL, *img[SHEET_MAX], *labels = NULL;
    int n = 0, cols = 3;
    double scale = 0.5;
    for (int i = 2; i < argc; i++) {
        const char *a = argv[i], *v = i + 1 < argc ? argv[i + 1] : NULL;
        char *end = NULL;
        if (a[0] != '-') {
            if (n == SHEET_MAX) {
                fprintf(stderr, "fgplot: sheet: more than %d images\n", SHEET_MAX);
                return 2;
            }
            img[n++] = a;
            continue;
        }
        if (v == NULL) {
            fprintf(stderr, "fgplot: %s needs a value\n", a);
            return 2;
        }
        if (strcmp(a, "-o") == 0) {
            out = v;
        } else if (strcmp(a, "--title") == 0) {
            title = v;
        } else if (strcmp(a, "--labels") == 0) {
            labels = v;
        } else if (strcmp(a, "--cols") == 0) {
            long c = strtol(v, &end, 10);
            if (*end != '\0' || c < 1 || c > 16) {
                fprintf(stderr, "fgplot: --cols '%s': expected 1..16\n", v);
                return 2;
            }
            cols = (int)c;
        } else if (strcmp(a, "--scale") == 0) {
            scale = strtod(v, &end);
            if (*end != '\0' || !(scale >= 0.05 && scale <= 2.0)) {
                fprintf(stderr, "fgplot: --scale '%s': expected 0.05..2\n", v);
                return 2;
            }
        } else {
            fprintf(stderr, "fgplot: unexpected argument '%s'\n", a);
            return 2;
        }
        i++;
    }
    if (out == NULL || n == 0) {
        fprintf(stderr, "fgplot: sheet needs -o OUT.png and at least one image\n");
        return 2;
    }
    cairo_surface_t *src[SHEET_MAX];
    int cw = 0, ch = 0;
    for (int k = 0; k < n; k++) {
        src[k] = cairo_image_surface_create_from_png(img[k]);
        if (cairo_surface_status(src[k]) != CAIRO_STATUS_SUCCESS) {
            fprintf(stderr, "%s:0: cannot read as PNG (%s); expected a PNG image\n", img[k],
                    cairo_status_to_string(cairo_surface_status(src[k])));
            for (int j = 0; j <= k; j++) {
                cairo_surface_destroy(src[j]);
            }
            return 1;
        }
        int w = (int)ceil(cairo_image_surface_get_width(src[k]) * scale);
        int h = (int)ceil(cairo_image_surface_get_height(src[k]) * scale);
        cw = w > cw ? w : cw;
        ch = h > ch ? h : ch;
    }
    int c = n < cols ? n : cols, rows = (n + cols - 1) / cols;
    int top = title ? 28 : 0;
    int W = SHEET_PAD + c * (cw + SHEET_PAD);
    int H = top + SHEET_PAD + rows * (ch + SHEET_CAPTION + SHEET_PAD);
    int rc = 0;
    if (W > 16384 || H > 16384) {
        fprintf(stderr, "fgplot: sheet: %dx%d pixels is too large; expected a smaller --scale\n",
                W, H);
        rc = 2;
    } else {
        cairo_surface_t *s = cairo_image_surface_create(CAIRO_FORMAT_RGB24, W, H);
        cairo_t *cr = cairo_create(s);
        cairo_set_source_rgb(cr, 1, 1, 1);
        cairo_paint(cr);
        cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_BOLD);
        cairo_set_font_size(cr, 16);
        cairo_set_source_rgb(cr, 0, 0, 0);
        if (title) {
            text_at(cr, SHEET_PAD, 20, title, 0, 0.5);
        }
        cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL,
                               CAIRO_FONT_WEIGHT_NORMAL);
        cairo_set_font_size(cr, 12);
        for (int k = 0; k < n; k++) {
            double x = SHEET_PAD + (k % cols) * (cw + SHEET_PAD);
            double y = top + SHEET_PAD + (k / cols) * (ch + SHEET_CAPTION + SHEET_PAD);
            const char *base = strrchr(img[k], '/');
            char lab[128];
            snprintf(lab, sizeof lab, "%s", base ? base + 1 : img[k]);
            const char *l = labels;
            for (int j = 0; l != NULL && j < k; j++) {
                l = strchr(l, ',');
                l = l ? l + 1 : NULL;
            }
            if (l != NULL) {
                size_t len = strcspn(l, ",");
                snprintf(lab, sizeof lab, "%.*s", (int)(len < 127 ? len : 127), l);
            }
            cairo_set_source_rgb(cr, 0, 0, 0);
            text_at(cr, x, y + SHEET_CAPTION / 2.0, lab, 0, 0.5);
            cairo_save(cr);
            cairo_translate(cr, x, y + SHEET_CAPTION);
            cairo_scale(cr, scale, scale);
            cairo_set_source_surface(cr, src[k], 0, 0);
            cairo_paint(cr);
            cairo_restore(cr);
        }
        cairo_destroy(cr);
        rc = save_png(s, out);
        cairo_surface_destroy(s);
    }
    for (int k = 0; k < n; k++) {
        cairo_surface_destroy(src[k]);
    }
    return rc;
}

int main(int argc, char **argv)
{
    if (argc >= 2 && (strcmp(argv[1], "--help") == 0 || strcmp(argv[1], "-h") == 0)) {
        usage(stdout);
        return 0;
    }
    if (argc >= 2 && strcmp(argv[1], "sheet") == 0) {
        return sheet(argc, argv);
    }
    if (argc < 3 || (strcmp(argv[1], "line") != 0 && strcmp(argv[1], "bar") != 0)) {
        usage(stderr);
        return 2;
    }
    plot_opts_t o = {NULL, NULL, NULL, NAN, NAN, 900, 500, strcmp(argv[1], "bar") == 0};
    const char *in = argv[2], *out = NULL;
    for (int i = 3; i < argc; i++) {
        const char *a = argv[i], *v = i + 1 < argc ? argv[i + 1] : NULL;
        if (v == NULL) {
            fprintf(stderr, "fgplot: %s needs a value\n", a);
            return 2;
        }
        char *end = NULL;
        if (strcmp(a, "-o") == 0) {
            out = v;
        } else if (strcmp(a, "--title") == 0) {
            o.title = v;
        } else if (strcmp(a, "--xlabel") == 0) {
            o.xlabel = v;
        } else if (strcmp(a, "--ylabel") == 0) {
            o.ylabel = v;
        } else if (strcmp(a, "--ymin") == 0 || strcmp(a, "--ymax") == 0) {
            double d = strtod(v, &end);
            if (*end != '\0' || !isfinite(d)) {
                fprintf(stderr, "fgplot: %s '%s': expected a number\n", a, v);
                return 2;
            }
            *(strcmp(a, "--ymin") == 0 ? &o.ymin : &o.ymax) = d;
        } else if (strcmp(a, "--size") == 0) {
            if (sscanf(v, "%dx%d", &o.w, &o.h) != 2 || o.w < 300 || o.h < 200 || o.w > 4000 ||
                o.h > 4000) {
                fprintf(stderr, "fgplot: --size '%s': expected WxH, 300x200..4000x4000\n", v);
                return 2;
            }
        } else {
            fprintf(stderr, "fgplot: unexpected argument '%s'\n", a);
            return 2;
        }
        i++;
    }
    if (out == NULL) {
        fprintf(stderr, "fgplot: -o OUT.png is required\n");
        return 2;
    }
    static table_t t;
    int rc = read_table(in, &t, !o.bar);
    if (rc != 0) {
        return rc;
    }
    cairo_surface_t *s = cairo_image_surface_create(CAIRO_FORMAT_RGB24, o.w, o.h);
    cairo_t *cr = cairo_create(s);
    draw(cr, &t, &o);
    cairo_destroy(cr);
    rc = save_png(s, out);
    cairo_surface_destroy(s);
    return rc;
}
