/* ukiyane-study — a study: a base scene varied along axes, one case per
 * combination, each run as the usual mesh -> solve -> post chain
 * (docs/studies.md). */
#include <getopt.h>
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "uk_cli.h"
#include "uk_error.h"
#include "uk_fs.h"
#include "uk_study.h"
#include "uk_study_case.h"
#include "uk_study_collect.h"
#include "uk_study_run.h"
#include "uk_study_slurm.h"

static const char *usage =
    "usage: ukiyane-study run STUDY.yaml -o OUT [--backend local|slurm] [-j N] [--wait]\n"
    "       ukiyane-study cases STUDY.yaml -o OUT\n"
    "       ukiyane-study check STUDY.yaml\n"
    "       ukiyane-study status OUT\n"
    "       ukiyane-study collect OUT\n"
    "  run      check every case, write OUT (the cases' scenes, cases.list, a Makefile), run\n"
    "           the cases that are not done, then collect OUT/study.csv (local backend); with\n"
    "           --backend slurm: submit them as one sbatch --array job and return (--wait: wait\n"
    "           for it, then collect)\n"
    "  cases    check and write OUT only (run it later with make -f OUT/Makefile -j N)\n"
    "  check    check every case's scene, write nothing\n"
    "  status   one line per case (done, failed with its error, running, pending)\n"
    "  collect  OUT/study.csv and the plots from the done cases\n"
    "  (stage [--last] CASE_DIR STAGE -- PROGRAM ARGS...: one stage of a case, as OUT/Makefile runs it)\n"
    "  -o, --output DIR    the study's output folder\n"
    "  -b, --backend NAME  local (make -j N on this machine, the default) or slurm\n"
    "  -j, --jobs N        cases run at once (local; default 1)\n"
    "  -w, --wait          slurm: wait until the job has left the queue, then collect\n"
    "  -h, --help          this text\n"
    "  -V, --version       the version\n"
    "Exit status: 0 done (every case done), 1 a runtime error or a case not done, 2 a usage error.\n";

static int fail(void)
{
    fprintf(stderr, "ukiyane-study: %s\n", uk_error_message());
    if (getenv("UKIYANE_DEBUG")) fprintf(stderr, "ukiyane-study: (raised at %s)\n", uk_error_origin());
    return 1;
}

static int usage_error(const char *what)
{
    fprintf(stderr, "ukiyane-study: %s\n%s", what, usage);
    return 2;
}

/* The folder of this program: the others are beside it. */
static int bin_dir(char *out, size_t n)
{
    ssize_t len = readlink("/proc/self/exe", out, n - 1);
    UK_CHECK(len > 0, UK_ERR_IO, "cannot find the folder of ukiyane-study (/proc/self/exe)");
    out[len] = '\0';
    char *slash = strrchr(out, '/');
    if (slash) *slash = '\0';
    return UK_OK;
}

/* Load the study and check every case: all the errors, or UK_OK. */
static int load_checked(const char *file, uk_study **s)
{
    UK_CALL(uk_study_load(file, s));
    char *report = NULL;
    size_t n_failed = 0;
    int status = uk_study_make_cases(*s, &report, &n_failed);
    if (status == UK_OK && n_failed) {
        for (char *line = report; line && *line;) {
            char *end = strchr(line, '\n');
            fprintf(stderr, "ukiyane-study: %.*s\n", (int)(end ? end - line : (long)strlen(line)), line);
            line = end ? end + 1 : line + strlen(line);
        }
        status = uk_error_set(UK_ERR_INPUT, __FILE__, __LINE__, "%s: %zu of %zu cases fail the scene check; nothing "
                              "written", file, n_failed, uk_study_n_cases(*s));
    }
    free(report);
    if (status != UK_OK) uk_study_destroy(s);
    return status;
}

/* One line per case and the counts; *all_done. */
static int print_status(const char *out, int *all_done)
{
    char **names = NULL;
    size_t n = 0, count[4] = {0};
    UK_CALL(uk_study_read_cases(out, &names, &n));
    uk_study_queue *queue = NULL; /* read before the status files (uk_study_slurm.h) */
    if (uk_study_queue_read(out, &queue) != UK_OK) {
        uk_study_free_names(names, n);
        return UK_ERR_IO;
    }
    size_t width = 4;
    for (size_t i = 0; i < n; i++)
        if (strlen(names[i]) > width) width = strlen(names[i]);
    for (size_t i = 0; i < n; i++) {
        char dir[PATH_MAX + 256];
        snprintf(dir, sizeof dir, "%s/cases/%s", out, names[i]);
        uk_case_status st;
        uk_study_case_read(dir, &st);
        uk_study_queue_adjust(queue, i + 1, &st);
        count[st.state]++;
        printf("%-*s  %-7s  ", (int)width, names[i], uk_study_case_state_name(st.state));
        if (st.state == UK_CASE_DONE) printf("%.1f s\n", st.wall);
        else printf("%s\n", st.detail);
    }
    printf("%zu cases: %zu done, %zu failed, %zu running, %zu pending\n", n, count[UK_CASE_DONE],
           count[UK_CASE_FAILED], count[UK_CASE_RUNNING], count[UK_CASE_PENDING]);
    if (*uk_study_queue_note(queue)) printf("%s\n", uk_study_queue_note(queue));
    *all_done = count[UK_CASE_DONE] == n;
    uk_study_queue_free(&queue);
    uk_study_free_names(names, n);
    return UK_OK;
}

static int collect(const char *out)
{
    size_t rows = 0, n_left = 0;
    char *left = NULL;
    UK_CALL(uk_study_collect(out, &rows, &left, &n_left));
    for (char *line = left; line && *line;) {
        char *end = strchr(line, '\n');
        fprintf(stderr, "ukiyane-study: collect: left out %.*s\n", (int)(end ? end - line : (long)strlen(line)), line);
        line = end ? end + 1 : line + strlen(line);
    }
    free(left);
    printf("collected %s/study.csv: %zu case%s%s\n", out, rows, rows == 1 ? "" : "s",
           n_left ? " (the others are not done)" : "");
    return n_left ? UK_ERROR(UK_ERR_INPUT, "%s: %zu case%s not done (left out of study.csv)", out, n_left,
                             n_left == 1 ? " is" : "s are")
                  : UK_OK;
}

/* ukiyane-study stage [--last] DIR STAGE -- PROGRAM ARGS...: the Makefile's recipe. */
static int stage_main(int argc, char **argv)
{
    int i = 2, last = 0;
    if (i < argc && !strcmp(argv[i], "--last")) last = 1, i++;
    if (argc - i < 4 || strcmp(argv[i + 2], "--"))
        return usage_error("stage: expected [--last] CASE_DIR STAGE -- PROGRAM ARGS...");
    const char *dir = argv[i], *stage = argv[i + 1];
    int code = 1;
    if (uk_study_case_stage(dir, stage, last, argv + i + 3, &code) != UK_OK) return fail();
    const char *name = strrchr(dir, '/') ? strrchr(dir, '/') + 1 : dir;
    uk_case_status st;
    uk_study_case_read(dir, &st);
    if (code != 0) fprintf(stderr, "ukiyane-study: case %s failed: %s (log: %s/log.txt)\n", name, st.detail, dir);
    else if (st.state == UK_CASE_DONE) printf("ukiyane-study: case %s done (%.1f s)\n", name, st.wall);
    fflush(stdout);
    return code == 0 ? 0 : code > 255 ? 1 : code;
}

int main(int argc, char **argv)
{
    if (argc >= 2 && (!strcmp(argv[1], "--help") || !strcmp(argv[1], "-h"))) {
        fputs(usage, stdout);
        return 0;
    }
    if (argc >= 2 && (!strcmp(argv[1], "--version") || !strcmp(argv[1], "-V")))
        return uk_cli_version(stdout, "ukiyane-study");
    if (argc < 2) return usage_error("missing the command (run, cases, check, status, collect)");
    const char *cmd = argv[1];
    if (!strcmp(cmd, "stage")) return stage_main(argc, argv);
    int is_run = !strcmp(cmd, "run"), is_cases = !strcmp(cmd, "cases"), is_check = !strcmp(cmd, "check");
    int is_status = !strcmp(cmd, "status"), is_collect = !strcmp(cmd, "collect");
    if (!(is_run || is_cases || is_check || is_status || is_collect)) {
        char what[300];
        snprintf(what, sizeof what, "unknown command \"%.200s\" (expected run, cases, check, status, collect)", cmd);
        return usage_error(what);
    }
    static const struct option options[] = {
        {"output", required_argument, NULL, 'o'}, {"backend", required_argument, NULL, 'b'},
        {"jobs", required_argument, NULL, 'j'},   {"wait", no_argument, NULL, 'w'},
        {"help", no_argument, NULL, 'h'},
        {"version", no_argument, NULL, 'V'},      {NULL, 0, NULL, 0}};
    const char *out = NULL, *backend_name = "local";
    int jobs = 1, wait = 0, c;
    char prefix[64];
    snprintf(prefix, sizeof prefix, "ukiyane-study: %s", cmd);
    optind = 2;
    while ((c = uk_cli_getopt(argc, argv, "o:b:j:whV", options, prefix, stderr)) != -1) {
        switch (c) {
        case 'o': out = optarg; break;
        case 'b': backend_name = optarg; break;
        case 'j': {
            char *end;
            long n = strtol(optarg, &end, 10);
            if (*end || n < 1 || n > 1024) {
                fprintf(stderr, "ukiyane-study: -j: expected an integer 1..1024, got \"%s\"\n", optarg);
                return 2;
            }
            jobs = (int)n;
            break;
        }
        case 'w': wait = 1; break;
        case 'h': fputs(usage, stdout); return 0;
        case 'V': return uk_cli_version(stdout, "ukiyane-study");
        default: fputs(usage, stderr); return 2;
        }
    }
    if (optind != argc - 1)
        return usage_error(optind == argc ? (is_status || is_collect ? "missing the output folder OUT"
                                                                     : "missing the study file")
                                          : "expected one argument");
    const char *arg = argv[optind];
    if ((is_run || is_cases) && !out) return usage_error("missing -o OUT");
    if ((is_check || is_status || is_collect) && out) return usage_error("-o is for run and cases");

    if (is_status) {
        int all_done = 0;
        if (print_status(arg, &all_done) != UK_OK) return fail();
        return all_done ? 0 : 1;
    }
    if (is_collect) return collect(arg) == UK_OK ? 0 : fail();

    uk_study *s = NULL;
    int status = UK_OK;
    const uk_study_backend *backend = NULL;
    char bin[PATH_MAX], lock_path[PATH_MAX + 8];
    int lock = -1;
    if (is_run && !(backend = uk_study_backend_find(backend_name))) return fail();
    UK_CALL_GOTO(bin_dir(bin, sizeof bin));
    UK_CALL_GOTO(load_checked(arg, &s));
    if (is_check) {
        printf("%s: %zu cases, every scene checked\n", arg, uk_study_n_cases(s));
        goto cleanup;
    }
    UK_CALL_GOTO(uk_study_write(s, out, bin));
    printf("ukiyane-study: %zu cases in %s (make -f %s/Makefile CASE runs one)\n", uk_study_n_cases(s), out, out);
    if (is_cases) goto cleanup;
    uk_study_run_options o = {out, bin, jobs, wait};
    int waited = 0;
    fflush(stdout);
    /* one run of OUT at a time: two would run (or submit) the same cases at once */
    snprintf(lock_path, sizeof lock_path, "%s/cases", out);
    UK_CALL_GOTO(uk_fs_lock(lock_path, &lock));
    UK_CALL_GOTO(backend->run(s, &o, &waited));
    if (waited) {
        int all_done = 0;
        UK_CALL_GOTO(print_status(out, &all_done));
        UK_CALL_GOTO(collect(out));
    }
cleanup:
    uk_fs_unlock(lock_path, &lock);
    uk_study_destroy(&s);
    return status == UK_OK ? 0 : fail();
}
