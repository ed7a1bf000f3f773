/* BEM nodes: the mesh check, multiple nodes (node splitting at corners and
 * condition changes), edge rows, and the fit stencils with their
 * coefficients (uk_bem_fits.c) on the current mesh.  docs/bem.md. */
#include "uk_bem_impl.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "uk_error.h"
#include "uk_vec.h"

/* ---- mesh check ---- */

typedef struct { int32_t lo, hi, tri; int8_t fwd; } edge_rec;

static int edge_cmp(const void *x, const void *y)
{
    const edge_rec *a = x, *b = y;
    if (a->lo != b->lo) return a->lo < b->lo ? -1 : 1;
    if (a->hi != b->hi) return a->hi < b->hi ? -1 : 1;
    return (a->tri > b->tri) - (a->tri < b->tri);
}

static int check_mesh(const uk_mesh *mesh)
{
    int status = UK_OK;
    edge_rec *e = NULL;
    UK_CHECK(mesh != NULL, UK_ERR_INPUT, "BEM: mesh is NULL");
    UK_CHECK(mesh->n_nodes >= 4 && mesh->n_tris >= 4 && mesh->nodes && mesh->tris, UK_ERR_INPUT,
             "BEM mesh: %zu nodes and %zu triangles cannot enclose a volume (need >= 4 of each)",
             mesh->n_nodes, mesh->n_tris);
    const size_t nt = mesh->n_tris;
    double vol = 0.0;
    for (size_t t = 0; t < nt; t++) {
        const int32_t *tv = mesh->tris + 3 * t;
        for (int k = 0; k < 3; k++)
            UK_CHECK(tv[k] >= 0 && (size_t)tv[k] < mesh->n_nodes, UK_ERR_INPUT,
                     "BEM mesh: triangle %zu refers to node %d, expected 0..%zu", t, (int)tv[k],
                     mesh->n_nodes - 1);
        UK_CHECK(tv[0] != tv[1] && tv[1] != tv[2] && tv[0] != tv[2], UK_ERR_INPUT,
                 "BEM mesh: triangle %zu repeats a node (%d, %d, %d): degenerate", t, (int)tv[0],
                 (int)tv[1], (int)tv[2]);
        if (mesh->tags)
            UK_CHECK(mesh->tags[t] >= 0 && mesh->tags[t] < UK_TAG_COUNT, UK_ERR_INPUT,
                     "BEM mesh: triangle %zu has tag %d, expected 0..%d", t, (int)mesh->tags[t],
                     UK_TAG_COUNT - 1);
        const double *a = mesh->nodes + 3 * tv[0], *b = mesh->nodes + 3 * tv[1],
                     *c = mesh->nodes + 3 * tv[2];
        double n[3], A, hmax;
        uk_bem_tri_geometry(a, b, c, n, &A, &hmax);
        UK_CHECK(isfinite(A) && A > 1e-10 * hmax * hmax, UK_ERR_INPUT,
                 "BEM mesh: triangle %zu (nodes %d, %d, %d) is degenerate: area %.3g m^2 for "
                 "longest edge %.3g m", t, (int)tv[0], (int)tv[1], (int)tv[2], A, hmax);
        double bc[3];
        uk_vec_cross(b, c, bc);
        vol += uk_vec_dot(a, bc) / 6.0;
    }
    UK_CHECK_GOTO(e = malloc(3 * nt * sizeof *e), UK_ERR_NOMEM, "BEM mesh check: out of memory");
    for (size_t t = 0; t < nt; t++) {
        for (int k = 0; k < 3; k++) {
            int32_t u = mesh->tris[3 * t + k], v = mesh->tris[3 * t + (k + 1) % 3];
            edge_rec *r = e + 3 * t + k;
            r->lo = u < v ? u : v;
            r->hi = u < v ? v : u;
            r->tri = (int32_t)t;
            r->fwd = u < v;
        }
    }
    qsort(e, 3 * nt, sizeof *e, edge_cmp);
    for (size_t i = 0; i < 3 * nt;) {
        size_t j = i;
        while (j < 3 * nt && e[j].lo == e[i].lo && e[j].hi == e[i].hi) j++;
        UK_CHECK_GOTO(j - i != 1, UK_ERR_INPUT,
                      "BEM mesh: the surface is open: edge (%d, %d) belongs to triangle %d only "
                      "(a closed boundary needs 2)", (int)e[i].lo, (int)e[i].hi, (int)e[i].tri);
        UK_CHECK_GOTO(j - i == 2, UK_ERR_INPUT,
                      "BEM mesh: edge (%d, %d) belongs to %zu triangles (non-manifold; expected 2)",
                      (int)e[i].lo, (int)e[i].hi, j - i);
        UK_CHECK_GOTO(e[i].fwd != e[i + 1].fwd, UK_ERR_INPUT,
                      "BEM mesh: inconsistent orientation: triangles %d and %d run through edge "
                      "(%d, %d) in the same direction", (int)e[i].tri, (int)e[i + 1].tri,
                      (int)e[i].lo, (int)e[i].hi);
        i = j;
    }
    UK_CHECK_GOTO(vol > 0.0, UK_ERR_INPUT,
                  "BEM mesh: the triangles enclose a volume of %.6g m^3: they must be oriented "
                  "with (b-a)x(c-a) pointing out of the liquid", vol);
cleanup:
    free(e);
    return status;
}

/* ---- BEM nodes ---- */

void uk_bem_nodes_destroy(uk_bem_nodes **nodes)
{
    if (!nodes || !*nodes) return;
    uk_bem_nodes *b = *nodes;
    free(b->x); free(b->normal); free(b->weight); free(b->mesh_node); free(b->tag);
    free(b->dirichlet); free(b->first_copy); free(b->n_copies); free(b->tri_nodes);
    uk_bem_fit_data *fd = b->fit;
    if (fd) {
        free(fd->coll_x); free(fd->rel_a); free(fd->rel_b); free(fd->rel_cq); free(fd->rel_start);
        free(fd->rel_node); free(fd->rel_coef);
        free(fd->quad_start); free(fd->quad_node); free(fd->quad_coef);
        free(fd->grad_start); free(fd->grad_node); free(fd->grad_coef); free(fd->quad_curv);
        free(fd->grad_slope); free(fd->rel_cqa); free(fd->quad_copy); free(fd->quad_qmap); free(fd->quad_q);
        free(fd->fit_off); free(fd->fit_curved); free(fd->rel_k2);
        free(fd->cont_a); free(fd->cont_b); free(fd->cont_cq);
        free(fd);
    }
    free(b);
    *nodes = NULL;
}

static int find_root(int *parent, int i)
{
    while (parent[i] != i) { parent[i] = parent[parent[i]]; i = parent[i]; }
    return i;
}

int uk_bem_nodes_update(uk_bem_nodes *b, const uk_mesh *mesh)
{
    UK_CHECK(b && mesh && mesh->n_nodes == b->n_mesh_nodes && mesh->n_tris == b->n_tris,
             UK_ERR_INPUT, "BEM nodes update: the mesh has %zu nodes and %zu triangles, the BEM "
             "nodes were built for %zu and %zu", mesh ? mesh->n_nodes : 0,
             mesh ? mesh->n_tris : 0, b ? b->n_mesh_nodes : 0, b ? b->n_tris : 0);
    uk_bem_fit_data *fd = b->fit;
    for (size_t j = 0; j < b->n; j++) {
        memcpy(b->x + 3 * j, mesh->nodes + 3 * (size_t)b->mesh_node[j], 3 * sizeof(double));
        b->normal[3 * j] = b->normal[3 * j + 1] = b->normal[3 * j + 2] = 0.0;
        b->weight[j] = 0.0;
    }
    for (size_t t = 0; t < b->n_tris; t++) {
        const int32_t *tv = mesh->tris + 3 * t;
        const double *V[3] = {mesh->nodes + 3 * tv[0], mesh->nodes + 3 * tv[1], mesh->nodes + 3 * tv[2]};
        double n[3], A, hmax;
        uk_bem_tri_geometry(V[0], V[1], V[2], n, &A, &hmax);
        UK_CHECK(isfinite(A) && A > 1e-10 * hmax * hmax, UK_ERR_INPUT,
                 "BEM: triangle %zu became degenerate (area %.3g m^2)", t, A);
        for (int k = 0; k < 3; k++) {
            double e1[3], e2[3];
            uk_vec_sub(V[(k + 1) % 3], V[k], e1);
            uk_vec_sub(V[(k + 2) % 3], V[k], e2);
            double cosang = uk_vec_dot(e1, e2) / (uk_vec_norm(e1) * uk_vec_norm(e2));
            double ang = acos(cosang < -1 ? -1 : cosang > 1 ? 1 : cosang);
            int32_t j = b->tri_nodes[3 * t + k];
            for (int d = 0; d < 3; d++) b->normal[3 * j + d] += ang * n[d];
            b->weight[j] += A / 3.0;
        }
    }
    for (size_t j = 0; j < b->n; j++) {
        double nn = uk_vec_norm(b->normal + 3 * j);
        for (int d = 0; d < 3; d++) b->normal[3 * j + d] /= nn;
    }
    for (size_t i = 0; i < b->n_mesh_nodes; i++) memcpy(fd->coll_x + 3 * i, mesh->nodes + 3 * i, 3 * sizeof(double));
    for (size_t r = 0; r < fd->n_rel; r++) {
        int32_t ja = fd->rel_a[r], jb = fd->rel_b[r];
        memcpy(fd->coll_x + 3 * (b->n_mesh_nodes + r), b->x + 3 * ja, 3 * sizeof(double));
        const double *na = b->normal + 3 * ja, *nb = b->normal + 3 * jb;
        double c = uk_vec_dot(na, nb);
        UK_CHECK(1.0 + c > 1e-3, UK_ERR_INPUT,
                 "BEM: the faces meeting at mesh node %d fold back onto each other (normals %.3g "
                 "degrees apart)", (int)b->mesh_node[ja], acos(fmax(-1.0, c)) * 180.0 / UK_BEM_PI);
        double scale = sqrt(b->weight[ja] + b->weight[jb]); /* a local length, m */
        fd->rel_cq[r] = fd->rel_cqa[r] = scale * (1.0 + c);
        /* cubic edge fits on both sides or on neither (one side's cubic against
         * the other's quadratic made the 2 cm baffle rim worse, docs/bem.md) */
        int modes[2] = {3, 3};
        for (int attempt = 0; attempt < 2; attempt++) {
            if (attempt == 1 && (!fd->rel_k2 || (modes[0] >= 3 && modes[1] >= 3))) break;
            for (int side = 0; side < 2; side++) {
                int32_t s0 = fd->rel_start[2 * r + side], s1 = fd->rel_start[2 * r + side + 1];
                const double *nf = side ? nb : na, *no = side ? na : nb;
                int curved = 0;
                uint8_t *fc = fd->fit_curved ? fd->fit_curved + b->n + 2 * r + side : NULL;
                if (fc && fd->curved_fits >= 1) curved = fd->fits_decided ? *fc : -1;
                int k2 = fd->rel_k2 ? fd->rel_k2[2 * r + side] : 0;
                UK_CALL(uk_bem_fit_gradient(mesh, b->mesh_node[ja], nf, fd->rel_node + s0, s1 - s0, no,
                                     side ? -scale : scale, fd->rel_coef + s0, &curved, attempt ? -k2 : k2,
                                     &modes[side]));
                if (fc && !fd->fits_decided) *fc = (uint8_t)(curved > 0);
            }
        }
        for (int side = 0; side < 2; side++) {
            int32_t s0 = fd->rel_start[2 * r + side], s1 = fd->rel_start[2 * r + side + 1];
            const double *nf = side ? nb : na;
            if (fd->grad_slope) {
                /* the fitted derivative contains q times the slope of the
                 * stencil's surface against the copy's tangent plane (docs/bem.md) */
                double sigma = 0.0, r0[3];
                const double *xm = mesh->nodes + 3 * (size_t)b->mesh_node[ja];
                for (int32_t k = s0; k < s1; k++) {
                    uk_vec_sub(mesh->nodes + 3 * (size_t)fd->rel_node[k], xm, r0);
                    sigma += fd->rel_coef[k] * uk_vec_dot(r0, nf);
                }
                if (side) fd->rel_cq[r] += sigma;
                else fd->rel_cqa[r] -= sigma;
            }
        }
    }
    if (fd->quad_start)
        for (size_t t = 0; t < b->n_tris; t++) {
            if (fd->fits_decided && fd->fit_off[t]) continue; /* stays linear (zeros from creation) */
            int curved = 0;
            uint8_t *fc = fd->fit_curved ? fd->fit_curved + b->n + 2 * fd->n_rel + t : NULL;
            if (fc && fd->curved_fits >= 3) curved = fd->fits_decided ? *fc : -1;
            int ok = uk_bem_fit_second_differences(mesh, (int32_t)t, fd->quad_node + fd->quad_start[t],
                                            fd->quad_start[t + 1] - fd->quad_start[t],
                                            fd->quad_coef + 3 * (size_t)fd->quad_start[t],
                                            fd->quad_curv ? fd->quad_curv + 3 * t : NULL, &curved);
            if (fd->quad_qmap) uk_bem_q_correction_map(b, mesh, (int32_t)t, ok ? fd->quad_curv + 3 * t : NULL, fd->quad_qmap + 18 * t);
            if (fc && !fd->fits_decided) *fc = (uint8_t)(curved > 0);
            if (!fd->fits_decided) fd->fit_off[t] = !ok;
        }
    if (fd->grad_start) {
        static const double eye[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
        for (size_t j = 0; j < b->n; j++) {
            int32_t s0 = fd->grad_start[j], s1 = fd->grad_start[j + 1];
            double *cf = fd->grad_coef + 3 * (size_t)s0;
            double *sl = fd->grad_slope + 3 * j;
            sl[0] = sl[1] = sl[2] = 0.0;
            uint8_t *off = fd->fit_off + b->n_tris + j;
            int curved = 0;
            if (fd->fit_curved && fd->curved_fits >= 2) curved = fd->fits_decided ? fd->fit_curved[j] : -1;
            if ((fd->fits_decided && *off) ||
                !uk_bem_fit_gradient_dirs(mesh, b->mesh_node[j], b->normal + 3 * j, fd->grad_node + s0, s1 - s0,
                                   eye, 3, 3, 1.0, cf, &curved, 0, NULL)) {
                for (int32_t i = 0; i < 3 * (s1 - s0); i++) cf[i] = 0.0; /* keep the linear q */
                if (!fd->fits_decided) *off = 1;
                continue;
            }
            if (!fd->fits_decided) {
                *off = 0;
                if (fd->fit_curved) fd->fit_curved[j] = (uint8_t)(curved > 0);
            }
            const double *xm = b->x + 3 * j;
            for (int32_t i = s0; i < s1; i++) {
                double r0[3];
                uk_vec_sub(mesh->nodes + 3 * (size_t)fd->grad_node[i], xm, r0);
                double w = uk_vec_dot(r0, b->normal + 3 * j);
                for (int d = 0; d < 3; d++) sl[d] += cf[3 * (i - s0) + d] * w;
            }
        }
    }
    if (fd->cont_b) {
        /* contact rows: one Dirichlet copy and a Neumann copy on a face at an
         * angle (more than the corner angle) whose gradient fit exists */
        for (size_t i = 0; i < b->n_mesh_nodes; i++) {
            int32_t c0 = b->first_copy[i], ja = -1, jb = -1, nd = 0;
            fd->cont_a[i] = fd->cont_b[i] = -1;
            fd->cont_cq[i] = 0.0;
            for (int32_t j = c0; j < c0 + b->n_copies[i]; j++)
                if (b->dirichlet[j]) { nd++; if (ja < 0) ja = j; }
            if (nd != 1) continue;
            for (int32_t j = c0; j < c0 + b->n_copies[i] && jb < 0; j++) {
                if (b->dirichlet[j] || uk_vec_dot(b->normal + 3 * j, b->normal + 3 * ja) >= fd->cont_cos) continue;
                int any = 0;
                for (int32_t k = 3 * fd->grad_start[j]; k < 3 * fd->grad_start[j + 1]; k++) any |= fd->grad_coef[k] != 0.0;
                if (any) jb = j;
            }
            if (jb < 0) continue;
            fd->cont_a[i] = ja;
            fd->cont_b[i] = jb;
            fd->cont_cq[i] = uk_vec_dot(b->normal + 3 * jb, b->normal + 3 * ja) - uk_vec_dot(fd->grad_slope + 3 * jb, b->normal + 3 * ja);
        }
    }
    return UK_OK;
}

/* Unit normal of copy gc of mesh node i: the sum of its triangles' normals. */
static void copy_normal(const uk_mesh *mesh, const int32_t *adj_start, const int32_t *adj, const int32_t *grp, size_t i,
                        int gc, double nc[3])
{
    nc[0] = nc[1] = nc[2] = 0.0;
    for (int u = adj_start[i]; u < adj_start[i + 1]; u++) {
        if (grp[u] != gc) continue;
        double tn[3], A, hm;
        const int32_t *tv = mesh->tris + 3 * adj[u];
        uk_bem_tri_geometry(mesh->nodes + 3 * tv[0], mesh->nodes + 3 * tv[1], mesh->nodes + 3 * tv[2], tn, &A, &hm);
        for (int d = 0; d < 3; d++) nc[d] += tn[d];
    }
    double ln = uk_vec_norm(nc);
    for (int d = 0; d < 3; d++) nc[d] /= ln;
}

/* Two-ring stencil of copy gc of node i, appended to *list (grown as needed):
 * ring 1 = the nodes of the copy's own triangles, ring 2 = the nodes of the
 * triangles around ring-1 nodes whose normals are within the corner angle of
 * nc (and, when bc is given, on Dirichlet faces).  mark[v] == stamp marks
 * nodes already taken. */
static int gather_two_rings(const uk_mesh *mesh, const int32_t *adj_start, const int32_t *adj, const int32_t *grp, size_t i,
                            int gc, const double nc[3], double cos_thr, const uk_bc *bc, int32_t *mark, int32_t stamp,
                            int32_t **list, size_t *used, size_t *cap, int nrings, size_t *n2)
{
    size_t prev_start = *used;
    for (int pass = 0; pass < nrings; pass++) {
        size_t prev_end = *used, nsrc = pass == 0 ? 1 : prev_end - prev_start;
        for (size_t src = 0; src < nsrc; src++) {
            int32_t node = pass == 0 ? (int32_t)i : (*list)[prev_start + src];
            for (int w = adj_start[node]; w < adj_start[node + 1]; w++) {
                int32_t t = adj[w];
                if (pass == 0 && grp[w] != gc) continue;
                if (pass >= 1) {
                    double tn[3], A, hm;
                    const int32_t *tv = mesh->tris + 3 * t;
                    if (bc && (mesh->tags ? bc[mesh->tags[t]] : bc[0]) != UK_BC_DIRICHLET) continue;
                    uk_bem_tri_geometry(mesh->nodes + 3 * tv[0], mesh->nodes + 3 * tv[1], mesh->nodes + 3 * tv[2], tn, &A, &hm);
                    if (uk_vec_dot(tn, nc) < cos_thr) continue;
                }
                for (int k = 0; k < 3; k++) {
                    int32_t v = mesh->tris[3 * t + k];
                    if (mark[v] == stamp) continue;
                    mark[v] = stamp;
                    if (*used == *cap) {
                        int32_t *grown = realloc(*list, 2 * *cap * sizeof *grown);
                        UK_CHECK(grown, UK_ERR_NOMEM, "BEM nodes: out of memory");
                        *list = grown;
                        *cap *= 2;
                    }
                    (*list)[(*used)++] = v;
                }
            }
        }
        if (pass == 1 && n2) *n2 = *used - prev_start; /* nodes of the first two rings */
        if (pass >= 1) prev_start = prev_end; /* the next ring grows from this pass's nodes */
    }
    return UK_OK;
}

int uk_bem_nodes_create(const uk_mesh *mesh, const uk_bc bc[UK_TAG_COUNT],
                        const uk_bem_research *opt_in, uk_bem_nodes **out)
{
    int status = UK_OK;
    uk_bem_nodes *b = NULL;
    uk_bem_fit_data *fd = NULL;
    int32_t *adj_start = NULL, *adj = NULL, *grp = NULL;
    int *parent = NULL;
    uk_bem_research opt;
    if (opt_in) opt = *opt_in; else uk_bem_research_default(&opt);
    UK_CHECK(out != NULL, UK_ERR_INPUT, "BEM nodes: out is NULL");
    *out = NULL;
    UK_CALL(check_mesh(mesh));
    const size_t nn = mesh->n_nodes, nt = mesh->n_tris;
    const double cos_thr = cos(opt.corner_angle_deg * UK_BEM_PI / 180.0);

    UK_CHECK_GOTO((b = calloc(1, sizeof *b)) && (fd = b->fit = calloc(1, sizeof *fd)), UK_ERR_NOMEM,
                  "BEM nodes: out of memory");
    b->n_mesh_nodes = nn;
    b->n_tris = nt;
    /* node -> triangle adjacency (CSR) */
    UK_CHECK_GOTO((adj_start = calloc(nn + 1, sizeof *adj_start)) && (adj = malloc(3 * nt * sizeof *adj)),
                  UK_ERR_NOMEM, "BEM nodes: out of memory");
    for (size_t t = 0; t < 3 * nt; t++) adj_start[mesh->tris[t] + 1]++;
    for (size_t i = 0; i < nn; i++) adj_start[i + 1] += adj_start[i];
    {
        int32_t *fill = NULL;
        UK_CHECK_GOTO(fill = malloc(nn * sizeof *fill), UK_ERR_NOMEM, "BEM nodes: out of memory");
        memcpy(fill, adj_start, nn * sizeof *fill);
        for (size_t t = 0; t < nt; t++)
            for (int k = 0; k < 3; k++) adj[fill[mesh->tris[3 * t + k]]++] = (int32_t)t;
        free(fill);
    }
    for (size_t i = 0; i < nn; i++)
        UK_CHECK_GOTO(adj_start[i + 1] > adj_start[i], UK_ERR_INPUT,
                      "BEM mesh: node %zu belongs to no triangle (remove unused nodes)", i);
    /* group the triangles around each node: joined across an edge when the normals
     * differ by less than the corner angle and the condition type is the same */
    UK_CHECK_GOTO((grp = malloc(3 * nt * sizeof *grp)) && (parent = malloc(3 * nt * sizeof *parent)) &&
                  (b->first_copy = malloc(nn * sizeof(int32_t))) && (b->n_copies = malloc(nn * sizeof(int32_t))) &&
                  (b->tri_nodes = malloc(3 * nt * sizeof(int32_t))),
                  UK_ERR_NOMEM, "BEM nodes: out of memory");
    size_t nb = 0;
    for (size_t i = 0; i < nn; i++) {
        int s = adj_start[i], e = adj_start[i + 1], k = e - s;
        for (int u = 0; u < k; u++) parent[s + u] = u;
        for (int u = 0; u < k; u++) {
            int32_t tu = adj[s + u];
            double nu[3], A, hm;
            const int32_t *vu = mesh->tris + 3 * tu;
            uk_bem_tri_geometry(mesh->nodes + 3 * vu[0], mesh->nodes + 3 * vu[1], mesh->nodes + 3 * vu[2], nu, &A, &hm);
            int bcu = mesh->tags ? bc[mesh->tags[tu]] : bc[0];
            for (int w = u + 1; w < k; w++) {
                int32_t tw = adj[s + w];
                const int32_t *vw = mesh->tris + 3 * tw;
                int shared = 0;
                for (int p = 0; p < 3; p++)
                    for (int q = 0; q < 3; q++)
                        if (vu[p] == vw[q]) shared++;
                if (shared < 2) continue;
                int bcw = mesh->tags ? bc[mesh->tags[tw]] : bc[0];
                if (bcu != bcw) continue;
                double nw[3];
                uk_bem_tri_geometry(mesh->nodes + 3 * vw[0], mesh->nodes + 3 * vw[1], mesh->nodes + 3 * vw[2], nw, &A, &hm);
                if (uk_vec_dot(nu, nw) < cos_thr) continue;
                int ru = find_root(parent + s, u), rw = find_root(parent + s, w);
                if (ru != rw) parent[s + (ru > rw ? ru : rw)] = ru < rw ? ru : rw;
            }
        }
        /* number the groups in order of first appearance */
        int ng = 0;
        b->first_copy[i] = (int32_t)nb;
        for (int u = 0; u < k; u++) {
            int r = find_root(parent + s, u);
            if (r == u) grp[s + u] = ng++;
            else grp[s + u] = grp[s + r];
        }
        b->n_copies[i] = ng;
        if (ng > 1) fd->n_multiple++;
        nb += (size_t)ng;
    }
    b->n = nb;
    UK_CHECK_GOTO((b->x = malloc(3 * nb * sizeof(double))) && (b->normal = malloc(3 * nb * sizeof(double))) &&
                  (b->weight = malloc(nb * sizeof(double))) && (b->mesh_node = malloc(nb * sizeof(int32_t))) &&
                  (b->tag = malloc(nb * sizeof(int32_t))) && (b->dirichlet = malloc(nb)),
                  UK_ERR_NOMEM, "BEM nodes: out of memory");
    for (size_t i = 0; i < nn; i++) {
        int s = adj_start[i], e = adj_start[i + 1];
        for (int u = s; u < e; u++) {
            int32_t t = adj[u];
            int32_t j = b->first_copy[i] + grp[u];
            for (int k = 0; k < 3; k++)
                if (mesh->tris[3 * t + k] == (int32_t)i) b->tri_nodes[3 * t + k] = j;
        }
        for (int g = 0; g < b->n_copies[i]; g++) {
            int32_t j = b->first_copy[i] + g;
            b->mesh_node[j] = (int32_t)i;
            for (int u = s; u < e; u++)
                if (grp[u] == g) {
                    b->tag[j] = mesh->tags ? mesh->tags[adj[u]] : 0;
                    break;
                }
            b->dirichlet[j] = bc[b->tag[j]] == UK_BC_DIRICHLET;
        }
    }
    /* rows: one collocation per mesh node, one edge row per extra Dirichlet copy */
    size_t nrel = 0;
    for (size_t i = 0; i < nn; i++) {
        int nd = 0;
        for (int g = 0; g < b->n_copies[i]; g++) nd += b->dirichlet[b->first_copy[i] + g];
        if (nd > 1) nrel += (size_t)(nd - 1);
    }
    fd->n_rel = nrel;
    b->n_coll = nn + nrel;
    UK_CHECK_GOTO((fd->coll_x = malloc(3 * b->n_coll * sizeof(double))) &&
                  (fd->rel_a = malloc((nrel + 1) * sizeof(int32_t))) && (fd->rel_b = malloc((nrel + 1) * sizeof(int32_t))) &&
                  (fd->rel_cq = malloc((nrel + 1) * sizeof(double))) &&
                  (fd->rel_cqa = malloc((nrel + 1) * sizeof(double))) &&
                  (fd->rel_start = calloc(2 * nrel + 1, sizeof(int32_t))) &&
                  (!opt.edge_cubic || (fd->rel_k2 = calloc(2 * nrel + 1, sizeof(int32_t)))),
                  UK_ERR_NOMEM, "BEM nodes: out of memory");
    {
        /* stencils: mesh nodes of the copy's triangles and of the triangles around
         * those nodes that lie on the same smooth Dirichlet face (two rings) */
        size_t cap = 64, used = 0, r = 0;
        int32_t *mark = NULL;
        UK_CHECK_GOTO((fd->rel_node = malloc(cap * sizeof(int32_t))) && (mark = malloc(nn * sizeof *mark)),
                      UK_ERR_NOMEM, "BEM nodes: out of memory");
        for (size_t i = 0; i < nn; i++) mark[i] = -1;
        int stamp = 0;
        for (size_t i = 0; i < nn && status == UK_OK; i++) {
            int32_t firstd = -1;
            for (int g = 0; g < b->n_copies[i] && status == UK_OK; g++) {
                int32_t j = b->first_copy[i] + g;
                if (!b->dirichlet[j]) continue;
                if (firstd < 0) { firstd = j; continue; }
                fd->rel_a[r] = firstd;
                fd->rel_b[r] = j;
                for (int side = 0; side < 2 && status == UK_OK; side++) {
                    int32_t jc = side ? j : firstd;
                    int gc = jc - b->first_copy[i];
                    stamp++;
                    /* normal of the copy from its own triangles (update computes the final one) */
                    double nc[3];
                    copy_normal(mesh, adj_start, adj, grp, i, gc, nc);
                    size_t first = used, n2 = 0;
                    status = gather_two_rings(mesh, adj_start, adj, grp, i, gc, nc, cos_thr, bc, mark, stamp,
                                              &fd->rel_node, &used, &cap, opt.edge_cubic ? 3 : 2, &n2);
                    if (fd->rel_k2) fd->rel_k2[2 * r + side] = (int32_t)n2;
                    (void)first;
                    fd->rel_start[2 * r + side + 1] = (int32_t)used;
                }
                r++;
            }
        }
        free(mark);
        if (status != UK_OK) goto cleanup;
        UK_CHECK_GOTO(fd->rel_coef = malloc((used + 1) * sizeof(double)), UK_ERR_NOMEM, "BEM nodes: out of memory");
    }
    {
        /* quadratic-correction stencils: the nodes of the triangles around the
         * corners of t whose normals are within the corner angle of t's */
        size_t cap = 16 * nt + 16, used = 0;
        int32_t *mark = NULL;
        UK_CHECK_GOTO((fd->quad_start = malloc((nt + 1) * sizeof(int32_t))) &&
                      (fd->quad_node = malloc(cap * sizeof(int32_t))) && (fd->quad_copy = malloc(cap * sizeof(int32_t))) &&
                      (!opt.q_correction || opt.linear_flux ||
                       ((fd->quad_qmap = calloc(18 * nt + 1, sizeof(double))) && (fd->quad_q = calloc(nt + 1, 1)))) &&
                      (mark = malloc(nn * sizeof *mark)),
                      UK_ERR_NOMEM, "BEM nodes: out of memory");
        for (size_t i = 0; i < nn; i++) mark[i] = -1;
        for (size_t t = 0; t < nt && status == UK_OK; t++) {
            const int32_t *tv = mesh->tris + 3 * t;
            double nt_[3], A, hm;
            uk_bem_tri_geometry(mesh->nodes + 3 * tv[0], mesh->nodes + 3 * tv[1], mesh->nodes + 3 * tv[2], nt_, &A, &hm);
            fd->quad_start[t] = (int32_t)used;
            for (int c = 0; c < 3 && status == UK_OK; c++)
                for (int w = adj_start[tv[c]]; w < adj_start[tv[c] + 1]; w++) {
                    const int32_t *wv = mesh->tris + 3 * adj[w];
                    double nw[3];
                    uk_bem_tri_geometry(mesh->nodes + 3 * wv[0], mesh->nodes + 3 * wv[1], mesh->nodes + 3 * wv[2], nw, &A, &hm);
                    if (uk_vec_dot(nw, nt_) < cos_thr) continue;
                    for (int k = 0; k < 3; k++) {
                        if (mark[wv[k]] == (int32_t)t) continue;
                        mark[wv[k]] = (int32_t)t;
                        if (used == cap) {
                            int32_t *nr = realloc(fd->quad_node, 2 * cap * sizeof *nr);
                            if (!nr) { status = UK_ERROR(UK_ERR_NOMEM, "BEM nodes: out of memory"); break; }
                            fd->quad_node = nr;
                            nr = realloc(fd->quad_copy, 2 * cap * sizeof *nr);
                            if (!nr) { status = UK_ERROR(UK_ERR_NOMEM, "BEM nodes: out of memory"); break; }
                            fd->quad_copy = nr;
                            cap *= 2;
                        }
                        fd->quad_copy[used] = b->tri_nodes[3 * (size_t)adj[w] + k];
                        fd->quad_node[used++] = wv[k];
                    }
                }
        }
        free(mark);
        if (status != UK_OK) goto cleanup;
        fd->quad_start[nt] = (int32_t)used;
        /* where the q correction applies (docs/bem.md, "Quadratic correction of
         * q"): never on the roof (its q is the structure's velocity, whose power
         * the coupling takes with the nodal weights); at levels 1 and 2 only
         * where q is given on the whole stencil (Neumann data; level 1 also
         * drops curved faces, below), at level 3 everywhere */
        for (size_t t = 0; fd->quad_q && t < nt; t++) {
            fd->quad_q[t] = !(mesh->tags && mesh->tags[t] == UK_TAG_ROOF);
            if (opt.q_correction <= 2)
                for (int32_t s = fd->quad_start[t]; s < fd->quad_start[t + 1]; s++)
                    if (b->dirichlet[fd->quad_copy[s]]) fd->quad_q[t] = 0;
        }
        UK_CHECK_GOTO(fd->quad_coef = malloc((3 * used + 1) * sizeof(double)), UK_ERR_NOMEM, "BEM nodes: out of memory");
    }
    if (!opt.linear_flux) {
        /* per-copy surface-gradient stencils: the nodes of the copy's triangles
         * (ring 1) and of the triangles around those nodes whose normals are
         * within the corner angle of the copy's (ring 2), any condition (phi is
         * continuous across a flat junction) */
        size_t cap = 24 * nb + 16, used = 0;
        int32_t *mark = NULL;
        UK_CHECK_GOTO((fd->grad_start = malloc((nb + 1) * sizeof(int32_t))) &&
                      (fd->grad_node = malloc(cap * sizeof(int32_t))) && (mark = malloc(nn * sizeof *mark)) &&
                      (fd->quad_curv = malloc(3 * nt * sizeof(double))) &&
                      (fd->grad_slope = malloc(3 * nb * sizeof(double))),
                      UK_ERR_NOMEM, "BEM nodes: out of memory");
        for (size_t i = 0; i < nn; i++) mark[i] = -1;
        for (size_t i = 0; i < nn && status == UK_OK; i++) {
            for (int gc = 0; gc < b->n_copies[i] && status == UK_OK; gc++) {
                int32_t j = b->first_copy[i] + gc;
                double nc[3];
                copy_normal(mesh, adj_start, adj, grp, i, gc, nc);
                fd->grad_start[j] = (int32_t)used;
                status = gather_two_rings(mesh, adj_start, adj, grp, i, gc, nc, cos_thr, NULL, mark, j, &fd->grad_node,
                                          &used, &cap, 2, NULL);
            }
        }
        free(mark);
        if (status != UK_OK) goto cleanup;
        fd->grad_start[nb] = (int32_t)used;
        UK_CHECK_GOTO(fd->grad_coef = malloc((3 * used + 1) * sizeof(double)), UK_ERR_NOMEM, "BEM nodes: out of memory");
        if (opt.contact_rows) {
            UK_CHECK_GOTO((fd->cont_a = malloc(nn * sizeof(int32_t))) && (fd->cont_b = malloc(nn * sizeof(int32_t))) &&
                          (fd->cont_cq = malloc(nn * sizeof(double))),
                          UK_ERR_NOMEM, "BEM nodes: out of memory");
            fd->cont_cos = cos_thr;
        }
    }
    UK_CHECK_GOTO(fd->fit_off = calloc(nt + nb + 1, 1), UK_ERR_NOMEM, "BEM nodes: out of memory");
    fd->curved_fits = opt.curved_fits;
    fd->curv_facet = opt.curv_facet;
    fd->edge_cubic = opt.edge_cubic;
    if (opt.curved_fits > 0)
        UK_CHECK_GOTO(fd->fit_curved = calloc(nb + 2 * fd->n_rel + nt + 1, 1), UK_ERR_NOMEM, "BEM nodes: out of memory");
    UK_CALL_GOTO(uk_bem_nodes_update(b, mesh));
    for (size_t t = 0; opt.q_correction == 1 && fd->quad_q && t < nt; t++) {
        /* level 1: flat faces only (the curved-face terms of the creation mesh are zero) */
        int curved = 0;
        for (int k = 0; k < 18; k++) curved |= fd->quad_qmap[18 * t + k] != 0.0;
        if (curved) fd->quad_q[t] = 0;
    }
    fd->fits_decided = 1;
    *out = b;
    b = NULL;
cleanup:
    free(adj_start); free(adj); free(grp); free(parent);
    uk_bem_nodes_destroy(&b);
    return status;
}


int uk_bem_nodes_same_layout(const uk_bem_nodes *a, const uk_bem_nodes *b)
{
    if (!a || !b || a->n != b->n || a->n_mesh_nodes != b->n_mesh_nodes || a->n_tris != b->n_tris) return 0;
    const uk_bem_fit_data *fa = a->fit, *fb = b->fit;
    if (!fa->quad_q != !fb->quad_q || (fa->quad_q && memcmp(fa->quad_q, fb->quad_q, a->n_tris))) return 0;
    return !memcmp(a->tri_nodes, b->tri_nodes, 3 * a->n_tris * sizeof(int32_t)) &&
           !memcmp(a->first_copy, b->first_copy, a->n_mesh_nodes * sizeof(int32_t));
}

void uk_bem_nodes_diagnose(const uk_bem_nodes *nodes, uk_bem_nodes_diag *d)
{
    const uk_bem_fit_data *fd = nodes->fit;
    d->n_multiple = fd->n_multiple;
    d->n_rel = fd->n_rel;
    d->n_quad_coef = 3 * (size_t)fd->quad_start[nodes->n_tris];
    d->quad_coef = fd->quad_coef;
}
