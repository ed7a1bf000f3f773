/* uk_motion: the record readers (K-NET, PEER .AT2 in both header forms and
 * both layouts, tables) read back what was written, to the printed precision;
 * the processing (units, scale, delay, baseline); the file:line errors. */
#include "uk_test_support.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "uk_error.h"
#include "uk_motion.h"

/* A deterministic count series, both signs, up to 6 digits. */
static long count_at(size_t i) { return (long)((i * 7919u) % 400001u) - 200000; }

static char *write_knet(const char *dir, const char *name, size_t n, const char *freq, const char *scale,
                        const char *bad)
{
    long *c = malloc(n * sizeof *c);
    for (size_t i = 0; i < n; i++) c[i] = count_at(i);
    char *path = uk_test_write_knet(dir, name, c, n, freq, scale, bad);
    free(c);
    return path;
}

/* Reading `path` (freed here) in `format` fails with a message holding `want`. */
static void expect_read_error(char *path, uk_motion_format format, const char *want)
{
    uk_motion *m = NULL;
    assert_int_equal(uk_motion_read(path, format, &m), UK_ERR_INPUT);
    assert_null(m);
    print_message("%s\n", uk_error_message());
    if (!strstr(uk_error_message(), want)) fail_msg("expected \"%s\" in: %s", want, uk_error_message());
    free(path);
}

static void test_knet(void **state)
{
    (void)state;
    char *dir = uk_test_tmpdir();
    char *path = write_knet(dir, "a.knet", 101, "100Hz", "2000(gal)/8388608", NULL);
    uk_motion *m = NULL;
    assert_int_equal(uk_motion_read(path, UK_MOTION_KNET, &m), UK_OK);
    assert_int_equal(m->n, 101);
    assert_int_equal(m->units, UK_MOTION_GAL);
    assert_true(m->dt == 0.01); /* 1/100 rounds to the nearest double, as 0.01 does */
    /* exact: 2000/8388608 = 125/2^19 is a binary fraction, so count x factor
     * has no rounding; the times are i x dt in the same arithmetic */
    for (size_t i = 0; i < m->n; i++) {
        assert_true(m->a[i] == (double)count_at(i) * 2000.0 / 8388608.0);
        assert_true(m->t[i] == (double)i * 0.01);
    }
    /* processing: gal -> m/s^2 (x 0.01), scale 2, delay 1.5 s, the mean removed:
     * the mean of the result is zero to round-off (1e-15 of the peak) */
    double mean = 0.0;
    for (size_t i = 0; i < m->n; i++) mean += (double)count_at(i) * 2000.0 / 8388608.0 * 0.01 * 2.0;
    mean /= (double)m->n;
    uk_motion_process(m, m->units, 2.0, 1.5, 1);
    double s = 0.0;
    for (size_t i = 0; i < m->n; i++) {
        double want = (double)count_at(i) * 2000.0 / 8388608.0 * 0.01 * 2.0 - mean;
        assert_true(fabs(m->a[i] - want) <= 1e-15 * uk_motion_peak(m));
        s += m->a[i];
    }
    assert_true(fabs(s / (double)m->n) <= 1e-15 * uk_motion_peak(m));
    assert_true(m->t[0] == 1.5 && fabs(m->t[100] - 2.5) < 1e-14);
    /* zero outside the record, linear inside (exact mid-sample average to round-off) */
    assert_true(uk_motion_at(m, 1.49) == 0.0 && uk_motion_at(m, 2.51) == 0.0);
    assert_true(fabs(uk_motion_at(m, 1.505) - 0.5 * (m->a[0] + m->a[1])) <= 1e-14 * uk_motion_peak(m));
    uk_motion_destroy(&m);
    assert_null(m);
    free(path);

    /* errors name file:line and what was expected */
    expect_read_error(write_knet(dir, "b.knet", 20, "100Hz", "2000(gal)/8388608", "12.5"), UK_MOTION_KNET,
                      "b.knet:19: expected an integer count (K-NET data, 8 a line), got \"12.5\"");
    expect_read_error(write_knet(dir, "c.knet", 20, "fast", "2000(gal)/8388608", NULL), UK_MOTION_KNET,
                      "c.knet:11: Sampling Freq(Hz): expected a positive frequency");
    expect_read_error(write_knet(dir, "d.knet", 20, "100Hz", "2000/8388608", NULL), UK_MOTION_KNET,
                      "d.knet:14: Scale Factor: expected a factor like 2000(gal)/8388608");
    /* the header's duration and peak must be the data's: a file cut short, a wrong scale factor */
    long *c = malloc(2000 * sizeof *c);
    for (size_t i = 0; i < 2000; i++) c[i] = count_at(i);
    expect_read_error(uk_test_write_knet_header(dir, "f.knet", c, 1200, "100Hz", "2000(gal)/8388608", NULL, "20", NULL),
                      UK_MOTION_KNET, "f.knet:12: Duration Time(s) says 20 s, the data has 1200 samples at 100 Hz = 12 s");
    expect_read_error(uk_test_write_knet_header(dir, "g.knet", c, 2000, "100Hz", "2000(gal)/8388608", NULL, NULL,
                                                "812.5"),
                      UK_MOTION_KNET, "g.knet:15: Max. Acc. (gal) says 812.5 gal, the counts times the Scale Factor");
    expect_read_error(uk_test_write_knet_header(dir, "h.knet", c, 20, "100Hz", "2000(gal)/8388608", NULL, "short",
                                                NULL),
                      UK_MOTION_KNET, "h.knet:12: Duration Time(s): expected a number >= 0, got \"short\"");
    /* within the header's rounding: the duration to a second, the peak raw or with the mean removed */
    char *ok = uk_test_write_knet_header(dir, "i.knet", c, 1250, "100Hz", "2000(gal)/8388608", NULL, "13", NULL);
    assert_int_equal(uk_motion_read(ok, UK_MOTION_KNET, &m), UK_OK);
    uk_motion_destroy(&m);
    free(ok);
    free(c);
    expect_read_error(uk_test_write_file(dir, "e.knet", "Origin Time 2026/01/01\nLat. 42\nLongitude 144\n"),
                      UK_MOTION_KNET, "e.knet:3: K-NET header: expected \"Long.\"");
    uk_test_remove_dir(dir);
}

/* A value series in g: smooth, both signs, a wide range of magnitudes. */
static double g_at(size_t i) { return 0.3 * sin(0.37 * (double)i) * exp(-0.01 * (double)i) + 1e-6 * (double)i; }

/* PEER file: `count_line` is line 4; values printed with `fmt` (`per` a line). */
static char *write_peer(const char *dir, const char *name, const char *count_line, size_t n, const char *fmt,
                        int per)
{
    size_t cap = 4096 + 20 * n;
    char *text = malloc(cap);
    size_t len = (size_t)snprintf(text, cap, "PEER NGA STRONG MOTION DATABASE RECORD\nTEST, 1/1/2026, STATION, 000\n"
                                  "ACCELERATION TIME SERIES IN UNITS OF G\n%s\n", count_line);
    for (size_t i = 0; i < n; i++) {
        len += (size_t)snprintf(text + len, cap - len, fmt, g_at(i));
        if ((int)(i % (size_t)per) == per - 1 || i == n - 1) text[len++] = '\n';
    }
    text[len] = '\0';
    char *path = uk_test_write_file(dir, name, text);
    free(text);
    return path;
}

/* Every value reads back as the double of its printed text (the file's precision). */
static void expect_printed(const uk_motion *m, const char *fmt, double dt)
{
    for (size_t i = 0; i < m->n; i++) {
        char buf[64];
        snprintf(buf, sizeof buf, fmt, g_at(i));
        assert_true(m->a[i] == strtod(buf, NULL));
        assert_true(m->t[i] == (double)i * dt);
    }
}

static void test_peer(void **state)
{
    (void)state;
    char *dir = uk_test_tmpdir();
    uk_motion *m = NULL;
    /* NGA-West2 form: NPTS= , DT= ; E15.7 five a line */
    char *path = write_peer(dir, "a.at2", "NPTS=   2003, DT=   .0200 SEC", 2003, "%15.7E", 5);
    assert_int_equal(uk_motion_read(path, UK_MOTION_PEER, &m), UK_OK);
    assert_int_equal(m->n, 2003);
    assert_int_equal(m->units, UK_MOTION_G);
    assert_true(m->dt == 0.02);
    expect_printed(m, "%15.7E", 0.02);
    /* g is standard gravity, 9.80665 m/s^2 (exact product, round-off only) */
    double a5 = m->a[5];
    uk_motion_process(m, m->units, 1.0, 0.0, 0);
    assert_true(m->a[5] == a5 * 9.80665);
    uk_motion_destroy(&m);
    free(path);
    /* the older form "N DT NPTS, DT"; F10.5 eight a line */
    path = write_peer(dir, "b.at2", "  1000    0.0050    NPTS, DT", 1000, "%10.5f", 8);
    assert_int_equal(uk_motion_read(path, UK_MOTION_PEER, &m), UK_OK);
    assert_int_equal(m->n, 1000);
    assert_true(m->dt == 0.005);
    expect_printed(m, "%10.5f", 0.005);
    uk_motion_destroy(&m);
    free(path);

    /* a count that differs from NPTS: too few (the line of the last value), too many */
    expect_read_error(write_peer(dir, "c.at2", "NPTS= 12, DT= .01 SEC", 11, "%15.7E", 5), UK_MOTION_PEER,
                      "c.at2:7: 11 values, expected NPTS = 12");
    expect_read_error(write_peer(dir, "d.at2", "NPTS= 12, DT= .01 SEC", 13, "%15.7E", 5), UK_MOTION_PEER,
                      "d.at2:7: more values than NPTS = 12");
    /* a bad line 4, units other than g, a value that is not a number */
    expect_read_error(write_peer(dir, "e.at2", "POINTS 12 STEP .01", 12, "%15.7E", 5), UK_MOTION_PEER,
                      "e.at2:4: PEER header: expected NPTS and DT");
    expect_read_error(uk_test_write_file(dir, "f.at2", "A\nB\nVELOCITY TIME SERIES IN UNITS OF CM/S\n"
                                                       "NPTS= 2, DT= .01 SEC\n1 2\n"),
                      UK_MOTION_PEER, "f.at2:3: PEER header: expected the units on line 3");
    expect_read_error(uk_test_write_file(dir, "g.at2", "A\nB\nIN UNITS OF G\nNPTS= 3, DT= .01 SEC\n0.1 0.2\n0.3x\n"),
                      UK_MOTION_PEER, "g.at2:6: expected an acceleration in g, got \"0.3x\"");
    uk_test_remove_dir(dir);
}

static void test_table(void **state)
{
    (void)state;
    char *dir = uk_test_tmpdir();
    char text[8192];
    size_t len = (size_t)snprintf(text, sizeof text, "# t, a\n");
    for (int i = 0; i < 50; i++)
        len += (size_t)snprintf(text + len, sizeof text - len, "%.17g, %.17g\n", 0.1 * i, g_at(i));
    char *path = uk_test_write_file(dir, "a.csv", text);
    uk_motion *m = NULL;
    assert_int_equal(uk_motion_read(path, UK_MOTION_TABLE, &m), UK_OK);
    assert_int_equal(m->n, 50);
    for (size_t i = 0; i < m->n; i++) /* %.17g prints a double exactly: the same doubles back */
        assert_true(m->t[i] == 0.1 * (double)i && m->a[i] == g_at(i));
    assert_true(fabs(m->dt - 0.1) < 1e-15); /* evenly sampled: its step */
    uk_motion_destroy(&m);
    free(path);
    path = uk_test_write_file(dir, "b.csv", "0 0\n0.1 1\n0.3 2\n");
    assert_int_equal(uk_motion_read(path, UK_MOTION_TABLE, &m), UK_OK);
    assert_true(m->dt == 0.0); /* uneven: no step */
    uk_motion_destroy(&m);
    free(path);
    expect_read_error(uk_test_write_file(dir, "c.csv", "0 0\n"), UK_MOTION_TABLE,
                      "c.csv:1: expected at least two samples, got 1");
    uk_test_remove_dir(dir);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_knet),
        cmocka_unit_test(test_peer),
        cmocka_unit_test(test_table),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
