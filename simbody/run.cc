// run.cc -- the chain in Simbody (simbodysim.h): the model, a run on the sample grid, the
// stop's refinement, the joint forces in the docs/model.md convention. Every Simbody call
// runs inside one try block per entry point: an exception is SX_ERR_SOLVER with its text.
#include <cstddef>
#include <cstdio>

#include "simbodysim.h"
extern "C" {
#include "mechanism_linkage_scissor.h" // sx_linkage_from_case (units of their own)
}

#include <Simbody.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <exception>
#include <memory>
#include <vector>

using namespace SimTK;

namespace {

// F(t) on K0 (or on b_1 at i_11 for a massless K0) along +Y, and the tip loads P_i at
// i_N2 (on a_N) and P_j at j_N2 (on b_N), in the fixed frame. One state variable z
// integrates the power of the loads that have no potential in Simbody's bookkeeping (F,
// the tip loads, the pivot dampers), for the energy balance T + V - z = const.
class Loads : public Force::Custom::Implementation {
public:
    Loads(const sx_case *c, const GeneralForceSubsystem &forces, MobilizedBody drive_body,
          Vec3 drive_station, MobilizedBody a_n, MobilizedBody b_n,
          std::vector<MobilizedBody> pivots)
        : c_(c), forces_(forces), drive_body_(drive_body), drive_station_(drive_station),
          a_n_(a_n), b_n_(b_n), pivots_(std::move(pivots))
    {
    }
    void calcForce(const State &s, Vector_<SpatialVec> &body_forces, Vector_<Vec3> &,
                   Vector &) const override
    {
        const Real f = applied_drive(s.getTime());
        drive_body_.applyForceToBodyPoint(s, drive_station_, Vec3(0, f, 0), body_forces);
        a_n_.applyForceToBodyPoint(s, tip_, tip_i(), body_forces);
        b_n_.applyForceToBodyPoint(s, tip_, tip_j(), body_forces);
    }
    Real calcPotentialEnergy(const State &) const override { return 0; } // in z instead
    void realizeTopology(State &s) const override
    {
        tip_ = Vec3(0.5 * c_->pole_length, 0, 0);
        work_ = s.allocateZ(forces_.getMySubsystemIndex(), Vector(1, 0.0));
    }
    void realizeDynamics(const State &s) const override
    {
        Real power = applied_drive(s.getTime()) *
                         drive_body_.findStationVelocityInGround(s, drive_station_)[1] +
                     ~tip_i() * a_n_.findStationVelocityInGround(s, tip_) +
                     ~tip_j() * b_n_.findStationVelocityInGround(s, tip_);
        for (const MobilizedBody &p : pivots_) { // the dampers: -c u^2 each
            const Real u = p.getOneU(s, 0);
            power -= c_->pivot_damping * u * u;
        }
        s.updZDot(forces_.getMySubsystemIndex())[work_] = power;
    }
    Real work(const State &s) const { return s.getZ(forces_.getMySubsystemIndex())[work_]; }

private:
    // F(t) as a load (force and table modes); in motion mode F is the drive constraint's
    Real applied_drive(Real t) const
    {
        return c_->drive_mode == SX_DRIVE_MOTION ? 0.0 : sx_drive_force(c_, t);
    }
    Vec3 tip_i() const { return Vec3(c_->tip_force_i[0], c_->tip_force_i[1], 0); }
    Vec3 tip_j() const { return Vec3(c_->tip_force_j[0], c_->tip_force_j[1], 0); }
    const sx_case *c_;
    const GeneralForceSubsystem &forces_;
    MobilizedBody drive_body_;
    Vec3 drive_station_;
    MobilizedBody a_n_, b_n_;
    std::vector<MobilizedBody> pivots_;
    mutable Vec3 tip_;
    mutable ZIndex work_;
};

// Motion mode: the drive point (i_11 on b_1, or K0's origin) at the prescribed height
// y(t) = l sin(theta(t)/2) (docs/model.md), one rheonomic equation whose multiplier is the
// drive force F along +Y (inverse dynamics). Ground is a constrained body too, so that the
// constraint's ancestor frame is the ground.
class DriveHeight : public Constraint::Custom::Implementation {
public:
    DriveHeight(SimbodyMatterSubsystem &matter, const sx_case *c, const MobilizedBody &body,
                Vec3 station)
        : Implementation(matter, 1, 0, 0), c_(c), station_(station)
    {
        addConstrainedBody(matter.Ground());
        body_ = addConstrainedBody(body);
    }
    Implementation *clone() const override { return new DriveHeight(*this); }
    void calcPositionErrors(const State &s, const Array_<Transform, ConstrainedBodyIndex> &x,
                            const Array_<Real, ConstrainedQIndex> &,
                            Array_<Real> &perr) const override
    {
        perr[0] = findStationLocation(x, body_, station_)[1] - target(s.getTime(), 0);
    }
    void calcPositionDotErrors(const State &s, const Array_<SpatialVec, ConstrainedBodyIndex> &v,
                               const Array_<Real, ConstrainedQIndex> &,
                               Array_<Real> &pverr) const override
    {
        pverr[0] = findStationVelocity(s, v, body_, station_)[1] - target(s.getTime(), 1);
    }
    void calcPositionDotDotErrors(const State &s,
                                  const Array_<SpatialVec, ConstrainedBodyIndex> &a,
                                  const Array_<Real, ConstrainedQIndex> &,
                                  Array_<Real> &paerr) const override
    {
        paerr[0] = findStationAcceleration(s, a, body_, station_)[1] - target(s.getTime(), 2);
    }
    void addInPositionConstraintForces(const State &s, const Array_<Real> &lambda,
                                       Array_<SpatialVec, ConstrainedBodyIndex> &body_forces,
                                       Array_<Real, ConstrainedQIndex> &) const override
    {
        addInStationForce(s, body_, station_, Vec3(0, lambda[0], 0), body_forces);
    }

private:
    // y, dy/dt or d2y/dt2 of the drive point at t along the profile
    Real target(Real t, int order) const
    {
        double th = 0, w = 0, d = 0;
        sx_motion_eval(c_, t, &th, &w, &d);
        const Real l = c_->pole_length, sn = std::sin(0.5 * th), cs = std::cos(0.5 * th);
        return order == 0 ? l * sn
               : order == 1 ? 0.5 * l * cs * w
                            : 0.5 * l * cs * d - 0.25 * l * sn * w * w;
    }
    const sx_case *c_;
    Vec3 station_;
    ConstrainedBodyIndex body_;
};

// The model. Poles: body frame at the centre (k_t), X along the pole (a_t from j_t1 to
// i_t2, b_t from i_t1 to j_t2). Pin q's: a_1 +theta/2 (from ground X), b_t -theta
// (from a_t), a_(t+1) +theta (from b_t).
struct Chain {
    MultibodySystem system;
    SimbodyMatterSubsystem matter;
    GeneralForceSubsystem forces;
    std::vector<MobilizedBody> pole;        // sx_pole_index order
    MobilizedBody k0;                       // massive K0 only
    std::vector<Constraint::PointOnLine> top; // i_t2, t = 1..N-1 (index t-1)
    Constraint::PointInPlane axis;          // massless K0: i_11 on x = 0
    Constraint::PointOnLine k0_pin;         // massive K0: i_11 (K0, b_1)
    Constraint::Custom drive;               // motion mode: the drive point's height
    MobilizedBody drive_body;               // F's body: K0, or b_1 (massless K0)
    bool massive = false;
    const sx_case *c = nullptr;
    const Loads *loads = nullptr; // owned by the force subsystem
    // hinges.csv point -> (pole, station along the body X axis)
    std::vector<int> point_pole;
    std::vector<double> point_station;

    Chain() : matter(system), forces(system) {}
};

const MobilizedBody &pole_of(const Chain &ch, int unit, sx_pole_family fam)
{
    return ch.pole[static_cast<size_t>(sx_pole_index(unit, fam))];
}

std::unique_ptr<Chain> build(const sx_case *c, const sx_topology *topo)
{
    auto ch = std::make_unique<Chain>();
    ch->c = c;
    const int n = c->units;
    const Real l = c->pole_length, half = 0.5 * l, m = c->pole_mass;
    const Real jt = sx_case_pole_inertia(c);
    Body::Rigid pole_body(MassProperties(m, Vec3(0), Inertia(0.5 * m * c->pole_radius *
                                                                 c->pole_radius, jt, jt)));
    ch->pole.resize(static_cast<size_t>(2 * n));
    MobilizedBody parent = ch->matter.Ground();
    for (int t = 1; t <= n; t++) {
        // a_t: on the ground at j_11 (t = 1) or on b_(t-1) at j_(t-1)2
        const Transform x_pf = t == 1 ? Transform() : Transform(Vec3(half, 0, 0));
        MobilizedBody::Pin a(parent, x_pf, pole_body, Transform(Vec3(-half, 0, 0)));
        // b_t on a_t at the pivot k_t (both centres)
        MobilizedBody::Pin b(a, Transform(), pole_body, Transform());
        ch->pole[static_cast<size_t>(sx_pole_index(t, SX_POLE_A))] = a;
        ch->pole[static_cast<size_t>(sx_pole_index(t, SX_POLE_B))] = b;
        parent = b;
        if (c->pivot_stiffness > 0.0) {
            // generalized force -k (q - q0) on b_t with q = -theta: -tau on b_t
            Force::MobilityLinearSpring(ch->forces, b, MobilizerUIndex(0), c->pivot_stiffness,
                                        -c->pivot_free_angle);
        }
        if (c->pivot_damping > 0.0) {
            Force::MobilityLinearDamper(ch->forces, b, MobilizerUIndex(0), c->pivot_damping);
        }
    }
    for (int t = 1; t < n; t++) { // the top hinges close the loops: i_t2 (a_t end, b_(t+1) start)
        MobilizedBody a = pole_of(*ch, t, SX_POLE_A), b = pole_of(*ch, t + 1, SX_POLE_B);
        ch->top.emplace_back(a, UnitVec3(ZAxis), Vec3(half, 0, 0), b, Vec3(-half, 0, 0));
    }
    MobilizedBody b1 = pole_of(*ch, 1, SX_POLE_B);
    MobilizedBody drive_body = b1;
    Vec3 drive_station(-half, 0, 0);
    if (c->slider_mass > 0.0) {
        ch->massive = true;
        // K0 translates along ground Y: the slider's X axis turned onto Y, K0 unrotated
        const Transform onto_y(Rotation(Pi / 2, ZAxis), Vec3(0));
        Body::Rigid k0_body(MassProperties(c->slider_mass, Vec3(0), Inertia(0)));
        ch->k0 = MobilizedBody::Slider(ch->matter.Ground(), onto_y, k0_body, onto_y);
        ch->k0_pin = Constraint::PointOnLine(ch->k0, UnitVec3(ZAxis), Vec3(0), b1,
                                             Vec3(-half, 0, 0));
        drive_body = ch->k0;
        drive_station = Vec3(0);
    } else {
        ch->axis = Constraint::PointInPlane(ch->matter.Ground(), UnitVec3(XAxis), 0, b1,
                                            Vec3(-half, 0, 0));
    }
    ch->drive_body = drive_body;
    if (c->drive_mode == SX_DRIVE_MOTION) {
        ch->drive = Constraint::Custom(new DriveHeight(ch->matter, c, drive_body, drive_station));
    }
    if (c->gravity[0] != 0.0 || c->gravity[1] != 0.0) {
        Force::UniformGravity(ch->forces, ch->matter, Vec3(c->gravity[0], c->gravity[1], 0));
    }
    std::vector<MobilizedBody> pivots;
    for (int t = 1; t <= n; t++) {
        pivots.push_back(pole_of(*ch, t, SX_POLE_B));
    }
    auto *loads = new Loads(c, ch->forces, drive_body, drive_station, pole_of(*ch, n, SX_POLE_A),
                            pole_of(*ch, n, SX_POLE_B), std::move(pivots));
    ch->loads = loads;
    Force::Custom(ch->forces, loads);
    ch->point_pole.resize(static_cast<size_t>(topo->point_count));
    ch->point_station.resize(static_cast<size_t>(topo->point_count));
    for (int col = 0; col <= n; col++) {
        const int top_p = sx_point_top(n, col), bot_p = sx_point_bottom(n, col);
        // i_11 is b_1's start, i_c2 a_c's end; j_11 is a_1's start, j_c2 b_c's end
        ch->point_pole[static_cast<size_t>(top_p)] =
            col == 0 ? sx_pole_index(1, SX_POLE_B) : sx_pole_index(col, SX_POLE_A);
        ch->point_station[static_cast<size_t>(top_p)] = col == 0 ? -half : half;
        ch->point_pole[static_cast<size_t>(bot_p)] =
            col == 0 ? sx_pole_index(1, SX_POLE_A) : sx_pole_index(col, SX_POLE_B);
        ch->point_station[static_cast<size_t>(bot_p)] = col == 0 ? -half : half;
    }
    for (int t = 1; t <= n; t++) {
        ch->point_pole[static_cast<size_t>(sx_point_pivot(n, t))] = sx_pole_index(t, SX_POLE_A);
        ch->point_station[static_cast<size_t>(sx_point_pivot(n, t))] = 0.0;
    }
    ch->system.realizeTopology();
    return ch;
}

// The state at (theta, omega) from the closed-form geometry (exact on the constraints).
State initial_state(const Chain &ch, double theta, double omega)
{
    State s = ch.system.getDefaultState();
    const sx_case *c = ch.c;
    for (int t = 1; t <= c->units; t++) {
        const MobilizedBody &a = pole_of(ch, t, SX_POLE_A), &b = pole_of(ch, t, SX_POLE_B);
        a.setOneQ(s, 0, t == 1 ? 0.5 * theta : theta);
        a.setOneU(s, 0, t == 1 ? 0.5 * omega : omega);
        b.setOneQ(s, 0, -theta);
        b.setOneU(s, 0, -omega);
    }
    if (ch.massive) { // K0 at i_11: y = l sin(theta/2)
        ch.k0.setOneQ(s, 0, c->pole_length * std::sin(0.5 * theta));
        ch.k0.setOneU(s, 0, 0.5 * c->pole_length * std::cos(0.5 * theta) * omega);
    }
    return s;
}

double theta_of(const Chain &ch, const State &s)
{
    return -pole_of(ch, 1, SX_POLE_B).getOneQ(s, 0);
}

// Simbody's force of a constraint on one of its bodies, in ground: the negative of
// getConstraintForcesAsVectors' entry (those have the sign of the equations' left side).
Vec3 constraint_force_on(const Constraint &con, const State &s, const MobilizedBody &body)
{
    Vector_<SpatialVec> bf;
    Vector mf;
    con.getConstraintForcesAsVectors(s, bf, mf);
    for (int i = 0; i < con.getNumConstrainedBodies(); i++) {
        const MobilizedBody &mb = con.getMobilizedBodyFromConstrainedBody(ConstrainedBodyIndex(i));
        if (mb.getMobilizedBodyIndex() == body.getMobilizedBodyIndex()) {
            return -bf[i][1];
        }
    }
    return Vec3(NaN);
}

Vec3 on(const Vector_<SpatialVec> &reactions, const MobilizedBody &mb)
{
    return reactions[mb.getMobilizedBodyIndex()][1];
}

// One output row from a state realized through Acceleration.
void fill_row(const Chain &ch, const sx_topology *topo, const State &s, double time,
              sx_result *out, size_t k)
{
    const sx_case *c = ch.c;
    const int n = c->units;
    const MobilizedBody &b1 = pole_of(ch, 1, SX_POLE_B);
    out->t[k] = time;
    out->theta[k] = theta_of(ch, s);
    out->omega[k] = -b1.getOneU(s, 0);
    out->delta[k] = -b1.getOneUDot(s, 0);
    for (int p = 0; p < topo->point_count; p++) {
        const MobilizedBody &mb = ch.pole[static_cast<size_t>(ch.point_pole[static_cast<size_t>(p)])];
        const Vec3 st(ch.point_station[static_cast<size_t>(p)], 0, 0);
        const Vec3 x = mb.findStationLocationInGround(s, st);
        const Vec3 v = mb.findStationVelocityInGround(s, st);
        const Vec3 a = mb.findStationAccelerationInGround(s, st);
        double *h = sx_result_hinge(out, k, p);
        h[SX_HX] = x[0];
        h[SX_HY] = x[1];
        h[SX_HVX] = v[0];
        h[SX_HVY] = v[1];
        h[SX_HAX] = a[0];
        h[SX_HAY] = a[1];
    }
    Vector_<SpatialVec> rf;
    ch.matter.calcMobilizerReactionForces(s, rf); // on each child by its parent
    auto put = [&](int joint, Vec3 f) {
        double *o = sx_result_force(out, k, joint);
        o[0] = f[0];
        o[1] = f[1];
    };
    put(sx_joint_ground(n), on(rf, pole_of(ch, 1, SX_POLE_A))); // on a_1 by the ground
    for (int t = 1; t <= n; t++) {
        put(sx_joint_pivot(n, t), -on(rf, pole_of(ch, t, SX_POLE_B))); // on a_t by b_t
    }
    for (int t = 1; t < n; t++) {
        put(sx_joint_bottom(n, t), -on(rf, pole_of(ch, t + 1, SX_POLE_A))); // on b_t by a_(t+1)
        put(sx_joint_top(n, t), constraint_force_on(ch.top[static_cast<size_t>(t - 1)], s,
                                                    pole_of(ch, t, SX_POLE_A))); // on a_t
    }
    const double drive = c->drive_mode == SX_DRIVE_MOTION
                             ? constraint_force_on(ch.drive, s, ch.drive_body)[1]
                             : sx_drive_force(c, time);
    if (ch.massive) {
        put(sx_joint_slider(n), constraint_force_on(ch.k0_pin, s, b1)); // on b_1 by K0
        out->prism_x[k] = on(rf, ch.k0)[0]; // on K0 by the ground's guide
    } else {
        // massless K0: the guide's X force and F pass through it unchanged
        const Vec3 f = constraint_force_on(ch.axis, s, b1);
        put(sx_joint_slider(n), Vec3(f[0], drive, 0));
        out->prism_x[k] = f[0];
    }
    out->drive_force[k] = drive;
    sx_result_base_from_row(out, topo, k);
}

sx_status append_row(const Chain &ch, const sx_topology *topo, const State &s, double t,
                     sx_result *out, char *err, size_t errlen)
{
    size_t k = 0;
    if (sx_result_append(out, &k) != SX_OK) {
        snprintf(err, errlen, "simbody: out of memory");
        return SX_ERR_NOMEM;
    }
    ch.system.realize(s, Stage::Acceleration);
    fill_row(ch, topo, s, t, out, k);
    return SX_OK;
}

std::unique_ptr<Integrator> make_integrator(const Chain &ch, const sx_simbody_options *opt)
{
    std::unique_ptr<Integrator> in;
    if (opt->integrator == SX_SIMBODY_CPODES) {
        in = std::make_unique<CPodesIntegrator>(ch.system, CPodes::BDF, CPodes::Newton);
    } else {
        in = std::make_unique<RungeKuttaMersonIntegrator>(ch.system);
    }
    in->setAccuracy(opt->accuracy);
    in->setConstraintTolerance(opt->accuracy);
    in->setAllowInterpolation(false); // every row a state stepped to
    return in;
}

// The energy balance on the rows (sx_energy_ledger_balance): E = T + V - W (V: gravity
// and springs, W: the work of the other loads, the state variable z) stays at E0.
void energy_row(const Chain &ch, const State &s, sx_energy_ledger *e)
{
    sx_energy_ledger_balance(e, ch.system.calcKineticEnergy(s), ch.system.calcPotentialEnergy(s),
                             ch.loads->work(s));
}

double violation(const Chain &ch, const State &s)
{
    ch.system.realize(s, Stage::Position);
    const Vector &qerr = s.getQErr();
    double v = 0;
    for (int i = 0; i < qerr.size(); i++) {
        v = std::max(v, std::fabs(qerr[i]));
    }
    return v;
}

// The stop in [ta, tb] (theta - theta_stop changes sign): safeguarded Newton on
// g(t) = theta(t) - theta_stop with g' = omega, each g a re-integration from the state at
// ta (the last sample row). Leaves the state at the stop in *stop.
sx_status refine_stop(const Chain &ch, const sx_simbody_options *opt, const State &from,
                      double ta, double ga, double tb, double gb, State *stop, long *steps,
                      long *iterations, char *err, size_t errlen)
{
    auto in = make_integrator(ch, opt);
    double t = ta + (tb - ta) * (ga / (ga - gb)); // linear guess
    const double theta_stop = ch.c->theta_stop;
    for (int it = 0; it < 100; it++) {
        in->initialize(from);
        // the first call may return at the start of the interval without a step
        for (int calls = 0; in->getTime() < t; calls++) {
            if (calls > 2 || in->stepTo(t) == Integrator::EndOfSimulation) {
                snprintf(err, errlen, "simbody: no step to t = %.17g s", t);
                return SX_ERR_SOLVER;
            }
        }
        *steps += in->getNumStepsTaken();
        ++*iterations;
        const State &s = in->getState();
        const double g = theta_of(ch, s) - theta_stop;
        const double w = -pole_of(ch, 1, SX_POLE_B).getOneU(s, 0);
        if (g == 0.0 || (ga < 0) == (g < 0)) { // keep the bracket
            ta = t;
            ga = g;
        } else {
            tb = t;
            gb = g;
        }
        double next = w != 0.0 ? t - g / w : 0.5 * (ta + tb);
        if (!(next > ta && next < tb)) {
            next = 0.5 * (ta + tb);
        }
        if (g == 0.0 || std::fabs(next - t) <= SX_SIMBODY_STOP_TOLERANCE ||
            tb - ta <= SX_SIMBODY_STOP_TOLERANCE) {
            *stop = s;
            return SX_OK;
        }
        t = next;
    }
    snprintf(err, errlen, "simbody: the stop between t = %.9g s and %.9g s did not converge", ta,
             tb);
    return SX_ERR_NUMERIC;
}

// The theta_stop crossing in (t_sample, t] (g = theta - theta_stop at t): the stop row,
// refined from the last sample row's state, appended and accounted.
sx_status append_stop(const Chain &ch, const sx_topology *topo, const sx_simbody_options *opt,
                      const State &sample, double t_sample, double t, double g,
                      sx_energy_ledger *energy, long *refine_steps, sx_simbody_stats *stats,
                      sx_result *out, char *err, size_t errlen)
{
    State stop;
    const double ga = theta_of(ch, sample) - ch.c->theta_stop;
    sx_status st = refine_stop(ch, opt, sample, t_sample, ga, t, g, &stop, refine_steps,
                               &stats->refine_iterations, err, errlen);
    if (st == SX_OK) {
        st = append_row(ch, topo, stop, stop.getTime(), out, err, errlen);
    }
    if (st != SX_OK) {
        return st;
    }
    stats->run.stop_reason = SX_STOP_THETA;
    energy_row(ch, stop, energy);
    stats->run.max_separation = std::max(stats->run.max_separation, violation(ch, stop));
    return SX_OK;
}

sx_status run(const sx_case *c, const sx_topology *topo, const sx_simbody_options *opt,
              sx_result *out, sx_simbody_stats *stats, char *err, size_t errlen)
{
    std::unique_ptr<Chain> ch = build(c, topo);
    auto in = make_integrator(*ch, opt);
    in->setReturnEveryInternalStep(true); // the interrupt and the stop, every step
    in->initialize(initial_state(*ch, c->theta0, c->omega0));
    sx_energy_ledger energy = {};
    const double t_end = sx_run_end_time(c);
    State sample = in->getState(); // the last sample row's state
    double t_sample = 0.0;
    sx_status st = append_row(*ch, topo, sample, 0.0, out, err, errlen);
    if (st != SX_OK) {
        return st;
    }
    energy_row(*ch, sample, &energy);
    stats->run.max_separation = violation(*ch, sample);
    double t_prev = 0.0;
    long refine_steps = 0;
    sx_run_poll poll = {}; // the interrupt only
    for (long k = 1;;) {
        const double tk = sx_sample_time(c, k), target = std::min(tk, t_end);
        const Integrator::SuccessfulStepStatus status = in->stepTo(target);
        const State &s = in->getState();
        const double t = s.getTime();
        if ((st = sx_run_poll_step(&poll, t, k, err, errlen)) != SX_OK) {
            stats->run.steps = in->getNumStepsTaken() + refine_steps;
            return st;
        }
        if (status == Integrator::EndOfSimulation) {
            snprintf(err, errlen, "simbody: the integrator ended the simulation at t = %.9g s", t);
            return SX_ERR_SOLVER;
        }
        if (t <= t_prev && status != Integrator::ReachedReportTime) {
            continue; // no step (start of the continuous interval)
        }
        stats->run.max_separation = std::max(stats->run.max_separation, violation(*ch, s));
        const double theta = theta_of(*ch, s);
        if (sx_run_crossed(c, theta)) { // crossed in (t_prev, t]: from the last sample
            st = append_stop(*ch, topo, opt, sample, t_sample, t, theta - c->theta_stop, &energy,
                             &refine_steps, stats, out, err, errlen);
            if (st != SX_OK) {
                return st;
            }
            break;
        }
        t_prev = t;
        if (status != Integrator::ReachedReportTime) {
            continue;
        }
        st = append_row(*ch, topo, s, target, out, err, errlen);
        if (st != SX_OK) {
            return st;
        }
        energy_row(*ch, s, &energy);
        if (target >= t_end) { // a completed motion profile is the deployment's end
            stats->run.stop_reason = sx_stop_reason_of(c, 0, t_end);
            break;
        }
        sample = s;
        t_sample = target;
        k++;
    }
    sx_run_stats_finish(&stats->run, out, topo);
    stats->run.steps = in->getNumStepsTaken() + refine_steps;
    stats->run.max_kinetic = energy.max_kin;
    // motion mode: the drive's work is the constraint's, not in z: not computed
    stats->run.energy_residual =
        c->drive_mode == SX_DRIVE_MOTION ? NaN : sx_energy_ledger_residual(&energy, c);
    return SX_OK;
}

} // namespace

extern "C" {

sx_status sx_simbody_check_case(const sx_case *c, char *err, size_t errlen)
{
    /* every key of the case format is modelled; units of their own through the case's
     * linkage (sx_simbody_run) */
    (void)c;
    (void)err;
    (void)errlen;
    return SX_OK;
}

// A case with units of their own: its linkage (sx_linkage_from_case) built and run by
// sx_simbody_linkage_run, its samples mapped onto the scissor result
// (sx_linkage_scissor_result: theta_2..theta_N included).
static sx_status run_case_linkage(const sx_case *c, const sx_topology *topo,
                                  const sx_simbody_options *opt, sx_result *out,
                                  sx_simbody_stats *stats, char *err, size_t errlen)
{
    sx_linkage *L = nullptr;
    sx_status st = sx_linkage_from_case(c, &L, err, errlen);
    if (st != SX_OK) {
        return st;
    }
    sx_linkage_result *lr = nullptr;
    sx_simbody_linkage_stats *ls = new sx_simbody_linkage_stats;
    st = sx_simbody_linkage_run(L, opt, &lr, ls, err, errlen);
    if (st == SX_OK) {
        st = sx_linkage_scissor_result(c, topo, L, lr, out, err, errlen);
    }
    stats->run = ls->run;
    stats->refine_iterations = ls->refine_iterations;
    stats->linkage_model = 1;
    std::snprintf(stats->tree, sizeof stats->tree, "%s", ls->tree);
    if (st == SX_OK) {
        sx_run_stats_finish(&stats->run, out, topo); // the stop row and peaks in forces.csv's joints
        stats->run.max_separation_joint = -1;
    }
    delete ls;
    sx_linkage_result_destroy(lr);
    sx_linkage_destroy(L);
    return st;
}

sx_status sx_simbody_run(const sx_case *c, const sx_topology *topo,
                         const sx_simbody_options *opt, sx_result *out, sx_simbody_stats *stats,
                         char *err, size_t errlen)
{
    std::memset(stats, 0, sizeof *stats);
    stats->run.energy_residual = NaN;
    stats->run.max_separation_joint = -1; // the constraint error of the whole state
    int major = 0, minor = 0, build_no = 0;
    SimTK_version_simbody(&major, &minor, &build_no);
    snprintf(stats->version, sizeof stats->version, "Simbody %d.%d.%d", major, minor, build_no);
    sx_run_clock clock;
    sx_status st = sx_run_begin("simbody", out, &clock, err, errlen);
    if (st == SX_OK) {
        st = sx_simbody_options_validate(opt, err, errlen);
    }
    if (st == SX_OK) {
        st = sx_simbody_check_case(c, err, errlen);
    }
    if (st != SX_OK) {
        return st;
    }
    if (!sx_case_units_equal(c, nullptr, nullptr)) { // units of their own: the linkage's model
        try {
            return run_case_linkage(c, topo, opt, out, stats, err, errlen);
        } catch (const std::bad_alloc &) {
            snprintf(err, errlen, "simbody: out of memory");
            return SX_ERR_NOMEM;
        }
    }
    sx_run_clock_start(&clock);
    try {
        st = run(c, topo, opt, out, stats, err, errlen);
    } catch (const std::bad_alloc &) {
        snprintf(err, errlen, "simbody: out of memory");
        st = SX_ERR_NOMEM;
    } catch (const std::exception &e) {
        snprintf(err, errlen, "simbody: %s", e.what());
        st = SX_ERR_SOLVER;
    }
    sx_run_clock_stop(&clock, &stats->run);
    return st;
}

} // extern "C"
