#include "uk_signal.h"

#include <math.h>
#include <stdlib.h>

#include "uk_error.h"

size_t uk_signal_maxima(const double *t, const double *y, size_t n, double *peak_t, double *peak_y,
                        size_t max_peaks)
{
    size_t found = 0;
    for (size_t i = 1; i + 1 < n && found < max_peaks; i++) {
        if (!(y[i] > y[i - 1] && y[i] >= y[i + 1])) continue;
        /* parabola through the three samples (uniform spacing h) */
        double h = t[i + 1] - t[i];
        double d = y[i - 1] - 2.0 * y[i] + y[i + 1];
        double off = d != 0.0 ? 0.5 * (y[i - 1] - y[i + 1]) / d : 0.0;
        peak_t[found] = t[i] + off * h;
        peak_y[found] = y[i] - 0.25 * (y[i - 1] - y[i + 1]) * off;
        found++;
    }
    return found;
}

int uk_signal_frequency(const double *t, const double *y, size_t n, double *omega)
{
    size_t cap = n / 2 + 1;
    double *pt = malloc(cap * sizeof *pt), *py = malloc(cap * sizeof *py);
    if (!pt || !py) {
        free(pt);
        free(py);
        return UK_ERROR(UK_ERR_NOMEM, "out of memory");
    }
    size_t m = uk_signal_maxima(t, y, n, pt, py, cap);
    free(py);
    if (m < 3) {
        free(pt);
        return UK_ERROR(UK_ERR_NUMERIC, "fewer than 3 maxima in the series: cannot measure a frequency");
    }
    /* least squares t_k = t0 + k T */
    double sk = 0, st = 0, skk = 0, skt = 0;
    for (size_t k = 0; k < m; k++) {
        sk += k;
        st += pt[k];
        skk += (double)k * k;
        skt += k * pt[k];
    }
    double T = (m * skt - sk * st) / (m * skk - sk * sk);
    free(pt);
    *omega = 2.0 * M_PI / T;
    return UK_OK;
}
