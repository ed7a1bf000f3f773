/* Scene parsing and validation: example scenes load, every documented error
 * case gives a one-line message naming file:line:column and the key. */
#include "uk_test_support.h"

#include <dirent.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "uk_error.h"
#include "uk_scene.h"

static const char *base_scene =
    "tank:\n"
    "  shape: cylinder\n"
    "  radius: 0.5\n"
    "  liquid_depth: 0.6\n"
    "  height: 1.0\n"
    "time:\n"
    "  end: 1.0\n";

static void test_example_scenes_load(void **state)
{
    (void)state;
    DIR *d = opendir("scenes");
    assert_non_null(d);
    struct dirent *e;
    int n = 0;
    while ((e = readdir(d)) != NULL) {
        size_t len = strlen(e->d_name);
        if (len < 6 || strcmp(e->d_name + len - 5, ".yaml") != 0) continue;
        char path[512];
        snprintf(path, sizeof path, "scenes/%s", e->d_name);
        uk_scene *s = NULL;
        int st = uk_scene_load(path, &s);
        if (st != UK_OK) fail_msg("%s: %s", path, uk_error_message());
        uk_scene_destroy(&s);
        assert_null(s);
        n++;
    }
    closedir(d);
    assert_true(n >= 2);
}

static void test_seed_validation_values(void **state)
{
    (void)state;
    uk_scene *s = NULL;
    assert_int_equal(uk_scene_load("scenes/seed-validation.yaml", &s), UK_OK);
    assert_int_equal(s->tank.shape, UK_TANK_CYLINDER);
    assert_true(s->tank.radius == 0.5 && s->tank.liquid_depth == 0.6 && s->tank.height == 1.0);
    assert_true(s->liquid.density == 1000.0 && s->liquid.damping == 0.0);
    assert_true(s->mesh.size == 0.06 && s->mesh.surface_size == 0.03);
    assert_int_equal(s->excitation.type, UK_EXCITE_SINE);
    assert_true(s->excitation.axis[0] == 1.0 && s->excitation.axis[1] == 0.0 && s->excitation.axis[2] == 0.0);
    assert_true(s->excitation.amplitude == 0.050522 && s->excitation.frequency == 0.875);
    assert_int_equal(s->free_surface, UK_SURFACE_LINEAR);
    assert_true(s->time.end == 10.0 && s->time.step == 0.01 && s->output.interval == 0.02);
    assert_int_equal(s->output.n_probes, 2);
    assert_string_equal(s->output.probes[1].name, "left");
    assert_true(s->output.probes[1].x == -0.5);
    assert_int_equal(s->roof.type, UK_ROOF_NONE);
    assert_true(s->gravity == 9.81);
    assert_non_null(strstr(s->text, "seed-validation"));
    const uk_scene_location *w = uk_scene_where(s, "tank.radius");
    assert_non_null(w);
    assert_int_equal(w->line, 4);
    assert_int_equal(w->column, 11);
    uk_scene_destroy(&s);
}

static void test_defaults(void **state)
{
    (void)state;
    uk_scene *s = NULL;
    assert_int_equal(uk_scene_load_text(base_scene, "mem.yaml", ".", &s), UK_OK);
    assert_true(s->liquid.density == 1000.0);
    assert_true(fabs(s->mesh.size - 0.5 / 8.0) < 1e-15);
    assert_true(s->mesh.surface_size == s->mesh.size); /* surface size defaults to size */
    assert_true(s->mesh.gap_size == s->mesh.surface_size); /* and the rim gap's to the surface's */
    assert_int_equal(s->excitation.type, UK_EXCITE_NONE);
    assert_int_equal(s->fluid, UK_FLUID_BEM);
    assert_int_equal(s->coupling, UK_COUPLING_IMPLICIT);
    assert_true(s->output.interval > 0.0);
    uk_scene_destroy(&s);
}

static void test_roof_defaults(void **state)
{
    (void)state;
    char text[2048];
    snprintf(text, sizeof text, "%sroof: {type: plate, particle_radius: 0.02, density: 950, friction: 0.5}\n", base_scene);
    uk_scene *s = NULL;
    assert_int_equal(uk_scene_load_text(text, "mem.yaml", ".", &s), UK_OK);
    assert_int_equal(s->roof.type, UK_ROOF_PLATE);
    assert_int_equal(s->roof.layers, 1);
    assert_true(s->roof.friction == 0.5 && s->roof.contact_damping_ratio == 0.2 && s->roof.damping_ratio == 0.0);
    assert_true(s->roof.material.young == 2.06e11 && s->roof.material.poisson == 0.3);
    uk_scene_destroy(&s);
    snprintf(text, sizeof text, "%sroof: {type: plate, particle_radius: 0.02, density: 950, friction: -1}\n", base_scene);
    assert_int_equal(uk_scene_load_text(text, "mem.yaml", ".", &s), UK_ERR_INPUT);
    assert_non_null(strstr(uk_error_message(), "roof.friction: expected a non-negative Coulomb friction coefficient, got -1"));
}

/* roof.seal: values, defaults, no seal without the key, and the errors
 * (bad numbers, a missing stiffness, no rim gap) naming file:line:column. */
static const char *seal_roof = "roof:\n"
                               "  type: plate\n"
                               "  particle_radius: 0.02\n"
                               "  density: 950\n"
                               "  rim_gap: %s\n"
                               "  seal: %s\n";

static int seal_load(const char *rim_gap, const char *seal, uk_scene **s)
{
    char text[2048], roof[512];
    snprintf(roof, sizeof roof, seal_roof, rim_gap, seal);
    snprintf(text, sizeof text, "%s%s", base_scene, roof);
    return uk_scene_load_text(text, "bad.yaml", ".", s);
}

static void seal_error(const char *rim_gap, const char *seal, const char *expected)
{
    uk_scene *s = NULL;
    assert_int_equal(seal_load(rim_gap, seal, &s), UK_ERR_INPUT);
    assert_null(s);
    const char *msg = uk_error_message();
    if (!strstr(msg, expected)) fail_msg("message \"%s\" lacks \"%s\"", msg, expected);
    assert_null(strchr(msg, '\n'));
}

static void test_roof_seal(void **state)
{
    (void)state;
    uk_scene *s = NULL;
    assert_int_equal(seal_load("0.02", "{stiffness: 1.0e4, damping: 50, friction: 0.3}", &s), UK_OK);
    assert_true(s->roof.seal.on == 1);
    assert_true(s->roof.seal.stiffness == 1e4 && s->roof.seal.damping == 50.0 && s->roof.seal.friction == 0.3);
    uk_scene_destroy(&s);
    assert_int_equal(seal_load("0.02", "{stiffness: 2000}", &s), UK_OK);
    assert_true(s->roof.seal.on == 1 && s->roof.seal.stiffness == 2000.0);
    assert_true(s->roof.seal.damping == 0.0 && s->roof.seal.friction == 0.0); /* documented defaults */
    uk_scene_destroy(&s);
    char text[2048];
    snprintf(text, sizeof text, "%sroof: {type: plate, particle_radius: 0.02, density: 950, rim_gap: 0.02}\n", base_scene);
    assert_int_equal(uk_scene_load_text(text, "mem.yaml", ".", &s), UK_OK);
    assert_true(s->roof.seal.on == 0); /* no key, no seal */
    uk_scene_destroy(&s);

    /* the values sit on line 13: "  seal: {stiffness: " is 20 characters */
    seal_error("0.02", "{stiffness: -5}",
               "bad.yaml:13:21: roof.seal.stiffness: expected a positive stiffness in N/m^2 (per metre of rim), got -5");
    seal_error("0.02", "{stiffness: 0}", "bad.yaml:13:21: roof.seal.stiffness: expected a positive stiffness");
    seal_error("0.02", "{stiffness: stiff}",
               "bad.yaml:13:21: roof.seal.stiffness: expected a positive stiffness in N/m^2 (per metre of rim), got \"stiff\"");
    seal_error("0.02", "{stiffness: 1e4, damping: -50}",
               "bad.yaml:13:35: roof.seal.damping: expected a non-negative damping in N s/m^2 (per metre of rim), got -50");
    seal_error("0.02", "{stiffness: 1e4, friction: lots}",
               "bad.yaml:13:36: roof.seal.friction: expected a non-negative Coulomb friction coefficient, got \"lots\"");
    seal_error("0.02", "{damping: 50}", "bad.yaml:13:3: roof.seal.stiffness: missing (expected a positive stiffness");
    seal_error("0.02", "{stiffness: 1e4, preload: 3}", "bad.yaml:13:35: roof.seal.preload: unknown key");
    seal_error("0.02", "soft", "bad.yaml:13:9: roof.seal: expected a section {stiffness, damping, friction}");
    seal_error("0", "{stiffness: 1e4}",
               "bad.yaml:13:3: roof.seal: needs a rim gap for the seal to fill: expected roof.rim_gap > 0 m, got 0");
}

static void test_axis_vector(void **state)
{
    (void)state;
    char text[2048];
    snprintf(text, sizeof text, "%sexcitation:\n  type: sine\n  axis: [1, 0, 0.5]\n  amplitude: 1\n  frequency: 1\n",
             base_scene);
    uk_scene *s = NULL;
    assert_int_equal(uk_scene_load_text(text, "mem.yaml", ".", &s), UK_OK);
    assert_true(s->excitation.axis[0] == 1.0 && s->excitation.axis[2] == 0.5);
    uk_scene_destroy(&s);
}

/* Load `text` expecting failure with a message containing `expected`. */
static void expect_error(const char *text, const char *expected)
{
    uk_scene *s = NULL;
    int st = uk_scene_load_text(text, "bad.yaml", ".", &s);
    assert_int_not_equal(st, UK_OK);
    assert_null(s);
    const char *msg = uk_error_message();
    if (!strstr(msg, expected)) fail_msg("message \"%s\" lacks \"%s\"", msg, expected);
    assert_null(strchr(msg, '\n')); /* one line */
}

static void test_wrong_type(void **state)
{
    (void)state;
    expect_error("tank:\n  shape: cylinder\n  radius: abc\n  liquid_depth: 0.6\n  height: 1\ntime: {end: 1}\n",
                 "bad.yaml:3:11: tank.radius: expected a positive length in m, got \"abc\"");
    expect_error("tank:\n  shape: cyl\n  radius: 1\n  liquid_depth: 0.6\n  height: 1\ntime: {end: 1}\n",
                 "bad.yaml:2:10: tank.shape: expected one of cylinder, box, geo, got \"cyl\"");
    expect_error("tank: 3\ntime: {end: 1}\n", "bad.yaml:1:7: tank: expected a section");
    char text[2048];
    snprintf(text, sizeof text, "%soutput:\n  probes:\n    - {name: a, x: 0.1, y: oops}\n", base_scene);
    expect_error(text, "bad.yaml:10:28: output.probes[0].y: expected a coordinate in m, got \"oops\"");
    snprintf(text, sizeof text, "%soutput:\n  precision: double\n", base_scene);
    expect_error(text, "bad.yaml:9:14: output.precision: expected one of float64, float32, got \"double\"");
}

/* output.precision: float64 unless float32 is asked for. */
static void test_output_precision(void **state)
{
    (void)state;
    char text[2048];
    const char *given[3] = {"", "output:\n  precision: float32\n", "output:\n  precision: float64\n"};
    const uk_precision want[3] = {UK_PRECISION_FLOAT64, UK_PRECISION_FLOAT32, UK_PRECISION_FLOAT64};
    for (int i = 0; i < 3; i++) {
        snprintf(text, sizeof text, "%s%s", base_scene, given[i]);
        uk_scene *s = NULL;
        if (uk_scene_load_text(text, "p.yaml", ".", &s) != UK_OK) fail_msg("%s", uk_error_message());
        assert_int_equal(s->output.precision, want[i]);
        uk_scene_destroy(&s);
    }
}

static void test_unknown_key(void **state)
{
    (void)state;
    expect_error("tank:\n  shape: cylinder\n  radius: 0.5\n  depth: 0.6\n  liquid_depth: 0.6\n  height: 1\ntime: {end: 1}\n",
                 "bad.yaml:4:10: tank.depth: unknown key");
    char text[2048];
    snprintf(text, sizeof text, "%scolour: blue\n", base_scene);
    expect_error(text, "bad.yaml:8:9: colour: unknown key");
}

static void test_missing_key(void **state)
{
    (void)state;
    expect_error("tank:\n  shape: cylinder\n  radius: 0.5\n  height: 1\ntime: {end: 1}\n",
                 "tank.liquid_depth: missing required key (expected a positive length in m)");
    expect_error("tank:\n  shape: cylinder\n  liquid_depth: 0.6\n  height: 1\ntime: {end: 1}\n",
                 "bad.yaml:1:1: tank.radius: missing");
    expect_error("tank:\n  shape: cylinder\n  radius: 0.5\n  liquid_depth: 0.6\n  height: 1\n",
                 "time: missing required key");
}

static void test_out_of_range(void **state)
{
    (void)state;
    expect_error("tank:\n  shape: cylinder\n  radius: -0.5\n  liquid_depth: 0.6\n  height: 1\ntime: {end: 1}\n",
                 "bad.yaml:3:11: tank.radius: expected a positive length in m, got -0.5");
    char text[2048];
    snprintf(text, sizeof text, "%sliquid:\n  damping: -1\n", base_scene);
    expect_error(text, "bad.yaml:9:12: liquid.damping: expected a non-negative damping rate in 1/s, got -1");
    snprintf(text, sizeof text, "%sexcitation:\n  type: sine\n  amplitude: 1\n  frequency: 0\n", base_scene);
    expect_error(text, "excitation.frequency: expected a positive frequency in Hz, got 0");
    snprintf(text, sizeof text, "%smesh:\n  gap_size: 0\n", base_scene);
    expect_error(text, "bad.yaml:9:13: mesh.gap_size: expected a positive length in m, got 0");
}

static void test_inconsistent_geometry(void **state)
{
    (void)state;
    expect_error("tank:\n  shape: cylinder\n  radius: 0.5\n  liquid_depth: 1.2\n  height: 1\ntime: {end: 1}\n",
                 "bad.yaml:4:17: tank.liquid_depth: the liquid (1.2 m deep) does not fit under the wall height 1 m");
    char text[2048];
    snprintf(text, sizeof text, "%sroof:\n  type: plate\n  particle_radius: 0.02\n  density: 950\n  rim_gap: 0.49\n",
             base_scene);
    expect_error(text, "roof.rim_gap: the roof does not fit");
    expect_error(text, "expected a gap from 0 to 0.46 m");
    /* a particle wider than the tank is the radius's fault, not the gap's */
    snprintf(text, sizeof text, "%sroof:\n  type: plate\n  particle_radius: 0.6\n  density: 950\n  rim_gap: 0.01\n",
             base_scene);
    expect_error(text, "bad.yaml:10:20: roof.particle_radius: 0.6 m is too large for the tank (half size 0.5 m): "
                 "expected a positive length up to 0.245 m");
    snprintf(text, sizeof text, "%sroof:\n  type: single-deck\n  particle_radius: 0.15\n  density: 300\n"
             "  rim_gap: 0.01\n", base_scene);
    expect_error(text, "bad.yaml:10:20: roof.particle_radius: 0.15 m leaves no room for a pontoon ring");
    snprintf(text, sizeof text, "%soutput:\n  probes:\n    - {name: far, x: 0.9, y: 0}\n", base_scene);
    expect_error(text, "output.probes[0]: the point (0.9, 0) m lies outside the tank");
    snprintf(text, sizeof text, "%smesh:\n  size: 0.9\n", base_scene);
    expect_error(text, "mesh.size: 0.9 m is too coarse");
    snprintf(text, sizeof text, "%smesh:\n  gap_size: 0.01\nroof:\n  type: plate\n  particle_radius: 0.02\n"
             "  density: 300\n  rim_gap: 0\n", base_scene);
    expect_error(text, "bad.yaml:9:13: mesh.gap_size: needs a rim gap to refine, but roof.rim_gap is 0");
}

/* output.interval against the step the scene gives: a whole number of steps,
 * or an error naming both values and the nearest intervals (unless
 * output.round: nearest); floating-point multiples like 0.3 / 0.1 pass. */
static void test_output_interval(void **state)
{
    (void)state;
    const char *fmt = "tank: {shape: cylinder, radius: 0.5, liquid_depth: 0.6, height: 1}\n"
                      "time: {end: 1, step: %s}\noutput: {interval: %s%s}\n";
    char text[1024];
    snprintf(text, sizeof text, fmt, "0.01", "0.025", "");
    expect_error(text, "bad.yaml:3:20: output.interval: 0.025 s is not a whole number of steps (time.step = 0.01 s, "
                 "2.5 steps); expected a multiple of the step: the nearest are 0.02 s (2 steps) and 0.03 s (3 steps), "
                 "or output.round: nearest");
    snprintf(text, sizeof text, fmt, "0.01", "0.005", "");
    expect_error(text, "output.interval: 0.005 s is shorter than one step (time.step = 0.01 s)");
    snprintf(text, sizeof text, fmt, "0.01", "0.025", ", round: sometimes");
    expect_error(text, "output.round: expected one of exact, nearest");
    const char *fine[][3] = {{"0.01", "0.025", ", round: nearest"}, {"0.1", "0.3", ""}, {"0.01", "0.02", ""},
                             {"0.05", "0.25", ""}, {"0.01", "0.01", ""}};
    for (size_t k = 0; k < sizeof fine / sizeof fine[0]; k++) {
        snprintf(text, sizeof text, fmt, fine[k][0], fine[k][1], fine[k][2]);
        uk_scene *s = NULL;
        if (uk_scene_load_text(text, "ok.yaml", ".", &s) != UK_OK) fail_msg("%s: %s", text, uk_error_message());
        size_t every = 0;
        assert_int_equal(uk_scene_output_every(s, s->time.step, "time.step", &every), UK_OK);
        assert_int_equal(every, k == 0 ? 3 : (size_t)lround(s->output.interval / s->time.step));
        uk_scene_destroy(&s);
    }
}

static void test_missing_geo_file(void **state)
{
    (void)state;
    expect_error("tank:\n  shape: geo\n  geo: no/such/tank.geo\n  liquid_depth: 0.6\n  height: 1\ntime: {end: 1}\n",
                 "bad.yaml:3:8: tank.geo: expected the path of a gmsh .geo file, but \"no/such/tank.geo\" does not exist");
}

static void test_malformed_yaml(void **state)
{
    (void)state;
    expect_error("tank:\n  shape: [cylinder\n  radius: 0.5\n", "bad.yaml:");
    expect_error("tank:\n  shape: [cylinder\n  radius: 0.5\n", "malformed YAML");
    expect_error("tank:\n  shape: cylinder\n   radius: 0.5\n", "malformed YAML");
    expect_error("", "the scene is empty");
}

static void test_duplicate_key(void **state)
{
    (void)state;
    expect_error("tank:\n  shape: cylinder\n  radius: 0.5\n  radius: 0.6\n  liquid_depth: 0.6\n  height: 1\ntime: {end: 1}\n",
                 "tank.radius: key given twice");
}

static void test_missing_file(void **state)
{
    (void)state;
    uk_scene *s = NULL;
    assert_int_equal(uk_scene_load("scenes/does-not-exist.yaml", &s), UK_ERR_IO);
    assert_non_null(strstr(uk_error_message(), "scenes/does-not-exist.yaml: cannot open the scene"));
}

static void test_relative_paths(void **state)
{
    (void)state;
    char *dir = uk_test_tmpdir();
    free(uk_test_write_file(dir, "accel.csv", "0 0\n1 1\n"));
    char *path = uk_test_write_file(dir, "s.yaml",
                                    "tank: {shape: box, length: 1, width: 0.5, liquid_depth: 0.3, height: 0.6}\n"
                                    "excitation: {type: table, axis: y, file: accel.csv}\n"
                                    "time: {end: 1, step: 0.01}\n");
    uk_scene *s = NULL;
    int st = uk_scene_load(path, &s);
    if (st) fail_msg("%s", uk_error_message());
    assert_non_null(strstr(s->excitation.file, "/accel.csv"));
    assert_true(s->excitation.axis[1] == 1.0 && s->excitation.axis[0] == 0.0);
    uk_scene_destroy(&s);
    free(path);
    char cmd[4200];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    assert_int_equal(uk_test_run(cmd, NULL), 0);
    free(dir);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_example_scenes_load), cmocka_unit_test(test_seed_validation_values),
        cmocka_unit_test(test_defaults),            cmocka_unit_test(test_axis_vector),
        cmocka_unit_test(test_roof_defaults),       cmocka_unit_test(test_roof_seal),
        cmocka_unit_test(test_wrong_type),
        cmocka_unit_test(test_output_precision),          cmocka_unit_test(test_unknown_key),
        cmocka_unit_test(test_missing_key),         cmocka_unit_test(test_out_of_range),
        cmocka_unit_test(test_inconsistent_geometry), cmocka_unit_test(test_output_interval),
        cmocka_unit_test(test_missing_geo_file),
        cmocka_unit_test(test_malformed_yaml),      cmocka_unit_test(test_duplicate_key),
        cmocka_unit_test(test_missing_file),        cmocka_unit_test(test_relative_paths),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
