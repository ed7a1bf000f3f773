/* ukiyane-solve — the solver program.  Subcommands:
 *   run MESH.h5 -o RESULTS.h5 [--quiet]             the time-step loop (solve_run.c)
 *   verify SCENE [--refine K] [--format text|csv]   BEM accuracy check (solver/verify)
 * Usage errors exit with status 2, runtime errors with 1 (GNU conventions). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "uk_cli.h"
#include "uk_error.h"
#include "uk_mesher.h"
#include "uk_scene.h"
#include "uk_verify.h"
#include "solve_run.h"

static const char *usage_text =
    "usage: ukiyane-solve COMMAND ARGS...\n"
    "       ukiyane-solve --help | --version\n"
    "Commands:\n"
    "  run      run a meshed scene's time loop, writing the results file\n"
    "  verify   check the BEM's accuracy on exact harmonic solutions on the scene's meshes\n"
    "Options:\n"
    "  -h, --help     this text (every command and option) on stdout\n"
    "  -V, --version  the version\n"
    "Exit status: 0 done, 1 a runtime error, 2 a usage error, 130 / 143 a run stopped by\n"
    "SIGINT / SIGTERM (its records kept).\n";

static const char *verify_usage =
    "usage: ukiyane-solve verify SCENE.yaml [--refine K] [--format text|csv]\n"
    "  Meshes the scene at K sizes (scale 1, 1/2, ...), solves Dirichlet, Neumann and mixed\n"
    "  problems of exact harmonic functions on each mesh and prints their nodal errors.\n"
    "  --refine K     1..6 meshes (default 1)\n"
    "  --format F     text (default) or csv\n"
    "  -h, --help     this text\n";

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

/* argv[0] is "verify". */
static int cmd_verify(int argc, char **argv)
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

int main(int argc, char **argv)
{
    const char *cmd = argc >= 2 ? argv[1] : NULL;
    if (!cmd) {
        fprintf(stderr, "ukiyane-solve: missing the command (run or verify)\n");
        return usage_error(usage_text);
    }
    if (!strcmp(cmd, "run")) return solve_run_main(argc - 1, argv + 1);
    if (!strcmp(cmd, "verify")) return cmd_verify(argc - 1, argv + 1);
    if (!strcmp(cmd, "--help") || !strcmp(cmd, "-h")) {
        printf("%s\n%s\n%s", usage_text, solve_run_usage(), verify_usage);
        return 0;
    }
    if (!strcmp(cmd, "--version") || !strcmp(cmd, "-V")) return uk_cli_version(stdout, "ukiyane-solve");
    if (cmd[0] == '-')
        fprintf(stderr, "ukiyane-solve: unrecognized option '%s' (options come after the command)\n", cmd);
    else
        fprintf(stderr, "ukiyane-solve: unknown command '%s' (expected run or verify)\n", cmd);
    return usage_error(usage_text);
}
