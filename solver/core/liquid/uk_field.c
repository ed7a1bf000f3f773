#include "uk_field.h"

#include <stdlib.h>
#include <string.h>

#include "uk_error.h"
#include "uk_velocity.h"

void uk_field_velocity(const uk_mesh *m, const uk_bem_nodes *bn, const double *phi, const double *q, double *vel,
                       double *wsum)
{
    uk_velocity_nodal(m, bn->tri_nodes, phi, q, UK_VELOCITY_ALL_TAGS, vel, wsum);
}

int uk_field_buffers_alloc(uk_field_buffers *b, size_t n)
{
    memset(b, 0, sizeof *b);
    const size_t m = n ? n : 1;
    b->nodes = calloc(3 * m, sizeof *b->nodes);
    b->phi = calloc(m, sizeof *b->phi);
    b->q = calloc(m, sizeof *b->q);
    b->eta = calloc(m, sizeof *b->eta);
    b->pressure = calloc(m, sizeof *b->pressure);
    b->velocity = calloc(3 * m, sizeof *b->velocity);
    b->wsum = calloc(m, sizeof *b->wsum);
    if (b->nodes && b->phi && b->q && b->eta && b->pressure && b->velocity && b->wsum) return UK_OK;
    uk_field_buffers_free(b);
    return UK_ERROR(UK_ERR_NOMEM, "out of memory for the fields of %zu nodes", n);
}

void uk_field_buffers_free(uk_field_buffers *b)
{
    double *all[] = {b->nodes, b->phi, b->q, b->eta, b->pressure, b->velocity, b->wsum};
    for (size_t k = 0; k < sizeof all / sizeof *all; k++) free(all[k]);
    memset(b, 0, sizeof *b);
}

void uk_field_node_values(const uk_bem_nodes *bn, const double *phi_all, const double *q_all, double *phi, double *q)
{
    for (size_t i = 0; i < bn->n; i++) {
        const size_t mn = (size_t)bn->mesh_node[i];
        if (i == (size_t)bn->first_copy[mn]) {
            phi[mn] = phi_all[i];
            q[mn] = q_all[i];
        }
        if (bn->dirichlet[i]) q[mn] = q_all[i]; /* the surface copy's flux */
    }
}

double uk_field_kinetic_sum(const uk_bem_nodes *bn, const double *phi_all, const double *q_all)
{
    double ke = 0.0;
    for (size_t i = 0; i < bn->n; i++) ke += phi_all[i] * q_all[i] * bn->weight[i];
    return ke;
}

void uk_field_output(const uk_field_buffers *b, double kinetic, double potential, double volume, uk_surface_fields *out)
{
    out->nodes = b->nodes;
    out->phi = b->phi;
    out->q = b->q;
    out->eta = b->eta;
    out->pressure = b->pressure;
    out->velocity = b->velocity;
    out->energy[0] = kinetic;
    out->energy[1] = potential;
    out->energy[2] = kinetic + potential;
    out->volume = volume;
}
