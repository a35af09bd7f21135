/* test_optab.c: options from a table (host/trainer/trainer_optab.h): counts
 * and numbers by num.h with the bounds or the row's own words in the
 * message, choices, an OPTAB_DO option in its place among the others,
 * words after the options only where the table takes them, --help with the
 * defaults. */
#include <stdio.h>
#include <string.h>
#include <getopt.h>

#include "test_stderr.h"
#include "test_util.h"

#include "host/trainer/trainer_optab.h"

typedef struct {
    unsigned seeds;
    unsigned long long base;
    double rate;
    int no_guard, paper, quiet;
    const char *out;
} vals_t;

static int set_paper(const char *prog, const char *opt, const char *arg, void *vals,
                     const optab_row_t *row)
{
    (void)prog;
    (void)opt;
    (void)row;
    assert_null(arg);
    vals_t *v = vals;
    v->paper = 1;
    v->no_guard = 1;
    return 0;
}

static const optab_choice_t on_off[] = {{"on", 0}, {"off", 1}, {NULL, 0}};

#define F(f) OPTAB_FIELD(vals_t, f)
enum { O_SEEDS, O_BASE, O_RATE, O_GUARD, O_PAPER, O_OUT, O_QUIET, O_HELP };
static const optab_row_t rows[] = {
    {"seeds", 0, O_SEEDS, OPTAB_COUNT, "N", F(seeds), .min = 1, .max = 100,
     .expect = "a count from 1", .help = "simulations ({})"},
    {"base", 0, O_BASE, OPTAB_COUNT, "B", F(base), .max = 9, .help = "the base"},
    {"rate", 0, O_RATE, OPTAB_NUM, "HZ", F(rate), .lo = 0.5, .hi = 10, .help = "the rate"},
    {"guard", 0, O_GUARD, OPTAB_CHOICE, F(no_guard), .choices = on_off, .help = "the guard"},
    {"paper", 0, O_PAPER, OPTAB_DO, .set = set_paper, .help = "the paper's"},
    {"out", 'o', O_OUT, OPTAB_STR, "F", F(out), .help = "the output"},
    {"quiet", 0, O_QUIET, OPTAB_FLAG, F(quiet), .value = 1, .help = "quiet"},
    {"help", 'h', O_HELP, OPTAB_HELP, .help = NULL},
};
static const optab_t table = {"p", rows, (int)(sizeof rows / sizeof rows[0]), 12, "intro\n",
                              "outro\n", 0};
static const optab_t with_words = {"p", rows, (int)(sizeof rows / sizeof rows[0]), 12, "", "",
                                   1};

/* What the parse of the words printed on stderr, into err. */
static char err[1024];
static optab_result_t parse(const optab_t *t, const char *line, vals_t *v, unsigned char *given,
                            char **argv_out, int *argc_out)
{
    static char buf[512];
    static char *argv[32];
    snprintf(buf, sizeof buf, "p %s", line);
    int argc = 0;
    for (char *w = strtok(buf, " "); w != NULL && argc < 31; w = strtok(NULL, " ")) {
        argv[argc++] = strcmp(w, "''") == 0 ? (char *)"" : w;
    }
    argv[argc] = NULL;
    memset(v, 0, sizeof *v);
    v->seeds = 5;
    test_stderr_t c;
    test_stderr_begin(&c);
    optab_result_t r = optab_parse(t, argc, argv, v, given, 0);
    test_stderr_end(&c);
    snprintf(err, sizeof err, "%s", c.text);
    if (argv_out != NULL) {
        *argc_out = argc;
        memcpy(argv_out, argv, sizeof argv);
    }
    return r;
}

static void test_counts_and_numbers(void **st)
{
    (void)st;
    vals_t v;
    assert_int_equal(parse(&table, "--seeds 100 --base 9 --rate 0.5", &v, NULL, NULL, NULL),
                     OPTAB_GO);
    assert_int_equal(v.seeds, 100);
    assert_true(v.base == 9 && v.rate == 0.5);
    assert_string_equal(err, "");
    /* the row's own words, or the bounds */
    assert_int_equal(parse(&table, "--seeds 0", &v, NULL, NULL, NULL), OPTAB_BAD);
    assert_string_equal(err, "p: --seeds '0': expected a count from 1\n");
    assert_int_equal(parse(&table, "--base 10", &v, NULL, NULL, NULL), OPTAB_BAD);
    assert_string_equal(err, "p: --base '10': expected a whole number from 0 to 9\n");
    assert_int_equal(parse(&table, "--rate 11", &v, NULL, NULL, NULL), OPTAB_BAD);
    assert_string_equal(err, "p: --rate '11': expected a number from 0.5 to 10\n");
    /* num.h's words: the whole word, digits only for a count */
    const char *bad[] = {"--seeds +5", "--seeds 5x", "--seeds ''", "--seeds 4294967297",
                         "--base -1", "--base 0x1", "--rate inf", "--rate nan", "--rate 1e999",
                         "--rate 2x", "--rate ''"};
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        assert_int_equal(parse(&table, bad[i], &v, NULL, NULL, NULL), OPTAB_BAD);
        assert_non_null(strstr(err, "': expected "));
    }
    assert_int_equal(parse(&table, "--rate 0x2", &v, NULL, NULL, NULL), OPTAB_GO);
    assert_true(v.rate == 2);
}

static void test_choices_and_order(void **st)
{
    (void)st;
    vals_t v;
    unsigned char given[OPTAB_MAX_IDS] = {0};
    assert_int_equal(parse(&table, "--paper --guard on", &v, given, NULL, NULL), OPTAB_GO);
    assert_true(v.paper && v.no_guard == 0); /* the later option wins */
    assert_true(given[O_PAPER] && given[O_GUARD] && !given[O_SEEDS]);
    assert_int_equal(parse(&table, "--guard on --paper", &v, NULL, NULL, NULL), OPTAB_GO);
    assert_true(v.paper && v.no_guard == 1);
    assert_int_equal(parse(&table, "--guard ON", &v, NULL, NULL, NULL), OPTAB_BAD);
    assert_string_equal(err, "p: --guard 'ON': expected on or off\n");
    assert_int_equal(parse(&table, "--paper=x", &v, NULL, NULL, NULL), OPTAB_BAD);
    assert_int_equal(parse(&table, "--nosuch", &v, NULL, NULL, NULL), OPTAB_BAD);
    assert_string_equal(err, "p: unknown option '--nosuch' (p --help lists them)\n");
    assert_int_equal(parse(&table, "--seeds", &v, NULL, NULL, NULL), OPTAB_BAD);
    assert_string_equal(err, "p: --seeds needs a value\n");
}

static void test_words(void **st)
{
    (void)st;
    vals_t v;
    char *argv[32];
    int argc = 0;
    assert_int_equal(parse(&table, "-o x a.fcl", &v, NULL, NULL, NULL), OPTAB_BAD);
    assert_string_equal(err, "p: unexpected argument 'a.fcl'\n");
    assert_int_equal(parse(&with_words, "a.fcl -o x --quiet b.fcl", &v, NULL, argv, &argc),
                     OPTAB_GO);
    assert_string_equal(v.out, "x");
    assert_int_equal(v.quiet, 1);
    assert_int_equal(argc - optind, 2); /* the words, after the options */
    assert_string_equal(argv[optind], "a.fcl");
    assert_string_equal(argv[optind + 1], "b.fcl");
}

static void test_help(void **st)
{
    (void)st;
    vals_t v;
    assert_int_equal(parse(&table, "--quiet -h --seeds 0", &v, NULL, NULL, NULL),
                     OPTAB_HELP_ASKED);
    assert_int_equal(v.quiet, 1);
    char text[2048];
    FILE *f = fmemopen(text, sizeof text, "w");
    assert_non_null(f);
    vals_t d = {.seeds = 7};
    optab_usage(&table, &d, f);
    fclose(f);
    assert_non_null(strstr(text, "intro\n  --seeds N    simulations (7)\n"));
    assert_non_null(strstr(text, "  --guard on|off  the guard\n"));
    assert_non_null(strstr(text, "  -o, --out F  the output\n"));
    assert_non_null(strstr(text, "  -h, --help\noutro\n"));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_counts_and_numbers),
        cmocka_unit_test(test_choices_and_order),
        cmocka_unit_test(test_words),
        cmocka_unit_test(test_help),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
