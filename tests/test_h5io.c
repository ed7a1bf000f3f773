/* Tests of uk_h5io: case file round trip, results records, error paths. */
#include "uk_test_support.h"

#include <hdf5.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "uk_error.h"
#include "uk_h5io.h"
#include "uk_mesh.h"
#include "uk_roof.h"


/* The support's tetrahedron with a value that needs all 17 digits. */
static uk_mesh *tetra(void)
{
    uk_mesh *m = uk_test_tetra();
    m->nodes[1] = 1.0 / 3.0;
    return m;
}

static uk_roof *small_roof(void)
{
    uk_roof *r = NULL;
    assert_int_equal(uk_roof_create(3, &r), UK_OK);
    for (int i = 0; i < 3; i++) {
        r->positions[3 * i] = 0.04 * i;
        r->positions[3 * i + 1] = -0.1 / 3.0;
        r->positions[3 * i + 2] = -0.01 + 0.04 * i;
        r->radii[i] = 0.02;
        r->layer[i] = i;
        r->part[i] = i; /* deck, pontoon, top_deck */
    }
    r->mass = 0.0955;
    r->draft = 0.0553303;
    r->footprint_area = 0.754296;
    r->n_layers = 3;
    return r;
}

static const char *scene_text = "# seed roof\ntank:\n  shape: cylinder\n  radius: 0.5\nname: \"浮き屋根\"\n";

static void test_case_round_trip(void **state)
{
    (void)state;
    char *dir = uk_test_tmpdir();
    char *path = uk_test_join(dir, "case.h5");
    uk_mesh *m = tetra(), *m2 = NULL;
    uk_roof *r = small_roof(), *r2 = NULL;
    char *text = NULL, *name = NULL;
    assert_int_equal(uk_h5io_case_write(path, m, r, scene_text, "scenes/seed.yaml"), UK_OK);
    assert_true(uk_test_exists(path));
    char *tmp = uk_test_join(dir, "case.h5.tmp");
    assert_false(uk_test_exists(tmp));
    assert_int_equal(uk_h5io_case_read(path, &m2, &r2, &text, &name), UK_OK);
    /* exact: float64 stored as float64 */
    assert_int_equal(m2->n_nodes, 4);
    assert_int_equal(m2->n_tris, 4);
    assert_memory_equal(m2->nodes, m->nodes, 12 * sizeof(double));
    assert_memory_equal(m2->tris, m->tris, 12 * sizeof(int32_t));
    assert_memory_equal(m2->tags, m->tags, 4 * sizeof(int32_t));
    assert_int_equal(r2->n, 3);
    assert_memory_equal(r2->positions, r->positions, 9 * sizeof(double));
    assert_memory_equal(r2->radii, r->radii, 3 * sizeof(double));
    assert_memory_equal(r2->layer, r->layer, 3 * sizeof(int32_t));
    assert_memory_equal(r2->part, r->part, 3 * sizeof(int32_t));
    assert_true(r2->mass == r->mass && r2->draft == r->draft && r2->footprint_area == r->footprint_area);
    assert_int_equal(r2->n_layers, 3);
    assert_string_equal(text, scene_text);
    assert_string_equal(name, "scenes/seed.yaml");
    free(text);
    free(name);
    uk_mesh_destroy(&m2);
    uk_roof_destroy(&r2);

    /* overwrite without a roof and with empty scene strings; outputs are optional */
    assert_int_equal(uk_h5io_case_write(path, m, NULL, NULL, NULL), UK_OK);
    r2 = (uk_roof *)m; /* must be reset to NULL */
    assert_int_equal(uk_h5io_case_read(path, NULL, &r2, &text, NULL), UK_OK);
    assert_null(r2);
    assert_string_equal(text, "");
    free(text);

    uk_mesh_destroy(&m);
    uk_roof_destroy(&r);
    remove(path);
    rmdir(dir);
    free(tmp);
    free(path);
    free(dir);
}

static void test_case_errors(void **state)
{
    (void)state;
    uk_mesh *m = tetra(), *m2 = NULL;
    char *dir = uk_test_tmpdir();

    /* a folder that does not exist: UK_ERR_IO and nothing written */
    char *bad = uk_test_join(dir, "no-such-folder/case.h5");
    char *badtmp = uk_test_join(dir, "no-such-folder/case.h5.tmp");
    uk_error_clear();
    assert_int_equal(uk_h5io_case_write(bad, m, NULL, "x", "x.yaml"), UK_ERR_IO);
    assert_non_null(strstr(uk_error_message(), "cannot create case file"));
    assert_false(uk_test_exists(bad));
    assert_false(uk_test_exists(badtmp));

    /* the target is a folder: the .tmp is written, the rename fails, the .tmp is removed */
    char *sub = uk_test_join(dir, "sub");
    char *subtmp = uk_test_join(dir, "sub.tmp");
    assert_int_equal(mkdir(sub, 0700), 0);
    assert_int_equal(uk_h5io_case_write(sub, m, NULL, "x", "x.yaml"), UK_ERR_IO);
    assert_non_null(strstr(uk_error_message(), "cannot move"));
    assert_false(uk_test_exists(subtmp));
    rmdir(sub);

    /* missing file: UK_ERR_IO */
    char *none = uk_test_join(dir, "none.h5");
    assert_int_equal(uk_h5io_case_read(none, &m2, NULL, NULL, NULL), UK_ERR_IO);
    assert_null(m2);
    assert_non_null(strstr(uk_error_message(), "none.h5"));

    /* not an HDF5 file: UK_ERR_INPUT, a clear message */
    char *txt = uk_test_write_file(dir, "scene.yaml", "tank:\n  radius: 0.5\n");
    assert_int_equal(uk_h5io_case_read(txt, &m2, NULL, NULL, NULL), UK_ERR_INPUT);
    assert_null(m2);
    if (!strstr(uk_error_message(), "not an HDF5 file")) fail_msg("message: %s", uk_error_message());

    /* a case file is not a results file */
    char *c = uk_test_join(dir, "case.h5");
    assert_int_equal(uk_h5io_case_write(c, m, NULL, "x", "x.yaml"), UK_OK);
    uk_h5io_reader *rd = NULL;
    assert_int_equal(uk_h5io_reader_open(c, &rd), UK_ERR_INPUT);
    assert_null(rd);
    if (!strstr(uk_error_message(), "not a ukiyane results file")) fail_msg("message: %s", uk_error_message());

    remove(c);
    remove(txt);
    rmdir(dir);
    free(c);
    free(txt);
    free(none);
    free(sub);
    free(subtmp);
    free(bad);
    free(badtmp);
    free(dir);
    uk_mesh_destroy(&m);
}

static const uk_h5io_series demo_series[3] = {
    {"energy", 0, {0}, "J", "total energy", 0},
    {"eta", 1, {3}, "m", "wave height at the probes", 0},
    {"velocity", 2, {2, 3}, "m/s", "particle velocities", 0},
};

/* The demo values of record k. */
static void demo_record(int k, double *e, double eta[3], double v[6])
{
    *e = 10.0 + k;
    for (int i = 0; i < 3; i++) eta[i] = 0.001 * k + i / 3.0;
    for (int i = 0; i < 6; i++) v[i] = -k * 0.5 + i;
}

static void write_records(uk_h5io_results *res, int from, int to)
{
    double e, eta[3], v[6];
    const double *data[3] = {&e, eta, v};
    for (int k = from; k < to; k++) {
        demo_record(k, &e, eta, v);
        assert_int_equal(uk_h5io_results_append(res, 0.5 * k, data), UK_OK);
    }
}

static void check_records(const char *path, size_t n)
{
    uk_h5io_reader *rd = NULL;
    assert_int_equal(uk_h5io_reader_open(path, &rd), UK_OK);
    assert_int_equal(uk_h5io_reader_records(rd), n);
    assert_int_equal(uk_h5io_reader_series_count(rd), 3);
    assert_string_equal(uk_h5io_reader_series_name(rd, 0), "energy"); /* listed by name */
    int rank;
    size_t dims[UK_H5IO_MAX_RANK], count;
    assert_int_equal(uk_h5io_reader_shape(rd, "velocity", &rank, dims, &count), UK_OK);
    assert_int_equal(rank, 2);
    assert_int_equal(dims[0], 2);
    assert_int_equal(dims[1], 3);
    assert_int_equal(count, 6);
    assert_string_equal(uk_h5io_reader_unit(rd, "eta"), "m");
    assert_string_equal(uk_h5io_reader_unit(rd, "time"), "s");
    for (size_t k = 0; k < n; k++) {
        double t, e, eta[3], v[6], e0, eta0[3], v0[6];
        demo_record((int)k, &e0, eta0, v0);
        assert_int_equal(uk_h5io_reader_time(rd, k, &t), UK_OK);
        assert_true(t == 0.5 * (double)k); /* exact: float64 round trip */
        assert_int_equal(uk_h5io_reader_read(rd, "energy", k, &e, 1), UK_OK);
        assert_int_equal(uk_h5io_reader_read(rd, "eta", k, eta, 3), UK_OK);
        assert_int_equal(uk_h5io_reader_read(rd, "velocity", k, v, 6), UK_OK);
        assert_true(e == e0);
        assert_memory_equal(eta, eta0, sizeof eta);
        assert_memory_equal(v, v0, sizeof v);
    }
    double buf[6];
    assert_int_equal(uk_h5io_reader_read(rd, "pressure", 0, buf, 1), UK_ERR_INPUT);
    if (!strstr(uk_error_message(), "no series 'pressure'") || !strstr(uk_error_message(), "eta"))
        fail_msg("message: %s", uk_error_message());
    assert_int_equal(uk_h5io_reader_read(rd, "eta", n, buf, 3), UK_ERR_INPUT);
    assert_int_equal(uk_h5io_reader_read(rd, "eta", 0, buf, 6), UK_ERR_INPUT);
    uk_h5io_reader_close(&rd);
    assert_null(rd);
}

static void test_results(void **state)
{
    (void)state;
    char *dir = uk_test_tmpdir();
    char *path = uk_test_join(dir, "results.h5");
    uk_mesh *m = tetra(), *m2 = NULL;
    uk_roof *r = small_roof(), *r2 = NULL;
    const int32_t pairs[4] = {0, 1, 1, 2};
    const double rest[2] = {0.04 * sqrt(2.0), 0.1 / 3.0}; /* m; not checked against the positions */
    uk_h5io_bonds bonds = {2, pairs, rest};
    uk_h5io_results_info info = {m, r, scene_text, "scenes/seed.yaml", "build/seed.h5", &bonds, 0.01, 2.5e-5, NULL, 0, 0};
    uk_h5io_results *res = NULL;
    assert_int_equal(uk_h5io_results_create(path, &info, demo_series, 3, &res), UK_OK);
    write_records(res, 0, 5);
    assert_int_equal(uk_h5io_results_records(res), 5);
    /* time must increase */
    double e = 0, eta[3] = {0}, v[6] = {0};
    const double *data[3] = {&e, eta, v};
    assert_int_equal(uk_h5io_results_append(res, 1.0, data), UK_ERR_INPUT);
    assert_int_equal(uk_h5io_results_records(res), 5);
    assert_int_equal(uk_h5io_results_close(&res), UK_OK);
    assert_null(res);
    check_records(path, 5);

    /* /roof/bonds reads back exactly (int32 and float64 round trips) */
    uk_h5io_reader *rd = NULL;
    assert_int_equal(uk_h5io_reader_open(path, &rd), UK_OK);
    assert_true(uk_h5io_reader_time_step(rd) == 0.01); /* the steps, exactly as written */
    assert_true(uk_h5io_reader_roof_time_step(rd) == 2.5e-5);
    const uk_h5io_bonds *got = uk_h5io_reader_bonds(rd);
    assert_non_null(got);
    assert_int_equal(got->n, 2);
    assert_memory_equal(got->pairs, pairs, sizeof pairs);
    assert_memory_equal(got->rest_length, rest, sizeof rest);
    uk_h5io_reader_close(&rd);

    /* the case part of a results file reads like a case file */
    char *text = NULL;
    assert_int_equal(uk_h5io_case_read(path, &m2, &r2, &text, NULL), UK_OK);
    assert_memory_equal(m2->nodes, m->nodes, 12 * sizeof(double));
    assert_int_equal(r2->n, 3);
    assert_string_equal(text, scene_text);
    free(text);
    uk_mesh_destroy(&m2);
    uk_roof_destroy(&r2);

    /* pore springs need a roof and particle indices of it; no file is made */
    uk_h5io_results_info no_roof = {m, NULL, scene_text, NULL, NULL, &bonds, 0.0, 0.0, NULL, 0, 0};
    char *bpath = uk_test_join(dir, "bonds.h5");
    assert_int_equal(uk_h5io_results_create(bpath, &no_roof, demo_series, 3, &res), UK_ERR_INPUT);
    assert_non_null(strstr(uk_error_message(), "without a roof"));
    const int32_t bad_pairs[4] = {0, 1, 1, 3};
    uk_h5io_bonds bad_bonds = {2, bad_pairs, rest};
    info.bonds = &bad_bonds;
    assert_int_equal(uk_h5io_results_create(bpath, &info, demo_series, 3, &res), UK_ERR_INPUT);
    if (!strstr(uk_error_message(), "pore spring 1 joins particles 1 and 3, the roof has 3"))
        fail_msg("message: %s", uk_error_message());
    assert_null(res);
    assert_false(uk_test_exists(bpath));
    free(bpath);

    /* bad series declarations */
    uk_h5io_series bad[2] = {{"eta", 1, {3}, "m", NULL, 0}, {"eta", 0, {0}, "m", NULL, 0}};
    assert_int_equal(uk_h5io_results_create(path, NULL, bad, 2, &res), UK_ERR_INPUT);
    assert_non_null(strstr(uk_error_message(), "declared twice"));
    bad[1].name = "time";
    assert_int_equal(uk_h5io_results_create(path, NULL, bad, 2, &res), UK_ERR_INPUT);
    bad[1].name = "a b";
    assert_int_equal(uk_h5io_results_create(path, NULL, bad, 2, &res), UK_ERR_INPUT);
    assert_null(res);
    char *bad_path = uk_test_join(dir, "no-such-folder/results.h5");
    assert_int_equal(uk_h5io_results_create(bad_path, NULL, demo_series, 3, &res), UK_ERR_IO);
    assert_false(uk_test_exists(bad_path));

    remove(path);
    rmdir(dir);
    free(bad_path);
    free(path);
    free(dir);
    uk_mesh_destroy(&m);
    uk_roof_destroy(&r);
}

/* A solve that dies without closing its results file keeps the records it flushed. */
/* The excitation as applied: written to a case file (/excitation) and a
 * results file (/results/excitation), read back exactly (float64 stored as
 * float64), in name order; the results reader does not take the group for a
 * series; bad components are refused before anything is written. */
static void test_excitation(void **state)
{
    (void)state;
    char *dir = uk_test_tmpdir();
    char *cpath = uk_test_join(dir, "case.h5"), *rpath = uk_test_join(dir, "results.h5");
    uk_mesh *m = tetra();
    double ty[3] = {0.5, 0.52, 0.54}, ay[3] = {0.1, -0.2, 0.3}, tx[2] = {0.0, 0.01}, ax[2] = {1e-3, -2.5};
    const uk_h5io_excitation exc[2] = {
        {"y", 3, ty, ay, {0, 1, 0}, "file b.at2, format peer, units g, scale 2, delay 0.5 s, baseline none"},
        {"x", 2, tx, ax, {1, 0, 0}, "file a.knet, format knet, units gal, scale 1, delay 0 s, baseline mean"}};
    assert_int_equal(uk_h5io_case_write_excited(cpath, m, NULL, "x", "x.yaml", exc, 2), UK_OK);
    uk_h5io_excitation_list got;
    assert_int_equal(uk_h5io_case_read_excitation(cpath, &got), UK_OK);
    assert_int_equal(got.n, 2);
    const uk_h5io_excitation *x = &got.c[0], *y = &got.c[1]; /* by name: x first */
    assert_string_equal(x->name, "x");
    assert_string_equal(y->name, "y");
    assert_int_equal(y->n, 3);
    assert_memory_equal(y->t, ty, sizeof ty);
    assert_memory_equal(y->a, ay, sizeof ay);
    assert_memory_equal(x->a, ax, sizeof ax);
    assert_true(y->axis[1] == 1.0 && y->axis[0] == 0.0);
    assert_string_equal(y->source, exc[0].source);
    uk_h5io_excitation_list_free(&got);
    assert_int_equal(got.n, 0);

    uk_h5io_results_info info = {m, NULL, "x", "x.yaml", NULL, NULL, 0.0, 0.0, exc, 2, 0};
    uk_h5io_series one = {"eta", 0, {0}, "m", "elevation", 0};
    uk_h5io_results *res = NULL;
    assert_int_equal(uk_h5io_results_create(rpath, &info, &one, 1, &res), UK_OK);
    double v = 0.25;
    const double *data[1] = {&v};
    assert_int_equal(uk_h5io_results_append(res, 0.0, data), UK_OK);
    assert_int_equal(uk_h5io_results_close(&res), UK_OK);
    uk_h5io_reader *rd = NULL;
    assert_int_equal(uk_h5io_reader_open(rpath, &rd), UK_OK);
    assert_int_equal(uk_h5io_reader_series_count(rd), 1); /* the group is not a series */
    assert_int_equal(uk_h5io_reader_excitation_count(rd), 2);
    assert_memory_equal(uk_h5io_reader_excitation(rd, 1)->t, ty, sizeof ty);
    assert_null(uk_h5io_reader_excitation(rd, 2));
    uk_h5io_reader_close(&rd);
    assert_int_equal(uk_h5io_case_read_excitation(rpath, &got), UK_OK); /* also from a results file */
    assert_int_equal(got.n, 2);
    uk_h5io_excitation_list_free(&got);

    /* refused: times not increasing, a name given twice, too few samples */
    char *bad = uk_test_join(dir, "bad.h5");
    double tb[3] = {0.0, 0.02, 0.01};
    uk_h5io_excitation wrong = {"x", 3, tb, ay, {1, 0, 0}, ""};
    assert_int_equal(uk_h5io_case_write_excited(bad, m, NULL, "x", "x.yaml", &wrong, 1), UK_ERR_INPUT);
    assert_non_null(strstr(uk_error_message(), "times must increase"));
    assert_false(uk_test_exists(bad));
    const uk_h5io_excitation twice[2] = {exc[1], exc[1]};
    assert_int_equal(uk_h5io_case_write_excited(bad, m, NULL, "x", "x.yaml", twice, 2), UK_ERR_INPUT);
    assert_non_null(strstr(uk_error_message(), "given twice"));
    wrong = (uk_h5io_excitation){"x", 1, tx, ax, {1, 0, 0}, ""};
    assert_int_equal(uk_h5io_case_write_excited(bad, m, NULL, "x", "x.yaml", &wrong, 1), UK_ERR_INPUT);
    assert_false(uk_test_exists(bad));
    uk_mesh_destroy(&m);
    free(bad);
    free(cpath);
    free(rpath);
    uk_test_remove_dir(dir);
}

static void test_results_crash(void **state)
{
    (void)state;
    char *dir = uk_test_tmpdir();
    char *path = uk_test_join(dir, "crash.h5");
    pid_t pid = fork();
    assert_true(pid >= 0);
    if (pid == 0) {
        uk_h5io_results *res = NULL;
        if (uk_h5io_results_create(path, NULL, demo_series, 3, &res) != UK_OK) _exit(2);
        write_records(res, 0, 4);
        _exit(0); /* no close, no atexit handlers: like a crash */
    }
    int st = 0;
    assert_int_equal(waitpid(pid, &st, 0), pid);
    assert_true(WIFEXITED(st) && WEXITSTATUS(st) == 0);
    check_records(path, 4);
    uk_h5io_reader *rd = NULL;
    assert_int_equal(uk_h5io_reader_open(path, &rd), UK_OK);
    assert_null(uk_h5io_reader_bonds(rd)); /* no roof: no /roof/bonds */
    uk_h5io_reader_close(&rd);
    remove(path);
    rmdir(dir);
    free(path);
    free(dir);
}

/* The filters of dataset `name` (count, and whether shuffle and deflate come
 * before a last Fletcher-32), its type's size and its bytes on disk. */
static void dataset_layout(const char *path, const char *name, int *n_filters, int *compressed, size_t *type_size,
                           hsize_t *storage)
{
    hid_t f = H5Fopen(path, H5F_ACC_RDONLY, H5P_DEFAULT);
    hid_t ds = H5Dopen2(f, name, H5P_DEFAULT);
    hid_t dcpl = H5Dget_create_plist(ds), type = H5Dget_type(ds);
    assert_true(f >= 0 && ds >= 0 && dcpl >= 0 && type >= 0);
    *n_filters = H5Pget_nfilters(dcpl);
    H5Z_filter_t id[3] = {-1, -1, -1};
    for (int i = 0; i < *n_filters && i < 3; i++) {
        unsigned flags = 0, cd[8];
        size_t ncd = 8;
        id[i] = H5Pget_filter2(dcpl, (unsigned)i, &flags, &ncd, cd, 0, NULL, NULL);
    }
    *compressed = *n_filters == 3 && id[0] == H5Z_FILTER_SHUFFLE && id[1] == H5Z_FILTER_DEFLATE &&
                  id[2] == H5Z_FILTER_FLETCHER32;
    if (*n_filters == 1) assert_int_equal(id[0], H5Z_FILTER_FLETCHER32);
    *type_size = H5Tget_size(type);
    *storage = H5Dget_storage_size(ds);
    H5Tclose(type);
    H5Pclose(dcpl);
    H5Dclose(ds);
    H5Fclose(f);
}

/* Fields (records of 4 KiB or more) are compressed, one record a chunk, and
 * read back exactly; float32 series read back as the float32 of what was
 * written; small series carry the checksum only. */
static void test_results_filters_precision(void **state)
{
    (void)state;
    enum { M = 1100, T = 6 }; /* float32 records of 4400 bytes: compressed too */
    char *dir = uk_test_tmpdir(), *path = uk_test_join(dir, "r.h5");
    const uk_h5io_series series[3] = {{"wide", 1, {M}, "m", "quarters: compressible", 0},
                                      {"thin", 1, {M}, "m", "thirds, as float32", 1},
                                      {"small", 0, {0}, "J", "one number", 0}};
    uk_h5io_results *res = NULL;
    if (uk_h5io_results_create(path, NULL, series, 3, &res) != UK_OK) fail_msg("%s", uk_error_message());
    static double wide[M], thin[M];
    double small;
    for (int k = 0; k < T; k++) {
        for (int i = 0; i < M; i++) {
            wide[i] = k + 0.25 * i;
            thin[i] = k + i / 3.0;
        }
        small = 1.0 / (k + 3.0);
        const double *data[3] = {wide, thin, &small};
        assert_int_equal(uk_h5io_results_append(res, 0.1 * k, data), UK_OK);
    }
    assert_int_equal(uk_h5io_results_close(&res), UK_OK);

    uk_h5io_reader *rd = NULL;
    if (uk_h5io_reader_open(path, &rd) != UK_OK) fail_msg("%s", uk_error_message());
    assert_int_equal(uk_h5io_reader_records(rd), T);
    int rounded = 0;
    for (int k = 0; k < T; k++) {
        assert_int_equal(uk_h5io_reader_read(rd, "wide", (size_t)k, wide, M), UK_OK);
        assert_int_equal(uk_h5io_reader_read(rd, "thin", (size_t)k, thin, M), UK_OK);
        assert_int_equal(uk_h5io_reader_read(rd, "small", (size_t)k, &small, 1), UK_OK);
        for (int i = 0; i < M; i++) {
            assert_true(wide[i] == k + 0.25 * i); /* exact through the filters */
            const double v = k + i / 3.0;
            assert_true(thin[i] == (double)(float)v); /* float32's rounding, nothing more */
            rounded += thin[i] != v;
        }
        assert_true(small == 1.0 / (k + 3.0));
    }
    assert_true(rounded > M); /* float32 really was stored */
    uk_h5io_reader_close(&rd);

    int nf = 0, compressed = 0;
    size_t size = 0;
    hsize_t storage = 0;
    dataset_layout(path, "/results/wide", &nf, &compressed, &size, &storage);
    assert_true(compressed && size == 8);
    assert_true(storage < (hsize_t)T * M * 8 / 2); /* quarters shrink to under half */
    dataset_layout(path, "/results/thin", &nf, &compressed, &size, &storage);
    assert_true(compressed && size == 4);
    assert_true(storage <= (hsize_t)T * (M * 4 + M * 4 / 1000 + 64));
    dataset_layout(path, "/results/small", &nf, &compressed, &size, &storage);
    assert_true(nf == 1 && !compressed && size == 8);
    dataset_layout(path, "/results/time", &nf, &compressed, &size, &storage);
    assert_true(nf == 1 && size == 8); /* time stays float64 */
    remove(path);
    rmdir(dir);
    free(path);
    free(dir);
}

/* Overwrite the root attribute format_version of `path` (as an older or newer writer would have). */
static void set_version(const char *path, int v)
{
    hid_t f = H5Fopen(path, H5F_ACC_RDWR, H5P_DEFAULT);
    hid_t a = H5Aopen(f, "format_version", H5P_DEFAULT);
    assert_true(f >= 0 && a >= 0);
    int32_t x = v;
    assert_true(H5Awrite(a, H5T_NATIVE_INT32, &x) >= 0);
    H5Aclose(a);
    H5Fclose(f);
}

/* Results files are version 3 (pressure_dynamic, no velocity in linear runs;
 * 2: float32 series, no nodes in linear runs); versions 1 and 2 read as
 * before; a newer one is refused; case files stay version 1. */
static void test_format_versions(void **state)
{
    (void)state;
    char *dir = uk_test_tmpdir(), *res = uk_test_join(dir, "r.h5"), *cas = uk_test_join(dir, "c.h5");
    const uk_h5io_series one = {"eta", 0, {0}, "m", "elevation", 0};
    uk_h5io_results *w = NULL;
    assert_int_equal(uk_h5io_results_create(res, NULL, &one, 1, &w), UK_OK);
    const double v = 0.5, *data[1] = {&v};
    assert_int_equal(uk_h5io_results_append(w, 0.0, data), UK_OK);
    assert_int_equal(uk_h5io_results_close(&w), UK_OK);
    uk_h5io_reader *rd = NULL;
    for (int version = 1; version <= 4; version++) {
        set_version(res, version);
        const int rc = uk_h5io_reader_open(res, &rd);
        if (version <= 3) {
            if (rc != UK_OK) fail_msg("version %d: %s", version, uk_error_message());
            assert_int_equal(uk_h5io_reader_records(rd), 1);
            uk_h5io_reader_close(&rd);
        } else {
            assert_int_equal(rc, UK_ERR_INPUT);
            assert_non_null(strstr(uk_error_message(), "format_version 4, this build reads versions 1..3"));
        }
    }
    uk_mesh *m = tetra();
    assert_int_equal(uk_h5io_case_write(cas, m, NULL, "x: 1\n", "x.yaml"), UK_OK);
    set_version(cas, 2);
    uk_mesh *back = NULL;
    assert_int_equal(uk_h5io_case_read(cas, &back, NULL, NULL, NULL), UK_ERR_INPUT);
    assert_non_null(strstr(uk_error_message(), "format_version 2, this build reads versions 1..1"));
    assert_null(back);
    uk_mesh_destroy(&m);
    remove(res);
    remove(cas);
    rmdir(dir);
    free(res);
    free(cas);
    free(dir);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_case_round_trip),
        cmocka_unit_test(test_case_errors),
        cmocka_unit_test(test_results),
        cmocka_unit_test(test_results_crash),
        cmocka_unit_test(test_results_filters_precision),
        cmocka_unit_test(test_format_versions),
        cmocka_unit_test(test_excitation),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
