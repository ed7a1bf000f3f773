#include "uk_study_yaml.h"

#include <errno.h>
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <yaml.h>

#include "uk_error.h"

struct uk_yaml_doc {
    yaml_document_t doc;
    char *file;
    char *dir;
};

#define PATH_LEN 1024

static char *read_all(const char *path, size_t *len)
{
    FILE *f = fopen(path, "rb");
    if (!f) return NULL;
    size_t cap = 4096, n = 0;
    char *buf = malloc(cap);
    while (buf) {
        size_t got = fread(buf + n, 1, cap - n - 1, f);
        n += got;
        if (got == 0) break;
        if (n + 1 >= cap) {
            char *grown = realloc(buf, cap *= 2);
            if (!grown) {
                free(buf);
                buf = NULL;
            }
            buf = grown;
        }
    }
    int bad = ferror(f);
    fclose(f);
    if (!buf || bad) {
        free(buf);
        return NULL;
    }
    buf[n] = '\0';
    *len = n;
    return buf;
}

/* The scene reader's rules before the document is built: no aliases (one
 * could hold itself, or expand a few lines into millions of nodes) and no
 * nesting deeper than a scene's (the document is walked recursively). */
static int check_events(const char *path, const char *text, size_t len)
{
    enum { MAX_DEPTH = 32 };
    yaml_parser_t parser;
    UK_CHECK(yaml_parser_initialize(&parser), UK_ERR_NOMEM, "out of memory");
    yaml_parser_set_input_string(&parser, (const unsigned char *)text, len);
    int status = UK_OK, depth = 0;
    for (;;) {
        yaml_event_t event;
        if (!yaml_parser_parse(&parser, &event)) {
            status = UK_ERROR(UK_ERR_INPUT, "%s:%zu:%zu: not valid YAML: %s", path, parser.problem_mark.line + 1,
                              parser.problem_mark.column + 1, parser.problem ? parser.problem : "parse error");
            break;
        }
        yaml_event_type_t type = event.type;
        size_t line = event.start_mark.line + 1, column = event.start_mark.column + 1;
        yaml_event_delete(&event);
        if (type == YAML_ALIAS_EVENT) {
            status = UK_ERROR(UK_ERR_INPUT, "%s:%zu:%zu: a YAML alias; expected the value written out (aliases are not "
                              "supported, as in scenes)", path, line, column);
            break;
        }
        if ((type == YAML_SEQUENCE_START_EVENT || type == YAML_MAPPING_START_EVENT) && ++depth > MAX_DEPTH) {
            status = UK_ERROR(UK_ERR_INPUT, "%s:%zu:%zu: nested deeper than %d lists and sections; expected a scene's "
                              "or a study's nesting", path, line, column, MAX_DEPTH);
            break;
        }
        if (type == YAML_SEQUENCE_END_EVENT || type == YAML_MAPPING_END_EVENT) depth--;
        if (type == YAML_STREAM_END_EVENT) break;
    }
    yaml_parser_delete(&parser);
    return status;
}

int uk_study_yaml_load(const char *path, uk_yaml_doc **out)
{
    int status = UK_OK;
    *out = NULL;
    size_t len = 0;
    char *text = read_all(path, &len);
    UK_CHECK(text, UK_ERR_IO, "%s: cannot read: %s", path, strerror(errno ? errno : EIO));
    if (check_events(path, text, len) != UK_OK) {
        free(text);
        return UK_ERR_INPUT;
    }
    uk_yaml_doc *d = calloc(1, sizeof *d);
    yaml_parser_t parser;
    int parser_ok = 0, doc_ok = 0;
    UK_CHECK_GOTO(d, UK_ERR_NOMEM, "out of memory");
    UK_CHECK_GOTO(yaml_parser_initialize(&parser), UK_ERR_NOMEM, "out of memory");
    parser_ok = 1;
    yaml_parser_set_input_string(&parser, (const unsigned char *)text, len);
    if (!yaml_parser_load(&parser, &d->doc)) {
        status = UK_ERROR(UK_ERR_INPUT, "%s:%zu:%zu: not valid YAML: %s", path, parser.problem_mark.line + 1,
                          parser.problem_mark.column + 1, parser.problem ? parser.problem : "parse error");
        goto cleanup;
    }
    doc_ok = 1;
    UK_CHECK_GOTO(yaml_document_get_root_node(&d->doc), UK_ERR_INPUT, "%s:1:1: the file is empty", path);
    d->file = strdup(path);
    char resolved[PATH_MAX];
    UK_CHECK_GOTO(d->file && realpath(path, resolved), UK_ERR_IO, "%s: cannot resolve its folder", path);
    char *slash = strrchr(resolved, '/');
    if (slash == resolved) slash[1] = '\0';
    else *slash = '\0';
    UK_CHECK_GOTO(d->dir = strdup(resolved), UK_ERR_NOMEM, "out of memory");
    *out = d;
    d = NULL;
cleanup:
    if (parser_ok) yaml_parser_delete(&parser);
    if (d) {
        if (doc_ok) yaml_document_delete(&d->doc);
        free(d->file);
        free(d->dir);
        free(d);
    }
    free(text);
    return status;
}

void uk_study_yaml_destroy(uk_yaml_doc **doc)
{
    if (!doc || !*doc) return;
    yaml_document_delete(&(*doc)->doc);
    free((*doc)->file);
    free((*doc)->dir);
    free(*doc);
    *doc = NULL;
}

const char *uk_study_yaml_file(const uk_yaml_doc *doc) { return doc->file; }
const char *uk_study_yaml_dir(const uk_yaml_doc *doc) { return doc->dir; }

static yaml_node_t *node_at(const uk_yaml_doc *doc, int id)
{
    return id > 0 ? yaml_document_get_node((yaml_document_t *)&doc->doc, id) : NULL;
}

int uk_study_yaml_root(const uk_yaml_doc *doc) { return node_at(doc, 1) ? 1 : 0; }

uk_ynode_kind uk_study_yaml_kind(const uk_yaml_doc *doc, int node)
{
    yaml_node_t *n = node_at(doc, node);
    if (!n) return UK_YNODE_NONE;
    switch (n->type) {
    case YAML_SCALAR_NODE: return UK_YNODE_SCALAR;
    case YAML_SEQUENCE_NODE: return UK_YNODE_SEQ;
    case YAML_MAPPING_NODE: return UK_YNODE_MAP;
    default: return UK_YNODE_NONE;
    }
}

int uk_study_yaml_line(const uk_yaml_doc *doc, int node)
{
    yaml_node_t *n = node_at(doc, node);
    return n ? (int)n->start_mark.line + 1 : 0;
}

const char *uk_study_yaml_text(const uk_yaml_doc *doc, int node)
{
    yaml_node_t *n = node_at(doc, node);
    return n && n->type == YAML_SCALAR_NODE ? (const char *)n->data.scalar.value : NULL;
}

int uk_study_yaml_is_null(const uk_yaml_doc *doc, int node)
{
    yaml_node_t *n = node_at(doc, node);
    if (!n || n->type != YAML_SCALAR_NODE || n->data.scalar.style != YAML_PLAIN_SCALAR_STYLE) return 0;
    const char *t = (const char *)n->data.scalar.value;
    return !t[0] || !strcmp(t, "~") || !strcmp(t, "null") || !strcmp(t, "Null") || !strcmp(t, "NULL");
}

int uk_study_yaml_is_number(const uk_yaml_doc *doc, int node)
{
    yaml_node_t *n = node_at(doc, node);
    if (!n || n->type != YAML_SCALAR_NODE || n->data.scalar.style != YAML_PLAIN_SCALAR_STYLE) return 0;
    const char *t = (const char *)n->data.scalar.value;
    char *end;
    errno = 0;
    (void)strtod(t, &end);
    return t[0] && !*end && strncmp(t, "0x", 2) && strncmp(t, "0X", 2);
}

size_t uk_study_yaml_len(const uk_yaml_doc *doc, int node)
{
    yaml_node_t *n = node_at(doc, node);
    if (!n) return 0;
    if (n->type == YAML_SEQUENCE_NODE) return (size_t)(n->data.sequence.items.top - n->data.sequence.items.start);
    if (n->type == YAML_MAPPING_NODE) return (size_t)(n->data.mapping.pairs.top - n->data.mapping.pairs.start);
    return 0;
}

int uk_study_yaml_item(const uk_yaml_doc *doc, int seq, size_t i)
{
    yaml_node_t *n = node_at(doc, seq);
    if (!n || n->type != YAML_SEQUENCE_NODE || i >= uk_study_yaml_len(doc, seq)) return 0;
    return n->data.sequence.items.start[i];
}

int uk_study_yaml_pair_key(const uk_yaml_doc *doc, int map, size_t i)
{
    yaml_node_t *n = node_at(doc, map);
    if (!n || n->type != YAML_MAPPING_NODE || i >= uk_study_yaml_len(doc, map)) return 0;
    return n->data.mapping.pairs.start[i].key;
}

int uk_study_yaml_pair_value(const uk_yaml_doc *doc, int map, size_t i)
{
    yaml_node_t *n = node_at(doc, map);
    if (!n || n->type != YAML_MAPPING_NODE || i >= uk_study_yaml_len(doc, map)) return 0;
    return n->data.mapping.pairs.start[i].value;
}

int uk_study_yaml_get(const uk_yaml_doc *doc, int map, const char *key)
{
    size_t n = uk_study_yaml_len(doc, map);
    if (uk_study_yaml_kind(doc, map) != UK_YNODE_MAP) return 0;
    for (size_t i = 0; i < n; i++) {
        const char *k = uk_study_yaml_text(doc, uk_study_yaml_pair_key(doc, map, i));
        if (k && !strcmp(k, key)) return uk_study_yaml_pair_value(doc, map, i);
    }
    return 0;
}

int uk_study_yaml_find(const uk_yaml_doc *doc, const char *path)
{
    int node = uk_study_yaml_root(doc);
    const char *p = path;
    char key[PATH_LEN];
    while (node && *p) {
        if (*p == '[') {
            char *end;
            long i = strtol(p + 1, &end, 10);
            if (end == p + 1 || *end != ']' || i < 0 || uk_study_yaml_kind(doc, node) != UK_YNODE_SEQ) return 0;
            node = uk_study_yaml_item(doc, node, (size_t)i);
            p = end + 1;
        } else {
            if (*p == '.') p++;
            size_t n = strcspn(p, ".[");
            if (n == 0 || n >= sizeof key) return 0;
            memcpy(key, p, n);
            key[n] = '\0';
            node = uk_study_yaml_get(doc, node, key);
            p += n;
        }
    }
    return node;
}

/* ---- emitting ------------------------------------------------------------ */

typedef struct {
    const uk_yaml_doc *base;
    const uk_yaml_set *sets;
    size_t n_sets;
    int (*is_file_key)(const char *path);
    yaml_document_t out;
} emit_ctx;

static int copy_node(emit_ctx *c, const uk_yaml_doc *src, int id, const char *path, int *out_id);

/* The replacement of `path`, or NULL. */
static const uk_yaml_set *set_for(const emit_ctx *c, const char *path)
{
    for (size_t i = 0; i < c->n_sets; i++)
        if (!strcmp(c->sets[i].path, path)) return &c->sets[i];
    return NULL;
}

/* The node at `path` (from src/id unless replaced): *out_id 0 when removed. */
static int child(emit_ctx *c, const uk_yaml_doc *src, int id, const char *path, int *out_id)
{
    const uk_yaml_set *s = set_for(c, path);
    if (s) {
        if (uk_study_yaml_is_null(s->doc, s->node)) {
            *out_id = 0;
            return UK_OK;
        }
        return copy_node(c, s->doc, s->node, path, out_id);
    }
    return copy_node(c, src, id, path, out_id);
}

static int copy_node(emit_ctx *c, const uk_yaml_doc *src, int id, const char *path, int *out_id)
{
    yaml_node_t *n = node_at(src, id);
    UK_CHECK(n, UK_ERR_INPUT, "%s: %s: no such node", src->file, path);
    char sub[PATH_LEN];
    if (n->type == YAML_SCALAR_NODE) {
        const char *text = (const char *)n->data.scalar.value;
        char *joined = NULL;
        if (c->is_file_key && c->is_file_key(path) && text[0] && text[0] != '/') {
            size_t len = strlen(src->dir) + strlen(text) + 2;
            UK_CHECK(joined = malloc(len), UK_ERR_NOMEM, "out of memory");
            snprintf(joined, len, "%s/%s", src->dir, text);
            char clean[PATH_MAX]; /* without the "..": the file as it is, when it is there */
            if (realpath(joined, clean) && strlen(clean) < len) snprintf(joined, len, "%s", clean);
            text = joined;
        }
        *out_id = yaml_document_add_scalar(&c->out, n->tag, (yaml_char_t *)text, (int)strlen(text),
                                           joined ? YAML_ANY_SCALAR_STYLE : n->data.scalar.style);
        free(joined);
        UK_CHECK(*out_id, UK_ERR_NOMEM, "out of memory");
        return UK_OK;
    }
    if (n->type == YAML_SEQUENCE_NODE) {
        int seq = yaml_document_add_sequence(&c->out, n->tag, n->data.sequence.style);
        UK_CHECK(seq, UK_ERR_NOMEM, "out of memory");
        size_t len = uk_study_yaml_len(src, id);
        for (size_t i = 0; i < len; i++) {
            snprintf(sub, sizeof sub, "%s[%zu]", path, i);
            int item;
            UK_CALL(child(c, src, uk_study_yaml_item(src, id, i), sub, &item));
            if (item) UK_CHECK(yaml_document_append_sequence_item(&c->out, seq, item), UK_ERR_NOMEM, "out of memory");
        }
        *out_id = seq;
        return UK_OK;
    }
    int map = yaml_document_add_mapping(&c->out, n->tag, n->data.mapping.style);
    UK_CHECK(map, UK_ERR_NOMEM, "out of memory");
    size_t len = uk_study_yaml_len(src, id);
    for (size_t i = 0; i < len; i++) {
        int k = uk_study_yaml_pair_key(src, id, i);
        const char *key = uk_study_yaml_text(src, k);
        UK_CHECK(key, UK_ERR_INPUT, "%s:%d: %s: a key that is not a scalar", src->file, uk_study_yaml_line(src, k),
                 path[0] ? path : "(top level)");
        snprintf(sub, sizeof sub, "%s%s%s", path, path[0] ? "." : "", key);
        int value;
        UK_CALL(child(c, src, uk_study_yaml_pair_value(src, id, i), sub, &value));
        if (!value) continue;
        int key_id;
        UK_CALL(copy_node(c, src, k, "", &key_id));
        UK_CHECK(yaml_document_append_mapping_pair(&c->out, map, key_id, value), UK_ERR_NOMEM, "out of memory");
    }
    *out_id = map;
    return UK_OK;
}

typedef struct {
    char *buf;
    size_t n, cap;
    int failed;
} text_sink;

static int sink_write(void *data, unsigned char *buffer, size_t size)
{
    text_sink *s = data;
    if (s->n + size + 1 > s->cap) {
        size_t cap = s->cap ? s->cap : 4096;
        while (cap < s->n + size + 1) cap *= 2;
        char *grown = realloc(s->buf, cap);
        if (!grown) {
            s->failed = 1;
            return 0;
        }
        s->buf = grown;
        s->cap = cap;
    }
    memcpy(s->buf + s->n, buffer, size);
    s->n += size;
    s->buf[s->n] = '\0';
    return 1;
}

int uk_study_yaml_emit(const uk_yaml_doc *base, const uk_yaml_set *sets, size_t n_sets,
                       int (*is_file_key)(const char *path), char **text)
{
    int status = UK_OK;
    *text = NULL;
    emit_ctx c;
    memset(&c, 0, sizeof c);
    c.base = base;
    c.sets = sets;
    c.n_sets = n_sets;
    c.is_file_key = is_file_key;
    yaml_emitter_t em;
    int doc_ok = 0, em_ok = 0;
    text_sink sink = {0};
    yaml_tag_directive_t none = {0};
    UK_CHECK(yaml_document_initialize(&c.out, NULL, &none, &none, 1, 1), UK_ERR_NOMEM, "out of memory");
    doc_ok = 1;
    int root;
    UK_CALL_GOTO(copy_node(&c, base, uk_study_yaml_root(base), "", &root));
    UK_CHECK_GOTO(yaml_emitter_initialize(&em), UK_ERR_NOMEM, "out of memory");
    em_ok = 1;
    yaml_emitter_set_output(&em, sink_write, &sink);
    yaml_emitter_set_unicode(&em, 1);
    yaml_emitter_set_width(&em, 120);
    UK_CHECK_GOTO(yaml_emitter_open(&em), UK_ERR_LIB, "libyaml: cannot emit: %s", em.problem ? em.problem : "?");
    doc_ok = 0; /* yaml_emitter_dump deletes the document, also on failure */
    UK_CHECK_GOTO(yaml_emitter_dump(&em, &c.out) && yaml_emitter_close(&em) && yaml_emitter_flush(&em) && !sink.failed,
                  sink.failed ? UK_ERR_NOMEM : UK_ERR_LIB, "libyaml: cannot emit the scene: %s",
                  em.problem ? em.problem : "out of memory");
    *text = sink.buf;
    sink.buf = NULL;
cleanup:
    if (em_ok) yaml_emitter_delete(&em);
    if (doc_ok) yaml_document_delete(&c.out);
    free(sink.buf);
    return status;
}
