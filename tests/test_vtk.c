/* Tests of uk_vtk: files written by hand are read back by the VTK library's
 * own legacy reader (tests/support/vtk_check.py, run with /usr/bin/python3). */
#include "uk_test_support.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "uk_error.h"
#include "uk_mesh.h"
#include "uk_roof.h"
#include "uk_vtk.h"

#define CHECKER "/usr/bin/python3 tests/support/vtk_check.py"


/* Run the checker on `file` with `args`; fail with its output unless it exits 0. */
static void vtk_check(const char *file, const char *args)
{
    char cmd[4096];
    snprintf(cmd, sizeof cmd, CHECKER " '%s' %s 2>&1", file, args);
    char *out = NULL;
    int rc = uk_test_run(cmd, &out);
    if (rc != 0) fail_msg("vtk_check exited %d: %s", rc, out ? out : "");
    free(out);
}

/* The unit cube, 8 nodes, 12 outward triangles; bottom tagged bottom, top
 * surface, sides wall. */
static uk_mesh *cube(void)
{
    static const int32_t t[36] = {0, 2, 1, 0, 3, 2, 4, 5, 6, 4, 6, 7, 0, 1, 5, 0, 5, 4,
                                  1, 2, 6, 1, 6, 5, 2, 3, 7, 2, 7, 6, 3, 0, 4, 3, 4, 7};
    uk_mesh *m = NULL;
    assert_int_equal(uk_mesh_create(8, 12, &m), UK_OK);
    for (int i = 0; i < 8; i++) {
        m->nodes[3 * i] = (i == 1 || i == 2 || i == 5 || i == 6) ? 1.0 : 0.0;
        m->nodes[3 * i + 1] = (i == 2 || i == 3 || i == 6 || i == 7) ? 1.0 : 0.0;
        m->nodes[3 * i + 2] = i >= 4 ? 0.0 : -1.0;
    }
    memcpy(m->tris, t, sizeof t);
    for (int k = 0; k < 12; k++) m->tags[k] = k < 2 ? UK_TAG_BOTTOM : k < 4 ? UK_TAG_SURFACE : UK_TAG_WALL;
    assert_int_equal(uk_mesh_check(m), UK_OK);
    return m;
}

/* The third line of a legacy VTK file: ASCII or BINARY. */
static const char *header_encoding(const char *path)
{
    static char line[64];
    FILE *f = fopen(path, "rb");
    assert_non_null(f);
    for (int k = 0; k < 3; k++) assert_non_null(fgets(line, sizeof line, f));
    fclose(f);
    line[strcspn(line, "\r\n")] = '\0';
    return line;
}

static void test_mesh(void **state)
{
    (void)state;
    char *dir = uk_test_tmpdir();
    uk_mesh *m = cube();
    double phi[8], vel[24], p[12];
    for (int i = 0; i < 8; i++) phi[i] = 0.1 * i + 1.0 / 3.0;
    for (int i = 0; i < 24; i++) vel[i] = -0.5 * i;
    for (int k = 0; k < 12; k++) p[k] = 1000.0 * k;
    /* two scalars and two vectors: the second of each goes to a FIELD block */
    /* eta as float (a float32 series): the float of each value, exactly */
    uk_vtk_field pf[4] = {{"phi", 1, phi, 0}, {"velocity", 3, vel, 0}, {"eta", 1, phi, 1}, {"displacement", 3, vel, 0}};
    uk_vtk_field cf[1] = {{"pressure", 1, p, 0}};
    char *path = uk_test_join(dir, "mesh.vtk"), *tmp = uk_test_join(dir, "mesh.vtk.tmp");
    for (int enc = 0; enc < 2; enc++) {
        uk_vtk_style style = {"cube\nwith a newline", enc ? UK_VTK_ASCII : UK_VTK_BINARY, 0};
        assert_int_equal(uk_vtk_write_mesh(path, m, NULL, pf, 4, cf, 1, &style), UK_OK);
        assert_false(uk_test_exists(tmp));
        assert_string_equal(header_encoding(path), enc ? "ASCII" : "BINARY");
        /* both encodings: 1/3 + 0.1 comes back bit for bit (as a double; its float as a float) */
        char args[768];
        assert_true((double)(float)phi[1] != phi[1]);
        snprintf(args, sizeof args,
                 "--points 8 --cells 12 --arrays tag,phi,velocity,pressure --point-arrays phi,velocity,eta,displacement "
                 "--cell-arrays tag,pressure --cell-types 5 --value phi:1:%.17g --value eta:1:%.17g --value tag:0:1 "
                 "--value pressure:11:11000 --type phi:double --type eta:float --type velocity:double --type tag:int "
                 "--points-type double",
                 phi[1], (double)(float)phi[1]);
        vtk_check(path, args);
    }

    /* moved nodes, no fields */
    double moved[24];
    for (int i = 0; i < 24; i++) moved[i] = m->nodes[i] * 2.0;
    assert_int_equal(uk_vtk_write_mesh(path, m, moved, NULL, 0, NULL, 0, NULL), UK_OK);
    vtk_check(path, "--points 8 --cells 12 --cell-arrays tag --points-type double");
    /* float points (positions from float32 data), both encodings */
    for (int enc = 0; enc < 2; enc++) {
        uk_vtk_style f32 = {NULL, enc ? UK_VTK_ASCII : UK_VTK_BINARY, 1};
        assert_int_equal(uk_vtk_write_mesh(path, m, moved, NULL, 0, NULL, 0, &f32), UK_OK);
        vtk_check(path, "--points 8 --cells 12 --cell-arrays tag --points-type float");
    }

    /* errors: nothing (not even the .tmp) is left behind */
    char *bad = uk_test_join(dir, "bad.vtk"), *badtmp = uk_test_join(dir, "bad.vtk.tmp");
    phi[3] = NAN;
    uk_error_clear();
    assert_int_equal(uk_vtk_write_mesh(bad, m, NULL, pf, 2, NULL, 0, NULL), UK_ERR_NUMERIC);
    assert_non_null(strstr(uk_error_message(), "'phi'"));
    phi[3] = 0.0;
    uk_vtk_field spaced = {"wave height", 1, phi, 0};
    assert_int_equal(uk_vtk_write_mesh(bad, m, NULL, &spaced, 1, NULL, 0, NULL), UK_ERR_INPUT);
    uk_vtk_field taken = {"tag", 1, p, 0};
    assert_int_equal(uk_vtk_write_mesh(bad, m, NULL, NULL, 0, &taken, 1, NULL), UK_ERR_INPUT);
    char *nodir = uk_test_join(dir, "no-such-folder/mesh.vtk");
    assert_int_equal(uk_vtk_write_mesh(nodir, m, NULL, NULL, 0, NULL, 0, NULL), UK_ERR_IO);
    assert_false(uk_test_exists(bad));
    assert_false(uk_test_exists(badtmp));
    assert_false(uk_test_exists(nodir));

    remove(path);
    rmdir(dir);
    free(nodir);
    free(bad);
    free(badtmp);
    free(path);
    free(tmp);
    free(dir);
    uk_mesh_destroy(&m);
}

static void test_particles(void **state)
{
    (void)state;
    char *dir = uk_test_tmpdir();
    uk_roof *r = NULL;
    assert_int_equal(uk_roof_create(5, &r), UK_OK);
    for (int i = 0; i < 5; i++) {
        r->positions[3 * i] = 0.04 * i;
        r->positions[3 * i + 2] = -0.03;
        r->radii[i] = 0.02;
        r->layer[i] = i % 2;
        r->part[i] = i == 4 ? UK_PART_PONTOON : UK_PART_DECK;
    }
    double v[15];
    for (int i = 0; i < 15; i++) v[i] = 0.01 * i;
    uk_vtk_field pf[1] = {{"velocity", 3, v, 0}};
    char *path = uk_test_join(dir, "roof.vtk");
    assert_int_equal(uk_vtk_write_particles(path, r, NULL, pf, 1, NULL, NULL), UK_OK);
    vtk_check(path, "--points 5 --cells 5 --cell-types 1 --point-arrays radius,layer,part,velocity "
                    "--cell-arrays cell_kind --value radius:2:0.02 --value layer:3:1");

    /* with 4 bonds between neighbours and a bond force */
    int32_t pairs[8] = {0, 1, 1, 2, 2, 3, 3, 4};
    double force[4] = {1.5, -2.0, 0.0, 3.25};
    uk_vtk_field bf[1] = {{"bond_force", 1, force, 0}};
    uk_vtk_bonds bonds = {pairs, 4, bf, 1};
    for (int enc = 0; enc < 2; enc++) {
        uk_vtk_style style = {"roof at t = 0 s", enc ? UK_VTK_ASCII : UK_VTK_BINARY, 0};
        assert_int_equal(uk_vtk_write_particles(path, r, NULL, pf, 1, &bonds, &style), UK_OK);
        assert_string_equal(header_encoding(path), enc ? "ASCII" : "BINARY");
        vtk_check(path, "--points 5 --cells 9 --cell-types 1,3 --point-arrays radius,layer,velocity "
                        "--cell-arrays cell_kind,bond_force --value bond_force:8:3.25 --value bond_force:0:0 "
                        "--value cell_kind:5:1 --value velocity:4:0.12");
    }

    int32_t badpair[2] = {0, 5};
    uk_vtk_bonds badbonds = {badpair, 1, NULL, 0};
    assert_int_equal(uk_vtk_write_particles(path, r, NULL, NULL, 0, &badbonds, NULL), UK_ERR_INPUT);
    assert_true(uk_test_exists(path)); /* the earlier file stays untouched */

    remove(path);
    rmdir(dir);
    free(path);
    free(dir);
    uk_roof_destroy(&r);
}

static void test_series(void **state)
{
    (void)state;
    char *dir = uk_test_tmpdir();
    uk_mesh *m = cube();
    const char *names[3] = {"surface_0000.vtk", "surface_0001.vtk", "surface_0002.vtk"};
    const double times[3] = {0.0, 0.5, 1.0};
    for (int k = 0; k < 3; k++) {
        char *p = uk_test_join(dir, names[k]);
        assert_int_equal(uk_vtk_write_mesh(p, m, NULL, NULL, 0, NULL, 0, NULL), UK_OK);
        free(p);
    }
    char *series = uk_test_join(dir, "surface.vtk.series");
    assert_int_equal(uk_vtk_write_series(series, names, times, 3), UK_OK);
    vtk_check(series, "--files 3");

    /* the checker itself fails on a wrong count (and says so) */
    char cmd[4096], *out = NULL;
    snprintf(cmd, sizeof cmd, CHECKER " '%s' --files 4 2>&1", series);
    assert_int_equal(uk_test_run(cmd, &out), 1);
    assert_non_null(strstr(out, "vtk_check: FAIL"));
    free(out);
    char *p0 = uk_test_join(dir, names[0]);
    snprintf(cmd, sizeof cmd, CHECKER " '%s' --points 9 2>&1", p0);
    assert_int_equal(uk_test_run(cmd, &out), 1);
    assert_non_null(strstr(out, "8 points, expected 9"));
    free(out);

    double badt[1] = {INFINITY};
    assert_int_equal(uk_vtk_write_series(series, names, badt, 1), UK_ERR_NUMERIC);

    for (int k = 0; k < 3; k++) {
        char *p = uk_test_join(dir, names[k]);
        remove(p);
        free(p);
    }
    remove(series);
    rmdir(dir);
    free(p0);
    free(series);
    free(dir);
    uk_mesh_destroy(&m);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_mesh),
        cmocka_unit_test(test_particles),
        cmocka_unit_test(test_series),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
