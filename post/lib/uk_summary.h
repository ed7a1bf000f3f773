/* uk_summary — the run's summary: OUT/summary.json and OUT/summary.md, the
 * input's response spectra (response_spectra.csv, .png), the tank loads
 * (base_loads.csv, .png), the roof's peaks and the pontoon's hoop force
 * (roof_hoop_forces.csv, .png; uk_summary_roof.c).  What each field means, its
 * unit and the formulas with their sources: docs/post.md, "Summary".
 * Library code: prints nothing; `notify` is told of each output and gets the
 * summary's short text (path NULL). */
#ifndef UK_SUMMARY_H
#define UK_SUMMARY_H

#include <stddef.h>

#include "uk_h5io.h"
#include "uk_mesh.h"
#include "uk_note.h"
#include "uk_roof.h"
#include "uk_scene.h"


/* What the summary reads: the open results file and what post made of it. */
typedef struct {
    const char *path;         /* the results file (messages, the summary's header) */
    const char *scene_file;   /* the scene's name, or NULL */
    const uk_h5io_reader *rd;
    const uk_mesh *mesh;      /* initial boundary mesh */
    const uk_roof *roof;      /* initial roof, or NULL */
    const uk_scene *scene;
    size_t records;
    const double *t;          /* [records] s */
    size_t n_probes;
    const double *probes;     /* [n_probes][records] m: the columns of wave_heights.csv, or NULL */
} uk_summary_input;

/* Write the summary files into dir.  UK_ERR_INPUT when a series it needs has
 * the wrong shape; a table excitation's file must be readable (the spectra). */
int uk_summary_write(const uk_summary_input *in, const char *dir, uk_note_fn notify, void *ctx);

#endif
