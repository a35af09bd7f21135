/* test_stderr.h: what a call printed on stderr, for the tests of messages
 * (test_num, test_optab):
 *
 *   test_stderr_t c;
 *   test_stderr_begin(&c);
 *   f(...);
 *   test_stderr_end(&c);   // c.text: what f printed
 */
#ifndef TEST_STDERR_H
#define TEST_STDERR_H

#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <unistd.h>
#include <cmocka.h>

typedef struct {
    int saved;
    FILE *f;
    char text[1024];
} test_stderr_t;

static inline void test_stderr_begin(test_stderr_t *c)
{
    fflush(stderr);
    c->f = tmpfile();
    assert_non_null(c->f);
    c->saved = dup(2);
    dup2(fileno(c->f), 2);
}

static inline void test_stderr_end(test_stderr_t *c)
{
    fflush(stderr);
    dup2(c->saved, 2);
    close(c->saved);
    rewind(c->f);
    size_t n = fread(c->text, 1, sizeof c->text - 1, c->f);
    c->text[n] = '\0';
    fclose(c->f);
}

#endif /* TEST_STDERR_H */
