/* BEM plans: unknown numbering, factorisation, solves (one, many, direct
 * mixed precision), the flux, and the research settings.  docs/bem.md. */
#include "uk_bem_impl.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <omp.h>

#include "uk_dense.h"
#include "uk_error.h"

void uk_bem_research_default(uk_bem_research *opt)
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

/* uk_bem_research_set_global: what plans created with NULL settings use */
static uk_bem_research global_research;
static int global_research_set;

void uk_bem_research_set_global(const uk_bem_research *opt)
{
    global_research_set = opt != NULL;
    if (opt) global_research = *opt;
}

/* ---- plans ---- */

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
    uk_bem_asm_ctx cx = {UK_BEM_SINK_PLAN, mesh, P->nodes, P->td, P->opt.quad_far_degree, {0}, NULL, P};
    UK_CALL(uk_bem_check_far_degree(P->opt.quad_far_degree, &cx.rfar));
    double t0 = omp_get_wtime();
    uk_bem_par_zero(P->A, (size_t)P->nu * P->nu, P->nthreads);
    uk_bem_par_zero(P->B, (size_t)P->nu * P->nk, P->nthreads);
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
                if (nb->fit->cont_b && nb->fit->cont_b[i] >= 0) continue; /* a contact row (uk_bem_assemble_edge_rows) */
                int r = P->row_of[i];
                if (r < 0) {
                    uk_bem_drop_add(P, pv, Hj[i]);
                    uk_bem_drop_add(P, qv, -Gj[i]);
                } else {
                    uk_bem_plan_add(P, r, pv, Hj[i]);
                    uk_bem_plan_add(P, r, qv, -Gj[i]);
                }
            }
        }
        }
        uk_bem_assemble_edge_rows(&cx);
    } else {
        uk_bem_tri_data_fill(mesh, &cx.rfar, P->td);
        uk_bem_assemble(&cx, P->bufs, P->nthreads);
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

static int plan_create_impl(const uk_mesh *mesh, const uk_bc bc[UK_TAG_COUNT],
                            const uk_bem_research *opt_in, const uk_bem_nodes *Mnodes,
                            const uk_bem_matrices *M, int deferred, uk_bem_plan **out);

int uk_bem_plan_create(const uk_mesh *mesh, const uk_bc bc[UK_TAG_COUNT],
                       const uk_bem_research *opt_in, uk_bem_plan **out)
{
    return plan_create_impl(mesh, bc, opt_in, NULL, NULL, 0, out);
}

int uk_bem_plan_create_deferred(const uk_mesh *mesh, const uk_bc bc[UK_TAG_COUNT],
                                const uk_bem_research *opt_in, uk_bem_plan **out)
{
    return plan_create_impl(mesh, bc, opt_in, NULL, NULL, 1, out);
}

int uk_bem_plan_create_from_matrices(const uk_mesh *mesh, const uk_bc bc[UK_TAG_COUNT],
                                     const uk_bem_research *opt, const uk_bem_nodes *Mnodes,
                                     const uk_bem_matrices *M, uk_bem_plan **out)
{
    UK_CHECK(Mnodes && M && M->n_cols == Mnodes->n && M->n_rows == Mnodes->n_coll, UK_ERR_INPUT,
             "BEM plan: the influence matrices do not match their BEM nodes");
    return plan_create_impl(mesh, bc, opt, Mnodes, M, 0, out);
}

static int plan_create_impl(const uk_mesh *mesh, const uk_bc bc[UK_TAG_COUNT],
                            const uk_bem_research *opt_in, const uk_bem_nodes *Mnodes,
                            const uk_bem_matrices *M, int deferred, uk_bem_plan **out)
{
    int status = UK_OK;
    uk_bem_plan *P = NULL;
    UK_CHECK(out != NULL && bc != NULL, UK_ERR_INPUT, "BEM plan: out or bc is NULL");
    *out = NULL;
    UK_CHECK_GOTO(P = calloc(1, sizeof *P), UK_ERR_NOMEM, "BEM plan: out of memory");
    if (opt_in) P->opt = *opt_in;
    else if (global_research_set) P->opt = global_research;
    else uk_bem_research_default(&P->opt);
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
    UK_CHECK_GOTO((deferred || ((P->A = uk_bem_big_alloc((size_t)nu * nu * sizeof(double))) &&
                                (P->B = uk_bem_big_alloc((size_t)nu * (nk > 0 ? nk : 1) * sizeof(double))))) &&
                  (P->ipiv = malloc((size_t)nu * sizeof(int))) && (P->y = malloc((size_t)(nk > 0 ? nk : 1) * sizeof(double))) &&
                  (P->x = malloc((size_t)nu * sizeof(double))) && (P->td = malloc(nb->n_tris * sizeof(uk_bem_tri_data))) &&
                  (P->bufs = malloc((size_t)P->nthreads * uk_bem_bufs_per_thread(nb) * sizeof(double))) &&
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

/* ---- direct solves ---- */

static size_t direct_cols(const uk_bem_plan *P, size_t nrhs) { return nrhs + (P->pure_neumann ? 1 : 0); }

double uk_bem_direct_bytes(const uk_bem_plan *P, size_t nrhs)
{
    const double nu = P->nu, nk = P->nk, c = (double)direct_cols(P, nrhs);
    const uk_bem_nodes *nb = P->nodes;
    double b = 8.0 * nu * nu               /* A */
               + 4.0 * nu * (nu + c)       /* dsgesv's single-precision copy */
               + 8.0 * c * (3.0 * nu + nk) /* B y, X, dsgesv work, data */
               + 8.0 * (double)P->nthreads * (double)uk_bem_bufs_per_thread(nb)
               + (double)nb->n_tris * sizeof(uk_bem_tri_data);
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
    uk_bem_asm_ctx cx = {UK_BEM_SINK_PLAN, mesh, P->nodes, P->td, P->opt.quad_far_degree, {0}, NULL, P};
    UK_CALL(uk_bem_check_far_degree(P->opt.quad_far_degree, &cx.rfar));
    P->nrhs_d = (int)nc;
    UK_CHECK_GOTO((P->A = uk_bem_big_alloc(nu * nu * sizeof(double))) && (P->Yd = malloc(nc * (nk + 1) * sizeof(double))) &&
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
    uk_bem_par_zero(P->A, nu * nu, P->nthreads);
    memset(P->Rd, 0, nc * nu * sizeof(double));
    memset(P->drop_a, 0, (nu + 1) * sizeof(double));
    memset(P->drop_b, 0, (nk + 1) * sizeof(double));
    uk_bem_tri_data_fill(mesh, &cx.rfar, P->td);
    uk_bem_assemble(&cx, P->bufs, P->nthreads);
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
    const uk_bem_fit_data *fd = b->fit;
    UK_CHECK(b && mesh && q && mesh->n_tris == b->n_tris, UK_ERR_INPUT, "BEM flux: nodes, mesh or q missing");
    double fl = 0.0, sc = 0.0;
    for (size_t t = 0; t < b->n_tris; t++) {
        if (tag >= 0 && (!mesh->tags || mesh->tags[t] != tag)) continue;
        const int32_t *tv = mesh->tris + 3 * t, *tc = b->tri_nodes + 3 * t;
        double n[3], A, hm;
        uk_bem_tri_geometry(mesh->nodes + 3 * (size_t)tv[0], mesh->nodes + 3 * (size_t)tv[1], mesh->nodes + 3 * (size_t)tv[2],
                     n, &A, &hm);
        for (int k = 0; k < 3; k++) {
            fl += A / 3.0 * q[tc[k]];
            sc += A / 3.0 * fabs(q[tc[k]]);
        }
        /* the q correction's bubbles: int N_k N_k+1 = A / 12 each */
        for (int32_t s = fd->quad_q && fd->quad_q[t] ? fd->quad_start[t] : 0; fd->quad_q && fd->quad_q[t] && s < fd->quad_start[t + 1]; s++) {
            const double *cf = fd->quad_coef + 3 * (size_t)s;
            fl -= A / 24.0 * (cf[0] + cf[1] + cf[2]) * q[fd->quad_copy[s]];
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
