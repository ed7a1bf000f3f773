#include "uk_run.h"
#include "uk_clock.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "uk_coupler.h"
#include "uk_error.h"
#include "uk_excite.h"
#include "uk_guard.h"
#include "uk_liquid.h"
#include "uk_applied.h"
#include "uk_record.h"
#include "uk_setup.h"

/* The liquid model the plan asked for (no roof on it). */
static int liquid_create(const uk_mesh *mesh, const uk_plan *plan, uk_liquid **out)
{
    if (plan->surface == UK_SURFACE_NONLINEAR) {
        uk_mel *mel = NULL;
        UK_CALL(uk_mel_create(&plan->liquid_params, mesh, &plan->nonlinear, &mel));
        return uk_liquid_nonlinear(mel, out);
    }
    uk_surface *surf = NULL;
    UK_CALL(uk_surface_create(&plan->liquid_params, mesh, &surf));
    return uk_liquid_linear(surf, out);
}

/* The coupler of the plan's composition, with the plan's roof model; the
 * liquid's RK4 stability limit into *dt_limit (0 when not computed). */
static int coupler_create(const uk_mesh *mesh, const uk_roof *roof, uk_plan *plan,
                          uk_coupler **out, double *dt_limit)
{
    *dt_limit = 0.0;
    if (plan->hydrostatic) return uk_coupler_roof(uk_plan_take_roof(plan), out);
    if (plan->roof) {
        uk_couple *couple = NULL;
        UK_CALL(uk_couple_create(&plan->liquid_params, mesh, roof, uk_plan_take_roof(plan), &plan->couple, &couple));
        return uk_coupler_added_mass(couple, out);
    }
    uk_liquid *liquid = NULL;
    UK_CALL(liquid_create(mesh, plan, &liquid));
    UK_CALL(uk_coupler_liquid(liquid, out));
    return liquid->ops->stable_dt(liquid->impl, dt_limit);
}

static void summary_counters(const uk_coupler *cp, uk_run_summary *sum)
{
    if (!cp) return;
    uk_coupler_counters c;
    uk_coupler_counters_get(cp, &c);
    sum->factorizations = c.factorizations;
    sum->solves = c.solves;
    sum->products = c.products;
    sum->roof_steps = c.roof_steps;
    sum->roof_dt = c.roof_dt;
}

/* The roof alone: its largest vertical displacement from the packed roof at
 * the end, and a state that must still be finite. */
static int roof_alone_summary(const uk_coupler *cp, const uk_roof *roof, uk_run_summary *sum)
{
    const uk_roof_model *m = uk_coupler_roof_model(cp);
    const double *x = uk_roof_model_positions(m);
    for (size_t i = 0; i < uk_roof_model_count(m); i++) {
        double dz = x[3 * i + 2] - roof->positions[3 * i + 2];
        sum->max_abs_eta = fmax(sum->max_abs_eta, fabs(dz));
        UK_CHECK(isfinite(dz), UK_ERR_NUMERIC, "the roof became non-finite (particle %zu)", i);
    }
    return UK_OK;
}

/* The record just written within the run's sanity limits (uk_guard). */
static int guard_record(uk_guard *g, const uk_record *rec, const uk_coupler *cp, const uk_mesh *mesh, size_t step,
                        double t)
{
    const uk_surface_fields *f = uk_record_fields(rec);
    if (f) UK_CALL(uk_guard_liquid(g, f, mesh->n_nodes, step, t));
    if (uk_coupler_roof_model(cp)) UK_CALL(uk_guard_roof(g, uk_coupler_roof_model(cp), step, t));
    return UK_OK;
}

int uk_run_execute(const uk_scene *scene, const uk_mesh *mesh, const uk_roof *roof, uk_plan *plan,
                   const char *case_path, const char *results_path, uk_run_progress progress, void *ctx,
                   const volatile sig_atomic_t *stop, uk_run_summary *sum)
{
    int status = UK_OK;
    uk_excite *ex = NULL;
    uk_coupler *cp = NULL;
    uk_record *rec = NULL;
    memset(sum, 0, sizeof *sum);
    double t0 = uk_clock_seconds();
    UK_CHECK(plan->liquid || plan->hydrostatic, UK_ERR_NOTIMPL, "%s: nothing to run (no liquid and no roof)",
             scene->file);

    UK_CALL_GOTO(uk_excite_create(scene, &ex));
    UK_CALL_GOTO(coupler_create(mesh, roof, plan, &cp, &sum->dt_limit));
    if (sum->dt_limit > 0.0 && plan->dt > sum->dt_limit) {
        if (plan->dt_from_scene)
            status = uk_scene_error(scene, "time.step", "%g s is above the stability limit %.4g s of RK4 on this mesh "
                                    "(its shortest surface wave); use at most that", plan->dt, sum->dt_limit);
        else
            status = uk_scene_error(scene, "time", "the default step %g s (1/100 of the first period) is above the "
                                    "stability limit %.4g s of RK4 on this mesh; give time.step at most that",
                                    plan->dt, sum->dt_limit);
        goto cleanup;
    }
    sum->setup_s = uk_clock_seconds() - t0;
    if (uk_coupler_roof_model(cp)) {
        /* seal and wall tallies from the start state on (not the settling) */
        const uk_roof_model *m = uk_coupler_roof_model(cp);
        UK_CALL_GOTO(m->ops->contacts_reset(m->impl));
    }

    uk_h5io_excitation applied[UK_H5IO_EXCITATION_MAX];
    uk_applied_source sources[UK_H5IO_EXCITATION_MAX];
    const size_t n_applied = uk_applied_excitation(scene, ex, applied, sources);
    const uk_h5io_results_info info = {mesh, roof, scene->text, scene->file, case_path, NULL,
                                       plan->dt, plan->roof ? plan->roof_dt : 0.0, applied, n_applied};
    const uk_record_options record_opt = {plan->surface == UK_SURFACE_LINEAR,
                                          scene->output.precision == UK_PRECISION_FLOAT32};
    UK_CALL_GOTO(uk_record_create(results_path, &info, cp, &record_opt, &rec));
    double volume0 = 0.0, volume_last = 0.0;
    uk_guard guard;
    uk_guard_init(&guard, scene);
    UK_CALL_GOTO(uk_record_write(rec, cp, ex, 0.0, sum, &volume0));
    UK_CALL_GOTO(guard_record(&guard, rec, cp, mesh, 0, 0.0));
    double loop0 = uk_clock_seconds();
    int stopped = 0;
    for (size_t step = 1; step <= plan->n_steps; step++) {
        if (stop && *stop) { /* asked to stop: at a step boundary, every record so far kept */
            stopped = 1;
            break;
        }
        double t = (step - 1) * plan->dt;
        UK_CALL_GOTO(uk_coupler_step(cp, t, plan->dt, ex));
        sum->steps = step;
        if (step % plan->output_every == 0 || step == plan->n_steps) {
            UK_CALL_GOTO(uk_record_write(rec, cp, ex, step * plan->dt, sum, &volume_last));
            UK_CALL_GOTO(guard_record(&guard, rec, cp, mesh, step, step * plan->dt));
        }
        if (progress) progress(step * plan->dt, plan->n_steps * plan->dt, step, plan->n_steps, uk_clock_seconds() - loop0, ctx);
    }
    if (uk_coupler_has_liquid(cp)) {
        sum->volume_drift = (volume_last - volume0) / volume0;
    } else {
        UK_CALL_GOTO(roof_alone_summary(cp, roof, sum));
    }
    if (uk_coupler_roof_model(cp)) {
        const uk_roof_model *m = uk_coupler_roof_model(cp);
        sum->broken_bonds = m->ops->broken_count(m->impl);
        uk_roof_contacts c;
        m->ops->contacts(m->impl, &c);
        sum->roof_seal = c.seal;
        sum->seal_force_max = c.seal_net_peak;
        sum->seal_force_max_t = c.seal_net_peak_t;
        sum->wall_events = c.wall_events;
        sum->wall_force_max = c.wall_peak;
        sum->wall_force_max_t = c.wall_peak_t;
        if (m->ops->validity) m->ops->validity(m->impl, &sum->validity);
    }
    UK_CALL_GOTO(uk_record_close(&rec));
    if (stopped)
        status = UK_ERROR(UK_ERR_STOPPED, "stopped on request at t = %g s (step %zu of %zu)", sum->steps * plan->dt,
                          sum->steps, plan->n_steps);
cleanup:
    summary_counters(cp, sum);
    uk_record_destroy(&rec);
    uk_coupler_destroy(&cp);
    uk_excite_destroy(&ex);
    sum->wall_s = uk_clock_seconds() - t0;
    return status;
}
