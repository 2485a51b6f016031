// walkbench — the walker in Simbody 3.7 (Debian 12's libsimbody-dev).
//
// C++ behind the core's C engine interface (extern "C"), like the Bullet
// adapter: every hook runs its Simbody calls through wb::guarded()
// (engines/cxx_guard.hpp), so an exception is the engine's error with
// Simbody's message, and no other file sees a Simbody type.
//
// The walker is exactly the paper's four degrees of freedom: leg 1 on a
// MobilizedBody::Planar from Ground (its coordinates the angle theta1 and
// the hip's x0, y0: its body frame's origin is the hip, its -Y axis the
// leg), leg 2 on a MobilizedBody::Pin about Z at the hip (its coordinate
// theta2 - theta1), a hip point mass (model.M) on leg 1's body at its
// origin, and Force::UniformGravity along the tilted vector of
// docs/model.md §1.  The conformance suite's "mass matrix" holds
// Simbody's mass matrix (the mass_matrix hook), mapped to the paper's
// coordinates, equal to wb_walker_mass_matrix.
//
// Two modes, one create (the mode is its table's):
//
//   simbody-forced   a Force::Custom per foot: the core's geometry and law
//       at the foot's lowest point D, (f, N) applied there to the leg.
//   simbody-native   a HuntCrossleyForce per foot, each with its own
//       contact set (the foot's sphere and the ground, a HalfSpace): Simbody
//       3.7's HuntCrossleyForceImpl::calcForce returns from its whole loop
//       at the first contact of a set whose force is <= 0, which would drop
//       the other foot's contact if both were in one set.  Its force for a
//       sphere of radius R on a half-space is
//         N = (4/3) sqrt(R) E x^3/2 (1 + 1.5 c_s xdot)
//       with the surfaces' parameters combined as k_i = E_i^(2/3),
//       k = k1 k2 / (k1 + k2), E = k^3/2, and c_s the dissipations
//       weighted by compliance: so E = 3 k_paper / (4 sqrt(r)) and
//       c_s = 2 c / (3 k_paper) give the paper's law exactly, and both
//       surfaces get the same c_s.  Simbody puts the contact point between
//       the surfaces in proportion to their compliance: the foot is made
//       WB_SIMBODY_FOOT_STIFFNESS_RATIO times stiffer than the ground (and
//       the ground correspondingly stiffer, so that k is the law's), which
//       puts it at the foot's lowest point to delta / (1 + ratio).  Its
//       friction is Hollars' curve (transition velocity vs, viscous 0):
//       [contact] friction = hollars runs the same law in the reference.
//
// Roles: a foot's force element is enabled while the foot is loaded
// (roles.h) and disabled otherwise, with Force::enable/disable on the
// integrator's advanced state; that is an Instance-stage change, so the
// state is realized again and the integrator reinitialized (without the
// realization its next step throws StageTooLow).  The law acts on loaded
// feet only, which changes only where its force is zero on both sides, so
// this costs the integrator its history and nothing else.
//
// Integrator: CPodes (BDF, Newton, dense finite-difference Jacobian), one
// internal step per advance, accuracy a parameter (CPodes's relative
// tolerance; Simbody sets its absolute tolerance to a tenth of it), the
// largest step a parameter as in the reference.  Events: the registered
// tables let the run loop detect the core's guards' crossings between
// CPodes's steps and interpolate them linearly.  A table with
// WB_ENGINE_LOCATES_EVENTS (not registered: the test
// simbody_events_located_vs_interpolated builds one from each registered
// table) makes the guards Simbody event triggers instead
// (TriggeredEventHandler witnesses), so that CPodes's root-finding stops at
// every crossing and advance reports it: exact to CPodes's root tolerance,
// but 1.6 times the cost, since CPodes realizes the whole dynamics for every
// evaluation of its root functions, at every step; the interpolation's
// error, of order h^2 |qdd| / 8 for the step h that straddles a heel strike
// (3e-5 s on average at the default accuracy: the stance foot's stiff
// contact keeps the steps short), is below the integrator's own at every
// accuracy measured (docs/engines.md).
//
// The fault hook (for the conformance suite) makes Simbody itself fail:
// CPodes on a NaN in the state it integrates (advance), Simbody's stage
// check, StageTooLow, on a query of a state realized below the stage it
// needs (state, forces).

#include "simbody_engine.h"

// GCC 12 at -O2 with the sanitizers' instrumentation sees SimTK's Rotation
// (a Mat33 viewed as rows) read "partly outside" itself in Row<3>::operator[]
// (Row.h:450) where it inlines into build(): a false positive in Simbody's
// headers (the Release build does not warn), silenced there only.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Warray-bounds"
#include <Simbody.h>
#pragma GCC diagnostic pop

#include <cmath>
#include <limits>
#include <memory>

#include "cxx_guard.hpp"
#include "walkbench/adapter.h"
#include "walkbench/geometry.h"
#include "walkbench/law.h"
#include "walkbench/roles.h"
#include "walkbench/walker.h"

#ifndef WB_SIMBODY_VERSION
#define WB_SIMBODY_VERSION "3.7"
#endif

namespace {

constexpr const char *LIBRARY = "Simbody"; // the tables' library, in every message

struct Engine;

// The core's law at one foot, as a Simbody force element.
class FootLaw : public SimTK::Force::Custom::Implementation {
public:
    FootLaw(const Engine *e, int leg) : E(e), i(leg) {}
    void calcForce(const SimTK::State &s, SimTK::Vector_<SimTK::SpatialVec> &bodyForces,
                   SimTK::Vector_<SimTK::Vec3> &particleForces, SimTK::Vector &mobilityForces) const override;
    SimTK::Real calcPotentialEnergy(const SimTK::State &) const override { return 0; }

private:
    const Engine *E;
    int i;
};

// One of the core's guard functions (roles.h) as a Simbody event witness.
// Its handler does nothing: the run loop's role machine handles every
// crossing, between advances.
class GuardTrigger : public SimTK::TriggeredEventHandler {
public:
    GuardTrigger(const Engine *e, int guard) : SimTK::TriggeredEventHandler(SimTK::Stage::Position), E(e), k(guard)
    {
        getTriggerInfo().setTriggerOnRisingSignTransition(true).setTriggerOnFallingSignTransition(true);
    }
    SimTK::Real getValue(const SimTK::State &s) const override;
    void handleEvent(SimTK::State &, SimTK::Real, bool &) const override {}

private:
    const Engine *E;
    int k;
};

unsigned call_bit(wb_engine_call call)
{
    return 1u << static_cast<unsigned>(call);
}

struct Engine {
    wb_desc d{};                 // the description, copied
    const char *name = "";       // the mode's (its table's)
    wb_engine_mode mode = WB_MODE_FORCED;
    bool locate = false;         // WB_ENGINE_LOCATES_EVENTS: the guards are event triggers
    wb_roles roles{};            // the roles of the last advance (the triggers read them), first d's
    unsigned fault = 0;          // the fault hook's calls (call_bit) that make Simbody fail

    // in order of construction; destroyed in reverse (integrator first)
    std::unique_ptr<SimTK::MultibodySystem> system;
    std::unique_ptr<SimTK::SimbodyMatterSubsystem> matter;
    std::unique_ptr<SimTK::GeneralForceSubsystem> forces;
    std::unique_ptr<SimTK::GeneralContactSubsystem> contacts;
    SimTK::MobilizedBody::Planar leg1;
    SimTK::MobilizedBody::Pin leg2;
    SimTK::Force foot[2];
    SimTK::ContactSetIndex set[2];
    double ksurf[2][2] = {{0, 0}, {0, 0}}; // Simbody's stiffness parameter of each set's surfaces
    std::unique_ptr<SimTK::CPodesIntegrator> integ;

    bool enabled[2] = {true, true};
    int side[WB_NGUARDS] = {0};
    long reinits = 0, located = 0;

    const SimTK::MobilizedBody &body(int i) const
    {
        return i == 0 ? static_cast<const SimTK::MobilizedBody &>(leg1) : leg2;
    }

    // The paper's q and qd of a Simbody state (realized to Position, or
    // Velocity for qd).
    void paper(const SimTK::State &s, double q[4], double qd[4]) const
    {
        q[WB_X0] = leg1.getOneQ(s, 1);
        q[WB_Y0] = leg1.getOneQ(s, 2);
        q[WB_TH1] = leg1.getOneQ(s, 0);
        q[WB_TH2] = q[WB_TH1] + leg2.getOneQ(s, 0);
        if (!qd) return;
        qd[WB_X0] = leg1.getOneU(s, 1);
        qd[WB_Y0] = leg1.getOneU(s, 2);
        qd[WB_TH1] = leg1.getOneU(s, 0);
        qd[WB_TH2] = qd[WB_TH1] + leg2.getOneU(s, 0);
    }

    void setPaper(SimTK::State &s, const double q[4], const double qd[4]) const
    {
        leg1.setOneQ(s, 0, q[WB_TH1]);
        leg1.setOneQ(s, 1, q[WB_X0]);
        leg1.setOneQ(s, 2, q[WB_Y0]);
        leg2.setOneQ(s, 0, q[WB_TH2] - q[WB_TH1]);
        leg1.setOneU(s, 0, qd[WB_TH1]);
        leg1.setOneU(s, 1, qd[WB_X0]);
        leg1.setOneU(s, 2, qd[WB_Y0]);
        leg2.setOneU(s, 0, qd[WB_TH2] - qd[WB_TH1]);
    }

    // Whether foot i's force element should act for roles r.
    bool wanted(const wb_roles *r, int i) const { return d.contact.enabled && wb_roles_loaded(r, i); }

    // What simbody-native's Hunt-Crossley element of foot i applies in
    // state s (realized to Dynamics, the element enabled there when on),
    // and the contact Simbody saw.
    void native(int i, const SimTK::State &s, bool on, wb_foot_force &ff) const
    {
        double q[4], qd[4];
        paper(s, q, qd);
        wb_ground_contact gc;
        wb_foot_contact_at(&d, i, q, qd, &gc, &ff); // the geometry out of the ground
        if (!on) return;
        SimTK::Vector_<SimTK::SpatialVec> bf;
        SimTK::Vector_<SimTK::Vec3> pf;
        SimTK::Vector mf;
        foot[i].calcForceContribution(s, bf, pf, mf);
        const SimTK::Vec3 F = bf[body(i).getMobilizedBodyIndex()][1];
        ff.N = F[1];
        ff.f = F[0];
        const SimTK::Array_<SimTK::Contact> &cs = contacts->getContacts(s, set[i]);
        for (const SimTK::Contact &c : cs) {
            if (!SimTK::PointContact::isInstance(c)) continue;
            const SimTK::PointContact &pc = static_cast<const SimTK::PointContact &>(c);
            // Simbody's contact point (HuntCrossleyForceImpl::calcForce)
            const double k1 = ksurf[i][pc.getSurface1()], k2 = ksurf[i][pc.getSurface2()];
            const double s1 = k2 / (k1 + k2), depth = pc.getDepth();
            const SimTK::Vec3 at = pc.getLocation() + (depth * (0.5 - s1)) * pc.getNormal();
            const SimTK::Vec3 v = body(i).findStationVelocityInGround(s, body(i).findStationAtGroundPoint(s, at));
            ff.delta = depth;
            ff.delta_dot = -v[1];
            ff.vt = v[0];
            ff.cop[0] = at[0];
            ff.cop[1] = at[1];
        }
        ff.contacts = ff.N > 0;
    }

    // simbody-native's contact at both feet in state s, its elements on
    // as `on` says (and as s has them).
    void nativeForces(const SimTK::State &s, const bool on[2], wb_foot_force out[2]) const
    {
        system->realize(s, SimTK::Stage::Dynamics);
        for (int i = 0; i < 2; ++i) native(i, s, on[i], out[i]);
    }

    void guards(const SimTK::State &s, double g[WB_NGUARDS]) const
    {
        double q[4];
        paper(s, q, nullptr);
        wb_guards(&d, &roles, s.getTime(), q, g);
    }

    // The fault hook's failure in state() and forces(), when `call` is
    // faulted: Simbody's own stage check.  A copy of the state with its
    // positions and everything above them invalidated (its stage Instance)
    // is asked for the rigid-body forces, which need Stage::Dynamics:
    // Simbody throws SimTK::Exception::StageTooLow ("Expected stage to be
    // at least Dynamics in getCacheEntry but current stage was Instance").
    void failIfFaulted(wb_engine_call call, const SimTK::State &s) const
    {
        if (!(fault & call_bit(call))) return;
        SimTK::State stale = s;
        stale.invalidateAll(SimTK::Stage::Position);
        (void)system->getRigidBodyForces(stale, SimTK::Stage::Dynamics);
    }

    // Each foot's force element on while it is loaded; after a change the
    // state is realized again and the integrator restarted.  A faulted
    // advance puts a NaN into the state CPodes integrates: CPodes then
    // fails (its repeated recoverable errors), and Simbody throws.
    void sync(const wb_roles *r)
    {
        bool changed = false;
        for (int i = 0; i < 2; ++i) {
            const bool want = wanted(r, i);
            if (want == enabled[i]) continue;
            SimTK::State &s = integ->updAdvancedState();
            if (want)
                foot[i].enable(s);
            else
                foot[i].disable(s);
            enabled[i] = want;
            changed = true;
        }
        if (fault & call_bit(WB_CALL_ADVANCE)) {
            leg1.setOneU(integ->updAdvancedState(), 1, std::numeric_limits<double>::quiet_NaN());
            changed = true;
        }
        if (!changed) return;
        system->realize(integ->getAdvancedState(), SimTK::Stage::Acceleration);
        integ->reinitialize(SimTK::Stage::Instance, false);
        reinits++;
    }
};

void FootLaw::calcForce(const SimTK::State &s, SimTK::Vector_<SimTK::SpatialVec> &bodyForces,
                        SimTK::Vector_<SimTK::Vec3> &, SimTK::Vector &) const
{
    double q[4], qd[4];
    E->paper(s, q, qd);
    wb_ground_contact gc;
    wb_foot_force ff;
    if (!wb_law_at_state(&E->d, i, q, qd, &gc, &ff) || !(ff.N > 0)) return;
    const double F[2] = {ff.N * gc.normal[0] + ff.f, ff.N * gc.normal[1]};
    // D in leg i's body frame (origin the hip, rotated by theta_i)
    const double th = q[WB_TH1 + i], c = std::cos(th), sn = std::sin(th);
    const double rx = gc.point[0] - q[WB_X0], ry = gc.point[1] - q[WB_Y0];
    const SimTK::Vec3 station(c * rx + sn * ry, -sn * rx + c * ry, 0);
    E->body(i).applyForceToBodyPoint(s, station, SimTK::Vec3(F[0], F[1], 0), bodyForces);
}

SimTK::Real GuardTrigger::getValue(const SimTK::State &s) const
{
    double g[WB_NGUARDS];
    E->guards(s, g);
    return g[k];
}

// A leg's mass properties about its body origin, the hip: the leg's mass
// at its centre of mass c below the hip with inertia J about it (about all
// three axes; only Z matters), plus a point mass at the hip.
SimTK::MassProperties leg_mass(const wb_leg &L, double hip_mass)
{
    const double m = L.m + hip_mass;
    const SimTK::Inertia about_hip = SimTK::Inertia(L.J, L.J, L.J).shiftFromMassCenter(SimTK::Vec3(0, L.c, 0), L.m);
    return SimTK::MassProperties(m, SimTK::Vec3(0, -L.m * L.c / m, 0), about_hip);
}

void build(Engine &E, double accuracy, double max_step)
{
    const wb_desc *d = &E.d;
    E.system = std::make_unique<SimTK::MultibodySystem>();
    E.matter = std::make_unique<SimTK::SimbodyMatterSubsystem>(*E.system);
    E.forces = std::make_unique<SimTK::GeneralForceSubsystem>(*E.system);
    if (E.mode == WB_MODE_NATIVE) E.contacts = std::make_unique<SimTK::GeneralContactSubsystem>(*E.system);
    SimTK::Force::UniformGravity(*E.forces, *E.matter,
                                 SimTK::Vec3(d->g * std::sin(d->gamma), -d->g * std::cos(d->gamma), 0));
    SimTK::Body::Rigid b1(leg_mass(d->leg[0], d->M)), b2(leg_mass(d->leg[1], 0.0));
    E.leg1 = SimTK::MobilizedBody::Planar(E.matter->Ground(), SimTK::Transform(), b1, SimTK::Transform());
    E.leg2 = SimTK::MobilizedBody::Pin(E.leg1, SimTK::Transform(), b2, SimTK::Transform());
    for (int i = 0; i < 2; ++i) {
        if (E.mode == WB_MODE_FORCED) {
            E.foot[i] = SimTK::Force::Custom(*E.forces, new FootLaw(&E, i));
            continue;
        }
        const wb_leg &L = d->leg[i];
        const wb_contact &c = d->contact;
        E.set[i] = E.contacts->createContactSet();
        // surface 0: the ground, Y < 0 (a HalfSpace fills x > 0 of its frame)
        E.contacts->addBody(E.set[i], E.matter->Ground(), SimTK::ContactGeometry::HalfSpace(),
                            SimTK::Transform(SimTK::Rotation(-SimTK::Pi / 2, SimTK::ZAxis), SimTK::Vec3(0)));
        // surface 1: the foot
        E.contacts->addBody(E.set[i], E.body(i), SimTK::ContactGeometry::Sphere(L.r),
                            SimTK::Transform(SimTK::Vec3(0, -(L.l - L.r), 0)));
        SimTK::HuntCrossleyForce hc(*E.forces, *E.contacts, E.set[i]);
        const double rho = WB_SIMBODY_FOOT_STIFFNESS_RATIO;
        const double k = std::pow(3.0 * c.k / (4.0 * std::sqrt(L.r)), 2.0 / 3.0); // the combined E^(2/3)
        const double Eg = std::pow(k * (1 + rho) / rho, 1.5), Ef = std::pow(k * (1 + rho), 1.5);
        const double cs = 2.0 * c.c / (3.0 * c.k);
        hc.setBodyParameters(SimTK::ContactSurfaceIndex(0), Eg, cs, c.mus, c.mud, 0.0);
        hc.setBodyParameters(SimTK::ContactSurfaceIndex(1), Ef, cs, c.mus, c.mud, 0.0);
        hc.setTransitionVelocity(c.vs);
        E.ksurf[i][0] = std::pow(Eg, 2.0 / 3.0); // as Simbody stores them
        E.ksurf[i][1] = std::pow(Ef, 2.0 / 3.0);
        E.foot[i] = hc;
    }
    if (E.locate)
        for (int k = 0; k < WB_NGUARDS; ++k) E.system->addEventHandler(new GuardTrigger(&E, k));
    E.system->realizeTopology();

    SimTK::State s = E.system->getDefaultState();
    const wb_initial &in = d->init;
    const double q[4] = {in.x0, in.y0, in.theta1, in.theta2}, qd[4] = {in.vx0, in.vy0, in.omega1, in.omega2};
    E.setPaper(s, q, qd);
    wb_roles_init(&E.roles, d, q);
    for (int i = 0; i < 2; ++i) {
        E.enabled[i] = E.wanted(&E.roles, i);
        if (!E.enabled[i]) E.foot[i].disable(s);
    }
    E.system->realize(s, SimTK::Stage::Acceleration);
    E.integ = std::make_unique<SimTK::CPodesIntegrator>(*E.system, SimTK::CPodes::BDF, SimTK::CPodes::Newton);
    E.integ->setAccuracy(accuracy);
    E.integ->setMaximumStepSize(max_step);
    E.integ->setReturnEveryInternalStep(true);
    E.integ->setAllowInterpolation(false); // land on t_stop exactly
    E.integ->initialize(s);
    double g[WB_NGUARDS];
    E.guards(E.integ->getState(), g);
    for (int k = 0; k < WB_NGUARDS; ++k) E.side[k] = (g[k] > 0) - (g[k] < 0);
}

// The parameters of both modes.  max_step from 1e-5 s, as the reference's:
// 1e5 steps per simulated second at most, a twentieth of the run loop's
// work budget (run.h).
enum { P_TOLERANCE, P_MAX_STEP, NPARAMS };
#define SIMBODY_PARAMS(TOL)                                                                                     \
    {{.name = "tolerance", .unit = "-", .type = WB_PARAM_REAL, .def = TOL, .lo = 1e-14, .hi = 0.1,                 \
      .choices = nullptr, .help = "CPodes's accuracy: its relative tolerance, a tenth of it absolute", .flags = 0, .fit_lo = 0, .fit_hi = 0},          \
     {.name = "max_step", .unit = "s", .type = WB_PARAM_REAL, .def = 0.01, .lo = 1e-5, .hi = 1.0,                 \
      .choices = nullptr, .help = "largest step; below the shortest time a swing foot is out of the ground", .flags = 0, .fit_lo = 0, .fit_hi = 0}}
const wb_param_def forced_params[NPARAMS] = SIMBODY_PARAMS(WB_SIMBODY_FORCED_TOLERANCE);
const wb_param_def native_params[NPARAMS] = SIMBODY_PARAMS(WB_SIMBODY_NATIVE_TOLERANCE);

int sign_of(double x)
{
    return (x > 0) - (x < 0);
}

const Engine *engine_of(const void *content)
{
    return static_cast<const Engine *>(content);
}

Engine *engine_of(void *content)
{
    return static_cast<Engine *>(content);
}

} // namespace

extern "C" {

// One create for both modes: the mode, and whether the guards are event
// triggers, are self's.
static int sb_create(const wb_engine_ops *self, const wb_desc *d, const wb_params *p, void **content,
                     wb_error *err)
{
    const char *name = self->name;
    if (self->mode == WB_MODE_NATIVE) {
        if (d->foot.shape != WB_FOOT_SPHERE)
            return wb_fail(err, WB_ERR_INPUT,
                           "%s: Simbody's Hunt-Crossley contact is built for the paper's round foot only "
                           "([foot] shape = sphere)", name);
        for (int i = 0; i < 2; ++i)
            if (!(d->leg[i].r > 0))
                return wb_fail(err, WB_ERR_INPUT, "%s: a point foot (r = 0) has no Hertz contact radius", name);
    }
    return wb::guarded(name, LIBRARY, err, [&] {
        auto E = std::make_unique<Engine>();
        E->d = *d;
        E->name = name;
        E->mode = self->mode;
        E->locate = (self->flags & WB_ENGINE_LOCATES_EVENTS) != 0;
        build(*E, p->v[P_TOLERANCE], p->v[P_MAX_STEP]);
        *content = E.release();
        return WB_OK;
    });
}

static int sb_advance(void *content, const wb_roles *roles, double t_stop, wb_located *ev, wb_error *err)
{
    Engine *E = engine_of(content);
    return wb::guarded(E->name, LIBRARY, err, [&] {
        E->roles = *roles; // read by the triggers during this step
        E->sync(roles);
        double g[WB_NGUARDS];
        if (E->locate) { // the guards' sides for the roles now
            E->guards(E->integ->getState(), g);
            for (int k = 0; k < WB_NGUARDS; ++k)
                if (g[k] != 0) E->side[k] = sign_of(g[k]);
        }
        for (;;) {
            const SimTK::Integrator::SuccessfulStepStatus st = E->integ->stepTo(t_stop);
            // at a trigger the integrator returns the state just before the
            // crossing, and the next call the state just after it
            if (st == SimTK::Integrator::StartOfContinuousInterval || st == SimTK::Integrator::ReachedEventTrigger)
                continue;
            break;
        }
        if (E->locate) {
            // a guard crossed when its sign is no longer its last nonzero
            // one (an exact zero waits for the next step to show its side)
            E->guards(E->integ->getState(), g);
            for (int k = 0; k < WB_NGUARDS; ++k) {
                const int now = sign_of(g[k]);
                if (now == 0 || now == E->side[k]) continue;
                ev->guard[ev->n] = k;
                ev->dir[ev->n] = now;
                ev->n++;
                E->side[k] = now;
            }
            E->located += ev->n;
        }
        return WB_OK;
    });
}

static int sb_state(const void *content, double *t, double q[4], double qd[4], wb_error *err)
{
    const Engine *E = engine_of(content);
    return wb::guarded(E->name, LIBRARY, err, [&] {
        const SimTK::State &s = E->integ->getState();
        E->failIfFaulted(WB_CALL_STATE, s);
        *t = s.getTime();
        E->paper(s, q, qd);
        return WB_OK;
    });
}

// forces(): simbody-forced's law at the state now; simbody-native's
// Hunt-Crossley elements there, as the last advance's roles set them (the
// force its contact applies at the end of the step).  The wrapper clears
// the feet the roles do not load.
static int sb_forces(const void *content, const wb_roles *roles, wb_foot_force out[2], wb_error *err)
{
    (void)roles;
    const Engine *E = engine_of(content);
    return wb::guarded(E->name, LIBRARY, err, [&] {
        const SimTK::State &s = E->integ->getState();
        E->failIfFaulted(WB_CALL_FORCES, s);
        if (E->mode == WB_MODE_NATIVE) {
            E->nativeForces(s, E->enabled, out);
            return WB_OK;
        }
        double q[4], qd[4];
        E->paper(s, q, qd);
        wb_law_at_feet(&E->d, q, qd, out);
        return WB_OK;
    });
}

// simbody-native before its first advance (at creation, or after
// set_state): its contact for the roles given, whose loaded feet's
// elements need not be the ones on yet -- on a copy of the state with them
// switched so when they differ.
static int sb_forces_at_start(const void *content, const wb_roles *roles, wb_foot_force out[2], wb_error *err)
{
    const Engine *E = engine_of(content);
    return wb::guarded(E->name, LIBRARY, err, [&] {
        const SimTK::State &now = E->integ->getState();
        E->failIfFaulted(WB_CALL_FORCES, now);
        const bool on[2] = {E->wanted(roles, 0), E->wanted(roles, 1)};
        if (on[0] == E->enabled[0] && on[1] == E->enabled[1]) {
            E->nativeForces(now, on, out);
            return WB_OK;
        }
        SimTK::State s = now;
        for (int i = 0; i < 2; ++i) {
            if (on[i])
                E->foot[i].enable(s);
            else
                E->foot[i].disable(s);
        }
        E->nativeForces(s, on, out);
        return WB_OK;
    });
}

static int sb_stats(const void *content, wb_stat *out, int max)
{
    const Engine *E = engine_of(content);
    int n = 0;
    wb::guarded(E->name, LIBRARY, nullptr, [&] {
        const SimTK::Integrator &I = *E->integ;
        const wb_stat all[] = {{"steps", (double)I.getNumStepsTaken()},
                               {"steps_attempted", (double)I.getNumStepsAttempted()},
                               {"err_test_fails", (double)I.getNumErrorTestFailures()},
                               {"realizations", (double)I.getNumRealizations()},
                               {"reinitializations", (double)E->reinits},
                               {"events_located", (double)E->located}};
        n = wb_stats_copy(all, (int)(sizeof all / sizeof all[0]), out, max);
        return WB_OK;
    });
    return n;
}

// The ops' planarity hook: the largest |z| [m] of the legs' frames and
// out-of-plane tilt of their Z axes [rad] in Simbody's state (exactly 0:
// the Planar and Pin mobilizers move only in the plane); NaN if Simbody
// cannot say.
static double sb_planarity(const void *content)
{
    const Engine *E = engine_of(content);
    double worst = std::numeric_limits<double>::quiet_NaN();
    wb::guarded(E->name, LIBRARY, nullptr, [&] {
        const SimTK::State &s = E->integ->getState();
        double w = 0;
        for (int i = 0; i < 2; ++i) {
            const SimTK::Transform &X = E->body(i).getBodyTransform(s);
            w = std::fmax(w, std::fabs(X.p()[2]));
            w = std::fmax(w, std::fmax(std::fabs(X.R()[0][2]), std::fabs(X.R()[1][2])));
        }
        worst = w;
        return WB_OK;
    });
    return worst;
}

// The mass matrix of the paper's coordinates from Simbody's own (calcM in
// its mobilities, transformed by the map from the paper's rates to them).
static int sb_mass_matrix(const void *content, double M[4][4], wb_error *err)
{
    const Engine *E = engine_of(content);
    return wb::guarded(E->name, LIBRARY, err, [&] {
        const SimTK::State &s = E->integ->getState();
        SimTK::Matrix Mu;
        E->matter->calcM(s, Mu);
        // u = T qd_paper: u(leg 1) = (w1, vx0, vy0), u(leg 2) = w2 - w1
        const int u1 = E->leg1.getFirstUIndex(s), u2 = E->leg2.getFirstUIndex(s);
        double T[4][4] = {{0}};
        T[u1 + 0][WB_TH1] = 1;
        T[u1 + 1][WB_X0] = 1;
        T[u1 + 2][WB_Y0] = 1;
        T[u2][WB_TH1] = -1;
        T[u2][WB_TH2] = 1;
        double Mm[4][4];
        for (int a = 0; a < 4; ++a)
            for (int b = 0; b < 4; ++b) Mm[a][b] = Mu(a, b);
        wb_mass_to_paper(T, Mm, M);
        return WB_OK;
    });
}

// The state (q, qd) at the current time, the integrator restarted there.
// The force elements stay as the last advance's roles set them: the next
// advance sets them for its roles, and forces_at_start reports the contact
// of the roles it is given.
static int sb_set_state(void *content, const double q[4], const double qd[4], wb_error *err)
{
    Engine *E = engine_of(content);
    return wb::guarded(E->name, LIBRARY, err, [&] {
        SimTK::State &s = E->integ->updAdvancedState();
        E->setPaper(s, q, qd);
        E->system->realize(s, SimTK::Stage::Acceleration);
        E->integ->reinitialize(SimTK::Stage::Position, false);
        return WB_OK;
    });
}

// From now on every call of `call` makes Simbody fail (Engine::sync,
// Engine::failIfFaulted).
static int sb_fault(void *content, wb_engine_call call, wb_error *err)
{
    (void)err;
    engine_of(content)->fault |= call_bit(call);
    return WB_OK;
}

static void sb_destroy(void *content)
{
    delete engine_of(content);
}

// Both modes' tables: one create, the mode and flags as data.  Designated
// initializers (in declaration order, as C++17 compilers accept them): a
// field added to wb_engine_ops cannot shift the others.
#define SIMBODY_ENGINE(var, cname, MODE, FLAGS, PARAMS, AT_START, SUMMARY)                                 \
    const wb_engine_ops var = {.name = cname, .summary = SUMMARY, .mode = MODE, .library = LIBRARY,         \
                               .version = WB_SIMBODY_VERSION, .flags = WB_ENGINE_ADAPTIVE | (FLAGS), .from_file = 0, \
                               .code_twin = nullptr, .twin_tol = 0, .variant = 0, .params = PARAMS, .nparams = NPARAMS, .create = sb_create, \
                               .advance = sb_advance, .state = sb_state, .forces = sb_forces,              \
                               .destroy = sb_destroy, .forces_at_start = AT_START, .stats = sb_stats,       \
                               .planarity = sb_planarity, .native_constants = nullptr,                     \
                               .mass_matrix = sb_mass_matrix, .set_state = sb_set_state,                   \
                               .snippets = nullptr, .snippet_read = nullptr, .model_file = nullptr, .fault = sb_fault, \
                               .sens_start = nullptr, .sens = nullptr}

SIMBODY_ENGINE(wb_engine_simbody_forced, "simbody-forced", WB_MODE_FORCED, 0u, forced_params, nullptr,
               "Planar + Pin mobilizers, the law as a Force::Custom per foot, CPodes (BDF, Newton)");
SIMBODY_ENGINE(wb_engine_simbody_native, "simbody-native", WB_MODE_NATIVE, WB_ENGINE_NATIVE_FORCE, native_params,
               sb_forces_at_start,
               "Simbody's own Hertz / Hunt-Crossley contact (Hollars friction), parameters mapped from the law");

} // extern "C"
