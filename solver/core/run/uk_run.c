#include "uk_run.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "uk_couple.h"
#include "uk_error.h"
#include "uk_excite.h"
#include "uk_h5io.h"
#include "uk_mel.h"
#include "uk_results.h"
#include "uk_results_edem.h"
#include "uk_surface.h"

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

/* The liquid the plan asked for: linear surface, nonlinear (MEL) surface, or
 * the liquid coupled with the roof (uk_couple: linear or nonlinear surface).  One switch per operation keeps
 * the loop below the same for all three. */
typedef enum { MODEL_LINEAR, MODEL_NONLINEAR, MODEL_COUPLED } model_kind;

typedef struct {
    model_kind kind;
    uk_surface *surf;
    uk_mel *mel;
    uk_couple *couple;
} liquid_model;

static int model_create(liquid_model *m, const uk_scene *scene, const uk_mesh *mesh, const uk_roof *roof,
                        const uk_plan *plan, double *dt_limit)
{
    memset(m, 0, sizeof *m);
    *dt_limit = 0.0;
    if (plan->roof) {
        m->kind = MODEL_COUPLED;
        return uk_couple_create(scene, mesh, roof, NULL, &m->couple);
    }
    if (plan->surface == UK_SURFACE_NONLINEAR) {
        m->kind = MODEL_NONLINEAR;
        UK_CALL(uk_mel_create(scene, mesh, &m->mel));
        return uk_mel_stable_dt(m->mel, 0.0, dt_limit);
    }
    m->kind = MODEL_LINEAR;
    UK_CALL(uk_surface_create(scene, mesh, &m->surf));
    return uk_surface_stable_dt(m->surf, dt_limit);
}

static void model_destroy(liquid_model *m)
{
    uk_surface_destroy(&m->surf);
    uk_mel_destroy(&m->mel);
    uk_couple_destroy(&m->couple);
}

static int model_step(liquid_model *m, double t, double dt, const uk_excite *ex)
{
    switch (m->kind) {
    case MODEL_NONLINEAR: return uk_mel_step(m->mel, t, dt, ex);
    case MODEL_COUPLED: return uk_couple_step(m->couple, t, dt, ex);
    default: return uk_surface_step(m->surf, t, dt, ex);
    }
}

static int model_fields(liquid_model *m, double t, const uk_excite *ex, uk_surface_fields *f)
{
    switch (m->kind) {
    case MODEL_NONLINEAR: return uk_mel_fields_at(m->mel, t, ex, f);
    case MODEL_COUPLED: return uk_couple_fields_at(m->couple, t, ex, f);
    default: return uk_surface_fields_at(m->surf, t, ex, f);
    }
}

/* Largest |eta| over the free-surface nodes now, m. */
static double model_max_eta(const liquid_model *m)
{
    size_t n;
    const double *eta;
    switch (m->kind) {
    case MODEL_NONLINEAR: n = uk_mel_count(m->mel); eta = uk_mel_elevation(m->mel); break;
    case MODEL_COUPLED: n = uk_couple_surface_count(m->couple); eta = uk_couple_surface_elevation(m->couple); break;
    default: n = uk_surface_count(m->surf); eta = uk_surface_elevation(m->surf); break;
    }
    double worst = 0.0;
    for (size_t i = 0; i < n; i++) worst = fmax(worst, fabs(eta[i]));
    return worst;
}

static void model_counters(const liquid_model *m, uk_run_summary *sum)
{
    if (m->kind == MODEL_COUPLED) {
        if (!m->couple) return;
        const uk_couple_counters *c = uk_couple_counters_get(m->couple);
        sum->factorizations = c->factorizations;
        sum->solves = c->solves;
        sum->roof_steps = c->roof_steps;
        return;
    }
    if (!m->surf && !m->mel) return;
    const uk_surface_counters *c = m->mel ? uk_mel_counters_get(m->mel) : uk_surface_counters_get(m->surf);
    sum->factorizations = c->factorizations;
    sum->solves = c->solves;
    sum->products = c->products;
}

/* The series in uk_results_series order. */
enum { S_NODES, S_PHI, S_Q, S_ETA, S_P, S_VEL, S_ENERGY, S_VOLUME, S_ACC, S_LIQUID };
enum { R_POS = S_LIQUID, R_VEL, R_ROT, R_FORCE, R_BOND, S_ALL };

/* One output record at time t; *volume gets the liquid volume, m^3. */
static int write_record(uk_h5io_results *res, liquid_model *m, const uk_excite *ex, double t, double *bond_f,
                        uk_run_summary *sum, double *volume)
{
    uk_surface_fields f;
    UK_CALL(model_fields(m, t, ex, &f));
    double acc[3];
    uk_excite_eval(ex, t, acc);
    const double *data[S_ALL] = {f.nodes, f.phi, f.q, f.eta, f.pressure, f.velocity, f.energy, &f.volume, acc};
    if (m->kind == MODEL_COUPLED) {
        UK_CALL(uk_couple_bond_forces(m->couple, bond_f));
        data[R_POS] = uk_couple_roof_positions(m->couple);
        data[R_VEL] = uk_couple_roof_velocities(m->couple);
        data[R_ROT] = uk_couple_roof_rotations(m->couple);
        data[R_FORCE] = uk_couple_roof_forces(m->couple);
        data[R_BOND] = bond_f;
    }
    UK_CALL(uk_h5io_results_append(res, t, data));
    sum->max_abs_eta = fmax(sum->max_abs_eta, model_max_eta(m));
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
    liquid_model model = {0};
    uk_h5io_results *res = NULL;
    double *bond_f = NULL;
    uk_h5io_bonds *bonds = NULL;
    memset(sum, 0, sizeof *sum);
    if (plan->hydrostatic)
        return uk_run_hydrostatic(scene, mesh, roof, plan, case_path, results_path, progress, ctx, sum);
    double t0 = now_s();
    UK_CHECK(plan->liquid, UK_ERR_NOTIMPL, "%s: nothing to run (no liquid and no roof)", scene->file);

    UK_CALL_GOTO(uk_excite_create(scene, &ex));
    UK_CALL_GOTO(model_create(&model, scene, mesh, roof, plan, &sum->dt_limit));
    if (sum->dt_limit > 0.0 && plan->dt > sum->dt_limit) {
        status = uk_scene_error(scene, "time.step", "%g s is above the stability limit %.4g s of RK4 on this mesh "
                                "(its shortest surface wave); use at most that", plan->dt, sum->dt_limit);
        goto cleanup;
    }
    sum->setup_s = now_s() - t0;

    const size_t N = mesh->n_nodes;
    const size_t P = model.couple ? uk_couple_roof_count(model.couple) : 0;
    const size_t B = model.couple ? uk_couple_bond_count(model.couple) : 0;
    bond_f = calloc(B ? B : 1, sizeof *bond_f);
    UK_CHECK_GOTO(bond_f, UK_ERR_NOMEM, "out of memory");
    uk_h5io_series series[UK_RESULTS_ID_COUNT];
    size_t n_series = 0;
    UK_CALL_GOTO(uk_results_series(model.couple ? UK_RESULTS_RUN_COUPLED : UK_RESULTS_RUN_LIQUID, N, P, B, series,
                                   &n_series));
    if (model.couple) UK_CALL_GOTO(uk_results_bonds_create(uk_couple_edem(model.couple), roof, &bonds));
    const uk_h5io_results_info info = {mesh, roof, scene->text, scene->file, case_path, bonds};
    UK_CALL_GOTO(uk_h5io_results_create(results_path, &info, series, n_series, &res));

    double volume0 = 0.0, volume_last = 0.0;
    UK_CALL_GOTO(write_record(res, &model, ex, 0.0, bond_f, sum, &volume0));
    double loop0 = now_s();
    for (size_t step = 1; step <= plan->n_steps; step++) {
        double t = (step - 1) * plan->dt;
        UK_CALL_GOTO(model_step(&model, t, plan->dt, ex));
        sum->steps = step;
        if (step % plan->output_every == 0 || step == plan->n_steps)
            UK_CALL_GOTO(write_record(res, &model, ex, step * plan->dt, bond_f, sum, &volume_last));
        if (progress) progress(step * plan->dt, plan->n_steps * plan->dt, step, plan->n_steps, now_s() - loop0, ctx);
    }
    sum->volume_drift = (volume_last - volume0) / volume0;
    UK_CALL_GOTO(uk_h5io_results_close(&res));
cleanup:
    model_counters(&model, sum);
    uk_h5io_results_close(&res);
    model_destroy(&model);
    uk_excite_destroy(&ex);
    free(bond_f);
    uk_results_bonds_destroy(&bonds);
    sum->wall_s = now_s() - t0;
    return status;
}
