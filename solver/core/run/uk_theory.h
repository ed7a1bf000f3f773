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

/* Linear-theory base shear (N) of the rigid tank under the scene's horizontal
 * excitation from rest, at the n increasing times t (s): force[2k], force[2k+1]
 * = the x and y force of the liquid on the tank (wall; the bottom adds no
 * shear), impulsive -rho V a plus the sloshing modes' part (docs/theory.md,
 * "Base shear").  Same modes and integration as uk_theory_elevation.
 * UK_ERR_INPUT for geo tanks. */
int uk_theory_base_shear(const uk_scene *scene, int n_modes, size_t n, const double *t, double *force);

/* Limp floating roof (docs/coupling.md, section 9): a membrane of areal mass
 * m_s without stiffness over the middle of the surface, a free surface in the
 * rim gap, linear potential flow.  Plain numbers, no scene. */
typedef struct {
    uk_tank_shape shape; /* UK_TANK_CYLINDER: radius R, roof over r < R - gap, modes J1(k_n r) cos(theta);
                            UK_TANK_BOX: 2D slab of length L along x, roof over |x| < L/2 - gap,
                            modes sin(n pi x / L), n odd */
    double size;    /* cylinder radius R or box length L (m) */
    double depth;   /* liquid depth under the roof h' = depth - draft (m) */
    double gap;     /* rim gap between roof and wall, 0 <= gap <= R or L/2 (m) */
    double mass;    /* areal mass of the roof m_s (kg/m^2), >= 0 */
    double rho;     /* liquid density (kg/m^3) */
    double g;       /* gravity (m/s^2) */
    int n_terms;    /* modes in the Galerkin sum (60-120 converge to ~5 digits) */
} uk_theory_roof;

/* Lowest antisymmetric (cylinder m = 1, box first odd) sloshing frequency in
 * rad/s of the tank with a limp roof: the smallest eigenvalue of the Galerkin
 * pencil on the bare-tank modes.  UK_ERR_INPUT for bad inputs. */
int uk_theory_roof_frequency(const uk_theory_roof *in, double *omega);

/* The same for a roof covering the whole surface (gap ignored), closed form:
 * omega^2 = g k tanh(k h') / (1 + m_s k tanh(k h') / rho), k = eps_1 / R or
 * pi / L.  UK_ERR_INPUT for bad inputs. */
int uk_theory_roof_full_cover(const uk_theory_roof *in, double *omega);

/* 1 when the theory applies to the scene (cylinder or box tank, no roof). */
int uk_theory_applies(const uk_scene *scene);

#endif
