/* Nonlinear (MEL) accuracy study on the seed validation tank (R 0.5 m, depth
 * 0.6 m, a_x = 0.00515 g sin(2 pi 0.875 t)), 0-10 s: linear and nonlinear
 * mode on the same mesh, wall elevations at theta = 0 (right) and pi (left),
 * antisymmetric A = (right - left)/2 and symmetric S = (right + left)/2 parts.
 * Writes markdown tables to argv[1].  Measures, never asserts.
 *   uk-bench-mel OUT.md [quick]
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
    if (with_linear) CK(uk_surface_create(s, me, &lin));
    uk_mel_options o;
    uk_mel_options_default(&o);
    o.smoothing_interval = c->smooth_interval;
    o.smoothing_strength = c->smooth_strength;
    uk_mel *mel;
    CK(uk_mel_create_opt(s, me, &o, &mel));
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

int main(int argc, char **argv)
{
    if (argc < 2) {
        fprintf(stderr, "usage: uk-bench-mel OUT.md [quick]\n");
        return 2;
    }
    int quick = argc > 2 && strcmp(argv[2], "quick") == 0;
    FILE *out = fopen(argv[1], "w");
    if (!out) {
        perror(argv[1]);
        return 1;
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
