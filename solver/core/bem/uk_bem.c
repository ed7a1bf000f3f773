/* BEM core: node set with multiple nodes, influence coefficients, assembly, plan.
 * Formulas and accuracy figures: docs/bem.md. */
#include "uk_bem.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mman.h>
#include <omp.h>

#include "uk_dense.h"
#include "uk_error.h"
#include "uk_quad.h"
#include "uk_vec.h"

#define BEM_PI 3.14159265358979323846

/* Distance/size thresholds of the regular rules (docs/bem.md, "Quadrature"),
 * chosen for a per-entry error <= 1e-5 of the element's largest entry
 * (measured by `uk-bench-bem --quad`): the far rule (default degree 4, 6 points)
 * from d/h = 2.5, 16 points from 1.5, subdivision below.  A far rule of degree
 * < 4 (option quad_far_degree) is used from d/h = 8 only, with 6 points between. */
#define RATIO_FAR_LOW 8   /* far rule of degree < 4 */
#define RATIO_MID 2.5
#define RATIO_NEAR 1.5
static double ratio_far_of(int far_degree) { return far_degree >= 4 ? RATIO_MID : RATIO_FAR_LOW; }
#define MAX_LEVEL 24    /* subdivision depth limit (h / 2^24: points 1e-7 h off an element) */
#define ROW_BLOCK 32    /* collocation rows per assembly task */

/* Squared distance from p to triangle abc (Ericson, Real-Time Collision Detection, 5.1.5). */
static double tri_dist2(const double *p, const double *a, const double *b, const double *c)
{
    double ab[3], ac[3], ap[3], bp[3], cp[3], q[3];
    uk_vec_sub(b, a, ab); uk_vec_sub(c, a, ac); uk_vec_sub(p, a, ap);
    double d1 = uk_vec_dot(ab, ap), d2 = uk_vec_dot(ac, ap);
    if (d1 <= 0 && d2 <= 0) return uk_vec_dot(ap, ap);
    uk_vec_sub(p, b, bp);
    double d3 = uk_vec_dot(ab, bp), d4 = uk_vec_dot(ac, bp);
    if (d3 >= 0 && d4 <= d3) return uk_vec_dot(bp, bp);
    double vc = d1 * d4 - d3 * d2;
    if (vc <= 0 && d1 >= 0 && d3 <= 0) {
        double v = d1 / (d1 - d3);
        for (int k = 0; k < 3; k++) q[k] = ap[k] - v * ab[k];
        return uk_vec_dot(q, q);
    }
    uk_vec_sub(p, c, cp);
    double d5 = uk_vec_dot(ab, cp), d6 = uk_vec_dot(ac, cp);
    if (d6 >= 0 && d5 <= d6) return uk_vec_dot(cp, cp);
    double vb = d5 * d2 - d1 * d6;
    if (vb <= 0 && d2 >= 0 && d6 <= 0) {
        double w = d2 / (d2 - d6);
        for (int k = 0; k < 3; k++) q[k] = ap[k] - w * ac[k];
        return uk_vec_dot(q, q);
    }
    double va = d3 * d6 - d5 * d4;
    if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) {
        double w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
        for (int k = 0; k < 3; k++) q[k] = bp[k] - w * (c[k] - b[k]);
        return uk_vec_dot(q, q);
    }
    double den = 1.0 / (va + vb + vc);
    double v = vb * den, w = vc * den;
    for (int k = 0; k < 3; k++) q[k] = ap[k] - v * ab[k] - w * ac[k];
    return uk_vec_dot(q, q);
}

void uk_bem_options_default(uk_bem_options *opt)
{
    opt->corner_angle_deg = 25.0;
    opt->fixed_node = -1;
    opt->quad_far_degree = 4;
    opt->linear_flux = 0;
    opt->q_correction = 2;
    opt->contact_rows = 0;
    opt->curved_fits = 3;
    opt->curv_facet = 1;
    opt->edge_cubic = 1;
}

int uk_bem_options_env(uk_bem_options *opt)
{
    const char *text = getenv("UK_BEM_Q_CORRECTION");
    if (!text || !text[0]) return UK_OK;
    char *end = NULL;
    long v = strtol(text, &end, 10);
    UK_CHECK(*end == '\0' && v >= 0 && v <= 3, UK_ERR_INPUT,
             "environment variable UK_BEM_Q_CORRECTION: expected 0, 1, 2 or 3, got \"%s\"", text);
    opt->q_correction = (int)v;
    return UK_OK;
}

/* ------------------------------------------------------- element integrals */

/* Analytic G for p at vertex v0 of the flat triangle (v0, v1, v2) of area A.
 * Duffy map x = v0 + u e1 + u v e2 (e1 = v1 - v0, e2 = v2 - v1) turns
 * int N_k / r dA into A * {I0, I0 - I1, I1} with I0 = int_0^1 dv / rho(v),
 * I1 = int_0^1 v dv / rho(v), rho(v) = |e1 + v e2| (docs/bem.md). */
/* The Duffy-map integrals shared by g_vertex and gb_vertex: rho(v)^2 = a + b v + c v^2,
 * r1 = rho(1), I0 and I1 as above. */
static void vertex_integrals(const double *v0, const double *v1, const double *v2, double A, double *a,
                             double *b, double *c, double *r1, double *I0, double *I1)
{
    double e1[3], e2[3], w[3];
    uk_vec_sub(v1, v0, e1); uk_vec_sub(v2, v1, e2); uk_vec_sub(v2, v0, w);
    *a = uk_vec_dot(e1, e1);
    *b = 2.0 * uk_vec_dot(e1, e2);
    *c = uk_vec_dot(e2, e2);
    double sc = sqrt(*c), r0 = sqrt(*a);
    *r1 = uk_vec_norm(w);
    /* I0 = [ln(2 sc rho + 2 c v + b)/sc]_0^1; the lower end is rewritten as
     * 16 A^2 / (2 sc r0 - b) to avoid cancellation at a small angle at v1. */
    double num = 2.0 * sc * *r1 + 2.0 * *c + *b;
    double den_alt = 2.0 * sc * r0 - *b;
    *I0 = (log(num) + log(den_alt) - log(16.0 * A * A)) / sc;
    *I1 = (*r1 - r0) / *c - 0.5 * *b / *c * *I0;
}

static void g_vertex(const double *v0, const double *v1, const double *v2, double A, double g[3])
{
    double a, b, c, r1, I0, I1;
    vertex_integrals(v0, v1, v2, A, &a, &b, &c, &r1, &I0, &I1);
    g[0] = A * I0;
    g[1] = A * (I0 - I1);
    g[2] = A * I1;
}

/* Edge-bubble moments of G for p at vertex v0: with N_0 = 1 - u, N_1 = u (1 - v),
 * N_2 = u v in the Duffy map, gb = {int N_0 N_1 / r, int N_1 N_2 / r, int N_2 N_0 / r}
 * = A {(I0 - I1) / 3, 2 (I1 - I2) / 3, I1 / 3}, I2 = int_0^1 v^2 dv / rho(v)
 * = (2 rho(1) - 2 a I0 - 3 b I1) / (4 c) (docs/bem.md). */
static void gb_vertex(const double *v0, const double *v1, const double *v2, double A, double gb[3])
{
    double a, b, c, r1, I0, I1;
    vertex_integrals(v0, v1, v2, A, &a, &b, &c, &r1, &I0, &I1);
    double I2 = (2.0 * r1 - 2.0 * a * I0 - 3.0 * b * I1) / (4.0 * c);
    gb[0] = A * (I0 - I1) / 3.0;
    gb[1] = 2.0 * A * (I1 - I2) / 3.0;
    gb[2] = A * I1 / 3.0;
}

/* Regular rule on a sub-triangle given by parent barycentrics lsub[3][3]
 * (vertex i of the sub-triangle = sum_k lsub[i][k] * parent vertex k). */
static void integrate_rule(const double *p, const double *const V[3], const double *n, double As,
                           const double lsub[3][3], const uk_quad_rule *rule, double g[3],
                           double h[3], double *hb)
{
    for (int q = 0; q < rule->n; q++) {
        const double *m = rule->l[q];
        double L[3], y[3], R[3];
        for (int k = 0; k < 3; k++) L[k] = m[0] * lsub[0][k] + m[1] * lsub[1][k] + m[2] * lsub[2][k];
        for (int d = 0; d < 3; d++) y[d] = L[0] * V[0][d] + L[1] * V[1][d] + L[2] * V[2][d];
        uk_vec_sub(y, p, R);
        double ir = 1.0 / uk_vec_norm(R);
        double wg = rule->w[q] * As * ir;
        double wh = -wg * uk_vec_dot(R, n) * ir * ir;
        for (int k = 0; k < 3; k++) { g[k] += L[k] * wg; h[k] += L[k] * wh; }
        if (hb) {
            const double b01 = L[0] * L[1], b12 = L[1] * L[2], b20 = L[2] * L[0];
            hb[0] += b01 * wh; hb[1] += b12 * wh; hb[2] += b20 * wh;
            hb[3] += b01 * wg; hb[4] += b12 * wg; hb[5] += b20 * wg;
        }
    }
}

static void tri_geometry(const double *a, const double *b, const double *c, double n[3],
                         double *area, double *hmax)
{
    double e1[3], e2[3], e3[3];
    uk_vec_sub(b, a, e1); uk_vec_sub(c, a, e2); uk_vec_sub(c, b, e3);
    uk_vec_cross(e1, e2, n);
    double nn = uk_vec_norm(n);
    *area = 0.5 * nn;
    for (int k = 0; k < 3; k++) n[k] /= nn;
    double l1 = uk_vec_dot(e1, e1), l2 = uk_vec_dot(e2, e2), l3 = uk_vec_dot(e3, e3);
    double m = l1 > l2 ? l1 : l2;
    *hmax = sqrt(m > l3 ? m : l3);
}

/* Adaptive regular/near-singular integration for p off the triangle.  hb (may
 * be NULL, else [6]) receives the edge-bubble moments int N_k N_k+1 d(1/r)/dn dA
 * (hb[0..2]) and int N_k N_k+1 / r dA (hb[3..5]) for the edges (0,1), (1,2), (2,0).  Returns distance / longest edge of the whole triangle. */
static double element_regular(const double *p, const double *a, const double *b, const double *c,
                              const double *n, double A, double hmax, int far_degree, double g[3],
                              double h[3], double *hb)
{
    double ratio0 = -1.0;
    uk_quad_rule rfar, r4, r8;
    uk_quad_triangle(far_degree, &rfar);
    uk_quad_triangle(4, &r4);
    uk_quad_triangle(8, &r8);
    const double *V[3] = {a, b, c};
    struct { double l[3][3]; int level; } stack[4 * MAX_LEVEL + 8];
    int top = 0;
    memset(&stack[0], 0, sizeof stack[0]);
    stack[0].l[0][0] = stack[0].l[1][1] = stack[0].l[2][2] = 1.0;
    top = 1;
    for (int k = 0; k < 3; k++) g[k] = h[k] = 0.0;
    if (hb) hb[0] = hb[1] = hb[2] = hb[3] = hb[4] = hb[5] = 0.0;
    while (top > 0) {
        top--;
        double l[3][3];
        memcpy(l, stack[top].l, sizeof l);
        int level = stack[top].level;
        double y[3][3];
        for (int i = 0; i < 3; i++)
            for (int d = 0; d < 3; d++) y[i][d] = l[i][0] * a[d] + l[i][1] * b[d] + l[i][2] * c[d];
        double hs = ldexp(hmax, -level), As = ldexp(A, -2 * level);
        double ratio = sqrt(tri_dist2(p, y[0], y[1], y[2])) / hs;
        if (level == 0) ratio0 = ratio;
        const uk_quad_rule *rule = NULL;
        if (ratio >= ratio_far_of(far_degree)) rule = &rfar;
        else if (ratio >= RATIO_MID) rule = &r4;
        else if (ratio >= RATIO_NEAR || level >= MAX_LEVEL) rule = &r8;
        if (rule) {
            integrate_rule(p, V, n, As, (const double(*)[3])l, rule, g, h, hb);
            continue;
        }
        /* split into four at the edge midpoints */
        double m01[3], m12[3], m20[3];
        for (int k = 0; k < 3; k++) {
            m01[k] = 0.5 * (l[0][k] + l[1][k]);
            m12[k] = 0.5 * (l[1][k] + l[2][k]);
            m20[k] = 0.5 * (l[2][k] + l[0][k]);
        }
        const double *kids[4][3] = {{l[0], m01, m20}, {m01, l[1], m12}, {m20, m12, l[2]}, {m12, m20, m01}};
        for (int s = 0; s < 4; s++) {
            for (int i = 0; i < 3; i++) memcpy(stack[top].l[i], kids[s][i], 3 * sizeof(double));
            stack[top].level = level + 1;
            top++;
        }
    }
    return ratio0;
}

void uk_bem_element(const double p[3], const double a[3], const double b[3], const double c[3],
                    int vertex, int far_degree, double g[3], double h[3])
{
    double n[3], A, hmax;
    tri_geometry(a, b, c, n, &A, &hmax);
    if (vertex >= 0 && vertex <= 2) {
        const double *V[3] = {a, b, c};
        double gg[3];
        g_vertex(V[vertex], V[(vertex + 1) % 3], V[(vertex + 2) % 3], A, gg);
        for (int k = 0; k < 3; k++) {
            g[(vertex + k) % 3] = gg[k];
            h[k] = 0.0; /* p lies in the element's plane: (x - p).n = 0 */
        }
        return;
    }
    element_regular(p, a, b, c, n, A, hmax, far_degree, g, h, NULL);
}

void uk_bem_element_inside(const double p[3], const double a[3], const double b[3],
                           const double c[3], const double bary[3], double g[3], double h[3])
{
    const double *V[3] = {a, b, c};
    for (int k = 0; k < 3; k++) g[k] = h[k] = 0.0;
    double n[3], A, hmax;
    tri_geometry(a, b, c, n, &A, &hmax);
    for (int s = 0; s < 3; s++) {
        int i1 = s, i2 = (s + 1) % 3;
        double ns[3], As, hs, gs[3];
        tri_geometry(p, V[i1], V[i2], ns, &As, &hs);
        if (!(As > 1e-14 * A)) continue; /* p on this edge: no area */
        g_vertex(p, V[i1], V[i2], As, gs);
        /* parent shape functions on the sub-triangle: N_k = bary_k M0 + [k==i1] M1 + [k==i2] M2 */
        for (int k = 0; k < 3; k++) g[k] += bary[k] * gs[0];
        g[i1] += gs[1];
        g[i2] += gs[2];
    }
}

/* ------------------------------------------------------------- mesh check */

typedef struct { int32_t lo, hi, tri; int8_t fwd; } edge_rec;

static int edge_cmp(const void *x, const void *y)
{
    const edge_rec *a = x, *b = y;
    if (a->lo != b->lo) return a->lo < b->lo ? -1 : 1;
    if (a->hi != b->hi) return a->hi < b->hi ? -1 : 1;
    return (a->tri > b->tri) - (a->tri < b->tri);
}

static int check_mesh(const uk_mesh *mesh)
{
    int status = UK_OK;
    edge_rec *e = NULL;
    UK_CHECK(mesh != NULL, UK_ERR_INPUT, "BEM: mesh is NULL");
    UK_CHECK(mesh->n_nodes >= 4 && mesh->n_tris >= 4 && mesh->nodes && mesh->tris, UK_ERR_INPUT,
             "BEM mesh: %zu nodes and %zu triangles cannot enclose a volume (need >= 4 of each)",
             mesh->n_nodes, mesh->n_tris);
    const size_t nt = mesh->n_tris;
    double vol = 0.0;
    for (size_t t = 0; t < nt; t++) {
        const int32_t *tv = mesh->tris + 3 * t;
        for (int k = 0; k < 3; k++)
            UK_CHECK(tv[k] >= 0 && (size_t)tv[k] < mesh->n_nodes, UK_ERR_INPUT,
                     "BEM mesh: triangle %zu refers to node %d, expected 0..%zu", t, (int)tv[k],
                     mesh->n_nodes - 1);
        UK_CHECK(tv[0] != tv[1] && tv[1] != tv[2] && tv[0] != tv[2], UK_ERR_INPUT,
                 "BEM mesh: triangle %zu repeats a node (%d, %d, %d): degenerate", t, (int)tv[0],
                 (int)tv[1], (int)tv[2]);
        if (mesh->tags)
            UK_CHECK(mesh->tags[t] >= 0 && mesh->tags[t] < UK_TAG_COUNT, UK_ERR_INPUT,
                     "BEM mesh: triangle %zu has tag %d, expected 0..%d", t, (int)mesh->tags[t],
                     UK_TAG_COUNT - 1);
        const double *a = mesh->nodes + 3 * tv[0], *b = mesh->nodes + 3 * tv[1],
                     *c = mesh->nodes + 3 * tv[2];
        double n[3], A, hmax;
        tri_geometry(a, b, c, n, &A, &hmax);
        UK_CHECK(isfinite(A) && A > 1e-10 * hmax * hmax, UK_ERR_INPUT,
                 "BEM mesh: triangle %zu (nodes %d, %d, %d) is degenerate: area %.3g m^2 for "
                 "longest edge %.3g m", t, (int)tv[0], (int)tv[1], (int)tv[2], A, hmax);
        double bc[3];
        uk_vec_cross(b, c, bc);
        vol += uk_vec_dot(a, bc) / 6.0;
    }
    UK_CHECK_GOTO(e = malloc(3 * nt * sizeof *e), UK_ERR_NOMEM, "BEM mesh check: out of memory");
    for (size_t t = 0; t < nt; t++) {
        for (int k = 0; k < 3; k++) {
            int32_t u = mesh->tris[3 * t + k], v = mesh->tris[3 * t + (k + 1) % 3];
            edge_rec *r = e + 3 * t + k;
            r->lo = u < v ? u : v;
            r->hi = u < v ? v : u;
            r->tri = (int32_t)t;
            r->fwd = u < v;
        }
    }
    qsort(e, 3 * nt, sizeof *e, edge_cmp);
    for (size_t i = 0; i < 3 * nt;) {
        size_t j = i;
        while (j < 3 * nt && e[j].lo == e[i].lo && e[j].hi == e[i].hi) j++;
        UK_CHECK_GOTO(j - i != 1, UK_ERR_INPUT,
                      "BEM mesh: the surface is open: edge (%d, %d) belongs to triangle %d only "
                      "(a closed boundary needs 2)", (int)e[i].lo, (int)e[i].hi, (int)e[i].tri);
        UK_CHECK_GOTO(j - i == 2, UK_ERR_INPUT,
                      "BEM mesh: edge (%d, %d) belongs to %zu triangles (non-manifold; expected 2)",
                      (int)e[i].lo, (int)e[i].hi, j - i);
        UK_CHECK_GOTO(e[i].fwd != e[i + 1].fwd, UK_ERR_INPUT,
                      "BEM mesh: inconsistent orientation: triangles %d and %d run through edge "
                      "(%d, %d) in the same direction", (int)e[i].tri, (int)e[i + 1].tri,
                      (int)e[i].lo, (int)e[i].hi);
        i = j;
    }
    UK_CHECK_GOTO(vol > 0.0, UK_ERR_INPUT,
                  "BEM mesh: the triangles enclose a volume of %.6g m^3: they must be oriented "
                  "with (b-a)x(c-a) pointing out of the liquid", vol);
cleanup:
    free(e);
    return status;
}

/* ---------------------------------------------------------------- BEM nodes */

void uk_bem_nodes_destroy(uk_bem_nodes **nodes)
{
    if (!nodes || !*nodes) return;
    uk_bem_nodes *b = *nodes;
    free(b->x); free(b->normal); free(b->weight); free(b->mesh_node); free(b->tag);
    free(b->dirichlet); free(b->first_copy); free(b->n_copies); free(b->tri_nodes);
    free(b->coll_x); free(b->rel_a); free(b->rel_b); free(b->rel_cq); free(b->rel_start);
    free(b->rel_node); free(b->rel_coef);
    free(b->quad_start); free(b->quad_node); free(b->quad_coef);
    free(b->grad_start); free(b->grad_node); free(b->grad_coef); free(b->quad_curv);
    free(b->grad_slope); free(b->rel_cqa); free(b->quad_copy); free(b->quad_qmap); free(b->quad_q);
    free(b->fit_off); free(b->fit_curved); free(b->rel_k2);
    free(b->cont_a); free(b->cont_b); free(b->cont_cq);
    free(b);
    *nodes = NULL;
}

static int find_root(int *parent, int i)
{
    while (parent[i] != i) { parent[i] = parent[parent[i]]; i = parent[i]; }
    return i;
}

/* Solve the k x k system m y = rhs (Gaussian elimination, partial pivoting);
 * 0 when a pivot is below tol times the largest diagonal entry. */
static int small_solve(int k, double *m, double *rhs, double tol)
{
    double big = 0.0;
    for (int i = 0; i < k; i++) big = fmax(big, fabs(m[i * k + i]));
    for (int c = 0; c < k; c++) {
        int p = c;
        for (int i = c + 1; i < k; i++)
            if (fabs(m[i * k + c]) > fabs(m[p * k + c])) p = i;
        if (!(fabs(m[p * k + c]) > tol * big)) return 0;
        if (p != c) {
            for (int j = 0; j < k; j++) { double t = m[c * k + j]; m[c * k + j] = m[p * k + j]; m[p * k + j] = t; }
            double t = rhs[c]; rhs[c] = rhs[p]; rhs[p] = t;
        }
        for (int i = c + 1; i < k; i++) {
            double f = m[i * k + c] / m[c * k + c];
            for (int j = c; j < k; j++) m[i * k + j] -= f * m[c * k + j];
            rhs[i] -= f * rhs[c];
        }
    }
    for (int c = k - 1; c >= 0; c--) {
        for (int j = c + 1; j < k; j++) rhs[c] -= m[c * k + j] * rhs[j];
        rhs[c] /= m[c * k + c];
    }
    return 1;
}

/* An orthonormal frame (s, t) of the plane normal to the unit vector n. */
static void tangent_frame(const double n[3], double s[3], double t[3])
{
    double ref[3] = {1, 0, 0};
    if (fabs(n[0]) > 0.8) { ref[0] = 0; ref[1] = 1; }
    uk_vec_cross(n, ref, s);
    const double ls = uk_vec_norm(s);
    for (int d = 0; d < 3; d++) s[d] /= ls;
    uk_vec_cross(n, s, t);
}

/* Least-squares weight of a stencil node at (u, v) (scaled by the stencil
 * radius): favours the first ring, which shrinks the O(h^2) error constant of
 * the fitted gradient (docs/bem.md, "Edges between Dirichlet faces"). */
static double fit_weight(double u, double v) { return 1.0 / (1.0 + 16.0 * (u * u + v * v)); }

/* Basis of the gradient fits at (u, v) in the tangent plane, w the scaled
 * offset from it: mode 0 linear (3), 1 quadratic (6), 2 quadratic + u w, v w
 * (8), 3 cubic (10), 4 cubic + u w, v w (12).  Returns the count. */
static int fit_basis(int mode, double u, double v, double w, double *bf)
{
    bf[0] = 1; bf[1] = u; bf[2] = v;
    if (mode == 0) return 3;
    bf[3] = u * u; bf[4] = u * v; bf[5] = v * v;
    if (mode == 1) return 6;
    if (mode == 2) { bf[6] = u * w; bf[7] = v * w; return 8; }
    bf[6] = u * u * u; bf[7] = u * u * v; bf[8] = u * v * v; bf[9] = v * v * v;
    if (mode == 3) return 10;
    bf[10] = u * w; bf[11] = v * w;
    return 12;
}

/* Surface gradient at mesh node m of the face with unit normal nf, from a
 * weighted least-squares quadratic (linear when the quadratic is singular) in
 * the tangent plane through the stencil nodes: for each of the ndir
 * directions dirs[3 d ..], coef[stride i + d] = factor * (d grad / d phi_i) . dir_d.
 * *curved (in/out): on a curved face (stencil offsets w from the tangent plane
 * above 1e-5 of the stencil radius) the model also has the terms u w and v w, so
 * that the fit is exact for any quadratic phi in space restricted to the
 * surface (docs/bem.md, "Curved fits").  *curved < 0: decide (set to 1 when
 * those terms were used, else 0); 0: never; 1: when the fit allows.  cubic: try
 * a cubic model first (needs at least 16 stencil nodes; edge rows with three
 * rings).  Returns 0 when even the linear fit is singular. */
/* One gradient fit of the given basis mode in the tangent frame (s, t, nf) at xm
 * (stencil radius hs, offsets scaled by wmax): 0 when singular; else 1, the
 * weights of the s and t derivatives per node in ds[i], dt[i] (times hs), and
 * *amp = sum_i |ds_i| + |dt_i|, the factor by which the fit amplifies noise in
 * the data (the same for any mesh scale). */
static int fit_gradient_mode(const uk_mesh *mesh, const double *xm, const double *s, const double *t,
                             const double *nf, double hs, double wmax, const int32_t *nodes, int k, int mode,
                             double *ds, double *dt, double *amp)
{
    double N[144] = {0}, y1[12] = {0}, y2[12] = {0}, bf[12];
    const int nb = fit_basis(mode, 0, 0, 0, bf);
    if (k < nb + 1 && nb >= 6) return 0;
    for (int i = 0; i < k; i++) {
        double r[3];
        uk_vec_sub(mesh->nodes + 3 * (size_t)nodes[i], xm, r);
        double u = uk_vec_dot(r, s) / hs, v = uk_vec_dot(r, t) / hs;
        fit_basis(mode, u, v, uk_vec_dot(r, nf) / (hs * wmax), bf);
        double wt = fit_weight(u, v);
        for (int a = 0; a < nb; a++)
            for (int c = 0; c < nb; c++) N[a * nb + c] += wt * bf[a] * bf[c];
    }
    double N2[144];
    memcpy(N2, N, sizeof N);
    y1[1] = 1.0;
    y2[2] = 1.0;
    if (!small_solve(nb, N, y1, 1e-10) || !small_solve(nb, N2, y2, 1e-10)) return 0;
    *amp = 0.0;
    for (int i = 0; i < k; i++) {
        double r[3];
        uk_vec_sub(mesh->nodes + 3 * (size_t)nodes[i], xm, r);
        double u = uk_vec_dot(r, s) / hs, v = uk_vec_dot(r, t) / hs;
        fit_basis(mode, u, v, uk_vec_dot(r, nf) / (hs * wmax), bf);
        double a1 = 0, a2 = 0;
        for (int a = 0; a < nb; a++) { a1 += y1[a] * bf[a]; a2 += y2[a] * bf[a]; }
        double wt = fit_weight(u, v);
        ds[i] = wt * a1;
        dt[i] = wt * a2;
        *amp += fabs(ds[i]) + fabs(dt[i]);
    }
    return 1;
}

/* Noise amplification a richer fit (curved terms, cubic) may have against the
 * quadratic one; above it the quadratic fit is kept (a face one or two elements
 * wide, e.g. the 2 cm baffle rim, leaves the richer fit nearly singular).  The
 * verify results on the cone and baffled scenes are the same for any bound from
 * 5 to 20 (docs/bem.md, "Curved faces"); with 2 some good cubic fits are lost. */
#define FIT_AMP_MAX 10.0

/* Surface gradient at mesh node m of the face with unit normal nf, from a
 * weighted least-squares quadratic (linear when the quadratic is singular) in
 * the tangent plane through the stencil nodes: for each of the ndir
 * directions dirs[3 d ..], coef[stride i + d] = factor * (d grad / d phi_i) . dir_d.
 * *curved (in/out): on a curved face (stencil offsets w from the tangent plane
 * above 1e-5 of the stencil radius) the model also has the terms u w and v w, so
 * that the fit is exact for any quadratic phi in space restricted to the
 * surface (docs/bem.md, "Curved faces").  *curved < 0: decide (set to 1 when
 * those terms were used, else 0); 0: never; 1: when the fit allows.  k2 > 0:
 * the stencil has three rings, the first two being nodes[0 .. k2 - 1]; a cubic
 * model through all k nodes is tried (at least 16), the quadratic ones use the
 * two rings only.  A richer model is used only when it amplifies noise at most
 * FIT_AMP_MAX times as much as the quadratic.  Returns 0 when even the linear
 * fit is singular. */
static int fit_gradient_dirs(const uk_mesh *mesh, int32_t m, const double *nf, const int32_t *nodes,
                             int k, const double *dirs, int ndir, int stride, double factor,
                             double *coef, int *curved, int k2, int *mode_out)
{
    double s[3], t[3];
    tangent_frame(nf, s, t);
    const double *xm = mesh->nodes + 3 * (size_t)m;
    const int allow_cubic = k2 > 0;
    if (k2 < 0) k2 = -k2;
    const int kq = k2 > 0 && k2 < k ? k2 : k; /* the quadratic fits: two rings */
    /* stencil radius and largest offset from the plane, of the two rings (hs,
     * wmax) and of all k nodes (hc, wc): the quadratic fits see exactly what
     * they see without the third ring, weights included */
    double hs = 0.0, wmax = 0.0, hc = 0.0, wc = 0.0;
    for (int i = 0; i < k; i++) {
        double r[3];
        uk_vec_sub(mesh->nodes + 3 * (size_t)nodes[i], xm, r);
        if (i < kq) {
            hs = fmax(hs, uk_vec_norm(r));
            wmax = fmax(wmax, fabs(uk_vec_dot(r, nf)));
        }
        hc = fmax(hc, uk_vec_norm(r));
        wc = fmax(wc, fabs(uk_vec_dot(r, nf)));
    }
    if (!(hs > 0 && k >= 3)) return 0;
    wmax /= hs;
    wc /= hc;
    const int want_curved = curved && *curved != 0 && wmax > 1e-5;
    /* workspaces on the stack for the usual stencils (no allocation when moved
     * meshes are updated in a time loop) */
    enum { FIT_STACK = 128 };
    double ds_stack[2 * FIT_STACK], ds2_stack[2 * FIT_STACK];
    double *ds = k <= FIT_STACK ? ds_stack : malloc(2 * (size_t)k * sizeof *ds);
    if (!ds) return 0;
    memset(ds, 0, 2 * (size_t)k * sizeof *ds);
    double *dt = ds + k;
    /* the base: quadratic, else linear */
    double amp0 = 0.0;
    int mode = 1;
    if (!fit_gradient_mode(mesh, xm, s, t, nf, hs, wmax, nodes, kq, 1, ds, dt, &amp0)) {
        mode = 0;
        if (!fit_gradient_mode(mesh, xm, s, t, nf, hs, wmax, nodes, kq, 0, ds, dt, &amp0)) {
            if (ds != ds_stack) free(ds);
            if (curved && *curved < 0) *curved = 0;
            return 0;
        }
    }
    if (mode == 1) {
        int cand[2], nc = 0;
        if (allow_cubic && k >= 16) cand[nc++] = want_curved ? 4 : 3;
        if (want_curved) cand[nc++] = 2;
        for (int ic = 0; ic < nc; ic++) {
            double amp = 0.0;
            double *ds2 = k <= FIT_STACK ? ds2_stack : malloc(2 * (size_t)k * sizeof *ds2);
            if (!ds2) break;
            memset(ds2, 0, 2 * (size_t)k * sizeof *ds2);
            const int cubic = cand[ic] >= 3;
            if (fit_gradient_mode(mesh, xm, s, t, nf, cubic ? hc : hs, cubic ? wc : wmax, nodes, cubic ? k : kq,
                                  cand[ic], ds2, ds2 + k, &amp) &&
                amp * (cubic ? hs / hc : 1.0) <= FIT_AMP_MAX * amp0) {
                /* the weights per unit length (ds, dt are scaled by the fit's radius) */
                for (int i = 0; i < 2 * k; i++) ds[i] = ds2[i] * (cubic ? hs / hc : 1.0);
                mode = cand[ic];
                if (ds2 != ds2_stack) free(ds2);
                break;
            }
            if (ds2 != ds2_stack) free(ds2);
        }
    }
    for (int i = 0; i < k; i++)
        for (int d = 0; d < ndir; d++)
            coef[stride * i + d] = factor * (ds[i] * uk_vec_dot(s, dirs + 3 * d) + dt[i] * uk_vec_dot(t, dirs + 3 * d)) / hs;
    if (ds != ds_stack) free(ds);
    if (curved && *curved < 0) *curved = mode == 2 || mode == 4;
    if (mode_out) *mode_out = mode;
    return 1;
}

/* One component: coef[i] = factor * (d grad / d phi_i) . no (edge rows). */
static int fit_gradient(const uk_mesh *mesh, int32_t m, const double *nf, const int32_t *nodes,
                        int k, const double *no, double factor, double *coef, int *curved, int k2,
                        int *mode)
{
    if (fit_gradient_dirs(mesh, m, nf, nodes, k, no, 1, 1, factor, coef, curved, k2, mode)) return UK_OK;
    return UK_ERROR(UK_ERR_INPUT, "BEM: the nodes around mesh node %d do not span a face "
                    "(gradient fit is singular)", (int)m);
}

/* Basis of the second-difference fits at offset r from the triangle's centre
 * (frame s, tt, normal nf; lengths in hs, the normal offset in hs wmax):
 * 1, u, v, u^2, uv, v^2, u w, v w, w^2; returns the point's weight. */
static double second_difference_basis(const double r[3], const double s[3], const double tt[3], const double nf[3],
                                      double hs, double wmax, double bf[9])
{
    const double u = uk_vec_dot(r, s) / hs, v = uk_vec_dot(r, tt) / hs, w = uk_vec_dot(r, nf) / (hs * wmax);
    bf[0] = 1; bf[1] = u; bf[2] = v; bf[3] = u * u; bf[4] = u * v; bf[5] = v * v;
    bf[6] = u * w; bf[7] = v * w; bf[8] = w * w;
    return fit_weight(u, v);
}

/* z_e = N^-1 (2 eu^2, 2 eu ev, 2 ev^2 in the quadratic slots) for the nbf-term
 * basis, so that d2_e = sum_i w_i bf_i . z_e; 0 when N is singular. */
static int second_difference_solve(const uk_mesh *mesh, const double *const V[3], const int32_t *nodes, int k,
                                   const double xc[3], const double s[3], const double tt[3], const double nf[3],
                                   double hs, double wmax, int nbf, double z[3][9])
{
    double N[81] = {0};
    for (int i = 0; i < k; i++) {
        double r[3], bf[9];
        uk_vec_sub(mesh->nodes + 3 * (size_t)nodes[i], xc, r);
        const double wt = second_difference_basis(r, s, tt, nf, hs, wmax, bf);
        for (int a = 0; a < nbf; a++)
            for (int c = 0; c < nbf; c++) N[a * nbf + c] += wt * bf[a] * bf[c];
    }
    for (int e = 0; e < 3; e++) {
        double ed[3], M[81];
        uk_vec_sub(V[(e + 1) % 3], V[e], ed);
        double eu = uk_vec_dot(ed, s) / hs, ev = uk_vec_dot(ed, tt) / hs;
        memset(z[e], 0, sizeof z[e]);
        z[e][3] = 2.0 * eu * eu;
        z[e][4] = 2.0 * eu * ev;
        z[e][5] = 2.0 * ev * ev;
        memcpy(M, N, sizeof M);
        if (!small_solve(nbf, M, z[e], 1e-8)) return 0;
    }
    return 1;
}

/* The fit's coefficients for the nbf-term solution z: coef[3 i + e] (d2_e =
 * sum_i coef phi_i) and, when curv is given, the second differences of the
 * stencil's offsets from the plane, curv[e] (m).  Returns the fit's noise
 * amplification, the sum of the coefficients' magnitudes. */
static double second_difference_coefs(const uk_mesh *mesh, const int32_t *nodes, int k, const double xc[3],
                                      const double s[3], const double tt[3], const double nf[3], double hs,
                                      double wmax, int nbf, double z[3][9], double *coef, double *curv)
{
    double amp = 0.0;
    if (curv) curv[0] = curv[1] = curv[2] = 0.0;
    for (int i = 0; i < k; i++) {
        double r[3], bf[9];
        uk_vec_sub(mesh->nodes + 3 * (size_t)nodes[i], xc, r);
        const double wt = second_difference_basis(r, s, tt, nf, hs, wmax, bf);
        const double w = uk_vec_dot(r, nf); /* the surface's offset from the triangle's plane, m */
        for (int e = 0; e < 3; e++) {
            double c = 0.0;
            for (int a = 0; a < nbf; a++) c += bf[a] * z[e][a];
            coef[3 * i + e] = wt * c;
            if (curv) curv[e] += wt * c * w;
            amp += fabs(wt * c);
        }
    }
    return amp;
}

/* Second differences of phi along the three edges of triangle t from a
 * weighted least-squares quadratic in the triangle's plane through the stencil
 * nodes: d2_k = sum_i coef[3 i + k] phi_i.  All zero when the fit is singular
 * (e.g. a face one element wide): the element then keeps the linear phi.
 * Returns 1 when it fitted. */
static int fit_second_differences(const uk_mesh *mesh, int32_t t, const int32_t *nodes, int k,
                                  double *coef, double *curv, int *curved)
{
    const int32_t *tv = mesh->tris + 3 * (size_t)t;
    const double *V[3] = {mesh->nodes + 3 * (size_t)tv[0], mesh->nodes + 3 * (size_t)tv[1],
                          mesh->nodes + 3 * (size_t)tv[2]};
    double nf[3], A, hmax, s[3], tt[3], xc[3];
    tri_geometry(V[0], V[1], V[2], nf, &A, &hmax);
    for (int i = 0; i < 3 * k; i++) coef[i] = 0.0;
    if (curv) curv[0] = curv[1] = curv[2] = 0.0;
    if (k < 6) return 0;
    tangent_frame(nf, s, tt);
    for (int d = 0; d < 3; d++) xc[d] = (V[0][d] + V[1][d] + V[2][d]) / 3.0;
    double hs = 0.0, wmax = 0.0;
    for (int i = 0; i < k; i++) {
        double r[3];
        uk_vec_sub(mesh->nodes + 3 * (size_t)nodes[i], xc, r);
        hs = fmax(hs, uk_vec_norm(r));
        wmax = fmax(wmax, fabs(uk_vec_dot(r, nf)));
    }
    wmax /= hs;
    /* curved faces (*curved != 0): the terms u w, v w, w^2 too, so that the fit
     * is exact for any quadratic in space restricted to the surface */
    int nbf = curved && *curved != 0 && wmax > 1e-5 && k >= 10 ? 9 : 6;
    double z[3][9];
    if (!second_difference_solve(mesh, V, nodes, k, xc, s, tt, nf, hs, wmax, nbf, z)) {
        if (nbf == 6 || !second_difference_solve(mesh, V, nodes, k, xc, s, tt, nf, hs, wmax, nbf = 6, z)) {
            if (curved && *curved < 0) *curved = 0;
            return 0;
        }
    }
    const double amp = second_difference_coefs(mesh, nodes, k, xc, s, tt, nf, hs, wmax, nbf, z, coef, curv);
    if (nbf == 9 && curved && *curved < 0) {
        /* noise guard when deciding: keep the curved terms only if they amplify
         * noise at most FIT_AMP_MAX times as much as the plain quadratic (on
         * some structured wall patches the nine terms are nearly dependent:
         * coefficients of 1e3) */
        double z6[3][9];
        if (second_difference_solve(mesh, V, nodes, k, xc, s, tt, nf, hs, wmax, 6, z6) &&
            amp > FIT_AMP_MAX * second_difference_coefs(mesh, nodes, k, xc, s, tt, nf, hs, wmax, 6, z6, coef, curv))
            nbf = 6; /* coef and curv hold the plain fit */
        else
            second_difference_coefs(mesh, nodes, k, xc, s, tt, nf, hs, wmax, 9, z, coef, curv);
    }
    if (curved && *curved < 0) *curved = nbf == 9;
    return 1;
}

/* The quadratic correction of q on triangle t (docs/bem.md, "Quadratic
 * correction of q"): what is interpolated on facet f is the flux
 * psi = grad phi . n_f.  With m_i = n_i - n_f (copy normals) the stencil's
 * values are exactly psi_i = q_i - grad phi (x_i) . m_i, and with
 * grad phi (x_i) = g + H r_i (r_i = x_i - x_c, x_c the centroid)
 *   sum_i c_ie psi_i = sum_i c_ie q_i - g . D_e - H : W_e,
 * D_e = sum_i c_ie n_i, W_e = sum_i c_ie r_i m_i^T (in-plane block), while the
 * fit of psi on a curved stencil is its in-plane second difference plus
 * psi_n curv_e = -tr(Hs) curv_e (curv_e = the fit of the offsets).  So
 *   d2psi_e = sum_i c_ie q_i - g . D_e + (tr(Hs) curv_e - Hs : W_e),
 * the last term = A_e . d2 with Hs (the in-plane Hessian) rebuilt from d2, the
 * spatial second differences of phi along the edges that the phi correction
 * uses.  g is the mean of the corners' gradients (assembly): exact for linear
 * phi on any faceted surface.  map: A (3 x 3, row e), then D (3 x 3); zero on
 * flat faces and where the fit is off (curv NULL). */
static void q_correction_map(const uk_bem_nodes *b, const uk_mesh *mesh, int32_t t, const double curv[3],
                             double map[18])
{
    double *A = map, *D = map + 9;
    for (int i = 0; i < 18; i++) map[i] = 0.0;
    if (!curv) return;
    const int32_t *tv = mesh->tris + 3 * (size_t)t;
    const double *V[3] = {mesh->nodes + 3 * (size_t)tv[0], mesh->nodes + 3 * (size_t)tv[1],
                          mesh->nodes + 3 * (size_t)tv[2]};
    double nf[3], area, hmax, s[3], tt[3], xc[3];
    tri_geometry(V[0], V[1], V[2], nf, &area, &hmax);
    tangent_frame(nf, s, tt);
    for (int d = 0; d < 3; d++) xc[d] = (V[0][d] + V[1][d] + V[2][d]) / 3.0;
    double W[3][4] = {{0}}; /* per edge: uu, uv, vu, vv */
    /* flat (to round-off) faces keep a zero map */
    int any = fmax(fabs(curv[0]), fmax(fabs(curv[1]), fabs(curv[2]))) > 1e-9 * hmax;
    for (int32_t si = b->quad_start[t]; si < b->quad_start[t + 1]; si++) {
        const double *ni = b->normal + 3 * (size_t)b->quad_copy[si];
        double r[3], m[3];
        uk_vec_sub(mesh->nodes + 3 * (size_t)b->quad_node[si], xc, r);
        uk_vec_sub(ni, nf, m);
        const double ru = uk_vec_dot(r, s), rv = uk_vec_dot(r, tt), mu = uk_vec_dot(m, s), mv = uk_vec_dot(m, tt);
        any |= fabs(mu) > 1e-9 || fabs(mv) > 1e-9;
        for (int e = 0; e < 3; e++) {
            const double c = b->quad_coef[3 * (size_t)si + e];
            for (int d = 0; d < 3; d++) D[3 * e + d] += c * ni[d];
            W[e][0] += c * ru * mu; W[e][1] += c * ru * mv; W[e][2] += c * rv * mu; W[e][3] += c * rv * mv;
        }
    }
    if (!any) { for (int i = 0; i < 9; i++) D[i] = 0.0; return; }
    /* d2_e = M_e . (Haa, Hab, Hbb), M_e = (eu^2, 2 eu ev, ev^2) in units of hmax */
    double M[9], Minv[9];
    for (int e = 0; e < 3; e++) {
        double ed[3];
        uk_vec_sub(V[(e + 1) % 3], V[e], ed);
        const double eu = uk_vec_dot(ed, s) / hmax, ev = uk_vec_dot(ed, tt) / hmax;
        M[3 * e] = eu * eu; M[3 * e + 1] = 2.0 * eu * ev; M[3 * e + 2] = ev * ev;
    }
    for (int c = 0; c < 3; c++) {
        double col[3] = {c == 0, c == 1, c == 2}, Mc[9];
        memcpy(Mc, M, sizeof Mc);
        if (!small_solve(3, Mc, col, 1e-12)) { for (int i = 0; i < 18; i++) map[i] = 0.0; return; }
        for (int r = 0; r < 3; r++) Minv[3 * r + c] = col[r];
    }
    for (int e = 0; e < 3; e++) {
        /* row e acting on (Haa, Hab, Hbb) in metres; Hs = Minv d2 / hmax^2 */
        const double R[3] = {curv[e] - W[e][0], -(W[e][1] + W[e][2]), curv[e] - W[e][3]};
        for (int k = 0; k < 3; k++)
            A[3 * e + k] = (R[0] * Minv[k] + R[1] * Minv[3 + k] + R[2] * Minv[6 + k]) / (hmax * hmax);
    }
}

int uk_bem_nodes_update(uk_bem_nodes *b, const uk_mesh *mesh)
{
    UK_CHECK(b && mesh && mesh->n_nodes == b->n_mesh_nodes && mesh->n_tris == b->n_tris,
             UK_ERR_INPUT, "BEM nodes update: the mesh has %zu nodes and %zu triangles, the BEM "
             "nodes were built for %zu and %zu", mesh ? mesh->n_nodes : 0,
             mesh ? mesh->n_tris : 0, b ? b->n_mesh_nodes : 0, b ? b->n_tris : 0);
    for (size_t j = 0; j < b->n; j++) {
        memcpy(b->x + 3 * j, mesh->nodes + 3 * (size_t)b->mesh_node[j], 3 * sizeof(double));
        b->normal[3 * j] = b->normal[3 * j + 1] = b->normal[3 * j + 2] = 0.0;
        b->weight[j] = 0.0;
    }
    for (size_t t = 0; t < b->n_tris; t++) {
        const int32_t *tv = mesh->tris + 3 * t;
        const double *V[3] = {mesh->nodes + 3 * tv[0], mesh->nodes + 3 * tv[1], mesh->nodes + 3 * tv[2]};
        double n[3], A, hmax;
        tri_geometry(V[0], V[1], V[2], n, &A, &hmax);
        UK_CHECK(isfinite(A) && A > 1e-10 * hmax * hmax, UK_ERR_INPUT,
                 "BEM: triangle %zu became degenerate (area %.3g m^2)", t, A);
        for (int k = 0; k < 3; k++) {
            double e1[3], e2[3];
            uk_vec_sub(V[(k + 1) % 3], V[k], e1);
            uk_vec_sub(V[(k + 2) % 3], V[k], e2);
            double cosang = uk_vec_dot(e1, e2) / (uk_vec_norm(e1) * uk_vec_norm(e2));
            double ang = acos(cosang < -1 ? -1 : cosang > 1 ? 1 : cosang);
            int32_t j = b->tri_nodes[3 * t + k];
            for (int d = 0; d < 3; d++) b->normal[3 * j + d] += ang * n[d];
            b->weight[j] += A / 3.0;
        }
    }
    for (size_t j = 0; j < b->n; j++) {
        double nn = uk_vec_norm(b->normal + 3 * j);
        for (int d = 0; d < 3; d++) b->normal[3 * j + d] /= nn;
    }
    for (size_t i = 0; i < b->n_mesh_nodes; i++) memcpy(b->coll_x + 3 * i, mesh->nodes + 3 * i, 3 * sizeof(double));
    for (size_t r = 0; r < b->n_rel; r++) {
        int32_t ja = b->rel_a[r], jb = b->rel_b[r];
        memcpy(b->coll_x + 3 * (b->n_mesh_nodes + r), b->x + 3 * ja, 3 * sizeof(double));
        const double *na = b->normal + 3 * ja, *nb = b->normal + 3 * jb;
        double c = uk_vec_dot(na, nb);
        UK_CHECK(1.0 + c > 1e-3, UK_ERR_INPUT,
                 "BEM: the faces meeting at mesh node %d fold back onto each other (normals %.3g "
                 "degrees apart)", (int)b->mesh_node[ja], acos(fmax(-1.0, c)) * 180.0 / BEM_PI);
        double scale = sqrt(b->weight[ja] + b->weight[jb]); /* a local length, m */
        b->rel_cq[r] = b->rel_cqa[r] = scale * (1.0 + c);
        /* cubic edge fits on both sides or on neither (one side's cubic against
         * the other's quadratic made the 2 cm baffle rim worse, docs/bem.md) */
        int modes[2] = {3, 3};
        for (int attempt = 0; attempt < 2; attempt++) {
            if (attempt == 1 && (!b->rel_k2 || (modes[0] >= 3 && modes[1] >= 3))) break;
            for (int side = 0; side < 2; side++) {
                int32_t s0 = b->rel_start[2 * r + side], s1 = b->rel_start[2 * r + side + 1];
                const double *nf = side ? nb : na, *no = side ? na : nb;
                int curved = 0;
                uint8_t *fc = b->fit_curved ? b->fit_curved + b->n + 2 * r + side : NULL;
                if (fc && b->curved_fits >= 1) curved = b->fits_decided ? *fc : -1;
                int k2 = b->rel_k2 ? b->rel_k2[2 * r + side] : 0;
                UK_CALL(fit_gradient(mesh, b->mesh_node[ja], nf, b->rel_node + s0, s1 - s0, no,
                                     side ? -scale : scale, b->rel_coef + s0, &curved, attempt ? -k2 : k2,
                                     &modes[side]));
                if (fc && !b->fits_decided) *fc = (uint8_t)(curved > 0);
            }
        }
        for (int side = 0; side < 2; side++) {
            int32_t s0 = b->rel_start[2 * r + side], s1 = b->rel_start[2 * r + side + 1];
            const double *nf = side ? nb : na;
            if (b->grad_slope) {
                /* the fitted derivative contains q times the slope of the
                 * stencil's surface against the copy's tangent plane (docs/bem.md) */
                double sigma = 0.0, r0[3];
                const double *xm = mesh->nodes + 3 * (size_t)b->mesh_node[ja];
                for (int32_t k = s0; k < s1; k++) {
                    uk_vec_sub(mesh->nodes + 3 * (size_t)b->rel_node[k], xm, r0);
                    sigma += b->rel_coef[k] * uk_vec_dot(r0, nf);
                }
                if (side) b->rel_cq[r] += sigma;
                else b->rel_cqa[r] -= sigma;
            }
        }
    }
    if (b->quad_start)
        for (size_t t = 0; t < b->n_tris; t++) {
            if (b->fits_decided && b->fit_off[t]) continue; /* stays linear (zeros from creation) */
            int curved = 0;
            uint8_t *fc = b->fit_curved ? b->fit_curved + b->n + 2 * b->n_rel + t : NULL;
            if (fc && b->curved_fits >= 3) curved = b->fits_decided ? *fc : -1;
            int ok = fit_second_differences(mesh, (int32_t)t, b->quad_node + b->quad_start[t],
                                            b->quad_start[t + 1] - b->quad_start[t],
                                            b->quad_coef + 3 * (size_t)b->quad_start[t],
                                            b->quad_curv ? b->quad_curv + 3 * t : NULL, &curved);
            if (b->quad_qmap) q_correction_map(b, mesh, (int32_t)t, ok ? b->quad_curv + 3 * t : NULL, b->quad_qmap + 18 * t);
            if (fc && !b->fits_decided) *fc = (uint8_t)(curved > 0);
            if (!b->fits_decided) b->fit_off[t] = !ok;
        }
    if (b->grad_start) {
        static const double eye[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
        for (size_t j = 0; j < b->n; j++) {
            int32_t s0 = b->grad_start[j], s1 = b->grad_start[j + 1];
            double *cf = b->grad_coef + 3 * (size_t)s0;
            double *sl = b->grad_slope + 3 * j;
            sl[0] = sl[1] = sl[2] = 0.0;
            uint8_t *off = b->fit_off + b->n_tris + j;
            int curved = 0;
            if (b->fit_curved && b->curved_fits >= 2) curved = b->fits_decided ? b->fit_curved[j] : -1;
            if ((b->fits_decided && *off) ||
                !fit_gradient_dirs(mesh, b->mesh_node[j], b->normal + 3 * j, b->grad_node + s0, s1 - s0,
                                   eye, 3, 3, 1.0, cf, &curved, 0, NULL)) {
                for (int32_t i = 0; i < 3 * (s1 - s0); i++) cf[i] = 0.0; /* keep the linear q */
                if (!b->fits_decided) *off = 1;
                continue;
            }
            if (!b->fits_decided) {
                *off = 0;
                if (b->fit_curved) b->fit_curved[j] = (uint8_t)(curved > 0);
            }
            const double *xm = b->x + 3 * j;
            for (int32_t i = s0; i < s1; i++) {
                double r0[3];
                uk_vec_sub(mesh->nodes + 3 * (size_t)b->grad_node[i], xm, r0);
                double w = uk_vec_dot(r0, b->normal + 3 * j);
                for (int d = 0; d < 3; d++) sl[d] += cf[3 * (i - s0) + d] * w;
            }
        }
    }
    if (b->cont_b) {
        /* contact rows: one Dirichlet copy and a Neumann copy on a face at an
         * angle (more than the corner angle) whose gradient fit exists */
        for (size_t i = 0; i < b->n_mesh_nodes; i++) {
            int32_t c0 = b->first_copy[i], ja = -1, jb = -1, nd = 0;
            b->cont_a[i] = b->cont_b[i] = -1;
            b->cont_cq[i] = 0.0;
            for (int32_t j = c0; j < c0 + b->n_copies[i]; j++)
                if (b->dirichlet[j]) { nd++; if (ja < 0) ja = j; }
            if (nd != 1) continue;
            for (int32_t j = c0; j < c0 + b->n_copies[i] && jb < 0; j++) {
                if (b->dirichlet[j] || uk_vec_dot(b->normal + 3 * j, b->normal + 3 * ja) >= b->cont_cos) continue;
                int any = 0;
                for (int32_t k = 3 * b->grad_start[j]; k < 3 * b->grad_start[j + 1]; k++) any |= b->grad_coef[k] != 0.0;
                if (any) jb = j;
            }
            if (jb < 0) continue;
            b->cont_a[i] = ja;
            b->cont_b[i] = jb;
            b->cont_cq[i] = uk_vec_dot(b->normal + 3 * jb, b->normal + 3 * ja) - uk_vec_dot(b->grad_slope + 3 * jb, b->normal + 3 * ja);
        }
    }
    return UK_OK;
}

/* Unit normal of copy gc of mesh node i: the sum of its triangles' normals. */
static void copy_normal(const uk_mesh *mesh, const int32_t *adj_start, const int32_t *adj, const int32_t *grp, size_t i,
                        int gc, double nc[3])
{
    nc[0] = nc[1] = nc[2] = 0.0;
    for (int u = adj_start[i]; u < adj_start[i + 1]; u++) {
        if (grp[u] != gc) continue;
        double tn[3], A, hm;
        const int32_t *tv = mesh->tris + 3 * adj[u];
        tri_geometry(mesh->nodes + 3 * tv[0], mesh->nodes + 3 * tv[1], mesh->nodes + 3 * tv[2], tn, &A, &hm);
        for (int d = 0; d < 3; d++) nc[d] += tn[d];
    }
    double ln = uk_vec_norm(nc);
    for (int d = 0; d < 3; d++) nc[d] /= ln;
}

/* Two-ring stencil of copy gc of node i, appended to *list (grown as needed):
 * ring 1 = the nodes of the copy's own triangles, ring 2 = the nodes of the
 * triangles around ring-1 nodes whose normals are within the corner angle of
 * nc (and, when bc is given, on Dirichlet faces).  mark[v] == stamp marks
 * nodes already taken. */
static int gather_two_rings(const uk_mesh *mesh, const int32_t *adj_start, const int32_t *adj, const int32_t *grp, size_t i,
                            int gc, const double nc[3], double cos_thr, const uk_bc *bc, int32_t *mark, int32_t stamp,
                            int32_t **list, size_t *used, size_t *cap, int nrings, size_t *n2)
{
    size_t prev_start = *used;
    for (int pass = 0; pass < nrings; pass++) {
        size_t prev_end = *used, nsrc = pass == 0 ? 1 : prev_end - prev_start;
        for (size_t src = 0; src < nsrc; src++) {
            int32_t node = pass == 0 ? (int32_t)i : (*list)[prev_start + src];
            for (int w = adj_start[node]; w < adj_start[node + 1]; w++) {
                int32_t t = adj[w];
                if (pass == 0 && grp[w] != gc) continue;
                if (pass >= 1) {
                    double tn[3], A, hm;
                    const int32_t *tv = mesh->tris + 3 * t;
                    if (bc && (mesh->tags ? bc[mesh->tags[t]] : bc[0]) != UK_BC_DIRICHLET) continue;
                    tri_geometry(mesh->nodes + 3 * tv[0], mesh->nodes + 3 * tv[1], mesh->nodes + 3 * tv[2], tn, &A, &hm);
                    if (uk_vec_dot(tn, nc) < cos_thr) continue;
                }
                for (int k = 0; k < 3; k++) {
                    int32_t v = mesh->tris[3 * t + k];
                    if (mark[v] == stamp) continue;
                    mark[v] = stamp;
                    if (*used == *cap) {
                        int32_t *grown = realloc(*list, 2 * *cap * sizeof *grown);
                        UK_CHECK(grown, UK_ERR_NOMEM, "BEM nodes: out of memory");
                        *list = grown;
                        *cap *= 2;
                    }
                    (*list)[(*used)++] = v;
                }
            }
        }
        if (pass == 1 && n2) *n2 = *used - prev_start; /* nodes of the first two rings */
        if (pass >= 1) prev_start = prev_end; /* the next ring grows from this pass's nodes */
    }
    return UK_OK;
}

int uk_bem_nodes_create(const uk_mesh *mesh, const uk_bc bc[UK_TAG_COUNT],
                        const uk_bem_options *opt_in, uk_bem_nodes **out)
{
    int status = UK_OK;
    uk_bem_nodes *b = NULL;
    int32_t *adj_start = NULL, *adj = NULL, *grp = NULL;
    int *parent = NULL;
    uk_bem_options opt;
    if (opt_in) opt = *opt_in; else uk_bem_options_default(&opt);
    UK_CHECK(out != NULL, UK_ERR_INPUT, "BEM nodes: out is NULL");
    *out = NULL;
    UK_CALL(check_mesh(mesh));
    const size_t nn = mesh->n_nodes, nt = mesh->n_tris;
    const double cos_thr = cos(opt.corner_angle_deg * BEM_PI / 180.0);

    UK_CHECK_GOTO(b = calloc(1, sizeof *b), UK_ERR_NOMEM, "BEM nodes: out of memory");
    b->n_mesh_nodes = nn;
    b->n_tris = nt;
    /* node -> triangle adjacency (CSR) */
    UK_CHECK_GOTO((adj_start = calloc(nn + 1, sizeof *adj_start)) && (adj = malloc(3 * nt * sizeof *adj)),
                  UK_ERR_NOMEM, "BEM nodes: out of memory");
    for (size_t t = 0; t < 3 * nt; t++) adj_start[mesh->tris[t] + 1]++;
    for (size_t i = 0; i < nn; i++) adj_start[i + 1] += adj_start[i];
    {
        int32_t *fill = NULL;
        UK_CHECK_GOTO(fill = malloc(nn * sizeof *fill), UK_ERR_NOMEM, "BEM nodes: out of memory");
        memcpy(fill, adj_start, nn * sizeof *fill);
        for (size_t t = 0; t < nt; t++)
            for (int k = 0; k < 3; k++) adj[fill[mesh->tris[3 * t + k]]++] = (int32_t)t;
        free(fill);
    }
    for (size_t i = 0; i < nn; i++)
        UK_CHECK_GOTO(adj_start[i + 1] > adj_start[i], UK_ERR_INPUT,
                      "BEM mesh: node %zu belongs to no triangle (remove unused nodes)", i);
    /* group the triangles around each node: joined across an edge when the normals
     * differ by less than the corner angle and the condition type is the same */
    UK_CHECK_GOTO((grp = malloc(3 * nt * sizeof *grp)) && (parent = malloc(3 * nt * sizeof *parent)) &&
                  (b->first_copy = malloc(nn * sizeof(int32_t))) && (b->n_copies = malloc(nn * sizeof(int32_t))) &&
                  (b->tri_nodes = malloc(3 * nt * sizeof(int32_t))),
                  UK_ERR_NOMEM, "BEM nodes: out of memory");
    size_t nb = 0;
    for (size_t i = 0; i < nn; i++) {
        int s = adj_start[i], e = adj_start[i + 1], k = e - s;
        for (int u = 0; u < k; u++) parent[s + u] = u;
        for (int u = 0; u < k; u++) {
            int32_t tu = adj[s + u];
            double nu[3], A, hm;
            const int32_t *vu = mesh->tris + 3 * tu;
            tri_geometry(mesh->nodes + 3 * vu[0], mesh->nodes + 3 * vu[1], mesh->nodes + 3 * vu[2], nu, &A, &hm);
            int bcu = mesh->tags ? bc[mesh->tags[tu]] : bc[0];
            for (int w = u + 1; w < k; w++) {
                int32_t tw = adj[s + w];
                const int32_t *vw = mesh->tris + 3 * tw;
                int shared = 0;
                for (int p = 0; p < 3; p++)
                    for (int q = 0; q < 3; q++)
                        if (vu[p] == vw[q]) shared++;
                if (shared < 2) continue;
                int bcw = mesh->tags ? bc[mesh->tags[tw]] : bc[0];
                if (bcu != bcw) continue;
                double nw[3];
                tri_geometry(mesh->nodes + 3 * vw[0], mesh->nodes + 3 * vw[1], mesh->nodes + 3 * vw[2], nw, &A, &hm);
                if (uk_vec_dot(nu, nw) < cos_thr) continue;
                int ru = find_root(parent + s, u), rw = find_root(parent + s, w);
                if (ru != rw) parent[s + (ru > rw ? ru : rw)] = ru < rw ? ru : rw;
            }
        }
        /* number the groups in order of first appearance */
        int ng = 0;
        b->first_copy[i] = (int32_t)nb;
        for (int u = 0; u < k; u++) {
            int r = find_root(parent + s, u);
            if (r == u) grp[s + u] = ng++;
            else grp[s + u] = grp[s + r];
        }
        b->n_copies[i] = ng;
        if (ng > 1) b->n_multiple++;
        nb += (size_t)ng;
    }
    b->n = nb;
    UK_CHECK_GOTO((b->x = malloc(3 * nb * sizeof(double))) && (b->normal = malloc(3 * nb * sizeof(double))) &&
                  (b->weight = malloc(nb * sizeof(double))) && (b->mesh_node = malloc(nb * sizeof(int32_t))) &&
                  (b->tag = malloc(nb * sizeof(int32_t))) && (b->dirichlet = malloc(nb)),
                  UK_ERR_NOMEM, "BEM nodes: out of memory");
    for (size_t i = 0; i < nn; i++) {
        int s = adj_start[i], e = adj_start[i + 1];
        for (int u = s; u < e; u++) {
            int32_t t = adj[u];
            int32_t j = b->first_copy[i] + grp[u];
            for (int k = 0; k < 3; k++)
                if (mesh->tris[3 * t + k] == (int32_t)i) b->tri_nodes[3 * t + k] = j;
        }
        for (int g = 0; g < b->n_copies[i]; g++) {
            int32_t j = b->first_copy[i] + g;
            b->mesh_node[j] = (int32_t)i;
            for (int u = s; u < e; u++)
                if (grp[u] == g) {
                    b->tag[j] = mesh->tags ? mesh->tags[adj[u]] : 0;
                    break;
                }
            b->dirichlet[j] = bc[b->tag[j]] == UK_BC_DIRICHLET;
        }
    }
    /* rows: one collocation per mesh node, one edge row per extra Dirichlet copy */
    size_t nrel = 0;
    for (size_t i = 0; i < nn; i++) {
        int nd = 0;
        for (int g = 0; g < b->n_copies[i]; g++) nd += b->dirichlet[b->first_copy[i] + g];
        if (nd > 1) nrel += (size_t)(nd - 1);
    }
    b->n_rel = nrel;
    b->n_coll = nn + nrel;
    UK_CHECK_GOTO((b->coll_x = malloc(3 * b->n_coll * sizeof(double))) &&
                  (b->rel_a = malloc((nrel + 1) * sizeof(int32_t))) && (b->rel_b = malloc((nrel + 1) * sizeof(int32_t))) &&
                  (b->rel_cq = malloc((nrel + 1) * sizeof(double))) &&
                  (b->rel_cqa = malloc((nrel + 1) * sizeof(double))) &&
                  (b->rel_start = calloc(2 * nrel + 1, sizeof(int32_t))) &&
                  (!opt.edge_cubic || (b->rel_k2 = calloc(2 * nrel + 1, sizeof(int32_t)))),
                  UK_ERR_NOMEM, "BEM nodes: out of memory");
    {
        /* stencils: mesh nodes of the copy's triangles and of the triangles around
         * those nodes that lie on the same smooth Dirichlet face (two rings) */
        size_t cap = 64, used = 0, r = 0;
        int32_t *mark = NULL;
        UK_CHECK_GOTO((b->rel_node = malloc(cap * sizeof(int32_t))) && (mark = malloc(nn * sizeof *mark)),
                      UK_ERR_NOMEM, "BEM nodes: out of memory");
        for (size_t i = 0; i < nn; i++) mark[i] = -1;
        int stamp = 0;
        for (size_t i = 0; i < nn && status == UK_OK; i++) {
            int32_t firstd = -1;
            for (int g = 0; g < b->n_copies[i] && status == UK_OK; g++) {
                int32_t j = b->first_copy[i] + g;
                if (!b->dirichlet[j]) continue;
                if (firstd < 0) { firstd = j; continue; }
                b->rel_a[r] = firstd;
                b->rel_b[r] = j;
                for (int side = 0; side < 2 && status == UK_OK; side++) {
                    int32_t jc = side ? j : firstd;
                    int gc = jc - b->first_copy[i];
                    stamp++;
                    /* normal of the copy from its own triangles (update computes the final one) */
                    double nc[3];
                    copy_normal(mesh, adj_start, adj, grp, i, gc, nc);
                    size_t first = used, n2 = 0;
                    status = gather_two_rings(mesh, adj_start, adj, grp, i, gc, nc, cos_thr, bc, mark, stamp,
                                              &b->rel_node, &used, &cap, opt.edge_cubic ? 3 : 2, &n2);
                    if (b->rel_k2) b->rel_k2[2 * r + side] = (int32_t)n2;
                    (void)first;
                    b->rel_start[2 * r + side + 1] = (int32_t)used;
                }
                r++;
            }
        }
        free(mark);
        if (status != UK_OK) goto cleanup;
        UK_CHECK_GOTO(b->rel_coef = malloc((used + 1) * sizeof(double)), UK_ERR_NOMEM, "BEM nodes: out of memory");
    }
    {
        /* quadratic-correction stencils: the nodes of the triangles around the
         * corners of t whose normals are within the corner angle of t's */
        size_t cap = 16 * nt + 16, used = 0;
        int32_t *mark = NULL;
        UK_CHECK_GOTO((b->quad_start = malloc((nt + 1) * sizeof(int32_t))) &&
                      (b->quad_node = malloc(cap * sizeof(int32_t))) && (b->quad_copy = malloc(cap * sizeof(int32_t))) &&
                      (!opt.q_correction || opt.linear_flux ||
                       ((b->quad_qmap = calloc(18 * nt + 1, sizeof(double))) && (b->quad_q = calloc(nt + 1, 1)))) &&
                      (mark = malloc(nn * sizeof *mark)),
                      UK_ERR_NOMEM, "BEM nodes: out of memory");
        for (size_t i = 0; i < nn; i++) mark[i] = -1;
        for (size_t t = 0; t < nt && status == UK_OK; t++) {
            const int32_t *tv = mesh->tris + 3 * t;
            double nt_[3], A, hm;
            tri_geometry(mesh->nodes + 3 * tv[0], mesh->nodes + 3 * tv[1], mesh->nodes + 3 * tv[2], nt_, &A, &hm);
            b->quad_start[t] = (int32_t)used;
            for (int c = 0; c < 3 && status == UK_OK; c++)
                for (int w = adj_start[tv[c]]; w < adj_start[tv[c] + 1]; w++) {
                    const int32_t *wv = mesh->tris + 3 * adj[w];
                    double nw[3];
                    tri_geometry(mesh->nodes + 3 * wv[0], mesh->nodes + 3 * wv[1], mesh->nodes + 3 * wv[2], nw, &A, &hm);
                    if (uk_vec_dot(nw, nt_) < cos_thr) continue;
                    for (int k = 0; k < 3; k++) {
                        if (mark[wv[k]] == (int32_t)t) continue;
                        mark[wv[k]] = (int32_t)t;
                        if (used == cap) {
                            int32_t *nr = realloc(b->quad_node, 2 * cap * sizeof *nr);
                            if (!nr) { status = UK_ERROR(UK_ERR_NOMEM, "BEM nodes: out of memory"); break; }
                            b->quad_node = nr;
                            nr = realloc(b->quad_copy, 2 * cap * sizeof *nr);
                            if (!nr) { status = UK_ERROR(UK_ERR_NOMEM, "BEM nodes: out of memory"); break; }
                            b->quad_copy = nr;
                            cap *= 2;
                        }
                        b->quad_copy[used] = b->tri_nodes[3 * (size_t)adj[w] + k];
                        b->quad_node[used++] = wv[k];
                    }
                }
        }
        free(mark);
        if (status != UK_OK) goto cleanup;
        b->quad_start[nt] = (int32_t)used;
        /* where the q correction applies (docs/bem.md, "Quadratic correction of
         * q"): never on the roof (its q is the structure's velocity, whose power
         * the coupling takes with the nodal weights); at levels 1 and 2 only
         * where q is given on the whole stencil (Neumann data; level 1 also
         * drops curved faces, below), at level 3 everywhere */
        for (size_t t = 0; b->quad_q && t < nt; t++) {
            b->quad_q[t] = !(mesh->tags && mesh->tags[t] == UK_TAG_ROOF);
            if (opt.q_correction <= 2)
                for (int32_t s = b->quad_start[t]; s < b->quad_start[t + 1]; s++)
                    if (b->dirichlet[b->quad_copy[s]]) b->quad_q[t] = 0;
        }
        UK_CHECK_GOTO(b->quad_coef = malloc((3 * used + 1) * sizeof(double)), UK_ERR_NOMEM, "BEM nodes: out of memory");
    }
    if (!opt.linear_flux) {
        /* per-copy surface-gradient stencils: the nodes of the copy's triangles
         * (ring 1) and of the triangles around those nodes whose normals are
         * within the corner angle of the copy's (ring 2), any condition (phi is
         * continuous across a flat junction) */
        size_t cap = 24 * nb + 16, used = 0;
        int32_t *mark = NULL;
        UK_CHECK_GOTO((b->grad_start = malloc((nb + 1) * sizeof(int32_t))) &&
                      (b->grad_node = malloc(cap * sizeof(int32_t))) && (mark = malloc(nn * sizeof *mark)) &&
                      (b->quad_curv = malloc(3 * nt * sizeof(double))) &&
                      (b->grad_slope = malloc(3 * nb * sizeof(double))),
                      UK_ERR_NOMEM, "BEM nodes: out of memory");
        for (size_t i = 0; i < nn; i++) mark[i] = -1;
        for (size_t i = 0; i < nn && status == UK_OK; i++) {
            for (int gc = 0; gc < b->n_copies[i] && status == UK_OK; gc++) {
                int32_t j = b->first_copy[i] + gc;
                double nc[3];
                copy_normal(mesh, adj_start, adj, grp, i, gc, nc);
                b->grad_start[j] = (int32_t)used;
                status = gather_two_rings(mesh, adj_start, adj, grp, i, gc, nc, cos_thr, NULL, mark, j, &b->grad_node,
                                          &used, &cap, 2, NULL);
            }
        }
        free(mark);
        if (status != UK_OK) goto cleanup;
        b->grad_start[nb] = (int32_t)used;
        UK_CHECK_GOTO(b->grad_coef = malloc((3 * used + 1) * sizeof(double)), UK_ERR_NOMEM, "BEM nodes: out of memory");
        if (opt.contact_rows) {
            UK_CHECK_GOTO((b->cont_a = malloc(nn * sizeof(int32_t))) && (b->cont_b = malloc(nn * sizeof(int32_t))) &&
                          (b->cont_cq = malloc(nn * sizeof(double))),
                          UK_ERR_NOMEM, "BEM nodes: out of memory");
            b->cont_cos = cos_thr;
        }
    }
    UK_CHECK_GOTO(b->fit_off = calloc(nt + nb + 1, 1), UK_ERR_NOMEM, "BEM nodes: out of memory");
    b->curved_fits = opt.curved_fits;
    b->curv_facet = opt.curv_facet;
    b->edge_cubic = opt.edge_cubic;
    if (opt.curved_fits > 0)
        UK_CHECK_GOTO(b->fit_curved = calloc(nb + 2 * b->n_rel + nt + 1, 1), UK_ERR_NOMEM, "BEM nodes: out of memory");
    UK_CALL_GOTO(uk_bem_nodes_update(b, mesh));
    for (size_t t = 0; opt.q_correction == 1 && b->quad_q && t < nt; t++) {
        /* level 1: flat faces only (the curved-face terms of the creation mesh are zero) */
        int curved = 0;
        for (int k = 0; k < 18; k++) curved |= b->quad_qmap[18 * t + k] != 0.0;
        if (curved) b->quad_q[t] = 0;
    }
    b->fits_decided = 1;
    *out = b;
    b = NULL;
cleanup:
    free(adj_start); free(adj); free(grp); free(parent);
    uk_bem_nodes_destroy(&b);
    return status;
}

/* ------------------------------------------------------------------ assembly */

typedef struct {
    double a[3], b[3], c[3], n[3], cen[3];
    double area, hmax, rc; /* rc: largest centroid-vertex distance */
    double qx[7][3];       /* far-rule points */
} tri_data;

static void tri_data_fill(const uk_mesh *mesh, const uk_quad_rule *rfar, tri_data *td)
{
    for (size_t t = 0; t < mesh->n_tris; t++) {
        tri_data *d = td + t;
        const int32_t *tv = mesh->tris + 3 * t;
        memcpy(d->a, mesh->nodes + 3 * tv[0], sizeof d->a);
        memcpy(d->b, mesh->nodes + 3 * tv[1], sizeof d->b);
        memcpy(d->c, mesh->nodes + 3 * tv[2], sizeof d->c);
        tri_geometry(d->a, d->b, d->c, d->n, &d->area, &d->hmax);
        d->rc = 0.0;
        for (int k = 0; k < 3; k++) d->cen[k] = (d->a[k] + d->b[k] + d->c[k]) / 3.0;
        const double *V[3] = {d->a, d->b, d->c};
        for (int v = 0; v < 3; v++) {
            double r[3];
            uk_vec_sub(V[v], d->cen, r);
            double l = uk_vec_norm(r);
            if (l > d->rc) d->rc = l;
        }
        for (int q = 0; q < rfar->n; q++)
            for (int k = 0; k < 3; k++)
                d->qx[q][k] = rfar->l[q][0] * d->a[k] + rfar->l[q][1] * d->b[k] + rfar->l[q][2] * d->c[k];
    }
}

/* Large matrices: 2 MB aligned and marked for transparent huge pages (one page
 * fault per 2 MB instead of per 4 kB when they are first written); free() releases them. */
static void *big_alloc(size_t bytes)
{
    if (bytes < ((size_t)32 << 20)) return malloc(bytes);
    void *p = NULL;
    if (posix_memalign(&p, (size_t)2 << 20, bytes)) return NULL;
#ifdef MADV_HUGEPAGE
    madvise(p, bytes, MADV_HUGEPAGE);
#endif
    return p;
}

/* memset to zero by all threads (first touch spread over the threads too). */
static void par_zero(double *a, size_t n, int nthreads)
{
#pragma omp parallel num_threads(nthreads)
    {
        int nt = omp_get_num_threads(), id = omp_get_thread_num();
        size_t lo = n * (size_t)id / (size_t)nt, hi = n * (size_t)(id + 1) / (size_t)nt;
        memset(a + lo, 0, (hi - lo) * sizeof(double));
    }
}

enum { SINK_MATRICES = 0, SINK_PLAN = 1 };

struct uk_bem_plan {
    uk_bem_nodes *nodes;
    uk_bem_options opt;
    uk_bc bc[UK_TAG_COUNT];
    int pure_neumann;
    long fixed_node;       /* BEM node */
    int32_t dropped_row;   /* collocation point whose equation is dropped, or -1 */
    int32_t *row_of;       /* [n_coll] equation row or -1 */
    int32_t *phivar, *qvar;/* [n] >= 0 unknown index, < 0: -(1 + known index) */
    int32_t *ksrc;         /* [nk] BEM node the known value is read from */
    uint8_t *kkind;        /* [nk] 0 phi, 1 q */
    int nu, nk;
    double *A, *B;         /* nu x nu (LU after factoring), nu x nk */
    int *ipiv;
    double *y, *x;         /* [nk], [nu] */
    double *drop_a, *drop_b; /* pure Neumann: the dropped equation, [nu] and [nk] */
    double *z;             /* pure Neumann: A^-1 B e_q, the response to a unit shift of q */
    double drop_s;         /* d(residual of the dropped equation)/d(shift) */
    tri_data *td;
    double *bufs;          /* per-thread block buffers */
    int nthreads;
    uk_bem_stats stats;
    /* direct solves (uk_bem_plan_solve_direct): B is not stored, its products
     * with the data are accumulated during assembly */
    int deferred;          /* created by uk_bem_plan_create_deferred */
    int nrhs_d;            /* data columns of Yd and Rd */
    double *Yd, *Rd;       /* [nrhs_d][nk] known data, [nrhs_d][nu] B Yd */
};

typedef struct {
    int mode;
    const uk_mesh *mesh;
    const uk_bem_nodes *nodes;
    const tri_data *td;
    int far_degree;
    uk_quad_rule rfar;
    uk_bem_matrices *M;
    uk_bem_plan *P;
} asm_ctx;

/* Add value v for BEM node j's variable (phi if kind 0, q if 1) in row r of the plan. */
static inline void plan_add(uk_bem_plan *P, int r, int32_t var, double v)
{
    if (var >= 0) {
        P->A[(size_t)var * P->nu + r] += v;
    } else if (P->Rd) {
        const size_t k = (size_t)(-1 - var);
        for (int c = 0; c < P->nrhs_d; c++) P->Rd[(size_t)c * P->nu + r] -= v * P->Yd[(size_t)c * P->nk + k];
    } else {
        P->B[(size_t)(-1 - var) * P->nu + r] -= v;
    }
}

/* The same for the dropped equation of a pure Neumann plan, kept apart. */
static inline void drop_add(uk_bem_plan *P, int32_t var, double v)
{
    if (var >= 0) P->drop_a[var] += v;
    else P->drop_b[-1 - var] -= v;
}

/* The far rule from every point of a block to one triangle (vectorised over
 * the points): g, h and the six edge-bubble moments per point, and near[ii] = 1
 * where the cheap bound |p - centroid|^2 > far2 fails (those rows are to be
 * redone by the caller). */
__attribute__((optimize("no-math-errno"), target_clones("arch=x86-64-v3", "default")))
static void far_block(const tri_data *restrict d, const uk_quad_rule *rfar, const double *restrict px,
                      const double *restrict py, const double *restrict pz, double far2,
                      double eg[3][ROW_BLOCK], double eh[3][ROW_BLOCK], double eb[6][ROW_BLOCK],
                      unsigned char *restrict near)
{
    double g0[ROW_BLOCK], g1[ROW_BLOCK], g2[ROW_BLOCK], h0[ROW_BLOCK], h1[ROW_BLOCK], h2[ROW_BLOCK];
    double b0[ROW_BLOCK], b1[ROW_BLOCK], b2[ROW_BLOCK], b3[ROW_BLOCK], b4[ROW_BLOCK], b5[ROW_BLOCK];
    const double cx = d->cen[0], cy = d->cen[1], cz = d->cen[2];
#pragma omp simd
    for (int ii = 0; ii < ROW_BLOCK; ii++) {
        const double dx = px[ii] - cx, dy = py[ii] - cy, dz = pz[ii] - cz;
        near[ii] = dx * dx + dy * dy + dz * dz <= far2;
        g0[ii] = g1[ii] = g2[ii] = h0[ii] = h1[ii] = h2[ii] = 0.0;
        b0[ii] = b1[ii] = b2[ii] = b3[ii] = b4[ii] = b5[ii] = 0.0;
    }
    const double nx = d->n[0], ny = d->n[1], nz = d->n[2];
    for (int q = 0; q < rfar->n; q++) {
        const double *L = rfar->l[q];
        const double L0 = L[0], L1 = L[1], L2 = L[2];
        const double b01 = L0 * L1, b12 = L1 * L2, b20 = L2 * L0;
        const double wa = rfar->w[q] * d->area;
        const double qx = d->qx[q][0], qy = d->qx[q][1], qz = d->qx[q][2];
#pragma omp simd
        for (int ii = 0; ii < ROW_BLOCK; ii++) {
            const double rx = qx - px[ii], ry = qy - py[ii], rz = qz - pz[ii];
            const double r2 = rx * rx + ry * ry + rz * rz;
            const double ir = 1.0 / sqrt(r2);
            const double wg = wa * ir;
            const double wh = -wg * (rx * nx + ry * ny + rz * nz) * ir * ir;
            g0[ii] += L0 * wg; g1[ii] += L1 * wg; g2[ii] += L2 * wg;
            h0[ii] += L0 * wh; h1[ii] += L1 * wh; h2[ii] += L2 * wh;
            b0[ii] += b01 * wh; b1[ii] += b12 * wh; b2[ii] += b20 * wh;
            b3[ii] += b01 * wg; b4[ii] += b12 * wg; b5[ii] += b20 * wg;
        }
    }
    memcpy(eg[0], g0, sizeof g0); memcpy(eg[1], g1, sizeof g1); memcpy(eg[2], g2, sizeof g2);
    memcpy(eh[0], h0, sizeof h0); memcpy(eh[1], h1, sizeof h1); memcpy(eh[2], h2, sizeof h2);
    memcpy(eb[0], b0, sizeof b0); memcpy(eb[1], b1, sizeof b1); memcpy(eb[2], b2, sizeof b2);
    memcpy(eb[3], b3, sizeof b3); memcpy(eb[4], b4, sizeof b4); memcpy(eb[5], b5, sizeof b5);
}

/* One block of collocation rows i0 .. i0 + nrow - 1 into the column-major
 * buffers gbuf, hbuf ([ncol][ROW_BLOCK]); tbuf ([6 n_tris][ROW_BLOCK]) holds the
 * edge-bubble moments of every triangle for the quadratic correction. */
static void assemble_block(const asm_ctx *cx, size_t i0, size_t nrow, double *gbuf, double *hbuf,
                           double *tbuf, double *gybuf, double *gzbuf)
{
    const uk_bem_nodes *nb = cx->nodes;
    const size_t ncol = nb->n;
    const size_t B = ROW_BLOCK;
    const int flux = nb->grad_start != NULL;
    memset(gbuf, 0, ncol * B * sizeof(double));
    memset(hbuf, 0, ncol * B * sizeof(double));
    if (flux) {
        memset(gybuf, 0, ncol * B * sizeof(double));
        memset(gzbuf, 0, ncol * B * sizeof(double));
    }
    const uk_quad_rule *rfar = &cx->rfar;
    const double ratio_far = ratio_far_of(cx->far_degree);
    /* the block's collocation points, structure of arrays; rows past nrow repeat
     * the last point (their results are computed and never copied out) */
    double px[ROW_BLOCK], py[ROW_BLOCK], pz[ROW_BLOCK];
    for (size_t ii = 0; ii < B; ii++) {
        const double *p = nb->coll_x + 3 * (i0 + (ii < nrow ? ii : nrow - 1));
        px[ii] = p[0]; py[ii] = p[1]; pz[ii] = p[2];
    }
    double eg[3][ROW_BLOCK], eh[3][ROW_BLOCK], eb[6][ROW_BLOCK];
    unsigned char near[ROW_BLOCK];
    for (size_t t = 0; t < nb->n_tris; t++) {
        const tri_data *d = cx->td + t;
        const int32_t *tv = cx->mesh->tris + 3 * t;
        const int32_t *cols = nb->tri_nodes + 3 * t;
        double *b0 = tbuf + 6 * t * B;
        const double far2 = (d->rc + ratio_far * d->hmax) * (d->rc + ratio_far * d->hmax);
        /* far rule for all rows of the block at once (vectorised over the rows);
         * the rows near the triangle are redone below */
        far_block(d, rfar, px, py, pz, far2, eg, eh, eb, near);
        for (size_t ii = 0; ii < nrow; ii++) {
            if (!near[ii]) continue;
            const size_t i = i0 + ii;
            const double p[3] = {px[ii], py[ii], pz[ii]};
            double g[3] = {0, 0, 0}, h[3] = {0, 0, 0}, hb[6] = {0, 0, 0, 0, 0, 0};
            int vertex = -1;
            for (int k = 0; k < 3; k++)
                if (tv[k] == (int32_t)i) vertex = k;
            if (vertex >= 0) {
                double gg[3];
                const double *V[3] = {d->a, d->b, d->c};
                g_vertex(V[vertex], V[(vertex + 1) % 3], V[(vertex + 2) % 3], d->area, gg);
                for (int k = 0; k < 3; k++) g[(vertex + k) % 3] = gg[k];
                if (nb->quad_qmap) {
                    gb_vertex(V[vertex], V[(vertex + 1) % 3], V[(vertex + 2) % 3], d->area, gg);
                    for (int k = 0; k < 3; k++) hb[3 + (vertex + k) % 3] = gg[k];
                }
            } else {
                /* beyond ratio_far from the whole triangle element_regular would
                 * apply the far rule once: keep far_block's result */
                if (tri_dist2(p, d->a, d->b, d->c) >= ratio_far * ratio_far * d->hmax * d->hmax) continue;
                element_regular(p, d->a, d->b, d->c, d->n, d->area, d->hmax, cx->far_degree, g, h, hb);
            }
            for (int k = 0; k < 3; k++) { eg[k][ii] = g[k]; eh[k][ii] = h[k]; }
            for (int k = 0; k < 6; k++) eb[k][ii] = hb[k];
        }
        for (int k = 0; k < 3; k++) {
            double *restrict hc = hbuf + (size_t)cols[k] * B;
            double *restrict gc = gbuf + (size_t)cols[k] * B;
            const double *restrict gk = eg[k], *restrict hk = eh[k];
            if (flux) {
                /* G-weighted facet normal per copy: sum_f g_f n_f (docs/bem.md, "Per-facet flux") */
                const double nx = d->n[0], ny = d->n[1], nz = d->n[2];
                double *restrict gyc = gybuf + (size_t)cols[k] * B, *restrict gzc = gzbuf + (size_t)cols[k] * B;
#pragma omp simd
                for (size_t ii = 0; ii < ROW_BLOCK; ii++) {
                    gc[ii] += gk[ii] * nx; gyc[ii] += gk[ii] * ny; gzc[ii] += gk[ii] * nz;
                    hc[ii] += hk[ii];
                }
            } else {
#pragma omp simd
                for (size_t ii = 0; ii < ROW_BLOCK; ii++) { gc[ii] += gk[ii]; hc[ii] += hk[ii]; }
            }
        }
        memcpy(b0, eb, sizeof eb);
    }
    /* rigid mode: alpha_i = -sum_j H_ij (of the linear-element H) */
    double alpha[ROW_BLOCK];
    for (size_t ii = 0; ii < nrow; ii++) alpha[ii] = 0.0;
    for (size_t j = 0; j < ncol; j++)
        for (size_t ii = 0; ii < nrow; ii++) alpha[ii] -= hbuf[j * B + ii];
    /* the q correction's phi part on curved faces: the second differences of
     * phi also weigh the G bubbles, hb_k - sum_e A_ek gb_e (q_correction_map) */
    for (size_t t = 0; nb->quad_qmap && t < nb->n_tris; t++) {
        if (!nb->quad_q[t]) continue;
        const double *A = nb->quad_qmap + 18 * t;
        int any = 0;
        for (int k = 0; k < 9; k++) any |= A[k] != 0.0;
        if (!any) continue;
        double *restrict hb = tbuf + 6 * t * B;
        const double *restrict gb = hb + 3 * B;
        for (int k = 0; k < 3; k++) {
            const double a0 = A[k], a1 = A[3 + k], a2 = A[6 + k];
#pragma omp simd
            for (size_t ii = 0; ii < ROW_BLOCK; ii++) hb[k * B + ii] -= a0 * gb[ii] + a1 * gb[B + ii] + a2 * gb[2 * B + ii];
        }
    }
    /* quadratic correction on every element: int (phi - linear phi) d(1/r)/dn
     * = -1/2 sum_k d2_k hb_k, d2_k from the fitted stencils (sums to 0 for a
     * constant phi, so alpha is not changed) */
    for (size_t t = 0; t < nb->n_tris; t++) {
        const double *restrict b0 = tbuf + 6 * t * B, *restrict b1 = b0 + B, *restrict b2 = b1 + B;
        for (int32_t s = nb->quad_start[t]; s < nb->quad_start[t + 1]; s++) {
            const double *cf = nb->quad_coef + 3 * (size_t)s;
            const double c0 = -0.5 * cf[0], c1 = -0.5 * cf[1], c2 = -0.5 * cf[2];
            double *restrict hc = hbuf + (size_t)nb->first_copy[nb->quad_node[s]] * B;
#pragma omp simd
            for (size_t ii = 0; ii < ROW_BLOCK; ii++) hc[ii] += c0 * b0[ii] + c1 * b1[ii] + c2 * b2[ii];
        }
    }
    if (flux) {
        /* per-facet flux: int q_f / r over the facets of copy j with
         * q_f = q_j (n_j . n_f) + grad_s phi_j . n_f becomes
         * q_j n_j . Gn_j + Gn_j . grad_s phi_j, Gn_j = sum_f g_f n_f */
        for (size_t j = 0; j < ncol; j++) {
            double *restrict gx = gbuf + j * B;
            const double *restrict gy = gybuf + j * B, *restrict gz = gzbuf + j * B;
            for (int32_t s = nb->grad_start[j]; s < nb->grad_start[j + 1]; s++) {
                const double *cf = nb->grad_coef + 3 * (size_t)s;
                const double c0 = cf[0], c1 = cf[1], c2 = cf[2];
                double *restrict hc = hbuf + (size_t)nb->first_copy[nb->grad_node[s]] * B;
#pragma omp simd
                for (size_t ii = 0; ii < ROW_BLOCK; ii++) hc[ii] -= c0 * gx[ii] + c1 * gy[ii] + c2 * gz[ii];
            }
            const double *nj = nb->normal + 3 * j, *sj = nb->grad_slope + 3 * j;
            const double n0 = nj[0] - sj[0], n1 = nj[1] - sj[1], n2 = nj[2] - sj[2];
#pragma omp simd
            for (size_t ii = 0; ii < ROW_BLOCK; ii++) gx[ii] = n0 * gx[ii] + n1 * gy[ii] + n2 * gz[ii];
        }
        /* curvature term of the quadratic correction: the fitted second
         * differences contain g_n times those of the surface's offset from
         * the facet, g_n = grad phi . n_f ~ mean over the corners of q_j (n_j . n_f) */
        for (size_t t = 0; t < nb->n_tris; t++) {
            const double *cv = nb->quad_curv + 3 * t;
            if (cv[0] == 0.0 && cv[1] == 0.0 && cv[2] == 0.0) continue;
            const double *restrict b0 = tbuf + 6 * t * B, *restrict b1 = b0 + B, *restrict b2 = b1 + B;
            const double *nf = cx->td[t].n;
            if (nb->curv_facet) {
                /* g_n from the per-facet flux at the corners, q_j (n_j - S_j) . n_f
                 * + (fitted grad_s phi_j) . n_f: exact for linear phi (docs/bem.md) */
                double bt[ROW_BLOCK];
#pragma omp simd
                for (size_t ii = 0; ii < ROW_BLOCK; ii++) bt[ii] = (0.5 / 3.0) * (cv[0] * b0[ii] + cv[1] * b1[ii] + cv[2] * b2[ii]);
                for (int k = 0; k < 3; k++) {
                    int32_t j = nb->tri_nodes[3 * t + k];
                    const double c = uk_vec_dot(nb->normal + 3 * (size_t)j, nf) - uk_vec_dot(nb->grad_slope + 3 * (size_t)j, nf);
                    double *restrict gq = gbuf + (size_t)j * B;
#pragma omp simd
                    for (size_t ii = 0; ii < ROW_BLOCK; ii++) gq[ii] -= c * bt[ii];
                    for (int32_t s = nb->grad_start[j]; s < nb->grad_start[j + 1]; s++) {
                        const double cs = uk_vec_dot(nb->grad_coef + 3 * (size_t)s, nf);
                        double *restrict hc = hbuf + (size_t)nb->first_copy[nb->grad_node[s]] * B;
#pragma omp simd
                        for (size_t ii = 0; ii < ROW_BLOCK; ii++) hc[ii] += cs * bt[ii];
                    }
                }
                continue;
            }
            for (int k = 0; k < 3; k++) {
                int32_t j = nb->tri_nodes[3 * t + k];
                const double c = 0.5 / 3.0 * uk_vec_dot(nb->normal + 3 * (size_t)j, nf);
                const double c0 = c * cv[0], c1 = c * cv[1], c2 = c * cv[2];
                double *restrict gq = gbuf + (size_t)j * B;
#pragma omp simd
                for (size_t ii = 0; ii < ROW_BLOCK; ii++) gq[ii] -= c0 * b0[ii] + c1 * b1[ii] + c2 * b2[ii];
            }
        }
        /* quadratic correction of q: int (q_f - linear q_f) / r = -1/2 sum_k
         * d2q_k int N_k N_k+1 / r, d2q_k from the same stencils applied to
         * q_i (n_i . n_f) of the copies on the triangle's face (the phi part on
         * curved faces went into the H bubbles above, q_correction_map) */
        for (size_t t = 0; nb->quad_qmap && t < nb->n_tris; t++) {
            if (!nb->quad_q[t]) continue;
            const double *restrict b3 = tbuf + (6 * t + 3) * B, *restrict b4 = b3 + B, *restrict b5 = b4 + B;
            const double *D = nb->quad_qmap + 18 * t + 9;
            int curved = 0;
            for (int k = 0; k < 9; k++) curved |= D[k] != 0.0;
            for (int k = 0; curved && k < 3; k++) {
                /* -g . D_e with g the mean of the corners' gradients q_j (n_j - S_j)
                 * + fitted grad_s phi_j: q to G, the fits' phi to H (sign flipped) */
                int32_t j = nb->tri_nodes[3 * t + k];
                double nj[3];
                for (int d = 0; d < 3; d++) nj[d] = nb->normal[3 * (size_t)j + d] - nb->grad_slope[3 * (size_t)j + d];
                const double c0 = uk_vec_dot(nj, D) / 6.0, c1 = uk_vec_dot(nj, D + 3) / 6.0, c2 = uk_vec_dot(nj, D + 6) / 6.0;
                double *restrict gq = gbuf + (size_t)j * B;
#pragma omp simd
                for (size_t ii = 0; ii < ROW_BLOCK; ii++) gq[ii] += c0 * b3[ii] + c1 * b4[ii] + c2 * b5[ii];
                for (int32_t sg = nb->grad_start[j]; sg < nb->grad_start[j + 1]; sg++) {
                    const double *cg = nb->grad_coef + 3 * (size_t)sg;
                    const double h0 = -uk_vec_dot(cg, D) / 6.0, h1 = -uk_vec_dot(cg, D + 3) / 6.0, h2 = -uk_vec_dot(cg, D + 6) / 6.0;
                    double *restrict hc = hbuf + (size_t)nb->first_copy[nb->grad_node[sg]] * B;
#pragma omp simd
                    for (size_t ii = 0; ii < ROW_BLOCK; ii++) hc[ii] += h0 * b3[ii] + h1 * b4[ii] + h2 * b5[ii];
                }
            }
            for (int32_t s = nb->quad_start[t]; s < nb->quad_start[t + 1]; s++) {
                const double *cf = nb->quad_coef + 3 * (size_t)s;
                const double c0 = -0.5 * cf[0], c1 = -0.5 * cf[1], c2 = -0.5 * cf[2];
                double *restrict gq = gbuf + (size_t)nb->quad_copy[s] * B;
#pragma omp simd
                for (size_t ii = 0; ii < ROW_BLOCK; ii++) gq[ii] += c0 * b3[ii] + c1 * b4[ii] + c2 * b5[ii];
            }
        }
    }
    if (cx->mode == SINK_MATRICES) {
        uk_bem_matrices *M = cx->M;
        for (size_t j = 0; j < ncol; j++) {
            memcpy(M->G + j * M->n_rows + i0, gbuf + j * B, nrow * sizeof(double));
            memcpy(M->H + j * M->n_rows + i0, hbuf + j * B, nrow * sizeof(double));
        }
        for (size_t ii = 0; ii < nrow; ii++) {
            size_t i = i0 + ii;
            M->alpha[i] = alpha[ii];
            M->H[(size_t)nb->first_copy[i] * M->n_rows + i] += alpha[ii];
        }
    } else {
        uk_bem_plan *P = cx->P;
        for (size_t j = 0; j < ncol; j++) {
            int32_t pv = P->phivar[j], qv = P->qvar[j];
            for (size_t ii = 0; ii < nrow; ii++) {
                if (nb->cont_b && nb->cont_b[i0 + ii] >= 0) continue; /* a contact row (assemble_edge_rows) */
                int r = P->row_of[i0 + ii];
                if (r < 0) {
                    drop_add(P, pv, hbuf[j * B + ii]);
                    drop_add(P, qv, -gbuf[j * B + ii]);
                    continue;
                }
                plan_add(P, r, pv, hbuf[j * B + ii]);
                plan_add(P, r, qv, -gbuf[j * B + ii]);
            }
        }
        for (size_t ii = 0; ii < nrow; ii++) {
            size_t i = i0 + ii;
            if (nb->cont_b && nb->cont_b[i] >= 0) continue;
            int r = P->row_of[i];
            if (r < 0) drop_add(P, P->phivar[nb->first_copy[i]], alpha[ii]);
            else plan_add(P, r, P->phivar[nb->first_copy[i]], alpha[ii]);
        }
    }
}

/* Edge rows: rel_cq q_b - rel_cqa q_a = sum coef phi, written as H phi - G q = 0;
 * contact rows in place of their collocation rows, L (q_a - cont_cq q_b - sum k_s phi_s) = 0
 * with k_s = grad_coef_b[s] . n_a and L a local length. */
static void assemble_edge_rows(const asm_ctx *cx)
{
    const uk_bem_nodes *nb = cx->nodes;
    for (size_t i = 0; nb->cont_b && i < nb->n_mesh_nodes; i++) {
        int32_t ja = nb->cont_a[i], jb = nb->cont_b[i];
        if (jb < 0) continue;
        const double L = sqrt(nb->weight[ja] + nb->weight[jb]);
        const double *na = nb->normal + 3 * (size_t)ja;
        if (cx->mode == SINK_MATRICES) {
            uk_bem_matrices *M = cx->M;
            for (size_t j = 0; j < M->n_cols; j++) M->G[j * M->n_rows + i] = M->H[j * M->n_rows + i] = 0.0;
            M->alpha[i] = 0.0;
            M->G[(size_t)ja * M->n_rows + i] = -L;
            M->G[(size_t)jb * M->n_rows + i] = L * nb->cont_cq[i];
            for (int32_t s = nb->grad_start[jb]; s < nb->grad_start[jb + 1]; s++)
                M->H[(size_t)nb->first_copy[nb->grad_node[s]] * M->n_rows + i] -= L * uk_vec_dot(nb->grad_coef + 3 * (size_t)s, na);
        } else {
            uk_bem_plan *P = cx->P;
            int row = P->row_of[i];
            if (row < 0) continue; /* pure Neumann has no Dirichlet copy: not reached */
            plan_add(P, row, P->qvar[ja], L);
            plan_add(P, row, P->qvar[jb], -L * nb->cont_cq[i]);
            for (int32_t s = nb->grad_start[jb]; s < nb->grad_start[jb + 1]; s++)
                plan_add(P, row, P->phivar[nb->first_copy[nb->grad_node[s]]], -L * uk_vec_dot(nb->grad_coef + 3 * (size_t)s, na));
        }
    }
    for (size_t r = 0; r < nb->n_rel; r++) {
        size_t i = nb->n_mesh_nodes + r;
        int32_t ja = nb->rel_a[r], jb = nb->rel_b[r];
        int32_t s0 = nb->rel_start[2 * r], s1 = nb->rel_start[2 * r + 2];
        if (cx->mode == SINK_MATRICES) {
            uk_bem_matrices *M = cx->M;
            for (size_t j = 0; j < M->n_cols; j++) M->G[j * M->n_rows + i] = M->H[j * M->n_rows + i] = 0.0;
            M->alpha[i] = 0.0;
            M->G[(size_t)jb * M->n_rows + i] = nb->rel_cq[r];
            M->G[(size_t)ja * M->n_rows + i] = -nb->rel_cqa[r];
            for (int32_t k = s0; k < s1; k++)
                M->H[(size_t)nb->first_copy[nb->rel_node[k]] * M->n_rows + i] += nb->rel_coef[k];
        } else {
            uk_bem_plan *P = cx->P;
            int row = P->row_of[i];
            plan_add(P, row, P->qvar[jb], -nb->rel_cq[r]);
            plan_add(P, row, P->qvar[ja], nb->rel_cqa[r]);
            for (int32_t k = s0; k < s1; k++)
                plan_add(P, row, P->phivar[nb->first_copy[nb->rel_node[k]]], nb->rel_coef[k]);
        }
    }
}

/* Doubles of assembly buffer per thread: G and H blocks, bubble moments. */
static size_t bufs_per_thread(const uk_bem_nodes *nb)
{
    return (size_t)ROW_BLOCK * ((nb->grad_start ? 4 : 2) * nb->n + 6 * nb->n_tris);
}

static void assemble(const asm_ctx *cx, double *bufs, int nthreads)
{
    const size_t nrows = cx->nodes->n_mesh_nodes;
    const size_t nblocks = (nrows + ROW_BLOCK - 1) / ROW_BLOCK;
    const size_t per = bufs_per_thread(cx->nodes);
#pragma omp parallel num_threads(nthreads)
    {
        double *gbuf = bufs + (size_t)omp_get_thread_num() * per;
        double *hbuf = gbuf + (size_t)ROW_BLOCK * cx->nodes->n;
        double *tbuf = hbuf + (size_t)ROW_BLOCK * cx->nodes->n;
        double *gybuf = tbuf + (size_t)ROW_BLOCK * 6 * cx->nodes->n_tris;
        double *gzbuf = gybuf + (size_t)ROW_BLOCK * cx->nodes->n;
        memset(tbuf, 0, 6 * cx->nodes->n_tris * ROW_BLOCK * sizeof(double));
#pragma omp for schedule(dynamic, 1)
        for (size_t blk = 0; blk < nblocks; blk++) {
            size_t i0 = blk * ROW_BLOCK;
            size_t nrow = nrows - i0 < ROW_BLOCK ? nrows - i0 : ROW_BLOCK;
            assemble_block(cx, i0, nrow, gbuf, hbuf, tbuf, gybuf, gzbuf);
        }
    }
    assemble_edge_rows(cx);
}

static int check_far_degree(int deg, uk_quad_rule *r)
{
    UK_CHECK(deg >= 1 && deg <= 5, UK_ERR_INPUT,
             "BEM options: quad_far_degree must be 1..5, got %d", deg);
    return uk_quad_triangle(deg, r);
}

void uk_bem_matrices_destroy(uk_bem_matrices **m)
{
    if (!m || !*m) return;
    free((*m)->G); free((*m)->H); free((*m)->alpha);
    free(*m);
    *m = NULL;
}

int uk_bem_matrices_create(const uk_mesh *mesh, const uk_bem_nodes *nodes,
                           const uk_bem_options *opt_in, uk_bem_matrices **out)
{
    int status = UK_OK;
    uk_bem_matrices *M = NULL;
    tri_data *td = NULL;
    double *bufs = NULL;
    uk_bem_options opt;
    if (opt_in) opt = *opt_in; else uk_bem_options_default(&opt);
    UK_CHECK(out && mesh && nodes && mesh->n_tris == nodes->n_tris && mesh->n_nodes == nodes->n_mesh_nodes,
             UK_ERR_INPUT, "BEM matrices: the mesh does not match the BEM nodes");
    *out = NULL;
    asm_ctx cx = {SINK_MATRICES, mesh, nodes, NULL, opt.quad_far_degree, {0}, NULL, NULL};
    UK_CALL(check_far_degree(opt.quad_far_degree, &cx.rfar));
    int nthreads = omp_get_max_threads();
    UK_CHECK_GOTO((M = calloc(1, sizeof *M)) && (td = malloc(mesh->n_tris * sizeof *td)) &&
                  (bufs = malloc((size_t)nthreads * bufs_per_thread(nodes) * sizeof(double))),
                  UK_ERR_NOMEM, "BEM matrices: out of memory");
    M->n_rows = nodes->n_coll;
    M->n_cols = nodes->n;
    UK_CHECK_GOTO((M->G = big_alloc(M->n_rows * M->n_cols * sizeof(double))) &&
                  (M->H = big_alloc(M->n_rows * M->n_cols * sizeof(double))) &&
                  (M->alpha = malloc(M->n_rows * sizeof(double))),
                  UK_ERR_NOMEM, "BEM matrices: out of memory for %zu x %zu matrices", M->n_rows, M->n_cols);
    tri_data_fill(mesh, &cx.rfar, td);
    cx.td = td;
    cx.M = M;
    assemble(&cx, bufs, nthreads);
    *out = M;
    M = NULL;
cleanup:
    free(td);
    free(bufs);
    uk_bem_matrices_destroy(&M);
    return status;
}

/* ---------------------------------------------------------------------- plan */

void uk_bem_plan_destroy(uk_bem_plan **plan)
{
    if (!plan || !*plan) return;
    uk_bem_plan *P = *plan;
    uk_bem_nodes_destroy(&P->nodes);
    free(P->row_of); free(P->phivar); free(P->qvar); free(P->ksrc); free(P->kkind);
    free(P->A); free(P->B); free(P->ipiv); free(P->y); free(P->x); free(P->td); free(P->bufs);
    free(P->drop_a); free(P->drop_b); free(P->z); free(P->Yd); free(P->Rd);
    free(P);
    *plan = NULL;
}

/* Assemble A and B: from the influence integrals, or (M != NULL) by routing
 * the collocation rows of precomputed matrices over the same node layout;
 * then factor. */
static int plan_factor_with(uk_bem_plan *P, const uk_mesh *mesh, const uk_bem_matrices *M)
{
    asm_ctx cx = {SINK_PLAN, mesh, P->nodes, P->td, P->opt.quad_far_degree, {0}, NULL, P};
    UK_CALL(check_far_degree(P->opt.quad_far_degree, &cx.rfar));
    double t0 = omp_get_wtime();
    par_zero(P->A, (size_t)P->nu * P->nu, P->nthreads);
    par_zero(P->B, (size_t)P->nu * P->nk, P->nthreads);
    memset(P->drop_a, 0, (size_t)(P->nu + 1) * sizeof(double));
    memset(P->drop_b, 0, (size_t)(P->nk + 1) * sizeof(double));
    if (M) {
        const uk_bem_nodes *nb = P->nodes;
        /* threads take ranges of rows (distinct rows of A and B: no races) */
#pragma omp parallel num_threads(P->nthreads)
        {
        int nt = omp_get_num_threads(), id = omp_get_thread_num();
        size_t ilo = nb->n_mesh_nodes * (size_t)id / (size_t)nt, ihi = nb->n_mesh_nodes * (size_t)(id + 1) / (size_t)nt;
        for (size_t j = 0; j < nb->n; j++) {
            const double *Hj = M->H + j * M->n_rows, *Gj = M->G + j * M->n_rows;
            int32_t pv = P->phivar[j], qv = P->qvar[j];
            for (size_t i = ilo; i < ihi; i++) {
                if (nb->cont_b && nb->cont_b[i] >= 0) continue; /* a contact row (assemble_edge_rows) */
                int r = P->row_of[i];
                if (r < 0) {
                    drop_add(P, pv, Hj[i]);
                    drop_add(P, qv, -Gj[i]);
                } else {
                    plan_add(P, r, pv, Hj[i]);
                    plan_add(P, r, qv, -Gj[i]);
                }
            }
        }
        }
        assemble_edge_rows(&cx);
    } else {
        tri_data_fill(mesh, &cx.rfar, P->td);
        assemble(&cx, P->bufs, P->nthreads);
    }
    double t1 = omp_get_wtime();
    P->stats.assembly_s = t1 - t0;
    double anorm = uk_dense_norm1(P->nu, P->nu, P->A, P->nu);
    UK_CHECK(isfinite(anorm), UK_ERR_NUMERIC, "BEM: the system matrix has non-finite entries");
    int st = uk_dense_lu_factor(P->nu, P->A, P->nu, P->ipiv);
    if (st != UK_OK) return uk_error_prefix("BEM system (%d unknowns)", P->nu);
    P->stats.factor_s = omp_get_wtime() - t1;
    UK_CALL(uk_dense_lu_rcond(P->nu, P->A, P->nu, anorm, &P->stats.rcond));
    UK_CHECK(P->stats.rcond > 1e-13, UK_ERR_NUMERIC,
             "BEM system (%d unknowns) is numerically singular (reciprocal condition %.3g): "
             "check the mesh and the boundary conditions", P->nu, P->stats.rcond);
    if (P->pure_neumann) {
        /* response of the solution and of the dropped equation to q -> q - 1 */
        for (int k = 0; k < P->nk; k++) P->y[k] = P->kkind[k] ? 1.0 : 0.0;
        uk_dense_gemv(P->nu, P->nk, 1.0, P->B, P->nu, P->y, 0.0, P->z);
        UK_CALL(uk_dense_lu_solve(P->nu, 1, P->A, P->nu, P->ipiv, P->z, P->nu));
        double s = 0.0;
        for (int k = 0; k < P->nu; k++) s += P->drop_a[k] * P->z[k];
        for (int k = 0; k < P->nk; k++) s -= P->drop_b[k] * P->y[k];
        P->drop_s = s;
        UK_CHECK(fabs(s) > 0.0 && isfinite(s), UK_ERR_NUMERIC,
                 "BEM: pure Neumann plan cannot enforce compatibility (the dropped equation does not "
                 "depend on a shift of q)");
    }
    return UK_OK;
}

static int plan_factor(uk_bem_plan *P, const uk_mesh *mesh) { return plan_factor_with(P, mesh, NULL); }

int uk_bem_nodes_same_layout(const uk_bem_nodes *a, const uk_bem_nodes *b)
{
    if (!a || !b || a->n != b->n || a->n_mesh_nodes != b->n_mesh_nodes || a->n_tris != b->n_tris) return 0;
    if (!a->quad_q != !b->quad_q || (a->quad_q && memcmp(a->quad_q, b->quad_q, a->n_tris))) return 0;
    return !memcmp(a->tri_nodes, b->tri_nodes, 3 * a->n_tris * sizeof(int32_t)) &&
           !memcmp(a->first_copy, b->first_copy, a->n_mesh_nodes * sizeof(int32_t));
}

static int plan_create_impl(const uk_mesh *mesh, const uk_bc bc[UK_TAG_COUNT],
                            const uk_bem_options *opt_in, const uk_bem_nodes *Mnodes,
                            const uk_bem_matrices *M, int deferred, uk_bem_plan **out);

int uk_bem_plan_create(const uk_mesh *mesh, const uk_bc bc[UK_TAG_COUNT],
                       const uk_bem_options *opt_in, uk_bem_plan **out)
{
    return plan_create_impl(mesh, bc, opt_in, NULL, NULL, 0, out);
}

int uk_bem_plan_create_deferred(const uk_mesh *mesh, const uk_bc bc[UK_TAG_COUNT],
                                const uk_bem_options *opt_in, uk_bem_plan **out)
{
    return plan_create_impl(mesh, bc, opt_in, NULL, NULL, 1, out);
}

int uk_bem_plan_create_from_matrices(const uk_mesh *mesh, const uk_bc bc[UK_TAG_COUNT],
                                     const uk_bem_options *opt, const uk_bem_nodes *Mnodes,
                                     const uk_bem_matrices *M, uk_bem_plan **out)
{
    UK_CHECK(Mnodes && M && M->n_cols == Mnodes->n && M->n_rows == Mnodes->n_coll, UK_ERR_INPUT,
             "BEM plan: the influence matrices do not match their BEM nodes");
    return plan_create_impl(mesh, bc, opt, Mnodes, M, 0, out);
}

static int plan_create_impl(const uk_mesh *mesh, const uk_bc bc[UK_TAG_COUNT],
                            const uk_bem_options *opt_in, const uk_bem_nodes *Mnodes,
                            const uk_bem_matrices *M, int deferred, uk_bem_plan **out)
{
    int status = UK_OK;
    uk_bem_plan *P = NULL;
    UK_CHECK(out != NULL && bc != NULL, UK_ERR_INPUT, "BEM plan: out or bc is NULL");
    *out = NULL;
    UK_CHECK_GOTO(P = calloc(1, sizeof *P), UK_ERR_NOMEM, "BEM plan: out of memory");
    if (opt_in) P->opt = *opt_in;
    else {
        uk_bem_options_default(&P->opt);
        UK_CALL_GOTO(uk_bem_options_env(&P->opt));
    }
    memcpy(P->bc, bc, sizeof P->bc);
    UK_CALL_GOTO(uk_bem_nodes_create(mesh, bc, &P->opt, &P->nodes));
    uk_bem_nodes *nb = P->nodes;
    if (M)
        UK_CHECK_GOTO(uk_bem_nodes_same_layout(nb, Mnodes), UK_ERR_INPUT,
                      "BEM plan: these conditions split the mesh nodes differently from the nodes "
                      "the influence matrices were assembled on (use uk_bem_plan_create)");
    const size_t n = nb->n, nc = nb->n_coll, nn = nb->n_mesh_nodes;
    P->pure_neumann = 1;
    for (size_t j = 0; j < n; j++)
        if (nb->dirichlet[j]) P->pure_neumann = 0;
    P->fixed_node = -1;
    P->dropped_row = -1;
    if (P->pure_neumann) {
        long f = P->opt.fixed_node < 0 ? 0 : P->opt.fixed_node;
        UK_CHECK_GOTO((size_t)f < n, UK_ERR_INPUT,
                      "BEM plan: fixed_node %ld is out of range (0..%zu)", f, n - 1);
        P->fixed_node = f;
        P->dropped_row = nb->mesh_node[f];
    }
    UK_CHECK_GOTO((P->row_of = malloc(nc * sizeof(int32_t))) && (P->phivar = malloc(n * sizeof(int32_t))) &&
                  (P->qvar = malloc(n * sizeof(int32_t))) && (P->ksrc = malloc(2 * n * sizeof(int32_t))) &&
                  (P->kkind = malloc(2 * n)),
                  UK_ERR_NOMEM, "BEM plan: out of memory");
    int nu = 0, nk = 0, rows = 0;
    for (size_t i = 0; i < nc; i++) P->row_of[i] = (int32_t)i == P->dropped_row ? -1 : rows++;
    for (size_t m = 0; m < nn; m++) {
        int32_t c0 = nb->first_copy[m], nc_m = nb->n_copies[m];
        int32_t firstd = -1;
        for (int32_t j = c0; j < c0 + nc_m; j++)
            if (nb->dirichlet[j] && firstd < 0) firstd = j;
        int32_t pv;
        if (firstd >= 0 || (int32_t)m == P->dropped_row) {
            int32_t src = firstd >= 0 ? firstd : (int32_t)P->fixed_node;
            P->ksrc[nk] = src;
            P->kkind[nk] = 0;
            pv = -1 - nk++;
        } else {
            pv = nu++;
        }
        for (int32_t j = c0; j < c0 + nc_m; j++) {
            P->phivar[j] = pv;
            if (nb->dirichlet[j]) {
                P->qvar[j] = nu++;
            } else {
                P->ksrc[nk] = j;
                P->kkind[nk] = 1;
                P->qvar[j] = -1 - nk++;
            }
        }
    }
    UK_CHECK_GOTO(nu == rows, UK_ERR_NUMERIC,
                  "BEM plan: %d unknowns for %d equations (internal error in the multiple-node count)", nu, rows);
    P->nu = nu;
    P->nk = nk;
    P->nthreads = omp_get_max_threads();
    P->deferred = deferred;
    UK_CHECK_GOTO((deferred || ((P->A = big_alloc((size_t)nu * nu * sizeof(double))) &&
                                (P->B = big_alloc((size_t)nu * (nk > 0 ? nk : 1) * sizeof(double))))) &&
                  (P->ipiv = malloc((size_t)nu * sizeof(int))) && (P->y = malloc((size_t)(nk > 0 ? nk : 1) * sizeof(double))) &&
                  (P->x = malloc((size_t)nu * sizeof(double))) && (P->td = malloc(nb->n_tris * sizeof(tri_data))) &&
                  (P->bufs = malloc((size_t)P->nthreads * bufs_per_thread(nb) * sizeof(double))) &&
                  (P->drop_a = malloc((size_t)(nu + 1) * sizeof(double))) &&
                  (P->drop_b = malloc((size_t)(nk + 1) * sizeof(double))) &&
                  (P->z = malloc((size_t)(nu + 1) * sizeof(double))),
                  UK_ERR_NOMEM, "BEM plan: out of memory for a %d x %d system", nu, nu);
    if (!deferred) UK_CALL_GOTO(plan_factor_with(P, mesh, M));
    *out = P;
    P = NULL;
cleanup:
    uk_bem_plan_destroy(&P);
    return status;
}

int uk_bem_plan_update(uk_bem_plan *plan, const uk_mesh *mesh)
{
    UK_CHECK(plan != NULL, UK_ERR_INPUT, "BEM plan update: plan is NULL");
    UK_CHECK(!plan->deferred, UK_ERR_INPUT, "BEM plan update: a deferred plan has no matrices (use uk_bem_plan_solve_direct)");
    UK_CALL(uk_bem_nodes_update(plan->nodes, mesh));
    return plan_factor(plan, mesh);
}

/* ------------------------------------------------------------ direct solves */

static size_t direct_cols(const uk_bem_plan *P, size_t nrhs) { return nrhs + (P->pure_neumann ? 1 : 0); }

double uk_bem_direct_bytes(const uk_bem_plan *P, size_t nrhs)
{
    const double nu = P->nu, nk = P->nk, c = (double)direct_cols(P, nrhs);
    const uk_bem_nodes *nb = P->nodes;
    double b = 8.0 * nu * nu               /* A */
               + 4.0 * nu * (nu + c)       /* dsgesv's single-precision copy */
               + 8.0 * c * (3.0 * nu + nk) /* B y, X, dsgesv work, data */
               + 8.0 * (double)P->nthreads * (double)bufs_per_thread(nb)
               + (double)nb->n_tris * sizeof(tri_data);
    return b;
}

int uk_bem_plan_solve_direct(uk_bem_plan *P, const uk_mesh *mesh, size_t nrhs, double *phi, double *q)
{
    int status = UK_OK;
    double *X = NULL;
    UK_CHECK(P && mesh && phi && q, UK_ERR_INPUT, "BEM direct solve: plan, mesh, phi or q is NULL");
    UK_CHECK(P->deferred, UK_ERR_INPUT, "BEM direct solve: the plan was not created by uk_bem_plan_create_deferred");
    UK_CHECK(mesh->n_tris == P->nodes->n_tris && mesh->n_nodes == P->nodes->n_mesh_nodes, UK_ERR_INPUT,
             "BEM direct solve: the mesh does not match the plan");
    if (nrhs == 0) return UK_OK;
    const uk_bem_nodes *nb = P->nodes;
    const size_t n = nb->n, nu = (size_t)P->nu, nk = (size_t)P->nk, nc = direct_cols(P, nrhs);
    asm_ctx cx = {SINK_PLAN, mesh, P->nodes, P->td, P->opt.quad_far_degree, {0}, NULL, P};
    UK_CALL(check_far_degree(P->opt.quad_far_degree, &cx.rfar));
    P->nrhs_d = (int)nc;
    UK_CHECK_GOTO((P->A = big_alloc(nu * nu * sizeof(double))) && (P->Yd = malloc(nc * (nk + 1) * sizeof(double))) &&
                  (P->Rd = malloc(nc * nu * sizeof(double))) && (X = malloc(nc * nu * sizeof(double))),
                  UK_ERR_NOMEM, "BEM direct solve: out of memory for a %zu x %zu system (%.1f GB)", nu, nu,
                  uk_bem_direct_bytes(P, nrhs) * 1e-9);
    for (size_t r = 0; r < nrhs; r++)
        for (size_t k = 0; k < nk; k++) {
            const size_t j = (size_t)P->ksrc[k];
            double v = P->kkind[k] ? q[r * n + j] : phi[r * n + j];
            UK_CHECK_GOTO(isfinite(v), UK_ERR_INPUT, "BEM direct solve: %s at BEM node %zu (data set %zu) is not finite",
                          P->kkind[k] ? "q" : "phi", j, r);
            P->Yd[r * nk + k] = v;
        }
    if (P->pure_neumann) /* the response to a unit shift of q (compatibility) */
        for (size_t k = 0; k < nk; k++) P->Yd[nrhs * nk + k] = P->kkind[k] ? 1.0 : 0.0;
    double t0 = omp_get_wtime();
    par_zero(P->A, nu * nu, P->nthreads);
    memset(P->Rd, 0, nc * nu * sizeof(double));
    memset(P->drop_a, 0, (nu + 1) * sizeof(double));
    memset(P->drop_b, 0, (nk + 1) * sizeof(double));
    tri_data_fill(mesh, &cx.rfar, P->td);
    assemble(&cx, P->bufs, P->nthreads);
    double t1 = omp_get_wtime();
    P->stats.assembly_s = t1 - t0;
    P->stats.rcond = NAN;
    int iter = 0;
    UK_CALL_GOTO(uk_dense_solve_mixed((int)nu, (int)nc, P->A, (int)nu, P->ipiv, P->Rd, (int)nu, X, (int)nu, &iter));
    P->stats.factor_s = omp_get_wtime() - t1;
    P->stats.mixed_iter = iter;
    for (size_t r = 0; r < nrhs; r++) {
        double *x = X + r * nu, *y = P->Yd + r * nk;
        if (P->pure_neumann) {
            const double *z = X + nrhs * nu, *ys = P->Yd + nrhs * nk;
            double s = 0.0, res = 0.0;
            for (size_t k = 0; k < nu; k++) { s += P->drop_a[k] * z[k]; res += P->drop_a[k] * x[k]; }
            for (size_t k = 0; k < nk; k++) { s -= P->drop_b[k] * ys[k]; res -= P->drop_b[k] * y[k]; }
            UK_CHECK_GOTO(fabs(s) > 0.0 && isfinite(s), UK_ERR_NUMERIC,
                          "BEM: pure Neumann problem cannot enforce compatibility (the dropped equation does not "
                          "depend on a shift of q)");
            double c = res / s;
            for (size_t k = 0; k < nu; k++) x[k] -= c * z[k];
            for (size_t k = 0; k < nk; k++)
                if (P->kkind[k]) y[k] -= c;
            P->stats.q_shift = c;
        }
        for (size_t j = 0; j < n; j++) {
            int32_t pv = P->phivar[j], qv = P->qvar[j];
            phi[r * n + j] = pv >= 0 ? x[pv] : y[-1 - pv];
            q[r * n + j] = qv >= 0 ? x[qv] : y[-1 - qv];
        }
    }
cleanup:
    free(P->A); free(P->Yd); free(P->Rd); free(X);
    P->A = P->Yd = P->Rd = NULL;
    P->nrhs_d = 0;
    return status;
}

const uk_bem_nodes *uk_bem_plan_nodes(const uk_bem_plan *plan) { return plan->nodes; }
int uk_bem_plan_pure_neumann(const uk_bem_plan *plan) { return plan->pure_neumann; }
long uk_bem_plan_fixed_node(const uk_bem_plan *plan) { return plan->fixed_node; }
const uk_bem_stats *uk_bem_plan_stats(const uk_bem_plan *plan) { return &plan->stats; }

int uk_bem_flux(const uk_bem_nodes *b, const uk_mesh *mesh, const double *q, int tag, double *flux, double *scale)
{
    UK_CHECK(b && mesh && q && mesh->n_tris == b->n_tris, UK_ERR_INPUT, "BEM flux: nodes, mesh or q missing");
    double fl = 0.0, sc = 0.0;
    for (size_t t = 0; t < b->n_tris; t++) {
        if (tag >= 0 && (!mesh->tags || mesh->tags[t] != tag)) continue;
        const int32_t *tv = mesh->tris + 3 * t, *tc = b->tri_nodes + 3 * t;
        double n[3], A, hm;
        tri_geometry(mesh->nodes + 3 * (size_t)tv[0], mesh->nodes + 3 * (size_t)tv[1], mesh->nodes + 3 * (size_t)tv[2],
                     n, &A, &hm);
        for (int k = 0; k < 3; k++) {
            fl += A / 3.0 * q[tc[k]];
            sc += A / 3.0 * fabs(q[tc[k]]);
        }
        /* the q correction's bubbles: int N_k N_k+1 = A / 12 each */
        for (int32_t s = b->quad_q && b->quad_q[t] ? b->quad_start[t] : 0; b->quad_q && b->quad_q[t] && s < b->quad_start[t + 1]; s++) {
            const double *cf = b->quad_coef + 3 * (size_t)s;
            fl -= A / 24.0 * (cf[0] + cf[1] + cf[2]) * q[b->quad_copy[s]];
        }
    }
    if (flux) *flux = fl;
    if (scale) *scale = sc;
    return UK_OK;
}

int uk_bem_plan_solve(uk_bem_plan *P, double *phi, double *q)
{
    UK_CHECK(P && phi && q, UK_ERR_INPUT, "BEM solve: plan, phi or q is NULL");
    UK_CHECK(!P->deferred, UK_ERR_INPUT, "BEM solve: a deferred plan solves with uk_bem_plan_solve_direct");
    const uk_bem_nodes *nb = P->nodes;
    if (P->pure_neumann) {
        double flux = 0.0, scale = 0.0;
        for (size_t j = 0; j < nb->n; j++) {
            flux += nb->weight[j] * q[j];
            scale += nb->weight[j] * fabs(q[j]);
        }
        P->stats.flux = flux;
        P->stats.flux_scale = scale;
    }
    for (int k = 0; k < P->nk; k++) {
        double v = P->kkind[k] ? q[P->ksrc[k]] : phi[P->ksrc[k]];
        UK_CHECK(isfinite(v), UK_ERR_INPUT, "BEM solve: %s at BEM node %d is not finite",
                 P->kkind[k] ? "q" : "phi", (int)P->ksrc[k]);
        P->y[k] = v;
    }
    uk_dense_gemv(P->nu, P->nk, 1.0, P->B, P->nu, P->y, 0.0, P->x);
    UK_CALL(uk_dense_lu_solve(P->nu, 1, P->A, P->nu, P->ipiv, P->x, P->nu));
    if (P->pure_neumann) {
        /* make the dropped equation hold: q -> q - c (discrete compatibility) */
        double res = 0.0;
        for (int k = 0; k < P->nu; k++) res += P->drop_a[k] * P->x[k];
        for (int k = 0; k < P->nk; k++) res -= P->drop_b[k] * P->y[k];
        double c = res / P->drop_s;
        for (int k = 0; k < P->nu; k++) P->x[k] -= c * P->z[k];
        for (int k = 0; k < P->nk; k++)
            if (P->kkind[k]) P->y[k] -= c;
        P->stats.q_shift = c;
    }
    for (size_t j = 0; j < nb->n; j++) {
        int32_t pv = P->phivar[j], qv = P->qvar[j];
        phi[j] = pv >= 0 ? P->x[pv] : P->y[-1 - pv];
        q[j] = qv >= 0 ? P->x[qv] : P->y[-1 - qv];
    }
    return UK_OK;
}

int uk_bem_plan_solve_many(uk_bem_plan *P, size_t nrhs, double *phi, double *q)
{
    UK_CHECK(P && phi && q, UK_ERR_INPUT, "BEM solve: plan, phi or q is NULL");
    UK_CHECK(!P->pure_neumann, UK_ERR_INPUT, "BEM solve_many: pure Neumann problems take one right-hand side at a time");
    UK_CHECK(!P->deferred, UK_ERR_INPUT, "BEM solve: a deferred plan solves with uk_bem_plan_solve_direct");
    const uk_bem_nodes *nb = P->nodes;
    const size_t n = nb->n, nk = (size_t)P->nk, nu = (size_t)P->nu;
    if (nrhs == 0) return UK_OK;
    double *Y = malloc(nk * nrhs * sizeof *Y), *X = malloc(nu * nrhs * sizeof *X);
    if (!Y || !X) {
        free(Y);
        free(X);
        return UK_ERROR(UK_ERR_NOMEM, "BEM solve_many: out of memory for %zu right-hand sides", nrhs);
    }
    for (size_t r = 0; r < nrhs; r++)
        for (size_t k = 0; k < nk; k++)
            Y[r * nk + k] = P->kkind[k] ? q[r * n + (size_t)P->ksrc[k]] : phi[r * n + (size_t)P->ksrc[k]];
    /* X = B Y, then A X = B Y in one factorised solve (level-3 BLAS) */
    uk_dense_gemm((int)nu, (int)nrhs, (int)nk, 1.0, P->B, (int)nu, Y, (int)nk, 0.0, X, (int)nu);
    int status = uk_dense_lu_solve((int)nu, (int)nrhs, P->A, (int)nu, P->ipiv, X, (int)nu);
    if (status == UK_OK) {
        for (size_t r = 0; r < nrhs; r++)
            for (size_t j = 0; j < n; j++) {
                int32_t pv = P->phivar[j], qv = P->qvar[j];
                phi[r * n + j] = pv >= 0 ? X[r * nu + (size_t)pv] : Y[r * nk + (size_t)(-1 - pv)];
                q[r * n + j] = qv >= 0 ? X[r * nu + (size_t)qv] : Y[r * nk + (size_t)(-1 - qv)];
            }
    }
    free(Y);
    free(X);
    return status;
}
