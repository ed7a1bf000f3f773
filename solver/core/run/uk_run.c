#include "uk_run.h"
#include "uk_clock.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "uk_coupler.h"
#include "uk_error.h"
#include "uk_excite.h"
#include "uk_guard.h"
#include "uk_liquid.h"
#include "uk_applied.h"
#include "uk_checkpoint.h"
#include "uk_ckpt.h"
#include "uk_record.h"
#include "uk_setup.h"

/* The liquid model the plan asked for (no roof on it). */
static int liquid_create(const uk_mesh *mesh, const uk_plan *plan, uk_liquid **out)
{
    if (plan->surface == UK_SURFACE_NONLINEAR) {
        uk_mel *mel = NULL;
        UK_CALL(uk_mel_create(&plan->liquid_params, mesh, &plan->nonlinear, &mel));
        return uk_liquid_nonlinear(mel, out);
    }
    uk_surface *surf = NULL;
    UK_CALL(uk_surface_create(&plan->liquid_params, mesh, &surf));
    return uk_liquid_linear(surf, out);
}

/* The coupler of the plan's composition, with the plan's roof model; the
 * liquid's RK4 stability limit into *dt_limit (0 when not computed). */
static int coupler_create(const uk_mesh *mesh, const uk_roof *roof, uk_plan *plan,
                          uk_coupler **out, double *dt_limit)
{
    *dt_limit = 0.0;
    if (plan->hydrostatic) return uk_coupler_roof(uk_plan_take_roof(plan), out);
    if (plan->roof) {
        uk_couple *couple = NULL;
        UK_CALL(uk_couple_create(&plan->liquid_params, mesh, roof, uk_plan_take_roof(plan), &plan->couple, &couple));
        return uk_coupler_added_mass(couple, out);
    }
    uk_liquid *liquid = NULL;
    UK_CALL(liquid_create(mesh, plan, &liquid));
    UK_CALL(uk_coupler_liquid(liquid, out));
    return liquid->ops->stable_dt(liquid->impl, dt_limit);
}

static void summary_counters(const uk_coupler *cp, uk_run_summary *sum)
{
    if (!cp) return;
    uk_coupler_counters c;
    uk_coupler_counters_get(cp, &c);
    sum->factorizations = c.factorizations;
    sum->solves = c.solves;
    sum->products = c.products;
    sum->roof_steps = c.roof_steps;
    sum->roof_dt = c.roof_dt;
}

/* The roof alone: its largest vertical displacement from the packed roof at
 * the end, and a state that must still be finite. */
static int roof_alone_summary(const uk_coupler *cp, const uk_roof *roof, uk_run_summary *sum)
{
    const uk_roof_model *m = uk_coupler_roof_model(cp);
    const double *x = uk_roof_model_positions(m);
    for (size_t i = 0; i < uk_roof_model_count(m); i++) {
        double dz = x[3 * i + 2] - roof->positions[3 * i + 2];
        sum->max_abs_eta = fmax(sum->max_abs_eta, fabs(dz));
        UK_CHECK(isfinite(dz), UK_ERR_NUMERIC, "the roof became non-finite (particle %zu)", i);
    }
    return UK_OK;
}

/* The record just written within the run's sanity limits (uk_guard). */
static int guard_record(uk_guard *g, const uk_record *rec, const uk_coupler *cp, const uk_mesh *mesh, size_t step,
                        double t)
{
    const uk_surface_fields *f = uk_record_fields(rec);
    if (f) UK_CALL(uk_guard_liquid(g, f, mesh->n_nodes, step, t));
    if (uk_coupler_roof_model(cp)) UK_CALL(uk_guard_roof(g, uk_coupler_roof_model(cp), step, t));
    return UK_OK;
}

/* What the loop carries from step to step besides the coupler: saved with it at each checkpoint. */
typedef struct {
    size_t step;      /* steps done */
    size_t ordinal;   /* checkpoints taken at records so far (the next one's slot: ordinal % 2) */
    double volume0, volume_last;
} loop_state;

static int loop_checkpoint_io(uk_ckpt *c, loop_state *ls, uk_run_summary *sum, uk_guard *g, uk_coupler *cp)
{
    UK_CALL(uk_ckpt_size(c, &ls->step));
    UK_CALL(uk_ckpt_size(c, &ls->ordinal));
    UK_CALL(uk_ckpt_doubles(c, &ls->volume0, 1));
    UK_CALL(uk_ckpt_doubles(c, &ls->volume_last, 1));
    UK_CALL(uk_ckpt_size(c, &sum->steps));
    UK_CALL(uk_ckpt_size(c, &sum->records));
    UK_CALL(uk_ckpt_doubles(c, &sum->max_abs_eta, 1));
    UK_CALL(uk_ckpt_doubles(c, &sum->energy_first, 1));
    UK_CALL(uk_ckpt_doubles(c, &sum->energy_last, 1));
    UK_CALL(uk_ckpt_doubles(c, &g->volume0, 1));
    return uk_coupler_checkpoint(cp, c);
}

/* The run's checkpoints: the slot buffer and what names the run. */
typedef struct {
    size_t bytes;          /* of a slot; 0: this run cannot be checkpointed */
    unsigned char *slot;   /* [bytes] */
    uint64_t fingerprint;
    size_t every;          /* records between checkpoints */
} checkpoints;

/* Save the loop's state into slot (ordinal % 2) of the file, the slot the
 * next checkpoint at a record takes (the other holds the last one).  A
 * checkpoint at a record counts (`at_record`); one at a stop does not, so
 * that a resumed run uses its slots in the uninterrupted run's order. */
static int checkpoint_write(checkpoints *ck, uk_record *rec, loop_state *ls, uk_run_summary *sum, uk_guard *g,
                            uk_coupler *cp, int at_record)
{
    const size_t head = sizeof(uk_checkpoint_header);
    const int slot = (int)(ls->ordinal % 2);
    if (at_record) ls->ordinal++;
    memset(ck->slot, 0, ck->bytes);
    uk_ckpt c = {0, ck->slot + head, ck->bytes - head, 0};
    UK_CALL(loop_checkpoint_io(&c, ls, sum, g, cp));
    uk_checkpoint_seal(ck->slot, (uk_checkpoint_header){.fingerprint = ck->fingerprint, .records = sum->records,
                                                        .step = ls->step, .ordinal = ls->ordinal, .bytes = c.pos});
    return uk_record_checkpoint(rec, slot, ck->slot);
}

/* The slot size of this run (0 when its coupler cannot be checkpointed). */
static size_t checkpoint_size(uk_coupler *cp)
{
    loop_state ls = {0};
    uk_run_summary sum = {0};
    uk_guard g = {0};
    uk_ckpt c = {0, NULL, 0, 0};
    if (loop_checkpoint_io(&c, &ls, &sum, &g, cp) != UK_OK) return 0; /* the reason stays the last error */
    return sizeof(uk_checkpoint_header) + c.pos;
}

/* The interrupted run a resume continues: both slots of its file and the one to start from. */
typedef struct {
    unsigned char *slots; /* [2][bytes] */
    int which;
    uk_checkpoint_header h;
} resume_source;

/* The leading records of rd, up to n, whose time and every series read back
 * (a kill can leave the last records' data unreadable though counted). */
static size_t readable_records(const uk_h5io_reader *rd, size_t n)
{
    size_t most = 1, ns = uk_h5io_reader_series_count(rd);
    for (size_t i = 0; i < ns; i++) {
        size_t c = 0;
        if (uk_h5io_reader_shape(rd, uk_h5io_reader_series_name(rd, i), NULL, NULL, &c) == UK_OK && c > most) most = c;
    }
    double *buf = malloc(most * sizeof *buf), t;
    if (!buf) return 0;
    size_t k = 0;
    for (; k < n; k++) {
        int ok = uk_h5io_reader_time(rd, k, &t) == UK_OK;
        for (size_t i = 0; ok && i < ns; i++) {
            const char *name = uk_h5io_reader_series_name(rd, i);
            size_t c = 0;
            ok = uk_h5io_reader_shape(rd, name, NULL, NULL, &c) == UK_OK &&
                 uk_h5io_reader_read(rd, name, k, buf, c) == UK_OK;
        }
        if (!ok) break;
    }
    free(buf);
    return k;
}

/* Read and check the checkpoint of `from` (a run of this mesh and scene, a
 * whole slot whose records all read back; else the other slot). */
static int resume_load(const checkpoints *ck, const char *from, resume_source *src)
{
    int status = UK_OK;
    size_t bytes = 0;
    uk_h5io_reader *rd = NULL;
    UK_CALL_GOTO(uk_h5io_checkpoint_read(from, &bytes, &src->slots));
    UK_CHECK_GOTO(bytes == ck->bytes, UK_ERR_INPUT, "%s: was written from another mesh, scene or build than this case "
                  "file (its checkpoint has %zu bytes, this run's %zu): run without --resume to start over", from,
                  bytes, ck->bytes);
    UK_CALL_GOTO(uk_h5io_reader_open(from, &rd));
    UK_CALL_GOTO(uk_checkpoint_pick(src->slots, bytes, ck->fingerprint, uk_h5io_reader_records(rd), from, &src->which,
                                    &src->h));
    {
        const size_t readable = readable_records(rd, (size_t)src->h.records);
        if (readable < src->h.records) /* the older slot, if its records read back */
            UK_CALL_GOTO(uk_checkpoint_pick(src->slots, bytes, ck->fingerprint, readable, from, &src->which, &src->h));
    }
cleanup:
    uk_h5io_reader_close(&rd);
    return status;
}

/* The records of `from` up to its checkpoint into rec, the state restored,
 * both slots copied as they were (the file then ends as the uninterrupted
 * run's), and rec renamed to `from`, replacing it: a kill before that leaves
 * `from` as it was, one after it resumes from the new file. */
static int resume_apply(const checkpoints *ck, const char *from, const resume_source *src, uk_record *rec,
                        loop_state *ls, uk_run_summary *sum, uk_guard *g, uk_coupler *cp)
{
    UK_CALL(uk_record_replay(rec, from, (size_t)src->h.records));
    uk_ckpt c = {1, src->slots + (size_t)src->which * ck->bytes + sizeof src->h, (size_t)src->h.bytes, 0};
    UK_CALL(loop_checkpoint_io(&c, ls, sum, g, cp));
    UK_CHECK(c.pos == src->h.bytes && ls->step == src->h.step && sum->records == src->h.records, UK_ERR_INPUT,
             "%s: its checkpoint does not read back as this run's state", from);
    for (int k = 0; k < 2; k++) UK_CALL(uk_record_checkpoint(rec, k, src->slots + (size_t)k * ck->bytes));
    return uk_record_rename(rec, from);
}

int uk_run_execute(const uk_scene *scene, const uk_mesh *mesh, const uk_roof *roof, uk_plan *plan,
                   const char *case_path, const char *results_path, uk_run_progress progress, void *ctx,
                   const volatile sig_atomic_t *stop, uk_run_summary *sum)
{
    return uk_run_resume(scene, mesh, roof, plan, case_path, results_path, 0, progress, ctx, stop, sum);
}

int uk_run_resume(const uk_scene *scene, const uk_mesh *mesh, const uk_roof *roof, uk_plan *plan,
                  const char *case_path, const char *results_path, int resume_it, uk_run_progress progress,
                  void *ctx, const volatile sig_atomic_t *stop, uk_run_summary *sum)
{
    int status = UK_OK;
    resume_source src = {0};
    char *fresh = NULL; /* a resume writes its file under this name until it holds the interrupted one's records */
    uk_excite *ex = NULL;
    uk_coupler *cp = NULL;
    uk_record *rec = NULL;
    checkpoints ck = {0};
    memset(sum, 0, sizeof *sum);
    double t0 = uk_clock_seconds();
    UK_CHECK(plan->liquid || plan->hydrostatic, UK_ERR_NOTIMPL, "%s: nothing to run (no liquid and no roof)",
             scene->file);

    UK_CALL_GOTO(uk_excite_create(scene, &ex));
    UK_CALL_GOTO(coupler_create(mesh, roof, plan, &cp, &sum->dt_limit));
    if (sum->dt_limit > 0.0 && plan->dt > sum->dt_limit) {
        if (plan->dt_from_scene)
            status = uk_scene_error(scene, "time.step", "%g s is above the stability limit %.4g s of RK4 on this mesh "
                                    "(its shortest surface wave); use at most that", plan->dt, sum->dt_limit);
        else
            status = uk_scene_error(scene, "time", "the default step %g s (1/100 of the first period) is above the "
                                    "stability limit %.4g s of RK4 on this mesh; give time.step at most that",
                                    plan->dt, sum->dt_limit);
        goto cleanup;
    }
    sum->setup_s = uk_clock_seconds() - t0;
    if (uk_coupler_roof_model(cp)) {
        /* seal and wall tallies from the start state on (not the settling) */
        const uk_roof_model *m = uk_coupler_roof_model(cp);
        UK_CALL_GOTO(m->ops->contacts_reset(m->impl));
    }
    ck.bytes = checkpoint_size(cp);
    if (resume_it && ck.bytes == 0) {
        status = uk_error_prefix("%s: cannot be resumed", scene->file);
        goto cleanup;
    }
    ck.every = plan->checkpoint_every;
    sum->resumable = ck.bytes > 0;
    ck.fingerprint = uk_checkpoint_fingerprint(mesh, scene, plan, ck.bytes);
    UK_CHECK_GOTO(!ck.bytes || (ck.slot = calloc(ck.bytes, 1)) != NULL, UK_ERR_NOMEM, "out of memory");
    {
        const size_t n = strlen(results_path) + 5;
        UK_CHECK_GOTO((fresh = malloc(n)) != NULL, UK_ERR_NOMEM, "out of memory");
        snprintf(fresh, n, "%s.new", results_path);
    }
    if (resume_it) {
        UK_CHECK_GOTO(access(results_path, F_OK) == 0, UK_ERR_INPUT, "%s: no such file: no interrupted run to resume "
                      "(run without --resume)", results_path);
        UK_CALL_GOTO(resume_load(&ck, results_path, &src));
    } else {
        remove(fresh); /* left by a resume that was killed in its copy */
        free(fresh);
        fresh = NULL;
    }

    uk_h5io_excitation applied[UK_H5IO_EXCITATION_MAX];
    uk_applied_source sources[UK_H5IO_EXCITATION_MAX];
    const size_t n_applied = uk_applied_excitation(scene, ex, applied, sources);
    const uk_h5io_results_info info = {mesh, roof, scene->text, scene->file, case_path, NULL,
                                       plan->dt, plan->roof ? plan->roof_dt : 0.0, applied, n_applied, ck.bytes};
    const uk_record_options record_opt = {plan->surface == UK_SURFACE_LINEAR,
                                          scene->output.precision == UK_PRECISION_FLOAT32,
                                          scene->liquid.density, scene->gravity};
    UK_CALL_GOTO(uk_record_create(fresh ? fresh : results_path, &info, cp, &record_opt, &rec));
    loop_state ls = {0};
    uk_guard guard;
    uk_guard_init(&guard, scene);
    if (resume_it) {
        UK_CALL_GOTO(resume_apply(&ck, results_path, &src, rec, &ls, sum, &guard, cp));
        free(fresh);
        fresh = NULL;
    } else {
        UK_CALL_GOTO(uk_record_write(rec, cp, ex, 0.0, sum, &ls.volume0));
        UK_CALL_GOTO(guard_record(&guard, rec, cp, mesh, 0, 0.0));
        if (ck.bytes) UK_CALL_GOTO(checkpoint_write(&ck, rec, &ls, sum, &guard, cp, 1));
    }
    double loop0 = uk_clock_seconds();
    int stopped = 0;
    for (size_t step = ls.step + 1; step <= plan->n_steps; step++) {
        if (stop && *stop) { /* asked to stop: at a step boundary, every record so far kept */
            stopped = 1;
            /* the state now, into the slot the next checkpoint takes (the other keeps the last one) */
            if (ck.bytes) UK_CALL_GOTO(checkpoint_write(&ck, rec, &ls, sum, &guard, cp, 0));
            break;
        }
        double t = (step - 1) * plan->dt;
        UK_CALL_GOTO(uk_coupler_step(cp, t, plan->dt, ex));
        sum->steps = ls.step = step;
        if (step % plan->output_every == 0 || step == plan->n_steps) {
            UK_CALL_GOTO(uk_record_write(rec, cp, ex, step * plan->dt, sum, &ls.volume_last));
            UK_CALL_GOTO(guard_record(&guard, rec, cp, mesh, step, step * plan->dt));
            if (ck.bytes && ((sum->records - 1) % ck.every == 0 || step == plan->n_steps))
                UK_CALL_GOTO(checkpoint_write(&ck, rec, &ls, sum, &guard, cp, 1));
        }
        if (progress) progress(step * plan->dt, plan->n_steps * plan->dt, step, plan->n_steps, uk_clock_seconds() - loop0, ctx);
    }
    if (uk_coupler_has_liquid(cp)) {
        sum->volume_drift = (ls.volume_last - ls.volume0) / ls.volume0;
    } else {
        UK_CALL_GOTO(roof_alone_summary(cp, roof, sum));
    }
    if (uk_coupler_roof_model(cp)) {
        const uk_roof_model *m = uk_coupler_roof_model(cp);
        sum->broken_bonds = m->ops->broken_count(m->impl);
        uk_roof_contacts c;
        m->ops->contacts(m->impl, &c);
        sum->roof_seal = c.seal;
        sum->seal_force_max = c.seal_net_peak;
        sum->seal_force_max_t = c.seal_net_peak_t;
        sum->wall_events = c.wall_events;
        sum->wall_force_max = c.wall_peak;
        sum->wall_force_max_t = c.wall_peak_t;
        if (m->ops->validity) m->ops->validity(m->impl, &sum->validity);
    }
    UK_CALL_GOTO(uk_record_close(&rec));
    if (stopped)
        status = UK_ERROR(UK_ERR_STOPPED, "stopped on request at t = %g s (step %zu of %zu)", sum->steps * plan->dt,
                          sum->steps, plan->n_steps);
cleanup:
    if (fresh) { /* a resume that failed before it replaced the interrupted run's file: that file stays */
        uk_record_destroy(&rec);
        remove(fresh);
        free(fresh);
        memset(sum, 0, sizeof *sum);
    }
    free(src.slots);
    free(ck.slot);
    summary_counters(cp, sum);
    uk_record_destroy(&rec);
    uk_coupler_destroy(&cp);
    uk_excite_destroy(&ex);
    sum->wall_s = uk_clock_seconds() - t0;
    return status;
}
