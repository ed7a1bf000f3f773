/* uk_couple — the roof force evaluation (added mass), the multi-rate step and
 * the fields.  No allocation here.  Scheme: docs/coupling.md. */
#include <math.h>
#include <string.h>

#include "uk_couple_impl.h"
#include "uk_dense.h"
#include "uk_error.h"
#include "uk_field.h"

void uk_couple_impl_pressure_forces(const uk_couple *c, const double *p, double *f)
{
    memset(f, 0, 3 * c->np * sizeof *f);
    const double *w = c->nodes->weight;
    for (size_t i = 0; i < c->nr; i++) {
        const double fi = w[c->rnode[i]] * p[i];
        const double *n = &c->nr_normal[3 * i];
        for (size_t k = c->w_start[i]; k < c->w_start[i + 1]; k++) {
            const size_t pp = (size_t)c->w_part[k];
            for (int d = 0; d < 3; d++) f[3 * pp + d] += c->w_val[k] * fi * n[d];
        }
    }
}

void uk_couple_impl_node_accel(const uk_couple *c, const double *f, int state, double *alpha)
{
    /* the particles' accelerations as the roof model gives them (EDEM: f / m;
     * the linear roof: through its modes) */
    c->roof->ops->accelerations(c->roof->impl, f, state, c->acc_part);
    const double *acc = c->acc_part;
    for (size_t i = 0; i < c->nr; i++) {
        const double *n = &c->nr_normal[3 * i];
        double a = 0.0;
        for (size_t k = c->w_start[i]; k < c->w_start[i + 1]; k++) {
            const size_t p = (size_t)c->w_part[k];
            a += c->w_val[k] * (n[0] * acc[3 * p] + n[1] * acc[3 * p + 1] + n[2] * acc[3 * p + 2]);
        }
        alpha[i] = a;
    }
}

/* Roof-node normal velocities q [nr] from the particle velocities. */
static void node_velocity(const uk_couple *c, double *q)
{
    const double *v = uk_roof_model_velocities(c->roof);
    for (size_t i = 0; i < c->nr; i++) {
        const double *n = &c->nr_normal[3 * i];
        double u = 0.0;
        for (size_t k = c->w_start[i]; k < c->w_start[i + 1]; k++) {
            const size_t p = (size_t)c->w_part[k];
            u += c->w_val[k] * (n[0] * v[3 * p] + n[1] * v[3 * p + 1] + n[2] * v[3 * p + 2]);
        }
        q[i] = u;
    }
}

/* The hydrostatic restoring force of each bottom particle's own cell.  The
 * roof model's buoyancy gives every bottom particle the same share of the
 * footprint (so a uniform roof floats flat at its draft); the liquid's
 * restoring pressure rho (g + a_z) zeta acts over the particle's cell, which
 * is larger at the rim where the cells reach the wall or the roof edge.  The
 * difference, linear in the heave from rest, is added here. */
static void hydrostatic_cells(const uk_couple *c, const uk_roof_model *roof, const double ab[3], double *fh)
{
    const double *x = uk_roof_model_positions(roof);
    memset(fh, 0, 3 * c->np * sizeof *fh);
    for (size_t b = 0; b < c->nb; b++) {
        const size_t p = (size_t)c->bottom[b];
        fh[3 * p + 2] = -c->rho * (c->g + ab[2]) * (c->share[p] - c->share_uniform) * (x[3 * p + 2] - c->x0[3 * p + 2]);
        /* full cover: no wetted edge takes the horizontal pressure -rho a.x
         * of the accelerated liquid, so its resultant on the displaced
         * volume (rho V a = the roof's weight share times a / g) is given
         * here: a floating roof moves with the tank, not against it */
        if (c->pure)
            for (int d = 0; d < 2; d++) fh[3 * p + d] = c->rho * c->share_uniform * c->draft * ab[d];
    }
}

/* d(phi)/dt on the free surface (dynamic condition). */
static void surface_phi_rate(const uk_couple *c, const double a[3], const double *eta, const double *phi,
                             double *rate)
{
    for (size_t i = 0; i < c->ns; i++)
        rate[i] = -uk_excite_potential(c->g, a, c->xs[3 * i], c->xs[3 * i + 1], eta[i]) - c->mu * phi[i];
}

/* The linear free surface from c->surf_t to t with the roof's current node
 * velocities (the roof model's mid-step velocities at a force evaluation):
 * one Stormer-Verlet step of eta' = D phi + Q q, phi' = -(g + a_z) eta -
 * a_x x - a_y y - mu phi (second order, symplectic).  The surface moves at
 * the roof's sub-step, not at the liquid step: exchanging the roof's
 * velocities with the surface once per liquid step (a predictor-corrector)
 * is only conditionally stable, and a light roof in a narrow rim gap (0.39
 * kg/m^2, 1 cm gap, 0.01 s step) diverged within 2.5 s that way. */
static void advance_surface(uk_couple *c, double t)
{
    const size_t ns = c->ns;
    const double h = t - c->surf_t;
    c->surf_t = t;
    if (ns == 0) return;
    double a[3];
    uk_excite_eval(c->ex, t - h, a);
    surface_phi_rate(c, a, c->eta, c->phi, c->cb_phit);
    for (size_t i = 0; i < ns; i++) c->phi[i] += 0.5 * h * c->cb_phit[i];
    node_velocity(c, c->cb_q);
    uk_dense_gemv((int)ns, (int)ns, h, c->D, (int)ns, c->phi, 1.0, c->eta);
    uk_dense_gemv((int)ns, (int)c->nr, h, c->Q, (int)ns, c->cb_q, 1.0, c->eta);
    uk_excite_eval(c->ex, t, a);
    surface_phi_rate(c, a, c->eta, c->phi, c->cb_phit);
    for (size_t i = 0; i < ns; i++) c->phi[i] += 0.5 * h * c->cb_phit[i];
}

/* The roof force evaluation: dynamic pressure on the wetted nodes with the
 * roof-node accelerations solved together with dphi/dt (implicit) or taken
 * from the previous evaluation (explicit); forces into fext. */
int uk_couple_impl_force_cb(void *ctx, const uk_roof_model *roof, const double ab[3], double *fext)
{
    uk_couple *c = ctx;
    const size_t ns = c->ns, nr = c->nr, np = c->np;
    const double tau = uk_roof_model_time(roof) - c->roof_t0;
    /* liquid state at tau: cubic Hermite over the current liquid step */
    double s = c->step_dt > 0.0 ? (tau - c->step_t0) / c->step_dt : 0.0;
    s = s < 0.0 ? 0.0 : s > 1.0 ? 1.0 : s;
    double a[3];
    uk_excite_eval(c->ex, tau, a);
    if (c->nl) {
        /* nonlinear: surface phi, Eulerian dphi/dt and the roof's 1/2|grad phi|^2 */
        uk_couple_nl_surface_at(c, s, a, c->cb_phi, c->cb_phit, c->cb_c);
        node_velocity(c, c->cb_q);
        uk_dense_gemv((int)nr, (int)nr, 1.0, c->Rr, (int)nr, c->cb_q, 0.0, c->cb_phir);
        /* the horizontal part only: the hydrostatic one is the roof model's buoyancy */
        for (size_t i = 0; i < nr; i++) c->cb_c[i] += uk_excite_potential(c->g, a, c->xr[3 * i], c->xr[3 * i + 1], 0.0);
        uk_dense_gemv((int)nr, (int)ns, 1.0, c->P, (int)nr, c->cb_phi, 1.0, c->cb_phir);
        uk_dense_gemv((int)nr, (int)ns, 1.0, c->P, (int)nr, c->cb_phit, 1.0, c->cb_c);
        goto known;
    }
    /* linear: the free surface advances with the roof, to this evaluation's time */
    if (tau > c->surf_t + 1e-12 * (1.0 + fabs(tau))) advance_surface(c, tau);
    memcpy(c->cb_y, c->y, 2 * ns * sizeof *c->cb_y);
    surface_phi_rate(c, a, c->cb_eta, c->cb_phi, c->cb_phit);
    node_velocity(c, c->cb_q);
    /* phi on the roof, then the known part of the node pressure */
    uk_dense_gemv((int)nr, (int)nr, 1.0, c->Rr, (int)nr, c->cb_q, 0.0, c->cb_phir);
    for (size_t i = 0; i < nr; i++)
        c->cb_c[i] = uk_excite_potential(c->g, a, c->xr[3 * i], c->xr[3 * i + 1], 0.0);
    if (ns > 0) {
        uk_dense_gemv((int)nr, (int)ns, 1.0, c->P, (int)nr, c->cb_phi, 1.0, c->cb_phir);
        uk_dense_gemv((int)nr, (int)ns, 1.0, c->P, (int)nr, c->cb_phit, 1.0, c->cb_c);
    }
known:
    for (size_t i = 0; i < nr; i++) c->cb_c[i] += c->mu * c->cb_phir[i];
    /* node accelerations of the roof without the liquid's dynamic pressure */
    const double *m = uk_roof_model_masses(roof);
    hydrostatic_cells(c, roof, ab, c->fhyd);
    for (size_t p = 0; p < np; p++)
        for (int d = 0; d < 3; d++) c->acc_tmp[3 * p + d] = c->fhyd[3 * p + d] - m[p] * ab[d];
    uk_couple_impl_node_accel(c, c->acc_tmp, 1, c->cb_b);
    c->lambda = 0.0;
    if (c->opt.scheme == UK_COUPLING_IMPLICIT) {
        uk_dense_gemv((int)nr, (int)nr, -c->rho, c->T, (int)nr, c->cb_c, 0.0, c->alpha);
        for (size_t i = 0; i < nr; i++) c->alpha[i] += c->cb_b[i];
        if (c->pure) c->alpha[nr] = 0.0;
        UK_CALL(uk_dense_lu_solve((int)(nr + (size_t)c->pure), 1, c->K, (int)(nr + (size_t)c->pure), c->ipiv,
                                  c->alpha, (int)(nr + (size_t)c->pure)));
        if (c->pure) c->lambda = c->alpha[nr];
    } else {
        memcpy(c->alpha, c->alpha_lag, nr * sizeof *c->alpha);
    }
    /* p_d = -rho (Rr alpha + c) (+ lambda) */
    uk_dense_gemv((int)nr, (int)nr, 1.0, c->Rr, (int)nr, c->alpha, 0.0, c->pd);
    for (size_t i = 0; i < nr; i++) c->pd[i] = -c->rho * (c->pd[i] + c->cb_c[i]) + c->lambda;
    uk_couple_impl_pressure_forces(c, c->pd, fext);
    for (size_t k = 0; k < 3 * np; k++) fext[k] += c->fhyd[k];
    if (c->opt.scheme == UK_COUPLING_IMPLICIT) {
        memcpy(c->alpha_lag, c->alpha, nr * sizeof *c->alpha);
    } else {
        /* the accelerations this force gives: next evaluation's lagged values */
        uk_couple_impl_node_accel(c, fext, 0, c->cb_rhs);
        for (size_t i = 0; i < nr; i++) c->alpha_lag[i] = c->cb_b[i] + c->cb_rhs[i];
        if (c->pure) {
            /* mean pressure that keeps the volume: compat . alpha = 0 */
            double num = 0.0, den = 0.0;
            for (size_t i = 0; i < nr; i++) {
                num += c->compat[i] * c->alpha_lag[i];
                den += c->compat[i] * c->unit_f[i];
            }
            c->lambda = -num / den;
            for (size_t i = 0; i < nr; i++) {
                c->pd[i] += c->lambda;
                c->alpha_lag[i] += c->lambda * c->unit_f[i];
            }
            uk_couple_impl_pressure_forces(c, c->pd, fext);
            for (size_t k = 0; k < 3 * np; k++) fext[k] += c->fhyd[k];
        }
    }
    c->counters.evaluations++;
    return UK_OK;
}

int uk_couple_impl_subcycle(uk_couple *c, const uk_excite *ex, double t, double h, size_t m,
                            void (*sample)(const uk_couple *, double *), size_t n, const double *start, double *mid,
                            double *end)
{
    for (size_t k = 0; k < m; k++) {
        double a[3];
        uk_excite_eval(ex, t + ((double)k + 0.5) * h, a);
        UK_CALL(c->roof->ops->step(c->roof->impl, h, a, c->fext, uk_couple_impl_force_cb, c, c->roof, k == 0));
        c->counters.roof_steps++;
        if (m > 1 && k + 1 == m / 2) sample(c, mid);
    }
    sample(c, end);
    if (m == 1)
        for (size_t i = 0; i < n; i++) mid[i] = 0.5 * (start[i] + end[i]);
    return UK_OK;
}

int uk_couple_step(uk_couple *c, double t, double dt, const uk_excite *ex)
{
    UK_CHECK(c && ex, UK_ERR_INPUT, "couple step: no coupled system or excitation");
    UK_CHECK(dt > 0.0 && isfinite(dt), UK_ERR_INPUT, "couple step: the liquid step must be > 0 s, got %g", dt);
    if (c->nl) return uk_couple_nl_step(c, t, dt, ex);
    c->ex = ex;
    const size_t ns = c->ns;
    const size_t m = uk_couple_substeps(dt, c->roof_dt, 0);
    const double h = dt / (double)m;
    /* the roof model's clock and the liquid's agree at the step start */
    c->roof_t0 = uk_roof_model_time(c->roof) - t;
    c->surf_t = t;
    /* the roof's sub-steps; each force evaluation first brings the surface
     * to its time (advance_surface), so the two move together */
    for (size_t k = 0; k < m; k++) {
        double a[3];
        uk_excite_eval(ex, t + ((double)k + 0.5) * h, a);
        UK_CALL(c->roof->ops->step(c->roof->impl, h, a, c->fext, uk_couple_impl_force_cb, c, c->roof, k == 0));
        c->counters.roof_steps++;
    }
    if (t + dt > c->surf_t + 1e-12 * (1.0 + fabs(t + dt))) advance_surface(c, t + dt); /* round-off of the roof clock */
    c->t_now = t + dt;
    c->counters.liquid_steps++;
    c->counters.roof_dt = h;
    for (size_t i = 0; i < ns; i++)
        UK_CHECK(isfinite(c->eta[i]) && isfinite(c->phi[i]), UK_ERR_NUMERIC,
                 "couple: the free surface became non-finite at t = %g s (liquid step %g s too large, or "
                 "coupling: explicit with a light roof?)",
                 t + dt, dt);
    return UK_OK;
}

/* All-node solution for surface data s [ns] and roof data r [nr]: phi and q. */
void uk_couple_impl_solve_all(uk_couple *c, const double *sdat, const double *rdat, double *phi_all, double *q_all)
{
    const uk_bem_nodes *bn = c->nodes;
    const int n = (int)c->n;
    uk_dense_gemv(n, (int)c->nr, 1.0, c->tq, n, rdat, 0.0, c->t1);
    if (c->ns > 0) uk_dense_gemv(n, (int)c->ns, 1.0, c->tphi, n, sdat, 1.0, c->t1);
    for (size_t i = 0; i < c->n; i++) {
        if (bn->dirichlet[i]) {
            if (q_all) q_all[i] = c->t1[i];
        } else {
            phi_all[i] = c->t1[i];
            if (q_all) q_all[i] = 0.0;
        }
    }
    for (size_t i = 0; i < c->ns; i++) phi_all[c->surf[i]] = sdat[i];
    if (q_all)
        for (size_t i = 0; i < c->nr; i++) q_all[c->rnode[i]] = rdat[i];
}

int uk_couple_fields_at(uk_couple *c, double t, const uk_excite *ex, uk_surface_fields *out)
{
    if (c->nl) return uk_couple_nl_fields_at(c, t, ex, out);
    const uk_bem_nodes *bn = c->nodes;
    const uk_mesh *m = c->mesh;
    const size_t N = m->n_nodes;
    double a[3];
    uk_excite_eval(ex, t, a);
    node_velocity(c, c->cb_q);
    uk_couple_impl_solve_all(c, c->phi, c->cb_q, c->phi_all, c->q_all);
    surface_phi_rate(c, a, c->eta, c->phi, c->cb_phit);
    uk_couple_impl_solve_all(c, c->cb_phit, c->alpha_lag, c->phit_all, NULL);
    /* roof-node displacement vectors (interpolated) */
    const double *x = uk_roof_model_positions(c->roof);
    for (size_t i = 0; i < c->nr; i++) {
        double u[3] = {0.0, 0.0, 0.0};
        for (size_t k = c->w_start[i]; k < c->w_start[i + 1]; k++) {
            const size_t p = (size_t)c->w_part[k];
            for (int d = 0; d < 3; d++) u[d] += c->w_val[k] * (x[3 * p + d] - c->x0[3 * p + d]);
        }
        memcpy(&c->nd_disp[3 * i], u, sizeof u);
    }
    memcpy(c->fb.nodes, m->nodes, 3 * N * sizeof *c->fb.nodes);
    memset(c->fb.eta, 0, N * sizeof *c->fb.eta);
    uk_field_node_values(bn, c->phi_all, c->q_all, c->fb.phi, c->fb.q);
    for (size_t i = 0; i < c->nr; i++) {
        const size_t mn = (size_t)bn->mesh_node[c->rnode[i]];
        if ((size_t)c->rnode[i] != (size_t)bn->first_copy[mn] && bn->tag[bn->first_copy[mn]] == UK_TAG_ROOF) continue;
        for (int d = 0; d < 3; d++) c->fb.nodes[3 * mn + d] = m->nodes[3 * mn + d] + c->nd_disp[3 * i + d];
        c->fb.eta[mn] = c->nd_disp[3 * i + 2];
    }
    for (size_t i = 0; i < c->ns; i++) {
        const size_t mn = (size_t)bn->mesh_node[c->surf[i]];
        c->fb.eta[mn] = c->eta[i];
        c->fb.nodes[3 * mn] = m->nodes[3 * mn];
        c->fb.nodes[3 * mn + 1] = m->nodes[3 * mn + 1];
        c->fb.nodes[3 * mn + 2] = m->nodes[3 * mn + 2] + c->eta[i];
    }
    for (size_t mn = 0; mn < N; mn++) {
        const double *xn = &c->fb.nodes[3 * mn];
        const double phit = c->phit_all[bn->first_copy[mn]];
        double p = -c->rho * (phit + uk_excite_potential(c->g, a, xn[0], xn[1], xn[2]) + c->mu * c->fb.phi[mn]);
        int free_node = 0;
        for (int32_t j = bn->first_copy[mn]; j < bn->first_copy[mn] + bn->n_copies[mn]; j++)
            if (bn->dirichlet[j]) free_node = 1;
        c->fb.pressure[mn] = free_node ? 0.0 : p + c->lambda;
    }
    uk_field_velocity(c->mesh, c->nodes, c->phi_all, c->q_all, c->fb.velocity, c->fb.wsum);
    double ke = 0.0, pe = 0.0, dv = 0.0;
    ke = uk_field_kinetic_sum(bn, c->phi_all, c->q_all);
    for (size_t i = 0; i < c->ns; i++) {
        const double w = bn->weight[c->surf[i]];
        pe += c->eta[i] * c->eta[i] * w;
        dv += c->eta[i] * w;
    }
    for (size_t i = 0; i < c->nr; i++) {
        const double *n = &c->nr_normal[3 * i], *u = &c->nd_disp[3 * i];
        dv += (n[0] * u[0] + n[1] * u[1] + n[2] * u[2]) * bn->weight[c->rnode[i]];
    }
    uk_field_output(&c->fb, 0.5 * c->rho * ke, 0.5 * c->rho * c->g * pe, c->volume0 + dv, out);
    return UK_OK;
}
