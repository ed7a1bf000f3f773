/* uk_roof — the packed roof: layered rigid spheres (the case file's /roof).
 *
 * Packing rule (mesher/lib/uk_roof_pack.c, docs/theory.md): particles of radius r sit on a square or
 * hexagonal lattice of spacing 2r (touching neighbours), layers stacked
 * directly above each other at 2r; a particle is kept when it lies wholly
 * inside the roof footprint (the tank cross-section shrunk by the rim gap).
 * The roof floats at its equilibrium draft: the bottom of the lowest layer is
 * at z = -draft with  mass = liquid density * footprint area * draft.
 */
#ifndef UK_ROOF_H
#define UK_ROOF_H

#include <stddef.h>
#include <stdint.h>

typedef enum { UK_PART_DECK = 0, UK_PART_PONTOON = 1, UK_PART_TOP_DECK = 2 } uk_roof_part;

typedef struct uk_roof {
    size_t n;          /* particles */
    double *positions; /* [n][3], m */
    double *radii;     /* [n], m */
    int32_t *layer;    /* [n], 0 = bottom layer */
    int32_t *part;     /* [n], uk_roof_part */
    double mass;       /* kg, all particles */
    double footprint_area; /* m^2, area the roof covers on the liquid */
    double draft;      /* m, depth of the roof bottom below the still level */
    int n_layers;      /* layers in the packing */
} uk_roof;

/* kg and kg m^2: a solid sphere of the roof's density (kg/m^3) and radius (m),
 * the particles' mass and moment of inertia. */
double uk_roof_particle_mass(double density, double radius);
double uk_roof_particle_inertia(double density, double radius);

/* Allocate an empty roof for n particles. */
int uk_roof_create(size_t n, uk_roof **out);
void uk_roof_destroy(uk_roof **roof);

/* Particles in layer `layer` (for reports and tests). */
size_t uk_roof_count_layer(const uk_roof *roof, int layer);

#endif
