/* walkbench — the walker in MuJoCo 2.2 (Debian 12's libmujoco-dev 2.2.2).
 *
 * The model is MJCF text written from the description and loaded from
 * memory (mujoco_model.c).  Reduced coordinates: qpos is exactly the
 * paper's q = (x0, y0, theta1, theta2), qvel its qd, and MuJoCo's mass
 * matrix is the paper's but for the hip's MJA_HIP_MASS_FLOOR when the
 * description has no hip mass, which the mass_matrix hook takes out (the
 * conformance suite holds it to the paper's).  The motion cannot leave the
 * plane: there is no degree of freedom out of it.
 *
 * Four modes, one create: the mode is the table's (self->mode).
 *
 *   mujoco-forced        the feet collide with nothing (contype =
 *                        conaffinity = 0, and the contact filter drops
 *                        their pairs); mjcb_passive applies the core's law
 *                        with mj_applyFT into qfrc_passive at each loaded
 *                        foot's lowest point, its velocity from mj_jac and
 *                        qvel.  The callback runs at every stage of every
 *                        integrator: Euler (semi-implicit, MuJoCo's
 *                        default), RK4 or implicit (parameter
 *                        `integrator`; implicit applies the callback's
 *                        force too, but its velocity derivative, which
 *                        makes it implicit, knows only MuJoCo's own
 *                        damping).
 *   mujoco-native        MuJoCo's soft contact for loaded feet, its
 *                        direct-form solref (-stiffness, -damping)
 *                        re-derived in mjcb_contactfilter before every
 *                        collision from the foot's penetration, scaled by
 *                        MuJoCo's own normalisation of the contact row
 *                        (mja_normalisation, mujoco_model.c) so that the
 *                        contact force is
 *                        k delta^3/2 + c delta^3/2 delta_dot (the core's
 *                        wb_native_spring, with its onset floor
 *                        `delta_floor`); solimp at its floor (1e-4, flat)
 *                        so that the impedance does not reshape it.
 *                        Parameters `cone`, `noslip_iterations`,
 *                        `impratio`.  The contact is explicit: the force of
 *                        a step is the law at the step's start.
 *   mujoco-native-fixed  the same contact with one spring kp and damper kd
 *                        for the whole run (default: the law linearized at
 *                        the static penetration of the whole weight), or
 *                        MuJoCo's own solref and solimp, in its table so
 *                        that a calibration can set them; kp and kd are
 *                        adapter.h's fitted rows (`walkbench calibrate`;
 *                        its MJCF snippets: mujoco_snippets.c).
 *   mujoco-default       MuJoCo's contact as a new user gets it: default
 *                        solref (0.02, 1) and solimp (0.9, 0.95, 0.001,
 *                        0.5, 2), friction mu_d, the elliptic cone; only
 *                        the role machine added (the contact filter drops
 *                        unloaded feet).
 *
 * Every mode but mujoco-forced reports the contact it gave MuJoCo through
 * native_constants (engine.h; the names in mujoco_engine.h): the
 * calibration's MJCF snippets are written from it.
 *
 * The native modes carry WB_ENGINE_SOFT_FRICTION: MuJoCo's friction is its
 * soft cone, coupled to the normal force (docs/engines.md, "The friction
 * cone").
 *
 * MuJoCo 2.2.2 facts this file depends on, read in its source
 * (engine_core_constraint.c, engine_collision_driver.c, engine_forward.c):
 *   - mjcb_passive, mjcb_contactfilter, mju_user_error and mju_user_warning
 *     are process-global; they are installed once and find the engine
 *     through thread-local state (tl_bind), set around every MuJoCo call.
 *   - A contact filter replaces contype/conaffinity filtering altogether,
 *     and receives a const model: the foot's solref is written through the
 *     engine's own (non-const) pointer to the same model, and read by the
 *     collision right after the filter.
 *   - Direct-form solrefs of two geoms combine by min, standard ones by
 *     solmix: the feet have priority 1, so theirs (and their friction) are
 *     the contact's.
 *   - solimp is clamped to [1e-4, 0.9999] and its power to >= 1.
 *   - mj_step2 integrates RK4 as Euler: only mj_step is used.
 *   - The implicit integrator does apply callback forces (qfrc_smooth
 *     holds qfrc_passive), explicitly: its qDeriv (mjd_smooth_vel) does not
 *     know them.  Measured: forced Table I walks, L within 0.04 % of
 *     Euler's.
 *   - After mj_step the kinematics, contacts and constraint forces describe
 *     the state at the step's start (Euler), which is what the native
 *     read-back wants.
 *   - mju_error exits the process by default: the handler here jumps back
 *     (longjmp) to the one recovery point, mja_guarded(), under which
 *     every hook makes its MuJoCo calls, and the error is the hook's
 *     failure with MuJoCo's message.  MuJoCo's own check of bad
 *     qpos/qvel/qacc resets the state silently (with a warning): that
 *     warning is a failure too.
 */
#include <math.h>
#include <pthread.h>
#include <setjmp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "mujoco_internal.h"
#include "walkbench/geometry.h"
#include "walkbench/law.h"
#include "walkbench/model_file.h"

#ifndef WB_MUJOCO_VERSION
#define WB_MUJOCO_VERSION "unknown"
#endif

/* ---- MuJoCo's process-global hooks, routed through thread-local state ---- */

typedef struct binding {
    mja_eng *E;
    const wb_roles *roles;
} binding;

static _Thread_local binding tl_bind;
static _Thread_local jmp_buf *mja_jump;
static _Thread_local char mja_msg[WB_ERROR_LEN];
static _Thread_local char mja_warn[WB_ERROR_LEN];

static void on_error(const char *msg)
{
    snprintf(mja_msg, sizeof mja_msg, "MuJoCo error: %s", msg);
    if (mja_jump) longjmp(*mja_jump, 1);
    /* No recovery point (no MuJoCo call of this adapter is outside
     * mja_guarded): returning lets MuJoCo carry on, which beats its exit(). */
}

static void on_warning(const char *msg)
{
    /* kept for the failure message; MuJoCo would print it and append it
     * to MUJOCO_LOG.TXT in the working directory */
    snprintf(mja_warn, sizeof mja_warn, "%s", msg);
}

static void cb_passive(const mjModel *m, mjData *d);
static int cb_filter(const mjModel *m, mjData *d, int g1, int g2);

static pthread_once_t mja_once = PTHREAD_ONCE_INIT;

static void mja_init_once(void)
{
    mju_user_error = on_error;
    mju_user_warning = on_warning;
    mjcb_passive = cb_passive;
    mjcb_contactfilter = cb_filter;
}

/* Runs body(arg, err) with MuJoCo's error handler jumping back here: its
 * return, or for an mju_error from any depth of MuJoCo inside it
 * WB_ERR_SOLVER with MuJoCo's message ("MuJoCo error: ...", after "NAME: "
 * when name is given).  The callbacks' binding is what it was before.
 * body is a function of its own, so that nothing it changes lives in a
 * frame setjmp returns to. */
static int mja_guarded(const char *name, int (*body)(void *arg, wb_error *err), void *arg, wb_error *err)
{
    jmp_buf here, *outer = mja_jump;
    const binding before = tl_bind;
    mja_jump = &here;
    if (setjmp(here)) {
        mja_jump = outer;
        tl_bind = before;
        if (name) return wb_fail(err, WB_ERR_SOLVER, "%s: %s", name, mja_msg);
        return wb_fail(err, WB_ERR_SOLVER, "%s", mja_msg);
    }
    const int rc = body(arg, err);
    mja_jump = outer;
    return rc;
}

/* The fault hook's failure at `call` (mja_fault): MuJoCo's own check of
 * its data stack fires inside MuJoCo (mj_stackAlloc's mju_error, "Stack
 * overflow").  advance() hands mj_step a data whose stack is used up, so
 * that its first allocation fails; state() and forces(), which read what
 * MuJoCo holds, ask the probe's stack for more than it has. */
static void faulted(const mja_eng *E, wb_engine_call call)
{
    if (E->fault != 1 + (int)call) return;
    if (call == WB_CALL_ADVANCE)
        E->data->pstack = E->data->nstack;
    else
        mj_stackAlloc(E->probe, E->probe->nstack + 1);
}

/* ---- contact geometry, through MuJoCo's kinematics ---------------------------- */

static int foot_of_geom(const mja_eng *E, int g)
{
    return g == E->foot_geom[0] ? 0 : g == E->foot_geom[1] ? 1 : -1;
}

/* The paper's q (or its rate) from MuJoCo's qpos (or qvel), and back.  The
 * same for a model of mja_walker_xml's (the hip on two slides, each leg a
 * hinge: qpos is q); for a model compiled from the URDF (leg 1 on MuJoCo's
 * planar joint, three joints of its own, leg 2 hinged on leg 1: its angle
 * theta2 - theta1), E->relative.  Linear, so rates map alike. */
static void to_paper(const mja_eng *E, const mjtNum *raw, double q[4])
{
    for (int k = 0; k < MJA_NV; ++k) q[k] = raw[k];
    if (E->relative) q[3] = raw[2] + raw[3];
}

static void to_raw(const mja_eng *E, const double q[4], mjtNum *raw)
{
    for (int k = 0; k < MJA_NV; ++k) raw[k] = q[k];
    if (E->relative) raw[3] = q[3] - q[2];
}

/* Foot i's contact with the ground in d's kinematics: the round foot from
 * its geom's centre (MuJoCo's sphere-plane collision, exactly), other
 * shapes from the core's geometry module.  Returns 1 when in the ground. */
static int foot_contact(const mja_eng *E, const mjData *d, int i, wb_ground_contact *gc)
{
    if (E->d.foot.shape == WB_FOOT_SPHERE) {
        const double *c = d->geom_xpos + 3 * E->foot_geom[i], r = E->d.leg[i].r;
        gc->depth = r - c[1];
        gc->point[0] = c[0];
        gc->point[1] = c[1] - r;
        gc->point[2] = c[2];
        gc->normal[0] = gc->normal[2] = 0.0;
        gc->normal[1] = 1.0;
        return gc->depth > 0.0;
    }
    const int b = E->leg_body[i];
    /* the core's body frame is at the centre of mass (xipos); MuJoCo's
     * inertial frame has the body's axes (diagonal inertia, no rotation) */
    return wb_foot_ground_contact(&E->d, i, d->xipos + 3 * b, d->xmat + 9 * b, 0, gc) == 1;
}

/* Velocity [m/s] of leg i's material point at p, in d's kinematics, with
 * velocities qvel. */
static void point_velocity(const mja_eng *E, const mjData *d, int i, const double p[3], const double *qvel,
                           double v[3])
{
    mjtNum jacp[3 * MJA_NV];
    mj_jac(E->m, d, jacp, NULL, p, E->leg_body[i]);
    for (int r = 0; r < 3; ++r) {
        v[r] = 0.0;
        for (int k = 0; k < MJA_NV; ++k) v[r] += jacp[r * MJA_NV + k] * qvel[k];
    }
}

/* The core's two queries (adapter.h's wb_leg_probe) on one mjData: its
 * kinematics, and the velocities qvel (the state's, or a step's start). */
typedef struct mja_view {
    const mja_eng *E;
    const mjData *d;
    const double *qvel;
} mja_view;

static int probe_contact(const void *engine, int leg, wb_ground_contact *gc)
{
    const mja_view *P = engine;
    return foot_contact(P->E, P->d, leg, gc);
}

static void probe_point_vel(const void *engine, int leg, const double p[3], double v[3])
{
    const mja_view *P = engine;
    point_velocity(P->E, P->d, leg, p, P->qvel, v);
}

/* The law at foot i in d's kinematics and state (adapter.h's
 * wb_forced_law): 1 when it acts, with gc its contact and F the world force
 * to apply at gc->point. */
static int forced_law(const mja_eng *E, const mjData *d, const wb_roles *roles, int i, wb_foot_force *ff,
                      wb_ground_contact *gc, double F[3])
{
    const mja_view P = {E, d, d->qvel};
    const wb_leg_probe probe = {probe_contact, probe_point_vel, &P};
    double q[4];
    to_paper(E, d->qpos, q);
    return wb_forced_law(&E->d, roles, i, q, &probe, ff, gc, F);
}

/* What the engine reports of a foot with no contact force: its clearance
 * at qpos, its lowest point's velocity with qvel (MuJoCo's, in d's
 * kinematics). */
static wb_foot_force free_foot(const mja_eng *E, const mjData *d, int i, const double *qpos, const double *qd)
{
    const mja_view P = {E, d, qd};
    const wb_leg_probe probe = {probe_contact, probe_point_vel, &P};
    const wb_roles none = {.role = {WB_SWING, WB_SWING}}; /* not loaded: the law does not act */
    wb_foot_force ff;
    double q[4];
    to_paper(E, qpos, q);
    wb_forced_law(&E->d, &none, i, q, &probe, &ff, NULL, NULL);
    return ff;
}

/* ---- the callbacks ------------------------------------------------------------ */

static mja_eng *bound(const mjData *d)
{
    mja_eng *E = tl_bind.E;
    return (E && (d == E->data || d == E->probe)) ? E : NULL;
}

static void cb_passive(const mjModel *m, mjData *d)
{
    mja_eng *E = bound(d);
    if (!E || E->mode != WB_MODE_FORCED) return;
    for (int i = 0; i < 2; ++i) {
        wb_foot_force ff;
        wb_ground_contact gc;
        double F[3]; /* N along the ground's normal, the friction along +X */
        if (forced_law(E, d, tl_bind.roles, i, &ff, &gc, F) && ff.N > 0)
            mj_applyFT(m, d, F, NULL, gc.point, E->leg_body[i], d->qfrc_passive);
    }
}

/* Foot i's penetration in d's kinematics [m] (> 0: in the ground). */
static double foot_depth(const mja_eng *E, const mjData *d, int i)
{
    wb_ground_contact gc;
    return foot_contact(E, d, i, &gc) ? gc.depth : 0.0;
}

/* The contact filter: only a loaded foot against the ground; for
 * mujoco-native, the foot's solref for this collision. */
static int cb_filter(const mjModel *m, mjData *d, int g1, int g2)
{
    (void)m;
    mja_eng *E = bound(d);
    if (!E || E->mode == WB_MODE_FORCED) return 1;
    const int i = foot_of_geom(E, g1) >= 0 ? foot_of_geom(E, g1) : foot_of_geom(E, g2);
    const int other = foot_of_geom(E, g1) >= 0 ? g2 : g1;
    if (i < 0 || other != E->ground_geom) return 1;
    if (!E->d.contact.enabled || !wb_roles_loaded(tl_bind.roles, i)) return 1;
    if (E->mode == WB_MODE_NATIVE) {
        /* the law's spring and damper at this penetration (adapter.h's
         * onset policy); no spring, no contact */
        double kp, kd;
        if (!wb_native_spring(&E->d.contact, foot_depth(E, d, i), E->delta_floor, &kp, &kd)) return 1;
        /* direct form: K = -solref[0] / dmax^2, B = -solref[1] / dmax;
         * mja_normalisation turns them into force per metre and per m/s */
        mjtNum *sr = E->m->geom_solref + mjNREF * E->foot_geom[i];
        sr[0] = -kp * E->norm[i];
        sr[1] = -kd * E->norm[i];
    }
    return 0;
}

/* ---- parameters ---------------------------------------------------------------- */

static const char *const mja_integrators[] = {"euler", "rk4", "implicit", NULL};
static const char *const mja_cones[] = {"pyramidal", "elliptic", NULL};

#define P_DT(DT)                                                                                   \
    {.name = "dt", .unit = "s", .type = WB_PARAM_REAL, .def = DT, .lo = 1e-7, .hi = 0.05,           \
     .help = "fixed time step (MuJoCo's timestep)"}
#define P_CONE(DEF)                                                                                \
    {.name = "cone", .unit = "-", .type = WB_PARAM_CHOICE, .def = DEF, .choices = mja_cones,       \
     .help = "MuJoCo's friction cone"}
#define P_NOSLIP(DEF)                                                                              \
    {.name = "noslip_iterations", .unit = "-", .type = WB_PARAM_INT, .def = DEF, .lo = 0, .hi = 1000, \
     .help = "iterations of MuJoCo's no-slip solver after the main one (0: off)"}
#define P_IMPRATIO                                                                                 \
    {.name = "impratio", .unit = "-", .type = WB_PARAM_REAL, .def = 1, .lo = 1e-3, .hi = 1e6,       \
     .help = "MuJoCo's ratio of frictional to normal impedance (stiffens the soft friction)"}

#define MJA_FORCED_PARAMS \
    P_DT(WB_MUJOCO_FORCED_DT), \
    {.name = "integrator", .unit = "-", .type = WB_PARAM_CHOICE, .def = 0, .choices = mja_integrators, \
     .help = "euler: MuJoCo's semi-implicit Euler; rk4: its 4th-order Runge-Kutta (the law at every stage); " \
             "implicit: implicit in velocity, the law explicit (its derivative does not see callbacks)"}
static const wb_param_def mja_forced_params[] = {MJA_FORCED_PARAMS};
static const wb_param_def mja_native_params[] = {
    P_DT(WB_MUJOCO_NATIVE_DT),
    P_CONE(0),
    P_NOSLIP(10),
    P_IMPRATIO,
    {.name = "delta_floor", .unit = "m", .type = WB_PARAM_REAL, .def = WB_NATIVE_DELTA_FLOOR, .lo = 0.0,
     .hi = 1e-3, .help = "the spring and damper are the law's at max(delta, delta_floor) (adapter.h)"},
};
#define MJA_FIXED_PARAMS \
    P_DT(WB_MUJOCO_NATIVE_DT), \
    P_CONE(0), \
    P_NOSLIP(10), \
    P_IMPRATIO, \
    /* fitted by `walkbench calibrate` (adapter.h); the solref is (-kp, -kd) \
     * times the contact row's normalisation */ \
    WB_NATIVE_FIXED_KP_PARAM, \
    WB_NATIVE_FIXED_KD_PARAM, \
    /* MuJoCo's own contact parameters, for a calibration or a user's values */ \
    {.name = "solref0", .unit = "-", .type = WB_PARAM_REAL, .def = NAN, .lo = -1e15, .hi = 1e15, \
     .help = "MuJoCo's solref[0] as is (< 0: -stiffness, direct; > 0: time constant [s]); " \
             "default from kp (-kp times the contact row's normalisation)"}, \
    {.name = "solref1", .unit = "-", .type = WB_PARAM_REAL, .def = NAN, .lo = -1e15, .hi = 1e15, \
     .help = "MuJoCo's solref[1] as is (< 0: -damping, direct; > 0: damping ratio); default from kd"}, \
    {.name = "dmin", .unit = "-", .type = WB_PARAM_REAL, .def = MJA_IMP_FLOOR, .lo = MJA_IMP_FLOOR, .hi = 0.9999, \
     .help = "solimp[0], the impedance at zero penetration (default MuJoCo's floor, 1e-4)"}, \
    {.name = "dmax", .unit = "-", .type = WB_PARAM_REAL, .def = MJA_IMP_FLOOR, .lo = MJA_IMP_FLOOR, .hi = 0.9999, \
     .help = "solimp[1], the impedance at penetration >= width (default 1e-4: a flat impedance)"}, \
    {.name = "width", .unit = "m", .type = WB_PARAM_REAL, .def = 0.001, .lo = 0.0, .hi = 1.0, \
     .help = "solimp[2], the penetration over which the impedance goes from dmin to dmax"}, \
    {.name = "midpoint", .unit = "-", .type = WB_PARAM_REAL, .def = 0.5, .lo = MJA_IMP_FLOOR, .hi = 0.9999, \
     .help = "solimp[3]"}, \
    {.name = "power", .unit = "-", .type = WB_PARAM_REAL, .def = 2, .lo = 1, .hi = 1000, \
     .help = "solimp[4] (MuJoCo clamps it to >= 1)"}
static const wb_param_def mja_fixed_params[] = {MJA_FIXED_PARAMS};
#define MJA_DEFAULT_PARAMS \
    P_DT(WB_MUJOCO_DEFAULT_DT), \
    P_CONE(1)
static const wb_param_def mja_default_params[] = {MJA_DEFAULT_PARAMS};

/* The modes built from their own MJCF (from_file): their twins' parameters
 * and how the file writes the legs' inertias (wb_model_opts). */
static const char *const mja_inertias[] = {"principal", "tilted", NULL};
#define P_INERTIA                                                                                  \
    {.name = "inertia", .unit = "-", .type = WB_PARAM_CHOICE, .def = 0, .choices = mja_inertias,     \
     .help = "how the file writes each leg's inertia: principal (as in code), or tilted 90 degrees about X " \
             "with moments (1.5J, J, 1.5J) -- the same walker, for checking the loader's rotation"}
static const wb_param_def mja_forced_file_params[] = {MJA_FORCED_PARAMS, P_INERTIA};
static const wb_param_def mja_fixed_file_params[] = {MJA_FIXED_PARAMS, P_INERTIA};
static const wb_param_def mja_default_file_params[] = {MJA_DEFAULT_PARAMS, P_INERTIA};

/* Parameter `name` of e from p, or fallback when e has none. */
static double param(const wb_engine_ops *e, const wb_params *p, const char *name, double fallback)
{
    const int i = wb_param_index(e, name);
    return i < 0 ? fallback : p->v[i];
}


/* ---- create / destroy ------------------------------------------------------------ */

static void mja_destroy(void *content)
{
    mja_eng *E = content;
    if (!E) return;
    if (tl_bind.E == E) tl_bind = (binding){0};
    if (E->probe) mj_deleteData(E->probe);
    if (E->data) mj_deleteData(E->data);
    if (E->m) mj_deleteModel(E->m);
    free(E);
}

/* Puts the description's initial state into md. */
static void initial_state(const mja_eng *E, mjData *md)
{
    const wb_initial *in = &E->d.init;
    const double q[4] = {in->x0, in->y0, in->theta1, in->theta2}, qd[4] = {in->vx0, in->vy0, in->omega1, in->omega2};
    to_raw(E, q, md->qpos);
    to_raw(E, qd, md->qvel);
}

/* What create's MuJoCo calls (build_model) work from. */
typedef struct mja_building {
    mja_eng *E;
    const wb_engine_ops *self;
    const wb_params *prm;
    const char *xml;     /* the walker's MJCF */
    mja_build o;
    double s0, s1;       /* native-fixed's solref0, solref1 (NaN: from kp, kd) */
} mja_building;

/* E's data, probe and the ids and constants found in its model E->m
 * (after a compile), in the initial state. */
static int adopt_model(mja_eng *E, const mja_build *o, wb_error *err)
{
    const char *name = E->name;
    if (E->probe) mj_deleteData(E->probe);
    if (E->data) mj_deleteData(E->data);
    E->data = mj_makeData(E->m);
    E->probe = mj_makeData(E->m);
    if (!E->data || !E->probe) return wb_fail(err, WB_ERR_NOMEM, "%s: out of memory", name);
    /* by name; a model compiled from URDF names no geom: the ground is
     * then the world's geom (MuJoCo fuses the fixed ground link into it),
     * each foot its leg's */
    E->ground_geom = mj_name2id(E->m, mjOBJ_GEOM, "ground");
    if (E->ground_geom < 0 && E->m->body_geomnum[0] == 1) E->ground_geom = E->m->body_geomadr[0];
    for (int i = 0; i < 2; ++i) {
        char nm[16];
        snprintf(nm, sizeof nm, "leg%d", i + 1);
        E->leg_body[i] = mj_name2id(E->m, mjOBJ_BODY, nm);
        snprintf(nm, sizeof nm, "foot%d", i + 1);
        E->foot_geom[i] = mj_name2id(E->m, mjOBJ_GEOM, nm);
        if (E->foot_geom[i] < 0 && E->leg_body[i] >= 0 && E->m->body_geomnum[E->leg_body[i]] == 1)
            E->foot_geom[i] = E->m->body_geomadr[E->leg_body[i]];
        if (E->foot_geom[i] < 0 || E->leg_body[i] < 0 || E->ground_geom < 0)
            return wb_fail(err, WB_ERR_SOLVER, "%s: the model has no body leg%d, geom foot%d or geom ground", name,
                           i + 1, i + 1);
        E->norm[i] = mja_normalisation(E->m, E->leg_body[i], E->d.contact.mud, o->elliptic, o->impratio);
    }
    if (E->m->nq != MJA_NV || E->m->nv != MJA_NV)
        return wb_fail(err, WB_ERR_SOLVER, "%s: the model has %d coordinates, expected %d", name, E->m->nq, MJA_NV);
    E->relative = E->m->body_jntnum[E->leg_body[0]] == 3; /* leg 1 on URDF's planar joint */
    E->hip_floor = mj_name2id(E->m, mjOBJ_BODY, "hip") >= 0 && !(E->d.M > 0);
    initial_state(E, E->data);
    initial_state(E, E->probe);
    memcpy(E->q0, E->data->qpos, sizeof E->q0);
    memcpy(E->qd0, E->data->qvel, sizeof E->qd0);
    for (int k = 0; k < mjNWARNING; ++k) E->warnings[k] = E->data->warning[k].number;
    return WB_OK;
}

/* The model and its data from the MJCF, in the initial state. */
static int build_model(void *arg, wb_error *err)
{
    const mja_building *b = arg;
    mja_eng *E = b->E;
    char msg[1000];
    E->m = mja_load_xml(b->xml, msg, sizeof msg);
    if (!E->m) return wb_fail(err, WB_ERR_INPUT, "%s: MuJoCo cannot build this walker: %s", E->name, msg);
    const int rc = adopt_model(E, &b->o, err);
    if (rc != WB_OK) return rc;
    /* native-fixed: the linearized law at the static penetration under the
     * walker's whole weight, delta0 = (m g cos(gamma) / k)^(2/3) */
    wb_native_fixed_spring(&E->d, &E->kp0, &E->kd0);
    E->delta_floor = param(b->self, b->prm, "delta_floor", 0.0);
    if (E->mode == WB_MODE_NATIVE_FIXED) {
        /* kp and kd in N/m and N s/m, or MuJoCo's own solref and solimp */
        const double kp = param(b->self, b->prm, "kp", NAN), kd = param(b->self, b->prm, "kd", NAN);
        if (!isnan(kp)) E->kp0 = kp;
        if (!isnan(kd)) E->kd0 = kd;
        const char *const imp[5] = {"dmin", "dmax", "width", "midpoint", "power"};
        for (int i = 0; i < 2; ++i) {
            mjtNum *sr = E->m->geom_solref + mjNREF * E->foot_geom[i];
            sr[0] = isnan(b->s0) ? -E->kp0 * E->norm[i] : b->s0;
            sr[1] = isnan(b->s1) ? -E->kd0 * E->norm[i] : b->s1;
            for (int k = 0; k < 5; ++k)
                E->m->geom_solimp[mjNIMP * E->foot_geom[i] + k] = param(b->self, b->prm, imp[k], 0);
        }
    }
    return WB_OK;
}

/* ---- the model file ------------------------------------------------------------ */

/* The MJCF of the walker as E built it: the in-code text with the feet's
 * solref and solimp as E's model holds them (a native-fixed mode's are
 * set after compiling), the initial state as a keyframe and a header
 * saying what the file does not carry.  NULL: out of memory. */
static char *mjcf_of(const mja_eng *E, int tilted)
{
    double solref[2][2], solimp[2][5];
    for (int i = 0; i < 2; ++i) {
        for (int k = 0; k < 2; ++k) solref[i][k] = E->m->geom_solref[mjNREF * E->foot_geom[i] + k];
        for (int k = 0; k < 5; ++k) solimp[i][k] = E->m->geom_solimp[mjNIMP * E->foot_geom[i] + k];
    }
    char fixed[600];
    snprintf(fixed, sizeof fixed,
             "       - solref below is direct (-kp A, -kd A): the spring kp = %.17g N/m and damper\n"
             "         kd = %.17g N s/m (the mode's kp, kd: calibrated, or the law linearized at the static\n"
             "         penetration, [contact] k, c) times A = %.17g 1/kg, MuJoCo's normalisation of the\n"
             "         contact row (docs/export.md); solimp flat at its floor so it does not reshape them;\n",
             E->kp0, E->kd0, E->norm[0]);
    char header[2200];
    snprintf(header, sizeof header,
             "  <!-- walkbench's walker ([model], [leg2], [foot], [contact], [initial] of %s),\n"
             "       the contact of %s (MuJoCo %s), as walkbench's own build compiles it.\n"
             "       Not in this file -- code beside it (examples/mujoco_walk.c):\n"
             "       - the stance/swing rule: a foot carries load only in stance (the paper's rule;\n"
             "         walkbench::core's role machine, wb_roles), installed as mjcb_contactfilter: a\n"
             "         plain mj_step loop lets the swing foot scuff the ground at mid-swing;\n"
             "%s"
             "       The initial state is keyframe 0. -->\n",
             E->d.name[0] ? E->d.name : "the defaults", E->name, WB_MUJOCO_VERSION,
             E->mode == WB_MODE_FORCED
                 ? "       - the contact law: the feet collide with nothing; the paper's law is applied in\n"
                   "         mjcb_passive at each loaded foot (walkbench's mujoco-forced);\n"
                 : E->mode == WB_MODE_NATIVE_FIXED ? fixed
                                                   : "       - the contact: MuJoCo's defaults, friction [contact] mud;\n");
    mja_build o = E->o;
    o.solref = (const double(*)[2])solref;
    o.solimp = (const double(*)[5])solimp;
    o.keyframe = 1;
    o.tilted_inertia = tilted;
    o.header = header;
    return mja_walker_xml(&E->d, &o);
}

static int urdf_of(const mja_eng *E, int tilted, char **text, wb_error *err);

static int mja_model_file(const void *content, const wb_model_opts *opts, char **text, wb_error *err)
{
    const mja_eng *E = content;
    if (opts->format == WB_FORMAT_SDF)
        return wb_fail(err, WB_ERR_UNSUPPORTED, "%s: MuJoCo reads MJCF and URDF, not SDF", E->name);
    if (E->mode == WB_MODE_NATIVE)
        return wb_fail(err, WB_ERR_UNSUPPORTED,
                       "%s: its solref is re-derived from the law before every collision, which no file can "
                       "say; export mujoco-native-fixed (one spring and damper, calibrated or at the static "
                       "penetration)", E->name);
    if (opts->format == WB_FORMAT_URDF) return urdf_of(E, opts->tilted_inertia, text, err);
    *text = mjcf_of(E, opts->tilted_inertia);
    return *text ? WB_OK : wb_fail(err, WB_ERR_NOMEM, "%s: out of memory", E->name);
}

/* What a URDF cannot say of a MuJoCo mode, as the in-code model `code`
 * holds it, for the header of the mode's URDF: MuJoCo's options and the
 * feet's contact. */
static void urdf_note(const mja_eng *E, char *buf, size_t len)
{
    const mjModel *m = E->m;
    const int g = E->foot_geom[0];
    const mjtNum *sr = m->geom_solref + mjNREF * g, *si = m->geom_solimp + mjNIMP * g;
    char solref[400];
    if (E->mode == WB_MODE_NATIVE_FIXED && !E->solref_given)
        snprintf(solref, sizeof solref,
                 "(-kp A, -kd A) with kp = %.17g N/m, kd = %.17g N s/m and A the loaded model's normalisation of "
                 "the contact row (docs/export.md: from N/m to solref; %.17g 1/kg in walkbench's MJCF)",
                 E->kp0, E->kd0, E->norm[0]);
    else
        snprintf(solref, sizeof solref, "(%.17g, %.17g)", sr[0], sr[1]);
    if (E->mode == WB_MODE_FORCED)
        snprintf(buf, len,
                 "MuJoCo compiles this URDF (mj_loadXML); set in code: m->opt.timestep, m->opt.gravity as above, "
                 "the feet's contype = conaffinity = 0 (they collide with nothing): the paper's law is applied "
                 "in mjcb_passive (walkbench's %s)", E->name);
    else
        snprintf(buf, len,
                 "MuJoCo compiles this URDF (mj_loadXML) with its default contact; set in code as %s sets it: "
                 "m->opt.timestep, gravity as above, cone %s, noslip_iterations %d, impratio %.17g; each foot "
                 "geom priority %d, condim %d, friction (%.17g, %.17g, %.17g), solimp (%.17g, %.17g, %.17g, %.17g, "
                 "%.17g), solref %s; the ground's friction (%.17g, %.17g, %.17g)",
                 E->name, E->o.elliptic ? "elliptic" : "pyramidal", E->o.noslip, E->o.impratio, m->geom_priority[g],
                 m->geom_condim[g], m->geom_friction[3 * g], m->geom_friction[3 * g + 1],
                 m->geom_friction[3 * g + 2], si[0], si[1], si[2], si[3], si[4], solref,
                 m->geom_friction[3 * E->ground_geom], m->geom_friction[3 * E->ground_geom + 1],
                 m->geom_friction[3 * E->ground_geom + 2]);
}

/* The walker's URDF for mode E (the core's writer: the structure of
 * DART's in-code skeleton, leg 2 hinged on leg 1), with what URDF cannot
 * say in its header. */
static int urdf_of(const mja_eng *E, int tilted, char **text, wb_error *err)
{
    char note[2000];
    urdf_note(E, note, sizeof note);
    const wb_model_opts o = {.format = WB_FORMAT_URDF, .tilted_inertia = tilted};
    const wb_model_contact c = {.mode = E->name, .dt = E->dt, .note = note};
    return wb_model_urdf(&E->d, &o, &c, text, err);
}

/* A URDF says no contact: the loaded model's feet and ground get the
 * contact the in-code model `code` has -- a native-fixed spring and damper
 * with the loaded model's own normalisation -- and its options. */
static void set_what_urdf_cannot(mja_eng *E, const mjModel *code, const mja_eng *C)
{
    mjModel *m = E->m;
    m->opt = code->opt;
    const int gc[3] = {C->foot_geom[0], C->foot_geom[1], C->ground_geom},
              gm[3] = {E->foot_geom[0], E->foot_geom[1], E->ground_geom};
    for (int k = 0; k < 3; ++k) {
        const int a = gc[k], b = gm[k];
        m->geom_contype[b] = code->geom_contype[a];
        m->geom_conaffinity[b] = code->geom_conaffinity[a];
        m->geom_condim[b] = code->geom_condim[a];
        m->geom_priority[b] = code->geom_priority[a];
        m->geom_solmix[b] = code->geom_solmix[a];
        m->geom_margin[b] = code->geom_margin[a];
        m->geom_gap[b] = code->geom_gap[a];
        memcpy(m->geom_friction + 3 * b, code->geom_friction + 3 * a, 3 * sizeof(mjtNum));
        memcpy(m->geom_solref + mjNREF * b, code->geom_solref + mjNREF * a, mjNREF * sizeof(mjtNum));
        memcpy(m->geom_solimp + mjNIMP * b, code->geom_solimp + mjNIMP * a, mjNIMP * sizeof(mjtNum));
        if (k < 2 && E->mode == WB_MODE_NATIVE_FIXED && !E->solref_given) {
            m->geom_solref[mjNREF * b] = -E->kp0 * E->norm[k];
            m->geom_solref[mjNREF * b + 1] = -E->kd0 * E->norm[k];
        }
    }
}

/* A from_file mode: E, built in code, is rebuilt from its own model file
 * (MJCF, or URDF) written to a temporary file and compiled by mj_loadXML
 * from that path -- the loader a user runs on `walkbench export`'s file;
 * what a URDF cannot say is then set as the in-code model has it. */
static int load_from_file(void *arg, wb_error *err)
{
    mja_eng *E = arg;
    const int urdf = E->format == WB_FORMAT_URDF;
    char *text = NULL;
    if (urdf) {
        const int rc = urdf_of(E, E->tilted, &text, err);
        if (rc != WB_OK) return rc;
    } else if (!(text = mjcf_of(E, E->tilted))) {
        return wb_fail(err, WB_ERR_NOMEM, "%s: out of memory", E->name);
    }
    char path[4096];
    const int rc = wb_write_temp(text, urdf ? "walkbench-XXXXXX.urdf" : "walkbench-XXXXXX.xml", path, sizeof path,
                                 err);
    free(text);
    if (rc != WB_OK) return rc;
    char msg[1000] = "";
    mjModel *m = mj_loadXML(path, NULL, msg, sizeof msg);
    remove(path);
    if (!m) return wb_fail(err, WB_ERR_SOLVER, "%s: mj_loadXML cannot load its own file: %s", E->name, msg);
    mjModel *code = E->m;
    const mja_eng C = *E; /* the in-code model's ids */
    E->m = m;
    int arc = adopt_model(E, &E->o, err);
    if (arc == WB_OK && urdf) set_what_urdf_cannot(E, code, &C);
    mj_deleteModel(code);
    return arc;
}

/* Every MuJoCo mode's create: the mode is self's. */
static int mja_create(const wb_engine_ops *self, const wb_desc *d, const wb_params *prm, void **content,
                      wb_error *err)
{
    const char *name = self->name;
    pthread_once(&mja_once, mja_init_once);
    if (mj_version() != mjVERSION_HEADER)
        return wb_fail(err, WB_ERR_SOLVER, "%s: libmujoco is version %d, its headers %d", name, mj_version(),
                       mjVERSION_HEADER);
    const double s0 = param(self, prm, "solref0", NAN), s1 = param(self, prm, "solref1", NAN);
    if (isnan(s0) != isnan(s1) || (!isnan(s0) && (s0 > 0) != (s1 > 0)))
        /* MuJoCo would replace a mixed pair by its default, with a warning */
        return wb_fail(err, WB_ERR_INPUT,
                       "%s: solref0 = %g, solref1 = %g: give both, both negative (direct: -stiffness, -damping) "
                       "or both positive (time constant, damping ratio)",
                       name, s0, s1);
    mja_eng *E = calloc(1, sizeof *E);
    if (!E) return wb_fail(err, WB_ERR_NOMEM, "%s: out of memory", name);
    E->d = *d;
    E->name = name;
    E->mode = self->mode;
    E->dt = prm->v[wb_param_index(self, "dt")];
    mja_building b = {
        .E = E,
        .self = self,
        .prm = prm,
        .o = {.mode = E->mode,
              .dt = E->dt,
              .integrator = (int)param(self, prm, "integrator", 0),
              .elliptic = param(self, prm, "cone", 1) == 1,
              .noslip = (int)param(self, prm, "noslip_iterations", 0),
              .impratio = param(self, prm, "impratio", 1)},
        .s0 = s0,
        .s1 = s1,
    };
    char *xml = mja_walker_xml(&E->d, &b.o);
    if (!xml) {
        free(E);
        return wb_fail(err, WB_ERR_NOMEM, "%s: out of memory", name);
    }
    b.xml = xml;
    E->o = b.o;
    E->tilted = (int)param(self, prm, "inertia", 0);
    E->format = self->from_file ? self->from_file - 1 : WB_FORMAT_MJCF;
    E->solref_given = !isnan(s0);
    int rc = mja_guarded(name, build_model, &b, err);
    free(xml);
    if (rc == WB_OK && self->from_file) rc = mja_guarded(name, load_from_file, E, err);
    if (rc != WB_OK) {
        mja_destroy(E);
        return rc;
    }
    *content = E;
    return WB_OK;
}

/* ---- stepping and read-back ---------------------------------------------------------- */

/* The native contact's force on each foot in d (after mj_step: the step
 * just taken, in the step's start kinematics), with qvel the velocities
 * the contact saw and (q, qd) for the feet without contact. */
static void read_native(const mja_eng *E, const mjData *d, const double *q, const double *qd, wb_foot_force out[2],
                        wb_foot_force *unloaded)
{
    double deepest[2] = {-INFINITY, -INFINITY}, wx[2] = {0, 0}, wy[2] = {0, 0};
    for (int i = 0; i < 2; ++i) out[i] = free_foot(E, d, i, q, qd);
    if (unloaded) memcpy(unloaded, out, 2 * sizeof out[0]);
    for (int k = 0; k < d->ncon; ++k) {
        const mjContact *con = d->contact + k;
        if (con->exclude || con->efc_address < 0) continue;
        const int i = foot_of_geom(E, con->geom1) >= 0 ? foot_of_geom(E, con->geom1) : foot_of_geom(E, con->geom2);
        if (i < 0) continue;
        const int sign = foot_of_geom(E, con->geom2) == i ? 1 : -1; /* the force on geom2 is +frame' f */
        mjtNum res[6];
        mj_contactForce(E->m, d, k, res);
        double F[3] = {0, 0, 0};
        for (int r = 0; r < 3; ++r)
            for (int a = 0; a < 3; ++a) F[a] += sign * res[r] * con->frame[3 * r + a];
        out[i].N += F[1];
        out[i].f += F[0];
        out[i].contacts += res[0] > 0; /* points that carried force (engine.h) */
        wx[i] += F[1] * con->pos[0];
        wy[i] += F[1] * con->pos[1];
        const double depth = -con->dist;
        if (depth > deepest[i]) {
            /* the geometry the law would see: the deepest contact, and the
             * velocity of the foot's material point at its deepest point,
             * dist/2 along the normal from the contact's position (MuJoCo
             * puts it midway between the surfaces).  n: the normal out of
             * the ground, towards the foot (MuJoCo's frame points from
             * geom1 to geom2: a plane is geom1, a box ground geom2) */
            deepest[i] = depth;
            const double n[3] = {sign * con->frame[0], sign * con->frame[1], sign * con->frame[2]};
            const double p[3] = {con->pos[0] + 0.5 * con->dist * n[0], con->pos[1] + 0.5 * con->dist * n[1],
                                 con->pos[2] + 0.5 * con->dist * n[2]};
            double v[3];
            point_velocity(E, d, i, p, qd, v);
            out[i].delta = depth;
            out[i].delta_dot = -(v[0] * n[0] + v[1] * n[1] + v[2] * n[2]);
            out[i].vt = v[0];
        }
    }
    for (int i = 0; i < 2; ++i) {
        if (!out[i].contacts) continue;
        if (out[i].N > 0) {
            out[i].cop[0] = wx[i] / out[i].N;
            out[i].cop[1] = wy[i] / out[i].N;
        }
    }
}

static const char *const warning_names[mjNWARNING] = {
    "near-singular inertia", "too many contacts", "too many constraints", "too many visual geoms",
    "bad qpos", "bad qvel", "bad qacc", "bad ctrl"};

/* One hook's MuJoCo calls, run() under mja_guarded() (mja_run), with the
 * hook's arguments. */
typedef struct mja_call mja_call;
struct mja_call {
    void (*run)(const mja_call *c);
    mja_eng *E;                   /* advance, set_state */
    const mja_eng *cE;            /* the hooks that only read */
    const wb_roles *roles;
    double t_stop;
    double *t, *q, *qd;           /* state's out */
    const double *q_set, *qd_set; /* set_state's in */
    wb_foot_force *out;           /* forces' out */
    double (*M)[4];               /* mass_matrix's out */
    double *planar;               /* planarity's out */
};

static int run_body(void *arg, wb_error *err)
{
    (void)err;
    const mja_call *c = arg;
    c->run(c);
    return WB_OK;
}

static int mja_run(mja_call *c, wb_error *err)
{
    return mja_guarded(NULL, run_body, c, err);
}

static void step_once(const mja_call *c)
{
    mja_eng *E = c->E;
    mjData *d = E->data;
    faulted(E, WB_CALL_ADVANCE);
    /* never past t_stop: what is left after the sum of the steps' rounding
     * (2.9999999999999996 after 1500 steps of 2e-3 towards 3) is stepped
     * as it is, not as a whole dt (wb_step_size leaves steps below 1e-12 s
     * to the engine) */
    const double left = c->t_stop - d->time;
    E->h = (left > 0.0 && left <= 1e-12) ? left : wb_step_size(d->time, E->dt, c->t_stop);
    tl_bind = (binding){E, c->roles};
    memcpy(E->q0, d->qpos, sizeof E->q0);
    memcpy(E->qd0, d->qvel, sizeof E->qd0);
    E->m->opt.timestep = E->h;
    mj_step(E->m, d);
    E->m->opt.timestep = E->dt;
    if (E->mode != WB_MODE_FORCED) read_native(E, d, E->q0, E->qd0, E->applied, E->unloaded);
    tl_bind = (binding){0};
}

static int mja_advance(void *content, const wb_roles *roles, double t_stop, wb_located *ev, wb_error *err)
{
    (void)ev; /* the run loop finds the crossings */
    mja_eng *E = content;
    mja_call c = {.run = step_once, .E = E, .roles = roles, .t_stop = t_stop};
    if (mja_run(&c, err) != WB_OK) {
        E->m->opt.timestep = E->dt; /* an error inside mj_step left the step's */
        return WB_ERR_SOLVER;
    }
    const mjData *d = E->data;
    for (int k = 0; k < mjNWARNING; ++k) {
        const int n = d->warning[k].number;
        if (n != E->warnings[k] && k != mjWARN_VGEOMFULL)
            return wb_fail(err, WB_ERR_SOLVER, "MuJoCo warning: %s (%s)%s", warning_names[k], mja_warn,
                           (k >= mjWARN_BADQPOS && k <= mjWARN_BADQACC) ? "; MuJoCo reset the state" : "");
        E->warnings[k] = n;
    }
    return WB_OK;
}

static void read_state(const mja_call *c)
{
    faulted(c->cE, WB_CALL_STATE);
    const mjData *d = c->cE->data;
    *c->t = d->time;
    to_paper(c->cE, d->qpos, c->q);
    to_paper(c->cE, d->qvel, c->qd);
}

static int mja_state(const void *content, double *t, double q[4], double qd[4], wb_error *err)
{
    mja_call c = {.run = read_state, .cE = content, .t = t, .q = q, .qd = qd};
    return mja_run(&c, err);
}

/* The probe at the simulation's current state: kinematics, and for
 * full = 1 the whole forward pass (contacts and their forces). */
static void probe_now(const mja_eng *E, const wb_roles *roles, int full)
{
    mjData *p = E->probe;
    memcpy(p->qpos, E->data->qpos, MJA_NV * sizeof p->qpos[0]);
    memcpy(p->qvel, E->data->qvel, MJA_NV * sizeof p->qvel[0]);
    p->time = E->data->time;
    if (full) {
        tl_bind = (binding){(mja_eng *)E, roles}; /* the callbacks only read it */
        mj_forward(E->m, p);
        tl_bind = (binding){0};
    } else {
        mj_kinematics(E->m, p);
        mj_comPos(E->m, p);
    }
}

/* forces(): mujoco-forced's law at the state now, the force the next step
 * applies; the other modes' read-back of the last step. */
static void read_forces(const mja_call *c)
{
    const mja_eng *E = c->cE;
    faulted(E, WB_CALL_FORCES);
    if (E->mode == WB_MODE_FORCED) {
        probe_now(E, c->roles, 0);
        for (int i = 0; i < 2; ++i) forced_law(E, E->probe, c->roles, i, &c->out[i], NULL, NULL);
        return;
    }
    /* what the last step's contact applied.  A foot the roles given no
     * longer load (a lift-off found at that step's end, where the explicit
     * contact still carried k delta^3/2 + c delta^3/2 delta_dot of a tiny
     * delta) is reported free, as at that step's start: with no contact
     * its cop is its lowest point (engine.h), not the contact's, which
     * the wrapper's clearing of N, f and contacts would leave */
    for (int i = 0; i < 2; ++i) c->out[i] = wb_roles_loaded(c->roles, i) ? E->applied[i] : E->unloaded[i];
}

/* Before the first step of a native mode: MuJoCo's contact at the state. */
static void read_forces_at_start(const mja_call *c)
{
    const mja_eng *E = c->cE;
    faulted(E, WB_CALL_FORCES);
    probe_now(E, c->roles, 1);
    read_native(E, E->probe, E->probe->qpos, E->probe->qvel, c->out, NULL);
}

static int mja_forces(const void *content, const wb_roles *roles, wb_foot_force out[2], wb_error *err)
{
    mja_call c = {.run = read_forces, .cE = content, .roles = roles, .out = out};
    return mja_run(&c, err);
}

static int mja_forces_at_start(const void *content, const wb_roles *roles, wb_foot_force out[2], wb_error *err)
{
    mja_call c = {.run = read_forces_at_start, .cE = content, .roles = roles, .out = out};
    return mja_run(&c, err);
}

static int mja_stats(const void *content, wb_stat *out, int max)
{
    const mja_eng *E = content;
    if (max < 2) return 0;
    out[0] = (wb_stat){"dt_s", E->dt};
    out[1] = (wb_stat){"solver_iterations_last", E->data->solver_iter};
    return 2;
}

/* ---- the model's own: mass matrix, planarity, state ----------------------------------- */

/* MuJoCo's joint-space mass matrix at the state (mj_crb, mj_fullM), in
 * qpos order, i.e. the paper's (x0, y0, theta1, theta2), without the hip's
 * placeholder mass when the walker has none. */
static void read_mass_matrix(const mja_call *c)
{
    const mja_eng *E = c->cE;
    probe_now(E, NULL, 0);
    mj_crb(E->m, E->probe);
    mjtNum full[MJA_NV * MJA_NV];
    mj_fullM(E->m, full, E->probe->qM);
    /* in the paper's rates: M = T' M_mujoco T, qvel = T qd (to_raw) */
    double T[MJA_NV][MJA_NV] = {{0}};
    for (int k = 0; k < MJA_NV; ++k) {
        double unit[MJA_NV] = {0}, col[MJA_NV];
        unit[k] = 1;
        to_raw(E, unit, col);
        for (int r = 0; r < MJA_NV; ++r) T[r][k] = col[r];
    }
    for (int r = 0; r < MJA_NV; ++r)
        for (int k = 0; k < MJA_NV; ++k) {
            double sum = 0;
            for (int a = 0; a < MJA_NV; ++a)
                for (int b = 0; b < MJA_NV; ++b) sum += T[a][r] * full[a * MJA_NV + b] * T[b][k];
            c->M[r][k] = sum;
        }
    if (E->hip_floor) { /* as mja_walker_xml builds the hip */
        c->M[0][0] -= MJA_HIP_MASS_FLOOR;
        c->M[1][1] -= MJA_HIP_MASS_FLOOR;
    }
}

static int mja_mass_matrix(const void *content, double M[4][4], wb_error *err)
{
    mja_call c = {.run = read_mass_matrix, .cE = content, .M = M};
    return mja_run(&c, err);
}

/* The largest |z| [m] of the bodies' and feet's positions and the largest
 * out-of-plane tilt of their frames (|R_xz|, |R_yz|) now. */
static void read_planarity(const mja_call *c)
{
    const mja_eng *E = c->cE;
    const mjData *d = E->probe;
    probe_now(E, NULL, 0);
    double worst = 0.0;
    for (int b = 1; b < E->m->nbody; ++b) {
        worst = fmax(worst, fmax(fabs(d->xpos[3 * b + 2]), fabs(d->xipos[3 * b + 2])));
        /* the body Z axis against world Z: R_xz and R_yz */
        worst = fmax(worst, fmax(fabs(d->xmat[9 * b + 2]), fabs(d->xmat[9 * b + 5])));
    }
    for (int g = 0; g < E->m->ngeom; ++g)
        if (g != E->ground_geom) worst = fmax(worst, fabs(d->geom_xpos[3 * g + 2]));
    *c->planar = worst;
}

static double mja_planarity(const void *content)
{
    double worst = 0.0;
    mja_call c = {.run = read_planarity, .cE = content, .planar = &worst};
    wb_error err = {{0}};
    return mja_run(&c, &err) == WB_OK ? worst : INFINITY;
}

/* qpos and qvel are the paper's q and qd: the data (and the probe) reset,
 * as made, at the current time with that state, nothing of the run before
 * (MuJoCo's warm start, its warning counters) left in it. */
static void put_state(const mja_call *c)
{
    mja_eng *E = c->E;
    mjData *const both[2] = {E->data, E->probe};
    for (int k = 0; k < 2; ++k) {
        mjData *md = both[k];
        const mjtNum t = md->time;
        mj_resetData(E->m, md);
        md->time = t;
        to_raw(E, c->q_set, md->qpos);
        to_raw(E, c->qd_set, md->qvel);
    }
    memcpy(E->q0, E->data->qpos, sizeof E->q0);
    memcpy(E->qd0, E->data->qvel, sizeof E->qd0);
    memset(E->applied, 0, sizeof E->applied);
    memset(E->unloaded, 0, sizeof E->unloaded);
    for (int k = 0; k < mjNWARNING; ++k) E->warnings[k] = E->data->warning[k].number;
}

static int mja_set_state(void *content, const double q[4], const double qd[4], wb_error *err)
{
    mja_call c = {.run = put_state, .E = content, .q_set = q, .qd_set = qd};
    return mja_run(&c, err);
}

static int mja_fault(void *content, wb_engine_call call, wb_error *err)
{
    (void)err;
    ((mja_eng *)content)->fault = 1 + (int)call;
    return WB_OK;
}

/* ---- the contact as set, in MuJoCo's names (wb_native_const; mujoco_engine.h) ------------ */

static const char *const foot_const_names[2][11] = {
    {"foot1.priority", "foot1.condim", "foot1.friction[0]", "foot1.normalisation", "foot1.solref[0]",
     "foot1.solref[1]", "foot1.solimp[0]", "foot1.solimp[1]", "foot1.solimp[2]", "foot1.solimp[3]",
     "foot1.solimp[4]"},
    {"foot2.priority", "foot2.condim", "foot2.friction[0]", "foot2.normalisation", "foot2.solref[0]",
     "foot2.solref[1]", "foot2.solimp[0]", "foot2.solimp[1]", "foot2.solimp[2]", "foot2.solimp[3]",
     "foot2.solimp[4]"},
};

int mja_native_constants(const void *content, wb_native_const *out, int max)
{
    const mja_eng *E = content;
    if (E->mode == WB_MODE_FORCED) return 0; /* the feet collide with nothing */
    const mjModel *m = E->m;
    int n = 0;
#define PUT(NAME, UNIT, VALUE)                                           \
    do {                                                                 \
        if (n < max) out[n++] = (wb_native_const){NAME, UNIT, (VALUE)}; \
    } while (0)
    PUT("opt.timestep", "s", E->dt); /* m->opt.timestep is E->dt between steps */
    PUT("opt.cone", "-", m->opt.cone);
    PUT("opt.noslip_iterations", "-", m->opt.noslip_iterations);
    PUT("opt.impratio", "-", m->opt.impratio);
    for (int i = 0; i < 2; ++i) {
        const int g = E->foot_geom[i];
        const char *const *nm = foot_const_names[i];
        const mjtNum *sr = m->geom_solref + mjNREF * g, *si = m->geom_solimp + mjNIMP * g;
        PUT(nm[0], "-", m->geom_priority[g]);
        PUT(nm[1], "-", m->geom_condim[g]);
        PUT(nm[2], "-", m->geom_friction[3 * g]);
        if (E->mode == WB_MODE_NATIVE || E->mode == WB_MODE_NATIVE_FIXED) PUT(nm[3], "1/kg", E->norm[i]);
        if (E->mode != WB_MODE_NATIVE) { /* mujoco-native re-derives it at every collision */
            const int direct = sr[0] <= 0;
            PUT(nm[4], direct ? "1/s^2" : "s", sr[0]);
            PUT(nm[5], direct ? "1/s" : "-", sr[1]);
        }
        for (int k = 0; k < 5; ++k) PUT(nm[6 + k], k == 2 ? "m" : "-", si[k]);
    }
#undef PUT
    return n;
}

/* ---- the modes ------------------------------------------------------------------------ */

/* Every MuJoCo mode: one create, the mode as data; the fields and hooks
 * all four share. */
#define MJA_MODE(NAME, MODE, FLAGS, PARAMS)                                                        \
    .name = NAME, .mode = MODE, .flags = WB_ENGINE_PROCESS_GLOBAL | (FLAGS), .params = PARAMS,     \
    .nparams = (int)(sizeof PARAMS / sizeof PARAMS[0]), .library = "MuJoCo",                       \
    .version = WB_MUJOCO_VERSION, .create = mja_create, .advance = mja_advance,                    \
    .state = mja_state, .forces = mja_forces, .destroy = mja_destroy, .stats = mja_stats,          \
    .planarity = mja_planarity, .native_constants = mja_native_constants,                          \
    .mass_matrix = mja_mass_matrix, .set_state = mja_set_state, .fault = mja_fault,                \
    .model_file = mja_model_file
#define MJA_CONTACT (WB_ENGINE_NATIVE_FORCE | WB_ENGINE_SOFT_FRICTION)

const wb_engine_ops wb_engine_mujoco_forced = {
    MJA_MODE("mujoco-forced", WB_MODE_FORCED, 0, mja_forced_params),
    .summary = "the paper's law applied in mjcb_passive (mj_applyFT at the foot's lowest point)"};
const wb_engine_ops wb_engine_mujoco_native = {
    MJA_MODE("mujoco-native", WB_MODE_NATIVE, MJA_CONTACT, mja_native_params),
    .summary = "MuJoCo's soft contact, direct solref re-derived from the law each collision",
    .forces_at_start = mja_forces_at_start};
const wb_engine_ops wb_engine_mujoco_native_fixed = {
    MJA_MODE("mujoco-native-fixed", WB_MODE_NATIVE_FIXED, MJA_CONTACT, mja_fixed_params),
    .summary = "MuJoCo's soft contact, one spring and damper (default: at the static penetration)",
    .forces_at_start = mja_forces_at_start, .snippets = mja_snippets, .snippet_read = mja_snippet_read};
const wb_engine_ops wb_engine_mujoco_default = {
    MJA_MODE("mujoco-default", WB_MODE_DEFAULT, MJA_CONTACT, mja_default_params),
    .summary = "MuJoCo's contact as a new user gets it: default solref/solimp, elliptic cone",
    .forces_at_start = mja_forces_at_start};

/* Built from their own MJCF by mj_loadXML (from_file): the same model as
 * their twins' to the bit (the file's numbers are written with 17
 * digits), so the same runs. */
/* The floor of the relative difference of step length and period from
 * their twins that the URDF modes are held to: above it, the conformance
 * suite's measure of the twin's own round-off sensitivity decides
 * (measured, and why, in docs/export.md). */
#define MJA_URDF_TOL 1e-6
#define MJA_FILE(TWIN) .from_file = 1 + WB_FORMAT_MJCF, .code_twin = &TWIN, .twin_tol = 0
const wb_engine_ops wb_engine_mujoco_mjcf_forced = {
    MJA_MODE("mujoco-mjcf-forced", WB_MODE_FORCED, 0, mja_forced_file_params), MJA_FILE(wb_engine_mujoco_forced),
    .summary = "mujoco-forced loaded by mj_loadXML from its exported MJCF"};
const wb_engine_ops wb_engine_mujoco_mjcf_native_fixed = {
    MJA_MODE("mujoco-mjcf-native-fixed", WB_MODE_NATIVE_FIXED, MJA_CONTACT, mja_fixed_file_params),
    MJA_FILE(wb_engine_mujoco_native_fixed),
    .summary = "mujoco-native-fixed loaded by mj_loadXML from its exported MJCF (solref in the file)",
    .forces_at_start = mja_forces_at_start};
/* Built from the walker's URDF (core/src/model_file.c) by mj_loadXML,
 * which compiles URDF: leg 1 on MuJoCo's reading of the planar joint,
 * leg 2 hinged on it, no hip body (so no 1e-9 kg hip), a box for the
 * ground; what URDF cannot say (the options, the contact) set in code as
 * the twin has it.  Not the same model, so not the same bits: the
 * tolerance is what the conformance suite holds them to. */
#define MJA_URDF(TWIN, TOL) .from_file = 1 + WB_FORMAT_URDF, .code_twin = &TWIN, .twin_tol = TOL
const wb_engine_ops wb_engine_mujoco_urdf_forced = {
    MJA_MODE("mujoco-urdf-forced", WB_MODE_FORCED, 0, mja_forced_file_params),
    MJA_URDF(wb_engine_mujoco_forced, MJA_URDF_TOL),
    .summary = "mujoco-forced loaded by mj_loadXML from the walker's URDF (timestep, gravity set in code)"};
const wb_engine_ops wb_engine_mujoco_urdf_native_fixed = {
    MJA_MODE("mujoco-urdf-native-fixed", WB_MODE_NATIVE_FIXED, MJA_CONTACT, mja_fixed_file_params),
    MJA_URDF(wb_engine_mujoco_native_fixed, MJA_URDF_TOL),
    .summary = "mujoco-native-fixed loaded by mj_loadXML from the walker's URDF (the contact set in code)",
    .forces_at_start = mja_forces_at_start};
const wb_engine_ops wb_engine_mujoco_urdf_default = {
    MJA_MODE("mujoco-urdf-default", WB_MODE_DEFAULT, MJA_CONTACT, mja_default_file_params),
    MJA_URDF(wb_engine_mujoco_default, MJA_URDF_TOL),
    .summary = "mujoco-default loaded by mj_loadXML from the walker's URDF (friction, cone set in code)",
    .forces_at_start = mja_forces_at_start};
const wb_engine_ops wb_engine_mujoco_mjcf_default = {
    MJA_MODE("mujoco-mjcf-default", WB_MODE_DEFAULT, MJA_CONTACT, mja_default_file_params),
    MJA_FILE(wb_engine_mujoco_default),
    .summary = "mujoco-default loaded by mj_loadXML from its exported MJCF",
    .forces_at_start = mja_forces_at_start};
