/* uk_edem_impl — private layout shared by the uk_edem*.c files of the roof. */
#ifndef UK_EDEM_IMPL_H
#define UK_EDEM_IMPL_H

#include <math.h>

#include "uk_edem.h"
#include "uk_vec.h"

/* Work is split into blocks of this many bonds or particles; the sums of
 * floating-point tallies (dissipated power, slip, external work) are taken
 * per block and then over the blocks in order, so they do not depend on the
 * number of threads. */
#define UK_EDEM_BLOCK 512

/* Rows of uk_edem.bond_c, the per-bond constants of the force loop. */
enum {
    UK_BOND_ALPHA, /* r_a / (r_a + r_b): a's share of the centre distance */
    UK_BOND_D0,    /* m, reference centre distance */
    UK_BOND_ROWS
};

/* Columns of uk_edem.bond_types, the spring constants a bond shares with
 * others of its kind (a lattice has few: in-plane and vertical, a column of
 * fewer layers, a pontoon). */
enum {
    UK_BOND_KN, UK_BOND_KS, UK_BOND_KB, UK_BOND_KT, UK_BOND_CN, UK_BOND_CS, UK_BOND_CB, UK_BOND_CT,
    UK_BOND_KBT, /* kb - kt */
    UK_BOND_CBT, /* cb - ct */
    UK_BOND_TYPE_COLS
};

/* From this many pore springs on, the force loop reads the spring constants
 * by kind (less memory traffic once the bonds no longer fit in cache); below
 * it, one row per bond (no indirection). */
#define UK_EDEM_TYPED_MIN_BONDS 16384

/* Fewer particles than this run on the calling thread: a step of a smaller
 * roof takes tens of microseconds, not much more than starting and joining
 * the threads of its three parallel loops (and on a shared machine a thread
 * that waits for a core stalls every step). */
#define UK_EDEM_PARALLEL_MIN 4096

/* A pore spring as found and calibrated at creation; its state (broken,
 * shear spring) and the copies the force loop reads are in the bond_*
 * arrays of uk_edem. */
typedef struct {
    int32_t a, b;        /* particle indices, a < b */
    double d0;           /* m, reference centre distance */
    double kn, ks;       /* N/m */
    double kb, kt;       /* N m/rad */
    double cn, cs;       /* N s/m */
    double cb, ct;       /* N m s/rad */
} uk_edem_bond_t;

typedef struct {
    int32_t a, b;
    int32_t touching;
    double fs[3];        /* N, shear spring force on b */
} uk_edem_pair_t;

struct uk_edem {
    size_t n;
    double *x, *v, *phi, *w;  /* [n][3] */
    double *f, *t;            /* [n][3] internal force and torque at the current state */
    double *f_load;           /* [n][3] constant loads */
    double *x_build;          /* [n][3] positions at the last neighbour build */
    double *r, *m, *inv_m, *I, *inv_I, *area_bottom; /* [n] */
    uint8_t *fix;             /* [n] UK_EDEM_FIX_* mask */

    uk_edem_bond_t *bonds;
    size_t n_bonds, n_broken;
    size_t *adj_start;        /* [n+1] CSR of bonds per particle */
    size_t *adj;              /* [2 n_bonds] bond indices */
    uint32_t *adj_ref;        /* [2 n_bonds] per particle as adj: 2 bond + 1 when the particle is the bond's a */
    /* pore springs as structure of arrays (uk_edem_impl_bonds_pack) */
    int32_t *bond_ia, *bond_ib; /* [n_bonds] particles a < b */
    int32_t *bond_broken;     /* [n_bonds] */
    double *bond_c;           /* [UK_BOND_ROWS][n_bonds] constants */
    int32_t *bond_type;       /* [n_bonds] row of bond_types */
    double *bond_types;       /* [n_bond_types][UK_BOND_TYPE_COLS] spring constants */
    size_t n_bond_types;
    double *bond_rows;        /* [UK_BOND_TYPE_COLS][n_bonds] the same per bond, or NULL: the force
                                 loop reads these when they fit in cache, else the few bond_types */
    double *bond_fs;          /* [3][n_bonds] N, shear spring force on b (incremental) */
    double *bond_f;           /* [3][n_bonds] N, last total force of each bond on its b (a gets -f) */
    double *bond_t;           /* [3][n_bonds] N m, last torque of each bond on its b; on its a it is
                                 -(t + (x_b - x_a) x f), so that the bond exerts no net moment */

    uk_edem_pair_t *pairs, *pairs_old;
    size_t n_pairs, n_pairs_old, cap_pairs;
    size_t *pair_start, *pair_start_old; /* [n+1] */
    size_t n_touching;

    /* cell hash */
    size_t n_hash;
    int64_t *head;            /* [n_hash] */
    int64_t *next;            /* [n] */
    int64_t *cell;            /* [n][3] */
    double cell_size, skin, r_max, r_min;
    int need_rebuild;

    /* walls */
    uk_edem_wall walls[UK_EDEM_MAX_WALLS];
    int n_walls;
    double *wall_fs;          /* [n][n_walls][3] */
    uint8_t *wall_touch;      /* [n][n_walls] */
    uint8_t *wall_near;       /* [n] 1: within skin of a wall at the last neighbour build (else its
                                 wall_touch and wall_fs are 0 and it cannot reach a wall before the next) */
    double *partial;          /* [3 n_blocks] per-block tallies (uk_edem_forces.c, uk_edem_step.c) */
    size_t n_blocks;          /* blocks of UK_EDEM_BLOCK over max(n, n_bonds) */

    /* contact model */
    double kn_c, ks_c, zeta_c, mu;
    uint8_t *walls_faced;     /* [n] walls the particle faces (nearest to them within 2r), for the step limit */

    /* rim seal (uk_edem_seal.c) */
    int seal_disk;            /* 1: radial about the z axis; 0: along seal_dir */
    int seal_detached;        /* 1: the seal exerts no force (uk_edem_seal_detach) */
    double seal_mu;
    size_t n_seal;
    int seal_layers;
    int32_t *seal_particle;   /* [n_seal] */
    int32_t *seal_of;         /* [n] index into the seal arrays, -1 off the rim */
    double *seal_k, *seal_c;  /* [n_seal] N/m, N s/m */
    double *seal_share;       /* [n_seal] m of rim */
    double *seal_dir;         /* [n_seal][3] box: outward unit normal of the nearest side */
    double *seal_rest;        /* [n_seal] m: disk: rest radius; box: rest x.dir */
    double *seal_fs;          /* [n_seal][3] N, stick spring force (incremental) */
    double *seal_f;           /* [n][3] N, total seal force on each particle */

    /* contact tallies (uk_edem_contacts) */
    uk_edem_contacts contacts;
    double contacts_t0;       /* s, sys time at the last reset */

    /* global */
    double gravity, rho_liquid, level, mass_damping, accel_z;
    int linear_buoyancy;
    double break_strain, break_force;
    double time;
    int forces_valid;
    double dissipated, external;
    uk_edem_dt_report dt;
};

/* Pore springs between every pair whose gap is at most gap (m): fills
 * bonds, n_bonds and the per-particle CSR adj_start/adj (allocates; creation only). */
int uk_edem_impl_find_bonds(uk_edem *sys, double gap);

/* The bond_* arrays from the calibrated bonds (allocates; creation only). */
int uk_edem_impl_bonds_pack(uk_edem *sys);

/* top[i] = 1 when no particle is above i within r_i/2 horizontally. */
void uk_edem_impl_top_particles(uk_edem *sys, uint8_t *top);

/* Internal force and torque at the current state into sys->f, sys->t.
 * dt is the displacement time of the shear increments (0 on the first call). */
int uk_edem_impl_forces(uk_edem *sys, double dt);

/* Rebuild the element-spring candidate list (no allocation). */
int uk_edem_impl_neighbours(uk_edem *sys);

/* Turn the stored shear force fs into the plane normal to the unit vector n
 * (keeping its magnitude) and add the increment -k vt dt. */
void uk_edem_impl_shear_update(double *fs, const double *n, const double *vt, double k, double dt);

/* The same, inlined in the force loops; kdt = k dt. */
static inline void uk_edem_impl_shear_rotate(double *fs, const double *n, const double *vt, double kdt)
{
    const double fn = uk_vec_dot(fs, n);
    if (fn != 0.0) {
        const double f2 = uk_vec_dot(fs, fs);
        for (int d = 0; d < 3; d++) fs[d] -= fn * n[d];
        const double g2 = f2 - fn * fn;
        if (g2 > 0 && fn * fn > 1e-14 * f2) {
            const double sc = sqrt(f2 / g2);
            for (int d = 0; d < 3; d++) fs[d] *= sc;
        }
    }
    for (int d = 0; d < 3; d++) fs[d] -= kdt * vt[d];
}

/* Which particles are within skin of a wall (wall_near) at the current
 * positions; clears the wall springs of the others. */
void uk_edem_impl_walls_near(uk_edem *sys);

/* The rim seal: pick the rim particles of the footprint, their shares and
 * springs (k_layer[i]: the particle's layer, 0 = bottom; allocates; creation only). */
int uk_edem_impl_seal_create(uk_edem *sys, const uk_edem_seal *seal, const int *k_layer);
void uk_edem_impl_seal_free(uk_edem *sys);
/* Seal forces at the current state added to sys->f (and into sys->seal_f);
 * dashpot power (W) into *power, slider slip (J) into *slip. */
void uk_edem_impl_seal_forces(uk_edem *sys, double dt, double *power, double *slip);
/* Seal spring energy, J. */
double uk_edem_impl_seal_energy(const uk_edem *sys);

#endif
