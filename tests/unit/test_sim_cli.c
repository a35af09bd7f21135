/*
 * test_sim_cli.c: ./sim's command line: --help, the documented exit codes
 * (0 ok, 1 bad input, 2 usage, 3 an output not written), --list-worlds, --write-world (atomic) and
 * --check-world round trip, run on a built-in world and on a file. Runs
 * the binary at $SIM_BIN, else ./sim (make test builds it first).
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmocka.h>

static char dir[] = "/tmp/test_sim_cli_XXXXXX";
static const char *bin = "./sim";
static char out[65536];

/* Run "bin ARGS" with stdout and stderr captured into out; the exit code. */
static int sim(const char *fmt, ...)
{
    char args[1024], cmd[2048];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(args, sizeof args, fmt, ap);
    va_end(ap);
    snprintf(cmd, sizeof cmd, "%s %s 2>&1", bin, args);
    FILE *p = popen(cmd, "r");
    assert_non_null(p);
    size_t n = fread(out, 1, sizeof out - 1, p);
    out[n] = '\0';
    int st = pclose(p);
    return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

static int setup(void **state)
{
    (void)state;
    const char *env = getenv("SIM_BIN");
    bin = env ? env : "./sim";
    return mkdtemp(dir) ? 0 : -1;
}

static int teardown(void **state)
{
    (void)state;
    char cmd[128];
    snprintf(cmd, sizeof cmd, "rm -rf %s", dir);
    return system(cmd) == 0 ? 0 : -1;
}

static void test_help_and_usage(void **state)
{
    (void)state;
    assert_int_equal(sim("--help"), 0);
    assert_non_null(strstr(out, "exit codes: 0 ok, 1 bad input"));
    assert_non_null(strstr(out, "sim --check-world FILE"));
    assert_int_equal(sim(""), 2);
    assert_int_equal(sim("frobnicate"), 2);
    assert_non_null(strstr(out, "unknown command 'frobnicate'"));
    assert_int_equal(sim("run"), 2);
    assert_int_equal(sim("run --help"), 0);
    assert_int_equal(sim("run --world open --steps x"), 2);
    assert_int_equal(sim("run --world open --seed -1"), 2);
    assert_int_equal(sim("run --world open --bogus 1"), 2);
    assert_int_equal(sim("--check-world"), 2);
    assert_int_equal(sim("--write-world"), 2);
    assert_int_equal(sim("--list-worlds extra"), 2);
}

/* The subcommands parse with getopt_long and host/io/num.h: one message
 * shape, exit 2 for every bad option or value. ARGS may use %s for the
 * temporary directory. */
static const struct {
    const char *args;
    int code;
    const char *says; /* in the output, or NULL */
} option_cases[] = {
    {"run --world open --steps x", 2, "sim: run: --steps 'x' is not a number; expected 1..100000000"},
    {"run --world open --steps 0", 2, "sim: run: --steps '0' is out of range"},
    {"run --world open --seed 0x10", 2, "--seed '0x10' is not a number"}, /* decimal only */
    {"run --world open --dt 2", 2, "--dt '2' is out of range; expected 0.001..1 seconds"},
    {"run --world open --frame-every 0", 2, "--frame-every '0' is out of range"},
    {"run --world", 2, "sim: run: --world needs a value"},
    {"run --world open --bogus 1", 2, "sim: run: unknown option '--bogus'"},
    {"run --world open stray", 2, "sim: run: unexpected 'stray'"},
    /* The spellings getopt_long adds: --opt=value, options in any order. */
    {"run --steps=5 --world=open --seed=2 --dt 0.05", 0, "world open, seed 2, 5 steps of 0.05 s"},
    {"png --world open -o %s/a.png --px-per-m 0", 2, "sim: png: --px-per-m '0' is out of range"},
    {"png --world open --radius -1 -o %s/a.png", 2, "sim: png: --radius '-1' is out of range"},
    {"png --world open -o", 2, "sim: png: -o needs a value"},
    {"png --no-paths --output %s/a.png --world open", 0, NULL},
    {"--write-world open -o", 2, "sim: write-world: -o needs a value"},
    {"--write-world -x open", 2, "sim: write-world: unknown option '-x'"},
    {"--write-world open extra", 2, "one world at a time (got 'extra' too)"},
    {"--write-world -o %s/o.world open", 0, NULL},
    {"--check-world %s/o.world", 0, NULL},
    {"serve --world open --rate 0", 2, "sim: serve: --rate '0' is out of range; expected 0.1..1000 Hz"},
    {"serve --world open --max-time 0", 2, "sim: serve: --max-time '0' is out of range"},
    {"serve --world open --seed -1", 2, "sim: serve: --seed '-1' is not a number"},
    {"serve --world open --timeout", 2, "sim: serve: --timeout needs a value"},
    {"serve --world open stray", 2, "sim: serve: unexpected 'stray'"},
};

static void test_options(void **state)
{
    (void)state;
    for (size_t i = 0; i < sizeof option_cases / sizeof option_cases[0]; i++) {
        int code = sim(option_cases[i].args, dir);
        if (code != option_cases[i].code ||
            (option_cases[i].says != NULL && strstr(out, option_cases[i].says) == NULL)) {
            fail_msg("sim %s: exit %d, expected %d and \"%s\"; said: %s", option_cases[i].args,
                     code, option_cases[i].code, option_cases[i].says ? option_cases[i].says : "",
                     out);
        }
    }
}

static void test_list_write_check(void **state)
{
    (void)state;
    assert_int_equal(sim("--list-worlds"), 0);
    int lines = 0;
    for (char *p = out; (p = strchr(p, '\n')); p++) {
        lines++;
    }
    /* 6 training, 4 validation, 7 test worlds, gen-SEED, 11 suite families */
    assert_int_equal(lines, 29);
    assert_non_null(strstr(out, "\nclutter-lm-SEED "));
    assert_non_null(strstr(out, "\ngen-SEED "));
    assert_non_null(strstr(out, "train-bl2"));
    assert_non_null(strstr(out, "u-trap"));
    assert_non_null(strstr(out, "val-doors"));
    assert_int_equal(sim("--write-world crossing -o %s/c.world", dir), 0);
    assert_int_equal(sim("--check-world %s/c.world", dir), 0);
    assert_non_null(strstr(out, "ok: world crossing, 12 x 12 m, 4 obstacles, 4 robots"));
    assert_int_equal(sim("--write-world head-on"), 0); /* to stdout */
    assert_non_null(strstr(out, "robot b pioneer2dx 11 0.8 180 goal 1 0.8"));
    assert_int_equal(sim("--write-world gen-42 -o %s/g.world", dir), 0);
    assert_int_equal(sim("--check-world %s/g.world", dir), 0);
    assert_non_null(strstr(out, "ok: world gen-42, 10 x 10 m, "));
    assert_non_null(strstr(out, " obstacles, 1 robots"));
    assert_int_equal(sim("--write-world junction-2000001 -o %s/j.world", dir), 0);
    assert_int_equal(sim("--check-world %s/j.world", dir), 0);
    assert_non_null(strstr(out, "ok: world junction-2000001, "));
    assert_int_equal(sim("--write-world junction-02000001"), 1); /* one world, one name */
    assert_int_equal(sim("--write-world gen-042"), 1);
    assert_non_null(strstr(out, "builtin:gen-042:0: no such built-in world"));
    assert_int_equal(sim("--write-world nowhere -o %s/n.world", dir), 1);
    assert_non_null(strstr(out, "no such built-in world"));
    assert_int_equal(sim("--write-world open -o %s/no/dir/x.world", dir), 3);
    assert_non_null(strstr(out, "x.world: cannot create the file: no directory"));
    assert_int_equal(sim("--write-world open -o /dev/full"), 3);
    assert_non_null(strstr(out, "/dev/full: write failed: No space left on device"));
    assert_int_equal(sim("--check-world %s/missing.world", dir), 1);
    assert_non_null(strstr(out, "missing.world:0: cannot open"));
    char path[256];
    snprintf(path, sizeof path, "%s/bad.world", dir);
    FILE *f = fopen(path, "w");
    assert_non_null(f);
    fputs("world bad\nbounds 5 5\ncircle 1 1 -2\n", f);
    fclose(f);
    assert_int_equal(sim("--check-world %s", path), 1);
    assert_non_null(strstr(out, "bad.world:3: circle radius -2 is not positive"));
    assert_int_equal(sim("run --world %s", path), 1);
}

static void test_run(void **state)
{
    (void)state;
    assert_int_equal(sim("run --world open --seed 1 --steps 600"), 0);
    assert_non_null(strstr(out, "world open, seed 1"));
    assert_non_null(strstr(out, "robot r1 (pioneer2dx): goal reached"));
    char first[sizeof out];
    memcpy(first, out, sizeof out);
    assert_int_equal(sim("run --world open --seed 1 --steps 600"), 0);
    assert_string_equal(first, out); /* deterministic */
    assert_int_equal(sim("--write-world crossing -o %s/c.world", dir), 0);
    assert_int_equal(sim("run --world %s/c.world --steps 20 --dt 0.05", dir), 0);
    assert_non_null(strstr(out, "20 steps of 0.05 s"));
    assert_non_null(strstr(out, "robot r4 (pioneer2dx)"));
    assert_int_equal(sim("run --world nowhere.world"), 1);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_help_and_usage),
        cmocka_unit_test(test_options),
        cmocka_unit_test(test_list_write_check),
        cmocka_unit_test(test_run),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
