#include "uk_scene_yaml.h"

#include <cyaml/cyaml.h>
#include <yaml.h>

#include <malloc.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "uk_error.h"

/* ------------------------------------------------------------------------ */
/* Pass 1: libyaml events -> key locations                                   */

enum { MAX_DEPTH = 32, PATH_MAX_LEN = 256 };

typedef struct {
    int is_sequence;
    int expecting_key; /* mapping: next scalar is a key */
    long index;        /* sequence: index of the next entry */
    char key[PATH_MAX_LEN / 2];
    int key_line, key_column;
    size_t path_len;   /* length of the path of this container */
} frame;

typedef struct {
    uk_scene_location *locs;
    size_t n, cap;
} loc_list;

static int loc_push(loc_list *l, const char *path, int line, int column, const char *text)
{
    if (l->n == l->cap) {
        size_t cap = l->cap ? 2 * l->cap : 64;
        uk_scene_location *p = realloc(l->locs, cap * sizeof *p);
        UK_CHECK(p, UK_ERR_NOMEM, "out of memory reading the scene");
        l->locs = p;
        l->cap = cap;
    }
    uk_scene_location *e = &l->locs[l->n];
    e->path = strdup(path);
    e->text = text ? strdup(text) : NULL;
    e->line = line;
    e->column = column;
    UK_CHECK(e->path && (!text || e->text), UK_ERR_NOMEM, "out of memory reading the scene");
    l->n++;
    return UK_OK;
}

void uk_scene_yaml_free_locations(uk_scene_location *locs, size_t n)
{
    for (size_t i = 0; i < n; i++) {
        free(locs[i].path);
        free(locs[i].text);
    }
    free(locs);
}

/* The path of the node about to start in the innermost container. */
static void child_path(const frame *stack, int depth, const char *path, size_t path_len_parent, char *out)
{
    const frame *f = &stack[depth - 1];
    int n = (int)(path_len_parent < PATH_MAX_LEN / 2 ? path_len_parent : PATH_MAX_LEN / 2 - 1);
    if (f->is_sequence)
        snprintf(out, PATH_MAX_LEN, "%.*s[%ld]", n, path, f->index);
    else if (n == 0)
        snprintf(out, PATH_MAX_LEN, "%.*s", PATH_MAX_LEN / 2 - 1, f->key);
    else
        snprintf(out, PATH_MAX_LEN, "%.*s.%.*s", n, path, PATH_MAX_LEN / 2 - 2, f->key);
}

int uk_scene_yaml_locate(const char *text, const char *name, uk_scene_location **locs_out, size_t *n_out)
{
    int status = UK_OK;
    yaml_parser_t parser;
    yaml_event_t event;
    frame stack[MAX_DEPTH];
    int depth = 0, done = 0;
    char path[PATH_MAX_LEN] = "";
    loc_list list = {0};

    *locs_out = NULL;
    *n_out = 0;
    UK_CHECK(yaml_parser_initialize(&parser), UK_ERR_LIB, "%s: cannot start the YAML parser", name);
    yaml_parser_set_input_string(&parser, (const unsigned char *)text, strlen(text));

    while (!done) {
        if (!yaml_parser_parse(&parser, &event)) {
            const char *ctx = parser.context ? parser.context : NULL;
            status = uk_error_set(UK_ERR_INPUT, __FILE__, __LINE__,
                                  "%s:%zu:%zu: malformed YAML: %s%s%s", name,
                                  parser.problem_mark.line + 1, parser.problem_mark.column + 1,
                                  parser.problem ? parser.problem : "syntax error",
                                  ctx ? " " : "", ctx ? ctx : "");
            goto cleanup;
        }
        int line = (int)event.start_mark.line + 1, column = (int)event.start_mark.column + 1;
        switch (event.type) {
        case YAML_STREAM_END_EVENT:
            done = 1;
            break;
        case YAML_ALIAS_EVENT:
            status = uk_error_set(UK_ERR_INPUT, __FILE__, __LINE__,
                                  "%s:%d:%d: YAML aliases are not supported in scenes", name, line, column);
            goto cleanup;
        case YAML_SCALAR_EVENT:
        case YAML_MAPPING_START_EVENT:
        case YAML_SEQUENCE_START_EVENT: {
            int is_scalar = event.type == YAML_SCALAR_EVENT;
            if (depth > 0 && !stack[depth - 1].is_sequence && stack[depth - 1].expecting_key) {
                /* a mapping key */
                if (!is_scalar) {
                    status = uk_error_set(UK_ERR_INPUT, __FILE__, __LINE__,
                                          "%s:%d:%d: malformed scene: a key must be a plain name", name, line, column);
                    goto cleanup;
                }
                frame *f = &stack[depth - 1];
                snprintf(f->key, sizeof f->key, "%s", (const char *)event.data.scalar.value);
                f->key_line = line;
                f->key_column = column;
                f->expecting_key = 0;
                break;
            }
            char node_path[PATH_MAX_LEN] = "";
            int loc_line = line, loc_column = column;
            if (depth > 0) {
                frame *f = &stack[depth - 1];
                child_path(stack, depth, path, f->path_len, node_path);
                if (!f->is_sequence && !is_scalar) {
                    /* a section: point at its key, where a reader looks for it */
                    loc_line = f->key_line;
                    loc_column = f->key_column;
                }
                UK_CALL_GOTO(loc_push(&list, node_path, loc_line, loc_column,
                                      is_scalar ? (const char *)event.data.scalar.value : NULL));
                if (f->is_sequence) f->index++;
                else f->expecting_key = 1;
            }
            if (!is_scalar) {
                if (depth == MAX_DEPTH) {
                    status = uk_error_set(UK_ERR_INPUT, __FILE__, __LINE__,
                                          "%s:%d:%d: scene nested too deeply", name, line, column);
                    goto cleanup;
                }
                frame *g = &stack[depth++];
                memset(g, 0, sizeof *g);
                g->is_sequence = event.type == YAML_SEQUENCE_START_EVENT;
                g->expecting_key = !g->is_sequence;
                snprintf(path, sizeof path, "%s", node_path);
                g->path_len = strlen(path);
            }
            break;
        }
        case YAML_MAPPING_END_EVENT:
        case YAML_SEQUENCE_END_EVENT:
            depth--;
            path[depth > 0 ? stack[depth - 1].path_len : 0] = '\0';
            if (depth > 0) {
                /* restore the parent's path (its own container path) */
                path[stack[depth - 1].path_len] = '\0';
            }
            break;
        default:
            break;
        }
        yaml_event_delete(&event);
    }
    *locs_out = list.locs;
    *n_out = list.n;
    list.locs = NULL;
    list.n = 0;
cleanup:
    if (status != UK_OK && !done) yaml_event_delete(&event);
    yaml_parser_delete(&parser);
    uk_scene_yaml_free_locations(list.locs, list.n);
    return status;
}

/* ------------------------------------------------------------------------ */
/* Pass 2: libcyaml schema                                                    */

static const cyaml_strval_t shape_strings[] = {
    {"cylinder", UK_TANK_CYLINDER}, {"box", UK_TANK_BOX}, {"geo", UK_TANK_GEO}};
static const cyaml_strval_t excite_strings[] = {
    {"none", UK_EXCITE_NONE}, {"sine", UK_EXCITE_SINE}, {"table", UK_EXCITE_TABLE}, {"record", UK_EXCITE_RECORD}};
static const cyaml_strval_t axis_strings[] = {{"x", UK_AXIS_X}, {"y", UK_AXIS_Y}, {"z", UK_AXIS_Z}};
static const cyaml_strval_t format_strings[] = {
    {"knet", UK_MOTION_KNET}, {"peer", UK_MOTION_PEER}, {"table", UK_MOTION_TABLE}};
static const cyaml_strval_t units_strings[] = {{"m/s2", UK_MOTION_M_S2}, {"g", UK_MOTION_G}, {"gal", UK_MOTION_GAL}};
static const cyaml_strval_t baseline_strings[] = {{"mean", UK_BASELINE_MEAN}, {"none", UK_BASELINE_NONE}};
static const cyaml_strval_t surface_strings[] = {
    {"linear", UK_SURFACE_LINEAR}, {"nonlinear", UK_SURFACE_NONLINEAR}};
static const cyaml_strval_t precision_strings[] = {{"float64", UK_PRECISION_FLOAT64}, {"float32", UK_PRECISION_FLOAT32}};
static const cyaml_strval_t fluid_strings[] = {
    {"bem", UK_FLUID_BEM}, {"hydrostatic", UK_FLUID_HYDROSTATIC}};
static const cyaml_strval_t coupling_strings[] = {
    {"implicit", UK_COUPLING_IMPLICIT}, {"explicit", UK_COUPLING_EXPLICIT}};
static const cyaml_strval_t roof_strings[] = {
    {"plate", UK_ROOF_PLATE}, {"single-deck", UK_ROOF_SINGLE_DECK}, {"double-deck", UK_ROOF_DOUBLE_DECK}};
static const cyaml_strval_t roof_model_strings[] = {
    {"auto", UK_ROOF_MODEL_AUTO}, {"edem", UK_ROOF_MODEL_EDEM}, {"linear", UK_ROOF_MODEL_LINEAR}};
static const cyaml_strval_t lattice_strings[] = {
    {"square", UK_LATTICE_SQUARE}, {"hex", UK_LATTICE_HEX}};
static const cyaml_strval_t round_strings[] = {{"exact", UK_ROUND_EXACT}, {"nearest", UK_ROUND_NEAREST}};
static const cyaml_strval_t load_strings[] = {
    {"uniform", UK_LOAD_UNIFORM}, {"point", UK_LOAD_POINT}};

#define N_OF(a) (sizeof(a) / sizeof((a)[0]))
#define OPT CYAML_FLAG_OPTIONAL

static const cyaml_schema_field_t tank_fields[] = {
    CYAML_FIELD_ENUM("shape", CYAML_FLAG_DEFAULT, uk_tank_settings, shape, shape_strings, N_OF(shape_strings)),
    CYAML_FIELD_FLOAT("radius", OPT, uk_tank_settings, radius),
    CYAML_FIELD_FLOAT("length", OPT, uk_tank_settings, length),
    CYAML_FIELD_FLOAT("width", OPT, uk_tank_settings, width),
    CYAML_FIELD_FLOAT("liquid_depth", CYAML_FLAG_DEFAULT, uk_tank_settings, liquid_depth),
    CYAML_FIELD_FLOAT("height", CYAML_FLAG_DEFAULT, uk_tank_settings, height),
    CYAML_FIELD_STRING_PTR("geo", CYAML_FLAG_POINTER | OPT, uk_tank_settings, geo, 1, CYAML_UNLIMITED),
    CYAML_FIELD_END};

static const cyaml_schema_field_t liquid_fields[] = {
    CYAML_FIELD_FLOAT("density", OPT, uk_liquid_settings, density),
    CYAML_FIELD_FLOAT("damping", OPT, uk_liquid_settings, damping),
    CYAML_FIELD_END};

static const cyaml_schema_field_t mesh_fields[] = {
    CYAML_FIELD_FLOAT("size", OPT, uk_mesh_settings, size),
    CYAML_FIELD_FLOAT("surface_size", OPT, uk_mesh_settings, surface_size),
    CYAML_FIELD_FLOAT("gap_size", OPT, uk_mesh_settings, gap_size),
    CYAML_FIELD_INT("max_elements", OPT, uk_mesh_settings, max_elements),
    CYAML_FIELD_END};

static const cyaml_schema_field_t component_fields[] = {
    CYAML_FIELD_ENUM("axis", CYAML_FLAG_DEFAULT, uk_record_component, axis, axis_strings, N_OF(axis_strings)),
    CYAML_FIELD_STRING_PTR("file", CYAML_FLAG_POINTER, uk_record_component, file, 1, CYAML_UNLIMITED),
    CYAML_FIELD_ENUM("format", CYAML_FLAG_DEFAULT, uk_record_component, format, format_strings, N_OF(format_strings)),
    CYAML_FIELD_ENUM("units", OPT, uk_record_component, units, units_strings, N_OF(units_strings)),
    CYAML_FIELD_FLOAT("scale", OPT, uk_record_component, scale),
    CYAML_FIELD_FLOAT("delay", OPT, uk_record_component, delay),
    CYAML_FIELD_ENUM("baseline", OPT, uk_record_component, baseline, baseline_strings, N_OF(baseline_strings)),
    CYAML_FIELD_END};
static const cyaml_schema_value_t component_schema = {
    CYAML_VALUE_MAPPING(CYAML_FLAG_DEFAULT, uk_record_component, component_fields)};

static const cyaml_schema_field_t excitation_fields[] = {
    CYAML_FIELD_ENUM("type", CYAML_FLAG_DEFAULT, uk_excitation_settings, type, excite_strings, N_OF(excite_strings)),
    CYAML_FIELD_SEQUENCE_COUNT("components", CYAML_FLAG_POINTER | OPT, uk_excitation_settings, components,
                               n_components, &component_schema, 0, CYAML_UNLIMITED),
    CYAML_FIELD_IGNORE("axis", OPT), /* a name or a vector: read from the locations */
    CYAML_FIELD_FLOAT("amplitude", OPT, uk_excitation_settings, amplitude),
    CYAML_FIELD_FLOAT("frequency", OPT, uk_excitation_settings, frequency),
    CYAML_FIELD_FLOAT("phase", OPT, uk_excitation_settings, phase),
    CYAML_FIELD_STRING_PTR("file", CYAML_FLAG_POINTER | OPT, uk_excitation_settings, file, 1, CYAML_UNLIMITED),
    CYAML_FIELD_END};

static const cyaml_schema_field_t time_fields[] = {
    CYAML_FIELD_FLOAT("end", CYAML_FLAG_DEFAULT, uk_time_settings, end),
    CYAML_FIELD_FLOAT("step", OPT, uk_time_settings, step),
    CYAML_FIELD_END};

static const cyaml_schema_field_t probe_fields[] = {
    CYAML_FIELD_STRING_PTR("name", CYAML_FLAG_POINTER, uk_probe, name, 1, 64),
    CYAML_FIELD_FLOAT("x", CYAML_FLAG_DEFAULT, uk_probe, x),
    CYAML_FIELD_FLOAT("y", CYAML_FLAG_DEFAULT, uk_probe, y),
    CYAML_FIELD_END};
static const cyaml_schema_value_t probe_schema = {CYAML_VALUE_MAPPING(CYAML_FLAG_DEFAULT, uk_probe, probe_fields)};

static const cyaml_schema_field_t output_fields[] = {
    CYAML_FIELD_FLOAT("interval", OPT, uk_output_settings, interval),
    CYAML_FIELD_ENUM("precision", OPT, uk_output_settings, precision, precision_strings, N_OF(precision_strings)),
    CYAML_FIELD_ENUM("round", OPT, uk_output_settings, round, round_strings, N_OF(round_strings)),
    CYAML_FIELD_SEQUENCE_COUNT("probes", CYAML_FLAG_POINTER | OPT, uk_output_settings, probes, n_probes,
                               &probe_schema, 0, CYAML_UNLIMITED),
    CYAML_FIELD_INT("checkpoint_every", OPT, uk_output_settings, checkpoint_every),
    CYAML_FIELD_END};

static const cyaml_schema_field_t material_fields[] = {
    CYAML_FIELD_FLOAT("young", OPT, uk_material, young),
    CYAML_FIELD_FLOAT("poisson", OPT, uk_material, poisson),
    CYAML_FIELD_FLOAT("thickness", OPT, uk_material, thickness),
    CYAML_FIELD_END};

static const cyaml_schema_field_t load_fields[] = {
    CYAML_FIELD_ENUM("type", CYAML_FLAG_DEFAULT, uk_load, type, load_strings, N_OF(load_strings)),
    CYAML_FIELD_FLOAT("pressure", OPT, uk_load, pressure),
    CYAML_FIELD_FLOAT("x", OPT, uk_load, x),
    CYAML_FIELD_FLOAT("y", OPT, uk_load, y),
    CYAML_FIELD_FLOAT("force", OPT, uk_load, force),
    CYAML_FIELD_END};
static const cyaml_schema_value_t load_schema = {CYAML_VALUE_MAPPING(CYAML_FLAG_DEFAULT, uk_load, load_fields)};

static const cyaml_schema_field_t seal_fields[] = {
    CYAML_FIELD_FLOAT("stiffness", OPT, uk_seal_settings, stiffness),
    CYAML_FIELD_FLOAT("damping", OPT, uk_seal_settings, damping),
    CYAML_FIELD_FLOAT("friction", OPT, uk_seal_settings, friction),
    CYAML_FIELD_END};

static const cyaml_schema_field_t roof_fields[] = {
    CYAML_FIELD_ENUM("type", CYAML_FLAG_DEFAULT, uk_roof_settings, type, roof_strings, N_OF(roof_strings)),
    CYAML_FIELD_FLOAT("particle_radius", CYAML_FLAG_DEFAULT, uk_roof_settings, particle_radius),
    CYAML_FIELD_FLOAT("density", CYAML_FLAG_DEFAULT, uk_roof_settings, density),
    CYAML_FIELD_INT("layers", OPT, uk_roof_settings, layers),
    CYAML_FIELD_ENUM("lattice", OPT, uk_roof_settings, lattice, lattice_strings, N_OF(lattice_strings)),
    CYAML_FIELD_FLOAT("rim_gap", OPT, uk_roof_settings, rim_gap),
    CYAML_FIELD_FLOAT("pontoon_width", OPT, uk_roof_settings, pontoon_width),
    CYAML_FIELD_MAPPING("material", OPT, uk_roof_settings, material, material_fields),
    CYAML_FIELD_SEQUENCE_COUNT("loads", CYAML_FLAG_POINTER | OPT, uk_roof_settings, loads, n_loads,
                               &load_schema, 0, CYAML_UNLIMITED),
    CYAML_FIELD_SEQUENCE_COUNT("track", CYAML_FLAG_POINTER | OPT, uk_roof_settings, track, n_track,
                               &probe_schema, 0, CYAML_UNLIMITED),
    CYAML_FIELD_FLOAT("damping_ratio", OPT, uk_roof_settings, damping_ratio),
    CYAML_FIELD_FLOAT("contact_damping_ratio", OPT, uk_roof_settings, contact_damping_ratio),
    CYAML_FIELD_FLOAT("friction", OPT, uk_roof_settings, friction),
    CYAML_FIELD_FLOAT("bond_gap", OPT, uk_roof_settings, bond_gap),
    CYAML_FIELD_FLOAT("break_strain", OPT, uk_roof_settings, break_strain),
    CYAML_FIELD_FLOAT("break_force", OPT, uk_roof_settings, break_force),
    CYAML_FIELD_FLOAT("time_step", OPT, uk_roof_settings, time_step),
    CYAML_FIELD_FLOAT("mass_damping", OPT, uk_roof_settings, mass_damping),
    CYAML_FIELD_MAPPING("seal", OPT, uk_roof_settings, seal, seal_fields),
    CYAML_FIELD_ENUM("model", OPT, uk_roof_settings, model, roof_model_strings, N_OF(roof_model_strings)),
    CYAML_FIELD_FLOAT("cutoff_frequency", OPT, uk_roof_settings, cutoff_frequency),
    CYAML_FIELD_FLOAT("strain_limit", OPT, uk_roof_settings, strain_limit),
    CYAML_FIELD_FLOAT("rotation_limit", OPT, uk_roof_settings, rotation_limit),
    CYAML_FIELD_INT("max_particles", OPT, uk_roof_settings, max_particles),
    CYAML_FIELD_END};

static const cyaml_schema_field_t nonlinear_fields[] = {
    CYAML_FIELD_INT("smoothing_interval", OPT, uk_nonlinear_settings, smoothing_interval),
    CYAML_FIELD_FLOAT("smoothing_strength", OPT, uk_nonlinear_settings, smoothing_strength),
    CYAML_FIELD_BOOL("volume_correction", OPT, uk_nonlinear_settings, volume_correction),
    CYAML_FIELD_END};

static const cyaml_schema_field_t scene_fields[] = {
    CYAML_FIELD_FLOAT("gravity", OPT, uk_scene, gravity),
    CYAML_FIELD_MAPPING("tank", CYAML_FLAG_DEFAULT, uk_scene, tank, tank_fields),
    CYAML_FIELD_MAPPING("liquid", OPT, uk_scene, liquid, liquid_fields),
    CYAML_FIELD_MAPPING("mesh", OPT, uk_scene, mesh, mesh_fields),
    CYAML_FIELD_MAPPING("excitation", OPT, uk_scene, excitation, excitation_fields),
    CYAML_FIELD_ENUM("free_surface", OPT, uk_scene, free_surface, surface_strings, N_OF(surface_strings)),
    CYAML_FIELD_ENUM("fluid", OPT, uk_scene, fluid, fluid_strings, N_OF(fluid_strings)),
    CYAML_FIELD_ENUM("coupling", OPT, uk_scene, coupling, coupling_strings, N_OF(coupling_strings)),
    CYAML_FIELD_MAPPING("time", CYAML_FLAG_DEFAULT, uk_scene, time, time_fields),
    CYAML_FIELD_MAPPING("output", OPT, uk_scene, output, output_fields),
    CYAML_FIELD_MAPPING("roof", OPT, uk_scene, roof, roof_fields),
    CYAML_FIELD_MAPPING("nonlinear", OPT, uk_scene, nonlinear, nonlinear_fields),
    CYAML_FIELD_END};

static const cyaml_schema_value_t scene_schema = {CYAML_VALUE_MAPPING(CYAML_FLAG_POINTER, uk_scene, scene_fields)};

/* ------------------------------------------------------------------------ */
/* Numbers: libcyaml takes the longest prefix strtod/strtoll accept ("1,5" is
 * 1, "0x0.6" is 0.375, "3.7" as an integer is 3), so every number key's text
 * is checked against YAML's own syntax before libcyaml reads it.            */

static int digits(const char **p)
{
    const char *q = *p;
    while (**p >= '0' && **p <= '9') (*p)++;
    return *p > q;
}

int uk_scene_yaml_number_ok(const char *text, int integer)
{
    const char *p = text;
    if (*p == '+' || *p == '-') p++;
    if (integer) { /* [-+]?(0|[1-9][0-9]*): no octal or hex look-alikes */
        if (p[0] == '0') return p[1] == '\0';
        return digits(&p) && *p == '\0';
    }
    /* [-+]?(\.[0-9]+|[0-9]+(\.[0-9]*)?)([eE][-+]?[0-9]+)? (YAML 1.2 core schema, decimal) */
    int whole = digits(&p), frac = 0;
    if (*p == '.') {
        p++;
        frac = digits(&p);
    }
    if (!whole && !frac) return 0;
    if (*p == 'e' || *p == 'E') {
        p++;
        if (*p == '+' || *p == '-') p++;
        if (!digits(&p)) return 0;
    }
    return *p == '\0';
}

/* The schema value at a location path ("roof.loads[2].x"), NULL if none. */
static const cyaml_schema_value_t *schema_at(const cyaml_schema_field_t *fields, const char *path)
{
    const cyaml_schema_value_t *v = NULL;
    const char *p = path;
    while (*p) {
        if (*p == '[') { /* a sequence entry */
            if (!v || v->type != CYAML_SEQUENCE) return NULL;
            v = v->sequence.entry;
            p = strchr(p, ']');
            if (!p) return NULL;
            p++;
        } else {
            if (*p == '.') p++;
            if (v) {
                if (v->type != CYAML_MAPPING) return NULL;
                fields = v->mapping.fields;
            }
            size_t n = strcspn(p, ".[");
            const cyaml_schema_field_t *f = fields;
            while (f->key && !(strlen(f->key) == n && strncmp(f->key, p, n) == 0)) f++;
            if (!f->key) return NULL;
            v = &f->value;
            p += n;
        }
    }
    return v;
}

static int check_numbers(const cyaml_schema_field_t *fields, const uk_scene *scene,
                         const char *(*describe)(const char *))
{
    for (size_t i = 0; i < scene->n_locations; i++) {
        const uk_scene_location *l = &scene->locations[i];
        const cyaml_schema_value_t *v = l->text ? schema_at(fields, l->path) : NULL;
        if (!v || (v->type != CYAML_FLOAT && v->type != CYAML_INT && v->type != CYAML_UINT)) continue;
        int integer = v->type != CYAML_FLOAT;
        if (uk_scene_yaml_number_ok(l->text, integer)) continue;
        const char *d = describe(l->path);
        return uk_scene_error(scene, l->path, "expected %s, got \"%s\" (not %s)", d[0] ? d : "a number", l->text,
                              integer ? "a whole number" : "a plain decimal number");
    }
    return UK_OK;
}

/* libcyaml reports through a log callback: keep the error lines. */
typedef struct {
    char text[4096];
    size_t len;
} log_buffer;

static void collect_log(cyaml_log_t level, void *ctx, const char *fmt, va_list args)
{
    log_buffer *b = ctx;
    if (level < CYAML_LOG_ERROR || b->len >= sizeof b->text - 1) return;
    /* each line at most 255 bytes: a long value must not push the backtrace
     * (the key's path, hence its location) out of the buffer */
    char line[256];
    int n = vsnprintf(line, sizeof line, fmt, args);
    if (n < 0) return;
    if ((size_t)n >= sizeof line) line[sizeof line - 2] = '\n';
    b->len += (size_t)snprintf(b->text + b->len, sizeof b->text - b->len, "%s", line);
    if (b->len > sizeof b->text - 1) b->len = sizeof b->text - 1;
}

/* libcyaml grows a sequence one entry at a time: a block that has room is
 * kept, one that has none at least doubles, so a list of n entries costs O(n)
 * copying rather than O(n^2) (64k probes) whatever realloc does. */
static void *plain_alloc(void *ctx, void *ptr, size_t size)
{
    if (size == 0) {
        free(ptr);
        return NULL;
    }
    if (ptr) {
        size_t have = malloc_usable_size(ptr);
        if (size <= have) return ptr;
        if (size < 2 * have) size = 2 * have;
    }
    return realloc(ptr, size);
}

/* The key path of the innermost node in libcyaml's backtrace. */
static void backtrace_path(const char *log, char *out, size_t out_len)
{
    char parts[MAX_DEPTH][PATH_MAX_LEN];
    int n = 0;
    const char *p = log;
    while ((p = strstr(p, "\n  in ")) != NULL && n < MAX_DEPTH) {
        p += 6;
        const char *q;
        if (strncmp(p, "mapping field '", 15) == 0 && (q = strchr(p + 15, '\'')) != NULL) {
            snprintf(parts[n++], PATH_MAX_LEN, ".%.*s", (int)(q - p - 15), p + 15);
        } else if (strncmp(p, "sequence entry '", 16) == 0) {
            /* libcyaml counts entries from 1 */
            snprintf(parts[n++], PATH_MAX_LEN, "[%ld]", strtol(p + 16, NULL, 10) - 1);
        }
    }
    out[0] = '\0';
    for (int i = n - 1; i >= 0; i--) strncat(out, parts[i], out_len - strlen(out) - 1);
    if (out[0] == '.') memmove(out, out + 1, strlen(out));
}

/* The message libcyaml gave before its backtrace, without "Load: ". */
static void first_message(const char *log, char *out, size_t out_len)
{
    const char *p = strncmp(log, "Load: ", 6) == 0 ? log + 6 : log;
    size_t n = strcspn(p, "\n");
    snprintf(out, out_len, "%.*s", (int)n, p);
}

static const char *after(const char *msg, const char *prefix)
{
    size_t n = strlen(prefix);
    return strncmp(msg, prefix, n) == 0 ? msg + n : NULL;
}

static int translate_error(const uk_scene *scene, const char *log, cyaml_err_t err,
                           const char *(*describe)(const char *))
{
    char path[PATH_MAX_LEN], msg[512], key_path[PATH_MAX_LEN * 2];
    backtrace_path(log, path, sizeof path);
    first_message(log, msg, sizeof msg);
    const char *key;

    if ((key = after(msg, "Unexpected key: ")) != NULL) {
        /* the backtrace's innermost field is the mapping holding the key;
         * libcyaml also lists the field read before it, so trim to the parent */
        snprintf(key_path, sizeof key_path, "%s", path);
        const uk_scene_location *here;
        for (;;) {
            char candidate[PATH_MAX_LEN * 2];
            snprintf(candidate, sizeof candidate, "%.*s%s%.*s", PATH_MAX_LEN, key_path, key_path[0] ? "." : "",
                     PATH_MAX_LEN - 2, key);
            here = uk_scene_where(scene, candidate);
            if (here || key_path[0] == '\0') {
                snprintf(key_path, sizeof key_path, "%s", candidate);
                break;
            }
            char *dot = strrchr(key_path, '.');
            char *bracket = strrchr(key_path, '[');
            char *cut = dot > bracket ? dot : bracket;
            if (cut) *cut = '\0'; else key_path[0] = '\0';
        }
        return uk_scene_error(scene, key_path, "unknown key (see docs/scenes.md for the keys of this section)");
    }
    if ((key = after(msg, "Missing required mapping field: ")) != NULL) {
        /* the innermost backtrace entry is the last field read in the mapping */
        char parent[PATH_MAX_LEN];
        snprintf(parent, sizeof parent, "%s", path);
        char candidate[PATH_MAX_LEN * 2];
        for (;;) {
            char *dot = strrchr(parent, '.');
            char *bracket = strrchr(parent, '[');
            snprintf(candidate, sizeof candidate, "%s%s%.*s", parent, parent[0] ? "." : "", PATH_MAX_LEN - 2, key);
            const char *d = describe(candidate);
            if (d[0] != '\0' || parent[0] == '\0') break;
            char *cut = dot > bracket ? dot : bracket;
            if (cut) *cut = '\0'; else parent[0] = '\0';
        }
        const char *d = describe(candidate);
        return uk_scene_error(scene, candidate, "missing required key%s%s%s", d[0] ? " (expected " : "", d,
                              d[0] ? ")" : "");
    }
    if ((key = after(msg, "Mapping field already seen: ")) != NULL)
        return uk_scene_error(scene, path, "key given twice");

    const uk_scene_location *here = uk_scene_where(scene, path);
    const char *d = describe(path);
    if (here && here->text)
        return uk_scene_error(scene, path, "expected %s, got \"%s\"", d[0] ? d : "a different value", here->text);
    if (here)
        return uk_scene_error(scene, path, "expected %s, got a %s", d[0] ? d : "a different value",
                              strstr(msg, "SEQUENCE") ? "list" : "section");
    if (path[0] == '\0' && strstr(msg, "MAPPING"))
        return uk_error_set(UK_ERR_INPUT, __FILE__, __LINE__, "%s:1:1: expected a scene (a mapping of keys), got %s",
                            scene->file, strstr(msg, "SCALAR") ? "a plain value" : "something else");
    return uk_scene_error(scene, path, "%s (%s)", msg, cyaml_strerror(err));
}

int uk_scene_yaml_load(const char *text, const uk_scene *scene_for_errors,
                       const char *(*describe)(const char *path), uk_scene **out)
{
    log_buffer log = {.len = 0};
    log.text[0] = '\0';
    cyaml_config_t config = {
        .log_fn = collect_log,
        .log_ctx = &log,
        .mem_fn = plain_alloc,
        .mem_ctx = NULL,
        .log_level = CYAML_LOG_ERROR,
        .flags = CYAML_CFG_NO_ALIAS,
    };
    uk_scene *scene = NULL;
    *out = NULL;
    UK_CALL(check_numbers(scene_fields, scene_for_errors, describe));
    cyaml_err_t err = cyaml_load_data((const uint8_t *)text, strlen(text), &config, &scene_schema,
                                      (cyaml_data_t **)&scene, NULL);
    if (err != CYAML_OK) {
        if (scene) cyaml_free(&config, &scene_schema, scene, 0);
        if (err == CYAML_ERR_OOM) return UK_ERROR(UK_ERR_NOMEM, "out of memory reading %s", scene_for_errors->file);
        return translate_error(scene_for_errors, log.text, err, describe);
    }
    if (!scene) {
        /* an empty document */
        return uk_error_set(UK_ERR_INPUT, __FILE__, __LINE__, "%s:1:1: the scene is empty (expected at least tank and time)",
                            scene_for_errors->file);
    }
    *out = scene;
    return UK_OK;
}
