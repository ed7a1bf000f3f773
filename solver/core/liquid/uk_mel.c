#include "uk_mel.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "uk_bem.h"
#include "uk_error.h"
#include "uk_field.h"
#include "uk_mel_geom.h"
#include "uk_rk4.h"
#include "uk_vec.h"

struct uk_mel {
    double g, rho, mu, depth;
    uk_mel_options opt;
    uk_mesh *mesh;             /* private copy, moved */
    uk_bem_plan *bem;
    const uk_bem_nodes *bn;
    uk_mel_geom geo;           /* surface maps, stencils, contact line, wall nodes */
    size_t n, N, ns;           /* BEM nodes, mesh nodes, surface nodes */
    /* state and RK4 */
    double *Y;                 /* [4 ns] state: positions X [ns][3], then phi P [ns] */
    double *X, *P;             /* views into Y */
    uk_rk4 *rk;
    double *eta;               /* [ns] z of the state */
    /* BEM and derived workspaces */
    double *phi_all, *q_all;   /* [n] */
    double *grad;              /* [ns][3] grad phi on the surface */
    double *pw_v, *pw_w;       /* [ns] power iteration */
    double *phit_all, *qt_all; /* [n] */
    uk_field_buffers fb;    /* the fields on the mesh nodes */
    double volume0, epot0;
    double flux, flux_scale;
    double vol_corr;           /* m^3, sum of the volume corrections applied (the raw drift) */
    size_t steps, smoothings;
    uk_surface_counters counters;
};


void uk_mel_options_default(uk_mel_options *opt)
{
    opt->smoothing_interval = 10;
    opt->smoothing_strength = 0.1;
    opt->volume_correction = 1;
}

static void free_all(uk_mel *m)
{
    uk_mel_geom_free(&m->geo);
    uk_bem_plan_destroy(&m->bem);
    uk_mesh_destroy(&m->mesh);
    uk_rk4_destroy(&m->rk);
    uk_field_buffers_free(&m->fb);
    double *d[] = {m->Y, m->eta, m->phi_all, m->q_all, m->grad, m->pw_v, m->pw_w,
                   m->phit_all, m->qt_all};
    for (size_t k = 0; k < sizeof d / sizeof *d; k++) free(d[k]);
    free(m);
}

void uk_mel_destroy(uk_mel **m)
{
    if (!m || !*m) return;
    free_all(*m);
    *m = NULL;
}

/* ---- the BVP and the rates ---- */

static int update_and_solve(uk_mel *m, const double *X, const double *P)
{
    uk_mel_geom_apply(&m->geo, X);
    UK_CALL(uk_bem_plan_update(m->bem, m->mesh));
    const uk_bem_stats *st = uk_bem_plan_stats(m->bem);
    m->counters.factorizations++;
    m->counters.assembly_s += st->assembly_s;
    m->counters.factor_s += st->factor_s;
    const uk_bem_nodes *bn = m->bn;
    for (size_t i = 0; i < m->n; i++) {
        m->q_all[i] = 0.0;
        m->phi_all[i] = 0.0;
    }
    for (size_t i = 0; i < m->n; i++)
        if (bn->dirichlet[i]) m->phi_all[i] = P[m->geo.mesh2surf[bn->mesh_node[i]]];
    UK_CALL(uk_bem_plan_solve(m->bem, m->phi_all, m->q_all));
    m->counters.solves++;
    UK_CALL(uk_bem_flux(bn, m->mesh, m->q_all, UK_TAG_SURFACE, &m->flux, &m->flux_scale));
    return UK_OK;
}

static int rates(uk_mel *m, double t, const uk_excite *ex, const double *X, const double *P, double *dX,
                 double *dP)
{
    double a[3];
    uk_excite_eval(ex, t, a);
    /* a stage geometry that folds or leaves the tank would only make the assembly crawl */
    uk_mel_geom_apply(&m->geo, X);
    double amin, nzmin;
    uk_mel_geom_quality(&m->geo, &amin, &nzmin);
    UK_CHECK(nzmin > 0.0 && amin > 0.5, UK_ERR_NUMERIC,
             "a stage of the nonlinear free surface tangled (smallest angle %.3g deg, smallest normal z %.3g); "
             "reduce the time step or smooth more often", amin, nzmin);
    for (size_t j = 0; j < m->ns; j++)
        UK_CHECK(isfinite(X[3 * j + 2]) && X[3 * j + 2] > -m->depth, UK_ERR_NUMERIC,
                 "surface node %zu reached the bottom (z = %g m)", j, X[3 * j + 2]);
    UK_CALL(update_and_solve(m, X, P));
    UK_CALL(uk_mel_geom_gradient(&m->geo, X, P, m->q_all, m->grad));
    for (size_t j = 0; j < m->ns; j++) {
        const double *gr = &m->grad[3 * j], *x = &X[3 * j];
        double v[3] = {gr[0], gr[1], gr[2]};
        if (m->geo.cl_of[j] >= 0) uk_mel_geom_wall_project(&m->geo, (size_t)m->geo.cl_of[j], v);
        memcpy(&dX[3 * j], v, sizeof v);
        dP[j] = uk_vec_dot(v, gr) - 0.5 * uk_vec_dot(gr, gr) - uk_excite_potential(m->g, a, x[0], x[1], x[2]) - m->mu * P[j];
    }
    return UK_OK;
}

int uk_mel_create(const uk_liquid_params *p, const uk_mesh *mesh, const uk_mel_options *opt, uk_mel **out)
{
    int status = UK_OK;
    *out = NULL;
    uk_mel *m = calloc(1, sizeof *m);
    UK_CHECK(m, UK_ERR_NOMEM, "out of memory");
    if (opt)
        m->opt = *opt;
    else
        uk_mel_options_default(&m->opt);
    UK_CHECK_GOTO(m->opt.smoothing_interval >= 0 && m->opt.smoothing_strength >= 0.0 && m->opt.smoothing_strength <= 1.0,
                  UK_ERR_INPUT, "nonlinear.smoothing_interval must be >= 0 and smoothing_strength in 0..1, got %d and %g",
                  m->opt.smoothing_interval, m->opt.smoothing_strength);
    m->g = p->gravity;
    m->rho = p->density;
    m->mu = p->damping;
    m->depth = p->liquid_depth;
    m->N = mesh->n_nodes;
    UK_CALL_GOTO(uk_mesh_copy(mesh, &m->mesh));

    const uk_bc bc[UK_TAG_COUNT] = {[UK_TAG_WALL] = UK_BC_NEUMANN, [UK_TAG_BOTTOM] = UK_BC_NEUMANN,
                                    [UK_TAG_SURFACE] = UK_BC_DIRICHLET, [UK_TAG_ROOF] = UK_BC_NEUMANN};
    UK_CALL_GOTO(uk_bem_plan_create(m->mesh, bc, NULL, &m->bem));
    m->bn = uk_bem_plan_nodes(m->bem);
    {
        const uk_bem_stats *st = uk_bem_plan_stats(m->bem);
        m->counters.factorizations = 1;
        m->counters.assembly_s = st->assembly_s;
        m->counters.factor_s = st->factor_s;
    }
    m->n = m->bn->n;
    UK_CALL_GOTO(uk_mel_geom_init(&m->geo, p, m->mesh, m->bn, 0));
    m->ns = m->geo.ns;
    const size_t n = m->n, N = m->N, ns = m->ns;
#define ALLOC(p, count) UK_CHECK_GOTO(((p) = calloc((count), sizeof *(p))) != NULL, UK_ERR_NOMEM, "out of memory")
    ALLOC(m->Y, 4 * ns);
    m->X = m->Y;
    m->P = m->Y + 3 * ns;
    UK_CALL_GOTO(uk_rk4_create(4 * ns, &m->rk));
    ALLOC(m->eta, ns);
    ALLOC(m->phi_all, n);
    ALLOC(m->q_all, n);
    ALLOC(m->grad, 3 * ns);
    ALLOC(m->pw_v, ns);
    ALLOC(m->pw_w, ns);
    ALLOC(m->phit_all, n);
    ALLOC(m->qt_all, n);
    UK_CALL_GOTO(uk_field_buffers_alloc(&m->fb, N));
#undef ALLOC
    memcpy(m->X, m->geo.x0, 3 * ns * sizeof *m->X);
    m->volume0 = uk_mel_geom_volume(m->mesh);
    m->epot0 = uk_mel_geom_zmoment(m->mesh);
    *out = m;
    m = NULL;
cleanup:
    if (m) free_all(m);
    return status;
}

int uk_mel_set_elevation(uk_mel *m, double (*eta)(double x, double y, void *ctx), void *ctx)
{
    for (size_t j = 0; j < m->ns; j++) {
        m->X[3 * j] = m->geo.x0[3 * j];
        m->X[3 * j + 1] = m->geo.x0[3 * j + 1];
        m->X[3 * j + 2] = eta(m->geo.x0[3 * j], m->geo.x0[3 * j + 1], ctx);
        m->eta[j] = m->X[3 * j + 2];
        m->P[j] = 0.0;
    }
    uk_mel_geom_apply(&m->geo, m->X);
    m->volume0 = uk_mel_geom_volume(m->mesh);
    return UK_OK;
}

/* RK4 callbacks over Y = (X, P); the step's start time names a failing stage. */
typedef struct {
    uk_mel *m;
    const uk_excite *ex;
    double t_step;
} rk_ctx;

static int rk_rates(void *ctx, int stage, double t, const double *y, double *dydt)
{
    rk_ctx *rc = ctx;
    const size_t ns = rc->m->ns;
    int st = rates(rc->m, t, rc->ex, y, y + 3 * ns, dydt, dydt + 3 * ns);
    UK_CHECK(st == UK_OK, st, "nonlinear surface at t = %g s (stage %d): %s", rc->t_step, stage + 1, uk_error_message());
    return UK_OK;
}

static void rk_constrain(void *ctx, double *y) { uk_mel_geom_project_contact(&((rk_ctx *)ctx)->m->geo, y); }

int uk_mel_step(uk_mel *m, double t, double dt, const uk_excite *ex)
{
    const size_t ns = m->ns;
    rk_ctx rc = {m, ex, t};
    UK_CALL(uk_rk4_step(m->rk, t, dt, m->Y, m->Y, rk_rates, rk_constrain, &rc));
    uk_mel_geom_project_contact(&m->geo, m->X);
    m->steps++;
    if (m->opt.smoothing_interval > 0 && m->opt.smoothing_strength > 0.0 && m->steps % (size_t)m->opt.smoothing_interval == 0) {
        UK_CALL(uk_mel_geom_smooth(&m->geo, m->X, m->P, m->opt.smoothing_strength));
        m->smoothings++;
    }
    if (m->opt.volume_correction) uk_mel_geom_correct_volume(&m->geo, m->X, m->volume0, &m->vol_corr);
    for (size_t j = 0; j < ns; j++) {
        UK_CHECK(isfinite(m->X[3 * j]) && isfinite(m->X[3 * j + 1]) && isfinite(m->X[3 * j + 2]) && isfinite(m->P[j]),
                 UK_ERR_NUMERIC, "the nonlinear free surface became non-finite at t = %g s (time step %g s too large?)",
                 t + dt, dt);
        m->eta[j] = m->X[3 * j + 2];
    }
    uk_mel_geom_apply(&m->geo, m->X);
    double amin, nzmin;
    uk_mel_geom_quality(&m->geo, &amin, &nzmin);
    UK_CHECK(nzmin > 0.0 && amin > 0.5, UK_ERR_NUMERIC,
             "the nonlinear free surface tangled at t = %g s (smallest angle %.3g deg, smallest normal z %.3g); "
             "reduce the time step or smooth more often", t + dt, amin, nzmin);
    return UK_OK;
}

int uk_mel_fields_at(uk_mel *m, double t, const uk_excite *ex, uk_surface_fields *out)
{
    const uk_bem_nodes *bn = m->bn;
    const uk_mesh *me = m->mesh;
    double a[3];
    uk_excite_eval(ex, t, a);
    UK_CALL(update_and_solve(m, m->X, m->P));
    UK_CALL(uk_mel_geom_gradient(&m->geo, m->X, m->P, m->q_all, m->grad));
    uk_field_velocity(m->mesh, bn, m->phi_all, m->q_all, m->fb.velocity, m->fb.wsum);
    for (size_t j = 0; j < m->ns; j++) memcpy(&m->fb.velocity[3 * (size_t)m->geo.smesh[j]], &m->grad[3 * j], 3 * sizeof(double));
    /* phi_t: Dirichlet data from Bernoulli with p = 0, rigid walls d(phi_t)/dn = 0 */
    for (size_t i = 0; i < m->n; i++) {
        m->phit_all[i] = 0.0;
        m->qt_all[i] = 0.0;
    }
    for (size_t i = 0; i < m->n; i++)
        if (bn->dirichlet[i]) {
            int32_t j = m->geo.mesh2surf[bn->mesh_node[i]];
            const double *x = &m->X[3 * (size_t)j], *gr = &m->grad[3 * (size_t)j];
            m->phit_all[i] = -0.5 * uk_vec_dot(gr, gr) - uk_excite_potential(m->g, a, x[0], x[1], x[2]) - m->mu * m->P[j];
        }
    UK_CALL(uk_bem_plan_solve(m->bem, m->phit_all, m->qt_all));
    m->counters.solves++;
    memcpy(m->fb.nodes, me->nodes, 3 * me->n_nodes * sizeof *m->fb.nodes);
    memset(m->fb.eta, 0, me->n_nodes * sizeof *m->fb.eta);
    uk_field_node_values(bn, m->phi_all, m->q_all, m->fb.phi, m->fb.q);
    for (size_t mn = 0; mn < me->n_nodes; mn++) {
        const double *x = &me->nodes[3 * mn], *v = &m->fb.velocity[3 * mn];
        double phit = m->phit_all[bn->first_copy[mn]];
        m->fb.pressure[mn] = -m->rho * (phit + 0.5 * uk_vec_dot(v, v) + uk_excite_potential(m->g, a, x[0], x[1], x[2]) + m->mu * m->fb.phi[mn]);
    }
    for (size_t j = 0; j < m->ns; j++) {
        size_t mn = (size_t)m->geo.smesh[j];
        m->fb.eta[mn] = m->X[3 * j + 2];
        m->fb.pressure[mn] = 0.0; /* the free surface is at p = 0 by definition */
    }
    double ke = 0.0;
    ke = uk_field_kinetic_sum(bn, m->phi_all, m->q_all);
    uk_field_output(&m->fb, 0.5 * m->rho * ke, m->rho * m->g * (uk_mel_geom_zmoment(me) - m->epot0), uk_mel_geom_volume(me), out);
    return UK_OK;
}

size_t uk_mel_count(const uk_mel *m) { return m->ns; }
const double *uk_mel_elevation(const uk_mel *m) { return m->eta; }
const uk_surface_counters *uk_mel_counters_get(const uk_mel *m) { return &m->counters; }

double uk_mel_wall_elevation(const uk_mel *m, double theta)
{
    return uk_mel_geom_line_z(&m->geo, &m->geo.cl, m->X, theta);
}

int uk_mel_stable_dt(uk_mel *m, double a_z, double *dt_max)
{
    /* power iteration on the Dirichlet-to-Neumann map of the current geometry */
    UK_CALL(update_and_solve(m, m->X, m->P));
    const uk_bem_nodes *bn = m->bn;
    for (size_t j = 0; j < m->ns; j++) m->pw_v[j] = (j % 2 ? 1.0 : -1.0) * (1.0 + 0.1 * sin((double)j));
    double lambda = 0.0;
    for (int it = 0; it < 60; it++) {
        double nv = 0.0;
        for (size_t j = 0; j < m->ns; j++) nv += m->pw_v[j] * m->pw_v[j];
        nv = sqrt(nv);
        for (size_t i = 0; i < m->n; i++) m->phi_all[i] = m->q_all[i] = 0.0;
        for (size_t i = 0; i < m->n; i++)
            if (bn->dirichlet[i]) m->phi_all[i] = m->pw_v[m->geo.mesh2surf[bn->mesh_node[i]]] / nv;
        UK_CALL(uk_bem_plan_solve(m->bem, m->phi_all, m->q_all));
        m->counters.solves++;
        double num = 0.0;
        for (size_t j = 0; j < m->ns; j++) {
            m->pw_w[j] = m->q_all[m->geo.surf[j]];
            num += m->pw_w[j] * m->pw_w[j];
        }
        lambda = sqrt(num); /* |D v| with |v| = 1 */
        memcpy(m->pw_v, m->pw_w, m->ns * sizeof *m->pw_v);
    }
    double omega = sqrt((m->g + a_z) * lambda);
    *dt_max = 2.0 * sqrt(2.0) / omega;
    return UK_OK;
}

int uk_mel_diagnostics_get(const uk_mel *m, uk_mel_diagnostics *d)
{
    memset(d, 0, sizeof *d);
    d->volume = uk_mel_geom_volume(m->mesh);
    d->volume0 = m->volume0;
    d->flux = m->flux;
    d->flux_scale = m->flux_scale;
    d->volume_correction = m->vol_corr;
    uk_mel_geom_quality(&m->geo, &d->min_angle_deg, &d->min_normal_z);
    for (size_t j = 0; j < m->ns; j++) d->max_abs_eta = fmax(d->max_abs_eta, fabs(m->X[3 * j + 2]));
    d->smoothings = m->smoothings;
    d->steps = m->steps;
    return UK_OK;
}

int uk_mel_checkpoint(uk_mel *m, uk_ckpt *c)
{
    size_t ns = m->ns;
    UK_CALL(uk_ckpt_size(c, &ns));
    UK_CHECK(ns == m->ns, UK_ERR_INPUT, "checkpoint: %zu surface nodes, the mesh has %zu", ns, m->ns);
    UK_CALL(uk_ckpt_doubles(c, m->Y, 4 * ns));
    UK_CALL(uk_ckpt_doubles(c, m->eta, ns));
    double *d[] = {&m->flux, &m->flux_scale, &m->vol_corr};
    for (size_t k = 0; k < sizeof d / sizeof *d; k++) UK_CALL(uk_ckpt_doubles(c, d[k], 1));
    size_t *n[] = {&m->steps, &m->smoothings, &m->counters.factorizations, &m->counters.solves, &m->counters.products};
    for (size_t k = 0; k < sizeof n / sizeof *n; k++) UK_CALL(uk_ckpt_size(c, n[k]));
    if (c->restore) uk_mel_geom_apply(&m->geo, m->X); /* the moved mesh follows the state */
    return UK_OK;
}
