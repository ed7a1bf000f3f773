#include "uk_surface.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "uk_bem.h"
#include "uk_dense.h"
#include "uk_error.h"
#include "uk_field.h"
#include "uk_rk4.h"

struct uk_surface {
    double g, rho, mu;
    const uk_mesh *mesh;
    uk_bem_plan *bem;
    const uk_bem_nodes *nodes;
    size_t n;          /* BEM nodes */
    size_t ns;         /* surface BEM nodes */
    int32_t *surf;     /* [ns] BEM node of each surface node */
    double *xs;        /* [ns][3] m, still positions of the surface nodes */
    double *y;         /* [2 ns] state: eta [ns] then phi [ns] */
    double *eta, *phi; /* views into y */
    uk_rk4 *rk;
    double *phi_all, *q_all; /* [n] BEM data and solution */
    /* Linear mode: the BEM solution is linear in the surface potential, so it
     * is tabulated once: column j is the solution (phi on Neumann nodes, q on
     * Dirichlet nodes; n entries) for phi = 1 at surface node j.  Then every
     * stage is a matrix-vector product instead of a back-substitution. */
    double *response;  /* [ns][n] column-major */
    double *dtn;       /* [ns][ns] column-major: its surface rows (Dirichlet-to-Neumann map), for the stages */
    double *sol;       /* [n] response * phi */
    double *phit_all, *qt_all; /* [n] the dphi/dt problem */
    double volume0;    /* m^3, still liquid volume of the mesh */
    /* fields on mesh nodes */
    uk_field_buffers fb;    /* the fields on the mesh nodes */
    uk_surface_counters counters;
};

static void free_all(uk_surface *s)
{
    uk_bem_plan_destroy(&s->bem);
    free(s->surf);
    free(s->xs);
    free(s->y);
    uk_rk4_destroy(&s->rk);
    free(s->phi_all);
    free(s->response);
    free(s->dtn);
    free(s->sol);
    free(s->q_all);
    free(s->phit_all);
    free(s->qt_all);
    uk_field_buffers_free(&s->fb);
    free(s);
}

void uk_surface_destroy(uk_surface **s)
{
    if (!s || !*s) return;
    free_all(*s);
    *s = NULL;
}

int uk_surface_create(const uk_liquid_params *p, const uk_mesh *mesh, uk_surface **out)
{
    int status = UK_OK;
    *out = NULL;
    uk_surface *s = calloc(1, sizeof *s);
    UK_CHECK(s, UK_ERR_NOMEM, "out of memory");
    s->g = p->gravity;
    s->rho = p->density;
    s->mu = p->damping;
    s->mesh = mesh;

    const uk_bc bc[UK_TAG_COUNT] = {[UK_TAG_WALL] = UK_BC_NEUMANN, [UK_TAG_BOTTOM] = UK_BC_NEUMANN,
                                    [UK_TAG_SURFACE] = UK_BC_DIRICHLET, [UK_TAG_ROOF] = UK_BC_NEUMANN};
    UK_CALL_GOTO(uk_bem_plan_create(mesh, bc, NULL, &s->bem));
    s->nodes = uk_bem_plan_nodes(s->bem);
    const uk_bem_stats *st = uk_bem_plan_stats(s->bem);
    s->counters.factorizations = 1;
    s->counters.assembly_s = st->assembly_s;
    s->counters.factor_s = st->factor_s;
    s->n = s->nodes->n;

    for (size_t i = 0; i < s->n; i++)
        if (s->nodes->dirichlet[i]) s->ns++;
    UK_CHECK_GOTO(s->ns > 0, UK_ERR_INPUT, "the mesh has no free-surface triangles (tag surface)");
    size_t ns = s->ns, n = s->n, N = mesh->n_nodes;
#define ALLOC(p, count) UK_CHECK_GOTO(((p) = calloc((count), sizeof *(p))) != NULL, UK_ERR_NOMEM, "out of memory")
    ALLOC(s->surf, ns);
    ALLOC(s->xs, 3 * ns);
    ALLOC(s->y, 2 * ns);
    s->eta = s->y;
    s->phi = s->y + ns;
    UK_CALL_GOTO(uk_rk4_create(2 * ns, &s->rk));
    ALLOC(s->phi_all, n);
    ALLOC(s->response, n * ns);
    ALLOC(s->dtn, ns * ns);
    ALLOC(s->sol, n);
    ALLOC(s->q_all, n);
    ALLOC(s->phit_all, n);
    ALLOC(s->qt_all, n);
    UK_CALL_GOTO(uk_field_buffers_alloc(&s->fb, N));
#undef ALLOC
    for (size_t i = 0, j = 0; i < n; i++)
        if (s->nodes->dirichlet[i]) {
            memcpy(&s->xs[3 * j], &s->nodes->x[3 * i], 3 * sizeof *s->xs);
            s->surf[j++] = (int32_t)i;
        }
    {
        /* unit surface potentials, all solved at once */
        double *phi_blk = calloc(n * ns, sizeof *phi_blk), *q_blk = calloc(n * ns, sizeof *q_blk);
        UK_CHECK_GOTO(phi_blk && q_blk, UK_ERR_NOMEM, "out of memory for the %zu x %zu response matrix", n, ns);
        for (size_t j = 0; j < ns; j++) phi_blk[j * n + (size_t)s->surf[j]] = 1.0;
        status = uk_bem_plan_solve_many(s->bem, ns, phi_blk, q_blk);
        s->counters.solves += ns;
        for (size_t j = 0; j < ns && status == UK_OK; j++) {
            double *col = &s->response[j * n];
            const double *pj = &phi_blk[j * n], *qj = &q_blk[j * n];
            for (size_t i = 0; i < n; i++) col[i] = s->nodes->dirichlet[i] ? qj[i] : pj[i];
            for (size_t i = 0; i < ns; i++) s->dtn[j * ns + i] = qj[s->surf[i]];
        }
        free(phi_blk);
        free(q_blk);
        if (status != UK_OK) goto cleanup;
    }
    uk_mesh_stats ms;
    UK_CALL_GOTO(uk_mesh_stats_compute(mesh, &ms));
    s->volume0 = ms.volume;
    *out = s;
    s = NULL;
cleanup:
    if (s) free_all(s);
    return status;
}

int uk_surface_set_elevation(uk_surface *s, double (*eta)(double x, double y, void *ctx), void *ctx)
{
    for (size_t i = 0; i < s->ns; i++) {
        s->eta[i] = eta(s->xs[3 * i], s->xs[3 * i + 1], ctx);
        s->phi[i] = 0.0;
    }
    return UK_OK;
}

/* The BEM solution for surface potential phi: phi_all and q_all on every node
 * (walls and bottom q = 0), one product with the response matrix. */
static void solve_linear(uk_surface *s, const double *phi, double *phi_all, double *q_all)
{
    uk_dense_gemv((int)s->n, (int)s->ns, 1.0, s->response, (int)s->n, phi, 0.0, s->sol);
    s->counters.products++;
    for (size_t i = 0; i < s->n; i++) {
        if (s->nodes->dirichlet[i]) {
            q_all[i] = s->sol[i];
        } else {
            phi_all[i] = s->sol[i];
            q_all[i] = 0.0;
        }
    }
    for (size_t i = 0; i < s->ns; i++) phi_all[s->surf[i]] = phi[i];
}

/* dphi/dn on the surface for surface potential phi. */
static void surface_flux(uk_surface *s, const double *phi, double *q_out)
{
    uk_dense_gemv((int)s->ns, (int)s->ns, 1.0, s->dtn, (int)s->ns, phi, 0.0, q_out);
    s->counters.products++;
}

/* The dynamic condition: dphi/dt on the surface. */
static void surface_phi_rate(const uk_surface *s, const double a[3], const double *eta, const double *phi,
                             double *rate)
{
    for (size_t i = 0; i < s->ns; i++)
        rate[i] = -uk_excite_potential(s->g, a, s->xs[3 * i], s->xs[3 * i + 1], eta[i]) - s->mu * phi[i];
}

/* RK4 rates of y = (eta, phi): the kinematic and dynamic conditions. */
typedef struct {
    uk_surface *s;
    const uk_excite *ex;
} rates_ctx;

static int rates(void *ctx, int stage, double t, const double *y, double *dydt)
{
    rates_ctx *rc = ctx;
    uk_surface *s = rc->s;
    double a[3];
    uk_excite_eval(rc->ex, t, a);
    surface_flux(s, y + s->ns, dydt);
    surface_phi_rate(s, a, y, y + s->ns, dydt + s->ns);
    return UK_OK;
}

int uk_surface_step(uk_surface *s, double t, double dt, const uk_excite *ex)
{
    const size_t ns = s->ns;
    rates_ctx rc = {s, ex};
    UK_CALL(uk_rk4_step(s->rk, t, dt, s->y, s->y, rates, NULL, &rc));
    for (size_t i = 0; i < ns; i++)
        UK_CHECK(isfinite(s->eta[i]) && isfinite(s->phi[i]), UK_ERR_NUMERIC,
                 "the free surface became non-finite at t = %g s (time step %g s too large?)", t + dt, dt);
    return UK_OK;
}

int uk_surface_fields_at(uk_surface *s, double t, const uk_excite *ex, uk_surface_fields *out)
{
    const uk_bem_nodes *bn = s->nodes;
    const uk_mesh *m = s->mesh;
    double a[3];
    uk_excite_eval(ex, t, a);

    /* phi, q everywhere; then dphi/dt from the same matrix (rigid walls: d(dphi/dn)/dt = 0) */
    solve_linear(s, s->phi, s->phi_all, s->q_all);
    double *phi_rate = uk_rk4_scratch(s->rk);
    surface_phi_rate(s, a, s->eta, s->phi, phi_rate);
    solve_linear(s, phi_rate, s->phit_all, s->qt_all);

    memcpy(s->fb.nodes, m->nodes, 3 * m->n_nodes * sizeof *s->fb.nodes);
    memset(s->fb.eta, 0, m->n_nodes * sizeof *s->fb.eta);
    uk_field_node_values(bn, s->phi_all, s->q_all, s->fb.phi, s->fb.q);
    for (size_t i = 0; i < s->ns; i++) {
        size_t mn = (size_t)bn->mesh_node[s->surf[i]];
        s->fb.eta[mn] = s->eta[i];
        s->fb.nodes[3 * mn + 2] = m->nodes[3 * mn + 2] + s->eta[i];
    }
    /* gauge pressure from the linearised Bernoulli equation (tank frame) */
    for (size_t mn = 0; mn < m->n_nodes; mn++) {
        const double *x = &s->fb.nodes[3 * mn];
        double phit = s->phit_all[bn->first_copy[mn]];
        s->fb.pressure[mn] = -s->rho * (phit + uk_excite_potential(s->g, a, x[0], x[1], x[2]) + s->mu * s->fb.phi[mn]);
    }
    uk_field_velocity(s->mesh, s->nodes, s->phi_all, s->q_all, s->fb.velocity, s->fb.wsum);

    double ke = 0.0, pe = 0.0, dv = 0.0;
    ke = uk_field_kinetic_sum(bn, s->phi_all, s->q_all);
    for (size_t i = 0; i < s->ns; i++) {
        double w = bn->weight[s->surf[i]];
        pe += s->eta[i] * s->eta[i] * w;
        dv += s->eta[i] * w;
    }
    uk_field_output(&s->fb, 0.5 * s->rho * ke, 0.5 * s->rho * s->g * pe, s->volume0 + dv, out);
    return UK_OK;
}

int uk_surface_stable_dt(uk_surface *s, double *dt_max)
{
    /* The linear system is eta'' = -g D eta: RK4 is stable for omega dt <= 2 sqrt(2)
     * on the imaginary axis, omega_max^2 = g lambda_max(D).  lambda_max by power
     * iteration on D (its spectrum is real and positive up to round-off). */
    double *v = uk_rk4_scratch(s->rk), *w = v + s->ns;
    for (size_t i = 0; i < s->ns; i++) v[i] = 1.0 + 0.37 * sin(1.0 + 7.0 * i); /* not orthogonal to any mode */
    double lambda = 0.0;
    for (int it = 0; it < 200; it++) {
        double nv = 0.0;
        for (size_t i = 0; i < s->ns; i++) nv += v[i] * v[i];
        nv = sqrt(nv);
        for (size_t i = 0; i < s->ns; i++) v[i] /= nv;
        uk_dense_gemv((int)s->ns, (int)s->ns, 1.0, s->dtn, (int)s->ns, v, 0.0, w);
        double next = 0.0;
        for (size_t i = 0; i < s->ns; i++) next += v[i] * w[i];
        memcpy(v, w, s->ns * sizeof *v);
        if (it > 10 && fabs(next - lambda) < 1e-6 * fabs(next)) {
            lambda = next;
            break;
        }
        lambda = next;
    }
    UK_CHECK(isfinite(lambda) && lambda > 0.0, UK_ERR_NUMERIC,
             "the discrete free-surface operator has an unstable mode (dominant eigenvalue %g 1/m < 0): the mesh "
             "is too coarse for the liquid depth; reduce mesh.size", lambda);
    *dt_max = 2.0 * sqrt(2.0) / sqrt(s->g * lambda);
    return UK_OK;
}

/* (real, imaginary) pairs ordered by the real part */
static int cmp_real(const void *a, const void *b)
{
    double x = ((const double *)a)[0], y = ((const double *)b)[0];
    return x < y ? -1 : x > y;
}

int uk_surface_frequencies(const uk_surface *s, size_t max, double *omega, size_t *n)
{
    return uk_surface_frequencies_loaded(s, NULL, max, omega, n);
}

int uk_surface_frequencies_loaded(const uk_surface *s, const double *areal_mass, size_t max, double *omega,
                                  size_t *n)
{
    int status = UK_OK;
    UK_CHECK(s && omega && n && max > 0, UK_ERR_INPUT, "uk_surface_frequencies: missing argument");
    *n = 0;
    size_t ns = s->ns;
    double *a = malloc(ns * ns * sizeof *a), *wr = malloc(ns * sizeof *wr), *wi = malloc(ns * sizeof *wi);
    double *pairs = malloc(2 * ns * sizeof *pairs), *b = NULL;
    int *ipiv = NULL;
    UK_CHECK_GOTO(a && wr && wi && pairs, UK_ERR_NOMEM, "out of memory (%zu x %zu surface operator)", ns, ns);
    memcpy(a, s->dtn, ns * ns * sizeof *a);
    if (areal_mass) {
        /* a mass m on the surface: rho (phi' + g eta) = -m eta'' with eta' = D phi
         * gives g D phi = omega^2 (I + (m/rho) D) phi, so the eigenvalues of
         * (I + S D)^-1 D, S = diag(m/rho), are omega^2/g */
        b = malloc(ns * ns * sizeof *b);
        ipiv = malloc(ns * sizeof *ipiv);
        UK_CHECK_GOTO(b && ipiv, UK_ERR_NOMEM, "out of memory (%zu x %zu loaded surface operator)", ns, ns);
        for (size_t i = 0; i < ns; i++)
            UK_CHECK_GOTO(isfinite(areal_mass[i]) && areal_mass[i] >= 0.0, UK_ERR_INPUT,
                          "uk_surface_frequencies_loaded: areal mass %g kg/m^2 at surface node %zu", areal_mass[i], i);
        for (size_t j = 0; j < ns; j++)
            for (size_t i = 0; i < ns; i++) b[j * ns + i] = (i == j) + areal_mass[i] / s->rho * s->dtn[j * ns + i];
        UK_CALL_GOTO(uk_dense_lu_factor((int)ns, b, (int)ns, ipiv));
        UK_CALL_GOTO(uk_dense_lu_solve((int)ns, (int)ns, b, (int)ns, ipiv, a, (int)ns));
    }
    UK_CALL_GOTO(uk_dense_eigenvalues((int)ns, a, (int)ns, wr, wi));
    double top = 0.0;
    for (size_t i = 0; i < ns; i++) {
        pairs[2 * i] = wr[i];
        pairs[2 * i + 1] = wi[i];
        top = fmax(top, fabs(wr[i]));
    }
    qsort(pairs, ns, 2 * sizeof *pairs, cmp_real);
    /* the collocation operator is not symmetric: its short waves may pair into
     * complex eigenvalues, and a degenerate pair of the continuous problem (a
     * cylinder's cos and sin modes) into a conjugate pair with a tiny imaginary
     * part (5e-5 of the real one on the seed tank); the lowest modes, reported
     * here by their real parts, must be real to 1e-3 */
    for (size_t i = 0; i < ns && *n < max; i++) {
        double re = pairs[2 * i], im = pairs[2 * i + 1];
        if (fabs(re) <= 1e-8 * top && fabs(im) <= 1e-8 * top) continue; /* the constant potential */
        UK_CHECK_GOTO(re > 0.0 && fabs(im) <= 1e-3 * re, UK_ERR_NUMERIC,
                      "the discrete free-surface operator has a low eigenvalue %g%+gi 1/m (expected real and "
                      "positive): the mesh is too coarse for the liquid depth; reduce mesh.size", re, im);
        omega[(*n)++] = sqrt(s->g * re);
    }
cleanup:
    free(a);
    free(b);
    free(ipiv);
    free(wr);
    free(wi);
    free(pairs);
    return status;
}

size_t uk_surface_count(const uk_surface *s) { return s->ns; }
const double *uk_surface_elevation(const uk_surface *s) { return s->eta; }
const uk_surface_counters *uk_surface_counters_get(const uk_surface *s) { return &s->counters; }

const double *uk_surface_positions(const uk_surface *s) { return s->xs; }

int uk_surface_checkpoint(uk_surface *s, uk_ckpt *c)
{
    size_t ns = s->ns;
    UK_CALL(uk_ckpt_size(c, &ns));
    UK_CHECK(ns == s->ns, UK_ERR_INPUT, "checkpoint: %zu surface nodes, the mesh has %zu", ns, s->ns);
    UK_CALL(uk_ckpt_doubles(c, s->y, 2 * s->ns));
    UK_CALL(uk_ckpt_size(c, &s->counters.factorizations));
    UK_CALL(uk_ckpt_size(c, &s->counters.solves));
    return uk_ckpt_size(c, &s->counters.products);
}
