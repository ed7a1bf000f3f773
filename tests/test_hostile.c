/* Hostile input (issue 18, docs/testing.md): files made by other tools or
 * damaged on disk, malformed scene numbers, a full disk.  Each test builds its
 * reproducer here (the HDF5 C API stands in for other tools) and asserts that
 * the library returns an error with one line naming the file and the cause,
 * or reads what a correct file holds. */
#include "uk_test_support.h"

#include <hdf5.h>
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include "uk_error.h"
#include "uk_geo_check.h"
#include "uk_guard.h"
#include "uk_h5io.h"
#include "uk_mesh.h"
#include "uk_roof_pack.h"
#include "uk_scene.h"


/* One line, naming `path`. */
static void expect_message(const char *path, const char *cause)
{
    const char *msg = uk_error_message();
    if (!strstr(msg, path)) fail_msg("message \"%s\" does not name %s", msg, path);
    if (cause && !strstr(msg, cause)) fail_msg("message \"%s\" lacks \"%s\"", msg, cause);
    if (strchr(msg, '\n')) fail_msg("message \"%s\" is not one line", msg);
}

/* A damaged case file made in place: the shared tetrahedron written by the
 * case writer, reopened with the HDF5 C API and `dataset` deleted, for the
 * test to write its damaged version into *f (then H5Fclose and case_refused). */
typedef struct {
    char *dir, *path;
    hid_t f;
} damaged_case;

static herr_t copy_attr(hid_t src, const char *name, const H5A_info_t *info, void *dst)
{
    (void)info;
    hid_t a = H5Aopen(src, name, H5P_DEFAULT), t = H5Aget_type(a), sp = H5Aget_space(a);
    unsigned char buf[256];
    assert_true(H5Tget_size(t) * (size_t)H5Sget_simple_extent_npoints(sp) <= sizeof buf);
    hid_t b = H5Acreate2(*(hid_t *)dst, name, t, sp, H5P_DEFAULT, H5P_DEFAULT);
    assert_true(H5Aread(a, t, buf) >= 0 && H5Awrite(b, t, buf) >= 0);
    H5Aclose(b);
    H5Sclose(sp);
    H5Tclose(t);
    H5Aclose(a);
    return 0;
}

/* `v18`: the case copied into a file of HDF5's earliest format (as other tools
 * write: chunk indexes that record each chunk's size, no metadata checksums),
 * where the test then writes. */
static void case_without(const char *dataset, int v18, damaged_case *c)
{
    c->dir = uk_test_tmpdir();
    c->path = uk_test_join(c->dir, "case.h5");
    uk_mesh *m = uk_test_tetra();
    assert_int_equal(uk_h5io_case_write(c->path, m, NULL, "x: 1\n", "x.yaml"), UK_OK);
    uk_mesh_destroy(&m);
    c->f = H5Fopen(c->path, H5F_ACC_RDWR, H5P_DEFAULT);
    assert_true(c->f >= 0);
    if (v18) {
        char *copy = uk_test_join(c->dir, "copy.h5");
        hid_t f = H5Fcreate(copy, H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
        assert_true(f >= 0 && H5Aiterate2(c->f, H5_INDEX_NAME, H5_ITER_INC, NULL, copy_attr, &f) >= 0);
        assert_true(H5Ocopy(c->f, "mesh", f, "mesh", H5P_DEFAULT, H5P_DEFAULT) >= 0);
        assert_true(H5Ocopy(c->f, "scene", f, "scene", H5P_DEFAULT, H5P_DEFAULT) >= 0);
        H5Fclose(c->f);
        c->f = f;
        assert_true(rename(copy, c->path) == 0);
        free(copy);
    }
    assert_true(H5Ldelete(c->f, dataset, H5P_DEFAULT) >= 0);
}

/* The case reader refuses the damaged file in one line holding `cause`, with
 * no mesh out and no HDF5 object left open; the file goes. */
static void case_refused(damaged_case *c, const char *cause)
{
    assert_true(H5Fclose(c->f) >= 0);
    uk_mesh *m = NULL;
    assert_int_equal(uk_h5io_case_read(c->path, &m, NULL, NULL, NULL), UK_ERR_INPUT);
    assert_null(m);
    expect_message(c->path, cause);
    assert_int_equal(uk_h5io_open_objects(), 0);
    remove(c->path);
    rmdir(c->dir);
    free(c->path);
    free(c->dir);
}

/* ---- item 1: a dataset of rank 20 (HDF5 allows 32) ------------------------- */

static void test_rank_20(void **state)
{
    (void)state;
    damaged_case c;
    case_without("/mesh/nodes", 0, &c);
    hsize_t dims[20];
    for (int i = 0; i < 20; i++) dims[i] = 1;
    hid_t sp = H5Screate_simple(20, dims, NULL);
    hid_t ds = H5Dcreate2(c.f, "/mesh/nodes", H5T_IEEE_F64LE, sp, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    assert_true(ds >= 0);
    H5Dclose(ds);
    H5Sclose(sp);
    case_refused(&c, "/mesh/nodes has rank 20, expected 2");
}

/* ---- found by fuzz/fuzz_h5.c: a chunk shorter than its dataset's shape ------- */

/* A damaged file whose /mesh/triangle_tags lost its filter pipeline keeps a
 * 32-byte compressed chunk for 4 x n_tris bytes: libhdf5 1.10 copies the whole
 * chunk size from it (a heap over-read under ASan, garbage tags without).
 * Made here with a direct chunk write of a short chunk into an unfiltered
 * dataset of a file in the earliest format (the latest format, the case
 * writer's, records no size for an unfiltered chunk); the reader must refuse
 * it in one line. */
static void test_short_chunk(void **state)
{
    (void)state;
    damaged_case c;
    case_without("/mesh/triangle_tags", 1, &c);
    uk_mesh *m = uk_test_tetra();
    hsize_t n = m->n_tris;
    uk_mesh_destroy(&m);
    hid_t sp = H5Screate_simple(1, &n, NULL), dcpl = H5Pcreate(H5P_DATASET_CREATE);
    assert_true(H5Pset_chunk(dcpl, 1, &n) >= 0);
    hid_t ds = H5Dcreate2(c.f, "/mesh/triangle_tags", H5T_STD_I32LE, sp, H5P_DEFAULT, dcpl, H5P_DEFAULT);
    assert_true(ds >= 0);
    const hsize_t offset[1] = {0};
    const unsigned char shorter[2] = {0, 0};
    assert_true(H5Dwrite_chunk(ds, H5P_DEFAULT, 0, offset, sizeof shorter, shorter) >= 0);
    H5Dclose(ds);
    H5Pclose(dcpl);
    H5Sclose(sp);
    case_refused(&c, "/mesh/triangle_tags is damaged: chunk 0 holds 2 bytes unfiltered");
}

/* ---- item 12: variable-length UTF-8 strings (h5py's default) ---------------- */

static hid_t vlen_utf8(void)
{
    hid_t t = H5Tcopy(H5T_C_S1);
    assert_true(H5Tset_size(t, H5T_VARIABLE) >= 0 && H5Tset_cset(t, H5T_CSET_UTF8) >= 0);
    return t;
}

static void test_vlen_utf8_strings(void **state)
{
    (void)state;
    char *dir = uk_test_tmpdir();
    char *path = uk_test_join(dir, "case.h5");
    uk_mesh *m = uk_test_tetra(), *m2 = NULL;
    assert_int_equal(uk_h5io_case_write(path, m, NULL, "old\n", "x.yaml"), UK_OK);
    /* rewrite /scene/text and tag_names as h5py writes a Python str */
    const char *text = "tank: {shape: cylinder} # 浮き屋根\n";
    const char *names = "roof,surface,bottom,wall"; /* reordered: the names decide */
    hid_t f = H5Fopen(path, H5F_ACC_RDWR, H5P_DEFAULT);
    assert_true(f >= 0);
    hid_t t = vlen_utf8(), sp = H5Screate(H5S_SCALAR);
    assert_true(H5Ldelete(f, "/scene/text", H5P_DEFAULT) >= 0);
    hid_t ds = H5Dcreate2(f, "/scene/text", t, sp, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    assert_true(ds >= 0 && H5Dwrite(ds, t, H5S_ALL, H5S_ALL, H5P_DEFAULT, &text) >= 0);
    H5Dclose(ds);
    ds = H5Dopen2(f, "/mesh/triangle_tags", H5P_DEFAULT);
    assert_true(H5Adelete(ds, "tag_names") >= 0);
    hid_t a = H5Acreate2(ds, "tag_names", t, sp, H5P_DEFAULT, H5P_DEFAULT);
    assert_true(a >= 0 && H5Awrite(a, t, &names) >= 0);
    H5Aclose(a);
    H5Dclose(ds);
    H5Sclose(sp);
    H5Tclose(t);
    H5Fclose(f);
    char *got = NULL;
    if (uk_h5io_case_read(path, &m2, NULL, &got, NULL) != UK_OK) fail_msg("%s", uk_error_message());
    assert_string_equal(got, text);
    for (int i = 0; i < 4; i++) assert_int_equal(m2->tags[i], 3 - i); /* stored i means names[i] */
    free(got);
    uk_mesh_destroy(&m2);

    /* a list of strings where one is expected: an error, not an overrun */
    f = H5Fopen(path, H5F_ACC_RDWR, H5P_DEFAULT);
    hsize_t n = 3;
    const char *three[3] = {"a", "b", "c"};
    t = vlen_utf8();
    sp = H5Screate_simple(1, &n, NULL);
    assert_true(H5Ldelete(f, "/scene/text", H5P_DEFAULT) >= 0);
    ds = H5Dcreate2(f, "/scene/text", t, sp, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    assert_true(ds >= 0 && H5Dwrite(ds, t, H5S_ALL, H5S_ALL, H5P_DEFAULT, three) >= 0);
    H5Dclose(ds);
    H5Sclose(sp);
    H5Tclose(t);
    H5Fclose(f);
    got = NULL;
    assert_int_equal(uk_h5io_case_read(path, NULL, NULL, &got, NULL), UK_ERR_INPUT);
    assert_null(got);
    expect_message(path, "/scene/text holds 3 strings, expected one");
    remove(path);
    rmdir(dir);
    free(path);
    free(dir);
    uk_mesh_destroy(&m);
}

/* ---- items 2 and 13: damaged results files end at once ---------------------- */

static const uk_h5io_series series[2] = {
    {"energy", 0, {0}, "J", "total energy", 0},
    {"eta", 1, {3}, "m", "wave height", 0},
};

static void demo(int k, double *e, double eta[3])
{
    *e = 1.0 + k;
    for (int i = 0; i < 3; i++) eta[i] = 0.25 * k + i;
}

/* Write records 0..n-1; close unless `crash` (then the child exits without closing). */
static void write_results(const char *path, int n, int crash)
{
    pid_t pid = fork();
    assert_true(pid >= 0);
    if (pid == 0) {
        uk_h5io_results *res = NULL;
        if (uk_h5io_results_create(path, NULL, series, 2, &res) != UK_OK) _exit(2);
        double e, eta[3];
        const double *data[2] = {&e, eta};
        for (int k = 0; k < n; k++) {
            demo(k, &e, eta);
            if (uk_h5io_results_append(res, 0.5 * k, data) != UK_OK) _exit(3);
        }
        if (!crash && uk_h5io_results_close(&res) != UK_OK) _exit(4);
        _exit(0);
    }
    int st = 0;
    assert_int_equal(waitpid(pid, &st, 0), pid);
    assert_true(WIFEXITED(st) && WEXITSTATUS(st) == 0);
}

static unsigned char *slurp(const char *path, size_t *n)
{
    FILE *f = fopen(path, "rb");
    assert_non_null(f);
    fseek(f, 0, SEEK_END);
    *n = (size_t)ftell(f);
    rewind(f);
    unsigned char *b = malloc(*n);
    assert_true(fread(b, 1, *n, f) == *n);
    fclose(f);
    return b;
}

/* Open and read every record of every series: either an error naming the file, or data. */
static int read_everything(const char *path)
{
    uk_h5io_reader *rd = NULL;
    int st = uk_h5io_reader_open(path, &rd);
    for (size_t k = 0; st == UK_OK && k < uk_h5io_reader_records(rd); k++) {
        double t, e, eta[3];
        st = uk_h5io_reader_time(rd, k, &t);
        if (st == UK_OK) st = uk_h5io_reader_read(rd, "energy", k, &e, 1);
        if (st == UK_OK) st = uk_h5io_reader_read(rd, "eta", k, eta, 3);
    }
    uk_h5io_reader_close(&rd);
    if (st != UK_OK) expect_message(path, NULL);
    return st;
}

/* About `flips` copies of src, each with one byte flipped, evenly over the file. */
static void flip_each(const char *dir, const char *src, size_t flips, int *failures)
{
    size_t n = 0;
    unsigned char *orig = slurp(src, &n);
    size_t step = n / flips + 1;
    char *bad = uk_test_join(dir, "bad.h5");
    for (size_t off = 0; off < n; off += step) {
        FILE *f = fopen(bad, "wb");
        orig[off] ^= 0xff;
        assert_true(fwrite(orig, 1, n, f) == n);
        orig[off] ^= 0xff;
        fclose(f);
        if (read_everything(bad) != UK_OK) (*failures)++;
    }
    remove(bad);
    free(bad);
    free(orig);
}

static void test_damaged_results(void **state)
{
    (void)state;
    char *dir = uk_test_tmpdir();
    char *good = uk_test_join(dir, "good.h5"), *crashed = uk_test_join(dir, "crashed.h5");
    write_results(good, 6, 0);
    write_results(crashed, 6, 1);
    assert_int_equal(read_everything(good), UK_OK);
    assert_int_equal(read_everything(crashed), UK_OK);

    /* the superblock's checksum damaged: the reproducer that hung */
    size_t n = 0;
    unsigned char *b = slurp(good, &n);
    b[30] ^= 0xff;
    b[31] ^= 0xff;
    char *bad = uk_test_join(dir, "bad.h5");
    FILE *f = fopen(bad, "wb");
    assert_true(fwrite(b, 1, n, f) == n);
    fclose(f);
    free(b);
    uk_h5io_reader *rd = NULL;
    assert_int_equal(uk_h5io_reader_open(bad, &rd), UK_ERR_INPUT);
    expect_message(bad, "damaged or truncated");
    remove(bad);

    /* 150 bytes spread over the file flipped in turn, of a closed and of a crashed file */
    int failures = 0;
    flip_each(dir, good, 150, &failures);
    flip_each(dir, crashed, 150, &failures);
    assert_true(failures > 0); /* some flips do hit checked metadata */
    /* every error path closed what it opened (tests/lsan.supp leaves libhdf5's own leaks out) */
    assert_int_equal(uk_h5io_open_objects(), 0);
    remove(good);
    remove(crashed);
    rmdir(dir);
    free(bad);
    free(good);
    free(crashed);
    free(dir);
}

/* ---- item 4: a scene number is a whole YAML number -------------------------- */

static void scene_error(const char *key_line, const char *value, const char *expected)
{
    char text[1024];
    snprintf(text, sizeof text,
             "tank:\n  shape: cylinder\n  radius: 0.5\n  liquid_depth: 0.3\n  height: 1.0\n"
             "time:\n  end: 1.0\nroof:\n  type: plate\n  particle_radius: 0.02\n  density: 500\n"
             "%s: %s\n",
             key_line, value);
    uk_scene *s = NULL;
    int st = uk_scene_load_text(text, "bad.yaml", ".", &s);
    if (st == UK_OK) fail_msg("\"%s: %s\" was accepted", key_line, value);
    assert_null(s);
    expect_message("bad.yaml:", expected);
}

static void test_malformed_numbers(void **state)
{
    (void)state;
    const char *floats[] = {"1,5", "1.0abc", "0.6.1", "6e-1x", "0.6 m", "0x0.6", "1e", ".", "--1", "1e+"};
    for (size_t i = 0; i < sizeof floats / sizeof *floats; i++) {
        char want[128];
        snprintf(want, sizeof want, "bad.yaml:12:12: roof.rim_gap: expected a non-negative length in m, got \"%s\"",
                 floats[i]);
        scene_error("  rim_gap", floats[i], want);
    }
    const char *ints[] = {"3.7", "3e0", "0x3", "03", "3 layers", "+"};
    for (size_t i = 0; i < sizeof ints / sizeof *ints; i++) {
        char want[128];
        snprintf(want, sizeof want, "roof.layers: expected a whole number of layers >= 1, got \"%s\" (not a whole number)",
                 ints[i]);
        scene_error("  layers", ints[i], want);
    }
    /* a time of "1,5" is not 1 s */
    uk_scene *s = NULL;
    assert_int_not_equal(uk_scene_load_text("tank: {shape: cylinder, radius: 0.5, liquid_depth: 0.3, height: 1}\n"
                                            "time:\n  end: 1,5\n",
                                            "bad.yaml", ".", &s),
                         UK_OK);
    expect_message("bad.yaml:3:8: time.end", "got \"1,5\"");
    /* well-formed numbers still load, with their exact values */
    assert_int_equal(uk_scene_load_text("tank: {shape: cylinder, radius: 5e-1, liquid_depth: .3, height: +1.}\n"
                                        "time: {end: 1.5E0}\nroof: {type: plate, particle_radius: 0.02, "
                                        "density: 500, layers: 2}\nexcitation: {type: none, axis: [1, -0.0, 0]}\n",
                                        "good.yaml", ".", &s),
                     UK_OK);
    assert_true(s->tank.radius == 0.5 && s->tank.liquid_depth == 0.3 && s->tank.height == 1.0);
    assert_true(s->time.end == 1.5 && s->roof.layers == 2);
    uk_scene_destroy(&s);
    /* the axis vector too */
    assert_int_not_equal(uk_scene_load_text("tank: {shape: cylinder, radius: 0.5, liquid_depth: 0.3, height: 1}\n"
                                            "time: {end: 1}\nexcitation: {type: none, axis: [0x1, 0, 0]}\n",
                                            "bad.yaml", ".", &s),
                         UK_OK);
    expect_message("bad.yaml:3:", "excitation.axis[0]: expected a number, got \"0x1\"");
}


/* ---- item 3: a .geo file may not run commands ------------------------------- */

static void geo_refused(const char *dir, const char *text, const char *expected)
{
    char *main_geo = uk_test_write_file(dir, "tank.geo", text);
    assert_int_equal(uk_geo_check(main_geo), UK_ERR_INPUT);
    expect_message(expected, NULL);
    free(main_geo);
}

static void test_geo_commands(void **state)
{
    (void)state;
    char *dir = uk_test_tmpdir();
    char *tank = uk_test_join(dir, "tank.geo");
    char want[512];
    const char *words[] = {"System", "SystemCall", "NonBlockingSystemCall", "OnelabRun", "Print", "Save",
                           "CreateDir", "Sleep"};
    for (size_t k = 0; k < sizeof words / sizeof *words; k++) {
        char text[256];
        snprintf(text, sizeof text, "// %s in a comment is fine\nPoint(1) = {0, 0, 0};\n\n  %s \"x\";\n", words[k],
                 words[k]);
        snprintf(want, sizeof want, "%s:4: %s ", tank, words[k]);
        geo_refused(dir, text, want);
    }
    snprintf(want, sizeof want, "%s:2: Exit ends the program", tank);
    geo_refused(dir, "a = 1; /* Exit; */\nExit;\n", want);
    snprintf(want, sizeof want, "%s:1: Abort", tank);
    geo_refused(dir, "Abort;\n", want);
    snprintf(want, sizeof want, "%s:3: Printf to a file", tank);
    geo_refused(dir, "Printf(\"a %g\", 1);\n\nPrintf(\"b (%g)\", 2) >> \"log.txt\";\n", want);
    /* an Included file is checked, and named */
    char *inc = uk_test_write_file(dir, "part.geo", "x = 2;\nSystemCall StrCat(\"rm \", \"-rf\");\n");
    snprintf(want, sizeof want, "%s:2: SystemCall runs a shell command", inc);
    geo_refused(dir, "Include \"part.geo\";\n", want);
    snprintf(want, sizeof want, "%s:1: Merge of a computed file name", tank);
    geo_refused(dir, "Merge StrCat(\"pa\", \"rt.geo\");\n", want);
    geo_refused(dir, "Include \"tank.geo\";\n", "nested more than 16 deep");
    /* geometry, options named like commands, strings and other formats pass */
    char *ok = uk_test_write_file(dir, "ok.geo",
                                  "Print.Width = 10; Mesh.SaveAll = 0; s = \"System\";\n"
                                  "Printf(\"r = %g\", 0.5);\nMerge \"shape.step\";\nPoint(1) = {0, 0, 0};\n");
    if (uk_geo_check(ok) != UK_OK) fail_msg("%s", uk_error_message());
    remove(ok);
    remove(inc);
    remove(tank);
    rmdir(dir);
    free(ok);
    free(inc);
    free(tank);
    free(dir);
}

/* ---- item 8: a blown-up run stops with a diagnosis -------------------------- */

static void test_guard(void **state)
{
    (void)state;
    uk_scene scene;
    memset(&scene, 0, sizeof scene);
    scene.file = "tank.yaml";
    scene.tank.height = 1.0;
    scene.tank.liquid_depth = 0.5; /* wall top 0.5 m above the still level */
    double nodes[9] = {0, 0, 0, 0.5, 0, 0, 0, 0.5, 0}, zero[3] = {0}, eta[3] = {0.01, -0.02, 0.03}, vel[9] = {0};
    uk_surface_fields f = {nodes, zero, zero, eta, zero, vel, {1.0, 2.0, 3.0}, 0.4};
    uk_guard g;
    uk_guard_init(&g, &scene);
    assert_int_equal(uk_guard_liquid(&g, &f, 3, 0, 0.0), UK_OK);
    f.volume = 0.4 * (1.0 + 0.009); /* within 1 % */
    assert_int_equal(uk_guard_liquid(&g, &f, 3, 10, 0.1), UK_OK);
    f.volume = 0.4 * (1.0 - 0.118); /* the -11.8 % of the issue */
    assert_int_equal(uk_guard_liquid(&g, &f, 3, 20, 0.2), UK_ERR_NUMERIC);
    expect_message("tank.yaml: step 20, t = 0.2 s: the liquid volume drifted by -11.8 %", NULL);
    f.volume = 0.4;
    eta[1] = 0.5001; /* above the wall top */
    assert_int_equal(uk_guard_liquid(&g, &f, 3, 30, 0.3), UK_ERR_NUMERIC);
    expect_message("step 30, t = 0.3 s: the wave leaves the tank: eta = 0.5001 m at node 1 (0.5, 0)", NULL);
    eta[1] = 0.0;
    vel[7] = NAN;
    assert_int_equal(uk_guard_liquid(&g, &f, 3, 40, 0.4), UK_ERR_NUMERIC);
    expect_message("step 40, t = 0.4 s: velocity at node 2 is not finite", NULL);
    vel[7] = 0.0;
    f.energy[0] = INFINITY;
    assert_int_equal(uk_guard_liquid(&g, &f, 3, 50, 0.5), UK_ERR_NUMERIC);
    expect_message("step 50, t = 0.5 s: the liquid's kinetic energy is inf J", NULL);
}

/* ---- items 6 and 7: a full disk (a file size limit stands in for it) -------- */

/* Value i of record k: k plus random bits (a splitmix64 hash of k and i), so
 * that the filters cannot compress the records below their 160 kB. */
static double noisy(int k, int i)
{
    uint64_t z = (uint64_t)k * 0x9e3779b97f4a7c15u + (uint64_t)i * 0xbf58476d1ce4e5b9u + 1u;
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9u;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebu;
    z ^= z >> 31;
    return k + (double)(z >> 11) * 0x1p-53;
}

static void test_disk_full(void **state)
{
    (void)state;
    char *dir = uk_test_tmpdir();
    char *path = uk_test_join(dir, "full.h5");
    /* a series of 20000 values per record: 160 kB a record, about 1.3 MB allowed */
    static const uk_h5io_series big[1] = {{"field", 1, {20000}, "m", "a large record", 0}};
    pid_t pid = fork();
    assert_true(pid >= 0);
    if (pid == 0) {
        signal(SIGXFSZ, SIG_IGN); /* writes past the limit fail with EFBIG, like ENOSPC */
        struct rlimit lim = {1300000, 1300000};
        if (setrlimit(RLIMIT_FSIZE, &lim) != 0) _exit(10);
        uk_h5io_results *res = NULL;
        if (uk_h5io_results_create(path, NULL, big, 1, &res) != UK_OK) _exit(11);
        static double field[20000];
        const double *data[1] = {field};
        int k = 0;
        for (; k < 100; k++) {
            for (int i = 0; i < 20000; i++) field[i] = noisy(k, i);
            if (uk_h5io_results_append(res, 0.5 * k, data) != UK_OK) break;
        }
        if (k == 100) _exit(12); /* the limit was never reached */
        char msg[UK_ERROR_MESSAGE_MAX + 64];
        snprintf(msg, sizeof msg, "%d\n%s", k, uk_error_message());
        free(uk_test_write_file(dir, "msg.txt", msg));
        uk_h5io_results_close(&res); /* may fail too; the records flushed stay */
        _exit(0);
    }
    int st = 0;
    assert_int_equal(waitpid(pid, &st, 0), pid);
    if (!WIFEXITED(st) || WEXITSTATUS(st) != 0) fail_msg("the writer ended with status %d", st);
    /* every record the file counts holds what was written: none is left with zeros */
    uk_h5io_reader *rd = NULL;
    if (uk_h5io_reader_open(path, &rd) != UK_OK) fail_msg("%s", uk_error_message());
    size_t n = uk_h5io_reader_records(rd);
    assert_true(n >= 1);
    static double got[20000];
    for (size_t k = 0; k < n; k++) {
        double t;
        assert_int_equal(uk_h5io_reader_time(rd, k, &t), UK_OK);
        assert_true(t == 0.5 * (double)k);
        assert_int_equal(uk_h5io_reader_read(rd, "field", k, got, 20000), UK_OK);
        for (int i = 0; i < 20000; i += 997) assert_true(got[i] == noisy((int)k, i)); /* exact: float64 */
    }
    uk_h5io_reader_close(&rd);
    remove(path);
    /* the writer's message: the record that did not fit, the file, the cause */
    char *msg_path = uk_test_join(dir, "msg.txt"), *msg = NULL;
    char cmd[4200];
    snprintf(cmd, sizeof cmd, "cat '%s'", msg_path);
    assert_int_equal(uk_test_run(cmd, &msg), 0);
    char want[64];
    snprintf(want, sizeof want, "cannot write record %zu: File too large", n);
    if (!strstr(msg, want) || !strstr(msg, path)) fail_msg("%zu records, message: %s", n, msg);
    remove(msg_path);
    free(msg_path);
    free(msg);

    /* a file that cannot be started is not left behind */
    pid = fork();
    assert_true(pid >= 0);
    if (pid == 0) {
        signal(SIGXFSZ, SIG_IGN);
        struct rlimit lim = {20000, 20000};
        if (setrlimit(RLIMIT_FSIZE, &lim) != 0) _exit(10);
        uk_h5io_results *res = NULL;
        if (uk_h5io_results_create(path, NULL, big, 1, &res) == UK_OK) _exit(11);
        _exit(strstr(uk_error_message(), path) ? 0 : 12);
    }
    assert_int_equal(waitpid(pid, &st, 0), pid);
    if (!WIFEXITED(st) || WEXITSTATUS(st) != 0) fail_msg("the writer ended with status %d", st);
    assert_false(uk_test_exists(path));
    rmdir(dir);
    free(path);
    free(dir);
}

/* ---- items 9 and 10: work is bounded before it starts ----------------------- */

static void test_particle_limit(void **state)
{
    (void)state;
    const char *radii[] = {"1e-300", "1e-4"};
    for (int k = 0; k < 2; k++) {
        char text[512];
        snprintf(text, sizeof text,
                 "tank: {shape: cylinder, radius: 0.5, liquid_depth: 0.3, height: 1}\ntime: {end: 1}\n"
                 "roof: {type: plate, particle_radius: %s, density: 500}\n", radii[k]);
        uk_scene *s = NULL;
        if (uk_scene_load_text(text, "roof.yaml", ".", &s) != UK_OK) fail_msg("%s", uk_error_message());
        uk_roof *roof = NULL;
        assert_int_equal(uk_roof_pack(s, &roof), UK_ERR_INPUT);
        assert_null(roof);
        /* 1e-4 m: pi 0.5^2 / (2e-4)^2 = 1.96e7 particles in one layer */
        expect_message("roof.yaml:3:", k == 0 ? "1e-300 m packs about inf particles" : "0.0001 m packs about 1.96e+07");
        expect_message("roof.max_particles = 100000", NULL);
        /* the limit is a key */
        uk_scene_destroy(&s);
    }
    uk_scene *s = NULL;
    assert_int_equal(uk_scene_load_text("tank: {shape: cylinder, radius: 0.5, liquid_depth: 0.3, height: 1}\n"
                                        "time: {end: 1}\nroof: {type: plate, particle_radius: 0.05, density: 500, "
                                        "max_particles: 10}\n", "roof.yaml", ".", &s), UK_OK);
    uk_roof *roof = NULL;
    assert_int_equal(uk_roof_pack(s, &roof), UK_ERR_INPUT); /* pi 0.45^2 / 0.1^2 = 64 > 10 */
    expect_message("more than roof.max_particles = 10", NULL);
    uk_scene_destroy(&s);
}

/* 64k probes: the reader's lookups and the repeated-name check are not pairwise any more */
static void test_many_probes(void **state)
{
    (void)state;
    const size_t n = 65536;
    size_t cap = 128 + 40 * n, len = 0;
    char *text = malloc(cap);
    len += (size_t)snprintf(text + len, cap - len, "tank: {shape: cylinder, radius: 0.5, liquid_depth: 0.3, "
                            "height: 1}\ntime: {end: 1}\noutput:\n  probes:\n");
    for (size_t i = 0; i < n; i++)
        len += (size_t)snprintf(text + len, cap - len, "    - {name: p%zu, x: 0.0, y: %.3f}\n",
                                i == n - 1 ? (size_t)7 : i, 0.4 * (double)i / (double)n);
    uk_scene *s = NULL;
    assert_int_not_equal(uk_scene_load_text(text, "probes.yaml", ".", &s), UK_OK);
    /* the last probe repeats p7: named at its own line (the header is 4 lines) */
    char want[128];
    snprintf(want, sizeof want, "probes.yaml:%zu:14: output.probes[%zu].name: the name \"p7\" is used twice", n + 4,
             n - 1);
    expect_message(want, NULL);
    /* renamed, all load, and each probe reads back at its place */
    char *last = strstr(text + len - 40, "name: p7,");
    assert_non_null(last);
    memcpy(last, "name: q7,", 9);
    if (uk_scene_load_text(text, "probes.yaml", ".", &s) != UK_OK) fail_msg("%s", uk_error_message());
    assert_int_equal(s->output.n_probes, n);
    assert_string_equal(s->output.probes[12345].name, "p12345");
    char y[32];
    snprintf(y, sizeof y, "%.3f", 0.4 * 12345.0 / (double)n);
    assert_true(s->output.probes[12345].y == strtod(y, NULL)); /* exact: the same decimal text */
    const uk_scene_location *w = uk_scene_where(s, "output.probes[40000].y");
    assert_non_null(w);
    assert_int_equal(w->line, 40000 + 5);
    uk_scene_destroy(&s);
    free(text);
}

/* ---- item 13: messages keep their location and stay one printable line ------ */

static void test_messages(void **state)
{
    (void)state;
    const char *base = "tank:\n  shape: cylinder\n  radius: 0.5\n  liquid_depth: 0.3\n  height: 1\ntime:\n  end: 1\n";
    size_t cap = strlen(base) + 6000;
    char *text = malloc(cap);
    int n = snprintf(text, cap, "%sfluid: ", base);
    memset(text + n, 'x', 5000); /* a 5 kB value */
    snprintf(text + n + 5000, cap - (size_t)n - 5000, "\n");
    uk_scene *s = NULL;
    assert_int_equal(uk_scene_load_text(text, "long.yaml", ".", &s), UK_ERR_INPUT);
    expect_message("long.yaml:8:8: fluid: expected one of bem, hydrostatic, got \"xxxx", NULL);
    /* a newline and a bell in a value are escaped, not echoed */
    snprintf(text, cap, "%sgravity: \"1\\n2\\a\"\n", base);
    assert_int_equal(uk_scene_load_text(text, "nl.yaml", ".", &s), UK_ERR_INPUT);
    expect_message("nl.yaml:8:10: gravity: expected a positive acceleration in m/s^2, got \"1\\n2\\x07\"", NULL);
    free(text);
    /* generally: every message is one line, whatever its arguments hold */
    uk_error_set(UK_ERR_INPUT, __FILE__, __LINE__, "a\tb\r\n%s", "c\x01");
    assert_string_equal(uk_error_message(), "a\\tb\\r\\nc\\x01");
    /* and a message may quote the message before it (it was formatted into its own buffer) */
    uk_error_set(UK_ERR_INPUT, __FILE__, __LINE__, "first reason");
    uk_error_set(UK_ERR_NUMERIC, __FILE__, __LINE__, "stage 2: %s (%s)", uk_error_message(), uk_error_message());
    assert_string_equal(uk_error_message(), "stage 2: first reason (first reason)");
}

/* ---- item 14: Fletcher-32 checksums: a damaged value fails to read ----------- */

/* File offset of the middle of the first chunk of dataset `name` in `path`
 * (its bytes are compressed: any byte of them is one of the values'). */
static haddr_t chunk_middle(const char *path, const char *name)
{
    hid_t f = H5Fopen(path, H5F_ACC_RDONLY, H5P_DEFAULT);
    hid_t ds = H5Dopen2(f, name, H5P_DEFAULT);
    hid_t dcpl = H5Dget_create_plist(ds);
    const int nf = H5Pget_nfilters(dcpl); /* (shuffle, deflate,) then the checksum */
    unsigned flags = 0, cd[4];
    size_t ncd = 4;
    assert_true(nf >= 1 && H5Pget_filter2(dcpl, (unsigned)nf - 1, &flags, &ncd, cd, 0, NULL, NULL) == H5Z_FILTER_FLETCHER32);
    hsize_t off[4];
    unsigned mask = 0;
    haddr_t addr = 0;
    hsize_t size = 0;
    hid_t sp = H5Dget_space(ds);
    assert_true(H5Dget_chunk_info(ds, sp, 0, off, &mask, &addr, &size) >= 0);
    H5Sclose(sp);
    H5Pclose(dcpl);
    H5Dclose(ds);
    H5Fclose(f);
    assert_true(size > 8);
    return addr + size / 2;
}

static void flip_at(const char *path, haddr_t at)
{
    FILE *f = fopen(path, "r+b");
    assert_non_null(f);
    assert_int_equal(fseek(f, (long)at, SEEK_SET), 0);
    int c = fgetc(f);
    assert_int_equal(fseek(f, (long)at, SEEK_SET), 0);
    fputc(c ^ 0x10, f);
    fclose(f);
}

static void test_checksums(void **state)
{
    (void)state;
    char *dir = uk_test_tmpdir();
    char *path = uk_test_join(dir, "case.h5");
    uk_mesh *m = uk_test_tetra(), *m2 = NULL;
    assert_int_equal(uk_h5io_case_write(path, m, NULL, "x: 1\n", "x.yaml"), UK_OK);
    flip_at(path, chunk_middle(path, "/mesh/nodes")); /* one bit of the nodes */
    assert_int_equal(uk_h5io_case_read(path, &m2, NULL, NULL, NULL), UK_ERR_INPUT);
    assert_null(m2);
    expect_message(path, "cannot read /mesh/nodes");
    remove(path);

    char *res = uk_test_join(dir, "results.h5");
    write_results(res, 4, 0);
    flip_at(res, chunk_middle(res, "/results/eta")); /* the chunk of records 0..3 */
    uk_h5io_reader *rd = NULL;
    if (uk_h5io_reader_open(res, &rd) != UK_OK) fail_msg("%s", uk_error_message());
    double eta[3];
    assert_int_equal(uk_h5io_reader_read(rd, "eta", 2, eta, 3), UK_ERR_INPUT);
    expect_message(res, "cannot read record 2 of series 'eta'");
    uk_h5io_reader_close(&rd);
    remove(res);
    rmdir(dir);
    free(res);
    free(path);
    free(dir);
    uk_mesh_destroy(&m);
}

/* ---- found by fuzz/fuzz_h5.c: damaged metadata of a case file ------------- */

/* Case files were written in HDF5's earliest format, whose object headers
 * carry no checksum: the fuzzer's damaged attribute messages of the root
 * group made libhdf5 1.10.8 over-read a heap buffer (ASan) and segfault in
 * H5Aexists, and other flips read as wrong names and numbers.  Now in the
 * latest format (checksummed metadata, as results files): every byte of the
 * case file flipped in turn is refused in one line or reads back the mesh and
 * scene file name written (the scene text is a dataset without chunks, so
 * without a checksum: not compared). */
static void test_case_metadata(void **state)
{
    (void)state;
    char *dir = uk_test_tmpdir();
    char *path = uk_test_join(dir, "case.h5"), *bad = uk_test_join(dir, "bad.h5");
    uk_mesh *m = uk_test_tetra();
    assert_int_equal(uk_h5io_case_write(path, m, NULL, "x: 1\n", "scene.yaml"), UK_OK);
    size_t n = 0, refused = 0, same = 0;
    unsigned char *orig = slurp(path, &n);
    for (size_t off = 0; off < n; off++) {
        FILE *f = fopen(bad, "wb");
        orig[off] ^= 0xff;
        assert_true(fwrite(orig, 1, n, f) == n);
        orig[off] ^= 0xff;
        fclose(f);
        uk_mesh *m2 = NULL;
        char *name = NULL;
        if (uk_h5io_case_read(bad, &m2, NULL, NULL, &name) != UK_OK) {
            expect_message(bad, NULL);
            refused++;
            continue;
        }
        if (strcmp(name, "scene.yaml") != 0 || m2->n_nodes != m->n_nodes || m2->n_tris != m->n_tris ||
            memcmp(m2->nodes, m->nodes, 3 * m->n_nodes * sizeof *m->nodes) != 0 ||
            memcmp(m2->tris, m->tris, 3 * m->n_tris * sizeof *m->tris) != 0 ||
            memcmp(m2->tags, m->tags, m->n_tris * sizeof *m->tags) != 0)
            fail_msg("byte %zu of %zu flipped: read without complaint as a different case (file '%s')", off, n, name);
        same++;
        uk_mesh_destroy(&m2);
        free(name);
    }
    print_message("case file of %zu bytes: %zu flips refused, %zu read the same\n", n, refused, same);
    assert_true(refused > n / 2);
    assert_int_equal(uk_h5io_open_objects(), 0);
    free(orig);
    remove(bad);
    remove(path);
    rmdir(dir);
    free(bad);
    free(path);
    free(dir);
    uk_mesh_destroy(&m);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_rank_20),
        cmocka_unit_test(test_short_chunk),
        cmocka_unit_test(test_vlen_utf8_strings),
        cmocka_unit_test(test_damaged_results),
        cmocka_unit_test(test_malformed_numbers),
        cmocka_unit_test(test_geo_commands),
        cmocka_unit_test(test_guard),
        cmocka_unit_test(test_disk_full),
        cmocka_unit_test(test_particle_limit),
        cmocka_unit_test(test_many_probes),
        cmocka_unit_test(test_messages),
        cmocka_unit_test(test_checksums),
        cmocka_unit_test(test_case_metadata),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
