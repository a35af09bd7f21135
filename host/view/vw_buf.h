/* vw_buf.h: a growing text buffer for the viewer's JSON (vw_ prefix:
 * host/view, docs/viewer.md). Out of memory sets oom and drops what does
 * not fit; the text stays NUL-terminated. */
#ifndef VW_BUF_H
#define VW_BUF_H

#include <stddef.h>

typedef struct {
    char *p;
    size_t n, cap;
    int oom;
} vw_buf;

void vw_buf_init(vw_buf *b);
void vw_buf_free(vw_buf *b);
void vw_buf_reset(vw_buf *b); /* empty, memory kept */
void vw_put(vw_buf *b, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
/* s as a JSON string, quoted and escaped. */
void vw_put_str(vw_buf *b, const char *s);
/* v as a JSON number (6 significant digits); null when not finite. */
void vw_put_num(vw_buf *b, double v);
/* ,"key":v (vw_put_num's v): the next member of an object. */
void vw_put_field(vw_buf *b, const char *key, double v);

#endif /* VW_BUF_H */
