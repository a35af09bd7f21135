/* test_contract.h: what the contract tests share (test_fw_assert.c,
 * test_fz_chain_only.c): test_nav_util.h's Pioneer and open space, and a
 * check that a function breaks a contract in a child. */
#ifndef TEST_CONTRACT_H
#define TEST_CONTRACT_H

#include <signal.h>
#include <stdio.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#include "firmware/nav/nav.h"
#include "firmware/nav/nav_rules.h"
#include "test_nav_util.h"

/* Run fn in a child with stderr captured; expect it to abort and to name
 * `file` in its message. */
static inline void expect_contract(void (*fn)(void), const char *file)
{
    int fd[2];
    assert_int_equal(pipe(fd), 0);
    fflush(NULL);
    pid_t pid = fork();
    assert_true(pid >= 0);
    if (pid == 0) {
        close(fd[0]);
        dup2(fd[1], 2);
        fn();
        _exit(0); /* the contract was not checked */
    }
    close(fd[1]);
    char msg[4096];
    size_t n = 0;
    ssize_t k;
    while (n < sizeof msg - 1u && (k = read(fd[0], msg + n, sizeof msg - 1u - n)) > 0) {
        n += (size_t)k;
    }
    msg[n] = '\0';
    close(fd[0]);
    int status = 0;
    assert_int_equal(waitpid(pid, &status, 0), pid);
    if (!WIFSIGNALED(status) || WTERMSIG(status) != SIGABRT) {
        fail_msg("the child was not stopped by the contract (status 0x%x): %s", (unsigned)status, msg);
    }
    char want[256];
    snprintf(want, sizeof want, "%s:", file);
    if (strstr(msg, want) == NULL || strstr(msg, "firmware contract violated") == NULL) {
        fail_msg("expected \"%s<line>: firmware contract violated\", got: %s", want, msg);
    }
}

#endif /* TEST_CONTRACT_H */
