/* uk_mesh_fit — the meshed liquid boundary against the scene that asked for
 * it, after meshing: a .geo tank's still level and depth against
 * tank.liquid_depth.  Needs only the mesh (no gmsh). */
#ifndef UK_MESH_FIT_H
#define UK_MESH_FIT_H

#include <stddef.h>

#include "uk_mesh.h"
#include "uk_scene.h"

/* shape geo: the "surface" group must lie at z = 0 and the liquid reach down
 * to z = -tank.liquid_depth (to 1e-3 of it); UK_ERR_INPUT at tank.geo or
 * tank.liquid_depth naming both values.  UK_OK for other shapes. */
int uk_mesh_fit_check_level(const uk_scene *scene, const uk_mesh *mesh);

#endif
