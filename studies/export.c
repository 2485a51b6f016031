/* walkbench — the walker as a model file (export.h). */
#include "export.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "engines.h"

/* Whether mode e writes format f: its model_file hook asked for the
 * defaults' walker (a build of the mode: for help texts and messages). */
static int writes(const wb_engine_ops *e, wb_model_format f)
{
    if (!e->model_file || e->from_file) return 0;
    const wb_desc d = wb_desc_default();
    const wb_model_opts o = {.format = f};
    char *text = NULL;
    wb_error err = {{0}};
    const int rc = wb_export_text(&d, e, &o, &text, &err);
    free(text);
    return rc == WB_OK;
}

void wb_export_modes(wb_model_format f, char *buf, size_t len)
{
    size_t n = 0;
    buf[0] = '\0';
    for (int i = 0; wb_engine_at(i) && n < len; ++i) {
        const wb_engine_ops *e = wb_engine_at(i);
        if (!writes(e, f)) continue;
        n += (size_t)snprintf(buf + n, len - n, "%s%s", n ? ", " : "", e->name);
    }
    if (!n) snprintf(buf, len, "none in this build");
}

int wb_export_text(const wb_desc *d, const wb_engine_ops *e, const wb_model_opts *o, char **text, wb_error *err)
{
    *text = NULL;
    if (!e->model_file)
        return wb_fail(err, WB_ERR_UNSUPPORTED, "%s writes no model file", e->name);
    if (e->from_file) /* its file is its twin's, which the twin writes */
        return wb_fail(err, WB_ERR_UNSUPPORTED, "%s is built from %s's file: export %s", e->name,
                       e->code_twin->name, e->code_twin->name);
    wb_engine eng;
    int rc = wb_engine_create(e, d, NULL, &eng, err);
    if (rc != WB_OK) return rc;
    rc = wb_engine_model_file(&eng, o, text, err);
    wb_engine_destroy(&eng);
    return rc;
}

const char *wb_export_extension(wb_model_format f)
{
    return f == WB_FORMAT_MJCF ? "xml" : wb_model_format_name(f);
}
