/* uk_mesh_fit — the meshed boundary against the scene (see uk_mesh_fit.h). */
#include "uk_mesh_fit.h"

#include <math.h>
#include <stdio.h>

#include "uk_error.h"

int uk_mesh_fit_check_level(const uk_scene *s, const uk_mesh *m)
{
    if (s->tank.shape != UK_TANK_GEO || m->n_nodes == 0) return UK_OK;
    double zmin = INFINITY, slo = INFINITY, shi = -INFINITY;
    for (size_t i = 0; i < m->n_nodes; i++) zmin = fmin(zmin, m->nodes[3 * i + 2]);
    for (size_t t = 0; t < m->n_tris; t++) {
        if (m->tags[t] != UK_TAG_SURFACE) continue;
        for (int k = 0; k < 3; k++) {
            const double z = m->nodes[3 * (size_t)m->tris[3 * t + k] + 2];
            slo = fmin(slo, z);
            shi = fmax(shi, z);
        }
    }
    const double depth = -zmin, tol = 1e-3 * fabs(depth);
    /* the still level is z = 0 by convention: a surface elsewhere shifts every depth */
    if (slo <= shi && (fabs(slo) > tol || fabs(shi) > tol))
        return uk_scene_error(s, "tank.geo", "'%s': its physical surface \"surface\" lies at z = %.6g to %.6g m, "
                              "expected the still level z = 0 (docs/geometries.md)", s->tank.geo, slo, shi);
    if (fabs(depth - s->tank.liquid_depth) > tol)
        return uk_scene_error(s, "tank.liquid_depth", "%g m does not match '%s', whose liquid reaches from the still "
                              "level z = 0 down to z = %.6g m: expected tank.liquid_depth: %.6g",
                              s->tank.liquid_depth, s->tank.geo, zmin, depth);
    return UK_OK;
}
