/* libFuzzer target: the case reader (built as fuzz_case: uk_h5io_case_read,
 * uk_mesh_check, uk_h5io_case_read_excitation) or the results reader (built
 * with -DUK_FUZZ_RESULTS as fuzz_results: uk_h5io_reader_*) with arbitrary
 * bytes as the file.  Any input must end in UK_OK (a mesh uk_mesh_check can
 * judge, every record read or refused) or an error with one line and no
 * output, and no HDF5 object left open; never a crash or a hang (the readers
 * must not sleep-retry on a damaged file).  Seeds: fuzz/fuzz_h5_seed.c. */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "uk_error.h"
#include "uk_h5io.h"
#include "uk_mesh.h"
#include "uk_roof.h"

int LLVMFuzzerInitialize(int *argc, char ***argv);
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static char file[4096];

static void remove_file(void)
{
    remove(file);
}

int LLVMFuzzerInitialize(int *argc, char ***argv)
{
    (void)argc;
    (void)argv;
    const char *dir = getenv("TMPDIR"); /* fuzz/run.sh points it at a memory file system when there is one */
    if (snprintf(file, sizeof file, "%s/uk-fuzz-h5-XXXXXX", dir && *dir ? dir : "/tmp") >= (int)sizeof file) abort();
    int fd = mkstemp(file);
    if (fd < 0) abort();
    close(fd);
    atexit(remove_file);
    uk_h5io_keep_free_lists(); /* a file open then reuses its cache block, not fresh pages */
    return 0;
}

static void one_line(int status)
{
    if (status != UK_OK && strchr(uk_error_message(), '\n') != NULL) abort();
}

#ifndef UK_FUZZ_RESULTS
static void read_case(void)
{
    uk_mesh *mesh = NULL;
    uk_roof *roof = NULL;
    char *text = NULL, *name = NULL;
    int st = uk_h5io_case_read(file, &mesh, &roof, &text, &name);
    one_line(st);
    if (st != UK_OK && (mesh || roof || text || name)) abort();
    if (st == UK_OK) one_line(uk_mesh_check(mesh)); /* what the solver does next: any mesh, no crash */
    uk_mesh_destroy(&mesh);
    uk_roof_destroy(&roof);
    free(text);
    free(name);
    if (st != UK_OK) return; /* what the solver reads next, from a case file it could read */
    uk_h5io_excitation_list ex;
    st = uk_h5io_case_read_excitation(file, &ex);
    one_line(st);
    if (st != UK_OK && ex.n != 0) abort();
    uk_h5io_excitation_list_free(&ex);
}
#else
static void read_results(void)
{
    uk_h5io_reader *rd = NULL;
    int st = uk_h5io_reader_open(file, &rd);
    one_line(st);
    if (st != UK_OK) {
        if (rd) abort();
        return;
    }
    size_t records = uk_h5io_reader_records(rd), ns = uk_h5io_reader_series_count(rd);
    double t;
    for (size_t k = 0; k < records && k < 4; k++) one_line(uk_h5io_reader_time(rd, k, &t));
    for (size_t i = 0; i < ns; i++) {
        const char *nm = uk_h5io_reader_series_name(rd, i);
        size_t count = 0;
        if (uk_h5io_reader_shape(rd, nm, NULL, NULL, &count) != UK_OK || count == 0 || count > (1u << 20)) continue;
        double *buf = malloc(count * sizeof *buf);
        if (!buf) abort();
        for (size_t k = 0; k < records && k < 4; k++) one_line(uk_h5io_reader_read(rd, nm, k, buf, count));
        free(buf);
    }
    uk_h5io_reader_close(&rd);
}
#endif

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    FILE *f = fopen(file, "wb");
    if (!f) abort();
    if (size && fwrite(data, 1, size, f) != size) abort();
    fclose(f);
#ifndef UK_FUZZ_RESULTS
    read_case();
#else
    read_results();
#endif
    if (uk_h5io_open_objects() != 0) abort(); /* an error path left an HDF5 object open */
    return 0;
}
