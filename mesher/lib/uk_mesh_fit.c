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

int uk_mesh_fit_angle_warning(const uk_scene *s, const uk_mesh *m, double scale, char *buf, size_t n)
{
    uk_mesh_stats st;
    buf[0] = '\0';
    if (uk_mesh_stats_compute(m, &st) != UK_OK || m->n_tris == 0 || !(st.min_angle_deg < UK_MESH_FIT_MIN_ANGLE))
        return 0;
    const size_t t = st.min_angle_tri;
    double c[3] = {0.0, 0.0, 0.0};
    for (int k = 0; k < 3; k++)
        for (int d = 0; d < 3; d++) c[d] += m->nodes[3 * (size_t)m->tris[3 * t + k] + d] / 3.0;
    const uk_tag tag = (uk_tag)m->tags[t];
    const int gap = s->roof.type != UK_ROOF_NONE && s->roof.rim_gap > 0.0;
    char advice[384];
    if (tag == UK_TAG_SURFACE && gap)
        snprintf(advice, sizeof advice, "in the rim gap: mesh.gap_size (now %g m) below the gap's %g m, or a wider "
                 "roof.rim_gap, evens it", s->mesh.gap_size * scale, s->roof.rim_gap);
    else if (tag == UK_TAG_ROOF) {
        /* the roof's edge is a strip as tall as the roof's draft: elements much longer are slivers */
        double normal[3], area, draft = 0.0;
        uk_mesh_triangle_normal(m, t, normal, &area);
        for (size_t i = 0; i < m->n_tris; i++)
            if (m->tags[i] == UK_TAG_ROOF)
                for (int k = 0; k < 3; k++) draft = fmax(draft, -m->nodes[3 * (size_t)m->tris[3 * i + k] + 2]);
        const char *key = gap ? "mesh.gap_size" : "mesh.surface_size";
        const double now = (gap ? s->mesh.gap_size : s->mesh.surface_size) * scale;
        if (fabs(normal[2]) < 0.5)
            snprintf(advice, sizeof advice, "on the roof's edge, %.3g m tall (its draft): %s (now %g m) nearer that "
                     "evens it", draft, key, now);
        else
            snprintf(advice, sizeof advice, "on the roof's wetted bottom: a smaller %s (now %g m) evens it", key, now);
    }
    else if (tag == UK_TAG_SURFACE)
        snprintf(advice, sizeof advice, "on the free surface: a smaller mesh.surface_size (now %g m) evens it",
                 s->mesh.surface_size * scale);
    else
        snprintf(advice, sizeof advice, "on the %s: a smaller mesh.size (now %g m) evens it", uk_tag_name(tag),
                 s->mesh.size * scale);
    snprintf(buf, n, "smallest triangle angle %.1f deg (below %.0f deg) at (%.4g, %.4g, %.4g) m %s",
             st.min_angle_deg, UK_MESH_FIT_MIN_ANGLE, c[0], c[1], c[2], advice);
    return 1;
}
