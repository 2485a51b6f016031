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
 * here lies in it, and the planarity test measures z and tilt exactly 0
 * over 10 s, so no re-projection is done.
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

#include "walkbench/geometry.h"
#include "walkbench/law.h"
#include "walkbench/walker.h"

enum { MODE_FORCED, MODE_NATIVE, MODE_NATIVE_FIXED };
enum { MAX_CONTACTS = 4 }; /* per foot: a flat box foot touches at 4 corners */

typedef struct ode_eng {
    const wb_desc *d;
    const wb_roles *roles;
    int mode, quick;
    double dt, t;
    dWorldID world;
    dBodyID body[2];
    dJointID hinge, plane[2];
    dGeomID foot[2], ground;
    dJointGroupID contacts;
    dJointFeedback fb[2][MAX_CONTACTS];
    int ncontacts[2];       /* contact joints this step (native) */
    double kp0, kd0;        /* native-fixed constants [N/m, N s/m] */
    double theta[2];        /* last leg angles, for unwrapping [rad] */
    wb_foot_force applied[2];
    double contact_pos[2][3]; /* native: the deepest contact point of the step */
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
    const wb_desc *d = E->d;
    const wb_leg *L = &d->leg[i];
    const double th = i ? d->init.theta2 : d->init.theta1;
    const double w = i ? d->init.omega2 : d->init.omega1;
    const double s = sin(th), c = cos(th);
    dBodySetPosition(E->body[i], d->init.x0 + L->c * s, d->init.y0 - L->c * c, 0.0);
    dMatrix3 R;
    dRFromAxisAndAngle(R, 0, 0, 1, th);
    dBodySetRotation(E->body[i], R);
    dBodySetLinearVel(E->body[i], d->init.vx0 + L->c * w * c, d->init.vy0 + L->c * w * s, 0.0);
    dBodySetAngularVel(E->body[i], 0.0, 0.0, w);
    E->theta[i] = th;
}

static double leg_angle(ode_eng *E, int i)
{
    const dReal *R = dBodyGetRotation(E->body[i]);
    double th = atan2(R[4], R[0]);
    /* continuous across +-pi */
    while (th - E->theta[i] > M_PI) th -= 2 * M_PI;
    while (th - E->theta[i] < -M_PI) th += 2 * M_PI;
    return th;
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

/* Out-of-plane drift of the bodies (for the planarity test). */
double wb_ode_planarity(const void *content)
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

static int ode_create(const wb_desc *d, const wb_engine_opts *o, const wb_roles *roles,
                      void **content, wb_error *err, int mode, const char *name,
                      double default_dt)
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
    E->roles = roles;
    E->mode = mode;
    E->quick = o->variant == 1;
    E->dt = o->dt > 0 ? o->dt : default_dt;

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
    dWorldSetQuickStepNumIterations(E->world, o->iterations > 0 ? o->iterations : 100);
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
     * walker's whole weight, delta0 = (m g cos(gamma) / k)^(2/3) */
    const double W = (d->leg[0].m + d->leg[1].m) * d->g * cos(d->gamma);
    const double delta0 = pow(W / d->contact.k, 2.0 / 3.0);
    E->kp0 = d->contact.k * sqrt(delta0);
    E->kd0 = d->contact.c * delta0 * sqrt(delta0);
    ode_jump = NULL;
    *content = E;
    return WB_OK;
}

static void ode_state(const void *content, double *t, double q[4], double qd[4]);

/* Foot i's contact with the ground for the forced law: ODE's own collision
 * for the round foot, the core's geometry module (libccd) for other shapes.
 * Returns 1 and the contact if the foot is in the ground. */
static int foot_contact(ode_eng *E, int i, dContactGeom *cg)
{
    if (E->d->foot.shape == WB_FOOT_SPHERE)
        return dCollide(E->foot[i], E->ground, 1, cg, sizeof *cg) > 0;
    const dReal *p = dBodyGetPosition(E->body[i]), *R = dBodyGetRotation(E->body[i]);
    const double com[3] = {p[0], p[1], p[2]};
    const double R3[9] = {R[0], R[1], R[2], R[4], R[5], R[6], R[8], R[9], R[10]};
    wb_ground_contact gc;
    if (wb_foot_ground_contact(E->d, i, com, R3, 0, &gc) != 1) return 0;
    memset(cg, 0, sizeof *cg);
    cg->depth = gc.depth;
    for (int k = 0; k < 3; ++k) {
        cg->pos[k] = gc.point[k];
        cg->normal[k] = gc.normal[k];
    }
    return 1;
}

/* What the engine reports with no contact: the foot's clearance from the
 * body's own state (negative penetration), its lowest point's velocity. */
static wb_foot_force free_foot(ode_eng *E, int i)
{
    double t, q[4], qd[4], x;
    ode_state(E, &t, q, qd);
    const double delta = wb_foot_penetration(E->d, i, q, &x);
    dVector3 v;
    dBodyGetPointVel(E->body[i], x, -delta, 0.0, v);
    return (wb_foot_force){0.0, 0.0, delta, -v[1], v[0]};
}

static void apply_forced(ode_eng *E)
{
    for (int i = 0; i < 2; ++i) {
        dContactGeom cg;
        E->applied[i] = free_foot(E, i);
        if (!E->d->contact.enabled || !wb_roles_loaded(E->roles, i) || !foot_contact(E, i, &cg))
            continue;
        dVector3 v;
        dBodyGetPointVel(E->body[i], cg.pos[0], cg.pos[1], cg.pos[2], v);
        /* normal n points out of the ground; the tangent is +X */
        const double rate = -(v[0] * cg.normal[0] + v[1] * cg.normal[1] + v[2] * cg.normal[2]);
        const double N = wb_law_normal(&E->d->contact, cg.depth, rate, NULL, NULL);
        const double f = wb_law_friction_coef(&E->d->contact, v[0], NULL) * N;
        dBodyAddForceAtPos(E->body[i], N * cg.normal[0] + f, N * cg.normal[1], N * cg.normal[2],
                           cg.pos[0], cg.pos[1], cg.pos[2]);
        E->applied[i] = (wb_foot_force){N, f, cg.depth, rate, v[0]};
    }
}

static void make_native_contacts(ode_eng *E, double h)
{
    dJointGroupEmpty(E->contacts);
    for (int i = 0; i < 2; ++i) {
        dContactGeom cg[MAX_CONTACTS];
        E->ncontacts[i] = 0;
        E->applied[i] = free_foot(E, i);
        if (!E->d->contact.enabled || !wb_roles_loaded(E->roles, i)) continue;
        const int n = dCollide(E->foot[i], E->ground, MAX_CONTACTS, cg, sizeof cg[0]);
        const wb_contact *c = &E->d->contact;
        for (int k = 0; k < n; ++k) {
            double kp = E->kp0, kd = E->kd0;
            if (E->mode == MODE_NATIVE) { /* the law linearized at this depth */
                kp = c->k * sqrt(cg[k].depth);
                kd = c->c * cg[k].depth * sqrt(cg[k].depth);
            }
            if (!(h * kp + kd > 0)) continue;
            dContact ct;
            memset(&ct, 0, sizeof ct);
            ct.geom = cg[k];
            ct.surface.mode = dContactSoftERP | dContactSoftCFM | dContactApprox1;
            ct.surface.mu = c->mud;
            ct.surface.soft_erp = h * kp / (h * kp + kd);
            ct.surface.soft_cfm = 1.0 / (h * kp + kd);
            dJointID j = dJointCreateContact(E->world, E->contacts, &ct);
            dJointAttach(j, E->body[i], 0);
            dJointSetFeedback(j, &E->fb[i][k]);
            E->ncontacts[i]++;
        }
        if (n > 0) { /* the geometry the law would see: the deepest point */
            int deep = 0;
            for (int k = 1; k < n; ++k)
                if (cg[k].depth > cg[deep].depth) deep = k;
            dVector3 v;
            dBodyGetPointVel(E->body[i], cg[deep].pos[0], cg[deep].pos[1], cg[deep].pos[2], v);
            const dReal *com = dBodyGetPosition(E->body[i]);
            for (int k = 0; k < 3; ++k) {
                E->contact_pos[i][k] = cg[deep].pos[k];
                E->contact_arm[i][k] = cg[deep].pos[k] - com[k];
            }
            E->applied[i].delta = cg[deep].depth;
            E->applied[i].delta_dot = -v[1];
            E->applied[i].vt = v[0];
        }
    }
}

static int ode_advance(void *content, double t_stop, wb_located *ev, wb_error *err)
{
    ode_eng *E = content;
    ev->n = 0;
    const double h = (t_stop - E->t < E->dt && t_stop - E->t > 1e-12) ? t_stop - E->t : E->dt;
    jmp_buf here;
    ode_jump = &here;
    if (setjmp(here)) {
        ode_jump = NULL;
        return wb_fail(err, WB_ERR_SOLVER, "%s", ode_msg);
    }
    if (E->mode == MODE_FORCED)
        apply_forced(E);
    else
        make_native_contacts(E, h);
    if (E->quick)
        dWorldQuickStep(E->world, h);
    else
        dWorldStep(E->world, h);
    if (E->mode != MODE_FORCED) /* what the contact joints applied */
        for (int i = 0; i < 2; ++i) {
            E->applied[i].N = E->applied[i].f = 0.0;
            for (int k = 0; k < E->ncontacts[i]; ++k) {
                E->applied[i].N += E->fb[i][k].f1[1];
                E->applied[i].f += E->fb[i][k].f1[0];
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

static void ode_forces(const void *content, wb_foot_force out[2])
{
    const ode_eng *E = content;
    out[0] = E->applied[0];
    out[1] = E->applied[1];
}

static int ode_stats(const void *content, wb_stat *out, int max)
{
    const ode_eng *E = content;
    if (max < 2) return 0;
    out[0] = (wb_stat){"dt_s", E->dt};
    out[1] = (wb_stat){"quickstep", E->quick};
    return 2;
}

#define ODE_ENGINE(var, cname, MODE, DT, SUMMARY)                                       \
    static int var##_create(const wb_desc *d, const wb_engine_opts *o, const wb_roles *r, \
                            void **c, wb_error *e)                                      \
    {                                                                                   \
        return ode_create(d, o, r, c, e, MODE, cname, DT);                              \
    }                                                                                   \
    const wb_engine_ops var = {                                                         \
        .name = cname, .summary = SUMMARY, .default_dt = DT, .locates_events = 0,       \
        .variants = ode_variants, .create = var##_create, .advance = ode_advance,       \
        .state = ode_state, .forces = ode_forces, .roles_changed = NULL,                \
        .stats = ode_stats, .destroy = ode_destroy,                                     \
    }

static const char *const ode_variants[] = {"world", "quick", NULL};

ODE_ENGINE(wb_engine_ode_forced, "ode-forced", MODE_FORCED, WB_ODE_FORCED_DT,
           "ODE 0.16, the paper's law applied as forces at ODE's contact points");
ODE_ENGINE(wb_engine_ode_native, "ode-native", MODE_NATIVE, WB_ODE_NATIVE_DT,
           "ODE 0.16, its soft contact with ERP/CFM re-derived from the law each step");
ODE_ENGINE(wb_engine_ode_native_fixed, "ode-native-fixed", MODE_NATIVE_FIXED, WB_ODE_NATIVE_DT,
           "ODE 0.16, its soft contact with ERP/CFM fixed at the static penetration");
