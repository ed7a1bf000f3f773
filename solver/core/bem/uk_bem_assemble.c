/* BEM assembly: influence matrices G and H (or the plan's A and B rows)
 * block by block over the threads, with the per-facet flux, the quadratic
 * corrections and the edge and contact rows.  docs/bem.md. */
#include "uk_bem_impl.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mman.h>
#include <omp.h>

#include "uk_error.h"
#include "uk_quad.h"
#include "uk_vec.h"

void uk_bem_tri_data_fill(const uk_mesh *mesh, const uk_quad_rule *rfar, uk_bem_tri_data *td)
{
    for (size_t t = 0; t < mesh->n_tris; t++) {
        uk_bem_tri_data *d = td + t;
        const int32_t *tv = mesh->tris + 3 * t;
        memcpy(d->a, mesh->nodes + 3 * tv[0], sizeof d->a);
        memcpy(d->b, mesh->nodes + 3 * tv[1], sizeof d->b);
        memcpy(d->c, mesh->nodes + 3 * tv[2], sizeof d->c);
        uk_bem_tri_geometry(d->a, d->b, d->c, d->n, &d->area, &d->hmax);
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
void *uk_bem_big_alloc(size_t bytes)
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
void uk_bem_par_zero(double *a, size_t n, int nthreads)
{
#pragma omp parallel num_threads(nthreads)
    {
        int nt = omp_get_num_threads(), id = omp_get_thread_num();
        size_t lo = n * (size_t)id / (size_t)nt, hi = n * (size_t)(id + 1) / (size_t)nt;
        memset(a + lo, 0, (hi - lo) * sizeof(double));
    }
}



/* The far rule from every point of a block to one triangle (vectorised over
 * the points): g, h and the six edge-bubble moments per point, and near[ii] = 1
 * where the cheap bound |p - centroid|^2 > far2 fails (those rows are to be
 * redone by the caller). */
__attribute__((optimize("no-math-errno"), target_clones("arch=x86-64-v3", "default")))
static void far_block(const uk_bem_tri_data *restrict d, const uk_quad_rule *rfar, const double *restrict px,
                      const double *restrict py, const double *restrict pz, double far2,
                      double eg[3][UK_BEM_ROW_BLOCK], double eh[3][UK_BEM_ROW_BLOCK], double eb[6][UK_BEM_ROW_BLOCK],
                      unsigned char *restrict near)
{
    double g0[UK_BEM_ROW_BLOCK], g1[UK_BEM_ROW_BLOCK], g2[UK_BEM_ROW_BLOCK], h0[UK_BEM_ROW_BLOCK], h1[UK_BEM_ROW_BLOCK], h2[UK_BEM_ROW_BLOCK];
    double b0[UK_BEM_ROW_BLOCK], b1[UK_BEM_ROW_BLOCK], b2[UK_BEM_ROW_BLOCK], b3[UK_BEM_ROW_BLOCK], b4[UK_BEM_ROW_BLOCK], b5[UK_BEM_ROW_BLOCK];
    const double cx = d->cen[0], cy = d->cen[1], cz = d->cen[2];
#pragma omp simd
    for (int ii = 0; ii < UK_BEM_ROW_BLOCK; ii++) {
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
        for (int ii = 0; ii < UK_BEM_ROW_BLOCK; ii++) {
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
 * buffers gbuf, hbuf ([ncol][UK_BEM_ROW_BLOCK]); tbuf ([6 n_tris][UK_BEM_ROW_BLOCK]) holds the
 * edge-bubble moments of every triangle for the quadratic correction. */
static void assemble_block(const uk_bem_asm_ctx *cx, size_t i0, size_t nrow, double *gbuf, double *hbuf,
                           double *tbuf, double *gybuf, double *gzbuf)
{
    const uk_bem_nodes *nb = cx->nodes;
    const uk_bem_fit_data *fd = nb->fit;
    const size_t ncol = nb->n;
    const size_t B = UK_BEM_ROW_BLOCK;
    const int flux = fd->grad_start != NULL;
    memset(gbuf, 0, ncol * B * sizeof(double));
    memset(hbuf, 0, ncol * B * sizeof(double));
    if (flux) {
        memset(gybuf, 0, ncol * B * sizeof(double));
        memset(gzbuf, 0, ncol * B * sizeof(double));
    }
    const uk_quad_rule *rfar = &cx->rfar;
    const double ratio_far = uk_bem_ratio_far(cx->far_degree);
    /* the block's collocation points, structure of arrays; rows past nrow repeat
     * the last point (their results are computed and never copied out) */
    double px[UK_BEM_ROW_BLOCK], py[UK_BEM_ROW_BLOCK], pz[UK_BEM_ROW_BLOCK];
    for (size_t ii = 0; ii < B; ii++) {
        const double *p = fd->coll_x + 3 * (i0 + (ii < nrow ? ii : nrow - 1));
        px[ii] = p[0]; py[ii] = p[1]; pz[ii] = p[2];
    }
    double eg[3][UK_BEM_ROW_BLOCK], eh[3][UK_BEM_ROW_BLOCK], eb[6][UK_BEM_ROW_BLOCK];
    unsigned char near[UK_BEM_ROW_BLOCK];
    for (size_t t = 0; t < nb->n_tris; t++) {
        const uk_bem_tri_data *d = cx->td + t;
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
                uk_bem_g_vertex(V[vertex], V[(vertex + 1) % 3], V[(vertex + 2) % 3], d->area, gg);
                for (int k = 0; k < 3; k++) g[(vertex + k) % 3] = gg[k];
                if (fd->quad_qmap) {
                    uk_bem_gb_vertex(V[vertex], V[(vertex + 1) % 3], V[(vertex + 2) % 3], d->area, gg);
                    for (int k = 0; k < 3; k++) hb[3 + (vertex + k) % 3] = gg[k];
                }
            } else {
                /* beyond ratio_far from the whole triangle uk_bem_element_regular would
                 * apply the far rule once: keep far_block's result */
                if (uk_bem_tri_dist2(p, d->a, d->b, d->c) >= ratio_far * ratio_far * d->hmax * d->hmax) continue;
                uk_bem_element_regular(p, d->a, d->b, d->c, d->n, d->area, d->hmax, cx->far_degree, g, h, hb);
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
                for (size_t ii = 0; ii < UK_BEM_ROW_BLOCK; ii++) {
                    gc[ii] += gk[ii] * nx; gyc[ii] += gk[ii] * ny; gzc[ii] += gk[ii] * nz;
                    hc[ii] += hk[ii];
                }
            } else {
#pragma omp simd
                for (size_t ii = 0; ii < UK_BEM_ROW_BLOCK; ii++) { gc[ii] += gk[ii]; hc[ii] += hk[ii]; }
            }
        }
        memcpy(b0, eb, sizeof eb);
    }
    /* rigid mode: alpha_i = -sum_j H_ij (of the linear-element H) */
    double alpha[UK_BEM_ROW_BLOCK];
    for (size_t ii = 0; ii < nrow; ii++) alpha[ii] = 0.0;
    for (size_t j = 0; j < ncol; j++)
        for (size_t ii = 0; ii < nrow; ii++) alpha[ii] -= hbuf[j * B + ii];
    /* the q correction's phi part on curved faces: the second differences of
     * phi also weigh the G bubbles, hb_k - sum_e A_ek gb_e (uk_bem_q_correction_map) */
    for (size_t t = 0; fd->quad_qmap && t < nb->n_tris; t++) {
        if (!fd->quad_q[t]) continue;
        const double *A = fd->quad_qmap + 18 * t;
        int any = 0;
        for (int k = 0; k < 9; k++) any |= A[k] != 0.0;
        if (!any) continue;
        double *restrict hb = tbuf + 6 * t * B;
        const double *restrict gb = hb + 3 * B;
        for (int k = 0; k < 3; k++) {
            const double a0 = A[k], a1 = A[3 + k], a2 = A[6 + k];
#pragma omp simd
            for (size_t ii = 0; ii < UK_BEM_ROW_BLOCK; ii++) hb[k * B + ii] -= a0 * gb[ii] + a1 * gb[B + ii] + a2 * gb[2 * B + ii];
        }
    }
    /* quadratic correction on every element: int (phi - linear phi) d(1/r)/dn
     * = -1/2 sum_k d2_k hb_k, d2_k from the fitted stencils (sums to 0 for a
     * constant phi, so alpha is not changed) */
    for (size_t t = 0; t < nb->n_tris; t++) {
        const double *restrict b0 = tbuf + 6 * t * B, *restrict b1 = b0 + B, *restrict b2 = b1 + B;
        for (int32_t s = fd->quad_start[t]; s < fd->quad_start[t + 1]; s++) {
            const double *cf = fd->quad_coef + 3 * (size_t)s;
            const double c0 = -0.5 * cf[0], c1 = -0.5 * cf[1], c2 = -0.5 * cf[2];
            double *restrict hc = hbuf + (size_t)nb->first_copy[fd->quad_node[s]] * B;
#pragma omp simd
            for (size_t ii = 0; ii < UK_BEM_ROW_BLOCK; ii++) hc[ii] += c0 * b0[ii] + c1 * b1[ii] + c2 * b2[ii];
        }
    }
    if (flux) {
        /* per-facet flux: int q_f / r over the facets of copy j with
         * q_f = q_j (n_j . n_f) + grad_s phi_j . n_f becomes
         * q_j n_j . Gn_j + Gn_j . grad_s phi_j, Gn_j = sum_f g_f n_f */
        for (size_t j = 0; j < ncol; j++) {
            double *restrict gx = gbuf + j * B;
            const double *restrict gy = gybuf + j * B, *restrict gz = gzbuf + j * B;
            for (int32_t s = fd->grad_start[j]; s < fd->grad_start[j + 1]; s++) {
                const double *cf = fd->grad_coef + 3 * (size_t)s;
                const double c0 = cf[0], c1 = cf[1], c2 = cf[2];
                double *restrict hc = hbuf + (size_t)nb->first_copy[fd->grad_node[s]] * B;
#pragma omp simd
                for (size_t ii = 0; ii < UK_BEM_ROW_BLOCK; ii++) hc[ii] -= c0 * gx[ii] + c1 * gy[ii] + c2 * gz[ii];
            }
            const double *nj = nb->normal + 3 * j, *sj = fd->grad_slope + 3 * j;
            const double n0 = nj[0] - sj[0], n1 = nj[1] - sj[1], n2 = nj[2] - sj[2];
#pragma omp simd
            for (size_t ii = 0; ii < UK_BEM_ROW_BLOCK; ii++) gx[ii] = n0 * gx[ii] + n1 * gy[ii] + n2 * gz[ii];
        }
        /* curvature term of the quadratic correction: the fitted second
         * differences contain g_n times those of the surface's offset from
         * the facet, g_n = grad phi . n_f ~ mean over the corners of q_j (n_j . n_f) */
        for (size_t t = 0; t < nb->n_tris; t++) {
            const double *cv = fd->quad_curv + 3 * t;
            if (cv[0] == 0.0 && cv[1] == 0.0 && cv[2] == 0.0) continue;
            const double *restrict b0 = tbuf + 6 * t * B, *restrict b1 = b0 + B, *restrict b2 = b1 + B;
            const double *nf = cx->td[t].n;
            if (fd->curv_facet) {
                /* g_n from the per-facet flux at the corners, q_j (n_j - S_j) . n_f
                 * + (fitted grad_s phi_j) . n_f: exact for linear phi (docs/bem.md) */
                double bt[UK_BEM_ROW_BLOCK];
#pragma omp simd
                for (size_t ii = 0; ii < UK_BEM_ROW_BLOCK; ii++) bt[ii] = (0.5 / 3.0) * (cv[0] * b0[ii] + cv[1] * b1[ii] + cv[2] * b2[ii]);
                for (int k = 0; k < 3; k++) {
                    int32_t j = nb->tri_nodes[3 * t + k];
                    const double c = uk_vec_dot(nb->normal + 3 * (size_t)j, nf) - uk_vec_dot(fd->grad_slope + 3 * (size_t)j, nf);
                    double *restrict gq = gbuf + (size_t)j * B;
#pragma omp simd
                    for (size_t ii = 0; ii < UK_BEM_ROW_BLOCK; ii++) gq[ii] -= c * bt[ii];
                    for (int32_t s = fd->grad_start[j]; s < fd->grad_start[j + 1]; s++) {
                        const double cs = uk_vec_dot(fd->grad_coef + 3 * (size_t)s, nf);
                        double *restrict hc = hbuf + (size_t)nb->first_copy[fd->grad_node[s]] * B;
#pragma omp simd
                        for (size_t ii = 0; ii < UK_BEM_ROW_BLOCK; ii++) hc[ii] += cs * bt[ii];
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
                for (size_t ii = 0; ii < UK_BEM_ROW_BLOCK; ii++) gq[ii] -= c0 * b0[ii] + c1 * b1[ii] + c2 * b2[ii];
            }
        }
        /* quadratic correction of q: int (q_f - linear q_f) / r = -1/2 sum_k
         * d2q_k int N_k N_k+1 / r, d2q_k from the same stencils applied to
         * q_i (n_i . n_f) of the copies on the triangle's face (the phi part on
         * curved faces went into the H bubbles above, uk_bem_q_correction_map) */
        for (size_t t = 0; fd->quad_qmap && t < nb->n_tris; t++) {
            if (!fd->quad_q[t]) continue;
            const double *restrict b3 = tbuf + (6 * t + 3) * B, *restrict b4 = b3 + B, *restrict b5 = b4 + B;
            const double *D = fd->quad_qmap + 18 * t + 9;
            int curved = 0;
            for (int k = 0; k < 9; k++) curved |= D[k] != 0.0;
            for (int k = 0; curved && k < 3; k++) {
                /* -g . D_e with g the mean of the corners' gradients q_j (n_j - S_j)
                 * + fitted grad_s phi_j: q to G, the fits' phi to H (sign flipped) */
                int32_t j = nb->tri_nodes[3 * t + k];
                double nj[3];
                for (int d = 0; d < 3; d++) nj[d] = nb->normal[3 * (size_t)j + d] - fd->grad_slope[3 * (size_t)j + d];
                const double c0 = uk_vec_dot(nj, D) / 6.0, c1 = uk_vec_dot(nj, D + 3) / 6.0, c2 = uk_vec_dot(nj, D + 6) / 6.0;
                double *restrict gq = gbuf + (size_t)j * B;
#pragma omp simd
                for (size_t ii = 0; ii < UK_BEM_ROW_BLOCK; ii++) gq[ii] += c0 * b3[ii] + c1 * b4[ii] + c2 * b5[ii];
                for (int32_t sg = fd->grad_start[j]; sg < fd->grad_start[j + 1]; sg++) {
                    const double *cg = fd->grad_coef + 3 * (size_t)sg;
                    const double h0 = -uk_vec_dot(cg, D) / 6.0, h1 = -uk_vec_dot(cg, D + 3) / 6.0, h2 = -uk_vec_dot(cg, D + 6) / 6.0;
                    double *restrict hc = hbuf + (size_t)nb->first_copy[fd->grad_node[sg]] * B;
#pragma omp simd
                    for (size_t ii = 0; ii < UK_BEM_ROW_BLOCK; ii++) hc[ii] += h0 * b3[ii] + h1 * b4[ii] + h2 * b5[ii];
                }
            }
            for (int32_t s = fd->quad_start[t]; s < fd->quad_start[t + 1]; s++) {
                const double *cf = fd->quad_coef + 3 * (size_t)s;
                const double c0 = -0.5 * cf[0], c1 = -0.5 * cf[1], c2 = -0.5 * cf[2];
                double *restrict gq = gbuf + (size_t)fd->quad_copy[s] * B;
#pragma omp simd
                for (size_t ii = 0; ii < UK_BEM_ROW_BLOCK; ii++) gq[ii] += c0 * b3[ii] + c1 * b4[ii] + c2 * b5[ii];
            }
        }
    }
    if (cx->mode == UK_BEM_SINK_MATRICES) {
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
                if (fd->cont_b && fd->cont_b[i0 + ii] >= 0) continue; /* a contact row (uk_bem_assemble_edge_rows) */
                int r = P->row_of[i0 + ii];
                if (r < 0) {
                    uk_bem_drop_add(P, pv, hbuf[j * B + ii]);
                    uk_bem_drop_add(P, qv, -gbuf[j * B + ii]);
                    continue;
                }
                uk_bem_plan_add(P, r, pv, hbuf[j * B + ii]);
                uk_bem_plan_add(P, r, qv, -gbuf[j * B + ii]);
            }
        }
        for (size_t ii = 0; ii < nrow; ii++) {
            size_t i = i0 + ii;
            if (fd->cont_b && fd->cont_b[i] >= 0) continue;
            int r = P->row_of[i];
            if (r < 0) uk_bem_drop_add(P, P->phivar[nb->first_copy[i]], alpha[ii]);
            else uk_bem_plan_add(P, r, P->phivar[nb->first_copy[i]], alpha[ii]);
        }
    }
}

/* Edge rows: rel_cq q_b - rel_cqa q_a = sum coef phi, written as H phi - G q = 0;
 * contact rows in place of their collocation rows, L (q_a - cont_cq q_b - sum k_s phi_s) = 0
 * with k_s = grad_coef_b[s] . n_a and L a local length. */
void uk_bem_assemble_edge_rows(const uk_bem_asm_ctx *cx)
{
    const uk_bem_nodes *nb = cx->nodes;
    const uk_bem_fit_data *fd = nb->fit;
    for (size_t i = 0; fd->cont_b && i < nb->n_mesh_nodes; i++) {
        int32_t ja = fd->cont_a[i], jb = fd->cont_b[i];
        if (jb < 0) continue;
        const double L = sqrt(nb->weight[ja] + nb->weight[jb]);
        const double *na = nb->normal + 3 * (size_t)ja;
        if (cx->mode == UK_BEM_SINK_MATRICES) {
            uk_bem_matrices *M = cx->M;
            for (size_t j = 0; j < M->n_cols; j++) M->G[j * M->n_rows + i] = M->H[j * M->n_rows + i] = 0.0;
            M->alpha[i] = 0.0;
            M->G[(size_t)ja * M->n_rows + i] = -L;
            M->G[(size_t)jb * M->n_rows + i] = L * fd->cont_cq[i];
            for (int32_t s = fd->grad_start[jb]; s < fd->grad_start[jb + 1]; s++)
                M->H[(size_t)nb->first_copy[fd->grad_node[s]] * M->n_rows + i] -= L * uk_vec_dot(fd->grad_coef + 3 * (size_t)s, na);
        } else {
            uk_bem_plan *P = cx->P;
            int row = P->row_of[i];
            if (row < 0) continue; /* pure Neumann has no Dirichlet copy: not reached */
            uk_bem_plan_add(P, row, P->qvar[ja], L);
            uk_bem_plan_add(P, row, P->qvar[jb], -L * fd->cont_cq[i]);
            for (int32_t s = fd->grad_start[jb]; s < fd->grad_start[jb + 1]; s++)
                uk_bem_plan_add(P, row, P->phivar[nb->first_copy[fd->grad_node[s]]], -L * uk_vec_dot(fd->grad_coef + 3 * (size_t)s, na));
        }
    }
    for (size_t r = 0; r < fd->n_rel; r++) {
        size_t i = nb->n_mesh_nodes + r;
        int32_t ja = fd->rel_a[r], jb = fd->rel_b[r];
        int32_t s0 = fd->rel_start[2 * r], s1 = fd->rel_start[2 * r + 2];
        if (cx->mode == UK_BEM_SINK_MATRICES) {
            uk_bem_matrices *M = cx->M;
            for (size_t j = 0; j < M->n_cols; j++) M->G[j * M->n_rows + i] = M->H[j * M->n_rows + i] = 0.0;
            M->alpha[i] = 0.0;
            M->G[(size_t)jb * M->n_rows + i] = fd->rel_cq[r];
            M->G[(size_t)ja * M->n_rows + i] = -fd->rel_cqa[r];
            for (int32_t k = s0; k < s1; k++)
                M->H[(size_t)nb->first_copy[fd->rel_node[k]] * M->n_rows + i] += fd->rel_coef[k];
        } else {
            uk_bem_plan *P = cx->P;
            int row = P->row_of[i];
            uk_bem_plan_add(P, row, P->qvar[jb], -fd->rel_cq[r]);
            uk_bem_plan_add(P, row, P->qvar[ja], fd->rel_cqa[r]);
            for (int32_t k = s0; k < s1; k++)
                uk_bem_plan_add(P, row, P->phivar[nb->first_copy[fd->rel_node[k]]], fd->rel_coef[k]);
        }
    }
}

/* Doubles of assembly buffer per thread: G and H blocks, bubble moments. */
size_t uk_bem_bufs_per_thread(const uk_bem_nodes *nb)
{
    return (size_t)UK_BEM_ROW_BLOCK * ((nb->fit->grad_start ? 4 : 2) * nb->n + 6 * nb->n_tris);
}

void uk_bem_assemble(const uk_bem_asm_ctx *cx, double *bufs, int nthreads)
{
    const size_t nrows = cx->nodes->n_mesh_nodes;
    const size_t nblocks = (nrows + UK_BEM_ROW_BLOCK - 1) / UK_BEM_ROW_BLOCK;
    const size_t per = uk_bem_bufs_per_thread(cx->nodes);
#pragma omp parallel num_threads(nthreads)
    {
        double *gbuf = bufs + (size_t)omp_get_thread_num() * per;
        double *hbuf = gbuf + (size_t)UK_BEM_ROW_BLOCK * cx->nodes->n;
        double *tbuf = hbuf + (size_t)UK_BEM_ROW_BLOCK * cx->nodes->n;
        double *gybuf = tbuf + (size_t)UK_BEM_ROW_BLOCK * 6 * cx->nodes->n_tris;
        double *gzbuf = gybuf + (size_t)UK_BEM_ROW_BLOCK * cx->nodes->n;
        memset(tbuf, 0, 6 * cx->nodes->n_tris * UK_BEM_ROW_BLOCK * sizeof(double));
#pragma omp for schedule(dynamic, 1)
        for (size_t blk = 0; blk < nblocks; blk++) {
            size_t i0 = blk * UK_BEM_ROW_BLOCK;
            size_t nrow = nrows - i0 < UK_BEM_ROW_BLOCK ? nrows - i0 : UK_BEM_ROW_BLOCK;
            assemble_block(cx, i0, nrow, gbuf, hbuf, tbuf, gybuf, gzbuf);
        }
    }
    uk_bem_assemble_edge_rows(cx);
}

int uk_bem_check_far_degree(int deg, uk_quad_rule *r)
{
    UK_CHECK(deg >= 1 && deg <= 5, UK_ERR_INPUT,
             "BEM research settings: quad_far_degree must be 1..5, got %d", deg);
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
                           const uk_bem_research *opt_in, uk_bem_matrices **out)
{
    int status = UK_OK;
    uk_bem_matrices *M = NULL;
    uk_bem_tri_data *td = NULL;
    double *bufs = NULL;
    uk_bem_research opt;
    if (opt_in) opt = *opt_in; else uk_bem_research_default(&opt);
    UK_CHECK(out && mesh && nodes && mesh->n_tris == nodes->n_tris && mesh->n_nodes == nodes->n_mesh_nodes,
             UK_ERR_INPUT, "BEM matrices: the mesh does not match the BEM nodes");
    *out = NULL;
    uk_bem_asm_ctx cx = {UK_BEM_SINK_MATRICES, mesh, nodes, NULL, opt.quad_far_degree, {0}, NULL, NULL};
    UK_CALL(uk_bem_check_far_degree(opt.quad_far_degree, &cx.rfar));
    int nthreads = omp_get_max_threads();
    UK_CHECK_GOTO((M = calloc(1, sizeof *M)) && (td = malloc(mesh->n_tris * sizeof *td)) &&
                  (bufs = malloc((size_t)nthreads * uk_bem_bufs_per_thread(nodes) * sizeof(double))),
                  UK_ERR_NOMEM, "BEM matrices: out of memory");
    M->n_rows = nodes->n_coll;
    M->n_cols = nodes->n;
    UK_CHECK_GOTO((M->G = uk_bem_big_alloc(M->n_rows * M->n_cols * sizeof(double))) &&
                  (M->H = uk_bem_big_alloc(M->n_rows * M->n_cols * sizeof(double))) &&
                  (M->alpha = malloc(M->n_rows * sizeof(double))),
                  UK_ERR_NOMEM, "BEM matrices: out of memory for %zu x %zu matrices", M->n_rows, M->n_cols);
    uk_bem_tri_data_fill(mesh, &cx.rfar, td);
    cx.td = td;
    cx.M = M;
    uk_bem_assemble(&cx, bufs, nthreads);
    *out = M;
    M = NULL;
cleanup:
    free(td);
    free(bufs);
    uk_bem_matrices_destroy(&M);
    return status;
}

