/* nftw */
#define _XOPEN_SOURCE 700
#include "uk_test_support.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <math.h>
#include <ftw.h>
#include <sys/stat.h>
#include <sys/wait.h>

/* The folders made by uk_test_tmpdir, removed when the test program exits
 * (a test that fails part-way leaves nothing behind either). */
enum { UK_TEST_DIRS_MAX = 256 };
static char uk_test_dirs[UK_TEST_DIRS_MAX][4096];
static int uk_test_n_dirs;

static int remove_entry(const char *path, const struct stat *st, int flag, struct FTW *ftw)
{
    (void)st, (void)flag, (void)ftw;
    remove(path);
    return 0;
}

static void remove_test_dirs(void)
{
    for (int k = 0; k < uk_test_n_dirs; k++) nftw(uk_test_dirs[k], remove_entry, 16, FTW_DEPTH | FTW_PHYS);
}

char *uk_test_tmpdir(void)
{
    const char *base = getenv("TMPDIR");
    char *tmpl = malloc(4096);
    snprintf(tmpl, 4096, "%s/uktest-XXXXXX", base && *base ? base : "/tmp");
    if (!mkdtemp(tmpl)) { free(tmpl); return NULL; }
    if (uk_test_n_dirs == 0) atexit(remove_test_dirs);
    if (uk_test_n_dirs < UK_TEST_DIRS_MAX) snprintf(uk_test_dirs[uk_test_n_dirs++], 4096, "%s", tmpl);
    return tmpl;
}

char *uk_test_write_file(const char *dir, const char *name, const char *text)
{
    size_t n = strlen(dir) + strlen(name) + 2;
    char *path = malloc(n);
    snprintf(path, n, "%s/%s", dir, name);
    FILE *f = fopen(path, "w");
    if (f) { fputs(text, f); fclose(f); }
    return path;
}

char *uk_test_write_knet(const char *dir, const char *name, const long *counts, size_t n, const char *freq,
                         const char *scale, const char *bad)
{
    return uk_test_write_knet_header(dir, name, counts, n, freq, scale, bad, NULL, NULL);
}

char *uk_test_write_knet_header(const char *dir, const char *name, const long *counts, size_t n, const char *freq,
                                const char *scale, const char *bad, const char *duration, const char *max_acc)
{
    /* the header's duration and peak from the data (a malformed freq or scale: 100 Hz, 1 gal a count) */
    double f = strtod(freq, NULL), num = 1.0, den = 1.0, mean = 0.0, peak = 0.0;
    if (!(f > 0)) f = 100.0;
    if (sscanf(scale, "%lf(gal)/%lf", &num, &den) != 2 || !(num > 0 && den > 0)) num = den = 1.0;
    for (size_t i = 0; i < n; i++) mean += (double)counts[i] / (double)(n ? n : 1);
    for (size_t i = 0; i < n; i++) peak = fmax(peak, fabs((double)counts[i] - mean) * num / den);
    char dur_text[32], acc_text[32];
    snprintf(dur_text, sizeof dur_text, "%.0f", (double)n / f);
    snprintf(acc_text, sizeof acc_text, "%.3f", peak);
    static const char *head =
        "Origin Time       2026/01/01 00:00:00\nLat.              42.000\nLong.             144.000\n"
        "Depth. (km)       25\nMag.              8.0\nStation Code      TEST01\nStation Lat.      42.640\n"
        "Station Long.     141.600\nStation Height(m) 5\nRecord Time       2026/01/01 00:00:30\n"
        "Sampling Freq(Hz) %s\nDuration Time(s)  %s\nDir.              E-W\nScale Factor      %s\n"
        "Max. Acc. (gal)   %s\nLast Correction   2026/01/01 00:00:30\nMemo.\n";
    size_t cap = 4096 + 12 * n;
    char *text = malloc(cap);
    size_t len = (size_t)snprintf(text, cap, head, freq, duration ? duration : dur_text, scale,
                                  max_acc ? max_acc : acc_text);
    for (size_t i = 0; i < n; i++) {
        if (bad && i == 13) len += (size_t)snprintf(text + len, cap - len, "%8s", bad);
        else len += (size_t)snprintf(text + len, cap - len, "%8ld", counts[i]);
        if (i % 8 == 7 || i == n - 1) text[len++] = '\n';
    }
    text[len] = '\0';
    char *path = uk_test_write_file(dir, name, text);
    free(text);
    return path;
}

int uk_test_run(const char *command, char **output)
{
    FILE *p = popen(command, "r");
    if (!p) return -1;
    size_t cap = 4096, len = 0;
    char *buf = malloc(cap);
    size_t got;
    while ((got = fread(buf + len, 1, cap - len - 1, p)) > 0) {
        len += got;
        if (cap - len < 2) { cap *= 2; buf = realloc(buf, cap); }
    }
    buf[len] = '\0';
    int st = pclose(p);
    if (output) *output = buf; else free(buf);
    return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

char *uk_test_bin(const char *program)
{
    const char *dir = getenv("UK_BIN_DIR");
    if (!dir) dir = UK_BIN_DIR;
    size_t n = strlen(dir) + strlen(program) + 2;
    char *path = malloc(n);
    snprintf(path, n, "%s/%s", dir, program);
    return path;
}

double uk_test_rel(double a, double b)
{
    return b == 0.0 ? fabs(a - b) : fabs(a - b) / fabs(b);
}

char *uk_test_join(const char *dir, const char *name)
{
    size_t n = strlen(dir) + strlen(name) + 2;
    char *p = malloc(n);
    if (p) snprintf(p, n, "%s/%s", dir, name);
    return p;
}

int uk_test_exists(const char *path)
{
    struct stat st;
    return stat(path, &st) == 0;
}

void uk_test_roof_view(uk_roof *roof, size_t n, double *positions, double *radii, int32_t *layer, int nl,
                       double footprint_area)
{
    memset(roof, 0, sizeof *roof);
    roof->n = n;
    roof->positions = positions;
    roof->radii = radii;
    roof->layer = layer;
    roof->n_layers = nl;
    roof->footprint_area = footprint_area;
}

uk_mesh *uk_test_tetra(void)
{
    static const double x[12] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1};
    static const int32_t t[12] = {0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3};
    uk_mesh *m = NULL;
    assert_int_equal(uk_mesh_create(4, 4, &m), 0);
    memcpy(m->nodes, x, sizeof x);
    memcpy(m->tris, t, sizeof t);
    for (int i = 0; i < 4; i++) m->tags[i] = i;
    return m;
}

void uk_test_remove_dir(char *dir)
{
    char cmd[4200];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    assert_int_equal(uk_test_run(cmd, NULL), 0);
    free(dir);
}
