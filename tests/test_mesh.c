/* test_mesh — the mesh module (uk_mesh.c) and the gmsh mesher (uk_gmsh.c).
 *
 * Scenes are built by hand (calloc + the fields the mesher reads), roofs too
 * (only draft is read), so this test depends on no other module.
 */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "uk_error.h"
#include "uk_mesh.h"
#include "uk_mesher.h"
#include "uk_roof.h"
#include "uk_scene.h"
#include "uk_test_support.h"

#define PI 3.14159265358979323846

/* The seed validation tank: R = 0.5 m, depth 0.6 m. */
static uk_scene *make_cylinder(double radius, double depth, double size)
{
    uk_scene *s = calloc(1, sizeof *s);
    assert_non_null(s);
    s->tank.shape = UK_TANK_CYLINDER;
    s->tank.radius = radius;
    s->tank.liquid_depth = depth;
    s->tank.height = 2 * depth;
    s->mesh.size = size;
    s->mesh.surface_size = size;
    s->gravity = 9.81;
    return s;
}

static uk_scene *make_box(double length, double width, double depth, double size)
{
    uk_scene *s = make_cylinder(0, depth, size);
    s->tank.shape = UK_TANK_BOX;
    s->tank.length = length;
    s->tank.width = width;
    return s;
}

static uk_scene *make_geo(const char *path, double size)
{
    uk_scene *s = make_cylinder(0, 0.6, size); /* both shipped .geo tanks are 0.6 m deep */
    s->tank.shape = UK_TANK_GEO;
    s->tank.geo = strdup(path);
    assert_non_null(s->tank.geo);
    return s;
}

static void free_scene(uk_scene *s)
{
    if (!s) return;
    free(s->tank.geo);
    free(s);
}

/* A roof by hand: only the draft matters to the mesher. */
static uk_roof make_roof(double draft)
{
    uk_roof r;
    memset(&r, 0, sizeof r);
    r.draft = draft;
    return r;
}

static uk_mesh *build_ok(const uk_scene *s, const uk_roof *roof, double scale, uk_mesher_report *rep)
{
    uk_mesh *m = NULL;
    int st = uk_mesher_build(s, roof, scale, &m, rep);
    if (st != UK_OK) print_error("uk_mesher_build: %s (%s)\n", uk_error_message(), uk_error_origin());
    assert_int_equal(st, UK_OK);
    assert_non_null(m);
    return m;
}

/* Closed, consistently oriented, positive volume, every triangle tagged. */
static void assert_closed(const uk_mesh *m, uk_mesh_stats *st)
{
    int c = uk_mesh_check(m);
    if (c != UK_OK) print_error("uk_mesh_check: %s\n", uk_error_message());
    assert_int_equal(c, UK_OK);
    assert_int_equal(uk_mesh_stats_compute(m, st), UK_OK);
    assert_int_equal(st->n_open_edges, 0);
    assert_int_equal(st->n_bad_edges, 0);
    assert_int_equal(st->n_degenerate, 0);
    size_t tagged = 0;
    for (int k = 0; k < UK_TAG_COUNT; ++k) tagged += st->n_tris_by_tag[k];
    assert_int_equal(tagged, m->n_tris);
    assert_true(st->volume > 0);
}

static void print_stats(const char *what, const uk_mesh_stats *st, const uk_mesher_report *rep,
                        double exact)
{
    print_message("  %-22s %6zu nodes %6zu tris  min angle %5.1f deg  volume %.6f m^3 (err %.2e)  "
                  "%.3f s\n",
                  what, st->n_nodes, st->n_tris, st->min_angle_deg, st->volume,
                  uk_test_rel(st->volume, exact), rep->seconds);
}

/* Areas per tag within tol of the analytic ones (NAN = tag absent). */
static void assert_areas(const uk_mesh_stats *st, const double exact[UK_TAG_COUNT], double tol)
{
    for (int k = 0; k < UK_TAG_COUNT; ++k) {
        if (isnan(exact[k]) || exact[k] == 0) {
            assert_int_equal(st->n_tris_by_tag[k], 0);
            continue;
        }
        double e = uk_test_rel(st->area_by_tag[k], exact[k]);
        if (!(e < tol))
            print_error("area of %s: %g m^2, expected %g m^2 (rel err %g)\n", uk_tag_name((uk_tag)k),
                        st->area_by_tag[k], exact[k], e);
        assert_true(e < tol);
    }
}

/* ---- mesher: analytic shapes --------------------------------------------- */

static void test_cylinder(void **state)
{
    (void)state;
    const double R = 0.5, h = 0.6;
    uk_scene *s = make_cylinder(R, h, 0.06);
    uk_mesher_report rep;
    uk_mesh *m = build_ok(s, NULL, 1.0, &rep);
    uk_mesh_stats st;
    assert_closed(m, &st);
    print_stats("cylinder 0.06", &st, &rep, rep.exact_volume);
    /* exact volume of the analytic shape */
    assert_true(fabs(rep.exact_volume - PI * R * R * h) < 1e-12);
    /* 1 %: the inscribed polygon's area deficit is ~(2 pi h/R)^2/... ~ 0.3 % at h/R = 0.12 */
    assert_true(uk_test_rel(st.volume, rep.exact_volume) < 0.01);
    /* 2 %: chordal area deficit of the curved wall is of the same order */
    double areas[UK_TAG_COUNT] = {2 * PI * R * h, PI * R * R, PI * R * R, 0};
    assert_areas(&st, areas, 0.02);
    /* every node on the analytic boundary (1e-9 m: nodes lie on the CAD surfaces) */
    for (size_t i = 0; i < m->n_nodes; ++i) {
        const double *x = m->nodes + 3 * i;
        double r = hypot(x[0], x[1]);
        assert_true(r <= R + 1e-9);
        assert_true(x[2] >= -h - 1e-9 && x[2] <= 1e-9);
        assert_true(fabs(r - R) < 1e-9 || fabs(x[2]) < 1e-9 || fabs(x[2] + h) < 1e-9);
    }
    /* surface triangles at z = 0 have normal +z, bottom -z, wall radial out (1e-9: flat faces) */
    for (size_t t = 0; t < m->n_tris; ++t) {
        double n[3], a;
        uk_mesh_triangle_normal(m, t, n, &a);
        if (m->tags[t] == UK_TAG_SURFACE) assert_true(n[2] > 1 - 1e-9);
        if (m->tags[t] == UK_TAG_BOTTOM) assert_true(n[2] < -1 + 1e-9);
        if (m->tags[t] == UK_TAG_WALL) {
            const double *x = m->nodes + 3 * (size_t)m->tris[3 * t];
            assert_true(n[0] * x[0] + n[1] * x[1] > 0);
        }
    }
    /* quality: Frontal-Delaunay gives well-shaped triangles (20 deg is a loose floor) */
    assert_true(st.min_angle_deg > 20.0);
    uk_mesh_destroy(&m);
    assert_null(m);
    free_scene(s);
}

static void test_box(void **state)
{
    (void)state;
    const double L = 1.0, W = 0.6, h = 0.6;
    uk_scene *s = make_box(L, W, h, 0.06);
    uk_mesher_report rep;
    uk_mesh *m = build_ok(s, NULL, 1.0, &rep);
    uk_mesh_stats st;
    assert_closed(m, &st);
    print_stats("box 0.06", &st, &rep, rep.exact_volume);
    assert_true(fabs(rep.exact_volume - L * W * h) < 1e-12);
    /* planar faces are meshed exactly: round-off only */
    assert_true(uk_test_rel(st.volume, rep.exact_volume) < 1e-9);
    double areas[UK_TAG_COUNT] = {2 * (L + W) * h, L * W, L * W, 0};
    assert_areas(&st, areas, 1e-9);
    assert_true(st.min_angle_deg > 20.0);
    uk_mesh_destroy(&m);
    free_scene(s);
}

/* Volume error of the cylinder decreases as the size halves (second order). */
static void test_cylinder_convergence(void **state)
{
    (void)state;
    uk_scene *s = make_cylinder(0.5, 0.6, 0.12);
    double err[3];
    const double scales[3] = {1.0, 0.5, 0.25};
    for (int i = 0; i < 3; ++i) {
        uk_mesher_report rep;
        uk_mesh *m = build_ok(s, NULL, scales[i], &rep);
        uk_mesh_stats st;
        assert_closed(m, &st);
        err[i] = uk_test_rel(st.volume, rep.exact_volume);
        char what[64];
        snprintf(what, sizeof what, "cylinder %.2f", 0.12 * scales[i]);
        print_stats(what, &st, &rep, rep.exact_volume);
        uk_mesh_destroy(&m);
    }
    /* Each halving must at least halve the error (theory: ~4x for chordal error). */
    assert_true(err[1] < 0.5 * err[0]);
    assert_true(err[2] < 0.5 * err[1]);
    free_scene(s);
}

/* surface_size smaller than size: more triangles on the surface, still closed. */
static void test_surface_size(void **state)
{
    (void)state;
    uk_scene *s = make_cylinder(0.5, 0.6, 0.08);
    uk_mesher_report rep;
    uk_mesh *m0 = build_ok(s, NULL, 1.0, &rep);
    s->mesh.surface_size = 0.04;
    uk_mesh *m1 = build_ok(s, NULL, 1.0, &rep);
    uk_mesh_stats st0, st1;
    assert_closed(m0, &st0);
    assert_closed(m1, &st1);
    print_stats("cylinder 0.08/0.04", &st1, &rep, rep.exact_volume);
    /* half the edge on the surface: ~4x the surface triangles; 2.5x is a safe floor */
    assert_true(st1.n_tris_by_tag[UK_TAG_SURFACE] > 2.5 * st0.n_tris_by_tag[UK_TAG_SURFACE]);
    /* the bottom, far from the surface, stays near the coarse size (< 2x) */
    assert_true(st1.n_tris_by_tag[UK_TAG_BOTTOM] < 2.0 * st0.n_tris_by_tag[UK_TAG_BOTTOM]);
    uk_mesh_destroy(&m0);
    uk_mesh_destroy(&m1);
    free_scene(s);
}

static void test_cylinder_roof(void **state)
{
    (void)state;
    const double R = 0.5, h = 0.5, gap = 0.05, d = 0.06;
    uk_scene *s = make_cylinder(R, h, 0.05);
    s->roof.type = UK_ROOF_PLATE;
    s->roof.rim_gap = gap;
    uk_roof roof = make_roof(d);
    uk_mesher_report rep;
    uk_mesh *m = build_ok(s, &roof, 1.0, &rep);
    uk_mesh_stats st;
    assert_closed(m, &st);
    print_stats("cylinder + roof", &st, &rep, rep.exact_volume);
    double a = R - gap;
    assert_true(fabs(rep.exact_volume - (PI * R * R * h - PI * a * a * d)) < 1e-12);
    /* 1 %: as for the plain cylinder */
    assert_true(uk_test_rel(st.volume, rep.exact_volume) < 0.01);
    double areas[UK_TAG_COUNT] = {2 * PI * R * h, PI * R * R, PI * (R * R - a * a),
                                  PI * a * a + 2 * PI * a * d};
    assert_areas(&st, areas, 0.02);
    /* surface nodes at z = 0 and outside the footprint; roof bottom at z = -draft */
    for (size_t t = 0; t < m->n_tris; ++t) {
        for (int k = 0; k < 3; ++k) {
            const double *x = m->nodes + 3 * (size_t)m->tris[3 * t + k];
            if (m->tags[t] == UK_TAG_SURFACE) {
                assert_true(fabs(x[2]) < 1e-9);
                assert_true(hypot(x[0], x[1]) > a - 1e-9);
            }
            if (m->tags[t] == UK_TAG_ROOF) {
                assert_true(x[2] >= -d - 1e-9 && x[2] <= 1e-9);
                assert_true(hypot(x[0], x[1]) <= a + 1e-9);
            }
        }
    }
    uk_mesh_destroy(&m);
    free_scene(s);
}

/* Longest edge of the surface (rim-gap) triangles, m. */
static double longest_surface_edge(const uk_mesh *m)
{
    double longest = 0.0;
    for (size_t t = 0; t < m->n_tris; ++t) {
        if (m->tags[t] != UK_TAG_SURFACE) continue;
        for (int k = 0; k < 3; ++k) {
            const double *x = m->nodes + 3 * (size_t)m->tris[3 * t + k];
            const double *y = m->nodes + 3 * (size_t)m->tris[3 * t + (k + 1) % 3];
            longest = fmax(longest, sqrt(pow(x[0] - y[0], 2) + pow(x[1] - y[1], 2) + pow(x[2] - y[2], 2)));
        }
    }
    return longest;
}

/* A plate roof of draft d in scene s with rim gap `gap`, meshed without and
 * with mesh.gap_size gs: both meshes closed, their stats. */
static void gap_pair(uk_scene *s, double gap, double d, double gs, uk_mesh **m0, uk_mesh **m1, uk_mesh_stats *st0,
                     uk_mesh_stats *st1, uk_mesher_report *rep)
{
    s->roof.type = UK_ROOF_PLATE;
    s->roof.rim_gap = gap;
    uk_roof roof = make_roof(d);
    *m0 = build_ok(s, &roof, 1.0, rep);
    s->mesh.gap_size = gs;
    *m1 = build_ok(s, &roof, 1.0, rep);
    assert_closed(*m0, st0);
    assert_closed(*m1, st1);
}

/* mesh.gap_size: the seed roof's 1 cm rim gap meshed two elements across
 * (nodes inside the strip, edges near gap_size), the rest as before. */
static void test_gap_size(void **state)
{
    (void)state;
    const double R = 0.5, gap = 0.01, d = 0.055, gs = 0.005;
    uk_scene *s = make_cylinder(R, 0.5, 0.1);
    uk_mesher_report rep;
    uk_mesh *m0, *m1;
    uk_mesh_stats st0, st1;
    gap_pair(s, gap, d, gs, &m0, &m1, &st0, &st1, &rep);
    print_stats("cylinder + roof, gap_size 0.005", &st1, &rep, rep.exact_volume);
    size_t inside = 0;
    const double longest = longest_surface_edge(m1);
    uint8_t *seen = calloc(m1->n_nodes, 1);
    assert_non_null(seen);
    for (size_t t = 0; t < m1->n_tris; ++t) {
        if (m1->tags[t] != UK_TAG_SURFACE) continue;
        for (int k = 0; k < 3; ++k) {
            const int32_t i = m1->tris[3 * t + k];
            const double *x = m1->nodes + 3 * (size_t)i, r = hypot(x[0], x[1]);
            if (!seen[i] && r > R - gap + 0.1 * gs && r < R - 0.1 * gs) inside++;
            seen[i] = 1;
        }
    }
    free(seen);
    printf("  gap: %zu nodes inside the strip, longest surface edge %.4f m (without gap_size: %zu surface "
           "triangles, with: %zu)\n", inside, longest, st0.n_tris_by_tag[UK_TAG_SURFACE],
           st1.n_tris_by_tag[UK_TAG_SURFACE]);
    /* two elements across: a row of nodes inside the strip, about one per gap_size along it */
    assert_true(inside > 0.5 * 2 * PI * (R - 0.5 * gap) / gs);
    assert_true(longest < 2.0 * gs);
    /* the bottom, far from the gap, is untouched (< 1.2x its triangles) */
    assert_true(st1.n_tris_by_tag[UK_TAG_BOTTOM] < 1.2 * st0.n_tris_by_tag[UK_TAG_BOTTOM]);
    assert_true(st1.min_angle_deg > 15.0);
    uk_mesh_destroy(&m0);
    uk_mesh_destroy(&m1);
    free_scene(s);
}


/* mesh.gap_size below mesh.size 0.1 m: the liquid surface at z = 0 must be
 * found whatever the mesh size (OpenCASCADE's bounding boxes are 1e-7 m or
 * more too large; a tolerance of 1e-6 x mesh.size missed the face below
 * 0.1 m and for every box).  A cylinder and a box at size 0.06 m, gap 1 cm,
 * gap_size 1 cm: the gap's edges come out near gap_size and well shaped. */
static void test_gap_size_fine_mesh(void **state)
{
    (void)state;
    const double size = 0.06, gap = 0.01, gs = 0.01, d = 0.0058;
    for (int box = 0; box <= 1; ++box) {
        uk_scene *s = box ? make_box(1.0, 0.3, 0.5, size) : make_cylinder(0.5, 0.5, size);
        uk_mesher_report rep;
        uk_mesh *m0, *m1;
        uk_mesh_stats st0, st1;
        gap_pair(s, gap, d, gs, &m0, &m1, &st0, &st1, &rep);
        print_stats(box ? "box + roof, size 0.06, gap_size 0.01" : "cylinder + roof, size 0.06, gap_size 0.01",
                    &st1, &rep, rep.exact_volume);
        double l0 = longest_surface_edge(m0), l1 = longest_surface_edge(m1);
        print_message("  longest surface edge %.4f m (without gap_size %.4f m), min angle %.1f deg (without %.1f)\n",
                      l1, l0, st1.min_angle_deg, st0.min_angle_deg);
        /* about one element across the gap: edges of gap_size, diagonals of
         * sqrt(2) gap_size (measured 0.0141 m cylinder, 0.0100 m box); without
         * the field they are mesh.size long (0.06 m, 6x the gap) */
        assert_true(l1 < 2.0 * gs);
        assert_true(l0 > 3.0 * gs);
        /* one well-shaped element across the 1 cm gap (measured 24-25 deg) */
        assert_true(st1.min_angle_deg > 15.0);
        /* planar box: round-off only; cylinder: the polygonal circles, as for the plain cylinder (1 %) */
        assert_true(uk_test_rel(st1.volume, rep.exact_volume) < (box ? 1e-9 : 0.01));
        /* the bottom, far from the gap, is untouched (< 1.2x its triangles) */
        assert_true(st1.n_tris_by_tag[UK_TAG_BOTTOM] < 1.2 * st0.n_tris_by_tag[UK_TAG_BOTTOM]);
        uk_mesh_destroy(&m0);
        uk_mesh_destroy(&m1);
        free_scene(s);
    }
}

static void test_box_roof(void **state)
{
    (void)state;
    const double L = 1.0, W = 0.5, h = 0.4, gap = 0.04, d = 0.05;
    uk_scene *s = make_box(L, W, h, 0.05);
    s->roof.type = UK_ROOF_PLATE;
    s->roof.rim_gap = gap;
    uk_roof roof = make_roof(d);
    uk_mesher_report rep;
    uk_mesh *m = build_ok(s, &roof, 1.0, &rep);
    uk_mesh_stats st;
    assert_closed(m, &st);
    print_stats("box + roof", &st, &rep, rep.exact_volume);
    double lx = L - 2 * gap, ly = W - 2 * gap;
    assert_true(fabs(rep.exact_volume - (L * W * h - lx * ly * d)) < 1e-12);
    /* planar: round-off only */
    assert_true(uk_test_rel(st.volume, rep.exact_volume) < 1e-9);
    double areas[UK_TAG_COUNT] = {2 * (L + W) * h, L * W, L * W - lx * ly,
                                  lx * ly + 2 * (lx + ly) * d};
    assert_areas(&st, areas, 1e-9);
    uk_mesh_destroy(&m);
    free_scene(s);
}

/* Full cover (rim gap 0): the whole top is roof at z = -draft, no step. */
static void test_full_cover(void **state)
{
    (void)state;
    const double R = 0.5, h = 0.5, d = 0.06;
    uk_scene *s = make_cylinder(R, h, 0.06);
    s->roof.type = UK_ROOF_PLATE;
    s->roof.rim_gap = 0;
    uk_roof roof = make_roof(d);
    uk_mesher_report rep;
    uk_mesh *m = build_ok(s, &roof, 1.0, &rep);
    uk_mesh_stats st;
    assert_closed(m, &st);
    assert_true(fabs(rep.exact_volume - PI * R * R * (h - d)) < 1e-12);
    assert_true(uk_test_rel(st.volume, rep.exact_volume) < 0.01);
    double areas[UK_TAG_COUNT] = {2 * PI * R * (h - d), PI * R * R, 0, PI * R * R};
    assert_areas(&st, areas, 0.02);
    for (size_t t = 0; t < m->n_tris; ++t)
        if (m->tags[t] == UK_TAG_ROOF)
            for (int k = 0; k < 3; ++k) assert_true(fabs(m->nodes[3 * (size_t)m->tris[3 * t + k] + 2] + d) < 1e-9);
    uk_mesh_destroy(&m);
    free_scene(s);
}

/* ---- mesher: .geo shapes ---------------------------------------------------- */

static void test_geo_conical(void **state)
{
    (void)state;
    uk_scene *s = make_geo("geometries/conical-bottom.geo", 0.06);
    uk_mesher_report rep;
    uk_mesh *m = build_ok(s, NULL, 1.0, &rep);
    uk_mesh_stats st;
    assert_closed(m, &st);
    const double R = 0.5, H = 0.5, C = 0.1;
    double exact = PI * R * R * H + PI * R * R * C / 3;
    print_stats("conical-bottom.geo", &st, &rep, exact);
    assert_true(isnan(rep.exact_volume));
    assert_true(uk_test_rel(st.volume, exact) < 0.01); /* 1 %, as for the cylinder */
    double areas[UK_TAG_COUNT] = {2 * PI * R * H, PI * R * hypot(R, C), PI * R * R, 0};
    assert_areas(&st, areas, 0.02);
    uk_mesh_destroy(&m);
    free_scene(s);
}

static void test_geo_baffled(void **state)
{
    (void)state;
    uk_scene *s = make_geo("geometries/baffled.geo", 0.06);
    uk_mesher_report rep;
    uk_mesh *m = build_ok(s, NULL, 1.0, &rep);
    uk_mesh_stats st;
    assert_closed(m, &st);
    const double R = 0.5, D = 0.6, Ri = 0.35, T = 0.02;
    double exact = PI * R * R * D - PI * (R * R - Ri * Ri) * T;
    print_stats("baffled.geo", &st, &rep, exact);
    assert_true(uk_test_rel(st.volume, exact) < 0.01); /* 1 %, as for the cylinder */
    double wall = 2 * PI * R * (D - T) + 2 * PI * (R * R - Ri * Ri) + 2 * PI * Ri * T;
    double areas[UK_TAG_COUNT] = {wall, PI * R * R, PI * R * R, 0};
    assert_areas(&st, areas, 0.02);
    uk_mesh_destroy(&m);
    free_scene(s);
}

static void test_geo_errors(void **state)
{
    (void)state;
    uk_mesh *m = NULL;
    uk_mesher_report rep;
    /* missing file */
    uk_scene *s = make_geo("geometries/no-such-tank.geo", 0.1);
    assert_int_equal(uk_mesher_build(s, NULL, 1.0, &m, &rep), UK_ERR_IO);
    assert_null(m);
    assert_non_null(strstr(uk_error_message(), "no-such-tank.geo"));
    free_scene(s);

    /* a .geo without the "surface" group */
    char *dir = uk_test_tmpdir();
    char *path = uk_test_write_file(dir, "nosurface.geo",
                                    "SetFactory(\"OpenCASCADE\");\n"
                                    "Box(1) = {-0.5, -0.5, -0.5, 1, 1, 0.5};\n"
                                    "Physical Surface(\"wall\") = {1, 2, 3, 4};\n"
                                    "Physical Surface(\"bottom\") = {5};\n");
    s = make_geo(path, 0.2);
    assert_int_equal(uk_mesher_build(s, NULL, 1.0, &m, &rep), UK_ERR_INPUT);
    assert_null(m);
    print_message("  error: %s\n", uk_error_message());
    assert_non_null(strstr(uk_error_message(), "nosurface.geo"));
    assert_non_null(strstr(uk_error_message(), "\"surface\""));
    free_scene(s);

    /* a complete box .geo works, but not with a roof (no "roof" group) */
    char *path2 = uk_test_write_file(dir, "box.geo",
                                     "SetFactory(\"OpenCASCADE\");\n"
                                     "Box(1) = {-0.5, -0.5, -0.5, 1, 1, 0.5};\n"
                                     "Physical Surface(\"wall\") = {1, 2, 3, 4};\n"
                                     "Physical Surface(\"bottom\") = {5};\n"
                                     "Physical Surface(\"surface\") = {6};\n");
    s = make_geo(path2, 0.2);
    s->tank.liquid_depth = 0.5; /* the box's depth: another is an error (tests/cli_mesh_fit.sh) */
    m = build_ok(s, NULL, 1.0, &rep);
    uk_mesh_stats st;
    assert_closed(m, &st);
    assert_true(uk_test_rel(st.volume, 0.5) < 1e-9); /* planar: round-off */
    uk_mesh_destroy(&m);
    uk_roof roof = make_roof(0.05);
    assert_int_equal(uk_mesher_build(s, &roof, 1.0, &m, &rep), UK_ERR_NOTIMPL);
    assert_non_null(strstr(uk_error_message(), "roof"));
    print_message("  error: %s\n", uk_error_message());
    free_scene(s);

    /* a face in no group */
    char *path4 = uk_test_write_file(dir, "orphan.geo",
                                     "SetFactory(\"OpenCASCADE\");\n"
                                     "Box(1) = {-0.5, -0.5, -0.5, 1, 1, 0.5};\n"
                                     "Physical Surface(\"wall\") = {1, 2, 3};\n"
                                     "Physical Surface(\"bottom\") = {5};\n"
                                     "Physical Surface(\"surface\") = {6};\n");
    s = make_geo(path4, 0.2);
    assert_int_equal(uk_mesher_build(s, NULL, 1.0, &m, &rep), UK_ERR_INPUT);
    print_message("  error: %s\n", uk_error_message());
    assert_non_null(strstr(uk_error_message(), "surface 4 is in none of the physical surfaces"));
    free_scene(s);
    remove(path4);
    free(path4);

    /* a .geo with a syntax error: a gmsh (library) error, not a crash */
    char *path3 = uk_test_write_file(dir, "broken.geo", "SetFactory(\"OpenCASCADE\");\nBox(1) = {0, 0;\n");
    s = make_geo(path3, 0.2);
    int st3 = uk_mesher_build(s, NULL, 1.0, &m, &rep);
    assert_int_not_equal(st3, UK_OK);
    assert_null(m);
    print_message("  error: %s\n", uk_error_message());
    free_scene(s);
    remove(path);
    remove(path2);
    remove(path3);
    rmdir(dir);
    free(path);
    free(path2);
    free(path3);
    free(dir);
}

static void test_bad_input(void **state)
{
    (void)state;
    uk_mesh *m = NULL;
    uk_scene *s = make_cylinder(0.5, 0.6, 0.06);
    uk_roof roof = make_roof(0.7); /* deeper than the liquid */
    assert_int_equal(uk_mesher_build(s, &roof, 1.0, &m, NULL), UK_ERR_INPUT);
    assert_non_null(strstr(uk_error_message(), "draft"));
    s->mesh.size = 0;
    assert_int_equal(uk_mesher_build(s, NULL, 1.0, &m, NULL), UK_ERR_INPUT);
    assert_non_null(strstr(uk_error_message(), "mesh.size"));
    assert_null(m);
    free_scene(s);
}

/* ---- mesh module on hand-made meshes ----------------------------------------- */

/* Unit tetrahedron, outward: volume 1/6. */
static uk_mesh *make_tet(void)
{
    uk_mesh *m = NULL;
    assert_int_equal(uk_mesh_create(4, 4, &m), UK_OK);
    const double x[12] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1};
    const int32_t t[12] = {0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3};
    memcpy(m->nodes, x, sizeof x);
    memcpy(m->tris, t, sizeof t);
    for (int i = 0; i < 4; ++i) m->tags[i] = UK_TAG_WALL;
    return m;
}

static void test_check_tet(void **state)
{
    (void)state;
    uk_mesh *m = make_tet();
    uk_mesh_stats st;
    assert_int_equal(uk_mesh_check(m), UK_OK);
    assert_int_equal(uk_mesh_stats_compute(m, &st), UK_OK);
    assert_true(fabs(st.volume - 1.0 / 6.0) < 1e-15); /* round-off */
    assert_true(fabs(st.min_angle_deg - 45.0) < 1e-12);
    assert_true(fabs(st.area_by_tag[UK_TAG_WALL] - (1.5 + sqrt(3.0) / 2)) < 1e-14);
    double n[3], a;
    uk_mesh_triangle_normal(m, 3, n, &a);
    double r3 = 1 / sqrt(3.0);
    assert_true(fabs(n[0] - r3) < 1e-15 && fabs(n[1] - r3) < 1e-15 && fabs(n[2] - r3) < 1e-15);
    assert_true(fabs(a - sqrt(3.0) / 2) < 1e-15);
    assert_string_equal(uk_tag_name(UK_TAG_WALL), "wall");
    assert_string_equal(uk_tag_name(UK_TAG_BOTTOM), "bottom");
    assert_string_equal(uk_tag_name(UK_TAG_SURFACE), "surface");
    assert_string_equal(uk_tag_name(UK_TAG_ROOF), "roof");
    uk_mesh_destroy(&m);
    uk_mesh_destroy(&m); /* NULL is fine */
}

static void test_check_open(void **state)
{
    (void)state;
    uk_mesh *m = make_tet();
    m->n_tris = 3; /* drop one face */
    assert_int_equal(uk_mesh_check(m), UK_ERR_INPUT);
    print_message("  error: %s\n", uk_error_message());
    assert_non_null(strstr(uk_error_message(), "not closed: 3 edges belong to one triangle only"));
    uk_mesh_stats st;
    assert_int_equal(uk_mesh_stats_compute(m, &st), UK_OK);
    assert_int_equal(st.n_open_edges, 3);
    uk_mesh_destroy(&m);
}

static void test_check_flipped(void **state)
{
    (void)state;
    uk_mesh *m = make_tet();
    int32_t tmp = m->tris[4];
    m->tris[4] = m->tris[5];
    m->tris[5] = tmp;
    assert_int_equal(uk_mesh_check(m), UK_ERR_INPUT);
    print_message("  error: %s\n", uk_error_message());
    assert_non_null(strstr(uk_error_message(), "inconsistent orientation"));
    uk_mesh_stats st;
    assert_int_equal(uk_mesh_stats_compute(m, &st), UK_OK);
    assert_int_equal(st.n_bad_edges, 3);
    uk_mesh_destroy(&m);
}

static void test_check_inside_out(void **state)
{
    (void)state;
    uk_mesh *m = make_tet();
    for (int t = 0; t < 4; ++t) {
        int32_t tmp = m->tris[3 * t + 1];
        m->tris[3 * t + 1] = m->tris[3 * t + 2];
        m->tris[3 * t + 2] = tmp;
    }
    assert_int_equal(uk_mesh_check(m), UK_ERR_INPUT);
    print_message("  error: %s\n", uk_error_message());
    assert_non_null(strstr(uk_error_message(), "negative volume"));
    assert_non_null(strstr(uk_error_message(), "normals point into the liquid"));
    uk_mesh_destroy(&m);
}

static void test_check_degenerate_and_indices(void **state)
{
    (void)state;
    uk_mesh *m = make_tet();
    /* move node 3 into the plane of face 0-1-2's neighbours: collapse to z = 0 on the edge 0-1 */
    m->nodes[9] = 0.5;
    m->nodes[10] = 0;
    m->nodes[11] = 0;
    assert_int_equal(uk_mesh_check(m), UK_ERR_INPUT);
    print_message("  error: %s\n", uk_error_message());
    assert_non_null(strstr(uk_error_message(), "degenerate"));
    uk_mesh_destroy(&m);
    m = make_tet();
    m->tris[0] = 7;
    assert_int_equal(uk_mesh_check(m), UK_ERR_INPUT);
    assert_non_null(strstr(uk_error_message(), "node 7"));
    uk_mesh_destroy(&m);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_check_tet),
        cmocka_unit_test(test_check_open),
        cmocka_unit_test(test_check_flipped),
        cmocka_unit_test(test_check_inside_out),
        cmocka_unit_test(test_check_degenerate_and_indices),
        cmocka_unit_test(test_cylinder),
        cmocka_unit_test(test_box),
        cmocka_unit_test(test_cylinder_convergence),
        cmocka_unit_test(test_surface_size),
        cmocka_unit_test(test_gap_size),
        cmocka_unit_test(test_gap_size_fine_mesh),
        cmocka_unit_test(test_cylinder_roof),
        cmocka_unit_test(test_box_roof),
        cmocka_unit_test(test_full_cover),
        cmocka_unit_test(test_geo_conical),
        cmocka_unit_test(test_geo_baffled),
        cmocka_unit_test(test_geo_errors),
        cmocka_unit_test(test_bad_input),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
