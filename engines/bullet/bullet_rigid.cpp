// walkbench — the rigid-body build of the Bullet walker (bullet-forced,
// bullet-native, bullet-native-fixed, bullet-implicit): a
// btDiscreteDynamicsWorld with two btRigidBody legs, their origin at the
// centre of mass and the foot an offset child of a btCompoundShape, a
// btHingeConstraint about Z at the hip, planar motion by linear factor
// (1,1,0) and angular factor (0,0,1), no deactivation, no damping.
#include "bullet_internal.h"

namespace bta {

namespace {

// Puts body b at the body state s.
void place_body(btRigidBody *b, const wb_body_state &s)
{
    b->setCenterOfMassTransform(
        btTransform(btQuaternion(btVector3(0, 0, 1), s.theta), btVector3(s.com[0], s.com[1], s.com[2])));
    b->setLinearVelocity(btVector3(s.v[0], s.v[1], s.v[2]));
    b->setAngularVelocity(btVector3(0, 0, s.omega));
}

class RigidLegs : public Legs {
public:
    explicit RigidLegs(btDiscreteDynamicsWorld *in) : world(in) {}

    // Builds the legs at the description's initial state (apart from the
    // constructor, so that the destructor takes out of the world whatever
    // was put there if this throws).
    void build(Engine &E)
    {
        const wb_desc *d = &E.d;
        for (int i = 0; i < 2; ++i) {
            const wb_leg &L = d->leg[i];
            wb_body_state st;
            wb_leg_initial_body(d, i, &st);
            btRigidBody::btRigidBodyConstructionInfo ci(L.m, nullptr, E.legShape[i].get(), btVector3(L.J, L.J, L.J));
            body[i] = std::make_unique<btRigidBody>(ci);
            btRigidBody *b = body[i].get();
            place_body(b, st);
            b->setLinearFactor(btVector3(1, 1, 0));
            b->setAngularFactor(btVector3(0, 0, 1));
            b->setDamping(0, 0);
            b->setSleepingThresholds(0, 0);
            b->setFlags(0); // no gyroscopic term: the rotation is about a principal axis
            E.configureLeg(b);
            world->addRigidBody(b);
            E.theta[i] = st.theta;
        }
        hinge = std::make_unique<btHingeConstraint>(*body[0], *body[1], btVector3(0, d->leg[0].c, 0),
                                                    btVector3(0, d->leg[1].c, 0), btVector3(0, 0, 1),
                                                    btVector3(0, 0, 1));
        world->addConstraint(hinge.get(), true); // the legs pass through each other
    }

    ~RigidLegs() override
    {
        if (hinge) world->removeConstraint(hinge.get());
        for (int i = 0; i < 2; ++i)
            if (body[i]) world->removeRigidBody(body[i].get());
    }

    btCollisionObject *object(int i) const override { return body[i].get(); }

    Pose pose(int i) const override
    {
        Pose P;
        const btTransform &tr = body[i]->getCenterOfMassTransform();
        const btMatrix3x3 &B = tr.getBasis();
        for (int r = 0; r < 3; ++r) {
            P.com[r] = tr.getOrigin()[r];
            P.v[r] = body[i]->getLinearVelocity()[r];
            for (int c = 0; c < 3; ++c) P.R[3 * r + c] = B[r][c];
        }
        P.w = body[i]->getAngularVelocity().z();
        return P;
    }

    void weight_only(const btVector3 &g) override
    {
        (void)g; // each body's own, as the world set it
        for (int i = 0; i < 2; ++i) {
            body[i]->clearForces();
            body[i]->applyGravity();
        }
    }

    void add_force(int i, const btVector3 &f, const btVector3 &r) override { body[i]->applyForce(f, r); }

    void place(const wb_body_state b[2]) override
    {
        for (int i = 0; i < 2; ++i) place_body(body[i].get(), b[i]);
    }

    void predict(double h, Pose P[2]) override
    {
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
    }

    void keep_velocities() override
    {
        for (int i = 0; i < 2; ++i) {
            v[i] = body[i]->getLinearVelocity();
            w[i] = body[i]->getAngularVelocity();
        }
    }

    void restore_velocities() override
    {
        for (int i = 0; i < 2; ++i) {
            body[i]->setLinearVelocity(v[i]);
            body[i]->setAngularVelocity(w[i]);
        }
    }

    // Bullet's lines (SI setupFrictionConstraint, 566-577):
    // 1/D = 1/m + n . ((I^-1 (r x n) * angular factor) x r), times sor.
    double friction_diag(int i, const btVector3 &n, const double p[3], double sor) const override
    {
        const btRigidBody *rb = body[i].get();
        const btVector3 r = btVector3(p[0], p[1], p[2]) - rb->getWorldTransform().getOrigin();
        const btVector3 ang = rb->getInvInertiaTensorWorld() * r.cross(n) * rb->getAngularFactor();
        return sor / (rb->getInvMass() + n.dot(ang.cross(r)));
    }

private:
    btDiscreteDynamicsWorld *world;
    std::unique_ptr<btRigidBody> body[2];
    std::unique_ptr<btHingeConstraint> hinge;
    btVector3 v[2], w[2]; // the velocities kept: linear, angular
};

} // namespace

void rigid_world(Engine &E)
{
    E.solver = std::make_unique<btSequentialImpulseConstraintSolver>();
    E.world = std::make_unique<btDiscreteDynamicsWorld>(E.dispatcher.get(), E.broadphase.get(), E.solver.get(),
                                                        E.config.get());
}

std::unique_ptr<Legs> rigid_legs(Engine &E)
{
    auto L = std::make_unique<RigidLegs>(E.world.get());
    L->build(E);
    return L;
}

} // namespace bta
