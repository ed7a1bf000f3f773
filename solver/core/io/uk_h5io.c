/* uk_h5io — the HDF5 adapter (see uk_h5io.h and docs/formats.md).
 *
 * The only file of ukiyane that includes hdf5.h.  Every HDF5 call is checked;
 * HDF5's automatic error printing is off and its error stack is turned into
 * one uk_error message ("<what we were doing> (HDF5: <innermost reason>)").
 */
#include "uk_h5io.h"

#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <hdf5.h>

#include "uk_error.h"

#define CASE_FORMAT "ukiyane-case"
#define RESULTS_FORMAT "ukiyane-results"
#define FORMAT_VERSION 1
#define SERIES_NAME_MAX 63

/* Names stored in the files; the index is the stored value.  They are part of
 * the file format (docs/formats.md): never reorder, only append. */
static const char *const tag_names[UK_TAG_COUNT] = {"wall", "bottom", "surface", "roof"};
#define N_PARTS 3
static const char *const part_names[N_PARTS] = {"deck", "pontoon", "top_deck"};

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

/* Record `code` with our message plus the innermost HDF5 reason, and clear HDF5's stack. */
static int h5_error(int code, const char *src, int line, const char *fmt, ...)
    __attribute__((format(printf, 4, 5)));

static int h5_error(int code, const char *src, int line, const char *fmt, ...)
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

#define H5_FAIL(code, ...) h5_error((code), __FILE__, __LINE__, __VA_ARGS__)
#define H5_CHECK_GOTO(cond, code, ...)                   \
    do {                                                 \
        if (!(cond)) {                                   \
            status = H5_FAIL((code), __VA_ARGS__);       \
            goto cleanup;                                \
        }                                                \
    } while (0)

/* Silence HDF5's own printing (per thread in a thread-safe HDF5). */
static void h5_quiet(void)
{
    H5Eset_auto2(H5E_DEFAULT, NULL, NULL);
}

static void close_id(hid_t id)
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

static char *dup_string(const char *s)
{
    size_t n = strlen(s) + 1;
    char *d = malloc(n);
    if (d) memcpy(d, s, n);
    return d;
}

/* ---- small writers ----------------------------------------------------------- */

/* A fixed-length UTF-8 string type for `len` bytes (HDF5 needs >= 1). */
static hid_t string_type(size_t len)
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

static int attr_write_string(hid_t obj, const char *name, const char *value, const char *file)
{
    int status = UK_OK;
    hid_t type = -1, space = -1, attr = -1;
    if (!value) value = "";
    size_t len = strlen(value);
    H5_CHECK_GOTO((type = string_type(len)) >= 0, UK_ERR_LIB, "%s: cannot make a string type", file);
    H5_CHECK_GOTO((space = H5Screate(H5S_SCALAR)) >= 0, UK_ERR_LIB, "%s: cannot make a dataspace", file);
    H5_CHECK_GOTO((attr = H5Acreate2(obj, name, type, space, H5P_DEFAULT, H5P_DEFAULT)) >= 0,
                  UK_ERR_IO, "%s: cannot create attribute '%s'", file, name);
    /* a buffer of at least 1 byte: for "" HDF5 writes the padding byte */
    H5_CHECK_GOTO(H5Awrite(attr, type, len > 0 ? value : "\0") >= 0, UK_ERR_IO,
                  "%s: cannot write attribute '%s'", file, name);
cleanup:
    close_id(attr);
    close_id(space);
    close_id(type);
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
    close_id(attr);
    close_id(space);
    return status;
}

static int attr_write_double(hid_t obj, const char *name, double v, const char *file)
{
    return attr_write_scalar(obj, name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, &v, file);
}

static int attr_write_int(hid_t obj, const char *name, int v, const char *file)
{
    int32_t x = (int32_t)v;
    return attr_write_scalar(obj, name, H5T_STD_I32LE, H5T_NATIVE_INT32, &x, file);
}

/* Create dataset loc/name of `rank` dims and write buf (unless it has no elements).
 * *out_ds receives the open dataset when non-NULL (else it is closed). */
static int dataset_write(hid_t loc, const char *name, hid_t filetype, hid_t memtype, int rank,
                         const hsize_t *dims, const void *buf, const char *file, hid_t *out_ds)
{
    int status = UK_OK;
    hid_t space = -1, ds = -1;
    hsize_t count = 1;
    for (int i = 0; i < rank; i++) count *= dims[i];
    H5_CHECK_GOTO((space = H5Screate_simple(rank, dims, NULL)) >= 0, UK_ERR_LIB,
                  "%s: cannot make a dataspace for '%s'", file, name);
    H5_CHECK_GOTO((ds = H5Dcreate2(loc, name, filetype, space, H5P_DEFAULT, H5P_DEFAULT,
                                   H5P_DEFAULT)) >= 0,
                  UK_ERR_IO, "%s: cannot create dataset '%s'", file, name);
    if (count > 0)
        H5_CHECK_GOTO(H5Dwrite(ds, memtype, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf) >= 0, UK_ERR_IO,
                      "%s: cannot write dataset '%s'", file, name);
    if (out_ds) {
        *out_ds = ds;
        ds = -1;
    }
cleanup:
    close_id(ds);
    close_id(space);
    return status;
}

/* Comma-joined names, e.g. "wall,bottom,surface,roof". */
static void join_names(const char *const *names, int n, char *buf, size_t cap)
{
    size_t len = 0;
    buf[0] = '\0';
    for (int i = 0; i < n; i++) {
        int w = snprintf(buf + len, cap - len, "%s%s", i ? "," : "", names[i]);
        if (w < 0 || (size_t)w >= cap - len) break;
        len += (size_t)w;
    }
}

/* Name attributes of an enum dataset: "<attr>" = "a,b,c" and one int attribute per name. */
static int write_enum_names(hid_t ds, const char *attr, const char *const *names, int n,
                            const char *file)
{
    char buf[256];
    join_names(names, n, buf, sizeof buf);
    UK_CALL(attr_write_string(ds, attr, buf, file));
    for (int i = 0; i < n; i++) UK_CALL(attr_write_int(ds, names[i], i, file));
    return UK_OK;
}

/* /mesh, /roof and /scene into an open file. */
static int write_case_groups(hid_t file, const uk_mesh *mesh, const uk_roof *roof,
                             const char *scene_text, const char *scene_file, const char *path)
{
    int status = UK_OK;
    hid_t g = -1, ds = -1;
    if (mesh) {
        H5_CHECK_GOTO((g = H5Gcreate2(file, "mesh", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT)) >= 0,
                      UK_ERR_IO, "%s: cannot create group /mesh", path);
        hsize_t dn[2] = {mesh->n_nodes, 3}, dt[2] = {mesh->n_tris, 3}, d1[1] = {mesh->n_tris};
        UK_CALL_GOTO(dataset_write(g, "nodes", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, 2, dn, mesh->nodes,
                                   path, &ds));
        UK_CALL_GOTO(attr_write_string(ds, "unit", "m", path));
        close_id(ds);
        ds = -1;
        UK_CALL_GOTO(dataset_write(g, "triangles", H5T_STD_I32LE, H5T_NATIVE_INT32, 2, dt,
                                   mesh->tris, path, NULL));
        UK_CALL_GOTO(dataset_write(g, "triangle_tags", H5T_STD_I32LE, H5T_NATIVE_INT32, 1, d1,
                                   mesh->tags, path, &ds));
        UK_CALL_GOTO(write_enum_names(ds, "tag_names", tag_names, UK_TAG_COUNT, path));
        close_id(ds);
        ds = -1;
        close_id(g);
        g = -1;
    }
    if (roof) {
        H5_CHECK_GOTO((g = H5Gcreate2(file, "roof", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT)) >= 0,
                      UK_ERR_IO, "%s: cannot create group /roof", path);
        hsize_t d3[2] = {roof->n, 3}, d1[1] = {roof->n};
        UK_CALL_GOTO(dataset_write(g, "positions", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, 2, d3,
                                   roof->positions, path, &ds));
        UK_CALL_GOTO(attr_write_string(ds, "unit", "m", path));
        close_id(ds);
        ds = -1;
        UK_CALL_GOTO(dataset_write(g, "radii", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, 1, d1, roof->radii,
                                   path, &ds));
        UK_CALL_GOTO(attr_write_string(ds, "unit", "m", path));
        close_id(ds);
        ds = -1;
        UK_CALL_GOTO(dataset_write(g, "layer", H5T_STD_I32LE, H5T_NATIVE_INT32, 1, d1, roof->layer,
                                   path, NULL));
        UK_CALL_GOTO(dataset_write(g, "part", H5T_STD_I32LE, H5T_NATIVE_INT32, 1, d1, roof->part,
                                   path, &ds));
        UK_CALL_GOTO(write_enum_names(ds, "part_names", part_names, N_PARTS, path));
        close_id(ds);
        ds = -1;
        UK_CALL_GOTO(attr_write_double(g, "mass", roof->mass, path));
        UK_CALL_GOTO(attr_write_double(g, "draft", roof->draft, path));
        UK_CALL_GOTO(attr_write_double(g, "footprint_area", roof->footprint_area, path));
        UK_CALL_GOTO(attr_write_int(g, "n_layers", roof->n_layers, path));
        close_id(g);
        g = -1;
    }
    {
        H5_CHECK_GOTO((g = H5Gcreate2(file, "scene", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT)) >= 0,
                      UK_ERR_IO, "%s: cannot create group /scene", path);
        const char *text = scene_text ? scene_text : "";
        size_t len = strlen(text);
        hid_t type = string_type(len), space = H5Screate(H5S_SCALAR);
        if (type >= 0 && space >= 0)
            ds = H5Dcreate2(g, "text", type, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
        int ok = ds >= 0 && H5Dwrite(ds, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, len ? text : "\0") >= 0;
        close_id(type);
        close_id(space);
        H5_CHECK_GOTO(ok, UK_ERR_IO, "%s: cannot write dataset /scene/text", path);
        close_id(ds);
        ds = -1;
        UK_CALL_GOTO(attr_write_string(g, "file", scene_file, path));
    }
cleanup:
    close_id(ds);
    close_id(g);
    return status;
}

static hid_t make_fapl(int latest)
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

/* ---- case files: write ---------------------------------------------------------- */

int uk_h5io_case_write(const char *path, const uk_mesh *mesh, const uk_roof *roof,
                       const char *scene_text, const char *scene_file)
{
    int status = UK_OK;
    char *tmp = NULL;
    hid_t fapl = -1, file = -1;
    int created = 0;
    h5_quiet();
    UK_CHECK(path && *path, UK_ERR_INPUT, "uk_h5io_case_write: no file name given");
    UK_CHECK(mesh != NULL, UK_ERR_INPUT, "%s: cannot write a case file without a mesh", path);
    size_t n = strlen(path) + 5;
    UK_CHECK_GOTO(tmp = malloc(n), UK_ERR_NOMEM, "out of memory");
    snprintf(tmp, n, "%s.tmp", path);

    H5_CHECK_GOTO((fapl = make_fapl(0)) >= 0, UK_ERR_LIB, "%s: cannot make file access properties", path);
    H5_CHECK_GOTO((file = H5Fcreate(tmp, H5F_ACC_TRUNC, H5P_DEFAULT, fapl)) >= 0, UK_ERR_IO,
                  "cannot create case file %s (writing %s first)", path, tmp);
    created = 1;
    UK_CALL_GOTO(attr_write_string(file, "format", CASE_FORMAT, path));
    UK_CALL_GOTO(attr_write_int(file, "format_version", FORMAT_VERSION, path));
    UK_CALL_GOTO(write_case_groups(file, mesh, roof, scene_text, scene_file, path));
    herr_t rc = H5Fclose(file);
    file = -1;
    H5_CHECK_GOTO(rc >= 0, UK_ERR_IO, "%s: cannot finish writing %s", path, tmp);
    if (rename(tmp, path) != 0) {
        int e = errno;
        status = UK_ERROR(UK_ERR_IO, "cannot move %s into place as %s: %s", tmp, path, strerror(e));
        goto cleanup;
    }
    created = 0;
cleanup:
    close_id(file);
    close_id(fapl);
    if (created && tmp) remove(tmp); /* no half-written file stays behind */
    free(tmp);
    return status;
}

/* ---- small readers ------------------------------------------------------------ */

/* Open a file read-only; a file still open for SWMR writing (a running or
 * crashed solve) is opened as a SWMR reader. */
static int open_read(const char *path, const char *what, hid_t *out)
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
    H5_CHECK_GOTO((fapl = make_fapl(0)) >= 0, UK_ERR_LIB, "%s: cannot make file access properties", path);
    file = H5Fopen(path, H5F_ACC_RDONLY, fapl);
    if (file < 0) {
        H5Eclear2(H5E_DEFAULT);
        file = H5Fopen(path, H5F_ACC_RDONLY | H5F_ACC_SWMR_READ, fapl);
    }
    H5_CHECK_GOTO(file >= 0, UK_ERR_IO, "cannot open %s %s", what, path);
    *out = file;
cleanup:
    close_id(fapl);
    return status;
}

/* Read a string attribute or scalar string dataset (fixed or variable length) into *out (malloc'ed). */
static int read_string(hid_t obj, int is_attr, const char *what, const char *file, char **out)
{
    int status = UK_OK;
    hid_t ftype = -1, mtype = -1;
    char *buf = NULL;
    *out = NULL;
    ftype = is_attr ? H5Aget_type(obj) : H5Dget_type(obj);
    H5_CHECK_GOTO(ftype >= 0, UK_ERR_INPUT, "%s: cannot read the type of %s", file, what);
    UK_CHECK_GOTO(H5Tget_class(ftype) == H5T_STRING, UK_ERR_INPUT, "%s: %s is not a string", file, what);
    htri_t vl = H5Tis_variable_str(ftype);
    H5_CHECK_GOTO(vl >= 0, UK_ERR_INPUT, "%s: cannot read the type of %s", file, what);
    if (vl) {
        char *p = NULL;
        H5_CHECK_GOTO((mtype = H5Tcopy(H5T_C_S1)) >= 0 && H5Tset_size(mtype, H5T_VARIABLE) >= 0,
                      UK_ERR_LIB, "%s: cannot make a string type", file);
        herr_t rc = is_attr ? H5Aread(obj, mtype, &p) : H5Dread(obj, mtype, H5S_ALL, H5S_ALL, H5P_DEFAULT, &p);
        H5_CHECK_GOTO(rc >= 0, UK_ERR_INPUT, "%s: cannot read %s", file, what);
        buf = dup_string(p ? p : "");
        if (p) H5free_memory(p);
        UK_CHECK_GOTO(buf, UK_ERR_NOMEM, "out of memory");
    } else {
        size_t size = H5Tget_size(ftype);
        H5_CHECK_GOTO(size > 0, UK_ERR_INPUT, "%s: cannot read the size of %s", file, what);
        H5_CHECK_GOTO((mtype = string_type(size)) >= 0, UK_ERR_LIB, "%s: cannot make a string type", file);
        UK_CHECK_GOTO(buf = calloc(size + 1, 1), UK_ERR_NOMEM, "out of memory reading %s", what);
        herr_t rc = is_attr ? H5Aread(obj, mtype, buf) : H5Dread(obj, mtype, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf);
        H5_CHECK_GOTO(rc >= 0, UK_ERR_INPUT, "%s: cannot read %s", file, what);
    }
    *out = buf;
    buf = NULL;
cleanup:
    free(buf);
    close_id(mtype);
    close_id(ftype);
    return status;
}

static int attr_read_string(hid_t obj, const char *name, const char *where, const char *file, char **out)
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
    UK_CALL_GOTO(read_string(a, 1, what, file, out));
cleanup:
    close_id(a);
    return status;
}

static int attr_read_number(hid_t obj, const char *name, hid_t memtype, void *out, const char *where,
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
    close_id(type);
    close_id(space);
    close_id(a);
    return status;
}

/* Open dataset loc/name and check its class and shape: rank `rank`, dims[i]
 * equal to want[i] unless want[i] == 0 (then any; the size goes to got[i]). */
static int dataset_open_checked(hid_t loc, const char *name, const char *where, H5T_class_t cls,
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
    hsize_t dims[8];
    int r = H5Sget_simple_extent_dims(space, dims, NULL);
    H5_CHECK_GOTO(r >= 0, UK_ERR_INPUT, "%s: cannot read the shape of %s/%s", file, where, name);
    UK_CHECK_GOTO(r == rank, UK_ERR_INPUT, "%s: %s/%s has rank %d, expected %d", file, where, name, r,
                  rank);
    for (int i = 0; i < rank; i++) {
        UK_CHECK_GOTO(want[i] == 0 || dims[i] == want[i], UK_ERR_INPUT,
                      "%s: %s/%s has size %llu in dimension %d, expected %llu", file, where, name,
                      (unsigned long long)dims[i], i, (unsigned long long)want[i]);
        if (got) got[i] = dims[i];
    }
    *out = ds;
    ds = -1;
cleanup:
    close_id(type);
    close_id(space);
    close_id(ds);
    return status;
}

static int dataset_read_all(hid_t ds, hid_t memtype, void *buf, hsize_t count, const char *what,
                            const char *file)
{
    if (count == 0) return UK_OK;
    if (H5Dread(ds, memtype, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf) < 0)
        return H5_FAIL(UK_ERR_INPUT, "%s: cannot read %s", file, what);
    return UK_OK;
}

/* Map the stored enum values of an int array to ours by the names in attribute `attr`. */
static int remap_enum(hid_t ds, const char *attr, const char *const *names, int n_names,
                      int32_t *values, size_t n, const char *what, const char *file)
{
    int status = UK_OK;
    char *list = NULL;
    int map[64];
    int n_map = 0;
    UK_CALL_GOTO(attr_read_string(ds, attr, what, file, &list));
    for (char *save = NULL, *tok = strtok_r(list, ",", &save); tok; tok = strtok_r(NULL, ",", &save)) {
        while (*tok == ' ') tok++;
        UK_CHECK_GOTO(n_map < 64, UK_ERR_INPUT, "%s: %s lists too many names", file, what);
        int found = -1;
        for (int k = 0; k < n_names; k++)
            if (strcmp(tok, names[k]) == 0) found = k;
        UK_CHECK_GOTO(found >= 0, UK_ERR_INPUT, "%s: %s names an unknown value '%s' (known: see docs/formats.md)",
                      file, what, tok);
        map[n_map++] = found;
    }
    for (size_t i = 0; i < n; i++) {
        UK_CHECK_GOTO(values[i] >= 0 && values[i] < n_map, UK_ERR_INPUT,
                      "%s: %s[%zu] = %d is not one of the %d listed values", file, what, i,
                      (int)values[i], n_map);
        values[i] = map[values[i]];
    }
cleanup:
    free(list);
    return status;
}

static int read_mesh(hid_t file, const char *path, uk_mesh **out)
{
    int status = UK_OK;
    hid_t g = -1, ds = -1;
    uk_mesh *m = NULL;
    *out = NULL;
    htri_t ex = H5Lexists(file, "mesh", H5P_DEFAULT);
    H5_CHECK_GOTO(ex >= 0, UK_ERR_INPUT, "%s: cannot look up /mesh", path);
    UK_CHECK_GOTO(ex > 0, UK_ERR_INPUT, "%s: has no /mesh group", path);
    H5_CHECK_GOTO((g = H5Gopen2(file, "mesh", H5P_DEFAULT)) >= 0, UK_ERR_INPUT, "%s: cannot open /mesh", path);
    hsize_t w3[2] = {0, 3}, dn[2], dt[2];
    UK_CALL_GOTO(dataset_open_checked(g, "nodes", "/mesh", H5T_FLOAT, 2, w3, dn, path, &ds));
    close_id(ds);
    ds = -1;
    UK_CALL_GOTO(dataset_open_checked(g, "triangles", "/mesh", H5T_INTEGER, 2, w3, dt, path, &ds));
    close_id(ds);
    ds = -1;
    UK_CALL_GOTO(uk_mesh_create((size_t)dn[0], (size_t)dt[0], &m));
    UK_CALL_GOTO(dataset_open_checked(g, "nodes", "/mesh", H5T_FLOAT, 2, dn, NULL, path, &ds));
    UK_CALL_GOTO(dataset_read_all(ds, H5T_NATIVE_DOUBLE, m->nodes, dn[0] * 3, "/mesh/nodes", path));
    close_id(ds);
    ds = -1;
    UK_CALL_GOTO(dataset_open_checked(g, "triangles", "/mesh", H5T_INTEGER, 2, dt, NULL, path, &ds));
    UK_CALL_GOTO(dataset_read_all(ds, H5T_NATIVE_INT32, m->tris, dt[0] * 3, "/mesh/triangles", path));
    close_id(ds);
    ds = -1;
    for (size_t i = 0; i < 3 * m->n_tris; i++)
        UK_CHECK_GOTO(m->tris[i] >= 0 && (size_t)m->tris[i] < m->n_nodes, UK_ERR_INPUT,
                      "%s: /mesh/triangles[%zu][%zu] = %d is not a node index (0..%zu)", path, i / 3,
                      i % 3, (int)m->tris[i], m->n_nodes - 1);
    hsize_t w1[1] = {dt[0]};
    UK_CALL_GOTO(dataset_open_checked(g, "triangle_tags", "/mesh", H5T_INTEGER, 1, w1, NULL, path, &ds));
    UK_CALL_GOTO(dataset_read_all(ds, H5T_NATIVE_INT32, m->tags, dt[0], "/mesh/triangle_tags", path));
    UK_CALL_GOTO(remap_enum(ds, "tag_names", tag_names, UK_TAG_COUNT, m->tags, m->n_tris,
                            "/mesh/triangle_tags", path));
    *out = m;
    m = NULL;
cleanup:
    uk_mesh_destroy(&m);
    close_id(ds);
    close_id(g);
    return status;
}

static int read_roof(hid_t file, const char *path, uk_roof **out)
{
    int status = UK_OK;
    hid_t g = -1, ds = -1;
    uk_roof *r = NULL;
    *out = NULL;
    htri_t ex = H5Lexists(file, "roof", H5P_DEFAULT);
    H5_CHECK_GOTO(ex >= 0, UK_ERR_INPUT, "%s: cannot look up /roof", path);
    if (ex == 0) return UK_OK; /* no roof */
    H5_CHECK_GOTO((g = H5Gopen2(file, "roof", H5P_DEFAULT)) >= 0, UK_ERR_INPUT, "%s: cannot open /roof", path);
    hsize_t w3[2] = {0, 3}, dp[2];
    UK_CALL_GOTO(dataset_open_checked(g, "positions", "/roof", H5T_FLOAT, 2, w3, dp, path, &ds));
    UK_CALL_GOTO(uk_roof_create((size_t)dp[0], &r));
    UK_CALL_GOTO(dataset_read_all(ds, H5T_NATIVE_DOUBLE, r->positions, dp[0] * 3, "/roof/positions", path));
    close_id(ds);
    ds = -1;
    hsize_t w1[1] = {dp[0]};
    UK_CALL_GOTO(dataset_open_checked(g, "radii", "/roof", H5T_FLOAT, 1, w1, NULL, path, &ds));
    UK_CALL_GOTO(dataset_read_all(ds, H5T_NATIVE_DOUBLE, r->radii, dp[0], "/roof/radii", path));
    close_id(ds);
    ds = -1;
    UK_CALL_GOTO(dataset_open_checked(g, "layer", "/roof", H5T_INTEGER, 1, w1, NULL, path, &ds));
    UK_CALL_GOTO(dataset_read_all(ds, H5T_NATIVE_INT32, r->layer, dp[0], "/roof/layer", path));
    close_id(ds);
    ds = -1;
    UK_CALL_GOTO(dataset_open_checked(g, "part", "/roof", H5T_INTEGER, 1, w1, NULL, path, &ds));
    UK_CALL_GOTO(dataset_read_all(ds, H5T_NATIVE_INT32, r->part, dp[0], "/roof/part", path));
    UK_CALL_GOTO(remap_enum(ds, "part_names", part_names, N_PARTS, r->part, r->n, "/roof/part", path));
    close_id(ds);
    ds = -1;
    int32_t nl = 0;
    UK_CALL_GOTO(attr_read_number(g, "mass", H5T_NATIVE_DOUBLE, &r->mass, "/roof", path));
    UK_CALL_GOTO(attr_read_number(g, "draft", H5T_NATIVE_DOUBLE, &r->draft, "/roof", path));
    UK_CALL_GOTO(attr_read_number(g, "footprint_area", H5T_NATIVE_DOUBLE, &r->footprint_area, "/roof", path));
    UK_CALL_GOTO(attr_read_number(g, "n_layers", H5T_NATIVE_INT32, &nl, "/roof", path));
    r->n_layers = (int)nl;
    *out = r;
    r = NULL;
cleanup:
    uk_roof_destroy(&r);
    close_id(ds);
    close_id(g);
    return status;
}

static int read_scene(hid_t file, const char *path, char **text, char **name)
{
    int status = UK_OK;
    hid_t g = -1, ds = -1;
    htri_t ex = H5Lexists(file, "scene", H5P_DEFAULT);
    H5_CHECK_GOTO(ex >= 0, UK_ERR_INPUT, "%s: cannot look up /scene", path);
    UK_CHECK_GOTO(ex > 0, UK_ERR_INPUT, "%s: has no /scene group", path);
    H5_CHECK_GOTO((g = H5Gopen2(file, "scene", H5P_DEFAULT)) >= 0, UK_ERR_INPUT, "%s: cannot open /scene", path);
    if (text) {
        ex = H5Lexists(g, "text", H5P_DEFAULT);
        UK_CHECK_GOTO(ex > 0, UK_ERR_INPUT, "%s: dataset /scene/text is missing", path);
        H5_CHECK_GOTO((ds = H5Dopen2(g, "text", H5P_DEFAULT)) >= 0, UK_ERR_INPUT,
                      "%s: cannot open /scene/text", path);
        UK_CALL_GOTO(read_string(ds, 0, "/scene/text", path, text));
    }
    if (name) UK_CALL_GOTO(attr_read_string(g, "file", "/scene", path, name));
cleanup:
    close_id(ds);
    close_id(g);
    return status;
}

/* Check the root attributes: format is one of the accepted names, version readable. */
static int check_format(hid_t file, const char *path, const char *what, const char *f1, const char *f2)
{
    int status = UK_OK;
    char *fmt = NULL;
    htri_t ex = H5Aexists(file, "format");
    H5_CHECK_GOTO(ex >= 0, UK_ERR_INPUT, "%s: cannot read its attributes", path);
    UK_CHECK_GOTO(ex > 0, UK_ERR_INPUT,
                  "%s is an HDF5 file but not a ukiyane %s (no 'format' attribute on /)", path, what);
    UK_CALL_GOTO(attr_read_string(file, "format", "/", path, &fmt));
    UK_CHECK_GOTO(strcmp(fmt, f1) == 0 || (f2 && strcmp(fmt, f2) == 0), UK_ERR_INPUT,
                  "%s is a '%s' file, not a ukiyane %s (format '%s')", path, fmt, what, f1);
    int32_t version = 0;
    UK_CALL_GOTO(attr_read_number(file, "format_version", H5T_NATIVE_INT32, &version, "/", path));
    UK_CHECK_GOTO(version >= 1 && version <= FORMAT_VERSION, UK_ERR_INPUT,
                  "%s: format_version %d, this build reads versions 1..%d (written by a newer ukiyane?)",
                  path, (int)version, FORMAT_VERSION);
cleanup:
    free(fmt);
    return status;
}

int uk_h5io_case_read(const char *path, uk_mesh **mesh, uk_roof **roof, char **scene_text,
                      char **scene_file)
{
    int status = UK_OK;
    hid_t file = -1;
    uk_mesh *m = NULL;
    uk_roof *r = NULL;
    char *text = NULL, *name = NULL;
    h5_quiet();
    if (mesh) *mesh = NULL;
    if (roof) *roof = NULL;
    if (scene_text) *scene_text = NULL;
    if (scene_file) *scene_file = NULL;
    UK_CHECK(path && *path, UK_ERR_INPUT, "uk_h5io_case_read: no file name given");
    UK_CALL_GOTO(open_read(path, "case file", &file));
    UK_CALL_GOTO(check_format(file, path, "case file", CASE_FORMAT, RESULTS_FORMAT));
    if (mesh) UK_CALL_GOTO(read_mesh(file, path, &m));
    if (roof) UK_CALL_GOTO(read_roof(file, path, &r));
    if (scene_text || scene_file)
        UK_CALL_GOTO(read_scene(file, path, scene_text ? &text : NULL, scene_file ? &name : NULL));
    herr_t rc = H5Fclose(file);
    file = -1;
    H5_CHECK_GOTO(rc >= 0, UK_ERR_IO, "%s: cannot close", path);
    if (mesh) *mesh = m;
    if (roof) *roof = r;
    if (scene_text) *scene_text = text;
    if (scene_file) *scene_file = name;
    m = NULL;
    r = NULL;
    text = name = NULL;
cleanup:
    close_id(file);
    uk_mesh_destroy(&m);
    uk_roof_destroy(&r);
    free(text);
    free(name);
    return status;
}

/* ---- results files: write ------------------------------------------------------------ */

typedef struct {
    char name[SERIES_NAME_MAX + 1];
    hid_t ds;
    hid_t mspace;          /* memory space of one record */
    int rank;              /* per-record rank */
    hsize_t dims[UK_H5IO_MAX_RANK + 1]; /* full dims [T, ...] */
} series_w;

struct uk_h5io_results {
    char *path;
    hid_t file;
    series_w time;
    series_w *s;
    size_t n_series;
    size_t records;
    double last_t;
    int swmr; /* 1 when the file is in SWMR-write mode */
};

static int valid_series_name(const char *name)
{
    size_t n = name ? strlen(name) : 0;
    if (n == 0 || n > SERIES_NAME_MAX) return 0;
    for (size_t i = 0; i < n; i++) {
        char c = name[i];
        if (!((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' ||
              c == '.' || c == '-'))
            return 0;
    }
    return strcmp(name, "time") != 0;
}

/* Create an extendible [0, dims...] float64 dataset under group g. */
static int series_create(hid_t g, const char *name, int rank, const size_t *dims, const char *unit,
                         const char *desc, const char *path, series_w *s)
{
    int status = UK_OK;
    hid_t space = -1, dcpl = -1;
    hsize_t cur[UK_H5IO_MAX_RANK + 1], max[UK_H5IO_MAX_RANK + 1], chunk[UK_H5IO_MAX_RANK + 1];
    hsize_t per = 1;
    snprintf(s->name, sizeof s->name, "%s", name);
    s->ds = s->mspace = -1;
    s->rank = rank;
    cur[0] = 0;
    max[0] = H5S_UNLIMITED;
    for (int i = 0; i < rank; i++) {
        cur[i + 1] = max[i + 1] = chunk[i + 1] = dims[i];
        per *= dims[i];
    }
    UK_CHECK_GOTO(per > 0, UK_ERR_INPUT, "%s: series '%s' has an empty record shape", path, name);
    /* records per chunk: about 64 KiB per chunk, at least 1, at most 1024 */
    hsize_t k = (hsize_t)(65536 / (per * 8));
    chunk[0] = k < 1 ? 1 : (k > 1024 ? 1024 : k);
    for (int i = 0; i <= rank; i++) s->dims[i] = cur[i];
    H5_CHECK_GOTO((space = H5Screate_simple(rank + 1, cur, max)) >= 0, UK_ERR_LIB,
                  "%s: cannot make a dataspace for series '%s'", path, name);
    H5_CHECK_GOTO((dcpl = H5Pcreate(H5P_DATASET_CREATE)) >= 0 && H5Pset_chunk(dcpl, rank + 1, chunk) >= 0,
                  UK_ERR_LIB, "%s: cannot set chunking of series '%s'", path, name);
    H5_CHECK_GOTO((s->ds = H5Dcreate2(g, name, H5T_IEEE_F64LE, space, H5P_DEFAULT, dcpl, H5P_DEFAULT)) >= 0,
                  UK_ERR_IO, "%s: cannot create series /results/%s", path, name);
    UK_CALL_GOTO(attr_write_string(s->ds, "unit", unit, path));
    UK_CALL_GOTO(attr_write_string(s->ds, "description", desc, path));
    if (rank == 0)
        s->mspace = H5Screate(H5S_SCALAR);
    else
        s->mspace = H5Screate_simple(rank, cur + 1, NULL);
    H5_CHECK_GOTO(s->mspace >= 0, UK_ERR_LIB, "%s: cannot make a dataspace for series '%s'", path, name);
cleanup:
    close_id(dcpl);
    close_id(space);
    return status;
}

static void series_release(series_w *s)
{
    close_id(s->mspace);
    close_id(s->ds);
    s->mspace = s->ds = -1;
}

/* Extend series s to records + 1 and write one record at index `records`. */
static int series_append(series_w *s, size_t records, const double *data, const char *path)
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
    close_id(fspace);
    return status;
}

int uk_h5io_results_create(const char *path, const uk_h5io_results_info *info,
                           const uk_h5io_series *series, size_t n_series, uk_h5io_results **out)
{
    int status = UK_OK;
    uk_h5io_results *res = NULL;
    hid_t fapl = -1, g = -1;
    h5_quiet();
    UK_CHECK(out != NULL, UK_ERR_INPUT, "uk_h5io_results_create: no output pointer");
    *out = NULL;
    UK_CHECK(path && *path, UK_ERR_INPUT, "uk_h5io_results_create: no file name given");
    UK_CHECK(n_series == 0 || series != NULL, UK_ERR_INPUT, "uk_h5io_results_create: no series given");
    for (size_t i = 0; i < n_series; i++) {
        UK_CHECK(valid_series_name(series[i].name), UK_ERR_INPUT,
                 "%s: series name '%s' must be 1..%d characters of [A-Za-z0-9_.-] and not 'time'", path,
                 series[i].name ? series[i].name : "(null)", SERIES_NAME_MAX);
        UK_CHECK(series[i].rank >= 0 && series[i].rank <= UK_H5IO_MAX_RANK, UK_ERR_INPUT,
                 "%s: series '%s' has rank %d, expected 0..%d", path, series[i].name, series[i].rank,
                 UK_H5IO_MAX_RANK);
        for (size_t j = 0; j < i; j++)
            UK_CHECK(strcmp(series[i].name, series[j].name) != 0, UK_ERR_INPUT,
                     "%s: series '%s' is declared twice", path, series[i].name);
    }
    UK_CHECK_GOTO(res = calloc(1, sizeof *res), UK_ERR_NOMEM, "out of memory");
    res->file = -1;
    res->time.ds = res->time.mspace = -1;
    UK_CHECK_GOTO(res->path = dup_string(path), UK_ERR_NOMEM, "out of memory");
    UK_CHECK_GOTO(res->s = calloc(n_series ? n_series : 1, sizeof *res->s), UK_ERR_NOMEM, "out of memory");
    for (size_t i = 0; i < n_series; i++) res->s[i].ds = res->s[i].mspace = -1;

    /* SWMR needs the latest file format */
    H5_CHECK_GOTO((fapl = make_fapl(1)) >= 0, UK_ERR_LIB, "%s: cannot make file access properties", path);
    H5_CHECK_GOTO((res->file = H5Fcreate(path, H5F_ACC_TRUNC, H5P_DEFAULT, fapl)) >= 0, UK_ERR_IO,
                  "cannot create results file %s", path);
    UK_CALL_GOTO(attr_write_string(res->file, "format", RESULTS_FORMAT, path));
    UK_CALL_GOTO(attr_write_int(res->file, "format_version", FORMAT_VERSION, path));
    UK_CALL_GOTO(attr_write_string(res->file, "case_file", info ? info->case_file : NULL, path));
    UK_CALL_GOTO(write_case_groups(res->file, info ? info->mesh : NULL, info ? info->roof : NULL,
                                   info ? info->scene_text : NULL, info ? info->scene_file : NULL, path));
    H5_CHECK_GOTO((g = H5Gcreate2(res->file, "results", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT)) >= 0,
                  UK_ERR_IO, "%s: cannot create group /results", path);
    UK_CALL_GOTO(series_create(g, "time", 0, NULL, "s", "time of each record", path, &res->time));
    for (size_t i = 0; i < n_series; i++) {
        res->n_series = i + 1; /* so close releases a half-made series too */
        UK_CALL_GOTO(series_create(g, series[i].name, series[i].rank, series[i].dims, series[i].unit,
                                   series[i].description, path, &res->s[i]));
    }
    close_id(g);
    g = -1;
    /* From here on the file stays consistent on disk between flushes. */
    if (H5Fstart_swmr_write(res->file) >= 0) {
        res->swmr = 1;
    } else {
        H5Eclear2(H5E_DEFAULT); /* plain flushes per record still keep what was written */
        H5_CHECK_GOTO(H5Fflush(res->file, H5F_SCOPE_GLOBAL) >= 0, UK_ERR_IO, "%s: cannot flush", path);
    }
    *out = res;
    res = NULL;
cleanup:
    close_id(g);
    close_id(fapl);
    if (res) {
        int keep = status;
        uk_h5io_results_close(&res);
        status = keep;
    }
    return status;
}

int uk_h5io_results_append(uk_h5io_results *res, double t, const double *const *data)
{
    UK_CHECK(res != NULL, UK_ERR_INPUT, "uk_h5io_results_append: no results file");
    h5_quiet();
    UK_CHECK(isfinite(t), UK_ERR_NUMERIC, "%s: record time %g is not finite", res->path, t);
    UK_CHECK(res->records == 0 || t > res->last_t, UK_ERR_INPUT,
             "%s: record time %.17g s is not after the previous record's %.17g s", res->path, t, res->last_t);
    UK_CHECK(res->n_series == 0 || data != NULL, UK_ERR_INPUT, "%s: no record data given", res->path);
    for (size_t i = 0; i < res->n_series; i++)
        UK_CHECK(data[i] != NULL, UK_ERR_INPUT, "%s: no data for series '%s'", res->path, res->s[i].name);
    /* series first, time last: a crash in between leaves time one short, so
     * readers (which take the shortest length) never see a record without data */
    for (size_t i = 0; i < res->n_series; i++)
        UK_CALL(series_append(&res->s[i], res->records, data[i], res->path));
    UK_CALL(series_append(&res->time, res->records, &t, res->path));
    if (H5Fflush(res->file, H5F_SCOPE_GLOBAL) < 0)
        return H5_FAIL(UK_ERR_IO, "%s: cannot flush record %zu", res->path, res->records);
    res->records++;
    res->last_t = t;
    return UK_OK;
}

size_t uk_h5io_results_records(const uk_h5io_results *res)
{
    return res ? res->records : 0;
}

int uk_h5io_results_close(uk_h5io_results **res)
{
    int status = UK_OK;
    if (!res || !*res) return UK_OK;
    uk_h5io_results *r = *res;
    h5_quiet();
    for (size_t i = 0; i < r->n_series; i++) series_release(&r->s[i]);
    series_release(&r->time);
    if (r->file >= 0 && H5Fclose(r->file) < 0)
        status = H5_FAIL(UK_ERR_IO, "%s: cannot close the results file", r->path);
    free(r->s);
    free(r->path);
    free(r);
    *res = NULL;
    return status;
}

/* ---- results files: read ------------------------------------------------------------- */

typedef struct {
    char *name;
    char *unit;
    hid_t ds;
    int rank; /* per-record */
    hsize_t dims[UK_H5IO_MAX_RANK + 1];
    size_t count; /* values per record */
} series_r;

struct uk_h5io_reader {
    char *path;
    hid_t file;
    series_r time;
    series_r *s;
    size_t n_series, cap;
    size_t records;
};

static void series_r_release(series_r *s)
{
    close_id(s->ds);
    s->ds = -1;
    free(s->name);
    free(s->unit);
    s->name = s->unit = NULL;
}

static int series_r_open(hid_t g, const char *name, const char *path, series_r *s)
{
    int status = UK_OK;
    hid_t space = -1, type = -1;
    s->ds = -1;
    s->unit = NULL;
    UK_CHECK_GOTO(s->name = dup_string(name), UK_ERR_NOMEM, "out of memory");
    H5_CHECK_GOTO((s->ds = H5Dopen2(g, name, H5P_DEFAULT)) >= 0, UK_ERR_INPUT,
                  "%s: cannot open /results/%s", path, name);
    H5_CHECK_GOTO((space = H5Dget_space(s->ds)) >= 0 && (type = H5Dget_type(s->ds)) >= 0, UK_ERR_INPUT,
                  "%s: cannot read the shape of /results/%s", path, name);
    UK_CHECK_GOTO(H5Tget_class(type) == H5T_FLOAT, UK_ERR_INPUT, "%s: /results/%s is not floating-point",
                  path, name);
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
        UK_CALL_GOTO(attr_read_string(s->ds, "unit", name, path, &s->unit));
    } else {
        H5Eclear2(H5E_DEFAULT);
        UK_CHECK_GOTO(s->unit = dup_string(""), UK_ERR_NOMEM, "out of memory");
    }
cleanup:
    close_id(type);
    close_id(space);
    return status;
}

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
    if (strcmp(name, "time") == 0) return 0;
    if (rd->n_series == rd->cap) {
        size_t cap = rd->cap ? 2 * rd->cap : 8;
        series_r *s = realloc(rd->s, cap * sizeof *s);
        if (!s) {
            c->status = UK_ERROR(UK_ERR_NOMEM, "out of memory");
            return -1;
        }
        rd->s = s;
        rd->cap = cap;
    }
    series_r *s = &rd->s[rd->n_series];
    memset(s, 0, sizeof *s);
    c->status = series_r_open(g, name, rd->path, s);
    rd->n_series++; /* released by close even when open failed half-way */
    return c->status == UK_OK ? 0 : -1;
}

int uk_h5io_reader_open(const char *path, uk_h5io_reader **out)
{
    int status = UK_OK;
    uk_h5io_reader *rd = NULL;
    hid_t g = -1;
    h5_quiet();
    UK_CHECK(out != NULL, UK_ERR_INPUT, "uk_h5io_reader_open: no output pointer");
    *out = NULL;
    UK_CHECK(path && *path, UK_ERR_INPUT, "uk_h5io_reader_open: no file name given");
    UK_CHECK_GOTO(rd = calloc(1, sizeof *rd), UK_ERR_NOMEM, "out of memory");
    rd->file = -1;
    rd->time.ds = -1;
    UK_CHECK_GOTO(rd->path = dup_string(path), UK_ERR_NOMEM, "out of memory");
    UK_CALL_GOTO(open_read(path, "results file", &rd->file));
    UK_CALL_GOTO(check_format(rd->file, path, "results file", RESULTS_FORMAT, NULL));
    htri_t ex = H5Lexists(rd->file, "results", H5P_DEFAULT);
    UK_CHECK_GOTO(ex > 0, UK_ERR_INPUT, "%s: has no /results group", path);
    H5_CHECK_GOTO((g = H5Gopen2(rd->file, "results", H5P_DEFAULT)) >= 0, UK_ERR_INPUT,
                  "%s: cannot open /results", path);
    ex = H5Lexists(g, "time", H5P_DEFAULT);
    UK_CHECK_GOTO(ex > 0, UK_ERR_INPUT, "%s: dataset /results/time is missing", path);
    UK_CALL_GOTO(series_r_open(g, "time", path, &rd->time));
    UK_CHECK_GOTO(rd->time.rank == 0, UK_ERR_INPUT, "%s: /results/time should have shape [T]", path);
    iter_ctx c = {rd, g, UK_OK};
    hsize_t idx = 0;
    herr_t rc = H5Literate(g, H5_INDEX_NAME, H5_ITER_INC, &idx, reader_iter_cb, &c);
    if (c.status != UK_OK) {
        status = c.status;
        goto cleanup;
    }
    H5_CHECK_GOTO(rc >= 0, UK_ERR_INPUT, "%s: cannot list /results", path);
    rd->records = (size_t)rd->time.dims[0];
    for (size_t i = 0; i < rd->n_series; i++)
        if ((size_t)rd->s[i].dims[0] < rd->records) rd->records = (size_t)rd->s[i].dims[0];
    *out = rd;
    rd = NULL;
cleanup:
    close_id(g);
    uk_h5io_reader_close(&rd);
    return status;
}

void uk_h5io_reader_close(uk_h5io_reader **reader)
{
    if (!reader || !*reader) return;
    uk_h5io_reader *rd = *reader;
    for (size_t i = 0; i < rd->n_series; i++) series_r_release(&rd->s[i]);
    series_r_release(&rd->time);
    free(rd->s);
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

static const series_r *find_series(const uk_h5io_reader *rd, const char *name)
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
    const series_r *s = find_series(reader, name);
    if (!s) return no_series(reader, name);
    if (rank) *rank = s->rank;
    if (dims)
        for (int i = 0; i < UK_H5IO_MAX_RANK; i++) dims[i] = i < s->rank ? (size_t)s->dims[i + 1] : 0;
    if (count) *count = s->count;
    return UK_OK;
}

const char *uk_h5io_reader_unit(const uk_h5io_reader *reader, const char *name)
{
    const series_r *s = find_series(reader, name);
    return s ? s->unit : NULL;
}

static int read_record(const uk_h5io_reader *rd, const series_r *s, size_t k, double *out, size_t n)
{
    int status = UK_OK;
    hid_t fspace = -1, mspace = -1;
    h5_quiet();
    UK_CHECK(k < rd->records, UK_ERR_INPUT, "%s: record %zu asked for, the file has %zu (0..%zu)", rd->path, k,
             rd->records, rd->records ? rd->records - 1 : 0);
    UK_CHECK(out != NULL && n == s->count, UK_ERR_INPUT,
             "%s: series '%s' has %zu values per record, the buffer holds %zu", rd->path, s->name, s->count, n);
    hsize_t start[UK_H5IO_MAX_RANK + 1] = {0}, count[UK_H5IO_MAX_RANK + 1];
    start[0] = (hsize_t)k;
    count[0] = 1;
    for (int i = 1; i <= s->rank; i++) count[i] = s->dims[i];
    hsize_t nn = (hsize_t)n;
    H5_CHECK_GOTO((fspace = H5Dget_space(s->ds)) >= 0, UK_ERR_INPUT, "%s: cannot read series '%s'", rd->path,
                  s->name);
    H5_CHECK_GOTO(H5Sselect_hyperslab(fspace, H5S_SELECT_SET, start, NULL, count, NULL) >= 0, UK_ERR_LIB,
                  "%s: cannot select record %zu of '%s'", rd->path, k, s->name);
    H5_CHECK_GOTO((mspace = H5Screate_simple(1, &nn, NULL)) >= 0, UK_ERR_LIB, "%s: cannot make a dataspace",
                  rd->path);
    H5_CHECK_GOTO(H5Dread(s->ds, H5T_NATIVE_DOUBLE, mspace, fspace, H5P_DEFAULT, out) >= 0, UK_ERR_INPUT,
                  "%s: cannot read record %zu of series '%s'", rd->path, k, s->name);
cleanup:
    close_id(mspace);
    close_id(fspace);
    return status;
}

int uk_h5io_reader_time(const uk_h5io_reader *reader, size_t k, double *t)
{
    UK_CHECK(reader != NULL && t != NULL, UK_ERR_INPUT, "uk_h5io_reader_time: no reader or output");
    return read_record(reader, &reader->time, k, t, 1);
}

int uk_h5io_reader_read(const uk_h5io_reader *reader, const char *name, size_t k, double *out, size_t n)
{
    UK_CHECK(reader != NULL, UK_ERR_INPUT, "uk_h5io_reader_read: no reader");
    const series_r *s = find_series(reader, name);
    if (!s) return no_series(reader, name);
    return read_record(reader, s, k, out, n);
}
