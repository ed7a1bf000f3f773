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

#include "uk_note.h"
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
 * "2 probes x 501 records"); then with path NULL for each line of the run's
 * summary in short (uk_note.h). */
typedef uk_note_fn uk_post_notify;

/* Everything ukiyane-post makes of a results file.  out_dir (NULL = none):
 * wave_heights.csv, wave_heights.png, (with a sampled excitation)
 * excitation.png, (with a tracked roof) roof_displacement.csv, profiles.png
 * and the summary (uk_summary.h).  vtk_dir (NULL = none): surface_NNNN.vtk +
 * surface.vtk.series, and with a roof roof_NNNN.vtk + roof.vtk.series, in
 * `vtk_encoding`.  Outputs whose series are absent from the file are skipped.  `notify` may
 * be NULL. */
int uk_post_results(const char *h5_path, const char *out_dir, const char *vtk_dir, uk_vtk_encoding vtk_encoding,
                    uk_post_notify notify, void *ctx);

/* Resampling the stored surface without solving again (ukiyane-post --probe,
 * --times; docs/post.md).  Probes are added after the scene's own (names
 * [A-Za-z0-9_-]+, not one of the scene's); times (s, within the records) give
 * OUT/surface_times.csv and the profiles' times. */
typedef struct {
    size_t n_probes;
    const char *const *names; /* [n_probes] */
    const double *xy;         /* [n_probes][2] m */
    size_t n_times;
    const double *times;      /* [n_times] s, increasing */
} uk_post_resample;

/* uk_post_results with resampling (resample NULL: none). */
int uk_post_results_resampled(const char *h5_path, const char *out_dir, const char *vtk_dir,
                              uk_vtk_encoding vtk_encoding, const uk_post_resample *resample,
                              uk_post_notify notify, void *ctx);

/* Which records become VTK frames and in what precision (ukiyane-post
 * --vtk-every, --vtk-double; docs/post.md).  uk_post_results and
 * uk_post_results_resampled write every record as stored ({enc, 1, 1}). */
typedef struct {
    uk_vtk_encoding encoding;
    size_t every; /* a frame every `every` records, from record 0; 0: uk_post_vtk_every's default */
    int exact;    /* 1: values and points as stored (double unless float32 results); 0: float32 */
} uk_post_vtk_options;

/* The default cadence aims at this many frames after record 0. */
#define UK_POST_VTK_FRAMES 100
#define UK_POST_VTK_FRAMES_TEXT "100"

/* The cadence of `records` records: `every` when > 0, else the smallest
 * that gives at most UK_POST_VTK_FRAMES + 1 frames (1 for short runs). */
size_t uk_post_vtk_every(size_t records, size_t every);

/* uk_post_results with resampling and the VTK options (vtk NULL: every record, as stored). */
int uk_post_results_with(const char *h5_path, const char *out_dir, const char *vtk_dir,
                         const uk_post_vtk_options *vtk, const uk_post_resample *resample, uk_post_notify notify,
                         void *ctx);

#endif
