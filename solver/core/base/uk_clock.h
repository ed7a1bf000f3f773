/* uk_clock — the one wall clock of the programs' timings (setup, runs, benchmarks). */
#ifndef UK_CLOCK_H
#define UK_CLOCK_H

#include <time.h>

/* Seconds on a monotonic clock (differences only). */
static inline double uk_clock_seconds(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

#endif
