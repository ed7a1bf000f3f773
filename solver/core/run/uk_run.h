/* uk_run — execute a plan: the one time-step loop of every scene and its
 * output records (uk_record), over the coupler the plan composes. */
#ifndef UK_RUN_H
#define UK_RUN_H

#include <signal.h>
#include <stddef.h>

#include "uk_mesh.h"
#include "uk_plan.h"
#include "uk_roof.h"
#include "uk_roof_model.h"
#include "uk_scene.h"

typedef struct {
    double wall_s;         /* s, whole run */
    double setup_s;        /* s, assembly and factorisation */
    size_t steps;
    size_t records;
    size_t factorizations;
    size_t solves;         /* back-substitutions */
    size_t products;       /* response-matrix products (linear mode) */
    double max_abs_eta;    /* m, largest surface elevation seen at output records */
    double volume_drift;   /* relative change of the liquid volume over the run */
    double energy_first, energy_last; /* J, total energy at the first and last record */
    size_t broken_bonds;   /* pore springs broken during the run (roof) */
    double dt_limit;       /* s, stability limit of the liquid step (0 = not computed) */
    size_t roof_steps;     /* roof sub-steps (liquid with roof) */
    double roof_dt;        /* s, the roof sub-step the run used (liquid with roof) */
    /* the roof's rim seal and wall contacts over the run (every roof step; times from t = 0) */
    int roof_seal;         /* 1 when the roof has a rim seal */
    double seal_force_max, seal_force_max_t; /* N, s: largest net seal force on the roof and when */
    size_t wall_events;    /* particle-wall contacts made during the run */
    double wall_force_max, wall_force_max_t; /* N, s: largest particle-wall contact force and when */
    uk_roof_validity validity; /* the linear roof's monitor (validity.checked = 0 for the EDEM) */
    int resumable;         /* 1 when the results file holds checkpoints (uk_run_resume continues it) */
} uk_run_summary;

/* Called after every step; `elapsed` is wall time since the loop began, s. */
typedef void (*uk_run_progress)(double t, double t_end, size_t step, size_t n_steps, double elapsed, void *ctx);

/* Run scene on mesh (roof may be NULL) as planned, writing the results file
 * `results_path` (record by record, so a crash keeps what was written).
 * When *stop becomes non-zero (stop may be NULL; a program's signal handler
 * sets it, the library installs none) the loop stops at the next step
 * boundary, closes the file with every record written so far and returns
 * UK_ERR_STOPPED; summary->steps says how far it got.
 * The run takes the plan's roof model.  case_path is recorded in the
 * results file (may be NULL).  A roof alone (on the hydrostatic stand-in):
 * max_abs_eta holds the largest vertical particle displacement at the end. */
int uk_run_execute(const uk_scene *scene, const uk_mesh *mesh, const uk_roof *roof, uk_plan *plan,
                   const char *case_path, const char *results_path, uk_run_progress progress, void *ctx,
                   const volatile sig_atomic_t *stop, uk_run_summary *summary);

/* The same; with resume_it, continuing the run whose results file
 * results_path is (stopped or killed) from its last whole checkpoint: its
 * records up to there are copied into a new file (results_path.new), which
 * then replaces it, and the loop goes on; the finished file is the one the
 * uninterrupted run writes, byte for byte.  Each checkpoint (every
 * output.checkpoint_every records, at the last record and at a stop) saves
 * the whole state of the loop in the file.  UK_ERR_INPUT when results_path
 * is missing, not a run of this mesh and scene, or without a whole
 * checkpoint; UK_ERR_NOTIMPL when this run cannot be checkpointed
 * (uk_coupler_checkpoint).  A resume that fails before it replaced
 * results_path leaves it as it was (summary->records = 0). */
int uk_run_resume(const uk_scene *scene, const uk_mesh *mesh, const uk_roof *roof, uk_plan *plan,
                  const char *case_path, const char *results_path, int resume_it, uk_run_progress progress,
                  void *ctx, const volatile sig_atomic_t *stop, uk_run_summary *summary);

#endif
