/* ukiyane-solve run MESH.h5 -o RESULTS.h5 — the time-step loop of a meshed scene. */
#include "solve_run.h"

#include <getopt.h>
#ifdef __GLIBC__
#include <malloc.h>
#endif
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "uk_cli.h"
#include "uk_error.h"
#include "uk_fs.h"
#include "uk_h5io.h"
#include "uk_mesh.h"
#include "uk_plan.h"
#include "uk_applied.h"
#include "uk_roof.h"
#include "uk_run.h"
#include "uk_scene.h"

static const char *usage =
    "usage: ukiyane-solve run MESH.h5 -o RESULTS.h5 [--resume] [--quiet]\n"
    "  Runs the scene stored in the case file (from ukiyane-mesh) and writes the\n"
    "  results file record by record (as RESULTS.h5.part until the run ends), with a\n"
    "  checkpoint of the run's state every output.checkpoint_every records.\n"
    "  SIGINT (Ctrl-C) or SIGTERM stops the run at the next time step: the records so far\n"
    "  stay in RESULTS.h5.part (readable by ukiyane-post), exit status 130 / 143.\n"
    "  -o, --output FILE  results file to write (HDF5; docs/formats.md)\n"
    "  -r, --resume       continue the run that RESULTS.h5.part holds (stopped, or killed)\n"
    "                     from its last checkpoint; the finished file is the one an\n"
    "                     uninterrupted run writes (not yet: the nonlinear surface with a roof)\n"
    "  -q, --quiet        print nothing but errors\n"
    "  -h, --help         this text\n";

const char *solve_run_usage(void)
{
    return usage;
}

/* The signal that asked the run to stop (0: none); set by the handler, read
 * by the time loop at each step boundary. */
static volatile sig_atomic_t stop_signal;

static void on_stop_signal(int sig)
{
    stop_signal = sig;
}

/* SIGINT and SIGTERM stop the loop at the next step; a second one kills.
 * A signal the program was started ignoring (a background job) stays ignored. */
static void catch_stop_signals(void)
{
    static const int sigs[] = {SIGINT, SIGTERM};
    struct sigaction sa, old;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_stop_signal;
    sigemptyset(&sa.sa_mask);
    sa.sa_flags = SA_RESTART | SA_RESETHAND;
    for (size_t i = 0; i < sizeof sigs / sizeof sigs[0]; i++)
        if (sigaction(sigs[i], NULL, &old) == 0 && old.sa_handler != SIG_IGN) sigaction(sigs[i], &sa, NULL);
}

static int file_exists(const char *path)
{
    return access(path, F_OK) == 0;
}

typedef struct {
    int show; /* print the progress line (a terminal, not --quiet) */
    double last_print;
} progress_state;

/* Test hook (docs/testing.md): UKIYANE_TEST_SIGNAL="SIG:STEP" raises signal
 * SIG in the process once step STEP is done (9: a kill at a known point). */
static void test_signal(size_t step)
{
    static int sig = -1;
    static unsigned long at;
    if (sig < 0) {
        const char *e = getenv("UKIYANE_TEST_SIGNAL");
        if (!e || sscanf(e, "%d:%lu", &sig, &at) != 2) sig = 0;
    }
    if (sig > 0 && step == at) raise(sig);
}

static void show_progress(double t, double t_end, size_t step, size_t n_steps, double elapsed, void *ctx)
{
    progress_state *ps = ctx;
    test_signal(step);
    if (!ps->show) return;
    if (elapsed - ps->last_print < 0.25 && step != n_steps) return;
    ps->last_print = elapsed;
    double rate = elapsed > 0 ? step / elapsed : 0.0;
    double eta = rate > 0 ? (n_steps - step) / rate : 0.0;
    fprintf(stderr, "\r  t = %.3f / %.3f s   %5.1f %%   %.0f steps/s   ETA %.0f s   ", t, t_end,
            100.0 * step / n_steps, rate, eta);
    if (step == n_steps) fputc('\n', stderr);
    fflush(stderr);
}

static char *folder_of(const char *path)
{
    const char *slash = strrchr(path, '/');
    return slash ? strndup(path, (size_t)(slash - path)) : strdup(".");
}

int solve_run_main(int argc, char **argv)
{
    static const struct option options[] = {{"output", required_argument, NULL, 'o'},
                                            {"quiet", no_argument, NULL, 'q'},
                                            {"resume", no_argument, NULL, 'r'},
                                            {"help", no_argument, NULL, 'h'},
                                            {NULL, 0, NULL, 0}};
    const char *out = NULL;
    int quiet = 0, resume = 0, c, rc_stopped = 0;
    optind = 1;
    while ((c = uk_cli_getopt(argc, argv, "o:qrh", options, "ukiyane-solve: run", stderr)) != -1) {
        switch (c) {
        case 'o': out = optarg; break;
        case 'q': quiet = 1; break;
        case 'r': resume = 1; break;
        case 'h': fputs(usage, stdout); return 0;
        default: fputs(usage, stderr); return 2;
        }
    }
    if (optind != argc - 1 || !out) {
        fprintf(stderr, "ukiyane-solve: run: %s\n%s", out ? "expected one case file" : "missing -o RESULTS.h5", usage);
        return 2;
    }
    const char *case_path = argv[optind];
#ifdef __GLIBC__
    /* The run allocates and frees buffers of 0.1-30 MB again and again (a
     * compressed chunk's zlib state, the set-up's dense blocks): from the
     * heap, kept (not trimmed), they are reused instead of mapped and faulted
     * in afresh each time, a third of the seed roof scene's page faults and of
     * its system time; the peak memory stays as it was. */
    mallopt(M_MMAP_THRESHOLD, 32 << 20);
    mallopt(M_TRIM_THRESHOLD, 256 << 20);
#endif
    int status = UK_OK;
    uk_mesh *mesh = NULL;
    uk_roof *roof = NULL;
    uk_scene *scene = NULL;
    char *text = NULL, *scene_file = NULL, *dir = NULL, *part = NULL;
    uk_plan plan = {0};
    uk_run_summary sum;
    int lock = -1;
    uk_h5io_excitation_list stored = {0};

    UK_CALL_GOTO(uk_h5io_case_read(case_path, &mesh, &roof, &text, &scene_file));
    dir = folder_of(scene_file);
    UK_CHECK_GOTO(dir, UK_ERR_NOMEM, "out of memory");
    /* a record's samples come from the case file (processed at mesh time), not its files */
    UK_CALL_GOTO(uk_h5io_case_read_excitation(case_path, &stored));
    UK_CALL_GOTO(uk_applied_scene_load(text, scene_file, dir, stored.c, stored.n, &scene));
    UK_CALL_GOTO(uk_plan_make(scene, mesh, roof, &plan));
    if (!quiet) {
        char buf[4096];
        uk_plan_describe(&plan, scene, mesh, buf, sizeof buf);
        fputs(buf, stdout);
        fflush(stdout);
    }
    UK_CALL_GOTO(uk_fs_mkdirs_for(out));
    UK_CALL_GOTO(uk_fs_lock(out, &lock)); /* one run per output */
    size_t n = strlen(out) + 6;
    part = malloc(n);
    UK_CHECK_GOTO(part, UK_ERR_NOMEM, "out of memory");
    snprintf(part, n, "%s.part", out);
    progress_state ps = {!quiet && isatty(STDERR_FILENO), -1.0};
    catch_stop_signals();
    status = uk_run_resume(scene, mesh, roof, &plan, case_path, part, resume, show_progress, &ps, &stop_signal, &sum);
    if (status != UK_OK && ps.show) fputc('\n', stderr); /* end the progress line */
    if (status != UK_OK && status != UK_ERR_STOPPED && resume && sum.records == 0)
        goto cleanup; /* the resume failed before it replaced the interrupted run's file: that file stays */
    if (status == UK_ERR_STOPPED && file_exists(part)) {
        if (sum.resumable)
            fprintf(stderr, "ukiyane-solve: interrupted at t = %g s; the records so far are in %s; resume with "
                    "ukiyane-solve run %s -o %s --resume\n", sum.steps * plan.dt, part, case_path, out);
        else
            fprintf(stderr, "ukiyane-solve: interrupted at t = %g s; the records so far are in %s\n",
                    sum.steps * plan.dt, part);
        status = UK_OK; /* reported */
        rc_stopped = 128 + stop_signal;
        goto cleanup;
    }
    if (status != UK_OK) { /* name only files that exist */
        if (sum.records > 0 && file_exists(part))
            uk_error_prefix("run stopped after %zu of %zu steps (%zu record%s so far kept in %s)", sum.steps,
                            plan.n_steps, sum.records, sum.records == 1 ? "" : "s", part);
        else if (sum.records > 0)
            uk_error_prefix("run stopped after %zu of %zu steps", sum.steps, plan.n_steps);
        else {
            remove(part); /* a file without records, if any: no half-written output */
            uk_error_prefix("run stopped before its first record (no results written)");
        }
        goto cleanup;
    }
    UK_CHECK_GOTO(rename(part, out) == 0, UK_ERR_IO, "%s: cannot rename the results into place", out);
    if (!quiet) {
        printf("summary: %zu steps, %zu records in %.2f s wall (setup %.2f s)\n", sum.steps, sum.records, sum.wall_s,
               sum.setup_s);
        if (plan.liquid) {
            printf("         %zu factorisation%s, %zu back-substitutions, %zu response products;\n",
                   sum.factorizations, sum.factorizations == 1 ? "" : "s", sum.solves, sum.products);
            if (sum.dt_limit > 0.0)
                printf("         time step %.3g of its stability limit %.4g s;", plan.dt / sum.dt_limit, sum.dt_limit);
            if (plan.roof) printf("         %zu roof sub-steps of %.4g s;", sum.roof_steps, sum.roof_dt);
            printf(" max |eta| %.4g m; volume drift %.2e;\n", sum.max_abs_eta, sum.volume_drift);
        } else {
            printf("         %.3g particle-steps/s; largest vertical roof displacement %.4g m; %zu pore springs broken\n",
                   sum.wall_s > 0 ? (double)plan.n_particles * sum.steps / sum.wall_s : 0.0, sum.max_abs_eta,
                   sum.broken_bonds);
        }
        if (plan.roof) {
            if (sum.roof_seal)
                printf("         roof: seal force max %.4g N at t = %.4g s;", sum.seal_force_max, sum.seal_force_max_t);
            else
                printf("         roof: no seal;");
            if (sum.validity.checked)
                printf(" wall contacts: %zu particles at most (the linear roof has no contact forces)",
                       sum.wall_events);
            else
                printf(" wall contacts: %zu events", sum.wall_events);
            if (sum.wall_force_max > 0.0)
                printf(", largest %.4g N at t = %.4g s", sum.wall_force_max, sum.wall_force_max_t);
            printf("\n");
            const uk_roof_validity *v = &sum.validity;
            if (v->checked) {
                if (v->held) printf("         linear roof held at all %zu records:", v->records);
                else printf("         linear roof did not hold from t = %.4g s; over its %zu records:", v->t, v->records);
                printf(" smallest wall clearance %.4g m, largest bond strain %.3g, largest roof rotation %.3g rad\n",
                       v->gap_min, v->strain_max, v->rotation_max);
            }
        }
        printf("         energy %.6g J -> %.6g J; written %s\n", sum.energy_first, sum.energy_last, out);
    }
    if (status == UK_OK && sum.validity.checked && !sum.validity.held)
        fprintf(stderr,
                "ukiyane-solve: warning: the linear roof did not hold from t = %.4g s: %s at particle %zu (%.4g, limit "
                "%.4g); the results after that are outside its range: rerun with roof.model: edem\n",
                sum.validity.t, sum.validity.what, sum.validity.particle, sum.validity.value, sum.validity.limit);
cleanup:
    if (status != UK_OK) fprintf(stderr, "ukiyane-solve: %s\n", uk_error_message());
    uk_fs_unlock(out, &lock);
    if (status != UK_OK) uk_fs_remove_created(); /* no empty output folder left behind */
    uk_plan_release(&plan);
    uk_scene_destroy(&scene);
    uk_mesh_destroy(&mesh);
    uk_roof_destroy(&roof);
    uk_h5io_excitation_list_free(&stored);
    free(text);
    free(scene_file);
    free(dir);
    free(part);
    if (rc_stopped) return rc_stopped;
    return status == UK_OK ? 0 : 1;
}
