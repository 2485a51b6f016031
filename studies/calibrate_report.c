/* walkbench — a calibration's outputs (calibrate.h): calibrate.json for
 * scripts and `--settings`, calibrate.md and calibrate.html from the same
 * content (support/doc.h), and the convergence history (support/plot.h). */
#include <cjson/cJSON.h>
#include <math.h>
#include <plplot.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "calibrate.h"
#include "doc.h"
#include "export.h"
#include "plot.h"
#include "walkbench/reference.h"
#include "walkbench/report.h"

static const char *const VERDICTS[] = {"walks", "falls", "diverges", "error"};

static const char *set_name(const wb_calib_case *c) { return c->heldout ? "held out" : "fitted"; }

static const char *param_name(const wb_calib_space *s, int k) { return s->engine->params[s->index[k]].name; }

static const char *objective_text(const wb_calib_weights *w, char *buf, size_t len)
{
    snprintf(buf, len,
             "J = (1/n) sum over the n scenarios of S, S = (%g eL^2 + %g eT^2 + %g eN^2 + %g eF^2) / %g, where eX "
             "= (X - X_ref) / X_ref is the relative error of the step length L, the step period T, the peak "
             "normal force N and the peak |friction| F, each the mean over the last %d complete steps of a "
             "whole run (each step's peaks), against the reference's run of the same scenario; a run that "
             "falls (or an engine that fails) scores S = %g",
             w->length, w->period, w->normal, w->friction, w->length + w->period + w->normal + w->friction,
             WB_CALIB_STEPS, w->fall);
    return buf;
}

/* ---- JSON ---------------------------------------------------------------------------- */

static void add_num(cJSON *o, const char *k, double v)
{
    if (isfinite(v)) cJSON_AddNumberToObject(o, k, v);
    else cJSON_AddNullToObject(o, k);
}

/* The four figures of the comparison, each name with its suffix. */
static void four(cJSON *o, const char *const suffix[4], const double v[4])
{
    static const char *const names[4] = {"step_length", "step_period", "peak_normal", "peak_friction"};
    for (int m = 0; m < 4; ++m) {
        char key[48];
        snprintf(key, sizeof key, "%s%s", names[m], suffix[m]);
        add_num(o, key, v[m]);
    }
}

static cJSON *figures_json(const wb_calib_figures *f, const wb_calib_errors *e)
{
    cJSON *o = cJSON_CreateObject();
    cJSON_AddStringToObject(o, "verdict", VERDICTS[f->verdict]);
    if (f->why[0]) cJSON_AddStringToObject(o, "why", f->why);
    add_num(o, "fall_time_s", f->fall_time);
    cJSON_AddNumberToObject(o, "strikes", f->strikes);
    cJSON_AddNumberToObject(o, "gait_period", f->period);
    cJSON_AddNumberToObject(o, "steps_averaged", f->steps);
    static const char *const units[4] = {"_m", "_s", "_N", "_N"}, *const none[4] = {"", "", "", ""};
    const double x[4] = {f->L, f->T, f->N, f->F};
    four(o, units, x);
    if (e) {
        const double rel[4] = {e->L, e->T, e->N, e->F};
        four(cJSON_AddObjectToObject(o, "relative_error"), none, rel);
        add_num(o, "score", e->score);
    }
    return o;
}

static cJSON *result_json(const wb_calib_plan *p, const wb_calib_result *r)
{
    const wb_calib_space *s = &r->space;
    const wb_engine_ops *e = s->engine;
    cJSON *j = cJSON_CreateObject();
    cJSON_AddStringToObject(j, "engine", e->name);
    cJSON_AddItemToObject(j, "engine_table", wb_engine_json(e)); /* as `walkbench engines --json` lists it */
    add_num(j, "dt_s", r->dt);
    cJSON_AddStringToObject(j, "reference", p->reference ? p->reference->name : wb_engine_reference.name);
    cJSON *sc = cJSON_AddArrayToObject(j, "scenarios");
    for (int i = 0; i < p->nfit; ++i) cJSON_AddItemToArray(sc, cJSON_CreateString(p->fit_names[i]));
    cJSON_AddItemToObject(j, "settings", wb_calib_settings_json(s, r->dt, r->fitted));
    char text[1024];
    cJSON *ob = cJSON_AddObjectToObject(j, "objective");
    cJSON_AddStringToObject(ob, "definition", objective_text(&p->weights, text, sizeof text));
    cJSON *w = cJSON_AddObjectToObject(ob, "weights");
    const wb_calib_weights *pw = &p->weights;
    const char *const wk[] = {"length", "period", "normal", "friction", "fall"};
    const double wv[] = {pw->length, pw->period, pw->normal, pw->friction, pw->fall};
    for (int k = 0; k < 5; ++k) cJSON_AddNumberToObject(w, wk[k], wv[k]);
    add_num(ob, "fitted_before", r->J_before);
    add_num(ob, "fitted_after", r->J_after);
    add_num(ob, "heldout_before", r->J_held_before);
    add_num(ob, "heldout_after", r->J_held_after);
    add_num(ob, "first_scenario_after", r->cases[0].e_after.score);
    add_num(ob, "first_scenario_after_nudged_1e-12", r->nudged_score);
    cJSON *op = cJSON_AddObjectToObject(j, "optimizer");
    cJSON_AddStringToObject(op, "method", wb_calib_method_name(p->opts.method));
    wb_calib_stopping_rule(s, &p->opts, text, sizeof text);
    cJSON_AddStringToObject(op, "stopping_rule", text);
    cJSON_AddStringToObject(op, "stop", r->min.stop);
    cJSON_AddNumberToObject(op, "evaluations", r->min.evals);
    cJSON_AddNumberToObject(op, "nlopt_runs", r->min.runs);
    cJSON_AddNumberToObject(op, "best_evaluation", r->min.best_eval);
    cJSON_AddNumberToObject(op, "engine_runs", r->evals_runs);
    cJSON_AddNumberToObject(op, "workers", p->jobs);
    cJSON *ps = cJSON_AddArrayToObject(j, "parameters");
    for (int k = 0; k < s->n; ++k) {
        const wb_param_def *d = &e->params[s->index[k]];
        cJSON *o = cJSON_CreateObject();
        cJSON_AddStringToObject(o, "name", d->name);
        cJSON_AddStringToObject(o, "unit", d->unit);
        cJSON_AddNumberToObject(o, "lo", s->lo[k]);
        cJSON_AddNumberToObject(o, "hi", s->hi[k]);
        cJSON_AddBoolToObject(o, "log_domain", s->log[k]);
        add_num(o, "static_penetration", r->before[k]);
        add_num(o, "start", r->start[k]);
        cJSON_AddBoolToObject(o, "start_from_setting", r->start_given[k]);
        add_num(o, "fitted", r->fitted[k]);
        cJSON_AddItemToArray(ps, o);
    }
    cJSON *cs = cJSON_AddArrayToObject(j, "cases");
    for (int i = 0; i < r->ncases; ++i) {
        const wb_calib_case *c = &r->cases[i];
        cJSON *o = cJSON_CreateObject();
        cJSON_AddStringToObject(o, "scenario", c->name);
        cJSON_AddStringToObject(o, "set", set_name(c));
        cJSON_AddItemToObject(o, "reference", figures_json(&c->ref, NULL));
        cJSON_AddItemToObject(o, "before", figures_json(&c->before, &c->e_before));
        cJSON_AddItemToObject(o, "after", figures_json(&c->after, &c->e_after));
        cJSON_AddItemToArray(cs, o);
    }
    cJSON *ns = cJSON_AddArrayToObject(j, "notes");
    for (int i = 0; i < r->nnotes; ++i) cJSON_AddItemToArray(ns, cJSON_CreateString(r->notes[i]));
    cJSON *sn = cJSON_AddArrayToObject(j, "snippets");
    for (int i = 0; i < r->nsnippets; ++i) {
        const wb_calib_snippet *x = &r->snippets[i];
        cJSON *o = cJSON_CreateObject();
        cJSON_AddStringToObject(o, "title", x->title);
        cJSON_AddStringToObject(o, "language", x->lang);
        cJSON_AddStringToObject(o, "text", x->text);
        cJSON_AddStringToObject(o, "note", x->note);
        cJSON_AddBoolToObject(o, "read_back", x->loaded);
        cJSON *v = cJSON_AddObjectToObject(o, "values");
        for (int k = 0; k < s->n; ++k) add_num(v, param_name(s, k), x->value[k]);
        add_num(o, "max_relative_difference", x->max_rel);
        add_num(o, "score_on_first_scenario", x->score);
        cJSON_AddBoolToObject(o, "same_result", x->same);
        cJSON_AddItemToArray(sn, o);
    }
    cJSON *h = cJSON_AddArrayToObject(j, "history");
    for (int i = 0; i < r->min.evals; ++i) {
        cJSON *o = cJSON_CreateObject();
        cJSON_AddNumberToObject(o, "eval", i + 1);
        add_num(o, "J", r->min.f[i]);
        for (int k = 0; k < s->n; ++k) add_num(o, param_name(s, k), r->min.p[(size_t)i * s->n + k]);
        cJSON_AddItemToArray(h, o);
    }
    cJSON_AddNumberToObject(j, "wall_s", r->wall);
    return j;
}

/* ---- the convergence plot ------------------------------------------------------------------ */

typedef struct history_plot {
    const wb_calib_result *r;
} history_plot;

static void draw_history(void *user)
{
    const wb_calib_result *r = ((const history_plot *)user)->r;
    const wb_calib_space *s = &r->space;
    const int n = r->min.evals;
    double *x = malloc((size_t)n * sizeof *x), *y = malloc((size_t)n * sizeof *y), *b = malloc((size_t)n * sizeof *b);
    if (!x || !y || !b) goto done;
    double lo = HUGE_VAL, hi = -HUGE_VAL;
    for (int i = 0; i < n; ++i) {
        x[i] = i + 1;
        y[i] = log10(fmax(r->min.f[i], 1e-12));
        b[i] = i ? fmin(b[i - 1], y[i]) : y[i];
        lo = fmin(lo, y[i]);
        hi = fmax(hi, y[i]);
    }
    plcol0(1);
    plenv(0.5, n + 0.5, floor(lo), ceil(hi + 1e-9), 0, 20); /* log y */
    pllab("evaluation", "objective J", "each evaluation (points), the best so far (line)");
    plcol0(3);
    plpoin(n, x, y, 17);
    plcol0(2);
    plwidth(2);
    plline(n, x, b);
    plwidth(1);
    /* each parameter relative to the start, in decades */
    lo = -0.1, hi = 0.1;
    for (int i = 0; i < n; ++i)
        for (int k = 0; k < s->n; ++k) {
            const double v = log10(r->min.p[(size_t)i * s->n + k] / r->start[k]);
            lo = fmin(lo, v);
            hi = fmax(hi, v);
        }
    plcol0(1);
    /* headroom above the lines for the names, one line of text each */
    plenv(0.5, n + 0.5, lo - 0.05 * (hi - lo), hi + (0.1 + 0.09 * s->n) * (hi - lo), 0, 0);
    pllab("evaluation", "log10(parameter / start)", "the parameters evaluated");
    for (int k = 0; k < s->n; ++k) {
        for (int i = 0; i < n; ++i) y[i] = log10(r->min.p[(size_t)i * s->n + k] / r->start[k]);
        plcol0(2 + k % (WB_PLOT_NCOLOURS - 2));
        plline(n, x, y);
        plpoin(n, x, y, 1);
        plmtex("t", -1.5 - 1.2 * k, 0.97, 1.0, param_name(s, k));
    }
done:
    free(x);
    free(y);
    free(b);
}

/* ---- the report ------------------------------------------------------------------------------ */

static void pct(char *buf, size_t len, double e)
{
    if (isfinite(e)) snprintf(buf, len, "%+.2f %%", 100 * e);
    else snprintf(buf, len, "—");
}

static void verdict_cell(char *buf, size_t len, const wb_calib_figures *f)
{
    if (f->verdict == WB_CAL_FELL && isfinite(f->fall_time)) snprintf(buf, len, "falls at %.2f s", f->fall_time);
    else snprintf(buf, len, "%s", VERDICTS[f->verdict]);
}

static void errors_table(wb_doc *d, const wb_calib_result *r)
{
    static const char *const head[] = {"scenario",    "set",         "before",       "after",      "L before",
                                       "L after",     "T before",    "T after",      "N before",   "N after",
                                       "F before",   "F after", "S before",     "S after"};
    wb_doc_table(d, 14, head);
    for (int i = 0; i < r->ncases; ++i) {
        const wb_calib_case *c = &r->cases[i];
        char cell[14][64];
        snprintf(cell[0], sizeof cell[0], "%s", c->name);
        snprintf(cell[1], sizeof cell[1], "%s", set_name(c));
        verdict_cell(cell[2], sizeof cell[2], &c->before);
        verdict_cell(cell[3], sizeof cell[3], &c->after);
        const double eb[4] = {c->e_before.L, c->e_before.T, c->e_before.N, c->e_before.F};
        const double ea[4] = {c->e_after.L, c->e_after.T, c->e_after.N, c->e_after.F};
        for (int m = 0; m < 4; ++m) {
            pct(cell[4 + 2 * m], sizeof cell[0], eb[m]);
            pct(cell[5 + 2 * m], sizeof cell[0], ea[m]);
        }
        snprintf(cell[12], sizeof cell[12], "%.3g", c->e_before.score);
        snprintf(cell[13], sizeof cell[13], "%.3g", c->e_after.score);
        const char *row[14];
        for (int k = 0; k < 14; ++k) row[k] = cell[k];
        wb_doc_row(d, c->heldout ? "held" : NULL, row);
    }
    wb_doc_table_end(d);
}

static void params_table(wb_doc *d, const wb_calib_result *r)
{
    const wb_calib_space *s = &r->space;
    static const char *const head[] = {"parameter", "unit", "search bounds", "static penetration", "start",
                                       "fitted", "fitted / static"};
    wb_doc_table(d, 7, head);
    for (int k = 0; k < s->n; ++k) {
        const wb_param_def *p = &s->engine->params[s->index[k]];
        char c[7][96];
        snprintf(c[0], sizeof c[0], "`%s`", p->name);
        snprintf(c[1], sizeof c[1], "%s", p->unit);
        snprintf(c[2], sizeof c[2], "%g to %g%s", s->lo[k], s->hi[k], s->log[k] ? " (log)" : "");
        snprintf(c[3], sizeof c[3], "%.4g", r->before[k]);
        snprintf(c[4], sizeof c[4], "%.4g%s", r->start[k], r->start_given[k] ? " (a setting)" : "");
        snprintf(c[5], sizeof c[5], "**%.7g**", r->fitted[k]);
        snprintf(c[6], sizeof c[6], "%.3g", r->fitted[k] / r->before[k]);
        const char *row[7] = {c[0], c[1], c[2], c[3], c[4], c[5], c[6]};
        wb_doc_row(d, NULL, row);
    }
    wb_doc_table_end(d);
}

/* The whole walker of the first fitted scenario with the fitted settings,
 * as each model file the mode writes (export.h), beside the report:
 * DIR/model-<engine>.<ext>, linked from the snippets' section.  Writes
 * into links the Markdown links (empty: the mode writes none). */
static int model_files(const char *dir, const wb_calib_plan *p, const wb_calib_result *r, char *links, size_t len,
                       wb_error *err)
{
    const wb_calib_space *s = &r->space;
    links[0] = '\0';
    wb_desc d = p->fit[0];
    for (int k = 0; k < s->n; ++k) {
        char v[64];
        snprintf(v, sizeof v, "%.17g", r->fitted[k]);
        if (wb_desc_add_setting(&d, s->engine->name, param_name(s, k), v, "calibrate.json", err) != WB_OK)
            return WB_ERR_INPUT;
    }
    size_t at = 0;
    for (int f = 0; f < WB_NFORMATS; ++f) {
        const wb_model_opts o = {.format = (wb_model_format)f};
        char *text = NULL;
        wb_error why = {{0}};
        const int rc = wb_export_text(&d, s->engine, &o, &text, &why);
        if (rc == WB_ERR_UNSUPPORTED) continue;
        if (rc != WB_OK) return wb_fail(err, rc, "%s", why.msg);
        char name[160], path[4400];
        snprintf(name, sizeof name, "model-%s.%s", s->engine->name, wb_export_extension((wb_model_format)f));
        snprintf(path, sizeof path, "%s/%s", dir, name);
        const int wrc = wb_write_text(path, text, err);
        free(text);
        if (wrc != WB_OK) return WB_ERR_IO;
        if (at < len)
            at += (size_t)snprintf(links + at, len - at, "%s[%s](%s) (%s)", at ? ", " : "", name, name,
                                   wb_model_format_name((wb_model_format)f));
    }
    return WB_OK;
}

static void snippets_section(wb_doc *d, const wb_calib_plan *p, const wb_calib_result *r, const char *files)
{
    const wb_calib_space *s = &r->space;
    wb_doc_heading(d, 2, "Settings for your own setup");
    wb_doc_para(d, "The fitted values as a user of each tool sets them. Each snippet was read back from its text "
                   "(its numbers parsed as they are written, the scenario section and calibrate.json through "
                   "walkbench's own loaders), the values set on %s and run on %s again.",
                s->engine->name, p->fit_names[0]);
    if (files[0])
        wb_doc_para(d, "The whole walker of %s with these settings, ready to load in the engine's own loader "
                       "(`walkbench export`; the stance/swing rule is code beside it, docs/export.md): %s.",
                    p->fit_names[0], files);
    for (int i = 0; i < r->nsnippets; ++i) {
        const wb_calib_snippet *x = &r->snippets[i];
        wb_doc_heading(d, 3, "%s", x->title);
        wb_doc_code(d, x->lang, x->text);
        char vals[256] = "";
        for (int k = 0; k < s->n; ++k) {
            const size_t n = strlen(vals);
            snprintf(vals + n, sizeof vals - n, "%s%s = %.10g", k ? ", " : "", param_name(s, k), x->value[k]);
        }
        const double fitted = r->cases[0].e_after.score;
        if (x->loaded && x->same && x->max_rel == 0)
            wb_doc_para(d, "%s Read back: %s, the fitted values exactly; run on %s: S = %.6g, the fitted run's "
                           "to the bit: **the same result**.",
                        x->note, vals, p->fit_names[0], x->score);
        else if (x->loaded && x->same)
            wb_doc_para(d, "%s Read back: %s, the fitted values to round-off (largest relative difference "
                           "%.1e); run on %s: S = %.6g against the fitted %.6g (%+.2g %%): **the same parameters**, "
                           "the difference in S being the walk's sensitivity to a round-off change (see above).",
                        x->note, vals, x->max_rel, p->fit_names[0], x->score, fitted,
                        100 * (x->score - fitted) / fitted);
        else if (x->loaded)
            wb_doc_para(d, "%s Read back: %s (largest relative difference from the fitted %.1e); run on %s: "
                           "S = %.6g against %.6g: **NOT the same**.",
                        x->note, vals, x->max_rel, p->fit_names[0], x->score, fitted);
        else
            wb_doc_para(d, "%s", x->note);
    }
}

int wb_calib_write(const wb_calib_plan *p, const wb_calib_result *r, const char *dir, wb_error *err)
{
    const wb_calib_space *s = &r->space;
    const wb_engine_ops *e = s->engine;
    cJSON *j = result_json(p, r);
    char path[4200];
    snprintf(path, sizeof path, "%s/calibrate.json", dir);
    int rc = j ? wb_write_json(path, j, err) : wb_fail(err, WB_ERR_NOMEM, "out of memory");
    cJSON_Delete(j);
    if (rc != WB_OK) return rc;
    history_plot hp = {r};
    rc = wb_plot_page(dir, "calibrate_history", 1100, 420, 2, 1, draw_history, &hp, err);
    if (rc != WB_OK) return rc;

    wb_doc d;
    wb_doc_begin(&d, "walkbench calibrate", "tr.held td{background:#f4f4ff}");
    char dt[48] = "adaptive steps";
    if (r->dt > 0) snprintf(dt, sizeof dt, "dt = %g s", r->dt);
    wb_doc_heading(&d, 1, "Calibration of %s at %s", e->name, dt);
    char list[1024] = "";
    for (int i = 0; i < p->nfit; ++i) {
        const size_t n = strlen(list);
        snprintf(list + n, sizeof list - n, "%s`%s`", i ? ", " : "", p->fit_names[i]);
    }
    char params[256] = "";
    for (int k = 0; k < s->n; ++k) {
        const size_t n = strlen(params);
        snprintf(params + n, sizeof params - n, "%s`%s` [%s]", k ? ", " : "", param_name(s, k),
                 e->params[s->index[k]].unit);
    }
    wb_doc_para(&d,
                "%s (%s %s): %s. The fixed contact settings %s, set once as a user of a stock simulator sets "
                "them, fitted so that the engine reproduces the reference (%s) on %s. %d evaluations (%d engine "
                "runs, each scenario a whole run, in parallel on %d workers) and the validation took %.0f s.",
                e->name, e->library, e->version, e->summary, params,
                p->reference ? p->reference->name : wb_engine_reference.name, list, r->min.evals, r->evals_runs,
                p->jobs, r->wall);
    wb_doc_heading(&d, 2, "The fitted settings");
    params_table(&d, r);
    wb_doc_para(&d, "Reproduce any result with them: `walkbench run SCENARIO --engine %s --settings calibrate.json` "
                    "(or `walkbench bench ... --settings calibrate.json`).", e->name);

    wb_doc_heading(&d, 2, "Errors against the reference, before and after");
    wb_doc_para(&d, "*before*: the static-penetration settings (the mode's defaults: the law linearized at the "
                    "penetration of the whole weight on one foot); *after*: the fitted ones. Relative errors of "
                    "the step length L, step period T, peak normal force N and peak |friction| F, means over the "
                    "last %d steps; S is the scenario's score in the objective. *fitted*: the scenarios of the fit; "
                    "*held out*: variants it did not see, each from a settled state of the reference.", WB_CALIB_STEPS);
    errors_table(&d, r);
    char hb[32] = "—", ha[32] = "—";
    if (isfinite(r->J_held_before)) snprintf(hb, sizeof hb, "%.4g", r->J_held_before);
    if (isfinite(r->J_held_after)) snprintf(ha, sizeof ha, "%.4g", r->J_held_after);
    wb_doc_para(&d, "Mean score: fitted scenarios %.4g before, **%.4g after**; held out %s before, **%s after**.",
                r->J_before, r->J_after, hb, ha);
    for (int i = 0; i < r->nnotes; ++i) wb_doc_para(&d, "Not held out: %s.", r->notes[i]);

    wb_doc_heading(&d, 2, "The objective and the search");
    char text[1024];
    wb_doc_para(&d, "%s.", objective_text(&p->weights, text, sizeof text));
    wb_calib_stopping_rule(s, &p->opts, text, sizeof text);
    wb_doc_para(&d, "%s. Stopped: `%s` after %d evaluations in %d run%s of the method; the best at evaluation %d, "
                    "J = %.6g (the start: %.6g).",
                text, r->min.stop, r->min.evals, r->min.runs, r->min.runs == 1 ? "" : "s", r->min.best_eval,
                r->min.fbest, r->min.f[0]);
    const double S0 = r->cases[0].e_after.score;
    wb_doc_para(&d, "The objective's resolution: the fitted values changed by one part in 1e12 move S on %s from "
                    "%.6g to %.6g (%+.2g %%). A fixed contact's gait is not exactly periodic, and its steps "
                    "respond to a round-off change of a setting; the search's tolerance and the 7 digits of the "
                    "fitted values are well below what this resolution can tell apart.",
                p->fit_names[0], S0, r->nudged_score, 100 * (r->nudged_score - S0) / S0);
    wb_doc_figure(&d, dir, "calibrate_history", "Convergence history");
    char files[1024];
    const int mrc = model_files(dir, p, r, files, sizeof files, err);
    if (mrc != WB_OK) {
        wb_doc_free(&d);
        return mrc;
    }
    snippets_section(&d, p, r, files);
    return wb_doc_write(&d, dir, "calibrate", err);
}
