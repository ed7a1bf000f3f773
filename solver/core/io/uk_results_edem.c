/* uk_results_edem — the EDEM roof's pore springs for /roof/bonds (uk_results_edem.h). */
#include "uk_results_edem.h"

#include <math.h>
#include <stdint.h>
#include <stdlib.h>

#include "uk_error.h"
#include "uk_vec.h"

int uk_results_bonds_create(const uk_edem *sys, const uk_roof *roof, uk_h5io_bonds **out)
{
    UK_CHECK(out != NULL, UK_ERR_INPUT, "uk_results_bonds_create: no output pointer");
    *out = NULL;
    UK_CHECK(sys != NULL && roof != NULL, UK_ERR_INPUT, "uk_results_bonds_create: no roof");
    UK_CHECK(uk_edem_count(sys) == roof->n, UK_ERR_INPUT,
             "uk_results_bonds_create: the EDEM has %zu particles, the roof %zu", uk_edem_count(sys), roof->n);
    const size_t n = uk_edem_bond_count(sys);
    /* one block: the struct, then the lengths (aligned for double), then the pairs */
    uk_h5io_bonds *b = malloc(sizeof *b + n * sizeof(double) + 2 * n * sizeof(int32_t));
    UK_CHECK(b, UK_ERR_NOMEM, "out of memory");
    double *len = (double *)(b + 1);
    int32_t *pairs = (int32_t *)(len + n);
    for (size_t i = 0; i < n; i++) {
        size_t a, c;
        int status = uk_edem_bond(sys, i, &a, &c, NULL, NULL);
        if (status != UK_OK) {
            free(b);
            return status;
        }
        /* as uk_edem_create sets the reference length: |x_c - x_a| of the initial positions */
        double d[3];
        for (int k = 0; k < 3; k++) d[k] = roof->positions[3 * c + k] - roof->positions[3 * a + k];
        len[i] = sqrt(uk_vec_dot(d, d));
        pairs[2 * i] = (int32_t)a;
        pairs[2 * i + 1] = (int32_t)c;
    }
    *b = (uk_h5io_bonds){n, pairs, len};
    *out = b;
    return UK_OK;
}

void uk_results_bonds_destroy(uk_h5io_bonds **bonds)
{
    if (!bonds) return;
    free(*bonds);
    *bonds = NULL;
}
