/* libFuzzer target: the excitation table reader (a `type: table` scene, which
 * reads its table, then uk_excite_create) with arbitrary bytes as the table
 * file.  Any input must end in UK_OK (with finite samples) or an error with
 * one line. */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "uk_error.h"
#include "uk_excite.h"
#include "uk_scene.h"

int LLVMFuzzerInitialize(int *argc, char ***argv);
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static char table[64];
static char scene_text[512];

int LLVMFuzzerInitialize(int *argc, char ***argv)
{
    (void)argc;
    (void)argv;
    snprintf(table, sizeof table, "/tmp/uk-fuzz-table-XXXXXX");
    int fd = mkstemp(table);
    if (fd < 0) abort();
    close(fd);
    snprintf(scene_text, sizeof scene_text,
             "tank: {shape: cylinder, radius: 0.5, liquid_depth: 0.3, height: 1}\n"
             "time: {end: 1}\nexcitation: {type: table, file: %s}\n", table);
    return 0;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    FILE *f = fopen(table, "wb");
    if (!f) abort();
    if (size && fwrite(data, 1, size, f) != size) abort();
    fclose(f);
    /* the table is read with the scene: a bad one fails there, with one line */
    uk_scene *s = NULL;
    if (uk_scene_load_text(scene_text, "fuzz.yaml", ".", &s) != UK_OK) {
        if (s != NULL || strchr(uk_error_message(), '\n') != NULL) abort();
        return 0;
    }
    uk_excite *ex = NULL;
    if (uk_excite_create(s, &ex) != UK_OK) abort(); /* a table the scene read builds a(t) */
    double a[3];
    uk_excite_eval(ex, 0.5, a);
    if (!isfinite(a[0]) || !isfinite(uk_excite_peak(ex))) abort();
    uk_excite_destroy(&ex);
    uk_scene_destroy(&s);
    return 0;
}
