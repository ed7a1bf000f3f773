/* uk_field — fields on the mesh nodes derived from a BEM solution, shared by
 * every liquid model (linear and nonlinear surface, the liquid with a roof). */
#ifndef UK_FIELD_H
#define UK_FIELD_H

#include "uk_bem.h"
#include "uk_mesh.h"
#include "uk_surface.h"

/* Liquid velocity grad(phi) at every mesh node, m/s: per triangle the
 * tangential gradient of the linear phi plus q n (q of the triangle's BEM
 * copy at each corner), averaged on the nodes by triangle area.  phi and q
 * have one entry per BEM node; vel[n_nodes][3] and the workspace
 * wsum[n_nodes] are the caller's.  No allocation. */
void uk_field_velocity(const uk_mesh *mesh, const uk_bem_nodes *nodes, const double *phi, const double *q,
                       double *vel, double *wsum);

/* The mesh-node field arrays a liquid model hands out (uk_surface_fields). */
typedef struct {
    double *nodes;    /* [N][3] m, node positions (moved) */
    double *phi, *q;  /* [N] m^2/s, m/s */
    double *eta;      /* [N] m */
    double *pressure; /* [N] Pa */
    double *velocity; /* [N][3] m/s */
    double *wsum;     /* [N] workspace of uk_field_velocity */
} uk_field_buffers;

int uk_field_buffers_alloc(uk_field_buffers *b, size_t n_nodes);
void uk_field_buffers_free(uk_field_buffers *b);

/* phi and q of the mesh nodes from the BEM nodes' phi_all, q_all: a node's
 * first copy, and q from its Dirichlet copy where it has one. */
void uk_field_node_values(const uk_bem_nodes *bn, const double *phi_all, const double *q_all, double *phi, double *q);

/* Sum of phi q w over the BEM nodes, m^5/s^2: twice the kinetic energy over rho. */
double uk_field_kinetic_sum(const uk_bem_nodes *bn, const double *phi_all, const double *q_all);

/* Point out at the buffers with the energies (J) and the volume (m^3). */
void uk_field_output(const uk_field_buffers *b, double kinetic, double potential, double volume,
                     uk_surface_fields *out);

#endif
