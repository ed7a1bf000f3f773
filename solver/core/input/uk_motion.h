/* uk_motion — one recorded ground acceleration component read from a file:
 * K-NET / KiK-net ASCII, PEER NGA .AT2 or a two-column table (t, a).
 *
 * The samples are a[i] at t[i] (s, increasing); between samples a(t) is
 * linear, before the first and after the last it is 0.  uk_motion_read gives
 * the file's values in the file's units (K-NET: gal, PEER: g, table: as
 * written); uk_motion_process turns them into m/s^2 with a scale, a delay and
 * an optional baseline (mean) removal.  The formats and every check are in
 * docs/formats.md ("Earthquake records").  Errors name the file and line:
 *   rec.knet:14: expected an integer count, got "12.5"
 */
#ifndef UK_MOTION_H
#define UK_MOTION_H

#include <stddef.h>
#include <stdio.h>

#define UK_STANDARD_GRAVITY 9.80665 /* m/s^2, what the unit g means (whatever the scene's gravity) */

typedef enum { UK_MOTION_KNET = 0, UK_MOTION_PEER = 1, UK_MOTION_TABLE = 2 } uk_motion_format;
typedef enum { UK_MOTION_M_S2 = 0, UK_MOTION_G = 1, UK_MOTION_GAL = 2 } uk_motion_units;

typedef struct {
    size_t n;
    double *t;  /* [n] s, increasing (a record's first sample at 0 before the delay) */
    double *a;  /* [n] the file's units before processing, m/s^2 after */
    double dt;  /* s, the sampling interval (0 for a table with uneven times) */
    uk_motion_units units; /* the unit of a before processing (K-NET gal, PEER g) */
} uk_motion;

/* Read `path` in `format` into *out (uk_motion_destroy). */
int uk_motion_read(const char *path, uk_motion_format format, uk_motion **out);
/* The same from an open stream f (left open), `path` naming it in messages. */
int uk_motion_read_stream(FILE *f, const char *path, uk_motion_format format, uk_motion **out);
int uk_motion_copy(const uk_motion *m, uk_motion **out);
/* A motion of n >= 2 samples already in m/s^2 (copied; times must increase). */
int uk_motion_from_samples(size_t n, const double *t, const double *a, uk_motion **out);
void uk_motion_destroy(uk_motion **m);

/* a <- scale * (a in `units`, as m/s^2), less its mean when baseline_mean;
 * t <- t + delay. */
void uk_motion_process(uk_motion *m, uk_motion_units units, double scale, double delay, int baseline_mean);

/* a(t) by linear interpolation, 0 outside [t[0], t[n-1]]. */
double uk_motion_at(const uk_motion *m, double t);

/* Largest |a[i]|. */
double uk_motion_peak(const uk_motion *m);

/* m/s^2 per unit; names "m/s2", "g", "gal"; formats "knet", "peer", "table". */
double uk_motion_units_si(uk_motion_units u);
const char *uk_motion_units_name(uk_motion_units u);
const char *uk_motion_format_name(uk_motion_format f);

#endif
