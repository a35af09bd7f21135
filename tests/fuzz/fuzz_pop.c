/* fuzz_pop.c: libFuzzer target for the population-file reader
 * (host/trainer/learn_pop.h), the text `trainer --population` loads. Any
 * input must fail with a "fuzz.pop:LINE: ..." message or give a population
 * that writes out as text that reads back and writes out again the same
 * (the writer's output reads back to the same struct). Crashes, leaks,
 * sanitizer reports or a broken round trip abort. learn_pop_parse needs no
 * world: the trainer loads the world the file names after it, and checks
 * its hash, before anything else reads the population.
 * Seeds: tests/fuzz/corpus/fuzz_pop. */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "host/trainer/learn_pop.h"
#include "tests/fuzz/fuzz_check.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

/* p as text (malloc'd), as learn_save_pop writes it but without names. */
static char *write_text(const learn_pop_t *p, size_t *len)
{
    char *text = NULL;
    FILE *m = open_memstream(&text, len);
    CHECK(m != NULL);
    CHECK(learn_pop_write(m, p, NULL) == 0);
    CHECK(fclose(m) == 0);
    return text;
}

static int same_state(const learn_lcs_state_t *a, const learn_lcs_state_t *b)
{
    return a->n == b->n && a->reward == b->reward && memcmp(&a->rng, &b->rng, sizeof a->rng) == 0 &&
           memcmp(a->pop, b->pop, sizeof *a->pop * a->n) == 0;
}

static void round_trip(const learn_pop_t *p)
{
    size_t len1, len2;
    char *t1 = write_text(p, &len1);
    learn_pop_t q;
    char err[RB_ERR_MAX];
    if (learn_pop_parse("written.pop", t1, &q, err, sizeof err) != 0) {
        fprintf(stderr, "written population does not read back: %s\n%s\n", err, t1);
        abort();
    }
    CHECK(q.base == p->base && q.n_in == p->n_in && q.n_out == p->n_out);
    CHECK(strcmp(q.world, p->world) == 0 && strcmp(q.rules, p->rules) == 0);
    CHECK(q.world_hash == p->world_hash && q.rules_hash == p->rules_hash && q.robot == p->robot);
    CHECK(same_state(&q.now, &p->now) && q.have_start == p->have_start);
    CHECK(!p->have_start || same_state(&q.start, &p->start));
    char *t2 = write_text(&q, &len2);
    if (len1 != len2 || memcmp(t1, t2, len1) != 0) {
        fprintf(stderr, "population changed in a round trip:\n%s\n---\n%s\n", t1, t2);
        abort();
    }
    free(t1);
    free(t2);
    learn_pop_free(&q);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (size > 262144) {
        return 0; /* a real file of the largest shape is about 1 MB; the reader is linear */
    }
    /* learn_pop_load refuses a NUL byte before it parses: do the same. */
    if (memchr(data, '\0', size) != NULL) {
        return 0;
    }
    char *text = malloc(size + 1);
    CHECK(text != NULL);
    memcpy(text, data, size);
    text[size] = '\0';
    learn_pop_t p;
    char err[RB_ERR_MAX];
    err[0] = '\0';
    if (learn_pop_parse("fuzz.pop", text, &p, err, sizeof err) == 0) {
        CHECK(p.now.n >= 1 && p.now.pop != NULL);
        round_trip(&p);
        learn_pop_free(&p);
    } else {
        CHECK(strncmp(err, "fuzz.pop:", 9) == 0 && err[9] >= '1' && err[9] <= '9');
        CHECK(p.now.pop == NULL && p.start.pop == NULL); /* freed on failure */
    }
    free(text);
    return 0;
}
