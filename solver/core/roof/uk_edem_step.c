/* uk_edem — forces (pore springs, element springs, walls, buoyancy, loads),
 * the neighbour list and the velocity-Verlet step.  No allocation here. */
#include "uk_edem_impl.h"

#include <math.h>
#include <string.h>

#include "uk_error.h"
#include "uk_vec.h"


/* ---- neighbour list ---- */

static int bonded(const uk_edem *s, size_t i, size_t j)
{
    for (size_t q = s->adj_start[i]; q < s->adj_start[i + 1]; q++) {
        const uk_edem_bond_t *b = &s->bonds[s->adj[q]];
        if (!b->broken && ((size_t)b->a == j || (size_t)b->b == j)) return 1;
    }
    return 0;
}

int uk_edem_impl_neighbours(uk_edem *s)
{
    uk_edem_pair_t *tp = s->pairs_old;
    s->pairs_old = s->pairs;
    s->pairs = tp;
    size_t *ts = s->pair_start_old;
    s->pair_start_old = s->pair_start;
    s->pair_start = ts;
    s->n_pairs_old = s->n_pairs;

    /* cell indices are integers: a particle thrown far away (an unstable run)
     * must stop the run here, not overflow them */
    const double far = 1e12 * s->cell_size;
    for (size_t i = 0; i < s->n; i++) {
        const double *xi = &s->x[3 * i];
        if (!(fabs(xi[0]) < far && fabs(xi[1]) < far && fabs(xi[2]) < far))
            return UK_ERROR(UK_ERR_NUMERIC,
                            "edem: roof particle %zu left the domain (at %g, %g, %g m, t = %g s): the roof motion "
                            "became unstable (time step too large, or coupling: explicit with a light roof?)",
                            i, xi[0], xi[1], xi[2], s->time);
    }
    uk_edem_impl_hash_build(s, s->cell_size);
    size_t np = 0;
    for (size_t i = 0; i < s->n; i++) {
        s->pair_start[i] = np;
        const int64_t *ci = s->cell + 3 * i;
        for (int dx = -1; dx <= 1; dx++)
            for (int dy = -1; dy <= 1; dy++)
                for (int dz = -1; dz <= 1; dz++) {
                    const int64_t cx = ci[0] + dx, cy = ci[1] + dy, cz = ci[2] + dz;
                    for (int64_t jj = s->head[uk_edem_impl_hash_cell(cx, cy, cz, s->n_hash)]; jj >= 0; jj = s->next[jj]) {
                        const size_t j = (size_t)jj;
                        if (j <= i) continue;
                        const int64_t *cj = s->cell + 3 * j;
                        if (cj[0] != cx || cj[1] != cy || cj[2] != cz) continue;
                        double d[3];
                        for (int k = 0; k < 3; k++) d[k] = s->x[3 * j + k] - s->x[3 * i + k];
                        const double reach = s->r[i] + s->r[j] + s->skin;
                        if (uk_vec_dot(d, d) > reach * reach) continue;
                        if (bonded(s, i, j)) continue;
                        if (np == s->cap_pairs)
                            return UK_ERROR(UK_ERR_NUMERIC,
                                            "edem: more than %zu element-spring candidates (%zu per particle); "
                                            "raise edem max_contacts or check for a collapsed packing",
                                            s->cap_pairs, s->cap_pairs / s->n);
                        uk_edem_pair_t *p = &s->pairs[np++];
                        p->a = (int32_t)i;
                        p->b = (int32_t)j;
                        p->touching = 0;
                        p->fs[0] = p->fs[1] = p->fs[2] = 0;
                        for (size_t q = s->pair_start_old[i]; q < s->pair_start_old[i + 1]; q++)
                            if ((size_t)s->pairs_old[q].b == j) {
                                p->touching = s->pairs_old[q].touching;
                                memcpy(p->fs, s->pairs_old[q].fs, sizeof p->fs);
                                break;
                            }
                    }
                }
    }
    s->pair_start[s->n] = np;
    s->n_pairs = np;
    memcpy(s->x_build, s->x, 3 * s->n * sizeof(double));
    s->need_rebuild = 0;
    return UK_OK;
}

/* Turn the stored shear force into the current tangent plane (keeping its
 * magnitude) and add the increment -k vt dt. */
static void shear_update(double *fs, const double *n, const double *vt, double k, double dt)
{
    const double fn = uk_vec_dot(fs, n);
    if (fn != 0.0) {
        const double f2 = uk_vec_dot(fs, fs);
        for (int d = 0; d < 3; d++) fs[d] -= fn * n[d];
        const double g2 = f2 - fn * fn;
        if (g2 > 0 && fn * fn > 1e-14 * f2) {
            const double sc = sqrt(f2 / g2);
            for (int d = 0; d < 3; d++) fs[d] *= sc;
        }
    }
    for (int d = 0; d < 3; d++) fs[d] -= k * vt[d] * dt;
}

/* ---- forces ---- */

int uk_edem_impl_forces(uk_edem *s, double dt)
{
    const size_t n = s->n;
    double power = 0;   /* W dissipated by dashpots and mass damping */
    double slip = 0;    /* J released by slider slip */
    memset(s->f, 0, 3 * n * sizeof(double));
    memset(s->t, 0, 3 * n * sizeof(double));
    const double g_eff = s->gravity + s->accel_z;

    /* body forces, loads, buoyancy, mass damping */
    for (size_t i = 0; i < n; i++) {
        double *f = s->f + 3 * i, *t = s->t + 3 * i;
        const double *v = s->v + 3 * i, *w = s->w + 3 * i;
        for (int d = 0; d < 3; d++) f[d] = s->f_load[3 * i + d];
        f[2] -= s->m[i] * s->gravity;
        if (s->area_bottom[i] > 0 && s->rho_liquid > 0) {
            const double depth = s->level - (s->x[3 * i + 2] - s->r[i]);
            if (depth > 0) f[2] += s->rho_liquid * g_eff * s->area_bottom[i] * depth;
        }
        if (s->mass_damping > 0) {
            const double cm = s->mass_damping * s->m[i], ci = s->mass_damping * s->I[i];
            for (int d = 0; d < 3; d++) {
                f[d] -= cm * v[d];
                t[d] -= ci * w[d];
            }
            power += cm * uk_vec_dot(v, v) + ci * uk_vec_dot(w, w);
        }
    }

    /* pore springs */
    for (size_t bi = 0; bi < s->n_bonds; bi++) {
        uk_edem_bond_t *b = &s->bonds[bi];
        if (b->broken) continue;
        const size_t i = (size_t)b->a, j = (size_t)b->b;
        double d[3], nrm[3];
        for (int k = 0; k < 3; k++) d[k] = s->x[3 * j + k] - s->x[3 * i + k];
        const double dist = sqrt(uk_vec_dot(d, d));
        for (int k = 0; k < 3; k++) nrm[k] = d[k] / dist;
        const double ai = dist * s->r[i] / (s->r[i] + s->r[j]), aj = dist - ai;
        /* contact-point velocities */
        double arm_i[3], arm_j[3], wi[3], wj[3], vrel[3];
        for (int k = 0; k < 3; k++) { arm_i[k] = ai * nrm[k]; arm_j[k] = -aj * nrm[k]; }
        uk_vec_cross(s->w + 3 * i, arm_i, wi);
        uk_vec_cross(s->w + 3 * j, arm_j, wj);
        for (int k = 0; k < 3; k++) vrel[k] = (s->v[3 * j + k] + wj[k]) - (s->v[3 * i + k] + wi[k]);
        const double vn = uk_vec_dot(vrel, nrm);
        double vt[3];
        for (int k = 0; k < 3; k++) vt[k] = vrel[k] - vn * nrm[k];
        shear_update(b->fs, nrm, vt, b->ks, dt);
        const double dn = dist - b->d0;
        double fsp[3];
        for (int k = 0; k < 3; k++) fsp[k] = -b->kn * dn * nrm[k] + b->fs[k];
        if ((s->break_strain > 0 && dn > s->break_strain * b->d0) ||
            (s->break_force > 0 && uk_vec_dot(fsp, fsp) > s->break_force * s->break_force)) {
            b->broken = 1;
            s->n_broken++;
            s->need_rebuild = 1;
            memset(b->f, 0, sizeof b->f);
            continue;
        }
        double F[3];
        for (int k = 0; k < 3; k++) F[k] = fsp[k] - b->cn * vn * nrm[k] - b->cs * vt[k];
        power += b->cn * vn * vn + b->cs * uk_vec_dot(vt, vt);
        memcpy(b->f, F, sizeof b->f);
        double ti[3], tj[3];
        uk_vec_cross(arm_j, F, tj);        /* torque on j: (c - x_j) x F */
        uk_vec_cross(arm_i, F, ti);        /* torque on i: (c - x_i) x (-F) = -(arm_i x F) */
        /* bending and twisting springs on the relative rotation */
        double dphi[3], dw[3];
        for (int k = 0; k < 3; k++) {
            dphi[k] = s->phi[3 * j + k] - s->phi[3 * i + k];
            dw[k] = s->w[3 * j + k] - s->w[3 * i + k];
        }
        const double pn = uk_vec_dot(dphi, nrm), wn = uk_vec_dot(dw, nrm);
        double M[3];
        for (int k = 0; k < 3; k++) {
            const double pb = dphi[k] - pn * nrm[k], wb = dw[k] - wn * nrm[k];
            M[k] = -b->kb * pb - b->kt * pn * nrm[k] - b->cb * wb - b->ct * wn * nrm[k];
        }
        power += b->cb * (uk_vec_dot(dw, dw) - wn * wn) + b->ct * wn * wn;
        for (int k = 0; k < 3; k++) {
            s->f[3 * j + k] += F[k];
            s->f[3 * i + k] -= F[k];
            s->t[3 * j + k] += tj[k] + M[k];
            s->t[3 * i + k] -= ti[k] + M[k];
        }
    }

    /* element springs between unbonded particles */
    size_t touching = 0;
    for (size_t q = 0; q < s->n_pairs; q++) {
        uk_edem_pair_t *p = &s->pairs[q];
        const size_t i = (size_t)p->a, j = (size_t)p->b;
        double d[3], nrm[3];
        for (int k = 0; k < 3; k++) d[k] = s->x[3 * j + k] - s->x[3 * i + k];
        const double dist = sqrt(uk_vec_dot(d, d));
        const double ov = s->r[i] + s->r[j] - dist;
        if (ov <= 0 || dist <= 0) {
            p->touching = 0;
            p->fs[0] = p->fs[1] = p->fs[2] = 0;
            continue;
        }
        p->touching = 1;
        touching++;
        for (int k = 0; k < 3; k++) nrm[k] = d[k] / dist;
        const double ai = s->r[i] - 0.5 * ov, aj = s->r[j] - 0.5 * ov;
        double arm_i[3], arm_j[3], wi[3], wj[3], vrel[3], vt[3];
        for (int k = 0; k < 3; k++) { arm_i[k] = ai * nrm[k]; arm_j[k] = -aj * nrm[k]; }
        uk_vec_cross(s->w + 3 * i, arm_i, wi);
        uk_vec_cross(s->w + 3 * j, arm_j, wj);
        for (int k = 0; k < 3; k++) vrel[k] = (s->v[3 * j + k] + wj[k]) - (s->v[3 * i + k] + wi[k]);
        const double vn = uk_vec_dot(vrel, nrm);
        for (int k = 0; k < 3; k++) vt[k] = vrel[k] - vn * nrm[k];
        const double me = s->m[i] * s->m[j] / (s->m[i] + s->m[j]);
        const double cn = 2.0 * s->zeta_c * sqrt(me * s->kn_c), cs = 2.0 * s->zeta_c * sqrt(me * s->ks_c);
        double fn = s->kn_c * ov - cn * vn;
        if (fn < 0) fn = 0;
        else power += cn * vn * vn;
        shear_update(p->fs, nrm, vt, s->ks_c, dt);
        double ft[3];
        const double fs2 = uk_vec_dot(p->fs, p->fs), lim = s->mu * fn;
        if (fs2 > lim * lim) {
            const double sc = fs2 > 0 ? lim / sqrt(fs2) : 0;
            slip += 0.5 * fs2 * (1.0 - sc * sc) / s->ks_c;
            for (int k = 0; k < 3; k++) { p->fs[k] *= sc; ft[k] = p->fs[k]; }
        } else {
            for (int k = 0; k < 3; k++) ft[k] = p->fs[k] - cs * vt[k];
            power += cs * uk_vec_dot(vt, vt);
        }
        double F[3], ti[3], tj[3];
        for (int k = 0; k < 3; k++) F[k] = fn * nrm[k] + ft[k];
        uk_vec_cross(arm_j, F, tj);
        uk_vec_cross(arm_i, F, ti);
        for (int k = 0; k < 3; k++) {
            s->f[3 * j + k] += F[k];
            s->f[3 * i + k] -= F[k];
            s->t[3 * j + k] += tj[k];
            s->t[3 * i + k] -= ti[k];
        }
    }

    /* rigid walls */
    for (size_t i = 0; i < n; i++) {
        const double *x = s->x + 3 * i;
        for (int wk = 0; wk < s->n_walls; wk++) {
            const uk_edem_wall *wl = &s->walls[wk];
            double *fs = s->wall_fs + 3 * ((size_t)wk + (size_t)s->n_walls * i);
            uint8_t *touch = s->wall_touch + (size_t)wk + (size_t)s->n_walls * i;
            double gap, nrm[3];
            if (wl->type == UK_EDEM_WALL_PLANE) {
                double dx[3] = {x[0] - wl->point[0], x[1] - wl->point[1], x[2] - wl->point[2]};
                gap = uk_vec_dot(dx, wl->normal);
                memcpy(nrm, wl->normal, sizeof nrm);
            } else {
                const double rho = sqrt(x[0] * x[0] + x[1] * x[1]);
                gap = wl->radius - rho;
                if (rho > 0) { nrm[0] = -x[0] / rho; nrm[1] = -x[1] / rho; }
                else { nrm[0] = 1; nrm[1] = 0; }
                nrm[2] = 0;
            }
            const double ov = s->r[i] - gap;
            if (ov <= 0) {
                *touch = 0;
                fs[0] = fs[1] = fs[2] = 0;
                continue;
            }
            *touch = 1;
            touching++;
            double arm[3], wa[3], vc[3], vt[3];
            for (int k = 0; k < 3; k++) arm[k] = -gap * nrm[k];
            uk_vec_cross(s->w + 3 * i, arm, wa);
            for (int k = 0; k < 3; k++) vc[k] = s->v[3 * i + k] + wa[k];
            const double vn = uk_vec_dot(vc, nrm);
            for (int k = 0; k < 3; k++) vt[k] = vc[k] - vn * nrm[k];
            const double cn = 2.0 * s->zeta_c * sqrt(s->m[i] * s->kn_c), cs = 2.0 * s->zeta_c * sqrt(s->m[i] * s->ks_c);
            double fn = s->kn_c * ov - cn * vn;
            if (fn < 0) fn = 0;
            else power += cn * vn * vn;
            shear_update(fs, nrm, vt, s->ks_c, dt);
            double ft[3];
            const double fs2 = uk_vec_dot(fs, fs), lim = s->mu * fn;
            if (fs2 > lim * lim) {
                const double sc = fs2 > 0 ? lim / sqrt(fs2) : 0;
                slip += 0.5 * fs2 * (1.0 - sc * sc) / s->ks_c;
                for (int k = 0; k < 3; k++) { fs[k] *= sc; ft[k] = fs[k]; }
            } else {
                for (int k = 0; k < 3; k++) ft[k] = fs[k] - cs * vt[k];
                power += cs * uk_vec_dot(vt, vt);
            }
            double F[3], tq[3];
            for (int k = 0; k < 3; k++) F[k] = fn * nrm[k] + ft[k];
            uk_vec_cross(arm, F, tq);
            for (int k = 0; k < 3; k++) {
                s->f[3 * i + k] += F[k];
                s->t[3 * i + k] += tq[k];
            }
        }
    }
    s->n_touching = touching;
    s->dissipated += power * dt + slip;
    return UK_OK;
}

/* ---- the step ---- */

static int kick(uk_edem *s, double h, const double *ab, const double *fext)
{
    double check = 0;
    for (size_t i = 0; i < s->n; i++) {
        const unsigned fx = s->fix[i];
        const double im = s->inv_m[i], iI = s->inv_I[i], m = s->m[i];
        for (int d = 0; d < 3; d++) {
            double fd = s->f[3 * i + d] - m * ab[d];
            if (fext) fd += fext[3 * i + d];
            if (fx & (1u << d)) s->v[3 * i + d] = 0;
            else s->v[3 * i + d] += h * fd * im;
            if (fx & (8u << d)) s->w[3 * i + d] = 0;
            else s->w[3 * i + d] += h * s->t[3 * i + d] * iI;
            check += s->v[3 * i + d] + s->w[3 * i + d];
        }
    }
    if (!isfinite(check)) {
        return UK_ERROR(UK_ERR_NUMERIC,
                        "edem: non-finite particle velocity at t = %g s; the step may exceed the stability "
                        "limit %g s or a load is not finite", s->time, s->dt.dt_crit);
    }
    return UK_OK;
}

static int step_impl(uk_edem *s, double dt, const double accel_base[3], double *external_forces,
                     uk_edem_force_fn fn, void *ctx, int refresh);

int uk_edem_step(uk_edem *s, double dt, const double accel_base[3], const double *external_forces)
{
    /* the forces are only read when no callback is given */
    return step_impl(s, dt, accel_base, (double *)external_forces, NULL, NULL, 0);
}

int uk_edem_step_coupled(uk_edem *s, double dt, const double accel_base[3], double *external_forces,
                         uk_edem_force_fn fn, void *ctx, int refresh)
{
    UK_CHECK(fn && external_forces, UK_ERR_INPUT, "edem: coupled step needs a force callback and its buffer");
    return step_impl(s, dt, accel_base, external_forces, fn, ctx, refresh);
}

int uk_edem_refresh_forces(uk_edem *s)
{
    UK_CHECK(s, UK_ERR_INPUT, "edem: no system given");
    if (!s->forces_valid) {
        UK_CALL(uk_edem_impl_forces(s, 0.0));
        s->forces_valid = 1;
    }
    return UK_OK;
}

static int step_impl(uk_edem *s, double dt, const double accel_base[3], double *external_forces,
                     uk_edem_force_fn fn, void *ctx, int refresh)
{
    UK_CHECK(s, UK_ERR_INPUT, "edem: no system given");
    UK_CHECK(dt > 0 && isfinite(dt), UK_ERR_INPUT, "edem: time step must be a positive number of seconds, got %g", dt);
    UK_CHECK(dt <= s->dt.dt_crit, UK_ERR_INPUT,
             "edem: time step %g s is above the stability limit %g s (dt/dt_crit = %.3g, set by particle %zu); "
             "use a roof time step <= %g s", dt, s->dt.dt_crit, dt / s->dt.dt_crit, s->dt.particle, s->dt.dt_crit);
    static const double zero[3] = {0, 0, 0};
    const double *ab = accel_base ? accel_base : zero;
    s->accel_z = ab[2];
    if (!s->forces_valid) {
        UK_CALL(uk_edem_impl_forces(s, 0.0));
        s->forces_valid = 1;
        refresh = 1;
    }
    if (fn && refresh) UK_CALL(fn(ctx, s, ab, external_forces));
    UK_CALL(kick(s, 0.5 * dt, ab, external_forces));

    double worst = 0, work = 0;
    for (size_t i = 0; i < s->n; i++) {
        double dd = 0;
        for (int d = 0; d < 3; d++) {
            const double vd = s->v[3 * i + d];
            s->x[3 * i + d] += dt * vd;
            s->phi[3 * i + d] += dt * s->w[3 * i + d];
            double fe = -s->m[i] * ab[d];
            if (external_forces) fe += external_forces[3 * i + d];
            work += fe * vd * dt;
            const double e = s->x[3 * i + d] - s->x_build[3 * i + d];
            dd += e * e;
        }
        if (dd > worst) worst = dd;
    }
    s->external += work;
    if (s->need_rebuild || worst > 0.25 * s->skin * s->skin) UK_CALL(uk_edem_impl_neighbours(s));
    UK_CALL(uk_edem_impl_forces(s, dt));
    s->time += dt;
    if (fn) UK_CALL(fn(ctx, s, ab, external_forces));
    UK_CALL(kick(s, 0.5 * dt, ab, external_forces));
    return UK_OK;
}
