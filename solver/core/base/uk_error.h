/* uk_error — the one error path of ukiyane.
 *
 * Library functions return an int status (UK_OK = 0).  On failure they record
 * one user-facing line (for example
 *   "scenes/x.yaml:4:11: tank.radius: expected a positive length in m, got \"abc\"")
 * plus the C source location that raised it, and return the status code.
 * Library code never prints, exits or aborts; the programs print
 * uk_error_message() and exit non-zero.
 *
 * Pattern:
 *   int f(void) {
 *       int status = UK_OK;
 *       double *a = NULL;
 *       UK_CHECK_GOTO(a = malloc(8), UK_ERR_NOMEM, "out of memory");
 *       UK_CALL_GOTO(g(a));
 *   cleanup:
 *       free(a);
 *       return status;
 *   }
 */
#ifndef UK_ERROR_H
#define UK_ERROR_H

enum uk_status {
    UK_OK = 0,
    UK_ERR_INPUT = 1,   /* bad scene, bad file contents, bad arguments */
    UK_ERR_IO = 2,      /* file cannot be opened, read or written */
    UK_ERR_NOMEM = 3,   /* allocation failed */
    UK_ERR_NUMERIC = 4, /* singular matrix, non-finite value, instability */
    UK_ERR_LIB = 5,     /* a third-party library failed */
    UK_ERR_NOTIMPL = 6, /* a feature that is not implemented yet */
    UK_ERR_STOPPED = 7  /* the caller asked a run to stop (a signal); what was written is kept */
};

/* Record an error (printf-style message) and return `code`.  A later call
 * replaces the message; uk_error_prefix() adds context in front of it. */
int uk_error_set(int code, const char *src_file, int src_line, const char *fmt, ...)
    __attribute__((format(printf, 4, 5)));

/* Put "context: " in front of the recorded message; returns the current code. */
int uk_error_prefix(const char *fmt, ...) __attribute__((format(printf, 1, 2)));

/* The recorded user-facing message ("" if none).  Valid until the next set. */
const char *uk_error_message(void);

/* The C source location of the recorded error ("file.c:123"), for debugging. */
const char *uk_error_origin(void);

/* Forget the recorded error. */
void uk_error_clear(void);

/* The recorded error kept aside, for cleanup code that may fail too (closing
 * a file after the error that stopped the run) and must not replace it. */
#define UK_ERROR_MESSAGE_MAX 2048
#define UK_ERROR_ORIGIN_MAX 256
typedef struct {
    char message[UK_ERROR_MESSAGE_MAX];
    char origin[UK_ERROR_ORIGIN_MAX];
    int code;
} uk_error_saved;
void uk_error_save(uk_error_saved *s);
void uk_error_restore(const uk_error_saved *s);

#define UK_ERROR(code, ...) uk_error_set((code), __FILE__, __LINE__, __VA_ARGS__)

/* Return from the current function with `code` unless cond holds. */
#define UK_CHECK(cond, code, ...)                                   \
    do {                                                            \
        if (!(cond)) return uk_error_set((code), __FILE__, __LINE__, __VA_ARGS__); \
    } while (0)

/* Return the status of expr from the current function if it failed. */
#define UK_CALL(expr)                                               \
    do {                                                            \
        int uk_call_status_ = (expr);                               \
        if (uk_call_status_ != UK_OK) return uk_call_status_;       \
    } while (0)

/* Variants for functions that own resources: set `status`, jump to `cleanup`. */
#define UK_CHECK_GOTO(cond, code, ...)                              \
    do {                                                            \
        if (!(cond)) {                                              \
            status = uk_error_set((code), __FILE__, __LINE__, __VA_ARGS__); \
            goto cleanup;                                           \
        }                                                           \
    } while (0)

#define UK_CALL_GOTO(expr)                                          \
    do {                                                            \
        status = (expr);                                            \
        if (status != UK_OK) goto cleanup;                          \
    } while (0)

#endif
