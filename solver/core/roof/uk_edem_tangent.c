/* uk_edem — the roof linearised at its current state: tangent stiffness and
 * damping over the particles' displacements and rotations (docs/theory.md,
 * "The linear roof"). */
#include "uk_edem_impl.h"

#include <math.h>
#include <string.h>

#include "uk_error.h"
#include "uk_vec.h"

/* Local 12 x 12 matrix of a pore spring over (u_a, theta_a, u_b, theta_b):
 * the relative displacement of the contact point
 *   delta = u_b - u_a + a_a [n]x theta_a + a_b [n]x theta_b
 * (arms a_a n from a, -a_b n from b) loaded by S = k_n n n^T + k_s (I - n n^T),
 * plus the bending and twisting springs R = k_b (I - n n^T) + k_t n n^T on the
 * relative rotation theta_b - theta_a: B^T S B + [[0,0,0,0],[0,R,0,-R],...]. */
static void bond_matrix(const double n[3], double aa, double ab, double kn, double ks, double kb, double kt,
                        double out[12][12])
{
    double N[3][3] = {{0, -n[2], n[1]}, {n[2], 0, -n[0]}, {-n[1], n[0], 0}};
    double B[3][12];
    memset(B, 0, sizeof B);
    for (int r = 0; r < 3; r++) {
        B[r][r] = -1.0;
        B[r][6 + r] = 1.0;
        for (int c = 0; c < 3; c++) {
            B[r][3 + c] = aa * N[r][c];
            B[r][9 + c] = ab * N[r][c];
        }
    }
    double S[3][3], R[3][3];
    for (int r = 0; r < 3; r++)
        for (int c = 0; c < 3; c++) {
            const double nn = n[r] * n[c], id = r == c ? 1.0 : 0.0;
            S[r][c] = kn * nn + ks * (id - nn);
            R[r][c] = kb * (id - nn) + kt * nn;
        }
    double SB[3][12];
    for (int r = 0; r < 3; r++)
        for (int c = 0; c < 12; c++) SB[r][c] = S[r][0] * B[0][c] + S[r][1] * B[1][c] + S[r][2] * B[2][c];
    for (int p = 0; p < 12; p++)
        for (int q = 0; q < 12; q++) out[p][q] = B[0][p] * SB[0][q] + B[1][p] * SB[1][q] + B[2][p] * SB[2][q];
    for (int r = 0; r < 3; r++)
        for (int c = 0; c < 3; c++) {
            out[3 + r][3 + c] += R[r][c];
            out[9 + r][9 + c] += R[r][c];
            out[3 + r][9 + c] -= R[r][c];
            out[9 + r][3 + c] -= R[r][c];
        }
}

/* The upper triangle of a local matrix into the triplets. */
static int add_local(uk_triplets *t, const size_t g[12], double m[12][12])
{
    for (int p = 0; p < 12; p++)
        for (int q = 0; q < 12; q++)
            if (g[p] <= g[q]) UK_CALL(uk_triplets_add(t, g[p], g[q], m[p][q]));
    return UK_OK;
}

int uk_edem_tangent(const uk_edem *s, unsigned parts, uk_triplets *K, uk_triplets *C)
{
    const size_t n = s->n;
    UK_CHECK(K->n == 6 * n && (!C || C->n == 6 * n), UK_ERR_INPUT, "edem tangent: matrices of size %zu, need %zu",
             K->n, 6 * n);
    for (size_t i = 0; i < n; i++)
        UK_CHECK(!s->fix[i], UK_ERR_INPUT, "edem tangent: particle %zu is held (fixed particles are not linearised)",
                 i);
    double m[12][12];
    for (size_t bi = 0; (parts & UK_EDEM_TANGENT_SPRINGS) && bi < s->n_bonds; bi++) {
        const uk_edem_bond_t *b = &s->bonds[bi];
        if (s->bond_broken[bi]) continue;
        const size_t i = (size_t)b->a, j = (size_t)b->b;
        double d[3], nrm[3];
        for (int k = 0; k < 3; k++) d[k] = s->x[3 * j + k] - s->x[3 * i + k];
        const double dist = sqrt(uk_vec_dot(d, d));
        for (int k = 0; k < 3; k++) nrm[k] = d[k] / dist;
        const double ai = dist * s->r[i] / (s->r[i] + s->r[j]), aj = dist - ai;
        size_t g[12];
        for (int k = 0; k < 6; k++) {
            g[k] = 6 * i + (size_t)k;
            g[6 + k] = 6 * j + (size_t)k;
        }
        bond_matrix(nrm, ai, aj, b->kn, b->ks, b->kb, b->kt, m);
        /* the initial-stress stiffness of a pre-loaded spring: its force
         * N0 = k_n (d - d0) along n turns with the axis, (N0 / d)(I - n n^T)
         * on the relative displacement.  A column's pre-compression by the
         * weight above makes it negative: a tilted column's weight pushes it
         * further over (the floating roof's metacentric term, about 1.6 % of
         * a 3-layer plate's first coupled frequency) */
        const double g0 = b->kn * (dist - b->d0) / dist;
        for (int r = 0; r < 3; r++)
            for (int c = 0; c < 3; c++) {
                const double gk = g0 * ((r == c ? 1.0 : 0.0) - nrm[r] * nrm[c]);
                m[r][c] += gk;
                m[6 + r][6 + c] += gk;
                m[r][6 + c] -= gk;
                m[6 + r][c] -= gk;
            }
        UK_CALL(add_local(K, g, m));
        if (C) {
            bond_matrix(nrm, ai, aj, b->cn, b->cs, b->cb, b->ct, m);
            UK_CALL(add_local(C, g, m));
        }
    }
    /* buoyancy of the bottom particles: rho g A per metre of heave */
    for (size_t i = 0; i < n; i++) {
        if ((parts & UK_EDEM_TANGENT_BUOYANCY) && s->area_bottom[i] > 0 && s->rho_liquid > 0) {
            const double depth = s->level - (s->x[3 * i + 2] - s->r[i]);
            if (depth > 0 || s->linear_buoyancy)
                UK_CALL(uk_triplets_add(K, 6 * i + 2, 6 * i + 2, s->rho_liquid * s->gravity * s->area_bottom[i]));
        }
        if ((parts & UK_EDEM_TANGENT_SPRINGS) && C && s->mass_damping > 0)
            for (int k = 0; k < 6; k++)
                UK_CALL(uk_triplets_add(C, 6 * i + (size_t)k, 6 * i + (size_t)k,
                                        s->mass_damping * (k < 3 ? s->m[i] : s->I[i])));
    }
    /* the rim seal's radial spring and dashpot (its slider along the wall is
     * friction: left out of the linear roof) */
    for (size_t q = 0; (parts & UK_EDEM_TANGENT_SEAL) && !s->seal_detached && q < s->n_seal; q++) {
        const size_t i = (size_t)s->seal_particle[q];
        double e[3] = {0, 0, 0};
        if (s->seal_disk) {
            const double rho = hypot(s->x[3 * i], s->x[3 * i + 1]);
            if (!(rho > 0.0)) continue;
            e[0] = s->x[3 * i] / rho;
            e[1] = s->x[3 * i + 1] / rho;
        } else {
            memcpy(e, s->seal_dir + 3 * q, sizeof e);
        }
        for (int r = 0; r < 3; r++)
            for (int c = r; c < 3; c++) {
                UK_CALL(uk_triplets_add(K, 6 * i + (size_t)r, 6 * i + (size_t)c, s->seal_k[q] * e[r] * e[c]));
                if (C) UK_CALL(uk_triplets_add(C, 6 * i + (size_t)r, 6 * i + (size_t)c, s->seal_c[q] * e[r] * e[c]));
            }
    }
    return UK_OK;
}

const uk_edem_wall *uk_edem_walls(const uk_edem *s, int *count)
{
    *count = s->n_walls;
    return s->walls;
}

const double *uk_edem_torques(const uk_edem *s) { return s->t; }

void uk_edem_buoyancy_rate(const uk_edem *s, double *out)
{
    for (size_t i = 0; i < s->n; i++) {
        out[i] = 0.0;
        if (s->area_bottom[i] > 0 && s->rho_liquid > 0) {
            const double depth = s->level - (s->x[3 * i + 2] - s->r[i]);
            if (depth > 0 || s->linear_buoyancy) out[i] = s->rho_liquid * s->area_bottom[i] * depth;
        }
    }
}

int uk_edem_seal_normal(const uk_edem *s, size_t i, double e[3])
{
    e[0] = e[1] = e[2] = 0.0;
    const int32_t q = i < s->n ? s->seal_of[i] : -1;
    if (q < 0) return 0;
    if (!s->seal_disk) {
        memcpy(e, s->seal_dir + 3 * q, 3 * sizeof *e);
        return 1;
    }
    const double rho = hypot(s->x[3 * i], s->x[3 * i + 1]);
    if (!(rho > 0.0)) return 0;
    e[0] = s->x[3 * i] / rho;
    e[1] = s->x[3 * i + 1] / rho;
    return 1;
}

void uk_edem_bond_table(const uk_edem *s, int32_t *pairs, double *rest_length)
{
    for (size_t k = 0; k < s->n_bonds; k++) {
        pairs[2 * k] = s->bonds[k].a;
        pairs[2 * k + 1] = s->bonds[k].b;
        rest_length[k] = s->bonds[k].d0;
    }
}
