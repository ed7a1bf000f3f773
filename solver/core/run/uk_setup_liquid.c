/* The liquid's part of uk_setup, in a file of its own so that a program that
 * builds only a liquid (ukiyane-post's sloshing periods) links no roof code. */
#include "uk_setup.h"

#include <string.h>

void uk_setup_liquid_params(const uk_scene *scene, uk_liquid_params *p)
{
    memset(p, 0, sizeof *p);
    p->gravity = scene->gravity;
    p->density = scene->liquid.density;
    p->damping = scene->liquid.damping;
    p->shape = scene->tank.shape;
    p->radius = scene->tank.radius;
    p->length = scene->tank.length;
    p->width = scene->tank.width;
    p->liquid_depth = scene->tank.liquid_depth;
}

int uk_setup_surface(const uk_scene *scene, const uk_mesh *mesh, uk_surface **out)
{
    uk_liquid_params p;
    uk_setup_liquid_params(scene, &p);
    return uk_surface_create(&p, mesh, out);
}
