/* uk_h5io_results — results files: creation with the case, the pore springs
 * and every series declared, one record per append (SWMR, flushed), and the
 * reader (also of a file still being written or left by a crash). */
#include "uk_h5io_impl.h"

#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "uk_error.h"

/* ---- the roof's pore springs: /roof/bonds ---- */

static int bonds_check(const uk_h5io_bonds *b, const uk_roof *roof, const char *path)
{
    UK_CHECK(roof != NULL, UK_ERR_INPUT, "%s: pore springs given without a roof", path);
    UK_CHECK(b->n == 0 || (b->pairs && b->rest_length), UK_ERR_INPUT, "%s: %zu pore springs given without their "
             "particle pairs or rest lengths", path, b->n);
    for (size_t i = 0; i < b->n; i++) {
        const int32_t a = b->pairs[2 * i], c = b->pairs[2 * i + 1];
        UK_CHECK(a >= 0 && c >= 0 && (size_t)a < roof->n && (size_t)c < roof->n && a != c, UK_ERR_INPUT,
                 "%s: pore spring %zu joins particles %d and %d, the roof has %zu", path, i, (int)a, (int)c, roof->n);
        UK_CHECK(isfinite(b->rest_length[i]) && b->rest_length[i] > 0, UK_ERR_INPUT,
                 "%s: pore spring %zu has rest length %g m, expected > 0", path, i, b->rest_length[i]);
    }
    return UK_OK;
}

/* /roof/bonds/pairs int32 [B, 2] and /roof/bonds/rest_length float64 [B] (m); /roof exists. */
static int bonds_write(hid_t file, const uk_h5io_bonds *b, const char *path)
{
    int status = UK_OK;
    hid_t g = -1, ds = -1;
    hsize_t d2[2] = {b->n, 2}, d1[1] = {b->n};
    H5_CHECK_GOTO((g = uk_h5_group_create(file, "roof/bonds")) >= 0, UK_ERR_IO,
                  "%s: cannot create group /roof/bonds", path);
    UK_CALL_GOTO(uk_h5_dataset_write(g, "pairs", H5T_STD_I32LE, H5T_NATIVE_INT32, 2, d2, b->pairs, path, NULL));
    UK_CALL_GOTO(uk_h5_dataset_write(g, "rest_length", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, 1, d1, b->rest_length,
                                     path, &ds));
    UK_CALL_GOTO(uk_h5_attr_write_string(ds, "unit", "m", path));
cleanup:
    uk_h5_close(ds);
    uk_h5_close(g);
    return status;
}

/* The reader's copy of /roof/bonds (absent: has = 0). */
typedef struct {
    int has;
    uk_h5io_bonds view;
    int32_t *pairs;
    double *rest_length;
} bonds_r;

static int bonds_read(hid_t file, const char *path, bonds_r *out)
{
    int status = UK_OK;
    hid_t g = -1, ds = -1;
    htri_t ex = H5Lexists(file, "roof", H5P_DEFAULT);
    H5_CHECK_GOTO(ex >= 0, UK_ERR_INPUT, "%s: cannot look up /roof", path);
    if (ex > 0) ex = H5Lexists(file, "roof/bonds", H5P_DEFAULT);
    H5_CHECK_GOTO(ex >= 0, UK_ERR_INPUT, "%s: cannot look up /roof/bonds", path);
    if (ex == 0) return UK_OK;
    hsize_t wp[2] = {0, 3}, dp[2], w2[2] = {0, 2}, db[2];
    H5_CHECK_GOTO((g = H5Gopen2(file, "roof", H5P_DEFAULT)) >= 0, UK_ERR_INPUT, "%s: cannot open /roof", path);
    UK_CALL_GOTO(uk_h5_dataset_open_checked(g, "positions", "/roof", H5T_FLOAT, 2, wp, dp, path, &ds));
    uk_h5_close(ds);
    ds = -1;
    uk_h5_close(g);
    H5_CHECK_GOTO((g = H5Gopen2(file, "roof/bonds", H5P_DEFAULT)) >= 0, UK_ERR_INPUT, "%s: cannot open /roof/bonds",
                  path);
    UK_CALL_GOTO(uk_h5_dataset_open_checked(g, "pairs", "/roof/bonds", H5T_INTEGER, 2, w2, db, path, &ds));
    const size_t n = (size_t)db[0];
    UK_CHECK_GOTO((out->pairs = malloc((2 * n + 1) * sizeof *out->pairs)) &&
                      (out->rest_length = malloc((n + 1) * sizeof *out->rest_length)),
                  UK_ERR_NOMEM, "out of memory");
    UK_CALL_GOTO(uk_h5_dataset_read_all(ds, H5T_NATIVE_INT32, out->pairs, 2 * n, "/roof/bonds/pairs", path));
    uk_h5_close(ds);
    ds = -1;
    hsize_t w1[1] = {n};
    UK_CALL_GOTO(uk_h5_dataset_open_checked(g, "rest_length", "/roof/bonds", H5T_FLOAT, 1, w1, NULL, path, &ds));
    UK_CALL_GOTO(uk_h5_dataset_read_all(ds, H5T_NATIVE_DOUBLE, out->rest_length, n, "/roof/bonds/rest_length", path));
    for (size_t i = 0; i < 2 * n; i++)
        UK_CHECK_GOTO(out->pairs[i] >= 0 && (hsize_t)out->pairs[i] < dp[0], UK_ERR_INPUT,
                      "%s: /roof/bonds/pairs[%zu][%zu] = %d is not a particle index (0..%llu)", path, i / 2, i % 2,
                      (int)out->pairs[i], (unsigned long long)dp[0] - 1);
    out->has = 1;
    out->view = (uk_h5io_bonds){n, out->pairs, out->rest_length};
cleanup:
    uk_h5_close(ds);
    uk_h5_close(g);
    return status;
}

/* ---- writing ---- */

struct uk_h5io_results {
    char *path;
    hid_t file;
    uk_h5_series_w time;
    uk_h5_series_w *s;
    size_t n_series;
    size_t records;
    double last_t;
    int swmr;       /* 1 when the file is in SWMR-write mode */
    hsize_t spare;  /* bytes one record can add to the file at most (reserved before each) */
    hid_t checkpoint;         /* /checkpoint/state, or -1 */
    size_t checkpoint_bytes;  /* bytes of one of its slots */
};

/* Reserve `spare` bytes past the file's end before a record is written, so
 * that a full disk fails here, with the file as the last flush left it,
 * rather than half-way through the record's writes (a record counted with
 * zeros, or a file whose end was never written). */
static int reserve_space(uk_h5io_results *res, const char *what)
{
    hsize_t size = 0;
    void *handle = NULL;
    if (H5Fget_filesize(res->file, &size) < 0 || H5Fget_vfd_handle(res->file, H5P_DEFAULT, &handle) < 0 || !handle)
        return H5_FAIL(UK_ERR_IO, "%s: cannot find the size of the file", res->path);
    int e = posix_fallocate(*(int *)handle, 0, (off_t)(size + res->spare));
    if (e == 0 || e == EINVAL || e == EOPNOTSUPP) return UK_OK; /* a file system that cannot reserve: write as before */
    if (res->records == 0) return UK_ERROR(UK_ERR_IO, "%s: cannot write %s: %s", res->path, what, strerror(e));
    return UK_ERROR(UK_ERR_IO, "%s: cannot write %s: %s (the file keeps the %zu records before it)", res->path, what,
                    strerror(e), res->records);
}

/* The most one record adds: a new chunk per series (its filtered size at
 * most uk_h5_chunk_bound of its raw bytes: a partly filled chunk is
 * compressed again and may move to the file's end at each flush) and its
 * index entries, plus the file's own metadata. */
static hsize_t record_spare(const uk_h5io_series *series, size_t n_series)
{
    const uk_h5io_series time = {"time", 0, {0}, "s", NULL, 0};
    hsize_t per = uk_h5_series_record_bytes(&time);
    hsize_t spare = 2 * uk_h5_chunk_bound(per * uk_h5_series_chunk_records(per)) + 4096; /* time, superblock, groups */
    for (size_t i = 0; i < n_series; i++) {
        per = uk_h5_series_record_bytes(&series[i]);
        spare += uk_h5_chunk_bound(per * uk_h5_series_chunk_records(per)) + 4096;
    }
    return spare;
}

int uk_h5io_results_create(const char *path, const uk_h5io_results_info *info,
                           const uk_h5io_series *series, size_t n_series, uk_h5io_results **out)
{
    int status = UK_OK;
    uk_h5io_results *res = NULL;
    hid_t fapl = -1, g = -1;
    int created = 0;
    uk_h5_quiet();
    UK_CHECK(out != NULL, UK_ERR_INPUT, "uk_h5io_results_create: no output pointer");
    *out = NULL;
    UK_CHECK(path && *path, UK_ERR_INPUT, "uk_h5io_results_create: no file name given");
    UK_CHECK(n_series == 0 || series != NULL, UK_ERR_INPUT, "uk_h5io_results_create: no series given");
    for (size_t i = 0; i < n_series; i++) {
        UK_CHECK(uk_h5_series_name_ok(series[i].name), UK_ERR_INPUT,
                 "%s: series name '%s' must be 1..%d characters of [A-Za-z0-9_.-] and not 'time'", path,
                 series[i].name ? series[i].name : "(null)", UK_H5_SERIES_NAME_MAX);
        UK_CHECK(series[i].rank >= 0 && series[i].rank <= UK_H5IO_MAX_RANK, UK_ERR_INPUT,
                 "%s: series '%s' has rank %d, expected 0..%d", path, series[i].name, series[i].rank,
                 UK_H5IO_MAX_RANK);
        for (size_t j = 0; j < i; j++)
            UK_CHECK(strcmp(series[i].name, series[j].name) != 0, UK_ERR_INPUT,
                     "%s: series '%s' is declared twice", path, series[i].name);
    }
    if (info && info->bonds) UK_CALL(bonds_check(info->bonds, info->roof, path));
    UK_CHECK_GOTO(res = calloc(1, sizeof *res), UK_ERR_NOMEM, "out of memory");
    res->file = res->checkpoint = -1;
    res->time.ds = res->time.mspace = -1;
    UK_CHECK_GOTO(res->path = uk_h5_strdup(path), UK_ERR_NOMEM, "out of memory");
    UK_CHECK_GOTO(res->s = calloc(n_series ? n_series : 1, sizeof *res->s), UK_ERR_NOMEM, "out of memory");
    for (size_t i = 0; i < n_series; i++) res->s[i].ds = res->s[i].mspace = -1;

    /* SWMR needs the latest file format */
    H5_CHECK_GOTO((fapl = uk_h5_fapl(1)) >= 0, UK_ERR_LIB, "%s: cannot make file access properties", path);
    H5_CHECK_GOTO((res->file = uk_h5_file_create(path, fapl)) >= 0, UK_ERR_IO,
                  "cannot create results file %s", path);
    created = 1;
    res->spare = record_spare(series, n_series);
    UK_CALL_GOTO(uk_h5_attr_write_string(res->file, "format", UK_H5_RESULTS_FORMAT, path));
    UK_CALL_GOTO(uk_h5_attr_write_int(res->file, "format_version", UK_H5_RESULTS_FORMAT_VERSION, path));
    UK_CALL_GOTO(uk_h5_attr_write_string(res->file, "case_file", info ? info->case_file : NULL, path));
    UK_CALL_GOTO(uk_h5_write_case(res->file, info ? info->mesh : NULL, info ? info->roof : NULL,
                                  info ? info->scene_text : NULL, info ? info->scene_file : NULL, path));
    if (info && info->bonds) UK_CALL_GOTO(bonds_write(res->file, info->bonds, path));
    H5_CHECK_GOTO((g = uk_h5_group_create(res->file, "results")) >= 0,
                  UK_ERR_IO, "%s: cannot create group /results", path);
    if (info && info->time_step > 0.0) UK_CALL_GOTO(uk_h5_attr_write_double(g, "time_step", info->time_step, path));
    if (info && info->roof_time_step > 0.0)
        UK_CALL_GOTO(uk_h5_attr_write_double(g, "roof_time_step", info->roof_time_step, path));
    if (info)
        UK_CALL_GOTO(uk_h5_excitation_write(g, "/results/" UK_H5IO_EXCITATION, info->excitation, info->n_excitation,
                                            path));
    const uk_h5io_series time = {"time", 0, {0}, "s", "time of each record", 0}; /* float64 always */
    UK_CALL_GOTO(uk_h5_series_create(g, &time, path, &res->time));
    for (size_t i = 0; i < n_series; i++) {
        res->n_series = i + 1; /* so close releases a half-made series too */
        UK_CALL_GOTO(uk_h5_series_create(g, &series[i], path, &res->s[i]));
    }
    uk_h5_close(g);
    g = -1;
    if (info && info->checkpoint_bytes > 0) {
        UK_CALL_GOTO(uk_h5_checkpoint_create(res->file, info->checkpoint_bytes, path, &res->checkpoint));
        res->checkpoint_bytes = info->checkpoint_bytes;
    }
    /* From here on the file stays consistent on disk between flushes. */
    if (H5Fstart_swmr_write(res->file) >= 0) {
        res->swmr = 1;
    } else {
        H5Eclear2(H5E_DEFAULT); /* plain flushes per record still keep what was written */
        H5_CHECK_GOTO(H5Fflush(res->file, H5F_SCOPE_GLOBAL) >= 0, UK_ERR_IO, "%s: cannot flush", path);
    }
    UK_CALL_GOTO(reserve_space(res, "its first record"));
    *out = res;
    res = NULL;
cleanup:
    uk_h5_close(g);
    uk_h5_close(fapl);
    if (res) {
        uk_error_saved why; /* the close of a half-made file fails too: keep the first reason */
        uk_error_save(&why);
        uk_h5io_results_close(&res);
        uk_error_restore(&why);
        if (created) remove(path); /* no half-written file stays behind */
    }
    return status;
}

int uk_h5io_results_append(uk_h5io_results *res, double t, const double *const *data)
{
    UK_CHECK(res != NULL, UK_ERR_INPUT, "uk_h5io_results_append: no results file");
    uk_h5_quiet();
    UK_CHECK(isfinite(t), UK_ERR_NUMERIC, "%s: record time %g is not finite", res->path, t);
    UK_CHECK(res->records == 0 || t > res->last_t, UK_ERR_INPUT,
             "%s: record time %.17g s is not after the previous record's %.17g s", res->path, t, res->last_t);
    UK_CHECK(res->n_series == 0 || data != NULL, UK_ERR_INPUT, "%s: no record data given", res->path);
    for (size_t i = 0; i < res->n_series; i++)
        UK_CHECK(data[i] != NULL, UK_ERR_INPUT, "%s: no data for series '%s'", res->path, res->s[i].name);
    char what[48];
    snprintf(what, sizeof what, "record %zu", res->records);
    UK_CALL(reserve_space(res, what));
    /* All or nothing: the series' values of the record are flushed first,
     * time's last, in a flush of its own.  Readers count the shortest length,
     * so the record counts only once time holds it, after every value of it
     * reached the file; a failed write (EIO, a full disk) in either flush
     * undoes the extensions, so that no later flush (the close) counts a
     * record whose values never reached the disk (tests/test_write_error.c). */
    int status = UK_OK;
    for (size_t i = 0; i < res->n_series; i++)
        UK_CALL_GOTO(uk_h5_series_append(&res->s[i], res->records, data[i], res->path));
    H5_CHECK_GOTO(H5Fflush(res->file, H5F_SCOPE_GLOBAL) >= 0, UK_ERR_IO,
                  "%s: cannot flush record %zu (the file keeps the %zu records before it)", res->path, res->records,
                  res->records);
    UK_CALL_GOTO(uk_h5_series_append(&res->time, res->records, &t, res->path));
    H5_CHECK_GOTO(H5Fflush(res->file, H5F_SCOPE_GLOBAL) >= 0, UK_ERR_IO,
                  "%s: cannot flush record %zu (the file keeps the %zu records before it)", res->path, res->records,
                  res->records);
    res->records++;
    res->last_t = t;
    return UK_OK;
cleanup:
    {
        uk_error_saved why; /* the undo may fail too (a dead disk): keep the first reason */
        uk_error_save(&why);
        uk_h5_series_truncate(&res->time, res->records, res->path); /* each a no-op if not extended */
        for (size_t i = 0; i < res->n_series; i++) uk_h5_series_truncate(&res->s[i], res->records, res->path);
        uk_error_restore(&why);
    }
    return status;
}

size_t uk_h5io_results_records(const uk_h5io_results *res)
{
    return res ? res->records : 0;
}

int uk_h5io_results_rename(uk_h5io_results *res, const char *path)
{
    UK_CHECK(res != NULL && path, UK_ERR_INPUT, "uk_h5io_results_rename: no results file or name");
    char *copy = uk_h5_strdup(path);
    UK_CHECK(copy, UK_ERR_NOMEM, "out of memory");
    if (rename(res->path, path) != 0) {
        free(copy);
        return UK_ERROR(UK_ERR_IO, "%s: cannot rename it to %s: %s", res->path, path, strerror(errno));
    }
    free(res->path);
    res->path = copy;
    return UK_OK;
}

int uk_h5io_results_checkpoint(uk_h5io_results *res, int slot, const void *data)
{
    UK_CHECK(res != NULL && res->checkpoint >= 0 && (slot == 0 || slot == 1) && data, UK_ERR_INPUT,
             "uk_h5io_results_checkpoint: no checkpoint in this file, or no slot %d", slot);
    uk_h5_quiet();
    UK_CALL(uk_h5_checkpoint_write(res->checkpoint, res->checkpoint_bytes, slot, data, res->path));
    if (H5Fflush(res->file, H5F_SCOPE_GLOBAL) < 0)
        return H5_FAIL(UK_ERR_IO, "%s: cannot flush the checkpoint", res->path);
    return UK_OK;
}

int uk_h5io_results_close(uk_h5io_results **res)
{
    int status = UK_OK;
    if (!res || !*res) return UK_OK;
    uk_h5io_results *r = *res;
    uk_h5_quiet();
    for (size_t i = 0; i < r->n_series; i++) uk_h5_series_release(&r->s[i]);
    uk_h5_series_release(&r->time);
    uk_h5_close(r->checkpoint);
    if (r->file >= 0 && H5Fclose(r->file) < 0)
        status = H5_FAIL(UK_ERR_IO, "%s: cannot close the results file", r->path);
    free(r->s);
    free(r->path);
    free(r);
    *res = NULL;
    return status;
}

/* ---- reading ---- */

struct uk_h5io_reader {
    char *path;
    hid_t file;
    uk_h5_series_r time;
    uk_h5_series_r *s;
    size_t n_series, cap;
    size_t records;
    bonds_r bonds;
    uk_h5io_excitation_list excitation;
    double time_step, roof_time_step; /* s, 0 when not recorded */
};

typedef struct {
    uk_h5io_reader *rd;
    hid_t g;
    int status;
} iter_ctx;

static herr_t reader_iter_cb(hid_t g, const char *name, const H5L_info_t *info, void *data)
{
    iter_ctx *c = data;
    uk_h5io_reader *rd = c->rd;
    (void)info;
    if (strcmp(name, "time") == 0 || strcmp(name, UK_H5IO_EXCITATION) == 0) return 0; /* not series */
    if (rd->n_series == rd->cap) {
        size_t cap = rd->cap ? 2 * rd->cap : 8;
        uk_h5_series_r *s = realloc(rd->s, cap * sizeof *s);
        if (!s) {
            c->status = UK_ERROR(UK_ERR_NOMEM, "out of memory");
            return -1;
        }
        rd->s = s;
        rd->cap = cap;
    }
    uk_h5_series_r *s = &rd->s[rd->n_series];
    memset(s, 0, sizeof *s);
    c->status = uk_h5_series_open(g, name, rd->path, s);
    rd->n_series++; /* released by close even when open failed half-way */
    return c->status == UK_OK ? 0 : -1;
}

int uk_h5io_reader_open(const char *path, uk_h5io_reader **out)
{
    int status = UK_OK;
    uk_h5io_reader *rd = NULL;
    hid_t g = -1;
    uk_h5_quiet();
    UK_CHECK(out != NULL, UK_ERR_INPUT, "uk_h5io_reader_open: no output pointer");
    *out = NULL;
    UK_CHECK(path && *path, UK_ERR_INPUT, "uk_h5io_reader_open: no file name given");
    UK_CHECK_GOTO(rd = calloc(1, sizeof *rd), UK_ERR_NOMEM, "out of memory");
    rd->file = -1;
    rd->time.ds = -1;
    UK_CHECK_GOTO(rd->path = uk_h5_strdup(path), UK_ERR_NOMEM, "out of memory");
    UK_CALL_GOTO(uk_h5_open_read(path, "results file", &rd->file));
    UK_CALL_GOTO(uk_h5_check_format(rd->file, path, "results file", UK_H5_RESULTS_FORMAT, NULL));
    htri_t ex = H5Lexists(rd->file, "results", H5P_DEFAULT);
    UK_CHECK_GOTO(ex > 0, UK_ERR_INPUT, "%s: has no /results group", path);
    H5_CHECK_GOTO((g = H5Gopen2(rd->file, "results", H5P_DEFAULT)) >= 0, UK_ERR_INPUT,
                  "%s: cannot open /results", path);
    ex = H5Lexists(g, "time", H5P_DEFAULT);
    UK_CHECK_GOTO(ex > 0, UK_ERR_INPUT, "%s: dataset /results/time is missing", path);
    UK_CALL_GOTO(uk_h5_series_open(g, "time", path, &rd->time));
    UK_CHECK_GOTO(rd->time.rank == 0, UK_ERR_INPUT, "%s: /results/time should have shape [T]", path);
    const char *steps[2] = {"time_step", "roof_time_step"};
    double *step_out[2] = {&rd->time_step, &rd->roof_time_step};
    for (int k = 0; k < 2; k++)
        if (H5Aexists(g, steps[k]) > 0)
            UK_CALL_GOTO(uk_h5_attr_read_number(g, steps[k], H5T_NATIVE_DOUBLE, step_out[k], "/results", path));
    iter_ctx c = {rd, g, UK_OK};
    hsize_t idx = 0;
    herr_t rc = H5Literate(g, H5_INDEX_NAME, H5_ITER_INC, &idx, reader_iter_cb, &c);
    if (c.status != UK_OK) {
        status = c.status;
        goto cleanup;
    }
    H5_CHECK_GOTO(rc >= 0, UK_ERR_INPUT, "%s: cannot list /results", path);
    UK_CALL_GOTO(bonds_read(rd->file, path, &rd->bonds));
    UK_CALL_GOTO(uk_h5_excitation_read(g, "/results/" UK_H5IO_EXCITATION, path, &rd->excitation));
    rd->records = (size_t)rd->time.dims[0];
    for (size_t i = 0; i < rd->n_series; i++)
        if ((size_t)rd->s[i].dims[0] < rd->records) rd->records = (size_t)rd->s[i].dims[0];
    *out = rd;
    rd = NULL;
cleanup:
    uk_h5_close(g);
    uk_h5io_reader_close(&rd);
    return status;
}

double uk_h5io_reader_time_step(const uk_h5io_reader *reader) { return reader->time_step; }
double uk_h5io_reader_roof_time_step(const uk_h5io_reader *reader) { return reader->roof_time_step; }

void uk_h5io_reader_close(uk_h5io_reader **reader)
{
    if (!reader || !*reader) return;
    uk_h5io_reader *rd = *reader;
    for (size_t i = 0; i < rd->n_series; i++) uk_h5_series_close(&rd->s[i]);
    uk_h5_series_close(&rd->time);
    free(rd->s);
    free(rd->bonds.pairs);
    free(rd->bonds.rest_length);
    uk_h5io_excitation_list_free(&rd->excitation);
    if (rd->file >= 0) {
        H5Fclose(rd->file); /* read-only: nothing to lose if it fails */
        H5Eclear2(H5E_DEFAULT);
    }
    free(rd->path);
    free(rd);
    *reader = NULL;
}

size_t uk_h5io_reader_records(const uk_h5io_reader *reader)
{
    return reader ? reader->records : 0;
}

size_t uk_h5io_reader_series_count(const uk_h5io_reader *reader)
{
    return reader ? reader->n_series : 0;
}

const char *uk_h5io_reader_series_name(const uk_h5io_reader *reader, size_t i)
{
    return reader && i < reader->n_series ? reader->s[i].name : NULL;
}

static const uk_h5_series_r *find_series(const uk_h5io_reader *rd, const char *name)
{
    if (!rd || !name) return NULL;
    if (strcmp(name, "time") == 0) return &rd->time;
    for (size_t i = 0; i < rd->n_series; i++)
        if (strcmp(rd->s[i].name, name) == 0) return &rd->s[i];
    return NULL;
}

static int no_series(const uk_h5io_reader *rd, const char *name)
{
    char list[1024];
    size_t len = 0;
    list[0] = '\0';
    for (size_t i = 0; i < rd->n_series && len < sizeof list; i++) {
        int w = snprintf(list + len, sizeof list - len, "%s%s", i ? ", " : "", rd->s[i].name);
        if (w < 0) break;
        len += (size_t)w;
    }
    return UK_ERROR(UK_ERR_INPUT, "%s: no series '%s' in /results (has: %s)", rd->path, name ? name : "(null)",
                    rd->n_series ? list : "none");
}

int uk_h5io_reader_shape(const uk_h5io_reader *reader, const char *name, int *rank,
                         size_t dims[UK_H5IO_MAX_RANK], size_t *count)
{
    UK_CHECK(reader != NULL, UK_ERR_INPUT, "uk_h5io_reader_shape: no reader");
    const uk_h5_series_r *s = find_series(reader, name);
    if (!s) return no_series(reader, name);
    if (rank) *rank = s->rank;
    if (dims)
        for (int i = 0; i < UK_H5IO_MAX_RANK; i++) dims[i] = i < s->rank ? (size_t)s->dims[i + 1] : 0;
    if (count) *count = s->count;
    return UK_OK;
}

const char *uk_h5io_reader_unit(const uk_h5io_reader *reader, const char *name)
{
    const uk_h5_series_r *s = find_series(reader, name);
    return s ? s->unit : NULL;
}


int uk_h5io_reader_float32(const uk_h5io_reader *reader, const char *name)
{
    const uk_h5_series_r *s = find_series(reader, name);
    return s ? s->float32 : 0;
}

int uk_h5io_reader_time(const uk_h5io_reader *reader, size_t k, double *t)
{
    UK_CHECK(reader != NULL && t != NULL, UK_ERR_INPUT, "uk_h5io_reader_time: no reader or output");
    return uk_h5_series_read(&reader->time, reader->records, reader->path, k, t, 1);
}

int uk_h5io_reader_read(const uk_h5io_reader *reader, const char *name, size_t k, double *out, size_t n)
{
    UK_CHECK(reader != NULL, UK_ERR_INPUT, "uk_h5io_reader_read: no reader");
    const uk_h5_series_r *s = find_series(reader, name);
    if (!s) return no_series(reader, name);
    return uk_h5_series_read(s, reader->records, reader->path, k, out, n);
}

const uk_h5io_bonds *uk_h5io_reader_bonds(const uk_h5io_reader *reader)
{
    return reader && reader->bonds.has ? &reader->bonds.view : NULL;
}

size_t uk_h5io_reader_excitation_count(const uk_h5io_reader *reader)
{
    return reader ? reader->excitation.n : 0;
}

const uk_h5io_excitation *uk_h5io_reader_excitation(const uk_h5io_reader *reader, size_t i)
{
    return reader && i < reader->excitation.n ? &reader->excitation.c[i] : NULL;
}
