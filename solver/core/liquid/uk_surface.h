/* uk_surface — the free liquid surface without a roof: state, time stepping
 * and the derived fields (pressure, velocity, energy, volume).
 *
 * Tank frame.  Walls and bottom: dphi/dn = 0.  Free surface (p = 0), linear
 * mode (geometry fixed at z = 0; the matrix is factored once):
 *   d(eta)/dt = dphi/dn                 (kinematic)
 *   d(phi)/dt = -(g + a_z) eta - a_x x - a_y y - mu phi   (dynamic, seed eq. 20)
 * advanced by classical RK4.  The BEM solution is linear in the surface
 * potential: it is tabulated once (one back-substitution per surface node,
 * the "response matrix"), so each RK4 stage is one matrix-vector product.  The
 * state lives on the surface BEM nodes (Dirichlet copies, contact line included).
 */
#ifndef UK_SURFACE_H
#define UK_SURFACE_H

#include <stddef.h>

#include "uk_ckpt.h"
#include "uk_excite.h"
#include "uk_mesh.h"
#include "uk_types.h"

typedef struct uk_surface uk_surface;

/* Counters for the run summary. */
typedef struct {
    size_t factorizations; /* LU factorisations of the BEM system */
    size_t solves;         /* back-substitutions */
    size_t products;       /* matrix-vector products with the response matrix (linear mode) */
    double assembly_s, factor_s; /* wall time of assembly and factorisation, s */
} uk_surface_counters;

/* Fields on the mesh nodes at one time (arrays owned by the surface object,
 * valid until the next call). */
typedef struct {
    const double *nodes;    /* [N][3] m, current node positions */
    const double *phi;      /* [N] m^2/s */
    const double *q;        /* [N] m/s */
    const double *eta;      /* [N] m */
    const double *pressure; /* [N] Pa */
    const double *velocity; /* [N][3] m/s */
    double energy[3];       /* J: kinetic, potential, total */
    double volume;          /* m^3 */
} uk_surface_fields;

/* Build the free-surface problem on `mesh` (tags wall, bottom, surface) for
 * the liquid p (gravity, density, damping): assemble and factor the BEM
 * system.  The surface starts at rest (phi = 0, eta = 0). */
int uk_surface_create(const uk_liquid_params *p, const uk_mesh *mesh, uk_surface **out);
void uk_surface_destroy(uk_surface **s);

/* Set the initial elevation eta(x, y) (m) at rest; for free-decay studies. */
int uk_surface_set_elevation(uk_surface *s, double (*eta)(double x, double y, void *ctx), void *ctx);

/* Advance from time t to t + dt (s) under the base acceleration ex.  No allocation. */
int uk_surface_step(uk_surface *s, double t, double dt, const uk_excite *ex);

/* Fields at time t (s).  Solves one more BVP for dphi/dt (pressure). */
int uk_surface_fields_at(uk_surface *s, double t, const uk_excite *ex, uk_surface_fields *out);

/* Largest stable RK4 step of the linear surface, s: 2 sqrt(2) / omega_max with
 * omega_max^2 = g lambda_max of the Dirichlet-to-Neumann map.  Call before
 * stepping (it uses the stage buffers). */
int uk_surface_stable_dt(uk_surface *s, double *dt_max);

/* The lowest sloshing frequencies of the discrete linear surface: omega_k =
 * sqrt(g lambda_k) for the eigenvalues lambda_k of the Dirichlet-to-Neumann
 * map on the surface nodes (eta' = D phi, phi' = -g eta), ascending, the zero
 * eigenvalue of a constant potential left out.  Up to max of them into
 * omega [max] (rad/s), their count into *n.  Works on a copy of the map (ns^2
 * doubles); for post-processing.  Eigenvalues are taken by their real
 * parts; UK_ERR_NUMERIC when one of the reported is negative or complex
 * beyond 1e-3 of its real part (an unstable discrete surface). */
int uk_surface_frequencies(const uk_surface *s, size_t max, double *omega, size_t *n);

/* The same with a mass areal_mass [ns] (kg/m^2, >= 0, in the order of
 * uk_surface_positions) riding on the surface nodes without stiffness (a limp
 * membrane: a floating roof's mass, not its bending): the eigenvalues of
 * (I + (m/rho) D)^-1 D.  areal_mass NULL: uk_surface_frequencies. */
int uk_surface_frequencies_loaded(const uk_surface *s, const double *areal_mass, size_t max, double *omega,
                                  size_t *n);

/* Surface nodes (BEM Dirichlet copies) and their state, for tests. */
size_t uk_surface_count(const uk_surface *s);
const double *uk_surface_positions(const uk_surface *s); /* [n][3] still positions */
const double *uk_surface_elevation(const uk_surface *s); /* [n] m */

const uk_surface_counters *uk_surface_counters_get(const uk_surface *s);

/* Save or restore (uk_ckpt.h) what a step reads: eta, phi and the counters
 * (the rest is set up once from the mesh, or scratch within a step). */
int uk_surface_checkpoint(uk_surface *s, uk_ckpt *c);

#endif
