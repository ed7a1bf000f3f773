/* uk_plan — the planner: which stages a scene needs and every setting they
 * run with, decided once before the time loop ("plan once, execute many"),
 * and the reasons, printed at the start of a run.  What it prints is what
 * runs: the run takes its steps, its coupling options and its roof model
 * from the plan.
 */
#ifndef UK_PLAN_H
#define UK_PLAN_H

#include <stddef.h>

#include "uk_couple.h"
#include "uk_mesh.h"
#include "uk_roof.h"
#include "uk_roof_model.h"
#include "uk_scene.h"

typedef struct uk_plan {
    int liquid;            /* the BEM liquid solver runs */
    uk_surface_mode surface; /* linear: fixed geometry, factor once; nonlinear: moving nodes */
    int factor_once;       /* the BEM matrix is factored once for the whole run */
    int roof;              /* EDEM particles run */
    int hydrostatic;       /* the roof floats on the hydrostatic stand-in */
    int excited;           /* a(t) is not identically zero */
    double dt;             /* s, liquid time step */
    int dt_from_scene;     /* 1 when time.step was given (roof.time_step on the hydrostatic stand-in) */
    int dt_shortened;      /* 1 when the default step was shortened to divide output.interval */
    double first_period;   /* s, estimate of the first sloshing period (0 if unknown) */
    size_t n_steps;        /* steps to reach time.end */
    size_t output_every;   /* steps between output records */
    size_t n_records;      /* output records including t = 0 */
    size_t checkpoint_every; /* records between checkpoints (output.checkpoint_every) */
    /* roof (when roof = 1) */
    size_t n_particles, n_bonds;
    double roof_dt;        /* s, the step the roof takes: dt / roof_substeps with the liquid, dt alone */
    size_t roof_substeps;  /* roof steps per liquid step (1 on the hydrostatic stand-in) */
    double roof_dt_max;    /* s, with the liquid: the sub-step bound (roof.time_step or a fraction of the limit) */
    double roof_dt_crit;   /* s, EDEM stability limit */
    size_t roof_dt_particle; /* the particle that sets the limit */
    int roof_dt_rotation;  /* 1 when its rotation sets it, 0 its translation */
    int roof_dt_from_scene;
    double roof_dt_unsealed; /* s, the limit without the rim seal (= roof_dt_crit without one) */
    int roof_linear;       /* 1: the linear (modal) roof runs, 0: the EDEM */
    const char *roof_reason; /* why that model (static text) */
    size_t roof_modes;     /* linear roof: modes kept */
    double roof_cutoff, roof_highest, roof_mesh_frequency; /* Hz: cut-off, highest kept mode, the mesh's liquid limit */
    size_t roof_patches;   /* linear roof: load patches in its basis */
    double roof_heave;     /* Hz, linear roof: the fastest bottom particle's heave on its buoyancy */
    double roof_setup_s;   /* s, linearisation and modes */
    size_t seal_particles; /* rim particles carrying the seal (0 = no seal) */
    int seal_layers;       /* their layers */
    double seal_length;    /* m, rim length they share */
    double seal_k_min, seal_k_max; /* N/m, per-particle seal springs */
    double seal_c_min, seal_c_max; /* N s/m, per-particle seal dashpots */
    uk_liquid_params liquid_params; /* the liquid and its tank */
    uk_mel_options nonlinear; /* the nonlinear surface's settings */
    uk_couple_options couple; /* the coupling's settings (liquid with roof) */
    uk_roof_model *roof_model; /* built once here; the run takes it (uk_plan_take_roof) */
} uk_plan;

/* Decide the stages for scene + mesh (+ roof, may be NULL) and build the
 * roof model.  A combination the run cannot do is an input error at its
 * scene key.  Release with uk_plan_release (also after a failure). */
int uk_plan_make(const uk_scene *scene, const uk_mesh *mesh, const uk_roof *roof, uk_plan *plan);

/* Hand the roof model over to the caller (NULL when there is none or it was taken). */
uk_roof_model *uk_plan_take_roof(uk_plan *plan);

/* Free what the plan still owns (its roof model unless taken). */
void uk_plan_release(uk_plan *plan);

/* The plan as text, one stage per line with the reason (for the run's start). */
void uk_plan_describe(const uk_plan *plan, const uk_scene *scene, const uk_mesh *mesh, char *buf, size_t len);

#endif
