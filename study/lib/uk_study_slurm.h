/* uk_study_slurm — the Slurm backend: one `sbatch --array` job of the
 * per-case command over the cases that are not done, and the queue's view
 * of them for `status`.
 *
 *   OUT/slurm/job.sh        the batch script: task i runs `make -f OUT/Makefile NAME`
 *                           for line i of OUT/cases.list
 *   OUT/slurm/jobs          one line per submission: "JOBID INDICES" (sbatch's --array list)
 *   OUT/slurm/JOBID_I.out   task I's standard output and error (Slurm's)
 */
#ifndef UK_STUDY_SLURM_H
#define UK_STUDY_SLURM_H

#include <stddef.h>

#include "uk_study_case.h"

/* What the queue says of OUT's submitted cases; NULL when nothing was
 * submitted from OUT.  Read it BEFORE the cases' status files: a task that
 * leaves the queue has written its final status by then. */
typedef struct uk_study_queue uk_study_queue;
int uk_study_queue_read(const char *out, uk_study_queue **q);
void uk_study_queue_free(uk_study_queue **q);

/* Case `index` (its line in cases.list, from 1) as its status file says (*st),
 * corrected by the queue: a case queued and not started is "pending (queued
 * ...)"; one whose task left the queue before it started, or that a status
 * file on another host says is running after its task left the queue, is
 * failed.  A NULL queue changes nothing. */
void uk_study_queue_adjust(const uk_study_queue *q, size_t index, uk_case_status *st);

/* One line for `status` about the queue (or "" when there is nothing to say). */
const char *uk_study_queue_note(const uk_study_queue *q);

#endif
