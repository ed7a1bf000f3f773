/* The free surface without a roof, linear mode, against linear theory:
 * rest stays at rest, free-decay frequency, damping, energy, forced response. */
#include "uk_test_support.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "uk_error.h"
#include "uk_excite.h"
#include "uk_mesher.h"
#include "uk_scene.h"
#include "uk_setup.h"
#include "uk_signal.h"
#include "uk_surface.h"
#include "uk_theory.h"

typedef struct {
    uk_scene *scene;
    uk_mesh *mesh;
    uk_surface *surf;
    uk_excite *ex;
    size_t probe; /* surface node nearest (R, 0) */
} fixture;

static void setup(fixture *f, const char *text)
{
    memset(f, 0, sizeof *f);
    if (uk_scene_load_text(text, "mem.yaml", ".", &f->scene) != UK_OK) fail_msg("%s", uk_error_message());
    uk_mesher_report rep;
    if (uk_mesher_build(f->scene, NULL, 1.0, &f->mesh, &rep) != UK_OK) fail_msg("%s", uk_error_message());
    if (uk_setup_surface(f->scene, f->mesh, &f->surf) != UK_OK) fail_msg("%s", uk_error_message());
    if (uk_excite_create(f->scene, &f->ex) != UK_OK) fail_msg("%s", uk_error_message());
    const double *x = uk_surface_positions(f->surf);
    double best = INFINITY;
    double R = f->scene->tank.shape == UK_TANK_BOX ? f->scene->tank.length / 2 : f->scene->tank.radius;
    for (size_t i = 0; i < uk_surface_count(f->surf); i++) {
        double d = hypot(x[3 * i] - R, x[3 * i + 1]);
        if (d < best) {
            best = d;
            f->probe = i;
        }
    }
    assert_true(best < 1e-9); /* the mesh has a node on the wall at theta = 0 */
}

static void teardown(fixture *f)
{
    uk_excite_destroy(&f->ex);
    uk_surface_destroy(&f->surf);
    uk_mesh_destroy(&f->mesh);
    uk_scene_destroy(&f->scene);
}

/* eta = A J1(k1 r)/J1(eps1) cos(theta): the first cylinder mode */
typedef struct {
    double amp, k;
} mode_shape;

static double first_mode(double x, double y, void *ctx)
{
    mode_shape *m = ctx;
    double r = hypot(x, y);
    return r > 0 ? m->amp * j1(m->k * r) / j1(uk_theory_j1prime_root(1)) * x / r : 0.0;
}

static double box_mode(double x, double y, void *ctx)
{
    mode_shape *m = ctx;
    (void)y;
    return m->amp * sin(m->k * x);
}

static const char *cylinder =
    "tank: {shape: cylinder, radius: 0.5, liquid_depth: 0.6, height: 1.0}\n"
    "mesh: {size: %g}\n"
    "liquid: {damping: %g}\n"
    "time: {end: 10, step: %g}\n";

static void test_rest_stays_at_rest(void **state)
{
    (void)state;
    char text[1024];
    snprintf(text, sizeof text, cylinder, 0.1, 0.0, 0.01);
    fixture f;
    setup(&f, text);
    double worst = 0.0;
    for (int k = 0; k < 300; k++) {
        assert_int_equal(uk_surface_step(f.surf, 0.01 * k, 0.01, f.ex), UK_OK);
        const double *eta = uk_surface_elevation(f.surf);
        for (size_t i = 0; i < uk_surface_count(f.surf); i++) worst = fmax(worst, fabs(eta[i]));
    }
    /* the bound: |eta| <= 1e-12 m over the run */
    assert_true(worst <= 1e-12);
    teardown(&f);
}

/* Free decay of the first mode: returns the measured omega and records the wall series. */
static double free_decay(fixture *f, double dt, int periods, double *amp_first, double *amp_last, double mu)
{
    double w1;
    assert_int_equal(uk_theory_first_frequency(f->scene, &w1), UK_OK);
    mode_shape m = {0.001, uk_theory_j1prime_root(1) / f->scene->tank.radius};
    uk_surface_set_elevation(f->surf, first_mode, &m);
    size_t n = (size_t)(periods * 2 * M_PI / w1 / dt) + 1;
    double *t = malloc(n * sizeof *t), *y = malloc(n * sizeof *y);
    for (size_t k = 0; k < n; k++) {
        t[k] = k * dt;
        y[k] = uk_surface_elevation(f->surf)[f->probe];
        if (k + 1 < n) assert_int_equal(uk_surface_step(f->surf, t[k], dt, f->ex), UK_OK);
    }
    double omega = 0.0;
    assert_int_equal(uk_signal_frequency(t, y, n, &omega), UK_OK);
    if (amp_first) {
        double pt[4096], py[4096];
        size_t np = uk_signal_maxima(t, y, n, pt, py, 4096);
        *amp_first = py[0] * exp(0.0 * mu);
        *amp_last = py[np - 1];
        amp_first[1] = pt[0];
        amp_last[1] = pt[np - 1];
    }
    free(t);
    free(y);
    return omega;
}

static void test_free_decay_frequency(void **state)
{
    (void)state;
    /* the shipped validation scene's resolution, without its excitation */
    uk_scene *seed = NULL;
    assert_int_equal(uk_scene_load("scenes/seed-validation.yaml", &seed), UK_OK);
    char text[1024];
    snprintf(text, sizeof text,
             "tank: {shape: cylinder, radius: 0.5, liquid_depth: 0.6, height: 1.0}\n"
             "mesh: {size: %.17g, surface_size: %.17g}\ntime: {end: 10, step: %.17g}\n",
             seed->mesh.size, seed->mesh.surface_size, seed->time.step);
    uk_scene_destroy(&seed);
    fixture f;
    setup(&f, text);
    double w1;
    uk_theory_first_frequency(f.scene, &w1);
    double w = free_decay(&f, f.scene->time.step, 10, NULL, NULL, 0.0);
    printf("  free decay: omega %.6f rad/s, theory %.6f, error %+.4f %%\n", w, w1, 100 * (w - w1) / w1);
    /* the target: within 0.1 % of omega_1 at the shipped default resolution */
    assert_true(fabs(w - w1) / w1 < 0.001);
    teardown(&f);
}

static void test_energy_100_periods(void **state)
{
    (void)state;
    char text[1024];
    snprintf(text, sizeof text, cylinder, 0.1, 0.0, 0.01);
    fixture f;
    setup(&f, text);
    mode_shape m = {0.002, uk_theory_j1prime_root(1) / 0.5};
    uk_surface_set_elevation(f.surf, first_mode, &m);
    double w1;
    uk_theory_first_frequency(f.scene, &w1);
    size_t n = (size_t)(100 * 2 * M_PI / w1 / 0.01);
    uk_surface_fields fl;
    assert_int_equal(uk_surface_fields_at(f.surf, 0.0, f.ex, &fl), UK_OK);
    double e0 = fl.energy[2], worst = 0.0;
    for (size_t k = 0; k < n; k++) {
        assert_int_equal(uk_surface_step(f.surf, 0.01 * k, 0.01, f.ex), UK_OK);
        if (k % 50 == 49) {
            assert_int_equal(uk_surface_fields_at(f.surf, 0.01 * (k + 1), f.ex, &fl), UK_OK);
            worst = fmax(worst, fabs(fl.energy[2] - e0) / e0);
        }
    }
    printf("  100 periods: largest energy change %.3f %%\n", 100 * worst);
    /* the bound for undamped linear sloshing: 0.5 % */
    assert_true(worst <= 0.005);
    teardown(&f);
}

static void test_damping_decay(void **state)
{
    (void)state;
    const double mu = 0.2;
    char text[1024];
    snprintf(text, sizeof text, cylinder, 0.1, mu, 0.01);
    fixture f;
    setup(&f, text);
    double first[2], last[2];
    free_decay(&f, 0.01, 10, first, last, mu);
    double measured = last[0] / first[0], expected = exp(-mu * (last[1] - first[1]) / 2.0);
    printf("  damping: amplitude ratio %.5f, e^(-mu t/2) %.5f\n", measured, expected);
    /* the bound: decay as e^(-mu t/2) within 2 % */
    assert_true(fabs(measured - expected) / expected < 0.02);
    teardown(&f);
}

static void test_seed_validation_forced(void **state)
{
    (void)state;
    /* the shipped scene at its default resolution, 0-5 s */
    fixture f;
    uk_scene *s = NULL;
    assert_int_equal(uk_scene_load("scenes/seed-validation.yaml", &s), UK_OK);
    setup(&f, s->text);
    uk_scene_destroy(&s);
    const double dt = f.scene->time.step;
    const size_t n = (size_t)(5.0 / dt + 0.5) + 1;
    double *t = malloc(n * sizeof *t), *y = malloc(n * sizeof *y), *th = malloc(n * sizeof *th);
    for (size_t k = 0; k < n; k++) {
        t[k] = k * dt;
        y[k] = uk_surface_elevation(f.surf)[f.probe];
        if (k + 1 < n) assert_int_equal(uk_surface_step(f.surf, t[k], dt, f.ex), UK_OK);
    }
    assert_int_equal(uk_theory_elevation(f.scene, 0.5, 0.0, 20, n, t, th), UK_OK);
    double peak = 0.0, err = 0.0;
    for (size_t k = 0; k < n; k++) {
        peak = fmax(peak, fabs(th[k]));
        err = fmax(err, fabs(y[k] - th[k]));
    }
    printf("  seed validation 0-5 s: max |eta - theory| = %.3f %% of the peak %.4f m\n", 100 * err / peak, peak);
    /* the target over 0-5 s: 1.5 % of the theory's peak */
    assert_true(err <= 0.015 * peak);
    free(t);
    free(y);
    free(th);
    teardown(&f);
}

static void test_box_frequency(void **state)
{
    (void)state;
    fixture f;
    setup(&f, "tank: {shape: box, length: 1.0, width: 0.4, liquid_depth: 0.5, height: 0.8}\n"
              "mesh: {size: 0.05}\ntime: {end: 10, step: 0.01}\n");
    /* first x mode of a box: eta = A sin(pi x / L) (odd, cos(pi (x + L/2)/L) up to sign) */
    mode_shape m = {0.001, M_PI / 1.0};
    uk_surface_set_elevation(f.surf, box_mode, &m);
    double w1;
    uk_theory_first_frequency(f.scene, &w1);
    size_t n = (size_t)(8 * 2 * M_PI / w1 / 0.01) + 1;
    double *t = malloc(n * sizeof *t), *y = malloc(n * sizeof *y);
    for (size_t k = 0; k < n; k++) {
        t[k] = k * 0.01;
        y[k] = uk_surface_elevation(f.surf)[f.probe];
        if (k + 1 < n) assert_int_equal(uk_surface_step(f.surf, t[k], 0.01, f.ex), UK_OK);
    }
    double w;
    assert_int_equal(uk_signal_frequency(t, y, n, &w), UK_OK);
    printf("  box: omega %.5f rad/s, theory %.5f, error %+.3f %%\n", w, w1, 100 * (w - w1) / w1);
    /* box faces are flat: no chordal error, a 0.05 m mesh is within 0.3 % */
    assert_true(fabs(w - w1) / w1 < 0.003);
    free(t);
    free(y);
    teardown(&f);
}

/* The discrete surface's eigenfrequencies (uk_surface_frequencies) against the
 * box's modes omega^2 = g k tanh(k h), k = pi sqrt((m/L)^2 + (n/W)^2): the
 * three lowest are (m, n) = (1, 0), (2, 0), (0, 1). */
static void test_surface_frequencies(void **state)
{
    (void)state;
    fixture f;
    setup(&f, "tank: {shape: box, length: 1.0, width: 0.4, liquid_depth: 0.5, height: 0.8}\n"
              "mesh: {size: 0.05}\ntime: {end: 10, step: 0.01}\n");
    double omega[4];
    size_t n = 0;
    if (uk_surface_frequencies(f.surf, 4, omega, &n) != UK_OK) fail_msg("%s", uk_error_message());
    assert_int_equal(n, 4);
    const double k[3] = {M_PI, 2.0 * M_PI, M_PI / 0.4};
    for (int i = 0; i < 3; i++) {
        double w = sqrt(9.81 * k[i] * tanh(k[i] * 0.5));
        printf("  box mode %d: omega %.5f rad/s, theory %.5f, error %+.3f %%\n", i + 1, omega[i], w,
               100 * (omega[i] - w) / w);
        /* the free-decay test's tolerance for the first mode (0.3 %); the shorter modes have
         * fewer elements per wavelength: 1 % */
        assert_true(fabs(omega[i] - w) / w < (i == 0 ? 0.003 : 0.01));
    }
    for (int i = 1; i < 4; i++) assert_true(omega[i] >= omega[i - 1]);
    teardown(&f);
}

/* A limp mass m (kg/m^2) over the whole surface (uk_surface_frequencies_loaded):
 * rho (phi_t + g eta) = -m eta_tt gives omega^2 = g k tanh(k h) / (1 + (m / rho)
 * k tanh(k h)) for each mode of the box; m = 40 kg/m^2 lowers the first by 5.6 %. */
static void test_surface_frequencies_loaded(void **state)
{
    (void)state;
    fixture f;
    setup(&f, "tank: {shape: box, length: 1.0, width: 0.4, liquid_depth: 0.5, height: 0.8}\n"
              "mesh: {size: 0.05}\ntime: {end: 10, step: 0.01}\n");
    const size_t ns = uk_surface_count(f.surf);
    double *m = malloc(ns * sizeof *m), omega[4], bare[4];
    for (size_t i = 0; i < ns; i++) m[i] = 40.0;
    size_t n = 0, nb = 0;
    if (uk_surface_frequencies_loaded(f.surf, m, 4, omega, &n) != UK_OK) fail_msg("%s", uk_error_message());
    assert_int_equal(uk_surface_frequencies(f.surf, 4, bare, &nb), UK_OK);
    assert_int_equal(n, 4);
    const double k[3] = {M_PI, 2.0 * M_PI, M_PI / 0.4}, rho = f.scene->liquid.density;
    for (int i = 0; i < 3; i++) {
        double kt = k[i] * tanh(k[i] * 0.5), w = sqrt(9.81 * kt / (1.0 + 40.0 / rho * kt));
        printf("  loaded box mode %d: omega %.5f rad/s, theory %.5f, error %+.3f %% (bare %.5f)\n", i + 1, omega[i], w,
               100 * (omega[i] - w) / w, bare[i]);
        /* the bare surface's tolerances (above): the mass changes the weighting, not the mesh */
        assert_true(fabs(omega[i] - w) / w < (i == 0 ? 0.003 : 0.01));
        assert_true(omega[i] < bare[i]);
    }
    /* a massless load is the bare surface exactly */
    for (size_t i = 0; i < ns; i++) m[i] = 0.0;
    assert_int_equal(uk_surface_frequencies_loaded(f.surf, m, 4, omega, &n), UK_OK);
    for (int i = 0; i < 4; i++) assert_true(fabs(omega[i] - bare[i]) <= 1e-12 * bare[i]);
    /* a negative mass is refused */
    m[3] = -1.0;
    assert_int_equal(uk_surface_frequencies_loaded(f.surf, m, 4, omega, &n), UK_ERR_INPUT);
    free(m);
    teardown(&f);
}

/* Vertical excitation at twice the first frequency (Mathieu): with
 * eta'' + mu eta' + w^2 (1 + eps sin 2wt) eta = 0 the first tongue grows at
 * eps w / 4 against the damping's mu / 2, so it grows only for eps > 2 mu / w. */
static double parametric_growth(double ratio)
{
    const double mu = 0.1;
    char text[1024];
    double w1 = sqrt(9.81 * 3.682368 * tanh(3.682368 * 0.6));
    double eps = ratio * 2.0 * mu / w1;
    snprintf(text, sizeof text,
             "tank: {shape: cylinder, radius: 0.5, liquid_depth: 0.6, height: 1.0}\nmesh: {size: 0.1}\n"
             "liquid: {damping: %g}\nexcitation: {type: sine, axis: z, amplitude: %.9g, frequency: %.9g}\n"
             "time: {end: 30, step: 0.01}\n", mu, eps * 9.81, 2.0 * w1 / (2 * M_PI));
    fixture f;
    setup(&f, text);
    mode_shape m = {0.001, uk_theory_j1prime_root(1) / 0.5};
    uk_surface_set_elevation(f.surf, first_mode, &m);
    double early = 0.0, late = 0.0;
    for (int k = 0; k < 3000; k++) {
        assert_int_equal(uk_surface_step(f.surf, 0.01 * k, 0.01, f.ex), UK_OK);
        double e = fabs(uk_surface_elevation(f.surf)[f.probe]);
        if (k < 300) early = fmax(early, e);
        if (k >= 2700) late = fmax(late, e);
    }
    teardown(&f);
    return late / early;
}

static void test_parametric_threshold(void **state)
{
    (void)state;
    double below = parametric_growth(0.5), above = parametric_growth(2.0);
    printf("  parametric 2 w1: amplitude ratio over 27 s: %.3g at half the threshold, %.3g at twice it\n", below,
           above);
    /* below: net decay at rate mu/2 - eps w/4 = mu/4 -> e^(-0.025 * 27) = 0.51; above: growth e^(+0.05 * 27) = 3.9;
       allow a factor 1.5 either way for the numerical frequency's detuning */
    assert_true(below < 0.8);
    assert_true(above > 2.0);
}

/* Run 3000 steps at dt = ratio x the stability limit from a small first-mode
 * elevation; returns the largest |eta| seen (inf if it blew up). */
static double run_at_limit(double ratio)
{
    char text[1024];
    snprintf(text, sizeof text, cylinder, 0.1, 0.0, 0.01);
    fixture f;
    setup(&f, text);
    double dt_max;
    assert_int_equal(uk_surface_stable_dt(f.surf, &dt_max), UK_OK);
    mode_shape m = {0.001, uk_theory_j1prime_root(1) / 0.5};
    uk_surface_set_elevation(f.surf, first_mode, &m);
    double worst = 0.0, dt = ratio * dt_max;
    for (int k = 0; k < 3000 && isfinite(worst); k++) {
        if (uk_surface_step(f.surf, k * dt, dt, f.ex) != UK_OK) {
            worst = INFINITY;
            break;
        }
        const double *eta = uk_surface_elevation(f.surf);
        for (size_t i = 0; i < uk_surface_count(f.surf); i++) worst = fmax(worst, fabs(eta[i]));
    }
    printf("  dt = %.2f x limit (%.4g s): max |eta| %.3g m\n", ratio, dt_max, worst);
    teardown(&f);
    return worst;
}

static void test_dt_at_stability_limit(void **state)
{
    (void)state;
    /* stable at 0.98 of the limit: RK4 damps slightly, so |eta| stays within the
       initial 1 mm; at 1.1 of the limit the highest mode grows past 1 m */
    assert_true(run_at_limit(0.98) <= 1.0e-3 * 1.01);
    assert_true(!(run_at_limit(1.1) < 1.0));
}

static void test_shallow_tank(void **state)
{
    (void)state;
    /* depth / R = 0.1: the first mode is nearly a shallow-water wave */
    fixture f;
    setup(&f, "tank: {shape: cylinder, radius: 0.5, liquid_depth: 0.05, height: 0.2}\n"
              "mesh: {size: 0.025}\ntime: {end: 30, step: 0.02}\n");
    double w1;
    assert_int_equal(uk_theory_first_frequency(f.scene, &w1), UK_OK);
    double w = free_decay(&f, 0.02, 5, NULL, NULL, 0.0);
    printf("  shallow tank: omega %.5f rad/s, theory %.5f, error %+.3f %%\n", w, w1, 100 * (w - w1) / w1);
    /* elements half the depth: allow 1 % */
    assert_true(fabs(w - w1) / w1 < 0.01);
    teardown(&f);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_rest_stays_at_rest),
        cmocka_unit_test(test_free_decay_frequency),
        cmocka_unit_test(test_energy_100_periods),
        cmocka_unit_test(test_damping_decay),
        cmocka_unit_test(test_seed_validation_forced),
        cmocka_unit_test(test_box_frequency),
        cmocka_unit_test(test_surface_frequencies),
        cmocka_unit_test(test_surface_frequencies_loaded),
        cmocka_unit_test(test_parametric_threshold),
        cmocka_unit_test(test_dt_at_stability_limit),
        cmocka_unit_test(test_shallow_tank),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
