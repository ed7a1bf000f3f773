/* uk_signal — small analyses of sampled time series (free-decay frequency,
 * decay rate), shared by tests and benchmarks. */
#ifndef UK_SIGNAL_H
#define UK_SIGNAL_H

#include <stddef.h>

/* Angular frequency (rad/s) of an oscillating series y(t) at uniform steps:
 * local maxima located by parabolic interpolation, period from a least-
 * squares line through their times.  Needs at least 3 maxima. */
int uk_signal_frequency(const double *t, const double *y, size_t n, double *omega);

/* Peaks of |y| by parabolic interpolation: up to max_peaks (time, value)
 * pairs of the local maxima of y; returns the number found. */
size_t uk_signal_maxima(const double *t, const double *y, size_t n, double *peak_t, double *peak_y,
                        size_t max_peaks);

#endif
