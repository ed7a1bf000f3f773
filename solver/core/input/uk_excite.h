/* uk_excite — the base acceleration a(t) of the tank, m/s^2.
 *
 * none: 0.  sine: amplitude sin(2 pi f t + phase) along axis.  table: a
 * two-column file (t, a in m/s^2; linear between samples, zero before the
 * first sample and after the last) along axis.  record: up to three recorded
 * components (uk_motion), each along its own axis x, y or z, already in
 * m/s^2 after units, scale, delay and baseline (the scene did that). */
#ifndef UK_EXCITE_H
#define UK_EXCITE_H

#include <stddef.h>

#include "uk_motion.h"

struct uk_scene;

typedef struct uk_excite uk_excite;

/* Build a(t) from the scene's excitation section (copies the table's rows
 * and a record's processed samples, both read with the scene). */
int uk_excite_create(const struct uk_scene *scene, uk_excite **out);
void uk_excite_destroy(uk_excite **ex);

/* The acceleration vector at time t (s). */
void uk_excite_eval(const uk_excite *ex, double t, double a[3]);

/* The potential of gravity and the base acceleration per unit mass in the
 * tank frame at (x, y, z), m^2/s^2: (g + a_z) z + a_x x + a_y y.  The one
 * place the excitation enters the dynamic condition and the pressure. */
static inline double uk_excite_potential(double g, const double a[3], double x, double y, double z)
{
    return (g + a[2]) * z + a[0] * x + a[1] * y;
}

/* Largest |s(t)| (sine: |amplitude|; table: max |a_i|; record: the largest
 * max |a_i| of its components), m/s^2. */
double uk_excite_peak(const uk_excite *ex);

/* Samples (table: its rows; record: the longest component's; 0 for sine/none). */
size_t uk_excite_samples(const uk_excite *ex);

/* The sampled components: a table is one component along its axis vector,
 * a record one per axis given; none and sine have none. */
size_t uk_excite_component_count(const uk_excite *ex);
/* Component i (< count): its samples in m/s^2 and its direction (unit axis
 * for a record, the scene's axis vector for a table). NULL when out of range. */
const uk_motion *uk_excite_component(const uk_excite *ex, size_t i, double axis[3]);

#endif
