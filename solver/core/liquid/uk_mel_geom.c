/* uk_mel_geom — the Lagrangian-surface kinematics shared by the free
 * nonlinear surface and the nonlinear coupled step (uk_mel_geom.h). */
#include "uk_mel_geom.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "uk_dense.h"
#include "uk_error.h"
#include "uk_fit.h"
#include "uk_vec.h"


/* ---- least-squares fits ---- */

/* Smallest eigenvalue, relative to the largest, of a fit's scaled normal
 * matrix for the fit to be trusted.  Measured spectra (docs/coupling.md
 * section 7): two-ring stencils of a free surface >= 7e-3; a rim gap one
 * element across <= 1.5e-4 (its nodes lie on two rows, so v^2 - c v is
 * determined only by the rows' curvature). */
#define UK_MEL_FIT_RCOND 1e-3

/* Weight scale of the node fits, u and v in mean one-ring edge lengths (the
 * stencil has two rings): a mild taper; the BEM's fits, in stencil radii,
 * use 16 (uk_bem_impl.h). */
#define UK_MEL_FIT_SCALE 1.0

/* Pivot tolerance of the node fits' solves (uk_fit_solve): the eigenvalue
 * ratio above chooses between the models; this refuses a system that cannot
 * be solved at all (the only check of the last, linear model). */
#define UK_MEL_FIT_TOL 1e-11

/* Terms of a fit in the tangent frame: bit 0 the constant, then u, v, u^2, uv, v^2. */
enum { FIT_C = 1, FIT_LIN = 6, FIT_UU = 8, FIT_UV = 16, FIT_VV = 32 };

/* Weighted least squares of f (or of the normal offset) over node j's stencil
 * with the given terms in frame (s, t), u and v in units of the node's
 * edge length; the coefficients into y (in term order), the normal matrix's eigenvalue ratio into *rc when rc is given.
 * Returns 0 when the system is singular. */
static int fit_terms(const uk_mel_geom *g, size_t j, const double *pos, const double *n, const double *f, int mode,
                     int terms, const double *s, const double *t, double *y, double *rc)
{
    const double *pj = &pos[3 * j];
    const double hs = g->h[j], fj = f ? f[j] : 0.0;
    const int32_t a = g->st_start[j], b = g->st_start[j + 1];
    int np = 0;
    for (int k = 0; k < 6; k++) np += (terms >> k) & 1;
    if (b - a < np + 1 - (mode == 1)) return 0;
    double M[36] = {0};
    for (int p = 0; p < np; p++) y[p] = 0.0;
    for (int32_t k = a - (mode == 1); k < b; k++) {
        double r[3] = {0, 0, 0}, fk;
        if (k >= a) {
            const int32_t i = g->st_node[k];
            for (int d = 0; d < 3; d++) r[d] = pos[3 * (size_t)i + d] - pj[d];
            fk = f ? f[i] : uk_vec_dot(r, n);
        } else {
            fk = fj; /* the node itself (mode 1) */
        }
        const double u = uk_vec_dot(r, s) / hs, v = uk_vec_dot(r, t) / hs, wt = uk_fit_weight(UK_MEL_FIT_SCALE, u, v);
        const double all[6] = {1.0, u, v, u * u, u * v, v * v};
        double bf[6];
        int c = 0;
        for (int q = 0; q < 6; q++)
            if ((terms >> q) & 1) bf[c++] = all[q];
        const double rhs = mode == 1 ? fk : fk - fj;
        for (int p = 0; p < np; p++) y[p] += wt * bf[p] * rhs;
        uk_fit_accumulate(np, M, wt, bf);
    }
    if (rc) {
        double A[36], ev[6], work[160]; /* >= uk_dense_sym_eig_lwork(6) = 127 */
        memcpy(A, M, sizeof A);
        if (uk_dense_sym_eig(np, A, np, ev, work, 160) != UK_OK) return 0;
        *rc = ev[np - 1] > 0.0 ? ev[0] / ev[np - 1] : 0.0;
    }
    return uk_fit_solve(np, M, y, UK_MEL_FIT_TOL);
}

/* Principal frame of node j's stencil in the tangent plane: s along the
 * direction of the largest weighted spread (along a strip), t = n x s. */
static void principal_frame(const uk_mel_geom *g, size_t j, const double *pos, const double *n, double *s, double *t)
{
    double s0[3], t0[3], suu = 0.0, suv = 0.0, svv = 0.0;
    uk_fit_frame(n, s0, t0);
    const double *pj = &pos[3 * j];
    for (int32_t k = g->st_start[j]; k < g->st_start[j + 1]; k++) {
        double r[3];
        for (int d = 0; d < 3; d++) r[d] = pos[3 * (size_t)g->st_node[k] + d] - pj[d];
        const double u = uk_vec_dot(r, s0) / g->h[j], v = uk_vec_dot(r, t0) / g->h[j], wt = uk_fit_weight(UK_MEL_FIT_SCALE, u, v);
        suu += wt * u * u;
        suv += wt * u * v;
        svv += wt * v * v;
    }
    const double th = 0.5 * atan2(2.0 * suv, suu - svv), c = cos(th), sn = sin(th);
    for (int d = 0; d < 3; d++) s[d] = c * s0[d] + sn * t0[d];
    uk_vec_cross(n, s, t);
}

/* Least-squares fit in the tangent plane of surface node j (normal n) over
 * its stencil, positions pos ([ns][3]): the full quadratic where the stencil
 * determines it; else, in the stencil's principal frame, the quadratic terms
 * across it dropped one by one (v^2, then uv), then a linear fit.
 * mode 0: gradient of f (f at the node held fixed): out[0..1] = df/ds, df/dt (1/m).
 * mode 1: fitted value at the node (constant free, the node itself in the fit):
 *         out[0] = value of f; f = NULL means the normal offset (p_k - p_j).n. */
int uk_mel_geom_fit_node(const uk_mel_geom *g, size_t j, const double *pos, const double *n, const double *f, int mode,
                         double *out, double *s, double *t)
{
    static const int reduced[3] = {FIT_LIN | FIT_UU | FIT_UV, FIT_LIN | FIT_UU, FIT_LIN};
    const int c = mode == 1 ? FIT_C : 0;
    double y[6], rc = 0.0;
    uk_fit_frame(n, s, t);
    int ok = fit_terms(g, j, pos, n, f, mode, c | FIT_LIN | FIT_UU | FIT_UV | FIT_VV, s, t, y, &rc) &&
             rc >= UK_MEL_FIT_RCOND;
    if (!ok) {
        principal_frame(g, j, pos, n, s, t);
        for (int r = 0; r < 3 && !ok; r++)
            ok = fit_terms(g, j, pos, n, f, mode, c | reduced[r], s, t, y, r < 2 ? &rc : NULL) &&
                 (r == 2 || rc >= UK_MEL_FIT_RCOND);
    }
    if (!ok)
        return uk_fit_singular("nonlinear surface", "surface node", (long)j);
    if (mode == 0) {
        out[0] = y[0] / g->h[j];
        out[1] = y[1] / g->h[j];
    } else {
        out[0] = y[0];
    }
    return UK_OK;
}

/* Put contact-line positions back onto the analytic wall (cylinder, box). */
void uk_mel_geom_project_contact(const uk_mel_geom *g, double *X)
{
    for (size_t c = 0; c < g->cl.n; c++) {
        double *x = &X[3 * (size_t)g->cl.node[c]];
        if (g->shape == UK_TANK_CYLINDER) {
            double r = hypot(x[0], x[1]);
            if (r > 0) {
                x[0] *= g->R / r;
                x[1] *= g->R / r;
            }
        } else if (g->shape == UK_TANK_BOX) {
            const double *x0 = &g->x0[3 * (size_t)g->cl.node[c]];
            if (fabs(fabs(x0[0]) - g->Lx) < 1e-9 * g->Lx) x[0] = copysign(g->Lx, x0[0]);
            if (fabs(fabs(x0[1]) - g->Ly) < 1e-9 * g->Ly) x[1] = copysign(g->Ly, x0[1]);
        }
    }
}

static double wrap_angle(double a)
{
    while (a > M_PI) a -= 2 * M_PI;
    while (a <= -M_PI) a += 2 * M_PI;
    return a;
}

/* z of contact line L at angle theta, between its nodes a and b. */
static double contact_z(const uk_mel_line *L, const double *X, int32_t a, int32_t b, double theta)
{
    const double *xa = &X[3 * (size_t)L->node[a]], *xb = &X[3 * (size_t)L->node[b]];
    double ta = atan2(xa[1], xa[0]), tb = atan2(xb[1], xb[0]);
    double span = wrap_angle(tb - ta), off = wrap_angle(theta - ta);
    double w = fabs(span) > 1e-14 ? off / span : 0.0;
    return xa[2] + w * (xb[2] - xa[2]);
}

static void apply_column(uk_mel_geom *g, const uk_mel_column *C, const uk_mel_line *L, const double *X)
{
    double *nodes = g->mesh->nodes;
    for (size_t k = 0; k < C->n; k++) {
        const double zb = C->base[k];
        double zc = contact_z(L, X, C->a[k], C->b[k], C->theta[k]);
        nodes[3 * (size_t)C->node[k] + 2] = zb + C->s[k] * (zc - zb);
    }
}

void uk_mel_geom_apply(uk_mel_geom *g, const double *X)
{
    double *nodes = g->mesh->nodes;
    for (size_t j = 0; j < g->ns; j++) memcpy(&nodes[3 * (size_t)g->smesh[j]], &X[3 * j], 3 * sizeof *nodes);
    apply_column(g, &g->wall, &g->cl, X);
    apply_column(g, &g->edge, &g->jl, X);
}

double uk_mel_geom_line_z(const uk_mel_geom *g, const uk_mel_line *L, const double *X, double theta)
{
    (void)g;
    theta = wrap_angle(theta);
    /* bracket by still angle, interpolate with the current angles */
    size_t hi = 0;
    while (hi < L->n && L->theta0[hi] < theta) hi++;
    size_t lo = (hi + L->n - 1) % L->n;
    hi %= L->n;
    return contact_z(L, X, L->sorted[lo], L->sorted[hi], theta);
}


int uk_mel_geom_gradient(const uk_mel_geom *g, const double *X, const double *P, const double *q_all, double *grad)
{
    for (size_t j = 0; j < g->ns; j++) {
        const double *n = &g->bn->normal[3 * (size_t)g->surf[j]];
        double s[3], t[3], g2[2] = {0.0, 0.0};
        UK_CALL(uk_mel_geom_fit_node(g, j, X, n, P, 0, g2, s, t));
        double q = q_all[g->surf[j]];
        for (int d = 0; d < 3; d++) grad[3 * j + d] = g2[0] * s[d] + g2[1] * t[d] + q * n[d];
    }
    return UK_OK;
}

/* Remove the wall-normal components (all wall faces at the node) from v. */
void uk_mel_geom_wall_project(const uk_mel_geom *g, size_t c, double *v)
{
    double basis[UK_MEL_MAX_WALL][3];
    int nb = 0;
    for (int k = 0; k < UK_MEL_MAX_WALL; k++) {
        int32_t w = g->cl_wall[UK_MEL_MAX_WALL * c + k];
        if (w < 0) continue;
        double nw[3];
        memcpy(nw, &g->bn->normal[3 * (size_t)w], sizeof nw);
        if (g->shape != UK_TANK_GEO) nw[2] = 0.0; /* vertical walls: horizontal normal */
        if (g->shape == UK_TANK_CYLINDER) {
            const double *x = &g->mesh->nodes[3 * (size_t)g->smesh[g->cl.node[c]]];
            nw[0] = x[0];
            nw[1] = x[1];
        }
        for (int b = 0; b < nb; b++) {
            double p = uk_vec_dot(nw, basis[b]);
            for (int d = 0; d < 3; d++) nw[d] -= p * basis[b][d];
        }
        double l = sqrt(uk_vec_dot(nw, nw));
        if (!(l > 1e-8)) continue;
        for (int d = 0; d < 3; d++) basis[nb][d] = nw[d] / l;
        nb++;
    }
    for (int b = 0; b < nb; b++) {
        double p = uk_vec_dot(v, basis[b]);
        for (int d = 0; d < 3; d++) v[d] -= p * basis[b][d];
    }
}


void uk_mel_geom_quality(const uk_mel_geom *g, double *min_angle_deg, double *min_nz)
{
    const uk_mesh *me = g->mesh;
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
        uk_vec_cross(e1, e2, n);
        double ln = sqrt(uk_vec_dot(n, n));
        nzmin = fmin(nzmin, ln > 0 ? n[2] / ln : -1.0);
        for (int k = 0; k < 3; k++) {
            double a[3], b[3];
            for (int d = 0; d < 3; d++) {
                a[d] = p[(k + 1) % 3][d] - p[k][d];
                b[d] = p[(k + 2) % 3][d] - p[k][d];
            }
            double c = uk_vec_dot(a, b) / sqrt(uk_vec_dot(a, a) * uk_vec_dot(b, b));
            amin = fmin(amin, acos(fmax(-1.0, fmin(1.0, c))) * 180.0 / M_PI);
        }
    }
    *min_angle_deg = amin;
    *min_nz = nzmin;
}

double uk_mel_geom_volume(const uk_mesh *me)
{
    double v = 0.0;
    for (size_t t = 0; t < me->n_tris; t++) {
        const int32_t *i = &me->tris[3 * t];
        double c[3];
        uk_vec_cross(&me->nodes[3 * (size_t)i[1]], &me->nodes[3 * (size_t)i[2]], c);
        v += uk_vec_dot(&me->nodes[3 * (size_t)i[0]], c) / 6.0;
    }
    return v;
}

/* int z^2/2 n_z dGamma over the boundary (= int z dV), m^4. */
double uk_mel_geom_zmoment(const uk_mesh *me)
{
    double s = 0.0;
    for (size_t t = 0; t < me->n_tris; t++) {
        const int32_t *i = &me->tris[3 * t];
        const double *a = &me->nodes[3 * (size_t)i[0]], *b = &me->nodes[3 * (size_t)i[1]], *c = &me->nodes[3 * (size_t)i[2]];
        double e1[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]}, e2[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]}, n[3];
        uk_vec_cross(e1, e2, n); /* |n| = 2 area */
        double z2 = (a[2] * a[2] + b[2] * b[2] + c[2] * c[2] + a[2] * b[2] + b[2] * c[2] + c[2] * a[2]) / 6.0;
        s += 0.5 * z2 * 0.5 * n[2];
    }
    return s;
}


static int build_stencils(uk_mel_geom *g)
{
    const uk_mesh *me = g->mesh;
    const size_t ns = g->ns;
    /* one-ring by surface triangles (duplicates removed) */
    size_t *cnt = calloc(ns + 1, sizeof *cnt);
    int32_t *ring = NULL, *rs = NULL;
    int status = UK_OK;
    UK_CHECK_GOTO(cnt, UK_ERR_NOMEM, "out of memory");
    for (size_t t = 0; t < me->n_tris; t++)
        if (me->tags[t] == UK_TAG_SURFACE)
            for (int k = 0; k < 3; k++) cnt[g->mesh2surf[me->tris[3 * t + k]]] += 2;
    UK_CHECK_GOTO(rs = calloc(ns + 1, sizeof *rs), UK_ERR_NOMEM, "out of memory");
    for (size_t j = 0; j < ns; j++) rs[j + 1] = rs[j] + (int32_t)cnt[j];
    UK_CHECK_GOTO(ring = malloc(((size_t)rs[ns] + 1) * sizeof *ring), UK_ERR_NOMEM, "out of memory");
    memset(cnt, 0, (ns + 1) * sizeof *cnt);
    for (size_t t = 0; t < me->n_tris; t++) {
        if (me->tags[t] != UK_TAG_SURFACE) continue;
        for (int k = 0; k < 3; k++) {
            int32_t j = g->mesh2surf[me->tris[3 * t + k]];
            for (int o = 1; o <= 2; o++) {
                int32_t i = g->mesh2surf[me->tris[3 * t + (k + o) % 3]];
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
            const double *a = &g->x0[3 * j], *b = &g->x0[3 * (size_t)ring[rs[j] + (int32_t)q]];
            hs += sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) + (a[2] - b[2]) * (a[2] - b[2]));
        }
        UK_CHECK_GOTO(cnt[j] > 0, UK_ERR_INPUT, "surface node %zu has no surface neighbour", j);
        g->h[j] = hs / (double)cnt[j];
    }
    /* two-ring: union of the one-rings of the one-ring */
    {
        size_t total = 0;
        for (size_t j = 0; j < ns; j++) {
            size_t c = cnt[j];
            for (size_t q = 0; q < cnt[j]; q++) c += cnt[ring[rs[j] + (int32_t)q]];
            total += c;
        }
        UK_CHECK_GOTO(g->st_start = calloc(ns + 1, sizeof *g->st_start), UK_ERR_NOMEM, "out of memory");
        UK_CHECK_GOTO(g->st_node = malloc((total + 1) * sizeof *g->st_node), UK_ERR_NOMEM, "out of memory");
        int32_t pos = 0;
        for (size_t j = 0; j < ns; j++) {
            g->st_start[j] = pos;
            for (size_t q = 0; q < cnt[j]; q++) {
                int32_t i1 = ring[rs[j] + (int32_t)q];
                for (size_t r = 0; r <= cnt[i1]; r++) {
                    int32_t i = r == 0 ? i1 : ring[rs[i1] + (int32_t)r - 1];
                    if (i == (int32_t)j) continue;
                    int dup = 0;
                    for (int32_t z = g->st_start[j]; z < pos && !dup; z++) dup = g->st_node[z] == i;
                    if (!dup) g->st_node[pos++] = i;
                }
            }
        }
        g->st_start[ns] = pos;
    }
cleanup:
    free(cnt);
    free(rs);
    free(ring);
    return status;
}

/* ---- contact lines and columns ---- */

static int cmp_theta_ctx_sort(const void *a, const void *b, const double *th)
{
    double x = th[*(const int32_t *)a], y = th[*(const int32_t *)b];
    return (x > y) - (x < y);
}
static const double *g_sort_theta; /* only during creation (qsort has no context) */
static int cmp_theta(const void *a, const void *b) { return cmp_theta_ctx_sort(a, b, g_sort_theta); }

/* Line of the surface nodes flagged in sel [ns]; of[ns] gets the line index or -1. */
static int build_line(uk_mel_geom *g, const uint8_t *sel, uk_mel_line *L, int32_t *of)
{
    int status = UK_OK;
    double *th = NULL;
    L->n = 0;
    for (size_t j = 0; j < g->ns; j++)
        if (sel[j]) L->n++;
    UK_CHECK_GOTO((L->node = malloc((L->n + 1) * sizeof *L->node)) && (L->sorted = malloc((L->n + 1) * sizeof *L->sorted)) &&
                      (L->theta0 = malloc((L->n + 1) * sizeof *L->theta0)) && (th = malloc((L->n + 1) * sizeof *th)),
                  UK_ERR_NOMEM, "out of memory");
    size_t c = 0;
    for (size_t j = 0; j < g->ns; j++) {
        of[j] = -1;
        if (!sel[j]) continue;
        of[j] = (int32_t)c;
        L->node[c] = (int32_t)j;
        th[c] = atan2(g->x0[3 * j + 1], g->x0[3 * j]);
        L->sorted[c] = (int32_t)c;
        c++;
    }
    g_sort_theta = th;
    qsort(L->sorted, L->n, sizeof *L->sorted, cmp_theta);
    g_sort_theta = NULL;
    for (size_t k = 0; k < L->n; k++) L->theta0[k] = th[L->sorted[k]];
cleanup:
    free(th);
    return status;
}

/* Column of the mesh nodes flagged in sel [N] between base z zb and line L (still level 0). */
static int build_column(uk_mel_geom *g, const uk_mesh *mesh, const uint8_t *sel, double zb, const uk_mel_line *L,
                        uk_mel_column *C, const char *what)
{
    C->n = 0;
    for (size_t i = 0; i < g->N; i++)
        if (sel[i]) C->n++;
    UK_CHECK((C->node = malloc((C->n + 1) * sizeof *C->node)) && (C->a = malloc((C->n + 1) * sizeof *C->a)) &&
                 (C->b = malloc((C->n + 1) * sizeof *C->b)) && (C->theta = malloc((C->n + 1) * sizeof *C->theta)) &&
                 (C->s = malloc((C->n + 1) * sizeof *C->s)) && (C->base = malloc((C->n + 1) * sizeof *C->base)),
             UK_ERR_NOMEM, "out of memory");
    size_t w = 0;
    for (size_t i = 0; i < g->N; i++) {
        if (!sel[i]) continue;
        const double *x = &mesh->nodes[3 * i];
        double theta = atan2(x[1], x[0]);
        /* bracketing contact nodes in still angle (cyclic) */
        size_t hi = 0;
        while (hi < L->n && L->theta0[hi] < theta) hi++;
        size_t lo = (hi + L->n - 1) % L->n;
        hi %= L->n;
        C->node[w] = (int32_t)i;
        C->a[w] = L->sorted[lo];
        C->b[w] = L->sorted[hi];
        C->theta[w] = theta;
        C->s[w] = (x[2] - zb) / (0.0 - zb);
        C->base[w] = zb;
        UK_CHECK(C->s[w] > -1e-9 && C->s[w] < 1.0 + 1e-9, UK_ERR_INPUT,
                 "%s node %zu at z = %g m is outside %g m .. still level 0", what, i, x[2], zb);
        w++;
    }
    return UK_OK;
}

static int build_walls(uk_mel_geom *g, const uk_mesh *mesh, int allow_roof)
{
    int status = UK_OK;
    const uk_bem_nodes *bn = g->bn;
    const size_t N = g->N;
    enum { EDGE_BIT = 1u << 6, RBOT_BIT = 1u << 7 };
    uint8_t *mask = calloc(N, 1), *sel = calloc(N > g->ns ? N : g->ns, 1);
    UK_CHECK_GOTO(mask && sel, UK_ERR_NOMEM, "out of memory");
    double zroof = 0.0;
    for (size_t t = 0; t < mesh->n_tris; t++) {
        uint8_t extra = 0;
        if (mesh->tags[t] == UK_TAG_ROOF) {
            UK_CHECK_GOTO(allow_roof, UK_ERR_NOTIMPL,
                          "free_surface: nonlinear: meshes with roof faces are not supported (triangle %zu)", t);
            double n[3], area;
            uk_mesh_triangle_normal(mesh, t, n, &area);
            extra = fabs(n[2]) < 0.5 ? EDGE_BIT : RBOT_BIT;
        }
        for (int k = 0; k < 3; k++) {
            mask[mesh->tris[3 * t + k]] |= (uint8_t)((1u << mesh->tags[t]) | extra);
            if (mesh->tags[t] == UK_TAG_ROOF) zroof = fmin(zroof, mesh->nodes[3 * (size_t)mesh->tris[3 * t + k] + 2]);
        }
    }
    const uint8_t WALL = 1u << UK_TAG_WALL, SURF = 1u << UK_TAG_SURFACE, ROOF = 1u << UK_TAG_ROOF;
    /* vertical walls only: wall nodes are moved along z (cylinder and box walls are; a geo
     * tank's wall triangles must be within ~6 degrees of vertical: faceting tolerance) */
    for (size_t t = 0; t < mesh->n_tris && g->shape == UK_TANK_GEO; t++) {
        if (mesh->tags[t] != UK_TAG_WALL) continue;
        double n[3], area;
        uk_mesh_triangle_normal(mesh, t, n, &area);
        UK_CHECK_GOTO(fabs(n[2]) < 0.1, UK_ERR_NOTIMPL,
                      "free_surface: nonlinear needs vertical tank walls (wall triangle %zu has a normal with "
                      "z component %.3g); sloping walls are not supported", t, n[2]);
    }
    /* wall contact line */
    for (size_t j = 0; j < g->ns; j++) sel[j] = (mask[g->smesh[j]] & WALL) != 0;
    UK_CHECK_GOTO((g->cl_of = malloc(g->ns * sizeof *g->cl_of)) && (g->jl_of = malloc(g->ns * sizeof *g->jl_of)),
                  UK_ERR_NOMEM, "out of memory");
    UK_CALL_GOTO(build_line(g, sel, &g->cl, g->cl_of));
    UK_CHECK_GOTO(g->cl.n >= 3, UK_ERR_INPUT, "the free surface has %zu contact-line nodes (expected a closed contact line)", g->cl.n);
    UK_CHECK_GOTO((g->cl_wall = malloc(UK_MEL_MAX_WALL * g->cl.n * sizeof *g->cl_wall)), UK_ERR_NOMEM, "out of memory");
    for (size_t c = 0; c < g->cl.n; c++) {
        int32_t mn = g->smesh[g->cl.node[c]];
        int nwc = 0;
        for (int k = 0; k < UK_MEL_MAX_WALL; k++) g->cl_wall[UK_MEL_MAX_WALL * c + k] = -1;
        for (int32_t b = bn->first_copy[mn]; b < bn->first_copy[mn] + bn->n_copies[mn]; b++)
            if (!bn->dirichlet[b] && bn->tag[b] == UK_TAG_WALL && nwc < UK_MEL_MAX_WALL)
                g->cl_wall[UK_MEL_MAX_WALL * c + nwc++] = b;
        UK_CHECK_GOTO(nwc > 0, UK_ERR_INPUT, "contact-line mesh node %d has no wall copy", (int)mn);
    }
    /* wall nodes */
    for (size_t i = 0; i < N; i++) sel[i] = mask[i] == WALL;
    UK_CALL_GOTO(build_column(g, mesh, sel, -g->depth, &g->cl, &g->wall, "wall"));
    /* roof contact line (surface nodes on the roof edge) and the edge nodes */
    for (size_t j = 0; j < g->ns; j++) sel[j] = (mask[g->smesh[j]] & ROOF) != 0;
    UK_CALL_GOTO(build_line(g, sel, &g->jl, g->jl_of));
    UK_CHECK_GOTO((g->jl_roof = malloc((g->jl.n + 1) * sizeof *g->jl_roof)), UK_ERR_NOMEM, "out of memory");
    for (size_t c = 0; c < g->jl.n; c++) {
        int32_t mn = g->smesh[g->jl.node[c]];
        g->jl_roof[c] = -1;
        for (int32_t b = bn->first_copy[mn]; b < bn->first_copy[mn] + bn->n_copies[mn]; b++)
            if (!bn->dirichlet[b] && bn->tag[b] == UK_TAG_ROOF && g->jl_roof[c] < 0) g->jl_roof[c] = b;
        UK_CHECK_GOTO(g->jl_roof[c] >= 0 && !(mask[mn] & WALL), UK_ERR_NOTIMPL,
                      "free_surface: nonlinear with a roof needs a rim gap: surface node at mesh node %d touches %s",
                      (int)mn, g->jl_roof[c] < 0 ? "no roof copy" : "both the roof and the wall");
    }
    UK_CHECK_GOTO(g->jl.n == 0 || g->jl.n >= 3, UK_ERR_INPUT, "the rim-gap surface has %zu roof contact nodes", g->jl.n);
    for (size_t i = 0; i < N; i++) sel[i] = (mask[i] & EDGE_BIT) && !(mask[i] & (RBOT_BIT | SURF));
    if (g->jl.n > 0) UK_CALL_GOTO(build_column(g, mesh, sel, zroof, &g->jl, &g->edge, "roof edge"));
cleanup:
    free(mask);
    free(sel);
    return status;
}

void uk_mel_geom_free(uk_mel_geom *g)
{
    if (!g) return;
    void *p[] = {g->surf, g->smesh, g->mesh2surf, g->x0, g->st_start, g->st_node, g->h, g->cl.node, g->cl.sorted,
                 g->cl.theta0, g->cl_wall, g->cl_of, g->wall.node, g->wall.a, g->wall.b, g->wall.theta, g->wall.s,
                 g->wall.base, g->jl.node, g->jl.sorted, g->jl.theta0, g->jl_of, g->jl_roof, g->edge.node, g->edge.a,
                 g->edge.b, g->edge.theta, g->edge.s, g->edge.base, g->nrm, g->fit};
    for (size_t k = 0; k < sizeof p / sizeof *p; k++) free(p[k]);
    memset(g, 0, sizeof *g);
}

int uk_mel_geom_init(uk_mel_geom *g, const uk_liquid_params *p, uk_mesh *mesh, const uk_bem_nodes *bn, int allow_roof)
{
    int status = UK_OK;
    memset(g, 0, sizeof *g);
    g->depth = p->liquid_depth;
    g->shape = p->shape;
    g->R = p->radius;
    g->Lx = 0.5 * p->length;
    g->Ly = 0.5 * p->width;
    g->mesh = mesh;
    g->bn = bn;
    g->N = mesh->n_nodes;
    const size_t N = g->N;
    UK_CHECK_GOTO(g->mesh2surf = malloc(N * sizeof *g->mesh2surf), UK_ERR_NOMEM, "out of memory");
    for (size_t i = 0; i < N; i++) g->mesh2surf[i] = -1;
    for (size_t i = 0; i < N; i++)
        for (int32_t b = bn->first_copy[i]; b < bn->first_copy[i] + bn->n_copies[i]; b++)
            if (bn->dirichlet[b]) {
                g->mesh2surf[i] = (int32_t)g->ns++;
                break;
            }
    UK_CHECK_GOTO(g->ns > 0, UK_ERR_INPUT, "the mesh has no free-surface triangles (tag surface)");
    const size_t ns = g->ns;
#define ALLOC(p, count) UK_CHECK_GOTO(((p) = calloc((count), sizeof *(p))) != NULL, UK_ERR_NOMEM, "out of memory")
    ALLOC(g->surf, ns);
    ALLOC(g->smesh, ns);
    ALLOC(g->x0, 3 * ns);
    ALLOC(g->h, ns);
    ALLOC(g->nrm, 3 * ns);
    ALLOC(g->fit, 2 * ns);
#undef ALLOC
    for (size_t i = 0; i < N; i++) {
        int32_t j = g->mesh2surf[i];
        if (j < 0) continue;
        g->smesh[j] = (int32_t)i;
        for (int32_t b = bn->first_copy[i]; b < bn->first_copy[i] + bn->n_copies[i]; b++)
            if (bn->dirichlet[b]) {
                g->surf[j] = b;
                break;
            }
        memcpy(&g->x0[3 * (size_t)j], &mesh->nodes[3 * i], 3 * sizeof(double));
        UK_CHECK_GOTO(fabs(mesh->nodes[3 * i + 2]) < 1e-9, UK_ERR_INPUT,
                      "free-surface node %zu is at z = %g m, expected the still level z = 0", i, mesh->nodes[3 * i + 2]);
    }
    UK_CALL_GOTO(build_stencils(g));
    UK_CALL_GOTO(build_walls(g, mesh, allow_roof));
    return UK_OK;
cleanup:
    uk_mel_geom_free(g);
    return status;
}

/* ---- smoothing and the volume ---- */

/* Angle-weighted unit normals of the surface nodes at the mesh's current
 * geometry, into g->nrm (only the smoothing needs them). */
static void uk_mel_geom_normals(uk_mel_geom *g)
{
    const uk_mesh *me = g->mesh;
    memset(g->nrm, 0, 3 * g->ns * sizeof *g->nrm);
    for (size_t t = 0; t < me->n_tris; t++) {
        if (me->tags[t] != UK_TAG_SURFACE) continue;
        const int32_t *v = &me->tris[3 * t];
        double n[3], area;
        uk_mesh_triangle_normal(me, t, n, &area);
        for (int k = 0; k < 3; k++) {
            const double *p0 = &me->nodes[3 * (size_t)v[k]], *p1 = &me->nodes[3 * (size_t)v[(k + 1) % 3]],
                         *p2 = &me->nodes[3 * (size_t)v[(k + 2) % 3]];
            double e1[3] = {p1[0] - p0[0], p1[1] - p0[1], p1[2] - p0[2]}, e2[3] = {p2[0] - p0[0], p2[1] - p0[1], p2[2] - p0[2]};
            double c = uk_vec_dot(e1, e2) / sqrt(uk_vec_dot(e1, e1) * uk_vec_dot(e2, e2));
            double ang = acos(fmax(-1.0, fmin(1.0, c)));
            double *o = &g->nrm[3 * (size_t)g->mesh2surf[v[k]]];
            for (int d = 0; d < 3; d++) o[d] += ang * n[d];
        }
    }
    for (size_t j = 0; j < g->ns; j++) {
        double *o = &g->nrm[3 * j], l = sqrt(uk_vec_dot(o, o));
        for (int d = 0; d < 3; d++) o[d] /= l;
    }
}


int uk_mel_geom_smooth(uk_mel_geom *g, double *X, double *P, double s)
{
    uk_mel_geom_apply(g, X);
    uk_mel_geom_normals(g);
    for (size_t j = 0; j < g->ns; j++) {
        const double *n = &g->nrm[3 * j];
        double st[3], tt[3];
        UK_CALL(uk_mel_geom_fit_node(g, j, X, n, NULL, 1, &g->fit[2 * j], st, tt));
        UK_CALL(uk_mel_geom_fit_node(g, j, X, n, P, 1, &g->fit[2 * j + 1], st, tt));
    }
    for (size_t j = 0; j < g->ns; j++) {
        const double *n = &g->nrm[3 * j];
        double d[3] = {s * g->fit[2 * j] * n[0], s * g->fit[2 * j] * n[1], s * g->fit[2 * j] * n[2]};
        if (g->cl_of[j] >= 0) uk_mel_geom_wall_project(g, (size_t)g->cl_of[j], d);
        if (g->jl_of[j] >= 0) d[0] = d[1] = 0.0; /* on the roof edge: along z only */
        for (int k = 0; k < 3; k++) X[3 * j + k] += d[k];
        P[j] += s * (g->fit[2 * j + 1] - P[j]);
    }
    uk_mel_geom_project_contact(g, X);
    return UK_OK;
}

void uk_mel_geom_correct_volume(uk_mel_geom *g, double *X, double volume0, double *applied)
{
    double area = 0.0;
    for (size_t t = 0; t < g->mesh->n_tris; t++) {
        if (g->mesh->tags[t] != UK_TAG_SURFACE) continue;
        double n[3], a;
        uk_mesh_triangle_normal(g->mesh, t, n, &a);
        area += a * n[2];
    }
    for (int it = 0; it < 4 && area > 0.0; it++) {
        uk_mel_geom_apply(g, X);
        double dv = volume0 - uk_mel_geom_volume(g->mesh);
        if (fabs(dv) <= 1e-15 * volume0) break;
        double dz = dv / area;
        for (size_t j = 0; j < g->ns; j++) X[3 * j + 2] += dz;
        *applied -= dv;
    }
}
