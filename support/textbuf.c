/* walkbench — the reports' text buffer (textbuf.h). */
#include "textbuf.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

void wb_tprintf(wb_text *t, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    const int n = vsnprintf(NULL, 0, fmt, ap);
    va_end(ap);
    if (n < 0) return;
    const size_t need = t->n + (size_t)n + 1;
    if (need > t->cap) {
        size_t cap = t->cap ? t->cap : 8192;
        while (cap < need) cap *= 2;
        char *p = realloc(t->s, cap);
        if (!p) return;
        t->s = p;
        t->cap = cap;
    }
    va_start(ap, fmt);
    vsnprintf(t->s + t->n, t->cap - t->n, fmt, ap);
    va_end(ap);
    t->n += (size_t)n;
}

void wb_tfixed(wb_text *t, double v, int decimals)
{
    if (!isfinite(v)) {
        wb_tprintf(t, "null");
        return;
    }
    char buf[400];
    snprintf(buf, sizeof buf, "%.*f", decimals, v);
    char *dot = strchr(buf, '.');
    if (dot) {
        char *end = buf + strlen(buf) - 1;
        while (end > dot && *end == '0') *end-- = '\0';
        if (end == dot) *end = '\0';
    }
    wb_tprintf(t, "%s", strcmp(buf, "-0") ? buf : "0");
}
