#include "uk_error.h"

#include <stdarg.h>
#include <stdio.h>
#include <string.h>

/* One record per thread: OpenMP workers may fail independently. */
static _Thread_local char error_message[UK_ERROR_MESSAGE_MAX];
static _Thread_local char error_origin[UK_ERROR_ORIGIN_MAX];
static _Thread_local int error_code;

/* The message as one printable line: control bytes a file brought in (a
 * newline in a scene value, a bell) are written as \n, \t, \r or \xNN. */
static void escape_controls(const char *in, char *out, size_t cap)
{
    size_t n = 0;
    for (const unsigned char *p = (const unsigned char *)in; *p && n + 5 < cap; p++) {
        if (*p >= 0x20 && *p != 0x7f) {
            out[n++] = (char)*p;
            continue;
        }
        const char *named = *p == '\n' ? "\\n" : *p == '\t' ? "\\t" : *p == '\r' ? "\\r" : NULL;
        n += (size_t)(named ? snprintf(out + n, cap - n, "%s", named) : snprintf(out + n, cap - n, "\\x%02x", *p));
    }
    out[n] = '\0';
}

int uk_error_set(int code, const char *src_file, int src_line, const char *fmt, ...)
{
    /* formatted aside first: an argument may be uk_error_message() itself */
    char message[sizeof error_message];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(message, sizeof message, fmt, ap);
    va_end(ap);
    escape_controls(message, error_message, sizeof error_message);
    const char *base = strrchr(src_file, '/');
    snprintf(error_origin, sizeof error_origin, "%s:%d", base ? base + 1 : src_file, src_line);
    error_code = code;
    return code;
}

int uk_error_prefix(const char *fmt, ...)
{
    char prefix[1024];
    char old[sizeof error_message];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(prefix, sizeof prefix, fmt, ap);
    va_end(ap);
    memcpy(old, error_message, sizeof old);
    snprintf(error_message, sizeof error_message, "%.1000s: %.1000s", prefix, old);
    return error_code;
}

void uk_error_save(uk_error_saved *s)
{
    memcpy(s->message, error_message, sizeof s->message);
    memcpy(s->origin, error_origin, sizeof s->origin);
    s->code = error_code;
}

void uk_error_restore(const uk_error_saved *s)
{
    memcpy(error_message, s->message, sizeof error_message);
    memcpy(error_origin, s->origin, sizeof error_origin);
    error_code = s->code;
}

const char *uk_error_message(void) { return error_message; }
const char *uk_error_origin(void) { return error_origin; }

void uk_error_clear(void)
{
    error_message[0] = '\0';
    error_origin[0] = '\0';
    error_code = UK_OK;
}
