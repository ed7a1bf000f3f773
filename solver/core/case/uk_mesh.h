/* uk_mesh — the closed triangular boundary of the liquid.
 *
 * Nodes are shared between the triangles of all faces (one node per point);
 * the BEM module adds multiple nodes where the normal jumps.  Triangles are
 * zero-based node triples ordered so that (b-a)x(c-a) points out of the liquid.
 * Every triangle carries a boundary tag.
 */
#ifndef UK_MESH_H
#define UK_MESH_H

#include <stddef.h>
#include <stdint.h>

typedef enum {
    UK_TAG_WALL = 0,    /* tank wall (Neumann, dphi/dn = 0 in the tank frame) */
    UK_TAG_BOTTOM = 1,  /* tank bottom (Neumann) */
    UK_TAG_SURFACE = 2, /* free liquid surface (Dirichlet from the dynamic condition) */
    UK_TAG_ROOF = 3,    /* liquid surface wetted by the roof: its bottom and edge (Neumann) */
    UK_TAG_COUNT = 4
} uk_tag;

typedef struct uk_mesh {
    size_t n_nodes;
    double *nodes;    /* [n_nodes][3], m */
    size_t n_tris;
    int32_t *tris;    /* [n_tris][3], zero-based, outward orientation */
    int32_t *tags;    /* [n_tris], uk_tag */
} uk_mesh;

/* Quality and consistency figures of a mesh. */
typedef struct {
    size_t n_nodes, n_tris;
    size_t n_tris_by_tag[UK_TAG_COUNT];
    double min_angle_deg;    /* smallest interior angle of any triangle */
    size_t min_angle_tri;    /* the triangle that has it */
    double volume;           /* enclosed volume by the divergence theorem, m^3 */
    double area_by_tag[UK_TAG_COUNT];
    size_t n_open_edges;     /* edges used by one triangle only */
    size_t n_bad_edges;      /* edges used by more than two triangles or twice in the same direction */
    size_t n_degenerate;     /* triangles of zero area */
} uk_mesh_stats;

/* Allocate a mesh with room for n_nodes and n_tris (contents zeroed). */
int uk_mesh_create(size_t n_nodes, size_t n_tris, uk_mesh **out);
/* A copy of src (nodes, triangles, tags) into *out (uk_mesh_destroy). */
int uk_mesh_copy(const uk_mesh *src, uk_mesh **out);
void uk_mesh_destroy(uk_mesh **mesh);

/* Fill stats: edge topology, orientation, volume, areas, min angle. */
int uk_mesh_stats_compute(const uk_mesh *mesh, uk_mesh_stats *stats);

/* UK_OK when the mesh is closed, consistently oriented (every edge in exactly
 * two triangles, in opposite directions), has no degenerate triangle and encloses a
 * positive volume; otherwise UK_ERR_INPUT with a message saying what is wrong. */
int uk_mesh_check(const uk_mesh *mesh);

/* Unit normal (out of the liquid) and area of triangle t. */
void uk_mesh_triangle_normal(const uk_mesh *mesh, size_t t, double normal[3], double *area);

const char *uk_tag_name(uk_tag tag);

#endif
