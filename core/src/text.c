/* walkbench — a growing text (model_file.h). */
#include <errno.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "walkbench/model_file.h"
#include "walkbench/report.h"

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

int wb_write_temp(const char *text, const char *name, char *path, size_t len, wb_error *err)
{
    const char *dir = getenv("TMPDIR");
    if (!dir || !dir[0]) dir = "/tmp";
    const char *x = strstr(name, "XXXXXX");
    if (!x) return wb_fail(err, WB_ERR_INPUT, "%s: a temporary's name needs XXXXXX", name);
    if (snprintf(path, len, "%s/%s", dir, name) >= (int)len)
        return wb_fail(err, WB_ERR_IO, "%s/%s: path too long", dir, name);
    const int fd = mkstemps(path, (int)strlen(x + 6));
    if (fd < 0) return wb_fail(err, WB_ERR_IO, "%s: cannot create: %s", path, strerror(errno));
    const int e = wb_write_fd(fd, text, strlen(text));
    if (close(fd) != 0 || e) {
        const int why = e ? e : errno;
        remove(path);
        return wb_fail(err, WB_ERR_IO, "%s: cannot write: %s", path, strerror(why));
    }
    return WB_OK;
}
