#include "uk_study_case.h"

#include <errno.h>
#include <fcntl.h>
#include <signal.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "uk_clock.h"
#include "uk_error.h"

#define LINE_LEN 1024

static void join(char *out, size_t n, const char *dir, const char *file) { snprintf(out, n, "%s/%s", dir, file); }

/* Replace file `name` in `dir` by `text`, through a temporary file and a rename. */
static int put_file(const char *dir, const char *name, const char *text)
{
    char path[4096], tmp[4200];
    join(path, sizeof path, dir, name);
    snprintf(tmp, sizeof tmp, "%s.tmp.%ld", path, (long)getpid());
    FILE *f = fopen(tmp, "w");
    UK_CHECK(f, UK_ERR_IO, "%s: cannot write: %s", tmp, strerror(errno));
    int bad = fputs(text, f) < 0;
    bad |= fclose(f) != 0;
    if (bad || rename(tmp, path) != 0) {
        remove(tmp);
        return UK_ERROR(UK_ERR_IO, "%s: cannot write", path);
    }
    return UK_OK;
}

/* The stages' times: replace the line of `stage` (seconds < 0: only read);
 * *sum: every stage's time summed. */
static int update_times(const char *dir, const char *stage, double seconds, double *sum)
{
    char path[4096], line[LINE_LEN], text[8192] = "";
    join(path, sizeof path, dir, "times");
    size_t n = 0;
    *sum = 0.0;
    FILE *f = fopen(path, "r");
    if (f) {
        while (fgets(line, sizeof line, f)) {
            char name[64];
            double t;
            if (sscanf(line, "%63s %lf", name, &t) != 2 || (stage && !strcmp(name, stage))) continue;
            *sum += t;
            n += (size_t)snprintf(text + n, n < sizeof text ? sizeof text - n : 0, "%s %.3f\n", name, t);
        }
        fclose(f);
    }
    if (seconds < 0.0) return UK_OK;
    *sum += seconds;
    snprintf(text + n, n < sizeof text ? sizeof text - n : 0, "%s %.3f\n", stage, seconds);
    return put_file(dir, "times", text);
}

static int write_status(const char *dir, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
static int write_status(const char *dir, const char *fmt, ...)
{
    char text[LINE_LEN + 64];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(text, sizeof text - 1, fmt, ap);
    va_end(ap);
    size_t n = strlen(text);
    text[n] = '\n';
    text[n + 1] = '\0';
    return put_file(dir, "status", text);
}

int uk_study_case_stage(const char *dir, const char *stage, int last, char *const argv[], int *exit_code)
{
    *exit_code = 1;
    char host[256] = "?", log_path[4096];
    gethostname(host, sizeof host - 1);
    join(log_path, sizeof log_path, dir, "log.txt");
    int log = open(log_path, O_WRONLY | O_CREAT | O_APPEND, 0644);
    UK_CHECK(log >= 0, UK_ERR_IO, "%s: cannot write: %s", log_path, strerror(errno));
    char head[LINE_LEN];
    int hn = snprintf(head, sizeof head, "== %s:", stage);
    for (int i = 0; argv[i] && hn < (int)sizeof head; i++) hn += snprintf(head + hn, sizeof head - (size_t)hn, " %s", argv[i]);
    if (hn >= (int)sizeof head) hn = (int)sizeof head - 1;
    if (write(log, head, (size_t)hn) < 0 || write(log, "\n", 1) < 0) {
        close(log);
        return UK_ERROR(UK_ERR_IO, "%s: cannot write", log_path);
    }
    int status = write_status(dir, "running %ld %s %ld %s", (long)getpid(), host, (long)time(NULL), stage);
    if (status != UK_OK) {
        close(log);
        return status;
    }
    int err_pipe[2];
    if (pipe(err_pipe) != 0) {
        close(log);
        return UK_ERROR(UK_ERR_IO, "cannot create a pipe: %s", strerror(errno));
    }
    /* the stage's end is recorded even when a signal stops the run (the
     * program gets it too, from the process group, and stops itself) */
    struct sigaction ign = {0}, old_int, old_term;
    ign.sa_handler = SIG_IGN;
    sigaction(SIGINT, &ign, &old_int);
    sigaction(SIGTERM, &ign, &old_term);
    double t0 = uk_clock_seconds();
    pid_t pid = fork();
    if (pid == 0) {
        sigaction(SIGINT, &old_int, NULL);
        sigaction(SIGTERM, &old_term, NULL);
        dup2(log, STDOUT_FILENO);
        dup2(err_pipe[1], STDERR_FILENO);
        close(err_pipe[0]);
        close(err_pipe[1]);
        close(log);
        execv(argv[0], argv);
        fprintf(stderr, "%s: cannot run: %s\n", argv[0], strerror(errno));
        _exit(127);
    }
    close(err_pipe[1]);
    char last_line[LINE_LEN] = "", cur[LINE_LEN];
    size_t cn = 0;
    if (pid > 0) {
        /* copy the program's stderr into the log, keeping its last error line */
        char buf[4096];
        ssize_t got;
        while ((got = read(err_pipe[0], buf, sizeof buf)) != 0) {
            if (got < 0) {
                if (errno == EINTR) continue;
                break;
            }
            if (write(log, buf, (size_t)got) < 0) { /* the log is best effort */
            }
            for (ssize_t i = 0; i < got; i++) {
                if (buf[i] != '\n') {
                    if (cn + 1 < sizeof cur) cur[cn++] = buf[i];
                    continue;
                }
                cur[cn] = '\0';
                if (cn > 0 && !strstr(cur, ": warning:")) snprintf(last_line, sizeof last_line, "%s", cur);
                cn = 0;
            }
        }
        if (cn > 0) {
            cur[cn] = '\0';
            if (!strstr(cur, ": warning:")) snprintf(last_line, sizeof last_line, "%s", cur);
        }
    }
    close(err_pipe[0]);
    int ws = 0;
    int waited = pid > 0 ? (int)waitpid(pid, &ws, 0) : -1;
    while (waited < 0 && pid > 0 && errno == EINTR) waited = (int)waitpid(pid, &ws, 0);
    sigaction(SIGINT, &old_int, NULL);
    sigaction(SIGTERM, &old_term, NULL);
    double seconds = uk_clock_seconds() - t0;
    if (pid < 0 || waited < 0) {
        close(log);
        write_status(dir, "failed %s: cannot start %s: %s", stage, argv[0], strerror(errno));
        return UK_ERROR(UK_ERR_IO, "cannot start %s", argv[0]);
    }
    char why[LINE_LEN + 64];
    if (WIFSIGNALED(ws)) {
        int sig = WTERMSIG(ws);
        *exit_code = 128 + sig;
        const char *sname = sig == SIGKILL ? "SIGKILL" : sig == SIGTERM ? "SIGTERM" : sig == SIGINT ? "SIGINT" :
                            sig == SIGSEGV ? "SIGSEGV" : sig == SIGABRT ? "SIGABRT" : "a signal";
        snprintf(why, sizeof why, "killed by signal %d (%s)", sig, sname);
    } else {
        *exit_code = WEXITSTATUS(ws);
        snprintf(why, sizeof why, "%s", last_line[0] ? last_line : "exit status");
        if (!last_line[0]) snprintf(why, sizeof why, "exit status %d", *exit_code);
    }
    dprintf(log, "== %s: %s after %.2f s\n", stage, *exit_code == 0 ? "done" : why, seconds);
    close(log);
    if (*exit_code != 0) return write_status(dir, "failed %s: %s", stage, why);
    double sum;
    UK_CALL(update_times(dir, stage, seconds, &sum));
    if (last) { /* the case's make target last: a case killed before it is not done */
        UK_CALL(write_status(dir, "done %.3f", sum));
        return put_file(dir, "case.done", "");
    }
    /* between stages: make, which starts the next */
    return write_status(dir, "running %ld %s %ld after-%s", (long)getppid(), host, (long)time(NULL), stage);
}

int uk_study_case_read(const char *dir, uk_case_status *st)
{
    memset(st, 0, sizeof *st);
    char path[4096], line[LINE_LEN];
    join(path, sizeof path, dir, "status");
    FILE *f = fopen(path, "r");
    if (!f) {
        st->state = UK_CASE_PENDING;
        return UK_OK;
    }
    int got = fgets(line, sizeof line, f) != NULL;
    fclose(f);
    if (!got) { /* empty */
        st->state = UK_CASE_PENDING;
        return UK_OK;
    }
    line[strcspn(line, "\n")] = '\0';
    if (!strncmp(line, "done", 4)) {
        st->state = UK_CASE_DONE;
        st->wall = strtod(line + 4, NULL);
        return UK_OK;
    }
    if (!strncmp(line, "failed ", 7)) {
        st->state = UK_CASE_FAILED;
        snprintf(st->detail, sizeof st->detail, "%s", line + 7);
        return UK_OK;
    }
    long pid = 0, start = 0;
    char host[256] = "", stage[64] = "";
    if (sscanf(line, "running %ld %255s %ld %63s", &pid, host, &start, stage) == 4) {
        char here[256] = "";
        gethostname(here, sizeof here - 1);
        const char *what = strncmp(stage, "after-", 6) ? stage : stage + 6;
        if (!strcmp(here, host) && pid > 0 && kill((pid_t)pid, 0) != 0 && errno == ESRCH) {
            st->state = UK_CASE_FAILED;
            snprintf(st->detail, sizeof st->detail, "%s: killed while it ran (process %ld is gone)", what, pid);
        } else {
            st->state = UK_CASE_RUNNING;
            snprintf(st->detail, sizeof st->detail, "%s (pid %ld on %s, for %ld s)", stage, pid, host,
                     (long)time(NULL) - start);
        }
        return UK_OK;
    }
    st->state = UK_CASE_FAILED;
    snprintf(st->detail, sizeof st->detail, "unreadable status file: \"%.900s\"", line);
    return UK_OK;
}

const char *uk_study_case_state_name(uk_case_state s)
{
    static const char *names[] = {"pending", "running", "done", "failed"};
    return s <= UK_CASE_FAILED ? names[s] : "?";
}
