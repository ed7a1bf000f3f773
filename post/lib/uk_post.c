#include "uk_post.h"

#include <errno.h>
#include <stdarg.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "uk_csv.h"
#include "uk_error.h"
#include "uk_fs.h"
#include "uk_h5io.h"
#include "uk_mesh.h"
#include "uk_note.h"
#include "uk_plot.h"
#include "uk_applied.h"
#include "uk_results.h"
#include "uk_roof.h"
#include "uk_scene.h"
#include "uk_series.h"
#include "uk_summary.h"
#include "uk_theory.h"
#include "uk_vtk.h"

#define PATH_MAX_LEN 4096
#define THEORY_MODES 12 /* modes per direction: coefficients fall as 1/n^2 */

int uk_post_case_vtk(const char *h5_path, const char *dir, uk_vtk_encoding encoding, int *n_written)
{
    int status = UK_OK;
    uk_mesh *mesh = NULL;
    uk_roof *roof = NULL;
    char *scene_file = NULL;
    char path[PATH_MAX_LEN];
    *n_written = 0;
    UK_CALL_GOTO(uk_h5io_case_read(h5_path, &mesh, &roof, NULL, &scene_file));
    UK_CALL_GOTO(uk_fs_mkdirs(dir));
    char title[256];
    uk_vtk_style style = {title, encoding, 0};
    snprintf(title, sizeof title, "ukiyane boundary mesh of %.200s", scene_file);
    snprintf(path, sizeof path, "%s/mesh.vtk", dir);
    UK_CALL_GOTO(uk_vtk_write_mesh(path, mesh, NULL, NULL, 0, NULL, 0, &style));
    (*n_written)++;
    if (roof) {
        snprintf(title, sizeof title, "ukiyane roof particles of %.200s", scene_file);
        snprintf(path, sizeof path, "%s/roof.vtk", dir);
        UK_CALL_GOTO(uk_vtk_write_particles(path, roof, NULL, NULL, 0, NULL, &style));
        (*n_written)++;
    }
cleanup:
    uk_mesh_destroy(&mesh);
    uk_roof_destroy(&roof);
    free(scene_file);
    return status;
}

int uk_post_file_kind_of(const char *h5_path, uk_post_file_kind *kind)
{
    uk_h5io_reader *rd = NULL;
    UK_CHECK(kind != NULL, UK_ERR_INPUT, "uk_post_file_kind_of: no output pointer");
    int rc = uk_h5io_reader_open(h5_path, &rd);
    if (rc == UK_OK) {
        uk_h5io_reader_close(&rd);
        *kind = UK_POST_RESULTS_FILE;
        return UK_OK;
    }
    /* keep the results reader's message: it is the one to show if the file is neither */
    char saved[1024];
    snprintf(saved, sizeof saved, "%s", uk_error_message());
    if (uk_h5io_case_read(h5_path, NULL, NULL, NULL, NULL) == UK_OK) {
        uk_error_clear();
        *kind = UK_POST_CASE_FILE;
        return UK_OK;
    }
    return uk_error_set(rc, __FILE__, __LINE__, "%s", saved);
}

/* ---- results files ------------------------------------------------------------------- */

typedef struct {
    const char *path;
    uk_h5io_reader *rd;
    uk_mesh *mesh;
    uk_roof *roof;
    char *scene_text, *scene_file;
    uk_scene *scene; /* NULL until needed (the probes and tracked points) */
    size_t records;
    double *t; /* [records] s */
    const int32_t *bond_pairs; /* [n_bonds][2] particles of each pore spring (roof VTK; the reader's), or NULL */
    double *bond_force;  /* [n_bonds] N, one record */
    size_t n_bonds;
    double *probe_data; /* [n_probes][records] m, the columns of wave_heights.csv (for the summary) */
    size_t n_probes;
    double rho, g;      /* kg/m^3, m/s^2: the dynamic pressure */
    const uk_post_resample *resample; /* --probe, --times, or NULL */
    uk_post_vtk_options vtk;
    double *vtk_work;   /* [N][3] (uk_results_read_velocity) */
    uk_post_notify notify;
    void *ctx;
} post_ctx;

static int has_series(const post_ctx *c, const char *name)
{
    size_t n = uk_h5io_reader_series_count(c->rd);
    for (size_t i = 0; i < n; i++)
        if (strcmp(uk_h5io_reader_series_name(c->rd, i), name) == 0) return 1;
    return 0;
}

/* "[4, 3]" */
static void shape_text(int rank, const size_t *dims, char *buf, size_t cap)
{
    size_t len = (size_t)snprintf(buf, cap, "[");
    for (int i = 0; i < rank && len < cap; i++) len += (size_t)snprintf(buf + len, cap - len, "%s%zu", i ? ", " : "", dims[i]);
    if (len < cap) snprintf(buf + len, cap - len, "]");
}

/* The results table (uk_results) read against this file: every series it
 * knows has the shape it gives for this file's N, P and B, and roof series
 * come with the pore springs they refer to (/roof/bonds). */
static int check_series(const post_ctx *c)
{
    const uk_h5io_bonds *bonds = uk_h5io_reader_bonds(c->rd);
    for (size_t i = 0; i < uk_h5io_reader_series_count(c->rd); i++) {
        const char *name = uk_h5io_reader_series_name(c->rd, i);
        const uk_results_entry *e = uk_results_find(name);
        UK_CHECK(!e || (e->runs & UK_RESULTS_RUN_LIQUID) || bonds, UK_ERR_INPUT,
                 "%s: has roof series ('%s') but no /roof/bonds (the pore springs' particle pairs and rest lengths); "
                 "solve the scene again to write a results file post can read",
                 c->path, name);
    }
    const uk_results_run run = !c->roof ? UK_RESULTS_RUN_LIQUID
                               : has_series(c, UK_RESULTS_NODES) ? UK_RESULTS_RUN_COUPLED /* a roof: nodes move */
                                                                 : UK_RESULTS_RUN_ROOF;
    uk_h5io_series want[UK_RESULTS_ID_COUNT];
    size_t n_want = 0;
    UK_CALL(uk_results_series(run, c->mesh->n_nodes, c->roof ? c->roof->n : 0, bonds ? bonds->n : 0, want, &n_want));
    for (size_t i = 0; i < n_want; i++) {
        if (!has_series(c, want[i].name)) continue; /* absent series are skipped */
        int rank = 0;
        size_t dims[UK_H5IO_MAX_RANK] = {0};
        UK_CALL(uk_h5io_reader_shape(c->rd, want[i].name, &rank, dims, NULL));
        int same = rank == want[i].rank;
        for (int d = 0; same && d < rank; d++) same = dims[d] == want[i].dims[d];
        if (same) continue;
        char got[96], expected[96];
        shape_text(rank, dims, got, sizeof got);
        shape_text(want[i].rank, want[i].dims, expected, sizeof expected);
        const uk_results_entry *e = uk_results_find(want[i].name);
        const char *what = uk_results_dim_meaning(e->rank > 0 ? e->dims[0] : 0);
        return UK_ERROR(UK_ERR_INPUT, "%s: series '%s' has per-record shape %s, expected %s%s%s%s", c->path,
                        want[i].name, got, expected, *what ? " (" : "", what, *what ? ")" : "");
    }
    return UK_OK;
}

static void notify(const post_ctx *c, const char *path, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));
static void notify(const post_ctx *c, const char *path, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    uk_note_v(c->notify, c->ctx, path, fmt, ap);
    va_end(ap);
}

static const char *base_name(const char *path)
{
    const char *s = strrchr(path, '/');
    return s ? s + 1 : path;
}

/* Parse the scene stored in the results file (probes, tracked points, theory). */
static int load_scene(post_ctx *c)
{
    if (c->scene) return UK_OK;
    UK_CHECK(c->scene_text && *c->scene_text, UK_ERR_INPUT,
             "%s: holds no scene text, so its probes and tracked points are unknown", c->path);
    const char *name = c->scene_file && *c->scene_file ? c->scene_file : "scene.yaml";
    char dir[PATH_MAX_LEN];
    snprintf(dir, sizeof dir, "%s", name);
    char *slash = strrchr(dir, '/');
    if (slash)
        *(slash == dir ? slash + 1 : slash) = '\0';
    else
        snprintf(dir, sizeof dir, ".");
    /* a record's samples as the run applied them (/results/excitation), not its files */
    const size_t n_stored = uk_h5io_reader_excitation_count(c->rd);
    int rc = uk_applied_scene_load(c->scene_text, name, dir, n_stored ? uk_h5io_reader_excitation(c->rd, 0) : NULL,
                                  n_stored, &c->scene);
    if (rc != UK_OK) return uk_error_prefix("%s: the scene stored in it", c->path);
    return UK_OK;
}

/* CSV units: "s" for column 0 (time), `rest` for the others (uk_csv_write's units). */
static const char **csv_units(size_t n, const char *first, const char *rest)
{
    const char **u = calloc(n ? n : 1, sizeof *u);
    if (!u) return NULL;
    for (size_t i = 0; i < n; i++) u[i] = i ? rest : first;
    return u;
}

/* DIR/wave_heights.csv and DIR/wave_heights.png. */
static int wave_heights(post_ctx *c, const char *dir)
{
    int status = UK_OK;
    const uk_scene *s = c->scene;
    size_t K = s->output.n_probes, T = c->records, N = c->mesh->n_nodes;
    uk_series_probes *probes = NULL;
    double *xy = NULL, *nodes = NULL, *values = NULL, *z0 = NULL, *eta = NULL, *data = NULL;
    double *theory = NULL; /* plotted curves [n_curves][T]: probes (0..K-1), then the theory (K..2K-1) */
    const char **names = NULL;
    const double **cols = NULL;
    uk_plot_curve *curves = NULL;
    char (*labels)[96] = NULL;
    if (K == 0) return UK_OK;
    if (!uk_results_has_nodes(c->rd)) {
        if (s->fluid == UK_FLUID_HYDROSTATIC) return UK_OK; /* no liquid computed: no waves */
        return UK_ERROR(UK_ERR_INPUT,
                        "%s: no series '" UK_RESULTS_NODES "' (surface node positions [N,3] m), needed for the "
                        "wave heights at the scene's %zu probe%s",
                        c->path, K, K == 1 ? "" : "s");
    }
    int use_eta = has_series(c, UK_RESULTS_ETA);

    UK_CHECK_GOTO((xy = malloc(2 * K * sizeof *xy)) && (names = calloc(K + 1, sizeof *names)) &&
                      (nodes = malloc(3 * N * sizeof *nodes)) && (values = malloc(N * sizeof *values)) &&
                      (z0 = malloc(N * sizeof *z0)) && (eta = malloc(K * sizeof *eta)) &&
                      (data = malloc(K * T * sizeof *data)) && (cols = calloc(K + 1, sizeof *cols)),
                  UK_ERR_NOMEM, "out of memory");
    names[0] = "t";
    cols[0] = c->t;
    for (size_t i = 0; i < K; i++) {
        xy[2 * i] = s->output.probes[i].x;
        xy[2 * i + 1] = s->output.probes[i].y;
        names[i + 1] = s->output.probes[i].name;
        cols[i + 1] = data + i * T;
    }
    for (size_t v = 0; v < N; v++) z0[v] = c->mesh->nodes[3 * v + 2];
    status = uk_series_probes_create(c->mesh, K, xy, names + 1, &probes);
    if (status != UK_OK) {
        uk_error_prefix("%s", c->path);
        goto cleanup;
    }
    for (size_t k = 0; k < T; k++) {
        UK_CALL_GOTO(uk_results_read_nodes(c->rd, c->mesh, k, nodes));
        if (use_eta)
            UK_CALL_GOTO(uk_h5io_reader_read(c->rd, UK_RESULTS_ETA, k, values, N));
        else
            for (size_t v = 0; v < N; v++) values[v] = nodes[3 * v + 2] - z0[v];
        status = uk_series_probes_eval(probes, nodes, values, eta);
        if (status != UK_OK) {
            uk_error_prefix("%s: record %zu (t = %g s)", c->path, k, c->t[k]);
            goto cleanup;
        }
        for (size_t i = 0; i < K; i++) data[i * T + k] = eta[i];
    }
    char path[PATH_MAX_LEN];
    snprintf(path, sizeof path, "%s/wave_heights.csv", dir);
    const char **units = csv_units(K + 1, "s", "m");
    UK_CHECK_GOTO(units, UK_ERR_NOMEM, "out of memory");
    status = uk_csv_write(path, K + 1, names, units, T, cols);
    free(units);
    if (status != UK_OK) goto cleanup;
    notify(c, path, "%zu probe%s x %zu record%s, m, interpolated from '%s'", K, K == 1 ? "" : "s", T,
           T == 1 ? "" : "s", use_eta ? UK_RESULTS_ETA : "z of " UK_RESULTS_NODES);

    if (T < 2) goto cleanup; /* a plot needs two records */
    int with_theory = uk_theory_applies(s) && s->excitation.type == UK_EXCITE_SINE;
    size_t n_curves = K * (with_theory ? 2 : 1);
    UK_CHECK_GOTO((curves = calloc(n_curves, sizeof *curves)) && (labels = calloc(n_curves, sizeof *labels)) &&
                      (theory = malloc(n_curves * T * sizeof *theory)),
                  UK_ERR_NOMEM, "out of memory");
    double peak = 0.0; /* m */
    for (size_t i = 0; i < n_curves / (with_theory ? 2 : 1); i++) {
        if (with_theory) {
            status = uk_theory_elevation(s, s->output.probes[i].x, s->output.probes[i].y, THEORY_MODES, T, c->t,
                                         theory + (K + i) * T);
            if (status != UK_OK) {
                uk_error_prefix("%s: linear theory for probe %s", c->path, s->output.probes[i].name);
                goto cleanup;
            }
        }
        memcpy(theory + i * T, data + i * T, T * sizeof *theory);
    }
    for (size_t j = 0; j < n_curves * T; j++) peak = fmax(peak, fabs(theory[j]));
    /* lab-scale waves in mm, tank-scale in m (no "x10^-3" axis factor) */
    double scale = peak < 0.1 ? 1e3 : 1.0;
    for (size_t j = 0; j < n_curves * T; j++) theory[j] *= scale;
    size_t m = 0;
    for (size_t i = 0; i < K; i++) {
        snprintf(labels[m], sizeof labels[m], "%s (x %g, y %g m)", s->output.probes[i].name, s->output.probes[i].x,
                 s->output.probes[i].y);
        curves[m] = (uk_plot_curve){labels[m], theory + i * T, (int)i, 0};
        m++;
        if (with_theory) {
            snprintf(labels[m], sizeof labels[m], "%s: linear theory", s->output.probes[i].name);
            curves[m] = (uk_plot_curve){labels[m], theory + (K + i) * T, (int)i, 1};
            m++;
        }
    }
    char title[256];
    snprintf(title, sizeof title, "Wave heights: %.200s",
             base_name(c->scene_file && *c->scene_file ? c->scene_file : c->path));
    snprintf(path, sizeof path, "%s/wave_heights.png", dir);
    UK_CALL_GOTO(uk_plot_lines(path, 1200, 700, title, "time t (s)",
                               scale == 1.0 ? "elevation above the still level (m)"
                                            : "elevation above the still level (mm)",
                               T, c->t, curves, n_curves));
    notify(c, path, "%zu probe%s%s", K, K == 1 ? "" : "s", with_theory ? " and the linear theory (dashed)" : "");
cleanup:
    if (status == UK_OK && data) { /* the summary's probe peaks are those of the CSV */
        c->probe_data = data;
        c->n_probes = K;
        data = NULL;
    }
    uk_series_probes_destroy(&probes);
    free(xy);
    free(names);
    free(nodes);
    free(values);
    free(z0);
    free(eta);
    free(data);
    free(cols);
    free(curves);
    free(labels);
    free(theory);
    return status;
}

/* DIR/roof_displacement.csv: t, NAME_dx, NAME_dy, NAME_dz per tracked point. */
static int roof_displacement(post_ctx *c, const char *dir)
{
    int status = UK_OK;
    const uk_scene *s = c->scene;
    if (s->roof.type == UK_ROOF_NONE || s->roof.n_track == 0 || !c->roof || !has_series(c, UK_RESULTS_ROOF_POSITIONS))
        return UK_OK;
    size_t K = s->roof.n_track, T = c->records, P = c->roof->n;
    size_t *idx = NULL;
    double *pos = NULL, *data = NULL;
    uk_plot_curve *curves = NULL;
    char (*labels)[80] = NULL;
    const char **names = NULL;
    const double **cols = NULL;
    UK_CHECK_GOTO((idx = malloc(K * sizeof *idx)) && (pos = malloc(3 * P * sizeof *pos)) &&
                      (data = malloc(3 * K * T * sizeof *data)) && (labels = calloc(3 * K, sizeof *labels)) &&
                      (names = calloc(3 * K + 1, sizeof *names)) && (cols = calloc(3 * K + 1, sizeof *cols)),
                  UK_ERR_NOMEM, "out of memory");
    names[0] = "t";
    cols[0] = c->t;
    static const char *axis[3] = {"dx", "dy", "dz"};
    for (size_t i = 0; i < K; i++) {
        UK_CALL_GOTO(uk_series_track_nearest(c->roof, s->roof.track[i].x, s->roof.track[i].y, idx + i));
        for (int d = 0; d < 3; d++) {
            snprintf(labels[3 * i + d], sizeof labels[0], "%.60s_%s", s->roof.track[i].name, axis[d]);
            names[1 + 3 * i + d] = labels[3 * i + d];
            cols[1 + 3 * i + d] = data + (3 * i + d) * T;
        }
    }
    for (size_t k = 0; k < T; k++) {
        UK_CALL_GOTO(uk_h5io_reader_read(c->rd, UK_RESULTS_ROOF_POSITIONS, k, pos, 3 * P));
        for (size_t i = 0; i < K; i++)
            for (int d = 0; d < 3; d++)
                data[(3 * i + d) * T + k] = pos[3 * idx[i] + d] - c->roof->positions[3 * idx[i] + d];
    }
    char path[PATH_MAX_LEN];
    snprintf(path, sizeof path, "%s/roof_displacement.csv", dir);
    const char **units = csv_units(3 * K + 1, "s", "m");
    UK_CHECK_GOTO(units, UK_ERR_NOMEM, "out of memory");
    status = uk_csv_write(path, 3 * K + 1, names, units, T, cols);
    free(units);
    if (status != UK_OK) goto cleanup;
    notify(c, path, "%zu tracked particle%s x %zu record%s, m", K, K == 1 ? "" : "s", T, T == 1 ? "" : "s");
    if (T >= 2) {
        /* the thesis's Fig. 8: displacement of the tracked particles over time, mm */
        UK_CHECK_GOTO(curves = calloc(2 * K, sizeof *curves), UK_ERR_NOMEM, "out of memory");
        for (size_t j = 0; j < 3 * K * T; j++) data[j] *= 1e3;
        for (size_t i = 0; i < K; i++) {
            curves[2 * i] = (uk_plot_curve){labels[3 * i + 2], data + (3 * i + 2) * T, (int)i, 0};
            curves[2 * i + 1] = (uk_plot_curve){labels[3 * i], data + (3 * i) * T, (int)i, 1};
        }
        snprintf(path, sizeof path, "%s/roof_displacement.png", dir);
        UK_CALL_GOTO(uk_plot_lines(path, 1200, 700, "Roof displacement of the tracked particles", "time t (s)",
                                   "displacement (mm): dz solid, dx dashed", T, c->t, curves, 2 * K));
        notify(c, path, "dz and dx of %zu tracked particle%s", K, K == 1 ? "" : "s");
    }
cleanup:
    free(curves);
    free(idx);
    free(pos);
    free(data);
    free(labels);
    free(names);
    free(cols);
    return status;
}


/* DIR/excitation.png: each sampled excitation component as applied
 * (/results/excitation), m/s^2 against t. */
static int excitation_plot(post_ctx *c, const char *dir)
{
    const size_t n = uk_h5io_reader_excitation_count(c->rd);
    if (n == 0) return UK_OK;
    uk_plot_series curves[UK_H5IO_EXCITATION_MAX];
    char labels[UK_H5IO_EXCITATION_MAX][160];
    for (size_t i = 0; i < n; i++) {
        const uk_h5io_excitation *e = uk_h5io_reader_excitation(c->rd, i);
        /* the label: axis and record file ("file PATH, format F, ..." in the source) */
        char file[PATH_MAX_LEN] = "";
        if (strncmp(e->source, "file ", 5) == 0) snprintf(file, sizeof file, "%.*s", (int)strcspn(e->source + 5, ","),
                                                         e->source + 5);
        snprintf(labels[i], sizeof labels[i], "%s: %.120s", e->name, base_name(file));
        curves[i] = (uk_plot_series){labels[i], e->n, e->t, e->a, (int)i, 0, 0};
    }
    char path[PATH_MAX_LEN];
    snprintf(path, sizeof path, "%s/excitation.png", dir);
    UK_CALL(uk_plot_series_png(path, 1200, 700, "Base acceleration as applied (after units, scale, delay, baseline)",
                               "time t (s)", "acceleration (m/s^2)", NULL, curves, n));
    notify(c, path, "%zu excitation component%s", n, n == 1 ? "" : "s");
    return UK_OK;
}

/* The record nearest time t. */
static size_t record_near(const post_ctx *c, double t)
{
    size_t best = 0;
    for (size_t k = 1; k < c->records; k++)
        if (fabs(c->t[k] - t) < fabs(c->t[best] - t)) best = k;
    return best;
}

enum { PROFILE_TIMES = 4, PROFILE_MAX_TIMES = 8, PROFILE_SAMPLES = 121 };

/* The --times lie within the records, increasing. */
static int check_times(const post_ctx *c)
{
    const uk_post_resample *r = c->resample;
    for (size_t i = 0; r && i < r->n_times; i++) {
        UK_CHECK(r->times[i] >= c->t[0] && r->times[i] <= c->t[c->records - 1], UK_ERR_INPUT,
                 "--times: t = %g s is outside the records of %s (expected %g .. %g s)", r->times[i], c->path, c->t[0],
                 c->t[c->records - 1]);
        UK_CHECK(i == 0 || r->times[i] > r->times[i - 1], UK_ERR_INPUT,
                 "--times: %g s after %g s (expected increasing times)", r->times[i], r->times[i - 1]);
    }
    return UK_OK;
}

/* Series `name` (n values a record) at time t, linear between the neighbouring
 * records (a record's own time reads that record exactly); work holds n. */
static int read_record(const post_ctx *c, const char *name, size_t k, double *out, size_t n)
{
    if (strcmp(name, UK_RESULTS_NODES) == 0) return uk_results_read_nodes(c->rd, c->mesh, k, out); /* also from eta */
    return uk_h5io_reader_read(c->rd, name, k, out, n);
}

static int read_at(const post_ctx *c, const char *name, double t, double *out, double *work, size_t n)
{
    size_t k = 0;
    while (k + 1 < c->records && c->t[k + 1] <= t) k++;
    UK_CALL(read_record(c, name, k, out, n));
    if (k + 1 >= c->records || c->t[k] == t) return UK_OK;
    UK_CALL(read_record(c, name, k + 1, work, n));
    double f = (t - c->t[k]) / (c->t[k + 1] - c->t[k]);
    for (size_t i = 0; i < n; i++) out[i] += f * (work[i] - out[i]);
    return UK_OK;
}

/* DIR/profiles.png, the thesis's Fig. 7: the liquid surface (free rim gap and
 * roof-wetted surface) and the roof's bottom-layer particles along the x axis
 * (y = 0; a .geo tank: the line y = const through the surface's centroid) at
 * t = 0, 0.5, 1.0, 1.5 s (or four even times of a shorter run), over the
 * surface's extent along that line in the mesh. */
static int profiles(post_ctx *c, const char *dir)
{
    int status = UK_OK;
    const uk_scene *s = c->scene;
    if (!has_series(c, UK_RESULTS_ETA) || !uk_results_has_nodes(c->rd) || c->records < 2) return UK_OK;
    const uk_post_resample *rs = c->resample;
    const size_t n_times = rs && rs->n_times ? (rs->n_times < PROFILE_MAX_TIMES ? rs->n_times : PROFILE_MAX_TIMES)
                                             : PROFILE_TIMES;
    const size_t N = c->mesh->n_nodes, P = c->roof ? c->roof->n : 0;
    const int with_roof = P > 0 && has_series(c, UK_RESULTS_ROOF_POSITIONS);
    double y0 = 0.0, x_min, x_max, unused;
    uk_series_probes *probes = NULL;
    UK_CALL(uk_series_probes_create(c->mesh, 0, NULL, NULL, &probes)); /* the surface alone: the line */
    if (s->tank.shape == UK_TANK_GEO) uk_series_probes_centroid(probes, c->mesh->nodes, &unused, &y0);
    status = uk_series_probes_line(probes, c->mesh->nodes, y0, &x_min, &x_max);
    uk_series_probes_destroy(&probes);
    UK_CALL(status);
    if (fabs(y0) < 1e-9 * (x_max - x_min)) y0 = 0.0; /* a symmetric surface's round-off: the x axis */
    double *xy = NULL, *nodes = NULL, *eta = NULL, *xs = NULL, *ys = NULL, *pos = NULL, *rx = NULL, *ry = NULL;
    double *work = NULL;
    size_t *row = NULL, n_row = 0;
    uk_plot_series curves[2 * PROFILE_MAX_TIMES];
    char labels[2 * PROFILE_MAX_TIMES][64];
    UK_CHECK_GOTO((xy = malloc(2 * PROFILE_SAMPLES * sizeof *xy)) && (nodes = malloc(3 * N * sizeof *nodes)) &&
                      (eta = malloc(N * sizeof *eta)) && (xs = malloc(PROFILE_SAMPLES * sizeof *xs)) &&
                      (ys = malloc(n_times * PROFILE_SAMPLES * sizeof *ys)) &&
                      (pos = malloc((3 * P + 1) * sizeof *pos)) && (row = malloc((P + 1) * sizeof *row)) &&
                      (rx = malloc((P + 1) * sizeof *rx)) && (ry = malloc((n_times * P + 1) * sizeof *ry)) &&
                      (work = malloc((3 * (N > P ? N : P) + 1) * sizeof *work)),
                  UK_ERR_NOMEM, "out of memory");
    for (size_t i = 0; i < PROFILE_SAMPLES; i++) {
        xs[i] = x_min + (x_max - x_min) * i / (PROFILE_SAMPLES - 1);
        xy[2 * i] = xs[i];
        xy[2 * i + 1] = y0;
    }
    UK_CALL_GOTO(uk_series_probes_create(c->mesh, PROFILE_SAMPLES, xy, NULL, &probes));
    if (with_roof) {
        /* the bottom-layer row on the x axis, sorted by x */
        double r = c->roof->radii[0];
        for (size_t i = 0; i < P; i++)
            if (c->roof->layer[i] == 0 && fabs(c->roof->positions[3 * i + 1] - y0) < 0.5 * r) row[n_row++] = i;
        for (size_t i = 1; i < n_row; i++)
            for (size_t j = i; j > 0 && c->roof->positions[3 * row[j]] < c->roof->positions[3 * row[j - 1]]; j--) {
                size_t tmp = row[j];
                row[j] = row[j - 1];
                row[j - 1] = tmp;
            }
        for (size_t i = 0; i < n_row; i++) rx[i] = c->roof->positions[3 * row[i]];
    }
    const double t_end = c->t[c->records - 1];
    size_t n_curves = 0;
    for (size_t m = 0; m < n_times; m++) {
        /* --times as given (between records: interpolated), else the records nearest the thesis's times */
        double want = t_end >= 1.5 ? 0.5 * m : t_end * m / (PROFILE_TIMES - 1);
        double tm = rs && rs->n_times ? rs->times[m] : c->t[record_near(c, want)];
        UK_CALL_GOTO(read_at(c, UK_RESULTS_NODES, tm, nodes, work, 3 * N));
        UK_CALL_GOTO(read_at(c, UK_RESULTS_ETA, tm, eta, work, N));
        double *y = ys + m * PROFILE_SAMPLES;
        UK_CALL_GOTO(uk_series_probes_eval(probes, nodes, eta, y));
        for (size_t i = 0; i < PROFILE_SAMPLES; i++) y[i] *= 1e3;
        snprintf(labels[n_curves], sizeof labels[0], "liquid surface, t = %.2f s", tm);
        curves[n_curves] = (uk_plot_series){labels[n_curves], PROFILE_SAMPLES, xs, y, (int)m, 0, 0};
        n_curves++;
        if (with_roof && n_row >= 2) {
            UK_CALL_GOTO(read_at(c, UK_RESULTS_ROOF_POSITIONS, tm, pos, work, 3 * P));
            double *yr = ry + m * n_row;
            for (size_t i = 0; i < n_row; i++)
                yr[i] = 1e3 * (pos[3 * row[i] + 2] - c->roof->positions[3 * row[i] + 2]);
            snprintf(labels[n_curves], sizeof labels[0], "roof bottom layer, t = %.2f s", tm);
            curves[n_curves] = (uk_plot_series){labels[n_curves], n_row, rx, yr, (int)m, 1, 1};
            n_curves++;
        }
    }
    char path[PATH_MAX_LEN];
    snprintf(path, sizeof path, "%s/profiles.png", dir);
    char title[128] = "Profiles along the x axis (y = 0)";
    if (y0 != 0.0) snprintf(title, sizeof title, "Profiles along the line y = %.4g m (through the surface's centroid)", y0);
    UK_CALL_GOTO(uk_plot_series_png(path, 1200, 700, title, "x (m)",
                                    with_roof ? "surface elevation and roof displacement dz (mm)"
                                              : "surface elevation (mm)",
                                    NULL, curves, n_curves));
    notify(c, path, "%s at %zu times", with_roof ? "surface and roof" : "surface", n_times);
cleanup:
    free(work);
    uk_series_probes_destroy(&probes);
    free(xy);
    free(nodes);
    free(eta);
    free(xs);
    free(ys);
    free(pos);
    free(row);
    free(rx);
    free(ry);
    return status;
}

/* --times: DIR/surface_times.csv, the elevation at every liquid-surface node
 * (tags surface and roof) at each time, and DIR/probes_times.csv, the probes
 * at those times; both linear in time between the records. */
static int surface_times(post_ctx *c, const char *dir)
{
    int status = UK_OK;
    const uk_post_resample *rs = c->resample;
    if (!rs || rs->n_times == 0 || !has_series(c, UK_RESULTS_ETA) || !uk_results_has_nodes(c->rd)) return UK_OK;
    const uk_scene *s = c->scene;
    const size_t N = c->mesh->n_nodes, nt = rs->n_times, K = s->output.n_probes;
    unsigned char *mark = NULL;
    double *nodes = NULL, *eta = NULL, *work = NULL, *data = NULL, *pdata = NULL, *pv = NULL, *xy = NULL;
    const double **cols = NULL;
    const char **names = NULL;
    char (*labels)[40] = NULL;
    uk_series_probes *probes = NULL;
    size_t n_surf = 0;
    UK_CHECK_GOTO((mark = calloc(N ? N : 1, 1)) && (nodes = malloc(3 * N * sizeof *nodes)) &&
                      (eta = malloc(N * sizeof *eta)) && (work = malloc(3 * N * sizeof *work)) &&
                      (data = malloc((4 + nt) * N * sizeof *data)) && (pdata = malloc((K + 1) * nt * sizeof *pdata)) &&
                      (pv = malloc((K + 1) * sizeof *pv)) && (xy = malloc((2 * K + 1) * sizeof *xy)) &&
                      (cols = calloc(4 + nt + K + 1, sizeof *cols)) && (names = calloc(4 + nt + K + 1, sizeof *names)) &&
                      (labels = calloc(nt, sizeof *labels)),
                  UK_ERR_NOMEM, "out of memory");
    for (size_t t = 0; t < c->mesh->n_tris; t++)
        if (c->mesh->tags[t] == UK_TAG_SURFACE || c->mesh->tags[t] == UK_TAG_ROOF)
            for (int k = 0; k < 3; k++) mark[c->mesh->tris[3 * t + k]] = 1;
    for (size_t v = 0; v < N; v++)
        if (mark[v]) {
            data[n_surf] = (double)v;
            for (int d = 0; d < 3; d++) data[(1 + d) * N + n_surf] = c->mesh->nodes[3 * v + d];
            n_surf++;
        }
    static const char *head[4] = {"node", "x", "y", "z"};
    for (int j = 0; j < 4; j++) {
        names[j] = head[j];
        cols[j] = data + j * N;
    }
    if (K) {
        for (size_t i = 0; i < K; i++) {
            xy[2 * i] = s->output.probes[i].x;
            xy[2 * i + 1] = s->output.probes[i].y;
        }
        UK_CALL_GOTO(uk_series_probes_create(c->mesh, K, xy, NULL, &probes));
    }
    for (size_t m = 0; m < nt; m++) {
        UK_CALL_GOTO(read_at(c, UK_RESULTS_NODES, rs->times[m], nodes, work, 3 * N));
        UK_CALL_GOTO(read_at(c, UK_RESULTS_ETA, rs->times[m], eta, work, N));
        double *col = data + (4 + m) * N;
        for (size_t i = 0; i < n_surf; i++) col[i] = eta[(size_t)data[i]];
        snprintf(labels[m], sizeof labels[0], "eta_%.9g", rs->times[m]);
        names[4 + m] = labels[m];
        cols[4 + m] = col;
        pdata[m] = rs->times[m];
        if (K) {
            UK_CALL_GOTO(uk_series_probes_eval(probes, nodes, eta, pv));
            for (size_t i = 0; i < K; i++) pdata[(1 + i) * nt + m] = pv[i];
        }
    }
    char path[PATH_MAX_LEN];
    snprintf(path, sizeof path, "%s/surface_times.csv", dir);
    const char **units = csv_units(4 + nt, "", "m"); /* node (an index), x, y, z, eta_T in m */
    UK_CHECK_GOTO(units, UK_ERR_NOMEM, "out of memory");
    status = uk_csv_write(path, 4 + nt, names, units, n_surf, cols);
    free(units);
    if (status != UK_OK) goto cleanup;
    notify(c, path, "eta (m) at %zu surface nodes x %zu time%s", n_surf, nt, nt == 1 ? "" : "s");
    if (K) {
        names[0] = "t";
        cols[0] = pdata;
        for (size_t i = 0; i < K; i++) {
            names[1 + i] = s->output.probes[i].name;
            cols[1 + i] = pdata + (1 + i) * nt;
        }
        snprintf(path, sizeof path, "%s/probes_times.csv", dir);
        units = csv_units(1 + K, "s", "m");
        UK_CHECK_GOTO(units, UK_ERR_NOMEM, "out of memory");
        status = uk_csv_write(path, 1 + K, names, units, nt, cols);
        free(units);
        if (status != UK_OK) goto cleanup;
        notify(c, path, "%zu probe%s x %zu time%s, m", K, K == 1 ? "" : "s", nt, nt == 1 ? "" : "s");
    }
cleanup:
    uk_series_probes_destroy(&probes);
    free(mark);
    free(nodes);
    free(eta);
    free(work);
    free(data);
    free(pdata);
    free(pv);
    free(xy);
    free(cols);
    free(names);
    free(labels);
    return status;
}

/* Where a point array of a VTK series comes from. */
typedef enum {
    FROM_SERIES,      /* the results series `series` as stored */
    FROM_PRESSURE,    /* the gauge pressure, hydrostatic included (uk_results_read_pressure) */
    FROM_PRESSURE_DYN, /* the dynamic pressure (uk_results_read_pressure) */
    FROM_VELOCITY,    /* the liquid velocity: the series, or derived from phi and q (uk_results_read_velocity) */
    FROM_DISPLACEMENT /* the roof's positions minus the initial roof's */
} vtk_source;

/* One point array of a VTK series. */
typedef struct {
    vtk_source from;
    const char *series; /* the results series it is read from (FROM_SERIES), else the one whose precision it has */
    const char *name;   /* VTK array name */
    int components;
    double *values;     /* [n][components], allocated once */
} vtk_array;

/* Digits of the numbered files: at least 4, enough for the last index. */
static int index_width(size_t n)
{
    int w = 1;
    for (size_t m = n > 0 ? n - 1 : 0; m >= 10 && w < 20; m /= 10) w++; /* a size_t has at most 20 digits */
    return w < 4 ? 4 : w;
}

static int remove_stale(const char *path)
{
    UK_CHECK(remove(path) == 0 || errno == ENOENT, UK_ERR_IO, "%s: cannot remove the old file: %s", path,
             strerror(errno));
    return UK_OK;
}

size_t uk_post_vtk_every(size_t records, size_t every)
{
    if (every > 0) return every;
    /* the smallest K with floor((records - 1) / K) <= FRAMES: at most FRAMES intervals after record 0 */
    return records > 0 ? (records - 1) / (UK_POST_VTK_FRAMES + 1) + 1 : 1;
}

/* 1 when a value of series `name` goes to VTK as float: float32 frames, or the series stored as float32. */
static int as_float(const post_ctx *c, const char *name)
{
    return !c->vtk.exact || (name && uk_h5io_reader_float32(c->rd, name));
}

/* DIR/<stem>_KKKK.vtk for every vtk_every-th record k (the number is the
 * record's), then DIR/<stem>.vtk.series listing exactly those. */
typedef int (*write_record_fn)(post_ctx *c, size_t k, const char *path, vtk_array *arrays, size_t n_arrays,
                               double *work);

static int write_series(post_ctx *c, const char *dir, const char *stem, vtk_array *arrays, size_t n_arrays,
                        double *work, write_record_fn write_record)
{
    int status = UK_OK;
    const size_t T = c->records, every = uk_post_vtk_every(T, c->vtk.every);
    const size_t n_frames = (T - 1) / every + 1;
    char (*files)[64] = NULL;
    const char **names = NULL;
    double *times = NULL;
    char series[PATH_MAX_LEN], path[PATH_MAX_LEN];
    snprintf(series, sizeof series, "%s/%s.vtk.series", dir, stem);
    UK_CALL(remove_stale(series)); /* a failure below must not leave an old series naming new files */
    UK_CHECK_GOTO((files = calloc(n_frames, sizeof *files)) && (names = calloc(n_frames, sizeof *names)) &&
                      (times = malloc(n_frames * sizeof *times)),
                  UK_ERR_NOMEM, "out of memory");
    const int w = index_width(T);
    for (size_t k = 0, f = 0; k < T; k++) {
        if (k % every != 0) { /* not a frame: an older post's file of this record would sit beside the series */
            char stale[PATH_MAX_LEN];
            snprintf(stale, sizeof stale, "%s/%s_%0*zu.vtk", dir, stem, w, k);
            UK_CALL_GOTO(remove_stale(stale));
            continue;
        }
        snprintf(files[f], sizeof files[f], "%s_%0*zu.vtk", stem, w, k);
        names[f] = files[f];
        times[f] = c->t[k];
        snprintf(path, sizeof path, "%s/%s", dir, files[f]);
        UK_CALL_GOTO(write_record(c, k, path, arrays, n_arrays, work));
        f++;
    }
    UK_CALL_GOTO(uk_vtk_write_series(series, names, times, n_frames));
    char list[256] = "";
    for (size_t a = 0; a < n_arrays; a++)
        snprintf(list + strlen(list), sizeof list - strlen(list), "%s%s", a ? ", " : "", arrays[a].name);
    char which[160];
    if (every == 1)
        snprintf(which, sizeof which, "every record");
    else
        snprintf(which, sizeof which, "records 0, %zu, .. %zu of %zu (every %zu%s; --vtk-every 1 for all)", every,
                 (n_frames - 1) * every, T, every, c->vtk.every ? "" : ": about " UK_POST_VTK_FRAMES_TEXT " frames");
    notify(c, series, "%zu file%s %s .. %s: %s, t = %g .. %g s, point data: %s, %s", n_frames,
           n_frames == 1 ? "" : "s", files[0], files[n_frames - 1], which, times[0], times[n_frames - 1],
           n_arrays ? list : "none",
           c->vtk.exact ? "as stored (float64 unless float32 results)" : "float32 (--vtk-double: as stored)");
cleanup:
    free(files);
    free(names);
    free(times);
    return status;
}

static int surface_record(post_ctx *c, size_t k, const char *path, vtk_array *arrays, size_t n_arrays, double *nodes)
{
    size_t N = c->mesh->n_nodes;
    uk_vtk_field fields[8];
    UK_CALL(uk_results_read_nodes(c->rd, c->mesh, k, nodes));
    for (size_t a = 0; a < n_arrays; a++) {
        vtk_array *r = &arrays[a];
        switch (r->from) {
        case FROM_PRESSURE:
        case FROM_PRESSURE_DYN:
            UK_CALL(uk_results_read_pressure(c->rd, c->mesh, k, nodes, c->rho, c->g, r->from == FROM_PRESSURE_DYN,
                                             r->values));
            break;
        case FROM_VELOCITY: UK_CALL(uk_results_read_velocity(c->rd, c->mesh, k, r->values, c->vtk_work)); break;
        default: UK_CALL(uk_h5io_reader_read(c->rd, r->series, k, r->values, (size_t)r->components * N)); break;
        }
        /* each array in the precision of the series it comes from (float32 ones exactly), or float32 frames */
        fields[a] = (uk_vtk_field){r->name, r->components, r->values, as_float(c, r->series)};
    }
    char title[256];
    snprintf(title, sizeof title, "ukiyane liquid boundary at t = %.9g s of %.200s", c->t[k],
             c->scene_file && *c->scene_file ? c->scene_file : c->path);
    /* float points when the positions come from float32 data (nodes, or eta in a file without nodes) */
    const int f32 = as_float(c, has_series(c, UK_RESULTS_NODES) ? UK_RESULTS_NODES : UK_RESULTS_ETA);
    uk_vtk_style style = {title, c->vtk.encoding, f32};
    return uk_vtk_write_mesh(path, c->mesh, nodes, fields, n_arrays, NULL, 0, &style);
}

static int roof_record(post_ctx *c, size_t k, const char *path, vtk_array *arrays, size_t n_arrays, double *pos)
{
    size_t P = c->roof->n;
    uk_vtk_field fields[8];
    UK_CALL(uk_h5io_reader_read(c->rd, UK_RESULTS_ROOF_POSITIONS, k, pos, 3 * P));
    for (size_t a = 0; a < n_arrays; a++) {
        if (arrays[a].from == FROM_SERIES)
            UK_CALL(uk_h5io_reader_read(c->rd, arrays[a].series, k, arrays[a].values, 3 * P));
        else /* displacement from the initial roof */
            for (size_t i = 0; i < 3 * P; i++) arrays[a].values[i] = pos[i] - c->roof->positions[i];
        fields[a] = (uk_vtk_field){arrays[a].name, arrays[a].components, arrays[a].values,
                                   as_float(c, arrays[a].series)};
    }
    char title[256];
    snprintf(title, sizeof title, "ukiyane roof particles at t = %.9g s of %.200s", c->t[k],
             c->scene_file && *c->scene_file ? c->scene_file : c->path);
    uk_vtk_field bond_field = {"bond_force", 1, c->bond_force, as_float(c, UK_RESULTS_BOND_FORCES)};
    uk_vtk_bonds bonds = {c->bond_pairs, c->n_bonds, &bond_field, 1};
    if (c->bond_pairs) UK_CALL(uk_h5io_reader_read(c->rd, UK_RESULTS_BOND_FORCES, k, c->bond_force, c->n_bonds));
    uk_vtk_style style = {title, c->vtk.encoding, as_float(c, UK_RESULTS_ROOF_POSITIONS)};
    return uk_vtk_write_particles(path, c->roof, pos, fields, n_arrays, c->bond_pairs ? &bonds : NULL, &style);
}

/* The pore springs of the roof for its VTK series, from /roof/bonds (check_series
 * made sure a file with bond_forces has them, as many as the series has values). */
static int load_bonds(post_ctx *c)
{
    const uk_h5io_bonds *b = uk_h5io_reader_bonds(c->rd);
    if (!has_series(c, UK_RESULTS_BOND_FORCES) || !b || b->n == 0) return UK_OK;
    UK_CHECK(c->bond_force = malloc(b->n * sizeof *c->bond_force), UK_ERR_NOMEM, "out of memory");
    c->bond_pairs = b->pairs;
    c->n_bonds = b->n;
    return UK_OK;
}

static int surface_vtk(post_ctx *c, const char *dir)
{
    int status = UK_OK;
    size_t N = c->mesh->n_nodes;
    const char *p_series = uk_results_pressure_series(c->rd);
    /* velocity: stored, or derived from phi and q (whose precision it then has) */
    const char *v_series = has_series(c, UK_RESULTS_VELOCITY) ? UK_RESULTS_VELOCITY
                           : uk_h5io_reader_float32(c->rd, UK_RESULTS_PHI) ? UK_RESULTS_PHI
                                                                             : UK_RESULTS_Q;
    vtk_array arrays[6];
    size_t n = 0;
    double *nodes = NULL;
    if (has_series(c, UK_RESULTS_PHI)) arrays[n++] = (vtk_array){FROM_SERIES, UK_RESULTS_PHI, "phi", 1, NULL};
    if (has_series(c, UK_RESULTS_Q)) arrays[n++] = (vtk_array){FROM_SERIES, UK_RESULTS_Q, "q", 1, NULL};
    if (has_series(c, UK_RESULTS_ETA)) arrays[n++] = (vtk_array){FROM_SERIES, UK_RESULTS_ETA, "eta", 1, NULL};
    if (uk_results_has_pressure(c->rd)) {
        arrays[n++] = (vtk_array){FROM_PRESSURE, p_series, "pressure", 1, NULL};
        arrays[n++] = (vtk_array){FROM_PRESSURE_DYN, p_series, "pressure_dynamic", 1, NULL};
    }
    if (uk_results_has_velocity(c->rd)) arrays[n++] = (vtk_array){FROM_VELOCITY, v_series, "velocity", 3, NULL};
    if (!uk_results_has_nodes(c->rd)) {
        UK_CHECK(n == 0, UK_ERR_INPUT,
                 "%s: has series '%s' but no '" UK_RESULTS_NODES "' (node positions [N,3] m), needed for the "
                 "surface VTK series",
                 c->path, arrays[0].series);
        return UK_OK; /* no liquid in this run */
    }
    UK_CHECK_GOTO((nodes = malloc(3 * N * sizeof *nodes)) && (c->vtk_work = malloc(3 * N * sizeof *c->vtk_work)),
                  UK_ERR_NOMEM, "out of memory");
    for (size_t a = 0; a < n; a++)
        UK_CHECK_GOTO(arrays[a].values = malloc((size_t)arrays[a].components * N * sizeof(double)), UK_ERR_NOMEM,
                      "out of memory");
    UK_CALL_GOTO(write_series(c, dir, "surface", arrays, n, nodes, surface_record));
cleanup:
    free(nodes);
    free(c->vtk_work);
    c->vtk_work = NULL;
    for (size_t a = 0; a < n; a++) free(arrays[a].values);
    return status;
}

static int roof_vtk(post_ctx *c, const char *dir)
{
    int status = UK_OK;
    if (!c->roof || !has_series(c, UK_RESULTS_ROOF_POSITIONS)) return UK_OK;
    size_t P = c->roof->n;
    vtk_array all[] = {{FROM_DISPLACEMENT, UK_RESULTS_ROOF_POSITIONS, "displacement", 3, NULL},
                       {FROM_SERIES, UK_RESULTS_ROOF_VELOCITIES, "velocity", 3, NULL},
                       {FROM_SERIES, UK_RESULTS_ROOF_FORCES, "force", 3, NULL},
                       {FROM_SERIES, UK_RESULTS_ROOF_ROTATIONS, "rotation", 3, NULL}};
    vtk_array arrays[4];
    size_t n = 0;
    double *pos = NULL;
    for (size_t a = 0; a < sizeof all / sizeof all[0]; a++)
        if (all[a].from != FROM_SERIES || has_series(c, all[a].series)) arrays[n++] = all[a];
    UK_CHECK_GOTO(pos = malloc(3 * P * sizeof *pos), UK_ERR_NOMEM, "out of memory");
    for (size_t a = 0; a < n; a++)
        UK_CHECK_GOTO(arrays[a].values = malloc(3 * P * sizeof(double)), UK_ERR_NOMEM, "out of memory");
    UK_CALL_GOTO(load_bonds(c));
    UK_CALL_GOTO(write_series(c, dir, "roof", arrays, n, pos, roof_record));
cleanup:
    free(pos);
    for (size_t a = 0; a < n; a++) free(arrays[a].values);
    return status;
}

/* The --probe points appended to the scene's probes (the parsed copy post owns). */
static int add_probes(post_ctx *c)
{
    const uk_post_resample *r = c->resample;
    if (!r || r->n_probes == 0) return UK_OK;
    uk_output_settings *o = &c->scene->output;
    for (size_t i = 0; i < r->n_probes; i++)
        for (size_t j = 0; j < o->n_probes; j++)
            UK_CHECK(strcmp(r->names[i], o->probes[j].name) != 0, UK_ERR_INPUT,
                     "--probe %s: the scene already has a probe of that name (expected a new name)", r->names[i]);
    uk_probe *p = realloc(o->probes, (o->n_probes + r->n_probes) * sizeof *p);
    UK_CHECK(p, UK_ERR_NOMEM, "out of memory");
    o->probes = p;
    for (size_t i = 0; i < r->n_probes; i++) {
        size_t len = strlen(r->names[i]) + 1;
        char *name = malloc(len);
        UK_CHECK(name, UK_ERR_NOMEM, "out of memory");
        memcpy(name, r->names[i], len);
        p[o->n_probes++] = (uk_probe){name, r->xy[2 * i], r->xy[2 * i + 1]};
    }
    return UK_OK;
}

int uk_post_results(const char *h5_path, const char *out_dir, const char *vtk_dir, uk_vtk_encoding vtk_encoding,
                    uk_post_notify notify_fn, void *ctx)
{
    return uk_post_results_resampled(h5_path, out_dir, vtk_dir, vtk_encoding, NULL, notify_fn, ctx);
}

int uk_post_results_resampled(const char *h5_path, const char *out_dir, const char *vtk_dir,
                              uk_vtk_encoding vtk_encoding, const uk_post_resample *resample,
                              uk_post_notify notify_fn, void *ctx)
{
    const uk_post_vtk_options vtk = {vtk_encoding, 1, 1};
    return uk_post_results_with(h5_path, out_dir, vtk_dir, &vtk, resample, notify_fn, ctx);
}

int uk_post_results_with(const char *h5_path, const char *out_dir, const char *vtk_dir,
                         const uk_post_vtk_options *vtk, const uk_post_resample *resample, uk_post_notify notify_fn,
                         void *ctx)
{
    int status = UK_OK;
    post_ctx c = {.path = h5_path, .vtk = {UK_VTK_BINARY, 1, 1}, .notify = notify_fn, .ctx = ctx,
                  .resample = resample};
    if (vtk) c.vtk = *vtk;
    UK_CHECK(h5_path && *h5_path, UK_ERR_INPUT, "uk_post_results: no file name given");
    UK_CALL_GOTO(uk_h5io_reader_open(h5_path, &c.rd));
    UK_CALL_GOTO(uk_h5io_case_read(h5_path, &c.mesh, &c.roof, &c.scene_text, &c.scene_file));
    c.records = uk_h5io_reader_records(c.rd);
    UK_CHECK_GOTO(c.records > 0, UK_ERR_INPUT, "%s: has no complete time record yet (did the solve start?)",
                  h5_path);
    UK_CHECK_GOTO(c.t = malloc(c.records * sizeof *c.t), UK_ERR_NOMEM, "out of memory");
    for (size_t k = 0; k < c.records; k++) UK_CALL_GOTO(uk_h5io_reader_time(c.rd, k, &c.t[k]));
    UK_CALL_GOTO(check_series(&c));
    /* displacements are from the roof at rest, as the solve began (after its
     * static balance: the linear roof's sags by centimetres from the packing) */
    if (c.roof && has_series(&c, UK_RESULTS_ROOF_POSITIONS))
        UK_CALL_GOTO(uk_h5io_reader_read(c.rd, UK_RESULTS_ROOF_POSITIONS, 0, c.roof->positions, 3 * c.roof->n));
    if (out_dir) {
        UK_CALL_GOTO(load_scene(&c));
        UK_CALL_GOTO(add_probes(&c));
        UK_CALL_GOTO(check_times(&c));
        UK_CALL_GOTO(uk_fs_mkdirs(out_dir));
        UK_CALL_GOTO(wave_heights(&c, out_dir));
        UK_CALL_GOTO(roof_displacement(&c, out_dir));
        UK_CALL_GOTO(excitation_plot(&c, out_dir));
        UK_CALL_GOTO(profiles(&c, out_dir));
        UK_CALL_GOTO(surface_times(&c, out_dir));
        uk_summary_input in = {h5_path, c.scene_file, c.rd, c.mesh, c.roof, c.scene, c.records, c.t,
                               c.n_probes, c.probe_data};
        UK_CALL_GOTO(uk_summary_write(&in, out_dir, c.notify, c.ctx));
    }
    if (vtk_dir) {
        UK_CALL_GOTO(load_scene(&c));
        c.rho = c.scene->liquid.density;
        c.g = c.scene->gravity;
        UK_CALL_GOTO(uk_fs_mkdirs(vtk_dir));
        UK_CALL_GOTO(surface_vtk(&c, vtk_dir));
        UK_CALL_GOTO(roof_vtk(&c, vtk_dir));
    }
cleanup:
    uk_h5io_reader_close(&c.rd);
    uk_mesh_destroy(&c.mesh);
    uk_roof_destroy(&c.roof);
    uk_scene_destroy(&c.scene);
    free(c.scene_text);
    free(c.scene_file);
    free(c.t);
    free(c.bond_force);
    free(c.probe_data);
    return status;
}
