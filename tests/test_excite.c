/* Base excitation a(t): sine and tabulated signals, table file errors. */
#include "uk_test_support.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "uk_error.h"
#include "uk_excite.h"
#include "uk_scene.h"

/* The acceleration along x (the tables' axis here), m/s^2. */
static double signal(const uk_excite *ex, double t)
{
    double a[3];
    uk_excite_eval(ex, t, a);
    return a[0];
}

static uk_scene *scene_with(const char *dir, const char *excitation)
{
    char text[2048];
    snprintf(text, sizeof text,
             "tank: {shape: cylinder, radius: 0.5, liquid_depth: 0.6, height: 1}\n"
             "time: {end: 1, step: 0.01}\nexcitation: %s\n", excitation);
    uk_scene *s = NULL;
    if (uk_scene_load_text(text, "mem.yaml", dir, &s) != UK_OK) fail_msg("%s", uk_error_message());
    return s;
}

static void test_sine(void **state)
{
    (void)state;
    uk_scene *s = scene_with(".", "{type: sine, axis: [0, 1, 0.5], amplitude: 2.0, frequency: 0.5, phase: 0.25}");
    uk_excite *ex = NULL;
    assert_int_equal(uk_excite_create(s, &ex), UK_OK);
    double a[3];
    uk_excite_eval(ex, 0.7, a);
    double want = 2.0 * sin(2.0 * M_PI * 0.5 * 0.7 + 0.25);
    /* exact formula: round-off only */
    assert_true(fabs(a[0]) == 0.0 && fabs(a[1] - want) < 1e-15 && fabs(a[2] - 0.5 * want) < 1e-15);
    assert_true(uk_excite_peak(ex) == 2.0);
    uk_excite_destroy(&ex);
    assert_null(ex);
    uk_scene_destroy(&s);
}

static void test_none(void **state)
{
    (void)state;
    uk_scene *s = scene_with(".", "{type: none}");
    uk_excite *ex = NULL;
    assert_int_equal(uk_excite_create(s, &ex), UK_OK);
    double a[3];
    uk_excite_eval(ex, 0.3, a);
    assert_true(a[0] == 0.0 && a[1] == 0.0 && a[2] == 0.0);
    uk_excite_destroy(&ex);
    uk_scene_destroy(&s);
}

static void test_table(void **state)
{
    (void)state;
    char *dir = uk_test_tmpdir();
    free(uk_test_write_file(dir, "a.csv", "# t, a\n0.0, 0.0\n0.5,1.0  # peak\n\n1.0 -1.0\n"));
    uk_scene *s = scene_with(dir, "{type: table, axis: x, file: a.csv}");
    uk_excite *ex = NULL;
    assert_int_equal(uk_excite_create(s, &ex), UK_OK);
    assert_int_equal(uk_excite_samples(ex), 3);
    /* linear interpolation is exact for these sample points (round-off only) */
    assert_true(fabs(signal(ex, 0.25) - 0.5) < 1e-15);
    assert_true(fabs(signal(ex, 0.75) - 0.0) < 1e-15);
    assert_true(fabs(signal(ex, 1.0) + 1.0) < 1e-15);
    assert_true(signal(ex, 1.0001) == 0.0); /* zero after the last sample */
    assert_true(uk_excite_peak(ex) == 1.0);
    uk_excite_destroy(&ex);
    uk_scene_destroy(&s);

    free(uk_test_write_file(dir, "bad.csv", "0 0\n0.1 x\n"));
    s = scene_with(dir, "{type: table, axis: x, file: bad.csv}");
    assert_int_equal(uk_excite_create(s, &ex), UK_ERR_INPUT);
    assert_non_null(strstr(uk_error_message(), "bad.csv:2: expected two numbers"));
    assert_null(ex);
    uk_scene_destroy(&s);

    free(uk_test_write_file(dir, "order.csv", "0 0\n0.2 1\n0.1 2\n"));
    s = scene_with(dir, "{type: table, axis: x, file: order.csv}");
    assert_int_equal(uk_excite_create(s, &ex), UK_ERR_INPUT);
    assert_non_null(strstr(uk_error_message(), "order.csv:3: times must increase"));
    uk_scene_destroy(&s);

    char cmd[4200];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    assert_int_equal(uk_test_run(cmd, NULL), 0);
    free(dir);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_sine),
        cmocka_unit_test(test_none),
        cmocka_unit_test(test_table),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
