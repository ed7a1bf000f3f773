#include "uk_spectrum.h"

#include <math.h>

#include "uk_error.h"

/* Over one step h the load is a(tau) = a0 + s tau (s = (a1 - a0) / h).  The
 * particular solution of x'' + 2 zeta w x' + w^2 x = -(a0 + s tau) is
 *   xp(tau) = -(a0 + s tau) / w^2 + 2 zeta s / w^3,   xp' = -s / w^2,
 * and the rest, x - xp, is a free damped vibration propagated exactly by
 *   [xh, vh](h) = P [xh, vh](0),  wd = w sqrt(1 - zeta^2),  E = exp(-zeta w h):
 *   P11 = E (cos wd h + zeta w / wd sin wd h),  P12 = E sin wd h / wd,
 *   P21 = -E w^2 / wd sin wd h,                 P22 = E (cos wd h - zeta w / wd sin wd h).
 * Collecting the terms gives Nigam & Jennings' (1969) recurrence. */
int uk_spectrum_oscillator(const double *a, size_t n, double h, double period, double zeta,
                           uk_spectrum_point *out, double *x_out)
{
    UK_CHECK(a && out && n >= 2, UK_ERR_INPUT, "response spectrum: needs at least 2 acceleration samples");
    UK_CHECK(h > 0.0 && isfinite(h), UK_ERR_INPUT, "response spectrum: sample step %g s, expected > 0", h);
    UK_CHECK(period > 0.0 && isfinite(period), UK_ERR_INPUT, "response spectrum: period %g s, expected > 0", period);
    UK_CHECK(zeta >= 0.0 && zeta < 1.0, UK_ERR_INPUT, "response spectrum: damping ratio %g, expected 0 <= zeta < 1",
             zeta);
    const double w = 2.0 * M_PI / period, wd = w * sqrt(1.0 - zeta * zeta);
    const double E = exp(-zeta * w * h), c = cos(wd * h), sn = sin(wd * h);
    const double p11 = E * (c + zeta * w / wd * sn), p12 = E * sn / wd;
    const double p21 = -E * w * w / wd * sn, p22 = E * (c - zeta * w / wd * sn);
    const double w2 = w * w, w3 = w2 * w;
    double x = 0.0, v = 0.0, peak = 0.0, t_peak = 0.0;
    if (x_out) x_out[0] = 0.0;
    for (size_t i = 0; i + 1 < n; i++) {
        double s = (a[i + 1] - a[i]) / h;
        double xp0 = -a[i] / w2 + 2.0 * zeta * s / w3, vp = -s / w2;
        double xh = x - xp0, vh = v - vp;
        double xh1 = p11 * xh + p12 * vh, vh1 = p21 * xh + p22 * vh;
        x = xh1 + xp0 - s * h / w2;
        v = vh1 + vp;
        if (x_out) x_out[i + 1] = x;
        if (fabs(x) > peak) {
            peak = fabs(x);
            t_peak = (double)(i + 1) * h;
        }
    }
    UK_CHECK(isfinite(peak), UK_ERR_NUMERIC, "response spectrum: the acceleration is not finite");
    out->sd = peak;
    out->t_peak = t_peak;
    out->psv = w * peak;
    out->psa = w2 * peak;
    return UK_OK;
}

int uk_spectrum_compute(const double *a, size_t n, double h, double zeta, size_t n_periods, const double *periods,
                        uk_spectrum_point *out)
{
    for (size_t i = 0; i < n_periods; i++) UK_CALL(uk_spectrum_oscillator(a, n, h, periods[i], zeta, out + i, NULL));
    return UK_OK;
}

int uk_spectrum_periods(double t_min, double t_max, size_t n, double *periods)
{
    UK_CHECK(n >= 2 && t_min > 0.0 && t_max > t_min, UK_ERR_INPUT,
             "response spectrum: periods %g..%g s in %zu steps, expected 0 < min < max and 2 or more", t_min, t_max,
             n);
    double l0 = log(t_min), l1 = log(t_max);
    for (size_t i = 0; i < n; i++) periods[i] = exp(l0 + (l1 - l0) * (double)i / (double)(n - 1));
    periods[0] = t_min;
    periods[n - 1] = t_max;
    return UK_OK;
}
