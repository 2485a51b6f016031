/* walkbench — the reports' text buffer (textbuf.h). */
#include "textbuf.h"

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

void wb_text_inline_svg(wb_text *t, const char *path)
{
    FILE *f = fopen(path, "rb");
    if (!f) return;
    fseek(f, 0, SEEK_END);
    const long n = ftell(f);
    rewind(f);
    char *svg = n >= 0 ? malloc((size_t)n + 1) : NULL;
    if (svg) {
        svg[fread(svg, 1, (size_t)n, f)] = '\0';
        const char *start = strstr(svg, "<svg");
        if (start) wb_tprintf(t, "%s\n", start);
        free(svg);
    }
    fclose(f);
}
