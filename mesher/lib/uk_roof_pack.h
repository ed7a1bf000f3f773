/* uk_roof_pack — the scene's roof packed into layered rigid spheres
 * (the rule: solver/core/case/uk_roof.h, docs/packing.md). */
#ifndef UK_ROOF_PACK_H
#define UK_ROOF_PACK_H

#include "uk_roof.h"
#include "uk_scene.h"

/* Pack the scene's roof.  *out is NULL when the scene has no roof section. */
int uk_roof_pack(const uk_scene *scene, uk_roof **out);

/* Half-size of the roof footprint: its radius for a cylinder tank; for a box
 * the half-length along x and half-width along y. */
void uk_roof_footprint(const uk_scene *scene, double *half_x, double *half_y);

#endif
