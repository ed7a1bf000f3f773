/* uk_types — value types shared by the scene reader and the numerical modules.
 *
 * Plain data with no behaviour, so that a numerical module (a liquid model,
 * the coupler, the roof's particle system) can take a tank, a mode, a
 * material or a load without depending on the scene reader.  SI units. */
#ifndef UK_TYPES_H
#define UK_TYPES_H

typedef enum { UK_TANK_CYLINDER = 0, UK_TANK_BOX = 1, UK_TANK_GEO = 2 } uk_tank_shape;
typedef enum { UK_SURFACE_LINEAR = 0, UK_SURFACE_NONLINEAR = 1 } uk_surface_mode;
typedef enum { UK_COUPLING_IMPLICIT = 0, UK_COUPLING_EXPLICIT = 1 } uk_coupling;
typedef enum { UK_LATTICE_SQUARE = 0, UK_LATTICE_HEX = 1 } uk_lattice;
typedef enum { UK_LOAD_UNIFORM = 0, UK_LOAD_POINT = 1 } uk_load_type;

typedef struct {
    double young;     /* Pa */
    double poisson;   /* - */
    double thickness; /* m, thickness of the real plate the particles stand for (0 = solid particle layers) */
} uk_material;

typedef struct {
    uk_load_type type;
    double pressure; /* Pa, downward on the deck (uniform) */
    double x, y;     /* m (point) */
    double force;    /* N, downward (point) */
} uk_load;

/* The liquid and its tank as the liquid models need them. */
typedef struct {
    double gravity;      /* m/s^2 */
    double density;      /* kg/m^3 */
    double damping;      /* 1/s, mu of the dynamic condition */
    uk_tank_shape shape; /* the wall the contact line slides on (nonlinear surface) */
    double radius;       /* m, cylinder */
    double length, width; /* m, box along x and y */
    double liquid_depth; /* m, still depth */
} uk_liquid_params;

#endif
