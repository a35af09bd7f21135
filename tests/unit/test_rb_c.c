/* test_rb_c.c: the C table emitter and the fclc command line. The tables
 * of tests/data/fcl/nav.fcl were compiled by fclc at build time (see
 * mk/rules.mk) and are linked in: they must equal the same file read at
 * run time, field by field, and evaluate identically. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmocka.h>

#include "host/rules/fclc.h"
#include "rules/nav_tables.h"
#include "tests/unit/rb_dump.h"
#include "tests/unit/rb_testutil.h"

#ifndef FCLC_PATH
#define FCLC_PATH "build/tools/fclc"
#endif

static const fz_engine_t *const linked[3] = {&nav_BG, &nav_BL, &nav_BR};

static void test_linked_tables_match(void **state)
{
    (void)state;
    rb_file_t *f = rbt_read_file("tests/data/fcl/nav.fcl");
    assert_int_equal(f->n_blocks, 3);
    for (int k = 0; k < 3; k++) {
        assert_int_equal(fz_engine_check(linked[k]), FZ_OK);
        rbt_engine_equal(linked[k], &f->block[k].engine);
    }
    free(f);
}

static void test_linked_eval_match(void **state)
{
    (void)state;
    rb_file_t *f = rbt_read_file("tests/data/fcl/nav.fcl");
    uint64_t seed = 99;
    fz_work_t w1, w2;
    for (int k = 0; k < 3; k++) {
        const rb_block_t *b = &f->block[k];
        for (int n = 0; n < 2000; n++) {
            fx_q16_t in[FZ_MAX_INPUTS], o1[FZ_MAX_OUTPUTS], o2[FZ_MAX_OUTPUTS];
            for (int i = 0; i < b->n_inputs; i++) {
                int64_t lo = b->in[i].var.min, hi = b->in[i].var.max;
                in[i] = (fx_q16_t)(lo + (int64_t)(rbt_rand(&seed) % (uint64_t)(hi - lo + 1)));
            }
            uint32_t m1 = fz_eval(linked[k], &w1, in, o1);
            uint32_t m2 = fz_eval(&b->engine, &w2, in, o2);
            assert_int_equal(m1, m2);
            assert_memory_equal(o1, o2, sizeof(fx_q16_t) * b->n_outputs);
        }
    }
    free(f);
}

static char *emit(const rb_file_t *f, const char *prefix, const char *src, int header)
{
    char *buf = NULL;
    size_t len = 0;
    FILE *m = open_memstream(&buf, &len);
    assert_non_null(m);
    if (header) {
        assert_int_equal(rb_write_c_header(f, prefix, src, m), 0);
    } else {
        assert_int_equal(rb_write_c(f, prefix, src, m), 0);
    }
    fclose(m);
    return buf;
}

static void write_file(const char *path, const char *text)
{
    FILE *f = fopen(path, "w");
    assert_non_null(f);
    fputs(text, f);
    assert_int_equal(fclose(f), 0);
}

static char *read_file(const char *path)
{
    FILE *f = fopen(path, "rb");
    if (f == NULL) {
        return NULL;
    }
    size_t cap = 1 << 22;
    char *b = malloc(cap);
    size_t n = fread(b, 1, cap - 1, f);
    b[n] = '\0';
    fclose(f);
    return b;
}

/* Random blocks (some without rules, some with weights) emitted as C,
 * compiled with the firmware's warnings for the host and the Cortex-M4,
 * and linked with a driver that dumps the tables: the dump must equal the
 * tables in memory. */
static void test_emitted_c_compiles_and_matches(void **state)
{
    (void)state;
    char dir[256];
    rbt_tmpdir("rb_c", dir, sizeof dir);
    rb_file_t *f = malloc(sizeof *f);
    memset(f, 0, sizeof *f);
    uint64_t seed = 4242;
    f->n_blocks = RB_MAX_BLOCKS;
    for (int b = 0; b < f->n_blocks; b++) {
        char name[16];
        snprintf(name, sizeof name, "R%d", b);
        rbt_random_block(&f->block[b], &seed, name);
    }
    f->block[0].n_rules = 0; /* NULL rule tables */
    f->block[0].has_weights = 0;
    rb_block_link(&f->block[0]);
    f->block[1].has_weights = 1;
    f->block[1].n_rules = 3;
    f->block[1].rule_weight[0] = 0;
    rb_block_link(&f->block[1]);
    char path_c[512], path_h[512], path_drv[512], path_exe[512], path_out[512], cmd[4096];
    snprintf(path_c, sizeof path_c, "%s/random_tables.c", dir);
    snprintf(path_h, sizeof path_h, "%s/random_tables.h", dir);
    snprintf(path_drv, sizeof path_drv, "%s/driver.c", dir);
    snprintf(path_exe, sizeof path_exe, "%s/driver", dir);
    snprintf(path_out, sizeof path_out, "%s/driver.out", dir);
    char *c = emit(f, "rnd", "random */ tables.fcl", 0);
    char *h = emit(f, "rnd", "random */ tables.fcl", 1);
    write_file(path_c, c);
    write_file(path_h, h);
    assert_non_null(strstr(c, "random * / tables.fcl")); /* no comment end inside */
    /* The driver dumps every engine. */
    char drv[4096];
    size_t k = (size_t)snprintf(drv, sizeof drv,
                                "#include \"tests/unit/rb_dump.h\"\n#include \"random_tables.h\"\n"
                                "int main(void)\n{\n");
    for (int b = 0; b < f->n_blocks; b++) {
        k += (size_t)snprintf(drv + k, sizeof drv - k, "    rbt_dump_engine(\"%s\", &rnd_%s, stdout);\n",
                              f->block[b].name, f->block[b].name);
    }
    snprintf(drv + k, sizeof drv - k, "    return 0;\n}\n");
    write_file(path_drv, drv);
    const char *flags = "-std=c11 -O2 -Wall -Wextra -Werror -Wconversion -Wshadow "
                        "-Wstrict-prototypes -Wmissing-prototypes -I.";
    snprintf(cmd, sizeof cmd, "cc %s -c %s -o %s/host.o", flags, path_c, dir);
    assert_int_equal(system(cmd), 0);
    snprintf(cmd, sizeof cmd, "arm-none-eabi-gcc %s -mcpu=cortex-m4 -mthumb -mfloat-abi=soft -ffreestanding -c %s -o %s/arm.o",
             flags, path_c, dir);
    assert_int_equal(system(cmd), 0);
    snprintf(cmd, sizeof cmd, "cc -std=c11 -I. -I%s %s %s -o %s && %s > %s", dir, path_c, path_drv,
             path_exe, path_exe, path_out);
    assert_int_equal(system(cmd), 0);
    char *got = read_file(path_out);
    assert_non_null(got);
    char *want = NULL;
    size_t wl = 0;
    FILE *m = open_memstream(&want, &wl);
    for (int b = 0; b < f->n_blocks; b++) {
        rbt_dump_engine(f->block[b].name, &f->block[b].engine, m);
    }
    fclose(m);
    assert_string_equal(got, want);
    free(want);
    free(got);
    free(c);
    free(h);
    free(f);
}

static void test_emitted_text(void **state)
{
    (void)state;
    rb_file_t *f = rbt_read_file("tests/data/fcl/nav.fcl");
    char *c = emit(f, "nav", "nav.fcl", 0);
    assert_non_null(strstr(c, "Generated by fclc from nav.fcl"));
    assert_non_null(strstr(c, "#include \"firmware/fuzzy/fz.h\""));
    assert_non_null(strstr(c, " *   input  0 GoalDist: 0=Near 1=Medium 2=Far\n"));
    assert_non_null(strstr(c, "    /* 0 Near: (0.25, 1) (1, 0) */\n"));
    assert_non_null(strstr(c, ".rise_r = 0x0000000000000000ULL, .fall_r = 0x00000000AAA95555ULL, .flags = 0x01u}"));
    assert_non_null(strstr(c, "/* 4: IF GoalAngle IS Left THEN Speed IS Slow, Turn IS Left WITH 0.8 */\n    FZ_ANY, 2u,"));
    assert_non_null(strstr(c, "extern const fz_engine_t nav_BG;\nconst fz_engine_t nav_BG = {"));
    assert_non_null(strstr(c, "    .rule_weight = nav_BG_rule_weight,\n"));
    char *h = emit(f, "nav", "nav.fcl", 1);
    assert_non_null(strstr(h, "#ifndef FCLC_NAV_H\n#define FCLC_NAV_H\n"));
    assert_non_null(strstr(h, "/* inputs: Left Front; outputs: Speed Turn */\nextern const fz_engine_t nav_BL;\n"));
    free(h);
    free(c);
    /* tipper has no weights. */
    rb_file_t *g = rbt_read_file("tests/data/fcl/tipper.fcl");
    c = emit(g, "t", "tipper.fcl", 0);
    assert_non_null(strstr(c, "    .rule_weight = NULL,\n"));
    assert_null(strstr(c, "t_tipper_rule_weight"));
    free(c);
    /* Bad prefixes and tables are refused. */
    FILE *null = fopen("/dev/null", "w");
    assert_int_equal(rb_write_c(f, "1abc", "x", null), -1);
    assert_int_equal(rb_write_c(f, "a-b", "x", null), -1);
    assert_int_equal(rb_write_c(f, "", "x", null), -1);
    assert_int_equal(rb_write_c(f, NULL, "x", null), -1);
    assert_int_equal(rb_write_c_header(f, "a b", "x", null), -1);
    assert_int_equal(rb_write_c(f, "ok", NULL, null), 0);
    f->block[0].rule_out[0] = 9;
    assert_int_equal(rb_write_c(f, "ok", "x", null), -1);
    fclose(null);
    free(g);
    free(f);
}

/* ---- fclc ---------------------------------------------------------------- */

/* fclc_main on a NULL-terminated argument list. */
static int fclc_v(const char **v)
{
    int n = 0;
    while (v[n] != NULL) {
        n++;
    }
    return fclc_main(n, (char **)v);
}
#define fclc(...) fclc_v((const char *[]){"fclc", __VA_ARGS__, NULL})

static void test_fclc_usage_errors(void **state)
{
    (void)state;
    assert_int_equal(fclc("--help"), FCLC_OK);
    assert_int_equal(fclc(NULL), FCLC_USAGE);
    assert_int_equal(fclc("tests/data/fcl/nav.fcl", "--bogus"), FCLC_USAGE);
    assert_int_equal(fclc("tests/data/fcl/nav.fcl", "tests/data/fcl/wall.fcl"), FCLC_USAGE);
    assert_int_equal(fclc("tests/data/fcl/nav.fcl", "--prefix", "9lives"), FCLC_USAGE);
    assert_int_equal(fclc("tests/data/fcl/nav.fcl", "--prefix"), FCLC_USAGE);
    assert_int_equal(fclc("tests/data/fcl/nav.fcl", "-o"), FCLC_USAGE);
    assert_int_equal(fclc("tests/data/fcl/nav.fcl", "--fll", "BG", "--fcl"), FCLC_USAGE);
    assert_int_equal(fclc("tests/data/fcl/nav.fcl", "--fll", "BG", "--resolution", "0"), FCLC_USAGE);
    assert_int_equal(fclc("tests/data/fcl/nav.fcl", "--fll", "BG", "--resolution", "12x"), FCLC_USAGE);
    /* getopt_long: --opt=value, options before the file; numbers by host/io/num.h. */
    assert_int_equal(fclc("--fll=BG", "--resolution=+5", "tests/data/fcl/nav.fcl"), FCLC_USAGE);
    assert_int_equal(fclc("--fll=BG", "--resolution=50", "--output=/dev/null",
                          "tests/data/fcl/nav.fcl"), FCLC_OK);
    assert_int_equal(fclc("tests/data/fcl/nav.fcl", "-x"), FCLC_USAGE);
    assert_int_equal(fclc("tests/data/fcl/nav.fcl", "--fll", "NOPE", "-o", "/dev/null"), FCLC_USAGE);
    assert_int_equal(fclc("tests/data/fcl/no-such.fcl"), FCLC_IO);
    assert_int_equal(fclc("tests/data/fcl/bad/gauss.fcl", "-o", "/dev/null"), FCLC_BAD_INPUT);
    assert_int_equal(fclc("tests/data/fcl/nav.fcl", "-o", "build/test-tmp/no/such/dir/x.c"), FCLC_IO);
}

static void test_fclc_outputs(void **state)
{
    (void)state;
    char dir[256], out[512], err[RB_ERR_MAX];
    rbt_tmpdir("rb_c", dir, sizeof dir);
    rb_file_t *f = rbt_read_file("tests/data/fcl/nav.fcl");
    /* C tables, default prefix from the file name. */
    snprintf(out, sizeof out, "%s/nav.c", dir);
    assert_int_equal(fclc("tests/data/fcl/nav.fcl", "-o", out), FCLC_OK);
    char *got = read_file(out);
    char *want = emit(f, "nav", "tests/data/fcl/nav.fcl", 0);
    assert_string_equal(got, want);
    free(got);
    free(want);
    /* A header when OUT ends in .h, and with --header. */
    snprintf(out, sizeof out, "%s/nav.h", dir);
    assert_int_equal(fclc("tests/data/fcl/nav.fcl", "-o", out, "--prefix", "ctl"), FCLC_OK);
    got = read_file(out);
    want = emit(f, "ctl", "tests/data/fcl/nav.fcl", 1);
    assert_string_equal(got, want);
    free(got);
    snprintf(out, sizeof out, "%s/nav_h.txt", dir);
    assert_int_equal(fclc("tests/data/fcl/nav.fcl", "--header", "--prefix", "ctl", "-o", out), FCLC_OK);
    got = read_file(out);
    assert_string_equal(got, want);
    free(got);
    free(want);
    /* Normalised FCL reads back into the same tables. */
    snprintf(out, sizeof out, "%s/nav_norm.fcl", dir);
    assert_int_equal(fclc("tests/data/fcl/nav.fcl", "--fcl", "-o", out), FCLC_OK);
    rb_file_t *g = rbt_read_file(out);
    rbt_file_equal(f, g);
    free(g);
    /* FLL of one block. */
    snprintf(out, sizeof out, "%s/bl.fll", dir);
    assert_int_equal(fclc("tests/data/fcl/nav.fcl", "--fll", "BL", "--resolution", "250", "-o", out), FCLC_OK);
    got = read_file(out);
    assert_non_null(strstr(got, "Engine: BL\n"));
    assert_non_null(strstr(got, "defuzzifier: Centroid 250\n"));
    free(got);
    /* The trainer's way in: its own argv[0], the remaining arguments. */
    snprintf(out, sizeof out, "%s/trainer.c", dir);
    const char *argv[] = {"trainer export", "tests/data/fcl/tipper.fcl", "-o", out, NULL};
    assert_int_equal(fclc_main(4, (char **)argv), FCLC_OK);
    got = read_file(out);
    assert_non_null(strstr(got, "const fz_engine_t tipper_tipper = {"));
    free(got);
    /* Nothing temporary is left behind. */
    snprintf(err, sizeof err, "ls -a %s | grep -c '\\.tmp\\.' >/dev/null", dir);
    assert_int_not_equal(system(err), 0);
    free(f);
}

/* The binary: exit codes and the file:line: message on stderr. */
static void test_fclc_binary(void **state)
{
    (void)state;
    FILE *p = popen(FCLC_PATH " tests/data/fcl/bad/tipper_or.fcl -o /dev/null 2>&1", "r");
    assert_non_null(p);
    char line[RB_ERR_MAX] = "";
    if (fgets(line, sizeof line, p) == NULL) {
        line[0] = '\0';
    }
    int st = pclose(p);
    assert_true(WIFEXITED(st));
    assert_int_equal(WEXITSTATUS(st), 1);
    assert_true(strncmp(line, "tests/data/fcl/bad/tipper_or.fcl:29: OR in rules is not supported", 65) == 0);
    st = system(FCLC_PATH " --bogus >/dev/null 2>&1");
    assert_int_equal(WEXITSTATUS(st), 2);
    st = system(FCLC_PATH " tests/data/fcl/nope.fcl >/dev/null 2>&1");
    assert_int_equal(WEXITSTATUS(st), 3);
    st = system(FCLC_PATH " --help | grep -q 'Exit codes: 0 ok, 1 bad input file'");
    assert_int_equal(WEXITSTATUS(st), 0);
    st = system(FCLC_PATH " tests/data/fcl/nav.fcl --fll BG | fuzzylite -i /dev/stdin -of fll >/dev/null 2>&1 || "
                "! command -v fuzzylite >/dev/null");
    assert_int_equal(WEXITSTATUS(st), 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_linked_tables_match),
        cmocka_unit_test(test_linked_eval_match),
        cmocka_unit_test(test_emitted_c_compiles_and_matches),
        cmocka_unit_test(test_emitted_text),
        cmocka_unit_test(test_fclc_usage_errors),
        cmocka_unit_test(test_fclc_outputs),
        cmocka_unit_test(test_fclc_binary),
    };
    return cmocka_run_group_tests_name("rb_c", tests, NULL, NULL);
}
