/* uk_mel — the free liquid surface without a roof, fully nonlinear
 * (mixed Eulerian-Lagrangian, MEL).  API mirrors uk_surface.h.
 *
 * Tank frame, potential flow, p = 0 on the free surface, dphi/dn = 0 on the
 * walls and the bottom.  The surface BEM nodes move with the liquid:
 *   Dx/Dt   = grad phi
 *   Dphi/Dt = 1/2 |grad phi|^2 - (g + a_z) z - a_x x - a_y y - mu phi
 * grad phi = tangential gradient (quadratic least-squares fit of phi in the
 * tangent plane over the node's two rings of surface neighbours) + q n.
 * Contact-line nodes slide on the wall: the wall-normal part of their
 * velocity is removed (Dphi/Dt then follows the node: v.grad phi -
 * 1/2|grad phi|^2 - ...), and cylinder/box contact nodes are put back onto
 * the analytic wall after each stage.  Wall nodes keep their height fraction
 * s between the bottom and the contact line at their angle:
 *   z = z_bottom + s (z_contact(theta) - z_bottom)
 * (vertical walls only: sloping walls are refused with UK_ERR_NOTIMPL).
 * Time integration: classical RK4; every stage moves the mesh, re-assembles
 * and re-factors the BEM system (uk_bem_plan_update) and solves once.
 * Against the sawtooth instability, every `smoothing_interval` steps the
 * node positions (along the surface normal) and phi are relaxed with
 * strength s towards a quadratic least-squares fit over the two-ring
 * stencil (reproduces quadratics, so smooth waves are barely touched).
 * Volume: the BEM flux error (sum q w ~ 1e-4 of sum |q| w) lets the mesh volume
 * drift by ~1e-5; with volume_correction the surface is shifted back by a
 * uniform dz after each step (the applied total is reported).
 * See docs/accuracy-nonlinear.md for the scheme choices and measurements.
 */
#ifndef UK_MEL_H
#define UK_MEL_H

#include <stddef.h>

#include "uk_ckpt.h"
#include "uk_excite.h"
#include "uk_mesh.h"
#include "uk_types.h"
#include "uk_surface.h"

typedef struct uk_mel uk_mel;

/* Scheme settings (the scene's `nonlinear:` section, docs/scenes.md). */
typedef struct {
    int smoothing_interval;    /* steps between smoothings; 0 = never (default 10) */
    double smoothing_strength; /* 0..1, relaxation towards the fit (default 0.1) */
    int volume_correction;     /* 1: after each step shift the surface by a uniform dz so that the
                                * mesh volume stays at its initial value (default 1) */
} uk_mel_options;

void uk_mel_options_default(uk_mel_options *opt);

/* Diagnostics of the current state (uk_mel_diagnostics_get). */
typedef struct {
    double volume;          /* m^3, enclosed by the moved mesh (divergence theorem) */
    double volume0;         /* m^3, at creation */
    double volume_correction; /* m^3, sum of the corrections applied: minus the uncorrected drift */
    double flux;            /* m^3/s, sum q w over the surface at the last solve */
    double flux_scale;      /* m^3/s, sum |q| w, for a relative figure */
    double min_angle_deg;   /* smallest interior angle of a surface triangle */
    double min_normal_z;    /* smallest z component of a surface triangle's unit normal (> 0: not folded) */
    double max_abs_eta;     /* m, largest |z| of a surface node */
    size_t smoothings;      /* smoothing passes so far */
    size_t steps;           /* steps so far */
} uk_mel_diagnostics;

/* Build the nonlinear problem for the liquid p on a private copy of `mesh`
 * (tags wall, bottom, surface): assemble and factor the BEM system.  Rest:
 * phi = 0, flat surface.  opt may be NULL (defaults). */
int uk_mel_create(const uk_liquid_params *p, const uk_mesh *mesh, const uk_mel_options *opt, uk_mel **out);
void uk_mel_destroy(uk_mel **m);

/* Set the initial elevation: each surface node at its still (x, y) is
 * raised to z = eta(x, y) (m), phi = 0; wall nodes follow.  For free decay. */
int uk_mel_set_elevation(uk_mel *m, double (*eta)(double x, double y, void *ctx), void *ctx);

/* Advance from t to t + dt (s) under the base acceleration ex.  No allocation.
 * UK_ERR_NUMERIC when the state becomes non-finite or a surface triangle folds. */
int uk_mel_step(uk_mel *m, double t, double dt, const uk_excite *ex);

/* Fields on all mesh nodes at time t (moved positions, phi, q, eta = z on the
 * surface, pressure from a second BVP for phi_t, velocity, energy, volume). */
int uk_mel_fields_at(uk_mel *m, double t, const uk_excite *ex, uk_surface_fields *out);

/* Surface nodes: count, elevation z [n] (m). */
size_t uk_mel_count(const uk_mel *m);
const double *uk_mel_elevation(const uk_mel *m);

/* Contact-line elevation (m) at polar angle theta (rad), interpolated
 * linearly in angle between contact-line nodes: the wall probe. */
double uk_mel_wall_elevation(const uk_mel *m, double theta);

/* RK4 stability limit estimate at the current geometry, s:
 * dt_max = 2 sqrt(2) / omega_max, omega_max^2 = (g + a_z) lambda_max of the
 * discrete Dirichlet-to-Neumann map (power iteration, ~40 BEM solves). */
int uk_mel_stable_dt(uk_mel *m, double a_z, double *dt_max);

int uk_mel_diagnostics_get(const uk_mel *m, uk_mel_diagnostics *d);
const uk_surface_counters *uk_mel_counters_get(const uk_mel *m);

/* Save or restore (uk_ckpt.h) the state a step reads: node positions, phi,
 * the step and smoothing counts, the volume correction, the counters (the
 * BEM system is assembled again from the positions at each stage). */
int uk_mel_checkpoint(uk_mel *m, uk_ckpt *c);

#endif
