#include "uk_scene.h"

#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "uk_error.h"
#include "uk_scene_yaml.h"

/* ------------------------------------------------------------------------ */
/* What each key holds: used for "expected ..." in every message.           */

typedef struct {
    const char *path; /* with [] for any sequence index */
    const char *what;
} key_description;

static const key_description descriptions[] = {
    {"gravity", "a positive acceleration in m/s^2"},
    {"tank", "a section with shape, liquid_depth and height"},
    {"tank.shape", "one of cylinder, box, geo"},
    {"tank.radius", "a positive length in m"},
    {"tank.length", "a positive length in m"},
    {"tank.width", "a positive length in m"},
    {"tank.liquid_depth", "a positive length in m"},
    {"tank.height", "a positive length in m"},
    {"tank.geo", "the path of a gmsh .geo file"},
    {"liquid.density", "a positive density in kg/m^3"},
    {"liquid.damping", "a non-negative damping rate in 1/s"},
    {"mesh.size", "a positive length in m"},
    {"mesh.surface_size", "a positive length in m"},
    {"mesh.gap_size", "a positive length in m"},
    {"mesh.max_elements", "a whole number of triangles >= 1 (the mesher's limit)"},
    {"excitation.type", "one of none, sine, table, record"},
    {"excitation.components", "a list of one to three {axis, file, format} (type record)"},
    {"excitation.components[].axis", "one of x, y, z"},
    {"excitation.components[].file", "the path of a record file"},
    {"excitation.components[].format", "one of knet, peer, table"},
    {"excitation.components[].units", "one of g, gal, m/s2 (format table only)"},
    {"excitation.components[].scale", "a finite scale factor"},
    {"excitation.components[].delay", "a non-negative time in s"},
    {"excitation.components[].baseline", "one of mean, none"},
    {"excitation.axis", "x, y, z or a vector [ax, ay, az]"},
    {"excitation.amplitude", "an acceleration in m/s^2"},
    {"excitation.frequency", "a positive frequency in Hz"},
    {"excitation.phase", "a phase in rad"},
    {"excitation.file", "the path of a two-column table (t in s, a in m/s^2)"},
    {"free_surface", "one of linear, nonlinear"},
    {"fluid", "one of bem, hydrostatic"},
    {"coupling", "one of implicit, explicit"},
    {"time", "a section with end (and optionally step)"},
    {"time.end", "a positive time in s"},
    {"time.step", "a positive time in s"},
    {"output.interval", "a positive time in s"},
    {"output.precision", "one of float64, float32"},
    {"output.round", "one of exact, nearest"},
    {"output.probes", "a list of {name, x, y}"},
    {"output.checkpoint_every", "a whole number of records >= 1"},
    {"output.probes[].name", "a probe name (letters, digits, _ or -)"},
    {"output.probes[].x", "a coordinate in m"},
    {"output.probes[].y", "a coordinate in m"},
    {"roof.type", "one of plate, single-deck, double-deck"},
    {"roof.particle_radius", "a positive length in m"},
    {"roof.density", "a positive density in kg/m^3"},
    {"roof.layers", "a whole number of layers >= 1"},
    {"roof.lattice", "one of square, hex"},
    {"roof.rim_gap", "a non-negative length in m"},
    {"roof.pontoon_width", "a positive length in m"},
    {"roof.material.young", "a positive Young's modulus in Pa"},
    {"roof.material.poisson", "a Poisson's ratio in [0, 0.5)"},
    {"roof.material.thickness", "a non-negative thickness in m"},
    {"roof.loads", "a list of loads"},
    {"roof.loads[].type", "one of uniform, point"},
    {"roof.loads[].pressure", "a pressure in Pa"},
    {"roof.loads[].x", "a coordinate in m"},
    {"roof.loads[].y", "a coordinate in m"},
    {"roof.loads[].force", "a force in N"},
    {"roof.track", "a list of {name, x, y}"},
    {"roof.track[].name", "a name (letters, digits, _ or -)"},
    {"roof.track[].x", "a coordinate in m"},
    {"roof.track[].y", "a coordinate in m"},
    {"roof.damping_ratio", "a non-negative damping ratio of the pore springs"},
    {"roof.contact_damping_ratio", "a non-negative damping ratio of the contact springs"},
    {"roof.friction", "a non-negative Coulomb friction coefficient"},
    {"roof.bond_gap", "a non-negative gap in m (0 = 0.1 particle radius)"},
    {"roof.break_strain", "a non-negative strain (0 = pore springs never break)"},
    {"roof.break_force", "a non-negative force in N (0 = no force limit)"},
    {"roof.time_step", "a non-negative time step in s (0 = half the stability limit)"},
    {"roof.mass_damping", "a non-negative damping rate in 1/s"},
    {"roof.model", "one of auto, edem, linear"},
    {"roof.cutoff_frequency", "a positive frequency in Hz (the linear roof's highest mode)"},
    {"roof.strain_limit", "a positive bond strain (the linear roof's validity limit)"},
    {"roof.rotation_limit", "a positive rotation in rad (the linear roof's validity limit)"},
    {"roof.max_particles", "a whole number of particles >= 1 (the packing's limit)"},
    {"roof.seal", "a section {stiffness, damping, friction}"},
    {"roof.seal.stiffness", "a positive stiffness in N/m^2 (per metre of rim)"},
    {"roof.seal.damping", "a non-negative damping in N s/m^2 (per metre of rim)"},
    {"roof.seal.friction", "a non-negative Coulomb friction coefficient"},
    {"nonlinear.smoothing_interval", "a whole number of steps >= 0 (0 = never)"},
    {"nonlinear.smoothing_strength", "a relaxation strength in [0, 1]"},
    {"nonlinear.volume_correction", "true or false"},
};

/* "output.probes[3].x" -> "output.probes[].x" */
static void generic_path(const char *path, char *out, size_t n)
{
    size_t j = 0;
    for (size_t i = 0; path[i] && j + 1 < n; i++) {
        out[j++] = path[i];
        if (path[i] == '[') {
            while (path[i + 1] && path[i + 1] != ']') i++;
        }
    }
    out[j] = '\0';
}

static const char *describe(const char *path)
{
    char g[512];
    generic_path(path, g, sizeof g);
    for (size_t i = 0; i < sizeof descriptions / sizeof descriptions[0]; i++)
        if (strcmp(descriptions[i].path, g) == 0) return descriptions[i].what;
    return "";
}

/* ------------------------------------------------------------------------ */
/* Locations and errors                                                     */

/* Sort order of the locations: by path, then by place in the file (the first of a repeated key first). */
static const uk_scene_location *sorting;
static int by_path(const void *a, const void *b)
{
    size_t i = *(const size_t *)a, j = *(const size_t *)b;
    int c = strcmp(sorting[i].path, sorting[j].path);
    return c ? c : (i > j) - (i < j);
}

static int index_locations(uk_scene *s)
{
    free(s->location_order);
    s->location_order = malloc((s->n_locations ? s->n_locations : 1) * sizeof *s->location_order);
    UK_CHECK(s->location_order, UK_ERR_NOMEM, "out of memory reading %s", s->file);
    for (size_t i = 0; i < s->n_locations; i++) s->location_order[i] = i;
    sorting = s->locations; /* not re-entrant: scenes are read one at a time */
    qsort(s->location_order, s->n_locations, sizeof *s->location_order, by_path);
    return UK_OK;
}

const uk_scene_location *uk_scene_where(const uk_scene *scene, const char *path)
{
    if (!scene->location_order) { /* not indexed (a scene made in code) */
        for (size_t i = 0; i < scene->n_locations; i++)
            if (strcmp(scene->locations[i].path, path) == 0) return &scene->locations[i];
        return NULL;
    }
    size_t lo = 0, hi = scene->n_locations; /* the first entry >= path */
    while (lo < hi) {
        size_t mid = lo + (hi - lo) / 2;
        if (strcmp(scene->locations[scene->location_order[mid]].path, path) < 0) lo = mid + 1;
        else hi = mid;
    }
    if (lo < scene->n_locations && strcmp(scene->locations[scene->location_order[lo]].path, path) == 0)
        return &scene->locations[scene->location_order[lo]];
    return NULL;
}

int uk_scene_error(const uk_scene *scene, const char *path, const char *fmt, ...)
{
    char message[1024];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(message, sizeof message, fmt, ap);
    va_end(ap);

    /* the key itself, or the nearest enclosing key present in the file */
    char parent[512];
    snprintf(parent, sizeof parent, "%s", path);
    const uk_scene_location *where = NULL;
    while (!(where = uk_scene_where(scene, parent))) {
        char *dot = strrchr(parent, '.'), *bracket = strrchr(parent, '[');
        char *cut = dot > bracket ? dot : bracket;
        if (!cut) break;
        *cut = '\0';
    }
    int line = where ? where->line : 1, column = where ? where->column : 1;
    return uk_error_set(UK_ERR_INPUT, __FILE__, __LINE__, "%s:%d:%d: %s: %s", scene->file, line, column,
                        path, message);
}

static int present(const uk_scene *s, const char *path) { return uk_scene_where(s, path) != NULL; }

/* The value as the user wrote it, for "got ..." */
static const char *written(const uk_scene *s, const char *path, double value, char *buf, size_t n)
{
    const uk_scene_location *w = uk_scene_where(s, path);
    if (w && w->text) return w->text;
    snprintf(buf, n, "%g", value);
    return buf;
}

static int expect(const uk_scene *s, const char *path, int ok, double value)
{
    if (ok) return UK_OK;
    char buf[64];
    return uk_scene_error(s, path, "expected %s, got %s", describe(path), written(s, path, value, buf, sizeof buf));
}

static int expect_positive(const uk_scene *s, const char *path, double v)
{
    return expect(s, path, isfinite(v) && v > 0.0, v);
}

static int expect_nonnegative(const uk_scene *s, const char *path, double v)
{
    return expect(s, path, isfinite(v) && v >= 0.0, v);
}

static int expect_finite(const uk_scene *s, const char *path, double v) { return expect(s, path, isfinite(v), v); }

/* ------------------------------------------------------------------------ */
/* Defaults and derived values                                              */

static double default_mesh_size(const uk_scene *s)
{
    switch (s->tank.shape) {
    case UK_TANK_CYLINDER: return s->tank.radius / 8.0;
    case UK_TANK_BOX: return fmin(s->tank.length, s->tank.width) / 16.0;
    default: return s->tank.liquid_depth / 10.0;
    }
}

static int parse_axis(uk_scene *s)
{
    uk_excitation_settings *e = &s->excitation;
    const uk_scene_location *axis = uk_scene_where(s, "excitation.axis");
    e->axis[0] = 1.0;
    e->axis[1] = e->axis[2] = 0.0;
    if (!axis) return UK_OK;
    if (axis->text) {
        const char *t = axis->text;
        if (strcmp(t, "x") == 0 || strcmp(t, "y") == 0 || strcmp(t, "z") == 0) {
            e->axis[0] = 0.0;
            e->axis[t[0] - 'x'] = 1.0;
            return UK_OK;
        }
        return uk_scene_error(s, "excitation.axis", "expected %s, got \"%s\"", describe("excitation.axis"), t);
    }
    double norm = 0.0;
    for (int k = 0; k < 4; k++) {
        char path[64];
        snprintf(path, sizeof path, "excitation.axis[%d]", k);
        const uk_scene_location *c = uk_scene_where(s, path);
        if (k == 3) {
            if (c) return uk_scene_error(s, "excitation.axis", "expected 3 components, got more");
            break;
        }
        if (!c || !c->text)
            return uk_scene_error(s, "excitation.axis", "expected %s with 3 numbers", describe("excitation.axis"));
        char *end = NULL;
        errno = 0;
        double v = strtod(c->text, &end);
        if (!uk_scene_yaml_number_ok(c->text, 0) || end == c->text || *end != '\0' || errno || !isfinite(v))
            return uk_scene_error(s, path, "expected a number, got \"%s\"", c->text);
        e->axis[k] = v;
        norm += v * v;
    }
    if (norm == 0.0) return uk_scene_error(s, "excitation.axis", "expected a non-zero vector, got [0, 0, 0]");
    return UK_OK;
}

/* path relative to the scene's folder unless absolute */
static int resolve_path(const uk_scene *s, char **path)
{
    if (!*path || (*path)[0] == '/' || strcmp(s->dir, ".") == 0) return UK_OK;
    size_t n = strlen(s->dir) + strlen(*path) + 2;
    char *full = malloc(n);
    UK_CHECK(full, UK_ERR_NOMEM, "out of memory");
    snprintf(full, n, "%s/%s", s->dir, *path);
    free(*path);
    *path = full;
    return UK_OK;
}

static int expect_readable_file(const uk_scene *s, const char *key, const char *path)
{
    struct stat st;
    if (stat(path, &st) != 0)
        return uk_scene_error(s, key, "expected %s, but \"%s\" does not exist", describe(key), path);
    if (!S_ISREG(st.st_mode) || access(path, R_OK) != 0)
        return uk_scene_error(s, key, "expected %s, but \"%s\" is not a readable file", describe(key), path);
    return UK_OK;
}

static int valid_name(const char *name)
{
    if (!name || !name[0]) return 0;
    for (const char *p = name; *p; p++)
        if (!((*p >= 'a' && *p <= 'z') || (*p >= 'A' && *p <= 'Z') || (*p >= '0' && *p <= '9') || *p == '_' ||
              *p == '-'))
            return 0;
    return 1;
}

/* Half extents of the tank cross-section (cylinder: radius both ways). */
static void tank_half_extent(const uk_scene *s, double *hx, double *hy)
{
    if (s->tank.shape == UK_TANK_BOX) {
        *hx = s->tank.length / 2.0;
        *hy = s->tank.width / 2.0;
    } else {
        *hx = *hy = s->tank.radius;
    }
}

static int inside_cross_section(const uk_scene *s, double x, double y, double tol)
{
    if (s->tank.shape == UK_TANK_GEO && s->tank.radius <= 0.0) return 1; /* unknown shape: the mesher checks */
    double hx, hy;
    tank_half_extent(s, &hx, &hy);
    if (s->tank.shape == UK_TANK_BOX) return fabs(x) <= hx + tol && fabs(y) <= hy + tol;
    return hypot(x, y) <= hx + tol;
}

static const uk_probe *sorting_points;
static int by_name(const void *a, const void *b)
{
    size_t i = *(const size_t *)a, j = *(const size_t *)b;
    int c = strcmp(sorting_points[i].name, sorting_points[j].name);
    return c ? c : (i > j) - (i < j);
}

/* The first point (in file order) whose name an earlier point has, n if none: by sorting, not pairs. */
static int first_repeated(const uk_probe *points, size_t n, size_t *first)
{
    *first = n;
    if (n < 2) return UK_OK;
    size_t *order = malloc(n * sizeof *order);
    UK_CHECK(order, UK_ERR_NOMEM, "out of memory checking %zu names", n);
    for (size_t i = 0; i < n; i++) order[i] = i;
    sorting_points = points;
    qsort(order, n, sizeof *order, by_name);
    for (size_t k = 1; k < n; k++)
        if (strcmp(points[order[k]].name, points[order[k - 1]].name) == 0 && order[k] < *first) *first = order[k];
    free(order);
    return UK_OK;
}

static int validate_points(const uk_scene *s, const char *section, const uk_probe *points, size_t n)
{
    for (size_t i = 0; i < n; i++) {
        char key[128];
        snprintf(key, sizeof key, "%s[%zu].name", section, i);
        if (!valid_name(points[i].name))
            return uk_scene_error(s, key, "expected %s, got \"%s\"", describe(key), points[i].name);
    }
    size_t twice = n;
    UK_CALL(first_repeated(points, n, &twice));
    for (size_t i = 0; i < n; i++) {
        char key[128];
        snprintf(key, sizeof key, "%s[%zu].name", section, i);
        if (i == twice) return uk_scene_error(s, key, "the name \"%s\" is used twice", points[i].name);
        snprintf(key, sizeof key, "%s[%zu].x", section, i);
        UK_CALL(expect_finite(s, key, points[i].x));
        snprintf(key, sizeof key, "%s[%zu].y", section, i);
        UK_CALL(expect_finite(s, key, points[i].y));
        if (!inside_cross_section(s, points[i].x, points[i].y, 1e-9)) {
            snprintf(key, sizeof key, "%s[%zu]", section, i);
            return uk_scene_error(s, key, "the point (%g, %g) m lies outside the tank", points[i].x, points[i].y);
        }
    }
    return UK_OK;
}

static int validate_tank(uk_scene *s)
{
    uk_tank_settings *t = &s->tank;
    switch (t->shape) {
    case UK_TANK_CYLINDER:
        if (!present(s, "tank.radius")) return uk_scene_error(s, "tank.radius", "missing (a cylinder needs a radius in m)");
        UK_CALL(expect_positive(s, "tank.radius", t->radius));
        break;
    case UK_TANK_BOX:
        if (!present(s, "tank.length")) return uk_scene_error(s, "tank.length", "missing (a box needs length along x in m)");
        if (!present(s, "tank.width")) return uk_scene_error(s, "tank.width", "missing (a box needs width along y in m)");
        UK_CALL(expect_positive(s, "tank.length", t->length));
        UK_CALL(expect_positive(s, "tank.width", t->width));
        break;
    case UK_TANK_GEO:
        if (!t->geo) return uk_scene_error(s, "tank.geo", "missing (shape geo needs the path of a .geo file)");
        UK_CALL(resolve_path(s, &t->geo));
        UK_CALL(expect_readable_file(s, "tank.geo", t->geo));
        if (present(s, "tank.radius")) UK_CALL(expect_positive(s, "tank.radius", t->radius));
        break;
    }
    if (t->shape != UK_TANK_GEO && t->geo) return uk_scene_error(s, "tank.geo", "only used with shape geo");
    if (t->shape != UK_TANK_CYLINDER && t->shape != UK_TANK_GEO && present(s, "tank.radius"))
        return uk_scene_error(s, "tank.radius", "not used by shape %s (use length and width)", uk_tank_shape_name(t->shape));
    if (t->shape != UK_TANK_BOX && (present(s, "tank.length") || present(s, "tank.width")))
        return uk_scene_error(s, present(s, "tank.length") ? "tank.length" : "tank.width",
                              "only used with shape box");
    UK_CALL(expect_positive(s, "tank.liquid_depth", t->liquid_depth));
    UK_CALL(expect_positive(s, "tank.height", t->height));
    if (t->liquid_depth >= t->height)
        return uk_scene_error(s, "tank.liquid_depth", "the liquid (%g m deep) does not fit under the wall height %g m",
                              t->liquid_depth, t->height);
    return UK_OK;
}

/* One recorded component: defaults, checks, then the file read and processed
 * (so a bad record fails when the scene is read, at mesh time). */
typedef struct {
    const uk_scene_samples *given;
    size_t n;
} stored_samples;

/* The stored samples named `name`, or NULL. */
static const uk_scene_samples *stored(const stored_samples *st, const char *name)
{
    for (size_t k = 0; k < st->n; k++)
        if (st->given[k].name && strcmp(st->given[k].name, name) == 0) return &st->given[k];
    return NULL;
}

static int validate_component(uk_scene *s, size_t i, const stored_samples *st)
{
    uk_record_component *c = &s->excitation.components[i];
    char key[128], sub[160];
#define KEY(name) (snprintf(sub, sizeof sub, "%s.%s", key, name), sub)
    snprintf(key, sizeof key, "excitation.components[%zu]", i);
    for (size_t j = 0; j < i; j++)
        if (s->excitation.components[j].axis == c->axis)
            return uk_scene_error(s, KEY("axis"), "axis %c is given twice (components %zu and %zu); expected one "
                                  "component per axis", "xyz"[c->axis], j, i);
    if (c->format != UK_MOTION_TABLE && present(s, KEY("units")))
        return uk_scene_error(s, sub, "only used with format table (a K-NET record is in gal, a PEER record in g)");
    if (!present(s, KEY("scale"))) c->scale = 1.0;
    UK_CALL(expect_finite(s, KEY("scale"), c->scale));
    UK_CALL(expect_nonnegative(s, KEY("delay"), c->delay));
    if (c->baseline == UK_BASELINE_DEFAULT) c->baseline = c->format == UK_MOTION_KNET ? UK_BASELINE_MEAN : UK_BASELINE_NONE;
    if (c->format != UK_MOTION_TABLE) c->units = c->format == UK_MOTION_KNET ? UK_MOTION_GAL : UK_MOTION_G;
    UK_CALL(resolve_path(s, &c->file));
    const char axis_name[2] = {"xyz"[c->axis], '\0'};
    const uk_scene_samples *given = stored(st, axis_name);
    if (given) {
        if (uk_motion_from_samples(given->n, given->t, given->a, &c->motion) != UK_OK)
            return uk_scene_error(s, KEY("file"), "the stored samples of this component: %s", uk_error_message());
        return UK_OK; /* processed when the scene was first read */
    }
    UK_CALL(expect_readable_file(s, KEY("file"), c->file));
    if (uk_motion_read(c->file, c->format, &c->motion) != UK_OK) {
        const uk_scene_location *w = uk_scene_where(s, sub);
        return uk_error_prefix("%s:%d:%d: %s", s->file, w ? w->line : 1, w ? w->column : 1, sub);
    }
    uk_motion_process(c->motion, c->units, c->scale, c->delay, c->baseline == UK_BASELINE_MEAN);
#undef KEY
    return UK_OK;
}

static int validate_record(uk_scene *s, const stored_samples *st)
{
    const uk_excitation_settings *e = &s->excitation;
    static const char *other[] = {"excitation.axis", "excitation.file", "excitation.amplitude",
                                  "excitation.frequency", "excitation.phase"};
    for (int k = 0; k < 5; k++)
        if (present(s, other[k]))
            return uk_scene_error(s, other[k], "not used by type record (each of its components names its axis "
                                  "and file)");
    if (e->n_components == 0)
        return uk_scene_error(s, "excitation.components", "missing (expected %s)", describe("excitation.components"));
    if (e->n_components > 3)
        return uk_scene_error(s, "excitation.components[3]", "expected at most three components (one per axis x, y, "
                              "z), got %zu", e->n_components);
    for (size_t i = 0; i < e->n_components; i++) UK_CALL(validate_component(s, i, st));
    return UK_OK;
}

/* type table: its rows read and checked with the scene (at mesh time, with
 * the file's line in any error), or the samples stored in a case file. */
static int read_table(uk_scene *s, const stored_samples *st)
{
    uk_excitation_settings *e = &s->excitation;
    const uk_scene_samples *given = stored(st, "table");
    if (given) {
        if (uk_motion_from_samples(given->n, given->t, given->a, &e->table) != UK_OK)
            return uk_scene_error(s, "excitation.file", "the stored samples of the table: %s", uk_error_message());
        return UK_OK;
    }
    UK_CALL(expect_readable_file(s, "excitation.file", e->file));
    if (uk_motion_read(e->file, UK_MOTION_TABLE, &e->table) != UK_OK) {
        const uk_scene_location *w = uk_scene_where(s, "excitation.file");
        return uk_error_prefix("%s:%d:%d: excitation.file", s->file, w ? w->line : 1, w ? w->column : 1);
    }
    return UK_OK;
}

static int validate_excitation(uk_scene *s, const stored_samples *st)
{
    uk_excitation_settings *e = &s->excitation;
    if (e->type == UK_EXCITE_RECORD) return validate_record(s, st);
    if (present(s, "excitation.components"))
        return uk_scene_error(s, "excitation.components", "only used with type record");
    UK_CALL(parse_axis(s));
    static const char *sine_keys[] = {"excitation.amplitude", "excitation.frequency", "excitation.phase"};
    switch (e->type) {
    case UK_EXCITE_NONE:
        for (int k = 0; k < 3; k++)
            if (present(s, sine_keys[k])) return uk_scene_error(s, sine_keys[k], "only used with type sine");
        if (e->file) return uk_scene_error(s, "excitation.file", "only used with type table");
        break;
    case UK_EXCITE_SINE:
        if (!present(s, "excitation.amplitude"))
            return uk_scene_error(s, "excitation.amplitude", "missing (type sine needs an amplitude in m/s^2)");
        if (!present(s, "excitation.frequency"))
            return uk_scene_error(s, "excitation.frequency", "missing (type sine needs a frequency in Hz)");
        UK_CALL(expect_finite(s, "excitation.amplitude", e->amplitude));
        UK_CALL(expect_positive(s, "excitation.frequency", e->frequency));
        UK_CALL(expect_finite(s, "excitation.phase", e->phase));
        if (e->file) return uk_scene_error(s, "excitation.file", "only used with type table");
        break;
    case UK_EXCITE_TABLE:
        if (!e->file) return uk_scene_error(s, "excitation.file", "missing (type table needs a file)");
        for (int k = 0; k < 3; k++)
            if (present(s, sine_keys[k])) return uk_scene_error(s, sine_keys[k], "only used with type sine");
        UK_CALL(resolve_path(s, &e->file));
        UK_CALL(read_table(s, st));
        break;
    case UK_EXCITE_RECORD: break; /* validate_record above */
    }
    return UK_OK;
}

/* roof.seal: stiffness required, damping and friction optional; the seal
 * sits in the rim gap, so it needs one. */
static int validate_seal(uk_scene *s)
{
    uk_seal_settings *sl = &s->roof.seal;
    sl->on = present(s, "roof.seal");
    if (!sl->on) return UK_OK;
    if (!present(s, "roof.seal.stiffness"))
        return uk_scene_error(s, "roof.seal.stiffness", "missing (expected %s)", describe("roof.seal.stiffness"));
    UK_CALL(expect_positive(s, "roof.seal.stiffness", sl->stiffness));
    UK_CALL(expect_nonnegative(s, "roof.seal.damping", sl->damping));
    UK_CALL(expect_nonnegative(s, "roof.seal.friction", sl->friction));
    if (!(s->roof.rim_gap > 0.0))
        return uk_scene_error(s, "roof.seal", "needs a rim gap for the seal to fill: expected roof.rim_gap > 0 m, got %g "
                              "(a roof touching the wall has no seal)", s->roof.rim_gap);
    return UK_OK;
}

static int validate_roof(uk_scene *s)
{
    uk_roof_settings *r = &s->roof;
    if (r->type == UK_ROOF_NONE) {
        if (s->fluid == UK_FLUID_HYDROSTATIC)
            return uk_scene_error(s, "fluid", "hydrostatic needs a roof section (it is the roof's liquid stand-in)");
        return UK_OK;
    }
    if (!present(s, "roof.layers")) r->layers = r->type == UK_ROOF_PLATE ? 1 : 3;
    if (!present(s, "roof.max_particles")) r->max_particles = UK_SCENE_MAX_PARTICLES;
    UK_CALL(expect(s, "roof.max_particles", r->max_particles >= 1, r->max_particles));
    if (!present(s, "roof.material.young")) r->material.young = 2.06e11;
    if (!present(s, "roof.material.poisson")) r->material.poisson = 0.3;
    UK_CALL(expect_positive(s, "roof.particle_radius", r->particle_radius));
    UK_CALL(expect_positive(s, "roof.density", r->density));
    UK_CALL(expect(s, "roof.layers", r->layers >= 1, r->layers));
    if (r->type == UK_ROOF_DOUBLE_DECK && r->layers < 3)
        return uk_scene_error(s, "roof.layers", "a double-deck roof needs at least 3 layers (two decks and a gap), got %d",
                              r->layers);
    UK_CALL(expect_nonnegative(s, "roof.rim_gap", r->rim_gap));
    /* mesh.gap_size refines the free annulus between the wall and the roof; a
     * full cover has none, and the key would be ignored without a word. */
    if (present(s, "mesh.gap_size") && !(r->rim_gap > 0.0))
        return uk_scene_error(s, "mesh.gap_size", "needs a rim gap to refine, but roof.rim_gap is 0 (a full cover); "
                              "remove mesh.gap_size or give roof.rim_gap > 0");
    UK_CALL(expect_positive(s, "roof.material.young", r->material.young));
    UK_CALL(expect(s, "roof.material.poisson", r->material.poisson >= 0.0 && r->material.poisson < 0.5,
                   r->material.poisson));
    UK_CALL(expect_nonnegative(s, "roof.material.thickness", r->material.thickness));
    if (!present(s, "roof.contact_damping_ratio")) r->contact_damping_ratio = 0.2;
    if (!present(s, "roof.friction")) r->friction = 0.3;
    static const char *nonneg[] = {"roof.damping_ratio", "roof.contact_damping_ratio", "roof.friction",
                                   "roof.bond_gap", "roof.break_strain", "roof.break_force", "roof.time_step",
                                   "roof.mass_damping"};
    const double values[] = {r->damping_ratio, r->contact_damping_ratio, r->friction, r->bond_gap,
                             r->break_strain, r->break_force, r->time_step, r->mass_damping};
    for (size_t k = 0; k < sizeof values / sizeof values[0]; k++) UK_CALL(expect_nonnegative(s, nonneg[k], values[k]));
    UK_CALL(validate_seal(s));
    static const char *linear_keys[] = {"roof.cutoff_frequency", "roof.strain_limit", "roof.rotation_limit"};
    const double linear_values[] = {r->cutoff_frequency, r->strain_limit, r->rotation_limit};
    for (size_t k = 0; k < 3; k++)
        if (present(s, linear_keys[k])) {
            UK_CALL(expect_positive(s, linear_keys[k], linear_values[k]));
            if (r->model == UK_ROOF_MODEL_EDEM)
                return uk_scene_error(s, linear_keys[k], "is a key of the linear roof, but roof.model is edem; "
                                      "remove it or set roof.model: linear (or auto)");
        }

    double hx, hy;
    if (s->tank.shape == UK_TANK_GEO && s->tank.radius <= 0.0)
        return uk_scene_error(s, "tank.radius", "a roof in a geo tank needs tank.radius (the roof's outer radius + rim gap)");
    tank_half_extent(s, &hx, &hy);
    double half = fmin(hx, hy) - r->rim_gap;
    /* blame the key that is out of range on its own: a particle wider than
     * the tank is the radius's fault, whatever the gap */
    if (2.0 * r->particle_radius > fmin(hx, hy))
        return uk_scene_error(s, "roof.particle_radius", "%g m is too large for the tank (half size %g m): expected a "
                              "positive length up to %g m (half the roof's half size %g m, with roof.rim_gap %g m)",
                              r->particle_radius, fmin(hx, hy), fmax(half, 0.0) / 2.0, half, r->rim_gap);
    if (half < 2.0 * r->particle_radius)
        return uk_scene_error(s, "roof.rim_gap", "the roof does not fit: %g m gap leaves %g m for particles of radius "
                              "%g m; expected a gap from 0 to %g m", r->rim_gap, half, r->particle_radius,
                              fmin(hx, hy) - 2.0 * r->particle_radius);
    if (r->type != UK_ROOF_PLATE && half < 4.0 * r->particle_radius)
        return uk_scene_error(s, "roof.particle_radius", "%g m leaves no room for a pontoon ring and a deck of one "
                              "particle each on a %s roof of half size %g m: expected at most %g m",
                              r->particle_radius, uk_roof_type_name(r->type), half, half / 4.0);
    if (r->type != UK_ROOF_PLATE) {
        if (!present(s, "roof.pontoon_width")) r->pontoon_width = 0.2 * half;
        UK_CALL(expect_positive(s, "roof.pontoon_width", r->pontoon_width));
        if (r->pontoon_width < 2.0 * r->particle_radius || r->pontoon_width > half - 2.0 * r->particle_radius)
            return uk_scene_error(s, "roof.pontoon_width",
                                  "expected between one particle (%g m) and the roof's half size less one particle (%g m), got %g",
                                  2.0 * r->particle_radius, half - 2.0 * r->particle_radius, r->pontoon_width);
    } else if (present(s, "roof.pontoon_width")) {
        return uk_scene_error(s, "roof.pontoon_width", "only used with single-deck and double-deck roofs");
    }
    double roof_height = 2.0 * r->particle_radius * r->layers;
    if (roof_height > s->tank.height)
        return uk_scene_error(s, "roof.layers", "the roof (%g m thick) is taller than the wall (%g m)", roof_height,
                              s->tank.height);
    for (size_t i = 0; i < r->n_loads; i++) {
        char key[128];
        const uk_load *l = &r->loads[i];
        if (l->type == UK_LOAD_UNIFORM) {
            snprintf(key, sizeof key, "roof.loads[%zu].pressure", i);
            if (!present(s, key)) return uk_scene_error(s, key, "missing (a uniform load needs a pressure in Pa)");
            UK_CALL(expect_finite(s, key, l->pressure));
        } else {
            snprintf(key, sizeof key, "roof.loads[%zu].force", i);
            if (!present(s, key)) return uk_scene_error(s, key, "missing (a point load needs a force in N)");
            UK_CALL(expect_finite(s, key, l->force));
            if (!inside_cross_section(s, l->x, l->y, -r->rim_gap)) {
                snprintf(key, sizeof key, "roof.loads[%zu]", i);
                return uk_scene_error(s, key, "the point (%g, %g) m is not on the roof", l->x, l->y);
            }
        }
    }
    UK_CALL(validate_points(s, "roof.track", r->track, r->n_track));
    return UK_OK;
}

static int validate(uk_scene *s, const stored_samples *st)
{
    if (!present(s, "gravity")) s->gravity = 9.81;
    UK_CALL(expect_positive(s, "gravity", s->gravity));
    UK_CALL(validate_tank(s));

    if (!present(s, "liquid.density")) s->liquid.density = 1000.0;
    UK_CALL(expect_positive(s, "liquid.density", s->liquid.density));
    UK_CALL(expect_nonnegative(s, "liquid.damping", s->liquid.damping));

    if (!present(s, "mesh.size")) s->mesh.size = default_mesh_size(s);
    UK_CALL(expect_positive(s, "mesh.size", s->mesh.size));
    if (!present(s, "mesh.surface_size")) s->mesh.surface_size = s->mesh.size;
    UK_CALL(expect_positive(s, "mesh.surface_size", s->mesh.surface_size));
    if (!present(s, "mesh.gap_size")) s->mesh.gap_size = s->mesh.surface_size;
    UK_CALL(expect_positive(s, "mesh.gap_size", s->mesh.gap_size));
    if (!present(s, "mesh.max_elements")) s->mesh.max_elements = UK_SCENE_MAX_ELEMENTS;
    UK_CALL(expect(s, "mesh.max_elements", s->mesh.max_elements >= 1, s->mesh.max_elements));
    double smallest = s->tank.liquid_depth;
    if (s->tank.shape == UK_TANK_CYLINDER) smallest = fmin(smallest, 2.0 * s->tank.radius);
    if (s->tank.shape == UK_TANK_BOX) smallest = fmin(smallest, fmin(s->tank.length, s->tank.width));
    if (s->mesh.size > smallest / 2.0)
        return uk_scene_error(s, "mesh.size", "%g m is too coarse for a tank whose smallest dimension is %g m "
                              "(expected at most half of it, %g m)", s->mesh.size, smallest, smallest / 2.0);

    UK_CALL(validate_excitation(s, st));

    UK_CALL(expect_positive(s, "time.end", s->time.end));
    if (present(s, "time.step")) {
        UK_CALL(expect_positive(s, "time.step", s->time.step));
        if (s->time.step > s->time.end)
            return uk_scene_error(s, "time.step", "the step %g s is longer than the run (time.end = %g s)",
                                  s->time.step, s->time.end);
    }
    if (!present(s, "output.interval")) s->output.interval = s->time.step > 0.0 ? s->time.step : s->time.end / 500.0;
    UK_CALL(expect_positive(s, "output.interval", s->output.interval));
    /* the step known now (time.step; roof.time_step on the hydrostatic
     * stand-in) must divide the interval; a step the plan chooses is
     * shortened to divide it (uk_plan) */
    const int alone = s->fluid == UK_FLUID_HYDROSTATIC;
    const double known = alone ? s->roof.time_step : s->time.step;
    size_t every;
    if (known > 0.0) UK_CALL(uk_scene_output_every(s, known, alone ? "roof.time_step" : "time.step", &every));
    UK_CALL(validate_points(s, "output.probes", s->output.probes, s->output.n_probes));
    if (!present(s, "output.checkpoint_every")) s->output.checkpoint_every = 1;
    UK_CALL(expect(s, "output.checkpoint_every", s->output.checkpoint_every >= 1, s->output.checkpoint_every));

    UK_CALL(validate_roof(s));

    uk_nonlinear_settings *nl = &s->nonlinear;
    /* A roof's rim gap is a strip a few elements across, where the Lagrangian
     * surface's sawtooth grows within tenths of a second unless smoothed every
     * step (docs/coupling.md section 7). */
    const int roofed = s->roof.type != UK_ROOF_NONE;
    if (!present(s, "nonlinear.smoothing_interval")) nl->smoothing_interval = roofed ? 1 : 10;
    if (!present(s, "nonlinear.smoothing_strength")) nl->smoothing_strength = roofed ? 0.2 : 0.1;
    if (!present(s, "nonlinear.volume_correction")) nl->volume_correction = 1;
    UK_CALL(expect(s, "nonlinear.smoothing_interval", nl->smoothing_interval >= 0, nl->smoothing_interval));
    UK_CALL(expect(s, "nonlinear.smoothing_strength", nl->smoothing_strength >= 0.0 && nl->smoothing_strength <= 1.0,
                   nl->smoothing_strength));
    if (present(s, "nonlinear") && s->free_surface != UK_SURFACE_NONLINEAR)
        return uk_scene_error(s, "nonlinear", "only used with free_surface: nonlinear");
    return UK_OK;
}

int uk_scene_output_every(const uk_scene *s, double dt, const char *step_key, size_t *every)
{
    const double interval = s->output.interval, k = interval / dt;
    const double lo = floor(k), hi = ceil(k);
    const double nearest = fmax(1.0, floor(k + 0.5));
    *every = (size_t)nearest;
    if (fabs(k - nearest) <= 1e-9 * k || s->output.round == UK_ROUND_NEAREST || !present(s, "output.interval"))
        return UK_OK;
    char buf[64];
    const char *got = written(s, "output.interval", interval, buf, sizeof buf);
    if (lo < 1.0)
        return uk_scene_error(s, "output.interval", "%s s is shorter than one step (%s = %.9g s); expected a whole "
                              "number of steps: the nearest is %.9g s (1 step), or output.round: nearest",
                              got, step_key, dt, dt);
    return uk_scene_error(s, "output.interval", "%s s is not a whole number of steps (%s = %.9g s, %.9g steps); "
                          "expected a multiple of the step: the nearest are %.9g s (%.0f steps) and %.9g s (%.0f "
                          "steps), or output.round: nearest", got, step_key, dt, k, lo * dt, lo, hi * dt, hi);
}

/* ------------------------------------------------------------------------ */
/* Loading                                                                  */

static int read_file(const char *path, char **out)
{
    FILE *f = fopen(path, "rb");
    UK_CHECK(f, UK_ERR_IO, "%s: cannot open the scene: %s", path, strerror(errno));
    char *buf = NULL;
    size_t len = 0, cap = 0, got;
    do {
        if (cap - len < 4096) {
            cap = cap ? 2 * cap : 8192;
            char *p = realloc(buf, cap);
            if (!p) {
                free(buf);
                fclose(f);
                return UK_ERROR(UK_ERR_NOMEM, "%s: out of memory", path);
            }
            buf = p;
        }
        got = fread(buf + len, 1, cap - len - 1, f);
        len += got;
    } while (got > 0);
    int failed = ferror(f);
    fclose(f);
    buf[len] = '\0';
    if (failed) {
        free(buf);
        return UK_ERROR(UK_ERR_IO, "%s: cannot read the scene", path);
    }
    if (strlen(buf) != len) {
        free(buf);
        return UK_ERROR(UK_ERR_INPUT, "%s: not a text file (contains NUL bytes)", path);
    }
    *out = buf;
    return UK_OK;
}

static char *folder_of(const char *path)
{
    const char *slash = strrchr(path, '/');
    if (!slash) return strdup(".");
    if (slash == path) return strdup("/");
    return strndup(path, (size_t)(slash - path));
}

int uk_scene_load_text(const char *text, const char *name, const char *dir, uk_scene **out)
{
    return uk_scene_load_stored(text, name, dir, NULL, 0, out);
}

int uk_scene_load_stored(const char *text, const char *name, const char *dir, const uk_scene_samples *given,
                         size_t n_given, uk_scene **out)
{
    const stored_samples st = {given, given ? n_given : 0};
    int status = UK_OK;
    uk_scene probe = {0}; /* file name and locations, for messages before the scene exists */
    uk_scene *scene = NULL;
    *out = NULL;

    probe.file = (char *)name;
    UK_CALL_GOTO(uk_scene_yaml_locate(text, name, &probe.locations, &probe.n_locations));
    UK_CALL_GOTO(index_locations(&probe));
    UK_CALL_GOTO(uk_scene_yaml_load(text, &probe, describe, &scene));

    scene->locations = probe.locations;
    scene->n_locations = probe.n_locations;
    scene->location_order = probe.location_order;
    probe.locations = NULL;
    probe.n_locations = 0;
    probe.location_order = NULL;
    scene->file = strdup(name);
    scene->dir = strdup(dir);
    scene->text = strdup(text);
    UK_CHECK_GOTO(scene->file && scene->dir && scene->text, UK_ERR_NOMEM, "out of memory");
    for (size_t i = 0; i < scene->excitation.n_components; i++) scene->excitation.components[i].motion = NULL;
    scene->excitation.table = NULL;
    if (!present(scene, "roof")) scene->roof.type = UK_ROOF_NONE;
    UK_CALL_GOTO(validate(scene, &st));
    *out = scene;
    scene = NULL;
cleanup:
    uk_scene_yaml_free_locations(probe.locations, probe.n_locations);
    free(probe.location_order);
    uk_scene_destroy(&scene);
    return status;
}

int uk_scene_load(const char *path, uk_scene **out)
{
    char *text = NULL, *dir = NULL;
    *out = NULL;
    UK_CALL(read_file(path, &text));
    dir = folder_of(path);
    int status = dir ? uk_scene_load_text(text, path, dir, out) : UK_ERROR(UK_ERR_NOMEM, "out of memory");
    free(text);
    free(dir);
    return status;
}

static void free_points(uk_probe *p, size_t n)
{
    for (size_t i = 0; i < n; i++) free(p[i].name);
    free(p);
}

void uk_scene_destroy(uk_scene **scene)
{
    if (!scene || !*scene) return;
    uk_scene *s = *scene;
    free(s->file);
    free(s->dir);
    free(s->text);
    free(s->tank.geo);
    free(s->excitation.file);
    uk_motion_destroy(&s->excitation.table);
    for (size_t i = 0; i < s->excitation.n_components; i++) {
        free(s->excitation.components[i].file);
        uk_motion_destroy(&s->excitation.components[i].motion);
    }
    free(s->excitation.components);
    free_points(s->output.probes, s->output.n_probes);
    free_points(s->roof.track, s->roof.n_track);
    free(s->roof.loads);
    uk_scene_yaml_free_locations(s->locations, s->n_locations);
    free(s->location_order);
    free(s);
    *scene = NULL;
}

const char *uk_tank_shape_name(uk_tank_shape s)
{
    static const char *names[] = {"cylinder", "box", "geo"};
    return (unsigned)s < 3 ? names[s] : "unknown";
}

const char *uk_roof_model_kind_name(uk_roof_model_kind k)
{
    return k == UK_ROOF_MODEL_EDEM ? "edem" : k == UK_ROOF_MODEL_LINEAR ? "linear" : "auto";
}

const char *uk_roof_type_name(uk_roof_type t)
{
    static const char *names[] = {"none", "plate", "single-deck", "double-deck"};
    return (unsigned)t < 4 ? names[t] : "unknown";
}
