/* BEM verification on exact harmonic solutions; procedural test meshes. */
#include "uk_verify.h"

#include <math.h>
#include <omp.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "uk_bem_research.h"
#include "uk_error.h"
#include "uk_scene.h"

#define VER_PI 3.14159265358979323846

const char *uk_verify_case_name(uk_verify_case c)
{
    switch (c) {
    case UK_VERIFY_X: return "x";
    case UK_VERIFY_Z: return "z";
    case UK_VERIFY_X2_Z2: return "x2-z2";
    case UK_VERIFY_XY: return "xy";
    case UK_VERIFY_SOURCE: return "source";
    default: return "?";
    }
}

const char *uk_verify_condition_name(uk_verify_condition c)
{
    switch (c) {
    case UK_VERIFY_DIRICHLET: return "dirichlet";
    case UK_VERIFY_NEUMANN: return "neumann";
    case UK_VERIFY_MIXED: return "mixed";
    default: return "?";
    }
}

void uk_verify_exact(uk_verify_case c, const double x0[3], const double x[3], double *phi,
                     double grad[3])
{
    grad[0] = grad[1] = grad[2] = 0.0;
    switch (c) {
    case UK_VERIFY_X: *phi = x[0]; grad[0] = 1.0; break;
    case UK_VERIFY_Z: *phi = x[2]; grad[2] = 1.0; break;
    case UK_VERIFY_X2_Z2:
        *phi = x[0] * x[0] - x[2] * x[2];
        grad[0] = 2.0 * x[0];
        grad[2] = -2.0 * x[2];
        break;
    case UK_VERIFY_XY:
        *phi = x[0] * x[1];
        grad[0] = x[1];
        grad[1] = x[0];
        break;
    default: {
        double d[3] = {x[0] - x0[0], x[1] - x0[1], x[2] - x0[2]};
        double r = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
        *phi = 1.0 / r;
        for (int k = 0; k < 3; k++) grad[k] = -d[k] / (r * r * r);
    }
    }
}

/* The source point used for a mesh: outside its bounding box. */
static void source_point(const uk_mesh *mesh, double x0[3])
{
    double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
    for (size_t i = 0; i < mesh->n_nodes; i++)
        for (int k = 0; k < 3; k++) {
            lo[k] = fmin(lo[k], mesh->nodes[3 * i + k]);
            hi[k] = fmax(hi[k], mesh->nodes[3 * i + k]);
        }
    double ext = fmax(hi[0] - lo[0], fmax(hi[1] - lo[1], hi[2] - lo[2]));
    /* beside the +x side, above the top, off the y centre: outside the bounding box */
    x0[0] = hi[0] + 0.25 * ext;
    x0[1] = 0.5 * (lo[1] + hi[1]) + 0.1 * ext;
    x0[2] = hi[2] + 0.25 * ext;
}

/* Solve the cases for one condition; with shared influence matrices (M on
 * the nodes Mnodes) when the condition splits the nodes the same way, or
 * (direct) without a stored B and with the mixed-precision LU. */
static int solve_cases(const uk_mesh *mesh, uk_verify_condition cond, const uk_bem_research *opt,
                       const uk_bem_nodes *Mnodes, const uk_bem_matrices *M, double M_seconds, int direct,
                       uk_verify_result *res /* [NCASES] */)
{
    enum { NC = UK_VERIFY_NCASES };
    int status = UK_OK;
    uk_bem_plan *plan = NULL;
    double *phi = NULL, *q = NULL, *ephi = NULL, *eq = NULL;
    uint8_t *phi_unknown = NULL;
    FILE *dump = NULL;
    uk_bc bc[UK_TAG_COUNT];
    for (int t = 0; t < UK_TAG_COUNT; t++) {
        bc[t] = cond == UK_VERIFY_DIRICHLET ? UK_BC_DIRICHLET : UK_BC_NEUMANN;
        if (cond == UK_VERIFY_MIXED && t == UK_TAG_SURFACE) bc[t] = UK_BC_DIRICHLET;
    }
    for (int c = 0; c < NC; c++) {
        memset(&res[c], 0, sizeof res[c]);
        res[c].fcase = (uk_verify_case)c;
        res[c].cond = cond;
    }
    if (cond == UK_VERIFY_MIXED) {
        int any = 0;
        for (size_t t = 0; t < mesh->n_tris; t++) any |= mesh->tags[t] == UK_TAG_SURFACE;
        if (!any) return UK_OK;
    }
    int shared = 0;
    if (M && !direct) {
        uk_bem_nodes *nc = NULL;
        UK_CALL_GOTO(uk_bem_nodes_create(mesh, bc, opt, &nc));
        shared = uk_bem_nodes_same_layout(nc, Mnodes);
        uk_bem_nodes_destroy(&nc);
    }
    if (direct) UK_CALL_GOTO(uk_bem_plan_create_deferred(mesh, bc, opt, &plan));
    else if (shared) UK_CALL_GOTO(uk_bem_plan_create_from_matrices(mesh, bc, opt, Mnodes, M, &plan));
    else UK_CALL_GOTO(uk_bem_plan_create(mesh, bc, opt, &plan));
    const uk_bem_nodes *nb = uk_bem_plan_nodes(plan);
    const size_t n = nb->n;
    UK_CHECK_GOTO((phi = malloc(NC * n * sizeof *phi)) && (q = malloc(NC * n * sizeof *q)) &&
                  (ephi = malloc(NC * n * sizeof *ephi)) && (eq = malloc(NC * n * sizeof *eq)) &&
                  (phi_unknown = calloc(n, 1)),
                  UK_ERR_NOMEM, "verify: out of memory");
    /* phi is an unknown once per position without a Dirichlet copy (first copy counts) */
    const int pn = uk_bem_plan_pure_neumann(plan);
    const long fixed = uk_bem_plan_fixed_node(plan);
    for (size_t m = 0; m < nb->n_mesh_nodes; m++) {
        int32_t c0 = nb->first_copy[m];
        int anyd = 0;
        for (int32_t j = c0; j < c0 + nb->n_copies[m]; j++) anyd |= nb->dirichlet[j];
        if (!anyd && !(pn && nb->mesh_node[fixed] == (int32_t)m)) phi_unknown[c0] = 1;
    }
    double x0[3];
    source_point(mesh, x0);
    const uk_bem_stats *st = uk_bem_plan_stats(plan);
    double prange[NC], qrange[NC];
    for (int c = 0; c < NC; c++) {
        double plo = INFINITY, phi_hi = -INFINITY, qlo = INFINITY, qhi = -INFINITY;
        double *ep = ephi + c * n, *e_q = eq + c * n, *ph = phi + c * n, *qq = q + c * n;
        for (size_t j = 0; j < n; j++) {
            double g[3];
            uk_verify_exact((uk_verify_case)c, x0, nb->x + 3 * j, &ep[j], g);
            e_q[j] = g[0] * nb->normal[3 * j] + g[1] * nb->normal[3 * j + 1] + g[2] * nb->normal[3 * j + 2];
            plo = fmin(plo, ep[j]); phi_hi = fmax(phi_hi, ep[j]);
            qlo = fmin(qlo, e_q[j]); qhi = fmax(qhi, e_q[j]);
            ph[j] = nb->dirichlet[j] ? ep[j] : NAN;
            qq[j] = nb->dirichlet[j] ? NAN : e_q[j];
        }
        if (pn) ph[fixed] = ep[fixed];
        prange[c] = phi_hi - plo;
        qrange[c] = qhi - qlo;
        if (!(prange[c] > 0)) prange[c] = 1.0;
        if (!(qrange[c] > 0)) qrange[c] = 1.0;
    }
    double flux_rel[NC];
    if (direct) {
        UK_CALL_GOTO(uk_bem_plan_solve_direct(plan, mesh, NC, phi, q));
        for (int c = 0; c < NC; c++) flux_rel[c] = 0.0;
    } else {
        for (int c = 0; c < NC; c++) {
            UK_CALL_GOTO(uk_bem_plan_solve(plan, phi + c * n, q + c * n));
            flux_rel[c] = pn && st->flux_scale > 0 ? fabs(st->flux) / st->flux_scale : 0.0;
        }
    }
    const char *dump_path = getenv("UK_VERIFY_DUMP");
    if (dump_path && dump_path[0]) {
        dump = fopen(dump_path, "a");
        UK_CHECK_GOTO(dump != NULL, UK_ERR_IO, "verify: UK_VERIFY_DUMP: cannot open '%s' for appending", dump_path);
    }
    for (int c = 0; c < NC; c++) {
        const double *ep = ephi + c * n, *e_q = eq + c * n, *ph = phi + c * n, *qq = q + c * n;
        double emax = 0.0, esum = 0.0;
        size_t cnt = 0, jmax = 0;
        for (size_t j = 0; j < n; j++) {
            double e = -1.0;
            if (phi_unknown[j]) e = fabs(ph[j] - ep[j]) / prange[c];
            if (e >= 0) {
                if (e > emax) { emax = e; jmax = j; }
                esum += e * e; cnt++;
            }
            if (nb->dirichlet[j]) {
                e = fabs(qq[j] - e_q[j]) / qrange[c];
                if (e > emax) { emax = e; jmax = j; }
                esum += e * e; cnt++;
            }
        }
        if (dump) {
            /* UK_VERIFY_DUMP=file (diagnosis): one line per unknown, appended: condition,
             * case, BEM nodes, node, position, normal, copies, Dirichlet, relative error */
            for (size_t j = 0; j < n; j++) {
                double e = -1.0;
                if (phi_unknown[j]) e = fabs(ph[j] - ep[j]) / prange[c];
                else if (nb->dirichlet[j]) e = fabs(qq[j] - e_q[j]) / qrange[c];
                if (e < 0) continue;
                const double *xj = nb->x + 3 * j, *nj = nb->normal + 3 * j;
                fprintf(dump, "%s %s %zu %zu %.6f %.6f %.6f %.4f %.4f %.4f %d %d %.4e\n",
                        uk_verify_condition_name(cond), uk_verify_case_name((uk_verify_case)c), n, j, xj[0], xj[1],
                        xj[2], nj[0], nj[1], nj[2], (int)nb->n_copies[nb->mesh_node[j]], (int)nb->dirichlet[j], e);
            }
        }
        res[c].max_rel = emax;
        res[c].rms_rel = cnt ? sqrt(esum / cnt) : 0.0;
        res[c].nodes = n;
        for (int k = 0; k < 3; k++) res[c].worst_x[k] = nb->x[3 * jmax + k];
        res[c].worst_dirichlet = nb->dirichlet[jmax];
        res[c].worst_copies = nb->n_copies[nb->mesh_node[jmax]];
        res[c].assembly_s = shared ? M_seconds : st->assembly_s;
        res[c].shared_assembly = shared;
        res[c].direct = direct;
        res[c].mixed_iter = direct ? st->mixed_iter : 0;
        res[c].factor_s = st->factor_s;
        res[c].flux_rel = flux_rel[c];
    }
cleanup:
    if (dump) fclose(dump);
    uk_bem_plan_destroy(&plan);
    free(phi); free(q); free(ephi); free(eq); free(phi_unknown);
    return status;
}

/* Bytes of memory available for new allocations (MemAvailable), else the
 * physical memory; 0 if unknown. */
static double avail_bytes(void)
{
    FILE *f = fopen("/proc/meminfo", "r");
    if (f) {
        char line[256];
        double kb = 0.0;
        while (fgets(line, sizeof line, f))
            if (sscanf(line, "MemAvailable: %lf kB", &kb) == 1) break;
        fclose(f);
        if (kb > 0) return kb * 1024.0;
    }
#if defined(_SC_PHYS_PAGES) && defined(_SC_PAGESIZE)
    long pages = sysconf(_SC_PHYS_PAGES), size = sysconf(_SC_PAGESIZE);
    if (pages > 0 && size > 0) return (double)pages * (double)size;
#endif
    return 0.0;
}

/* Memory plan of uk_verify_mesh, bytes. */
typedef struct {
    double shared;      /* G and H once plus one plan at a time */
    double direct;      /* per condition, B not stored, mixed-precision LU */
    double needed;      /* of the mode that will run */
    double available;   /* MemAvailable (0 if unknown) */
    int direct_mode;    /* 1 when shared exceeds half the available memory */
} verify_memplan;

static int verify_memory(const uk_mesh *mesh, const uk_bem_research *opt, verify_memplan *mp)
{
    uk_bem_nodes *nodes = NULL;
    uk_bc bc[UK_TAG_COUNT];
    for (int t = 0; t < UK_TAG_COUNT; t++) bc[t] = UK_BC_DIRICHLET;
    UK_CALL(uk_bem_nodes_create(mesh, bc, opt, &nodes));
    const double n = (double)nodes->n, nc = (double)nodes->n_coll;
    const double nthreads = omp_get_max_threads();
    const double bufs = 8.0 * nthreads * 32.0 * (4.0 * n + 6.0 * (double)nodes->n_tris);
    uk_bem_nodes_destroy(&nodes);
    mp->available = avail_bytes();
    /* shared: G and H once, and one plan (A and B) at a time */
    mp->shared = 8.0 * (2.0 * n * nc + 2.0 * nc * nc) + bufs;
    /* direct: A, its single-precision copy for dsgesv, the data columns */
    mp->direct = 8.0 * nc * nc + 4.0 * nc * (nc + 6.0) + 8.0 * 6.0 * 4.0 * nc + bufs;
    mp->direct_mode = !(mp->available > 0 && mp->shared < 0.5 * mp->available);
    const char *force = getenv("UK_VERIFY_DIRECT"); /* 1: direct mode at any size (for checks) */
    if (force && force[0] == '1') mp->direct_mode = 1;
    mp->needed = mp->direct_mode ? mp->direct : mp->shared;
    return UK_OK;
}

int uk_verify_mesh(const uk_mesh *mesh, const uk_bem_research *opt,
                   uk_verify_result results[UK_VERIFY_NCONDS * UK_VERIFY_NCASES])
{
    int status = UK_OK;
    uk_bem_nodes *nodes = NULL;
    uk_bem_matrices *M = NULL;
    double M_seconds = 0.0;
    uk_bc bc[UK_TAG_COUNT];
    for (int t = 0; t < UK_TAG_COUNT; t++) bc[t] = UK_BC_DIRICHLET;
    /* One assembly of G and H for all conditions (the copies are usually the same:
     * faces of different conditions meet at corners).  It needs the matrices and a
     * plan at once, 4 N^2 doubles: when that exceeds half the available memory,
     * each condition is assembled and solved directly instead (uk_bem_plan_solve_direct:
     * about 12 N^2 bytes). */
    verify_memplan mp;
    UK_CALL(verify_memory(mesh, opt, &mp));
    UK_CHECK(!(mp.available > 0 && mp.needed > mp.available), UK_ERR_NOMEM,
             "verify: this mesh needs %.1f GB of memory, %.1f GB are available", mp.needed * 1e-9,
             mp.available * 1e-9);
    if (!mp.direct_mode) {
        UK_CALL(uk_bem_nodes_create(mesh, bc, opt, &nodes));
        double t0 = omp_get_wtime();
        UK_CALL_GOTO(uk_bem_matrices_create(mesh, nodes, opt, &M));
        M_seconds = omp_get_wtime() - t0;
    }
    for (int cond = 0; cond < UK_VERIFY_NCONDS; cond++) {
        int st = solve_cases(mesh, (uk_verify_condition)cond, opt, nodes, M, M_seconds, mp.direct_mode,
                             results + cond * UK_VERIFY_NCASES);
        if (st != UK_OK) {
            status = uk_error_prefix("verify (%s)", uk_verify_condition_name((uk_verify_condition)cond));
            goto cleanup;
        }
    }
cleanup:
    uk_bem_matrices_destroy(&M);
    uk_bem_nodes_destroy(&nodes);
    return status;
}

/* ------------------------------------------------------- procedural meshes */

typedef struct {
    double *x;
    size_t nn, cap_n;
    int32_t *t, *tag;
    size_t nt, cap_t;
} builder;

static int b_node(builder *b, double x, double y, double z)
{
    if (b->nn == b->cap_n) {
        size_t cap = b->cap_n ? 2 * b->cap_n : 256;
        double *nx = realloc(b->x, 3 * cap * sizeof *nx);
        if (!nx) return -1;
        b->x = nx;
        b->cap_n = cap;
    }
    b->x[3 * b->nn] = x; b->x[3 * b->nn + 1] = y; b->x[3 * b->nn + 2] = z;
    return (int)b->nn++;
}

static int b_tri(builder *b, int i, int j, int k, int tag)
{
    if (b->nt == b->cap_t) {
        size_t cap = b->cap_t ? 2 * b->cap_t : 256;
        int32_t *nt = realloc(b->t, 3 * cap * sizeof *nt), *ng;
        if (!nt) return -1;
        b->t = nt;
        ng = realloc(b->tag, cap * sizeof *ng);
        if (!ng) return -1;
        b->tag = ng;
        b->cap_t = cap;
    }
    b->t[3 * b->nt] = i; b->t[3 * b->nt + 1] = j; b->t[3 * b->nt + 2] = k;
    b->tag[b->nt] = tag;
    b->nt++;
    return 0;
}

/* Add triangle (i, j, k), flipped if its normal points against `out`. */
static int b_tri_oriented(builder *b, int i, int j, int k, int tag, const double out[3])
{
    const double *a = b->x + 3 * i, *p = b->x + 3 * j, *c = b->x + 3 * k;
    double e1[3] = {p[0] - a[0], p[1] - a[1], p[2] - a[2]}, e2[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
    double n[3] = {e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2], e1[0] * e2[1] - e1[1] * e2[0]};
    if (n[0] * out[0] + n[1] * out[1] + n[2] * out[2] < 0) return b_tri(b, i, k, j, tag);
    return b_tri(b, i, j, k, tag);
}

static int b_finish(builder *b, uk_mesh **out)
{
    int status = UK_OK;
    uk_mesh *m = NULL;
    UK_CHECK_GOTO(b->x && b->t, UK_ERR_NOMEM, "procedural mesh: out of memory");
    UK_CALL_GOTO(uk_mesh_create(b->nn, b->nt, &m));
    memcpy(m->nodes, b->x, 3 * b->nn * sizeof(double));
    memcpy(m->tris, b->t, 3 * b->nt * sizeof(int32_t));
    memcpy(m->tags, b->tag, b->nt * sizeof(int32_t));
    *out = m;
cleanup:
    free(b->x); free(b->t); free(b->tag);
    return status;
}

int uk_verify_box_mesh(double lx, double ly, double depth, double h, uk_mesh **out)
{
    int status = UK_OK;
    builder b = {0};
    int *idx = NULL;
    UK_CHECK(out && lx > 0 && ly > 0 && depth > 0 && h > 0, UK_ERR_INPUT,
             "box mesh: sizes must be > 0 (lx %g, ly %g, depth %g, h %g m)", lx, ly, depth, h);
    *out = NULL;
    int n[3] = {(int)fmax(1, round(lx / h)), (int)fmax(1, round(ly / h)), (int)fmax(1, round(depth / h))};
    double lo[3] = {-0.5 * lx, -0.5 * ly, -depth}, len[3] = {lx, ly, depth};
    size_t tot = (size_t)(n[0] + 1) * (n[1] + 1) * (n[2] + 1);
    UK_CHECK_GOTO(idx = malloc(tot * sizeof *idx), UK_ERR_NOMEM, "box mesh: out of memory");
    for (int k = 0; k <= n[2]; k++)
        for (int j = 0; j <= n[1]; j++)
            for (int i = 0; i <= n[0]; i++) {
                size_t id = ((size_t)k * (n[1] + 1) + j) * (n[0] + 1) + i;
                int on = i == 0 || i == n[0] || j == 0 || j == n[1] || k == 0 || k == n[2];
                idx[id] = on ? b_node(&b, lo[0] + len[0] * i / n[0], lo[1] + len[1] * j / n[1],
                                      lo[2] + len[2] * k / n[2]) : -1;
            }
#define IDX(i, j, k) idx[((size_t)(k) * (n[1] + 1) + (j)) * (n[0] + 1) + (i)]
    for (int axis = 0; axis < 3; axis++) {
        int u = (axis + 1) % 3, v = (axis + 2) % 3;
        for (int side = 0; side < 2; side++) {
            double outn[3] = {0, 0, 0};
            outn[axis] = side ? 1.0 : -1.0;
            int tag = axis == 2 ? (side ? UK_TAG_SURFACE : UK_TAG_BOTTOM) : UK_TAG_WALL;
            for (int a = 0; a < n[u]; a++)
                for (int c = 0; c < n[v]; c++) {
                    int ijk[4][3];
                    for (int s = 0; s < 4; s++) {
                        ijk[s][axis] = side ? n[axis] : 0;
                        ijk[s][u] = a + (s == 1 || s == 2);
                        ijk[s][v] = c + (s >= 2);
                    }
                    int p[4];
                    for (int s = 0; s < 4; s++) p[s] = IDX(ijk[s][0], ijk[s][1], ijk[s][2]);
                    /* alternate the diagonal so that the grid has no preferred direction */
                    if ((a + c) % 2 == 0) {
                        if (b_tri_oriented(&b, p[0], p[1], p[2], tag, outn) || b_tri_oriented(&b, p[0], p[2], p[3], tag, outn))
                            UK_CHECK_GOTO(0, UK_ERR_NOMEM, "box mesh: out of memory");
                    } else {
                        if (b_tri_oriented(&b, p[0], p[1], p[3], tag, outn) || b_tri_oriented(&b, p[1], p[2], p[3], tag, outn))
                            UK_CHECK_GOTO(0, UK_ERR_NOMEM, "box mesh: out of memory");
                    }
                }
        }
    }
#undef IDX
    free(idx);
    idx = NULL;
    return b_finish(&b, out);
cleanup:
    free(idx);
    free(b.x); free(b.t); free(b.tag);
    return status;
}

/* Triangles between ring A (na nodes from ia, angles 2 pi i/na + oa) and ring B. */
static int zip_rings(builder *b, int ia, int na, double oa, int ib, int nb, double ob, int tag,
                     double zdir, int wall)
{
    int i = 0, j = 0;
    while (i < na || j < nb) {
        double ta = 2.0 * VER_PI * (i + 1) / na + oa, tb = 2.0 * VER_PI * (j + 1) / nb + ob;
        int a0 = ia + i % na, a1 = ia + (i + 1) % na, b0 = ib + j % nb, b1 = ib + (j + 1) % nb;
        int tri[3];
        if (j >= nb || (i < na && ta <= tb)) {
            tri[0] = a0; tri[1] = a1; tri[2] = b0;
            i++;
        } else {
            tri[0] = a0; tri[1] = b1; tri[2] = b0;
            j++;
        }
        double outn[3] = {0, 0, zdir};
        if (wall) {
            const double *p = b->x + 3 * tri[0], *q = b->x + 3 * tri[1], *r = b->x + 3 * tri[2];
            outn[0] = p[0] + q[0] + r[0];
            outn[1] = p[1] + q[1] + r[1];
            outn[2] = 0.0;
        }
        if (b_tri_oriented(b, tri[0], tri[1], tri[2], tag, outn)) return -1;
    }
    return 0;
}

int uk_verify_cylinder_mesh(double radius, double depth, double h, uk_mesh **out)
{
    builder b = {0};
    UK_CHECK(out && radius > 0 && depth > 0 && h > 0, UK_ERR_INPUT,
             "cylinder mesh: sizes must be > 0 (radius %g, depth %g, h %g m)", radius, depth, h);
    *out = NULL;
    int nth = (int)fmax(8, round(2.0 * VER_PI * radius / h));
    int nz = (int)fmax(1, round(depth / h));
    int nr = (int)fmax(1, round(radius / h));
    /* wall rings, staggered by half a step every other ring */
    int *ring = malloc((size_t)(nz + 1) * sizeof *ring);
    int *disc[2] = {malloc((size_t)(nr + 1) * sizeof(int)), malloc((size_t)(nr + 1) * sizeof(int))};
    int *dcount[2] = {malloc((size_t)(nr + 1) * sizeof(int)), malloc((size_t)(nr + 1) * sizeof(int))};
    double *doff[2] = {malloc((size_t)(nr + 1) * sizeof(double)), malloc((size_t)(nr + 1) * sizeof(double))};
    int fail = !ring || !disc[0] || !disc[1] || !dcount[0] || !dcount[1] || !doff[0] || !doff[1];
    for (int k = 0; k <= nz && !fail; k++) {
        double off = (k % 2) * VER_PI / nth, z = -depth + depth * k / nz;
        ring[k] = (int)b.nn;
        for (int i = 0; i < nth; i++) {
            double t = 2.0 * VER_PI * i / nth + off;
            if (b_node(&b, radius * cos(t), radius * sin(t), z) < 0) fail = 1;
        }
    }
    for (int k = 0; k < nz && !fail; k++)
        if (zip_rings(&b, ring[k], nth, (k % 2) * VER_PI / nth, ring[k + 1], nth,
                      ((k + 1) % 2) * VER_PI / nth, UK_TAG_WALL, 0.0, 1)) fail = 1;
    for (int s = 0; s < 2 && !fail; s++) { /* s = 0 bottom, 1 top */
        int k = s ? nz : 0;
        double z = s ? 0.0 : -depth;
        disc[s][nr] = ring[k];
        dcount[s][nr] = nth;
        doff[s][nr] = (k % 2) * VER_PI / nth;
        for (int l = nr - 1; l >= 1 && !fail; l--) {
            int m = (int)fmax(6, round(nth * (double)l / nr));
            double off = (l % 2) * VER_PI / m;
            disc[s][l] = (int)b.nn;
            dcount[s][l] = m;
            doff[s][l] = off;
            for (int i = 0; i < m; i++) {
                double t = 2.0 * VER_PI * i / m + off, r = radius * l / nr;
                if (b_node(&b, r * cos(t), r * sin(t), z) < 0) fail = 1;
            }
        }
        int centre = b_node(&b, 0.0, 0.0, z);
        if (centre < 0) fail = 1;
        int tag = s ? UK_TAG_SURFACE : UK_TAG_BOTTOM;
        double zdir = s ? 1.0 : -1.0;
        for (int l = nr; l >= 2 && !fail; l--)
            if (zip_rings(&b, disc[s][l], dcount[s][l], doff[s][l], disc[s][l - 1], dcount[s][l - 1],
                          doff[s][l - 1], tag, zdir, 0)) fail = 1;
        for (int i = 0; i < dcount[s][1] && !fail; i++) {
            double outn[3] = {0, 0, zdir};
            int a0 = disc[s][1] + i, a1 = disc[s][1] + (i + 1) % dcount[s][1];
            if (b_tri_oriented(&b, centre, a0, a1, tag, outn)) fail = 1;
        }
    }
    free(ring);
    for (int s = 0; s < 2; s++) { free(disc[s]); free(dcount[s]); free(doff[s]); }
    if (fail) {
        free(b.x); free(b.t); free(b.tag);
        return UK_ERROR(UK_ERR_NOMEM, "cylinder mesh: out of memory");
    }
    return b_finish(&b, out);
}

/* ------------------------------------------------------------ scene verify */

static double mesh_size(const uk_mesh *m)
{
    double s = 0.0;
    for (size_t t = 0; t < m->n_tris; t++) {
        const double *a = m->nodes + 3 * m->tris[3 * t], *b = m->nodes + 3 * m->tris[3 * t + 1];
        double d[3] = {a[0] - b[0], a[1] - b[1], a[2] - b[2]};
        s += sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    }
    return m->n_tris ? s / m->n_tris : 0.0;
}

/* An integer setting from the environment variable name, if set: lo..hi. */
static int env_option(const char *name, int lo, int hi, int *value)
{
    const char *text = getenv(name);
    if (!text || !text[0]) return UK_OK;
    char *end = NULL;
    long v = strtol(text, &end, 10);
    UK_CHECK(*end == '\0' && v >= lo && v <= hi, UK_ERR_INPUT,
             "environment variable %s: expected a whole number %d..%d, got \"%s\"", name, lo, hi, text);
    *value = (int)v;
    return UK_OK;
}

int uk_verify_research_env(uk_bem_research *opt)
{
    UK_CALL(env_option("UK_VERIFY_CURVED_FITS", 0, 1000, &opt->curved_fits));
    UK_CALL(env_option("UK_VERIFY_CURV_FACET", 0, 1000, &opt->curv_facet));
    UK_CALL(env_option("UK_VERIFY_EDGE_CUBIC", 0, 1000, &opt->edge_cubic));
    return env_option("UK_BEM_Q_CORRECTION", 0, 3, &opt->q_correction);
}

int uk_verify_scene(const char *scene_path, int refine, int csv, uk_verify_mesher mesher,
                    FILE *out)
{
    int status = UK_OK;
    uk_scene *scene = NULL;
    uk_mesh *mesh = NULL;
    enum { NR = UK_VERIFY_NCONDS * UK_VERIFY_NCASES };
    uk_verify_result *res = NULL;
    size_t *nnodes = NULL;
    UK_CHECK(refine >= 1 && refine <= 6, UK_ERR_INPUT,
             "verify: --refine must be 1..6 meshes, got %d", refine);
    UK_CHECK(mesher != NULL, UK_ERR_INPUT, "verify: no mesher given");
    UK_CALL_GOTO(uk_scene_load(scene_path, &scene));
    UK_CHECK_GOTO((res = calloc((size_t)refine * NR, sizeof *res)) && (nnodes = calloc((size_t)refine, sizeof *nnodes)),
                  UK_ERR_NOMEM, "verify: out of memory");
    if (csv) fprintf(out, "case,condition,max_rel_error,rms_rel_error,nodes\n");
    for (int r = 0; r < refine; r++) {
        double scale = ldexp(1.0, -r);
        double mesh_s = 0.0;
        UK_CALL_GOTO(mesher(scene, scale, &mesh, &mesh_s));
        nnodes[r] = mesh->n_nodes;
        verify_memplan mp;
        UK_CALL_GOTO(verify_memory(mesh, NULL, &mp));
        if (!csv) {
            fprintf(out, "mesh %d: size scale %g, %zu mesh nodes, %zu triangles, mean edge %.4f m, meshed in %.2f s\n",
                    r + 1, scale, mesh->n_nodes, mesh->n_tris, mesh_size(mesh), mesh_s);
            fprintf(out, "  memory: %.2f GB needed (%s), %.1f GB available\n", mp.needed * 1e-9,
                    mp.direct_mode ? "one condition at a time, B not stored, mixed-precision LU"
                                   : "G and H once, one plan at a time",
                    mp.available * 1e-9);
            fflush(out);
        }
        UK_CHECK_GOTO(!(mp.available > 0 && mp.needed > mp.available), UK_ERR_NOMEM,
                      "verify: mesh %d (%zu mesh nodes) needs %.1f GB of memory, %.1f GB are available", r + 1,
                      mesh->n_nodes, mp.needed * 1e-9, mp.available * 1e-9);
        uk_bem_research vopt;
        uk_bem_research_default(&vopt);
        UK_CALL_GOTO(uk_verify_research_env(&vopt));
        UK_CALL_GOTO(uk_verify_mesh(mesh, &vopt, res + (size_t)r * NR));
        const uk_verify_result *rr = res + (size_t)r * NR;
        if (csv) {
            for (int k = 0; k < NR; k++) {
                if (!rr[k].nodes) continue;
                fprintf(out, "%s,%s,%.6e,%.6e,%zu\n", uk_verify_case_name(rr[k].fcase),
                        uk_verify_condition_name(rr[k].cond), rr[k].max_rel, rr[k].rms_rel, rr[k].nodes);
            }
        } else {
            if (rr[0].shared_assembly) {
                /* conditions whose nodes differ (the q correction of Neumann data)
                 * assemble their own */
                fprintf(out, "  G and H assembled once in %.2f s, shared by", rr[0].assembly_s);
                for (int c = 0; c < UK_VERIFY_NCONDS; c++)
                    if (rr[c * UK_VERIFY_NCASES].shared_assembly)
                        fprintf(out, " %s", uk_verify_condition_name((uk_verify_condition)c));
                fprintf(out, "\n");
            }
            if (rr[0].direct)
                fprintf(out, "  assembled per condition; factor_s = single-precision LU and refinement (dsgesv)\n");
            fprintf(out, "  %-10s %-7s %8s %12s %12s %10s %9s  %s\n", "condition", "case", "nodes", "max_rel",
                    "rms_rel", "assembly_s", "factor_s", "worst node (x, y, z) m: unknown, copies");
            for (int k = 0; k < NR; k++) {
                if (!rr[k].nodes) continue;
                fprintf(out, "  %-10s %-7s %8zu %12.3e %12.3e %10.2f %9.2f  (%.3f, %.3f, %.3f): %s, %d\n",
                        uk_verify_condition_name(rr[k].cond), uk_verify_case_name(rr[k].fcase), rr[k].nodes,
                        rr[k].max_rel, rr[k].rms_rel, rr[k].assembly_s, rr[k].factor_s, rr[k].worst_x[0],
                        rr[k].worst_x[1], rr[k].worst_x[2], rr[k].worst_dirichlet ? "q" : "phi", rr[k].worst_copies);
            }
            for (int k = 0; k < NR; k += UK_VERIFY_NCASES)
                if (rr[k].direct && rr[k].nodes)
                    fprintf(out, "  %s: %s\n", uk_verify_condition_name(rr[k].cond),
                            rr[k].mixed_iter >= 0 ? "mixed-precision refinement converged"
                                                  : "refinement did not converge: double LU used");
        }
        fflush(out);
        uk_mesh_destroy(&mesh);
    }
    if (refine > 1 && !csv) {
        fprintf(out, "observed order (h ~ N^-1/2; from max and RMS errors):\n");
        fprintf(out, "  %-10s %-7s", "condition", "case");
        for (int r = 1; r < refine; r++) fprintf(out, "   max %d->%d  rms %d->%d", r, r + 1, r, r + 1);
        /* over all the halvings: the target of the first against the last mesh */
        if (refine > 2) fprintf(out, "   max 1->%d (BEM nodes)", refine);
        fprintf(out, "\n");
        for (int k = 0; k < NR; k++) {
            if (!res[k].nodes) continue;
            fprintf(out, "  %-10s %-7s", uk_verify_condition_name(res[k].cond), uk_verify_case_name(res[k].fcase));
            for (int r = 1; r < refine; r++) {
                const uk_verify_result *a = res + (size_t)(r - 1) * NR + k, *b = res + (size_t)r * NR + k;
                double lr = 0.5 * log((double)nnodes[r] / nnodes[r - 1]);
                fprintf(out, "   %8.2f  %8.2f", log(a->max_rel / b->max_rel) / lr, log(a->rms_rel / b->rms_rel) / lr);
            }
            if (refine > 2) {
                const uk_verify_result *a = res + k, *b = res + (size_t)(refine - 1) * NR + k;
                fprintf(out, "   %18.2f", log(a->max_rel / b->max_rel) / (0.5 * log((double)b->nodes / a->nodes)));
            }
            fprintf(out, "\n");
        }
    }
cleanup:
    uk_mesh_destroy(&mesh);
    uk_scene_destroy(&scene);
    free(res);
    free(nnodes);
    return status;
}
