/* uk_roof_pack — packing the floating roof from layered spheres (docs/packing.md). */
#include "uk_roof_pack.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "uk_error.h"

/* A centre exactly on the keep boundary (sphere touching the footprint edge)
 * is kept: the comparison allows this fraction of r for rounding. */
#define ROOF_EDGE_TOL 1e-9

#define ROOF_PI 3.14159265358979323846

/* Record an input error at scene key `key` ("roof.particle_radius: ...").
 * Located by uk_scene_error (file:line:column of the key). */
static int roof_error(const uk_scene *scene, const char *key, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));

static int roof_error(const uk_scene *scene, const char *key, const char *fmt, ...)
{
    char msg[1024];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    return uk_scene_error(scene, key, "%s", msg);
}

/* Footprint shape: a box tank gives a rectangle, every other shape a circle. */
static int footprint_is_rect(const uk_scene *scene)
{
    return scene->tank.shape == UK_TANK_BOX;
}

void uk_roof_footprint(const uk_scene *scene, double *half_x, double *half_y)
{
    double hx = 0.0, hy = 0.0;
    const double gap = scene->roof.rim_gap;
    switch (scene->tank.shape) {
    case UK_TANK_BOX:
        hx = 0.5 * scene->tank.length - gap;
        hy = 0.5 * scene->tank.width - gap;
        break;
    case UK_TANK_CYLINDER:
    case UK_TANK_GEO: /* geo: a circular roof of tank.radius when given, else none (0) */
    default:
        if (scene->tank.radius > 0.0) hx = hy = scene->tank.radius - gap;
        break;
    }
    if (half_x) *half_x = hx;
    if (half_y) *half_y = hy;
}

/* One lattice site of a layer: its centre and whether it lies in the pontoon ring. */
typedef struct {
    double x, y;
    int ring;
} site;

/* Distance of centre (x, y) from the footprint edge, >= 0 inside. */
static double edge_distance(int rect, double hx, double hy, double x, double y)
{
    if (rect) {
        double dx = hx - fabs(x), dy = hy - fabs(y);
        return dx < dy ? dx : dy;
    }
    return hx - hypot(x, y);
}

/* All lattice sites of one layer whose sphere lies wholly inside the footprint.
 * *out is malloc'ed (NULL when none fit). */
static int layer_sites(int rect, double hx, double hy, double r, uk_lattice lattice,
                       double ring_width, site **out, size_t *n_out)
{
    int status = UK_OK;
    site *s = NULL;
    *out = NULL;
    *n_out = 0;
    const double pitch_x = 2.0 * r;
    const double pitch_y = lattice == UK_LATTICE_HEX ? sqrt(3.0) * r : 2.0 * r;
    const long ni = (long)ceil(hx / pitch_x) + 1;
    const long nj = (long)ceil(hy / pitch_y) + 1;
    const double tol = ROOF_EDGE_TOL * r;
    size_t cap = (size_t)(2 * ni + 2) * (size_t)(2 * nj + 1), n = 0;
    UK_CHECK_GOTO(s = malloc(cap * sizeof *s), UK_ERR_NOMEM,
                  "out of memory packing the roof (%zu lattice sites)", cap);
    for (long j = -nj; j <= nj; j++) {
        const double y = (double)j * pitch_y;
        /* hexagonal lattice: odd rows shifted by r (rows -1 and 1 alike, so the
         * packing stays symmetric about both axes) */
        const double shift = (lattice == UK_LATTICE_HEX && (labs(j) % 2 == 1)) ? r : 0.0;
        for (long i = -ni - 1; i <= ni; i++) {
            const double x = (double)i * pitch_x + shift;
            const double d = edge_distance(rect, hx, hy, x, y);
            if (d < r - tol) continue; /* sphere would cross the footprint edge */
            if (n == cap) continue;     /* cannot happen: cap covers the whole loop */
            s[n].x = x;
            s[n].y = y;
            s[n].ring = d < ring_width;
            n++;
        }
    }
    if (n == 0) {
        free(s);
        s = NULL;
    }
    *out = s;
    *n_out = n;
    s = NULL;
cleanup:
    free(s);
    return status;
}

int uk_roof_pack(const uk_scene *scene, uk_roof **out)
{
    int status = UK_OK;
    site *sites = NULL;
    uk_roof *roof = NULL;
    UK_CHECK(scene != NULL && out != NULL, UK_ERR_INPUT, "uk_roof_pack: no scene or output pointer");
    *out = NULL;
    const uk_roof_settings *rs = &scene->roof;
    if (rs->type == UK_ROOF_NONE) return UK_OK;

    const double r = rs->particle_radius;
    if (!(r > 0.0) || !isfinite(r))
        return roof_error(scene, "roof.particle_radius", "expected a positive radius in m, got %g", r);
    if (!(rs->density > 0.0) || !isfinite(rs->density))
        return roof_error(scene, "roof.density", "expected a positive density in kg/m^3, got %g",
                          rs->density);
    if (rs->layers < 1)
        return roof_error(scene, "roof.layers", "expected at least 1 layer, got %d", rs->layers);
    if (rs->type == UK_ROOF_DOUBLE_DECK && rs->layers < 3)
        return roof_error(scene, "roof.layers",
                          "a double-deck roof needs at least 3 layers (bottom deck, ring, top deck), got %d",
                          rs->layers);
    if (!(rs->rim_gap >= 0.0))
        return roof_error(scene, "roof.rim_gap", "expected a length >= 0 in m, got %g", rs->rim_gap);
    if (!(scene->liquid.density > 0.0))
        return roof_error(scene, "liquid.density",
                          "expected a positive density in kg/m^3 to float the roof, got %g",
                          scene->liquid.density);

    const int rect = footprint_is_rect(scene);
    double hx, hy;
    if (scene->tank.shape == UK_TANK_GEO && !(scene->tank.radius > 0.0))
        return roof_error(scene, "tank.radius",
                          "a roof in a geo tank needs tank.radius > 0 (the roof footprint is a disk "
                          "of tank.radius - roof.rim_gap on the axis)");
    uk_roof_footprint(scene, &hx, &hy);
    if (!(hx > 0.0) || !(hy > 0.0))
        return roof_error(scene, "roof.rim_gap",
                          "rim gap %g m leaves no roof footprint (half-size %g m x %g m)",
                          rs->rim_gap, hx, hy);

    const int ringed = rs->type == UK_ROOF_SINGLE_DECK || rs->type == UK_ROOF_DOUBLE_DECK;
    double ring_width = 0.0;
    if (ringed) {
        const double hmin = hx < hy ? hx : hy;
        ring_width = rs->pontoon_width;
        if (!(ring_width > 0.0) || !(ring_width < hmin))
            return roof_error(scene, "roof.pontoon_width",
                              "expected a width in m between 0 and the roof half-size %g m, got %g",
                              hmin, ring_width);
    }

    /* the particles to expect, before any is made: one per lattice cell of the
     * footprint in each layer (a tiny radius would overflow the lattice's indices) */
    const double cell = 2.0 * r * (rs->lattice == UK_LATTICE_HEX ? sqrt(3.0) * r : 2.0 * r);
    const double area = rect ? 4.0 * hx * hy : ROOF_PI * hx * hx;
    const double expected = (double)rs->layers * area / cell;
    const int limit = rs->max_particles > 0 ? rs->max_particles : UK_SCENE_MAX_PARTICLES; /* 0: a scene made in code */
    if (!(expected <= (double)limit))
        return roof_error(scene, "roof.particle_radius",
                          "%g m packs about %.3g particles (%d layers over %.4g m^2), more than roof.max_particles = "
                          "%d: use a larger radius or raise roof.max_particles",
                          r, expected, rs->layers, area, limit);
    size_t n_sites = 0;
    UK_CALL_GOTO(layer_sites(rect, hx, hy, r, rs->lattice, ring_width, &sites, &n_sites));
    if (n_sites == 0) {
        status = roof_error(scene, "roof.particle_radius",
                            "radius %g m is too large for the footprint (half-size %g m x %g m): "
                            "no particle fits",
                            r, hx, hy);
        goto cleanup;
    }
    size_t n_ring = 0;
    for (size_t k = 0; k < n_sites; k++) n_ring += (size_t)sites[k].ring;
    if (ringed && n_ring == 0) {
        status = roof_error(scene, "roof.pontoon_width",
                            "width %g m holds no particle of radius %g m: the pontoon ring is empty",
                            ring_width, r);
        goto cleanup;
    }
    if (ringed && n_ring == n_sites) {
        status = roof_error(scene, "roof.pontoon_width",
                            "width %g m covers the whole roof (half-size %g m): no deck is left",
                            ring_width, hx < hy ? hx : hy);
        goto cleanup;
    }

    /* particles per layer */
    const int L = rs->layers;
    size_t n_total = 0;
    for (int l = 0; l < L; l++) {
        int full = rs->type == UK_ROOF_PLATE || l == 0 ||
                   (rs->type == UK_ROOF_DOUBLE_DECK && l == L - 1);
        n_total += full ? n_sites : n_ring;
    }
    UK_CALL_GOTO(uk_roof_create(n_total, &roof));
    roof->n_layers = L;
    size_t p = 0;
    for (int l = 0; l < L; l++) {
        int full = rs->type == UK_ROOF_PLATE || l == 0 ||
                   (rs->type == UK_ROOF_DOUBLE_DECK && l == L - 1);
        for (size_t k = 0; k < n_sites; k++) {
            if (!full && !sites[k].ring) continue;
            int part = UK_PART_DECK;
            if (ringed && sites[k].ring) part = UK_PART_PONTOON;
            else if (rs->type == UK_ROOF_DOUBLE_DECK && l == L - 1) part = UK_PART_TOP_DECK;
            roof->positions[3 * p + 0] = sites[k].x;
            roof->positions[3 * p + 1] = sites[k].y;
            roof->positions[3 * p + 2] = 0.0; /* set once the draft is known */
            roof->radii[p] = r;
            roof->layer[p] = l;
            roof->part[p] = part;
            p++;
        }
    }

    const double m1 = 4.0 / 3.0 * ROOF_PI * rs->density * r * r * r; /* kg per particle */
    roof->mass = m1 * (double)n_total;
    roof->footprint_area = rect ? (2.0 * hx) * (2.0 * hy) : ROOF_PI * hx * hx;
    roof->draft = roof->mass / (scene->liquid.density * roof->footprint_area);
    for (size_t i = 0; i < n_total; i++)
        roof->positions[3 * i + 2] = -roof->draft + r + 2.0 * r * (double)roof->layer[i];

    const double height = 2.0 * r * (double)L; /* m, bottom of layer 0 to top of the top layer */
    if (roof->draft >= height) {
        status = roof_error(scene, "roof.density",
                            "roof sinks: its draft %.4g m (mass %.4g kg over %.4g m^2) reaches its "
                            "height %.4g m; lower roof.density below the liquid's",
                            roof->draft, roof->mass, roof->footprint_area, height);
        goto cleanup;
    }
    if (scene->tank.liquid_depth > 0.0 && roof->draft >= scene->tank.liquid_depth) {
        status = roof_error(scene, "roof.density",
                            "roof sinks to the tank bottom: its draft %.4g m reaches the liquid depth "
                            "%.4g m",
                            roof->draft, scene->tank.liquid_depth);
        goto cleanup;
    }
    if (scene->tank.height > 0.0) {
        const double top = -roof->draft + height;                              /* z of the roof top */
        const double wall_top = scene->tank.height - scene->tank.liquid_depth; /* z of the wall top */
        if (top > wall_top) {
            status = roof_error(scene, "roof.layers",
                                "the roof top at z = %.4g m is above the wall top at z = %.4g m "
                                "(tank.height %.4g m); use fewer layers or a taller tank",
                                top, wall_top, scene->tank.height);
            goto cleanup;
        }
    }
    *out = roof;
    roof = NULL;
cleanup:
    free(sites);
    uk_roof_destroy(&roof);
    return status;
}
