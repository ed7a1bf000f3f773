/* test_bem — influence coefficients, alpha, multiple nodes, plans, verify cases (solver/core/bem, uk_verify.c).
 *
 * Meshes are procedural (uk_verify_box_mesh / uk_verify_cylinder_mesh) except the
 * last test, which meshes scenes/seed-validation.yaml with gmsh at size 0.12 m.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "uk_bem.h"
#include "uk_bem_research.h"
#include "uk_error.h"
#include "uk_mesh.h"
#include "uk_mesher.h"
#include "uk_quad.h"
#include "uk_scene.h"
#include "uk_verify.h"
#include "uk_test_support.h"

#define PI 3.14159265358979323846

static double dot3(const double *a, const double *b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

/* Solid angle of triangle abc seen from p, positive on the side opposite to the
 * normal (b-a)x(c-a) (Van Oosterom & Strackee 1983). */
static double solid_angle(const double *p, const double *a, const double *b, const double *c)
{
    double R[3][3], r[3];
    const double *V[3] = {a, b, c};
    for (int i = 0; i < 3; i++) {
        for (int d = 0; d < 3; d++) R[i][d] = V[i][d] - p[d];
        r[i] = sqrt(dot3(R[i], R[i]));
    }
    double cr[3] = {R[1][1] * R[2][2] - R[1][2] * R[2][1], R[1][2] * R[2][0] - R[1][0] * R[2][2],
                    R[1][0] * R[2][1] - R[1][1] * R[2][0]};
    double den = r[0] * r[1] * r[2] + dot3(R[0], R[1]) * r[2] + dot3(R[0], R[2]) * r[1] + dot3(R[1], R[2]) * r[0];
    return 2.0 * atan2(dot3(R[0], cr), den);
}

/* Reference integrals by brute force: T split into signed triangles around the foot F
 * of p, each mapped from F by the Duffy map, composite Gauss-Legendre graded towards F
 * (u) and uniform (v).  Slow but independent of the code under test. */
static void reference(const double *p, const double *a, const double *b, const double *c, double g[3], double h[3])
{
    const double *V[3] = {a, b, c};
    double e1[3], e2[3], n[3];
    for (int d = 0; d < 3; d++) { e1[d] = b[d] - a[d]; e2[d] = c[d] - a[d]; }
    n[0] = e1[1] * e2[2] - e1[2] * e2[1]; n[1] = e1[2] * e2[0] - e1[0] * e2[2]; n[2] = e1[0] * e2[1] - e1[1] * e2[0];
    double A2 = sqrt(dot3(n, n));
    for (int d = 0; d < 3; d++) n[d] /= A2;
    double pa[3] = {p[0] - a[0], p[1] - a[1], p[2] - a[2]};
    double zs = dot3(pa, n), F[3];
    for (int d = 0; d < 3; d++) F[d] = p[d] - zs * n[d];
    double x[30], w[30];
    uk_quad_gauss_legendre(30, x, w);
    for (int k = 0; k < 3; k++) g[k] = h[k] = 0.0;
    for (int s = 0; s < 3; s++) {
        const double *y1 = V[s], *y2 = V[(s + 1) % 3];
        double f1[3], f2[3], cr[3];
        for (int d = 0; d < 3; d++) { f1[d] = y1[d] - F[d]; f2[d] = y2[d] - y1[d]; }
        cr[0] = f1[1] * f2[2] - f1[2] * f2[1]; cr[1] = f1[2] * f2[0] - f1[0] * f2[2]; cr[2] = f1[0] * f2[1] - f1[1] * f2[0];
        double jac = dot3(cr, n); /* signed 2 * area */
        if (fabs(jac) < 1e-300) continue;
        double L = sqrt(dot3(f1, f1)) + sqrt(dot3(f2, f2));
        double u0 = fmax(fabs(zs) / L, 1e-12) * 0.01;
        double brk[64];
        int nb = 0;
        brk[nb++] = 0.0;
        for (double u = u0; u < 1.0 && nb < 62; u *= 2.0) brk[nb++] = u;
        brk[nb++] = 1.0;
        for (int iu = 0; iu + 1 < nb; iu++)
            for (int qu = 0; qu < 30; qu++) {
                double u = brk[iu] + (brk[iu + 1] - brk[iu]) * x[qu], wu = (brk[iu + 1] - brk[iu]) * w[qu];
                for (int iv = 0; iv < 16; iv++)
                    for (int qv = 0; qv < 30; qv++) {
                        double v = (iv + x[qv]) / 16.0, wv = w[qv] / 16.0;
                        double y[3], R[3];
                        for (int d = 0; d < 3; d++) y[d] = F[d] + u * f1[d] + u * v * f2[d];
                        for (int d = 0; d < 3; d++) R[d] = y[d] - p[d];
                        double r = sqrt(dot3(R, R));
                        if (!(r > 0)) continue;
                        /* barycentrics of y in abc */
                        double ya[3] = {y[0] - a[0], y[1] - a[1], y[2] - a[2]}, t1[3], t2[3];
                        t1[0] = ya[1] * e2[2] - ya[2] * e2[1]; t1[1] = ya[2] * e2[0] - ya[0] * e2[2]; t1[2] = ya[0] * e2[1] - ya[1] * e2[0];
                        t2[0] = e1[1] * ya[2] - e1[2] * ya[1]; t2[1] = e1[2] * ya[0] - e1[0] * ya[2]; t2[2] = e1[0] * ya[1] - e1[1] * ya[0];
                        double l2 = dot3(t1, n) / A2, l3 = dot3(t2, n) / A2, N[3] = {1.0 - l2 - l3, l2, l3};
                        double dw = wu * wv * u * jac;
                        for (int k = 0; k < 3; k++) {
                            g[k] += dw * N[k] / r;
                            h[k] -= dw * N[k] * dot3(R, n) / (r * r * r);
                        }
                    }
            }
    }
}

/* G with p at a vertex: the analytic formula against (a) the polar form
 * int dA/r = d [ln(sec + tan)] over the opposite edge and (b) a 40x40 collapsed
 * Gauss rule per shape function.  Slivers and obtuse triangles included.
 * Tolerance 1e-12 relative: both sides are exact up to round-off. */
static void test_singular_vertex(void **state)
{
    (void)state;
    const double tris[][3][3] = {
        {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}},
        {{0, 0, 0}, {1, 0, 0}, {0.5, 0.866, 0}},
        {{0.1, 0.2, 0.3}, {1.1, 0.4, 0.2}, {0.3, 0.9, 1.0}},
        {{0, 0, 0}, {1, 0, 0}, {0.5, 0.02, 0}},   /* sliver: 2.3 degree angles at 0 and 1 */
        {{0, 0, 0}, {1, 0, 0}, {-0.8, 0.05, 0}},  /* obtuse at vertex 0 */
        {{0, 0, 0}, {0.03, 0, 0}, {0.0, 1.0, 0}}, /* small angle at vertex 2 */
    };
    static double l[3 * 40 * 40], w[40 * 40];
    uk_quad_triangle_collapsed(40, l, w);
    for (size_t t = 0; t < sizeof tris / sizeof tris[0]; t++)
        for (int v = 0; v < 3; v++) {
            const double *a = tris[t][0], *b = tris[t][1], *c = tris[t][2];
            const double *V[3] = {a, b, c};
            double g[3], h[3];
            uk_bem_element(V[v], a, b, c, v, 2, g, h);
            assert_true(h[0] == 0.0 && h[1] == 0.0 && h[2] == 0.0); /* flat element through p */
            /* (a) polar form for the total */
            const double *P = V[v], *Q1 = V[(v + 1) % 3], *Q2 = V[(v + 2) % 3];
            double e[3], q1p[3], q2p[3];
            for (int d = 0; d < 3; d++) { e[d] = Q2[d] - Q1[d]; q1p[d] = Q1[d] - P[d]; q2p[d] = Q2[d] - P[d]; }
            double le = sqrt(dot3(e, e));
            double s1 = dot3(q1p, e) / le, s2 = dot3(q2p, e) / le; /* signed positions along the edge */
            double dd = sqrt(fmax(0.0, dot3(q1p, q1p) - s1 * s1));  /* distance P to the edge line */
            double total = dd * (asinh(s2 / dd) - asinh(s1 / dd));
            double gs = g[0] + g[1] + g[2];
            if (fabs(gs - total) > 1e-12 * total) fail_msg("tri %zu vertex %d: G sum %.15g vs polar %.15g", t, v, gs, total);
            /* (b) Duffy map from vertex v, 4 Gauss points in u (the integrand is
             * linear there) and 64 x 20 composite Gauss points in v (smooth, but
             * peaked for slivers) */
            double e1[3], e2[3], cr[3], xg[20], wg[20], xu[4], wu[4];
            for (int d = 0; d < 3; d++) { e1[d] = Q1[d] - P[d]; e2[d] = Q2[d] - Q1[d]; }
            cr[0] = e1[1] * e2[2] - e1[2] * e2[1]; cr[1] = e1[2] * e2[0] - e1[0] * e2[2]; cr[2] = e1[0] * e2[1] - e1[1] * e2[0];
            double J = sqrt(dot3(cr, cr)), ref[3] = {0, 0, 0};
            uk_quad_gauss_legendre(20, xg, wg);
            uk_quad_gauss_legendre(4, xu, wu);
            for (int iv = 0; iv < 64; iv++)
                for (int qv = 0; qv < 20; qv++) {
                    double vv = (iv + xg[qv]) / 64.0, wv = wg[qv] / 64.0;
                    for (int qu = 0; qu < 4; qu++) {
                        double u = xu[qu], Lm[3], y[3], R[3];
                        Lm[v] = 1.0 - u; Lm[(v + 1) % 3] = u * (1.0 - vv); Lm[(v + 2) % 3] = u * vv;
                        for (int d = 0; d < 3; d++) y[d] = Lm[0] * a[d] + Lm[1] * b[d] + Lm[2] * c[d];
                        for (int d = 0; d < 3; d++) R[d] = y[d] - P[d];
                        double r = sqrt(dot3(R, R));
                        for (int k = 0; k < 3; k++) ref[k] += wu[qu] * wv * J * u * Lm[k] / r;
                    }
                }
            for (int k = 0; k < 3; k++)
                if (fabs(g[k] - ref[k]) > 1e-11 * gs) fail_msg("tri %zu vertex %d N%d: %.15g vs %.15g", t, v, k, g[k], ref[k]);
        }
}

/* Near-singular and regular integrals against the brute-force reference, and the
 * sum of H against the exact solid angle.  Points above the centroid, above an
 * edge, in the plane just outside an edge and far away.  Tolerance 3e-4 of the
 * element's largest entry (the 3-point far rule at d/h ~ 13 is the worst case;
 * 3e-5 for the solid angle): the quadrature tiers are
 * chosen for ~2e-5 per element sum (docs/bem.md), far below the 1e-3
 * discretisation errors of the verify cases. */
static void test_near_singular(void **state)
{
    (void)state;
    const double a[3] = {0, 0, 0}, b[3] = {1, 0, 0}, c[3] = {0.3, 0.8, 0};
    const double pts[][3] = {
        {0.43, 0.27, 0.3}, {0.43, 0.27, 0.01}, {0.43, 0.27, -0.001}, {0.43, 0.27, 1e-5},
        {0.5, -0.001, 0.002}, {0.5, -0.01, 0.0}, {1.0005, 0.0, 0.0}, {-0.3, 0.9, 0.05},
        {0.65, 0.4, 0.0005}, {3.0, 2.0, -1.0}, {12.0, -5.0, 4.0},
    };
    for (size_t i = 0; i < sizeof pts / sizeof pts[0]; i++) {
        double g[3], h[3], gr[3], hr[3];
        uk_bem_element(pts[i], a, b, c, -1, 2, g, h);
        reference(pts[i], a, b, c, gr, hr);
        double gmax = fmax(fabs(gr[0]), fmax(fabs(gr[1]), fabs(gr[2])));
        double hmax = fmax(fabs(hr[0]), fmax(fabs(hr[1]), fabs(hr[2])));
        double om = solid_angle(pts[i], a, b, c);
        for (int k = 0; k < 3; k++) {
            if (fabs(g[k] - gr[k]) > 3e-4 * gmax)
                fail_msg("point %zu: G%d %.10g vs reference %.10g", i, k, g[k], gr[k]);
            if (fabs(h[k] - hr[k]) > 3e-4 * hmax + 1e-12)
                fail_msg("point %zu: H%d %.10g vs reference %.10g", i, k, h[k], hr[k]);
        }
        /* the reference itself against the exact solid angle (1e-7: brute force, limited
         * by the graded rule for points within 1e-3 of an edge) */
        if (!(fabs(hr[0] + hr[1] + hr[2] + om) <= 1e-7 * fmax(fabs(om), 1e-3)))
            fail_msg("point %zu: reference H sum %.12g vs solid angle %.12g", i, hr[0] + hr[1] + hr[2], -om);
        assert_true(fabs(h[0] + h[1] + h[2] + om) <= 3e-5 * fmax(fabs(om), 1e-3));
    }
    /* p inside the element (split in three): G against the reference, H = 0 */
    double bary[3] = {0.5, 0.25, 0.25}, p[3], g[3], h[3], gr[3], hr[3];
    for (int d = 0; d < 3; d++) p[d] = bary[0] * a[d] + bary[1] * b[d] + bary[2] * c[d];
    uk_bem_element_inside(p, a, b, c, bary, g, h);
    double pz[3] = {p[0], p[1], 1e-9};
    reference(pz, a, b, c, gr, hr);
    for (int k = 0; k < 3; k++) {
        assert_true(fabs(g[k] - gr[k]) < 1e-6 * gr[k]); /* reference sits 1e-9 off the plane */
        assert_true(h[k] == 0.0);
    }
}


/* Interior solid angle at mesh node i from the dihedral angles of its edges:
 * the spherical polygon of the incident faces has angles theta_k (interior
 * dihedral angles), area sum theta_k - (n - 2) pi.  Independent of the BEM code. */
static double vertex_solid_angle(const uk_mesh *m, int i)
{
    double sum = 0.0;
    int nedges = 0;
    for (size_t t = 0; t < m->n_tris; t++) {
        for (int k = 0; k < 3; k++) {
            if (m->tris[3 * t + k] != i) continue;
            /* edge i -> v with t on its left; the triangle across it, u */
            int v = m->tris[3 * t + (k + 1) % 3];
            for (size_t u = 0; u < m->n_tris; u++) {
                for (int l = 0; l < 3; l++) {
                    if (m->tris[3 * u + l] == v && m->tris[3 * u + (l + 1) % 3] == i) {
                        double n1[3], n2[3], A, e[3];
                        uk_mesh_triangle_normal(m, t, n1, &A);
                        uk_mesh_triangle_normal(m, u, n2, &A);
                        for (int d = 0; d < 3; d++) e[d] = m->nodes[3 * v + d] - m->nodes[3 * i + d];
                        double le = sqrt(dot3(e, e));
                        double c[3] = {n1[1] * n2[2] - n1[2] * n2[1], n1[2] * n2[0] - n1[0] * n2[2], n1[0] * n2[1] - n1[1] * n2[0]};
                        double psi = atan2(dot3(c, e) / le, dot3(n1, n2)); /* bending, > 0 convex */
                        sum += PI - psi;
                        nedges++;
                    }
                }
            }
        }
    }
    return sum - (nedges - 2) * PI;
}

static int node_near(const uk_mesh *m, double x, double y, double z)
{
    for (size_t i = 0; i < m->n_nodes; i++) {
        const double *p = m->nodes + 3 * i;
        if (fabs(p[0] - x) < 1e-9 && fabs(p[1] - y) < 1e-9 && fabs(p[2] - z) < 1e-9) return (int)i;
    }
    return -1;
}

/* alpha from the rigid mode is the interior solid angle: 2 pi on a face, pi on a
 * right-angle edge, pi/2 at a box corner.  Tolerance 1e-4 relative: the sum of
 * H over the whole closed surface carries the per-element quadrature error.
 * Also H phi = G q for phi = x on the box, where linear elements are exact (q is
 * piecewise constant and the multiple nodes carry each face's value): the
 * residual is pure quadrature error, tolerance 1e-4 of |G q|. */
static void test_alpha_box(void **state)
{
    (void)state;
    uk_mesh *m = NULL;
    assert_int_equal(uk_verify_box_mesh(1.0, 0.8, 0.6, 0.1, &m), UK_OK);
    uk_bc bc[UK_TAG_COUNT] = {UK_BC_NEUMANN, UK_BC_NEUMANN, UK_BC_NEUMANN, UK_BC_NEUMANN};
    uk_bem_nodes *nb = NULL;
    uk_bem_matrices *M = NULL;
    assert_int_equal(uk_bem_nodes_create(m, bc, NULL, &nb), UK_OK);
    assert_int_equal(uk_bem_matrices_create(m, nb, NULL, &M), UK_OK);
    int face = node_near(m, 0.0, 0.0, -0.6), edge = node_near(m, 0.5, 0.0, -0.6),
        corner = node_near(m, 0.5, 0.4, 0.0), vedge = node_near(m, -0.5, 0.4, -0.3);
    assert_true(face >= 0 && edge >= 0 && corner >= 0 && vedge >= 0);
    assert_true(fabs(M->alpha[face] - 2 * PI) < 1e-4 * 2 * PI);
    assert_true(fabs(M->alpha[edge] - PI) < 1e-4 * PI);
    assert_true(fabs(M->alpha[vedge] - PI) < 1e-4 * PI);
    assert_true(fabs(M->alpha[corner] - PI / 2) < 1e-4 * PI / 2);
    assert_true(fabs(vertex_solid_angle(m, corner) - PI / 2) < 1e-12);
    assert_true(fabs(vertex_solid_angle(m, edge) - PI) < 1e-12);
    assert_true(fabs(vertex_solid_angle(m, face) - 2 * PI) < 1e-12);
    /* every collocation alpha lies in (0, 4 pi) and rows of H sum to zero */
    for (size_t i = 0; i < M->n_rows; i++) {
        assert_true(M->alpha[i] > 0 && M->alpha[i] < 4 * PI);
        double s = 0.0;
        for (size_t j = 0; j < M->n_cols; j++) s += M->H[j * M->n_rows + i];
        assert_true(fabs(s) < 1e-10);
    }
    /* H phi = G q for phi = x */
    double worst = 0.0, scale = 0.0;
    for (size_t i = 0; i < M->n_rows; i++) {
        double hp = 0.0, gq = 0.0, gabs = 0.0;
        for (size_t j = 0; j < M->n_cols; j++) {
            hp += M->H[j * M->n_rows + i] * nb->x[3 * j];
            gq += M->G[j * M->n_rows + i] * nb->normal[3 * j];
            gabs += fabs(M->G[j * M->n_rows + i] * nb->normal[3 * j]);
        }
        worst = fmax(worst, fabs(hp - gq));
        scale = fmax(scale, gabs);
    }
    assert_true(worst < 1e-4 * scale);
    uk_bem_matrices_destroy(&M);
    uk_bem_nodes_destroy(&nb);
    assert_null(M);
    assert_null(nb);
    uk_mesh_destroy(&m);
}

/* The faceted cylinder: alpha at every node equals the polyhedral solid angle
 * from the dihedral angles (tolerance 1e-4, quadrature); wall nodes are near
 * 2 pi and the rim near pi (10 %: the staggered facets bend). */
static void test_alpha_cylinder(void **state)
{
    (void)state;
    uk_mesh *m = NULL;
    assert_int_equal(uk_verify_cylinder_mesh(0.5, 0.6, 0.1, &m), UK_OK);
    uk_bc bc[UK_TAG_COUNT] = {UK_BC_NEUMANN, UK_BC_NEUMANN, UK_BC_DIRICHLET, UK_BC_NEUMANN};
    uk_bem_nodes *nb = NULL;
    uk_bem_matrices *M = NULL;
    assert_int_equal(uk_bem_nodes_create(m, bc, NULL, &nb), UK_OK);
    assert_int_equal(uk_bem_matrices_create(m, nb, NULL, &M), UK_OK);
    int rim = 0, wall = 0;
    for (size_t i = 0; i < m->n_nodes; i++) {
        const double *p = m->nodes + 3 * i;
        double r = hypot(p[0], p[1]);
        double geo = vertex_solid_angle(m, (int)i);
        if (!(fabs(M->alpha[i] - geo) < 1e-4 * geo))
            fail_msg("node %zu (r %.3f z %.3f): alpha/pi %.6f, geometric %.6f", i, r, p[2], M->alpha[i] / PI, geo / PI);
        if (fabs(r - 0.5) < 1e-9 && fabs(p[2] + 0.6) < 1e-9) {
            assert_true(fabs(M->alpha[i] - PI) < 0.1 * PI);
            assert_int_equal(nb->n_copies[i], 2);
            rim++;
        } else if (fabs(r - 0.5) < 1e-9 && p[2] < -0.05 && p[2] > -0.55) {
            assert_true(fabs(M->alpha[i] - 2 * PI) < 0.1 * 2 * PI);
            assert_int_equal(nb->n_copies[i], 1);
            wall++;
        }
    }
    assert_true(rim > 20 && wall > 100);
    uk_bem_matrices_destroy(&M);
    uk_bem_nodes_destroy(&nb);
    uk_mesh_destroy(&m);
}

/* Multiple nodes: on the box every edge node has 2 copies and every corner 3;
 * all-Dirichlet needs one edge row per extra copy, mixed none; a Dirichlet/Neumann
 * change on a flat face splits the nodes of that line too. */
static void test_multiple_nodes(void **state)
{
    (void)state;
    uk_mesh *m = NULL;
    assert_int_equal(uk_verify_box_mesh(1.0, 0.8, 0.6, 0.2, &m), UK_OK);
    uk_bc mixed[UK_TAG_COUNT] = {UK_BC_NEUMANN, UK_BC_NEUMANN, UK_BC_DIRICHLET, UK_BC_NEUMANN};
    uk_bc dir[UK_TAG_COUNT] = {UK_BC_DIRICHLET, UK_BC_DIRICHLET, UK_BC_DIRICHLET, UK_BC_DIRICHLET};
    uk_bem_nodes *nb = NULL;
    assert_int_equal(uk_bem_nodes_create(m, mixed, NULL, &nb), UK_OK);
    uk_bem_nodes_diag dg;
    uk_bem_nodes_diagnose(nb, &dg);
    /* 5 x 4 x 3 cells: edge nodes (without corners) 4*(4+3+2) = 36, corners 8 */
    assert_int_equal(nb->n, m->n_nodes + 36 + 2 * 8);
    assert_int_equal(dg.n_multiple, 36 + 8);
    assert_int_equal(dg.n_rel, 0);
    assert_int_equal(nb->n_coll, m->n_nodes);
    int corner = node_near(m, 0.5, 0.4, 0.0);
    assert_int_equal(nb->n_copies[corner], 3);
    int ndir = 0;
    for (int g = 0; g < 3; g++) ndir += nb->dirichlet[nb->first_copy[corner] + g];
    assert_int_equal(ndir, 1);
    /* copies share the position; each copy's normal is its face's */
    for (int g = 0; g < 3; g++) {
        int32_t j = nb->first_copy[corner] + g;
        assert_int_equal(nb->mesh_node[j], corner);
        double s = fabs(nb->normal[3 * j]) + fabs(nb->normal[3 * j + 1]) + fabs(nb->normal[3 * j + 2]);
        assert_true(fabs(s - 1.0) < 1e-12); /* an axis direction */
    }
    uk_bem_nodes_destroy(&nb);
    assert_int_equal(uk_bem_nodes_create(m, dir, NULL, &nb), UK_OK);
    uk_bem_nodes_diagnose(nb, &dg);
    assert_int_equal(dg.n_rel, 36 + 2 * 8);
    assert_int_equal(nb->n_coll, nb->n);
    uk_bem_nodes_destroy(&nb);
    /* retag half of the top as roof (Neumann): the line x = 0 on the top splits */
    for (size_t t = 0; t < m->n_tris; t++) {
        if (m->tags[t] != UK_TAG_SURFACE) continue;
        double cx = 0.0;
        for (int k = 0; k < 3; k++) cx += m->nodes[3 * m->tris[3 * t + k]] / 3.0;
        if (cx > 0.1) m->tags[t] = UK_TAG_ROOF;
    }
    assert_int_equal(uk_bem_nodes_create(m, mixed, NULL, &nb), UK_OK);
    int mid = node_near(m, 0.1, 0.0, 0.0);
    assert_int_equal(nb->n_copies[mid], 2);
    uk_bem_nodes_destroy(&nb);
    uk_mesh_destroy(&m);
}

static void solve_exact(uk_bem_plan *plan, uk_verify_case fc, double *phi, double *q, double *ephi, double *eq)
{
    const uk_bem_nodes *nb = uk_bem_plan_nodes(plan);
    double x0[3] = {1.0, 0.2, 0.4};
    for (size_t j = 0; j < nb->n; j++) {
        double g[3];
        uk_verify_exact(fc, x0, nb->x + 3 * j, &ephi[j], g);
        eq[j] = dot3(g, nb->normal + 3 * j);
        phi[j] = nb->dirichlet[j] ? ephi[j] : NAN;
        q[j] = nb->dirichlet[j] ? NAN : eq[j];
    }
    if (uk_bem_plan_pure_neumann(plan)) phi[uk_bem_plan_fixed_node(plan)] = ephi[uk_bem_plan_fixed_node(plan)];
    assert_int_equal(uk_bem_plan_solve(plan, phi, q), UK_OK);
}

/* A flat Dirichlet/Neumann junction (surface/roof on one plane), the mixed solve:
 * phi = x^2 - z^2 within 2 % of its range (the verify target) on a 0.1 m box. */
static void test_flat_junction(void **state)
{
    (void)state;
    uk_mesh *m = NULL;
    assert_int_equal(uk_verify_box_mesh(1.0, 0.8, 0.6, 0.1, &m), UK_OK);
    for (size_t t = 0; t < m->n_tris; t++) {
        if (m->tags[t] != UK_TAG_SURFACE) continue;
        double cx = 0.0;
        for (int k = 0; k < 3; k++) cx += m->nodes[3 * m->tris[3 * t + k]] / 3.0;
        if (cx > 0.1) m->tags[t] = UK_TAG_ROOF;
    }
    uk_bc bc[UK_TAG_COUNT] = {UK_BC_NEUMANN, UK_BC_NEUMANN, UK_BC_DIRICHLET, UK_BC_NEUMANN};
    uk_bem_plan *plan = NULL;
    assert_int_equal(uk_bem_plan_create(m, bc, NULL, &plan), UK_OK);
    const uk_bem_nodes *nb = uk_bem_plan_nodes(plan);
    size_t n = nb->n;
    double *phi = malloc(n * sizeof *phi), *q = malloc(n * sizeof *q), *ep = malloc(n * sizeof *ep), *eq = malloc(n * sizeof *eq);
    solve_exact(plan, UK_VERIFY_X2_Z2, phi, q, ep, eq);
    double e = 0.0;
    for (size_t j = 0; j < n; j++) {
        if (nb->dirichlet[j]) e = fmax(e, fabs(q[j] - eq[j]) / 2.45); /* q range: 2 * 0.6 + 2 * 0.5 ... */
        else e = fmax(e, fabs(phi[j] - ep[j]) / 0.61);                /* phi range: 0.25 + 0.36 */
        /* copies agree on phi */
        assert_true(phi[j] == phi[nb->first_copy[nb->mesh_node[j]]]);
    }
    print_message("flat D/N junction, x^2-z^2: max error %.3e of the range\n", e);
    assert_true(e < 0.02);
    free(phi); free(q); free(ep); free(eq);
    uk_bem_plan_destroy(&plan);
    assert_null(plan);
    uk_mesh_destroy(&m);
}

/* Pure Neumann: incompatible data (q + 1) are corrected by the reported shift and
 * the solution still matches phi = x y (tolerance 2 % of the range: the verify
 * target); the plan can be updated after the nodes move. */
static void test_pure_neumann(void **state)
{
    (void)state;
    uk_mesh *m = NULL;
    assert_int_equal(uk_verify_box_mesh(1.0, 0.8, 0.6, 0.1, &m), UK_OK);
    uk_bc bc[UK_TAG_COUNT] = {UK_BC_NEUMANN, UK_BC_NEUMANN, UK_BC_NEUMANN, UK_BC_NEUMANN};
    uk_bem_plan *plan = NULL;
    assert_int_equal(uk_bem_plan_create(m, bc, NULL, &plan), UK_OK);
    assert_true(uk_bem_plan_pure_neumann(plan));
    const uk_bem_nodes *nb = uk_bem_plan_nodes(plan);
    size_t n = nb->n;
    double *phi = malloc(n * sizeof *phi), *q = malloc(n * sizeof *q), *ep = malloc(n * sizeof *ep), *eq = malloc(n * sizeof *eq);
    for (int pass = 0; pass < 3; pass++) {
        const uk_bem_stats *st = uk_bem_plan_stats(plan);
        double x0[3] = {0};
        for (size_t j = 0; j < n; j++) {
            double g[3];
            uk_verify_exact(UK_VERIFY_XY, x0, nb->x + 3 * j, &ep[j], g);
            eq[j] = dot3(g, nb->normal + 3 * j);
            q[j] = eq[j] + (pass == 1 ? 1.0 : 0.0);
            phi[j] = NAN;
        }
        long f = uk_bem_plan_fixed_node(plan);
        phi[f] = ep[f];
        assert_int_equal(uk_bem_plan_solve(plan, phi, q), UK_OK);
        double area = 0.0, e = 0.0, range = 0.0;
        for (size_t j = 0; j < n; j++) area += nb->weight[j];
        for (size_t j = 0; j < n; j++) range = fmax(range, fabs(ep[j]));
        for (size_t j = 0; j < n; j++) e = fmax(e, fabs(phi[j] - ep[j]) / (2 * range));
        print_message("pure Neumann pass %d: flux %.3e m^3/s, q shift %.3e m/s, max error %.3e\n", pass, st->flux, st->q_shift, e);
        if (pass == 1) {
            assert_true(fabs(st->flux - area) < 1e-3 * area); /* int (q + 1) = area */
            assert_true(fabs(st->q_shift - 1.0) < 0.01);      /* the whole 1 is taken off again */
        } else {
            assert_true(fabs(st->q_shift) < 0.01);
        }
        assert_true(e < 0.02);
        if (pass == 1) {
            /* move the nodes: stretch the box by 10 % in x, and update the plan */
            for (size_t i = 0; i < m->n_nodes; i++) m->nodes[3 * i] *= 1.1;
            assert_int_equal(uk_bem_plan_update(plan, m), UK_OK);
        }
    }
    free(phi); free(q); free(ep); free(eq);
    uk_bem_plan_destroy(&plan);
    uk_mesh_destroy(&m);
}

/* The direct solve (deferred plan: B not stored, mixed-precision LU) gives the
 * plan's solution: mixed conditions and pure Neumann (compatibility shift), two
 * data sets at once, on a 0.15 m box. */
static void test_direct_solve(void **state)
{
    (void)state;
    uk_mesh *m = NULL;
    assert_int_equal(uk_verify_box_mesh(1.0, 0.8, 0.6, 0.15, &m), UK_OK);
    for (int pure = 0; pure < 2; pure++) {
        uk_bc bc[UK_TAG_COUNT] = {UK_BC_NEUMANN, UK_BC_NEUMANN, pure ? UK_BC_NEUMANN : UK_BC_DIRICHLET, UK_BC_NEUMANN};
        uk_bem_plan *plan = NULL, *dplan = NULL;
        assert_int_equal(uk_bem_plan_create(m, bc, NULL, &plan), UK_OK);
        assert_int_equal(uk_bem_plan_create_deferred(m, bc, NULL, &dplan), UK_OK);
        const uk_bem_nodes *nb = uk_bem_plan_nodes(plan);
        const size_t n = nb->n;
        assert_int_equal(uk_bem_plan_nodes(dplan)->n, n);
        assert_true(uk_bem_direct_bytes(dplan, 2) > 8.0 * (double)n * (double)n * 0.9);
        double *phi = malloc(2 * n * sizeof *phi), *q = malloc(2 * n * sizeof *q), *ep = malloc(n * sizeof *ep),
               *eq = malloc(n * sizeof *eq), *ps = malloc(2 * n * sizeof *ps), *qs = malloc(2 * n * sizeof *qs);
        const uk_verify_case cases[2] = {UK_VERIFY_XY, UK_VERIFY_SOURCE};
        double sc = 0.0;
        for (int c = 0; c < 2; c++) {
            solve_exact(plan, cases[c], ps + c * n, qs + c * n, ep, eq); /* the plan's solution */
            for (size_t j = 0; j < n; j++) {
                phi[c * n + j] = nb->dirichlet[j] ? ep[j] : NAN;
                q[c * n + j] = nb->dirichlet[j] ? NAN : eq[j];
                sc = fmax(sc, fmax(fabs(ep[j]), fabs(eq[j])));
            }
            if (pure) phi[c * n + (size_t)uk_bem_plan_fixed_node(plan)] = ep[uk_bem_plan_fixed_node(plan)];
        }
        assert_int_equal(uk_bem_plan_solve_direct(dplan, m, 2, phi, q), UK_OK);
        assert_true(uk_bem_plan_stats(dplan)->mixed_iter >= 0);
        double e = 0.0;
        for (size_t j = 0; j < 2 * n; j++) e = fmax(e, fmax(fabs(phi[j] - ps[j]), fabs(q[j] - qs[j])));
        print_message("direct solve (%s): largest difference from the plan %.2e of %.2e\n",
                      pure ? "pure Neumann" : "mixed", e, sc);
        assert_true(e < 1e-9 * sc);
        assert_int_not_equal(uk_bem_plan_solve(dplan, phi, q), UK_OK);
        free(phi); free(q); free(ep); free(eq); free(ps); free(qs);
        uk_bem_plan_destroy(&plan);
        uk_bem_plan_destroy(&dplan);
    }
    uk_mesh_destroy(&m);
}

/* Bad meshes give a clear error from plan creation, not a singular matrix. */
static void test_bad_meshes(void **state)
{
    (void)state;
    uk_bc bc[UK_TAG_COUNT] = {UK_BC_NEUMANN, UK_BC_NEUMANN, UK_BC_DIRICHLET, UK_BC_NEUMANN};
    uk_bem_plan *plan = NULL;
    uk_mesh *m = NULL;
    const char *expect[] = {"degenerate", "open", "orientation", "volume", "degenerate"};
    for (int k = 0; k < 5; k++) {
        assert_int_equal(uk_verify_box_mesh(1.0, 0.8, 0.6, 0.2, &m), UK_OK);
        switch (k) {
        case 0: /* collapse a triangle onto a line: move a node onto its neighbour's edge */
            m->tris[3 * 5 + 2] = m->tris[3 * 5 + 1];
            break;
        case 1: m->n_tris -= 1; break;
        case 2: { int32_t t = m->tris[3 * 7]; m->tris[3 * 7] = m->tris[3 * 7 + 1]; m->tris[3 * 7 + 1] = t; } break;
        case 3:
            for (size_t t = 0; t < m->n_tris; t++) { int32_t s = m->tris[3 * t]; m->tris[3 * t] = m->tris[3 * t + 1]; m->tris[3 * t + 1] = s; }
            break;
        case 4: { /* zero area with distinct nodes: put node c on the line through a and b */
            const int32_t *tv = m->tris + 3 * 11;
            for (int d = 0; d < 3; d++)
                m->nodes[3 * tv[2] + d] = 0.5 * (m->nodes[3 * tv[0] + d] + m->nodes[3 * tv[1] + d]);
        } break;
        }
        assert_int_equal(uk_bem_plan_create(m, bc, NULL, &plan), UK_ERR_INPUT);
        assert_null(plan);
        if (!strstr(uk_error_message(), expect[k])) fail_msg("case %d: message \"%s\" lacks \"%s\"", k, uk_error_message(), expect[k]);
        uk_mesh_destroy(&m);
    }
}

static void check_verify(const uk_mesh *m, const char *name, double tol)
{
    uk_verify_result r[UK_VERIFY_NCONDS * UK_VERIFY_NCASES];
    assert_int_equal(uk_verify_mesh(m, NULL, r), UK_OK);
    for (int k = 0; k < UK_VERIFY_NCONDS * UK_VERIFY_NCASES; k++) {
        print_message("%s %-9s %-6s nodes %zu max %.3e rms %.3e\n", name, uk_verify_condition_name(r[k].cond),
                      uk_verify_case_name(r[k].fcase), r[k].nodes, r[k].max_rel, r[k].rms_rel);
        assert_true(r[k].nodes > 0);
        if (!(r[k].max_rel <= tol)) fail_msg("%s %s %s: max error %.3e > %.3g", name, uk_verify_condition_name(r[k].cond), uk_verify_case_name(r[k].fcase), r[k].max_rel, tol);
    }
}

/* Short verify: box (0.1 m) and procedural cylinder (0.12 m): every case within
 * 5 % (the 2 % target is for the seed's 0.06 m; at twice the size the O(h^2)
 * errors may be four times larger, and the measured worst is 3.6 %). */
static void test_verify_short(void **state)
{
    (void)state;
    uk_mesh *m = NULL;
    assert_int_equal(uk_verify_box_mesh(1.0, 0.8, 0.6, 0.1, &m), UK_OK);
    check_verify(m, "box 0.1", 0.05);
    uk_mesh_destroy(&m);
    assert_int_equal(uk_verify_cylinder_mesh(0.5, 0.6, 0.12, &m), UK_OK);
    check_verify(m, "cylinder 0.12", 0.05);
    uk_mesh_destroy(&m);
}

/* The box, h = 0.1 -> 0.05.  Its faces are flat, so with the quadratic
 * correction of phi (docs/bem.md) the quadratic cases are reproduced exactly up
 * to quadrature: max error <= 1e-5 of the range at both sizes (measured <= 1e-6;
 * the order is meaningless there).  Point source, with the cubic edge rows and
 * the q correction of Neumann data: measured max orders 2.28 (Dirichlet), 3.48
 * (Neumann), 1.96 (mixed), RMS 2.43 / 4.25 / 2.35 (before them: 1.75, 1.92,
 * 1.67; RMS 2.1-2.2): asserted max >= 2.0, 3.0, 1.8 and RMS >= 2.0. */
static void test_order_box(void **state)
{
    (void)state;
    uk_verify_result r[2][UK_VERIFY_NCONDS * UK_VERIFY_NCASES];
    size_t nn[2];
    for (int k = 0; k < 2; k++) {
        uk_mesh *m = NULL;
        assert_int_equal(uk_verify_box_mesh(1.0, 0.8, 0.6, k ? 0.05 : 0.1, &m), UK_OK);
        nn[k] = m->n_nodes;
        assert_int_equal(uk_verify_mesh(m, NULL, r[k]), UK_OK);
        uk_mesh_destroy(&m);
    }
    for (int c = 0; c < UK_VERIFY_NCONDS; c++) {
        int cases[] = {UK_VERIFY_X2_Z2, UK_VERIFY_XY, UK_VERIFY_SOURCE};
        for (int i = 0; i < 3; i++) {
            int k = c * UK_VERIFY_NCASES + cases[i];
            double ord_rms = log(r[0][k].rms_rel / r[1][k].rms_rel) / (0.5 * log((double)nn[1] / nn[0]));
            double ord_max = log(r[0][k].max_rel / r[1][k].max_rel) / (0.5 * log((double)nn[1] / nn[0]));
            print_message("box %-9s %-6s max %.3e -> %.3e  order max %.2f rms %.2f\n", uk_verify_condition_name(c),
                          uk_verify_case_name(cases[i]), r[0][k].max_rel, r[1][k].max_rel, ord_max, ord_rms);
            if (cases[i] != UK_VERIFY_SOURCE) {
                assert_true(r[0][k].max_rel <= 1e-5 && r[1][k].max_rel <= 1e-5);
            } else {
                assert_true(ord_max >= (c == UK_VERIFY_NEUMANN ? 3.0 : c == UK_VERIFY_MIXED ? 1.8 : 2.0));
                assert_true(ord_rms >= 2.0);
            }
        }
    }
}

/* Curved fits (docs/bem.md, "Curved faces: fits exact for quadratics in space"):
 * on the procedural cylinder (0.12 m) the defaults (curved_fits = 3, curv_facet,
 * edge_cubic, q_correction = 2) against all four off.  Measured ratios (defaults /
 * off): linear cases 0.003-0.02 (now at the quadrature floor, asserted <= 1e-5),
 * Dirichlet x^2 - z^2 and xy 0.30 and 0.27 (0.074 and 0.064 with two-ring edge
 * rows; asserted <= 0.4), Neumann and mixed quadratic 0.03-0.12, point source
 * 0.76 / 0.37 / 0.72 (Dirichlet / Neumann / mixed on this coarse mesh of 26
 * facets around; asserted <= 0.85; 1.06-1.10 for Neumann and mixed before the q
 * correction). */
static void test_curved_fits(void **state)
{
    (void)state;
    uk_mesh *m = NULL;
    uk_verify_result r[2][UK_VERIFY_NCONDS * UK_VERIFY_NCASES];
    assert_int_equal(uk_verify_cylinder_mesh(0.5, 0.6, 0.12, &m), UK_OK);
    for (int k = 0; k < 2; k++) {
        uk_bem_research opt;
        uk_bem_research_default(&opt);
        if (k == 0) opt.curved_fits = opt.curv_facet = opt.edge_cubic = opt.q_correction = 0;
        assert_int_equal(uk_verify_mesh(m, &opt, r[k]), UK_OK);
    }
    uk_mesh_destroy(&m);
    for (int k = 0; k < UK_VERIFY_NCONDS * UK_VERIFY_NCASES; k++) {
        const double ratio = r[1][k].max_rel / r[0][k].max_rel;
        print_message("cylinder 0.12 %-9s %-6s max %.3e (fits off) -> %.3e (defaults), ratio %.3f\n",
                      uk_verify_condition_name(r[0][k].cond), uk_verify_case_name(r[0][k].fcase), r[0][k].max_rel,
                      r[1][k].max_rel, ratio);
        if (r[1][k].fcase == UK_VERIFY_X || r[1][k].fcase == UK_VERIFY_Z) assert_true(r[1][k].max_rel <= 1e-5);
        if (r[1][k].fcase == UK_VERIFY_SOURCE) assert_true(ratio <= 0.85);
        if (r[1][k].cond == UK_VERIFY_DIRICHLET && (r[1][k].fcase == UK_VERIFY_X2_Z2 || r[1][k].fcase == UK_VERIFY_XY))
            assert_true(ratio <= 0.4);
    }
}

/* The q correction's edge bubbles are part of the flux the BEM represents: on a
 * closed Neumann box with the exact q of the harmonic quartic X^4 - 6 X^2 Z^2 + Z^4
 * (X = x - 0.2, Z = z + 0.1; for cubic phi the linear q's errors cancel over a
 * closed surface), uk_bem_flux is far closer to the exact zero with them than
 * the linear q alone (measured: see the printed line; asserted 10 times). */
static void test_q_correction_flux(void **state)
{
    (void)state;
    uk_mesh *m = NULL;
    assert_int_equal(uk_verify_box_mesh(1.0, 0.8, 0.6, 0.1, &m), UK_OK);
    uk_bc bc[UK_TAG_COUNT] = {UK_BC_NEUMANN, UK_BC_NEUMANN, UK_BC_NEUMANN, UK_BC_NEUMANN};
    double rel[2];
    for (int level = 0; level < 2; level++) {
        uk_bem_research opt;
        uk_bem_research_default(&opt);
        opt.q_correction = level;
        uk_bem_nodes *nb = NULL;
        assert_int_equal(uk_bem_nodes_create(m, bc, &opt, &nb), UK_OK);
        double *q = malloc(nb->n * sizeof *q);
        for (size_t j = 0; j < nb->n; j++) {
            const double *x = nb->x + 3 * j, *n = nb->normal + 3 * j;
            const double X = x[0] - 0.2, Z = x[2] + 0.1;
            const double g[3] = {4 * X * X * X - 12 * X * Z * Z, 0.0, -12 * X * X * Z + 4 * Z * Z * Z};
            q[j] = dot3(g, n);
        }
        double flux, scale;
        assert_int_equal(uk_bem_flux(nb, m, q, -1, &flux, &scale), UK_OK);
        rel[level] = fabs(flux) / scale;
        free(q);
        uk_bem_nodes_destroy(&nb);
    }
    print_message("closed box, q of a harmonic quartic: |int q| / int |q| = %.2e (linear q), %.2e (q correction)\n",
                  rel[0], rel[1]);
    assert_true(rel[1] <= 0.1 * rel[0]);
    uk_mesh_destroy(&m);
}

/* The q correction's levels on the procedural cylinder (0.12 m): linear data
 * stay at the quadrature floor at every level (the curved-face terms of levels 2
 * and 3 are exact for linear phi on any faceted surface), and the Neumann point
 * source improves with each level that reaches more of the boundary (measured
 * max errors, levels 0-3: 1.49e-2, 9.55e-3, 5.23e-3, 5.23e-3; asserted: level 2
 * at most 0.6 of level 0). */
static void test_q_correction_levels(void **state)
{
    (void)state;
    uk_mesh *m = NULL;
    uk_verify_result r[4][UK_VERIFY_NCONDS * UK_VERIFY_NCASES];
    assert_int_equal(uk_verify_cylinder_mesh(0.5, 0.6, 0.12, &m), UK_OK);
    for (int level = 0; level < 4; level++) {
        uk_bem_research opt;
        uk_bem_research_default(&opt);
        opt.q_correction = level;
        assert_int_equal(uk_verify_mesh(m, &opt, r[level]), UK_OK);
    }
    uk_mesh_destroy(&m);
    for (int k = 0; k < UK_VERIFY_NCONDS * UK_VERIFY_NCASES; k++) {
        print_message("cylinder 0.12 %-9s %-6s q correction 0..3: %.3e %.3e %.3e %.3e\n",
                      uk_verify_condition_name(r[0][k].cond), uk_verify_case_name(r[0][k].fcase), r[0][k].max_rel,
                      r[1][k].max_rel, r[2][k].max_rel, r[3][k].max_rel);
        for (int level = 0; level < 4; level++)
            if (r[level][k].fcase == UK_VERIFY_X || r[level][k].fcase == UK_VERIFY_Z)
                assert_true(r[level][k].max_rel <= 1e-5);
    }
    const int ns = UK_VERIFY_NEUMANN * UK_VERIFY_NCASES + UK_VERIFY_SOURCE;
    assert_true(r[2][ns].max_rel <= 0.6 * r[0][ns].max_rel);
}

/* The gmsh mesh of a shipped scene at a size scale (the test is skipped when the
 * scene cannot be read, e.g. run from outside the repository). */
static uk_mesh *scene_mesh(const char *path, double scale)
{
    uk_scene *s = NULL;
    if (uk_scene_load(path, &s) != UK_OK) {
        print_message("skipped: %s\n", uk_error_message());
        skip();
    }
    uk_mesh *m = NULL;
    uk_mesher_report rep;
    assert_int_equal(uk_mesher_build(s, NULL, scale, &m, &rep), UK_OK);
    uk_scene_destroy(&s);
    return m;
}

/* The second-difference fits keep the curved terms only where they amplify
 * noise at most FIT_AMP_MAX times as much as the plain quadratic: on the
 * baffled tank's wall at half its scene size some nine-term fits were nearly
 * dependent (coefficients up to 1.8e3, a patch of 20-fold errors in the
 * Neumann source); asserted: every coefficient below 50 (measured 11). */
static void test_second_difference_guard(void **state)
{
    (void)state;
    uk_mesh *m = scene_mesh("scenes/baffled.yaml", 0.5);
    uk_bc bc[UK_TAG_COUNT] = {UK_BC_DIRICHLET, UK_BC_DIRICHLET, UK_BC_DIRICHLET, UK_BC_DIRICHLET};
    uk_bem_nodes *nb = NULL;
    assert_int_equal(uk_bem_nodes_create(m, bc, NULL, &nb), UK_OK);
    uk_bem_nodes_diag dg;
    uk_bem_nodes_diagnose(nb, &dg);
    double cmax = 0.0;
    for (size_t k = 0; k < dg.n_quad_coef; k++) cmax = fmax(cmax, fabs(dg.quad_coef[k]));
    print_message("baffled tank, scale 0.5 (%zu nodes): largest second-difference coefficient %.1f\n", m->n_nodes,
                  cmax);
    assert_true(cmax <= 50.0);
    uk_bem_nodes_destroy(&nb);
    uk_mesh_destroy(&m);
}

/* The gmsh cylinder of the seed scene at size 0.12 m (scale 2): within 5 % (as above). */
static void test_verify_gmsh_cylinder(void **state)
{
    (void)state;
    uk_mesh *m = scene_mesh("scenes/seed-validation.yaml", 2.0);
    check_verify(m, "gmsh cylinder 0.12", 0.05);
    uk_mesh_destroy(&m);
}

/* Max error of one condition over all cases. */
static double worst(const uk_verify_result *r, int cond)
{
    double w = 0.0;
    for (int c = 0; c < UK_VERIFY_NCASES; c++) w = fmax(w, r[cond * UK_VERIFY_NCASES + c].max_rel);
    return w;
}

/* Short verify of a shipped scene meshed by gmsh at twice its size. */
static void verify_scene_coarse(const char *path, double tol_neumann, double tol_all)
{
    uk_mesh *m = scene_mesh(path, 2.0);
    uk_verify_result r[UK_VERIFY_NCONDS * UK_VERIFY_NCASES];
    assert_int_equal(uk_verify_mesh(m, NULL, r), UK_OK);
    for (int k = 0; k < UK_VERIFY_NCONDS * UK_VERIFY_NCASES; k++)
        print_message("%s x2 %-9s %-6s nodes %zu max %.3e rms %.3e%s\n", path, uk_verify_condition_name(r[k].cond),
                      uk_verify_case_name(r[k].fcase), r[k].nodes, r[k].max_rel, r[k].rms_rel,
                      r[k].shared_assembly ? " (shared G, H)" : "");
    assert_true(r[0].shared_assembly);
    if (!(worst(r, UK_VERIFY_NEUMANN) <= tol_neumann)) fail_msg("%s: Neumann max error %.3e > %.3g", path, worst(r, UK_VERIFY_NEUMANN), tol_neumann);
    for (int c = 0; c < UK_VERIFY_NCONDS; c++)
        if (!(worst(r, c) <= tol_all)) fail_msg("%s: %s max error %.3e > %.3g", path, uk_verify_condition_name(c), worst(r, c), tol_all);
    uk_mesh_destroy(&m);
}

/* Box tank and the two .geo shapes at twice their scene size (0.1 and 0.12 m),
 * G and H shared by the conditions whose nodes match (Dirichlet at least).  Neumann cases within 2 %; every case
 * within 5 %: the 2 % target is for the scene size, and at twice the size the
 * measured worst cases are 2.3 % (box, Dirichlet source), 2.3 % (cone, Dirichlet
 * source) and 2.0 % (baffle, Dirichlet source); docs/bem.md, "Verification". */
static void test_verify_box_scene(void **state)
{
    (void)state;
    verify_scene_coarse("scenes/box-tank.yaml", 0.02, 0.05);
}

static void test_verify_conical(void **state)
{
    (void)state;
    verify_scene_coarse("scenes/conical-bottom.yaml", 0.02, 0.05);
}

static void test_verify_baffled(void **state)
{
    (void)state;
    verify_scene_coarse("scenes/baffled.yaml", 0.02, 0.05);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_singular_vertex),
        cmocka_unit_test(test_near_singular),
        cmocka_unit_test(test_alpha_box),
        cmocka_unit_test(test_alpha_cylinder),
        cmocka_unit_test(test_multiple_nodes),
        cmocka_unit_test(test_flat_junction),
        cmocka_unit_test(test_pure_neumann),
        cmocka_unit_test(test_direct_solve),
        cmocka_unit_test(test_bad_meshes),
        cmocka_unit_test(test_verify_short),
        cmocka_unit_test(test_order_box),
        cmocka_unit_test(test_curved_fits),
        cmocka_unit_test(test_q_correction_flux),
        cmocka_unit_test(test_q_correction_levels),
        cmocka_unit_test(test_second_difference_guard),
        cmocka_unit_test(test_verify_gmsh_cylinder),
        cmocka_unit_test(test_verify_box_scene),
        cmocka_unit_test(test_verify_conical),
        cmocka_unit_test(test_verify_baffled),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
