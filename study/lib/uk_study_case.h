/* uk_study_case — one case's folder while it runs: the stage wrapper that
 * runs a program with its output in log.txt and keeps the status file, and
 * the state read back from that file.
 *
 *   OUT/cases/NAME/status   one line:  running PID HOST START STAGE
 *                                      done WALL_SECONDS
 *                                      failed STAGE: the stage's error line
 *   OUT/cases/NAME/times    "STAGE SECONDS" per finished stage (the last run of each)
 *   OUT/cases/NAME/log.txt  every stage's stdout and stderr, appended
 */
#ifndef UK_STUDY_CASE_H
#define UK_STUDY_CASE_H

#include <stddef.h>

typedef enum { UK_CASE_PENDING = 0, UK_CASE_RUNNING, UK_CASE_DONE, UK_CASE_FAILED } uk_case_state;

typedef struct {
    uk_case_state state;
    double wall;        /* s, done: the stages' wall times summed */
    char detail[1024];  /* failed: "STAGE: error"; running: "STAGE (pid P on HOST)" */
} uk_case_status;

/* Run argv (argv[0] a program path) as stage `stage` of the case in `dir`:
 * status "running", the program's stdout and stderr appended to log.txt,
 * then the stage's time in `times` and, for the last stage (`last` != 0),
 * "done" and the file case.done (the case's make target); on failure "failed STAGE: LINE" with the program's last error line
 * on stderr (or how it died).  *exit_code: the program's exit status (128 + N
 * for signal N).  Errors only when the case folder cannot be written. */
int uk_study_case_stage(const char *dir, const char *stage, int last, char *const argv[], int *exit_code);

/* The state of the case in `dir`: no status file is pending; "running" whose
 * process is gone (on this host) is failed, "killed while STAGE ran". */
int uk_study_case_read(const char *dir, uk_case_status *st);

const char *uk_study_case_state_name(uk_case_state s);

#endif
