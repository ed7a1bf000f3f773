/* BEM kernel: influence integrals of one flat triangle with linear shape
 * functions and edge bubbles, for p at a vertex (analytic), inside it, near
 * it (adaptive subdivision) and far (Gauss rules).  docs/bem.md, "Quadrature". */
#include "uk_bem_impl.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "uk_quad.h"
#include "uk_vec.h"

#define MAX_LEVEL 24 /* subdivision depth limit (h / 2^24: points 1e-7 h off an element) */

/* Squared distance from p to triangle abc (Ericson, Real-Time Collision Detection, 5.1.5). */
double uk_bem_tri_dist2(const double *p, const double *a, const double *b, const double *c)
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


/* Analytic G for p at vertex v0 of the flat triangle (v0, v1, v2) of area A.
 * Duffy map x = v0 + u e1 + u v e2 (e1 = v1 - v0, e2 = v2 - v1) turns
 * int N_k / r dA into A * {I0, I0 - I1, I1} with I0 = int_0^1 dv / rho(v),
 * I1 = int_0^1 v dv / rho(v), rho(v) = |e1 + v e2| (docs/bem.md). */
/* The Duffy-map integrals shared by uk_bem_g_vertex and uk_bem_gb_vertex: rho(v)^2 = a + b v + c v^2,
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

void uk_bem_g_vertex(const double *v0, const double *v1, const double *v2, double A, double g[3])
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
void uk_bem_gb_vertex(const double *v0, const double *v1, const double *v2, double A, double gb[3])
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

void uk_bem_tri_geometry(const double *a, const double *b, const double *c, double n[3],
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
double uk_bem_element_regular(const double *p, const double *a, const double *b, const double *c,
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
        double ratio = sqrt(uk_bem_tri_dist2(p, y[0], y[1], y[2])) / hs;
        if (level == 0) ratio0 = ratio;
        const uk_quad_rule *rule = NULL;
        if (ratio >= uk_bem_ratio_far(far_degree)) rule = &rfar;
        else if (ratio >= UK_BEM_RATIO_MID) rule = &r4;
        else if (ratio >= UK_BEM_RATIO_NEAR || level >= MAX_LEVEL) rule = &r8;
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
    uk_bem_tri_geometry(a, b, c, n, &A, &hmax);
    if (vertex >= 0 && vertex <= 2) {
        const double *V[3] = {a, b, c};
        double gg[3];
        uk_bem_g_vertex(V[vertex], V[(vertex + 1) % 3], V[(vertex + 2) % 3], A, gg);
        for (int k = 0; k < 3; k++) {
            g[(vertex + k) % 3] = gg[k];
            h[k] = 0.0; /* p lies in the element's plane: (x - p).n = 0 */
        }
        return;
    }
    uk_bem_element_regular(p, a, b, c, n, A, hmax, far_degree, g, h, NULL);
}

void uk_bem_element_inside(const double p[3], const double a[3], const double b[3],
                           const double c[3], const double bary[3], double g[3], double h[3])
{
    const double *V[3] = {a, b, c};
    for (int k = 0; k < 3; k++) g[k] = h[k] = 0.0;
    double n[3], A, hmax;
    uk_bem_tri_geometry(a, b, c, n, &A, &hmax);
    for (int s = 0; s < 3; s++) {
        int i1 = s, i2 = (s + 1) % 3;
        double ns[3], As, hs, gs[3];
        uk_bem_tri_geometry(p, V[i1], V[i2], ns, &As, &hs);
        if (!(As > 1e-14 * A)) continue; /* p on this edge: no area */
        uk_bem_g_vertex(p, V[i1], V[i2], As, gs);
        /* parent shape functions on the sub-triangle: N_k = bary_k M0 + [k==i1] M1 + [k==i2] M2 */
        for (int k = 0; k < 3; k++) g[k] += bary[k] * gs[0];
        g[i1] += gs[1];
        g[i2] += gs[2];
    }
}

