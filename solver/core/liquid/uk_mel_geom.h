/* uk_mel_geom — internal: the kinematics of a Lagrangian free surface on a
 * moving BEM mesh, shared by the free nonlinear surface (uk_mel.c) and the
 * nonlinear coupled liquid-roof step (uk_couple_nl.c).
 *
 * The "surface" is the set of mesh nodes with a Dirichlet BEM copy (tag
 * surface).  The module owns:
 *  - the surface index <-> mesh/BEM node maps and the still positions;
 *  - two-ring stencils and the quadratic least-squares fits in the tangent
 *    plane (tangential gradient of phi; fitted values for the smoothing);
 *  - the wall contact line (surface nodes on the tank wall): wall-normal
 *    projection of velocities and displacements, re-projection onto the
 *    analytic wall (cylinder, box);
 *  - wall nodes kept at their still height fraction between the bottom and
 *    the contact line at their angle: z = z_b + s (z_contact(theta) - z_b);
 *  - with a roof (allow_roof): the roof contact line (surface nodes on the
 *    roof's vertical edge) and the edge nodes between the roof bottom and
 *    it, z = base + s (z_junction(theta) - base), base set by the caller
 *    (the roof bottom under the node, following the roof);
 *  - mesh volume, z moment, triangle quality of the surface.
 * No allocation after uk_mel_geom_init.  SI units.
 */
#ifndef UK_MEL_GEOM_H
#define UK_MEL_GEOM_H

#include <stddef.h>
#include <stdint.h>

#include "uk_bem.h"
#include "uk_mesh.h"
#include "uk_types.h"

#define UK_MEL_MAX_WALL 2 /* wall faces meeting at a contact-line node (2 at a box corner) */

/* A contact line: surface nodes sorted by their still polar angle. */
typedef struct {
    size_t n;
    int32_t *node;     /* [n] surface index */
    int32_t *sorted;   /* [n] line indices sorted by still angle */
    double *theta0;    /* [n] still angle, sorted order */
} uk_mel_line;

/* Nodes kept at a height fraction s between a base z and a contact line. */
typedef struct {
    size_t n;
    int32_t *node;     /* [n] mesh node */
    int32_t *a, *b;    /* [n] bracketing line indices */
    double *theta, *s; /* [n] still angle, height fraction */
    double *base;      /* [n] m, z of the base (wall: the bottom; edge: set by the caller) */
} uk_mel_column;

typedef struct {
    uk_tank_shape shape;
    double R, Lx, Ly, depth; /* m: cylinder radius, box half-length and half-width, liquid depth */
    uk_mesh *mesh;           /* the moved mesh (not owned) */
    const uk_bem_nodes *bn;  /* its BEM nodes (not owned; the plan updates them) */
    size_t N, ns;            /* mesh nodes, surface nodes */
    int32_t *surf;           /* [ns] first Dirichlet BEM node of each surface node */
    int32_t *smesh;          /* [ns] mesh node of each surface node */
    int32_t *mesh2surf;      /* [N] surface index or -1 */
    double *x0;              /* [ns][3] still positions */
    int32_t *st_start, *st_node; /* two-ring stencils (surface indices, self excluded) */
    double *h;               /* [ns] m, mean one-ring edge length */
    /* wall contact line and wall nodes */
    uk_mel_line cl;
    int32_t *cl_wall;        /* [ncl][UK_MEL_MAX_WALL] wall BEM copies (-1 unused) */
    int32_t *cl_of;          /* [ns] wall contact index or -1 */
    uk_mel_column wall;
    /* roof contact line (junction of the rim-gap surface and the roof edge) and edge nodes */
    uk_mel_line jl;
    int32_t *jl_of;          /* [ns] junction index or -1 */
    int32_t *jl_roof;        /* [njl] roof BEM copy of each junction node */
    uk_mel_column edge;
    /* scratch */
    double *nrm;             /* [ns][3] angle-weighted surface normals (smoothing) */
    double *fit;             /* [ns][2] smoothing offsets */
} uk_mel_geom;

/* Build on `mesh` (the moved private copy; its nodes are the still
 * positions now) and its BEM nodes.  allow_roof 0: roof faces are refused
 * (UK_ERR_NOTIMPL); 1: the roof contact line and edge nodes are set up. */
int uk_mel_geom_init(uk_mel_geom *g, const uk_liquid_params *p, uk_mesh *mesh, const uk_bem_nodes *bn, int allow_roof);
void uk_mel_geom_free(uk_mel_geom *g);

/* Least-squares fit in the tangent plane of surface node j (normal n) over
 * its stencil, positions pos ([ns][3]): quadratic where the stencil determines
 * it, else (a strip a few elements across) without the quadratic terms across
 * the stencil's principal direction, else linear.
 * mode 0: gradient of f (f at the node held fixed): out[0..1] = df/du, df/dv (1/m).
 * mode 1: fitted value at the node (constant free): out[0]; f = NULL means
 *         the normal offset (p_k - p_j).n.  s, t get the tangent frame. */
int uk_mel_geom_fit_node(const uk_mel_geom *g, size_t j, const double *pos, const double *n, const double *f,
                         int mode, double *out, double *s, double *t);

/* grad phi [ns][3] at every surface node: tangential fit of P over positions
 * X plus q n (q_all: BEM solution, normals from the BEM nodes). */
int uk_mel_geom_gradient(const uk_mel_geom *g, const double *X, const double *P, const double *q_all,
                         double *grad);

/* Remove the wall-normal components (all wall faces at the node) from v;
 * c is the wall contact index. */
void uk_mel_geom_wall_project(const uk_mel_geom *g, size_t c, double *v);

/* Put wall contact-line positions of X back onto the analytic wall. */
void uk_mel_geom_project_contact(const uk_mel_geom *g, double *X);

/* Move the mesh to surface state X: surface nodes, wall nodes, edge nodes
 * (z only; their x, y are the caller's). */
void uk_mel_geom_apply(uk_mel_geom *g, const double *X);

/* Contact-line elevation at polar angle theta (rad) of line L in state X. */
double uk_mel_geom_line_z(const uk_mel_geom *g, const uk_mel_line *L, const double *X, double theta);

/* Relax positions (along the node normal) and P towards the quadratic fit
 * with strength s (0..1); contact nodes stay on the wall, junction nodes move
 * along z only.  Moves the mesh to X first. */
int uk_mel_geom_smooth(uk_mel_geom *g, double *X, double *P, double s);

/* Shift the surface by a uniform dz (a few secant passes) so that the mesh
 * volume is volume0; *applied (m^3) accumulates minus the drift removed. */
void uk_mel_geom_correct_volume(uk_mel_geom *g, double *X, double volume0, double *applied);

/* Smallest interior angle (deg) and smallest unit-normal z of the surface triangles. */
void uk_mel_geom_quality(const uk_mel_geom *g, double *min_angle_deg, double *min_nz);

/* Volume enclosed by the mesh (m^3) and int z dV (m^4). */
double uk_mel_geom_volume(const uk_mesh *me);
double uk_mel_geom_zmoment(const uk_mesh *me);

#endif
