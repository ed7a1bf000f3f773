#include "uk_study_collect.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "uk_error.h"
#include "uk_fs.h"
#include "uk_plot.h"
#include "uk_scene.h"
#include "uk_study_case.h"
#include "uk_study_json.h"
#include "uk_study_run.h"

#define PATH_LEN 4096
#define MAX_GROUPS 8

typedef struct {
    uk_study_summary sum;
    double wall, radius;
    int roof; /* uk_roof_type */
} row;

static void put_number(FILE *f, double v)
{
    if (isfinite(v)) fprintf(f, ",%.10g", v);
    else fputs(",", f);
}

/* values.tsv: the header's columns and each case's line, by case name. */
static char *read_text(const char *path)
{
    FILE *f = fopen(path, "rb");
    if (!f) return NULL;
    fseek(f, 0, SEEK_END);
    long n = ftell(f);
    fseek(f, 0, SEEK_SET);
    char *buf = n >= 0 ? malloc((size_t)n + 1) : NULL;
    if (buf) {
        size_t got = fread(buf, 1, (size_t)n, f);
        buf[got] = '\0';
    }
    fclose(f);
    return buf;
}

/* CSV field: quoted when it holds a comma or a quote. */
static void put_field(FILE *f, const char *s, size_t n)
{
    int quote = memchr(s, ',', n) || memchr(s, '"', n);
    fputc(',', f);
    if (quote) fputc('"', f);
    for (size_t i = 0; i < n; i++) {
        if (s[i] == '"') fputc('"', f);
        fputc(s[i], f);
    }
    if (quote) fputc('"', f);
}

/* The tab-separated fields of `line` (to its '\n' or end) after its first, as CSV fields. */
static void put_values(FILE *f, const char *line)
{
    const char *p = line + strcspn(line, "\t\n");
    while (*p == '\t') {
        p++;
        size_t n = strcspn(p, "\t\n");
        put_field(f, p, n);
        p += n;
    }
}

static const char *values_line(const char *values, const char *name)
{
    size_t n = strlen(name);
    const char *p = strchr(values, '\n'); /* after the header, whose first column is "case" (a case may be so named) */
    for (p = p ? p + 1 : NULL; p && *p;) {
        if (!strncmp(p, name, n) && p[n] == '\t') return p;
        if (!strncmp(p, name, n) && p[n] == '\n') return p;
        p = strchr(p, '\n');
        if (p) p++;
    }
    return NULL;
}

static const char *roof_name(int t) { return t == UK_ROOF_NONE ? "none" : uk_roof_type_name((uk_roof_type)t); }

/* Scatter of y against x, one series per roof type (markers only). */
static int scatter(const char *path, const char *title, const char *xl, const char *yl, const row *rows, size_t n,
                   int use_radius, int y_margin)
{
    int status = UK_OK;
    double *x = calloc(n * MAX_GROUPS, sizeof *x), *y = calloc(n * MAX_GROUPS, sizeof *y);
    uk_plot_series series[MAX_GROUPS];
    size_t ns = 0;
    UK_CHECK_GOTO(x && y, UK_ERR_NOMEM, "out of memory");
    for (int t = 0; t < 4; t++) {
        size_t k = 0;
        for (size_t i = 0; i < n; i++) {
            if (rows[i].roof != t) continue;
            double xv = use_radius ? rows[i].radius : rows[i].sum.T1;
            double yv = y_margin ? rows[i].sum.margin : rows[i].sum.peak;
            if (!isfinite(xv) || !isfinite(yv)) continue;
            x[ns * n + k] = xv;
            y[ns * n + k] = yv;
            k++;
        }
        if (!k) continue;
        series[ns] = (uk_plot_series){roof_name(t), k, x + ns * n, y + ns * n, t, 0, 2};
        ns++;
    }
    if (ns) UK_CALL_GOTO(uk_plot_series_png(path, 900, 600, title, xl, yl, NULL, series, ns));
cleanup:
    free(x);
    free(y);
    return status;
}

static int codes_plot(const char *path, const row *rows, size_t n)
{
    int status = UK_OK;
    double *x = calloc(3 * n + 2, sizeof *x), *y = calloc(3 * n + 2, sizeof *y);
    UK_CHECK_GOTO(x && y, UK_ERR_NOMEM, "out of memory");
    static const char *labels[] = {"API 650", "Housner / EC8", "linear first mode"};
    uk_plot_series series[4];
    size_t ns = 0;
    double lo = INFINITY, hi = -INFINITY;
    for (int c = 0; c < 3; c++) {
        size_t k = 0;
        for (size_t i = 0; i < n; i++) {
            double e = c == 0 ? rows[i].sum.api650 : c == 1 ? rows[i].sum.housner_ec8 : rows[i].sum.linear_mode;
            if (!isfinite(e) || !isfinite(rows[i].sum.peak)) continue;
            x[c * n + k] = e;
            y[c * n + k] = rows[i].sum.peak;
            lo = fmin(lo, fmin(e, rows[i].sum.peak));
            hi = fmax(hi, fmax(e, rows[i].sum.peak));
            k++;
        }
        if (k) series[ns++] = (uk_plot_series){labels[c], k, x + c * n, y + c * n, c, 0, 2};
    }
    if (!ns) goto cleanup;
    double *ox = x + 3 * n, *oy = y + 3 * n;
    ox[0] = oy[0] = 0.0;
    ox[1] = oy[1] = hi > 0 ? hi : 1.0;
    (void)lo;
    series[ns++] = (uk_plot_series){"1:1", 2, ox, oy, 7, 1, 0};
    UK_CALL_GOTO(uk_plot_series_png(path, 900, 600, "simulated peak against the code estimates", "estimate (m)",
                                    "simulated peak wave height (m)", NULL, series, ns));
cleanup:
    free(x);
    free(y);
    return status;
}

int uk_study_collect(const char *out, size_t *n_rows, char **left_out, size_t *n_left_out)
{
    int status = UK_OK;
    char **names = NULL, path[PATH_LEN], csv[PATH_LEN];
    size_t n = 0, left_len = 0;
    char *values = NULL, *tmp = NULL;
    row *rows = NULL;
    FILE *f = NULL;
    *n_rows = 0;
    *left_out = NULL;
    *n_left_out = 0;
    UK_CALL(uk_study_read_cases(out, &names, &n));
    snprintf(path, sizeof path, "%s/values.tsv", out);
    UK_CHECK_GOTO(values = read_text(path), UK_ERR_INPUT, "%s: cannot read: expected the output of ukiyane-study run",
                  path);
    UK_CHECK_GOTO(rows = calloc(n ? n : 1, sizeof *rows), UK_ERR_NOMEM, "out of memory");
    snprintf(csv, sizeof csv, "%s/study.csv", out);
    UK_CALL_GOTO(uk_fs_tmp_open(csv, &f, &tmp));
    /* the header: case, the varied values' columns, then the results */
    fputs("case", f);
    put_values(f, values); /* its first line */
    fputs(",roof_type,T1 (s),peak_wave_height (m),peak_time (s),peak_angle (deg),freeboard_margin (m),"
          "api650 (m),housner_ec8 (m),linear_first_mode (m),roof_bond_force (N),roof_wall_contacts,wall_time (s)\n",
          f);
    size_t k = 0;
    for (size_t i = 0; i < n; i++) {
        char dir[PATH_LEN - 64], line[1400];
        snprintf(dir, sizeof dir, "%s/cases/%s", out, names[i]);
        uk_case_status st;
        UK_CALL_GOTO(uk_study_case_read(dir, &st));
        row *r = &rows[k];
        int ok = st.state == UK_CASE_DONE;
        if (ok) {
            snprintf(path, sizeof path, "%s/summary.json", dir);
            if (uk_study_json_summary(path, &r->sum) != UK_OK) {
                snprintf(st.detail, sizeof st.detail, "%s", uk_error_message());
                st.state = UK_CASE_FAILED;
                ok = 0;
            }
        }
        if (ok) {
            uk_scene *scene = NULL;
            snprintf(path, sizeof path, "%s/scene.yaml", dir);
            if (uk_scene_load(path, &scene) == UK_OK) {
                r->roof = (int)scene->roof.type;
                r->radius = scene->tank.shape == UK_TANK_BOX ? 0.5 * scene->tank.length : scene->tank.radius;
            } else {
                r->roof = 0;
                r->radius = NAN;
            }
            uk_scene_destroy(&scene);
            r->wall = st.wall;
        }
        if (!ok) {
            snprintf(line, sizeof line, "%s: %s%s%s", names[i], uk_study_case_state_name(st.state),
                     st.detail[0] ? ": " : "", st.detail);
            size_t ln = strlen(line);
            char *grown = realloc(*left_out, left_len + ln + 2);
            UK_CHECK_GOTO(grown, UK_ERR_NOMEM, "out of memory");
            memcpy(grown + left_len, line, ln);
            grown[left_len + ln] = '\n';
            grown[left_len + ln + 1] = '\0';
            *left_out = grown;
            left_len += ln + 1;
            (*n_left_out)++;
            continue;
        }
        fputs(names[i], f);
        const char *vl = values_line(values, names[i]);
        if (vl) put_values(f, vl); /* to the line's end: a long line was cut at 1400 characters */
        else /* a values.tsv without the case: empty fields, the columns stay in place */
            for (const char *p = values; *p && *p != '\n'; p++)
                if (*p == '\t') fputc(',', f);
        fprintf(f, ",%s", roof_name(r->roof));
        put_number(f, r->sum.T1);
        put_number(f, r->sum.peak);
        put_number(f, r->sum.peak_time);
        put_number(f, r->sum.peak_angle);
        put_number(f, r->sum.margin);
        put_number(f, r->sum.api650);
        put_number(f, r->sum.housner_ec8);
        put_number(f, r->sum.linear_mode);
        put_number(f, r->roof ? r->sum.bond_force : NAN);
        put_number(f, r->sum.wall_contacts);
        fprintf(f, ",%.3f\n", r->wall);
        k++;
    }
    status = uk_fs_tmp_commit(csv, f, tmp);
    f = NULL;
    tmp = NULL;
    UK_CALL_GOTO(status);
    *n_rows = k;
    if (k > 0) {
        snprintf(path, sizeof path, "%s/peak_vs_T1.png", out);
        UK_CALL_GOTO(scatter(path, "peak wave height on the wall against T1", "T1 (s)", "peak wave height (m)", rows,
                             k, 0, 0));
        snprintf(path, sizeof path, "%s/freeboard_margin.png", out);
        UK_CALL_GOTO(scatter(path, "freeboard margin per tank", "tank radius (m)", "freeboard margin (m)", rows, k, 1,
                             1));
        snprintf(path, sizeof path, "%s/peak_vs_codes.png", out);
        UK_CALL_GOTO(codes_plot(path, rows, k));
    }
cleanup:
    if (f) { /* no half-written table */
        fclose(f);
        remove(tmp);
        free(tmp);
    }
    free(rows);
    free(values);
    uk_study_free_names(names, n);
    return status;
}
