/* uk_sparse — the CHOLMOD adapter (uk_sparse.h). */
#include "uk_sparse.h"

#include <stdlib.h>
#include <string.h>

#include <omp.h>
#include <suitesparse/cholmod.h>

#include "uk_error.h"

int uk_triplets_init(uk_triplets *t, size_t n, size_t cap)
{
    memset(t, 0, sizeof *t);
    t->n = n;
    t->cap = cap > 16 ? cap : 16;
    t->i = malloc(t->cap * sizeof *t->i);
    t->j = malloc(t->cap * sizeof *t->j);
    t->v = malloc(t->cap * sizeof *t->v);
    if (!t->i || !t->j || !t->v) {
        uk_triplets_free(t);
        return UK_ERROR(UK_ERR_NOMEM, "sparse: out of memory for %zu entries", cap);
    }
    return UK_OK;
}

int uk_triplets_add(uk_triplets *t, size_t i, size_t j, double v)
{
    if (v == 0.0) return UK_OK;
    UK_CHECK(i < t->n && j < t->n, UK_ERR_INPUT, "sparse: entry (%zu, %zu) outside a %zu x %zu matrix", i, j, t->n,
             t->n);
    if (t->count == t->cap) {
        const size_t cap = 2 * t->cap;
        int32_t *ni = realloc(t->i, cap * sizeof *ni);
        if (ni) t->i = ni;
        int32_t *nj = realloc(t->j, cap * sizeof *nj);
        if (nj) t->j = nj;
        double *nv = realloc(t->v, cap * sizeof *nv);
        if (nv) t->v = nv;
        UK_CHECK(ni && nj && nv, UK_ERR_NOMEM, "sparse: out of memory for %zu entries", cap);
        t->cap = cap;
    }
    /* the upper triangle (CHOLMOD's stype 1) */
    t->i[t->count] = (int32_t)(i < j ? i : j);
    t->j[t->count] = (int32_t)(i < j ? j : i);
    t->v[t->count] = v;
    t->count++;
    return UK_OK;
}

void uk_triplets_free(uk_triplets *t)
{
    free(t->i);
    free(t->j);
    free(t->v);
    memset(t, 0, sizeof *t);
}

struct uk_sparse {
    cholmod_common cm;
    cholmod_sparse *a;
};

struct uk_sparse_factor {
    cholmod_common cm;
    cholmod_factor *l;
    cholmod_dense *b, *x, *y, *e; /* solve2 workspaces */
    size_t n;
};

/* CHOLMOD quietly: library code never prints. */
static void quiet_start(cholmod_common *cm)
{
    cholmod_start(cm);
    cm->print = 0;
    cm->error_handler = NULL;
}

int uk_sparse_create(const uk_triplets *t, uk_sparse **out)
{
    *out = NULL;
    uk_sparse *s = calloc(1, sizeof *s);
    UK_CHECK(s, UK_ERR_NOMEM, "sparse: out of memory");
    quiet_start(&s->cm);
    cholmod_triplet *tr = cholmod_allocate_triplet(t->n, t->n, t->count ? t->count : 1, 1, CHOLMOD_REAL, &s->cm);
    if (!tr) {
        cholmod_finish(&s->cm);
        free(s);
        return UK_ERROR(UK_ERR_NOMEM, "sparse: out of memory for a %zu x %zu matrix", t->n, t->n);
    }
    int *ti = tr->i, *tj = tr->j;
    double *tv = tr->x;
    for (size_t k = 0; k < t->count; k++) {
        ti[k] = t->i[k];
        tj[k] = t->j[k];
        tv[k] = t->v[k];
    }
    tr->nnz = t->count;
    s->a = cholmod_triplet_to_sparse(tr, t->count, &s->cm);
    cholmod_free_triplet(&tr, &s->cm);
    if (!s->a) {
        cholmod_finish(&s->cm);
        free(s);
        return UK_ERROR(UK_ERR_NOMEM, "sparse: out of memory for a %zu x %zu matrix", t->n, t->n);
    }
    *out = s;
    return UK_OK;
}

void uk_sparse_destroy(uk_sparse **a)
{
    if (!a || !*a) return;
    cholmod_free_sparse(&(*a)->a, &(*a)->cm);
    cholmod_finish(&(*a)->cm);
    free(*a);
    *a = NULL;
}

size_t uk_sparse_size(const uk_sparse *a) { return a->a->nrow; }

size_t uk_sparse_nonzeros(const uk_sparse *a) { return (size_t)((const int *)a->a->p)[a->a->ncol]; }

int uk_sparse_mul(const uk_sparse *a, double alpha, const double *x, double beta, double *y)
{
    const size_t n = a->a->nrow;
    cholmod_dense X = {.nrow = n, .ncol = 1, .nzmax = n, .d = n, .x = (void *)x, .xtype = CHOLMOD_REAL,
                       .dtype = CHOLMOD_DOUBLE};
    cholmod_dense Y = X;
    Y.x = y;
    double al[2] = {alpha, 0.0}, be[2] = {beta, 0.0};
    cholmod_common *cm = (cholmod_common *)&a->cm;
    UK_CHECK(cholmod_sdmult(a->a, 0, al, be, &X, &Y, cm), UK_ERR_LIB, "sparse: product failed (CHOLMOD status %d)",
             cm->status);
    return UK_OK;
}

/* CHOLMOD's supernodal factorisation runs some loops (zeroing a supernode)
 * on a team of its own compiled-in size (CHOLMOD_OMP_NUM_THREADS, 4 in the
 * distributions' builds) whatever OMP_NUM_THREADS says; their threads'
 * wake-ups and sleeps cost a one-thread run about a tenth of its CPU time.
 * When one thread is asked for (and outside a parallel region), parallel
 * regions are made inactive for the call: a team of one, the same numbers. */
static int one_thread_begin(void)
{
    const int levels = omp_get_max_active_levels();
    if (omp_get_max_threads() == 1 && !omp_in_parallel()) omp_set_max_active_levels(0);
    return levels;
}

static void one_thread_end(int levels)
{
    if (omp_get_max_active_levels() != levels) omp_set_max_active_levels(levels);
}

/* A fill-reducing ordering for coordinates in groups of `block` (a
 * particle's six): METIS nested dissection of the groups' graph (a sixth
 * of the vertices, a 36th of the edges of the coordinates' graph), each
 * group's coordinates kept together in their order.  Nested dissection
 * leaves a plate's factor a fifth smaller and its factorisation 40 %
 * cheaper than CHOLMOD's default (AMD); on the groups it costs a fraction
 * of what it costs on the coordinates.  0 when METIS declined (the caller
 * falls back to the default ordering). */
static int block_ordering(const cholmod_sparse *A, size_t block, int *perm, cholmod_common *cm)
{
    const size_t n = A->nrow, nb = n / block;
    const int *Ap = A->p, *Ai = A->i;
    const size_t nnz = (size_t)Ap[A->ncol];
    cholmod_triplet *t = cholmod_allocate_triplet(nb, nb, nnz, 1, CHOLMOD_PATTERN, cm);
    if (!t) return 0;
    int *ti = t->i, *tj = t->j;
    size_t k = 0;
    for (size_t j = 0; j < A->ncol; j++)
        for (int p = Ap[j]; p < Ap[j + 1]; p++) {
            const int bi = Ai[p] / (int)block, bj = (int)(j / block);
            if (bi == bj) continue;
            ti[k] = bi < bj ? bi : bj;
            tj[k] = bi < bj ? bj : bi;
            k++;
        }
    t->nnz = k;
    cholmod_sparse *B = cholmod_triplet_to_sparse(t, k, cm);
    cholmod_free_triplet(&t, cm);
    int *pb = B ? malloc(nb * sizeof *pb) : NULL;
    int ok = pb && cholmod_metis(B, NULL, 0, 1, pb, cm);
    for (size_t g = 0; ok && g < nb; g++)
        for (size_t d = 0; d < block; d++) perm[g * block + d] = pb[g] * (int)block + (int)d;
    free(pb);
    cholmod_free_sparse(&B, cm);
    return ok;
}

int uk_sparse_factor_create(const uk_sparse *a, double shift, uk_sparse_factor **out)
{
    return uk_sparse_factor_create_blocked(a, shift, 1, out);
}

int uk_sparse_factor_create_blocked(const uk_sparse *a, double shift, size_t block, uk_sparse_factor **out)
{
    *out = NULL;
    uk_sparse_factor *f = calloc(1, sizeof *f);
    UK_CHECK(f, UK_ERR_NOMEM, "sparse: out of memory");
    quiet_start(&f->cm);
    f->n = a->a->nrow;
    double beta[2] = {shift, 0.0};
    const int levels = one_thread_begin();
    int *perm = NULL;
    if (block > 1 && f->n % block == 0 && f->n / block > 1 && (perm = malloc(f->n * sizeof *perm)) &&
        block_ordering(a->a, block, perm, &f->cm)) {
        f->cm.nmethods = 1;
        f->cm.method[0].ordering = CHOLMOD_GIVEN;
        f->l = cholmod_analyze_p(a->a, perm, NULL, 0, &f->cm);
    } else {
        f->l = cholmod_analyze(a->a, &f->cm);
    }
    free(perm);
    int ok = f->l && cholmod_factorize_p(a->a, beta, NULL, 0, f->l, &f->cm);
    one_thread_end(levels);
    if (!ok || f->cm.status == CHOLMOD_NOT_POSDEF) {
        const long col = f->l ? (long)f->l->minor : -1;
        const int nomem = f->cm.status == CHOLMOD_OUT_OF_MEMORY;
        uk_sparse_factor_destroy(&f);
        if (nomem) return UK_ERROR(UK_ERR_NOMEM, "sparse: out of memory for the factor");
        return UK_ERROR(UK_ERR_NUMERIC, "sparse: the matrix (shift %g) is not positive definite (column %ld)", shift,
                        col);
    }
    f->b = cholmod_allocate_dense(f->n, 1, f->n, CHOLMOD_REAL, &f->cm);
    if (!f->b) {
        uk_sparse_factor_destroy(&f);
        return UK_ERROR(UK_ERR_NOMEM, "sparse: out of memory for the solve");
    }
    *out = f;
    return UK_OK;
}

void uk_sparse_factor_destroy(uk_sparse_factor **f)
{
    if (!f || !*f) return;
    uk_sparse_factor *s = *f;
    cholmod_free_factor(&s->l, &s->cm);
    cholmod_free_dense(&s->b, &s->cm);
    cholmod_free_dense(&s->x, &s->cm);
    cholmod_free_dense(&s->y, &s->cm);
    cholmod_free_dense(&s->e, &s->cm);
    cholmod_finish(&s->cm);
    free(s);
    *f = NULL;
}

int uk_sparse_solve(uk_sparse_factor *f, const double *b, double *x)
{
    memcpy(f->b->x, b, f->n * sizeof *b);
    UK_CHECK(cholmod_solve2(CHOLMOD_A, f->l, f->b, NULL, &f->x, NULL, &f->y, &f->e, &f->cm), UK_ERR_LIB,
             "sparse: solve failed (CHOLMOD status %d)", f->cm.status);
    memcpy(x, f->x->x, f->n * sizeof *x);
    return UK_OK;
}

int uk_sparse_solve_many(uk_sparse_factor *f, size_t k, double *B)
{
    if (k == 0) return UK_OK;
    /* B wrapped as CHOLMOD's dense matrix (not copied in); the solution out of its own */
    cholmod_dense b = {.nrow = f->n, .ncol = k, .nzmax = f->n * k, .d = f->n, .x = B, .z = NULL,
                       .xtype = CHOLMOD_REAL, .dtype = CHOLMOD_DOUBLE};
    cholmod_dense *x = cholmod_solve(CHOLMOD_A, f->l, &b, &f->cm);
    UK_CHECK(x, f->cm.status == CHOLMOD_OUT_OF_MEMORY ? UK_ERR_NOMEM : UK_ERR_LIB,
             "sparse: solve of %zu right-hand sides failed (CHOLMOD status %d)", k, f->cm.status);
    memcpy(B, x->x, f->n * k * sizeof *B);
    cholmod_free_dense(&x, &f->cm);
    return UK_OK;
}

size_t uk_sparse_factor_nonzeros(const uk_sparse_factor *f)
{
    cholmod_factor *l = f->l;
    if (l->is_super) return (size_t)l->xsize;
    return (size_t)((const int *)l->p)[l->n];
}
