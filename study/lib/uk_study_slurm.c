/* The Slurm backend (uk_study_slurm.h): sbatch and squeue are run as
 * programs, the way a user would; nothing of Slurm is linked. */
#include "uk_study_slurm.h"

#include <errno.h>
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "uk_error.h"
#include "uk_fs.h"
#include "uk_study.h"
#include "uk_study_run.h"
#include "uk_study_text.h"

#define PATH_LEN 4096
#define CAPTURE_MAX (1 << 22)

/* Run argv; its stdout and stderr into *text (malloc'ed, NUL-ended), its exit
 * status in *code (127: could not be started). */
static int run_capture(char *const argv[], char **text, int *code)
{
    int fd[2];
    *text = NULL;
    *code = 127;
    UK_CHECK(pipe(fd) == 0, UK_ERR_IO, "cannot run %s: %s", argv[0], strerror(errno));
    fflush(stdout);
    fflush(stderr);
    pid_t pid = fork();
    if (pid < 0) {
        close(fd[0]);
        close(fd[1]);
        return UK_ERROR(UK_ERR_IO, "cannot run %s: %s", argv[0], strerror(errno));
    }
    if (pid == 0) {
        dup2(fd[1], 1);
        dup2(fd[1], 2);
        close(fd[0]);
        close(fd[1]);
        execvp(argv[0], argv);
        _exit(127);
    }
    close(fd[1]);
    size_t cap = 4096, n = 0;
    char *buf = malloc(cap);
    for (;;) {
        if (buf && n + 1 >= cap && cap < CAPTURE_MAX) {
            char *grown = realloc(buf, cap * 2);
            if (grown) buf = grown, cap *= 2;
        }
        char sink[4096];
        int room = buf && n + 1 < cap;
        ssize_t got = read(fd[0], room ? buf + n : sink, room ? cap - n - 1 : sizeof sink);
        if (got < 0 && errno == EINTR) continue;
        if (got <= 0) break;
        if (room) n += (size_t)got;
    }
    close(fd[0]);
    int ws = 0;
    while (waitpid(pid, &ws, 0) < 0)
        if (errno != EINTR) break;
    *code = WIFEXITED(ws) ? WEXITSTATUS(ws) : 128 + (WIFSIGNALED(ws) ? WTERMSIG(ws) : 0);
    UK_CHECK(buf, UK_ERR_NOMEM, "out of memory");
    buf[n] = '\0';
    *text = buf;
    return UK_OK;
}

/* The first line of `text`, for a one-line message. */
static const char *first_line(char *text)
{
    while (*text == '\n') text++;
    text[strcspn(text, "\n")] = '\0';
    return *text ? text : "(no output)";
}

/* ---- the queue ---------------------------------------------------------- */

typedef struct {
    long job;
    long task;
    char state[24];
} queued_task;

struct uk_study_queue {
    char out[PATH_LEN];
    size_t n_cases;   /* the highest case index any submission named */
    long *job_of;     /* [n_cases + 1]: the last job that ran case i, 0: none */
    queued_task *tasks;
    size_t n_tasks;
    int readable;     /* squeue answered */
    char note[1200];
};

/* Parse an --array list ("1-3,5") and call back each index. */
static void each_index(const char *list, void (*fn)(void *, long), void *ctx)
{
    const char *p = list;
    while (*p) {
        char *end;
        long a = strtol(p, &end, 10), b = a;
        if (end == p) break;
        if (*end == '-') {
            p = end + 1;
            b = strtol(p, &end, 10);
            if (end == p) break;
        }
        if (a < 1) a = 1; /* a damaged list: only the indices a study can have */
        if (b > UK_STUDY_MAX_CASES) b = UK_STUDY_MAX_CASES;
        for (long i = a; i <= b; i++) fn(ctx, i);
        p = *end == ',' ? end + 1 : end;
        if (*end != ',') break;
    }
}

typedef struct {
    uk_study_queue *q;
    long job;
} mark_ctx;

static void mark_max(void *ctx, long i)
{
    uk_study_queue *q = ((mark_ctx *)ctx)->q;
    if (i > 0 && (size_t)i > q->n_cases) q->n_cases = (size_t)i;
}

static void mark_job(void *ctx, long i)
{
    mark_ctx *m = ctx;
    if (i > 0 && (size_t)i <= m->q->n_cases) m->q->job_of[i] = m->job;
}

/* The jobs file's submissions, twice: the highest index, then each case's last job. */
static int read_jobs(uk_study_queue *q, FILE *f)
{
    char line[65536];
    for (int pass = 0; pass < 2; pass++) {
        rewind(f);
        while (fgets(line, sizeof line, f)) {
            long job = 0;
            char list[65536];
            if (sscanf(line, "%ld %65535s", &job, list) != 2 || job <= 0) continue;
            mark_ctx m = {q, job};
            each_index(list, pass == 0 ? mark_max : mark_job, &m);
        }
        if (pass == 0) {
            q->job_of = calloc(q->n_cases + 1, sizeof *q->job_of);
            UK_CHECK(q->job_of, UK_ERR_NOMEM, "out of memory");
        }
    }
    return UK_OK;
}

/* The user's tasks in the queue, one per line ("JOB TASK STATE"). */
static int read_squeue(uk_study_queue *q)
{
    char *argv[] = {"squeue", "--noheader", "--array", "--me", "--format=%F %K %T", NULL};
    char *text = NULL;
    int code = 0;
    UK_CALL(run_capture(argv, &text, &code));
    if (code != 0) {
        snprintf(q->note, sizeof q->note, "Slurm's queue could not be read (squeue: %s): the states are the cases' "
                 "status files only", code == 127 ? "not found" : first_line(text));
        free(text);
        return UK_OK;
    }
    q->readable = 1;
    size_t cap = 0;
    for (char *line = strtok(text, "\n"); line; line = strtok(NULL, "\n")) {
        queued_task t = {0, 0, ""};
        if (sscanf(line, "%ld %ld %23s", &t.job, &t.task, t.state) != 3) continue;
        if (q->n_tasks == cap) {
            cap = cap ? 2 * cap : 64;
            queued_task *grown = realloc(q->tasks, cap * sizeof *grown);
            if (!grown) {
                free(text);
                return UK_ERROR(UK_ERR_NOMEM, "out of memory");
            }
            q->tasks = grown;
        }
        q->tasks[q->n_tasks++] = t;
    }
    free(text);
    return UK_OK;
}

int uk_study_queue_read(const char *out, uk_study_queue **qp)
{
    *qp = NULL;
    char path[PATH_LEN];
    snprintf(path, sizeof path, "%s/slurm/jobs", out);
    FILE *f = fopen(path, "r");
    if (!f) return UK_OK;
    uk_study_queue *q = calloc(1, sizeof *q);
    if (!q) {
        fclose(f);
        return UK_ERROR(UK_ERR_NOMEM, "out of memory");
    }
    snprintf(q->out, sizeof q->out, "%s", out);
    int st = read_jobs(q, f);
    fclose(f);
    if (st == UK_OK) st = read_squeue(q);
    if (st != UK_OK) {
        uk_study_queue_free(&q);
        return st;
    }
    *qp = q;
    return UK_OK;
}

void uk_study_queue_free(uk_study_queue **q)
{
    if (!q || !*q) return;
    free((*q)->job_of);
    free((*q)->tasks);
    free(*q);
    *q = NULL;
}

static const queued_task *find_task(const uk_study_queue *q, long job, long task)
{
    for (size_t k = 0; k < q->n_tasks; k++)
        if (q->tasks[k].job == job && q->tasks[k].task == task) return &q->tasks[k];
    return NULL;
}

void uk_study_queue_adjust(const uk_study_queue *q, size_t index, uk_case_status *st)
{
    if (!q || index == 0 || index > q->n_cases || !q->job_of[index] || !q->readable) return;
    const long job = q->job_of[index];
    const queued_task *t = find_task(q, job, (long)index);
    if (st->state == UK_CASE_PENDING) {
        if (t)
            snprintf(st->detail, sizeof st->detail, "queued as Slurm task %ld_%zu (%s)", job, index, t->state);
        else {
            st->state = UK_CASE_FAILED;
            snprintf(st->detail, sizeof st->detail, "Slurm task %ld_%zu ended before the case started (see %.600s/"
                     "slurm/%ld_%zu.out)", job, index, q->out, job, index);
        }
    } else if (st->state == UK_CASE_RUNNING && !t) {
        char stage[64] = "";
        sscanf(st->detail, "%63s", stage);
        st->state = UK_CASE_FAILED;
        snprintf(st->detail, sizeof st->detail, "%s: killed while it ran (Slurm task %ld_%zu has left the queue; see "
                 "%.600s/slurm/%ld_%zu.out)", stage, job, index, q->out, job, index);
    }
}

const char *uk_study_queue_note(const uk_study_queue *q) { return q ? q->note : ""; }

/* ---- submission --------------------------------------------------------- */

/* `text` in single quotes for sh. */
static int add_quoted(uk_text *b, const char *text)
{
    UK_CALL(uk_text_add(b, "'"));
    for (const char *p = text; *p; p++) {
        char one[2] = {*p, '\0'};
        UK_CALL(uk_text_add(b, "%s", *p == '\'' ? "'\\''" : one));
    }
    return uk_text_add(b, "'");
}

/* The indices as an --array list: runs of consecutive ones as "a-b". */
static int array_list(const size_t *idx, size_t n, uk_text *b)
{
    for (size_t k = 0; k < n;) {
        size_t e = k;
        while (e + 1 < n && idx[e + 1] == idx[e] + 1) e++;
        if (e == k) UK_CALL(uk_text_add(b, "%s%zu", k ? "," : "", idx[k]));
        else UK_CALL(uk_text_add(b, "%s%zu-%zu", k ? "," : "", idx[k], idx[e]));
        k = e + 1;
    }
    return UK_OK;
}

static int write_script(const char *out, const char *path)
{
    uk_text b = {0};
    int st = uk_text_add(&b, "%s", "#!/bin/sh\n"
                         "# Written by ukiyane-study (docs/studies.md): array task I runs the case on line I\n"
                         "# of cases.list with the same per-case command as the local backend.\n"
                         "set -u\nout=");
    if (st == UK_OK) st = add_quoted(&b, out);
    if (st == UK_OK)
        st = uk_text_add(&b, "%s", "\n"
                         "name=$(sed -n \"${SLURM_ARRAY_TASK_ID}p\" \"$out/cases.list\")\n"
                         "if [ -z \"$name\" ]; then\n"
                         "  echo \"ukiyane-study: no case on line ${SLURM_ARRAY_TASK_ID} of $out/cases.list\" >&2\n"
                         "  exit 1\n"
                         "fi\n"
                         "# the threads a case uses: the CPUs Slurm gave the task\n"
                         "OMP_NUM_THREADS=${SLURM_CPUS_PER_TASK:-1}\n"
                         "OPENBLAS_NUM_THREADS=$OMP_NUM_THREADS\n"
                         "export OMP_NUM_THREADS OPENBLAS_NUM_THREADS\n"
                         "exec make --no-print-directory -s -f \"$out/Makefile\" \"$name\"\n");
    FILE *f = NULL;
    char *tmp = NULL;
    if (st == UK_OK) st = uk_fs_tmp_open(path, &f, &tmp);
    if (st == UK_OK) {
        fputs(b.s, f);
        st = uk_fs_tmp_commit(path, f, tmp);
    }
    free(b.s);
    UK_CALL(st);
    UK_CHECK(chmod(path, 0755) == 0, UK_ERR_IO, "%s: cannot make it executable: %s", path, strerror(errno));
    return UK_OK;
}

/* How many of job `job`'s tasks are in the queue (-1: the queue cannot be read). */
static long tasks_left(const char *out, long job)
{
    uk_study_queue q = {.readable = 0};
    snprintf(q.out, sizeof q.out, "%s", out);
    if (read_squeue(&q) != UK_OK || !q.readable) {
        free(q.tasks);
        return -1;
    }
    long left = 0;
    for (size_t k = 0; k < q.n_tasks; k++) left += q.tasks[k].job == job;
    free(q.tasks);
    return left;
}

static int wait_job(const char *out, long job, size_t n)
{
    long last = -2;
    for (;;) {
        long left = tasks_left(out, job);
        UK_CHECK(left >= 0, UK_ERR_IO, "waiting for Slurm job %ld: squeue does not answer", job);
        if (left == 0) break;
        if (left != last) printf("ukiyane-study: Slurm job %ld: %ld of %zu tasks queued or running\n", job, left, n);
        fflush(stdout);
        last = left;
        sleep(2);
    }
    printf("ukiyane-study: Slurm job %ld has ended\n", job);
    return UK_OK;
}

static int run_slurm(const uk_study *s, const uk_study_run_options *o, int *waited)
{
    *waited = 0;
    char out[PATH_MAX];
    UK_CHECK(realpath(o->out, out), UK_ERR_IO, "%s: %s", o->out, strerror(errno));
    /* the tasks name OUT by this path (a symbolic link's target may have what the given path has not) */
    UK_CHECK(!strpbrk(out, " \t\n$:#\\'\""), UK_ERR_INPUT, "%s: the output folder's path %s has a space, $, :, #, a "
             "quote or a backslash (make cannot name it); expected a folder without them", o->out, out);
    UK_CHECK(!strchr(out, '%'), UK_ERR_INPUT, "%s: a '%%' in the output folder's path (Slurm reads it as a file-name "
             "pattern); expected a folder without one", out);

    /* what is left to run: not done, not queued or running */
    char **names = NULL;
    size_t n = 0;
    UK_CALL(uk_study_read_cases(out, &names, &n));
    uk_study_queue *q = NULL;
    int st = uk_study_queue_read(out, &q);
    if (st == UK_OK && q && !q->readable)
        st = UK_ERROR(UK_ERR_IO, "%s: cannot tell which cases of the earlier submissions are still queued: %s", out,
                      q->note);
    size_t *todo = st == UK_OK ? malloc((n ? n : 1) * sizeof *todo) : NULL;
    size_t n_todo = 0, n_done = 0, n_busy = 0;
    if (st == UK_OK && !todo) st = UK_ERROR(UK_ERR_NOMEM, "out of memory");
    for (size_t i = 0; st == UK_OK && i < n; i++) {
        char dir[PATH_MAX + PATH_LEN];
        snprintf(dir, sizeof dir, "%s/cases/%s", out, names[i]);
        uk_case_status cs;
        uk_study_case_read(dir, &cs);
        uk_study_queue_adjust(q, i + 1, &cs);
        if (cs.state == UK_CASE_DONE) n_done++;
        else if (cs.state == UK_CASE_RUNNING || (cs.state == UK_CASE_PENDING && q && q->readable &&
                                                  i + 1 <= q->n_cases && q->job_of[i + 1]))
            n_busy++;
        else todo[n_todo++] = i + 1;
    }
    uk_study_queue_free(&q);
    uk_study_free_names(names, n);
    if (st != UK_OK) {
        free(todo);
        return st;
    }
    if (n_todo == 0) {
        free(todo);
        if (n_busy == 0) {
            printf("ukiyane-study: all %zu cases are done; nothing submitted\n", n_done);
            *waited = 1;
        } else {
            printf("ukiyane-study: %zu case%s still queued or running in Slurm, %zu done; nothing submitted "
                   "(ukiyane-study status %s)\n", n_busy, n_busy == 1 ? "" : "s", n_done, o->out);
        }
        return UK_OK;
    }

    char dir[PATH_MAX + 16], script[PATH_MAX + 32], jobs[PATH_MAX + 32], output[PATH_MAX + 64];
    snprintf(dir, sizeof dir, "%s/slurm", out);
    snprintf(script, sizeof script, "%s/job.sh", dir);
    snprintf(jobs, sizeof jobs, "%s/jobs", dir);
    snprintf(output, sizeof output, "--output=%s/%%A_%%a.out", dir);
    uk_text list = {0}, arr = {0};
    st = uk_fs_mkdirs(dir);
    if (st == UK_OK) st = write_script(out, script);
    if (st == UK_OK) st = array_list(todo, n_todo, &list);
    if (st == UK_OK) st = uk_text_add(&arr, "--array=%s", list.s);
    free(todo);
    if (st != UK_OK) {
        free(list.s);
        free(arr.s);
        return st;
    }

    const uk_study_slurm *set = uk_study_slurm_settings(s);
    char t_opt[128] = "", m_opt[128] = "", c_opt[64] = "", p_opt[256] = "";
    char *argv[16];
    int a = 0;
    argv[a++] = "sbatch";
    argv[a++] = "--parsable";
    argv[a++] = arr.s;
    argv[a++] = "--job-name=ukiyane-study";
    argv[a++] = output;
    if (set->time) snprintf(t_opt, sizeof t_opt, "--time=%s", set->time), argv[a++] = t_opt;
    if (set->mem) snprintf(m_opt, sizeof m_opt, "--mem=%s", set->mem), argv[a++] = m_opt;
    if (set->cpus_per_task > 0) snprintf(c_opt, sizeof c_opt, "--cpus-per-task=%d", set->cpus_per_task), argv[a++] = c_opt;
    if (set->partition) snprintf(p_opt, sizeof p_opt, "--partition=%s", set->partition), argv[a++] = p_opt;
    argv[a++] = script;
    argv[a] = NULL;

    char *text = NULL;
    int code = 0;
    st = run_capture(argv, &text, &code);
    long job = 0;
    if (st == UK_OK && code == 127)
        st = UK_ERROR(UK_ERR_IO, "sbatch not found: --backend slurm submits from a Slurm cluster's login node "
                      "(expected sbatch on PATH, or --backend local)");
    else if (st == UK_OK && code != 0)
        st = UK_ERROR(UK_ERR_IO, "sbatch %s refused the job (exit %d): %s", arr.s, code, first_line(text));
    else if (st == UK_OK && ((job = strtol(text, NULL, 10)) <= 0))
        st = UK_ERROR(UK_ERR_IO, "sbatch printed no job id: %s", first_line(text));
    free(text);
    if (st == UK_OK) {
        FILE *f = fopen(jobs, "a");
        int bad = !f || fprintf(f, "%ld %s\n", job, list.s) < 0;
        if (f) bad |= fclose(f) != 0;
        if (bad)
            st = UK_ERROR(UK_ERR_IO, "%s: cannot record Slurm job %ld (its cases run; status cannot see them): %s",
                          jobs, job, strerror(errno));
    }
    if (st == UK_OK) {
        printf("ukiyane-study: submitted %zu case%s as Slurm job %ld (%s; %zu already done); the tasks' output in "
               "%s/\n", n_todo, n_todo == 1 ? "" : "s", job, arr.s, n_done, dir);
        if (!set->time || !set->mem)
            printf("ukiyane-study: the study's slurm section gives no %s: the partition's default%s applies\n",
                   !set->time && !set->mem ? "time or mem" : !set->time ? "time" : "mem",
                   !set->time && !set->mem ? "s" : "");
        if (n_busy) printf("ukiyane-study: %zu case%s still queued or running from an earlier submission\n", n_busy,
                           n_busy == 1 ? " is" : "s are");
        if (o->wait) {
            st = wait_job(out, job, n_todo);
            if (st == UK_OK) *waited = 1;
        } else {
            printf("ukiyane-study: ukiyane-study status %s shows the cases; collect %s writes study.csv\n", o->out,
                   o->out);
        }
    }
    free(list.s);
    free(arr.s);
    return st;
}

static const uk_study_backend slurm = {"slurm", run_slurm};

const uk_study_backend *uk_study_backend_slurm(void) { return &slurm; }
