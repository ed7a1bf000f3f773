#include "uk_theory.h"

#include <math.h>
#include <stdlib.h>

#include "uk_error.h"
#include "uk_excite.h"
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

int uk_theory_elevation(const uk_scene *s, double x, double y, int n_modes, size_t n, const double *t, double *eta)
{
    int status = UK_OK;
    uk_excite *ex = NULL;
    uk_rk4 *rk = NULL;
    mode *modes = calloc(2 * (size_t)n_modes, sizeof *modes);
    double *state = calloc(4 * (size_t)n_modes, sizeof *state); /* y, y' per mode per direction */
    UK_CHECK_GOTO(modes && state, UK_ERR_NOMEM, "out of memory");
    UK_CALL_GOTO(build_modes(s, x, y, n_modes, modes, modes + n_modes));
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
        double e = 0.0;
        for (int i = 0; i < 2 * n_modes; i++) e += state[2 * i] * modes[i].shape;
        eta[k] = e;
    }
cleanup:
    uk_rk4_destroy(&rk);
    uk_excite_destroy(&ex);
    free(modes);
    free(state);
    return status;
}
