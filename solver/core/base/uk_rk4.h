/* uk_rk4 — the one classical fourth-order Runge-Kutta step of the project,
 * over a right-hand-side callback (the model of GSL's gsl_odeiv2_step_type:
 * the stepper owns its stage buffers, the model owns its rates).
 *
 *   y1 = y0 + dt/6 (k1 + 2 k2 + 2 k3 + k4),
 *   k_s = f(t + c_s dt, y0 + c_s dt k_{s-1}),  c = (0, 1/2, 1/2, 1).
 *
 * A model whose state must stay on a constraint (contact-line nodes on the
 * wall) passes a `constrain` callback, applied to every stage state before
 * its rates are evaluated.  No allocation inside uk_rk4_step.
 */
#ifndef UK_RK4_H
#define UK_RK4_H

#include <stddef.h>

typedef struct uk_rk4 uk_rk4;

/* dydt = f(t, y) at stage `stage` (0..3: the model may take stage-dependent
 * inputs, e.g. boundary data at t, t + dt/2, t + dt). */
typedef int (*uk_rk4_rates)(void *ctx, int stage, double t, const double *y, double *dydt);
/* Project a stage state onto the model's constraints (in place); may be NULL. */
typedef void (*uk_rk4_constrain)(void *ctx, double *y);

/* A stepper for states of n doubles. */
int uk_rk4_create(size_t n, uk_rk4 **out);
void uk_rk4_destroy(uk_rk4 **rk);

/* One step from y0 at t over dt into y1 (y1 may be y0).  A failing rate
 * evaluation stops the step with its status (y1 untouched). */
int uk_rk4_step(uk_rk4 *rk, double t, double dt, const double *y0, double *y1, uk_rk4_rates f,
                uk_rk4_constrain constrain, void *ctx);

/* The rates of stage s (0..3) of the last step (k1 = the rates at y0, t). */
const double *uk_rk4_stage_rates(const uk_rk4 *rk, int s);

/* n doubles of scratch, free between steps (e.g. for a power iteration). */
double *uk_rk4_scratch(uk_rk4 *rk);

#endif
