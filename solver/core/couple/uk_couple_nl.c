/* uk_couple — the nonlinear surface mode of the coupled step (scene
 * free_surface: nonlinear with a roof).  docs/coupling.md section 7.
 *
 * Rim-gap surface nodes are Lagrangian (Dirichlet, Dx/Dt = grad phi,
 * Dphi/Dt from Bernoulli with p = 0; kinematics shared with uk_mel through
 * uk_mel_geom); wall contact nodes slide on the wall, roof contact nodes
 * (surface nodes on the roof edge) move horizontally with the roof and
 * vertically with the liquid; the wetted roof nodes follow the roof (the
 * marker interpolation of the particle displacements, the same weights as
 * the velocities); wall and roof-edge nodes keep their height fractions.
 * Every liquid step re-assembles and re-factors the BEM on the moved mesh
 * and rebuilds the response tables and the added-mass system there; within
 * the step the geometry is held (the tables of the step's start), the
 * nodes move with the rates.  The roof sub-cycles inside as in the linear
 * mode; its pressure is p = -rho (phi_t + 1/2|grad phi|^2 + mu phi + a.x)
 * (the hydrostatic part as buoyancy), phi_t from the second BVP.
 * No allocation after setup. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "uk_couple_impl.h"
#include "uk_dense.h"
#include "uk_error.h"
#include "uk_field.h"
#include "uk_mel_geom.h"
#include "uk_rk4.h"
#include "uk_vec.h"

/* The nonlinear mode's own state (the shared maps, tables and the roof are
 * the coupler's, uk_couple_impl.h). */
struct uk_couple_nl {
    int nl_valid;             /* 1: mesh, BEM factors and tables are at the current state */
    double *mesh0;            /* [N][3] still node positions */
    uk_mel_geom geo;          /* rim-gap surface kinematics (shared with uk_mel) */
    int32_t *node_row;        /* [N] roof row whose displacement moves the mesh node, or -1 */
    int32_t *edge_row;        /* [n_edge] roof row of each edge-column node */
    double zroof0;            /* m, still z of the roof bottom */
    int smooth_every;         /* steps between smoothings (0 = never) */
    double smooth_s;          /* smoothing strength */
    int vol_corr_on;          /* 1: volume correction after each step */
    double vol_corr;          /* m^3, sum of the corrections applied */
    double zmom0;             /* m^4, int z dV at rest */
    size_t nl_smoothings;
    double *Y, *Y1, *dY0, *dY1, *cbY, *Yc; /* [4 ns]: X [ns][3] then phi [ns] */
    struct uk_rk4 *nl_rk;     /* the nonlinear surface's stepper [4 ns] */
    double *U0, *Um, *U1, *U_prev_mid, *Us_b, *Us_c;   /* [nr][3] roof-node velocity vectors */
    double *qv;               /* [nr] normal velocities (scratch) */
    double *grad;             /* [ns][3] grad phi on the surface */
    double *Ks0, *Ks1, *Kr0, *Kr1; /* [ns], [nr] 1/2 |grad phi|^2 at the step's ends */
    double *nl_vel, *nl_wsum; /* [N][3], [N] nodal velocity scratch */
    double rcond0;            /* BEM condition estimate at rest */
    size_t clipped_d;         /* eigenvalues of the surface block D clipped at the last rebuild */
    double clipped_d_max;
};


int uk_couple_nl_positive_surface(uk_couple *c)
{
    if (!c->nl) return UK_OK;
    /* the free surface's Dirichlet-to-Neumann map: positive in the continuum
     * (the roof block is made positive for both modes by the caller) */
    return uk_couple_impl_clip_negative(c, c->ns, c->D, c->surf, &c->nls->clipped_d, &c->nls->clipped_d_max);
}

void uk_couple_nl_free(uk_couple *c)
{
    uk_mesh_destroy(&c->own_mesh);
    if (!c->nls) return;
    uk_mel_geom_free(&c->nls->geo);
    uk_rk4_destroy(&c->nls->nl_rk);
    void *p[] = {c->nls->mesh0, c->nls->node_row, c->nls->edge_row, c->nls->Y, c->nls->Y1, c->nls->dY0, c->nls->dY1, c->nls->cbY, c->nls->Yc, c->nls->U0, c->nls->Um, c->nls->U1, c->nls->U_prev_mid, c->nls->Us_b, c->nls->Us_c, c->nls->qv,
                 c->nls->grad, c->nls->Ks0, c->nls->Ks1, c->nls->Kr0, c->nls->Kr1, c->nls->nl_vel, c->nls->nl_wsum};
    for (size_t k = 0; k < sizeof p / sizeof *p; k++) free(p[k]);
    free(c->nls);
    c->nls = NULL;
}

/* Displacement (positions x) or velocity (x = velocities, ref NULL) of roof row i. */
static void row_vec(const uk_couple *c, size_t i, const double *x, const double *ref, double out[3])
{
    out[0] = out[1] = out[2] = 0.0;
    for (size_t k = c->w_start[i]; k < c->w_start[i + 1]; k++) {
        const size_t p = (size_t)c->w_part[k];
        for (int d = 0; d < 3; d++) out[d] += c->w_val[k] * (x[3 * p + d] - (ref ? ref[3 * p + d] : 0.0));
    }
}

static void roof_velocities(const uk_couple *c, double *U)
{
    const double *v = uk_roof_model_velocities(c->roof);
    for (size_t i = 0; i < c->nr; i++) row_vec(c, i, v, NULL, &U[3 * i]);
}

/* Move the mesh: roof nodes with the roof now, the surface to state Y
 * (wall and edge nodes by their height fractions). */
static void nl_geometry(uk_couple *c, const double *Y)
{
    const double *x = uk_roof_model_positions(c->roof);
    double *nodes = c->own_mesh->nodes, d[3];
    for (size_t mn = 0; mn < c->own_mesh->n_nodes; mn++) {
        if (c->nls->node_row[mn] < 0) continue;
        row_vec(c, (size_t)c->nls->node_row[mn], x, c->x0, d);
        for (int k = 0; k < 3; k++) nodes[3 * mn + k] = c->nls->mesh0[3 * mn + k] + d[k];
    }
    for (size_t k = 0; k < c->nls->geo.edge.n; k++) {
        row_vec(c, (size_t)c->nls->edge_row[k], x, c->x0, d);
        c->nls->geo.edge.base[k] = c->nls->zroof0 + d[2];
    }
    uk_mel_geom_apply(&c->nls->geo, Y);
}

/* Roof contact nodes back onto the roof edge (horizontally), wall contact nodes onto the wall. */
static void nl_reproject(uk_couple *c, double *X)
{
    const double *x = uk_roof_model_positions(c->roof);
    for (size_t k = 0; k < c->nls->geo.jl.n; k++) {
        const size_t j = (size_t)c->nls->geo.jl.node[k];
        double d[3];
        row_vec(c, (size_t)c->rid[c->nls->geo.jl_roof[k]], x, c->x0, d);
        X[3 * j] = c->nls->geo.x0[3 * j] + d[0];
        X[3 * j + 1] = c->nls->geo.x0[3 * j + 1] + d[1];
    }
    uk_mel_geom_project_contact(&c->nls->geo, X);
}

/* Mesh, BEM factors, tables and added mass at the current state. */
static int nl_prepare(uk_couple *c)
{
    if (c->nls->nl_valid) return UK_OK;
    nl_geometry(c, c->nls->Y);
    double amin, nzmin;
    uk_mel_geom_quality(&c->nls->geo, &amin, &nzmin);
    UK_CHECK(nzmin > 0.0 && amin > 0.5, UK_ERR_NUMERIC,
             "couple (nonlinear): the rim-gap surface tangled at t = %g s (smallest angle %.3g deg, smallest normal "
             "z %.3g); reduce the time step or smooth more often", c->t_now, amin, nzmin);
    UK_CALL(uk_bem_plan_update(c->bem, c->own_mesh));
    const uk_bem_stats *st = uk_bem_plan_stats(c->bem);
    /* A one-element-wide face (a short roof edge) whose quadratic fit switches on
     * when its nodes leave two straight lines makes the assembled system jump
     * (docs/coupling.md section 7): stop instead of letting the roof diverge. */
    if (c->nls->rcond0 <= 0.0) c->nls->rcond0 = st->rcond;
    UK_CHECK(!(st->rcond < 1e-2 * c->nls->rcond0), UK_ERR_NUMERIC,
             "couple (nonlinear): the BEM system on the moved mesh at t = %g s is near-singular (condition estimate "
             "%.2e, %.2e at rest): a face one element wide (a short roof edge) switched its quadratic fit on "
             "(a known limit of the nonlinear mode, docs/coupling.md section 7)", c->t_now, st->rcond, c->nls->rcond0);
    c->counters.factorizations++;
    c->counters.assembly_s += st->assembly_s;
    c->counters.factor_s += st->factor_s;
    UK_CALL(uk_couple_impl_tables(c));
    c->nls->nl_valid = 1;
    return UK_OK;
}

int uk_couple_nl_setup(uk_couple *c, const uk_liquid_params *p)
{
    const size_t N = c->own_mesh->n_nodes, ns = c->ns, nr = c->nr;
    UK_CHECK((c->nls = calloc(1, sizeof *c->nls)) != NULL, UK_ERR_NOMEM, "couple: out of memory");
    UK_CALL(uk_mel_geom_init(&c->nls->geo, p, c->own_mesh, c->nodes, 1));
    UK_CHECK(c->nls->geo.ns == ns, UK_ERR_NOTIMPL, "couple (nonlinear): %zu surface mesh nodes for %zu Dirichlet nodes",
             c->nls->geo.ns, ns);
    for (size_t j = 0; j < ns; j++)
        UK_CHECK(c->nls->geo.surf[j] == c->surf[j], UK_ERR_NUMERIC, "couple (nonlinear): surface node order differs at %zu", j);
    UK_CHECK(c->nls->geo.jl.n >= 3, UK_ERR_INPUT, "couple (nonlinear): the rim gap has no roof contact line");
    c->nls->smooth_every = c->opt.nonlinear.smoothing_interval;
    c->nls->smooth_s = c->opt.nonlinear.smoothing_strength;
    c->nls->vol_corr_on = c->opt.nonlinear.volume_correction;
#define ALLOC(p, count) UK_CHECK(((p) = calloc((count) > 0 ? (count) : 1, sizeof *(p))) != NULL, UK_ERR_NOMEM, "couple: out of memory")
    ALLOC(c->nls->mesh0, 3 * N);
    ALLOC(c->nls->node_row, N);
    ALLOC(c->nls->edge_row, c->nls->geo.edge.n);
    ALLOC(c->nls->Y, 4 * ns);
    ALLOC(c->nls->Y1, 4 * ns);
    ALLOC(c->nls->dY0, 4 * ns);
    ALLOC(c->nls->dY1, 4 * ns);
    UK_CALL(uk_rk4_create(4 * ns, &c->nls->nl_rk));
    ALLOC(c->nls->cbY, 4 * ns);
    ALLOC(c->nls->Yc, 4 * ns);
    ALLOC(c->nls->U0, 3 * nr);
    ALLOC(c->nls->Um, 3 * nr);
    ALLOC(c->nls->U1, 3 * nr);
    ALLOC(c->nls->U_prev_mid, 3 * nr);
    ALLOC(c->nls->Us_b, 3 * nr);
    ALLOC(c->nls->Us_c, 3 * nr);
    ALLOC(c->nls->qv, nr);
    ALLOC(c->nls->grad, 3 * ns);
    ALLOC(c->nls->Ks0, ns);
    ALLOC(c->nls->Ks1, ns);
    ALLOC(c->nls->Kr0, nr);
    ALLOC(c->nls->Kr1, nr);
    ALLOC(c->nls->nl_vel, 3 * N);
    ALLOC(c->nls->nl_wsum, N);
#undef ALLOC
    memcpy(c->nls->mesh0, c->own_mesh->nodes, 3 * N * sizeof *c->nls->mesh0);
    const uk_bem_nodes *bn = c->nodes;
    c->nls->zroof0 = 0.0;
    for (size_t mn = 0; mn < N; mn++) {
        c->nls->node_row[mn] = -1;
        if (c->nls->geo.mesh2surf[mn] >= 0) continue; /* roof contact nodes move as surface nodes */
        for (int32_t b = bn->first_copy[mn]; b < bn->first_copy[mn] + bn->n_copies[mn]; b++)
            if (c->rid[b] >= 0) {
                c->nls->node_row[mn] = c->rid[b];
                c->nls->zroof0 = fmin(c->nls->zroof0, c->nls->mesh0[3 * mn + 2]);
                break;
            }
    }
    for (size_t k = 0; k < c->nls->geo.edge.n; k++) {
        c->nls->edge_row[k] = c->nls->node_row[c->nls->geo.edge.node[k]];
        UK_CHECK(c->nls->edge_row[k] >= 0, UK_ERR_NUMERIC, "couple (nonlinear): roof-edge node without a roof row");
        c->nls->geo.edge.base[k] = c->nls->zroof0;
    }
    memcpy(c->nls->Y, c->nls->geo.x0, 3 * ns * sizeof *c->nls->Y);
    c->volume0 = uk_mel_geom_volume(c->own_mesh);
    c->nls->zmom0 = uk_mel_geom_zmoment(c->own_mesh);
    c->nls->nl_valid = 0;
    return nl_prepare(c);
}

/* 1/2 |grad phi|^2 at the roof nodes for surface phi P and roof velocities U. */
static void roof_kinetic(uk_couple *c, const double *P, const double *U, double *kr)
{
    for (size_t i = 0; i < c->nr; i++) c->nls->qv[i] = uk_vec_dot(&U[3 * i], &c->nr_normal[3 * i]);
    uk_couple_impl_solve_all(c, P, c->nls->qv, c->phi_all, c->q_all);
    uk_field_velocity(c->mesh, c->nodes, c->phi_all, c->q_all, c->nls->nl_vel, c->nls->nl_wsum);
    for (size_t i = 0; i < c->nr; i++) {
        const double *v = &c->nls->nl_vel[3 * (size_t)c->nodes->mesh_node[c->rnode[i]]];
        kr[i] = 0.5 * uk_vec_dot(v, v);
    }
}

/* Rates of the surface state Y = (X, phi) with roof-node velocities U at
 * time t on the tables' geometry; ks (may be NULL) gets 1/2|grad phi|^2. */
static int nl_rates(uk_couple *c, double t, const double *Y, const double *U, double *dY, double *ks)
{
    const size_t ns = c->ns, nr = c->nr;
    const double *X = Y, *P = Y + 3 * ns;
    double *dX = dY, *dP = dY + 3 * ns, a[3];
    uk_excite_eval(c->ex, t, a);
    for (size_t i = 0; i < nr; i++) c->nls->qv[i] = uk_vec_dot(&U[3 * i], &c->nr_normal[3 * i]);
    uk_dense_gemv((int)ns, (int)ns, 1.0, c->D, (int)ns, P, 0.0, c->t2);
    uk_dense_gemv((int)ns, (int)nr, 1.0, c->Q, (int)ns, c->nls->qv, 1.0, c->t2);
    for (size_t j = 0; j < ns; j++) c->q_all[c->surf[j]] = c->t2[j];
    UK_CALL(uk_mel_geom_gradient(&c->nls->geo, X, P, c->q_all, c->nls->grad));
    for (size_t j = 0; j < ns; j++) {
        const double *gr = &c->nls->grad[3 * j], *x = &X[3 * j];
        double v[3] = {gr[0], gr[1], gr[2]};
        if (c->nls->geo.cl_of[j] >= 0) uk_mel_geom_wall_project(&c->nls->geo, (size_t)c->nls->geo.cl_of[j], v);
        if (c->nls->geo.jl_of[j] >= 0) { /* on the roof edge: horizontally with the roof */
            const double *u = &U[3 * (size_t)c->rid[c->nls->geo.jl_roof[c->nls->geo.jl_of[j]]]];
            v[0] = u[0];
            v[1] = u[1];
        }
        memcpy(&dX[3 * j], v, sizeof v);
        dP[j] = uk_vec_dot(v, gr) - 0.5 * uk_vec_dot(gr, gr) - uk_excite_potential(c->g, a, x[0], x[1], x[2]) - c->mu * P[j];
        if (ks) ks[j] = 0.5 * uk_vec_dot(gr, gr);
    }
    return UK_OK;
}

/* RK4 of the surface from c->nls->Y over [t, t + dt] with roof-node velocities
 * U0, Um, U1 at t, t + dt/2, t + dt; result into Yo; the first stage's rates
 * stay in the stepper and its kinetic term in Ks0. */
typedef struct {
    uk_couple *c;
    const double *U[4]; /* roof-node velocities of each stage */
} nl_rk_ctx;

static int nl_stage_rates(void *ctx, int stage, double t, const double *y, double *dydt)
{
    nl_rk_ctx *rc = ctx;
    return nl_rates(rc->c, t, y, rc->U[stage], dydt, stage == 0 ? rc->c->nls->Ks0 : NULL);
}

static void nl_constrain(void *ctx, double *y) { uk_mel_geom_project_contact(&((nl_rk_ctx *)ctx)->c->nls->geo, y); }

static int nl_rk4(uk_couple *c, double t, double dt, const double *U0, const double *Um, const double *U1, double *Yo)
{
    nl_rk_ctx rc = {c, {U0, Um, Um, U1}};
    return uk_rk4_step(c->nls->nl_rk, t, dt, c->nls->Y, Yo, nl_stage_rates, nl_constrain, &rc);
}

void uk_couple_nl_surface_at(uk_couple *c, double s, const double a[3], double *phi, double *phit, double *kr)
{
    const size_t ns = c->ns, n4 = 4 * ns;
    const double dt = c->step_dt;
    const double h00 = (1.0 + 2.0 * s) * (1.0 - s) * (1.0 - s), h10 = s * (1.0 - s) * (1.0 - s) * dt;
    const double h01 = s * s * (3.0 - 2.0 * s), h11 = s * s * (s - 1.0) * dt;
    if (dt > 0.0)
        for (size_t i = 0; i < n4; i++) c->nls->cbY[i] = h00 * c->nls->Y[i] + h10 * c->nls->dY0[i] + h01 * c->nls->Y1[i] + h11 * c->nls->dY1[i];
    else
        memcpy(c->nls->cbY, c->nls->Y, n4 * sizeof *c->nls->cbY);
    const double w1 = dt > 0.0 ? s : 0.0, w0 = 1.0 - w1;
    for (size_t j = 0; j < ns; j++) {
        const double *x = &c->nls->cbY[3 * j], p = c->nls->cbY[3 * ns + j];
        phi[j] = p;
        phit[j] = -(w0 * c->nls->Ks0[j] + w1 * c->nls->Ks1[j]) - uk_excite_potential(c->g, a, x[0], x[1], x[2]) - c->mu * p;
    }
    for (size_t i = 0; i < c->nr; i++) kr[i] = w0 * c->nls->Kr0[i] + w1 * c->nls->Kr1[i];
}

int uk_couple_nl_step(uk_couple *c, double t, double dt, const uk_excite *ex)
{
    c->ex = ex;
    const size_t ns = c->ns, nr = c->nr, n4 = 4 * ns;
    const size_t m = uk_couple_substeps(dt, c->roof_dt, 1);
    const double h = dt / (double)m;
    c->roof_t0 = uk_roof_model_time(c->roof) - t;
    c->t_now = t;
    UK_CALL(nl_prepare(c)); /* geometry and tables at t */

    /* predictor: roof-node velocities extrapolated from the last step */
    roof_velocities(c, c->nls->U0);
    for (size_t i = 0; i < 3 * nr; i++) {
        c->nls->Um[i] = c->have_history ? 2.0 * c->nls->U0[i] - c->nls->U_prev_mid[i] : c->nls->U0[i];
        c->nls->U1[i] = c->have_history ? 3.0 * c->nls->U0[i] - 2.0 * c->nls->U_prev_mid[i] : c->nls->U0[i];
    }
    int st = nl_rk4(c, t, dt, c->nls->U0, c->nls->Um, c->nls->U1, c->nls->Y1);
    if (st == UK_OK) {
        memcpy(c->nls->dY0, uk_rk4_stage_rates(c->nls->nl_rk, 0), n4 * sizeof *c->nls->dY0);
        st = nl_rates(c, t + dt, c->nls->Y1, c->nls->U1, c->nls->dY1, c->nls->Ks1);
    }
    if (st != UK_OK) {
        uk_error_prefix("couple (nonlinear) at t = %g s", t);
        return st;
    }
    roof_kinetic(c, c->nls->Y + 3 * ns, c->nls->U0, c->nls->Kr0);
    roof_kinetic(c, c->nls->Y1 + 3 * ns, c->nls->U1, c->nls->Kr1);
    c->step_t0 = t;
    c->step_dt = dt;

    /* the roof sub-cycles on the liquid's Hermite interpolant */
    UK_CALL(uk_couple_impl_subcycle(c, ex, t, h, m, roof_velocities, 3 * nr, c->nls->U0, c->nls->Us_b, c->nls->Us_c));

    /* corrector with the roof's actual velocities */
    st = nl_rk4(c, t, dt, c->nls->U0, c->nls->Us_b, c->nls->Us_c, c->nls->Yc);
    if (st != UK_OK) {
        uk_error_prefix("couple (nonlinear) at t = %g s", t);
        return st;
    }
    memcpy(c->nls->Y, c->nls->Yc, n4 * sizeof *c->nls->Y);
    memcpy(c->nls->U_prev_mid, c->nls->Us_b, 3 * nr * sizeof *c->nls->U_prev_mid);
    c->have_history = 1;
    c->t_now = t + dt;
    c->step_t0 = t + dt;
    c->step_dt = 0.0;
    c->counters.liquid_steps++;
    c->counters.roof_dt = h;

    /* the surface after the step: back onto the roof edge and the wall,
     * smoothing, volume */
    double *X = c->nls->Y, *P = c->nls->Y + 3 * ns;
    nl_reproject(c, X);
    if (c->nls->smooth_every > 0 && c->nls->smooth_s > 0.0 && c->counters.liquid_steps % (size_t)c->nls->smooth_every == 0) {
        nl_geometry(c, c->nls->Y);
        UK_CALL(uk_mel_geom_smooth(&c->nls->geo, X, P, c->nls->smooth_s));
        c->counters.smoothings++;
    }
    nl_geometry(c, c->nls->Y);
    if (c->nls->vol_corr_on) uk_mel_geom_correct_volume(&c->nls->geo, X, c->volume0, &c->counters.volume_correction);
    c->nls->nl_valid = 0;
    for (size_t j = 0; j < ns; j++) {
        UK_CHECK(isfinite(X[3 * j]) && isfinite(X[3 * j + 1]) && isfinite(X[3 * j + 2]) && isfinite(P[j]),
                 UK_ERR_NUMERIC, "couple (nonlinear): the free surface became non-finite at t = %g s (liquid step %g s "
                 "too large?)", t + dt, dt);
        c->eta[j] = X[3 * j + 2];
        c->phi[j] = P[j];
    }
    return UK_OK;
}

int uk_couple_nl_fields_at(uk_couple *c, double t, const uk_excite *ex, uk_surface_fields *out)
{
    UK_CALL(nl_prepare(c));
    const uk_bem_nodes *bn = c->nodes;
    const uk_mesh *m = c->own_mesh;
    const size_t N = m->n_nodes, ns = c->ns;
    const double *X = c->nls->Y, *P = c->nls->Y + 3 * ns;
    double a[3];
    uk_excite_eval(ex, t, a);
    roof_velocities(c, c->nls->U0);
    for (size_t i = 0; i < c->nr; i++) c->cb_q[i] = uk_vec_dot(&c->nls->U0[3 * i], &c->nr_normal[3 * i]);
    uk_couple_impl_solve_all(c, P, c->cb_q, c->phi_all, c->q_all);
    UK_CALL(uk_mel_geom_gradient(&c->nls->geo, X, P, c->q_all, c->nls->grad));
    for (size_t j = 0; j < ns; j++) {
        const double *x = &X[3 * j], *gr = &c->nls->grad[3 * j];
        c->cb_phit[j] = -0.5 * uk_vec_dot(gr, gr) - uk_excite_potential(c->g, a, x[0], x[1], x[2]) - c->mu * P[j];
    }
    uk_couple_impl_solve_all(c, c->cb_phit, c->alpha_lag, c->phit_all, NULL);
    uk_field_velocity(m, bn, c->phi_all, c->q_all, c->fb.velocity, c->fb.wsum);
    for (size_t j = 0; j < ns; j++) memcpy(&c->fb.velocity[3 * (size_t)c->nls->geo.smesh[j]], &c->nls->grad[3 * j], 3 * sizeof(double));
    memcpy(c->fb.nodes, m->nodes, 3 * N * sizeof *c->fb.nodes);
    uk_field_node_values(bn, c->phi_all, c->q_all, c->fb.phi, c->fb.q);
    for (size_t mn = 0; mn < N; mn++) {
        const double *xn = &m->nodes[3 * mn], *v = &c->fb.velocity[3 * mn];
        c->fb.eta[mn] = c->nls->node_row[mn] >= 0 ? xn[2] - c->nls->mesh0[3 * mn + 2] : 0.0;
        const double phit = c->phit_all[bn->first_copy[mn]];
        c->fb.pressure[mn] = -c->rho * (phit + 0.5 * uk_vec_dot(v, v) + uk_excite_potential(c->g, a, xn[0], xn[1], xn[2]) + c->mu * c->fb.phi[mn]);
    }
    for (size_t j = 0; j < ns; j++) {
        const size_t mn = (size_t)c->nls->geo.smesh[j];
        c->fb.eta[mn] = X[3 * j + 2];
        c->fb.pressure[mn] = 0.0; /* the free surface is at p = 0 */
    }
    double ke = 0.0;
    ke = uk_field_kinetic_sum(bn, c->phi_all, c->q_all);
    uk_field_output(&c->fb, 0.5 * c->rho * ke, c->rho * c->g * (uk_mel_geom_zmoment(m) - c->nls->zmom0), uk_mel_geom_volume(m), out);
    return UK_OK;
}
