#include "uk_velocity.h"

#include <string.h>

void uk_velocity_nodal(const uk_mesh *m, const int32_t *corner, const double *phi, const double *q,
                       unsigned q_tags, double *vel, double *wsum)
{
    memset(vel, 0, 3 * m->n_nodes * sizeof *vel);
    memset(wsum, 0, m->n_nodes * sizeof *wsum);
    for (size_t t = 0; t < m->n_tris; t++) {
        const int32_t *v = &m->tris[3 * t];
        const int32_t *at = corner ? &corner[3 * t] : v;
        const int with_q = m->tags ? (q_tags >> m->tags[t]) & 1u : 1;
        double n[3], area;
        uk_mesh_triangle_normal(m, t, n, &area);
        if (area <= 0.0) continue;
        /* grad N_k = n x (opposite edge) / (2 area) for a counter-clockwise triangle */
        double grad[3] = {0.0, 0.0, 0.0};
        for (int k = 0; k < 3; k++) {
            const double *p1 = &m->nodes[3 * (size_t)v[(k + 1) % 3]], *p2 = &m->nodes[3 * (size_t)v[(k + 2) % 3]];
            const double e[3] = {p2[0] - p1[0], p2[1] - p1[1], p2[2] - p1[2]};
            const double gN[3] = {n[1] * e[2] - n[2] * e[1], n[2] * e[0] - n[0] * e[2], n[0] * e[1] - n[1] * e[0]};
            const double f = phi[at[k]];
            for (int d = 0; d < 3; d++) grad[d] += f * gN[d] / (2.0 * area);
        }
        for (int k = 0; k < 3; k++) {
            const double qk = with_q ? q[at[k]] : 0.0;
            for (int d = 0; d < 3; d++) vel[3 * (size_t)v[k] + d] += area * (grad[d] + qk * n[d]);
            wsum[v[k]] += area;
        }
    }
    for (size_t i = 0; i < m->n_nodes; i++)
        if (wsum[i] > 0.0)
            for (int d = 0; d < 3; d++) vel[3 * i + d] /= wsum[i];
}
