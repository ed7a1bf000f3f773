/* The local backend: the study's Makefile run by make -j N on this machine
 * (make -k: one failed case does not stop the others). */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#include "uk_error.h"
#include "uk_study_run.h"

static int run_local(const uk_study *s, const uk_study_run_options *o, int *waited)
{
    (void)s;
    *waited = 0;
    char makefile[4096], jobs[32];
    snprintf(makefile, sizeof makefile, "%s/Makefile", o->out);
    snprintf(jobs, sizeof jobs, "-j%d", o->jobs > 0 ? o->jobs : 1);
    char *argv[] = {"make", "--no-print-directory", "-s", "-k", jobs, "-f", makefile, "all", NULL};
    fflush(stdout);
    fflush(stderr);
    pid_t pid = fork();
    UK_CHECK(pid >= 0, UK_ERR_IO, "cannot start make: %s", strerror(errno));
    if (pid == 0) {
        execvp(argv[0], argv);
        fprintf(stderr, "ukiyane-study: cannot run make: %s\n", strerror(errno));
        _exit(127);
    }
    int ws = 0;
    while (waitpid(pid, &ws, 0) < 0)
        UK_CHECK(errno == EINTR, UK_ERR_IO, "waiting for make: %s", strerror(errno));
    UK_CHECK(!(WIFEXITED(ws) && WEXITSTATUS(ws) == 127), UK_ERR_IO, "cannot run make (is it installed?)");
    *waited = 1; /* make's own status: the cases' states say which failed */
    return UK_OK;
}

static const uk_study_backend local = {"local", run_local};

const uk_study_backend *uk_study_backend_local(void) { return &local; }
