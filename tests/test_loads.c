/* Tank loads (uk_loads): force and moment of a pressure over the wall and
 * bottom of a box tank, whose mesh is the box itself (flat faces), against
 * the divergence theorem evaluated in closed form. */
#include "uk_test_support.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "uk_error.h"
#include "uk_loads.h"
#include "uk_mesher.h"
#include "uk_scene.h"

static void test_box_integrals(void **state)
{
    (void)state;
    const double L = 1.0, W = 0.4, h = 0.5;
    uk_scene *s = NULL;
    uk_mesh *m = NULL;
    if (uk_scene_load_text("tank: {shape: box, length: 1.0, width: 0.4, liquid_depth: 0.5, height: 0.8}\n"
                           "mesh: {size: 0.1}\ntime: {end: 1}\n",
                           "mem.yaml", ".", &s) != UK_OK)
        fail_msg("%s", uk_error_message());
    if (uk_mesher_build(s, NULL, 1.0, &m, NULL) != UK_OK) fail_msg("%s", uk_error_message());
    double *p = malloc(m->n_nodes * sizeof *p), *pd = malloc(m->n_nodes * sizeof *pd);
    assert_non_null(p);
    assert_non_null(pd);
    /* p = x z vanishes on the still surface z = 0, so the wall and bottom carry the whole
     * closed-surface integral: F = int grad p dV = (int z dV, 0, int x dV),
     * M = int (r - b) x grad p dV, b = (0, 0, -h): M_y = int ((z + h) z - x^2) dV. */
    for (size_t i = 0; i < m->n_nodes; i++) p[i] = m->nodes[3 * i] * m->nodes[3 * i + 2];
    const double base[3] = {0.0, 0.0, -h};
    double f[3], mw[3], mt[3];
    uk_loads_integrate(m, NULL, p, base, f, mw, mt);
    printf("  F %.12g %.12g %.12g  Mt %.12g %.12g %.12g  Mw %.12g\n", f[0], f[1], f[2], mt[0], mt[1], mt[2], mw[1]);
    const double fx = -L * W * h * h / 2.0;
    const double my = -L * W * h * h * h / 6.0 - W * h * L * L * L / 12.0;
    /* linear pressure on flat triangles: exact up to rounding */
    assert_true(fabs(f[0] - fx) < 1e-12 * fabs(fx));
    assert_true(fabs(f[1]) < 1e-12 * fabs(fx) && fabs(f[2]) < 1e-12 * fabs(fx));
    assert_true(fabs(mt[1] - my) < 1e-12 * fabs(my));
    assert_true(fabs(mt[0]) < 1e-12 * fabs(my) && fabs(mt[2]) < 1e-12 * fabs(my));
    /* the wall alone: the total minus the bottom's part; on the bottom p = -h x and
     * (r - b) x n = (-y, x, 0), so its M_y = int x p dA = -h W L^3 / 12 */
    const double my_bottom = -h * W * L * L * L / 12.0; /* int_bottom p x dA with p = -h x */
    assert_true(fabs(mw[1] - (my - my_bottom)) < 1e-12 * fabs(my));
    /* the dynamic pressure of the hydrostatic field is zero */
    for (size_t i = 0; i < m->n_nodes; i++) p[i] = -1000.0 * 9.81 * m->nodes[3 * i + 2];
    uk_loads_dynamic_pressure(m->n_nodes, m->nodes, p, 1000.0, 9.81, pd);
    for (size_t i = 0; i < m->n_nodes; i++) assert_true(fabs(pd[i]) < 1e-9);
    free(p);
    free(pd);
    uk_mesh_destroy(&m);
    uk_scene_destroy(&s);
}

int main(void)
{
    const struct CMUnitTest tests[] = {cmocka_unit_test(test_box_integrals)};
    return cmocka_run_group_tests(tests, NULL, NULL);
}
