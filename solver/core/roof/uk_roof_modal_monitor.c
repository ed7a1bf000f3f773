/* uk_roof_modal — the linear roof's validity monitor and its seal forces at
 * the records (docs/theory.md, "The linear roof": validity monitor). */
#include "uk_roof_modal_impl.h"

#include <math.h>

#include "uk_vec.h"

/* Clearance (m) of particle p from wall w: > 0 while it does not touch. */
static double clearance(const uk_edem_wall *w, const double *x, double radius)
{
    if (w->type == UK_EDEM_WALL_PLANE) {
        const double d[3] = {x[0] - w->point[0], x[1] - w->point[1], x[2] - w->point[2]};
        return uk_vec_dot(d, w->normal) - radius;
    }
    return w->radius - hypot(x[0], x[1]) - radius;
}

double uk_roof_modal_impl_bond_extension(const modal_roof *r, size_t k, double *packed_length)
{
    size_t a = 0, b = 0;
    uk_edem_bond(r->sys, k, &a, &b, NULL, NULL);
    double d[3], du[3];
    for (int q = 0; q < 3; q++) {
        d[q] = r->xp[3 * b + q] - r->xp[3 * a + q];
        du[q] = (r->x[3 * b + q] - r->xp[3 * b + q]) - (r->x[3 * a + q] - r->xp[3 * a + q]);
    }
    *packed_length = sqrt(uk_vec_dot(d, d));
    return uk_vec_dot(d, du) / *packed_length;
}

static void violation(modal_roof *r, size_t p, const char *what, double value, double limit)
{
    if (!r->val.held) return;
    r->val.held = 0;
    r->val.t = r->time;
    r->val.particle = p;
    r->val.what = what;
    r->val.value = value;
    r->val.limit = limit;
}

/* The validity monitor at the recovered state (x, rot). */
void uk_roof_modal_impl_monitor(modal_roof *r)
{
    uk_roof_validity *v = &r->val;
    v->records++;
    int nw = 0;
    const uk_edem_wall *walls = uk_edem_walls(r->sys, &nw);
    size_t touching = 0, most = 0;
    double tilt[3] = {0, 0, 0}, mass = 0.0, most_rot = -1.0;
    for (size_t p = 0; p < r->np; p++) {
        const double *x = &r->x[3 * p];
        int touch = 0;
        for (int w = 0; w < nw; w++) {
            const double c = clearance(&walls[w], x, r->radius[p]);
            v->gap_min = fmin(v->gap_min, c);
            if (c <= 0.0) {
                touch = 1;
                if (v->gap_closed_t < 0.0) v->gap_closed_t = r->time;
                violation(r, p, "rim gap closed (a particle touches a wall)", c, 0.0);
            }
        }
        touching += (size_t)touch;
        /* the rotation from rest (the static balance's own, a single deck's
         * sag at its pontoon, is the reference state) */
        double dr[3];
        for (int d = 0; d < 3; d++) {
            dr[d] = r->rot[3 * p + d] - r->us[6 * p + 3 + d];
            tilt[d] += r->m[p] * dr[d];
        }
        mass += r->m[p];
        const double rot = sqrt(uk_vec_dot(dr, dr));
        if (rot > most_rot) most_rot = rot, most = p;
    }
    /* the roof's turn as a whole (the mass-weighted mean rotation): its
     * linear kinematics err by about half of it at the rim.  A particle's own
     * rocking about it moves the particle by r theta^2 / 2 only; large local
     * deformation shows in the bond strains below. */
    const double turn = sqrt(uk_vec_dot(tilt, tilt)) / mass;
    v->rotation_max = fmax(v->rotation_max, turn);
    if (turn > r->opt.rotation_limit) violation(r, most, "roof rotation", turn, r->opt.rotation_limit);
    const size_t nb = uk_edem_bond_count(r->sys);
    for (size_t k = 0; k < nb; k++) {
        /* the strain the linear model carries (its bond forces' own): from
         * the rest length to the packed length plus the linear extension */
        size_t a = 0, b = 0;
        uk_edem_bond(r->sys, k, &a, &b, NULL, NULL);
        const double d0 = uk_edem_bond_rest_length(r->sys, k);
        double packed = 0.0;
        const double ext = uk_roof_modal_impl_bond_extension(r, k, &packed);
        const double strain = fabs(packed + ext - d0) / d0;
        v->strain_max = fmax(v->strain_max, strain);
        if (strain > r->opt.strain_limit) violation(r, a, "bond strain", strain, r->opt.strain_limit);
    }
    r->con.wall_touching = touching;
    if (touching > r->con.wall_touching_peak) r->con.wall_touching_peak = touching;
    r->con.wall_events = r->con.wall_touching_peak; /* no contact events without contacts: the most particles at a wall */
}

/* The seal's radial forces at the recovered state, relative to rest. */
void uk_roof_modal_impl_seal_tally(modal_roof *r)
{
    if (!r->con.seal) return;
    double net[3] = {0, 0, 0}, fmax2 = 0.0;
    for (size_t p = 0; p < r->np; p++) {
        double k = 0.0;
        uk_edem_seal_springs(r->sys, p, &k, NULL);
        const double *e = &r->seal_e[3 * p];
        if (k <= 0.0) continue;
        double u = 0.0;
        for (int d = 0; d < 3; d++) u += e[d] * (r->x[3 * p + d] - r->xp[3 * p + d] - r->us[6 * p + d]);
        for (int d = 0; d < 3; d++) net[d] -= k * u * e[d];
        fmax2 = fmax(fmax2, k * k * u * u);
    }
    r->con.seal_net = sqrt(uk_vec_dot(net, net));
    r->con.seal_max = sqrt(fmax2);
    if (r->con.seal_net > r->con.seal_net_peak) r->con.seal_net_peak = r->con.seal_net, r->con.seal_net_peak_t = r->time;
    if (r->con.seal_max > r->con.seal_max_peak) r->con.seal_max_peak = r->con.seal_max, r->con.seal_max_peak_t = r->time;
}

