/* Base excitation a(t): sine and tabulated signals, table file errors;
 * recorded components (type record): what a(t) is, the scene's one-line
 * errors with file:line and key, and a run driven by a K-NET file equal to the
 * run driven by the same series as a m/s^2 table. */
#include "uk_test_support.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "uk_error.h"
#include "uk_excite.h"
#include "uk_h5io.h"
#include "uk_mesher.h"
#include "uk_plan.h"
#include "uk_run.h"
#include "uk_scene.h"

/* The acceleration along x (the tables' axis here), m/s^2. */
static double accel_x(const uk_excite *ex, double t)
{
    double a[3];
    uk_excite_eval(ex, t, a);
    return a[0];
}

static uk_scene *scene_with(const char *dir, const char *excitation)
{
    char text[2048];
    snprintf(text, sizeof text,
             "tank: {shape: cylinder, radius: 0.5, liquid_depth: 0.6, height: 1}\n"
             "time: {end: 1, step: 0.01}\nexcitation: %s\n", excitation);
    uk_scene *s = NULL;
    if (uk_scene_load_text(text, "mem.yaml", dir, &s) != UK_OK) fail_msg("%s", uk_error_message());
    return s;
}

static void test_sine(void **state)
{
    (void)state;
    uk_scene *s = scene_with(".", "{type: sine, axis: [0, 1, 0.5], amplitude: 2.0, frequency: 0.5, phase: 0.25}");
    uk_excite *ex = NULL;
    assert_int_equal(uk_excite_create(s, &ex), UK_OK);
    double a[3];
    uk_excite_eval(ex, 0.7, a);
    double want = 2.0 * sin(2.0 * M_PI * 0.5 * 0.7 + 0.25);
    /* exact formula: round-off only */
    assert_true(fabs(a[0]) == 0.0 && fabs(a[1] - want) < 1e-15 && fabs(a[2] - 0.5 * want) < 1e-15);
    assert_true(uk_excite_peak(ex) == 2.0);
    uk_excite_destroy(&ex);
    assert_null(ex);
    uk_scene_destroy(&s);
}

static void test_none(void **state)
{
    (void)state;
    uk_scene *s = scene_with(".", "{type: none}");
    uk_excite *ex = NULL;
    assert_int_equal(uk_excite_create(s, &ex), UK_OK);
    double a[3];
    uk_excite_eval(ex, 0.3, a);
    assert_true(a[0] == 0.0 && a[1] == 0.0 && a[2] == 0.0);
    uk_excite_destroy(&ex);
    uk_scene_destroy(&s);
}

static const char *scene_error(const char *dir, const char *excitation);

static void test_table(void **state)
{
    (void)state;
    char *dir = uk_test_tmpdir();
    free(uk_test_write_file(dir, "a.csv", "# t, a\n0.0, 0.0\n0.5,1.0  # peak\n\n1.0 -1.0\n"));
    uk_scene *s = scene_with(dir, "{type: table, axis: x, file: a.csv}");
    uk_excite *ex = NULL;
    assert_int_equal(uk_excite_create(s, &ex), UK_OK);
    assert_int_equal(uk_excite_samples(ex), 3);
    /* linear interpolation is exact for these sample points (round-off only) */
    assert_true(fabs(accel_x(ex, 0.25) - 0.5) < 1e-15);
    assert_true(fabs(accel_x(ex, 0.75) - 0.0) < 1e-15);
    assert_true(fabs(accel_x(ex, 1.0) + 1.0) < 1e-15);
    assert_true(accel_x(ex, 1.0001) == 0.0); /* zero after the last sample */
    assert_true(uk_excite_peak(ex) == 1.0);
    uk_excite_destroy(&ex);
    uk_scene_destroy(&s);

    /* a bad table fails when the scene is read (at mesh time), naming the
     * scene's key and the table's line */
    free(uk_test_write_file(dir, "bad.csv", "0 0\n0.1 x\n"));
    const char *msg = scene_error(dir, "{type: table, axis: x, file: bad.csv}");
    assert_non_null(strstr(msg, "mem.yaml:3:"));
    assert_non_null(strstr(msg, "excitation.file: "));
    assert_non_null(strstr(msg, "bad.csv:2: expected two numbers"));
    free(uk_test_write_file(dir, "order.csv", "0 0\n0.2 1\n0.1 2\n"));
    msg = scene_error(dir, "{type: table, axis: x, file: order.csv}");
    assert_non_null(strstr(msg, "excitation.file: "));
    assert_non_null(strstr(msg, "order.csv:3: times must increase"));
    free(uk_test_write_file(dir, "one.csv", "# t a\n0 1\n"));
    msg = scene_error(dir, "{type: table, axis: x, file: one.csv}");
    assert_non_null(strstr(msg, "one.csv:2: expected at least two samples"));

    char cmd[4200];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    assert_int_equal(uk_test_run(cmd, NULL), 0);
    free(dir);
}

/* The scene's error for an excitation section (the scene must fail). */
static const char *scene_error(const char *dir, const char *excitation)
{
    char text[2048];
    snprintf(text, sizeof text,
             "tank: {shape: cylinder, radius: 0.5, liquid_depth: 0.6, height: 1}\n"
             "time: {end: 1, step: 0.01}\nexcitation: %s\n", excitation);
    uk_scene *s = NULL;
    assert_int_equal(uk_scene_load_text(text, "mem.yaml", dir, &s), UK_ERR_INPUT);
    assert_null(s);
    print_message("%s\n", uk_error_message());
    return uk_error_message();
}

/* Counts of a 1 s, 100 Hz test record: a 2 Hz wave on an offset (so the
 * baseline matters), rounded to whole counts. */
static long wave_count(size_t i) { return lround(3000.0 + 40000.0 * sin(2.0 * M_PI * 2.0 * 0.01 * (double)i)); }

static char *write_wave(const char *dir, const char *name, size_t n)
{
    long c[200];
    for (size_t i = 0; i < n; i++) c[i] = wave_count(i);
    return uk_test_write_knet(dir, name, c, n, "100Hz", "2000(gal)/8388608", NULL);
}

static void test_record(void **state)
{
    (void)state;
    char *dir = uk_test_tmpdir();
    free(write_wave(dir, "x.knet", 101));
    free(uk_test_write_file(dir, "y.at2", "A\nB\nACCELERATION IN UNITS OF G\nNPTS= 3, DT= .25 SEC\n"
                                          "0.01 -0.02 0.04\n"));
    uk_scene *s = scene_with(dir, "{type: record, components: [{axis: x, file: x.knet, format: knet},\n"
                                  "  {axis: z, file: y.at2, format: peer, scale: 2, delay: 0.5}]}");
    uk_excite *ex = NULL;
    assert_int_equal(uk_excite_create(s, &ex), UK_OK);
    assert_int_equal(uk_excite_component_count(ex), 2);
    /* reference: x = counts x 2000/8388608 gal x 0.01 less their mean (K-NET's
     * default baseline); z = 2 x g-values x 9.80665 from t = 0.5 s (PEER: no
     * baseline); y nothing.  Round-off only (1e-12 of the values). */
    double mean = 0.0;
    for (size_t i = 0; i < 101; i++) mean += (double)wave_count(i) * 2000.0 / 8388608.0 * 0.01;
    mean /= 101.0;
    double a[3];
    uk_excite_eval(ex, 0.37, a);
    double want_x = (double)wave_count(37) * 2000.0 / 8388608.0 * 0.01 - mean;
    assert_true(fabs(a[0] - want_x) < 1e-12 && a[1] == 0.0 && a[2] == 0.0); /* z starts at 0.5 s */
    uk_excite_eval(ex, 0.875, a); /* z: halfway between samples 1 and 2 at 0.75 and 1.0 s */
    assert_true(fabs(a[2] - 2.0 * 9.80665 * 0.5 * (-0.02 + 0.04)) < 1e-12);
    uk_excite_eval(ex, 1.26, a); /* after both records */
    assert_true(a[0] == 0.0 && a[1] == 0.0 && a[2] == 0.0);
    assert_true(fabs(uk_excite_peak(ex) - 2.0 * 9.80665 * 0.04) < 1e-12);
    double axis[3];
    const uk_motion *m = uk_excite_component(ex, 1, axis);
    assert_true(m && m->n == 3 && axis[0] == 0.0 && axis[2] == 1.0 && m->t[0] == 0.5);
    uk_excite_destroy(&ex);
    uk_scene_destroy(&s);

    /* the one-line errors: file:line:column and key of the scene, then the record's file:line */
    const char *e;
    free(write_wave(dir, "bad.knet", 40)); /* fine, then one bad count */
    long c[40];
    for (size_t i = 0; i < 40; i++) c[i] = wave_count(i);
    free(uk_test_write_knet(dir, "bad.knet", c, 40, "100Hz", "2000(gal)/8388608", "7e3"));
    e = scene_error(dir, "{type: record, components: [{axis: x, file: bad.knet, format: knet}]}");
    assert_non_null(strstr(e, "mem.yaml:3:"));
    assert_non_null(strstr(e, "excitation.components[0].file: "));
    assert_non_null(strstr(e, "bad.knet:19: expected an integer count"));
    e = scene_error(dir, "{type: record, components: [{axis: x, file: x.knet, format: knet, units: g}]}");
    assert_non_null(strstr(e, "mem.yaml:3:"));
    assert_non_null(strstr(e, "excitation.components[0].units: only used with format table"));
    e = scene_error(dir, "{type: record, components: [{axis: x, file: x.knet, format: seed}]}");
    assert_non_null(strstr(e, "excitation.components[0].format: expected one of knet, peer, table, got \"seed\""));
    e = scene_error(dir, "{type: record, components: [{axis: x, file: x.knet, format: knet}, "
                         "{axis: x, file: y.at2, format: peer}]}");
    assert_non_null(strstr(e, "excitation.components[1].axis: axis x is given twice"));
    e = scene_error(dir, "{type: record, components: [{axis: x, file: x.knet, format: knet}, "
                         "{axis: y, file: x.knet, format: knet}, {axis: z, file: x.knet, format: knet}, "
                         "{axis: x, file: x.knet, format: knet}]}");
    assert_non_null(strstr(e, "excitation.components[3]: expected at most three components"));
    e = scene_error(dir, "{type: record}");
    assert_non_null(strstr(e, "excitation.components: missing"));
    e = scene_error(dir, "{type: record, axis: x, components: [{axis: x, file: x.knet, format: knet}]}");
    assert_non_null(strstr(e, "excitation.axis: not used by type record"));
    e = scene_error(dir, "{type: sine, amplitude: 1, frequency: 1, components: [{axis: x, file: x.knet, format: knet}]}");
    assert_non_null(strstr(e, "excitation.components: only used with type record"));
    e = scene_error(dir, "{type: record, components: [{axis: x, file: none.knet, format: knet}]}");
    assert_non_null(strstr(e, "excitation.components[0].file: expected the path of a record file"));
    e = scene_error(dir, "{type: record, components: [{axis: x, file: x.knet, format: knet, delay: -1}]}");
    assert_non_null(strstr(e, "excitation.components[0].delay: expected a non-negative time in s"));


    /* a stored scene takes its samples from the case file: the record file may be gone */
    const double t[3] = {0.0, 0.5, 1.0}, av[3] = {0.0, 0.25, -0.5};
    const uk_scene_samples given[2] = {{"y", 3, t, av}, {"table", 3, t, av}};
    const char *text = "tank: {shape: cylinder, radius: 0.5, liquid_depth: 0.6, height: 1}\ntime: {end: 1}\n"
                       "excitation: {type: record, components: [{axis: y, file: gone.knet, format: knet}]}\n";
    assert_int_equal(uk_scene_load_stored(text, "mem.yaml", dir, given, 2, &s), UK_OK);
    assert_int_equal(uk_excite_create(s, &ex), UK_OK);
    uk_excite_eval(ex, 0.75, a); /* the stored samples as they are (processed when first read) */
    assert_true(a[0] == 0.0 && fabs(a[1] + 0.125) < 1e-15 && a[2] == 0.0);
    uk_excite_destroy(&ex);
    uk_scene_destroy(&s);
    assert_int_equal(uk_scene_load_stored(text, "mem.yaml", dir, given + 1, 1, &s), UK_ERR_INPUT); /* no "y" */
    assert_non_null(strstr(uk_error_message(), "excitation.components[0].file: expected the path of a record file"));
    uk_test_remove_dir(dir);
}

#define CHECK_OK(expr)                                              \
    do {                                                            \
        if ((expr) != UK_OK) fail_msg("%s", uk_error_message());    \
    } while (0)

/* Mesh and run the scene with `excitation` (coarse cylinder, linear surface,
 * 0.6 s); the results file is dir/name. */
static void run_scene(const char *dir, const char *excitation, const char *name)
{
    char text[2048];
    snprintf(text, sizeof text,
             "tank: {shape: cylinder, radius: 0.5, liquid_depth: 0.5, height: 1}\nmesh: {size: 0.15}\n"
             "time: {end: 0.6, step: 0.01}\noutput: {interval: 0.05}\nexcitation: %s\n", excitation);
    uk_scene *s = NULL;
    uk_mesh *mesh = NULL;
    uk_plan plan;
    uk_run_summary sum;
    uk_mesher_report rep;
    CHECK_OK(uk_scene_load_text(text, "mem.yaml", dir, &s));
    CHECK_OK(uk_mesher_build(s, NULL, 1.0, &mesh, &rep));
    CHECK_OK(uk_plan_make(s, mesh, NULL, &plan));
    char *out = uk_test_join(dir, name);
    CHECK_OK(uk_run_execute(s, mesh, NULL, &plan, NULL, out, NULL, NULL, NULL, &sum));
    uk_plan_release(&plan);
    uk_mesh_destroy(&mesh);
    uk_scene_destroy(&s);
    free(out);
}

static void test_record_run(void **state)
{
    (void)state;
    char *dir = uk_test_tmpdir();
    free(write_wave(dir, "x.knet", 61));
    /* the same series as a m/s^2 table: the K-NET reading after its baseline,
     * printed with 17 digits (so the very same doubles) */
    uk_scene *s = scene_with(dir, "{type: record, components: [{axis: x, file: x.knet, format: knet}]}");
    const uk_motion *m = s->excitation.components[0].motion;
    char *table = malloc(64 * m->n + 1);
    size_t len = 0;
    for (size_t i = 0; i < m->n; i++) len += (size_t)sprintf(table + len, "%.17g, %.17g\n", m->t[i], m->a[i]);
    free(uk_test_write_file(dir, "x.csv", table));
    free(table);
    run_scene(dir, "{type: record, components: [{axis: x, file: x.knet, format: knet}]}", "knet.h5");
    run_scene(dir, "{type: record, components: [{axis: x, file: x.csv, format: table, units: m/s2}]}", "table.h5");

    uk_h5io_reader *ra = NULL, *rb = NULL;
    char *pa = uk_test_join(dir, "knet.h5"), *pb = uk_test_join(dir, "table.h5");
    CHECK_OK(uk_h5io_reader_open(pa, &ra));
    CHECK_OK(uk_h5io_reader_open(pb, &rb));
    size_t T = uk_h5io_reader_records(ra), N;
    assert_int_equal(T, 13);
    assert_int_equal(uk_h5io_reader_records(rb), T);
    CHECK_OK(uk_h5io_reader_shape(ra, "eta", NULL, NULL, &N));
    double *ea = malloc(N * sizeof *ea), *eb = malloc(N * sizeof *eb), peak = 0.0, diff = 0.0;
    for (size_t k = 0; k < T; k++) {
        CHECK_OK(uk_h5io_reader_read(ra, "eta", k, ea, N));
        CHECK_OK(uk_h5io_reader_read(rb, "eta", k, eb, N));
        for (size_t j = 0; j < N; j++) {
            peak = fmax(peak, fabs(ea[j]));
            diff = fmax(diff, fabs(ea[j] - eb[j]));
        }
    }
    print_message("K-NET run vs table run: max |eta| %.3e m, max difference %.3e m\n", peak, diff);
    /* the same doubles drive both: equal to round-off (1e-12 of the waves,
     * which must be there: the 2 Hz record moves the surface by > 1e-5 m) */
    assert_true(peak > 1e-5);
    assert_true(diff <= 1e-12 * peak);

    /* /results/excitation holds the component as applied: the same samples */
    assert_int_equal(uk_h5io_reader_excitation_count(ra), 1);
    const uk_h5io_excitation *x = uk_h5io_reader_excitation(ra, 0);
    assert_string_equal(x->name, "x");
    assert_int_equal(x->n, m->n);
    for (size_t i = 0; i < m->n; i++) assert_true(x->t[i] == m->t[i] && x->a[i] == m->a[i]);
    assert_true(x->axis[0] == 1.0 && x->axis[1] == 0.0 && x->axis[2] == 0.0);
    assert_non_null(strstr(x->source, "format knet, units gal, scale 1, delay 0 s, baseline mean"));
    assert_null(uk_h5io_reader_excitation(ra, 1));
    uk_h5io_reader_close(&ra);
    uk_h5io_reader_close(&rb);
    uk_scene_destroy(&s);
    free(ea);
    free(eb);
    free(pa);
    free(pb);
    uk_test_remove_dir(dir);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_sine),
        cmocka_unit_test(test_none),
        cmocka_unit_test(test_table),
        cmocka_unit_test(test_record),
        cmocka_unit_test(test_record_run),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
