/* uk-accuracy-sloshing — what accuracy costs in time on the seed validation
 * case (R 0.5 m, depth 0.6 m, 0.00515 g at 0.875 Hz): for each mesh size and
 * time step, the error of the right-wall elevation against linear theory over
 * 0-5 s and 0-10 s, the first-mode frequency error from a free-decay run, and
 * the wall time of the 10 s run (meshing, assembly, factorisation and steps).
 * Writes a markdown table (stdout) and a PNG of error against wall time.
 * Usage: uk-accuracy-sloshing PNG [--quick]
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "uk_error.h"
#include "uk_excite.h"
#include "uk_mesher.h"
#include "uk_plot.h"
#include "uk_scene.h"
#include "uk_signal.h"
#include "uk_surface.h"
#include "uk_theory.h"

typedef struct {
    double size, surface_size, dt;
} config;

typedef struct {
    size_t nodes, tris;
    double err5, err10, freq_err, wall;
} outcome;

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

/* Build scene + mesh + surface; *probe = surface node at (R, 0). */
static int prepare(const config *c, int excited, uk_scene **scene, uk_mesh **mesh, uk_surface **surf, size_t *probe)
{
    char text[1024];
    snprintf(text, sizeof text,
             "tank: {shape: cylinder, radius: 0.5, liquid_depth: 0.6, height: 1.0}\n"
             "mesh: {size: %.17g, surface_size: %.17g}\n%s"
             "time: {end: 10, step: %.17g}\n",
             c->size, c->surface_size,
             excited ? "excitation: {type: sine, axis: x, amplitude: 0.050522, frequency: 0.875}\n" : "", c->dt);
    uk_mesher_report rep;
    UK_CALL(uk_scene_load_text(text, "accuracy.yaml", ".", scene));
    UK_CALL(uk_mesher_build(*scene, NULL, 1.0, mesh, &rep));
    UK_CALL(uk_surface_create(*scene, *mesh, surf));
    const double *x = uk_surface_positions(*surf);
    double best = INFINITY;
    for (size_t i = 0; i < uk_surface_count(*surf); i++) {
        double d = hypot(x[3 * i] - 0.5, x[3 * i + 1]);
        if (d < best) {
            best = d;
            *probe = i;
        }
    }
    return UK_OK;
}

static void release(uk_scene **scene, uk_mesh **mesh, uk_surface **surf)
{
    uk_surface_destroy(surf);
    uk_mesh_destroy(mesh);
    uk_scene_destroy(scene);
}

static int measure(const config *c, outcome *o)
{
    uk_scene *scene = NULL;
    uk_mesh *mesh = NULL;
    uk_surface *surf = NULL;
    uk_excite *ex = NULL;
    size_t probe = 0;
    const size_t n = (size_t)(10.0 / c->dt + 0.5) + 1;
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
    UK_CALL(uk_theory_elevation(scene, 0.5, 0.0, 20, n, t, th));
    double peak = 0.0, e5 = 0.0, e10 = 0.0;
    for (size_t k = 0; k < n; k++) {
        peak = fmax(peak, fabs(th[k]));
        double e = fabs(y[k] - th[k]);
        if (t[k] <= 5.0 + 1e-9) e5 = fmax(e5, e);
        e10 = fmax(e10, e);
    }
    o->err5 = e5 / peak;
    o->err10 = e10 / peak;
    uk_excite_destroy(&ex);
    release(&scene, &mesh, &surf);

    /* free decay of the first mode, 10 periods */
    UK_CALL(prepare(c, 0, &scene, &mesh, &surf, &probe));
    UK_CALL(uk_excite_create(scene, &ex));
    double w1, k1 = uk_theory_j1prime_root(1) / 0.5;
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
    uk_excite_destroy(&ex);
    release(&scene, &mesh, &surf);
    free(t);
    free(y);
    free(th);
    return UK_OK;
}

int main(int argc, char **argv)
{
    if (argc < 2) {
        fprintf(stderr, "usage: uk-accuracy-sloshing PNG [--quick]\n");
        return 2;
    }
    int quick = argc > 2 && strcmp(argv[2], "--quick") == 0;
    static const config full[] = {
        {0.12, 0.12, 0.01}, {0.08, 0.08, 0.01}, {0.06, 0.06, 0.01}, {0.06, 0.04, 0.01}, {0.06, 0.03, 0.01},
        {0.06, 0.03, 0.02}, {0.06, 0.03, 0.005}, {0.05, 0.025, 0.01}, {0.04, 0.02, 0.01},
    };
    static const config short_list[] = {{0.12, 0.12, 0.01}, {0.06, 0.03, 0.01}};
    const config *list = quick ? short_list : full;
    size_t n = quick ? sizeof short_list / sizeof short_list[0] : sizeof full / sizeof full[0];
    outcome *res = calloc(n, sizeof *res);

    printf("| mesh size (m) | surface size (m) | nodes | triangles | dt (s) | mode | max error 0-5 s | max error 0-10 s "
           "| frequency error | wall time (s) |\n");
    printf("|---|---|---|---|---|---|---|---|---|---|\n");
    for (size_t i = 0; i < n; i++) {
        if (measure(&list[i], &res[i]) != UK_OK) {
            fprintf(stderr, "uk-accuracy-sloshing: %s\n", uk_error_message());
            return 1;
        }
        printf("| %g | %g | %zu | %zu | %g | linear | %.2f %% | %.2f %% | %+.3f %% | %.1f |\n", list[i].size,
               list[i].surface_size, res[i].nodes, res[i].tris, list[i].dt, 100 * res[i].err5, 100 * res[i].err10,
               100 * res[i].freq_err, res[i].wall);
        fflush(stdout);
    }

    /* trade-off plot: error (0-10 s) against wall time, one marker per run */
    double *x = malloc(n * sizeof *x), *e10 = malloc(n * sizeof *e10), *e5 = malloc(n * sizeof *e5);
    size_t *order = malloc(n * sizeof *order);
    for (size_t i = 0; i < n; i++) order[i] = i;
    for (size_t i = 1; i < n; i++) /* sort by wall time */
        for (size_t j = i; j > 0 && res[order[j]].wall < res[order[j - 1]].wall; j--) {
            size_t tmp = order[j];
            order[j] = order[j - 1];
            order[j - 1] = tmp;
        }
    for (size_t i = 0; i < n; i++) {
        x[i] = res[order[i]].wall;
        e10[i] = 100 * fmax(res[order[i]].err10, 1e-6);
        e5[i] = 100 * fmax(res[order[i]].err5, 1e-6);
    }
    uk_plot_series curves[2] = {{"max error 0-10 s", n, x, e10, 0, 0, 1}, {"max error 0-5 s", n, x, e5, 1, 1, 1}};
    uk_plot_axes axes = {1, 1};
    if (uk_plot_series_png(argv[1], 1100, 650, "Seed validation case: accuracy against cost (linear mode)",
                           "wall time of the 10 s run (s)", "max |eta - eta_theory| / theory peak (%)", &axes,
                           curves, 2) != UK_OK) {
        fprintf(stderr, "uk-accuracy-sloshing: %s\n", uk_error_message());
        return 1;
    }
    free(x);
    free(e10);
    free(e5);
    free(order);
    free(res);
    return 0;
}
