/*
 * trainer_optab.h: a command's options declared once, as a table of rows,
 * from which its getopt_long parser, its --help and the validation of every
 * value come (`./trainer [learn]`, trainer_learn_opts.c; `./trainer pitt`,
 * trainer_pitt.c; `./trainer eval`, trainer_eval_opts.c; `./trainer vote`,
 * trainer_vote.c).
 *
 * A row is one option: its long name (and short letter), what its value is
 * (the kind, the bounds, the words it may be), where the value goes (a
 * field of the command's values struct) and its --help text. Adding an
 * option is adding a row (and an id). A value that needs more than a kind
 * gives a setter; checks between options stay with the command.
 *
 * Messages go to stderr as "PROG: --OPT 'ARG': expected EXPECTED"; the
 * exit codes are the command's (2 for a bad option). A function that
 * reports returns -1. Numbers are read by host/io/num.h: the whole word,
 * decimal digits only for a count.
 */
#ifndef TRAINER_OPTAB_H
#define TRAINER_OPTAB_H

#include <stddef.h>
#include <stdio.h>

typedef enum {
    OPTAB_HEADING, /* no option: name is a heading of --help */
    OPTAB_HELP,    /* --help: optab_parse stops with OPTAB_HELP_ASKED */
    OPTAB_GIVEN,   /* no field: only given[] says it was there */
    OPTAB_FLAG,    /* no value; the field (an integer) := value */
    OPTAB_STR,     /* the field (const char *) := the value, as it is */
    OPTAB_COUNT,   /* a whole number from lo to hi (an unsigned field of any width) */
    OPTAB_NUM,     /* a finite number from lo to hi (double) */
    OPTAB_Q16,     /* a number from lo to hi, as fx_q16_t */
    OPTAB_RATE,    /* a number from lo to hi, as lcs_rate_t (LCS_RATE_ONE = 1) */
    OPTAB_PROB,    /* a probability from 0 to 1, as fx_q16_t */
    OPTAB_CHOICE,  /* one of choices' words; its value into the field (an integer) */
    OPTAB_SET,     /* set() takes the value */
    OPTAB_DO,      /* no value; set() is called with arg NULL (an option that sets
                      several fields, in its place among the others) */
} optab_kind_t;

typedef struct {
    const char *word;
    int value;
} optab_choice_t;

typedef struct optab_row {
    const char *name;  /* the long option, without "--"; OPTAB_HEADING: the heading */
    char short_name;   /* 0: none */
    int id;            /* the command's number for it: given[id] (0 .. OPTAB_MAX_IDS - 1) */
    optab_kind_t kind;
    const char *arg;   /* the value's name in --help (NULL: no value; OPTAB_CHOICE:
                          the words joined by '|' when NULL) */
    size_t off, size;  /* the field in the values struct (OPTAB_FIELD) */
    double lo, hi;     /* OPTAB_NUM, OPTAB_Q16, OPTAB_RATE */
    unsigned long long min, max; /* OPTAB_COUNT */
    int value;         /* OPTAB_FLAG: what the field becomes */
    const optab_choice_t *choices; /* OPTAB_CHOICE: ends with {NULL, 0} */
    /* OPTAB_SET: 0, or -1 reported; opt is "--NAME" */
    int (*set)(const char *prog, const char *opt, const char *arg, void *vals,
               const struct optab_row *row);
    /* OPTAB_COUNT, OPTAB_NUM, OPTAB_Q16, OPTAB_RATE: the EXPECTED of the
     * message instead of "a whole number from LO to HI" (NULL: that) */
    const char *expect;
    unsigned flags;    /* OPTAB_FIRST, and the command's own bits from OPTAB_OWN */
    /* --help: '\n' starts a continuation line; "{}" (OPTAB_COUNT, OPTAB_PROB)
     * stands for the field's value in the defaults given to optab_usage */
    const char *help;
} optab_row_t;

/* The field of a values struct of type T, for a row: .off and .size. */
#define OPTAB_FIELD(T, f) .off = offsetof(T, f), .size = sizeof(((T *)0)->f)

enum {
    OPTAB_FIRST = 1u, /* parsed in optab_parse's first pass too */
    OPTAB_OWN = 2u,   /* the command's flags: OPTAB_OWN << 0, << 1, ... */
};
#define OPTAB_MAX_IDS 128

typedef struct {
    const char *prog;        /* the command as its messages name it */
    const optab_row_t *rows;
    int n_rows;
    int width;               /* --help's option column */
    const char *intro;       /* --help before the options */
    const char *outro;       /* and after them */
    int words;               /* 1: words after the options are the command's
                                (optab_parse leaves optind at the first) */
} optab_t;

typedef enum {
    OPTAB_GO = 0,    /* every option taken */
    OPTAB_HELP_ASKED = 1, /* --help: the command prints optab_usage and exits 0 */
    OPTAB_BAD = -1,  /* a bad command line, reported: exit 2 */
} optab_result_t;

/* Option values and their messages, for setters and commands.
 * "PROG: OPT 'ARG': expected EXPECTED"; -1. */
int optab_bad(const char *prog, const char *opt, const char *arg, const char *expected);
/* A whole number from lo to hi, decimal digits only. 0, or -1 reported. */
int optab_count(const char *prog, const char *opt, const char *arg, unsigned long long lo,
                      unsigned long long hi, unsigned long long *out);
/* A finite number from lo to hi. 0, or -1 reported. */
int optab_num(const char *prog, const char *opt, const char *arg, double lo, double hi,
                    double *out);
/* getopt_long's answer for a bad option (':' a missing value, anything
 * else an unknown option; on is the word it was in): reported. */
void optab_unknown(const char *prog, int c, const char *on);
/* A word after the options: reported. */
void optab_extra(const char *prog, const char *arg);

/* Parse argv[1..argc-1] into vals, in order, stopping at the first bad
 * option or --help (the options before it taken). given (OPTAB_MAX_IDS entries) marks every option met
 * (before its value is checked), when not NULL. first_pass: only the
 * OPTAB_FIRST rows are taken, everything else (unknown options too) passed
 * over, so that the values that decide defaults are known before the rest
 * is parsed with the same abbreviations. Words after the options are bad
 * unless the table takes words. */
optab_result_t optab_parse(const optab_t *t, int argc, char **argv, void *vals,
                           unsigned char *given, int first_pass);

/* --help: intro, a line per row (defaults: a values struct holding the
 * defaults, for "{}"; NULL when no row has one), outro. */
void optab_usage(const optab_t *t, const void *defaults, FILE *f);

/* The row with this id; NULL when none. */
const optab_row_t *optab_row(const optab_t *t, int id);

#endif /* TRAINER_OPTAB_H */
