/* uk_eigs — the lowest eigenpairs of a large sparse symmetric matrix, the
 * only adapter to ARPACK (implicitly restarted Lanczos, arpack-ng).
 *
 * Shift-invert about sigma below the spectrum: Lanczos on (A - sigma I)^-1
 * with the CHOLMOD factor of uk_sparse, so the eigenvalues nearest sigma,
 * the lowest, converge first whatever the spread of the spectrum (a stiff
 * particle roof spans ten decades).
 */
#ifndef UK_EIGS_H
#define UK_EIGS_H

#include <stddef.h>

#include "uk_sparse.h"

/* The nev lowest eigenvalues of A (n x n; A - sigma I positive definite)
 * ascending into values [nev] and their orthonormal eigenvectors into the
 * columns of vectors (n x nev, column-major).  tol: relative accuracy of
 * the eigenvalues (0 = machine precision).  UK_ERR_NUMERIC when Lanczos did
 * not converge (the message says how many did).  f: the factor of
 * A - sigma I when the caller holds it already (uk_sparse_factor_create(a,
 * -sigma)), so one factorisation serves both; NULL to factor here. */
int uk_eigs_lowest(const uk_sparse *a, uk_sparse_factor *f, double sigma, size_t nev, double tol, double *values,
                   double *vectors);

#endif
