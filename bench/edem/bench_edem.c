/* bench_edem — EDEM particle-steps per second for the seed roof (r = 0.02 m,
 * 3 layers, 1 m cylinder tank) and a 1e5-particle roof, on the hydrostatic
 * stand-in with gravity and walls, at one or more thread counts.
 *
 *   bench_edem [out.md] [threads ...]
 *
 * writes a Markdown table to out.md (default docs/performance-edem.md), one
 * row per case and thread count (default: 1 and omp_get_max_threads() when
 * that is more), with a hash of the final state so that runs at different
 * thread counts (or before and after a change) can be compared. */
#include <math.h>
#include <omp.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "uk_edem.h"
#include "uk_error.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

typedef struct {
    const char *name;
    double r, tank_radius;
    int layers;
    long steps;
} bench_case;

static double now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

/* Square lattice disk of radius R - r, layers stacked at 2r, floating at its draft. */
static int pack(const bench_case *c, double rho_p, double rho_l, uk_roof *roof)
{
    const double L = 2 * c->r, Rr = c->tank_radius - c->r;
    const int m = (int)floor(Rr / L);
    size_t cap = (size_t)(2 * m + 1) * (size_t)(2 * m + 1) * (size_t)c->layers, n = 0;
    roof->positions = malloc(3 * cap * sizeof(double));
    roof->radii = malloc(cap * sizeof(double));
    roof->layer = malloc(cap * sizeof(int32_t));
    if (!roof->positions || !roof->radii || !roof->layer) return UK_ERR_NOMEM;
    const double area = M_PI * c->tank_radius * c->tank_radius;
    size_t per_layer = 0;
    for (int i = -m; i <= m; i++)
        for (int j = -m; j <= m; j++)
            if (hypot(i * L, j * L) <= Rr) per_layer++;
    const double mass = per_layer * c->layers * 4.0 * M_PI * rho_p * pow(c->r, 3) / 3.0;
    const double draft = mass / (rho_l * area);
    for (int k = 0; k < c->layers; k++)
        for (int i = -m; i <= m; i++)
            for (int j = -m; j <= m; j++) {
                if (hypot(i * L, j * L) > Rr) continue;
                roof->positions[3 * n] = i * L;
                roof->positions[3 * n + 1] = j * L;
                roof->positions[3 * n + 2] = -draft + c->r + k * L;
                roof->radii[n] = c->r;
                roof->layer[n] = k;
                n++;
            }
    roof->n = n;
    roof->n_layers = c->layers;
    roof->footprint_area = area;
    roof->draft = draft;
    roof->mass = mass;
    return UK_OK;
}

/* FNV-1a over the bytes of the final positions, velocities, rotations and
 * angular velocities. */
static uint64_t state_hash(const uk_edem *s)
{
    const double *arrays[4] = {uk_edem_positions(s), uk_edem_velocities(s), uk_edem_rotations(s),
                               uk_edem_angular_velocities(s)};
    const size_t n = uk_edem_count(s);
    uint64_t h = 1469598103934665603ull;
    for (int a = 0; a < 4; a++) {
        const unsigned char *p = (const unsigned char *)arrays[a];
        for (size_t k = 0; k < 3 * n * sizeof(double); k++) h = (h ^ p[k]) * 1099511628211ull;
    }
    return h;
}

/* One case at the given thread count: a row of the table into f, the final state's hash into *hash_out. */
static int run_case(FILE *f, const bench_case *c, int threads, uint64_t *hash_out)
{
    omp_set_num_threads(threads);
    uk_roof roof;
    memset(&roof, 0, sizeof roof);
    if (pack(c, 950.0, 1000.0, &roof) != UK_OK) return -1;
    uk_edem_params p;
    uk_edem_params_default(&p);
    p.density = 950.0;
    p.liquid_density = 1000.0;
    p.damping_ratio = 0.05;
    p.contact_damping_ratio = 0.2;
    p.n_walls = 2;
    p.walls[0].type = UK_EDEM_WALL_CYLINDER;
    p.walls[0].radius = c->tank_radius;
    p.walls[1].type = UK_EDEM_WALL_PLANE;
    p.walls[1].point[2] = -0.5;
    p.walls[1].normal[2] = 1.0;
    uk_edem *s = NULL;
    if (uk_edem_create(&roof, &p, &s) != UK_OK) {
        fprintf(stderr, "bench_edem: %s\n", uk_error_message());
        return -1;
    }
    const double dt = 0.5 * uk_edem_critical_dt(s);
    const double a[3] = {0.00515 * 9.81, 0, 0};
    const double t0 = now();
    for (long it = 0; it < c->steps; it++)
        if (uk_edem_step(s, dt, a, NULL) != UK_OK) {
            fprintf(stderr, "bench_edem: %s\n", uk_error_message());
            return -1;
        }
    const double el = now() - t0;
    const double rate = (double)roof.n * c->steps / el;
    *hash_out = state_hash(s);
    const unsigned long long hash = (unsigned long long)*hash_out;
    fprintf(f, "| %s | %zu | %zu | %.3g | %ld | %d | %.2f | %.3g | %016llx |\n", c->name, roof.n,
            uk_edem_bond_count(s), uk_edem_critical_dt(s), c->steps, threads, el, rate, hash);
    printf("%s: %zu particles, %zu bonds, dt_crit %.3g s, %d thread(s), %.3g particle-steps/s, state %016llx\n",
           c->name, roof.n, uk_edem_bond_count(s), uk_edem_critical_dt(s), threads, rate, hash);
    uk_edem_destroy(&s);
    free(roof.positions);
    free(roof.radii);
    free(roof.layer);
    return 0;
}

int main(int argc, char **argv)
{
    static const char usage[] = "usage: bench_edem [OUT.md] [THREADS ...]\n"
                                "  Times the EDEM step on the seed roof and a 1e5-particle roof at each thread count\n"
                                "  (default: 1 and OpenMP's maximum) and writes the table to OUT.md\n"
                                "  (default docs/performance-edem.md).\n";
    if (argc > 1 && (!strcmp(argv[1], "-h") || !strcmp(argv[1], "--help"))) {
        fputs(usage, stdout);
        return 0;
    }
    if (argc > 1 && argv[1][0] == '-') {
        fprintf(stderr, "bench_edem: unknown option '%s' (the first argument is the output file)\n%s", argv[1], usage);
        return 2;
    }
    const char *out = argc > 1 ? argv[1] : "docs/performance-edem.md";
    int threads[16], n_threads = 0;
    for (int a = 2; a < argc && n_threads < 16; a++) {
        char *end = NULL;
        const long t = strtol(argv[a], &end, 10);
        if (!end || *end || t < 1 || t > 1024) {
            fprintf(stderr, "bench_edem: expected a thread count >= 1, got '%s'\n%s", argv[a], usage);
            return 2;
        }
        threads[n_threads++] = (int)t;
    }
    if (n_threads == 0) {
        threads[n_threads++] = 1;
        if (omp_get_max_threads() > 1) threads[n_threads++] = omp_get_max_threads();
    }
    const bench_case cases[] = {
        {"seed roof (r = 0.02 m, 3 layers, 1 m tank)", 0.02, 0.5, 3, 10000},
        {"1e5-particle roof (r = 0.02 m, 3 layers, 8.2 m tank)", 0.02, 4.1, 3, 200},
    };
    FILE *f = fopen(out, "w");
    if (!f) {
        fprintf(stderr, "bench_edem: cannot write %s\n", out);
        return 1;
    }
    fprintf(f, "# EDEM performance\n\nWritten by `bench_edem` (bench/edem/) at the thread counts of the table "
               "(OpenMP); velocity Verlet with pore "
               "springs, element-spring candidates, cylinder wall and bottom, hydrostatic buoyancy, gravity; "
               "dt = 0.5 dt_crit. Steel-like springs (E = 2.06e11 Pa, nu = 0.3, solid layers), "
               "particle density 950 kg/m^3.\n\n");
    fprintf(f, "| case | particles | bonds | dt_crit (s) | steps | threads | wall time (s) | particle-steps/s | "
               "final state hash |\n");
    fprintf(f, "|---|---|---|---|---|---|---|---|---|\n");
    int same_all = 1;
    for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++) {
        uint64_t first = 0;
        for (int tc = 0; tc < n_threads; tc++) {
            uint64_t hash = 0;
            if (run_case(f, &cases[c], threads[tc], &hash) != 0) return 1;
            if (tc == 0) first = hash;
            else if (hash != first) same_all = 0;
        }
    }
    fprintf(f, "\nFinal state hash: FNV-1a of the positions, velocities, rotations and angular velocities after the "
               "last step; %s.\n",
            n_threads < 2 ? "one thread count only"
            : same_all    ? "the same at every thread count of each case (bit-identical results)"
                          : "NOT the same at every thread count");
    fprintf(f, "\nRoofs of fewer than UK_EDEM_PARALLEL_MIN particles (solver/core/roof/uk_edem_impl.h) run on the "
               "calling thread whatever the thread count: a step of such a roof takes tens of microseconds, not much more "
               "than starting and joining the threads of its three loops.\n");
    fprintf(f, "\nWith steel stiffness the seed roof's stability limit is far below the seed's step of 1e-5 s; "
               "dt_crit scales as 1/sqrt(E), so 1e-5 s is stable only for E below about "
               "2.06e11 (dt_crit/1e-5)^2 Pa. The coupling sub-cycles the roof inside a liquid step.\n");
    fclose(f);
    return 0;
}
