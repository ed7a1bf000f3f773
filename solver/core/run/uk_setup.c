#include "uk_setup.h"

#include "uk_edem.h"
#include "uk_error.h"
#include "uk_roof_edem.h"

int uk_setup_roof_model(const uk_scene *scene, const uk_roof *roof, int wall_contact, uk_roof_model **out)
{
    *out = NULL;
    UK_CHECK(scene && roof, UK_ERR_INPUT, "roof: no scene or packed roof given");
    uk_edem_params ep;
    UK_CALL(uk_edem_params_from_scene(scene, &ep));
    ep.liquid_density = scene->liquid.density; /* buoyancy on the bottom particles */
    ep.liquid_level = 0.0;
    if (!wall_contact) ep.n_walls = 0;
    uk_edem *sys = NULL;
    UK_CALL(uk_edem_create(roof, &ep, &sys));
    int status = uk_roof_edem_create(sys, out);
    if (status != UK_OK) uk_edem_destroy(&sys);
    return status;
}

int uk_setup_couple(const uk_scene *scene, const uk_mesh *mesh, const uk_roof *roof, const uk_couple_options *opt,
                    uk_couple **out)
{
    *out = NULL;
    UK_CHECK(scene && roof, UK_ERR_INPUT, "couple: needs a scene, a mesh and a packed roof");
    uk_couple_options o;
    uk_couple_options_default(scene, &o);
    if (opt) o = *opt;
    uk_roof_model *model = NULL;
    UK_CALL(uk_setup_roof_model(scene, roof, o.wall_contact, &model));
    return uk_couple_create(scene, mesh, roof, model, &o, out);
}
