/* uk_edem — forces at the current state (body forces, loads, buoyancy, mass
 * damping, pore springs, element springs, walls), the bond forces read back
 * from them, and the energy bookkeeping.  No allocation here. */
#include "uk_edem_impl.h"

#include <math.h>
#include <omp.h>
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

/* The pore-spring loop is compiled twice, for x86-64-v3 (AVX2) and the
 * baseline, and picked at run time; floating-point contraction is off so
 * that both give the same result bit for bit (the vector lanes do the same
 * IEEE operations as the scalar code). */
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__)
#define UK_EDEM_VECTOR_LOOP __attribute__((target_clones("arch=x86-64-v3", "default")))
#else
#define UK_EDEM_VECTOR_LOOP
#endif

/* Pore springs lo..hi-1 at the current state: their shear springs updated,
 * their forces on b into bond_f and torques on b into bond_t, the
 * dashpot power (W) of each into power[k - lo] (0 when broken).  A spring
 * that breaks now is marked broken with zero force, torques and power;
 * returns how many broke.  The spring constants are read from bond_rows
 * (one per bond) or, when typed, from the bond's row of bond_types: the
 * same numbers, so the same result. */
static inline __attribute__((always_inline)) int bonds_kernel(uk_edem *s, size_t lo, size_t hi, double dt,
                                                              double *restrict power, const int typed)
{
    const size_t nb = s->n_bonds;
    const int32_t *restrict ia = s->bond_ia, *restrict ib = s->bond_ib;
    int32_t *restrict broken = s->bond_broken;
    const double *restrict x = s->x, *restrict v = s->v, *restrict w = s->w, *restrict phi = s->phi;
    const double *restrict alpha = s->bond_c + UK_BOND_ALPHA * nb, *restrict d0 = s->bond_c + UK_BOND_D0 * nb;
    const int32_t *restrict type = s->bond_type;
    const double *restrict types = s->bond_types, *restrict rows = s->bond_rows;
    double *restrict fsx = s->bond_fs, *restrict fsy = fsx + nb, *restrict fsz = fsy + nb;
    double *restrict Fx = s->bond_f, *restrict Fy = Fx + nb, *restrict Fz = Fy + nb;
    double *restrict Tbx = s->bond_t, *restrict Tby = Tbx + nb, *restrict Tbz = Tby + nb;
    const double bs = s->break_strain, bf = s->break_force, bf2 = bf * bf;
    int n_broke = 0;
#pragma omp simd reduction(+ : n_broke)
    for (size_t k = lo; k < hi; k++) {
        const size_t i = (size_t)ia[k], j = (size_t)ib[k];
        /* constant c of this bond */
        const size_t tc = typed ? UK_BOND_TYPE_COLS * (size_t)type[k] : 0;
#define BOND_CONST(c) (typed ? types[tc + (c)] : rows[(c) * nb + k])
        const double kn = BOND_CONST(UK_BOND_KN), ks = BOND_CONST(UK_BOND_KS), kb = BOND_CONST(UK_BOND_KB);
        const double kbt = BOND_CONST(UK_BOND_KBT), cn = BOND_CONST(UK_BOND_CN), cs = BOND_CONST(UK_BOND_CS);
        const double cb = BOND_CONST(UK_BOND_CB), ct = BOND_CONST(UK_BOND_CT), cbt = BOND_CONST(UK_BOND_CBT);
#undef BOND_CONST
        const double dx = x[3 * j] - x[3 * i], dy = x[3 * j + 1] - x[3 * i + 1], dz = x[3 * j + 2] - x[3 * i + 2];
        const double dist = sqrt(dx * dx + dy * dy + dz * dz), inv = 1.0 / dist;
        const double nx = dx * inv, ny = dy * inv, nz = dz * inv;
        /* arms from the centres to the contact point: ai n from i, -aj n from j */
        const double ai = dist * alpha[k], aj = dist - ai;
        /* relative contact-point velocity vj + wj x (-aj n) - vi - wi x (ai n) = dv - W x n */
        const double Wx = ai * w[3 * i] + aj * w[3 * j], Wy = ai * w[3 * i + 1] + aj * w[3 * j + 1],
                     Wz = ai * w[3 * i + 2] + aj * w[3 * j + 2];
        const double vrx = (v[3 * j] - v[3 * i]) - (Wy * nz - Wz * ny);
        const double vry = (v[3 * j + 1] - v[3 * i + 1]) - (Wz * nx - Wx * nz);
        const double vrz = (v[3 * j + 2] - v[3 * i + 2]) - (Wx * ny - Wy * nx);
        const double vn = vrx * nx + vry * ny + vrz * nz;
        const double vtx = vrx - vn * nx, vty = vry - vn * ny, vtz = vrz - vn * nz;
        /* shear spring: turned into the current tangent plane keeping its
         * magnitude (uk_edem_impl_shear_rotate without branches), then the increment */
        double sx = fsx[k], sy = fsy[k], sz = fsz[k];
        const double sn = sx * nx + sy * ny + sz * nz, s2 = sx * sx + sy * sy + sz * sz;
        sx -= sn * nx;
        sy -= sn * ny;
        sz -= sn * nz;
        const double g2 = s2 - sn * sn;
        const int turn = (sn != 0.0) & (g2 > 0) & (sn * sn > 1e-14 * s2);
        const double sc = sqrt((turn ? s2 : 1.0) / (turn ? g2 : 1.0));
        sx *= sc;
        sy *= sc;
        sz *= sc;
        const double kdt = ks * dt;
        sx -= kdt * vtx;
        sy -= kdt * vty;
        sz -= kdt * vtz;
        const double dn = dist - d0[k];
        /* breakage */
        const double px = -kn * dn * nx + sx, py = -kn * dn * ny + sy, pz = -kn * dn * nz + sz;
        const int was = broken[k];
        const int brk = (was == 0) & (((bs > 0) & (dn > bs * d0[k])) | ((bf > 0) & (px * px + py * py + pz * pz > bf2)));
        const int on = (was == 0) & (brk == 0);
        /* normal spring and dashpot, shear spring and dashpot */
        const double fnn = -kn * dn - cn * vn;
        const double fx = fnn * nx + (sx - cs * vtx), fy = fnn * ny + (sy - cs * vty), fz = fnn * nz + (sz - cs * vtz);
        /* bending and twisting springs on the relative rotation */
        const double qx = phi[3 * j] - phi[3 * i], qy = phi[3 * j + 1] - phi[3 * i + 1], qz = phi[3 * j + 2] - phi[3 * i + 2];
        const double ux = w[3 * j] - w[3 * i], uy = w[3 * j + 1] - w[3 * i + 1], uz = w[3 * j + 2] - w[3 * i + 2];
        const double pn = qx * nx + qy * ny + qz * nz, wn = ux * nx + uy * ny + uz * nz;
        const double mn = kbt * pn + cbt * wn;
        const double Mx = -kb * qx - cb * ux + mn * nx, My = -kb * qy - cb * uy + mn * ny,
                     Mz = -kb * qz - cb * uz + mn * nz;
        const double pw = cn * vn * vn + cs * (vtx * vtx + vty * vty + vtz * vtz) +
                          (cb * ((ux * ux + uy * uy + uz * uz) - wn * wn) + ct * wn * wn);
        /* torque on j: (-aj n) x F + M (on i: -((ai n) x F + M), particles_range) */
        const double Cx = ny * fz - nz * fy, Cy = nz * fx - nx * fz, Cz = nx * fy - ny * fx;
        fsx[k] = sx; /* (a broken spring's is never read again) */
        fsy[k] = sy;
        fsz[k] = sz;
        broken[k] = was | brk;
        n_broke += brk;
        Fx[k] = on ? fx : 0.0;
        Fy[k] = on ? fy : 0.0;
        Fz[k] = on ? fz : 0.0;
        Tbx[k] = on ? Mx - aj * Cx : 0.0;
        Tby[k] = on ? My - aj * Cy : 0.0;
        Tbz[k] = on ? Mz - aj * Cz : 0.0;
        power[k - lo] = on ? pw : 0.0;
    }
    return n_broke;
}

UK_EDEM_VECTOR_LOOP
static int bonds_block_rows(uk_edem *s, size_t lo, size_t hi, double dt, double *restrict power)
{
    return bonds_kernel(s, lo, hi, dt, power, 0);
}

UK_EDEM_VECTOR_LOOP
static int bonds_block_typed(uk_edem *s, size_t lo, size_t hi, double dt, double *restrict power)
{
    return bonds_kernel(s, lo, hi, dt, power, 1);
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

/* Tallies of the wall contacts of a range of particles. */
typedef struct {
    size_t contacts, particles, events;
    double max2;
} wall_tally;

/* Bond block blk: its springs (bonds_block), their summed power into part_b[blk]. */
static size_t bonds_range(uk_edem *s, size_t blk, double dt, double *part_b)
{
    const size_t B = UK_EDEM_BLOCK, lo = blk * B, hi = lo + B < s->n_bonds ? lo + B : s->n_bonds;
    double pw[UK_EDEM_BLOCK], power = 0;
    const size_t broke = (size_t)(s->bond_rows ? bonds_block_rows(s, lo, hi, dt, pw) : bonds_block_typed(s, lo, hi, dt, pw));
    for (size_t k = 0; k < hi - lo; k++) power += pw[k];
    part_b[blk] = power;
    return broke;
}

/* Particle block blk: body forces, loads, buoyancy, mass damping, the
 * particle's bonds (in its adjacency order) and walls into f and t; power
 * and slip into part_p[2 blk], part_p[2 blk + 1]. */
static void particles_range(uk_edem *s, size_t blk, double dt, double *part_p, wall_tally *wt)
{
    const size_t n = s->n, nb = s->n_bonds, B = UK_EDEM_BLOCK, lo = blk * B, hi = lo + B < n ? lo + B : n;
    const double g_eff = s->gravity + s->accel_z, buoy = s->rho_liquid * g_eff;
    const double *restrict bf = s->bond_f, *restrict bt = s->bond_t, *restrict x = s->x;
    const int32_t *restrict ib = s->bond_ib;
    double power = 0, slip = 0;
    for (size_t i = lo; i < hi; i++) {
        double f[3], t[3] = {0, 0, 0};
        const double *v = s->v + 3 * i, *w = s->w + 3 * i;
        for (int d = 0; d < 3; d++) f[d] = s->f_load[3 * i + d];
        f[2] -= s->m[i] * s->gravity;
        if (s->area_bottom[i] > 0 && s->rho_liquid > 0) {
            const double depth = s->level - (s->x[3 * i + 2] - s->r[i]);
            if (depth > 0 || s->linear_buoyancy) f[2] += buoy * s->area_bottom[i] * depth;
        }
        if (s->mass_damping > 0) {
            const double cm = s->mass_damping * s->m[i], ci = s->mass_damping * s->I[i];
            for (int d = 0; d < 3; d++) {
                f[d] -= cm * v[d];
                t[d] -= ci * w[d];
            }
            power += cm * uk_vec_dot(v, v) + ci * uk_vec_dot(w, w);
        }
        /* the bonds: f and t on b; -f and -(t + (x_b - x_a) x f) on a (the
         * moment balance: with ai + aj = |x_b - x_a| this is -((ai n) x f + M)) */
        for (size_t q = s->adj_start[i]; q < s->adj_start[i + 1]; q++) {
            const size_t ref = s->adj_ref[q], bond = ref >> 1;
            const double F[3] = {bf[bond], bf[nb + bond], bf[2 * nb + bond]};
            const double T[3] = {bt[bond], bt[nb + bond], bt[2 * nb + bond]};
            if (ref & 1) {
                const double *xb = x + 3 * (size_t)ib[bond], *xa = x + 3 * i;
                const double d[3] = {xb[0] - xa[0], xb[1] - xa[1], xb[2] - xa[2]};
                double c[3];
                uk_vec_cross(d, F, c);
                for (int k = 0; k < 3; k++) {
                    f[k] -= F[k];
                    t[k] -= T[k] + c[k];
                }
            } else {
                for (int k = 0; k < 3; k++) {
                    f[k] += F[k];
                    t[k] += T[k];
                }
            }
        }
        if (s->wall_near[i]) {
            int on_wall = 0;
            for (int wk = 0; wk < s->n_walls; wk++) {
                double f2 = 0;
                if (wall_force(s, i, wk, dt, f, t, &power, &slip, &f2, &wt->events)) {
                    on_wall = 1;
                    wt->contacts++;
                    if (f2 > wt->max2) wt->max2 = f2;
                }
            }
            wt->particles += (size_t)on_wall;
        }
        for (int d = 0; d < 3; d++) {
            s->f[3 * i + d] = f[d];
            s->t[3 * i + d] = t[d];
        }
    }
    part_p[2 * blk] = power;
    part_p[2 * blk + 1] = slip;
}

/* Every bond is evaluated once (in blocks, over the threads) into its own
 * force and torques (bonds_kernel); every particle then sums its bonds in the
 * order of its adjacency list, its body forces first and its walls after.
 * No two threads write the same memory and no sum depends on the thread
 * count (the power and slip are summed per block, then over the blocks in
 * order), so the result is the same bit for bit whatever the number of
 * threads.  A roof of fewer than UK_EDEM_PARALLEL_MIN particles runs the
 * same blocks on the calling thread. */
int uk_edem_impl_forces(uk_edem *s, double dt)
{
    const size_t n = s->n, nb = s->n_bonds, B = UK_EDEM_BLOCK;
    const size_t blocks_b = (nb + B - 1) / B, blocks_p = (n + B - 1) / B;
    double *part_b = s->partial, *part_p = s->partial + s->n_blocks; /* [blocks_b], [blocks_p][2] */
    size_t n_broke = 0;
    wall_tally wt = {0, 0, 0, 0.0};

    if (n >= UK_EDEM_PARALLEL_MIN && omp_get_max_threads() > 1) {
        size_t contacts = 0, particles = 0, events = 0;
        double max2 = 0.0;
#pragma omp parallel
        {
#pragma omp for schedule(static) reduction(+ : n_broke)
            for (size_t blk = 0; blk < blocks_b; blk++) n_broke += bonds_range(s, blk, dt, part_b);
#pragma omp for schedule(static) reduction(+ : contacts, particles, events) reduction(max : max2)
            for (size_t blk = 0; blk < blocks_p; blk++) {
                wall_tally mine = {0, 0, 0, 0.0};
                particles_range(s, blk, dt, part_p, &mine);
                contacts += mine.contacts;
                particles += mine.particles;
                events += mine.events;
                if (mine.max2 > max2) max2 = mine.max2;
            }
        }
        wt = (wall_tally){contacts, particles, events, max2};
    } else {
        for (size_t blk = 0; blk < blocks_b; blk++) n_broke += bonds_range(s, blk, dt, part_b);
        for (size_t blk = 0; blk < blocks_p; blk++) particles_range(s, blk, dt, part_p, &wt);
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
    const size_t touching = pair_forces(s, dt, &power, &slip) + wt.contacts;
    uk_edem_impl_seal_forces(s, dt, &power, &slip);

    s->n_touching = touching;
    contacts_tally(s, s->time + dt - s->contacts_t0, wt.particles, wt.events, sqrt(wt.max2));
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
        const size_t nb = sys->n_bonds;
        const double f[3] = {sys->bond_f[k], sys->bond_f[nb + k], sys->bond_f[2 * nb + k]};
        double d[3], l = 0.0;
        for (int q = 0; q < 3; q++) {
            d[q] = x[3 * bd->b + q] - x[3 * bd->a + q];
            l += d[q] * d[q];
        }
        l = sqrt(l);
        out[k] = sys->bond_broken[k] || l <= 0.0 ? 0.0 : -(f[0] * d[0] + f[1] * d[1] + f[2] * d[2]) / l;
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
        if (s->bond_broken[b]) continue;
        const double fs[3] = {s->bond_fs[b], s->bond_fs[s->n_bonds + b], s->bond_fs[2 * s->n_bonds + b]};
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
        if (bd->ks > 0) e->spring += 0.5 * uk_vec_dot(fs, fs) / bd->ks;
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
