#include "uk_study_text.h"

#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>

#include "uk_error.h"

int uk_text_add(uk_text *t, const char *fmt, ...)
{
    for (;;) {
        va_list ap;
        va_start(ap, fmt);
        int n = vsnprintf(t->s ? t->s + t->n : NULL, t->s ? t->cap - t->n : 0, fmt, ap);
        va_end(ap);
        UK_CHECK(n >= 0, UK_ERR_NOMEM, "out of memory");
        if (t->s && t->n + (size_t)n < t->cap) {
            t->n += (size_t)n;
            return UK_OK;
        }
        size_t cap = t->cap ? t->cap : 4096;
        while (cap <= t->n + (size_t)n) cap *= 2;
        char *grown = realloc(t->s, cap);
        UK_CHECK(grown, UK_ERR_NOMEM, "out of memory");
        t->s = grown;
        t->cap = cap;
    }
}
