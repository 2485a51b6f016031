/* walkbench — error reporting (see error.h). */
#include "walkbench/error.h"

#include <stdarg.h>

int wb_fail(wb_error *err, int code, const char *fmt, ...)
{
    if (err) {
        va_list ap;
        va_start(ap, fmt);
        vsnprintf(err->msg, sizeof err->msg, fmt, ap);
        va_end(ap);
    }
    return code;
}
