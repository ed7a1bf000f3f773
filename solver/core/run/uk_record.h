/* uk_record — the one record writer: what a run writes at each output time,
 * for every composition of the coupler (liquid fields, roof state, both). */
#ifndef UK_RECORD_H
#define UK_RECORD_H

#include "uk_coupler.h"
#include "uk_excite.h"
#include "uk_h5io.h"
#include "uk_run.h"

typedef struct uk_record uk_record;

/* How the records are stored (docs/formats.md). */
typedef struct {
    int fixed_nodes; /* 1: a linear liquid run without a roof: no `nodes` series (the mesh's, z + eta) and no
                      * `velocity` (derived from phi and q: uk_results_velocity_from_fields) */
    int float32;     /* 1: the series on nodes, particles and springs as float32 (output.precision) */
    double density, gravity; /* kg/m^3, m/s^2: the dynamic pressure p + rho g z that is stored */
} uk_record_options;

/* Create the results file `path` (case info) with the series the coupler's
 * composition writes; opt NULL = every series, float64 (a run without a
 * liquid: a liquid run needs opt's density and gravity). */
int uk_record_create(const char *path, const uk_h5io_results_info *info, const uk_coupler *cp,
                     const uk_record_options *opt, uk_record **out);

/* One record at time t: fields, roof state, energy, acceleration; updates the
 * summary (records, energy, max |eta|) and *volume (m^3, 0 without a liquid). */
int uk_record_write(uk_record *rec, uk_coupler *cp, const uk_excite *ex, double t, uk_run_summary *sum,
                    double *volume);

/* Rename the file being written (replacing a file of that name). */
int uk_record_rename(uk_record *rec, const char *path);

/* Overwrite checkpoint slot 0 or 1 of the file (the size given at create
 * in info.checkpoint_bytes) and flush. */
int uk_record_checkpoint(uk_record *rec, int slot, const void *data);

/* Append the first `records` records of the results file `from` (a run of
 * the same scene) as they are, each flushed as a run flushes it. */
int uk_record_replay(uk_record *rec, const char *from, size_t records);

/* The liquid fields of the last record written (NULL without a liquid);
 * valid until the coupler's next step. */
const uk_surface_fields *uk_record_fields(const uk_record *rec);

/* Close the file (an error when the last flush fails); destroy accepts a
 * record that failed half-way. */
int uk_record_close(uk_record **rec);
void uk_record_destroy(uk_record **rec);

#endif
