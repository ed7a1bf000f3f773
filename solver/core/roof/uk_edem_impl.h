/* uk_edem_impl — private layout shared by uk_edem.c and uk_edem_step.c. */
#ifndef UK_EDEM_IMPL_H
#define UK_EDEM_IMPL_H

#include <math.h>

#include "uk_edem.h"

typedef struct {
    int32_t a, b;        /* particle indices, a < b */
    int32_t broken;
    double d0;           /* m, reference centre distance */
    double kn, ks;       /* N/m */
    double kb, kt;       /* N m/rad */
    double cn, cs;       /* N s/m */
    double cb, ct;       /* N m s/rad */
    double fs[3];        /* N, shear spring force on b (incremental) */
    double f[3];         /* N, last total force on b (output) */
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

    /* contact model */
    double kn_c, ks_c, zeta_c, mu;

    /* global */
    double gravity, rho_liquid, level, mass_damping, accel_z;
    double break_strain, break_force;
    double time;
    int forces_valid;
    double dissipated, external;
    uk_edem_dt_report dt;
};

/* Cell hash: bucket of integer cell (cx, cy, cz); n_hash is a power of 2. */
static inline size_t uk_edem_impl_hash_cell(int64_t cx, int64_t cy, int64_t cz, size_t n_hash)
{
    uint64_t h = (uint64_t)cx * 73856093u ^ (uint64_t)cy * 19349663u ^ (uint64_t)cz * 83492791u;
    h ^= h >> 29;
    return (size_t)(h & (uint64_t)(n_hash - 1));
}

/* Fill head/next/cell for cells of size h (no allocation). */
static inline void uk_edem_impl_hash_build(struct uk_edem *s, double h)
{
    for (size_t k = 0; k < s->n_hash; k++) s->head[k] = -1;
    for (size_t i = 0; i < s->n; i++) {
        int64_t *c = s->cell + 3 * i;
        for (int d = 0; d < 3; d++) c[d] = (int64_t)floor(s->x[3 * i + d] / h);
        size_t k = uk_edem_impl_hash_cell(c[0], c[1], c[2], s->n_hash);
        s->next[i] = s->head[k];
        s->head[k] = (int64_t)i;
    }
}

/* Internal force and torque at the current state into sys->f, sys->t.
 * dt is the displacement time of the shear increments (0 on the first call). */
int uk_edem_impl_forces(uk_edem *sys, double dt);

/* Rebuild the element-spring candidate list (no allocation). */
int uk_edem_impl_neighbours(uk_edem *sys);

#endif
