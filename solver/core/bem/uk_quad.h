/* uk_quad — quadrature rules on triangles and intervals.
 *
 * Triangle rules are symmetric, positive-weight rules given in barycentric
 * coordinates (l1, l2, l3) with weights that sum to 1: the integral of f over
 * a triangle of area A is A * sum_k w_k f(x(l_k)).  The stored rules are
 * those of Dunavant (1985), degrees 1, 2, 4, 5, 6 and 8 (1, 3, 6, 7, 12, 16
 * points); the degree-5 rule is Radon's 7-point rule written in closed form.
 * Rules of any degree are available as collapsed (Duffy / Stroud conical)
 * Gauss products, used for reference integrals.  See docs/bem.md.
 */
#ifndef UK_QUAD_H
#define UK_QUAD_H

#include <stddef.h>

#define UK_QUAD_MAX_POINTS 16  /* largest stored triangle rule */
#define UK_QUAD_MAX_DEGREE 8   /* highest degree of a stored triangle rule */

typedef struct {
    int degree;              /* polynomials up to this total degree are exact */
    int n;                   /* number of points */
    const double (*l)[3];    /* [n][3] barycentric coordinates */
    const double *w;         /* [n] weights, summing to 1 */
} uk_quad_rule;

/* The stored rule of smallest degree >= `degree` (1..8).  UK_ERR_INPUT
 * outside that range. */
int uk_quad_triangle(int degree, uk_quad_rule *rule);

/* Gauss-Legendre rule with n points (1..128) on [0, 1]: weights sum to 1,
 * exact for polynomials of degree 2n-1.  x and w have room for n values. */
int uk_quad_gauss_legendre(int n, double *x, double *w);

/* Collapsed (Duffy) product rule with n x n points on the triangle, exact for
 * polynomials of degree 2n-2: l is [n*n][3], w is [n*n] (sum 1). The
 * collapse is at vertex 1 (l1 = 1 at the collapsed edge). n in 1..128. */
int uk_quad_triangle_collapsed(int n, double *l, double *w);

#endif
