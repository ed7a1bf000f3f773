/* uk_liquid — a liquid model behind one ops table: what the coupler and the
 * record writer need of a liquid without a roof on it, whatever model stands
 * behind it (the linear free surface uk_surface, the nonlinear MEL surface
 * uk_mel).  The liquid that carries a roof is the added-mass coupler's
 * (uk_couple.h); the hydrostatic stand-in has no BEM and lives in the roof's
 * buoyancy (uk_coupler.h).
 */
#ifndef UK_LIQUID_H
#define UK_LIQUID_H

#include <stddef.h>

#include "uk_excite.h"
#include "uk_mel.h"
#include "uk_surface.h"

typedef struct {
    const char *name; /* "linear" or "nonlinear (MEL)" */
    /* Advance from t to t + dt (s) under the base acceleration ex. */
    int (*step)(void *impl, double t, double dt, const uk_excite *ex);
    /* Fields on the mesh nodes at time t (arrays owned by the model). */
    int (*fields_at)(void *impl, double t, const uk_excite *ex, uk_surface_fields *out);
    /* Largest stable step of the time integration at rest, s. */
    int (*stable_dt)(void *impl, double *dt_max);
    size_t (*surface_count)(const void *impl);
    const double *(*surface_elevation)(const void *impl); /* [n] m */
    const uk_surface_counters *(*counters)(const void *impl);
    void (*destroy)(void *impl);
    /* Save or restore the state a step reads (uk_ckpt.h); NULL: the model
     * cannot be checkpointed (yet). */
    int (*checkpoint)(void *impl, uk_ckpt *c);
} uk_liquid_ops;

typedef struct uk_liquid {
    const uk_liquid_ops *ops;
    void *impl;
} uk_liquid;

/* Wrap a linear surface or a nonlinear one (taken: destroyed with the liquid). */
int uk_liquid_linear(uk_surface *surface, uk_liquid **out);
int uk_liquid_nonlinear(uk_mel *mel, uk_liquid **out);
void uk_liquid_destroy(uk_liquid **liquid);

/* Largest |eta| over the free-surface nodes now, m. */
double uk_liquid_max_abs_eta(const uk_liquid *liquid);

#endif
