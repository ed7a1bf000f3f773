#include "uk_applied.h"

#include <stdio.h>

#include "uk_scene.h"

size_t uk_applied_excitation(const uk_scene *scene, const uk_excite *ex,
                             uk_h5io_excitation out[UK_H5IO_EXCITATION_MAX],
                             uk_applied_source source[UK_H5IO_EXCITATION_MAX])
{
    static const char *names[3] = {"x", "y", "z"};
    const uk_excitation_settings *e = &scene->excitation;
    size_t n = uk_excite_component_count(ex);
    if (n > UK_H5IO_EXCITATION_MAX) n = UK_H5IO_EXCITATION_MAX;
    for (size_t i = 0; i < n; i++) {
        const uk_motion *m = uk_excite_component(ex, i, out[i].axis);
        out[i].n = m->n;
        out[i].t = m->t;
        out[i].a = m->a;
        if (e->type == UK_EXCITE_RECORD && i < e->n_components) {
            const uk_record_component *c = &e->components[i];
            out[i].name = names[c->axis];
            snprintf(source[i], sizeof source[i], "file %s, format %s, units %s, scale %.17g, delay %.17g s, "
                     "baseline %s", c->file, uk_motion_format_name(c->format), uk_motion_units_name(c->units),
                     c->scale, c->delay, c->baseline == UK_BASELINE_MEAN ? "mean" : "none");
        } else {
            out[i].name = "table";
            snprintf(source[i], sizeof source[i], "file %s, format table, units m/s2, scale 1, delay 0 s, "
                     "baseline none", e->file ? e->file : "");
        }
        out[i].source = source[i];
    }
    return n;
}

int uk_applied_scene_load(const char *text, const char *name, const char *dir, const uk_h5io_excitation *c, size_t n,
                          uk_scene **out)
{
    uk_scene_samples given[UK_H5IO_EXCITATION_MAX];
    if (n > UK_H5IO_EXCITATION_MAX) n = UK_H5IO_EXCITATION_MAX;
    for (size_t i = 0; i < n; i++) given[i] = (uk_scene_samples){c[i].name, c[i].n, c[i].t, c[i].a};
    return uk_scene_load_stored(text, name, dir, given, n, out);
}
