/* uk_edem — the roof as bonded rigid spheres (extended distinct element method).
 *
 * Particles (position, velocity, rotation vector, angular velocity; sphere mass
 * m = 4 pi rho r^3/3 and inertia I = 8 pi rho r^5/15) are joined by
 *  - pore springs (bonds): set once at creation between neighbours whose gap is
 *    at most params.bond_gap; they keep their reference length and act in
 *    tension and compression: normal spring, shear spring (from the relative
 *    velocity at the contact point, rotation included), bending and twisting
 *    springs on the relative rotation, dashpots on each; optional breakage;
 *  - element springs: act only while two unbonded particles (or a particle and
 *    a wall) overlap: normal and shear springs, dashpots, Coulomb slider;
 *  - the rim seal (optional): springs, dashpots and a Coulomb slider between
 *    the rim particles and the wall, towards their rest positions.
 * Loads: gravity (-z), hydrostatic buoyancy on the bottom layer (the liquid
 * stand-in of `fluid: hydrostatic`), uniform deck pressure and point loads on
 * the top particles, base excitation as a body force -m a, and caller forces
 * (the coupling's per-particle fluid forces).
 *
 * Integration: velocity Verlet (kick-drift-kick), the symplectic variant of
 * the seed's eqs. 16-19 (docs/theory.md says why).  Spring constants come
 * from the material (E, nu, plate thickness) so that membrane stiffness and
 * bending stiffness D = E h^3 / 12(1 - nu^2) are those of the plate
 * (docs/theory.md, "EDEM calibration").
 *
 * Frame: the tank frame (walls at rest), z up, z = 0 the still liquid level.
 * SI units throughout.  No allocation inside uk_edem_step.
 */
#ifndef UK_EDEM_H
#define UK_EDEM_H

#include <stddef.h>
#include <stdint.h>

#include "uk_ckpt.h"
#include "uk_roof.h"
#include "uk_sparse.h"
#include "uk_types.h"

typedef struct uk_edem uk_edem;

typedef enum { UK_EDEM_WALL_PLANE = 0, UK_EDEM_WALL_CYLINDER = 1 } uk_edem_wall_type;

/* A rigid wall, at rest in the tank frame. */
typedef struct {
    uk_edem_wall_type type;
    double point[3];  /* plane: a point on it, m */
    double normal[3]; /* plane: normal pointing into the domain (normalised on create) */
    double radius;    /* cylinder: radius about the z axis, particles inside, m */
} uk_edem_wall;

#define UK_EDEM_MAX_WALLS 8

/* The rim seal between the roof's rim particles and the tank wall
 * (docs/theory.md, "Rim seal").  The footprint says which particles are on
 * the rim (those whose sphere reaches within one lattice spacing 2r of the
 * footprint edge) and each one's share of the rim length; per rim particle a
 * spring k_p = K share and a dashpot c_p = C share along the wall normal
 * towards its rest position, and a stick spring of the same k_p along the
 * wall, limited by a Coulomb slider at friction x |radial force|.  The seal
 * needs no wall: it acts towards the rest position whatever the walls. */
typedef enum {
    UK_EDEM_SEAL_NONE = 0, /* no seal */
    UK_EDEM_SEAL_DISK = 1, /* a disk footprint about the z axis: radial seal */
    UK_EDEM_SEAL_BOX = 2   /* a rectangle |x| <= hx, |y| <= hy: seal along the nearest side's normal */
} uk_edem_seal_shape;

typedef struct {
    uk_edem_seal_shape shape;
    double radius;    /* m, disk: the roof's outer radius (tank radius less the rim gap) */
    double hx, hy;    /* m, box: the roof's half sizes along x and y */
    double stiffness; /* N/m^2, K: radial spring per metre of rim */
    double damping;   /* N s/m^2, C: radial dashpot per metre of rim */
    double friction;  /* -, mu of the slider along the wall */
} uk_edem_seal;

/* Fix masks for uk_edem_fix (bit set = that component held at zero velocity). */
enum {
    UK_EDEM_FIX_X = 1, UK_EDEM_FIX_Y = 2, UK_EDEM_FIX_Z = 4,
    UK_EDEM_FIX_RX = 8, UK_EDEM_FIX_RY = 16, UK_EDEM_FIX_RZ = 32,
    UK_EDEM_FIX_TRANSLATION = 7, UK_EDEM_FIX_ROTATION = 56, UK_EDEM_FIX_ALL = 63
};

typedef struct {
    uk_material material;  /* E (Pa), nu, thickness (m; 0 = solid particle layers) */
    double density;        /* kg/m^3, particle material */
    uk_lattice lattice;    /* in-plane lattice the calibration assumes */
    double damping_ratio;         /* -, of the pore-spring dashpots (per spring) */
    double contact_damping_ratio; /* -, of the element-spring dashpots (particles, walls) */
    double mass_damping;   /* 1/s, global damping force -c m v, moment -c I w (0 = off) */
    double friction;       /* -, Coulomb coefficient of the element-spring sliders */
    double bond_gap;       /* m, largest gap between surfaces that gets a pore spring (<= 0: 0.1 r_min) */
    double break_strain;   /* -, pore spring breaks above this tensile strain (0 = never) */
    double break_force;    /* N, pore spring breaks above this force magnitude (0 = never) */
    double gravity;        /* m/s^2, acts along -z */
    double liquid_density; /* kg/m^3 of the hydrostatic stand-in (0 = no buoyancy) */
    double liquid_level;   /* m, still level z of the stand-in (normally 0) */
    int linear_buoyancy;   /* 1: rho g A depth also for depth < 0 (a coupled liquid: its waves carry
                              a roof that rises above the still level; the dynamic pressure holds the
                              rest); 0: no buoyancy out of the liquid (the stand-in) */
    const double *bottom_area; /* [n] m^2 wetted share per particle, or NULL: layer-0
                                  particles share roof->footprint_area equally */
    const double *top_area;    /* [n] m^2 loaded share per particle, or NULL: the top
                                  particle of each column shares roof->footprint_area */
    const uk_load *loads;  /* uniform deck pressures and point loads (uk_types.h) */
    size_t n_loads;
    uk_edem_wall walls[UK_EDEM_MAX_WALLS];
    int n_walls;
    uk_edem_seal seal;     /* rim seal (shape UK_EDEM_SEAL_NONE = none) */
    double contact_stiffness; /* N/m, element-spring normal stiffness (0 = stiffest in-plane pore spring) */
    double skin;           /* m, neighbour-list skin (<= 0: 0.3 r_min) */
    int max_contacts;      /* element-spring pair capacity per particle (0 = 8) */
} uk_edem_params;

/* Energy bookkeeping, J.  total = kinetic + rotational + spring + contact
 * + seal + gravity + buoyancy + load; dissipated = work of dashpots, mass
 * damping and friction so far (>= 0); external = work of base excitation and
 * caller forces. */
typedef struct {
    double kinetic, rotational, spring, contact, seal, gravity, buoyancy, load;
    double total;
    double dissipated, external;
} uk_edem_energy;

/* Time-step report of uk_edem_critical_dt. */
typedef struct {
    double dt_crit;       /* s, stability limit (translation and rotation, all springs) */
    double dt_translation; /* s, limit from translation alone */
    double dt_rotation;   /* s, limit from rotation alone */
    size_t particle;      /* the particle that sets dt_crit */
    double dt_unsealed;   /* s, the limit without the rim seal's springs and dashpots (= dt_crit without a seal) */
} uk_edem_dt_report;

/* The rim seal as built (uk_edem_seal_info). */
typedef struct {
    size_t particles;     /* rim particles carrying the seal (0 = no seal) */
    int layers;           /* particle layers among them */
    double length;        /* m, rim length: the sum of the particles' shares */
    double k_min, k_max;  /* N/m, per-particle spring k_p */
    double c_min, c_max;  /* N s/m, per-particle dashpot c_p */
} uk_edem_seal_report;

/* Rim seal and wall contacts, from the force evaluations (uk_edem_contacts_get). */
typedef struct {
    /* at the last force evaluation */
    double seal_net;      /* N, magnitude of the sum of the seal forces on the roof */
    double seal_max;      /* N, largest seal force on one particle */
    size_t wall_touching; /* particles touching a wall (side walls and bottom) */
    double wall_max;      /* N, largest force of one particle-wall contact */
    /* over the evaluations since uk_edem_contacts_reset (times from then, s) */
    double seal_net_peak, seal_net_peak_t;
    double seal_max_peak, seal_max_peak_t;
    size_t wall_events;   /* particle-wall contacts made (a particle coming to touch a wall) */
    double wall_peak, wall_peak_t;
    size_t wall_touching_peak; /* most particles touching a wall at once */
} uk_edem_contacts;

/* Defaults: steel-like E = 2.06e11, nu = 0.3, thickness 0, density 7850,
 * square lattice, no damping, friction 0.3, gravity 9.81, no liquid, no walls. */
void uk_edem_params_default(uk_edem_params *p);

/* Build the particle system from a packed roof (positions, radii, layer,
 * part; footprint_area for the buoyancy/pressure shares).  Finds the pore
 * springs, calibrates them, sizes every workspace.  *out owned by the caller. */
int uk_edem_create(const uk_roof *roof, const uk_edem_params *params, uk_edem **out);
void uk_edem_destroy(uk_edem **sys);

/* Stability limit of the explicit step (Gershgorin bound on the
 * mass-normalised stiffness, dashpots included), with what sets it. */
double uk_edem_critical_dt(const uk_edem *sys);
void uk_edem_dt_report_get(const uk_edem *sys, uk_edem_dt_report *report);

/* Advance by dt (s).  accel_base[3]: tank acceleration in m/s^2 (NULL = 0),
 * applied as body force -m a and, through its z part, to the buoyancy;
 * external_forces: [n][3] N on each particle centre, held over the step
 * (NULL = none).  Fails with UK_ERR_INPUT if dt > uk_edem_critical_dt (the
 * message states the limit) and UK_ERR_NUMERIC on a non-finite state. */
int uk_edem_step(uk_edem *sys, double dt, const double accel_base[3], const double *external_forces);

/* Caller forces that depend on the state (the liquid coupling): called with
 * the system after each force evaluation (uk_edem_forces holds the internal
 * forces and loads at the current positions, uk_edem_velocities the
 * velocities there, uk_edem_time the time) and the base acceleration; it
 * fills external_forces [n][3] (N) for the following half kick. */
typedef int (*uk_edem_force_fn)(void *ctx, const uk_edem *sys, const double accel_base[3], double *external_forces);

/* uk_edem_step with state-dependent caller forces: fn refreshes
 * external_forces after the step's force evaluation (so the second half kick
 * and the next step's first half kick use forces of the new state) and, when
 * refresh is non-zero or the forces are not yet valid, also before the first
 * half kick.  external_forces is the caller's buffer, kept between steps. */
int uk_edem_step_coupled(uk_edem *sys, double dt, const double accel_base[3], double *external_forces,
                         uk_edem_force_fn fn, void *ctx, int refresh);

/* Make uk_edem_forces valid at the current state (computes them if needed). */
int uk_edem_refresh_forces(uk_edem *sys);

/* The rim seal and wall contacts now and since the last reset. */
void uk_edem_contacts_get(const uk_edem *sys, uk_edem_contacts *out);
/* Start the tallies at the current state: times are counted from now,
 * contacts already made are not events; the state's own forces are the
 * first evaluation counted (so a peak at this instant is seen). */
int uk_edem_contacts_reset(uk_edem *sys);

/* Detach the seal (it exerts no force, e.g. while the roof settles on its
 * own), and attach it again with the current positions as its rest state
 * (radial springs at rest, stick springs unloaded).  A new system's seal
 * is attached at the packed positions. */
void uk_edem_seal_detach(uk_edem *sys);
void uk_edem_seal_attach(uk_edem *sys);

/* The rim seal as built (all zero without a seal). */
void uk_edem_seal_info(const uk_edem *sys, uk_edem_seal_report *out);
/* Seal force on each particle at the last force evaluation, [n][3] N (0 off the rim). */
const double *uk_edem_seal_forces(const uk_edem *sys);
/* Seal springs of particle i: k_p (N/m) and c_p (N s/m), both 0 off the rim. */
void uk_edem_seal_springs(const uk_edem *sys, size_t i, double *k, double *c);

/* Hold components of particle i at zero velocity (mask of UK_EDEM_FIX_*; 0 frees it). */
int uk_edem_fix(uk_edem *sys, size_t i, unsigned mask);

/* Change the global mass damping (1/s), e.g. to settle a static state. */
void uk_edem_set_mass_damping(uk_edem *sys, double c);

/* Set one particle's velocity and angular velocity (m/s, rad/s; NULL keeps). */
int uk_edem_set_velocity(uk_edem *sys, size_t i, const double v[3], const double w[3]);

/* Move particle i to x (m), e.g. to pre-stress a static state; bonds keep
 * their reference lengths. */
int uk_edem_set_position(uk_edem *sys, size_t i, const double x[3]);

/* Add a constant force (N) on particle i to the loads (on top of params.loads). */
int uk_edem_add_point_force(uk_edem *sys, size_t i, const double f[3]);

/* Queries. */
size_t uk_edem_count(const uk_edem *sys);
size_t uk_edem_bond_count(const uk_edem *sys);        /* pore springs, broken included */
size_t uk_edem_broken_count(const uk_edem *sys);      /* pore springs broken so far */
size_t uk_edem_contact_count(const uk_edem *sys);     /* element springs in contact now */
double uk_edem_time(const uk_edem *sys);              /* s, sum of the steps taken */
const double *uk_edem_positions(const uk_edem *sys);  /* [n][3] m */
const double *uk_edem_velocities(const uk_edem *sys); /* [n][3] m/s */
const double *uk_edem_rotations(const uk_edem *sys);  /* [n][3] rad, rotation vectors */
const double *uk_edem_angular_velocities(const uk_edem *sys); /* [n][3] rad/s */
const double *uk_edem_masses(const uk_edem *sys);     /* [n] kg */
const double *uk_edem_inertias(const uk_edem *sys);   /* [n] kg m^2 */
const double *uk_edem_forces(const uk_edem *sys);     /* [n][3] N, internal + loads at the last state */
/* Bond i: particle indices (a < b), force on b by the bond (N, normal + shear),
 * broken flag.  Any output pointer may be NULL. */
int uk_edem_bond(const uk_edem *sys, size_t i, size_t *a, size_t *b, double force[3], int *broken);
/* Normal force of every pore spring along its axis into out[uk_edem_bond_count]
 * (N, tension > 0, compression < 0, broken bonds 0), from the forces of the
 * last evaluation (uk_edem_refresh_forces) at the current positions. */
void uk_edem_bond_normal_forces(const uk_edem *sys, double *out);
/* Calibrated springs of bond i: normal, shear (N/m), bending, twisting (N m/rad). */
int uk_edem_bond_springs(const uk_edem *sys, size_t i, double *kn, double *ks, double *kb, double *kt);
/* Every bond's particles into pairs [B][2] and rest lengths into rest_length [B] (m). */
void uk_edem_bond_table(const uk_edem *sys, int32_t *pairs, double *rest_length);
/* Reference (rest) centre distance of bond i, m (0 out of range). */
double uk_edem_bond_rest_length(const uk_edem *sys, size_t i);

/* What uk_edem_tangent assembles (bits). */
enum { UK_EDEM_TANGENT_SPRINGS = 1, UK_EDEM_TANGENT_BUOYANCY = 2, UK_EDEM_TANGENT_SEAL = 4, UK_EDEM_TANGENT_ALL = 7 };

/* The roof linearised at its current state (docs/theory.md, "The linear
 * roof"): tangent stiffness K and damping C (may be NULL) into triplets of
 * size 6n (particle i: displacement 6i..6i+2, rotation 6i+3..6i+5) from
 * (parts: UK_EDEM_TANGENT_*) every unbroken pore spring (normal, shear,
 * bending, twisting) with the global mass damping (C), the linear buoyancy
 * of the bottom particles, and the rim seal's radial spring and dashpot
 * (its slider along the wall is friction, left out).  Element springs and
 * walls are left out: the linear roof touches nothing.  UK_ERR_INPUT for a
 * held particle. */
int uk_edem_tangent(const uk_edem *sys, unsigned parts, uk_triplets *K, uk_triplets *C);

/* Torque on each particle at the last force evaluation, [n][3] N m. */
const double *uk_edem_torques(const uk_edem *sys);
/* d(buoyancy force, N)/d(a_z, m/s^2) of each particle at its current depth (0 off the bottom). */
void uk_edem_buoyancy_rate(const uk_edem *sys, double *out);
/* Outward unit normal of particle i's rim seal at its position into e; 0 (e = 0) off the rim. */
int uk_edem_seal_normal(const uk_edem *sys, size_t i, double e[3]);

/* The walls of the system (count into *count). */
const uk_edem_wall *uk_edem_walls(const uk_edem *sys, int *count);

void uk_edem_energy_get(const uk_edem *sys, uk_edem_energy *e);
/* Linear momentum (kg m/s) and angular momentum about the origin (kg m^2/s),
 * particle spins included. */
void uk_edem_momentum(const uk_edem *sys, double p[3], double l[3]);

/* Save or restore (uk_ckpt.h) everything of the system that changes after
 * creation, so that a restored system steps on bit for bit (uk_edem_checkpoint.c). */
int uk_edem_checkpoint(uk_edem *sys, uk_ckpt *c);

#endif
