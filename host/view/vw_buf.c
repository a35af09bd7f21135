/* vw_buf.c: the viewer's text buffer (vw_buf.h). */
#include "host/view/vw_buf.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

void vw_buf_init(vw_buf *b)
{
    memset(b, 0, sizeof *b);
}

void vw_buf_free(vw_buf *b)
{
    free(b->p);
    vw_buf_init(b);
}

void vw_buf_reset(vw_buf *b)
{
    b->n = 0;
    b->oom = 0;
    if (b->p != NULL) {
        b->p[0] = '\0';
    }
}

static int grow(vw_buf *b, size_t more)
{
    if (b->n + more + 1 <= b->cap) {
        return 0;
    }
    size_t cap = b->cap ? b->cap : 4096;
    while (cap < b->n + more + 1) {
        cap *= 2;
    }
    char *p = realloc(b->p, cap);
    if (p == NULL) {
        b->oom = 1;
        return -1;
    }
    b->p = p;
    b->cap = cap;
    return 0;
}

void vw_put(vw_buf *b, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    char small[256];
    int k = vsnprintf(small, sizeof small, fmt, ap);
    va_end(ap);
    if (k < 0 || grow(b, (size_t)k) != 0) {
        return;
    }
    if ((size_t)k < sizeof small) {
        memcpy(b->p + b->n, small, (size_t)k + 1);
    } else {
        va_start(ap, fmt);
        vsnprintf(b->p + b->n, (size_t)k + 1, fmt, ap);
        va_end(ap);
    }
    b->n += (size_t)k;
}

void vw_put_str(vw_buf *b, const char *s)
{
    vw_put(b, "\"");
    for (const unsigned char *c = (const unsigned char *)(s ? s : ""); *c; c++) {
        if (*c == '"' || *c == '\\') {
            vw_put(b, "\\%c", *c);
        } else if (*c < 0x20 || *c == 0x7f) {
            vw_put(b, "\\u%04x", *c);
        } else if (grow(b, 1) == 0) {
            b->p[b->n++] = (char)*c;
            b->p[b->n] = '\0';
        }
    }
    vw_put(b, "\"");
}

void vw_put_num(vw_buf *b, double v)
{
    if (isfinite(v)) {
        vw_put(b, "%.6g", v);
    } else {
        vw_put(b, "null");
    }
}

void vw_put_field(vw_buf *b, const char *key, double v)
{
    vw_put(b, ",\"%s\":", key);
    vw_put_num(b, v);
}
