/* walkbench run — one scenario on one engine. */
#include <cjson/cJSON.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <unistd.h>

#include "anim.h"
#include "cli_common.h"
#include "commands.h"
#include "walkbench/report.h"
#include "walkbench/run.h"
#include "walkbench/scenario.h"

/* Seconds of the run that walker.html animates: its end. */
#define RUN_ANIM_SPAN 60.0

typedef struct sink {
    wb_atomic traj;
    int open;
    wb_anim_track anim; /* the frames of walker.html */
} sink;

static void on_sample(void *user, const wb_sample *s)
{
    sink *k = user;
    if (!k->open) return;
    if (!k->traj.error) wb_sample_csv_row(k->traj.f, s); /* after a failed write, commit says why */
    wb_anim_track_sample(&k->anim, s);
}

static void print_summary(const wb_desc *d, const wb_result *r)
{
    const wb_gait_summary *s = &r->summary;
    printf("walkbench: %s on %s", d->name, r->engine);
    for (int i = 0; i < r->nparams; ++i) printf("%s%s %s", i ? ", " : " (", r->param_name[i], r->param_value[i]);
    printf("%s\n", r->nparams ? ")" : "");
    if (r->diverged) printf("  DIVERGED: %s\n", r->diverge_reason);
    if (r->fell) printf("  FELL at t = %.4f s: %s\n", r->fall_time, r->fall_reason);
    printf("  simulated %.3f s: %d heel strikes, %d complete steps, ", r->sim_time, r->strikes, r->gait.nsteps);
    if (s->period)
        printf("period-%d gait (cycle spread %.2g, tolerance %g)\n", s->period, s->cycle_spread,
               d->run.period_tol);
    else if (isfinite(s->cycle_spread))
        printf("no periodic gait found (tolerance %g; smallest cycle spread %.2g, at period %d)\n",
               d->run.period_tol, s->cycle_spread, s->spread_period);
    else
        printf("no periodic gait found (tolerance %g; too few steps)\n", d->run.period_tol);
    if (s->cycle_steps > 0) {
        printf("  over the last %d step%s:\n", s->cycle_steps, s->cycle_steps > 1 ? "s" : "");
        printf("    step length    %.6f m      step period  %.6f s\n", s->step_length, s->step_period);
        printf("    speed          %.6f m/s    hip speed    %.6f m/s\n", s->speed, s->hip_speed);
        printf("    peak normal    %.3f N      peak friction %.3f N\n", s->peak_normal, s->peak_friction);
        printf("    double support %.6f s      slip: %s\n", s->double_support, s->slipped ? "yes" : "no");
        printf("    friction total variation %.3f N per step\n", s->friction_tv);
    }
    printf("  wall %.4f s (%.0fx real time)", r->wall_time, r->wall_time > 0 ? r->sim_time / r->wall_time : 0.0);
    for (int i = 0; i < r->nstats; ++i) printf("%s%s %g", i ? ", " : "; ", r->stats[i].name, r->stats[i].value);
    printf("\n");
}

/* Writes steps.csv, summary.json and walker.html beside the committed
 * trajectory. */
static int write_outputs(const char *out, sink *k, const wb_desc *d, const wb_result *r, const cJSON *j,
                         wb_error *err)
{
    char path[4096];
    if (wb_atomic_commit(&k->traj, err) != WB_OK) return WB_ERR_IO;
    k->open = 0;
    wb_atomic steps;
    snprintf(path, sizeof path, "%s/steps.csv", out);
    if (wb_atomic_open(&steps, path, err) != WB_OK) return WB_ERR_IO;
    wb_steps_csv(steps.f, r);
    if (wb_atomic_commit(&steps, err) != WB_OK) return WB_ERR_IO;
    snprintf(path, sizeof path, "%s/summary.json", out);
    if (wb_write_json(path, j, err) != WB_OK) return WB_ERR_IO;
    snprintf(path, sizeof path, "%s/walker.html", out);
    char title[400];
    snprintf(title, sizeof title, "%.250s on %s", d->name, r->engine);
    return wb_anim_page(path, title, d, &k->anim, 1, err);
}

static int run(const cli_command *c, cli_args *a)
{
    if (a->npositional != 1) {
        fprintf(stderr, "walkbench run: expected exactly one SCENARIO file (see 'walkbench run --help')\n");
        return EXIT_INPUT;
    }
    const wb_engine_ops *e = cli_engine(c, a);
    if (!e) return EXIT_INPUT;
    wb_desc d;
    int rc = cli_load(c, a, a->positional[0], &d);
    if (!rc) rc = cli_apply_dt(c, a, e, &d);
    if (rc) return rc;

    sink k = {0};
    wb_error err = {{0}};
    if (a->out) {
        char path[4096];
        snprintf(path, sizeof path, "%s/trajectory.csv", a->out);
        if (wb_mkdirs(a->out, &err) != WB_OK || wb_atomic_open(&k.traj, path, &err) != WB_OK) {
            fprintf(stderr, "walkbench run: %s\n", err.msg);
            return EXIT_FAIL;
        }
        k.open = 1;
        wb_sample_csv_header(k.traj.f);
        wb_anim_track_init(&k.anim, e->name, RUN_ANIM_SPAN);
    }
    /* --time and --steps into the description, so that its JSON is what ran */
    if (a->given & O_TIME) d.run.time = a->time;
    if (a->given & O_STEPS) {
        d.run.steps = (int)a->steps;
        d.run.time = 1e9; /* until the steps are done or it falls */
    }
    wb_run_opts ro = wb_run_opts_default();
    ro.on_sample = on_sample;
    ro.user = &k;
    if (cli_progress_shown()) ro.on_progress = cli_progress;
    wb_result r;
    rc = wb_run(&d, e, &ro, &r, &err);
    if (rc != WB_OK) {
        fprintf(stderr, "walkbench run: %s\n", err.msg);
        if (k.open) wb_atomic_abort(&k.traj);
        wb_anim_track_free(&k.anim);
        if (a->out) rmdir(a->out); /* only if we made it and it is empty */
        return cli_exit(rc);
    }
    rc = 0;
    cJSON *j = wb_result_json(&d, &r, 10);
    if (!j) {
        fprintf(stderr, "walkbench run: out of memory\n");
        rc = EXIT_FAIL;
    } else if (a->out && write_outputs(a->out, &k, &d, &r, j, &err) != WB_OK) {
        fprintf(stderr, "walkbench run: %s\n", err.msg);
        rc = EXIT_FAIL;
    }
    if (k.open) wb_atomic_abort(&k.traj);
    if (rc == 0 && a->json) {
        cli_print_json(j);
    } else if (rc == 0) {
        print_summary(&d, &r);
    }
    cJSON_Delete(j);
    wb_result_free(&r);
    wb_anim_track_free(&k.anim);
    return rc;
}

const cli_command cli_cmd_run = {
    .name = "run",
    .synopsis = "SCENARIO",
    .about = "Simulates SCENARIO on one engine.  The result: whether and why the walker fell, heel strikes,\n"
             "the gait period (1 to 8 steps; 0 = aperiodic), and over the last full gait cycle the mean step\n"
             "length [m], step period [s], speed [m/s], peak normal and friction force [N], double-support\n"
             "time [s] and slip; with the wall time, the engine's parameters and its statistics.  --out DIR\n"
             "writes DIR/trajectory.csv (t, q, qdot, N and f per foot, roles, events), DIR/steps.csv and\n"
             "DIR/summary.json, and DIR/walker.html: the walker animated on its ramp (legs, feet, contact\n"
             "forces; the run's last 60 s at 50 frames a second; self-contained, no network).  A progress\n"
             "bar is drawn on stderr when it is a terminal.\n"
             "'walkbench keys' lists every scenario key with its unit.\n",
    .options = O_ENGINE | O_SET | O_PARAM | O_SETTINGS | O_DT | O_TIME | O_STEPS | O_OUT | O_JSON,
    .run = run,
};
