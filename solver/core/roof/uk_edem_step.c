/* uk_edem — the velocity-Verlet step (kick-drift-kick) and its coupled form
 * with state-dependent caller forces.  No allocation here. */
#include "uk_edem_impl.h"

#include <math.h>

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
    double check = 0;
    if (!fx) {
        for (int d = 0; d < 3; d++) {
            double fd = f[d] - m * ab[d];
            if (fext) fd += fext[3 * i + d];
            v[d] += h * fd * im;
            w[d] += h * t[d] * iI;
            check += v[d] + w[d];
        }
        return check;
    }
    for (int d = 0; d < 3; d++) {
        double fd = f[d] - m * ab[d];
        if (fext) fd += fext[3 * i + d];
        if (fx & (1u << d)) v[d] = 0;
        else v[d] += h * fd * im;
        if (fx & (8u << d)) w[d] = 0;
        else w[d] += h * t[d] * iI;
        check += v[d] + w[d];
    }
    return check;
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

/* The closing half kick by h. */
static int kick(uk_edem *s, double h, const double *ab, const double *fext)
{
    double check = 0;
    const long n = (long)s->n;
#pragma omp parallel for schedule(static) reduction(+ : check) if (n >= UK_EDEM_PARALLEL_MIN)
    for (long i = 0; i < n; i++) check += kick_one(s, (size_t)i, h, ab, fext);
    return check_finite(s, check);
}

/* The opening half kick by h = dt/2 and the drift by dt; the work of the
 * base excitation and caller forces over the drift into s->external (summed
 * per block, then over the blocks in order); the largest squared
 * displacement since the last neighbour build into *worst. */
static int kick_drift(uk_edem *s, double dt, const double *ab, const double *fext, double *worst)
{
    const size_t n = s->n, B = UK_EDEM_BLOCK, blocks = (n + B - 1) / B;
    double *part = s->partial;
    double check = 0, dd_max = 0;
#pragma omp parallel for schedule(static) reduction(+ : check) reduction(max : dd_max) if (n >= UK_EDEM_PARALLEL_MIN)
    for (size_t blk = 0; blk < blocks; blk++) {
        const size_t end = (blk + 1) * B < n ? (blk + 1) * B : n;
        double work = 0;
        for (size_t i = blk * B; i < end; i++) {
            check += kick_one(s, i, 0.5 * dt, ab, fext);
            double dd = 0;
            for (int d = 0; d < 3; d++) {
                const double vd = s->v[3 * i + d];
                s->x[3 * i + d] += dt * vd;
                s->phi[3 * i + d] += dt * s->w[3 * i + d];
                double fe = -s->m[i] * ab[d];
                if (fext) fe += fext[3 * i + d];
                work += fe * vd * dt;
                const double e = s->x[3 * i + d] - s->x_build[3 * i + d];
                dd += e * e;
            }
            if (dd > dd_max) dd_max = dd;
        }
        part[blk] = work;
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
