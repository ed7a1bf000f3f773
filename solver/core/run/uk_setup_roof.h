/* uk_setup_roof — the roof's particle-system parameters from a scene.
 *
 * The one place that reads scene settings for the EDEM roof, so that the
 * roof module itself takes only plain values (uk_edem_params). */
#ifndef UK_SETUP_ROOF_H
#define UK_SETUP_ROOF_H

#include "uk_edem.h"
#include "uk_scene.h"

/* Fill params from a scene (roof material, density, lattice, damping,
 * friction, breakage, gravity, liquid density when fluid is hydrostatic,
 * walls from the tank: cylinder or box sides and the flat bottom, point and
 * uniform loads).  The scene must outlive the params (loads are borrowed). */
int uk_setup_roof_params(const uk_scene *scene, uk_edem_params *p);

#endif
