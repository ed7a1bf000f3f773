/* The `run` subcommand of ukiyane-solve. */
#ifndef SOLVE_RUN_H
#define SOLVE_RUN_H

/* argv[0] is "run"; returns the process exit code. */
int solve_run_main(int argc, char **argv);

/* The subcommand's usage text (every option), for `ukiyane-solve --help`. */
const char *solve_run_usage(void);

#endif
