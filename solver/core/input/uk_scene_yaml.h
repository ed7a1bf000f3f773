/* uk_scene_yaml — the adapter to libyaml and libcyaml (internal to the scene module).
 *
 * Two passes over the text: libyaml's event parser records where every key is
 * (line, column, scalar text) and reports malformed YAML; libcyaml then loads
 * the document into a uk_scene by a schema, and its errors are turned into
 * "file:line:col: key.path: ..." messages using those locations.
 */
#ifndef UK_SCENE_YAML_H
#define UK_SCENE_YAML_H

#include "uk_scene.h"

/* Record the location of every key path in `text` (file name `name` for
 * messages).  *locs is malloc'ed (free with uk_scene_yaml_free_locations). */
int uk_scene_yaml_locate(const char *text, const char *name, uk_scene_location **locs, size_t *n);

void uk_scene_yaml_free_locations(uk_scene_location *locs, size_t n);

/* Load `text` into a new zeroed uk_scene (malloc'ed; every pointer in it is
 * malloc'ed too, so uk_scene_destroy frees it with free()).  `scene_for_errors`
 * holds file name and locations for the messages.  `describe` gives, for a
 * key path, what was expected there ("a positive length in m"). */
int uk_scene_yaml_load(const char *text, const uk_scene *scene_for_errors,
                       const char *(*describe)(const char *path), uk_scene **out);

/* 1 when `text` is a whole YAML number: an integer [-+]?(0|[1-9][0-9]*) when
 * `integer`, else a decimal [-+]?(.d+|d+(.d*)?)([eE][-+]?d+)?; "1,5", "0.6 m",
 * "0x0.6", "6e-1x" and (for integers) "3.7" are not. */
int uk_scene_yaml_number_ok(const char *text, int integer);

#endif
