/* uk_fit — weighted least squares in a local tangent frame: the one engine
 * under the BEM's surface fits (uk_bem_fits.c: gradients, second differences)
 * and the nonlinear surface's node fits (liquid/uk_mel_geom.c).
 *
 * A fit builds the normal matrix N = sum_i w_i b_i b_i^T of its basis b at
 * stencil points (u, v) in the frame of uk_fit_frame, with the weight of
 * uk_fit_weight, and solves with uk_fit_solve.  A fit that cannot be solved
 * is an error UK_ERR_NUMERIC (uk_fit_singular).  Which model (basis) a caller
 * tries and when it trusts a richer one stays the caller's choice.
 */
#ifndef UK_FIT_H
#define UK_FIT_H

/* An orthonormal frame (s, t) of the plane normal to the unit vector n
 * (n, s, t right-handed). */
void uk_fit_frame(const double n[3], double s[3], double t[3]);

/* Weight of a stencil point at (u, v) (in the caller's length unit):
 * 1 / (1 + c (u^2 + v^2)), favouring the points near the fit's centre.
 * c = 1 sums the squares left to right, any other c scales their sum: each
 * caller's fits come out bit for bit as tuned (docs/bem.md). */
static inline double uk_fit_weight(double c, double u, double v)
{
    if (c == 1.0) return 1.0 / (1.0 + u * u + v * v);
    return 1.0 / (1.0 + c * (u * u + v * v));
}

/* N += w b b^T for the nb-term basis b (N row-major nb x nb). */
void uk_fit_accumulate(int nb, double *N, double w, const double *b);

/* Solve the k x k system m y = rhs in place (Gaussian elimination with
 * partial pivoting; m is destroyed).  The conditioning guard: 0 (singular)
 * when a pivot is not above tol times the largest diagonal entry of m;
 * else 1 and y in rhs. */
int uk_fit_solve(int k, double *m, double *rhs, double tol);

/* The error of a fit that could not be solved: UK_ERR_NUMERIC with a message
 * naming who fitted (e.g. "BEM") and the node ("mesh node 12"). */
int uk_fit_singular(const char *who, const char *node_kind, long node);

#endif
