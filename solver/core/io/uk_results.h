/* uk_results — the time series of a results file: one table (name, shape,
 * unit, description, which runs write it), the contract between ukiyane-solve
 * (writer) and ukiyane-post (reader).  Storage is uk_h5io's results file:
 * /results/<name> float64 [T, ...] (the fields float32 with output.precision:
 * float32) with /results/time [T] in s; the initial
 * case (/mesh, /roof, /scene) and the roof's pore springs (/roof/bonds) are in
 * the same file.  Counts: N = mesh nodes, P = roof particles, B = pore springs.
 * docs/formats.md has the table as a user reads it.
 */
#ifndef UK_RESULTS_H
#define UK_RESULTS_H

#include <stddef.h>

#include "uk_h5io.h"

/* Liquid (every scene with fluid: bem) */
#define UK_RESULTS_NODES "nodes"           /* [N,3] m, boundary node positions (surface nodes moved); not in linear liquid runs (below) */
#define UK_RESULTS_PHI "phi"               /* [N] m^2/s, velocity potential (tank frame) */
#define UK_RESULTS_Q "q"                   /* [N] m/s, dphi/dn (outward); at multiple nodes the surface copy's */
#define UK_RESULTS_ETA "eta"               /* [N] m, elevation above the still level (surface and roof nodes; 0 elsewhere) */
/* [N] Pa, the gauge pressure minus the still liquid's hydrostatic part: p + rho g z */
#define UK_RESULTS_PRESSURE_DYNAMIC "pressure_dynamic"
#define UK_RESULTS_VELOCITY "velocity"     /* [N,3] m/s, grad(phi) (tank frame); not in linear runs (below) */
/* Written by format versions 1 and 2 instead of pressure_dynamic, read by uk_results_read_pressure. */
#define UK_RESULTS_PRESSURE "pressure"     /* [N] Pa, gauge pressure (hydrostatic included) */
#define UK_RESULTS_ENERGY "energy"         /* [3] J: kinetic, potential, total (of the roof in a roof-only run) */
#define UK_RESULTS_VOLUME "volume"         /* [] m^3, liquid volume */

/* Every scene */
#define UK_RESULTS_ACCELERATION "acceleration" /* [3] m/s^2, base acceleration a(t) */

/* Roof (scenes with a roof) */
#define UK_RESULTS_ROOF_POSITIONS "roof_positions"   /* [P,3] m */
#define UK_RESULTS_ROOF_VELOCITIES "roof_velocities" /* [P,3] m/s */
#define UK_RESULTS_ROOF_ROTATIONS "roof_rotations"   /* [P,3] rad, rotation vector */
#define UK_RESULTS_ROOF_FORCES "roof_forces"         /* [P,3] N, total force on each particle */
#define UK_RESULTS_BOND_FORCES "bond_forces"         /* [B] N, normal force of each pore spring (tension > 0) */
#define UK_RESULTS_SEAL_FORCE "seal_force"           /* [] N, magnitude of the net rim-seal force on the roof (0: no seal) */
#define UK_RESULTS_SEAL_FORCE_MAX "seal_force_max"   /* [] N, largest rim-seal force on one particle */
#define UK_RESULTS_WALL_CONTACTS "wall_contacts"     /* [] 1, particles touching a wall (side walls, bottom) */
#define UK_RESULTS_WALL_FORCE_MAX "wall_force_max"   /* [] N, largest force of one particle-wall contact */
#define UK_RESULTS_ROOF_MONITOR "roof_monitor"       /* [9] the linear roof's validity monitor so far (uk_results_monitor) */

/* The entries of a roof_monitor record: what the linear roof's monitor has
 * found up to it (every entry 0 but HELD = -1 for a roof without a monitor,
 * the EDEM's). */
enum {
    UK_MONITOR_HELD,       /* 1 while every check passed, 0 after the first violation, -1 no monitor */
    UK_MONITOR_T,          /* s, time of the first violation (-1: none) */
    UK_MONITOR_WHAT,       /* its check: 0 none, 1 rim gap closed, 2 bond strain, 3 roof rotation */
    UK_MONITOR_PARTICLE,   /* its particle (a bond's first particle) */
    UK_MONITOR_VALUE,      /* its quantity: clearance (m), strain, rotation (rad) */
    UK_MONITOR_LIMIT,      /* the quantity's limit */
    UK_MONITOR_GAP_MIN,    /* m, smallest roof-wall clearance so far */
    UK_MONITOR_STRAIN_MAX, /* largest bond strain so far */
    UK_MONITOR_ROTATION_MAX, /* rad, largest rotation of the roof as a whole so far */
    UK_MONITOR_COUNT
};
/* The checks' names by UK_MONITOR_WHAT code (the monitor's own words). */
const char *uk_results_monitor_what(int code);

/* The kinds of run; a series row says which of them write it (bit mask). */
typedef enum {
    UK_RESULTS_RUN_LIQUID = 1,  /* fluid: bem, no roof */
    UK_RESULTS_RUN_COUPLED = 2, /* fluid: bem with a roof */
    UK_RESULTS_RUN_ROOF = 4     /* fluid: hydrostatic: the roof alone on the stand-in */
} uk_results_run;

/* Every series, in the order uk_results_series lists them. */
typedef enum {
    UK_RESULTS_ID_NODES,
    UK_RESULTS_ID_PHI,
    UK_RESULTS_ID_Q,
    UK_RESULTS_ID_ETA,
    UK_RESULTS_ID_PRESSURE_DYNAMIC,
    UK_RESULTS_ID_VELOCITY,
    UK_RESULTS_ID_ENERGY,
    UK_RESULTS_ID_VOLUME,
    UK_RESULTS_ID_ACCELERATION,
    UK_RESULTS_ID_ROOF_POSITIONS,
    UK_RESULTS_ID_ROOF_VELOCITIES,
    UK_RESULTS_ID_ROOF_ROTATIONS,
    UK_RESULTS_ID_ROOF_FORCES,
    UK_RESULTS_ID_BOND_FORCES,
    UK_RESULTS_ID_SEAL_FORCE,
    UK_RESULTS_ID_SEAL_FORCE_MAX,
    UK_RESULTS_ID_WALL_CONTACTS,
    UK_RESULTS_ID_WALL_FORCE_MAX,
    UK_RESULTS_ID_ROOF_MONITOR,
    UK_RESULTS_ID_COUNT
} uk_results_id;

/* Per-record extents that are a count of the run (negative, so never a size). */
enum { UK_RESULTS_DIM_N = -1, UK_RESULTS_DIM_P = -2, UK_RESULTS_DIM_B = -3 };

/* One row of the table. */
typedef struct {
    const char *name;
    int rank;                     /* per-record rank, 0..UK_H5IO_MAX_RANK */
    int dims[UK_H5IO_MAX_RANK];   /* > 0: that many; UK_RESULTS_DIM_*: the run's N, P or B */
    const char *unit;
    const char *description;      /* attribute "description" */
    const char *roof_description; /* description in the roof-only run when the meaning differs, else NULL */
    unsigned runs;                /* UK_RESULTS_RUN_* bits of the runs that write it */
} uk_results_entry;

/* Row of the series called `name`, or NULL for a name not in the table. */
const uk_results_entry *uk_results_find(const char *name);

/* The series a run of kind `run` writes, for its counts N, P, B, into
 * out[0..*n-1] (out holds UK_RESULTS_ID_COUNT) in table order: a run's
 * records list their data in this order.  Names, units and descriptions point
 * into the table.  UK_ERR_INPUT for an unknown kind of run. */
int uk_results_series(uk_results_run run, size_t N, size_t P, size_t B, uk_h5io_series *out, size_t *n);

/* "N = mesh nodes" etc.: what a UK_RESULTS_DIM_* extent counts ("" for a fixed extent). */
const char *uk_results_dim_meaning(int dim);

/* ---- the node positions and velocities of a record ----
 * A linear liquid run without a roof moves its nodes only by eta, along z
 * (the display of the free surface; the geometry the BEM solves on is
 * fixed): its results file has no `nodes` series, and a record's positions
 * are /mesh/nodes with z + eta.  Nor has it `velocity`: a record's velocity
 * is uk_results_velocity_from_fields of its phi and q on /mesh.  Every other
 * liquid run writes both series (its nodes move; the nonlinear surface's
 * velocity comes from its own surface fits). */

/* nodes[N][3] = mesh nodes with z + eta[n]: the positions a file without `nodes` stands for. */
void uk_results_nodes_from_eta(const uk_mesh *mesh, const double *eta, double *nodes);

/* 1 when the file gives node positions: a `nodes` series, or `eta` (the positions from the mesh). */
int uk_results_has_nodes(const uk_h5io_reader *rd);

/* The positions of record k into nodes[3 * mesh->n_nodes] (m): the `nodes`
 * series, or (no such series) `mesh` (the file's /mesh) with z + eta.
 * UK_ERR_INPUT when the file has neither. */
int uk_results_read_nodes(const uk_h5io_reader *rd, const uk_mesh *mesh, size_t k, double *nodes);

/* vel[N][3] (m/s) from the mesh-node phi and q of a linear run without a roof
 * on its fixed mesh: the solver's velocity (uk_velocity_nodal) with the BEM
 * copies' values read back from the nodes (copies share phi; q is the free
 * surface's on surface triangles and 0 on the fixed walls and bottom).
 * wsum[N] is workspace. */
void uk_results_velocity_from_fields(const uk_mesh *mesh, const double *phi, const double *q, double *vel,
                                     double *wsum);

/* 1 when the file gives velocities: a `velocity` series, or phi and q (the velocity derived). */
int uk_results_has_velocity(const uk_h5io_reader *rd);

/* The velocity of record k into vel[3 * mesh->n_nodes] (m/s): the `velocity`
 * series, or (no such series) uk_results_velocity_from_fields of the record's
 * phi and q on `mesh` (the file's /mesh); work holds 3 * mesh->n_nodes.
 * UK_ERR_INPUT when the file has neither. */
int uk_results_read_velocity(const uk_h5io_reader *rd, const uk_mesh *mesh, size_t k, double *vel, double *work);

/* ---- the pressure of a record ----
 * Files store the dynamic pressure p_dyn = p + rho g z (z of the record's
 * node positions; rho and g those of the scene, /scene/text); the gauge
 * pressure p (hydrostatic included) is p_dyn - rho g z.  Files of format
 * versions 1 and 2 store p (`pressure`) instead; these read both kinds. */

/* p_dyn[i] = p[i] + rho g z_i for n nodes at nodes[n][3] (Pa). */
void uk_results_pressure_dynamic(size_t n, const double *nodes, const double *p, double rho, double g, double *p_dyn);

/* p[i] = p_dyn[i] - rho g z_i: the inverse of uk_results_pressure_dynamic (to round-off). */
void uk_results_pressure_total(size_t n, const double *nodes, const double *p_dyn, double rho, double g, double *p);

/* 1 when the file gives pressures (`pressure_dynamic`, or `pressure` of an older file). */
int uk_results_has_pressure(const uk_h5io_reader *rd);

/* The series a record's pressure is read from: pressure_dynamic, or an older file's pressure. */
const char *uk_results_pressure_series(const uk_h5io_reader *rd);

/* Record k's dynamic pressure into out[N] (dynamic = 1) or its gauge
 * pressure with the hydrostatic part (dynamic = 0), Pa, whichever the file
 * stores; N = mesh->n_nodes (the file's /mesh), nodes[N][3] the record's node
 * positions (uk_results_read_nodes), rho and g the scene's (kg/m^3, m/s^2). */
int uk_results_read_pressure(const uk_h5io_reader *rd, const uk_mesh *mesh, size_t k, const double *nodes,
                             double rho, double g, int dynamic, double *out);

#endif
