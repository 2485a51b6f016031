/* walkbench — a growing text (model_file.h). */
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>

#include "walkbench/model_file.h"

void wb_text_add(wb_text *t, const char *fmt, ...)
{
    if (t->oom) return;
    for (;;) {
        va_list ap;
        va_start(ap, fmt);
        const int k = vsnprintf(t->s ? t->s + t->n : NULL, t->s ? t->cap - t->n : 0, fmt, ap);
        va_end(ap);
        if (k < 0) {
            t->oom = 1;
            return;
        }
        if (t->s && t->n + (size_t)k < t->cap) {
            t->n += (size_t)k;
            return;
        }
        const size_t cap = 2 * (t->cap + (size_t)k + 256);
        char *p = realloc(t->s, cap);
        if (!p) {
            t->oom = 1;
            return;
        }
        t->s = p;
        t->cap = cap;
    }
}

char *wb_text_take(wb_text *t)
{
    char *s = t->s;
    if (t->oom) {
        free(s);
        s = NULL;
    } else if (!s) {
        s = calloc(1, 1); /* nothing added: the empty text */
    }
    *t = (wb_text){0};
    return s;
}
