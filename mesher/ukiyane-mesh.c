/* ukiyane-mesh SCENE -o OUT/mesh.h5 — mesh the tank's liquid boundary, pack the roof,
 * write the case file. */
#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "uk_cli.h"
#include "uk_error.h"
#include "uk_fs.h"
#include "uk_h5io.h"
#include "uk_mesh.h"
#include "uk_excite.h"
#include "uk_mesher.h"
#include "uk_mesh_fit.h"
#include "uk_applied.h"
#include "uk_roof.h"
#include "uk_roof_pack.h"
#include "uk_scene.h"

static const char *usage =
    "usage: ukiyane-mesh SCENE.yaml -o OUT/mesh.h5 [--scale S] [--depfile FILE] [--quiet]\n"
    "  Meshes the liquid boundary of the scene's tank (gmsh), packs its roof particles\n"
    "  and writes the case file.\n"
    "  -o, --output FILE   case file to write (HDF5; docs/formats.md)\n"
    "  --scale S           multiply the scene's mesh sizes by S (default 1)\n"
    "  --depfile FILE      write a make rule listing the files the scene reads\n"
    "  -q, --quiet         print nothing but errors\n"
    "  -h, --help          this text\n"
    "  -V, --version       the version\n"
    "Exit status: 0 done, 1 a runtime error (bad scene, meshing), 2 a usage error.\n";

static int fail(void)
{
    fprintf(stderr, "ukiyane-mesh: %s\n", uk_error_message());
    if (getenv("UKIYANE_DEBUG")) fprintf(stderr, "ukiyane-mesh: (raised at %s)\n", uk_error_origin());
    return 1;
}

/* A file name as make reads it in a rule: "\ ", "\:", "\#" and "$$" (a record
 * file "a b:c.knet" broke the study's Makefile that includes the rule). */
static void put_make_name(FILE *f, const char *name)
{
    for (const char *p = name; *p; p++) {
        if (*p == ' ' || *p == ':' || *p == '#') fputc('\\', f);
        if (*p == '$') fputc('$', f);
        fputc(*p, f);
    }
}

/* A make rule: the case file depends on the scene and the files it names. */
static int write_depfile(const char *path, const char *target, const uk_scene *scene)
{
    const uk_excitation_settings *e = &scene->excitation;
    const char *deps[6] = {scene->file, scene->tank.geo, e->file};
    for (size_t i = 0; i < e->n_components && i < 3; i++) deps[3 + i] = e->components[i].file;
    char tmp[4096];
    snprintf(tmp, sizeof tmp, "%s.tmp", path);
    FILE *f = fopen(tmp, "w");
    UK_CHECK(f, UK_ERR_IO, "%s: cannot write the dependency file", path);
    put_make_name(f, target);
    fputc(':', f);
    for (int i = 0; i < 6; i++)
        if (deps[i]) {
            fputc(' ', f);
            put_make_name(f, deps[i]);
        }
    fprintf(f, "\n");
    for (int i = 1; i < 6; i++) /* a deleted input must not break make */
        if (deps[i]) {
            put_make_name(f, deps[i]);
            fprintf(f, ":\n");
        }
    int bad = fclose(f) != 0;
    if (bad || rename(tmp, path) != 0) {
        remove(tmp);
        return UK_ERROR(UK_ERR_IO, "%s: cannot write the dependency file", path);
    }
    return UK_OK;
}

static void print_report(const uk_scene *scene, const uk_roof *roof, const uk_mesh *mesh,
                         const uk_mesher_report *rep, const char *out, double scale)
{
    uk_mesh_stats st;
    if (uk_mesh_stats_compute(mesh, &st) != UK_OK) return;
    printf("ukiyane-mesh: %s (%s tank, liquid depth %g m)\n", scene->file, uk_tank_shape_name(scene->tank.shape),
           scene->tank.liquid_depth);
    if (roof) {
        printf("  roof     %s, %zu particles of radius %g m in %d layers (", uk_roof_type_name(scene->roof.type),
               roof->n, scene->roof.particle_radius, roof->n_layers);
        for (int l = 0; l < roof->n_layers; l++)
            printf("%s%zu", l ? " + " : "", uk_roof_count_layer(roof, l));
        printf("), mass %.4g kg, draft %.4g m\n", roof->mass, roof->draft);
    }
    printf("  mesh     %zu nodes, %zu triangles (", st.n_nodes, st.n_tris);
    int first = 1;
    for (int t = 0; t < UK_TAG_COUNT; t++) {
        if (!st.n_tris_by_tag[t]) continue;
        printf("%s%s %zu", first ? "" : ", ", uk_tag_name((uk_tag)t), st.n_tris_by_tag[t]);
        first = 0;
    }
    printf("), min angle %.1f deg\n", st.min_angle_deg);
    if (isfinite(rep->exact_volume))
        printf("  volume   %.6g m^3 (exact %.6g m^3, error %+.3f %%)\n", st.volume, rep->exact_volume,
               100.0 * (st.volume - rep->exact_volume) / rep->exact_volume);
    else
        printf("  volume   %.6g m^3\n", st.volume);
    /* a limitation the user meets here: a gap narrower than its elements */
    if (roof && scene->roof.rim_gap > 0.0 && scene->mesh.gap_size * scale > 2.0 * scene->roof.rim_gap)
        printf("  note     the rim gap (%g m) is narrower than its elements (%g m): slivers across it; the roof's\n"
               "           frequencies hold, the wave heights in the gap do not (docs/coupling-results.md);\n"
               "           mesh.gap_size: %g resolves it\n",
               scene->roof.rim_gap, scene->mesh.gap_size * scale, scene->roof.rim_gap);
    printf("  written  %s (meshing %.2f s)\n", out, rep->seconds);
}

int main(int argc, char **argv)
{
    static const struct option options[] = {
        {"output", required_argument, NULL, 'o'}, {"scale", required_argument, NULL, 's'},
        {"depfile", required_argument, NULL, 'd'}, {"quiet", no_argument, NULL, 'q'},
        {"help", no_argument, NULL, 'h'},          {"version", no_argument, NULL, 'V'},
        {NULL, 0, NULL, 0}};
    const char *out = NULL, *depfile = NULL;
    double scale = 1.0;
    int quiet = 0, c;
    while ((c = uk_cli_getopt(argc, argv, "o:qhV", options, "ukiyane-mesh", stderr)) != -1) {
        switch (c) {
        case 'o': out = optarg; break;
        case 'd': depfile = optarg; break;
        case 'q': quiet = 1; break;
        case 's': {
            char *end;
            scale = strtod(optarg, &end);
            if (*end || !(scale > 0.0) || !isfinite(scale)) {
                fprintf(stderr, "ukiyane-mesh: --scale: expected a positive number, got \"%s\"\n", optarg);
                return 2;
            }
            break;
        }
        case 'h': fputs(usage, stdout); return 0;
        case 'V': return uk_cli_version(stdout, "ukiyane-mesh");
        default: fputs(usage, stderr); return 2;
        }
    }
    if (optind != argc - 1 || !out) {
        const char *what = optind == argc        ? "missing the scene file"
                           : optind != argc - 1 ? "expected one scene file"
                                                : "missing -o OUT/mesh.h5";
        fprintf(stderr, "ukiyane-mesh: %s\n%s", what, usage);
        return 2;
    }

    int status = UK_OK;
    uk_scene *scene = NULL;
    uk_roof *roof = NULL;
    uk_mesh *mesh = NULL;
    uk_mesher_report rep = {0};
    uk_excite *ex = NULL;
    uk_h5io_excitation applied[UK_H5IO_EXCITATION_MAX];
    uk_applied_source sources[UK_H5IO_EXCITATION_MAX];
    size_t n_applied = 0;
    UK_CALL_GOTO(uk_scene_load(argv[optind], &scene));
    UK_CALL_GOTO(uk_roof_pack(scene, &roof));
    UK_CALL_GOTO(uk_mesher_build(scene, roof, scale, &mesh, &rep));
    char warning[768];
    if (uk_mesh_fit_angle_warning(scene, mesh, scale, warning, sizeof warning))
        fprintf(stderr, "ukiyane-mesh: warning: %s\n", warning); /* a warning, not an error: the mesh is written */
    UK_CALL_GOTO(uk_fs_mkdirs_for(out));
    /* a table's rows and a record's processed samples go into the case file:
     * the solve needs neither file */
    if (scene->excitation.type == UK_EXCITE_RECORD || scene->excitation.type == UK_EXCITE_TABLE) {
        UK_CALL_GOTO(uk_excite_create(scene, &ex));
        n_applied = uk_applied_excitation(scene, ex, applied, sources);
    }
    UK_CALL_GOTO(uk_h5io_case_write_excited(out, mesh, roof, scene->text, scene->file, applied, n_applied));
    if (depfile) UK_CALL_GOTO(write_depfile(depfile, out, scene));
    if (!quiet) print_report(scene, roof, mesh, &rep, out, scale);
cleanup:
    if (status != UK_OK) {
        fail();
        uk_fs_remove_created(); /* no empty output folder left behind */
    }
    uk_excite_destroy(&ex);
    uk_mesh_destroy(&mesh);
    uk_roof_destroy(&roof);
    uk_scene_destroy(&scene);
    return status == UK_OK ? 0 : 1;
}
