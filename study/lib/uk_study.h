/* uk_study — a study file: a base scene, the axes that vary it, its cases.
 *
 *   study:
 *     base: ../scenes/tank-farm-base.yaml    # relative to the study file
 *     name: "{tank}_{record}_{roof}"         # optional; default: the value names joined by "_"
 *     vary:                                  # axes; all combinations (the first axis slowest)
 *       - axis: tank                         # the axis's name (columns, {tank} in `name`)
 *         zip:                               # keys varied together: the i-th value of each
 *           tank.radius: [3.0, 5.0, 8.0]
 *           tank.liquid_depth: [2.0, 4.0, 6.0]
 *         names: [r3, r5, r8]                # optional value names
 *       - key: excitation.components[*].scale   # [*]: every element
 *         values: [0.5, 1.0]
 *     slurm: {time: "00:10:00", mem: 1G, cpus_per_task: 1, partition: short}
 *
 * A value replaces the node at its key in the base scene (a scalar a scalar,
 * a mapping a mapping, a list a list); ~ (null) removes the key.  The key
 * must exist in the base scene.  docs/studies.md has the whole format.
 */
#ifndef UK_STUDY_H
#define UK_STUDY_H

#include <stddef.h>

typedef struct {
    char *time;      /* "HH:MM:SS" or NULL */
    char *mem;       /* "2G" or NULL */
    int cpus_per_task; /* 0: not given */
    char *partition; /* or NULL */
} uk_study_slurm;

typedef struct uk_study uk_study;

/* The most cases a study may have (a larger product of axes is refused). */
#define UK_STUDY_MAX_CASES 100000

/* One case: its name, the value index on each axis, its scene text. */
typedef struct {
    char *name;
    size_t *index; /* [n_axes] */
    char *scene;   /* the emitted scene (YAML), after uk_study_make_cases */
} uk_study_case;

/* Load and check the study file (its format, the base scene's YAML, that every
 * varied key exists in the base with a value of the same kind, the case names).
 * Errors "STUDY:LINE: key: what was expected"; *out NULL on error. */
int uk_study_load(const char *path, uk_study **out);
void uk_study_destroy(uk_study **study);

const char *uk_study_file(const uk_study *s);
const char *uk_study_base(const uk_study *s); /* the base scene's path as resolved */
const uk_study_slurm *uk_study_slurm_settings(const uk_study *s);

size_t uk_study_n_cases(const uk_study *s);
const uk_study_case *uk_study_case_at(const uk_study *s, size_t i);

/* The columns of the varied values (for study.csv) and case i's value in each. */
size_t uk_study_n_columns(const uk_study *s);
const char *uk_study_column(const uk_study *s, size_t c);
const char *uk_study_value(const uk_study *s, size_t case_index, size_t c);

/* Emit every case's scene (uk_study_case.scene).  Each is checked with the
 * scene reader the mesher uses (uk_scene_load_text, the excitation's files
 * through uk_excite_create); every failing case adds one line to *report
 * ("STUDY: case NAME: KEY: message", malloc'ed, '\n'-separated) and
 * *n_failed counts them.  Returns UK_OK when it could check them all. */
int uk_study_make_cases(uk_study *s, char **report, size_t *n_failed);

/* Helpers, exported for the tests. */

/* A safe file name from `text` (letters, digits, '.', '_', '-'; a file path
 * gives its base name without the extension; other characters become '-').
 * Writes at most n bytes; returns 0 when nothing is left. */
int uk_study_safe_name(const char *text, char *out, size_t n);

/* 1 when `path` is a scene key that holds a file path (tank.geo, excitation.file,
 * excitation.components[N].file). */
int uk_study_is_file_key(const char *path);

#endif
