/* uk_guard — the run's sanity limits, checked at every record: a run whose
 * fields or energy became non-finite, whose liquid volume drifted beyond
 * UK_GUARD_VOLUME_DRIFT, or whose wave rose above the wall top stops with one
 * line saying which, where (step, time, node or particle, quantity) and what
 * to change (docs/scenes.md, "When a run stops"). */
#ifndef UK_GUARD_H
#define UK_GUARD_H

#include <stddef.h>

#include "uk_roof_model.h"
#include "uk_scene.h"
#include "uk_surface.h"

/* The largest relative change of the liquid volume a run may show (1 %; the
 * nonlinear surface without correction drifts by 1e-5, docs/accuracy-nonlinear.md). */
#define UK_GUARD_VOLUME_DRIFT 0.01

typedef struct {
    const char *file;  /* the scene, for messages */
    double wall_top;   /* m above the still level: tank.height - tank.liquid_depth */
    double volume0;    /* m^3, the first record's (0 before it) */
} uk_guard;

void uk_guard_init(uk_guard *g, const uk_scene *scene);

/* The liquid's fields of the record at step/t (n nodes); the first call takes its volume as the reference. */
int uk_guard_liquid(uk_guard *g, const uk_surface_fields *f, size_t n, size_t step, double t);

/* The roof's state at step/t: positions and velocities finite. */
int uk_guard_roof(const uk_guard *g, const uk_roof_model *roof, size_t step, double t);

#endif
