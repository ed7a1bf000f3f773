/* uk_couple — setup: BEM responses, interpolation and force maps, the
 * added-mass operator; queries.  The step and the fields are in
 * uk_couple_step.c.  Scheme: docs/coupling.md. */
#include "uk_couple_impl.h"
#include "uk_clock.h"

#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "uk_dense.h"
#include "uk_error.h"

size_t uk_couple_substeps(double dt, double roof_dt_max, int even)
{
    size_t m = (size_t)ceil(dt / roof_dt_max - 1e-9);
    if (m < 1) m = 1;
    if (even && m > 1 && m % 2) m++; /* the nonlinear mode's predictor samples the roof at mid-step */
    return m;
}

void uk_couple_options_default(uk_couple_options *opt)
{
    memset(opt, 0, sizeof *opt);
    opt->scheme = UK_COUPLING_IMPLICIT;
    opt->surface = UK_SURFACE_LINEAR;
    uk_mel_options_default(&opt->nonlinear);
    opt->roof_dt = 0.0;
    opt->dt_safety = 0.5;
    opt->wall_contact = 1;
    opt->settle = 1;
    opt->settle_time = 20.0;
}

static void free_all(uk_couple *c)
{
    uk_bem_plan_destroy(&c->bem);
    uk_roof_model_destroy(&c->roof);
    uk_field_buffers_free(&c->fb);
    void *ptrs[] = {c->surf, c->rnode, c->rid, c->xs, c->xr, c->nr_normal, c->edge, c->tphi, c->tq, c->D, c->Q,
                    c->P, c->Rr, c->compat, c->K, c->ipiv, c->T, c->bottom, c->share, c->x0, c->w_start,
                    c->w_part, c->w_val, c->dep, c->y, c->cb_y, c->cb_phit, c->cb_q,
                    c->cb_phir, c->cb_c, c->cb_b, c->cb_rhs, c->alpha, c->alpha_lag, c->pd, c->fext, c->ftot, c->acc_part, c->fhyd,
                    c->acc_tmp, c->phi_all,
                    c->q_all, c->phit_all, c->nd_disp, c->t1, c->t2, c->unit_f, c->tab_phi,
                    c->tab_q, c->TR, c->eig_a, c->eig_w, c->eig_work};
    for (size_t k = 0; k < sizeof ptrs / sizeof ptrs[0]; k++) free(ptrs[k]);
    uk_couple_nl_free(c);
    free(c);
}

void uk_couple_destroy(uk_couple **c)
{
    if (!c || !*c) return;
    free_all(*c);
    *c = NULL;
}

/* The roof block of the BEM map made reciprocal in the deposit weights
 * (Green's identity: D Rr is symmetric in the continuum; collocation breaks it
 * by a few per cent, which a large added mass turns into flutter):
 * Rr <- D^-1 sym(D Rr). */
static void symmetrize(uk_couple *c)
{
    const size_t nr = c->nr;
    for (size_t j = 0; j < nr; j++)
        for (size_t i = j + 1; i < nr; i++) {
            const double wi = c->nodes->weight[c->rnode[i]], wj = c->nodes->weight[c->rnode[j]];
            const double a = wi * c->Rr[j * nr + i], b = wj * c->Rr[i * nr + j];
            const double m = 0.5 * (a + b);
            c->Rr[j * nr + i] = m / wi;
            c->Rr[i * nr + j] = m / wj;
        }
    /* the surface-roof blocks: w_j Q_jk + D_k P_kj = 0 (same identity) */
    const size_t ns = c->ns;
    for (size_t j = 0; j < ns; j++) {
        const double wj = c->nodes->weight[c->surf[j]];
        for (size_t k = 0; k < nr; k++) {
            const double wk = c->nodes->weight[c->rnode[k]];
            const double x = 0.5 * (c->P[j * nr + k] - wj * c->Q[k * ns + j] / wk);
            c->P[j * nr + k] = x;
            c->Q[k * ns + j] = -wk * x / wj;
        }
    }
    /* and the free surface's own block: w D symmetric */
    for (size_t j = 0; j < ns; j++)
        for (size_t i = j + 1; i < ns; i++) {
            const double wi = c->nodes->weight[c->surf[i]], wj = c->nodes->weight[c->surf[j]];
            const double m = 0.5 * (wi * c->D[j * ns + i] + wj * c->D[i * ns + j]);
            c->D[j * ns + i] = m / wi;
            c->D[i * ns + j] = m / wj;
        }
}

int uk_couple_impl_clip_negative(uk_couple *c, size_t k, double *B, const int32_t *idx, size_t *clipped, double *worst)
{
    *clipped = 0;
    if (k == 0) return UK_OK;
    if (!c->eig_a) { /* first call: workspaces for the larger of the two blocks */
        const size_t kmax = c->nr > c->ns ? c->nr : c->ns;
        UK_CHECK((c->eig_a = malloc(kmax * kmax * sizeof *c->eig_a)) && (c->eig_w = malloc(kmax * sizeof *c->eig_w)),
                 UK_ERR_NOMEM, "couple: out of memory");
        UK_CALL(uk_dense_sym_eig_lwork((int)kmax, &c->eig_lwork));
        UK_CHECK((c->eig_work = malloc((size_t)c->eig_lwork * sizeof *c->eig_work)), UK_ERR_NOMEM, "couple: out of memory");
    }
    const double *w = c->nodes->weight;
    double *A = c->eig_a, *ev = c->eig_w;
    for (size_t j = 0; j < k; j++)
        for (size_t i = 0; i < k; i++) A[j * k + i] = sqrt(w[idx[i]] / w[idx[j]]) * B[j * k + i];
    for (size_t j = 0; j < k; j++)
        for (size_t i = j + 1; i < k; i++) A[j * k + i] = A[i * k + j] = 0.5 * (A[j * k + i] + A[i * k + j]);
    UK_CALL(uk_dense_sym_eig((int)k, A, (int)k, ev, c->eig_work, c->eig_lwork));
    size_t neg = 0;
    const double top = ev[k - 1];
    while (neg < k && ev[neg] < 0.0) {
        *worst = fmax(*worst, -ev[neg] / top);
        neg++;
    }
    *clipped = neg;
    if (neg == 0) return UK_OK;
    /* B = W^-1/2 V max(L, 0) V^T W^1/2 from the kept eigenpairs: with
     * U = V_kept L^1/2 (in place), one product U U^T, then the scaling */
    const size_t kept = k - neg;
    double *U = &A[neg * k];
    for (size_t e = 0; e < kept; e++) {
        const double sl = sqrt(ev[neg + e]);
        for (size_t i = 0; i < k; i++) U[e * k + i] *= sl;
    }
    uk_dense_gemm_nt((int)k, (int)k, (int)kept, 1.0, U, (int)k, U, (int)k, 0.0, B, (int)k);
    for (size_t i = 0; i < k; i++) ev[i] = sqrt(w[idx[i]]); /* ev: done with, now W^1/2 */
    for (size_t j = 0; j < k; j++)
        for (size_t i = 0; i < k; i++) B[j * k + i] *= ev[j] / ev[i];
    return UK_OK;
}

/* The added mass must be positive: in the continuum the wetted roof's
 * Neumann-to-Dirichlet map is (integral phi q = integral |grad phi|^2 > 0),
 * but collocation leaves small negative eigenvalues (about 0.3 % of the
 * largest on a cylinder's thin roof edge), and a light roof's particle mass
 * cannot cover them: the effective mass M + M_a goes negative and the roof
 * runs away within a step.  Full cover first removes the constant pressure
 * from Rr (the constraint's multiplier carries it; the pure-Neumann gauge
 * otherwise leaves an arbitrary, often negative, eigenvalue there): on the
 * compatible accelerations (w . alpha = 0) Rr alpha only loses its weighted
 * mean. */
static int positive_roof(uk_couple *c)
{
    const size_t nr = c->nr;
    const double *w = c->nodes->weight;
    if (c->pure) {
        double wsum = 0.0;
        for (size_t i = 0; i < nr; i++) wsum += w[c->rnode[i]];
        /* Rr <- Rr Pi - 1 (w^T Rr Pi) / wsum, Pi = I - 1 w^T / wsum */
        for (size_t i = 0; i < nr; i++) { /* right: each row loses its w-weighted column combination */
            double s = 0.0;
            for (size_t j = 0; j < nr; j++) s += c->Rr[j * nr + i];
            for (size_t j = 0; j < nr; j++) c->Rr[j * nr + i] -= s * w[c->rnode[j]] / wsum;
        }
        for (size_t j = 0; j < nr; j++) { /* left: each column loses its weighted mean */
            double s = 0.0;
            for (size_t i = 0; i < nr; i++) s += w[c->rnode[i]] * c->Rr[j * nr + i];
            for (size_t i = 0; i < nr; i++) c->Rr[j * nr + i] -= s / wsum;
        }
    }
    return uk_couple_impl_clip_negative(c, nr, c->Rr, c->rnode, &c->clipped_r, &c->clipped_r_max);
}

/* Tabulate the BEM responses: column j of tphi is the solution for phi = 1
 * at surface node j (q = 0 on all Neumann nodes), column k of tq the
 * solution for q = 1 at roof node k (phi = 0 on the surface); entries are phi
 * on Neumann nodes and q on Dirichlet nodes. */
static int tabulate(uk_couple *c)
{
    int status = UK_OK;
    const size_t n = c->n, ns = c->ns, nr = c->nr, nrhs = ns + nr;
    double *phi_blk = NULL, *q_blk = NULL;
    if (!c->tphi)
        UK_CHECK_GOTO((c->tphi = calloc(n * (ns > 0 ? ns : 1), sizeof *c->tphi)) &&
                          (c->tq = calloc(n * nr, sizeof *c->tq)) && (c->compat = calloc(nr, sizeof *c->compat)),
                      UK_ERR_NOMEM, "couple: out of memory for the %zu x %zu response tables", n, nrhs);
    if (!c->pure) {
        if (!c->tab_phi) {
            c->tab_phi = malloc(n * nrhs * sizeof *c->tab_phi);
            c->tab_q = malloc(n * nrhs * sizeof *c->tab_q);
            UK_CHECK_GOTO(c->tab_phi && c->tab_q, UK_ERR_NOMEM, "couple: out of memory for %zu right-hand sides", nrhs);
        }
        phi_blk = c->tab_phi;
        q_blk = c->tab_q;
        memset(phi_blk, 0, n * nrhs * sizeof *phi_blk);
        memset(q_blk, 0, n * nrhs * sizeof *q_blk);
        for (size_t j = 0; j < ns; j++) phi_blk[j * n + (size_t)c->surf[j]] = 1.0;
        for (size_t k = 0; k < nr; k++) q_blk[(ns + k) * n + (size_t)c->rnode[k]] = 1.0;
        UK_CALL_GOTO(uk_bem_plan_solve_many(c->bem, nrhs, phi_blk, q_blk));
        c->counters.solves += nrhs;
        for (size_t r = 0; r < nrhs; r++) {
            double *col = r < ns ? &c->tphi[r * n] : &c->tq[(r - ns) * n];
            const double *pj = &phi_blk[r * n], *qj = &q_blk[r * n];
            for (size_t i = 0; i < n; i++) col[i] = c->nodes->dirichlet[i] ? qj[i] : pj[i];
        }
    } else {
        /* full cover: one right-hand side at a time; the plan shifts q to the
         * discrete compatibility, the shift per unit q is the constraint row */
        phi_blk = calloc(n, sizeof *phi_blk);
        q_blk = calloc(n, sizeof *q_blk);
        UK_CHECK_GOTO(phi_blk && q_blk, UK_ERR_NOMEM, "couple: out of memory");
        for (size_t k = 0; k < nr; k++) {
            memset(phi_blk, 0, n * sizeof *phi_blk);
            memset(q_blk, 0, n * sizeof *q_blk);
            q_blk[c->rnode[k]] = 1.0;
            UK_CALL_GOTO(uk_bem_plan_solve(c->bem, phi_blk, q_blk));
            c->counters.solves++;
            c->compat[k] = uk_bem_plan_stats(c->bem)->q_shift;
            memcpy(&c->tq[k * n], phi_blk, n * sizeof *phi_blk);
        }
    }
    if (!c->D)
        UK_CHECK_GOTO((c->D = calloc(ns * ns + 1, sizeof *c->D)) && (c->Q = calloc(ns * nr + 1, sizeof *c->Q)) &&
                          (c->P = calloc(nr * ns + 1, sizeof *c->P)) && (c->Rr = calloc(nr * nr, sizeof *c->Rr)),
                      UK_ERR_NOMEM, "couple: out of memory");
    for (size_t j = 0; j < ns; j++) {
        for (size_t i = 0; i < ns; i++) c->D[j * ns + i] = c->tphi[j * n + (size_t)c->surf[i]];
        for (size_t i = 0; i < nr; i++) c->P[j * nr + i] = c->tphi[j * n + (size_t)c->rnode[i]];
    }
    for (size_t k = 0; k < nr; k++) {
        for (size_t i = 0; i < ns; i++) c->Q[k * ns + i] = c->tq[k * n + (size_t)c->surf[i]];
        for (size_t i = 0; i < nr; i++) c->Rr[k * nr + i] = c->tq[k * n + (size_t)c->rnode[i]];
    }
cleanup:
    if (phi_blk != c->tab_phi) {
        free(phi_blk);
        free(q_blk);
    }
    return status;
}

/* The added-mass system.  Roof-node normal accelerations alpha satisfy
 *   alpha = N W M^-1 (F_rest + G p_d),  p_d = -rho (Rr alpha + c) + lambda,
 * so (I + rho T Rr) alpha [- T 1 lambda] = N W M^-1 F_rest - rho T c with
 * T = N W M^-1 G; full cover adds compat . alpha = 0 for lambda. */
static int build_added_mass(uk_couple *c)
{
    const size_t nr = c->nr, na = nr + (size_t)c->pure;
    if (!c->T)
        UK_CHECK((c->T = calloc(nr * nr, sizeof *c->T)) && (c->K = calloc(na * na, sizeof *c->K)) &&
                     (c->ipiv = calloc(na, sizeof *c->ipiv)) && (c->unit_f = calloc(nr, sizeof *c->unit_f)) &&
                     (c->TR = calloc(nr * nr, sizeof *c->TR)),
                 UK_ERR_NOMEM, "couple: out of memory for the %zu x %zu added-mass system", na, na);
    double *pe = c->cb_rhs; /* nr scratch */
    size_t nm = 0;
    const double *phit = c->roof->ops->basis ? c->roof->ops->basis(c->roof->impl, &nm) : NULL;
    if (phit) {
        /* a modal roof: T = G G_w^T with G[i][k] the normal motion of node i
         * in mode k (the map's rows) and G_w the same weighted by the node's
         * area (its pressure's force): one product instead of nr */
        double *G = malloc(nr * nm * sizeof *G), *Gw = malloc(nr * nm * sizeof *Gw);
        UK_CHECK(G && Gw, UK_ERR_NOMEM, "couple: out of memory for the %zu x %zu modal map", nr, nm);
        const size_t n3 = 3 * c->np;
        const double *w = c->nodes->weight;
        for (size_t k = 0; k < nm; k++)
            for (size_t i = 0; i < nr; i++) {
                const double *n = &c->nr_normal[3 * i];
                double g = 0.0;
                for (size_t q = c->w_start[i]; q < c->w_start[i + 1]; q++) {
                    const double *ph = &phit[k * n3 + 3 * (size_t)c->w_part[q]];
                    g += c->w_val[q] * (n[0] * ph[0] + n[1] * ph[1] + n[2] * ph[2]);
                }
                G[k * nr + i] = g;
                Gw[k * nr + i] = g * w[c->rnode[i]];
            }
        /* T[i][j] = sum_k G[i][k] Gw[j][k] */
        uk_dense_gemm_nt((int)nr, (int)nr, (int)nm, 1.0, G, (int)nr, Gw, (int)nr, 0.0, c->T, (int)nr);
        free(G);
        free(Gw);
    } else {
        for (size_t j = 0; j < nr; j++) {
            memset(pe, 0, nr * sizeof *pe);
            pe[j] = 1.0;
            uk_couple_impl_pressure_forces(c, pe, c->acc_tmp);
            uk_couple_impl_node_accel(c, c->acc_tmp, 0, &c->T[j * nr]);
        }
    }
    /* T applied to a uniform pressure (the constraint force) */
    for (size_t i = 0; i < nr; i++) pe[i] = 1.0;
    uk_couple_impl_pressure_forces(c, pe, c->acc_tmp);
    uk_couple_impl_node_accel(c, c->acc_tmp, 0, c->unit_f);
    /* K = I + rho T Rr */
    double *TR = c->TR;
    uk_dense_gemm((int)nr, (int)nr, (int)nr, c->rho, c->T, (int)nr, c->Rr, (int)nr, 0.0, TR, (int)nr);
    for (size_t j = 0; j < nr; j++) {
        for (size_t i = 0; i < nr; i++) c->K[j * na + i] = TR[j * nr + i] + (i == j ? 1.0 : 0.0);
    }
    if (c->pure) {
        double scale = 0.0;
        for (size_t i = 0; i < nr; i++) scale = fmax(scale, fabs(c->compat[i]));
        UK_CHECK(scale > 0.0, UK_ERR_NUMERIC, "couple: full-cover roof without a volume constraint row");
        c->compat_scale = 1.0 / scale;
        for (size_t i = 0; i < nr; i++) {
            c->K[nr * na + i] = -c->unit_f[i];         /* lambda column */
            c->K[i * na + nr] = c->compat[i] * c->compat_scale; /* constraint row */
        }
        c->K[nr * na + nr] = 0.0;
    }
    UK_CALL(uk_dense_lu_factor((int)na, c->K, (int)na, c->ipiv));
    return UK_OK;
}

int uk_couple_create(const uk_liquid_params *p, const uk_mesh *mesh, const uk_roof *roof, uk_roof_model *model,
                     const uk_couple_options *opt_in, uk_couple **out)
{
    int status = UK_OK;
    uk_couple *c = NULL;
    if (!out) {
        uk_roof_model_destroy(&model);
        return UK_ERROR(UK_ERR_INPUT, "couple: no output pointer");
    }
    *out = NULL;
    if (!(p && mesh && roof && roof->n > 0 && model)) {
        uk_roof_model_destroy(&model);
        return UK_ERROR(UK_ERR_INPUT, "couple: needs the liquid, a mesh, a packed roof and its model");
    }
    if (!(c = calloc(1, sizeof *c))) {
        uk_roof_model_destroy(&model);
        return UK_ERROR(UK_ERR_NOMEM, "couple: out of memory");
    }
    c->roof = model;
    uk_couple_options_default(&c->opt);
    if (opt_in) c->opt = *opt_in;
    c->g = p->gravity;
    c->rho = p->density;
    c->mu = p->damping;
    c->mesh = mesh;
    c->draft = roof->draft;
    c->footprint = roof->footprint_area;
    c->roof_mass = roof->mass;
    c->nl = c->opt.surface == UK_SURFACE_NONLINEAR;
    if (c->nl) { /* the nodes move: a private copy of the mesh */
        UK_CALL_GOTO(uk_mesh_copy(mesh, &c->own_mesh));
        mesh = c->own_mesh;
        c->mesh = mesh;
    }

    /* ---- liquid ---- */
    const uk_bc bc[UK_TAG_COUNT] = {[UK_TAG_WALL] = UK_BC_NEUMANN, [UK_TAG_BOTTOM] = UK_BC_NEUMANN,
                                    [UK_TAG_SURFACE] = UK_BC_DIRICHLET, [UK_TAG_ROOF] = UK_BC_NEUMANN};
    UK_CALL_GOTO(uk_bem_plan_create(mesh, bc, NULL, &c->bem));
    c->nodes = uk_bem_plan_nodes(c->bem);
    c->counters.factorizations = 1;
    c->counters.assembly_s = uk_bem_plan_stats(c->bem)->assembly_s;
    c->counters.factor_s = uk_bem_plan_stats(c->bem)->factor_s;
    c->pure = uk_bem_plan_pure_neumann(c->bem);
    UK_CHECK_GOTO(!(c->nl && c->pure), UK_ERR_NOTIMPL,
                  "free_surface: nonlinear needs a free rim gap (roof.rim_gap > 0); a full cover runs linear only");
    const uk_bem_nodes *bn = c->nodes;
    c->n = bn->n;
    for (size_t i = 0; i < c->n; i++) {
        if (bn->dirichlet[i]) c->ns++;
        else if (bn->tag[i] == UK_TAG_ROOF) c->nr++;
    }
    UK_CHECK_GOTO(c->nr > 0, UK_ERR_INPUT, "couple: the mesh has no roof-wetted triangles (tag roof); mesh it with the roof");
    const size_t n = c->n, ns = c->ns, nr = c->nr, N = mesh->n_nodes;
#define ALLOC(p, count) UK_CHECK_GOTO(((p) = calloc((count) > 0 ? (count) : 1, sizeof *(p))) != NULL, UK_ERR_NOMEM, "couple: out of memory")
    ALLOC(c->surf, ns);
    ALLOC(c->rnode, nr);
    ALLOC(c->rid, n);
    ALLOC(c->xs, 3 * ns);
    ALLOC(c->xr, 3 * nr);
    ALLOC(c->nr_normal, 3 * nr);
    ALLOC(c->edge, nr);
    for (size_t i = 0, js = 0, jr = 0; i < n; i++) {
        c->rid[i] = -1;
        if (bn->dirichlet[i]) {
            memcpy(&c->xs[3 * js], &bn->x[3 * i], 3 * sizeof(double));
            c->surf[js++] = (int32_t)i;
        } else if (bn->tag[i] == UK_TAG_ROOF) {
            memcpy(&c->xr[3 * jr], &bn->x[3 * i], 3 * sizeof(double));
            memcpy(&c->nr_normal[3 * jr], &bn->normal[3 * i], 3 * sizeof(double));
            c->edge[jr] = bn->normal[3 * i + 2] < 0.5;
            c->rid[i] = (int32_t)jr;
            c->rnode[jr++] = (int32_t)i;
        }
    }
    {
        const double t1 = uk_clock_seconds();
        UK_CALL_GOTO(tabulate(c));
        c->counters.tabulate_s = uk_clock_seconds() - t1;
    }

    /* ---- roof ---- */
    c->np = roof->n;
    const size_t np = c->np;
    ALLOC(c->share, np);
    ALLOC(c->x0, 3 * np);
    for (size_t i = 0; i < np; i++)
        if (roof->layer[i] == 0) c->nb++;
    UK_CHECK_GOTO(c->nb > 0, UK_ERR_INPUT, "couple: the roof has no bottom-layer particles");
    ALLOC(c->bottom, c->nb);
    double rmax = 0.0;
    for (size_t i = 0, b = 0; i < np; i++) {
        rmax = fmax(rmax, roof->radii[i]);
        if (roof->layer[i] == 0) {
            c->bottom[b++] = (int32_t)i;
        }
    }
    UK_CHECK_GOTO(uk_roof_model_count(c->roof) == np, UK_ERR_INPUT, "couple: the roof model has %zu particles, the packed roof %zu",
                  uk_roof_model_count(c->roof), np);
    c->counters.dt_crit = c->roof->ops->critical_dt(c->roof->impl);
    c->roof_dt = c->opt.roof_dt > 0.0 ? c->opt.roof_dt : c->opt.dt_safety * c->counters.dt_crit;
    UK_CHECK_GOTO(c->roof_dt <= c->counters.dt_crit, UK_ERR_INPUT,
                  "roof.time_step: %g s is above the roof's stability limit %g s; use a step <= %g s", c->roof_dt,
                  c->counters.dt_crit, c->counters.dt_crit);
    c->counters.roof_dt = c->roof_dt;
    memcpy(c->x0, roof->positions, 3 * np * sizeof(double));

    /* ---- maps ---- */
    ALLOC(c->cb_rhs, nr + 1);
    ALLOC(c->acc_tmp, 3 * np);
    ALLOC(c->acc_part, 3 * np);
    c->share_uniform = roof->footprint_area / (double)c->nb;
    UK_CALL_GOTO(uk_couple_impl_build_maps(c, 2.0 * rmax));
    symmetrize(c);
    UK_CALL_GOTO(positive_roof(c));
    UK_CALL_GOTO(build_added_mass(c));

    /* ---- state and workspaces ---- */
    ALLOC(c->y, 2 * ns);
    c->eta = c->y;
    c->phi = c->y + ns;
    ALLOC(c->cb_y, 2 * ns);
    c->cb_eta = c->cb_y;
    c->cb_phi = c->cb_y + ns;
    ALLOC(c->cb_phit, ns);
    ALLOC(c->cb_q, nr);
    ALLOC(c->cb_phir, nr);
    ALLOC(c->cb_c, nr);
    ALLOC(c->cb_b, nr);
    ALLOC(c->alpha, nr + 1);
    ALLOC(c->alpha_lag, nr);
    ALLOC(c->pd, nr);
    ALLOC(c->fext, 3 * np);
    ALLOC(c->ftot, 3 * np);
    ALLOC(c->fhyd, 3 * np);
    UK_CALL_GOTO(uk_field_buffers_alloc(&c->fb, N));
    ALLOC(c->phi_all, n);
    ALLOC(c->q_all, n);
    ALLOC(c->phit_all, n);
    ALLOC(c->nd_disp, 3 * nr);
    ALLOC(c->t1, n > 3 * np ? n : 3 * np);
    ALLOC(c->t2, n > 3 * np ? n : 3 * np);
#undef ALLOC
    {
        uk_mesh_stats ms;
        UK_CALL_GOTO(uk_mesh_stats_compute(mesh, &ms));
        c->volume0 = ms.volume;
    }
    {
        uk_roof_equilibrium eq;
        UK_CALL_GOTO(c->roof->ops->equilibrate(c->roof->impl, roof, c->g, c->rho, c->roof_dt, c->opt.settle_time,
                                               c->opt.settle, &eq));
        c->counters.max_residual = eq.max_residual;
        c->counters.settle_s = eq.settle_s;
    }
    /* the reference shape of the coupled run (settled, at rest) */
    memcpy(c->x0, uk_roof_model_positions(c->roof), 3 * np * sizeof(double));
    c->roof_t0 = uk_roof_model_time(c->roof);
    c->t_now = 0.0;
    if (c->nl) UK_CALL_GOTO(uk_couple_nl_setup(c, p));
    *out = c;
    c = NULL;
cleanup:
    if (c) free_all(c);
    return status;
}

/* The tables on the plan's current geometry (nonlinear mode): node
 * positions and normals, the bottom triangles' normals, responses,
 * reciprocity, added mass. */
int uk_couple_impl_tables(uk_couple *c)
{
    const uk_bem_nodes *bn = c->nodes;
    for (size_t jr = 0; jr < c->nr; jr++) {
        const size_t i = (size_t)c->rnode[jr];
        memcpy(&c->xr[3 * jr], &bn->x[3 * i], 3 * sizeof(double));
        memcpy(&c->nr_normal[3 * jr], &bn->normal[3 * i], 3 * sizeof(double));
    }
    UK_CALL(tabulate(c));
    symmetrize(c);
    UK_CALL(positive_roof(c));
    UK_CALL(uk_couple_nl_positive_surface(c));
    return build_added_mass(c);
}

/* ---- queries ---- */

int uk_couple_set_roof_velocities(uk_couple *c, const double *v)
{
    UK_CHECK(c && v, UK_ERR_INPUT, "couple: no system or velocities given");
    for (size_t i = 0; i < c->np; i++) UK_CALL(c->roof->ops->set_velocity(c->roof->impl, i, &v[3 * i]));
    c->have_history = 0;
    return UK_OK;
}

size_t uk_couple_roof_count(const uk_couple *c) { return c->np; }
const uk_roof_model *uk_couple_roof_model(const uk_couple *c) { return c->roof; }
const double *uk_couple_roof_positions(const uk_couple *c) { return uk_roof_model_positions(c->roof); }
const double *uk_couple_roof_forces(const uk_couple *c)
{
    /* the model's forces and the liquid's at the last evaluation (a cache of the state) */
    const double *f = uk_roof_model_forces(c->roof);
    double *ftot = c->ftot;
    for (size_t k = 0; k < 3 * c->np; k++) ftot[k] = f[k] + c->fext[k];
    return ftot;
}
size_t uk_couple_bond_count(const uk_couple *c) { return uk_roof_model_bond_count(c->roof); }

int uk_couple_bond_forces(const uk_couple *c, double *out)
{
    c->roof->ops->bond_forces(c->roof->impl, out);
    return UK_OK;
}

size_t uk_couple_surface_count(const uk_couple *c) { return c->ns; }
const double *uk_couple_surface_elevation(const uk_couple *c) { return c->eta; }
size_t uk_couple_roof_node_count(const uk_couple *c) { return c->nr; }
const uk_couple_counters *uk_couple_counters_get(const uk_couple *c) { return &c->counters; }

double uk_couple_added_mass_ratio(uk_couple *c)
{
    /* power iteration on the explicit scheme's amplification rho T Rr */
    const size_t nr = c->nr;
    double *x = c->cb_b, *y = c->cb_c, lam = 0.0;
    for (size_t i = 0; i < nr; i++) x[i] = 1.0 + 0.1 * sin((double)i);
    for (int it = 0; it < 300; it++) {
        uk_dense_gemv((int)nr, (int)nr, 1.0, c->Rr, (int)nr, x, 0.0, c->cb_rhs);
        uk_dense_gemv((int)nr, (int)nr, c->rho, c->T, (int)nr, c->cb_rhs, 0.0, y);
        double ny = 0.0, nx = 0.0;
        for (size_t i = 0; i < nr; i++) {
            ny += y[i] * y[i];
            nx += x[i] * x[i];
        }
        lam = sqrt(ny / nx);
        for (size_t i = 0; i < nr; i++) x[i] = y[i] / sqrt(ny);
    }
    memset(x, 0, nr * sizeof *x);
    memset(y, 0, nr * sizeof *y);
    return lam;
}
