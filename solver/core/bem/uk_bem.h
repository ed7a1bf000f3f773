/* uk_bem — boundary element method for the Laplace equation on the liquid.
 *
 * Boundary integral equation (design notes, section 2), kernel 1/r without 1/(4 pi):
 *   alpha_P phi_P + int phi d(1/r)/dn dGamma - int q (1/r) dGamma = 0,
 * n out of the liquid, q = dphi/dn, alpha_P the interior solid angle at P
 * (4 pi inside, 2 pi on a smooth face, pi on a right-angle edge).  Linear
 * triangles, collocation at nodes; alpha from the rigid mode (never integrated).
 * Discretised: H phi = G q, H including alpha (so every row of H sums to 0).
 *
 * BEM nodes.  The mesh's nodes are split into "multiple nodes" (one per face
 * group, same position) where the face normal jumps by more than
 * corner_angle_deg or the boundary condition type changes.  Copies share phi.
 * Per mesh position the unknowns are: phi once when no copy is Dirichlet,
 * otherwise q of every Dirichlet copy.  Equations: one collocation at the
 * position; each extra Dirichlet copy b (Dirichlet faces meeting at an edge)
 * adds a gradient-compatibility row with the first Dirichlet copy a,
 *   (1 + n_a.n_b)(q_b - q_a) = grad_a phi . n_b - grad_b phi . n_a,
 * the surface gradients from quadratic least-squares fits of the nodal phi.
 * Pure Neumann: phi is fixed at one node, its equation dropped, and the data
 * are made compatible (int q dGamma = 0) before each solve.  See docs/bem.md.
 *
 * Units: positions m, phi m^2/s, q m/s (any consistent units work).
 */
#ifndef UK_BEM_H
#define UK_BEM_H

#include <stddef.h>
#include <stdint.h>

#include "uk_mesh.h"

typedef enum { UK_BC_NEUMANN = 0, UK_BC_DIRICHLET = 1 } uk_bc;

/* Research and diagnosis settings of the method (uk_bem_research.h): only
 * verify, tests and benches make them.  Every function taking one accepts
 * NULL: the production method, which the liquid models and the coupling use. */
typedef struct uk_bem_research uk_bem_research;

/* The BEM node set built from a mesh and a condition per tag. */
typedef struct uk_bem_nodes {
    size_t n;              /* BEM nodes */
    size_t n_mesh_nodes;
    size_t n_tris;
    double *x;             /* [n][3] position, m (copies share it) */
    double *normal;        /* [n][3] angle-weighted unit normal of the node's faces */
    double *weight;        /* [n] int N_j dGamma over the node's triangles, m^2 */
    int32_t *mesh_node;    /* [n] mesh node of each BEM node */
    int32_t *tag;          /* [n] tag of the node's faces (first triangle of its group) */
    uint8_t *dirichlet;    /* [n] 1 when the node's faces are Dirichlet */
    int32_t *first_copy;   /* [n_mesh_nodes] first BEM node at each mesh node */
    int32_t *n_copies;     /* [n_mesh_nodes] BEM nodes at each mesh node (consecutive) */
    int32_t *tri_nodes;    /* [n_tris][3] BEM node of each triangle corner */
    /* rows: n_mesh_nodes collocation rows (row i at mesh node i), then n_rel
     * edge-compatibility rows, one per extra Dirichlet copy */
    size_t n_coll;         /* n_mesh_nodes + n_rel */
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
} uk_bem_nodes;

/* Check the mesh (closed, consistently oriented, no degenerate triangle) and
 * build the BEM nodes.  bc[tag] is the condition of each tag.  opt may be NULL
 * (the production method). */
int uk_bem_nodes_create(const uk_mesh *mesh, const uk_bc bc[UK_TAG_COUNT],
                        const uk_bem_research *opt, uk_bem_nodes **out);
void uk_bem_nodes_destroy(uk_bem_nodes **nodes);

/* Influence matrices, column-major, rows = equations (collocation rows, then
 * edge rows written in the same form H phi = G q), columns = BEM nodes. */
typedef struct uk_bem_matrices {
    size_t n_rows, n_cols;
    double *G;      /* [n_cols][n_rows]: G_ij = int N_j / r, m */
    double *H;      /* [n_cols][n_rows]: int N_j d(1/r)/dn, plus alpha_i phi(P_i) */
    double *alpha;  /* [n_rows] interior solid angle at each collocation point, sr (0 on edge rows) */
} uk_bem_matrices;

int uk_bem_matrices_create(const uk_mesh *mesh, const uk_bem_nodes *nodes,
                           const uk_bem_research *opt, uk_bem_matrices **out);
void uk_bem_matrices_destroy(uk_bem_matrices **m);

/* Solve statistics of the last uk_bem_plan_solve. */
typedef struct {
    double flux;         /* int q dGamma of the data before correction, m^3/s (pure Neumann) */
    double flux_scale;   /* int |q| dGamma, for a relative figure */
    double q_shift;      /* constant subtracted from q to make the discrete system compatible, m/s */
    double assembly_s;   /* wall time of the last assembly, s */
    double factor_s;     /* wall time of the last factorisation, s */
    double rcond;        /* reciprocal 1-norm condition estimate of the system (NaN after
                          * a direct solve: not estimated) */
    int mixed_iter;      /* direct solve: refinement steps of the single-precision LU,
                          * < 0 when it did not converge and a double LU was used */
} uk_bem_stats;

/* A mixed problem: assembled and factored once, solved for any data. */
typedef struct uk_bem_plan uk_bem_plan;

/* Build nodes, assemble A x = B y for the conditions bc[tag], factor A.
 * opt NULL: the production method (or the bench's uk_bem_research_set_global).
 * The plan keeps a pointer to nothing of the mesh. */
int uk_bem_plan_create(const uk_mesh *mesh, const uk_bc bc[UK_TAG_COUNT],
                       const uk_bem_research *opt, uk_bem_plan **out);
/* Integral of q over the triangles of the tag (all for tag < 0) as the BEM
 * represents it: linear q plus the q correction's edge bubbles (their nodal-q
 * part; the curved-face terms, zero on flat faces, are left out).  *scale =
 * the integral of |linear q|. */
int uk_bem_flux(const uk_bem_nodes *b, const uk_mesh *mesh, const double *q, int tag, double *flux, double *scale);
/* 1 when two node sets of one mesh have the same copies (the same BEM node
 * at every triangle corner), so that influence matrices carry over. */
int uk_bem_nodes_same_layout(const uk_bem_nodes *a, const uk_bem_nodes *b);
/* The same plan as uk_bem_plan_create, but A and B are taken from influence
 * matrices M (uk_bem_matrices_create on the nodes Mnodes of the same mesh and
 * options): only M's collocation rows are used, the plan adds its own edge rows.
 * One assembly then serves any number of condition sets.  UK_ERR_INPUT when bc
 * splits the nodes differently from Mnodes (uk_bem_nodes_same_layout).  The
 * plan keeps no pointer to M; uk_bem_plan_update re-assembles from scratch. */
int uk_bem_plan_create_from_matrices(const uk_mesh *mesh, const uk_bc bc[UK_TAG_COUNT],
                                     const uk_bem_research *opt, const uk_bem_nodes *Mnodes,
                                     const uk_bem_matrices *M, uk_bem_plan **out);
/* Re-assemble and re-factor after the mesh's nodes moved (same triangles). */
int uk_bem_plan_update(uk_bem_plan *plan, const uk_mesh *mesh);
void uk_bem_plan_destroy(uk_bem_plan **plan);

/* The plan's BEM nodes (owned by the plan). */
const uk_bem_nodes *uk_bem_plan_nodes(const uk_bem_plan *plan);
/* 1 when no face is Dirichlet (phi fixed at uk_bem_plan_fixed_node). */
int uk_bem_plan_pure_neumann(const uk_bem_plan *plan);
long uk_bem_plan_fixed_node(const uk_bem_plan *plan);
const uk_bem_stats *uk_bem_plan_stats(const uk_bem_plan *plan);

/* Solve.  phi and q have one entry per BEM node.  Input: phi at Dirichlet
 * nodes (and at the fixed node when pure Neumann), q at Neumann nodes.
 * Output: everything else filled in; phi is made equal on all copies of a
 * position (from its first Dirichlet copy).  Pure Neumann: q is corrected in
 * place by the constant that makes the discrete system compatible (the
 * discrete form of int q dGamma = 0: the dropped equation at the fixed node
 * then holds too); the raw flux and the shift are in the stats.  No allocation. */
int uk_bem_plan_solve(uk_bem_plan *plan, double *phi, double *q);

/* Large one-off problems (docs/bem.md, "Large problems"): a deferred plan
 * builds the nodes and the numbering only; uk_bem_plan_solve_direct then
 * assembles A and the products B y for nrhs data sets straight from the
 * integrals (B is never stored), solves by a single-precision LU with
 * iterative refinement to double accuracy (falling back to a double LU when
 * the refinement does not converge: stats.mixed_iter < 0), and frees A again.
 * Memory: about 12 N^2 bytes (uk_bem_direct_bytes) instead of 16 N^2 of a
 * plan.  phi and q as in uk_bem_plan_solve_many (nrhs blocks of n entries);
 * pure Neumann problems are made compatible as in uk_bem_plan_solve.  A
 * deferred plan has no uk_bem_plan_solve or uk_bem_plan_update. */
int uk_bem_plan_create_deferred(const uk_mesh *mesh, const uk_bc bc[UK_TAG_COUNT],
                                const uk_bem_research *opt, uk_bem_plan **out);
/* Bytes uk_bem_plan_solve_direct allocates for nrhs data sets. */
double uk_bem_direct_bytes(const uk_bem_plan *plan, size_t nrhs);
int uk_bem_plan_solve_direct(uk_bem_plan *plan, const uk_mesh *mesh, size_t nrhs, double *phi, double *q);

/* The same for nrhs data sets at once (phi and q hold nrhs blocks of one
 * entry per BEM node, block r at offset r * n): one level-3 solve, for
 * tabulating responses at setup.  Allocates its workspace.  Not for pure
 * Neumann problems. */
int uk_bem_plan_solve_many(uk_bem_plan *plan, size_t nrhs, double *phi, double *q);

#endif
