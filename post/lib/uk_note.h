/* uk_note — how post's library code tells its caller what it wrote: a
 * callback with the output's path (NULL for a line of the run's summary) and
 * a one-line text.  Library code prints nothing itself. */
#ifndef UK_NOTE_H
#define UK_NOTE_H

#include <stdarg.h>

typedef void (*uk_note_fn)(void *ctx, const char *path, const char *text);

/* Format the line (at most 511 characters) and call fn (nothing when fn is NULL). */
void uk_note(uk_note_fn fn, void *ctx, const char *path, const char *fmt, ...) __attribute__((format(printf, 4, 5)));
void uk_note_v(uk_note_fn fn, void *ctx, const char *path, const char *fmt, va_list ap);

#endif
