/* uk_h5io_case — the case groups (/mesh, /roof, /scene) of case and results
 * files, and the case file itself (written to "<path>.tmp", then renamed). */
#include "uk_h5io_impl.h"

#include <errno.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "uk_error.h"

/* Names stored in the files; the index is the stored value.  They are part of
 * the file format (docs/formats.md): never reorder, only append. */
static const char *const tag_names[UK_TAG_COUNT] = {"wall", "bottom", "surface", "roof"};
#define N_PARTS 3
static const char *const part_names[N_PARTS] = {"deck", "pontoon", "top_deck"};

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
    UK_CALL(uk_h5_attr_write_string(ds, attr, buf, file));
    for (int i = 0; i < n; i++) UK_CALL(uk_h5_attr_write_int(ds, names[i], i, file));
    return UK_OK;
}

/* /mesh, /roof and /scene into an open file. */
int uk_h5_write_case(hid_t file, const uk_mesh *mesh, const uk_roof *roof,
                     const char *scene_text, const char *scene_file, const char *path)
{
    int status = UK_OK;
    hid_t g = -1, ds = -1;
    if (mesh) {
        H5_CHECK_GOTO((g = uk_h5_group_create(file, "mesh")) >= 0,
                      UK_ERR_IO, "%s: cannot create group /mesh", path);
        hsize_t dn[2] = {mesh->n_nodes, 3}, dt[2] = {mesh->n_tris, 3}, d1[1] = {mesh->n_tris};
        UK_CALL_GOTO(uk_h5_dataset_write(g, "nodes", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, 2, dn, mesh->nodes,
                                         path, &ds));
        UK_CALL_GOTO(uk_h5_attr_write_string(ds, "unit", "m", path));
        uk_h5_close(ds);
        ds = -1;
        UK_CALL_GOTO(uk_h5_dataset_write(g, "triangles", H5T_STD_I32LE, H5T_NATIVE_INT32, 2, dt,
                                         mesh->tris, path, NULL));
        UK_CALL_GOTO(uk_h5_dataset_write(g, "triangle_tags", H5T_STD_I32LE, H5T_NATIVE_INT32, 1, d1,
                                         mesh->tags, path, &ds));
        UK_CALL_GOTO(write_enum_names(ds, "tag_names", tag_names, UK_TAG_COUNT, path));
        uk_h5_close(ds);
        ds = -1;
        uk_h5_close(g);
        g = -1;
    }
    if (roof) {
        H5_CHECK_GOTO((g = uk_h5_group_create(file, "roof")) >= 0,
                      UK_ERR_IO, "%s: cannot create group /roof", path);
        hsize_t d3[2] = {roof->n, 3}, d1[1] = {roof->n};
        UK_CALL_GOTO(uk_h5_dataset_write(g, "positions", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, 2, d3,
                                         roof->positions, path, &ds));
        UK_CALL_GOTO(uk_h5_attr_write_string(ds, "unit", "m", path));
        uk_h5_close(ds);
        ds = -1;
        UK_CALL_GOTO(uk_h5_dataset_write(g, "radii", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, 1, d1, roof->radii,
                                         path, &ds));
        UK_CALL_GOTO(uk_h5_attr_write_string(ds, "unit", "m", path));
        uk_h5_close(ds);
        ds = -1;
        UK_CALL_GOTO(uk_h5_dataset_write(g, "layer", H5T_STD_I32LE, H5T_NATIVE_INT32, 1, d1, roof->layer,
                                         path, NULL));
        UK_CALL_GOTO(uk_h5_dataset_write(g, "part", H5T_STD_I32LE, H5T_NATIVE_INT32, 1, d1, roof->part,
                                         path, &ds));
        UK_CALL_GOTO(write_enum_names(ds, "part_names", part_names, N_PARTS, path));
        uk_h5_close(ds);
        ds = -1;
        UK_CALL_GOTO(uk_h5_attr_write_double(g, "mass", roof->mass, path));
        UK_CALL_GOTO(uk_h5_attr_write_double(g, "draft", roof->draft, path));
        UK_CALL_GOTO(uk_h5_attr_write_double(g, "footprint_area", roof->footprint_area, path));
        UK_CALL_GOTO(uk_h5_attr_write_int(g, "n_layers", roof->n_layers, path));
        uk_h5_close(g);
        g = -1;
    }
    {
        H5_CHECK_GOTO((g = uk_h5_group_create(file, "scene")) >= 0,
                      UK_ERR_IO, "%s: cannot create group /scene", path);
        const char *text = scene_text ? scene_text : "";
        size_t len = strlen(text);
        hid_t type = uk_h5_string_type(len), space = H5Screate(H5S_SCALAR), dcpl = uk_h5_dcpl();
        if (type >= 0 && space >= 0 && dcpl >= 0)
            ds = H5Dcreate2(g, "text", type, space, H5P_DEFAULT, dcpl, H5P_DEFAULT);
        uk_h5_close(dcpl);
        int ok = ds >= 0 && H5Dwrite(ds, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, len ? text : "\0") >= 0;
        uk_h5_close(type);
        uk_h5_close(space);
        H5_CHECK_GOTO(ok, UK_ERR_IO, "%s: cannot write dataset /scene/text", path);
        uk_h5_close(ds);
        ds = -1;
        UK_CALL_GOTO(uk_h5_attr_write_string(g, "file", scene_file, path));
    }
cleanup:
    uk_h5_close(ds);
    uk_h5_close(g);
    return status;
}
/* ---- case files: write ---------------------------------------------------------- */

int uk_h5io_case_write(const char *path, const uk_mesh *mesh, const uk_roof *roof,
                       const char *scene_text, const char *scene_file)
{
    return uk_h5io_case_write_excited(path, mesh, roof, scene_text, scene_file, NULL, 0);
}

int uk_h5io_case_write_excited(const char *path, const uk_mesh *mesh, const uk_roof *roof, const char *scene_text,
                               const char *scene_file, const uk_h5io_excitation *excitation, size_t n_excitation)
{
    int status = UK_OK;
    char *tmp = NULL;
    hid_t fapl = -1, file = -1;
    int created = 0;
    uk_h5_quiet();
    UK_CHECK(path && *path, UK_ERR_INPUT, "uk_h5io_case_write: no file name given");
    UK_CHECK(mesh != NULL, UK_ERR_INPUT, "%s: cannot write a case file without a mesh", path);
    size_t n = strlen(path) + 5;
    UK_CHECK_GOTO(tmp = malloc(n), UK_ERR_NOMEM, "out of memory");
    snprintf(tmp, n, "%s.tmp", path);

    /* the latest file format, as results files: every object header, the
     * superblock and the group indexes carry a checksum, so damaged metadata
     * fails to open instead of reaching libhdf5's decoders (which over-read
     * on some damaged headers of the earliest format, fuzz/fuzz_h5.c) */
    H5_CHECK_GOTO((fapl = uk_h5_fapl(1)) >= 0, UK_ERR_LIB, "%s: cannot make file access properties", path);
    H5_CHECK_GOTO((file = uk_h5_file_create(tmp, fapl)) >= 0, UK_ERR_IO,
                  "cannot create case file %s (writing %s first)", path, tmp);
    created = 1;
    UK_CALL_GOTO(uk_h5_attr_write_string(file, "format", UK_H5_CASE_FORMAT, path));
    UK_CALL_GOTO(uk_h5_attr_write_int(file, "format_version", UK_H5_FORMAT_VERSION, path));
    UK_CALL_GOTO(uk_h5_write_case(file, mesh, roof, scene_text, scene_file, path));
    UK_CALL_GOTO(uk_h5_excitation_write(file, "/" UK_H5IO_EXCITATION, excitation, n_excitation, path));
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
    uk_h5_close(file);
    uk_h5_close(fapl);
    if (created && tmp) remove(tmp); /* no half-written file stays behind */
    free(tmp);
    return status;
}

/* ---- case groups: read ---------------------------------------------------------- */

/* Map the stored enum values of an int array to ours by the names in attribute `attr`. */
static int remap_enum(hid_t ds, const char *attr, const char *const *names, int n_names,
                      int32_t *values, size_t n, const char *what, const char *file)
{
    int status = UK_OK;
    char *list = NULL;
    int map[64];
    int n_map = 0;
    UK_CALL_GOTO(uk_h5_attr_read_string(ds, attr, what, file, &list));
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
    UK_CALL_GOTO(uk_h5_dataset_open_checked(g, "nodes", "/mesh", H5T_FLOAT, 2, w3, dn, path, &ds));
    uk_h5_close(ds);
    ds = -1;
    UK_CALL_GOTO(uk_h5_dataset_open_checked(g, "triangles", "/mesh", H5T_INTEGER, 2, w3, dt, path, &ds));
    uk_h5_close(ds);
    ds = -1;
    UK_CALL_GOTO(uk_mesh_create((size_t)dn[0], (size_t)dt[0], &m));
    UK_CALL_GOTO(uk_h5_dataset_open_checked(g, "nodes", "/mesh", H5T_FLOAT, 2, dn, NULL, path, &ds));
    UK_CALL_GOTO(uk_h5_dataset_read_all(ds, H5T_NATIVE_DOUBLE, m->nodes, dn[0] * 3, "/mesh/nodes", path));
    uk_h5_close(ds);
    ds = -1;
    UK_CALL_GOTO(uk_h5_dataset_open_checked(g, "triangles", "/mesh", H5T_INTEGER, 2, dt, NULL, path, &ds));
    UK_CALL_GOTO(uk_h5_dataset_read_all(ds, H5T_NATIVE_INT32, m->tris, dt[0] * 3, "/mesh/triangles", path));
    uk_h5_close(ds);
    ds = -1;
    for (size_t i = 0; i < 3 * m->n_tris; i++)
        UK_CHECK_GOTO(m->tris[i] >= 0 && (size_t)m->tris[i] < m->n_nodes, UK_ERR_INPUT,
                      "%s: /mesh/triangles[%zu][%zu] = %d is not a node index (0..%zu)", path, i / 3,
                      i % 3, (int)m->tris[i], m->n_nodes - 1);
    hsize_t w1[1] = {dt[0]};
    UK_CALL_GOTO(uk_h5_dataset_open_checked(g, "triangle_tags", "/mesh", H5T_INTEGER, 1, w1, NULL, path, &ds));
    UK_CALL_GOTO(uk_h5_dataset_read_all(ds, H5T_NATIVE_INT32, m->tags, dt[0], "/mesh/triangle_tags", path));
    UK_CALL_GOTO(remap_enum(ds, "tag_names", tag_names, UK_TAG_COUNT, m->tags, m->n_tris,
                            "/mesh/triangle_tags", path));
    *out = m;
    m = NULL;
cleanup:
    uk_mesh_destroy(&m);
    uk_h5_close(ds);
    uk_h5_close(g);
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
    UK_CALL_GOTO(uk_h5_dataset_open_checked(g, "positions", "/roof", H5T_FLOAT, 2, w3, dp, path, &ds));
    UK_CALL_GOTO(uk_roof_create((size_t)dp[0], &r));
    UK_CALL_GOTO(uk_h5_dataset_read_all(ds, H5T_NATIVE_DOUBLE, r->positions, dp[0] * 3, "/roof/positions", path));
    uk_h5_close(ds);
    ds = -1;
    hsize_t w1[1] = {dp[0]};
    UK_CALL_GOTO(uk_h5_dataset_open_checked(g, "radii", "/roof", H5T_FLOAT, 1, w1, NULL, path, &ds));
    UK_CALL_GOTO(uk_h5_dataset_read_all(ds, H5T_NATIVE_DOUBLE, r->radii, dp[0], "/roof/radii", path));
    uk_h5_close(ds);
    ds = -1;
    UK_CALL_GOTO(uk_h5_dataset_open_checked(g, "layer", "/roof", H5T_INTEGER, 1, w1, NULL, path, &ds));
    UK_CALL_GOTO(uk_h5_dataset_read_all(ds, H5T_NATIVE_INT32, r->layer, dp[0], "/roof/layer", path));
    uk_h5_close(ds);
    ds = -1;
    UK_CALL_GOTO(uk_h5_dataset_open_checked(g, "part", "/roof", H5T_INTEGER, 1, w1, NULL, path, &ds));
    UK_CALL_GOTO(uk_h5_dataset_read_all(ds, H5T_NATIVE_INT32, r->part, dp[0], "/roof/part", path));
    UK_CALL_GOTO(remap_enum(ds, "part_names", part_names, N_PARTS, r->part, r->n, "/roof/part", path));
    uk_h5_close(ds);
    ds = -1;
    int32_t nl = 0;
    UK_CALL_GOTO(uk_h5_attr_read_number(g, "mass", H5T_NATIVE_DOUBLE, &r->mass, "/roof", path));
    UK_CALL_GOTO(uk_h5_attr_read_number(g, "draft", H5T_NATIVE_DOUBLE, &r->draft, "/roof", path));
    UK_CALL_GOTO(uk_h5_attr_read_number(g, "footprint_area", H5T_NATIVE_DOUBLE, &r->footprint_area, "/roof", path));
    UK_CALL_GOTO(uk_h5_attr_read_number(g, "n_layers", H5T_NATIVE_INT32, &nl, "/roof", path));
    r->n_layers = (int)nl;
    *out = r;
    r = NULL;
cleanup:
    uk_roof_destroy(&r);
    uk_h5_close(ds);
    uk_h5_close(g);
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
        UK_CALL_GOTO(uk_h5_read_string(ds, 0, "/scene/text", path, text));
    }
    if (name) UK_CALL_GOTO(uk_h5_attr_read_string(g, "file", "/scene", path, name));
cleanup:
    uk_h5_close(ds);
    uk_h5_close(g);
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
    uk_h5_quiet();
    if (mesh) *mesh = NULL;
    if (roof) *roof = NULL;
    if (scene_text) *scene_text = NULL;
    if (scene_file) *scene_file = NULL;
    UK_CHECK(path && *path, UK_ERR_INPUT, "uk_h5io_case_read: no file name given");
    UK_CALL_GOTO(uk_h5_open_read(path, "case file", &file));
    UK_CALL_GOTO(uk_h5_check_format(file, path, "case file", UK_H5_CASE_FORMAT, UK_H5_RESULTS_FORMAT));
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
    uk_h5_close(file);
    uk_mesh_destroy(&m);
    uk_roof_destroy(&r);
    free(text);
    free(name);
    return status;
}
