#include "uk_liquid.h"

#include <math.h>
#include <stdlib.h>

#include "uk_error.h"

static int lin_step(void *impl, double t, double dt, const uk_excite *ex) { return uk_surface_step(impl, t, dt, ex); }
static int lin_fields(void *impl, double t, const uk_excite *ex, uk_surface_fields *out)
{
    return uk_surface_fields_at(impl, t, ex, out);
}
static int lin_stable_dt(void *impl, double *dt_max) { return uk_surface_stable_dt(impl, dt_max); }
static size_t lin_count(const void *impl) { return uk_surface_count(impl); }
static const double *lin_eta(const void *impl) { return uk_surface_elevation(impl); }
static const uk_surface_counters *lin_counters(const void *impl) { return uk_surface_counters_get(impl); }
static void lin_destroy(void *impl)
{
    uk_surface *s = impl;
    uk_surface_destroy(&s);
}

static int lin_checkpoint(void *impl, uk_ckpt *c) { return uk_surface_checkpoint(impl, c); }

static const uk_liquid_ops linear_ops = {"linear", lin_step, lin_fields, lin_stable_dt, lin_count,
                                         lin_eta, lin_counters, lin_destroy, lin_checkpoint};

static int mel_step(void *impl, double t, double dt, const uk_excite *ex) { return uk_mel_step(impl, t, dt, ex); }
static int mel_fields(void *impl, double t, const uk_excite *ex, uk_surface_fields *out)
{
    return uk_mel_fields_at(impl, t, ex, out);
}
/* at rest: no vertical base acceleration in the limit */
static int mel_stable_dt(void *impl, double *dt_max) { return uk_mel_stable_dt(impl, 0.0, dt_max); }
static size_t mel_count(const void *impl) { return uk_mel_count(impl); }
static const double *mel_eta(const void *impl) { return uk_mel_elevation(impl); }
static const uk_surface_counters *mel_counters(const void *impl) { return uk_mel_counters_get(impl); }
static void mel_destroy(void *impl)
{
    uk_mel *m = impl;
    uk_mel_destroy(&m);
}

static int mel_checkpoint(void *impl, uk_ckpt *c) { return uk_mel_checkpoint(impl, c); }

static const uk_liquid_ops nonlinear_ops = {"nonlinear (MEL)", mel_step, mel_fields, mel_stable_dt, mel_count,
                                            mel_eta, mel_counters, mel_destroy, mel_checkpoint};

static int wrap(const uk_liquid_ops *ops, void *impl, uk_liquid **out)
{
    *out = NULL;
    uk_liquid *l = calloc(1, sizeof *l);
    if (!l) {
        ops->destroy(impl);
        return UK_ERROR(UK_ERR_NOMEM, "out of memory");
    }
    l->ops = ops;
    l->impl = impl;
    *out = l;
    return UK_OK;
}

int uk_liquid_linear(uk_surface *surface, uk_liquid **out) { return wrap(&linear_ops, surface, out); }
int uk_liquid_nonlinear(uk_mel *mel, uk_liquid **out) { return wrap(&nonlinear_ops, mel, out); }

void uk_liquid_destroy(uk_liquid **liquid)
{
    if (!liquid || !*liquid) return;
    (*liquid)->ops->destroy((*liquid)->impl);
    free(*liquid);
    *liquid = NULL;
}

double uk_liquid_max_abs_eta(const uk_liquid *liquid)
{
    const size_t n = liquid->ops->surface_count(liquid->impl);
    const double *eta = liquid->ops->surface_elevation(liquid->impl);
    double worst = 0.0;
    for (size_t i = 0; i < n; i++) worst = fmax(worst, fabs(eta[i]));
    return worst;
}
