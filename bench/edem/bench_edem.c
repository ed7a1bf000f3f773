/* bench_edem — EDEM particle-steps per second for the seed roof (r = 0.02 m,
 * 3 layers, 1 m cylinder tank) and a 1e5-particle roof, on the hydrostatic
 * stand-in with gravity and walls.  Writes a Markdown table to the file given
 * as the first argument (default docs/performance-edem.md). */
#include <math.h>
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

int main(int argc, char **argv)
{
    const char *out = argc > 1 ? argv[1] : "docs/performance-edem.md";
    const bench_case cases[] = {
        {"seed roof (r = 0.02 m, 3 layers, 1 m tank)", 0.02, 0.5, 3, 10000},
        {"1e5-particle roof (r = 0.02 m, 3 layers, 8.2 m tank)", 0.02, 4.1, 3, 200},
    };
    FILE *f = fopen(out, "w");
    if (!f) {
        fprintf(stderr, "bench_edem: cannot write %s\n", out);
        return 1;
    }
    fprintf(f, "# EDEM performance\n\nWritten by `bench_edem` (bench/edem/). One thread; velocity Verlet with pore "
               "springs, element-spring candidates, cylinder wall and bottom, hydrostatic buoyancy, gravity; "
               "dt = 0.5 dt_crit. Steel-like springs (E = 2.06e11 Pa, nu = 0.3, solid layers), "
               "particle density 950 kg/m^3.\n\n");
    fprintf(f, "| case | particles | bonds | dt_crit (s) | steps | wall time (s) | particle-steps/s |\n");
    fprintf(f, "|---|---|---|---|---|---|---|\n");
    for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++) {
        uk_roof roof;
        memset(&roof, 0, sizeof roof);
        if (pack(&cases[c], 950.0, 1000.0, &roof) != UK_OK) return 1;
        uk_edem_params p;
        uk_edem_params_default(&p);
        p.density = 950.0;
        p.liquid_density = 1000.0;
        p.damping_ratio = 0.05;
        p.contact_damping_ratio = 0.2;
        p.n_walls = 2;
        p.walls[0].type = UK_EDEM_WALL_CYLINDER;
        p.walls[0].radius = cases[c].tank_radius;
        p.walls[1].type = UK_EDEM_WALL_PLANE;
        p.walls[1].point[2] = -0.5;
        p.walls[1].normal[2] = 1.0;
        uk_edem *s = NULL;
        if (uk_edem_create(&roof, &p, &s) != UK_OK) {
            fprintf(stderr, "bench_edem: %s\n", uk_error_message());
            return 1;
        }
        const double dt = 0.5 * uk_edem_critical_dt(s);
        const double a[3] = {0.00515 * 9.81, 0, 0};
        const double t0 = now();
        for (long it = 0; it < cases[c].steps; it++)
            if (uk_edem_step(s, dt, a, NULL) != UK_OK) {
                fprintf(stderr, "bench_edem: %s\n", uk_error_message());
                return 1;
            }
        const double el = now() - t0;
        const double rate = (double)roof.n * cases[c].steps / el;
        fprintf(f, "| %s | %zu | %zu | %.3g | %ld | %.2f | %.3g |\n", cases[c].name, roof.n, uk_edem_bond_count(s),
                uk_edem_critical_dt(s), cases[c].steps, el, rate);
        printf("%s: %zu particles, %zu bonds, dt_crit %.3g s, %.3g particle-steps/s\n", cases[c].name, roof.n,
               uk_edem_bond_count(s), uk_edem_critical_dt(s), rate);
        uk_edem_destroy(&s);
        free(roof.positions);
        free(roof.radii);
        free(roof.layer);
    }
    fprintf(f, "\nWith steel stiffness the seed roof's stability limit is far below the seed's step of 1e-5 s; "
               "dt_crit scales as 1/sqrt(E), so 1e-5 s is stable only for E below about "
               "2.06e11 (dt_crit/1e-5)^2 Pa. The coupling sub-cycles the roof inside a liquid step.\n");
    fclose(f);
    return 0;
}
