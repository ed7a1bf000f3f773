/* uk_vtk — legacy VTK (version 3.0) files written by hand, for ParaView.
 *
 * Every writer writes "<path>.tmp" and renames it to <path> when complete, so a
 * failed write leaves no half-written file.  Data are binary (big-endian
 * float64/float32/int32, the default) or ASCII with %.17g (float arrays
 * %.9g): both round-trip their values exactly (docs/formats.md).  Non-finite values are
 * refused (UK_ERR_NUMERIC naming the array and index): the legacy reader
 * cannot parse "nan"/"inf".  Array names must be 1..63 characters without
 * whitespace (the legacy format separates tokens by blanks).
 */
#ifndef UK_VTK_H
#define UK_VTK_H

#include <stddef.h>
#include <stdint.h>

#include "uk_mesh.h"
#include "uk_roof.h"

typedef enum {
    UK_VTK_BINARY = 0, /* the legacy format's BINARY: about half the size of ASCII, 3x faster to write */
    UK_VTK_ASCII = 1   /* text, for reading by eye or diffing */
} uk_vtk_encoding;

/* How a file is written: the header's title line (NULL = the writer's
 * default), the encoding, and the points' type (double, or float when
 * points_float32: positions from float32 data).  A NULL style = default
 * title, binary, double points. */
typedef struct {
    const char *title;
    uk_vtk_encoding encoding;
    int points_float32;
} uk_vtk_style;

/* A named data array: `components` = 1 (SCALARS) or 3 (VECTORS);
 * values[n][components], n = number of points (point data) or cells (cell
 * data).  Written as double, or as float when `float32` (values that were
 * stored as float32 come out exactly; others are rounded to float). */
typedef struct {
    const char *name;
    int components;
    const double *values;
    int float32;
} uk_vtk_field;

/* The boundary mesh as POLYDATA (triangles as POLYGONS).  Cell data: "tag"
 * (int, uk_tag) plus cell_fields (one value per triangle); point data:
 * point_fields (one value per node).  `nodes` overrides mesh->nodes (moved
 * surface nodes, [n_nodes][3] m) when non-NULL.  The default title is
 * "ukiyane mesh". */
int uk_vtk_write_mesh(const char *path, const uk_mesh *mesh, const double *nodes,
                      const uk_vtk_field *point_fields, size_t n_point_fields,
                      const uk_vtk_field *cell_fields, size_t n_cell_fields, const uk_vtk_style *style);

/* Optional bonds between particles, written as line cells. */
typedef struct {
    const int32_t *pairs;         /* [n][2] zero-based particle indices */
    size_t n;
    const uk_vtk_field *fields;   /* cell data per bond (1 or 3 components) */
    size_t n_fields;
} uk_vtk_bonds;

/* The roof particles as UNSTRUCTURED_GRID: one VTK_VERTEX cell per particle,
 * then (when bonds != NULL) one VTK_LINE cell per bond.  Point data: "radius"
 * (m), "layer" (int), "part" (int, uk_roof_part) and `fields` (one value per
 * particle).  Cell data (always): "cell_kind" (int, 0 = particle, 1 = bond);
 * with bonds, each bond field is written with value 0 on the particle cells.
 * `positions` overrides roof->positions when non-NULL. */
int uk_vtk_write_particles(const char *path, const uk_roof *roof, const double *positions,
                           const uk_vtk_field *fields, size_t n_fields, const uk_vtk_bonds *bonds,
                           const uk_vtk_style *style);

/* A ParaView ".vtk.series" file: {"file-series-version":"1.0","files":[
 * {"name":names[i],"time":times[i]},...]}.  Names are relative to the series
 * file's folder; times (s) must be finite. */
int uk_vtk_write_series(const char *path, const char *const *names, const double *times, size_t n);

#endif
