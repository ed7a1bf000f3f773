/* uk_scene — a YAML scene file turned into validated, typed settings.
 *
 * Coordinates: z is the tank axis, z = 0 the still liquid level, the bottom at
 * z = -tank.liquid_depth.  All values SI (m, s, kg, Pa).  Every key, its unit
 * and its default is documented in docs/scenes.md.
 *
 * Errors name the file, line and column, the key path and what was expected:
 *   scenes/x.yaml:4:11: tank.radius: expected a positive length in m, got "abc"
 */
#ifndef UK_SCENE_H
#define UK_SCENE_H

#include <stddef.h>

#include "uk_motion.h" /* recorded components */
#include "uk_types.h"  /* tank shape, surface mode, coupling, lattice, material, loads */

typedef enum { UK_EXCITE_NONE = 0, UK_EXCITE_SINE = 1, UK_EXCITE_TABLE = 2, UK_EXCITE_RECORD = 3 } uk_excite_type;
typedef enum { UK_FLUID_BEM = 0, UK_FLUID_HYDROSTATIC = 1 } uk_fluid_model;
typedef enum { UK_ROOF_NONE = 0, UK_ROOF_PLATE = 1, UK_ROOF_SINGLE_DECK = 2, UK_ROOF_DOUBLE_DECK = 3 } uk_roof_type;

typedef struct {
    uk_tank_shape shape;
    double radius;       /* m, cylinder */
    double length;       /* m, box, along x */
    double width;        /* m, box, along y */
    double liquid_depth; /* m, still depth (bottom at z = -liquid_depth) */
    double height;       /* m, wall height above the bottom */
    char *geo;           /* .geo path resolved against the scene's folder, or NULL */
} uk_tank_settings;

typedef struct {
    double density; /* kg/m^3 */
    double damping; /* mu, 1/s */
} uk_liquid_settings;

typedef struct {
    double size;         /* m, target triangle edge */
    double surface_size; /* m, target edge on the liquid surface (= size if not given) */
    double gap_size;     /* m, target edge in the roof's rim gap (= surface_size if not given) */
    int max_elements;    /* the most triangles the mesher may be asked for (default UK_SCENE_MAX_ELEMENTS) */
} uk_mesh_settings;

/* Defaults of mesh.max_elements and roof.max_particles: work a run can do in hours, not years. */
#define UK_SCENE_MAX_ELEMENTS 100000
#define UK_SCENE_MAX_PARTICLES 100000

/* excitation.components[]: one recorded component (type record). */
typedef enum { UK_BASELINE_DEFAULT = 0, UK_BASELINE_MEAN = 1, UK_BASELINE_NONE = 2 } uk_baseline;
typedef enum { UK_AXIS_X = 0, UK_AXIS_Y = 1, UK_AXIS_Z = 2 } uk_axis;

typedef struct {
    uk_axis axis;
    char *file;              /* resolved against the scene's folder */
    uk_motion_format format;
    uk_motion_units units;   /* tables only (default m/s2); K-NET gal, PEER g */
    double scale;            /* - (default 1) */
    double delay;            /* s (default 0): the record's first sample at t = delay */
    uk_baseline baseline;    /* resolved: mean (K-NET default) or none */
    uk_motion *motion;       /* the samples after units, scale, delay, baseline (m/s^2) */
} uk_record_component;

typedef struct {
    uk_excite_type type;
    uk_record_component *components; /* type record: 1..3, distinct axes */
    size_t n_components;
    double axis[3];   /* unit vector of the acceleration direction */
    double amplitude; /* m/s^2 (sine) */
    double frequency; /* Hz (sine) */
    double phase;     /* rad (sine): a(t) = amplitude * sin(2 pi f t + phase) */
    char *file;       /* table path resolved against the scene's folder, or NULL */
    uk_motion *table; /* type table: its rows (t in s, a in m/s^2), read with the scene */
} uk_excitation_settings;

typedef struct {
    double end;  /* s */
    double step; /* s, liquid time step */
} uk_time_settings;

typedef struct {
    char *name;
    double x, y; /* m */
} uk_probe;

/* output.precision: how the results file stores the fields (docs/formats.md). */
typedef enum { UK_PRECISION_FLOAT64 = 0, UK_PRECISION_FLOAT32 = 1 } uk_precision;
/* output.round: an output interval that is not a whole number of steps is an
 * error (exact) or rounded to the nearest whole number of steps (nearest). */
typedef enum { UK_ROUND_EXACT = 0, UK_ROUND_NEAREST = 1 } uk_output_round;

typedef struct {
    double interval; /* s */
    uk_output_round round;
    uk_probe *probes;
    size_t n_probes;
    uk_precision precision; /* float64 (default) or float32 */
    int checkpoint_every; /* records between checkpoints of the run's state (default 1) */
} uk_output_settings;

/* roof.seal: the rim seal between the roof edge and the wall (docs/scenes.md). */
typedef struct {
    int on;           /* 1 when roof.seal is given */
    double stiffness; /* N/m^2, radial spring per metre of rim (required, > 0) */
    double damping;   /* N s/m^2, radial dashpot per metre of rim (default 0) */
    double friction;  /* -, Coulomb coefficient along the wall (default 0) */
} uk_seal_settings;

/* roof.model: which roof model runs (docs/scenes.md; the plan resolves auto). */
typedef enum { UK_ROOF_MODEL_AUTO = 0, UK_ROOF_MODEL_EDEM = 1, UK_ROOF_MODEL_LINEAR = 2 } uk_roof_model_kind;

typedef struct {
    uk_roof_type type;      /* UK_ROOF_NONE when the scene has no roof section */
    uk_roof_model_kind model;     /* roof.model (default auto) */
    double cutoff_frequency;      /* roof.cutoff_frequency: Hz, linear roof's highest mode (0 = the default) */
    double strain_limit;          /* roof.strain_limit: -, linear roof's monitor (0 = 0.01) */
    double rotation_limit;        /* roof.rotation_limit: rad, linear roof's monitor (0 = 0.05) */
    double particle_radius; /* m */
    double density;         /* kg/m^3, particle material */
    int layers;             /* plate: layers; single/double-deck: pontoon layers */
    uk_lattice lattice;
    double rim_gap;         /* m, roof edge to wall */
    double pontoon_width;   /* m, radial width of the pontoon ring (single/double-deck) */
    uk_material material;
    uk_load *loads;
    size_t n_loads;
    uk_probe *track;        /* particles nearest these points are reported by name */
    size_t n_track;
    /* EDEM keys (docs/theory.md, EDEM) */
    double damping_ratio;         /* roof.damping_ratio: -, pore-spring dashpots (default 0.0) */
    double contact_damping_ratio; /* roof.contact_damping_ratio: -, element springs (default 0.2) */
    double friction;              /* roof.friction: -, Coulomb coefficient (default 0.3) */
    double bond_gap;              /* roof.bond_gap: m, largest gap given a pore spring (0 = 0.1 r) */
    double break_strain;          /* roof.break_strain: -, pore-spring tensile strain limit (0 = off) */
    double break_force;           /* roof.break_force: N, pore-spring force limit (0 = off) */
    double time_step;             /* roof.time_step: s, EDEM step (0 = 0.5 of the stability limit) */
    double mass_damping;          /* roof.mass_damping: 1/s, global damping -c m v to settle static load cases (0 = off) */
    uk_seal_settings seal;        /* roof.seal (seal.on = 0: none) */
    int max_particles;            /* roof.max_particles: the most particles packing may make (default UK_SCENE_MAX_PARTICLES) */
} uk_roof_settings;

typedef struct {
    int smoothing_interval;    /* steps between surface smoothings (0 = never) */
    double smoothing_strength; /* 0..1, relaxation towards the local quadratic fit */
    int volume_correction;     /* 1: keep the liquid volume by a uniform surface shift after each step */
} uk_nonlinear_settings;

/* Location of a key in the scene file (1-based; 0 when unknown). */
typedef struct {
    char *path; /* dotted key path, e.g. "output.probes[1].x" */
    int line, column;
    char *text; /* the scalar's text, or NULL for mappings/sequences */
} uk_scene_location;

typedef struct uk_scene {
    char *file;     /* the scene path as given */
    char *dir;      /* its folder, for relative paths */
    char *text;     /* the whole file, stored in case files */
    double gravity; /* m/s^2 */
    uk_tank_settings tank;
    uk_liquid_settings liquid;
    uk_mesh_settings mesh;
    uk_excitation_settings excitation;
    uk_surface_mode free_surface;
    uk_fluid_model fluid;
    uk_coupling coupling;
    uk_time_settings time;
    uk_output_settings output;
    uk_roof_settings roof;
    uk_nonlinear_settings nonlinear; /* free_surface: nonlinear only */
    uk_scene_location *locations; /* every key seen in the file */
    size_t n_locations;
    size_t *location_order;       /* indices of locations sorted by path, for uk_scene_where */
} uk_scene;

/* Load and validate a scene file.  *out receives a new scene owned by the
 * caller (uk_scene_destroy).  On error *out stays NULL and the message names
 * file:line:column and the key. */
int uk_scene_load(const char *path, uk_scene **out);

/* The same from text in memory; `name` is the file name used in messages and
 * `dir` the folder relative paths are resolved against. */
int uk_scene_load_text(const char *text, const char *name, const char *dir, uk_scene **out);

/* Processed samples (m/s^2, from a case or results file) standing in for the
 * file of the record component along axis `name` ("x", "y" or "z"), or of
 * the type table excitation (`name` "table"). */
typedef struct {
    const char *name;
    size_t n;
    const double *t, *a; /* [n] s, m/s^2 */
} uk_scene_samples;

/* uk_scene_load_text for a scene stored with its excitation: each record
 * component whose axis is in given[0..n_given-1] (and a table, given as
 * "table") takes those samples instead of reading its file (which need not
 * exist any more); others read theirs. */
int uk_scene_load_stored(const char *text, const char *name, const char *dir, const uk_scene_samples *given,
                         size_t n_given, uk_scene **out);

void uk_scene_destroy(uk_scene **scene);

/* Output records every round(output.interval / dt) steps.  With output.round
 * exact, an interval given in the scene that is not a whole number of steps
 * dt (to 1e-9 of it) is an error at output.interval naming both values and
 * the nearest achievable intervals; `step_key` names where dt comes from
 * ("time.step", or the plan's choice).  *every >= 1. */
int uk_scene_output_every(const uk_scene *scene, double dt, const char *step_key, size_t *every);

/* Record an error located at key `path` ("file:line:col: path: message");
 * when the key is absent, the nearest present parent key is used. Returns UK_ERR_INPUT. */
int uk_scene_error(const uk_scene *scene, const char *path, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));

/* The location of key `path`, or NULL if it is not in the file. */
const uk_scene_location *uk_scene_where(const uk_scene *scene, const char *path);


/* Names for messages and plans. */
const char *uk_tank_shape_name(uk_tank_shape s);
const char *uk_roof_type_name(uk_roof_type t);
const char *uk_roof_model_kind_name(uk_roof_model_kind k);

#endif
