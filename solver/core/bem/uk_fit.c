/* uk_fit — the least-squares engine of the surface fits (uk_fit.h). */
#include "uk_fit.h"

#include <math.h>

#include "uk_error.h"
#include "uk_vec.h"

void uk_fit_frame(const double n[3], double s[3], double t[3])
{
    double ref[3] = {1, 0, 0};
    if (fabs(n[0]) > 0.8) { ref[0] = 0; ref[1] = 1; }
    uk_vec_cross(n, ref, s);
    const double ls = uk_vec_norm(s);
    for (int d = 0; d < 3; d++) s[d] /= ls;
    uk_vec_cross(n, s, t);
}

void uk_fit_accumulate(int nb, double *N, double w, const double *b)
{
    for (int a = 0; a < nb; a++)
        for (int c = 0; c < nb; c++) N[a * nb + c] += w * b[a] * b[c];
}

int uk_fit_solve(int k, double *m, double *rhs, double tol)
{
    double big = 0.0;
    for (int i = 0; i < k; i++) big = fmax(big, fabs(m[i * k + i]));
    for (int c = 0; c < k; c++) {
        int p = c;
        for (int i = c + 1; i < k; i++)
            if (fabs(m[i * k + c]) > fabs(m[p * k + c])) p = i;
        if (!(fabs(m[p * k + c]) > tol * big)) return 0;
        if (p != c) {
            for (int j = 0; j < k; j++) { double t = m[c * k + j]; m[c * k + j] = m[p * k + j]; m[p * k + j] = t; }
            double t = rhs[c]; rhs[c] = rhs[p]; rhs[p] = t;
        }
        for (int i = c + 1; i < k; i++) {
            double f = m[i * k + c] / m[c * k + c];
            for (int j = c; j < k; j++) m[i * k + j] -= f * m[c * k + j];
            rhs[i] -= f * rhs[c];
        }
    }
    for (int c = k - 1; c >= 0; c--) {
        for (int j = c + 1; j < k; j++) rhs[c] -= m[c * k + j] * rhs[j];
        rhs[c] /= m[c * k + c];
    }
    return 1;
}

int uk_fit_singular(const char *who, const char *node_kind, long node)
{
    return UK_ERROR(UK_ERR_NUMERIC, "%s: the neighbours of %s %ld do not span a plane (least-squares fit singular)",
                    who, node_kind, node);
}
