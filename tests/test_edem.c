/* test_edem — the EDEM roof against beam theory, the hydrostatic stand-in,
 * conservation laws and Coulomb friction.  Particle systems are built here
 * directly (no roof packing): strips as beams, small plates, clusters. */
#include "uk_test_support.h"

#include <math.h>
#include <omp.h>
#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "uk_edem.h"
#include "uk_error.h"
#include "uk_setup.h"
#include "uk_vec.h"

#define G 9.81

/* A lattice of nx * ny columns of nl layers, spacing 2r, index ((i*ny)+j)*nl+k. */
typedef struct {
    uk_roof roof;
    double pos[3 * 4096];
    double rad[4096];
    int32_t layer[4096];
} grid;

/* The roof view of the grid's n particles in nl layers over a footprint (m^2). */
static void grid_roof(grid *g, size_t n, int nl, double area)
{
    uk_test_roof_view(&g->roof, n, g->pos, g->rad, g->layer, nl, area);
}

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
    grid_roof(g, n, nl, nx * ny * L * L);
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


/* ---- floating plate on the hydrostatic stand-in ----
 * One layer of nx * ny particles at the equilibrium draft d = m_s/rho; every
 * particle's buoyancy share is the footprint / particle count, so
 * m_s = m / A_i.  A soft plate (E = 1e8 Pa) allows a large step: heave and
 * rigid pitch are exact modes of a uniform plate on a Winkler support. */
typedef struct {
    grid g;
    uk_edem_params p;
    double ms, rho, omega;
} plate;

static uk_edem *plate_make(plate *pl, int nx, int ny)
{
    const double r = 0.05, L = 2 * r;
    uk_edem_params_default(&pl->p);
    pl->p.material.young = 1e8;
    pl->p.density = 950.0;
    pl->p.gravity = G;
    pl->p.liquid_density = pl->rho = 1000.0;
    const double m = 4.0 * M_PI * pl->p.density * r * r * r / 3.0;
    pl->ms = m / (L * L);
    const double draft = pl->ms / pl->rho;
    grid_build(&pl->g, nx, ny, 1, r, r - draft);
    pl->omega = sqrt(pl->rho * G / pl->ms);
    uk_edem *s = NULL;
    assert_int_equal(uk_edem_create(&pl->g.roof, &pl->p, &s), UK_OK);
    return s;
}

/* Period from the zero crossings of f(t) sampled every dt. */
typedef struct {
    double prev, t_first, t_last;
    int crossings;
    long it;
} crossing;

static void crossing_add(crossing *c, double cur, double dt)
{
    if (c->it > 0 && (c->prev < 0) != (cur < 0)) {
        const double tc = (c->it - 1 + c->prev / (c->prev - cur)) * dt;
        if (c->crossings == 0) c->t_first = tc;
        c->t_last = tc;
        c->crossings++;
    }
    c->prev = cur;
    c->it++;
}

static double crossing_period(const crossing *c)
{
    return 2.0 * (c->t_last - c->t_first) / (c->crossings - 1);
}

static void test_float_heave_pitch(void **state)
{
    (void)state;
    static plate pl;
    const int nx = 24, ny = 4;
    const double T = 0; (void)T;
    /* heave */
    uk_edem *s = plate_make(&pl, nx, ny);
    const double Tth = 2 * M_PI / pl.omega;
    const double dt = 0.5 * uk_edem_critical_dt(s);
    const size_t n = uk_edem_count(s);
    for (size_t i = 0; i < n; i++) {
        const double v[3] = {0, 0, 0.01};
        assert_int_equal(uk_edem_set_velocity(s, i, v, NULL), UK_OK);
    }
    crossing c = {0};
    const long steps = (long)(3.3 * Tth / dt);
    for (long it = 0; it <= steps; it++) {
        if (it) assert_int_equal(uk_edem_step(s, dt, NULL, NULL), UK_OK);
        double zm = 0;
        for (size_t i = 0; i < n; i++) zm += uk_edem_positions(s)[3 * i + 2] - pl.g.pos[3 * i + 2];
        crossing_add(&c, zm / n, dt);
    }
    const double heave_rel = crossing_period(&c) / Tth - 1.0;
    uk_edem_destroy(&s);

    /* rigid pitch about the y axis through the centre */
    s = plate_make(&pl, nx, ny);
    const double xc = 0.5 * (nx - 1) * 0.1, Om = 0.01;
    for (size_t i = 0; i < n; i++) {
        const double v[3] = {0, 0, (pl.g.pos[3 * i] - xc) * Om}, w[3] = {0, -Om, 0};
        assert_int_equal(uk_edem_set_velocity(s, i, v, w), UK_OK);
    }
    crossing cp = {0};
    for (long it = 0; it <= steps; it++) {
        if (it) assert_int_equal(uk_edem_step(s, dt, NULL, NULL), UK_OK);
        double num = 0, den = 0;
        for (size_t i = 0; i < n; i++) {
            const double x = pl.g.pos[3 * i] - xc;
            num += x * (uk_edem_positions(s)[3 * i + 2] - pl.g.pos[3 * i + 2]);
            den += x * x;
        }
        crossing_add(&cp, num / den, dt);
    }
    const double pitch_rel = crossing_period(&cp) / Tth - 1.0;
    uk_edem_destroy(&s);
    printf("  floating plate %dx%d: heave period %+.3f %%, pitch period %+.3f %% vs 2 pi sqrt(m_s/rho g) = %.4f s\n",
           nx, ny, 100 * heave_rel, 100 * pitch_rel, Tth);
    /* 1 %: heave is exact up to the O((w dt)^2) step error; pitch adds the
     * particles' own rotary inertia, sum I / sum m x^2 = 0.4 r^2 / (l^2/12) = 0.2 % here. */
    assert_true(fabs(heave_rel) < 0.01);
    assert_true(fabs(pitch_rel) < 0.01);
}

static void test_float_uniform_load(void **state)
{
    (void)state;
    static plate pl;
    const int nx = 8, ny = 8;
    const double q = 200.0; /* Pa */
    uk_load load = {.type = UK_LOAD_UNIFORM, .pressure = q};
    /* plate_make reads pl.p after defaults: set the load through a second create */
    uk_edem *s = plate_make(&pl, nx, ny);
    uk_edem_destroy(&s);
    pl.p.loads = &load;
    pl.p.n_loads = 1;
    assert_int_equal(uk_edem_create(&pl.g.roof, &pl.p, &s), UK_OK);
    const double dt = 0.5 * uk_edem_critical_dt(s);
    uk_edem_set_mass_damping(s, 2.0 * pl.omega);
    const long steps = (long)(14.0 / pl.omega / dt);
    for (long it = 0; it < steps; it++) assert_int_equal(uk_edem_step(s, dt, NULL, NULL), UK_OK);
    const size_t n = uk_edem_count(s);
    double lo = 1e30, hi = -1e30, mean = 0;
    for (size_t i = 0; i < n; i++) {
        const double dz = uk_edem_positions(s)[3 * i + 2] - pl.g.pos[3 * i + 2];
        mean += dz / n;
        if (dz < lo) lo = dz;
        if (dz > hi) hi = dz;
    }
    const double th = -q / (pl.rho * G);
    printf("  uniform load %g Pa: sink %.5f m vs q/(rho g) = %.5f m (%+.3f %%), spread %.2e m\n", q, mean, th,
           100 * (mean / th - 1), hi - lo);
    /* 1 %: equilibrium is exact per particle; the settle time (14/omega at
     * critical damping) leaves < 1e-4 of the initial offset. */
    assert_true(fabs(mean / th - 1) < 0.01);
    assert_true((hi - lo) < 0.01 * fabs(th));
    uk_edem_destroy(&s);
}

/* ---- conservation ---- */

static double frand(unsigned *seed)
{
    *seed = *seed * 1103515245u + 12345u;
    return ((*seed >> 8) & 0xffff) / 65535.0 - 0.5;
}

/* No damping, no friction slip: total energy (kinetic, rotational, springs,
 * gravity, buoyancy) of a floating 4x4 plate set moving (heave, pitch and a
 * random part) over 1e5 steps.  Measured against the oscillation energy
 * E(0) - E(rest), the part that can drift. */
static void test_energy_drift(void **state)
{
    (void)state;
    static plate pl;
    uk_edem *s = plate_make(&pl, 4, 4);
    uk_edem_energy e0, e;
    uk_edem_energy_get(s, &e0);
    const double e_rest = e0.total;
    const size_t n = uk_edem_count(s);
    unsigned seed = 7;
    for (size_t i = 0; i < n; i++) {
        const double x = pl.g.pos[3 * i] - 0.15, y = pl.g.pos[3 * i + 1] - 0.15;
        const double v[3] = {0.002 * frand(&seed), 0.002 * frand(&seed), 0.01 + 0.02 * x + 0.01 * y + 0.002 * frand(&seed)};
        const double w[3] = {0.1 + 0.02 * frand(&seed), -0.2 + 0.02 * frand(&seed), 0.02 * frand(&seed)};
        assert_int_equal(uk_edem_set_velocity(s, i, v, w), UK_OK);
    }
    uk_edem_energy_get(s, &e0);
    const double e_osc = e0.total - e_rest;
    const double dt = 0.1 * uk_edem_critical_dt(s);
    double worst = 0, first = 0, last = 0;
    const long steps = 100000;
    for (long it = 1; it <= steps; it++) {
        assert_int_equal(uk_edem_step(s, dt, NULL, NULL), UK_OK);
        uk_edem_energy_get(s, &e);
        const double dev = fabs(e.total - e0.total) / e_osc;
        if (dev > worst) worst = dev;
        if (it <= 1000) first += e.total / 1000;
        if (it > steps - 1000) last += e.total / 1000;
    }
    printf("  energy over 1e5 steps (dt = 0.1 dt_crit): max deviation %.2e, drift (last - first 1000-step means) %.2e"
           " of the oscillation energy %.3e J\n", worst, fabs(last - first) / e_osc, e_osc);
    /* 0.1 % (the target): velocity Verlet has a bounded O((w dt)^2)
     * energy error and no secular drift. */
    assert_true(worst < 1e-3);
    assert_true(fabs(last - first) / e_osc < 1e-3);
    uk_edem_destroy(&s);
}

/* A free 3x3x2 cluster spinning and vibrating, hit by an unbonded particle:
 * no external loads, so linear and angular momentum (spins included) stay
 * at their initial values up to round-off. */
static void test_momentum(void **state)
{
    (void)state;
    static grid g;
    const double r = 0.05;
    grid_build(&g, 3, 3, 2, r, 0.0);
    const size_t nc = g.roof.n;
    /* projectile */
    g.pos[3 * nc] = -0.3; g.pos[3 * nc + 1] = 0.1; g.pos[3 * nc + 2] = 0.04;
    g.rad[nc] = r; g.layer[nc] = 0;
    g.roof.n = nc + 1;
    uk_edem_params p;
    params_quiet(&p);
    p.material.young = 1e8;
    p.damping_ratio = 0.05;
    p.contact_damping_ratio = 0.2;
    p.friction = 0.3;
    uk_edem *s = NULL;
    assert_int_equal(uk_edem_create(&g.roof, &p, &s), UK_OK);
    unsigned seed = 3;
    for (size_t i = 0; i < nc; i++) {
        const double v[3] = {0.05 * frand(&seed), 0.05 * frand(&seed), 0.05 * frand(&seed)};
        const double w[3] = {1.0 * frand(&seed), 1.0 * frand(&seed), 2.0};
        assert_int_equal(uk_edem_set_velocity(s, i, v, w), UK_OK);
    }
    const double vp[3] = {2.0, 0, 0.1};
    assert_int_equal(uk_edem_set_velocity(s, nc, vp, NULL), UK_OK);
    double p0[3], l0[3], p1[3], l1[3];
    uk_edem_momentum(s, p0, l0);
    double pscale = 0, lscale = 0;
    for (size_t i = 0; i <= nc; i++) {
        const double *x = uk_edem_positions(s) + 3 * i, *v = uk_edem_velocities(s) + 3 * i, *w = uk_edem_angular_velocities(s) + 3 * i;
        const double vv = sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
        pscale += uk_edem_masses(s)[i] * vv;
        lscale += uk_edem_masses(s)[i] * vv * (sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]) + 0.5) +
                  uk_edem_inertias(s)[i] * sqrt(w[0] * w[0] + w[1] * w[1] + w[2] * w[2]);
    }
    const double dt = 0.5 * uk_edem_critical_dt(s);
    size_t max_contacts = 0;
    for (long it = 0; it < 40000; it++) {
        assert_int_equal(uk_edem_step(s, dt, NULL, NULL), UK_OK);
        if (uk_edem_contact_count(s) > max_contacts) max_contacts = uk_edem_contact_count(s);
    }
    uk_edem_momentum(s, p1, l1);
    double dp = 0, dl = 0;
    for (int d = 0; d < 3; d++) {
        dp = fmax(dp, fabs(p1[d] - p0[d]));
        dl = fmax(dl, fabs(l1[d] - l0[d]));
    }
    printf("  momentum over 4e4 steps (%zu contacts at most): |dp|/P = %.1e, |dL|/L = %.1e\n", max_contacts,
           dp / pscale, dl / lscale);
    assert_true(max_contacts > 0); /* the projectile did hit */
    /* 1e-10: pairwise equal and opposite forces with torques about one
     * contact point conserve both exactly in velocity Verlet; round-off only. */
    assert_true(dp / pscale < 1e-10);
    assert_true(dl / lscale < 1e-10);
    uk_edem_destroy(&s);
}

/* ---- friction ----
 * A bonded 2x2 block on a plane inclined by theta (gravity -z): it sticks
 * below atan(mu) and slides with a = g (sin theta - mu cos theta) above. */
static double incline_slide(double theta_deg, double mu, double t_end)
{
    static grid g;
    const double r = 0.05, th = theta_deg * M_PI / 180.0;
    const double tg[3] = {cos(th), 0, sin(th)}, nm[3] = {-sin(th), 0, cos(th)};
    uk_edem_params p;
    uk_edem_params_default(&p);
    p.material.young = 1e8;
    p.density = 1000.0;
    p.friction = mu;
    p.contact_damping_ratio = 0.5;
    p.n_walls = 1;
    p.walls[0].type = UK_EDEM_WALL_PLANE;
    memcpy(p.walls[0].normal, nm, sizeof nm);
    grid_build(&g, 2, 2, 1, r, 0.0);
    /* place the block on the plane: local (u, v) -> x = u t + v e_y + gap n */
    const double m = 4.0 * M_PI * p.density * r * r * r / 3.0;
    uk_edem *probe = NULL;
    assert_int_equal(uk_edem_create(&g.roof, &p, &probe), UK_OK);
    uk_edem_destroy(&probe);
    for (size_t i = 0; i < g.roof.n; i++) {
        const double u = g.pos[3 * i], v = g.pos[3 * i + 1];
        for (int d = 0; d < 3; d++) g.pos[3 * i + d] = u * tg[d] + (d == 1 ? v : 0) + r * nm[d];
    }
    uk_edem *s = NULL;
    assert_int_equal(uk_edem_create(&g.roof, &p, &s), UK_OK);
    (void)m;
    const double dt = 0.5 * uk_edem_critical_dt(s);
    const long steps = (long)(t_end / dt);
    for (long it = 0; it < steps; it++) assert_int_equal(uk_edem_step(s, dt, NULL, NULL), UK_OK);
    double disp = 0;
    for (size_t i = 0; i < g.roof.n; i++)
        for (int d = 0; d < 3; d++) disp += (uk_edem_positions(s)[3 * i + d] - g.pos[3 * i + d]) * tg[d] / g.roof.n;
    uk_edem_destroy(&s);
    return disp; /* m along the up-slope tangent (negative = down) */
}

static void test_friction_incline(void **state)
{
    (void)state;
    const double mu = 0.3, crit = atan(mu) * 180.0 / M_PI, t_end = 0.5;
    const double stick = incline_slide(crit - 3.0, mu, t_end);
    const double slide = incline_slide(crit + 3.0, mu, t_end);
    const double th = (crit + 3.0) * M_PI / 180.0;
    const double expect = -0.5 * G * (sin(th) - mu * cos(th)) * t_end * t_end;
    printf("  incline, atan(mu) = %.2f deg: at -3 deg moved %.2e m; at +3 deg %.5f m vs %.5f m (%+.2f %%)\n", crit,
           stick, slide, expect, 100 * (slide / expect - 1));
    /* sticking: only the elastic shear deflection m g sin(theta)/k_s (< 1e-6 m
     * here), far below the 2e-2 m the block would slide; sliding: 3 % for the
     * landing transient of the contact springs. */
    assert_true(fabs(stick) < 1e-5);
    assert_true(fabs(slide / expect - 1) < 0.03);
}

/* ---- error paths and breakage ---- */

static void test_errors_and_breakage(void **state)
{
    (void)state;
    static grid g;
    grid_build(&g, 2, 1, 1, 0.05, 0.0);
    uk_edem_params p;
    params_quiet(&p);
    p.material.young = 1e8;
    p.break_strain = 0.01;
    uk_edem *s = NULL;
    assert_int_equal(uk_edem_create(&g.roof, &p, &s), UK_OK);
    const double lim = uk_edem_critical_dt(s);
    assert_int_equal(uk_edem_step(s, 1.5 * lim, NULL, NULL), UK_ERR_INPUT);
    char want[64];
    snprintf(want, sizeof want, "%g s", lim);
    assert_non_null(strstr(uk_error_message(), want)); /* the message states the limit */
    /* pull the pair apart: the pore spring breaks past 1 % strain, once */
    const double f0[3] = {-2e5, 0, 0}, f1[3] = {2e5, 0, 0};
    assert_int_equal(uk_edem_add_point_force(s, 0, f0), UK_OK);
    assert_int_equal(uk_edem_add_point_force(s, 1, f1), UK_OK);
    for (int it = 0; it < 2000; it++) assert_int_equal(uk_edem_step(s, 0.5 * lim, NULL, NULL), UK_OK);
    assert_int_equal(uk_edem_broken_count(s), 1);
    uk_edem_destroy(&s);

    /* three layers cannot stand for a 1 mm plate */
    grid_build(&g, 3, 1, 3, 0.05, 0.0);
    p.material.thickness = 0.001;
    assert_int_equal(uk_edem_create(&g.roof, &p, &s), UK_ERR_INPUT);
    assert_null(s);
    assert_non_null(strstr(uk_error_message(), "roof.material.thickness"));
    p.material.thickness = 0;
    p.material.young = -1;
    assert_int_equal(uk_edem_create(&g.roof, &p, &s), UK_ERR_INPUT);
    assert_non_null(strstr(uk_error_message(), "roof.material.young"));
}

/* ---- bond normal force: sign and size ---- */

/* One pore spring between two touching spheres, stretched and then
 * compressed by 1 um along its axis with no velocities (no dashpot or shear
 * force): the routine must read +kn * 1e-6 in tension and -kn * 1e-6 in
 * compression, and the bond's force on b must point towards a in tension. */
static void test_bond_normal_force_sign(void **state)
{
    (void)state;
    static grid g;
    grid_build(&g, 2, 1, 1, 0.05, 0.0);
    uk_edem_params p;
    params_quiet(&p);
    uk_edem *s = NULL;
    assert_int_equal(uk_edem_create(&g.roof, &p, &s), UK_OK);
    assert_int_equal(uk_edem_bond_count(s), 1);
    size_t a, b;
    double kn, f[3], fn;
    int broken;
    assert_int_equal(uk_edem_bond_springs(s, 0, &kn, NULL, NULL, NULL), UK_OK);
    assert_int_equal(uk_edem_bond(s, 0, &a, &b, NULL, NULL), UK_OK);
    assert_true(a == 0 && b == 1);
    const double dl = 1e-6, want = kn * dl;
    /* the stretch is l - d0 with l = 0.1 m: rounding of l leaves ~2e-11
     * relative error in 1e-6; 1e-9 relative is well above it */
    const double tol = 1e-9 * want;

    const double xt[3] = {g.pos[3] + dl, g.pos[4], g.pos[5]};
    assert_int_equal(uk_edem_set_position(s, 1, xt), UK_OK);
    assert_int_equal(uk_edem_refresh_forces(s), UK_OK);
    uk_edem_bond_normal_forces(s, &fn);
    assert_int_equal(uk_edem_bond(s, 0, NULL, NULL, f, &broken), UK_OK);
    printf("  bond stretched 1 um: %+.9g N (rel. err %.1e), compressed: ", fn, fabs(fn - want) / want);
    assert_false(broken);
    assert_true(f[0] < 0.0); /* the force on b pulls it back towards a */
    assert_true(fn > 0.0);
    assert_true(fabs(fn - want) <= tol);

    const double xc[3] = {g.pos[3] - dl, g.pos[4], g.pos[5]};
    assert_int_equal(uk_edem_set_position(s, 1, xc), UK_OK);
    assert_int_equal(uk_edem_refresh_forces(s), UK_OK);
    uk_edem_bond_normal_forces(s, &fn);
    printf("%+.9g N (rel. err %.1e); kn * 1e-6 = %.9g N\n", fn, fabs(fn + want) / want, want);
    assert_true(fn < 0.0);
    assert_true(fabs(fn + want) <= tol);
    uk_edem_destroy(&s);

    /* a broken bond carries nothing */
    p.break_strain = 1e-6;
    assert_int_equal(uk_edem_create(&g.roof, &p, &s), UK_OK);
    const double xb[3] = {g.pos[3] + 1e-3, g.pos[4], g.pos[5]};
    assert_int_equal(uk_edem_set_position(s, 1, xb), UK_OK);
    assert_int_equal(uk_edem_refresh_forces(s), UK_OK);
    assert_int_equal(uk_edem_broken_count(s), 1);
    fn = -1.0;
    uk_edem_bond_normal_forces(s, &fn);
    assert_true(fn == 0.0);
    uk_edem_destroy(&s);
}

/* ---- time-step report ---- */

/* A strip of three spheres: the middle one has two bonds, the ends one, so
 * the middle one sets the limit; the report's limit is the smaller of the
 * translation and rotation limits and is the one uk_edem_step enforces. */
static void test_dt_report(void **state)
{
    (void)state;
    static grid g;
    grid_build(&g, 3, 1, 1, 0.05, 0.0);
    uk_edem_params p;
    params_quiet(&p);
    uk_edem *s = NULL;
    assert_int_equal(uk_edem_create(&g.roof, &p, &s), UK_OK);
    uk_edem_dt_report r;
    uk_edem_dt_report_get(s, &r);
    printf("  dt report: dt_crit %.4e s (translation %.4e s, rotation %.4e s), particle %zu\n", r.dt_crit,
           r.dt_translation, r.dt_rotation, r.particle);
    assert_true(r.dt_crit > 0 && isfinite(r.dt_crit));
    /* exact: the report and the query are the same stored number */
    assert_true(r.dt_crit == uk_edem_critical_dt(s));
    assert_true(r.dt_crit == fmin(r.dt_translation, r.dt_rotation));
    assert_int_equal(r.particle, 1);
    assert_int_equal(uk_edem_step(s, 1.01 * r.dt_crit, NULL, NULL), UK_ERR_INPUT);
    assert_int_equal(uk_edem_step(s, r.dt_crit, NULL, NULL), UK_OK);
    uk_edem_destroy(&s);
}

/* ---- rim seal ---- */

/* A disk roof: columns of nl layers on the square lattice (spacing 2r, a site
 * on the axis) whose spheres lie inside radius R (the packing's rule). */
static void disk_build(grid *g, double R, int nl, double r)
{
    const double L = 2.0 * r;
    const int k = (int)floor((R - r) / L) + 1;
    size_t n = 0;
    for (int i = -k; i <= k; i++)
        for (int j = -k; j <= k; j++) {
            if (hypot(i * L, j * L) > R - r + 1e-9 * r) continue;
            for (int l = 0; l < nl; l++) {
                g->pos[3 * n] = i * L;
                g->pos[3 * n + 1] = j * L;
                g->pos[3 * n + 2] = l * L;
                g->rad[n] = r;
                g->layer[n] = l;
                n++;
            }
        }
    grid_roof(g, n, nl, M_PI * R * R);
}

/* A box roof of nx x ny columns of nl layers centred on the origin. */
static void box_build(grid *g, int nx, int ny, int nl, double r)
{
    const double L = 2.0 * r;
    grid_build(g, nx, ny, nl, r, 0.0);
    for (size_t i = 0; i < g->roof.n; i++) {
        g->pos[3 * i] -= 0.5 * (nx - 1) * L;
        g->pos[3 * i + 1] -= 0.5 * (ny - 1) * L;
    }
}

/* Move every particle by d (m) in n_steps steps of dt at one velocity (set
 * again before each step, so the seal's stick springs see the motion), stop,
 * evaluate the forces at rest; the mean displacement actually made into moved. */
static void translate(uk_edem *s, const grid *g, const double d[3], int n_steps, double dt, double moved[3])
{
    const size_t n = uk_edem_count(s);
    const double v[3] = {d[0] / (n_steps * dt), d[1] / (n_steps * dt), d[2] / (n_steps * dt)}, zero[3] = {0, 0, 0};
    for (int k = 0; k < n_steps; k++) {
        for (size_t i = 0; i < n; i++) assert_int_equal(uk_edem_set_velocity(s, i, v, zero), UK_OK);
        assert_int_equal(uk_edem_step(s, dt, NULL, NULL), UK_OK);
    }
    for (size_t i = 0; i < n; i++) assert_int_equal(uk_edem_set_velocity(s, i, zero, zero), UK_OK);
    assert_int_equal(uk_edem_refresh_forces(s), UK_OK);
    for (int c = 0; c < 3; c++) {
        moved[c] = 0;
        for (size_t i = 0; i < n; i++) moved[c] += (uk_edem_positions(s)[3 * i + c] - g->pos[3 * i + c]) / n;
    }
}

static void seal_total(const uk_edem *s, double F[3])
{
    F[0] = F[1] = F[2] = 0;
    for (size_t i = 0; i < uk_edem_count(s); i++)
        for (int c = 0; c < 3; c++) F[c] += uk_edem_seal_forces(s)[3 * i + c];
}

/* The rim and its shares: rim particles are those whose sphere reaches
 * within 2r of the edge; the shares add up to the rim length; k_p = K share. */
static void test_seal_rim(void **state)
{
    (void)state;
    static grid g;
    const double R = 0.5, r = 0.025, K = 1e4, C = 50;
    disk_build(&g, R, 2, r);
    uk_edem_params p;
    params_quiet(&p);
    p.seal = (uk_edem_seal){.shape = UK_EDEM_SEAL_DISK, .radius = R, .stiffness = K, .damping = C, .friction = 0.3};
    uk_edem *s = NULL;
    assert_int_equal(uk_edem_create(&g.roof, &p, &s), UK_OK);
    uk_edem_seal_report rep;
    uk_edem_seal_info(s, &rep);
    size_t rim = 0;
    double sum_k = 0;
    for (size_t i = 0; i < g.roof.n; i++) {
        double k, c;
        uk_edem_seal_springs(s, i, &k, &c);
        const double edge = R - (hypot(g.pos[3 * i], g.pos[3 * i + 1]) + r);
        assert_true((k > 0) == (edge < 2 * r - 1e-9 * r));
        assert_true(fabs(c - k * C / K) <= 1e-12 * k); /* the same share */
        rim += k > 0;
        sum_k += k;
    }
    printf("  seal on a disk roof R = %g m, 2 layers: %zu rim particles, rim %.12g m (2 pi R = %.12g m), k_p %.4g to %.4g N/m\n",
           R, rep.particles, rep.length, 2 * M_PI * R, rep.k_min, rep.k_max);
    assert_int_equal(rep.particles, rim);
    assert_int_equal(rep.layers, 2);
    /* 1e-12: the shares tile the rim exactly (sums of angle differences) */
    assert_true(fabs(rep.length / (2 * M_PI * R) - 1) < 1e-12);
    assert_true(fabs(sum_k / (K * 2 * M_PI * R) - 1) < 1e-12);
    uk_edem_destroy(&s);

    /* a box: 9 x 5 columns, edges 0.01 m and 0.005 m beyond the outer spheres */
    box_build(&g, 9, 5, 1, r);
    const double hx = 4 * 2 * r + r + 0.01, hy = 2 * 2 * r + r + 0.005;
    p.seal = (uk_edem_seal){.shape = UK_EDEM_SEAL_BOX, .hx = hx, .hy = hy, .stiffness = K};
    assert_int_equal(uk_edem_create(&g.roof, &p, &s), UK_OK);
    uk_edem_seal_info(s, &rep);
    printf("  seal on a box roof %g x %g m: %zu rim particles (of 45), rim %.12g m\n", 2 * hx, 2 * hy, rep.particles,
           rep.length);
    assert_int_equal(rep.particles, 2 * 9 + 2 * 3); /* the outer ring */
    assert_true(fabs(rep.length / (4 * (hx + hy)) - 1) < 1e-12);
    uk_edem_destroy(&s);

    /* bad values are refused with the scene key */
    p.seal.stiffness = -1;
    assert_int_equal(uk_edem_create(&g.roof, &p, &s), UK_ERR_INPUT);
    assert_non_null(strstr(uk_error_message(), "roof.seal.stiffness"));
    assert_null(s);
}

/* A roof moved sideways by delta.  Without friction only the springs along
 * the wall normal act: on a disk sum k_p cos^2 = K x rim length x delta / 2
 * (the square lattice's rim is symmetric under a quarter turn), on a box the
 * sides facing the motion, K x 2 (2 hy) x delta.  With friction each rim
 * particle adds its stick spring along the wall up to the slider's bound
 * mu |radial force|: towards K x rim length x delta as mu grows, less the
 * rim where the wall is parallel to the motion (no radial force there). */
static void seal_sideways(int box, double mu, double *got, double *want)
{
    static grid g;
    const double r = 0.025, K = 1e4, R = 0.5, hx = 4 * 2 * r + r + 0.01, hy = 2 * 2 * r + r + 0.005;
    uk_edem_params p;
    params_quiet(&p);
    p.material.young = 1e7;
    if (box) {
        box_build(&g, 9, 5, 1, r);
        p.seal = (uk_edem_seal){.shape = UK_EDEM_SEAL_BOX, .hx = hx, .hy = hy, .stiffness = K, .friction = mu};
    } else {
        disk_build(&g, R, 1, r);
        p.seal = (uk_edem_seal){.shape = UK_EDEM_SEAL_DISK, .radius = R, .stiffness = K, .friction = mu};
    }
    uk_edem *s = NULL;
    assert_int_equal(uk_edem_create(&g.roof, &p, &s), UK_OK);
    uk_edem_seal_report rep;
    uk_edem_seal_info(s, &rep);
    const double d[3] = {1e-4, 0, 0};
    double moved[3], F[3];
    translate(s, &g, d, 10, 0.1 * uk_edem_critical_dt(s), moved);
    seal_total(s, F);
    *got = -F[0];
    if (mu == 0) {
        *want = (box ? K * 4 * hy : 0.5 * K * rep.length) * moved[0];
    } else {
        /* per rim particle at angle theta to its wall normal: the radial part
         * k_p delta cos^2, the part along the wall k_p delta sin^2 while it
         * sticks, at most mu k_p delta |sin cos| (both grow in proportion,
         * so each particle sticks or slips from the start) */
        *want = 0;
        for (size_t i = 0; i < g.roof.n; i++) {
            double k;
            uk_edem_seal_springs(s, i, &k, NULL);
            if (k == 0) continue;
            const double *x = g.pos + 3 * i, rho = hypot(x[0], x[1]);
            /* a box particle seals along x when the x side is the nearer one */
            const double c = box ? (hx - fabs(x[0]) <= hy - fabs(x[1]) ? 1.0 : 0.0) : x[0] / rho;
            const double sn2 = 1 - c * c;
            *want += k * moved[0] * (c * c + fmin(sn2, mu * fabs(c) * sqrt(sn2)));
        }
    }
    printf("  %s moved %.6g m, mu = %g: seal force %.6g N vs %.6g N (%+.3f %%) = %.4f K x rim x delta; across %.1e N\n",
           box ? "box" : "disk", moved[0], mu, *got, *want, 100 * (*got / *want - 1), *got / (K * rep.length * moved[0]),
           fabs(F[1]) + fabs(F[2]));
    /* the other components cancel by symmetry: 1e-9 of the force */
    assert_true(fabs(F[1]) + fabs(F[2]) < 1e-9 * fabs(F[0]));
    uk_edem_destroy(&s);
}

static void test_seal_force_law(void **state)
{
    (void)state;
    double got, want;
    /* 1 %: the brief's tolerance; the law is linear, the motion rigid up to
     * the bonds' strain under the seal's kicks (k_p dt^2 / m ~ 1e-4) */
    for (int box = 0; box < 2; box++) {
        seal_sideways(box, 0.0, &got, &want);
        assert_true(fabs(got / want - 1) < 0.01);
        seal_sideways(box, 0.3, &got, &want);
        assert_true(fabs(got / want - 1) < 0.01);
        seal_sideways(box, 10.0, &got, &want);
        assert_true(fabs(got / want - 1) < 0.01);
    }
}

/* Coulomb: a roof pushed sideways by delta (the rim at theta = 0 compressed)
 * and then slid along the wall by 20 delta, along y and then z: every rim
 * particle's force along the wall stays within mu |radial force|, and the
 * ones the slide moves along the wall are on the bound (slipping). */
static void test_seal_friction(void **state)
{
    (void)state;
    static grid g;
    const double r = 0.025, K = 1e4, R = 0.5, mu = 0.3, delta = 1e-4;
    disk_build(&g, R, 1, r);
    uk_edem_params p;
    params_quiet(&p);
    p.material.young = 1e7;
    p.seal = (uk_edem_seal){.shape = UK_EDEM_SEAL_DISK, .radius = R, .stiffness = K, .damping = 0, .friction = mu};
    uk_edem *s = NULL;
    assert_int_equal(uk_edem_create(&g.roof, &p, &s), UK_OK);
    const double dt = 0.1 * uk_edem_critical_dt(s);
    double moved[3];
    const double push[3] = {delta, 0, 0}, slide_y[3] = {0, 20 * delta, 0}, slide_z[3] = {0, 0, 20 * delta};
    translate(s, &g, push, 10, dt, moved);
    for (int pass = 0; pass < 2; pass++) {
        translate(s, &g, pass ? slide_z : slide_y, 40, dt, moved);
        double worst = 0, at_bound = 0, x_far = 0;
        size_t n_rim = 0;
        for (size_t i = 0; i < g.roof.n; i++) {
            double k;
            uk_edem_seal_springs(s, i, &k, NULL);
            if (k == 0) continue;
            const double *x = uk_edem_positions(s) + 3 * i, *F = uk_edem_seal_forces(s) + 3 * i;
            const double rho = hypot(x[0], x[1]), e[3] = {x[0] / rho, x[1] / rho, 0};
            const double fn = uk_vec_dot(F, e);
            double ft[3];
            for (int c = 0; c < 3; c++) ft[c] = F[c] - fn * e[c];
            const double ratio = uk_vec_norm(ft) / (mu * fabs(fn));
            worst = fmax(worst, ratio);
            /* the particle at theta = 0 (pushed in by delta, slid by 20 delta along the wall) */
            if (x[0] > x_far) { x_far = x[0]; at_bound = ratio; }
            n_rim++;
        }
        printf("  seal friction, slide along %s: max |F_t| / (mu |F_n|) over %zu rim particles %.15f, at theta = 0 %.15f\n",
               pass ? "z" : "y", n_rim, worst, at_bound);
        /* the slider scales the stick force to mu |F_n| exactly: round-off only */
        assert_true(worst <= 1.0 + 1e-12);
        assert_true(fabs(at_bound - 1.0) < 1e-12);
    }
    uk_edem_destroy(&s);
}

/* The step limit counts the wall contact and the seal: a light particle
 * pressed against a wall, stepped at half the reported limit, settles on the
 * static overlap F / k without overshooting twice it (the bound of a load
 * applied from rest); the limit lies below the particle-on-wall oscillator's
 * own.  A stiff seal: the limit shrinks as K grows, stays below the seal
 * oscillator's own, and a roof pressed into its seal stays bounded. */
static void test_step_limit_wall_and_seal(void **state)
{
    (void)state;
    static grid g;
    const double r = 0.05, F = 10.0, kc = 1e6, zc = 0.2;
    grid_build(&g, 1, 1, 1, r, 0.0);
    uk_edem_params p;
    params_quiet(&p);
    p.density = 20.0; /* a light particle: 0.0105 kg */
    p.contact_stiffness = kc;
    p.contact_damping_ratio = zc;
    p.n_walls = 1;
    p.walls[0] = (uk_edem_wall){.type = UK_EDEM_WALL_PLANE, .point = {r, 0, 0}, .normal = {-1, 0, 0}};
    uk_edem *s = NULL;
    assert_int_equal(uk_edem_create(&g.roof, &p, &s), UK_OK);
    const double f[3] = {F, 0, 0};
    assert_int_equal(uk_edem_add_point_force(s, 0, f), UK_OK);
    const double m = uk_edem_masses(s)[0], dt_c = uk_edem_critical_dt(s);
    const double sdof = 2.0 * (sqrt(1 + zc * zc) - zc) / sqrt(kc / m);
    double ov_max = 0;
    for (int it = 0; it < 4000; it++) {
        assert_int_equal(uk_edem_step(s, 0.5 * dt_c, NULL, NULL), UK_OK);
        ov_max = fmax(ov_max, uk_edem_positions(s)[0]); /* overlap = x (the wall at x = r) */
    }
    const double ov = uk_edem_positions(s)[0], ov_static = F / kc;
    uk_edem_contacts ct;
    uk_edem_contacts_get(s, &ct);
    printf("  light particle on a wall: limit %.4e s (its contact oscillator %.4e s); at 0.5 of it: overlap max %.4e m, "
           "final %.6e m vs F/k %.6e m; contact force %.6g N\n", dt_c, sdof, ov_max, ov, ov_static, ct.wall_max);
    assert_true(dt_c <= sdof);
    assert_true(ov_max <= 2.0 * ov_static * (1 + 1e-9));
    assert_true(fabs(ov / ov_static - 1) < 1e-6); /* settled: e^(-zeta omega t) ~ e^-300 */
    assert_true(fabs(ct.wall_max / F - 1) < 1e-6 && ct.wall_touching == 1);
    uk_edem_destroy(&s);

    /* a 13-site roof of soft bonds, its 8 outer particles on the seal */
    const double R = 0.125, rs = 0.025;
    disk_build(&g, R, 1, rs);
    params_quiet(&p);
    p.material.young = 1e6;
    assert_int_equal(uk_edem_create(&g.roof, &p, &s), UK_OK);
    const double dt_none = uk_edem_critical_dt(s);
    uk_edem_destroy(&s);
    const double Ks[3] = {1e6, 1e7, 1e8};
    double dt_K[3], dt_tr[3], dt_damped;
    for (int k = 0; k < 3; k++) {
        p.seal = (uk_edem_seal){.shape = UK_EDEM_SEAL_DISK, .radius = R, .stiffness = Ks[k]};
        assert_int_equal(uk_edem_create(&g.roof, &p, &s), UK_OK);
        uk_edem_dt_report rep;
        uk_edem_dt_report_get(s, &rep);
        dt_K[k] = rep.dt_crit;
        dt_tr[k] = rep.dt_translation;
        assert_true(rep.dt_unsealed == dt_none); /* exactly: the same rows without the seal */
        uk_edem_seal_report sr;
        uk_edem_seal_info(s, &sr);
        assert_int_equal(sr.particles, 8);
        assert_true(dt_K[k] <= 2.0 / sqrt(sr.k_max / uk_edem_masses(s)[0]));
        if (k < 2) {
            uk_edem_destroy(&s);
            continue;
        }
        /* the stiffest seal, undamped: press the rim in by 1e-4 m and let go */
        for (size_t i = 0; i < g.roof.n; i++) {
            double kp;
            uk_edem_seal_springs(s, i, &kp, NULL);
            if (kp == 0) continue;
            const double *x = g.pos + 3 * i, rho = hypot(x[0], x[1]);
            const double xi[3] = {x[0] * (1 - 1e-4 / rho), x[1] * (1 - 1e-4 / rho), x[2]};
            assert_int_equal(uk_edem_set_position(s, i, xi), UK_OK);
        }
        uk_edem_energy e0, e;
        assert_int_equal(uk_edem_refresh_forces(s), UK_OK);
        uk_edem_energy_get(s, &e0);
        double dev[2] = {0, 0};
        for (int it = 0; it < 20000; it++) {
            assert_int_equal(uk_edem_step(s, 0.5 * dt_K[k], NULL, NULL), UK_OK);
            uk_edem_energy_get(s, &e);
            dev[it >= 10000] = fmax(dev[it >= 10000], fabs(e.total - e0.total) / e0.total);
        }
        printf("  seal K = 1e6, 1e7, 1e8 N/m^2: limit %.4e, %.4e, %.4e s (translation %.4e, %.4e, %.4e s; none "
               "%.4e s); K = 1e8 pressed in, 2e4 steps at 0.5 of it: energy within %.3f (first 1e4 steps), %.3f (next) "
               "of %.4e J\n", dt_K[0], dt_K[1], dt_K[2], dt_tr[0], dt_tr[1], dt_tr[2], dt_none, dev[0], dev[1], e0.total);
        /* Verlet on a linear system keeps a modified energy; the energy of a
         * mode with omega dt = q oscillates by at most q^2 / (4 - q^2) of it,
         * 1/3 when the step is half a limit that is at least 2 / omega_max.
         * An unstable step grows without bound instead. */
        assert_true(dev[0] < 1.0 / 3.0 && dev[1] < 1.0 / 3.0);
        uk_edem_destroy(&s);
        /* the seal's dashpot shortens it further */
        p.seal.damping = 1e4;
        assert_int_equal(uk_edem_create(&g.roof, &p, &s), UK_OK);
        dt_damped = uk_edem_critical_dt(s);
        printf("  and with C = 1e4 N s/m^2: %.4e s\n", dt_damped);
        assert_true(dt_damped < dt_K[2]);
        uk_edem_destroy(&s);
    }
    /* the translation limit shrinks with every K; the limit once translation sets it */
    assert_true(dt_tr[1] < dt_tr[0] && dt_tr[2] < dt_tr[1]);
    assert_true(dt_K[0] <= dt_none && dt_K[1] <= dt_K[0] && dt_K[2] < dt_K[1]);
}

/* Scene -> params: walls from the tank, buoyancy only for fluid: hydrostatic,
 * the seal on the roof's footprint. */
static void test_params_from_scene(void **state)
{
    (void)state;
    static uk_scene sc;
    memset(&sc, 0, sizeof sc);
    sc.gravity = 9.81;
    sc.fluid = UK_FLUID_HYDROSTATIC;
    sc.liquid.density = 998.0;
    sc.tank.shape = UK_TANK_CYLINDER;
    sc.tank.radius = 0.5;
    sc.tank.liquid_depth = 0.6;
    sc.roof.density = 950.0;
    sc.roof.material.young = 1e9;
    sc.roof.material.poisson = 0.3;
    sc.roof.friction = 0.4;
    uk_edem_params p;
    assert_int_equal(uk_setup_roof_params(&sc, &p), UK_OK);
    assert_int_equal(p.n_walls, 2);
    assert_int_equal(p.walls[0].type, UK_EDEM_WALL_CYLINDER);
    assert_true(p.walls[1].point[2] == -0.6 && p.walls[1].normal[2] == 1.0);
    assert_true(p.liquid_density == 998.0 && p.friction == 0.4 && p.density == 950.0);
    assert_int_equal(p.seal.shape, UK_EDEM_SEAL_NONE); /* no roof.seal: no seal */
    sc.roof.rim_gap = 0.02;
    sc.roof.seal = (uk_seal_settings){.on = 1, .stiffness = 1e4, .damping = 50, .friction = 0.3};
    assert_int_equal(uk_setup_roof_params(&sc, &p), UK_OK);
    assert_int_equal(p.seal.shape, UK_EDEM_SEAL_DISK);
    assert_true(p.seal.radius == 0.5 - 0.02 && p.seal.stiffness == 1e4 && p.seal.damping == 50 && p.seal.friction == 0.3);
    sc.fluid = UK_FLUID_BEM;
    sc.tank.shape = UK_TANK_BOX;
    sc.tank.length = 2.0;
    sc.tank.width = 1.0;
    assert_int_equal(uk_setup_roof_params(&sc, &p), UK_OK);
    assert_int_equal(p.n_walls, 5);
    assert_true(p.liquid_density == 0.0);
    assert_int_equal(p.seal.shape, UK_EDEM_SEAL_BOX);
    assert_true(p.seal.hx == 1.0 - 0.02 && p.seal.hy == 0.5 - 0.02);
    /* a geo tank's roof is the disk of tank.radius less the rim gap */
    sc.tank.shape = UK_TANK_GEO;
    sc.tank.radius = 0.4;
    assert_int_equal(uk_setup_roof_params(&sc, &p), UK_OK);
    assert_int_equal(p.seal.shape, UK_EDEM_SEAL_DISK);
    assert_true(p.seal.radius == 0.4 - 0.02);
    assert_int_equal(p.n_walls, 1); /* the bottom only: the seal needs no wall */
}

/* One run of the thread test: a 42 x 42 x 3 roof (5292 particles, enough
 * for the force loops to run on the threads) in a cylinder that its corners
 * touch, on buoyancy, with a rim seal, mass damping and pore springs that
 * break (so element springs and neighbour rebuilds join in), set moving at
 * random; its final state after 200 steps. */
typedef struct {
    double *x, *v, *w, *phi;
    uk_edem_energy e;
    size_t broken, contacts, n;
} thread_run;

/* A crowd of nx x nx x 3 particles (radius 1 cm) in a cylinder on a floor,
 * with a rim seal with friction, brittle pore springs and contacts: what
 * every part of the force loop has to do.  Its arrays in *keep (freed by
 * crowd_free). */
typedef struct {
    double *pos, *rad;
    int32_t *layer;
} crowd;

static uk_edem *crowd_create(int nx, crowd *keep)
{
    const int nl = 3;
    const double r = 0.01, L = 2 * r, c0 = 0.5 * (nx - 1) * L;
    const size_t n = (size_t)nx * nx * nl;
    uk_roof roof;
    memset(&roof, 0, sizeof roof);
    double *pos = malloc(3 * n * sizeof *pos), *rad = malloc(n * sizeof *rad);
    int32_t *layer = malloc(n * sizeof *layer);
    assert_non_null(pos);
    assert_non_null(rad);
    assert_non_null(layer);
    size_t q = 0;
    for (int i = 0; i < nx; i++)
        for (int j = 0; j < nx; j++)
            for (int k = 0; k < nl; k++, q++) {
                pos[3 * q] = i * L - c0;
                pos[3 * q + 1] = j * L - c0;
                pos[3 * q + 2] = -0.01 + k * L;
                rad[q] = r;
                layer[q] = k;
            }
    roof.n = n;
    roof.positions = pos;
    roof.radii = rad;
    roof.layer = layer;
    roof.n_layers = nl;
    roof.footprint_area = nx * nx * L * L;
    uk_edem_params p;
    uk_edem_params_default(&p);
    p.density = 950.0;
    p.liquid_density = 1000.0;
    p.damping_ratio = 0.05;
    p.contact_damping_ratio = 0.2;
    p.mass_damping = 5.0;
    p.break_strain = 2e-4;
    p.n_walls = 2;
    p.walls[0].type = UK_EDEM_WALL_CYLINDER;
    p.walls[0].radius = c0 * sqrt(2.0) + 0.95 * r; /* the corner particles overlap it by r/20 */
    p.walls[1].type = UK_EDEM_WALL_PLANE;
    p.walls[1].point[2] = -0.5;
    p.walls[1].normal[2] = 1.0;
    p.seal.shape = UK_EDEM_SEAL_DISK;
    p.seal.radius = c0 + r;
    p.seal.stiffness = 1e6;
    p.seal.damping = 1e3;
    p.seal.friction = 0.3;
    uk_edem *s = NULL;
    assert_int_equal(uk_edem_create(&roof, &p, &s), UK_OK);
    keep->pos = pos;
    keep->rad = rad;
    keep->layer = layer;
    unsigned seed = 11;
    for (size_t i = 0; i < n; i++) {
        const double v[3] = {0.05 * frand(&seed), 0.05 * frand(&seed), 0.05 * frand(&seed)};
        const double w[3] = {2 * frand(&seed), 2 * frand(&seed), 2 * frand(&seed)};
        assert_int_equal(uk_edem_set_velocity(s, i, v, w), UK_OK);
    }
    return s;
}

static void crowd_free(crowd *c)
{
    free(c->pos);
    free(c->rad);
    free(c->layer);
}

static void thread_case(int threads, thread_run *out)
{
    omp_set_num_threads(threads);
    crowd keep;
    uk_edem *s = crowd_create(42, &keep);
    const size_t n = uk_edem_count(s);
    const double dt = 0.5 * uk_edem_critical_dt(s), a[3] = {0.3, -0.2, 0.1};
    for (int it = 0; it < 200; it++) assert_int_equal(uk_edem_step(s, dt, a, NULL), UK_OK);
    out->n = n;
    out->x = malloc(3 * n * sizeof(double));
    out->v = malloc(3 * n * sizeof(double));
    out->w = malloc(3 * n * sizeof(double));
    out->phi = malloc(3 * n * sizeof(double));
    memcpy(out->x, uk_edem_positions(s), 3 * n * sizeof(double));
    memcpy(out->v, uk_edem_velocities(s), 3 * n * sizeof(double));
    memcpy(out->w, uk_edem_angular_velocities(s), 3 * n * sizeof(double));
    memcpy(out->phi, uk_edem_rotations(s), 3 * n * sizeof(double));
    uk_edem_energy_get(s, &out->e);
    out->broken = uk_edem_broken_count(s);
    out->contacts = uk_edem_contact_count(s);
    uk_edem_destroy(&s);
    crowd_free(&keep);
}

static void thread_run_free(thread_run *t)
{
    free(t->x);
    free(t->v);
    free(t->w);
    free(t->phi);
}

/* The forces are summed in an order that does not depend on the number of
 * threads: one and two threads give the same state bit for bit. */
static void test_threads_same_result(void **state)
{
    (void)state;
    const int saved = omp_get_max_threads();
    thread_run one, two;
    thread_case(1, &one);
    thread_case(2, &two);
    omp_set_num_threads(saved);
    const size_t bytes = 3 * one.n * sizeof(double);
    printf("  1 and 2 threads, %zu particles, 200 steps: %zu springs broken, %zu contacts, dissipated %.6e J; "
           "state %s\n", one.n, one.broken, one.contacts, one.e.dissipated,
           memcmp(one.x, two.x, bytes) || memcmp(one.v, two.v, bytes) ? "differs" : "identical");
    assert_true(one.broken > 0 && one.contacts > 0);
    assert_int_equal(one.broken, two.broken);
    assert_int_equal(one.contacts, two.contacts);
    assert_memory_equal(one.x, two.x, bytes);
    assert_memory_equal(one.v, two.v, bytes);
    assert_memory_equal(one.w, two.w, bytes);
    assert_memory_equal(one.phi, two.phi, bytes);
    assert_memory_equal(&one.e, &two.e, sizeof one.e);
    thread_run_free(&one);
    thread_run_free(&two);
}

/* Save after 150 steps, step on; a new system restored from the save steps
 * on to the same state bit for bit and saves the same bytes.  The slot
 * measured at the start has room for the contact lists at any fill. */
static void test_checkpoint_round_trip(void **state)
{
    (void)state;
    crowd ka, kb;
    uk_edem *a = crowd_create(12, &ka), *b = crowd_create(12, &kb);
    uk_ckpt m = {0, NULL, 0, 0};
    assert_int_equal(uk_edem_checkpoint(a, &m), UK_OK);
    const size_t cap = m.pos;
    unsigned char *s1 = calloc(cap, 1), *s2 = calloc(cap, 1), *s3 = calloc(cap, 1);
    assert_true(s1 && s2 && s3);
    const double dt = 0.5 * uk_edem_critical_dt(a), acc[3] = {0.3, -0.2, 0.1};
    const size_t contacts0 = uk_edem_contact_count(a);
    for (int it = 0; it < 150; it++) assert_int_equal(uk_edem_step(a, dt, acc, NULL), UK_OK);
    uk_ckpt c1 = {0, s1, cap, 0};
    assert_int_equal(uk_edem_checkpoint(a, &c1), UK_OK);
    const size_t contacts1 = uk_edem_contact_count(a);
    for (int it = 0; it < 150; it++) assert_int_equal(uk_edem_step(a, dt, acc, NULL), UK_OK);
    uk_ckpt r = {1, s1, c1.pos, 0};
    assert_int_equal(uk_edem_checkpoint(b, &r), UK_OK);
    assert_int_equal(r.pos, c1.pos);
    for (int it = 0; it < 150; it++) assert_int_equal(uk_edem_step(b, dt, acc, NULL), UK_OK);
    uk_ckpt c2 = {0, s2, cap, 0}, c3 = {0, s3, cap, 0};
    assert_int_equal(uk_edem_checkpoint(a, &c2), UK_OK);
    assert_int_equal(uk_edem_checkpoint(b, &c3), UK_OK);
    printf("  checkpoint of %zu particles: %zu bytes of %zu reserved; contacts %zu -> %zu -> %zu, %zu springs broken\n",
           uk_edem_count(a), c1.pos, cap, contacts0, contacts1, uk_edem_contact_count(a), uk_edem_broken_count(a));
    assert_true(contacts1 != uk_edem_contact_count(a) && uk_edem_broken_count(a) > 0); /* the lists changed */
    assert_int_equal(c2.pos, c3.pos);
    assert_memory_equal(s2, s3, c2.pos);
    assert_memory_equal(uk_edem_positions(a), uk_edem_positions(b), 3 * uk_edem_count(a) * sizeof(double));
    /* a buffer too short is an error, not an overrun */
    uk_ckpt small = {0, s3, c2.pos - 1, 0};
    assert_int_equal(uk_edem_checkpoint(a, &small), UK_ERR_INPUT);
    free(s1);
    free(s2);
    free(s3);
    uk_edem_destroy(&a);
    uk_edem_destroy(&b);
    crowd_free(&ka);
    crowd_free(&kb);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_beam_one_layer),
        cmocka_unit_test(test_beam_three_layers),
        cmocka_unit_test(test_float_heave_pitch),
        cmocka_unit_test(test_float_uniform_load),
        cmocka_unit_test(test_energy_drift),
        cmocka_unit_test(test_momentum),
        cmocka_unit_test(test_friction_incline),
        cmocka_unit_test(test_errors_and_breakage),
        cmocka_unit_test(test_bond_normal_force_sign),
        cmocka_unit_test(test_dt_report),
        cmocka_unit_test(test_params_from_scene),
        cmocka_unit_test(test_seal_rim),
        cmocka_unit_test(test_seal_force_law),
        cmocka_unit_test(test_seal_friction),
        cmocka_unit_test(test_step_limit_wall_and_seal),
        cmocka_unit_test(test_threads_same_result),
        cmocka_unit_test(test_checkpoint_round_trip),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
