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
#include "uk_results_edem.h"
#include "uk_run.h"

/* The series in uk_results_series order. */
enum { R_ENERGY, R_ACC, R_POS, R_VEL, R_ROT, R_FORCE, R_BOND, R_COUNT };

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

/* Normal force of every pore spring along the bond (tension > 0), N. */
static void bond_normal_forces(const uk_edem *sys, double *out)
{
    const double *x = uk_edem_positions(sys);
    size_t nb = uk_edem_bond_count(sys);
    for (size_t i = 0; i < nb; i++) {
        size_t a, b;
        double f[3];
        int broken;
        if (uk_edem_bond(sys, i, &a, &b, f, &broken) != UK_OK || broken) {
            out[i] = 0.0;
            continue;
        }
        double d[3] = {x[3 * b] - x[3 * a], x[3 * b + 1] - x[3 * a + 1], x[3 * b + 2] - x[3 * a + 2]};
        double len = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
        /* f is the force on a: pulled towards b in tension */
        out[i] = len > 0 ? (f[0] * d[0] + f[1] * d[1] + f[2] * d[2]) / len : 0.0;
    }
}

static int record(uk_h5io_results *res, const uk_edem *sys, const uk_excite *ex, double t, double *bond_f,
                  uk_run_summary *sum)
{
    uk_edem_energy e;
    uk_edem_energy_get(sys, &e);
    double energy[3] = {e.kinetic + e.rotational, e.spring + e.contact + e.gravity + e.buoyancy + e.load, e.total};
    double acc[3];
    uk_excite_eval(ex, t, acc);
    bond_normal_forces(sys, bond_f);
    const double *data[R_COUNT] = {energy, acc, uk_edem_positions(sys), uk_edem_velocities(sys),
                                   uk_edem_rotations(sys), uk_edem_forces(sys), bond_f};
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
    uk_h5io_bonds *bonds = NULL;
    double t0 = now_s();
    uk_edem_params params;

    UK_CALL_GOTO(uk_excite_create(scene, &ex));
    UK_CALL_GOTO(uk_edem_params_from_scene(scene, &params));
    UK_CALL_GOTO(uk_edem_create(roof, &params, &sys));
    const size_t P = uk_edem_count(sys), B = uk_edem_bond_count(sys);
    bond_f = calloc(B ? B : 1, sizeof *bond_f);
    UK_CHECK_GOTO(bond_f, UK_ERR_NOMEM, "out of memory");
    sum->setup_s = now_s() - t0;

    uk_h5io_series series[UK_RESULTS_ID_COUNT];
    size_t n_series = 0;
    UK_CALL_GOTO(uk_results_series(UK_RESULTS_RUN_ROOF, 0, P, B, series, &n_series));
    UK_CALL_GOTO(uk_results_bonds_create(sys, roof, &bonds));
    const uk_h5io_results_info info = {mesh, roof, scene->text, scene->file, case_path, bonds};
    UK_CALL_GOTO(uk_h5io_results_create(results_path, &info, series, n_series, &res));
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
    uk_results_bonds_destroy(&bonds);
    sum->wall_s = now_s() - t0;
    return status;
}
