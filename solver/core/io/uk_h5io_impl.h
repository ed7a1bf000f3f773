/* uk_h5io_impl — private to solver/core/io: the HDF5 helpers shared by the
 * uk_h5io_*.c files.  The only header that includes hdf5.h; never include it
 * outside io/.  Every helper returns a uk_error status with one message naming
 * the file and the object (HDF5's innermost reason appended). */
#ifndef UK_H5IO_IMPL_H
#define UK_H5IO_IMPL_H

#include <stddef.h>

#include <hdf5.h>

#include "uk_h5io.h"

#define UK_H5_CASE_FORMAT "ukiyane-case"
#define UK_H5_RESULTS_FORMAT "ukiyane-results"
#define UK_H5_FORMAT_VERSION 1         /* case files */
#define UK_H5_RESULTS_FORMAT_VERSION 3 /* results files: 2 = float32 series, no `nodes` in linear runs; 3 = pressure_dynamic for pressure, no `velocity` in linear runs */
#define UK_H5_SERIES_NAME_MAX 63

/* ---- errors and ids (uk_h5io_hdf5.c) ---- */

/* Record `code` with our message plus the innermost HDF5 reason, and clear HDF5's stack. */
int uk_h5_error(int code, const char *src, int line, const char *fmt, ...) __attribute__((format(printf, 4, 5)));

#define H5_FAIL(code, ...) uk_h5_error((code), __FILE__, __LINE__, __VA_ARGS__)
#define H5_CHECK_GOTO(cond, code, ...)                   \
    do {                                                 \
        if (!(cond)) {                                   \
            status = H5_FAIL((code), __VA_ARGS__);       \
            goto cleanup;                                \
        }                                                \
    } while (0)

/* Silence HDF5's own printing; called on entry of every public function. */
void uk_h5_quiet(void);
/* Close any HDF5 id (negative ids are ignored). */
void uk_h5_close(hid_t id);
char *uk_h5_strdup(const char *s);
/* File access properties: strong close degree, and the latest format when `latest` (SWMR needs it). */
hid_t uk_h5_fapl(int latest);
/* Dataset creation properties and groups without modification times (files
 * are reproducible byte for byte). */
hid_t uk_h5_dcpl(void);
hid_t uk_h5_group_create(hid_t loc, const char *name);
/* H5Fcreate (truncating) with a root group without modification times. */
hid_t uk_h5_file_create(const char *path, hid_t fapl);

/* ---- writing ---- */

/* A fixed-length NUL-padded UTF-8 string type of `len` bytes (at least 1). */
hid_t uk_h5_string_type(size_t len);
int uk_h5_attr_write_string(hid_t obj, const char *name, const char *value, const char *file);
int uk_h5_attr_write_double(hid_t obj, const char *name, double v, const char *file);
int uk_h5_attr_write_int(hid_t obj, const char *name, int v, const char *file);
/* The filters of a chunked dataset, on dcpl: when `compress`, byte shuffle
 * and deflate at UK_H5_DEFLATE_LEVEL (docs/formats.md has the measurement
 * that chose it); always the Fletcher-32 checksum, last, so that it covers
 * the bytes on disk.  UK_ERR_LIB naming `name` when this HDF5 has no deflate. */
#define UK_H5_DEFLATE_LEVEL 1
int uk_h5_set_filters(hid_t dcpl, int compress, const char *name, const char *file);
/* The most a chunk of `raw` bytes takes on disk after the filters (deflate
 * may grow incompressible data a little; a chunk it cannot shrink is stored
 * unfiltered but for the checksum). */
hsize_t uk_h5_chunk_bound(hsize_t raw);
/* Create dataset loc/name of `rank` dims and write buf (unless it has no elements).
 * *out_ds receives the open dataset when non-NULL (else it is closed). */
int uk_h5_dataset_write(hid_t loc, const char *name, hid_t filetype, hid_t memtype, int rank, const hsize_t *dims,
                        const void *buf, const char *file, hid_t *out_ds);

/* ---- reading ---- */

/* Open a file read-only (as a SWMR reader when it is still open for SWMR writing). */
int uk_h5_open_read(const char *path, const char *what, hid_t *out);
/* Root attributes: `format` is f1 or f2 (f2 may be NULL), format_version readable by this build. */
int uk_h5_check_format(hid_t file, const char *path, const char *what, const char *f1, const char *f2);
/* A string attribute or scalar string dataset (fixed or variable length) into *out (malloc'ed). */
int uk_h5_read_string(hid_t obj, int is_attr, const char *what, const char *file, char **out);
int uk_h5_attr_read_string(hid_t obj, const char *name, const char *where, const char *file, char **out);
int uk_h5_attr_read_number(hid_t obj, const char *name, hid_t memtype, void *out, const char *where,
                           const char *file);
/* Open dataset loc/name and check its class and shape: rank `rank`, dims[i]
 * equal to want[i] unless want[i] == 0 (then any; the size goes to got[i]). */
int uk_h5_dataset_open_checked(hid_t loc, const char *name, const char *where, H5T_class_t cls, int rank,
                               const hsize_t *want, hsize_t *got, const char *file, hid_t *out);
/* UK_ERR_INPUT when dataset ds stores fewer bytes than its shape needs (an
 * unfiltered chunk or compact data shorter than it should be: libhdf5 would
 * read past its buffer); `what` names it. */
int uk_h5_storage_check(hid_t ds, const char *what, const char *file);
int uk_h5_dataset_read_all(hid_t ds, hid_t memtype, void *buf, hsize_t count, const char *what, const char *file);

/* ---- case groups (uk_h5io_case.c) ---- */

/* /mesh, /roof and /scene into an open file (mesh and roof may be NULL). */
int uk_h5_write_case(hid_t file, const uk_mesh *mesh, const uk_roof *roof, const char *scene_text,
                     const char *scene_file, const char *path);

/* ---- the applied excitation (uk_h5io_excitation.c) ---- */

/* Check and write components as group `UK_H5IO_EXCITATION` under loc (n == 0:
 * nothing); `where` names that group in messages ("/excitation"). */
int uk_h5_excitation_write(hid_t loc, const char *where, const uk_h5io_excitation *c, size_t n, const char *path);
/* Read the group under loc, if present (else out->n = 0). */
int uk_h5_excitation_read(hid_t loc, const char *where, const char *path, uk_h5io_excitation_list *out);

/* ---- the checkpoint (uk_h5io_checkpoint.c) ---- */

/* /checkpoint/state uint8 [2, slot_bytes], allocated now (before SWMR writing starts). */
int uk_h5_checkpoint_create(hid_t file, size_t slot_bytes, const char *path, hid_t *out);
/* Overwrite slot 0 or 1 with slot_bytes of data (no flush). */
int uk_h5_checkpoint_write(hid_t ds, size_t slot_bytes, int slot, const void *data, const char *path);

/* ---- time series (uk_h5io_series.c) ---- */

/* A series being written: /results/<name>, float64 [T, dims...], extendible along T. */
typedef struct {
    char name[UK_H5_SERIES_NAME_MAX + 1];
    hid_t ds;
    hid_t mspace;                       /* memory space of one record */
    int rank;                           /* per-record rank */
    hsize_t dims[UK_H5IO_MAX_RANK + 1]; /* full dims [T, ...] */
} uk_h5_series_w;

/* A series being read. */
typedef struct {
    char *name;
    char *unit;
    hid_t ds;
    int rank; /* per-record */
    hsize_t dims[UK_H5IO_MAX_RANK + 1];
    size_t count; /* values per record */
    int float32;  /* stored as 4-byte floats */
} uk_h5_series_r;

/* 1..63 characters of [A-Za-z0-9_.-], not "time". */
int uk_h5_series_name_ok(const char *name);
/* Bytes of one record of `decl` in the file (4 or 8 per value), and the
 * records one chunk of it holds. */
hsize_t uk_h5_series_record_bytes(const uk_h5io_series *decl);
hsize_t uk_h5_series_chunk_records(hsize_t record_bytes);
/* Records of at least this many bytes are compressed, one record per chunk. */
#define UK_H5_SERIES_COMPRESS_MIN 4096
/* Create the extendible [0, dims...] dataset of `decl` under group g
 * (float64, or float32 when decl->float32). */
int uk_h5_series_create(hid_t g, const uk_h5io_series *decl, const char *path, uk_h5_series_w *s);
void uk_h5_series_release(uk_h5_series_w *s);
/* Extend series s to records + 1 and write one record at index `records`. */
int uk_h5_series_append(uk_h5_series_w *s, size_t records, const double *data, const char *path);
/* Shrink series s back to `records` records. */
int uk_h5_series_truncate(uk_h5_series_w *s, size_t records, const char *path);

int uk_h5_series_open(hid_t g, const char *name, const char *path, uk_h5_series_r *s);
void uk_h5_series_close(uk_h5_series_r *s);
/* Record k (< records, the file's complete records) of s into out[0..n-1]; n must be s->count. */
int uk_h5_series_read(const uk_h5_series_r *s, size_t records, const char *path, size_t k, double *out, size_t n);

#endif
