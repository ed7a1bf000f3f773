/* uk_verify — accuracy check of the BEM on exact harmonic functions.
 *
 * Cases: phi = x, z, x^2 - z^2, x y, and 1/|x - x0| with x0 outside the
 * liquid (above and beside the mesh's bounding box).  Conditions: Dirichlet
 * everywhere, Neumann everywhere (phi fixed at one node), and mixed (surface
 * and roof Dirichlet... see uk_verify_condition).  Errors are nodal, over the
 * unknowns only (phi where q is given, q where phi is given), each relative to
 * the range of the exact phi or q over the BEM nodes.
 *
 * Also procedural test meshes (box and cylinder) that need no mesher.
 */
#ifndef UK_VERIFY_H
#define UK_VERIFY_H

#include <stddef.h>
#include <stdio.h>

#include "uk_bem.h"
#include "uk_bem_research.h"
#include "uk_mesh.h"

typedef enum {
    UK_VERIFY_X = 0,
    UK_VERIFY_Z,
    UK_VERIFY_X2_Z2,
    UK_VERIFY_XY,
    UK_VERIFY_SOURCE,
    UK_VERIFY_NCASES
} uk_verify_case;

typedef enum {
    UK_VERIFY_DIRICHLET = 0, /* phi given on every face */
    UK_VERIFY_NEUMANN,       /* q given on every face, phi fixed at one node */
    UK_VERIFY_MIXED,         /* phi given on the surface tag, q on the others */
    UK_VERIFY_NCONDS
} uk_verify_condition;

typedef struct {
    uk_verify_case fcase;
    uk_verify_condition cond;
    double max_rel;     /* max nodal error of the unknowns / range of the exact solution */
    double rms_rel;     /* RMS of the same */
    size_t nodes;       /* BEM nodes */
    double assembly_s;  /* s, of the G and H this condition uses (shared: the one assembly) */
    double factor_s;    /* s */
    double flux_rel;    /* pure Neumann: |int q| / int |q| of the exact data, before correction */
    int shared_assembly;/* 1 when the G and H of one assembly served every condition */
    int direct;         /* 1 when assembled per condition without B (uk_bem_plan_solve_direct) */
    int mixed_iter;     /* direct: refinement steps of the single-precision LU (< 0: fell back) */
    double worst_x[3];  /* position of the node with the largest error, m */
    int worst_dirichlet;/* 1 when that error is of q at a Dirichlet copy, 0 of phi */
    int worst_copies;   /* copies (multiple nodes) at that position */
} uk_verify_result;

/* Diagnosis overrides of the BEM's research settings from the environment
 * (docs/bem.md): UK_VERIFY_CURVED_FITS, UK_VERIFY_CURV_FACET,
 * UK_VERIFY_EDGE_CUBIC (whole numbers) and UK_BEM_Q_CORRECTION (0..3) set
 * curved_fits, curv_facet, edge_cubic and q_correction when set; a bad value
 * is an error.  `ukiyane-solve verify` applies them; so does the sloshing
 * accuracy bench (uk_bem_research_set_global). */
int uk_verify_research_env(uk_bem_research *opt);

const char *uk_verify_case_name(uk_verify_case c);
const char *uk_verify_condition_name(uk_verify_condition c);

/* Exact solution: value and gradient at x; x0 is the source point (SOURCE only). */
void uk_verify_exact(uk_verify_case c, const double x0[3], const double x[3], double *phi,
                     double grad[3]);

/* Run every case and condition on one mesh: results[cond * UK_VERIFY_NCASES + case].
 * G and H are assembled once and shared by the conditions whenever they split
 * the nodes the same way and memory allows (4 N^2 doubles below half of RAM);
 * otherwise each condition assembles its own plan.
 * The mesh needs at least one triangle tagged surface for the mixed condition
 * (otherwise those entries are skipped and have nodes = 0). */
int uk_verify_mesh(const uk_mesh *mesh, const uk_bem_research *opt,
                   uk_verify_result results[UK_VERIFY_NCONDS * UK_VERIFY_NCASES]);

/* Procedural box: x in [-lx/2, lx/2], y in [-ly/2, ly/2], z in [-depth, 0],
 * faces split into structured grids of edge about h (m), two triangles per cell.
 * Tags: z = 0 surface, z = -depth bottom, the rest wall. */
int uk_verify_box_mesh(double lx, double ly, double depth, double h, uk_mesh **out);

/* Procedural cylinder: radius R, z in [-depth, 0], wall rings and disc rings
 * of edge about h (m). Tags as for the box. */
int uk_verify_cylinder_mesh(double radius, double depth, double h, uk_mesh **out);

struct uk_scene;
/* Meshes a scene at a size scale (1 = as the scene says); the program passes
 * an adapter to uk_mesher_build (the core library does not link the mesher).
 * *seconds receives the meshing wall time. */
typedef int (*uk_verify_mesher)(const struct uk_scene *scene, double size_scale, uk_mesh **out,
                                double *seconds);

/* The `ukiyane-solve verify` subcommand: load the scene, mesh it at scales
 * 1, 1/2, ... (refine >= 1 meshes), print a table (or CSV) to out. */
int uk_verify_scene(const char *scene_path, int refine, int csv, uk_verify_mesher mesher,
                    FILE *out);

#endif
