/* uk_vtk — legacy VTK writers, ASCII or binary (see uk_vtk.h, docs/formats.md). */
#include "uk_vtk.h"

#include <errno.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "uk_error.h"

#define VTK_NAME_MAX 63
#define VTK_VERTEX 1
#define VTK_LINE 3

/* An output file being written as "<path>.tmp". */
typedef struct {
    const char *path;
    char *tmp;
    FILE *f;
} vtk_out;

static int out_open(vtk_out *o, const char *path)
{
    memset(o, 0, sizeof *o);
    UK_CHECK(path && *path, UK_ERR_INPUT, "uk_vtk: no file name given");
    o->path = path;
    size_t n = strlen(path) + 5;
    UK_CHECK(o->tmp = malloc(n), UK_ERR_NOMEM, "out of memory");
    snprintf(o->tmp, n, "%s.tmp", path);
    o->f = fopen(o->tmp, "w");
    if (!o->f) {
        int e = errno;
        int code = UK_ERROR(UK_ERR_IO, "cannot create %s (writing %s first): %s", path, o->tmp, strerror(e));
        free(o->tmp);
        o->tmp = NULL;
        return code;
    }
    return UK_OK;
}

/* Finish: on success (status UK_OK) close and rename into place; otherwise remove the tmp. */
static int out_close(vtk_out *o, int status)
{
    if (!o->tmp) return status;
    if (o->f) {
        int bad = ferror(o->f);
        int e = errno;
        if (fclose(o->f) != 0 && !bad) {
            bad = 1;
            e = errno;
        }
        o->f = NULL;
        if (bad && status == UK_OK)
            status = UK_ERROR(UK_ERR_IO, "cannot write %s: %s", o->tmp, strerror(e));
    }
    if (status == UK_OK && rename(o->tmp, o->path) != 0) {
        int e = errno;
        status = UK_ERROR(UK_ERR_IO, "cannot move %s into place as %s: %s", o->tmp, o->path, strerror(e));
    }
    if (status != UK_OK) remove(o->tmp);
    free(o->tmp);
    o->tmp = NULL;
    return status;
}

/* Values go out as text (ASCII: %.17g, blank-separated, one tuple per line)
 * or as big-endian binary (the legacy format's byte order), with a newline
 * ending each binary block before the next keyword. */
typedef struct {
    FILE *f;
    int binary;
} vtk_w;

static void put_be(vtk_w *w, uint64_t bits, int nbytes)
{
    for (int b = nbytes - 1; b >= 0; b--) putc((int)((bits >> (8 * b)) & 0xffu), w->f);
}

/* One value; `last` ends the tuple (ASCII newline, else a blank). */
static void put_f64(vtk_w *w, double v, int last)
{
    if (w->binary) {
        uint64_t bits;
        memcpy(&bits, &v, sizeof bits);
        put_be(w, bits, 8);
    } else {
        fprintf(w->f, last ? "%.17g\n" : "%.17g ", v);
    }
}

static void put_f32(vtk_w *w, float v, int last)
{
    if (w->binary) {
        uint32_t bits;
        memcpy(&bits, &v, sizeof bits);
        put_be(w, bits, 4);
    } else {
        fprintf(w->f, last ? "%.9g\n" : "%.9g ", (double)v); /* 9 digits round-trip a float */
    }
}

static void put_i32(vtk_w *w, int32_t v, int last)
{
    if (w->binary) put_be(w, (uint32_t)v, 4);
    else fprintf(w->f, last ? "%d\n" : "%d ", (int)v);
}

/* After a block of values. */
static void end_block(vtk_w *w)
{
    if (w->binary) putc('\n', w->f);
}

static void write_header(vtk_w *w, const uk_vtk_style *style, const char *fallback, const char *dataset)
{
    const char *title = style ? style->title : NULL;
    char t[256];
    snprintf(t, sizeof t, "%s", title && *title ? title : fallback);
    for (char *c = t; *c; c++)
        if (*c == '\n' || *c == '\r') *c = ' ';
    fprintf(w->f, "# vtk DataFile Version 3.0\n%s\n%s\nDATASET %s\n", t, w->binary ? "BINARY" : "ASCII", dataset);
}

static int valid_name(const char *name)
{
    size_t n = name ? strlen(name) : 0;
    if (n == 0 || n > VTK_NAME_MAX) return 0;
    for (size_t i = 0; i < n; i++)
        if (name[i] <= ' ' || name[i] == 127) return 0;
    return 1;
}

/* Check a set of fields of n tuples: names valid, unique (also against `reserved`), values finite. */
static int check_fields(const char *path, const char *kind, const uk_vtk_field *fields, size_t n_fields,
                        size_t n, const char *const *reserved)
{
    UK_CHECK(n_fields == 0 || fields != NULL, UK_ERR_INPUT, "%s: %s fields missing", path, kind);
    for (size_t i = 0; i < n_fields; i++) {
        const uk_vtk_field *fl = &fields[i];
        UK_CHECK(valid_name(fl->name), UK_ERR_INPUT,
                 "%s: %s array name '%s' must be 1..%d characters without blanks", path, kind,
                 fl->name ? fl->name : "(null)", VTK_NAME_MAX);
        UK_CHECK(fl->components == 1 || fl->components == 3, UK_ERR_INPUT,
                 "%s: %s array '%s' has %d components, expected 1 (scalar) or 3 (vector)", path, kind,
                 fl->name, fl->components);
        UK_CHECK(n == 0 || fl->values != NULL, UK_ERR_INPUT, "%s: %s array '%s' has no values", path, kind,
                 fl->name);
        for (const char *const *r = reserved; r && *r; r++)
            UK_CHECK(strcmp(fl->name, *r) != 0, UK_ERR_INPUT, "%s: %s array name '%s' is taken by the writer",
                     path, kind, fl->name);
        for (size_t j = 0; j < i; j++)
            UK_CHECK(strcmp(fl->name, fields[j].name) != 0, UK_ERR_INPUT, "%s: %s array '%s' given twice", path,
                     kind, fl->name);
        size_t m = n * (size_t)fl->components;
        for (size_t k = 0; k < m; k++)
            UK_CHECK(isfinite(fl->values[k]), UK_ERR_NUMERIC,
                     "%s: %s array '%s' value %zu (tuple %zu) is not finite (%g)", path, kind, fl->name, k,
                     k / (size_t)fl->components, fl->values[k]);
    }
    return UK_OK;
}

static int check_finite(const char *path, const char *what, const double *v, size_t m)
{
    for (size_t k = 0; k < m; k++)
        UK_CHECK(isfinite(v[k]), UK_ERR_NUMERIC, "%s: %s value %zu (point %zu) is not finite (%g)", path, what, k,
                 k / 3, v[k]);
    return UK_OK;
}

static void write_points(vtk_w *w, const double *xyz, size_t n, int f32)
{
    fprintf(w->f, "POINTS %zu %s\n", n, f32 ? "float" : "double");
    for (size_t k = 0; k < 3 * n; k++) {
        if (f32) put_f32(w, (float)xyz[k], k % 3 == 2);
        else put_f64(w, xyz[k], k % 3 == 2);
    }
    end_block(w);
}

/* Open `path` (as <path>.tmp) and write the header and the points. */
static int begin_file(vtk_out *o, vtk_w *w, const char *path, const uk_vtk_style *style, const char *fallback,
                      const char *dataset, const double *xyz, size_t n)
{
    UK_CALL(out_open(o, path));
    w->f = o->f;
    w->binary = (style ? style->encoding : UK_VTK_BINARY) == UK_VTK_BINARY;
    write_header(w, style, fallback, dataset);
    write_points(w, xyz, n, style && style->points_float32);
    return UK_OK;
}

/* One array of an attribute section (point or cell data): int or double
 * values of `ncomp` components; `pad` tuples of zeros come first (bond fields
 * on the particle cells), then `n` tuples of values. */
typedef struct {
    const char *name;
    int ncomp;
    const double *d;  /* double values, or NULL */
    const int32_t *i; /* int values (when d == NULL), or NULL: every value is `fill` */
    size_t pad, n;
    int fill;
    int f32; /* double values written as float */
} vtk_array;

static void write_tuples(vtk_w *w, const vtk_array *a)
{
    const size_t nc = (size_t)a->ncomp;
    for (size_t k = 0; k < a->pad * nc; k++) {
        if (a->d && a->f32) put_f32(w, 0.0f, k % nc == nc - 1);
        else if (a->d) put_f64(w, 0.0, k % nc == nc - 1);
        else put_i32(w, 0, k % nc == nc - 1);
    }
    for (size_t k = 0; k < a->n * nc; k++) {
        const int last = k % nc == nc - 1;
        if (a->d && a->f32) put_f32(w, (float)a->d[k], last);
        else if (a->d) put_f64(w, a->d[k], last);
        else put_i32(w, a->i ? a->i[k] : a->fill, last); /* no values: every one is `fill` */
    }
    end_block(w);
}

/* An attribute section's arrays.  The legacy reader keeps only the first
 * SCALARS and the first VECTORS of a section unless told otherwise
 * (vtkDataReader::ReadAllScalars is off by default), so the first scalar
 * array is written as SCALARS (the active scalars), the first vector array as
 * VECTORS, and every other array in one FIELD block, which is always read in full. */
static const char *type_name(const vtk_array *a)
{
    return !a->d ? "int" : a->f32 ? "float" : "double";
}

static void write_arrays(vtk_w *w, const vtk_array *a, size_t n)
{
    FILE *f = w->f;
    size_t first_s = n, first_v = n, n_field = 0;
    for (size_t k = 0; k < n; k++) {
        if (a[k].ncomp == 1 && first_s == n) first_s = k;
        else if (a[k].ncomp == 3 && first_v == n) first_v = k;
        else n_field++;
    }
    if (first_s < n) {
        fprintf(f, "SCALARS %s %s 1\nLOOKUP_TABLE default\n", a[first_s].name, type_name(&a[first_s]));
        write_tuples(w, &a[first_s]);
    }
    if (first_v < n) {
        fprintf(f, "VECTORS %s %s\n", a[first_v].name, type_name(&a[first_v]));
        write_tuples(w, &a[first_v]);
    }
    if (n_field == 0) return;
    fprintf(f, "FIELD FieldData %zu\n", n_field);
    for (size_t k = 0; k < n; k++) {
        if (k == first_s || k == first_v) continue;
        fprintf(f, "%s %d %zu %s\n", a[k].name, a[k].ncomp, a[k].pad + a[k].n, type_name(&a[k]));
        write_tuples(w, &a[k]);
    }
}

int uk_vtk_write_mesh(const char *path, const uk_mesh *mesh, const double *nodes,
                      const uk_vtk_field *point_fields, size_t n_point_fields,
                      const uk_vtk_field *cell_fields, size_t n_cell_fields, const uk_vtk_style *style)
{
    static const char *const reserved_cell[] = {"tag", NULL};
    vtk_out o;
    UK_CHECK(mesh != NULL, UK_ERR_INPUT, "uk_vtk_write_mesh: no mesh");
    UK_CHECK(path && *path, UK_ERR_INPUT, "uk_vtk_write_mesh: no file name given");
    const double *xyz = nodes ? nodes : mesh->nodes;
    UK_CALL(check_finite(path, "node coordinate", xyz, 3 * mesh->n_nodes));
    for (size_t t = 0; t < 3 * mesh->n_tris; t++)
        UK_CHECK(mesh->tris[t] >= 0 && (size_t)mesh->tris[t] < mesh->n_nodes, UK_ERR_INPUT,
                 "%s: triangle %zu refers to node %d, the mesh has %zu", path, t / 3, (int)mesh->tris[t],
                 mesh->n_nodes);
    UK_CALL(check_fields(path, "point", point_fields, n_point_fields, mesh->n_nodes, NULL));
    UK_CALL(check_fields(path, "cell", cell_fields, n_cell_fields, mesh->n_tris, reserved_cell));
    const size_t n_cell = 1 + n_cell_fields;
    vtk_array *arr = malloc((n_cell + n_point_fields) * sizeof *arr);
    UK_CHECK(arr, UK_ERR_NOMEM, "out of memory writing %s", path);
    vtk_array *ca = arr, *pa = arr + n_cell;
    ca[0] = (vtk_array){"tag", 1, NULL, mesh->tags, 0, mesh->n_tris, 0, 0};
    for (size_t i = 0; i < n_cell_fields; i++)
        ca[1 + i] = (vtk_array){cell_fields[i].name, cell_fields[i].components, cell_fields[i].values, NULL, 0,
                                mesh->n_tris, 0, cell_fields[i].float32};
    for (size_t i = 0; i < n_point_fields; i++)
        pa[i] = (vtk_array){point_fields[i].name, point_fields[i].components, point_fields[i].values, NULL, 0,
                            mesh->n_nodes, 0, point_fields[i].float32};
    vtk_w w;
    int status = begin_file(&o, &w, path, style, "ukiyane mesh", "POLYDATA", xyz, mesh->n_nodes);
    if (status != UK_OK) {
        free(arr);
        return status;
    }
    FILE *f = o.f;
    fprintf(f, "POLYGONS %zu %zu\n", mesh->n_tris, 4 * mesh->n_tris);
    for (size_t t = 0; t < mesh->n_tris; t++) {
        put_i32(&w, 3, 0);
        for (int k = 0; k < 3; k++) put_i32(&w, mesh->tris[3 * t + k], k == 2);
    }
    end_block(&w);
    fprintf(f, "CELL_DATA %zu\n", mesh->n_tris);
    write_arrays(&w, ca, n_cell);
    if (n_point_fields > 0) {
        fprintf(f, "POINT_DATA %zu\n", mesh->n_nodes);
        write_arrays(&w, pa, n_point_fields);
    }
    free(arr);
    return out_close(&o, UK_OK);
}

int uk_vtk_write_particles(const char *path, const uk_roof *roof, const double *positions,
                           const uk_vtk_field *fields, size_t n_fields, const uk_vtk_bonds *bonds,
                           const uk_vtk_style *style)
{
    static const char *const reserved_point[] = {"radius", "layer", "part", NULL};
    static const char *const reserved_cell[] = {"cell_kind", NULL};
    vtk_out o;
    UK_CHECK(roof != NULL, UK_ERR_INPUT, "uk_vtk_write_particles: no roof");
    UK_CHECK(path && *path, UK_ERR_INPUT, "uk_vtk_write_particles: no file name given");
    const size_t n = roof->n;
    const double *xyz = positions ? positions : roof->positions;
    const size_t nb = bonds ? bonds->n : 0;
    UK_CALL(check_finite(path, "particle coordinate", xyz, 3 * n));
    UK_CALL(check_finite(path, "particle radius", roof->radii, n));
    UK_CALL(check_fields(path, "point", fields, n_fields, n, reserved_point));
    if (bonds) {
        UK_CHECK(nb == 0 || bonds->pairs != NULL, UK_ERR_INPUT, "%s: bonds given without pairs", path);
        for (size_t b = 0; b < 2 * nb; b++)
            UK_CHECK(bonds->pairs[b] >= 0 && (size_t)bonds->pairs[b] < n, UK_ERR_INPUT,
                     "%s: bond %zu refers to particle %d, the roof has %zu", path, b / 2, (int)bonds->pairs[b], n);
        UK_CALL(check_fields(path, "bond", bonds->fields, bonds->n_fields, nb, reserved_cell));
    }
    const size_t nc = n + nb, n_bf = bonds ? bonds->n_fields : 0;
    const size_t n_cell = 1 + n_bf, n_point = 3 + n_fields;
    vtk_array *arr = malloc((n_cell + n_point) * sizeof *arr);
    UK_CHECK(arr, UK_ERR_NOMEM, "out of memory writing %s", path);
    vtk_array *ca = arr, *pa = arr + n_cell;
    /* cell_kind: 0 on the n particle cells (pad), 1 on the bonds */
    ca[0] = (vtk_array){"cell_kind", 1, NULL, NULL, n, nb, 1, 0};
    for (size_t i = 0; i < n_bf; i++)
        ca[1 + i] = (vtk_array){bonds->fields[i].name, bonds->fields[i].components, bonds->fields[i].values, NULL,
                                n, nb, 0, bonds->fields[i].float32};
    pa[0] = (vtk_array){"radius", 1, roof->radii, NULL, 0, n, 0, 0};
    pa[1] = (vtk_array){"layer", 1, NULL, roof->layer, 0, n, 0, 0};
    pa[2] = (vtk_array){"part", 1, NULL, roof->part, 0, n, 0, 0};
    for (size_t i = 0; i < n_fields; i++)
        pa[3 + i] = (vtk_array){fields[i].name, fields[i].components, fields[i].values, NULL, 0, n, 0,
                                fields[i].float32};
    vtk_w w;
    int status = begin_file(&o, &w, path, style, "ukiyane roof particles", "UNSTRUCTURED_GRID", xyz, n);
    if (status != UK_OK) {
        free(arr);
        return status;
    }
    FILE *f = o.f;
    fprintf(f, "CELLS %zu %zu\n", nc, 2 * n + 3 * nb);
    for (size_t i = 0; i < n; i++) {
        put_i32(&w, 1, 0);
        put_i32(&w, (int32_t)i, 1);
    }
    for (size_t b = 0; b < nb; b++) {
        put_i32(&w, 2, 0);
        put_i32(&w, bonds->pairs[2 * b], 0);
        put_i32(&w, bonds->pairs[2 * b + 1], 1);
    }
    end_block(&w);
    fprintf(f, "CELL_TYPES %zu\n", nc);
    for (size_t c = 0; c < nc; c++) put_i32(&w, c < n ? VTK_VERTEX : VTK_LINE, 1);
    end_block(&w);
    fprintf(f, "CELL_DATA %zu\n", nc);
    write_arrays(&w, ca, n_cell);
    fprintf(f, "POINT_DATA %zu\n", n);
    write_arrays(&w, pa, n_point);
    free(arr);
    return out_close(&o, UK_OK);
}

/* A JSON string literal. */
static void json_string(FILE *f, const char *s)
{
    fputc('"', f);
    for (const unsigned char *c = (const unsigned char *)s; *c; c++) {
        if (*c == '"' || *c == '\\')
            fprintf(f, "\\%c", *c);
        else if (*c < 0x20)
            fprintf(f, "\\u%04x", *c);
        else
            fputc(*c, f);
    }
    fputc('"', f);
}

int uk_vtk_write_series(const char *path, const char *const *names, const double *times, size_t n)
{
    vtk_out o;
    UK_CHECK(path && *path, UK_ERR_INPUT, "uk_vtk_write_series: no file name given");
    UK_CHECK(n == 0 || (names && times), UK_ERR_INPUT, "%s: series names or times missing", path);
    for (size_t i = 0; i < n; i++) {
        UK_CHECK(names[i] && *names[i], UK_ERR_INPUT, "%s: file %zu of the series has no name", path, i);
        UK_CHECK(isfinite(times[i]), UK_ERR_NUMERIC, "%s: time of %s is not finite (%g)", path, names[i], times[i]);
    }
    UK_CALL(out_open(&o, path));
    FILE *f = o.f;
    fputs("{\n  \"file-series-version\": \"1.0\",\n  \"files\": [\n", f);
    for (size_t i = 0; i < n; i++) {
        fputs("    {\"name\": ", f);
        json_string(f, names[i]);
        fprintf(f, ", \"time\": %.17g}%s\n", times[i], i + 1 < n ? "," : "");
    }
    fputs("  ]\n}\n", f);
    return out_close(&o, UK_OK);
}
