/* uk_hoop — the circumferential (hoop) force of a ring-shaped pontoon
 * through radial cuts (docs/post.md, "Roof").
 *
 * A cut at angle theta is the vertical half-plane from the tank's axis
 * (x = y = 0) through (cos theta, sin theta).  A pore spring crosses it when
 * its two particles, at rest, lie on either side of the plane through the
 * axis, with the crossing point on the cut's side of the axis; a particle on
 * the plane counts as lying ahead of it (e_theta . x >= 0), so a chain of
 * springs through a particle on the cut is counted once.  The hoop force
 * through the cut is
 *     N(theta) = sum over crossing springs of F_j (d_j . e_theta) s_j,
 * F_j the spring's normal force (tension > 0), d_j the unit vector from its
 * first particle to its second at the record's positions, e_theta =
 * (-sin theta, cos theta, 0), s_j = +1 when the spring goes from behind the
 * plane to ahead of it, -1 otherwise: tension positive, N.
 */
#ifndef UK_HOOP_H
#define UK_HOOP_H

#include <stddef.h>
#include <stdint.h>

typedef struct uk_hoop uk_hoop;

/* Prepare n_cuts cuts at angles_deg[n_cuts] (degrees about the z axis) over
 * the springs pairs[n_bonds][2] for which use[j] != 0 (use NULL: all), with
 * the particles at rest at rest[][3] (m). */
int uk_hoop_create(size_t n_bonds, const int32_t *pairs, const unsigned char *use, const double *rest,
                   size_t n_cuts, const double *angles_deg, uk_hoop **out);
void uk_hoop_destroy(uk_hoop **hoop);

/* Springs that cross cut c. */
size_t uk_hoop_crossings(const uk_hoop *hoop, size_t c);

/* hoop_force[n_cuts] (N) for the particle positions pos[][3] (m) and the
 * springs' normal forces force[n_bonds] (N, tension > 0).  Allocates nothing. */
void uk_hoop_eval(const uk_hoop *hoop, const double *pos, const double *force, double *hoop_force);

#endif
