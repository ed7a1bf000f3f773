/* uk_verify_roof — a plate roof of a wanted areal mass, coupled, measured
 * against the limp-roof theory.  Scheme: docs/coupling.md, section 9. */
#include "uk_verify_roof.h"
#include "uk_clock.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "uk_couple.h"
#include "uk_error.h"
#include "uk_excite.h"
#include "uk_mesher.h"
#include "uk_roof.h"
#include "uk_roof_model.h"
#include "uk_roof_pack.h"
#include "uk_scene.h"
#include "uk_setup.h"
#include "uk_theory.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

static const char *scene_format =
    "tank: {%s, liquid_depth: 0.5, height: 1.0}\n"
    "mesh: {size: %g}\n"
    "excitation: {type: sine, axis: x, amplitude: %g, frequency: %g}\n"
    "%s%s%s"
    "time: {end: 1.0, step: 0.01}\n"
    "roof: {type: %s, particle_radius: %g, density: %.17g, layers: %d, rim_gap: %g,\n"
    "       material: {young: %g, poisson: 0.3, thickness: %g}, model: %s%s}\n";

typedef struct {
    uk_scene *scene;
    uk_roof *roof;
    uk_mesh *mesh;
    uk_couple *c;
    uk_excite *ex;
    double *x0;
} coupled;

static void coupled_free(coupled *k)
{
    uk_couple_destroy(&k->c);
    uk_excite_destroy(&k->ex);
    uk_mesh_destroy(&k->mesh);
    uk_roof_destroy(&k->roof);
    uk_scene_destroy(&k->scene);
    free(k->x0);
    memset(k, 0, sizeof *k);
}

static void scene_text(const uk_verify_roof_case *c, double density, char *buf, size_t n)
{
    char tank[128];
    if (c->box)
        snprintf(tank, sizeof tank, "shape: box, length: %g, width: %g", c->length > 0.0 ? c->length : 1.0,
                 c->width > 0.0 ? c->width : 0.3);
    else
        snprintf(tank, sizeof tank, "shape: cylinder, radius: 0.5");
    snprintf(buf, n, scene_format, tank, c->mesh_size > 0.0 ? c->mesh_size : 0.06, c->amp,
             c->amp > 0.0 ? c->freq : 1.0, c->coupling ? "coupling: " : "", c->coupling ? c->coupling : "",
             c->coupling ? "\n" : "", c->type ? c->type : "plate", c->r > 0.0 ? c->r : 0.02, density, c->layers > 0 ? c->layers : 1, c->gap,
             c->young > 0.0 ? c->young : 1e4, c->thickness, c->model ? c->model : "edem", c->extra ? c->extra : "");
}

/* Pack once at 1000 kg/m^3 for the mass per footprint (linear in the
 * density), then build the case at the density that gives c->ms. */
static int coupled_build(const uk_verify_roof_case *c, coupled *k)
{
    memset(k, 0, sizeof *k);
    char text[2048];
    scene_text(c, 1000.0, text, sizeof text);
    UK_CALL(uk_scene_load_text(text, "verify-roof.yaml", ".", &k->scene));
    UK_CALL(uk_roof_pack(k->scene, &k->roof));
    const double density = 1000.0 * c->ms / (k->roof->mass / k->roof->footprint_area);
    coupled_free(k);
    scene_text(c, density, text, sizeof text);
    UK_CALL(uk_scene_load_text(text, "verify-roof.yaml", ".", &k->scene));
    UK_CALL(uk_roof_pack(k->scene, &k->roof));
    uk_mesher_report rep;
    UK_CALL(uk_mesher_build(k->scene, k->roof, 1.0, &k->mesh, &rep));
    UK_CALL(uk_setup_couple(k->scene, k->mesh, k->roof, NULL, &k->c));
    uk_roof_model *m = (uk_roof_model *)uk_couple_roof_model(k->c);
    if (m->ops->contacts_reset) UK_CALL(m->ops->contacts_reset(m->impl)); /* count from t = 0, not the settling */
    UK_CALL(uk_excite_create(k->scene, &k->ex));
    const size_t np = uk_couple_roof_count(k->c);
    UK_CHECK((k->x0 = malloc(3 * np * sizeof *k->x0)), UK_ERR_NOMEM, "verify roof: out of memory");
    memcpy(k->x0, uk_couple_roof_positions(k->c), 3 * np * sizeof *k->x0);
    return UK_OK;
}

/* The first antisymmetric bare-tank mode at (x, y): J1(k r) cos(theta) or sin(pi x / L). */
static double mode_at(const coupled *k, double x, double y)
{
    if (k->scene->tank.shape == UK_TANK_BOX) return sin(M_PI * x / k->scene->tank.length);
    const double R = k->scene->tank.radius, r = hypot(x, y);
    return r > 0.0 ? j1(1.841184 * r / R) * x / r : 0.0;
}

static void fill_result(const uk_verify_roof_case *c, const coupled *k, uk_verify_roof_result *out)
{
    const uk_scene *s = k->scene;
    out->ms = k->roof->mass / k->roof->footprint_area;
    out->draft = k->roof->draft;
    out->particles = k->roof->n;
    out->nodes = k->mesh->n_nodes;
    uk_theory_roof t = {.shape = c->box ? UK_TANK_BOX : UK_TANK_CYLINDER,
                        .size = c->box ? s->tank.length : s->tank.radius,
                        .depth = s->tank.liquid_depth - k->roof->draft,
                        .gap = c->gap,
                        .mass = out->ms,
                        .rho = s->liquid.density,
                        .g = s->gravity,
                        .n_terms = 120};
    double w = 0.0;
    if ((c->gap > 0.0 ? uk_theory_roof_frequency(&t, &w) : uk_theory_roof_full_cover(&t, &w)) == UK_OK)
        out->f_theory = w / (2.0 * M_PI);
    const double kk = c->box ? M_PI / s->tank.length : 1.841184 / s->tank.radius;
    out->ratio = out->ms * kk * tanh(kk * t.depth) / s->liquid.density;
    out->added_mass = uk_couple_added_mass_ratio(k->c);
}

/* Largest motions from rest and how far a particle passed the wall, now, into the running maxima. */
static void track_motion(const coupled *k, double t, uk_verify_roof_result *out)
{
    /* the linear roof's output state (static correction, monitor) at every step */
    uk_roof_model *m = (uk_roof_model *)uk_couple_roof_model(k->c);
    if (m->ops->recover && m->ops->recover(m->impl) != UK_OK) return;
    const double *x = uk_couple_roof_positions(k->c);
    const uk_scene *s = k->scene;
    for (size_t i = 0; i < uk_couple_roof_count(k->c); i++) {
        const double *p = &x[3 * i], *p0 = &k->x0[3 * i];
        const double dz = fabs(p[2] - p0[2]), dh = hypot(p[0] - p0[0], p[1] - p0[1]);
        out->peak_heave = fmax(out->peak_heave, dz);
        out->peak_sway = fmax(out->peak_sway, dh);
        out->peak = fmax(out->peak, fmax(fmax(fabs(p[0] - p0[0]), fabs(p[1] - p0[1])), dz));
        const double ri = k->roof->radii[i];
        const double past = s->tank.shape == UK_TANK_BOX
                                ? fmax(fabs(p[0]) - 0.5 * s->tank.length, fabs(p[1]) - 0.5 * s->tank.width) + ri
                                : hypot(p[0], p[1]) + ri - s->tank.radius;
        out->beyond_wall = fmax(out->beyond_wall, past);
        if (past >= 0.0 && out->first_past_t < 0.0) out->first_past_t = t;
    }
}

static void contacts(const coupled *k, uk_verify_roof_result *out)
{
    const uk_roof_model *m = uk_couple_roof_model(k->c);
    if (!m->ops->contacts) return;
    uk_roof_contacts rc;
    m->ops->contacts(m->impl, &rc);
    out->wall_events = rc.wall_events;
    out->wall_peak = rc.wall_peak;
    out->seal_peak = rc.seal_net_peak;
    if (m->ops->validity) {
        uk_roof_validity v;
        m->ops->validity(m->impl, &v);
        out->linear = v.checked;
        out->linear_held = v.held;
        out->linear_t = v.t;
        out->linear_what = v.what;
        out->linear_gap_t = v.gap_closed_t;
    }
}

/* Zero crossings of the heave projected on the first mode: the frequency. */
typedef struct {
    double prev, first, last;
    int crossings;
} crossing_count;

static void count_crossing(crossing_count *cc, const coupled *k, size_t step, double dt)
{
    const double *x = uk_couple_roof_positions(k->c);
    double z = 0.0;
    for (size_t i = 0; i < uk_couple_roof_count(k->c); i++)
        if (k->roof->layer[i] == 0) z += mode_at(k, k->x0[3 * i], k->x0[3 * i + 1]) * (x[3 * i + 2] - k->x0[3 * i + 2]);
    if (step > 0 && ((cc->prev < 0.0 && z >= 0.0) || (cc->prev > 0.0 && z <= 0.0))) {
        const double tc = (double)step * dt + dt * cc->prev / (cc->prev - z); /* linear between samples */
        if (cc->first < 0.0) cc->first = tc;
        cc->last = tc;
        cc->crossings++;
    }
    cc->prev = z;
}

/* Build the case, start it (free: a roof velocity in the mode's shape) and
 * run t_end s at the 0.01 s step. */
static int run_case(const uk_verify_roof_case *c, double t_end, int free_vibration, uk_verify_roof_result *out)
{
    memset(out, 0, sizeof *out);
    out->beyond_wall = -INFINITY;
    out->first_past_t = -1.0;
    out->f = -1.0;
    const double t0 = uk_clock_seconds(), dt = 0.01;
    coupled k;
    int status = coupled_build(c, &k);
    if (status != UK_OK) {
        coupled_free(&k);
        return status;
    }
    fill_result(c, &k, out);
    if (free_vibration) {
        const size_t np = uk_couple_roof_count(k.c);
        double *v = calloc(3 * np, sizeof *v);
        if (!v) {
            coupled_free(&k);
            return UK_ERROR(UK_ERR_NOMEM, "verify roof: out of memory");
        }
        for (size_t i = 0; i < np; i++) v[3 * i + 2] = 1e-3 * mode_at(&k, k.x0[3 * i], k.x0[3 * i + 1]);
        status = uk_couple_set_roof_velocities(k.c, v);
        free(v);
    }
    crossing_count cc = {0.0, -1.0, -1.0, 0};
    for (size_t s = 0; status == UK_OK && s < (size_t)llround(t_end / dt); s++) {
        if ((status = uk_couple_step(k.c, (double)s * dt, dt, k.ex)) != UK_OK) break;
        if (free_vibration) count_crossing(&cc, &k, s, dt);
        track_motion(&k, (double)(s + 1) * dt, out);
    }
    out->status = status;
    contacts(&k, out);
    if (free_vibration && status == UK_OK && cc.crossings >= 3) out->f = 0.5 * (cc.crossings - 1) / (cc.last - cc.first);
    out->wall_s = uk_clock_seconds() - t0;
    coupled_free(&k);
    return UK_OK;
}

int uk_verify_roof_free(const uk_verify_roof_case *c, double t_end, uk_verify_roof_result *out)
{
    return run_case(c, t_end, 1, out);
}

int uk_verify_roof_forced(const uk_verify_roof_case *c, double t_end, uk_verify_roof_result *out)
{
    return run_case(c, t_end, 0, out);
}
