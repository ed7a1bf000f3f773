/* uk_gmsh — the gmsh adapter: the liquid's closed boundary as tagged triangles.
 *
 * The only file of ukiyane that includes gmshc.h.  gmsh is initialised and
 * finalised inside each uk_mesher_build call, without terminal output; every
 * gmsh error code becomes a UK_ERR_LIB message carrying gmsh's last error.
 *
 * Geometry (docs/geometries.md): z up, still level z = 0, bottom z = -depth.
 * Cylinder and box tanks are built with the OpenCASCADE kernel; a roof's
 * footprint is cut out of the top to the roof's draft.  Faces are classified
 * from the exact positions of their mesh nodes (planes z = 0, -draft, -depth;
 * vertical faces reaching the bottom are wall, the others roof edge).
 * .geo tanks name their faces with physical surface groups.
 *
 * After meshing: nodes closer than a small tolerance are merged (one closed
 * surface), then every triangle is oriented consistently by edge adjacency and
 * each connected component's sign is fixed by its enclosed volume, so that
 * (b-a)x(c-a) points out of the liquid.
 */
#include <gmshc.h>
#include <omp.h>

#include <errno.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "uk_error.h"
#include "uk_geo_check.h"
#include "uk_mesh_fit.h"
#include "uk_mesher.h"

#define UK_GMSH_PI 3.14159265358979323846

/* ---- gmsh error conversion ------------------------------------------------ */

/* Record a UK_ERR_LIB error naming the gmsh call that failed and gmsh's message. */
static int gmsh_fail(const char *what, int ierr)
{
    char *msg = NULL;
    int e2 = 0;
    gmshLoggerGetLastError(&msg, &e2);
    int code = UK_ERROR(UK_ERR_LIB, "gmsh: %s failed: %s", what,
                        (e2 == 0 && msg && *msg) ? msg : (ierr ? "unknown gmsh error" : "no detail"));
    if (msg) gmshFree(msg);
    return code;
}

/* Call a gmsh function whose last argument is &ierr; on failure go to cleanup. */
#define GM(what, ...)                                            \
    do {                                                         \
        int gm_ierr_ = 0;                                        \
        __VA_ARGS__;                                             \
        if (gm_ierr_) {                                          \
            status = gmsh_fail((what), gm_ierr_);                \
            goto cleanup;                                        \
        }                                                        \
    } while (0)
#define IERR (&gm_ierr_)

static double now_seconds(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* ---- shape parameters ------------------------------------------------------ */

/* Roof footprint half sizes from the scene alone (cylinder: radius in hx = hy). */
static void roof_footprint(const uk_scene *scene, double *hx, double *hy)
{
    const uk_tank_settings *t = &scene->tank;
    double gap = scene->roof.rim_gap;
    if (t->shape == UK_TANK_CYLINDER) {
        *hx = *hy = t->radius - gap;
    } else {
        *hx = 0.5 * t->length - gap;
        *hy = 0.5 * t->width - gap;
    }
}

typedef struct {
    int has_roof;    /* a roof is cut out of the top */
    int full_cover;  /* rim gap 0: the whole top is roof at z = -draft */
    double depth;    /* m */
    double draft;    /* m */
    double hx, hy;   /* m, footprint half sizes */
    double scale;    /* m, largest dimension, for tolerances */
} shape_info;

static int check_scene(const uk_scene *scene, const uk_roof *roof, double size_scale,
                       shape_info *info)
{
    const uk_tank_settings *t = &scene->tank;
    memset(info, 0, sizeof *info);
    UK_CHECK(size_scale > 0 && isfinite(size_scale), UK_ERR_INPUT,
             "mesher: size scale must be a positive number, got %g", size_scale);
    UK_CHECK(scene->mesh.size > 0 && isfinite(scene->mesh.size), UK_ERR_INPUT,
             "mesh.size: expected a positive length in m, got %g", scene->mesh.size);
    UK_CHECK(scene->mesh.surface_size >= 0 && isfinite(scene->mesh.surface_size), UK_ERR_INPUT,
             "mesh.surface_size: expected a positive length in m, got %g", scene->mesh.surface_size);
    if (t->shape == UK_TANK_GEO) {
        UK_CHECK(t->geo && *t->geo, UK_ERR_INPUT, "tank.geo: a geo tank needs a .geo file path");
        return UK_OK;
    }
    UK_CHECK(t->shape == UK_TANK_CYLINDER || t->shape == UK_TANK_BOX, UK_ERR_INPUT,
             "tank.shape: unknown shape %d, expected cylinder, box or geo", (int)t->shape);
    UK_CHECK(t->liquid_depth > 0 && isfinite(t->liquid_depth), UK_ERR_INPUT,
             "tank.liquid_depth: expected a positive length in m, got %g", t->liquid_depth);
    info->depth = t->liquid_depth;
    if (t->shape == UK_TANK_CYLINDER) {
        UK_CHECK(t->radius > 0 && isfinite(t->radius), UK_ERR_INPUT,
                 "tank.radius: expected a positive length in m, got %g", t->radius);
        info->scale = fmax(2 * t->radius, t->liquid_depth);
    } else {
        UK_CHECK(t->length > 0 && isfinite(t->length), UK_ERR_INPUT,
                 "tank.length: expected a positive length in m, got %g", t->length);
        UK_CHECK(t->width > 0 && isfinite(t->width), UK_ERR_INPUT,
                 "tank.width: expected a positive length in m, got %g", t->width);
        info->scale = fmax(fmax(t->length, t->width), t->liquid_depth);
    }
    if (roof) {
        double gap = scene->roof.rim_gap;
        UK_CHECK(roof->draft > 0 && roof->draft < t->liquid_depth, UK_ERR_INPUT,
                 "roof draft %g m must lie between 0 and tank.liquid_depth %g m (the roof would "
                 "float on nothing or touch the bottom)",
                 roof->draft, t->liquid_depth);
        UK_CHECK(gap >= 0 && isfinite(gap), UK_ERR_INPUT,
                 "roof.rim_gap: expected a length >= 0 in m, got %g", gap);
        roof_footprint(scene, &info->hx, &info->hy);
        UK_CHECK(info->hx > 0 && info->hy > 0, UK_ERR_INPUT,
                 "roof.rim_gap: %g m leaves no roof inside the tank", gap);
        info->has_roof = 1;
        info->draft = roof->draft;
        info->full_cover = gap <= 1e-9 * info->scale;
    }
    return UK_OK;
}

/* ---- node merging ---------------------------------------------------------- */

typedef struct {
    int64_t ix, iy, iz;
    int32_t node;
} cell_key;

static int cell_cmp(const void *pa, const void *pb)
{
    const cell_key *a = pa, *b = pb;
    if (a->ix != b->ix) return a->ix < b->ix ? -1 : 1;
    if (a->iy != b->iy) return a->iy < b->iy ? -1 : 1;
    if (a->iz != b->iz) return a->iz < b->iz ? -1 : 1;
    return (a->node > b->node) - (a->node < b->node);
}

static int32_t uf_find(int32_t *parent, int32_t i)
{
    while (parent[i] != i) {
        parent[i] = parent[parent[i]];
        i = parent[i];
    }
    return i;
}

/* First key >= (ix, iy, iz) in the sorted array. */
static size_t cell_lower(const cell_key *k, size_t n, int64_t ix, int64_t iy, int64_t iz)
{
    size_t lo = 0, hi = n;
    cell_key probe = {ix, iy, iz, INT32_MIN};
    while (lo < hi) {
        size_t mid = lo + (hi - lo) / 2;
        if (cell_cmp(k + mid, &probe) < 0) lo = mid + 1;
        else hi = mid;
    }
    return lo;
}

/* Union nodes closer than tol (m): grid cells of size tol, each node compared
 * with the nodes of its 27 neighbouring cells, found by binary search.
 * rep[i] receives the representative (smallest index) of node i. */
static int merge_nodes(const double *x, size_t n, double tol, int32_t *rep)
{
    int status = UK_OK;
    cell_key *k = NULL;
    double lo[3] = {INFINITY, INFINITY, INFINITY};
    for (size_t i = 0; i < n; ++i)
        for (int d = 0; d < 3; ++d) lo[d] = fmin(lo[d], x[3 * i + d]);
    UK_CHECK_GOTO(k = malloc((n ? n : 1) * sizeof *k), UK_ERR_NOMEM, "out of memory merging %zu nodes", n);
    for (size_t i = 0; i < n; ++i) {
        k[i].ix = (int64_t)floor((x[3 * i] - lo[0]) / tol);
        k[i].iy = (int64_t)floor((x[3 * i + 1] - lo[1]) / tol);
        k[i].iz = (int64_t)floor((x[3 * i + 2] - lo[2]) / tol);
        k[i].node = (int32_t)i;
        rep[i] = (int32_t)i;
    }
    qsort(k, n, sizeof *k, cell_cmp);
    for (size_t s = 0; s < n; ++s) {
        int32_t i = k[s].node;
        for (int dx = -1; dx <= 1; ++dx)
            for (int dy = -1; dy <= 1; ++dy)
                for (int dz = -1; dz <= 1; ++dz) {
                    int64_t cx = k[s].ix + dx, cy = k[s].iy + dy, cz = k[s].iz + dz;
                    for (size_t p = cell_lower(k, n, cx, cy, cz);
                         p < n && k[p].ix == cx && k[p].iy == cy && k[p].iz == cz; ++p) {
                        int32_t j = k[p].node;
                        if (j <= i) continue;
                        double d0 = x[3 * i] - x[3 * j], d1 = x[3 * i + 1] - x[3 * j + 1],
                               d2 = x[3 * i + 2] - x[3 * j + 2];
                        if (d0 * d0 + d1 * d1 + d2 * d2 <= tol * tol) {
                            int32_t a = uf_find(rep, i), b = uf_find(rep, j);
                            if (a != b) {
                                if (a < b) rep[b] = a;
                                else rep[a] = b;
                            }
                        }
                    }
                }
    }
    for (size_t i = 0; i < n; ++i) rep[i] = uf_find(rep, (int32_t)i);
cleanup:
    free(k);
    return status;
}

/* ---- orientation ----------------------------------------------------------- */

typedef struct {
    int32_t lo, hi, dir, slot; /* slot = 3 * triangle + local edge */
} edge_use;

static int edge_use_cmp(const void *pa, const void *pb)
{
    const edge_use *a = pa, *b = pb;
    if (a->lo != b->lo) return a->lo < b->lo ? -1 : 1;
    if (a->hi != b->hi) return a->hi < b->hi ? -1 : 1;
    return (a->slot > b->slot) - (a->slot < b->slot);
}

static double tri_volume6(const uk_mesh *m, size_t t)
{
    const double *a = m->nodes + 3 * (size_t)m->tris[3 * t];
    const double *b = m->nodes + 3 * (size_t)m->tris[3 * t + 1];
    const double *c = m->nodes + 3 * (size_t)m->tris[3 * t + 2];
    return a[0] * (b[1] * c[2] - b[2] * c[1]) + a[1] * (b[2] * c[0] - b[0] * c[2]) +
           a[2] * (b[0] * c[1] - b[1] * c[0]);
}

/* Orient each edge-connected component consistently (neighbours use their
 * shared edge in opposite directions), then flip a component whose enclosed
 * volume is negative.  Only edges shared by exactly two triangles connect. */
static int orient_mesh(uk_mesh *m)
{
    int status = UK_OK;
    size_t nt = m->n_tris, ne = 3 * nt;
    edge_use *e = NULL;
    int32_t *nb = NULL, *nbdir = NULL, *comp = NULL, *queue = NULL;
    signed char *sign = NULL;
    double *cvol = NULL;
    UK_CHECK_GOTO(e = malloc(ne * sizeof *e), UK_ERR_NOMEM, "out of memory orienting the mesh");
    UK_CHECK_GOTO(nb = malloc(ne * sizeof *nb), UK_ERR_NOMEM, "out of memory orienting the mesh");
    UK_CHECK_GOTO(nbdir = malloc(ne * sizeof *nbdir), UK_ERR_NOMEM, "out of memory orienting the mesh");
    UK_CHECK_GOTO(comp = malloc(nt * sizeof *comp), UK_ERR_NOMEM, "out of memory orienting the mesh");
    UK_CHECK_GOTO(queue = malloc(nt * sizeof *queue), UK_ERR_NOMEM, "out of memory orienting the mesh");
    UK_CHECK_GOTO(sign = malloc(nt), UK_ERR_NOMEM, "out of memory orienting the mesh");
    UK_CHECK_GOTO(cvol = calloc(nt, sizeof *cvol), UK_ERR_NOMEM, "out of memory orienting the mesh");
    for (size_t t = 0; t < nt; ++t)
        for (int k = 0; k < 3; ++k) {
            int32_t a = m->tris[3 * t + k], b = m->tris[3 * t + (k + 1) % 3];
            edge_use *u = e + 3 * t + k;
            u->lo = a < b ? a : b;
            u->hi = a < b ? b : a;
            u->dir = a < b ? 1 : -1;
            u->slot = (int32_t)(3 * t + k);
        }
    qsort(e, ne, sizeof *e, edge_use_cmp);
    for (size_t i = 0; i < ne; ++i) nb[i] = -1;
    for (size_t i = 0; i < ne;) {
        size_t j = i + 1;
        while (j < ne && e[j].lo == e[i].lo && e[j].hi == e[i].hi) ++j;
        if (j - i == 2) {
            /* nbdir: product of the two uses' directions (+1 = same direction). */
            nb[e[i].slot] = e[i + 1].slot / 3;
            nb[e[i + 1].slot] = e[i].slot / 3;
            nbdir[e[i].slot] = nbdir[e[i + 1].slot] = e[i].dir * e[i + 1].dir;
        }
        i = j;
    }
    for (size_t t = 0; t < nt; ++t) comp[t] = -1;
    int32_t nc = 0;
    for (size_t seed = 0; seed < nt; ++seed) {
        if (comp[seed] >= 0) continue;
        size_t head = 0, tail = 0;
        comp[seed] = nc;
        sign[seed] = 1;
        queue[tail++] = (int32_t)seed;
        while (head < tail) {
            int32_t t = queue[head++];
            cvol[nc] += sign[t] * tri_volume6(m, (size_t)t);
            for (int k = 0; k < 3; ++k) {
                int32_t s = nb[3 * t + k];
                if (s < 0) continue;
                /* want d_t * sign_t = -(d_s * sign_s)  =>  sign_s = -(d_t d_s) sign_t */
                signed char want = (signed char)(-nbdir[3 * t + k] * sign[t]);
                if (comp[s] < 0) {
                    comp[s] = nc;
                    sign[s] = want;
                    queue[tail++] = s;
                } else if (sign[s] != want) {
                    const double *x = m->nodes + 3 * (size_t)m->tris[3 * t];
                    UK_CHECK_GOTO(0, UK_ERR_INPUT,
                                  "mesher: the liquid boundary cannot be oriented (a one-sided "
                                  "surface near (%g, %g, %g)); check the geometry",
                                  x[0], x[1], x[2]);
                }
            }
        }
        ++nc;
    }
    for (size_t t = 0; t < nt; ++t) {
        int flip = (sign[t] * (cvol[comp[t]] < 0 ? -1 : 1)) < 0;
        if (flip) {
            int32_t tmp = m->tris[3 * t + 1];
            m->tris[3 * t + 1] = m->tris[3 * t + 2];
            m->tris[3 * t + 2] = tmp;
        }
    }
cleanup:
    free(e);
    free(nb);
    free(nbdir);
    free(comp);
    free(queue);
    free(sign);
    free(cvol);
    return status;
}

/* ---- gmsh model building --------------------------------------------------- */

static const char *const group_names[UK_TAG_COUNT] = {"wall", "bottom", "surface", "roof"};

/* Build the cylinder or box liquid (with the roof cut) in the OCC kernel. */
static int build_analytic(const uk_scene *scene, const shape_info *in)
{
    int status = UK_OK;
    const uk_tank_settings *t = &scene->tank;
    int *out = NULL, **map = NULL;
    size_t out_n = 0, *map_n = NULL, map_nn = 0;
    double top = in->full_cover ? -in->draft : 0.0; /* z of the liquid's top */
    double hgt = top + in->depth;
    int vol = 0, tool = 0;
    if (t->shape == UK_TANK_CYLINDER) {
        GM("adding the tank cylinder",
           vol = gmshModelOccAddCylinder(0, 0, -in->depth, 0, 0, hgt, t->radius, -1, 2 * UK_GMSH_PI, IERR));
    } else {
        GM("adding the tank box", vol = gmshModelOccAddBox(-0.5 * t->length, -0.5 * t->width, -in->depth,
                                                           t->length, t->width, hgt, -1, IERR));
    }
    if (in->has_roof && !in->full_cover) {
        /* The tool reaches from the roof bottom to well above the still level. */
        double th = in->draft + 0.5 * in->depth;
        if (t->shape == UK_TANK_CYLINDER) {
            GM("adding the roof footprint cylinder",
               tool = gmshModelOccAddCylinder(0, 0, -in->draft, 0, 0, th, in->hx, -1, 2 * UK_GMSH_PI, IERR));
        } else {
            GM("adding the roof footprint box",
               tool = gmshModelOccAddBox(-in->hx, -in->hy, -in->draft, 2 * in->hx, 2 * in->hy, th, -1,
                                         IERR));
        }
        int obj[2] = {3, vol}, tl[2] = {3, tool};
        GM("cutting the roof footprint out of the liquid",
           gmshModelOccCut(obj, 2, tl, 2, &out, &out_n, &map, &map_n, &map_nn, -1, 1, 1, IERR));
        UK_CHECK_GOTO(out_n == 2, UK_ERR_LIB,
                      "gmsh: cutting the roof footprint gave %zu volumes, expected one", out_n / 2);
    }
    GM("synchronising the OpenCASCADE model", gmshModelOccSynchronize(IERR));
cleanup:
    if (out) gmshFree(out);
    if (map) {
        for (size_t i = 0; i < map_nn; ++i) gmshFree(map[i]);
        gmshFree(map);
    }
    if (map_n) gmshFree(map_n);
    return status;
}

/* Tag of an analytic-shape face from the exact z range of its mesh nodes. */
static int classify_analytic(const shape_info *in, int surf, double zmin, double zmax, int32_t *tag)
{
    double eps = 1e-6 * in->scale;
    double top = in->full_cover ? -in->draft : 0.0;
    if (zmax - zmin < eps) { /* horizontal */
        double z = 0.5 * (zmin + zmax);
        if (fabs(z + in->depth) < eps) *tag = UK_TAG_BOTTOM;
        else if (fabs(z - top) < eps) *tag = in->full_cover ? UK_TAG_ROOF : UK_TAG_SURFACE;
        else if (in->has_roof && fabs(z + in->draft) < eps) *tag = UK_TAG_ROOF;
        else return UK_ERROR(UK_ERR_LIB, "mesher: unexpected horizontal face %d at z = %g m", surf, z);
    } else {
        *tag = fabs(zmin + in->depth) < eps ? UK_TAG_WALL : UK_TAG_ROOF;
    }
    return UK_OK;
}

/* Read the physical surface groups of a .geo model into entity -> tag. */
static int geo_groups(const uk_scene *scene, const uk_roof *roof, int32_t **ent_tag, int *max_ent)
{
    int status = UK_OK;
    const char *file = scene->tank.geo;
    int *groups = NULL, *ents = NULL, *surfs = NULL;
    size_t groups_n = 0, ents_n = 0, surfs_n = 0;
    char *name = NULL;
    int have[UK_TAG_COUNT] = {0};
    int32_t *map = NULL;
    int maxe = 0;
    GM("listing the surfaces of the .geo model", gmshModelGetEntities(&surfs, &surfs_n, 2, IERR));
    for (size_t i = 0; i < surfs_n; i += 2)
        if (surfs[i + 1] > maxe) maxe = surfs[i + 1];
    UK_CHECK_GOTO(surfs_n > 0, UK_ERR_INPUT, "tank.geo: '%s' defines no surfaces", file);
    UK_CHECK_GOTO(map = malloc((size_t)(maxe + 1) * sizeof *map), UK_ERR_NOMEM, "out of memory");
    for (int i = 0; i <= maxe; ++i) map[i] = -1;
    GM("listing the physical groups of the .geo model",
       gmshModelGetPhysicalGroups(&groups, &groups_n, 2, IERR));
    for (size_t g = 0; g < groups_n; g += 2) {
        GM("reading a physical group name", gmshModelGetPhysicalName(2, groups[g + 1], &name, IERR));
        int tag = -1;
        for (int k = 0; k < UK_TAG_COUNT; ++k)
            if (name && strcmp(name, group_names[k]) == 0) tag = k;
        if (tag >= 0) {
            have[tag] = 1;
            GM("reading a physical group",
               gmshModelGetEntitiesForPhysicalGroup(2, groups[g + 1], &ents, &ents_n, IERR));
            for (size_t i = 0; i < ents_n; ++i) {
                int s = ents[i];
                UK_CHECK_GOTO(s >= 0 && s <= maxe, UK_ERR_INPUT,
                              "tank.geo: '%s': physical surface \"%s\" names surface %d, which does "
                              "not exist", file, name, s);
                UK_CHECK_GOTO(map[s] < 0 || map[s] == tag, UK_ERR_INPUT,
                              "tank.geo: '%s': surface %d is in both physical surfaces \"%s\" and "
                              "\"%s\"; each face needs one group", file, s, group_names[map[s]], name);
                map[s] = tag;
            }
            gmshFree(ents);
            ents = NULL;
        }
        gmshFree(name);
        name = NULL;
    }
    for (int k = 0; k < UK_TAG_ROOF; ++k)
        UK_CHECK_GOTO(have[k], UK_ERR_INPUT,
                      "tank.geo: '%s' has no physical surface group named \"%s\" (a tank .geo needs "
                      "Physical Surface(\"wall\"), (\"bottom\") and (\"surface\"), optionally "
                      "(\"roof\"); see docs/geometries.md)",
                      file, group_names[k]);
    if (roof)
        UK_CHECK_GOTO(have[UK_TAG_ROOF], UK_ERR_NOTIMPL,
                      "tank.geo: '%s' has no physical surface group named \"roof\": cutting a roof "
                      "into a .geo tank is not implemented; model the roof's wetted bottom and edge "
                      "in the .geo and name them Physical Surface(\"roof\")", file);
    *ent_tag = map;
    *max_ent = maxe;
    map = NULL;
cleanup:
    if (groups) gmshFree(groups);
    if (ents) gmshFree(ents);
    if (surfs) gmshFree(surfs);
    if (name) gmshFree(name);
    free(map);
    return status;
}

/* Whether face `surf` lies in the plane z = top (within eps, m).  Decided from
 * the exact geometry: the face's parametrisation evaluated on a 3 x 3 grid over
 * its parameter bounds.  A plane face's underlying surface is the whole plane,
 * so every sample lies in it; a vertical or curved face's samples span its
 * height.  (OpenCASCADE bounding boxes cannot decide this: they are enlarged by
 * the shape tolerance, 1e-7 m or more after a boolean, whatever the mesh size.) */
static int face_at_z(int surf, double top, double eps, int *yes)
{
    int status = UK_OK;
    double *lo = NULL, *hi = NULL, *xyz = NULL;
    size_t lo_n = 0, hi_n = 0, xyz_n = 0;
    *yes = 0;
    GM("reading a surface's parametrisation bounds",
       gmshModelGetParametrizationBounds(2, surf, &lo, &lo_n, &hi, &hi_n, IERR));
    UK_CHECK_GOTO(lo_n == 2 && hi_n == 2, UK_ERR_LIB,
                  "gmsh: surface %d has %zu parameters, expected 2", surf, lo_n);
    double uv[18];
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) {
            uv[2 * (3 * i + j)] = lo[0] + 0.5 * i * (hi[0] - lo[0]);
            uv[2 * (3 * i + j) + 1] = lo[1] + 0.5 * j * (hi[1] - lo[1]);
        }
    GM("evaluating a surface", gmshModelGetValue(2, surf, uv, 18, &xyz, &xyz_n, IERR));
    UK_CHECK_GOTO(xyz_n == 27, UK_ERR_LIB, "gmsh: evaluating surface %d gave %zu coordinates, expected 27",
                  surf, xyz_n);
    int in_plane = 1;
    for (size_t k = 0; k < 9; ++k)
        if (!(fabs(xyz[3 * k + 2] - top) <= eps)) in_plane = 0;
    *yes = in_plane;
cleanup:
    if (lo) gmshFree(lo);
    if (hi) gmshFree(hi);
    if (xyz) gmshFree(xyz);
    return status;
}

/* Boundary curves of the faces in the plane z = top (the liquid surface: with
 * a roof, the rim gap's annulus between the wall and the roof edge). */
static int top_face_curves(double top, double eps, int **curves, size_t *n)
{
    int status = UK_OK;
    int *surfs = NULL, *bnd = NULL;
    size_t surfs_n = 0, bnd_n = 0, cap = 0;
    *curves = NULL;
    *n = 0;
    GM("listing the surfaces", gmshModelGetEntities(&surfs, &surfs_n, 2, IERR));
    for (size_t i = 0; i < surfs_n; i += 2) {
        int at_top = 0;
        UK_CALL_GOTO(face_at_z(surfs[i + 1], top, eps, &at_top));
        if (!at_top) continue;
        GM("reading a surface's boundary",
           gmshModelGetBoundary(surfs + i, 2, &bnd, &bnd_n, 0, 0, 0, IERR));
        for (size_t j = 0; j < bnd_n; j += 2) {
            if (*n == cap) {
                cap = cap ? 2 * cap : 16;
                int *grown = realloc(*curves, cap * sizeof *grown);
                UK_CHECK_GOTO(grown != NULL, UK_ERR_NOMEM, "out of memory listing the rim-gap curves");
                *curves = grown;
            }
            (*curves)[(*n)++] = abs(bnd[j + 1]);
        }
        gmshFree(bnd);
        bnd = NULL;
    }
cleanup:
    if (surfs) gmshFree(surfs);
    if (bnd) gmshFree(bnd);
    if (status != UK_OK) {
        free(*curves);
        *curves = NULL;
        *n = 0;
    }
    return status;
}

/* Mesh sizes: uniform `size`; or `surface_size` at z = 0 blending to `size`
 * below it (a MathEval field of z); and, with a rim gap of width gap_width > 0,
 * `gap_size` within gap_width of the gap's boundary curves, growing with
 * slope 1 beyond (a Threshold of a Distance field).  The smallest applies;
 * sizes are clipped to [min, max] of the three.  geom_eps (m) is the geometric
 * tolerance for finding the liquid surface at z = 0; it depends on the tank's
 * size only, never on the mesh sizes. */
/* The triangles the mesh will have, roughly, before gmsh makes them (a mesh
 * size of 1e-6 m would keep it busy for ever): two per size^2 of the model's
 * bounding box, its top (the free surface) at surface_size and the rim gap's
 * strip at gap_size.  Above mesh.max_elements it is an error naming the keys. */
static int check_element_count(const uk_scene *scene, double size, double ssize, double gsize, double gap_width)
{
    double x0, y0, z0, x1, y1, z1;
    int gm_ierr_ = 0;
    gmshModelGetBoundingBox(-1, -1, &x0, &y0, &z0, &x1, &y1, &z1, &gm_ierr_);
    if (gm_ierr_) return gmsh_fail("reading the model's bounding box", gm_ierr_);
    const double dx = x1 - x0, dy = y1 - y0, dz = z1 - z0;
    const double top = dx * dy, rest = dx * dy + 2.0 * dz * (dx + dy), strip = 2.0 * (dx + dy) * gap_width;
    const double estimate = 2.0 * rest / (size * size) + 2.0 * (top - strip) / (ssize * ssize) +
                            (gap_width > 0.0 ? 2.0 * strip / (gsize * gsize) : 0.0);
    const int limit = scene->mesh.max_elements > 0 ? scene->mesh.max_elements : UK_SCENE_MAX_ELEMENTS; /* 0: a scene made in code */
    if (!(estimate <= (double)limit))
        return uk_scene_error(scene, "mesh.size",
                              "%g m (surface %g m) asks for about %.3g triangles on %.4g m^2 of tank, more than "
                              "mesh.max_elements = %d: use a coarser mesh.size or mesh.surface_size, or raise "
                              "mesh.max_elements", size, ssize, estimate, rest + top, limit);
    return UK_OK;
}

static int set_mesh_options(double size, double surface_size, double gap_size, double gap_width,
                            double geom_eps)
{
    int status = UK_OK;
    int *curves = NULL;
    size_t curves_n = 0;
    int use_gap = gap_width > 0 && gap_size < fmin(size, surface_size) * (1 - 1e-6);
    double lo = fmin(size, surface_size), hi = fmax(size, surface_size);
    if (use_gap) lo = fmin(lo, gap_size);
    GM("setting Mesh.MeshSizeFromPoints", gmshOptionSetNumber("Mesh.MeshSizeFromPoints", 0, IERR));
    GM("setting Mesh.MeshSizeFromCurvature", gmshOptionSetNumber("Mesh.MeshSizeFromCurvature", 0, IERR));
    GM("setting Mesh.MeshSizeExtendFromBoundary",
       gmshOptionSetNumber("Mesh.MeshSizeExtendFromBoundary", 0, IERR));
    GM("setting Mesh.MeshSizeMin", gmshOptionSetNumber("Mesh.MeshSizeMin", lo, IERR));
    GM("setting Mesh.MeshSizeMax", gmshOptionSetNumber("Mesh.MeshSizeMax", hi, IERR));
    GM("setting Mesh.MeshSizeFactor", gmshOptionSetNumber("Mesh.MeshSizeFactor", 1, IERR));
    GM("setting Mesh.Algorithm", gmshOptionSetNumber("Mesh.Algorithm", 6, IERR)); /* Frontal-Delaunay */
    GM("setting Mesh.ElementOrder", gmshOptionSetNumber("Mesh.ElementOrder", 1, IERR));
    GM("setting Mesh.RecombineAll", gmshOptionSetNumber("Mesh.RecombineAll", 0, IERR));
    GM("setting Mesh.Smoothing", gmshOptionSetNumber("Mesh.Smoothing", 5, IERR));
    int fields[2], nf = 0;
    if (fabs(size - surface_size) > 1e-6 * hi) {
        char expr[256];
        /* Decay length: keeps the size gradient below about 1/2 and spans a few elements. */
        double len = fmax(2.0 * (hi - fmin(size, surface_size)), hi);
        snprintf(expr, sizeof expr, "%.17g + (%.17g) * (1 - Exp(z / %.17g))", surface_size,
                 size - surface_size, len);
        GM("adding the mesh size field", fields[nf] = gmshModelMeshFieldAdd("MathEval", -1, IERR));
        GM("setting the mesh size field", gmshModelMeshFieldSetString(fields[nf], "F", expr, IERR));
        ++nf;
    }
    if (use_gap) {
        UK_CALL_GOTO(top_face_curves(0.0, geom_eps, &curves, &curves_n));
        UK_CHECK_GOTO(curves_n > 0, UK_ERR_LIB, "mesher: found no liquid surface at z = 0 for mesh.gap_size");
        double longest = 0;
        for (size_t i = 0; i < curves_n; ++i) {
            double x0, y0, z0, x1, y1, z1;
            GM("reading a rim-gap curve's bounding box",
               gmshModelGetBoundingBox(1, curves[i], &x0, &y0, &z0, &x1, &y1, &z1, IERR));
            longest = fmax(longest, 4 * fmax(x1 - x0, y1 - y0)); /* >= the perimeter of a convex curve */
        }
        double *tags = malloc(curves_n * sizeof *tags);
        UK_CHECK_GOTO(tags != NULL, UK_ERR_NOMEM, "out of memory setting the rim-gap size field");
        for (size_t i = 0; i < curves_n; ++i) tags[i] = curves[i];
        int dist = -1, thr = -1;
        GM("adding the rim-gap distance field", dist = gmshModelMeshFieldAdd("Distance", -1, IERR));
        int list_ierr = 0;
        gmshModelMeshFieldSetNumbers(dist, "CurvesList", tags, curves_n, &list_ierr);
        free(tags);
        if (list_ierr) {
            status = gmsh_fail("setting the rim-gap curves", list_ierr);
            goto cleanup;
        }
        /* Samples a quarter of gap_size apart along the longest curve. */
        GM("setting the rim-gap sampling",
           gmshModelMeshFieldSetNumber(dist, "NumPointsPerCurve", ceil(longest / (0.25 * gap_size)), IERR));
        GM("adding the rim-gap size field", thr = gmshModelMeshFieldAdd("Threshold", -1, IERR));
        GM("setting the rim-gap size field", gmshModelMeshFieldSetNumber(thr, "InField", dist, IERR));
        GM("setting the rim-gap size field", gmshModelMeshFieldSetNumber(thr, "SizeMin", gap_size, IERR));
        GM("setting the rim-gap size field", gmshModelMeshFieldSetNumber(thr, "SizeMax", hi, IERR));
        GM("setting the rim-gap size field", gmshModelMeshFieldSetNumber(thr, "DistMin", gap_width, IERR));
        GM("setting the rim-gap size field",
           gmshModelMeshFieldSetNumber(thr, "DistMax", gap_width + (hi - gap_size), IERR));
        fields[nf++] = thr;
    }
    if (nf == 1) {
        GM("setting the background mesh size field", gmshModelMeshFieldSetAsBackgroundMesh(fields[0], IERR));
    } else if (nf == 2) {
        int fmin_ = -1;
        double list[2] = {fields[0], fields[1]};
        GM("adding the smallest-size field", fmin_ = gmshModelMeshFieldAdd("Min", -1, IERR));
        GM("setting the smallest-size field", gmshModelMeshFieldSetNumbers(fmin_, "FieldsList", list, 2, IERR));
        GM("setting the background mesh size field", gmshModelMeshFieldSetAsBackgroundMesh(fmin_, IERR));
    }
cleanup:
    free(curves);
    return status;
}

int uk_mesher_build(const uk_scene *scene, const uk_roof *roof, double size_scale, uk_mesh **out,
                    uk_mesher_report *report)
{
    int status = UK_OK;
    double t0 = now_seconds();
    int initialized = 0;
    int omp_threads = 1;
    shape_info info;
    int *surfs = NULL;
    size_t surfs_n = 0;
    size_t *ntags = NULL, *etags = NULL, *tnodes = NULL, *quads = NULL, *qtags = NULL;
    double *coord = NULL, *pcoord = NULL;
    size_t ntags_n = 0, coord_n = 0, pcoord_n = 0, etags_n = 0, tnodes_n = 0, quads_n = 0, qtags_n = 0;
    int32_t *ent_tag = NULL;
    int max_ent = 0;
    int32_t *node_of_tag = NULL, *rep = NULL, *newidx = NULL;
    int32_t *tri = NULL, *tag = NULL;
    size_t nt = 0, cap = 0;
    uk_mesh *mesh = NULL;

    UK_CHECK(out != NULL && scene != NULL, UK_ERR_INPUT, "uk_mesher_build: no scene or output given");
    *out = NULL;
    if (report) {
        report->exact_volume = NAN;
        report->seconds = 0;
    }
    UK_CALL(check_scene(scene, roof, size_scale, &info));
    double size = scene->mesh.size * size_scale;
    double ssize = (scene->mesh.surface_size > 0 ? scene->mesh.surface_size : scene->mesh.size) * size_scale;
    const char *geo = scene->tank.geo;
    int is_geo = scene->tank.shape == UK_TANK_GEO;
    if (is_geo) {
        FILE *f = fopen(geo, "r");
        UK_CHECK(f != NULL, UK_ERR_IO, "tank.geo: cannot open '%s': %s", geo, strerror(errno));
        fclose(f);
        UK_CALL(uk_geo_check(geo)); /* before gmsh runs any of it */
    }

    /* gmsh sets the OpenMP thread count to its General.NumThreads (1) when it
     * starts; the caller's count is put back afterwards so that BEM assembly in
     * the same process keeps all threads. */
    omp_threads = omp_get_max_threads();
    GM("initialising", gmshInitialize(0, NULL, 0, IERR));
    initialized = 1;
    GM("setting General.Terminal", gmshOptionSetNumber("General.Terminal", 0, IERR));
    GM("setting General.Verbosity", gmshOptionSetNumber("General.Verbosity", 1, IERR));
    if (is_geo) {
        int gm_ierr_ = 0;
        gmshOpen(geo, &gm_ierr_);
        if (gm_ierr_) {
            status = gmsh_fail("reading the .geo file", gm_ierr_);
            uk_error_prefix("tank.geo: '%s'", geo);
            goto cleanup;
        }
        UK_CALL_GOTO(geo_groups(scene, roof, &ent_tag, &max_ent));
    } else {
        GM("adding a model", gmshModelAdd("ukiyane", IERR));
        UK_CALL_GOTO(build_analytic(scene, &info));
    }
    double gap_width = info.has_roof && !info.full_cover ? scene->roof.rim_gap : 0.0;
    double gsize = (scene->mesh.gap_size > 0 ? scene->mesh.gap_size : ssize / size_scale) * size_scale;
    UK_CALL_GOTO(check_element_count(scene, size, ssize, gsize, gap_width));
    UK_CALL_GOTO(set_mesh_options(size, ssize, gsize, gap_width, 1e-6 * info.scale));
    GM("meshing the surfaces", gmshModelMeshGenerate(2, IERR));

    /* All nodes, indexed by gmsh tag. */
    GM("reading the mesh nodes",
       gmshModelMeshGetNodes(&ntags, &ntags_n, &coord, &coord_n, &pcoord, &pcoord_n, -1, -1, 0, 0, IERR));
    UK_CHECK_GOTO(ntags_n > 0, UK_ERR_LIB, "gmsh produced no mesh nodes");
    size_t max_tag = 0;
    for (size_t i = 0; i < ntags_n; ++i)
        if (ntags[i] > max_tag) max_tag = ntags[i];
    UK_CHECK_GOTO(max_tag < (size_t)INT32_MAX, UK_ERR_LIB, "gmsh node tags too large");
    UK_CHECK_GOTO(node_of_tag = malloc((max_tag + 1) * sizeof *node_of_tag), UK_ERR_NOMEM, "out of memory");
    for (size_t i = 0; i <= max_tag; ++i) node_of_tag[i] = -1;
    for (size_t i = 0; i < ntags_n; ++i) node_of_tag[ntags[i]] = (int32_t)i;

    /* Triangles face by face, with the face's tag. */
    GM("listing the surfaces", gmshModelGetEntities(&surfs, &surfs_n, 2, IERR));
    for (size_t s = 0; s < surfs_n; s += 2) {
        int sid = surfs[s + 1];
        GM("reading quadrangles", gmshModelMeshGetElementsByType(3, &qtags, &qtags_n, &quads, &quads_n,
                                                                  sid, 0, 1, IERR));
        UK_CHECK_GOTO(qtags_n == 0, UK_ERR_INPUT,
                      "tank.geo: '%s': surface %d was meshed with quadrangles; remove its Recombine "
                      "(ukiyane needs triangles)", is_geo ? geo : "?", sid);
        gmshFree(qtags); qtags = NULL;
        gmshFree(quads); quads = NULL;
        GM("reading triangles", gmshModelMeshGetElementsByType(2, &etags, &etags_n, &tnodes, &tnodes_n,
                                                                sid, 0, 1, IERR));
        size_t k = etags_n;
        if (k == 0) goto next_surface;
        int32_t face_tag = -1;
        if (is_geo) {
            face_tag = sid <= max_ent ? ent_tag[sid] : -1;
            UK_CHECK_GOTO(face_tag >= 0, UK_ERR_INPUT,
                          "tank.geo: '%s': surface %d is in none of the physical surfaces \"wall\", "
                          "\"bottom\", \"surface\", \"roof\"; add it to one", geo, sid);
        } else {
            double zmin = INFINITY, zmax = -INFINITY;
            for (size_t i = 0; i < 3 * k; ++i) {
                int32_t v = tnodes[i] <= max_tag ? node_of_tag[tnodes[i]] : -1;
                UK_CHECK_GOTO(v >= 0, UK_ERR_LIB, "gmsh: a triangle refers to unknown node %zu", tnodes[i]);
                zmin = fmin(zmin, coord[3 * (size_t)v + 2]);
                zmax = fmax(zmax, coord[3 * (size_t)v + 2]);
            }
            UK_CALL_GOTO(classify_analytic(&info, sid, zmin, zmax, &face_tag));
        }
        if (nt + k > cap) {
            size_t ncap = 2 * (nt + k);
            int32_t *a = realloc(tri, 3 * ncap * sizeof *a);
            UK_CHECK_GOTO(a, UK_ERR_NOMEM, "out of memory for %zu triangles", ncap);
            tri = a;
            int32_t *b = realloc(tag, ncap * sizeof *b);
            UK_CHECK_GOTO(b, UK_ERR_NOMEM, "out of memory for %zu triangles", ncap);
            tag = b;
            cap = ncap;
        }
        for (size_t i = 0; i < k; ++i) {
            for (int c = 0; c < 3; ++c) {
                size_t g = tnodes[3 * i + c];
                int32_t v = g <= max_tag ? node_of_tag[g] : -1;
                UK_CHECK_GOTO(v >= 0, UK_ERR_LIB, "gmsh: a triangle refers to unknown node %zu", g);
                tri[3 * (nt + i) + c] = v;
            }
            tag[nt + i] = face_tag;
        }
        nt += k;
    next_surface:
        gmshFree(etags); etags = NULL;
        gmshFree(tnodes); tnodes = NULL;
    }
    UK_CHECK_GOTO(nt > 0, UK_ERR_LIB, "gmsh produced no triangles%s%s%s", is_geo ? " for '" : "",
                  is_geo ? geo : "", is_geo ? "'" : "");

    /* Merge coincident nodes, keep only the used ones, drop collapsed triangles. */
    {
        double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
        for (size_t i = 0; i < ntags_n; ++i)
            for (int d = 0; d < 3; ++d) {
                lo[d] = fmin(lo[d], coord[3 * i + d]);
                hi[d] = fmax(hi[d], coord[3 * i + d]);
            }
        double diag = sqrt((hi[0] - lo[0]) * (hi[0] - lo[0]) + (hi[1] - lo[1]) * (hi[1] - lo[1]) +
                           (hi[2] - lo[2]) * (hi[2] - lo[2]));
        UK_CHECK_GOTO(diag > 0, UK_ERR_LIB, "gmsh produced a mesh of zero extent");
        UK_CHECK_GOTO(rep = malloc(ntags_n * sizeof *rep), UK_ERR_NOMEM, "out of memory");
        UK_CHECK_GOTO(newidx = malloc(ntags_n * sizeof *newidx), UK_ERR_NOMEM, "out of memory");
        UK_CALL_GOTO(merge_nodes(coord, ntags_n, 1e-9 * diag, rep));
        for (size_t i = 0; i < ntags_n; ++i) newidx[i] = -1;
        size_t nn = 0, kept = 0;
        for (size_t t = 0; t < nt; ++t) {
            int32_t a = rep[tri[3 * t]], b = rep[tri[3 * t + 1]], c = rep[tri[3 * t + 2]];
            if (a == b || b == c || a == c) continue;
            int32_t v[3] = {a, b, c};
            for (int q = 0; q < 3; ++q) {
                if (newidx[v[q]] < 0) newidx[v[q]] = (int32_t)nn++;
                tri[3 * kept + q] = newidx[v[q]];
            }
            tag[kept++] = tag[t];
        }
        UK_CALL_GOTO(uk_mesh_create(nn, kept, &mesh));
        for (size_t i = 0; i < ntags_n; ++i)
            if (rep[i] == (int32_t)i && newidx[i] >= 0)
                memcpy(mesh->nodes + 3 * (size_t)newidx[i], coord + 3 * i, 3 * sizeof(double));
        memcpy(mesh->tris, tri, 3 * kept * sizeof *tri);
        memcpy(mesh->tags, tag, kept * sizeof *tag);
    }
    UK_CALL_GOTO(orient_mesh(mesh));
    status = uk_mesh_check(mesh);
    if (status != UK_OK) {
        uk_error_prefix("mesher: %s%s%s", is_geo ? "tank.geo '" : "", is_geo ? geo : "generated mesh",
                        is_geo ? "'" : "");
        goto cleanup;
    }
    UK_CALL_GOTO(uk_mesh_fit_check_level(scene, mesh));
    if (report) {
        const uk_tank_settings *t = &scene->tank;
        if (t->shape == UK_TANK_CYLINDER) {
            double v = UK_GMSH_PI * t->radius * t->radius * t->liquid_depth;
            if (info.has_roof) v -= UK_GMSH_PI * info.hx * info.hx * info.draft;
            report->exact_volume = v;
        } else if (t->shape == UK_TANK_BOX) {
            double v = t->length * t->width * t->liquid_depth;
            if (info.has_roof) v -= 4.0 * info.hx * info.hy * info.draft;
            report->exact_volume = v;
        }
    }
    *out = mesh;
    mesh = NULL;
cleanup:
    if (initialized) {
        int e = 0;
        gmshFinalize(&e);
        omp_set_num_threads(omp_threads);
    }
    if (surfs) gmshFree(surfs);
    if (ntags) gmshFree(ntags);
    if (coord) gmshFree(coord);
    if (pcoord) gmshFree(pcoord);
    if (etags) gmshFree(etags);
    if (tnodes) gmshFree(tnodes);
    if (quads) gmshFree(quads);
    if (qtags) gmshFree(qtags);
    free(ent_tag);
    free(node_of_tag);
    free(rep);
    free(newidx);
    free(tri);
    free(tag);
    uk_mesh_destroy(&mesh);
    if (report) report->seconds = now_seconds() - t0;
    return status;
}
