/*
 * world_parse_i.h: internals shared by the world parser's three files:
 * world_parse.c (lines, the world's own statements, obstacles),
 * world_parse_robot.c (robot, sensor, laser, sonar-ring, pose) and
 * world_parse_util.c (messages, numbers, names), which the other two call
 * and which calls neither. Not a public API.
 */
#ifndef WORLD_PARSE_I_H
#define WORLD_PARSE_I_H

#include "host/simulator/world.h"

/* The parse in progress: the world being filled, where we are. */
typedef struct {
    world_t *w;
    const char *fname;
    int line;
    char *err;
    size_t err_len;
    int world_line, bounds_line;
} wp_ctx;

/* world_parse_util.c. Set the message "fname:line: ..." (printf-style); returns -1. */
int wp_err(wp_ctx *c, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
/* A whole token as a finite number within +-1e6: 0, or -1. */
int wp_num(const char *tok, double *out);
/* tok[0..n-1] as numbers into v, or an error naming the statement's usage. */
int wp_nums(wp_ctx *c, char **tok, int n, double *v, const char *usage);
/* 1..31 of A-Z a-z 0-9 _ - . */
int wp_name_ok(const char *s);
/* "KW takes WANT values, got GOT; expected 'USAGE'"; returns -1. */
int wp_count_err(wp_ctx *c, const char *kw, int got, const char *want, const char *usage);

/* The statements of world_parse_robot.c: tok[0] is the keyword, n tokens. */
int wp_robot(wp_ctx *c, char **tok, int n);
int wp_sensor(wp_ctx *c, char **tok, int n);
int wp_laser(wp_ctx *c, char **tok, int n);
int wp_sonar_ring(wp_ctx *c, char **tok, int n);
int wp_pose(wp_ctx *c, char **tok, int n);

#endif /* WORLD_PARSE_I_H */
