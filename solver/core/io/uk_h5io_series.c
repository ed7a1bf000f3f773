/* uk_h5io_series — one time series of a results file: /results/<name>,
 * float64 or float32 [T, dims...], chunked (shuffle, deflate, Fletcher-32) and
 * extendible along T; attributes `unit` and `description`.  The writer extends it by one record per append, the reader
 * reads one record at a time. */
#include "uk_h5io_impl.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "uk_error.h"

/* ---- writing ---- */

int uk_h5_series_name_ok(const char *name)
{
    size_t n = name ? strlen(name) : 0;
    if (n == 0 || n > UK_H5_SERIES_NAME_MAX) return 0;
    for (size_t i = 0; i < n; i++) {
        char c = name[i];
        if (!((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' ||
              c == '.' || c == '-'))
            return 0;
    }
    return strcmp(name, "time") != 0;
}

hsize_t uk_h5_series_record_bytes(const uk_h5io_series *decl)
{
    hsize_t per = decl->float32 ? 4 : 8;
    for (int i = 0; i < decl->rank; i++) per *= decl->dims[i];
    return per;
}

hsize_t uk_h5_series_chunk_records(hsize_t record_bytes)
{
    /* A record of 4 KiB or more (fields on nodes, particles, springs) is one
     * compressed chunk, written once.  Smaller records share chunks of about
     * 64 KiB (at most 1024 records), not compressed: a partly filled chunk is
     * written again at every flush, which costs nothing in place, but a
     * compressed one grows and moves to the file's end each time, leaving
     * holes (megabytes in the seed validation's 500 records). */
    if (record_bytes >= UK_H5_SERIES_COMPRESS_MIN) return 1;
    hsize_t k = record_bytes > 0 ? 65536 / record_bytes : 1;
    return k < 1 ? 1 : (k > 1024 ? 1024 : k);
}

int uk_h5_series_create(hid_t g, const uk_h5io_series *decl, const char *path, uk_h5_series_w *s)
{
    int status = UK_OK;
    hid_t space = -1, dcpl = -1;
    hsize_t cur[UK_H5IO_MAX_RANK + 1], max[UK_H5IO_MAX_RANK + 1], chunk[UK_H5IO_MAX_RANK + 1];
    const char *name = decl->name;
    const int rank = decl->rank;
    snprintf(s->name, sizeof s->name, "%s", name);
    s->ds = s->mspace = -1;
    s->rank = rank;
    cur[0] = 0;
    max[0] = H5S_UNLIMITED;
    for (int i = 0; i < rank; i++) cur[i + 1] = max[i + 1] = chunk[i + 1] = decl->dims[i];
    const hsize_t bytes = uk_h5_series_record_bytes(decl);
    UK_CHECK_GOTO(bytes > 0, UK_ERR_INPUT, "%s: series '%s' has an empty record shape", path, name);
    chunk[0] = uk_h5_series_chunk_records(bytes);
    for (int i = 0; i <= rank; i++) s->dims[i] = cur[i];
    H5_CHECK_GOTO((space = H5Screate_simple(rank + 1, cur, max)) >= 0, UK_ERR_LIB,
                  "%s: cannot make a dataspace for series '%s'", path, name);
    /* compressed, with Fletcher-32 per chunk: a damaged record fails to read instead of reading wrong */
    H5_CHECK_GOTO((dcpl = uk_h5_dcpl()) >= 0 && H5Pset_chunk(dcpl, rank + 1, chunk) >= 0,
                  UK_ERR_LIB, "%s: cannot set chunking of series '%s'", path, name);
    UK_CALL_GOTO(uk_h5_set_filters(dcpl, bytes >= UK_H5_SERIES_COMPRESS_MIN, name, path));
    H5_CHECK_GOTO((s->ds = H5Dcreate2(g, name, decl->float32 ? H5T_IEEE_F32LE : H5T_IEEE_F64LE, space, H5P_DEFAULT,
                                      dcpl, H5P_DEFAULT)) >= 0,
                  UK_ERR_IO, "%s: cannot create series /results/%s", path, name);
    UK_CALL_GOTO(uk_h5_attr_write_string(s->ds, "unit", decl->unit, path));
    UK_CALL_GOTO(uk_h5_attr_write_string(s->ds, "description", decl->description, path));
    if (rank == 0)
        s->mspace = H5Screate(H5S_SCALAR);
    else
        s->mspace = H5Screate_simple(rank, cur + 1, NULL);
    H5_CHECK_GOTO(s->mspace >= 0, UK_ERR_LIB, "%s: cannot make a dataspace for series '%s'", path, name);
cleanup:
    uk_h5_close(dcpl);
    uk_h5_close(space);
    return status;
}

void uk_h5_series_release(uk_h5_series_w *s)
{
    uk_h5_close(s->mspace);
    uk_h5_close(s->ds);
    s->mspace = s->ds = -1;
}

/* Extend series s to records + 1 and write one record at index `records`. */
int uk_h5_series_append(uk_h5_series_w *s, size_t records, const double *data, const char *path)
{
    int status = UK_OK;
    hid_t fspace = -1;
    hsize_t start[UK_H5IO_MAX_RANK + 1] = {0}, count[UK_H5IO_MAX_RANK + 1];
    s->dims[0] = (hsize_t)records + 1;
    H5_CHECK_GOTO(H5Dset_extent(s->ds, s->dims) >= 0, UK_ERR_IO, "%s: cannot extend series '%s'", path,
                  s->name);
    H5_CHECK_GOTO((fspace = H5Dget_space(s->ds)) >= 0, UK_ERR_IO, "%s: cannot extend series '%s'", path,
                  s->name);
    start[0] = (hsize_t)records;
    count[0] = 1;
    for (int i = 1; i <= s->rank; i++) count[i] = s->dims[i];
    H5_CHECK_GOTO(H5Sselect_hyperslab(fspace, H5S_SELECT_SET, start, NULL, count, NULL) >= 0, UK_ERR_LIB,
                  "%s: cannot select record %zu of series '%s'", path, records, s->name);
    H5_CHECK_GOTO(H5Dwrite(s->ds, H5T_NATIVE_DOUBLE, s->mspace, fspace, H5P_DEFAULT, data) >= 0, UK_ERR_IO,
                  "%s: cannot write record %zu of series '%s'", path, records, s->name);
cleanup:
    uk_h5_close(fspace);
    return status;
}

/* Shrink series s back to `records` (undoing an append whose record did not
 * reach the disk whole). */
int uk_h5_series_truncate(uk_h5_series_w *s, size_t records, const char *path)
{
    s->dims[0] = (hsize_t)records;
    if (H5Dset_extent(s->ds, s->dims) < 0)
        return H5_FAIL(UK_ERR_IO, "%s: cannot shrink series '%s' back to %zu records", path, s->name, records);
    return UK_OK;
}

/* ---- reading ---- */

void uk_h5_series_close(uk_h5_series_r *s)
{
    uk_h5_close(s->ds);
    s->ds = -1;
    free(s->name);
    free(s->unit);
    s->name = s->unit = NULL;
}

int uk_h5_series_open(hid_t g, const char *name, const char *path, uk_h5_series_r *s)
{
    int status = UK_OK;
    hid_t space = -1, type = -1;
    s->ds = -1;
    s->unit = NULL;
    UK_CHECK_GOTO(s->name = uk_h5_strdup(name), UK_ERR_NOMEM, "out of memory");
    H5_CHECK_GOTO((s->ds = H5Dopen2(g, name, H5P_DEFAULT)) >= 0, UK_ERR_INPUT,
                  "%s: cannot open /results/%s", path, name);
    {
        char what[UK_H5_SERIES_NAME_MAX + 16];
        snprintf(what, sizeof what, "/results/%s", name);
        UK_CALL_GOTO(uk_h5_storage_check(s->ds, what, path));
    }
    H5_CHECK_GOTO((space = H5Dget_space(s->ds)) >= 0 && (type = H5Dget_type(s->ds)) >= 0, UK_ERR_INPUT,
                  "%s: cannot read the shape of /results/%s", path, name);
    UK_CHECK_GOTO(H5Tget_class(type) == H5T_FLOAT, UK_ERR_INPUT, "%s: /results/%s is not floating-point",
                  path, name);
    s->float32 = H5Tget_size(type) <= 4;
    int nd = H5Sget_simple_extent_ndims(space);
    UK_CHECK_GOTO(nd >= 1 && nd <= UK_H5IO_MAX_RANK + 1, UK_ERR_INPUT,
                  "%s: /results/%s has rank %d, expected 1..%d", path, name, nd, UK_H5IO_MAX_RANK + 1);
    H5_CHECK_GOTO(H5Sget_simple_extent_dims(space, s->dims, NULL) >= 0, UK_ERR_INPUT,
                  "%s: cannot read the shape of /results/%s", path, name);
    s->rank = nd - 1;
    s->count = 1;
    for (int i = 1; i < nd; i++) s->count *= (size_t)s->dims[i];
    htri_t ex = H5Aexists(s->ds, "unit");
    if (ex > 0) {
        UK_CALL_GOTO(uk_h5_attr_read_string(s->ds, "unit", name, path, &s->unit));
    } else {
        H5Eclear2(H5E_DEFAULT);
        UK_CHECK_GOTO(s->unit = uk_h5_strdup(""), UK_ERR_NOMEM, "out of memory");
    }
cleanup:
    uk_h5_close(type);
    uk_h5_close(space);
    return status;
}

int uk_h5_series_read(const uk_h5_series_r *s, size_t records, const char *path, size_t k, double *out, size_t n)
{
    int status = UK_OK;
    hid_t fspace = -1, mspace = -1;
    uk_h5_quiet();
    UK_CHECK(k < records, UK_ERR_INPUT, "%s: record %zu asked for, the file has %zu (0..%zu)", path, k,
             records, records ? records - 1 : 0);
    UK_CHECK(out != NULL && n == s->count, UK_ERR_INPUT,
             "%s: series '%s' has %zu values per record, the buffer holds %zu", path, s->name, s->count, n);
    hsize_t start[UK_H5IO_MAX_RANK + 1] = {0}, count[UK_H5IO_MAX_RANK + 1];
    start[0] = (hsize_t)k;
    count[0] = 1;
    for (int i = 1; i <= s->rank; i++) count[i] = s->dims[i];
    hsize_t nn = (hsize_t)n;
    H5_CHECK_GOTO((fspace = H5Dget_space(s->ds)) >= 0, UK_ERR_INPUT, "%s: cannot read series '%s'", path,
                  s->name);
    H5_CHECK_GOTO(H5Sselect_hyperslab(fspace, H5S_SELECT_SET, start, NULL, count, NULL) >= 0, UK_ERR_LIB,
                  "%s: cannot select record %zu of '%s'", path, k, s->name);
    H5_CHECK_GOTO((mspace = H5Screate_simple(1, &nn, NULL)) >= 0, UK_ERR_LIB, "%s: cannot make a dataspace",
                  path);
    H5_CHECK_GOTO(H5Dread(s->ds, H5T_NATIVE_DOUBLE, mspace, fspace, H5P_DEFAULT, out) >= 0, UK_ERR_INPUT,
                  "%s: cannot read record %zu of series '%s'", path, k, s->name);
cleanup:
    uk_h5_close(mspace);
    uk_h5_close(fspace);
    return status;
}
