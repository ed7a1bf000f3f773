/* uk_h5io_excitation — the sampled base excitation as applied: /excitation in
 * a case file (written by the mesher, so the solve needs no record file),
 * /results/excitation in a results file (written at create, before the
 * records; read at open).  Per component <name>: time [n] s, acceleration [n]
 * m/s^2, axis [3], attribute "source" (docs/formats.md). */
#include "uk_h5io_impl.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "uk_error.h"

static int check(const uk_h5io_excitation *c, const char *path)
{
    UK_CHECK(c->name && uk_h5_series_name_ok(c->name), UK_ERR_INPUT, "%s: excitation component name '%s' must be "
             "1..%d characters of [A-Za-z0-9_.-]", path, c->name ? c->name : "(null)", UK_H5_SERIES_NAME_MAX);
    UK_CHECK(c->n >= 2 && c->t && c->a, UK_ERR_INPUT, "%s: excitation component '%s' has %zu samples, expected >= 2",
             path, c->name, c->n);
    for (size_t i = 0; i < c->n; i++) {
        UK_CHECK(isfinite(c->t[i]) && isfinite(c->a[i]), UK_ERR_INPUT, "%s: excitation component '%s' sample %zu "
                 "is not finite", path, c->name, i);
        UK_CHECK(i == 0 || c->t[i] > c->t[i - 1], UK_ERR_INPUT, "%s: excitation component '%s': times must "
                 "increase (sample %zu)", path, c->name, i);
    }
    return UK_OK;
}

int uk_h5_excitation_write(hid_t g, const char *where, const uk_h5io_excitation *c, size_t n, const char *path)
{
    int status = UK_OK;
    hid_t e = -1, cg = -1, ds = -1;
    if (n == 0) return UK_OK;
    UK_CHECK(c && n <= UK_H5IO_EXCITATION_MAX, UK_ERR_INPUT, "%s: %zu excitation components, expected 0..%d", path,
             n, UK_H5IO_EXCITATION_MAX);
    for (size_t i = 0; i < n; i++) {
        UK_CALL(check(&c[i], path));
        for (size_t j = 0; j < i; j++)
            UK_CHECK(strcmp(c[i].name, c[j].name) != 0, UK_ERR_INPUT, "%s: excitation component '%s' given twice",
                     path, c[i].name);
    }
    H5_CHECK_GOTO((e = uk_h5_group_create(g, UK_H5IO_EXCITATION)) >= 0, UK_ERR_IO,
                  "%s: cannot create group %s", path, where);
    UK_CALL_GOTO(uk_h5_attr_write_string(e, "description", "the base acceleration as applied, per component", path));
    for (size_t i = 0; i < n; i++) {
        H5_CHECK_GOTO((cg = uk_h5_group_create(e, c[i].name)) >= 0, UK_ERR_IO,
                      "%s: cannot create group %s/%s", path, where, c[i].name);
        UK_CALL_GOTO(uk_h5_attr_write_string(cg, "source", c[i].source, path));
        const hsize_t dn[1] = {c[i].n}, d3[1] = {3};
        const char *names[2] = {"time", "acceleration"}, *units[2] = {"s", "m/s^2"};
        const double *data[2] = {c[i].t, c[i].a};
        for (int k = 0; k < 2; k++) {
            UK_CALL_GOTO(uk_h5_dataset_write(cg, names[k], H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, 1, dn, data[k], path,
                                             &ds));
            UK_CALL_GOTO(uk_h5_attr_write_string(ds, "unit", units[k], path));
            uk_h5_close(ds);
            ds = -1;
        }
        UK_CALL_GOTO(uk_h5_dataset_write(cg, "axis", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, 1, d3, c[i].axis, path, NULL));
        uk_h5_close(cg);
        cg = -1;
    }
cleanup:
    uk_h5_close(ds);
    uk_h5_close(cg);
    uk_h5_close(e);
    return status;
}

typedef struct {
    uk_h5io_excitation_list *out;
    const char *where, *path;
    int status;
} iter_ctx;

static int read_one(hid_t e, const char *group, const char *name, const char *path, uk_h5io_excitation_list *out)
{
    int status = UK_OK;
    hid_t cg = -1, ds = -1;
    char where[128];
    size_t i = out->n;
    UK_CHECK(i < UK_H5IO_EXCITATION_MAX, UK_ERR_INPUT, "%s: %s has more than %d components", path, group,
             UK_H5IO_EXCITATION_MAX);
    snprintf(where, sizeof where, "%.60s/%.60s", group, name);
    H5_CHECK_GOTO((cg = H5Gopen2(e, name, H5P_DEFAULT)) >= 0, UK_ERR_INPUT, "%s: cannot open %s", path, where);
    uk_h5io_excitation *v = &out->c[i];
    memset(v, 0, sizeof *v);
    out->n++; /* freed by uk_h5io_excitation_list_free from here on */
    char *nm = NULL, *src = NULL;
    double *t = NULL, *a = NULL;
    UK_CHECK_GOTO(v->name = nm = uk_h5_strdup(name), UK_ERR_NOMEM, "out of memory");
    UK_CALL_GOTO(uk_h5_attr_read_string(cg, "source", where, path, &src));
    v->source = src;
    hsize_t want[1] = {0}, got[1];
    UK_CALL_GOTO(uk_h5_dataset_open_checked(cg, "time", where, H5T_FLOAT, 1, want, got, path, &ds));
    const size_t n = (size_t)got[0];
    UK_CHECK_GOTO(n >= 2, UK_ERR_INPUT, "%s: %s/time has %zu samples, expected >= 2", path, where, n);
    UK_CHECK_GOTO((v->t = t = malloc(n * sizeof(double))) && (v->a = a = malloc(n * sizeof(double))),
                  UK_ERR_NOMEM, "out of memory");
    v->n = n;
    UK_CALL_GOTO(uk_h5_dataset_read_all(ds, H5T_NATIVE_DOUBLE, t, n, "time", path));
    uk_h5_close(ds);
    ds = -1;
    want[0] = n;
    UK_CALL_GOTO(uk_h5_dataset_open_checked(cg, "acceleration", where, H5T_FLOAT, 1, want, NULL, path, &ds));
    UK_CALL_GOTO(uk_h5_dataset_read_all(ds, H5T_NATIVE_DOUBLE, a, n, "acceleration", path));
    uk_h5_close(ds);
    ds = -1;
    want[0] = 3;
    UK_CALL_GOTO(uk_h5_dataset_open_checked(cg, "axis", where, H5T_FLOAT, 1, want, NULL, path, &ds));
    UK_CALL_GOTO(uk_h5_dataset_read_all(ds, H5T_NATIVE_DOUBLE, v->axis, 3, "axis", path));
    UK_CALL_GOTO(check(v, path));
cleanup:
    uk_h5_close(ds);
    uk_h5_close(cg);
    return status;
}

static herr_t iter_cb(hid_t e, const char *name, const H5L_info_t *info, void *data)
{
    iter_ctx *c = data;
    (void)info;
    c->status = read_one(e, c->where, name, c->path, c->out);
    return c->status == UK_OK ? 0 : -1;
}

int uk_h5_excitation_read(hid_t g, const char *where, const char *path, uk_h5io_excitation_list *out)
{
    int status = UK_OK;
    hid_t e = -1;
    memset(out, 0, sizeof *out);
    htri_t ex = H5Lexists(g, UK_H5IO_EXCITATION, H5P_DEFAULT);
    H5_CHECK_GOTO(ex >= 0, UK_ERR_INPUT, "%s: cannot look up %s", path, where);
    if (ex == 0) return UK_OK;
    H5_CHECK_GOTO((e = H5Gopen2(g, UK_H5IO_EXCITATION, H5P_DEFAULT)) >= 0, UK_ERR_INPUT, "%s: cannot open %s", path,
                  where);
    iter_ctx c = {out, where, path, UK_OK};
    hsize_t idx = 0;
    herr_t rc = H5Literate(e, H5_INDEX_NAME, H5_ITER_INC, &idx, iter_cb, &c);
    if (c.status != UK_OK) {
        status = c.status;
        goto cleanup;
    }
    H5_CHECK_GOTO(rc >= 0, UK_ERR_INPUT, "%s: cannot list %s", path, where);
cleanup:
    uk_h5_close(e);
    if (status != UK_OK) uk_h5io_excitation_list_free(out);
    return status;
}

void uk_h5io_excitation_list_free(uk_h5io_excitation_list *list)
{
    if (!list) return;
    for (size_t i = 0; i < list->n && i < UK_H5IO_EXCITATION_MAX; i++) {
        free((char *)list->c[i].name);
        free((char *)list->c[i].source);
        free((double *)list->c[i].t);
        free((double *)list->c[i].a);
    }
    memset(list, 0, sizeof *list);
}

int uk_h5io_case_read_excitation(const char *path, uk_h5io_excitation_list *out)
{
    int status = UK_OK;
    hid_t file = -1, g = -1;
    uk_h5_quiet();
    memset(out, 0, sizeof *out);
    UK_CHECK(path && *path, UK_ERR_INPUT, "uk_h5io_case_read_excitation: no file name given");
    UK_CALL_GOTO(uk_h5_open_read(path, "case file", &file));
    UK_CALL_GOTO(uk_h5_check_format(file, path, "case file", UK_H5_CASE_FORMAT, UK_H5_RESULTS_FORMAT));
    htri_t results = H5Lexists(file, "results", H5P_DEFAULT);
    H5_CHECK_GOTO(results >= 0, UK_ERR_INPUT, "%s: cannot look up /results", path);
    if (results > 0) {
        H5_CHECK_GOTO((g = H5Gopen2(file, "results", H5P_DEFAULT)) >= 0, UK_ERR_INPUT, "%s: cannot open /results",
                      path);
        UK_CALL_GOTO(uk_h5_excitation_read(g, "/results/" UK_H5IO_EXCITATION, path, out));
    } else {
        UK_CALL_GOTO(uk_h5_excitation_read(file, "/" UK_H5IO_EXCITATION, path, out));
    }
cleanup:
    uk_h5_close(g);
    uk_h5_close(file);
    return status;
}
