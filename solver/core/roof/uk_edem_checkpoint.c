/* uk_edem_checkpoint — save or restore every part of the particle system
 * that changes after creation (uk_ckpt.h): the state, the forces of the
 * last evaluation, the pore springs' and contacts' histories, the neighbour
 * lists and their cell hash (the next rebuild reads them), the seal, the
 * tallies.  Structs with padding go field by field: the stream holds no
 * undefined bytes. */
#include "uk_edem_impl.h"

#include "uk_ckpt.h"
#include "uk_error.h"

static int pairs_io(uk_ckpt *c, uk_edem_pair_t *p, size_t n)
{
    for (size_t i = 0; i < n; i++) {
        UK_CALL(uk_ckpt_bytes(c, &p[i].a, sizeof p[i].a));
        UK_CALL(uk_ckpt_bytes(c, &p[i].b, sizeof p[i].b));
        UK_CALL(uk_ckpt_bytes(c, &p[i].touching, sizeof p[i].touching));
        UK_CALL(uk_ckpt_doubles(c, p[i].fs, 3));
    }
    return UK_OK;
}

int uk_edem_checkpoint(uk_edem *s, uk_ckpt *c)
{
    const size_t n = s->n, nb = s->n_bonds;
    size_t sizes[4] = {n, nb, s->n_seal, (size_t)s->n_walls};
    for (int k = 0; k < 4; k++) {
        size_t v = sizes[k];
        UK_CALL(uk_ckpt_size(c, &v));
        UK_CHECK(v == sizes[k], UK_ERR_INPUT, "checkpoint: a roof of other dimensions (%zu, not %zu)", v, sizes[k]);
    }
    double *vec3[] = {s->x, s->v, s->phi, s->w, s->f, s->t, s->f_load, s->x_build, s->seal_f};
    for (size_t k = 0; k < sizeof vec3 / sizeof *vec3; k++)
        if (vec3[k]) UK_CALL(uk_ckpt_doubles(c, vec3[k], 3 * n));
    UK_CALL(uk_ckpt_bytes(c, s->fix, n));
    UK_CALL(uk_ckpt_bytes(c, s->next, n * sizeof *s->next));
    UK_CALL(uk_ckpt_bytes(c, s->cell, 3 * n * sizeof *s->cell));
    UK_CALL(uk_ckpt_bytes(c, s->head, s->n_hash * sizeof *s->head));
    /* pore springs */
    UK_CALL(uk_ckpt_size(c, &s->n_broken));
    for (size_t i = 0; i < nb; i++) {
        uk_edem_bond_t *b = &s->bonds[i];
        UK_CALL(uk_ckpt_doubles(c, &b->d0, 1));
        UK_CALL(uk_ckpt_doubles(c, &b->kn, 8)); /* kn .. ct */
    }
    UK_CALL(uk_ckpt_bytes(c, s->bond_broken, nb * sizeof *s->bond_broken));
    UK_CALL(uk_ckpt_doubles(c, s->bond_fs, 3 * nb));
    UK_CALL(uk_ckpt_doubles(c, s->bond_f, 3 * nb));
    UK_CALL(uk_ckpt_doubles(c, s->bond_t, 3 * nb));
    UK_CALL(uk_ckpt_doubles(c, s->bond_c, UK_BOND_ROWS * nb));
    if (s->bond_rows) UK_CALL(uk_ckpt_doubles(c, s->bond_rows, UK_BOND_TYPE_COLS * nb));
    /* element springs (contacts between particles) and the list they were found in */
    if (s->pairs) { /* (a roof without element springs has no lists) */
        size_t np = s->n_pairs, npo = s->n_pairs_old;
        UK_CALL(uk_ckpt_size(c, &np));
        UK_CALL(uk_ckpt_size(c, &npo));
        UK_CHECK(np <= s->cap_pairs && npo <= s->cap_pairs, UK_ERR_INPUT, "checkpoint: %zu contact pairs, room for "
                 "%zu", np > npo ? np : npo, s->cap_pairs);
        s->n_pairs = np;
        s->n_pairs_old = npo;
        UK_CALL(pairs_io(c, s->pairs, np));
        UK_CALL(pairs_io(c, s->pairs_old, npo));
        /* the slot is sized once: room for both lists full */
        const size_t per = 3 * sizeof(int32_t) + 3 * sizeof(double);
        uk_ckpt_reserve(c, (2 * s->cap_pairs - np - npo) * per);
        UK_CALL(uk_ckpt_bytes(c, s->pair_start, (n + 1) * sizeof *s->pair_start));
        UK_CALL(uk_ckpt_bytes(c, s->pair_start_old, (n + 1) * sizeof *s->pair_start_old));
    }
    UK_CALL(uk_ckpt_size(c, &s->n_touching));
    /* walls */
    const size_t nw = (size_t)s->n_walls;
    if (nw) {
        UK_CALL(uk_ckpt_doubles(c, s->wall_fs, 3 * n * nw));
        UK_CALL(uk_ckpt_bytes(c, s->wall_touch, n * nw));
    }
    if (s->wall_near) UK_CALL(uk_ckpt_bytes(c, s->wall_near, n));
    if (s->walls_faced) UK_CALL(uk_ckpt_bytes(c, s->walls_faced, n));
    /* rim seal */
    UK_CALL(uk_ckpt_bytes(c, &s->seal_detached, sizeof s->seal_detached));
    if (s->n_seal) {
        UK_CALL(uk_ckpt_doubles(c, s->seal_fs, 3 * s->n_seal));
        UK_CALL(uk_ckpt_doubles(c, s->seal_rest, s->n_seal));
        UK_CALL(uk_ckpt_doubles(c, s->seal_dir, 3 * s->n_seal));
    }
    /* tallies and scalars */
    uk_edem_contacts *t = &s->contacts;
    double *cd[] = {&t->seal_net, &t->seal_max, &t->wall_max, &t->seal_net_peak, &t->seal_net_peak_t,
                    &t->seal_max_peak, &t->seal_max_peak_t, &t->wall_peak, &t->wall_peak_t, &s->contacts_t0};
    for (size_t k = 0; k < sizeof cd / sizeof *cd; k++) UK_CALL(uk_ckpt_doubles(c, cd[k], 1));
    UK_CALL(uk_ckpt_size(c, &t->wall_touching));
    UK_CALL(uk_ckpt_size(c, &t->wall_events));
    UK_CALL(uk_ckpt_size(c, &t->wall_touching_peak));
    double *sc[] = {&s->cell_size, &s->skin, &s->r_max, &s->r_min, &s->kn_c, &s->ks_c, &s->zeta_c, &s->mu,
                    &s->seal_mu, &s->gravity, &s->rho_liquid, &s->level, &s->mass_damping, &s->accel_z,
                    &s->break_strain, &s->break_force, &s->time, &s->dissipated, &s->external, &s->dt.dt_crit,
                    &s->dt.dt_translation, &s->dt.dt_rotation, &s->dt.dt_unsealed};
    for (size_t k = 0; k < sizeof sc / sizeof *sc; k++) UK_CALL(uk_ckpt_doubles(c, sc[k], 1));
    UK_CALL(uk_ckpt_size(c, &s->dt.particle));
    int *in[] = {&s->need_rebuild, &s->forces_valid, &s->linear_buoyancy};
    for (size_t k = 0; k < sizeof in / sizeof *in; k++) UK_CALL(uk_ckpt_bytes(c, in[k], sizeof *in[k]));
    return UK_OK;
}
