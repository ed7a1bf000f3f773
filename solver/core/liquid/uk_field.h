/* uk_field — fields on the mesh nodes derived from a BEM solution, shared by
 * the liquid models (linear surface, coupled roof). */
#ifndef UK_FIELD_H
#define UK_FIELD_H

#include "uk_bem.h"
#include "uk_mesh.h"

/* Liquid velocity grad(phi) at every mesh node, m/s: per triangle the
 * tangential gradient of the linear phi plus q n (q of the triangle's BEM
 * copy at each corner), averaged on the nodes by triangle area.  phi and q
 * have one entry per BEM node; vel[n_nodes][3] and the workspace
 * wsum[n_nodes] are the caller's.  No allocation. */
void uk_field_velocity(const uk_mesh *mesh, const uk_bem_nodes *nodes, const double *phi, const double *q,
                       double *vel, double *wsum);

#endif
