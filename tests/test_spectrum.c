/* Response spectra (uk_spectrum): the Nigam-Jennings recurrence against the
 * closed-form response of a damped oscillator from rest, to a constant
 * acceleration (the recurrence is exact for a piecewise-linear load) and to a
 * sine (steady state plus transient, sampled finely). */
#include "uk_test_support.h"

#include <math.h>
#include <stdlib.h>

#include "uk_error.h"
#include "uk_spectrum.h"

/* x'' + 2 z w x' + w^2 x = -a0 from rest: x = -(a0/w^2) (1 - e^{-z w t} (cos wd t + z w / wd sin wd t)). */
static double step_response(double a0, double w, double z, double t)
{
    double wd = w * sqrt(1.0 - z * z);
    return -a0 / (w * w) * (1.0 - exp(-z * w * t) * (cos(wd * t) + z * w / wd * sin(wd * t)));
}

static void test_constant_exact(void **state)
{
    (void)state;
    const size_t n = 2001;
    const double h = 0.01, a0 = 0.7; /* s, m/s^2 */
    double *a = malloc(n * sizeof *a), *x = malloc(n * sizeof *x);
    assert_non_null(a);
    assert_non_null(x);
    for (size_t i = 0; i < n; i++) a[i] = a0;
    const double periods[] = {0.05, 0.37, 1.0, 4.2, 20.0};
    const double zetas[] = {0.0, 0.005, 0.01, 0.2};
    for (int p = 0; p < 5; p++)
        for (int zi = 0; zi < 4; zi++) {
            double w = 2.0 * M_PI / periods[p];
            uk_spectrum_point pt;
            assert_int_equal(uk_spectrum_oscillator(a, n, h, periods[p], zetas[zi], &pt, x), UK_OK);
            double scale = a0 / (w * w), peak = 0.0;
            for (size_t i = 0; i < n; i++) {
                double want = step_response(a0, w, zetas[zi], (double)i * h);
                /* exact for a load linear over each step: round-off only (2000 steps of a 2x2 map) */
                assert_true(fabs(x[i] - want) <= 1e-10 * scale);
                peak = fmax(peak, fabs(want));
            }
            assert_true(fabs(pt.sd - peak) <= 1e-10 * scale);
            assert_true(fabs(pt.psv - w * pt.sd) <= 1e-14 * w * pt.sd);
            assert_true(fabs(pt.psa - w * w * pt.sd) <= 1e-14 * w * w * pt.sd);
        }
    free(a);
    free(x);
}

/* The response to a = A sin(W t) from rest, closed form: the steady state
 * C1 sin W t + C2 cos W t plus the free vibration that starts it from rest. */
static double sine_response(double A, double W, double w, double z, double t)
{
    double d = (w * w - W * W) * (w * w - W * W) + 4.0 * z * z * w * w * W * W;
    double c1 = -A * (w * w - W * W) / d, c2 = 2.0 * A * z * w * W / d;
    double wd = w * sqrt(1.0 - z * z);
    double b1 = -c2, b2 = (z * w * b1 - W * c1) / wd;
    return c1 * sin(W * t) + c2 * cos(W * t) + exp(-z * w * t) * (b1 * cos(wd * t) + b2 * sin(wd * t));
}

static void test_sine_closed_form(void **state)
{
    (void)state;
    const double A = 0.5, W = 2.0 * M_PI / 1.3, dur = 30.0; /* m/s^2, rad/s, s */
    const double h = 1.0 / 2000.0;                            /* s: W h = 2.4e-3, interpolation error ~1e-6 */
    const size_t n = (size_t)(dur / h) + 1;
    double *a = malloc(n * sizeof *a);
    assert_non_null(a);
    for (size_t i = 0; i < n; i++) a[i] = A * sin(W * (double)i * h);
    const double periods[] = {0.1, 0.5, 1.0, 1.3, 1.5, 3.0, 10.0, 20.0};
    const double zetas[] = {0.005, 0.01};
    for (int zi = 0; zi < 2; zi++)
        for (int p = 0; p < 8; p++) {
            double w = 2.0 * M_PI / periods[p];
            uk_spectrum_point pt;
            assert_int_equal(uk_spectrum_oscillator(a, n, h, periods[p], zetas[zi], &pt, NULL), UK_OK);
            /* the independent peak: the closed form on a grid 5 times finer, refined by a parabola */
            double peak = 0.0;
            const size_t m = 5 * (n - 1);
            for (size_t k = 0; k <= m; k++) peak = fmax(peak, fabs(sine_response(A, W, w, zetas[zi], dur * k / m)));
            double err = fabs(pt.sd - peak) / peak;
            /* the target 0.5 %; expected ~1e-5 (sampling of the peak at T/h >= 200) */
            assert_true(err < 5e-3);
            assert_true(err < 1e-4);
        }
    free(a);
}

static void test_periods_and_errors(void **state)
{
    (void)state;
    double T[50];
    assert_int_equal(uk_spectrum_periods(0.1, 20.0, 50, T), UK_OK);
    assert_true(T[0] == 0.1 && T[49] == 20.0);
    for (int i = 1; i < 49; i++) /* even steps in log T: ratio (200)^(1/49) */
        assert_true(fabs(T[i] / T[i - 1] - pow(200.0, 1.0 / 49.0)) < 1e-12);
    assert_int_equal(uk_spectrum_periods(1.0, 1.0, 50, T), UK_ERR_INPUT);
    double a[3] = {0, 1, 0};
    uk_spectrum_point pt;
    assert_int_equal(uk_spectrum_oscillator(a, 3, 0.01, 0.0, 0.01, &pt, NULL), UK_ERR_INPUT);
    assert_int_equal(uk_spectrum_oscillator(a, 3, 0.01, 1.0, 1.0, &pt, NULL), UK_ERR_INPUT);
    assert_int_equal(uk_spectrum_oscillator(a, 1, 0.01, 1.0, 0.01, &pt, NULL), UK_ERR_INPUT);
    assert_int_equal(uk_spectrum_oscillator(a, 3, -0.01, 1.0, 0.01, &pt, NULL), UK_ERR_INPUT);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_constant_exact),
        cmocka_unit_test(test_sine_closed_form),
        cmocka_unit_test(test_periods_and_errors),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
