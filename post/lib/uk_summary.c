#include "uk_summary.h"
#include "uk_summary_impl.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "uk_csv.h"
#include "uk_error.h"
#include "uk_excite.h"
#include "uk_fs.h"
#include "uk_loads.h"
#include "uk_plot.h"
#include "uk_results.h"
#include "uk_setup.h"
#include "uk_spectrum.h"
#include "uk_surface.h"
#include "uk_theory.h"

enum { N_FREQ = 6, N_PERIODS = 200, N_COMP = 2, N_ZETA = 2 };
static const double ZETAS[N_ZETA] = {0.005, 0.01}; /* the spectra's damping ratios */
#define T_MIN 0.1                                  /* s, the spectra's period range */
#define T_MAX 20.0
#define API_SA_DAMPING 0.005 /* API 650 E.4.6.1 and EN 1998-4 A.3.2: the convective response at 0.5 % */

typedef struct {
    const uk_summary_input *in;
    const char *dir;
    uk_note_fn notify;
    void *ctx;
    /* probes: max and min of each column */
    uk_peak *probe_max, *probe_min;
    /* the wall contact line */
    size_t n_contact;
    uk_peak cl_max, cl_min;
    size_t cl_max_node, cl_min_node;
    /* periods */
    size_t n_freq;
    double omega[N_FREQ]; /* rad/s ascending */
    const char *period_source;
    double omega_limp; /* rad/s, the first frequency with the roof as a limp membrane (0: none) */
    double omega_bare; /* rad/s, the bare tank's first frequency, the code estimates' (0: none) */
    /* the input */
    int comp_present[N_COMP];
    double periods[N_PERIODS];
    uk_spectrum_point spec[N_COMP][N_ZETA][N_PERIODS];
    int have_spectra;
    /* code estimates (cylinder) */
    int have_estimates;
    int comp; /* the horizontal component they use */
    double sim_peak, ks, tc, af, delta_s, sa_t1, d_ec8, zeta1, sv_t1, d_linear, coef_linear;
    /* loads */
    int have_loads, have_theory_shear;
    uk_peak shear, moment, moment_wall, shear_theory;
    uk_summary_roof roof;
} summary;

int uk_summary_has_series(const uk_h5io_reader *rd, const char *name)
{
    for (size_t i = 0; i < uk_h5io_reader_series_count(rd); i++)
        if (strcmp(uk_h5io_reader_series_name(rd, i), name) == 0) return 1;
    return 0;
}

static void tell(const summary *s, const char *path, const char *fmt, ...) __attribute__((format(printf, 3, 4)));
static void tell(const summary *s, const char *path, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    uk_note_v(s->notify, s->ctx, path, fmt, ap);
    va_end(ap);
}

/* ---- wave heights: probes and the wall contact line ------------------------------------ */

static int wave_peaks(summary *s)
{
    const uk_summary_input *in = s->in;
    const uk_mesh *m = in->mesh;
    size_t T = in->records, N = m->n_nodes;
    int status = UK_OK;
    unsigned char *mark = NULL;
    size_t *cl = NULL;
    double *eta = NULL;
    if (in->probes && in->n_probes) {
        UK_CHECK((s->probe_max = calloc(in->n_probes, sizeof *s->probe_max)) &&
                     (s->probe_min = calloc(in->n_probes, sizeof *s->probe_min)),
                 UK_ERR_NOMEM, "out of memory");
        for (size_t i = 0; i < in->n_probes; i++)
            for (size_t k = 0; k < T; k++) {
                peak_max(&s->probe_max[i], in->probes[i * T + k], in->t[k]);
                peak_min(&s->probe_min[i], in->probes[i * T + k], in->t[k]);
            }
    }
    if (!uk_summary_has_series(in->rd, UK_RESULTS_ETA)) return UK_OK;
    /* contact line: nodes of a surface triangle that are also nodes of a wall triangle */
    UK_CHECK_GOTO((mark = calloc(N ? N : 1, 1)) && (cl = malloc((N ? N : 1) * sizeof *cl)) &&
                      (eta = malloc((N ? N : 1) * sizeof *eta)),
                  UK_ERR_NOMEM, "out of memory");
    for (size_t t = 0; t < m->n_tris; t++)
        if (m->tags[t] == UK_TAG_WALL)
            for (int k = 0; k < 3; k++) mark[m->tris[3 * t + k]] |= 1;
    for (size_t t = 0; t < m->n_tris; t++)
        if (m->tags[t] == UK_TAG_SURFACE)
            for (int k = 0; k < 3; k++) mark[m->tris[3 * t + k]] |= 2;
    for (size_t v = 0; v < N; v++)
        if (mark[v] == 3) cl[s->n_contact++] = v;
    for (size_t k = 0; k < T && s->n_contact; k++) {
        UK_CALL_GOTO(uk_h5io_reader_read(in->rd, UK_RESULTS_ETA, k, eta, N));
        for (size_t i = 0; i < s->n_contact; i++) {
            peak_max_at(&s->cl_max, &s->cl_max_node, cl[i], eta[cl[i]], in->t[k]);
            peak_min_at(&s->cl_min, &s->cl_min_node, cl[i], eta[cl[i]], in->t[k]);
        }
    }
cleanup:
    free(mark);
    free(cl);
    free(eta);
    return status;
}

/* ---- sloshing periods -------------------------------------------------------------------- */

/* The roofed mesh for the loaded-surface eigenproblem: the roof's wetted
 * bottom (|n_z| > 1/2) becomes surface carrying the roof's mass, its edge a
 * fixed wall (the roof's sway left out).  Each particle's mass goes to the
 * bottom triangle under it, shared by its barycentric weights (the nearest
 * bottom node when it lies over none); node masses over node areas (a third
 * of each bottom triangle's horizontal area) give areal_mass [n_nodes]. */
static int roof_loaded_mesh(const uk_mesh *mesh, const uk_roof *roof, double density, uk_mesh **out,
                            double **areal_mass)
{
    int status = UK_OK;
    uk_mesh *m = NULL;
    const size_t N = mesh->n_nodes;
    double *area = calloc(N, sizeof *area), *mass = calloc(N, sizeof *mass);
    *areal_mass = NULL;
    UK_CHECK_GOTO(area && mass, UK_ERR_NOMEM, "out of memory");
    UK_CALL_GOTO(uk_mesh_copy(mesh, &m));
    for (size_t t = 0; t < mesh->n_tris; t++) {
        if (mesh->tags[t] != UK_TAG_ROOF) continue;
        double n[3], a;
        uk_mesh_triangle_normal(mesh, t, n, &a);
        int bottom = fabs(n[2]) > 0.5;
        m->tags[t] = bottom ? UK_TAG_SURFACE : UK_TAG_WALL;
        for (int k = 0; bottom && k < 3; k++) area[mesh->tris[3 * t + k]] += a * fabs(n[2]) / 3.0;
    }
    for (size_t i = 0; i < roof->n; i++) {
        const double px = roof->positions[3 * i], py = roof->positions[3 * i + 1];
        const double mi = uk_roof_particle_mass(density, roof->radii[i]);
        int placed = 0;
        for (size_t t = 0; t < mesh->n_tris && !placed; t++) {
            if (mesh->tags[t] != UK_TAG_ROOF || m->tags[t] != UK_TAG_SURFACE) continue;
            const int32_t *v = mesh->tris + 3 * t;
            const double *a = mesh->nodes + 3 * v[0], *b = mesh->nodes + 3 * v[1], *c = mesh->nodes + 3 * v[2];
            double det = (b[0] - a[0]) * (c[1] - a[1]) - (c[0] - a[0]) * (b[1] - a[1]);
            if (det == 0.0) continue;
            double l1 = ((px - a[0]) * (c[1] - a[1]) - (c[0] - a[0]) * (py - a[1])) / det;
            double l2 = ((b[0] - a[0]) * (py - a[1]) - (px - a[0]) * (b[1] - a[1])) / det, l0 = 1.0 - l1 - l2;
            const double eps = -1e-12;
            if (l0 < eps || l1 < eps || l2 < eps) continue;
            mass[v[0]] += mi * l0;
            mass[v[1]] += mi * l1;
            mass[v[2]] += mi * l2;
            placed = 1;
        }
        if (placed) continue;
        size_t best = N;
        double d_best = INFINITY;
        for (size_t j = 0; j < N; j++) {
            if (area[j] <= 0.0) continue;
            double dx = mesh->nodes[3 * j] - px, dy = mesh->nodes[3 * j + 1] - py, d = dx * dx + dy * dy;
            if (d < d_best) d_best = d, best = j;
        }
        UK_CHECK_GOTO(best < N, UK_ERR_INPUT, "the roof triangles have no bottom to carry the roof's mass");
        mass[best] += mi;
    }
    for (size_t j = 0; j < N; j++) mass[j] = area[j] > 0.0 ? mass[j] / area[j] : 0.0;
    *out = m;
    m = NULL;
    *areal_mass = mass;
    mass = NULL;
cleanup:
    uk_mesh_destroy(&m);
    free(area);
    free(mass);
    return status;
}

/* The lowest frequencies of the BEM surface, with the roof's mass on it when
 * there is a roof (uk_surface_frequencies_loaded). */
static int bem_frequencies(summary *s, int roofed)
{
    const uk_summary_input *in = s->in;
    int status = UK_OK;
    uk_mesh *loaded = NULL;
    uk_surface *surf = NULL;
    double *node_mass = NULL, *surface_mass = NULL;
    if (roofed) UK_CALL_GOTO(roof_loaded_mesh(in->mesh, in->roof, in->scene->roof.density, &loaded, &node_mass));
    UK_CALL_GOTO(uk_setup_surface(in->scene, roofed ? loaded : in->mesh, &surf));
    if (roofed) {
        /* the surface nodes are copies of mesh nodes: the areal mass of the node at the same place */
        const size_t ns = uk_surface_count(surf);
        const double *xs = uk_surface_positions(surf);
        UK_CHECK_GOTO((surface_mass = calloc(ns, sizeof *surface_mass)) != NULL, UK_ERR_NOMEM, "out of memory");
        for (size_t k = 0; k < ns; k++)
            for (size_t j = 0; j < loaded->n_nodes; j++) {
                const double *x = loaded->nodes + 3 * j;
                if (x[0] == xs[3 * k] && x[1] == xs[3 * k + 1] && x[2] == xs[3 * k + 2]) {
                    surface_mass[k] = node_mass[j];
                    break;
                }
            }
    }
    UK_CALL_GOTO(uk_surface_frequencies_loaded(surf, surface_mass, N_FREQ, s->omega, &s->n_freq));
    s->period_source = roofed ? "BEM: eigenvalues of the discrete linear surface operator with the roof's mass on "
                                "its wetted bottom (its stiffness and sway left out)"
                              : "BEM: eigenvalues of the discrete linear surface operator";
cleanup:
    uk_surface_destroy(&surf);
    uk_mesh_destroy(&loaded);
    free(node_mass);
    free(surface_mass);
    if (status != UK_OK) return uk_error_prefix("%s: the sloshing periods from the BEM", in->path);
    return UK_OK;
}

static int sloshing_periods(summary *s)
{
    const uk_summary_input *in = s->in;
    const uk_scene *sc = in->scene;
    int roof_tris = 0, surface_tris = 0;
    for (size_t t = 0; t < in->mesh->n_tris; t++) {
        roof_tris += in->mesh->tags[t] == UK_TAG_ROOF;
        surface_tris += in->mesh->tags[t] == UK_TAG_SURFACE;
    }
    if (sc->fluid == UK_FLUID_BEM && (surface_tris || roof_tris) && (!roof_tris || in->roof))
        UK_CALL(bem_frequencies(s, roof_tris > 0));
    if (s->n_freq && !roof_tris) s->omega_bare = s->omega[0];
    if (sc->tank.shape == UK_TANK_CYLINDER || sc->tank.shape == UK_TANK_BOX) {
        if (!s->omega_bare) UK_CALL(uk_theory_first_frequency(sc, &s->omega_bare));
        if (!s->n_freq) {
            s->omega[0] = s->omega_bare;
            s->n_freq = 1;
            s->period_source = roof_tris ? "linear theory of the bare tank (the roof left out)" : "linear theory";
        }
        const uk_roof *r = in->roof;
        if (r && r->footprint_area > 0 && sc->tank.liquid_depth > r->draft) {
            /* the roof as a limp membrane of its areal mass over the footprint (docs/coupling.md, section 9) */
            uk_theory_roof lr = {sc->tank.shape, sc->tank.shape == UK_TANK_CYLINDER ? sc->tank.radius : sc->tank.length,
                                 sc->tank.liquid_depth - r->draft, sc->roof.rim_gap, r->mass / r->footprint_area,
                                 sc->liquid.density, sc->gravity, 80};
            if (uk_theory_roof_frequency(&lr, &s->omega_limp) != UK_OK)
                return uk_error_prefix("%s: the limp-roof period", in->path);
        }
    }
    return UK_OK;
}

/* ---- response spectra and the code estimates ---------------------------------------------- */

static const char *comp_name[N_COMP] = {"x", "y"};

static int spectra(summary *s)
{
    const uk_summary_input *in = s->in;
    const uk_scene *sc = in->scene;
    if (sc->excitation.type == UK_EXCITE_NONE) return UK_OK;
    int status = UK_OK;
    uk_excite *ex = NULL;
    double *a[N_COMP] = {NULL, NULL};
    const double *cols[1 + N_COMP * N_ZETA * 2];
    const char *names[1 + N_COMP * N_ZETA * 2], *units[1 + N_COMP * N_ZETA * 2];
    char labels[N_COMP * N_ZETA * 2][32];
    double *data = NULL, *xs[N_COMP] = {NULL, NULL};
    status = uk_excite_create(sc, &ex);
    if (status != UK_OK) return uk_error_prefix("%s: the excitation for the response spectra", in->path);
    /* the input on a grid of at most 1 ms and a tenth of the run's step (docs/post.md) */
    /* the step the run took when the scene leaves it to the plan (time.step 0 gave h = 0: no spectra) */
    const double step = sc->time.step > 0.0 ? sc->time.step : uk_h5io_reader_time_step(in->rd);
    double t_end = sc->time.end, h = step > 0.0 ? fmin(step / 10.0, 1e-3) : 1e-3;
    size_t n = (size_t)floor(t_end / h) + 1;
    if (n < 2) n = 2;
    UK_CHECK_GOTO((a[0] = malloc(n * sizeof(double))) && (a[1] = malloc(n * sizeof(double))), UK_ERR_NOMEM,
                  "out of memory");
    for (size_t i = 0; i < n; i++) {
        double acc[3];
        uk_excite_eval(ex, (double)i * h, acc);
        a[0][i] = acc[0];
        a[1][i] = acc[1];
        if (acc[0] != 0.0) s->comp_present[0] = 1;
        if (acc[1] != 0.0) s->comp_present[1] = 1;
    }
    if (!s->comp_present[0] && !s->comp_present[1]) goto cleanup; /* vertical only */
    UK_CALL_GOTO(uk_spectrum_periods(T_MIN, T_MAX, N_PERIODS, s->periods));
    size_t nc = 0;
    names[nc] = "T";
    units[nc] = "s";
    cols[nc++] = s->periods;
    UK_CHECK_GOTO(data = malloc(N_COMP * N_ZETA * 2 * N_PERIODS * sizeof *data), UK_ERR_NOMEM, "out of memory");
    for (int c = 0; c < N_COMP; c++) {
        if (!s->comp_present[c]) continue;
        for (int z = 0; z < N_ZETA; z++) {
            UK_CALL_GOTO(uk_spectrum_compute(a[c], n, h, ZETAS[z], N_PERIODS, s->periods, s->spec[c][z]));
            for (int q = 0; q < 2; q++) {
                double *col = data + (nc - 1) * N_PERIODS;
                for (size_t i = 0; i < N_PERIODS; i++) col[i] = q ? s->spec[c][z][i].psv : s->spec[c][z][i].psa;
                snprintf(labels[nc - 1], sizeof labels[0], "%s_%s_%g%%", q ? "psv" : "psa", comp_name[c],
                         100 * ZETAS[z]);
                names[nc] = labels[nc - 1];
                units[nc] = q ? "m/s" : "m/s^2";
                cols[nc++] = col;
            }
        }
    }
    s->have_spectra = 1;
    char path[PATH_LEN];
    snprintf(path, sizeof path, "%s/response_spectra.csv", s->dir);
    UK_CALL_GOTO(uk_csv_write(path, nc, names, units, N_PERIODS, cols));
    tell(s, path, "PSA (m/s^2) and PSV (m/s) at 0.5 %% and 1 %% damping, %d periods %g..%g s", N_PERIODS, T_MIN,
         T_MAX);

    /* the code estimates: cylinders (the formulas' tank) */
    if (sc->tank.shape == UK_TANK_CYLINDER && s->omega_bare > 0) {
        /* the codes' T1 is the bare tank's, roof or not */
        const double R = sc->tank.radius, D = 2 * R, H = sc->tank.liquid_depth, g = sc->gravity;
        const double w1 = s->omega_bare, T1 = 2 * M_PI / w1;
        const double eps1 = uk_theory_j1prime_root(1);
        uk_spectrum_point best = {0}, p;
        for (int c = 0; c < N_COMP; c++) {
            if (!s->comp_present[c]) continue;
            UK_CALL_GOTO(uk_spectrum_oscillator(a[c], n, h, T1, API_SA_DAMPING, &p, NULL));
            if (p.psa >= best.psa) {
                best = p;
                s->comp = c;
            }
        }
        s->sa_t1 = best.psa;
        s->d_ec8 = 0.84 * R * s->sa_t1 / g;
        s->ks = 0.578 / sqrt(tanh(3.68 * H / D));
        s->tc = 1.8 * s->ks * sqrt(D);
        UK_CALL_GOTO(uk_spectrum_oscillator(a[s->comp], n, h, s->tc, API_SA_DAMPING, &p, NULL));
        s->af = p.psa / g;
        s->delta_s = 0.42 * D * s->af;
        /* linear theory: the liquid's own damping mu as a modal ratio mu / (2 omega_1) */
        s->zeta1 = sc->liquid.damping / (2 * w1);
        UK_CHECK_GOTO(s->zeta1 < 1.0, UK_ERR_INPUT, "%s: liquid.damping %g 1/s is overdamped for omega_1 %g rad/s",
                      in->path, sc->liquid.damping, w1);
        /* both horizontal components: the first mode's x and y parts (cos and sin theta) add
         * as a vector, the wall's largest elevation is |(x_x, x_y)| (one component: SD) */
        UK_CHECK_GOTO(xs[0] = calloc(n, sizeof(double)), UK_ERR_NOMEM, "out of memory");
        UK_CHECK_GOTO(xs[1] = calloc(n, sizeof(double)), UK_ERR_NOMEM, "out of memory");
        for (int c = 0; c < N_COMP; c++)
            if (s->comp_present[c]) UK_CALL_GOTO(uk_spectrum_oscillator(a[c], n, h, T1, s->zeta1, &p, xs[c]));
        double sd = 0.0;
        for (size_t i = 0; i < n; i++) sd = fmax(sd, hypot(xs[0][i], xs[1][i]));
        s->sv_t1 = w1 * sd;
        s->coef_linear = 2.0 / (eps1 * eps1 - 1.0);
        s->d_linear = s->coef_linear * R * w1 * s->sv_t1 / g;
        s->sim_peak = s->cl_max.set ? fmax(s->cl_max.value, -s->cl_min.value) : NAN;
        s->have_estimates = 1;
    }

    /* the plots, T1 marked */
    for (int q = 0; q < 2; q++) {
        uk_plot_series curves[N_COMP * N_ZETA + 1];
        char clabel[N_COMP * N_ZETA + 1][64];
        size_t m = 0;
        double top = 0.0;
        for (int c = 0, ci = 0; c < N_COMP; ci += s->comp_present[c], c++)
            for (int z = 0; z < N_ZETA && s->comp_present[c]; z++) {
                double *col = data + (size_t)((ci * N_ZETA + z) * 2 + q) * N_PERIODS;
                for (size_t i = 0; i < N_PERIODS; i++) top = fmax(top, col[i]);
                snprintf(clabel[m], sizeof clabel[0], "%s, %g %% damping", comp_name[c], 100 * ZETAS[z]);
                curves[m] = (uk_plot_series){clabel[m], N_PERIODS, s->periods, col, c, z, 0};
                m++;
            }
        double mark_x[2], mark_y[2] = {0.0, top};
        if (s->n_freq > 0 && 2 * M_PI / s->omega[0] >= T_MIN && 2 * M_PI / s->omega[0] <= T_MAX) {
            mark_x[0] = mark_x[1] = 2 * M_PI / s->omega[0];
            snprintf(clabel[m], sizeof clabel[0], "T1 = %.3f s", mark_x[0]);
            curves[m] = (uk_plot_series){clabel[m], 2, mark_x, mark_y, 7, 1, 0};
            m++;
        }
        uk_plot_axes axes = {1, 0};
        snprintf(path, sizeof path, "%s/response_spectra_%s.png", s->dir, q ? "psv" : "psa");
        UK_CALL_GOTO(uk_plot_series_png(path, 1200, 700,
                                        q ? "Pseudo-velocity response spectrum of the input"
                                          : "Pseudo-acceleration response spectrum of the input",
                                        "period T (s)", q ? "PSV (m/s)" : "PSA (m/s^2)", &axes, curves, m));
        tell(s, path, "%s against T, T1 marked", q ? "PSV" : "PSA");
    }
cleanup:
    uk_excite_destroy(&ex);
    free(a[0]);
    free(a[1]);
    free(xs[0]);
    free(xs[1]);
    free(data);
    return status;
}

/* ---- tank loads ------------------------------------------------------------------------------ */

enum { THEORY_MODES = 12 };

static int loads(summary *s)
{
    const uk_summary_input *in = s->in;
    const uk_scene *sc = in->scene;
    if (!uk_results_has_pressure(in->rd) || !uk_results_has_nodes(in->rd)) return UK_OK;
    int status = UK_OK;
    size_t T = in->records, N = in->mesh->n_nodes;
    double *nodes = NULL, *pd = NULL, *data = NULL, *theory = NULL;
    UK_CHECK_GOTO((nodes = malloc(3 * N * sizeof *nodes)) &&
                      (pd = malloc(N * sizeof *pd)) && (data = malloc(8 * T * sizeof *data)) &&
                      (theory = malloc(2 * T * sizeof *theory)),
                  UK_ERR_NOMEM, "out of memory");
    const double base[3] = {0.0, 0.0, -sc->tank.liquid_depth}; /* the bottom's centre */
    for (size_t k = 0; k < T; k++) {
        UK_CALL_GOTO(uk_results_read_nodes(in->rd, in->mesh, k, nodes));
        UK_CALL_GOTO(uk_results_read_pressure(in->rd, in->mesh, k, nodes, sc->liquid.density, sc->gravity, 1, pd));
        double f[3], mw[3], mt[3];
        uk_loads_integrate(in->mesh, nodes, pd, base, f, mw, mt);
        double row[6] = {f[0], f[1], mt[0], mt[1], mw[0], mw[1]};
        for (int c = 0; c < 6; c++) data[c * T + k] = row[c];
        peak_max(&s->shear, hypot(f[0], f[1]), in->t[k]);
        peak_max(&s->moment, hypot(mt[0], mt[1]), in->t[k]);
        peak_max(&s->moment_wall, hypot(mw[0], mw[1]), in->t[k]);
    }
    s->have_loads = 1;
    const char *names[9] = {"t", "shear_x", "shear_y", "moment_x", "moment_y", "moment_wall_x", "moment_wall_y",
                            "shear_x_theory", "shear_y_theory"};
    static const char *units[9] = {"s", "N", "N", "N m", "N m", "N m", "N m", "N", "N"};
    const double *cols[9] = {in->t, data, data + T, data + 2 * T, data + 3 * T, data + 4 * T, data + 5 * T,
                             data + 6 * T, data + 7 * T};
    size_t nc = 7;
    if (uk_theory_applies(sc) && sc->excitation.type != UK_EXCITE_NONE) {
        UK_CALL_GOTO(uk_theory_base_shear(sc, THEORY_MODES, T, in->t, theory));
        for (size_t k = 0; k < T; k++) {
            data[6 * T + k] = theory[2 * k];
            data[7 * T + k] = theory[2 * k + 1];
            peak_max(&s->shear_theory, hypot(theory[2 * k], theory[2 * k + 1]), in->t[k]);
        }
        s->have_theory_shear = 1;
        nc = 9;
    }
    char path[PATH_LEN];
    snprintf(path, sizeof path, "%s/base_loads.csv", s->dir);
    UK_CALL_GOTO(uk_csv_write(path, nc, names, units, T, cols));
    tell(s, path, "base shear (N) and overturning moment (N m) from the dynamic pressure, %zu records%s", T,
         s->have_theory_shear ? ", linear-theory shear" : "");
    if (T >= 2) {
        uk_plot_series curves[3] = {{"base shear x (simulated)", T, in->t, data, 0, 0, 0},
                                    {"base shear y (simulated)", T, in->t, data + T, 1, 0, 0},
                                    {"base shear x (linear theory)", T, in->t, data + 6 * T, 0, 1, 0}};
        snprintf(path, sizeof path, "%s/base_loads.png", s->dir);
        UK_CALL_GOTO(uk_plot_series_png(path, 1200, 700, "Base shear from the dynamic pressure", "time t (s)",
                                        "force of the liquid on the tank (N)", NULL, curves,
                                        s->have_theory_shear ? 3 : 2));
        tell(s, path, "base shear against t");
    }
cleanup:
    free(nodes);
    free(pd);
    free(data);
    free(theory);
    return status;
}

/* ---- writing ---------------------------------------------------------------------------------------- */

/* the spring groups' JSON keys and table names (UK_SUMMARY_DECK ...) */
static const char *const group_key[UK_SUMMARY_GROUPS] = {"deck", "pontoon", "deck_pontoon_joint"};
static const char *const group_name[UK_SUMMARY_GROUPS] = {"deck", "pontoon", "deck-pontoon joint"};

/* %.10g, as the CSV files print (so that a peak reads back as the CSV's value); null when not finite */
static void num(FILE *f, double v)
{
    if (isfinite(v))
        fprintf(f, "%.10g", v);
    else
        fputs("null", f);
}

static void json_peak(FILE *f, const char *key, const uk_peak *p, const char *tail)
{
    fprintf(f, "\"%s\": {\"value\": ", key);
    num(f, p->set ? p->value : NAN);
    fputs(", \"time\": ", f);
    num(f, p->set ? p->time : NAN);
    fprintf(f, "%s}", tail ? tail : "");
}

static void json_string(FILE *f, const char *s)
{
    fputc('"', f);
    for (; s && *s; s++) {
        if (*s == '"' || *s == '\\')
            fprintf(f, "\\%c", *s);
        else if ((unsigned char)*s < 0x20)
            fprintf(f, "\\u%04x", *s);
        else
            fputc(*s, f);
    }
    fputc('"', f);
}

static double node_angle(const summary *s, size_t v)
{
    const double *x = s->in->mesh->nodes + 3 * v;
    double a = atan2(x[1], x[0]) * 180.0 / M_PI;
    return fabs(a) < 1e-9 ? 0.0 : a; /* a node on the x axis reads 0, not -1e-14 */
}

/* The crest the freeboard is measured against: the highest of the contact line and the probes. */
static double crest(const summary *s)
{
    double c = s->cl_max.set ? s->cl_max.value : -INFINITY;
    for (size_t i = 0; s->probe_max && i < s->in->n_probes; i++) c = fmax(c, s->probe_max[i].value);
    return c;
}

/* The midpoint of spring b at rest (m). */
static void bond_midpoint(const summary *s, size_t b, int32_t pr[2], double mid[3])
{
    const int32_t *p = uk_h5io_reader_bonds(s->in->rd)->pairs + 2 * b;
    const double *x0 = s->in->roof->positions + 3 * p[0], *x1 = s->in->roof->positions + 3 * p[1];
    pr[0] = p[0];
    pr[1] = p[1];
    for (int d = 0; d < 3; d++) mid[d] = 0.5 * (x0[d] + x1[d]);
}

/* A spring's peak: value, time, the spring, its particles and its midpoint at rest. */
static void json_bond_peak(const summary *s, FILE *f, const char *key, const uk_peak *p, size_t b)
{
    char tail[256];
    int32_t pr[2];
    double mid[3];
    bond_midpoint(s, b, pr, mid);
    snprintf(tail, sizeof tail, ", \"bond\": %zu, \"particles\": [%d, %d], \"x\": %.10g, \"y\": %.10g, \"z\": %.10g",
             b, (int)pr[0], (int)pr[1], mid[0], mid[1], mid[2]);
    json_peak(f, key, p, tail);
}

static int write_json(const summary *s)
{
    const uk_summary_input *in = s->in;
    const uk_scene *sc = in->scene;
    char path[PATH_LEN], tail[256];
    snprintf(path, sizeof path, "%s/summary.json", s->dir);
    FILE *f = NULL;
    char *tmp = NULL;
    UK_CALL(uk_fs_tmp_open(path, &f, &tmp));
    fputs("{\n  \"scene\": ", f);
    json_string(f, in->scene_file);
    fputs(",\n  \"results\": ", f);
    json_string(f, in->path);
    fprintf(f, ",\n  \"records\": %zu,\n  \"t_end\": ", in->records);
    num(f, in->t[in->records - 1]);
    fputs(",\n  \"probes\": [", f);
    for (size_t i = 0; s->probe_max && i < in->n_probes; i++) {
        fprintf(f, "%s\n    {\"name\": ", i ? "," : "");
        json_string(f, sc->output.probes[i].name);
        fprintf(f, ", \"x\": %.10g, \"y\": %.10g, ", sc->output.probes[i].x, sc->output.probes[i].y);
        json_peak(f, "max", &s->probe_max[i], NULL);
        fputs(", ", f);
        json_peak(f, "min", &s->probe_min[i], NULL);
        fputs("}", f);
    }
    fputs("\n  ],\n  \"contact_line\": ", f);
    if (s->cl_max.set) {
        fprintf(f, "{\"nodes\": %zu, ", s->n_contact);
        snprintf(tail, sizeof tail, ", \"angle_deg\": %.10g", node_angle(s, s->cl_max_node));
        json_peak(f, "max", &s->cl_max, tail);
        fputs(", ", f);
        snprintf(tail, sizeof tail, ", \"angle_deg\": %.10g", node_angle(s, s->cl_min_node));
        json_peak(f, "min", &s->cl_min, tail);
        fputs("}", f);
    } else {
        fputs("null", f);
    }
    double c = crest(s), free0 = sc->tank.height - sc->tank.liquid_depth;
    fprintf(f, ",\n  \"freeboard\": {\"tank_height\": %.10g, \"liquid_depth\": %.10g, \"freeboard\": %.10g, "
               "\"crest\": ", sc->tank.height, sc->tank.liquid_depth, free0);
    num(f, isfinite(c) ? c : NAN);
    fputs(", \"margin\": ", f);
    num(f, isfinite(c) ? free0 - c : NAN);
    fprintf(f, ", \"overtopping\": %s},\n", isfinite(c) && c > free0 ? "true" : "false");
    fputs("  \"periods\": {\"source\": ", f);
    json_string(f, s->n_freq ? s->period_source : "none (no BEM liquid, and not a cylinder or a box)");
    fputs(", \"omega\": [", f);
    for (size_t i = 0; i < s->n_freq; i++) fprintf(f, "%s%.10g", i ? ", " : "", s->omega[i]);
    fputs("], \"T\": [", f);
    for (size_t i = 0; i < s->n_freq; i++) fprintf(f, "%s%.10g", i ? ", " : "", 2 * M_PI / s->omega[i]);
    fputs("], \"T1_limp_roof\": ", f);
    num(f, s->omega_limp > 0 ? 2 * M_PI / s->omega_limp : NAN);
    fputs(", \"T1_bare\": ", f);
    num(f, s->omega_bare > 0 ? 2 * M_PI / s->omega_bare : NAN);
    fputs("},\n  \"spectra\": ", f);
    if (s->have_spectra)
        fprintf(f, "{\"file\": \"response_spectra.csv\", \"damping\": [0.005, 0.01], \"T_min\": %g, \"T_max\": %g, "
                   "\"components\": [%s%s%s]}", T_MIN, T_MAX, s->comp_present[0] ? "\"x\"" : "",
                s->comp_present[0] && s->comp_present[1] ? ", " : "", s->comp_present[1] ? "\"y\"" : "");
    else
        fputs("null", f);
    fputs(",\n  \"estimates\": ", f);
    if (s->have_estimates) {
        fprintf(f, "{\n    \"component\": \"%s\", \"T1\": %.10g, \"simulated_peak\": ", comp_name[s->comp],
                2 * M_PI / s->omega_bare);
        num(f, s->sim_peak);
        fprintf(f, ",\n    \"api650\": {\"Ks\": %.10g, \"Tc\": %.10g, \"Af\": %.10g, \"delta_s\": %.10g},\n", s->ks,
                s->tc, s->af, s->delta_s);
        fprintf(f, "    \"housner_ec8\": {\"Sa_T1\": %.10g, \"d\": %.10g},\n", s->sa_t1, s->d_ec8);
        fprintf(f, "    \"linear_first_mode\": {\"coefficient\": %.10g, \"zeta\": %.10g, \"Sv_T1\": %.10g, \"d\": %.10g}\n  }",
                s->coef_linear, s->zeta1, s->sv_t1, s->d_linear);
    } else {
        fputs("null", f);
    }
    fputs(",\n  \"loads\": ", f);
    if (s->have_loads) {
        fputs("{\"file\": \"base_loads.csv\", ", f);
        json_peak(f, "base_shear", &s->shear, NULL);
        fputs(", ", f);
        json_peak(f, "overturning_moment", &s->moment, NULL);
        fputs(", ", f);
        json_peak(f, "overturning_moment_wall", &s->moment_wall, NULL);
        if (s->have_theory_shear) {
            fputs(", ", f);
            json_peak(f, "base_shear_theory", &s->shear_theory, NULL);
        }
        fputs("}", f);
    } else {
        fputs("null", f);
    }
    fputs(",\n  \"roof\": ", f);
    if (s->roof.have_roof) {
        fputs("{", f);
        json_peak(f, "heave", &s->roof.heave, NULL);
        fputs(", ", f);
        json_peak(f, "sway", &s->roof.sway, NULL);
        fputs(", ", f);
        json_peak(f, "tilt_rad", &s->roof.tilt, NULL);
        if (s->roof.have_bonds) {
            fputs(", ", f);
            json_bond_peak(s, f, "bond_tension", &s->roof.tension, s->roof.tension_bond);
            fputs(", ", f);
            json_bond_peak(s, f, "bond_compression", &s->roof.compression, s->roof.compression_bond);
            fputs(",\n    \"bonds\": {", f);
            for (int g = 0, first = 1; g < UK_SUMMARY_GROUPS; g++) {
                if (!s->roof.g_bonds[g]) continue;
                fprintf(f, "%s\n      \"%s\": {\"springs\": %zu, ", first ? "" : ",", group_key[g], s->roof.g_bonds[g]);
                json_bond_peak(s, f, "tension", &s->roof.g_tension[g], s->roof.g_tension_bond[g]);
                fputs(", ", f);
                json_bond_peak(s, f, "compression", &s->roof.g_compression[g], s->roof.g_compression_bond[g]);
                fputs("}", f);
                first = 0;
            }
            fputs("}", f);
        }
        fputs(",\n    \"hoop\": ", f);
        if (s->roof.have_hoop) {
            fputs("{\"file\": \"roof_hoop_forces.csv\", \"cuts_deg\": [", f);
            for (size_t q = 0; q < UK_SUMMARY_CUTS; q++) fprintf(f, "%s%g", q ? ", " : "", uk_summary_cut_deg(q));
            fputs("], ", f);
            snprintf(tail, sizeof tail, ", \"angle_deg\": %g", uk_summary_cut_deg(s->roof.hoop_max_cut));
            json_peak(f, "max", &s->roof.hoop_max, tail);
            fputs(", ", f);
            snprintf(tail, sizeof tail, ", \"angle_deg\": %g", uk_summary_cut_deg(s->roof.hoop_min_cut));
            json_peak(f, "min", &s->roof.hoop_min, tail);
            fputs("}", f);
        } else {
            fputs("{\"file\": null, \"absent\": ", f);
            json_string(f, s->roof.hoop_absent);
            fputs("}", f);
        }
        if (s->roof.have_seal) {
            fputs(", ", f);
            json_peak(f, "seal_force_max", &s->roof.seal, NULL);
        }
        if (s->roof.have_walls && !s->roof.have_monitor) { /* the linear roof has no contacts */
            fprintf(f, ", \"wall_contact_rises\": %zu, ", s->roof.contact_rises);
            json_peak(f, "wall_force_max", &s->roof.wall_force, NULL);
        }
        if (s->roof.have_monitor) {
            const double *m = s->roof.monitor;
            fprintf(f, ",\n    \"linear_monitor\": {\"held\": %s, \"first_violation\": ", m[UK_MONITOR_HELD] > 0 ? "true" : "false");
            if (m[UK_MONITOR_HELD] > 0) {
                fputs("null", f);
            } else {
                fprintf(f, "{\"time\": %.10g, \"check\": ", m[UK_MONITOR_T]);
                json_string(f, uk_results_monitor_what((int)m[UK_MONITOR_WHAT]));
                fprintf(f, ", \"particle\": %.0f, \"value\": %.10g, \"limit\": %.10g}", m[UK_MONITOR_PARTICLE],
                        m[UK_MONITOR_VALUE], m[UK_MONITOR_LIMIT]);
            }
            fprintf(f, ", \"gap_min\": %.10g, \"strain_max\": %.10g, \"rotation_max_rad\": %.10g}", m[UK_MONITOR_GAP_MIN],
                    m[UK_MONITOR_STRAIN_MAX], m[UK_MONITOR_ROTATION_MAX]);
        }
        fputs("}", f);
    } else {
        fputs("null", f);
    }
    fputs("\n}\n", f);
    UK_CALL(uk_fs_tmp_commit(path, f, tmp));
    tell(s, path, "peaks, freeboard, periods, code estimates, loads%s", s->roof.have_roof ? ", roof" : "");
    return UK_OK;
}

/* The linear roof's monitor: whether the run stayed in the model's range
 * (it has no wall contacts: the rim gap's check stands for them). */
static void md_monitor(FILE *f, const double *m, size_t records)
{
    fprintf(f, "\nThe linear roof (no roof-wall contact in it: its monitor checks the rim gap instead) ");
    if (m[UK_MONITOR_HELD] > 0)
        fprintf(f, "held at all %zu records", records);
    else
        fprintf(f, "**did not hold from t = %.4g s**: %s at particle %.0f (%.4g, limit %.4g); the values after that "
                   "are outside its range: rerun with `roof.model: edem`",
                m[UK_MONITOR_T], uk_results_monitor_what((int)m[UK_MONITOR_WHAT]), m[UK_MONITOR_PARTICLE],
                m[UK_MONITOR_VALUE], m[UK_MONITOR_LIMIT]);
    fprintf(f, ". Over the run: smallest wall clearance %.4g m, largest bond strain %.3g, largest rotation of the "
               "roof as a whole %.4g rad.\n",
            m[UK_MONITOR_GAP_MIN], m[UK_MONITOR_STRAIN_MAX], m[UK_MONITOR_ROTATION_MAX]);
}

static void md_peak(FILE *f, const char *what, const uk_peak *p, const char *unit, const char *extra)
{
    if (!p->set) return;
    fprintf(f, "| %s | %.6g %s | %.4g s | %s |\n", what, p->value, unit, p->time, extra ? extra : "");
}

static void md_bond_peak(const summary *s, FILE *f, const char *what, const uk_peak *p, size_t b)
{
    char where[160];
    int32_t pr[2];
    double mid[3];
    bond_midpoint(s, b, pr, mid);
    snprintf(where, sizeof where, "spring %zu, particles %d-%d, midpoint (%.4g, %.4g, %.4g) m", b, (int)pr[0], (int)pr[1],
             mid[0], mid[1], mid[2]);
    md_peak(f, what, p, "N", where);
}

static int write_md(const summary *s)
{
    const uk_summary_input *in = s->in;
    const uk_scene *sc = in->scene;
    char path[PATH_LEN], where[128];
    snprintf(path, sizeof path, "%s/summary.md", s->dir);
    FILE *f = NULL;
    char *tmp = NULL;
    UK_CALL(uk_fs_tmp_open(path, &f, &tmp));
    fprintf(f, "# Summary of %s\n\nResults file `%s`, %zu records to t = %g s. Fields and formulas: docs/post.md.\n\n",
            in->scene_file && *in->scene_file ? in->scene_file : "the run", in->path, in->records,
            in->t[in->records - 1]);
    if (s->roof.have_monitor && !(s->roof.monitor[UK_MONITOR_HELD] > 0))
        fprintf(f, "**The linear roof did not hold from t = %.4g s** (%s; Roof, below): every value after that is "
                   "outside its range.\n\n",
                s->roof.monitor[UK_MONITOR_T], uk_results_monitor_what((int)s->roof.monitor[UK_MONITOR_WHAT]));
    fputs("## Wave heights\n\n| where | peak | time | |\n|---|---|---|---|\n", f);
    for (size_t i = 0; s->probe_max && i < in->n_probes; i++) {
        char what[128];
        snprintf(what, sizeof what, "probe %.60s max", sc->output.probes[i].name);
        md_peak(f, what, &s->probe_max[i], "m", NULL);
        snprintf(what, sizeof what, "probe %.60s min", sc->output.probes[i].name);
        md_peak(f, what, &s->probe_min[i], "m", NULL);
    }
    snprintf(where, sizeof where, "at %.1f deg", s->cl_max.set ? node_angle(s, s->cl_max_node) : 0.0);
    md_peak(f, "wall contact line max", &s->cl_max, "m", where);
    snprintf(where, sizeof where, "at %.1f deg", s->cl_min.set ? node_angle(s, s->cl_min_node) : 0.0);
    md_peak(f, "wall contact line min", &s->cl_min, "m", where);
    double c = crest(s), free0 = sc->tank.height - sc->tank.liquid_depth;
    if (isfinite(c))
        fprintf(f, "\nFreeboard %.4g m (tank.height %.4g m - liquid depth %.4g m); highest crest %.4g m; margin "
                   "%.4g m: %s.\n", free0, sc->tank.height, sc->tank.liquid_depth, c, free0 - c,
                c > free0 ? "**the liquid overtops the wall**" : "no overtopping");
    if (in->n_probes) fputs("\n![wave heights](wave_heights.png)\n", f);
    fputs("\n## Sloshing periods\n\n", f);
    if (s->n_freq) {
        fprintf(f, "From the %s:", s->period_source);
        for (size_t i = 0; i < s->n_freq; i++) fprintf(f, "%s T%zu = %.4f s", i ? "," : "", i + 1, 2 * M_PI / s->omega[i]);
        fputs(".\n", f);
        if (s->omega_limp > 0)
            fprintf(f, "\nWith the roof as a limp membrane of its areal mass (linear theory, docs/coupling.md section "
                       "9): T1 = %.4f s.\n", 2 * M_PI / s->omega_limp);
        if (s->omega_bare > 0 && s->omega_bare != s->omega[0])
            fprintf(f, "\nThe bare tank (linear theory, the code estimates' period): T1 = %.4f s.\n",
                    2 * M_PI / s->omega_bare);
    } else {
        fputs("Not computed (no BEM liquid, and not a cylinder or a box).\n", f);
    }
    if (s->have_spectra)
        fputs("\n## Response spectra of the input\n\n`response_spectra.csv`: PSA and PSV at 0.5 % and 1 % damping, "
              "0.1-20 s.\n\n![PSA](response_spectra_psa.png)\n![PSV](response_spectra_psv.png)\n", f);
    if (s->have_estimates) {
        fprintf(f, "\n## Design-code estimates of the peak wave height (component %s)\n\n"
                   "| estimate | formula | value |\n|---|---|---|\n"
                   "| simulated | max abs(eta) on the wall contact line | %.4g m |\n"
                   "| linear theory, first mode (all horizontal components) | %.4f R omega1 Sv(T1, zeta %.3g) / g | %.4g m |\n"
                   "| Housner / EN 1998-4 Annex A | 0.84 R Sa(T1, 0.5 %%) / g | %.4g m |\n"
                   "| API 650 E.7.2 | 0.42 D Af, Af = Sa(Tc, 0.5 %%) / g, Tc = %.3g s, Ks = %.4g | %.4g m |\n",
                comp_name[s->comp], s->sim_peak, s->coef_linear, s->zeta1, s->d_linear, s->d_ec8, s->tc, s->ks,
                s->delta_s);
    }
    if (s->have_loads) {
        fputs("\n## Tank loads (dynamic pressure)\n\n| load | peak | time | |\n|---|---|---|---|\n", f);
        md_peak(f, "base shear", &s->shear, "N", "");
        md_peak(f, "base shear, linear theory", &s->shear_theory, "N", "rigid tank, impulsive + sloshing");
        md_peak(f, "overturning moment (wall and bottom)", &s->moment, "N m", "about the bottom's centre");
        md_peak(f, "overturning moment (wall only)", &s->moment_wall, "N m", "");
        fputs("\n![base shear](base_loads.png)\n", f);
    }
    if (s->roof.have_roof) {
        fputs("\n## Roof\n\n| quantity | peak | time | |\n|---|---|---|---|\n", f);
        md_peak(f, "heave (mean abs dz)", &s->roof.heave, "m", "");
        md_peak(f, "sway (mean horizontal displacement)", &s->roof.sway, "m", "");
        md_peak(f, "pitch (tilt of the fitted plane)", &s->roof.tilt, "rad", "");
        if (s->roof.have_bonds) {
            md_bond_peak(s, f, "bond force, largest (tension > 0), any spring", &s->roof.tension, s->roof.tension_bond);
            md_bond_peak(s, f, "bond force, smallest (compression < 0), any spring", &s->roof.compression, s->roof.compression_bond);
            for (int g = 0; g < UK_SUMMARY_GROUPS; g++) {
                if (!s->roof.g_bonds[g]) continue;
                char what[96];
                snprintf(what, sizeof what, "bond force, largest, %s (%zu springs)", group_name[g], s->roof.g_bonds[g]);
                md_bond_peak(s, f, what, &s->roof.g_tension[g], s->roof.g_tension_bond[g]);
                snprintf(what, sizeof what, "bond force, smallest, %s", group_name[g]);
                md_bond_peak(s, f, what, &s->roof.g_compression[g], s->roof.g_compression_bond[g]);
            }
        }
        if (s->roof.have_hoop) {
            snprintf(where, sizeof where, "cut at %g deg", uk_summary_cut_deg(s->roof.hoop_max_cut));
            md_peak(f, "pontoon hoop force, largest", &s->roof.hoop_max, "N", where);
            snprintf(where, sizeof where, "cut at %g deg", uk_summary_cut_deg(s->roof.hoop_min_cut));
            md_peak(f, "pontoon hoop force, smallest", &s->roof.hoop_min, "N", where);
        }
        if (s->roof.have_seal) md_peak(f, "seal force (one particle)", &s->roof.seal, "N", "");
        if (s->roof.have_walls && !s->roof.have_monitor) {
            snprintf(where, sizeof where, "%zu rises of the recorded contact count", s->roof.contact_rises);
            md_peak(f, "roof-wall contact force", &s->roof.wall_force, "N", where);
        }
        if (!s->roof.have_hoop) fprintf(f, "\nPontoon hoop force: none (%s).\n", s->roof.hoop_absent);
        if (s->roof.have_monitor) md_monitor(f, s->roof.monitor, in->records);
        fputs("\n![roof displacement](roof_displacement.png)\n", f);
        if (s->roof.have_hoop && in->records >= 2) fputs("![pontoon hoop force](roof_hoop_forces.png)\n", f);
    }
    UK_CALL(uk_fs_tmp_commit(path, f, tmp));
    tell(s, path, "the same with the plots");
    return UK_OK;
}

int uk_summary_write(const uk_summary_input *in, const char *dir, uk_note_fn notify, void *ctx)
{
    UK_CHECK(in && in->mesh && in->scene && in->rd && in->t && in->records > 0 && dir, UK_ERR_INPUT,
             "uk_summary_write: missing input");
    int status = UK_OK;
    summary *s = calloc(1, sizeof *s);
    UK_CHECK(s, UK_ERR_NOMEM, "out of memory");
    *s = (summary){.in = in, .dir = dir, .notify = notify, .ctx = ctx};
    UK_CALL_GOTO(wave_peaks(s));
    UK_CALL_GOTO(sloshing_periods(s));
    UK_CALL_GOTO(spectra(s));
    UK_CALL_GOTO(loads(s));
    UK_CALL_GOTO(uk_summary_roof_compute(in, dir, notify, ctx, &s->roof));
    UK_CALL_GOTO(write_json(s));
    UK_CALL_GOTO(write_md(s));
    /* the short text */
    if (s->cl_max.set)
        tell(s, NULL, "peak wave height %.4g m at t = %.4g s, %.1f deg on the wall contact line; freeboard margin %.4g m%s",
             s->cl_max.value, s->cl_max.time, node_angle(s, s->cl_max_node),
             in->scene->tank.height - in->scene->tank.liquid_depth - crest(s),
             crest(s) > in->scene->tank.height - in->scene->tank.liquid_depth ? " (OVERTOPPING)" : "");
    if (s->n_freq) tell(s, NULL, "T1 = %.4f s (%s)", 2 * M_PI / s->omega[0], s->period_source);
    if (s->have_estimates)
        tell(s, NULL, "estimates: linear first mode %.4g m, Housner/EC8 %.4g m, API 650 %.4g m (simulated %.4g m)",
             s->d_linear, s->d_ec8, s->delta_s, s->sim_peak);
    if (s->have_loads)
        tell(s, NULL, "base shear %.4g N at t = %.4g s%s; overturning moment %.4g N m", s->shear.value, s->shear.time,
             s->have_theory_shear ? "" : "", s->moment.value);
cleanup:
    free(s->probe_max);
    free(s->probe_min);
    free(s);
    return status;
}
