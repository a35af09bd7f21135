/* num.c: the number parser (num.h). */
#include "host/io/num.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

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
