/* A write that fails in the middle of a record (issue 18, docs/testing.md,
 * "Hostile input" item 19): the flush of a record is all or nothing.  This
 * program replaces pwrite, the call libhdf5 writes files with, by one that
 * fails with EIO at its Nth call after being armed (once, or from then on),
 * then, for every N a record takes, writes three records, arms, appends a
 * fourth and closes the file.  Whatever N, the file must then count the
 * three records and read them as written, or (when the append succeeded)
 * four; never a record counted with data it was not given.  (Before the
 * record's two flushes, one EIO at the 3rd write of the 4th record left the
 * file counting 4 records, the 4th's eta not as written.) */
#define _GNU_SOURCE
#include "uk_test_support.h"

#include <dlfcn.h>
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include "uk_error.h"
#include "uk_h5io.h"

static long fail_at;   /* 0: off; else the pwrite (counted from arming) that fails */
static int persistent; /* 1: every pwrite from the fail_at-th on fails (a dead disk) */
static long writes;    /* pwrites since arming */

ssize_t pwrite(int fd, const void *buf, size_t count, off_t offset)
{
    static ssize_t (*real)(int, const void *, size_t, off_t);
    if (!real) real = (ssize_t(*)(int, const void *, size_t, off_t))dlsym(RTLD_NEXT, "pwrite");
    if (fail_at > 0 && ++writes >= fail_at && (persistent || writes == fail_at)) {
        errno = EIO;
        return -1;
    }
    return real(fd, buf, count, offset);
}

enum { FIELD = 600 }; /* 4.8 kB a record: the compressed, one-chunk-per-record kind */
static const uk_h5io_series series[3] = {
    {"energy", 0, {0}, "J", "one number a record", 0},
    {"eta", 1, {FIELD}, "m", "a field", 0},
    {"force", 2, {2, 3}, "N", "a small field", 1},
};

/* The values of record k (distinct in every record and position). */
static void record(int k, double *e, double *eta, double *force)
{
    *e = 1.0 + k;
    for (int i = 0; i < FIELD; i++) eta[i] = k + 0.001 * i;
    for (int i = 0; i < 6; i++) force[i] = 0.5 * k + i; /* float32-exact */
}

/* The child: 3 records, then the 4th with the failure armed at pwrite n.
 * Exit status: 0 the append failed, 1 it succeeded with the failure fired,
 * 2 the record took fewer than n writes (done), >= 10 a setup failure. */
static int child(const char *path, long n, int dead)
{
    uk_h5io_results *res = NULL;
    if (uk_h5io_results_create(path, NULL, series, 3, &res) != UK_OK) return 10;
    static double e, eta[FIELD], force[6];
    const double *data[3] = {&e, eta, force};
    for (int k = 0; k < 3; k++) {
        record(k, &e, eta, force);
        if (uk_h5io_results_append(res, 0.5 * k, data) != UK_OK) return 11;
    }
    record(3, &e, eta, force);
    writes = 0;
    persistent = dead;
    fail_at = n;
    int st = uk_h5io_results_append(res, 1.5, data);
    const int fired = writes >= n;
    if (st != UK_OK && (!strstr(uk_error_message(), path) || strchr(uk_error_message(), '\n'))) return 12;
    uk_h5io_results_close(&res); /* as the solver does after a failed record: may fail too */
    if (st != UK_OK) return fired ? 0 : 13;
    return fired ? 1 : 2;
}

/* Every record the file counts holds what was written; returns the count. */
static size_t check_file(const char *path, long n, int dead)
{
    uk_h5io_reader *rd = NULL;
    if (uk_h5io_reader_open(path, &rd) != UK_OK) fail_msg("N = %ld, dead %d: %s", n, dead, uk_error_message());
    size_t records = uk_h5io_reader_records(rd);
    static double e, eta[FIELD], force[6], got[FIELD];
    for (size_t k = 0; k < records; k++) {
        record((int)k, &e, eta, force);
        double t = -1;
        if (uk_h5io_reader_time(rd, k, &t) != UK_OK || t != 0.5 * (double)k ||
            uk_h5io_reader_read(rd, "energy", k, got, 1) != UK_OK || got[0] != e)
            fail_msg("N = %ld, dead %d: record %zu of %zu: time %g, energy %g (%s)", n, dead, k, records, t, got[0],
                     uk_error_message());
        if (uk_h5io_reader_read(rd, "eta", k, got, FIELD) != UK_OK || memcmp(got, eta, sizeof eta) != 0)
            fail_msg("N = %ld, dead %d: record %zu of %zu: eta not as written (%s)", n, dead, k, records,
                     uk_error_message());
        if (uk_h5io_reader_read(rd, "force", k, got, 6) != UK_OK || memcmp(got, force, sizeof force) != 0)
            fail_msg("N = %ld, dead %d: record %zu of %zu: force not as written (%s)", n, dead, k, records,
                     uk_error_message());
    }
    uk_h5io_reader_close(&rd);
    return records;
}

static void test_record_all_or_nothing(void **state)
{
    (void)state;
    char *dir = uk_test_tmpdir();
    char *path = uk_test_join(dir, "part.h5");
    for (int dead = 0; dead <= 1; dead++) {
        long n = 1, failed = 0;
        for (;; n++) {
            assert_true(n < 1000); /* a record takes a few dozen writes */
            pid_t pid = fork();
            assert_true(pid >= 0);
            if (pid == 0) _exit(child(path, n, dead));
            int st = 0;
            assert_int_equal(waitpid(pid, &st, 0), pid);
            if (!WIFEXITED(st) || WEXITSTATUS(st) >= 10) fail_msg("N = %ld, dead %d: child status %d", n, dead, st);
            const int outcome = WEXITSTATUS(st);
            const size_t records = check_file(path, n, dead);
            remove(path);
            if (outcome == 0) {
                failed++;
                if (records != 3) fail_msg("N = %ld, dead %d: the append failed, the file counts %zu records", n, dead,
                                           records);
            } else {
                if (records != 4 && !(outcome == 1 && records == 3))
                    fail_msg("N = %ld, dead %d: the append succeeded, the file counts %zu records", n, dead, records);
            }
            if (outcome == 2) break; /* the record and the close took fewer than n writes */
        }
        assert_true(failed > 0); /* the hook did reach libhdf5's writes */
        print_message("write error %s: %ld positions, %ld failed appends\n", dead ? "from then on" : "once", n - 1,
                      failed);
    }
    rmdir(dir);
    free(path);
    free(dir);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_record_all_or_nothing),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
