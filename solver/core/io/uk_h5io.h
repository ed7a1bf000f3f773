/* uk_h5io — HDF5 files of ukiyane: case files (mesh + roof + scene) and
 * results files (time records appended as the run goes).
 *
 * This module (the uk_h5io_*.c files of this folder, sharing the private
 * uk_h5io_impl.h) is the only code that includes hdf5.h.  HDF5's own error
 * printing is switched off; every HDF5 failure becomes one uk_error message
 * naming the file, the object and the innermost HDF5 reason.  The layout of
 * both files (every dataset, type, shape, unit) is in docs/formats.md.
 *
 * Case file (written by ukiyane-mesh, read by ukiyane-solve and ukiyane-post):
 *   written to "<path>.tmp" and renamed to <path> when complete, so a failed
 *   write never leaves a half-written <path> (and removes the .tmp).
 *
 * Every chunked dataset carries a Fletcher-32 checksum; case datasets and
 * the larger series are also shuffled and deflated (docs/formats.md).
 *
 * Results file (written by ukiyane-solve, read by ukiyane-post):
 *   created with every series declared up front; each uk_h5io_results_append
 *   adds one record to every series and flushes the file, so after a crash the
 *   records appended so far can be read (the file is written in HDF5's SWMR
 *   mode, which keeps it consistent on disk between flushes and lets a reader
 *   follow a running solve).  A results file also holds the case (/mesh,
 *   /roof, /scene) so post needs no other file.
 */
#ifndef UK_H5IO_H
#define UK_H5IO_H

#include <stddef.h>
#include <stdint.h>

#include "uk_mesh.h"
#include "uk_roof.h"

/* ---- case files ------------------------------------------------------- */

/* One sampled component of the base excitation as applied (a record's
 * component after units, scale, delay and baseline; a table's rows) ->
 * /results/excitation/<name>/{time, acceleration, axis}, attribute "source". */
typedef struct {
    const char *name;   /* "x", "y", "z" (record) or "table"; [A-Za-z0-9_.-]+ */
    size_t n;           /* samples, >= 2 */
    const double *t;    /* [n] s, increasing */
    const double *a;    /* [n] m/s^2 along axis */
    double axis[3];     /* direction (unit axis of a record component) */
    const char *source; /* one line: file, format, units, scale, delay, baseline */
} uk_h5io_excitation;

#define UK_H5IO_EXCITATION "excitation" /* the group: /excitation in a case file, /results/excitation in results */
#define UK_H5IO_EXCITATION_MAX 3

/* Components read from a file; every pointer in c[] is owned by the list
 * (uk_h5io_excitation_list_free). */
typedef struct {
    size_t n;
    uk_h5io_excitation c[UK_H5IO_EXCITATION_MAX];
} uk_h5io_excitation_list;
void uk_h5io_excitation_list_free(uk_h5io_excitation_list *list);


/* Write mesh (required), roof (NULL = no roof), the scene text (NULL = "")
 * and the scene file name (NULL = "") to the case file `path`, atomically.
 * UK_ERR_IO when the file cannot be created or renamed into place. */
int uk_h5io_case_write(const char *path, const uk_mesh *mesh, const uk_roof *roof,
                       const char *scene_text, const char *scene_file);

/* The same with the excitation as applied (a record's processed components,
 * n = 0..UK_H5IO_EXCITATION_MAX) in /excitation, so the case file holds what
 * the solve needs without the record files. */
int uk_h5io_case_write_excited(const char *path, const uk_mesh *mesh, const uk_roof *roof, const char *scene_text,
                               const char *scene_file, const uk_h5io_excitation *excitation, size_t n);

/* The excitation stored in a case file (/excitation) or a results file
 * (/results/excitation) into *out (out->n = 0 when it has none). */
int uk_h5io_case_read_excitation(const char *path, uk_h5io_excitation_list *out);

/* Read a case file (or the case part of a results file).  Every output is
 * optional (pass NULL to skip it); each one read is new and owned by the
 * caller: *mesh (uk_mesh_destroy), *roof (uk_roof_destroy; NULL when the file
 * has no roof), *scene_text and *scene_file (free).  UK_ERR_IO when the file
 * cannot be opened, UK_ERR_INPUT when it is not a ukiyane file or is
 * inconsistent.  On error every output is NULL. */
int uk_h5io_case_read(const char *path, uk_mesh **mesh, uk_roof **roof, char **scene_text,
                      char **scene_file);

/* ---- results files: writing ------------------------------------------- */

#define UK_H5IO_MAX_RANK 3 /* per-record rank of a series */

/* One series: a float64 (or float32) dataset /results/<name> of shape [T, dims...]. */
typedef struct {
    const char *name;        /* [A-Za-z0-9_.-]+, not "time", unique */
    int rank;                /* per-record rank, 0 (one number per record) .. 3 */
    size_t dims[UK_H5IO_MAX_RANK]; /* per-record shape (first `rank` entries) */
    const char *unit;        /* SI unit, e.g. "m", "Pa", "m^2/s"; NULL = "" */
    const char *description; /* one line; NULL = "" */
    int float32;             /* 1: stored as IEEE float32 (read back as double), 0: float64 */
} uk_h5io_series;

/* The roof's pore springs (bonds), in the roof model's order: what a reader
 * needs to draw them and to match the bond_forces series to particles. */
typedef struct {
    size_t n;                   /* B, bonds (broken ones included) */
    const int32_t *pairs;       /* [B][2] zero-based particle indices a < b */
    const double *rest_length;  /* [B] m, reference centre distance */
} uk_h5io_bonds;

/* What the results file records about its run (every field may be NULL). */
typedef struct {
    const uk_mesh *mesh;    /* initial boundary mesh -> /mesh */
    const uk_roof *roof;    /* initial roof -> /roof */
    const char *scene_text; /* -> /scene/text */
    const char *scene_file; /* -> /scene attribute "file" */
    const char *case_file;  /* the case file the run started from -> root attribute "case_file" */
    const uk_h5io_bonds *bonds; /* the roof's pore springs -> /roof/bonds (needs roof) */
    double time_step;       /* s, the step the run takes (0 = not recorded) -> /results attribute "time_step" */
    double roof_time_step;  /* s, the roof's step inside it (0 = no roof) -> /results attribute "roof_time_step" */
    const uk_h5io_excitation *excitation; /* [n_excitation] -> /results/excitation (none: no group) */
    size_t n_excitation;                  /* 0..UK_H5IO_EXCITATION_MAX */
    size_t checkpoint_bytes; /* > 0: /checkpoint/state with two slots of this many bytes (0: none) */
} uk_h5io_results_info;

typedef struct uk_h5io_results uk_h5io_results;

/* Create (truncate) the results file `path` with the case info and the
 * `n_series` series (copied: the caller's array may go).  *out owns the open file. */
int uk_h5io_results_create(const char *path, const uk_h5io_results_info *info,
                           const uk_h5io_series *series, size_t n_series, uk_h5io_results **out);

/* Append one record at time t (s): data[i] holds series i's per-record values
 * (product of its dims, row-major), in the order given at create.  The file is
 * flushed before returning.  No allocation by ukiyane. */
int uk_h5io_results_append(uk_h5io_results *res, double t, const double *const *data);

/* Records appended so far. */
size_t uk_h5io_results_records(const uk_h5io_results *res);

/* Rename the file being written to `path` (replacing a file of that name),
 * and name it so in messages from then on. */
int uk_h5io_results_rename(uk_h5io_results *res, const char *path);

/* Overwrite checkpoint slot 0 or 1 (info.checkpoint_bytes bytes of data) and
 * flush the file. */
int uk_h5io_results_checkpoint(uk_h5io_results *res, int slot, const void *data);

/* Both checkpoint slots of a results file (complete or still being
 * written): *slots (malloc'ed) holds 2 * *slot_bytes bytes. */
int uk_h5io_checkpoint_read(const char *path, size_t *slot_bytes, unsigned char **slots);

/* Close the file (accepts NULL; sets *res to NULL).  Returns the status of the final flush. */
int uk_h5io_results_close(uk_h5io_results **res);

/* ---- results files: reading ------------------------------------------- */

typedef struct uk_h5io_reader uk_h5io_reader;

/* Open a results file for reading (also one still being written or left by a crash). */
int uk_h5io_reader_open(const char *path, uk_h5io_reader **out);
void uk_h5io_reader_close(uk_h5io_reader **reader);

/* Complete records: the shortest length of /results/time and every series
 * (a crash between two series' extensions leaves them one apart). */
size_t uk_h5io_reader_records(const uk_h5io_reader *reader);

/* Number of series (time not counted) and the name of series i (owned by the reader). */
size_t uk_h5io_reader_series_count(const uk_h5io_reader *reader);
const char *uk_h5io_reader_series_name(const uk_h5io_reader *reader, size_t i);

/* Per-record shape of series `name`: *rank and dims[0..rank-1]; *count = product.
 * Any output may be NULL.  UK_ERR_INPUT (naming the known series) if absent. */
int uk_h5io_reader_shape(const uk_h5io_reader *reader, const char *name, int *rank,
                         size_t dims[UK_H5IO_MAX_RANK], size_t *count);

/* Unit attribute of series `name` ("" when absent; owned by the reader), NULL if no such series. */
const char *uk_h5io_reader_unit(const uk_h5io_reader *reader, const char *name);

/* 1 when series `name` is stored as float32 (its values are float32 numbers,
 * read as double), 0 for float64 or no such series. */
int uk_h5io_reader_float32(const uk_h5io_reader *reader, const char *name);

/* Time of record k, s. */
int uk_h5io_reader_time(const uk_h5io_reader *reader, size_t k, double *t);

/* Read record k of series `name` into out[0..n-1]; n must equal the per-record count. */
int uk_h5io_reader_read(const uk_h5io_reader *reader, const char *name, size_t k, double *out,
                        size_t n);

/* The steps the run took (s; 0 when the file does not record them). */
double uk_h5io_reader_time_step(const uk_h5io_reader *reader);
double uk_h5io_reader_roof_time_step(const uk_h5io_reader *reader);

/* The excitation components stored in /results/excitation (read and checked
 * at open; owned by the reader): count, and component i (NULL when out of
 * range; the components are one array: component i is the first's + i). */
size_t uk_h5io_reader_excitation_count(const uk_h5io_reader *reader);
const uk_h5io_excitation *uk_h5io_reader_excitation(const uk_h5io_reader *reader, size_t i);

/* The pore springs stored in /roof/bonds (read and checked at open; owned by
 * the reader), or NULL when the file has none. */
const uk_h5io_bonds *uk_h5io_reader_bonds(const uk_h5io_reader *reader);

/* HDF5 files, groups, datasets, datatypes and attributes open in this process
 * (0 between calls of this adapter: every call closes what it opened, also on
 * its error paths); for the tests and the fuzz targets. */
size_t uk_h5io_open_objects(void);

/* Let HDF5 keep the blocks it frees for reuse, whatever their size: each file
 * open allocates and clears a large block (its metadata cache), which HDF5
 * otherwise returns to malloc at each close.  For processes that open
 * thousands of files (the fuzz targets); the tools need not call it. */
void uk_h5io_keep_free_lists(void);

#endif
