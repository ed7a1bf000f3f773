/* uk_couple_impl — private layout shared by uk_couple.c and uk_couple_step.c. */
#ifndef UK_COUPLE_IMPL_H
#define UK_COUPLE_IMPL_H

#include <stdint.h>

#include "uk_bem.h"
#include "uk_couple.h"
#include "uk_field.h"

struct uk_couple {
    uk_couple_options opt;
    double g, rho, mu;
    double draft, footprint, roof_mass; /* m, m^2, kg */
    const uk_mesh *mesh;
    uk_bem_plan *bem;
    const uk_bem_nodes *nodes;
    size_t n, ns, nr;       /* BEM nodes, free-surface nodes, wetted roof nodes */
    int pure;               /* full cover: pure Neumann, volume constraint */
    int32_t *surf, *rnode;  /* [ns], [nr] BEM node of each */
    int32_t *rid;           /* [n] roof index of a BEM node or -1 */
    double *xs, *xr;        /* [ns][3], [nr][3] m */
    double *nr_normal;      /* [nr][3] out of the liquid */
    uint8_t *edge;          /* [nr] 1 on the roof's vertical edge */
    /* response tables (column-major, entries: phi on Neumann, q on Dirichlet nodes) */
    double *tphi;           /* [ns][n] for phi = 1 at a surface node */
    double *tq;             /* [nr][n] for q = 1 at a roof node */
    double *D, *Q;          /* ns x ns, ns x nr: surface q from surface phi, roof q */
    double *P, *Rr;         /* nr x ns, nr x nr: roof phi from surface phi, roof q */
    double *compat;         /* [nr] full cover: discrete flux of a unit roof q (constraint row) */
    double compat_scale;
    /* added mass */
    double *T;              /* nr x nr: node normal accelerations from unit node pressures */
    double *unit_f;         /* [nr] T applied to a uniform unit pressure */
    double *K;              /* (nr + pure)^2 LU factors of the implicit system */
    int *ipiv;
    /* roof */
    uk_roof_model *roof;    /* owned */
    double roof_dt;
    size_t np, nb;
    int32_t *bottom;        /* [nb] bottom-layer particles */
    double *share;          /* [np] m^2 wetted area of each bottom particle's cell (uk_couple_map.c) */
    double share_uniform;   /* m^2 the roof model's buoyancy share: footprint / bottom particles */
    double *x0;             /* [np][3] m reference (rest) positions */
    size_t *w_start;        /* [nr + 1] map rows: node i's particles w_part, weights w_val (sum 1) */
    int32_t *w_part;
    double *w_val;
    double *dep;            /* [nr] m^2 integral of node i's hat over the roof (sum of its cell parts) */
    double roof_t0;         /* s, the roof model's time at coupled t = 0 (after settling) */
    /* liquid state */
    double *y;              /* [2 ns] (eta, phi) at surf_t */
    double *eta, *phi;      /* [ns] views into y */
    double surf_t;          /* s, the time of the linear surface state (it moves with the roof's sub-steps) */
    int have_history;
    double t_now, step_t0, step_dt;
    const uk_excite *ex;
    /* roof force evaluation */
    double *cb_y;           /* [2 ns] (eta, phi) interpolated at an evaluation; cb_eta, cb_phi view it */
    double *cb_eta, *cb_phi, *cb_phit, *cb_q, *cb_phir, *cb_c, *cb_b, *cb_rhs;
    double *alpha, *alpha_lag, *pd; /* [nr(+1)] node normal accelerations, dynamic pressure */
    double lambda;          /* Pa, full-cover mean-pressure multiplier */
    double *fext, *ftot, *acc_tmp;  /* [np][3] */
    double *acc_part;       /* [np][3] particle accelerations (uk_couple_impl_node_accel) */
    double *fhyd;           /* [np][3] N hydrostatic cell correction (uk_couple_step.c) */
    /* fields */
    uk_field_buffers fb;    /* the fields on the mesh nodes */
    double *phi_all, *q_all, *phit_all, *nd_disp, *t1, *t2;
    double volume0;
    uk_couple_counters counters;
    /* rebuild workspaces (the nonlinear mode re-tabulates every liquid step) */
    double *tab_phi, *tab_q;  /* [ns + nr][n] right-hand sides */
    double *TR;               /* nr x nr */
    double *eig_a, *eig_w, *eig_work; /* k x k, k, lwork (k = max(nr, ns)): symmetric eigen-decompositions */
    int eig_lwork;
    size_t clipped_r;         /* negative eigenvalues of the roof block set to 0 at the last build */
    double clipped_r_max;     /* largest |negative eigenvalue| / largest eigenvalue so far */
    /* ---- nonlinear surface mode ---- */
    int nl;                   /* 1: free_surface nonlinear (nodes move, tables rebuilt each step) */
    uk_mesh *own_mesh;        /* the moved copy (c->mesh points to it) */
    struct uk_couple_nl *nls; /* its state (uk_couple_nl.c), NULL in the linear mode */
};

/* The particle <-> node maps (uk_couple_map.c): rows w_* and dep, and the
 * cell areas share, from the rest positions x0 of the bottom particles
 * (lattice spacing in m for the search grid and the quadrature). */
int uk_couple_impl_build_maps(uk_couple *c, double spacing);

/* Forces (N, [np][3], zero off the bottom layer) on the particles from node
 * pressures p [nr]: the transposed map (each node's force w_i p_i n_i shared
 * by its row's weights). */
void uk_couple_impl_pressure_forces(const uk_couple *c, const double *p, double *f);

/* Roof-node normal accelerations alpha [nr] = N W A f for forces f [np][3]
 * with A the roof model's accelerations (uk_roof_ops.accelerations; state:
 * plus the model's own at its last evaluation). */
void uk_couple_impl_node_accel(const uk_couple *c, const double *f, int state, double *alpha);

/* The roof force evaluation (the roof step's force callback; ctx = c). */
int uk_couple_impl_force_cb(void *ctx, const uk_roof_model *roof, const double ab[3], double *fext);

/* The roof's m sub-steps of h from t inside a liquid step (the force from
 * uk_couple_impl_force_cb); sample(c, mid) after sub-step m/2 (m > 1) and
 * sample(c, end) after the last; with m = 1, mid = (start + end)/2 (n values). */
int uk_couple_impl_subcycle(uk_couple *c, const uk_excite *ex, double t, double h, size_t m,
                            void (*sample)(const uk_couple *, double *), size_t n, const double *start, double *mid,
                            double *end);

/* Block B (k x k, column-major) whose W B is symmetric (weights at BEM nodes
 * idx): negative eigenvalues of W^1/2 B W^-1/2 set to 0.  *clipped gets
 * their count, *worst the largest |negative| / largest eigenvalue so far. */
int uk_couple_impl_clip_negative(uk_couple *c, size_t k, double *B, const int32_t *idx, size_t *clipped, double *worst);

/* The BEM response tables, their reciprocity and the added-mass system on
 * the plan's current geometry (allocated on the first call only). */
int uk_couple_impl_tables(uk_couple *c);

/* All-node solution for surface data sdat [ns] and roof data rdat [nr]:
 * phi (all nodes) and q (may be NULL). */
void uk_couple_impl_solve_all(uk_couple *c, const double *sdat, const double *rdat, double *phi_all, double *q_all);

/* The nonlinear mode (uk_couple_nl.c): setup after the maps are built, the
 * liquid step, the fields, and the surface part of the roof force evaluation
 * (surface phi and Eulerian dphi/dt at the Hermite parameter s, and the
 * kinetic term 1/2|grad phi|^2 at the roof nodes into kr). */
int uk_couple_nl_setup(uk_couple *c, const uk_liquid_params *p);
void uk_couple_nl_free(uk_couple *c);
/* Make W D positive semi-definite (negative eigenvalues of the symmetrised
 * block set to 0: no growing surface mode). */
int uk_couple_nl_positive_surface(uk_couple *c);
int uk_couple_nl_step(uk_couple *c, double t, double dt, const uk_excite *ex);
int uk_couple_nl_fields_at(uk_couple *c, double t, const uk_excite *ex, uk_surface_fields *out);
void uk_couple_nl_surface_at(uk_couple *c, double s, const double a[3], double *phi, double *phit, double *kr);

#endif
