/* test_aw.c: the atomic writer (host/io/aw.h): regular files replaced
 * atomically (a reader never sees a part, an error leaves the old file and
 * no temporary), FIFOs, /dev/null, /dev/full (ENOSPC reported, the device
 * node left alone), "-" as standard output, symbolic links followed, a
 * missing directory. */
#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <setjmp.h>
#include <signal.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <sys/wait.h>
#include <unistd.h>
#include <cmocka.h>

#include "host/io/aw.h"

static char dir[256];

static int setup(void **st)
{
    (void)st;
    umask(022);
    snprintf(dir, sizeof dir, "/tmp/test_aw.XXXXXX");
    return mkdtemp(dir) ? 0 : -1;
}

static int teardown(void **st)
{
    (void)st;
    char cmd[300];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    return system(cmd) == 0 ? 0 : -1;
}

static void at(char *buf, size_t n, const char *name)
{
    snprintf(buf, n, "%s/%s", dir, name);
}

/* The whole file as a heap string (NULL if it cannot be read). */
static char *slurp(const char *path, size_t *len)
{
    FILE *f = fopen(path, "rb");
    if (f == NULL) {
        return NULL;
    }
    size_t cap = 1 << 20, n = 0;
    char *b = malloc(cap + 1);
    for (size_t k; b && (k = fread(b + n, 1, cap - n, f)) > 0;) {
        n += k;
        if (n == cap) {
            cap *= 2;
            b = realloc(b, cap + 1);
        }
    }
    fclose(f);
    if (b) {
        b[n] = '\0';
    }
    if (len) {
        *len = n;
    }
    return b;
}

static void put(const char *path, const char *text)
{
    FILE *f = fopen(path, "w");
    assert_non_null(f);
    fputs(text, f);
    assert_int_equal(fclose(f), 0);
}

/* Entries of the test directory, "." and ".." left out. */
static int entries(void)
{
    DIR *d = opendir(dir);
    int n = 0;
    for (struct dirent *e; (e = readdir(d)) != NULL;) {
        n += strcmp(e->d_name, ".") != 0 && strcmp(e->d_name, "..") != 0;
    }
    closedir(d);
    return n;
}

static void assert_content(const char *path, const char *want)
{
    char *got = slurp(path, NULL);
    assert_non_null(got);
    assert_string_equal(got, want);
    free(got);
}

static void test_new_file(void **st)
{
    (void)st;
    char p[300], err[512];
    at(p, sizeof p, "new.txt");
    aw_t *w = aw_open(p, err, sizeof err);
    assert_non_null(w);
    assert_string_equal(aw_path(w), p);
    fprintf(aw_file(w), "hello %d\n", 42);
    assert_int_not_equal(access(p, F_OK), 0); /* nothing there until the commit */
    assert_int_equal(aw_commit(w, err, sizeof err), 0);
    assert_content(p, "hello 42\n");
    struct stat s;
    assert_int_equal(stat(p, &s), 0);
    assert_int_equal(s.st_mode & 07777, 0644); /* fopen's 0666 less the umask 022 */
    assert_int_equal(entries(), 1);
    unlink(p);
}

static void test_replace_keeps_mode(void **st)
{
    (void)st;
    char p[300], err[512];
    at(p, sizeof p, "old.txt");
    put(p, "the old content, longer than the new one\n");
    assert_int_equal(chmod(p, 0600), 0);
    struct stat before, after;
    assert_int_equal(stat(p, &before), 0);
    aw_t *w = aw_open(p, err, sizeof err);
    assert_non_null(w);
    fputs("new\n", aw_file(w));
    fflush(aw_file(w)); /* in the temporary file by now, not in p */
    assert_content(p, "the old content, longer than the new one\n");
    assert_int_equal(entries(), 2);
    assert_int_equal(aw_commit(w, err, sizeof err), 0);
    assert_content(p, "new\n");
    assert_int_equal(stat(p, &after), 0);
    assert_int_equal(after.st_mode & 07777, 0600);
    assert_true(after.st_ino != before.st_ino); /* a new file renamed over, not rewritten */
    assert_int_equal(entries(), 1);
    unlink(p);
}

/* A reader in another process, reading the file while it is rewritten
 * again and again, only ever sees one whole version. */
static void test_reader_never_sees_a_part(void **st)
{
    (void)st;
    enum { SIZE = 200000, ROUNDS = 60 };
    char p[300], err[512];
    at(p, sizeof p, "busy.txt");
    char *a = malloc(SIZE + 1), *b = malloc(SIZE + 1);
    memset(a, 'a', SIZE);
    memset(b, 'b', SIZE);
    a[SIZE] = b[SIZE] = '\0';
    put(p, a);
    pid_t child = fork();
    assert_true(child >= 0);
    if (child == 0) {
        int bad = 0;
        for (int i = 0; i < 2000 && !bad; i++) {
            size_t n = 0;
            char *got = slurp(p, &n);
            bad = got == NULL || n != SIZE || (strcmp(got, a) != 0 && strcmp(got, b) != 0);
            free(got);
        }
        _exit(bad);
    }
    for (int r = 0; r < ROUNDS; r++) {
        aw_t *w = aw_open(p, err, sizeof err);
        assert_non_null(w);
        const char *text = r % 2 ? a : b;
        for (size_t k = 0; k < SIZE; k += 1000) { /* in pieces, so a part could show */
            fwrite(text + k, 1, 1000, aw_file(w));
        }
        assert_int_equal(aw_commit(w, err, sizeof err), 0);
    }
    int status = 0;
    assert_int_equal(waitpid(child, &status, 0), child);
    assert_true(WIFEXITED(status));
    assert_int_equal(WEXITSTATUS(status), 0);
    assert_int_equal(entries(), 1);
    unlink(p);
    free(a);
    free(b);
}

/* A write error half way (the file size limit: EFBIG): the old file is
 * untouched, the temporary gone, the error names the path and the cause. */
static void test_error_mid_write(void **st)
{
    (void)st;
    char p[300], err[512];
    at(p, sizeof p, "limited.txt");
    put(p, "old\n");
    struct rlimit old_lim, lim;
    assert_int_equal(getrlimit(RLIMIT_FSIZE, &old_lim), 0);
    lim = old_lim;
    lim.rlim_cur = 4096;
    void (*old_sig)(int) = signal(SIGXFSZ, SIG_IGN);
    assert_int_equal(setrlimit(RLIMIT_FSIZE, &lim), 0);
    aw_t *w = aw_open(p, err, sizeof err);
    assert_non_null(w);
    for (int i = 0; i < 1000; i++) {
        fputs("0123456789abcdef0123456789abcdef\n", aw_file(w));
    }
    int rc = aw_commit(w, err, sizeof err);
    setrlimit(RLIMIT_FSIZE, &old_lim);
    signal(SIGXFSZ, old_sig);
    assert_int_equal(rc, -1);
    char want[400];
    snprintf(want, sizeof want, "%s: write failed: %s", p, strerror(EFBIG));
    assert_string_equal(err, want);
    assert_content(p, "old\n");
    assert_int_equal(entries(), 1);

    /* Given up on purpose: the same. */
    w = aw_open(p, err, sizeof err);
    assert_non_null(w);
    fputs("never\n", aw_file(w));
    fflush(aw_file(w));
    aw_abort(w);
    assert_content(p, "old\n");
    assert_int_equal(entries(), 1);
    unlink(p);
}

static void test_fifo_in_place(void **st)
{
    (void)st;
    char p[300], err[512];
    at(p, sizeof p, "pipe");
    assert_int_equal(mkfifo(p, 0600), 0);
    pid_t child = fork();
    assert_true(child >= 0);
    if (child == 0) {
        char *got = slurp(p, NULL);
        _exit(got == NULL || strcmp(got, "through the pipe\n") != 0);
    }
    aw_t *w = aw_open(p, err, sizeof err); /* waits for the reader, as fopen does */
    assert_non_null(w);
    fputs("through the pipe\n", aw_file(w));
    assert_int_equal(aw_commit(w, err, sizeof err), 0);
    int status = 0;
    assert_int_equal(waitpid(child, &status, 0), child);
    assert_true(WIFEXITED(status));
    assert_int_equal(WEXITSTATUS(status), 0);
    struct stat s;
    assert_int_equal(lstat(p, &s), 0);
    assert_true(S_ISFIFO(s.st_mode));
    assert_int_equal(entries(), 1);
    unlink(p);
}

static void test_dev_null(void **st)
{
    (void)st;
    char err[512];
    aw_t *w = aw_open("/dev/null", err, sizeof err);
    assert_non_null(w);
    for (int i = 0; i < 10000; i++) {
        fputs("nothing\n", aw_file(w));
    }
    assert_int_equal(aw_commit(w, err, sizeof err), 0);
    struct stat s;
    assert_int_equal(lstat("/dev/null", &s), 0);
    assert_true(S_ISCHR(s.st_mode));
}

/* ENOSPC from a full device, short and long writes; the node left alone. */
static void check_full(const char *path)
{
    char err[512], want[400];
    struct stat before, after;
    assert_int_equal(lstat(path, &before), 0);
    assert_true(S_ISCHR(before.st_mode));
    aw_t *w = aw_open(path, err, sizeof err);
    assert_non_null(w);
    fputs("a short line stays in the buffer\n", aw_file(w));
    assert_int_equal(aw_commit(w, err, sizeof err), -1);
    snprintf(want, sizeof want, "%s: write failed: %s", path, strerror(ENOSPC));
    assert_string_equal(err, want);
    w = aw_open(path, err, sizeof err); /* a long write fails inside the stream */
    assert_non_null(w);
    for (int i = 0; i < 100000; i++) {
        fputs("0123456789\n", aw_file(w));
    }
    assert_int_equal(aw_error(w), ENOSPC);
    assert_int_equal(aw_commit(w, err, sizeof err), -1);
    assert_string_equal(err, want);
    assert_int_equal(lstat(path, &after), 0);
    assert_true(S_ISCHR(after.st_mode));
    assert_true(after.st_rdev == before.st_rdev);
    assert_true(after.st_ino == before.st_ino);
}

/* The bug this writer fixes: renaming a temporary over /dev/full replaced
 * the device node (as root) and the error went unseen. A node of our own
 * first (as root), so that a writer that still renames breaks only that. */
static void test_dev_full(void **st)
{
    (void)st;
    char p[300];
    at(p, sizeof p, "full");
    if (mknod(p, S_IFCHR | 0666, makedev(1, 7)) == 0) {
        check_full(p);
        unlink(p);
    }
    check_full("/dev/full");
}

static void test_stdout(void **st)
{
    (void)st;
    char p[300], err[512];
    at(p, sizeof p, "stdout.txt");
    fflush(stdout);
    int saved = dup(STDOUT_FILENO);
    int fd = open(p, O_WRONLY | O_CREAT | O_TRUNC, 0644);
    assert_true(saved >= 0 && fd >= 0);
    dup2(fd, STDOUT_FILENO);
    close(fd);
    printf("printed first\n"); /* still in stdout's buffer when aw_open runs */
    aw_t *w = aw_open("-", err, sizeof err);
    int ok = w != NULL;
    if (ok) {
        fputs("then the writer\n", aw_file(w));
        ok = aw_commit(w, err, sizeof err) == 0;
    }
    printf("printed after\n");
    fflush(stdout);
    dup2(saved, STDOUT_FILENO);
    close(saved);
    assert_true(ok);
    assert_content(p, "printed first\nthen the writer\nprinted after\n");
    struct stat s;
    assert_int_equal(fstat(STDOUT_FILENO, &s), 0); /* standard output is still open */
    unlink(p);
}

static void test_symlink_followed(void **st)
{
    (void)st;
    char target[300], link[300], link2[300], err[512];
    at(target, sizeof target, "target.txt");
    at(link, sizeof link, "link.txt");
    at(link2, sizeof link2, "link2.txt");
    put(target, "old target\n");
    assert_int_equal(chmod(target, 0640), 0);
    assert_int_equal(symlink("target.txt", link), 0); /* relative, from the link's directory */
    assert_int_equal(symlink(link, link2), 0);          /* absolute, to another link */
    aw_t *w = aw_open(link2, err, sizeof err);
    assert_non_null(w);
    fputs("new target\n", aw_file(w));
    assert_int_equal(aw_commit(w, err, sizeof err), 0);
    struct stat s;
    assert_int_equal(lstat(link, &s), 0);
    assert_true(S_ISLNK(s.st_mode));
    assert_int_equal(lstat(link2, &s), 0);
    assert_true(S_ISLNK(s.st_mode));
    char buf[300];
    ssize_t n = readlink(link, buf, sizeof buf - 1);
    assert_true(n > 0);
    buf[n] = '\0';
    assert_string_equal(buf, "target.txt");
    assert_int_equal(lstat(target, &s), 0);
    assert_true(S_ISREG(s.st_mode));
    assert_int_equal(s.st_mode & 07777, 0640);
    assert_content(target, "new target\n");
    assert_int_equal(entries(), 3);
    unlink(link2);
    unlink(link);
    unlink(target);

    /* A link to a file not there yet: the file is made where it points. */
    assert_int_equal(symlink("made.txt", link), 0);
    w = aw_open(link, err, sizeof err);
    assert_non_null(w);
    fputs("made\n", aw_file(w));
    assert_int_equal(aw_commit(w, err, sizeof err), 0);
    at(target, sizeof target, "made.txt");
    assert_content(target, "made\n");
    assert_int_equal(lstat(link, &s), 0);
    assert_true(S_ISLNK(s.st_mode));
    unlink(link);
    unlink(target);

    /* A loop of links is refused. */
    assert_int_equal(symlink("link2.txt", link), 0);
    assert_int_equal(symlink("link.txt", link2), 0);
    assert_null(aw_open(link, err, sizeof err));
    assert_non_null(strstr(err, strerror(ELOOP)));
    unlink(link);
    unlink(link2);
    assert_int_equal(entries(), 0);
}

static void test_bad_paths(void **st)
{
    (void)st;
    char p[300], err[512], want[900];
    at(p, sizeof p, "no/such/dir/x.txt");
    assert_null(aw_open(p, err, sizeof err));
    snprintf(want, sizeof want, "%s: cannot create the file: no directory '%s/no/such/dir'", p,
             dir);
    assert_string_equal(err, want);
    assert_null(aw_open(dir, err, sizeof err));
    snprintf(want, sizeof want, "%s: is a directory; expected a file", dir);
    assert_string_equal(err, want);
    assert_null(aw_open("", err, sizeof err));
    assert_string_equal(err, "(empty): expected a file name");
    assert_null(aw_open(NULL, err, sizeof err));
    assert_int_equal(aw_commit(NULL, err, sizeof err), -1);
    aw_abort(NULL);
    assert_int_equal(entries(), 0);
}

static int emit_text(const void *ctx, FILE *f)
{
    return fputs((const char *)ctx, f) == EOF ? -1 : 0;
}

static int emit_refuse(const void *ctx, FILE *f)
{
    fputs((const char *)ctx, f);
    return -1;
}

static void test_callback_form(void **st)
{
    (void)st;
    char p[300], err[512];
    at(p, sizeof p, "cb.txt");
    assert_int_equal(aw_write(p, emit_text, "first\n", err, sizeof err), 0);
    assert_content(p, "first\n");
    assert_int_equal(aw_write(p, emit_refuse, "second\n", err, sizeof err), -1);
    char want[400];
    snprintf(want, sizeof want, "%s: cannot write the output", p);
    assert_string_equal(err, want);
    assert_content(p, "first\n");
    assert_int_equal(aw_write("/dev/full", emit_text, "x\n", err, sizeof err), -1);
    snprintf(want, sizeof want, "/dev/full: write failed: %s", strerror(ENOSPC));
    assert_string_equal(err, want);
    assert_int_equal(entries(), 1);
    unlink(p);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_new_file),
        cmocka_unit_test(test_replace_keeps_mode),
        cmocka_unit_test(test_reader_never_sees_a_part),
        cmocka_unit_test(test_error_mid_write),
        cmocka_unit_test(test_fifo_in_place),
        cmocka_unit_test(test_dev_null),
        cmocka_unit_test(test_dev_full),
        cmocka_unit_test(test_stdout),
        cmocka_unit_test(test_symlink_followed),
        cmocka_unit_test(test_bad_paths),
        cmocka_unit_test(test_callback_form),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
