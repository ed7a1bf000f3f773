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
#include "uk_setup.h"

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

/* Scene -> params: walls from the tank, buoyancy only for fluid: hydrostatic. */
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
    sc.fluid = UK_FLUID_BEM;
    sc.tank.shape = UK_TANK_BOX;
    sc.tank.length = 2.0;
    sc.tank.width = 1.0;
    assert_int_equal(uk_setup_roof_params(&sc, &p), UK_OK);
    assert_int_equal(p.n_walls, 5);
    assert_true(p.liquid_density == 0.0);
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
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
