/* Tests of ukiyane-post on results files: probe interpolation (uk_series),
 * wave-height CSV and plot, roof displacement CSV, VTK series (read back by
 * VTK's own reader), error paths, and the program on case and results files.
 *
 * The results files are synthetic: the surface (and roof-bottom) nodes are
 * set to z = eta(x, y, t) = 0.01 x sin t + 0.002 y (still level z = 0; under
 * the roof z = -draft + eta), linear in x and y, so barycentric interpolation
 * inside a triangle and linear interpolation along an edge reproduce it to
 * rounding. */
#include "uk_test_support.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "uk_error.h"
#include "uk_h5io.h"
#include "uk_mesh.h"
#include "uk_mesher.h"
#include "uk_plot.h"
#include "uk_post.h"
#include "uk_results.h"
#include "uk_roof.h"
#include "uk_roof_pack.h"
#include "uk_scene.h"
#include "uk_series.h"

/* ---- helpers --------------------------------------------------------------------------- */

static double eta_of(double x, double y, double t)
{
    return 0.01 * x * sin(t) + 0.002 * y; /* m */
}


/* Remove a test's temp folder (and free its name). */
static void remove_dir(char *dir)
{
    char cmd[4200];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    assert_int_equal(uk_test_run(cmd, NULL), 0);
    free(dir);
}

static uk_scene *scene_of(const char *text)
{
    uk_scene *s = NULL;
    int rc = uk_scene_load_text(text, "test-scene.yaml", ".", &s);
    if (rc != UK_OK) fprintf(stderr, "scene: %s\n", uk_error_message());
    assert_int_equal(rc, UK_OK);
    return s;
}

static uk_mesh *mesh_of(const uk_scene *s, const uk_roof *roof)
{
    uk_mesh *m = NULL;
    int rc = uk_mesher_build(s, roof, 1.0, &m, NULL);
    if (rc != UK_OK) fprintf(stderr, "mesher: %s\n", uk_error_message());
    assert_int_equal(rc, UK_OK);
    return m;
}

/* The box scene's mesh, built once for the tests that use it (gmsh takes most of the time). */
static uk_mesh *box_mesh_cache;

static uk_mesh *box_mesh(const uk_scene *s)
{
    if (!box_mesh_cache) box_mesh_cache = mesh_of(s, NULL);
    uk_mesh *m = NULL;
    assert_int_equal(uk_mesh_create(box_mesh_cache->n_nodes, box_mesh_cache->n_tris, &m), UK_OK);
    memcpy(m->nodes, box_mesh_cache->nodes, 3 * m->n_nodes * sizeof *m->nodes);
    memcpy(m->tris, box_mesh_cache->tris, 3 * m->n_tris * sizeof *m->tris);
    memcpy(m->tags, box_mesh_cache->tags, m->n_tris * sizeof *m->tags);
    return m;
}

static int teardown_group(void **state)
{
    (void)state;
    uk_mesh_destroy(&box_mesh_cache);
    return 0;
}

/* 1 for nodes of surface and roof triangles. */
static unsigned char *surface_nodes(const uk_mesh *m)
{
    unsigned char *mark = calloc(m->n_nodes, 1);
    assert_non_null(mark);
    for (size_t t = 0; t < m->n_tris; t++)
        if (m->tags[t] == UK_TAG_SURFACE || m->tags[t] == UK_TAG_ROOF)
            for (int k = 0; k < 3; k++) mark[m->tris[3 * t + k]] = 1;
    return mark;
}

static const char *box_text =
    "tank: {shape: box, length: 1.0, width: 0.4, liquid_depth: 0.3, height: 0.5}\n"
    "mesh: {size: 0.1}\n"
    "excitation: {type: sine, axis: x, amplitude: 0.05, frequency: 0.8}\n"
    "time: {end: 1.0, step: 0.01}\n"
    "output:\n"
    "  interval: 0.25\n"
    "  probes:\n"
    "    - {name: mid, x: 0.1, y: 0.05}\n"
    "    - {name: off, x: -0.23, y: -0.11}\n"
    "    - {name: right, x: 0.5, y: 0.07}\n";

static const char *roof_text =
    "tank: {shape: cylinder, radius: 0.5, liquid_depth: 0.4, height: 0.8}\n"
    "mesh: {size: 0.12}\n"
    "excitation: {type: sine, axis: x, amplitude: 0.05, frequency: 0.875}\n"
    "time: {end: 1.0, step: 0.01}\n"
    "output:\n"
    "  interval: 0.25\n"
    "  probes:\n"
    "    - {name: right, x: 0.5, y: 0.0}\n"
    "    - {name: under, x: 0.1, y: 0.05}\n"
    "    - {name: gap, x: 0.0, y: 0.48}\n"
    "roof:\n"
    "  type: plate\n"
    "  particle_radius: 0.04\n"
    "  density: 950.0\n"
    "  layers: 2\n"
    "  rim_gap: 0.05\n"
    "  track:\n"
    "    - {name: centre, x: 0.0, y: 0.0}\n"
    "    - {name: edge, x: 0.4, y: 0.0}\n";

#define N_RECORDS 5
#define DT 0.25 /* s between records */

/* Which series a synthetic results file gets (NO_BONDS: roof series without
 * /roof/bonds; NO_ETA: the liquid's series but eta; FLOAT32: the fields on
 * nodes, particles and springs stored as float32, as output.precision float32 does). */
enum { WITH_LIQUID = 1, WITH_NODES = 2, WITH_ROOF = 4, NO_BONDS = 8, NO_ETA = 16, FLOAT32 = 32, DYNAMIC = 64 };

/* Synthetic pore springs: particle i to i + 1, rest length their distance. */
static uk_h5io_bonds *chain_bonds(const uk_roof *roof)
{
    size_t B = roof->n - 1;
    uk_h5io_bonds *b = malloc(sizeof *b);
    int32_t *pairs = malloc(2 * B * sizeof *pairs);
    double *len = malloc(B * sizeof *len);
    assert_true(b && pairs && len);
    for (size_t i = 0; i < B; i++) {
        pairs[2 * i] = (int32_t)i;
        pairs[2 * i + 1] = (int32_t)(i + 1);
        double d[3];
        for (int k = 0; k < 3; k++) d[k] = roof->positions[3 * (i + 1) + k] - roof->positions[3 * i + k];
        len[i] = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    }
    *b = (uk_h5io_bonds){B, pairs, len};
    return b;
}

static void free_bonds(uk_h5io_bonds *b)
{
    if (!b) return;
    free((void *)b->pairs);
    free((void *)b->rest_length);
    free(b);
}

/* Write a results file for scene `text` with N_RECORDS records of the known
 * field; the roof particles move by (0.001 k, -0.002 k, 0.01 k x0) at record k
 * and pore spring j of chain_bonds carries 0.5 k + j N. */
static void write_results(const char *path, const char *text, const uk_mesh *m, const uk_roof *roof, int what)
{
    size_t N = m->n_nodes, P = roof ? roof->n : 0, B = roof && P > 1 ? P - 1 : 0;
    uk_h5io_series all[] = {
        {UK_RESULTS_NODES, 2, {N, 3}, "m", "node positions", 0},
        {UK_RESULTS_PHI, 1, {N}, "m^2/s", "potential", 0},
        {UK_RESULTS_ETA, 1, {N}, "m", "elevation", 0},
        {UK_RESULTS_PRESSURE, 1, {N}, "Pa", "pressure", 0},
        {UK_RESULTS_VELOCITY, 2, {N, 3}, "m/s", "velocity", 0},
        {UK_RESULTS_ACCELERATION, 1, {3}, "m/s^2", "base acceleration", 0},
        {UK_RESULTS_ROOF_POSITIONS, 2, {P, 3}, "m", "roof positions", 0},
        {UK_RESULTS_ROOF_VELOCITIES, 2, {P, 3}, "m/s", "roof velocities", 0},
        {UK_RESULTS_ROOF_FORCES, 2, {P, 3}, "N", "roof forces", 0},
        {UK_RESULTS_BOND_FORCES, 1, {B}, "N", "bond forces", 0},
    };
    if (what & DYNAMIC) { /* format 3: the dynamic pressure, no velocity */
        all[3] = (uk_h5io_series){UK_RESULTS_PRESSURE_DYNAMIC, 1, {N}, "Pa", "dynamic pressure", 0};
    }
    uk_h5io_series series[10];
    double *bufs[10];
    size_t n = 0;
    int pick[10] = {what & WITH_NODES, what & WITH_LIQUID, (what & WITH_LIQUID) && !(what & NO_ETA), what & WITH_LIQUID,
                    (what & WITH_LIQUID) && !(what & DYNAMIC), 1, what & WITH_ROOF, what & WITH_ROOF, what & WITH_ROOF, (what & WITH_ROOF) && B};
    int slot[10];
    for (int i = 0; i < 10; i++) {
        slot[i] = -1;
        if (!pick[i]) continue;
        slot[i] = (int)n;
        series[n] = all[i];
        series[n].float32 = (what & FLOAT32) && all[i].rank > 0 && all[i].dims[0] != 3;
        size_t count = 1;
        for (int d = 0; d < all[i].rank; d++) count *= all[i].dims[d];
        bufs[n] = calloc(count ? count : 1, sizeof(double));
        assert_non_null(bufs[n]);
        n++;
    }
    uk_h5io_bonds *bonds = roof && B && !(what & NO_BONDS) ? chain_bonds(roof) : NULL;
    uk_h5io_results_info info = {m, roof, text, "scenes/test-scene.yaml", "case.h5", bonds, 0.0, 0.0, NULL, 0, 0};
    uk_h5io_results *res = NULL;
    int rc = uk_h5io_results_create(path, &info, series, n, &res);
    if (rc != UK_OK) fprintf(stderr, "results: %s\n", uk_error_message());
    assert_int_equal(rc, UK_OK);
    unsigned char *mark = surface_nodes(m);
    for (int k = 0; k < N_RECORDS; k++) {
        double t = DT * k;
        for (size_t v = 0; v < N; v++) {
            const double *x = m->nodes + 3 * v;
            double e = mark[v] ? eta_of(x[0], x[1], t) : 0.0;
            if (slot[0] >= 0) {
                bufs[slot[0]][3 * v] = x[0];
                bufs[slot[0]][3 * v + 1] = x[1];
                bufs[slot[0]][3 * v + 2] = x[2] + e;
            }
            if (slot[1] >= 0) bufs[slot[1]][v] = x[0] + 2.0 * x[1] + t;
            if (slot[2] >= 0) bufs[slot[2]][v] = e;
            /* p = -rho g z0 (0 on the surface): p_dyn = p + rho g (z0 + e) = rho g e */
            if (slot[3] >= 0) bufs[slot[3]][v] = what & DYNAMIC ? 1000.0 * 9.81 * e : -1000.0 * 9.81 * x[2];
            if (slot[4] >= 0)
                for (int d = 0; d < 3; d++) bufs[slot[4]][3 * v + d] = 0.1 * (d + 1) * t;
        }
        bufs[slot[5]][0] = 0.05 * sin(2 * M_PI * 0.8 * t);
        for (size_t i = 0; i < P && slot[6] >= 0; i++) {
            const double *x0 = roof->positions + 3 * i;
            double d[3] = {0.001 * k, -0.002 * k, 0.01 * k * x0[0]};
            for (int a = 0; a < 3; a++) {
                bufs[slot[6]][3 * i + a] = x0[a] + d[a];
                bufs[slot[7]][3 * i + a] = d[a] / DT;
                bufs[slot[8]][3 * i + a] = (a == 2 ? -9.81 : 0.0) * (double)(i + 1);
            }
        }
        for (size_t j = 0; j < B && slot[9] >= 0; j++) bufs[slot[9]][j] = 0.5 * k + (double)j;
        const double *data[10];
        for (size_t i = 0; i < n; i++) data[i] = bufs[i];
        assert_int_equal(uk_h5io_results_append(res, t, data), UK_OK);
    }
    assert_int_equal(uk_h5io_results_close(&res), UK_OK);
    for (size_t i = 0; i < n; i++) free(bufs[i]);
    free(mark);
    free_bonds(bonds);
}

/* A CSV file read back: header names and rows of numbers. */
typedef struct {
    int n_cols, n_rows;
    char names[32][64];
    double v[64][32];
} csv_table;

static void read_csv(const char *path, csv_table *tab)
{
    FILE *f = fopen(path, "r");
    assert_non_null(f);
    char line[4096];
    memset(tab, 0, sizeof *tab);
    assert_non_null(fgets(line, sizeof line, f));
    line[strcspn(line, "\r\n")] = '\0';
    for (char *tok = strtok(line, ","); tok; tok = strtok(NULL, ",")) {
        assert_true(tab->n_cols < 32);
        snprintf(tab->names[tab->n_cols++], 64, "%s", tok);
    }
    while (fgets(line, sizeof line, f)) {
        assert_true(tab->n_rows < 64);
        int c = 0;
        for (char *tok = strtok(line, ",\r\n"); tok; tok = strtok(NULL, ",\r\n")) tab->v[tab->n_rows][c++] = atof(tok);
        assert_int_equal(c, tab->n_cols);
        tab->n_rows++;
    }
    fclose(f);
}

static int column(const csv_table *tab, const char *name)
{
    for (int c = 0; c < tab->n_cols; c++)
        if (strcmp(tab->names[c], name) == 0) return c;
    fail_msg("no column '%s'", name);
    return -1;
}

static int vtk_check(const char *args)
{
    char cmd[8192], *out = NULL;
    snprintf(cmd, sizeof cmd, "/usr/bin/python3 tests/support/vtk_check.py %s 2>&1", args);
    int rc = uk_test_run(cmd, &out);
    if (rc != 0) fprintf(stderr, "%s\n%s", cmd, out ? out : "");
    free(out);
    return rc;
}

static int n_notes;
static void count_note(void *ctx, const char *path, const char *summary)
{
    (void)ctx;
    (void)summary;
    if (path) n_notes++; /* files written; the summary's short text (path NULL) is not one */
}

/* ---- uk_series on a box mesh -------------------------------------------------------- */

static void test_probes_box(void **state)
{
    (void)state;
    uk_scene *s = scene_of(box_text);
    uk_mesh *m = box_mesh(s);
    unsigned char *mark = surface_nodes(m);
    /* interior points; one exactly on the wall x = L/2 (read from a triangle); one
     * 1e-3 m outside it (read at the contact line, at (L/2, y)) */
    const double xy[] = {0.1, 0.05, -0.23, -0.11, 0.5, 0.07, 0.501, -0.13, -0.37, 0.199};
    const double ex[] = {0.1, -0.23, 0.5, 0.5, -0.37};
    const double ey[] = {0.05, -0.11, 0.07, -0.13, 0.199};
    const size_t K = 5;
    uk_series_probes *p = NULL;
    assert_int_equal(uk_series_probes_create(m, K, xy, NULL, &p), UK_OK);
    double *nodes = malloc(3 * m->n_nodes * sizeof *nodes), out[5];
    assert_non_null(nodes);

    /* linear mode: the surface moves only vertically */
    for (int k = 0; k < N_RECORDS; k++) {
        double t = DT * k;
        for (size_t v = 0; v < m->n_nodes; v++) {
            memcpy(nodes + 3 * v, m->nodes + 3 * v, 3 * sizeof *nodes);
            if (mark[v]) nodes[3 * v + 2] = eta_of(nodes[3 * v], nodes[3 * v + 1], t);
        }
        assert_int_equal(uk_series_probes_eval(p, nodes, NULL, out), UK_OK);
        for (size_t i = 0; i < K; i++) /* 1e-12 m: a linear field, exact up to rounding (~1e-17 m) */
            assert_true(fabs(out[i] - eta_of(ex[i], ey[i], t)) <= 1e-12);
    }
    assert_int_equal(uk_series_probes_where(p, 0, NULL), UK_SERIES_TRIANGLE);
    assert_int_equal(uk_series_probes_where(p, 2, NULL), UK_SERIES_TRIANGLE);
    double dist = 0;
    assert_int_equal(uk_series_probes_where(p, 3, &dist), UK_SERIES_EDGE);
    assert_true(fabs(dist - 1e-3) <= 1e-12); /* the wall is straight: the distance is the offset */
    /* located once: one search per probe, none for the later records */
    assert_int_equal(uk_series_probes_searches(p), K);

    /* nonlinear mode: nodes move horizontally by a map that keeps the box's
     * outline, x' = x + 0.1 (L^2/4 - x^2), y' = y + 0.2 (W^2/4 - y^2); z = eta(x', y') */
    for (int k = 0; k < N_RECORDS; k++) {
        double t = DT * k, a = 0.1 * sin(t + 0.3);
        for (size_t v = 0; v < m->n_nodes; v++) {
            const double *x = m->nodes + 3 * v;
            double xn = x[0], yn = x[1];
            if (mark[v]) {
                xn = x[0] + a * (0.25 - x[0] * x[0]);
                yn = x[1] + 2.0 * a * (0.04 - x[1] * x[1]);
            }
            nodes[3 * v] = xn;
            nodes[3 * v + 1] = yn;
            nodes[3 * v + 2] = mark[v] ? eta_of(xn, yn, t) : x[2];
        }
        assert_int_equal(uk_series_probes_eval(p, nodes, NULL, out), UK_OK);
        for (size_t i = 0; i < K; i++) /* 1e-12 m: still linear in the moved positions */
            assert_true(fabs(out[i] - eta_of(ex[i], ey[i], t)) <= 1e-12);
    }
    assert_true(uk_series_probes_searches(p) > K);

    /* per-node values instead of z: interpolate phi = x + 2 y */
    double *phi = malloc(m->n_nodes * sizeof *phi);
    assert_non_null(phi);
    for (size_t v = 0; v < m->n_nodes; v++) phi[v] = nodes[3 * v] + 2.0 * nodes[3 * v + 1];
    assert_int_equal(uk_series_probes_eval(p, nodes, phi, out), UK_OK);
    for (size_t i = 0; i < K; i++) assert_true(fabs(out[i] - (ex[i] + 2.0 * ey[i])) <= 1e-12);
    free(phi);
    uk_series_probes_destroy(&p);
    assert_null(p);

    /* a probe far outside the tank is an error naming it */
    const double far[] = {0.8, 0.0};
    const char *names[] = {"outside"};
    assert_int_equal(uk_series_probes_create(m, 1, far, names, &p), UK_OK);
    assert_int_equal(uk_series_probes_eval(p, m->nodes, NULL, out), UK_ERR_INPUT);
    assert_non_null(strstr(uk_error_message(), "outside"));
    uk_series_probes_destroy(&p);
    uk_series_probes_destroy(&p); /* NULL is fine */
    free(nodes);
    free(mark);
    uk_mesh_destroy(&m);
    uk_scene_destroy(&s);
}

/* Cylinder: probes on the wall read the contact line (the chordal polygon). */
static void test_probes_cylinder_wall(void **state)
{
    (void)state;
    uk_scene *s = scene_of("tank: {shape: cylinder, radius: 0.5, liquid_depth: 0.3, height: 0.5}\n"
                           "mesh: {size: 0.12}\ntime: {end: 1.0}\n");
    uk_mesh *m = mesh_of(s, NULL);
    unsigned char *mark = surface_nodes(m);
    const double R = 0.5, th[] = {0.0, 0.3, 2.0, M_PI};
    double xy[8], out[4];
    for (int i = 0; i < 4; i++) {
        xy[2 * i] = R * cos(th[i]);
        xy[2 * i + 1] = R * sin(th[i]);
    }
    uk_series_probes *p = NULL;
    assert_int_equal(uk_series_probes_create(m, 4, xy, NULL, &p), UK_OK);
    double *nodes = malloc(3 * m->n_nodes * sizeof *nodes);
    assert_non_null(nodes);
    double t = 0.7;
    for (size_t v = 0; v < m->n_nodes; v++) {
        memcpy(nodes + 3 * v, m->nodes + 3 * v, 3 * sizeof *nodes);
        if (mark[v]) nodes[3 * v + 2] = eta_of(nodes[3 * v], nodes[3 * v + 1], t);
    }
    assert_int_equal(uk_series_probes_eval(p, nodes, NULL, out), UK_OK);
    int n_edge = 0;
    for (int i = 0; i < 4; i++) {
        double d = 0;
        uk_series_where w = uk_series_probes_where(p, (size_t)i, &d);
        n_edge += w == UK_SERIES_EDGE;
        /* the value is eta at the nearest contact-line point, d away (d <= the chord's
         * sag h^2/(8R) ~ 4e-3 m): |error| <= |grad eta| d, plus 1e-12 m rounding */
        double grad = hypot(0.01 * sin(t), 0.002);
        assert_true(d <= 5e-3);
        assert_true(fabs(out[i] - eta_of(xy[2 * i], xy[2 * i + 1], t)) <= grad * d + 1e-12);
    }
    assert_true(n_edge >= 1); /* theta = 0.3 is not a mesh node */
    free(nodes);
    free(mark);
    uk_series_probes_destroy(&p);
    uk_mesh_destroy(&m);
    uk_scene_destroy(&s);
}

/* The profile line (uk_series_probes_centroid, _line): on the box's surface
 * moved to be centred at (0.3, -0.1), the centroid is that point and the line
 * through it spans the box's length, x in [-0.2, 0.8], to round-off (1e-12 m);
 * a line beside the surface is an error.  On the cylinder's chordal polygon
 * the line y = 0.3 spans x = +-sqrt(R^2 - 0.3^2) less at most the chord's
 * sag h^2 / (8 R) (h <= 0.12 m: 3.6e-3 m). */
static void test_profile_line(void **state)
{
    (void)state;
    uk_scene *s = scene_of(box_text);
    uk_mesh *m = box_mesh(s);
    for (size_t v = 0; v < m->n_nodes; v++) {
        m->nodes[3 * v] += 0.3;
        m->nodes[3 * v + 1] -= 0.1;
    }
    uk_series_probes *p = NULL;
    assert_int_equal(uk_series_probes_create(m, 0, NULL, NULL, &p), UK_OK);
    double cx, cy, lo, hi;
    uk_series_probes_centroid(p, m->nodes, &cx, &cy);
    assert_true(fabs(cx - 0.3) <= 1e-12 && fabs(cy + 0.1) <= 1e-12);
    assert_int_equal(uk_series_probes_line(p, m->nodes, cy, &lo, &hi), UK_OK);
    assert_true(fabs(lo + 0.2) <= 1e-12 && fabs(hi - 0.8) <= 1e-12);
    assert_int_equal(uk_series_probes_line(p, m->nodes, 0.15, &lo, &hi), UK_ERR_INPUT);
    assert_non_null(strstr(uk_error_message(), "misses the liquid surface"));
    uk_series_probes_destroy(&p);
    uk_mesh_destroy(&m);
    /* a strip of the surface taken out (centroids at x in 0.1 .. 0.25 m): two pieces, the
     * longer one from the wall at x = -0.5 to the strip's edge (>= 0.1 - 0.1, the element size) */
    m = box_mesh(s);
    for (size_t t = 0; t < m->n_tris; t++) {
        double xc = 0.0;
        for (int k = 0; k < 3; k++) xc += m->nodes[3 * m->tris[3 * t + k]] / 3.0;
        if (m->tags[t] == UK_TAG_SURFACE && xc > 0.1 && xc < 0.25) m->tags[t] = UK_TAG_WALL;
    }
    assert_int_equal(uk_series_probes_create(m, 0, NULL, NULL, &p), UK_OK);
    assert_int_equal(uk_series_probes_line(p, m->nodes, 0.05, &lo, &hi), UK_OK);
    assert_true(fabs(lo + 0.5) <= 1e-12 && hi >= 0.0 && hi <= 0.25);
    uk_series_probes_destroy(&p);
    uk_mesh_destroy(&m);
    uk_scene_destroy(&s);

    s = scene_of("tank: {shape: cylinder, radius: 0.5, liquid_depth: 0.3, height: 0.5}\n"
                 "mesh: {size: 0.12}\ntime: {end: 1.0}\n");
    m = mesh_of(s, NULL);
    assert_int_equal(uk_series_probes_create(m, 0, NULL, NULL, &p), UK_OK);
    const double half = sqrt(0.25 - 0.09), sag = 0.12 * 0.12 / (8 * 0.5);
    assert_int_equal(uk_series_probes_line(p, m->nodes, 0.3, &lo, &hi), UK_OK);
    assert_true(hi <= half + 1e-12 && hi >= half - sag && lo >= -half - 1e-12 && lo <= -half + sag);
    uk_series_probes_destroy(&p);
    uk_mesh_destroy(&m);
    uk_scene_destroy(&s);
}

static void test_track_nearest(void **state)
{
    (void)state;
    uk_roof *r = NULL;
    assert_int_equal(uk_roof_create(5, &r), UK_OK);
    /* a column of three at (0, 0) (z = 0, 0.04, 0.08, out of index order), one at
     * (0.08, 0) and one at (0.03, 0.0) low down */
    const double pos[15] = {0, 0, 0.04, 0.08, 0, 0.0, 0, 0, 0.08, 0, 0, 0.0, 0.03, 0, -0.04};
    memcpy(r->positions, pos, sizeof pos);
    for (int i = 0; i < 5; i++) r->radii[i] = 0.02;
    size_t idx = 99;
    assert_int_equal(uk_series_track_nearest(r, 0.001, 0.0, &idx), UK_OK);
    assert_int_equal(idx, 2); /* the top of the column at (0, 0) */
    assert_int_equal(uk_series_track_nearest(r, 0.07, 0.01, &idx), UK_OK);
    assert_int_equal(idx, 1);
    assert_int_equal(uk_series_track_nearest(r, 0.029, 0.0, &idx), UK_OK);
    assert_int_equal(idx, 4);
    uk_roof_destroy(&r);
}

/* uk_plot: a PNG, and its error paths (no half-written file left). */
static void test_plot(void **state)
{
    (void)state;
    char *dir = uk_test_tmpdir(), *png = uk_test_join(dir, "p.png"), *tmp = uk_test_join(dir, "p.png.tmp");
    double x[50], y[50], z[50];
    for (int i = 0; i < 50; i++) {
        x[i] = 0.1 * i;
        y[i] = sin(x[i]);
        z[i] = 0.9 * sin(1.1 * x[i]);
    }
    uk_plot_curve c[2] = {{"data", y, 0, 0}, {"theory", z, 0, 1}};
    assert_int_equal(uk_plot_lines(png, 640, 480, "t\u00e9st", "t (s)", "y (m)", 50, x, c, 2), UK_OK);
    assert_true(uk_test_exists(png));
    assert_false(uk_test_exists(tmp));
    /* twice in one process: PLplot streams are ended properly */
    assert_int_equal(uk_plot_lines(png, 640, 480, "again", "t (s)", "y (m)", 50, x, c, 1), UK_OK);
    char *bad = uk_test_join(dir, "no/such/dir/p.png");
    assert_int_equal(uk_plot_lines(bad, 640, 480, "x", "t", "y", 50, x, c, 2), UK_ERR_IO);
    assert_non_null(strstr(uk_error_message(), "cannot create"));
    y[7] = NAN;
    char *png2 = uk_test_join(dir, "q.png");
    assert_int_equal(uk_plot_lines(png2, 640, 480, "x", "t", "y", 50, x, c, 2), UK_ERR_NUMERIC);
    assert_non_null(strstr(uk_error_message(), "'data'"));
    assert_false(uk_test_exists(png2));
    free(png2);
    free(bad);
    free(png);
    free(tmp);
    remove_dir(dir);
}

/* ---- whole post on results files ---------------------------------------------------- */

static void test_post_box_results(void **state)
{
    (void)state;
    uk_scene *s = scene_of(box_text);
    uk_mesh *m = box_mesh(s);
    char *dir = uk_test_tmpdir(), *h5 = uk_test_join(dir, "results.h5"), *out = uk_test_join(dir, "out"), *vtk = uk_test_join(dir, "vtk");
    write_results(h5, box_text, m, NULL, WITH_LIQUID | WITH_NODES);
    n_notes = 0;
    int rc = uk_post_results(h5, out, vtk, UK_VTK_BINARY, count_note, NULL);
    if (rc != UK_OK) fprintf(stderr, "post: %s\n", uk_error_message());
    assert_int_equal(rc, UK_OK);
    /* csv, png, profiles png, surface series (no roof); the summary: response_spectra.csv and its
     * two PNGs, base_loads.csv and .png, summary.json and .md */
    assert_int_equal(n_notes, 11);

    char *csv = uk_test_join(out, "wave_heights.csv");
    csv_table tab;
    read_csv(csv, &tab);
    assert_int_equal(tab.n_cols, 4);
    assert_int_equal(tab.n_rows, N_RECORDS);
    assert_string_equal(tab.names[0], "t (s)");
    assert_string_equal(tab.names[1], "mid (m)");
    assert_string_equal(tab.names[3], "right (m)");
    for (int k = 0; k < N_RECORDS; k++) {
        double t = DT * k;
        assert_true(fabs(tab.v[k][0] - t) <= 1e-12);
        /* 1e-12 m: the field is exact on the mesh; the CSV's %.10g of |eta| < 0.01 m rounds by <= 5e-13 m */
        for (int i = 0; i < 3; i++)
            assert_true(fabs(tab.v[k][1 + i] - eta_of(s->output.probes[i].x, s->output.probes[i].y, t)) <= 1e-12);
    }

    char *png = uk_test_join(out, "wave_heights.png");
    FILE *f = fopen(png, "rb");
    assert_non_null(f);
    unsigned char sig[8] = {0};
    assert_int_equal(fread(sig, 1, 8, f), 8);
    fclose(f);
    static const unsigned char png_sig[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
    assert_memory_equal(sig, png_sig, 8);
    char *tmp = uk_test_join(out, "wave_heights.png.tmp");
    assert_false(uk_test_exists(tmp));

    /* VTK: the whole boundary with the record's arrays; eta of node 0 at the last record */
    char args[8192], *f0 = uk_test_join(vtk, "surface_0000.vtk"), *f4 = uk_test_join(vtk, "surface_0004.vtk");
    snprintf(args, sizeof args,
             "%s --points %zu --cells %zu --point-arrays phi,eta,pressure,velocity --cell-arrays tag "
             "--points-type double --type phi:double --type pressure_dynamic:double",
             f0, m->n_nodes, m->n_tris);
    assert_int_equal(vtk_check(args), 0);
    size_t v_surf = 0;
    unsigned char *mark = surface_nodes(m);
    while (!mark[v_surf]) v_surf++;
    double x0 = m->nodes[3 * v_surf], y0 = m->nodes[3 * v_surf + 1], t4 = DT * 4;
    snprintf(args, sizeof args, "%s --points %zu --value eta:%zu:%.17g --value phi:%zu:%.17g", f4, m->n_nodes, v_surf,
             eta_of(x0, y0, t4), v_surf, x0 + 2.0 * y0 + t4);
    assert_int_equal(vtk_check(args), 0);
    char *series = uk_test_join(vtk, "surface.vtk.series");
    snprintf(args, sizeof args, "%s --files %d", series, N_RECORDS);
    assert_int_equal(vtk_check(args), 0);
    char *roof_series = uk_test_join(vtk, "roof.vtk.series");
    assert_false(uk_test_exists(roof_series));

    free(mark);
    free(roof_series);
    free(series);
    free(f0);
    free(f4);
    free(tmp);
    free(png);
    free(csv);
    free(h5);
    free(out);
    free(vtk);
    remove_dir(dir);
    uk_mesh_destroy(&m);
    uk_scene_destroy(&s);
}

static void test_post_roof_results(void **state)
{
    (void)state;
    uk_scene *s = scene_of(roof_text);
    uk_roof *roof = NULL;
    assert_int_equal(uk_roof_pack(s, &roof), UK_OK);
    assert_non_null(roof);
    uk_mesh *m = mesh_of(s, roof);
    char *dir = uk_test_tmpdir(), *h5 = uk_test_join(dir, "results.h5"), *out = uk_test_join(dir, "out"), *vtk = uk_test_join(dir, "vtk");
    write_results(h5, roof_text, m, roof, WITH_LIQUID | WITH_NODES | WITH_ROOF);
    n_notes = 0;
    int rc = uk_post_results(h5, out, vtk, UK_VTK_BINARY, count_note, NULL);
    if (rc != UK_OK) fprintf(stderr, "post: %s\n", uk_error_message());
    assert_int_equal(rc, UK_OK);
    assert_int_equal(n_notes, 14); /* 2 csv, 2 png of them, profiles png, 2 series, the summary's 7 */

    csv_table tab;
    char *csv = uk_test_join(out, "wave_heights.csv");
    read_csv(csv, &tab);
    assert_int_equal(tab.n_rows, N_RECORDS);
    for (int k = 0; k < N_RECORDS; k++) {
        double t = DT * k;
        /* "under" reads the roof bottom, "gap" the free annulus: exact (1e-12 m, as above) */
        assert_true(fabs(tab.v[k][column(&tab, "under (m)")] - eta_of(0.1, 0.05, t)) <= 1e-12);
        assert_true(fabs(tab.v[k][column(&tab, "gap (m)")] - eta_of(0.0, 0.48, t)) <= 1e-12);
        /* on the wall: within |grad eta| x chord sag (h^2/(8R) ~ 4e-3 m) */
        assert_true(fabs(tab.v[k][column(&tab, "right (m)")] - eta_of(0.5, 0.0, t)) <= 0.0101 * 4e-3 + 1e-12);
    }

    char *rcsv = uk_test_join(out, "roof_displacement.csv");
    read_csv(rcsv, &tab);
    assert_int_equal(tab.n_cols, 7);
    assert_string_equal(tab.names[1], "centre_dx (m)");
    assert_string_equal(tab.names[6], "edge_dz (m)");
    size_t ic = 0, ie = 0;
    assert_int_equal(uk_series_track_nearest(roof, 0.0, 0.0, &ic), UK_OK);
    assert_int_equal(uk_series_track_nearest(roof, 0.4, 0.0, &ie), UK_OK);
    for (int k = 0; k < N_RECORDS; k++) {
        /* 1e-12 m: displacements <= 0.02 m printed with 10 digits, and (x0 + d) - x0 rounds by ~1e-17 m */
        assert_true(fabs(tab.v[k][column(&tab, "centre_dx (m)")] - 0.001 * k) <= 1e-12);
        assert_true(fabs(tab.v[k][column(&tab, "centre_dy (m)")] + 0.002 * k) <= 1e-12);
        assert_true(fabs(tab.v[k][column(&tab, "centre_dz (m)")] - 0.01 * k * roof->positions[3 * ic]) <= 1e-12);
        assert_true(fabs(tab.v[k][column(&tab, "edge_dz (m)")] - 0.01 * k * roof->positions[3 * ie]) <= 1e-12);
    }
    /* the tracked particle is on top of its column */
    assert_int_equal(roof->layer[ic], roof->n_layers - 1);

    char args[8192], *r0 = uk_test_join(vtk, "roof_0002.vtk");
    snprintf(args, sizeof args,
             "%s --points %zu --point-arrays displacement,velocity,force,radius --value displacement:%zu:0.002", r0,
             roof->n, ic);
    assert_int_equal(vtk_check(args), 0);
    /* the pore springs come from /roof/bonds alone (post builds no roof model): P vertex
     * cells, then one line cell per spring with its force (record 2, spring 3: 0.5 * 2 + 3 N, exact) */
    snprintf(args, sizeof args, "%s --cells %zu --cell-types 1,3 --cell-arrays bond_force,cell_kind --value bond_force:%zu:4",
             r0, 2 * roof->n - 1, roof->n + 3);
    assert_int_equal(vtk_check(args), 0);
    char *rs = uk_test_join(vtk, "roof.vtk.series"), *ss = uk_test_join(vtk, "surface.vtk.series");
    snprintf(args, sizeof args, "%s --files %d", rs, N_RECORDS);
    assert_int_equal(vtk_check(args), 0);
    assert_true(uk_test_exists(ss));

    /* roof only (hydrostatic stand-in): no liquid series, so no surface outputs */
    char *h5b = uk_test_join(dir, "roof-only.h5"), *vtkb = uk_test_join(dir, "vtk-b"), *outb = uk_test_join(dir, "out-b");
    char text[4096];
    snprintf(text, sizeof text, "%sfluid: hydrostatic\n", roof_text);
    write_results(h5b, text, m, roof, WITH_ROOF);
    n_notes = 0;
    rc = uk_post_results(h5b, outb, vtkb, UK_VTK_ASCII, count_note, NULL);
    if (rc != UK_OK) fprintf(stderr, "post: %s\n", uk_error_message());
    assert_int_equal(rc, UK_OK);
    /* roof_displacement.csv and .png, roof series; the summary without loads (no pressure):
     * response_spectra.csv and its two PNGs, summary.json and .md */
    assert_int_equal(n_notes, 8);
    char *wb = uk_test_join(outb, "wave_heights.csv"), *sb = uk_test_join(vtkb, "surface.vtk.series"), *rb = uk_test_join(vtkb, "roof.vtk.series");
    assert_false(uk_test_exists(wb));
    assert_false(uk_test_exists(sb));
    assert_true(uk_test_exists(rb));

    /* roof series without /roof/bonds (an older solver's file): one line naming the file and what is missing */
    char *h5c = uk_test_join(dir, "no-bonds.h5"), *vtkc = uk_test_join(dir, "vtk-c");
    write_results(h5c, text, m, roof, WITH_ROOF | NO_BONDS);
    rc = uk_post_results(h5c, NULL, vtkc, UK_VTK_BINARY, NULL, NULL);
    assert_int_equal(rc, UK_ERR_INPUT);
    const char *msg = uk_error_message();
    if (!strstr(msg, h5c) || !strstr(msg, "no /roof/bonds") || strchr(msg, '\n')) fail_msg("message: %s", msg);
    free(h5c);
    free(vtkc);

    free(wb);
    free(sb);
    free(rb);
    free(h5b);
    free(vtkb);
    free(outb);
    free(rs);
    free(ss);
    free(r0);
    free(rcsv);
    free(csv);
    free(h5);
    free(out);
    free(vtk);
    remove_dir(dir);
    uk_mesh_destroy(&m);
    uk_roof_destroy(&roof);
    uk_scene_destroy(&s);
}

/* No "nodes" but eta (a linear run's file): the positions are the mesh's
 * with z + eta, and every output is the same, byte for byte, as from the file
 * that has them (write_results moves the nodes by eta exactly so). */
static void test_post_nodes_from_eta(void **state)
{
    (void)state;
    uk_scene *s = scene_of(box_text);
    uk_mesh *m = box_mesh(s);
    char *dir = uk_test_tmpdir(), cmd[8192], *text = NULL;
    const char *outs[2][3] = {{"a.h5", "a", "a/vtk"}, {"b.h5", "b", "b/vtk"}};
    for (int f = 0; f < 2; f++) {
        char *h5 = uk_test_join(dir, outs[f][0]), *out = uk_test_join(dir, outs[f][1]), *vtk = uk_test_join(dir, outs[f][2]);
        write_results(h5, box_text, m, NULL, f == 0 ? WITH_LIQUID | WITH_NODES : WITH_LIQUID);
        if (uk_post_results(h5, out, vtk, UK_VTK_BINARY, NULL, NULL) != UK_OK) fail_msg("%s", uk_error_message());
        free(h5);
        free(out);
        free(vtk);
    }
    const char *same[] = {"wave_heights.csv", "base_loads.csv", "vtk/surface_0000.vtk", "vtk/surface_0004.vtk"};
    for (size_t i = 0; i < sizeof same / sizeof *same; i++) {
        snprintf(cmd, sizeof cmd, "cmp '%s/a/%s' '%s/b/%s' 2>&1", dir, same[i], dir, same[i]);
        if (uk_test_run(cmd, &text) != 0) fail_msg("%s differs: %s", same[i], text);
        free(text);
    }
    remove_dir(dir);
    uk_mesh_destroy(&m);
    uk_scene_destroy(&s);
}

/* A float32 file (output.precision: float32): the VTK arrays are floats
 * holding exactly the stored values; the derived pressure_dynamic is a float
 * too; the wave heights are within float32's rounding of the field. */
static void test_post_float32(void **state)
{
    (void)state;
    uk_scene *s = scene_of(box_text);
    uk_mesh *m = box_mesh(s);
    char *dir = uk_test_tmpdir(), *h5 = uk_test_join(dir, "results.h5"), *out = uk_test_join(dir, "out"),
         *vtk = uk_test_join(dir, "vtk");
    write_results(h5, box_text, m, NULL, WITH_LIQUID | FLOAT32);
    if (uk_post_results(h5, out, vtk, UK_VTK_BINARY, NULL, NULL) != UK_OK) fail_msg("%s", uk_error_message());
    unsigned char *mark = surface_nodes(m);
    size_t v = 0;
    while (!mark[v]) v++;
    const double x0 = m->nodes[3 * v], y0 = m->nodes[3 * v + 1], t4 = DT * 4;
    const double phi = x0 + 2.0 * y0 + t4, eta = eta_of(x0, y0, t4);
    assert_true((double)(float)phi != phi || (double)(float)eta != eta); /* the check below can tell */
    char args[8192], *f4 = uk_test_join(vtk, "surface_0004.vtk");
    snprintf(args, sizeof args,
             "%s --points %zu --value eta:%zu:%.17g --value phi:%zu:%.17g --type phi:float --type eta:float "
             "--type pressure:float --type pressure_dynamic:float --type velocity:float --type tag:int "
             "--points-type float",
             f4, m->n_nodes, v, (double)(float)eta, v, (double)(float)phi);
    assert_int_equal(vtk_check(args), 0);
    csv_table tab;
    char *csv = uk_test_join(out, "wave_heights.csv");
    read_csv(csv, &tab);
    for (int k = 0; k < N_RECORDS; k++)
        for (int i = 0; i < 3; i++) {
            const double want = eta_of(s->output.probes[i].x, s->output.probes[i].y, DT * k);
            /* float32 rounds eta by 6e-8 relative, the CSV's %.10g by 5e-13 m more */
            assert_true(fabs(tab.v[k][1 + i] - want) <= 1.2e-7 * fabs(want) + 1e-12);
        }
    free(mark);
    free(csv);
    free(f4);
    free(h5);
    free(out);
    free(vtk);
    remove_dir(dir);
    uk_mesh_destroy(&m);
    uk_scene_destroy(&s);
}

/* Neither "nodes" nor eta: a clear error, and nothing written. */
static void test_post_missing_nodes(void **state)
{
    (void)state;
    uk_scene *s = scene_of(box_text);
    uk_mesh *m = box_mesh(s);
    char *dir = uk_test_tmpdir(), *h5 = uk_test_join(dir, "results.h5"), *out = uk_test_join(dir, "out"), *vtk = uk_test_join(dir, "vtk");
    write_results(h5, box_text, m, NULL, WITH_LIQUID | NO_ETA);
    assert_int_equal(uk_post_results(h5, out, NULL, UK_VTK_BINARY, NULL, NULL), UK_ERR_INPUT);
    assert_non_null(strstr(uk_error_message(), "no series 'nodes'"));
    assert_non_null(strstr(uk_error_message(), "results.h5"));
    char *csv = uk_test_join(out, "wave_heights.csv");
    assert_false(uk_test_exists(csv));
    assert_int_equal(uk_post_results(h5, NULL, vtk, UK_VTK_BINARY, NULL, NULL), UK_ERR_INPUT);
    assert_non_null(strstr(uk_error_message(), "'nodes'"));
    char *series = uk_test_join(vtk, "surface.vtk.series"), *f0 = uk_test_join(vtk, "surface_0000.vtk");
    assert_false(uk_test_exists(series));
    assert_false(uk_test_exists(f0));

    /* the program: one line, exit 1 */
    char *bin = uk_test_bin("ukiyane-post"), cmd[8192], *text = NULL;
    snprintf(cmd, sizeof cmd, "%s %s --out %s 2>&1", bin, h5, out);
    assert_int_equal(uk_test_run(cmd, &text), 1);
    assert_non_null(strstr(text, "ukiyane-post: "));
    assert_non_null(strstr(text, "nodes"));
    assert_int_equal(strchr(text, '\n') - text + 1, (long)strlen(text)); /* one line */
    free(text);
    free(bin);
    free(series);
    free(f0);
    free(csv);
    free(h5);
    free(out);
    free(vtk);
    remove_dir(dir);
    uk_mesh_destroy(&m);
    uk_scene_destroy(&s);
}

/* A failure halfway through a VTK series leaves no series file (not even an old one). */
static void test_post_vtk_failure_halfway(void **state)
{
    (void)state;
    uk_scene *s = scene_of(box_text);
    uk_mesh *m = box_mesh(s);
    char *dir = uk_test_tmpdir(), *h5 = uk_test_join(dir, "results.h5"), *vtk = uk_test_join(dir, "vtk");
    write_results(h5, box_text, m, NULL, WITH_LIQUID | WITH_NODES);
    assert_int_equal(mkdir(vtk, 0777), 0);
    char *series = uk_test_join(vtk, "surface.vtk.series"), *blocker = uk_test_join(vtk, "surface_0002.vtk"),
         *inner = uk_test_join(blocker, "x");
    free(uk_test_write_file(vtk, "surface.vtk.series", "{\"file-series-version\":\"1.0\",\"files\":[]}\n"));
    assert_int_equal(mkdir(blocker, 0777), 0); /* record 2 cannot be renamed into place */
    free(uk_test_write_file(blocker, "x", "x"));
    assert_int_not_equal(uk_post_results(h5, NULL, vtk, UK_VTK_BINARY, NULL, NULL), UK_OK);
    assert_false(uk_test_exists(series));
    remove(inner);
    remove(blocker);
    free(inner);
    free(blocker);
    free(series);
    free(h5);
    free(vtk);
    remove_dir(dir);
    uk_mesh_destroy(&m);
    uk_scene_destroy(&s);
}

/* The program on a results file and on a case file. */
static void test_program(void **state)
{
    (void)state;
    uk_scene *s = scene_of(box_text);
    uk_mesh *m = box_mesh(s);
    char *dir = uk_test_tmpdir(), *h5 = uk_test_join(dir, "results.h5"), *out = uk_test_join(dir, "out"), *vtk = uk_test_join(dir, "vtk"),
         *case_h5 = uk_test_join(dir, "mesh.h5"), *cvtk = uk_test_join(dir, "case-vtk");
    write_results(h5, box_text, m, NULL, WITH_LIQUID | WITH_NODES);
    assert_int_equal(uk_h5io_case_write(case_h5, m, NULL, box_text, "scenes/test-scene.yaml"), UK_OK);
    uk_post_file_kind kind = UK_POST_CASE_FILE;
    assert_int_equal(uk_post_file_kind_of(h5, &kind), UK_OK);
    assert_int_equal(kind, UK_POST_RESULTS_FILE);
    assert_int_equal(uk_post_file_kind_of(case_h5, &kind), UK_OK);
    assert_int_equal(kind, UK_POST_CASE_FILE);

    char *bin = uk_test_bin("ukiyane-post"), cmd[8192], *text = NULL;
    snprintf(cmd, sizeof cmd, "%s %s --out %s --vtk %s 2>&1", bin, h5, out, vtk);
    int rc = uk_test_run(cmd, &text);
    if (rc != 0) fprintf(stderr, "%s\n", text);
    assert_int_equal(rc, 0);
    int lines = 0;
    for (char *p = text; *p; p++) lines += *p == '\n';
    /* one line per output: csv, png, profiles, series, the summary's 7 files; then the
     * summary in short: peak and freeboard, T1, base shear (a box: no code estimates) */
    assert_int_equal(lines, 14);
    assert_non_null(strstr(text, "wave_heights.csv"));
    assert_non_null(strstr(text, "surface.vtk.series"));
    free(text);

    snprintf(cmd, sizeof cmd, "%s %s --vtk %s -q 2>&1", bin, case_h5, cvtk);
    assert_int_equal(uk_test_run(cmd, &text), 0);
    free(text);
    char *mesh_vtk = uk_test_join(cvtk, "mesh.vtk");
    assert_true(uk_test_exists(mesh_vtk));
    snprintf(cmd, sizeof cmd, "%s %s --out %s 2>&1", bin, case_h5, out);
    assert_int_equal(uk_test_run(cmd, &text), 1);
    assert_non_null(strstr(text, "needs a results file"));
    assert_non_null(strstr(text, "ukiyane-case"));
    free(text);
    snprintf(cmd, sizeof cmd, "%s %s/none.h5 --out %s 2>&1", bin, dir, out);
    assert_int_equal(uk_test_run(cmd, &text), 1);
    free(text);
    /* post reads the pore springs from the results file: no EDEM code in the program */
    snprintf(cmd, sizeof cmd, "nm %s | grep uk_edem_", bin);
    rc = uk_test_run(cmd, &text);
    if (rc != 1) fprintf(stderr, "EDEM symbols in ukiyane-post:\n%s\n", text);
    assert_int_equal(rc, 1); /* grep: no match */
    free(text);

    free(mesh_vtk);
    free(bin);
    free(h5);
    free(out);
    free(vtk);
    free(case_h5);
    free(cvtk);
    remove_dir(dir);
    uk_mesh_destroy(&m);
    uk_scene_destroy(&s);
}

/* The default VTK cadence (uk_post_vtk_every): every record up to 101
 * records; beyond, the smallest K whose frames 0, K, 2K, ... number at most
 * 101 (K - 1 would give more); a given K is kept. */
static void test_post_vtk_cadence(void **state)
{
    (void)state;
    for (size_t T = 1; T <= 20000; T++) {
        const size_t K = uk_post_vtk_every(T, 0), frames = (T - 1) / K + 1;
        assert_true(K >= 1 && frames <= UK_POST_VTK_FRAMES + 1);
        if (K > 1) assert_true((T - 1) / (K - 1) + 1 > UK_POST_VTK_FRAMES + 1);
        if (T <= UK_POST_VTK_FRAMES + 1) assert_int_equal(K, 1);
    }
    assert_int_equal(uk_post_vtk_every(501, 0), 5); /* seed validation: records 0, 5, .., 500 */
    assert_int_equal(uk_post_vtk_every(501, 1), 1);
    assert_int_equal(uk_post_vtk_every(7, 3), 3);
}

/* A format-3 file (pressure_dynamic stored, no velocity) and a format-2 one
 * (pressure) of the same field: post's VTK carries both pressures, the
 * stored one as stored and the other as p_dyn = p + rho g z; the tank loads
 * agree to round-off.  Reference: p = -rho g z0 and p_dyn = rho g eta (nodes
 * moved by eta), which the two files are written from. */
static void test_post_pressure_dynamic(void **state)
{
    (void)state;
    uk_scene *s = scene_of(box_text);
    uk_mesh *m = box_mesh(s);
    char *dir = uk_test_tmpdir(), args[8192];
    csv_table tab[2];
    for (int f = 0; f < 2; f++) {
        char *h5 = uk_test_join(dir, f ? "new.h5" : "old.h5"), *out = uk_test_join(dir, f ? "new" : "old"),
             *vtk = uk_test_join(out, "vtk"), *csv = uk_test_join(out, "base_loads.csv");
        write_results(h5, box_text, m, NULL, WITH_LIQUID | (f ? DYNAMIC : 0));
        if (uk_post_results(h5, out, vtk, UK_VTK_BINARY, NULL, NULL) != UK_OK) fail_msg("%s", uk_error_message());
        read_csv(csv, &tab[f]);
        /* a surface node (z0 = 0, moved by eta) and a bottom node (eta = 0) */
        unsigned char *mark = surface_nodes(m);
        size_t sv = 0, bv = 0;
        while (!mark[sv]) sv++;
        while (m->nodes[3 * bv + 2] > -s->tank.liquid_depth + 1e-9) bv++;
        const double t4 = DT * 4, e = eta_of(m->nodes[3 * sv], m->nodes[3 * sv + 1], t4), zb = m->nodes[3 * bv + 2];
        assert_true(e != 0.0);
        char *f4 = uk_test_join(vtk, "surface_0004.vtk");
        snprintf(args, sizeof args,
                 "%s --value pressure_dynamic:%zu:%.17g --value pressure:%zu:0 --value pressure_dynamic:%zu:0 "
                 "--value pressure:%zu:%.17g --type pressure:double --type pressure_dynamic:double%s",
                 f4, sv, 1000.0 * 9.81 * e, sv, bv, bv, -1000.0 * 9.81 * zb, f ? "" : " --arrays velocity");
        assert_int_equal(vtk_check(args), 0);
        free(mark);
        free(f4);
        free(h5);
        free(out);
        free(vtk);
        free(csv);
    }
    /* loads from p_dyn: the same to round-off (1e-9 of the largest, the CSV's 10 digits) */
    double amax = 0.0, dmax = 0.0;
    assert_int_equal(tab[0].n_rows, tab[1].n_rows);
    assert_int_equal(tab[0].n_cols, tab[1].n_cols);
    for (int r = 0; r < tab[0].n_rows; r++)
        for (int c = 1; c < tab[0].n_cols; c++) {
            amax = fmax(amax, fabs(tab[0].v[r][c]));
            dmax = fmax(dmax, fabs(tab[0].v[r][c] - tab[1].v[r][c]));
        }
    assert_true(amax > 0.0 && dmax <= 1e-9 * amax);
    remove_dir(dir);
    uk_mesh_destroy(&m);
    uk_scene_destroy(&s);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_probes_box),
        cmocka_unit_test(test_probes_cylinder_wall),
        cmocka_unit_test(test_profile_line),
        cmocka_unit_test(test_track_nearest),
        cmocka_unit_test(test_plot),
        cmocka_unit_test(test_post_box_results),
        cmocka_unit_test(test_post_roof_results),
        cmocka_unit_test(test_post_nodes_from_eta),
        cmocka_unit_test(test_post_float32),
        cmocka_unit_test(test_post_vtk_cadence),
        cmocka_unit_test(test_post_pressure_dynamic),
        cmocka_unit_test(test_post_missing_nodes),
        cmocka_unit_test(test_post_vtk_failure_halfway),
        cmocka_unit_test(test_program),
    };
    return cmocka_run_group_tests(tests, NULL, teardown_group);
}
