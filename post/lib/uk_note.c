#include "uk_note.h"

#include <stdio.h>

void uk_note_v(uk_note_fn fn, void *ctx, const char *path, const char *fmt, va_list ap)
{
    if (!fn) return;
    char line[512];
    vsnprintf(line, sizeof line, fmt, ap);
    fn(ctx, path, line);
}

void uk_note(uk_note_fn fn, void *ctx, const char *path, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    uk_note_v(fn, ctx, path, fmt, ap);
    va_end(ap);
}
