/*
 * num.h: the one number parser of the host programs, for command-line
 * values and the numbers of text files alike.
 *
 *   double rate;
 *   if (num_opt_double("sim: serve", "--rate", optarg, 0.1, 1000, "0.1..1000 Hz",
 *                      &rate) != 0) {
 *       return 2;   // the message is on stderr
 *   }
 *
 * The whole string must be the number: no leading or trailing space, not
 * empty. num_double takes what strtod takes (decimal, exponent, hex
 * floats), finite and not out of double's range (ERANGE). num_u64 and
 * num_long take decimal digits only (num_long a leading '-' too): no
 * sign for num_u64, no 0x, no octal (a leading 0 is just a 0), so that a
 * seed means the same to every program; num_i64 is num_long for int64_t.
 * num_hex64 takes 1 to 16 hexadecimal digits only (no 0x, no sign).
 * num_double_pair takes two of num_double's numbers with one sep between
 * them ("4.5,-1"). Each checks lo <= value <= hi and leaves *out alone
 * when it fails.
 *
 * The num_opt_ forms are for command lines: on failure they print
 *   "PROG: OPT 'VALUE' is not a number; expected WHAT"  or
 *   "PROG: OPT 'VALUE' is out of range; expected WHAT"
 * on stderr and return -1; the program exits 2 (bad command line).
 * Thread-safe; no allocation.
 */
#ifndef NUM_H
#define NUM_H

#include <stdint.h>

/* 0, or -1 when s is not such a number or is outside [lo, hi]. */
int num_double(const char *s, double lo, double hi, double *out);
int num_u64(const char *s, uint64_t lo, uint64_t hi, uint64_t *out);
int num_long(const char *s, long lo, long hi, long *out);
int num_i64(const char *s, int64_t lo, int64_t hi, int64_t *out);
int num_hex64(const char *s, uint64_t *out);
int num_double_pair(const char *s, char sep, double lo, double hi, double *x, double *y);

/* The same, with the message above on stderr when it fails. */
int num_opt_double(const char *prog, const char *opt, const char *s, double lo, double hi,
                   const char *what, double *out);
int num_opt_u64(const char *prog, const char *opt, const char *s, uint64_t lo, uint64_t hi,
                const char *what, uint64_t *out);
int num_opt_int(const char *prog, const char *opt, const char *s, int lo, int hi,
                const char *what, int *out);

#endif /* NUM_H */
