/* BEM surface fits through the least-squares engine uk_fit: surface
 * gradients (edge rows, per-facet flux), second differences along the
 * edges (quadratic correction) and the q correction's curved-face terms.
 * docs/bem.md, "Curved faces". */
#include "uk_bem_impl.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "uk_error.h"
#include "uk_fit.h"
#include "uk_vec.h"

/* Pivot tolerances of uk_fit_solve per fit.  A gradient fit that fails falls
 * back to a poorer model (quadratic to linear, richer to quadratic); a
 * second-difference fit that fails leaves its element linear, so it is
 * refused earlier, before coefficients grow large; the 3 x 3 edge system of
 * q_correction_map is singular only for a degenerate triangle.  The values
 * decide which fits exist on the shipped meshes: see docs/bem.md before
 * changing one. */
#define TOL_GRADIENT 1e-10
#define TOL_SECOND_DIFF 1e-8
#define TOL_EDGES 1e-12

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
        double wt = uk_fit_weight(UK_BEM_FIT_SCALE, u, v);
        uk_fit_accumulate(nb, N, wt, bf);
    }
    double N2[144];
    memcpy(N2, N, sizeof N);
    y1[1] = 1.0;
    y2[2] = 1.0;
    if (!uk_fit_solve(nb, N, y1, TOL_GRADIENT) || !uk_fit_solve(nb, N2, y2, TOL_GRADIENT)) return 0;
    *amp = 0.0;
    for (int i = 0; i < k; i++) {
        double r[3];
        uk_vec_sub(mesh->nodes + 3 * (size_t)nodes[i], xm, r);
        double u = uk_vec_dot(r, s) / hs, v = uk_vec_dot(r, t) / hs;
        fit_basis(mode, u, v, uk_vec_dot(r, nf) / (hs * wmax), bf);
        double a1 = 0, a2 = 0;
        for (int a = 0; a < nb; a++) { a1 += y1[a] * bf[a]; a2 += y2[a] * bf[a]; }
        double wt = uk_fit_weight(UK_BEM_FIT_SCALE, u, v);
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
int uk_bem_fit_gradient_dirs(const uk_mesh *mesh, int32_t m, const double *nf, const int32_t *nodes,
                             int k, const double *dirs, int ndir, int stride, double factor,
                             double *coef, int *curved, int k2, int *mode_out)
{
    double s[3], t[3];
    uk_fit_frame(nf, s, t);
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
int uk_bem_fit_gradient(const uk_mesh *mesh, int32_t m, const double *nf, const int32_t *nodes,
                        int k, const double *no, double factor, double *coef, int *curved, int k2,
                        int *mode)
{
    if (uk_bem_fit_gradient_dirs(mesh, m, nf, nodes, k, no, 1, 1, factor, coef, curved, k2, mode)) return UK_OK;
    return uk_fit_singular("BEM", "mesh node", (long)m);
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
    return uk_fit_weight(UK_BEM_FIT_SCALE, u, v);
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
        uk_fit_accumulate(nbf, N, wt, bf);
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
        if (!uk_fit_solve(nbf, M, z[e], TOL_SECOND_DIFF)) return 0;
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
int uk_bem_fit_second_differences(const uk_mesh *mesh, int32_t t, const int32_t *nodes, int k,
                                  double *coef, double *curv, int *curved)
{
    const int32_t *tv = mesh->tris + 3 * (size_t)t;
    const double *V[3] = {mesh->nodes + 3 * (size_t)tv[0], mesh->nodes + 3 * (size_t)tv[1],
                          mesh->nodes + 3 * (size_t)tv[2]};
    double nf[3], A, hmax, s[3], tt[3], xc[3];
    uk_bem_tri_geometry(V[0], V[1], V[2], nf, &A, &hmax);
    for (int i = 0; i < 3 * k; i++) coef[i] = 0.0;
    if (curv) curv[0] = curv[1] = curv[2] = 0.0;
    if (k < 6) return 0;
    uk_fit_frame(nf, s, tt);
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
void uk_bem_q_correction_map(const uk_bem_nodes *b, const uk_mesh *mesh, int32_t t, const double curv[3],
                             double map[18])
{
    const uk_bem_fit_data *fd = b->fit;
    double *A = map, *D = map + 9;
    for (int i = 0; i < 18; i++) map[i] = 0.0;
    if (!curv) return;
    const int32_t *tv = mesh->tris + 3 * (size_t)t;
    const double *V[3] = {mesh->nodes + 3 * (size_t)tv[0], mesh->nodes + 3 * (size_t)tv[1],
                          mesh->nodes + 3 * (size_t)tv[2]};
    double nf[3], area, hmax, s[3], tt[3], xc[3];
    uk_bem_tri_geometry(V[0], V[1], V[2], nf, &area, &hmax);
    uk_fit_frame(nf, s, tt);
    for (int d = 0; d < 3; d++) xc[d] = (V[0][d] + V[1][d] + V[2][d]) / 3.0;
    double W[3][4] = {{0}}; /* per edge: uu, uv, vu, vv */
    /* flat (to round-off) faces keep a zero map */
    int any = fmax(fabs(curv[0]), fmax(fabs(curv[1]), fabs(curv[2]))) > 1e-9 * hmax;
    for (int32_t si = fd->quad_start[t]; si < fd->quad_start[t + 1]; si++) {
        const double *ni = b->normal + 3 * (size_t)fd->quad_copy[si];
        double r[3], m[3];
        uk_vec_sub(mesh->nodes + 3 * (size_t)fd->quad_node[si], xc, r);
        uk_vec_sub(ni, nf, m);
        const double ru = uk_vec_dot(r, s), rv = uk_vec_dot(r, tt), mu = uk_vec_dot(m, s), mv = uk_vec_dot(m, tt);
        any |= fabs(mu) > 1e-9 || fabs(mv) > 1e-9;
        for (int e = 0; e < 3; e++) {
            const double c = fd->quad_coef[3 * (size_t)si + e];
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
        if (!uk_fit_solve(3, Mc, col, TOL_EDGES)) { for (int i = 0; i < 18; i++) map[i] = 0.0; return; }
        for (int r = 0; r < 3; r++) Minv[3 * r + c] = col[r];
    }
    for (int e = 0; e < 3; e++) {
        /* row e acting on (Haa, Hab, Hbb) in metres; Hs = Minv d2 / hmax^2 */
        const double R[3] = {curv[e] - W[e][0], -(W[e][1] + W[e][2]), curv[e] - W[e][3]};
        for (int k = 0; k < 3; k++)
            A[3 * e + k] = (R[0] * Minv[k] + R[1] * Minv[3 + k] + R[2] * Minv[6 + k]) / (hmax * hmax);
    }
}

