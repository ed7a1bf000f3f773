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
