/* uk_vec — small 3-vector helpers (header only), the one copy every module uses. */
#ifndef UK_VEC_H
#define UK_VEC_H

#include <math.h>

static inline double uk_vec_dot(const double *a, const double *b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

/* r = a - b */
static inline void uk_vec_sub(const double *a, const double *b, double *r)
{
    r[0] = a[0] - b[0];
    r[1] = a[1] - b[1];
    r[2] = a[2] - b[2];
}

/* r = a x b (r must not alias a or b) */
static inline void uk_vec_cross(const double *a, const double *b, double *r)
{
    r[0] = a[1] * b[2] - a[2] * b[1];
    r[1] = a[2] * b[0] - a[0] * b[2];
    r[2] = a[0] * b[1] - a[1] * b[0];
}

static inline double uk_vec_norm(const double *a) { return sqrt(uk_vec_dot(a, a)); }

#endif
