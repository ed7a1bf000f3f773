/* uk_excite — the base acceleration a(t) of the tank, m/s^2.
 *
 * a(t) = s(t) * axis, where s(t) is a sine (amplitude sin(2 pi f t + phase))
 * or a table read from a file (two columns t, a; linear between samples,
 * zero before the first sample and after the last). */
#ifndef UK_EXCITE_H
#define UK_EXCITE_H

#include <stddef.h>

struct uk_scene;

typedef struct uk_excite uk_excite;

/* Build a(t) from the scene's excitation section (reads the table file). */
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

/* Largest |s(t)| (sine: |amplitude|; table: max |a_i|), m/s^2. */
double uk_excite_peak(const uk_excite *ex);

/* Table samples (0 for sine/none). */
size_t uk_excite_samples(const uk_excite *ex);

#endif
