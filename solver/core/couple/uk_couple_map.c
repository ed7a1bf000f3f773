/* uk_couple_map — the particle <-> node maps of the coupling: every point of
 * the wetted roof belongs to the bottom particle nearest to it in plan (the
 * particle's cell, a Voronoi cell clipped to the wetted roof), so the cells
 * tile the roof exactly, to the wall or the roof edge, whatever the lattice.
 * Scheme and the reasons: docs/coupling.md, section 3. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "uk_couple_impl.h"
#include "uk_error.h"

/* Uniform grid over the bottom particles' rest positions in plan. */
typedef struct {
    double x0, y0, h;
    int nx, ny;
    int32_t *start, *item; /* [nx ny + 1], [nb] bottom indices by cell */
} plan_grid;

static int grid_build(const uk_couple *c, double h, plan_grid *g)
{
    double lo[2] = {INFINITY, INFINITY}, hi[2] = {-INFINITY, -INFINITY};
    for (size_t b = 0; b < c->nb; b++)
        for (int d = 0; d < 2; d++) {
            const double v = c->x0[3 * (size_t)c->bottom[b] + d];
            lo[d] = fmin(lo[d], v);
            hi[d] = fmax(hi[d], v);
        }
    g->h = h;
    g->x0 = lo[0];
    g->y0 = lo[1];
    g->nx = (int)((hi[0] - lo[0]) / h) + 1;
    g->ny = (int)((hi[1] - lo[1]) / h) + 1;
    const size_t ncell = (size_t)g->nx * (size_t)g->ny;
    g->start = calloc(ncell + 1, sizeof *g->start);
    g->item = malloc(c->nb * sizeof *g->item);
    UK_CHECK(g->start && g->item, UK_ERR_NOMEM, "couple: out of memory");
    for (size_t b = 0; b < c->nb; b++) {
        const double *x = &c->x0[3 * (size_t)c->bottom[b]];
        const int ix = (int)((x[0] - g->x0) / h), iy = (int)((x[1] - g->y0) / h);
        g->start[(size_t)iy * (size_t)g->nx + (size_t)ix + 1]++;
    }
    for (size_t k = 0; k < ncell; k++) g->start[k + 1] += g->start[k];
    int32_t *fill = calloc(ncell, sizeof *fill);
    UK_CHECK(fill, UK_ERR_NOMEM, "couple: out of memory");
    for (size_t b = 0; b < c->nb; b++) {
        const double *x = &c->x0[3 * (size_t)c->bottom[b]];
        const size_t cell = (size_t)((int)((x[1] - g->y0) / h)) * (size_t)g->nx + (size_t)((int)((x[0] - g->x0) / h));
        g->item[g->start[cell] + fill[cell]++] = (int32_t)b;
    }
    free(fill);
    return UK_OK;
}

/* The bottom particle nearest to (x, y): rings of grid cells outwards until
 * no unvisited cell can hold a nearer one.  Ties go to the lower index. */
static size_t grid_nearest(const uk_couple *c, const plan_grid *g, double x, double y)
{
    int cx = (int)floor((x - g->x0) / g->h), cy = (int)floor((y - g->y0) / g->h);
    double best = INFINITY;
    size_t arg = 0;
    for (int ring = 0;; ring++) {
        for (int iy = cy - ring; iy <= cy + ring; iy++)
            for (int ix = cx - ring; ix <= cx + ring; ix++) {
                if (abs(ix - cx) != ring && abs(iy - cy) != ring) continue;
                if (ix < 0 || iy < 0 || ix >= g->nx || iy >= g->ny) continue;
                const size_t cell = (size_t)iy * (size_t)g->nx + (size_t)ix;
                for (int32_t k = g->start[cell]; k < g->start[cell + 1]; k++) {
                    const size_t b = (size_t)g->item[k];
                    const double *p = &c->x0[3 * (size_t)c->bottom[b]];
                    const double d2 = (p[0] - x) * (p[0] - x) + (p[1] - y) * (p[1] - y);
                    if (d2 < best || (d2 == best && b < arg)) {
                        best = d2;
                        arg = b;
                    }
                }
            }
        /* every cell outside this ring is at least ring * h away */
        const double reach = (double)ring * g->h;
        if (best < INFINITY && reach * reach >= best) return arg;
        if (ring > g->nx + g->ny + 2) return arg;
    }
}

typedef struct {
    int32_t node, part; /* roof node, bottom index */
    double w;           /* m^2: integral of the node's hat over the particle's cell */
} map_entry;

/* Room for more entries in *e (count ne, capacity *cap). */
static int reserve(map_entry **e, size_t ne, size_t more, size_t *cap)
{
    if (ne + more <= *cap) return UK_OK;
    *cap = 2 * (ne + more) + 1024;
    map_entry *grown = realloc(*e, *cap * sizeof **e);
    UK_CHECK(grown, UK_ERR_NOMEM, "couple: out of memory for the particle-node map");
    *e = grown;
    return UK_OK;
}

/* Order the entries by node, then by part, equal keys kept in the order
 * they came (so their weights sum in that order): two stable counting
 * passes, by part and then by node, O(ne) where a comparison sort of the
 * million entries was most of the coupler's set-up. */
static int sort_entries(map_entry *e, size_t ne)
{
    if (ne < 2) return UK_OK;
    int32_t top = 0;
    for (size_t k = 0; k < ne; k++) {
        UK_CHECK(e[k].node >= 0 && e[k].part >= 0, UK_ERR_NUMERIC, "couple: a negative index in the particle-node map");
        if (e[k].node > top) top = e[k].node;
        if (e[k].part > top) top = e[k].part;
    }
    size_t *count = calloc((size_t)top + 2, sizeof *count);
    map_entry *tmp = malloc(ne * sizeof *tmp);
    if (!count || !tmp) {
        free(count);
        free(tmp);
        return UK_ERROR(UK_ERR_NOMEM, "couple: out of memory for the particle-node map");
    }
    for (int pass = 0; pass < 2; pass++) {
        map_entry *from = pass == 0 ? e : tmp, *to = pass == 0 ? tmp : e;
        memset(count, 0, ((size_t)top + 2) * sizeof *count);
        for (size_t k = 0; k < ne; k++) count[(size_t)(pass == 0 ? from[k].part : from[k].node) + 1]++;
        for (size_t v = 0; v <= (size_t)top; v++) count[v + 1] += count[v];
        for (size_t k = 0; k < ne; k++) to[count[(size_t)(pass == 0 ? from[k].part : from[k].node)]++] = from[k];
    }
    free(count);
    free(tmp);
    return UK_OK;
}

/* Sharpen the rows.  Row i so far is the cell-weighted average of the
 * particle velocities over node i's hat, ubar = D^-1 B v: a smoothing that
 * lowers a smooth mode by about (k h)^2 / 12 and with it the added mass the
 * roof feels (+0.4 % in the first frequency at 0.06 m elements).  The L2
 * projection onto the linear elements is M^-1 B v (M the consistent mass
 * matrix of the roof triangles, D its row sums); one step of its Neumann
 * series, u = ubar + D^-1 (D - M) ubar, removes the leading error and keeps
 * the rows sparse (two rings), summing to 1.  The transposed rows give the
 * pressure forces, so the power identity and a symmetric added mass hold. */
static int sharpen(uk_couple *c)
{
    int status = UK_OK;
    const uk_mesh *m = c->mesh;
    const uk_bem_nodes *bn = c->nodes;
    const size_t nr = c->nr;
    map_entry *e = NULL;
    int32_t *part = NULL;
    double *val = NULL;
    size_t ne = 0, cap = 0;
    for (size_t i = 0; i < nr; i++) /* 2 ubar */
        for (size_t k = c->w_start[i]; k < c->w_start[i + 1]; k++) {
            UK_CALL_GOTO(reserve(&e, ne, 1, &cap));
            e[ne++] = (map_entry){(int32_t)i, c->w_part[k], 2.0 * c->w_val[k]};
        }
    for (size_t t = 0; t < m->n_tris; t++) { /* - D^-1 M ubar, triangle by triangle */
        if (m->tags[t] != UK_TAG_ROOF) continue;
        double n[3], area;
        uk_mesh_triangle_normal(m, t, n, &area);
        int32_t rn[3];
        for (int k = 0; k < 3; k++) rn[k] = c->rid[bn->tri_nodes[3 * t + k]];
        for (int a = 0; a < 3; a++)
            for (int b = 0; b < 3; b++) {
                const double mab = area * (a == b ? 1.0 / 6.0 : 1.0 / 12.0) / c->dep[rn[a]];
                const size_t j = (size_t)rn[b];
                UK_CALL_GOTO(reserve(&e, ne, c->w_start[j + 1] - c->w_start[j], &cap));
                for (size_t k = c->w_start[j]; k < c->w_start[j + 1]; k++) {
                    e[ne++] = (map_entry){rn[a], c->w_part[k], -mab * c->w_val[k]};
                }
            }
    }
    UK_CALL_GOTO(sort_entries(e, ne));
    part = malloc((ne + 1) * sizeof *part);
    val = malloc((ne + 1) * sizeof *val);
    UK_CHECK_GOTO(part && val, UK_ERR_NOMEM, "couple: out of memory for the particle-node map");
    size_t used = 0;
    memset(c->w_start, 0, (nr + 1) * sizeof *c->w_start);
    for (size_t k = 0; k < ne;) {
        const int32_t node = e[k].node, p = e[k].part;
        double w = 0.0;
        for (; k < ne && e[k].node == node && e[k].part == p; k++) w += e[k].w;
        part[used] = p;
        val[used++] = w;
        c->w_start[node + 1] = used;
    }
    for (size_t i = 0; i < nr; i++)
        if (c->w_start[i + 1] < c->w_start[i]) c->w_start[i + 1] = c->w_start[i];
    free(c->w_part);
    free(c->w_val);
    c->w_part = part;
    c->w_val = val;
    part = NULL;
    val = NULL;
cleanup:
    free(part);
    free(val);
    free(e);
    return status;
}

int uk_couple_impl_build_maps(uk_couple *c, double spacing)
{
    int status = UK_OK;
    const uk_mesh *m = c->mesh;
    const uk_bem_nodes *bn = c->nodes;
    const size_t nr = c->nr;
    plan_grid g = {0};
    map_entry *e = NULL;
    size_t ne = 0, cap = 0;
    UK_CALL_GOTO(grid_build(c, spacing, &g));
    /* each roof triangle split into s^2 congruent pieces, a centroid rule on
     * each: cells are resolved to 1/6 of the lattice spacing */
    const double target = spacing / 6.0;
    for (size_t t = 0; t < m->n_tris; t++) {
        if (m->tags[t] != UK_TAG_ROOF) continue;
        const double *v[3];
        int32_t rn[3];
        for (int k = 0; k < 3; k++) {
            v[k] = &m->nodes[3 * (size_t)m->tris[3 * t + k]];
            rn[k] = c->rid[bn->tri_nodes[3 * t + k]];
            UK_CHECK_GOTO(rn[k] >= 0, UK_ERR_NUMERIC, "couple: roof triangle %zu has a non-roof BEM node", t);
        }
        double n[3], area;
        uk_mesh_triangle_normal(m, t, n, &area);
        if (!(area > 0.0)) continue;
        double longest = 0.0;
        for (int k = 0; k < 3; k++) {
            const double *a = v[k], *b = v[(k + 1) % 3];
            longest = fmax(longest, sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) +
                                         (a[2] - b[2]) * (a[2] - b[2])));
        }
        const int s = (int)fmin(256.0, fmax(1.0, ceil(longest / target)));
        const double wq = area / ((double)s * (double)s);
        UK_CALL_GOTO(reserve(&e, ne, 3 * (size_t)s * (size_t)s, &cap));
        for (int i = 0; i < s; i++)
            for (int j = 0; j < s - i; j++)
                for (int up = 0; up < 2; up++) {
                    if (!up && i + j > s - 2) continue;
                    /* centroid of the piece, barycentric (l0, l1, l2) */
                    const double l1 = up ? (3.0 * i + 1.0) / (3.0 * s) : (3.0 * i + 2.0) / (3.0 * s);
                    const double l2 = up ? (3.0 * j + 1.0) / (3.0 * s) : (3.0 * j + 2.0) / (3.0 * s);
                    const double l[3] = {1.0 - l1 - l2, l1, l2};
                    const double x = l[0] * v[0][0] + l[1] * v[1][0] + l[2] * v[2][0];
                    const double y = l[0] * v[0][1] + l[1] * v[1][1] + l[2] * v[2][1];
                    const size_t b = grid_nearest(c, &g, x, y);
                    for (int k = 0; k < 3; k++) e[ne++] = (map_entry){rn[k], (int32_t)b, wq * l[k]};
                }
    }
    UK_CALL_GOTO(sort_entries(e, ne));
    /* merge into rows */
    UK_CHECK_GOTO((c->w_start = calloc(nr + 1, sizeof *c->w_start)) && (c->dep = calloc(nr, sizeof *c->dep)) &&
                      (c->w_part = malloc((ne + 1) * sizeof *c->w_part)) &&
                      (c->w_val = malloc((ne + 1) * sizeof *c->w_val)),
                  UK_ERR_NOMEM, "couple: out of memory for the particle-node map");
    size_t used = 0;
    for (size_t k = 0; k < ne;) {
        const int32_t node = e[k].node, part = e[k].part;
        double w = 0.0;
        for (; k < ne && e[k].node == node && e[k].part == part; k++) w += e[k].w;
        c->w_part[used] = c->bottom[part];
        c->w_val[used++] = w;
        c->w_start[node + 1] = used;
        c->dep[node] += w;
        if (!c->edge[node]) c->share[c->bottom[part]] += w;
    }
    for (size_t i = 0; i < nr; i++) {
        if (c->w_start[i + 1] < c->w_start[i]) c->w_start[i + 1] = c->w_start[i]; /* a node without entries */
        UK_CHECK_GOTO(c->dep[i] > 0.0, UK_ERR_INPUT, "couple: roof node %zu at (%g, %g, %g) m has no roof cell over it", i,
                      c->xr[3 * i], c->xr[3 * i + 1], c->xr[3 * i + 2]);
        for (size_t k = c->w_start[i]; k < c->w_start[i + 1]; k++) c->w_val[k] /= c->dep[i];
    }
    UK_CALL_GOTO(sharpen(c));
cleanup:
    free(e);
    free(g.start);
    free(g.item);
    return status;
}
