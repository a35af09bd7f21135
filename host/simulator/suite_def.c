/* suite_def.c: the built-in suites and suite files (suite.h, docs/suite.md). */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "host/io/num.h"
#include "host/simulator/suite.h"

/* Worlds per split of a family unless a suite says otherwise. */
static const uint32_t default_count[SUITE_N_SPLITS] = {100000u, 40u, 100u};

const char *const suite_builtin_names[] = {"nav", "single", "multi", NULL};

static void add_family(suite_def *s, int family)
{
    s->family[s->n] = family;
    memcpy(s->count[s->n], default_count, sizeof default_count);
    s->n++;
}

/* The first family of several robots: the families are ordered single
 * first (suite.c). */
static int first_multi(void)
{
    return suite_family_find("head-on");
}

int suite_builtin(suite_def *s, const char *name, char *err, size_t err_len)
{
    memset(s, 0, sizeof *s);
    int lo = 0, hi = suite_n_families();
    if (name != NULL && strcmp(name, "single") == 0) {
        hi = first_multi();
    } else if (name != NULL && strcmp(name, "multi") == 0) {
        lo = first_multi();
    } else if (name == NULL || strcmp(name, "nav") != 0) {
        snprintf(err, err_len, "suite:0: no built-in suite '%s'; expected " SUITE_EXPECTED_NAMES,
                 name ? name : "(null)");
        return -1;
    }
    snprintf(s->name, sizeof s->name, "%s", name);
    for (int f = lo; f < hi; f++) {
        add_family(s, f);
    }
    return 0;
}

static int bad(char *err, size_t n, const char *fname, int line, const char *what,
               const char *tok)
{
    snprintf(err, n, "%s:%d: %s '%s'", fname, line, what, tok ? tok : "");
    return -1;
}

int suite_parse_count(const char *tok, uint32_t lo, uint32_t hi, uint32_t *v)
{
    uint64_t x;
    if (num_u64(tok, lo, hi, &x) != 0) {
        return -1;
    }
    *v = (uint32_t)x;
    return 0;
}

/* "family NAME [SPLIT N]...": the tokens after "family". */
static int parse_family(suite_def *s, char *save, const char *fname, int line, char *err,
                        size_t n)
{
    char *tok = strtok_r(NULL, " \t", &save);
    int f = suite_family_find(tok);
    if (f < 0) {
        return bad(err, n, fname, line, "unknown family; expected one of ./sim --list-worlds, not",
                   tok);
    }
    for (int i = 0; i < s->n; i++) {
        if (s->family[i] == f) {
            return bad(err, n, fname, line, "family listed twice; expected once:", tok);
        }
    }
    if (s->n >= SUITE_MAX_FAMILIES) {
        return bad(err, n, fname, line, "too many families; expected at most 32, at", tok);
    }
    add_family(s, f);
    while ((tok = strtok_r(NULL, " \t", &save)) != NULL) {
        int sp = suite_split_parse(tok);
        if (sp < 0) {
            return bad(err, n, fname, line, "expected train, validation or test, not", tok);
        }
        tok = strtok_r(NULL, " \t", &save);
        if (suite_parse_count(tok, 0, SUITE_SPLIT_SPAN - 1, &s->count[s->n - 1][sp]) != 0) {
            return bad(err, n, fname, line, "expected a count of worlds 0..999999, not", tok);
        }
    }
    return 0;
}

static int parse_line(suite_def *s, char *text, const char *fname, int line, char *err, size_t n)
{
    char *hash = strchr(text, '#');
    if (hash != NULL) {
        *hash = '\0';
    }
    char *save = NULL;
    char *tok = strtok_r(text, " \t", &save);
    if (tok == NULL) {
        return 0;
    }
    if (strcmp(tok, "suite") == 0) {
        char *name = strtok_r(NULL, " \t", &save);
        if (s->name[0] != '\0') {
            return bad(err, n, fname, line, "a second suite line; expected one, at", name);
        }
        if (name == NULL || strlen(name) >= SUITE_NAME_MAX ||
            strspn(name, "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789_.-") !=
                strlen(name) || strtok_r(NULL, " \t", &save) != NULL) {
            return bad(err, n, fname, line, "expected 'suite NAME' (1-31 of A-Z a-z 0-9 _ . -), not",
                       name);
        }
        snprintf(s->name, sizeof s->name, "%s", name);
        return 0;
    }
    if (strcmp(tok, "family") == 0) {
        return parse_family(s, save, fname, line, err, n);
    }
    return bad(err, n, fname, line, "expected 'suite NAME' or 'family NAME [SPLIT N]...', not", tok);
}

int suite_parse(suite_def *s, const char *text, const char *fname, char *err, size_t err_len)
{
    memset(s, 0, sizeof *s);
    int line = 0;
    for (const char *p = text; *p != '\0';) {
        const char *nl = strchr(p, '\n');
        size_t len = nl ? (size_t)(nl - p) : strlen(p);
        char buf[1024];
        line++;
        if (len >= sizeof buf) {
            return bad(err, err_len, fname, line, "line too long; expected under 1024 bytes", "");
        }
        memcpy(buf, p, len);
        buf[len > 0 && p[len - 1] == '\r' ? len - 1 : len] = '\0'; /* CRLF too */
        if (parse_line(s, buf, fname, line, err, err_len) != 0) {
            return -1;
        }
        p += len + (nl ? 1 : 0);
    }
    if (s->name[0] == '\0' || s->n == 0) {
        snprintf(err, err_len, "%s:%d: %s; expected a 'suite NAME' line and at least one "
                 "'family' line", fname, line, s->name[0] ? "no family" : "no suite line");
        return -1;
    }
    return 0;
}

int suite_load_arg(suite_def *s, const char *arg, char *err, size_t err_len)
{
    for (int i = 0; suite_builtin_names[i] != NULL; i++) {
        if (strcmp(arg, suite_builtin_names[i]) == 0) {
            return suite_builtin(s, arg, err, err_len);
        }
    }
    FILE *f = fopen(arg, "rb");
    if (f == NULL) {
        int missing = errno == ENOENT;
        snprintf(err, err_len, "%s:0: cannot read (%s); expected " SUITE_EXPECTED_NAMES, arg,
                 strerror(errno));
        return missing ? -2 : -1;
    }
    static const size_t max = 1u << 20;
    char *text = malloc(max + 1);
    size_t n = text ? fread(text, 1, max + 1, f) : 0;
    int rd = ferror(f);
    fclose(f);
    if (text == NULL || rd || n > max || memchr(text, '\0', n) != NULL) {
        free(text);
        snprintf(err, err_len, "%s:0: %s", arg,
                 text == NULL ? "out of memory" : rd ? "read error; expected a suite file"
                                                     : "not a text file of at most 1 MiB");
        return -1;
    }
    text[n] = '\0';
    int rc = suite_parse(s, text, arg, err, err_len);
    free(text);
    return rc;
}
