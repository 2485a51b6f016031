/* walkbench — a growing text buffer for the reports. */
#ifndef WALKBENCH_TEXTBUF_H
#define WALKBENCH_TEXTBUF_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef struct wb_text {
    char *s;        /**< NUL-terminated (NULL while empty) */
    size_t n, cap;
} wb_text;

/** Appends formatted text, of any length. */
void wb_tprintf(wb_text *t, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 2, 3)))
#endif
    ;

/** Appends v to `decimals` places with its trailing zeros (and a bare
 *  point) dropped, and -0 as 0: 1.5, 2, 0.001 ("null" if not finite). */
void wb_tfixed(wb_text *t, double v, int decimals);

#ifdef __cplusplus
}
#endif
#endif
