/* uk_roof_modal_checkpoint — save or restore the linear roof's state
 * (uk_ckpt.h): its modal coordinates and velocities, the step's inputs,
 * the output state and its flags (the next record reads them), the
 * validity monitor's and the seal's tallies.  The reduction (modes,
 * factors, static balance) is set up again identically on resume. */
#include <string.h>

#include "uk_ckpt.h"
#include "uk_error.h"
#include "uk_roof_modal_impl.h"

/* The monitor's `what` as an index (a pointer is no state across processes). */
static int what_io(uk_ckpt *c, const char **what)
{
    static const char *const known[] = {"rim gap closed (a particle touches a wall)", "bond strain", "roof rotation"};
    int32_t k = -1;
    for (int i = 0; i < 3; i++)
        if (*what && strcmp(*what, known[i]) == 0) k = i;
    UK_CHECK(c->restore || !*what || k >= 0, UK_ERR_INPUT, "checkpoint: unknown monitor finding '%s'", *what);
    UK_CALL(uk_ckpt_bytes(c, &k, sizeof k));
    UK_CHECK(k >= -1 && k < 3, UK_ERR_INPUT, "checkpoint: monitor finding %d is not known", (int)k);
    *what = k < 0 ? NULL : known[k];
    return UK_OK;
}

int uk_roof_modal_impl_checkpoint(modal_roof *r, uk_ckpt *c)
{
    size_t sizes[3] = {r->np, r->nm, r->nw};
    for (int i = 0; i < 3; i++) {
        size_t v = sizes[i];
        UK_CALL(uk_ckpt_size(c, &v));
        UK_CHECK(v == sizes[i], UK_ERR_INPUT, "checkpoint: a linear roof of other dimensions (%zu, not %zu)", v,
                 sizes[i]);
    }
    const size_t np = r->np, nm = r->nm, nd = r->nd;
    const struct {
        double *p;
        size_t n;
    } arrays[] = {{r->q, nm},      {r->qd, nm},     {r->own, nm},    {r->pf, nm},    {r->a, 3},
                  {&r->time, 1},   {r->x, 3 * np},  {r->v, 3 * np},  {r->rot, 3 * np}, {r->f, 3 * np},
                  {r->work, nd},   {r->work2, nd},  {r->corr, nd},   {r->utot, nd},  {r->wm, nm}};
    for (size_t i = 0; i < sizeof arrays / sizeof *arrays; i++)
        if (arrays[i].p) UK_CALL(uk_ckpt_doubles(c, arrays[i].p, arrays[i].n));
    int *flags[] = {&r->valid, &r->x_ok, &r->v_ok, &r->recovered, &r->setting, &r->xw_ok, &r->vw_ok, &r->in_step};
    for (size_t i = 0; i < sizeof flags / sizeof *flags; i++) UK_CALL(uk_ckpt_bytes(c, flags[i], sizeof *flags[i]));
    /* the monitor, field by field (its structs have padding) */
    uk_roof_validity *v = &r->val;
    UK_CALL(uk_ckpt_bytes(c, &v->checked, sizeof v->checked));
    UK_CALL(uk_ckpt_bytes(c, &v->held, sizeof v->held));
    UK_CALL(uk_ckpt_size(c, &v->records));
    UK_CALL(uk_ckpt_size(c, &v->particle));
    UK_CALL(what_io(c, &v->what));
    double *vd[] = {&v->t, &v->value, &v->limit, &v->gap_min, &v->gap_closed_t, &v->strain_max, &v->rotation_max};
    for (size_t i = 0; i < sizeof vd / sizeof *vd; i++) UK_CALL(uk_ckpt_doubles(c, vd[i], 1));
    uk_roof_contacts *t = &r->con;
    UK_CALL(uk_ckpt_bytes(c, &t->seal, sizeof t->seal));
    UK_CALL(uk_ckpt_size(c, &t->wall_touching));
    UK_CALL(uk_ckpt_size(c, &t->wall_events));
    UK_CALL(uk_ckpt_size(c, &t->wall_touching_peak));
    double *cd[] = {&t->seal_net, &t->seal_max, &t->wall_max, &t->seal_net_peak, &t->seal_net_peak_t,
                    &t->seal_max_peak, &t->seal_max_peak_t, &t->wall_peak, &t->wall_peak_t};
    for (size_t i = 0; i < sizeof cd / sizeof *cd; i++) UK_CALL(uk_ckpt_doubles(c, cd[i], 1));
    return UK_OK;
}
