/* test_rb_write.c: the FCL writer: what it writes reads back into the same
 * tables, bit for bit; atomic saves; the shortest-decimal numbers. */
#include <dirent.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <unistd.h>

#include <cmocka.h>

#include "host/rules/rb_util.h"
#include "tests/unit/rb_testutil.h"

/* Write f as FCL into a heap string (free it). */
static char *write_text(const rb_file_t *f)
{
    char *buf = NULL;
    size_t len = 0;
    FILE *m = open_memstream(&buf, &len);
    assert_non_null(m);
    assert_int_equal(rb_write_fcl(f, m), 0);
    assert_int_equal(fclose(m), 0);
    return buf;
}

static void round_trip(const rb_file_t *f)
{
    char *text = write_text(f);
    rb_file_t *g = malloc(sizeof *g);
    char err[RB_ERR_MAX];
    int rc = rb_read_fcl_text("written.fcl", text, strlen(text), g, err, sizeof err);
    if (rc != 0) {
        fprintf(stderr, "%s\n--- reading it back: %s\n", text, err);
    }
    assert_int_equal(rc, 0);
    rbt_file_equal(f, g);
    /* Writing again gives the same text. */
    char *again = write_text(g);
    assert_string_equal(text, again);
    free(again);
    free(text);
    free(g);
}

static void test_round_trip_data_files(void **state)
{
    (void)state;
    static const char *const files[] = {"tests/data/fcl/nav.fcl", "tests/data/fcl/tipper.fcl",
                                        "tests/data/fcl/wall.fcl"};
    for (size_t i = 0; i < sizeof files / sizeof files[0]; i++) {
        rb_file_t *f = rbt_read_file(files[i]);
        round_trip(f);
        free(f);
    }
}

static void test_round_trip_random_blocks(void **state)
{
    (void)state;
    uint64_t seed = 0x9E3779B97F4A7C15ULL;
    rb_file_t *f = malloc(sizeof *f);
    for (int n = 0; n < 300; n++) {
        memset(f, 0, sizeof *f);
        f->n_blocks = 1 + (int)(rbt_rand(&seed) % RB_MAX_BLOCKS);
        for (int b = 0; b < f->n_blocks; b++) {
            char name[16];
            snprintf(name, sizeof name, "B%d", b);
            rbt_random_block(&f->block[b], &seed, name);
        }
        round_trip(f);
    }
    free(f);
}

static void test_text_is_readable(void **state)
{
    (void)state;
    rb_file_t *f = rbt_read_file("tests/data/fcl/nav.fcl");
    char *text = write_text(f);
    assert_non_null(strstr(text, "FUNCTION_BLOCK BG\n"));
    assert_non_null(strstr(text, "    RANGE := (0 .. 5);\n"));
    assert_non_null(strstr(text, "    TERM Near := (0.25, 1) (1, 0);\n"));
    assert_non_null(strstr(text, "    TERM Stop := (0, 0) (0, 1) (0.1, 0);\n"));
    assert_non_null(strstr(text, "    DEFAULT := 0.1;\n"));
    assert_non_null(strstr(text, "    METHOD : COG;\n"));
    assert_non_null(strstr(text, "    AND : MIN;\n    ACT : MIN;\n    ACCU : MAX;\n"));
    assert_non_null(strstr(text, "    RULE 1 : IF GoalDist IS Near THEN Speed IS Stop;\n"));
    assert_non_null(strstr(text, "    RULE 4 : IF GoalAngle IS Left THEN Speed IS Slow, Turn IS Left WITH 0.8;\n"));
    assert_null(strstr(text, "WITH 1"));
    assert_null(strstr(text, "IF ANY"));
    free(text);
    free(f);
}

static void test_any_none_written(void **state)
{
    (void)state;
    rb_file_t *f = rbt_read("r.fcl",
                            "FUNCTION_BLOCK b VAR_INPUT x : REAL; END_VAR VAR_OUTPUT y : REAL; END_VAR "
                            "FUZZIFY x TERM lo := (0,1)(1,0); END_FUZZIFY "
                            "DEFUZZIFY y TERM a := (0,0)(1,1)(2,0); END_DEFUZZIFY "
                            "RULEBLOCK r RULE 1 : IF ANY THEN y IS a WITH 0.5; RULE 2 : IF x IS lo THEN NONE; "
                            "END_RULEBLOCK END_FUNCTION_BLOCK");
    char *text = write_text(f);
    assert_non_null(strstr(text, "RULE 1 : IF ANY THEN y IS a WITH 0.5;"));
    assert_non_null(strstr(text, "RULE 2 : IF x IS lo THEN NONE;"));
    free(text);
    round_trip(f);
    free(f);
}

/* Every Q15.16 value prints as a decimal that reads back as itself. */
static void test_shortest_decimals(void **state)
{
    (void)state;
    uint64_t seed = 12345;
    char buf[RB_NUM_MAX];
    for (int k = 0; k < 400000; k++) {
        fx_q16_t v;
        if (k < 131072) {
            v = k - 65536; /* every value in [-1, 1) */
        } else {
            v = (fx_q16_t)(uint32_t)rbt_rand(&seed);
        }
        if (k == 0 || v == INT32_MIN) {
            v = INT32_MAX; /* INT32_MIN is -32768, which files cannot hold */
        }
        rb_fmt_q16(buf, v);
        fx_q16_t back;
        assert_int_equal(rb_q16_from_double(strtod(buf, NULL), &back), 0);
        assert_int_equal(back, v);
    }
    for (int w = 0; w <= FX_Q15_ONE; w++) {
        rb_fmt_q15(buf, (fx_q15_t)w);
        fx_q15_t back;
        assert_int_equal(rb_q15_from_double(strtod(buf, NULL), &back), 0);
        assert_int_equal(back, w);
    }
    rb_fmt_q16(buf, 6554);
    assert_string_equal(buf, "0.1");
    rb_fmt_q16(buf, -3 * 65536 / 4);
    assert_string_equal(buf, "-0.75");
    rb_fmt_q16(buf, 20 * 65536);
    assert_string_equal(buf, "20");
    rb_fmt_q15(buf, 16384);
    assert_string_equal(buf, "0.5");
}

static int count_tmp_files(const char *dir)
{
    DIR *d = opendir(dir);
    assert_non_null(d);
    int n = 0;
    struct dirent *e;
    while ((e = readdir(d)) != NULL) {
        if (strstr(e->d_name, ".tmp.") != NULL) {
            n++;
        }
    }
    closedir(d);
    return n;
}

static void test_save_atomic(void **state)
{
    (void)state;
    char dir[256], path[512], err[RB_ERR_MAX];
    rbt_tmpdir("rb_write", dir, sizeof dir);
    snprintf(path, sizeof path, "%s/saved.fcl", dir);
    (void)unlink(path);
    rb_file_t *f = rbt_read_file("tests/data/fcl/wall.fcl");
    assert_int_equal(rb_save_fcl(f, path, err, sizeof err), 0);
    rb_file_t *g = rbt_read_file(path);
    rbt_file_equal(f, g);
    free(g);
    /* Overwrite with another file. */
    rb_file_t *h = rbt_read_file("tests/data/fcl/nav.fcl");
    assert_int_equal(rb_save_fcl(h, path, err, sizeof err), 0);
    g = rbt_read_file(path);
    rbt_file_equal(h, g);
    free(g);
    assert_int_equal(count_tmp_files(dir), 0);
    /* A block the writer cannot represent: error, the old file untouched. */
    h->block[0].in[0].term[0].flags = FZ_OPEN_LEFT | FZ_OPEN_RIGHT;
    assert_int_equal(rb_save_fcl(h, path, err, sizeof err), -1);
    assert_non_null(strstr(err, "saved.fcl: cannot write: block BG: term 'Near' of 'GoalDist'"));
    g = rbt_read_file(path);
    assert_int_equal(g->n_blocks, 3);
    free(g);
    assert_int_equal(count_tmp_files(dir), 0);
    /* A directory that does not exist. */
    assert_int_equal(rb_save_fcl(f, "build/test-tmp/rb_write/no/such/dir/x.fcl", err, sizeof err), -1);
    assert_non_null(strstr(err, "x.fcl: cannot create the file: no directory"));
    /* The path is a directory: the rename fails, the temporary file goes. */
    char sub[600];
    snprintf(sub, sizeof sub, "%s/adir", dir);
    (void)mkdir(sub, 0755);
    assert_int_equal(rb_save_fcl(f, sub, err, sizeof err), -1);
    assert_non_null(strstr(err, "adir: is a directory"));
    /* A device is written in place, never renamed over. */
    assert_int_equal(rb_save_fcl(f, "/dev/null", err, sizeof err), 0);
    struct stat st;
    assert_int_equal(stat("/dev/null", &st), 0);
    assert_true(S_ISCHR(st.st_mode));
    assert_int_equal(count_tmp_files(dir), 0);
    free(h);
    free(f);
}

static void test_writer_rejects_bad_tables(void **state)
{
    (void)state;
    rb_file_t *f = rbt_read_file("tests/data/fcl/tipper.fcl");
    FILE *null = fopen("/dev/null", "w");
    assert_non_null(null);
    assert_int_equal(rb_write_fcl(f, null), 0);
    rb_block_t *b = &f->block[0];
    snprintf(b->in[0].name, RB_NAME_MAX, "bad name");
    assert_int_equal(rb_write_fcl(f, null), -1);
    snprintf(b->in[0].name, RB_NAME_MAX, "AND");
    assert_int_equal(rb_write_fcl(f, null), -1);
    snprintf(b->in[0].name, RB_NAME_MAX, "food"); /* a duplicate */
    assert_int_equal(rb_write_fcl(f, null), -1);
    snprintf(b->in[0].name, RB_NAME_MAX, "service");
    b->rule_in[0] = 7; /* no such term */
    assert_int_equal(rb_write_fcl(f, null), -1);
    b->rule_in[0] = 0;
    b->in[0].var.min = b->in[0].var.max;
    assert_int_equal(rb_write_fcl(f, null), -1);
    b->in[0].var.min = INT32_MIN; /* -32768: outside what a file holds */
    assert_int_equal(rb_write_fcl(f, null), -1);
    b->in[0].var.min = 0;
    assert_int_equal(rb_write_fcl(f, null), 0);
    f->n_blocks = 0;
    assert_int_equal(rb_write_fcl(f, null), -1);
    assert_int_equal(rb_write_fcl(NULL, null), -1);
    fclose(null);
    free(f);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_round_trip_data_files),
        cmocka_unit_test(test_round_trip_random_blocks),
        cmocka_unit_test(test_text_is_readable),
        cmocka_unit_test(test_any_none_written),
        cmocka_unit_test(test_shortest_decimals),
        cmocka_unit_test(test_save_atomic),
        cmocka_unit_test(test_writer_rejects_bad_tables),
    };
    return cmocka_run_group_tests_name("rb_write", tests, NULL, NULL);
}
