/* uk_bem_research — research and diagnosis settings of the BEM.
 *
 * The production method is fixed: every BEM function given NULL settings
 * uses the defaults below (uk_bem_research_default), and the core library
 * reads no environment variable.  Only verify (solver/verify), the tests and
 * the benches include this header to compare variants of the method; verify
 * takes its environment overrides (uk_verify_research_env).  docs/bem.md
 * describes each variant.
 */
#ifndef UK_BEM_RESEARCH_H
#define UK_BEM_RESEARCH_H

#include "uk_bem.h"

struct uk_bem_research {
    double corner_angle_deg; /* split nodes where face normals differ by more (default 25) */
    long fixed_node;         /* pure Neumann: BEM node with fixed phi (-1 = automatic: 0) */
    int quad_far_degree;     /* rule for far elements (default 4: 6 points from d/h = 2.5;
                              * 1..3: that rule from d/h = 8 only, docs/bem.md) */
    int linear_flux;         /* 1: continuous linear q on every facet, without the
                              * per-facet flux and curvature terms (for comparison;
                              * default 0) */
    int contact_rows;        /* 1: where a Dirichlet and a Neumann face meet at an
                              * edge (the contact line), the Dirichlet copy's q comes from
                              * the Neumann face's fitted gradient instead of the collocation
                              * (docs/bem.md, "Contact rows"); 0 (default): collocation */
    int curved_fits;         /* least-squares fits on curved faces with the extra terms
                              * u w, v w (and w^2 for the second differences; w: offset
                              * from the tangent plane), exact for any quadratic phi in
                              * space (docs/bem.md, "Curved fits"): 0 never, 1 in the
                              * edge rows, 2 also the per-facet flux gradients, 3 (default)
                              * also the quadratic correction; flat faces never */
    int curv_facet;          /* curvature term of the quadratic correction with g_n from the
                              * per-facet flux at the corners (1, default: exact for linear
                              * phi on any polyhedron) or from q_j (n_j . n_f) only (0) */
    int edge_cubic;          /* 1 (default): the edge rows' gradient fits through three rings
                              * of nodes, cubic where that amplifies noise at most 10 times
                              * as much as the quadratic; 0: two rings, quadratic (docs/bem.md) */
    int q_correction;        /* quadratic correction of the interpolated flux (docs/bem.md,
                              * "Quadratic correction of q"), never on the roof: 0 off,
                              * 1 flat faces where q is given (Neumann data), 2 (default)
                              * also curved faces, 3 also where q is unknown */
};

/* The production values (corner_angle_deg 25, fixed_node -1, quad_far_degree 4,
 * linear_flux 0, contact_rows 0, curved_fits 3, curv_facet 1, edge_cubic 1,
 * q_correction 2). */
void uk_bem_research_default(uk_bem_research *opt);

/* Settings for the plans created with NULL settings from now on (NULL: the
 * production method again), for benches that run the liquid models (which
 * create their plans with NULL).  Process-wide, not thread-safe: set before
 * any plan is made.  The settings are copied. */
void uk_bem_research_set_global(const uk_bem_research *opt);

/* What the tests check of a node set's internals (uk_bem_impl.h keeps the
 * rest): counts, and the quadratic-correction coefficients (owned by the nodes). */
typedef struct {
    size_t n_multiple;       /* mesh nodes with more than one copy */
    size_t n_rel;            /* edge rows, one per extra Dirichlet copy */
    size_t n_quad_coef;      /* entries of quad_coef */
    const double *quad_coef; /* second-difference coefficients of every triangle's
                              * quadratic correction, dimensionless */
} uk_bem_nodes_diag;
void uk_bem_nodes_diagnose(const uk_bem_nodes *nodes, uk_bem_nodes_diag *d);

/* Element integrals, exposed for the tests. */
/* Element influence of one triangle (vertices a, b, c) seen from point p:
 * g[k] = int N_k / r dA, h[k] = int N_k d(1/r)/dn dA with n = unit normal of
 * (b-a)x(c-a).  `vertex` = 0, 1, 2 when p is that vertex (analytic G, H = 0),
 * -1 otherwise (Gauss rules by distance/size, adaptive subdivision). far_degree
 * as quad_far_degree above. */
void uk_bem_element(const double p[3], const double a[3], const double b[3], const double c[3],
                    int vertex, int far_degree, double g[3], double h[3]);

/* The same for p inside the triangle at barycentric bary (split in three). */
void uk_bem_element_inside(const double p[3], const double a[3], const double b[3],
                           const double c[3], const double bary[3], double g[3], double h[3]);

#endif
