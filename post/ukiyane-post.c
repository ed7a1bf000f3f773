/* ukiyane-post FILE.h5 --vtk DIR [--out DIR] — VTK views, CSV series and plots. */
#include <ctype.h>
#include <errno.h>
#include <stdint.h>
#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "uk_cli.h"
#include "uk_fs.h"
#include "uk_error.h"
#include "uk_h5io.h"
#include "uk_post.h"

static const char *usage =
    "usage: ukiyane-post FILE.h5 [--vtk DIR [--vtk-format binary|ascii] [--vtk-every K] [--vtk-double]]\n"
    "                    [--out DIR [--probe NAME:X,Y]... [--times T1,T2,...]] [--quiet]\n"
    "  FILE.h5 is a case file (from ukiyane-mesh) or a results file (from ukiyane-solve).\n"
    "  --vtk DIR   write legacy VTK files for ParaView into DIR\n"
    "  --vtk-format binary (default) or ascii (text, twice the size)\n"
    "  --vtk-every K  a frame every K records from record 0 (files numbered by record); default: the\n"
    "              smallest K giving at most 101 frames (every record up to 101 records); 1 writes all\n"
    "  --vtk-double   frames in the results' precision (float64 unless float32 results); default float32\n"
    "              (for viewing: results.h5 keeps full precision)\n"
    "  --out DIR   write CSV series, PNG plots and the summary into DIR (results files)\n"
    "  --probe NAME:X,Y  one more wave-height probe at (X, Y) m, read from the stored surface\n"
    "  --times T1,T2,... the surface at these times (s): surface_times.csv, probes_times.csv, profiles\n"
    "  --quiet     print nothing but errors\n"
    "  -h, --help  this text;  -V, --version  the version\n"
    "Exit status: 0 done, 1 a runtime error (a file that cannot be read or written), 2 a usage error.\n"
    "Outputs, columns, arrays and units: docs/post.md.\n";

/* "NAME:X,Y" -> name (in place), xy; 0 on success. */
static int parse_probe(char *arg, const char **name, double xy[2])
{
    char *colon = strchr(arg, ':'), *end = NULL;
    if (!colon || colon == arg) return -1;
    *colon = '\0';
    for (const char *p = arg; *p; p++)
        if (!(isalnum((unsigned char)*p) || *p == '_' || *p == '-')) return -1;
    xy[0] = strtod(colon + 1, &end);
    if (end == colon + 1 || *end != ',') return -1;
    char *y = end + 1;
    xy[1] = strtod(y, &end);
    if (end == y || *end != '\0' || !isfinite(xy[0]) || !isfinite(xy[1])) return -1;
    *name = arg;
    return 0;
}

/* "T1,T2,..." -> times (allocated), count; 0 on success. */
static int parse_times(const char *arg, double **times, size_t *n)
{
    size_t cap = 1;
    for (const char *p = arg; *p; p++) cap += *p == ',';
    double *t = malloc(cap * sizeof *t);
    if (!t) return -1;
    size_t k = 0;
    const char *p = arg;
    while (k < cap) {
        char *end = NULL;
        t[k] = strtod(p, &end);
        if (end == p || !isfinite(t[k]) || (*end != ',' && *end != '\0')) break;
        k++;
        if (*end == '\0') {
            free(*times);
            *times = t;
            *n = k;
            return 0;
        }
        p = end + 1;
    }
    free(t);
    return -1;
}

/* One summary line per output written. */
static void print_output(void *ctx, const char *path, const char *summary)
{
    (void)ctx;
    if (path)
        printf("ukiyane-post: wrote %s (%s)\n", path, summary);
    else /* the run's summary in short */
        printf("ukiyane-post: %s\n", summary);
}

int main(int argc, char **argv)
{
    static const struct option options[] = {{"vtk", required_argument, NULL, 'v'},
                                            {"vtk-format", required_argument, NULL, 'f'},
                                            {"vtk-every", required_argument, NULL, 'e'},
                                            {"vtk-double", no_argument, NULL, 'd'},
                                            {"out", required_argument, NULL, 'o'},
                                            {"quiet", no_argument, NULL, 'q'},
                                            {"probe", required_argument, NULL, 'p'},
                                            {"times", required_argument, NULL, 't'},
                                            {"help", no_argument, NULL, 'h'},
                                            {"version", no_argument, NULL, 'V'},
                                            {NULL, 0, NULL, 0}};
    const char *vtk_dir = NULL, *out_dir = NULL;
    uk_post_vtk_options vtk = {UK_VTK_BINARY, 0, 0}; /* the default cadence, float32 frames */
    int quiet = 0, c, rc = 0;
    char given[256];
    /* --probe and --times (at most one probe per argument) */
    const char **probe_names = calloc((size_t)argc, sizeof *probe_names);
    double *probe_xy = calloc(2 * (size_t)argc, sizeof *probe_xy), *times = NULL;
    uk_post_resample resample = {0, probe_names, probe_xy, 0, NULL};
    if (!probe_names || !probe_xy) {
        fprintf(stderr, "ukiyane-post: out of memory\n");
        return 1;
    }
    while ((c = uk_cli_getopt(argc, argv, "qhV", options, "ukiyane-post", stderr)) != -1) {
        switch (c) {
        case 'p':
            snprintf(given, sizeof given, "%s", optarg); /* parse_probe cuts optarg at the colon */
            if (parse_probe(optarg, &probe_names[resample.n_probes], probe_xy + 2 * resample.n_probes) != 0) {
                fprintf(stderr, "ukiyane-post: --probe: expected NAME:X,Y (NAME letters, digits, _ or -; X, Y in m), "
                                "got \"%s\"\n", given);
                rc = 2;
                goto done;
            }
            resample.n_probes++;
            break;
        case 't':
            if (parse_times(optarg, &times, &resample.n_times) != 0) {
                fprintf(stderr, "ukiyane-post: --times: expected times in s separated by commas, got \"%s\"\n",
                        optarg);
                rc = 2;
                goto done;
            }
            resample.times = times;
            break;
        case 'v': vtk_dir = optarg; break;
        case 'f':
            if (strcmp(optarg, "binary") == 0) vtk.encoding = UK_VTK_BINARY;
            else if (strcmp(optarg, "ascii") == 0) vtk.encoding = UK_VTK_ASCII;
            else {
                fprintf(stderr, "ukiyane-post: --vtk-format: expected binary or ascii, got \"%s\"\n", optarg);
                rc = 2;
                goto done;
            }
            break;
        case 'e': {
            char *end = NULL;
            errno = 0;
            unsigned long long k = strtoull(optarg, &end, 10);
            if (!isdigit((unsigned char)optarg[0]) || *end != '\0' || errno || k == 0 || k > SIZE_MAX) {
                fprintf(stderr, "ukiyane-post: --vtk-every: expected a whole number of records >= 1, got \"%s\"\n",
                        optarg);
                rc = 2;
                goto done;
            }
            vtk.every = (size_t)k;
            break;
        }
        case 'd': vtk.exact = 1; break;
        case 'o': out_dir = optarg; break;
        case 'V': uk_cli_version(stdout, "ukiyane-post"); goto done;
        case 'q': quiet = 1; break;
        case 'h': fputs(usage, stdout); goto done;
        default: fputs(usage, stderr); rc = 2; goto done;
        }
    }
    if (optind != argc - 1 || (!vtk_dir && !out_dir)) {
        fprintf(stderr, "ukiyane-post: %s\n%s", optind != argc - 1 ? "expected one .h5 file" : "nothing to do: give --vtk DIR and/or --out DIR", usage);
        rc = 2;
        goto done;
    }
    if ((resample.n_probes || resample.n_times) && !out_dir) {
        fprintf(stderr, "ukiyane-post: --probe and --times write into the --out folder: give --out DIR\n");
        rc = 2;
        goto done;
    }
    const char *h5 = argv[optind];
    uk_post_file_kind kind;
    if (uk_post_file_kind_of(h5, &kind) != UK_OK) {
        fprintf(stderr, "ukiyane-post: %s\n", uk_error_message());
        rc = 1;
        goto done;
    }
    if (kind == UK_POST_RESULTS_FILE) {
        if (uk_post_results_with(h5, out_dir, vtk_dir, &vtk, &resample, quiet ? NULL : print_output, NULL) != UK_OK) {
            fprintf(stderr, "ukiyane-post: %s\n", uk_error_message());
            rc = 1;
        }
        goto done;
    }
    if (out_dir) {
        /* the results reader says why this is not a results file (a case file, or no /results) */
        uk_h5io_reader *rd = NULL;
        if (uk_h5io_reader_open(h5, &rd) == UK_OK) uk_h5io_reader_close(&rd);
        fprintf(stderr, "ukiyane-post: --out (CSV series, plots) needs a results file from ukiyane-solve: %s\n",
                uk_error_message());
        rc = 1;
        goto done;
    }
    int n = 0;
    if (uk_post_case_vtk(h5, vtk_dir, vtk.encoding, &n) != UK_OK) {
        fprintf(stderr, "ukiyane-post: %s\n", uk_error_message());
        rc = 1;
        goto done;
    }
    if (!quiet) printf("ukiyane-post: %s -> %d VTK file%s in %s\n", h5, n, n == 1 ? "" : "s", vtk_dir);
done:
    if (rc == 1) uk_fs_remove_created(); /* no empty output folder left behind */
    free(probe_names);
    free(probe_xy);
    free(times);
    return rc;
}
