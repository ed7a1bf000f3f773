/* uk_study_yaml — the study's adapter to libyaml's document API (the only
 * study code that includes yaml.h).
 *
 * A YAML file is loaded whole into a document of numbered nodes (node ids
 * from 1; 0 is "no node").  The study module reads its own file through the
 * accessors below and edits a base scene by emitting a copy of it with some
 * nodes replaced (uk_study_yaml_emit).  Every node knows its line, so errors
 * name the file and line.
 */
#ifndef UK_STUDY_YAML_H
#define UK_STUDY_YAML_H

#include <stddef.h>

typedef struct uk_yaml_doc uk_yaml_doc;

typedef enum { UK_YNODE_NONE = 0, UK_YNODE_SCALAR, UK_YNODE_SEQ, UK_YNODE_MAP } uk_ynode_kind;

/* Load the YAML file `path` (one document).  UK_ERR_IO when it cannot be
 * read, UK_ERR_INPUT "path:line:col: ..." when it is not YAML. */
int uk_study_yaml_load(const char *path, uk_yaml_doc **out);
void uk_study_yaml_destroy(uk_yaml_doc **doc);

const char *uk_study_yaml_file(const uk_yaml_doc *doc); /* the path as given */
const char *uk_study_yaml_dir(const uk_yaml_doc *doc);  /* its folder, absolute */

int uk_study_yaml_root(const uk_yaml_doc *doc);
uk_ynode_kind uk_study_yaml_kind(const uk_yaml_doc *doc, int node);
int uk_study_yaml_line(const uk_yaml_doc *doc, int node); /* 1-based */
const char *uk_study_yaml_text(const uk_yaml_doc *doc, int node); /* a scalar's text, else NULL */
int uk_study_yaml_is_null(const uk_yaml_doc *doc, int node); /* a plain ~, null or empty scalar */
/* A plain scalar that reads as a number (so that 3.0 and "3.0" differ). */
int uk_study_yaml_is_number(const uk_yaml_doc *doc, int node);
size_t uk_study_yaml_len(const uk_yaml_doc *doc, int node);           /* items or pairs */
int uk_study_yaml_item(const uk_yaml_doc *doc, int seq, size_t i);     /* 0 if none */
int uk_study_yaml_pair_key(const uk_yaml_doc *doc, int map, size_t i); /* 0 if none */
int uk_study_yaml_pair_value(const uk_yaml_doc *doc, int map, size_t i);
int uk_study_yaml_get(const uk_yaml_doc *doc, int map, const char *key); /* 0 if absent */

/* The node at a concrete key path ("tank.radius", "excitation.components[0].file")
 * from the root; 0 when there is none. */
int uk_study_yaml_find(const uk_yaml_doc *doc, const char *path);

/* One replacement: the node at concrete `path` of the base becomes node
 * `node` of `doc` (a copy of its subtree); a null node removes the key. */
typedef struct {
    const char *path;
    const uk_yaml_doc *doc;
    int node;
} uk_yaml_set;

/* Emit `base` with the replacements `sets` as YAML text (*text malloc'ed).
 * A scalar whose path `is_file_key` accepts and whose text is a relative path
 * is written as an absolute path, against the folder of the document it came
 * from (so that the emitted file may live anywhere). */
int uk_study_yaml_emit(const uk_yaml_doc *base, const uk_yaml_set *sets, size_t n_sets,
                       int (*is_file_key)(const char *path), char **text);

#endif
