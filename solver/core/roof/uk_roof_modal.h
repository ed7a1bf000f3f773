/* uk_roof_modal — the linear roof: the EDEM roof linearised at its rest
 * state and reduced to its lowest modes, behind the roof model's ops table
 * (docs/theory.md, "The linear roof").
 *
 * The tangent stiffness K and damping C of every pore spring, the rim
 * seal's radial spring and dashpot and the linear buoyancy (uk_edem_tangent)
 * with the particle masses and inertias M give M u'' + C u' + K u = F.  The
 * modes of K phi = w^2 M phi below a cut-off frequency (shift-invert Lanczos,
 * uk_eigs) carry the dynamics: q'' + Phi^T C Phi q' + W^2 q = Phi^T F, by
 * velocity Verlet at a step set by the highest kept mode, not by the
 * springs.  The static response of the modes left out is added at each
 * record (mode acceleration: u = Phi q + (K^-1 - Phi W^-2 Phi^T) F), so a
 * static load is exact; bond forces follow from the displacements.  The
 * static balance at t = 0 is one linear solve.
 *
 * A validity monitor checks at every record what the linearisation assumes:
 * no particle touches a wall (rim gap open), bond strains and particle
 * rotations below their limits.
 */
#ifndef UK_ROOF_MODAL_H
#define UK_ROOF_MODAL_H

#include "uk_edem.h"
#include "uk_roof_model.h"

typedef struct {
    double patch;           /* m, the load patches' size: the surface mesh's element (the liquid's resolution) */
    double cutoff;          /* Hz: Ritz modes above it are left to the static correction (0: the default, */
    double mesh_frequency;  /* Hz:  the larger of 4 x this, the highest liquid frequency of the surface mesh, */
                            /*      and 6 x the fastest bottom particle's heave on its buoyancy alone) */
    double strain_limit;    /* -, largest bond strain the monitor accepts (0 = 0.01) */
    double rotation_limit;  /* rad, largest rotation of the roof as a whole the monitor accepts (0 = 0.05) */
} uk_roof_modal_options;

/* What the reduction gave (for the plan). */
typedef struct {
    size_t dofs;            /* 6 per particle */
    size_t modes;           /* kept */
    double cutoff;          /* Hz used */
    double heave;           /* Hz, the fastest bottom particle's heave on its buoyancy alone */
    size_t patches;         /* load patches in the basis */
    double highest;         /* Hz, highest kept mode */
    size_t factor_nonzeros; /* of the shifted stiffness' Cholesky factor */
    double setup_s;         /* s, wall time of the linearisation and the modes */
} uk_roof_modal_report;

/* Linearise sys (taken: owned by the model, also on failure) at its packed
 * state with its columns pre-compressed (roof: the packed roof, gravity in
 * m/s^2) and reduce it.  The model's equilibrate then solves the static
 * balance. */
int uk_roof_modal_create(uk_edem *sys, const uk_roof *roof, double gravity, const uk_roof_modal_options *opt,
                         uk_roof_model **out);

/* The EDEM the linear roof linearises (its bonds, seal and walls), or NULL
 * when roof is not the linear roof. */
const uk_edem *uk_roof_modal_system(const uk_roof_model *roof);

/* The reduction's report, or NULL when roof is not the linear roof. */
const uk_roof_modal_report *uk_roof_modal_report_get(const uk_roof_model *roof);

/* The mass-normalised modes (for tests): frequencies [modes] (Hz) and each
 * mode's displacements [modes][n][3] (m) and rotations (rad, into *rotations
 * when not NULL); NULL when not linear. */
const double *uk_roof_modal_frequencies(const uk_roof_model *roof);
const double *uk_roof_modal_shapes(const uk_roof_model *roof, const double **rotations);

#endif
