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
 *                     penetration, as users normally set them.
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

enum { MODE_FORCED, MODE_NATIVE, MODE_NATIVE_FIXED };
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
    double delta_floor;     /* native: the spring's onset floor [m] */
    double theta[2];        /* last leg angles, for unwrapping [rad] */
    wb_foot_force applied[2];
    double contact_pos[2][MAX_CONTACTS][3]; /* native: the step's contact points */
    double contact_arm[2][3]; /* ... relative to the body's centre of mass then */
    double rate_after[2];     /* native: the penetration rate there after it */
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
       P_KP = NPARAMS, P_KD, NPARAMS_FIXED };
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
static const wb_param_def ode_fixed_params[NPARAMS_FIXED] = {
    ODE_COMMON_PARAMS(WB_ODE_NATIVE_DT),
    [P_KP] = WB_NATIVE_FIXED_KP_PARAM,
    [P_KD] = WB_NATIVE_FIXED_KD_PARAM,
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

    jmp_buf here;
    ode_jump = &here;
    if (setjmp(here)) {
        ode_jump = NULL;
        wb_fail(err, WB_ERR_SOLVER, "%s: %s", name, ode_msg);
        ode_destroy(E);
        return WB_ERR_SOLVER;
    }
    dAllocateODEDataForThread(dAllocateMaskAll);
    E->world = dWorldCreate();
    dWorldSetGravity(E->world, d->g * sin(d->gamma), -d->g * cos(d->gamma), 0.0);
    /* The law is the only compliance: no global softness or correction. */
    dWorldSetERP(E->world, 0.2);
    dWorldSetCFM(E->world, 1e-10);
    dWorldSetQuickStepNumIterations(E->world, (int)prm->v[P_ITERATIONS]);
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
    if (E->mode == MODE_FORCED)
        apply_forced(E, roles);
    else
        make_native_contacts(E, roles, h);
    if (E->quick)
        dWorldQuickStep(E->world, h);
    else
        dWorldStep(E->world, h);
    if (E->mode != MODE_FORCED) /* what the contact joints applied */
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
        if (E->mode == MODE_FORCED) {
            forced_law(E, roles, i, &out[i], NULL, NULL);
        } else if (E->stepped) {
            out[i] = E->applied[i];
        } else if (forced_law(E, roles, i, &out[i], NULL, NULL)) {
            /* before the first step: ODE's spring and damper at the state */
            double kp, kd;
            native_spring(E, out[i].delta, &kp, &kd);
            wb_native_force(kp, kd, &out[i]);
        }
    }
}

static int ode_stats(const void *content, wb_stat *out, int max)
{
    const ode_eng *E = content;
    if (max < 2) return 0;
    out[0] = (wb_stat){"dt_s", E->dt};
    out[1] = (wb_stat){"quickstep", E->quick};
    return 2;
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
