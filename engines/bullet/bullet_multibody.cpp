// walkbench — the Featherstone multibody build of the Bullet walker
// (bullet-mb-forced, bullet-mb-native, bullet-mb-native-fixed,
// bullet-mb-implicit): a btMultiBodyDynamicsWorld with one btMultiBody in
// reduced coordinates, a fixed massless base at the world's origin, a
// planar joint for leg 1 and a revolute joint about Z at the hip for leg 2,
// each leg's foot an offset child of a btCompoundShape on a
// btMultiBodyLinkCollider, damping zero (Bullet's default is 0.04).
#include "bullet_internal.h"

#include <cmath>
#include <cstring>

namespace bta {

namespace {

class MultiBodyLegs : public Legs {
public:
    explicit MultiBodyLegs(btMultiBodyDynamicsWorld *in) : world(in) {}

    // Builds the legs at the description's initial state (apart from the
    // constructor, so that the destructor takes out of the world whatever
    // was put there if this throws).
    void build(Engine &E)
    {
        const wb_desc *d = &E.d;
        const wb_leg &L1 = d->leg[0], &L2 = d->leg[1];
        mb = std::make_unique<btMultiBody>(2, 0.0, btVector3(0, 0, 0), true, false);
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
        wb_body_state b[2];
        for (int i = 0; i < 2; ++i) wb_leg_initial_body(d, i, &b[i]);
        set_joints(b);
        world->addMultiBody(mb.get());
        btAlignedObjectArray<btQuaternion> rot;
        btAlignedObjectArray<btVector3> org;
        mb->forwardKinematics(rot, org);
        for (int i = 0; i < 2; ++i) {
            collider[i] = std::make_unique<btMultiBodyLinkCollider>(mb.get(), i);
            btMultiBodyLinkCollider *col = collider[i].get();
            col->setCollisionShape(E.legShape[i].get());
            E.configureLeg(col);
            world->addCollisionObject(col, btBroadphaseProxy::DefaultFilter, btBroadphaseProxy::AllFilter);
            mb->getLink(i).m_collider = col;
        }
        mb->updateCollisionObjectWorldTransforms(rot, org);
        E.theta[0] = b[0].theta;
        E.theta[1] = b[1].theta;
    }

    ~MultiBodyLegs() override
    {
        for (int i = 0; i < 2; ++i)
            if (collider[i]) world->removeCollisionObject(collider[i].get());
        if (mb) world->removeMultiBody(mb.get());
    }

    btCollisionObject *object(int i) const override { return collider[i].get(); }

    Pose pose(int i) const override
    {
        Pose P;
        const btVector3 p = mb->localPosToWorld(i, btVector3(0, 0, 0));
        const btMatrix3x3 B = mb->localFrameToWorld(i, btMatrix3x3::getIdentity());
        btVector3 omega[3], vel[3];
        mb->compTreeLinkVelocities(omega, vel);
        const btVector3 vw = mb->localDirToWorld(i, vel[i + 1]);
        const btVector3 ww = mb->localDirToWorld(i, omega[i + 1]);
        for (int r = 0; r < 3; ++r) {
            P.com[r] = p[r];
            P.v[r] = vw[r];
            for (int c = 0; c < 3; ++c) P.R[3 * r + c] = B[r][c];
        }
        P.w = ww.z();
        return P;
    }

    void weight_only(const btVector3 &g) override
    {
        mb->clearForcesAndTorques();
        for (int i = 0; i < 2; ++i) mb->addLinkForce(i, g * mb->getLinkMass(i));
    }

    void add_force(int i, const btVector3 &f, const btVector3 &r) override
    {
        mb->addLinkForce(i, f);
        mb->addLinkTorque(i, r.cross(f));
    }

    // The joints at the bodies b (the base is fixed at the world's origin),
    // and the colliders where the links are.
    void place(const wb_body_state b[2]) override
    {
        set_joints(b);
        btAlignedObjectArray<btQuaternion> rot;
        btAlignedObjectArray<btVector3> org;
        mb->forwardKinematics(rot, org);
        mb->updateCollisionObjectWorldTransforms(rot, org);
    }

    void predict(double h, Pose P[2]) override
    {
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

    void keep_velocities() override
    {
        const int n = mb->getNumDofs() + 6;
        kept.resize(n);
        for (int k = 0; k < n; ++k) kept[k] = mb->getVelocityVector()[k];
    }

    void restore_velocities() override
    {
        btScalar *vv = const_cast<btScalar *>(mb->getVelocityVector()); // as Bullet's own RK4 does
        for (int j = 0; j < kept.size(); ++j) vv[j] = kept[j];
    }

    double friction_diag(int, const btVector3 &, const double *, double) const override { return 0; }

private:
    // The joints' coordinates and rates at the bodies b.
    void set_joints(const wb_body_state b[2])
    {
        const wb_body_state &b1 = b[0], &b2 = b[1];
        const double s = std::sin(b1.theta), c = std::cos(b1.theta);
        const double q1[3] = {b1.theta, b1.com[1], b1.com[0]};
        // the planar joint's rates are in the leg's own (rotated) frame
        const double qd1[3] = {b1.omega, -s * b1.v[0] + c * b1.v[1], c * b1.v[0] + s * b1.v[1]};
        mb->setJointPosMultiDof(0, q1);
        mb->setJointVelMultiDof(0, qd1);
        mb->setJointPos(1, b2.theta - b1.theta);
        mb->setJointVel(1, b2.omega - b1.omega);
    }

    btMultiBodyDynamicsWorld *world;
    std::unique_ptr<btMultiBody> mb;
    std::unique_ptr<btMultiBodyLinkCollider> collider[2];
    btAlignedObjectArray<btScalar> kept; // the velocities kept
};

} // namespace

void multibody_world(Engine &E)
{
    auto *s = new btMultiBodyConstraintSolver();
    E.solver.reset(s);
    auto *w = new btMultiBodyDynamicsWorld(E.dispatcher.get(), E.broadphase.get(), s, E.config.get());
    E.world.reset(w);
    E.mbworld = w;
}

std::unique_ptr<Legs> multibody_legs(Engine &E)
{
    auto L = std::make_unique<MultiBodyLegs>(E.mbworld);
    L->build(E);
    return L;
}

} // namespace bta
