/* uk_series — probe time series from a results file's node positions.
 *
 * Wave-height probes: the liquid surface is the set of triangles tagged
 * UK_TAG_SURFACE and UK_TAG_ROOF that face up or down in the initial mesh
 * (the roof's vertical rim, whose xy-projection is a line, is left out).  A
 * probe at (x, y) reads the triangle whose xy-projection contains it and
 * interpolates a per-node value barycentrically; a probe outside every
 * projected triangle (a probe on a curved wall lies outside the chordal
 * polygon) reads the nearest point, in xy, of the surface's boundary edges
 * (edges used by one surface triangle: the contact line) and interpolates
 * linearly along that edge.  See docs/post.md.
 *
 * Locations are found once and kept while the surface nodes do not move
 * horizontally (linear mode); when they move (nonlinear mode) each probe is
 * looked up again, first in its previous triangle.  Evaluating allocates
 * nothing.
 */
#ifndef UK_SERIES_H
#define UK_SERIES_H

#include <stddef.h>

#include "uk_mesh.h"
#include "uk_roof.h"

typedef struct uk_series_probes uk_series_probes;

/* How a probe was read at the last uk_series_probes_eval. */
typedef enum {
    UK_SERIES_UNLOCATED = 0, /* not evaluated yet */
    UK_SERIES_TRIANGLE = 1,  /* inside (or on) a surface triangle */
    UK_SERIES_EDGE = 2       /* outside: nearest point of a boundary edge (contact line) */
} uk_series_where;

/* Prepare `n` probes at xy[n][2] (m) on the surface of `mesh` (its
 * connectivity and tags are copied; its initial node positions choose the
 * surface triangles).  `names` (NULL allowed) name the probes in messages.
 * UK_ERR_INPUT when the mesh has no surface or roof triangle. */
int uk_series_probes_create(const uk_mesh *mesh, size_t n, const double *xy,
                            const char *const *names, uk_series_probes **out);
void uk_series_probes_destroy(uk_series_probes **probes);

/* Interpolate at every probe: out[i] for node positions nodes[n_nodes][3]
 * (m, the record's "nodes") and per-node values values[n_nodes] (NULL = the
 * node's z, m).  UK_ERR_INPUT when a probe lies farther outside the surface
 * than half the longest boundary edge (not a chordal gap: a misplaced probe),
 * UK_ERR_NUMERIC on non-finite positions. */
int uk_series_probes_eval(uk_series_probes *probes, const double *nodes, const double *values,
                          double *out);

/* Where probe i was read at the last evaluation, and its xy distance (m) to
 * the surface (0 inside a triangle). */
uk_series_where uk_series_probes_where(const uk_series_probes *probes, size_t i, double *distance);

/* Full searches over all surface triangles done so far (counting one per
 * probe that was not found in its previous triangle; for tests: a surface
 * that does not move horizontally is searched once per probe). */
size_t uk_series_probes_searches(const uk_series_probes *probes);

/* The probes' surface (its triangles, at node positions nodes[n_nodes][3],
 * m) seen from above: its area-weighted centroid (x, y), and the x range of
 * its intersection with the line y = y0: the triangles' crossings joined
 * where they touch, so the ends lie on the surface's edge; of several pieces
 * (a surface round a central column) the longest.  UK_ERR_INPUT when the
 * line misses the surface. */
void uk_series_probes_centroid(const uk_series_probes *probes, const double *nodes, double *x, double *y);
int uk_series_probes_line(const uk_series_probes *probes, const double *nodes, double y0, double *x_min,
                          double *x_max);

/* The roof particle tracked for the point (x, y) (m): the particle nearest
 * in xy; among particles at that same xy distance (a column of layers,
 * within 1e-6 of the particle radius) the highest one (largest z), so that a
 * point on a deck reads the deck's top.  Ties go to the lowest index.
 * Positions are the roof's initial ones.  UK_ERR_INPUT for an empty roof. */
int uk_series_track_nearest(const uk_roof *roof, double x, double y, size_t *index);

#endif
