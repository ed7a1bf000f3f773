/* uk_setup — scene settings resolved into the models the plan runs: the one
 * place that turns a uk_scene into a roof model or a coupler.  The plan uses
 * it; tests and benchmarks use it to build a single model the plan's way. */
#ifndef UK_SETUP_H
#define UK_SETUP_H

#include "uk_couple.h"
#include "uk_edem.h"
#include "uk_mesh.h"
#include "uk_roof.h"
#include "uk_roof_model.h"
#include "uk_scene.h"

/* The roof's particle-system parameters from a scene (roof material, density,
 * lattice, damping, friction, breakage, gravity, liquid density when fluid
 * is hydrostatic, walls from the tank: cylinder or box sides and the flat
 * bottom, point and uniform loads).  The scene must outlive the params
 * (loads are borrowed). */
int uk_setup_roof_params(const uk_scene *scene, uk_edem_params *p);

/* The roof's EDEM model for the scene: material, walls from the tank (none
 * when wall_contact is 0), loads, gravity, and the buoyancy of the liquid on
 * the bottom layer (the hydrostatic stand-in, or the hydrostatic part of
 * the pressure when the BEM liquid carries the roof). */
int uk_setup_roof_model(const uk_scene *scene, const uk_roof *roof, int wall_contact, uk_roof_model **out);

/* The coupled liquid-roof problem for scene + mesh + packed roof, with its
 * roof model built here; opt may be NULL (the scene's defaults). */
int uk_setup_couple(const uk_scene *scene, const uk_mesh *mesh, const uk_roof *roof, const uk_couple_options *opt,
                    uk_couple **out);

#endif
