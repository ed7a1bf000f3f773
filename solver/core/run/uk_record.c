#include "uk_record.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "uk_error.h"
#include "uk_results.h"

/* Data of a record in the schema's order (uk_results_series): the liquid's
 * fields, the energy (the liquid's, or the roof's when it floats alone), the
 * acceleration, the roof's state, its rim seal and wall contacts. */
struct uk_record {
    uk_h5io_results *res;
    int liquid, roof;
    int fixed_nodes;      /* no `nodes` nor `velocity` series: derived from the mesh, eta, phi and q */
    const uk_mesh *mesh;  /* the run's mesh (fixed_nodes) */
    double *nodes_check;  /* [N][3] (fixed_nodes) */
    double *vel_check;    /* [N][3] (fixed_nodes) */
    double *wsum;         /* [N] (fixed_nodes) */
    double *p_dyn;        /* [N] Pa, the stored dynamic pressure */
    double rho, g;        /* kg/m^3, m/s^2 */
    size_t n_nodes;
    double *bond_f;       /* [B] N */
    int32_t *bond_pairs;  /* [B][2] */
    double *bond_rest;    /* [B] m */
    double contacts[4];   /* seal force, largest seal force, wall contacts, largest wall force */
    double monitor[UK_MONITOR_COUNT]; /* the linear roof's validity monitor so far (uk_results.h) */
    uk_surface_fields f;  /* the last record's liquid fields (arrays of the liquid model) */
    uk_h5io_series series[UK_RESULTS_ID_COUNT]; /* what a record holds, in the file's order */
    size_t n_series;
};

int uk_record_create(const char *path, const uk_h5io_results_info *info_in, const uk_coupler *cp,
                     const uk_record_options *opt, uk_record **out)
{
    int status = UK_OK;
    *out = NULL;
    uk_record *rec = calloc(1, sizeof *rec);
    UK_CHECK(rec, UK_ERR_NOMEM, "out of memory");
    const uk_roof_model *roof = uk_coupler_roof_model(cp);
    rec->liquid = uk_coupler_has_liquid(cp);
    rec->roof = roof != NULL;
    const size_t N = info_in->mesh ? info_in->mesh->n_nodes : 0;
    const size_t P = roof ? uk_roof_model_count(roof) : 0, B = roof ? uk_roof_model_bond_count(roof) : 0;
    UK_CHECK_GOTO((rec->bond_f = calloc(B ? B : 1, sizeof *rec->bond_f)) != NULL &&
                      (rec->bond_pairs = calloc(2 * (B ? B : 1), sizeof *rec->bond_pairs)) != NULL &&
                      (rec->bond_rest = calloc(B ? B : 1, sizeof *rec->bond_rest)) != NULL,
                  UK_ERR_NOMEM, "out of memory");
    UK_CHECK_GOTO(!rec->liquid || (opt && opt->density > 0.0 && opt->gravity > 0.0), UK_ERR_INPUT,
                  "uk_record_create: a liquid run needs the liquid's density and gravity (the stored dynamic pressure)");
    const uk_results_run run = !rec->liquid ? UK_RESULTS_RUN_ROOF : rec->roof ? UK_RESULTS_RUN_COUPLED : UK_RESULTS_RUN_LIQUID;
    uk_h5io_series *series = rec->series;
    size_t n = 0;
    UK_CALL_GOTO(uk_results_series(run, N, P, B, series, &n));
    rec->fixed_nodes = opt && opt->fixed_nodes && run == UK_RESULTS_RUN_LIQUID && info_in->mesh;
    if (rec->fixed_nodes) {
        /* nodes and velocity left out (derived when read), the rest keep their order */
        size_t kept = 0;
        for (size_t i = 0; i < n; i++)
            if (strcmp(series[i].name, UK_RESULTS_NODES) != 0 && strcmp(series[i].name, UK_RESULTS_VELOCITY) != 0)
                series[kept++] = series[i];
        UK_CHECK_GOTO(kept + 2 == n, UK_ERR_INPUT, "uk_record_create: the results table lacks '%s' or '%s'",
                      UK_RESULTS_NODES, UK_RESULTS_VELOCITY);
        n = kept;
        rec->mesh = info_in->mesh;
        UK_CHECK_GOTO((rec->nodes_check = malloc(3 * N * sizeof *rec->nodes_check)) &&
                          (rec->vel_check = malloc(3 * N * sizeof *rec->vel_check)) &&
                          (rec->wsum = malloc((N ? N : 1) * sizeof *rec->wsum)),
                      UK_ERR_NOMEM, "out of memory");
    }
    UK_CHECK_GOTO(rec->p_dyn = malloc((N ? N : 1) * sizeof *rec->p_dyn), UK_ERR_NOMEM, "out of memory");
    rec->n_nodes = N;
    rec->rho = opt ? opt->density : 0.0;
    rec->g = opt ? opt->gravity : 0.0;
    for (size_t i = 0; opt && opt->float32 && i < n; i++) {
        /* the fields (an N, P or B extent) are the bulk of a file; scalars, [3] and time stay float64 */
        const uk_results_entry *e = uk_results_find(series[i].name);
        for (int d = 0; e && d < e->rank; d++)
            if (e->dims[d] < 0) series[i].float32 = 1;
    }
    rec->n_series = n;
    uk_h5io_results_info info = *info_in;
    uk_h5io_bonds bonds = {B, rec->bond_pairs, rec->bond_rest};
    if (roof) {
        roof->ops->bonds(roof->impl, rec->bond_pairs, rec->bond_rest);
        info.bonds = &bonds;
    }
    UK_CALL_GOTO(uk_h5io_results_create(path, &info, series, n, &rec->res));
    *out = rec;
    rec = NULL;
cleanup:
    uk_record_destroy(&rec);
    return status;
}

/* What the roof's validity monitor has found so far, as a roof_monitor record. */
static void monitor_record(const uk_roof_model *roof, double *out)
{
    uk_roof_validity v = {0};
    if (roof->ops->validity) roof->ops->validity(roof->impl, &v);
    for (int k = 0; k < UK_MONITOR_COUNT; k++) out[k] = 0.0;
    out[UK_MONITOR_HELD] = !v.checked ? -1.0 : v.held ? 1.0 : 0.0;
    out[UK_MONITOR_T] = -1.0;
    if (!v.checked) return;
    if (!v.held) {
        out[UK_MONITOR_T] = v.t;
        for (int code = 1; code <= 3; code++) {
            const char *w = uk_results_monitor_what(code);
            if (v.what && strncmp(v.what, w, strlen(w)) == 0) out[UK_MONITOR_WHAT] = code;
        }
        out[UK_MONITOR_PARTICLE] = (double)v.particle;
        out[UK_MONITOR_VALUE] = v.value;
        out[UK_MONITOR_LIMIT] = v.limit;
    }
    out[UK_MONITOR_GAP_MIN] = v.records ? v.gap_min : 0.0;
    out[UK_MONITOR_STRAIN_MAX] = v.strain_max;
    out[UK_MONITOR_ROTATION_MAX] = v.rotation_max;
}

int uk_record_write(uk_record *rec, uk_coupler *cp, const uk_excite *ex, double t, uk_run_summary *sum,
                    double *volume)
{
    const double *data[UK_RESULTS_ID_COUNT];
    size_t n = 0;
    double acc[3], roof_energy[3];
    uk_surface_fields f;
    uk_excite_eval(ex, t, acc);
    const double *energy = roof_energy;
    *volume = 0.0;
    if (rec->roof) {
        /* the roof's output state first: the fields read its displacements */
        const uk_roof_model *roof = uk_coupler_roof_model(cp);
        if (roof->ops->recover) UK_CALL(roof->ops->recover(roof->impl));
    }
    if (rec->liquid) {
        UK_CALL(uk_coupler_fields_at(cp, t, ex, &f));
        rec->f = f;
        /* the dynamic pressure at the record's node positions (the file's nodes, or the mesh's with z + eta) */
        uk_results_pressure_dynamic(rec->n_nodes, f.nodes, f.pressure, rec->rho, rec->g,
                                    rec->p_dyn);
        if (rec->fixed_nodes) {
            /* the file stands for these positions by the mesh's and eta, and for this velocity by phi and q:
             * make sure they are those, exactly */
            uk_results_nodes_from_eta(rec->mesh, f.eta, rec->nodes_check);
            uk_results_velocity_from_fields(rec->mesh, f.phi, f.q, rec->vel_check, rec->wsum);
            for (size_t i = 0; i < 3 * rec->mesh->n_nodes; i++) {
                UK_CHECK(rec->nodes_check[i] == f.nodes[i], UK_ERR_NUMERIC,
                         "t = %g s: node %zu of the liquid is not at the mesh's position with z + eta, which a "
                         "linear run's results file stands for", t, i / 3);
                UK_CHECK(rec->vel_check[i] == f.velocity[i], UK_ERR_NUMERIC,
                         "t = %g s: the velocity at node %zu is not the one derived from phi and q, which a "
                         "linear run's results file stands for", t, i / 3);
            }
        }
        const double *liquid[] = {f.nodes, f.phi, f.q, f.eta, rec->p_dyn, f.velocity, f.energy, &f.volume};
        for (size_t i = 0; i < sizeof liquid / sizeof *liquid; i++) {
            if (rec->fixed_nodes && (liquid[i] == f.nodes || liquid[i] == f.velocity)) continue;
            data[n++] = liquid[i];
        }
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
        uk_roof_contacts c;
        roof->ops->contacts(roof->impl, &c);
        rec->contacts[0] = c.seal_net;
        rec->contacts[1] = c.seal_max;
        rec->contacts[2] = (double)c.wall_touching;
        rec->contacts[3] = c.wall_max;
        for (int k = 0; k < 4; k++) data[n++] = &rec->contacts[k];
        monitor_record(roof, rec->monitor);
        data[n++] = rec->monitor;
    }
    UK_CALL(uk_h5io_results_append(rec->res, t, data));
    sum->max_abs_eta = fmax(sum->max_abs_eta, uk_coupler_max_abs_eta(cp));
    if (sum->records == 0) sum->energy_first = energy[2];
    sum->energy_last = energy[2];
    sum->records++;
    return UK_OK;
}

int uk_record_rename(uk_record *rec, const char *path)
{
    return uk_h5io_results_rename(rec->res, path);
}

int uk_record_checkpoint(uk_record *rec, int slot, const void *data)
{
    return uk_h5io_results_checkpoint(rec->res, slot, data);
}

int uk_record_replay(uk_record *rec, const char *from, size_t records)
{
    int status = UK_OK;
    uk_h5io_reader *rd = NULL;
    double *buf[UK_RESULTS_ID_COUNT] = {NULL};
    const double *data[UK_RESULTS_ID_COUNT];
    UK_CALL_GOTO(uk_h5io_reader_open(from, &rd));
    UK_CHECK_GOTO(uk_h5io_reader_records(rd) >= records, UK_ERR_INPUT, "%s: has %zu records, its checkpoint needs %zu",
                  from, uk_h5io_reader_records(rd), records);
    for (size_t i = 0; i < rec->n_series; i++) {
        size_t want = 1, count = 0;
        for (int d = 0; d < rec->series[i].rank; d++) want *= rec->series[i].dims[d];
        UK_CALL_GOTO(uk_h5io_reader_shape(rd, rec->series[i].name, NULL, NULL, &count));
        UK_CHECK_GOTO(count == want, UK_ERR_INPUT, "%s: series '%s' has %zu values per record, this run writes %zu",
                      from, rec->series[i].name, count, want);
        UK_CHECK_GOTO((buf[i] = malloc(want * sizeof *buf[i])) != NULL, UK_ERR_NOMEM, "out of memory");
        data[i] = buf[i];
    }
    /* the same values, appended as the run did: the same file */
    for (size_t k = 0; k < records; k++) {
        double t;
        UK_CALL_GOTO(uk_h5io_reader_time(rd, k, &t));
        for (size_t i = 0; i < rec->n_series; i++) {
            size_t want = 1;
            for (int d = 0; d < rec->series[i].rank; d++) want *= rec->series[i].dims[d];
            UK_CALL_GOTO(uk_h5io_reader_read(rd, rec->series[i].name, k, buf[i], want));
        }
        UK_CALL_GOTO(uk_h5io_results_append(rec->res, t, data));
    }
cleanup:
    for (size_t i = 0; i < rec->n_series; i++) free(buf[i]);
    uk_h5io_reader_close(&rd);
    return status;
}

const uk_surface_fields *uk_record_fields(const uk_record *rec)
{
    return rec->liquid ? &rec->f : NULL;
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
    uk_error_saved why; /* a destroy after a failure keeps the failure's message */
    uk_error_save(&why);
    uk_h5io_results_close(&(*rec)->res);
    uk_error_restore(&why);
    free((*rec)->bond_f);
    free((*rec)->bond_pairs);
    free((*rec)->bond_rest);
    free((*rec)->nodes_check);
    free((*rec)->vel_check);
    free((*rec)->wsum);
    free((*rec)->p_dyn);
    free(*rec);
    *rec = NULL;
}
