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

/* Base shear (uk_theory_base_shear) in its two limits, with damping to remove the
 * start transient: a slow sine moves the whole liquid with the tank, F = -m a; a sine far
 * above every mode leaves the impulsive mass only, F = -(m - m_c) a, with the convective
 * mass of the cylinder m_c = m sum_n 2 tanh(eps_n h/R) R / (eps_n (eps_n^2 - 1) h)
 * (docs/theory.md, "Base shear of a rigid tank"). */
static void shear_ratio(double f_hz, double *ratio)
{
    char text[512];
    snprintf(text, sizeof text,
             "tank: {shape: cylinder, radius: 0.5, liquid_depth: 0.6, height: 1}\n"
             "excitation: {type: sine, axis: x, amplitude: 0.1, frequency: %.17g}\n"
             "liquid: {damping: 2.0}\ntime: {end: 30}\n", f_hz);
    uk_scene *s = load(text);
    /* a crest of a(t) after 20 s (the transients decay as e^{-mu t / 2} = e^{-20}) */
    const double period = 1.0 / f_hz;
    double t[1] = {(ceil(20.0 / period) + 0.25) * period}, force[2]; /* sin = 1 there */
    assert_int_equal(uk_theory_base_shear(s, 12, 1, t, force), UK_OK);
    double m = 1000.0 * M_PI * 0.25 * 0.6, a = 0.1 * sin(2 * M_PI * f_hz * t[0]);
    *ratio = force[0] / (-m * a);
    assert_true(fabs(force[1]) < 1e-12 * fabs(force[0])); /* no y force under an x sine */
    uk_scene_destroy(&s);
}

static void test_base_shear_limits(void **state)
{
    (void)state;
    double slow, fast;
    shear_ratio(0.02, &slow); /* Omega / omega_1 = 0.02: the modes follow to (Omega / omega)^2 = 4e-4 */
    printf("  base shear / (-m a): slow sine %.6f\n", slow);
    assert_true(fabs(slow - 1.0) < 2e-3);
    shear_ratio(40.0, &fast); /* Omega = 251 rad/s, above the 12th mode's 27 rad/s by 9 */
    double mc = 0.0;
    for (int n = 1; n <= 12; n++) {
        double eps = uk_theory_j1prime_root(n);
        mc += 2.0 * tanh(eps * 0.6 / 0.5) * 0.5 / (eps * (eps * eps - 1.0) * 0.6);
    }
    printf("  fast sine %.6f, 1 - m_c/m %.6f\n", fast, 1.0 - mc);
    /* the modes still follow by (omega_n / Omega)^2 of their share of m_c (6e-4 of m_c for the
     * first, which holds most of it): 1e-3 of the impulsive mass */
    assert_true(fabs(fast - (1.0 - mc)) < 1e-3 * (1.0 - mc));
}

/* ---- limp roof (docs/coupling.md, section 9) ---- */

static uk_theory_roof roof_in(uk_tank_shape shape, double size, double depth, double gap, double mass,
                              double rho, int n_terms)
{
    return (uk_theory_roof){shape, size, depth, gap, mass, rho, 9.81, n_terms};
}

static double roof_omega(uk_theory_roof in)
{
    double w = 0.0;
    if (uk_theory_roof_frequency(&in, &w) != UK_OK) fail_msg("%s", uk_error_message());
    return w;
}

static double rel(double a, double b) { return fabs(a - b) / fabs(b); }

static void test_roof_full_cover(void **state)
{
    (void)state;
    /* gap 0: the mass matrix is m_s N (the modes are orthogonal on the disc),
     * so the pencil is diagonal and its lowest eigenvalue is the closed form;
     * 1e-6 leaves room for the quadrature of M (~1e-13) and round-off */
    const double ms[] = {0.38, 5.8, 37.6};
    for (int i = 0; i < 3; i++) {
        uk_theory_roof in = roof_in(UK_TANK_CYLINDER, 0.5, 0.5, 0.0, ms[i], 1000.0, 60);
        double w = roof_omega(in), wc = 0.0;
        assert_int_equal(uk_theory_roof_full_cover(&in, &wc), UK_OK);
        double k = 1.841184 / 0.5, kt = k * tanh(k * 0.5);
        /* the closed form by hand, 1e-6: the root is given to 7 digits */
        assert_true(rel(wc, sqrt(9.81 * kt / (1 + ms[i] * kt / 1000.0))) < 1e-6);
        assert_true(rel(w, wc) < 1e-6);
    }
    /* the full-scale tank: R 21.35 m, h' 18 m, 100 kg/m^2 on a 700 kg/m^3 liquid */
    uk_theory_roof big = roof_in(UK_TANK_CYLINDER, 21.35, 18.0, 0.0, 100.0, 700.0, 60);
    double wb = roof_omega(big), wbc = 0.0;
    assert_int_equal(uk_theory_roof_full_cover(&big, &wbc), UK_OK);
    assert_true(rel(wb, wbc) < 1e-6);
    /* the box slab the same way (modes sin(n pi x / L), n odd) */
    uk_theory_roof box = roof_in(UK_TANK_BOX, 1.0, 0.5, 0.0, 37.6, 1000.0, 60);
    double wx = roof_omega(box), wxc = 0.0;
    assert_int_equal(uk_theory_roof_full_cover(&box, &wxc), UK_OK);
    assert_true(rel(wx, wxc) < 1e-6);
}

static void test_roof_light_limit(void **state)
{
    (void)state;
    /* m_s = 1e-6 kg/m^2 with a 1 cm gap: the roof's inertia shifts omega^2 by
     * ~ m_s k t / rho ~ 3e-9, far below the 1e-6 asked of the bare tank */
    uk_theory_roof in = roof_in(UK_TANK_CYLINDER, 0.5, 0.5, 0.01, 1e-6, 1000.0, 60);
    double k1 = uk_theory_j1prime_root(1) / 0.5;
    assert_true(rel(roof_omega(in), sqrt(9.81 * k1 * tanh(k1 * 0.5))) < 1e-6);
    uk_theory_roof box = roof_in(UK_TANK_BOX, 1.0, 0.5, 0.01, 1e-6, 1000.0, 60);
    assert_true(rel(roof_omega(box), sqrt(9.81 * M_PI * tanh(M_PI * 0.5))) < 1e-6);
}

static void test_roof_convergence(void **state)
{
    (void)state;
    /* 1 cm gap, 5.8 kg/m^2: 60 and 120 terms agree to 1e-5 (the brief's
     * ~5 digits; the eigenvalue is variational, so it falls monotonically) */
    double w60 = roof_omega(roof_in(UK_TANK_CYLINDER, 0.5, 0.5, 0.01, 5.8, 1000.0, 60));
    double w120 = roof_omega(roof_in(UK_TANK_CYLINDER, 0.5, 0.5, 0.01, 5.8, 1000.0, 120));
    print_message("roof 5.8 kg/m^2, gap 1 cm: omega %.8f (60 terms) %.8f (120 terms) rad/s\n", w60, w120);
    assert_true(rel(w60, w120) < 1e-5);
    assert_true(w120 <= w60 * (1 + 1e-12)); /* more terms, a larger trial space: no higher (round-off aside) */
}

static void test_roof_monotonic(void **state)
{
    (void)state;
    /* exact orderings of the theory; the margins are far above the 1e-5 convergence */
    double prev = 1e30;
    const double ms[] = {0.39, 5.8, 37.6, 100.0};
    for (int i = 0; i < 4; i++) {
        double w = roof_omega(roof_in(UK_TANK_CYLINDER, 0.5, 0.5, 0.01, ms[i], 1000.0, 60));
        assert_true(w < prev); /* heavier rings lower */
        prev = w;
    }
    double bare = roof_omega(roof_in(UK_TANK_CYLINDER, 0.5, 0.5, 0.5, 37.6, 1000.0, 60)); /* gap = R: no roof */
    double wprev = roof_omega(roof_in(UK_TANK_CYLINDER, 0.5, 0.5, 0.0, 37.6, 1000.0, 60));
    const double gaps[] = {0.01, 0.05, 0.1, 0.25};
    for (int i = 0; i < 4; i++) {
        double w = roof_omega(roof_in(UK_TANK_CYLINDER, 0.5, 0.5, gaps[i], 37.6, 1000.0, 60));
        assert_true(w > wprev && w < bare); /* a wider gap rings higher, towards the bare tank */
        wprev = w;
    }
}

static void test_roof_issue_table(void **state)
{
    (void)state;
    /* R 0.5 m, depth 0.5 m, draft m_s / rho (rho 1000), gap 1 cm; 120 terms */
    struct { double ms, gap, want_hz; } row[] = {{5.8, 0.01, 0.9229}, {0.39, 0.01, 0.9321},
                                                 {37.6, 0.0, 0.8706}, {0.38, 0.0, 0.9321}};
    for (int i = 0; i < 4; i++) {
        double hp = 0.5 - row[i].ms / 1000.0;
        double f = roof_omega(roof_in(UK_TANK_CYLINDER, 0.5, hp, row[i].gap, row[i].ms, 1000.0, 120)) / (2 * M_PI);
        print_message("roof %5.2f kg/m^2, gap %.2f m, h' %.4f m: f1 = %.5f Hz (issue: %.4f Hz)\n", row[i].ms,
                      row[i].gap, hp, f, row[i].want_hz);
        /* the issue gives 4 digits: 5e-4 relative covers their rounding; the
         * Galerkin sum itself has converged to ~1e-6 at 120 terms */
        assert_true(rel(f, row[i].want_hz) < 5e-4);
    }
}

static void test_roof_bad_input(void **state)
{
    (void)state;
    double w;
    uk_theory_roof in = roof_in(UK_TANK_CYLINDER, 0.5, 0.5, 0.6, 5.8, 1000.0, 60); /* gap > R */
    assert_int_equal(uk_theory_roof_frequency(&in, &w), UK_ERR_INPUT);
    in = roof_in(UK_TANK_CYLINDER, 0.5, -0.1, 0.01, 5.8, 1000.0, 60);
    assert_int_equal(uk_theory_roof_frequency(&in, &w), UK_ERR_INPUT);
    assert_int_equal(uk_theory_roof_full_cover(&in, &w), UK_ERR_INPUT);
    in = roof_in(UK_TANK_CYLINDER, 0.5, 0.5, 0.01, -1.0, 1000.0, 60);
    assert_int_equal(uk_theory_roof_frequency(&in, &w), UK_ERR_INPUT);
    in = roof_in(UK_TANK_BOX, 1.0, 0.5, 0.01, 5.8, 1000.0, 0);
    assert_int_equal(uk_theory_roof_frequency(&in, &w), UK_ERR_INPUT);
    assert_int_equal(uk_theory_roof_frequency(NULL, &w), UK_ERR_INPUT);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_roots),
        cmocka_unit_test(test_seed_closed_form),
        cmocka_unit_test(test_box_quasi_static),
        cmocka_unit_test(test_base_shear_limits),
        cmocka_unit_test(test_roof_full_cover),
        cmocka_unit_test(test_roof_light_limit),
        cmocka_unit_test(test_roof_convergence),
        cmocka_unit_test(test_roof_monotonic),
        cmocka_unit_test(test_roof_issue_table),
        cmocka_unit_test(test_roof_bad_input),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
