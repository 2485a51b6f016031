/* walkbench example: the exported MJCF walked by MuJoCo, with the paper's
 * stance/swing rule from the installed core.
 *
 *   walkbench export table1 --format mjcf --engine mujoco-native-fixed \
 *       --settings scenarios/calibrated/mujoco-native-fixed.json --out w.xml
 *   mujoco_walk w.xml table1.ini [T]
 *
 * The file holds the walker, its contact and its initial state (keyframe
 * 0).  What no file can hold is the rule that a foot carries load only in
 * stance: the swing foot of this walker passes the ground at mid-swing, so
 * a plain mj_step loop scuffs and trips.  Here the rule is walkbench's role
 * machine (walkbench::core, roles.h), driven by the core's run loop
 * (run.h), and installed in MuJoCo as its contact filter: a foot's contact
 * with the ground is dropped unless the rule loads it.  MuJoCo steps with
 * its own mj_step.  The program is an engine in the core's sense -- one
 * wb_engine_ops table (engine.h) -- so the run loop finds the heel strikes
 * and measures the gait exactly as `walkbench run` does: step length and
 * period equal `walkbench run`'s, and, classified as the bench classifies
 * an engine's gait, the bench's mujoco-native-fixed row at the same dt.
 *
 * SCENARIO is the description the file was exported from (the role machine
 * needs the legs' geometry and the run's settings).  Built against an
 * installed walkbench and MuJoCo either way (P: the install prefix):
 *   cmake -S examples -B ex -DCMAKE_PREFIX_PATH=P && cmake --build ex
 *   PKG_CONFIG_PATH=P/lib/pkgconfig make -f examples/Makefile mujoco_walk
 */
#include <stdio.h>
#include <stdlib.h>

#include <mujoco/mujoco.h>
#include <walkbench/adapter.h>
#include <walkbench/run.h>
#include <walkbench/scenario.h>

/* The walker in MuJoCo: the model from the file, its data, the ids the
 * filter needs, and the roles of the step being taken. */
typedef struct walker {
    mjModel *m;
    mjData *d;
    double dt;
    int foot[2], ground;
} walker;

static const char *file_path; /* the MJCF, for create */
static walker *now;           /* the walker stepping (MuJoCo's callbacks are global) */
static const wb_roles *now_roles;

/* MuJoCo's contact filter: 1 drops the pair.  Only a foot the rule loads
 * touches the ground. */
static int filter(const mjModel *m, mjData *d, int g1, int g2)
{
    (void)m;
    (void)d;
    for (int i = 0; i < 2; ++i)
        if ((g1 == now->foot[i] && g2 == now->ground) || (g2 == now->foot[i] && g1 == now->ground))
            return !wb_roles_loaded(now_roles, i);
    return 1;
}

static int create(const wb_engine_ops *self, const wb_desc *desc, const wb_params *p, void **content, wb_error *err)
{
    (void)self;
    (void)desc;
    (void)p;
    char msg[1000] = "";
    walker *w = calloc(1, sizeof *w);
    if (!w) return wb_fail(err, WB_ERR_NOMEM, "out of memory");
    w->m = mj_loadXML(file_path, NULL, msg, sizeof msg);
    if (!w->m) {
        free(w);
        return wb_fail(err, WB_ERR_INPUT, "%s: %s", file_path, msg);
    }
    w->d = mj_makeData(w->m);
    mj_resetDataKeyframe(w->m, w->d, 0); /* the initial state */
    w->dt = w->m->opt.timestep;
    w->ground = mj_name2id(w->m, mjOBJ_GEOM, "ground");
    w->foot[0] = mj_name2id(w->m, mjOBJ_GEOM, "foot1");
    w->foot[1] = mj_name2id(w->m, mjOBJ_GEOM, "foot2");
    mjcb_contactfilter = filter;
    *content = w;
    return WB_OK;
}

/* One mj_step, never past the run loop's stop time. */
static int advance(void *content, const wb_roles *roles, double t_stop, wb_located *ev, wb_error *err)
{
    (void)ev;
    (void)err;
    walker *w = content;
    const double left = t_stop - w->d->time;
    now = w;
    now_roles = roles;
    w->m->opt.timestep = (left > 0.0 && left <= 1e-12) ? left : wb_step_size(w->d->time, w->dt, t_stop);
    mj_step(w->m, w->d);
    w->m->opt.timestep = w->dt;
    return WB_OK;
}

/* qpos is the paper's q = (x0, y0, theta1, theta2), qvel its rates. */
static int state(const void *content, double *t, double q[4], double qd[4], wb_error *err)
{
    (void)err;
    const walker *w = content;
    *t = w->d->time;
    for (int k = 0; k < 4; ++k) {
        q[k] = w->d->qpos[k];
        qd[k] = w->d->qvel[k];
    }
    return WB_OK;
}

/* The contact force of the last step on each foot: the normal along the
 * ground's normal (+Y), the friction along +X (the contact frame's first
 * two axes). */
static int forces(const void *content, const wb_roles *roles, wb_foot_force out[2], wb_error *err)
{
    (void)roles;
    (void)err;
    const walker *w = content;
    for (int c = 0; c < w->d->ncon; ++c) {
        const mjContact *con = &w->d->contact[c];
        for (int i = 0; i < 2; ++i) {
            if (con->geom1 != w->foot[i] && con->geom2 != w->foot[i]) continue;
            mjtNum f[6];
            mj_contactForce(w->m, w->d, c, f);
            const double sign = con->geom2 == w->foot[i] ? 1.0 : -1.0; /* on geom2 */
            out[i].N += sign * f[0] * con->frame[1];
            out[i].f += sign * (f[0] * con->frame[0] + f[1] * con->frame[3] + f[2] * con->frame[6]);
            out[i].contacts++;
        }
    }
    return WB_OK;
}

static void destroy(void *content)
{
    walker *w = content;
    mj_deleteData(w->d);
    mj_deleteModel(w->m);
    free(w);
}

static const wb_engine_ops mujoco_from_file = {
    .name = "mujoco_walk", .summary = "an exported MJCF stepped by mj_step, the rule as its contact filter",
    .mode = WB_MODE_NATIVE_FIXED, .library = "MuJoCo", .version = "2.2",
    .create = create, .advance = advance, .state = state, .forces = forces, .destroy = destroy};

int main(int argc, char **argv)
{
    if (argc < 3) {
        fprintf(stderr, "usage: mujoco_walk MJCF SCENARIO [TIME]\n");
        return 2;
    }
    file_path = argv[1];
    wb_desc d;
    wb_error err = {{0}};
    if (wb_scenario_load(argv[2], NULL, 0, &d, &err) != WB_OK) {
        fprintf(stderr, "%s\n", err.msg);
        return 2;
    }
    wb_run_opts ro = wb_run_opts_default();
    ro.time = argc > 3 ? atof(argv[3]) : d.run.time;
    wb_result r;
    if (wb_run(&d, &mujoco_from_file, &ro, &r, &err) != WB_OK) {
        fprintf(stderr, "%s\n", err.msg);
        return 1;
    }
    printf("%s: %.3f s simulated, %d heel strikes, %s\n", argv[1], r.sim_time, r.strikes,
           r.fell ? r.fall_reason : "walking");
    printf("step_length_m %.17g\nstep_period_s %.17g\n", r.summary.step_length, r.summary.step_period);
    /* the gait as `walkbench bench` classifies an engine's: its period at a
     * relative tolerance of 1e-3 (a fixed step aliases the heel strike),
     * the figures over that last cycle -- the bench row's */
    const wb_gait_summary b = wb_gait_summarize(&r.gait, 1e-3);
    printf("bench_step_length_m %.17g\nbench_step_period_s %.17g\n", b.step_length, b.step_period);
    const int fell = r.fell;
    wb_result_free(&r);
    return fell ? 1 : 0;
}
