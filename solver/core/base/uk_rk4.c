#include "uk_rk4.h"

#include <stdlib.h>

#include "uk_error.h"

struct uk_rk4 {
    size_t n;
    double *k[4];   /* stage rates */
    double *stage;  /* stage state */
};

int uk_rk4_create(size_t n, uk_rk4 **out)
{
    *out = NULL;
    uk_rk4 *rk = calloc(1, sizeof *rk);
    UK_CHECK(rk, UK_ERR_NOMEM, "out of memory");
    rk->n = n;
    int ok = 1;
    for (int s = 0; s < 4; s++) ok &= (rk->k[s] = calloc(n ? n : 1, sizeof(double))) != NULL;
    ok &= (rk->stage = calloc(n ? n : 1, sizeof(double))) != NULL;
    if (!ok) {
        uk_rk4_destroy(&rk);
        return UK_ERROR(UK_ERR_NOMEM, "out of memory for a %zu-value RK4 state", n);
    }
    *out = rk;
    return UK_OK;
}

void uk_rk4_destroy(uk_rk4 **rk)
{
    if (!rk || !*rk) return;
    for (int s = 0; s < 4; s++) free((*rk)->k[s]);
    free((*rk)->stage);
    free(*rk);
    *rk = NULL;
}

int uk_rk4_step(uk_rk4 *rk, double t, double dt, const double *y0, double *y1, uk_rk4_rates f,
                uk_rk4_constrain constrain, void *ctx)
{
    static const double c[4] = {0.0, 0.5, 0.5, 1.0};
    const size_t n = rk->n;
    for (int s = 0; s < 4; s++) {
        const double *y = y0;
        if (s > 0) {
            for (size_t i = 0; i < n; i++) rk->stage[i] = y0[i] + c[s] * dt * rk->k[s - 1][i];
            if (constrain) constrain(ctx, rk->stage);
            y = rk->stage;
        }
        UK_CALL(f(ctx, s, t + c[s] * dt, y, rk->k[s]));
    }
    for (size_t i = 0; i < n; i++)
        y1[i] = y0[i] + dt / 6.0 * (rk->k[0][i] + 2.0 * rk->k[1][i] + 2.0 * rk->k[2][i] + rk->k[3][i]);
    return UK_OK;
}

const double *uk_rk4_stage_rates(const uk_rk4 *rk, int s) { return rk->k[s]; }
double *uk_rk4_scratch(uk_rk4 *rk) { return rk->stage; }
