/* ukiyane-solve-verify — `ukiyane-solve verify` (ukiyane-solve runs this
 * program for it): the BEM's accuracy on exact harmonic solutions (solver/verify).
 * A program of its own because it meshes scenes through gmsh, whose hundred
 * shared libraries would otherwise load with every `ukiyane-solve run`.
 * Usage errors exit with status 2, runtime errors with 1. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "uk_cli.h"
#include "uk_error.h"
#include "uk_mesher.h"
#include "uk_scene.h"
#include "uk_verify.h"
#include "verify_usage.h"

static int mesh_scene(const struct uk_scene *scene, double scale, uk_mesh **out, double *seconds)
{
    uk_mesher_report rep;
    int st = uk_mesher_build(scene, NULL, scale, out, &rep);
    if (seconds) *seconds = st == UK_OK ? rep.seconds : 0.0;
    return st;
}

/* A usage error: the message, then the usage it broke, on stderr; status 2. */
static int usage_error(const char *usage)
{
    fputs(usage, stderr);
    return 2;
}

/* argv[0] is the program, then the verify command's arguments. */
int main(int argc, char **argv)
{
    static const struct option options[] = {{"refine", required_argument, NULL, 'r'},
                                            {"format", required_argument, NULL, 'f'},
                                            {"help", no_argument, NULL, 'h'},
                                            {NULL, 0, NULL, 0}};
    int refine = 1, csv = 0, c;
    optind = 1;
    while ((c = uk_cli_getopt(argc, argv, "h", options, "ukiyane-solve: verify", stderr)) != -1) {
        switch (c) {
        case 'r': {
            char *end = NULL;
            long k = strtol(optarg, &end, 10);
            if (end == optarg || *end || k < 1 || k > 6) {
                fprintf(stderr, "ukiyane-solve: verify: --refine expects 1..6 meshes, got \"%s\"\n", optarg);
                return 2;
            }
            refine = (int)k;
            break;
        }
        case 'f':
            if (!strcmp(optarg, "csv")) csv = 1;
            else if (!strcmp(optarg, "text")) csv = 0;
            else {
                fprintf(stderr, "ukiyane-solve: verify: --format expects text or csv, got \"%s\"\n", optarg);
                return 2;
            }
            break;
        case 'h': fputs(verify_usage, stdout); return 0;
        default: return usage_error(verify_usage);
        }
    }
    if (optind != argc - 1) {
        fprintf(stderr, "ukiyane-solve: verify: %s\n", optind == argc ? "missing the scene file" : "expected one scene file");
        return usage_error(verify_usage);
    }
    int st = uk_verify_scene(argv[optind], refine, csv, mesh_scene, stdout);
    if (st != UK_OK) {
        fprintf(stderr, "ukiyane-solve: %s\n", uk_error_message());
        return 1;
    }
    return 0;
}
