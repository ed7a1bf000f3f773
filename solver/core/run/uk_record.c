#include "uk_record.h"

#include <math.h>
#include <stdlib.h>

#include "uk_error.h"
#include "uk_results.h"

/* Series of a run: the liquid's, then the roof's (energy: the liquid's, or
 * the roof's when the roof floats alone). */
enum { S_NODES, S_PHI, S_Q, S_ETA, S_P, S_VEL, S_ENERGY, S_VOLUME, S_ACC, S_POS, S_RVEL, S_ROT, S_FORCE, S_BOND, S_ALL };

struct uk_record {
    uk_h5io_results *res;
    int liquid, roof;
    double *bond_f; /* [B] */
};

int uk_record_create(const char *path, const uk_h5io_results_info *info, const uk_coupler *cp, uk_record **out)
{
    int status = UK_OK;
    *out = NULL;
    uk_record *rec = calloc(1, sizeof *rec);
    UK_CHECK(rec, UK_ERR_NOMEM, "out of memory");
    const uk_roof_model *roof = uk_coupler_roof_model(cp);
    rec->liquid = uk_coupler_has_liquid(cp);
    rec->roof = roof != NULL;
    const size_t N = info->mesh ? info->mesh->n_nodes : 0;
    const size_t P = roof ? uk_roof_model_count(roof) : 0, B = roof ? uk_roof_model_bond_count(roof) : 0;
    UK_CHECK_GOTO((rec->bond_f = calloc(B ? B : 1, sizeof *rec->bond_f)) != NULL, UK_ERR_NOMEM, "out of memory");
    const uk_h5io_series all[S_ALL] = {
        [S_NODES] = {UK_RESULTS_NODES, 2, {N, 3}, "m", "boundary node positions"},
        [S_PHI] = {UK_RESULTS_PHI, 1, {N}, "m^2/s", "velocity potential, tank frame"},
        [S_Q] = {UK_RESULTS_Q, 1, {N}, "m/s", "normal derivative of phi, outward"},
        [S_ETA] = {UK_RESULTS_ETA, 1, {N}, "m", "elevation above the still level"},
        [S_P] = {UK_RESULTS_PRESSURE, 1, {N}, "Pa", "gauge pressure"},
        [S_VEL] = {UK_RESULTS_VELOCITY, 2, {N, 3}, "m/s", "liquid velocity, tank frame"},
        [S_ENERGY] = {UK_RESULTS_ENERGY, 1, {3}, "J",
                      rec->liquid ? "kinetic, potential, total energy"
                                  : "roof kinetic, potential (springs, gravity, buoyancy, loads), total"},
        [S_VOLUME] = {UK_RESULTS_VOLUME, 0, {0}, "m^3", "liquid volume"},
        [S_ACC] = {UK_RESULTS_ACCELERATION, 1, {3}, "m/s^2", "base acceleration"},
        [S_POS] = {UK_RESULTS_ROOF_POSITIONS, 2, {P, 3}, "m", "particle positions"},
        [S_RVEL] = {UK_RESULTS_ROOF_VELOCITIES, 2, {P, 3}, "m/s", "particle velocities"},
        [S_ROT] = {UK_RESULTS_ROOF_ROTATIONS, 2, {P, 3}, "rad", "particle rotation vectors"},
        [S_FORCE] = {UK_RESULTS_ROOF_FORCES, 2, {P, 3}, "N", "total force on each particle"},
        [S_BOND] = {UK_RESULTS_BOND_FORCES, 1, {B}, "N", "pore-spring normal force, tension > 0"},
    };
    uk_h5io_series series[S_ALL];
    size_t n = 0;
    for (int i = 0; i < S_ALL; i++) {
        const int liquid_only = i == S_NODES || i == S_PHI || i == S_Q || i == S_ETA || i == S_P || i == S_VEL ||
                                i == S_VOLUME;
        const int roof_only = i >= S_POS;
        if ((liquid_only && !rec->liquid) || (roof_only && !rec->roof)) continue;
        series[n++] = all[i];
    }
    UK_CALL_GOTO(uk_h5io_results_create(path, info, series, n, &rec->res));
    *out = rec;
    rec = NULL;
cleanup:
    uk_record_destroy(&rec);
    return status;
}

int uk_record_write(uk_record *rec, uk_coupler *cp, const uk_excite *ex, double t, uk_run_summary *sum,
                    double *volume)
{
    const double *data[S_ALL];
    size_t n = 0;
    double acc[3], roof_energy[3];
    uk_surface_fields f;
    uk_excite_eval(ex, t, acc);
    const double *energy = roof_energy;
    *volume = 0.0;
    if (rec->liquid) {
        UK_CALL(uk_coupler_fields_at(cp, t, ex, &f));
        const double *liquid[] = {f.nodes, f.phi, f.q, f.eta, f.pressure, f.velocity, f.energy, &f.volume};
        for (size_t i = 0; i < sizeof liquid / sizeof *liquid; i++) data[n++] = liquid[i];
        energy = f.energy;
        *volume = f.volume;
    } else {
        const uk_roof_model *roof = uk_coupler_roof_model(cp);
        roof->ops->energy(roof->impl, roof_energy);
        data[n++] = roof_energy;
    }
    data[n++] = acc;
    if (rec->roof) {
        const uk_roof_model *roof = uk_coupler_roof_model(cp);
        roof->ops->bond_forces(roof->impl, rec->bond_f);
        data[n++] = uk_roof_model_positions(roof);
        data[n++] = uk_roof_model_velocities(roof);
        data[n++] = uk_roof_model_rotations(roof);
        data[n++] = uk_coupler_roof_forces(cp);
        data[n++] = rec->bond_f;
    }
    UK_CALL(uk_h5io_results_append(rec->res, t, data));
    sum->max_abs_eta = fmax(sum->max_abs_eta, uk_coupler_max_abs_eta(cp));
    if (sum->records == 0) sum->energy_first = energy[2];
    sum->energy_last = energy[2];
    sum->records++;
    return UK_OK;
}

int uk_record_close(uk_record **rec)
{
    int status = UK_OK;
    if (rec && *rec) status = uk_h5io_results_close(&(*rec)->res);
    uk_record_destroy(rec);
    return status;
}

void uk_record_destroy(uk_record **rec)
{
    if (!rec || !*rec) return;
    uk_h5io_results_close(&(*rec)->res);
    free((*rec)->bond_f);
    free(*rec);
    *rec = NULL;
}
