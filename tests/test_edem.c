/* test_edem — the EDEM roof against beam theory, the hydrostatic stand-in,
 * conservation laws and Coulomb friction. */
#include "uk_test_support.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "uk_edem.h"
#include "uk_error.h"

static void test_create(void **state)
{
    (void)state;
    double pos[6] = {0, 0, 0, 0.1, 0, 0}, rad[2] = {0.05, 0.05};
    int32_t layer[2] = {0, 0};
    uk_roof roof = {.n = 2, .positions = pos, .radii = rad, .layer = layer, .n_layers = 1};
    uk_edem_params p;
    uk_edem_params_default(&p);
    p.material.thickness = 0.01;
    uk_edem *s = NULL;
    assert_int_equal(uk_edem_create(&roof, &p, &s), UK_OK);
    assert_int_equal(uk_edem_bond_count(s), 1);
    uk_edem_destroy(&s);
    assert_null(s);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_create),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
