#include "uk_loads.h"

#include <string.h>

#include "uk_results.h"

void uk_loads_dynamic_pressure(size_t n, const double *nodes, const double *p, double rho, double g, double *p_dyn)
{
    uk_results_pressure_dynamic(n, nodes, p, rho, g, p_dyn); /* the formula the results file stores */
}

static void cross(const double a[3], const double b[3], double c[3])
{
    c[0] = a[1] * b[2] - a[2] * b[1];
    c[1] = a[2] * b[0] - a[0] * b[2];
    c[2] = a[0] * b[1] - a[1] * b[0];
}

void uk_loads_integrate(const uk_mesh *mesh, const double *nodes, const double *p, const double base[3],
                        double force[3], double moment_wall[3], double moment_total[3])
{
    double f[3] = {0, 0, 0}, mw[3] = {0, 0, 0}, mt[3] = {0, 0, 0};
    const double *x = nodes ? nodes : mesh->nodes;
    for (size_t t = 0; t < mesh->n_tris; t++) {
        int wall = mesh->tags[t] == UK_TAG_WALL;
        if (!wall && mesh->tags[t] != UK_TAG_BOTTOM) continue;
        const int32_t *v = mesh->tris + 3 * t;
        const double *a = x + 3 * v[0], *b = x + 3 * v[1], *c = x + 3 * v[2];
        double ab[3], ac[3], s[3];
        for (int d = 0; d < 3; d++) {
            ab[d] = b[d] - a[d];
            ac[d] = c[d] - a[d];
        }
        cross(ab, ac, s);
        double psum = p[v[0]] + p[v[1]] + p[v[2]], pr[3], rsum[3] = {0, 0, 0}, pm[3], m[3];
        for (int d = 0; d < 3; d++) {
            s[d] *= 0.5;
            pr[d] = 0.0;
            for (int k = 0; k < 3; k++) {
                double r = x[3 * v[k] + d] - base[d];
                pr[d] += p[v[k]] * r;
                rsum[d] += r;
            }
            pm[d] = (pr[d] + psum * rsum[d]) / 12.0;
            f[d] += psum / 3.0 * s[d];
        }
        cross(pm, s, m);
        for (int d = 0; d < 3; d++) {
            mt[d] += m[d];
            if (wall) mw[d] += m[d];
        }
    }
    if (force) memcpy(force, f, sizeof f);
    if (moment_wall) memcpy(moment_wall, mw, sizeof mw);
    if (moment_total) memcpy(moment_total, mt, sizeof mt);
}
