// walkbench — the walker in Bullet 3.24 (double precision), MODEL.md §8.
//
// The project's only C++: it implements the core's C engine interface
// behind extern "C", catches every exception at that boundary, and keeps
// every Bullet type inside this file.  Six engines:
//
//   bullet-forced, bullet-native,        rigid bodies: btDiscreteDynamicsWorld,
//   bullet-implicit
//       two btRigidBody legs (origin at the centre of mass, the foot an
//       offset child of a btCompoundShape), a btHingeConstraint about Z at
//       the hip, planar motion by linear factor (1,1,0) and angular factor
//       (0,0,1), no deactivation, no damping;
//   bullet-mb-forced, bullet-mb-native,  a Featherstone multibody:
//   bullet-mb-implicit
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
// step from the manifold points' applied impulses divided by h.
//
// Implicit: the law linearized into Bullet's own contact rows (normal and
// friction), solved by its constraint solver with the dynamics, read back as
// the native modes' are: the derivation, with the Bullet source lines it
// rests on, is the comment block "implicit modes" in Engine.
//
// Native-fixed: the native contact, setContactStiffnessAndDamping(kp, kd)
// called once on each leg at creation (Bullet copies the values into every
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
#include <stdexcept>

#include "walkbench/adapter.h"

static_assert(sizeof(btScalar) == sizeof(double),
              "Bullet must be compiled with BT_USE_DOUBLE_PRECISION (pkg-config bullet-float64)");

namespace {

enum class Mode { Forced, Native, NativeFixed, Implicit };

// A leg's centre of mass [m], rotation (row-major), velocity [m/s] and
// angular velocity about Z [rad/s], in the world.
struct Pose {
    double com[3], R[9], v[3], w;
};

// One loaded foot's contact rows in an implicit step (see the comment block
// "implicit modes" in Engine): N = A + B rate' on the normal row, f = a + b vt' on
// the friction row, rate' and vt' the foot point's penetration rate and slip
// velocity at the end of the step as the rows see them.
struct Row {
    bool on = false;
    btManifoldPoint *cp = nullptr;
    double sA = 1;          // +1: the foot is the manifold's body 0 (A); -1: body 1 (B)
    double sigma = 1;       // the friction row's velocity is sigma vt
    double p[3] = {0, 0, 0}; // contact point at the step's start [m]
    double delta = 0;       // penetration at the step's start [m]
    double Nn = 0;          // the law at the step's start [N]
    double A = 0, B = 0;    // normal row: N = A + B rate'      [N], [N s/m]
    double a = 0, b = 0;    // friction row: f = a + b vt'      [N], [N s/m]
    double Nf = 0;          // the normal force the friction is scaled by [N]
    double D = 0;           // rigid bodies: 1 / (J M^-1 J^T) of the friction row
    double rate = 0, vt = 0;  // the law's penetration rate and slip at the step's start
    double rate1 = 0, vt1 = 0; // the rows' rate and slip at the last solve's velocities
};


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

    // implicit modes
    double lawTheta = 1.0; // the normal force's theta (1: backward Euler)
    int passes = 1;        // most solves per step (1: linearized once)
    Row row[2];
    long steps = 0, solves = 0, missed = 0;
    double lastResidual = 0, worstResidual = 0;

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

    // Leg i's pose now.
    Pose pose(int i) const
    {
        Pose P;
        pose(i, P.com, P.R, P.v, P.w);
        return P;
    }

    // Velocity of the material point at world position p of a leg in pose P.
    static void pointVel(const Pose &P, const double p[3], double out[3])
    {
        out[0] = P.v[0] - P.w * (p[1] - P.com[1]);
        out[1] = P.v[1] + P.w * (p[0] - P.com[0]);
        out[2] = P.v[2];
    }

    // The paper's q of leg 1 in pose P0 and the angles th.
    void stateQ(const Pose &P0, const double th[2], double q[4]) const
    {
        const double c = d->leg[0].c;
        // hip = com + R (0, c, 0)
        q[0] = P0.com[0] + P0.R[1] * c;
        q[1] = P0.com[1] + P0.R[4] * c;
        q[2] = th[0];
        q[3] = th[1];
    }

    void stateQ(double q[4]) const
    {
        stateQ(pose(0), theta, q);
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
            if (spring && mode != Mode::NativeFixed) o->setContactStiffnessAndDamping(kp, kd);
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

    // ---- implicit modes ------------------------------------------------------
    //
    // The law goes into Bullet's own contact rows, one normal and one friction
    // row per loaded foot, and Bullet's solver solves them with the dynamics
    // (the hinge, the multibody's joints).  solveImplicit runs inside the
    // world's solveConstraints (a subclass of each world), that is after the
    // step's collision detection and before its constraint solve
    // (btDiscreteDynamicsWorld::internalSingleStepSimulation:
    // performDiscreteCollisionDetection, then solveConstraints).  Each loaded
    // foot in the ground keeps exactly one manifold point, overwritten with
    // the core's contact (the deepest point p, normal +Y, distance -delta);
    // every other foot's manifold is emptied, so no row of Bullet's own
    // contact remains.
    //
    // What Bullet 3.24 does with a manifold point (BulletDynamics/
    // ConstraintSolver/btSequentialImpulseConstraintSolver.cpp, "SI" below,
    // and Featherstone/btMultiBodyConstraintSolver.cpp, "MB"):
    //
    //  normal row (SI setupContactConstraint: 825-830, 846, 873, 957, 975;
    //  MB setupMultiBodyContactConstraint: 543-548, 565, 707, 803, 836): with
    //  BT_CONTACT_FLAG_HAS_CONTACT_CFM|_ERP, cfm = cp.m_contactCFM and erp =
    //  cp.m_contactERP, then cfm *= 1/h; the row's diagonal is
    //  D = 1/(J M^-1 J^T + cfm/h), its rhs D (erp/h (-distance) - J v*) for
    //  distance <= 0 (v* the velocity with the step's external forces, the
    //  linear slop is 0), its m_cfm = (cfm/h) D, lower limit 0.  The
    //  projected Gauss-Seidel update (SI 47-104, MB 235-316),
    //  dlambda = rhs - m_cfm lambda - D J dv, is at rest when
    //      J v' = erp delta / h - (cfm/h) lambda,      lambda >= 0,
    //  with J v' = -rate' (the foot's velocity along the normal, whichever
    //  body of the manifold it is) and lambda = N h.  So N = A + B rate' is
    //      cfm = 1/B,   erp = h A / (B delta),
    //  exactly, independent of D; lambda >= 0 is the law's N >= 0.
    //
    //  friction row, rigid bodies (SI setupFrictionConstraint, 518-607, and
    //  convertContact, 1096 and 1139): with SOLVER_ENABLE_FRICTION_-
    //  DIRECTION_CACHING in the solver mode and BT_CONTACT_FLAG_LATERAL_-
    //  FRICTION_INITIALIZED on the point, the row runs along
    //  cp.m_lateralFrictionDir1 (set to +X; no second row without
    //  SOLVER_USE_2_FRICTION_DIRECTIONS, so nothing acts out of the plane),
    //  with desiredVelocity = cp.m_contactMotion1 and cfmSlip =
    //  cp.m_frictionCFM; its diagonal has no CFM, D = 1/(J M^-1 J^T) (577),
    //  rhs = D (m_contactMotion1 - J v*) and m_cfm = cp.m_frictionCFM, NOT
    //  scaled by h nor by D (604).  At rest
    //      J v' = m_contactMotion1 - (m_frictionCFM / D) lambda_f,
    //  |lambda_f| <= m_combinedFriction lambda_n of the same iteration
    //  (solveSingleIteration, 1662-1667: the bound is the friction
    //  coefficient times the normal row's current impulse, so the friction
    //  is bounded by mu_s times the solved N, not the step's start N).  With
    //  J v' = sigma vt', sigma = +-1 the direction's sign seen from the foot,
    //  and the foot's friction f = sigma lambda_f / h, f = a + b vt' is
    //      c = -1/(h b),   m_contactMotion1 = -sigma a / b,
    //      m_frictionCFM = c D,
    //  D computed here from the lines Bullet uses (566-577):
    //  1/D = 1/m + n . ((I^-1 (r x n) * angular factor) x r).
    //  Two things of Bullet's iteration keep it from that rest point, and
    //  the solver is a subclass (ImplicitRigidSolver) that corrects them
    //  without moving it: (1) with no CFM in the diagonal, the update
    //  dlambda = rhs - m_cfm lambda - D J dv diverges once m_cfm = c D > 1,
    //  which the law's kinetic-branch slope reaches (c D = 1.2-2.5 at a heel
    //  strike's slip: the foot slid on and the walker fell), so the row gets
    //  the diagonal 1/(J M^-1 J^T + c) and m_cfm = c times it, like a normal
    //  row; (2) a friction row is swept only while its normal impulse is
    //  positive (1664), so one whose normal impulse fell to zero later kept
    //  its impulse (0.17 N of friction at N = 0 at lift-off): after each
    //  sweep it is projected onto its zero bound.
    //
    //  friction row, multibody: MB never reads desiredVelocity nor cfmSlip
    //  (setupMultiBodyContactConstraint takes them, 501, and uses
    //  infoGlobal.m_frictionCFM and a zero target instead, 533-536 and
    //  786-793), and convertMultiBodyContact overwrites m_lateralFrictionDir1
    //  with btPlaneSpace1 of the normal (1335), -X for the normal +Y.  So
    //  the multibody solver is a subclass (ImplicitMultiBodySolver) that,
    //  after Bullet has built the rows, rebuilds a flagged point's friction
    //  row to rest at J v' = m_contactMotion1 - m_frictionCFM lambda_f
    //  (m_frictionCFM = c, a velocity per impulse: the adapter cannot know
    //  the multibody's D), with the diagonal 1/(J M^-1 J^T + c), and projects
    //  it onto its bound as the rigid one.  The direction stays Bullet's
    //  (sigma accounts for it).
    //
    // The linearized law (every number from core/'s law.h: wb_law_eval_at, the
    // law with its Jacobian, at the state wb_forced_law reads from the bodies):
    //
    //  pass 0, about the step's start (delta, rate, vt), h the step:
    //      N = N0 + theta [Kt h rate' + Ct (rate' - rate)]
    //        -> B = theta (Kt h + Ct),  A = N0 - theta Ct rate,
    //      Kt = dN/ddelta, Ct = dN/drate from wb_law_eval_at;
    //      f = f0 + F' (vt' - vt), f0 = mu(vt) Nf, F' = slope(vt) Nf
    //        -> b = F',  a = f0 - F' vt,
    //      Nf the predicted normal force N0 + theta Kt h rate (>= 0).
    //  pass k >= 1 (passes > 1), about the end-of-step state of pass k - 1:
    //  the bodies' velocities go back to the step's start, the end pose is
    //  Bullet's own integration of the solved velocities
    //  (predictIntegratedTransform, stepPositionsMultiDof), the law there
    //  gives Ne, Kte, Cte and mu(vte); u, w are the rows' rate and slip
    //  velocity at the solved velocities:
    //      N = (1 - theta) N0 + theta [Ne + (Kte h + Cte)(rate' - u)]
    //      f = mu(vte) Nc + slope(vte) Nc (vt' - w),  Nc the solved N,
    //  so that at a fixed point N = (1 - theta) N0 + theta N(end) and
    //  f = mu(vt end) N: with theta = 1, the law at the end of the step.
    //  The passes stop when the solved forces equal that to passTol.
    //
    //  slope(v): the tangent dmu/dv where it is at least half as steep as the
    //  secant mu(v)/v, else the secant -- near |v| = vs the tangent vanishes
    //  and on the Stribeck branch (vs < |v| < vd) it has the wrong sign; the
    //  secant is negative wherever v != 0, so the friction row is always a
    //  damper (c > 0).

    static constexpr double kMinB = 1e-9; // N s/m: a row's smallest slope
    double passTol = 0;                   // relative, of the law's forces

    // The friction slope dF/dvt / N at the state e (wb_law_eval_at) of slip v.
    static double frictionSlope(double v, const wb_law_eval &e)
    {
        if (v == 0.0) return e.dmu_dvt;
        const double sec = e.mu / v;
        return e.dmu_dvt <= 0.5 * sec ? e.dmu_dvt : sec;
    }

    // A probe (adapter.h) over given poses: the law at the end-of-step state,
    // before Bullet has moved the bodies there.
    struct PoseProbe {
        const Engine *E;
        Pose P[2];
        static int contact(const void *pp, int i, wb_ground_contact *gc)
        {
            const PoseProbe *p = static_cast<const PoseProbe *>(pp);
            return wb_foot_ground_contact(p->E->d, i, p->P[i].com, p->P[i].R, 0, gc) == 1;
        }
        static void pointVel(const void *pp, int i, const double x[3], double v[3])
        {
            Engine::pointVel(static_cast<const PoseProbe *>(pp)->P[i], x, v);
        }
    };

    // The friction row's diagonal 1/(J M^-1 J^T) for rigid leg i, along n at p
    // (SI setupFrictionConstraint, 566-577).
    double rigidFrictionDiag(int i, const btVector3 &n, const double p[3], double sor) const
    {
        const btRigidBody *rb = body[i].get();
        const btVector3 r = btVector3(p[0], p[1], p[2]) - rb->getWorldTransform().getOrigin();
        const btVector3 ang = rb->getInvInertiaTensorWorld() * r.cross(n) * rb->getAngularFactor();
        return sor / (rb->getInvMass() + n.dot(ang.cross(r)));
    }

    // Foot i's manifold with the ground (nullptr: none); *sA is +1 when the
    // foot is its body 0.
    btPersistentManifold *footManifold(int i, double *sA) const
    {
        btDispatcher *disp = world->getDispatcher();
        for (int k = 0; k < disp->getNumManifolds(); ++k) {
            btPersistentManifold *m = disp->getManifoldByIndexInternal(k);
            if (m->getBody0() == legObject(i) && m->getBody1() == ground.get()) {
                *sA = 1;
                return m;
            }
            if (m->getBody1() == legObject(i) && m->getBody0() == ground.get()) {
                *sA = -1;
                return m;
            }
        }
        return nullptr;
    }

    // Writes row r's relations into its manifold point.
    void writeRow(const Row &r, double h) const
    {
        btManifoldPoint &cp = *r.cp;
        const double B = std::fmax(r.B, kMinB);
        cp.m_contactPointFlags = BT_CONTACT_FLAG_HAS_CONTACT_CFM | BT_CONTACT_FLAG_HAS_CONTACT_ERP |
                                 BT_CONTACT_FLAG_LATERAL_FRICTION_INITIALIZED;
        cp.m_contactCFM = 1.0 / B;
        cp.m_contactERP = h * r.A / (B * r.delta);
        if (r.Nf > 0 && r.b < 0) {
            const double c = -1.0 / (h * r.b);
            cp.m_contactMotion1 = -r.sigma * r.a / r.b;
            cp.m_frictionCFM = multibody ? c : c * r.D;
            cp.m_combinedFriction = d->contact.mus;
        } else { // no friction: a zero bound
            cp.m_contactMotion1 = 0;
            cp.m_frictionCFM = multibody ? 1.0 : r.D;
            cp.m_combinedFriction = 0;
        }
    }

    // Pass 0: the rows of every loaded foot in the ground, linearized at the
    // step's start; the other feet's manifolds emptied.
    void startRows(double h, const btContactSolverInfo &si)
    {
        for (int i = 0; i < 2; ++i) {
            Row &r = row[i];
            r = Row{};
            double sA = 1;
            btPersistentManifold *m = footManifold(i, &sA);
            wb_ground_contact gc;
            wb_foot_force ff;
            // the law acts: contact enabled, the foot loaded and in the ground
            const bool loaded = forcedLaw(roles, i, ff, &gc, nullptr) && gc.depth > 0;
            if (loaded && (!m || m->getNumContacts() == 0)) ++missed; // Bullet saw no contact
            if (!m) continue;
            if (!loaded || m->getNumContacts() == 0) {
                m->clearManifold();
                continue;
            }
            // one point: the deepest
            int keep = 0;
            for (int p = 1; p < m->getNumContacts(); ++p)
                if (m->getContactPoint(p).getDistance() < m->getContactPoint(keep).getDistance()) keep = p;
            while (m->getNumContacts() > 1) { // removeContactPoint moves the last point into the gap
                const int last = m->getNumContacts() - 1;
                if (last == keep) {
                    m->removeContactPoint(0);
                    keep = 0;
                } else {
                    m->removeContactPoint(last);
                }
            }
            btManifoldPoint &cp = m->getContactPoint(0);
            const btVector3 P(gc.point[0], gc.point[1], gc.point[2]);
            const btVector3 n(gc.normal[0], gc.normal[1], gc.normal[2]);
            const btVector3 S = P + n * gc.depth; // on the ground
            cp.m_normalWorldOnB = sA * n;         // from B towards A
            cp.m_positionWorldOnA = sA > 0 ? P : S;
            cp.m_positionWorldOnB = sA > 0 ? S : P;
            cp.m_distance1 = -gc.depth;
            cp.m_combinedRestitution = 0;
            cp.m_combinedRollingFriction = 0;
            cp.m_combinedSpinningFriction = 0;
            cp.m_appliedImpulseLateral2 = 0;
            btVector3 dir1(1, 0, 0), dir2(0, 0, 1);
            if (multibody) btPlaneSpace1(cp.m_normalWorldOnB, dir1, dir2); // as convertMultiBodyContact does
            cp.m_lateralFrictionDir1 = dir1;
            cp.m_lateralFrictionDir2 = dir2;
            r.on = true;
            r.cp = &cp;
            r.sA = sA;
            r.sigma = sA * dir1.x();
            std::memcpy(r.p, gc.point, sizeof r.p);
            r.delta = gc.depth;
            if (!multibody) r.D = rigidFrictionDiag(i, dir1, r.p, si.m_sor);
            wb_law_eval e;
            wb_law_eval_at(&d->contact, gc.depth, ff.delta_dot, ff.vt, &e);
            const double Kt = e.dN_ddelta, Ct = e.dN_drate;
            r.rate = ff.delta_dot;
            r.vt = ff.vt;
            r.Nn = e.N;
            r.B = lawTheta * (Kt * h + Ct);
            r.A = r.Nn - lawTheta * Ct * ff.delta_dot;
            r.Nf = std::fmax(0.0, r.Nn + lawTheta * Kt * h * ff.delta_dot);
            const double F1 = frictionSlope(ff.vt, e) * r.Nf;
            r.b = F1;
            r.a = e.mu * r.Nf - F1 * ff.vt;
            writeRow(r, h);
        }
    }

    // The end-of-step state of the solved velocities: each foot's contact
    // there (the legs not moved: Bullet integrates them after the solve).
    void endState(double h, wb_ground_contact gc[2], wb_foot_force ff[2], int in[2])
    {
        PoseProbe pp;
        pp.E = this;
        Pose *P = pp.P;
        double th[2], q[4];
        if (!multibody) {
            for (int i = 0; i < 2; ++i) {
                btTransform tr;
                body[i]->predictIntegratedTransform(h, tr);
                P[i] = pose(i);
                const btMatrix3x3 &B = tr.getBasis();
                for (int r = 0; r < 3; ++r) {
                    P[i].com[r] = tr.getOrigin()[r];
                    for (int c = 0; c < 3; ++c) P[i].R[3 * r + c] = B[r][c];
                }
            }
        } else {
            double q0[3], q1 = mb->getJointPos(1);
            std::memcpy(q0, mb->getJointPosMultiDof(0), sizeof q0);
            const btVector3 basePos = mb->getBasePos();
            const btQuaternion baseRot = mb->getWorldToBaseRot();
            mb->stepPositionsMultiDof(h);
            P[0] = pose(0);
            P[1] = pose(1);
            mb->setBasePos(basePos);
            mb->setWorldToBaseRot(baseRot);
            mb->setJointPosMultiDof(0, q0);
            mb->setJointPos(1, q1);
        }
        for (int i = 0; i < 2; ++i) th[i] = wb_unwrap_angle(std::atan2(P[i].R[3], P[i].R[0]), theta[i]);
        stateQ(P[0], th, q);
        const wb_leg_probe probe = {PoseProbe::contact, PoseProbe::pointVel, &pp};
        for (int i = 0; i < 2; ++i) in[i] = wb_forced_law(d, roles, i, q, &probe, &ff[i], &gc[i], nullptr);
    }

    // Pass k >= 1: the rows re-linearized at the end state of the last solve.
    // Returns how far the last solve's forces were from the law there
    // (relative to max(N, 1 N)).
    double relinearize(double h)
    {
        wb_ground_contact gc[2];
        wb_foot_force ff[2];
        int in[2];
        endState(h, gc, ff, in);
        double worst = 0;
        for (int i = 0; i < 2; ++i) {
            Row &r = row[i];
            if (!r.on) continue;
            const double Nc = r.cp->m_appliedImpulse / h;
            const double fc = r.sigma * r.cp->m_appliedImpulseLateral1 / h;
            double u[3];
            pointVel(i, r.p, u); // the rows' velocities now: start pose, solved velocities
            const double rate = -u[1], w = u[0];
            wb_law_eval e; // the law at the end state (no force out of the ground)
            wb_law_eval_at(&d->contact, in[i] ? gc[i].depth : 0.0, ff[i].delta_dot, ff[i].vt, &e);
            const double Kt = e.dN_ddelta, Ct = e.dN_drate, Ne = e.N;
            const double slope = frictionSlope(ff[i].vt, e);
            const double Nt = (1 - lawTheta) * r.Nn + lawTheta * Ne, ft = e.mu * Nc;
            const double scale = std::fmax(Nt, 1.0);
            worst = std::fmax(worst, std::fmax(std::fabs(Nc - Nt), std::fabs(fc - ft)) / scale);
            r.B = lawTheta * (Kt * h + Ct);
            r.A = Nt - r.B * rate;
            r.Nf = Nc;
            r.b = slope * Nc;
            r.a = ft - r.b * w;
            writeRow(r, h);
        }
        return worst;
    }

    // The step's constraint solve with the law in the rows: `solve` is the
    // world's own solveConstraints.
    template <class Solve> void solveImplicit(btContactSolverInfo &si, Solve solve)
    {
        const double h = si.m_timeStep;
        startRows(h, si);
        const bool any = row[0].on || row[1].on;
        // the velocities at the step's start, for the passes after the first
        btVector3 v[2], w[2];
        btAlignedObjectArray<btScalar> mv;
        if (passes > 1 && any) {
            if (multibody) {
                const int n = mb->getNumDofs() + 6;
                mv.resize(n);
                for (int k = 0; k < n; ++k) mv[k] = mb->getVelocityVector()[k];
            } else {
                for (int i = 0; i < 2; ++i) {
                    v[i] = body[i]->getLinearVelocity();
                    w[i] = body[i]->getAngularVelocity();
                }
            }
        }
        solve(si);
        ++solves;
        lastResidual = 0;
        for (int k = 1; k < passes && any; ++k) {
            lastResidual = relinearize(h);
            if (lastResidual <= passTol) break;
            if (multibody) {
                btScalar *vv = const_cast<btScalar *>(mb->getVelocityVector()); // as Bullet's own RK4 does
                for (int j = 0; j < mv.size(); ++j) vv[j] = mv[j];
            } else {
                for (int i = 0; i < 2; ++i) {
                    body[i]->setLinearVelocity(v[i]);
                    body[i]->setAngularVelocity(w[i]);
                }
            }
            solve(si);
            ++solves;
        }
        worstResidual = std::fmax(worstResidual, lastResidual);
        ++steps;
        for (int i = 0; i < 2; ++i) { // for the tests: the rows' velocities at the solution
            if (!row[i].on) continue;
            double u[3];
            pointVel(i, row[i].p, u);
            row[i].rate1 = -u[1];
            row[i].vt1 = u[0];
        }
    }

    // After an implicit step: the forces the rows carried, and the state
    // the law sees now (the end of the step).
    void readImplicit(double h)
    {
        for (int i = 0; i < 2; ++i) forcedLaw(roles, i, applied[i], nullptr, nullptr); // N, f: read back
        readNative(h);
    }
};

void pre_tick(btDynamicsWorld *w, btScalar)
{
    static_cast<Engine *>(w->getWorldUserInfo())->preTick();
}

// A world whose constraint solve carries the law (implicit modes).
template <class World> struct ImplicitWorld : World {
    Engine *E;
    template <class... Args>
    explicit ImplicitWorld(Engine *e, Args... args) : World(args...), E(e)
    {
    }
    void solveConstraints(btContactSolverInfo &si) override
    {
        E->solveImplicit(si, [this](btContactSolverInfo &s) { World::solveConstraints(s); });
    }
};

// A friction row that rests at J v' = target - c lambda, given as Bullet
// builds one (diagonal D0 = 1/(J M^-1 J^T), rhs = D0 (target - J v*)), made
// a proper Gauss-Seidel row: its diagonal 1/(J M^-1 J^T + c), as the normal
// row's (setupContactConstraint puts its CFM there, 873).  Bullet's own
// friction row keeps D0 and m_cfm = c D0 (setupFrictionConstraint, 577 and
// 604): its update lambda += rhs - m_cfm lambda - D0 J dv then diverges once
// c D0 > 1 -- on the kinetic branch, where the law's secant slope is a few
// 100 N s/m, c D0 reaches 1.2-2.5.  The rest point is the same.
template <class Row> void condition_friction_row(Row &c, double compliance, double target_rhs)
{
    const double D0 = c.m_jacDiagABInv;
    if (!(D0 > 0)) return; // a row Bullet disabled (singular)
    const double D = 1.0 / (1.0 / D0 + compliance);
    c.m_rhs = D * target_rhs; // D (target - J v*)
    c.m_jacDiagABInv = D;
    c.m_cfm = compliance * D;
}

// Bullet sweeps a friction row only while its normal row's impulse is
// positive (SI solveSingleIteration, 1662-1664; MB, 183-185): a row whose normal
// impulse fell to zero in a later sweep keeps the friction impulse it had,
// and the foot gets friction without a normal force (0.17 N measured on
// Table I at lift-off).  After each sweep such a row is projected onto its
// bound, mu times zero.
inline bool flagged(const void *cp)
{
    return cp && (static_cast<const btManifoldPoint *>(cp)->m_contactPointFlags &
                  BT_CONTACT_FLAG_LATERAL_FRICTION_INITIALIZED);
}

// The rigid bodies' solver: the friction rows of flagged points conditioned
// (their relation is Bullet's own, from m_contactMotion1 and m_frictionCFM)
// and held to the bound.
struct ImplicitRigidSolver : btSequentialImpulseConstraintSolver {
    void convertContacts(btPersistentManifold **manifolds, int n, const btContactSolverInfo &si) override
    {
        btSequentialImpulseConstraintSolver::convertContacts(manifolds, n, si);
        for (int k = 0; k < m_tmpSolverContactFrictionConstraintPool.size(); ++k) {
            btSolverConstraint &c = m_tmpSolverContactFrictionConstraintPool[k];
            if (!flagged(m_tmpSolverContactConstraintPool[c.m_frictionIndex].m_originalContactPoint)) continue;
            const double D0 = c.m_jacDiagABInv;
            condition_friction_row(c, c.m_cfm / D0, c.m_rhs / D0);
        }
    }
    btScalar solveSingleIteration(int iteration, btCollisionObject **bodies, int numBodies,
                                  btPersistentManifold **manifolds, int numManifolds, btTypedConstraint **constraints,
                                  int numConstraints, const btContactSolverInfo &si, btIDebugDraw *draw) override
    {
        const btScalar r = btSequentialImpulseConstraintSolver::solveSingleIteration(
            iteration, bodies, numBodies, manifolds, numManifolds, constraints, numConstraints, si, draw);
        for (int k = 0; k < m_tmpSolverContactFrictionConstraintPool.size(); ++k) {
            btSolverConstraint &c = m_tmpSolverContactFrictionConstraintPool[k];
            const btSolverConstraint &nc = m_tmpSolverContactConstraintPool[c.m_frictionIndex];
            if (!flagged(nc.m_originalContactPoint) || nc.m_appliedImpulse > 0 || c.m_appliedImpulse == 0) continue;
            c.m_lowerLimit = c.m_upperLimit = 0;
            resolveSingleConstraintRowGeneric(m_tmpSolverBodyPool[c.m_solverBodyIdA], m_tmpSolverBodyPool[c.m_solverBodyIdB],
                                              c);
        }
        return r;
    }
};

// The multibody solver, completed with what Bullet 3.24's does not read: a
// flagged point's m_contactMotion1 and m_frictionCFM (see the comment block
// "implicit modes" in Engine).  Bullet has built the friction row with rhs = D0 (0 - J v*) and
// m_cfm = (infoGlobal.m_frictionCFM / h) D0 = 0; this makes its rest
// J v' = m_contactMotion1 - m_frictionCFM lambda (m_frictionCFM here a
// velocity per impulse: the adapter cannot know the multibody's D0).
struct ImplicitMultiBodySolver : btMultiBodyConstraintSolver {
    void convertContacts(btPersistentManifold **manifolds, int n, const btContactSolverInfo &si) override
    {
        btMultiBodyConstraintSolver::convertContacts(manifolds, n, si);
        for (int k = 0; k < m_multiBodyFrictionContactConstraints.size(); ++k) {
            btMultiBodySolverConstraint &c = m_multiBodyFrictionContactConstraints[k];
            if (!flagged(c.m_originalContactPoint)) continue;
            const auto *cp = static_cast<const btManifoldPoint *>(c.m_originalContactPoint);
            const double D0 = c.m_jacDiagABInv;
            if (!(D0 > 0)) continue;
            condition_friction_row(c, cp->m_frictionCFM, c.m_rhs / D0 + cp->m_contactMotion1);
        }
    }
    btScalar solveSingleIteration(int iteration, btCollisionObject **bodies, int numBodies,
                                  btPersistentManifold **manifolds, int numManifolds, btTypedConstraint **constraints,
                                  int numConstraints, const btContactSolverInfo &si, btIDebugDraw *draw) override
    {
        const btScalar r = btMultiBodyConstraintSolver::solveSingleIteration(
            iteration, bodies, numBodies, manifolds, numManifolds, constraints, numConstraints, si, draw);
        for (int k = 0; k < m_multiBodyFrictionContactConstraints.size(); ++k) {
            btMultiBodySolverConstraint &c = m_multiBodyFrictionContactConstraints[k];
            const btMultiBodySolverConstraint &nc = m_multiBodyNormalContactConstraints[c.m_frictionIndex];
            if (!flagged(c.m_originalContactPoint) || nc.m_appliedImpulse > 0 || c.m_appliedImpulse == 0) continue;
            c.m_lowerLimit = c.m_upperLimit = 0;
            resolveSingleConstraintRowGeneric(c);
        }
        return r;
    }
};

// The world and the ground, shared by the rigid and the multibody builds.
void build_world(Engine &E, int iterations)
{
    const wb_desc *d = E.d;
    E.config = std::make_unique<btDefaultCollisionConfiguration>();
    E.dispatcher = std::make_unique<btCollisionDispatcher>(E.config.get());
    E.broadphase = std::make_unique<btDbvtBroadphase>();
    const bool implicit = E.mode == Mode::Implicit;
    if (E.multibody) {
        btMultiBodyConstraintSolver *s = implicit ? new ImplicitMultiBodySolver() : new btMultiBodyConstraintSolver();
        E.solver.reset(s);
        btMultiBodyDynamicsWorld *w =
            implicit ? new ImplicitWorld<btMultiBodyDynamicsWorld>(&E, E.dispatcher.get(), E.broadphase.get(), s,
                                                                   E.config.get())
                     : new btMultiBodyDynamicsWorld(E.dispatcher.get(), E.broadphase.get(), s, E.config.get());
        E.world.reset(w);
        E.mbworld = w;
    } else {
        if (implicit)
            E.solver = std::make_unique<ImplicitRigidSolver>();
        else
            E.solver = std::make_unique<btSequentialImpulseConstraintSolver>();
        if (implicit)
            E.world = std::make_unique<ImplicitWorld<btDiscreteDynamicsWorld>>(
                &E, E.dispatcher.get(), E.broadphase.get(), E.solver.get(), E.config.get());
        else
            E.world = std::make_unique<btDiscreteDynamicsWorld>(E.dispatcher.get(), E.broadphase.get(),
                                                                 E.solver.get(), E.config.get());
    }
    E.world->setGravity(btVector3(d->g * std::sin(d->gamma), -d->g * std::cos(d->gamma), 0));
    btContactSolverInfo &si = E.world->getSolverInfo();
    si.m_numIterations = iterations > 0 ? iterations : WB_BULLET_SOLVER_ITERATIONS;
    si.m_splitImpulse = false; // the law is the only position correction of a contact
    // implicit: the friction direction, target and CFM of a flagged point are
    // the adapter's (convertContact's cached branch)
    if (implicit) si.m_solverMode |= SOLVER_ENABLE_FRICTION_DIRECTION_CACHING;
    if (si.m_linearSlop != 0) throw std::logic_error("Bullet's linear slop must be 0 for the implicit rows");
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
enum { P_THETA = NPARAMS, P_PASSES, P_PASS_TOL };
const wb_param_def implicit_params[] = {
    BULLET_PARAMS(WB_BULLET_IMPLICIT_DT),
    {.name = "theta", .unit = "-", .type = WB_PARAM_REAL, .def = WB_BULLET_IMPLICIT_THETA, .lo = 0.05, .hi = 1,
     .choices = nullptr,
     .help = "weight of the end of the step in the normal force (1: backward Euler, 0.5: trapezoidal)", .flags = 0, .fit_lo = 0, .fit_hi = 0},
    {.name = "passes", .unit = "-", .type = WB_PARAM_INT, .def = WB_BULLET_IMPLICIT_PASSES, .lo = 1, .hi = 50,
     .choices = nullptr,
     .help = "most solves per step: 1 linearizes the law at the step's start, more re-linearize it at the "
             "end-of-step state until the forces equal it", .flags = 0, .fit_lo = 0, .fit_hi = 0},
    {.name = "pass_tol", .unit = "-", .type = WB_PARAM_REAL, .def = WB_BULLET_IMPLICIT_PASS_TOL, .lo = 0, .hi = 1,
     .choices = nullptr,
     .help = "the passes stop when the solved forces are this close to the law at the end of the step "
             "(relative to max(N, 1 N))", .flags = 0, .fit_lo = 0, .fit_hi = 0}};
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
        if (mode == Mode::Implicit) {
            E->lawTheta = p->v[P_THETA];
            E->passes = (int)p->v[P_PASSES];
            E->passTol = p->v[P_PASS_TOL];
        }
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
        if (E->mode == Mode::Implicit) E->readImplicit(h); // the state now: after the angles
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
        if (E->mode == Mode::Forced || (E->mode == Mode::Implicit && !E->stepped)) {
            E->forcedLaw(roles, i, out[i], nullptr, nullptr);
        } else if (E->mode == Mode::Implicit) {
            // what the last step's rows carried; a foot the roles given no
            // longer load (it lifted off in that step) carries nothing
            if (wb_roles_loaded(roles, i))
                out[i] = E->applied[i];
            else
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
    if (E->mode != Mode::Implicit || max < 7) return 2;
    out[2] = wb_stat{"theta", E->lawTheta};
    out[3] = wb_stat{"passes", (double)E->passes};
    out[4] = wb_stat{"solves_per_step", E->steps ? (double)E->solves / (double)E->steps : 0.0};
    out[5] = wb_stat{"worst_pass_residual", E->worstResidual};
    out[6] = wb_stat{"missed_contacts", (double)E->missed};
    return 7;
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

void wb_bullet_rows(const void *content, wb_bullet_row out[2])
{
    const Engine *E = static_cast<const Engine *>(content);
    for (int i = 0; i < 2; ++i) {
        const Row &r = E->row[i];
        out[i] = wb_bullet_row{r.on ? 1 : 0, r.delta, r.rate, r.vt, r.rate1, r.vt1};
    }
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
                               .planarity = bt_planarity, .destroy = bt_destroy,  \
                               .native_constants = nullptr}

BULLET_ENGINE(wb_engine_bullet_forced, "bullet-forced", false, Mode::Forced, WB_MODE_FORCED, 0u, forced_params,
              "rigid bodies and a hinge, the paper's law applied as forces each substep");
BULLET_ENGINE(wb_engine_bullet_native, "bullet-native", false, Mode::Native, WB_MODE_NATIVE,
              WB_ENGINE_NATIVE_FORCE, native_params,
              "rigid bodies, Bullet's contact with stiffness and damping re-derived from the law");
BULLET_ENGINE(wb_engine_bullet_implicit, "bullet-implicit", false, Mode::Implicit, WB_MODE_IMPLICIT,
              WB_ENGINE_NATIVE_FORCE, implicit_params,
              "rigid bodies, the law linearized into Bullet's contact rows and solved with the dynamics");
BULLET_ENGINE(wb_engine_bullet_mb_forced, "bullet-mb-forced", true, Mode::Forced, WB_MODE_FORCED, 0u,
              forced_params, "Featherstone multibody (planar + revolute joints), the law applied as forces");
BULLET_ENGINE(wb_engine_bullet_mb_native, "bullet-mb-native", true, Mode::Native, WB_MODE_NATIVE,
              WB_ENGINE_NATIVE_FORCE, native_params,
              "Featherstone multibody, Bullet's contact with stiffness and damping from the law");
BULLET_ENGINE(wb_engine_bullet_mb_implicit, "bullet-mb-implicit", true, Mode::Implicit, WB_MODE_IMPLICIT,
              WB_ENGINE_NATIVE_FORCE, implicit_params,
              "Featherstone multibody, the law linearized into Bullet's contact rows (friction rows completed)");
BULLET_ENGINE(wb_engine_bullet_native_fixed, "bullet-native-fixed", false, Mode::NativeFixed,
              WB_MODE_NATIVE_FIXED, WB_ENGINE_NATIVE_FORCE, native_fixed_params,
              "rigid bodies, Bullet's contact stiffness and damping set once (default: at the static penetration)");
BULLET_ENGINE(wb_engine_bullet_mb_native_fixed, "bullet-mb-native-fixed", true, Mode::NativeFixed,
              WB_MODE_NATIVE_FIXED, WB_ENGINE_NATIVE_FORCE, native_fixed_params,
              "Featherstone multibody, Bullet's contact stiffness and damping set once (default: static penetration)");

} // extern "C"
