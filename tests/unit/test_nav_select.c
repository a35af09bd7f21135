/* test_nav_select.c: both behaviour selectors on scripted sequences. */
#include "test_util.h"

#include "firmware/nav/nav.h"

typedef struct {
    double dist, bearing;
    nav_base_t expect;
} step_t;

static void run(nav_selector_t kind, const step_t *steps, int n)
{
    nav_def_t d;
    nav_default_def(&d);
    d.selector = kind;
    nav_select_t s = {0};
    for (int i = 0; i < n; i++) {
        nav_base_t b = nav_select_update(&s, &d, q16(steps[i].dist), q16(steps[i].bearing));
        if (b != steps[i].expect) {
            fail_msg("step %d (dist %.2f, bearing %.1f): base %d, expected %d", i, steps[i].dist,
                     steps[i].bearing, b, steps[i].expect);
        }
    }
}

static void test_distance_memory(void **state)
{
    (void)state; /* the default timeout (300 steps) does not come into these few steps */
    const step_t seq[] = {
        {5.00, 0, NAV_BG},   {4.80, 0, NAV_BG},  {4.60, 10, NAV_BG},
        {4.64, 30, NAV_BG},  /* grows, but within the 5 cm margin */
        {4.70, 40, NAV_BL},  /* past the margin with the goal left: BL */
        {4.90, 80, NAV_BL},  {4.65, 60, NAV_BL}, /* still above the memory 4.60 */
        {4.59, 20, NAV_BG},  /* below the memory: back to BG */
        {4.40, -5, NAV_BG},  {4.50, -40, NAV_BR}, /* grows with the goal right: BR */
        {4.39, 0, NAV_BG},
    };
    run(NAV_SEL_DISTANCE, seq, (int)(sizeof seq / sizeof seq[0]));
}

static void test_distance_memory_paper(void **state)
{
    (void)state;
    /* wall_timeout_steps 0: the paper's selector follows the wall for ever. */
    nav_def_t d;
    nav_default_def(&d);
    d.selector = NAV_SEL_DISTANCE;
    d.wall_timeout_steps = 0;
    nav_select_t s = {0};
    assert_int_equal(nav_select_update(&s, &d, q16(4.0), q16(0)), NAV_BG);
    assert_int_equal(nav_select_update(&s, &d, q16(4.2), q16(-30)), NAV_BR);
    for (int i = 0; i < 100000; i++) {
        assert_int_equal(nav_select_update(&s, &d, q16(4.5), q16(60)), NAV_BR);
    }
}

static void test_wall_timeout(void **state)
{
    (void)state;
    nav_def_t d;
    nav_default_def(&d);
    assert_int_equal(d.wall_timeout_steps, NAV_WALL_TIMEOUT_STEPS);
    d.selector = NAV_SEL_DISTANCE;
    d.wall_timeout_steps = 5;
    nav_select_t s = {0};
    s.wall_steps = 12345; /* whatever was there: priming clears it */
    assert_int_equal(nav_select_update(&s, &d, q16(4.0), q16(0)), NAV_BG);
    assert_int_equal(nav_select_update(&s, &d, q16(4.1), q16(30)), NAV_BL); /* step 0 of BL */
    for (int i = 1; i < 5; i++) {
        assert_int_equal(nav_select_update(&s, &d, q16(4.3), q16(30)), NAV_BL);
    }
    /* the 5th step of wall following without beating 4.0: back to BG, memory 4.5 */
    assert_int_equal(nav_select_update(&s, &d, q16(4.5), q16(30)), NAV_BG);
    assert_true(s.mem_dist == q16(4.5));
    assert_int_equal(s.flip, 1);
    assert_int_equal(s.tries, 1);
    /* BG from there: 4.52 is within the margin of the new memory, 4.56 past
     * it, with the goal right; the last bout's side failed, so the other
     * side is tried: BL, for twice as long */
    assert_int_equal(nav_select_update(&s, &d, q16(4.52), q16(-10)), NAV_BG);
    assert_int_equal(nav_select_update(&s, &d, q16(4.56), q16(-10)), NAV_BL);
    for (int i = 1; i < 10; i++) {
        assert_int_equal(nav_select_update(&s, &d, q16(4.7), q16(-10)), NAV_BL);
    }
    assert_int_equal(nav_select_update(&s, &d, q16(4.7), q16(-10)), NAV_BG);
    assert_int_equal(s.flip, 0);
    assert_int_equal(s.tries, 2);
    /* the bearing's side again, for 20 steps; beating the memory before the
     * timeout hands back as before, and the tries stand */
    assert_int_equal(nav_select_update(&s, &d, q16(4.76), q16(-20)), NAV_BR);
    for (int i = 1; i < 19; i++) {
        assert_int_equal(nav_select_update(&s, &d, q16(4.8), q16(-10)), NAV_BR);
    }
    assert_int_equal(nav_select_update(&s, &d, q16(4.69), q16(20)), NAV_BG);
    assert_true(s.mem_dist == q16(4.69));
    assert_int_equal(s.tries, 2);
    /* the timeout doubles at most NAV_MAX_TRIES times: 5 << 3 = 40 */
    assert_int_equal(nav_select_update(&s, &d, q16(4.75), q16(20)), NAV_BL);
    for (int i = 0; i < 19; i++) {
        assert_int_equal(nav_select_update(&s, &d, q16(4.8), q16(20)), NAV_BL);
    }
    assert_int_equal(nav_select_update(&s, &d, q16(4.8), q16(20)), NAV_BG);
    assert_int_equal(s.tries, 3);
    assert_int_equal(nav_select_update(&s, &d, q16(4.9), q16(20)), NAV_BR); /* flipped */
    for (int i = 1; i < 40; i++) {
        assert_int_equal(nav_select_update(&s, &d, q16(5.0), q16(20)), NAV_BR);
    }
    assert_int_equal(nav_select_update(&s, &d, q16(5.0), q16(20)), NAV_BG);
    assert_int_equal(s.tries, 3);
    /* progress: 0.25 m nearer than ever (4.0) clears the tries and the flip */
    assert_int_equal(s.flip, 0);
    assert_int_equal(nav_select_update(&s, &d, q16(5.1), q16(20)), NAV_BL);
    assert_int_equal(nav_select_update(&s, &d, q16(3.74), q16(20)), NAV_BG);
    assert_int_equal(s.tries, 0);
    assert_int_equal(s.flip, 0);
    assert_true(s.best_dist == q16(3.74));
}

/* Goal seeking the guard holds at a standstill for NAV_HELD_STEPS steps in
 * a row hands over to the wall follower of the bearing's side, marked as
 * escaping, until the distance beats the memory; a step not held starts
 * the count again; the other selectors are left alone. */
static void test_held_by_the_guard(void **state)
{
    (void)state;
    nav_def_t d;
    nav_default_def(&d);
    nav_select_t s = {0};
    assert_int_equal(nav_select_update(&s, &d, q16(5.0), q16(20)), NAV_BG);
    for (uint32_t k = 0; k + 1u < NAV_HELD_STEPS; k++) {
        nav_select_held(&s, &d, 1, q16(20));
    }
    nav_select_held(&s, &d, 0, q16(20)); /* free once: the count starts again */
    for (uint32_t k = 0; k + 1u < NAV_HELD_STEPS; k++) {
        nav_select_held(&s, &d, 1, q16(20));
        assert_int_equal(nav_select_update(&s, &d, q16(5.0), q16(20)), NAV_BG);
    }
    assert_int_equal(s.escaping, 0);
    nav_select_held(&s, &d, 1, q16(20)); /* the NAV_HELD_STEPS-th in a row */
    assert_int_equal(s.active, NAV_BL);  /* the goal on the left: the wall on the left */
    assert_int_equal(s.escaping, 1);
    /* the wall follower runs until the distance beats the memory */
    assert_int_equal(nav_select_update(&s, &d, q16(5.2), q16(40)), NAV_BL);
    assert_int_equal(s.escaping, 1);
    assert_int_equal(nav_select_update(&s, &d, q16(4.9), q16(10)), NAV_BG);
    assert_int_equal(s.escaping, 0);
    /* to the right for a goal on the right */
    for (uint32_t k = 0; k < NAV_HELD_STEPS; k++) {
        nav_select_held(&s, &d, 1, q16(-30));
    }
    assert_int_equal(s.active, NAV_BR);
    /* the bearing selector is not touched */
    nav_select_t b = {0};
    d.selector = NAV_SEL_BEARING;
    assert_int_equal(nav_select_update(&b, &d, q16(5.0), q16(20)), NAV_BG);
    for (uint32_t k = 0; k < 2u * NAV_HELD_STEPS; k++) {
        nav_select_held(&b, &d, 1, q16(20));
    }
    assert_int_equal(b.active, NAV_BG);
    assert_int_equal(b.escaping, 0);
}

static void test_distbug_leave(void **state)
{
    (void)state;
    nav_def_t d;
    nav_default_def(&d);
    assert_int_equal(d.leave_step_m, NAV_LEAVE_STEP_M);
    nav_select_t s = {0};
    assert_int_equal(nav_select_update(&s, &d, q16(5.0), q16(60)), NAV_BG);
    assert_int_equal(nav_select_update(&s, &d, q16(5.2), q16(60)), NAV_BL); /* memory 5.0 */
    /* 5.2 - 1.2 = 4.0 > 5.0 - 1.1: the free way would not beat the memory */
    nav_select_leave(&s, &d, q16(5.2), q16(1.2));
    assert_int_equal(s.active, NAV_BL);
    nav_select_leave(&s, &d, q16(5.2), 0); /* no beam towards the goal */
    assert_int_equal(s.active, NAV_BL);
    d.leave_step_m = 0; /* off: the paper's selector */
    nav_select_leave(&s, &d, q16(5.2), q16(5.0));
    assert_int_equal(s.active, NAV_BL);
    d.leave_step_m = NAV_LEAVE_STEP_M;
    d.selector = NAV_SEL_BEARING; /* only the distance selector leaves so */
    nav_select_leave(&s, &d, q16(5.2), q16(5.0));
    assert_int_equal(s.active, NAV_BL);
    d.selector = NAV_SEL_DISTANCE;
    /* 5.2 - 1.4 = 3.8 <= 5.0 - 1.1: it leaves, the memory restarts there */
    nav_select_leave(&s, &d, q16(5.2), q16(1.4));
    assert_int_equal(s.active, NAV_BG);
    assert_int_equal(s.mem_dist, q16(5.2));
    assert_int_equal(nav_select_update(&s, &d, q16(5.1), q16(0)), NAV_BG);
    /* goal seeking is left alone */
    nav_select_leave(&s, &d, q16(5.1), q16(5.0));
    assert_int_equal(s.active, NAV_BG);
}

static void test_bearing(void **state)
{
    (void)state;
    const step_t seq[] = {
        {5, 0, NAV_BG},    {5, 145, NAV_BG}, /* not above 145 */
        {5, 146, NAV_BL},  {5, 100, NAV_BL}, {5, 45, NAV_BL}, /* not below 45 */
        {5, 44, NAV_BG},   {5, -150, NAV_BR}, {5, -170, NAV_BR},
        {5, -44.9, NAV_BG}, {5, 180, NAV_BL},
    };
    run(NAV_SEL_BEARING, seq, (int)(sizeof seq / sizeof seq[0]));
}

static void test_fixed(void **state)
{
    (void)state;
    nav_def_t d;
    nav_default_def(&d);
    d.selector = NAV_SEL_FIXED;
    d.fixed_base = NAV_BR;
    nav_select_t s = {0};
    assert_int_equal(nav_select_update(&s, &d, q16(1), q16(0)), NAV_BR);
    assert_int_equal(nav_select_update(&s, &d, q16(9), q16(179)), NAV_BR);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_distance_memory),
        cmocka_unit_test(test_distance_memory_paper),
        cmocka_unit_test(test_wall_timeout),
        cmocka_unit_test(test_held_by_the_guard),
        cmocka_unit_test(test_distbug_leave),
        cmocka_unit_test(test_bearing),
        cmocka_unit_test(test_fixed),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
