/* aw.c: the atomic writer (aw.h): where the bytes go, the stream, commit
 * and abort. */
#define _GNU_SOURCE /* fopencookie: the stream keeps the errno of a failed write */
#include "host/io/aw.h"

#include <errno.h>
#include <fcntl.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <unistd.h>

#include "host/io/aw_i.h"

struct aw {
    FILE *f;      /* the stream over fd (aw_cookie_write) */
    int fd;       /* the temporary file, the device, or 1 */
    int own_fd;   /* 0 for standard output, which stays open */
    int err;      /* errno of the first failed write */
    int dropping; /* aborting: buffered bytes go nowhere */
    char *path;   /* as given */
    char *target; /* the file written: path, or where its links lead */
    char *tmp;    /* the temporary file, or NULL when written in place */
};

static void aw_errf(char *err, size_t errlen, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));
static void aw_errf(char *err, size_t errlen, const char *fmt, ...)
{
    if (err == NULL || errlen == 0) {
        return;
    }
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(err, errlen, fmt, ap);
    va_end(ap);
}

/* "PATH: what: why", naming the link's target too when there is one. */
static int aw_fail(const aw_t *w, char *err, size_t errlen, const char *what, int e)
{
    int link = strcmp(w->path, w->target) != 0;
    const char *name = strcmp(w->path, "-") == 0 ? "- (standard output)" : w->path;
    aw_errf(err, errlen, "%s%s%s: %s: %s", name, link ? " -> " : "", link ? w->target : "", what,
            strerror(e != 0 ? e : EIO));
    return -1;
}

static ssize_t aw_cookie_write(void *cookie, const char *buf, size_t n)
{
    aw_t *w = cookie;
    if (w->dropping) {
        return (ssize_t)n;
    }
    for (size_t done = 0; done < n;) {
        ssize_t k = write(w->fd, buf + done, n - done);
        if (k < 0 && errno == EINTR) {
            continue;
        }
        if (k <= 0) {
            if (w->err == 0) {
                w->err = k < 0 ? errno : EIO;
            }
            return -1;
        }
        done += (size_t)k;
    }
    return (ssize_t)n;
}

/* The descriptor is closed by aw_commit / aw_abort, which report. */
static int aw_cookie_close(void *cookie)
{
    (void)cookie;
    return 0;
}

static void aw_free(aw_t *w)
{
    free(w->path);
    free(w->target);
    free(w->tmp);
    free(w);
}

/* A regular file or a new name: a temporary file beside it, with the old
 * file's mode (and owner, where we may) or fopen's. */
static int open_temp(aw_t *w, const struct stat *old, char *err, size_t errlen)
{
    size_t d = aw_dir_len(w->target);
    if (w->target[d] == '\0') {
        aw_errf(err, errlen, "%s: expected a file name, not a directory", w->path);
        return -1;
    }
    w->fd = aw_make_temp(w->target, &w->tmp);
    if (w->fd < 0) {
        int e = errno;
        if (e == ENOENT) {
            aw_errf(err, errlen, "%s: cannot create the file: no directory '%.*s'", w->path,
                    d > 1 ? (int)d - 1 : (int)d, d > 0 ? w->target : ".");
            return -1;
        }
        return aw_fail(w, err, errlen, "cannot create a temporary file beside it", e);
    }
    w->own_fd = 1;
    if (old != NULL) {
        (void)fchmod(w->fd, old->st_mode & 07777);
        if ((old->st_uid != geteuid() || old->st_gid != getegid()) &&
            fchown(w->fd, old->st_uid, old->st_gid) != 0) {
            /* not allowed: the new file is ours, as a plain rewrite by us would not be */
        }
    }
    return 0;
}

/* A device, FIFO or socket: written where it is, as fopen(path, "w") does. */
static int open_in_place(aw_t *w, char *err, size_t errlen)
{
    w->fd = open(w->target, O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
    if (w->fd < 0) {
        return aw_fail(w, err, errlen, "cannot open", errno);
    }
    w->own_fd = 1;
    return 0;
}

/* Decide how target is written and get the descriptor. */
static int open_target(aw_t *w, char *err, size_t errlen)
{
    if (strcmp(w->path, "-") == 0) {
        fflush(stdout); /* what the program printed before comes first */
        w->fd = STDOUT_FILENO;
        return 0;
    }
    int e = 0;
    w->target = aw_follow(w->path, &e);
    if (w->target == NULL) {
        w->target = strdup(w->path);
        return w->target == NULL ? -1 : aw_fail(w, err, errlen, "cannot follow the link", e);
    }
    struct stat st;
    if (stat(w->target, &st) != 0) {
        return errno == ENOENT ? open_temp(w, NULL, err, errlen)
                               : aw_fail(w, err, errlen, "cannot open", errno);
    }
    if (S_ISDIR(st.st_mode)) {
        aw_errf(err, errlen, "%s: is a directory; expected a file", w->path);
        return -1;
    }
    return S_ISREG(st.st_mode) ? open_temp(w, &st, err, errlen) : open_in_place(w, err, errlen);
}

aw_t *aw_open(const char *path, char *err, size_t errlen)
{
    if (path == NULL || path[0] == '\0') {
        aw_errf(err, errlen, "%s: expected a file name", path == NULL ? "(null)" : "(empty)");
        return NULL;
    }
    aw_t *w = calloc(1, sizeof *w);
    if (w == NULL || (w->path = strdup(path)) == NULL ||
        (strcmp(path, "-") == 0 && (w->target = strdup(path)) == NULL)) {
        aw_errf(err, errlen, "%s: out of memory", path);
        if (w != NULL) {
            aw_free(w);
        }
        return NULL;
    }
    w->fd = -1;
    if (open_target(w, err, errlen) != 0) {
        if (w->target == NULL) {
            aw_errf(err, errlen, "%s: out of memory", path);
        }
        aw_abort(w);
        return NULL;
    }
    cookie_io_functions_t io = {NULL, aw_cookie_write, NULL, aw_cookie_close};
    w->f = fopencookie(w, "w", io);
    if (w->f == NULL) {
        aw_fail(w, err, errlen, "cannot open a stream", errno);
        aw_abort(w);
        return NULL;
    }
    return w;
}

FILE *aw_file(aw_t *w)
{
    return w->f;
}

const char *aw_path(const aw_t *w)
{
    return w->path;
}

int aw_error(const aw_t *w)
{
    return w->err;
}

void aw_abort(aw_t *w)
{
    if (w == NULL) {
        return;
    }
    if (w->f != NULL) {
        w->dropping = 1;
        fclose(w->f);
    }
    if (w->own_fd && w->fd >= 0) {
        close(w->fd);
    }
    if (w->tmp != NULL) {
        unlink(w->tmp);
    }
    aw_free(w);
}

/* Make the rename itself durable; a failure here loses nothing written. */
static void sync_dir(const char *target)
{
    size_t d = aw_dir_len(target);
    char *dir = d > 0 ? strndup(target, d) : NULL;
    int fd = open(dir != NULL ? dir : ".", O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (fd >= 0) {
        (void)fsync(fd);
        close(fd);
    }
    free(dir);
}

/* fflush, fsync, close, rename: the first failure, reported. */
static int finish(aw_t *w, char *err, size_t errlen)
{
    int flushed = fflush(w->f) == 0;
    int e = errno;
    fclose(w->f);
    w->f = NULL;
    if (!flushed || w->err != 0) {
        return aw_fail(w, err, errlen, "write failed", w->err != 0 ? w->err : e);
    }
    if (w->tmp != NULL && fsync(w->fd) != 0) {
        return aw_fail(w, err, errlen, "fsync failed", errno);
    }
    if (w->own_fd) {
        int rc = close(w->fd);
        w->fd = -1;
        if (rc != 0) {
            return aw_fail(w, err, errlen, "close failed", errno);
        }
    }
    if (w->tmp != NULL && rename(w->tmp, w->target) != 0) {
        return aw_fail(w, err, errlen, "cannot rename the temporary file into place", errno);
    }
    return 0;
}

int aw_commit(aw_t *w, char *err, size_t errlen)
{
    if (w == NULL) {
        aw_errf(err, errlen, "(null): no file open for writing");
        return -1;
    }
    if (finish(w, err, errlen) != 0) {
        aw_abort(w);
        return -1;
    }
    if (w->tmp != NULL) {
        sync_dir(w->target);
    }
    aw_free(w);
    return 0;
}

int aw_write(const char *path, aw_emit_fn emit, const void *ctx, char *err, size_t errlen)
{
    aw_t *w = aw_open(path, err, errlen);
    if (w == NULL) {
        return -1;
    }
    if (emit(ctx, w->f) != 0) {
        if (w->err != 0) {
            aw_fail(w, err, errlen, "write failed", w->err);
        } else {
            aw_errf(err, errlen, "%s: cannot write the output", path);
        }
        aw_abort(w);
        return -1;
    }
    return aw_commit(w, err, errlen);
}
