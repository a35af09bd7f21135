/*
 * world_parse_util.c: what both files of the world parser use
 * (world_parse_i.h): the "file:line: ..." message, numbers, names. Apart
 * from world_parse.c so that world_parse_robot.c calls down into it, and
 * the two statement files do not call each other in a cycle.
 */
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

#include "host/io/num.h"
#include "host/simulator/world_parse_i.h"

#define MAX_COORD 1e6

int wp_err(wp_ctx *c, const char *fmt, ...)
{
    if (c->err && c->err_len) {
        int n = snprintf(c->err, c->err_len, "%s:%d: ", c->fname, c->line);
        if (n >= 0 && (size_t)n < c->err_len) {
            va_list ap;
            va_start(ap, fmt);
            vsnprintf(c->err + n, c->err_len - (size_t)n, fmt, ap);
            va_end(ap);
        }
    }
    return -1;
}

/* A whole token as a finite number within +-MAX_COORD. */
int wp_num(const char *t, double *out)
{
    return num_double(t, -MAX_COORD, MAX_COORD, out);
}

/* Numbers tok[0..n-1] into v, or an error naming the statement's usage. */
int wp_nums(wp_ctx *c, char **tok, int n, double *v, const char *usage)
{
    for (int i = 0; i < n; i++) {
        if (wp_num(tok[i], &v[i]) != 0) {
            return wp_err(c, "'%s' is not a number (or beyond +-1e6); expected '%s'", tok[i], usage);
        }
    }
    return 0;
}

int wp_name_ok(const char *s)
{
    size_t n = strlen(s);
    if (n == 0 || n >= WORLD_NAME_MAX) {
        return 0;
    }
    for (size_t i = 0; i < n; i++) {
        char ch = s[i];
        if (!((ch >= 'a' && ch <= 'z') || (ch >= 'A' && ch <= 'Z') || (ch >= '0' && ch <= '9') ||
              ch == '_' || ch == '-' || ch == '.')) {
            return 0;
        }
    }
    return 1;
}

int wp_count_err(wp_ctx *c, const char *kw, int got, const char *want, const char *usage)
{
    return wp_err(c, "%s takes %s values, got %d; expected '%s'", kw, want, got, usage);
}
