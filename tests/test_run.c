/* The run module (uk_plan, uk_run, uk_record) over the coupler:
 *  - the roof step the plan prints is the step the run takes (and the results
 *    file records), also when few sub-steps fit in a liquid step
 *    (roof.time_step not a divisor of it);
 *  - the plan refuses a nonlinear surface under a full-cover roof at its key;
 *  - a stretched pore spring reads as tension (> 0, = k_n x stretch) in the
 *    results of the roof alone and of the roof on the liquid: one bond-force
 *    routine for every composition;
 *  - a rim seal holds a shaken roof's sway (the seal force and the wall
 *    contacts in the results and the summary);
 *  - the stop flag stops the loop at a step boundary, the records so far kept;
 *  - a linear run's file derives velocity and gauge pressure as the solver had them.
 */
#include "uk_test_support.h"

#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "uk_coupler.h"
#include "uk_edem.h"
#include "uk_error.h"
#include "uk_excite.h"
#include "uk_h5io.h"
#include "uk_liquid.h"
#include "uk_mesher.h"
#include "uk_plan.h"
#include "uk_record.h"
#include "uk_results.h"
#include "uk_roof.h"
#include "uk_roof_edem.h"
#include "uk_roof_pack.h"
#include "uk_run.h"
#include "uk_scene.h"
#include "uk_setup.h"

#define CHECK_OK(expr)                                              \
    do {                                                            \
        if ((expr) != UK_OK) fail_msg("%s", uk_error_message());    \
    } while (0)

/* A small plate roof, coarse, in a tank of TANKS; roof.time_step given or not. */
static const char *plate_scene =
    "tank: %s\n"
    "mesh: {size: %g}\n"
    "fluid: %s\n"
    "excitation: {type: sine, axis: x, amplitude: 0.05, frequency: 0.8}\n"
    "time: {end: %g, step: %g}\n"
    "output: {interval: %g}\n"
    "roof: {type: plate, particle_radius: 0.04, density: 900, layers: 2, rim_gap: %g,\n"
    "       material: {young: 1e7, poisson: 0.3}%s}\n";

/* The tanks: a cylinder with a 3 cm rim gap, a box the roof covers fully. */
typedef struct {
    const char *tank;
    double mesh_size, rim_gap; /* m */
} tank_case;
static const tank_case CYLINDER_GAP = {"{shape: cylinder, radius: 0.5, liquid_depth: 0.5, height: 1.0}", 0.15, 0.03};
static const tank_case BOX_COVER = {"{shape: box, length: 1.04, width: 0.24, liquid_depth: 0.5, height: 1.0}", 0.12, 0.0};

typedef struct {
    uk_scene *scene;
    uk_roof *roof;
    uk_mesh *mesh;
} case_data;

/* Three liquid steps of dt (s), a record each. */
static void case_load(case_data *c, tank_case tank, const char *fluid, double dt, const char *roof_extra)
{
    char text[2048];
    snprintf(text, sizeof text, plate_scene, tank.tank, tank.mesh_size, fluid, 3 * dt, dt, dt, tank.rim_gap, roof_extra);
    memset(c, 0, sizeof *c);
    CHECK_OK(uk_scene_load_text(text, "mem.yaml", ".", &c->scene));
    CHECK_OK(uk_roof_pack(c->scene, &c->roof));
    uk_mesher_report rep;
    CHECK_OK(uk_mesher_build(c->scene, c->roof, 1.0, &c->mesh, &rep));
}

static void case_free(case_data *c)
{
    uk_mesh_destroy(&c->mesh);
    uk_roof_destroy(&c->roof);
    uk_scene_destroy(&c->scene);
}

/* Plan, print, run: the printed sub-step and the run's are the same number. */
static void check_plan_step_is_run_step(tank_case tank, double dt, const char *roof_extra, int expect_shortened)
{
    case_data c;
    case_load(&c, tank, "bem", dt, roof_extra);
    uk_plan plan;
    CHECK_OK(uk_plan_make(c.scene, c.mesh, c.roof, &plan));
    char text[4096], step[64];
    uk_plan_describe(&plan, c.scene, c.mesh, text, sizeof text);
    snprintf(step, sizeof step, "%zu sub-step%s of %.4g s", plan.roof_substeps, plan.roof_substeps == 1 ? "" : "s",
             plan.roof_dt);
    print_message("plan: %s (bound %.4g s)\n", step, plan.roof_dt_max);
    assert_non_null(strstr(text, step));
    /* the step is a whole fraction of the liquid step, at most the bound */
    assert_true(plan.roof_dt <= plan.roof_dt_max);
    assert_true(fabs(plan.roof_dt * (double)plan.roof_substeps - plan.dt) <= 1e-15 * plan.dt);
    if (expect_shortened) assert_true(plan.roof_dt < 0.99 * plan.roof_dt_max);

    char *dir = uk_test_tmpdir(), *out = uk_test_join(dir, "results.h5");
    uk_run_summary sum;
    CHECK_OK(uk_run_execute(c.scene, c.mesh, c.roof, &plan, NULL, out, NULL, NULL, NULL, &sum));
    print_message("run: %zu roof sub-steps of %.4g s\n", sum.roof_steps, sum.roof_dt);
    assert_true(sum.roof_dt == plan.roof_dt); /* exactly: one rule decides it */
    assert_int_equal(sum.roof_steps, plan.roof_substeps * plan.n_steps);
    assert_null(plan.roof_model); /* the run took the plan's model: built once */
    uk_h5io_reader *rd = NULL;
    CHECK_OK(uk_h5io_reader_open(out, &rd)); /* the file records the steps the run took */
    assert_true(uk_h5io_reader_time_step(rd) == plan.dt);
    assert_true(uk_h5io_reader_roof_time_step(rd) == sum.roof_dt);
    uk_h5io_reader_close(&rd);
    uk_plan_release(&plan);
    free(out);
    free(dir);
    case_free(&c);
}

static void test_plan_roof_step_default(void **state)
{
    check_plan_step_is_run_step(CYLINDER_GAP, 0.01, "", 0);
    check_plan_step_is_run_step(BOX_COVER, 0.01, "", 0);
}

/* Few sub-steps fit: 1.3e-4 s does not divide the 1 ms liquid step, the
 * roof takes 8 sub-steps of 1.25e-4 s (the limit is 1.33e-4 s). */
static void test_plan_roof_step_shortened(void **state)
{
    check_plan_step_is_run_step(CYLINDER_GAP, 0.001, ", time_step: 1.3e-4", 1);
}

/* The plan refuses what the run cannot do, at the scene's key: a nonlinear
 * surface under a roof that covers it all (no free surface left to move). */
static void test_plan_refuses_nonlinear_full_cover(void **state)
{
    const char *text = "tank: {shape: cylinder, radius: 0.5, liquid_depth: 0.5, height: 1.0}\n"
                       "free_surface: nonlinear\n"
                       "time: {end: 0.03, step: 0.01}\n"
                       "roof: {type: plate, particle_radius: 0.04, density: 900, layers: 1, rim_gap: 0}\n";
    uk_scene *scene = NULL;
    uk_roof *roof = NULL;
    CHECK_OK(uk_scene_load_text(text, "cover.yaml", ".", &scene));
    CHECK_OK(uk_roof_pack(scene, &roof));
    uk_plan plan;
    assert_int_equal(uk_plan_make(scene, NULL, roof, &plan), UK_ERR_INPUT);
    print_message("%s\n", uk_error_message());
    assert_non_null(strstr(uk_error_message(), "cover.yaml:2:"));
    assert_non_null(strstr(uk_error_message(), "free_surface"));
    assert_null(plan.roof_model); /* nothing left behind */
    uk_error_clear();
    uk_roof_destroy(&roof);
    uk_scene_destroy(&scene);
}

/* Stretch pore spring 0 by `stretch` (m) along its axis; its normal stiffness (N/m). */
static double stretch_bond(const uk_roof_model *model, double stretch)
{
    uk_edem *sys = uk_roof_edem_system(model);
    assert_non_null(sys);
    size_t a, b;
    double kn;
    CHECK_OK(uk_edem_bond(sys, 0, &a, &b, NULL, NULL));
    CHECK_OK(uk_edem_bond_springs(sys, 0, &kn, NULL, NULL, NULL));
    const double *x = uk_edem_positions(sys);
    double d[3], l = 0.0;
    for (int k = 0; k < 3; k++) {
        d[k] = x[3 * b + k] - x[3 * a + k];
        l += d[k] * d[k];
    }
    l = sqrt(l);
    double xb[3];
    for (int k = 0; k < 3; k++) xb[k] = x[3 * b + k] + stretch * d[k] / l;
    CHECK_OK(uk_edem_set_position(sys, b, xb));
    CHECK_OK(uk_edem_refresh_forces(sys));
    return kn;
}

/* Write one record of cp and read bond 0's force back from the file. */
static double recorded_bond_force(uk_coupler *cp, const case_data *c)
{
    char *dir = uk_test_tmpdir(), *out = uk_test_join(dir, "results.h5");
    uk_excite *ex = NULL;
    CHECK_OK(uk_excite_create(c->scene, &ex));
    const uk_h5io_results_info info = {c->mesh, c->roof, c->scene->text, c->scene->file, NULL, NULL, 0.0, 0.0, NULL, 0, 0};
    uk_record *rec = NULL;
    uk_run_summary sum = {0};
    double volume;
    const uk_record_options opt = {0, 0, c->scene->liquid.density, c->scene->gravity};
    CHECK_OK(uk_record_create(out, &info, cp, &opt, &rec));
    CHECK_OK(uk_record_write(rec, cp, ex, 0.0, &sum, &volume));
    CHECK_OK(uk_record_close(&rec));
    uk_h5io_reader *rd = NULL;
    CHECK_OK(uk_h5io_reader_open(out, &rd));
    size_t count;
    CHECK_OK(uk_h5io_reader_shape(rd, UK_RESULTS_BOND_FORCES, NULL, NULL, &count));
    double *f = malloc(count * sizeof *f);
    CHECK_OK(uk_h5io_reader_read(rd, UK_RESULTS_BOND_FORCES, 0, f, count));
    const double f0 = f[0];
    free(f);
    uk_h5io_reader_close(&rd);
    uk_excite_destroy(&ex);
    free(out);
    free(dir);
    return f0;
}

static void test_bond_tension_alone_and_coupled(void **state)
{
    const double stretch = 1e-6; /* m: small against the 0.04 m particles, far above round-off */
    /* the roof alone, on the hydrostatic stand-in */
    case_data c;
    case_load(&c, CYLINDER_GAP, "hydrostatic", 0.01, "");
    uk_roof_model *model = NULL;
    CHECK_OK(uk_setup_roof_model(c.scene, c.roof, 1, &model));
    const double kn = stretch_bond(model, stretch);
    uk_coupler *cp = NULL;
    CHECK_OK(uk_coupler_roof(model, &cp));
    const double alone = recorded_bond_force(cp, &c);
    uk_coupler_destroy(&cp);
    case_free(&c);

    print_message("k_n x stretch %.6g N; recorded alone %.6g N\n", kn * stretch, alone);
    /* tension > 0, k_n x stretch to 1e-6 (the spring is linear in the stretch) */
    assert_true(alone > 0.0);
    assert_true(uk_test_rel(alone, kn * stretch) < 1e-6);

    /* the same roof on the BEM liquid (stretched after its static balance): a
     * cylinder with a gap and a box it covers */
    const tank_case tanks[2] = {CYLINDER_GAP, BOX_COVER};
    for (int k = 0; k < 2; k++) {
        case_load(&c, tanks[k], "bem", 0.01, ", model: edem"); /* the EDEM's own bond */
        uk_couple *couple = NULL;
        CHECK_OK(uk_setup_couple(c.scene, c.mesh, c.roof, NULL, &couple));
        CHECK_OK(uk_coupler_added_mass(couple, &cp));
        double before = recorded_bond_force(cp, &c);
        const double kc = stretch_bond(uk_coupler_roof_model(cp), stretch);
        const double coupled = recorded_bond_force(cp, &c) - before;
        uk_coupler_destroy(&cp);
        case_free(&c);
        print_message("%s: k_n x stretch %.6g N; recorded coupled %.6g N (minus its static %.3g N)\n",
                      k ? "box, full cover" : "cylinder, gap", kc * stretch, coupled, before);
        assert_true(coupled > 0.0);
        assert_true(uk_test_rel(coupled, kc * stretch) < 1e-6);
    }
}

/* The rim seal holds the roof's sway: a plate on the hydrostatic stand-in
 * shaken sideways (no liquid to drag it) drifts until it meets the wall
 * without a seal; with one it sways about its place.  The results file
 * carries the seal force and the wall contacts per record, the summary the
 * run's largest and its tally. */
static const char *sway_scene =
    "tank: {shape: cylinder, radius: 0.5, liquid_depth: 0.5, height: 1.0}\n"
    "mesh: {size: 0.15}\n"
    "fluid: hydrostatic\n"
    "excitation: {type: sine, axis: x, amplitude: 0.5, frequency: 0.8}\n"
    "time: {end: 0.6}\n"
    "output: {interval: 0.01}\n"
    "roof: {type: plate, particle_radius: 0.04, density: 900, layers: 2, rim_gap: 0.03,\n"
    "       material: {young: 1e7, poisson: 0.3}%s}\n";

typedef struct {
    double sway;          /* m, largest |mean x displacement| over the records */
    double seal_rec_max;  /* N, largest recorded net seal force */
    double wall_rec_max;  /* N, largest recorded wall contact force */
    double touching_max;  /* most particles touching a wall in a record */
    double mass;          /* kg */
    double rim;           /* m, the seal's rim length (0: no seal) */
    uk_run_summary sum;
} sway_result;

static void sway_run(const char *seal, sway_result *res)
{
    char text[2048];
    snprintf(text, sizeof text, sway_scene, seal);
    case_data c;
    memset(&c, 0, sizeof c);
    CHECK_OK(uk_scene_load_text(text, "sway.yaml", ".", &c.scene));
    CHECK_OK(uk_roof_pack(c.scene, &c.roof));
    uk_mesher_report rep;
    CHECK_OK(uk_mesher_build(c.scene, c.roof, 1.0, &c.mesh, &rep));
    uk_plan plan;
    CHECK_OK(uk_plan_make(c.scene, c.mesh, c.roof, &plan));
    char desc[4096];
    uk_plan_describe(&plan, c.scene, c.mesh, desc, sizeof desc);
    assert_non_null(strstr(desc, seal[0] ? "  seal       K = 10000 N/m^2" : "  seal       none (roof free to sway"));
    res->rim = plan.seal_length;
    res->mass = c.roof->mass;
    char *dir = uk_test_tmpdir(), *out = uk_test_join(dir, "results.h5");
    CHECK_OK(uk_run_execute(c.scene, c.mesh, c.roof, &plan, NULL, out, NULL, NULL, NULL, &res->sum));
    uk_h5io_reader *rd = NULL;
    CHECK_OK(uk_h5io_reader_open(out, &rd));
    const size_t P = c.roof->n, T = uk_h5io_reader_records(rd);
    double *x = malloc(3 * P * sizeof *x);
    double x0 = 0;
    res->sway = res->seal_rec_max = res->wall_rec_max = res->touching_max = 0;
    for (size_t k = 0; k < T; k++) {
        double seal_f, wall_f, touching;
        CHECK_OK(uk_h5io_reader_read(rd, UK_RESULTS_ROOF_POSITIONS, k, x, 3 * P));
        CHECK_OK(uk_h5io_reader_read(rd, UK_RESULTS_SEAL_FORCE, k, &seal_f, 1));
        CHECK_OK(uk_h5io_reader_read(rd, UK_RESULTS_WALL_FORCE_MAX, k, &wall_f, 1));
        CHECK_OK(uk_h5io_reader_read(rd, UK_RESULTS_WALL_CONTACTS, k, &touching, 1));
        double xm = 0;
        for (size_t i = 0; i < P; i++) xm += x[3 * i] / P;
        if (k == 0) x0 = xm;
        res->sway = fmax(res->sway, fabs(xm - x0));
        res->seal_rec_max = fmax(res->seal_rec_max, seal_f);
        res->wall_rec_max = fmax(res->wall_rec_max, wall_f);
        res->touching_max = fmax(res->touching_max, touching);
    }
    free(x);
    uk_h5io_reader_close(&rd);
    uk_plan_release(&plan);
    free(out);
    free(dir);
    case_free(&c);
}

static void test_seal_holds_sway(void **state)
{
    (void)state;
    sway_result free_roof, sealed;
    sway_run("", &free_roof);
    sway_run(", seal: {stiffness: 1.0e4, damping: 50, friction: 0.3}", &sealed);
    const double K = 1e4, a = 0.5;
    const double quasi_static = sealed.mass * a / (0.5 * K * sealed.rim); /* frictionless: K rim / 2 */
    print_message("free roof: sway %.4g m, %zu wall contacts made (at most %.0f particles at once), largest %.4g N at "
                  "t = %.3g s\n", free_roof.sway, free_roof.sum.wall_events, free_roof.touching_max,
                  free_roof.sum.wall_force_max, free_roof.sum.wall_force_max_t);
    print_message("sealed: sway %.4g m (M a / (K rim / 2) = %.4g m), seal force max %.4g N at t = %.3g s (records: "
                  "%.4g N), %zu wall contacts\n", sealed.sway, quasi_static, sealed.sum.seal_force_max,
                  sealed.sum.seal_force_max_t, sealed.seal_rec_max, sealed.sum.wall_events);
    /* without a seal nothing holds the roof: it drifts with the sine's mean
     * velocity until it meets the wall, beyond the 3 cm rim gap (the lattice's
     * outermost spheres stand back up to 6 cm from the wall, docs/packing.md) */
    assert_int_equal(free_roof.sum.roof_seal, 0);
    assert_true(free_roof.sway > 0.03);
    assert_true(free_roof.sum.wall_events > 0 && free_roof.sum.wall_force_max > 0);
    assert_true(free_roof.wall_rec_max <= free_roof.sum.wall_force_max); /* the run's peak covers every step */
    assert_true(free_roof.sum.seal_force_max == 0 && free_roof.seal_rec_max == 0);
    /* with the seal: a sway about its quasi-static M a / k (k between K rim / 2
     * without friction and K rim stuck): at most twice the softer one (a load
     * growing from rest, far below the seal's own frequency), at least half
     * the stiffer one, and never at the wall */
    assert_int_equal(sealed.sum.roof_seal, 1);
    assert_true(sealed.sway < 0.1 * free_roof.sway);
    assert_true(sealed.sway < 2.0 * quasi_static && sealed.sway > 0.5 * 0.5 * quasi_static);
    assert_true(sealed.sum.wall_events == 0 && sealed.touching_max == 0);
    assert_true(sealed.seal_rec_max > 0 && sealed.seal_rec_max <= sealed.sum.seal_force_max);
    /* the net seal force is what moves the roof with the tank: about M a
     * (within a factor 2 either way, as the sway) */
    assert_true(sealed.sum.seal_force_max < 2.0 * sealed.mass * a && sealed.sum.seal_force_max > 0.5 * sealed.mass * a);
}

/* The stop flag (what a program's signal handler sets): the loop stops at
 * the step boundary after it is set, with every record written so far in a
 * closed file that reads back, and says UK_ERR_STOPPED. */
typedef struct {
    volatile sig_atomic_t *stop;
    size_t at_step;
} stop_at;

static void set_stop(double t, double t_end, size_t step, size_t n_steps, double elapsed, void *ctx)
{
    stop_at *s = ctx;
    if (step == s->at_step) *s->stop = SIGINT;
}

static void test_run_stops_on_request(void **state)
{
    const char *text = "tank: {shape: cylinder, radius: 0.5, liquid_depth: 0.5, height: 1}\nmesh: {size: 0.15}\n"
                       "excitation: {type: sine, axis: x, amplitude: 0.05, frequency: 0.8}\n"
                       "time: {end: 0.2, step: 0.01}\noutput: {interval: 0.02}\n";
    uk_scene *s = NULL;
    uk_mesh *mesh = NULL;
    uk_mesher_report rep;
    CHECK_OK(uk_scene_load_text(text, "mem.yaml", ".", &s));
    CHECK_OK(uk_mesher_build(s, NULL, 1.0, &mesh, &rep));
    char *dir = uk_test_tmpdir(), *out = uk_test_join(dir, "results.h5.part");
    for (size_t at = 0; at <= 7; at += 7) { /* set before the loop, and after step 7 */
        volatile sig_atomic_t stop = at == 0 ? SIGTERM : 0;
        stop_at ctx = {&stop, at};
        uk_plan plan;
        uk_run_summary sum;
        CHECK_OK(uk_plan_make(s, mesh, NULL, &plan));
        assert_int_equal(plan.n_steps, 20);
        assert_int_equal(uk_run_execute(s, mesh, NULL, &plan, NULL, out, set_stop, &ctx, &stop, &sum), UK_ERR_STOPPED);
        print_message("stop after step %zu: %s\n", at, uk_error_message());
        assert_non_null(strstr(uk_error_message(), "stopped on request"));
        /* records at t = 0 and every second step up to the stop: 1 + at / 2 */
        assert_int_equal(sum.steps, at);
        assert_int_equal(sum.records, 1 + at / 2);
        uk_h5io_reader *rd = NULL;
        CHECK_OK(uk_h5io_reader_open(out, &rd));
        assert_int_equal(uk_h5io_reader_records(rd), sum.records);
        uk_h5io_reader_close(&rd);
        uk_plan_release(&plan);
    }
    free(out);
    uk_test_remove_dir(dir);
    uk_mesh_destroy(&mesh);
    uk_scene_destroy(&s);
}

/* A step the plan chooses (no time.step) is shortened so that output.interval
 * is a whole number of steps; output.round: nearest keeps the step and rounds
 * the interval (the plan says so). */
static void test_plan_step_divides_interval(void **state)
{
    (void)state;
    const char *fmt = "tank: {shape: cylinder, radius: 0.5, liquid_depth: 0.5, height: 1}\nmesh: {size: 0.15}\n"
                      "excitation: {type: sine, axis: x, amplitude: 0.05, frequency: 0.8}\n"
                      "time: {end: 1.0}\noutput: {interval: 0.02%s}\n";
    for (int nearest = 0; nearest <= 1; nearest++) {
        char text[1024];
        snprintf(text, sizeof text, fmt, nearest ? ", round: nearest" : "");
        uk_scene *s = NULL;
        uk_mesh *mesh = NULL;
        uk_mesher_report rep;
        CHECK_OK(uk_scene_load_text(text, "mem.yaml", ".", &s));
        CHECK_OK(uk_mesher_build(s, NULL, 1.0, &mesh, &rep));
        uk_plan plan;
        CHECK_OK(uk_plan_make(s, mesh, NULL, &plan));
        const double dt0 = plan.first_period / 100.0, every = (double)plan.output_every * plan.dt;
        char buf[4096];
        uk_plan_describe(&plan, s, mesh, buf, sizeof buf);
        print_message("%s", strstr(buf, "  time"));
        assert_true(plan.dt <= dt0 * (1.0 + 1e-12));
        if (!nearest) {
            assert_true(fabs(every - 0.02) < 1e-12);
            assert_non_null(strstr(buf, "shortened to divide output.interval"));
        } else {
            assert_true(plan.dt == dt0 && fabs(every - 0.02) > 1e-6); /* this tank's step does not divide 0.02 s */
            assert_non_null(strstr(buf, "output.interval 0.02 s rounded to the nearest whole number of steps"));
        }
        uk_plan_release(&plan);
        uk_mesh_destroy(&mesh);
        uk_scene_destroy(&s);
    }
}

/* A linear run without a roof stores neither `velocity` nor the gauge
 * pressure: the velocity a reader derives from the stored phi and q
 * (uk_results_read_velocity) is the one the solver computed on its BEM
 * copies, and the stored dynamic pressure minus rho g z of the record's
 * nodes (uk_results_read_pressure) is the solver's gauge pressure, to
 * round-off, on a box and a cylinder.  Independent of the solver's numbers:
 * at rest (t = 0, a(0) = 0) the gauge pressure is the hydrostatic one, so the
 * dynamic pressure is 0; on the flat free surface away from the walls the
 * velocity's z component is q (every triangle there has the normal +z). */
static void test_record_derived_fields(void **state)
{
    (void)state;
    static const char *tanks[2] = {"{shape: box, length: 1.0, width: 0.4, liquid_depth: 0.5, height: 0.8}",
                                   "{shape: cylinder, radius: 0.5, liquid_depth: 0.5, height: 1}"};
    enum { RECORDS = 6 };
    for (int kind = 0; kind < 2; kind++) {
        char text[1024];
        snprintf(text, sizeof text,
                 "tank: %s\nmesh: {size: 0.12}\nexcitation: {type: sine, axis: x, amplitude: 0.5, frequency: 0.8}\n"
                 "time: {end: 1, step: 0.02}\n",
                 tanks[kind]);
        uk_scene *s = NULL;
        uk_mesh *mesh = NULL;
        uk_mesher_report rep;
        CHECK_OK(uk_scene_load_text(text, "mem.yaml", ".", &s));
        CHECK_OK(uk_mesher_build(s, NULL, 1.0, &mesh, &rep));
        uk_surface *surf = NULL;
        uk_liquid *liquid = NULL;
        uk_coupler *cp = NULL;
        uk_excite *ex = NULL;
        CHECK_OK(uk_setup_surface(s, mesh, &surf));
        CHECK_OK(uk_liquid_linear(surf, &liquid));
        CHECK_OK(uk_coupler_liquid(liquid, &cp));
        CHECK_OK(uk_excite_create(s, &ex));
        const size_t N = mesh->n_nodes;
        const double rho = s->liquid.density, g = s->gravity, dt = s->time.step;
        double *vel = malloc(RECORDS * 3 * N * sizeof *vel), *p = malloc(RECORDS * N * sizeof *p),
               *q = malloc(RECORDS * N * sizeof *q), *nodes = malloc(3 * N * sizeof *nodes),
               *got = malloc(3 * N * sizeof *got), *work = malloc(3 * N * sizeof *work);
        assert_true(vel && p && q && nodes && got && work);
        char *dir = uk_test_tmpdir(), *out = uk_test_join(dir, "results.h5");
        const uk_h5io_results_info info = {mesh, NULL, s->text, s->file, NULL, NULL, dt, 0.0, NULL, 0, 0};
        const uk_record_options opt = {1, 0, rho, g};
        uk_record *rec = NULL;
        uk_run_summary sum = {0};
        double volume;
        CHECK_OK(uk_record_create(out, &info, cp, &opt, &rec));
        for (int k = 0; k < RECORDS; k++) {
            if (k) /* 5 steps a record: 0.1 s, the liquid well in motion by the last */
                for (int j = 0; j < 5; j++) CHECK_OK(uk_coupler_step(cp, ((k - 1) * 5 + j) * dt, dt, ex));
            CHECK_OK(uk_record_write(rec, cp, ex, 5 * k * dt, &sum, &volume));
            const uk_surface_fields *f = uk_record_fields(rec);
            memcpy(vel + k * 3 * N, f->velocity, 3 * N * sizeof *vel);
            memcpy(p + k * N, f->pressure, N * sizeof *p);
            memcpy(q + k * N, f->q, N * sizeof *q);
        }
        CHECK_OK(uk_record_close(&rec));
        /* the surface nodes whose triangles are all free surface: z component = q */
        unsigned char *wet = calloc(N, 1), *other = calloc(N, 1);
        assert_true(wet && other);
        for (size_t t = 0; t < mesh->n_tris; t++)
            for (int c = 0; c < 3; c++) (mesh->tags[t] == UK_TAG_SURFACE ? wet : other)[mesh->tris[3 * t + c]] = 1;
        uk_h5io_reader *rd = NULL;
        CHECK_OK(uk_h5io_reader_open(out, &rd));
        assert_int_equal(uk_h5io_reader_shape(rd, UK_RESULTS_VELOCITY, NULL, NULL, NULL), UK_ERR_INPUT);
        assert_int_equal(uk_h5io_reader_shape(rd, UK_RESULTS_PRESSURE, NULL, NULL, NULL), UK_ERR_INPUT);
        double dv = 0.0, vmax = 0.0, dp = 0.0, pmax = 0.0, rest = 0.0, dz = 0.0, qmax = 0.0;
        size_t n_inner = 0;
        for (int k = 0; k < RECORDS; k++) {
            CHECK_OK(uk_results_read_nodes(rd, mesh, (size_t)k, nodes));
            CHECK_OK(uk_results_read_velocity(rd, mesh, (size_t)k, got, work));
            for (size_t i = 0; i < 3 * N; i++) {
                dv = fmax(dv, fabs(got[i] - vel[k * 3 * N + i]));
                vmax = fmax(vmax, fabs(vel[k * 3 * N + i]));
            }
            for (size_t i = 0; i < N; i++)
                if (wet[i] && !other[i]) {
                    dz = fmax(dz, fabs(got[3 * i + 2] - q[k * N + i]));
                    qmax = fmax(qmax, fabs(q[k * N + i]));
                    n_inner += k == 0;
                }
            CHECK_OK(uk_results_read_pressure(rd, mesh, (size_t)k, nodes, rho, g, 0, got));
            for (size_t i = 0; i < N; i++) {
                dp = fmax(dp, fabs(got[i] - p[k * N + i]));
                pmax = fmax(pmax, fabs(p[k * N + i]));
            }
            CHECK_OK(uk_results_read_pressure(rd, mesh, (size_t)k, nodes, rho, g, 1, got));
            if (k == 0)
                for (size_t i = 0; i < N; i++) rest = fmax(rest, fabs(got[i]));
        }
        uk_h5io_reader_close(&rd);
        const double depth = s->tank.liquid_depth;
        print_message("%s: velocity derived - solver's max %.3g m/s (of %.3g); v_z - q %.3g m/s (of %.3g, %zu nodes); "
                      "pressure dynamic - rho g z - solver's %.3g Pa (of %.3g); dynamic at rest %.3g Pa\n",
                      kind ? "cylinder" : "box", dv, vmax, dz, qmax, n_inner, dp, pmax, rest);
        assert_true(vmax > 1e-3 && qmax > 1e-4 && n_inner > 10); /* the comparisons can tell */
        assert_true(dv <= 1e-14 * vmax);                         /* the same function on the same values */
        assert_true(dz <= 1e-12 * qmax);                         /* area weights summing to 1, round-off */
        /* p + rho g z - rho g z: the round-off of rho g z (5e3 Pa here), a few ulps */
        assert_true(dp <= 1e-12 * rho * g * depth);
        assert_true(rest <= 1e-12 * rho * g * depth);
        free(wet);
        free(other);
        free(vel);
        free(p);
        free(q);
        free(nodes);
        free(got);
        free(work);
        free(out);
        uk_test_remove_dir(dir);
        uk_excite_destroy(&ex);
        uk_coupler_destroy(&cp);
        uk_mesh_destroy(&mesh);
        uk_scene_destroy(&s);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_plan_roof_step_default),
        cmocka_unit_test(test_plan_roof_step_shortened),
        cmocka_unit_test(test_plan_refuses_nonlinear_full_cover),
        cmocka_unit_test(test_bond_tension_alone_and_coupled),
        cmocka_unit_test(test_seal_holds_sway),
        cmocka_unit_test(test_run_stops_on_request),
        cmocka_unit_test(test_plan_step_divides_interval),
        cmocka_unit_test(test_record_derived_fields),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
