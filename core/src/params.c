/* walkbench — engine metadata and parameters as data (engine.h). */
#include "walkbench/engine.h"
#include "walkbench/fields.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

const char *wb_engine_mode_name(wb_engine_mode m)
{
    static const char *const names[WB_NMODES] = {"reference", "forced",       "implicit",
                                                 "native",    "native-fixed", "default"};
    return (unsigned)m < WB_NMODES ? names[m] : "?";
}

int wb_param_index(const wb_engine_ops *e, const char *name)
{
    for (int i = 0; i < e->nparams; ++i)
        if (strcmp(e->params[i].name, name) == 0) return i;
    return -1;
}

int wb_engine_set_dt(wb_desc *d, const wb_engine_ops *e, double dt, const char *where, wb_error *err)
{
    if (wb_param_index(e, "dt") < 0)
        return wb_fail(err, WB_ERR_INPUT, "%s: engine %s is adaptive and takes no fixed step", where, e->name);
    return wb_desc_set_param(d, e->name, "dt", dt, where, err);
}

int wb_param_put(const wb_engine_ops *e, wb_params *p, const char *name, double v)
{
    const int i = wb_param_index(e, name);
    if (i < 0) return -1;
    p->v[i] = v;
    p->given[i] = 1;
    return i;
}

wb_snippet *wb_snippet_next(wb_snippet out[], int *n, int max, const char *lang)
{
    if (*n >= max) return NULL;
    wb_snippet *sn = &out[(*n)++];
    memset(sn, 0, sizeof *sn);
    snprintf(sn->lang, sizeof sn->lang, "%s", lang);
    return sn;
}

double wb_engine_default_dt(const wb_engine_ops *e)
{
    const int i = wb_param_index(e, "dt");
    return i < 0 ? 0.0 : e->params[i].def;
}

int wb_param_parse(const wb_param_def *def, const char *text, double *value, wb_error *err)
{
    char *end = NULL;
    errno = 0;
    switch (def->type) {
    case WB_PARAM_CHOICE: {
        char list[256] = "";
        for (int i = 0; def->choices[i]; ++i) {
            if (strcmp(def->choices[i], text) == 0) {
                *value = i;
                return WB_OK;
            }
            const size_t n = strlen(list);
            snprintf(list + n, sizeof list - n, "%s%s", i ? ", " : "", def->choices[i]);
        }
        return wb_fail(err, WB_ERR_INPUT, "expected one of %s", list);
    }
    case WB_PARAM_INT: {
        const long long v = strtoll(text, &end, 10);
        if (end == text || *end != '\0' || errno == ERANGE || (double)v < def->lo || (double)v > def->hi)
            return wb_fail(err, WB_ERR_INPUT, "expected a whole number from %.10g to %.10g", def->lo, def->hi);
        *value = (double)v;
        return WB_OK;
    }
    case WB_PARAM_REAL: {
        double v = NAN;
        if (wb_number_parse(text, &v) != WB_NUMBER_OK || !(v >= def->lo && v <= def->hi))
            return wb_fail(err, WB_ERR_INPUT, "expected a number from %.10g to %.10g %s", def->lo, def->hi,
                           def->unit);
        *value = v;
        return WB_OK;
    }
    }
    return wb_fail(err, WB_ERR_INPUT, "unknown parameter type");
}

void wb_param_format(const wb_param_def *def, double value, char *buf, size_t len)
{
    if (def->type == WB_PARAM_CHOICE && value >= 0 && isfinite(value))
        snprintf(buf, len, "%s", def->choices[(int)value]);
    else if (def->type == WB_PARAM_INT && isfinite(value))
        snprintf(buf, len, "%.0f", value);
    else if (isnan(value))
        snprintf(buf, len, "derived");
    else
        snprintf(buf, len, "%.10g", value);
}

void wb_param_range_text(const wb_param_def *p, char *buf, size_t len)
{
    if (p->type != WB_PARAM_CHOICE) {
        snprintf(buf, len, "%g..%g", p->lo, p->hi);
        return;
    }
    buf[0] = '\0';
    for (int c = 0; p->choices[c]; ++c) {
        const size_t n = strlen(buf);
        snprintf(buf + n, len - n, "%s%s", c ? "|" : "", p->choices[c]);
    }
}

int wb_params_resolve(const wb_engine_ops *e, const wb_desc *d, wb_params *out, wb_error *err)
{
    WB_ASSERT(e->nparams >= 0 && e->nparams <= WB_MAX_PARAMS);
    memset(out, 0, sizeof *out);
    for (int i = 0; i < e->nparams; ++i) out->v[i] = e->params[i].def;
    for (int s = 0; s < d->nsettings; ++s) {
        const wb_setting *st = &d->settings[s];
        if (strcmp(st->engine, e->name) != 0) continue;
        const int i = wb_param_index(e, st->key);
        if (i < 0) {
            char list[512] = "";
            for (int k = 0; k < e->nparams; ++k) {
                const size_t n = strlen(list);
                snprintf(list + n, sizeof list - n, "%s%s", k ? ", " : "", e->params[k].name);
            }
            return wb_fail(err, WB_ERR_INPUT, "%s: %s.%s: engine %s has no parameter %s (it has: %s)", st->where,
                           st->engine, st->key, e->name, st->key, e->nparams ? list : "none");
        }
        wb_error why = {{0}};
        if (wb_param_parse(&e->params[i], st->value, &out->v[i], &why) != WB_OK)
            return wb_fail(err, WB_ERR_INPUT, "%s: %s.%s = %s: %s", st->where, st->engine, st->key, st->value,
                           why.msg);
        out->given[i] = 1;
    }
    return WB_OK;
}
