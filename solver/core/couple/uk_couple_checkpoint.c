/* uk_couple_checkpoint — save or restore the coupled problem's state
 * (uk_ckpt.h): the linear free surface, the added-mass solution the next
 * evaluation or record reads (lagged accelerations, pressures, the last
 * evaluation's data), the forces kept between steps, the counters, then
 * the roof model's own.  Everything else is set up once from the mesh and
 * the roof (tables, maps, factors) or is scratch within an evaluation. */
#include "uk_couple_impl.h"

#include "uk_ckpt.h"
#include "uk_error.h"

int uk_couple_checkpoint(uk_couple *c, uk_ckpt *k)
{
    UK_CHECK(!c->nl, UK_ERR_NOTIMPL, "a run of the nonlinear surface with a roof cannot be checkpointed yet");
    UK_CHECK(c->roof->ops->checkpoint, UK_ERR_NOTIMPL, "a run with the %s roof cannot be checkpointed yet",
             c->roof->ops->name);
    const size_t ns = c->ns, nr = c->nr, np = c->np;
    size_t sizes[3] = {ns, nr, np};
    for (int i = 0; i < 3; i++) {
        size_t v = sizes[i];
        UK_CALL(uk_ckpt_size(k, &v));
        UK_CHECK(v == sizes[i], UK_ERR_INPUT, "checkpoint: a coupled problem of other dimensions (%zu, not %zu)", v,
                 sizes[i]);
    }
    const struct {
        double *p;
        size_t n;
    } arrays[] = {{c->y, 2 * ns},       {c->cb_y, 2 * ns},   {c->cb_phit, ns},     {c->cb_q, nr},
                  {c->cb_phir, nr},     {c->cb_c, nr},       {c->cb_b, nr},        {c->cb_rhs, nr + 1},
                  {c->alpha, nr + 1},   {c->alpha_lag, nr},  {c->pd, nr},          {c->fext, 3 * np},
                  {c->ftot, 3 * np},    {c->fhyd, 3 * np},   {c->acc_tmp, 3 * np}, {c->acc_part, 3 * np},
                  {c->x0, 3 * np},      {&c->surf_t, 1},     {&c->roof_t0, 1},     {&c->t_now, 1},
                  {&c->step_t0, 1},     {&c->step_dt, 1},    {&c->lambda, 1},      {&c->counters.roof_dt, 1}};
    for (size_t i = 0; i < sizeof arrays / sizeof *arrays; i++) UK_CALL(uk_ckpt_doubles(k, arrays[i].p, arrays[i].n));
    UK_CALL(uk_ckpt_bytes(k, &c->have_history, sizeof c->have_history));
    size_t *counts[] = {&c->counters.factorizations, &c->counters.solves, &c->counters.liquid_steps,
                        &c->counters.roof_steps, &c->counters.evaluations};
    for (size_t i = 0; i < sizeof counts / sizeof *counts; i++) UK_CALL(uk_ckpt_size(k, counts[i]));
    return c->roof->ops->checkpoint(c->roof->impl, k);
}
