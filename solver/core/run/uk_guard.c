#include "uk_guard.h"

#include <math.h>

#include "uk_error.h"

void uk_guard_init(uk_guard *g, const uk_scene *scene)
{
    g->file = scene->file;
    g->wall_top = scene->tank.height - scene->tank.liquid_depth;
    g->volume0 = 0.0;
}

/* The first non-finite entry of a[n*stride], its index in *at; 0 when all are finite. */
static int non_finite(const double *a, size_t n, size_t stride, size_t *at)
{
    for (size_t i = 0; a && i < n * stride; i++)
        if (!isfinite(a[i])) {
            *at = i / stride;
            return 1;
        }
    return 0;
}

static const char *blown_up_advice =
    "the run blew up: reduce time.step (or leave it to the default), the excitation amplitude or the roof load";

int uk_guard_liquid(uk_guard *g, const uk_surface_fields *f, size_t n, size_t step, double t)
{
    const struct {
        const char *name;
        const double *a;
        size_t stride;
    } fields[] = {{"eta", f->eta, 1},       {"phi", f->phi, 1},           {"q", f->q, 1},
                  {"pressure", f->pressure, 1}, {"velocity", f->velocity, 3}, {"node position", f->nodes, 3}};
    size_t at = 0;
    for (size_t k = 0; k < sizeof fields / sizeof *fields; k++)
        if (non_finite(fields[k].a, n, fields[k].stride, &at))
            return UK_ERROR(UK_ERR_NUMERIC, "%s: step %zu, t = %.6g s: %s at node %zu is not finite: %s", g->file,
                            step, t, fields[k].name, at, blown_up_advice);
    for (int k = 0; k < 3; k++)
        if (!isfinite(f->energy[k]))
            return UK_ERROR(UK_ERR_NUMERIC, "%s: step %zu, t = %.6g s: the liquid's %s energy is %g J: %s", g->file,
                            step, t, k == 0 ? "kinetic" : k == 1 ? "potential" : "total", f->energy[k],
                            blown_up_advice);
    size_t top = 0;
    for (size_t i = 1; i < n; i++)
        if (f->eta[i] > f->eta[top]) top = i;
    if (n > 0 && f->eta[top] > g->wall_top)
        return UK_ERROR(UK_ERR_NUMERIC,
                        "%s: step %zu, t = %.6g s: the wave leaves the tank: eta = %.4g m at node %zu (%.4g, %.4g) "
                        "is above the wall top %.4g m (tank.height - tank.liquid_depth); raise tank.height or lower "
                        "the excitation (the overflow is not modelled)",
                        g->file, step, t, f->eta[top], top, f->nodes[3 * top], f->nodes[3 * top + 1], g->wall_top);
    if (g->volume0 == 0.0) {
        g->volume0 = f->volume;
        return UK_OK;
    }
    double drift = (f->volume - g->volume0) / g->volume0;
    if (!isfinite(drift) || fabs(drift) > UK_GUARD_VOLUME_DRIFT)
        return UK_ERROR(UK_ERR_NUMERIC,
                        "%s: step %zu, t = %.6g s: the liquid volume drifted by %+.3g %% (from %.6g to %.6g m^3; "
                        "the bound is %g %%): reduce time.step or mesh.surface_size, or turn on "
                        "nonlinear.volume_correction",
                        g->file, step, t, 100.0 * drift, g->volume0, f->volume, 100.0 * UK_GUARD_VOLUME_DRIFT);
    return UK_OK;
}

int uk_guard_roof(const uk_guard *g, const uk_roof_model *roof, size_t step, double t)
{
    const size_t n = uk_roof_model_count(roof);
    size_t at = 0;
    if (non_finite(uk_roof_model_positions(roof), n, 3, &at) || non_finite(uk_roof_model_velocities(roof), n, 3, &at))
        return UK_ERROR(UK_ERR_NUMERIC, "%s: step %zu, t = %.6g s: the roof's particle %zu is not finite (position or "
                        "velocity): %s", g->file, step, t, at, blown_up_advice);
    return UK_OK;
}
