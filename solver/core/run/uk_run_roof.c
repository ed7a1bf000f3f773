/* The roof-only run: EDEM particles on the hydrostatic liquid stand-in. */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "uk_edem.h"
#include "uk_error.h"
#include "uk_excite.h"
#include "uk_h5io.h"
#include "uk_results.h"
#include "uk_run.h"
#include "uk_setup_roof.h"

enum { R_POS, R_VEL, R_ROT, R_FORCE, R_BOND, R_ENERGY, R_ACC, R_COUNT };

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

static int record(uk_h5io_results *res, const uk_edem *sys, const uk_excite *ex, double t, double *bond_f,
                  uk_run_summary *sum)
{
    uk_edem_energy e;
    uk_edem_energy_get(sys, &e);
    double energy[3] = {e.kinetic + e.rotational, e.spring + e.contact + e.gravity + e.buoyancy + e.load, e.total};
    double acc[3];
    uk_excite_eval(ex, t, acc);
    uk_edem_bond_normal_forces(sys, bond_f);
    const double *data[R_COUNT] = {uk_edem_positions(sys), uk_edem_velocities(sys), uk_edem_rotations(sys),
                                   uk_edem_forces(sys), bond_f, energy, acc};
    UK_CALL(uk_h5io_results_append(res, t, data));
    if (sum->records == 0) sum->energy_first = energy[2];
    sum->energy_last = energy[2];
    sum->records++;
    return UK_OK;
}

int uk_run_hydrostatic(const uk_scene *scene, const uk_mesh *mesh, const uk_roof *roof, const uk_plan *plan,
                       const char *case_path, const char *results_path, uk_run_progress progress, void *ctx,
                       uk_run_summary *sum)
{
    int status = UK_OK;
    uk_excite *ex = NULL;
    uk_edem *sys = NULL;
    uk_h5io_results *res = NULL;
    double *bond_f = NULL;
    double t0 = now_s();
    uk_edem_params params;

    UK_CALL_GOTO(uk_excite_create(scene, &ex));
    UK_CALL_GOTO(uk_setup_roof_params(scene, &params));
    UK_CALL_GOTO(uk_edem_create(roof, &params, &sys));
    const size_t P = uk_edem_count(sys), B = uk_edem_bond_count(sys);
    bond_f = calloc(B ? B : 1, sizeof *bond_f);
    UK_CHECK_GOTO(bond_f, UK_ERR_NOMEM, "out of memory");
    sum->setup_s = now_s() - t0;

    const uk_h5io_series series[R_COUNT] = {
        [R_POS] = {UK_RESULTS_ROOF_POSITIONS, 2, {P, 3}, "m", "particle positions"},
        [R_VEL] = {UK_RESULTS_ROOF_VELOCITIES, 2, {P, 3}, "m/s", "particle velocities"},
        [R_ROT] = {UK_RESULTS_ROOF_ROTATIONS, 2, {P, 3}, "rad", "particle rotation vectors"},
        [R_FORCE] = {UK_RESULTS_ROOF_FORCES, 2, {P, 3}, "N", "total force on each particle"},
        [R_BOND] = {UK_RESULTS_BOND_FORCES, 1, {B}, "N", "pore-spring normal force, tension > 0"},
        [R_ENERGY] = {UK_RESULTS_ENERGY, 1, {3}, "J", "roof kinetic, potential (springs, gravity, buoyancy, loads), total"},
        [R_ACC] = {UK_RESULTS_ACCELERATION, 1, {3}, "m/s^2", "base acceleration"},
    };
    const uk_h5io_results_info info = {mesh, roof, scene->text, scene->file, case_path};
    UK_CALL_GOTO(uk_h5io_results_create(results_path, &info, series, R_COUNT, &res));
    UK_CALL_GOTO(record(res, sys, ex, 0.0, bond_f, sum));

    double loop0 = now_s();
    for (size_t step = 1; step <= plan->n_steps; step++) {
        double t = (step - 1) * plan->dt, a[3];
        uk_excite_eval(ex, t, a);
        UK_CALL_GOTO(uk_edem_step(sys, plan->dt, a, NULL));
        sum->steps = step;
        if (step % plan->output_every == 0 || step == plan->n_steps)
            UK_CALL_GOTO(record(res, sys, ex, step * plan->dt, bond_f, sum));
        if (progress) progress(step * plan->dt, plan->n_steps * plan->dt, step, plan->n_steps, now_s() - loop0, ctx);
    }
    {
        const double *x = uk_edem_positions(sys);
        for (size_t i = 0; i < P; i++) {
            double dz = x[3 * i + 2] - roof->positions[3 * i + 2];
            sum->max_abs_eta = fmax(sum->max_abs_eta, fabs(dz));
            UK_CHECK_GOTO(isfinite(dz), UK_ERR_NUMERIC, "the roof became non-finite (particle %zu)", i);
        }
        sum->broken_bonds = uk_edem_broken_count(sys);
    }
    UK_CALL_GOTO(uk_h5io_results_close(&res));
cleanup:
    uk_h5io_results_close(&res);
    uk_edem_destroy(&sys);
    uk_excite_destroy(&ex);
    free(bond_f);
    sum->wall_s = now_s() - t0;
    return status;
}
