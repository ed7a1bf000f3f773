/* uk_sparse — sparse symmetric matrices, the only adapter to CHOLMOD
 * (SuiteSparse): assembly from triplets, products, and the Cholesky factor
 * of A + shift I with its solves.
 *
 * A matrix is built from (i, j, value) triplets; duplicates are summed and
 * the two triangles are one matrix (an entry (i, j) stands for (j, i) too).
 * The factor is for a symmetric positive definite A + shift I (fill-reducing
 * ordering chosen by CHOLMOD); solving reuses its workspaces, so a solve
 * allocates only on its first call.
 */
#ifndef UK_SPARSE_H
#define UK_SPARSE_H

#include <stddef.h>
#include <stdint.h>

/* Triplets of an n x n symmetric matrix (growing arrays). */
typedef struct {
    size_t n, count, cap;
    int32_t *i, *j;
    double *v;
} uk_triplets;

int uk_triplets_init(uk_triplets *t, size_t n, size_t cap);
/* Add v to entry (i, j) (and so to (j, i)); v == 0 is skipped. */
int uk_triplets_add(uk_triplets *t, size_t i, size_t j, double v);
void uk_triplets_free(uk_triplets *t);

typedef struct uk_sparse uk_sparse;
typedef struct uk_sparse_factor uk_sparse_factor;

int uk_sparse_create(const uk_triplets *t, uk_sparse **out);
void uk_sparse_destroy(uk_sparse **a);
size_t uk_sparse_size(const uk_sparse *a);
size_t uk_sparse_nonzeros(const uk_sparse *a); /* stored entries (one triangle) */

/* y = alpha A x + beta y. */
int uk_sparse_mul(const uk_sparse *a, double alpha, const double *x, double beta, double *y);

/* Cholesky factor of A + shift I; UK_ERR_NUMERIC when it is not positive
 * definite (naming the column). */
int uk_sparse_factor_create(const uk_sparse *a, double shift, uk_sparse_factor **out);
/* The same for coordinates that come in groups of `block` consecutive
 * ones (a particle's six), ordered as groups: nested dissection of the
 * groups' graph (cheaper to find, less fill than the default ordering). */
int uk_sparse_factor_create_blocked(const uk_sparse *a, double shift, size_t block, uk_sparse_factor **out);
void uk_sparse_factor_destroy(uk_sparse_factor **f);
/* x = (A + shift I)^-1 b (x and b may be the same array). */
int uk_sparse_solve(uk_sparse_factor *f, const double *b, double *x);
/* The same for k right-hand sides at once, in place: column j of B (n x k,
 * column-major, leading dimension n) becomes (A + shift I)^-1 B_j.  One
 * solve of k columns runs the factor's triangles as matrix products. */
int uk_sparse_solve_many(uk_sparse_factor *f, size_t k, double *B);
/* Nonzeros of the factor (its fill). */
size_t uk_sparse_factor_nonzeros(const uk_sparse_factor *f);

#endif
