/* Nonlinear (MEL) accuracy study on the seed validation tank (R 0.5 m, depth
 * 0.6 m, a_x = 0.00515 g sin(2 pi 0.875 t)), 0-10 s: linear and nonlinear
 * mode on the same mesh, wall elevations at theta = 0 (right) and pi (left),
 * antisymmetric A = (right - left)/2 and symmetric S = (right + left)/2 parts.
 * Writes markdown tables to argv[1].  Measures, never asserts.
 *   uk-bench-mel OUT.md [quick]
 * quick: the 0-3 s form (five runs incl. size 0.12 and dt 0.01).  Without it:
 * the 0-10 s form, sized for a shared 2-core machine (~10-20 min): sizes
 * 0.2/0.15/0.12 at dt 0.02, size 0.15 at dt 0.04 (time-step variation), and
 * size 0.2 at half the amplitude (order scaling: S ~ A^2, A_nl - A_lin ~ A^3).
 * UK_MEL_RESONANCE=1 adds the long resonance run.  UK_MEL_SERIES=PREFIX also
 * writes each run's series to PREFIX<i>.csv (t, A_lin, A_nl, S_nl).
 *   uk-bench-mel --fit RUN.csv...
 * fits A(t) = a1 sin Wt + a2 cos Wt + b1 sin wt + b2 cos wt (W forcing, w
 * scanned) to A_lin and A_nl of each series and prints the free-mode
 * frequencies, their difference (the amplitude-dependent shift) and b, and
 * the second-order coefficients mean S/(k1 A^2), S osc/(k1 A^2) averaged over
 * the forcing periods from 2 T on (mean +- spread over the periods).
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "uk_error.h"
#include "uk_excite.h"
#include "uk_mel.h"
#include "uk_mesher.h"
#include "uk_scene.h"
#include "uk_setup.h"
#include "uk_surface.h"

#define CK(x)                                                            \
    do {                                                                 \
        if ((x) != UK_OK) {                                              \
            fprintf(stderr, "uk-bench-mel: %s\n", uk_error_message());  \
            exit(1);                                                     \
        }                                                                \
    } while (0)

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

static const double R = 0.5, H = 0.6, G = 9.81;

typedef struct {
    double size, dt, tend, amp_g, freq;
    int smooth_interval;
    double smooth_strength;
    /* results */
    size_t n, ns, nodes;
    double *t, *Al, *An, *Sn; /* linear antisymmetric, nonlinear antisymmetric, nonlinear symmetric */
    double wall_s, dv_max, dv_raw_max, min_angle, min_nz, max_eta;
    size_t smoothings;
    double t_stop;
    int failed;
    char fail_msg[256];
} run_case;

static void run(run_case *c, int with_linear, double stop_height)
{
    char text[1024];
    snprintf(text, sizeof text,
             "tank: {shape: cylinder, radius: %g, liquid_depth: %g, height: 1.0}\n"
             "mesh: {size: %g}\n"
             "excitation: {type: sine, axis: x, amplitude: %.9g, frequency: %.9g}\n"
             "time: {end: %g, step: %g}\n",
             R, H, c->size, c->amp_g * G, c->freq, c->tend, c->dt);
    uk_scene *s;
    CK(uk_scene_load_text(text, "bench.yaml", ".", &s));
    uk_mesh *me;
    uk_mesher_report rep;
    CK(uk_mesher_build(s, NULL, 1.0, &me, &rep));
    uk_surface *lin = NULL;
    if (with_linear) CK(uk_setup_surface(s, me, &lin));
    uk_mel_options o;
    uk_mel_options_default(&o);
    o.smoothing_interval = c->smooth_interval;
    o.smoothing_strength = c->smooth_strength;
    uk_mel *mel;
    CK(uk_setup_mel(s, me, &o, &mel));
    uk_excite *ex;
    CK(uk_excite_create(s, &ex));
    size_t ir = 0, il = 0;
    if (lin) {
        const double *xs = uk_surface_positions(lin);
        for (size_t i = 0; i < uk_surface_count(lin); i++) {
            if (hypot(xs[3 * i] - R, xs[3 * i + 1]) < hypot(xs[3 * ir] - R, xs[3 * ir + 1])) ir = i;
            if (hypot(xs[3 * i] + R, xs[3 * i + 1]) < hypot(xs[3 * il] + R, xs[3 * il + 1])) il = i;
        }
    }
    c->n = (size_t)(c->tend / c->dt + 0.5) + 1;
    c->t = calloc(c->n, sizeof *c->t);
    c->Al = calloc(c->n, sizeof *c->Al);
    c->An = calloc(c->n, sizeof *c->An);
    c->Sn = calloc(c->n, sizeof *c->Sn);
    c->ns = uk_mel_count(mel);
    c->nodes = me->n_nodes;
    c->min_angle = 180;
    c->min_nz = 1;
    double t0 = now_s();
    size_t k = 0;
    for (; k < c->n; k++) {
        double t = k * c->dt;
        c->t[k] = t;
        if (lin) {
            const double *el = uk_surface_elevation(lin);
            c->Al[k] = 0.5 * (el[ir] - el[il]);
        }
        double er = uk_mel_wall_elevation(mel, 0.0), el = uk_mel_wall_elevation(mel, M_PI);
        c->An[k] = 0.5 * (er - el);
        c->Sn[k] = 0.5 * (er + el);
        uk_mel_diagnostics d;
        uk_mel_diagnostics_get(mel, &d);
        c->dv_max = fmax(c->dv_max, fabs(d.volume - d.volume0) / d.volume0);
        c->dv_raw_max = fmax(c->dv_raw_max, fabs(d.volume_correction) / d.volume0);
        c->min_angle = fmin(c->min_angle, d.min_angle_deg);
        c->min_nz = fmin(c->min_nz, d.min_normal_z);
        c->max_eta = fmax(fabs(er), fmax(fabs(el), c->max_eta));
        c->smoothings = d.smoothings;
        if (stop_height > 0 && c->max_eta >= stop_height) {
            k++;
            break;
        }
        if (k + 1 == c->n) {
            k++;
            break;
        }
        if (lin) CK(uk_surface_step(lin, t, c->dt, ex));
        if (uk_mel_step(mel, t, c->dt, ex) != UK_OK) {
            c->failed = 1;
            snprintf(c->fail_msg, sizeof c->fail_msg, "%s", uk_error_message());
            k++;
            break;
        }
    }
    c->n = k;
    c->t_stop = c->t[k - 1];
    c->wall_s = now_s() - t0;
    fprintf(stderr, "  size %g dt %g: %zu steps, %.1f s wall%s\n", c->size, c->dt, k - 1, c->wall_s,
            c->failed ? " (failed)" : "");
    uk_excite_destroy(&ex);
    uk_mel_destroy(&mel);
    uk_surface_destroy(&lin);
    uk_mesh_destroy(&me);
    uk_scene_destroy(&s);
}

static double maxabs(const double *y, size_t n, double t_end, const double *t)
{
    double m = 0;
    for (size_t k = 0; k < n && t[k] <= t_end + 1e-9; k++) m = fmax(m, fabs(y[k]));
    return m;
}

/* value of series c at time t (linear interpolation) */
static double at(const run_case *c, const double *y, double t)
{
    double f = t / c->dt;
    size_t k = (size_t)f;
    if (k + 1 >= c->n) return y[c->n - 1];
    double w = f - k;
    return (1 - w) * y[k] + w * y[k + 1];
}

/* index of sample of c at time t, or -1 when t is not one of its sample times */
static long sample_at(const run_case *c, double t)
{
    double f = t / c->dt;
    long k = lround(f);
    if (fabs(f - k) > 1e-6 || k < 0 || (size_t)k >= c->n) return -1;
    return k;
}

static void write_series(const run_case *c, int i)
{
    const char *pre = getenv("UK_MEL_SERIES");
    if (!pre || !*pre) return;
    char name[512];
    snprintf(name, sizeof name, "%s%d.csv", pre, i);
    FILE *f = fopen(name, "w");
    if (!f) return;
    fprintf(f, "t,A_lin,A_nl,S_nl\n");
    for (size_t k = 0; k < c->n; k++) fprintf(f, "%.4f,%.9e,%.9e,%.9e\n", c->t[k], c->Al[k], c->An[k], c->Sn[k]);
    fclose(f);
}

static int full_study(const char *path);
static int fit_series(int n, char **files);

int main(int argc, char **argv)
{
    if (argc < 2) {
        fprintf(stderr, "usage: uk-bench-mel OUT.md [quick]\n");
        return 2;
    }
    if (strcmp(argv[1], "--fit") == 0) return fit_series(argc - 2, argv + 2);
    int quick = argc > 2 && strcmp(argv[2], "quick") == 0;
    FILE *out = fopen(argv[1], "w");
    if (!out) {
        perror(argv[1]);
        return 1;
    }
    if (!quick) {
        fclose(out);
        return full_study(argv[1]);
    }
    const double tend = quick ? 3.0 : 10.0;
    const double k1 = 1.841184 / R, w1 = sqrt(G * k1 * tanh(k1 * H)), Om = 2 * M_PI * 0.875;
    /* seed case: three meshes at dt 0.02, the middle one also at dt 0.01; smoothing off on the middle */
    run_case cs[] = {
        {.size = 0.2, .dt = 0.02},  {.size = 0.15, .dt = 0.02}, {.size = 0.12, .dt = 0.02},
        {.size = 0.15, .dt = 0.01}, {.size = 0.15, .dt = 0.02, .smooth_interval = 0},
    };
    const int nc = (int)(sizeof cs / sizeof *cs);
    for (int i = 0; i < nc; i++) {
        cs[i].tend = tend;
        cs[i].amp_g = 0.00515;
        cs[i].freq = 0.875;
        if (i < 4) {
            cs[i].smooth_interval = 10;
            cs[i].smooth_strength = 0.1;
        }
        run(&cs[i], 1, 0.0);
    }
    fprintf(out, "<!-- generated by bench/nonlinear/accuracy.sh (uk-bench-mel) -->\n\n");
    fprintf(out, "Seed validation tank, 0-%g s, omega_1 = %.4f rad/s, Omega = %.4f rad/s.  A = (right - left)/2, "
                 "S = (right + left)/2 at the wall; A_lin from linear mode on the same mesh.\n\n", tend, w1, Om);
    fprintf(out, "| mesh size m | surface nodes | dt s | smoothing | max\\|A_nl-A_lin\\| 0-3 s / peak | "
                 "max\\|A_nl-A_lin\\| 0-%g s / peak | peak\\|A\\| m | max\\|S\\| m | mean S last 5 s m | "
                 "volume drift (corrected) | uncorrected | min angle deg | wall s |\n", tend);
    fprintf(out, "|---:|---:|---:|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n");
    for (int i = 0; i < nc; i++) {
        run_case *c = &cs[i];
        double p3 = maxabs(c->Al, c->n, 3.0, c->t), p10 = maxabs(c->Al, c->n, tend, c->t);
        double d3 = 0, d10 = 0, smean = 0;
        size_t nm = 0;
        for (size_t k = 0; k < c->n; k++) {
            double d = fabs(c->An[k] - c->Al[k]);
            if (c->t[k] <= 3.0 + 1e-9) d3 = fmax(d3, d);
            d10 = fmax(d10, d);
            if (c->t[k] >= tend - 5.0) {
                smean += c->Sn[k];
                nm++;
            }
        }
        fprintf(out, "| %g | %zu | %g | %s | %.2f %% | %.2f %% | %.4f | %.2e | %+.2e | %.1e | %.1e | %.1f | %.0f |\n",
                c->size, c->ns, c->dt, c->smooth_interval ? "every 10, 0.1" : "off", 100 * d3 / p3, 100 * d10 / p10,
                p10, maxabs(c->Sn, c->n, tend, c->t), nm ? smean / nm : 0.0, c->dv_max, c->dv_raw_max, c->min_angle,
                c->wall_s);
    }
    /* convergence of the nonlinear signals against the finest mesh (case 2) and the small step (case 3) */
    fprintf(out, "\nConvergence: max over 0-%g s of the difference of S and of the nonlinear correction "
                 "D = A_nl - A_lin between runs, relative to the max of the reference.\n\n", tend);
    fprintf(out, "| run | reference | max\\|dS\\| / max\\|S_ref\\| | max\\|dD\\| / max\\|D_ref\\| |\n|---|---|---:|---:|\n");
    int pairs[][2] = {{0, 2}, {1, 2}, {1, 3}, {4, 1}};
    for (size_t p = 0; p < sizeof pairs / sizeof *pairs; p++) {
        run_case *a = &cs[pairs[p][0]], *b = &cs[pairs[p][1]];
        double ds = 0, sref = 0, dd = 0, dref = 0;
        for (size_t k = 0; k < b->n; k++) {
            double t = b->t[k];
            if (t > a->t[a->n - 1]) break;
            double sa = at(a, a->Sn, t), da = at(a, a->An, t) - at(a, a->Al, t);
            double db = b->An[k] - b->Al[k];
            ds = fmax(ds, fabs(sa - b->Sn[k]));
            sref = fmax(sref, fabs(b->Sn[k]));
            dd = fmax(dd, fabs(da - db));
            dref = fmax(dref, fabs(db));
        }
        fprintf(out, "| size %g, dt %g%s | size %g, dt %g | %.1f %% | %.1f %% |\n", a->size, a->dt,
                a->smooth_interval ? "" : ", no smoothing", b->size, b->dt, 100 * ds / sref, 100 * dd / dref);
    }
    /* windows of one forcing period on the finest mesh: second-order scaling S ~ k A^2 */
    {
        run_case *c = &cs[2];
        const double Tw = 2 * M_PI / Om;
        fprintf(out, "\nFinest mesh (size %g), per forcing period: peak of A, mean of S (set-down/up), "
                     "half-range of S - mean (the 2-Omega band), and both over k_1 A^2.\n\n", c->size);
        fprintf(out, "| window s | peak\\|A\\| m | mean S m | S osc m | mean S / (k1 A^2) | S osc / (k1 A^2) | "
                     "max\\|A_nl-A_lin\\| / peak |\n|---|---:|---:|---:|---:|---:|---:|\n");
        for (int w = 0; (w + 1) * Tw <= c->t[c->n - 1] + 1e-9; w++) {
            double pa = 0, sm = 0, smin = INFINITY, smax = -INFINITY, dmax = 0;
            size_t cnt = 0;
            for (size_t k = 0; k < c->n; k++) {
                if (c->t[k] < w * Tw || c->t[k] >= (w + 1) * Tw) continue;
                pa = fmax(pa, fabs(c->An[k]));
                sm += c->Sn[k];
                cnt++;
                dmax = fmax(dmax, fabs(c->An[k] - c->Al[k]));
            }
            sm /= (double)cnt;
            for (size_t k = 0; k < c->n; k++) {
                if (c->t[k] < w * Tw || c->t[k] >= (w + 1) * Tw) continue;
                smin = fmin(smin, c->Sn[k] - sm);
                smax = fmax(smax, c->Sn[k] - sm);
            }
            double so = 0.5 * (smax - smin), ka2 = k1 * pa * pa;
            fprintf(out, "| %.2f-%.2f | %.4f | %+.2e | %.2e | %+.3f | %.3f | %.2f %% |\n", w * Tw, (w + 1) * Tw, pa,
                    sm, so, sm / ka2, so / ka2, 100 * dmax / pa);
        }
    }
    /* resonance at the seed amplitude until the wall wave height reaches 10 % of the depth */
    if (!quick) {
        run_case r = {.size = 0.15, .dt = 0.02, .tend = 20.0, .amp_g = 0.00515, .freq = w1 / (2 * M_PI),
                      .smooth_interval = 10, .smooth_strength = 0.1};
        run(&r, 1, 0.1 * H);
        fprintf(out, "\nResonance, Omega = omega_1, undamped, 0.00515 g, size 0.15, dt 0.02: wall wave height "
                     "%.4f m (%.1f %% of depth) at t = %.2f s (%.1f periods)%s; min surface angle %.1f deg, "
                     "min normal z %.4f, volume drift %.1e (uncorrected %.1e); linear mode at that time %.4f m.\n",
                r.max_eta, 100 * r.max_eta / H, r.t_stop, r.t_stop * w1 / (2 * M_PI), r.failed ? " (FAILED)" : "",
                r.min_angle, r.min_nz, r.dv_max, r.dv_raw_max, fabs(r.Al[r.n - 1]));
        fprintf(out, "Peak |A| over the last period: nonlinear %.4f m, linear %.4f m.\n",
                maxabs(r.An + (r.n > 53 ? r.n - 53 : 0), r.n > 53 ? 53 : r.n, 1e9, r.t + (r.n > 53 ? r.n - 53 : 0)),
                maxabs(r.Al + (r.n > 53 ? r.n - 53 : 0), r.n > 53 ? 53 : r.n, 1e9, r.t + (r.n > 53 ? r.n - 53 : 0)));
    }
    fclose(out);
    return 0;
}

/* ---- 0-10 s form ------------------------------------------------------- */

static double peak(const run_case *c, const double *y) { return maxabs(y, c->n, 1e9, c->t); }

/* max over common sample times of |(fa a_y - fb b_y)| with y = S (which 0) or D (which 1) */
static double diffmax(const run_case *a, double fa, const run_case *b, double fb, int which)
{
    double m = 0;
    for (size_t k = 0; k < b->n; k++) {
        long j = sample_at(a, b->t[k]);
        if (j < 0) continue;
        double ya = which ? a->An[j] - a->Al[j] : a->Sn[j];
        double yb = which ? b->An[k] - b->Al[k] : b->Sn[k];
        m = fmax(m, fabs(fa * ya - fb * yb));
    }
    return m;
}

static double dpeak(const run_case *c)
{
    double m = 0;
    for (size_t k = 0; k < c->n; k++) m = fmax(m, fabs(c->An[k] - c->Al[k]));
    return m;
}

static void write_full(const char *path, run_case *cs, const int *done, double k1, double w1, double Om)
{
    FILE *out = fopen(path, "w");
    if (!out) return;
    const double tend = 10.0;
    fprintf(out, "<!-- generated by bench/nonlinear/accuracy.sh (uk-bench-mel, 0-10 s form) -->\n\n");
    fprintf(out, "Seed validation tank, 0-%g s, omega_1 = %.4f rad/s, Omega = %.4f rad/s, smoothing one pass per "
                 "0.2 s (every 10 steps at dt 0.02, 5 at dt 0.04; strength 0.1), volume correction on. A = (right - left)/2, S = (right + left)/2 at the wall; A_lin from "
                 "linear mode on the same mesh; D = A_nl - A_lin. \"peak\" = max|A_lin| over 0-%g s of that run.\n\n",
            tend, w1, Om, tend);
    fprintf(out, "| run | mesh size m | surface nodes | dt s | amplitude | peak m | max\\|S\\| m | max\\|S\\| / peak | "
                 "mean S last 5 s m | max\\|D\\| 0-3 s / peak | max\\|D\\| 0-10 s / peak | volume drift (corrected) | "
                 "uncorrected | min angle deg | wall s |\n");
    fprintf(out, "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n");
    for (int i = 0; i < 5; i++) {
        if (!done[i]) continue;
        run_case *c = &cs[i];
        double pk = peak(c, c->Al), d3 = 0, d10 = 0, sm = 0;
        size_t nm = 0;
        for (size_t k = 0; k < c->n; k++) {
            double d = fabs(c->An[k] - c->Al[k]);
            if (c->t[k] <= 3.0 + 1e-9) d3 = fmax(d3, d);
            d10 = fmax(d10, d);
            if (c->t[k] >= tend - 5.0) {
                sm += c->Sn[k];
                nm++;
            }
        }
        double smax = peak(c, c->Sn);
        fprintf(out, "| %d | %g | %zu | %g | %g x seed | %.4f | %.2e | %.2f %% | %+.2e | %.2f %% | %.2f %% | %.1e | "
                     "%.1e | %.1f | %.0f%s |\n",
                i, c->size, c->ns, c->dt, c->amp_g / 0.00515, pk, smax, 100 * smax / pk, nm ? sm / nm : 0.0,
                100 * d3 / pk, 100 * d10 / pk, c->dv_max, c->dv_raw_max, c->min_angle, c->wall_s,
                c->failed ? " FAILED" : "");
    }
    /* convergence */
    fprintf(out, "\nConvergence (0-10 s, compared at common sample times): pointwise max|dS| / max|S_ref| and "
                 "max|dD| / max|D_ref|, and the change of the peaks, |max|S| - max|S_ref|| / max|S_ref| (same for D). "
                 "For scale, the linear part itself: max|dA_lin| / max|A_lin,ref|.\n\n");
    fprintf(out, "| run | reference | max\\|dS\\| / max\\|S_ref\\| | peak S change | max\\|dD\\| / max\\|D_ref\\| | "
                 "peak D change | max\\|dA_lin\\| / peak_ref |\n|---|---|---:|---:|---:|---:|---:|\n");
    int pairs[][2] = {{0, 2}, {1, 2}, {0, 1}, {3, 1}};
    for (size_t p = 0; p < sizeof pairs / sizeof *pairs; p++) {
        run_case *a = &cs[pairs[p][0]], *b = &cs[pairs[p][1]];
        if (!done[pairs[p][0]] || !done[pairs[p][1]]) continue;
        double sref = peak(b, b->Sn), dref = dpeak(b), aref = peak(b, b->Al), dal = 0;
        for (size_t k = 0; k < b->n; k++) {
            long j = sample_at(a, b->t[k]);
            if (j >= 0) dal = fmax(dal, fabs(a->Al[j] - b->Al[k]));
        }
        fprintf(out, "| %d: size %g, dt %g | %d: size %g, dt %g | %.1f %% | %.1f %% | %.1f %% | %.1f %% | %.2f %% |\n",
                pairs[p][0], a->size, a->dt, pairs[p][1], b->size, b->dt, 100 * diffmax(a, 1, b, 1, 0) / sref,
                100 * fabs(peak(a, a->Sn) - sref) / sref, 100 * diffmax(a, 1, b, 1, 1) / dref,
                100 * fabs(dpeak(a) - dref) / dref, 100 * dal / aref);
    }
    /* amplitude scaling on size 0.2: run 0 (A) against run 4 (A/2) */
    if (done[0] && done[4]) {
        run_case *a = &cs[0], *h = &cs[4];
        double pa = peak(a, a->Al), sa = peak(a, a->Sn), da = dpeak(a);
        double lin = 0, cub = 0;
        for (size_t k = 0; k < a->n && k < h->n; k++) {
            double Da = a->An[k] - a->Al[k], Dh = h->An[k] - h->Al[k];
            lin = fmax(lin, fabs((8 * Dh - Da) / 3));
            cub = fmax(cub, fabs(4 * (Da - 2 * Dh) / 3));
        }
        fprintf(out, "\nOrder scaling, size 0.2, dt 0.02: run 0 (seed amplitude) against run 4 (half of it). Ratios "
                     "half/full: peak A_lin %.3f (1st order: 0.5), max|S| %.3f (2nd order: 0.25), max|D| %.3f "
                     "(3rd order: 0.125). Pointwise: max|S_full - 4 S_half| / max|S_full| = %.1f %%; max|D_full - 8 "
                     "D_half| / max|D_full| = %.1f %%. Splitting D = c1 A + c3 A^3 with the two runs: max|c1 A| "
                     "(part linear in the amplitude: discretisation difference between the two modes) = %.2f %% "
                     "of the peak, max|c3 A^3| (cubic part) = %.2f %% of the peak.\n",
                peak(h, h->Al) / pa, peak(h, h->Sn) / sa, dpeak(h) / da, 100 * diffmax(a, 1, h, 4, 0) / sa,
                100 * diffmax(a, 1, h, 8, 1) / da, 100 * lin / pa, 100 * cub / pa);
    }
    /* per forcing period */
    const double Tw = 2 * M_PI / Om;
    int mesh[3] = {0, 1, 2};
    fprintf(out, "\nPer forcing period (T = %.3f s), sizes 0.2 / 0.15 / 0.12 at dt 0.02 (runs 0 / 1 / 2): mean S "
                 "(set-up), half-range of S - mean (the 2-Omega band), max|D|; then on the finest run: mean S / "
                 "(k1 A^2), S osc / (k1 A^2) and max|D| / (k1^2 A^3), A = peak |A_nl| of the window, k1 = %.4f 1/m."
                 "\n\n", Tw, k1);
    fprintf(out, "| window s | peak\\|A\\| m | mean S m | S osc m | max\\|D\\| m | mean S/(k1A^2) | S osc/(k1A^2) | "
                 "max\\|D\\|/(k1^2A^3) |\n|---|---:|---|---|---|---:|---:|---:|\n");
    for (int w = 0; (w + 1) * Tw <= tend + 1e-9; w++) {
        char ms[3][32] = {"-", "-", "-"}, so[3][32] = {"-", "-", "-"}, dm[3][32] = {"-", "-", "-"};
        double pa = 0, r1 = NAN, r2 = NAN, r3 = NAN;
        int fin = -1;
        for (int q = 0; q < 3; q++) {
            run_case *c = &cs[mesh[q]];
            if (!done[mesh[q]]) continue;
            double sm = 0, smin = INFINITY, smax = -INFINITY, dmax = 0, p = 0;
            size_t cnt = 0;
            for (size_t k = 0; k < c->n; k++) {
                if (c->t[k] < w * Tw || c->t[k] >= (w + 1) * Tw) continue;
                sm += c->Sn[k];
                cnt++;
                p = fmax(p, fabs(c->An[k]));
                dmax = fmax(dmax, fabs(c->An[k] - c->Al[k]));
            }
            if (!cnt) continue;
            sm /= (double)cnt;
            for (size_t k = 0; k < c->n; k++) {
                if (c->t[k] < w * Tw || c->t[k] >= (w + 1) * Tw) continue;
                smin = fmin(smin, c->Sn[k] - sm);
                smax = fmax(smax, c->Sn[k] - sm);
            }
            snprintf(ms[q], sizeof ms[q], "%+.2e", sm);
            snprintf(so[q], sizeof so[q], "%.2e", 0.5 * (smax - smin));
            snprintf(dm[q], sizeof dm[q], "%.2e", dmax);
            pa = p;
            fin = q;
            r1 = sm / (k1 * p * p);
            r2 = 0.5 * (smax - smin) / (k1 * p * p);
            r3 = dmax / (k1 * k1 * p * p * p);
        }
        if (fin < 0) break;
        fprintf(out, "| %.2f-%.2f | %.4f | %s / %s / %s | %s / %s / %s | %s / %s / %s | %+.3f | %.3f | %.2f |\n",
                w * Tw, (w + 1) * Tw, pa, ms[0], ms[1], ms[2], so[0], so[1], so[2], dm[0], dm[1], dm[2], r1, r2, r3);
    }
    fclose(out);
}

static int full_study(const char *path)
{
    const double k1 = 1.841184 / R, w1 = sqrt(G * k1 * tanh(k1 * H)), Om = 2 * M_PI * 0.875;
    run_case cs[5] = {
        {.size = 0.2, .dt = 0.02, .amp_g = 0.00515},       {.size = 0.15, .dt = 0.02, .amp_g = 0.00515},
        {.size = 0.12, .dt = 0.02, .amp_g = 0.00515},      {.size = 0.15, .dt = 0.04, .amp_g = 0.00515},
        {.size = 0.2, .dt = 0.02, .amp_g = 0.5 * 0.00515},
    };
    int done[5] = {0};
    const int order[5] = {0, 4, 1, 3, 2}; /* cheapest first; the report is rewritten after each run */
    for (int q = 0; q < 5; q++) {
        run_case *c = &cs[order[q]];
        c->tend = 10.0;
        c->freq = 0.875;
        c->smooth_interval = (int)lround(0.2 / c->dt); /* one pass per 0.2 s whatever the step */
        c->smooth_strength = 0.1;
        run(c, 1, 0.0);
        write_series(c, order[q]);
        done[order[q]] = 1;
        write_full(path, cs, done, k1, w1, Om);
    }
    const char *res = getenv("UK_MEL_RESONANCE");
    if (res && *res == '1') {
        run_case r = {.size = 0.15, .dt = 0.02, .tend = 20.0, .amp_g = 0.00515, .freq = w1 / (2 * M_PI),
                      .smooth_interval = 10, .smooth_strength = 0.1};
        run(&r, 1, 0.1 * H);
        FILE *out = fopen(path, "a");
        if (!out) return 1;
        fprintf(out, "\nResonance, Omega = omega_1, undamped, 0.00515 g, size 0.15, dt 0.02: wall wave height "
                     "%.4f m (%.1f %% of depth) at t = %.2f s%s; min surface angle %.1f deg, volume drift %.1e.\n",
                r.max_eta, 100 * r.max_eta / H, r.t_stop, r.failed ? " (FAILED)" : "", r.min_angle, r.dv_max);
        fclose(out);
    }
    return 0;
}

/* ---- two-frequency fit of a series (third-order frequency shift) ------- */

/* least squares of y on (sin Wt, cos Wt, sin wt, cos wt); returns the residual rms, coefficients in c */
static double fit4(const double *t, const double *y, size_t n, double W, double w, double c[4])
{
    double M[4][5] = {{0}};
    for (size_t k = 0; k < n; k++) {
        double f[4] = {sin(W * t[k]), cos(W * t[k]), sin(w * t[k]), cos(w * t[k])};
        for (int i = 0; i < 4; i++) {
            for (int j = 0; j < 4; j++) M[i][j] += f[i] * f[j];
            M[i][4] += f[i] * y[k];
        }
    }
    for (int i = 0; i < 4; i++) { /* Gauss-Jordan with partial pivoting */
        int p = i;
        for (int r = i + 1; r < 4; r++)
            if (fabs(M[r][i]) > fabs(M[p][i])) p = r;
        for (int j = 0; j < 5; j++) {
            double tmp = M[i][j];
            M[i][j] = M[p][j];
            M[p][j] = tmp;
        }
        for (int r = 0; r < 4; r++) {
            if (r == i) continue;
            double f = M[r][i] / M[i][i];
            for (int j = i; j < 5; j++) M[r][j] -= f * M[i][j];
        }
    }
    for (int i = 0; i < 4; i++) c[i] = M[i][4] / M[i][i];
    double r2 = 0;
    for (size_t k = 0; k < n; k++) {
        double m = c[0] * sin(W * t[k]) + c[1] * cos(W * t[k]) + c[2] * sin(w * t[k]) + c[3] * cos(w * t[k]);
        r2 += (y[k] - m) * (y[k] - m);
    }
    return sqrt(r2 / n);
}

static double best_w(const double *t, const double *y, size_t n, double W, double c[4], double *rms)
{
    double wb = 0, rb = INFINITY;
    for (double w = 5.6; w <= 6.3; w += 1e-3) {
        double r = fit4(t, y, n, W, w, c);
        if (r < rb) rb = r, wb = w;
    }
    for (double lo = wb - 1e-3, hi = wb + 1e-3; hi - lo > 1e-9;) { /* golden-section refinement */
        double a = hi - 0.618034 * (hi - lo), b = lo + 0.618034 * (hi - lo);
        if (fit4(t, y, n, W, a, c) < fit4(t, y, n, W, b, c)) hi = b;
        else lo = a;
        wb = 0.5 * (lo + hi);
    }
    *rms = fit4(t, y, n, W, wb, c);
    return wb;
}

static int fit_series(int nf, char **files)
{
    const double k1 = 1.841184 / R, w1 = sqrt(G * k1 * tanh(k1 * H)), Om = 2 * M_PI * 0.875;
    printf("| series | w_lin rad/s | w_nl rad/s | (w_nl - w_lin)/omega_1 | b_lin m | k1 b | shift/(k1 b)^2 | "
           "fit rms/peak lin, nl | mean S/(k1A^2) | S osc/(k1A^2) |\n|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n");
    for (int i = 0; i < nf; i++) {
        FILE *f = fopen(files[i], "r");
        if (!f) {
            perror(files[i]);
            return 1;
        }
        size_t cap = 4096, n = 0;
        double *t = malloc(cap * sizeof *t), *al = malloc(cap * sizeof *al), *an = malloc(cap * sizeof *an),
               *sn = malloc(cap * sizeof *sn);
        char line[256];
        if (!fgets(line, sizeof line, f)) n = 0;
        double a, b, c, d;
        while (n < cap && fgets(line, sizeof line, f) && sscanf(line, "%lf,%lf,%lf,%lf", &a, &b, &c, &d) == 4) {
            t[n] = a;
            al[n] = b;
            an[n] = c;
            sn[n] = d;
            n++;
        }
        fclose(f);
        double cl[4], cn[4], rl, rn, pk = 0;
        for (size_t k = 0; k < n; k++) pk = fmax(pk, fabs(al[k]));
        double wl = best_w(t, al, n, Om, cl, &rl), wn = best_w(t, an, n, Om, cn, &rn);
        double bl = hypot(cl[2], cl[3]), sh = (wn - wl) / w1;
        /* second-order coefficients per forcing period (windows from 2 T on, after the start), mean and spread */
        double r1s = 0, r1q = 0, r2s = 0, r2q = 0;
        int nw = 0;
        const double Tw = 2 * M_PI / Om;
        for (int w = 2; (w + 1) * Tw <= t[n - 1] + 1e-9; w++) {
            double sm = 0, smin = INFINITY, smax = -INFINITY, p = 0;
            size_t cnt = 0;
            for (size_t k = 0; k < n; k++)
                if (t[k] >= w * Tw && t[k] < (w + 1) * Tw) sm += sn[k], cnt++, p = fmax(p, fabs(an[k]));
            sm /= (double)cnt;
            for (size_t k = 0; k < n; k++)
                if (t[k] >= w * Tw && t[k] < (w + 1) * Tw) smin = fmin(smin, sn[k] - sm), smax = fmax(smax, sn[k] - sm);
            double r1 = sm / (k1 * p * p), r2 = 0.5 * (smax - smin) / (k1 * p * p);
            r1s += r1, r1q += r1 * r1, r2s += r2, r2q += r2 * r2, nw++;
        }
        r1s /= nw, r2s /= nw;
        double r1d = sqrt(fmax(0, r1q / nw - r1s * r1s)), r2d = sqrt(fmax(0, r2q / nw - r2s * r2s));
        const char *base = strrchr(files[i], '/');
        printf("| %s | %.5f | %.5f | %+.2e | %.4f | %.4f | %+.3f | %.2f %%, %.2f %% | %+.3f +- %.3f | %.3f +- %.3f |\n",
               base ? base + 1 : files[i], wl, wn, sh, bl, k1 * bl, sh / (k1 * bl * k1 * bl), 100 * rl / pk,
               100 * rn / pk, r1s, r1d, r2s, r2d);
        free(t);
        free(al);
        free(an);
        free(sn);
    }
    return 0;
}
