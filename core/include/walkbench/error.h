/* walkbench — error reporting.
 *
 * Errors come in three tiers:
 *   - misuse of an API: an assert that always fires (WB_ASSERT);
 *   - numerical trouble during a run (divergence, a fall): recorded in the
 *     run's result, never an abort;
 *   - bad input and solver failures: a non-zero return code plus a message in
 *     a caller-provided wb_error.
 */
#ifndef WALKBENCH_ERROR_H
#define WALKBENCH_ERROR_H

#include <stdio.h>
#include <stdlib.h>

#ifdef __cplusplus
extern "C" {
#endif

/** Length of an error message buffer, including the terminating NUL. */
#define WB_ERROR_LEN 512

/** A caller-provided error message.  Empty (msg[0] == 0) means no error. */
typedef struct wb_error {
    char msg[WB_ERROR_LEN]; /**< "file:line: message" for input errors. */
} wb_error;

/** Return codes shared by the whole library. */
enum {
    WB_OK = 0,
    WB_ERR_INPUT = 2,  /**< bad scenario or argument; the CLI exits with 2 */
    WB_ERR_SOLVER = 3, /**< an integrator or engine failed (a run verdict) */
    WB_ERR_IO = 4,     /**< a file could not be read or written */
    WB_ERR_NOMEM = 5,
    WB_ERR_STOPPED = 6, /**< stopped on request (SIGINT, SIGTERM) before the
                            work was done; what was finished is journaled */
    WB_ERR_UNSUPPORTED = 7, /**< the engine has no such hook (engine.h) */
    WB_ERR_LOST = 8     /**< units of work have no result: a worker was
                            killed, failed or timed out (not a result of the
                            walker); the CLI exits with 1 */
};

/** Formats a message into err (nullable: then nothing is written) and
 *  returns code, so that callers can write `return wb_fail(err, 2, ...)`. */
int wb_fail(wb_error *err, int code, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;

/** Misuse of an API: fires in every build type (not compiled out by NDEBUG). */
#define WB_ASSERT(cond)                                                       \
    do {                                                                      \
        if (!(cond)) {                                                        \
            fprintf(stderr, "%s:%d: walkbench assertion failed: %s\n",        \
                    __FILE__, __LINE__, #cond);                               \
            abort();                                                          \
        }                                                                     \
    } while (0)

#ifdef __cplusplus
}
#endif
#endif
