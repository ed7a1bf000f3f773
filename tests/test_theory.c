/* Linear sloshing theory: J1' roots, frequencies, and the modal integration
 * against the closed-form wall elevation of the design notes (section 4). */
#include "uk_test_support.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "uk_error.h"
#include "uk_scene.h"
#include "uk_theory.h"

static uk_scene *load(const char *text)
{
    uk_scene *s = NULL;
    if (uk_scene_load_text(text, "mem.yaml", ".", &s) != UK_OK) fail_msg("%s", uk_error_message());
    return s;
}

static void test_roots(void **state)
{
    (void)state;
    /* tabulated roots of J1' (Abramowitz & Stegun 9.5), 6 decimals given */
    const double want[] = {1.841184, 5.331443, 8.536316, 11.706005, 14.863589};
    for (int n = 1; n <= 5; n++) assert_true(fabs(uk_theory_j1prime_root(n) - want[n - 1]) < 1e-6);
    for (int n = 1; n <= 30; n++) {
        double x = uk_theory_j1prime_root(n);
        assert_true(fabs(j0(x) - j1(x) / x) < 1e-12); /* a root to round-off */
        if (n > 1) assert_true(x > uk_theory_j1prime_root(n - 1) + 3.0); /* no root skipped */
    }
}

static void test_seed_closed_form(void **state)
{
    (void)state;
    uk_scene *s = NULL;
    assert_int_equal(uk_scene_load("scenes/seed-validation.yaml", &s), UK_OK);
    double w1;
    assert_int_equal(uk_theory_first_frequency(s, &w1), UK_OK);
    double k1 = 1.841184 / 0.5;
    assert_true(fabs(w1 - sqrt(9.81 * k1 * tanh(k1 * 0.6))) < 1e-5);

    enum { N = 101, MODES = 12 };
    double t[N], eta[N];
    for (int i = 0; i < N; i++) t[i] = 0.1 * i;
    assert_int_equal(uk_theory_elevation(s, 0.5, 0.0, MODES, N, t, eta), UK_OK);
    const double A = 0.050522, W = 2 * M_PI * 0.875, g = 9.81, R = 0.5, h = 0.6;
    double peak = 0.0, err = 0.0;
    for (int i = 0; i < N; i++) {
        double e = 0.0;
        for (int n = 1; n <= MODES; n++) {
            double eps = uk_theory_j1prime_root(n), k = eps / R, w = sqrt(g * k * tanh(k * h));
            e += -(A / g) * 2 * R * w * (w * sin(W * t[i]) - W * sin(w * t[i])) / ((eps * eps - 1) * (w * w - W * W));
        }
        peak = fmax(peak, fabs(e));
        err = fmax(err, fabs(e - eta[i]));
    }
    /* RK4 at 1/400 of the shortest period: error ~ (2 pi / 400)^4 relative; allow 1e-6 of the peak */
    assert_true(err < 1e-6 * peak);
    assert_true(peak > 0.01); /* near resonance the wall wave grows to centimetres */
    /* the wave at the wall goes down first when the tank accelerates towards +x */
    assert_true(eta[1] < 0.0);
    uk_scene_destroy(&s);
}

static void test_box_quasi_static(void **state)
{
    (void)state;
    /* a very slow ramp-free sine: the surface tilts as -a x / g */
    uk_scene *s = load("tank: {shape: box, length: 1.0, width: 0.4, liquid_depth: 0.5, height: 1}\n"
                       "excitation: {type: sine, axis: x, amplitude: 0.1, frequency: 0.01, phase: 1.5707963267948966}\n"
                       "liquid: {damping: 2.0}\n"
                       "time: {end: 60}\n");
    double t[1] = {50.0}, eta[1];
    assert_int_equal(uk_theory_elevation(s, 0.3, 0.1, 40, 1, t, eta), UK_OK);
    double a = 0.1 * sin(2 * M_PI * 0.01 * 50.0 + M_PI / 2);
    /* 40 modes: the series of x converges as 1/n^2 (truncation ~1 %); damping removes the start transient */
    assert_true(fabs(eta[0] - (-a * 0.3 / 9.81)) < 0.02 * fabs(a * 0.3 / 9.81));
    uk_scene_destroy(&s);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_roots),
        cmocka_unit_test(test_seed_closed_form),
        cmocka_unit_test(test_box_quasi_static),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
