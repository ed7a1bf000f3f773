#include "uk_excite.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "uk_error.h"
#include "uk_scene.h"

struct uk_excite {
    uk_excite_type type;
    double axis[3];
    double amplitude, omega, phase; /* sine */
    double *t, *a;                  /* table */
    size_t n;
};

/* Parse one data line "t a" / "t,a"; returns 1 if it held data, 0 if blank or
 * a comment, -1 if malformed. */
static int parse_line(char *line, double *t, double *a)
{
    char *hash = strchr(line, '#');
    if (hash) *hash = '\0';
    for (char *p = line; *p; p++)
        if (*p == ',' || *p == ';') *p = ' ';
    char *p = line;
    while (isspace((unsigned char)*p)) p++;
    if (!*p) return 0;
    char *end;
    errno = 0;
    *t = strtod(p, &end);
    if (end == p || errno) return -1;
    p = end;
    *a = strtod(p, &end);
    if (end == p || errno) return -1;
    while (isspace((unsigned char)*end)) end++;
    if (*end) return -1;
    return isfinite(*t) && isfinite(*a) ? 1 : -1;
}

static int read_table(uk_excite *ex, const char *path)
{
    int status = UK_OK;
    FILE *f = fopen(path, "r");
    UK_CHECK(f, UK_ERR_IO, "%s: cannot open the excitation table: %s", path, strerror(errno));
    size_t cap = 0;
    char line[1024];
    int lineno = 0;
    while (fgets(line, sizeof line, f)) {
        lineno++;
        double t, a;
        int got = parse_line(line, &t, &a);
        UK_CHECK_GOTO(got >= 0, UK_ERR_INPUT,
                      "%s:%d: expected two numbers (t in s, a in m/s^2) separated by a comma or spaces", path, lineno);
        if (!got) continue;
        UK_CHECK_GOTO(ex->n == 0 || t > ex->t[ex->n - 1], UK_ERR_INPUT,
                      "%s:%d: times must increase, got t = %g s after %g s", path, lineno, t, ex->t[ex->n - 1]);
        if (ex->n == cap) {
            cap = cap ? 2 * cap : 256;
            double *nt = realloc(ex->t, cap * sizeof *nt);
            UK_CHECK_GOTO(nt, UK_ERR_NOMEM, "out of memory");
            ex->t = nt;
            double *na = realloc(ex->a, cap * sizeof *na);
            UK_CHECK_GOTO(na, UK_ERR_NOMEM, "out of memory");
            ex->a = na;
        }
        ex->t[ex->n] = t;
        ex->a[ex->n] = a;
        ex->n++;
    }
    UK_CHECK_GOTO(!ferror(f), UK_ERR_IO, "%s: read error", path);
    UK_CHECK_GOTO(ex->n >= 2, UK_ERR_INPUT, "%s: expected at least two samples, got %zu", path, ex->n);
cleanup:
    fclose(f);
    return status;
}

int uk_excite_create(const uk_scene *scene, uk_excite **out)
{
    *out = NULL;
    uk_excite *ex = calloc(1, sizeof *ex);
    UK_CHECK(ex, UK_ERR_NOMEM, "out of memory");
    const uk_excitation_settings *s = &scene->excitation;
    ex->type = s->type;
    memcpy(ex->axis, s->axis, sizeof ex->axis);
    ex->amplitude = s->amplitude;
    ex->omega = 2.0 * M_PI * s->frequency;
    ex->phase = s->phase;
    if (s->type == UK_EXCITE_TABLE) {
        int status = read_table(ex, s->file);
        if (status) {
            uk_excite_destroy(&ex);
            return status;
        }
    }
    *out = ex;
    return UK_OK;
}

void uk_excite_destroy(uk_excite **ex)
{
    if (!ex || !*ex) return;
    free((*ex)->t);
    free((*ex)->a);
    free(*ex);
    *ex = NULL;
}

/* The scalar signal s(t), m/s^2. */
static double signal_at(const uk_excite *ex, double t)
{
    switch (ex->type) {
    case UK_EXCITE_SINE: return ex->amplitude * sin(ex->omega * t + ex->phase);
    case UK_EXCITE_TABLE: {
        if (t < ex->t[0] || t > ex->t[ex->n - 1]) return 0.0;
        /* binary search for the interval holding t */
        size_t lo = 0, hi = ex->n - 1;
        while (hi - lo > 1) {
            size_t mid = (lo + hi) / 2;
            if (ex->t[mid] <= t) lo = mid; else hi = mid;
        }
        double w = (t - ex->t[lo]) / (ex->t[hi] - ex->t[lo]);
        return (1.0 - w) * ex->a[lo] + w * ex->a[hi];
    }
    default: return 0.0;
    }
}

void uk_excite_eval(const uk_excite *ex, double t, double a[3])
{
    double s = signal_at(ex, t);
    for (int k = 0; k < 3; k++) a[k] = s * ex->axis[k];
}

double uk_excite_peak(const uk_excite *ex)
{
    if (ex->type == UK_EXCITE_SINE) return fabs(ex->amplitude);
    double m = 0.0;
    for (size_t i = 0; i < ex->n; i++) m = fmax(m, fabs(ex->a[i]));
    return m;
}

size_t uk_excite_samples(const uk_excite *ex) { return ex->n; }
