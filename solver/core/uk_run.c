#include "uk_run.h"

#include <math.h>
#include <string.h>
#include <time.h>

#include "uk_error.h"
#include "uk_excite.h"
#include "uk_h5io.h"
#include "uk_results.h"
#include "uk_mel.h"
#include "uk_surface.h"

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

enum { S_NODES, S_PHI, S_Q, S_ETA, S_P, S_VEL, S_ENERGY, S_VOLUME, S_ACC, S_COUNT };

/* One output record at time t; *volume gets the liquid volume, m^3. */
static int write_record(uk_h5io_results *res, uk_surface *surf, uk_mel *mel, const uk_excite *ex, double t,
                        uk_run_summary *sum, double *volume)
{
    uk_surface_fields f;
    UK_CALL(mel ? uk_mel_fields_at(mel, t, ex, &f) : uk_surface_fields_at(surf, t, ex, &f));
    double acc[3];
    uk_excite_eval(ex, t, acc);
    const double *data[S_COUNT] = {f.nodes, f.phi, f.q, f.eta, f.pressure, f.velocity, f.energy, &f.volume, acc};
    UK_CALL(uk_h5io_results_append(res, t, data));
    size_t ns = mel ? uk_mel_count(mel) : uk_surface_count(surf);
    const double *eta = mel ? uk_mel_elevation(mel) : uk_surface_elevation(surf);
    for (size_t i = 0; i < ns; i++) sum->max_abs_eta = fmax(sum->max_abs_eta, fabs(eta[i]));
    if (sum->records == 0) sum->energy_first = f.energy[2];
    sum->energy_last = f.energy[2];
    sum->records++;
    *volume = f.volume;
    return UK_OK;
}

int uk_run_execute(const uk_scene *scene, const uk_mesh *mesh, const uk_roof *roof, const uk_plan *plan,
                   const char *case_path, const char *results_path, uk_run_progress progress, void *ctx,
                   uk_run_summary *sum)
{
    int status = UK_OK;
    uk_excite *ex = NULL;
    uk_surface *surf = NULL;
    uk_mel *mel = NULL; /* free_surface: nonlinear (uk_mel) instead of surf */
    uk_h5io_results *res = NULL;
    memset(sum, 0, sizeof *sum);
    if (plan->hydrostatic)
        return uk_run_hydrostatic(scene, mesh, roof, plan, case_path, results_path, progress, ctx, sum);
    double t0 = now_s();
    UK_CHECK(plan->liquid && !plan->roof, UK_ERR_NOTIMPL, "only liquid scenes without a roof run yet");

    UK_CALL_GOTO(uk_excite_create(scene, &ex));
    if (plan->surface == UK_SURFACE_NONLINEAR) {
        UK_CALL_GOTO(uk_mel_create(scene, mesh, &mel));
        UK_CALL_GOTO(uk_mel_stable_dt(mel, 0.0, &sum->dt_limit));
    } else {
        UK_CALL_GOTO(uk_surface_create(scene, mesh, &surf));
        UK_CALL_GOTO(uk_surface_stable_dt(surf, &sum->dt_limit));
    }
    if (plan->dt > sum->dt_limit) {
        status = uk_scene_error(scene, "time.step", "%g s is above the stability limit %.4g s of RK4 on this mesh "
                                "(its shortest surface wave); use at most that", plan->dt, sum->dt_limit);
        goto cleanup;
    }
    sum->setup_s = now_s() - t0;

    const size_t N = mesh->n_nodes;
    const uk_h5io_series series[S_COUNT] = {
        [S_NODES] = {UK_RESULTS_NODES, 2, {N, 3}, "m", "boundary node positions"},
        [S_PHI] = {UK_RESULTS_PHI, 1, {N}, "m^2/s", "velocity potential, tank frame"},
        [S_Q] = {UK_RESULTS_Q, 1, {N}, "m/s", "normal derivative of phi, outward"},
        [S_ETA] = {UK_RESULTS_ETA, 1, {N}, "m", "elevation above the still level"},
        [S_P] = {UK_RESULTS_PRESSURE, 1, {N}, "Pa", "gauge pressure"},
        [S_VEL] = {UK_RESULTS_VELOCITY, 2, {N, 3}, "m/s", "liquid velocity, tank frame"},
        [S_ENERGY] = {UK_RESULTS_ENERGY, 1, {3}, "J", "kinetic, potential, total energy"},
        [S_VOLUME] = {UK_RESULTS_VOLUME, 0, {0}, "m^3", "liquid volume"},
        [S_ACC] = {UK_RESULTS_ACCELERATION, 1, {3}, "m/s^2", "base acceleration"},
    };
    const uk_h5io_results_info info = {mesh, roof, scene->text, scene->file, case_path};
    UK_CALL_GOTO(uk_h5io_results_create(results_path, &info, series, S_COUNT, &res));

    double volume0 = 0.0, volume_last = 0.0;
    UK_CALL_GOTO(write_record(res, surf, mel, ex, 0.0, sum, &volume0));
    double loop0 = now_s();
    for (size_t step = 1; step <= plan->n_steps; step++) {
        double t = (step - 1) * plan->dt;
        UK_CALL_GOTO(mel ? uk_mel_step(mel, t, plan->dt, ex) : uk_surface_step(surf, t, plan->dt, ex));
        sum->steps = step;
        if (step % plan->output_every == 0 || step == plan->n_steps)
            UK_CALL_GOTO(write_record(res, surf, mel, ex, step * plan->dt, sum, &volume_last));
        if (progress) progress(step * plan->dt, plan->n_steps * plan->dt, step, plan->n_steps, now_s() - loop0, ctx);
    }
    sum->volume_drift = (volume_last - volume0) / volume0;
    UK_CALL_GOTO(uk_h5io_results_close(&res));
cleanup:
    if (surf || mel) {
        const uk_surface_counters *c = mel ? uk_mel_counters_get(mel) : uk_surface_counters_get(surf);
        sum->factorizations = c->factorizations;
        sum->solves = c->solves;
        sum->products = c->products;
    }
    uk_h5io_results_close(&res);
    uk_surface_destroy(&surf);
    uk_mel_destroy(&mel);
    uk_excite_destroy(&ex);
    sum->wall_s = now_s() - t0;
    return status;
}
