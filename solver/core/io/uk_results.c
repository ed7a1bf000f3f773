/* uk_results — the one table of results series (uk_results.h).  The names,
 * units and descriptions are stored in every results file: changing one
 * changes the format (docs/formats.md). */
#include "uk_results.h"

#include <string.h>

#include "uk_error.h"
#include "uk_velocity.h"

#define LIQUID (UK_RESULTS_RUN_LIQUID | UK_RESULTS_RUN_COUPLED)
#define ROOF (UK_RESULTS_RUN_COUPLED | UK_RESULTS_RUN_ROOF)
#define ALL (UK_RESULTS_RUN_LIQUID | UK_RESULTS_RUN_COUPLED | UK_RESULTS_RUN_ROOF)
#define N UK_RESULTS_DIM_N
#define P UK_RESULTS_DIM_P
#define B UK_RESULTS_DIM_B

static const uk_results_entry table[UK_RESULTS_ID_COUNT] = {
    [UK_RESULTS_ID_NODES] = {UK_RESULTS_NODES, 2, {N, 3}, "m", "boundary node positions", NULL, LIQUID},
    [UK_RESULTS_ID_PHI] = {UK_RESULTS_PHI, 1, {N}, "m^2/s", "velocity potential, tank frame", NULL, LIQUID},
    [UK_RESULTS_ID_Q] = {UK_RESULTS_Q, 1, {N}, "m/s", "normal derivative of phi, outward", NULL, LIQUID},
    [UK_RESULTS_ID_ETA] = {UK_RESULTS_ETA, 1, {N}, "m", "elevation above the still level", NULL, LIQUID},
    [UK_RESULTS_ID_PRESSURE_DYNAMIC] = {UK_RESULTS_PRESSURE_DYNAMIC, 1, {N}, "Pa",
                                        "dynamic pressure: gauge pressure + rho g z", NULL, LIQUID},
    [UK_RESULTS_ID_VELOCITY] = {UK_RESULTS_VELOCITY, 2, {N, 3}, "m/s", "liquid velocity, tank frame", NULL, LIQUID},
    [UK_RESULTS_ID_ENERGY] = {UK_RESULTS_ENERGY, 1, {3}, "J", "kinetic, potential, total energy",
                              "roof kinetic, potential (springs, gravity, buoyancy, loads), total", ALL},
    [UK_RESULTS_ID_VOLUME] = {UK_RESULTS_VOLUME, 0, {0}, "m^3", "liquid volume", NULL, LIQUID},
    [UK_RESULTS_ID_ACCELERATION] = {UK_RESULTS_ACCELERATION, 1, {3}, "m/s^2", "base acceleration", NULL, ALL},
    [UK_RESULTS_ID_ROOF_POSITIONS] = {UK_RESULTS_ROOF_POSITIONS, 2, {P, 3}, "m", "particle positions", NULL, ROOF},
    [UK_RESULTS_ID_ROOF_VELOCITIES] = {UK_RESULTS_ROOF_VELOCITIES, 2, {P, 3}, "m/s", "particle velocities", NULL,
                                       ROOF},
    [UK_RESULTS_ID_ROOF_ROTATIONS] = {UK_RESULTS_ROOF_ROTATIONS, 2, {P, 3}, "rad", "particle rotation vectors",
                                      NULL, ROOF},
    [UK_RESULTS_ID_ROOF_FORCES] = {UK_RESULTS_ROOF_FORCES, 2, {P, 3}, "N", "total force on each particle", NULL,
                                   ROOF},
    [UK_RESULTS_ID_BOND_FORCES] = {UK_RESULTS_BOND_FORCES, 1, {B}, "N", "pore-spring normal force, tension > 0",
                                   NULL, ROOF},
    [UK_RESULTS_ID_SEAL_FORCE] = {UK_RESULTS_SEAL_FORCE, 0, {0}, "N",
                                  "magnitude of the net rim-seal force on the roof (0 without a seal)", NULL, ROOF},
    [UK_RESULTS_ID_SEAL_FORCE_MAX] = {UK_RESULTS_SEAL_FORCE_MAX, 0, {0}, "N",
                                      "largest rim-seal force on one particle (0 without a seal)", NULL, ROOF},
    [UK_RESULTS_ID_WALL_CONTACTS] = {UK_RESULTS_WALL_CONTACTS, 0, {0}, "1",
                                     "particles touching a tank wall (side walls and bottom)", NULL, ROOF},
    [UK_RESULTS_ID_WALL_FORCE_MAX] = {UK_RESULTS_WALL_FORCE_MAX, 0, {0}, "N",
                                      "largest force of one particle-wall contact", NULL, ROOF},
    [UK_RESULTS_ID_ROOF_MONITOR] = {UK_RESULTS_ROOF_MONITOR, 1, {UK_MONITOR_COUNT}, "mixed",
                                    "the linear roof's validity monitor so far: held (1, 0 after a violation, -1 no "
                                    "monitor), first violation's time (s, -1 none), check (0 none, 1 rim gap closed, 2 "
                                    "bond strain, 3 roof rotation), particle, value, limit; smallest wall clearance (m), "
                                    "largest bond strain, largest roof rotation (rad)",
                                    NULL, ROOF},
};

const char *uk_results_monitor_what(int code)
{
    static const char *const what[] = {"none", "rim gap closed", "bond strain", "roof rotation"};
    return code >= 0 && code < (int)(sizeof what / sizeof *what) ? what[code] : "unknown";
}

const uk_results_entry *uk_results_find(const char *name)
{
    for (int i = 0; name && i < UK_RESULTS_ID_COUNT; i++)
        if (strcmp(table[i].name, name) == 0) return &table[i];
    return NULL;
}

int uk_results_series(uk_results_run run, size_t n_nodes, size_t n_particles, size_t n_bonds, uk_h5io_series *out,
                      size_t *n)
{
    UK_CHECK(n != NULL && out != NULL, UK_ERR_INPUT, "uk_results_series: no output");
    *n = 0;
    UK_CHECK(run == UK_RESULTS_RUN_LIQUID || run == UK_RESULTS_RUN_COUPLED || run == UK_RESULTS_RUN_ROOF,
             UK_ERR_INPUT, "uk_results_series: unknown kind of run %d", (int)run);
    for (int i = 0; i < UK_RESULTS_ID_COUNT; i++) {
        const uk_results_entry *e = &table[i];
        if (!(e->runs & run)) continue;
        uk_h5io_series *s = &out[*n];
        memset(s, 0, sizeof *s);
        s->name = e->name;
        s->rank = e->rank;
        for (int d = 0; d < e->rank; d++)
            s->dims[d] = e->dims[d] == N   ? n_nodes
                         : e->dims[d] == P ? n_particles
                         : e->dims[d] == B ? n_bonds
                                           : (size_t)e->dims[d];
        s->unit = e->unit;
        s->description = run == UK_RESULTS_RUN_ROOF && e->roof_description ? e->roof_description : e->description;
        (*n)++;
    }
    return UK_OK;
}

const char *uk_results_dim_meaning(int dim)
{
    switch (dim) {
    case N: return "N = mesh nodes";
    case P: return "P = roof particles";
    case B: return "B = pore springs of the roof";
    default: return "";
    }
}

void uk_results_nodes_from_eta(const uk_mesh *mesh, const double *eta, double *nodes)
{
    /* from the last node down, so that eta may be stored at the start of `nodes` */
    for (size_t i = mesh->n_nodes; i-- > 0;) {
        const double e = eta[i];
        nodes[3 * i] = mesh->nodes[3 * i];
        nodes[3 * i + 1] = mesh->nodes[3 * i + 1];
        nodes[3 * i + 2] = mesh->nodes[3 * i + 2] + e;
    }
}

static int has(const uk_h5io_reader *rd, const char *name)
{
    for (size_t i = 0; i < uk_h5io_reader_series_count(rd); i++)
        if (strcmp(uk_h5io_reader_series_name(rd, i), name) == 0) return 1;
    return 0;
}

int uk_results_has_nodes(const uk_h5io_reader *rd)
{
    return has(rd, UK_RESULTS_NODES) || has(rd, UK_RESULTS_ETA);
}

int uk_results_read_nodes(const uk_h5io_reader *rd, const uk_mesh *mesh, size_t k, double *nodes)
{
    const size_t n_nodes = mesh->n_nodes;
    if (has(rd, UK_RESULTS_NODES) || !has(rd, UK_RESULTS_ETA))
        return uk_h5io_reader_read(rd, UK_RESULTS_NODES, k, nodes, 3 * n_nodes); /* names the missing series */
    UK_CALL(uk_h5io_reader_read(rd, UK_RESULTS_ETA, k, nodes, n_nodes)); /* eta in nodes[0..N-1], expanded in place */
    uk_results_nodes_from_eta(mesh, nodes, nodes);
    return UK_OK;
}

void uk_results_velocity_from_fields(const uk_mesh *mesh, const double *phi, const double *q, double *vel,
                                     double *wsum)
{
    uk_velocity_nodal(mesh, NULL, phi, q, 1u << UK_TAG_SURFACE, vel, wsum);
}

int uk_results_has_velocity(const uk_h5io_reader *rd)
{
    return has(rd, UK_RESULTS_VELOCITY) || (has(rd, UK_RESULTS_PHI) && has(rd, UK_RESULTS_Q));
}

int uk_results_read_velocity(const uk_h5io_reader *rd, const uk_mesh *mesh, size_t k, double *vel, double *work)
{
    const size_t n_nodes = mesh->n_nodes;
    if (has(rd, UK_RESULTS_VELOCITY) || !has(rd, UK_RESULTS_PHI) || !has(rd, UK_RESULTS_Q))
        return uk_h5io_reader_read(rd, UK_RESULTS_VELOCITY, k, vel, 3 * n_nodes); /* names the missing series */
    double *phi = work, *q = work + n_nodes, *wsum = work + 2 * n_nodes;
    UK_CALL(uk_h5io_reader_read(rd, UK_RESULTS_PHI, k, phi, n_nodes));
    UK_CALL(uk_h5io_reader_read(rd, UK_RESULTS_Q, k, q, n_nodes));
    uk_results_velocity_from_fields(mesh, phi, q, vel, wsum);
    return UK_OK;
}

void uk_results_pressure_dynamic(size_t n, const double *nodes, const double *p, double rho, double g, double *p_dyn)
{
    for (size_t i = 0; i < n; i++) p_dyn[i] = p[i] + rho * g * nodes[3 * i + 2];
}

void uk_results_pressure_total(size_t n, const double *nodes, const double *p_dyn, double rho, double g, double *p)
{
    for (size_t i = 0; i < n; i++) p[i] = p_dyn[i] - rho * g * nodes[3 * i + 2];
}

int uk_results_has_pressure(const uk_h5io_reader *rd)
{
    return has(rd, UK_RESULTS_PRESSURE_DYNAMIC) || has(rd, UK_RESULTS_PRESSURE);
}

const char *uk_results_pressure_series(const uk_h5io_reader *rd)
{
    return has(rd, UK_RESULTS_PRESSURE_DYNAMIC) || !has(rd, UK_RESULTS_PRESSURE) ? UK_RESULTS_PRESSURE_DYNAMIC
                                                                                  : UK_RESULTS_PRESSURE;
}

int uk_results_read_pressure(const uk_h5io_reader *rd, const uk_mesh *mesh, size_t k, const double *nodes,
                             double rho, double g, int dynamic, double *out)
{
    const char *name = uk_results_pressure_series(rd);
    const size_t n = mesh->n_nodes;
    UK_CALL(uk_h5io_reader_read(rd, name, k, out, n)); /* names a missing series, refuses another count */
    const int stored_dynamic = strcmp(name, UK_RESULTS_PRESSURE_DYNAMIC) == 0;
    if (dynamic && !stored_dynamic) uk_results_pressure_dynamic(n, nodes, out, rho, g, out);
    if (!dynamic && stored_dynamic) uk_results_pressure_total(n, nodes, out, rho, g, out);
    return UK_OK;
}
