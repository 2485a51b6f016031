/* walkbench — the walker in the Open Dynamics Engine (Debian's ODE 0.16,
 * double precision), MODEL.md §8.
 *
 * Two rigid bodies with their origin at their centre of mass, a hinge about
 * Z at the hip, a Plane2D joint on each body holding the motion in the XY
 * plane, tilted gravity and the ground plane Y = 0.  Three modes:
 *
 *   ode-forced        no contact joints: each loaded foot's penetration,
 *                     contact point and normal come from ODE's collision
 *                     (dCollide), its slip velocity from dBodyGetPointVel,
 *                     the core's law gives N and f, dBodyAddForceAtPos
 *                     applies them;
 *   ode-native        ODE's soft contact joints for loaded feet, with the
 *                     spring and damper re-derived from the law at every
 *                     step (kp = k delta^1/2, kd = c delta^3/2);
 *   ode-native-fixed  the same with kp, kd fixed once from the static
 *                     penetration, as users normally set them;
 *   ode-implicit      the paper's law linearized over the step and put into
 *                     a contact joint's normal and friction rows, solved by
 *                     ODE's LCP with the dynamics (the derivation is in the
 *                     block above implicit_rows() below), read back through
 *                     dJointFeedback; optionally iterated to the law at the
 *                     step's end.
 *
 * ODE's error handler jumps back into this file instead of letting ODE
 * exit() or abort(): an ODE error is reported as the engine's failure.
 *
 * Plane2D alone holds the bodies in the plane: every force and velocity
 * here lies in it, and the conformance suite measures z and tilt exactly 0
 * along a walk (tests/test_conformance.c), so no re-projection is done.
 */
#include "ode_engine.h"

#include <math.h>
#include <ode/ode.h>
#include <pthread.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "walkbench/adapter.h"
#include "walkbench/geometry.h"

enum { MODE_FORCED, MODE_NATIVE, MODE_NATIVE_FIXED, MODE_IMPLICIT };
enum { MAX_CONTACTS = 4 }; /* per foot: a flat box foot touches at 4 corners */

typedef struct ode_eng {
    const wb_desc *d;
    int mode, quick;
    int stepped;            /* at least one step taken */
    double dt, t;
    dWorldID world;
    dBodyID body[2];
    dJointID hinge, plane[2];
    dGeomID foot[2], ground;
    dJointGroupID contacts;
    dJointFeedback fb[2][MAX_CONTACTS];
    int ncontacts[2];       /* contact joints this step (native) */
    double kp0, kd0;        /* native-fixed constants [N/m, N s/m] */
    double min_depth;       /* native-fixed: ODE's surface layer [m] (0 otherwise) */
    double max_vel;         /* native-fixed: ODE's cap on the correcting velocity [m/s] */
    double delta_floor;     /* native: the spring's onset floor [m] */
    double theta[2];        /* last leg angles, for unwrapping [rad] */
    wb_foot_force applied[2];
    double contact_pos[2][MAX_CONTACTS][3]; /* native: the step's contact points */
    double contact_arm[2][3]; /* ... relative to the body's centre of mass then */
    double rate_after[2];     /* native: the penetration rate there after it */
    /* implicit */
    double th_w;              /* theta: weight of the step's end in the normal row */
    int passes;               /* most solves per step */
    double pass_tol;          /* relative residual that ends the passes */
    struct irow {             /* one foot's rows this step */
        int on;               /* a contact joint this pass */
        wb_ground_contact cg; /* the step-start contact */
        double arm[3];        /* its point relative to the centre of mass */
        double N0;            /* the law at the step's start [N] */
        double a, b;          /* normal row: lambda = a + b r', r' = -J_n v' */
        double f0, fs, vlin;  /* friction row: lambda = f0 + fs (J_t v' - vlin) */
        double S;             /* dN_end/dr' of the last linearization [N s/m] */
        double kp;            /* theta Kt: the spring of ODE's soft-contact form [N/m] */
        double lamN, lamf;    /* what the pass's rows carried [N] */
        double r_row, v_row;  /* -J_n v', J_t v' after the pass [m/s] */
    } row[2];
    long implicit_steps, implicit_solves, unconverged;
    long repairs, bound_unrepaired; /* re-solves for the friction bound */
    double residual_max;      /* largest accepted relative residual (passes > 1) */
} ode_eng;

/* ---- errors: ODE's handlers jump back here -------------------------------- */

static _Thread_local jmp_buf *ode_jump;
static _Thread_local char ode_msg[WB_ERROR_LEN];

static void on_error(int num, const char *msg, va_list ap)
{
    char text[WB_ERROR_LEN - 64];
    vsnprintf(text, sizeof text, msg, ap);
    snprintf(ode_msg, sizeof ode_msg, "ODE error %d: %s", num, text);
    if (ode_jump) longjmp(*ode_jump, 1);
    /* No recovery point: ODE would exit() next; there is nothing better. */
}

static void on_message(int num, const char *msg, va_list ap)
{
    (void)num;
    (void)msg;
    (void)ap; /* warnings (e.g. LCP iterations) carry no verdict */
}

static pthread_once_t ode_once = PTHREAD_ONCE_INIT;
static int ode_double_ok;

static void ode_init_once(void)
{
    dInitODE2(0);
    dSetErrorHandler(on_error);
    dSetDebugHandler(on_error);
    dSetMessageHandler(on_message);
    ode_double_ok = dCheckConfiguration("ODE_double_precision") != 0;
}

/* ---- the walker ----------------------------------------------------------- */

/* Puts leg i's body at MODEL.md §8's initial state. */
static void place_leg(ode_eng *E, int i)
{
    wb_body_state b;
    wb_leg_initial_body(E->d, i, &b);
    dBodySetPosition(E->body[i], b.com[0], b.com[1], b.com[2]);
    dMatrix3 R;
    dRFromAxisAndAngle(R, 0, 0, 1, b.theta);
    dBodySetRotation(E->body[i], R);
    dBodySetLinearVel(E->body[i], b.v[0], b.v[1], b.v[2]);
    dBodySetAngularVel(E->body[i], 0.0, 0.0, b.omega);
    E->theta[i] = b.theta;
}

static double leg_angle(ode_eng *E, int i)
{
    const dReal *R = dBodyGetRotation(E->body[i]); /* 3 x 4, row-major */
    return wb_unwrap_angle(atan2(R[4], R[0]), E->theta[i]);
}

void wb_ode_probe_foot(void *content, int leg, wb_ode_probe *p)
{
    ode_eng *E = content;
    memset(p, 0, sizeof *p);
    dContactGeom cg;
    if (dCollide(E->foot[leg], E->ground, 1, &cg, sizeof cg) > 0) {
        dVector3 v;
        dBodyGetPointVel(E->body[leg], cg.pos[0], cg.pos[1], cg.pos[2], v);
        p->in_contact = 1;
        p->depth = cg.depth;
        for (int k = 0; k < 3; ++k) {
            p->point[k] = cg.pos[k];
            p->normal[k] = cg.normal[k];
            p->point_vel[k] = v[k];
        }
    }
    const double c = E->d->leg[leg].c;
    dVector3 h, hv;
    dBodyGetRelPointPos(E->body[leg], 0.0, c, 0.0, h);
    dBodyGetRelPointVel(E->body[leg], 0.0, c, 0.0, hv);
    for (int k = 0; k < 3; ++k) {
        p->hip[k] = h[k];
        p->hip_vel[k] = hv[k];
    }
    const dReal *com = dBodyGetPosition(E->body[leg]), *cv = dBodyGetLinearVel(E->body[leg]);
    for (int k = 0; k < 3; ++k) {
        p->com[k] = com[k];
        p->com_vel[k] = cv[k];
    }
    p->theta = E->theta[leg];
    p->omega = dBodyGetAngularVel(E->body[leg])[2];
    p->rate_after = E->rate_after[leg];
}

/* Out-of-plane drift of the bodies (the ops' planarity hook). */
static double ode_planarity(const void *content)
{
    const ode_eng *E = content;
    double worst = 0.0;
    for (int i = 0; i < 2; ++i) {
        const dReal *p = dBodyGetPosition(E->body[i]);
        const dReal *R = dBodyGetRotation(E->body[i]);
        worst = fmax(worst, fabs(p[2]));
        /* the body Z axis against world Z: R[2], R[6] are its x, y */
        worst = fmax(worst, fmax(fabs(R[2]), fabs(R[6])));
    }
    return worst;
}

static void ode_destroy(void *content)
{
    ode_eng *E = content;
    if (!E) return;
    if (E->contacts) dJointGroupDestroy(E->contacts);
    for (int i = 0; i < 2; ++i)
        if (E->foot[i]) dGeomDestroy(E->foot[i]);
    if (E->ground) dGeomDestroy(E->ground);
    if (E->world) dWorldDestroy(E->world); /* with its bodies and joints */
    free(E);
}

/* The parameters of every ODE mode; native adds its spring's onset floor,
 * native-fixed its spring and damper. */
enum { P_DT, P_STEPPER, P_ITERATIONS, NPARAMS, P_FLOOR = NPARAMS, NPARAMS_NATIVE,
       P_KP = NPARAMS, P_KD, P_MIN_DEPTH, P_MAX_VEL, NPARAMS_FIXED };
static const char *const ode_steppers[] = {"world", "quick", NULL};
#define ODE_COMMON_PARAMS(DT)                                                                     \
    [P_DT] = {.name = "dt", .unit = "s", .type = WB_PARAM_REAL, .def = DT, .lo = 1e-7, .hi = 0.05,  \
              .help = "fixed time step"},                                                          \
    [P_STEPPER] = {.name = "stepper", .unit = "-", .type = WB_PARAM_CHOICE, .def = 0,              \
                   .choices = ode_steppers,                                                        \
                   .help = "world: dWorldStep (direct LCP); quick: dWorldQuickStep (iterative)"},  \
    [P_ITERATIONS] = {.name = "iterations", .unit = "-", .type = WB_PARAM_INT, .def = 100, .lo = 1, \
                      .hi = 100000, .help = "dWorldQuickStep's iterations (stepper = quick)"}
static const wb_param_def ode_forced_params[NPARAMS] = {ODE_COMMON_PARAMS(WB_ODE_FORCED_DT)};
static const wb_param_def ode_native_params[NPARAMS_NATIVE] = {
    ODE_COMMON_PARAMS(WB_ODE_NATIVE_DT),
    [P_FLOOR] = {.name = "delta_floor", .unit = "m", .type = WB_PARAM_REAL, .def = WB_ODE_DELTA_FLOOR,
                 .lo = 0.0, .hi = 1e-3,
                 .help = "kp, kd are the law's at max(delta, delta_floor); 0: a contact at zero depth is left out"},
};
enum { P_THETA = NPARAMS, P_PASSES, P_PASS_TOL, NPARAMS_IMPLICIT };
static const wb_param_def ode_implicit_params[NPARAMS_IMPLICIT] = {
    ODE_COMMON_PARAMS(WB_ODE_IMPLICIT_DT),
    [P_THETA] = {.name = "theta", .unit = "-", .type = WB_PARAM_REAL, .def = WB_ODE_IMPLICIT_THETA,
                 .lo = 0.01, .hi = 1.0,
                 .help = "weight of the step's end in the normal force: (1 - theta) N(start) + theta N(end)"},
    [P_PASSES] = {.name = "passes", .unit = "-", .type = WB_PARAM_INT, .def = WB_ODE_IMPLICIT_PASSES, .lo = 1,
                  .hi = 50,
                  .help = "most solves per step: 1 linearizes at the step's start; more re-linearize at the "
                          "end-of-step state and re-solve (Newton)"},
    [P_PASS_TOL] = {.name = "pass_tol", .unit = "-", .type = WB_PARAM_REAL, .def = 1e-4, .lo = 1e-14,
                    .hi = 1.0,
                    .help = "passes > 1: stop when the rows' force is within this of the law at the step's "
                            "end, relative to N"},
};
static const wb_param_def ode_fixed_params[NPARAMS_FIXED] = {
    ODE_COMMON_PARAMS(WB_ODE_NATIVE_DT),
    [P_KP] = WB_NATIVE_FIXED_KP_PARAM,
    [P_KD] = WB_NATIVE_FIXED_KD_PARAM,
    /* ODE's own third knob of a contact (Gazebo's <min_depth>; Gazebo's
     * world default contact_surface_layer is 1 mm): the spring acts on the
     * depth beyond it, kp (depth - min_depth)+, the damper on the whole
     * rate (contact.cpp 142-148).  Not fitted by calibrate: on Table I every
     * layer > 0 lengthens the error at every kp, kd scanned (docs/studies.md) */
    [P_MIN_DEPTH] = {.name = "min_depth", .unit = "m", .type = WB_PARAM_REAL, .def = 0.0, .lo = 0.0, .hi = 0.01,
                     .help = "ODE's contact surface layer (dWorldSetContactSurfaceLayer, SDF <min_depth>): the "
                             "spring acts on the penetration beyond it",
                     .flags = 0, .fit_lo = 0.0, .fit_hi = 0.0},
    /* ODE's cap on a contact's correcting velocity (contact.cpp 150-155:
     * the normal row's push-out worldFPS soft_erp depth is cut to it), so
     * the spring's force kp depth to (dt kp + kd) max_vel: a fixed spring
     * that saturates and then yields.  The default, Gazebo's world default,
     * never binds on these walkers (the push-out stays below 1 m/s), so it
     * is ODE's own infinite one to the bit.  Fitted between 0.01 m/s (SDF's
     * default <max_vel>; below it the cap holds the walker's weight only
     * with dt kp + kd > 2000 N s/m) and 1 m/s (above it the cap never binds
     * here: the search would be flat); the default lies outside, so a
     * calibration starts at the bounds' middle (docs/studies.md) */
    [P_MAX_VEL] = {.name = "max_vel", .unit = "m/s", .type = WB_PARAM_REAL, .def = 100.0, .lo = 0.0, .hi = 1e6,
                   .help = "ODE's cap on a contact's correcting velocity (dWorldSetContactMaxCorrectingVel, SDF "
                           "<max_vel>): the spring's force is cut to (dt kp + kd) max_vel",
                   .flags = WB_PARAM_FIT | WB_PARAM_LOG, .fit_lo = 0.01, .fit_hi = 1.0},
};

static int ode_create(const wb_desc *d, const wb_params *prm, void **content, wb_error *err, int mode,
                      const char *name)
{
    pthread_once(&ode_once, ode_init_once);
    if (!ode_double_ok)
        return wb_fail(err, WB_ERR_SOLVER, "%s: the installed ODE is not built in double precision", name);
    for (int i = 0; i < 2; ++i) {
        if (!(d->leg[i].J > 0))
            return wb_fail(err, WB_ERR_INPUT, "%s: leg %d has J = 0; a rigid body needs J > 0", name, i + 1);
        if (d->foot.shape == WB_FOOT_SPHERE && !(d->leg[i].r > 0))
            return wb_fail(err, WB_ERR_INPUT, "%s: leg %d has a point foot (r = 0); ODE's sphere needs r > 0", name, i + 1);
    }
    if (d->M != 0)
        return wb_fail(err, WB_ERR_INPUT, "%s: a hip point mass (model.M) is not built in the 3-D engines", name);
    ode_eng *E = calloc(1, sizeof *E);
    if (!E) return wb_fail(err, WB_ERR_NOMEM, "%s: out of memory", name);
    E->d = d;
    E->mode = mode;
    E->quick = prm->v[P_STEPPER] == 1;
    E->dt = prm->v[P_DT];
    if (mode == MODE_IMPLICIT) {
        E->th_w = prm->v[P_THETA];
        E->passes = (int)prm->v[P_PASSES];
        E->pass_tol = prm->v[P_PASS_TOL];
    }

    jmp_buf here;
    ode_jump = &here;
    if (setjmp(here)) {
        ode_jump = NULL;
        wb_fail(err, WB_ERR_SOLVER, "%s: %s", name, ode_msg);
        ode_destroy(E);
        return WB_ERR_SOLVER;
    }
    dAllocateODEDataForThread(dAllocateMaskAll);
    /* dWorldQuickStep reorders its constraints with ODE's process-wide
     * random numbers: each run starts them afresh, so that a run does not
     * depend on the runs before it in the process (a sweep resumed
     * mid-chain, an MPI rank's earlier chains) */
    dRandSetSeed(0);
    E->world = dWorldCreate();
    dWorldSetGravity(E->world, d->g * sin(d->gamma), -d->g * cos(d->gamma), 0.0);
    /* The law is the only compliance: no global softness or correction. */
    dWorldSetERP(E->world, 0.2);
    dWorldSetCFM(E->world, 1e-10);
    dWorldSetQuickStepNumIterations(E->world, (int)prm->v[P_ITERATIONS]);
    /* the contact rows' right-hand sides exactly as set (implicit_rows()):
     * no surface layer subtracted from the depth, no cap on the correcting
     * velocity (ODE's defaults, made explicit) */
    dWorldSetContactSurfaceLayer(E->world, 0.0);
    dWorldSetContactMaxCorrectingVel(E->world, dInfinity);
    E->ground = dCreatePlane(0, 0.0, 1.0, 0.0, 0.0);
    E->contacts = dJointGroupCreate(0);
    for (int i = 0; i < 2; ++i) {
        const wb_leg *L = &d->leg[i];
        E->body[i] = dBodyCreate(E->world);
        dMass m;
        /* Centred (ODE requires it): J about Z, the other two equal to it. */
        dMassSetParameters(&m, L->m, 0, 0, 0, L->J, L->J, L->J, 0, 0, 0);
        dBodySetMass(E->body[i], &m);
        dBodySetAutoDisableFlag(E->body[i], 0);
        dBodySetDamping(E->body[i], 0.0, 0.0);
        dBodySetGyroscopicMode(E->body[i], 0); /* planar: no gyroscopic term */
        place_leg(E, i);
        const wb_foot_def *fd = &d->foot;
        if (fd->shape == WB_FOOT_CAPSULE)
            E->foot[i] = dCreateCapsule(0, fd->radius, fd->length);
        else if (fd->shape == WB_FOOT_BOX)
            E->foot[i] = dCreateBox(0, fd->length, fd->height, fd->width);
        else
            E->foot[i] = dCreateSphere(0, L->r);
        dGeomSetBody(E->foot[i], E->body[i]);
        /* the foot's centre on the leg axis (geometry.h), e.g. l - c - r below
         * the centre of mass for the round foot */
        double loc[3];
        wb_foot_centre_local(d, i, loc);
        dGeomSetOffsetPosition(E->foot[i], loc[0], loc[1], loc[2]);
        if (fd->shape == WB_FOOT_CAPSULE) { /* ODE's capsule lies along Z: turn it to X */
            dMatrix3 Rc;
            dRFromAxisAndAngle(Rc, 0, 1, 0, M_PI / 2);
            dGeomSetOffsetRotation(E->foot[i], Rc);
        }
        E->plane[i] = dJointCreatePlane2D(E->world, 0);
        dJointAttach(E->plane[i], E->body[i], 0);
    }
    E->hinge = dJointCreateHinge(E->world, 0);
    dJointAttach(E->hinge, E->body[0], E->body[1]);
    dJointSetHingeAnchor(E->hinge, d->init.x0, d->init.y0, 0.0);
    dJointSetHingeAxis(E->hinge, 0, 0, 1);
    /* native-fixed: the linearized law at the static penetration under the
     * walker's whole weight (adapter.h) unless set */
    wb_native_fixed_spring(d, &E->kp0, &E->kd0);
    if (mode == MODE_NATIVE_FIXED && !isnan(prm->v[P_KP])) E->kp0 = prm->v[P_KP];
    if (mode == MODE_NATIVE_FIXED && !isnan(prm->v[P_KD])) E->kd0 = prm->v[P_KD];
    if (mode == MODE_NATIVE_FIXED) {
        E->min_depth = prm->v[P_MIN_DEPTH];
        dWorldSetContactSurfaceLayer(E->world, E->min_depth);
        E->max_vel = prm->v[P_MAX_VEL];
        dWorldSetContactMaxCorrectingVel(E->world, E->max_vel);
    }
    if (mode == MODE_NATIVE) E->delta_floor = prm->v[P_FLOOR];
    ode_jump = NULL;
    *content = E;
    return WB_OK;
}

static void ode_state(const void *content, double *t, double q[4], double qd[4]);

/* Foot i's contact with the ground as the law sees it (the probe's query,
 * adapter.h): the native modes' and the round foot's from ODE's own
 * collision (dCollide; the deepest of a box's corners), a forced capsule's
 * or box's from the core's geometry module (libccd). */
static int ode_contact(const void *engine, int i, wb_ground_contact *gc)
{
    const ode_eng *E = engine;
    if (E->mode == MODE_FORCED && E->d->foot.shape != WB_FOOT_SPHERE) {
        const dReal *p = dBodyGetPosition(E->body[i]), *R = dBodyGetRotation(E->body[i]);
        const double com[3] = {p[0], p[1], p[2]};
        const double R3[9] = {R[0], R[1], R[2], R[4], R[5], R[6], R[8], R[9], R[10]};
        return wb_foot_ground_contact(E->d, i, com, R3, 0, gc) == 1;
    }
    dContactGeom cg[MAX_CONTACTS];
    const int n = dCollide(E->foot[i], E->ground, MAX_CONTACTS, cg, sizeof cg[0]);
    int deep = 0;
    for (int k = 1; k < n; ++k)
        if (cg[k].depth > cg[deep].depth) deep = k;
    if (n > 0) {
        gc->depth = cg[deep].depth;
        for (int k = 0; k < 3; ++k) {
            gc->point[k] = cg[deep].pos[k];
            gc->normal[k] = cg[deep].normal[k];
        }
    }
    return n > 0;
}

static void ode_point_vel(const void *engine, int i, const double p[3], double v[3])
{
    const ode_eng *E = engine;
    dVector3 w;
    dBodyGetPointVel(E->body[i], p[0], p[1], p[2], w);
    for (int k = 0; k < 3; ++k) v[k] = w[k];
}

/* The law at foot i now (adapter.h's wb_forced_law): 1 when it acts, with
 * the world force F to apply at gc->point. */
static int forced_law(const ode_eng *E, const wb_roles *roles, int i, wb_foot_force *ff,
                      wb_ground_contact *gc, double F[3])
{
    double t, q[4], qd[4];
    ode_state(E, &t, q, qd);
    const wb_leg_probe probe = {.contact = ode_contact, .point_vel = ode_point_vel, .engine = E};
    return wb_forced_law(E->d, roles, i, q, &probe, ff, gc, F);
}

static void apply_forced(ode_eng *E, const wb_roles *roles)
{
    for (int i = 0; i < 2; ++i) {
        wb_ground_contact gc;
        double F[3];
        if (forced_law(E, roles, i, &E->applied[i], &gc, F))
            dBodyAddForceAtPos(E->body[i], F[0], F[1], F[2], gc.point[0], gc.point[1], gc.point[2]);
    }
}

/* The spring and damper of a native contact at depth [N/m, N s/m]; 0: none. */
static int native_spring(const ode_eng *E, double depth, double *kp, double *kd)
{
    *kp = E->kp0;
    *kd = E->kd0;
    if (E->mode == MODE_NATIVE) /* the law linearized at this depth */
        return wb_native_spring(&E->d->contact, depth, E->delta_floor, kp, kd);
    return 1;
}

static void make_native_contacts(ode_eng *E, const wb_roles *roles, double h)
{
    dJointGroupEmpty(E->contacts);
    for (int i = 0; i < 2; ++i) {
        E->ncontacts[i] = 0;
        /* the geometry the law would see, at the deepest point (N and f are
         * read back after the step) */
        wb_ground_contact gc;
        if (!forced_law(E, roles, i, &E->applied[i], &gc, NULL)) continue;
        const dReal *com = dBodyGetPosition(E->body[i]);
        for (int k = 0; k < 3; ++k) E->contact_arm[i][k] = gc.point[k] - com[k];
        dContactGeom cg[MAX_CONTACTS];
        const int n = dCollide(E->foot[i], E->ground, MAX_CONTACTS, cg, sizeof cg[0]);
        /* each point's spring, then the foot's shared among them (a box's
         * corners: the foot carries the law of its deepest point once) */
        double kps[MAX_CONTACTS], kds[MAX_CONTACTS], at[MAX_CONTACTS];
        for (int k = 0; k < n; ++k) {
            at[k] = E->mode == MODE_NATIVE ? fmax(cg[k].depth, E->delta_floor) : cg[k].depth;
            native_spring(E, cg[k].depth, &kps[k], &kds[k]);
        }
        wb_native_share(n, at, kps, kds);
        for (int k = 0; k < n; ++k) {
            const double kp = kps[k], kd = kds[k];
            if (!(h * kp + kd > 0)) continue;
            dContact ct;
            memset(&ct, 0, sizeof ct);
            ct.geom = cg[k];
            ct.surface.mode = dContactSoftERP | dContactSoftCFM | dContactApprox1;
            ct.surface.mu = E->d->contact.mud;
            ct.surface.soft_erp = h * kp / (h * kp + kd);
            ct.surface.soft_cfm = 1.0 / (h * kp + kd);
            dJointID j = dJointCreateContact(E->world, E->contacts, &ct);
            dJointAttach(j, E->body[i], 0);
            dJointSetFeedback(j, &E->fb[i][E->ncontacts[i]]);
            for (int a = 0; a < 3; ++a) E->contact_pos[i][E->ncontacts[i]][a] = cg[k].pos[a];
            E->ncontacts[i]++;
        }
    }
}

/* ---- ode-implicit: the law in the contact rows ------------------------------
 *
 * What ODE 0.16.2 does with a contact joint's rows (Debian's source package
 * ode_0.16.2-1, ode/src/; line numbers of that version):
 *
 *   joints/contact.cpp getInfo1 (56-71): with dContactMu2 (= dContactAxisDep)
 *       a friction row counts only if its mu > 0: mu2 = 0 gives one friction
 *       row.  Without the flag (101-105) mu > 0 makes two, and the second,
 *       along n x fdir1 = -Z, would fight Plane2D.
 *   getInfo2, normal row: 142-148  c = worldFPS soft_erp (depth - min_depth,
 *       clamped at 0) + motionN, capped at contactp.max_vel (154-155); 205-209
 *       rhs = c, cfm = soft_cfm; lo = 0, hi = inf.  Friction row 1 along
 *       fdir1 (dContactFDir1): 245 rhs = motion1, 249 cfm = slip1, lo = -mu,
 *       hi = mu, and 258 findex = the normal row with dContactApprox1_1.
 *   step.cpp (dWorldStep): 1101-1102 rhs and cfm both times stepsizeRecip;
 *       1168 cfm/h on A's diagonal; 1246-1248 and 433-455 rhs/h minus
 *       J (v/h + M^-1 fe); the LCP (J M^-1 J' + cfm/h) lambda = rhs/h -
 *       J (v/h + M^-1 fe) + w; 1562 v' = v + h M^-1 (fe + J' lambda).  For a
 *       row strictly inside its bounds (w = 0), times h:
 *                  J v' = c - cfm lambda,                              (1)
 *       lambda a force [N]; J' lambda is what dJointFeedback's f1 receives.
 *   quickstep.cpp: the same rows and the same 1/h scaling (1511-1512),
 *       solved by SOR: (1) to its iterations' convergence; the friction
 *       bound from the current normal lambda (2836).
 *   lcp.cpp (Dantzig): the findex rows are moved to the end (504-516) and
 *       their bounds set once, hi = |mu x_normal| (909-926), from the normal
 *       forces of the problem solved so far, i.e. without friction; the
 *       normal force moves on as the friction enters.  solve_rows() below
 *       repairs that.
 *
 * The normal row.  With n = +Y, J_n v' = -r', r' the penetration rate at the
 * step's end at the step-start contact point (the step's Jacobian).  The
 * law over the step, the end penetration predicted as delta + h r' and the
 * law linearized at the step's state (N0, Kt = dN/d delta, Ct = dN/d rate,
 * wb_law_normal's partials), weighted by theta:
 *     lambda = N0 + theta [Kt h r' + Ct (r' - r)] = a + b r',
 *     a = N0 - theta Ct r,   b = theta (h Kt + Ct).
 * (1) gives lambda = (c + r')/cfm: cfm = 1/b, c = a/b.  In ODE's own terms
 * that is its soft contact with kp = theta Kt, kd = theta Ct at an
 * effective depth:
 *     soft_cfm = 1/(h kp + kd),  soft_erp = h kp/(h kp + kd),  depth = a/kp,
 * as worldFPS soft_erp depth = (1/h)(h kp/(h kp + kd))(a/kp) = a/b.  With
 * surface layer 0 and no velocity cap (set in ode_create) nothing else
 * enters.  In the first solve a = delta^3/2 (k + (1 - theta) c r) > 0
 * whenever N0 > 0; a re-linearized solve can make a < 0, which ODE's depth
 * cannot carry (clamped at 0): then soft_erp = 0 and motionN = a/b.
 * lambda >= 0 is the law's clamp (no adhesion).  theta >= 1/2 keeps the
 * linearized spring stable at any h (amplification 1/(1 + theta W^2) per
 * step, W = h (Kt/m)^1/2; below 1/2 only while W^2 < 4/(1 - 2 theta)).
 *
 * The friction row.  Along fdir1 = +X, J_t v' = v', the slip at the step's
 * end through the step's Jacobian.  The law f = mu(v) N linearized about
 * the step's slip v:
 *     lambda = f0 + F' (v' - v),  f0 = mu(v) Nf,  F' = slope(v) Nf.
 * (1) with slip1 = -1/F' (> 0 for F' < 0) and motion1 = v + slip1 f0:
 *     lambda = (motion1 - v')/slip1 = f0 + F' (v' - v),
 * exactly.  The friction is fully implicit (no theta): its slope, up to
 * 1.5 mus N/vs, is the stiff part of the law, and a trapezoidal weight
 * would ring at -1 per step.  The slope is the tangent mu'(v) Nf while it
 * is at least half as steep as the secant mu(v)/v Nf; near |v| = vs, where
 * the tangent vanishes, on the Stribeck branch vs < |v| < vd, where it is
 * > 0 (a row that is not positive definite), and past vd, the secant,
 * which is dissipative and passes through 0.  mu = mus with
 * dContactApprox1_1 bounds |lambda_f| <= mus lambda_N by the step's own
 * normal force (the predicted N, not the step-start one, which would lag
 * a 2 ms impact).  Nf, the N scaling f0 and F', is the normal row at
 * unchanged velocity, a + b r = N0 + theta Kt h r: the same prediction.
 *
 * Passes (passes > 1).  After a solve, the law at the end-of-step state
 * (ODE's collision and point velocity after the step: delta_e, r_e, v_e)
 * is compared with what the rows carried; if they differ by more than
 * pass_tol N the bodies go back to the step's start and the rows are
 * re-linearized there — Newton's method on
 *     lambda_N = (1 - theta) N0 + theta N(delta_e, r_e),
 *     lambda_f = mu(v_e) lambda_N:
 *     a = (1 - theta) N0 + theta (N(e) - S r'_k),  b = theta S,
 *     S = h Kt(e) + Ct(e),  f0 = mu(v_e) lambda_N,k,  F' = slope(v_e) lambda_N,k,
 *     vlin = v'_k  (the previous solve's row velocities r'_k, v'_k).
 * With theta = 1 the converged force is the law at the step's end.  The end
 * state's slip v_e differs from the row's v'_k by the contact point's
 * motion over the step (h omega^2 times the lever arm, ~4e-5 m/s at 5e-4 s
 * in stance: of the order of vs), which is why the law is evaluated at
 * the end state and not through the step's Jacobian.
 *
 * Every number of the law comes from law.h. */

/* The slope of the friction row [N s/m] at slip v with normal force Nf. */
static double friction_slope(const wb_contact *c, double v, double Nf)
{
    double dmu;
    const double mu = wb_law_friction_coef(c, v, &dmu);
    if (v == 0.0) return dmu * Nf;
    const double secant = mu / v;
    return (dmu < 0.0 && dmu <= 0.5 * secant) ? dmu * Nf : secant * Nf;
}

/* The velocity of leg i's material point at arm from its centre of mass
 * (dBodyGetPointVel with the step-start lever arm): J v. */
static void arm_vel(ode_eng *E, int i, const double arm[3], double v[3])
{
    const dReal *lv = dBodyGetLinearVel(E->body[i]), *w = dBodyGetAngularVel(E->body[i]);
    v[0] = lv[0] + w[1] * arm[2] - w[2] * arm[1];
    v[1] = lv[1] + w[2] * arm[0] - w[0] * arm[2];
    v[2] = lv[2] + w[0] * arm[1] - w[1] * arm[0];
}

/* Builds foot i's contact joint from its row (see the block above). */
static void implicit_joint(ode_eng *E, int i, double h, double bound)
{
    const struct irow *R = &E->row[i];
    dContact ct;
    memset(&ct, 0, sizeof ct);
    ct.geom.depth = R->cg.depth;
    for (int k = 0; k < 3; ++k) {
        ct.geom.pos[k] = R->cg.point[k];
        ct.geom.normal[k] = R->cg.normal[k];
    }
    ct.geom.g1 = E->foot[i];
    ct.geom.g2 = E->ground;
    ct.surface.mode = dContactSoftERP | dContactSoftCFM | dContactMu2 | dContactFDir1;
    /* normal: cfm = 1/(h kp + kd), c = a cfm */
    ct.surface.soft_cfm = 1.0 / R->b;
    if (R->a >= 0.0 && R->kp > 0.0) {
        ct.surface.soft_erp = h * R->kp / R->b;
        ct.geom.depth = R->a / R->kp;
    } else {
        ct.surface.mode |= dContactMotionN;
        ct.surface.soft_erp = 0.0;
        ct.geom.depth = 0.0;
        ct.surface.motionN = R->a / R->b;
    }
    /* friction along +X only */
    ct.fdir1[0] = 1.0;
    ct.surface.mu2 = 0.0;
    if (R->fs < 0.0) {
        ct.surface.mode |= dContactSlip1 | dContactMotion1;
        if (bound < 0.0) { /* |lambda_f| <= mus lambda_N through findex */
            ct.surface.mode |= dContactApprox1_1;
            ct.surface.mu = E->d->contact.mus;
        } else { /* a repair: the bound as a force [N] */
            ct.surface.mu = bound;
        }
        ct.surface.slip1 = -1.0 / R->fs;
        ct.surface.motion1 = R->vlin + ct.surface.slip1 * R->f0;
    } else {
        ct.surface.mu = 0.0; /* no slope, no friction row */
    }
    dJointID j = dJointCreateContact(E->world, E->contacts, &ct);
    dJointAttach(j, E->body[i], 0);
    memset(&E->fb[i][0], 0, sizeof E->fb[i][0]);
    dJointSetFeedback(j, &E->fb[i][0]);
}

/* The bodies' state, to put back between passes. */
typedef struct body_state {
    dReal pos[2][3], quat[2][4], lvel[2][3], avel[2][3];
    double theta[2];
} body_state;

static void save_bodies(const ode_eng *E, body_state *s)
{
    for (int i = 0; i < 2; ++i) {
        memcpy(s->pos[i], dBodyGetPosition(E->body[i]), sizeof s->pos[i]);
        memcpy(s->quat[i], dBodyGetQuaternion(E->body[i]), sizeof s->quat[i]);
        memcpy(s->lvel[i], dBodyGetLinearVel(E->body[i]), sizeof s->lvel[i]);
        memcpy(s->avel[i], dBodyGetAngularVel(E->body[i]), sizeof s->avel[i]);
        s->theta[i] = E->theta[i];
    }
}

static void restore_bodies(ode_eng *E, const body_state *s)
{
    for (int i = 0; i < 2; ++i) {
        dBodySetPosition(E->body[i], s->pos[i][0], s->pos[i][1], s->pos[i][2]);
        dBodySetQuaternion(E->body[i], s->quat[i]);
        dBodySetLinearVel(E->body[i], s->lvel[i][0], s->lvel[i][1], s->lvel[i][2]);
        dBodySetAngularVel(E->body[i], s->avel[i][0], s->avel[i][1], s->avel[i][2]);
        E->theta[i] = s->theta[i];
    }
}

/* The law at foot i now (after a solve): penetration, rate, slip and the
 * normal force with its partials; 0 without contact. */
static double law_now(ode_eng *E, int i, double *delta, double *rate, double *vt, double *Kt, double *Ct)
{
    static const wb_roles loaded = {.role = {WB_STANCE, WB_STANCE}};
    wb_foot_force ff;
    *Kt = *Ct = 0.0;
    const int in = forced_law(E, &loaded, i, &ff, NULL, NULL);
    *delta = ff.delta;
    *rate = ff.delta_dot;
    *vt = ff.vt;
    return in ? wb_law_normal(&E->d->contact, *delta, *rate, Kt, Ct) : 0.0;
}

/* Most re-solves of one step that repair its friction bound. */
enum { MAX_REPAIRS = 8 };

/* Solves the step with the rows as they are, from the bodies' state s0,
 * and reads back what the rows carried.  ODE's Dantzig solver fixes the
 * Approx1 bound mus lambda_N when it first reaches a friction row, from
 * the normal forces of the problem solved so far without friction
 * (lcp.cpp, hit_first_friction_index), and the normal force moves on as
 * the friction enters: |lambda_f| can pass mus lambda_N (measured: 5x at
 * a foot unloading to 0.06 N) or stop short of it.  Where the friction is
 * not the row's force clamped to +-mus lambda_N, the step is solved again
 * from s0 with the bound given as a force, mus lambda_N of the last solve,
 * until they agree to 1e-10 mus lambda_N. */
static void solve_rows(ode_eng *E, double h, const body_state *s0)
{
    double bound[2] = {-1.0, -1.0}; /* < 0: findex */
    const double mus = E->d->contact.mus;
    for (int rep = 0;; ++rep) {
        dJointGroupEmpty(E->contacts);
        for (int i = 0; i < 2; ++i)
            if (E->row[i].on) implicit_joint(E, i, h, bound[i]);
        if (E->quick) dWorldQuickStep(E->world, h);
        else dWorldStep(E->world, h);
        E->implicit_solves++;
        int bad = 0;
        for (int i = 0; i < 2; ++i) {
            struct irow *R = &E->row[i];
            if (!R->on) continue;
            R->lamN = E->fb[i][0].f1[1];
            R->lamf = E->fb[i][0].f1[0];
            double v[3];
            arm_vel(E, i, R->arm, v);
            R->r_row = -v[1];
            R->v_row = v[0];
            /* Coulomb at the solved normal force: the row's force, clamped
             * to +-mus lambda_N (no row: no friction) */
            const double cap = fmax(mus * R->lamN, 0.0);
            const double want = R->fs < 0.0 ? fmin(fmax(R->f0 + R->fs * (R->v_row - R->vlin), -cap), cap) : 0.0;
            if (fabs(R->lamf - want) > 1e-10 * cap + 1e-12) {
                bound[i] = cap;
                bad = 1;
            }
        }
        if (!bad || rep == MAX_REPAIRS) {
            if (bad) E->bound_unrepaired++;
            return;
        }
        E->repairs++;
        restore_bodies(E, s0);
    }
}

/* One step of ode-implicit: the rows, the solve(s), the read-back. */
static void implicit_step(ode_eng *E, const wb_roles *roles, double h)
{
    const wb_contact *c = &E->d->contact;
    const double th = E->th_w;
    int any = 0;
    for (int i = 0; i < 2; ++i) {
        struct irow *R = &E->row[i];
        memset(R, 0, sizeof *R);
        wb_foot_force ff;
        if (!forced_law(E, roles, i, &ff, &R->cg, NULL) || !(ff.N > 0.0)) continue;
        double Kt, Ct;
        R->N0 = wb_law_normal(c, ff.delta, ff.delta_dot, &Kt, &Ct);
        const dReal *com = dBodyGetPosition(E->body[i]);
        for (int k = 0; k < 3; ++k) R->arm[k] = R->cg.point[k] - com[k];
        R->S = h * Kt + Ct;
        R->kp = th * Kt;
        R->b = th * R->S;
        R->a = R->N0 - th * Ct * ff.delta_dot;
        const double Nf = fmax(0.0, R->a + R->b * ff.delta_dot); /* N0 + theta Kt h r */
        R->vlin = ff.vt;
        R->f0 = wb_law_friction_coef(c, ff.vt, NULL) * Nf;
        R->fs = friction_slope(c, ff.vt, Nf);
        R->on = 1;
        any = 1;
    }
    if (!any) { /* nothing to solve with the dynamics */
        dJointGroupEmpty(E->contacts);
        if (E->quick) dWorldQuickStep(E->world, h);
        else dWorldStep(E->world, h);
        return;
    }
    body_state s0;
    save_bodies(E, &s0);
    E->implicit_steps++;
    for (int pass = 1;; ++pass) {
        solve_rows(E, h, &s0);
        if (E->passes == 1) break;
        /* the law at the end of this solve, and Newton's next rows */
        for (int i = 0; i < 2; ++i) E->theta[i] = leg_angle(E, i);
        double resid = 0.0;
        struct irow next[2];
        for (int i = 0; i < 2; ++i) {
            struct irow *R = &E->row[i];
            next[i] = *R;
            if (!R->on) continue;
            double de, re, ve, Kt, Ct;
            const double Ne = law_now(E, i, &de, &re, &ve, &Kt, &Ct);
            const double tN = (1.0 - th) * R->N0 + th * Ne;
            const double tf = wb_law_friction_coef(c, ve, NULL) * R->lamN;
            const double scale = fmax(fmax(R->lamN, tN), 1e-12);
            resid = fmax(resid, fmax(fabs(R->lamN - tN), fabs(R->lamf - tf)) / scale);
            struct irow *X = &next[i];
            if (Kt > 0.0 || Ct > 0.0) { /* else the law is 0 there: keep the last slopes */
                X->S = h * Kt + Ct;
                X->kp = th * Kt;
            }
            X->b = th * X->S;
            X->a = (1.0 - th) * R->N0 + th * (Ne - X->S * R->r_row);
            X->vlin = R->v_row;
            X->f0 = tf;
            X->fs = friction_slope(c, ve, R->lamN);
        }
        if (resid <= E->pass_tol || pass == E->passes) {
            E->residual_max = fmax(E->residual_max, resid);
            if (resid > E->pass_tol) E->unconverged++;
            break;
        }
        restore_bodies(E, &s0);
        E->row[0] = next[0];
        E->row[1] = next[1];
    }
}

/* What ode-implicit's rows carried (dJointFeedback), with the geometry of
 * the step's end. */
static void implicit_readback(ode_eng *E, const wb_roles *roles)
{
    (void)roles;
    for (int i = 0; i < 2; ++i) {
        E->theta[i] = leg_angle(E, i);
        const struct irow *R = &E->row[i];
        wb_foot_force *a = &E->applied[i];
        double Kt, Ct;
        law_now(E, i, &a->delta, &a->delta_dot, &a->vt, &Kt, &Ct);
        /* a row the clamp left at 0 (the linearized law would pull) is no
         * contact: the law's N > 0 is what makes one */
        const int carried = R->on && R->lamN > 0.0;
        a->N = carried ? R->lamN : 0.0;
        a->f = carried ? R->lamf : 0.0;
        a->contacts = carried;
        if (carried) {
            a->cop[0] = R->cg.point[0];
            a->cop[1] = R->cg.point[1];
        } else {
            static const wb_roles unloaded = {.role = {WB_SWING, WB_SWING}};
            wb_foot_force ff;
            forced_law(E, &unloaded, i, &ff, NULL, NULL); /* the free foot's lowest point */
            a->cop[0] = ff.cop[0];
            a->cop[1] = ff.cop[1];
        }
        E->rate_after[i] = R->on ? R->r_row : 0.0;
    }
}

static int ode_advance(void *content, const wb_roles *roles, double t_stop, wb_located *ev, wb_error *err)
{
    ode_eng *E = content;
    ev->n = 0;
    const double h = wb_step_size(E->t, E->dt, t_stop);
    jmp_buf here;
    ode_jump = &here;
    if (setjmp(here)) {
        ode_jump = NULL;
        return wb_fail(err, WB_ERR_SOLVER, "%s", ode_msg);
    }
    if (E->mode == MODE_IMPLICIT) {
        implicit_step(E, roles, h);
        implicit_readback(E, roles);
    } else {
        if (E->mode == MODE_FORCED)
            apply_forced(E, roles);
        else
            make_native_contacts(E, roles, h);
        if (E->quick)
            dWorldQuickStep(E->world, h);
        else
            dWorldStep(E->world, h);
    }
    if (E->mode == MODE_NATIVE || E->mode == MODE_NATIVE_FIXED) /* what the contact joints applied */
        for (int i = 0; i < 2; ++i) {
            wb_foot_force *a = &E->applied[i];
            a->N = a->f = 0.0;
            a->contacts = 0;
            double wx = 0, wy = 0;
            for (int k = 0; k < E->ncontacts[i]; ++k) {
                a->N += E->fb[i][k].f1[1];
                a->f += E->fb[i][k].f1[0];
                wx += E->fb[i][k].f1[1] * E->contact_pos[i][k][0];
                wy += E->fb[i][k].f1[1] * E->contact_pos[i][k][1];
                /* the points carrying force (engine.h), as Bullet's adapter
                 * counts them: a joint whose row ended at zero, as in the
                 * step of a lift-off, carried none */
                a->contacts += E->fb[i][k].f1[1] != 0;
            }
            if (a->N > 0) {
                a->cop[0] = wx / a->N;
                a->cop[1] = wy / a->N;
            }
            if (E->ncontacts[i]) {
                /* the constraint's own measure: the new velocities through
                 * the Jacobian of the step's start, i.e. the old lever arm */
                const dReal *v = dBodyGetLinearVel(E->body[i]), *w = dBodyGetAngularVel(E->body[i]);
                const double *r = E->contact_arm[i];
                E->rate_after[i] = -(v[1] + w[2] * r[0] - w[0] * r[2]);
            }
        }
    for (int i = 0; i < 2; ++i) E->theta[i] = leg_angle(E, i);
    ode_jump = NULL;
    E->t += h;
    E->stepped = 1;
    return WB_OK;
}

static void ode_state(const void *content, double *t, double q[4], double qd[4])
{
    const ode_eng *E = content;
    const double c = E->d->leg[0].c;
    dVector3 hip, vhip;
    dBodyGetRelPointPos(E->body[0], 0.0, c, 0.0, hip);
    dBodyGetRelPointVel(E->body[0], 0.0, c, 0.0, vhip);
    *t = E->t;
    q[0] = hip[0];
    q[1] = hip[1];
    qd[0] = vhip[0];
    qd[1] = vhip[1];
    for (int i = 0; i < 2; ++i) {
        q[2 + i] = E->theta[i];
        qd[2 + i] = dBodyGetAngularVel(E->body[i])[2];
    }
}

static void ode_forces(const void *content, const wb_roles *roles, wb_foot_force out[2])
{
    const ode_eng *E = content;
    for (int i = 0; i < 2; ++i) {
        if (E->mode == MODE_FORCED || (E->mode == MODE_IMPLICIT && !E->stepped)) {
            forced_law(E, roles, i, &out[i], NULL, NULL);
        } else if (E->stepped) {
            out[i] = E->applied[i];
        } else if (forced_law(E, roles, i, &out[i], NULL, NULL)) {
            /* before the first step: ODE's spring and damper at the state */
            double kp, kd;
            native_spring(E, out[i].delta, &kp, &kd);
            const double depth = out[i].delta;
            /* the spring's depth: beyond the surface layer, and no deeper
             * than where its force meets the cap (dt kp + kd) max_vel */
            out[i].delta = fmax(0.0, depth - E->min_depth);
            if (E->mode == MODE_NATIVE_FIXED && kp > 0)
                out[i].delta = fmin(out[i].delta, (E->dt * kp + kd) * E->max_vel / kp);
            wb_native_force(kp, kd, &out[i]);
            out[i].delta = depth;
        }
    }
}

static int ode_stats(const void *content, wb_stat *out, int max)
{
    const ode_eng *E = content;
    if (max < 2) return 0;
    out[0] = (wb_stat){"dt_s", E->dt};
    out[1] = (wb_stat){"quickstep", E->quick};
    if (E->mode != MODE_IMPLICIT || max < 7) return 2;
    /* solves per step with a contact, steps that ended at `passes` short of
     * pass_tol, and the largest accepted residual (passes > 1) */
    out[2] = (wb_stat){"solves_per_contact_step",
                       E->implicit_steps ? (double)E->implicit_solves / (double)E->implicit_steps : 0.0};
    out[3] = (wb_stat){"unconverged_steps", (double)E->unconverged};
    out[4] = (wb_stat){"residual_max", E->residual_max};
    out[5] = (wb_stat){"bound_repairs", (double)E->repairs};
    out[6] = (wb_stat){"bound_unrepaired", (double)E->bound_unrepaired};
    return 7;
}

#define ODE_ENGINE(var, cname, MODE, WBMODE, FLAGS, PARAMS, SUMMARY)                         \
    static int var##_create(const wb_desc *d, const wb_params *p, void **c, wb_error *e) \
    {                                                                                    \
        return ode_create(d, p, c, e, MODE, cname);                                      \
    }                                                                                    \
    const wb_engine_ops var = {                                                          \
        .name = cname, .summary = SUMMARY, .mode = WBMODE, .library = "ODE",             \
        .version = WB_ODE_VERSION, .flags = WB_ENGINE_THREAD_BOUND | (FLAGS),            \
        .locates_events = 0, .params = PARAMS,                                           \
        .nparams = (int)(sizeof PARAMS / sizeof PARAMS[0]), .create = var##_create,      \
        .advance = ode_advance, .state = ode_state, .forces = ode_forces,                \
        .stats = ode_stats, .planarity = ode_planarity, .destroy = ode_destroy,          \
    }

ODE_ENGINE(wb_engine_ode_forced, "ode-forced", MODE_FORCED, WB_MODE_FORCED, 0, ode_forced_params,
           "the paper's law applied as forces at ODE's contact points");
ODE_ENGINE(wb_engine_ode_native, "ode-native", MODE_NATIVE, WB_MODE_NATIVE, WB_ENGINE_NATIVE_FORCE,
           ode_native_params, "ODE's soft contact, ERP/CFM re-derived from the law each step");
ODE_ENGINE(wb_engine_ode_native_fixed, "ode-native-fixed", MODE_NATIVE_FIXED, WB_MODE_NATIVE_FIXED,
           WB_ENGINE_NATIVE_FORCE, ode_fixed_params,
           "ODE's soft contact, ERP/CFM fixed once (default: at the static penetration)");
ODE_ENGINE(wb_engine_ode_implicit, "ode-implicit", MODE_IMPLICIT, WB_MODE_IMPLICIT, WB_ENGINE_NATIVE_FORCE,
           ode_implicit_params, "the paper's law linearized into ODE's contact rows, solved with the dynamics");
