/* libFuzzer target: the record readers (uk_motion_read_stream, the reader of
 * uk_motion_read, on the bytes in memory) with arbitrary bytes as a K-NET
 * file and as a PEER .AT2 file.  Any input must end in UK_OK (at
 * least two finite samples at increasing times, still finite after the
 * processing) or an error with one line and no motion. */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "uk_error.h"
#include "uk_motion.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static void read_as(const uint8_t *data, size_t size, uk_motion_format format)
{
    /* fmemopen of 0 bytes fails: an empty input is read from a 1-byte newline */
    static const uint8_t empty[] = "\n";
    FILE *f = fmemopen((void *)(size ? data : empty), size ? size : 1, "r");
    if (!f) abort();
    uk_motion *m = NULL;
    int st = uk_motion_read_stream(f, "fuzz.rec", format, &m);
    fclose(f);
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
    read_as(data, size, UK_MOTION_KNET);
    read_as(data, size, UK_MOTION_PEER);
    return 0;
}
