/* uk_dense — dense linear algebra, the only adapter to LAPACKE / CBLAS (OpenBLAS).
 *
 * All matrices are column-major with a leading dimension (lda >= rows).
 * Factor once with uk_dense_lu_factor (dgetrf), then solve any number of
 * right-hand sides with uk_dense_lu_solve (dgetrs).
 */
#ifndef UK_DENSE_H
#define UK_DENSE_H

#include <stddef.h>

/* LU factorisation with partial pivoting of the n x n matrix a (overwritten by
 * its factors); ipiv has room for n ints.  UK_ERR_NUMERIC when a pivot is
 * exactly zero (the matrix is singular), naming the column. */
int uk_dense_lu_factor(int n, double *a, int lda, int *ipiv);

/* Solve A X = B with the factors of uk_dense_lu_factor; b (n x nrhs, leading
 * dimension ldb) is overwritten by X. */
int uk_dense_lu_solve(int n, int nrhs, const double *lu, int lda, const int *ipiv,
                      double *b, int ldb);

/* Solve A X = B by a single-precision LU with iterative refinement to double
 * accuracy (LAPACKE_dsgesv: half the factor time and memory traffic of dgetrf).
 * a (n x n) is kept when the refinement converged; otherwise LAPACK falls back
 * to a double LU and a holds its factors.  iter = refinement steps taken, or
 * < 0 when it fell back (-iter is LAPACK's reason: -3 the single-precision
 * factorisation failed, -31 no convergence in 30 steps, ...).  b is not
 * changed (LAPACKE's const-less interface aside); x (n x nrhs) gets X. */
int uk_dense_solve_mixed(int n, int nrhs, double *a, int lda, int *ipiv, const double *b, int ldb,
                         double *x, int ldx, int *iter);

/* Reciprocal condition number (1-norm) of A from its LU factors; anorm is the
 * 1-norm of A before factorisation (uk_dense_norm1). */
int uk_dense_lu_rcond(int n, const double *lu, int lda, double anorm, double *rcond);

/* Symmetric eigen-decomposition (dsyevd): eigenvalues of the n x n matrix a
 * (its upper triangle is read) ascending into w, orthonormal eigenvectors into
 * the columns of a.  work holds lwork doubles, at least
 * uk_dense_sym_eig_lwork(n): no allocation. */
int uk_dense_sym_eig(int n, double *a, int lda, double *w, double *work, int lwork);
int uk_dense_sym_eig_lwork(int n, int *lwork);

/* The eigenpairs of the symmetric n x n matrix a (upper triangle read, a
 * destroyed) with eigenvalues <= vu, at most max of them (dsyevr): their
 * count into *m, the values ascending into w [max], the orthonormal vectors
 * into the columns of z (n x max, ldz).  LAPACKE allocates its workspace:
 * for setup, not for a time loop. */
int uk_dense_sym_eig_below(int n, double *a, int lda, double vu, int max, int *m, double *w, double *z, int ldz);

/* Symmetric-definite generalized eigenvalues (dsygv, A x = lambda B x): A and
 * B are n x n symmetric (upper triangles read), B positive definite.  The
 * eigenvalues go ascending into w; a and b are overwritten (b by its Cholesky
 * factor), no eigenvectors.  LAPACKE allocates its own workspace: for setup
 * and reference computations, not for a time loop.  UK_ERR_NUMERIC when B is
 * not positive definite or the iteration did not converge. */
int uk_dense_sym_gen_eig(int n, double *a, int lda, double *b, int ldb, double *w);

/* Eigenvalues of a general (nonsymmetric) n x n matrix a (dgeev, no
 * vectors; a destroyed): real parts into wr [n], imaginary parts into wi [n],
 * in LAPACK's order.  LAPACKE allocates its workspace: for setup and
 * post-processing, not for a time loop.  UK_ERR_NUMERIC when the QR
 * iteration did not converge. */
int uk_dense_eigenvalues(int n, double *a, int lda, double *wr, double *wi);

/* 1-norm (largest column sum of |a_ij|) of an m x n matrix. */
double uk_dense_norm1(int m, int n, const double *a, int lda);

/* y = alpha A x + beta y, A m x n (dgemv). */
void uk_dense_gemv(int m, int n, double alpha, const double *a, int lda, const double *x,
                   double beta, double *y);

/* y = alpha A^T x + beta y, A m x n (y has n entries). */
void uk_dense_gemv_t(int m, int n, double alpha, const double *a, int lda, const double *x, double beta, double *y);

/* C = alpha A B^T + beta C, A m x k, B n x k, C m x n. */
void uk_dense_gemm_nt(int m, int n, int k, double alpha, const double *a, int lda, const double *b, int ldb,
                      double beta, double *c, int ldc);

/* C = alpha A^T B + beta C, A k x m, B k x n, C m x n. */
void uk_dense_gemm_tn(int m, int n, int k, double alpha, const double *a, int lda, const double *b, int ldb,
                      double beta, double *c, int ldc);

/* C = alpha A B + beta C, A m x k, B k x n, C m x n (dgemm, no transposes). */
void uk_dense_gemm(int m, int n, int k, double alpha, const double *a, int lda,
                   const double *b, int ldb, double beta, double *c, int ldc);

/* Threads the BLAS uses (0 = leave as is); returns the count in force. */
int uk_dense_threads(int n);

#endif
