/* The `run` subcommand of ukiyane-solve. */
#ifndef SOLVE_RUN_H
#define SOLVE_RUN_H

/* argv[0] is "run"; returns the process exit code. */
int solve_run_main(int argc, char **argv);

#endif
