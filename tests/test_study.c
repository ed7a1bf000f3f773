/* uk_study: key-path editing of the base scene (a value, a mapping, [*] over
 * a list, ~ removing a key, file paths made absolute), the product and zip of
 * axes, case names (automatic, patterns, safe, unique) and the study file's
 * one-line errors naming the file, line and key. */
#include "uk_test_support.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "uk_error.h"
#include "uk_scene.h"
#include "uk_study.h"

static const char *base_scene =
    "tank:\n"
    "  shape: cylinder\n"
    "  radius: 1.0\n"
    "  liquid_depth: 0.5\n"
    "  height: 1.0\n"
    "excitation:\n"
    "  type: record\n"
    "  components:\n"
    "    - {axis: x, file: rec.csv, format: table, scale: 1.0}\n"
    "    - {axis: y, file: rec.csv, format: table, scale: 1.0}\n"
    "time:\n"
    "  end: 1.0\n"
    "  step: 0.1\n"
    "roof:\n"
    "  type: plate\n"
    "  particle_radius: 0.1\n"
    "  density: 900.0\n"
    "  rim_gap: 0.05\n";

static char *dir;

static int setup(void **state)
{
    (void)state;
    dir = uk_test_tmpdir();
    free(uk_test_write_file(dir, "base.yaml", base_scene));
    free(uk_test_write_file(dir, "rec.csv", "0.0, 0.0\n0.5, 0.1\n1.0, 0.0\n"));
    free(uk_test_write_file(dir, "other.csv", "0.0, 0.0\n0.5, 0.2\n1.0, 0.0\n"));
    return 0;
}

static int teardown(void **state)
{
    (void)state;
    uk_test_remove_dir(dir);
    return 0;
}

/* Load study text (written to dir/study.yaml); NULL with the error kept. */
static uk_study *study_of(const char *text)
{
    char *path = uk_test_write_file(dir, "study.yaml", text);
    uk_study *s = NULL;
    uk_error_clear();
    uk_study_load(path, &s);
    free(path);
    return s;
}

/* Every case of s made and checked without a failure (the report shown if one failed). */
static void cases_all_pass(uk_study *s)
{
    char *report = NULL;
    size_t n_failed = 9;
    assert_int_equal(uk_study_make_cases(s, &report, &n_failed), UK_OK);
    if (n_failed) fail_msg("%zu cases failed: %s", n_failed, report);
    assert_null(report);
}

/* Case i's scene, loaded by the scene reader. */
static uk_scene *scene_of(uk_study *s, size_t i)
{
    uk_scene *scene = NULL;
    const uk_study_case *c = uk_study_case_at(s, i);
    assert_non_null(c);
    if (uk_scene_load_text(c->scene, c->name, dir, &scene) != UK_OK) fail_msg("%s", uk_error_message());
    return scene;
}

static void test_safe_name(void **state)
{
    (void)state;
    char out[64];
    assert_true(uk_study_safe_name("tank 5 m/s", out, sizeof out));
    assert_string_equal(out, "tank-5-m-s");
    assert_true(uk_study_safe_name("-1.5", out, sizeof out));
    assert_string_equal(out, "_-1.5"); /* never an option, never hidden */
    assert_true(uk_study_safe_name(".hidden", out, sizeof out));
    assert_string_equal(out, "_.hidden");
    assert_true(uk_study_safe_name("a__b.c-d", out, sizeof out));
    assert_string_equal(out, "a__b.c-d");
    assert_false(uk_study_safe_name("", out, sizeof out));
    assert_true(uk_study_safe_name("abcdefgh", out, 5)); /* truncated to the buffer */
    assert_string_equal(out, "abcd");
    assert_true(uk_study_is_file_key("excitation.components[12].file"));
    assert_true(uk_study_is_file_key("tank.geo"));
    assert_false(uk_study_is_file_key("excitation.components[x].file"));
    assert_false(uk_study_is_file_key("excitation.components[0].scale"));
}

/* A product of two axes: the first slowest, names from the values, each case's scene edited. */
static void test_product_and_names(void **state)
{
    (void)state;
    uk_study *s = study_of("study:\n"
                           "  base: base.yaml\n"
                           "  vary:\n"
                           "    - key: tank.radius\n"
                           "      values: [1.0, 2.0]\n"
                           "    - key: excitation.components[*].scale\n"
                           "      values: [0.5, 1.5, 2.5]\n");
    if (!s) fail_msg("%s", uk_error_message());
    assert_int_equal(uk_study_n_cases(s), 6);
    cases_all_pass(s);
    assert_string_equal(uk_study_case_at(s, 0)->name, "1.0_0.5");
    assert_string_equal(uk_study_case_at(s, 1)->name, "1.0_1.5");
    assert_string_equal(uk_study_case_at(s, 5)->name, "2.0_2.5");
    uk_scene *sc = scene_of(s, 4); /* radius 2.0, scale 1.5 */
    assert_true(sc->tank.radius == 2.0);
    assert_int_equal(sc->excitation.n_components, 2);
    assert_true(sc->excitation.components[0].scale == 1.5); /* [*]: every component */
    assert_true(sc->excitation.components[1].scale == 1.5);
    /* the record file, relative in the base scene, is absolute in the case */
    assert_true(sc->excitation.components[0].file[0] == '/');
    assert_non_null(strstr(sc->excitation.components[0].file, "/rec.csv"));
    uk_scene_destroy(&sc);
    /* the columns of study.csv: one per varied key */
    assert_int_equal(uk_study_n_columns(s), 2);
    assert_string_equal(uk_study_column(s, 1), "excitation.components[*].scale");
    assert_string_equal(uk_study_value(s, 4, 0), "2.0");
    assert_string_equal(uk_study_value(s, 4, 1), "1.5");
    uk_study_destroy(&s);
    assert_null(s);
}

/* zip: keys varied together; a mapping value; ~ removes the roof; a name pattern. */
static void test_zip_mapping_null_pattern(void **state)
{
    (void)state;
    uk_study *s = study_of("study:\n"
                           "  base: base.yaml\n"
                           "  name: \"{record}-{tank}-{roof}\"\n"
                           "  vary:\n"
                           "    - axis: tank\n"
                           "      zip:\n"
                           "        tank.radius: [1.0, 0.8]\n"
                           "        tank.height: [1.0, 2.0]\n"
                           "      names: [small, big]\n"
                           "    - axis: record\n"
                           "      key: excitation.components[1]\n"
                           "      values: [{axis: y, file: other.csv, format: table}]\n"
                           "    - axis: roof\n"
                           "      key: roof\n"
                           "      values: [~, {type: plate, particle_radius: 0.2, density: 800.0, rim_gap: 0.1}]\n");
    if (!s) fail_msg("%s", uk_error_message());
    assert_int_equal(uk_study_n_cases(s), 4);
    cases_all_pass(s);
    assert_string_equal(uk_study_case_at(s, 0)->name, "record1-small-none");
    assert_string_equal(uk_study_case_at(s, 3)->name, "record1-big-roof2"); /* a mapping: axis name and number */
    uk_scene *sc = scene_of(s, 0);
    assert_int_equal(sc->roof.type, UK_ROOF_NONE); /* removed */
    assert_true(sc->tank.radius == 1.0 && sc->tank.height == 1.0);
    assert_non_null(strstr(sc->excitation.components[1].file, "/other.csv"));
    assert_true(sc->excitation.components[1].scale == 1.0); /* the mapping's default, not the base's key */
    uk_scene_destroy(&sc);
    sc = scene_of(s, 3);
    assert_int_equal(sc->roof.type, UK_ROOF_PLATE);
    assert_true(sc->roof.particle_radius == 0.2 && sc->roof.density == 800.0);
    assert_true(sc->tank.radius == 0.8 && sc->tank.height == 2.0);
    uk_scene_destroy(&sc);
    /* the value names of the zip, then each of its keys */
    assert_string_equal(uk_study_column(s, 0), "tank");
    assert_string_equal(uk_study_column(s, 1), "tank.radius");
    assert_string_equal(uk_study_value(s, 3, 0), "big");
    assert_string_equal(uk_study_value(s, 3, 1), "0.8");
    uk_study_destroy(&s);
}

/* Each of these is refused in one line naming the study file, the line and the key. */
static void test_errors(void **state)
{
    (void)state;
    static const struct {
        const char *vary, *want;
    } cases[] = {
        {"    - key: tank.radios\n      values: [1.0]\n", "study.yaml:4: tank.radios: no such key in the base scene"},
        {"    - key: tank.radius\n      values: [1.0, wide]\n",
         "study.yaml:5: tank.radius: expected a number like tank.radius in the base scene (1.0), got \"wide\""},
        {"    - key: tank\n      values: [3.0]\n", "study.yaml:5: tank: expected a section like tank in the base scene, got a value"},
        {"    - key: tank.radius\n      values: []\n", "study.yaml:5: tank.radius: expected a list of one or more values"},
        {"    - zip: {tank.radius: [1.0, 2.0], tank.height: [1.0]}\n",
         "study.yaml:4: tank.height: 1 values, expected 2 like tank.radius"},
        {"    - {key: time.end, values: [1.0, 2.0], names: [a_b, a]}\n"
         "    - {key: time.step, values: [0.1, 0.05], names: [c, b_c]}\n",
         "study.yaml:4: study.vary: cases 1 and 4 are both named \"a_b_c\"; expected unique names"},
        {"    - key: roof.rim_gap\n      values: [0.05]\n      colour: red\n",
         "study.yaml:6: study.vary[0]: unknown key \"colour\""},
        {"    - key: excitation.components[*].scale\n      values: [[1.0]]\n",
         "study.yaml:5: excitation.components[*].scale: expected a value like excitation.components[0].scale"},
        /* an alias that holds itself (it crashed the copy), or expands a few lines into millions of nodes */
        {"    - key: excitation.components\n      values: [&r [*r]]\n", "study.yaml:5:20: a YAML alias; expected the value"},
        {"    - key: tank.radius\n      values: [&r 4.0, *r]\n", "study.yaml:5:24: a YAML alias"},
        {"    - key: excitation.components\n      values: [[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]\n",
         "study.yaml:5:43: nested deeper than 32 lists and sections"},
        /* a key on two axes: the second axis's values were written nowhere */
        {"    - key: tank.radius\n      values: [1.0, 2.0]\n    - axis: again\n      zip:\n        time.end: [1.0]\n        excitation.components[*].scale: [2.0]\n"
         "    - key: excitation.components[1].scale\n      values: [3.0]\n",
         "study.yaml:10: excitation.components[1].scale: excitation.components[1].scale is varied already at line 9 "
         "(excitation.components[*].scale); expected each scene key on one axis"},
        /* a product too large: refused at the axis that makes it so, before any case is made */
        {
        "    - {key: time.end, axis: a0, values: [1, 2, 3, 4, 5, 6, 7, 8, 9, 10]}\n"
        "    - {key: time.end, axis: a1, values: [1, 2, 3, 4, 5, 6, 7, 8, 9, 10]}\n"
        "    - {key: time.end, axis: a2, values: [1, 2, 3, 4, 5, 6, 7, 8, 9, 10]}\n"
        "    - {key: time.end, axis: a3, values: [1, 2, 3, 4, 5, 6, 7, 8, 9, 10]}\n"
        "    - {key: time.end, axis: a4, values: [1, 2, 3, 4, 5, 6, 7, 8, 9, 10]}\n"
        "    - {key: time.end, axis: a5, values: [1, 2, 3, 4, 5, 6, 7, 8, 9, 10]}\n",
         "study.yaml:9: study.vary: the axes up to this one make 1000000 cases; expected at most 100000"},
    };
    for (size_t i = 0; i < sizeof cases / sizeof *cases; i++) {
        char text[1024];
        snprintf(text, sizeof text, "study:\n  base: base.yaml\n  vary:\n%s", cases[i].vary);
        uk_study *s = study_of(text);
        if (s) fail_msg("case %zu accepted", i);
        const char *msg = uk_error_message();
        if (!strstr(msg, cases[i].want)) fail_msg("case %zu: \"%s\" lacks \"%s\"", i, msg, cases[i].want);
        assert_null(strchr(msg, '\n'));
    }
}

/* Every failing case is reported, one line each, naming the case and the key. */
static void test_every_case_checked(void **state)
{
    (void)state;
    uk_study *s = study_of("study:\n"
                           "  base: base.yaml\n"
                           "  vary:\n"
                           "    - key: tank.liquid_depth\n"
                           "      values: [0.5, -0.5, 2.0]\n");
    if (!s) fail_msg("%s", uk_error_message());
    char *report = NULL;
    size_t n_failed = 0;
    assert_int_equal(uk_study_make_cases(s, &report, &n_failed), UK_OK);
    assert_int_equal(n_failed, 2); /* a negative depth; a depth above the wall */
    assert_non_null(report);
    assert_non_null(strstr(report, "study.yaml:5: case _-0.5: tank.liquid_depth: "));
    assert_non_null(strstr(report, "case 2.0: "));
    assert_null(strstr(report, "case 0.5:"));
    size_t lines = 0;
    for (const char *p = report; *p; p++) lines += *p == '\n';
    assert_int_equal(lines, 2);
    free(report);
    uk_study_destroy(&s);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_safe_name),
        cmocka_unit_test(test_product_and_names),
        cmocka_unit_test(test_zip_mapping_null_pattern),
        cmocka_unit_test(test_errors),
        cmocka_unit_test(test_every_case_checked),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
