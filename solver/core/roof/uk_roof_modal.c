/* uk_roof_modal — the linear roof behind the roof model's ops table
 * (uk_roof_modal.h; docs/theory.md, "The linear roof").
 *
 * Coordinates: u (6 per particle: displacement, rotation) from the packed,
 * pre-compressed state x_p; the static balance u_s at t = 0; the dynamics
 * u = u_s + Phi q with mass-normalised modes Phi (Phi^T M Phi = I).  The
 * eigenproblem is solved in the mass-scaled form A = M^-1/2 K M^-1/2. */
#include "uk_roof_modal_impl.h"
#include "uk_clock.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "uk_dense.h"
#include "uk_eigs.h"
#include "uk_error.h"
#include "uk_roof_edem.h"
#include "uk_sparse.h"
#include "uk_vec.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif



/* ---- state ---- */

static void update_x(modal_roof *r)
{
    if (r->x_ok) return;
    const int n3 = (int)(3 * r->np), nm = (int)r->nm;
    for (size_t p = 0; p < r->np; p++)
        for (int d = 0; d < 3; d++) {
            r->x[3 * p + d] = r->xp[3 * p + d] + r->us[6 * p + d];
            r->rot[3 * p + d] = r->us[6 * p + 3 + d];
        }
    uk_dense_gemv(n3, nm, 1.0, r->phit, n3, r->q, 1.0, r->x);
    uk_dense_gemv(n3, nm, 1.0, r->phir, n3, r->q, 1.0, r->rot);
    r->x_ok = r->xw_ok = 1;
}

static void update_v(modal_roof *r)
{
    if (r->v_ok) return;
    const int n3 = (int)(3 * r->np), nm = (int)r->nm;
    uk_dense_gemv(n3, nm, 1.0, r->phit, n3, r->qd, 0.0, r->v);
    r->v_ok = r->vw_ok = 1;
    r->setting = 0;
}

/* The wetted particles' rows of out = base + Phi_t c (base NULL: 0). */
static void update_wet(modal_roof *r, const double *c, const double *base, double *out)
{
    const int nw3 = (int)(3 * r->nw);
    uk_dense_gemv(nw3, (int)r->nm, 1.0, r->phitw, nw3, c, 0.0, r->tw);
    for (size_t w = 0; w < r->nw; w++) {
        const size_t p = (size_t)r->wet[w];
        for (int d = 0; d < 3; d++) out[3 * p + d] = (base ? base[3 * p + d] + r->us[6 * p + d] : 0.0) + r->tw[3 * w + d];
    }
}

/* Inside a step the caller reads the wetted particles only: their rows. */
static const double *positions_now(modal_roof *r)
{
    if (r->in_step) {
        if (!r->xw_ok && !r->x_ok) {
            update_wet(r, r->q, r->xp, r->x);
            r->xw_ok = 1;
        }
    } else {
        update_x(r);
    }
    return r->x;
}

static const double *velocities_now(modal_roof *r)
{
    if (r->in_step) {
        if (!r->vw_ok && !r->v_ok) {
            update_wet(r, r->qd, NULL, r->v);
            r->vw_ok = 1;
            r->setting = 0;
        }
    } else {
        update_v(r);
    }
    return r->v;
}

/* Own modal accelerations at the state: -W^2 q - C_m q' + the buoyancy's a_z part. */
static void evaluate(modal_roof *r)
{
    const size_t nm = r->nm;
    for (size_t k = 0; k < nm; k++) r->own[k] = -r->w2[k] * r->q[k] + r->gaz[k] * r->a[2] + r->g0[k];
    if (r->cm) uk_dense_gemv((int)nm, (int)nm, -1.0, r->cm, (int)nm, r->qd, 1.0, r->own);
    r->valid = 1;
}

/* Modal force of caller forces f [np][3] into out [nm]. */
static void project(const modal_roof *r, const double *f, double *out)
{
    if (!f) {
        memset(out, 0, r->nm * sizeof *out);
        return;
    }
    uk_dense_gemv_t((int)(3 * r->np), (int)r->nm, 1.0, r->phit, (int)(3 * r->np), f, 0.0, out);
}

static void kick(modal_roof *r, double h)
{
    for (size_t k = 0; k < r->nm; k++)
        r->qd[k] += h * (r->own[k] + r->pf[k] - r->gamma[k] * r->a[0] - r->gamma[r->nm + k] * r->a[1] -
                         r->gamma[2 * r->nm + k] * r->a[2]);
}

/* ---- ops ---- */

static size_t op_count(const void *impl) { return ((const modal_roof *)impl)->np; }
static double op_time(const void *impl) { return ((const modal_roof *)impl)->time; }
static const double *op_masses(const void *impl) { return ((const modal_roof *)impl)->m; }

static const double *op_positions(const void *impl) { return positions_now((modal_roof *)impl); /* a cache */ }

static const double *op_velocities(const void *impl) { return velocities_now((modal_roof *)impl); }

static const double *op_rotations(const void *impl)
{
    modal_roof *r = (modal_roof *)impl;
    update_x(r);
    return r->rot;
}

static const double *op_forces(const void *impl) { return ((const modal_roof *)impl)->f; }

/* The caller's forces at the state: they act on the wetted particles (the
 * coupler's contract), so only their rows are read and projected. */
static int call_forces(modal_roof *r, uk_roof_force_fn fn, void *ctx, const uk_roof_model *self, double *fext)
{
    r->in_step = 1;
    int st = fn(ctx, self, r->a, fext);
    r->in_step = 0;
    UK_CALL(st);
    const size_t nw3 = 3 * r->nw;
    for (size_t w = 0; w < r->nw; w++)
        for (int d = 0; d < 3; d++) r->tw[3 * w + d] = fext[3 * (size_t)r->wet[w] + d];
    uk_dense_gemv_t((int)nw3, (int)r->nm, 1.0, r->phitw, (int)nw3, r->tw, 0.0, r->pf);
    return UK_OK;
}

static int op_step(void *impl, double dt, const double a[3], double *fext, uk_roof_force_fn fn, void *ctx,
                   const uk_roof_model *self, int refresh)
{
    modal_roof *r = impl;
    r->recovered = 0;
    r->setting = 0;
    r->x_ok = r->v_ok = r->xw_ok = r->vw_ok = 0;
    for (int d = 0; d < 3; d++) r->a[d] = a ? a[d] : 0.0;
    /* a refresh at an unchanged state (the coupler's at each liquid step)
     * gives the caller's forces of the last evaluation again: kept */
    if (!r->valid || !fn) {
        evaluate(r);
        if (fn) UK_CALL(call_forces(r, fn, ctx, self, fext));
        else project(r, fext, r->pf);
    } else if (refresh) {
        evaluate(r); /* the own part with this step's a_z */
    }
    kick(r, 0.5 * dt);
    for (size_t k = 0; k < r->nm; k++) r->q[k] += dt * r->qd[k];
    r->time += dt;
    r->x_ok = r->v_ok = r->xw_ok = r->vw_ok = 0;
    evaluate(r);
    if (fn) UK_CALL(call_forces(r, fn, ctx, self, fext));
    r->fext = fext;
    kick(r, 0.5 * dt);
    r->v_ok = r->vw_ok = 0;
    for (size_t k = 0; k < r->nm; k++)
        UK_CHECK(isfinite(r->q[k]) && isfinite(r->qd[k]), UK_ERR_NUMERIC,
                 "linear roof: mode %zu became non-finite at t = %g s (step %g s)", k + 1, r->time, dt);
    return UK_OK;
}

/* A particle's velocity set: the change, weighted by its mass, projected on
 * the modes (q' += Phi_p^T m_p dv); setting every particle in turn gives the
 * mass-weighted projection Phi^T M v of the field. */
static int op_set_velocity(void *impl, size_t i, const double v[3])
{
    modal_roof *r = impl;
    UK_CHECK(i < r->np, UK_ERR_INPUT, "linear roof: no particle %zu", i);
    /* the changes of one run of calls are all measured from the velocities
     * before it (kept in r->v until they are next asked for): measured from
     * the updated field, each call would undo part of the ones before */
    if (!r->setting) {
        update_v(r);
        r->setting = 1;
    }
    const size_t n3 = 3 * r->np;
    double dv[3];
    for (int d = 0; d < 3; d++) dv[d] = r->m[i] * (v[d] - r->v[3 * i + d]);
    for (size_t k = 0; k < r->nm; k++) {
        const double *ph = &r->phit[k * n3 + 3 * i];
        r->qd[k] += ph[0] * dv[0] + ph[1] * dv[1] + ph[2] * dv[2];
    }
    r->v_ok = r->vw_ok = 0;
    r->valid = 0;
    return UK_OK;
}

static int op_refresh(void *impl)
{
    modal_roof *r = impl;
    if (!r->valid) evaluate(r);
    return UK_OK;
}

static void op_accelerations(const void *impl, const double *f, int state, double *acc)
{
    const modal_roof *r = impl;
    project(r, f, r->wm);
    if (state)
        for (size_t k = 0; k < r->nm; k++) r->wm[k] += r->own[k];
    if (r->in_step)
        update_wet((modal_roof *)impl, r->wm, NULL, acc); /* the caller reads the wetted particles */
    else
        uk_dense_gemv((int)(3 * r->np), (int)r->nm, 1.0, r->phit, (int)(3 * r->np), r->wm, 0.0, acc);
}

/* The kept modes' part removed from y (mass-scaled): y -= Psi Psi^T y. */
static void remove_kept(modal_roof *r, double *y)
{
    const size_t np = r->np, nm = r->nm;
    const int n3 = (int)(3 * np);
    /* Psi^T y = Phi^T M^1/2 y */
    double *t = r->work2;
    for (size_t p = 0; p < np; p++)
        for (int d = 0; d < 3; d++) {
            t[3 * p + d] = r->msq[6 * p + d] * y[6 * p + d];
            t[3 * np + 3 * p + d] = r->msq[6 * p + 3 + d] * y[6 * p + 3 + d];
        }
    uk_dense_gemv_t(n3, (int)nm, 1.0, r->phit, n3, t, 0.0, r->wm);
    uk_dense_gemv_t(n3, (int)nm, 1.0, r->phir, n3, t + 3 * np, 1.0, r->wm);
    /* y -= M^1/2 Phi (Psi^T y) */
    uk_dense_gemv(n3, (int)nm, 1.0, r->phit, n3, r->wm, 0.0, t);
    uk_dense_gemv(n3, (int)nm, 1.0, r->phir, n3, r->wm, 0.0, t + 3 * np);
    for (size_t p = 0; p < np; p++)
        for (int d = 0; d < 3; d++) {
            y[6 * p + d] -= r->msq[6 * p + d] * t[3 * p + d];
            y[6 * p + 3 + d] -= r->msq[6 * p + 3 + d] * t[3 * np + 3 * p + d];
        }
}

/* The zero-frequency modes' part removed from y (mass-scaled). */
static void remove_zero_modes(const modal_roof *r, double *y)
{
    const size_t np = r->np, n3 = 3 * np;
    for (size_t k = 0; k < r->n_zero; k++) {
        const double *pt = &r->phit[k * n3], *pr = &r->phir[k * n3];
        double c = 0.0;
        for (size_t p = 0; p < np; p++)
            for (int d = 0; d < 3; d++)
                c += r->msq[6 * p + d] * pt[3 * p + d] * y[6 * p + d] + r->msq[6 * p + 3 + d] * pr[3 * p + d] * y[6 * p + 3 + d];
        for (size_t p = 0; p < np; p++)
            for (int d = 0; d < 3; d++) {
                y[6 * p + d] -= c * r->msq[6 * p + d] * pt[3 * p + d];
                y[6 * p + 3 + d] -= c * r->msq[6 * p + 3 + d] * pr[3 * p + d];
            }
    }
}

/* u = K^-1 F restricted to the modes left out (mass-scaled solve with the
 * kept modes projected out before and after): the static correction. */
static int residual_static(modal_roof *r, const double *F, double *u)
{
    double *g = r->work;
    for (size_t i = 0; i < r->nd; i++) g[i] = F[i] / r->msq[i];
    remove_kept(r, g);
    UK_CALL(uk_sparse_solve(r->fac, g, g));
    remove_kept(r, g);
    for (size_t i = 0; i < r->nd; i++) u[i] = g[i] / r->msq[i];
    return UK_OK;
}

/* Before a record: the static correction of the modes left out, the forces,
 * the seal and the monitor. */
static int op_recover(void *impl)
{
    modal_roof *r = impl;
    if (r->recovered) return UK_OK;
    const size_t np = r->np, nd = r->nd;
    r->x_ok = r->xw_ok = 0;
    update_x(r);
    update_v(r);
    /* the loads on the particles now: the caller's, the base excitation's, the buoyancy's a_z part */
    double *F = r->corr;
    memset(F, 0, nd * sizeof *F);
    for (size_t p = 0; p < np; p++) {
        for (int d = 0; d < 3; d++) F[6 * p + d] = (r->fext ? r->fext[3 * p + d] : 0.0) - r->m[p] * r->a[d];
        F[6 * p + 2] += r->faz[p] * r->a[2];
    }
    for (size_t i = 0; i < nd; i++) F[i] += r->load0[i];
    UK_CALL(residual_static(r, F, F));
    double *u = r->utot;
    for (size_t p = 0; p < np; p++)
        for (int d = 0; d < 3; d++) {
            r->x[3 * p + d] += F[6 * p + d];
            r->rot[3 * p + d] += F[6 * p + 3 + d];
            u[6 * p + d] = r->x[3 * p + d] - r->xp[3 * p + d];
            u[6 * p + 3 + d] = r->rot[3 * p + d];
        }
    /* internal forces and loads: f0 - K u - C u' (translations) */
    memcpy(r->work, r->f0, nd * sizeof *r->work);
    UK_CALL(uk_sparse_mul(r->K, -1.0, u, 1.0, r->work));
    if (r->C) {
        memset(u, 0, nd * sizeof *u);
        for (size_t p = 0; p < np; p++)
            for (int d = 0; d < 3; d++) u[6 * p + d] = r->v[3 * p + d];
        uk_dense_gemv((int)(3 * np), (int)r->nm, 1.0, r->phir, (int)(3 * np), r->qd, 0.0, r->work2);
        for (size_t p = 0; p < np; p++)
            for (int d = 0; d < 3; d++) u[6 * p + 3 + d] = r->work2[3 * p + d];
        UK_CALL(uk_sparse_mul(r->C, -1.0, u, 1.0, r->work));
    }
    for (size_t p = 0; p < np; p++)
        for (int d = 0; d < 3; d++) r->f[3 * p + d] = r->work[6 * p + d];
    uk_roof_modal_impl_seal_tally(r);
    uk_roof_modal_impl_monitor(r);
    r->recovered = 1;
    return UK_OK;
}

/* load0 = f0 - K u_s and its modal force g0 = Phi^T load0. */
static int reference_load(modal_roof *r)
{
    const size_t np = r->np, n3 = 3 * np;
    memcpy(r->load0, r->f0, r->nd * sizeof *r->load0);
    UK_CALL(uk_sparse_mul(r->K, -1.0, r->us, 1.0, r->load0));
    double *t = r->work2;
    for (size_t p = 0; p < np; p++)
        for (int d = 0; d < 3; d++) {
            t[3 * p + d] = r->load0[6 * p + d];
            t[n3 + 3 * p + d] = r->load0[6 * p + 3 + d];
        }
    uk_dense_gemv_t((int)n3, (int)r->nm, 1.0, r->phit, (int)n3, t, 0.0, r->g0);
    uk_dense_gemv_t((int)n3, (int)r->nm, 1.0, r->phir, (int)n3, t + n3, 1.0, r->g0);
    r->valid = 0;
    return UK_OK;
}

static int op_equilibrate(void *impl, const uk_roof *roof, double gravity, double liquid_density, double dt,
                          double t_max, int settle, uk_roof_equilibrium *report)
{
    (void)roof, (void)gravity, (void)liquid_density, (void)dt, (void)t_max, (void)settle;
    modal_roof *r = impl;
    memset(report, 0, sizeof *report);
    for (size_t p = 0; p < r->np; p++)
        report->max_residual = fmax(report->max_residual, sqrt(uk_vec_dot(&r->f0[6 * p], &r->f0[6 * p])));
    /* K u_s = f0, mass-scaled, the rigid modes (zero frequency) left at
     * rest; iterative refinement removes the shift's error */
    const size_t nd = r->nd;
    double *g = r->corr, *y = r->utot, *res = r->work2;
    for (size_t i = 0; i < nd; i++) g[i] = r->f0[i] / r->msq[i];
    remove_zero_modes(r, g);
    memset(y, 0, nd * sizeof *y);
    memcpy(res, g, nd * sizeof *res);
    for (int it = 0; it < 4; it++) {
        UK_CALL(uk_sparse_solve(r->fac, res, res));
        for (size_t i = 0; i < nd; i++) y[i] += res[i];
        memcpy(res, g, nd * sizeof *res);
        UK_CALL(uk_sparse_mul(r->A, -1.0, y, 1.0, res));
    }
    remove_zero_modes(r, y);
    for (size_t i = 0; i < nd; i++) r->us[i] = y[i] / r->msq[i];
    UK_CALL(reference_load(r));
    memset(r->q, 0, r->nm * sizeof *r->q);
    memset(r->qd, 0, r->nm * sizeof *r->qd);
    r->x_ok = r->v_ok = r->xw_ok = r->vw_ok = r->valid = r->recovered = 0;
    return UK_OK;
}

static size_t op_bond_count(const void *impl) { return uk_edem_bond_count(((const modal_roof *)impl)->sys); }
static size_t op_broken_count(const void *impl) { (void)impl; return 0; }

/* N = N_packed + k_n n . (u_b - u_a): tension > 0. */
static void op_bond_forces(const void *impl, double *out)
{
    modal_roof *r = (modal_roof *)impl;
    update_x(r);
    const size_t nb = uk_edem_bond_count(r->sys);
    for (size_t k = 0; k < nb; k++) {
        double kn = 0.0, packed = 0.0;
        uk_edem_bond_springs(r->sys, k, &kn, NULL, NULL, NULL);
        out[k] = r->bond_n0[k] + kn * uk_roof_modal_impl_bond_extension(r, k, &packed);
    }
}

static void op_bonds(const void *impl, int32_t *pairs, double *rest_length)
{
    uk_edem_bond_table(((const modal_roof *)impl)->sys, pairs, rest_length);
}

/* Energies of the motion about the rest state (J). */
static void op_energy(const void *impl, double out[3])
{
    const modal_roof *r = impl;
    double ke = 0.0, pe = 0.0;
    for (size_t k = 0; k < r->nm; k++) {
        ke += 0.5 * r->qd[k] * r->qd[k];
        pe += 0.5 * r->w2[k] * r->q[k] * r->q[k];
    }
    out[0] = ke;
    out[1] = pe;
    out[2] = ke + pe;
}

/* Velocity Verlet on the modes: w h < 2 (sqrt(1 + z^2) - z) for each mode
 * with its damping ratio z. */
static double op_critical_dt(const void *impl)
{
    const modal_roof *r = impl;
    double dt = INFINITY;
    for (size_t k = 0; k < r->nm; k++) {
        const double w = sqrt(fmax(r->w2[k], 0.0));
        if (!(w > 0.0)) continue;
        const double z = r->cm ? r->cm[k * r->nm + k] / (2.0 * w) : 0.0;
        dt = fmin(dt, 2.0 / w * (sqrt(1.0 + z * z) - z));
    }
    return dt;
}

static void op_contacts(const void *impl, uk_roof_contacts *out) { *out = ((const modal_roof *)impl)->con; }

static int op_contacts_reset(void *impl)
{
    modal_roof *r = impl;
    const int seal = r->con.seal;
    memset(&r->con, 0, sizeof r->con);
    r->con.seal = seal;
    return UK_OK;
}

static void op_validity(const void *impl, uk_roof_validity *out) { *out = ((const modal_roof *)impl)->val; }

static const double *op_basis(const void *impl, size_t *modes)
{
    const modal_roof *r = impl;
    *modes = r->nm;
    return r->phit;
}

static void modal_free(modal_roof *r)
{
    if (!r) return;
    uk_edem_destroy(&r->sys);
    free(r->wet);
    uk_sparse_destroy(&r->A);
    uk_sparse_destroy(&r->K);
    uk_sparse_destroy(&r->C);
    uk_sparse_factor_destroy(&r->fac);
    double *arrays[] = {r->msq, r->xp, r->us, r->phit, r->phir, r->w2, r->cm, r->gamma, r->gaz, r->faz, r->f0,
                        r->bond_n0, r->q, r->qd, r->own, r->pf, r->x, r->v, r->rot, r->f, r->work, r->work2,
                        r->wm, r->corr, r->utot, r->radius, r->seal_e, r->freq, r->g0, r->load0, r->phitw, r->tw};
    for (size_t i = 0; i < sizeof arrays / sizeof arrays[0]; i++) free(arrays[i]);
    free(r);
}

static void op_destroy(void *impl) { modal_free(impl); }

static int op_checkpoint(void *impl, uk_ckpt *c) { return uk_roof_modal_impl_checkpoint(impl, c); }

static const uk_roof_ops modal_ops = {
    .checkpoint = op_checkpoint,
    .name = "linear",
    .count = op_count,
    .time = op_time,
    .masses = op_masses,
    .positions = op_positions,
    .velocities = op_velocities,
    .rotations = op_rotations,
    .forces = op_forces,
    .step = op_step,
    .set_velocity = op_set_velocity,
    .refresh = op_refresh,
    .equilibrate = op_equilibrate,
    .bond_count = op_bond_count,
    .broken_count = op_broken_count,
    .bond_forces = op_bond_forces,
    .bonds = op_bonds,
    .energy = op_energy,
    .critical_dt = op_critical_dt,
    .contacts = op_contacts,
    .contacts_reset = op_contacts_reset,
    .accelerations = op_accelerations,
    .basis = op_basis,
    .recover = op_recover,
    .validity = op_validity,
    .destroy = op_destroy,
};

/* The n lowest eigenpairs of the mass-scaled stiffness (dense LAPACK for a
 * small roof, shift-invert Lanczos otherwise) into val [n], vec [nd][n]. */
static int lowest_modes(modal_roof *r, size_t n, double *val, double *vec)
{
    const size_t nd = r->nd;
    if (nd > UK_MODAL_DENSE_MAX) {
        /* basis vectors only: Rayleigh-Ritz with the whole K follows, so 1e-8 (not round-off) will do */
        int st = uk_eigs_lowest(r->A, r->fac, -r->sigma, n, 1e-8, val, vec); /* the one factor */
        return st == UK_OK ? UK_OK : uk_error_prefix("linear roof: the lowest modes");
    }
    double *dense = calloc(nd * nd, sizeof *dense);
    UK_CHECK(dense, UK_ERR_NOMEM, "linear roof: out of memory for %zu coordinates", nd);
    int status = UK_OK;
    for (size_t j = 0; j < nd && status == UK_OK; j++) {
        memset(vec, 0, nd * sizeof *vec); /* column j of A through a unit vector */
        vec[j] = 1.0;
        status = uk_sparse_mul(r->A, 1.0, vec, 0.0, &dense[j * nd]);
    }
    int m = 0;
    if (status == UK_OK) status = uk_dense_sym_eig_below((int)nd, dense, (int)nd, INFINITY, (int)n, &m, val, vec, (int)nd);
    free(dense);
    return status;
}

/* The basis (docs/theory.md, "The linear roof"): load-dependent Ritz
 * vectors.  The liquid loads the roof through its bottom particles at the
 * resolution of the surface mesh, so the span holds the static response to
 * a vertical load on each patch of bottom particles one surface element
 * across, the static response to the base excitation along x, y and z, and
 * the roof's lowest modes (rigid-body and the first flexible ones); then
 * Rayleigh-Ritz with the whole stiffness (springs, seal, buoyancy).  Whatever
 * the roof's mass and stiffness, the basis follows every pattern the liquid
 * can push, and a static load of those patterns is exact.  Modes above
 * opt.cutoff (when given) are left to the static correction. */
static int reduce(modal_roof *r, const uk_roof *roof, double lambda_c)
{
    const size_t nd = r->nd, n3 = 3 * r->np, np = r->np;
    const size_t n_low = nd - 1 < UK_MODAL_LOW ? nd - 1 : UK_MODAL_LOW;
    int status = UK_OK;
    double *V = NULL, *AV = NULL, *G = NULL, *gw = NULL, *work = NULL, *lowv = NULL;
    int32_t *patch_of = NULL;
    /* the patches: a square grid of the patch size over the bottom particles */
    double lo[2] = {INFINITY, INFINITY};
    for (size_t p = 0; p < np; p++)
        if (roof->layer[p] == 0)
            for (int d = 0; d < 2; d++) lo[d] = fmin(lo[d], r->xp[3 * p + d]);
    const double h = r->opt.patch > 0.0 ? r->opt.patch : INFINITY;
    UK_CHECK_GOTO(patch_of = malloc(np * sizeof *patch_of), UK_ERR_NOMEM, "linear roof: out of memory");
    size_t n_patch = 0;
    {
        int64_t nx = 0;
        for (size_t p = 0; p < np; p++)
            if (roof->layer[p] == 0) nx = (int64_t)fmax((double)nx, floor((r->xp[3 * p] - lo[0]) / h) + 1);
        /* number the patches that hold a particle */
        int64_t ny = 0;
        for (size_t p = 0; p < np; p++)
            if (roof->layer[p] == 0) ny = (int64_t)fmax((double)ny, floor((r->xp[3 * p + 1] - lo[1]) / h) + 1);
        int32_t *id = malloc((size_t)(nx * ny > 0 ? nx * ny : 1) * sizeof *id);
        UK_CHECK_GOTO(id, UK_ERR_NOMEM, "linear roof: out of memory for %lld patches", (long long)(nx * ny));
        for (int64_t k = 0; k < nx * ny; k++) id[k] = -1;
        for (size_t p = 0; p < np; p++) {
            patch_of[p] = -1;
            if (roof->layer[p] != 0) continue;
            const int64_t ix = (int64_t)floor((r->xp[3 * p] - lo[0]) / h), iy = (int64_t)floor((r->xp[3 * p + 1] - lo[1]) / h);
            int32_t *slot = &id[ix * ny + iy];
            if (*slot < 0) *slot = (int32_t)n_patch++;
            patch_of[p] = *slot;
        }
        free(id);
    }
    /* the vectors, mass-scaled: y = (A + sigma)^-1 M^-1/2 F */
    size_t nv = n_low + n_patch + 3;
    if (nv > nd) nv = nd;
    UK_CHECK_GOTO((V = calloc(nd * nv, sizeof *V)) && (lowv = malloc(n_low * sizeof *lowv)), UK_ERR_NOMEM,
                  "linear roof: out of memory for %zu basis vectors of %zu coordinates", nv, nd);
    UK_CALL_GOTO(lowest_modes(r, n_low, lowv, V));
    size_t k = n_low;
    for (size_t q = 0; q < n_patch + 3 && k < nv; q++, k++) {
        double *y = &V[k * nd];
        for (size_t p = 0; p < np; p++) {
            if (q < n_patch) {
                if (patch_of[p] == (int32_t)q) y[6 * p + 2] = 1.0 / r->msq[6 * p + 2];
            } else {
                y[6 * p + (q - n_patch)] = r->msq[6 * p + (q - n_patch)]; /* M e_d / M^1/2 */
            }
        }
    }
    UK_CALL_GOTO(uk_sparse_solve_many(r->fac, k - n_low, &V[n_low * nd])); /* all loads in one solve */
    nv = k;
    /* orthonormalise (the Gram matrix's eigenvectors; dependent vectors dropped) */
    int lwork = 0;
    UK_CALL_GOTO(uk_dense_sym_eig_lwork((int)nv, &lwork));
    UK_CHECK_GOTO((G = malloc(nv * nv * sizeof *G)) && (gw = malloc(nv * sizeof *gw)) &&
                      (work = malloc((size_t)lwork * sizeof *work)) && (AV = malloc(nd * nv * sizeof *AV)),
                  UK_ERR_NOMEM, "linear roof: out of memory for the Ritz step of %zu vectors", nv);
    for (size_t c = 0; c < nv; c++) { /* scale each to unit length first: the Gram matrix's range */
        double nn = 0.0;
        for (size_t i = 0; i < nd; i++) nn += V[c * nd + i] * V[c * nd + i];
        nn = nn > 0.0 ? 1.0 / sqrt(nn) : 0.0;
        for (size_t i = 0; i < nd; i++) V[c * nd + i] *= nn;
    }
    uk_dense_gemm_tn((int)nv, (int)nv, (int)nd, 1.0, V, (int)nd, V, (int)nd, 0.0, G, (int)nv);
    UK_CALL_GOTO(uk_dense_sym_eig((int)nv, G, (int)nv, gw, work, lwork));
    size_t first = 0;
    while (first < nv && gw[first] <= 1e-10 * gw[nv - 1]) first++;
    const size_t nb = nv - first;
    for (size_t c = 0; c < nb; c++)
        for (size_t i = 0; i < nv; i++) G[c * nv + i] = G[(first + c) * nv + i] / sqrt(gw[first + c]);
    uk_dense_gemm((int)nd, (int)nb, (int)nv, 1.0, V, (int)nd, G, (int)nv, 0.0, AV, (int)nd); /* AV: the orthonormal basis */
    double *Q = AV;
    AV = V; /* reuse: A Q */
    V = Q;
    for (size_t c = 0; c < nb; c++) UK_CALL_GOTO(uk_sparse_mul(r->A, 1.0, &V[c * nd], 0.0, &AV[c * nd]));
    /* Rayleigh-Ritz: B = Q^T A Q = Y L Y^T, modes Q Y */
    uk_dense_gemm_tn((int)nb, (int)nb, (int)nd, 1.0, V, (int)nd, AV, (int)nd, 0.0, G, (int)nb);
    for (size_t a = 0; a < nb; a++)
        for (size_t b = a + 1; b < nb; b++) G[b * nb + a] = G[a * nb + b] = 0.5 * (G[b * nb + a] + G[a * nb + b]);
    UK_CALL_GOTO(uk_dense_sym_eig((int)nb, G, (int)nb, gw, work, lwork));
    size_t nm = nb;
    if (lambda_c > 0.0) {
        nm = 0;
        while (nm < nb && gw[nm] <= lambda_c) nm++;
        if (nm == 0) nm = 1;
    }
    r->nm = nm;
    uk_dense_gemm((int)nd, (int)nm, (int)nb, 1.0, V, (int)nd, G, (int)nb, 0.0, AV, (int)nd);
    UK_CHECK_GOTO((r->phit = malloc(n3 * nm * sizeof *r->phit)) && (r->phir = malloc(n3 * nm * sizeof *r->phir)) &&
                      (r->w2 = malloc(nm * sizeof *r->w2)) && (r->freq = malloc(nm * sizeof *r->freq)),
                  UK_ERR_NOMEM, "linear roof: out of memory for %zu modes", nm);
    const double zero = 1e-10 * gw[nb - 1];
    r->n_zero = 0;
    for (size_t m = 0; m < nm; m++) {
        r->w2[m] = gw[m] < zero ? 0.0 : gw[m];
        if (r->w2[m] == 0.0 && r->n_zero == m) r->n_zero++;
        r->freq[m] = sqrt(r->w2[m]) / (2.0 * M_PI);
        for (size_t p = 0; p < np; p++)
            for (int d = 0; d < 3; d++) {
                r->phit[m * n3 + 3 * p + d] = AV[m * nd + 6 * p + d] / r->msq[6 * p + d];
                r->phir[m * n3 + 3 * p + d] = AV[m * nd + 6 * p + 3 + d] / r->msq[6 * p + 3 + d];
            }
    }
    r->rep.modes = nm;
    r->rep.patches = n_patch;
    r->rep.highest = r->freq[nm - 1];
cleanup:
    free(V);
    free(AV);
    free(G);
    free(gw);
    free(work);
    free(lowv);
    free(patch_of);
    return status;
}

/* Modal damping Phi^T C Phi, the base excitation's and the buoyancy's modal forces. */
static int modal_loads(modal_roof *r)
{
    const size_t nm = r->nm, np = r->np, nd = r->nd, n3 = 3 * np;
    int status = UK_OK;
    UK_CHECK((r->gamma = calloc(3 * nm, sizeof *r->gamma)) && (r->gaz = calloc(nm, sizeof *r->gaz)), UK_ERR_NOMEM,
             "linear roof: out of memory");
    for (size_t k = 0; k < nm; k++)
        for (size_t p = 0; p < np; p++) {
            for (int d = 0; d < 3; d++) r->gamma[(size_t)d * nm + k] += r->m[p] * r->phit[k * n3 + 3 * p + d];
            r->gaz[k] += r->faz[p] * r->phit[k * n3 + 3 * p + 2];
        }
    if (!r->C) return UK_OK;
    double *cphi = malloc(nd * nm * sizeof *cphi), *full = malloc(nd * sizeof *full);
    UK_CHECK_GOTO(cphi && full && (r->cm = malloc(nm * nm * sizeof *r->cm)), UK_ERR_NOMEM,
                  "linear roof: out of memory for the modal damping");
    for (size_t k = 0; k < nm; k++) {
        for (size_t p = 0; p < np; p++)
            for (int d = 0; d < 3; d++) {
                full[6 * p + d] = r->phit[k * n3 + 3 * p + d];
                full[6 * p + 3 + d] = r->phir[k * n3 + 3 * p + d];
            }
        UK_CALL_GOTO(uk_sparse_mul(r->C, 1.0, full, 0.0, &cphi[k * nd]));
    }
    /* Cm[j][k] = phi_j . (C phi_k), the translational and rotational rows */
    for (size_t k = 0; k < nm; k++) {
        double *ck = &cphi[k * nd];
        for (size_t p = 0; p < np; p++)
            for (int d = 0; d < 3; d++) {
                full[3 * p + d] = ck[6 * p + d];
                full[n3 + 3 * p + d] = ck[6 * p + 3 + d];
            }
        uk_dense_gemv_t((int)n3, (int)nm, 1.0, r->phit, (int)n3, full, 0.0, &r->cm[k * nm]);
        uk_dense_gemv_t((int)n3, (int)nm, 1.0, r->phir, (int)n3, full + n3, 1.0, &r->cm[k * nm]);
    }
cleanup:
    free(cphi);
    free(full);
    return status;
}

int uk_roof_modal_create(uk_edem *sys, const uk_roof *roof, double gravity, const uk_roof_modal_options *opt,
                         uk_roof_model **out)
{
    *out = NULL;
    const double t0 = uk_clock_seconds();
    int status = UK_OK;
    uk_triplets tk = {0}, tc = {0};
    uk_roof_model *model = NULL;
    modal_roof *r = calloc(1, sizeof *r);
    if (!r) {
        uk_edem_destroy(&sys);
        return UK_ERROR(UK_ERR_NOMEM, "linear roof: out of memory");
    }
    r->sys = sys;
    UK_CHECK_GOTO(opt, UK_ERR_INPUT, "linear roof: no options");
    r->opt = *opt;
    if (!(r->opt.strain_limit > 0.0)) r->opt.strain_limit = 0.01;
    if (!(r->opt.rotation_limit > 0.0)) r->opt.rotation_limit = 0.05;
    const size_t np = uk_edem_count(sys), nd = 6 * np;
    UK_CHECK_GOTO(np >= 2 && roof && roof->n == np, UK_ERR_INPUT,
                  "linear roof: needs the packed roof of the system (%zu particles)", np);
    r->np = np;
    r->nd = nd;
    r->m = uk_edem_masses(sys);
    r->rep.dofs = nd;
    /* the state it linearises: columns pre-compressed, seal at rest there */
    UK_CALL_GOTO(uk_roof_edem_precompress(sys, roof, gravity));
    uk_edem_seal_attach(sys);
    UK_CALL_GOTO(uk_edem_refresh_forces(sys));
#define ALLOC(p, count) UK_CHECK_GOTO((p = calloc((size_t)(count) + 1, sizeof *(p))) != NULL, UK_ERR_NOMEM, "linear roof: out of memory")
    ALLOC(r->msq, nd);
    ALLOC(r->xp, 3 * np);
    ALLOC(r->us, nd);
    ALLOC(r->faz, np);
    ALLOC(r->f0, nd);
    ALLOC(r->bond_n0, uk_edem_bond_count(sys));
    ALLOC(r->x, 3 * np);
    ALLOC(r->v, 3 * np);
    ALLOC(r->rot, 3 * np);
    ALLOC(r->f, 3 * np);
    ALLOC(r->work, nd);
    ALLOC(r->work2, nd);
    ALLOC(r->corr, nd);
    ALLOC(r->utot, nd);
    ALLOC(r->radius, np);
    ALLOC(r->seal_e, 3 * np);
    const double *I = uk_edem_inertias(sys), *f = uk_edem_forces(sys), *tq = uk_edem_torques(sys);
    memcpy(r->xp, uk_edem_positions(sys), 3 * np * sizeof *r->xp);
    memcpy(r->radius, roof->radii, np * sizeof *r->radius);
    for (size_t p = 0; p < np; p++) {
        for (int d = 0; d < 3; d++) {
            r->msq[6 * p + d] = sqrt(r->m[p]);
            r->msq[6 * p + 3 + d] = sqrt(I[p]);
            r->f0[6 * p + d] = f[3 * p + d];
            r->f0[6 * p + 3 + d] = tq[3 * p + d];
        }
        uk_edem_seal_normal(sys, p, &r->seal_e[3 * p]);
    }
    uk_edem_buoyancy_rate(sys, r->faz);
    uk_edem_bond_normal_forces(sys, r->bond_n0);
    {
        uk_edem_seal_report sr;
        uk_edem_seal_info(sys, &sr);
        r->con.seal = sr.particles > 0;
    }
    /* the tangent matrices (springs, seal, buoyancy), mass-scaled, and the factor */
    UK_CALL_GOTO(uk_triplets_init(&tk, nd, 80 * np));
    UK_CALL_GOTO(uk_triplets_init(&tc, nd, 16));
    UK_CALL_GOTO(uk_edem_tangent(sys, UK_EDEM_TANGENT_ALL, &tk, &tc));
    UK_CALL_GOTO(uk_sparse_create(&tk, &r->K));
    if (tc.count > 0) UK_CALL_GOTO(uk_sparse_create(&tc, &r->C));
    double kmax = 0.0;
    for (size_t k = 0; k < tk.count; k++) {
        tk.v[k] /= r->msq[tk.i[k]] * r->msq[tk.j[k]];
        if (tk.i[k] == tk.j[k]) kmax = fmax(kmax, tk.v[k]);
    }
    UK_CALL_GOTO(uk_sparse_create(&tk, &r->A));
    /* a shift far below the roof's frequencies of interest, far above round-off of the stiffest */
    r->sigma = 1e-9 * kmax;
    UK_CALL_GOTO(uk_sparse_factor_create_blocked(r->A, r->sigma, 6, &r->fac)); /* a particle's 6 together */
    r->rep.factor_nonzeros = uk_sparse_factor_nonzeros(r->fac);
    /* the cut-off: given, or the larger of a multiple of the mesh's liquid
     * frequency and of the lightest bottom particle's heave on the buoyancy
     * (a light roof's patterns are fast dry, slow in the liquid: kept) */
    {
        uk_triplets tb;
        UK_CALL_GOTO(uk_triplets_init(&tb, nd, np));
        int st = uk_edem_tangent(sys, UK_EDEM_TANGENT_BUOYANCY, &tb, NULL);
        for (size_t k = 0; st == UK_OK && k < tb.count; k++)
            r->rep.heave = fmax(r->rep.heave, sqrt(tb.v[k] / r->m[tb.i[k] / 6]) / (2.0 * M_PI));
        uk_triplets_free(&tb);
        UK_CALL_GOTO(st);
    }
    r->rep.cutoff = opt->cutoff > 0.0 ? opt->cutoff : fmax(UK_MODAL_MESH_FACTOR * opt->mesh_frequency,
                                                           UK_MODAL_HEAVE_FACTOR * r->rep.heave);
    UK_CALL_GOTO(reduce(r, roof, r->rep.cutoff > 0.0 ? pow(2.0 * M_PI * r->rep.cutoff, 2.0) : 0.0));
    const size_t nm = r->nm;
    ALLOC(r->q, nm);
    ALLOC(r->qd, nm);
    ALLOC(r->own, nm);
    ALLOC(r->pf, nm);
    ALLOC(r->wm, nm);
    ALLOC(r->g0, nm);
    ALLOC(r->load0, nd);
#undef ALLOC
    /* the wetted (bottom-layer) particles' rows, for the coupled steps */
    for (size_t p = 0; p < np; p++) r->nw += roof->layer[p] == 0;
    UK_CHECK_GOTO((r->wet = malloc((r->nw + 1) * sizeof *r->wet)) &&
                      (r->phitw = malloc((3 * r->nw * nm + 1) * sizeof *r->phitw)) &&
                      (r->tw = malloc((3 * r->nw + 1) * sizeof *r->tw)),
                  UK_ERR_NOMEM, "linear roof: out of memory");
    for (size_t p = 0, w = 0; p < np; p++)
        if (roof->layer[p] == 0) r->wet[w++] = (int32_t)p;
    for (size_t k = 0; k < nm; k++)
        for (size_t w = 0; w < r->nw; w++)
            for (int d = 0; d < 3; d++)
                r->phitw[k * 3 * r->nw + 3 * w + d] = r->phit[k * 3 * np + 3 * (size_t)r->wet[w] + d];
    UK_CALL_GOTO(modal_loads(r));
    UK_CALL_GOTO(reference_load(r)); /* u_s = 0 until equilibrate: the packed state's imbalance is a load */
    r->val.checked = 1;
    r->val.held = 1;
    r->val.gap_min = INFINITY;
    r->val.gap_closed_t = -1.0;
    r->rep.setup_s = uk_clock_seconds() - t0;
    UK_CHECK_GOTO(model = calloc(1, sizeof *model), UK_ERR_NOMEM, "linear roof: out of memory");
    model->ops = &modal_ops;
    model->impl = r;
    r->self = model;
    *out = model;
    r = NULL;
cleanup:
    uk_triplets_free(&tk);
    uk_triplets_free(&tc);

    if (r) modal_free(r);
    return status;
}

const uk_edem *uk_roof_modal_system(const uk_roof_model *roof)
{
    return roof && roof->ops == &modal_ops ? ((const modal_roof *)roof->impl)->sys : NULL;
}

const uk_roof_modal_report *uk_roof_modal_report_get(const uk_roof_model *roof)
{
    return roof && roof->ops == &modal_ops ? &((const modal_roof *)roof->impl)->rep : NULL;
}

const double *uk_roof_modal_frequencies(const uk_roof_model *roof)
{
    return roof && roof->ops == &modal_ops ? ((const modal_roof *)roof->impl)->freq : NULL;
}

const double *uk_roof_modal_shapes(const uk_roof_model *roof, const double **rotations)
{
    const int ok = roof && roof->ops == &modal_ops;
    if (rotations) *rotations = ok ? ((const modal_roof *)roof->impl)->phir : NULL;
    return ok ? ((const modal_roof *)roof->impl)->phit : NULL;
}
