#include "uk_motion.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "uk_error.h"

/* ------------------------------------------------------------------------ */
/* Samples                                                                  */

static int push(uk_motion *m, size_t *cap, double t, double a)
{
    if (m->n == *cap) {
        size_t c = *cap ? 2 * *cap : 1024;
        double *nt = realloc(m->t, c * sizeof *nt);
        UK_CHECK(nt, UK_ERR_NOMEM, "out of memory reading a record");
        m->t = nt;
        double *na = realloc(m->a, c * sizeof *na);
        UK_CHECK(na, UK_ERR_NOMEM, "out of memory reading a record");
        m->a = na;
        *cap = c;
    }
    m->t[m->n] = t;
    m->a[m->n] = a;
    m->n++;
    return UK_OK;
}

/* A file read line by line (any length), counting lines from 1. */
typedef struct {
    const char *path;
    FILE *f;
    char *line;
    size_t cap;
    int lineno;
} reader;

/* 1: a line in r->line (newline stripped), 0: end of file, < 0: error set. */
static int next_line(reader *r)
{
    errno = 0;
    ssize_t got = getline(&r->line, &r->cap, r->f);
    if (got < 0) {
        if (ferror(r->f)) return UK_ERROR(UK_ERR_IO, "%s:%d: read error: %s", r->path, r->lineno + 1, strerror(errno));
        return 0;
    }
    r->lineno++;
    while (got > 0 && (r->line[got - 1] == '\n' || r->line[got - 1] == '\r')) r->line[--got] = '\0';
    return 1;
}

/* The next whitespace-separated token of *p (NUL-terminated in place), or NULL. */
static char *token(char **p)
{
    char *s = *p;
    while (isspace((unsigned char)*s)) s++;
    if (!*s) return NULL;
    char *e = s;
    while (*e && !isspace((unsigned char)*e)) e++;
    if (*e) *e++ = '\0';
    *p = e;
    return s;
}

static int whole_double(const char *s, double *v)
{
    char *end;
    errno = 0;
    *v = strtod(s, &end);
    return end != s && *end == '\0' && !errno && isfinite(*v);
}

/* ------------------------------------------------------------------------ */
/* K-NET / KiK-net ASCII                                                    */

static const char *const knet_labels[17] = {
    "Origin Time", "Lat.", "Long.", "Depth. (km)", "Mag.", "Station Code", "Station Lat.", "Station Long.",
    "Station Height(m)", "Record Time", "Sampling Freq(Hz)", "Duration Time(s)", "Dir.", "Scale Factor",
    "Max. Acc. (gal)", "Last Correction", "Memo."};

/* The header's Duration Time and Max. Acc. against the counts read: a file
 * cut short, or a Scale Factor that is not the data's, fails here rather than
 * driving a run with a wrong record.  NIED prints the duration in whole
 * seconds (1 s + one sample of slack) and the peak to 0.001 gal, of the
 * record with its mean (offset) removed; the raw peak is accepted as well
 * (2 % + 0.01 gal). */
static int knet_header_agrees(const reader *r, const uk_motion *m, double duration, int duration_line,
                              double max_acc, int max_acc_line)
{
    const double span = (double)m->n * m->dt;
    UK_CHECK(fabs(span - duration) <= 1.0 + m->dt, UK_ERR_INPUT,
             "%s:%d: Duration Time(s) says %g s, the data has %zu samples at %g Hz = %g s (a file cut short, or a "
             "wrong header)", r->path, duration_line, duration, m->n, 1.0 / m->dt, span);
    double mean = 0.0, raw = 0.0, centred = 0.0;
    for (size_t i = 0; i < m->n; i++) mean += m->a[i];
    mean /= (double)(m->n ? m->n : 1);
    for (size_t i = 0; i < m->n; i++) {
        raw = fmax(raw, fabs(m->a[i]));
        centred = fmax(centred, fabs(m->a[i] - mean));
    }
    const double tol = 0.02 * max_acc + 0.01;
    UK_CHECK(fabs(centred - max_acc) <= tol || fabs(raw - max_acc) <= tol, UK_ERR_INPUT,
             "%s:%d: Max. Acc. (gal) says %g gal, the counts times the Scale Factor peak at %.4g gal (%.4g with the "
             "mean removed): the Scale Factor or the data is not this record's", r->path, max_acc_line, max_acc, raw,
             centred);
    return UK_OK;
}

static int read_knet(reader *r, uk_motion *m)
{
    double freq = 0.0, num = 0.0, den = 0.0, duration = 0.0, max_acc = 0.0;
    int duration_line = 0, max_acc_line = 0;
    for (int k = 0; k < 17; k++) {
        int got = next_line(r);
        if (got < 0) return got;
        UK_CHECK(got, UK_ERR_INPUT, "%s:%d: the K-NET header ends early, expected line %d \"%s\"", r->path,
                 r->lineno + 1, k + 1, knet_labels[k]);
        size_t n = strlen(knet_labels[k]);
        UK_CHECK(strncmp(r->line, knet_labels[k], n) == 0, UK_ERR_INPUT,
                 "%s:%d: K-NET header: expected \"%s\" (line %d of the 17 header lines), got \"%.40s\"", r->path,
                 r->lineno, knet_labels[k], k + 1, r->line);
        const char *v = r->line + n;
        while (isspace((unsigned char)*v)) v++;
        char *end;
        if (k == 10) { /* Sampling Freq(Hz): "100Hz" */
            errno = 0;
            freq = strtod(v, &end);
            UK_CHECK(end != v && !errno && isfinite(freq) && freq > 0 && strcasecmp(end, "Hz") == 0, UK_ERR_INPUT,
                     "%s:%d: Sampling Freq(Hz): expected a positive frequency like 100Hz, got \"%s\"", r->path,
                     r->lineno, v);
        } else if (k == 13) { /* Scale Factor: "2000(gal)/8388608" */
            errno = 0;
            num = strtod(v, &end);
            int ok = end != v && !errno && isfinite(num) && num > 0 && strncmp(end, "(gal)/", 6) == 0;
            if (ok) {
                const char *d = end + 6;
                den = strtod(d, &end);
                ok = end != d && *end == '\0' && !errno && isfinite(den) && den > 0;
            }
            UK_CHECK(ok, UK_ERR_INPUT, "%s:%d: Scale Factor: expected a factor like 2000(gal)/8388608, got \"%s\"",
                     r->path, r->lineno, v);
        } else if (k == 11 || k == 14) { /* Duration Time(s) "300", Max. Acc. (gal) "812.345": checked below */
            double x;
            UK_CHECK(whole_double(v, &x) && x >= 0, UK_ERR_INPUT, "%s:%d: %s: expected a number >= 0, got \"%s\"",
                     r->path, r->lineno, knet_labels[k], v);
            if (k == 11) duration = x, duration_line = r->lineno;
            else max_acc = x, max_acc_line = r->lineno;
        }
    }
    m->dt = 1.0 / freq;
    m->units = UK_MOTION_GAL;
    const double factor = num / den; /* gal per count */
    size_t cap = 0;
    int got;
    while ((got = next_line(r)) > 0) {
        char *p = r->line, *tok;
        while ((tok = token(&p)) != NULL) {
            char *end;
            errno = 0;
            long c = strtol(tok, &end, 10);
            UK_CHECK(end != tok && *end == '\0' && !errno, UK_ERR_INPUT,
                     "%s:%d: expected an integer count (K-NET data, 8 a line), got \"%.40s\"", r->path, r->lineno,
                     tok);
            UK_CALL(push(m, &cap, (double)m->n * m->dt, (double)c * factor));
        }
    }
    if (got < 0) return got;
    return knet_header_agrees(r, m, duration, duration_line, max_acc, max_acc_line);
}

/* ------------------------------------------------------------------------ */
/* PEER NGA .AT2                                                            */

/* The first place `key` occurs in `s`, ignoring case, or NULL. */
static const char *find_nocase(const char *s, const char *key)
{
    size_t n = strlen(key);
    for (; *s; s++)
        if (strncasecmp(s, key, n) == 0) return s;
    return NULL;
}

/* The number after "KEY" and an optional '=' (case-insensitive), or NULL. */
static const char *after_key(const char *line, const char *key)
{
    for (const char *p = line; (p = find_nocase(p, key)) != NULL; p++) {
        const char *q = p + strlen(key);
        while (isspace((unsigned char)*q)) q++;
        if (*q == '=') {
            q++;
            while (isspace((unsigned char)*q)) q++;
            return q;
        }
    }
    return NULL;
}

/* Line 4: "NPTS= 2000, DT= .02000 SEC" or the older "2000 0.0200 NPTS, DT". */
static int peer_counts(const reader *r, long *npts, double *dt)
{
    const char *pn = after_key(r->line, "NPTS"), *pd = after_key(r->line, "DT");
    char *end;
    int ok;
    errno = 0;
    if (pn && pd) {
        *npts = strtol(pn, &end, 10);
        ok = end != pn && !errno;
        *dt = strtod(pd, &end);
        ok = ok && end != pd && !errno;
    } else {
        const char *p = r->line;
        *npts = strtol(p, &end, 10);
        ok = end != p && !errno;
        p = end;
        while (isspace((unsigned char)*p) || *p == ',') p++;
        *dt = strtod(p, &end);
        ok = ok && end != p && !errno && find_nocase(end, "NPTS") && find_nocase(end, "DT");
    }
    UK_CHECK(ok && *npts >= 2 && isfinite(*dt) && *dt > 0, UK_ERR_INPUT,
             "%s:%d: PEER header: expected NPTS and DT like \"NPTS= 2000, DT= .0200 SEC\" (NPTS >= 2, DT > 0), "
             "got \"%.60s\"", r->path, r->lineno, r->line);
    return UK_OK;
}

static int read_peer(reader *r, uk_motion *m)
{
    long npts = 0;
    for (int k = 0; k < 4; k++) {
        int got = next_line(r);
        if (got < 0) return got;
        UK_CHECK(got, UK_ERR_INPUT, "%s:%d: the PEER header ends early, expected 4 header lines", r->path,
                 r->lineno + 1);
        const char *g = k == 2 ? find_nocase(r->line, "UNITS OF G") : NULL;
        if (k == 2)
            UK_CHECK(g && !isalpha((unsigned char)g[10]), UK_ERR_INPUT,
                     "%s:%d: PEER header: expected the units on line 3 (\"... IN UNITS OF G\"), got \"%.60s\"",
                     r->path, r->lineno, r->line);
        if (k == 3) UK_CALL(peer_counts(r, &npts, &m->dt));
    }
    m->units = UK_MOTION_G;
    size_t cap = 0;
    int got, last_line = r->lineno;
    while ((got = next_line(r)) > 0) {
        char *p = r->line, *tok;
        while ((tok = token(&p)) != NULL) {
            double v;
            UK_CHECK(whole_double(tok, &v), UK_ERR_INPUT, "%s:%d: expected an acceleration in g, got \"%.40s\"",
                     r->path, r->lineno, tok);
            UK_CHECK(m->n < (size_t)npts, UK_ERR_INPUT, "%s:%d: more values than NPTS = %ld (expected %ld)",
                     r->path, r->lineno, npts, npts);
            UK_CALL(push(m, &cap, (double)m->n * m->dt, v));
            last_line = r->lineno;
        }
    }
    if (got < 0) return got;
    UK_CHECK(m->n == (size_t)npts, UK_ERR_INPUT, "%s:%d: %zu values, expected NPTS = %ld", r->path, last_line, m->n,
             npts);
    return UK_OK;
}

/* ------------------------------------------------------------------------ */
/* Two-column tables: t (s), a                                              */

/* An evenly sampled series has a step (to 1e-9 of it): m->dt, else 0. */
static void even_step(uk_motion *m)
{
    m->dt = 0.0;
    if (m->n < 2) return;
    double dt = (m->t[m->n - 1] - m->t[0]) / (double)(m->n - 1);
    for (size_t i = 1; i < m->n; i++)
        if (fabs(m->t[i] - m->t[i - 1] - dt) > 1e-9 * dt) return;
    m->dt = dt;
}

/* One data line "t a" / "t,a"; 1 if it held data, 0 if blank or a comment, -1 if malformed. */
static int table_line(char *line, double *t, double *a)
{
    char *hash = strchr(line, '#');
    if (hash) *hash = '\0';
    for (char *p = line; *p; p++)
        if (*p == ',' || *p == ';') *p = ' ';
    char *p = line, *tt = token(&p);
    if (!tt) return 0;
    char *ta = token(&p);
    if (!ta || token(&p)) return -1;
    return whole_double(tt, t) && whole_double(ta, a) ? 1 : -1;
}

static int read_table(reader *r, uk_motion *m)
{
    size_t cap = 0;
    int got;
    m->units = UK_MOTION_M_S2;
    while ((got = next_line(r)) > 0) {
        double t, a;
        int kind = table_line(r->line, &t, &a);
        UK_CHECK(kind >= 0, UK_ERR_INPUT, "%s:%d: expected two numbers (t in s, a) separated by a comma or spaces",
                 r->path, r->lineno);
        if (!kind) continue;
        UK_CHECK(m->n == 0 || t > m->t[m->n - 1], UK_ERR_INPUT, "%s:%d: times must increase, got t = %g s after %g s",
                 r->path, r->lineno, t, m->t[m->n - 1]);
        UK_CALL(push(m, &cap, t, a));
    }
    if (got < 0) return got;
    even_step(m);
    return UK_OK;
}

/* ------------------------------------------------------------------------ */

int uk_motion_read(const char *path, uk_motion_format format, uk_motion **out)
{
    *out = NULL;
    FILE *f = fopen(path, "r");
    UK_CHECK(f, UK_ERR_IO, "%s: cannot open the record: %s", path, strerror(errno));
    int status = uk_motion_read_stream(f, path, format, out);
    fclose(f);
    return status;
}

int uk_motion_read_stream(FILE *f, const char *path, uk_motion_format format, uk_motion **out)
{
    int status = UK_OK;
    *out = NULL;
    reader r = {path, f, NULL, 0, 0};
    uk_motion *m = calloc(1, sizeof *m);
    UK_CHECK_GOTO(m, UK_ERR_NOMEM, "out of memory");
    switch (format) {
    case UK_MOTION_KNET: status = read_knet(&r, m); break;
    case UK_MOTION_PEER: status = read_peer(&r, m); break;
    case UK_MOTION_TABLE: status = read_table(&r, m); break;
    default: status = UK_ERROR(UK_ERR_INPUT, "%s: unknown record format %d", path, (int)format);
    }
    if (status) goto cleanup;
    UK_CHECK_GOTO(m->n >= 2, UK_ERR_INPUT, "%s:%d: expected at least two samples, got %zu", path, r.lineno, m->n);
    *out = m;
    m = NULL;
cleanup:
    free(r.line);
    uk_motion_destroy(&m);
    return status;
}

int uk_motion_copy(const uk_motion *m, uk_motion **out)
{
    *out = NULL;
    uk_motion *c = calloc(1, sizeof *c);
    UK_CHECK(c, UK_ERR_NOMEM, "out of memory");
    *c = *m;
    c->t = malloc(m->n * sizeof *c->t);
    c->a = malloc(m->n * sizeof *c->a);
    if (!c->t || !c->a) {
        uk_motion_destroy(&c);
        return UK_ERROR(UK_ERR_NOMEM, "out of memory");
    }
    memcpy(c->t, m->t, m->n * sizeof *c->t);
    memcpy(c->a, m->a, m->n * sizeof *c->a);
    *out = c;
    return UK_OK;
}

int uk_motion_from_samples(size_t n, const double *t, const double *a, uk_motion **out)
{
    *out = NULL;
    UK_CHECK(n >= 2 && t && a, UK_ERR_INPUT, "a record needs at least two samples, got %zu", n);
    for (size_t i = 1; i < n; i++)
        UK_CHECK(t[i] > t[i - 1], UK_ERR_INPUT, "record times must increase (sample %zu)", i);
    uk_motion view = {n, (double *)t, (double *)a, 0.0, UK_MOTION_M_S2};
    UK_CALL(uk_motion_copy(&view, out));
    even_step(*out);
    return UK_OK;
}

void uk_motion_destroy(uk_motion **m)
{
    if (!m || !*m) return;
    free((*m)->t);
    free((*m)->a);
    free(*m);
    *m = NULL;
}

void uk_motion_process(uk_motion *m, uk_motion_units units, double scale, double delay, int baseline_mean)
{
    const double f = scale * uk_motion_units_si(units);
    double mean = 0.0;
    for (size_t i = 0; i < m->n; i++) {
        m->a[i] *= f;
        mean += m->a[i];
    }
    mean /= (double)m->n;
    for (size_t i = 0; i < m->n; i++) {
        if (baseline_mean) m->a[i] -= mean;
        m->t[i] += delay;
    }
    m->units = UK_MOTION_M_S2;
}

double uk_motion_at(const uk_motion *m, double t)
{
    if (!(t >= m->t[0] && t <= m->t[m->n - 1])) return 0.0;
    size_t lo = 0, hi = m->n - 1;
    while (hi - lo > 1) {
        size_t mid = (lo + hi) / 2;
        if (m->t[mid] <= t) lo = mid; else hi = mid;
    }
    double w = (t - m->t[lo]) / (m->t[hi] - m->t[lo]);
    return (1.0 - w) * m->a[lo] + w * m->a[hi];
}

double uk_motion_peak(const uk_motion *m)
{
    double p = 0.0;
    for (size_t i = 0; i < m->n; i++) p = fmax(p, fabs(m->a[i]));
    return p;
}

double uk_motion_units_si(uk_motion_units u)
{
    return u == UK_MOTION_G ? UK_STANDARD_GRAVITY : u == UK_MOTION_GAL ? 0.01 : 1.0;
}

const char *uk_motion_units_name(uk_motion_units u)
{
    return u == UK_MOTION_G ? "g" : u == UK_MOTION_GAL ? "gal" : "m/s2";
}

const char *uk_motion_format_name(uk_motion_format f)
{
    return f == UK_MOTION_KNET ? "knet" : f == UK_MOTION_PEER ? "peer" : "table";
}
