/* uk_loads — tank loads from the liquid's pressure on the boundary mesh.
 *
 * Dynamic (hydrodynamic) pressure: the gauge pressure minus the hydrostatic
 * pressure of the still liquid, p_dyn = p + rho g z (z = 0 the still level;
 * on the free surface, where p = 0, it is rho g eta).  Force and moment of a
 * pressure on the wall and bottom triangles: the pressure is linear over each
 * flat triangle, so the integrals are exact:
 *   F = sum (p1 + p2 + p3) / 3 S,
 *   M = sum P x S,  P = (sum p_i (r_i - b) + (sum p_i)(sum (r_i - b))) / 12,
 * with S = (B - A) x (C - A) / 2 the triangle's vector area (out of the
 * liquid) and b the moment's reference point.  F and M are what the liquid
 * exerts on the tank (docs/post.md, "Tank loads").
 */
#ifndef UK_LOADS_H
#define UK_LOADS_H

#include <stddef.h>

#include "uk_mesh.h"

/* p_dyn[i] = p[i] + rho g z_i for the n nodes at nodes[n][3] (Pa). */
void uk_loads_dynamic_pressure(size_t n, const double *nodes, const double *p, double rho, double g, double *p_dyn);

/* Force (N) and moments (N m, about base[3]) of the nodal pressure p [N]
 * (Pa) over the mesh's wall triangles and over wall plus bottom, at node
 * positions nodes (NULL = the mesh's own).  Any output may be NULL. */
void uk_loads_integrate(const uk_mesh *mesh, const double *nodes, const double *p, const double base[3],
                        double force[3], double moment_wall[3], double moment_total[3]);

#endif
