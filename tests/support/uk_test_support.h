/* Helpers shared by the cmocka test programs. */
#ifndef UK_TEST_SUPPORT_H
#define UK_TEST_SUPPORT_H

#include <stddef.h>
#include <stdint.h>

#include "uk_mesh.h"
#include "uk_roof.h"

#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <cmocka.h>

/* A unit tetrahedron, outward oriented, one triangle per tag (wall, bottom, surface, roof). */
uk_mesh *uk_test_tetra(void);

/* A fresh empty folder under $TMPDIR (or /tmp), malloc'ed; removed with its
 * contents when the test program exits. */
char *uk_test_tmpdir(void);

/* Write text to dir/name and return the full path (malloc'ed). */
char *uk_test_write_file(const char *dir, const char *name, const char *text);

/* A K-NET ASCII record dir/name (17 header lines with `freq` like "100Hz" and
 * `scale` like "2000(gal)/8388608", then counts[0..n-1] 8 a line); `bad`, if
 * not NULL, replaces the token of sample 13.  Returns the path (malloc'ed). */
char *uk_test_write_knet(const char *dir, const char *name, const long *counts, size_t n, const char *freq,
                         const char *scale, const char *bad);
/* The same with the header's `Duration Time(s)` and `Max. Acc. (gal)` given
 * (text, NULL: the data's own, n / f and the peak with the mean removed). */
char *uk_test_write_knet_header(const char *dir, const char *name, const long *counts, size_t n, const char *freq,
                                const char *scale, const char *bad, const char *duration, const char *max_acc);

/* Remove the folder dir (from uk_test_tmpdir) with everything in it, and free dir. */
void uk_test_remove_dir(char *dir);

/* Run a shell command, returning its exit status; output goes to *output (malloc'ed) if non-NULL. */
int uk_test_run(const char *command, char **output);

/* Path of a program in the build's bin folder (malloc'ed). */
char *uk_test_bin(const char *program);

/* dir/name (malloc'ed). */
char *uk_test_join(const char *dir, const char *name);

/* 1 when path exists. */
int uk_test_exists(const char *path);

/* A roof view of n particles (arrays borrowed) in nl layers over a footprint (m^2). */
void uk_test_roof_view(uk_roof *roof, size_t n, double *positions, double *radii, int32_t *layer, int nl,
                       double footprint_area);

/* Relative difference |a-b|/|b| (or |a-b| when b == 0). */
double uk_test_rel(double a, double b);

#endif
