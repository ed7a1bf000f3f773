/* uk_mesh — the closed triangular boundary of the liquid (see uk_mesh.h).
 *
 * Edge topology is found by sorting the 3 n_tris directed edges by their
 * undirected key (smaller node, larger node): O(n log n), no quadratic loops.
 */
#include "uk_mesh.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "uk_error.h"
#include "uk_vec.h"

int uk_mesh_create(size_t n_nodes, size_t n_tris, uk_mesh **out)
{
    int status = UK_OK;
    uk_mesh *m = NULL;
    UK_CHECK(out != NULL, UK_ERR_INPUT, "uk_mesh_create: no output pointer given");
    *out = NULL;
    UK_CHECK(n_tris <= (size_t)INT32_MAX && n_nodes <= (size_t)INT32_MAX, UK_ERR_INPUT,
             "mesh too large: %zu nodes, %zu triangles (at most %d each)", n_nodes, n_tris,
             (int)INT32_MAX);
    UK_CHECK_GOTO(m = calloc(1, sizeof *m), UK_ERR_NOMEM, "out of memory for a mesh");
    m->n_nodes = n_nodes;
    m->n_tris = n_tris;
    UK_CHECK_GOTO(m->nodes = calloc(n_nodes ? 3 * n_nodes : 1, sizeof *m->nodes), UK_ERR_NOMEM,
                  "out of memory for %zu mesh nodes", n_nodes);
    UK_CHECK_GOTO(m->tris = calloc(n_tris ? 3 * n_tris : 1, sizeof *m->tris), UK_ERR_NOMEM,
                  "out of memory for %zu mesh triangles", n_tris);
    UK_CHECK_GOTO(m->tags = calloc(n_tris ? n_tris : 1, sizeof *m->tags), UK_ERR_NOMEM,
                  "out of memory for %zu mesh triangles", n_tris);
    *out = m;
    m = NULL;
cleanup:
    uk_mesh_destroy(&m);
    return status;
}

int uk_mesh_copy(const uk_mesh *src, uk_mesh **out)
{
    UK_CALL(uk_mesh_create(src->n_nodes, src->n_tris, out));
    memcpy((*out)->nodes, src->nodes, 3 * src->n_nodes * sizeof *src->nodes);
    memcpy((*out)->tris, src->tris, 3 * src->n_tris * sizeof *src->tris);
    memcpy((*out)->tags, src->tags, src->n_tris * sizeof *src->tags);
    return UK_OK;
}

void uk_mesh_destroy(uk_mesh **mesh)
{
    if (!mesh || !*mesh) return;
    free((*mesh)->nodes);
    free((*mesh)->tris);
    free((*mesh)->tags);
    free(*mesh);
    *mesh = NULL;
}

const char *uk_tag_name(uk_tag tag)
{
    switch (tag) {
    case UK_TAG_WALL: return "wall";
    case UK_TAG_BOTTOM: return "bottom";
    case UK_TAG_SURFACE: return "surface";
    case UK_TAG_ROOF: return "roof";
    default: return "unknown";
    }
}




void uk_mesh_triangle_normal(const uk_mesh *mesh, size_t t, double normal[3], double *area)
{
    const int32_t *tri = mesh->tris + 3 * t;
    const double *a = mesh->nodes + 3 * (size_t)tri[0];
    const double *b = mesh->nodes + 3 * (size_t)tri[1];
    const double *c = mesh->nodes + 3 * (size_t)tri[2];
    double ab[3], ac[3], n[3];
    uk_vec_sub(b, a, ab);
    uk_vec_sub(c, a, ac);
    uk_vec_cross(ab, ac, n);
    double len = sqrt(uk_vec_dot(n, n));
    if (area) *area = 0.5 * len;
    if (normal) {
        if (len > 0) {
            normal[0] = n[0] / len;
            normal[1] = n[1] / len;
            normal[2] = n[2] / len;
        } else {
            normal[0] = normal[1] = normal[2] = 0;
        }
    }
}

/* One directed edge occurrence: undirected key (lo < hi) and direction. */
typedef struct {
    int32_t lo, hi;
    int32_t dir; /* +1 when the triangle runs lo -> hi, -1 for hi -> lo */
    int32_t tri;
} uk_mesh_edge_use;

static int edge_use_cmp(const void *pa, const void *pb)
{
    const uk_mesh_edge_use *a = pa, *b = pb;
    if (a->lo != b->lo) return a->lo < b->lo ? -1 : 1;
    if (a->hi != b->hi) return a->hi < b->hi ? -1 : 1;
    if (a->dir != b->dir) return a->dir < b->dir ? -1 : 1;
    return (a->tri > b->tri) - (a->tri < b->tri);
}

/* Edge topology figures with the first offender of each kind (node of the
 * edge, or -1 when there is none). */
typedef struct {
    size_t n_edges, n_open, n_nonmanifold, n_same_dir;
    int32_t first_open, first_nonmanifold[2], first_same_dir[2];
} uk_mesh_edge_report;

/* Validate node indices and the finiteness of coordinates. */
static int check_indices(const uk_mesh *mesh)
{
    UK_CHECK(mesh != NULL, UK_ERR_INPUT, "no mesh given");
    UK_CHECK(mesh->n_tris == 0 || (mesh->tris && mesh->tags), UK_ERR_INPUT,
             "mesh has %zu triangles but no triangle arrays", mesh->n_tris);
    UK_CHECK(mesh->n_nodes == 0 || mesh->nodes, UK_ERR_INPUT, "mesh has %zu nodes but no node array",
             mesh->n_nodes);
    for (size_t i = 0; i < 3 * mesh->n_nodes; ++i)
        UK_CHECK(isfinite(mesh->nodes[i]), UK_ERR_INPUT, "mesh node %zu has a non-finite coordinate",
                 i / 3);
    for (size_t t = 0; t < mesh->n_tris; ++t) {
        for (int k = 0; k < 3; ++k) {
            int32_t v = mesh->tris[3 * t + k];
            UK_CHECK(v >= 0 && (size_t)v < mesh->n_nodes, UK_ERR_INPUT,
                     "mesh triangle %zu refers to node %d, expected 0..%zu", t, (int)v,
                     mesh->n_nodes ? mesh->n_nodes - 1 : 0);
        }
        int32_t tag = mesh->tags[t];
        UK_CHECK(tag >= 0 && tag < UK_TAG_COUNT, UK_ERR_INPUT,
                 "mesh triangle %zu has tag %d, expected 0..%d (wall, bottom, surface, roof)", t,
                 (int)tag, UK_TAG_COUNT - 1);
    }
    return UK_OK;
}

static int edge_topology(const uk_mesh *mesh, uk_mesh_edge_report *rep)
{
    memset(rep, 0, sizeof *rep);
    rep->first_open = rep->first_nonmanifold[0] = rep->first_same_dir[0] = -1;
    rep->first_nonmanifold[1] = rep->first_same_dir[1] = -1;
    size_t n = 3 * mesh->n_tris;
    if (n == 0) return UK_OK;
    uk_mesh_edge_use *e = malloc(n * sizeof *e);
    UK_CHECK(e != NULL, UK_ERR_NOMEM, "out of memory for the edges of %zu triangles", mesh->n_tris);
    for (size_t t = 0; t < mesh->n_tris; ++t) {
        for (int k = 0; k < 3; ++k) {
            int32_t a = mesh->tris[3 * t + k], b = mesh->tris[3 * t + (k + 1) % 3];
            uk_mesh_edge_use *u = e + 3 * t + k;
            u->lo = a < b ? a : b;
            u->hi = a < b ? b : a;
            u->dir = a < b ? 1 : -1;
            u->tri = (int32_t)t;
        }
    }
    qsort(e, n, sizeof *e, edge_use_cmp);
    for (size_t i = 0; i < n;) {
        size_t j = i + 1;
        int fwd = e[i].dir > 0, bwd = e[i].dir < 0;
        while (j < n && e[j].lo == e[i].lo && e[j].hi == e[i].hi) {
            fwd += e[j].dir > 0;
            bwd += e[j].dir < 0;
            ++j;
        }
        size_t uses = j - i;
        rep->n_edges++;
        if (uses == 1) {
            if (rep->n_open++ == 0) rep->first_open = e[i].lo;
        } else if (uses > 2) {
            if (rep->n_nonmanifold++ == 0) {
                rep->first_nonmanifold[0] = e[i].lo;
                rep->first_nonmanifold[1] = e[i].hi;
            }
        } else if (fwd != 1 || bwd != 1) {
            if (rep->n_same_dir++ == 0) {
                rep->first_same_dir[0] = e[i].lo;
                rep->first_same_dir[1] = e[i].hi;
            }
        }
        i = j;
    }
    free(e);
    return UK_OK;
}

/* Zero area relative to the triangle's own size (longest edge squared). */
static int triangle_degenerate(const double *a, const double *b, const double *c, double *min_angle)
{
    double ab[3], bc[3], ca[3], n[3];
    uk_vec_sub(b, a, ab);
    uk_vec_sub(c, b, bc);
    uk_vec_sub(a, c, ca);
    uk_vec_cross(ab, bc, n);
    double twice_area = sqrt(uk_vec_dot(n, n));
    double l2 = fmax(uk_vec_dot(ab, ab), fmax(uk_vec_dot(bc, bc), uk_vec_dot(ca, ca)));
    /* Interior angles by atan2(|u x v|, u . v): accurate also for slivers. */
    double ang = 180.0;
    const double *u[3] = {ab, bc, ca};
    for (int k = 0; k < 3; ++k) {
        const double *p = u[k], *q = u[(k + 2) % 3]; /* edges leaving and entering a corner */
        double d = -uk_vec_dot(p, q);
        double x = atan2(twice_area, d) * (180.0 / 3.14159265358979323846);
        if (x < ang) ang = x;
    }
    *min_angle = ang;
    return !(0.5 * twice_area > 1e-12 * l2);
}

int uk_mesh_stats_compute(const uk_mesh *mesh, uk_mesh_stats *stats)
{
    UK_CHECK(stats != NULL, UK_ERR_INPUT, "uk_mesh_stats_compute: no output given");
    memset(stats, 0, sizeof *stats);
    UK_CALL(check_indices(mesh));
    stats->n_nodes = mesh->n_nodes;
    stats->n_tris = mesh->n_tris;
    stats->min_angle_deg = mesh->n_tris ? 180.0 : 0.0;
    double vol = 0;
    for (size_t t = 0; t < mesh->n_tris; ++t) {
        const int32_t *tri = mesh->tris + 3 * t;
        const double *a = mesh->nodes + 3 * (size_t)tri[0];
        const double *b = mesh->nodes + 3 * (size_t)tri[1];
        const double *c = mesh->nodes + 3 * (size_t)tri[2];
        double bc[3], area, ang;
        uk_vec_cross(b, c, bc);
        vol += uk_vec_dot(a, bc);
        uk_mesh_triangle_normal(mesh, t, NULL, &area);
        stats->n_tris_by_tag[mesh->tags[t]]++;
        stats->area_by_tag[mesh->tags[t]] += area;
        if (triangle_degenerate(a, b, c, &ang)) stats->n_degenerate++;
        if (ang < stats->min_angle_deg) {
            stats->min_angle_deg = ang;
            stats->min_angle_tri = t;
        }
    }
    stats->volume = vol / 6.0;
    uk_mesh_edge_report rep;
    UK_CALL(edge_topology(mesh, &rep));
    stats->n_open_edges = rep.n_open;
    stats->n_bad_edges = rep.n_nonmanifold + rep.n_same_dir;
    return UK_OK;
}

int uk_mesh_check(const uk_mesh *mesh)
{
    UK_CALL(check_indices(mesh));
    UK_CHECK(mesh->n_tris > 0, UK_ERR_INPUT, "mesh is empty: it has no triangles");
    uk_mesh_edge_report rep;
    UK_CALL(edge_topology(mesh, &rep));
    const double *x;
    if (rep.n_open) {
        x = mesh->nodes + 3 * (size_t)rep.first_open;
        return UK_ERROR(UK_ERR_INPUT,
                        "mesh is not closed: %zu edges belong to one triangle only (first at node %d "
                        "(%g, %g, %g))",
                        rep.n_open, (int)rep.first_open, x[0], x[1], x[2]);
    }
    if (rep.n_nonmanifold) {
        x = mesh->nodes + 3 * (size_t)rep.first_nonmanifold[0];
        return UK_ERROR(UK_ERR_INPUT,
                        "mesh is not a single closed surface: %zu edges belong to more than two "
                        "triangles (first between nodes %d and %d at (%g, %g, %g))",
                        rep.n_nonmanifold, (int)rep.first_nonmanifold[0],
                        (int)rep.first_nonmanifold[1], x[0], x[1], x[2]);
    }
    if (rep.n_same_dir) {
        x = mesh->nodes + 3 * (size_t)rep.first_same_dir[0];
        return UK_ERROR(UK_ERR_INPUT,
                        "inconsistent orientation: %zu edges are used twice in the same direction "
                        "(first between nodes %d and %d at (%g, %g, %g)); some triangles are flipped",
                        rep.n_same_dir, (int)rep.first_same_dir[0], (int)rep.first_same_dir[1], x[0],
                        x[1], x[2]);
    }
    uk_mesh_stats st;
    UK_CALL(uk_mesh_stats_compute(mesh, &st));
    if (st.n_degenerate) {
        size_t t;
        double ang;
        for (t = 0; t < mesh->n_tris; ++t) {
            const int32_t *tri = mesh->tris + 3 * t;
            if (triangle_degenerate(mesh->nodes + 3 * (size_t)tri[0], mesh->nodes + 3 * (size_t)tri[1],
                                    mesh->nodes + 3 * (size_t)tri[2], &ang))
                break;
        }
        x = mesh->nodes + 3 * (size_t)mesh->tris[3 * t];
        return UK_ERROR(UK_ERR_INPUT,
                        "mesh has %zu degenerate triangles of zero area (first: triangle %zu at "
                        "(%g, %g, %g))",
                        st.n_degenerate, t, x[0], x[1], x[2]);
    }
    if (!(st.volume > 0)) {
        return UK_ERROR(UK_ERR_INPUT,
                        "mesh encloses a negative volume (%g m^3): normals point into the liquid",
                        st.volume);
    }
    return UK_OK;
}
