/* test_status.c — first-error-wins recording and status strings. */
#include "gd_test.h"

#include <string.h>

#include "geardyn/status.h"

static void test_first_error_wins(void **state)
{
    (void)state;
    gd_error e;
    gd_error_init(&e);
    assert_int_equal(gd_error_set(&e, GD_ERR_INPUT, "a.ini:%d: bad", 3), GD_ERR_INPUT);
    gd_error_set(&e, GD_ERR_IO, "later");
    assert_int_equal(e.status, GD_ERR_INPUT);
    assert_string_equal(e.message, "a.ini:3: bad");
    assert_string_equal(gd_status_string(GD_ERR_DIVERGED), "solution diverged");
    assert_string_equal(gd_status_string((gd_status)99), "unknown status");
}

static void test_null_error_is_allowed(void **state)
{
    (void)state;
    assert_int_equal(gd_error_set(NULL, GD_ERR_IO, "x"), GD_ERR_IO);
}

/* The key names the input of the error err holds: only after an error,
 * only once (the innermost caller wins), cleared with a new error. */
static void test_error_key(void **state)
{
    (void)state;
    gd_error e;
    gd_error_init(&e);
    gd_error_set_key(&e, "pinion.teeth");   /* no error yet: nothing to name */
    assert_string_equal(e.key, "");
    gd_error_set(&e, GD_ERR_STIFFNESS, "stiffness model %s: k <= 0 at tau = 0.35", "x");
    gd_error_set_key_restated(&e, "stiffness.%s", "model");
    gd_error_set_key(&e, "solver.t_end_s");   /* an outer caller: the first key stays */
    assert_string_equal(e.key, "stiffness.model");
    assert_string_equal(gd_error_detail(&e), "k <= 0 at tau = 0.35");
    assert_string_equal(e.message, "stiffness model x: k <= 0 at tau = 0.35");

    /* Not restated: the detail is the whole message. */
    gd_error_init(&e);
    assert_string_equal(e.key, "");
    gd_error_set(&e, GD_ERR_INPUT, "involute interference: the gear tip");
    gd_error_set_key(&e, "%s.teeth,%s.profile_shift", "pinion", "pinion");
    assert_string_equal(e.key, "pinion.teeth,pinion.profile_shift");
    assert_string_equal(gd_error_detail(&e), "involute interference: the gear tip");

    /* A restated subject without ": " leaves the message whole. */
    gd_error_init(&e);
    gd_error_set(&e, GD_ERR_INPUT, "no colon here");
    gd_error_set_key_restated(&e, "solver.t_end_s");
    assert_string_equal(gd_error_detail(&e), "no colon here");

    gd_error_set_key(NULL, "pair.backlash_um");   /* allowed, does nothing */
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_first_error_wins),
        cmocka_unit_test(test_null_error_is_allowed),
        cmocka_unit_test(test_error_key),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
