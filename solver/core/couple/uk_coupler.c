#include "uk_coupler.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "uk_error.h"

typedef enum { LIQUID_ALONE, ROOF_ALONE, LIQUID_WITH_ROOF } composition;

struct uk_coupler {
    composition kind;
    uk_liquid *liquid;   /* LIQUID_ALONE */
    uk_roof_model *roof; /* ROOF_ALONE */
    uk_couple *couple;   /* LIQUID_WITH_ROOF */
};

static int make(composition kind, uk_coupler **out)
{
    *out = calloc(1, sizeof **out);
    UK_CHECK(*out, UK_ERR_NOMEM, "out of memory");
    (*out)->kind = kind;
    return UK_OK;
}

int uk_coupler_liquid(uk_liquid *liquid, uk_coupler **out)
{
    *out = NULL;
    int status = liquid ? make(LIQUID_ALONE, out) : UK_ERROR(UK_ERR_INPUT, "coupler: no liquid model");
    if (status != UK_OK) uk_liquid_destroy(&liquid);
    else (*out)->liquid = liquid;
    return status;
}

int uk_coupler_roof(uk_roof_model *roof, uk_coupler **out)
{
    *out = NULL;
    int status = roof ? make(ROOF_ALONE, out) : UK_ERROR(UK_ERR_INPUT, "coupler: no roof model");
    /* the first record shows the forces of the initial state */
    if (status == UK_OK) status = roof->ops->refresh(roof->impl);
    if (status != UK_OK) {
        uk_roof_model_destroy(&roof);
        uk_coupler_destroy(out);
    } else {
        (*out)->roof = roof;
    }
    return status;
}

int uk_coupler_added_mass(uk_couple *couple, uk_coupler **out)
{
    *out = NULL;
    int status = couple ? make(LIQUID_WITH_ROOF, out) : UK_ERROR(UK_ERR_INPUT, "coupler: no coupled problem");
    if (status != UK_OK) uk_couple_destroy(&couple);
    else (*out)->couple = couple;
    return status;
}

void uk_coupler_destroy(uk_coupler **cp)
{
    if (!cp || !*cp) return;
    uk_liquid_destroy(&(*cp)->liquid);
    uk_roof_model_destroy(&(*cp)->roof);
    uk_couple_destroy(&(*cp)->couple);
    free(*cp);
    *cp = NULL;
}

int uk_coupler_step(uk_coupler *cp, double t, double dt, const uk_excite *ex)
{
    switch (cp->kind) {
    case LIQUID_ALONE: return cp->liquid->ops->step(cp->liquid->impl, t, dt, ex);
    case LIQUID_WITH_ROOF: return uk_couple_step(cp->couple, t, dt, ex);
    default: {
        double a[3];
        uk_excite_eval(ex, t, a);
        return cp->roof->ops->step(cp->roof->impl, dt, a, NULL, NULL, NULL, cp->roof, 0);
    }
    }
}

int uk_coupler_has_liquid(const uk_coupler *cp) { return cp->kind != ROOF_ALONE; }

int uk_coupler_fields_at(uk_coupler *cp, double t, const uk_excite *ex, uk_surface_fields *out)
{
    switch (cp->kind) {
    case LIQUID_ALONE: return cp->liquid->ops->fields_at(cp->liquid->impl, t, ex, out);
    case LIQUID_WITH_ROOF: return uk_couple_fields_at(cp->couple, t, ex, out);
    default: return UK_ERROR(UK_ERR_INPUT, "coupler: the roof alone has no liquid fields");
    }
}

double uk_coupler_max_abs_eta(const uk_coupler *cp)
{
    if (cp->kind == LIQUID_ALONE) return uk_liquid_max_abs_eta(cp->liquid);
    if (cp->kind != LIQUID_WITH_ROOF) return 0.0;
    const size_t n = uk_couple_surface_count(cp->couple);
    const double *eta = uk_couple_surface_elevation(cp->couple);
    double worst = 0.0;
    for (size_t i = 0; i < n; i++) worst = fmax(worst, fabs(eta[i]));
    return worst;
}

const uk_roof_model *uk_coupler_roof_model(const uk_coupler *cp)
{
    return cp->kind == ROOF_ALONE ? cp->roof : cp->kind == LIQUID_WITH_ROOF ? uk_couple_roof_model(cp->couple) : NULL;
}

const double *uk_coupler_roof_forces(const uk_coupler *cp)
{
    if (cp->kind == ROOF_ALONE) return uk_roof_model_forces(cp->roof);
    return cp->kind == LIQUID_WITH_ROOF ? uk_couple_roof_forces(cp->couple) : NULL;
}

uk_couple *uk_coupler_couple(const uk_coupler *cp) { return cp->kind == LIQUID_WITH_ROOF ? cp->couple : NULL; }

void uk_coupler_counters_get(const uk_coupler *cp, uk_coupler_counters *out)
{
    memset(out, 0, sizeof *out);
    if (cp->kind == LIQUID_ALONE) {
        const uk_surface_counters *c = cp->liquid->ops->counters(cp->liquid->impl);
        out->factorizations = c->factorizations;
        out->solves = c->solves;
        out->products = c->products;
    } else if (cp->kind == LIQUID_WITH_ROOF) {
        const uk_couple_counters *c = uk_couple_counters_get(cp->couple);
        out->factorizations = c->factorizations;
        out->solves = c->solves;
        out->roof_steps = c->roof_steps;
        out->roof_dt = c->roof_dt;
    }
}

int uk_coupler_checkpoint(uk_coupler *cp, uk_ckpt *c)
{
    switch (cp->kind) {
    case LIQUID_ALONE:
        UK_CHECK(cp->liquid->ops->checkpoint, UK_ERR_NOTIMPL, "a run of the %s free surface cannot be checkpointed "
                 "yet (only the linear one)", cp->liquid->ops->name);
        return cp->liquid->ops->checkpoint(cp->liquid->impl, c);
    case LIQUID_WITH_ROOF: return uk_couple_checkpoint(cp->couple, c);
    default:
        UK_CHECK(cp->roof->ops->checkpoint, UK_ERR_NOTIMPL, "a run of the %s roof cannot be checkpointed yet",
                 cp->roof->ops->name);
        return cp->roof->ops->checkpoint(cp->roof->impl, c);
    }
}
