#include "uk_cli.h"

#include <string.h>

#include "uk_version.h" /* generated at build time (scripts/version.cmake) */

/* The option as typed, without "=value": "--output" of "--output=x". */
static void long_name(const char *arg, char *buf, size_t n)
{
    size_t len = strcspn(arg, "=");
    if (len >= n) len = n - 1;
    memcpy(buf, arg, len);
    buf[len] = '\0';
}

/* How many long options start with name (without its "--"); exact, when one
 * matches exactly, into *exact. */
static int long_matches(const struct option *longopts, const char *name, const struct option **exact)
{
    int n = 0;
    size_t len = strlen(name);
    *exact = NULL;
    for (const struct option *o = longopts; o && o->name; o++) {
        if (strncmp(o->name, name, len) != 0) continue;
        if (strlen(o->name) == len) *exact = o;
        n++;
    }
    return n;
}

int uk_cli_getopt(int argc, char *const argv[], const char *optstring, const struct option *longopts,
                  const char *prefix, FILE *err)
{
    char spec[128];
    snprintf(spec, sizeof spec, ":%s", optstring); /* ':' tells a missing argument from an unknown option */
    opterr = 0;
    int c = getopt_long(argc, argv, spec, longopts, NULL);
    if (c != '?' && c != ':') return c;
    /* the element getopt stopped at (a short option inside a group: its letter, optopt) */
    const char *arg = optind >= 1 && optind <= argc ? argv[optind - 1] : "";
    char name[128];
    long_name(arg, name, sizeof name);
    const int is_long = strncmp(arg, "--", 2) == 0;
    const struct option *exact = NULL;
    const int matches = is_long ? long_matches(longopts, name + 2, &exact) : 0;
    if (c == ':') {
        if (is_long)
            fprintf(err, "%s: option '%s' requires an argument\n", prefix, name);
        else
            fprintf(err, "%s: option '-%c' requires an argument\n", prefix, optopt);
    } else if (is_long && optopt == 0) {
        fprintf(err, "%s: %s option '%s'\n", prefix, matches > 1 && !exact ? "ambiguous" : "unrecognized", name);
    } else if (is_long && matches >= 1 && strchr(arg, '=')) {
        fprintf(err, "%s: option '%s' takes no argument\n", prefix, name);
    } else {
        fprintf(err, "%s: unrecognized option '-%c'\n", prefix, optopt);
    }
    return '?';
}

int uk_cli_version(FILE *f, const char *program)
{
    fprintf(f, "%s (ukiyane) %s%s\n", program, UK_VERSION, UK_GIT_DESCRIBE[0] ? " (git " UK_GIT_DESCRIBE ")" : "");
    return 0;
}
