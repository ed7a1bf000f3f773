#include "uk_study_json.h"

#include <json-c/json.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "uk_error.h"

/* The number at a dotted path of keys ("estimates.api650.delta_s"), NAN if absent or null. */
static double number_at(json_object *o, const char *path)
{
    char key[128];
    const char *p = path;
    while (o && *p) {
        size_t n = strcspn(p, ".");
        if (n >= sizeof key) return NAN;
        memcpy(key, p, n);
        key[n] = '\0';
        json_object *next = NULL;
        if (!json_object_is_type(o, json_type_object) || !json_object_object_get_ex(o, key, &next)) return NAN;
        o = next;
        p += n + (p[n] == '.');
    }
    if (!o || !(json_object_is_type(o, json_type_double) || json_object_is_type(o, json_type_int))) return NAN;
    return json_object_get_double(o);
}

int uk_study_json_summary(const char *path, uk_study_summary *out)
{
    json_object *root = json_object_from_file(path);
    if (!root) {
        const char *e = json_util_get_last_err();
        char why[256];
        snprintf(why, sizeof why, "%s", e ? e : "unreadable");
        why[strcspn(why, "\n")] = '\0';
        return UK_ERROR(UK_ERR_INPUT, "%s: cannot read it as JSON: %s", path, why);
    }
    json_object *periods = NULL, *T = NULL;
    out->T1 = NAN;
    if (json_object_object_get_ex(root, "periods", &periods) && json_object_object_get_ex(periods, "T", &T) &&
        json_object_is_type(T, json_type_array) && json_object_array_length(T) > 0) {
        json_object *t1 = json_object_array_get_idx(T, 0);
        if (json_object_is_type(t1, json_type_double) || json_object_is_type(t1, json_type_int))
            out->T1 = json_object_get_double(t1);
    }
    out->peak = number_at(root, "contact_line.max.value");
    out->peak_time = number_at(root, "contact_line.max.time");
    out->peak_angle = number_at(root, "contact_line.max.angle_deg");
    out->margin = number_at(root, "freeboard.margin");
    out->api650 = number_at(root, "estimates.api650.delta_s");
    out->housner_ec8 = number_at(root, "estimates.housner_ec8.d");
    out->linear_mode = number_at(root, "estimates.linear_first_mode.d");
    double tension = number_at(root, "roof.bond_tension.value");
    double compression = fabs(number_at(root, "roof.bond_compression.value"));
    out->bond_force = isnan(tension) ? compression : isnan(compression) ? tension : fmax(tension, compression);
    out->wall_contacts = number_at(root, "roof.wall_contact_rises");
    int complete = !isnan(out->peak);
    json_object_put(root);
    UK_CHECK(complete, UK_ERR_INPUT, "%s: no contact_line.max.value: expected the summary.json of ukiyane-post", path);
    return UK_OK;
}
