#include "uk_plan.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "uk_edem.h"
#include "uk_error.h"
#include "uk_roof_edem.h"
#include "uk_roof_modal.h"
#include "uk_setup.h"
#include "uk_theory.h"

/* First sloshing period estimate, s: theory where it applies, otherwise the
 * cylinder formula on the mesh's horizontal half-extent. */
static double first_period(const uk_scene *s, const uk_mesh *mesh)
{
    double omega = 0.0;
    if (s->tank.shape != UK_TANK_GEO && uk_theory_first_frequency(s, &omega) == UK_OK && omega > 0.0)
        return 2.0 * M_PI / omega;
    double half = s->tank.radius;
    if (!(half > 0.0) && mesh) {
        double lo = INFINITY, hi = -INFINITY;
        for (size_t i = 0; i < mesh->n_nodes; i++) {
            lo = fmin(lo, mesh->nodes[3 * i]);
            hi = fmax(hi, mesh->nodes[3 * i]);
        }
        half = 0.5 * (hi - lo);
    }
    if (!(half > 0.0)) return 0.0;
    double k = uk_theory_j1prime_root(1) / half;
    return 2.0 * M_PI / sqrt(s->gravity * k * tanh(k * s->tank.liquid_depth));
}

/* Steps and output records for a run at step dt (from the scene's key
 * step_key, or NULL when the plan chose it). */
static int plan_steps(const uk_scene *s, uk_plan *p, double dt, const char *step_key)
{
    p->dt = dt;
    p->n_steps = (size_t)ceil(s->time.end / dt - 1e-9);
    UK_CALL(uk_scene_output_every(s, dt, step_key ? step_key : "the plan's step", &p->output_every));
    p->n_records = p->n_steps / p->output_every + 1 + (p->n_steps % p->output_every != 0);
    p->checkpoint_every = s->output.checkpoint_every >= 1 ? (size_t)s->output.checkpoint_every : 1;
    return UK_OK;
}

/* The roof model, built once, and its stability limit. */
static int plan_roof_model(const uk_scene *s, const uk_roof *roof, uk_plan *p)
{
    uk_setup_couple_options(s, &p->couple);
    p->roof_linear = uk_setup_roof_choice(s, &p->roof_reason) == UK_ROOF_MODEL_LINEAR;
    UK_CALL(uk_setup_roof_model(s, roof, p->couple.wall_contact, &p->roof_model));
    const uk_roof_model *m = p->roof_model;
    const uk_roof_modal_report *mr = uk_roof_modal_report_get(m);
    if (mr) {
        p->roof_modes = mr->modes;
        p->roof_cutoff = mr->cutoff;
        p->roof_highest = mr->highest;
        p->roof_setup_s = mr->setup_s;
        p->roof_mesh_frequency = uk_setup_mesh_frequency(s);
        p->roof_patches = mr->patches;
        p->roof_heave = mr->heave;
    }
    p->n_particles = uk_roof_model_count(m);
    p->n_bonds = uk_roof_model_bond_count(m);
    p->roof_dt_crit = m->ops->critical_dt(m->impl);
    UK_CHECK(isfinite(p->roof_dt_crit) && p->roof_dt_crit > 0.0, UK_ERR_NUMERIC,
             "%s: the roof's stability limit is %g s; check roof.material and roof.density", s->file, p->roof_dt_crit);
    const uk_edem *sys = uk_roof_edem_system(m);
    if (sys) {
        uk_edem_dt_report rep;
        uk_edem_dt_report_get(sys, &rep);
        p->roof_dt_particle = rep.particle;
        p->roof_dt_rotation = rep.dt_rotation < rep.dt_translation;
        p->roof_dt_unsealed = rep.dt_unsealed;
    }
    if (mr) {
        /* Verlet on the modes: no contacts to resolve, 0.9 of the limit */
        p->couple.dt_safety = 0.9;
        sys = uk_roof_modal_system(m);
    }
    if (sys) {
        uk_edem_seal_report sr;
        uk_edem_seal_info(sys, &sr);
        p->seal_particles = sr.particles;
        p->seal_layers = sr.layers;
        p->seal_length = sr.length;
        p->seal_k_min = sr.k_min;
        p->seal_k_max = sr.k_max;
        p->seal_c_min = sr.c_min;
        p->seal_c_max = sr.c_max;
    }
    p->roof_dt_from_scene = s->roof.time_step > 0.0;
    return UK_OK;
}

static int roof_step_above_limit(const uk_scene *s, const uk_plan *p, double dt)
{
    return uk_scene_error(s, "roof.time_step", "%g s is above the roof's stability limit %.4g s "
                          "(stiffest spring and smallest particle); use at most that", dt, p->roof_dt_crit);
}

/* The roof alone: roof.time_step or half the limit, shortened so that the
 * output interval is a whole number of steps. */
static int plan_roof_alone(const uk_scene *s, uk_plan *p)
{
    if (p->roof_dt_from_scene) {
        p->roof_dt = s->roof.time_step;
    } else {
        double k = ceil(s->output.interval / (0.5 * p->roof_dt_crit));
        p->roof_dt = s->output.interval / k;
    }
    if (p->roof_dt > p->roof_dt_crit) return roof_step_above_limit(s, p, p->roof_dt);
    p->roof_substeps = 1;
    p->roof_dt_max = p->roof_dt;
    return plan_steps(s, p, p->roof_dt, p->roof_dt_from_scene ? "roof.time_step" : NULL);
}

/* The roof inside each liquid step: sub-steps of at most roof.time_step (or
 * the coupling's fraction of the limit), an even number of them with a
 * nonlinear surface (its predictor samples the roof at mid-step). */
static int plan_roof_substeps(const uk_scene *s, uk_plan *p)
{
    p->roof_dt_max = p->roof_dt_from_scene ? s->roof.time_step : p->couple.dt_safety * p->roof_dt_crit;
    if (p->roof_dt_max > p->roof_dt_crit) return roof_step_above_limit(s, p, p->roof_dt_max);
    p->couple.roof_dt = p->roof_dt_max;
    p->roof_substeps = uk_couple_substeps(p->dt, p->roof_dt_max, p->surface == UK_SURFACE_NONLINEAR);
    p->roof_dt = p->dt / (double)p->roof_substeps;
    return UK_OK;
}

uk_roof_model *uk_plan_take_roof(uk_plan *p)
{
    uk_roof_model *m = p->roof_model;
    p->roof_model = NULL;
    return m;
}

void uk_plan_release(uk_plan *p)
{
    if (p) uk_roof_model_destroy(&p->roof_model);
}

static int plan_make(const uk_scene *s, const uk_mesh *mesh, const uk_roof *roof, uk_plan *p)
{
    p->liquid = s->fluid == UK_FLUID_BEM;
    p->surface = s->free_surface;
    p->roof = s->roof.type != UK_ROOF_NONE;
    p->hydrostatic = p->roof && s->fluid == UK_FLUID_HYDROSTATIC;
    p->excited = s->excitation.type != UK_EXCITE_NONE;
    p->factor_once = p->liquid && p->surface == UK_SURFACE_LINEAR;
    p->first_period = first_period(s, mesh);
    if (p->roof && p->liquid && p->surface == UK_SURFACE_NONLINEAR && !(s->roof.rim_gap > 0.0))
        return uk_scene_error(s, "free_surface", "nonlinear needs a free rim gap (roof.rim_gap > 0); a roof that "
                              "covers the whole surface runs with free_surface: linear");
    uk_setup_liquid_params(s, &p->liquid_params);
    uk_setup_mel_options(s, &p->nonlinear);

    if (p->roof) {
        UK_CHECK(roof, UK_ERR_INPUT, "%s: the scene has a roof but the case file has no particles", s->file);
        UK_CALL(plan_roof_model(s, roof, p));
    }
    if (p->hydrostatic) return plan_roof_alone(s, p);

    p->dt_from_scene = s->time.step > 0.0;
    if (p->dt_from_scene) {
        p->dt = s->time.step;
    } else {
        UK_CHECK(p->first_period > 0.0, UK_ERR_INPUT,
                 "%s: time.step: cannot choose a default step for this tank; give time.step in s", s->file);
        p->dt = p->first_period / 100.0;
        /* shortened so that output.interval is a whole number of steps
         * (output.round: nearest keeps it and rounds the interval) */
        if (s->output.round == UK_ROUND_EXACT) p->dt = s->output.interval / ceil(s->output.interval / p->dt - 1e-9);
        p->dt_shortened = s->output.round == UK_ROUND_EXACT;
    }
    if (p->roof) UK_CALL(plan_roof_substeps(s, p));
    return plan_steps(s, p, p->dt, p->dt_from_scene ? "time.step" : NULL);
}

int uk_plan_make(const uk_scene *s, const uk_mesh *mesh, const uk_roof *roof, uk_plan *p)
{
    memset(p, 0, sizeof *p);
    int status = plan_make(s, mesh, roof, p);
    if (status != UK_OK) uk_plan_release(p);
    return status;
}

void uk_plan_describe(const uk_plan *p, const uk_scene *s, const uk_mesh *mesh, char *buf, size_t len)
{
    size_t used = 0;
#define ADD(...)                                                                       \
    do {                                                                               \
        if (used < len) used += (size_t)snprintf(buf + used, len - used, __VA_ARGS__); \
    } while (0)
    ADD("plan for %s:\n", s->file);
    if (p->liquid) {
        ADD("  liquid     BEM, %zu boundary nodes, %zu triangles\n", mesh ? mesh->n_nodes : 0, mesh ? mesh->n_tris : 0);
        if (p->roof && p->surface == UK_SURFACE_NONLINEAR)
            ADD("  surface    nonlinear with the roof: Lagrangian rim-gap nodes, roof nodes following the roof;\n"
                "             BEM re-assembled and re-factored, responses and added mass rebuilt every liquid step;\n"
                "             RK4 predictor-corrector, smoothing every %d steps (strength %g), volume correction %s;\n"
                "             the roof and the surface exchange velocities once per liquid step: a light roof in\n"
                "             a narrow gap can diverge unless time.step is small (docs/coupling.md section 8)\n",
                s->nonlinear.smoothing_interval, s->nonlinear.smoothing_strength,
                s->nonlinear.volume_correction ? "on" : "off");
        else if (p->surface == UK_SURFACE_LINEAR && p->roof)
            ADD("  surface    linear: geometry fixed at the still level, matrix factored once, response to each\n"
                "             surface and roof node tabulated; the surface moves with the roof's sub-steps\n"
                "             (Stormer-Verlet, one product each)\n");
        else if (p->surface == UK_SURFACE_LINEAR)
            ADD("  surface    linear: geometry fixed at the still level, matrix factored once,\n"
                "             response to each surface node tabulated, RK4 with one product per stage\n");
        else
            ADD("  surface    nonlinear (MEL): Lagrangian surface nodes, RK4, BEM re-assembled and re-factored\n"
                "             each stage (4 per step), smoothing every %d steps (strength %g), volume correction %s\n",
                s->nonlinear.smoothing_interval, s->nonlinear.smoothing_strength,
                s->nonlinear.volume_correction ? "on" : "off");
    } else {
        ADD("  liquid     %s (no BEM)\n", p->hydrostatic ? "hydrostatic stand-in" : "none");
    }
    if (p->roof && !p->hydrostatic)
        ADD("  coupling   %s: %s\n", s->coupling == UK_COUPLING_EXPLICIT ? "explicit" : "implicit",
            s->coupling == UK_COUPLING_EXPLICIT
                ? "pressure from the previous roof evaluation (the thesis's loop; unstable for light roofs)"
                : "roof accelerations and dphi/dt solved together (added-mass operator), docs/coupling.md");
    if (p->roof) {
        ADD("  roof model %s (%s)\n", p->roof_linear ? "linear" : "EDEM", p->roof_reason ? p->roof_reason : "");
        if (p->roof_linear) {
            ADD("  roof       linear %s: %zu particles, %zu pore springs linearised at rest; %zu modes from the\n"
                "             static response to a load on each of %zu patches of %g m (the surface mesh's size), to the\n"
                "             base excitation, and the %d lowest modes (Rayleigh-Ritz), kept up to %.4g Hz\n",
                uk_roof_type_name(s->roof.type), p->n_particles, p->n_bonds, p->roof_modes, p->roof_patches,
                s->mesh.surface_size, 24, p->roof_highest);
            if (s->roof.cutoff_frequency > 0.0)
                ADD("             modes above %.4g Hz left to the static correction (roof.cutoff_frequency)\n",
                    p->roof_cutoff);
            else
                ADD("             modes above %.4g Hz left to the static correction: the larger of 4 x %.4g Hz (the\n"
                    "             highest liquid frequency of the surface mesh) and 6 x %.4g Hz (a bottom particle's heave\n"
                    "             on its buoyancy alone)\n",
                    p->roof_cutoff, p->roof_mesh_frequency, p->roof_heave);
            ADD("             static correction of what the modes leave out at each record; modes in %.2f s;\n"
                "             monitor: rim gap open, bond strain < %g, the roof's rotation < %g rad (roof.model: edem otherwise)\n",
                p->roof_setup_s, s->roof.strain_limit > 0.0 ? s->roof.strain_limit : 0.01,
                s->roof.rotation_limit > 0.0 ? s->roof.rotation_limit : 0.05);
            ADD("             stability limit %.4g s (the highest kept mode)\n", p->roof_dt_crit);
        } else {
            ADD("  roof       EDEM %s: %zu particles, %zu pore springs; stability limit %.4g s (particle %zu, %s)\n",
                uk_roof_type_name(s->roof.type), p->n_particles, p->n_bonds, p->roof_dt_crit, p->roof_dt_particle,
                p->roof_dt_rotation ? "rotation" : "translation");
        }
        if (p->hydrostatic)
            ADD("             step %.4g s = %.2f of the limit%s\n", p->roof_dt, p->roof_dt / p->roof_dt_crit,
                p->roof_dt_from_scene ? " (roof.time_step)" : " (default: at most half the limit)");
        else
            ADD("             %zu sub-step%s of %.4g s = %.2f of the limit in each liquid step (at most %.4g s%s)\n",
                p->roof_substeps, p->roof_substeps == 1 ? "" : "s", p->roof_dt, p->roof_dt / p->roof_dt_crit,
                p->roof_dt_max, p->roof_dt_from_scene ? ", roof.time_step" : " by default");
        const uk_seal_settings *sl = &s->roof.seal;
        if (p->seal_particles > 0) {
            ADD("  seal       K = %g N/m^2, C = %g N s/m^2, mu = %g on %zu rim particles (%d layer%s, rim %.4g m):\n",
                sl->stiffness, sl->damping, sl->friction, p->seal_particles, p->seal_layers,
                p->seal_layers == 1 ? "" : "s", p->seal_length);
            if (p->roof_linear)
                ADD("             k_p %.4g to %.4g N/m, c_p %.4g to %.4g N s/m each; linear: radial spring and dashpot\n",
                    p->seal_k_min, p->seal_k_max, p->seal_c_min, p->seal_c_max);
            else
                ADD("             k_p %.4g to %.4g N/m, c_p %.4g to %.4g N s/m each; the limit without the seal %.4g s\n",
                    p->seal_k_min, p->seal_k_max, p->seal_c_min, p->seal_c_max, p->roof_dt_unsealed);
        } else if (s->roof.rim_gap > 0.0) {
            ADD("  seal       none (roof free to sway up to the rim gap of %g m; roof.seal sets one)\n", s->roof.rim_gap);
        } else {
            ADD("  seal       none (no rim gap: the roof edge meets the wall)\n");
        }
    } else {
        ADD("  roof       none: no particle code runs\n");
    }
    if (s->excitation.type == UK_EXCITE_RECORD) {
        ADD("  excitation record, %zu component%s (m/s^2 = units x scale, less the mean when baseline mean):\n",
            s->excitation.n_components, s->excitation.n_components == 1 ? "" : "s");
        for (size_t i = 0; i < s->excitation.n_components; i++) {
            const uk_record_component *c = &s->excitation.components[i];
            ADD("             %c: %s (%s, %zu samples, dt %.6g s, units %s, scale %g, delay %g s, baseline %s), "
                "peak %.4g m/s^2\n", "xyz"[c->axis], c->file, uk_motion_format_name(c->format), c->motion->n,
                c->motion->dt, uk_motion_units_name(c->units), c->scale, c->delay,
                c->baseline == UK_BASELINE_MEAN ? "mean" : "none", uk_motion_peak(c->motion));
        }
    } else if (s->excitation.type == UK_EXCITE_TABLE && s->excitation.table) {
        const uk_motion *m = s->excitation.table;
        ADD("  excitation table %s (%zu rows, t %g to %g s, as stored at mesh time), peak %.4g m/s^2, along "
            "(%g, %g, %g)\n", s->excitation.file, m->n, m->t[0], m->t[m->n - 1], uk_motion_peak(m),
            s->excitation.axis[0], s->excitation.axis[1], s->excitation.axis[2]);
    } else if (p->excited)
        ADD("  excitation %s along (%g, %g, %g)\n", s->excitation.type == UK_EXCITE_SINE ? "sine" : "table",
            s->excitation.axis[0], s->excitation.axis[1], s->excitation.axis[2]);
    else
        ADD("  excitation none\n");
    ADD("  damping    mu = %g 1/s\n", s->liquid.damping);
    if (p->hydrostatic)
        ADD("  time       %zu roof steps of %.4g s", p->n_steps, p->dt);
    else if (p->roof)
        ADD("  time       %zu liquid steps of %g s, the roof sub-cycling at its own step inside each", p->n_steps,
            p->dt);
    else if (p->dt_from_scene)
        ADD("  time       %zu steps of %g s (time.step)", p->n_steps, p->dt);
    else
        ADD("  time       %zu steps of %.6g s (default: 1/100 of the first period %.4g s%s)", p->n_steps, p->dt,
            p->first_period, p->dt_shortened ? ", shortened to divide output.interval" : "");
    if (p->first_period > 0.0 && !p->hydrostatic) ADD(", %.0f steps per first period", p->first_period / p->dt);
    ADD("\n  output     %zu records, every %zu steps (%.9g s", p->n_records, p->output_every,
        p->output_every * p->dt);
    if (fabs(p->output_every * p->dt - s->output.interval) > 1e-9 * s->output.interval)
        ADD("; output.interval %.9g s rounded to the nearest whole number of steps, output.round: nearest",
            s->output.interval);
    ADD(")\n");
#undef ADD
}
