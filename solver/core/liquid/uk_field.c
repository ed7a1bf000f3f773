#include "uk_field.h"

#include <stdlib.h>
#include <string.h>

#include "uk_error.h"

void uk_field_velocity(const uk_mesh *m, const uk_bem_nodes *bn, const double *phi, const double *q, double *vel,
                       double *wsum)
{
    memset(vel, 0, 3 * m->n_nodes * sizeof *vel);
    memset(wsum, 0, m->n_nodes * sizeof *wsum);
    for (size_t t = 0; t < m->n_tris; t++) {
        const int32_t *v = &m->tris[3 * t];
        double n[3], area;
        uk_mesh_triangle_normal(m, t, n, &area);
        if (area <= 0.0) continue;
        /* grad N_k = n x (opposite edge) / (2 area) for a counter-clockwise triangle */
        double grad[3] = {0.0, 0.0, 0.0};
        for (int k = 0; k < 3; k++) {
            const double *p1 = &m->nodes[3 * (size_t)v[(k + 1) % 3]], *p2 = &m->nodes[3 * (size_t)v[(k + 2) % 3]];
            const double e[3] = {p2[0] - p1[0], p2[1] - p1[1], p2[2] - p1[2]};
            const double gN[3] = {n[1] * e[2] - n[2] * e[1], n[2] * e[0] - n[0] * e[2], n[0] * e[1] - n[1] * e[0]};
            const double f = phi[bn->tri_nodes[3 * t + k]];
            for (int d = 0; d < 3; d++) grad[d] += f * gN[d] / (2.0 * area);
        }
        for (int k = 0; k < 3; k++) {
            const double qk = q[bn->tri_nodes[3 * t + k]];
            for (int d = 0; d < 3; d++) vel[3 * (size_t)v[k] + d] += area * (grad[d] + qk * n[d]);
            wsum[v[k]] += area;
        }
    }
    for (size_t i = 0; i < m->n_nodes; i++)
        if (wsum[i] > 0.0)
            for (int d = 0; d < 3; d++) vel[3 * i + d] /= wsum[i];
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
