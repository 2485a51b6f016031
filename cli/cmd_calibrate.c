/* walkbench calibrate — the fixed contact settings of a native-fixed mode
 * that best reproduce the reference (studies/calibrate.h). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "calibrate.h"
#include "cli_common.h"
#include "stop.h"
#include "commands.h"
#include "walkbench/fields.h"
#include "walkbench/report.h"

/* --weights' "KEY=W,KEY=W,..." over *w (keys length, period, normal,
 * friction, fall).  WB_OK, or WB_ERR_INPUT naming the option and the bad
 * item; *w is unchanged then. */
static int parse_weights(const char *text, wb_calib_weights *w, wb_error *err)
{
    static const char *const keys[] = {"length", "period", "normal", "friction", "fall"};
    wb_calib_weights out = *w;
    double *dst[] = {&out.length, &out.period, &out.normal, &out.friction, &out.fall};
    const char *p = text;
    while (*p) {
        const char *end = strchr(p, ',');
        const size_t n = end ? (size_t)(end - p) : strlen(p);
        char item[64];
        if (n == 0 || n >= sizeof item)
            return wb_fail(err, WB_ERR_INPUT, "--weights %s: expected KEY=W,... (keys length, period, normal, "
                                              "friction, fall)", text);
        memcpy(item, p, n);
        item[n] = '\0';
        char *eq = strchr(item, '=');
        int k = -1;
        if (eq) {
            *eq = '\0';
            for (int i = 0; i < 5; ++i)
                if (!strcmp(item, keys[i])) k = i;
        }
        double v = NAN;
        if (k < 0 || !eq || wb_number_parse(eq + 1, &v) != WB_NUMBER_OK || v < 0 || (k == 4 && !(v > 0)))
            return wb_fail(err, WB_ERR_INPUT,
                           "--weights: '%.*s': expected KEY=W with KEY one of length, period, normal, friction "
                           "(W >= 0) or fall (W > 0)", (int)n, p);
        *dst[k] = v;
        p += n + (end ? 1 : 0);
    }
    if (!(out.length + out.period + out.normal + out.friction > 0))
        return wb_fail(err, WB_ERR_INPUT, "--weights %s: the four figures' weights are all zero", text);
    *w = out;
    return WB_OK;
}

/* Prints the message of a value's parser (which begins with the value)
 * after the option that gave the value, as one wb_error holds it. */
static int refuse(const char *option, const wb_error *err)
{
    wb_error full = {{0}};
    wb_fail(&full, WB_ERR_INPUT, "%s %s", option, err->msg);
    fprintf(stderr, "walkbench calibrate: %s\n", full.msg);
    return EXIT_INPUT;
}

static int run(const cli_command *c, cli_args *a)
{
    const char *const *scen;
    const int nscen = cli_scenarios(a, &scen);
    if (nscen > WB_CALIB_MAX_SCEN) {
        fprintf(stderr, "walkbench calibrate: at most %d scenarios\n", WB_CALIB_MAX_SCEN);
        return EXIT_INPUT;
    }
    if (!a->engine) {
        fprintf(stderr, "walkbench calibrate: --engine is required: a native-fixed mode ('walkbench engines')\n");
        return EXIT_INPUT;
    }
    const wb_engine_ops *e = cli_engine(c, a);
    if (!e) return EXIT_INPUT;
    wb_error err = {{0}};
    wb_calib_space space;
    if (wb_calib_space_init(&space, e, NULL, 0, &err) != WB_OK) {
        fprintf(stderr, "walkbench calibrate: %s\n", err.msg);
        return EXIT_INPUT;
    }
    for (int b = 0; b < a->nbounds; ++b)
        if (wb_calib_space_bound(&space, a->bounds[b], &err) != WB_OK) return refuse("--bounds", &err);
    wb_calib_plan plan = {.engine = e, .fit_names = scen, .nfit = nscen, .weights = wb_calib_weights_default(),
                          .bounds = a->bounds, .nbounds = a->nbounds, .opts = wb_calib_opts_default(),
                          .jobs = cli_jobs(a), .time = (a->given & O_TIME) ? a->time : 0.0,
                          .progress = cli_progress_shown() ? 2 : 1,
                          .unit_timeout = cli_unit_timeout(a, CLI_UNIT_TIMEOUT)};
    if (a->weights && parse_weights(a->weights, &plan.weights, &err) != WB_OK) {
        fprintf(stderr, "walkbench calibrate: %s\n", err.msg);
        return EXIT_INPUT;
    }
    if (a->optimizer && wb_calib_method_parse(a->optimizer, &plan.opts.method, &err) != WB_OK)
        return refuse("--optimizer", &err);
    if (a->max_evals > 0) plan.opts.max_evals = (int)a->max_evals;
    if (a->nheldout == 1 && !strcmp(a->heldout[0], "none")) plan.no_heldout = 1;
    else {
        plan.heldout = a->heldout;
        plan.nheldout = a->nheldout;
    }
    wb_desc *descs = calloc((size_t)nscen, sizeof *descs);
    if (!descs) return EXIT_FAIL;
    for (int s = 0; s < nscen; ++s) {
        int rc = cli_load(c, a, scen[s], &descs[s]);
        if (!rc) rc = cli_apply_dt(c, a, e, &descs[s]);
        if (rc) {
            free(descs);
            return rc;
        }
    }
    plan.fit = descs;
    /* every --heldout a variant of the first scenario before any work (or
     * the output folder) */
    for (int i = 0; !plan.no_heldout && i < plan.nheldout; ++i)
        if (wb_calib_heldout_check(&descs[0], plan.heldout[i], &err) != WB_OK) {
            fprintf(stderr, "walkbench calibrate: %s\n", err.msg);
            free(descs);
            return EXIT_INPUT;
        }
    const char *out = a->out ? a->out : "calibrate-out";
    if (wb_mkdirs(out, &err) != WB_OK) {
        fprintf(stderr, "walkbench calibrate: %s\n", err.msg);
        free(descs);
        return EXIT_FAIL;
    }
    plan.workdir = out;
    wb_calib_result r;
    cli_stoppable(); /* SIGINT, SIGTERM: the pool ends its workers and removes its folder */
    int rc = wb_calib_run(&plan, &r, &err);
    if (rc != WB_OK && wb_stop_requested())
        rc = wb_fail(&err, WB_ERR_STOPPED, "stopped by %s; calibrate keeps nothing (it does not resume)",
                     wb_stop_name(wb_stop_requested()));
    if (rc != WB_OK) {
        fprintf(stderr, "walkbench calibrate: %s\n", err.msg);
        free(descs);
        return cli_exit(rc);
    }
    rc = wb_calib_write(&plan, &r, out, &err);
    free(descs);
    if (rc != WB_OK) {
        fprintf(stderr, "walkbench calibrate: %s\n", err.msg);
        wb_calib_result_free(&r);
        return EXIT_FAIL;
    }
    if (a->json) {
        rc = cli_print_file(out, "calibrate.json") ? EXIT_FAIL : 0;
    } else {
        printf("walkbench calibrate: %s at dt %g s, %d evaluations (%s) in %.0f s\n", e->name, r.dt, r.min.evals,
               r.min.stop, r.wall);
        for (int k = 0; k < r.space.n; ++k) {
            const wb_param_def *p = &e->params[r.space.index[k]];
            printf("  %-4s %.7g %s (static penetration %.4g)\n", p->name, r.fitted[k], p->unit, r.before[k]);
        }
        printf("  objective on the fitted scenarios %.4g -> %.4g", r.J_before, r.J_after);
        if (isfinite(r.J_held_before)) printf(", held out %.4g -> %.4g", r.J_held_before, r.J_held_after);
        printf("\n");
        for (int i = 0; i < r.ncases; ++i) {
            const wb_calib_case *k = &r.cases[i];
            printf("  %-8s %s: L %+.2f%% -> %+.2f%%, N %+.2f%% -> %+.2f%%%s\n", k->heldout ? "held out" : "fitted",
                   k->name, 100 * k->e_before.L, 100 * k->e_after.L, 100 * k->e_before.N, 100 * k->e_after.N,
                   k->after.verdict != WB_CAL_WALKS ? " (after: does not walk)" : "");
        }
    }
    fprintf(stderr, "walkbench calibrate: wrote %s/calibrate.md, calibrate.html, calibrate.json\n", out);
    wb_calib_result_free(&r);
    return rc;
}

const cli_command cli_cmd_calibrate = {
    .name = "calibrate",
    .synopsis = "[SCENARIO...] --engine E",
    .about =
        "Finds the fixed contact settings of a native-fixed mode (E: ode-native-fixed, bullet-native-fixed,\n"
        "bullet-mb-native-fixed, mujoco-native-fixed, any mode of that kind built in) that best reproduce the\n"
        "reference on the scenarios (default scenarios/table1.ini and scenarios/table2.ini) at the engine's\n"
        "dt (--dt): the parameters its table marks for calibration ('walkbench engines' lists them and their\n"
        "bounds), searched in the log domain within --bounds by NLopt's derivative-free --optimizer, each\n"
        "evaluation a whole run of every scenario in parallel on --jobs workers.  The objective: the mean\n"
        "over the scenarios of the weighted mean square of the relative errors of step length, step period,\n"
        "peak normal force and peak |friction| against the reference (--weights); a run that falls scores the\n"
        "fall weight.  Then the static-penetration settings and the fitted ones on the fitted scenarios and\n"
        "on held-out variants of the first (--heldout), side by side, and the fitted values as snippets (ODE\n"
        "dSurfaceParameters, Gazebo SDF, Bullet setContactStiffnessAndDamping, MuJoCo MJCF with solref in\n"
        "direct and standard form, a scenario section, calibrate.json), each read back.  Writes\n"
        "DIR/calibrate.json (its \"settings\" for --settings), DIR/calibrate.md, DIR/calibrate.html and the\n"
        "convergence plot (DIR: --out, default calibrate-out).  A progress line per evaluation on stderr.\n"
        "Exit status 0 when the calibration ran; 2 for bad arguments (an engine without a fixed native mode,\n"
        "bad bounds); 1 when it failed.\n",
    .options = O_ENGINE | O_SET | O_PARAM | O_SETTINGS | O_DT | O_TIME | O_JOBS | O_OUT | O_JSON | O_WEIGHTS |
               O_BOUNDS | O_EVALS | O_OPTIMIZER | O_HELDOUT | O_UNIT_TIMEOUT,
    .run = run,
};
