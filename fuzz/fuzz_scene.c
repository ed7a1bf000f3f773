/* libFuzzer target: the scene reader (uk_scene_load_text) on arbitrary bytes.
 * Any input must end in UK_OK or an error with one line, never a crash, a
 * leak or undefined behaviour (fuzz/run.sh builds it with ASan and UBSan). */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "uk_error.h"
#include "uk_scene.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (memchr(data, '\0', size)) return 0; /* the file reader refuses NUL bytes before parsing */
    char *text = malloc(size + 1);
    if (!text) return 0;
    memcpy(text, data, size);
    text[size] = '\0';
    uk_scene *s = NULL;
    int st = uk_scene_load_text(text, "fuzz.yaml", "fuzz-no-such-folder", &s);
    if (st == UK_OK ? s == NULL : (s != NULL || strchr(uk_error_message(), '\n') != NULL)) abort();
    uk_scene_destroy(&s);
    free(text);
    return 0;
}
