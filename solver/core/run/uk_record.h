/* uk_record — the one record writer: what a run writes at each output time,
 * for every composition of the coupler (liquid fields, roof state, both). */
#ifndef UK_RECORD_H
#define UK_RECORD_H

#include "uk_coupler.h"
#include "uk_excite.h"
#include "uk_h5io.h"
#include "uk_run.h"

typedef struct uk_record uk_record;

/* Create the results file `path` (case info) with the series the coupler's
 * composition writes. */
int uk_record_create(const char *path, const uk_h5io_results_info *info, const uk_coupler *cp, uk_record **out);

/* The sampled excitation components of ex for /results/excitation, as
 * applied: out[0..n-1] point into ex's samples; source[i] (a line naming file,
 * format, units, scale, delay and baseline) is filled from the scene. */
typedef char uk_record_source[512];
size_t uk_record_excitation(const struct uk_scene *scene, const uk_excite *ex,
                            uk_h5io_excitation out[UK_H5IO_EXCITATION_MAX],
                            uk_record_source source[UK_H5IO_EXCITATION_MAX]);

/* Load the scene stored in a case or results file (its text, file name and
 * folder) with the excitation stored there, c[0..n-1] (uk_scene_load_stored:
 * a record component takes its stored samples, not its file). */
int uk_record_scene_load(const char *text, const char *name, const char *dir, const uk_h5io_excitation *c, size_t n,
                         struct uk_scene **out);

/* One record at time t: fields, roof state, energy, acceleration; updates the
 * summary (records, energy, max |eta|) and *volume (m^3, 0 without a liquid). */
int uk_record_write(uk_record *rec, uk_coupler *cp, const uk_excite *ex, double t, uk_run_summary *sum,
                    double *volume);

/* Close the file (an error when the last flush fails); destroy accepts a
 * record that failed half-way. */
int uk_record_close(uk_record **rec);
void uk_record_destroy(uk_record **rec);

#endif
