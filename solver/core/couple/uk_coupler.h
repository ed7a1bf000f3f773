/* uk_coupler — the one object the time loop steps: a liquid model and a roof
 * model composed as the scene calls for.
 *
 *   liquid alone        a free surface (uk_liquid: linear or nonlinear), no particle code;
 *   roof alone          the roof model on the hydrostatic stand-in (its buoyancy), no BEM;
 *   liquid with roof    the implicit added-mass coupling (uk_couple.h): the BEM liquid
 *                       with the roof as a moving boundary, the roof sub-cycling inside
 *                       each liquid step.
 *
 * Whatever the composition, the loop sees one step, the liquid fields (when
 * there is a liquid) and the roof (when there is one).  SI units.
 */
#ifndef UK_COUPLER_H
#define UK_COUPLER_H

#include <stddef.h>

#include "uk_ckpt.h"
#include "uk_couple.h"
#include "uk_excite.h"
#include "uk_liquid.h"
#include "uk_roof_model.h"
#include "uk_surface.h"

typedef struct uk_coupler uk_coupler;

/* Work counters for the run summary. */
typedef struct {
    size_t factorizations; /* BEM LU factorisations */
    size_t solves;         /* BEM back-substitutions */
    size_t products;       /* response-matrix products (linear free surface) */
    size_t roof_steps;     /* roof sub-steps inside liquid steps (liquid with roof) */
    double roof_dt;        /* s, the roof's last sub-step (liquid with roof) */
} uk_coupler_counters;

/* The three compositions; each takes its argument (destroyed with the coupler, also on failure). */
int uk_coupler_liquid(uk_liquid *liquid, uk_coupler **out);
int uk_coupler_roof(uk_roof_model *roof, uk_coupler **out);
int uk_coupler_added_mass(uk_couple *couple, uk_coupler **out);
void uk_coupler_destroy(uk_coupler **cp);

/* Advance from t to t + dt (s) under the base acceleration ex (the roof
 * alone takes a(t) at the step's start, held over the step). */
int uk_coupler_step(uk_coupler *cp, double t, double dt, const uk_excite *ex);

/* 1 when there is a BEM liquid (its fields exist). */
int uk_coupler_has_liquid(const uk_coupler *cp);
/* Liquid fields at time t (only when uk_coupler_has_liquid). */
int uk_coupler_fields_at(uk_coupler *cp, double t, const uk_excite *ex, uk_surface_fields *out);
/* Largest |eta| over the free-surface nodes now, m (0 without a liquid). */
double uk_coupler_max_abs_eta(const uk_coupler *cp);

/* The roof model, or NULL without a roof. */
const uk_roof_model *uk_coupler_roof_model(const uk_coupler *cp);
/* [P][3] N: total force on each particle at the last state (with the
 * liquid: internal, loads, buoyancy and liquid pressure; alone: the model's). */
const double *uk_coupler_roof_forces(const uk_coupler *cp);

/* The coupled problem behind a liquid-with-roof coupler, or NULL. */
uk_couple *uk_coupler_couple(const uk_coupler *cp);

void uk_coupler_counters_get(const uk_coupler *cp, uk_coupler_counters *out);

/* Save or restore (uk_ckpt.h) every state its steps and records read, so
 * that a restored coupler steps on bit for bit as the saved one would.
 * UK_ERR_NOTIMPL (one line saying what) for a composition or model that
 * cannot be checkpointed yet. */
int uk_coupler_checkpoint(uk_coupler *cp, uk_ckpt *c);

#endif
