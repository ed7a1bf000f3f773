/* uk_study_collect — a study's results in one table and three plots.
 *
 *   OUT/study.csv   one row per done case: case, the varied values (OUT/values.tsv),
 *                   roof_type, T1 (s), the peak wave height on the wall (m), its time (s)
 *                   and angle (deg), the freeboard margin (m), the API 650, Housner / EC8
 *                   and linear first-mode estimates (m), the peak roof bond force (N,
 *                   empty without a roof), the roof's wall contacts (empty for the linear
 *                   roof and without a roof), the case's wall time (s)
 *   OUT/peak_vs_T1.png         peak wave height against T1, one colour per roof type
 *   OUT/freeboard_margin.png   freeboard margin against the tank radius, per roof type
 *   OUT/peak_vs_codes.png      simulated peak against each code estimate, with the 1:1 line
 */
#ifndef UK_STUDY_COLLECT_H
#define UK_STUDY_COLLECT_H

#include <stddef.h>

/* Collect OUT.  Cases that are not done are left out of the table and
 * listed in *left_out ("NAME: state[: detail]" lines, malloc'ed, or NULL);
 * *n_rows counts the rows written. */
int uk_study_collect(const char *out, size_t *n_rows, char **left_out, size_t *n_left_out);

#endif
