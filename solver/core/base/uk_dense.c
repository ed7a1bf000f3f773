/* The only file that includes lapacke.h and cblas.h. */
#include "uk_dense.h"

#include <stdlib.h>

#include <cblas.h>
#include <lapacke.h>
#include <math.h>

#include "uk_error.h"

int uk_dense_lu_factor(int n, double *a, int lda, int *ipiv)
{
    UK_CHECK(n >= 0 && lda >= (n > 1 ? n : 1) && (n == 0 || (a && ipiv)), UK_ERR_INPUT,
             "LU factorisation: bad arguments (n = %d, lda = %d)", n, lda);
    if (n == 0) return UK_OK;
    lapack_int info = LAPACKE_dgetrf(LAPACK_COL_MAJOR, n, n, a, lda, ipiv);
    UK_CHECK(info >= 0, UK_ERR_LIB, "LAPACKE_dgetrf: argument %d is invalid", (int)-info);
    UK_CHECK(info == 0, UK_ERR_NUMERIC,
             "LU factorisation: the %d x %d matrix is singular (zero pivot in column %d)",
             n, n, (int)info);
    return UK_OK;
}

int uk_dense_lu_solve(int n, int nrhs, const double *lu, int lda, const int *ipiv, double *b,
                      int ldb)
{
    UK_CHECK(n >= 0 && nrhs >= 0 && lda >= (n > 1 ? n : 1) && ldb >= (n > 1 ? n : 1),
             UK_ERR_INPUT, "LU solve: bad arguments (n = %d, nrhs = %d)", n, nrhs);
    if (n == 0 || nrhs == 0) return UK_OK;
    /* the _work form: LAPACKE's plain one scans the whole n x n factor for
     * NaNs on every call (9 % of a full-scale coupled run, once per solve) */
    lapack_int info = LAPACKE_dgetrs_work(LAPACK_COL_MAJOR, 'N', n, nrhs, lu, lda, ipiv, b, ldb);
    UK_CHECK(info == 0, UK_ERR_LIB, "LAPACKE_dgetrs: argument %d is invalid", (int)-info);
    return UK_OK;
}

int uk_dense_solve_mixed(int n, int nrhs, double *a, int lda, int *ipiv, const double *b, int ldb,
                         double *x, int ldx, int *iter)
{
    UK_CHECK(n >= 0 && nrhs >= 0 && lda >= (n > 1 ? n : 1) && ldb >= (n > 1 ? n : 1) &&
             ldx >= (n > 1 ? n : 1) && (n == 0 || (a && ipiv && b && x)),
             UK_ERR_INPUT, "mixed-precision solve: bad arguments (n = %d, nrhs = %d)", n, nrhs);
    *iter = 0;
    if (n == 0 || nrhs == 0) return UK_OK;
    lapack_int it = 0;
    /* dsgesv: single-precision LU and iterative refinement to double accuracy;
     * when the refinement does not converge (it < 0) LAPACK factors in double
     * itself and a holds those factors */
    lapack_int info = LAPACKE_dsgesv(LAPACK_COL_MAJOR, n, nrhs, a, lda, ipiv, (double *)b, ldb, x, ldx, &it);
    UK_CHECK(info != LAPACK_WORK_MEMORY_ERROR, UK_ERR_NOMEM,
             "LAPACKE_dsgesv: out of memory for the single-precision copy of a %d x %d matrix", n, n);
    UK_CHECK(info >= 0, UK_ERR_LIB, "LAPACKE_dsgesv: argument %d is invalid", (int)-info);
    UK_CHECK(info == 0, UK_ERR_NUMERIC,
             "LU factorisation: the %d x %d matrix is singular (zero pivot in column %d)", n, n, (int)info);
    *iter = (int)it;
    return UK_OK;
}

int uk_dense_lu_rcond(int n, const double *lu, int lda, double anorm, double *rcond)
{
    *rcond = 0.0;
    if (n == 0) { *rcond = 1.0; return UK_OK; }
    double rc = 0.0;
    lapack_int info = LAPACKE_dgecon(LAPACK_COL_MAJOR, '1', n, lu, lda, anorm, &rc);
    UK_CHECK(info == 0, UK_ERR_LIB, "LAPACKE_dgecon: argument %d is invalid", (int)-info);
    *rcond = rc;
    return UK_OK;
}

double uk_dense_norm1(int m, int n, const double *a, int lda)
{
    double best = 0.0;
    for (int j = 0; j < n; j++) {
        double s = 0.0;
        const double *col = a + (size_t)j * lda;
        for (int i = 0; i < m; i++) s += fabs(col[i]);
        if (s > best || isnan(s)) best = s;
    }
    return best;
}

void uk_dense_gemv_t(int m, int n, double alpha, const double *a, int lda, const double *x, double beta, double *y)
{
    if (n == 0) return;
    if (m == 0) {
        for (int i = 0; i < n; i++) y[i] *= beta;
        return;
    }
    cblas_dgemv(CblasColMajor, CblasTrans, m, n, alpha, a, lda, x, 1, beta, y, 1);
}

void uk_dense_gemm_nt(int m, int n, int k, double alpha, const double *a, int lda, const double *b, int ldb,
                      double beta, double *c, int ldc)
{
    if (m == 0 || n == 0) return;
    cblas_dgemm(CblasColMajor, CblasNoTrans, CblasTrans, m, n, k, alpha, a, lda, b, ldb, beta, c, ldc);
}

void uk_dense_gemm_tn(int m, int n, int k, double alpha, const double *a, int lda, const double *b, int ldb,
                      double beta, double *c, int ldc)
{
    if (m == 0 || n == 0) return;
    cblas_dgemm(CblasColMajor, CblasTrans, CblasNoTrans, m, n, k, alpha, a, lda, b, ldb, beta, c, ldc);
}

void uk_dense_gemv(int m, int n, double alpha, const double *a, int lda, const double *x,
                   double beta, double *y)
{
    if (m == 0) return;
    if (n == 0) {
        for (int i = 0; i < m; i++) y[i] *= beta;
        return;
    }
    cblas_dgemv(CblasColMajor, CblasNoTrans, m, n, alpha, a, lda, x, 1, beta, y, 1);
}

void uk_dense_gemm(int m, int n, int k, double alpha, const double *a, int lda,
                   const double *b, int ldb, double beta, double *c, int ldc)
{
    if (m == 0 || n == 0) return;
    cblas_dgemm(CblasColMajor, CblasNoTrans, CblasNoTrans, m, n, k, alpha, a, lda, b, ldb,
                beta, c, ldc);
}

int uk_dense_threads(int n)
{
    if (n > 0) openblas_set_num_threads(n);
    return openblas_get_num_threads();
}

/* dsyevd (divide and conquer): its eigenvector update is blocked (dgemm),
 * where dsyev's QR sweeps apply rotations one by one (dlasr: 23 % of a
 * full-scale setup).  The integer workspace rides at the end of work. */
static void sym_eig_sizes(int n, lapack_int *ld, lapack_int *li)
{
    *ld = n <= 1 ? 1 : 1 + 6 * (lapack_int)n + 2 * (lapack_int)n * n;
    *li = n <= 1 ? 1 : 3 + 5 * (lapack_int)n;
}

int uk_dense_sym_eig_lwork(int n, int *lwork)
{
    UK_CHECK(n >= 0 && lwork, UK_ERR_INPUT, "eigen-decomposition: bad arguments (n = %d)", n);
    lapack_int ld, li;
    sym_eig_sizes(n, &ld, &li);
    const size_t ints = ((size_t)li * sizeof(lapack_int) + sizeof(double) - 1) / sizeof(double);
    *lwork = (int)((size_t)ld + ints + 1);
    return UK_OK;
}

int uk_dense_sym_eig(int n, double *a, int lda, double *w, double *work, int lwork)
{
    UK_CHECK(n >= 0 && lda >= (n > 1 ? n : 1) && (n == 0 || (a && w && work)), UK_ERR_INPUT,
             "eigen-decomposition: bad arguments (n = %d, lda = %d)", n, lda);
    if (n == 0) return UK_OK;
    lapack_int ld, li;
    sym_eig_sizes(n, &ld, &li);
    int need = 0;
    UK_CALL(uk_dense_sym_eig_lwork(n, &need));
    UK_CHECK(lwork >= need, UK_ERR_INPUT, "eigen-decomposition: workspace of %d, need %d", lwork, need);
    lapack_int *iwork = (lapack_int *)(work + ld);
    lapack_int info = LAPACKE_dsyevd_work(LAPACK_COL_MAJOR, 'V', 'U', n, a, lda, w, work, ld, iwork, li);
    UK_CHECK(info >= 0, UK_ERR_LIB, "LAPACKE_dsyevd: argument %d is invalid", (int)-info);
    UK_CHECK(info == 0, UK_ERR_NUMERIC, "eigen-decomposition of a %d x %d matrix did not converge (%d)", n, n,
             (int)info);
    return UK_OK;
}

int uk_dense_sym_eig_below(int n, double *a, int lda, double vu, int max, int *m, double *w, double *z, int ldz)
{
    UK_CHECK(n > 0 && max > 0 && lda >= n && ldz >= n && a && w && z && m, UK_ERR_INPUT,
             "eigenpairs below a value: bad arguments (n = %d, max = %d)", n, max);
    lapack_int found = 0;
    lapack_int *isuppz = malloc(2 * (size_t)n * sizeof *isuppz);
    double *wall = malloc((size_t)n * sizeof *wall), *zall = NULL;
    UK_CHECK(isuppz && wall, UK_ERR_NOMEM, "eigenpairs: out of memory (n = %d)", n);
    /* all eigenvalues below vu first (no vectors), then the vectors of the lowest max */
    lapack_int info = LAPACKE_dsyevr(LAPACK_COL_MAJOR, 'V', 'I', 'U', n, a, lda, 0.0, 0.0, 1, max, 0.0, &found, wall,
                                     z, ldz, isuppz);
    free(isuppz);
    if (info != 0) {
        free(wall);
        free(zall);
        UK_CHECK(info >= 0, UK_ERR_LIB, "LAPACKE_dsyevr: argument %d is invalid", (int)-info);
        return UK_ERROR(UK_ERR_NUMERIC, "eigenpairs of a %d x %d matrix did not converge (%d)", n, n, (int)info);
    }
    int k = 0;
    while (k < (int)found && wall[k] <= vu) k++;
    for (int i = 0; i < k; i++) w[i] = wall[i];
    *m = k;
    free(wall);
    return UK_OK;
}

int uk_dense_eigenvalues(int n, double *a, int lda, double *wr, double *wi)
{
    UK_CHECK(n > 0 && lda >= n && a && wr && wi, UK_ERR_INPUT, "eigenvalues: bad arguments (n = %d, lda = %d)", n,
             lda);
    double dummy = 0.0;
    lapack_int info = LAPACKE_dgeev(LAPACK_COL_MAJOR, 'N', 'N', n, a, lda, wr, wi, &dummy, 1, &dummy, 1);
    UK_CHECK(info >= 0, UK_ERR_LIB, "LAPACKE_dgeev: argument %d is invalid", (int)-info);
    UK_CHECK(info == 0, UK_ERR_NUMERIC, "eigenvalues of a %d x %d matrix did not converge (%d)", n, n, (int)info);
    return UK_OK;
}

int uk_dense_sym_gen_eig(int n, double *a, int lda, double *b, int ldb, double *w)
{
    UK_CHECK(n >= 0 && lda >= (n > 1 ? n : 1) && ldb >= (n > 1 ? n : 1) && (n == 0 || (a && b && w)), UK_ERR_INPUT,
             "generalized eigenvalues: bad arguments (n = %d, lda = %d, ldb = %d)", n, lda, ldb);
    if (n == 0) return UK_OK;
    /* itype 1: A x = lambda B x; 'N': eigenvalues only */
    lapack_int info = LAPACKE_dsygv(LAPACK_COL_MAJOR, 1, 'N', 'U', n, a, lda, b, ldb, w);
    UK_CHECK(info >= 0, UK_ERR_LIB, "LAPACKE_dsygv: argument %d is invalid", (int)-info);
    UK_CHECK(info <= n, UK_ERR_NUMERIC,
             "generalized eigenvalues: B (%d x %d) is not positive definite (leading minor %d)", n, n, (int)info - n);
    UK_CHECK(info == 0, UK_ERR_NUMERIC, "generalized eigenvalues of a %d x %d pencil did not converge (%d)", n, n,
             (int)info);
    return UK_OK;
}
