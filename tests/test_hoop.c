/* test_hoop — the pontoon's hoop force through radial cuts (uk_hoop) against
 * ring statics: a polygon ring of N particles under an outward radial load f
 * on each particle is in equilibrium with the chord force F = f / (2 sin(pi/N))
 * in every spring; a cut through a particle crosses one chord at pi/N to
 * e_theta (N_hoop = F cos(pi/N)), a cut between two particles crosses one
 * chord along e_theta (N_hoop = F).  The continuous ring under w = f N /
 * (2 pi R) per length carries N = w R: the polygon's values differ from it by
 * (pi/N)^2 / 3 and (pi/N)^2 / 6 (8e-4 and 4e-4 for N = 64).  Last, the same
 * ring as bonded EDEM spheres, settled under the radial point loads: the hoop
 * force from the solver's own spring forces and positions. */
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
#include "uk_hoop.h"

#define N_RING 64
#define N_CUTS 8

typedef struct {
    size_t n, n_bonds;
    double pos[3 * 2 * N_RING];
    int32_t pairs[2 * 3 * N_RING];
    double force[3 * N_RING];
} ring;

/* Particle i of the outer ring at R, angle 2 pi i / N + phase; with inner != 0
 * also an inner ring at R/2 with its own chords and a radial spring to each
 * outer particle (on a ray: it crosses no cut). */
static void ring_build(ring *g, double R, double phase, int inner)
{
    memset(g, 0, sizeof *g);
    for (int k = 0; k < (inner ? 2 : 1); k++)
        for (int i = 0; i < N_RING; i++) {
            double th = 2 * M_PI * i / N_RING + phase, rr = k ? 0.5 * R : R;
            g->pos[3 * g->n] = rr * cos(th);
            g->pos[3 * g->n + 1] = rr * sin(th);
            g->n++;
        }
    for (int k = 0; k < (inner ? 2 : 1); k++)
        for (int i = 0; i < N_RING; i++) {
            int a = k * N_RING + i, b = k * N_RING + (i + 1) % N_RING;
            g->pairs[2 * g->n_bonds] = a < b ? a : b;
            g->pairs[2 * g->n_bonds + 1] = a < b ? b : a;
            g->n_bonds++;
        }
    for (int i = 0; inner && i < N_RING; i++) {
        g->pairs[2 * g->n_bonds] = i;
        g->pairs[2 * g->n_bonds + 1] = N_RING + i;
        g->n_bonds++;
    }
}

static const double angles[N_CUTS] = {0, 45, 90, 135, 180, 225, 270, 315};

/* Chords carry the equilibrium force of a radial load f per particle (outer
 * ring) and f_in (inner ring); radial springs carry 1 N (no e_theta part). */
static void ring_forces(ring *g, double f, double f_in)
{
    for (size_t j = 0; j < g->n_bonds; j++)
        g->force[j] = j < N_RING ? f / (2 * sin(M_PI / N_RING)) : j < 2 * N_RING ? f_in / (2 * sin(M_PI / N_RING)) : 1.0;
}

static void test_polygon_ring(void **state)
{
    (void)state;
    static ring g;
    const double R = 2.0, f = 3.0, F = f / (2 * sin(M_PI / N_RING)), wR = f * N_RING / (2 * M_PI);
    double h[N_CUTS];
    uk_hoop *hp = NULL;
    /* particles on the cuts (N divisible by 8): one chord each, at pi/N to e_theta */
    ring_build(&g, R, 0.0, 0);
    ring_forces(&g, f, 0.0);
    assert_int_equal(uk_hoop_create(g.n_bonds, g.pairs, NULL, g.pos, N_CUTS, angles, &hp), UK_OK);
    uk_hoop_eval(hp, g.pos, g.force, h);
    for (int c = 0; c < N_CUTS; c++) {
        assert_int_equal(uk_hoop_crossings(hp, (size_t)c), 1); /* the chain through the particle counts once */
        assert_true(fabs(h[c] - F * cos(M_PI / N_RING)) <= 1e-12 * F);
        assert_true(fabs(h[c] - wR) <= 1e-3 * wR); /* (pi/N)^2/3 = 8.0e-4 */
    }
    printf("  ring of %d under radial load: hoop through a particle %.6f N, w R = %.6f N (%+.4f %%)\n", N_RING, h[0], wR,
           100 * (h[0] / wR - 1));
    uk_hoop_destroy(&hp);

    /* cuts between particles, plus an inner ring in compression and radial springs:
     * all springs sum both rings; the mask keeps the outer ring alone */
    ring_build(&g, R, M_PI / N_RING, 1);
    ring_forces(&g, f, -0.5 * f);
    assert_int_equal(uk_hoop_create(g.n_bonds, g.pairs, NULL, g.pos, N_CUTS, angles, &hp), UK_OK);
    uk_hoop_eval(hp, g.pos, g.force, h);
    for (int c = 0; c < N_CUTS; c++) {
        assert_int_equal(uk_hoop_crossings(hp, (size_t)c), 2);
        assert_true(fabs(h[c] - 0.5 * F) <= 1e-12 * F); /* F - F/2 */
    }
    uk_hoop_destroy(&hp);
    unsigned char use[3 * N_RING];
    for (size_t j = 0; j < g.n_bonds; j++) use[j] = j < N_RING;
    assert_int_equal(uk_hoop_create(g.n_bonds, g.pairs, use, g.pos, N_CUTS, angles, &hp), UK_OK);
    uk_hoop_eval(hp, g.pos, g.force, h);
    for (int c = 0; c < N_CUTS; c++) {
        assert_true(fabs(h[c] - F) <= 1e-12 * F);
        assert_true(fabs(h[c] - wR) <= 5e-4 * wR); /* (pi/N)^2/6 = 4.0e-4 */
    }
    uk_hoop_destroy(&hp);

    /* the springs' direction (a -> b or b -> a) does not change the sign: tension > 0 */
    for (size_t j = 0; j < g.n_bonds; j++) {
        int32_t t = g.pairs[2 * j];
        g.pairs[2 * j] = g.pairs[2 * j + 1];
        g.pairs[2 * j + 1] = t;
    }
    assert_int_equal(uk_hoop_create(g.n_bonds, g.pairs, use, g.pos, N_CUTS, angles, &hp), UK_OK);
    uk_hoop_eval(hp, g.pos, g.force, h);
    for (int c = 0; c < N_CUTS; c++) assert_true(fabs(h[c] - F) <= 1e-12 * F);
    uk_hoop_destroy(&hp);
}

/* An arc from 10 to 170 deg is no ring: the cuts outside it cross nothing,
 * including the opposite half-plane of a crossed cut's plane. */
static void test_open_arc(void **state)
{
    (void)state;
    static ring g;
    ring_build(&g, 1.0, 0.0, 0);
    size_t m = 0;
    unsigned char use[N_RING];
    for (size_t j = 0; j < g.n_bonds; j++) {
        const double *a = g.pos + 3 * g.pairs[2 * j], *b = g.pos + 3 * g.pairs[2 * j + 1];
        double ta = atan2(a[1], a[0]) * 180 / M_PI, tb = atan2(b[1], b[0]) * 180 / M_PI;
        use[j] = ta > 10 && ta < 170 && tb > 10 && tb < 170;
        m += use[j];
    }
    assert_true(m > 10);
    uk_hoop *hp = NULL;
    assert_int_equal(uk_hoop_create(g.n_bonds, g.pairs, use, g.pos, N_CUTS, angles, &hp), UK_OK);
    const size_t want[N_CUTS] = {0, 1, 1, 1, 0, 0, 0, 0};
    for (int c = 0; c < N_CUTS; c++) assert_int_equal(uk_hoop_crossings(hp, (size_t)c), want[c]);
    uk_hoop_destroy(&hp);
    assert_int_equal(uk_hoop_create(0, NULL, NULL, NULL, N_CUTS, angles, &hp), UK_OK);
    assert_int_equal(uk_hoop_crossings(hp, 0), 0);
    uk_hoop_destroy(&hp);
}

/* The ring as bonded EDEM spheres (touching neighbours: chord 2r), the
 * radial point load f on each, settled by mass damping critical for the
 * breathing mode omega = 2 sin(pi/N) sqrt(kn/m).  The hoop force from the
 * solver's spring forces and settled positions is the polygon's F cos(pi/N)
 * to 1e-6 (settling) and w R to 1e-3 (the polygon's 8e-4). */
static void test_edem_ring(void **state)
{
    (void)state;
    static double pos[3 * N_RING], rad[N_RING];
    static int32_t layer[N_RING], part[N_RING];
    const double r = 0.01, R = r / sin(M_PI / N_RING), f = 50.0;
    for (int i = 0; i < N_RING; i++) {
        double th = 2 * M_PI * i / N_RING;
        pos[3 * i] = R * cos(th);
        pos[3 * i + 1] = R * sin(th);
        pos[3 * i + 2] = 0.0;
        rad[i] = r;
        part[i] = UK_PART_PONTOON;
    }
    uk_roof roof;
    uk_test_roof_view(&roof, N_RING, pos, rad, layer, 1, N_RING * 4 * r * r);
    roof.part = part;
    uk_edem_params p;
    uk_edem_params_default(&p);
    p.gravity = 0.0;
    p.friction = 0.0;
    uk_edem *s = NULL;
    assert_int_equal(uk_edem_create(&roof, &p, &s), UK_OK);
    const size_t B = uk_edem_bond_count(s);
    assert_int_equal(B, N_RING);
    for (int i = 0; i < N_RING; i++) {
        double th = 2 * M_PI * i / N_RING, fi[3] = {f * cos(th), f * sin(th), 0.0};
        assert_int_equal(uk_edem_add_point_force(s, (size_t)i, fi), UK_OK);
    }
    double kn;
    assert_int_equal(uk_edem_bond_springs(s, 0, &kn, NULL, NULL, NULL), UK_OK);
    const double omega = 2 * sin(M_PI / N_RING) * sqrt(kn / uk_edem_masses(s)[0]);
    const double dt = 0.5 * uk_edem_critical_dt(s);
    uk_edem_set_mass_damping(s, 2.0 * omega);
    const long steps = (long)(30.0 / omega / dt);
    for (long it = 0; it < steps; it++) assert_int_equal(uk_edem_step(s, dt, NULL, NULL), UK_OK);
    int32_t pairs[2 * N_RING];
    double rest[N_RING], bf[N_RING], h[N_CUTS];
    uk_edem_bond_table(s, pairs, rest);
    uk_edem_bond_normal_forces(s, bf);
    uk_hoop *hp = NULL;
    assert_int_equal(uk_hoop_create(B, pairs, NULL, pos, N_CUTS, angles, &hp), UK_OK);
    uk_hoop_eval(hp, uk_edem_positions(s), bf, h);
    const double F = f / (2 * sin(M_PI / N_RING)), wR = f * N_RING / (2 * M_PI);
    for (int c = 0; c < N_CUTS; c++) {
        assert_true(fabs(h[c] - F * cos(M_PI / N_RING)) <= 1e-6 * F);
        assert_true(fabs(h[c] - wR) <= 1e-3 * wR);
    }
    printf("  EDEM ring (%ld steps): hoop %.6f N at 0 deg, %.6f N at 45 deg; w R = %.6f N (%+.4f %%)\n", steps, h[0],
           h[1], wR, 100 * (h[0] / wR - 1));
    uk_hoop_destroy(&hp);
    uk_edem_destroy(&s);
}

/* Particles on a cut's plane: a row along the x axis (the 0 deg cut) with
 * y = 0, +1e-17 or -1e-17 (a settled state's round-off) gives the same
 * springs: the ones from the row to the side y < 0, each counted once. */
static void test_row_on_the_cut(void **state)
{
    (void)state;
    const int32_t pairs[] = {0, 1, 1, 2, 3, 4, 4, 5}; /* (y<0 -> row), (row -> y>0), twice */
    const double ys[] = {0.0, 1e-17, -1e-17};
    for (int v = 0; v < 3; v++) {
        const double pos[] = {0.45, -0.05, 0, 0.45, ys[v], 0, 0.45, 0.05, 0, 0.40, -0.05, 0, 0.40, -ys[v], 0, 0.40, 0.05, 0};
        uk_hoop *hp = NULL;
        const double cut0[] = {0.0};
        assert_int_equal(uk_hoop_create(4, pairs, NULL, pos, 1, cut0, &hp), UK_OK);
        assert_int_equal(uk_hoop_crossings(hp, 0), 2);
        const double force[] = {1.0, 10.0, 100.0, 1000.0};
        double h = 0.0;
        uk_hoop_eval(hp, pos, force, &h);
        assert_true(fabs(h - 101.0) < 1e-9); /* springs 0 and 2, along +e_theta */
        uk_hoop_destroy(&hp);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_polygon_ring),
        cmocka_unit_test(test_open_arc),
        cmocka_unit_test(test_edem_ring),
        cmocka_unit_test(test_row_on_the_cut),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
