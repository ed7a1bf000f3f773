/* test_quad — triangle and interval quadrature rules (uk_quad.c). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "uk_error.h"
#include "uk_quad.h"
#include "uk_test_support.h"

static double fact(int n)
{
    double f = 1.0;
    for (int i = 2; i <= n; i++) f *= i;
    return f;
}

/* Exact mean of l2^a l3^b over the triangle: 2 a! b! / (a+b+2)! (area normalised to 1). */
static double mono_mean(int a, int b) { return 2.0 * fact(a) * fact(b) / fact(a + b + 2); }

/* Every stored rule integrates every monomial of total degree <= its degree.
 * Tolerance 1e-13 relative: the tabulated values carry 15 significant digits. */
static void test_stored_rules_exact(void **state)
{
    (void)state;
    for (int deg = 1; deg <= UK_QUAD_MAX_DEGREE; deg++) {
        uk_quad_rule r;
        assert_int_equal(uk_quad_triangle(deg, &r), UK_OK);
        assert_true(r.degree >= deg);
        assert_true(r.n <= UK_QUAD_MAX_POINTS);
        double wsum = 0.0;
        for (int q = 0; q < r.n; q++) {
            assert_true(r.w[q] > 0.0); /* positive weights */
            for (int k = 0; k < 3; k++) assert_true(r.l[q][k] > 0.0 && r.l[q][k] < 1.0);
            assert_true(fabs(r.l[q][0] + r.l[q][1] + r.l[q][2] - 1.0) < 1e-14);
            wsum += r.w[q];
        }
        assert_true(fabs(wsum - 1.0) < 1e-13);
        for (int d = 0; d <= r.degree; d++)
            for (int a = 0; a <= d; a++) {
                int b = d - a;
                double s = 0.0;
                for (int q = 0; q < r.n; q++) s += r.w[q] * pow(r.l[q][1], a) * pow(r.l[q][2], b);
                double ex = mono_mean(a, b);
                if (fabs(s - ex) > 1e-13 * ex)
                    fail_msg("rule degree %d: monomial l2^%d l3^%d: %.16g vs %.16g", r.degree, a, b, s, ex);
            }
        /* the stated degree is tight: some monomial of degree+1 is not integrated exactly */
        double worst = 0.0;
        for (int a = 0; a <= r.degree + 1; a++) {
            int b = r.degree + 1 - a;
            double s = 0.0;
            for (int q = 0; q < r.n; q++) s += r.w[q] * pow(r.l[q][1], a) * pow(r.l[q][2], b);
            worst = fmax(worst, fabs(s - mono_mean(a, b)) / mono_mean(a, b));
        }
        assert_true(worst > 1e-10);
    }
}

/* Gauss-Legendre on [0,1]: exact to degree 2n-1 (tolerance 1e-13 relative, round-off). */
static void test_gauss_legendre(void **state)
{
    (void)state;
    double x[128], w[128];
    for (int n = 1; n <= 40; n++) {
        assert_int_equal(uk_quad_gauss_legendre(n, x, w), UK_OK);
        for (int p = 0; p <= 2 * n - 1; p++) {
            double s = 0.0;
            for (int i = 0; i < n; i++) s += w[i] * pow(x[i], p);
            if (fabs(s - 1.0 / (p + 1)) > 1e-13 / (p + 1))
                fail_msg("GL n=%d: x^%d gives %.16g", n, p, s);
        }
    }
    /* a large rule stays accurate: integral of cos(10x) on [0,1] (tolerance 1e-14) */
    assert_int_equal(uk_quad_gauss_legendre(128, x, w), UK_OK);
    double s = 0.0;
    for (int i = 0; i < 128; i++) s += w[i] * cos(10.0 * x[i]);
    assert_true(fabs(s - sin(10.0) / 10.0) < 1e-14);
}

/* The collapsed (Duffy) product rule is exact to degree 2n-2 (tolerance 1e-13). */
static void test_collapsed(void **state)
{
    (void)state;
    static double l[3 * 20 * 20], w[20 * 20];
    for (int n = 1; n <= 20; n++) {
        assert_int_equal(uk_quad_triangle_collapsed(n, l, w), UK_OK);
        for (int d = 0; d <= 2 * n - 2; d++)
            for (int a = 0; a <= d; a++) {
                int b = d - a;
                double s = 0.0;
                for (int q = 0; q < n * n; q++) s += w[q] * pow(l[3 * q + 1], a) * pow(l[3 * q + 2], b);
                double ex = mono_mean(a, b);
                if (fabs(s - ex) > 1e-13 * ex) fail_msg("collapsed n=%d: l2^%d l3^%d", n, a, b);
            }
    }
}

/* Requests outside the stored range fail with a message, not garbage. */
static void test_bad_requests(void **state)
{
    (void)state;
    uk_quad_rule r;
    double x[4], w[4];
    assert_int_equal(uk_quad_triangle(UK_QUAD_MAX_DEGREE + 1, &r), UK_ERR_INPUT);
    assert_non_null(strstr(uk_error_message(), "degree"));
    assert_int_equal(uk_quad_triangle(-1, &r), UK_ERR_INPUT);
    assert_int_equal(uk_quad_gauss_legendre(0, x, w), UK_ERR_INPUT);
    assert_int_equal(uk_quad_gauss_legendre(129, x, w), UK_ERR_INPUT);
    assert_int_equal(uk_quad_triangle(0, &r), UK_OK); /* degree 0 -> the 1-point rule */
    assert_int_equal(r.n, 1);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_stored_rules_exact),
        cmocka_unit_test(test_gauss_legendre),
        cmocka_unit_test(test_collapsed),
        cmocka_unit_test(test_bad_requests),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
