/* Tests of uk_roof: packing rule, parts, draft, validation (docs/packing.md). */
#include "uk_test_support.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "uk_error.h"
#include "uk_roof.h"
#include "uk_roof_pack.h"
#include "uk_scene.h"

#define PI 3.14159265358979323846

/* The seed's roof scene: cylinder W = 1 m, depth 0.5 m, r = 0.02 m,
 * 950 kg/m^3, 3 layers, square lattice; rim gap 0.01 m; water. */
static uk_scene *seed_scene(void)
{
    uk_scene *s = calloc(1, sizeof *s);
    assert_non_null(s);
    s->file = "test_roof.yaml";
    s->gravity = 9.81;
    s->tank.shape = UK_TANK_CYLINDER;
    s->tank.radius = 0.5;
    s->tank.liquid_depth = 0.5;
    s->tank.height = 1.0;
    s->liquid.density = 1000.0;
    s->roof.type = UK_ROOF_PLATE;
    s->roof.particle_radius = 0.02;
    s->roof.density = 950.0;
    s->roof.layers = 3;
    s->roof.lattice = UK_LATTICE_SQUARE;
    s->roof.rim_gap = 0.01;
    s->roof.pontoon_width = 0.1;
    return s;
}

/* Smallest distance between particle centres minus the sum of their radii
 * (O(n^2): n ~ 1500 here). */
static double min_gap(const uk_roof *roof)
{
    double g = INFINITY;
    for (size_t i = 0; i < roof->n; i++)
        for (size_t j = i + 1; j < roof->n; j++) {
            const double *a = roof->positions + 3 * i, *b = roof->positions + 3 * j;
            double d = sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) +
                            (a[2] - b[2]) * (a[2] - b[2]));
            double gap = d - roof->radii[i] - roof->radii[j];
            if (gap < g) g = gap;
        }
    return g;
}

/* Largest excess of a sphere beyond the footprint (<= 0 when all inside). */
static double max_outside(const uk_scene *s, const uk_roof *roof)
{
    double hx, hy, worst = -INFINITY;
    uk_roof_footprint(s, &hx, &hy);
    for (size_t i = 0; i < roof->n; i++) {
        const double *p = roof->positions + 3 * i;
        double r = roof->radii[i], e;
        if (s->tank.shape == UK_TANK_BOX)
            e = fmax(fabs(p[0]) + r - hx, fabs(p[1]) + r - hy);
        else
            e = hypot(p[0], p[1]) + r - hx;
        if (e > worst) worst = e;
    }
    return worst;
}

/* The draft from first principles: sum of particle masses / (rho_l * A). */
static void check_equilibrium(const uk_scene *s, const uk_roof *roof)
{
    double m = 0.0;
    for (size_t i = 0; i < roof->n; i++) m += 4.0 / 3.0 * PI * s->roof.density * pow(roof->radii[i], 3);
    double hx, hy;
    uk_roof_footprint(s, &hx, &hy);
    double area = s->tank.shape == UK_TANK_BOX ? 4.0 * hx * hy : PI * hx * hx;
    /* independent sums, same physics: agree to 0.1 % (the brief's tolerance;
     * they differ only by rounding, ~1e-15) */
    assert_true(uk_test_rel(roof->mass, m) < 1e-3);
    assert_true(uk_test_rel(roof->footprint_area, area) < 1e-3);
    /* weight = buoyancy: m g = rho_l g A d */
    double weight = m * s->gravity;
    double buoyancy = s->liquid.density * s->gravity * area * roof->draft;
    assert_true(uk_test_rel(buoyancy, weight) < 1e-3);
    /* bottom of layer 0 at z = -draft: lowest sphere bottom within 1e-12 m (rounding) */
    double zmin = INFINITY;
    for (size_t i = 0; i < roof->n; i++) zmin = fmin(zmin, roof->positions[3 * i + 2] - roof->radii[i]);
    assert_true(fabs(zmin + roof->draft) < 1e-12);
}

static void test_seed_plate(void **state)
{
    (void)state;
    uk_scene *s = seed_scene();
    uk_roof *roof = NULL;
    assert_int_equal(uk_roof_pack(s, &roof), UK_OK);
    assert_non_null(roof);
    assert_int_equal(roof->n_layers, 3);
    size_t n0 = uk_roof_count_layer(roof, 0);
    /* measured with the rule of docs/packing.md (the seed reports 1398) */
    assert_int_equal(n0, 437);
    assert_int_equal(roof->n, 3 * 437);
    assert_int_equal(uk_roof_count_layer(roof, 1), n0);
    assert_int_equal(uk_roof_count_layer(roof, 2), n0);
    assert_int_equal(uk_roof_count_layer(roof, 3), 0);
    for (size_t i = 0; i < roof->n; i++) {
        assert_int_equal(roof->part[i], UK_PART_DECK);
        assert_true(roof->radii[i] == 0.02);
    }
    /* neighbours touch (gap 0); no overlap beyond rounding of 1e-12 m */
    assert_true(min_gap(roof) >= -1e-12);
    assert_true(max_outside(s, roof) <= 1e-12);
    check_equilibrium(s, roof);
    /* layers stacked at 2r: layer l centre at -draft + r + 2 r l (1e-12 m rounding) */
    for (size_t i = 0; i < roof->n; i++)
        assert_true(fabs(roof->positions[3 * i + 2] - (-roof->draft + 0.02 + 0.04 * roof->layer[i])) < 1e-12);
    uk_roof_destroy(&roof);
    assert_null(roof);
    uk_roof_destroy(&roof); /* NULL accepted */
    free(s);
}

static void test_hex(void **state)
{
    (void)state;
    uk_scene *s = seed_scene();
    s->roof.lattice = UK_LATTICE_HEX;
    uk_roof *roof = NULL;
    assert_int_equal(uk_roof_pack(s, &roof), UK_OK);
    size_t n0 = uk_roof_count_layer(roof, 0);
    assert_int_equal(n0, 499); /* measured; denser than square (437) by about 2/sqrt(3) */
    assert_int_equal(uk_roof_count_layer(roof, 2), n0);
    assert_true(min_gap(roof) >= -1e-12);
    assert_true(max_outside(s, roof) <= 1e-12);
    check_equilibrium(s, roof);
    uk_roof_destroy(&roof);
    free(s);
}

static void test_box(void **state)
{
    (void)state;
    uk_scene *s = seed_scene();
    s->tank.shape = UK_TANK_BOX;
    s->tank.length = 1.0;
    s->tank.width = 0.5;
    uk_roof *roof = NULL;
    assert_int_equal(uk_roof_pack(s, &roof), UK_OK);
    double hx, hy;
    uk_roof_footprint(s, &hx, &hy);
    assert_true(fabs(hx - 0.49) < 1e-15 && fabs(hy - 0.24) < 1e-15);
    /* |x| <= 0.47: i in -11..11 (23); |y| <= 0.22: j in -5..5 (11) */
    assert_int_equal(uk_roof_count_layer(roof, 0), 23 * 11);
    assert_true(max_outside(s, roof) <= 1e-12);
    check_equilibrium(s, roof);
    uk_roof_destroy(&roof);
    free(s);
}

static size_t count_part(const uk_roof *roof, int layer, int part)
{
    size_t c = 0;
    for (size_t i = 0; i < roof->n; i++)
        if ((layer < 0 || roof->layer[i] == layer) && roof->part[i] == part) c++;
    return c;
}

static void test_single_deck(void **state)
{
    (void)state;
    uk_scene *s = seed_scene();
    s->roof.type = UK_ROOF_SINGLE_DECK;
    s->roof.layers = 3;
    s->roof.pontoon_width = 0.1;
    uk_roof *plate = NULL, *roof = NULL;
    uk_scene *p = seed_scene();
    assert_int_equal(uk_roof_pack(p, &plate), UK_OK);
    assert_int_equal(uk_roof_pack(s, &roof), UK_OK);
    size_t n0 = uk_roof_count_layer(roof, 0);
    assert_int_equal(n0, uk_roof_count_layer(plate, 0)); /* the deck spans the footprint */
    size_t ring = count_part(roof, 0, UK_PART_PONTOON);
    assert_true(ring > 0 && ring < n0);
    assert_int_equal(count_part(roof, 0, UK_PART_DECK), n0 - ring);
    for (int l = 1; l < 3; l++) {
        assert_int_equal(uk_roof_count_layer(roof, l), ring);
        assert_int_equal(count_part(roof, l, UK_PART_PONTOON), ring);
    }
    assert_int_equal(count_part(roof, -1, UK_PART_TOP_DECK), 0);
    /* every pontoon centre within pontoon_width of the rim, every deck centre inside it */
    for (size_t i = 0; i < roof->n; i++) {
        double d = 0.49 - hypot(roof->positions[3 * i], roof->positions[3 * i + 1]);
        if (roof->part[i] == UK_PART_PONTOON) assert_true(d < 0.1);
        else assert_true(d >= 0.1);
    }
    assert_true(min_gap(roof) >= -1e-12);
    check_equilibrium(s, roof);
    assert_true(roof->draft < plate->draft);
    uk_roof_destroy(&roof);
    uk_roof_destroy(&plate);
    free(s);
    free(p);
}

static void test_double_deck(void **state)
{
    (void)state;
    uk_scene *s = seed_scene();
    s->roof.type = UK_ROOF_DOUBLE_DECK;
    s->roof.layers = 4;
    s->roof.pontoon_width = 0.1;
    uk_roof *roof = NULL;
    assert_int_equal(uk_roof_pack(s, &roof), UK_OK);
    assert_int_equal(roof->n_layers, 4);
    size_t n0 = uk_roof_count_layer(roof, 0);
    size_t ring = count_part(roof, 0, UK_PART_PONTOON);
    assert_int_equal(n0, 437);
    assert_int_equal(uk_roof_count_layer(roof, 3), n0);
    assert_int_equal(count_part(roof, 0, UK_PART_DECK), n0 - ring);
    assert_int_equal(count_part(roof, 3, UK_PART_TOP_DECK), n0 - ring);
    assert_int_equal(count_part(roof, 3, UK_PART_PONTOON), ring);
    assert_int_equal(uk_roof_count_layer(roof, 1), ring);
    assert_int_equal(uk_roof_count_layer(roof, 2), ring);
    assert_int_equal(roof->n, 2 * n0 + 2 * ring);
    assert_true(min_gap(roof) >= -1e-12);
    check_equilibrium(s, roof);
    uk_roof_destroy(&roof);
    free(s);
}

static void test_no_roof(void **state)
{
    (void)state;
    uk_scene *s = seed_scene();
    s->roof.type = UK_ROOF_NONE;
    uk_roof *roof = (uk_roof *)s; /* any non-NULL value: must be reset */
    assert_int_equal(uk_roof_pack(s, &roof), UK_OK);
    assert_null(roof);
    free(s);
}

static void expect_error(uk_scene *s, const char *key, const char *words)
{
    uk_roof *roof = NULL;
    uk_error_clear();
    assert_int_equal(uk_roof_pack(s, &roof), UK_ERR_INPUT);
    assert_null(roof);
    const char *msg = uk_error_message();
    if (!strstr(msg, key) || !strstr(msg, words)) fail_msg("unexpected message: %s", msg);
}

static void test_errors(void **state)
{
    (void)state;
    uk_scene *s = seed_scene();
    s->roof.particle_radius = 0.5; /* r > footprint radius 0.49 m: not even the centre sphere fits */
    expect_error(s, "roof.particle_radius", "too large for the footprint");
    free(s);

    s = seed_scene();
    s->roof.density = 3000.0; /* 0.524 * 3 > 1: denser than the liquid even with pores */
    expect_error(s, "roof.density", "roof sinks");
    free(s);

    s = seed_scene();
    s->tank.liquid_depth = 0.05; /* the seed roof floats at a draft of 0.0553 m */
    expect_error(s, "roof.density", "tank bottom");
    free(s);

    s = seed_scene();
    s->tank.height = 0.55; /* wall top at z = 0.05 m; roof top at 0.12 - 0.0553 = 0.0647 m */
    expect_error(s, "roof.layers", "above the wall top");
    free(s);

    s = seed_scene();
    s->roof.rim_gap = 0.6;
    expect_error(s, "roof.rim_gap", "no roof footprint");
    free(s);

    s = seed_scene();
    s->roof.type = UK_ROOF_SINGLE_DECK;
    s->roof.pontoon_width = 0.0;
    expect_error(s, "roof.pontoon_width", "expected a width");
    free(s);

    s = seed_scene();
    s->tank.shape = UK_TANK_GEO;
    s->tank.radius = 0.0;
    expect_error(s, "tank.radius", "geo tank");
    free(s);
}

/* Through the scene loader: the seed scene packs to the measured count, and an
 * error names the scene file, line and column of the key. */
static void test_scene_file(void **state)
{
    (void)state;
    uk_scene *s = NULL;
    uk_roof *roof = NULL;
    assert_int_equal(uk_scene_load("scenes/seed-floating-roof.yaml", &s), UK_OK);
    assert_int_equal(uk_roof_pack(s, &roof), UK_OK);
    assert_int_equal(roof->n, 1311);
    check_equilibrium(s, roof);
    uk_roof_destroy(&roof);
    uk_scene_destroy(&s);

    const char *text = "tank:\n  shape: cylinder\n  radius: 0.5\n  liquid_depth: 0.5\n  height: 1.0\n"
                       "time:\n  end: 1.0\n"
                       "roof:\n  type: plate\n  particle_radius: 0.02\n  density: 3000.0\n  layers: 3\n";
    if (uk_scene_load_text(text, "heavy.yaml", ".", &s) != UK_OK) fail_msg("scene: %s", uk_error_message());
    assert_int_equal(uk_roof_pack(s, &roof), UK_ERR_INPUT);
    assert_null(roof);
    if (!strstr(uk_error_message(), "heavy.yaml:11:") || !strstr(uk_error_message(), "roof.density: roof sinks"))
        fail_msg("unexpected message: %s", uk_error_message());
    uk_scene_destroy(&s);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_seed_plate),  cmocka_unit_test(test_hex),
        cmocka_unit_test(test_box),         cmocka_unit_test(test_single_deck),
        cmocka_unit_test(test_double_deck), cmocka_unit_test(test_no_roof),
        cmocka_unit_test(test_errors),      cmocka_unit_test(test_scene_file),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
