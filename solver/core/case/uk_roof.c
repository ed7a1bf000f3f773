/* uk_roof — the packed roof's particle data (the packing itself is the mesher's: mesher/lib/uk_roof_pack.c). */
#include "uk_roof.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "uk_error.h"

int uk_roof_create(size_t n, uk_roof **out)
{
    int status = UK_OK;
    uk_roof *r = NULL;
    UK_CHECK(out != NULL, UK_ERR_INPUT, "uk_roof_create: no output pointer");
    *out = NULL;
    UK_CHECK_GOTO(r = calloc(1, sizeof *r), UK_ERR_NOMEM, "out of memory allocating a roof");
    size_t m = n > 0 ? n : 1; /* never malloc(0): a valid empty roof still owns arrays */
    UK_CHECK_GOTO(r->positions = calloc(3 * m, sizeof *r->positions), UK_ERR_NOMEM,
                  "out of memory allocating %zu roof particles", n);
    UK_CHECK_GOTO(r->radii = calloc(m, sizeof *r->radii), UK_ERR_NOMEM,
                  "out of memory allocating %zu roof particles", n);
    UK_CHECK_GOTO(r->layer = calloc(m, sizeof *r->layer), UK_ERR_NOMEM,
                  "out of memory allocating %zu roof particles", n);
    UK_CHECK_GOTO(r->part = calloc(m, sizeof *r->part), UK_ERR_NOMEM,
                  "out of memory allocating %zu roof particles", n);
    r->n = n;
    *out = r;
    r = NULL;
cleanup:
    uk_roof_destroy(&r);
    return status;
}

void uk_roof_destroy(uk_roof **roof)
{
    if (!roof || !*roof) return;
    uk_roof *r = *roof;
    free(r->positions);
    free(r->radii);
    free(r->layer);
    free(r->part);
    free(r);
    *roof = NULL;
}

size_t uk_roof_count_layer(const uk_roof *roof, int layer)
{
    size_t c = 0;
    if (!roof) return 0;
    for (size_t i = 0; i < roof->n; i++)
        if (roof->layer[i] == layer) c++;
    return c;
}

double uk_roof_particle_mass(double density, double radius)
{
    return 4.0 * M_PI * density * radius * radius * radius / 3.0;
}

double uk_roof_particle_inertia(double density, double radius)
{
    return 8.0 * M_PI * density * radius * radius * radius * radius * radius / 15.0;
}
