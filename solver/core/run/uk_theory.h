/* uk_theory — linear sloshing theory for checks (design notes, section 4).
 *
 * Cylinder of radius R, depth h: modes J1(k_n r) cos(theta), k_n = eps_n / R,
 * eps_n the roots of J1'; box of length L (x) and width W (y): modes
 * cos(n pi (x + L/2) / L), n odd, for excitation along x (likewise along y).
 * omega_n^2 = g k_n tanh(k_n h).  A horizontal base acceleration a(t) drives
 * each mode as  y_n'' + mu y_n' + omega_n^2 y_n = -(omega_n^2 / g) b_n a(t),
 * where b_n are the modal coefficients of x (so that a slow a gives the
 * quasi-static tilt eta = -a x / g), and the surface elevation is
 * eta = sum_n y_n(t) shape_n(x, y).
 */
#ifndef UK_THEORY_H
#define UK_THEORY_H

#include <stddef.h>

#include "uk_scene.h"

/* n-th positive root of J1' (n = 1, 2, ...): 1.841184, 5.331443, 8.536316, ... */
double uk_theory_j1prime_root(int n);

/* First antisymmetric sloshing frequency omega_1 in rad/s of the scene's tank
 * (cylinder: eps_1; box: the mode along the excitation's horizontal axis,
 * along x when the excitation has none).  UK_ERR_INPUT for geo tanks. */
int uk_theory_first_frequency(const uk_scene *scene, double *omega);

/* Linear-theory surface elevation (m) at (x, y) at the n increasing times
 * t[0..n-1] (s) for the scene's tank, horizontal excitation from rest, and
 * damping liquid.damping.  n_modes modes per direction (12 is plenty: the
 * coefficients fall as 1/n^2).  Modal equations are integrated with RK4 at a
 * step of 1/400 of the shortest modal period.  UK_ERR_INPUT for geo tanks. */
int uk_theory_elevation(const uk_scene *scene, double x, double y, int n_modes,
                        size_t n, const double *t, double *eta);

/* 1 when the theory applies to the scene (cylinder or box tank, no roof). */
int uk_theory_applies(const uk_scene *scene);

#endif
