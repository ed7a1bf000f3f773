#include "uk_study.h"

#include <ctype.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "uk_error.h"
#include "uk_excite.h"
#include "uk_scene.h"
#include "uk_study_yaml.h"

#define NAME_LEN 256
#define PATH_LEN 1024

typedef struct {
    char *label;      /* the axis's name */
    size_t n_keys;
    char **keys;      /* key patterns ([*] allowed) */
    int *key_lines;
    char ***paths;    /* [n_keys][n_paths[k]]: the concrete paths in the base */
    size_t *n_paths;
    size_t n_values;
    int *values;      /* [n_values * n_keys]: study-document nodes */
    char **names;     /* [n_values] value names */
    int with_names;   /* a column of the value names in study.csv */
    int *scalar_key;  /* [n_keys]: every value of key k is a scalar (its own column) */
} axis;

struct uk_study {
    char *file;
    char *base_path;
    uk_yaml_doc *doc, *base;
    char *pattern;    /* name pattern or NULL */
    int pattern_line;
    axis *axes;
    size_t n_axes;
    uk_study_slurm slurm;
    uk_study_case *cases;
    size_t n_cases;
    char **columns;   /* study.csv's varied-value columns */
    size_t n_columns;
    int *column_axis, *column_key; /* key -1: the axis's value names */
};

/* ---- names ---------------------------------------------------------------- */

int uk_study_safe_name(const char *text, char *out, size_t n)
{
    size_t j = 0;
    for (const char *p = text; *p && j + 1 < n; p++) {
        unsigned char ch = (unsigned char)*p;
        char c = (isalnum(ch) || ch == '.' || ch == '_' || ch == '-') ? (char)ch : '-';
        if (c == '-' && j > 0 && out[j - 1] == '-') continue; /* one dash for a run of others */
        out[j++] = c;
    }
    out[j] = '\0';
    while (j > 0 && out[j - 1] == '-' && text[strlen(text) - 1] != '-') out[--j] = '\0'; /* a dash for a trailing other */
    if (j > 0 && (out[0] == '.' || out[0] == '-')) { /* no hidden file, no option: "_-1.0" */
        if (j + 2 > n) j = n - 2;
        memmove(out + 1, out, j);
        out[0] = '_';
        out[++j] = '\0';
    }
    return j > 0;
}

int uk_study_is_file_key(const char *path)
{
    if (!strcmp(path, "tank.geo") || !strcmp(path, "excitation.file")) return 1;
    const char *pre = "excitation.components[";
    size_t n = strlen(pre);
    if (strncmp(path, pre, n)) return 0;
    const char *p = path + n;
    if (!isdigit((unsigned char)*p)) return 0;
    while (isdigit((unsigned char)*p)) p++;
    return !strcmp(p, "].file");
}

/* A value's name: a scalar's text (a file's base name without its extension),
 * "none" for null, the axis's name and number for a mapping or a list. */
static void value_name(const uk_yaml_doc *d, int node, const char *key, const char *label, size_t i, char *out,
                       size_t n)
{
    char buf[NAME_LEN];
    if (uk_study_yaml_is_null(d, node)) {
        snprintf(buf, sizeof buf, "none");
    } else if (uk_study_yaml_kind(d, node) == UK_YNODE_SCALAR) {
        const char *t = uk_study_yaml_text(d, node);
        const char *slash = strrchr(t, '/');
        if (slash || uk_study_is_file_key(key) || strstr(key, "].file") || !strcmp(key, "excitation.file")) {
            snprintf(buf, sizeof buf, "%s", slash ? slash + 1 : t);
            char *dot = strrchr(buf, '.');
            if (dot && dot != buf) *dot = '\0';
        } else {
            snprintf(buf, sizeof buf, "%s", t);
        }
    } else {
        snprintf(buf, sizeof buf, "%s%zu", label, i + 1);
    }
    if (!uk_study_safe_name(buf, out, n)) snprintf(out, n, "v%zu", i + 1);
}

/* ---- errors ---------------------------------------------------------------- */

static int fail_at(const uk_study *s, const uk_yaml_doc *d, int node, const char *key, const char *fmt, ...)
    __attribute__((format(printf, 5, 6)));
static int fail_at(const uk_study *s, const uk_yaml_doc *d, int node, const char *key, const char *fmt, ...)
{
    char msg[1024];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    (void)s;
    return UK_ERROR(UK_ERR_INPUT, "%s:%d: %s: %s", uk_study_yaml_file(d), uk_study_yaml_line(d, node), key, msg);
}

/* ---- loading ----------------------------------------------------------------- */

static const char *kind_name(uk_ynode_kind k)
{
    return k == UK_YNODE_SCALAR ? "a value" : k == UK_YNODE_SEQ ? "a list" : k == UK_YNODE_MAP ? "a section" : "nothing";
}

/* Expand `pattern`'s [*] over the base scene: every concrete path it names. */
static int expand(uk_study *s, const char *pattern, int line_node, char ***paths, size_t *n)
{
    const char *star = strstr(pattern, "[*]");
    if (!star) {
        if (!uk_study_yaml_find(s->base, pattern))
            return fail_at(s, s->doc, line_node, pattern, "no such key in the base scene %s (a varied key must be there)",
                           s->base_path);
        char **grown = realloc(*paths, (*n + 1) * sizeof **paths);
        UK_CHECK(grown, UK_ERR_NOMEM, "out of memory");
        *paths = grown;
        UK_CHECK((*paths)[*n] = strdup(pattern), UK_ERR_NOMEM, "out of memory");
        (*n)++;
        return UK_OK;
    }
    char prefix[PATH_LEN];
    size_t plen = (size_t)(star - pattern);
    UK_CHECK(plen < sizeof prefix, UK_ERR_INPUT, "%s: key too long", pattern);
    memcpy(prefix, pattern, plen);
    prefix[plen] = '\0';
    int seq = uk_study_yaml_find(s->base, prefix);
    if (uk_study_yaml_kind(s->base, seq) != UK_YNODE_SEQ)
        return fail_at(s, s->doc, line_node, pattern, "%s is not a list in the base scene %s", prefix, s->base_path);
    size_t len = uk_study_yaml_len(s->base, seq);
    if (len == 0) return fail_at(s, s->doc, line_node, pattern, "%s is an empty list in the base scene", prefix);
    for (size_t i = 0; i < len; i++) {
        char sub[PATH_LEN];
        UK_CHECK(snprintf(sub, sizeof sub, "%s[%zu]%s", prefix, i, star + 3) < (int)sizeof sub, UK_ERR_INPUT,
                 "%s: key too long", pattern);
        UK_CALL(expand(s, sub, line_node, paths, n));
    }
    return UK_OK;
}

/* Value `v` fits concrete path `path` of the base: the same kind of node; a
 * number for a number; null only where a key can be removed. */
static int check_fit(uk_study *s, const char *key, const char *path, int v)
{
    int b = uk_study_yaml_find(s->base, path);
    uk_ynode_kind bk = uk_study_yaml_kind(s->base, b), vk = uk_study_yaml_kind(s->doc, v);
    if (uk_study_yaml_is_null(s->doc, v)) {
        if (!strchr(path, '.') && !strchr(path, '['))
            return UK_OK; /* a top-level section */
        const char *last = strrchr(path, '.');
        if (last && path[strlen(path) - 1] != ']') return UK_OK; /* a key of a section */
        return fail_at(s, s->doc, v, key, "~ (remove) is for a key of a section, not a list element (%s)", path);
    }
    if (bk != vk)
        return fail_at(s, s->doc, v, key, "expected %s like %s in the base scene, got %s", kind_name(bk), path,
                       kind_name(vk));
    if (bk == UK_YNODE_SCALAR && uk_study_yaml_is_number(s->base, b) && !uk_study_yaml_is_number(s->doc, v))
        return fail_at(s, s->doc, v, key, "expected a number like %s in the base scene (%s), got \"%s\"", path,
                       uk_study_yaml_text(s->base, b), uk_study_yaml_text(s->doc, v));
    return UK_OK;
}

static int add_key(uk_study *s, axis *a, const char *key, int key_node, int list_node)
{
    const uk_yaml_doc *d = s->doc;
    if (uk_study_yaml_kind(d, list_node) != UK_YNODE_SEQ || uk_study_yaml_len(d, list_node) == 0)
        return fail_at(s, d, list_node ? list_node : key_node, key, "expected a list of one or more values");
    size_t nv = uk_study_yaml_len(d, list_node);
    if (a->n_keys > 0 && nv != a->n_values)
        return fail_at(s, d, list_node, key, "%zu values, expected %zu like %s (zip: the i-th values go together)", nv,
                       a->n_values, a->keys[0]);
    size_t k = a->n_keys;
    char **keys = realloc(a->keys, (k + 1) * sizeof *keys);
    UK_CHECK(keys, UK_ERR_NOMEM, "out of memory");
    a->keys = keys;
    int *lines = realloc(a->key_lines, (k + 1) * sizeof *lines);
    UK_CHECK(lines, UK_ERR_NOMEM, "out of memory");
    a->key_lines = lines;
    char ***paths = realloc(a->paths, (k + 1) * sizeof *paths);
    UK_CHECK(paths, UK_ERR_NOMEM, "out of memory");
    a->paths = paths;
    size_t *np = realloc(a->n_paths, (k + 1) * sizeof *np);
    UK_CHECK(np, UK_ERR_NOMEM, "out of memory");
    a->n_paths = np;
    int *sk = realloc(a->scalar_key, (k + 1) * sizeof *sk);
    UK_CHECK(sk, UK_ERR_NOMEM, "out of memory");
    a->scalar_key = sk;
    a->paths[k] = NULL;
    a->n_paths[k] = 0;
    UK_CHECK(a->keys[k] = strdup(key), UK_ERR_NOMEM, "out of memory");
    a->key_lines[k] = uk_study_yaml_line(d, key_node);
    a->n_keys = k + 1;
    UK_CALL(expand(s, key, key_node, &a->paths[k], &a->n_paths[k]));
    int *values = realloc(a->values, nv * (k + 1) * sizeof *values);
    UK_CHECK(values, UK_ERR_NOMEM, "out of memory");
    /* re-lay [n_values * n_keys] for the new key count */
    for (size_t v = nv; v-- > 0;)
        for (size_t j = k; j-- > 0;) values[v * (k + 1) + j] = values[v * k + j];
    a->values = values;
    a->n_values = nv;
    a->scalar_key[k] = 1;
    for (size_t v = 0; v < nv; v++) {
        int node = uk_study_yaml_item(d, list_node, v);
        a->values[v * (k + 1) + k] = node;
        if (uk_study_yaml_kind(d, node) != UK_YNODE_SCALAR || uk_study_yaml_is_null(d, node)) a->scalar_key[k] = 0;
        for (size_t p = 0; p < a->n_paths[k]; p++) UK_CALL(check_fit(s, key, a->paths[k][p], node));
    }
    return UK_OK;
}

static int load_axis(uk_study *s, int node, size_t index, axis *a)
{
    const uk_yaml_doc *d = s->doc;
    char where[64];
    snprintf(where, sizeof where, "study.vary[%zu]", index);
    if (uk_study_yaml_kind(d, node) != UK_YNODE_MAP)
        return fail_at(s, d, node, where, "expected an axis: {key: K, values: [...]} or {zip: {K1: [...], K2: [...]}}");
    static const char *known[] = {"axis", "key", "values", "zip", "names"};
    for (size_t i = 0; i < uk_study_yaml_len(d, node); i++) {
        int kn = uk_study_yaml_pair_key(d, node, i);
        const char *k = uk_study_yaml_text(d, kn);
        int ok = 0;
        for (size_t j = 0; k && j < sizeof known / sizeof *known; j++) ok |= !strcmp(k, known[j]);
        if (!ok) return fail_at(s, d, kn, where, "unknown key \"%s\" (expected axis, key, values, zip, names)", k ? k : "?");
    }
    int key = uk_study_yaml_get(d, node, "key"), values = uk_study_yaml_get(d, node, "values");
    int zip = uk_study_yaml_get(d, node, "zip"), names = uk_study_yaml_get(d, node, "names");
    int label = uk_study_yaml_get(d, node, "axis");
    if (!!key + !!zip != 1 || (key && !values) || (zip && values))
        return fail_at(s, d, node, where, "expected either key: and values:, or zip: (several keys varied together)");
    if (key) {
        const char *k = uk_study_yaml_text(d, key);
        if (!k || !k[0]) return fail_at(s, d, key, where, "key: expected a scene key path such as tank.radius");
        UK_CALL(add_key(s, a, k, key, values));
    } else {
        if (uk_study_yaml_kind(d, zip) != UK_YNODE_MAP || uk_study_yaml_len(d, zip) == 0)
            return fail_at(s, d, zip, where, "zip: expected a mapping of key paths to lists of values");
        for (size_t i = 0; i < uk_study_yaml_len(d, zip); i++) {
            int kn = uk_study_yaml_pair_key(d, zip, i);
            const char *k = uk_study_yaml_text(d, kn);
            if (!k || !k[0]) return fail_at(s, d, kn, where, "zip: expected scene key paths");
            UK_CALL(add_key(s, a, k, kn, uk_study_yaml_pair_value(d, zip, i)));
        }
    }
    const char *l = label ? uk_study_yaml_text(d, label) : NULL;
    char lbuf[NAME_LEN];
    if (label && (!l || !uk_study_safe_name(l, lbuf, sizeof lbuf) || strcmp(lbuf, l)))
        return fail_at(s, d, label, where, "axis: expected a name of letters, digits, '.', '_', '-', got \"%s\"",
                       l ? l : "(not a value)");
    if (!l) l = a->n_keys == 1 ? a->keys[0] : NULL;
    if (!l) {
        snprintf(lbuf, sizeof lbuf, "axis%zu", index + 1);
        l = lbuf;
    }
    UK_CHECK(a->label = strdup(l), UK_ERR_NOMEM, "out of memory");
    UK_CHECK(a->names = calloc(a->n_values, sizeof *a->names), UK_ERR_NOMEM, "out of memory");
    if (names && (uk_study_yaml_kind(d, names) != UK_YNODE_SEQ || uk_study_yaml_len(d, names) != a->n_values))
        return fail_at(s, d, names, where, "names: expected a list of %zu names, one per value", a->n_values);
    a->with_names = names || a->n_keys > 1;
    for (size_t v = 0; v < a->n_values; v++) {
        char buf[NAME_LEN];
        if (names) {
            int nn = uk_study_yaml_item(d, names, v);
            const char *t = uk_study_yaml_text(d, nn);
            if (!t || !uk_study_safe_name(t, buf, sizeof buf) || strcmp(buf, t))
                return fail_at(s, d, nn, where, "names: expected a name of letters, digits, '.', '_', '-', got \"%s\"",
                               t ? t : "(not a value)");
        } else {
            value_name(d, a->values[v * a->n_keys], a->keys[0], a->label, v, buf, sizeof buf);
        }
        UK_CHECK(a->names[v] = strdup(buf), UK_ERR_NOMEM, "out of memory");
        for (size_t u = 0; u < v; u++)
            if (!strcmp(a->names[u], buf) && names)
                return fail_at(s, d, uk_study_yaml_item(d, names, v), where, "names: \"%s\" given twice", buf);
    }
    for (size_t k = 0; k < a->n_keys; k++)
        if (!a->scalar_key[k]) a->with_names = 1;
    return UK_OK;
}

static int load_slurm(uk_study *s, int node)
{
    const uk_yaml_doc *d = s->doc;
    if (uk_study_yaml_kind(d, node) != UK_YNODE_MAP)
        return fail_at(s, d, node, "study.slurm", "expected a section {time, mem, cpus_per_task, partition}");
    for (size_t i = 0; i < uk_study_yaml_len(d, node); i++) {
        int kn = uk_study_yaml_pair_key(d, node, i), vn = uk_study_yaml_pair_value(d, node, i);
        const char *k = uk_study_yaml_text(d, kn), *v = uk_study_yaml_text(d, vn);
        char key[64];
        snprintf(key, sizeof key, "study.slurm.%s", k ? k : "?");
        if (!v || !v[0]) return fail_at(s, d, vn, key, "expected a value");
        if (k && !strcmp(k, "cpus_per_task")) {
            char *end;
            long n = strtol(v, &end, 10);
            if (*end || n < 1 || n > 4096) return fail_at(s, d, vn, key, "expected an integer >= 1, got \"%s\"", v);
            s->slurm.cpus_per_task = (int)n;
            continue;
        }
        char **slot = k && !strcmp(k, "time") ? &s->slurm.time
                      : k && !strcmp(k, "mem")  ? &s->slurm.mem
                      : k && !strcmp(k, "partition") ? &s->slurm.partition
                                                      : NULL;
        if (!slot) return fail_at(s, d, kn, key, "unknown key (expected time, mem, cpus_per_task, partition)");
        if (strpbrk(v, " \t\n'\"\\$`;"))
            return fail_at(s, d, vn, key, "expected a value without spaces or quotes, got \"%s\"", v);
        UK_CHECK(*slot = strdup(v), UK_ERR_NOMEM, "out of memory");
    }
    return UK_OK;
}

/* Case names: the pattern's {axis} replaced by the value names, or the value
 * names joined by "_"; unique. */
static int name_cases(uk_study *s)
{
    for (size_t c = 0; c < s->n_cases; c++) {
        uk_study_case *cs = &s->cases[c];
        char name[NAME_LEN] = "", safe[NAME_LEN];
        size_t j = 0;
        if (s->pattern) {
            for (const char *p = s->pattern; *p && j + 1 < sizeof name;) {
                if (*p != '{') {
                    name[j++] = *p++;
                    continue;
                }
                const char *end = strchr(p, '}');
                size_t a;
                for (a = 0; end && a < s->n_axes; a++)
                    if (strlen(s->axes[a].label) == (size_t)(end - p - 1) && !strncmp(s->axes[a].label, p + 1, (size_t)(end - p - 1)))
                        break;
                if (!end || a == s->n_axes) {
                    int pn = uk_study_yaml_get(s->doc, uk_study_yaml_get(s->doc, uk_study_yaml_root(s->doc), "study"), "name");
                    return fail_at(s, s->doc, pn, "study.name", "%.*s is not an axis (the axes: {%s}%s)",
                                   end ? (int)(end - p + 1) : (int)strlen(p), p, s->axes[0].label,
                                   s->n_axes > 1 ? ", ..." : "");
                }
                j += (size_t)snprintf(name + j, sizeof name - j, "%s", s->axes[a].names[cs->index[a]]);
                if (j >= sizeof name) j = sizeof name - 1;
                p = end + 1;
            }
            name[j] = '\0';
        } else {
            for (size_t a = 0; a < s->n_axes; a++)
                j += (size_t)snprintf(name + j, j < sizeof name ? sizeof name - j : 0, "%s%s", a ? "_" : "",
                                      s->axes[a].names[cs->index[a]]);
        }
        if (!uk_study_safe_name(name, safe, sizeof safe)) snprintf(safe, sizeof safe, "case%zu", c + 1);
        if (!strcmp(safe, "all")) /* the Makefile's target of every case */
            snprintf(safe, sizeof safe, "all_");
        UK_CHECK(cs->name = strdup(safe), UK_ERR_NOMEM, "out of memory");
        for (size_t u = 0; u < c; u++)
            if (!strcmp(s->cases[u].name, safe)) {
                int root = uk_study_yaml_get(s->doc, uk_study_yaml_root(s->doc), "study");
                int at = uk_study_yaml_get(s->doc, root, s->pattern ? "name" : "vary");
                return fail_at(s, s->doc, at, s->pattern ? "study.name" : "study.vary",
                               "cases %zu and %zu are both named \"%s\"; expected unique names (give the axes names: "
                               "or a name: pattern with every axis)",
                               u + 1, c + 1, safe);
            }
    }
    return UK_OK;
}

static int make_columns(uk_study *s)
{
    size_t n = 0;
    for (size_t a = 0; a < s->n_axes; a++) {
        n += s->axes[a].with_names;
        for (size_t k = 0; k < s->axes[a].n_keys; k++) n += s->axes[a].scalar_key[k];
    }
    UK_CHECK((s->columns = calloc(n ? n : 1, sizeof *s->columns)) && (s->column_axis = calloc(n ? n : 1, sizeof(int))) &&
                 (s->column_key = calloc(n ? n : 1, sizeof(int))),
             UK_ERR_NOMEM, "out of memory");
    for (size_t a = 0; a < s->n_axes; a++) {
        const axis *ax = &s->axes[a];
        for (int k = ax->with_names ? -1 : 0; k < (int)ax->n_keys; k++) {
            if (k >= 0 && !ax->scalar_key[k]) continue;
            const char *c = k < 0 ? ax->label : ax->keys[k];
            for (size_t u = 0; u < s->n_columns; u++)
                if (!strcmp(s->columns[u], c)) c = NULL; /* an axis named after its key */
            if (!c) continue;
            UK_CHECK(s->columns[s->n_columns] = strdup(c), UK_ERR_NOMEM, "out of memory");
            s->column_axis[s->n_columns] = (int)a;
            s->column_key[s->n_columns] = k;
            s->n_columns++;
        }
    }
    return UK_OK;
}

int uk_study_load(const char *path, uk_study **out)
{
    int status = UK_OK;
    *out = NULL;
    uk_study *s = calloc(1, sizeof *s);
    UK_CHECK(s, UK_ERR_NOMEM, "out of memory");
    UK_CHECK_GOTO(s->file = strdup(path), UK_ERR_NOMEM, "out of memory");
    UK_CALL_GOTO(uk_study_yaml_load(path, &s->doc));
    const uk_yaml_doc *d = s->doc;
    int root = uk_study_yaml_root(d), st = uk_study_yaml_get(d, root, "study");
    if (uk_study_yaml_kind(d, st) != UK_YNODE_MAP) {
        status = fail_at(s, d, st ? st : root, "study", "expected a top-level section study: {base, vary, ...}");
        goto cleanup;
    }
    for (size_t i = 0; i < uk_study_yaml_len(d, root); i++) {
        int kn = uk_study_yaml_pair_key(d, root, i);
        const char *k = uk_study_yaml_text(d, kn);
        if (!k || strcmp(k, "study")) {
            status = fail_at(s, d, kn, k ? k : "?", "unknown top-level key (a study file holds study: only)");
            goto cleanup;
        }
    }
    static const char *known[] = {"base", "name", "vary", "slurm"};
    for (size_t i = 0; i < uk_study_yaml_len(d, st); i++) {
        int kn = uk_study_yaml_pair_key(d, st, i);
        const char *k = uk_study_yaml_text(d, kn);
        int ok = 0;
        for (size_t j = 0; k && j < 4; j++) ok |= !strcmp(k, known[j]);
        if (!ok) {
            status = fail_at(s, d, kn, "study", "unknown key \"%s\" (expected base, name, vary, slurm)", k ? k : "?");
            goto cleanup;
        }
    }
    int base = uk_study_yaml_get(d, st, "base");
    const char *b = uk_study_yaml_text(d, base);
    if (!b || !b[0]) {
        status = fail_at(s, d, base ? base : st, "study.base", "expected the base scene's file (relative to %s)", path);
        goto cleanup;
    }
    size_t len = strlen(uk_study_yaml_dir(d)) + strlen(b) + 2;
    UK_CHECK_GOTO(s->base_path = malloc(len), UK_ERR_NOMEM, "out of memory");
    if (b[0] == '/') snprintf(s->base_path, len, "%s", b);
    else snprintf(s->base_path, len, "%s/%s", uk_study_yaml_dir(d), b);
    if (uk_study_yaml_load(s->base_path, &s->base) != UK_OK) {
        uk_error_prefix("%s:%d: study.base", path, uk_study_yaml_line(d, base));
        status = UK_ERR_INPUT;
        goto cleanup;
    }
    int name = uk_study_yaml_get(d, st, "name");
    if (name) {
        const char *t = uk_study_yaml_text(d, name);
        if (!t || !t[0]) {
            status = fail_at(s, d, name, "study.name", "expected a pattern such as \"{tank}_{record}\"");
            goto cleanup;
        }
        UK_CHECK_GOTO(s->pattern = strdup(t), UK_ERR_NOMEM, "out of memory");
    }
    int vary = uk_study_yaml_get(d, st, "vary");
    if (uk_study_yaml_kind(d, vary) != UK_YNODE_SEQ || uk_study_yaml_len(d, vary) == 0) {
        status = fail_at(s, d, vary ? vary : st, "study.vary", "expected a list of one or more axes");
        goto cleanup;
    }
    s->n_axes = uk_study_yaml_len(d, vary);
    UK_CHECK_GOTO(s->axes = calloc(s->n_axes, sizeof *s->axes), UK_ERR_NOMEM, "out of memory");
    size_t n_cases = 1;
    for (size_t a = 0; a < s->n_axes; a++) {
        UK_CALL_GOTO(load_axis(s, uk_study_yaml_item(d, vary, a), a, &s->axes[a]));
        for (size_t u = 0; u < a; u++)
            if (!strcmp(s->axes[u].label, s->axes[a].label)) {
                status = fail_at(s, d, uk_study_yaml_item(d, vary, a), "study.vary",
                                 "two axes named \"%s\" (give one an axis: name)", s->axes[a].label);
                goto cleanup;
            }
        n_cases *= s->axes[a].n_values;
        if (n_cases > UK_STUDY_MAX_CASES) {
            status = fail_at(s, d, uk_study_yaml_item(d, vary, a), "study.vary",
                             "the axes up to this one make %zu cases; expected at most %d", n_cases, UK_STUDY_MAX_CASES);
            goto cleanup;
        }
    }
    /* a key varied twice: the first would win and the other's values be written nowhere */
    for (size_t a = 0; a < s->n_axes; a++)
        for (size_t k = 0; k < s->axes[a].n_keys; k++)
            for (size_t p = 0; p < s->axes[a].n_paths[k]; p++)
                for (size_t u = 0; u <= a; u++)
                    for (size_t l = 0; l < s->axes[u].n_keys && (u < a || l < k); l++)
                        for (size_t q = 0; q < s->axes[u].n_paths[l]; q++)
                            if (!strcmp(s->axes[a].paths[k][p], s->axes[u].paths[l][q])) {
                                status = UK_ERROR(UK_ERR_INPUT, "%s:%d: %s: %s is varied already at line %d (%s); "
                                                  "expected each scene key on one axis (a zip varies keys together)",
                                                  path, s->axes[a].key_lines[k], s->axes[a].keys[k],
                                                  s->axes[a].paths[k][p], s->axes[u].key_lines[l], s->axes[u].keys[l]);
                                goto cleanup;
                            }
    int slurm = uk_study_yaml_get(d, st, "slurm");
    if (slurm) UK_CALL_GOTO(load_slurm(s, slurm));
    s->n_cases = n_cases;
    UK_CHECK_GOTO(s->cases = calloc(n_cases, sizeof *s->cases), UK_ERR_NOMEM, "out of memory");
    for (size_t c = 0; c < n_cases; c++) {
        UK_CHECK_GOTO(s->cases[c].index = calloc(s->n_axes, sizeof(size_t)), UK_ERR_NOMEM, "out of memory");
        size_t rest = c;
        for (size_t a = s->n_axes; a-- > 0;) { /* the first axis slowest */
            s->cases[c].index[a] = rest % s->axes[a].n_values;
            rest /= s->axes[a].n_values;
        }
    }
    UK_CALL_GOTO(name_cases(s));
    UK_CALL_GOTO(make_columns(s));
    *out = s;
    s = NULL;
cleanup:
    uk_study_destroy(&s);
    return status;
}

void uk_study_destroy(uk_study **study)
{
    if (!study || !*study) return;
    uk_study *s = *study;
    for (size_t a = 0; a < s->n_axes; a++) {
        axis *ax = &s->axes[a];
        for (size_t k = 0; k < ax->n_keys; k++) {
            free(ax->keys[k]);
            for (size_t p = 0; ax->paths && p < ax->n_paths[k]; p++) free(ax->paths[k][p]);
            if (ax->paths) free(ax->paths[k]);
        }
        for (size_t v = 0; ax->names && v < ax->n_values; v++) free(ax->names[v]);
        free(ax->names);
        free(ax->keys);
        free(ax->key_lines);
        free(ax->paths);
        free(ax->n_paths);
        free(ax->values);
        free(ax->scalar_key);
        free(ax->label);
    }
    free(s->axes);
    for (size_t c = 0; s->cases && c < s->n_cases; c++) {
        free(s->cases[c].name);
        free(s->cases[c].index);
        free(s->cases[c].scene);
    }
    free(s->cases);
    for (size_t c = 0; c < s->n_columns; c++) free(s->columns[c]);
    free(s->columns);
    free(s->column_axis);
    free(s->column_key);
    free(s->slurm.time);
    free(s->slurm.mem);
    free(s->slurm.partition);
    free(s->pattern);
    free(s->base_path);
    free(s->file);
    uk_study_yaml_destroy(&s->doc);
    uk_study_yaml_destroy(&s->base);
    free(s);
    *study = NULL;
}

const char *uk_study_file(const uk_study *s) { return s->file; }
const char *uk_study_base(const uk_study *s) { return s->base_path; }
const uk_study_slurm *uk_study_slurm_settings(const uk_study *s) { return &s->slurm; }
size_t uk_study_n_cases(const uk_study *s) { return s->n_cases; }
const uk_study_case *uk_study_case_at(const uk_study *s, size_t i) { return i < s->n_cases ? &s->cases[i] : NULL; }
size_t uk_study_n_columns(const uk_study *s) { return s->n_columns; }
const char *uk_study_column(const uk_study *s, size_t c) { return c < s->n_columns ? s->columns[c] : NULL; }

const char *uk_study_value(const uk_study *s, size_t case_index, size_t c)
{
    if (case_index >= s->n_cases || c >= s->n_columns) return NULL;
    const axis *ax = &s->axes[s->column_axis[c]];
    size_t v = s->cases[case_index].index[s->column_axis[c]];
    int k = s->column_key[c];
    if (k < 0) return ax->names[v];
    return uk_study_yaml_text(s->doc, ax->values[v * ax->n_keys + (size_t)k]);
}

/* ---- the cases' scenes and their check --------------------------------------- */

/* The study line of the value that sets `path` (or a key above or below it) in case c, 0 if none. */
static int varied_line(const uk_study *s, size_t c, const char *path)
{
    for (size_t a = 0; a < s->n_axes; a++) {
        const axis *ax = &s->axes[a];
        for (size_t k = 0; k < ax->n_keys; k++)
            for (size_t p = 0; p < ax->n_paths[k]; p++) {
                const char *q = ax->paths[k][p];
                size_t lq = strlen(q), lp = strlen(path);
                int under = !strncmp(path, q, lq) && (path[lq] == '\0' || path[lq] == '.' || path[lq] == '[');
                int above = lp < lq && !strncmp(path, q, lp) && (q[lp] == '.' || q[lp] == '[');
                if (under || above)
                    return uk_study_yaml_line(s->doc, ax->values[s->cases[c].index[a] * ax->n_keys + k]);
            }
    }
    return 0;
}

static int append(char **report, size_t *len, const char *line)
{
    size_t n = strlen(line);
    char *grown = realloc(*report, *len + n + 2);
    UK_CHECK(grown, UK_ERR_NOMEM, "out of memory");
    memcpy(grown + *len, line, n);
    grown[*len + n] = '\n';
    grown[*len + n + 1] = '\0';
    *report = grown;
    *len += n + 1;
    return UK_OK;
}

/* The scene reader's message for case c ("NAME:L:C: path: what") as a study error. */
static void case_error(const uk_study *s, size_t c, const char *msg, char *out, size_t n)
{
    const char *name = s->cases[c].name;
    size_t ln = strlen(name);
    const char *rest = NULL;
    if (!strncmp(msg, name, ln) && msg[ln] == ':') {
        const char *p = msg + ln + 1;
        p += strspn(p, "0123456789");
        if (*p == ':') p += 1 + strspn(p + 1, "0123456789");
        if (*p == ':' && p[1] == ' ') rest = p + 2;
    }
    if (!rest) {
        snprintf(out, n, "%s: case %s: %s", s->file, name, msg);
        return;
    }
    char path[PATH_LEN];
    size_t pl = strcspn(rest, ": ");
    snprintf(path, sizeof path, "%.*s", (int)(pl < sizeof path ? pl : sizeof path - 1), rest);
    int line = varied_line(s, c, path);
    if (line) {
        snprintf(out, n, "%s:%d: case %s: %s", s->file, line, name, rest);
        return;
    }
    int b = uk_study_yaml_find(s->base, path);
    if (b) snprintf(out, n, "%s: case %s: %s:%d: %s", s->file, name, s->base_path, uk_study_yaml_line(s->base, b), rest);
    else snprintf(out, n, "%s: case %s: %s", s->file, name, rest);
}

int uk_study_make_cases(uk_study *s, char **report, size_t *n_failed)
{
    int status = UK_OK;
    *report = NULL;
    *n_failed = 0;
    size_t report_len = 0, n_sets = 0;
    for (size_t a = 0; a < s->n_axes; a++)
        for (size_t k = 0; k < s->axes[a].n_keys; k++) n_sets += s->axes[a].n_paths[k];
    uk_yaml_set *sets = calloc(n_sets ? n_sets : 1, sizeof *sets);
    UK_CHECK(sets, UK_ERR_NOMEM, "out of memory");
    char dir[PATH_LEN];
    snprintf(dir, sizeof dir, "%s", uk_study_yaml_dir(s->base));
    for (size_t c = 0; c < s->n_cases; c++) {
        size_t i = 0;
        for (size_t a = 0; a < s->n_axes; a++) {
            const axis *ax = &s->axes[a];
            for (size_t k = 0; k < ax->n_keys; k++)
                for (size_t p = 0; p < ax->n_paths[k]; p++)
                    sets[i++] = (uk_yaml_set){ax->paths[k][p], s->doc, ax->values[s->cases[c].index[a] * ax->n_keys + k]};
        }
        free(s->cases[c].scene);
        s->cases[c].scene = NULL;
        UK_CALL_GOTO(uk_study_yaml_emit(s->base, sets, n_sets, uk_study_is_file_key, &s->cases[c].scene));
        uk_scene *scene = NULL;
        uk_excite *ex = NULL;
        int bad = uk_scene_load_text(s->cases[c].scene, s->cases[c].name, dir, &scene);
        if (bad == UK_OK && (scene->excitation.type == UK_EXCITE_RECORD || scene->excitation.type == UK_EXCITE_TABLE))
            bad = uk_excite_create(scene, &ex);
        uk_excite_destroy(&ex);
        uk_scene_destroy(&scene);
        if (bad == UK_ERR_NOMEM) {
            status = bad;
            goto cleanup;
        }
        if (bad != UK_OK) {
            char line[2048];
            case_error(s, c, uk_error_message(), line, sizeof line);
            UK_CALL_GOTO(append(report, &report_len, line));
            (*n_failed)++;
            uk_error_clear();
        }
    }
cleanup:
    free(sets);
    return status;
}
