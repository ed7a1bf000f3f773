#include "uk_setup.h"

#include <math.h>
#include <string.h>

#include "uk_edem.h"
#include "uk_error.h"
#include "uk_roof_edem.h"
#include "uk_roof_modal.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

void uk_setup_mel_options(const uk_scene *scene, uk_mel_options *opt)
{
    opt->smoothing_interval = scene->nonlinear.smoothing_interval;
    opt->smoothing_strength = scene->nonlinear.smoothing_strength;
    opt->volume_correction = scene->nonlinear.volume_correction;
}

void uk_setup_couple_options(const uk_scene *scene, uk_couple_options *opt)
{
    uk_couple_options_default(opt);
    if (!scene) return;
    opt->scheme = scene->coupling;
    opt->surface = scene->free_surface;
    uk_setup_mel_options(scene, &opt->nonlinear);
    opt->roof_dt = scene->roof.time_step > 0.0 ? scene->roof.time_step : 0.0;
}

int uk_setup_mel(const uk_scene *scene, const uk_mesh *mesh, const uk_mel_options *opt, uk_mel **out)
{
    uk_liquid_params p;
    uk_mel_options o;
    uk_setup_liquid_params(scene, &p);
    uk_setup_mel_options(scene, &o);
    return uk_mel_create(&p, mesh, opt ? opt : &o, out);
}

int uk_setup_roof_params(const uk_scene *scene, uk_edem_params *p)
{
    UK_CHECK(scene && p, UK_ERR_INPUT, "edem: no scene given");
    uk_edem_params_default(p);
    const uk_roof_settings *rs = &scene->roof;
    p->material = rs->material;
    p->density = rs->density;
    p->lattice = rs->lattice;
    p->damping_ratio = rs->damping_ratio;
    p->contact_damping_ratio = rs->contact_damping_ratio;
    p->friction = rs->friction;
    p->bond_gap = rs->bond_gap;
    p->break_strain = rs->break_strain;
    p->break_force = rs->break_force;
    p->mass_damping = rs->mass_damping;
    p->gravity = scene->gravity;
    p->liquid_density = scene->fluid == UK_FLUID_HYDROSTATIC ? scene->liquid.density : 0.0;
    p->liquid_level = 0.0;
    p->loads = rs->loads;
    p->n_loads = rs->n_loads;
    p->n_walls = 0;
    const uk_tank_settings *tk = &scene->tank;
    if (tk->shape == UK_TANK_CYLINDER) {
        uk_edem_wall *wl = &p->walls[p->n_walls++];
        wl->type = UK_EDEM_WALL_CYLINDER;
        wl->radius = tk->radius;
    } else if (tk->shape == UK_TANK_BOX) {
        const double hx = 0.5 * tk->length, hy = 0.5 * tk->width;
        const double pts[4][3] = {{-hx, 0, 0}, {hx, 0, 0}, {0, -hy, 0}, {0, hy, 0}};
        const double nrm[4][3] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}};
        for (int k = 0; k < 4; k++) {
            uk_edem_wall *wl = &p->walls[p->n_walls++];
            wl->type = UK_EDEM_WALL_PLANE;
            memcpy(wl->point, pts[k], sizeof wl->point);
            memcpy(wl->normal, nrm[k], sizeof wl->normal);
        }
    }
    /* The rim seal on the roof's footprint: a rectangle in a box, otherwise the
     * disk of tank.radius less the rim gap (a geo tank's roof is that disk too,
     * docs/packing.md), whatever the walls. */
    if (rs->seal.on) {
        p->seal.shape = tk->shape == UK_TANK_BOX ? UK_EDEM_SEAL_BOX : UK_EDEM_SEAL_DISK;
        p->seal.radius = tk->radius - rs->rim_gap;
        p->seal.hx = 0.5 * tk->length - rs->rim_gap;
        p->seal.hy = 0.5 * tk->width - rs->rim_gap;
        p->seal.stiffness = rs->seal.stiffness;
        p->seal.damping = rs->seal.damping;
        p->seal.friction = rs->seal.friction;
    }
    /* Geo tanks: walls from the mesh are not supported yet; bottom only. */
    uk_edem_wall *bt = &p->walls[p->n_walls++];
    bt->type = UK_EDEM_WALL_PLANE;
    bt->point[2] = -tk->liquid_depth;
    bt->normal[2] = 1.0;
    return UK_OK;
}

int uk_setup_roof_model(const uk_scene *scene, const uk_roof *roof, int wall_contact, uk_roof_model **out)
{
    *out = NULL;
    UK_CHECK(scene && roof, UK_ERR_INPUT, "roof: no scene or packed roof given");
    uk_edem_params ep;
    UK_CALL(uk_setup_roof_params(scene, &ep));
    ep.liquid_density = scene->liquid.density; /* buoyancy on the bottom particles */
    ep.liquid_level = 0.0;
    /* with a liquid solver the roof rides on its waves: the hydrostatic
     * term stays linear when a light roof rises above the still level */
    ep.linear_buoyancy = scene->fluid != UK_FLUID_HYDROSTATIC;
    if (!wall_contact) ep.n_walls = 0;
    uk_edem *sys = NULL;
    UK_CALL(uk_edem_create(roof, &ep, &sys));
    if (uk_setup_roof_choice(scene, NULL) == UK_ROOF_MODEL_LINEAR) {
        const double h = scene->mesh.surface_size > 0.0 ? scene->mesh.surface_size : scene->mesh.size;
        const uk_roof_modal_options mo = {.patch = h,
                                          .cutoff = scene->roof.cutoff_frequency,
                                          .mesh_frequency = uk_setup_mesh_frequency(scene),
                                          .strain_limit = scene->roof.strain_limit,
                                          .rotation_limit = scene->roof.rotation_limit};
        return uk_roof_modal_create(sys, roof, scene->gravity, &mo, out);
    }
    return uk_roof_edem_create(sys, out);
}

double uk_setup_mesh_frequency(const uk_scene *scene)
{
    const double h = scene->mesh.surface_size > 0.0 ? scene->mesh.surface_size : scene->mesh.size;
    const double k = M_PI / h, depth = scene->tank.liquid_depth;
    return sqrt(scene->gravity * k * tanh(k * depth)) / (2.0 * M_PI);
}

uk_roof_model_kind uk_setup_roof_choice(const uk_scene *scene, const char **reason)
{
    const char *why_dummy;
    if (!reason) reason = &why_dummy;
    const uk_roof_settings *r = &scene->roof;
    if (r->model == UK_ROOF_MODEL_EDEM) {
        *reason = "roof.model: edem";
        return UK_ROOF_MODEL_EDEM;
    }
    if (r->model == UK_ROOF_MODEL_LINEAR) {
        *reason = "roof.model: linear";
        return UK_ROOF_MODEL_LINEAR;
    }
    if (scene->fluid != UK_FLUID_BEM)
        *reason = "auto: the hydrostatic stand-in's buoyancy stops at the still level (nonlinear)";
    else if (scene->free_surface != UK_SURFACE_LINEAR)
        *reason = "auto: free_surface is nonlinear";
    else if (scene->coupling != UK_COUPLING_IMPLICIT)
        *reason = "auto: coupling is explicit (the seed's loop, kept for the EDEM)";
    else if (!(r->rim_gap > 0.0))
        *reason = "auto: the roof covers the surface and meets the wall (contact)";
    else if (r->break_strain > 0.0 || r->break_force > 0.0)
        *reason = "auto: pore springs can break (roof.break_strain / roof.break_force)";
    else if (r->seal.on && r->seal.friction > 0.0)
        *reason = "auto: the rim seal slides with friction (roof.seal.friction > 0)";
    else {
        *reason = "auto: nothing in the scene needs the EDEM (linear surface, no breakage, no seal friction)";
        return UK_ROOF_MODEL_LINEAR;
    }
    return UK_ROOF_MODEL_EDEM;
}

int uk_setup_couple(const uk_scene *scene, const uk_mesh *mesh, const uk_roof *roof, const uk_couple_options *opt,
                    uk_couple **out)
{
    *out = NULL;
    UK_CHECK(scene && roof, UK_ERR_INPUT, "couple: needs a scene, a mesh and a packed roof");
    uk_couple_options o;
    uk_setup_couple_options(scene, &o);
    if (opt) o = *opt;
    uk_liquid_params p;
    uk_setup_liquid_params(scene, &p);
    uk_roof_model *model = NULL;
    UK_CALL(uk_setup_roof_model(scene, roof, o.wall_contact, &model));
    return uk_couple_create(&p, mesh, roof, model, &o, out);
}
