#include "uk_hoop.h"

#include <math.h>
#include <stdlib.h>

#include "uk_error.h"

struct uk_hoop {
    size_t n_cuts;
    double *e_theta;   /* [n_cuts][2] */
    size_t *start;     /* [n_cuts + 1] into bond/sign */
    int32_t *pair;     /* [crossings][2] particles of each crossing spring */
    size_t *bond;      /* [crossings] its row */
    double *sign;      /* [crossings] +1 / -1 */
};

void uk_hoop_destroy(uk_hoop **hoop)
{
    if (!hoop || !*hoop) return;
    free((*hoop)->e_theta);
    free((*hoop)->start);
    free((*hoop)->pair);
    free((*hoop)->bond);
    free((*hoop)->sign);
    free(*hoop);
    *hoop = NULL;
}

/* +1 / -1 when spring (a, b) crosses the cut with radial unit e_r and normal
 * e_t, 0 when it does not. */
static double crossing(const double *a, const double *b, const double e_r[2], const double e_t[2])
{
    double sa = a[0] * e_t[0] + a[1] * e_t[1], sb = b[0] * e_t[0] + b[1] * e_t[1];
    /* a particle on the plane (a row of the lattice along the cut) is on
     * its positive side, whatever the sign of its round-off: the settled
     * state puts it at +-1e-17 m, which would pick one spring or its mirror */
    const double on = 1e-9 * (hypot(a[0], a[1]) + hypot(b[0], b[1]));
    if (fabs(sa) <= on) sa = 0.0;
    if (fabs(sb) <= on) sb = 0.0;
    if ((sa >= 0.0) == (sb >= 0.0)) return 0.0;
    double f = sa / (sa - sb); /* where the segment meets the plane through the axis */
    double r = (a[0] + f * (b[0] - a[0])) * e_r[0] + (a[1] + f * (b[1] - a[1])) * e_r[1];
    if (!(r > 0.0)) return 0.0; /* the opposite half-plane */
    return sb >= 0.0 ? 1.0 : -1.0;
}

int uk_hoop_create(size_t n_bonds, const int32_t *pairs, const unsigned char *use, const double *rest,
                   size_t n_cuts, const double *angles_deg, uk_hoop **out)
{
    UK_CHECK(out && (n_bonds == 0 || (pairs && rest)) && (n_cuts == 0 || angles_deg), UK_ERR_INPUT,
             "uk_hoop_create: missing input");
    *out = NULL;
    int status = UK_OK;
    uk_hoop *h = calloc(1, sizeof *h);
    UK_CHECK(h, UK_ERR_NOMEM, "out of memory");
    h->n_cuts = n_cuts;
    double (*er)[2] = malloc((n_cuts ? n_cuts : 1) * sizeof *er);
    UK_CHECK_GOTO(er && (h->e_theta = malloc((n_cuts ? n_cuts : 1) * 2 * sizeof *h->e_theta)) &&
                      (h->start = calloc(n_cuts + 1, sizeof *h->start)),
                  UK_ERR_NOMEM, "out of memory");
    for (size_t c = 0; c < n_cuts; c++) {
        double th = angles_deg[c] * M_PI / 180.0;
        er[c][0] = cos(th);
        er[c][1] = sin(th);
        h->e_theta[2 * c] = -sin(th);
        h->e_theta[2 * c + 1] = cos(th);
    }
    size_t cap = 0; /* crossings: counted first, then stored */
    for (size_t c = 0; c < n_cuts; c++)
        for (size_t j = 0; j < n_bonds; j++)
            if (!use || use[j])
                cap += crossing(rest + 3 * pairs[2 * j], rest + 3 * pairs[2 * j + 1], er[c], h->e_theta + 2 * c) != 0.0;
    UK_CHECK_GOTO((h->pair = malloc((cap ? cap : 1) * 2 * sizeof *h->pair)) &&
                      (h->bond = malloc((cap ? cap : 1) * sizeof *h->bond)) &&
                      (h->sign = malloc((cap ? cap : 1) * sizeof *h->sign)),
                  UK_ERR_NOMEM, "out of memory");
    size_t k = 0;
    for (size_t c = 0; c < n_cuts; c++) {
        h->start[c] = k;
        for (size_t j = 0; j < n_bonds; j++) {
            if (use && !use[j]) continue;
            double s = crossing(rest + 3 * pairs[2 * j], rest + 3 * pairs[2 * j + 1], er[c], h->e_theta + 2 * c);
            if (s == 0.0) continue;
            h->pair[2 * k] = pairs[2 * j];
            h->pair[2 * k + 1] = pairs[2 * j + 1];
            h->bond[k] = j;
            h->sign[k++] = s;
        }
    }
    h->start[n_cuts] = k;
    *out = h;
    h = NULL;
cleanup:
    free(er);
    uk_hoop_destroy(&h);
    return status;
}

size_t uk_hoop_crossings(const uk_hoop *hoop, size_t c)
{
    return hoop && c < hoop->n_cuts ? hoop->start[c + 1] - hoop->start[c] : 0;
}

void uk_hoop_eval(const uk_hoop *hoop, const double *pos, const double *force, double *hoop_force)
{
    for (size_t c = 0; c < hoop->n_cuts; c++) {
        const double *et = hoop->e_theta + 2 * c;
        double sum = 0.0;
        for (size_t k = hoop->start[c]; k < hoop->start[c + 1]; k++) {
            const double *a = pos + 3 * hoop->pair[2 * k], *b = pos + 3 * hoop->pair[2 * k + 1];
            double d[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
            double len = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
            if (len > 0.0) sum += force[hoop->bond[k]] * (d[0] * et[0] + d[1] * et[1]) / len * hoop->sign[k];
        }
        hoop_force[c] = sum;
    }
}
