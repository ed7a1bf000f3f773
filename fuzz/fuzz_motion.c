/* libFuzzer target: the record readers (uk_motion_read) with arbitrary bytes
 * as a K-NET file and as a PEER .AT2 file.  Any input must end in UK_OK (at
 * least two finite samples at increasing times, still finite after the
 * processing) or an error with one line and no motion. */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "uk_error.h"
#include "uk_motion.h"

int LLVMFuzzerInitialize(int *argc, char ***argv);
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static char record[64];

int LLVMFuzzerInitialize(int *argc, char ***argv)
{
    (void)argc;
    (void)argv;
    snprintf(record, sizeof record, "/tmp/uk-fuzz-record-XXXXXX");
    int fd = mkstemp(record);
    if (fd < 0) abort();
    close(fd);
    return 0;
}

static void read_as(uk_motion_format format)
{
    uk_motion *m = NULL;
    int st = uk_motion_read(record, format, &m);
    if (st != UK_OK) {
        if (m != NULL || strchr(uk_error_message(), '\n') != NULL) abort();
        return;
    }
    if (m->n < 2) abort();
    for (size_t i = 0; i < m->n; i++) {
        if (!isfinite(m->t[i]) || !isfinite(m->a[i])) abort();
        if (i && !(m->t[i] > m->t[i - 1])) abort();
    }
    uk_motion_process(m, m->units, 1.0, 0.0, 1);
    if (!isfinite(uk_motion_peak(m)) || !isfinite(uk_motion_at(m, 0.5 * (m->t[0] + m->t[m->n - 1])))) abort();
    uk_motion_destroy(&m);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    FILE *f = fopen(record, "wb");
    if (!f) abort();
    if (size && fwrite(data, 1, size, f) != size) abort();
    fclose(f);
    read_as(UK_MOTION_KNET);
    read_as(UK_MOTION_PEER);
    return 0;
}
