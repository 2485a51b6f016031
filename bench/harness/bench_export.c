/* walkbench bench --export DIR: each scenario's walker in each mode of the
 * bench that writes a model file (studies/export.h), with the settings of
 * its rows -- the documented ones and, for a calibrated mode, the
 * calibration's -- in every format the mode writes, and the report's list
 * of them (harness_internal.h). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "export.h"
#include "harness_internal.h"
#include "walkbench/report.h"

/* The scenario's file name without its directory and extension. */
static void scenario_base(const char *path, char *buf, size_t len)
{
    const char *slash = strrchr(path, '/');
    snprintf(buf, len, "%s", slash ? slash + 1 : path);
    char *dot = strrchr(buf, '.');
    if (dot) *dot = '\0';
}

/* Writes e's files of d into DIR/base/, suffix "" or "-calibrated",
 * appending each to *list. */
static int export_mode(const wb_bench_plan *plan, const wb_desc *d, int s, const wb_engine_ops *e, int calibrated,
                       wb_bench_exports *list, wb_error *err)
{
    char base[128];
    scenario_base(plan->scenarios[s], base, sizeof base);
    for (int f = 0; f < WB_NFORMATS; ++f) {
        const wb_model_opts o = {.format = (wb_model_format)f};
        char *text = NULL;
        wb_error why = {{0}};
        const int rc = wb_export_text(d, e, &o, &text, &why);
        if (rc == WB_ERR_UNSUPPORTED) continue; /* not this format */
        if (rc != WB_OK) {                      /* the bench ran it: its build cannot fail here */
            free(text);
            return wb_fail(err, rc, "--export: %s", why.msg);
        }
        if (list->n == list->cap) {
            const int cap = 2 * list->cap + 16;
            wb_bench_export *p = realloc(list->file, (size_t)cap * sizeof *p);
            if (!p) {
                free(text);
                return wb_fail(err, WB_ERR_NOMEM, "out of memory");
            }
            list->file = p;
            list->cap = cap;
        }
        wb_bench_export *x = &list->file[list->n];
        memset(x, 0, sizeof *x);
        snprintf(x->scenario, sizeof x->scenario, "%s", plan->scenarios[s]);
        snprintf(x->engine, sizeof x->engine, "%s", e->name);
        snprintf(x->format, sizeof x->format, "%s", wb_model_format_name((wb_model_format)f));
        x->calibrated = calibrated;
        char dir[4200];
        snprintf(dir, sizeof dir, "%s/%s", plan->export_dir, base);
        snprintf(x->path, sizeof x->path, "%s/%s%s.%s", dir, e->name, calibrated ? "-calibrated" : "",
                 wb_export_extension((wb_model_format)f));
        const int wrc = wb_mkdirs(dir, err) == WB_OK ? wb_write_text(x->path, text, err) : WB_ERR_IO;
        free(text);
        if (wrc != WB_OK) return WB_ERR_IO;
        list->n++;
    }
    return WB_OK;
}

int wb_bench_export_files(const wb_bench_plan *plan, const wb_desc *desc, const wb_desc *cdesc,
                          const wb_engine_ops *const *cengine, wb_bench_exports *list, wb_error *err)
{
    memset(list, 0, sizeof *list);
    for (int s = 0; s < plan->nscenarios; ++s) {
        for (int e = 0; e < plan->nengines; ++e) {
            const wb_engine_ops *eng = plan->engines[e];
            if (!eng->model_file || eng->from_file) continue;
            const int rc = export_mode(plan, &desc[s], s, eng, 0, list, err);
            if (rc != WB_OK) return rc;
        }
        for (int c = 0; c < plan->ncalibrations; ++c) {
            if (!cengine[c] || !cengine[c]->model_file) continue;
            const int rc = export_mode(plan, &cdesc[c * plan->nscenarios + s], s, cengine[c], 1, list, err);
            if (rc != WB_OK) return rc;
        }
    }
    return WB_OK;
}

void wb_bench_exports_free(wb_bench_exports *list)
{
    free(list->file);
    memset(list, 0, sizeof *list);
}
