/* uk-accuracy-sloshing — what accuracy costs in time on the seed validation
 * case (R 0.5 m, depth 0.6 m, 0.00515 g at 0.875 Hz): for each mesh size,
 * time step and mode (linear / nonlinear), the error of the right-wall
 * elevation against linear theory over 0-5 s and 0-10 s, the first-mode
 * frequency error from a free-decay run, and the wall time of the 10 s run
 * (meshing, assembly, factorisation and steps).
 *
 *   uk-accuracy-sloshing PNG [--quick]     run all rows, table on stdout, PNG
 *   uk-accuracy-sloshing list              the rows (index, sizes, dt, mode)
 *   uk-accuracy-sloshing run DIR I...      run rows I (all without I): DIR/row<I>.txt,
 *                                          and for nonlinear rows DIR/series<I>.csv
 *                                          (t, right/left wall nl, right/left lin, theory)
 *                                          and DIR/fit<I>.csv (t, A_lin, A_nl, S_nl:
 *                                          the input of `uk-bench-mel --fit`)
 *   uk-accuracy-sloshing report DIR PNG    table of the rows found in DIR on stdout, PNG
 *   uk-accuracy-sloshing nonlinear DIR     the nonlinear tables (effects, convergence)
 *   uk-accuracy-sloshing cost              seconds per MEL step at each nonlinear resolution
 *
 * Nonlinear rows: `free_surface: nonlinear` through the uk_mel API (scene
 * defaults: smoothing every 10 steps, strength 0.1, volume correction), wall
 * probe = contact line at theta = 0 (uk_mel_wall_elevation).  The same mesh's
 * linear run (untimed) gives the series that the nonlinear one is compared
 * with.  Free decay: 4.2 periods (4 maxima) from a 1 mm J1 mode (k1 b = 0.004, so the
 * amplitude-dependent shift, ~ -0.37 (k1 b)^2 = -5e-6, is negligible).
 *
 * The BEM's research settings can be varied from the environment, e.g.
 * UK_BEM_Q_CORRECTION=0 (uk_verify_research_env; docs/accuracy.md).
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "uk_bem_research.h"
#include "uk_error.h"
#include "uk_excite.h"
#include "uk_mel.h"
#include "uk_mesher.h"
#include "uk_plot.h"
#include "uk_scene.h"
#include "uk_setup.h"
#include "uk_signal.h"
#include "uk_surface.h"
#include "uk_theory.h"
#include "uk_verify.h"

typedef struct {
    double size, surface_size, dt;
    int nonlinear;
} config;

typedef struct {
    size_t nodes, tris;
    double err5, err10, freq_err, wall;
    double freq_err_lin; /* nonlinear rows: the same mesh's linear mode, same 4-period estimator */
} outcome;

/* The rows.  Linear rows first (as before), then the nonlinear ones; the
 * nonlinear resolutions are chosen by cost (docs/accuracy.md, `cost`). */
static const config full[] = {
    {0.12, 0.12, 0.01, 0}, {0.08, 0.08, 0.01, 0},  {0.06, 0.06, 0.01, 0},  {0.06, 0.04, 0.01, 0},
    {0.06, 0.03, 0.01, 0}, {0.06, 0.03, 0.02, 0},  {0.06, 0.03, 0.005, 0}, {0.05, 0.025, 0.01, 0},
    {0.04, 0.02, 0.01, 0}, {0.12, 0.12, 0.02, 1},  {0.12, 0.06, 0.02, 1},  {0.08, 0.04, 0.02, 1},
    {0.12, 0.06, 0.04, 1},
};
static const config short_list[] = {{0.12, 0.12, 0.01, 0}, {0.06, 0.03, 0.01, 0}};
#define N_FULL (sizeof full / sizeof full[0])
static const double R = 0.5, DECAY_PERIODS_NL = 4.2;

/* run length, s (10; UK_ACC_END shortens it for a smoke test of the program) */
static double t_end(void)
{
    const char *e = getenv("UK_ACC_END");
    return e && *e ? atof(e) : 10.0;
}

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

static double first_mode(double x, double y, void *ctx)
{
    double k = *(double *)ctx, r = hypot(x, y);
    return r > 0 ? 1e-3 * j1(k * r) / j1(uk_theory_j1prime_root(1)) * x / r : 0.0;
}

static size_t nearest(const uk_surface *surf, double px, double py)
{
    const double *x = uk_surface_positions(surf);
    size_t best_i = 0;
    double best = INFINITY;
    for (size_t i = 0; i < uk_surface_count(surf); i++) {
        double d = hypot(x[3 * i] - px, x[3 * i + 1] - py);
        if (d < best) {
            best = d;
            best_i = i;
        }
    }
    return best_i;
}

static int load_scene(const config *c, int excited, uk_scene **scene)
{
    char text[1024];
    snprintf(text, sizeof text,
             "tank: {shape: cylinder, radius: 0.5, liquid_depth: 0.6, height: 1.0}\n"
             "mesh: {size: %.17g, surface_size: %.17g}\n%s"
             "free_surface: %s\n"
             "time: {end: 10, step: %.17g}\n",
             c->size, c->surface_size,
             excited ? "excitation: {type: sine, axis: x, amplitude: 0.050522, frequency: 0.875}\n" : "",
             c->nonlinear ? "nonlinear" : "linear", c->dt);
    return uk_scene_load_text(text, "accuracy.yaml", ".", scene);
}

/* Build scene + mesh + (linear) surface; *probe = surface node at (R, 0). */
static int prepare(const config *c, int excited, uk_scene **scene, uk_mesh **mesh, uk_surface **surf, size_t *probe)
{
    uk_mesher_report rep;
    UK_CALL(load_scene(c, excited, scene));
    UK_CALL(uk_mesher_build(*scene, NULL, 1.0, mesh, &rep));
    UK_CALL(uk_setup_surface(*scene, *mesh, surf));
    *probe = nearest(*surf, R, 0.0);
    return UK_OK;
}

static void release(uk_scene **scene, uk_mesh **mesh, uk_surface **surf)
{
    uk_surface_destroy(surf);
    uk_mesh_destroy(mesh);
    uk_scene_destroy(scene);
}

static void errors(const double *t, const double *y, const double *th, size_t n, outcome *o)
{
    double peak = 0.0, e5 = 0.0, e10 = 0.0;
    for (size_t k = 0; k < n; k++) {
        peak = fmax(peak, fabs(th[k]));
        double e = fabs(y[k] - th[k]);
        if (t[k] <= 5.0 + 1e-9) e5 = fmax(e5, e);
        e10 = fmax(e10, e);
    }
    o->err5 = e5 / peak;
    o->err10 = e10 / peak;
}

static int measure_linear(const config *c, outcome *o)
{
    uk_scene *scene = NULL;
    uk_mesh *mesh = NULL;
    uk_surface *surf = NULL;
    uk_excite *ex = NULL;
    size_t probe = 0;
    const size_t n = (size_t)(t_end() / c->dt + 0.5) + 1;
    double *t = malloc(n * sizeof *t), *y = malloc(n * sizeof *y), *th = malloc(n * sizeof *th);
    UK_CHECK(t && y && th, UK_ERR_NOMEM, "out of memory");

    /* forced run, timed as a user would see it */
    double t0 = now_s();
    UK_CALL(prepare(c, 1, &scene, &mesh, &surf, &probe));
    UK_CALL(uk_excite_create(scene, &ex));
    for (size_t k = 0; k < n; k++) {
        t[k] = k * c->dt;
        y[k] = uk_surface_elevation(surf)[probe];
        if (k + 1 < n) UK_CALL(uk_surface_step(surf, t[k], c->dt, ex));
    }
    o->wall = now_s() - t0;
    o->nodes = mesh->n_nodes;
    o->tris = mesh->n_tris;
    UK_CALL(uk_theory_elevation(scene, R, 0.0, 20, n, t, th));
    errors(t, y, th, n, o);
    uk_excite_destroy(&ex);
    release(&scene, &mesh, &surf);

    /* free decay of the first mode, 10 periods */
    UK_CALL(prepare(c, 0, &scene, &mesh, &surf, &probe));
    UK_CALL(uk_excite_create(scene, &ex));
    double w1, k1 = uk_theory_j1prime_root(1) / R;
    UK_CALL(uk_theory_first_frequency(scene, &w1));
    uk_surface_set_elevation(surf, first_mode, &k1);
    size_t m = (size_t)(10 * 2 * M_PI / w1 / c->dt) + 1;
    if (m > n) m = n;
    for (size_t k = 0; k < m; k++) {
        t[k] = k * c->dt;
        y[k] = uk_surface_elevation(surf)[probe];
        if (k + 1 < m) UK_CALL(uk_surface_step(surf, t[k], c->dt, ex));
    }
    double w;
    UK_CALL(uk_signal_frequency(t, y, m, &w));
    o->freq_err = (w - w1) / w1;
    o->freq_err_lin = o->freq_err;
    uk_excite_destroy(&ex);
    release(&scene, &mesh, &surf);
    free(t);
    free(y);
    free(th);
    return UK_OK;
}

/* Nonlinear row: the same mesh's linear run (untimed) side by side with the
 * timed MEL run; series written to `series` (may be NULL). */
static int measure_nonlinear(const config *c, outcome *o, const char *series, const char *fit)
{
    uk_scene *scene = NULL;
    uk_mesh *mesh = NULL;
    uk_surface *lin = NULL;
    uk_mel *mel = NULL;
    uk_excite *ex = NULL;
    uk_mesher_report rep;
    const size_t n = (size_t)(t_end() / c->dt + 0.5) + 1;
    double *t = calloc(n, sizeof *t), *rn = calloc(n, sizeof *rn), *ln = calloc(n, sizeof *ln),
           *rl = calloc(n, sizeof *rl), *ll = calloc(n, sizeof *ll), *th = calloc(n, sizeof *th);
    UK_CHECK(t && rn && ln && rl && ll && th, UK_ERR_NOMEM, "out of memory");

    /* forced run: meshing + MEL set-up + steps timed; the linear companion is not */
    double t0 = now_s();
    UK_CALL(load_scene(c, 1, &scene));
    UK_CALL(uk_mesher_build(scene, NULL, 1.0, &mesh, &rep));
    double wall = now_s() - t0;
    UK_CALL(uk_excite_create(scene, &ex));
    UK_CALL(uk_setup_surface(scene, mesh, &lin));
    size_t ir = nearest(lin, R, 0.0), il = nearest(lin, -R, 0.0);
    t0 = now_s();
    UK_CALL(uk_setup_mel(scene, mesh, NULL, &mel));
    wall += now_s() - t0;
    for (size_t k = 0; k < n; k++) {
        t[k] = k * c->dt;
        rl[k] = uk_surface_elevation(lin)[ir];
        ll[k] = uk_surface_elevation(lin)[il];
        rn[k] = uk_mel_wall_elevation(mel, 0.0);
        ln[k] = uk_mel_wall_elevation(mel, M_PI);
        if (k + 1 == n) break;
        UK_CALL(uk_surface_step(lin, t[k], c->dt, ex));
        t0 = now_s();
        UK_CALL(uk_mel_step(mel, t[k], c->dt, ex));
        wall += now_s() - t0;
    }
    o->wall = wall;
    o->nodes = mesh->n_nodes;
    o->tris = mesh->n_tris;
    UK_CALL(uk_theory_elevation(scene, R, 0.0, 20, n, t, th));
    errors(t, rn, th, n, o);
    if (series) {
        FILE *f = fopen(series, "w");
        UK_CHECK(f, UK_ERR_IO, "cannot write %s", series);
        fprintf(f, "t,right_nl,left_nl,right_lin,left_lin,theory_right\n");
        for (size_t k = 0; k < n; k++)
            fprintf(f, "%.4f,%.9e,%.9e,%.9e,%.9e,%.9e\n", t[k], rn[k], ln[k], rl[k], ll[k], th[k]);
        fclose(f);
    }
    if (fit) { /* the format of uk-bench-mel's series, for `uk-bench-mel --fit` */
        FILE *f = fopen(fit, "w");
        UK_CHECK(f, UK_ERR_IO, "cannot write %s", fit);
        fprintf(f, "t,A_lin,A_nl,S_nl\n");
        for (size_t k = 0; k < n; k++)
            fprintf(f, "%.4f,%.9e,%.9e,%.9e\n", t[k], 0.5 * (rl[k] - ll[k]), 0.5 * (rn[k] - ln[k]),
                    0.5 * (rn[k] + ln[k]));
        fclose(f);
    }
    uk_excite_destroy(&ex);
    uk_mel_destroy(&mel);
    uk_surface_destroy(&lin);
    uk_mesh_destroy(&mesh);
    uk_scene_destroy(&scene);

    /* small-amplitude free decay, both modes on one mesh */
    UK_CALL(load_scene(c, 0, &scene));
    UK_CALL(uk_mesher_build(scene, NULL, 1.0, &mesh, &rep));
    UK_CALL(uk_excite_create(scene, &ex));
    UK_CALL(uk_setup_surface(scene, mesh, &lin));
    UK_CALL(uk_setup_mel(scene, mesh, NULL, &mel));
    ir = nearest(lin, R, 0.0);
    double w1, k1 = uk_theory_j1prime_root(1) / R;
    UK_CALL(uk_theory_first_frequency(scene, &w1));
    UK_CALL(uk_surface_set_elevation(lin, first_mode, &k1));
    UK_CALL(uk_mel_set_elevation(mel, first_mode, &k1));
    size_t m = (size_t)(DECAY_PERIODS_NL * 2 * M_PI / w1 / c->dt) + 1;
    if (m > n) m = n;
    for (size_t k = 0; k < m; k++) {
        t[k] = k * c->dt;
        rl[k] = uk_surface_elevation(lin)[ir];
        rn[k] = uk_mel_wall_elevation(mel, 0.0);
        if (k + 1 == m) break;
        UK_CALL(uk_surface_step(lin, t[k], c->dt, ex));
        UK_CALL(uk_mel_step(mel, t[k], c->dt, ex));
    }
    double w = NAN, wl = NAN;
    if (uk_signal_frequency(t, rn, m, &w) != UK_OK || uk_signal_frequency(t, rl, m, &wl) != UK_OK)
        fprintf(stderr, "uk-accuracy-sloshing: free decay: %s\n", uk_error_message());
    o->freq_err = (w - w1) / w1;
    o->freq_err_lin = (wl - w1) / w1;
    uk_excite_destroy(&ex);
    uk_mel_destroy(&mel);
    uk_surface_destroy(&lin);
    uk_mesh_destroy(&mesh);
    uk_scene_destroy(&scene);
    free(t);
    free(rn);
    free(ln);
    free(rl);
    free(ll);
    free(th);
    return UK_OK;
}

static void print_header(void)
{
    printf("| mesh size (m) | surface size (m) | nodes | triangles | dt (s) | mode | max error 0-5 s | max error 0-10 s "
           "| frequency error | wall time (s) |\n");
    printf("|---|---|---|---|---|---|---|---|---|---|\n");
}

static void print_row(const config *c, const outcome *o)
{
    printf("| %g | %g | %zu | %zu | %g | %s | %.2f %% | %.2f %% | %+.3f %% | %.1f |\n", c->size, c->surface_size,
           o->nodes, o->tris, c->dt, c->nonlinear ? "nonlinear" : "linear", 100 * o->err5, 100 * o->err10,
           100 * o->freq_err, o->wall);
    fflush(stdout);
}

static int plot(const char *png, const config *cfg, const outcome *res, const int *have, size_t n)
{
    /* trade-off plot: error (0-10 s, 0-5 s) against wall time, one marker per run, one series per mode */
    double *x[2], *e10[2], *e5[2];
    size_t cnt[2] = {0, 0};
    for (int m = 0; m < 2; m++) {
        x[m] = malloc(n * sizeof(double));
        e10[m] = malloc(n * sizeof(double));
        e5[m] = malloc(n * sizeof(double));
        size_t *order = malloc(n * sizeof *order), k = 0;
        for (size_t i = 0; i < n; i++)
            if (have[i] && cfg[i].nonlinear == m) order[k++] = i;
        for (size_t i = 1; i < k; i++) /* sort by wall time */
            for (size_t j = i; j > 0 && res[order[j]].wall < res[order[j - 1]].wall; j--) {
                size_t tmp = order[j];
                order[j] = order[j - 1];
                order[j - 1] = tmp;
            }
        for (size_t i = 0; i < k; i++) {
            x[m][i] = res[order[i]].wall;
            e10[m][i] = 100 * fmax(res[order[i]].err10, 1e-6);
            e5[m][i] = 100 * fmax(res[order[i]].err5, 1e-6);
        }
        cnt[m] = k;
        free(order);
    }
    uk_plot_series curves[4];
    size_t nc = 0;
    if (cnt[0]) {
        curves[nc++] = (uk_plot_series){"linear, 0-10 s", cnt[0], x[0], e10[0], 0, 0, 1};
        curves[nc++] = (uk_plot_series){"linear, 0-5 s", cnt[0], x[0], e5[0], 0, 1, 1};
    }
    if (cnt[1]) {
        curves[nc++] = (uk_plot_series){"nonlinear, 0-10 s", cnt[1], x[1], e10[1], 1, 0, 1};
        curves[nc++] = (uk_plot_series){"nonlinear, 0-5 s", cnt[1], x[1], e5[1], 1, 1, 1};
    }
    uk_plot_axes axes = {1, 1};
    int rc = uk_plot_series_png(png, 1100, 650, "Seed validation case: accuracy against cost (error vs linear theory)",
                                "wall time of the 10 s run (s), 1 thread", "max |eta - eta_theory| / theory peak (%)",
                                &axes, curves, nc);
    for (int m = 0; m < 2; m++) {
        free(x[m]);
        free(e10[m]);
        free(e5[m]);
    }
    return rc;
}

static void path_of(char *buf, size_t cap, const char *dir, const char *stem, size_t i, const char *ext)
{
    snprintf(buf, cap, "%s/%s%zu.%s", dir, stem, i, ext);
}

static int run_rows(const char *dir, const size_t *idx, size_t n_idx)
{
    for (size_t q = 0; q < n_idx; q++) {
        size_t i = idx[q];
        const config *c = &full[i];
        outcome o = {0};
        char row[512], ser[512], fit[512];
        path_of(row, sizeof row, dir, "row", i, "txt");
        path_of(ser, sizeof ser, dir, "series", i, "csv");
        path_of(fit, sizeof fit, dir, "fit", i, "csv");
        int rc = c->nonlinear ? measure_nonlinear(c, &o, ser, fit) : measure_linear(c, &o);
        if (rc != UK_OK) {
            fprintf(stderr, "uk-accuracy-sloshing: row %zu: %s\n", i, uk_error_message());
            return 1;
        }
        FILE *f = fopen(row, "w");
        if (!f) {
            perror(row);
            return 1;
        }
        fprintf(f, "%zu %zu %.9e %.9e %.9e %.9e %.9e\n", o.nodes, o.tris, o.err5, o.err10, o.freq_err, o.wall,
                o.freq_err_lin);
        fclose(f);
        fprintf(stderr, "  row %zu (%g/%g, dt %g, %s): %.1f s\n", i, c->size, c->surface_size, c->dt,
                c->nonlinear ? "nonlinear" : "linear", o.wall);
    }
    return 0;
}

static int read_rows(const char *dir, outcome *res, int *have)
{
    int any = 0;
    for (size_t i = 0; i < N_FULL; i++) {
        char row[512];
        path_of(row, sizeof row, dir, "row", i, "txt");
        FILE *f = fopen(row, "r");
        have[i] = 0;
        if (!f) continue;
        outcome *o = &res[i];
        have[i] = fscanf(f, "%zu %zu %lf %lf %lf %lf %lf", &o->nodes, &o->tris, &o->err5, &o->err10, &o->freq_err,
                         &o->wall, &o->freq_err_lin) == 7;
        any |= have[i];
        fclose(f);
    }
    return any;
}

static int report(const char *dir, const char *png)
{
    outcome res[N_FULL];
    int have[N_FULL];
    if (!read_rows(dir, res, have)) {
        fprintf(stderr, "uk-accuracy-sloshing: no rows in %s\n", dir);
        return 1;
    }
    print_header();
    for (size_t i = 0; i < N_FULL; i++)
        if (have[i]) print_row(&full[i], &res[i]);
    if (plot(png, full, res, have, N_FULL) != UK_OK) {
        fprintf(stderr, "uk-accuracy-sloshing: %s\n", uk_error_message());
        return 1;
    }
    return 0;
}

/* ---- nonlinear analysis ------------------------------------------------ */

typedef struct {
    size_t n;
    double dt;
    double *t, *rn, *ln, *rl, *ll, *th;
} series;

static int read_series(const char *path, series *s)
{
    FILE *f = fopen(path, "r");
    if (!f) return 0;
    size_t cap = 4096;
    memset(s, 0, sizeof *s);
    s->t = malloc(cap * sizeof(double));
    s->rn = malloc(cap * sizeof(double));
    s->ln = malloc(cap * sizeof(double));
    s->rl = malloc(cap * sizeof(double));
    s->ll = malloc(cap * sizeof(double));
    s->th = malloc(cap * sizeof(double));
    char line[512];
    if (!fgets(line, sizeof line, f)) {
        fclose(f);
        return 0;
    }
    while (s->n < cap && fgets(line, sizeof line, f)) {
        size_t k = s->n;
        if (sscanf(line, "%lf,%lf,%lf,%lf,%lf,%lf", &s->t[k], &s->rn[k], &s->ln[k], &s->rl[k], &s->ll[k], &s->th[k]) !=
            6)
            break;
        s->n++;
    }
    fclose(f);
    s->dt = s->n > 1 ? s->t[1] - s->t[0] : 0;
    return s->n > 1;
}

static void free_series(series *s)
{
    free(s->t);
    free(s->rn);
    free(s->ln);
    free(s->rl);
    free(s->ll);
    free(s->th);
}

enum { Q_D, Q_S, Q_ANL, Q_ALIN, Q_RNL, Q_RDIFF };
/* quantity q of series s at sample k */
static double qty(const series *s, int q, size_t k)
{
    double an = 0.5 * (s->rn[k] - s->ln[k]), al = 0.5 * (s->rl[k] - s->ll[k]);
    switch (q) {
    case Q_D: return an - al;
    case Q_S: return 0.5 * (s->rn[k] + s->ln[k]);
    case Q_ANL: return an;
    case Q_ALIN: return al;
    case Q_RNL: return s->rn[k];
    default: return s->rn[k] - s->rl[k];
    }
}

static double qmax(const series *s, int q, double t_end)
{
    double m = 0;
    for (size_t k = 0; k < s->n && s->t[k] <= t_end + 1e-9; k++) m = fmax(m, fabs(qty(s, q, k)));
    return m;
}

/* max over the common sample times (t <= t_end) of |q_a - q_b| */
static double qdiff(const series *a, const series *b, int q, double t_end)
{
    double m = 0;
    for (size_t k = 0; k < b->n && b->t[k] <= t_end + 1e-9; k++) {
        double f = b->t[k] / a->dt;
        long j = lround(f);
        if (fabs(f - j) > 1e-6 || j < 0 || (size_t)j >= a->n) continue;
        m = fmax(m, fabs(qty(a, q, (size_t)j) - qty(b, q, k)));
    }
    return m;
}

static double theory_peak(const series *s)
{
    double m = 0;
    for (size_t k = 0; k < s->n; k++) m = fmax(m, fabs(s->th[k]));
    return m;
}

static int nonlinear_tables(const char *dir)
{
    outcome res[N_FULL];
    int have[N_FULL];
    read_rows(dir, res, have);
    series ser[N_FULL];
    int hs[N_FULL];
    size_t chain[N_FULL], nch = 0; /* dt 0.02 nonlinear rows, coarse to fine (by node count) */
    for (size_t i = 0; i < N_FULL; i++) {
        char p[512];
        path_of(p, sizeof p, dir, "series", i, "csv");
        hs[i] = full[i].nonlinear && read_series(p, &ser[i]);
        if (hs[i] && fabs(full[i].dt - 0.02) < 1e-12 && have[i]) chain[nch++] = i;
    }
    for (size_t i = 1; i < nch; i++)
        for (size_t j = i; j > 0 && res[chain[j]].nodes < res[chain[j - 1]].nodes; j--) {
            size_t tmp = chain[j];
            chain[j] = chain[j - 1];
            chain[j - 1] = tmp;
        }
    const double k1 = uk_theory_j1prime_root(1) / R;

    printf("Nonlinear effects per resolution (0-10 s; A = (right - left)/2, S = (right + left)/2 at the wall, "
           "D = A_nl - A_lin with A_lin the same mesh's linear run; %% of the theory's peak %.2f mm). "
           "*freq. error lin* is the same mesh's linear mode with the same 4-period estimator.\n\n",
           nch ? 1e3 * theory_peak(&ser[chain[0]]) : 0.0);
    printf("| mesh / surface size (m) | nodes | dt (s) | max\\|S\\| | mean S, 5-10 s (mm) | max\\|D\\| 0-3 s | "
           "max\\|D\\| 0-10 s | max\\|A_lin - theory\\| 0-10 s | max\\|A_nl - theory\\| 0-10 s | freq. error nl | "
           "freq. error lin |\n");
    printf("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n");
    for (size_t i = 0; i < N_FULL; i++) {
        if (!hs[i] || !have[i]) continue;
        series *s = &ser[i];
        double pk = theory_peak(s), sm = 0, ea = 0, el = 0;
        size_t nm = 0;
        for (size_t k = 0; k < s->n; k++) {
            if (s->t[k] >= 5.0 - 1e-9) sm += qty(s, Q_S, k), nm++;
            ea = fmax(ea, fabs(qty(s, Q_ANL, k) - s->th[k]));
            el = fmax(el, fabs(qty(s, Q_ALIN, k) - s->th[k]));
        }
        printf("| %g / %g | %zu | %g | %.2f %% | %+.3f | %.2f %% | %.2f %% | %.2f %% | %.2f %% | %+.3f %% | %+.3f %% |\n",
               full[i].size, full[i].surface_size, res[i].nodes, full[i].dt, 100 * qmax(s, Q_S, 10) / pk,
               nm ? 1e3 * sm / nm : 0.0, 100 * qmax(s, Q_D, 3) / pk, 100 * qmax(s, Q_D, 10) / pk, 100 * el / pk,
               100 * ea / pk, 100 * res[i].freq_err, 100 * res[i].freq_err_lin);
    }
    (void)k1;

    if (nch >= 2) {
        printf("\nPoint-by-point convergence over 0-10 s between successive resolutions (dt 0.02): max over the "
               "common sample times of the difference, relative to the finer run's max of the same quantity, and in "
               "brackets relative to the theory's peak; *ratio* = this pair's max difference over the previous "
               "pair's (< 1: converging).\n\n");
        printf("| coarser | finer | D = A_nl - A_lin | ratio | S | ratio | A_nl alone | A_lin alone |\n"
               "|---|---|---:|---:|---:|---:|---:|---:|\n");
        double prev_d = NAN, prev_s = NAN;
        for (size_t p = 0; p + 1 < nch; p++) {
            series *a = &ser[chain[p]], *b = &ser[chain[p + 1]];
            double pk = theory_peak(b);
            double ad = qdiff(a, b, Q_D, 10), as = qdiff(a, b, Q_S, 10);
            double dan = qdiff(a, b, Q_ANL, 10), dal = qdiff(a, b, Q_ALIN, 10);
            char rd[32] = "", rs[32] = "";
            if (isfinite(prev_d)) snprintf(rd, sizeof rd, "%.2f", ad / prev_d);
            if (isfinite(prev_s)) snprintf(rs, sizeof rs, "%.2f", as / prev_s);
            printf("| %g / %g | %g / %g | %.1f %% (%.2f %%) | %s | %.1f %% (%.2f %%) | %s | %.1f %% (%.2f %%) | "
                   "%.1f %% (%.2f %%) |\n",
                   full[chain[p]].size, full[chain[p]].surface_size, full[chain[p + 1]].size,
                   full[chain[p + 1]].surface_size, 100 * ad / qmax(b, Q_D, 10), 100 * ad / pk, rd,
                   100 * as / qmax(b, Q_S, 10), 100 * as / pk, rs, 100 * dan / qmax(b, Q_ANL, 10), 100 * dan / pk,
                   100 * dal / qmax(b, Q_ALIN, 10), 100 * dal / pk);
            prev_d = ad;
            prev_s = as;
        }
    }
    /* time-step pairs: same sizes, different dt */
    int first = 1;
    for (size_t i = 0; i < N_FULL; i++)
        for (size_t j = 0; j < N_FULL; j++) {
            if (i == j || !hs[i] || !hs[j] || full[i].size != full[j].size ||
                full[i].surface_size != full[j].surface_size || !(full[i].dt > full[j].dt))
                continue;
            if (first) {
                printf("\nTime step (same mesh): max difference over 0-10 s relative to the smaller step's max.\n\n"
                       "| mesh / surface size (m) | dt pair (s) | D | S | A_nl | right wall nl |\n"
                       "|---|---|---:|---:|---:|---:|\n");
                first = 0;
            }
            series *a = &ser[i], *b = &ser[j];
            printf("| %g / %g | %g vs %g | %.2f %% | %.2f %% | %.3f %% | %.3f %% |\n", full[i].size, full[i].surface_size,
                   full[i].dt, full[j].dt, 100 * qdiff(a, b, Q_D, 10) / qmax(b, Q_D, 10),
                   100 * qdiff(a, b, Q_S, 10) / qmax(b, Q_S, 10), 100 * qdiff(a, b, Q_ANL, 10) / qmax(b, Q_ANL, 10),
                   100 * qdiff(a, b, Q_RNL, 10) / qmax(b, Q_RNL, 10));
        }
    for (size_t i = 0; i < N_FULL; i++)
        if (hs[i]) free_series(&ser[i]);
    return 0;
}

/* seconds per MEL step at each nonlinear resolution (2 steps after set-up) */
static int cost(void)
{
    printf("| mesh / surface size (m) | nodes | surface nodes | set-up (s) | s per step | assembly per step (s) | "
           "factorisation per step (s) | 500 steps (min) |\n|---|---:|---:|---:|---:|---:|---:|---:|\n");
    static const double sizes[][2] = {{0.12, 0.12}, {0.12, 0.06}, {0.08, 0.04}, {0.06, 0.03}};
    for (size_t i = 0; i < sizeof sizes / sizeof sizes[0]; i++) {
        config c = {sizes[i][0], sizes[i][1], 0.02, 1};
        uk_scene *scene = NULL;
        uk_mesh *mesh = NULL;
        uk_mel *mel = NULL;
        uk_excite *ex = NULL;
        uk_mesher_report rep;
        if (load_scene(&c, 1, &scene) != UK_OK || uk_mesher_build(scene, NULL, 1.0, &mesh, &rep) != UK_OK ||
            uk_excite_create(scene, &ex) != UK_OK) {
            fprintf(stderr, "uk-accuracy-sloshing: %s\n", uk_error_message());
            return 1;
        }
        double t0 = now_s();
        if (uk_setup_mel(scene, mesh, NULL, &mel) != UK_OK) {
            fprintf(stderr, "uk-accuracy-sloshing: %s\n", uk_error_message());
            return 1;
        }
        double setup = now_s() - t0;
        uk_surface_counters c0 = *uk_mel_counters_get(mel);
        const int steps = 2;
        t0 = now_s();
        for (int k = 0; k < steps; k++)
            if (uk_mel_step(mel, k * c.dt, c.dt, ex) != UK_OK) {
                fprintf(stderr, "uk-accuracy-sloshing: %s\n", uk_error_message());
                return 1;
            }
        double per = (now_s() - t0) / steps;
        const uk_surface_counters *c1 = uk_mel_counters_get(mel);
        printf("| %g / %g | %zu | %zu | %.2f | %.3f | %.3f | %.3f | %.1f |\n", c.size, c.surface_size, mesh->n_nodes,
               uk_mel_count(mel), setup, per, (c1->assembly_s - c0.assembly_s) / steps,
               (c1->factor_s - c0.factor_s) / steps, 500 * per / 60);
        fflush(stdout);
        uk_excite_destroy(&ex);
        uk_mel_destroy(&mel);
        uk_mesh_destroy(&mesh);
        uk_scene_destroy(&scene);
    }
    return 0;
}

int main(int argc, char **argv)
{
    if (argc < 2) {
        fprintf(stderr, "usage: uk-accuracy-sloshing PNG [--quick] | list | run DIR [I...] | report DIR PNG | "
                        "nonlinear DIR | cost\n");
        return 2;
    }
    {
        /* the liquid models create their BEM plans with the global research settings */
        uk_bem_research research;
        uk_bem_research_default(&research);
        if (uk_verify_research_env(&research) != UK_OK) {
            fprintf(stderr, "uk-accuracy-sloshing: %s\n", uk_error_message());
            return 2;
        }
        uk_bem_research_set_global(&research);
    }
    if (strcmp(argv[1], "list") == 0) {
        for (size_t i = 0; i < N_FULL; i++)
            printf("%zu %g %g %g %s\n", i, full[i].size, full[i].surface_size, full[i].dt,
                   full[i].nonlinear ? "nonlinear" : "linear");
        return 0;
    }
    if (strcmp(argv[1], "cost") == 0) return cost();
    if (strcmp(argv[1], "nonlinear") == 0 && argc >= 3) return nonlinear_tables(argv[2]);
    if (strcmp(argv[1], "report") == 0 && argc >= 4) return report(argv[2], argv[3]);
    if (strcmp(argv[1], "run") == 0 && argc >= 3) {
        size_t idx[N_FULL], n = 0;
        for (int a = 3; a < argc && n < N_FULL; a++) {
            long v = strtol(argv[a], NULL, 10);
            if (v < 0 || (size_t)v >= N_FULL) {
                fprintf(stderr, "uk-accuracy-sloshing: no row %s\n", argv[a]);
                return 2;
            }
            idx[n++] = (size_t)v;
        }
        if (n == 0)
            for (size_t i = 0; i < N_FULL; i++) idx[n++] = i;
        return run_rows(argv[2], idx, n);
    }
    /* PNG [--quick]: every row in this process */
    int quick = argc > 2 && strcmp(argv[2], "--quick") == 0;
    const config *list = quick ? short_list : full;
    size_t n = quick ? sizeof short_list / sizeof short_list[0] : N_FULL;
    outcome *res = calloc(n, sizeof *res);
    int *have = calloc(n, sizeof *have);
    print_header();
    for (size_t i = 0; i < n; i++) {
        int rc = list[i].nonlinear ? measure_nonlinear(&list[i], &res[i], NULL, NULL) : measure_linear(&list[i], &res[i]);
        if (rc != UK_OK) {
            fprintf(stderr, "uk-accuracy-sloshing: %s\n", uk_error_message());
            return 1;
        }
        have[i] = 1;
        print_row(&list[i], &res[i]);
    }
    if (plot(argv[1], list, res, have, n) != UK_OK) {
        fprintf(stderr, "uk-accuracy-sloshing: %s\n", uk_error_message());
        return 1;
    }
    free(res);
    free(have);
    return 0;
}
