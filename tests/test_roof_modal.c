/* test_roof_modal — the linear roof (uk_roof_modal) against the EDEM it
 * linearises: an EDEM released in one of the linear roof's mode shapes
 * rings at that mode's frequency and stays in it; a static load. */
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
#include "uk_roof_edem.h"
#include "uk_roof_modal.h"
#include "uk_sparse.h"

typedef struct {
    uk_roof roof;
    double pos[3 * 2048];
    double rad[2048];
    int32_t layer[2048];
} plate;

/* nx x ny columns of nl layers (spacing 2r) centred on the origin. */
static void plate_build(plate *g, int nx, int ny, int nl, double r)
{
    const double L = 2.0 * r;
    size_t n = 0;
    for (int i = 0; i < nx; i++)
        for (int j = 0; j < ny; j++)
            for (int k = 0; k < nl; k++) {
                g->pos[3 * n] = (i - 0.5 * (nx - 1)) * L;
                g->pos[3 * n + 1] = (j - 0.5 * (ny - 1)) * L;
                g->pos[3 * n + 2] = k * L;
                g->rad[n] = r;
                g->layer[n] = k;
                n++;
            }
    uk_test_roof_view(&g->roof, n, g->pos, g->rad, g->layer, nl, nx * ny * L * L);
}

static void params(uk_edem_params *p, double rho_liquid)
{
    uk_edem_params_default(p);
    p->material.young = 1e6;
    p->material.poisson = 0.3;
    p->density = 950.0;
    p->friction = 0.0;
    p->gravity = rho_liquid > 0 ? 9.81 : 0.0;
    p->liquid_density = rho_liquid;
    p->linear_buoyancy = 1;
}

/* Release the EDEM in mode k (velocity = shape); the mode's coordinate
 * c(t) = phi_k^T M (u(t)) from its displacement and rotation; the period
 * from its zero crossings; the largest share of the motion outside it. */
static void ring(const plate *g, const uk_edem_params *ep, const uk_roof_model *lin, size_t k, double *f_edem,
                 double *f_lin, double *leak)
{
    uk_edem *e = NULL;
    assert_int_equal(uk_edem_create(&g->roof, ep, &e), UK_OK);
    const size_t n = g->roof.n;
    const double *rot = NULL, *sh = uk_roof_modal_shapes(lin, &rot);
    const double *ph = &sh[k * 3 * n], *pr = &rot[k * 3 * n];
    *f_lin = uk_roof_modal_frequencies(lin)[k];
    const double *m = uk_edem_masses(e), *I = uk_edem_inertias(e);
    /* a small amplitude: the linear range (1e-4 m/s per unit of the mass-normalised mode) */
    const double amp = 1e-4;
    for (size_t i = 0; i < n; i++) {
        double v[3], w[3];
        for (int d = 0; d < 3; d++) v[d] = amp * ph[3 * i + d], w[d] = amp * pr[3 * i + d];
        assert_int_equal(uk_edem_set_velocity(e, i, v, w), UK_OK);
    }
    const double dt = 0.3 * uk_edem_critical_dt(e), T = 1.0 / *f_lin;
    double prev = 0.0, t_first = -1.0, t_last = -1.0;
    int crossings = 0;
    double perp = 0.0, cmax = 0.0;
    for (double t = dt; t < 3.2 * T; t += dt) {
        assert_int_equal(uk_edem_step(e, dt, NULL, NULL), UK_OK);
        const double *x = uk_edem_positions(e), *p = uk_edem_rotations(e);
        double c = 0.0, norm = 0.0;
        for (size_t i = 0; i < n; i++)
            for (int d = 0; d < 3; d++) {
                const double u = x[3 * i + d] - g->pos[3 * i + d];
                c += m[i] * ph[3 * i + d] * u + I[i] * pr[3 * i + d] * p[3 * i + d];
                norm += m[i] * u * u + I[i] * p[3 * i + d] * p[3 * i + d];
            }
        /* the motion outside the mode: |u|_M^2 - c^2, against the mode's amplitude */
        perp = fmax(perp, sqrt(fmax(norm - c * c, 0.0)));
        cmax = fmax(cmax, fabs(c));
        if (t > dt && ((prev < 0) != (c < 0))) {
            const double tc = t - dt * c / (c - prev);
            if (t_first < 0) t_first = tc;
            t_last = tc;
            crossings++;
        }
        prev = c;
    }
    *f_edem = crossings > 1 ? 0.5 * (crossings - 1) / (t_last - t_first) : 0.0;
    *leak = cmax > 0.0 ? perp / cmax : 1.0;
    uk_edem_destroy(&e);
}

static void test_modes_ring_in_edem(void **state)
{
    (void)state;
    for (int nl = 1; nl <= 3; nl += 2) {
        plate *g = calloc(1, sizeof *g);
        plate_build(g, 10, 6, nl, 0.02);
        uk_edem_params ep;
        params(&ep, 0.0);
        uk_edem *e = NULL;
        assert_int_equal(uk_edem_create(&g->roof, &ep, &e), UK_OK);
        uk_roof_model *lin = NULL;
        const uk_roof_modal_options mo = {.cutoff = 200.0};
        assert_int_equal(uk_roof_modal_create(e, &g->roof, 0.0, &mo, &lin), UK_OK);
        const uk_roof_modal_report *rep = uk_roof_modal_report_get(lin);
        const double *f = uk_roof_modal_frequencies(lin);
        size_t k0 = 0;
        while (k0 < rep->modes && f[k0] < 1e-3) k0++;
        printf("# %d layer(s): %zu dofs, %zu modes up to %.4g Hz, %zu rigid\n", nl, rep->dofs, rep->modes,
               rep->highest, k0);
        assert_int_equal(k0, 6); /* a free plate: six rigid-body modes */
        for (size_t k = k0; k < k0 + 4 && k < rep->modes; k++) {
            double fe, fl, leak;
            ring(g, &ep, lin, k, &fe, &fl, &leak);
            printf("#   mode %zu: linear %.5f Hz, EDEM %.5f Hz (%+.3f %%), motion outside the mode %.2g\n", k + 1,
                   fl, fe, 100.0 * (fe - fl) / fl, leak);
            assert_true(fabs(fe - fl) < 1e-4 * fl); /* 0.002 % measured: Verlet at 0.3 of the limit */
            assert_true(leak < 1e-3);
        }
        uk_roof_model_destroy(&lin);
        free(g);
    }
}

/* The tangent stiffness against the EDEM's own forces: one step of a
 * random velocity field from rest moves the particles by u = v dt (the
 * shear springs see the same motion); the forces and torques there are
 * -K u to first order. */
static void test_tangent_matches_forces(void **state)
{
    (void)state;
    for (int nl = 1; nl <= 3; nl++) {
        plate *g = calloc(1, sizeof *g);
        plate_build(g, 5, 4, nl, 0.02);
        uk_edem_params ep;
        /* 2 layers: floating under gravity, columns pre-compressed (the pre-load's stiffness) */
        params(&ep, nl == 2 ? 1000.0 : 0.0);
        uk_edem *e = NULL;
        assert_int_equal(uk_edem_create(&g->roof, &ep, &e), UK_OK);
        if (nl == 2) {
            assert_int_equal(uk_roof_edem_precompress(e, &g->roof, ep.gravity), UK_OK);
            assert_int_equal(uk_edem_refresh_forces(e), UK_OK);
        }
        const size_t n = g->roof.n, nd = 6 * n;
        uk_triplets tk;
        assert_int_equal(uk_triplets_init(&tk, nd, 64), UK_OK);
        assert_int_equal(uk_edem_tangent(e, UK_EDEM_TANGENT_ALL, &tk, NULL), UK_OK);
        uk_sparse *K = NULL;
        assert_int_equal(uk_sparse_create(&tk, &K), UK_OK);
        double *u = calloc(nd, sizeof *u), *ku = calloc(nd, sizeof *ku);
        const double dt = 1e-6, amp = 1e-3; /* m/s, rad/s: u ~ 1e-9 m */
        unsigned seed = 7u;
        for (size_t i = 0; i < n; i++) {
            double v[3], w[3];
            for (int d = 0; d < 3; d++) {
                seed = seed * 1103515245u + 12345u;
                v[d] = amp * ((double)(seed >> 8 & 0xffff) / 65535.0 - 0.5);
                seed = seed * 1103515245u + 12345u;
                w[d] = 20.0 * amp * ((double)(seed >> 8 & 0xffff) / 65535.0 - 0.5);
                u[6 * i + d] = v[d] * dt;
                u[6 * i + 3 + d] = w[d] * dt;
            }
            assert_int_equal(uk_edem_set_velocity(e, i, v, w), UK_OK);
        }
        double *f0 = calloc(6 * n, sizeof *f0), *x0 = calloc(6 * n, sizeof *x0);
        memcpy(f0, uk_edem_forces(e), 3 * n * sizeof *f0);
        memcpy(f0 + 3 * n, uk_edem_torques(e), 3 * n * sizeof *f0);
        memcpy(x0, uk_edem_positions(e), 3 * n * sizeof *x0);
        memcpy(x0 + 3 * n, uk_edem_rotations(e), 3 * n * sizeof *x0);
        assert_int_equal(uk_edem_step(e, dt, NULL, NULL), UK_OK);
        /* the motion made (the state's own forces move it too) */
        for (size_t i = 0; i < n; i++)
            for (int d = 0; d < 3; d++) {
                u[6 * i + d] = uk_edem_positions(e)[3 * i + d] - x0[3 * i + d];
                u[6 * i + 3 + d] = uk_edem_rotations(e)[3 * i + d] - x0[3 * n + 3 * i + d];
            }
        assert_int_equal(uk_sparse_mul(K, -1.0, u, 0.0, ku), UK_OK);
        /* the change of the forces from the state before (its loads and pre-load) */
        for (size_t i = 0; i < n; i++)
            for (int d = 0; d < 3; d++) ku[6 * i + d] += f0[3 * i + d], ku[6 * i + 3 + d] += f0[3 * n + 3 * i + d];
        const double *f = uk_edem_forces(e), *t = uk_edem_torques(e);
        double err = 0.0, ref = 0.0, errt = 0.0;
        for (size_t i = 0; i < n; i++)
            for (int d = 0; d < 3; d++) {
                err = fmax(err, fabs(f[3 * i + d] - ku[6 * i + d]));
                errt = fmax(errt, fabs(t[3 * i + d] - ku[6 * i + 3 + d]) / 0.02);
                ref = fmax(ref, fmax(fabs(ku[6 * i + d]), fabs(ku[6 * i + 3 + d]) / 0.02));
            }
        double dref = 0.0;
        for (size_t i = 0; i < n; i++)
            for (int d = 0; d < 3; d++) dref = fmax(dref, fabs(ku[6 * i + d] - f0[3 * i + d]));
        printf("# %d layer(s)%s: |f - (f0 - K u)| / |K u| = %.3g (forces), %.3g (torques / r)\n", nl,
               nl == 2 ? ", pre-compressed" : "", err / dref, errt / dref);
        assert_true(err < 1e-4 * dref);
        free(f0);
        free(x0);
        free(u);
        free(ku);
        uk_sparse_destroy(&K);
        uk_triplets_free(&tk);
        uk_edem_destroy(&e);
        free(g);
    }
}

/* The monitor's bond strain is the strain the linear model carries: a
 * free plate set turning about z as a whole (by theta = 0.2 rad) changes no
 * bond's length in the linear kinematics, while the distance between the
 * particles' linear positions grows by theta^2 / 2 = 0.02, twice the strain
 * limit (what the monitor measured before it took the linear strain). */
static void test_rigid_turn_strains_nothing(void **state)
{
    (void)state;
    plate *g = calloc(1, sizeof *g);
    plate_build(g, 10, 6, 1, 0.02);
    uk_edem_params ep;
    params(&ep, 0.0);
    uk_edem *e = NULL;
    assert_int_equal(uk_edem_create(&g->roof, &ep, &e), UK_OK);
    uk_roof_model *lin = NULL;
    const uk_roof_modal_options mo = {.cutoff = 200.0, .rotation_limit = 10.0};
    assert_int_equal(uk_roof_modal_create(e, &g->roof, 0.0, &mo, &lin), UK_OK);
    uk_roof_equilibrium eq;
    assert_int_equal(lin->ops->equilibrate(lin->impl, &g->roof, 0.0, 0.0, 0.0, 0.0, 0, &eq), UK_OK);
    const double omega = 1.0; /* rad/s about z through the plate's centre */
    for (size_t i = 0; i < g->roof.n; i++) {
        const double v[3] = {-omega * g->pos[3 * i + 1], omega * g->pos[3 * i], 0.0};
        assert_int_equal(lin->ops->set_velocity(lin->impl, i, v), UK_OK);
    }
    const double dt = 0.5 * lin->ops->critical_dt(lin->impl);
    for (double t = 0.0; t < 0.2 / omega; t += dt)
        assert_int_equal(lin->ops->step(lin->impl, dt, NULL, NULL, NULL, NULL, lin, 0), UK_OK);
    assert_int_equal(lin->ops->recover(lin->impl), UK_OK);
    uk_roof_validity val;
    lin->ops->validity(lin->impl, &val);
    printf("# free plate turned by %.3f rad (mean rotation): largest bond strain %.3g, %s\n", val.rotation_max,
           val.strain_max, val.held ? "held" : val.what);
    /* the velocity field projected on the modes: the plate turns at
     * sum m r^2 / (sum m r^2 + sum I) = 0.991 of omega (the particles' own
     * spin starts at rest) and rings a little */
    assert_true(fabs(val.rotation_max - 0.2) < 0.01);
    assert_true(val.strain_max < 1e-3); /* its ringing only; theta^2 / 2 would be 0.02 */
    assert_true(val.held);
    uk_roof_model_destroy(&lin);
    free(g);
}

/* Several right-hand sides in one solve: the 1-D Laplacian's tridiagonal
 * [-1 2 -1] (n = 50, shifted by 0.5) on known solutions, each column against
 * its exact value and against the one-column solve. */
static void test_solve_many_matches_exact(void **state)
{
    (void)state;
    enum { N = 50, K = 4 };
    const double shift = 0.5;
    uk_triplets t;
    assert_int_equal(uk_triplets_init(&t, N, 3 * N), UK_OK);
    for (size_t i = 0; i < N; i++) { /* the upper triangle (symmetric storage) */
        assert_int_equal(uk_triplets_add(&t, i, i, 2.0), UK_OK);
        if (i + 1 < N) assert_int_equal(uk_triplets_add(&t, i, i + 1, -1.0), UK_OK);
    }
    uk_sparse *a = NULL;
    uk_sparse_factor *f = NULL;
    assert_int_equal(uk_sparse_create(&t, &a), UK_OK);
    uk_triplets_free(&t);
    assert_int_equal(uk_sparse_factor_create(a, shift, &f), UK_OK);
    double x[K][N], b[K][N];
    for (size_t k = 0; k < K; k++)
        for (size_t i = 0; i < N; i++) x[k][i] = sin(0.1 * (double)((k + 1) * (i + 1))) + (double)k;
    for (size_t k = 0; k < K; k++) /* b = (A + shift) x by hand */
        for (size_t i = 0; i < N; i++)
            b[k][i] = (2.0 + shift) * x[k][i] - (i > 0 ? x[k][i - 1] : 0.0) - (i + 1 < N ? x[k][i + 1] : 0.0);
    double single[K][N];
    for (size_t k = 0; k < K; k++) assert_int_equal(uk_sparse_solve(f, b[k], single[k]), UK_OK);
    assert_int_equal(uk_sparse_solve_many(f, K, &b[0][0]), UK_OK);
    for (size_t k = 0; k < K; k++)
        for (size_t i = 0; i < N; i++) {
            assert_true(fabs(b[k][i] - x[k][i]) < 1e-12 * (1.0 + fabs(x[k][i])));
            assert_true(fabs(b[k][i] - single[k][i]) < 1e-13 * (1.0 + fabs(x[k][i])));
        }
    uk_sparse_factor_destroy(&f);
    uk_sparse_destroy(&a);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_tangent_matches_forces),
        cmocka_unit_test(test_modes_ring_in_edem),
        cmocka_unit_test(test_rigid_turn_strains_nothing),
        cmocka_unit_test(test_solve_many_matches_exact),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
