/* uk_summary_roof — the summary's roof part: heave, sway, pitch, the pore
 * springs' peaks by part, the pontoon's hoop force (uk_hoop), the seal and
 * wall contacts (docs/post.md, "Roof"). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "uk_csv.h"
#include "uk_error.h"
#include "uk_hoop.h"
#include "uk_plot.h"
#include "uk_results.h"
#include "uk_summary_impl.h"

typedef struct {
    const uk_summary_input *in;
    const char *dir;
    uk_note_fn notify;
    void *ctx;
} roof_ctx;

/* The radial cuts of a ring pontoon (uk_hoop): a cylinder tank whose springs
 * with a pontoon particle (use: on a square lattice the pontoon's staircase
 * ring closes through deck particles at its diagonal corners) cross every
 * cut.  *out stays NULL, with hoop_absent saying why, when there is no ring. */
static int hoop_cuts(const roof_ctx *x, uk_summary_roof *s, size_t n_bonds, const unsigned char *use, uk_hoop **out)
{
    const uk_summary_input *in = x->in;
    double angles[UK_SUMMARY_CUTS];
    *out = NULL;
    for (size_t c = 0; c < UK_SUMMARY_CUTS; c++) angles[c] = uk_summary_cut_deg(c);
    if (in->scene->tank.shape != UK_TANK_CYLINDER) {
        s->hoop_absent = "not a cylinder tank, so no ring pontoon";
        return UK_OK;
    }
    if (!s->have_bonds || s->g_bonds[UK_SUMMARY_PONTOON] + s->g_bonds[UK_SUMMARY_JOINT] == 0) {
        s->hoop_absent = s->have_bonds ? "the roof has no pontoon" : "the results file has no bond_forces";
        return UK_OK;
    }
    uk_hoop *h = NULL;
    UK_CALL(uk_hoop_create(n_bonds, uk_h5io_reader_bonds(in->rd)->pairs, use, in->roof->positions, UK_SUMMARY_CUTS,
                           angles, &h));
    for (int c = 0; c < UK_SUMMARY_CUTS; c++)
        if (uk_hoop_crossings(h, (size_t)c) == 0) {
            uk_hoop_destroy(&h);
            s->hoop_absent = "the pontoon's springs do not close a ring around the tank's axis";
            return UK_OK;
        }
    *out = h;
    return UK_OK;
}

/* OUT/roof_hoop_forces.csv and .png: the hoop force hoop[UK_SUMMARY_CUTS][records] at each cut. */
static int hoop_write(const roof_ctx *x, uk_summary_roof *s, const double *hoop)
{
    const uk_summary_input *in = x->in;
    const size_t T = in->records;
    char labels[UK_SUMMARY_CUTS][32], path[PATH_LEN];
    const char *names[1 + UK_SUMMARY_CUTS], *units[1 + UK_SUMMARY_CUTS];
    const double *cols[1 + UK_SUMMARY_CUTS];
    names[0] = "t";
    units[0] = "s";
    cols[0] = in->t;
    for (int c = 0; c < UK_SUMMARY_CUTS; c++) {
        snprintf(labels[c], sizeof labels[c], "hoop_%gdeg", uk_summary_cut_deg((size_t)c));
        names[1 + c] = labels[c];
        units[1 + c] = "N";
        cols[1 + c] = hoop + c * T;
    }
    snprintf(path, sizeof path, "%s/roof_hoop_forces.csv", x->dir);
    UK_CALL(uk_csv_write(path, 1 + UK_SUMMARY_CUTS, names, units, T, cols));
    uk_note(x->notify, x->ctx, path, "the pontoon's hoop force (N) through %d radial cuts, %zu records", UK_SUMMARY_CUTS, T);
    s->have_hoop = 1;
    if (T < 2) return UK_OK;
    uk_plot_curve curves[UK_SUMMARY_CUTS];
    char legend[UK_SUMMARY_CUTS][32];
    for (int c = 0; c < UK_SUMMARY_CUTS; c++) {
        snprintf(legend[c], sizeof legend[c], "cut at %g deg", uk_summary_cut_deg((size_t)c));
        curves[c] = (uk_plot_curve){legend[c], hoop + c * T, c, 0};
    }
    snprintf(path, sizeof path, "%s/roof_hoop_forces.png", x->dir);
    UK_CALL(uk_plot_lines(path, 1200, 700, "Pontoon hoop force through radial cuts", "time t (s)",
                          "hoop force, tension > 0 (N)", T, in->t, curves, UK_SUMMARY_CUTS));
    uk_note(x->notify, x->ctx, path, "the pontoon's hoop force against t");
    return UK_OK;
}

int uk_summary_roof_compute(const uk_summary_input *in, const char *dir, uk_note_fn notify, void *ctx,
                            uk_summary_roof *s)
{
    const roof_ctx rc = {in, dir, notify, ctx};
    *s = (uk_summary_roof){0};
    const uk_roof *r = in->roof;
    const uk_h5io_reader *rd = in->rd;
    if (!r || r->n == 0 || !uk_summary_has_series(rd, UK_RESULTS_ROOF_POSITIONS)) return UK_OK;
    int status = UK_OK;
    size_t P = r->n, T = in->records;
    const uk_h5io_bonds *bonds = uk_h5io_reader_bonds(rd);
    s->have_bonds = bonds && bonds->n > 0 && uk_summary_has_series(rd, UK_RESULTS_BOND_FORCES);
    s->have_seal = uk_summary_has_series(rd, UK_RESULTS_SEAL_FORCE_MAX);
    s->have_walls =
        uk_summary_has_series(rd, UK_RESULTS_WALL_CONTACTS) && uk_summary_has_series(rd, UK_RESULTS_WALL_FORCE_MAX);
    const size_t B = s->have_bonds ? bonds->n : 0;
    double *pos = malloc(3 * P * sizeof *pos), *bf = malloc((B ? B : 1) * sizeof *bf), *hoop = NULL;
    unsigned char *group = malloc(B ? B : 1), *use = malloc(B ? B : 1);
    uk_hoop *cuts = NULL;
    UK_CHECK_GOTO(pos && bf && group && use, UK_ERR_NOMEM, "out of memory");
    for (size_t b = 0; b < B; b++) {
        int pa = r->part[bonds->pairs[2 * b]] == UK_PART_PONTOON, pb = r->part[bonds->pairs[2 * b + 1]] == UK_PART_PONTOON;
        group[b] = pa && pb ? UK_SUMMARY_PONTOON : pa || pb ? UK_SUMMARY_JOINT : UK_SUMMARY_DECK;
        use[b] = group[b] != UK_SUMMARY_DECK; /* the ring: the pontoon's springs and its joints to the deck */
        s->g_bonds[group[b]]++;
    }
    UK_CALL_GOTO(hoop_cuts(&rc, s, B, use, &cuts));
    if (cuts)
        UK_CHECK_GOTO(hoop = malloc(UK_SUMMARY_CUTS * (T ? T : 1) * sizeof *hoop), UK_ERR_NOMEM, "out of memory");
    /* the tilt: least squares dz = c0 + cx (x - xm) + cy (y - ym) over the particles (initial x, y) */
    double xm = 0, ym = 0, sxx = 0, sxy = 0, syy = 0;
    for (size_t i = 0; i < P; i++) {
        xm += r->positions[3 * i] / P;
        ym += r->positions[3 * i + 1] / P;
    }
    for (size_t i = 0; i < P; i++) {
        double x = r->positions[3 * i] - xm, y = r->positions[3 * i + 1] - ym;
        sxx += x * x;
        sxy += x * y;
        syy += y * y;
    }
    double det = sxx * syy - sxy * sxy;
    double prev_contacts = 0.0;
    for (size_t k = 0; k < T; k++) {
        UK_CALL_GOTO(uk_h5io_reader_read(rd, UK_RESULTS_ROOF_POSITIONS, k, pos, 3 * P));
        double d[3] = {0, 0, 0}, sxz = 0, syz = 0;
        for (size_t i = 0; i < P; i++) {
            double dz = pos[3 * i + 2] - r->positions[3 * i + 2];
            for (int c = 0; c < 3; c++) d[c] += (pos[3 * i + c] - r->positions[3 * i + c]) / P;
            sxz += (r->positions[3 * i] - xm) * dz;
            syz += (r->positions[3 * i + 1] - ym) * dz;
        }
        double cx = det > 0 ? (syy * sxz - sxy * syz) / det : 0.0, cy = det > 0 ? (sxx * syz - sxy * sxz) / det : 0.0;
        peak_max(&s->heave, fabs(d[2]), in->t[k]);
        peak_max(&s->sway, hypot(d[0], d[1]), in->t[k]);
        peak_max(&s->tilt, atan(hypot(cx, cy)), in->t[k]);
        if (s->have_bonds) {
            UK_CALL_GOTO(uk_h5io_reader_read(rd, UK_RESULTS_BOND_FORCES, k, bf, bonds->n));
            for (size_t b = 0; b < bonds->n; b++) {
                const int g = group[b];
                peak_max_at(&s->tension, &s->tension_bond, b, bf[b], in->t[k]);
                peak_min_at(&s->compression, &s->compression_bond, b, bf[b], in->t[k]);
                peak_max_at(&s->g_tension[g], &s->g_tension_bond[g], b, bf[b], in->t[k]);
                peak_min_at(&s->g_compression[g], &s->g_compression_bond[g], b, bf[b], in->t[k]);
            }
            if (cuts) {
                double h[UK_SUMMARY_CUTS];
                uk_hoop_eval(cuts, pos, bf, h);
                for (size_t c = 0; c < UK_SUMMARY_CUTS; c++) {
                    hoop[c * T + k] = h[c];
                    peak_max_at(&s->hoop_max, &s->hoop_max_cut, c, h[c], in->t[k]);
                    peak_min_at(&s->hoop_min, &s->hoop_min_cut, c, h[c], in->t[k]);
                }
            }
        }
        if (s->have_seal) {
            double v;
            UK_CALL_GOTO(uk_h5io_reader_read(rd, UK_RESULTS_SEAL_FORCE_MAX, k, &v, 1));
            peak_max(&s->seal, v, in->t[k]);
        }
        if (s->have_walls) {
            double n_contacts, v;
            UK_CALL_GOTO(uk_h5io_reader_read(rd, UK_RESULTS_WALL_CONTACTS, k, &n_contacts, 1));
            UK_CALL_GOTO(uk_h5io_reader_read(rd, UK_RESULTS_WALL_FORCE_MAX, k, &v, 1));
            if (k > 0 && n_contacts > prev_contacts) s->contact_rises += (size_t)(n_contacts - prev_contacts);
            prev_contacts = n_contacts;
            peak_max(&s->wall_force, v, in->t[k]);
        }
    }
    if (T > 0 && uk_summary_has_series(rd, UK_RESULTS_ROOF_MONITOR)) {
        /* what the linear roof's monitor found over the whole run: its last record */
        UK_CALL_GOTO(uk_h5io_reader_read(rd, UK_RESULTS_ROOF_MONITOR, T - 1, s->monitor, UK_MONITOR_COUNT));
        s->have_monitor = s->monitor[UK_MONITOR_HELD] >= 0.0;
    }
    s->have_roof = 1;
    if (cuts) UK_CALL_GOTO(hoop_write(&rc, s, hoop));
cleanup:
    uk_hoop_destroy(&cuts);
    free(pos);
    free(bf);
    free(group);
    free(use);
    free(hoop);
    return status;
}
