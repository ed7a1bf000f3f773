/* uk_applied — the excitation as applied, to and from the files: a scene's
 * sampled components for /excitation (case file) and /results/excitation
 * (results file), and a stored scene loaded with them (so the solve and post
 * need no record file).  Its own module, so that the programs that use it
 * (mesher, post) link no time-step code. */
#ifndef UK_APPLIED_H
#define UK_APPLIED_H

#include <stddef.h>

#include "uk_excite.h"
#include "uk_h5io.h"

struct uk_scene;

/* The sampled excitation components of ex for /results/excitation, as
 * applied: out[0..n-1] point into ex's samples; source[i] (a line naming file,
 * format, units, scale, delay and baseline) is filled from the scene. */
typedef char uk_applied_source[512];
size_t uk_applied_excitation(const struct uk_scene *scene, const uk_excite *ex,
                             uk_h5io_excitation out[UK_H5IO_EXCITATION_MAX],
                             uk_applied_source source[UK_H5IO_EXCITATION_MAX]);

/* Load the scene stored in a case or results file (its text, file name and
 * folder) with the excitation stored there, c[0..n-1] (uk_scene_load_stored:
 * a record component takes its stored samples, not its file). */
int uk_applied_scene_load(const char *text, const char *name, const char *dir, const uk_h5io_excitation *c, size_t n,
                          struct uk_scene **out);

#endif
