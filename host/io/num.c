/* num.c: the number parser (num.h). */
#include "host/io/num.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* Not a number at all (-1), or one outside the range (-2). */
enum { NUM_NAN = -1, NUM_RANGE = -2 };

static int dbl(const char *s, double lo, double hi, double *out)
{
    if (s == NULL || *s == '\0' || isspace((unsigned char)*s)) {
        return NUM_NAN;
    }
    char *end;
    errno = 0;
    double v = strtod(s, &end);
    if (*end != '\0' || isnan(v)) {
        return NUM_NAN;
    }
    if (errno == ERANGE || !isfinite(v) || !(v >= lo && v <= hi)) {
        return NUM_RANGE;
    }
    *out = v;
    return 0;
}

/* Decimal digits, after an optional '-' when neg is allowed. */
static int digits(const char *s, int neg)
{
    if (s == NULL) {
        return 0;
    }
    s += neg && *s == '-';
    if (*s == '\0') {
        return 0;
    }
    for (; *s != '\0'; s++) {
        if (!isdigit((unsigned char)*s)) {
            return 0;
        }
    }
    return 1;
}

static int u64(const char *s, uint64_t lo, uint64_t hi, uint64_t *out)
{
    if (!digits(s, 0)) {
        return NUM_NAN;
    }
    errno = 0;
    unsigned long long v = strtoull(s, NULL, 10);
    if (errno == ERANGE || v < lo || v > hi) {
        return NUM_RANGE;
    }
    *out = (uint64_t)v;
    return 0;
}

static int lng(const char *s, long lo, long hi, long *out)
{
    if (!digits(s, 1)) {
        return NUM_NAN;
    }
    errno = 0;
    long v = strtol(s, NULL, 10);
    if (errno == ERANGE || v < lo || v > hi) {
        return NUM_RANGE;
    }
    *out = v;
    return 0;
}

static int i64(const char *s, int64_t lo, int64_t hi, int64_t *out)
{
    if (!digits(s, 1)) {
        return NUM_NAN;
    }
    errno = 0;
    long long v = strtoll(s, NULL, 10);
    if (errno == ERANGE || v < lo || v > hi) {
        return NUM_RANGE;
    }
    *out = (int64_t)v;
    return 0;
}

int num_double(const char *s, double lo, double hi, double *out)
{
    return dbl(s, lo, hi, out) == 0 ? 0 : -1;
}

int num_u64(const char *s, uint64_t lo, uint64_t hi, uint64_t *out)
{
    return u64(s, lo, hi, out) == 0 ? 0 : -1;
}

int num_long(const char *s, long lo, long hi, long *out)
{
    return lng(s, lo, hi, out) == 0 ? 0 : -1;
}

int num_i64(const char *s, int64_t lo, int64_t hi, int64_t *out)
{
    return i64(s, lo, hi, out) == 0 ? 0 : -1;
}

int num_hex64(const char *s, uint64_t *out)
{
    size_t n = 0;
    for (; s != NULL && s[n] != '\0'; n++) {
        if (!isxdigit((unsigned char)s[n]) || n == 16) {
            return -1;
        }
    }
    if (n == 0) {
        return -1;
    }
    *out = (uint64_t)strtoull(s, NULL, 16); /* at most 16 digits: no overflow */
    return 0;
}

int num_double_pair(const char *s, char sep, double lo, double hi, double *x, double *y)
{
    const char *mid = s != NULL ? strchr(s, sep) : NULL;
    char first[64];
    if (mid == NULL || (size_t)(mid - s) >= sizeof first) {
        return -1;
    }
    memcpy(first, s, (size_t)(mid - s));
    first[mid - s] = '\0';
    double a, b;
    if (dbl(first, lo, hi, &a) != 0 || dbl(mid + 1, lo, hi, &b) != 0) {
        return -1;
    }
    *x = a;
    *y = b;
    return 0;
}

static int say(int rc, const char *prog, const char *opt, const char *s, const char *what)
{
    if (rc == 0) {
        return 0;
    }
    fprintf(stderr, "%s: %s '%s' is %s; expected %s\n", prog, opt, s ? s : "",
            rc == NUM_RANGE ? "out of range" : "not a number", what);
    return -1;
}

int num_opt_double(const char *prog, const char *opt, const char *s, double lo, double hi,
                   const char *what, double *out)
{
    return say(dbl(s, lo, hi, out), prog, opt, s, what);
}

int num_opt_u64(const char *prog, const char *opt, const char *s, uint64_t lo, uint64_t hi,
                const char *what, uint64_t *out)
{
    return say(u64(s, lo, hi, out), prog, opt, s, what);
}

int num_opt_int(const char *prog, const char *opt, const char *s, int lo, int hi,
                const char *what, int *out)
{
    long v = 0;
    int rc = say(lng(s, lo, hi, &v), prog, opt, s, what);
    if (rc == 0) {
        *out = (int)v;
    }
    return rc;
}
