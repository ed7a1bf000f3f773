/* uk_edem — the velocity-Verlet step (kick-drift-kick) and its coupled form
 * with state-dependent caller forces.  No allocation here. */
#include "uk_edem_impl.h"

#include <math.h>
#include <omp.h>

#include "uk_error.h"

/* Half kick by h of particle i: velocities from the forces of the current
 * state, the base excitation body force -m a and the caller forces; fixed
 * components held.  Returns the sum of the new components (for the finite check). */
static inline double kick_one(uk_edem *s, size_t i, double h, const double *ab, const double *fext)
{
    const unsigned fx = s->fix[i];
    const double im = s->inv_m[i], iI = s->inv_I[i], m = s->m[i];
    double *v = s->v + 3 * i, *w = s->w + 3 * i;
    const double *f = s->f + 3 * i, *t = s->t + 3 * i;
    double fd[3];
    for (int d = 0; d < 3; d++) fd[d] = f[d] - m * ab[d];
    if (fext)
        for (int d = 0; d < 3; d++) fd[d] += fext[3 * i + d];
    if (!fx) {
        for (int d = 0; d < 3; d++) {
            v[d] += h * fd[d] * im;
            w[d] += h * t[d] * iI;
        }
    } else {
        for (int d = 0; d < 3; d++) {
            if (fx & (1u << d)) v[d] = 0;
            else v[d] += h * fd[d] * im;
            if (fx & (8u << d)) w[d] = 0;
            else w[d] += h * t[d] * iI;
        }
    }
    return ((v[0] + v[1]) + v[2]) + ((w[0] + w[1]) + w[2]);
}

static int check_finite(const uk_edem *s, double check)
{
    if (!isfinite(check)) {
        return UK_ERROR(UK_ERR_NUMERIC,
                        "edem: non-finite particle velocity at t = %g s; the step may exceed the stability "
                        "limit %g s or a load is not finite", s->time, s->dt.dt_crit);
    }
    return UK_OK;
}

/* Half kick by h of particles lo..hi-1; the sum of their new velocity
 * components (four running sums, particle i into sum i mod 4: short chains). */
static double kick_range(uk_edem *s, size_t lo, size_t hi, double h, const double *ab, const double *fext)
{
    double check[4] = {0, 0, 0, 0};
    for (size_t i = lo; i < hi; i++) check[i & 3] += kick_one(s, i, h, ab, fext);
    return (check[0] + check[1]) + (check[2] + check[3]);
}

/* The opening half kick by dt/2 and the drift by dt of particle block blk;
 * the work of the base excitation and caller forces over the drift into
 * part[blk] (four running sums as in kick_range, then added in order), the
 * largest squared displacement since the last neighbour build into
 * *dd_max; returns the sum of the new velocity components. */
static double kick_drift_range(uk_edem *s, size_t blk, double dt, const double *ab, const double *fext, double *part,
                               double *dd_max)
{
    const size_t B = UK_EDEM_BLOCK, lo = blk * B, hi = lo + B < s->n ? lo + B : s->n;
    double check[4] = {0, 0, 0, 0}, work[4] = {0, 0, 0, 0}, worst = 0;
    for (size_t i = lo; i < hi; i++) {
        check[i & 3] += kick_one(s, i, 0.5 * dt, ab, fext);
        double *x = s->x + 3 * i, *phi = s->phi + 3 * i;
        const double *v = s->v + 3 * i, *w = s->w + 3 * i, *xb = s->x_build + 3 * i;
        double wk[3], e2[3];
        for (int d = 0; d < 3; d++) {
            x[d] += dt * v[d];
            phi[d] += dt * w[d];
            double fe = -s->m[i] * ab[d];
            if (fext) fe += fext[3 * i + d];
            wk[d] = fe * v[d] * dt;
            const double e = x[d] - xb[d];
            e2[d] = e * e;
        }
        work[i & 3] += (wk[0] + wk[1]) + wk[2];
        const double dd = (e2[0] + e2[1]) + e2[2];
        if (dd > worst) worst = dd;
    }
    part[blk] = (work[0] + work[1]) + (work[2] + work[3]);
    if (worst > *dd_max) *dd_max = worst;
    return (check[0] + check[1]) + (check[2] + check[3]);
}

static int parallel_roof(const uk_edem *s) { return s->n >= UK_EDEM_PARALLEL_MIN && omp_get_max_threads() > 1; }

/* The closing half kick by h (in blocks over the threads for a large roof). */
static int kick(uk_edem *s, double h, const double *ab, const double *fext)
{
    const size_t B = UK_EDEM_BLOCK, blocks = (s->n + B - 1) / B;
    double check = 0;
    if (parallel_roof(s)) {
#pragma omp parallel for schedule(static) reduction(+ : check)
        for (size_t blk = 0; blk < blocks; blk++)
            check += kick_range(s, blk * B, (blk + 1) * B < s->n ? (blk + 1) * B : s->n, h, ab, fext);
    } else {
        check = kick_range(s, 0, s->n, h, ab, fext);
    }
    return check_finite(s, check);
}

/* The opening half kick by dt/2 and the drift by dt; the work of the base
 * excitation and caller forces over the drift into s->external (summed per
 * block, then over the blocks in order); the largest squared displacement
 * since the last neighbour build into *worst. */
static int kick_drift(uk_edem *s, double dt, const double *ab, const double *fext, double *worst)
{
    const size_t B = UK_EDEM_BLOCK, blocks = (s->n + B - 1) / B;
    double *part = s->partial;
    double check = 0, dd_max = 0;
    if (parallel_roof(s)) {
#pragma omp parallel for schedule(static) reduction(+ : check) reduction(max : dd_max)
        for (size_t blk = 0; blk < blocks; blk++) {
            double mine = 0;
            check += kick_drift_range(s, blk, dt, ab, fext, part, &mine);
            if (mine > dd_max) dd_max = mine;
        }
    } else {
        for (size_t blk = 0; blk < blocks; blk++) check += kick_drift_range(s, blk, dt, ab, fext, part, &dd_max);
    }
    double work = 0;
    for (size_t blk = 0; blk < blocks; blk++) work += part[blk];
    s->external += work;
    *worst = dd_max;
    return check_finite(s, check);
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
    double worst = 0;
    UK_CALL(kick_drift(s, dt, ab, external_forces, &worst));
    if (s->need_rebuild || worst > 0.25 * s->skin * s->skin) UK_CALL(uk_edem_impl_neighbours(s));
    UK_CALL(uk_edem_impl_forces(s, dt));
    s->time += dt;
    if (fn) UK_CALL(fn(ctx, s, ab, external_forces));
    UK_CALL(kick(s, 0.5 * dt, ab, external_forces));
    return UK_OK;
}
