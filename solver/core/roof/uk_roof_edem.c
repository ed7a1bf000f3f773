/* uk_roof_edem — the EDEM particle roof behind the roof model's ops table
 * (uk_roof_model.h), and its static balance at the coupled start (the rim
 * seal detached while the roof settles, then attached to the settled roof). */
#include "uk_roof_edem.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "uk_error.h"

typedef struct {
    uk_edem *sys;
    const uk_roof_model *self; /* for the force callback */
    uk_roof_force_fn fn;       /* the caller's force callback during a step */
    void *fn_ctx;
} edem_roof;

static size_t op_count(const void *impl) { return uk_edem_count(((const edem_roof *)impl)->sys); }
static double op_time(const void *impl) { return uk_edem_time(((const edem_roof *)impl)->sys); }
static const double *op_masses(const void *impl) { return uk_edem_masses(((const edem_roof *)impl)->sys); }
static const double *op_positions(const void *impl) { return uk_edem_positions(((const edem_roof *)impl)->sys); }
static const double *op_velocities(const void *impl) { return uk_edem_velocities(((const edem_roof *)impl)->sys); }
static const double *op_rotations(const void *impl) { return uk_edem_rotations(((const edem_roof *)impl)->sys); }
static const double *op_forces(const void *impl) { return uk_edem_forces(((const edem_roof *)impl)->sys); }
static size_t op_bond_count(const void *impl) { return uk_edem_bond_count(((const edem_roof *)impl)->sys); }
static size_t op_broken_count(const void *impl) { return uk_edem_broken_count(((const edem_roof *)impl)->sys); }
static double op_critical_dt(const void *impl) { return uk_edem_critical_dt(((const edem_roof *)impl)->sys); }

/* The EDEM's callback, handing the caller the roof model instead of the EDEM. */
static int edem_force_cb(void *ctx, const uk_edem *sys, const double ab[3], double *fext)
{
    const edem_roof *r = ctx;
    return r->fn(r->fn_ctx, r->self, ab, fext);
}

static int op_step(void *impl, double dt, const double a[3], double *fext, uk_roof_force_fn fn, void *ctx,
                   const uk_roof_model *self, int refresh)
{
    edem_roof *r = impl;
    if (!fn) return uk_edem_step(r->sys, dt, a, fext);
    r->fn = fn;
    r->fn_ctx = ctx;
    r->self = self;
    return uk_edem_step_coupled(r->sys, dt, a, fext, edem_force_cb, r, refresh);
}

static int op_set_velocity(void *impl, size_t i, const double v[3])
{
    return uk_edem_set_velocity(((edem_roof *)impl)->sys, i, v, NULL);
}

static void op_bond_forces(const void *impl, double *out) { uk_edem_bond_normal_forces(((const edem_roof *)impl)->sys, out); }

static int op_refresh(void *impl) { return uk_edem_refresh_forces(((edem_roof *)impl)->sys); }

static void op_bonds(const void *impl, int32_t *pairs, double *rest_length)
{
    uk_edem_bond_table(((const edem_roof *)impl)->sys, pairs, rest_length);
}

static void op_energy(const void *impl, double out[3])
{
    uk_edem_energy e;
    uk_edem_energy_get(((const edem_roof *)impl)->sys, &e);
    out[0] = e.kinetic + e.rotational;
    out[1] = e.spring + e.contact + e.seal + e.gravity + e.buoyancy + e.load;
    out[2] = e.total;
}

/* Pre-compress the vertical pore springs of every particle column by the
 * weight of the particles above it (the bottom particle carries the
 * column on its buoyancy): the static state of a roof whose columns all
 * float on their own share.  Exact for the layered plate. */
int uk_roof_edem_precompress(uk_edem *e, const uk_roof *roof, double gravity)
{
    const size_t np = uk_edem_count(e), nbond = uk_edem_bond_count(e);
    const double *x = uk_edem_positions(e), *m = uk_edem_masses(e);
    long *below = malloc(np * sizeof *below), *above = malloc(np * sizeof *above);
    double *kn_below = malloc(np * sizeof *kn_below), *d0_below = malloc(np * sizeof *d0_below);
    double *cum = calloc(np ? np : 1, sizeof *cum), *z = malloc((np ? np : 1) * sizeof *z);
    int status = UK_OK;
    UK_CHECK_GOTO(below && above && kn_below && d0_below && cum && z, UK_ERR_NOMEM, "roof: out of memory");
    for (size_t i = 0; i < np; i++) {
        below[i] = above[i] = -1;
        z[i] = x[3 * i + 2];
    }
    for (size_t k = 0; k < nbond; k++) {
        size_t a, b;
        int broken;
        double kn;
        UK_CALL_GOTO(uk_edem_bond(e, k, &a, &b, NULL, &broken));
        UK_CALL_GOTO(uk_edem_bond_springs(e, k, &kn, NULL, NULL, NULL));
        const double dx = x[3 * b] - x[3 * a], dy = x[3 * b + 1] - x[3 * a + 1], dz = x[3 * b + 2] - x[3 * a + 2];
        const double d = sqrt(dx * dx + dy * dy + dz * dz);
        if (broken || fabs(dz) < 0.9 * d) continue;
        const size_t lo = dz > 0 ? a : b, hi = dz > 0 ? b : a;
        below[hi] = (long)lo;
        above[lo] = (long)hi;
        kn_below[hi] = kn;
        d0_below[hi] = d;
    }
    int top = 0;
    for (size_t i = 0; i < np; i++) top = roof->layer[i] > top ? roof->layer[i] : top;
    for (int l = top; l >= 0; l--) /* loads top-down */
        for (size_t i = 0; i < np; i++)
            if (roof->layer[i] == l) cum[i] = m[i] * gravity + (above[i] >= 0 ? cum[above[i]] : 0.0);
    for (int l = 1; l <= top; l++) /* positions bottom-up */
        for (size_t i = 0; i < np; i++)
            if (roof->layer[i] == l && below[i] >= 0 && kn_below[i] > 0.0) {
                z[i] = z[below[i]] + d0_below[i] - cum[i] / kn_below[i];
                const double xi[3] = {x[3 * i], x[3 * i + 1], z[i]};
                UK_CALL_GOTO(uk_edem_set_position(e, i, xi));
            }
cleanup:
    free(below);
    free(above);
    free(kn_below);
    free(d0_below);
    free(cum);
    free(z);
    return status;
}

/* Bottom particles out of column balance (single-deck pontoon heavier than
 * the deck): settle on the buoyancy with mass damping, no liquid motion. */
static int settle(uk_edem *e, const uk_roof *roof, double gravity, double liquid_density, double dt, double t_max,
                  uk_roof_equilibrium *report)
{
    UK_CALL(uk_edem_refresh_forces(e));
    const size_t np = uk_edem_count(e);
    const double *f = uk_edem_forces(e), *m = uk_edem_masses(e);
    double res = 0.0, wmax = 0.0;
    for (size_t i = 0; i < np; i++) {
        res = fmax(res, sqrt(f[3 * i] * f[3 * i] + f[3 * i + 1] * f[3 * i + 1] + f[3 * i + 2] * f[3 * i + 2]));
        wmax = fmax(wmax, m[i] * gravity);
    }
    report->max_residual = res;
    if (res <= 1e-6 * wmax) return UK_OK;
    /* heave frequency on the buoyancy: omega^2 = rho g A / m_column */
    const double omega = sqrt(liquid_density * gravity * roof->footprint_area / roof->mass);
    double tt = 0.0;
    const double cfast = 0.05 / dt < 4.0 * omega ? 0.05 / dt : 4.0 * omega;
    int phase = 0;
    while (tt < t_max) {
        /* a strong damping first (column compression, bending), then one
         * near critical for the heave and tilt on the buoyancy */
        uk_edem_set_mass_damping(e, phase == 0 ? cfast : 1.2 * omega);
        for (int k = 0; k < 200; k++) UK_CALL(uk_edem_step(e, dt, NULL, NULL));
        tt += 200 * dt;
        if (phase == 0 && tt > 3.0 / cfast) phase = 1;
        const double *v = uk_edem_velocities(e);
        double vmax = 0.0;
        for (size_t i = 0; i < 3 * np; i++) vmax = fmax(vmax, fabs(v[i]));
        f = uk_edem_forces(e);
        res = 0.0;
        for (size_t i = 0; i < np; i++)
            res = fmax(res, sqrt(f[3 * i] * f[3 * i] + f[3 * i + 1] * f[3 * i + 1] + f[3 * i + 2] * f[3 * i + 2]));
        if (phase == 1 && vmax < 1e-11 && res < 1e-9 * wmax) break;
    }
    uk_edem_set_mass_damping(e, 0.0);
    /* start at rest in the settled shape */
    for (size_t i = 0; i < np; i++) {
        static const double z[3] = {0, 0, 0};
        UK_CALL(uk_edem_set_velocity(e, i, z, z));
    }
    report->settle_s = tt;
    return UK_OK;
}


static int op_equilibrate(void *impl, const uk_roof *roof, double gravity, double liquid_density, double dt,
                          double t_max, int do_settle, uk_roof_equilibrium *report)
{
    uk_edem *e = ((edem_roof *)impl)->sys;
    memset(report, 0, sizeof *report);
    /* the roof finds its balance on its own; the rim seal is fitted to it */
    uk_edem_seal_detach(e);
    UK_CALL(uk_roof_edem_precompress(e, roof, gravity));
    if (do_settle) UK_CALL(settle(e, roof, gravity, liquid_density, dt, t_max, report));
    uk_edem_seal_attach(e);
    return UK_OK;
}

static void op_contacts(const void *impl, uk_roof_contacts *out)
{
    const uk_edem *e = ((const edem_roof *)impl)->sys;
    uk_edem_contacts c;
    uk_edem_seal_report sr;
    uk_edem_contacts_get(e, &c);
    uk_edem_seal_info(e, &sr);
    *out = (uk_roof_contacts){
        .seal = sr.particles > 0,
        .seal_net = c.seal_net,
        .seal_max = c.seal_max,
        .wall_touching = c.wall_touching,
        .wall_max = c.wall_max,
        .seal_net_peak = c.seal_net_peak,
        .seal_net_peak_t = c.seal_net_peak_t,
        .seal_max_peak = c.seal_max_peak,
        .seal_max_peak_t = c.seal_max_peak_t,
        .wall_events = c.wall_events,
        .wall_peak = c.wall_peak,
        .wall_peak_t = c.wall_peak_t,
        .wall_touching_peak = c.wall_touching_peak,
    };
}

static int op_contacts_reset(void *impl) { return uk_edem_contacts_reset(((edem_roof *)impl)->sys); }

static void op_accelerations(const void *impl, const double *f, int state, double *a)
{
    const uk_edem *e = ((const edem_roof *)impl)->sys;
    const size_t n = uk_edem_count(e);
    const double *m = uk_edem_masses(e), *fs = uk_edem_forces(e);
    for (size_t p = 0; p < n; p++)
        for (int d = 0; d < 3; d++) a[3 * p + d] = ((state ? fs[3 * p + d] : 0.0) + (f ? f[3 * p + d] : 0.0)) / m[p];
}

static void op_destroy(void *impl)
{
    edem_roof *r = impl;
    uk_edem_destroy(&r->sys);
    free(r);
}

static int op_checkpoint(void *impl, uk_ckpt *c) { return uk_edem_checkpoint(((edem_roof *)impl)->sys, c); }

static const uk_roof_ops edem_ops = {
    .checkpoint = op_checkpoint,
    .name = "EDEM",
    .count = op_count,
    .time = op_time,
    .masses = op_masses,
    .positions = op_positions,
    .velocities = op_velocities,
    .rotations = op_rotations,
    .forces = op_forces,
    .step = op_step,
    .set_velocity = op_set_velocity,
    .refresh = op_refresh,
    .equilibrate = op_equilibrate,
    .bond_count = op_bond_count,
    .broken_count = op_broken_count,
    .bond_forces = op_bond_forces,
    .bonds = op_bonds,
    .energy = op_energy,
    .critical_dt = op_critical_dt,
    .contacts = op_contacts,
    .contacts_reset = op_contacts_reset,
    .accelerations = op_accelerations,
    .destroy = op_destroy,
};

int uk_roof_edem_create(uk_edem *sys, uk_roof_model **out)
{
    *out = NULL;
    uk_roof_model *m = calloc(1, sizeof *m);
    edem_roof *r = calloc(1, sizeof *r);
    if (!m || !r) {
        free(m);
        free(r);
        uk_edem_destroy(&sys);
        return UK_ERROR(UK_ERR_NOMEM, "out of memory");
    }
    r->sys = sys;
    m->ops = &edem_ops;
    m->impl = r;
    *out = m;
    return UK_OK;
}

uk_edem *uk_roof_edem_system(const uk_roof_model *roof)
{
    return roof && roof->ops == &edem_ops ? ((edem_roof *)roof->impl)->sys : NULL;
}

void uk_roof_model_destroy(uk_roof_model **roof)
{
    if (!roof || !*roof) return;
    (*roof)->ops->destroy((*roof)->impl);
    free(*roof);
    *roof = NULL;
}
