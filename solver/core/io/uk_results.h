/* uk_results — names and shapes of the time series in a results file, the
 * contract between ukiyane-solve (writer) and ukiyane-post (reader).
 * Storage is uk_h5io's results file: /results/<name> float64 [T, ...] with
 * /results/time [T] in s; the initial case (/mesh, /roof, /scene) is in the
 * same file.  N = mesh nodes, P = roof particles, B = bonds, K = probes.
 */
#ifndef UK_RESULTS_H
#define UK_RESULTS_H

/* Liquid (every scene with fluid: bem) */
#define UK_RESULTS_NODES "nodes"           /* [N,3] m, boundary node positions (surface nodes moved) */
#define UK_RESULTS_PHI "phi"               /* [N] m^2/s, velocity potential (tank frame) */
#define UK_RESULTS_Q "q"                   /* [N] m/s, dphi/dn (outward); at multiple nodes the surface copy's */
#define UK_RESULTS_ETA "eta"               /* [N] m, elevation above the still level (surface and roof nodes; 0 elsewhere) */
#define UK_RESULTS_PRESSURE "pressure"     /* [N] Pa, gauge pressure (hydrostatic included; 0 on the free surface) */
#define UK_RESULTS_VELOCITY "velocity"     /* [N,3] m/s, liquid velocity grad(phi) (tank frame) */
#define UK_RESULTS_ENERGY "energy"         /* [3] J: kinetic, potential, total */
#define UK_RESULTS_VOLUME "volume"         /* [] m^3, liquid volume */

/* Every scene */
#define UK_RESULTS_ACCELERATION "acceleration" /* [3] m/s^2, base acceleration a(t) */

/* Roof (scenes with a roof) */
#define UK_RESULTS_ROOF_POSITIONS "roof_positions"   /* [P,3] m */
#define UK_RESULTS_ROOF_VELOCITIES "roof_velocities" /* [P,3] m/s */
#define UK_RESULTS_ROOF_ROTATIONS "roof_rotations"   /* [P,3] rad, rotation vector */
#define UK_RESULTS_ROOF_FORCES "roof_forces"         /* [P,3] N, total force on each particle */
#define UK_RESULTS_BOND_FORCES "bond_forces"         /* [B] N, normal force of each pore spring (tension > 0) */

#endif
