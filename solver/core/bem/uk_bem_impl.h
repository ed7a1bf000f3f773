/* uk_bem_impl — internal to the BEM (solver/core/bem): what its files share.
 * Nothing outside this folder includes it.  Files: uk_bem_kernel.c (element
 * integrals), uk_bem_nodes.c (mesh check, multiple nodes, stencils),
 * uk_bem_fits.c (gradient, second-difference and q-correction fits),
 * uk_bem_assemble.c (influence matrices, plan rows), uk_bem_plan.c (plans,
 * factor, solves). */
#ifndef UK_BEM_IMPL_H
#define UK_BEM_IMPL_H

#include <stddef.h>
#include <stdint.h>

#include "uk_bem.h"
#include "uk_bem_research.h"
#include "uk_quad.h"

#define UK_BEM_PI 3.14159265358979323846

/* Distance/size thresholds of the regular rules (docs/bem.md, "Quadrature"),
 * chosen for a per-entry error <= 1e-5 of the element's largest entry
 * (measured by `uk-bench-bem --quad`): the far rule (default degree 4, 6 points)
 * from d/h = 2.5, 16 points from 1.5, subdivision below.  A far rule of degree
 * < 4 (research option quad_far_degree) is used from d/h = 8 only, with 6 points between. */
#define UK_BEM_RATIO_FAR_LOW 8 /* far rule of degree < 4 */
#define UK_BEM_RATIO_MID 2.5
#define UK_BEM_RATIO_NEAR 1.5
static inline double uk_bem_ratio_far(int far_degree) { return far_degree >= 4 ? UK_BEM_RATIO_MID : UK_BEM_RATIO_FAR_LOW; }
#define UK_BEM_ROW_BLOCK 32 /* collocation rows per assembly task */

/* Weight scale of the BEM's fits, u and v in stencil radii: favours the first
 * ring, which shrinks the O(h^2) error constant of the fitted gradient
 * (docs/bem.md, "Edges between Dirichlet faces"). */
#define UK_BEM_FIT_SCALE 16.0

/* ---- kernel (uk_bem_kernel.c) ---- */

/* Squared distance from p to triangle abc. */
double uk_bem_tri_dist2(const double *p, const double *a, const double *b, const double *c);
/* Unit normal of (b-a)x(c-a), area and longest edge. */
void uk_bem_tri_geometry(const double *a, const double *b, const double *c, double n[3], double *area, double *hmax);
/* Analytic G for p at vertex v0 of the flat triangle (v0, v1, v2) of area A. */
void uk_bem_g_vertex(const double *v0, const double *v1, const double *v2, double A, double g[3]);
/* Edge-bubble moments of G for p at vertex v0. */
void uk_bem_gb_vertex(const double *v0, const double *v1, const double *v2, double A, double gb[3]);
/* Adaptive regular/near-singular integration for p off the triangle; hb (NULL
 * or [6]) the edge-bubble moments.  Returns distance / longest edge. */
double uk_bem_element_regular(const double *p, const double *a, const double *b, const double *c,
                              const double *n, double A, double hmax, int far_degree, double g[3],
                              double h[3], double *hb);

/* ---- nodes (uk_bem_nodes.c) ---- */

/* The part of a node set only the BEM reads (uk_bem_nodes.fit): the edge rows,
 * the fit stencils and their coefficients on the current mesh.  Indices j are
 * BEM nodes, t triangles, i mesh nodes of the owning uk_bem_nodes. */
typedef struct uk_bem_fit_data uk_bem_fit_data;
struct uk_bem_fit_data {
    /* rows (uk_bem_nodes n_coll = n_mesh_nodes + n_rel): n_mesh_nodes collocation
     * rows (row i at mesh node i), then n_rel edge-compatibility rows, one per
     * extra Dirichlet copy */
    double *coll_x;        /* [n_coll][3] m, where each row's equation lives */
    size_t n_rel;
    int32_t *rel_a, *rel_b;/* [n_rel] first Dirichlet copy and the extra copy */
    double *rel_cq;        /* [n_rel] row reads rel_cq q_b - rel_cqa q_a = sum_k rel_coef_k phi_k */
    int32_t *rel_start;    /* [2 n_rel + 1] stencil of face a then face b of each row */
    int32_t *rel_node;     /* stencil mesh nodes */
    double *rel_coef;      /* stencil coefficients, m (rows scaled by a local length) */
    size_t n_multiple;     /* mesh nodes with more than one copy */
    /* Quadratic correction of the linear phi on elements near a collocation
     * point (docs/bem.md, "Quadratic correction near the collocation point"):
     * on triangle t, phi - (linear interpolant) = -1/2 sum_k d2_k N_k N_k+1,
     * d2_k = e_k.Hess(phi).e_k the second difference along edge k (corners k,
     * k+1), fitted as d2_k = sum_s quad_coef[3 s + k] phi(mesh node quad_node[s])
     * over s in quad_start[t] .. quad_start[t + 1] - 1 (least-squares quadratic
     * through the nodes of the triangles around t on the same smooth face;
     * no entries where such a fit is singular).  Independent of the conditions. */
    int32_t *quad_start;   /* [n_tris + 1] */
    int32_t *quad_node;    /* stencil mesh nodes */
    double *quad_coef;     /* [3 per stencil entry], dimensionless */
    /* Per-facet flux (docs/bem.md, "Per-facet flux"): on triangle f the flux at
     * its corner copy j is q_j (n_j . n_f) + grad_s phi_j . n_f, with the surface
     * gradient grad_s phi_j = sum_s grad_coef[3 s .. 3 s + 2] phi(mesh node grad_node[s])
     * over s in grad_start[j] .. grad_start[j + 1] - 1 (least-squares quadratic
     * in the copy's tangent plane through two rings of nodes on its smooth face).
     * NULL when opt.linear_flux. */
    int32_t *grad_start;   /* [n + 1] */
    int32_t *grad_node;    /* stencil mesh nodes */
    double *grad_coef;     /* [3 per stencil entry], 1/m */
    /* Curvature term of the quadratic correction: quad_curv[3 t + k] is the
     * fitted second difference along edge k of the surface's offset from
     * triangle t's plane (m^2, 0 on flat faces); NULL when opt.linear_flux. */
    double *quad_curv;     /* [3 n_tris] */
    /* The gradient fit applied to the stencil nodes' offsets from the copy's
     * tangent plane (dimensionless, O(h) where the copy normal is tilted from
     * the surface's, e.g. one-sided at a rim): the fitted tangential derivative
     * then contains q_j times it, so grad_s phi_j = (the stencil sum) - q_j grad_slope_j.
     * NULL when opt.linear_flux. */
    double *grad_slope;    /* [n][3] */
    double *rel_cqa;       /* [n_rel] coefficient of q_a in the edge rows (see rel_cq) */
    /* Quadratic correction of the linear q (unless opt.linear_flux): the same
     * stencils and coefficients as quad_coef applied to the nodal q of the
     * copies quad_copy[s] (the BEM node of quad_node[s] on the stencil's face). */
    int32_t *quad_copy;    /* [per quad stencil entry] */
    uint8_t *quad_q;       /* [n_tris] 1 where the q correction is applied; NULL unless opt.q_correction */
    double *quad_qmap;     /* [n_tris][18] the q correction's terms on curved faces
                            * (q_correction_map; zero on flat ones); NULL unless opt.q_correction */
    /* Which fits are off: fit_off[t] for triangle t's quadratic correction,
     * fit_off[n_tris + j] for copy j's gradient fit; 1 where the fit was
     * singular on the mesh the nodes were created on (e.g. a roof edge one
     * element high).  A moved mesh keeps these off: there only the motion
     * would make the fit regular, and then badly conditioned, so the matrix
     * would jump as the nodes move a few micrometres (docs/coupling.md). */
    uint8_t *fit_off;      /* [n_tris + n] */
    int fits_decided;      /* 0 while uk_bem_nodes_create runs its first update */
    /* Curved fits (opt.curved_fits): fit_curved[j] for copy j's gradient fit,
     * fit_curved[n + 2 r + side] for the two fits of edge row r; 1 where the
     * fit has the u w, v w terms, decided on the creation mesh like fit_off.
     * NULL when opt.curved_fits = 0. */
    int curved_fits;
    uint8_t *fit_curved;
    int curv_facet;        /* opt.curv_facet */
    int edge_cubic;        /* opt.edge_cubic (the edge-row stencils have three rings) */
    int32_t *rel_k2;       /* [2 n_rel] nodes of the first two rings of each edge-row stencil
                            * side (the quadratic fits use those); NULL unless edge_cubic */
    /* Contact rows (opt.contact_rows): at mesh node i with a Dirichlet copy a and
     * a Neumann copy b = cont_b[i] on faces at an angle, the collocation row is
     * replaced by q_a - cont_cq[i] q_b - sum_s (grad_coef_b[s] . n_a) phi_s = 0
     * (grad phi = grad_s phi_b + q_b n_b, dotted with n_a), scaled by a local
     * length.  cont_b[i] = -1: collocation.  NULL when off. */
    int32_t *cont_a, *cont_b; /* [n_mesh_nodes] */
    double *cont_cq;       /* [n_mesh_nodes] n_b . n_a - grad_slope_b . n_a */
    double cont_cos;       /* cosine of the corner angle (faces at an angle: n_a . n_b below it) */
};

/* Recompute positions, normals, weights, edge rows and fit coefficients after
 * the mesh's nodes moved (same triangles); uk_bem_plan_update calls it.  No
 * allocation. */
int uk_bem_nodes_update(uk_bem_nodes *nodes, const uk_mesh *mesh);

/* ---- fits (uk_bem_fits.c) ---- */

/* Surface-gradient fit at mesh node m of the face with normal nf over the
 * stencil nodes[0..k-1] (comment at the definition). */
int uk_bem_fit_gradient_dirs(const uk_mesh *mesh, int32_t m, const double *nf, const int32_t *nodes,
                             int k, const double *dirs, int ndir, int stride, double factor,
                             double *coef, int *curved, int k2, int *mode_out);
/* One component (edge rows); UK_ERR_NUMERIC when even the linear fit is singular. */
int uk_bem_fit_gradient(const uk_mesh *mesh, int32_t m, const double *nf, const int32_t *nodes,
                        int k, const double *no, double factor, double *coef, int *curved, int k2,
                        int *mode);
/* Second differences of phi along the edges of triangle t; 1 when it fitted. */
int uk_bem_fit_second_differences(const uk_mesh *mesh, int32_t t, const int32_t *nodes, int k,
                                  double *coef, double *curv, int *curved);
/* The q correction's terms on curved faces of triangle t, map[18]. */
void uk_bem_q_correction_map(const uk_bem_nodes *b, const uk_mesh *mesh, int32_t t, const double curv[3],
                             double map[18]);

/* ---- assembly (uk_bem_assemble.c) and plan (uk_bem_plan.c) ---- */

typedef struct {
    double a[3], b[3], c[3], n[3], cen[3];
    double area, hmax, rc; /* rc: largest centroid-vertex distance */
    double qx[7][3];       /* far-rule points */
} uk_bem_tri_data;

enum { UK_BEM_SINK_MATRICES = 0, UK_BEM_SINK_PLAN = 1 };

struct uk_bem_plan {
    uk_bem_nodes *nodes;
    uk_bem_research opt;   /* the research settings the plan was made with */
    uk_bc bc[UK_TAG_COUNT];
    int pure_neumann;
    long fixed_node;       /* BEM node */
    int32_t dropped_row;   /* collocation point whose equation is dropped, or -1 */
    int32_t *row_of;       /* [n_coll] equation row or -1 */
    int32_t *phivar, *qvar;/* [n] >= 0 unknown index, < 0: -(1 + known index) */
    int32_t *ksrc;         /* [nk] BEM node the known value is read from */
    uint8_t *kkind;        /* [nk] 0 phi, 1 q */
    int nu, nk;
    double *A, *B;         /* nu x nu (LU after factoring), nu x nk */
    int *ipiv;
    double *y, *x;         /* [nk], [nu] */
    double *drop_a, *drop_b; /* pure Neumann: the dropped equation, [nu] and [nk] */
    double *z;             /* pure Neumann: A^-1 B e_q, the response to a unit shift of q */
    double drop_s;         /* d(residual of the dropped equation)/d(shift) */
    uk_bem_tri_data *td;
    double *bufs;          /* per-thread block buffers */
    int nthreads;
    uk_bem_stats stats;
    /* direct solves (uk_bem_plan_solve_direct): B is not stored, its products
     * with the data are accumulated during assembly */
    int deferred;          /* created by uk_bem_plan_create_deferred */
    int nrhs_d;            /* data columns of Yd and Rd */
    double *Yd, *Rd;       /* [nrhs_d][nk] known data, [nrhs_d][nu] B Yd */
};

typedef struct {
    int mode;
    const uk_mesh *mesh;
    const uk_bem_nodes *nodes;
    const uk_bem_tri_data *td;
    int far_degree;
    uk_quad_rule rfar;
    uk_bem_matrices *M;
    uk_bem_plan *P;
} uk_bem_asm_ctx;

/* Add value v for BEM node j's variable (phi if kind 0, q if 1) in row r of the plan. */
static inline void uk_bem_plan_add(uk_bem_plan *P, int r, int32_t var, double v)
{
    if (var >= 0) {
        P->A[(size_t)var * P->nu + r] += v;
    } else if (P->Rd) {
        const size_t k = (size_t)(-1 - var);
        for (int c = 0; c < P->nrhs_d; c++) P->Rd[(size_t)c * P->nu + r] -= v * P->Yd[(size_t)c * P->nk + k];
    } else {
        P->B[(size_t)(-1 - var) * P->nu + r] -= v;
    }
}

/* The same for the dropped equation of a pure Neumann plan, kept apart. */
static inline void uk_bem_drop_add(uk_bem_plan *P, int32_t var, double v)
{
    if (var >= 0) P->drop_a[var] += v;
    else P->drop_b[-1 - var] -= v;
}

/* Geometry and far-rule points of every triangle into td[n_tris]. */
void uk_bem_tri_data_fill(const uk_mesh *mesh, const uk_quad_rule *rfar, uk_bem_tri_data *td);
/* malloc, 2 MB aligned with transparent huge pages for large blocks; free() releases. */
void *uk_bem_big_alloc(size_t bytes);
/* Zero a[0..n-1] with nthreads threads. */
void uk_bem_par_zero(double *a, size_t n, int nthreads);
/* Doubles of assembly buffer per thread. */
size_t uk_bem_bufs_per_thread(const uk_bem_nodes *nb);
/* All collocation rows (blocks over the threads), then the edge rows. */
void uk_bem_assemble(const uk_bem_asm_ctx *cx, double *bufs, int nthreads);
/* Edge and contact rows only. */
void uk_bem_assemble_edge_rows(const uk_bem_asm_ctx *cx);
/* The far rule of degree deg (1..5) into r; UK_ERR_INPUT otherwise. */
int uk_bem_check_far_degree(int deg, uk_quad_rule *r);

#endif
