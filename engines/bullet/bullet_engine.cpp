// walkbench — the walker in Bullet 3.24 (double precision), MODEL.md §8.
//
// The project's only C++: it implements the core's C engine interface
// behind extern "C", catches every exception at that boundary, and keeps
// every Bullet type inside this file.  Six engines:
//
//   bullet-forced, bullet-native         rigid bodies: btDiscreteDynamicsWorld,
//       two btRigidBody legs (origin at the centre of mass, the foot an
//       offset child of a btCompoundShape), a btHingeConstraint about Z at
//       the hip, planar motion by linear factor (1,1,0) and angular factor
//       (0,0,1), no deactivation, no damping;
//   bullet-mb-forced, bullet-mb-native   a Featherstone multibody:
//       btMultiBodyDynamicsWorld, a fixed massless base, a planar joint for
//       leg 1 and a revolute joint for leg 2, damping zero (Bullet's
//       default is 0.04);
//   bullet-native-fixed, bullet-mb-native-fixed   the native contact of
//       either build with its stiffness and damping set once, when the
//       engine is made, as a stock Bullet user sets them (parameters kp,
//       kd; default: the law linearized at the static penetration,
//       wb_native_fixed_spring).
//
// Forced: the feet have no contact response (CF_NO_CONTACT_RESPONSE keeps
// Bullet's collision detection); in the pre-tick callback each loaded
// foot's geometry comes from the core's geometry module, the core's law
// gives N and f, and they are applied at the contact point.  The world is
// stepped one substep per call (stepSimulation(h, 0)) and the callback
// clears the forces and re-applies gravity before adding the contact
// forces, so each force acts for exactly one step: the test
// bullet_forced_impulse_is_F_h measures the momentum change against F h.
//
// Native: Bullet's own contact for loaded feet, its stiffness and damping
// re-derived from the law before every step (kp = k delta^1/2,
// kd = c delta^3/2) with setContactStiffnessAndDamping; the ground's
// stiffness is effectively infinite (stiffnesses combine in series), its
// damping zero (dampings add) and its friction 1 (frictions multiply), so
// the foot's values are the ones used.  The forces are read back after the
// step from the manifold points' applied impulses divided by h.  Native-
// fixed: the same contact, setContactStiffnessAndDamping(kp, kd) called
// once on each leg at creation (Bullet copies the values into every
// manifold point it makes); only the response switch follows the roles.

#include "bullet_engine.h"

#include <btBulletDynamicsCommon.h>
#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyConstraintSolver.h>
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>
#include <BulletDynamics/Featherstone/btMultiBodyLinkCollider.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <exception>
#include <memory>
#include <new>

#include "walkbench/adapter.h"

static_assert(sizeof(btScalar) == sizeof(double),
              "Bullet must be compiled with BT_USE_DOUBLE_PRECISION (pkg-config bullet-float64)");

namespace {

enum class Mode { Forced, Native, NativeFixed };

struct Engine {
    const wb_desc *d = nullptr;
    const wb_roles *roles = nullptr;
    bool multibody = false;
    Mode mode = Mode::Forced;
    double dt = 0, t = 0;
    double deltaFloor = 0; // native: the spring's onset floor [m]
    double kp0 = 0, kd0 = 0; // native-fixed: the contact's stiffness [N/m] and damping [N s/m]
    bool stepped = false; // at least one step taken
    const char *name = "";

    std::unique_ptr<btDefaultCollisionConfiguration> config;
    std::unique_ptr<btCollisionDispatcher> dispatcher;
    std::unique_ptr<btBroadphaseInterface> broadphase;
    std::unique_ptr<btConstraintSolver> solver;
    std::unique_ptr<btDiscreteDynamicsWorld> world;
    btMultiBodyDynamicsWorld *mbworld = nullptr; // world, when multibody

    std::unique_ptr<btCollisionShape> groundShape;
    std::unique_ptr<btRigidBody> ground;
    std::unique_ptr<btCollisionShape> footShape[2];
    std::unique_ptr<btCompoundShape> legShape[2];
    std::unique_ptr<btRigidBody> body[2];
    std::unique_ptr<btHingeConstraint> hinge;
    std::unique_ptr<btMultiBody> mb;
    std::unique_ptr<btMultiBodyLinkCollider> collider[2];

    wb_foot_force applied[2] = {};
    double theta[2] = {0, 0};

    ~Engine()
    {
        // reverse order of creation: constraints and bodies out of the world first
        if (world) {
            if (hinge) world->removeConstraint(hinge.get());
            for (int i = 0; i < 2; ++i) {
                if (body[i]) world->removeRigidBody(body[i].get());
                if (collider[i]) world->removeCollisionObject(collider[i].get());
            }
            if (mb && mbworld) mbworld->removeMultiBody(mb.get());
            if (ground) world->removeRigidBody(ground.get());
        }
    }

    btCollisionObject *legObject(int i) const
    {
        return multibody ? static_cast<btCollisionObject *>(collider[i].get()) : body[i].get();
    }

    // The leg's centre of mass [m], rotation (row-major), velocity [m/s] and
    // angular velocity about Z [rad/s], in the world.
    void pose(int i, double com[3], double R[9], double v[3], double &w) const
    {
        if (!multibody) {
            const btTransform &tr = body[i]->getCenterOfMassTransform();
            const btMatrix3x3 &B = tr.getBasis();
            for (int r = 0; r < 3; ++r) {
                com[r] = tr.getOrigin()[r];
                v[r] = body[i]->getLinearVelocity()[r];
                for (int c = 0; c < 3; ++c) R[3 * r + c] = B[r][c];
            }
            w = body[i]->getAngularVelocity().z();
            return;
        }
        const btVector3 p = mb->localPosToWorld(i, btVector3(0, 0, 0));
        const btMatrix3x3 B = mb->localFrameToWorld(i, btMatrix3x3::getIdentity());
        btVector3 omega[3], vel[3];
        mb->compTreeLinkVelocities(omega, vel);
        const btVector3 vw = mb->localDirToWorld(i, vel[i + 1]);
        const btVector3 ww = mb->localDirToWorld(i, omega[i + 1]);
        for (int r = 0; r < 3; ++r) {
            com[r] = p[r];
            v[r] = vw[r];
            for (int c = 0; c < 3; ++c) R[3 * r + c] = B[r][c];
        }
        w = ww.z();
    }

    double angle(int i) const
    {
        double com[3], R[9], v[3], w;
        pose(i, com, R, v, w);
        return wb_unwrap_angle(std::atan2(R[3], R[0]), theta[i]);
    }

    // Velocity of leg i's material point at world position p.
    void pointVel(int i, const double p[3], double out[3]) const
    {
        double com[3], R[9], v[3], w;
        pose(i, com, R, v, w);
        out[0] = v[0] - w * (p[1] - com[1]);
        out[1] = v[1] + w * (p[0] - com[0]);
        out[2] = v[2];
    }

    void stateQ(double q[4]) const
    {
        double com[3], R[9], v[3], w;
        pose(0, com, R, v, w);
        const double c = d->leg[0].c;
        // hip = com + R (0, c, 0)
        q[0] = com[0] + R[1] * c;
        q[1] = com[1] + R[4] * c;
        q[2] = theta[0];
        q[3] = theta[1];
    }

    void addForce(int i, const double F[3], const double p[3])
    {
        double com[3], R[9], v[3], w;
        pose(i, com, R, v, w);
        const btVector3 f(F[0], F[1], F[2]), r(p[0] - com[0], p[1] - com[1], p[2] - com[2]);
        if (multibody) {
            mb->addLinkForce(i, f);
            mb->addLinkTorque(i, r.cross(f));
        } else {
            body[i]->applyForce(f, r);
        }
    }

    // The probe's queries (adapter.h): the core's geometry module for the
    // contact, the body's own velocity field.
    static int probeContact(const void *engine, int i, wb_ground_contact *gc)
    {
        const Engine *E = static_cast<const Engine *>(engine);
        double com[3], R[9], v[3], w;
        E->pose(i, com, R, v, w);
        return wb_foot_ground_contact(E->d, i, com, R, 0, gc) == 1;
    }

    static void probePointVel(const void *engine, int i, const double p[3], double v[3])
    {
        static_cast<const Engine *>(engine)->pointVel(i, p, v);
    }

    // The law at foot i now, for the roles given (wb_forced_law): 1 when it
    // acts, with the world force F to apply at gc.point.
    int forcedLaw(const wb_roles *r, int i, wb_foot_force &ff, wb_ground_contact *gc, double F[3]) const
    {
        double q[4];
        stateQ(q);
        const wb_leg_probe probe = {probeContact, probePointVel, this};
        return wb_forced_law(d, r, i, q, &probe, &ff, gc, F);
    }

    // A native contact's stiffness and damping at penetration delta, with
    // the onset floor (wb_native_spring); false: no spring.
    bool nativeSpring(double delta, double &kp, double &kd) const
    {
        if (mode == Mode::NativeFixed) { // the constants, at every depth
            kp = kp0;
            kd = kd0;
            return true;
        }
        return wb_native_spring(&d->contact, delta, deltaFloor, &kp, &kd) != 0;
    }

    // Pre-tick (forced modes): clear what Bullet accumulated, gravity back,
    // the law's contact forces on top.
    void preTick()
    {
        const btVector3 g = world->getGravity();
        if (multibody) {
            mb->clearForcesAndTorques();
            for (int i = 0; i < 2; ++i) mb->addLinkForce(i, g * mb->getLinkMass(i));
        } else {
            for (int i = 0; i < 2; ++i) {
                body[i]->clearForces();
                body[i]->applyGravity();
            }
        }
        for (int i = 0; i < 2; ++i) {
            wb_ground_contact gc;
            double F[3];
            if (forcedLaw(roles, i, applied[i], &gc, F)) addForce(i, F, gc.point);
        }
    }

    // Before a native step: contact response for loaded feet only, with the
    // law linearized at each foot's penetration (the law's record of the
    // foot: at its contact point when in the ground, else its clearance).
    void prepareNative(double h)
    {
        (void)h;
        for (int i = 0; i < 2; ++i) {
            forcedLaw(roles, i, applied[i], nullptr, nullptr); // N, f: read back after the step
            btCollisionObject *o = legObject(i);
            double kp, kd;
            const bool spring = nativeSpring(applied[i].delta, kp, kd);
            const bool respond = spring && d->contact.enabled && wb_roles_loaded(roles, i);
            o->setCollisionFlags(respond ? (o->getCollisionFlags() & ~btCollisionObject::CF_NO_CONTACT_RESPONSE)
                                         : (o->getCollisionFlags() | btCollisionObject::CF_NO_CONTACT_RESPONSE));
            // Bullet copies the stiffness into each manifold point it makes,
            // responding or not (native-fixed: set once, at creation)
            if (spring && mode == Mode::Native) o->setContactStiffnessAndDamping(kp, kd);
        }
    }

    // After a native step: the forces the contacts applied, from the
    // manifold points' impulses.
    void readNative(double h)
    {
        double F[2][2] = {{0, 0}, {0, 0}}, W[2][2] = {{0, 0}, {0, 0}};
        int n[2] = {0, 0};
        btDispatcher *disp = world->getDispatcher();
        for (int k = 0; k < disp->getNumManifolds(); ++k) {
            btPersistentManifold *m = disp->getManifoldByIndexInternal(k);
            for (int i = 0; i < 2; ++i) {
                double sign = 0;
                if (m->getBody0() == legObject(i)) sign = 1;
                if (m->getBody1() == legObject(i)) sign = -1;
                if (sign == 0) continue;
                for (int p = 0; p < m->getNumContacts(); ++p) {
                    const btManifoldPoint &pt = m->getContactPoint(p);
                    // the impulses act on body 0 along the normal on B and
                    // the friction directions, on body 1 against them
                    const btVector3 J = pt.m_normalWorldOnB * pt.m_appliedImpulse +
                                        pt.m_lateralFrictionDir1 * pt.m_appliedImpulseLateral1 +
                                        pt.m_lateralFrictionDir2 * pt.m_appliedImpulseLateral2;
                    F[i][0] += sign * J.x() / h;
                    F[i][1] += sign * J.y() / h;
                    const btVector3 &at = sign > 0 ? pt.m_positionWorldOnA : pt.m_positionWorldOnB;
                    W[i][0] += sign * J.y() / h * at.x();
                    W[i][1] += sign * J.y() / h * at.y();
                    n[i] += pt.m_appliedImpulse != 0;
                }
            }
        }
        for (int i = 0; i < 2; ++i) {
            applied[i].f = F[i][0];
            applied[i].N = F[i][1];
            applied[i].contacts = n[i];
            if (F[i][1] > 0) {
                applied[i].cop[0] = W[i][0] / F[i][1];
                applied[i].cop[1] = W[i][1] / F[i][1];
            }
        }
    }
};

void pre_tick(btDynamicsWorld *w, btScalar)
{
    static_cast<Engine *>(w->getWorldUserInfo())->preTick();
}

// The world and the ground, shared by the rigid and the multibody builds.
void build_world(Engine &E, int iterations)
{
    const wb_desc *d = E.d;
    E.config = std::make_unique<btDefaultCollisionConfiguration>();
    E.dispatcher = std::make_unique<btCollisionDispatcher>(E.config.get());
    E.broadphase = std::make_unique<btDbvtBroadphase>();
    if (E.multibody) {
        auto *s = new btMultiBodyConstraintSolver();
        E.solver.reset(s);
        auto *w = new btMultiBodyDynamicsWorld(E.dispatcher.get(), E.broadphase.get(), s, E.config.get());
        E.world.reset(w);
        E.mbworld = w;
    } else {
        E.solver = std::make_unique<btSequentialImpulseConstraintSolver>();
        E.world = std::make_unique<btDiscreteDynamicsWorld>(E.dispatcher.get(), E.broadphase.get(),
                                                             E.solver.get(), E.config.get());
    }
    E.world->setGravity(btVector3(d->g * std::sin(d->gamma), -d->g * std::cos(d->gamma), 0));
    btContactSolverInfo &si = E.world->getSolverInfo();
    si.m_numIterations = iterations > 0 ? iterations : WB_BULLET_SOLVER_ITERATIONS;
    si.m_splitImpulse = false; // the law is the only position correction of a contact
    E.groundShape = std::make_unique<btStaticPlaneShape>(btVector3(0, 1, 0), 0);
    btRigidBody::btRigidBodyConstructionInfo gi(0, nullptr, E.groundShape.get());
    E.ground = std::make_unique<btRigidBody>(gi);
    E.ground->setFriction(1.0);
    E.ground->setRestitution(0.0);
    E.ground->setContactStiffnessAndDamping(BT_LARGE_FLOAT, 0.0);
    E.world->addRigidBody(E.ground.get());
    for (int i = 0; i < 2; ++i) {
        const wb_foot_def &fd = d->foot;
        if (fd.shape == WB_FOOT_CAPSULE)
            E.footShape[i] = std::make_unique<btCapsuleShapeX>(fd.radius, fd.length);
        else if (fd.shape == WB_FOOT_BOX)
            E.footShape[i] = std::make_unique<btBoxShape>(btVector3(fd.length / 2, fd.height / 2, fd.width / 2));
        else
            E.footShape[i] = std::make_unique<btSphereShape>(d->leg[i].r);
        double loc[3];
        wb_foot_centre_local(d, i, loc);
        E.legShape[i] = std::make_unique<btCompoundShape>();
        E.legShape[i]->addChildShape(btTransform(btQuaternion::getIdentity(), btVector3(loc[0], loc[1], loc[2])),
                                     E.footShape[i].get());
    }
    if (E.mode == Mode::Forced) E.world->setInternalTickCallback(pre_tick, &E, true);
}

void configure_leg_object(Engine &E, btCollisionObject *o, int i)
{
    o->setFriction(E.d->contact.mud);
    o->setRestitution(0.0);
    o->setRollingFriction(0.0);
    o->setActivationState(DISABLE_DEACTIVATION);
    if (E.mode == Mode::Forced)
        o->setCollisionFlags(o->getCollisionFlags() | btCollisionObject::CF_NO_CONTACT_RESPONSE);
    if (E.mode == Mode::NativeFixed) o->setContactStiffnessAndDamping(E.kp0, E.kd0); // once
    (void)i;
}

void build_rigid(Engine &E)
{
    const wb_desc *d = E.d;
    for (int i = 0; i < 2; ++i) {
        const wb_leg &L = d->leg[i];
        wb_body_state st;
        wb_leg_initial_body(d, i, &st);
        btRigidBody::btRigidBodyConstructionInfo ci(L.m, nullptr, E.legShape[i].get(), btVector3(L.J, L.J, L.J));
        E.body[i] = std::make_unique<btRigidBody>(ci);
        btRigidBody *b = E.body[i].get();
        b->setCenterOfMassTransform(btTransform(btQuaternion(btVector3(0, 0, 1), st.theta),
                                                btVector3(st.com[0], st.com[1], st.com[2])));
        b->setLinearVelocity(btVector3(st.v[0], st.v[1], st.v[2]));
        b->setAngularVelocity(btVector3(0, 0, st.omega));
        b->setLinearFactor(btVector3(1, 1, 0));
        b->setAngularFactor(btVector3(0, 0, 1));
        b->setDamping(0, 0);
        b->setSleepingThresholds(0, 0);
        b->setFlags(0); // no gyroscopic term: the rotation is about a principal axis
        configure_leg_object(E, b, i);
        E.world->addRigidBody(b);
        E.theta[i] = st.theta;
    }
    E.hinge = std::make_unique<btHingeConstraint>(*E.body[0], *E.body[1], btVector3(0, d->leg[0].c, 0),
                                                  btVector3(0, d->leg[1].c, 0), btVector3(0, 0, 1),
                                                  btVector3(0, 0, 1));
    E.world->addConstraint(E.hinge.get(), true); // the legs pass through each other
}

void build_multibody(Engine &E)
{
    const wb_desc *d = E.d;
    const wb_leg &L1 = d->leg[0], &L2 = d->leg[1];
    E.mb = std::make_unique<btMultiBody>(2, 0.0, btVector3(0, 0, 0), true, false);
    btMultiBody *mb = E.mb.get();
    mb->setBaseWorldTransform(btTransform::getIdentity());
    // leg 1: planar joint to the fixed base; its joint coordinates are the
    // angle and the translation (y, x) of its centre of mass in the base frame
    mb->setupPlanar(0, L1.m, btVector3(L1.J, L1.J, L1.J), -1, btQuaternion::getIdentity(),
                    btVector3(0, 0, 1), btVector3(0, 0, 0), true);
    // leg 2: revolute about Z at the hip, c1 above leg 1's centre of mass;
    // its angle is theta2 - theta1
    mb->setupRevolute(1, L2.m, btVector3(L2.J, L2.J, L2.J), 0, btQuaternion::getIdentity(),
                      btVector3(0, 0, 1), btVector3(0, L1.c, 0), btVector3(0, -L2.c, 0), true);
    mb->finalizeMultiDof();
    mb->setLinearDamping(0);
    mb->setAngularDamping(0);
    mb->setCanSleep(false);
    mb->setHasSelfCollision(false);
    mb->setUseGyroTerm(false);
    wb_body_state b1, b2;
    wb_leg_initial_body(d, 0, &b1);
    wb_leg_initial_body(d, 1, &b2);
    const double s = std::sin(b1.theta), c = std::cos(b1.theta);
    const double q1[3] = {b1.theta, b1.com[1], b1.com[0]};
    // the planar joint's rates are in the leg's own (rotated) frame
    const double qd1[3] = {b1.omega, -s * b1.v[0] + c * b1.v[1], c * b1.v[0] + s * b1.v[1]};
    mb->setJointPosMultiDof(0, q1);
    mb->setJointVelMultiDof(0, qd1);
    mb->setJointPos(1, b2.theta - b1.theta);
    mb->setJointVel(1, b2.omega - b1.omega);
    E.mbworld->addMultiBody(mb);
    btAlignedObjectArray<btQuaternion> rot;
    btAlignedObjectArray<btVector3> org;
    mb->forwardKinematics(rot, org);
    for (int i = 0; i < 2; ++i) {
        E.collider[i] = std::make_unique<btMultiBodyLinkCollider>(mb, i);
        btMultiBodyLinkCollider *col = E.collider[i].get();
        col->setCollisionShape(E.legShape[i].get());
        configure_leg_object(E, col, i);
        E.world->addCollisionObject(col, btBroadphaseProxy::DefaultFilter, btBroadphaseProxy::AllFilter);
        mb->getLink(i).m_collider = col;
    }
    mb->updateCollisionObjectWorldTransforms(rot, org);
    E.theta[0] = b1.theta;
    E.theta[1] = b2.theta;
}

int fail(wb_error *err, int code, const char *name, const char *what)
{
    return wb_fail(err, code, "%s: %s", name, what);
}

// The parameters of every Bullet mode; native adds its spring's onset floor,
// native-fixed its spring and damper.
enum { P_DT, P_ITERATIONS, NPARAMS, P_FLOOR = NPARAMS, NPARAMS_NATIVE, P_KP = NPARAMS, P_KD, NPARAMS_FIXED };
#define BULLET_PARAMS(DT)                                                                                \
    {.name = "dt", .unit = "s", .type = WB_PARAM_REAL, .def = DT, .lo = 1e-7, .hi = 0.05, .choices = nullptr, \
     .help = "fixed time step (one substep per step)", .flags = 0, .fit_lo = 0, .fit_hi = 0},              \
    {.name = "iterations", .unit = "-", .type = WB_PARAM_INT, .def = WB_BULLET_SOLVER_ITERATIONS, .lo = 1,     \
     .hi = 100000, .choices = nullptr, .help = "the constraint solver's iterations", .flags = 0, .fit_lo = 0,  \
     .fit_hi = 0}
const wb_param_def forced_params[NPARAMS] = {BULLET_PARAMS(WB_BULLET_FORCED_DT)};
const wb_param_def native_params[NPARAMS_NATIVE] = {
    BULLET_PARAMS(WB_BULLET_NATIVE_DT),
    {.name = "delta_floor", .unit = "m", .type = WB_PARAM_REAL, .def = WB_BULLET_DELTA_FLOOR, .lo = 0.0,
     .hi = 1e-3, .choices = nullptr,
     .help = "kp, kd are the law's at max(delta, delta_floor); 0: no contact response at or above zero depth",
     .flags = 0, .fit_lo = 0, .fit_hi = 0}};
const wb_param_def native_fixed_params[NPARAMS_FIXED] = {BULLET_PARAMS(WB_BULLET_NATIVE_DT),
                                                         WB_NATIVE_FIXED_KP_PARAM, WB_NATIVE_FIXED_KD_PARAM};

int create(const wb_desc *d, const wb_params *p, void **content, wb_error *err, bool multibody, Mode mode,
           const char *name) noexcept
{
    for (int i = 0; i < 2; ++i) {
        if (!(d->leg[i].J > 0)) return fail(err, WB_ERR_INPUT, name, "a leg has J = 0; a rigid body needs J > 0");
        if (d->foot.shape == WB_FOOT_SPHERE && !(d->leg[i].r > 0))
            return fail(err, WB_ERR_INPUT, name, "a point foot (r = 0) has no sphere to collide");
    }
    if (d->M != 0) return fail(err, WB_ERR_INPUT, name, "a hip point mass (model.M) is not built in the 3-D engines");
    try {
        auto E = std::make_unique<Engine>();
        E->d = d;
        E->multibody = multibody;
        E->mode = mode;
        E->name = name;
        E->dt = p->v[P_DT];
        if (mode == Mode::Native) E->deltaFloor = p->v[P_FLOOR];
        if (mode == Mode::NativeFixed) { // the law at the static penetration, unless set
            wb_native_fixed_spring(d, &E->kp0, &E->kd0);
            if (!std::isnan(p->v[P_KP])) E->kp0 = p->v[P_KP];
            if (!std::isnan(p->v[P_KD])) E->kd0 = p->v[P_KD];
        }
        build_world(*E, (int)p->v[P_ITERATIONS]);
        if (multibody)
            build_multibody(*E);
        else
            build_rigid(*E);
        *content = E.release();
        return WB_OK;
    } catch (const std::bad_alloc &) {
        return fail(err, WB_ERR_NOMEM, name, "out of memory");
    } catch (const std::exception &e) {
        return wb_fail(err, WB_ERR_SOLVER, "%s: %s", name, e.what());
    } catch (...) {
        return fail(err, WB_ERR_SOLVER, name, "unknown C++ exception");
    }
}

} // namespace

extern "C" {

static int bt_advance(void *content, const wb_roles *roles, double t_stop, wb_located *ev, wb_error *err)
{
    Engine *E = static_cast<Engine *>(content);
    E->roles = roles; // read by the pre-tick callback during this step
    ev->n = 0;
    try {
        const double h = wb_step_size(E->t, E->dt, t_stop);
        if (E->mode != Mode::Forced) E->prepareNative(h);
        // one substep of exactly h (maxSubSteps = 0: a variable step)
        E->world->stepSimulation(h, 0);
        if (E->mode != Mode::Forced) E->readNative(h);
        for (int i = 0; i < 2; ++i) E->theta[i] = E->angle(i);
        E->t += h;
        E->stepped = true;
        return WB_OK;
    } catch (const std::exception &e) {
        return wb_fail(err, WB_ERR_SOLVER, "%s: %s", E->name, e.what());
    } catch (...) {
        return wb_fail(err, WB_ERR_SOLVER, "%s: unknown C++ exception", E->name);
    }
}

static void bt_state(const void *content, double *t, double q[4], double qd[4])
{
    const Engine *E = static_cast<const Engine *>(content);
    *t = E->t;
    E->stateQ(q);
    double hip[3] = {q[0], q[1], 0.0}, v[3];
    E->pointVel(0, hip, v);
    qd[0] = v[0];
    qd[1] = v[1];
    for (int i = 0; i < 2; ++i) {
        double com[3], R[9], vc[3], w;
        E->pose(i, com, R, vc, w);
        qd[2 + i] = w;
    }
}

static void bt_forces(const void *content, const wb_roles *roles, wb_foot_force out[2])
{
    const Engine *E = static_cast<const Engine *>(content);
    for (int i = 0; i < 2; ++i) {
        if (E->mode == Mode::Forced) {
            E->forcedLaw(roles, i, out[i], nullptr, nullptr);
        } else if (E->stepped) {
            out[i] = E->applied[i];
        } else if (E->forcedLaw(roles, i, out[i], nullptr, nullptr)) {
            // before the first step: Bullet's spring and damper at the state
            double kp, kd;
            E->nativeSpring(out[i].delta, kp, kd);
            wb_native_force(kp, kd, &out[i]);
        }
    }
}

static int bt_stats(const void *content, wb_stat *out, int max)
{
    const Engine *E = static_cast<const Engine *>(content);
    if (max < 2) return 0;
    out[0] = wb_stat{"dt_s", E->dt};
    out[1] = wb_stat{"solver_iterations", (double)E->world->getSolverInfo().m_numIterations};
    return 2;
}

static void bt_destroy(void *content)
{
    delete static_cast<Engine *>(content);
}

void wb_bullet_momentum(const void *content, double P[2], double W[2], double F[2])
{
    const Engine *E = static_cast<const Engine *>(content);
    const btVector3 g = E->world->getGravity();
    P[0] = P[1] = W[0] = W[1] = 0;
    for (int i = 0; i < 2; ++i) {
        double com[3], R[9], v[3], w;
        E->pose(i, com, R, v, w);
        const double m = E->d->leg[i].m;
        P[0] += m * v[0];
        P[1] += m * v[1];
        W[0] += m * g.x();
        W[1] += m * g.y();
    }
    F[0] = E->applied[0].f + E->applied[1].f;
    F[1] = E->applied[0].N + E->applied[1].N;
}

// The ops' planarity hook: the largest |z| [m] and out-of-plane tilt [rad]
// of the two legs now.
static double bt_planarity(const void *content)
{
    const Engine *E = static_cast<const Engine *>(content);
    double worst = 0;
    for (int i = 0; i < 2; ++i) {
        double com[3], R[9], v[3], w;
        E->pose(i, com, R, v, w);
        worst = std::fmax(worst, std::fabs(com[2]));
        worst = std::fmax(worst, std::fmax(std::fabs(R[2]), std::fabs(R[5]))); // body Z's x, y
    }
    return worst;
}

// Designated initializers (in declaration order, as C++17 compilers accept
// them): a field added to wb_engine_ops cannot shift the others.
#define BULLET_ENGINE(var, cname, MB, MODE, WBMODE, FLAGS, PARAMS, SUMMARY)                         \
    static int var##_create(const wb_desc *d, const wb_params *p, void **c, wb_error *e)           \
    {                                                                                              \
        return create(d, p, c, e, MB, MODE, cname);                                                \
    }                                                                                              \
    const wb_engine_ops var = {.name = cname, .summary = SUMMARY, .mode = WBMODE,                  \
                               .library = "Bullet", .version = WB_BULLET_VERSION, .flags = FLAGS,  \
                               .locates_events = 0, .params = PARAMS,                             \
                               .nparams = (int)(sizeof PARAMS / sizeof PARAMS[0]),                 \
                               .create = var##_create, .advance = bt_advance, .state = bt_state,   \
                               .forces = bt_forces, .stats = bt_stats,                             \
                               .planarity = bt_planarity, .destroy = bt_destroy}

BULLET_ENGINE(wb_engine_bullet_forced, "bullet-forced", false, Mode::Forced, WB_MODE_FORCED, 0u, forced_params,
              "rigid bodies and a hinge, the paper's law applied as forces each substep");
BULLET_ENGINE(wb_engine_bullet_native, "bullet-native", false, Mode::Native, WB_MODE_NATIVE,
              WB_ENGINE_NATIVE_FORCE, native_params,
              "rigid bodies, Bullet's contact with stiffness and damping re-derived from the law");
BULLET_ENGINE(wb_engine_bullet_mb_forced, "bullet-mb-forced", true, Mode::Forced, WB_MODE_FORCED, 0u,
              forced_params, "Featherstone multibody (planar + revolute joints), the law applied as forces");
BULLET_ENGINE(wb_engine_bullet_mb_native, "bullet-mb-native", true, Mode::Native, WB_MODE_NATIVE,
              WB_ENGINE_NATIVE_FORCE, native_params,
              "Featherstone multibody, Bullet's contact with stiffness and damping from the law");
BULLET_ENGINE(wb_engine_bullet_native_fixed, "bullet-native-fixed", false, Mode::NativeFixed,
              WB_MODE_NATIVE_FIXED, WB_ENGINE_NATIVE_FORCE, native_fixed_params,
              "rigid bodies, Bullet's contact stiffness and damping set once (default: at the static penetration)");
BULLET_ENGINE(wb_engine_bullet_mb_native_fixed, "bullet-mb-native-fixed", true, Mode::NativeFixed,
              WB_MODE_NATIVE_FIXED, WB_ENGINE_NATIVE_FORCE, native_fixed_params,
              "Featherstone multibody, Bullet's contact stiffness and damping set once (default: static penetration)");

} // extern "C"
