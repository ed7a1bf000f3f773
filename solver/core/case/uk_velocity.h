/* uk_velocity — the liquid velocity grad(phi) on the mesh nodes from the
 * nodal phi and q, the one formula of the solver (uk_field_velocity, on its
 * BEM copies) and of a results file without a `velocity` series
 * (uk_results_velocity_from_fields, on the stored mesh-node values). */
#ifndef UK_VELOCITY_H
#define UK_VELOCITY_H

#include <stdint.h>

#include "uk_mesh.h"

/* vel[n_nodes][3] (m/s): per triangle the tangential gradient of the linear
 * phi plus q n, averaged on the nodes by triangle area.  phi and q are read
 * at corner[3 t + k] for corner k of triangle t (corner NULL: the mesh node
 * itself).  q is taken on the triangles whose tag is in the bit mask q_tags
 * (1u << tag) and is 0 on the others (a wall fixed in the tank frame).
 * wsum[n_nodes] is workspace.  No allocation. */
void uk_velocity_nodal(const uk_mesh *mesh, const int32_t *corner, const double *phi, const double *q,
                       unsigned q_tags, double *vel, double *wsum);

#define UK_VELOCITY_ALL_TAGS ((1u << UK_TAG_COUNT) - 1u)

#endif
