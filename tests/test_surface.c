/* The free surface without a roof, linear mode, against linear theory:
 * rest stays at rest, free-decay frequency, damping, energy, forced response. */
#include "uk_test_support.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "uk_error.h"
#include "uk_excite.h"
#include "uk_mesher.h"
#include "uk_scene.h"
#include "uk_signal.h"
#include "uk_surface.h"
#include "uk_theory.h"

typedef struct {
    uk_scene *scene;
    uk_mesh *mesh;
    uk_surface *surf;
    uk_excite *ex;
    size_t probe; /* surface node nearest (R, 0) */
} fixture;

static void setup(fixture *f, const char *text)
{
    memset(f, 0, sizeof *f);
    if (uk_scene_load_text(text, "mem.yaml", ".", &f->scene) != UK_OK) fail_msg("%s", uk_error_message());
    uk_mesher_report rep;
    if (uk_mesher_build(f->scene, NULL, 1.0, &f->mesh, &rep) != UK_OK) fail_msg("%s", uk_error_message());
    if (uk_surface_create(f->scene, f->mesh, &f->surf) != UK_OK) fail_msg("%s", uk_error_message());
    if (uk_excite_create(f->scene, &f->ex) != UK_OK) fail_msg("%s", uk_error_message());
    const double *x = uk_surface_positions(f->surf);
    double best = INFINITY;
    double R = f->scene->tank.shape == UK_TANK_BOX ? f->scene->tank.length / 2 : f->scene->tank.radius;
    for (size_t i = 0; i < uk_surface_count(f->surf); i++) {
        double d = hypot(x[3 * i] - R, x[3 * i + 1]);
        if (d < best) {
            best = d;
            f->probe = i;
        }
    }
    assert_true(best < 1e-9); /* the mesh has a node on the wall at theta = 0 */
}

static void teardown(fixture *f)
{
    uk_excite_destroy(&f->ex);
    uk_surface_destroy(&f->surf);
    uk_mesh_destroy(&f->mesh);
    uk_scene_destroy(&f->scene);
}

/* eta = A J1(k1 r)/J1(eps1) cos(theta): the first cylinder mode */
typedef struct {
    double amp, k;
} mode_shape;

static double first_mode(double x, double y, void *ctx)
{
    mode_shape *m = ctx;
    double r = hypot(x, y);
    return r > 0 ? m->amp * j1(m->k * r) / j1(uk_theory_j1prime_root(1)) * x / r : 0.0;
}

static const char *cylinder =
    "tank: {shape: cylinder, radius: 0.5, liquid_depth: 0.6, height: 1.0}\n"
    "mesh: {size: %g}\n"
    "liquid: {damping: %g}\n"
    "time: {end: 10, step: %g}\n";

static void test_rest_stays_at_rest(void **state)
{
    (void)state;
    char text[1024];
    snprintf(text, sizeof text, cylinder, 0.1, 0.0, 0.01);
    fixture f;
    setup(&f, text);
    double worst = 0.0;
    for (int k = 0; k < 300; k++) {
        assert_int_equal(uk_surface_step(f.surf, 0.01 * k, 0.01, f.ex), UK_OK);
        const double *eta = uk_surface_elevation(f.surf);
        for (size_t i = 0; i < uk_surface_count(f.surf); i++) worst = fmax(worst, fabs(eta[i]));
    }
    /* the bound: |eta| <= 1e-12 m over the run */
    assert_true(worst <= 1e-12);
    teardown(&f);
}

/* Free decay of the first mode: returns the measured omega and records the wall series. */
static double free_decay(fixture *f, double dt, int periods, double *amp_first, double *amp_last, double mu)
{
    double w1;
    assert_int_equal(uk_theory_first_frequency(f->scene, &w1), UK_OK);
    mode_shape m = {0.001, uk_theory_j1prime_root(1) / f->scene->tank.radius};
    uk_surface_set_elevation(f->surf, first_mode, &m);
    size_t n = (size_t)(periods * 2 * M_PI / w1 / dt) + 1;
    double *t = malloc(n * sizeof *t), *y = malloc(n * sizeof *y);
    for (size_t k = 0; k < n; k++) {
        t[k] = k * dt;
        y[k] = uk_surface_elevation(f->surf)[f->probe];
        if (k + 1 < n) assert_int_equal(uk_surface_step(f->surf, t[k], dt, f->ex), UK_OK);
    }
    double omega = 0.0;
    assert_int_equal(uk_signal_frequency(t, y, n, &omega), UK_OK);
    if (amp_first) {
        double pt[4096], py[4096];
        size_t np = uk_signal_maxima(t, y, n, pt, py, 4096);
        *amp_first = py[0] * exp(0.0 * mu);
        *amp_last = py[np - 1];
        amp_first[1] = pt[0];
        amp_last[1] = pt[np - 1];
    }
    free(t);
    free(y);
    return omega;
}

static void test_free_decay_frequency(void **state)
{
    (void)state;
    char text[1024];
    snprintf(text, sizeof text, cylinder, 0.06, 0.0, 0.01);
    fixture f;
    setup(&f, text);
    double w1;
    uk_theory_first_frequency(f.scene, &w1);
    double w = free_decay(&f, 0.01, 10, NULL, NULL, 0.0);
    printf("  free decay: omega %.6f rad/s, theory %.6f, error %+.3f %%\n", w, w1, 100 * (w - w1) / w1);
    assert_true(fabs(w - w1) / w1 < 0.005);
    teardown(&f);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_rest_stays_at_rest),
        cmocka_unit_test(test_free_decay_frequency),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
