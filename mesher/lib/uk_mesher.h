/* uk_mesher — the tank's liquid boundary as triangles, by the gmsh C API.
 *
 * Only mesher/lib/uk_gmsh.c includes gmshc.h; everything else sees uk_mesh.
 * Geometry (docs/theory.md, "Geometry"): the liquid volume between the bottom
 * z = -liquid_depth and the still level z = 0; with a roof, the roof's
 * footprint is cut out of the top to the roof's draft, so the liquid surface
 * is the free annulus at z = 0 (tag surface) and the wetted roof bottom at
 * z = -draft plus its vertical edge (tag roof).
 */
#ifndef UK_MESHER_H
#define UK_MESHER_H

#include "uk_mesh.h"
#include "uk_roof.h"
#include "uk_scene.h"

typedef struct {
    double exact_volume; /* m^3, of the analytic shape (NAN for geo tanks) */
    double seconds;      /* wall time of meshing */
} uk_mesher_report;

/* Mesh the scene's liquid boundary.  `size_scale` multiplies mesh.size and
 * mesh.surface_size (1 = as the scene says; 0.5 = one halving).  `roof` may
 * be NULL (no roof, or the roof is to be ignored).  *out is a new mesh, checked
 * with uk_mesh_check. */
int uk_mesher_build(const uk_scene *scene, const uk_roof *roof, double size_scale,
                    uk_mesh **out, uk_mesher_report *report);

#endif
