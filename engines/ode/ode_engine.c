/* walkbench — the walker in the Open Dynamics Engine (Debian's ODE 0.16,
 * double precision), docs/model.md §8.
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
 *                     ODE's LCP with the dynamics (ode_implicit.c, where
 *                     the derivation is), read back through dJointFeedback;
 *                     optionally iterated to the law at the step's end.
 *
 * ODE's error handler jumps back into this file instead of letting ODE
 * exit() or abort(): every hook that calls ODE runs under ode_guarded(),
 * and an ODE error is reported as the engine's failure with ODE's message.
 *
 * Plane2D alone holds the bodies in the plane: every force and velocity
 * here lies in it, and the conformance suite measures z and tilt exactly 0
 * along a walk (tests/test_conformance.c), so no re-projection is done.
 */
#include <math.h>
#include <pthread.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ode_internal.h"
#include "walkbench/geometry.h"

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

/* Runs body(arg) with ODE's error handler jumping back here: an ODE error
 * inside it (from any depth of ODE) returns WB_ERR_SOLVER with ODE's
 * message, "NAME: ODE error N: ...".  body is a function of its own, so
 * that nothing it changes lives in a frame setjmp returns to. */
static int ode_guarded(const char *name, void (*body)(void *arg), void *arg, wb_error *err)
{
    jmp_buf here, *outer = ode_jump;
    ode_jump = &here;
    if (setjmp(here)) {
        ode_jump = outer;
        return wb_fail(err, WB_ERR_SOLVER, "%s: %s", name, ode_msg);
    }
    body(arg);
    ode_jump = outer;
    return WB_OK;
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

/* Puts leg i's body at b (adapter.h's wb_leg_body). */
static void place_leg(ode_eng *E, int i, const wb_body_state *bs)
{
    const wb_body_state b = *bs;
    dBodySetPosition(E->body[i], b.com[0], b.com[1], b.com[2]);
    dMatrix3 R;
    dRFromAxisAndAngle(R, 0, 0, 1, b.theta);
    dBodySetRotation(E->body[i], R);
    dBodySetLinearVel(E->body[i], b.v[0], b.v[1], b.v[2]);
    dBodySetAngularVel(E->body[i], 0.0, 0.0, b.omega);
    E->theta[i] = b.theta;
}

double ode_leg_angle(const ode_eng *E, int i)
{
    const dReal *R = dBodyGetRotation(E->body[i]); /* 3 x 4, row-major */
    return wb_unwrap_angle(atan2(R[4], R[0]), E->theta[i]);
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

/* The walker in a new world (ode_create's body, under ode_guarded). */
typedef struct build {
    ode_eng *E;
    const wb_params *prm;
} build;

static void build_world(void *arg)
{
    const build *B = arg;
    ode_eng *E = B->E;
    const wb_desc *d = &E->d;
    const wb_params *prm = B->prm;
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
    /* the contact rows' right-hand sides exactly as set (ode_implicit.c):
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
        wb_body_state b;
        wb_leg_initial_body(d, i, &b);
        place_leg(E, i, &b);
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
    if (E->mode == WB_MODE_NATIVE_FIXED) {
        dWorldSetContactSurfaceLayer(E->world, E->min_depth);
        dWorldSetContactMaxCorrectingVel(E->world, E->max_vel);
    }
}

/* One create for every ODE mode: the mode is self's. */
static int ode_create(const wb_engine_ops *self, const wb_desc *d, const wb_params *prm, void **content,
                      wb_error *err)
{
    const char *name = self->name;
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
    E->d = *d;
    E->name = name;
    E->mode = self->mode;
    E->quick = prm->v[P_STEPPER] == 1;
    E->dt = prm->v[P_DT];
    if (E->mode == WB_MODE_IMPLICIT) {
        E->th_w = prm->v[P_THETA];
        E->passes = (int)prm->v[P_PASSES];
        E->pass_tol = prm->v[P_PASS_TOL];
    }
    /* native-fixed: the linearized law at the static penetration under the
     * walker's whole weight (adapter.h) unless set */
    wb_native_fixed_spring(d, &E->kp0, &E->kd0);
    if (E->mode == WB_MODE_NATIVE_FIXED) {
        if (!isnan(prm->v[P_KP])) E->kp0 = prm->v[P_KP];
        if (!isnan(prm->v[P_KD])) E->kd0 = prm->v[P_KD];
        E->min_depth = prm->v[P_MIN_DEPTH];
        E->max_vel = prm->v[P_MAX_VEL];
    }
    if (E->mode == WB_MODE_NATIVE) E->delta_floor = prm->v[P_FLOOR];
    build B = {E, prm};
    if (ode_guarded(name, build_world, &B, err) != WB_OK) {
        ode_destroy(E);
        return WB_ERR_SOLVER;
    }
    *content = E;
    return WB_OK;
}

static void ode_state_now(const ode_eng *E, double *t, double q[4], double qd[4]);

/* Foot i's contact with the ground as the law sees it (the probe's query,
 * adapter.h): the native modes' and the round foot's from ODE's own
 * collision (dCollide; the deepest of a box's corners), a forced capsule's
 * or box's from the core's geometry module (libccd). */
static int ode_contact(const void *engine, int i, wb_ground_contact *gc)
{
    const ode_eng *E = engine;
    if (E->mode == WB_MODE_FORCED && E->d.foot.shape != WB_FOOT_SPHERE) {
        const dReal *p = dBodyGetPosition(E->body[i]), *R = dBodyGetRotation(E->body[i]);
        const double com[3] = {p[0], p[1], p[2]};
        const double R3[9] = {R[0], R[1], R[2], R[4], R[5], R[6], R[8], R[9], R[10]};
        return wb_foot_ground_contact(&E->d, i, com, R3, 0, gc) == 1;
    }
    dContactGeom cg[ODE_MAX_CONTACTS];
    const int n = dCollide(E->foot[i], E->ground, ODE_MAX_CONTACTS, cg, sizeof cg[0]);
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

int ode_forced_law(const ode_eng *E, const wb_roles *roles, int i, wb_foot_force *ff, wb_ground_contact *gc,
                   double F[3])
{
    double t, q[4], qd[4];
    ode_state_now(E, &t, q, qd);
    const wb_leg_probe probe = {.contact = ode_contact, .point_vel = ode_point_vel, .engine = E};
    return wb_forced_law(&E->d, roles, i, q, &probe, ff, gc, F);
}

void ode_world_step(ode_eng *E, double h)
{
    if (E->quick)
        dWorldQuickStep(E->world, h);
    else
        dWorldStep(E->world, h);
}

static void apply_forced(ode_eng *E, const wb_roles *roles)
{
    for (int i = 0; i < 2; ++i) {
        wb_ground_contact gc;
        double F[3];
        if (ode_forced_law(E, roles, i, &E->applied[i], &gc, F))
            dBodyAddForceAtPos(E->body[i], F[0], F[1], F[2], gc.point[0], gc.point[1], gc.point[2]);
    }
}

/* The spring and damper of a native contact at depth [N/m, N s/m]; 0: none. */
static int native_spring(const ode_eng *E, double depth, double *kp, double *kd)
{
    *kp = E->kp0;
    *kd = E->kd0;
    if (E->mode == WB_MODE_NATIVE) /* the law linearized at this depth */
        return wb_native_spring(&E->d.contact, depth, E->delta_floor, kp, kd);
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
        if (!ode_forced_law(E, roles, i, &E->applied[i], &gc, NULL)) continue;
        const dReal *com = dBodyGetPosition(E->body[i]);
        for (int k = 0; k < 3; ++k) E->contact_arm[i][k] = gc.point[k] - com[k];
        dContactGeom cg[ODE_MAX_CONTACTS];
        const int n = dCollide(E->foot[i], E->ground, ODE_MAX_CONTACTS, cg, sizeof cg[0]);
        /* each point's spring, then the foot's shared among them (a box's
         * corners: the foot carries the law of its deepest point once) */
        double kps[ODE_MAX_CONTACTS], kds[ODE_MAX_CONTACTS], at[ODE_MAX_CONTACTS];
        for (int k = 0; k < n; ++k) {
            at[k] = E->mode == WB_MODE_NATIVE ? fmax(cg[k].depth, E->delta_floor) : cg[k].depth;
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
            ct.surface.mu = E->d.contact.mud;
            ode_soft_row(h, kp, kd, &ct.surface.soft_erp, &ct.surface.soft_cfm);
            dJointID j = dJointCreateContact(E->world, E->contacts, &ct);
            dJointAttach(j, E->body[i], 0);
            dJointSetFeedback(j, &E->fb[i][E->ncontacts[i]]);
            for (int a = 0; a < 3; ++a) E->contact_pos[i][E->ncontacts[i]][a] = cg[k].pos[a];
            E->ncontacts[i]++;
        }
    }
}

/* What the native contact joints applied over the step just taken
 * (dJointFeedback), into E->applied, and the penetration rate after it. */
static void native_readback(ode_eng *E)
{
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
}

/* The hooks' bodies run under ode_guarded(): one call's arguments. */
typedef struct ode_call {
    ode_eng *E;             /* advance */
    const ode_eng *cE;      /* state, forces */
    const wb_roles *roles;
    double t_stop;
    double *t, *q, *qd;
    wb_foot_force *out;
} ode_call;

/* The fault hook's failure at `call`: an ODE call with an argument ODE's
 * own checks refuse, so that ODE's error handler fires from inside ODE
 * (its message: "... in dWorldStep()", "... in dBodyGetLinearVel()",
 * "no contacts requested in dCollide()"). */
static void faulted(const ode_eng *E, wb_engine_call call)
{
    if (E->fault != 1 + (int)call) return;
    dContactGeom cg;
    switch (call) {
    case WB_CALL_ADVANCE: dWorldStep(E->world, 0.0); break;
    case WB_CALL_STATE: dBodyGetLinearVel(NULL); break;
    case WB_CALL_FORCES: dCollide(E->foot[0], E->ground, 0, &cg, sizeof cg); break;
    }
}

static void advance_body(void *arg)
{
    const ode_call *c = arg;
    ode_eng *E = c->E;
    faulted(E, WB_CALL_ADVANCE);
    const double h = wb_step_size(E->t, E->dt, c->t_stop);
    if (E->mode == WB_MODE_IMPLICIT) {
        ode_implicit_step(E, c->roles, h);
        ode_implicit_readback(E);
    } else {
        if (E->mode == WB_MODE_FORCED)
            apply_forced(E, c->roles);
        else
            make_native_contacts(E, c->roles, h);
        ode_world_step(E, h);
        if (E->mode != WB_MODE_FORCED) native_readback(E);
    }
    for (int i = 0; i < 2; ++i) E->theta[i] = ode_leg_angle(E, i);
    E->t += h;
}

static int ode_advance(void *content, const wb_roles *roles, double t_stop, wb_located *ev, wb_error *err)
{
    (void)ev; /* the run loop finds the crossings */
    ode_eng *E = content;
    ode_call c = {.E = E, .roles = roles, .t_stop = t_stop};
    return ode_guarded(E->name, advance_body, &c, err);
}

/* The paper's q and qd from the bodies: the hip from leg 1's body. */
static void ode_state_now(const ode_eng *E, double *t, double q[4], double qd[4])
{
    const double c = E->d.leg[0].c;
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

static void state_body(void *arg)
{
    const ode_call *c = arg;
    faulted(c->cE, WB_CALL_STATE);
    ode_state_now(c->cE, c->t, c->q, c->qd);
}

static int ode_state(const void *content, double *t, double q[4], double qd[4], wb_error *err)
{
    const ode_eng *E = content;
    ode_call c = {.cE = E, .t = t, .q = q, .qd = qd};
    return ode_guarded(E->name, state_body, &c, err);
}

/* forces(): ode-forced's law now; the other modes' read-back of the last
 * step. */
static void forces_body(void *arg)
{
    const ode_call *c = arg;
    const ode_eng *E = c->cE;
    faulted(E, WB_CALL_FORCES);
    for (int i = 0; i < 2; ++i) {
        if (E->mode == WB_MODE_FORCED)
            ode_forced_law(E, c->roles, i, &c->out[i], NULL, NULL);
        else
            c->out[i] = E->applied[i];
    }
}

/* Before the first step: ode-implicit's law at the state, a native mode's
 * ODE spring and damper there. */
static void forces_at_start_body(void *arg)
{
    const ode_call *c = arg;
    const ode_eng *E = c->cE;
    faulted(E, WB_CALL_FORCES);
    for (int i = 0; i < 2; ++i) {
        wb_foot_force *o = &c->out[i];
        if (!ode_forced_law(E, c->roles, i, o, NULL, NULL) || E->mode == WB_MODE_IMPLICIT) continue;
        double kp, kd;
        native_spring(E, o->delta, &kp, &kd);
        const double depth = o->delta;
        /* the spring's depth: beyond the surface layer, and no deeper than
         * where its force meets the cap (dt kp + kd) max_vel */
        o->delta = fmax(0.0, depth - E->min_depth);
        if (E->mode == WB_MODE_NATIVE_FIXED && kp > 0) o->delta = fmin(o->delta, (E->dt * kp + kd) * E->max_vel / kp);
        wb_native_force(kp, kd, o);
        o->delta = depth;
    }
}

static int ode_forces(const void *content, const wb_roles *roles, wb_foot_force out[2], wb_error *err)
{
    const ode_eng *E = content;
    ode_call c = {.cE = E, .roles = roles, .out = out};
    return ode_guarded(E->name, forces_body, &c, err);
}

static int ode_forces_at_start(const void *content, const wb_roles *roles, wb_foot_force out[2], wb_error *err)
{
    const ode_eng *E = content;
    ode_call c = {.cE = E, .roles = roles, .out = out};
    return ode_guarded(E->name, forces_at_start_body, &c, err);
}

typedef struct ode_new_state {
    ode_eng *E;
    const double *q, *qd;
} ode_new_state;

static void set_state_body(void *arg)
{
    const ode_new_state *c = arg;
    for (int i = 0; i < 2; ++i) {
        wb_body_state b;
        wb_leg_body(&c->E->d, i, c->q, c->qd, &b);
        place_leg(c->E, i, &b);
    }
    memset(c->E->applied, 0, sizeof c->E->applied);
}

static int ode_set_state(void *content, const double q[4], const double qd[4], wb_error *err)
{
    ode_eng *E = content;
    ode_new_state c = {E, q, qd};
    return ode_guarded(E->name, set_state_body, &c, err);
}

static int ode_fault(void *content, wb_engine_call call, wb_error *err)
{
    (void)err;
    ((ode_eng *)content)->fault = 1 + (int)call;
    return WB_OK;
}

static int ode_stats(const void *content, wb_stat *out, int max)
{
    const ode_eng *E = content;
    if (max < 2) return 0;
    out[0] = (wb_stat){"dt_s", E->dt};
    out[1] = (wb_stat){"quickstep", E->quick};
    if (E->mode != WB_MODE_IMPLICIT || max < 7) return 2;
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

/* Every ODE mode: one create, the mode as data. */
#define ODE_ENGINE(var, cname, MODE, FLAGS, PARAMS, SUMMARY, ...)                              \
    const wb_engine_ops var = {.name = cname, .summary = SUMMARY, .mode = MODE, .library = "ODE",  \
                               .version = WB_ODE_VERSION, .flags = WB_ENGINE_THREAD_BOUND | (FLAGS), \
                               .params = PARAMS, .nparams = (int)(sizeof PARAMS / sizeof PARAMS[0]), \
                               .create = ode_create, .advance = ode_advance, .state = ode_state,    \
                               .forces = ode_forces, .destroy = ode_destroy, .stats = ode_stats,    \
                               .planarity = ode_planarity, .set_state = ode_set_state, .fault = ode_fault, \
                               __VA_ARGS__}

ODE_ENGINE(wb_engine_ode_forced, "ode-forced", WB_MODE_FORCED, 0, ode_forced_params,
           "the paper's law applied as forces at ODE's contact points", .forces_at_start = NULL);
ODE_ENGINE(wb_engine_ode_native, "ode-native", WB_MODE_NATIVE, WB_ENGINE_NATIVE_FORCE, ode_native_params,
           "ODE's soft contact, ERP/CFM re-derived from the law each step", .forces_at_start = ode_forces_at_start);
ODE_ENGINE(wb_engine_ode_native_fixed, "ode-native-fixed", WB_MODE_NATIVE_FIXED, WB_ENGINE_NATIVE_FORCE,
           ode_fixed_params, "ODE's soft contact, ERP/CFM fixed once (default: at the static penetration)",
           .forces_at_start = ode_forces_at_start, .snippets = ode_snippets, .snippet_read = ode_snippet_read,
           .model_file = ode_model_file);
ODE_ENGINE(wb_engine_ode_implicit, "ode-implicit", WB_MODE_IMPLICIT, WB_ENGINE_NATIVE_FORCE, ode_implicit_params,
           "the paper's law linearized into ODE's contact rows, solved with the dynamics",
           .forces_at_start = ode_forces_at_start);
