/* uk_study_run — a study's output folder and the backends that run it.
 *
 *   OUT/cases/NAME/scene.yaml   each case's scene (file paths absolute)
 *   OUT/cases.list              the case names, one a line (a Slurm array's task i is line i, from 1)
 *   OUT/values.tsv              case name and the varied values (study.csv's first columns)
 *   OUT/Makefile                per case the mesh -> solve -> post chain as file targets;
 *                               `make -f OUT/Makefile NAME` runs case NAME from any folder
 *   OUT/study.csv, *.png        uk_study_collect
 *
 * A backend writes nothing itself: uk_study_write prepares OUT, the backend
 * runs (local: make -j N, waiting) or submits (slurm) the per-case command.
 */
#ifndef UK_STUDY_RUN_H
#define UK_STUDY_RUN_H

#include "uk_study.h"

typedef struct {
    const char *out;     /* OUT */
    const char *bin_dir; /* the folder of the programs (ukiyane-study's own) */
    int jobs;            /* -j N */
    int wait;            /* slurm: wait until the submitted job has left the queue (local always waits) */
} uk_study_run_options;

typedef struct {
    const char *name;
    /* run or submit every case that is not done; *waited = 1 when it returned
     * after the cases ended (then `run` collects), *failed_cases how many failed */
    int (*run)(const uk_study *s, const uk_study_run_options *o, int *waited);
} uk_study_backend;

/* The backend called `name` ("local", "slurm"), or NULL with the error set. */
const uk_study_backend *uk_study_backend_find(const char *name);

const uk_study_backend *uk_study_backend_local(void);
const uk_study_backend *uk_study_backend_slurm(void); /* uk_study_slurm.c */

/* Write OUT from the study whose cases are made and checked
 * (uk_study_make_cases).  A new OUT is written beside it (OUT.tmp.PID) and
 * renamed.  An existing OUT must hold the same cases (names and scenes; else
 * UK_ERR_INPUT naming the first difference): its case files are kept as they
 * are, so that make redoes only what is not done; the Makefile is renewed. */
int uk_study_write(const uk_study *s, const char *out, const char *bin_dir);

/* The case names of OUT (cases.list): *names malloc'ed, each too. */
int uk_study_read_cases(const char *out, char ***names, size_t *n);
void uk_study_free_names(char **names, size_t n);

#endif
