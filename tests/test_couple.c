/* The coupled liquid-roof step (uk_couple), short forms of the issue-6
 * targets (fuller forms: bench/couple, docs/coupling-results.md):
 *  - rest: an unexcited roof scene stays at rest (<= 1e-9 m);
 *  - a very flexible roof covering a box tank (volume constraint) oscillates
 *    at the mass-loaded surface frequency of docs/coupling.md within 1 %;
 *  - a very light, very flexible roof reproduces the free-surface frequency;
 *  - light roofs against the limp-roof theory (issue 13, docs/coupling.md
 *    section 9): cylinder full cover 0.5 to 60 kg/m^2 and a box whose lattice
 *    falls short of the wall within 0.5 %; a 1 cm rim gap with a stiff seal
 *    within 1 % of the partial-cover eigenvalue; a 0.39 kg/m^2 roof in that
 *    gap without a seal stays bounded at the default step;
 *  - implicit coupling stays bounded near the first coupled mode for a heavy
 *    (seed-like) roof, a light roof and stiff springs at their step limit;
 *    explicit coupling diverges for the light roof;
 *  - multi-rate against one small step for both;
 *  - errors;
 *  - nonlinear surface mode (nodes following the roof): rest (<= 1e-9 m),
 *    small amplitude against the linear mode (3 % of the peak heave),
 *    volume (1e-6), the light single deck bounded or stopped with the clear
 *    near-singular-BEM error (never a silent divergence), full cover refused. */
#include "uk_test_support.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "uk_couple.h"
#include "uk_setup.h"
#include "uk_error.h"
#include "uk_excite.h"
#include "uk_mesher.h"
#include "uk_roof.h"
#include "uk_roof_pack.h"
#include "uk_scene.h"
#include "uk_verify_roof.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

typedef struct {
    uk_scene *scene;
    uk_roof *roof;
    uk_mesh *mesh;
    uk_couple *c;
    uk_excite *ex;
    double *x0;
} fixture;

static void setup_opt(fixture *f, const char *text, const uk_couple_options *opt)
{
    memset(f, 0, sizeof *f);
    if (uk_scene_load_text(text, "mem.yaml", ".", &f->scene) != UK_OK) fail_msg("%s", uk_error_message());
    if (uk_roof_pack(f->scene, &f->roof) != UK_OK) fail_msg("%s", uk_error_message());
    uk_mesher_report rep;
    if (uk_mesher_build(f->scene, f->roof, 1.0, &f->mesh, &rep) != UK_OK) fail_msg("%s", uk_error_message());
    if (uk_setup_couple(f->scene, f->mesh, f->roof, opt, &f->c) != UK_OK) fail_msg("%s", uk_error_message());
    if (uk_excite_create(f->scene, &f->ex) != UK_OK) fail_msg("%s", uk_error_message());
    const size_t np = uk_couple_roof_count(f->c);
    f->x0 = malloc(3 * np * sizeof *f->x0);
    memcpy(f->x0, uk_couple_roof_positions(f->c), 3 * np * sizeof *f->x0);
}

static void setup(fixture *f, const char *text) { setup_opt(f, text, NULL); }

static void teardown(fixture *f)
{
    uk_couple_destroy(&f->c);
    assert_null(f->c);
    uk_couple_destroy(&f->c); /* NULL is fine */
    uk_excite_destroy(&f->ex);
    uk_mesh_destroy(&f->mesh);
    uk_roof_destroy(&f->roof);
    uk_scene_destroy(&f->scene);
    free(f->x0);
}

/* Particle nearest (x, y) in the bottom layer. */
static size_t particle_at(const fixture *f, double x, double y)
{
    size_t best = 0;
    double bd = INFINITY;
    for (size_t i = 0; i < f->roof->n; i++) {
        if (f->roof->layer[i] != 0) continue;
        const double d = hypot(f->roof->positions[3 * i] - x, f->roof->positions[3 * i + 1] - y);
        if (d < bd) {
            bd = d;
            best = i;
        }
    }
    return best;
}

static double max_motion(const fixture *f)
{
    const double *x = uk_couple_roof_positions(f->c);
    double m = 0.0;
    for (size_t i = 0; i < 3 * uk_couple_roof_count(f->c); i++) m = fmax(m, fabs(x[i] - f->x0[i]));
    return m;
}

static double max_eta(const fixture *f)
{
    const double *e = uk_couple_surface_elevation(f->c);
    double m = 0.0;
    for (size_t i = 0; i < uk_couple_surface_count(f->c); i++) m = fmax(m, fabs(e[i]));
    return m;
}

/* A small plate roof in a 1 m cylinder (the seed's tank, coarse), on the
 * EDEM (these cases test its coupling; the linear roof has its own in
 * tests/test_roof_modal.c). */
static const char *small_plate =
    "tank: {shape: cylinder, radius: 0.5, liquid_depth: 0.5, height: 1.0}\n"
    "mesh: {size: 0.15}\n"
    "excitation: {type: sine, axis: x, amplitude: %g, frequency: %g}\n"
    "coupling: %s\n"
    "time: {end: 1.0, step: 0.01}\n"
    "roof: {type: plate, particle_radius: 0.04, density: %g, layers: %d, rim_gap: 0.03,\n"
    "       material: {young: %g, poisson: 0.3}, model: edem}\n";

static char *fmt_plate(double amp, double freq, const char *coupling, double density, int layers, double young)
{
    static char buf[4][1024];
    static int k = 0;
    k = (k + 1) % 4;
    snprintf(buf[k], sizeof buf[k], small_plate, amp, freq, coupling, density, layers, young);
    return buf[k];
}

/* ---- equilibrium start ---- */

static void test_rest(void **state)
{
    (void)state;
    fixture f;
    setup(&f, fmt_plate(0.0, 1.0, "implicit", 900.0, 2, 1e7));
    const uk_couple_counters *k = uk_couple_counters_get(f.c);
    /* the pre-compressed columns are balanced to round-off (weight of a particle ~ 2.4 N) */
    assert_true(k->max_residual < 1e-9);
    for (int s = 0; s < 50; s++)
        if (uk_couple_step(f.c, s * 0.01, 0.01, f.ex) != UK_OK) fail_msg("%s", uk_error_message());
    /* issue 6: surface and particle motion <= 1e-9 m over the run */
    assert_true(max_motion(&f) <= 1e-9);
    assert_true(max_eta(&f) <= 1e-9);
    uk_surface_fields fl;
    assert_int_equal(uk_couple_fields_at(f.c, 0.5, f.ex, &fl), UK_OK);
    /* gauge pressure under the roof = rho g draft (to 1e-6 relative: round-off of the BEM responses) */
    const double p_roof = f.scene->liquid.density * f.scene->gravity * f.roof->draft;
    int seen = 0;
    for (size_t i = 0; i < f.mesh->n_nodes; i++)
        if (fabs(f.mesh->nodes[3 * i + 2] + f.roof->draft) < 1e-9 && hypot(f.mesh->nodes[3 * i], f.mesh->nodes[3 * i + 1]) < 0.3) {
            assert_true(fabs(fl.pressure[i] - p_roof) < 1e-6 * p_roof);
            seen++;
        }
    assert_true(seen > 0);
    teardown(&f);
}

/* ---- box tank, full cover: the analytic limit (docs/coupling.md) ---- */

/* L = 1.04 m = 13 particles of r = 0.04 m along x, W = 0.24 m = 3 across. */
static const char *box_cover =
    "tank: {shape: box, length: 1.04, width: 0.24, liquid_depth: 0.5, height: 1.0}\n"
    "mesh: {size: 0.08}\n"
    "coupling: %s\n"
    "time: {end: 1.0, step: 0.01}\n"
    "roof: {type: plate, particle_radius: 0.04, density: %g, layers: 1, rim_gap: 0.0,\n"
    "       material: {young: %g, poisson: 0.3}}\n";


/* ---- light roofs against the limp-roof theory (docs/coupling.md, section 9) ---- */

/* The case's first frequency in free vibration (uk_verify_roof) within tol
 * of the theory in theory_hz (NULL: the limp-roof theory). */
static uk_verify_roof_result check_limp(const uk_verify_roof_case *c, double t_end, double tol, const char *what,
                                        double (*theory_hz)(const uk_verify_roof_result *))
{
    uk_verify_roof_result r;
    if (uk_verify_roof_free(c, t_end, &r) != UK_OK || r.status != UK_OK) fail_msg("%s: %s", what, uk_error_message());
    const double th = theory_hz ? theory_hz(&r) : r.f_theory;
    printf("%s: m_s %.3g kg/m^2 (%.2g of the added mass), f1 %.5f Hz, theory %.5f Hz, error %+.3f %% (tolerance %.1f %%)\n",
           what, r.ms, r.ratio, r.f, th, 100.0 * (r.f / th - 1.0), 100.0 * tol);
    assert_true(r.f > 0.0 && fabs(r.f / th - 1.0) < tol);
    return r;
}

/* The box of the first coupled tests: L = 1.04 m = 13 particles of r =
 * 0.04 m along x, W = 0.24 m = 3 across, a very flexible one-layer roof. */
static uk_verify_roof_case box_case(double ms)
{
    return (uk_verify_roof_case){.box = 1, .length = 1.04, .width = 0.24, .ms = ms, .r = 0.04, .young = 1e3,
                                 .mesh_size = 0.08};
}

/* omega^2 = (g k + D k^5 / rho) tanh(k h) / (1 + m_s k tanh(k h) / rho), h the
 * depth under the roof (liquid depth - draft: the mesh cuts the roof in), D of
 * the solid layer (E = 1e3 Pa, t = 2 r); Hz. */
static double box_loaded_hz(const uk_verify_roof_result *r)
{
    const double g = 9.81, rho = 1000.0, k = M_PI / 1.04, th = tanh(k * (0.5 - r->draft));
    const double t = 0.08, D = 1e3 * t * t * t / (12.0 * (1.0 - 0.09));
    return sqrt((g * k + D * pow(k, 5) / rho) * th / (1.0 + r->ms * k * th / rho)) / (2.0 * M_PI);
}

static double box_free_hz(const uk_verify_roof_result *r)
{
    const double k = M_PI / 1.04;
    return sqrt(9.81 * k * tanh(k * (0.5 - r->draft))) / (2.0 * M_PI);
}

static void test_full_cover_frequency(void **state)
{
    (void)state;
    /* m_s = 60 kg/m^2: 17 % of the mode's added mass rho / (k tanh kh) = 365 kg/m^2;
     * issue 6: within 1 % of the analytic limit, which the roof lowers by ~7 % */
    const uk_verify_roof_case c = box_case(60.0);
    const uk_verify_roof_result r = check_limp(&c, 5.0, 0.01, "box full cover, 60 kg/m^2", box_loaded_hz);
    assert_true(r.f < 0.95 * box_free_hz(&r));
}

static void test_light_roof_is_free_surface(void **state)
{
    (void)state;
    /* 0.5 kg/m^2 lowers it by 0.07 %; 1 % covers the mesh */
    const uk_verify_roof_case c = box_case(0.5);
    check_limp(&c, 5.0, 0.01, "box full cover, 0.5 kg/m^2 against the free surface", box_free_hz);
}

/* ---- stability near the first coupled mode ---- */

/* Excite at 0.9 of the mass-loaded first frequency for t_end; return the
 * largest particle motion (or -1 on failure). */
static double forced_peak(fixture *f, double dt, double t_end, int *status)
{
    const size_t n = (size_t)llround(t_end / dt);
    double peak = 0.0;
    for (size_t s = 0; s < n; s++) {
        *status = uk_couple_step(f->c, s * dt, dt, f->ex);
        if (*status != UK_OK) return -1.0;
        peak = fmax(peak, max_motion(f));
    }
    return peak;
}

/* first-mode frequency of the cylinder with a mass-loaded surface, Hz */
static double cyl_loaded_hz(double ms)
{
    const double k = 1.841184 / 0.5, th = tanh(k * 0.5);
    return sqrt(9.81 * k * th / (1.0 + ms * k * th / 1000.0)) / (2.0 * M_PI);
}

/* Steady amplitude bound of the wall elevation, m: first mode, detuned by r. */
static double forced_bound(double amp, double ratio) { return 0.837 * 0.5 * amp / 9.81 / fabs(1.0 - ratio * ratio); }

static void test_stability_heavy(void **state)
{
    (void)state;
    /* seed-like: 2 layers of 950 kg/m^3, ~66 kg/m^2 */
    const double ms = 950.0 * 2 * (4.0 / 3.0 * M_PI * 0.04 * 0.04 * 0.04) / (0.08 * 0.08);
    const double f1 = cyl_loaded_hz(ms), amp = 0.05;
    fixture f;
    setup(&f, fmt_plate(amp, 0.9 * f1, "implicit", 950.0, 2, 1e7));
    int st;
    const double peak = forced_peak(&f, 0.01, 4.0, &st);
    if (st != UK_OK) fail_msg("%s", uk_error_message());
    printf("heavy roof: peak motion %.3e m (bound %.3e)\n", peak, forced_bound(amp, 0.9));
    /* bounded: below 5x the steady first-mode amplitude (beating doubles it, the
     * rim particles move more than the wall elevation); a growing scheme leaves it far behind */
    assert_true(peak > 0.0 && peak < 5.0 * forced_bound(amp, 0.9));
    teardown(&f);
}

static void test_light_implicit_vs_explicit(void **state)
{
    (void)state;
    /* one layer of 120 kg/m^3: 3.2 kg/m^2, about 1 % of rho / (k tanh kh) = 285 kg/m^2 */
    const double ms = 120.0 * (4.0 / 3.0 * M_PI * 0.04 * 0.04 * 0.04) / (0.08 * 0.08);
    const double f1 = cyl_loaded_hz(ms), amp = 0.05;
    fixture f;
    setup(&f, fmt_plate(amp, 0.9 * f1, "implicit", 120.0, 1, 1e6));
    const double ratio = uk_couple_added_mass_ratio(f.c);
    int st;
    const double peak = forced_peak(&f, 0.01, 4.0, &st);
    if (st != UK_OK) fail_msg("%s", uk_error_message());
    printf("light roof: added-mass ratio %.1f, implicit peak motion %.3e m\n", ratio, peak);
    assert_true(ratio > 20.0); /* the explicit scheme's amplification: far above 1 */
    assert_true(peak > 0.0 && peak < 5.0 * forced_bound(amp, 0.9));
    teardown(&f);

    setup(&f, fmt_plate(amp, 0.9 * f1, "explicit", 120.0, 1, 1e6));
    const double pe = forced_peak(&f, 0.01, 1.0, &st);
    printf("light roof, explicit: status %d, peak %.3e m\n", st, pe);
    /* diverges: non-finite state (UK_ERR_NUMERIC) or motion far beyond the physical bound */
    assert_true(st == UK_ERR_NUMERIC || pe > 100.0 * forced_bound(amp, 0.9));
    uk_error_clear();
    teardown(&f);
}

static void test_stiff_springs_at_limit(void **state)
{
    (void)state;
    const double ms = 950.0 * (4.0 / 3.0 * M_PI * 0.04 * 0.04 * 0.04) / (0.08 * 0.08);
    const double f1 = cyl_loaded_hz(ms), amp = 0.05;
    fixture probe;
    setup(&probe, fmt_plate(amp, 0.9 * f1, "implicit", 950.0, 1, 2.06e11));
    const double dt_crit = uk_couple_counters_get(probe.c)->dt_crit;
    teardown(&probe);
    uk_couple_options opt;
    uk_setup_couple_options(NULL, &opt);
    opt.roof_dt = 0.99 * dt_crit; /* at the limit */
    fixture f;
    setup_opt(&f, fmt_plate(amp, 0.9 * f1, "implicit", 950.0, 1, 2.06e11), &opt);
    int st;
    const double peak = forced_peak(&f, 0.01, 0.3, &st);
    if (st != UK_OK) fail_msg("%s", uk_error_message());
    printf("steel springs: dt_crit %.3e s, roof dt %.3e s, peak motion %.3e m\n", dt_crit,
           uk_couple_counters_get(f.c)->roof_dt, peak);
    assert_true(uk_couple_counters_get(f.c)->roof_dt <= dt_crit);
    assert_true(peak > 0.0 && peak < 5.0 * forced_bound(amp, 0.9));
    teardown(&f);
}

/* ---- multi-rate against one small step ---- */

static void test_multirate(void **state)
{
    (void)state;
    const double amp = 0.05, freq = 0.875;
    fixture a, b;
    setup(&a, fmt_plate(amp, freq, "implicit", 950.0, 2, 1e7));
    setup(&b, fmt_plate(amp, freq, "implicit", 950.0, 2, 1e7));
    const double h = uk_couple_counters_get(b.c)->roof_dt;
    const size_t pe = particle_at(&a, 0.45, 0.0);
    const double t_end = 0.5;
    const double *xa = uk_couple_roof_positions(a.c), *xb = uk_couple_roof_positions(b.c);
    double peak = 0.0, err = 0.0;
    const size_t n = (size_t)llround(t_end / 0.01), sub = (size_t)llround(0.01 / h);
    const double hb = 0.01 / (double)sub;
    for (size_t s = 0; s < n; s++) {
        if (uk_couple_step(a.c, s * 0.01, 0.01, a.ex) != UK_OK) fail_msg("%s", uk_error_message());
        for (size_t k = 0; k < sub; k++)
            if (uk_couple_step(b.c, s * 0.01 + k * hb, hb, b.ex) != UK_OK) fail_msg("%s", uk_error_message());
        const double za = xa[3 * pe + 2] - a.x0[3 * pe + 2], zb = xb[3 * pe + 2] - b.x0[3 * pe + 2];
        peak = fmax(peak, fabs(zb));
        err = fmax(err, fabs(za - zb));
    }
    printf("multi-rate: %zu roof steps per liquid step; right-end heave peak %.4e m, difference %.3e (%.3f %%)\n", sub,
           peak, err, 100.0 * err / peak);
    /* issue 6: within 1 % of the peak */
    assert_true(err < 0.01 * peak);
    teardown(&a);
    teardown(&b);
}

/* ---- fields, accessors, errors ---- */

static void test_fields_and_accessors(void **state)
{
    (void)state;
    fixture f;
    setup(&f, fmt_plate(0.05, 0.875, "implicit", 950.0, 2, 1e7));
    for (int s = 0; s < 20; s++) assert_int_equal(uk_couple_step(f.c, s * 0.01, 0.01, f.ex), UK_OK);
    uk_surface_fields fl;
    assert_int_equal(uk_couple_fields_at(f.c, 0.2, f.ex, &fl), UK_OK);
    /* the liquid volume is conserved by the linear kinematics (to 1e-6 of the roof's displaced volume) */
    uk_mesh_stats ms;
    assert_int_equal(uk_mesh_stats_compute(f.mesh, &ms), UK_OK);
    assert_true(fabs(fl.volume - ms.volume) < 1e-3 * f.roof->draft * f.roof->footprint_area);
    for (size_t i = 0; i < f.mesh->n_nodes; i++) assert_true(isfinite(fl.pressure[i]) && isfinite(fl.phi[i]));
    const size_t nb = uk_couple_bond_count(f.c);
    assert_true(nb > 0);
    double *bf = calloc(nb, sizeof *bf);
    assert_int_equal(uk_couple_bond_forces(f.c, bf), UK_OK);
    /* vertical bonds carry the weight of the particle above: compression (< 0) */
    int compressed = 0;
    for (size_t i = 0; i < nb; i++) compressed += bf[i] < -1.0;
    assert_true(compressed > 0);
    free(bf);
    const double *F = uk_couple_roof_forces(f.c);
    for (size_t i = 0; i < 3 * uk_couple_roof_count(f.c); i++) assert_true(isfinite(F[i]));
    const uk_couple_counters *k = uk_couple_counters_get(f.c);
    assert_int_equal(k->liquid_steps, 20);
    assert_true(k->roof_steps >= 20);
    assert_true(uk_couple_roof_node_count(f.c) > 0);
    teardown(&f);
}

static void test_errors(void **state)
{
    (void)state;
    uk_scene *sc = NULL;
    uk_roof *roof = NULL;
    uk_mesh *mesh = NULL, *bare = NULL;
    uk_couple *c = NULL;
    assert_int_equal(uk_scene_load_text(fmt_plate(0.0, 1.0, "implicit", 900.0, 2, 1e7), "mem.yaml", ".", &sc), UK_OK);
    assert_int_equal(uk_roof_pack(sc, &roof), UK_OK);
    uk_mesher_report rep;
    assert_int_equal(uk_mesher_build(sc, NULL, 1.0, &bare, &rep), UK_OK);
    /* a mesh without the roof cut */
    assert_int_equal(uk_setup_couple(sc, bare, roof, NULL, &c), UK_ERR_INPUT);
    assert_non_null(strstr(uk_error_message(), "roof"));
    assert_null(c);
    assert_int_equal(uk_mesher_build(sc, roof, 1.0, &mesh, &rep), UK_OK);
    /* roof step above the limit */
    uk_couple_options opt;
    uk_setup_couple_options(sc, &opt);
    opt.roof_dt = 1.0;
    assert_int_equal(uk_setup_couple(sc, mesh, roof, &opt, &c), UK_ERR_INPUT);
    assert_non_null(strstr(uk_error_message(), "stability limit"));
    assert_int_equal(uk_setup_couple(sc, mesh, NULL, NULL, &c), UK_ERR_INPUT);
    uk_error_clear();
    uk_mesh_destroy(&mesh);
    uk_mesh_destroy(&bare);
    uk_roof_destroy(&roof);
    uk_scene_destroy(&sc);
}

/* ---- nonlinear surface mode (nodes following the roof) ---- */

static const char *nl_key = "free_surface: nonlinear\n";

static char *nl_text(const char *text)
{
    static char buf[2][1200];
    static int k = 0;
    k = (k + 1) % 2;
    snprintf(buf[k], sizeof buf[k], "%s%s", nl_key, text);
    return buf[k];
}

/* Largest displacement of a rim-gap surface node from its still position, m. */
static double max_surface_motion(const fixture *f, const double *x_still)
{
    uk_surface_fields fl;
    if (uk_couple_fields_at(f->c, 0.0, f->ex, &fl) != UK_OK) fail_msg("%s", uk_error_message());
    double m = 0.0;
    for (size_t i = 0; i < 3 * f->mesh->n_nodes; i++) m = fmax(m, fabs(fl.nodes[i] - x_still[i]));
    return m;
}

static void test_nl_rest(void **state)
{
    (void)state;
    fixture f;
    setup(&f, nl_text(fmt_plate(0.0, 1.0, "implicit", 900.0, 2, 1e7)));
    for (int s = 0; s < 50; s++)
        if (uk_couple_step(f.c, s * 0.01, 0.01, f.ex) != UK_OK) fail_msg("%s", uk_error_message());
    const double mp = max_motion(&f), ms = max_surface_motion(&f, f.mesh->nodes);
    printf("nonlinear rest: 0.5 s, particle motion %.2e m, mesh-node motion %.2e m, max |eta| %.2e m\n", mp, ms,
           max_eta(&f));
    /* issue 6: surface and particle motion <= 1e-9 m */
    assert_true(mp <= 1e-9);
    assert_true(ms <= 1e-9);
    assert_true(max_eta(&f) <= 1e-9);
    const uk_couple_counters *k = uk_couple_counters_get(f.c);
    assert_true(k->factorizations >= 50); /* re-assembled every liquid step */
    teardown(&f);
}

/* Small amplitude: the nonlinear run against the linear run on the same mesh,
 * right-end particle heave over 1 s; the liquid volume of the nonlinear run. */
static void test_nl_matches_linear(void **state)
{
    (void)state;
    const double amp = 0.05, freq = 0.875;
    fixture a, b;
    setup(&a, fmt_plate(amp, freq, "implicit", 950.0, 2, 1e7));
    setup(&b, nl_text(fmt_plate(amp, freq, "implicit", 950.0, 2, 1e7)));
    const size_t pe = particle_at(&a, 0.45, 0.0);
    const double *xa = uk_couple_roof_positions(a.c), *xb = uk_couple_roof_positions(b.c);
    uk_surface_fields fl;
    assert_int_equal(uk_couple_fields_at(b.c, 0.0, b.ex, &fl), UK_OK);
    const double v0 = fl.volume;
    double peak = 0.0, err = 0.0, dv = 0.0, eta_a = 0.0, eta_b = 0.0;
    for (size_t s = 0; s < 100; s++) {
        if (uk_couple_step(a.c, s * 0.01, 0.01, a.ex) != UK_OK) fail_msg("%s", uk_error_message());
        if (uk_couple_step(b.c, s * 0.01, 0.01, b.ex) != UK_OK) fail_msg("%s", uk_error_message());
        const double za = xa[3 * pe + 2] - a.x0[3 * pe + 2], zb = xb[3 * pe + 2] - b.x0[3 * pe + 2];
        peak = fmax(peak, fabs(za));
        err = fmax(err, fabs(za - zb));
        eta_a = fmax(eta_a, max_eta(&a));
        eta_b = fmax(eta_b, max_eta(&b));
        if (s % 10 == 9) {
            assert_int_equal(uk_couple_fields_at(b.c, (s + 1) * 0.01, b.ex, &fl), UK_OK);
            dv = fmax(dv, fabs(fl.volume - v0) / v0);
        }
    }
    const uk_couple_counters *k = uk_couple_counters_get(b.c);
    printf("nonlinear vs linear, 1 s: right-end heave peak %.4e m, difference %.3e m (%.2f %%); max |eta| %.4e / %.4e m; "
           "volume drift %.1e (corrections applied %.2e m^3 = %.1e of the volume)\n",
           peak, err, 100.0 * err / peak, eta_a, eta_b, dv, k->volume_correction, fabs(k->volume_correction) / v0);
    /* issue 6: small amplitude, nonlinear = linear to 3 % of the peak heave */
    assert_true(err < 0.03 * peak);
    /* liquid volume conserved to 1e-6 (with the volume correction of the rim gap) */
    assert_true(dv <= 1e-6);
    teardown(&a);
    teardown(&b);
}

/* The light single-deck roof (scenes/light-single-deck.yaml, coarser mesh) in
 * nonlinear mode near its first coupled mode, 1 s: it runs to the end, and at
 * this small amplitude its peak particle motion is within 5 % of the linear
 * mode's on the same mesh.  (Before the BEM kept the fits that are singular
 * on the still mesh off on the moved one -- the roof edge is one element
 * high -- this run stopped at 0.02 s with a near-singular matrix;
 * docs/coupling.md section 7.) */
static void test_nl_light_deck(void **state)
{
    (void)state;
    static const char *light =
        "free_surface: %s\n"
        "tank: {shape: cylinder, radius: 0.5, liquid_depth: 0.5, height: 1.0}\n"
        "mesh: {size: 0.15}\n"
        "excitation: {type: sine, axis: x, amplitude: 0.050522, frequency: 0.93}\n"
        "time: {end: 1.0, step: 0.01}\n"
        "roof: {type: single-deck, particle_radius: 0.025, density: 250.0, layers: 2, pontoon_width: 0.075,\n"
        "       rim_gap: 0.02, material: {young: 5.0e6, poisson: 0.3}}\n";
    double peak[2];
    for (int mode = 0; mode < 2; mode++) {
        char text[1024];
        snprintf(text, sizeof text, light, mode ? "nonlinear" : "linear");
        fixture f;
        setup(&f, text);
        int st;
        peak[mode] = forced_peak(&f, 0.01, 1.0, &st);
        if (st != UK_OK) printf("%s\n", uk_error_message());
        assert_int_equal(st, UK_OK);
        teardown(&f);
    }
    printf("light single deck, 1 s: peak particle motion linear %.4e m, nonlinear %.4e m (%.2f %%)\n", peak[0],
           peak[1], 100.0 * fabs(peak[1] - peak[0]) / peak[0]);
    assert_true(peak[0] > 0.0 && fabs(peak[1] - peak[0]) <= 0.05 * peak[0]);
}

static void test_nl_errors(void **state)
{
    (void)state;
    /* full cover: no free surface for the Lagrangian nodes */
    char text[1000];
    snprintf(text, sizeof text, box_cover, "implicit", 500.0, 1e3);
    uk_scene *sc = NULL;
    uk_roof *roof = NULL;
    uk_mesh *mesh = NULL;
    uk_couple *c = NULL;
    assert_int_equal(uk_scene_load_text(nl_text(text), "mem.yaml", ".", &sc), UK_OK);
    assert_int_equal(uk_roof_pack(sc, &roof), UK_OK);
    uk_mesher_report rep;
    assert_int_equal(uk_mesher_build(sc, roof, 1.0, &mesh, &rep), UK_OK);
    assert_int_equal(uk_setup_couple(sc, mesh, roof, NULL, &c), UK_ERR_NOTIMPL);
    assert_non_null(strstr(uk_error_message(), "rim gap"));
    assert_null(c);
    uk_error_clear();
    uk_mesh_destroy(&mesh);
    uk_roof_destroy(&roof);
    uk_scene_destroy(&sc);
}

/* Issue 13: full cover on a cylinder (the lattice leaves the rim uncovered)
 * within 0.5 % of omega^2 = g k t / (1 + m_s k t / rho), light to heavy. */
static void test_limp_full_cover_cylinder(void **state)
{
    (void)state;
    const uk_verify_roof_case light = {.ms = 0.5, .thickness = 0.01};
    const uk_verify_roof_case mid = {.ms = 37.6, .thickness = 0.01};
    /* 60 kg/m^2 needs 2 layers (draft 6 cm); solid, stiff enough that they move as one */
    const uk_verify_roof_case heavy = {.ms = 60.0, .layers = 2, .young = 1e5};
    check_limp(&light, 6.0, 0.005, "cylinder full cover, light", NULL);
    check_limp(&mid, 6.0, 0.005, "cylinder full cover, 37.6 kg/m^2", NULL);
    check_limp(&heavy, 6.0, 0.005, "cylinder full cover, 2 layers", NULL);
}

/* A box whose 7-particle rows leave 2 cm of its 0.3 m width uncovered. */
static void test_limp_full_cover_box(void **state)
{
    (void)state;
    const uk_verify_roof_case c = {.box = 1, .ms = 5.0, .thickness = 0.01};
    check_limp(&c, 6.0, 0.005, "box full cover, lattice short of the wall", NULL);
}

/* Rim gap 1 cm (2 % of R) with a stiff seal holding the sway: within 1 % of
 * the partial-cover eigenvalue. */
static void test_limp_gap_sealed(void **state)
{
    (void)state;
    const char *seal = ", seal: {stiffness: 1.0e4, damping: 0.0, friction: 0.0}";
    const uk_verify_roof_case light = {.ms = 0.39, .gap = 0.01, .thickness = 0.01, .extra = seal};
    const uk_verify_roof_case thin = {.ms = 5.8, .gap = 0.01, .thickness = 0.01, .extra = seal};
    check_limp(&light, 6.0, 0.01, "cylinder 1 cm gap, sealed, 0.39 kg/m^2", NULL);
    check_limp(&thin, 6.0, 0.01, "cylinder 1 cm gap, sealed, 5.8 kg/m^2", NULL);
}

/* Without a seal a 0.39 kg/m^2 roof in a 1 cm gap, forced at its first mode
 * at the default 0.01 s step: it used to leave the domain within 2.5 s. */
static void test_limp_gap_unsealed_bounded(void **state)
{
    (void)state;
    const uk_verify_roof_case c = {.ms = 0.39, .gap = 0.01, .thickness = 0.01, .amp = 0.05, .freq = 0.93};
    uk_verify_roof_result r;
    if (uk_verify_roof_forced(&c, 5.0, &r) != UK_OK || r.status != UK_OK) fail_msg("%s", uk_error_message());
    printf("light roof, 1 cm gap, no seal: over 5 s heave %.3e m, sway %.3e m, %zu wall contacts, %.2e m past the wall\n",
           r.peak_heave, r.peak_sway, r.wall_events, r.beyond_wall);
    assert_true(r.peak > 1e-3 && r.peak < 0.05);
    /* no particle through the wall: the contact springs of this limp material
     * (E 1e4 Pa) let a particle press a few mm into it (4.8 mm measured), its
     * centre stays well inside */
    assert_true(r.beyond_wall < 0.5 * 0.02);
}

/* ---- the linear roof (roof.model: linear) on the same cases ---- */

/* Light roofs in a sealed 1 cm gap: the linear roof against the limp-roof
 * theory, as the EDEM above (its modes reach the patterns the liquid moves). */
static void test_linear_light_roofs(void **state)
{
    (void)state;
    const char *seal = ", seal: {stiffness: 1.0e4, damping: 0.0, friction: 0.0}";
    const uk_verify_roof_case light = {.ms = 0.39, .gap = 0.01, .thickness = 0.01, .extra = seal, .model = "linear"};
    const uk_verify_roof_case thin = {.ms = 5.8, .gap = 0.01, .thickness = 0.01, .extra = seal, .model = "linear"};
    check_limp(&light, 6.0, 0.01, "linear roof, 1 cm gap, sealed, 0.39 kg/m^2", NULL);
    check_limp(&thin, 6.0, 0.01, "linear roof, 1 cm gap, sealed, 5.8 kg/m^2", NULL);
}

/* A one-layer plate forced near its first coupled mode: the linear roof's
 * heave and sway against the EDEM's, and the monitor holding. */
static void test_linear_matches_edem_forced(void **state)
{
    (void)state;
    uk_verify_roof_case c = {.ms = 20.0, .gap = 0.03, .r = 0.04, .young = 1e6, .mesh_size = 0.1, .amp = 0.02,
                             .freq = 0.85};
    uk_verify_roof_result e, l;
    c.model = "edem";
    if (uk_verify_roof_forced(&c, 3.0, &e) != UK_OK || e.status != UK_OK) fail_msg("%s", uk_error_message());
    c.model = "linear";
    if (uk_verify_roof_forced(&c, 3.0, &l) != UK_OK || l.status != UK_OK) fail_msg("%s", uk_error_message());
    printf("forced plate, 3 s: heave EDEM %.5e m, linear %.5e m (%+.2f %%); sway %.4e / %.4e m; wall %.3g s / %.3g s; "
           "linear held %d\n",
           e.peak_heave, l.peak_heave, 100.0 * (l.peak_heave / e.peak_heave - 1.0), e.peak_sway, l.peak_sway, e.wall_s,
           l.wall_s, l.linear_held);
    assert_true(fabs(l.peak_heave / e.peak_heave - 1.0) < 0.01);
    assert_true(fabs(l.peak_sway / e.peak_sway - 1.0) < 0.02);
    assert_true(l.linear && l.linear_held);
}

/* A 3-layer plate in free vibration: its columns carry the weight above
 * them, and the pre-load's stiffness (the floating roof's metacentric term)
 * lowers the coupled frequency by 1.6 %; the linear roof has it too. */
static void test_linear_three_layers_free(void **state)
{
    (void)state;
    uk_verify_roof_case c = {.ms = 30.0, .gap = 0.01, .layers = 3, .young = 1e6, .mesh_size = 0.1};
    uk_verify_roof_result e, l;
    c.model = "edem";
    if (uk_verify_roof_free(&c, 3.0, &e) != UK_OK || e.status != UK_OK) fail_msg("%s", uk_error_message());
    c.model = "linear";
    if (uk_verify_roof_free(&c, 3.0, &l) != UK_OK || l.status != UK_OK) fail_msg("%s", uk_error_message());
    printf("3-layer plate, 30 kg/m^2, free: f1 EDEM %.5f Hz, linear %.5f Hz (%+.3f %%); wall %.3g s / %.3g s\n", e.f,
           l.f, 100.0 * (l.f / e.f - 1.0), e.wall_s, l.wall_s);
    assert_true(fabs(l.f / e.f - 1.0) < 0.003);
}

/* The same plate shaken hard: its rim reaches the wall.  The monitor flags
 * the closed gap when the linear roof's particle first reaches the wall,
 * and the EDEM, run on the same case, touches the wall at about that time. */
static void test_linear_monitor_gap_closes(void **state)
{
    (void)state;
    uk_verify_roof_case c = {.ms = 20.0, .gap = 0.01, .r = 0.04, .young = 1e6, .mesh_size = 0.1, .amp = 0.6,
                             .freq = 0.85};
    uk_verify_roof_result e, l;
    c.model = "linear";
    if (uk_verify_roof_forced(&c, 3.0, &l) != UK_OK || l.status != UK_OK) fail_msg("%s", uk_error_message());
    c.model = "edem";
    if (uk_verify_roof_forced(&c, 3.0, &e) != UK_OK || e.status != UK_OK) fail_msg("%s", uk_error_message());
    printf("hard-shaken plate, 1 cm gap: linear monitor flagged %s at t = %.2f s, the rim gap closed at %.2f s; the "
           "linear rim at the wall at %.2f s; the EDEM's at %.2f s, %zu wall contacts\n",
           l.linear_what ? l.linear_what : "-", l.linear_t, l.linear_gap_t, l.first_past_t, e.first_past_t,
           e.wall_events);
    assert_true(l.linear && !l.linear_held && l.linear_t <= l.linear_gap_t);
    assert_true(l.linear_gap_t > 0.0 && fabs(l.linear_gap_t - l.first_past_t) < 0.011); /* the step it happened */
    assert_true(e.wall_events > 0 && e.first_past_t > 0.0);
    assert_true(fabs(e.first_past_t - l.linear_gap_t) < 0.1); /* 0.03 s measured */
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_rest),
        cmocka_unit_test(test_full_cover_frequency),
        cmocka_unit_test(test_light_roof_is_free_surface),
        cmocka_unit_test(test_limp_full_cover_cylinder),
        cmocka_unit_test(test_limp_full_cover_box),
        cmocka_unit_test(test_limp_gap_sealed),
        cmocka_unit_test(test_limp_gap_unsealed_bounded),
        cmocka_unit_test(test_linear_light_roofs),
        cmocka_unit_test(test_linear_matches_edem_forced),
        cmocka_unit_test(test_linear_three_layers_free),
        cmocka_unit_test(test_linear_monitor_gap_closes),
        cmocka_unit_test(test_stability_heavy),
        cmocka_unit_test(test_light_implicit_vs_explicit),
        cmocka_unit_test(test_stiff_springs_at_limit),
        cmocka_unit_test(test_multirate),
        cmocka_unit_test(test_fields_and_accessors),
        cmocka_unit_test(test_errors),
        cmocka_unit_test(test_nl_rest),
        cmocka_unit_test(test_nl_matches_linear),
        cmocka_unit_test(test_nl_light_deck),
        cmocka_unit_test(test_nl_errors),
    };
    if (getenv("UK_TEST_FILTER")) cmocka_set_test_filter(getenv("UK_TEST_FILTER")); /* e.g. "test_linear_*" */
    return cmocka_run_group_tests(tests, NULL, NULL);
}
