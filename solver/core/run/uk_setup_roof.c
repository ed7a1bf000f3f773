/* uk_setup_roof — scene settings turned into uk_edem_params. */
#include "uk_setup_roof.h"

#include <string.h>

#include "uk_error.h"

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
    /* Geo tanks: walls from the mesh are not supported yet; bottom only. */
    uk_edem_wall *bt = &p->walls[p->n_walls++];
    bt->type = UK_EDEM_WALL_PLANE;
    bt->point[2] = -tk->liquid_depth;
    bt->normal[2] = 1.0;
    return UK_OK;
}
