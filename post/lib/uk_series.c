#include "uk_series.h"

#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "uk_error.h"

/* A point is inside a projected triangle when each barycentric coordinate
 * is >= -INSIDE_TOL: a probe exactly on an edge (a straight wall) is read from
 * the triangle, with an extrapolation error below 1e-12 of the element size. */
#define INSIDE_TOL 1e-12
/* Triangles whose xy-projection has less than this fraction of their area are
 * vertical (the roof rim) and not part of the surface seen from above. */
#define VERTICAL_TOL 1e-3

struct uk_series_probes {
    size_t n_nodes;
    size_t n_tris;   /* selected surface/roof triangles */
    int32_t *tris;   /* [n_tris][3] */
    size_t n_edges;  /* boundary edges of the selection */
    int32_t *edges;  /* [n_edges][2] */
    double max_edge; /* m, longest boundary edge (xy, initial) */
    size_t n_nodes_used;
    int32_t *used;   /* [n_nodes_used] nodes of the selected triangles */
    double *last_xy; /* [n_nodes_used][2] their xy at the last location */
    int located;     /* last_xy holds the positions the locations belong to */
    size_t n;        /* probes */
    double *xy;      /* [n][2] */
    char **names;    /* [n] or NULL */
    uk_series_where *where;
    size_t *index;   /* triangle or edge index */
    int32_t *wnode;  /* [n][3] nodes of the interpolation */
    double *weight;  /* [n][3] their weights */
    double *dist;    /* [n] xy distance to the surface, m */
    size_t searches;
};

static int cmp_edge(const void *a, const void *b)
{
    const int32_t *x = a, *y = b;
    if (x[0] != y[0]) return x[0] < y[0] ? -1 : 1;
    if (x[1] != y[1]) return x[1] < y[1] ? -1 : 1;
    return 0;
}

void uk_series_probes_destroy(uk_series_probes **probes)
{
    if (!probes || !*probes) return;
    uk_series_probes *p = *probes;
    free(p->tris);
    free(p->edges);
    free(p->used);
    free(p->last_xy);
    free(p->xy);
    if (p->names)
        for (size_t i = 0; i < p->n; i++) free(p->names[i]);
    free(p->names);
    free(p->where);
    free(p->index);
    free(p->wnode);
    free(p->weight);
    free(p->dist);
    free(p);
    *probes = NULL;
}

static char *dup_str(const char *s)
{
    size_t n = strlen(s) + 1;
    char *d = malloc(n);
    if (d) memcpy(d, s, n);
    return d;
}

int uk_series_probes_create(const uk_mesh *mesh, size_t n, const double *xy,
                            const char *const *names, uk_series_probes **out)
{
    int status = UK_OK;
    uk_series_probes *p = NULL;
    int32_t *pairs = NULL;
    unsigned char *mark = NULL;
    UK_CHECK(out != NULL, UK_ERR_INPUT, "uk_series_probes_create: no output pointer");
    *out = NULL;
    UK_CHECK(mesh != NULL && (n == 0 || xy != NULL), UK_ERR_INPUT,
             "uk_series_probes_create: no mesh or no probe positions");
    UK_CHECK_GOTO(p = calloc(1, sizeof *p), UK_ERR_NOMEM, "out of memory");
    p->n_nodes = mesh->n_nodes;
    p->n = n;

    /* surface and roof triangles that are not vertical */
    UK_CHECK_GOTO(p->tris = malloc((mesh->n_tris ? mesh->n_tris : 1) * 3 * sizeof *p->tris),
                  UK_ERR_NOMEM, "out of memory");
    for (size_t t = 0; t < mesh->n_tris; t++) {
        if (mesh->tags[t] != UK_TAG_SURFACE && mesh->tags[t] != UK_TAG_ROOF) continue;
        const int32_t *v = mesh->tris + 3 * t;
        UK_CHECK_GOTO(v[0] >= 0 && v[1] >= 0 && v[2] >= 0 && (size_t)v[0] < mesh->n_nodes &&
                          (size_t)v[1] < mesh->n_nodes && (size_t)v[2] < mesh->n_nodes,
                      UK_ERR_INPUT, "mesh triangle %zu has a node index out of range", t);
        double normal[3], area;
        uk_mesh_triangle_normal(mesh, t, normal, &area);
        if (!(area > 0.0) || fabs(normal[2]) < VERTICAL_TOL) continue;
        memcpy(p->tris + 3 * p->n_tris, v, 3 * sizeof *v);
        p->n_tris++;
    }
    UK_CHECK_GOTO(p->n_tris > 0, UK_ERR_INPUT,
                  "the mesh has no liquid surface (no triangle tagged surface or roof facing up)");

    /* boundary edges: used by one selected triangle */
    UK_CHECK_GOTO(pairs = malloc(p->n_tris * 3 * 2 * sizeof *pairs), UK_ERR_NOMEM, "out of memory");
    for (size_t t = 0; t < p->n_tris; t++)
        for (int k = 0; k < 3; k++) {
            int32_t a = p->tris[3 * t + k], b = p->tris[3 * t + (k + 1) % 3];
            pairs[2 * (3 * t + k)] = a < b ? a : b;
            pairs[2 * (3 * t + k) + 1] = a < b ? b : a;
        }
    size_t n_pairs = 3 * p->n_tris;
    qsort(pairs, n_pairs, 2 * sizeof *pairs, cmp_edge);
    UK_CHECK_GOTO(p->edges = malloc(n_pairs * 2 * sizeof *p->edges), UK_ERR_NOMEM, "out of memory");
    for (size_t i = 0; i < n_pairs;) {
        size_t j = i + 1;
        while (j < n_pairs && cmp_edge(pairs + 2 * i, pairs + 2 * j) == 0) j++;
        if (j - i == 1) {
            memcpy(p->edges + 2 * p->n_edges, pairs + 2 * i, 2 * sizeof *pairs);
            const double *a = mesh->nodes + 3 * pairs[2 * i], *b = mesh->nodes + 3 * pairs[2 * i + 1];
            double len = hypot(b[0] - a[0], b[1] - a[1]);
            if (len > p->max_edge) p->max_edge = len;
            p->n_edges++;
        }
        i = j;
    }

    /* nodes whose horizontal motion invalidates the locations */
    UK_CHECK_GOTO(mark = calloc(mesh->n_nodes ? mesh->n_nodes : 1, 1), UK_ERR_NOMEM, "out of memory");
    for (size_t k = 0; k < 3 * p->n_tris; k++) mark[p->tris[k]] = 1;
    for (size_t i = 0; i < mesh->n_nodes; i++) p->n_nodes_used += mark[i];
    UK_CHECK_GOTO(p->used = malloc(p->n_nodes_used * sizeof *p->used), UK_ERR_NOMEM, "out of memory");
    UK_CHECK_GOTO(p->last_xy = malloc(p->n_nodes_used * 2 * sizeof *p->last_xy), UK_ERR_NOMEM,
                  "out of memory");
    for (size_t i = 0, k = 0; i < mesh->n_nodes; i++)
        if (mark[i]) p->used[k++] = (int32_t)i;

    size_t m = n ? n : 1;
    UK_CHECK_GOTO((p->xy = malloc(m * 2 * sizeof *p->xy)) && (p->where = calloc(m, sizeof *p->where)) &&
                      (p->index = calloc(m, sizeof *p->index)) &&
                      (p->wnode = calloc(m * 3, sizeof *p->wnode)) &&
                      (p->weight = calloc(m * 3, sizeof *p->weight)) && (p->dist = calloc(m, sizeof *p->dist)),
                  UK_ERR_NOMEM, "out of memory");
    for (size_t i = 0; i < n; i++) {
        UK_CHECK_GOTO(isfinite(xy[2 * i]) && isfinite(xy[2 * i + 1]), UK_ERR_INPUT,
                      "probe %zu: position is not finite", i);
        p->xy[2 * i] = xy[2 * i];
        p->xy[2 * i + 1] = xy[2 * i + 1];
    }
    if (names && n) {
        UK_CHECK_GOTO(p->names = calloc(n, sizeof *p->names), UK_ERR_NOMEM, "out of memory");
        for (size_t i = 0; i < n; i++)
            UK_CHECK_GOTO(p->names[i] = dup_str(names[i] ? names[i] : ""), UK_ERR_NOMEM, "out of memory");
    }
    *out = p;
    p = NULL;
cleanup:
    free(pairs);
    free(mark);
    uk_series_probes_destroy(&p);
    return status;
}

/* Barycentric coordinates of (x, y) in the xy-projection of triangle t;
 * returns the smallest one (-inf for a degenerate projection). */
static double barycentric(const uk_series_probes *p, size_t t, const double *nodes, double x, double y,
                          double w[3])
{
    const int32_t *v = p->tris + 3 * t;
    const double *a = nodes + 3 * v[0], *b = nodes + 3 * v[1], *c = nodes + 3 * v[2];
    double d = (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
    if (d == 0.0 || !isfinite(d)) return -INFINITY;
    w[0] = ((b[0] - x) * (c[1] - y) - (b[1] - y) * (c[0] - x)) / d;
    w[1] = ((c[0] - x) * (a[1] - y) - (c[1] - y) * (a[0] - x)) / d;
    w[2] = 1.0 - w[0] - w[1];
    double m = w[0] < w[1] ? w[0] : w[1];
    return m < w[2] ? m : w[2];
}

static void set_triangle(uk_series_probes *p, size_t i, size_t t, const double w[3])
{
    p->where[i] = UK_SERIES_TRIANGLE;
    p->index[i] = t;
    p->dist[i] = 0.0;
    for (int k = 0; k < 3; k++) {
        p->wnode[3 * i + k] = p->tris[3 * t + k];
        p->weight[3 * i + k] = w[k];
    }
}

/* Locate probe i for the node positions `nodes`. */
static int locate(uk_series_probes *p, size_t i, const double *nodes)
{
    double x = p->xy[2 * i], y = p->xy[2 * i + 1], w[3];
    if (p->where[i] == UK_SERIES_TRIANGLE && barycentric(p, p->index[i], nodes, x, y, w) >= -INSIDE_TOL) {
        set_triangle(p, i, p->index[i], w);
        return UK_OK;
    }
    p->searches++;
    /* the triangle containing the point best (largest smallest coordinate) */
    double best = -INFINITY, bw[3] = {0, 0, 0};
    size_t bt = 0;
    for (size_t t = 0; t < p->n_tris; t++) {
        double m = barycentric(p, t, nodes, x, y, w);
        if (m > best) {
            best = m;
            bt = t;
            memcpy(bw, w, sizeof bw);
            if (m >= 0.0) break; /* strictly inside or on an edge: no better one */
        }
    }
    if (best >= -INSIDE_TOL) {
        set_triangle(p, i, bt, bw);
        return UK_OK;
    }
    /* outside: nearest point of the boundary edges, in xy */
    double bd = INFINITY, bs = 0.0;
    size_t be = 0;
    for (size_t e = 0; e < p->n_edges; e++) {
        const double *a = nodes + 3 * p->edges[2 * e], *b = nodes + 3 * p->edges[2 * e + 1];
        double ex = b[0] - a[0], ey = b[1] - a[1], l2 = ex * ex + ey * ey;
        double s = l2 > 0.0 ? ((x - a[0]) * ex + (y - a[1]) * ey) / l2 : 0.0;
        s = s < 0.0 ? 0.0 : (s > 1.0 ? 1.0 : s);
        double dx = a[0] + s * ex - x, dy = a[1] + s * ey - y, d2 = dx * dx + dy * dy;
        if (d2 < bd) {
            bd = d2;
            bs = s;
            be = e;
        }
    }
    double dist = sqrt(bd);
    const char *name = p->names ? p->names[i] : "";
    UK_CHECK(p->n_edges > 0 && dist <= 0.5 * p->max_edge, UK_ERR_INPUT,
             "probe %s%s%zu at (%g, %g) m is %.3g m outside the liquid surface (expected inside the "
             "tank or on its wall)",
             name, *name ? " (#" : "#", i, x, y, dist);
    p->where[i] = UK_SERIES_EDGE;
    p->index[i] = be;
    p->dist[i] = dist;
    p->wnode[3 * i] = p->edges[2 * be];
    p->wnode[3 * i + 1] = p->edges[2 * be + 1];
    p->wnode[3 * i + 2] = p->edges[2 * be];
    p->weight[3 * i] = 1.0 - bs;
    p->weight[3 * i + 1] = bs;
    p->weight[3 * i + 2] = 0.0;
    return UK_OK;
}

int uk_series_probes_eval(uk_series_probes *p, const double *nodes, const double *values, double *out)
{
    UK_CHECK(p && nodes && (p->n == 0 || out), UK_ERR_INPUT, "uk_series_probes_eval: missing argument");
    int moved = !p->located;
    for (size_t k = 0; k < p->n_nodes_used && !moved; k++) {
        const double *v = nodes + 3 * p->used[k];
        moved = v[0] != p->last_xy[2 * k] || v[1] != p->last_xy[2 * k + 1];
    }
    if (moved) {
        for (size_t k = 0; k < p->n_nodes_used; k++) {
            const double *v = nodes + 3 * p->used[k];
            UK_CHECK(isfinite(v[0]) && isfinite(v[1]) && isfinite(v[2]), UK_ERR_NUMERIC,
                     "surface node %d has a non-finite position", (int)p->used[k]);
        }
        p->located = 0;
        for (size_t i = 0; i < p->n; i++) UK_CALL(locate(p, i, nodes));
        for (size_t k = 0; k < p->n_nodes_used; k++) {
            p->last_xy[2 * k] = nodes[3 * p->used[k]];
            p->last_xy[2 * k + 1] = nodes[3 * p->used[k] + 1];
        }
        p->located = 1;
    }
    for (size_t i = 0; i < p->n; i++) {
        double s = 0.0;
        for (int k = 0; k < 3; k++) {
            int32_t v = p->wnode[3 * i + k];
            double w = p->weight[3 * i + k];
            if (w != 0.0) s += w * (values ? values[v] : nodes[3 * v + 2]);
        }
        out[i] = s;
    }
    return UK_OK;
}

uk_series_where uk_series_probes_where(const uk_series_probes *p, size_t i, double *distance)
{
    if (!p || i >= p->n) {
        if (distance) *distance = NAN;
        return UK_SERIES_UNLOCATED;
    }
    if (distance) *distance = p->dist[i];
    return p->where[i];
}

size_t uk_series_probes_searches(const uk_series_probes *p)
{
    return p ? p->searches : 0;
}

int uk_series_track_nearest(const uk_roof *roof, double x, double y, size_t *index)
{
    UK_CHECK(roof && index, UK_ERR_INPUT, "uk_series_track_nearest: missing argument");
    UK_CHECK(roof->n > 0, UK_ERR_INPUT, "the roof has no particles to track");
    double dmin = INFINITY;
    for (size_t i = 0; i < roof->n; i++) {
        double d = hypot(roof->positions[3 * i] - x, roof->positions[3 * i + 1] - y);
        if (d < dmin) dmin = d;
    }
    size_t best = 0;
    double ztop = -INFINITY;
    for (size_t i = 0; i < roof->n; i++) {
        double d = hypot(roof->positions[3 * i] - x, roof->positions[3 * i + 1] - y);
        double tol = 1e-6 * (roof->radii ? roof->radii[i] : 0.0);
        if (d <= dmin + tol && roof->positions[3 * i + 2] > ztop) {
            ztop = roof->positions[3 * i + 2];
            best = i;
        }
    }
    *index = best;
    return UK_OK;
}

void uk_series_probes_centroid(const uk_series_probes *p, const double *nodes, double *x, double *y)
{
    double sa = 0.0, sx = 0.0, sy = 0.0;
    for (size_t t = 0; t < p->n_tris; t++) {
        const int32_t *v = p->tris + 3 * t;
        const double *a = nodes + 3 * v[0], *b = nodes + 3 * v[1], *c = nodes + 3 * v[2];
        double area = 0.5 * fabs((b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]));
        sa += area;
        sx += area * (a[0] + b[0] + c[0]) / 3.0;
        sy += area * (a[1] + b[1] + c[1]) / 3.0;
    }
    *x = sa > 0.0 ? sx / sa : 0.0;
    *y = sa > 0.0 ? sy / sa : 0.0;
}

static int cmp_interval(const void *a, const void *b)
{
    const double *x = a, *y = b;
    return x[0] < y[0] ? -1 : x[0] > y[0];
}

int uk_series_probes_line(const uk_series_probes *p, const double *nodes, double y0, double *x_min, double *x_max)
{
    /* each triangle's crossing [lo, hi], merged where they overlap or touch; the longest piece */
    double *iv = malloc((p->n_tris ? p->n_tris : 1) * 2 * sizeof *iv);
    UK_CHECK(iv, UK_ERR_NOMEM, "out of memory");
    size_t n = 0;
    for (size_t t = 0; t < p->n_tris; t++) {
        double lo = INFINITY, hi = -INFINITY;
        for (int k = 0; k < 3; k++) {
            const double *a = nodes + 3 * p->tris[3 * t + k], *b = nodes + 3 * p->tris[3 * t + (k + 1) % 3];
            if ((a[1] - y0) * (b[1] - y0) > 0.0) continue; /* the edge lies on one side */
            double x0 = a[0], x1 = b[0];                   /* an edge along the line */
            if (a[1] != b[1]) x0 = x1 = a[0] + (y0 - a[1]) / (b[1] - a[1]) * (b[0] - a[0]);
            lo = fmin(lo, fmin(x0, x1));
            hi = fmax(hi, fmax(x0, x1));
        }
        if (lo <= hi) {
            iv[2 * n] = lo;
            iv[2 * n + 1] = hi;
            n++;
        }
    }
    qsort(iv, n, 2 * sizeof *iv, cmp_interval);
    double best_lo = 0.0, best_hi = 0.0;
    for (size_t i = 0; i < n;) {
        double lo = iv[2 * i], hi = iv[2 * i + 1];
        size_t j = i + 1;
        for (; j < n && iv[2 * j] <= hi + 1e-12 * (fabs(hi) + 1.0); j++) hi = fmax(hi, iv[2 * j + 1]);
        if (hi - lo > best_hi - best_lo) best_lo = lo, best_hi = hi;
        i = j;
    }
    free(iv);
    UK_CHECK(best_lo < best_hi, UK_ERR_INPUT, "the line y = %g m misses the liquid surface", y0);
    *x_min = best_lo;
    *x_max = best_hi;
    return UK_OK;
}
