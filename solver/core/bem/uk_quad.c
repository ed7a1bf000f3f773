/* Triangle and interval quadrature; sources and derivations in docs/bem.md. */
#include "uk_quad.h"

#include <math.h>

#include "uk_error.h"

#define QUAD_PI 3.14159265358979323846

/* --- stored symmetric rules (Dunavant 1985, Table I; barycentric, weights sum 1) --- */

static const double q1_l[1][3] = {{1.0 / 3.0, 1.0 / 3.0, 1.0 / 3.0}};
static const double q1_w[1] = {1.0};

/* Strang & Fix / Dunavant degree 2: orbit (2/3, 1/6, 1/6). */
static const double q2_l[3][3] = {
    {2.0 / 3.0, 1.0 / 6.0, 1.0 / 6.0},
    {1.0 / 6.0, 2.0 / 3.0, 1.0 / 6.0},
    {1.0 / 6.0, 1.0 / 6.0, 2.0 / 3.0}};
static const double q2_w[3] = {1.0 / 3.0, 1.0 / 3.0, 1.0 / 3.0};

/* Dunavant degree 4, 6 points: two orbits (1-2a, a, a). */
#define D4A 0.445948490915965
#define D4B 0.091576213509771
#define D4WA 0.223381589678011
#define D4WB 0.109951743655322
static const double q4_l[6][3] = {
    {1.0 - 2.0 * D4A, D4A, D4A}, {D4A, 1.0 - 2.0 * D4A, D4A}, {D4A, D4A, 1.0 - 2.0 * D4A},
    {1.0 - 2.0 * D4B, D4B, D4B}, {D4B, 1.0 - 2.0 * D4B, D4B}, {D4B, D4B, 1.0 - 2.0 * D4B}};
static const double q4_w[6] = {D4WA, D4WA, D4WA, D4WB, D4WB, D4WB};

/* Degree 5, 7 points (Radon 1948; Dunavant's rule 5), closed form:
 * a = (6 - sqrt 15)/21, b = (6 + sqrt 15)/21, w_a = (155 - sqrt 15)/1200,
 * w_b = (155 + sqrt 15)/1200, centroid 9/40.  Filled in at first use. */
static double q5_l[7][3];
static double q5_w[7];
static int q5_ready;

/* Dunavant degree 6, 12 points: orbits (1-2a,a,a) x2 and (a,b,c) x6. */
#define D6A1 0.249286745170910
#define D6W1 0.116786275726379
#define D6A2 0.063089014491502
#define D6W2 0.050844906370207
#define D6B1 0.053145049844817
#define D6B2 0.310352451033784
#define D6B3 (1.0 - D6B1 - D6B2)
#define D6W3 0.082851075618374
static const double q6_l[12][3] = {
    {1.0 - 2.0 * D6A1, D6A1, D6A1}, {D6A1, 1.0 - 2.0 * D6A1, D6A1}, {D6A1, D6A1, 1.0 - 2.0 * D6A1},
    {1.0 - 2.0 * D6A2, D6A2, D6A2}, {D6A2, 1.0 - 2.0 * D6A2, D6A2}, {D6A2, D6A2, 1.0 - 2.0 * D6A2},
    {D6B1, D6B2, D6B3}, {D6B1, D6B3, D6B2}, {D6B2, D6B1, D6B3},
    {D6B2, D6B3, D6B1}, {D6B3, D6B1, D6B2}, {D6B3, D6B2, D6B1}};
static const double q6_w[12] = {D6W1, D6W1, D6W1, D6W2, D6W2, D6W2,
                                D6W3, D6W3, D6W3, D6W3, D6W3, D6W3};

/* Dunavant degree 8, 16 points: centroid, three orbits (1-2a,a,a), one (a,b,c). */
#define D8W0 0.144315607677787
#define D8A1 0.459292588292723
#define D8W1 0.095091634267285
#define D8A2 0.170569307751760
#define D8W2 0.103217370534718
#define D8A3 0.050547228317031
#define D8W3 0.032458497623198
#define D8B1 0.008394777409958
#define D8B2 0.263112829634638
#define D8B3 (1.0 - D8B1 - D8B2)
#define D8W4 0.027230314174435
static const double q8_l[16][3] = {
    {1.0 / 3.0, 1.0 / 3.0, 1.0 / 3.0},
    {1.0 - 2.0 * D8A1, D8A1, D8A1}, {D8A1, 1.0 - 2.0 * D8A1, D8A1}, {D8A1, D8A1, 1.0 - 2.0 * D8A1},
    {1.0 - 2.0 * D8A2, D8A2, D8A2}, {D8A2, 1.0 - 2.0 * D8A2, D8A2}, {D8A2, D8A2, 1.0 - 2.0 * D8A2},
    {1.0 - 2.0 * D8A3, D8A3, D8A3}, {D8A3, 1.0 - 2.0 * D8A3, D8A3}, {D8A3, D8A3, 1.0 - 2.0 * D8A3},
    {D8B1, D8B2, D8B3}, {D8B1, D8B3, D8B2}, {D8B2, D8B1, D8B3},
    {D8B2, D8B3, D8B1}, {D8B3, D8B1, D8B2}, {D8B3, D8B2, D8B1}};
static const double q8_w[16] = {D8W0, D8W1, D8W1, D8W1, D8W2, D8W2, D8W2, D8W3, D8W3, D8W3,
                                D8W4, D8W4, D8W4, D8W4, D8W4, D8W4};

static void q5_init(void)
{
    /* Written by every thread that races here with identical values: harmless. */
    const double s = sqrt(15.0);
    const double a = (6.0 - s) / 21.0, b = (6.0 + s) / 21.0;
    const double wa = (155.0 - s) / 1200.0, wb = (155.0 + s) / 1200.0;
    const double l[7][3] = {{1.0 / 3.0, 1.0 / 3.0, 1.0 / 3.0},
                            {1.0 - 2.0 * a, a, a}, {a, 1.0 - 2.0 * a, a}, {a, a, 1.0 - 2.0 * a},
                            {1.0 - 2.0 * b, b, b}, {b, 1.0 - 2.0 * b, b}, {b, b, 1.0 - 2.0 * b}};
    const double w[7] = {9.0 / 40.0, wa, wa, wa, wb, wb, wb};
    for (int i = 0; i < 7; i++) {
        for (int k = 0; k < 3; k++) q5_l[i][k] = l[i][k];
        q5_w[i] = w[i];
    }
    q5_ready = 1;
}

int uk_quad_triangle(int degree, uk_quad_rule *rule)
{
    UK_CHECK(rule != NULL, UK_ERR_INPUT, "uk_quad_triangle: rule is NULL");
    UK_CHECK(degree >= 0 && degree <= UK_QUAD_MAX_DEGREE, UK_ERR_INPUT,
             "triangle quadrature: degree %d not available (stored rules go up to %d)",
             degree, UK_QUAD_MAX_DEGREE);
    if (degree <= 1) {
        *rule = (uk_quad_rule){1, 1, q1_l, q1_w};
    } else if (degree == 2) {
        *rule = (uk_quad_rule){2, 3, q2_l, q2_w};
    } else if (degree <= 4) {
        *rule = (uk_quad_rule){4, 6, q4_l, q4_w};
    } else if (degree == 5) {
        if (!q5_ready) q5_init();
        *rule = (uk_quad_rule){5, 7, (const double(*)[3])q5_l, q5_w};
    } else if (degree == 6) {
        *rule = (uk_quad_rule){6, 12, q6_l, q6_w};
    } else {
        *rule = (uk_quad_rule){8, 16, q8_l, q8_w};
    }
    return UK_OK;
}

int uk_quad_gauss_legendre(int n, double *x, double *w)
{
    UK_CHECK(n >= 1 && n <= 128, UK_ERR_INPUT,
             "Gauss-Legendre rule: %d points requested, expected 1..128", n);
    /* Newton on P_n from the Tricomi initial guesses (Numerical Recipes style). */
    const int m = (n + 1) / 2;
    for (int i = 0; i < m; i++) {
        double z = cos(QUAD_PI * (i + 0.75) / (n + 0.5));
        double pp = 1.0;
        for (int it = 0; it < 100; it++) {
            double p1 = 1.0, p2 = 0.0;
            for (int j = 1; j <= n; j++) {
                double p3 = p2;
                p2 = p1;
                p1 = ((2.0 * j - 1.0) * z * p2 - (j - 1.0) * p3) / j;
            }
            pp = n * (z * p1 - p2) / (z * z - 1.0);
            double z1 = z;
            z = z1 - p1 / pp;
            if (fabs(z - z1) < 1e-16) break;
        }
        if (n == 1) { z = 0.0; pp = 1.0; }
        /* Weight on [-1,1] is 2/((1-z^2) pp^2); on [0,1] it is halved and normalised. */
        double wi = 1.0 / ((1.0 - z * z) * pp * pp);
        if (n == 1) wi = 1.0;
        x[i] = 0.5 * (1.0 - z);
        x[n - 1 - i] = 0.5 * (1.0 + z);
        w[i] = wi;
        w[n - 1 - i] = wi;
    }
    return UK_OK;
}

int uk_quad_triangle_collapsed(int n, double *l, double *w)
{
    double x[128], wx[128];
    UK_CALL(uk_quad_gauss_legendre(n, x, wx));
    for (int i = 0; i < n; i++) {
        double u = x[i];
        for (int j = 0; j < n; j++) {
            double v = x[j];
            size_t k = (size_t)i * n + j;
            l[3 * k + 0] = 1.0 - u;
            l[3 * k + 1] = u * (1.0 - v);
            l[3 * k + 2] = u * v;
            w[k] = 2.0 * u * wx[i] * wx[j];
        }
    }
    return UK_OK;
}
