/* uk_setup — scene settings resolved into the models the plan runs: the one
 * place that turns a uk_scene into a roof model or a coupler.  The plan uses
 * it; tests and benchmarks use it to build a single model the plan's way. */
#ifndef UK_SETUP_H
#define UK_SETUP_H

#include "uk_couple.h"
#include "uk_edem.h"
#include "uk_liquid.h"
#include "uk_mel.h"
#include "uk_mesh.h"
#include "uk_roof.h"
#include "uk_roof_model.h"
#include "uk_scene.h"

/* The liquid and its tank (gravity, density, damping, shape, depth). */
void uk_setup_liquid_params(const uk_scene *scene, uk_liquid_params *p);

/* The nonlinear surface's settings (the scene's `nonlinear:` section). */
void uk_setup_mel_options(const uk_scene *scene, uk_mel_options *opt);

/* The coupling's settings: scheme, surface mode, nonlinear settings, the
 * roof's sub-step bound (roof.time_step; 0 = a fraction of the limit).
 * scene may be NULL: the defaults. */
void uk_setup_couple_options(const uk_scene *scene, uk_couple_options *opt);

/* The scene's liquid model without a roof: the linear surface or the
 * nonlinear one (opt NULL: the scene's nonlinear settings). */
int uk_setup_surface(const uk_scene *scene, const uk_mesh *mesh, uk_surface **out);
int uk_setup_mel(const uk_scene *scene, const uk_mesh *mesh, const uk_mel_options *opt, uk_mel **out);

/* The roof's particle-system parameters from a scene (roof material, density,
 * lattice, damping, friction, breakage, gravity, liquid density when fluid
 * is hydrostatic, walls from the tank: cylinder or box sides and the flat
 * bottom, point and uniform loads, the rim seal on the roof's footprint).  The scene must outlive the params
 * (loads are borrowed). */
int uk_setup_roof_params(const uk_scene *scene, uk_edem_params *p);

/* The highest liquid frequency the surface mesh resolves (Hz): a wave of
 * two surface elements, sqrt(g k tanh(k H)) / 2 pi with k = pi / mesh.surface_size. */
double uk_setup_mesh_frequency(const uk_scene *scene);

/* The roof model the scene runs: roof.model, or for auto the linear roof
 * when the scene calls for nothing it leaves out (a BEM liquid with a linear
 * surface and the implicit coupling; a rim gap, so no wall contact at rest;
 * no bond breakage; no seal friction),
 * the EDEM otherwise; *reason (static text) says why. */
uk_roof_model_kind uk_setup_roof_choice(const uk_scene *scene, const char **reason);

/* The roof's model for the scene (uk_setup_roof_choice): material, walls from the tank (none
 * when wall_contact is 0), loads, gravity, and the buoyancy of the liquid on
 * the bottom layer (the hydrostatic stand-in, or the hydrostatic part of
 * the pressure when the BEM liquid carries the roof). */
int uk_setup_roof_model(const uk_scene *scene, const uk_roof *roof, int wall_contact, uk_roof_model **out);

/* The coupled liquid-roof problem for scene + mesh + packed roof, with its
 * roof model built here; opt may be NULL (uk_setup_couple_options). */
int uk_setup_couple(const uk_scene *scene, const uk_mesh *mesh, const uk_roof *roof, const uk_couple_options *opt,
                    uk_couple **out);

#endif
