/* uk_h5io_hdf5 — the HDF5 adapter's basics: error translation, ids, string
 * types, attribute and dataset helpers, opening files for reading and checking
 * their format (uk_h5io_impl.h).
 *
 * Every HDF5 call is checked; HDF5's automatic error printing is off and its
 * error stack is turned into one uk_error message ("<what we were doing>
 * (HDF5: <innermost reason>)").
 */
#include "uk_h5io_impl.h"

#include <errno.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "uk_error.h"

/* ---- errors --------------------------------------------------------------- */

typedef struct {
    char last[512];
    int n;
} h5_walk;

static herr_t h5_walk_cb(unsigned n, const H5E_error2_t *err, void *data)
{
    h5_walk *w = data;
    (void)n;
    if (err && err->desc) snprintf(w->last, sizeof w->last, "%s", err->desc);
    w->n++;
    return 0;
}

int uk_h5_error(int code, const char *src, int line, const char *fmt, ...)
{
    char msg[1024];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    h5_walk w;
    memset(&w, 0, sizeof w);
    H5Ewalk2(H5E_DEFAULT, H5E_WALK_DOWNWARD, h5_walk_cb, &w);
    H5Eclear2(H5E_DEFAULT);
    /* the OS reason when HDF5 reports one ("..., error message = 'No such file or directory', ...") */
    const char *os = strstr(w.last, "error message = '");
    if (os) {
        os += strlen("error message = '");
        const char *end = strchr(os, '\'');
        int len = end ? (int)(end - os) : (int)strlen(os);
        return uk_error_set(code, src, line, "%s: %.*s", msg, len, os);
    }
    if (w.n > 0 && w.last[0]) return uk_error_set(code, src, line, "%s (HDF5: %s)", msg, w.last);
    return uk_error_set(code, src, line, "%s", msg);
}

typedef struct {
    const char *needle;
    int found;
} h5_find;

static herr_t h5_find_cb(unsigned n, const H5E_error2_t *err, void *data)
{
    h5_find *f = data;
    (void)n;
    if (err && err->desc && strstr(err->desc, f->needle)) f->found = 1;
    return 0;
}

/* 1 when a message on HDF5's error stack contains `needle`. */
static int h5_stack_has(const char *needle)
{
    h5_find f = {needle, 0};
    H5Ewalk2(H5E_DEFAULT, H5E_WALK_DOWNWARD, h5_find_cb, &f);
    return f.found;
}

/* Silence HDF5's own printing (per thread in a thread-safe HDF5). */
void uk_h5_quiet(void)
{
    /* No HDF5 exit handler: after an H5Fclose that failed (a full disk) the
     * handler closes that file again at exit and crashes.  Every file is
     * closed by its owner; H5dont_atexit works only before HDF5's first call,
     * which this is (every public function starts here). */
    static int first = 1;
    if (first) {
        first = 0;
        H5dont_atexit();
    }
    H5Eset_auto2(H5E_DEFAULT, NULL, NULL);
}

size_t uk_h5io_open_objects(void)
{
    ssize_t n = H5Fget_obj_count((hid_t)H5F_OBJ_ALL, H5F_OBJ_ALL);
    return n > 0 ? (size_t)n : 0;
}

void uk_h5io_keep_free_lists(void)
{
    uk_h5_quiet();
    H5set_free_list_limits(-1, -1, -1, -1, -1, -1); /* -1: no limit */
}

void uk_h5_close(hid_t id)
{
    if (id < 0) return;
    switch (H5Iget_type(id)) {
    case H5I_FILE: H5Fclose(id); break;
    case H5I_GROUP: H5Gclose(id); break;
    case H5I_DATASET: H5Dclose(id); break;
    case H5I_DATASPACE: H5Sclose(id); break;
    case H5I_DATATYPE: H5Tclose(id); break;
    case H5I_ATTR: H5Aclose(id); break;
    case H5I_GENPROP_LST: H5Pclose(id); break;
    default: break;
    }
}

char *uk_h5_strdup(const char *s)
{
    size_t n = strlen(s) + 1;
    char *d = malloc(n);
    if (d) memcpy(d, s, n);
    return d;
}
/* ---- small writers ----------------------------------------------------------- */

/* A fixed-length UTF-8 string type for `len` bytes (HDF5 needs >= 1). */
hid_t uk_h5_string_type(size_t len)
{
    hid_t t = H5Tcopy(H5T_C_S1);
    if (t < 0) return t;
    if (H5Tset_size(t, len > 0 ? len : 1) < 0 || H5Tset_strpad(t, H5T_STR_NULLPAD) < 0 ||
        H5Tset_cset(t, H5T_CSET_UTF8) < 0) {
        H5Tclose(t);
        return -1;
    }
    return t;
}

int uk_h5_attr_write_string(hid_t obj, const char *name, const char *value, const char *file)
{
    int status = UK_OK;
    hid_t type = -1, space = -1, attr = -1;
    if (!value) value = "";
    size_t len = strlen(value);
    H5_CHECK_GOTO((type = uk_h5_string_type(len)) >= 0, UK_ERR_LIB, "%s: cannot make a string type", file);
    H5_CHECK_GOTO((space = H5Screate(H5S_SCALAR)) >= 0, UK_ERR_LIB, "%s: cannot make a dataspace", file);
    H5_CHECK_GOTO((attr = H5Acreate2(obj, name, type, space, H5P_DEFAULT, H5P_DEFAULT)) >= 0,
                  UK_ERR_IO, "%s: cannot create attribute '%s'", file, name);
    /* a buffer of at least 1 byte: for "" HDF5 writes the padding byte */
    H5_CHECK_GOTO(H5Awrite(attr, type, len > 0 ? value : "\0") >= 0, UK_ERR_IO,
                  "%s: cannot write attribute '%s'", file, name);
cleanup:
    uk_h5_close(attr);
    uk_h5_close(space);
    uk_h5_close(type);
    return status;
}

static int attr_write_scalar(hid_t obj, const char *name, hid_t filetype, hid_t memtype,
                             const void *value, const char *file)
{
    int status = UK_OK;
    hid_t space = -1, attr = -1;
    H5_CHECK_GOTO((space = H5Screate(H5S_SCALAR)) >= 0, UK_ERR_LIB, "%s: cannot make a dataspace", file);
    H5_CHECK_GOTO((attr = H5Acreate2(obj, name, filetype, space, H5P_DEFAULT, H5P_DEFAULT)) >= 0,
                  UK_ERR_IO, "%s: cannot create attribute '%s'", file, name);
    H5_CHECK_GOTO(H5Awrite(attr, memtype, value) >= 0, UK_ERR_IO, "%s: cannot write attribute '%s'",
                  file, name);
cleanup:
    uk_h5_close(attr);
    uk_h5_close(space);
    return status;
}

int uk_h5_attr_write_double(hid_t obj, const char *name, double v, const char *file)
{
    return attr_write_scalar(obj, name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, &v, file);
}

int uk_h5_attr_write_int(hid_t obj, const char *name, int v, const char *file)
{
    int32_t x = (int32_t)v;
    return attr_write_scalar(obj, name, H5T_STD_I32LE, H5T_NATIVE_INT32, &x, file);
}

int uk_h5_set_filters(hid_t dcpl, int compress, const char *name, const char *file)
{
    /* deflate is HDF5's optional zlib filter: check it once, with one clear line */
    static int checked = 0;
    if (compress && !checked) {
        unsigned info = 0;
        if (H5Zfilter_avail(H5Z_FILTER_DEFLATE) <= 0 || H5Zget_filter_info(H5Z_FILTER_DEFLATE, &info) < 0 ||
            !(info & H5Z_FILTER_CONFIG_ENCODE_ENABLED)) {
            H5Eclear2(H5E_DEFAULT);
            return UK_ERROR(UK_ERR_LIB, "%s: cannot write '%s': this HDF5 library has no deflate (zlib) filter, "
                            "which ukiyane's files use (install a libhdf5 built with zlib)", file, name);
        }
        checked = 1;
    }
    if ((compress && (H5Pset_shuffle(dcpl) < 0 || H5Pset_deflate(dcpl, UK_H5_DEFLATE_LEVEL) < 0)) ||
        H5Pset_fletcher32(dcpl) < 0)
        return H5_FAIL(UK_ERR_LIB, "%s: cannot set the filters of '%s'", file, name);
    return UK_OK;
}

hsize_t uk_h5_chunk_bound(hsize_t raw)
{
    return raw + raw / 1000 + 64; /* zlib's bound (0.1 % + a few bytes), the checksum */
}

/* Create dataset loc/name of `rank` dims and write buf (unless it has no elements).
 * *out_ds receives the open dataset when non-NULL (else it is closed). */
int uk_h5_dataset_write(hid_t loc, const char *name, hid_t filetype, hid_t memtype, int rank,
                        const hsize_t *dims, const void *buf, const char *file, hid_t *out_ds)
{
    int status = UK_OK;
    hid_t space = -1, ds = -1, dcpl = -1;
    hsize_t count = 1;
    for (int i = 0; i < rank; i++) count *= dims[i];
    H5_CHECK_GOTO((space = H5Screate_simple(rank, dims, NULL)) >= 0, UK_ERR_LIB,
                  "%s: cannot make a dataspace for '%s'", file, name);
    /* one chunk holding the whole dataset, compressed, with a Fletcher-32
     * checksum: a damaged case file fails to read instead of reading wrong
     * (HDF5 can chunk no empty dataset: those stay contiguous) */
    H5_CHECK_GOTO((dcpl = uk_h5_dcpl()) >= 0 && (count == 0 || H5Pset_chunk(dcpl, rank, dims) >= 0),
                  UK_ERR_LIB, "%s: cannot set the chunk of '%s'", file, name);
    if (count > 0) UK_CALL_GOTO(uk_h5_set_filters(dcpl, 1, name, file));
    H5_CHECK_GOTO((ds = H5Dcreate2(loc, name, filetype, space, H5P_DEFAULT, dcpl, H5P_DEFAULT)) >= 0,
                  UK_ERR_IO, "%s: cannot create dataset '%s'", file, name);
    if (count > 0)
        H5_CHECK_GOTO(H5Dwrite(ds, memtype, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf) >= 0, UK_ERR_IO,
                      "%s: cannot write dataset '%s'", file, name);
    if (out_ds) {
        *out_ds = ds;
        ds = -1;
    }
cleanup:
    uk_h5_close(dcpl);
    uk_h5_close(ds);
    uk_h5_close(space);
    return status;
}

/* No modification times in object headers: a file is a function of what was
 * written (two runs of a scene, or a resumed run, give the same bytes). */
hid_t uk_h5_dcpl(void)
{
    hid_t dcpl = H5Pcreate(H5P_DATASET_CREATE);
    if (dcpl >= 0 && H5Pset_obj_track_times(dcpl, 0) < 0) {
        H5Pclose(dcpl);
        return -1;
    }
    return dcpl;
}

hid_t uk_h5_file_create(const char *path, hid_t fapl)
{
    hid_t fcpl = H5Pcreate(H5P_FILE_CREATE); /* its track times are the root group's */
    if (fcpl < 0) return -1;
    hid_t f = H5Pset_obj_track_times(fcpl, 0) >= 0 ? H5Fcreate(path, H5F_ACC_TRUNC, fcpl, fapl) : -1;
    H5Pclose(fcpl);
    return f;
}

hid_t uk_h5_group_create(hid_t loc, const char *name)
{
    hid_t gcpl = H5Pcreate(H5P_GROUP_CREATE);
    if (gcpl < 0) return -1;
    hid_t g = H5Pset_obj_track_times(gcpl, 0) >= 0 ? H5Gcreate2(loc, name, H5P_DEFAULT, gcpl, H5P_DEFAULT) : -1;
    H5Pclose(gcpl);
    return g;
}

hid_t uk_h5_fapl(int latest)
{
    hid_t fapl = H5Pcreate(H5P_FILE_ACCESS);
    if (fapl < 0) return fapl;
    /* STRONG: H5Fclose really closes the file (no object may keep it open) */
    if (H5Pset_fclose_degree(fapl, H5F_CLOSE_STRONG) < 0 ||
        (latest && H5Pset_libver_bounds(fapl, H5F_LIBVER_LATEST, H5F_LIBVER_LATEST) < 0)) {
        H5Pclose(fapl);
        return -1;
    }
    return fapl;
}

/* ---- small readers ------------------------------------------------------------ */

/* Open a file read-only; a file still open for SWMR writing (a running or
 * crashed solve) is opened as a SWMR reader. */
int uk_h5_open_read(const char *path, const char *what, hid_t *out)
{
    int status = UK_OK;
    hid_t fapl = -1, file = -1;
    *out = -1;
    if (access(path, R_OK) != 0) {
        int e = errno;
        return UK_ERROR(UK_ERR_IO, "cannot open %s %s: %s", what, path, strerror(e));
    }
    htri_t is = H5Fis_hdf5(path);
    H5Eclear2(H5E_DEFAULT);
    if (is <= 0)
        return UK_ERROR(UK_ERR_INPUT, "%s is not an HDF5 file (expected a ukiyane %s)", path, what);
    H5_CHECK_GOTO((fapl = uk_h5_fapl(0)) >= 0, UK_ERR_LIB, "%s: cannot make file access properties", path);
    file = H5Fopen(path, H5F_ACC_RDONLY, fapl);
    /* Only a file marked as open for writing is retried as a SWMR reader: on
     * a damaged file HDF5 retries each metadata read with growing sleeps (100
     * attempts for SWMR readers, which takes hours), so the retry reads at
     * most 10 times. */
    if (file < 0 && h5_stack_has("already open for write")) {
        H5Eclear2(H5E_DEFAULT);
        H5_CHECK_GOTO(H5Pset_metadata_read_attempts(fapl, 10) >= 0, UK_ERR_LIB,
                      "%s: cannot make file access properties", path);
        file = H5Fopen(path, H5F_ACC_RDONLY | H5F_ACC_SWMR_READ, fapl);
    }
    H5_CHECK_GOTO(file >= 0, UK_ERR_INPUT, "cannot open %s %s: it is damaged or truncated", what, path);
    *out = file;
cleanup:
    uk_h5_close(fapl);
    return status;
}

/* Read a string attribute or scalar string dataset (fixed or variable length) into *out (malloc'ed). */
int uk_h5_read_string(hid_t obj, int is_attr, const char *what, const char *file, char **out)
{
    int status = UK_OK;
    hid_t ftype = -1, mtype = -1, space = -1;
    char *buf = NULL;
    *out = NULL;
    ftype = is_attr ? H5Aget_type(obj) : H5Dget_type(obj);
    H5_CHECK_GOTO(ftype >= 0, UK_ERR_INPUT, "%s: cannot read the type of %s", file, what);
    UK_CHECK_GOTO(H5Tget_class(ftype) == H5T_STRING, UK_ERR_INPUT, "%s: %s is not a string", file, what);
    /* one string: a list of them would overrun the one buffer below */
    space = is_attr ? H5Aget_space(obj) : H5Dget_space(obj);
    H5_CHECK_GOTO(space >= 0, UK_ERR_INPUT, "%s: cannot read the shape of %s", file, what);
    UK_CHECK_GOTO(H5Sget_simple_extent_npoints(space) == 1, UK_ERR_INPUT,
                  "%s: %s holds %lld strings, expected one", file, what,
                  (long long)H5Sget_simple_extent_npoints(space));
    if (!is_attr) UK_CALL_GOTO(uk_h5_storage_check(obj, what, file));
    htri_t vl = H5Tis_variable_str(ftype);
    H5_CHECK_GOTO(vl >= 0, UK_ERR_INPUT, "%s: cannot read the type of %s", file, what);
    /* read in the file's character set (ASCII or UTF-8): HDF5 converts no string between the two */
    H5T_cset_t cset = H5Tget_cset(ftype);
    H5_CHECK_GOTO(cset >= 0, UK_ERR_INPUT, "%s: cannot read the character set of %s", file, what);
    if (vl) {
        char *p = NULL;
        H5_CHECK_GOTO((mtype = H5Tcopy(H5T_C_S1)) >= 0 && H5Tset_size(mtype, H5T_VARIABLE) >= 0 &&
                          H5Tset_cset(mtype, cset) >= 0,
                      UK_ERR_LIB, "%s: cannot make a string type", file);
        herr_t rc = is_attr ? H5Aread(obj, mtype, &p) : H5Dread(obj, mtype, H5S_ALL, H5S_ALL, H5P_DEFAULT, &p);
        H5_CHECK_GOTO(rc >= 0, UK_ERR_INPUT, "%s: cannot read %s", file, what);
        buf = uk_h5_strdup(p ? p : "");
        if (p) H5free_memory(p);
        UK_CHECK_GOTO(buf, UK_ERR_NOMEM, "out of memory");
    } else {
        size_t size = H5Tget_size(ftype);
        H5_CHECK_GOTO(size > 0, UK_ERR_INPUT, "%s: cannot read the size of %s", file, what);
        H5_CHECK_GOTO((mtype = uk_h5_string_type(size)) >= 0 && H5Tset_cset(mtype, cset) >= 0, UK_ERR_LIB,
                      "%s: cannot make a string type", file);
        UK_CHECK_GOTO(buf = calloc(size + 1, 1), UK_ERR_NOMEM, "out of memory reading %s", what);
        herr_t rc = is_attr ? H5Aread(obj, mtype, buf) : H5Dread(obj, mtype, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf);
        H5_CHECK_GOTO(rc >= 0, UK_ERR_INPUT, "%s: cannot read %s", file, what);
    }
    *out = buf;
    buf = NULL;
cleanup:
    free(buf);
    uk_h5_close(space);
    uk_h5_close(mtype);
    uk_h5_close(ftype);
    return status;
}

int uk_h5_attr_read_string(hid_t obj, const char *name, const char *where, const char *file, char **out)
{
    int status = UK_OK;
    hid_t a = -1;
    *out = NULL;
    htri_t ex = H5Aexists(obj, name);
    H5_CHECK_GOTO(ex >= 0, UK_ERR_INPUT, "%s: cannot look up attribute '%s' of %s", file, name, where);
    UK_CHECK_GOTO(ex > 0, UK_ERR_INPUT, "%s: %s has no attribute '%s'", file, where, name);
    H5_CHECK_GOTO((a = H5Aopen(obj, name, H5P_DEFAULT)) >= 0, UK_ERR_INPUT,
                  "%s: cannot open attribute '%s' of %s", file, name, where);
    char what[256];
    snprintf(what, sizeof what, "attribute '%s' of %s", name, where);
    UK_CALL_GOTO(uk_h5_read_string(a, 1, what, file, out));
cleanup:
    uk_h5_close(a);
    return status;
}

int uk_h5_attr_read_number(hid_t obj, const char *name, hid_t memtype, void *out, const char *where,
                           const char *file)
{
    int status = UK_OK;
    hid_t a = -1, space = -1, type = -1;
    htri_t ex = H5Aexists(obj, name);
    H5_CHECK_GOTO(ex >= 0, UK_ERR_INPUT, "%s: cannot look up attribute '%s' of %s", file, name, where);
    UK_CHECK_GOTO(ex > 0, UK_ERR_INPUT, "%s: %s has no attribute '%s'", file, where, name);
    H5_CHECK_GOTO((a = H5Aopen(obj, name, H5P_DEFAULT)) >= 0, UK_ERR_INPUT,
                  "%s: cannot open attribute '%s' of %s", file, name, where);
    H5_CHECK_GOTO((space = H5Aget_space(a)) >= 0 && (type = H5Aget_type(a)) >= 0, UK_ERR_INPUT,
                  "%s: cannot read attribute '%s' of %s", file, name, where);
    H5T_class_t cls = H5Tget_class(type);
    UK_CHECK_GOTO(H5Sget_simple_extent_npoints(space) == 1 && (cls == H5T_INTEGER || cls == H5T_FLOAT),
                  UK_ERR_INPUT, "%s: attribute '%s' of %s is not a single number", file, name, where);
    H5_CHECK_GOTO(H5Aread(a, memtype, out) >= 0, UK_ERR_INPUT, "%s: cannot read attribute '%s' of %s",
                  file, name, where);
cleanup:
    uk_h5_close(type);
    uk_h5_close(space);
    uk_h5_close(a);
    return status;
}

/* Open dataset loc/name and check its class and shape: rank `rank`, dims[i]
 * equal to want[i] unless want[i] == 0 (then any; the size goes to got[i]). */
int uk_h5_dataset_open_checked(hid_t loc, const char *name, const char *where, H5T_class_t cls,
                               int rank, const hsize_t *want, hsize_t *got, const char *file,
                                hid_t *out)
{
    int status = UK_OK;
    hid_t ds = -1, space = -1, type = -1;
    *out = -1;
    htri_t ex = H5Lexists(loc, name, H5P_DEFAULT);
    H5_CHECK_GOTO(ex >= 0, UK_ERR_INPUT, "%s: cannot look up %s/%s", file, where, name);
    UK_CHECK_GOTO(ex > 0, UK_ERR_INPUT, "%s: dataset %s/%s is missing", file, where, name);
    H5_CHECK_GOTO((ds = H5Dopen2(loc, name, H5P_DEFAULT)) >= 0, UK_ERR_INPUT,
                  "%s: cannot open dataset %s/%s", file, where, name);
    H5_CHECK_GOTO((space = H5Dget_space(ds)) >= 0 && (type = H5Dget_type(ds)) >= 0, UK_ERR_INPUT,
                  "%s: cannot read the shape of %s/%s", file, where, name);
    UK_CHECK_GOTO(H5Tget_class(type) == cls, UK_ERR_INPUT, "%s: %s/%s should hold %s numbers", file,
                  where, name, cls == H5T_FLOAT ? "floating-point" : "integer");
    /* the rank first: HDF5 writes up to H5S_MAX_RANK (32) dimensions */
    int r = H5Sget_simple_extent_ndims(space);
    H5_CHECK_GOTO(r >= 0, UK_ERR_INPUT, "%s: cannot read the shape of %s/%s", file, where, name);
    UK_CHECK_GOTO(r == rank, UK_ERR_INPUT, "%s: %s/%s has rank %d, expected %d", file, where, name, r,
                  rank);
    hsize_t dims[H5S_MAX_RANK];
    H5_CHECK_GOTO(H5Sget_simple_extent_dims(space, dims, NULL) == r, UK_ERR_INPUT,
                  "%s: cannot read the shape of %s/%s", file, where, name);
    for (int i = 0; i < rank; i++) {
        UK_CHECK_GOTO(want[i] == 0 || dims[i] == want[i], UK_ERR_INPUT,
                      "%s: %s/%s has size %llu in dimension %d, expected %llu", file, where, name,
                      (unsigned long long)dims[i], i, (unsigned long long)want[i]);
        if (got) got[i] = dims[i];
    }
    *out = ds;
    ds = -1;
cleanup:
    uk_h5_close(type);
    uk_h5_close(space);
    uk_h5_close(ds);
    return status;
}

int uk_h5_storage_check(hid_t ds, const char *what, const char *file)
{
    /* libhdf5 1.10 copies a dataset's full size from its storage whatever the
     * storage holds, so a damaged layout reads past its buffer (found by
     * fuzz/fuzz_h5.c: a chunk's filter pipeline gone, its 40 compressed bytes
     * read as 864).  The stored bytes must cover the shape: every chunk of an
     * unfiltered chunked dataset, a compact dataset's header data.  (Filtered
     * chunks are sized by their filters, which fail on damage.) */
    int status = UK_OK;
    hid_t dcpl = -1, space = -1, type = -1;
    H5_CHECK_GOTO((dcpl = H5Dget_create_plist(ds)) >= 0, UK_ERR_INPUT, "%s: cannot read the layout of %s", file,
                  what);
    H5D_layout_t layout = H5Pget_layout(dcpl);
    H5_CHECK_GOTO(layout >= 0, UK_ERR_INPUT, "%s: cannot read the layout of %s", file, what);
    if (layout == H5D_CHUNKED && H5Pget_nfilters(dcpl) == 0) {
        /* without filters every stored chunk is the chunk's bytes; libhdf5
         * copies that many from a shorter one too (a pipeline lost to damage) */
        hsize_t cdims[H5S_MAX_RANK], chunk_bytes = 1;
        int cr = H5Pget_chunk(dcpl, H5S_MAX_RANK, cdims);
        H5_CHECK_GOTO(cr > 0 && (type = H5Dget_type(ds)) >= 0, UK_ERR_INPUT, "%s: cannot read the chunks of %s",
                      file, what);
        for (int i = 0; i < cr; i++) chunk_bytes *= cdims[i];
        chunk_bytes *= H5Tget_size(type);
        hsize_t n = 0;
        H5_CHECK_GOTO((space = H5Dget_space(ds)) >= 0 && H5Dget_num_chunks(ds, space, &n) >= 0, UK_ERR_INPUT,
                      "%s: cannot read the chunks of %s", file, what);
        for (hsize_t i = 0; i < n; i++) {
            hsize_t got = 0;
            H5_CHECK_GOTO(H5Dget_chunk_info(ds, space, i, NULL, NULL, NULL, &got) >= 0, UK_ERR_INPUT,
                          "%s: cannot read the chunks of %s", file, what);
            UK_CHECK_GOTO(got >= chunk_bytes, UK_ERR_INPUT,
                          "%s: %s is damaged: chunk %llu holds %llu bytes unfiltered, a chunk is %llu", file, what,
                          (unsigned long long)i, (unsigned long long)got, (unsigned long long)chunk_bytes);
        }
    } else if (layout == H5D_COMPACT) {
        H5_CHECK_GOTO((space = H5Dget_space(ds)) >= 0 && (type = H5Dget_type(ds)) >= 0, UK_ERR_INPUT,
                      "%s: cannot read the shape of %s", file, what);
        hssize_t points = H5Sget_simple_extent_npoints(space);
        size_t size = H5Tget_size(type);
        hsize_t stored = H5Dget_storage_size(ds);
        UK_CHECK_GOTO(points >= 0 && size > 0 && stored >= (hsize_t)points * size, UK_ERR_INPUT,
                      "%s: %s is damaged: its compact storage holds %llu bytes, its shape needs %llu", file, what,
                      (unsigned long long)stored, (unsigned long long)((hsize_t)(points > 0 ? points : 0) * size));
    }
cleanup:
    uk_h5_close(type);
    uk_h5_close(space);
    uk_h5_close(dcpl);
    return status;
}

int uk_h5_dataset_read_all(hid_t ds, hid_t memtype, void *buf, hsize_t count, const char *what,
                           const char *file)
{
    if (count == 0) return UK_OK;
    UK_CALL(uk_h5_storage_check(ds, what, file));
    if (H5Dread(ds, memtype, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf) < 0)
        return H5_FAIL(UK_ERR_INPUT, "%s: cannot read %s", file, what);
    return UK_OK;
}


/* Check the root attributes: format is one of the accepted names, version readable. */
int uk_h5_check_format(hid_t file, const char *path, const char *what, const char *f1, const char *f2)
{
    int status = UK_OK;
    char *fmt = NULL;
    htri_t ex = H5Aexists(file, "format");
    H5_CHECK_GOTO(ex >= 0, UK_ERR_INPUT, "%s: cannot read its attributes", path);
    UK_CHECK_GOTO(ex > 0, UK_ERR_INPUT,
                  "%s is an HDF5 file but not a ukiyane %s (no 'format' attribute on /)", path, what);
    UK_CALL_GOTO(uk_h5_attr_read_string(file, "format", "/", path, &fmt));
    UK_CHECK_GOTO(strcmp(fmt, f1) == 0 || (f2 && strcmp(fmt, f2) == 0), UK_ERR_INPUT,
                  "%s is a '%s' file, not a ukiyane %s (format '%s')", path, fmt, what, f1);
    int32_t version = 0;
    UK_CALL_GOTO(uk_h5_attr_read_number(file, "format_version", H5T_NATIVE_INT32, &version, "/", path));
    /* a results file of version 1 reads as before: every version 2 adds is optional */
    const int newest = strcmp(fmt, UK_H5_RESULTS_FORMAT) == 0 ? UK_H5_RESULTS_FORMAT_VERSION : UK_H5_FORMAT_VERSION;
    UK_CHECK_GOTO(version >= 1 && version <= newest, UK_ERR_INPUT,
                  "%s: format_version %d, this build reads versions 1..%d (written by a newer ukiyane?)",
                  path, (int)version, newest);
cleanup:
    free(fmt);
    return status;
}
