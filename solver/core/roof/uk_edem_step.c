/* uk_edem — the velocity-Verlet step (kick-drift-kick) and its coupled form
 * with state-dependent caller forces.  No allocation here. */
#include "uk_edem_impl.h"

#include <math.h>

#include "uk_error.h"

/* Half kick by h: velocities from the forces of the current state, the base
 * excitation body force -m a and the caller forces; fixed components held. */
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
