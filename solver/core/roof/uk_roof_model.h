/* uk_roof_model — a roof behind one ops table: what the coupler and the
 * record writer need of a roof, whatever model stands behind it (the EDEM
 * particles today; room for a linearised modal roof).
 *
 * The state is a set of rigid bodies (particles): positions, velocities,
 * rotation vectors, masses, and the forces of the model at its last state.
 * Bonds are the model's internal springs, reported by their normal force
 * (tension > 0).  Frame: the tank frame, z up, z = 0 the still level.  SI units.
 */
#ifndef UK_ROOF_MODEL_H
#define UK_ROOF_MODEL_H

#include <stddef.h>
#include <stdint.h>

#include "uk_ckpt.h"
#include "uk_roof.h"

typedef struct uk_roof_model uk_roof_model;

/* State-dependent caller forces (the liquid's pressure): called after each
 * force evaluation of the model with the base acceleration; fills
 * external_forces [n][3] (N) for what follows of the step. */
typedef int (*uk_roof_force_fn)(void *ctx, const uk_roof_model *roof, const double accel_base[3],
                                double *external_forces);

/* How the roof was brought to rest at t = 0 (uk_roof_model_equilibrate). */
typedef struct {
    double max_residual; /* N, largest static force imbalance on a particle before settling */
    double settle_s;     /* s of roof time spent settling (0 = none needed) */
} uk_roof_equilibrium;

/* The roof's rim seal and wall contacts (uk_roof_ops.contacts): now (the
 * last force evaluation) and since the last contacts_reset, over every
 * force evaluation of the model (not only the records). */
typedef struct {
    int seal;             /* 1 when the roof has a rim seal */
    double seal_net;      /* N, magnitude of the net seal force on the roof now */
    double seal_max;      /* N, largest seal force on one particle now */
    size_t wall_touching; /* particles touching a wall now (side walls and bottom) */
    double wall_max;      /* N, largest force of one particle-wall contact now */
    double seal_net_peak, seal_net_peak_t; /* N, s: largest net seal force and when */
    double seal_max_peak, seal_max_peak_t; /* N, s: largest seal force on one particle and when */
    size_t wall_events;   /* particle-wall contacts made since the reset */
    double wall_peak, wall_peak_t;         /* N, s: largest particle-wall contact force and when */
    size_t wall_touching_peak;             /* most particles touching a wall at once */
} uk_roof_contacts;

/* What the linear roof's validity monitor found (uk_roof_ops.validity). */
typedef struct {
    int checked;          /* 1 when the model has a monitor (the linear roof) */
    int held;             /* 1 while every check passed */
    size_t records;       /* states checked (one per record) */
    double t;             /* s, time of the first violation (held = 0) */
    size_t particle;      /* the particle (or a bond's first particle) of the first violation */
    const char *what;     /* "rim gap closed", "bond strain", "roof rotation" */
    double value, limit;  /* the quantity and its limit (m, -, rad) */
    double gap_min;       /* m, smallest roof-wall clearance seen */
    double gap_closed_t;  /* s, when a particle first touched a wall (< 0: never), whatever failed first */
    double strain_max;    /* -, largest bond strain seen */
    double rotation_max;  /* rad, largest rotation of the roof as a whole (mass-weighted mean) seen */
} uk_roof_validity;

typedef struct {
    const char *name; /* for the plan: "EDEM", "linear" */
    size_t (*count)(const void *impl);
    double (*time)(const void *impl); /* s, sum of the steps taken */
    const double *(*masses)(const void *impl);     /* [n] kg */
    const double *(*positions)(const void *impl);  /* [n][3] m */
    const double *(*velocities)(const void *impl); /* [n][3] m/s */
    const double *(*rotations)(const void *impl);  /* [n][3] rad */
    const double *(*forces)(const void *impl);     /* [n][3] N, internal + loads at the last state */
    /* Advance by dt under base acceleration a (m/s^2).  fn == NULL:
     * external_forces [n][3] (N, may be NULL) held over the step.  Otherwise
     * external_forces is the caller's buffer, kept between steps and refreshed
     * by fn (also before the step when refresh != 0). */
    int (*step)(void *impl, double dt, const double a[3], double *external_forces, uk_roof_force_fn fn, void *ctx,
                const uk_roof_model *self, int refresh);
    int (*set_velocity)(void *impl, size_t i, const double v[3]);
    /* Make forces() valid at the current state (computes them if needed). */
    int (*refresh)(void *impl);
    /* Static balance on a hydrostatic support before the coupled start. */
    int (*equilibrate)(void *impl, const uk_roof *roof, double gravity, double liquid_density, double dt,
                       double t_max, int settle, uk_roof_equilibrium *report);
    size_t (*bond_count)(const void *impl);
    size_t (*broken_count)(const void *impl);
    void (*bond_forces)(const void *impl, double *out); /* [B] N, tension > 0, broken 0 */
    /* The bonds: particle pairs [B][2] and rest lengths [B] (m). */
    void (*bonds)(const void *impl, int32_t *pairs, double *rest_length);
    void (*energy)(const void *impl, double out[3]);    /* J: kinetic, potential, total */
    double (*critical_dt)(const void *impl);            /* s, stability limit of the explicit step */
    void (*contacts)(const void *impl, uk_roof_contacts *out);
    /* Start the contact tallies at the current state (times from here on;
     * contacts already made are not events). */
    int (*contacts_reset)(void *impl);
    /* Translational accelerations [n][3] (m/s^2) of the particles under
     * forces f [n][3] (N) on their centres: a linear map, plus (state != 0)
     * the model's own accelerations at its last evaluation (internal forces
     * and loads, no base excitation).  EDEM: (state forces + f) / m; the
     * linear roof: through its modes.  The coupler's added mass uses it. */
    void (*accelerations)(const void *impl, const double *f, int state, double *a);
    /* The translational rows of the mass-normalised modes Phi_t ([modes]
     * columns of [n][3], column-major) when accelerations is Phi_t Phi_t^T f
     * (the linear roof), so the coupler builds its added-mass operator by
     * products with them; NULL otherwise (may be NULL). */
    const double *(*basis)(const void *impl, size_t *modes);
    /* Before a record (may be NULL): the output state of the model at the
     * current time (the linear roof adds its static correction, recovers
     * bond forces and runs its validity monitor). */
    int (*recover)(void *impl);
    /* The validity monitor's findings (may be NULL: nothing is checked). */
    void (*validity)(const void *impl, uk_roof_validity *out);
    /* Save or restore everything a step or a record reads (uk_ckpt.h); NULL:
     * the model cannot be checkpointed (yet). */
    int (*checkpoint)(void *impl, uk_ckpt *c);
    void (*destroy)(void *impl);
} uk_roof_ops;

struct uk_roof_model {
    const uk_roof_ops *ops;
    void *impl;
};

void uk_roof_model_destroy(uk_roof_model **roof);

/* Thin accessors (one line each: the ops table is the contract). */
static inline size_t uk_roof_model_count(const uk_roof_model *r) { return r->ops->count(r->impl); }
static inline double uk_roof_model_time(const uk_roof_model *r) { return r->ops->time(r->impl); }
static inline const double *uk_roof_model_masses(const uk_roof_model *r) { return r->ops->masses(r->impl); }
static inline const double *uk_roof_model_positions(const uk_roof_model *r) { return r->ops->positions(r->impl); }
static inline const double *uk_roof_model_velocities(const uk_roof_model *r) { return r->ops->velocities(r->impl); }
static inline const double *uk_roof_model_rotations(const uk_roof_model *r) { return r->ops->rotations(r->impl); }
static inline const double *uk_roof_model_forces(const uk_roof_model *r) { return r->ops->forces(r->impl); }
static inline size_t uk_roof_model_bond_count(const uk_roof_model *r) { return r->ops->bond_count(r->impl); }

#endif
