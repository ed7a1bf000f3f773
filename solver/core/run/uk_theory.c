#include "uk_theory.h"

#include <math.h>
#include <stdlib.h>

#include "uk_dense.h"
#include "uk_error.h"
#include "uk_excite.h"
#include "uk_quad.h"
#include "uk_rk4.h"

/* J1'(x) = J0(x) - J1(x)/x;  J1''(x) = -J1'(x)/x - (1 - 1/x^2) J1(x) */
static double j1p(double x) { return j0(x) - j1(x) / x; }
static double j1pp(double x) { return -j1p(x) / x - (1.0 - 1.0 / (x * x)) * j1(x); }

double uk_theory_j1prime_root(int n)
{
    /* McMahon's asymptotic start, beta - 7/(8 beta) with beta = (n - 1/4) pi
     * (Abramowitz & Stegun 9.5.13 for nu = 1), refined by Newton */
    double beta = (n - 0.25) * M_PI;
    double x = n == 1 ? 1.8412 : beta - 7.0 / (8.0 * beta);
    for (int it = 0; it < 50; it++) {
        double dx = j1p(x) / j1pp(x);
        x -= dx;
        if (fabs(dx) < 1e-15 * x) break;
    }
    return x;
}

int uk_theory_applies(const uk_scene *s)
{
    return (s->tank.shape == UK_TANK_CYLINDER || s->tank.shape == UK_TANK_BOX) && s->roof.type == UK_ROOF_NONE;
}

/* One family of modes: frequency, coefficient b_n of the coordinate, and the
 * mode shape at the probe. */
typedef struct {
    double omega, b, shape;
} mode;

static int build_modes(const uk_scene *s, double x, double y, int n_modes, mode *mx, mode *my)
{
    const double g = s->gravity, h = s->tank.liquid_depth;
    if (s->tank.shape == UK_TANK_CYLINDER) {
        const double R = s->tank.radius, r = hypot(x, y);
        const double c = r > 0 ? x / r : 1.0, sn = r > 0 ? y / r : 0.0;
        for (int n = 0; n < n_modes; n++) {
            double eps = uk_theory_j1prime_root(n + 1), k = eps / R;
            double omega = sqrt(g * k * tanh(k * h));
            /* r cos(theta) = sum b_n J1(k_n r) cos(theta), b_n = 2R / ((eps^2 - 1) J1(eps)) */
            double b = 2.0 * R / ((eps * eps - 1.0) * j1(eps));
            mx[n] = (mode){omega, b, j1(k * r) * c};
            my[n] = (mode){omega, b, j1(k * r) * sn};
        }
        return UK_OK;
    }
    if (s->tank.shape == UK_TANK_BOX) {
        for (int n = 0; n < n_modes; n++) {
            int m = 2 * n + 1; /* odd modes carry x */
            double L = s->tank.length, W = s->tank.width;
            double kx = m * M_PI / L, ky = m * M_PI / W;
            /* x = sum b_m cos(m pi (x + L/2) / L), b_m = -4 L / (m pi)^2 (m odd) */
            mx[n] = (mode){sqrt(g * kx * tanh(kx * h)), -4.0 * L / (m * m * M_PI * M_PI), cos(kx * (x + L / 2))};
            my[n] = (mode){sqrt(g * ky * tanh(ky * h)), -4.0 * W / (m * m * M_PI * M_PI), cos(ky * (y + W / 2))};
        }
        return UK_OK;
    }
    return UK_ERROR(UK_ERR_INPUT, "linear theory is available for cylinder and box tanks only");
}

int uk_theory_first_frequency(const uk_scene *s, double *omega)
{
    mode mx, my;
    UK_CALL(build_modes(s, 0.0, 0.0, 1, &mx, &my));
    int along_y = s->tank.shape == UK_TANK_BOX && s->excitation.axis[0] == 0.0 && s->excitation.axis[1] != 0.0;
    *omega = along_y ? my.omega : mx.omega;
    return UK_OK;
}

/* Each mode obeys y'' + mu y' + w^2 y = c s(t): the rates of the state
 * (y, y') of every mode, for the RK4 stepper. */
typedef struct {
    const mode *modes;
    int n_modes;
    const uk_excite *ex;
    double g, mu;
} modal_ctx;

static int modal_rates(void *ctx, int stage, double t, const double *y, double *dydt)
{
    const modal_ctx *mc = ctx;
    double a[3];
    uk_excite_eval(mc->ex, t, a);
    for (int i = 0; i < 2 * mc->n_modes; i++) {
        const mode *m = &mc->modes[i];
        const double c = -(m->omega * m->omega / mc->g) * m->b; /* the first n_modes along x, then along y */
        const double w2 = m->omega * m->omega;
        dydt[2 * i] = y[2 * i + 1];
        dydt[2 * i + 1] = c * a[i < mc->n_modes ? 0 : 1] - mc->mu * y[2 * i + 1] - w2 * y[2 * i];
    }
    return UK_OK;
}

/* The modal states at the n increasing times t from rest: out(k, state)
 * turns the state [y, y'] of every mode (x family, then y family) at t[k]
 * into the k-th output. */
typedef void (*modal_out)(void *ctx, size_t k, const double *state, const mode *modes, int n_modes);

static int integrate_modes(const uk_scene *s, const mode *modes, int n_modes, size_t n, const double *t,
                           modal_out out, void *ctx)
{
    int status = UK_OK;
    uk_excite *ex = NULL;
    uk_rk4 *rk = NULL;
    double *state = calloc(4 * (size_t)n_modes, sizeof *state); /* y, y' per mode per direction */
    UK_CHECK_GOTO(state, UK_ERR_NOMEM, "out of memory");
    UK_CALL_GOTO(uk_excite_create(s, &ex));
    UK_CALL_GOTO(uk_rk4_create(4 * (size_t)n_modes, &rk));

    modal_ctx mc = {modes, n_modes, ex, s->gravity, s->liquid.damping};
    double wmax = 0.0;
    for (int i = 0; i < 2 * n_modes; i++) wmax = fmax(wmax, modes[i].omega);
    const double hmax = 2.0 * M_PI / wmax / 400.0;

    double now = 0.0;
    for (size_t k = 0; k < n; k++) {
        UK_CHECK_GOTO(t[k] >= now, UK_ERR_INPUT, "theory times must increase");
        while (now < t[k]) {
            double h = fmin(hmax, t[k] - now);
            UK_CALL_GOTO(uk_rk4_step(rk, now, h, state, state, modal_rates, NULL, &mc));
            now += h;
        }
        out(ctx, k, state, modes, n_modes);
    }
cleanup:
    uk_rk4_destroy(&rk);
    uk_excite_destroy(&ex);
    free(state);
    return status;
}

static void elevation_out(void *ctx, size_t k, const double *state, const mode *modes, int n_modes)
{
    double *eta = ctx, e = 0.0;
    for (int i = 0; i < 2 * n_modes; i++) e += state[2 * i] * modes[i].shape;
    eta[k] = e;
}

int uk_theory_elevation(const uk_scene *s, double x, double y, int n_modes, size_t n, const double *t, double *eta)
{
    mode *modes = calloc(2 * (size_t)n_modes, sizeof *modes);
    UK_CHECK(modes, UK_ERR_NOMEM, "out of memory");
    int status = build_modes(s, x, y, n_modes, modes, modes + n_modes);
    if (status == UK_OK) status = integrate_modes(s, modes, n_modes, n, t, elevation_out, eta);
    free(modes);
    return status;
}

/* Base shear (docs/theory.md, "Base shear"): F = -rho V a - rho sum_n c_n y_n''
 * per direction, y_n'' from the modal equation, c_n the wall integral of the
 * mode's potential rate per unit y_n'' (cylinder: pi R J1(eps_n) / k_n^2; box:
 * -2 W / k_n^2 along x, -2 L / k_n^2 along y). */
typedef struct {
    const uk_scene *s;
    double *force; /* [n][2] */
    const double *c; /* [2 n_modes] */
} shear_ctx;

static void shear_out(void *ctx, size_t k, const double *state, const mode *modes, int n_modes)
{
    shear_ctx *sc = ctx;
    const uk_scene *s = sc->s;
    const double g = s->gravity, mu = s->liquid.damping, rho = s->liquid.density, h = s->tank.liquid_depth;
    const double volume = s->tank.shape == UK_TANK_CYLINDER ? M_PI * s->tank.radius * s->tank.radius * h
                                                             : s->tank.length * s->tank.width * h;
    const double a[2] = {sc->force[2 * k], sc->force[2 * k + 1]}; /* a(t[k]), put there by the caller */
    for (int d = 0; d < 2; d++) {
        double f = -rho * volume * a[d];
        for (int i = d * n_modes; i < (d + 1) * n_modes; i++) {
            const mode *m = &modes[i];
            double w2 = m->omega * m->omega;
            double acc = -(w2 / g) * m->b * a[d] - mu * state[2 * i + 1] - w2 * state[2 * i];
            f -= rho * sc->c[i] * acc;
        }
        sc->force[2 * k + d] = f;
    }
}

int uk_theory_base_shear(const uk_scene *s, int n_modes, size_t n, const double *t, double *force)
{
    int status = UK_OK;
    uk_excite *ex = NULL;
    mode *modes = calloc(2 * (size_t)n_modes, sizeof *modes);
    double *c = calloc(2 * (size_t)n_modes, sizeof *c);
    UK_CHECK_GOTO(modes && c, UK_ERR_NOMEM, "out of memory");
    UK_CALL_GOTO(build_modes(s, 0.0, 0.0, n_modes, modes, modes + n_modes));
    for (int i = 0; i < n_modes; i++) {
        if (s->tank.shape == UK_TANK_CYLINDER) {
            double eps = uk_theory_j1prime_root(i + 1), k = eps / s->tank.radius;
            c[i] = c[n_modes + i] = M_PI * s->tank.radius * j1(eps) / (k * k);
        } else {
            double m = 2 * i + 1, kx = m * M_PI / s->tank.length, ky = m * M_PI / s->tank.width;
            c[i] = -2.0 * s->tank.width / (kx * kx);
            c[n_modes + i] = -2.0 * s->tank.length / (ky * ky);
        }
    }
    /* the output callback reads a(t[k]) from force[k] (filled here first) */
    UK_CALL_GOTO(uk_excite_create(s, &ex));
    for (size_t k = 0; k < n; k++) {
        double a[3];
        uk_excite_eval(ex, t[k], a);
        force[2 * k] = a[0];
        force[2 * k + 1] = a[1];
    }
    shear_ctx sc = {s, force, c};
    UK_CALL_GOTO(integrate_modes(s, modes, n_modes, n, t, shear_out, &sc));
cleanup:
    uk_excite_destroy(&ex);
    free(modes);
    free(c);
    return status;
}

/* ---- limp roof (docs/coupling.md, section 9) ---- */

static int roof_check(const uk_theory_roof *in, double *omega)
{
    UK_CHECK(in && omega, UK_ERR_INPUT, "roof theory: no input or no output");
    UK_CHECK(in->shape == UK_TANK_CYLINDER || in->shape == UK_TANK_BOX, UK_ERR_INPUT,
             "roof theory: shape must be cylinder or box (got %d)", (int)in->shape);
    UK_CHECK(isfinite(in->size) && in->size > 0, UK_ERR_INPUT, "roof theory: tank size must be > 0 m (got %g)",
             in->size);
    UK_CHECK(isfinite(in->depth) && in->depth > 0, UK_ERR_INPUT,
             "roof theory: liquid depth under the roof must be > 0 m (got %g)", in->depth);
    UK_CHECK(isfinite(in->mass) && in->mass >= 0, UK_ERR_INPUT,
             "roof theory: areal mass must be >= 0 kg/m^2 (got %g)", in->mass);
    UK_CHECK(isfinite(in->rho) && in->rho > 0, UK_ERR_INPUT, "roof theory: density must be > 0 kg/m^3 (got %g)",
             in->rho);
    UK_CHECK(isfinite(in->g) && in->g > 0, UK_ERR_INPUT, "roof theory: gravity must be > 0 m/s^2 (got %g)", in->g);
    return UK_OK;
}

/* wavenumber of the n-th (n = 1, 2, ...) antisymmetric bare-tank mode (1/m) */
static double roof_k(const uk_theory_roof *in, int n)
{
    return in->shape == UK_TANK_CYLINDER ? uk_theory_j1prime_root(n) / in->size : (2 * n - 1) * M_PI / in->size;
}

int uk_theory_roof_full_cover(const uk_theory_roof *in, double *omega)
{
    UK_CALL(roof_check(in, omega));
    const double k = roof_k(in, 1), kt = k * tanh(k * in->depth);
    *omega = sqrt(in->g * kt / (1.0 + in->mass * kt / in->rho));
    return UK_OK;
}

enum { GL_POINTS = 16 };

int uk_theory_roof_frequency(const uk_theory_roof *in, double *omega)
{
    UK_CALL(roof_check(in, omega));
    const int n = in->n_terms;
    const int cyl = in->shape == UK_TANK_CYLINDER;
    const double edge = cyl ? in->size : 0.5 * in->size; /* wall at r = R or x = L/2 */
    UK_CHECK(n >= 1 && n <= 2000, UK_ERR_INPUT, "roof theory: n_terms must be 1..2000 (got %d)", n);
    UK_CHECK(isfinite(in->gap) && in->gap >= 0 && in->gap <= edge, UK_ERR_INPUT,
             "roof theory: gap must be in [0, %g] m (got %g)", edge, in->gap);
    const double a = edge - in->gap; /* roof edge */

    /* quadrature for M on [0, a]: panels of 16-point Gauss-Legendre, each
     * spanning at most 2 rad of the fastest product cos((k_m + k_n) r) */
    const double kmax = roof_k(in, n);
    const int panels = a > 0 ? 4 + (int)ceil(kmax * a) : 0;
    const size_t nq = (size_t)panels * GL_POINTS;

    int status = UK_OK;
    double *A = calloc((size_t)n * n, sizeof *A), *B = calloc((size_t)n * n, sizeof *B);
    double *lam = calloc((size_t)n, sizeof *lam), *kt = calloc((size_t)n, sizeof *kt);
    double *nn = calloc((size_t)n, sizeof *nn), *kk = calloc((size_t)n, sizeof *kk);
    double *qw = calloc(nq ? nq : 1, sizeof *qw), *psi = calloc(nq ? nq * n : 1, sizeof *psi);
    UK_CHECK_GOTO(A && B && lam && kt && nn && kk && qw && psi, UK_ERR_NOMEM, "roof theory: out of memory for %d terms", n);

    for (int j = 0; j < n; j++) kk[j] = roof_k(in, j + 1);
    double gx[GL_POINTS], gw[GL_POINTS]; /* on [0, 1] */
    UK_CALL_GOTO(uk_quad_gauss_legendre(GL_POINTS, gx, gw));
    for (int p = 0; p < panels; p++) {
        const double lo = a * p / panels, width = a / panels;
        for (int q = 0; q < GL_POINTS; q++) {
            const size_t iq = (size_t)p * GL_POINTS + q;
            const double r = lo + width * gx[q];
            /* measure r dr on the disc (the cos^2 theta factor cancels); twice
             * dx on the slab (the product of two odd modes is even in x) */
            qw[iq] = width * gw[q] * (cyl ? r : 2.0);
            for (int j = 0; j < n; j++) psi[(size_t)j * nq + iq] = cyl ? j1(kk[j] * r) : sin(kk[j] * r);
        }
    }
    for (int j = 0; j < n; j++) {
        const double k = kk[j];
        kt[j] = k * tanh(k * in->depth);
        if (cyl) {
            const double eps = k * in->size, J = j1(eps);
            nn[j] = 0.5 * in->size * in->size * (1.0 - 1.0 / (eps * eps)) * J * J;
        } else {
            nn[j] = 0.5 * in->size;
        }
    }
    /* with modes normalised by sqrt(N_n) and divided by rho:
     *   g I a = omega^2 (diag(1 / (k_n t_n)) + (m_s / rho) Mhat) a,
     *   Mhat_mn = int_roof psi_m psi_n / sqrt(N_m N_n) */
    for (int j = 0; j < n; j++) {
        A[(size_t)j * n + j] = in->g;
        for (int i = 0; i <= j; i++) {
            const double *pi = psi + (size_t)i * nq, *pj = psi + (size_t)j * nq;
            double sum = 0.0;
            for (size_t q = 0; q < nq; q++) sum += qw[q] * pi[q] * pj[q];
            B[(size_t)j * n + i] = in->mass / in->rho * sum / sqrt(nn[i] * nn[j]);
        }
        B[(size_t)j * n + j] += 1.0 / kt[j];
    }
    UK_CALL_GOTO(uk_dense_sym_gen_eig(n, A, n, B, n, lam));
    UK_CHECK_GOTO(lam[0] > 0, UK_ERR_NUMERIC, "roof theory: lowest eigenvalue %g is not positive", lam[0]);
    *omega = sqrt(lam[0]);
cleanup:
    free(A);
    free(B);
    free(lam);
    free(kt);
    free(nn);
    free(kk);
    free(qw);
    free(psi);
    return status;
}
