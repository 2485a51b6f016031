/* walkbench — the fitted contact settings as snippets for a user's own
 * setup, and each read back from its text (calibrate.h).
 *
 * Every mode gets the walkbench scenario section and calibrate.json's
 * "settings"; then the engine's own, in its library's terms (its snippets
 * hook, engine.h: ODE's dSurfaceParameters and Gazebo's SDF, Bullet's
 * calls, MuJoCo's MJCF), written by the engine created with the fitted
 * values and read back by its snippet_read hook.  Nothing here knows a
 * library: each one's writer and read-back live in its engine's folder.
 */
#include <cjson/cJSON.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "calibrate.h"
#include "walkbench/fields.h"
#include "walkbench/report.h"
#include "walkbench/scenario.h"

cJSON *wb_calib_settings_json(const wb_calib_space *s, double dt, const double values[])
{
    cJSON *all = cJSON_CreateObject(), *e = cJSON_AddObjectToObject(all, s->engine->name);
    if (dt > 0) cJSON_AddNumberToObject(e, "dt", dt);
    for (int k = 0; k < s->n; ++k) cJSON_AddNumberToObject(e, s->engine->params[s->index[k]].name, values[k]);
    return all;
}

/* e's parameters for d with the fitted values [units, s's order] and the
 * time step dt [s] (0: d's). */
static int fitted_params(const wb_calib_space *s, const wb_desc *d, double dt, const double values[], wb_params *p,
                         wb_error *err)
{
    const wb_engine_ops *e = s->engine;
    if (wb_params_resolve(e, d, p, err) != WB_OK) return WB_ERR_INPUT;
    for (int k = 0; k < s->n; ++k) {
        p->v[s->index[k]] = values[k];
        p->given[s->index[k]] = 1;
    }
    const int idt = wb_param_index(e, "dt");
    if (idt >= 0 && dt > 0) p->v[idt] = dt;
    return WB_OK;
}

/* Whether the engine's snippet sn carries every fitted parameter (its
 * read-back gives each). */
static int carries_fit(const wb_calib_space *s, const wb_snippet *sn)
{
    wb_params back;
    memset(&back, 0, sizeof back);
    wb_error err = {{0}};
    if (wb_snippet_read(s->engine, sn, &back, &err) != WB_OK) return 0;
    for (int k = 0; k < s->n; ++k)
        if (!back.given[s->index[k]]) return 0;
    return 1;
}

/* The engine's snippet's texts into the study's (of the same sizes). */
_Static_assert(sizeof((wb_calib_snippet *)0)->title == sizeof((wb_snippet *)0)->title &&
                   sizeof((wb_calib_snippet *)0)->lang == sizeof((wb_snippet *)0)->lang &&
                   sizeof((wb_calib_snippet *)0)->text == sizeof((wb_snippet *)0)->text &&
                   sizeof((wb_calib_snippet *)0)->note == sizeof((wb_snippet *)0)->note,
               "a snippet's texts have the engine's sizes");
static void copy_text(wb_calib_snippet *to, const wb_snippet *from)
{
    memcpy(to->title, from->title, sizeof to->title);
    memcpy(to->lang, from->lang, sizeof to->lang);
    memcpy(to->text, from->text, sizeof to->text);
    memcpy(to->note, from->note, sizeof to->note);
}

static wb_calib_snippet *add(wb_calib_snippet out[], int *n, int max, int kind, const char *lang)
{
    if (*n >= max) return NULL;
    wb_calib_snippet *sn = &out[(*n)++];
    memset(sn, 0, sizeof *sn);
    sn->kind = kind;
    snprintf(sn->lang, sizeof sn->lang, "%s", lang);
    return sn;
}

int wb_calib_snippets(const wb_calib_space *s, const wb_desc *d, double dt, const double values[],
                      wb_calib_snippet out[], int max)
{
    const wb_engine_ops *e = s->engine;
    int n = 0;
    wb_calib_snippet *sn = add(out, &n, max, WB_CALIB_SNIPPET_SECTION, "ini");
    if (sn) {
        snprintf(sn->title, sizeof sn->title, "walkbench: a scenario file's section (or `--settings calibrate.json`)");
        int at = snprintf(sn->text, sizeof sn->text, "[engine.%s]\n", e->name);
        if (dt > 0) at += snprintf(sn->text + at, sizeof sn->text - (size_t)at, "dt = %s\n", wb_number_text(dt));
        for (int k = 0; k < s->n && at < (int)sizeof sn->text; ++k)
            at += snprintf(sn->text + at, sizeof sn->text - (size_t)at, "%s = %s\n",
                           e->params[s->index[k]].name, wb_number_text(values[k]));
        snprintf(sn->note, sizeof sn->note, "Loaded by the scenario loader onto the walker's description.");
    }
    if ((sn = add(out, &n, max, WB_CALIB_SNIPPET_JSON, "json"))) {
        snprintf(sn->title, sizeof sn->title, "walkbench: calibrate.json's \"settings\", for `--settings FILE`");
        cJSON *j = cJSON_CreateObject();
        cJSON_AddItemToObject(j, "settings", wb_calib_settings_json(s, dt, values));
        char *text = cJSON_Print(j);
        snprintf(sn->text, sizeof sn->text, "%s\n", text ? text : "");
        free(text);
        cJSON_Delete(j);
        snprintf(sn->note, sizeof sn->note,
                 "`walkbench run|bench ... --settings calibrate.json` adds each as an engine setting (a later "
                 "--param or --dt wins).");
    }
    /* the engine's own (none for an engine without a snippets hook), from
     * the engine created with these values; those that do not carry every
     * fitted parameter are left out (a snippet is for the values fitted,
     * all of them) */
    if (!(dt > 0)) return n;
    wb_params prm;
    wb_engine eng;
    wb_error why = {{0}};
    if (fitted_params(s, d, dt, values, &prm, &why) != WB_OK || wb_engine_create(s->engine, d, &prm, &eng, &why) != WB_OK) {
        if ((sn = add(out, &n, max, WB_CALIB_SNIPPET_ENGINE, "txt"))) {
            snprintf(sn->title, sizeof sn->title, "%s: the engine's own settings", e->library);
            snprintf(sn->text, sizeof sn->text, "(not available)\n");
            snprintf(sn->note, sizeof sn->note, "The engine could not be built with these values: %.400s", why.msg);
        }
        return n;
    }
    wb_snippet own[WB_CALIB_MAX_SNIPPETS];
    const int nown = wb_engine_snippets(&eng, own, WB_CALIB_MAX_SNIPPETS);
    wb_engine_destroy(&eng);
    for (int k = 0; k < nown; ++k) {
        if (!carries_fit(s, &own[k]) || !(sn = add(out, &n, max, WB_CALIB_SNIPPET_ENGINE, own[k].lang))) continue;
        copy_text(sn, &own[k]);
    }
    return n;
}

/* A scenario section read back through the scenario loader: d's
 * description without this engine's settings, then the section. */
static int load_section(const wb_calib_space *s, const wb_desc *d, wb_calib_snippet *sn, wb_error *err)
{
    wb_desc base = *d;
    int m = 0;
    for (int i = 0; i < d->nsettings; ++i)
        if (strcmp(d->settings[i].engine, s->engine->name) != 0) base.settings[m++] = d->settings[i];
    base.nsettings = m;
    char *buf = NULL;
    size_t len = 0;
    FILE *f = open_memstream(&buf, &len);
    if (!f) return wb_fail(err, WB_ERR_NOMEM, "out of memory");
    wb_scenario_dump(f, &base);
    fprintf(f, "\n%s", sn->text);
    fclose(f);
    wb_desc back;
    int rc = wb_scenario_parse("snippet", buf, len, NULL, 0, &back, err);
    free(buf);
    wb_params prm;
    if (rc == WB_OK) rc = wb_params_resolve(s->engine, &back, &prm, err);
    for (int k = 0; rc == WB_OK && k < s->n; ++k) {
        if (!prm.given[s->index[k]])
            return wb_fail(err, WB_ERR_INPUT, "the section does not set %s", s->engine->params[s->index[k]].name);
        sn->value[k] = prm.v[s->index[k]];
    }
    return rc;
}

/* calibrate.json's settings read back through --settings' loader. */
static int load_json(const wb_calib_space *s, const wb_desc *d, wb_calib_snippet *sn, wb_error *err)
{
    char path[] = "/tmp/walkbench_settings_XXXXXX";
    const int fd = mkstemp(path); /* a name of our own, written over atomically */
    if (fd < 0) return wb_fail(err, WB_ERR_IO, "%s: cannot create: %s", path, strerror(errno));
    close(fd);
    wb_desc back = *d;
    back.nsettings = 0;
    int rc = wb_write_text(path, sn->text, err);
    if (rc == WB_OK) rc = wb_settings_load(path, &back, err);
    unlink(path);
    wb_params prm;
    if (rc == WB_OK) rc = wb_params_resolve(s->engine, &back, &prm, err);
    for (int k = 0; rc == WB_OK && k < s->n; ++k) sn->value[k] = prm.v[s->index[k]];
    return rc;
}

int wb_calib_snippet_load(const wb_calib_space *s, const wb_desc *d, wb_calib_snippet *sn, wb_error *err)
{
    sn->loaded = 0;
    if (sn->kind == WB_CALIB_SNIPPET_SECTION || sn->kind == WB_CALIB_SNIPPET_JSON) {
        if ((sn->kind == WB_CALIB_SNIPPET_SECTION ? load_section : load_json)(s, d, sn, err) != WB_OK) return WB_ERR_INPUT;
        sn->loaded = 1;
        return WB_OK;
    }
    /* the engine's own: its read-back, by the text alone */
    wb_snippet own;
    memset(&own, 0, sizeof own);
    memcpy(own.title, sn->title, sizeof own.title);
    memcpy(own.lang, sn->lang, sizeof own.lang);
    memcpy(own.text, sn->text, sizeof own.text);
    wb_params back;
    memset(&back, 0, sizeof back);
    if (wb_snippet_read(s->engine, &own, &back, err) != WB_OK) return WB_ERR_INPUT;
    for (int k = 0; k < s->n; ++k) {
        if (!back.given[s->index[k]])
            return wb_fail(err, WB_ERR_INPUT, "%s: carries no %s", sn->title, s->engine->params[s->index[k]].name);
        sn->value[k] = back.v[s->index[k]];
    }
    sn->loaded = 1;
    return WB_OK;
}
