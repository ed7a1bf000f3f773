/* uk_spectrum — elastic response spectra of a base acceleration.
 *
 * A single-degree-of-freedom oscillator of natural period T (omega = 2 pi / T)
 * and damping ratio zeta under the ground acceleration a(t),
 *   x'' + 2 zeta omega x' + omega^2 x = -a(t),
 * from rest.  a(t) is sampled at a uniform step h and taken as linear between
 * samples; the oscillator is then advanced exactly over each step (the
 * recurrence of Nigam & Jennings 1969: the closed-form solution for a linear
 * load, written as a 2 x 2 propagation of the homogeneous part plus the
 * particular solution).  The spectra are the largest |x| over the samples:
 *   SD = max |x|  (m),  PSV = omega SD  (m/s),  PSA = omega^2 SD  (m/s^2).
 * docs/post.md has the formulas.
 */
#ifndef UK_SPECTRUM_H
#define UK_SPECTRUM_H

#include <stddef.h>

/* One response point. */
typedef struct {
    double sd;      /* m, spectral displacement max |x| */
    double t_peak;  /* s, time of the largest |x| (sample time) */
    double psv;     /* m/s, pseudo-velocity omega SD */
    double psa;     /* m/s^2, pseudo-acceleration omega^2 SD */
} uk_spectrum_point;

/* Response of one oscillator (period T > 0 s, 0 <= zeta < 1) to the n >= 2
 * samples a[0..n-1] (m/s^2) at step h > 0 s (a[0] at t = 0).  When x_out is
 * not NULL it gets x at every sample (m).  UK_ERR_INPUT for bad arguments. */
int uk_spectrum_oscillator(const double *a, size_t n, double h, double period, double zeta,
                           uk_spectrum_point *out, double *x_out);

/* The spectrum at n_periods periods (each > 0 s): out[i] for periods[i]. */
int uk_spectrum_compute(const double *a, size_t n, double h, double zeta, size_t n_periods,
                        const double *periods, uk_spectrum_point *out);

/* n >= 2 periods spaced evenly in log T from t_min to t_max (s) into periods[n]. */
int uk_spectrum_periods(double t_min, double t_max, size_t n, double *periods);

#endif
