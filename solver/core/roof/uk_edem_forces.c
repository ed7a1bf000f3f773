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
    uk_edem_impl_shear_rotate(fs, n, vt, k * dt);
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

/* Pore spring bi at the current state: its shear spring updated, its force
 * on b into bond_f and its torques on b and a into bond_t; returns the
 * dashpot power (W).  A spring that breaks now gets zero force and torques
 * and *broke = 1. */
static inline double bond_force(uk_edem *s, size_t bi, double dt, int *broke)
{
    uk_edem_bond_t *b = &s->bonds[bi];
    double *F = s->bond_f + 3 * bi, *T = s->bond_t + 6 * bi;
    const size_t i = (size_t)b->a, j = (size_t)b->b;
    const double *xi = s->x + 3 * i, *xj = s->x + 3 * j;
    const double *vi = s->v + 3 * i, *vj = s->v + 3 * j;
    const double *wi = s->w + 3 * i, *wj = s->w + 3 * j;
    const double d[3] = {xj[0] - xi[0], xj[1] - xi[1], xj[2] - xi[2]};
    const double dist = sqrt(uk_vec_dot(d, d)), inv = 1.0 / dist;
    const double nrm[3] = {d[0] * inv, d[1] * inv, d[2] * inv};
    /* arms from the centres to the contact point: ai n from i, -aj n from j */
    const double ai = dist * b->alpha, aj = dist - ai;
    /* relative contact-point velocity vj + wj x (-aj n) - vi - wi x (ai n) = dv - W x n */
    const double W[3] = {ai * wi[0] + aj * wj[0], ai * wi[1] + aj * wj[1], ai * wi[2] + aj * wj[2]};
    double vrel[3];
    vrel[0] = (vj[0] - vi[0]) - (W[1] * nrm[2] - W[2] * nrm[1]);
    vrel[1] = (vj[1] - vi[1]) - (W[2] * nrm[0] - W[0] * nrm[2]);
    vrel[2] = (vj[2] - vi[2]) - (W[0] * nrm[1] - W[1] * nrm[0]);
    const double vn = uk_vec_dot(vrel, nrm);
    const double vt[3] = {vrel[0] - vn * nrm[0], vrel[1] - vn * nrm[1], vrel[2] - vn * nrm[2]};
    uk_edem_impl_shear_rotate(b->fs, nrm, vt, b->ks * dt);
    const double dn = dist - b->d0;
    if (s->break_strain > 0 || s->break_force > 0) {
        double fsp[3];
        for (int k = 0; k < 3; k++) fsp[k] = -b->kn * dn * nrm[k] + b->fs[k];
        if ((s->break_strain > 0 && dn > s->break_strain * b->d0) ||
            (s->break_force > 0 && uk_vec_dot(fsp, fsp) > s->break_force * s->break_force)) {
            b->broken = 1;
            *broke = 1;
            for (int k = 0; k < 3; k++) F[k] = T[k] = T[3 + k] = 0.0;
            return 0.0;
        }
    }
    /* normal spring and dashpot, shear spring and dashpot */
    const double fnn = -b->kn * dn - b->cn * vn;
    for (int k = 0; k < 3; k++) F[k] = fnn * nrm[k] + (b->fs[k] - b->cs * vt[k]);
    double power = b->cn * vn * vn + b->cs * uk_vec_dot(vt, vt);
    /* bending and twisting springs on the relative rotation */
    const double *pi = s->phi + 3 * i, *pj = s->phi + 3 * j;
    const double dphi[3] = {pj[0] - pi[0], pj[1] - pi[1], pj[2] - pi[2]};
    const double dw[3] = {wj[0] - wi[0], wj[1] - wi[1], wj[2] - wi[2]};
    const double pn = uk_vec_dot(dphi, nrm), wn = uk_vec_dot(dw, nrm);
    const double mn = (b->kb - b->kt) * pn + (b->cb - b->ct) * wn;
    double M[3];
    for (int k = 0; k < 3; k++) M[k] = -b->kb * dphi[k] - b->cb * dw[k] + mn * nrm[k];
    power += b->cb * (uk_vec_dot(dw, dw) - wn * wn) + b->ct * wn * wn;
    /* torques: on j (-aj n) x F + M, on i -((ai n) x F + M) */
    const double C[3] = {nrm[1] * F[2] - nrm[2] * F[1], nrm[2] * F[0] - nrm[0] * F[2], nrm[0] * F[1] - nrm[1] * F[0]};
    for (int k = 0; k < 3; k++) {
        T[k] = M[k] - aj * C[k];
        T[3 + k] = -(ai * C[k] + M[k]);
    }
    return power;
}

/* A particle-wall element spring (wall wk, particle i): force and torque
 * added to f, t; dashpot power and slip into *power, *slip; returns 1 while
 * touching, with the force magnitude squared in *f2. */
static inline int wall_force(uk_edem *s, size_t i, int wk, double dt, double *f, double *t, double *power,
                             double *slip, double *f2, size_t *events)
{
    const uk_edem_wall *wl = &s->walls[wk];
    const double *x = s->x + 3 * i;
    double *fs = s->wall_fs + 3 * ((size_t)wk + (size_t)s->n_walls * i);
    uint8_t *touch = s->wall_touch + (size_t)wk + (size_t)s->n_walls * i;
    double gap, nrm[3];
    if (wl->type == UK_EDEM_WALL_PLANE) {
        const double dx[3] = {x[0] - wl->point[0], x[1] - wl->point[1], x[2] - wl->point[2]};
        gap = uk_vec_dot(dx, wl->normal);
        if (s->r[i] - gap <= 0) {
            *touch = 0;
            fs[0] = fs[1] = fs[2] = 0;
            return 0;
        }
        memcpy(nrm, wl->normal, sizeof nrm);
    } else {
        const double rho2 = x[0] * x[0] + x[1] * x[1], reach = wl->radius - s->r[i];
        /* far inside (rho < R - r): no contact, no square root */
        if (reach > 0 && rho2 < reach * reach) {
            *touch = 0;
            fs[0] = fs[1] = fs[2] = 0;
            return 0;
        }
        const double rho = sqrt(rho2);
        gap = wl->radius - rho;
        if (rho > 0) { nrm[0] = -x[0] / rho; nrm[1] = -x[1] / rho; }
        else { nrm[0] = 1; nrm[1] = 0; }
        nrm[2] = 0;
    }
    const double ov = s->r[i] - gap;
    if (ov <= 0) {
        *touch = 0;
        fs[0] = fs[1] = fs[2] = 0;
        return 0;
    }
    if (!*touch) (*events)++;
    *touch = 1;
    double arm[3], wa[3], vc[3], vt[3];
    for (int k = 0; k < 3; k++) arm[k] = -gap * nrm[k];
    uk_vec_cross(s->w + 3 * i, arm, wa);
    for (int k = 0; k < 3; k++) vc[k] = s->v[3 * i + k] + wa[k];
    const double vn = uk_vec_dot(vc, nrm);
    for (int k = 0; k < 3; k++) vt[k] = vc[k] - vn * nrm[k];
    const double cn = 2.0 * s->zeta_c * sqrt(s->m[i] * s->kn_c), cs = 2.0 * s->zeta_c * sqrt(s->m[i] * s->ks_c);
    double fn = s->kn_c * ov - cn * vn;
    if (fn < 0) fn = 0;
    else *power += cn * vn * vn;
    uk_edem_impl_shear_rotate(fs, nrm, vt, s->ks_c * dt);
    double ft[3];
    const double fs2 = uk_vec_dot(fs, fs), lim = s->mu * fn;
    if (fs2 > lim * lim) {
        const double sc = fs2 > 0 ? lim / sqrt(fs2) : 0;
        *slip += 0.5 * fs2 * (1.0 - sc * sc) / s->ks_c;
        for (int k = 0; k < 3; k++) { fs[k] *= sc; ft[k] = fs[k]; }
    } else {
        for (int k = 0; k < 3; k++) ft[k] = fs[k] - cs * vt[k];
        *power += cs * uk_vec_dot(vt, vt);
    }
    double F[3], tq[3];
    for (int k = 0; k < 3; k++) F[k] = fn * nrm[k] + ft[k];
    uk_vec_cross(arm, F, tq);
    for (int k = 0; k < 3; k++) {
        f[k] += F[k];
        t[k] += tq[k];
    }
    *f2 = uk_vec_dot(F, F);
    return 1;
}

/* Element springs between unbonded particles (the candidate list; scattered
 * in list order, after the per-particle sums). */
static size_t pair_forces(uk_edem *s, double dt, double *power, double *slip)
{
    size_t touching = 0;
    const double ksdt = s->ks_c * dt;
    for (size_t q = 0; q < s->n_pairs; q++) {
        uk_edem_pair_t *p = &s->pairs[q];
        const size_t i = (size_t)p->a, j = (size_t)p->b;
        double d[3], nrm[3];
        for (int k = 0; k < 3; k++) d[k] = s->x[3 * j + k] - s->x[3 * i + k];
        const double reach = s->r[i] + s->r[j], dist2 = uk_vec_dot(d, d);
        if (dist2 >= reach * reach) {
            if (p->touching) {
                p->touching = 0;
                p->fs[0] = p->fs[1] = p->fs[2] = 0;
            }
            continue;
        }
        const double dist = sqrt(dist2);
        const double ov = reach - dist;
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
        else *power += cn * vn * vn;
        uk_edem_impl_shear_rotate(p->fs, nrm, vt, ksdt);
        double ft[3];
        const double fs2 = uk_vec_dot(p->fs, p->fs), lim = s->mu * fn;
        if (fs2 > lim * lim) {
            const double sc = fs2 > 0 ? lim / sqrt(fs2) : 0;
            *slip += 0.5 * fs2 * (1.0 - sc * sc) / s->ks_c;
            for (int k = 0; k < 3; k++) { p->fs[k] *= sc; ft[k] = p->fs[k]; }
        } else {
            for (int k = 0; k < 3; k++) ft[k] = p->fs[k] - cs * vt[k];
            *power += cs * uk_vec_dot(vt, vt);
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
    return touching;
}

/* Every bond is evaluated once (in blocks over the threads) into its own
 * force and torques; every particle then sums its bonds in the order of its
 * adjacency list, its body forces and walls first.  No two threads write the
 * same memory and no sum depends on the thread count, so the result is the
 * same bit for bit whatever the number of threads. */
int uk_edem_impl_forces(uk_edem *s, double dt)
{
    const size_t n = s->n, nb = s->n_bonds, B = UK_EDEM_BLOCK;
    const size_t blocks_b = (nb + B - 1) / B, blocks_p = (n + B - 1) / B;
    double *part_b = s->partial, *part_p = s->partial + s->n_blocks; /* [blocks_b], [blocks_p][2] */
    const double g_eff = s->gravity + s->accel_z;
    size_t n_broke = 0, wall_contacts = 0, wall_particles = 0, wall_events = 0;
    double wall_max2 = 0.0;

#pragma omp parallel if (n + nb >= 2 * B)
    {
        /* pore springs */
#pragma omp for schedule(static) reduction(+ : n_broke)
        for (size_t blk = 0; blk < blocks_b; blk++) {
            const size_t end = (blk + 1) * B < nb ? (blk + 1) * B : nb;
            double power = 0;
            for (size_t bi = blk * B; bi < end; bi++) {
                if (s->bonds[bi].broken) continue;
                int broke = 0;
                power += bond_force(s, bi, dt, &broke);
                n_broke += (size_t)broke;
            }
            part_b[blk] = power;
        }

        /* per particle: body forces, loads, buoyancy, mass damping, its bonds, walls */
#pragma omp for schedule(static) reduction(+ : wall_contacts, wall_particles, wall_events) reduction(max : wall_max2)
        for (size_t blk = 0; blk < blocks_p; blk++) {
            const size_t end = (blk + 1) * B < n ? (blk + 1) * B : n;
            double power = 0, slip = 0;
            for (size_t i = blk * B; i < end; i++) {
                double f[3], t[3] = {0, 0, 0};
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
                for (size_t q = s->adj_start[i]; q < s->adj_start[i + 1]; q++) {
                    const size_t ref = s->adj_ref[q];
                    const double *Fb = s->bond_f + 3 * (ref >> 1), *Tb = s->bond_t + 3 * ref;
                    if (ref & 1) {
                        for (int d = 0; d < 3; d++) { f[d] -= Fb[d]; t[d] += Tb[d]; }
                    } else {
                        for (int d = 0; d < 3; d++) { f[d] += Fb[d]; t[d] += Tb[d]; }
                    }
                }
                if (s->wall_near[i]) {
                    int on_wall = 0;
                    for (int wk = 0; wk < s->n_walls; wk++) {
                        double f2 = 0;
                        if (wall_force(s, i, wk, dt, f, t, &power, &slip, &f2, &wall_events)) {
                            on_wall = 1;
                            wall_contacts++;
                            if (f2 > wall_max2) wall_max2 = f2;
                        }
                    }
                    wall_particles += (size_t)on_wall;
                }
                for (int d = 0; d < 3; d++) {
                    s->f[3 * i + d] = f[d];
                    s->t[3 * i + d] = t[d];
                }
            }
            part_p[2 * blk] = power;
            part_p[2 * blk + 1] = slip;
        }
    }
    if (n_broke > 0) {
        s->n_broken += n_broke;
        s->need_rebuild = 1;
    }

    double power = 0, slip = 0;
    for (size_t blk = 0; blk < blocks_b; blk++) power += part_b[blk];
    for (size_t blk = 0; blk < blocks_p; blk++) {
        power += part_p[2 * blk];
        slip += part_p[2 * blk + 1];
    }
    const size_t touching = pair_forces(s, dt, &power, &slip) + wall_contacts;
    uk_edem_impl_seal_forces(s, dt, &power, &slip);

    s->n_touching = touching;
    contacts_tally(s, s->time + dt - s->contacts_t0, wall_particles, wall_events, sqrt(wall_max2));
    s->dissipated += power * dt + slip;
    return UK_OK;
}

/* Which particles can reach a wall before the next neighbour build: those
 * within skin of one now (a particle moves less than skin/2 between builds
 * and every wall's gap changes by at most the distance moved). */
void uk_edem_impl_walls_near(uk_edem *s)
{
    for (size_t i = 0; i < s->n; i++) {
        const double *x = s->x + 3 * i;
        int near = 0;
        for (int wk = 0; wk < s->n_walls; wk++) {
            const uk_edem_wall *wl = &s->walls[wk];
            double gap;
            if (wl->type == UK_EDEM_WALL_PLANE) {
                const double dx[3] = {x[0] - wl->point[0], x[1] - wl->point[1], x[2] - wl->point[2]};
                gap = uk_vec_dot(dx, wl->normal);
            } else {
                gap = wl->radius - sqrt(x[0] * x[0] + x[1] * x[1]);
            }
            if (!(gap - s->r[i] > s->skin)) near = 1;
        }
        s->wall_near[i] = (uint8_t)near;
        if (!near)
            for (int wk = 0; wk < s->n_walls; wk++) {
                double *fs = s->wall_fs + 3 * ((size_t)wk + (size_t)s->n_walls * i);
                s->wall_touch[(size_t)wk + (size_t)s->n_walls * i] = 0;
                fs[0] = fs[1] = fs[2] = 0;
            }
    }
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
        const double *f = sys->bond_f + 3 * k;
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
