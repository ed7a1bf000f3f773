/* uk_edem — the cell hash and what is found with it: the pore springs at
 * creation, the top particles (loaded by deck pressure), and the
 * element-spring candidate list rebuilt during the run (no allocation). */
#include "uk_edem_impl.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "uk_error.h"
#include "uk_vec.h"

/* Bucket of integer cell (cx, cy, cz); n_hash is a power of 2. */
static size_t hash_cell(int64_t cx, int64_t cy, int64_t cz, size_t n_hash)
{
    uint64_t h = (uint64_t)cx * 73856093u ^ (uint64_t)cy * 19349663u ^ (uint64_t)cz * 83492791u;
    h ^= h >> 29;
    return (size_t)(h & (uint64_t)(n_hash - 1));
}

/* Fill head/next/cell for cells of size h (no allocation). */
static void hash_build(struct uk_edem *s, double h)
{
    for (size_t k = 0; k < s->n_hash; k++) s->head[k] = -1;
    for (size_t i = 0; i < s->n; i++) {
        int64_t *c = s->cell + 3 * i;
        for (int d = 0; d < 3; d++) c[d] = (int64_t)floor(s->x[3 * i + d] / h);
        size_t k = hash_cell(c[0], c[1], c[2], s->n_hash);
        s->next[i] = s->head[k];
        s->head[k] = (int64_t)i;
    }
}

/* ---- pore springs ---- */

int uk_edem_impl_find_bonds(uk_edem *s, double gap)
{
    int status = UK_OK;
    const size_t n = s->n;
    uk_edem_bond_t *bl = NULL;
    size_t *fill = NULL;
    const double h = 2.0 * s->r_max + gap;
    hash_build(s, h);
    size_t cap = 8 * n, nb = 0;
    UK_CHECK_GOTO((bl = calloc(cap > 0 ? cap : 1u, sizeof *bl)) != NULL, UK_ERR_NOMEM, "edem: out of memory");
    for (size_t i = 0; i < n; i++) {
        const int64_t *ci = s->cell + 3 * i;
        for (int dx = -1; dx <= 1; dx++)
            for (int dy = -1; dy <= 1; dy++)
                for (int dz = -1; dz <= 1; dz++) {
                    const int64_t cx = ci[0] + dx, cy = ci[1] + dy, cz = ci[2] + dz;
                    for (int64_t j = s->head[hash_cell(cx, cy, cz, s->n_hash)]; j >= 0; j = s->next[j]) {
                        if ((size_t)j <= i) continue;
                        const int64_t *cj = s->cell + 3 * j;
                        if (cj[0] != cx || cj[1] != cy || cj[2] != cz) continue;
                        double d[3];
                        for (int k = 0; k < 3; k++) d[k] = s->x[3 * j + k] - s->x[3 * i + k];
                        const double dist = sqrt(uk_vec_dot(d, d));
                        if (dist > s->r[i] + s->r[j] + gap) continue;
                        UK_CHECK_GOTO(dist > 0.5 * (s->r[i] + s->r[j]), UK_ERR_INPUT,
                                      "edem: particles %zu and %zu overlap by more than half their radii "
                                      "(distance %g m)", i, (size_t)j, dist);
                        if (nb == cap) {
                            cap *= 2;
                            uk_edem_bond_t *nbl = realloc(bl, cap * sizeof *bl);
                            UK_CHECK_GOTO(nbl, UK_ERR_NOMEM, "edem: out of memory");
                            bl = nbl;
                        }
                        memset(&bl[nb], 0, sizeof bl[nb]);
                        bl[nb].a = (int32_t)i;
                        bl[nb].b = (int32_t)j;
                        bl[nb].d0 = dist;
                        nb++;
                    }
                }
    }
    s->bonds = bl;
    bl = NULL;
    s->n_bonds = nb;

    /* CSR of the bonds of each particle */
    UK_CHECK_GOTO((s->adj_start = calloc(n + 1, sizeof *s->adj_start)) != NULL, UK_ERR_NOMEM, "edem: out of memory");
    UK_CHECK_GOTO((s->adj = calloc(nb > 0 ? 2 * nb : 1u, sizeof *s->adj)) != NULL, UK_ERR_NOMEM,
                  "edem: out of memory");
    UK_CHECK_GOTO(nb < ((size_t)1 << 31), UK_ERR_INPUT, "edem: %zu pore springs, at most 2^31 - 1 supported", nb);
    UK_CHECK_GOTO((s->adj_ref = calloc(nb > 0 ? 2 * nb : 1u, sizeof *s->adj_ref)) != NULL, UK_ERR_NOMEM,
                  "edem: out of memory");
    UK_CHECK_GOTO((fill = calloc(n > 0 ? n : 1u, sizeof *fill)) != NULL, UK_ERR_NOMEM, "edem: out of memory");
    for (size_t b = 0; b < s->n_bonds; b++) {
        s->adj_start[s->bonds[b].a + 1]++;
        s->adj_start[s->bonds[b].b + 1]++;
    }
    for (size_t i = 0; i < n; i++) s->adj_start[i + 1] += s->adj_start[i];
    for (size_t b = 0; b < s->n_bonds; b++) {
        const size_t a = (size_t)s->bonds[b].a, c = (size_t)s->bonds[b].b;
        s->adj_ref[s->adj_start[a] + fill[a]] = (uint32_t)(2 * b + 1);
        s->adj[s->adj_start[a] + fill[a]++] = b;
        s->adj_ref[s->adj_start[c] + fill[c]] = (uint32_t)(2 * b);
        s->adj[s->adj_start[c] + fill[c]++] = b;
    }
cleanup:
    free(bl);
    free(fill);
    return status;
}

/* ---- top particles ---- */

void uk_edem_impl_top_particles(uk_edem *s, uint8_t *top)
{
    const size_t n = s->n;
    /* columns of cells in the plane: cz = 0 for every particle */
    const double h = 2.0 * s->r_max;
    for (size_t k = 0; k < s->n_hash; k++) s->head[k] = -1;
    for (size_t i = 0; i < n; i++) {
        int64_t *c = s->cell + 3 * i;
        c[0] = (int64_t)floor(s->x[3 * i] / h);
        c[1] = (int64_t)floor(s->x[3 * i + 1] / h);
        c[2] = 0;
        const size_t k = hash_cell(c[0], c[1], 0, s->n_hash);
        s->next[i] = s->head[k];
        s->head[k] = (int64_t)i;
    }
    for (size_t i = 0; i < n; i++) {
        top[i] = 1;
        const int64_t *ci = s->cell + 3 * i;
        for (int dx = -1; dx <= 1 && top[i]; dx++)
            for (int dy = -1; dy <= 1 && top[i]; dy++)
                for (int64_t j = s->head[hash_cell(ci[0] + dx, ci[1] + dy, 0, s->n_hash)]; j >= 0; j = s->next[j]) {
                    const double ex = s->x[3 * j] - s->x[3 * i], ey = s->x[3 * j + 1] - s->x[3 * i + 1];
                    if ((size_t)j != i && ex * ex + ey * ey < 0.25 * s->r[i] * s->r[i] &&
                        s->x[3 * j + 2] > s->x[3 * i + 2]) {
                        top[i] = 0;
                        break;
                    }
                }
    }
}

/* ---- element-spring candidates ---- */

static int bonded(const uk_edem *s, size_t i, size_t j)
{
    for (size_t q = s->adj_start[i]; q < s->adj_start[i + 1]; q++) {
        const uk_edem_bond_t *b = &s->bonds[s->adj[q]];
        if (!s->bond_broken[s->adj[q]] && ((size_t)b->a == j || (size_t)b->b == j)) return 1;
    }
    return 0;
}

int uk_edem_impl_neighbours(uk_edem *s)
{
    uk_edem_pair_t *tp = s->pairs_old;
    s->pairs_old = s->pairs;
    s->pairs = tp;
    size_t *ts = s->pair_start_old;
    s->pair_start_old = s->pair_start;
    s->pair_start = ts;
    s->n_pairs_old = s->n_pairs;

    /* cell indices are integers: a particle thrown far away (an unstable run)
     * must stop the run here, not overflow them */
    const double far = 1e12 * s->cell_size;
    for (size_t i = 0; i < s->n; i++) {
        const double *xi = &s->x[3 * i];
        if (!(fabs(xi[0]) < far && fabs(xi[1]) < far && fabs(xi[2]) < far))
            return UK_ERROR(UK_ERR_NUMERIC,
                            "edem: roof particle %zu left the domain (at %g, %g, %g m, t = %g s): the roof motion "
                            "became unstable (time step too large, or coupling: explicit with a light roof?)",
                            i, xi[0], xi[1], xi[2], s->time);
    }
    hash_build(s, s->cell_size);
    size_t np = 0;
    for (size_t i = 0; i < s->n; i++) {
        s->pair_start[i] = np;
        const int64_t *ci = s->cell + 3 * i;
        for (int dx = -1; dx <= 1; dx++)
            for (int dy = -1; dy <= 1; dy++)
                for (int dz = -1; dz <= 1; dz++) {
                    const int64_t cx = ci[0] + dx, cy = ci[1] + dy, cz = ci[2] + dz;
                    for (int64_t jj = s->head[hash_cell(cx, cy, cz, s->n_hash)]; jj >= 0; jj = s->next[jj]) {
                        const size_t j = (size_t)jj;
                        if (j <= i) continue;
                        const int64_t *cj = s->cell + 3 * j;
                        if (cj[0] != cx || cj[1] != cy || cj[2] != cz) continue;
                        double d[3];
                        for (int k = 0; k < 3; k++) d[k] = s->x[3 * j + k] - s->x[3 * i + k];
                        const double reach = s->r[i] + s->r[j] + s->skin;
                        if (uk_vec_dot(d, d) > reach * reach) continue;
                        if (bonded(s, i, j)) continue;
                        if (np == s->cap_pairs)
                            return UK_ERROR(UK_ERR_NUMERIC,
                                            "edem: more than %zu element-spring candidates (%zu per particle); "
                                            "raise edem max_contacts or check for a collapsed packing",
                                            s->cap_pairs, s->cap_pairs / s->n);
                        uk_edem_pair_t *p = &s->pairs[np++];
                        p->a = (int32_t)i;
                        p->b = (int32_t)j;
                        p->touching = 0;
                        p->fs[0] = p->fs[1] = p->fs[2] = 0;
                        for (size_t q = s->pair_start_old[i]; q < s->pair_start_old[i + 1]; q++)
                            if ((size_t)s->pairs_old[q].b == j) {
                                p->touching = s->pairs_old[q].touching;
                                memcpy(p->fs, s->pairs_old[q].fs, sizeof p->fs);
                                break;
                            }
                    }
                }
    }
    s->pair_start[s->n] = np;
    s->n_pairs = np;
    memcpy(s->x_build, s->x, 3 * s->n * sizeof(double));
    uk_edem_impl_walls_near(s);
    s->need_rebuild = 0;
    return UK_OK;
}
