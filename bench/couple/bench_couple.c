/* bench_couple — the fuller forms of the coupling targets (issue 6); measures,
 * never asserts.  Run from the repository root:
 *   bench_couple CASE
 * CASE: multirate | stability | threshold | frequency | accuracy | light; each prints a Markdown
 * section on stdout (bench/couple/run.sh gathers them into
 * docs/coupling-results.md). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "uk_couple.h"
#include "uk_clock.h"
#include "uk_setup.h"
#include "uk_error.h"
#include "uk_excite.h"
#include "uk_mesher.h"
#include "uk_roof.h"
#include "uk_roof_pack.h"
#include "uk_scene.h"
#include "uk_theory.h"
#include "uk_verify_roof.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

#define CK(expr)                                                                     \
    do {                                                                             \
        if ((expr) != UK_OK) {                                                       \
            fprintf(stderr, "bench_couple: %s (%s)\n", uk_error_message(), #expr); \
            exit(1);                                                                 \
        }                                                                            \
    } while (0)

typedef struct {
    uk_scene *scene;
    uk_roof *roof;
    uk_mesh *mesh;
    uk_couple *c;
    uk_excite *ex;
    double *x0;
    double setup_s;
} run_t;

/* Load a scene (file or text), apply overrides, pack, mesh, couple. */
static void open_run_scaled(run_t *r, const char *path, const char *text, double young, double density_after,
                            const uk_couple_options *opt_in, uk_coupling scheme, double size_scale)
{
    memset(r, 0, sizeof *r);
    if (path) CK(uk_scene_load(path, &r->scene));
    else CK(uk_scene_load_text(text, "bench.yaml", ".", &r->scene));
    if (young > 0.0) r->scene->roof.material.young = young;
    r->scene->coupling = scheme;
    CK(uk_roof_pack(r->scene, &r->roof));
    /* heavier particles on the packed (lighter) roof's geometry: the full
     * cover's mean pressure carries the extra weight */
    if (density_after > 0.0) r->scene->roof.density = density_after;
    uk_mesher_report rep;
    CK(uk_mesher_build(r->scene, r->roof, size_scale, &r->mesh, &rep));
    uk_couple_options opt;
    if (opt_in) opt = *opt_in;
    else uk_setup_couple_options(r->scene, &opt);
    opt.scheme = scheme;
    const double t0 = uk_clock_seconds();
    CK(uk_setup_couple(r->scene, r->mesh, r->roof, &opt, &r->c));
    r->setup_s = uk_clock_seconds() - t0;
    CK(uk_excite_create(r->scene, &r->ex));
    const size_t np = uk_couple_roof_count(r->c);
    r->x0 = malloc(3 * np * sizeof *r->x0);
    memcpy(r->x0, uk_couple_roof_positions(r->c), 3 * np * sizeof *r->x0);
}

static void open_run(run_t *r, const char *path, const char *text, double young, double density_after,
                     const uk_couple_options *opt_in, uk_coupling scheme)
{
    open_run_scaled(r, path, text, young, density_after, opt_in, scheme, 1.0);
}

static void close_run(run_t *r)
{
    uk_couple_destroy(&r->c);
    uk_excite_destroy(&r->ex);
    uk_mesh_destroy(&r->mesh);
    uk_roof_destroy(&r->roof);
    uk_scene_destroy(&r->scene);
    free(r->x0);
}

/* The top particle nearest (x, y) (the seed's "right-end particle"). */
static size_t particle_near(const run_t *r, double x, double y, int top)
{
    size_t best = 0;
    double bd = INFINITY;
    for (size_t i = 0; i < r->roof->n; i++) {
        const double *p = &r->x0[3 * i];
        const double d = hypot(p[0] - x, p[1] - y) - (top ? 1e-6 : -1e-6) * p[2];
        if (d < bd) {
            bd = d;
            best = i;
        }
    }
    return best;
}

static double max_motion(const run_t *r)
{
    const double *x = uk_couple_roof_positions(r->c);
    double m = 0.0;
    for (size_t i = 0; i < 3 * uk_couple_roof_count(r->c); i++) m = fmax(m, fabs(x[i] - r->x0[i]));
    return m;
}

/* ---- multi-rate vs the seed's single step ---- */

static void case_multirate(void)
{
    const double young = 5e7, t_end = 1.5, h = 1e-5;
    printf("## Multi-rate against the seed's single step\n\n");
    printf("`scenes/seed-floating-roof.yaml` (1311 particles, 488 mesh nodes) with `roof.material.young` = %.3g Pa "
           "(the scene's default steel needs a roof step of 2e-7 s; %.3g Pa makes the seed's 1e-5 s stable), "
           "%.1f s of the seed's sine, roof step %.0e s in both runs. Multi-rate: liquid step 0.01 s, %d roof steps "
           "inside; single: liquid and roof both at %.0e s (one BEM update per roof step, the seed's loop). The "
           "right-end particle is the top particle nearest (0.47, 0).\n\n",
           young, young, t_end, h, (int)llround(0.01 / h), h);
    uk_couple_options opt;
    uk_setup_couple_options(NULL, &opt);
    opt.roof_dt = h;
    run_t a, b;
    open_run(&a, "scenes/seed-floating-roof.yaml", NULL, young, 0.0, &opt, UK_COUPLING_IMPLICIT);
    open_run(&b, "scenes/seed-floating-roof.yaml", NULL, young, 0.0, &opt, UK_COUPLING_IMPLICIT);
    const size_t pa = particle_near(&a, 0.47, 0.0, 1);
    const size_t n = (size_t)llround(t_end / 0.01), sub = (size_t)llround(0.01 / h);
    double *za = malloc((n + 1) * sizeof *za), *zb = malloc((n + 1) * sizeof *zb);
    const double *xa = uk_couple_roof_positions(a.c), *xb = uk_couple_roof_positions(b.c);
    double t0 = uk_clock_seconds();
    for (size_t s = 0; s < n; s++) {
        CK(uk_couple_step(a.c, s * 0.01, 0.01, a.ex));
        za[s] = xa[3 * pa + 2] - a.x0[3 * pa + 2];
    }
    const double wa = uk_clock_seconds() - t0;
    t0 = uk_clock_seconds();
    for (size_t s = 0; s < n; s++) {
        for (size_t k = 0; k < sub; k++) CK(uk_couple_step(b.c, s * 0.01 + k * h, h, b.ex));
        zb[s] = xb[3 * pa + 2] - b.x0[3 * pa + 2];
    }
    const double wb = uk_clock_seconds() - t0;
    double peak = 0.0, err = 0.0;
    for (size_t s = 0; s < n; s++) {
        peak = fmax(peak, fabs(zb[s]));
        err = fmax(err, fabs(za[s] - zb[s]));
    }
    printf("| run | liquid steps | roof steps | wall time (s) | right-end heave peak (m) |\n|---|---|---|---|---|\n");
    printf("| multi-rate | %zu | %zu | %.1f | %.4e |\n", uk_couple_counters_get(a.c)->liquid_steps,
           uk_couple_counters_get(a.c)->roof_steps, wa, peak);
    printf("| single 1e-5 s | %zu | %zu | %.1f | %.4e |\n\n", uk_couple_counters_get(b.c)->liquid_steps,
           uk_couple_counters_get(b.c)->roof_steps, wb, peak);
    printf("Largest difference of the right-end heave over the run: %.3e m = %.4f %% of its peak (target 1 %%). "
           "Wall-time ratio single / multi-rate: %.2f (setup %.2f s each, not included). "
           "Samples every 0.01 s:\n\n",
           err, 100.0 * err / peak, wb / wa, a.setup_s);
    printf("| t (s) | multi-rate (m) | single (m) |\n|---|---|---|\n");
    for (size_t s = 9; s < n; s += 10) printf("| %.2f | %.5e | %.5e |\n", (s + 1) * 0.01, za[s], zb[s]);
    printf("\n");
    free(za);
    free(zb);
    close_run(&a);
    close_run(&b);
}

/* ---- stability over 20 s near the first coupled mode ---- */

/* One row: runs to t_end or until wall_budget (s of wall time, 0 = none) is
 * spent, and states the simulated time reached.  Largest particle motion in
 * each 5 s window of simulated time. */
static void stability_row(const char *name, const char *path, const char *text, double young, double roof_dt,
                          double t_end, double wall_budget)
{
    uk_couple_options opt;
    uk_setup_couple_options(NULL, &opt);
    opt.roof_dt = roof_dt;
    run_t r;
    open_run(&r, path, text, young, 0.0, &opt, UK_COUPLING_IMPLICIT);
    const double dt = 0.01;
    const size_t n = (size_t)llround(t_end / dt);
    double win[4] = {0, 0, 0, 0}, peak = 0.0;
    const double t0 = uk_clock_seconds();
    int st = UK_OK;
    size_t s = 0;
    for (; s < n && st == UK_OK; s++) {
        st = uk_couple_step(r.c, s * dt, dt, r.ex);
        const double m = max_motion(&r);
        if (!isfinite(m)) st = UK_ERR_NUMERIC;
        size_t w = (size_t)(s * dt / 5.0);
        if (w > 3) w = 3;
        win[w] = fmax(win[w], m);
        peak = fmax(peak, m);
        if (wall_budget > 0.0 && uk_clock_seconds() - t0 > wall_budget) {
            s++;
            break;
        }
    }
    const uk_couple_counters *k = uk_couple_counters_get(r.c);
    const double ms = r.roof->mass / r.roof->footprint_area, reached = s * dt;
    char wins[4][32];
    for (int w = 0; w < 4; w++) {
        if (reached > 5.0 * w) snprintf(wins[w], sizeof wins[w], "%.3e", win[w]);
        else snprintf(wins[w], sizeof wins[w], "-");
    }
    printf("| %s | %zu | %.1f | %.3g | %.2f | %.3e | %.3e | %s | %.2f | %.3e | %s | %s | %s | %s | %.0f |\n", name,
           r.roof->n, ms, uk_couple_added_mass_ratio(r.c), r.scene->excitation.frequency, k->dt_crit, k->roof_dt,
           st != UK_OK ? "FAILED" : (reached + 1e-9 < t_end ? "bounded (cut by wall budget)" : "bounded"), reached,
           peak, wins[0], wins[1], wins[2], wins[3], uk_clock_seconds() - t0);
    fflush(stdout);
    uk_error_clear();
    close_run(&r);
}

static const char *small_steel =
    "tank: {shape: cylinder, radius: 0.5, liquid_depth: 0.5, height: 1.0}\n"
    "mesh: {size: 0.12}\n"
    "excitation: {type: sine, axis: x, amplitude: 0.050522, frequency: 0.85}\n"
    "time: {end: 20.0, step: 0.01}\n"
    "roof: {type: plate, particle_radius: 0.04, density: 950.0, layers: 1, rim_gap: 0.03,\n"
    "       material: {young: 2.06e10, poisson: 0.3}}\n";

static void stability_header(double t_end)
{
    printf("## Stability over %.0f s near the first coupled mode (implicit coupling)\n\n", t_end);
    printf("Sine excitation 0.050522 m/s^2 along x at the frequency given (near the first coupled mode of the "
           "mass-loaded surface, omega^2 = g k tanh kh / (1 + m_s k tanh kh / rho)). Liquid step 0.01 s; roof "
           "step 0.5 dt_crit (the default) for (a) and (b), 0.99 dt_crit for (c). Peak = largest particle motion "
           "|x - x0| over the run, then the largest in each 5 s window of simulated time: bounded means the run "
           "stayed finite and the motion follows the forced response (beating near resonance) with no growth "
           "from the coupling. A run cut by its wall budget states the simulated time reached. Added-mass "
           "ratio: spectral radius of the explicit scheme's amplification (M^-1 M_a on the wetted nodes); "
           "explicit coupling needs it below 1.\n\n");
    printf("| case | particles | m_s (kg/m^2) | added-mass ratio | f (Hz) | dt_crit (s) | roof dt (s) | result | "
           "simulated (s) | peak (m) | 0-5 s (m) | 5-10 s | 10-15 s | 15-20 s | wall (s) |\n"
           "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
}

/* which: "a", "b", "c" or "all" */
static void case_stability(const char *which, double t_end, double budget)
{
    const int all = !strcmp(which, "all");
    if (all || !strcmp(which, "header")) stability_header(t_end);
    if (all || !strcmp(which, "a"))
        stability_row("(a) seed roof (scene, E = 5e7 Pa)", "scenes/seed-floating-roof.yaml", NULL, 0.0, 0.0, t_end,
                      budget);
    if (all || !strcmp(which, "b"))
        stability_row("(b) light single-deck (scene)", "scenes/light-single-deck.yaml", NULL, 0.0, 0.0, t_end,
                      budget);
    if (all || !strcmp(which, "c")) {
        /* (c) stiff springs: the step at 0.99 of the limit */
        run_t p;
        open_run(&p, NULL, small_steel, 0.0, 0.0, NULL, UK_COUPLING_IMPLICIT);
        const double dtc = uk_couple_counters_get(p.c)->dt_crit;
        close_run(&p);
        stability_row("(c) stiff springs (E = 2.06e10 Pa, r = 0.04 m, 1 layer, mesh 0.12 m) at 0.99 dt_crit", NULL,
                      small_steel, 0.0, 0.99 * dtc, t_end, budget);
    }
}

/* ---- coupled accuracy against cost (make accuracy) ---- */

/* The seed roof scene for 1.5 s at several liquid steps and mesh scales;
 * right-end particle heave (top particle nearest (0.47, 0)) against the
 * finest run (the last), sampled every 0.02 s. */
static void case_accuracy(void)
{
    const double t_end = 1.5, ts = 0.02;
    const struct {
        double scale, dt;
    } runs[] = {{1.0, 0.02}, {1.0, 0.01}, {0.8, 0.01}, {0.6, 0.01}};
    const size_t nr = sizeof runs / sizeof runs[0], ns = (size_t)llround(t_end / ts);
    double *z = calloc(nr * ns, sizeof *z), wall[8], size[8];
    size_t nodes[8], parts[8];
    for (size_t q = 0; q < nr; q++) {
        run_t r;
        const double t0 = uk_clock_seconds();
        open_run_scaled(&r, "scenes/seed-floating-roof.yaml", NULL, 0.0, 0.0, NULL, UK_COUPLING_IMPLICIT,
                        runs[q].scale);
        const size_t pe = particle_near(&r, 0.47, 0.0, 1);
        const double *x = uk_couple_roof_positions(r.c);
        const size_t n = (size_t)llround(t_end / runs[q].dt), every = (size_t)llround(ts / runs[q].dt);
        for (size_t s = 0; s < n; s++) {
            CK(uk_couple_step(r.c, s * runs[q].dt, runs[q].dt, r.ex));
            if ((s + 1) % every == 0) z[q * ns + (s + 1) / every - 1] = x[3 * pe + 2] - r.x0[3 * pe + 2];
        }
        wall[q] = uk_clock_seconds() - t0;
        size[q] = r.scene->mesh.size * runs[q].scale;
        nodes[q] = r.mesh->n_nodes;
        parts[q] = r.roof->n;
        fprintf(stderr, "bench_couple accuracy: run %zu done, %.1f s wall\n", q, wall[q]);
        close_run(&r);
    }
    const double *zf = &z[(nr - 1) * ns];
    double peak = 0.0;
    for (size_t i = 0; i < ns; i++) peak = fmax(peak, fabs(zf[i]));
    printf("| mesh size (m) | mesh nodes | particles | liquid dt (s) | error vs finest | wall time (s) |\n"
           "|---|---|---|---|---|---|\n");
    for (size_t q = 0; q < nr; q++) {
        double e = 0.0;
        for (size_t i = 0; i < ns; i++) e = fmax(e, fabs(z[q * ns + i] - zf[i]));
        if (q + 1 < nr)
            printf("| %.3g | %zu | %zu | %.3g | %.3f %% | %.1f |\n", size[q], nodes[q], parts[q], runs[q].dt,
                   100.0 * e / peak, wall[q]);
        else
            printf("| %.3g | %zu | %zu | %.3g | (finest; peak %.4e m) | %.1f |\n", size[q], nodes[q], parts[q],
                   runs[q].dt, peak, wall[q]);
    }
    free(z);
}

/* ---- explicit coupling threshold ---- */

static const char *box_cover =
    "tank: {shape: box, length: 1.04, width: 0.24, liquid_depth: 0.5, height: 1.0}\n"
    "mesh: {size: 0.08}\n"
    "time: {end: 1.0, step: 0.01}\n"
    "roof: {type: plate, particle_radius: 0.04, density: %g, layers: 1, rim_gap: 0.0,\n"
    "       material: {young: 1.0e3, poisson: 0.3}}\n";

/* Free vibration from the first mode's velocity; returns the angular
 * frequency (zero crossings of the end particle) and the growth of the
 * motion (last quarter over first quarter). */
static double free_run(run_t *r, double t_end, double *growth, int *status)
{
    const size_t np = uk_couple_roof_count(r->c);
    const double L = r->scene->tank.length, k = M_PI / L, dt = 0.01;
    double *v = calloc(3 * np, sizeof *v);
    for (size_t i = 0; i < np; i++) v[3 * i + 2] = 1e-3 * cos(k * (r->x0[3 * i] + 0.5 * L));
    CK(uk_couple_set_roof_velocities(r->c, v));
    free(v);
    size_t pe = 0;
    for (size_t i = 0; i < np; i++)
        if (r->x0[3 * i] < r->x0[3 * pe]) pe = i;
    const double *x = uk_couple_roof_positions(r->c);
    const size_t n = (size_t)llround(t_end / dt);
    double prev = 0.0, first = -1.0, last = -1.0, q1 = 0.0, q4 = 0.0;
    int crossings = 0;
    *status = UK_OK;
    for (size_t s = 0; s < n; s++) {
        *status = uk_couple_step(r->c, s * dt, dt, r->ex);
        if (*status != UK_OK) break;
        const double z = x[3 * pe + 2] - r->x0[3 * pe + 2], m = max_motion(r);
        if (s < n / 4) q1 = fmax(q1, m);
        if (s >= 3 * n / 4) q4 = fmax(q4, m);
        if (!isfinite(m) || m > 1.0) {
            *status = UK_ERR_NUMERIC;
            break;
        }
        if (s > 0 && ((prev < 0.0 && z >= 0.0) || (prev > 0.0 && z <= 0.0))) {
            const double tc = s * dt + dt * prev / (prev - z);
            if (first < 0.0) first = tc;
            last = tc;
            crossings++;
        }
        prev = z;
    }
    uk_error_clear();
    *growth = q1 > 0.0 ? q4 / q1 : INFINITY;
    return crossings >= 3 ? M_PI * (crossings - 1) / (last - first) : -1.0;
}

static void case_threshold(void)
{
    printf("## Explicit coupling: the threshold mass ratio\n\n");
    printf("A one-layer roof covering a box tank (L = 1.04 m, W = 0.24 m, depth 0.5 m; volume constraint), "
           "free vibration of the first mode for 6 s. The packed roof has m_s = 60 kg/m^2 (draft 0.06 m); "
           "heavier roofs keep that geometry with denser particles (the full cover's mean pressure carries the "
           "extra weight). m_a = rho / (k tanh k h'), h' = depth - draft, is the first mode's added mass. "
           "Diverged: non-finite or > 1 m, or the motion grows (last quarter / first quarter > 2).\n\n");
    printf("| m_s (kg/m^2) | m_s / m_a | added-mass ratio | explicit | growth |\n"
           "|---|---|---|---|---|\n");
    const double r = 0.04, vol = 4.0 / 3.0 * M_PI * r * r * r, cell = 4.0 * r * r;
    const double rho_pack = 60.0 * cell / vol;
    char text[1024];
    snprintf(text, sizeof text, box_cover, rho_pack);
    const double fr[] = {0.5, 0.8, 0.9, 0.95, 1.0, 1.05, 1.1, 1.25, 1.5, 2.0};
    double ma = 0.0, thr_lo = 0.0, thr_hi = 0.0;
    uk_couple_options opt;
    uk_setup_couple_options(NULL, &opt);
    opt.settle = 0; /* the extra weight is carried by the mean pressure, not by sinking */
    for (size_t q = 0; q < sizeof fr / sizeof fr[0]; q++) {
        run_t probe;
        open_run(&probe, NULL, text, 0.0, 0.0, NULL, UK_COUPLING_EXPLICIT);
        const double k = M_PI / 1.04, hp = 0.5 - probe.roof->draft;
        ma = 1000.0 / (k * tanh(k * hp));
        close_run(&probe);
        const double ms = fr[q] * ma, dens = ms * cell / vol;
        run_t e;
        open_run(&e, NULL, text, 0.0, dens, &opt, UK_COUPLING_EXPLICIT);
        const double ratio = uk_couple_added_mass_ratio(e.c);
        int st;
        double growth;
        free_run(&e, 6.0, &growth, &st);
        const int diverged = st != UK_OK || growth > 2.0;
        close_run(&e);
        printf("| %.1f | %.2f | %.3f | %s | %.3g |\n", ms, fr[q], ratio, diverged ? "diverges" : "stable", growth);
        fflush(stdout);
        if (diverged) thr_lo = fr[q];
        else if (thr_hi == 0.0) thr_hi = fr[q];
    }
    printf("\nMeasured threshold: explicit coupling diverges for m_s / m_a <= %.2f and is stable from %.2f "
           "(m_a = %.0f kg/m^2): the staggered loop needs a roof heavier than the liquid's added mass. The "
           "light single-deck deck (6.5 kg/m^2, 0.023 m_a) and the seed roof (55 kg/m^2, 0.19 m_a, bottom layer "
           "alone 18 kg/m^2) are far below it; with a rim gap the heave mode's added mass is larger still (ratio "
           "~ 90 for the seed roof).\n\n",
           thr_lo, thr_hi, ma);
}

/* ---- analytic limit, fuller form ---- */

static void case_frequency(void)
{
    printf("## First coupled frequency against the mass-loaded surface\n\n");
    printf("Box tank L = 1.04 m, W = 0.24 m (13 x 3 particles of r = 0.04 m fill it), depth 0.5 m, covered by a\n"
           "one-layer very flexible roof (E = 1e3 Pa; the plate term D k^4 / (rho g) is below 1e-3), free vibration\n"
           "of the first mode for 6 s, liquid step 0.01 s, f1 from the heave projected on the mode (uk_verify_roof);\n"
           "theory omega^2 = (g k + D k^5 / rho) tanh(k h') / (1 + m_s k tanh(k h') / rho) (docs/coupling.md).\n\n");
    printf("| m_s (kg/m^2) | mesh size (m) | omega (rad/s) | theory (rad/s) | error |\n|---|---|---|---|---|\n");
    const double mss[] = {0.5, 30.0, 60.0}, sizes[] = {0.08, 0.06};
    for (size_t a = 0; a < 3; a++)
        for (size_t b = 0; b < 2; b++) {
            const uk_verify_roof_case c = {.box = 1, .length = 1.04, .width = 0.24, .ms = mss[a], .r = 0.04,
                                           .young = 1e3, .mesh_size = sizes[b]};
            uk_verify_roof_result r;
            CK(uk_verify_roof_free(&c, 6.0, &r));
            const double g = 9.81, k = M_PI / 1.04, th = tanh(k * (0.5 - r.draft));
            const double D = 1e3 * pow(0.08, 3) / (12.0 * (1.0 - 0.09));
            const double wt = sqrt((g * k + D * pow(k, 5) / 1000.0) * th / (1.0 + r.ms * k * th / 1000.0));
            const double w = 2.0 * M_PI * r.f;
            printf("| %.1f | %.2f | %.5f | %.5f | %+.3f %% |\n", r.ms, sizes[b], w, wt, 100.0 * (w / wt - 1.0));
            fflush(stdout);
        }
    printf("\n");
}

/* ---- light roofs against the limp-roof theory (issue 13; uk_verify_roof) ---- */

static const char *light_seal = ", seal: {stiffness: 1.0e4, damping: 0.0, friction: 0.0}";

static void light_free_row(const char *label, const uk_verify_roof_case *c)
{
    uk_verify_roof_result r;
    CK(uk_verify_roof_free(c, 6.0, &r));
    if (r.status != UK_OK || r.f <= 0.0)
        printf("| %s | %.3g | %.2g | %zu | %zu | failed: %s | %.5f | | %.1f |\n", label, r.ms, r.ratio, r.particles,
               r.nodes, uk_error_message(), r.f_theory, r.wall_s);
    else
        printf("| %s | %.3g | %.2g | %zu | %zu | %.5f | %.5f | %+.3f %% | %.1f |\n", label, r.ms, r.ratio, r.particles,
               r.nodes, r.f, r.f_theory, 100.0 * (r.f / r.f_theory - 1.0), r.wall_s);
    fflush(stdout);
}

static void light_header(void)
{
    printf("| case | m_s (kg/m²) | m_s / m_a | particles | mesh nodes | f1 (Hz) | theory (Hz) | error | wall (s) |\n");
    printf("|---|---|---|---|---|---|---|---|---|\n");
}

static void case_light(void)
{
    printf("## Light roofs against the limp-roof theory\n\n");
    printf("Command: `bench_couple light`. Cylinder R = 0.5 m or box 1.0 x 0.3 m, liquid depth 0.5 m, mesh 0.06 m,\n"
           "a one-layer limp plate (r = 0.02 m, E = 1e4 Pa, `material.thickness` 0.01 m; the 60 kg/m² roof:\n"
           "2 solid layers, E = 1e5 Pa) whose density gives m_s = mass / footprint; free vibration from a\n"
           "roof velocity in the first bare-tank mode's shape, 6 s at the 0.01 s liquid step; f1 from the\n"
           "zero crossings of the bottom particles' heave projected on that mode (uk_verify_roof).\n"
           "Theory (docs/coupling.md, section 9): the membrane formula for full cover, the Galerkin\n"
           "eigenvalue (120 terms) with a gap; depth under the roof = 0.5 m - draft. m_a = rho / (k tanh kh'),\n"
           "the first mode's added mass.\n\n");
    printf("### Full cover\n\n");
    light_header();
    const double cyl_ms[] = {0.1, 0.5, 1.0, 5.0, 10.0, 20.0, 37.6};
    for (size_t i = 0; i < sizeof cyl_ms / sizeof *cyl_ms; i++) {
        const uk_verify_roof_case c = {.ms = cyl_ms[i], .thickness = 0.01};
        light_free_row("cylinder", &c);
    }
    {
        const uk_verify_roof_case c = {.ms = 60.0, .layers = 2, .young = 1e5};
        light_free_row("cylinder, 2 layers", &c);
    }
    const double box_ms[] = {0.1, 5.0, 37.6};
    for (size_t i = 0; i < sizeof box_ms / sizeof *box_ms; i++) {
        const uk_verify_roof_case c = {.box = 1, .ms = box_ms[i], .thickness = 0.01};
        light_free_row("box (rows 2 cm short of the width)", &c);
    }
    printf("\n### Rim gap with and without a seal\n\n");
    printf("The same roofs with a rim gap; *sealed*: `roof.seal: {stiffness: 1e4, damping: 0, friction: 0}`\n"
           "(sway held, the roof free to heave at the wall), the case the theory describes; *free*: no seal.\n\n");
    light_header();
    const double gaps[] = {0.005, 0.01, 0.025}, gap_ms[] = {0.1, 1.0, 5.8, 10.0};
    for (size_t g = 0; g < 3; g++)
        for (size_t i = 0; i < 4; i++)
            for (int sealed = 1; sealed >= 0; sealed--) {
                const uk_verify_roof_case c = {.ms = gap_ms[i], .gap = gaps[g], .thickness = 0.01,
                                               .extra = sealed ? light_seal : NULL};
                char label[96];
                snprintf(label, sizeof label, "gap %.3g m (%.1f %% of R), %s", gaps[g], 100.0 * gaps[g] / 0.5,
                         sealed ? "sealed" : "free");
                light_free_row(label, &c);
            }
    printf("\n### Without a seal: 20 s forced near the first mode\n\n");
    printf("Sine 0.05 m/s² at 0.93 Hz along x (at the first mode: the waves grow all along) for 20 s at\n"
           "the 0.01 s liquid step, no seal. *heave*, *sway*: largest vertical and horizontal particle motion\n"
           "from rest (an unsealed roof in a cylinder also turns about its axis: nothing holds that); *past the\n"
           "wall*: the farthest a particle's surface reached beyond the wall (negative: never touched it);\n"
           "wall contacts are counted over every roof step.\n\n");
    printf("| gap (m) | m_s (kg/m²) | m_s / m_a | result | heave (m) | sway (m) | past the wall (m) | wall contacts | "
           "largest contact force (N) | wall (s) |\n");
    printf("|---|---|---|---|---|---|---|---|---|---|\n");
    for (size_t g = 0; g < 3; g++)
        for (size_t i = 0; i < 4; i++) {
            const uk_verify_roof_case c = {.ms = gap_ms[i], .gap = gaps[g], .thickness = 0.01, .amp = 0.05, .freq = 0.93};
            uk_verify_roof_result r;
            CK(uk_verify_roof_forced(&c, 20.0, &r));
            printf("| %.3g | %.3g | %.2g | %s | %.3e | %.3e | %.2e | %zu | %.3g | %.1f |\n", gaps[g], r.ms, r.ratio,
                   r.status == UK_OK ? "20 s" : uk_error_message(), r.peak_heave, r.peak_sway, r.beyond_wall,
                   r.wall_events, r.wall_peak, r.wall_s);
            fflush(stdout);
        }
    {
        /* a single deck (one-layer deck, 2-layer pontoon ring 8 cm wide) at a mass ratio below 1e-3 */
        const uk_verify_roof_case c = {.type = "single-deck", .ms = 0.24, .gap = 0.01, .layers = 2, .young = 1e5,
                                       .extra = ", pontoon_width: 0.08", .amp = 0.05, .freq = 0.93};
        uk_verify_roof_result r;
        CK(uk_verify_roof_forced(&c, 20.0, &r));
        printf("| 0.01 (single deck, 2-layer pontoon) | %.3g | %.2g | %s | %.3e | %.3e | %.2e | %zu | %.3g | %.1f |\n",
               r.ms, r.ratio, r.status == UK_OK ? "20 s" : uk_error_message(), r.peak_heave, r.peak_sway,
               r.beyond_wall, r.wall_events, r.wall_peak, r.wall_s);
        fflush(stdout);
    }
    printf("\n### Explicit coupling in a rim gap\n\n");
    printf("`coupling: explicit`, free vibration for 6 s, 1 cm gap, with and without the seal. *added-mass ratio*:\n"
           "spectral radius of the explicit scheme's amplification rho T R (docs/coupling.md, section 4); the\n"
           "scheme needs it below 1.\n\n");
    printf("| m_s (kg/m²) | layers | seal | added-mass ratio | explicit | wall (s) |\n|---|---|---|---|---|---|\n");
    const double ex_ms[] = {1.0, 10.0, 37.6, 110.0};
    for (size_t i = 0; i < 4; i++)
        for (int sealed = 0; sealed < 2; sealed++) {
            const int layers = ex_ms[i] > 40.0 ? 3 : 1;
            const uk_verify_roof_case c = {.ms = ex_ms[i], .gap = 0.01, .layers = layers,
                                           .young = layers > 1 ? 1e5 : 1e4, .thickness = layers > 1 ? 0.0 : 0.01,
                                           .extra = sealed ? light_seal : NULL, .coupling = "explicit"};
            uk_verify_roof_result r;
            CK(uk_verify_roof_free(&c, 6.0, &r));
            printf("| %.3g | %d | %s | %.3g | %s | %.1f |\n", r.ms, layers, sealed ? "yes" : "no", r.added_mass,
                   r.status == UK_OK ? "bounded" : "diverges", r.wall_s);
            fflush(stdout);
        }
    printf("\n");
}

/* The limp-roof theory's first frequency for plain numbers (docs/coupling.md, section 9). */
static int case_theory(int argc, char **argv)
{
    if (argc != 8 || (strcmp(argv[2], "cylinder") && strcmp(argv[2], "box"))) {
        fprintf(stderr, "usage: bench_couple theory cylinder|box SIZE_m DEPTH_m DRAFT_m GAP_m MASS_kg/m2\n");
        return 2;
    }
    const uk_theory_roof t = {.shape = strcmp(argv[2], "box") ? UK_TANK_CYLINDER : UK_TANK_BOX,
                              .size = atof(argv[3]),
                              .depth = atof(argv[4]) - atof(argv[5]),
                              .gap = atof(argv[6]),
                              .mass = atof(argv[7]),
                              .rho = 1000.0,
                              .g = 9.81,
                              .n_terms = 120};
    double w = 0.0;
    CK(t.gap > 0.0 ? uk_theory_roof_frequency(&t, &w) : uk_theory_roof_full_cover(&t, &w));
    printf("%.6f Hz\n", w / (2.0 * M_PI));
    return 0;
}

int main(int argc, char **argv)
{
    const char *c = argc > 1 ? argv[1] : "";
    if (!strcmp(c, "multirate")) case_multirate();
    else if (!strcmp(c, "stability"))
        case_stability(argc > 2 ? argv[2] : "all", argc > 3 ? atof(argv[3]) : 20.0, argc > 4 ? atof(argv[4]) : 0.0);
    else if (!strcmp(c, "threshold")) case_threshold();
    else if (!strcmp(c, "frequency")) case_frequency();
    else if (!strcmp(c, "accuracy")) case_accuracy();
    else if (!strcmp(c, "light")) case_light();
    else if (!strcmp(c, "theory")) return case_theory(argc, argv);
    else {
        fprintf(stderr, "usage: bench_couple multirate | stability [a|b|c|header|all] [t_end_s] [wall_budget_s] | "
                        "threshold | frequency | accuracy | light | theory cylinder|box SIZE DEPTH DRAFT GAP MASS\n");
        return 2;
    }
    return 0;
}
