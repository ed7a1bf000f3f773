/* uk_edem — parameter defaults, creation (particles, calibration of the
 * springs, loads), the time-step limit, setters and queries.  The cell hash
 * is in uk_edem_neighbours.c, the forces and energy in uk_edem_forces.c, the
 * time step in uk_edem_step.c. */
#include "uk_edem_impl.h"

#include <float.h>
#include <math.h>
#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif
#include <stdlib.h>
#include <string.h>

#include "uk_error.h"
#include "uk_vec.h"

#define SQ(a) ((a) * (a))

void uk_edem_params_default(uk_edem_params *p)
{
    memset(p, 0, sizeof *p);
    p->material.young = 2.06e11;
    p->material.poisson = 0.3;
    p->material.thickness = 0.0;
    p->density = 7850.0;
    p->lattice = UK_LATTICE_SQUARE;
    p->friction = 0.3;
    p->gravity = 9.81;
}

/* ---- calibration (docs/theory.md, "EDEM calibration") ---- */

typedef struct {
    int n_col;   /* particles in this particle's column */
    int k_col;   /* its position from the bottom, 0-based */
} column_info;

/* In-plane springs of a bond in a column of n layers, lattice spacing L. */
static int calibrate_inplane(const uk_edem_params *p, int n, double L, int thin,
                             double *kn, double *ks, double *kb, double *kt)
{
    const double E = p->material.young, nu = p->material.poisson;
    const double h = thin ? p->material.thickness : n * L;
    const double Al = E * h / n;              /* N/m, membrane stiffness per layer */
    const double sz2 = SQ(L) * n * ((double)n * n - 1.0) / 12.0; /* sum of z_k^2 */
    const double D = E * h * h * h / (12.0 * (1.0 - nu * nu));
    double Dn;
    if (p->lattice == UK_LATTICE_HEX) {
        const double nul = nu < 1.0 / 3.0 ? nu : 1.0 / 3.0;
        const double alpha = (1.0 - 3.0 * nul) / (1.0 + nul);
        *kn = Al * (3.0 + alpha) / (2.0 * sqrt(3.0) * (1.0 + alpha));
        *ks = alpha * *kn;
        Dn = Al * sz2 / (1.0 - nul * nul);
    } else {
        *kn = Al;
        *ks = Al / (1.0 + nu);
        Dn = Al * sz2;
    }
    const double Dr = D - Dn;
    if (Dr < -1e-9 * D) {
        return UK_ERROR(UK_ERR_INPUT,
                        "roof.material.thickness: %g m is too thin for %d particle layers of spacing %g m "
                        "(their normal springs alone give more bending stiffness); expected >= %g m, "
                        "or 0 for solid layers, or layers: 1",
                        h, n, L, L * sqrt((double)n * n - 1.0));
    }
    const double Dl = (Dr > 0 ? Dr : 0.0) / n; /* N m, bending stiffness per layer from rotation springs */
    if (p->lattice == UK_LATTICE_HEX) {
        *kb = Dl * (1.0 + nu) / sqrt(3.0);
        *kt = Dl * (1.0 - 3.0 * nu) / sqrt(3.0);
        if (*kt < 0) *kt = 0;
    } else {
        *kb = Dl;
        *kt = (1.0 - nu) * Dl;
    }
    return UK_OK;
}

static void calibrate_vertical(const uk_edem_params *p, double L,
                               double *kn, double *ks, double *kb, double *kt)
{
    const double E = p->material.young, nu = p->material.poisson;
    const double Ac = p->lattice == UK_LATTICE_HEX ? 0.5 * sqrt(3.0) * L * L : L * L;
    *kn = E * Ac / L;
    *ks = *kn / (1.0 + nu);
    *kb = E * Ac * L / 12.0;
    *kt = E / (2.0 * (1.0 + nu)) * Ac * L / 6.0;
}

/* ---- time-step limit ---- */

/* The explicit step's limit for a row of the mass-normalised stiffness
 * lambda (1/s^2) with damping ratio zeta: 2 (sqrt(1 + zeta^2) - zeta) / omega. */
static double row_dt(double lambda, double zeta)
{
    return lambda > 0 ? 2.0 * (sqrt(1.0 + zeta * zeta) - zeta) / sqrt(lambda) : INFINITY;
}

/* The side walls each particle faces (vertical planes and the cylinder: the
 * walls a floating roof reaches; the bottom is below its draft): for every
 * side wall, the particles whose surface is within one lattice spacing (2r)
 * of the nearest particle surface to it, the rim particles along it.  A
 * particle in a box's corner faces two. */
static void count_walls_faced(uk_edem *s)
{
    for (size_t i = 0; i < s->n; i++) s->walls_faced[i] = 0;
    for (int k = 0; k < s->n_walls; k++) {
        const uk_edem_wall *wl = &s->walls[k];
        if (wl->type == UK_EDEM_WALL_PLANE && fabs(wl->normal[2]) > 1e-9) continue;
        double g_min = INFINITY;
        for (int pass = 0; pass < 2; pass++)
            for (size_t i = 0; i < s->n; i++) {
                const double *x = s->x + 3 * i;
                double gap;
                if (wl->type == UK_EDEM_WALL_PLANE) {
                    const double dx[3] = {x[0] - wl->point[0], x[1] - wl->point[1], x[2] - wl->point[2]};
                    gap = uk_vec_dot(dx, wl->normal);
                } else {
                    gap = wl->radius - sqrt(x[0] * x[0] + x[1] * x[1]);
                }
                gap -= s->r[i];
                if (pass == 0) g_min = fmin(g_min, gap);
                else if (gap < g_min + 2.0 * s->r[i] * (1.0 - 1e-9)) s->walls_faced[i]++;
            }
    }
}

static void compute_dt(uk_edem *s, double zeta)
{
    double dt_t = INFINITY, dt_r = INFINITY, dt_best = INFINITY, dt_plain = INFINITY;
    size_t arg = 0;
    for (size_t i = 0; i < s->n; i++) {
        const double mi = s->m[i], Ii = s->I[i], ri = s->r[i];
        double lt = 0, lr = 0;
        for (size_t q = s->adj_start[i]; q < s->adj_start[i + 1]; q++) {
            const uk_edem_bond_t *b = &s->bonds[s->adj[q]];
            const size_t j = (size_t)(b->a == (int32_t)i ? b->b : b->a);
            const double mj = s->m[j], Ij = s->I[j];
            const double ai = b->d0 * ri / (ri + s->r[j]), aj = b->d0 - ai;
            const double kmax = b->kn > b->ks ? b->kn : b->ks;
            const double kbt = b->kb > b->kt ? b->kb : b->kt;
            lt += kmax * (1.0 / mi + 1.0 / sqrt(mi * mj)) + b->ks * (ai / sqrt(mi * Ii) + aj / sqrt(mi * Ij));
            lr += b->ks * (ai * ai / Ii + ai * aj / sqrt(Ii * Ij) + ai / sqrt(mi * Ii) + ai / sqrt(Ii * mj)) +
                  kbt * (1.0 / Ii + 1.0 / sqrt(Ii * Ij));
        }
        /* element-spring contacts on top of the bonds: one for every particle
         * (a wall or an unbonded neighbour), one per wall it faces beyond that */
        const double kc = s->kn_c > s->ks_c ? s->kn_c : s->ks_c;
        const double n_c = s->walls_faced[i] > 1 ? (double)s->walls_faced[i] : 1.0;
        lt += n_c * (kc / mi + s->ks_c * ri / sqrt(mi * Ii));
        lr += n_c * s->ks_c * (ri * ri / Ii + ri / sqrt(mi * Ii));
        if (s->area_bottom[i] > 0) lt += s->rho_liquid * s->gravity * s->area_bottom[i] / mi;
        const double dti_plain = row_dt(lt, zeta);
        /* the rim seal: k_p along the wall normal and k_p along the wall (the
         * block k_p I), its dashpot c_p adding c_p / (2 m omega) to the damping ratio */
        double zt = zeta;
        if (s->seal_of[i] >= 0) {
            const int32_t q = s->seal_of[i];
            lt += s->seal_k[q] / mi;
            zt += s->seal_c[q] / (2.0 * mi * sqrt(lt));
        }
        const double dti_t = row_dt(lt, zt), dti_r = row_dt(lr, zeta);
        dt_t = fmin(dt_t, dti_t);
        dt_r = fmin(dt_r, dti_r);
        dt_plain = fmin(dt_plain, fmin(dti_plain, dti_r));
        const double dti = fmin(dti_t, dti_r);
        if (dti < dt_best) { dt_best = dti; arg = i; }
    }
    s->dt.dt_translation = dt_t;
    s->dt.dt_rotation = dt_r;
    s->dt.dt_crit = dt_t < dt_r ? dt_t : dt_r;
    s->dt.particle = arg;
    s->dt.dt_unsealed = dt_plain;
}

/* ---- create / destroy ---- */

/* A bond's spring constants while they are sorted into kinds. */
typedef struct {
    double c[UK_BOND_TYPE_COLS];
    size_t bond;
} bond_kind;

static int kind_cmp(const void *pa, const void *pb)
{
    const bond_kind *a = pa, *b = pb;
    const int c = memcmp(a->c, b->c, sizeof a->c);
    if (c) return c;
    return a->bond < b->bond ? -1 : a->bond > b->bond;
}

int uk_edem_impl_bonds_pack(uk_edem *s)
{
    const size_t nb = s->n_bonds, cap = nb > 0 ? nb : 1u;
    bond_kind *kinds = NULL;
    int status = UK_OK;
    UK_CHECK((s->bond_ia = calloc(cap, sizeof *s->bond_ia)) != NULL && (s->bond_ib = calloc(cap, sizeof *s->bond_ib)) != NULL &&
                 (s->bond_broken = calloc(cap, sizeof *s->bond_broken)) != NULL &&
                 (s->bond_c = calloc(UK_BOND_ROWS * cap, sizeof *s->bond_c)) != NULL &&
                 (s->bond_type = calloc(cap, sizeof *s->bond_type)) != NULL &&
                 (s->bond_fs = calloc(3 * cap, sizeof *s->bond_fs)) != NULL &&
                 (s->bond_f = calloc(3 * cap, sizeof *s->bond_f)) != NULL &&
                 (s->bond_t = calloc(3 * cap, sizeof *s->bond_t)) != NULL,
             UK_ERR_NOMEM, "edem: out of memory");
    UK_CHECK_GOTO((kinds = calloc(cap, sizeof *kinds)) != NULL, UK_ERR_NOMEM, "edem: out of memory");
    for (size_t k = 0; k < nb; k++) {
        const uk_edem_bond_t *b = &s->bonds[k];
        s->bond_ia[k] = b->a;
        s->bond_ib[k] = b->b;
        s->bond_c[UK_BOND_ALPHA * nb + k] = s->r[b->a] / (s->r[b->a] + s->r[b->b]);
        s->bond_c[UK_BOND_D0 * nb + k] = b->d0;
        double *c = kinds[k].c;
        c[UK_BOND_KN] = b->kn;
        c[UK_BOND_KS] = b->ks;
        c[UK_BOND_KB] = b->kb;
        c[UK_BOND_KT] = b->kt;
        c[UK_BOND_CN] = b->cn;
        c[UK_BOND_CS] = b->cs;
        c[UK_BOND_CB] = b->cb;
        c[UK_BOND_CT] = b->ct;
        c[UK_BOND_KBT] = b->kb - b->kt;
        c[UK_BOND_CBT] = b->cb - b->ct;
        kinds[k].bond = k;
    }
    /* bonds whose constants agree bit for bit share a row */
    qsort(kinds, nb, sizeof *kinds, kind_cmp);
    size_t nt = 0;
    for (size_t k = 0; k < nb; k++) {
        if (k == 0 || memcmp(kinds[k].c, kinds[k - 1].c, sizeof kinds[k].c) != 0) nt++;
        s->bond_type[kinds[k].bond] = (int32_t)(nt - 1);
    }
    UK_CHECK_GOTO((s->bond_types = calloc((nt > 0 ? nt : 1u) * UK_BOND_TYPE_COLS, sizeof *s->bond_types)) != NULL,
                  UK_ERR_NOMEM, "edem: out of memory");
    for (size_t k = 0; k < nb; k++)
        memcpy(s->bond_types + UK_BOND_TYPE_COLS * (size_t)s->bond_type[kinds[k].bond], kinds[k].c, sizeof kinds[k].c);
    s->n_bond_types = nt;
    if (nb < UK_EDEM_TYPED_MIN_BONDS || nt > nb / 4) {
        UK_CHECK_GOTO((s->bond_rows = calloc(UK_BOND_TYPE_COLS * cap, sizeof *s->bond_rows)) != NULL, UK_ERR_NOMEM,
                      "edem: out of memory");
        for (size_t k = 0; k < nb; k++)
            for (size_t c = 0; c < UK_BOND_TYPE_COLS; c++)
                s->bond_rows[c * nb + k] = s->bond_types[UK_BOND_TYPE_COLS * (size_t)s->bond_type[k] + c];
    }
cleanup:
    free(kinds);
    return status;
}

#define ALLOC(ptr, count) UK_CHECK_GOTO(((ptr) = calloc((count) > 0 ? (size_t)(count) : 1u, sizeof *(ptr))) != NULL, \
                                        UK_ERR_NOMEM, "edem: out of memory")

int uk_edem_create(const uk_roof *roof, const uk_edem_params *params, uk_edem **out)
{
    int status = UK_OK;
    uk_edem *s = NULL;
    column_info *col = NULL;
    int64_t *up = NULL, *down = NULL;
    uint8_t *top = NULL;
    int *k_layer = NULL;
    UK_CHECK(out, UK_ERR_INPUT, "edem: no output pointer");
    *out = NULL;
    UK_CHECK(roof && params, UK_ERR_INPUT, "edem: no roof or parameters given");
    UK_CHECK(roof->n > 0 && roof->positions && roof->radii, UK_ERR_INPUT, "edem: the roof has no particles");
    UK_CHECK(params->material.young > 0, UK_ERR_INPUT,
             "roof.material.young: expected a positive Young's modulus in Pa, got %g", params->material.young);
    UK_CHECK(params->material.poisson > -1.0 && params->material.poisson < 0.5, UK_ERR_INPUT,
             "roof.material.poisson: expected -1 < nu < 0.5, got %g", params->material.poisson);
    UK_CHECK(params->material.thickness >= 0, UK_ERR_INPUT,
             "roof.material.thickness: expected a length >= 0 in m, got %g", params->material.thickness);
    UK_CHECK(params->density > 0, UK_ERR_INPUT, "roof.density: expected a positive density in kg/m^3, got %g",
             params->density);
    UK_CHECK(params->friction >= 0, UK_ERR_INPUT, "roof.friction: expected >= 0, got %g", params->friction);
    UK_CHECK(params->damping_ratio >= 0 && params->contact_damping_ratio >= 0, UK_ERR_INPUT,
             "roof.damping_ratio: expected >= 0");
    UK_CHECK(params->n_walls >= 0 && params->n_walls <= UK_EDEM_MAX_WALLS, UK_ERR_INPUT,
             "edem: at most %d walls, got %d", UK_EDEM_MAX_WALLS, params->n_walls);

    const size_t n = roof->n;
    UK_CHECK_GOTO((s = calloc(1, sizeof *s)) != NULL, UK_ERR_NOMEM, "edem: out of memory");
    s->n = n;
    ALLOC(s->x, 3 * n); ALLOC(s->v, 3 * n); ALLOC(s->phi, 3 * n); ALLOC(s->w, 3 * n);
    ALLOC(s->f, 3 * n); ALLOC(s->t, 3 * n); ALLOC(s->f_load, 3 * n); ALLOC(s->x_build, 3 * n);
    ALLOC(s->r, n); ALLOC(s->m, n); ALLOC(s->inv_m, n); ALLOC(s->I, n); ALLOC(s->inv_I, n);
    ALLOC(s->area_bottom, n); ALLOC(s->fix, n);
    ALLOC(s->next, n); ALLOC(s->cell, 3 * n);
    s->n_hash = 16;
    while (s->n_hash < 2 * n) s->n_hash *= 2;
    ALLOC(s->head, s->n_hash);

    memcpy(s->x, roof->positions, 3 * n * sizeof(double));
    s->r_min = DBL_MAX;
    s->r_max = 0;
    for (size_t i = 0; i < n; i++) {
        const double r = roof->radii[i];
        UK_CHECK_GOTO(r > 0 && isfinite(r), UK_ERR_INPUT, "edem: particle %zu has radius %g m, expected > 0", i, r);
        for (int d = 0; d < 3; d++)
            UK_CHECK_GOTO(isfinite(s->x[3 * i + d]), UK_ERR_INPUT, "edem: particle %zu has a non-finite position", i);
        s->r[i] = r;
        s->m[i] = uk_roof_particle_mass(params->density, r);
        s->I[i] = uk_roof_particle_inertia(params->density, r);
        s->inv_m[i] = 1.0 / s->m[i];
        s->inv_I[i] = 1.0 / s->I[i];
        if (r < s->r_min) s->r_min = r;
        if (r > s->r_max) s->r_max = r;
    }

    /* ---- pore springs: every pair whose gap is at most bond_gap ---- */
    const double gap = params->bond_gap > 0 ? params->bond_gap : 0.1 * s->r_min;
    UK_CALL_GOTO(uk_edem_impl_find_bonds(s, gap));

    /* ---- columns: chains of vertical bonds ---- */
    ALLOC(col, n); ALLOC(up, n); ALLOC(down, n);
    for (size_t i = 0; i < n; i++) up[i] = down[i] = -1;
    for (size_t b = 0; b < s->n_bonds; b++) {
        const uk_edem_bond_t *bd = &s->bonds[b];
        const double dz = s->x[3 * bd->b + 2] - s->x[3 * bd->a + 2];
        if (fabs(dz) < 0.9 * bd->d0) continue;
        const int64_t lo = dz > 0 ? bd->a : bd->b, hi = dz > 0 ? bd->b : bd->a;
        up[lo] = hi;
        down[hi] = lo;
    }
    for (size_t i = 0; i < n; i++) {
        int k = 0, nc = 1;
        for (int64_t j = down[i]; j >= 0 && k < (int)n; j = down[j]) k++;
        for (int64_t j = up[i]; j >= 0 && nc < (int)n; j = up[j]) nc++;
        col[i].k_col = k;
        col[i].n_col = nc + k;
    }

    /* ---- top particles: nothing above them within r/2 horizontally (the
     * bottom deck of a double-deck roof is not loaded by rain) ---- */
    ALLOC(top, n);
    uk_edem_impl_top_particles(s, top);

    /* ---- calibrate ---- */
    const double zeta = params->damping_ratio;
    double kn_inplane_max = 0;
    for (size_t b = 0; b < s->n_bonds; b++) {
        uk_edem_bond_t *bd = &s->bonds[b];
        const size_t i = (size_t)bd->a, j = (size_t)bd->b;
        const double L = bd->d0;
        const double dz = s->x[3 * j + 2] - s->x[3 * i + 2];
        if (fabs(dz) >= 0.9 * L) {
            calibrate_vertical(params, L, &bd->kn, &bd->ks, &bd->kb, &bd->kt);
        } else {
            double k1[4], k2[4];
            const int thin_i = params->material.thickness > 0 && !(roof->part && roof->part[i] == UK_PART_PONTOON);
            const int thin_j = params->material.thickness > 0 && !(roof->part && roof->part[j] == UK_PART_PONTOON);
            UK_CALL_GOTO(calibrate_inplane(params, col[i].n_col, L, thin_i, &k1[0], &k1[1], &k1[2], &k1[3]));
            UK_CALL_GOTO(calibrate_inplane(params, col[j].n_col, L, thin_j, &k2[0], &k2[1], &k2[2], &k2[3]));
            bd->kn = 0.5 * (k1[0] + k2[0]);
            bd->ks = 0.5 * (k1[1] + k2[1]);
            bd->kb = 0.5 * (k1[2] + k2[2]);
            bd->kt = 0.5 * (k1[3] + k2[3]);
            if (bd->kn > kn_inplane_max) kn_inplane_max = bd->kn;
        }
        const double me = s->m[i] * s->m[j] / (s->m[i] + s->m[j]);
        const double Ie = s->I[i] * s->I[j] / (s->I[i] + s->I[j]);
        bd->cn = 2.0 * zeta * sqrt(me * bd->kn);
        bd->cs = 2.0 * zeta * sqrt(me * bd->ks);
        bd->cb = 2.0 * zeta * sqrt(Ie * bd->kb);
        bd->ct = 2.0 * zeta * sqrt(Ie * bd->kt);
    }

    UK_CALL_GOTO(uk_edem_impl_bonds_pack(s));

    /* ---- element springs ---- */
    {
        const double nu = params->material.poisson;
        s->kn_c = params->contact_stiffness > 0 ? params->contact_stiffness
                  : kn_inplane_max > 0         ? kn_inplane_max
                                               : params->material.young * s->r_min;
        s->ks_c = s->kn_c * 2.0 * (1.0 - nu) / (2.0 - nu);
        s->zeta_c = params->contact_damping_ratio;
        s->mu = params->friction;
        s->skin = params->skin > 0 ? params->skin : 0.3 * s->r_min;
        s->cell_size = 2.0 * s->r_max + s->skin;
        const int per = params->max_contacts > 0 ? params->max_contacts : 8;
        s->cap_pairs = (size_t)per * n;
        ALLOC(s->pairs, s->cap_pairs);
        ALLOC(s->pairs_old, s->cap_pairs);
        ALLOC(s->pair_start, n + 1);
        ALLOC(s->pair_start_old, n + 1);
    }
    s->n_walls = params->n_walls;
    for (int k = 0; k < s->n_walls; k++) {
        s->walls[k] = params->walls[k];
        if (s->walls[k].type == UK_EDEM_WALL_PLANE) {
            const double nn = sqrt(uk_vec_dot(s->walls[k].normal, s->walls[k].normal));
            UK_CHECK_GOTO(nn > 0, UK_ERR_INPUT, "edem: wall %d has a zero normal", k);
            for (int d = 0; d < 3; d++) s->walls[k].normal[d] /= nn;
        } else {
            UK_CHECK_GOTO(s->walls[k].radius > 0, UK_ERR_INPUT, "edem: cylinder wall %d needs a radius > 0", k);
        }
    }
    ALLOC(s->wall_fs, 3 * n * (size_t)(s->n_walls > 0 ? s->n_walls : 1));
    ALLOC(s->wall_touch, n * (size_t)(s->n_walls > 0 ? s->n_walls : 1));
    ALLOC(s->walls_faced, n);
    ALLOC(s->wall_near, n);
    count_walls_faced(s);
    s->n_blocks = ((n > s->n_bonds ? n : s->n_bonds) + UK_EDEM_BLOCK - 1) / UK_EDEM_BLOCK;
    ALLOC(s->partial, 3 * s->n_blocks);

    /* ---- rim seal ---- */
    ALLOC(k_layer, n);
    for (size_t i = 0; i < n; i++) k_layer[i] = roof->layer ? roof->layer[i] : col[i].k_col;
    UK_CALL_GOTO(uk_edem_impl_seal_create(s, &params->seal, k_layer));

    /* ---- liquid stand-in and loads ---- */
    s->gravity = params->gravity;
    s->rho_liquid = params->liquid_density;
    s->level = params->liquid_level;
    s->linear_buoyancy = params->linear_buoyancy;
    s->mass_damping = params->mass_damping;
    s->break_strain = params->break_strain;
    s->break_force = params->break_force;
    {
        const double L0 = 2.0 * s->r_min;
        const double cell_area = params->lattice == UK_LATTICE_HEX ? 0.5 * sqrt(3.0) * L0 * L0 : L0 * L0;
        size_t n_bottom = 0, n_top = 0;
        for (size_t i = 0; i < n; i++) {
            const int bottom = roof->layer ? roof->layer[i] == 0 : down[i] < 0;
            if (bottom) n_bottom++;
            if (top[i]) n_top++;
        }
        for (size_t i = 0; i < n; i++) {
            const int bottom = roof->layer ? roof->layer[i] == 0 : down[i] < 0;
            if (params->bottom_area) s->area_bottom[i] = params->bottom_area[i];
            else if (bottom) s->area_bottom[i] = roof->footprint_area > 0 ? roof->footprint_area / (double)n_bottom : cell_area;
        }
        for (size_t l = 0; l < params->n_loads; l++) {
            const uk_load *ld = &params->loads[l];
            if (ld->type == UK_LOAD_UNIFORM) {
                for (size_t i = 0; i < n; i++) {
                    double a = 0;
                    if (params->top_area) a = params->top_area[i];
                    else if (top[i]) a = roof->footprint_area > 0 ? roof->footprint_area / (double)n_top : cell_area;
                    s->f_load[3 * i + 2] -= ld->pressure * a;
                }
            } else {
                size_t best = 0;
                double bd2 = DBL_MAX;
                for (size_t i = 0; i < n; i++) {
                    if (!top[i]) continue;
                    const double d2 = SQ(s->x[3 * i] - ld->x) + SQ(s->x[3 * i + 1] - ld->y);
                    if (d2 < bd2) { bd2 = d2; best = i; }
                }
                s->f_load[3 * best + 2] -= ld->force;
            }
        }
    }

    compute_dt(s, zeta > s->zeta_c ? zeta : s->zeta_c);
    s->need_rebuild = 1;
    UK_CALL_GOTO(uk_edem_impl_neighbours(s));
    *out = s;
    s = NULL;
cleanup:
    free(col);
    free(up);
    free(down);
    free(top);
    free(k_layer);
    uk_edem_destroy(&s);
    return status;
}

void uk_edem_destroy(uk_edem **sys)
{
    if (!sys || !*sys) return;
    uk_edem *s = *sys;
    free(s->x); free(s->v); free(s->phi); free(s->w);
    free(s->f); free(s->t); free(s->f_load); free(s->x_build);
    free(s->r); free(s->m); free(s->inv_m); free(s->I); free(s->inv_I);
    free(s->area_bottom); free(s->fix);
    free(s->bonds); free(s->adj_start); free(s->adj); free(s->adj_ref);
    free(s->bond_ia); free(s->bond_ib); free(s->bond_broken); free(s->bond_c); free(s->bond_fs);
    free(s->bond_type); free(s->bond_types); free(s->bond_rows);
    free(s->bond_f); free(s->bond_t);
    free(s->pairs); free(s->pairs_old); free(s->pair_start); free(s->pair_start_old);
    free(s->head); free(s->next); free(s->cell);
    free(s->wall_fs); free(s->wall_touch); free(s->walls_faced); free(s->wall_near); free(s->partial);
    uk_edem_impl_seal_free(s);
    free(s);
    *sys = NULL;
}

/* ---- queries ---- */

double uk_edem_critical_dt(const uk_edem *sys) { return sys->dt.dt_crit; }
void uk_edem_dt_report_get(const uk_edem *sys, uk_edem_dt_report *report) { *report = sys->dt; }

int uk_edem_fix(uk_edem *sys, size_t i, unsigned mask)
{
    UK_CHECK(i < sys->n, UK_ERR_INPUT, "edem: particle %zu out of range (n = %zu)", i, sys->n);
    sys->fix[i] = (uint8_t)(mask & UK_EDEM_FIX_ALL);
    for (int d = 0; d < 3; d++) {
        if (mask & (1u << d)) sys->v[3 * i + d] = 0;
        if (mask & (8u << d)) sys->w[3 * i + d] = 0;
    }
    return UK_OK;
}

void uk_edem_set_mass_damping(uk_edem *sys, double c)
{
    sys->mass_damping = c;
    sys->forces_valid = 0;
}

int uk_edem_set_velocity(uk_edem *sys, size_t i, const double v[3], const double w[3])
{
    UK_CHECK(i < sys->n, UK_ERR_INPUT, "edem: particle %zu out of range (n = %zu)", i, sys->n);
    for (int d = 0; d < 3; d++) {
        if (v && !(sys->fix[i] & (1u << d))) sys->v[3 * i + d] = v[d];
        if (w && !(sys->fix[i] & (8u << d))) sys->w[3 * i + d] = w[d];
    }
    sys->forces_valid = 0;
    return UK_OK;
}

int uk_edem_set_position(uk_edem *sys, size_t i, const double x[3])
{
    UK_CHECK(i < sys->n, UK_ERR_INPUT, "edem: particle %zu out of range (n = %zu)", i, sys->n);
    for (int d = 0; d < 3; d++) {
        UK_CHECK(isfinite(x[d]), UK_ERR_INPUT, "edem: particle %zu position must be finite", i);
        sys->x[3 * i + d] = x[d];
    }
    sys->wall_near[i] = 1; /* until the next neighbour build */
    sys->forces_valid = 0;
    sys->need_rebuild = 1;
    return UK_OK;
}

int uk_edem_add_point_force(uk_edem *sys, size_t i, const double f[3])
{
    UK_CHECK(i < sys->n, UK_ERR_INPUT, "edem: particle %zu out of range (n = %zu)", i, sys->n);
    for (int d = 0; d < 3; d++) sys->f_load[3 * i + d] += f[d];
    sys->forces_valid = 0;
    return UK_OK;
}

size_t uk_edem_count(const uk_edem *sys) { return sys->n; }
size_t uk_edem_bond_count(const uk_edem *sys) { return sys->n_bonds; }
size_t uk_edem_broken_count(const uk_edem *sys) { return sys->n_broken; }
size_t uk_edem_contact_count(const uk_edem *sys) { return sys->n_touching; }
double uk_edem_time(const uk_edem *sys) { return sys->time; }
const double *uk_edem_positions(const uk_edem *sys) { return sys->x; }
const double *uk_edem_velocities(const uk_edem *sys) { return sys->v; }
const double *uk_edem_rotations(const uk_edem *sys) { return sys->phi; }
const double *uk_edem_angular_velocities(const uk_edem *sys) { return sys->w; }
const double *uk_edem_masses(const uk_edem *sys) { return sys->m; }
const double *uk_edem_inertias(const uk_edem *sys) { return sys->I; }
const double *uk_edem_forces(const uk_edem *sys) { return sys->f; }

int uk_edem_bond(const uk_edem *sys, size_t i, size_t *a, size_t *b, double force[3], int *broken)
{
    UK_CHECK(i < sys->n_bonds, UK_ERR_INPUT, "edem: bond %zu out of range (%zu bonds)", i, sys->n_bonds);
    const uk_edem_bond_t *bd = &sys->bonds[i];
    if (a) *a = (size_t)bd->a;
    if (b) *b = (size_t)bd->b;
    if (force)
        for (int d = 0; d < 3; d++) force[d] = sys->bond_f[(size_t)d * sys->n_bonds + i];
    if (broken) *broken = sys->bond_broken[i];
    return UK_OK;
}

int uk_edem_bond_springs(const uk_edem *sys, size_t i, double *kn, double *ks, double *kb, double *kt)
{
    UK_CHECK(i < sys->n_bonds, UK_ERR_INPUT, "edem: bond %zu out of range (%zu bonds)", i, sys->n_bonds);
    const uk_edem_bond_t *bd = &sys->bonds[i];
    if (kn) *kn = bd->kn;
    if (ks) *ks = bd->ks;
    if (kb) *kb = bd->kb;
    if (kt) *kt = bd->kt;
    return UK_OK;
}

double uk_edem_bond_rest_length(const uk_edem *sys, size_t i) { return i < sys->n_bonds ? sys->bonds[i].d0 : 0.0; }

/* ---- momentum ---- */

void uk_edem_momentum(const uk_edem *s, double p[3], double l[3])
{
    for (int d = 0; d < 3; d++) p[d] = l[d] = 0;
    for (size_t i = 0; i < s->n; i++) {
        const double *x = s->x + 3 * i, *v = s->v + 3 * i, *w = s->w + 3 * i;
        const double m = s->m[i];
        for (int d = 0; d < 3; d++) p[d] += m * v[d];
        l[0] += m * (x[1] * v[2] - x[2] * v[1]) + s->I[i] * w[0];
        l[1] += m * (x[2] * v[0] - x[0] * v[2]) + s->I[i] * w[1];
        l[2] += m * (x[0] * v[1] - x[1] * v[0]) + s->I[i] * w[2];
    }
}
