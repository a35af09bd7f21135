/* rb_io.c: whole-file reads, and atomic writes through host/io's writer. */
#include <errno.h>
#include <stdlib.h>
#include <string.h>

#include "host/io/aw.h"
#include "rb.h"
#include "rb_util.h"

int rb_slurp(const char *path, char **buf, size_t *len, char *err, size_t errlen)
{
    *buf = NULL;
    *len = 0;
    FILE *f = fopen(path, "rb");
    if (f == NULL) {
        rb_errf(err, errlen, "%s: cannot open: %s", path, strerror(errno));
        return -1;
    }
    size_t cap = 4096, n = 0;
    char *b = malloc(cap + 1);
    if (b == NULL) {
        fclose(f);
        rb_errf(err, errlen, "%s: out of memory", path);
        return -1;
    }
    for (;;) {
        if (n == cap) {
            if (cap >= RB_FILE_MAX) {
                free(b);
                fclose(f);
                rb_errf(err, errlen, "%s: file too large, expected at most %zu bytes", path,
                        RB_FILE_MAX);
                return -1;
            }
            cap *= 2;
            char *nb = realloc(b, cap + 1);
            if (nb == NULL) {
                free(b);
                fclose(f);
                rb_errf(err, errlen, "%s: out of memory", path);
                return -1;
            }
            b = nb;
        }
        size_t got = fread(b + n, 1, cap - n, f);
        n += got;
        if (got == 0) {
            break;
        }
    }
    if (ferror(f)) {
        int e = errno;
        free(b);
        fclose(f);
        rb_errf(err, errlen, "%s: read error: %s", path, strerror(e));
        return -1;
    }
    fclose(f);
    b[n] = '\0';
    *buf = b;
    *len = n;
    return 0;
}

/* The atomic writer (host/io/aw.h) decides how path is written; an emit
 * that fails without a write error means tables it would not print. */
int rb_write_atomic(const char *path, rb_emit_fn emit, const void *ctx, char *err,
                    size_t errlen)
{
    aw_t *w = aw_open(path, err, errlen);
    if (w == NULL) {
        return -1;
    }
    if (emit(ctx, aw_file(w)) != 0) {
        if (aw_error(w) != 0) {
            rb_errf(err, errlen, "%s: write failed: %s", path, strerror(aw_error(w)));
        } else {
            rb_errf(err, errlen, "%s: cannot write the output (invalid tables)", path);
        }
        aw_abort(w);
        return -1;
    }
    return aw_commit(w, err, errlen);
}
