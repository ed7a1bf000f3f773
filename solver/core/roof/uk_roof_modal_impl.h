/* uk_roof_modal_impl — private layout shared by uk_roof_modal.c (the model,
 * its reduction and steps) and uk_roof_modal_monitor.c (its validity
 * monitor and the seal's forces at the records). */
#ifndef UK_ROOF_MODAL_IMPL_H
#define UK_ROOF_MODAL_IMPL_H

#include "uk_roof_modal.h"
#include "uk_sparse.h"

/* Up to this many coordinates the modes come from LAPACK on the dense matrix. */
#define UK_MODAL_DENSE_MAX 4000
/* The lowest modes in the basis besides the load patterns. */
#define UK_MODAL_LOW 24
/* The default cut-off's multiples (uk_roof_modal_options.cutoff). */
#define UK_MODAL_MESH_FACTOR 4.0
#define UK_MODAL_HEAVE_FACTOR 6.0

typedef struct {
    uk_edem *sys;            /* the EDEM roof at its packed state: bonds, walls, seal */
    uk_roof_modal_options opt;
    uk_roof_modal_report rep;
    size_t np, nd, nm;       /* particles, 6 np, modes */
    double *msq;             /* [nd] sqrt of the diagonal mass (m, m, m, I, I, I per particle) */
    const double *m;         /* [np] kg (the EDEM's) */
    double *xp;              /* [np][3] packed positions */
    double *us;              /* [nd] static balance at t = 0 */
    double *phit, *phir;     /* [3np][nm] translational and rotational rows of the modes */
    double *w2;              /* [nm] rad^2/s^2 */
    double *cm;              /* [nm][nm] modal damping (NULL: none) */
    double *gamma;           /* [3][nm]: Phi_t^T M_t e_d, the base excitation's modal force per m/s^2 */
    double *gaz;             /* [nm]: modal force of the buoyancy's a_z part per m/s^2 */
    double *faz;             /* [np] N per m/s^2 of a_z on the bottom particles (z) */
    double *f0;              /* [nd] forces at the packed state (its imbalance) */
    double *load0;           /* [nd] the imbalance left at the reference state x_p + u_s: f0 - K u_s */
    double *g0;              /* [nm] its modal force */
    double *bond_n0;         /* [B] N, bond normal forces at the packed state */
    uk_sparse *A, *K, *C;    /* scaled stiffness; stiffness and damping (unscaled) */
    uk_sparse_factor *fac;   /* A + sigma I */
    double sigma;
    /* state */
    double *q, *qd, *own, *pf;  /* [nm]: coordinates, velocities, own accelerations, modal caller force */
    double a[3];             /* the step's base acceleration */
    double time;
    int valid;
    const double *fext;      /* the caller's forces of the last evaluation (kept buffer) */
    /* outputs (lazy) */
    double *x, *v, *rot, *f; /* [np][3] */
    int x_ok, v_ok, recovered; /* 1: x (all rows and rot), v (all rows) valid; recovered: with the static correction */
    int setting;               /* 1 while a run of set_velocity calls measures its changes from v as it was before them */
    int xw_ok, vw_ok;        /* 1: the wetted particles' rows of x, v valid */
    int in_step;             /* 1 while the caller's force callback runs: it reads the wetted particles only */
    size_t nw;               /* wetted (bottom-layer) particles: the coupler's forces and readings are theirs */
    int32_t *wet;            /* [nw] their indices */
    double *phitw;           /* [3nw][nm] their rows of phit */
    double *tw;              /* [3nw] scratch */
    double *work, *work2;    /* [nd] */
    double *corr, *utot;     /* [nd] */
    double *wm;              /* [nm] */
    double *radius;          /* [np] m */
    double *seal_e;          /* [np][3] outward seal normal at rest (0 off the rim) */
    double *freq;            /* [nm] Hz */
    size_t n_zero;           /* leading modes of zero frequency (rigid, unrestrained) */
    /* monitor */
    uk_roof_validity val;
    uk_roof_contacts con;
    const uk_roof_model *self;
} modal_roof;

/* At a recovered state (x, rot): the monitor's checks (walls, bond
 * strains, rotations from rest) and the rim seal's radial forces. */
void uk_roof_modal_impl_monitor(modal_roof *r);
/* Bond k's length at the packed state (m) and its change since, to first
 * order in the displacements (the linear roof's kinematics): the extension
 * n0 . (u_b - u_a) along the packed bond's direction n0 (m).  A rigid turn
 * changes no bond's length here; |x_b - x_a| would, by theta^2/2. */
double uk_roof_modal_impl_bond_extension(const modal_roof *r, size_t k, double *packed_length);
void uk_roof_modal_impl_seal_tally(modal_roof *r);

/* Save or restore the model's state (uk_roof_modal_checkpoint.c). */
int uk_roof_modal_impl_checkpoint(modal_roof *r, uk_ckpt *c);

#endif
