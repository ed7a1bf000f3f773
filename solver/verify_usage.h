/* The usage of `ukiyane-solve verify`, shared by ukiyane-solve (its --help)
 * and ukiyane-solve-verify (which runs the command). */
#ifndef UK_VERIFY_USAGE_H
#define UK_VERIFY_USAGE_H

static const char *const verify_usage =
    "usage: ukiyane-solve verify SCENE.yaml [--refine K] [--format text|csv]\n"
    "  Meshes the scene at K sizes (scale 1, 1/2, ...), solves Dirichlet, Neumann and mixed\n"
    "  problems of exact harmonic functions on each mesh and prints their nodal errors.\n"
    "  --refine K     1..6 meshes (default 1)\n"
    "  --format F     text (default) or csv\n"
    "  -h, --help     this text\n";

#endif
