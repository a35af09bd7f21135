/* test_learn_vote.c: the vote over runs (host/trainer/learn_vote.c): the
 * medoid message per antecedent, its tie-breaks, term ranks by position
 * rather than file order, the blocks it leaves alone, and the refusals. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "test_util.h"

#include "host/trainer/learn_vote.h"

/* A block V with one input of two terms (so two rules, In IS A and In IS
 * B) and the outputs Lin (Stop, Slow, Fast) and Rot, whose terms are
 * listed in `rot_terms` order; rule r's message is lin[r], rot[r] (term
 * names; rot "" leaves Rot unset). A second block K rides along. */
static rb_file_t *make(const char *rot_terms, const char *const lin[2], const char *const rot[2],
                       const char *k_lin)
{
    static const char *const points[] = {
        "HardRight := (-90, 0) (-60, 1) (-30, 0);", "Zero := (-30, 0) (0, 1) (30, 0);",
        "HardLeft := (30, 0) (60, 1) (90, 0);",
    };
    char rot_def[512] = "";
    for (const char *p = rot_terms; *p != '\0'; p++) {
        char line[128];
        snprintf(line, sizeof line, "    TERM %s\n", points[*p - '0']);
        strcat(rot_def, line);
    }
    char rules[512] = "";
    const char *ante[2] = {"A", "B"};
    for (int r = 0; r < 2; r++) {
        char line[160];
        if (rot[r][0] != '\0') {
            snprintf(line, sizeof line, "    RULE %d : IF In IS %s THEN Lin IS %s, Rot IS %s;\n",
                     r + 1, ante[r], lin[r], rot[r]);
        } else {
            snprintf(line, sizeof line, "    RULE %d : IF In IS %s THEN Lin IS %s;\n", r + 1,
                     ante[r], lin[r]);
        }
        strcat(rules, line);
    }
    static const char *const head =
        "FUNCTION_BLOCK %s\n"
        "VAR_INPUT In : REAL; END_VAR\n"
        "VAR_OUTPUT Lin : REAL; Rot : REAL; END_VAR\n"
        "FUZZIFY In\n    TERM A := (0, 1) (1, 0);\n    TERM B := (0, 0) (1, 1);\nEND_FUZZIFY\n"
        "DEFUZZIFY Lin\n    TERM Stop := (0, 1) (0.15, 0);\n"
        "    TERM Slow := (0, 0) (0.15, 1) (0.3, 0);\n    TERM Fast := (0.2, 0) (0.4, 1);\n"
        "    METHOD : COG;\n    DEFAULT := 0;\nEND_DEFUZZIFY\n"
        "DEFUZZIFY Rot\n%s    METHOD : COG;\n    DEFAULT := 0;\nEND_DEFUZZIFY\n"
        "RULEBLOCK r\n%sEND_RULEBLOCK\nEND_FUNCTION_BLOCK\n\n";
    static char text[8192];
    char v[4096], k[4096], krules[256];
    snprintf(v, sizeof v, head, "V", rot_def, rules);
    snprintf(krules, sizeof krules,
             "    RULE 1 : IF In IS A THEN Lin IS %s, Rot IS Zero;\n"
             "    RULE 2 : IF In IS B THEN Lin IS Stop, Rot IS Zero;\n",
             k_lin);
    snprintf(k, sizeof k, head, "K", rot_def, krules);
    snprintf(text, sizeof text, "%s%s", v, k);
    rb_file_t *f = calloc(1, sizeof *f);
    assert_non_null(f);
    char err[RB_ERR_MAX];
    if (rb_read_fcl_text("t.fcl", text, strlen(text), f, err, sizeof err) != 0) {
        fail_msg("%s", err);
    }
    return f;
}

/* The message of rule r of block V in f, as "Lin/Rot". */
static const char *msg(const rb_file_t *f, int r)
{
    static char buf[2][64];
    const rb_block_t *b = rb_find_block_const(f, "V");
    assert_non_null(b);
    snprintf(buf[r], sizeof buf[r], "%s/%s", b->out[0].term_name[b->rule_out[2 * r]],
             b->out[1].term_name[b->rule_out[2 * r + 1]]);
    return buf[r];
}

static const char *const names[] = {"one.fcl", "two.fcl", "three.fcl", "four.fcl", "five.fcl"};

/* out = the first file with block V voted over fs. */
static void vote(rb_file_t **fs, int n, rb_file_t *out)
{
    char err[RB_ERR_MAX + 256];
    rb_file_copy(out, fs[0]);
    if (learn_vote_block((const rb_file_t *const *)fs, names, n, "V", out, err, sizeof err) != 0) {
        fail_msg("%s", err);
    }
}

static void free_all(rb_file_t **fs, int n)
{
    for (int i = 0; i < n; i++) {
        free(fs[i]);
    }
}

static void test_majority_and_medoid(void **state)
{
    (void)state;
    /* Rule 1: two runs say Fast/Zero, one Stop/HardLeft. Rule 2: Stop, Slow
     * and Fast with Zero: the middle one is nearest the others. */
    rb_file_t *fs[3] = {
        make("012", (const char *[]){"Stop", "Stop"}, (const char *[]){"HardLeft", "Zero"}, "Fast"),
        make("012", (const char *[]){"Fast", "Fast"}, (const char *[]){"Zero", "Zero"}, "Slow"),
        make("012", (const char *[]){"Fast", "Slow"}, (const char *[]){"Zero", "Zero"}, "Slow"),
    };
    rb_file_t *out = calloc(1, sizeof *out);
    vote(fs, 3, out);
    assert_string_equal(msg(out, 0), "Fast/Zero");
    assert_string_equal(msg(out, 1), "Slow/Zero");
    /* Block K is the first file's, not voted (the others say Slow). */
    const rb_block_t *k = rb_find_block_const(out, "K");
    assert_string_equal(k->out[0].term_name[k->rule_out[0]], "Fast");
    /* The copy is linked to its own tables. */
    const rb_block_t *v = rb_find_block_const(out, "V");
    assert_ptr_equal(v->engine.rule_out, v->rule_out);
    assert_ptr_equal(k->engine.outputs, k->fout);
    assert_int_equal(learn_vote_changed(out, fs[0], "V"), 2);
    assert_int_equal(learn_vote_changed(out, fs[1], "V"), 1);
    assert_int_equal(learn_vote_changed(out, fs[0], "nope"), -1);
    free(out);
    free_all(fs, 3);
}

static void test_never_a_message_no_run_chose(void **state)
{
    (void)state;
    /* A wall ahead: one run turns hard left, the other hard right. Per-output
     * medians would say Zero (into the wall); the vote keeps one of theirs:
     * a tie of distance and count, so the earlier file's. */
    rb_file_t *fs[2] = {
        make("012", (const char *[]){"Stop", "Stop"}, (const char *[]){"HardLeft", "HardRight"}, "Fast"),
        make("012", (const char *[]){"Stop", "Stop"}, (const char *[]){"HardRight", "HardLeft"}, "Fast"),
    };
    rb_file_t *out = calloc(1, sizeof *out);
    vote(fs, 2, out);
    assert_string_equal(msg(out, 0), "Stop/HardLeft");
    assert_string_equal(msg(out, 1), "Stop/HardRight");
    /* And in the other order, the other file's. */
    rb_file_t *sw[2] = {fs[1], fs[0]};
    vote(sw, 2, out);
    assert_string_equal(msg(out, 0), "Stop/HardRight");
    free(out);
    free_all(fs, 2);
}

static void test_ties_go_to_the_commoner_message(void **state)
{
    (void)state;
    /* Lin ranks: Stop 0, Slow 1, Fast 2; Rot Zero throughout. Messages Slow,
     * Fast, Stop, Stop: Slow's distances sum to 1+1+1 = 3, Stop's to
     * 1+2+0 = 3; Stop was chosen twice, so it wins although Slow is first. */
    rb_file_t *fs[4] = {
        make("012", (const char *[]){"Slow", "Fast"}, (const char *[]){"Zero", "Zero"}, "Fast"),
        make("012", (const char *[]){"Fast", "Fast"}, (const char *[]){"Zero", "Zero"}, "Fast"),
        make("012", (const char *[]){"Stop", "Fast"}, (const char *[]){"Zero", "Zero"}, "Fast"),
        make("012", (const char *[]){"Stop", "Fast"}, (const char *[]){"Zero", "Zero"}, "Fast"),
    };
    rb_file_t *out = calloc(1, sizeof *out);
    vote(fs, 4, out);
    assert_string_equal(msg(out, 0), "Stop/Zero");
    assert_string_equal(msg(out, 1), "Fast/Zero");
    /* One file: itself. */
    vote(fs, 1, out);
    assert_string_equal(msg(out, 0), "Slow/Zero");
    free(out);
    free_all(fs, 4);
}

static void test_ranks_follow_the_axis_not_the_file(void **state)
{
    (void)state;
    /* Rot's terms listed Zero, HardLeft, HardRight. Along the axis Zero lies
     * between the other two, so of HardLeft, HardRight and Zero the vote is
     * Zero (sums 2+1, 2+1, 1+1). Ranked by file order (Zero 0, HardLeft 1,
     * HardRight 2) it would have been HardLeft. */
    rb_file_t *fs[3] = {
        make("120", (const char *[]){"Slow", "Slow"}, (const char *[]){"HardLeft", "Zero"}, "Fast"),
        make("120", (const char *[]){"Slow", "Slow"}, (const char *[]){"HardRight", "Zero"}, "Fast"),
        make("120", (const char *[]){"Slow", "Slow"}, (const char *[]){"Zero", "Zero"}, "Fast"),
    };
    rb_file_t *out = calloc(1, sizeof *out);
    vote(fs, 3, out);
    assert_string_equal(msg(out, 0), "Slow/Zero");
    free(out);
    free_all(fs, 3);
}

static void test_refusals(void **state)
{
    (void)state;
    char err[RB_ERR_MAX + 256];
    rb_file_t *out = calloc(1, sizeof *out);
    rb_file_t *a = make("012", (const char *[]){"Slow", "Slow"}, (const char *[]){"Zero", "Zero"}, "Fast");
    rb_file_t *other_order =
        make("120", (const char *[]){"Slow", "Slow"}, (const char *[]){"Zero", "Zero"}, "Fast");
    rb_file_t *unset = make("012", (const char *[]){"Slow", "Slow"}, (const char *[]){"Zero", ""}, "Fast");
    const rb_file_t *fs[2] = {a, other_order};
    assert_int_equal(learn_vote_block(fs, names, 2, "V", out, err, sizeof err), -1);
    assert_non_null(strstr(err, "two.fcl: block V has an output with another name or other terms"));
    fs[1] = unset;
    assert_int_equal(learn_vote_block(fs, names, 2, "V", out, err, sizeof err), -1);
    assert_non_null(strstr(err, "two.fcl: block V: rule 2 gives no term for Rot"));
    fs[1] = a;
    assert_int_equal(learn_vote_block(fs, names, 2, "BG", out, err, sizeof err), -1);
    assert_non_null(strstr(err, "one.fcl: no function block BG"));
    assert_int_equal(learn_vote_block(fs, names, 0, "V", out, err, sizeof err), -1);
    /* An output without the block (here an empty file) is refused too. */
    assert_int_equal(learn_vote_block(fs, names, 2, "V", out, err, sizeof err), -1);
    assert_non_null(strstr(err, "not shaped like one.fcl's"));
    /* Different antecedents: the second file's rules in the other order. */
    rb_file_t *swapped = make("012", (const char *[]){"Slow", "Slow"}, (const char *[]){"Zero", "Zero"}, "Fast");
    rb_block_t *sb = rb_find_block(swapped, "V");
    uint8_t t = sb->rule_in[0];
    sb->rule_in[0] = sb->rule_in[1];
    sb->rule_in[1] = t;
    fs[1] = swapped;
    assert_int_equal(learn_vote_block(fs, names, 2, "V", out, err, sizeof err), -1);
    assert_non_null(strstr(err, "other antecedents"));
    free(out);
    free(a);
    free(other_order);
    free(unset);
    free(swapped);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_majority_and_medoid),
        cmocka_unit_test(test_never_a_message_no_run_chose),
        cmocka_unit_test(test_ties_go_to_the_commoner_message),
        cmocka_unit_test(test_ranks_follow_the_axis_not_the_file),
        cmocka_unit_test(test_refusals),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
