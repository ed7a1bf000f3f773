/* uk_cli — the command-line conventions the three programs share (GNU
 * style): option errors prefixed with the program's name instead of its
 * path, and the --version text.  Writes only to the stream it is given. */
#ifndef UK_CLI_H
#define UK_CLI_H

#include <getopt.h>
#include <stdio.h>

/* getopt_long with getopt's own messages off (opterr = 0).  On an unknown or
 * ambiguous option, a missing argument or an argument to an option that takes
 * none, writes one line "PREFIX: what" to err (PREFIX: "ukiyane-mesh", or
 * "ukiyane-solve: run") and returns '?'; otherwise what getopt_long returns.
 * optstring lists the short options without a leading ':'. */
int uk_cli_getopt(int argc, char *const argv[], const char *optstring, const struct option *longopts,
                  const char *prefix, FILE *err);

/* The --version text: "PROGRAM (ukiyane) X.Y.Z", the project version of
 * CMakeLists.txt, then " (git DESCRIBE)" when the build ran in a git
 * checkout, and a newline.  Returns 0 (the exit status of --version). */
int uk_cli_version(FILE *f, const char *program);

#endif
