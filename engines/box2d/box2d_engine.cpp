// walkbench — the walker in Box2D 2.4.1 (Debian 12's libbox2d-dev), the 2-D
// engine of the reinforcement-learning walkers.
//
// C++ behind the core's C engine interface (extern "C"), like the Bullet,
// Simbody and DART adapters: every hook runs its Box2D calls under
// wb::guarded() (engines/cxx_guard.hpp), and no other file sees a Box2D
// type.  box2d_engine.h says what the two modes are.
//
// The walker (docs/model.md §8, in the plane itself): two dynamic bodies,
// each with its origin at its centre of mass (b2MassData: the mass, the
// centre at the origin, J about it; a hip point mass merged into leg 1,
// wb_leg_merged), angle theta_i about +Z; a b2RevoluteJoint at the hip,
// collideConnected false (the feet never meet each other); gravity tilted
// (the world frame is the ramp frame: X down the ramp, the ground Y = 0).
// b2World::Step is semi-implicit Euler: velocities from gravity and the
// applied forces, the joint's (and contacts') velocity constraints by
// sequential impulses, positions from the new velocities, then position
// correction (nonlinear Gauss-Seidel).  Sleeping is off (a walker that
// stops must be seen to stop, not frozen); continuous collision is
// Box2D's default (on), which only box2d-rigid's feet and ground use.
//
// Box2D's world follows the walker (b2World::ShiftOrigin, Box2D's own tool
// for large worlds): its origin is kept within 1/8 m of leg 1's centre of
// mass, in shifts by multiples of 1/64 m, which are exact in float (a body
// at p becomes p - s with no rounding); the adapter adds the origin, in
// double, back to every position it reads.  Without it the walker's X
// coordinate grows by 0.2-0.35 m a step, and a float at 8 m (Table I's 20 s)
// rounds to 1e-6 m: each step's position increment h v (1e-5 m at h =
// 2.5e-5 s) lost 5 % to rounding, and the gait measured worse as dt shrank
// (docs/engines.md).

#include "box2d_engine.h"

#include <box2d/box2d.h>

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>

#include "cxx_guard.hpp"
#include "walkbench/adapter.h"
#include "walkbench/model_file.h"
#include "walkbench/roles.h"
#include "walkbench/walker.h"

#ifndef WB_BOX2D_VERSION
#define WB_BOX2D_VERSION "2.4.1"
#endif

namespace {

struct Engine;

// The stance/swing rule in Box2D's own contact, and the force it applied:
// PreSolve disables the contact of a foot the roles do not load (Box2D
// re-enables every contact before it calls PreSolve, each step), PostSolve
// adds up the impulses the solver gave each foot.
class FootListener : public b2ContactListener {
public:
    explicit FootListener(Engine *e) : E(e) {}
    void PreSolve(b2Contact *contact, const b2Manifold *old) override;
    void PostSolve(b2Contact *contact, const b2ContactImpulse *impulse) override;

private:
    Engine *E;
};

struct Engine {
    wb_desc d = {};                       // the description, copied
    wb_desc built = {};                   // ... with the hip mass merged into leg 1 (the bodies' numbers)
    const wb_engine_ops *ops = nullptr;   // the mode's table
    wb_engine_mode mode = WB_MODE_FORCED; // FORCED (box2d-forced) or DEFAULT (box2d-rigid)
    const char *name = "", *library = "";
    double dt = 0, liftoff = 0, t = 0;
    double origin[2] = {0, 0}; // Box2D's world origin in the ramp frame [m] (ShiftOrigin)
    int vel_iters = 0, pos_iters = 0;
    long steps = 0;
    int fault = 0; // 1 + the wb_engine_call every one of which fails (0: none)

    std::unique_ptr<b2World> world;
    b2Body *leg[2] = {nullptr, nullptr};
    b2Fixture *foot[2] = {nullptr, nullptr}; // box2d-rigid's
    std::unique_ptr<FootListener> listener;
    // box2d-implicit: the static body the feet's springs hang from, each
    // loaded foot's spring over the current step, and the law's friction
    // applied with it
    b2Body *anchor = nullptr;
    b2DistanceJoint *spring[2] = {nullptr, nullptr};
    double friction[2] = {0, 0}, mu[2] = {0, 0}, delta_floor = 0;
    long passes = 0, pulls = 0; // box2d-implicit: Box2D steps taken, springs dropped for pulling
    bool loaded[2] = {false, false};
    // box2d-rigid, over the current step: the impulse on each foot [N s]
    // (X, Y), its normal part times each point (for the centre of
    // pressure), the points that carried it
    double impulse[2][2] = {{0, 0}, {0, 0}}, moment[2][2] = {{0, 0}, {0, 0}};
    int points[2] = {0, 0}, contacts_max = 0;
    wb_foot_force applied[2] = {};

    template <class Body> int guarded(wb_error *err, Body &&body) const noexcept
    {
        return wb::guarded(name, library, err, body);
    }

    // Box2D's state is finite (its own test, b2Vec2::IsValid and
    // b2IsValid), or this throws: a diverged walker, before Box2D's
    // broad-phase meets it (its assertion would abort) and after a step.
    void checkFinite(const char *when) const
    {
        for (int i = 0; i < 2; ++i) {
            const b2Body *b = leg[i];
            const char *what = !b->GetPosition().IsValid()       ? "position"
                               : !b2IsValid(b->GetAngle())       ? "angle"
                               : !b->GetLinearVelocity().IsValid() ? "velocity"
                               : !b2IsValid(b->GetAngularVelocity()) ? "angular velocity"
                                                                     : nullptr;
            if (what)
                throw std::runtime_error("leg " + std::to_string(i + 1) + "'s " + what + " is not finite " + when +
                                         " (b2Vec2::IsValid)");
        }
    }

    // The fault hook's failure (box2d_engine.h): Box2D's bodies made
    // non-finite through its own setter in every call of `call`, which the
    // check must then report.
    void faulted(wb_engine_call call) const
    {
        if (fault != 1 + (int)call) return;
        leg[0]->SetLinearVelocity(b2Vec2(NAN, NAN));
    }

    // The paper's (q, qd) from the bodies: the hip is leg 1's point c above
    // its centre of mass; the angles are Box2D's sweep angles, continuous.
    void paper(double q[4], double qd[4]) const
    {
        const b2Vec2 hip = leg[0]->GetWorldPoint(b2Vec2(0.0f, (float)built.leg[0].c));
        const b2Vec2 v = leg[0]->GetLinearVelocityFromWorldPoint(hip);
        q[WB_X0] = origin[0] + hip.x;
        q[WB_Y0] = origin[1] + hip.y;
        qd[WB_X0] = v.x;
        qd[WB_Y0] = v.y;
        for (int i = 0; i < 2; ++i) {
            q[WB_TH1 + i] = leg[i]->GetAngle();
            qd[WB_TH1 + i] = leg[i]->GetAngularVelocity();
        }
    }

    // Puts the bodies at the paper's (q, qd) (finite: checked by the caller).
    void place(const double q[4], const double qd[4])
    {
        for (int i = 0; i < 2; ++i) {
            wb_body_state b;
            wb_leg_body(&built, i, q, qd, &b);
            leg[i]->SetTransform(b2Vec2((float)(b.com[0] - origin[0]), (float)(b.com[1] - origin[1])), (float)b.theta);
            leg[i]->SetLinearVelocity(b2Vec2((float)b.v[0], (float)b.v[1]));
            leg[i]->SetAngularVelocity((float)b.omega);
        }
    }

    // Before a forced step: the law's force at each loaded foot, at its
    // contact point (none with [contact] off: wb_law_at_state).
    void applyLaw(const wb_roles *roles)
    {
        double q[4], qd[4];
        paper(q, qd);
        for (int i = 0; i < 2; ++i) {
            wb_ground_contact gc;
            wb_foot_force ff;
            if (!wb_roles_loaded(roles, i) || !wb_law_at_state(&d, i, q, qd, &gc, &ff) || !(ff.N > 0)) continue;
            const b2Vec2 F((float)(ff.N * gc.normal[0] + ff.f), (float)(ff.N * gc.normal[1]));
            leg[i]->ApplyForce(F, b2Vec2((float)(gc.point[0] - origin[0]), (float)(gc.point[1] - origin[1])), false);
        }
    }

    // Before a box2d-implicit step: each loaded foot in the ground where
    // the law pushes gets the law's spring-damper at its depth
    // (wb_native_spring) as a soft b2DistanceJoint from a point SPRING_ARM
    // below its contact point to the contact point, rest length
    // SPRING_ARM + delta (its elastic force kp delta up, its damper
    // kd delta_dot), which Box2D solves implicitly with the step (its soft
    // constraint: the spring-damper at the step's end); the law's friction
    // at that state is applied as a force.
    static constexpr double SPRING_ARM = 0.1; // [m]: short, so that float resolves delta in its length
    void springs(const wb_roles *roles)
    {
        double q[4], qd[4];
        paper(q, qd);
        for (int i = 0; i < 2; ++i) {
            if (spring[i]) world->DestroyJoint(spring[i]);
            spring[i] = nullptr;
            friction[i] = 0;
            wb_ground_contact gc;
            wb_foot_force ff;
            double kp, kd;
            if (!wb_roles_loaded(roles, i) || !wb_law_at_state(&d, i, q, qd, &gc, &ff) || !(ff.N > 0) ||
                !wb_native_spring(&d.contact, gc.depth, delta_floor, &kp, &kd))
                continue;
            const b2Vec2 p((float)(gc.point[0] - origin[0]), (float)(gc.point[1] - origin[1]));
            b2DistanceJointDef jd;
            jd.Initialize(anchor, leg[i], p - b2Vec2(0.0f, (float)SPRING_ARM), p);
            jd.length = (float)(SPRING_ARM + gc.depth);
            jd.minLength = 0.0f;
            jd.maxLength = FLT_MAX;
            jd.stiffness = (float)kp;
            jd.damping = (float)kd;
            spring[i] = static_cast<b2DistanceJoint *>(world->CreateJoint(&jd));
            mu[i] = ff.f / ff.N;
            friction[i] = ff.f;
        }
    }

    // A Box2D joint is two-sided: a spring whose step ended pulling (its
    // damper, at a lift-off) did what the law's ground never does (N =
    // max(0, ...)).  So a box2d-implicit step is taken again from the same
    // state without the springs that pulled (the law's clamp, as an
    // implicit contact's complementarity drops the row), their friction
    // with them: the bodies' state is float, put back exactly.  And the
    // friction is the law's mu(vt) at the step's start times the spring's
    // N over the step, which the step itself gives: the step is taken again
    // with the friction of the last one's N until the two agree to
    // FRICTION_TOL of the friction (float's resolution of an impulse, with
    // a margin), at most MAX_PASSES times.
    struct Saved {
        b2Vec2 p, v;
        float a, w;
    };
    void save(Saved s[2]) const
    {
        for (int i = 0; i < 2; ++i)
            s[i] = {leg[i]->GetPosition(), leg[i]->GetLinearVelocity(), leg[i]->GetAngle(),
                    leg[i]->GetAngularVelocity()};
    }
    void restore(const Saved s[2])
    {
        for (int i = 0; i < 2; ++i) {
            leg[i]->SetTransform(s[i].p, s[i].a);
            leg[i]->SetLinearVelocity(s[i].v);
            leg[i]->SetAngularVelocity(s[i].w);
        }
    }
    static constexpr double FRICTION_TOL = 1e-5;
    static constexpr int MAX_PASSES = 12;
    // One box2d-implicit step of h (springs() made them), taken again as
    // above; N[i] is spring i's read-back normal force [N] (0: none).
    void stepImplicit(double h, double N[2])
    {
        Saved s[2];
        save(s);
        for (int pass = 1;; ++pass) {
            for (int i = 0; i < 2; ++i)
                if (spring[i]) leg[i]->ApplyForce(b2Vec2((float)friction[i], 0.0f), spring[i]->GetAnchorB(), false);
            world->Step((float)h, vel_iters, pos_iters);
            passes++;
            bool again = false;
            for (int i = 0; i < 2; ++i) {
                N[i] = 0;
                if (!spring[i]) continue;
                N[i] = spring[i]->GetReactionForce((float)(1.0 / h)).y;
                if (!(N[i] > 0)) {
                    world->DestroyJoint(spring[i]);
                    spring[i] = nullptr;
                    friction[i] = 0;
                    pulls++;
                    again = true;
                } else if (std::fabs(mu[i] * N[i] - friction[i]) > FRICTION_TOL * std::fabs(mu[i] * N[i]) &&
                           pass < MAX_PASSES) {
                    friction[i] = mu[i] * N[i];
                    again = true;
                }
            }
            if (!again) return;
            restore(s);
        }
    }

    // Each foot's geometry now, with no force (the core's, from the state).
    void geometry(wb_foot_force out[2]) const
    {
        double q[4], qd[4];
        paper(q, qd);
        wb_feet_contact_at(&d, q, qd, out);
    }

    // The world's origin moved to within 1/8 m of leg 1's centre of mass,
    // by a multiple of 1/64 m (exact: see the top of this file).
    void follow()
    {
        const b2Vec2 c = leg[0]->GetPosition();
        if (std::fabs(c.x) <= 0.125f && std::fabs(c.y) <= 0.125f) return;
        const b2Vec2 s(std::round(c.x * 64.0f) / 64.0f, std::round(c.y * 64.0f) / 64.0f);
        world->ShiftOrigin(s);
        origin[0] += s.x;
        origin[1] += s.y;
    }

    int footOf(const b2Fixture *f) const
    {
        return f == foot[0] ? 0 : f == foot[1] ? 1 : -1;
    }
};

void FootListener::PreSolve(b2Contact *contact, const b2Manifold *old)
{
    (void)old;
    int i = E->footOf(contact->GetFixtureA());
    if (i < 0) i = E->footOf(contact->GetFixtureB());
    contact->SetEnabled(i >= 0 && E->loaded[i]);
}

// The impulse P = sum_k (normal_k n + tangent_k t) the solver applied to
// fixture B (and -P to A), t = cross(n, 1) as b2ContactSolver's tangent.
void FootListener::PostSolve(b2Contact *contact, const b2ContactImpulse *impulse)
{
    double sign = 1;
    int i = E->footOf(contact->GetFixtureB());
    if (i < 0) {
        i = E->footOf(contact->GetFixtureA());
        sign = -1;
    }
    if (i < 0) return;
    b2WorldManifold wm;
    contact->GetWorldManifold(&wm);
    const b2Vec2 n = wm.normal, t = b2Cross(n, 1.0f);
    for (int k = 0; k < impulse->count; ++k) {
        const double pn = impulse->normalImpulses[k], pt = impulse->tangentImpulses[k];
        const double Px = sign * (pn * n.x + pt * t.x), Py = sign * (pn * n.y + pt * t.y);
        E->impulse[i][0] += Px;
        E->impulse[i][1] += Py;
        E->moment[i][0] += Py * (E->origin[0] + wm.points[k].x);
        E->moment[i][1] += Py * (E->origin[1] + wm.points[k].y);
        E->points[i] += pn > 0;
    }
}

enum { P_DT, P_VEL_ITERS, P_POS_ITERS, NPARAMS_FORCED };
enum { P_LIFTOFF = NPARAMS_FORCED, NPARAMS_RIGID };
enum { P_FLOOR = NPARAMS_FORCED, NPARAMS_IMPLICIT };

#define BOX2D_DT_PARAM(DEF, HI, HELP)                                                                         \
    {.name = "dt", .unit = "s", .type = WB_PARAM_REAL, .def = DEF, .lo = 1e-7, .hi = HI, .choices = nullptr,  \
     .help = HELP, .flags = 0, .fit_lo = 0, .fit_hi = 0}
#define BOX2D_ITERS_PARAM(NAME, DEF, HELP)                                                                    \
    {.name = NAME, .unit = "-", .type = WB_PARAM_INT, .def = DEF, .lo = 1, .hi = 10000, .choices = nullptr,   \
     .help = HELP, .flags = 0, .fit_lo = 0, .fit_hi = 0}

const wb_param_def forced_params[NPARAMS_FORCED] = {
    BOX2D_DT_PARAM(WB_BOX2D_FORCED_DT, 0.05, "fixed time step (b2World::Step's timeStep)"),
    BOX2D_ITERS_PARAM("velocity_iterations", WB_BOX2D_FORCED_VEL_ITERS,
                      "b2World::Step's velocityIterations (Box2D's manual: 8; only the hip joint is solved)"),
    BOX2D_ITERS_PARAM("position_iterations", WB_BOX2D_FORCED_POS_ITERS,
                      "b2World::Step's positionIterations (Box2D's manual: 3)")};
const wb_param_def implicit_params[NPARAMS_IMPLICIT] = {
    forced_params[0], forced_params[1], forced_params[2],
    {.name = "delta_floor", .unit = "m", .type = WB_PARAM_REAL, .def = WB_NATIVE_DELTA_FLOOR, .lo = 0, .hi = 1e-3,
     .choices = nullptr, .help = "the spring's stiffness evaluated at no less than this depth (adapter.h's onset floor)",
     .flags = 0, .fit_lo = 0, .fit_hi = 0}};
const wb_param_def rigid_params[NPARAMS_RIGID] = {
    BOX2D_DT_PARAM(WB_BOX2D_RIGID_DT, 0.5,
                   "fixed time step (b2World::Step's timeStep; the RL walkers' 1/50 s: Gymnasium's FPS = 50)"),
    BOX2D_ITERS_PARAM("velocity_iterations", WB_BOX2D_RIGID_VEL_ITERS,
                      "b2World::Step's velocityIterations (Gymnasium's BipedalWalker: 6 x 30)"),
    BOX2D_ITERS_PARAM("position_iterations", WB_BOX2D_RIGID_POS_ITERS,
                      "b2World::Step's positionIterations (Gymnasium's BipedalWalker: 2 x 30)"),
    {.name = "liftoff", .unit = "m", .type = WB_PARAM_REAL, .def = WB_BOX2D_LIFTOFF, .lo = 0, .hi = 0.01,
     .choices = nullptr,
     .help = "Box2D's ground (the skin where its contact begins) this far below Y = 0 (lift-off threshold)",
     .flags = 0, .fit_lo = 0, .fit_hi = 0}};

// ---- the world -------------------------------------------------------------------

// A leg's body at the description's initial state, its mass its own.
b2Body *make_leg(b2World &w, const wb_desc &built, int i)
{
    wb_body_state s;
    wb_leg_initial_body(&built, i, &s);
    b2BodyDef bd;
    bd.type = b2_dynamicBody;
    bd.position.Set((float)s.com[0], (float)s.com[1]);
    bd.angle = (float)s.theta;
    bd.linearVelocity.Set((float)s.v[0], (float)s.v[1]);
    bd.angularVelocity = (float)s.omega;
    bd.allowSleep = false;
    return w.CreateBody(&bd);
}

// The body's mass, centre and inertia: set after its fixtures (a fixture of
// density 0 adds none; SetMassData replaces what they gave).
void set_mass(b2Body *b, const wb_leg &L)
{
    b2MassData m;
    m.mass = (float)L.m;
    m.center.SetZero();
    m.I = (float)L.J;
    b->SetMassData(&m);
}

void build(Engine &E)
{
    const wb_desc &d = E.d;
    E.world = std::make_unique<b2World>(b2Vec2((float)(d.g * std::sin(d.gamma)), (float)(-d.g * std::cos(d.gamma))));
    E.world->SetAllowSleeping(false);
    for (int i = 0; i < 2; ++i) E.leg[i] = make_leg(*E.world, E.built, i);
    if (E.mode == WB_MODE_IMPLICIT) {
        b2BodyDef ad;
        E.anchor = E.world->CreateBody(&ad);
    }
    if (E.mode == WB_MODE_DEFAULT) {
        // the feet: a circle of radius r, l - r below the hip (l - r - c
        // below the centre of mass), friction mud, restitution 0
        for (int i = 0; i < 2; ++i) {
            const wb_leg &L = E.built.leg[i];
            b2CircleShape c;
            c.m_radius = (float)L.r;
            c.m_p.Set(0.0f, (float)(L.c - (L.l - L.r)));
            b2FixtureDef fd;
            fd.shape = &c;
            fd.density = 0.0f;
            fd.friction = (float)d.contact.mud;
            fd.restitution = 0.0f;
            E.foot[i] = E.leg[i]->CreateFixture(&fd);
        }
        // the ground: a static box whose skin (b2_polygonRadius outside
        // it, where Box2D's contact begins) lies `liftoff` below Y = 0
        b2BodyDef gd;
        b2Body *ground = E.world->CreateBody(&gd);
        const float half = 1e4f, depth = 1.0f, top = (float)(-E.liftoff - b2_polygonRadius);
        b2PolygonShape box;
        box.SetAsBox(half, depth / 2, b2Vec2(0.0f, top - depth / 2), 0.0f);
        b2FixtureDef fd;
        fd.shape = &box;
        fd.friction = (float)d.contact.mud;
        fd.restitution = 0.0f;
        ground->CreateFixture(&fd);
        E.listener = std::make_unique<FootListener>(&E);
        E.world->SetContactListener(E.listener.get());
    }
    for (int i = 0; i < 2; ++i) set_mass(E.leg[i], E.built.leg[i]);
    b2RevoluteJointDef jd;
    const double q[4] = {d.init.x0, d.init.y0, d.init.theta1, d.init.theta2};
    jd.Initialize(E.leg[0], E.leg[1], b2Vec2((float)q[WB_X0], (float)q[WB_Y0]));
    jd.collideConnected = false;
    E.world->CreateJoint(&jd);
}

// Which feet the role machine loads at the initial state (the listener
// reads them in the first step).
void load_initial_roles(Engine &E)
{
    wb_roles r;
    const double q0[4] = {E.d.init.x0, E.d.init.y0, E.d.init.theta1, E.d.init.theta2};
    wb_roles_init(&r, &E.d, q0);
    for (int i = 0; i < 2; ++i) E.loaded[i] = E.d.contact.enabled && wb_roles_loaded(&r, i);
}

bool finite_state(const double q[4], const double qd[4])
{
    for (int k = 0; k < 4; ++k)
        if (!std::isfinite(q[k]) || !std::isfinite(qd[k])) return false;
    return true;
}

// ---- the hooks -------------------------------------------------------------------

int box2d_create(const wb_engine_ops *self, const wb_desc *d, const wb_params *p, void **content, wb_error *err)
{
    const bool rigid = self->mode == WB_MODE_DEFAULT;
    for (int i = 0; i < 2; ++i)
        if (!(d->leg[i].J > 0))
            return wb_fail(err, WB_ERR_INPUT, "%s: leg %d has J = 0; a Box2D body needs J > 0", self->name, i + 1);
    if (rigid) {
        if (d->foot.shape != WB_FOOT_SPHERE)
            return wb_fail(err, WB_ERR_INPUT, "%s: built for the paper's round foot only ([foot] shape = sphere)",
                           self->name);
        for (int i = 0; i < 2; ++i)
            if (!(d->leg[i].r > 0))
                return wb_fail(err, WB_ERR_INPUT, "%s: a point foot (r = 0) has no circle to collide", self->name);
    }
    const double q[4] = {d->init.x0, d->init.y0, d->init.theta1, d->init.theta2},
                 qd[4] = {d->init.vx0, d->init.vy0, d->init.omega1, d->init.omega2};
    if (!finite_state(q, qd))
        return wb_fail(err, WB_ERR_INPUT, "%s: the initial state is not finite", self->name);
    return wb::guarded(self->name, self->library, err, [&] {
        auto E = std::make_unique<Engine>();
        E->d = *d;
        E->built = *d;
        wb_leg_merged(&d->leg[0], d->M, &E->built.leg[0].m, &E->built.leg[0].c, &E->built.leg[0].J);
        E->built.M = 0;
        E->ops = self;
        E->mode = self->mode;
        E->name = self->name;
        E->library = self->library;
        E->dt = p->v[P_DT];
        E->vel_iters = (int)p->v[P_VEL_ITERS];
        E->pos_iters = (int)p->v[P_POS_ITERS];
        if (rigid) E->liftoff = p->v[P_LIFTOFF];
        if (self->mode == WB_MODE_IMPLICIT) E->delta_floor = p->v[P_FLOOR];
        build(*E);
        E->follow();
        load_initial_roles(*E);
        *content = E.release();
        return WB_OK;
    });
}

int box2d_advance(void *content, const wb_roles *roles, double t_stop, wb_located *ev, wb_error *err)
{
    (void)ev; // the run loop finds the crossings
    Engine *E = static_cast<Engine *>(content);
    return E->guarded(err, [&] {
        E->faulted(WB_CALL_ADVANCE);
        E->checkFinite("before b2World::Step");
        E->follow();
        // dt, or the rest to t_stop when that is shorter -- or longer by no
        // more than rounding (no sliver of a step left for the next)
        const double h = t_stop - E->t <= E->dt * (1 + 1e-9) ? t_stop - E->t : E->dt;
        if (E->mode == WB_MODE_FORCED) {
            E->applyLaw(roles);
        } else if (E->mode == WB_MODE_IMPLICIT) {
            E->springs(roles);
        } else {
            for (int i = 0; i < 2; ++i) {
                E->loaded[i] = E->d.contact.enabled && wb_roles_loaded(roles, i);
                E->impulse[i][0] = E->impulse[i][1] = E->moment[i][0] = E->moment[i][1] = 0;
                E->points[i] = 0;
            }
            E->geometry(E->applied);
        }
        double N[2] = {0, 0};
        if (E->mode == WB_MODE_IMPLICIT)
            E->stepImplicit(h, N);
        else
            E->world->Step((float)h, E->vel_iters, E->pos_iters); // clears the applied forces after it
        E->checkFinite("after b2World::Step");
        if (E->mode == WB_MODE_IMPLICIT) {
            // the springs' forces over the step (Box2D's joint feedback),
            // with the geometry of the step's end
            E->geometry(E->applied);
            for (int i = 0; i < 2; ++i) {
                if (!E->spring[i]) continue;
                wb_foot_force &a = E->applied[i];
                a.N = N[i];
                a.f = E->friction[i];
                a.contacts = 1;
            }
        }
        if (E->mode == WB_MODE_DEFAULT)
            for (int i = 0; i < 2; ++i) {
                wb_foot_force &a = E->applied[i];
                a.f = E->impulse[i][0] / h;
                a.N = E->impulse[i][1] / h;
                a.contacts = E->points[i];
                E->contacts_max = std::max(E->contacts_max, a.contacts);
                if (E->impulse[i][1] > 0) {
                    a.cop[0] = E->moment[i][0] / E->impulse[i][1];
                    a.cop[1] = E->moment[i][1] / E->impulse[i][1];
                }
            }
        E->t += h;
        E->steps++;
        return WB_OK;
    });
}

int box2d_state(const void *content, double *t, double q[4], double qd[4], wb_error *err)
{
    const Engine *E = static_cast<const Engine *>(content);
    return E->guarded(err, [&] {
        E->faulted(WB_CALL_STATE);
        E->checkFinite("reading the state");
        *t = E->t;
        E->paper(q, qd);
        return WB_OK;
    });
}

// box2d-forced: the law at the state now, the force the next step applies;
// box2d-rigid: what Box2D's contacts applied over the last step.
int box2d_forces(const void *content, const wb_roles *roles, wb_foot_force out[2], wb_error *err)
{
    (void)roles; // the feet it does not load: cleared by the caller (engine.h)
    const Engine *E = static_cast<const Engine *>(content);
    return E->guarded(err, [&] {
        E->faulted(WB_CALL_FORCES);
        E->checkFinite("reading the forces");
        if (E->mode != WB_MODE_FORCED && E->steps > 0) {
            for (int i = 0; i < 2; ++i) out[i] = E->applied[i];
            return WB_OK;
        }
        double q[4], qd[4];
        E->paper(q, qd);
        wb_law_at_feet(&E->d, q, qd, out);
        return WB_OK;
    });
}

// box2d-rigid before its first step: the geometry, no force (a rigid
// contact has none before its solver runs).
int box2d_forces_at_start(const void *content, const wb_roles *roles, wb_foot_force out[2], wb_error *err)
{
    (void)roles;
    const Engine *E = static_cast<const Engine *>(content);
    return E->guarded(err, [&] {
        E->faulted(WB_CALL_FORCES);
        E->checkFinite("reading the forces");
        E->geometry(out);
        return WB_OK;
    });
}

void box2d_destroy(void *content)
{
    delete static_cast<Engine *>(content);
}

int box2d_stats(const void *content, wb_stat *out, int max)
{
    const Engine *E = static_cast<const Engine *>(content);
    const wb_stat all[] = {{"dt_s", E->dt},
                           {"steps", (double)E->steps},
                           {"velocity_iterations", (double)E->vel_iters},
                           {"position_iterations", (double)E->pos_iters},
                           {"box2d_steps_per_step", E->steps ? (double)E->passes / (double)E->steps : 0.0},
                           {"springs_dropped", (double)E->pulls},
                           {"contacts_per_foot_max", (double)E->contacts_max}};
    return wb_stats_copy(all, (int)(sizeof all / sizeof all[0]), out, max);
}

// Exactly 0 by construction: Box2D's world is the plane itself, its bodies
// have no out-of-plane coordinate to leave it by (no planar constraint is
// needed, none is made).
double box2d_planarity(const void *content)
{
    (void)content;
    return 0.0;
}

int box2d_set_state(void *content, const double q[4], const double qd[4], wb_error *err)
{
    Engine *E = static_cast<Engine *>(content);
    if (!finite_state(q, qd)) return wb_fail(err, WB_ERR_INPUT, "%s: the state to set is not finite", E->name);
    return E->guarded(err, [&] {
        E->place(q, qd);
        return WB_OK;
    });
}


} // namespace

extern "C" {

// Both modes' tables: the same hooks, one create reading the mode.
// Designated initializers, in declaration order (C++).
#define BOX2D_ENGINE(var, NAME, MODE, FLAGS, PARAMS, AT_START, SUMMARY)                                          \
    const wb_engine_ops var = {.name = NAME, .summary = SUMMARY, .mode = MODE, .library = "Box2D",               \
                               .version = WB_BOX2D_VERSION, .flags = WB_ENGINE_SINGLE_PRECISION | (FLAGS),       \
                               .from_file = 0, .code_twin = nullptr, .twin_tol = 0, .variant = 0,                \
                               .params = PARAMS, .nparams = (int)(sizeof PARAMS / sizeof PARAMS[0]),             \
                               .create = box2d_create, .advance = box2d_advance, .state = box2d_state,           \
                               .forces = box2d_forces, .destroy = box2d_destroy, .forces_at_start = AT_START,    \
                               .stats = box2d_stats, .planarity = box2d_planarity, .native_constants = nullptr,  \
                               .mass_matrix = nullptr, .set_state = box2d_set_state, .snippets = nullptr,        \
                               .snippet_read = nullptr, .model_file = nullptr, .fault = wb::record_fault<Engine>,             \
                               .sens_start = nullptr, .sens = nullptr}

BOX2D_ENGINE(wb_engine_box2d_forced, "box2d-forced", WB_MODE_FORCED, 0u, forced_params, nullptr,
             "two bodies and a b2RevoluteJoint in Box2D's plane, the law by b2Body::ApplyForce before each step");
BOX2D_ENGINE(wb_engine_box2d_implicit, "box2d-implicit", WB_MODE_IMPLICIT, WB_ENGINE_NATIVE_FORCE, implicit_params,
             nullptr,
             "the law's spring-damper at each foot as a soft b2DistanceJoint (solved implicitly), its friction a "
             "force");
BOX2D_ENGINE(wb_engine_box2d_rigid, "box2d-rigid", WB_MODE_DEFAULT, WB_ENGINE_NATIVE_FORCE, rigid_params,
             box2d_forces_at_start,
             "Box2D's rigid contact as the RL walkers get it (50 Hz, 180/60 iterations, friction mud), feet "
             "switched by PreSolve");

} // extern "C"
