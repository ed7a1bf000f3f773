/* uk_edem — the rim seal between the roof's rim particles and the tank wall
 * (docs/theory.md, "Rim seal"): which particles are on the rim, their share
 * of the rim length and springs, the seal forces and energy.  Creation
 * allocates; the forces allocate nothing. */
#include "uk_edem_impl.h"

#include <math.h>
#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif
#include <stdlib.h>
#include <string.h>

#include "uk_error.h"
#include "uk_vec.h"

/* A rim particle while sorting: the side it seals against (disk: 0; box:
 * +x, -x, +y, -y = 0..3), its layer and its coordinate along the rim (disk:
 * the angle, rad; box: the coordinate along the side, m). */
typedef struct {
    int32_t i;
    int side, layer;
    double t;
} rim_site;

static int site_cmp(const void *pa, const void *pb)
{
    const rim_site *a = pa, *b = pb;
    if (a->side != b->side) return a->side < b->side ? -1 : 1;
    if (a->layer != b->layer) return a->layer < b->layer ? -1 : 1;
    if (a->t != b->t) return a->t < b->t ? -1 : 1;
    return a->i < b->i ? -1 : a->i > b->i;
}

/* Shares of the rim length (m) of sites[lo, hi), one side and one layer,
 * sorted along the rim: the part of the rim line nearer to each particle
 * than to its neighbours (disk: by angle, closed; box: along the side,
 * from -h to +h). */
static void shares_run(const rim_site *sites, size_t lo, size_t hi, int disk, double radius, double h, double *share)
{
    const size_t m = hi - lo;
    for (size_t k = lo; k < hi; k++) {
        if (disk) {
            if (m == 1) {
                share[k] = 2.0 * M_PI * radius;
                continue;
            }
            const double prev = k > lo ? sites[k - 1].t : sites[hi - 1].t - 2.0 * M_PI;
            const double next = k + 1 < hi ? sites[k + 1].t : sites[lo].t + 2.0 * M_PI;
            share[k] = 0.5 * radius * (next - prev);
        } else {
            const double b0 = k > lo ? 0.5 * (sites[k - 1].t + sites[k].t) : -h;
            const double b1 = k + 1 < hi ? 0.5 * (sites[k].t + sites[k + 1].t) : h;
            share[k] = b1 - b0;
        }
    }
}

int uk_edem_impl_seal_create(uk_edem *s, const uk_edem_seal *seal, const int *k_layer)
{
    int status = UK_OK;
    rim_site *sites = NULL;
    double *share = NULL;
    const size_t n = s->n;
    UK_CHECK((s->seal_of = malloc(n * sizeof *s->seal_of)) != NULL && (s->seal_f = calloc(3 * n, sizeof *s->seal_f)) != NULL,
             UK_ERR_NOMEM, "edem: out of memory");
    for (size_t i = 0; i < n; i++) s->seal_of[i] = -1;
    if (!seal || seal->shape == UK_EDEM_SEAL_NONE) return UK_OK;
    const int disk = seal->shape == UK_EDEM_SEAL_DISK;
    UK_CHECK(seal->shape == UK_EDEM_SEAL_DISK || seal->shape == UK_EDEM_SEAL_BOX, UK_ERR_INPUT,
             "edem: unknown seal shape %d", (int)seal->shape);
    UK_CHECK(isfinite(seal->stiffness) && seal->stiffness > 0.0, UK_ERR_INPUT,
             "roof.seal.stiffness: expected a positive stiffness in N/m^2 (per metre of rim), got %g", seal->stiffness);
    UK_CHECK(isfinite(seal->damping) && seal->damping >= 0.0, UK_ERR_INPUT,
             "roof.seal.damping: expected a non-negative damping in N s/m^2 (per metre of rim), got %g", seal->damping);
    UK_CHECK(isfinite(seal->friction) && seal->friction >= 0.0, UK_ERR_INPUT,
             "roof.seal.friction: expected a non-negative Coulomb coefficient, got %g", seal->friction);
    if (disk)
        UK_CHECK(seal->radius > 0.0 && isfinite(seal->radius), UK_ERR_INPUT,
                 "edem: the seal's roof radius must be > 0 m, got %g", seal->radius);
    else
        UK_CHECK(seal->hx > 0.0 && seal->hy > 0.0 && isfinite(seal->hx) && isfinite(seal->hy), UK_ERR_INPUT,
                 "edem: the seal's roof half sizes must be > 0 m, got %g x %g", seal->hx, seal->hy);

    /* the rim: particles whose sphere reaches within one lattice spacing 2r of the edge */
    UK_CHECK_GOTO((sites = malloc(n * sizeof *sites)) != NULL, UK_ERR_NOMEM, "edem: out of memory");
    size_t m = 0;
    for (size_t i = 0; i < n; i++) {
        const double *x = s->x + 3 * i, r = s->r[i], tol = 1e-9 * r;
        rim_site st = {(int32_t)i, 0, k_layer[i], 0.0};
        if (disk) {
            const double rho = hypot(x[0], x[1]);
            if (!(rho > 1e-9 * seal->radius) || seal->radius - (rho + r) >= 2.0 * r - tol) continue;
            st.t = atan2(x[1], x[0]);
        } else {
            const double dx = seal->hx - (fabs(x[0]) + r), dy = seal->hy - (fabs(x[1]) + r);
            if (fmin(dx, dy) >= 2.0 * r - tol) continue;
            if (dx <= dy + tol) {
                st.side = x[0] >= 0.0 ? 0 : 1;
                st.t = x[1];
            } else {
                st.side = x[1] >= 0.0 ? 2 : 3;
                st.t = x[0];
            }
        }
        sites[m++] = st;
    }
    UK_CHECK_GOTO(m > 0, UK_ERR_INPUT,
                  "roof.seal: no particle lies within one lattice spacing of the roof edge (%s), so nothing carries the seal",
                  disk ? "a disk about the tank axis" : "a rectangle about the tank centre");
    qsort(sites, m, sizeof *sites, site_cmp);

    UK_CHECK_GOTO((share = malloc(m * sizeof *share)) != NULL, UK_ERR_NOMEM, "edem: out of memory");
    /* per side: the shares of each layer, then shared out over its layers */
    int layers_max = 0;
    for (size_t lo = 0; lo < m;) {
        size_t end = lo;
        int n_layers = 0;
        while (end < m && sites[end].side == sites[lo].side) {
            size_t hi = end;
            while (hi < m && sites[hi].side == sites[end].side && sites[hi].layer == sites[end].layer) hi++;
            const double h = sites[end].side < 2 ? seal->hy : seal->hx;
            shares_run(sites, end, hi, disk, seal->radius, h, share);
            n_layers++;
            end = hi;
        }
        for (size_t k = lo; k < end; k++) share[k] /= (double)n_layers;
        if (n_layers > layers_max) layers_max = n_layers;
        lo = end;
    }

    s->seal_disk = disk;
    s->seal_mu = seal->friction;
    s->seal_layers = layers_max;
    s->n_seal = m;
    UK_CHECK_GOTO((s->seal_particle = malloc(m * sizeof *s->seal_particle)) != NULL &&
                      (s->seal_k = malloc(m * sizeof *s->seal_k)) != NULL &&
                      (s->seal_c = malloc(m * sizeof *s->seal_c)) != NULL &&
                      (s->seal_share = malloc(m * sizeof *s->seal_share)) != NULL &&
                      (s->seal_dir = calloc(3 * m, sizeof *s->seal_dir)) != NULL &&
                      (s->seal_rest = malloc(m * sizeof *s->seal_rest)) != NULL &&
                      (s->seal_fs = calloc(3 * m, sizeof *s->seal_fs)) != NULL,
                  UK_ERR_NOMEM, "edem: out of memory");
    for (size_t q = 0; q < m; q++) {
        const size_t i = (size_t)sites[q].i;
        s->seal_particle[q] = sites[q].i;
        s->seal_of[i] = (int32_t)q;
        s->seal_share[q] = share[q];
        s->seal_k[q] = seal->stiffness * share[q];
        s->seal_c[q] = seal->damping * share[q];
        if (!disk) {
            const int side = sites[q].side;
            s->seal_dir[3 * q + (side < 2 ? 0 : 1)] = side % 2 == 0 ? 1.0 : -1.0;
        }
    }
    uk_edem_seal_attach(s);
cleanup:
    free(sites);
    free(share);
    return status;
}

void uk_edem_impl_seal_free(uk_edem *s)
{
    free(s->seal_of);
    free(s->seal_f);
    free(s->seal_particle);
    free(s->seal_k);
    free(s->seal_c);
    free(s->seal_share);
    free(s->seal_dir);
    free(s->seal_rest);
    free(s->seal_fs);
}

/* Outward unit normal e of seal q at the particle's position and its
 * displacement u (m) outwards from the rest position; 0 when the normal is
 * undefined (a disk rim particle on the axis). */
static int seal_frame(const uk_edem *s, size_t q, const double *x, double e[3], double *u)
{
    if (s->seal_disk) {
        const double rho = hypot(x[0], x[1]);
        if (!(rho > 0.0)) return 0;
        e[0] = x[0] / rho;
        e[1] = x[1] / rho;
        e[2] = 0.0;
        *u = rho - s->seal_rest[q];
    } else {
        memcpy(e, s->seal_dir + 3 * q, 3 * sizeof *e);
        *u = uk_vec_dot(x, e) - s->seal_rest[q];
    }
    return 1;
}

void uk_edem_seal_detach(uk_edem *s)
{
    s->seal_detached = 1;
    memset(s->seal_f, 0, 3 * s->n * sizeof *s->seal_f);
    s->forces_valid = 0;
}

void uk_edem_seal_attach(uk_edem *s)
{
    for (size_t q = 0; q < s->n_seal; q++) {
        const double *x = s->x + 3 * s->seal_particle[q];
        s->seal_rest[q] = s->seal_disk ? hypot(x[0], x[1]) : uk_vec_dot(x, s->seal_dir + 3 * q);
        s->seal_fs[3 * q] = s->seal_fs[3 * q + 1] = s->seal_fs[3 * q + 2] = 0.0;
    }
    s->seal_detached = 0;
    s->forces_valid = 0;
}

void uk_edem_impl_seal_forces(uk_edem *s, double dt, double *power, double *slip)
{
    double net[3] = {0, 0, 0}, fmax2 = 0.0;
    const size_t n_seal = s->seal_detached ? 0 : s->n_seal;
    for (size_t q = 0; q < n_seal; q++) {
        const size_t i = (size_t)s->seal_particle[q];
        const double *x = s->x + 3 * i, *v = s->v + 3 * i;
        const double k = s->seal_k[q], c = s->seal_c[q];
        double *fs = s->seal_fs + 3 * q, *F = s->seal_f + 3 * i;
        double e[3], u;
        if (!seal_frame(s, q, x, e, &u)) {
            F[0] = F[1] = F[2] = 0.0;
            continue;
        }
        const double vn = uk_vec_dot(v, e);
        double vt[3];
        for (int d = 0; d < 3; d++) vt[d] = v[d] - vn * e[d];
        /* along the wall normal: spring towards the rest position and dashpot */
        const double fn = -k * u - c * vn;
        *power += c * vn * vn;
        /* along the wall: stick spring of the same stiffness, Coulomb slider */
        uk_edem_impl_shear_update(fs, e, vt, k, dt);
        const double fs2 = uk_vec_dot(fs, fs), lim = s->seal_mu * fabs(fn);
        if (fs2 > lim * lim) {
            const double sc = lim / sqrt(fs2);
            *slip += 0.5 * fs2 * (1.0 - sc * sc) / k;
            for (int d = 0; d < 3; d++) fs[d] *= sc;
        }
        for (int d = 0; d < 3; d++) {
            F[d] = fn * e[d] + fs[d];
            s->f[3 * i + d] += F[d];
            net[d] += F[d];
        }
        const double f2 = uk_vec_dot(F, F);
        if (f2 > fmax2) fmax2 = f2;
    }
    s->contacts.seal_net = sqrt(uk_vec_dot(net, net));
    s->contacts.seal_max = sqrt(fmax2);
}

double uk_edem_impl_seal_energy(const uk_edem *s)
{
    double e_sum = 0.0;
    for (size_t q = 0; !s->seal_detached && q < s->n_seal; q++) {
        const double *x = s->x + 3 * s->seal_particle[q], *fs = s->seal_fs + 3 * q;
        double e[3], u;
        if (!seal_frame(s, q, x, e, &u)) continue;
        e_sum += 0.5 * s->seal_k[q] * u * u + 0.5 * uk_vec_dot(fs, fs) / s->seal_k[q];
    }
    return e_sum;
}

/* ---- queries ---- */

void uk_edem_seal_info(const uk_edem *s, uk_edem_seal_report *out)
{
    memset(out, 0, sizeof *out);
    out->particles = s->n_seal;
    out->layers = s->seal_layers;
    for (size_t q = 0; q < s->n_seal; q++) {
        out->length += s->seal_share[q];
        if (q == 0 || s->seal_k[q] < out->k_min) out->k_min = s->seal_k[q];
        if (q == 0 || s->seal_k[q] > out->k_max) out->k_max = s->seal_k[q];
        if (q == 0 || s->seal_c[q] < out->c_min) out->c_min = s->seal_c[q];
        if (q == 0 || s->seal_c[q] > out->c_max) out->c_max = s->seal_c[q];
    }
}

const double *uk_edem_seal_forces(const uk_edem *s) { return s->seal_f; }

void uk_edem_seal_springs(const uk_edem *s, size_t i, double *k, double *c)
{
    const int32_t q = i < s->n ? s->seal_of[i] : -1;
    if (k) *k = q >= 0 ? s->seal_k[q] : 0.0;
    if (c) *c = q >= 0 ? s->seal_c[q] : 0.0;
}

void uk_edem_contacts_get(const uk_edem *s, uk_edem_contacts *out) { *out = s->contacts; }

int uk_edem_contacts_reset(uk_edem *s)
{
    UK_CHECK(s, UK_ERR_INPUT, "edem: no system given");
    UK_CALL(uk_edem_refresh_forces(s)); /* the contacts made so far: not events */
    memset(&s->contacts, 0, sizeof s->contacts);
    s->contacts_t0 = s->time;
    s->forces_valid = 0; /* evaluate this state again, now counted */
    return uk_edem_refresh_forces(s);
}
