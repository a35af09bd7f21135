/*
 * rb_util.h: helpers shared inside host/rules (not part of the public API):
 * error strings, number formatting, whole-file reads and atomic writes.
 */
#ifndef RB_UTIL_H
#define RB_UTIL_H

#include <stddef.h>
#include <stdio.h>

#include "rb.h"

/* Largest file the reader accepts (bytes). */
#define RB_FILE_MAX ((size_t)16 * 1024 * 1024)

/* Room for a formatted number: sign, 5 integer digits, point, 16 decimals. */
#define RB_NUM_MAX 40

/* snprintf into err (if err and errlen are set); always terminated. */
void rb_errf(char *err, size_t errlen, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));

/* A rule weight in [0, 1] as Q0.15 (1 is FX_Q15_ONE), rounded to nearest.
 * -1 when w is outside [0, 1] or not finite. */
int rb_q15_from_double(double w, fx_q15_t *out);
double rb_q15_to_double(fx_q15_t w);

/* The shortest decimal (fixed notation) that reads back as v / w. */
void rb_fmt_q16(char buf[RB_NUM_MAX], fx_q16_t v);
void rb_fmt_q15(char buf[RB_NUM_MAX], fx_q15_t w);
/* v / 65536 with %.17g: the exact double, for other programs (fuzzylite). */
void rb_fmt_q16_exact(char buf[RB_NUM_MAX], fx_q16_t v);

/* 1 when s is an FCL identifier [A-Za-z_][A-Za-z0-9_]* shorter than
 * RB_NAME_MAX that is not one of the rule keywords. */
int rb_is_name(const char *s);

/* Read a whole file into a NUL-terminated heap buffer (free it).
 * 0, or -1 with err "path: why". */
int rb_slurp(const char *path, char **buf, size_t *len, char *err, size_t errlen);

/* Write path with the atomic writer (host/io/aw.h: a regular file through a
 * temporary file, fsync and rename; a device, FIFO or "-" in place; a link
 * followed): emit(ctx, f) returns 0 or -1. On any failure nothing is
 * replaced, -1 is returned with err "PATH: why". */
typedef int (*rb_emit_fn)(const void *ctx, FILE *out);
int rb_write_atomic(const char *path, rb_emit_fn emit, const void *ctx, char *err,
                    size_t errlen);

/* A term as the point list the FCL writer prints: n (2..4) points (x, y),
 * y 0 or 1 (see rb_read_var.c for the shapes). */
int rb_term_points(const fz_term_t *t, fx_q16_t x[4], int y[4]);

/* "IF a IS t AND ... THEN o IS u, ... [WITH w]" of rule r of b (FCL
 * spelling; "IF ANY" / "THEN NONE" for empty sides). */
#define RB_RULE_TEXT_MAX 2048
void rb_rule_text(const rb_block_t *b, uint16_t r, char *buf, size_t n);

/* Check a block's tables without using its pointers: capacities, names
 * (rb_is_name, unique), ranges, term shapes (not open on both sides), rule
 * indexes. 0, or -1 with err "block NAME: what is wrong". */
int rb_check_block(const rb_block_t *b, char *err, size_t errlen);
int rb_check_file(const rb_file_t *f, char *err, size_t errlen);

#endif /* RB_UTIL_H */
