/* ukiyane-solve — the solver program.  Subcommands:
 *   run MESH.h5 -o RESULTS.h5 [--quiet]             the time-step loop (solve_run.c)
 *   verify SCENE [--refine K] [--format text|csv]   BEM accuracy check (ukiyane-solve-verify)
 * Usage errors exit with status 2, runtime errors with 1 (GNU conventions). */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "uk_cli.h"
#include "solve_run.h"
#include "verify_usage.h"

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

/* `verify` runs ukiyane-solve-verify from this program's own folder (the
 * mesher's libraries load only there). */
static int cmd_verify(char **argv)
{
    char self[4096], path[4096 + 32];
    const ssize_t n = readlink("/proc/self/exe", self, sizeof self - 1);
    if (n <= 0) {
        fprintf(stderr, "ukiyane-solve: verify: cannot find this program's folder: %s\n", strerror(errno));
        return 1;
    }
    self[n] = '\0';
    char *slash = strrchr(self, '/');
    if (slash) *slash = '\0';
    snprintf(path, sizeof path, "%s/ukiyane-solve-verify", slash ? self : ".");
    argv[0] = path;
    execv(path, argv);
    fprintf(stderr, "ukiyane-solve: verify: cannot run %s: %s\n", path, strerror(errno));
    return 1;
}

int main(int argc, char **argv)
{
    const char *cmd = argc >= 2 ? argv[1] : NULL;
    if (!cmd) {
        fprintf(stderr, "ukiyane-solve: missing the command (run or verify)\n");
        return fputs(usage_text, stderr), 2; /* a usage error: status 2 */
    }
    if (!strcmp(cmd, "run")) return solve_run_main(argc - 1, argv + 1);
    if (!strcmp(cmd, "verify")) return cmd_verify(argv + 1);
    if (!strcmp(cmd, "--help") || !strcmp(cmd, "-h")) {
        printf("%s\n%s\n%s", usage_text, solve_run_usage(), verify_usage);
        return 0;
    }
    if (!strcmp(cmd, "--version") || !strcmp(cmd, "-V")) return uk_cli_version(stdout, "ukiyane-solve");
    if (cmd[0] == '-')
        fprintf(stderr, "ukiyane-solve: unrecognized option '%s' (options come after the command)\n", cmd);
    else
        fprintf(stderr, "ukiyane-solve: unknown command '%s' (expected run or verify)\n", cmd);
    return fputs(usage_text, stderr), 2; /* a usage error: status 2 */
}
