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
    size_t n_coll;         /* equations: n_mesh_nodes collocation rows (row i at mesh node i),
                            * then one edge row per extra Dirichlet copy (uk_bem_matrices n_rows) */
    /* The edge rows, fit stencils and coefficients, read only inside the BEM
     * (defined in uk_bem_impl.h; diagnosis: uk_bem_nodes_diagnose). */
    struct uk_bem_fit_data *fit;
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
