/* uk_study_text — a growing text for the files a study writes (Makefile,
 * cases.list, values.tsv, the Slurm batch script). */
#ifndef UK_STUDY_TEXT_H
#define UK_STUDY_TEXT_H

#include <stddef.h>

typedef struct {
    char *s; /* NUL-ended once anything was added; free() it */
    size_t n, cap;
} uk_text;

/* Append printf-style; UK_ERR_NOMEM when it cannot grow. */
int uk_text_add(uk_text *t, const char *fmt, ...) __attribute__((format(printf, 2, 3)));

#endif
