/* uk_edem — forces at the current state (body forces, loads, buoyancy, mass
 * damping, pore springs, element springs, walls), the bond forces read back
 * from them, and the energy bookkeeping.  No allocation here. */
#include "uk_edem_impl.h"

#include <math.h>
#include <string.h>

#include "uk_error.h"
#include "uk_vec.h"

/* Turn the stored shear force into the current tangent plane (keeping its
 * magnitude) and add the increment -k vt dt. */
void uk_edem_impl_shear_update(double *fs, const double *n, const double *vt, double k, double dt)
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

/* The contact tallies after an evaluation of the state at time t (s since the reset). */
static void contacts_tally(uk_edem *s, double t, size_t wall_particles, size_t wall_events, double wall_max)
{
    uk_edem_contacts *c = &s->contacts;
    c->wall_touching = wall_particles;
    c->wall_max = wall_max;
    c->wall_events += wall_events;
    if (wall_particles > c->wall_touching_peak) c->wall_touching_peak = wall_particles;
    if (wall_max > c->wall_peak) { c->wall_peak = wall_max; c->wall_peak_t = t; }
    if (c->seal_net > c->seal_net_peak) { c->seal_net_peak = c->seal_net; c->seal_net_peak_t = t; }
    if (c->seal_max > c->seal_max_peak) { c->seal_max_peak = c->seal_max; c->seal_max_peak_t = t; }
}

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
            if (depth > 0 || s->linear_buoyancy) f[2] += s->rho_liquid * g_eff * s->area_bottom[i] * depth;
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
        uk_edem_impl_shear_update(b->fs, nrm, vt, b->ks, dt);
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
        uk_edem_impl_shear_update(p->fs, nrm, vt, s->ks_c, dt);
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

    /* rim seal */
    uk_edem_impl_seal_forces(s, dt, &power, &slip);

    /* rigid walls */
    size_t wall_particles = 0, wall_events = 0;
    double wall_max2 = 0.0;
    for (size_t i = 0; i < n; i++) {
        const double *x = s->x + 3 * i;
        int on_wall = 0;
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
            if (!*touch) wall_events++;
            *touch = 1;
            on_wall = 1;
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
            uk_edem_impl_shear_update(fs, nrm, vt, s->ks_c, dt);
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
            const double f2 = uk_vec_dot(F, F);
            if (f2 > wall_max2) wall_max2 = f2;
        }
        wall_particles += (size_t)on_wall;
    }
    s->n_touching = touching;
    contacts_tally(s, s->time + dt - s->contacts_t0, wall_particles, wall_events, sqrt(wall_max2));
    s->dissipated += power * dt + slip;
    return UK_OK;
}

/* ---- bond forces ---- */

/* The stored bond force f is the force on b (uk_edem_impl_forces adds it to
 * particle b and subtracts it from a); its normal spring part is
 * -kn (l - d0) n with n the unit vector from a to b, so tension (l > d0)
 * gives f.n < 0 and the tension is -(f.n). */
void uk_edem_bond_normal_forces(const uk_edem *sys, double *out)
{
    const double *x = sys->x;
    for (size_t k = 0; k < sys->n_bonds; k++) {
        const uk_edem_bond_t *bd = &sys->bonds[k];
        const double *f = bd->f;
        double d[3], l = 0.0;
        for (int q = 0; q < 3; q++) {
            d[q] = x[3 * bd->b + q] - x[3 * bd->a + q];
            l += d[q] * d[q];
        }
        l = sqrt(l);
        out[k] = bd->broken || l <= 0.0 ? 0.0 : -(f[0] * d[0] + f[1] * d[1] + f[2] * d[2]) / l;
    }
}

/* ---- energy ---- */

void uk_edem_energy_get(const uk_edem *s, uk_edem_energy *e)
{
    memset(e, 0, sizeof *e);
    for (size_t i = 0; i < s->n; i++) {
        const double *v = s->v + 3 * i, *w = s->w + 3 * i, *x = s->x + 3 * i;
        e->kinetic += 0.5 * s->m[i] * uk_vec_dot(v, v);
        e->rotational += 0.5 * s->I[i] * uk_vec_dot(w, w);
        e->gravity += s->m[i] * s->gravity * x[2];
        e->load -= uk_vec_dot(s->f_load + 3 * i, x);
        if (s->area_bottom[i] > 0 && s->rho_liquid > 0) {
            const double depth = s->level - (x[2] - s->r[i]);
            if (depth > 0 || s->linear_buoyancy) e->buoyancy += 0.5 * s->rho_liquid * s->gravity * s->area_bottom[i] * depth * depth;
        }
    }
    for (size_t b = 0; b < s->n_bonds; b++) {
        const uk_edem_bond_t *bd = &s->bonds[b];
        if (bd->broken) continue;
        double d[3], dphi[3];
        for (int k = 0; k < 3; k++) {
            d[k] = s->x[3 * bd->b + k] - s->x[3 * bd->a + k];
            dphi[k] = s->phi[3 * bd->b + k] - s->phi[3 * bd->a + k];
        }
        const double dist = sqrt(uk_vec_dot(d, d));
        const double dn = dist - bd->d0;
        double n[3] = {d[0] / dist, d[1] / dist, d[2] / dist};
        const double pn = uk_vec_dot(dphi, n);
        const double pb2 = uk_vec_dot(dphi, dphi) - pn * pn;
        e->spring += 0.5 * bd->kn * dn * dn + 0.5 * bd->kb * pb2 + 0.5 * bd->kt * pn * pn;
        if (bd->ks > 0) e->spring += 0.5 * uk_vec_dot(bd->fs, bd->fs) / bd->ks;
    }
    for (size_t q = 0; q < s->n_pairs; q++) {
        const uk_edem_pair_t *p = &s->pairs[q];
        if (!p->touching) continue;
        double d[3];
        for (int k = 0; k < 3; k++) d[k] = s->x[3 * p->b + k] - s->x[3 * p->a + k];
        const double ov = s->r[p->a] + s->r[p->b] - sqrt(uk_vec_dot(d, d));
        if (ov > 0) e->contact += 0.5 * s->kn_c * ov * ov;
        if (s->ks_c > 0) e->contact += 0.5 * uk_vec_dot(p->fs, p->fs) / s->ks_c;
    }
    for (size_t i = 0; i < s->n; i++)
        for (int k = 0; k < s->n_walls; k++) {
            const uk_edem_wall *wl = &s->walls[k];
            const double *x = s->x + 3 * i;
            double gap;
            if (wl->type == UK_EDEM_WALL_PLANE) {
                double dx[3] = {x[0] - wl->point[0], x[1] - wl->point[1], x[2] - wl->point[2]};
                gap = uk_vec_dot(dx, wl->normal);
            } else {
                gap = wl->radius - sqrt(x[0] * x[0] + x[1] * x[1]);
            }
            const double ov = s->r[i] - gap;
            if (ov > 0) e->contact += 0.5 * s->kn_c * ov * ov;
            const double *fs = s->wall_fs + 3 * ((size_t)k + (size_t)s->n_walls * i);
            if (s->ks_c > 0) e->contact += 0.5 * uk_vec_dot(fs, fs) / s->ks_c;
        }
    e->seal = uk_edem_impl_seal_energy(s);
    e->total = e->kinetic + e->rotational + e->spring + e->contact + e->seal + e->gravity + e->buoyancy + e->load;
    e->dissipated = s->dissipated;
    e->external = s->external;
}
