/* aw_path.c: the atomic writer's names: following symbolic links, and the
 * temporary file beside the target. */
#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <stdatomic.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "host/io/aw_i.h"

/* As many links as the kernel follows before ELOOP (Linux: 40). */
#define AW_MAX_LINKS 40
/* Tries at a free temporary name before giving up. */
#define AW_TEMP_TRIES 100

size_t aw_dir_len(const char *path)
{
    const char *slash = strrchr(path, '/');
    return slash == NULL ? 0 : (size_t)(slash - path) + 1;
}

/* The next name along a link: an absolute target as it is, a relative one
 * from the link's directory. */
static char *link_next(const char *p, const char *link, size_t n)
{
    size_t d = link[0] == '/' ? 0 : aw_dir_len(p);
    char *next = malloc(d + n + 1);
    if (next != NULL) {
        memcpy(next, p, d);
        memcpy(next + d, link, n + 1);
    }
    return next;
}

char *aw_follow(const char *path, int *e)
{
    char *p = strdup(path);
    for (int hops = 0; p != NULL; hops++) {
        struct stat st;
        if (lstat(p, &st) != 0 || !S_ISLNK(st.st_mode)) {
            return p; /* not a link (or not there): the caller's stat decides */
        }
        char link[PATH_MAX];
        ssize_t n = hops < AW_MAX_LINKS ? readlink(p, link, sizeof link - 1) : -1;
        if (n < 0) {
            *e = hops < AW_MAX_LINKS ? errno : ELOOP;
            free(p);
            return NULL;
        }
        link[n] = '\0';
        char *next = link_next(p, link, (size_t)n);
        free(p);
        p = next;
    }
    *e = ENOMEM;
    return NULL;
}

/* Six name characters that differ between processes, threads and calls. */
static void temp_suffix(char out[7])
{
    static atomic_uint seq;
    static const char digits[] = "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789";
    struct timespec ts;
    clock_gettime(CLOCK_REALTIME, &ts);
    uint64_t x = (uint64_t)getpid() * 0x9E3779B97F4A7C15u ^ (uint64_t)ts.tv_nsec ^
                 ((uint64_t)atomic_fetch_add(&seq, 1u) << 32);
    x ^= x >> 29;
    x *= 0xBF58476D1CE4E5B9u;
    x ^= x >> 32;
    for (int i = 0; i < 6; i++, x /= 62) {
        out[i] = digits[x % 62];
    }
    out[6] = '\0';
}

int aw_make_temp(const char *target, char **tmp)
{
    size_t d = aw_dir_len(target), n = strlen(target);
    char *t = malloc(n + 16);
    if (t == NULL) {
        errno = ENOMEM;
        return -1;
    }
    for (int i = 0; i < AW_TEMP_TRIES; i++) {
        char sfx[7];
        temp_suffix(sfx);
        snprintf(t, n + 16, "%.*s.%s.tmp.%s", (int)d, target, target + d, sfx);
        /* Not mkstemp: its 0600 would ignore the umask a plain fopen obeys. */
        int fd = open(t, O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
        if (fd >= 0) {
            *tmp = t;
            return fd;
        }
        if (errno != EEXIST) {
            break;
        }
    }
    int e = errno;
    free(t);
    errno = e;
    return -1;
}
