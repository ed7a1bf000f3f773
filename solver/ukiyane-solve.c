/* ukiyane-solve — the solver program.  Subcommands:
 *   run CASE.h5 -o RESULTS.h5 [--quiet]             the time-step loop (solve_run.c)
 *   verify SCENE [--refine K] [--format text|csv]   BEM accuracy check (solver/verify)
 * An unknown subcommand exits with status 2. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "uk_error.h"
#include "uk_mesher.h"
#include "uk_scene.h"
#include "uk_verify.h"
#include "solve_run.h"

static int mesh_scene(const struct uk_scene *scene, double scale, uk_mesh **out, double *seconds)
{
    uk_mesher_report rep;
    int st = uk_mesher_build(scene, NULL, scale, out, &rep);
    if (seconds) *seconds = st == UK_OK ? rep.seconds : 0.0;
    return st;
}

static int usage(FILE *f)
{
    fprintf(f, "usage: ukiyane-solve verify SCENE [--refine K] [--format text|csv]\n");
    return 2;
}

static int cmd_verify(int argc, char **argv)
{
    const char *scene = NULL;
    int refine = 1, csv = 0;
    for (int i = 2; i < argc; i++) {
        if (!strcmp(argv[i], "--refine") && i + 1 < argc) {
            char *end = NULL;
            long k = strtol(argv[++i], &end, 10);
            if (!end || *end || k < 1 || k > 6) {
                fprintf(stderr, "ukiyane-solve: verify: --refine expects 1..6 meshes, got \"%s\"\n", argv[i]);
                return 2;
            }
            refine = (int)k;
        } else if (!strcmp(argv[i], "--format") && i + 1 < argc) {
            i++;
            if (!strcmp(argv[i], "csv")) csv = 1;
            else if (!strcmp(argv[i], "text")) csv = 0;
            else {
                fprintf(stderr, "ukiyane-solve: verify: --format expects text or csv, got \"%s\"\n", argv[i]);
                return 2;
            }
        } else if (argv[i][0] == '-' || scene) {
            fprintf(stderr, "ukiyane-solve: verify: unexpected argument \"%s\"\n", argv[i]);
            return usage(stderr);
        } else {
            scene = argv[i];
        }
    }
    if (!scene) return usage(stderr);
    int st = uk_verify_scene(scene, refine, csv, mesh_scene, stdout);
    if (st != UK_OK) {
        fprintf(stderr, "ukiyane-solve: %s\n", uk_error_message());
        return 1;
    }
    return 0;
}

int main(int argc, char **argv)
{
    if (argc >= 2 && !strcmp(argv[1], "verify")) return cmd_verify(argc, argv);
    if (argc >= 2 && !strcmp(argv[1], "run")) return solve_run_main(argc - 1, argv + 1);
    if (argc >= 2 && (!strcmp(argv[1], "--help") || !strcmp(argv[1], "-h"))) {
        usage(stdout);
        return 0;
    }
    fprintf(stderr, "ukiyane-solve: %s: not yet implemented\n", argc >= 2 ? argv[1] : "run");
    return 2;
}
