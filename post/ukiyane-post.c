/* ukiyane-post FILE.h5 --vtk DIR [--out DIR] — VTK views, CSV series and plots. */
#include <getopt.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "uk_error.h"
#include "uk_h5io.h"
#include "uk_post.h"

static const char *usage =
    "usage: ukiyane-post FILE.h5 [--vtk DIR [--vtk-format binary|ascii]] [--out DIR] [--quiet]\n"
    "  FILE.h5 is a case file (from ukiyane-mesh) or a results file (from ukiyane-solve).\n"
    "  --vtk DIR   write legacy VTK files for ParaView into DIR\n"
    "  --vtk-format binary (default) or ascii (text, twice the size); both exact doubles\n"
    "  --out DIR   write CSV series and PNG plots into DIR (results files)\n"
    "  --quiet     print nothing but errors\n"
    "Outputs, columns, arrays and units: docs/post.md.\n";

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
                                            {"out", required_argument, NULL, 'o'},
                                            {"quiet", no_argument, NULL, 'q'},
                                            {"help", no_argument, NULL, 'h'},
                                            {NULL, 0, NULL, 0}};
    const char *vtk_dir = NULL, *out_dir = NULL;
    uk_vtk_encoding encoding = UK_VTK_BINARY;
    int quiet = 0, c;
    while ((c = getopt_long(argc, argv, "qh", options, NULL)) != -1) {
        switch (c) {
        case 'v': vtk_dir = optarg; break;
        case 'f':
            if (strcmp(optarg, "binary") == 0) encoding = UK_VTK_BINARY;
            else if (strcmp(optarg, "ascii") == 0) encoding = UK_VTK_ASCII;
            else {
                fprintf(stderr, "ukiyane-post: --vtk-format: expected binary or ascii, got \"%s\"\n", optarg);
                return 2;
            }
            break;
        case 'o': out_dir = optarg; break;
        case 'q': quiet = 1; break;
        case 'h': fputs(usage, stdout); return 0;
        default: fputs(usage, stderr); return 2;
        }
    }
    if (optind != argc - 1 || (!vtk_dir && !out_dir)) {
        fprintf(stderr, "ukiyane-post: %s\n%s", optind != argc - 1 ? "expected one .h5 file" : "nothing to do: give --vtk DIR and/or --out DIR", usage);
        return 2;
    }
    const char *h5 = argv[optind];
    uk_post_file_kind kind;
    if (uk_post_file_kind_of(h5, &kind) != UK_OK) {
        fprintf(stderr, "ukiyane-post: %s\n", uk_error_message());
        return 1;
    }
    if (kind == UK_POST_RESULTS_FILE) {
        if (uk_post_results(h5, out_dir, vtk_dir, encoding, quiet ? NULL : print_output, NULL) != UK_OK) {
            fprintf(stderr, "ukiyane-post: %s\n", uk_error_message());
            return 1;
        }
        return 0;
    }
    if (out_dir) {
        /* the results reader says why this is not a results file (a case file, or no /results) */
        uk_h5io_reader *rd = NULL;
        if (uk_h5io_reader_open(h5, &rd) == UK_OK) uk_h5io_reader_close(&rd);
        fprintf(stderr, "ukiyane-post: --out (CSV series, plots) needs a results file from ukiyane-solve: %s\n",
                uk_error_message());
        return 1;
    }
    int n = 0;
    if (uk_post_case_vtk(h5, vtk_dir, encoding, &n) != UK_OK) {
        fprintf(stderr, "ukiyane-post: %s\n", uk_error_message());
        return 1;
    }
    if (!quiet) printf("ukiyane-post: %s -> %d VTK file%s in %s\n", h5, n, n == 1 ? "" : "s", vtk_dir);
    return 0;
}
