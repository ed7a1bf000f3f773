#include "uk_plot.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <plplot.h>

#include "uk_error.h"

/* PLplot reports trouble through plabort (recoverable) and plexit (fatal;
 * it calls exit() unless the exit handler returns non-zero).  Both handlers
 * keep the first message; every stage checks it. */
static int plot_failed;
static char plot_message[256];

static void keep_message(const char *msg)
{
    if (!plot_failed) snprintf(plot_message, sizeof plot_message, "%s", msg && *msg ? msg : "unknown error");
    plot_failed = 1;
}

static void on_abort(const char *msg)
{
    keep_message(msg);
}

static int on_exit_request(const char *msg)
{
    keep_message(msg);
    return 1; /* non-zero: PLplot returns instead of calling exit() */
}

/* Palette (cmap0): 0 background, 1 axes and text, then N_CURVE_COLORS curve
 * colours, then the same colours darkened (dashed curves, drawn on top of the
 * solid ones so that a theory curve stays visible where it matches the data). */
static const int base_rgb[][3] = {{31, 119, 180}, {214, 39, 40}, {44, 160, 44}, {148, 103, 189},
                                  {255, 127, 14}, {23, 190, 207}, {140, 86, 75}, {127, 127, 127}};
#define N_CURVE_COLORS ((int)(sizeof base_rgb / sizeof base_rgb[0]))
#define N_PALETTE (2 + 2 * N_CURVE_COLORS)
#define DARKEN 0.55

static void set_palette(void)
{
    PLINT r[N_PALETTE], g[N_PALETTE], b[N_PALETTE];
    r[0] = g[0] = b[0] = 255;
    r[1] = g[1] = b[1] = 0;
    for (int i = 0; i < N_CURVE_COLORS; i++) {
        r[2 + i] = base_rgb[i][0];
        g[2 + i] = base_rgb[i][1];
        b[2 + i] = base_rgb[i][2];
        r[2 + N_CURVE_COLORS + i] = (PLINT)(DARKEN * base_rgb[i][0]);
        g[2 + N_CURVE_COLORS + i] = (PLINT)(DARKEN * base_rgb[i][1]);
        b[2 + N_CURVE_COLORS + i] = (PLINT)(DARKEN * base_rgb[i][2]);
    }
    plscmap0(r, g, b, N_PALETTE);
}

int uk_plot_lines(const char *path, int width, int height, const char *title, const char *xlabel,
                  const char *ylabel, size_t n_points, const double *x, const uk_plot_curve *curves,
                  size_t n_curves)
{
    UK_CHECK(path && *path && x && (n_curves == 0 || curves), UK_ERR_INPUT, "uk_plot_lines: missing argument");
    UK_CHECK(n_curves >= 1, UK_ERR_INPUT, "%s: nothing to plot (no curves)", path);
    for (size_t i = 1; i < n_points; i++)
        UK_CHECK(!isfinite(x[i]) || !isfinite(x[i - 1]) || x[i] > x[i - 1], UK_ERR_INPUT,
                 "%s: x must increase (x[%zu] = %g after %g)", path, i, x[i], x[i - 1]);
    uk_plot_series *series = calloc(n_curves, sizeof *series);
    UK_CHECK(series, UK_ERR_NOMEM, "out of memory");
    for (size_t c = 0; c < n_curves; c++)
        series[c] = (uk_plot_series){curves[c].label, n_points, x, curves[c].y, curves[c].color, curves[c].dashed, 0};
    int status = uk_plot_series_png(path, width, height, title, xlabel, ylabel, NULL, series, n_curves);
    free(series);
    return status;
}

/* axis value as plotted: log10 on a log axis */
static double axis_value(double v, int log_axis) { return log_axis ? log10(v) : v; }

int uk_plot_series_png(const char *path, int width, int height, const char *title, const char *xlabel,
                       const char *ylabel, const uk_plot_axes *axes, const uk_plot_series *curves, size_t n_curves)
{
    int status = UK_OK, begun = 0;
    PLINT old_stream = 0, stream = -1;
    char *tmp = NULL;
    PLINT *opt = NULL, *colors = NULL, *styles = NULL;
    PLFLT *widths = NULL;
    const char **texts = NULL;
    double *px = NULL, *py = NULL;
    const int log_x = axes && axes->log_x, log_y = axes && axes->log_y;
    UK_CHECK(path && *path && (n_curves == 0 || curves), UK_ERR_INPUT, "uk_plot: missing argument");
    UK_CHECK(n_curves >= 1, UK_ERR_INPUT, "%s: nothing to plot (no curves)", path);
    UK_CHECK(width >= 100 && height >= 100 && width <= 10000 && height <= 10000, UK_ERR_INPUT,
             "%s: plot size %dx%d pixels, expected 100..10000 each", path, width, height);
    double xmin = INFINITY, xmax = -INFINITY, ymin = INFINITY, ymax = -INFINITY;
    size_t longest = 0;
    for (size_t c = 0; c < n_curves; c++) {
        const uk_plot_series *cv = &curves[c];
        UK_CHECK(cv->x && cv->y, UK_ERR_INPUT, "%s: curve %zu has no values", path, c);
        UK_CHECK(cv->n >= (cv->points ? 1u : 2u), UK_ERR_INPUT, "%s: a plot needs at least 2 points, got %zu", path,
                 cv->n);
        if (cv->n > longest) longest = cv->n;
        for (size_t i = 0; i < cv->n; i++) {
            double xv = cv->x[i], yv = cv->y[i];
            UK_CHECK(isfinite(xv), UK_ERR_NUMERIC, "%s: x[%zu] is not finite", path, i);
            UK_CHECK(isfinite(yv), UK_ERR_NUMERIC, "%s: curve '%s' value %zu is not finite", path,
                     cv->label ? cv->label : "", i);
            UK_CHECK((!log_x || xv > 0) && (!log_y || yv > 0), UK_ERR_INPUT,
                     "%s: curve '%s' value %zu is not positive on a log axis", path, cv->label ? cv->label : "", i);
            xv = axis_value(xv, log_x);
            yv = axis_value(yv, log_y);
            xmin = fmin(xmin, xv);
            xmax = fmax(xmax, xv);
            ymin = fmin(ymin, yv);
            ymax = fmax(ymax, yv);
        }
    }
    double span = ymax - ymin, mid = 0.5 * (ymax + ymin);
    if (!(span > 1e-12 * fmax(1.0, fabs(mid)))) span = fmax(1e-3, 0.1 * fabs(mid)); /* flat curves */
    double lo = mid - 0.55 * span, hi = mid + 0.55 * span;
    if (!(xmax > xmin)) {
        xmin -= 0.5;
        xmax += 0.5;
    } else if (log_x) {
        double pad = 0.05 * (xmax - xmin);
        xmin -= pad;
        xmax += pad;
    }

    size_t n = strlen(path) + 5;
    UK_CHECK_GOTO(tmp = malloc(n), UK_ERR_NOMEM, "out of memory");
    snprintf(tmp, n, "%s.tmp", path);
    FILE *probe = fopen(tmp, "wb"); /* PLplot cannot report an unwritable file cleanly */
    UK_CHECK_GOTO(probe != NULL, UK_ERR_IO, "%s: cannot create: %s", tmp, strerror(errno));
    fclose(probe);

    UK_CHECK_GOTO((opt = calloc(n_curves, sizeof *opt)) && (colors = calloc(n_curves, sizeof *colors)) &&
                      (styles = calloc(n_curves, sizeof *styles)) && (widths = calloc(n_curves, sizeof *widths)) &&
                      (texts = calloc(n_curves, sizeof *texts)) && (px = calloc(longest, sizeof *px)) &&
                      (py = calloc(longest, sizeof *py)),
                  UK_ERR_NOMEM, "out of memory");

    plot_failed = 0;
    plot_message[0] = '\0';
    plsexit(on_exit_request);
    plsabort(on_abort);
    plgstrm(&old_stream);
    plmkstrm(&stream);
    UK_CHECK_GOTO(stream >= 0 && !plot_failed, UK_ERR_LIB, "%s: PLplot: cannot create a plot stream (%s)", path,
                  plot_failed ? plot_message : "no free stream");
    plsdev("pngcairo");
    plsfnam(tmp);
    plspage(0.0, 0.0, width, height, 0, 0);
    set_palette();
    plinit();
    begun = 1;
    UK_CHECK_GOTO(!plot_failed, UK_ERR_LIB, "%s: PLplot: %s", path, plot_message);

    plcol0(1);
    plschr(0.0, 0.9);
    pladv(0);
    plvpor(0.09, 0.70, 0.11, 0.90); /* the legend goes to the right of the axes */
    plwind(xmin, xmax, lo, hi);
    plbox(log_x ? "bcnstl" : "bcnst", 0.0, 0, log_y ? "bcnstvl" : "bcnstv", 0.0, 0);
    pllab(xlabel ? xlabel : "", ylabel ? ylabel : "", title ? title : "");
    for (int pass = 0; pass < 2; pass++) /* solid curves first, dashed on top */
        for (size_t c = 0; c < n_curves; c++) {
            const uk_plot_series *cv = &curves[c];
            int dashed = cv->dashed != 0;
            if (dashed != pass) continue;
            int col = 2 + (cv->color % N_CURVE_COLORS + N_CURVE_COLORS) % N_CURVE_COLORS +
                      (dashed ? N_CURVE_COLORS : 0);
            for (size_t i = 0; i < cv->n; i++) {
                px[i] = axis_value(cv->x[i], log_x);
                py[i] = axis_value(cv->y[i], log_y);
            }
            plcol0(col);
            pllsty(dashed ? 2 : 1);
            plwidth(dashed ? 1.5 : 2.5);
            if (cv->n >= 2 && cv->points != 2) plline((PLINT)cv->n, px, py);
            if (cv->points) {
                plssym(0.0, 1.2);
                plpoin((PLINT)cv->n, px, py, 17);
            }
            opt[c] = PL_LEGEND_LINE;
            colors[c] = col;
            styles[c] = dashed ? 2 : 1;
            widths[c] = dashed ? 1.5 : 2.5;
            texts[c] = cv->label ? cv->label : "";
        }
    pllsty(1);
    plwidth(1.0);
    plcol0(1);
    PLFLT lw, lh;
    PLINT text_colors[64];
    for (int i = 0; i < 64; i++) text_colors[i] = 1;
    PLINT n_legend = n_curves > 64 ? 64 : (PLINT)n_curves;
    pllegend(&lw, &lh, PL_LEGEND_BACKGROUND | PL_LEGEND_BOUNDING_BOX, PL_POSITION_RIGHT | PL_POSITION_OUTSIDE,
             0.02, 0.0, 0.06, 0, 1, 1, 0, 0, n_legend, opt, 1.0, 0.8, 2.0, 0.0, text_colors, texts, NULL, NULL,
             NULL, NULL, colors, styles, widths, NULL, NULL, NULL, NULL);
    UK_CHECK_GOTO(!plot_failed, UK_ERR_LIB, "%s: PLplot: %s", path, plot_message);
    plend1();
    begun = 0;
    plsstrm(old_stream);
    UK_CHECK_GOTO(!plot_failed, UK_ERR_LIB, "%s: PLplot: %s", path, plot_message);
    FILE *f = fopen(tmp, "rb");
    unsigned char sig[8] = {0};
    size_t got = f ? fread(sig, 1, sizeof sig, f) : 0;
    if (f) fclose(f);
    UK_CHECK_GOTO(got == 8 && sig[0] == 0x89 && sig[1] == 'P', UK_ERR_LIB,
                  "%s: PLplot's pngcairo device wrote no PNG (is plplot-driver-cairo installed?)", path);
    UK_CHECK_GOTO(rename(tmp, path) == 0, UK_ERR_IO, "%s: cannot rename %s into place: %s", path, tmp,
                  strerror(errno));
    free(tmp);
    tmp = NULL;
cleanup:
    if (begun) {
        plend1();
        plsstrm(old_stream);
    } else if (stream >= 0 && status != UK_OK && stream != old_stream) {
        plend1(); /* the stream was made but not initialised */
        plsstrm(old_stream);
    }
    if (tmp) remove(tmp);
    free(tmp);
    free(opt);
    free(colors);
    free(styles);
    free(widths);
    free(texts);
    free(px);
    free(py);
    plsexit(NULL);
    plsabort(NULL);
    return status;
}
