/* The nonlinear (MEL) free surface: rest, agreement with linear mode at small
 * amplitude, volume, and the hard cases of issue 4 in short forms (resonance
 * to 10 % of the depth, parametric (Mathieu) threshold, shallow tank, time
 * step at the RK4 limit).  Coarse meshes and short times: the whole program
 * runs in about a minute on 2 cores; the long forms are in bench/nonlinear/. */
#include "uk_test_support.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "uk_error.h"
#include "uk_excite.h"
#include "uk_bem.h"
#include "uk_mel.h"
#include "uk_mel_geom.h"
#include "uk_mesher.h"
#include "uk_roof.h"
#include "uk_roof_pack.h"
#include "uk_scene.h"
#include "uk_setup.h"
#include "uk_surface.h"
#include "uk_theory.h"

#include <time.h>

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

typedef struct {
    uk_scene *scene;
    uk_mesh *mesh;
    uk_mel *mel;
    uk_excite *ex;
} fixture;

static void setup_scaled(fixture *f, const char *text, const uk_mel_options *opt, double size_scale)
{
    memset(f, 0, sizeof *f);
    if (uk_scene_load_text(text, "mem.yaml", ".", &f->scene) != UK_OK) fail_msg("%s", uk_error_message());
    uk_mesher_report rep;
    if (uk_mesher_build(f->scene, NULL, size_scale, &f->mesh, &rep) != UK_OK) fail_msg("%s", uk_error_message());
    if (uk_setup_mel(f->scene, f->mesh, opt, &f->mel) != UK_OK) fail_msg("%s", uk_error_message());
    if (uk_excite_create(f->scene, &f->ex) != UK_OK) fail_msg("%s", uk_error_message());
}

static void setup(fixture *f, const char *text, const uk_mel_options *opt) { setup_scaled(f, text, opt, 1.0); }

static double g_t0;
static int timer_start(void **state)
{
    (void)state;
    g_t0 = now_s();
    return 0;
}
static int timer_stop(void **state)
{
    (void)state;
    printf("  (%.1f s wall)\n", now_s() - g_t0);
    return 0;
}

static void teardown(fixture *f)
{
    uk_excite_destroy(&f->ex);
    uk_mel_destroy(&f->mel);
    uk_mesh_destroy(&f->mesh);
    uk_scene_destroy(&f->scene);
}

typedef struct {
    double amp, k;
} mode_shape;

/* eta = A J1(k1 r)/J1(eps1) cos(theta): the first cylinder mode */
static double first_mode(double x, double y, void *ctx)
{
    mode_shape *m = ctx;
    double r = hypot(x, y);
    return r > 0 ? m->amp * j1(m->k * r) / j1(uk_theory_j1prime_root(1)) * x / r : 0.0;
}

/* Mesh-quality and volume bounds that define "stable" in these tests. */
static void assert_healthy(fixture *f, const char *what, double min_angle)
{
    uk_mel_diagnostics d;
    assert_int_equal(uk_mel_diagnostics_get(f->mel, &d), UK_OK);
    printf("  %s: min angle %.1f deg, min normal z %.4f, volume drift %.2e (uncorrected %.2e), max |eta| %.4f m\n",
           what, d.min_angle_deg, d.min_normal_z, (d.volume - d.volume0) / d.volume0, -d.volume_correction / d.volume0,
           d.max_abs_eta);
    /* no folded triangle, no sliver: the mesh is not tangling */
    assert_true(d.min_normal_z > 0.5);
    assert_true(d.min_angle_deg > min_angle);
    /* the bound on the liquid volume: 1e-6 relative */
    assert_true(fabs(d.volume - d.volume0) <= 1e-6 * d.volume0);
}

static const char *cyl =
    "tank: {shape: cylinder, radius: 0.5, liquid_depth: %g, height: 1.0}\n"
    "mesh: {size: %g}\n"
    "liquid: {damping: %g}\n"
    "excitation: {type: sine, axis: %s, amplitude: %g, frequency: %.9g}\n"
    "time: {end: 10, step: 0.02}\n";
static const char *cyl_free =
    "tank: {shape: cylinder, radius: 0.5, liquid_depth: %g, height: 1.0}\n"
    "mesh: {size: %g}\n"
    "liquid: {damping: %g}\n"
    "time: {end: 10, step: 0.02}\n";

static void test_rest_stays_at_rest(void **state)
{
    (void)state;
    char text[1024];
    snprintf(text, sizeof text, cyl_free, 0.6, 0.2, 0.0);
    fixture f;
    setup(&f, text, NULL);
    double worst = 0.0;
    for (int k = 0; k < 20; k++) {
        assert_int_equal(uk_mel_step(f.mel, 0.02 * k, 0.02, f.ex), UK_OK);
        const double *eta = uk_mel_elevation(f.mel);
        for (size_t i = 0; i < uk_mel_count(f.mel); i++) worst = fmax(worst, fabs(eta[i]));
    }
    /* the bound: |eta| <= 1e-12 m without excitation */
    assert_true(worst <= 1e-12);
    teardown(&f);
}

/* Seed validation case 0-3 s: the antisymmetric wall elevation agrees with
 * linear mode on the same mesh. */
static void test_seed_antisymmetric_matches_linear(void **state)
{
    (void)state;
    char text[1024];
    snprintf(text, sizeof text, cyl, 0.6, 0.15, 0.0, "x", 0.050522, 0.875);
    fixture f;
    setup(&f, text, NULL);
    uk_surface *lin = NULL;
    assert_int_equal(uk_setup_surface(f.scene, f.mesh, &lin), UK_OK);
    const double *xs = uk_surface_positions(lin);
    size_t ir = 0, il = 0;
    for (size_t i = 0; i < uk_surface_count(lin); i++) {
        if (hypot(xs[3 * i] - 0.5, xs[3 * i + 1]) < hypot(xs[3 * ir] - 0.5, xs[3 * ir + 1])) ir = i;
        if (hypot(xs[3 * i] + 0.5, xs[3 * i + 1]) < hypot(xs[3 * il] + 0.5, xs[3 * il + 1])) il = i;
    }
    assert_true(hypot(xs[3 * ir] - 0.5, xs[3 * ir + 1]) < 1e-9); /* wall nodes at theta = 0 and pi */
    const double dt = 0.025;
    double peak = 0.0, diff = 0.0, sym = 0.0, flux_rel = 0.0;
    for (int k = 0; k <= 120; k++) {
        const double *el = uk_surface_elevation(lin);
        double a_lin = 0.5 * (el[ir] - el[il]);
        double er = uk_mel_wall_elevation(f.mel, 0.0), ell = uk_mel_wall_elevation(f.mel, M_PI);
        peak = fmax(peak, fabs(a_lin));
        diff = fmax(diff, fabs(0.5 * (er - ell) - a_lin));
        sym = fmax(sym, fabs(0.5 * (er + ell)));
        if (k == 120) break;
        assert_int_equal(uk_surface_step(lin, k * dt, dt, f.ex), UK_OK);
        assert_int_equal(uk_mel_step(f.mel, k * dt, dt, f.ex), UK_OK);
        uk_mel_diagnostics d;
        uk_mel_diagnostics_get(f.mel, &d);
        if (d.flux_scale > 0) flux_rel = fmax(flux_rel, fabs(d.flux) / d.flux_scale);
    }
    printf("  seed 0-3 s: antisymmetric peak %.4e m, max difference to linear %.3e m (%.2f %% of peak), "
           "symmetric part up to %.2e m, |int q|/int |q| <= %.1e\n",
           peak, diff, 100 * diff / peak, sym, flux_rel);
    /* the target: <= 2 % of the antisymmetric peak */
    assert_true(diff <= 0.02 * peak);
    /* the symmetric (second-order) part is small at this amplitude: below 5 % of the peak */
    assert_true(sym < 0.05 * peak);
    /* BEM flux error (drives the uncorrected volume drift): well below 1e-2 of the flux scale */
    assert_true(flux_rel < 1e-2);
    assert_healthy(&f, "seed", 20.0);
    uk_surface_destroy(&lin);
    teardown(&f);
}

/* Resonance Omega = omega_1, undamped, until the wall wave height reaches
 * 10 % of the depth (0.06 m).  A larger drive (0.03 g) than the seed's gets
 * there in under 2 periods (the seed's 0.00515 g: bench/nonlinear). */
static void test_resonance_to_tenth_of_depth(void **state)
{
    (void)state;
    double w1 = sqrt(9.81 * 1.841184 / 0.5 * tanh(1.841184 / 0.5 * 0.6));
    char text[1024];
    snprintf(text, sizeof text, cyl, 0.6, 0.15, 0.0, "x", 0.03 * 9.81, w1 / (2 * M_PI));
    fixture f;
    setup(&f, text, NULL);
    const double dt = 0.02;
    double top = 0.0, t = 0.0;
    int k = 0;
    for (; k < 400 && top < 0.06; k++) {
        int st = uk_mel_step(f.mel, k * dt, dt, f.ex);
        if (st != UK_OK) fail_msg("resonance at t = %g s: %s", k * dt, uk_error_message());
        t = (k + 1) * dt;
        top = fmax(fabs(uk_mel_wall_elevation(f.mel, 0.0)), fabs(uk_mel_wall_elevation(f.mel, M_PI)));
        /* linear resonant envelope c1 R omega A t / (2 g) (+ transient) bounds the growth: no blow-up
         * means staying below twice it */
        double env = 0.83683 * 0.5 * w1 * 0.03 * t / 2.0 + 0.01;
        if (top > 2.0 * env) fail_msg("resonance blew up: |eta| = %g m at t = %g s (envelope %g m)", top, t, env);
    }
    printf("  resonance: wall wave height %.4f m (%.1f %% of depth) at t = %.2f s (%.1f periods)\n", top,
           100 * top / 0.6, t, t * w1 / (2 * M_PI));
    assert_true(top >= 0.06);
    assert_healthy(&f, "resonance", 15.0);
    teardown(&f);
}

/* Free decay of the first mode under vertical excitation a_z = A sin(2 omega_1 t):
 * returns the growth rate (1/s) of the wall-amplitude envelope. */
static double mathieu_rate(double eps, double mu, double *w1_out)
{
    double w1 = sqrt(9.81 * 1.841184 / 0.5 * tanh(1.841184 / 0.5 * 0.6));
    char text[1024];
    snprintf(text, sizeof text, cyl, 0.6, 0.25, mu, "z", eps * 9.81, 2 * w1 / (2 * M_PI));
    fixture f;
    setup(&f, text, NULL);
    mode_shape ms = {0.002, 1.841184 / 0.5};
    uk_mel_set_elevation(f.mel, first_mode, &ms);
    const int per = 30, periods = 4;
    const double T = 2 * M_PI / w1, dt = T / per;
    double amp[8] = {0};
    for (int k = 0; k < periods * per; k++) {
        if (uk_mel_step(f.mel, k * dt, dt, f.ex) != UK_OK) fail_msg("mathieu: %s", uk_error_message());
        double e = 0.5 * fabs(uk_mel_wall_elevation(f.mel, 0.0) - uk_mel_wall_elevation(f.mel, M_PI));
        int p = (k + 1) / per;
        if (p < 8) amp[p] = fmax(amp[p], e);
    }
    teardown(&f);
    *w1_out = w1;
    /* envelope from the first to the last complete period */
    return log(amp[periods - 1] / amp[0]) / ((periods - 1) * T);
}

/* Damped Mathieu equation eta'' + mu eta' + omega_1^2 (1 + eps sin 2 omega_1 t) eta = 0
 * (eps = A/g): at exact tuning the envelope grows at eps omega_1 / 4 - mu / 2,
 * so the threshold is eps_c = 2 mu / omega_1 (docs/accuracy-nonlinear.md). */
static void test_parametric_threshold(void **state)
{
    (void)state;
    const double mu = 0.6;
    double w1, above, below;
    above = mathieu_rate(0.4, mu, &w1);
    below = mathieu_rate(0.1, mu, &w1);
    double eps_c = 2 * mu / w1;
    double th_above = 0.4 * w1 / 4 - mu / 2, th_below = 0.1 * w1 / 4 - mu / 2;
    printf("  Mathieu: threshold eps_c = 2 mu/omega_1 = %.3f; eps 0.4: rate %+.3f 1/s (theory %+.3f), "
           "eps 0.1: rate %+.3f 1/s (theory %+.3f)\n", eps_c, above, th_above, below, th_below);
    /* grows above the threshold, decays below */
    assert_true(above > 0.0);
    assert_true(below < 0.0);
    /* rates within 0.1 1/s of the first-order theory: the envelope over 3 periods from
     * per-period maxima carries an O(eps) modulation and the eps^2 correction */
    assert_true(fabs(above - th_above) < 0.1);
    assert_true(fabs(below - th_below) < 0.1);
}

/* Shallow tank, depth/R = 0.1: free decay of the first mode for one period. */
static void test_shallow_tank(void **state)
{
    (void)state;
    char text[1024];
    snprintf(text, sizeof text, cyl_free, 0.05, 0.025, 0.0);
    fixture f;
    /* the scene requires mesh.size <= depth/2; the mesh is built 4 x coarser (0.1 m)
     * to keep the test short (one element over the 0.05 m wall height) */
    setup_scaled(&f, text, NULL, 4.0);
    const double k1 = 1.841184 / 0.5, w1 = sqrt(9.81 * k1 * tanh(k1 * 0.05)), T = 2 * M_PI / w1;
    mode_shape ms = {0.0025, k1}; /* 5 % of the depth */
    uk_mel_set_elevation(f.mel, first_mode, &ms);
    const int nper = 30;
    const double dt = T / nper;
    double e0 = uk_mel_wall_elevation(f.mel, 0.0), tcross = 0.0, prev = e0;
    for (int k = 0; k < nper; k++) {
        if (uk_mel_step(f.mel, k * dt, dt, f.ex) != UK_OK) fail_msg("shallow: %s", uk_error_message());
        double e = uk_mel_wall_elevation(f.mel, 0.0);
        if (prev > 0 && e <= 0 && tcross == 0.0) tcross = k * dt + dt * prev / (prev - e); /* first zero: T/4 */
        prev = e;
    }
    double e1 = uk_mel_wall_elevation(f.mel, 0.0);
    printf("  shallow (h/R = 0.1): quarter period %.4f s (linear theory %.4f s), wall elevation after one "
           "period %.5f m (start %.5f m)\n", tcross, T / 4, e1, e0);
    /* quarter period within 5 %: coarse mesh (h_s/L ~ 0.1) and amplitude/depth 0.05 (nonlinear shift ~1 %) */
    assert_true(fabs(tcross - T / 4) < 0.05 * T / 4);
    /* back near the start after one period, within 15 % (undamped; frequency error and nonlinearity) */
    assert_true(fabs(e1 - e0) < 0.15 * e0);
    assert_healthy(&f, "shallow", 15.0);
    teardown(&f);
}

/* The RK4 limit dt_max = 2 sqrt(2)/omega_max: stable just below it, unstable above. */
static double run_at(double factor, double *dt_max, int *failed)
{
    char text[1024];
    snprintf(text, sizeof text, cyl_free, 0.6, 0.2, 0.0);
    fixture f;
    uk_mel_options opt;
    uk_mel_options_default(&opt);
    opt.smoothing_interval = 0; /* the bare scheme */
    setup(&f, text, &opt);
    mode_shape ms = {0.002, 1.841184 / 0.5};
    uk_mel_set_elevation(f.mel, first_mode, &ms);
    assert_int_equal(uk_mel_stable_dt(f.mel, 0.0, dt_max), UK_OK);
    const double dt = factor * *dt_max;
    double worst = 0.0;
    *failed = 0;
    for (int k = 0; k < 60; k++) {
        if (uk_mel_step(f.mel, k * dt, dt, f.ex) != UK_OK) {
            *failed = 1;
            worst = INFINITY;
            break;
        }
        const double *eta = uk_mel_elevation(f.mel);
        for (size_t i = 0; i < uk_mel_count(f.mel); i++) worst = fmax(worst, fabs(eta[i]));
        if (worst > 0.02) break; /* 10 x the start: grown */
    }
    teardown(&f);
    return worst;
}

static void test_dt_at_stability_limit(void **state)
{
    (void)state;
    double dtm, dtm2;
    int f1, f2;
    double below = run_at(0.9, &dtm, &f1);
    double above = run_at(1.3, &dtm2, &f2);
    printf("  RK4 limit %.4f s: 60 steps at 0.9 x: max |eta| %.4g m; at 1.3 x: %.4g m%s\n", dtm, below, above,
           f2 ? " (stopped: non-finite or tangled)" : "");
    /* stable: the 2 mm mode stays below 1.5 x its start (no growth) */
    assert_false(f1);
    assert_true(below < 1.5 * 0.002);
    /* above the limit the highest mode grows: beyond 10 x the start, or the step fails */
    assert_true(f2 || above > 0.02);
}

/* The surface fits on a strip one element across (the seed roof's 1 cm rim
 * gap meshed at gap_size 0.01 m: every node has only the gap's two rows in
 * its stencil).  Linear data: the tangential gradient exact.  Noise: the
 * gradient's gain |grad| h / eps stays O(1) (measured 1.41); the full
 * quadratic fit, which such a stencil determines only through the rows'
 * curvature, amplified it 69-fold and fed the sawtooth that blew the gap up
 * in 0.37 s (docs/coupling.md section 7). */
static void test_strip_fit_noise(void **state)
{
    (void)state;
    static const char *text =
        "tank: {shape: cylinder, radius: 0.5, liquid_depth: 0.5, height: 1.0}\n"
        "mesh: {size: 0.1, gap_size: 0.01}\n"
        "free_surface: nonlinear\n"
        "time: {end: 1.0, step: 0.01}\n"
        "roof: {type: plate, particle_radius: 0.02, density: 950.0, layers: 3, rim_gap: 0.01,\n"
        "       material: {young: 5.0e7, poisson: 0.3}}\n";
    uk_scene *scene = NULL;
    uk_roof *roof = NULL;
    uk_mesh *mesh = NULL;
    uk_bem_nodes *bn = NULL;
    uk_mesher_report rep;
    if (uk_scene_load_text(text, "mem.yaml", ".", &scene) != UK_OK) fail_msg("%s", uk_error_message());
    if (uk_roof_pack(scene, &roof) != UK_OK) fail_msg("%s", uk_error_message());
    if (uk_mesher_build(scene, roof, 1.0, &mesh, &rep) != UK_OK) fail_msg("%s", uk_error_message());
    uk_bc bc[UK_TAG_COUNT] = {UK_BC_NEUMANN};
    bc[UK_TAG_SURFACE] = UK_BC_DIRICHLET;
    if (uk_bem_nodes_create(mesh, bc, NULL, &bn) != UK_OK) fail_msg("%s", uk_error_message());
    uk_mel_geom g;
    memset(&g, 0, sizeof g);
    uk_liquid_params lp;
    uk_setup_liquid_params(scene, &lp);
    if (uk_mel_geom_init(&g, &lp, mesh, bn, 1) != UK_OK) fail_msg("%s", uk_error_message());
    const size_t ns = g.ns;
    double *pos = malloc(3 * ns * sizeof *pos), *f = malloc(ns * sizeof *f);
    assert_non_null(pos);
    assert_non_null(f);
    for (size_t j = 0; j < ns; j++) memcpy(&pos[3 * j], &mesh->nodes[3 * (size_t)g.smesh[j]], 3 * sizeof(double));
    const double a[3] = {0.3, -0.7, 0.2}, eps = 1e-6;
    double lin_err = 0.0, gain = 0.0;
    unsigned seed = 12345u;
    for (size_t j = 0; j < ns; j++) f[j] = a[0] * pos[3 * j] + a[1] * pos[3 * j + 1] + a[2] * pos[3 * j + 2];
    for (size_t j = 0; j < ns; j++) {
        const double *n = &bn->normal[3 * (size_t)g.surf[j]];
        double gr[2], s[3], t[3];
        if (uk_mel_geom_fit_node(&g, j, pos, n, f, 0, gr, s, t) != UK_OK) fail_msg("%s", uk_error_message());
        double es = a[0] * s[0] + a[1] * s[1] + a[2] * s[2], et = a[0] * t[0] + a[1] * t[1] + a[2] * t[2];
        lin_err = fmax(lin_err, hypot(gr[0] - es, gr[1] - et));
    }
    for (size_t j = 0; j < ns; j++) {
        seed = seed * 1103515245u + 12345u;
        f[j] = eps * (((seed >> 8) & 0xffff) / 32767.5 - 1.0);
    }
    for (size_t j = 0; j < ns; j++) {
        const double *n = &bn->normal[3 * (size_t)g.surf[j]];
        double gr[2], s[3], t[3];
        if (uk_mel_geom_fit_node(&g, j, pos, n, f, 0, gr, s, t) != UK_OK) fail_msg("%s", uk_error_message());
        gain = fmax(gain, hypot(gr[0], gr[1]) * g.h[j] / eps);
    }
    printf("rim-gap strip (%zu surface nodes, %zu triangles): linear data, gradient error %.2e; "
           "noise gain %.2f\n", ns, mesh->n_tris, lin_err, gain);
    assert_true(lin_err < 1e-9);
    assert_true(gain < 5.0);
    free(pos);
    free(f);
    uk_mel_geom_free(&g);
    uk_bem_nodes_destroy(&bn);
    uk_mesh_destroy(&mesh);
    uk_roof_destroy(&roof);
    uk_scene_destroy(&scene);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup_teardown(test_rest_stays_at_rest, timer_start, timer_stop),
        cmocka_unit_test_setup_teardown(test_seed_antisymmetric_matches_linear, timer_start, timer_stop),
        cmocka_unit_test_setup_teardown(test_resonance_to_tenth_of_depth, timer_start, timer_stop),
        cmocka_unit_test_setup_teardown(test_parametric_threshold, timer_start, timer_stop),
        cmocka_unit_test_setup_teardown(test_shallow_tank, timer_start, timer_stop),
        cmocka_unit_test_setup_teardown(test_dt_at_stability_limit, timer_start, timer_stop),
        cmocka_unit_test_setup_teardown(test_strip_fit_noise, timer_start, timer_stop),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
