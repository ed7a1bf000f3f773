/* uk_mesh_fit — the meshed liquid boundary against the scene that asked for
 * it, after meshing: a .geo tank's still level and depth against
 * tank.liquid_depth (an error), and the smallest triangle angle (a warning
 * below UK_MESH_FIT_MIN_ANGLE naming the key that refines it).  Needs only the
 * mesh (no gmsh). */
#ifndef UK_MESH_FIT_H
#define UK_MESH_FIT_H

#include <stddef.h>

#include "uk_mesh.h"
#include "uk_scene.h"

#define UK_MESH_FIT_MIN_ANGLE 10.0 /* deg: below it a triangle is a sliver worth a warning */

/* shape geo: the "surface" group must lie at z = 0 and the liquid reach down
 * to z = -tank.liquid_depth (to 1e-3 of it); UK_ERR_INPUT at tank.geo or
 * tank.liquid_depth naming both values.  UK_OK for other shapes. */
int uk_mesh_fit_check_level(const uk_scene *scene, const uk_mesh *mesh);

/* When the smallest angle is below UK_MESH_FIT_MIN_ANGLE: one line in
 * buf ("smallest triangle angle 9.8 deg ... : mesh.surface_size ..."), 1;
 * else 0 and buf "".  size_scale as given to uk_mesher_build. */
int uk_mesh_fit_angle_warning(const uk_scene *scene, const uk_mesh *mesh, double size_scale, char *buf, size_t n);

#endif
