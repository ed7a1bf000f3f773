#include "uk_excite.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "uk_error.h"
#include "uk_scene.h"

struct uk_excite {
    uk_excite_type type;
    double axis[3];                 /* sine, table */
    double amplitude, omega, phase; /* sine */
    uk_motion *c[3];                /* table (c[0]) or record components */
    double c_axis[3][3];            /* direction of each component */
    size_t n;                       /* components */
};

int uk_excite_create(const uk_scene *scene, uk_excite **out)
{
    *out = NULL;
    int status = UK_OK;
    uk_excite *ex = calloc(1, sizeof *ex);
    UK_CHECK(ex, UK_ERR_NOMEM, "out of memory");
    const uk_excitation_settings *s = &scene->excitation;
    ex->type = s->type;
    memcpy(ex->axis, s->axis, sizeof ex->axis);
    ex->amplitude = s->amplitude;
    ex->omega = 2.0 * M_PI * s->frequency;
    ex->phase = s->phase;
    if (s->type == UK_EXCITE_TABLE) {
        UK_CHECK_GOTO(s->table, UK_ERR_INPUT, "%s: the excitation table was not read", scene->file);
        UK_CALL_GOTO(uk_motion_copy(s->table, &ex->c[0]));
        memcpy(ex->c_axis[0], s->axis, sizeof ex->c_axis[0]);
        ex->n = 1;
    } else if (s->type == UK_EXCITE_RECORD) {
        UK_CHECK_GOTO(s->n_components <= 3, UK_ERR_INPUT, "%s: %zu record components, expected at most 3",
                      scene->file, s->n_components);
        for (size_t i = 0; i < s->n_components; i++) {
            UK_CHECK_GOTO(s->components[i].motion, UK_ERR_INPUT, "%s: record component %zu was not read",
                          scene->file, i);
            UK_CALL_GOTO(uk_motion_copy(s->components[i].motion, &ex->c[i]));
            ex->c_axis[i][s->components[i].axis] = 1.0;
            ex->n = i + 1;
        }
    }
    *out = ex;
    ex = NULL;
cleanup:
    uk_excite_destroy(&ex);
    return status;
}

void uk_excite_destroy(uk_excite **ex)
{
    if (!ex || !*ex) return;
    for (int i = 0; i < 3; i++) uk_motion_destroy(&(*ex)->c[i]);
    free(*ex);
    *ex = NULL;
}

void uk_excite_eval(const uk_excite *ex, double t, double a[3])
{
    a[0] = a[1] = a[2] = 0.0;
    if (ex->type == UK_EXCITE_SINE) {
        double s = ex->amplitude * sin(ex->omega * t + ex->phase);
        for (int k = 0; k < 3; k++) a[k] = s * ex->axis[k];
        return;
    }
    for (size_t i = 0; i < ex->n; i++) {
        double s = uk_motion_at(ex->c[i], t);
        for (int k = 0; k < 3; k++) a[k] += s * ex->c_axis[i][k];
    }
}

double uk_excite_peak(const uk_excite *ex)
{
    if (ex->type == UK_EXCITE_SINE) return fabs(ex->amplitude);
    double m = 0.0;
    for (size_t i = 0; i < ex->n; i++) m = fmax(m, uk_motion_peak(ex->c[i]));
    return m;
}

size_t uk_excite_samples(const uk_excite *ex)
{
    size_t n = 0;
    for (size_t i = 0; i < ex->n; i++)
        if (ex->c[i]->n > n) n = ex->c[i]->n;
    return n;
}

size_t uk_excite_component_count(const uk_excite *ex) { return ex->n; }

const uk_motion *uk_excite_component(const uk_excite *ex, size_t i, double axis[3])
{
    if (i >= ex->n) return NULL;
    if (axis) memcpy(axis, ex->c_axis[i], sizeof ex->c_axis[i]);
    return ex->c[i];
}
