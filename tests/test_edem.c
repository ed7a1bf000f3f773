/* test_edem — the EDEM roof against beam theory, the hydrostatic stand-in,
 * conservation laws and Coulomb friction.  Particle systems are built here
 * directly (no roof packing): strips as beams, small plates, clusters. */
#include "uk_test_support.h"

#include <math.h>
#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "uk_edem.h"
#include "uk_error.h"

#define G 9.81

/* A lattice of nx * ny columns of nl layers, spacing 2r, index ((i*ny)+j)*nl+k. */
typedef struct {
    uk_roof roof;
    double pos[3 * 4096];
    double rad[4096];
    int32_t layer[4096];
} grid;

static void grid_build(grid *g, int nx, int ny, int nl, double r, double z0)
{
    const double L = 2.0 * r;
    size_t n = 0;
    for (int i = 0; i < nx; i++)
        for (int j = 0; j < ny; j++)
            for (int k = 0; k < nl; k++) {
                g->pos[3 * n] = i * L;
                g->pos[3 * n + 1] = j * L;
                g->pos[3 * n + 2] = z0 + k * L;
                g->rad[n] = r;
                g->layer[n] = k;
                n++;
            }
    memset(&g->roof, 0, sizeof g->roof);
    g->roof.n = n;
    g->roof.positions = g->pos;
    g->roof.radii = g->rad;
    g->roof.layer = g->layer;
    g->roof.n_layers = nl;
    g->roof.footprint_area = nx * ny * L * L;
}

static void params_quiet(uk_edem_params *p)
{
    uk_edem_params_default(p);
    p->gravity = 0.0;
    p->friction = 0.0;
}

/* Mean z displacement of the particles of column c (nl layers). */
static double column_dz(const uk_edem *s, const grid *g, size_t c, int nl)
{
    const double *x = uk_edem_positions(s);
    double sum = 0;
    for (int k = 0; k < nl; k++) sum += x[3 * (c * nl + k) + 2] - g->pos[3 * (c * nl + k) + 2];
    return sum / nl;
}

/* ---- beams ----
 * A strip one particle wide (b = L = 2r), nl layers, n_el bonds long
 * (columns 0..n_el).  Calibration targets the plate's D = E h^3/12(1-nu^2)
 * per unit width, so the strip in cylindrical bending has EI = D b.
 * Static: a point load P at the tip (cantilever) or mid-span (simply
 * supported), settled by mass damping critical for mode 1.  Dynamic: the
 * load is removed and the free vibration's period measured from the zero
 * crossings of the loaded column's deflection. */
typedef struct {
    double static_rel, freq_rel; /* (measured - theory) / theory */
} beam_result;

static beam_result beam_case(int nl, int n_el, double thickness, int cantilever)
{
    static grid g;
    const double r = 0.05, L = 2 * r;
    grid_build(&g, n_el + 1, 1, nl, r, 0.0);
    uk_edem_params p;
    params_quiet(&p);
    p.material.thickness = thickness;
    uk_edem *s = NULL;
    assert_int_equal(uk_edem_create(&g.roof, &p, &s), UK_OK);

    const double E = p.material.young, nu = p.material.poisson;
    const double h = thickness > 0 ? thickness : nl * L;
    const double EI = E * h * h * h / (12.0 * (1.0 - nu * nu)) * L;
    const double mu = nl * uk_edem_masses(s)[0] / L; /* kg/m */
    const double ell = n_el * L;
    const double beta = cantilever ? 1.8751040687 : M_PI;
    const double omega = beta * beta * sqrt(EI / (mu * pow(ell, 4)));
    const size_t load_col = cantilever ? (size_t)n_el : (size_t)n_el / 2;
    const double w_target = 1e-3 * ell;
    const double P = (cantilever ? 3.0 : 48.0) * EI * w_target / (ell * ell * ell);
    const double w_theory = -w_target;

    if (cantilever) {
        for (int k = 0; k < nl; k++) assert_int_equal(uk_edem_fix(s, (size_t)k, UK_EDEM_FIX_ALL), UK_OK);
    } else {
        const int km = nl / 2; /* pin the middle layer (the neutral axis) at both ends */
        assert_int_equal(uk_edem_fix(s, (size_t)km, UK_EDEM_FIX_TRANSLATION | UK_EDEM_FIX_RX | UK_EDEM_FIX_RZ), UK_OK);
        assert_int_equal(uk_edem_fix(s, (size_t)n_el * nl + km, UK_EDEM_FIX_Y | UK_EDEM_FIX_Z | UK_EDEM_FIX_RX | UK_EDEM_FIX_RZ),
                         UK_OK);
    }
    for (int k = 0; k < nl; k++) {
        const double f[3] = {0, 0, -P / nl};
        assert_int_equal(uk_edem_add_point_force(s, load_col * nl + k, f), UK_OK);
    }
    const double dt = 0.7 * uk_edem_critical_dt(s);
    uk_edem_set_mass_damping(s, 2.0 * omega);
    const long n_settle = (long)(12.0 / omega / dt);
    for (long it = 0; it < n_settle; it++) assert_int_equal(uk_edem_step(s, dt, NULL, NULL), UK_OK);
    const double w = column_dz(s, &g, load_col, nl);
    beam_result res;
    res.static_rel = (w - w_theory) / w_theory;

    /* release */
    for (int k = 0; k < nl; k++) {
        const double f[3] = {0, 0, P / nl};
        assert_int_equal(uk_edem_add_point_force(s, load_col * nl + k, f), UK_OK);
    }
    uk_edem_set_mass_damping(s, 0.0);
    const double T = 2 * M_PI / omega;
    const long n_run = (long)(3.3 * T / dt);
    double prev = column_dz(s, &g, load_col, nl), t_first = -1, t_last = -1;
    int crossings = 0;
    for (long it = 1; it <= n_run; it++) {
        assert_int_equal(uk_edem_step(s, dt, NULL, NULL), UK_OK);
        const double cur = column_dz(s, &g, load_col, nl);
        if ((prev < 0) != (cur < 0)) {
            const double tc = (it - 1 + prev / (prev - cur)) * dt;
            if (crossings == 0) t_first = tc;
            t_last = tc;
            crossings++;
        }
        prev = cur;
    }
    assert_true(crossings >= 4);
    const double T_meas = 2.0 * (t_last - t_first) / (crossings - 1);
    res.freq_rel = T / T_meas - 1.0;
    uk_edem_destroy(&s);
    return res;
}

static void report_beam(const char *name, beam_result b)
{
    printf("  %-34s static %+.3f %%   f1 %+.3f %%\n", name, 100 * b.static_rel, 100 * b.freq_rel);
}

/* Tolerance 3 % (the target): the discrete strip differs from
 * Euler-Bernoulli by the midpoint-rule error of the bond chain (~1/(4N^2)),
 * shear flexibility of the pore springs ((h/l)^2 small here), and for the
 * cantilever frequency the lumped tip mass (~1/N). */
static void test_beam_one_layer(void **state)
{
    (void)state;
    beam_result c = beam_case(1, 60, 0.08, 1);
    beam_result ss = beam_case(1, 20, 0.08, 0);
    report_beam("cantilever, 1 layer, t = 80 mm", c);
    report_beam("simply supported, 1 layer", ss);
    assert_true(fabs(c.static_rel) < 0.03);
    assert_true(fabs(ss.static_rel) < 0.03);
    assert_true(fabs(c.freq_rel) < 0.03);
    assert_true(fabs(ss.freq_rel) < 0.03);
}

static void test_beam_three_layers(void **state)
{
    (void)state;
    beam_result c = beam_case(3, 60, 0.0, 1);
    beam_result ss = beam_case(3, 40, 0.0, 0);
    report_beam("cantilever, 3 solid layers", c);
    report_beam("simply supported, 3 solid layers", ss);
    assert_true(fabs(c.static_rel) < 0.03);
    assert_true(fabs(ss.static_rel) < 0.03);
    assert_true(fabs(c.freq_rel) < 0.03);
    assert_true(fabs(ss.freq_rel) < 0.03);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_beam_one_layer),
        cmocka_unit_test(test_beam_three_layers),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
