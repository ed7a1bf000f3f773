/* uk_couple — the coupled liquid-roof step: BEM liquid and EDEM roof acting
 * on each other (docs/coupling.md).  free_surface: linear (below): geometry
 * fixed.  free_surface: nonlinear (docs/coupling.md section 7): Lagrangian
 * rim-gap nodes, roof nodes following the roof by the marker interpolation of
 * the particle displacements, the BEM re-assembled and the tables and the
 * added mass below rebuilt every liquid step; pressure with 1/2|grad phi|^2.
 *
 * Liquid (tank frame, linear): free rim-gap surface (tag surface, Dirichlet)
 *   d(eta)/dt = dphi/dn,  d(phi)/dt = -(g + a_z) eta - a_x x - a_y y - mu phi;
 * wetted roof (tag roof: bottom at z = -draft and vertical edge, Neumann)
 *   dphi/dn = n . u,  u = marker-particle interpolation (Rider & Kothe 1995)
 *   of the bottom-layer particle velocities to the node.
 * The BEM solution is linear in (phi on the surface, q on the roof): both
 * response tables are computed once with the factored matrix.
 *
 * Pressure on the roof: p = rho (g + a_z)(draft - zeta) + p_d.  The
 * hydrostatic part is the EDEM buoyancy on the bottom particles (their own
 * heave zeta), so the packed roof is in equilibrium at t = 0 to round-off; the
 * dynamic part p_d = -rho (dphi/dt + mu phi + a_x x + a_y y) at the roof nodes
 * goes to each bottom particle by barycentric interpolation in the triangle
 * under it (seed eq. 21) times its wetted-area share, along the triangle
 * normal; the roof edge's nodal forces go to the particles by the transposed
 * interpolation weights.
 *
 * Coupling: implicit (default) solves the roof-node normal accelerations and
 * dphi/dt together at every roof force evaluation (the second BVP, tabulated:
 * added-mass operator, one small LU factored at setup); explicit uses the
 * previous evaluation's accelerations in dphi/dt (the seed's staggered loop,
 * unstable when the added mass exceeds the roof's mass).  A roof covering the
 * whole surface (rim gap 0) adds the volume constraint; its multiplier is
 * the mean pressure.  Multi-rate: the roof sub-cycles at its own step inside
 * each liquid step (predictor-corrector on the liquid, docs/coupling.md).
 *
 * SI units.  No allocation inside uk_couple_step / uk_couple_fields_at.
 */
#ifndef UK_COUPLE_H
#define UK_COUPLE_H

#include <stddef.h>

#include "uk_ckpt.h"
#include "uk_excite.h"
#include "uk_mesh.h"
#include "uk_roof.h"
#include "uk_mel.h"
#include "uk_roof_model.h"
#include "uk_surface.h"
#include "uk_types.h"

typedef struct uk_couple uk_couple;

typedef struct {
    uk_coupling scheme;    /* implicit (default) or explicit */
    uk_surface_mode surface; /* linear (default): geometry fixed; nonlinear: Lagrangian rim gap */
    uk_mel_options nonlinear; /* the nonlinear mode's smoothing and volume correction */
    double roof_dt;        /* s, roof sub-step upper bound (0 = safety x dt_crit) */
    double dt_safety;      /* -, fraction of the EDEM stability limit when roof_dt is 0 (default 0.5) */
    int wall_contact;      /* 1 (default): roof-wall element springs (EDEM walls); 0: no walls */
    int settle;            /* 1 (default): a roof not in static balance column by column (pontoon
                              heavier than deck) is first settled on its hydrostatic support */
    double settle_time;    /* s, longest settling (default 20 s of roof time) */
} uk_couple_options;

/* Roof sub-steps per liquid step dt with sub-steps of at most roof_dt_max:
 * the one rule the plan prints and the step uses (even when more than one
 * and `even`: the nonlinear mode samples the roof at mid-step). */
size_t uk_couple_substeps(double dt, double roof_dt_max, int even);

/* Defaults: implicit, linear surface, half the roof's stability limit,
 * walls, settling. */
void uk_couple_options_default(uk_couple_options *opt);

/* Counters for the run summary and the benchmarks. */
typedef struct {
    size_t factorizations;  /* BEM LU factorisations */
    size_t solves;          /* BEM back-substitutions (tabulation) */
    size_t liquid_steps;    /* uk_couple_step calls */
    size_t roof_steps;      /* EDEM sub-steps */
    size_t evaluations;     /* roof force evaluations (each one added-mass solve) */
    double assembly_s, factor_s, tabulate_s; /* s, setup wall times */
    double roof_dt;         /* s, last roof sub-step */
    double dt_crit;         /* s, EDEM stability limit */
    double settle_s;        /* s of roof time spent settling (0 = none needed) */
    double max_residual;    /* N, largest static force imbalance on a particle at t = 0 */
    double volume_correction; /* m^3, nonlinear mode: sum of the rim-gap volume corrections (minus the raw drift) */
    size_t smoothings;      /* nonlinear mode: smoothing passes */
} uk_couple_counters;

/* Build the coupled problem for the liquid p on mesh (tags wall, bottom,
 * surface, roof: the mesher's roof cut) + packed roof, with `model` the
 * roof's model built for it (taken: destroyed with the coupler, also on
 * failure; its particles are the packed roof's, its buoyancy the liquid's
 * hydrostatic part).  opt may be NULL (defaults).  Starts at rest in static
 * equilibrium (the model's equilibrate). */
int uk_couple_create(const uk_liquid_params *p, const uk_mesh *mesh, const uk_roof *roof, uk_roof_model *model,
                     const uk_couple_options *opt, uk_couple **out);
void uk_couple_destroy(uk_couple **c);

/* Advance from t to t + dt (s, the liquid step) under the base acceleration
 * ex; the roof sub-cycles inside.  No allocation. */
int uk_couple_step(uk_couple *c, double t, double dt, const uk_excite *ex);

/* Liquid fields on the mesh nodes at time t (arrays owned by c, valid until
 * the next call): nodes moved (surface by eta, roof nodes by the roof's
 * normal displacement), phi, q, eta (surface elevation; roof nodes: their
 * displacement along z), gauge pressure (hydrostatic included), velocity,
 * liquid energy (kinetic, surface potential, sum) and volume. */
int uk_couple_fields_at(uk_couple *c, double t, const uk_excite *ex, uk_surface_fields *out);
/* (Nonlinear mode: nodes are the moved mesh, eta is the surface z and the
 * roof nodes' z displacement, the potential energy rho g (int z dV - at rest),
 * the volume the moved mesh's.) */

/* Set the roof particles' velocities [P][3] (m/s), for free-vibration
 * studies (the liquid stays as it is). */
int uk_couple_set_roof_velocities(uk_couple *c, const double *v);

/* The roof. */
const uk_roof_model *uk_couple_roof_model(const uk_couple *c);
size_t uk_couple_roof_count(const uk_couple *c);
const double *uk_couple_roof_positions(const uk_couple *c);  /* [P][3] m */
/* [P][3] N: total force on each particle at the last evaluation (internal,
 * loads, buoyancy, liquid; without the base-excitation body force). */
const double *uk_couple_roof_forces(const uk_couple *c);
size_t uk_couple_bond_count(const uk_couple *c);
/* Normal force of every pore spring (N, tension > 0) into out[B]. */
int uk_couple_bond_forces(const uk_couple *c, double *out);

/* Free-surface (rim gap) nodes: count, elevation [n] (m). */
size_t uk_couple_surface_count(const uk_couple *c);
const double *uk_couple_surface_elevation(const uk_couple *c);
/* Wetted roof BEM nodes. */
size_t uk_couple_roof_node_count(const uk_couple *c);

/* Largest eigenvalue modulus estimate of M^-1 M_a (roof-node added mass over
 * bottom-particle mass along the normals), by power iteration; the explicit
 * scheme needs it below 1. */
double uk_couple_added_mass_ratio(uk_couple *c);

const uk_couple_counters *uk_couple_counters_get(const uk_couple *c);

/* Save or restore (uk_ckpt.h) the state of the coupled problem and of its
 * roof model (uk_couple_checkpoint.c); UK_ERR_NOTIMPL for the nonlinear mode
 * and a roof model without a checkpoint. */
int uk_couple_checkpoint(uk_couple *c, uk_ckpt *k);

#endif
