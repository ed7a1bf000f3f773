/* uk_types — value types shared by the scene reader and the numerical modules.
 *
 * Plain data with no behaviour, so that a numerical module (the roof's
 * particle system) can take a material, a lattice or a load without
 * depending on the scene reader.  SI units. */
#ifndef UK_TYPES_H
#define UK_TYPES_H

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

#endif
