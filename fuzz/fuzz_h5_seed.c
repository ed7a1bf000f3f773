/* The seeds of fuzz/fuzz_h5.c, written by the project's own writers: a case
 * file and a results file as small as they get (a tetrahedron of 4 triangles,
 * a roof of 2 particles and 1 pore spring, an excitation table of 2 samples,
 * 2 records of 2 series), so that each fuzz input is a file of a few kB.
 * Usage: fuzz_h5_seed CASE.h5 RESULTS.h5 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "uk_error.h"
#include "uk_h5io.h"
#include "uk_mesh.h"
#include "uk_roof.h"

#define FIELD 512 /* values of the field series: 4 kB, one compressed chunk per record */

/* 1 when every record of every series of the results file reads. */
static int reads(const char *path)
{
    uk_h5io_reader *rd = NULL;
    if (uk_h5io_reader_open(path, &rd) != UK_OK) return 0;
    int ok = uk_h5io_reader_records(rd) == 2;
    double buf[FIELD];
    for (size_t i = 0; ok && i < uk_h5io_reader_series_count(rd); i++) {
        const char *name = uk_h5io_reader_series_name(rd, i);
        size_t count = 0;
        ok = uk_h5io_reader_shape(rd, name, NULL, NULL, &count) == UK_OK && count <= FIELD;
        for (size_t k = 0; ok && k < 2; k++) ok = uk_h5io_reader_read(rd, name, k, buf, count) == UK_OK;
    }
    uk_h5io_reader_close(&rd);
    return ok;
}

/* The results writer reserves room for the next record past the file's end
 * (zeros, most of the file here): cut the file to the shortest length from
 * its last non-zero byte on that still reads whole. */
static int cut_tail(const char *path)
{
    FILE *f = fopen(path, "rb");
    if (!f) return 1;
    static unsigned char data[1 << 20];
    size_t n = fread(data, 1, sizeof data, f), full = n;
    fclose(f);
    while (n > 0 && data[n - 1] == 0) n--;
    for (; n < full; n++)
        if (truncate(path, (off_t)n) == 0 && reads(path)) return 0;
    return truncate(path, (off_t)full) == 0 && reads(path) ? 0 : 1;
}

static int fail(const char *what)
{
    fprintf(stderr, "fuzz_h5_seed: %s: %s\n", what, uk_error_message());
    return 1;
}

int main(int argc, char **argv)
{
    if (argc != 3) {
        fprintf(stderr, "usage: fuzz_h5_seed CASE.h5 RESULTS.h5\n");
        return 2;
    }
    static const double nodes[4][3] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    static const int32_t tris[4][3] = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}}; /* outward */
    static const int32_t tags[4] = {UK_TAG_BOTTOM, UK_TAG_WALL, UK_TAG_WALL, UK_TAG_SURFACE};
    uk_mesh *mesh = NULL;
    uk_roof *roof = NULL;
    uk_h5io_results *res = NULL;
    if (uk_mesh_create(4, 4, &mesh) != UK_OK || uk_roof_create(2, &roof) != UK_OK) return fail("allocation");
    memcpy(mesh->nodes, nodes, sizeof nodes);
    memcpy(mesh->tris, tris, sizeof tris);
    memcpy(mesh->tags, tags, sizeof tags);
    for (size_t i = 0; i < 2; i++) {
        roof->positions[3 * i] = 0.2 + 0.1 * (double)i;
        roof->positions[3 * i + 1] = 0.2;
        roof->positions[3 * i + 2] = 0.9;
        roof->radii[i] = 0.05;
        roof->layer[i] = 0;
        roof->part[i] = UK_PART_DECK;
    }
    roof->mass = 1.0;
    roof->footprint_area = 0.01;
    roof->draft = 0.01;
    roof->n_layers = 1;
    const char *scene = "tank: {shape: box}\n";
    const double et[2] = {0.0, 1.0}, ea[2] = {0.0, 0.1};
    const uk_h5io_excitation ex = {"table", 2, et, ea, {1, 0, 0}, "seed table"};
    if (uk_h5io_case_write_excited(argv[1], mesh, roof, scene, "seed.yaml", &ex, 1) != UK_OK) return fail(argv[1]);

    const int32_t pairs[2] = {0, 1};
    const double rest[1] = {0.1};
    const uk_h5io_bonds bonds = {1, pairs, rest};
    uk_h5io_results_info info = {mesh, roof, scene, "seed.yaml", "seed-case.h5", &bonds, 0.01, 0.001, &ex, 1, 16};
    const uk_h5io_series series[2] = {{"volume", 0, {0}, "m^3", "a number a record (float32)", 1},
                                      {"eta", 1, {FIELD}, "m", "a field a record", 0}};
    if (uk_h5io_results_create(argv[2], &info, series, 2, &res) != UK_OK) return fail(argv[2]);
    double volume = 0.5, field[FIELD];
    const double *data[2] = {&volume, field};
    unsigned char state[16] = {0};
    for (int k = 0; k < 2; k++) {
        for (size_t i = 0; i < FIELD; i++) field[i] = 0.001 * (double)(k + 1);
        if (uk_h5io_results_append(res, 0.01 * (k + 1), data) != UK_OK ||
            uk_h5io_results_checkpoint(res, k, state) != UK_OK)
            return fail(argv[2]);
    }
    if (uk_h5io_results_close(&res) != UK_OK) return fail(argv[2]);
    if (cut_tail(argv[2]) != 0) return fail(argv[2]);
    uk_mesh_destroy(&mesh);
    uk_roof_destroy(&roof);
    return 0;
}
