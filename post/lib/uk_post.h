/* uk_post — what ukiyane-post makes of a case or results file.
 *
 * Every output is written to "<path>.tmp" and renamed when complete; a VTK
 * series' .vtk.series file is written after all its numbered files (and an
 * old one is removed first), so a failure never leaves a series file naming
 * missing files.  The outputs, their columns, arrays and units are in
 * docs/post.md.  Library code: prints nothing; `notify` is told of each output.
 */
#ifndef UK_POST_H
#define UK_POST_H

#include <stddef.h>

#include "uk_vtk.h"

/* Write the VTK view of a case file (or of a results file's initial state):
 * DIR/mesh.vtk (boundary with tags) and DIR/roof.vtk (particles, when the
 * case has a roof), in `encoding`.  Prints nothing. *n_written gets the
 * number of files. */
int uk_post_case_vtk(const char *h5_path, const char *dir, uk_vtk_encoding encoding, int *n_written);

typedef enum {
    UK_POST_CASE_FILE = 0,   /* written by ukiyane-mesh (no time series) */
    UK_POST_RESULTS_FILE = 1 /* written by ukiyane-solve */
} uk_post_file_kind;

/* Which kind of ukiyane file `h5_path` is.  A file that opens as a results
 * file is one; otherwise a file that reads as a case is a case file; anything
 * else is an error (the results reader's message, which says what is wrong). */
int uk_post_file_kind_of(const char *h5_path, uk_post_file_kind *kind);

/* Called once per output written: its path and a one-line summary (e.g.
 * "2 probes x 501 records"). */
typedef void (*uk_post_notify)(void *ctx, const char *path, const char *summary);

/* Everything ukiyane-post makes of a results file.  out_dir (NULL = none):
 * wave_heights.csv, wave_heights.png, (with a sampled excitation)
 * excitation.png and (with a tracked roof) roof_displacement.csv.  vtk_dir (NULL = none): surface_NNNN.vtk +
 * surface.vtk.series, and with a roof roof_NNNN.vtk + roof.vtk.series, in
 * `vtk_encoding`.  Outputs whose series are absent from the file are skipped.  `notify` may
 * be NULL. */
int uk_post_results(const char *h5_path, const char *out_dir, const char *vtk_dir, uk_vtk_encoding vtk_encoding,
                    uk_post_notify notify, void *ctx);

#endif
