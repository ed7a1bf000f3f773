/* uk_summary_impl — shared by the summary's parts (uk_summary.c: the liquid,
 * the input and the files; uk_summary_roof.c: the roof's peaks and the
 * pontoon's hoop force).  Not a public header. */
#ifndef UK_SUMMARY_IMPL_H
#define UK_SUMMARY_IMPL_H

#include <stddef.h>

#include "uk_h5io.h"
#include "uk_note.h"
#include "uk_results.h"
#include "uk_summary.h"

#define PATH_LEN 4096

/* A series' extreme and its time (set = 0: no value yet). */
typedef struct {
    double value, time;
    int set;
} uk_peak;

static inline void peak_max(uk_peak *p, double v, double t)
{
    if (!p->set || v > p->value) *p = (uk_peak){v, t, 1};
}

static inline void peak_min(uk_peak *p, double v, double t)
{
    if (!p->set || v < p->value) *p = (uk_peak){v, t, 1};
}

/* The same, keeping where (the node, spring or cut i) the peak is. */
static inline void peak_max_at(uk_peak *p, size_t *at, size_t i, double v, double t)
{
    if (!p->set || v > p->value) *at = i;
    peak_max(p, v, t);
}

static inline void peak_min_at(uk_peak *p, size_t *at, size_t i, double v, double t)
{
    if (!p->set || v < p->value) *at = i;
    peak_min(p, v, t);
}

/* 1 when the results file has the series. */
int uk_summary_has_series(const uk_h5io_reader *rd, const char *name);

/* The roof's spring groups by the parts of their two particles (docs/post.md, "Roof"). */
enum { UK_SUMMARY_DECK = 0, UK_SUMMARY_PONTOON = 1, UK_SUMMARY_JOINT = 2, UK_SUMMARY_GROUPS = 3 };
enum { UK_SUMMARY_CUTS = 8 }; /* the hoop force's radial cuts, every 45 deg from the x axis */

static inline double uk_summary_cut_deg(size_t c) { return 360.0 * (double)c / UK_SUMMARY_CUTS; }

typedef struct {
    int have_roof, have_bonds, have_seal, have_walls;
    uk_peak heave, sway, tilt, tension, compression, seal, wall_force;
    size_t tension_bond, compression_bond, contact_rises;
    uk_peak g_tension[UK_SUMMARY_GROUPS], g_compression[UK_SUMMARY_GROUPS]; /* by spring group */
    size_t g_tension_bond[UK_SUMMARY_GROUPS], g_compression_bond[UK_SUMMARY_GROUPS], g_bonds[UK_SUMMARY_GROUPS];
    /* the pontoon's hoop force: have_hoop, or hoop_absent says why not */
    int have_hoop;
    const char *hoop_absent;
    uk_peak hoop_max, hoop_min;
    size_t hoop_max_cut, hoop_min_cut; /* cut c is at uk_summary_cut_deg(c) */
    /* the linear roof's validity monitor at the last record (roof_monitor; have_monitor = 0: none) */
    int have_monitor;
    double monitor[UK_MONITOR_COUNT];
} uk_summary_roof;

/* The roof's peaks into *out (zeroed first; have_roof = 0 without a roof or
 * roof_positions); for a ring pontoon also DIR/roof_hoop_forces.csv and .png,
 * each told to notify. */
int uk_summary_roof_compute(const uk_summary_input *in, const char *dir, uk_note_fn notify, void *ctx,
                            uk_summary_roof *out);

#endif
