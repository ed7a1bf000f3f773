/* uk_plot — PNG line plots (the only code that includes plplot.h).
 *
 * PLplot's pngcairo device draws into "<path>.tmp", renamed to <path> when
 * the plot is complete, so a failure leaves no half-written PNG.  PLplot's
 * own error and exit paths are routed into uk_error (PLplot would otherwise
 * print and call exit()); its warnings become errors too.  Each plot uses its
 * own PLplot stream, created and ended inside uk_plot_lines.
 */
#ifndef UK_PLOT_H
#define UK_PLOT_H

#include <stddef.h>

/* One curve: y[n_points] against the plot's x. */
typedef struct {
    const char *label; /* legend text (UTF-8) */
    const double *y;
    int color;         /* palette index 0..7 (curves sharing a colour share a probe) */
    int dashed;        /* 0 = solid, 1 = dashed */
} uk_plot_curve;

/* Write a PNG (width x height pixels) of n_curves curves over x[n_points]
 * with axis labels, a title and a legend.  Non-finite values are refused
 * (UK_ERR_NUMERIC); n_points >= 2 and x increasing.  UK_ERR_LIB when PLplot
 * fails, UK_ERR_IO when the file cannot be written. */
int uk_plot_lines(const char *path, int width, int height, const char *title, const char *xlabel,
                  const char *ylabel, size_t n_points, const double *x, const uk_plot_curve *curves,
                  size_t n_curves);

/* A curve with its own x: n points, drawn as a line (n >= 2) and, when
 * points != 0, as markers; points == 2: markers only (a scatter plot). */
typedef struct {
    const char *label;
    size_t n;
    const double *x, *y;
    int color;  /* palette index 0..7 */
    int dashed; /* 0 = solid, 1 = dashed */
    int points; /* 1 = mark each point, 2 = markers only */
} uk_plot_series;

typedef struct {
    int log_x, log_y; /* 1 = logarithmic axis (values must be positive) */
} uk_plot_axes;

/* The general form of uk_plot_lines: curves with their own x, optional log
 * axes (axes may be NULL: both linear). */
int uk_plot_series_png(const char *path, int width, int height, const char *title, const char *xlabel,
                       const char *ylabel, const uk_plot_axes *axes, const uk_plot_series *curves, size_t n_curves);

#endif
