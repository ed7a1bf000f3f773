#include "uk_mel.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "uk_bem.h"
#include "uk_error.h"

#define MEL_MAX_WALL 2 /* wall faces meeting at a contact-line node (2 at a box corner) */

struct uk_mel {
    double g, rho, mu, depth;
    uk_tank_shape shape;
    double R, Lx, Ly;          /* m: cylinder radius, box half-length and half-width */
    uk_mel_options opt;
    uk_mesh *mesh;             /* private copy, moved */
    uk_bem_plan *bem;
    const uk_bem_nodes *bn;
    size_t n, N, ns;           /* BEM nodes, mesh nodes, surface nodes */
    int32_t *surf;             /* [ns] first Dirichlet BEM node of each surface node */
    int32_t *smesh;            /* [ns] mesh node of each surface node */
    int32_t *mesh2surf;        /* [N] surface index or -1 */
    double *x0;                /* [ns][3] still positions */
    int32_t *st_start, *st_node; /* two-ring stencils (surface indices, self excluded) */
    double *h;                 /* [ns] m, mean one-ring edge length */
    /* contact line */
    size_t ncl;
    int32_t *cl;               /* [ncl] surface index */
    int32_t *cl_wall;          /* [ncl][MEL_MAX_WALL] wall BEM copies (-1 unused) */
    int32_t *cl_of;            /* [ns] contact index or -1 */
    int32_t *cl_sorted;        /* [ncl] contact indices sorted by still angle */
    double *cl_theta0;         /* [ncl] still angle, sorted order */
    /* wall nodes */
    size_t nw;
    int32_t *w_node;           /* [nw] mesh node */
    int32_t *w_a, *w_b;        /* [nw] bracketing contact indices */
    double *w_theta, *w_s;     /* [nw] angle, height fraction */
    /* state and RK4 */
    double *X, *P;             /* [ns][3], [ns] */
    double *kX[4], *kP[4], *tX, *tP;
    double *eta;               /* [ns] z of the state */
    /* BEM and derived workspaces */
    double *phi_all, *q_all;   /* [n] */
    double *grad;              /* [ns][3] grad phi on the surface */
    double *fitA;              /* scratch, smoothing offsets [ns][2] */
    double *nrm;               /* [ns][3] scratch, angle-weighted surface normals (smoothing) */
    double *pw_v, *pw_w;       /* [ns] power iteration */
    double *phit_all, *qt_all; /* [n] */
    double *f_nodes, *f_phi, *f_q, *f_eta, *f_p, *f_vel, *f_wsum;
    double volume0, epot0;
    double flux, flux_scale;
    double vol_corr;           /* m^3, sum of the volume corrections applied (the raw drift) */
    size_t steps, smoothings;
    uk_surface_counters counters;
};

static inline double dot3(const double *a, const double *b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
static inline void cross3(const double *a, const double *b, double *r)
{
    r[0] = a[1] * b[2] - a[2] * b[1];
    r[1] = a[2] * b[0] - a[0] * b[2];
    r[2] = a[0] * b[1] - a[1] * b[0];
}

void uk_mel_options_default(uk_mel_options *opt)
{
    opt->smoothing_interval = 10;
    opt->smoothing_strength = 0.1;
    opt->volume_correction = 1;
}

static void free_all(uk_mel *m)
{
    uk_bem_plan_destroy(&m->bem);
    uk_mesh_destroy(&m->mesh);
    double *d[] = {m->x0, m->h, m->cl_theta0, m->w_theta, m->w_s, m->X, m->P, m->tX, m->tP, m->eta,
                   m->phi_all, m->q_all, m->grad, m->fitA, m->nrm, m->pw_v, m->pw_w, m->phit_all, m->qt_all,
                   m->f_nodes, m->f_phi, m->f_q, m->f_eta, m->f_p, m->f_vel, m->f_wsum};
    for (size_t k = 0; k < sizeof d / sizeof *d; k++) free(d[k]);
    for (int k = 0; k < 4; k++) {
        free(m->kX[k]);
        free(m->kP[k]);
    }
    int32_t *i[] = {m->surf, m->smesh, m->mesh2surf, m->st_start, m->st_node, m->cl, m->cl_wall, m->cl_of,
                    m->cl_sorted, m->w_node, m->w_a, m->w_b};
    for (size_t k = 0; k < sizeof i / sizeof *i; k++) free(i[k]);
    free(m);
}

void uk_mel_destroy(uk_mel **m)
{
    if (!m || !*m) return;
    free_all(*m);
    *m = NULL;
}

/* ---- small dense solve (normal equations of the fits) ---- */

/* Gaussian elimination with partial pivoting on k x k row-major M; 0 if singular. */
static int small_solve(int k, double *M, double *rhs)
{
    double scale = 0.0;
    for (int i = 0; i < k * k; i++) scale = fmax(scale, fabs(M[i]));
    for (int c = 0; c < k; c++) {
        int p = c;
        for (int r = c + 1; r < k; r++)
            if (fabs(M[r * k + c]) > fabs(M[p * k + c])) p = r;
        if (!(fabs(M[p * k + c]) > 1e-11 * scale)) return 0;
        if (p != c) {
            for (int j = 0; j < k; j++) {
                double t = M[c * k + j];
                M[c * k + j] = M[p * k + j];
                M[p * k + j] = t;
            }
            double t = rhs[c];
            rhs[c] = rhs[p];
            rhs[p] = t;
        }
        for (int r = c + 1; r < k; r++) {
            double f = M[r * k + c] / M[c * k + c];
            for (int j = c; j < k; j++) M[r * k + j] -= f * M[c * k + j];
            rhs[r] -= f * rhs[c];
        }
    }
    for (int c = k - 1; c >= 0; c--) {
        double s = rhs[c];
        for (int j = c + 1; j < k; j++) s -= M[c * k + j] * rhs[j];
        rhs[c] = s / M[c * k + c];
    }
    return 1;
}

/* Tangent frame (s, t) of unit normal n. */
static void tangent_frame(const double *n, double *s, double *t)
{
    double ref[3] = {1, 0, 0};
    if (fabs(n[0]) > 0.8) {
        ref[0] = 0;
        ref[1] = 1;
    }
    cross3(n, ref, s);
    double ls = sqrt(dot3(s, s));
    for (int d = 0; d < 3; d++) s[d] /= ls;
    cross3(n, s, t);
}

static double fit_weight(double u, double v) { return 1.0 / (1.0 + u * u + v * v); }

/* Quadratic least-squares fit in the tangent plane of surface node j (normal
 * n) over its stencil, positions pos ([ns][3]).
 * mode 0: gradient of f (f at the node held fixed): out[0..1] = df/du, df/dv (1/m).
 * mode 1: fitted value at the node (constant free, the node itself in the fit):
 *         out[0] = value of f; f = NULL means the normal offset (p_k - p_j).n. */
static int fit_node(const uk_mel *m, size_t j, const double *pos, const double *n, const double *f, int mode,
                    double *out, double *s, double *t)
{
    tangent_frame(n, s, t);
    const double *pj = &pos[3 * j];
    const double hs = m->h[j];
    const int32_t a = m->st_start[j], b = m->st_start[j + 1];
    const double fj = f ? f[j] : 0.0;
    for (int nb = 5; nb >= 2; nb -= 3) { /* quadratic, else linear */
        int np = nb + (mode == 1);
        double M[36] = {0}, y[6] = {0};
        if (b - a < nb + 1) continue;
        for (int32_t k = a - (mode == 1); k < b; k++) {
            double bf[6], r[3] = {0, 0, 0}, fk, wt = 1.0;
            if (k >= a) {
                int32_t i = m->st_node[k];
                for (int d = 0; d < 3; d++) r[d] = pos[3 * (size_t)i + d] - pj[d];
                fk = f ? f[i] : dot3(r, n);
            } else {
                fk = fj; /* the node itself (mode 1) */
            }
            double u = dot3(r, s) / hs, v = dot3(r, t) / hs;
            wt = fit_weight(u, v);
            int c = 0;
            if (mode == 1) bf[c++] = 1.0;
            bf[c++] = u;
            bf[c++] = v;
            if (nb == 5) {
                bf[c++] = u * u;
                bf[c++] = u * v;
                bf[c++] = v * v;
            }
            double rhs = mode == 1 ? fk : fk - fj;
            for (int p = 0; p < np; p++) {
                y[p] += wt * bf[p] * rhs;
                for (int q = 0; q < np; q++) M[p * np + q] += wt * bf[p] * bf[q];
            }
        }
        if (!small_solve(np, M, y)) continue;
        if (mode == 0) {
            out[0] = y[0] / hs;
            out[1] = y[1] / hs;
        } else {
            out[0] = y[0];
        }
        return UK_OK;
    }
    return UK_ERROR(UK_ERR_NUMERIC, "nonlinear surface: the neighbours of surface node %zu do not span a plane "
                    "(least-squares fit singular)", j);
}

/* ---- geometry ---- */

/* Put contact-line positions back onto the analytic wall (cylinder, box). */
static void project_contact(const uk_mel *m, double *X)
{
    for (size_t c = 0; c < m->ncl; c++) {
        double *x = &X[3 * (size_t)m->cl[c]];
        if (m->shape == UK_TANK_CYLINDER) {
            double r = hypot(x[0], x[1]);
            if (r > 0) {
                x[0] *= m->R / r;
                x[1] *= m->R / r;
            }
        } else if (m->shape == UK_TANK_BOX) {
            const double *x0 = &m->x0[3 * (size_t)m->cl[c]];
            if (fabs(fabs(x0[0]) - m->Lx) < 1e-9 * m->Lx) x[0] = copysign(m->Lx, x0[0]);
            if (fabs(fabs(x0[1]) - m->Ly) < 1e-9 * m->Ly) x[1] = copysign(m->Ly, x0[1]);
        }
    }
}

static double wrap_angle(double a)
{
    while (a > M_PI) a -= 2 * M_PI;
    while (a <= -M_PI) a += 2 * M_PI;
    return a;
}

/* z of the contact line at the wall node's angle, between contact nodes a and b. */
static double contact_z(const uk_mel *m, const double *X, int32_t a, int32_t b, double theta)
{
    const double *xa = &X[3 * (size_t)m->cl[a]], *xb = &X[3 * (size_t)m->cl[b]];
    double ta = atan2(xa[1], xa[0]), tb = atan2(xb[1], xb[0]);
    double span = wrap_angle(tb - ta), off = wrap_angle(theta - ta);
    double w = fabs(span) > 1e-14 ? off / span : 0.0;
    return xa[2] + w * (xb[2] - xa[2]);
}

/* Move the mesh to surface state X: surface nodes, then wall nodes. */
static void apply_geometry(uk_mel *m, const double *X)
{
    double *nodes = m->mesh->nodes;
    for (size_t j = 0; j < m->ns; j++) memcpy(&nodes[3 * (size_t)m->smesh[j]], &X[3 * j], 3 * sizeof *nodes);
    const double zb = -m->depth;
    for (size_t k = 0; k < m->nw; k++) {
        double zc = contact_z(m, X, m->w_a[k], m->w_b[k], m->w_theta[k]);
        nodes[3 * (size_t)m->w_node[k] + 2] = zb + m->w_s[k] * (zc - zb);
    }
}

/* ---- the BVP and the rates ---- */

static void surface_quality(const uk_mel *m, double *min_angle_deg, double *min_nz);

static int update_and_solve(uk_mel *m, const double *X, const double *P)
{
    apply_geometry(m, X);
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
        if (bn->dirichlet[i]) m->phi_all[i] = P[m->mesh2surf[bn->mesh_node[i]]];
    UK_CALL(uk_bem_plan_solve(m->bem, m->phi_all, m->q_all));
    m->counters.solves++;
    double fl = 0.0, fs = 0.0;
    for (size_t j = 0; j < m->ns; j++) {
        double w = bn->weight[m->surf[j]], q = m->q_all[m->surf[j]];
        fl += w * q;
        fs += w * fabs(q);
    }
    m->flux = fl;
    m->flux_scale = fs;
    return UK_OK;
}

/* grad phi at every surface node from the last solve (state X, P). */
static int surface_gradient(uk_mel *m, const double *X, const double *P)
{
    for (size_t j = 0; j < m->ns; j++) {
        const double *n = &m->bn->normal[3 * (size_t)m->surf[j]];
        double s[3], t[3], g2[2] = {0.0, 0.0};
        UK_CALL(fit_node(m, j, X, n, P, 0, g2, s, t));
        double q = m->q_all[m->surf[j]];
        for (int d = 0; d < 3; d++) m->grad[3 * j + d] = g2[0] * s[d] + g2[1] * t[d] + q * n[d];
    }
    return UK_OK;
}

/* Remove the wall-normal components (all wall faces at the node) from v. */
static void wall_project(const uk_mel *m, size_t c, double *v)
{
    double basis[MEL_MAX_WALL][3];
    int nb = 0;
    for (int k = 0; k < MEL_MAX_WALL; k++) {
        int32_t w = m->cl_wall[MEL_MAX_WALL * c + k];
        if (w < 0) continue;
        double nw[3];
        memcpy(nw, &m->bn->normal[3 * (size_t)w], sizeof nw);
        if (m->shape != UK_TANK_GEO) nw[2] = 0.0; /* vertical walls: horizontal normal */
        if (m->shape == UK_TANK_CYLINDER) {
            const double *x = &m->mesh->nodes[3 * (size_t)m->smesh[m->cl[c]]];
            nw[0] = x[0];
            nw[1] = x[1];
        }
        for (int b = 0; b < nb; b++) {
            double p = dot3(nw, basis[b]);
            for (int d = 0; d < 3; d++) nw[d] -= p * basis[b][d];
        }
        double l = sqrt(dot3(nw, nw));
        if (!(l > 1e-8)) continue;
        for (int d = 0; d < 3; d++) basis[nb][d] = nw[d] / l;
        nb++;
    }
    for (int b = 0; b < nb; b++) {
        double p = dot3(v, basis[b]);
        for (int d = 0; d < 3; d++) v[d] -= p * basis[b][d];
    }
}

static int rates(uk_mel *m, double t, const uk_excite *ex, const double *X, const double *P, double *dX,
                 double *dP)
{
    double a[3];
    uk_excite_eval(ex, t, a);
    /* a stage geometry that folds or leaves the tank would only make the assembly crawl */
    apply_geometry(m, X);
    double amin, nzmin;
    surface_quality(m, &amin, &nzmin);
    UK_CHECK(nzmin > 0.0 && amin > 0.5, UK_ERR_NUMERIC,
             "a stage of the nonlinear free surface tangled (smallest angle %.3g deg, smallest normal z %.3g); "
             "reduce the time step or smooth more often", amin, nzmin);
    for (size_t j = 0; j < m->ns; j++)
        UK_CHECK(isfinite(X[3 * j + 2]) && X[3 * j + 2] > -m->depth, UK_ERR_NUMERIC,
                 "surface node %zu reached the bottom (z = %g m)", j, X[3 * j + 2]);
    UK_CALL(update_and_solve(m, X, P));
    UK_CALL(surface_gradient(m, X, P));
    const double ge = m->g + a[2];
    for (size_t j = 0; j < m->ns; j++) {
        const double *gr = &m->grad[3 * j], *x = &X[3 * j];
        double v[3] = {gr[0], gr[1], gr[2]};
        if (m->cl_of[j] >= 0) wall_project(m, (size_t)m->cl_of[j], v);
        memcpy(&dX[3 * j], v, sizeof v);
        dP[j] = dot3(v, gr) - 0.5 * dot3(gr, gr) - ge * x[2] - a[0] * x[0] - a[1] * x[1] - m->mu * P[j];
    }
    return UK_OK;
}

/* ---- quality ---- */

static void surface_quality(const uk_mel *m, double *min_angle_deg, double *min_nz)
{
    const uk_mesh *me = m->mesh;
    double amin = 180.0, nzmin = 1.0;
    for (size_t t = 0; t < me->n_tris; t++) {
        if (me->tags[t] != UK_TAG_SURFACE) continue;
        const int32_t *v = &me->tris[3 * t];
        const double *p[3] = {&me->nodes[3 * (size_t)v[0]], &me->nodes[3 * (size_t)v[1]], &me->nodes[3 * (size_t)v[2]]};
        double e1[3], e2[3], n[3];
        for (int d = 0; d < 3; d++) {
            e1[d] = p[1][d] - p[0][d];
            e2[d] = p[2][d] - p[0][d];
        }
        cross3(e1, e2, n);
        double ln = sqrt(dot3(n, n));
        nzmin = fmin(nzmin, ln > 0 ? n[2] / ln : -1.0);
        for (int k = 0; k < 3; k++) {
            double a[3], b[3];
            for (int d = 0; d < 3; d++) {
                a[d] = p[(k + 1) % 3][d] - p[k][d];
                b[d] = p[(k + 2) % 3][d] - p[k][d];
            }
            double c = dot3(a, b) / sqrt(dot3(a, a) * dot3(b, b));
            amin = fmin(amin, acos(fmax(-1.0, fmin(1.0, c))) * 180.0 / M_PI);
        }
    }
    *min_angle_deg = amin;
    *min_nz = nzmin;
}

static double mesh_volume(const uk_mesh *me)
{
    double v = 0.0;
    for (size_t t = 0; t < me->n_tris; t++) {
        const int32_t *i = &me->tris[3 * t];
        double c[3];
        cross3(&me->nodes[3 * (size_t)i[1]], &me->nodes[3 * (size_t)i[2]], c);
        v += dot3(&me->nodes[3 * (size_t)i[0]], c) / 6.0;
    }
    return v;
}

/* int z^2/2 n_z dGamma over the boundary (= int z dV), m^4. */
static double mesh_zmoment(const uk_mesh *me)
{
    double s = 0.0;
    for (size_t t = 0; t < me->n_tris; t++) {
        const int32_t *i = &me->tris[3 * t];
        const double *a = &me->nodes[3 * (size_t)i[0]], *b = &me->nodes[3 * (size_t)i[1]], *c = &me->nodes[3 * (size_t)i[2]];
        double e1[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]}, e2[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]}, n[3];
        cross3(e1, e2, n); /* |n| = 2 area */
        double z2 = (a[2] * a[2] + b[2] * b[2] + c[2] * c[2] + a[2] * b[2] + b[2] * c[2] + c[2] * a[2]) / 6.0;
        s += 0.5 * z2 * 0.5 * n[2];
    }
    return s;
}

/* ---- creation ---- */

static int build_stencils(uk_mel *m)
{
    const uk_mesh *me = m->mesh;
    const size_t ns = m->ns;
    /* one-ring by surface triangles (duplicates removed) */
    size_t *cnt = calloc(ns + 1, sizeof *cnt);
    int32_t *ring = NULL, *rs = NULL;
    int status = UK_OK;
    UK_CHECK_GOTO(cnt, UK_ERR_NOMEM, "out of memory");
    for (size_t t = 0; t < me->n_tris; t++)
        if (me->tags[t] == UK_TAG_SURFACE)
            for (int k = 0; k < 3; k++) cnt[m->mesh2surf[me->tris[3 * t + k]]] += 2;
    UK_CHECK_GOTO(rs = calloc(ns + 1, sizeof *rs), UK_ERR_NOMEM, "out of memory");
    for (size_t j = 0; j < ns; j++) rs[j + 1] = rs[j] + (int32_t)cnt[j];
    UK_CHECK_GOTO(ring = malloc(((size_t)rs[ns] + 1) * sizeof *ring), UK_ERR_NOMEM, "out of memory");
    memset(cnt, 0, (ns + 1) * sizeof *cnt);
    for (size_t t = 0; t < me->n_tris; t++) {
        if (me->tags[t] != UK_TAG_SURFACE) continue;
        for (int k = 0; k < 3; k++) {
            int32_t j = m->mesh2surf[me->tris[3 * t + k]];
            for (int o = 1; o <= 2; o++) {
                int32_t i = m->mesh2surf[me->tris[3 * t + (k + o) % 3]];
                int dup = 0;
                for (size_t q = 0; q < cnt[j]; q++) dup |= ring[rs[j] + (int32_t)q] == i;
                if (!dup) ring[rs[j] + (int32_t)cnt[j]++] = i;
            }
        }
    }
    /* mean one-ring edge length */
    for (size_t j = 0; j < ns; j++) {
        double hs = 0.0;
        for (size_t q = 0; q < cnt[j]; q++) {
            const double *a = &m->x0[3 * j], *b = &m->x0[3 * (size_t)ring[rs[j] + (int32_t)q]];
            hs += sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) + (a[2] - b[2]) * (a[2] - b[2]));
        }
        UK_CHECK_GOTO(cnt[j] > 0, UK_ERR_INPUT, "surface node %zu has no surface neighbour", j);
        m->h[j] = hs / (double)cnt[j];
    }
    /* two-ring: union of the one-rings of the one-ring */
    {
        size_t total = 0;
        for (size_t j = 0; j < ns; j++) {
            size_t c = cnt[j];
            for (size_t q = 0; q < cnt[j]; q++) c += cnt[ring[rs[j] + (int32_t)q]];
            total += c;
        }
        UK_CHECK_GOTO(m->st_start = calloc(ns + 1, sizeof *m->st_start), UK_ERR_NOMEM, "out of memory");
        UK_CHECK_GOTO(m->st_node = malloc((total + 1) * sizeof *m->st_node), UK_ERR_NOMEM, "out of memory");
        int32_t pos = 0;
        for (size_t j = 0; j < ns; j++) {
            m->st_start[j] = pos;
            for (size_t q = 0; q < cnt[j]; q++) {
                int32_t i1 = ring[rs[j] + (int32_t)q];
                for (size_t r = 0; r <= cnt[i1]; r++) {
                    int32_t i = r == 0 ? i1 : ring[rs[i1] + (int32_t)r - 1];
                    if (i == (int32_t)j) continue;
                    int dup = 0;
                    for (int32_t z = m->st_start[j]; z < pos && !dup; z++) dup = m->st_node[z] == i;
                    if (!dup) m->st_node[pos++] = i;
                }
            }
        }
        m->st_start[ns] = pos;
    }
cleanup:
    free(cnt);
    free(rs);
    free(ring);
    return status;
}

static int cmp_theta_ctx_sort(const void *a, const void *b, const double *th)
{
    double x = th[*(const int32_t *)a], y = th[*(const int32_t *)b];
    return (x > y) - (x < y);
}
static const double *g_sort_theta; /* only during creation (qsort has no context) */
static int cmp_theta(const void *a, const void *b) { return cmp_theta_ctx_sort(a, b, g_sort_theta); }

static int build_walls(uk_mel *m, const uk_mesh *mesh)
{
    int status = UK_OK;
    const uk_bem_nodes *bn = m->bn;
    const size_t N = m->N;
    uint8_t *mask = calloc(N, 1);
    double *th = NULL;
    UK_CHECK_GOTO(mask, UK_ERR_NOMEM, "out of memory");
    for (size_t t = 0; t < mesh->n_tris; t++)
        for (int k = 0; k < 3; k++) mask[mesh->tris[3 * t + k]] |= (uint8_t)(1u << mesh->tags[t]);
    for (size_t t = 0; t < mesh->n_tris; t++)
        UK_CHECK_GOTO(mesh->tags[t] != UK_TAG_ROOF, UK_ERR_NOTIMPL,
                      "free_surface: nonlinear: meshes with roof faces are not supported (triangle %zu)", t);
    const uint8_t WALL = 1u << UK_TAG_WALL, SURF = 1u << UK_TAG_SURFACE;
    /* vertical walls only: wall nodes are moved along z (cylinder and box walls are; a geo
     * tank's wall triangles must be within ~6 degrees of vertical: faceting tolerance) */
    for (size_t t = 0; t < mesh->n_tris && m->shape == UK_TANK_GEO; t++) {
        if (mesh->tags[t] != UK_TAG_WALL) continue;
        double n[3], area;
        uk_mesh_triangle_normal(mesh, t, n, &area);
        UK_CHECK_GOTO(fabs(n[2]) < 0.1, UK_ERR_NOTIMPL,
                      "free_surface: nonlinear needs vertical tank walls (wall triangle %zu has a normal with "
                      "z component %.3g); sloping walls are not supported", t, n[2]);
    }
    m->ncl = 0;
    m->nw = 0;
    for (size_t j = 0; j < m->ns; j++)
        if (mask[m->smesh[j]] & WALL) m->ncl++;
    for (size_t i = 0; i < N; i++)
        if (mask[i] == WALL) m->nw++;
    UK_CHECK_GOTO(m->ncl >= 3, UK_ERR_INPUT, "the free surface has %zu contact-line nodes (expected a closed contact line)", m->ncl);
    UK_CHECK_GOTO((m->cl = malloc(m->ncl * sizeof *m->cl)) && (m->cl_wall = malloc(MEL_MAX_WALL * m->ncl * sizeof *m->cl_wall)) &&
                      (m->cl_of = malloc(m->ns * sizeof *m->cl_of)) && (m->cl_sorted = malloc(m->ncl * sizeof *m->cl_sorted)) &&
                      (m->cl_theta0 = malloc(m->ncl * sizeof *m->cl_theta0)) && (th = malloc(m->ncl * sizeof *th)) &&
                      (m->w_node = malloc((m->nw + 1) * sizeof *m->w_node)) && (m->w_a = malloc((m->nw + 1) * sizeof *m->w_a)) &&
                      (m->w_b = malloc((m->nw + 1) * sizeof *m->w_b)) && (m->w_theta = malloc((m->nw + 1) * sizeof *m->w_theta)) &&
                      (m->w_s = malloc((m->nw + 1) * sizeof *m->w_s)),
                  UK_ERR_NOMEM, "out of memory");
    size_t c = 0;
    for (size_t j = 0; j < m->ns; j++) {
        m->cl_of[j] = -1;
        int32_t mn = m->smesh[j];
        if (!(mask[mn] & WALL)) continue;
        m->cl_of[j] = (int32_t)c;
        m->cl[c] = (int32_t)j;
        int nwc = 0;
        for (int k = 0; k < MEL_MAX_WALL; k++) m->cl_wall[MEL_MAX_WALL * c + k] = -1;
        for (int32_t b = bn->first_copy[mn]; b < bn->first_copy[mn] + bn->n_copies[mn]; b++)
            if (!bn->dirichlet[b] && bn->tag[b] == UK_TAG_WALL && nwc < MEL_MAX_WALL)
                m->cl_wall[MEL_MAX_WALL * c + nwc++] = b;
        UK_CHECK_GOTO(nwc > 0, UK_ERR_INPUT, "contact-line mesh node %d has no wall copy", (int)mn);
        th[c] = atan2(m->x0[3 * j + 1], m->x0[3 * j]);
        m->cl_sorted[c] = (int32_t)c;
        c++;
    }
    (void)SURF;
    g_sort_theta = th;
    qsort(m->cl_sorted, m->ncl, sizeof *m->cl_sorted, cmp_theta);
    g_sort_theta = NULL;
    for (size_t k = 0; k < m->ncl; k++) m->cl_theta0[k] = th[m->cl_sorted[k]];
    size_t w = 0;
    const double zb = -m->depth;
    for (size_t i = 0; i < N; i++) {
        if (mask[i] != WALL) continue;
        const double *x = &mesh->nodes[3 * i];
        double theta = atan2(x[1], x[0]);
        /* bracketing contact nodes in still angle (cyclic) */
        size_t hi = 0;
        while (hi < m->ncl && m->cl_theta0[hi] < theta) hi++;
        size_t lo = (hi + m->ncl - 1) % m->ncl;
        hi %= m->ncl;
        m->w_node[w] = (int32_t)i;
        m->w_a[w] = m->cl_sorted[lo];
        m->w_b[w] = m->cl_sorted[hi];
        m->w_theta[w] = theta;
        m->w_s[w] = (x[2] - zb) / (0.0 - zb);
        UK_CHECK_GOTO(m->w_s[w] > -1e-9 && m->w_s[w] < 1.0 + 1e-9, UK_ERR_INPUT,
                      "wall node %zu at z = %g m is outside bottom %g m .. still level 0", i, x[2], zb);
        w++;
    }
cleanup:
    free(mask);
    free(th);
    return status;
}

int uk_mel_create_opt(const uk_scene *scene, const uk_mesh *mesh, const uk_mel_options *opt, uk_mel **out)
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
    m->g = scene->gravity;
    m->rho = scene->liquid.density;
    m->mu = scene->liquid.damping;
    m->depth = scene->tank.liquid_depth;
    m->shape = scene->tank.shape;
    m->R = scene->tank.radius;
    m->Lx = 0.5 * scene->tank.length;
    m->Ly = 0.5 * scene->tank.width;
    m->N = mesh->n_nodes;
    UK_CALL_GOTO(uk_mesh_create(mesh->n_nodes, mesh->n_tris, &m->mesh));
    memcpy(m->mesh->nodes, mesh->nodes, 3 * mesh->n_nodes * sizeof *mesh->nodes);
    memcpy(m->mesh->tris, mesh->tris, 3 * mesh->n_tris * sizeof *mesh->tris);
    memcpy(m->mesh->tags, mesh->tags, mesh->n_tris * sizeof *mesh->tags);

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
    const uk_bem_nodes *bn = m->bn;
    const size_t n = m->n, N = m->N;
    UK_CHECK_GOTO(m->mesh2surf = malloc(N * sizeof *m->mesh2surf), UK_ERR_NOMEM, "out of memory");
    for (size_t i = 0; i < N; i++) m->mesh2surf[i] = -1;
    for (size_t i = 0; i < N; i++)
        for (int32_t b = bn->first_copy[i]; b < bn->first_copy[i] + bn->n_copies[i]; b++)
            if (bn->dirichlet[b]) {
                m->mesh2surf[i] = (int32_t)m->ns++;
                break;
            }
    UK_CHECK_GOTO(m->ns > 0, UK_ERR_INPUT, "the mesh has no free-surface triangles (tag surface)");
    const size_t ns = m->ns;
#define ALLOC(p, count) UK_CHECK_GOTO(((p) = calloc((count), sizeof *(p))) != NULL, UK_ERR_NOMEM, "out of memory")
    ALLOC(m->surf, ns);
    ALLOC(m->smesh, ns);
    ALLOC(m->x0, 3 * ns);
    ALLOC(m->h, ns);
    ALLOC(m->X, 3 * ns);
    ALLOC(m->P, ns);
    ALLOC(m->tX, 3 * ns);
    ALLOC(m->tP, ns);
    for (int k = 0; k < 4; k++) {
        ALLOC(m->kX[k], 3 * ns);
        ALLOC(m->kP[k], ns);
    }
    ALLOC(m->eta, ns);
    ALLOC(m->phi_all, n);
    ALLOC(m->q_all, n);
    ALLOC(m->grad, 3 * ns);
    ALLOC(m->fitA, 2 * ns);
    ALLOC(m->nrm, 3 * ns);
    ALLOC(m->pw_v, ns);
    ALLOC(m->pw_w, ns);
    ALLOC(m->phit_all, n);
    ALLOC(m->qt_all, n);
    ALLOC(m->f_nodes, 3 * N);
    ALLOC(m->f_phi, N);
    ALLOC(m->f_q, N);
    ALLOC(m->f_eta, N);
    ALLOC(m->f_p, N);
    ALLOC(m->f_vel, 3 * N);
    ALLOC(m->f_wsum, N);
#undef ALLOC
    for (size_t i = 0; i < N; i++) {
        int32_t j = m->mesh2surf[i];
        if (j < 0) continue;
        m->smesh[j] = (int32_t)i;
        for (int32_t b = bn->first_copy[i]; b < bn->first_copy[i] + bn->n_copies[i]; b++)
            if (bn->dirichlet[b]) {
                m->surf[j] = b;
                break;
            }
        memcpy(&m->x0[3 * (size_t)j], &mesh->nodes[3 * i], 3 * sizeof(double));
        UK_CHECK_GOTO(fabs(mesh->nodes[3 * i + 2]) < 1e-9, UK_ERR_INPUT,
                      "free-surface node %zu is at z = %g m, expected the still level z = 0", i, mesh->nodes[3 * i + 2]);
    }
    memcpy(m->X, m->x0, 3 * ns * sizeof *m->X);
    UK_CALL_GOTO(build_stencils(m));
    UK_CALL_GOTO(build_walls(m, mesh));
    m->volume0 = mesh_volume(m->mesh);
    m->epot0 = mesh_zmoment(m->mesh);
    *out = m;
    m = NULL;
cleanup:
    if (m) free_all(m);
    return status;
}

int uk_mel_create(const uk_scene *scene, const uk_mesh *mesh, uk_mel **out)
{
    const uk_mel_options opt = {scene->nonlinear.smoothing_interval, scene->nonlinear.smoothing_strength,
                                scene->nonlinear.volume_correction};
    return uk_mel_create_opt(scene, mesh, &opt, out);
}

int uk_mel_set_elevation(uk_mel *m, double (*eta)(double x, double y, void *ctx), void *ctx)
{
    for (size_t j = 0; j < m->ns; j++) {
        m->X[3 * j] = m->x0[3 * j];
        m->X[3 * j + 1] = m->x0[3 * j + 1];
        m->X[3 * j + 2] = eta(m->x0[3 * j], m->x0[3 * j + 1], ctx);
        m->eta[j] = m->X[3 * j + 2];
        m->P[j] = 0.0;
    }
    apply_geometry(m, m->X);
    m->volume0 = mesh_volume(m->mesh);
    return UK_OK;
}

/* Angle-weighted unit normals of the surface nodes at the mesh's current geometry. */
static void surface_normals(uk_mel *m)
{
    const uk_mesh *me = m->mesh;
    memset(m->nrm, 0, 3 * m->ns * sizeof *m->nrm);
    for (size_t t = 0; t < me->n_tris; t++) {
        if (me->tags[t] != UK_TAG_SURFACE) continue;
        const int32_t *v = &me->tris[3 * t];
        double n[3], area;
        uk_mesh_triangle_normal(me, t, n, &area);
        for (int k = 0; k < 3; k++) {
            const double *p0 = &me->nodes[3 * (size_t)v[k]], *p1 = &me->nodes[3 * (size_t)v[(k + 1) % 3]],
                         *p2 = &me->nodes[3 * (size_t)v[(k + 2) % 3]];
            double e1[3] = {p1[0] - p0[0], p1[1] - p0[1], p1[2] - p0[2]}, e2[3] = {p2[0] - p0[0], p2[1] - p0[1], p2[2] - p0[2]};
            double c = dot3(e1, e2) / sqrt(dot3(e1, e1) * dot3(e2, e2));
            double ang = acos(fmax(-1.0, fmin(1.0, c)));
            double *o = &m->nrm[3 * (size_t)m->mesh2surf[v[k]]];
            for (int d = 0; d < 3; d++) o[d] += ang * n[d];
        }
    }
    for (size_t j = 0; j < m->ns; j++) {
        double *o = &m->nrm[3 * j], l = sqrt(dot3(o, o));
        for (int d = 0; d < 3; d++) o[d] /= l;
    }
}

/* Relax positions (along the node normal) and phi towards the quadratic fit. */
static int smooth(uk_mel *m)
{
    const double s = m->opt.smoothing_strength;
    apply_geometry(m, m->X);
    surface_normals(m);
    for (size_t j = 0; j < m->ns; j++) {
        const double *n = &m->nrm[3 * j];
        double st[3], tt[3];
        UK_CALL(fit_node(m, j, m->X, n, NULL, 1, &m->fitA[2 * j], st, tt));
        UK_CALL(fit_node(m, j, m->X, n, m->P, 1, &m->fitA[2 * j + 1], st, tt));
    }
    for (size_t j = 0; j < m->ns; j++) {
        const double *n = &m->nrm[3 * j];
        double d[3] = {s * m->fitA[2 * j] * n[0], s * m->fitA[2 * j] * n[1], s * m->fitA[2 * j] * n[2]};
        if (m->cl_of[j] >= 0) wall_project(m, (size_t)m->cl_of[j], d);
        for (int k = 0; k < 3; k++) m->X[3 * j + k] += d[k];
        m->P[j] += s * (m->fitA[2 * j + 1] - m->P[j]);
    }
    project_contact(m, m->X);
    m->smoothings++;
    return UK_OK;
}

/* Project the state back onto the still volume: shift the surface nodes (and
 * the contact line, along the vertical wall) by a uniform dz; a few secant
 * passes because the wall facets make V slightly nonlinear in dz. */
static void correct_volume(uk_mel *m)
{
    double area = 0.0;
    for (size_t t = 0; t < m->mesh->n_tris; t++) {
        if (m->mesh->tags[t] != UK_TAG_SURFACE) continue;
        double n[3], a;
        uk_mesh_triangle_normal(m->mesh, t, n, &a);
        area += a * n[2];
    }
    for (int it = 0; it < 4 && area > 0.0; it++) {
        apply_geometry(m, m->X);
        double dv = m->volume0 - mesh_volume(m->mesh);
        if (fabs(dv) <= 1e-15 * m->volume0) break;
        double dz = dv / area;
        for (size_t j = 0; j < m->ns; j++) m->X[3 * j + 2] += dz;
        m->vol_corr -= dv;
    }
}

int uk_mel_step(uk_mel *m, double t, double dt, const uk_excite *ex)
{
    static const double c[4] = {0.0, 0.5, 0.5, 1.0};
    const size_t ns = m->ns;
    for (int k = 0; k < 4; k++) {
        const double *X = m->X, *P = m->P;
        if (k > 0) {
            for (size_t i = 0; i < 3 * ns; i++) m->tX[i] = m->X[i] + c[k] * dt * m->kX[k - 1][i];
            for (size_t i = 0; i < ns; i++) m->tP[i] = m->P[i] + c[k] * dt * m->kP[k - 1][i];
            project_contact(m, m->tX);
            X = m->tX;
            P = m->tP;
        }
        int st = rates(m, t + c[k] * dt, ex, X, P, m->kX[k], m->kP[k]);
        UK_CHECK(st == UK_OK, st, "nonlinear surface at t = %g s (stage %d): %s", t, k + 1, uk_error_message());
    }
    for (size_t i = 0; i < 3 * ns; i++)
        m->X[i] += dt / 6.0 * (m->kX[0][i] + 2.0 * m->kX[1][i] + 2.0 * m->kX[2][i] + m->kX[3][i]);
    for (size_t i = 0; i < ns; i++)
        m->P[i] += dt / 6.0 * (m->kP[0][i] + 2.0 * m->kP[1][i] + 2.0 * m->kP[2][i] + m->kP[3][i]);
    project_contact(m, m->X);
    m->steps++;
    if (m->opt.smoothing_interval > 0 && m->opt.smoothing_strength > 0.0 && m->steps % (size_t)m->opt.smoothing_interval == 0)
        UK_CALL(smooth(m));
    if (m->opt.volume_correction) correct_volume(m);
    for (size_t j = 0; j < ns; j++) {
        UK_CHECK(isfinite(m->X[3 * j]) && isfinite(m->X[3 * j + 1]) && isfinite(m->X[3 * j + 2]) && isfinite(m->P[j]),
                 UK_ERR_NUMERIC, "the nonlinear free surface became non-finite at t = %g s (time step %g s too large?)",
                 t + dt, dt);
        m->eta[j] = m->X[3 * j + 2];
    }
    apply_geometry(m, m->X);
    double amin, nzmin;
    surface_quality(m, &amin, &nzmin);
    UK_CHECK(nzmin > 0.0 && amin > 0.5, UK_ERR_NUMERIC,
             "the nonlinear free surface tangled at t = %g s (smallest angle %.3g deg, smallest normal z %.3g); "
             "reduce the time step or smooth more often", t + dt, amin, nzmin);
    return UK_OK;
}

/* Nodal velocity from element gradients (walls, bottom), area-weighted. */
static void element_velocity(uk_mel *m)
{
    const uk_mesh *me = m->mesh;
    const uk_bem_nodes *bn = m->bn;
    memset(m->f_vel, 0, 3 * me->n_nodes * sizeof *m->f_vel);
    memset(m->f_wsum, 0, me->n_nodes * sizeof *m->f_wsum);
    for (size_t t = 0; t < me->n_tris; t++) {
        const int32_t *v = &me->tris[3 * t];
        double n[3], area;
        uk_mesh_triangle_normal(me, t, n, &area);
        if (area <= 0.0) continue;
        double grad[3] = {0.0, 0.0, 0.0};
        for (int k = 0; k < 3; k++) {
            const double *p1 = &me->nodes[3 * (size_t)v[(k + 1) % 3]], *p2 = &me->nodes[3 * (size_t)v[(k + 2) % 3]];
            double e[3] = {p2[0] - p1[0], p2[1] - p1[1], p2[2] - p1[2]}, gN[3];
            cross3(n, e, gN);
            double f = m->phi_all[bn->tri_nodes[3 * t + k]];
            for (int d = 0; d < 3; d++) grad[d] += f * gN[d] / (2.0 * area);
        }
        for (int k = 0; k < 3; k++) {
            double q = m->q_all[bn->tri_nodes[3 * t + k]];
            for (int d = 0; d < 3; d++) m->f_vel[3 * (size_t)v[k] + d] += area * (grad[d] + q * n[d]);
            m->f_wsum[v[k]] += area;
        }
    }
    for (size_t i = 0; i < me->n_nodes; i++)
        if (m->f_wsum[i] > 0.0)
            for (int d = 0; d < 3; d++) m->f_vel[3 * i + d] /= m->f_wsum[i];
}

int uk_mel_fields_at(uk_mel *m, double t, const uk_excite *ex, uk_surface_fields *out)
{
    const uk_bem_nodes *bn = m->bn;
    const uk_mesh *me = m->mesh;
    double a[3];
    uk_excite_eval(ex, t, a);
    UK_CALL(update_and_solve(m, m->X, m->P));
    UK_CALL(surface_gradient(m, m->X, m->P));
    element_velocity(m);
    for (size_t j = 0; j < m->ns; j++) memcpy(&m->f_vel[3 * (size_t)m->smesh[j]], &m->grad[3 * j], 3 * sizeof(double));
    /* phi_t: Dirichlet data from Bernoulli with p = 0, rigid walls d(phi_t)/dn = 0 */
    const double ge = m->g + a[2];
    for (size_t i = 0; i < m->n; i++) {
        m->phit_all[i] = 0.0;
        m->qt_all[i] = 0.0;
    }
    for (size_t i = 0; i < m->n; i++)
        if (bn->dirichlet[i]) {
            int32_t j = m->mesh2surf[bn->mesh_node[i]];
            const double *x = &m->X[3 * (size_t)j], *gr = &m->grad[3 * (size_t)j];
            m->phit_all[i] = -0.5 * dot3(gr, gr) - ge * x[2] - a[0] * x[0] - a[1] * x[1] - m->mu * m->P[j];
        }
    UK_CALL(uk_bem_plan_solve(m->bem, m->phit_all, m->qt_all));
    m->counters.solves++;
    memcpy(m->f_nodes, me->nodes, 3 * me->n_nodes * sizeof *m->f_nodes);
    memset(m->f_eta, 0, me->n_nodes * sizeof *m->f_eta);
    for (size_t i = 0; i < bn->n; i++) {
        size_t mn = (size_t)bn->mesh_node[i];
        if (i == (size_t)bn->first_copy[mn]) {
            m->f_phi[mn] = m->phi_all[i];
            m->f_q[mn] = m->q_all[i];
        }
        if (bn->dirichlet[i]) m->f_q[mn] = m->q_all[i];
    }
    for (size_t mn = 0; mn < me->n_nodes; mn++) {
        const double *x = &me->nodes[3 * mn], *v = &m->f_vel[3 * mn];
        double phit = m->phit_all[bn->first_copy[mn]];
        m->f_p[mn] = -m->rho * (phit + 0.5 * dot3(v, v) + ge * x[2] + a[0] * x[0] + a[1] * x[1] + m->mu * m->f_phi[mn]);
    }
    for (size_t j = 0; j < m->ns; j++) {
        size_t mn = (size_t)m->smesh[j];
        m->f_eta[mn] = m->X[3 * j + 2];
        m->f_p[mn] = 0.0; /* the free surface is at p = 0 by definition */
    }
    double ke = 0.0;
    for (size_t i = 0; i < bn->n; i++) ke += m->phi_all[i] * m->q_all[i] * bn->weight[i];
    out->nodes = m->f_nodes;
    out->phi = m->f_phi;
    out->q = m->f_q;
    out->eta = m->f_eta;
    out->pressure = m->f_p;
    out->velocity = m->f_vel;
    out->energy[0] = 0.5 * m->rho * ke;
    out->energy[1] = m->rho * m->g * (mesh_zmoment(me) - m->epot0);
    out->energy[2] = out->energy[0] + out->energy[1];
    out->volume = mesh_volume(me);
    return UK_OK;
}

size_t uk_mel_count(const uk_mel *m) { return m->ns; }
const double *uk_mel_positions(const uk_mel *m) { return m->X; }
const double *uk_mel_elevation(const uk_mel *m) { return m->eta; }
const double *uk_mel_still_positions(const uk_mel *m) { return m->x0; }
const uk_surface_counters *uk_mel_counters_get(const uk_mel *m) { return &m->counters; }

double uk_mel_wall_elevation(const uk_mel *m, double theta)
{
    theta = wrap_angle(theta);
    /* bracket by still angle, interpolate with the current angles */
    size_t hi = 0;
    while (hi < m->ncl && m->cl_theta0[hi] < theta) hi++;
    size_t lo = (hi + m->ncl - 1) % m->ncl;
    hi %= m->ncl;
    return contact_z(m, m->X, m->cl_sorted[lo], m->cl_sorted[hi], theta);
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
            if (bn->dirichlet[i]) m->phi_all[i] = m->pw_v[m->mesh2surf[bn->mesh_node[i]]] / nv;
        UK_CALL(uk_bem_plan_solve(m->bem, m->phi_all, m->q_all));
        m->counters.solves++;
        double num = 0.0;
        for (size_t j = 0; j < m->ns; j++) {
            m->pw_w[j] = m->q_all[m->surf[j]];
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
    d->volume = mesh_volume(m->mesh);
    d->volume0 = m->volume0;
    d->flux = m->flux;
    d->flux_scale = m->flux_scale;
    d->volume_correction = m->vol_corr;
    surface_quality(m, &d->min_angle_deg, &d->min_normal_z);
    for (size_t j = 0; j < m->ns; j++) d->max_abs_eta = fmax(d->max_abs_eta, fabs(m->X[3 * j + 2]));
    d->smoothings = m->smoothings;
    d->steps = m->steps;
    return UK_OK;
}
