// linkage_run.cc -- any planar linkage (mechanism/mechanism_linkage.h) in Simbody (simbodysim.h,
// sx_simbody_linkage_run): a spanning tree of mobilizers chosen from the joint graph, the
// other joints closed by constraints, the loads in one Force::Custom, the input's stop and
// the prescribed motion as the chain's run does (run.cc), every joint's reaction in the
// linkage convention (on body[0] by body[1] at point[0], fixed frame). Includes only
// mechanism/ and Simbody.
#include <cstddef>
#include <cstdio>

#include "simbody_internal.h"

#include <Simbody.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <exception>
#include <memory>
#include <string>
#include <vector>

using namespace SimTK;

namespace {

// What a joint became: the mobilizer of its tree child, constraints, or both.
enum class TreeKind { None, Pin, Slider, Planar, Weld };

struct JointMap {
    TreeKind tree = TreeKind::None;
    int child = -1;                  // tree joints: the linkage body it mobilizes
    std::vector<Constraint> closure; // loop closures (and the slot of a Planar mobilizer)
};

// Per body: where it hangs in the tree (the ground: parent -1).
struct TreeBody {
    int parent = -1, joint = -1;
    double phi_offset = 0.0; // phi = phi(parent) + phi_offset (+ the mobilizer's angle q0)
    bool rotates = false;    // Pin, Planar: q0 is the relative angle
};

double wrap_pi(double a)
{
    return a - 2.0 * Pi * std::floor((a + Pi) / (2.0 * Pi));
}

double frame_angle(const Rotation &R)
{
    return std::atan2(R[1][0], R[0][0]);
}

Vec3 local3(const double p[2])
{
    return Vec3(p[0], p[1], 0);
}

// A massless, inertia-less body M between a revolute joint R (to body X) and a prismatic
// joint with keep_angle G (to body Y), with no load of its own but the drive at R's point:
// the scissor chain's slide block K0. It carries no Simbody body (a massless body in the
// tree's interior costs accuracy: the paper chain's forces 7.5e-8 of peak at 1e-10, 5e-10
// with K0 of 0.1 kg or removed): X's point of R is held on G's line, carried into Y's frame
// (one PointInPlane), and M's pose, R's and G's reactions follow from M's balance (no mass:
// the forces on it sum to zero, and G takes the moment).
struct PassThrough {
    int body = -1, joint_r = -1, joint_g = -1;
    int x = -1, x_point = -1;      // R's other member and its point
    int m_point_r = -1;            // M's point of R
    int y = -1;                    // G's other member
    double sign = 1.0, held = 0.0; // phi(M) = phi(Y) + sign * held
    Constraint line;               // X's point on the line (in Y's frame)
};

struct Model;

// The continuous angle of body b (the tree's q's summed: no wrap at +-pi).
double body_phi(const Model &m, const State &s, int b);

// All loads but gravity: constant point forces and body torques, torsion and point-to-point
// springs-dampers, the drive in force and table modes. The springs' potential is the
// element's; one state variable z integrates the power of the rest (the constant loads,
// the dampers, the drive), for the balance T + V - z = const.
class LinkLoads : public Force::Custom::Implementation {
public:
    LinkLoads(const Model &m, const GeneralForceSubsystem &forces) : m_(m), forces_(forces) {}
    void calcForce(const State &s, Vector_<SpatialVec> &body_forces, Vector_<Vec3> &,
                   Vector &) const override;
    Real calcPotentialEnergy(const State &s) const override;
    void realizeTopology(State &s) const override
    {
        work_ = s.allocateZ(forces_.getMySubsystemIndex(), Vector(1, 0.0));
    }
    void realizeDynamics(const State &s) const override
    {
        s.updZDot(forces_.getMySubsystemIndex())[work_] = power(s);
    }
    Real work(const State &s) const { return s.getZ(forces_.getMySubsystemIndex())[work_]; }
    void set_work(State &s, Real w) const { s.updZ(forces_.getMySubsystemIndex())[work_] = w; }
    // The drive's magnitude applied as a load at t (0 in motion mode and without a drive).
    Real applied_drive(Real t) const;

private:
    Real power(const State &s) const;
    const Model &m_;
    const GeneralForceSubsystem &forces_;
    mutable ZIndex work_;
};

// The input equation q_in(q) = target: locked at (value, rate) for the assembly and the
// initial velocity (ideal forces, disabled for the run), or the prescribed motion's profile
// (motion mode: its force acts at the drive's site with the multiplier as magnitude, so that
// the multiplier is the inverse dynamics' drive and the reactions those of the real drive).
class InputEquation : public Constraint::Custom::Implementation {
public:
    InputEquation(SimbodyMatterSubsystem &matter, const Model &m, bool motion);
    Implementation *clone() const override { return new InputEquation(*this); }
    void calcPositionErrors(const State &s, const Array_<Transform, ConstrainedBodyIndex> &x,
                            const Array_<Real, ConstrainedQIndex> &,
                            Array_<Real> &perr) const override;
    void calcPositionDotErrors(const State &s, const Array_<SpatialVec, ConstrainedBodyIndex> &v,
                               const Array_<Real, ConstrainedQIndex> &,
                               Array_<Real> &pverr) const override;
    void calcPositionDotDotErrors(const State &s,
                                  const Array_<SpatialVec, ConstrainedBodyIndex> &a,
                                  const Array_<Real, ConstrainedQIndex> &,
                                  Array_<Real> &paerr) const override;
    void addInPositionConstraintForces(const State &s, const Array_<Real> &lambda,
                                       Array_<SpatialVec, ConstrainedBodyIndex> &body_forces,
                                       Array_<Real, ConstrainedQIndex> &) const override;
private:
    ConstrainedBodyIndex cb(int body) const { return index_[static_cast<size_t>(body)]; }
    void target(double t, double out[3]) const;
    void slide_parts(const State &s, Vec3 *d, Vec3 *e) const;
    // An angle input's rate (x: the constrained bodies' spatial velocities) or acceleration
    // (x: their accelerations): the body's, or body[0]'s minus body[1]'s, about Z.
    double angle_about_z(const Array_<SpatialVec, ConstrainedBodyIndex> &x) const;
    const Model &m_;
    bool motion_;
    std::vector<ConstrainedBodyIndex> index_; // linkage body -> constrained body
};

struct Model {
    const sx_linkage *L = nullptr;
    std::unique_ptr<sx_case> dc; // the drive law and the run control as a case (drive.c)
    MultibodySystem system;
    SimbodyMatterSubsystem matter;
    GeneralForceSubsystem forces;
    std::vector<MobilizedBody> body; // per linkage body; [0] the ground
    std::vector<TreeBody> tree;
    std::vector<int> order;          // bodies in tree order (parents first), ground excluded
    std::vector<JointMap> joint;
    std::vector<int> pass;             // per body: its PassThrough index, -1 for a body
    std::vector<PassThrough> passes;
    Constraint::Custom input; // the lock or the motion
    const InputEquation *input_eq = nullptr;
    const LinkLoads *loads = nullptr;
    bool motion = false;
    const sx_simbody_case_run *case_run = nullptr; // a scissor case's requests, or none
    // Motion mode: the input equation's force at the drive's site (true: the rows' reactions
    // and drive) or along its own gradient (false: while integrating). The motion is the
    // same (no degree of freedom is left: the constraints alone fix the accelerations), but
    // Simbody projects along the constraint forces, and an oblique projection (the drive's
    // site is not along the gradient) made the steps shrink without end on a fast profile
    // (the paper chain over 0.04 s: no step past t = 0.012 s at any accuracy).
    mutable bool drive_at_site = true;
    double lock_value = 0.0, lock_rate = 0.0; // the lock's target (InputEquation)
    int mobilities = 0, equations = 0, tree_joints = 0;
    std::string tree_text; // "crank:Pin(O) coupler:Pin(A) ..." for the summary

    Model() : matter(system), forces(system) {}
    const MobilizedBody &mb(int b) const { return body[static_cast<size_t>(b)]; }
    const sx_link_point &point(int p) const { return L->points[p]; }
    // a point's location, velocity, acceleration in the ground
    Vec3 point_at(const State &s, int p) const
    {
        return mb(point(p).body).findStationLocationInGround(s, local3(point(p).local));
    }
    // a prismatic joint's axis in the ground (the second member's frame)
    Vec3 axis_of(const State &s, const sx_link_joint &j) const
    {
        return mb(j.body[1]).getBodyRotation(s) * Vec3(j.axis[0], j.axis[1], 0);
    }
};

double body_phi(const Model &m, const State &s, int b)
{
    double phi = 0.0;
    while (b > 0) {
        const TreeBody &tb = m.tree[static_cast<size_t>(b)];
        phi += tb.phi_offset + (tb.rotates ? m.mb(b).getOneQ(s, 0) : 0.0);
        b = tb.parent;
    }
    return phi;
}

double body_omega(const Model &m, const State &s, int b)
{
    return b == 0 ? 0.0 : m.mb(b).getBodyAngularVelocity(s)[2];
}

// Where a point force at point p acts on the model: p's body and local position, or for a
// pass-through body M (p is at R's point, checked) X's point of R.
void force_site(const Model &m, int p, int *body, Vec3 *local)
{
    const int b = m.point(p).body;
    const int k = m.pass.empty() ? -1 : m.pass[static_cast<size_t>(b)];
    if (k < 0) {
        *body = b;
        *local = local3(m.point(p).local);
    } else {
        *body = m.passes[static_cast<size_t>(k)].x;
        *local = local3(m.point(m.passes[static_cast<size_t>(k)].x_point).local);
    }
}

// An axial force pair f along a prismatic joint's axis e (in the ground): on body[0] at its
// point (p0 in the ground), the reaction on body[1] at the same place (x1: body[1]'s frame).
template <class ApplyForce>
void axial_pair(const Model &m, const sx_link_joint &j, double f, const Vec3 &e, const Vec3 &p0,
                const Transform &x1, ApplyForce force)
{
    force(j.body[0], local3(m.point(j.point[0]).local), f * e);
    force(j.body[1], ~x1 * p0, -f * e);
}

// The drive's wrench at magnitude f into body forces (a load's or, motion mode, the
// constraint's), through the bodies' apply functions or a custom constraint's; frames(j, &e,
// &p0, &x1) gives a prismatic joint's axis, first point and second member's frame (from the
// mobilized bodies, or a constraint's own view of them).
template <class ApplyForce, class ApplyTorque, class Frames>
void drive_wrench(const Model &m, double f, ApplyForce force, ApplyTorque torque, Frames frames)
{
    const sx_link_drive &d = m.L->drive;
    switch (d.site) {
    case SX_DRIVE_SITE_NONE: break;
    case SX_DRIVE_SITE_POINT: {
        int b;
        Vec3 local;
        force_site(m, d.point, &b, &local);
        force(b, local, Vec3(f * d.direction[0], f * d.direction[1], 0));
        break;
    }
    case SX_DRIVE_SITE_JOINT: {
        const sx_link_joint &j = m.L->joints[d.joint];
        if (j.type == SX_LINK_REVOLUTE) {
            torque(j.body[0], f);
            torque(j.body[1], -f);
        } else { // along the axis on body[0] at its point, the reaction on body[1] there
            Vec3 e, p0;
            Transform x1;
            frames(j, &e, &p0, &x1);
            axial_pair(m, j, f, e, p0, x1, force);
        }
        break;
    }
    case SX_DRIVE_SITE_BODY: torque(d.body, f); break;
    }
}

// A prismatic joint's frames from the mobilized bodies of a realized state (drive_wrench).
auto body_frames(const Model &m, const State &s)
{
    return [&m, &s](const sx_link_joint &j, Vec3 *e, Vec3 *p0, Transform *x1) {
        *e = m.axis_of(s, j);
        *p0 = m.point_at(s, j.point[0]);
        *x1 = m.mb(j.body[1]).getBodyTransform(s);
    };
}

Real LinkLoads::applied_drive(Real t) const
{
    if (m_.L->drive.site == SX_DRIVE_SITE_NONE || m_.motion)
        return 0.0;
    return sx_drive_force(m_.dc.get(), t);
}

void LinkLoads::calcForce(const State &s, Vector_<SpatialVec> &bf, Vector_<Vec3> &,
                          Vector &) const
{
    const sx_linkage *L = m_.L;
    auto force = [&](int b, const Vec3 &station, const Vec3 &f) {
        if (b != 0)
            m_.mb(b).applyForceToBodyPoint(s, station, f, bf);
    };
    auto torque = [&](int b, double tau) {
        if (b != 0)
            m_.mb(b).applyBodyTorque(s, Vec3(0, 0, tau), bf);
    };
    for (int k = 0; k < L->load_count; k++) {
        const sx_link_load &ld = L->loads[k];
        switch (ld.type) {
        case SX_LOAD_POINT_FORCE:
            force(m_.point(ld.point[0]).body, local3(m_.point(ld.point[0]).local),
                  Vec3(ld.value[0], ld.value[1], 0));
            break;
        case SX_LOAD_BODY_TORQUE: torque(ld.body, ld.value[0]); break;
        case SX_LOAD_TORSION: {
            const sx_link_joint &j = L->joints[ld.joint];
            const double angle = body_phi(m_, s, j.body[0]) - body_phi(m_, s, j.body[1]);
            const double rate = body_omega(m_, s, j.body[0]) - body_omega(m_, s, j.body[1]);
            const double tau = -ld.stiffness * (angle - ld.free_value) - ld.damping * rate;
            torque(j.body[0], tau);
            torque(j.body[1], -tau);
            break;
        }
        case SX_LOAD_SPRING: {
            const sx_link_point &p0 = m_.point(ld.point[0]), &p1 = m_.point(ld.point[1]);
            const Vec3 r0 = m_.point_at(s, ld.point[0]), r1 = m_.point_at(s, ld.point[1]);
            const Vec3 v0 = m_.mb(p0.body).findStationVelocityInGround(s, local3(p0.local));
            const Vec3 v1 = m_.mb(p1.body).findStationVelocityInGround(s, local3(p1.local));
            const Vec3 d = r0 - r1;
            const double len = d.norm();
            if (!(len > 0.0))
                break; // no direction: the points coincide
            const Vec3 u = d / len;
            const double tension = ld.stiffness * (len - ld.free_value) + ld.damping * (~u * (v0 - v1));
            force(p0.body, local3(p0.local), -tension * u);
            force(p1.body, local3(p1.local), tension * u);
            break;
        }
        }
    }
    const double f = applied_drive(s.getTime());
    if (f != 0.0)
        drive_wrench(m_, f, force, torque, body_frames(m_, s));
}

Real LinkLoads::calcPotentialEnergy(const State &s) const
{
    const sx_linkage *L = m_.L;
    Real v = 0;
    for (int k = 0; k < L->load_count; k++) {
        const sx_link_load &ld = L->loads[k];
        if (ld.type == SX_LOAD_TORSION) {
            const sx_link_joint &j = L->joints[ld.joint];
            const double e =
                body_phi(m_, s, j.body[0]) - body_phi(m_, s, j.body[1]) - ld.free_value;
            v += 0.5 * ld.stiffness * e * e;
        } else if (ld.type == SX_LOAD_SPRING) {
            const double e =
                (m_.point_at(s, ld.point[0]) - m_.point_at(s, ld.point[1])).norm() - ld.free_value;
            v += 0.5 * ld.stiffness * e * e;
        }
    }
    return v;
}

// The power of the loads without a potential here: constant forces and torques, the
// dampers (their loss), the drive.
Real LinkLoads::power(const State &s) const
{
    const sx_linkage *L = m_.L;
    Real p = 0;
    auto force = [&](int b, const Vec3 &station, const Vec3 &f) {
        if (b != 0)
            p += ~f * m_.mb(b).findStationVelocityInGround(s, station);
    };
    auto torque = [&](int b, double tau) { p += tau * body_omega(m_, s, b); };
    for (int k = 0; k < L->load_count; k++) {
        const sx_link_load &ld = L->loads[k];
        switch (ld.type) {
        case SX_LOAD_POINT_FORCE:
            force(m_.point(ld.point[0]).body, local3(m_.point(ld.point[0]).local),
                  Vec3(ld.value[0], ld.value[1], 0));
            break;
        case SX_LOAD_BODY_TORQUE: torque(ld.body, ld.value[0]); break;
        case SX_LOAD_TORSION: {
            const sx_link_joint &j = L->joints[ld.joint];
            const double rate = body_omega(m_, s, j.body[0]) - body_omega(m_, s, j.body[1]);
            p -= ld.damping * rate * rate;
            break;
        }
        case SX_LOAD_SPRING: {
            if (ld.damping == 0.0)
                break;
            const sx_link_point &p0 = m_.point(ld.point[0]), &p1 = m_.point(ld.point[1]);
            const Vec3 d = m_.point_at(s, ld.point[0]) - m_.point_at(s, ld.point[1]);
            const double len = d.norm();
            if (!(len > 0.0))
                break;
            const Vec3 v0 = m_.mb(p0.body).findStationVelocityInGround(s, local3(p0.local));
            const Vec3 v1 = m_.mb(p1.body).findStationVelocityInGround(s, local3(p1.local));
            const double dlen = ~(d / len) * (v0 - v1);
            p -= ld.damping * dlen * dlen;
            break;
        }
        }
    }
    const double f = applied_drive(s.getTime());
    if (f != 0.0)
        drive_wrench(m_, f, force, torque, body_frames(m_, s));
    return p;
}

InputEquation::InputEquation(SimbodyMatterSubsystem &matter, const Model &m, bool motion)
    : Implementation(matter, 1, 0, 0), m_(m), motion_(motion)
{
    // the ground first: the constraint's ancestor frame is the ground
    index_.assign(static_cast<size_t>(m.L->body_count), ConstrainedBodyIndex());
    index_[0] = addConstrainedBody(matter.Ground());
    auto add = [&](int b) {
        if (!index_[static_cast<size_t>(b)].isValid())
            index_[static_cast<size_t>(b)] = addConstrainedBody(m.mb(b));
    };
    const sx_link_input &in = m.L->input;
    if (in.kind == SX_INPUT_BODY_ANGLE) {
        add(in.index);
    } else {
        add(m.L->joints[in.index].body[0]);
        add(m.L->joints[in.index].body[1]);
    }
    if (motion) {
        const sx_link_drive &d = m.L->drive;
        if (d.site == SX_DRIVE_SITE_POINT) {
            int b;
            Vec3 local;
            force_site(m, d.point, &b, &local);
            add(b);
        } else if (d.site == SX_DRIVE_SITE_JOINT) {
            add(m.L->joints[d.joint].body[0]);
            add(m.L->joints[d.joint].body[1]);
        } else if (d.site == SX_DRIVE_SITE_BODY) {
            add(d.body);
        }
    }
}

void InputEquation::target(double t, double out[3]) const
{
    if (motion_) {
        sx_motion_eval(m_.dc.get(), t, &out[0], &out[1], &out[2]);
    } else {
        out[0] = m_.lock_value;
        out[1] = m_.lock_rate;
        out[2] = 0.0;
    }
}

double InputEquation::angle_about_z(const Array_<SpatialVec, ConstrainedBodyIndex> &x) const
{
    const sx_link_input &in = m_.L->input;
    if (in.kind == SX_INPUT_BODY_ANGLE)
        return x[cb(in.index)][0][2];
    const sx_link_joint &j = m_.L->joints[in.index];
    return x[cb(j.body[0])][0][2] - x[cb(j.body[1])][0][2];
}

// A slide input: d = p0 - p1 and the line's direction e, both in the ground.
void InputEquation::slide_parts(const State &s, Vec3 *d, Vec3 *e) const
{
    const sx_link_joint &j = m_.L->joints[m_.L->input.index];
    const ConstrainedBodyIndex b0 = cb(j.body[0]), b1 = cb(j.body[1]);
    *d = findStationLocationFromState(s, b0, local3(m_.point(j.point[0]).local)) -
         findStationLocationFromState(s, b1, local3(m_.point(j.point[1]).local));
    *e = getBodyRotationFromState(s, b1) * Vec3(j.axis[0], j.axis[1], 0);
}

void InputEquation::calcPositionErrors(const State &s,
                                       const Array_<Transform, ConstrainedBodyIndex> &x,
                                       const Array_<Real, ConstrainedQIndex> &,
                                       Array_<Real> &perr) const
{
    const sx_link_input &in = m_.L->input;
    double tg[3];
    target(s.getTime(), tg);
    if (in.kind == SX_INPUT_BODY_ANGLE) {
        perr[0] = wrap_pi(frame_angle(x[cb(in.index)].R()) - tg[0]);
    } else if (in.kind == SX_INPUT_JOINT_ANGLE) {
        const sx_link_joint &j = m_.L->joints[in.index];
        perr[0] = wrap_pi(frame_angle(x[cb(j.body[0])].R()) - frame_angle(x[cb(j.body[1])].R()) -
                          tg[0]);
    } else {
        const sx_link_joint &j = m_.L->joints[in.index];
        const Vec3 d = findStationLocation(x, cb(j.body[0]), local3(m_.point(j.point[0]).local)) -
                       findStationLocation(x, cb(j.body[1]), local3(m_.point(j.point[1]).local));
        const Vec3 e = x[cb(j.body[1])].R() * Vec3(j.axis[0], j.axis[1], 0);
        perr[0] = ~d * e - tg[0];
    }
}

void InputEquation::calcPositionDotErrors(const State &s,
                                          const Array_<SpatialVec, ConstrainedBodyIndex> &v,
                                          const Array_<Real, ConstrainedQIndex> &,
                                          Array_<Real> &pverr) const
{
    const sx_link_input &in = m_.L->input;
    double tg[3];
    target(s.getTime(), tg);
    if (in.kind != SX_INPUT_JOINT_SLIDE) {
        pverr[0] = angle_about_z(v) - tg[1];
    } else {
        const sx_link_joint &j = m_.L->joints[in.index];
        Vec3 d, e;
        slide_parts(s, &d, &e);
        const Vec3 dv = findStationVelocity(s, v, cb(j.body[0]), local3(m_.point(j.point[0]).local)) -
                        findStationVelocity(s, v, cb(j.body[1]), local3(m_.point(j.point[1]).local));
        const Vec3 w1 = v[cb(j.body[1])][0];
        pverr[0] = ~dv * e + ~d * (w1 % e) - tg[1];
    }
}

void InputEquation::calcPositionDotDotErrors(const State &s,
                                             const Array_<SpatialVec, ConstrainedBodyIndex> &a,
                                             const Array_<Real, ConstrainedQIndex> &,
                                             Array_<Real> &paerr) const
{
    const sx_link_input &in = m_.L->input;
    double tg[3];
    target(s.getTime(), tg);
    if (in.kind != SX_INPUT_JOINT_SLIDE) {
        paerr[0] = angle_about_z(a) - tg[2];
    } else {
        const sx_link_joint &j = m_.L->joints[in.index];
        const ConstrainedBodyIndex b0 = cb(j.body[0]), b1 = cb(j.body[1]);
        const Vec3 l0 = local3(m_.point(j.point[0]).local), l1 = local3(m_.point(j.point[1]).local);
        Vec3 d, e;
        slide_parts(s, &d, &e);
        const Vec3 dv = findStationVelocityFromState(s, b0, l0) - findStationVelocityFromState(s, b1, l1);
        const Vec3 da = findStationAcceleration(s, a, b0, l0) - findStationAcceleration(s, a, b1, l1);
        const Vec3 w1 = getBodyAngularVelocityFromState(s, b1), al1 = a[b1][0];
        paerr[0] = ~da * e + 2.0 * (~dv * (w1 % e)) + ~d * (al1 % e + w1 % (w1 % e)) - tg[2];
    }
}

void InputEquation::addInPositionConstraintForces(
    const State &s, const Array_<Real> &lambda,
    Array_<SpatialVec, ConstrainedBodyIndex> &body_forces, Array_<Real, ConstrainedQIndex> &) const
{
    const double f = lambda[0];
    auto force = [&](int b, const Vec3 &station, const Vec3 &fv) {
        addInStationForce(s, cb(b), station, fv, body_forces);
    };
    auto torque = [&](int b, double tau) { addInBodyTorque(s, cb(b), Vec3(0, 0, tau), body_forces); };
    // a prismatic joint's frames as the constraint sees its bodies
    auto frames = [&](const sx_link_joint &j, Vec3 *e, Vec3 *p0, Transform *x1) {
        *e = getBodyRotationFromState(s, cb(j.body[1])) * Vec3(j.axis[0], j.axis[1], 0);
        *p0 = findStationLocationFromState(s, cb(j.body[0]), local3(m_.point(j.point[0]).local));
        *x1 = getBodyTransformFromState(s, cb(j.body[1]));
    };
    if (motion_ && m_.drive_at_site) { // the multiplier is (minus) the drive's magnitude
        drive_wrench(m_, f, force, torque, frames);
        return;
    }
    const sx_link_input &in = m_.L->input; // the lock: the equation's gradient
    if (in.kind == SX_INPUT_BODY_ANGLE) {
        torque(in.index, f);
    } else if (in.kind == SX_INPUT_JOINT_ANGLE) {
        const sx_link_joint &j = m_.L->joints[in.index];
        torque(j.body[0], f);
        torque(j.body[1], -f);
    } else { // the slide: along the axis on body[0] at its point, the reaction on body[1] there
        const sx_link_joint &j = m_.L->joints[in.index];
        Vec3 e, p0;
        Transform x1;
        frames(j, &e, &p0, &x1);
        axial_pair(m_, j, f, e, p0, x1, force);
    }
}

// ---------------------------------------------------------------- building the model

bool massless(const sx_link_body &b)
{
    return !(b.mass > 0.0);
}

// The held angle of a fixed joint or a slide block: the file's, else the poses'.
double held_angle(const sx_linkage *L, const sx_link_joint &j)
{
    return std::isnan(j.angle) ? L->bodies[j.body[0]].pose[2] - L->bodies[j.body[1]].pose[2]
                               : j.angle;
}

// The spanning tree: the ground's joints first (every body on the ground hangs from it),
// then depth first from each of those bodies over the joints in file order. Depth first
// follows a chain of bodies (the scissor chain: a_1, b_1, a_2, b_2, ... as docs/model.md
// draws it), so that a loop closure joins bodies a few mobilizers apart: the paper chain's
// top hinges i_t2 close loops of four bodies, where breadth first (b_1 and b_2 both on
// a_1) closed the pivots k_t across the tree, through a_1, and cost 7 % more per step
// (callgrind, Simbody's integrator alone) for the same figures. A massless body's other
// joints are taken right after it (depth first does that), so that it has a massive body
// outboard: Simbody's articulated inertias would be singular at a massless leaf.
sx_status choose_tree(const sx_linkage *L, const std::vector<int> &pass,
                      std::vector<TreeBody> &tree, std::vector<int> &order, char *err,
                      size_t errlen)
{
    tree.assign(static_cast<size_t>(L->body_count), TreeBody());
    order.clear();
    std::vector<char> seen(static_cast<size_t>(L->body_count), 0);
    for (int b = 1; b < L->body_count; b++)
        seen[static_cast<size_t>(b)] = pass[static_cast<size_t>(b)] >= 0; // not a body here
    seen[0] = 1;
    // the other member o of joint k if it joins body b to a new body (o then hangs from b)
    auto new_neighbour = [&](int b, int k) {
        const sx_link_joint &j = L->joints[k];
        if ((j.body[0] != b && j.body[1] != b) || pass[static_cast<size_t>(j.body[0])] >= 0 ||
            pass[static_cast<size_t>(j.body[1])] >= 0)
            return -1; // not b's, or a pass-through body's
        const int o = j.body[0] == b ? j.body[1] : j.body[0];
        if (seen[static_cast<size_t>(o)])
            return -1;
        seen[static_cast<size_t>(o)] = 1;
        tree[static_cast<size_t>(o)].parent = b;
        tree[static_cast<size_t>(o)].joint = k;
        order.push_back(o);
        return o;
    };
    std::vector<int> on_ground;
    for (int k = 0; k < L->joint_count; k++) {
        const int o = new_neighbour(0, k);
        if (o >= 0)
            on_ground.push_back(o);
    }
    for (int root : on_ground) {
        // depth first: each new neighbour of a body visited before the body's next joint
        std::vector<std::pair<int, int>> stack{{root, 0}}; // (body, its next joint to look at)
        while (!stack.empty()) {
            const int b = stack.back().first;
            int found = -1;
            while (found < 0 && stack.back().second < L->joint_count)
                found = new_neighbour(b, stack.back().second++);
            if (found >= 0)
                stack.emplace_back(found, 0); // visited before b's next joint
            else
                stack.pop_back();
        }
    }
    for (int b = 1; b < L->body_count; b++) {
        if (!seen[static_cast<size_t>(b)]) {
            snprintf(err, errlen,
                     "simbody: body '%s' is not joined to the ground by any chain of joints",
                     L->bodies[b].name);
            return SX_ERR_INPUT;
        }
    }
    for (int b = 1; b < L->body_count; b++) { // a massless body needs a massive one outboard
        if (!massless(L->bodies[b]) || pass[static_cast<size_t>(b)] >= 0)
            continue;
        bool carried = false;
        for (int o = 1; o < L->body_count && !carried; o++) {
            if (massless(L->bodies[o]))
                continue;
            for (int a = tree[static_cast<size_t>(o)].parent; a > 0; a = tree[static_cast<size_t>(a)].parent)
                carried = carried || a == b;
        }
        if (!carried) {
            snprintf(err, errlen,
                     "simbody: body '%s' has no mass and no massive body outboard of it in the "
                     "spanning tree of mobilizers: Simbody's articulated-body dynamics is "
                     "singular at a massless leaf (give it a mass)",
                     L->bodies[b].name);
            return SX_ERR_INPUT;
        }
    }
    return SX_OK;
}

// The pass-through bodies (PassThrough above) of L into m->passes and m->pass.
void find_pass_through(Model &m)
{
    const sx_linkage *L = m.L;
    m.pass.assign(static_cast<size_t>(L->body_count), -1);
    for (int b = 1; b < L->body_count; b++) {
        const sx_link_body &body = L->bodies[b];
        if (body.mass != 0.0 || body.inertia != 0.0)
            continue;
        PassThrough pt;
        pt.body = b;
        int count = 0;
        bool ok = true;
        for (int k = 0; k < L->joint_count; k++) {
            const sx_link_joint &j = L->joints[k];
            if (j.body[0] != b && j.body[1] != b)
                continue;
            count++;
            const int me = j.body[0] == b ? 0 : 1;
            if (j.type == SX_LINK_REVOLUTE && pt.joint_r < 0) {
                pt.joint_r = k;
                pt.x = j.body[1 - me];
                pt.x_point = j.point[1 - me];
                pt.m_point_r = j.point[me];
            } else if (j.type == SX_LINK_PRISMATIC && j.keep_angle && pt.joint_g < 0) {
                pt.joint_g = k;
                pt.y = j.body[1 - me];
                pt.sign = me == 0 ? 1.0 : -1.0;
                pt.held = held_angle(L, j);
            } else {
                ok = false;
            }
        }
        ok = ok && count == 2 && pt.joint_r >= 0 && pt.joint_g >= 0 && pt.x != b && pt.y != b &&
             pt.x != 0 && m.pass[static_cast<size_t>(pt.x)] < 0 && m.pass[static_cast<size_t>(pt.y)] < 0;
        for (int k = 0; ok && k < L->load_count; k++) { // no load of its own
            const sx_link_load &ld = L->loads[k];
            ok = !(ld.type == SX_LOAD_BODY_TORQUE && ld.body == b) &&
                 !(ld.type == SX_LOAD_TORSION && (ld.joint == pt.joint_r || ld.joint == pt.joint_g)) &&
                 !((ld.type == SX_LOAD_POINT_FORCE || ld.type == SX_LOAD_SPRING) &&
                   (L->points[ld.point[0]].body == b ||
                    (ld.type == SX_LOAD_SPRING && L->points[ld.point[1]].body == b)));
        }
        const sx_link_input &in = L->input;
        ok = ok && !(in.kind == SX_INPUT_BODY_ANGLE && in.index == b) &&
             !(in.kind != SX_INPUT_BODY_ANGLE && (in.index == pt.joint_r || in.index == pt.joint_g));
        const sx_link_drive &d = L->drive;
        if (ok && d.site == SX_DRIVE_SITE_POINT && L->points[d.point].body == b) {
            const double *a = L->points[d.point].local, *r = L->points[pt.m_point_r].local;
            ok = a[0] == r[0] && a[1] == r[1]; // the drive at R's point: passed to X there
        }
        ok = ok && !(d.site == SX_DRIVE_SITE_BODY && d.body == b) &&
             !(d.site == SX_DRIVE_SITE_JOINT && (d.joint == pt.joint_r || d.joint == pt.joint_g));
        if (ok) {
            m.pass[static_cast<size_t>(b)] = static_cast<int>(m.passes.size());
            m.passes.push_back(pt);
        }
    }
}

// The line of a pass-through body's X point in Y's frame: a point and the direction.
void pass_line(const Model &m, const PassThrough &pt, Vec3 *base, Vec3 *dir)
{
    const sx_link_joint &g = m.L->joints[pt.joint_g];
    const Vec3 pr = local3(m.point(pt.m_point_r).local);
    const Rotation r_a(pt.held, ZAxis);
    if (pt.sign > 0) { // M is G's first member: its point on Y's line, M turned by +held
        const Vec3 pg = local3(m.point(g.point[0]).local);
        *base = local3(m.point(g.point[1]).local) + r_a * (pr - pg);
        *dir = Vec3(g.axis[0], g.axis[1], 0);
    } else { // the line is M's, Y's point on it, M turned by -held from Y
        const Vec3 p1 = local3(m.point(g.point[1]).local);
        const Rotation r_m(-pt.held, ZAxis);
        *base = local3(m.point(g.point[0]).local) + r_m * (pr - p1);
        *dir = r_m * Vec3(g.axis[0], g.axis[1], 0);
    }
}

// A pass-through body's point p (local on M) in the ground: location, velocity, acceleration.
void pass_point(const Model &m, const State &s, const PassThrough &pt, const Vec3 &p,
                Vec3 *x, Vec3 *v, Vec3 *a, double phi_y_plus)
{
    const MobilizedBody &bx = m.mb(pt.x), &by = m.mb(pt.y);
    const Vec3 xq = local3(m.point(pt.x_point).local);
    const Vec3 d = Rotation(phi_y_plus, ZAxis) * (p - local3(m.point(pt.m_point_r).local));
    const Vec3 w = pt.y == 0 ? Vec3(0) : by.getBodyAngularVelocity(s);
    *x = bx.findStationLocationInGround(s, xq) + d;
    if (v != nullptr)
        *v = bx.findStationVelocityInGround(s, xq) + w % d;
    if (a != nullptr) {
        const Vec3 al = pt.y == 0 ? Vec3(0) : by.getBodyAngularAcceleration(s);
        *a = bx.findStationAccelerationInGround(s, xq) + al % d + w % (w % d);
    }
}

Body::Rigid rigid_body(const sx_link_body &b)
{
    // planar: only Izz acts; Ixx = Iyy = Izz keeps the inertia physical
    const Inertia about_com(b.inertia, b.inertia, b.inertia);
    const Vec3 com(b.com[0], b.com[1], 0);
    return Body::Rigid(MassProperties(b.mass, com, about_com.shiftFromMassCenter(com, b.mass)));
}

Transform frame_at(const double p[2], double angle)
{
    return Transform(Rotation(angle, ZAxis), local3(p));
}

// One tree joint: the mobilizer of child c on parent p (p already built).
void add_mobilizer(Model &m, int c)
{
    const sx_linkage *L = m.L;
    TreeBody &tb = m.tree[static_cast<size_t>(c)];
    const int p = tb.parent;
    const sx_link_joint &j = L->joints[tb.joint];
    const bool child_first = j.body[0] == c; // the child is the joint's first member
    const double *pp = L->points[j.point[child_first ? 1 : 0]].local; // on the parent
    const double *pc = L->points[j.point[child_first ? 0 : 1]].local; // on the child
    const Body::Rigid rb = rigid_body(L->bodies[c]);
    JointMap &jm = m.joint[static_cast<size_t>(tb.joint)];
    jm.child = c;
    MobilizedBody &parent = m.body[static_cast<size_t>(p)];
    switch (j.type) {
    case SX_LINK_REVOLUTE:
        m.body[static_cast<size_t>(c)] =
            MobilizedBody::Pin(parent, frame_at(pp, 0), rb, frame_at(pc, 0));
        jm.tree = TreeKind::Pin;
        tb.rotates = true;
        m.mobilities += 1;
        break;
    case SX_LINK_FIXED: {
        // phi(child) = phi(parent) + alpha_F - alpha_M, held = phi(b0) - phi(b1)
        const double a = held_angle(L, j), rel = child_first ? a : -a;
        m.body[static_cast<size_t>(c)] =
            MobilizedBody::Weld(parent, frame_at(pp, rel), rb, frame_at(pc, 0));
        jm.tree = TreeKind::Weld;
        tb.phi_offset = rel;
        break;
    }
    case SX_LINK_PRISMATIC:
        if (j.keep_angle) {
            // X of F and of M along the line (its direction alpha in body[1]'s frame)
            const double alpha = std::atan2(j.axis[1], j.axis[0]), a = held_angle(L, j);
            const double alpha_p = child_first ? alpha : alpha - a;
            const double alpha_c = child_first ? alpha - a : alpha;
            m.body[static_cast<size_t>(c)] = MobilizedBody::Slider(
                parent, frame_at(pp, alpha_p), rb, frame_at(pc, alpha_c));
            jm.tree = TreeKind::Slider;
            tb.phi_offset = alpha_p - alpha_c;
            m.mobilities += 1;
        } else { // a pin in a slot: free in the plane, the slot a PointInPlane (below)
            m.body[static_cast<size_t>(c)] =
                MobilizedBody::Planar(parent, frame_at(pp, 0), rb, frame_at(pc, 0));
            jm.tree = TreeKind::Planar;
            tb.rotates = true;
            m.mobilities += 3;
        }
        break;
    }
    m.tree_joints++;
}

// The equations of joint k that the tree does not give, as constraints.
void add_closure(Model &m, int k)
{
    const sx_link_joint &j = m.L->joints[k];
    JointMap &jm = m.joint[static_cast<size_t>(k)];
    MobilizedBody &b0 = m.body[static_cast<size_t>(j.body[0])], &b1 = m.body[static_cast<size_t>(j.body[1])];
    const Vec3 p0 = local3(m.point(j.point[0]).local), p1 = local3(m.point(j.point[1]).local);
    if (jm.tree == TreeKind::Planar) { // the slot of a Planar mobilizer
        const UnitVec3 n(Vec3(-j.axis[1], j.axis[0], 0));
        jm.closure.push_back(Constraint::PointInPlane(b1, n, ~n * p1, b0, p0));
        m.equations += 1;
        return;
    }
    if (jm.tree != TreeKind::None || m.pass[static_cast<size_t>(j.body[0])] >= 0 ||
        m.pass[static_cast<size_t>(j.body[1])] >= 0)
        return; // a tree joint, or a pass-through body's (its line below)
    // the constant relative angle phi(b0) - phi(b1) = a: body[0]'s X perpendicular to the
    // body[1] vector at angle a - pi/2 (ConstantAngle's default right angle, well
    // conditioned)
    auto keep_angle = [&](double a) {
        const double beta = a - 0.5 * Pi;
        jm.closure.push_back(Constraint::ConstantAngle(
            b1, UnitVec3(Vec3(std::cos(beta), std::sin(beta), 0)), b0, UnitVec3(XAxis)));
        m.equations += 1;
    };
    switch (j.type) {
    case SX_LINK_REVOLUTE: // a line along Z: the two in-plane equations only
        jm.closure.push_back(Constraint::PointOnLine(b1, UnitVec3(ZAxis), p1, b0, p0));
        m.equations += 2;
        break;
    case SX_LINK_PRISMATIC: {
        const UnitVec3 n(Vec3(-j.axis[1], j.axis[0], 0));
        jm.closure.push_back(Constraint::PointInPlane(b1, n, ~n * p1, b0, p0));
        m.equations += 1;
        if (j.keep_angle)
            keep_angle(held_angle(m.L, j));
        break;
    }
    case SX_LINK_FIXED:
        jm.closure.push_back(Constraint::PointOnLine(b1, UnitVec3(ZAxis), p1, b0, p0));
        m.equations += 2;
        keep_angle(held_angle(m.L, j));
        break;
    }
}

const char *tree_kind_name(TreeKind k)
{
    switch (k) {
    case TreeKind::Pin: return "Pin";
    case TreeKind::Slider: return "Slider";
    case TreeKind::Planar: return "Planar+PointInPlane";
    case TreeKind::Weld: return "Weld";
    case TreeKind::None: break;
    }
    return "constraint";
}

sx_status build(const sx_linkage *L, std::unique_ptr<Model> *out, char *err, size_t errlen)
{
    auto m = std::make_unique<Model>();
    m->L = L;
    m->dc = std::make_unique<sx_case>(); // the drive law and run control as a case
    sx_status dst = sx_linkage_drive_case(L, m->dc.get(), err, errlen);
    if (dst != SX_OK) {
        return dst;
    }
    m->motion = L->drive.mode == SX_DRIVE_MOTION;
    if (m->motion && L->drive.site == SX_DRIVE_SITE_NONE) {
        snprintf(err, errlen, "simbody: drive: mode = motion needs a drive site (at, joint or "
                              "body) for the inverse dynamics' force");
        return SX_ERR_INPUT;
    }
    find_pass_through(*m);
    sx_status st = choose_tree(L, m->pass, m->tree, m->order, err, errlen);
    if (st != SX_OK && !m->passes.empty()) { // X reached only through M: keep M a body
        m->passes.clear();
        m->pass.assign(static_cast<size_t>(L->body_count), -1);
        st = choose_tree(L, m->pass, m->tree, m->order, err, errlen);
    }
    if (st != SX_OK)
        return st;
    m->body.resize(static_cast<size_t>(L->body_count));
    m->body[0] = m->matter.Ground();
    m->joint.resize(static_cast<size_t>(L->joint_count));
    for (int c : m->order)
        add_mobilizer(*m, c);
    for (int k = 0; k < L->joint_count; k++)
        add_closure(*m, k);
    for (PassThrough &pt : m->passes) { // X's point on the line carried into Y's frame
        Vec3 base, dir;
        pass_line(*m, pt, &base, &dir);
        const UnitVec3 n(Vec3(-dir[1], dir[0], 0));
        pt.line = Constraint::PointInPlane(m->body[static_cast<size_t>(pt.y)], n, ~n * base,
                                           m->body[static_cast<size_t>(pt.x)],
                                           local3(L->points[pt.x_point].local));
        m->equations += 1;
    }
    if (m->mobilities - m->equations != 1) {
        snprintf(err, errlen,
                 "simbody: not one degree of freedom: the spanning tree has %d mobilities and "
                 "the loop closures %d equations (%d degrees of freedom); expected 1",
                 m->mobilities, m->equations, m->mobilities - m->equations);
        return SX_ERR_INPUT;
    }
    if (L->gravity[0] != 0.0 || L->gravity[1] != 0.0)
        Force::UniformGravity(m->forces, m->matter, Vec3(L->gravity[0], L->gravity[1], 0));
    auto *loads = new LinkLoads(*m, m->forces);
    m->loads = loads;
    Force::Custom(m->forces, loads);
    auto *eq = new InputEquation(m->matter, *m, m->motion);
    m->input_eq = eq;
    m->input = Constraint::Custom(eq);
    for (int c : m->order) {
        const TreeBody &tb = m->tree[static_cast<size_t>(c)];
        char part[192];
        snprintf(part, sizeof part, "%s%s on %s: %s(%s)", m->tree_text.empty() ? "" : "; ",
                 L->bodies[c].name, L->bodies[tb.parent].name,
                 tree_kind_name(m->joint[static_cast<size_t>(tb.joint)].tree),
                 L->joints[tb.joint].name);
        m->tree_text += part;
    }
    for (const PassThrough &pt : m->passes) {
        char part[192];
        snprintf(part, sizeof part, "; %s not a body: %s's %s on %s's line (PointInPlane)",
                 L->bodies[pt.body].name, L->bodies[pt.x].name, L->points[pt.x_point].name,
                 L->bodies[pt.y].name);
        m->tree_text += part;
    }
    m->system.realizeTopology();
    *out = std::move(m);
    return SX_OK;
}

// The input's value (continuous), rate and acceleration of a state realized to Acceleration
// (rate: Velocity).
void input_of(const Model &m, const State &s, int level, double out[3])
{
    const sx_link_input &in = m.L->input;
    out[0] = out[1] = out[2] = 0.0;
    if (in.kind == SX_INPUT_BODY_ANGLE) {
        out[0] = body_phi(m, s, in.index);
        if (level >= 1)
            out[1] = body_omega(m, s, in.index);
        if (level >= 2)
            out[2] = m.mb(in.index).getBodyAngularAcceleration(s)[2];
        return;
    }
    const sx_link_joint &j = m.L->joints[in.index];
    const MobilizedBody &b0 = m.mb(j.body[0]), &b1 = m.mb(j.body[1]);
    if (in.kind == SX_INPUT_JOINT_ANGLE) {
        out[0] = body_phi(m, s, j.body[0]) - body_phi(m, s, j.body[1]);
        if (level >= 1)
            out[1] = body_omega(m, s, j.body[0]) - body_omega(m, s, j.body[1]);
        if (level >= 2)
            out[2] = b0.getBodyAngularAcceleration(s)[2] - b1.getBodyAngularAcceleration(s)[2];
        return;
    }
    const Vec3 l0 = local3(m.point(j.point[0]).local), l1 = local3(m.point(j.point[1]).local);
    const Vec3 d = b0.findStationLocationInGround(s, l0) - b1.findStationLocationInGround(s, l1);
    const Vec3 e = m.axis_of(s, j);
    out[0] = ~d * e;
    if (level < 1)
        return;
    const Vec3 dv = b0.findStationVelocityInGround(s, l0) - b1.findStationVelocityInGround(s, l1);
    const Vec3 w1 = b1.getBodyAngularVelocity(s);
    out[1] = ~dv * e + ~d * (w1 % e);
    if (level < 2)
        return;
    const Vec3 da =
        b0.findStationAccelerationInGround(s, l0) - b1.findStationAccelerationInGround(s, l1);
    const Vec3 al1 = b1.getBodyAngularAcceleration(s);
    out[2] = ~da * e + 2.0 * (~dv * (w1 % e)) + ~d * (al1 % e + w1 % (w1 % e));
}

// The tree's q's from the pose guesses (the loops still open).
void tree_q_from_poses(const Model &m, State &s)
{
    const sx_linkage *L = m.L;
    for (int c : m.order) {
        const TreeBody &tb = m.tree[static_cast<size_t>(c)];
        const sx_link_joint &j = L->joints[tb.joint];
        const sx_link_body &bc = L->bodies[c], &bp = L->bodies[tb.parent];
        const double rel = bc.pose[2] - bp.pose[2];
        const JointMap &jm = m.joint[static_cast<size_t>(tb.joint)];
        const bool child_first = j.body[0] == c;
        const double *pp = L->points[j.point[child_first ? 1 : 0]].local;
        const double *pc = L->points[j.point[child_first ? 0 : 1]].local;
        // the child's point and the parent's, in the ground from the guesses
        auto world = [&](const sx_link_body &b, const double *p) {
            return Vec3(b.pose[0] + std::cos(b.pose[2]) * p[0] - std::sin(b.pose[2]) * p[1],
                        b.pose[1] + std::sin(b.pose[2]) * p[0] + std::cos(b.pose[2]) * p[1], 0);
        };
        const Vec3 gap = world(bc, pc) - world(bp, pp);
        if (jm.tree == TreeKind::Pin) {
            m.mb(c).setOneQ(s, 0, rel);
        } else if (jm.tree == TreeKind::Planar) {
            const Vec3 in_parent = Rotation(-bp.pose[2], ZAxis) * gap;
            m.mb(c).setOneQ(s, 0, rel);
            m.mb(c).setOneQ(s, 1, in_parent[0]);
            m.mb(c).setOneQ(s, 2, in_parent[1]);
        } else if (jm.tree == TreeKind::Slider) {
            const double alpha = std::atan2(j.axis[1], j.axis[0]), a = held_angle(L, j);
            const double alpha_p = child_first ? alpha : alpha - a;
            const double ang = bp.pose[2] + alpha_p;
            m.mb(c).setOneQ(s, 0, std::cos(ang) * gap[0] + std::sin(ang) * gap[1]);
        }
    }
}

// The loops closed by Simbody's Assembler from the tree's q's with the input locked (then
// projected to 1e-15); an open joint is one line naming it.
sx_status assemble(Model &m, State &s, char *err, size_t errlen)
{
    const sx_linkage *L = m.L;
    m.lock_value = L->input.value;
    m.lock_rate = L->input.rate;
    // the equation enabled (the lock, or the motion at t = 0) for the assembly
    m.system.realize(s, Stage::Time);
    Assembler assembler(m.system);
    assembler.setErrorTolerance(1e-13);
    assembler.setAccuracy(1e-14);
    assembler.initialize(s);
    bool converged = true;
    try {
        assembler.assemble();
    } catch (const std::exception &) { // its best attempt is kept: the joint left open below
        converged = false;
    }
    { // the q's back through the mobilizers (not updateFromInternalState: see set_speeds)
        const Vector &q = assembler.getInternalState().getQ();
        for (int c : m.order) {
            const MobilizedBody &b = m.mb(c);
            const int first = b.getFirstQIndex(s);
            for (int i = 0; i < b.getNumQ(s); i++)
                b.setOneQ(s, MobilizerQIndex(i), q[first + i]);
        }
    }
    m.system.realize(s, Stage::Position);
    if (converged) {
        try {
            m.system.projectQ(s, 1e-15);
        } catch (const std::exception &) {
            converged = false;
        }
        m.system.realize(s, Stage::Position);
    }
    double qerr = 0;
    for (int i = 0; i < s.getQErr().size(); i++)
        qerr = std::max(qerr, std::fabs(s.getQErr()[i]));
    if (!converged || !(qerr <= 1e-9)) { // name the joint that stays open the most
        int worst = -1;
        double open = 0.0;
        for (int k = 0; k < L->joint_count; k++) {
            for (const Constraint &con : m.joint[static_cast<size_t>(k)].closure) {
                const Vector e = con.getPositionErrorsAsVector(s);
                for (int i = 0; i < e.size(); i++) {
                    if (std::fabs(e[i]) > open) {
                        open = std::fabs(e[i]);
                        worst = k;
                    }
                }
            }
        }
        for (const PassThrough &pt : m.passes) {
            const Vector e = pt.line.getPositionErrorsAsVector(s);
            if (e.size() > 0 && std::fabs(e[0]) > open) {
                open = std::fabs(e[0]);
                worst = pt.joint_g;
            }
        }
        snprintf(err, errlen,
                 "simbody: cannot assemble the initial configuration at input = %.17g: joint "
                 "'%s' stays open by %.3g after Simbody's Assembler from the given poses; "
                 "check the joints' points and the pose guesses",
                 L->input.value, worst >= 0 ? L->joints[worst].name : "(the input)",
                 worst >= 0 ? open : qerr);
        return SX_ERR_INPUT;
    }
    return SX_OK;
}

// The initial state: the tree's q's from the pose guesses, assembled with the input locked
// at its value, the speeds from the input's rate (the velocity constraints and the lock: a
// square linear system, solved exactly).
sx_status initial_state(Model &m, State *out, char *err, size_t errlen)
{
    const sx_linkage *L = m.L;
    State s = m.system.getDefaultState();
    tree_q_from_poses(m, s);
    sx_status st = assemble(m, s, err, errlen);
    if (st != SX_OK)
        return st;
    // the speeds: G u = -(the velocity errors at u = 0), the lock's row included
    // (the speeds through the mobilizers: State's own inline setters instantiate Simbody
    // header code that differs from the installed library's and crashes it)
    auto set_speeds = [&](const Vector *u) {
        for (int c : m.order) {
            const MobilizedBody &b = m.mb(c);
            const int first = b.getFirstUIndex(s);
            for (int i = 0; i < b.getNumU(s); i++)
                b.setOneU(s, MobilizerUIndex(i), u != nullptr ? (*u)[first + i] : 0.0);
        }
    };
    set_speeds(nullptr);
    m.system.realize(s, Stage::Velocity);
    const Vector verr0 = s.getUErr();
    Matrix G;
    m.matter.calcG(s, G);
    if (G.nrow() != G.ncol()) {
        snprintf(err, errlen, "simbody: %d velocity equations for %d speeds", G.nrow(), G.ncol());
        return SX_ERR_INPUT;
    }
    FactorLU lu(G);
    if (lu.isSingular()) {
        snprintf(err, errlen,
                 "simbody: the initial configuration is singular: the input does not "
                 "determine the pose there (input = %.17g)",
                 L->input.value);
        return SX_ERR_INPUT;
    }
    Vector u;
    lu.solve(Vector(-verr0), u);
    set_speeds(&u);
    if (!m.motion)
        m.input.disable(s);
    m.system.realize(s, Stage::Velocity);
    *out = s;
    return SX_OK;
}

std::unique_ptr<Integrator> make_integrator(const Model &m, const sx_simbody_options *opt)
{
    std::unique_ptr<Integrator> in;
    if (opt->integrator == SX_SIMBODY_CPODES)
        in = std::make_unique<CPodesIntegrator>(m.system, CPodes::BDF, CPodes::Newton);
    else
        in = std::make_unique<RungeKuttaMersonIntegrator>(m.system);
    in->setAccuracy(opt->accuracy);
    in->setConstraintTolerance(opt->accuracy);
    in->setAllowInterpolation(false); // every row a state stepped to
    return in;
}

// The spatial force (moment, force; ground) of a constraint on a body (the negative of
// Simbody's entry, which has the sign of the equations' left-hand side), at its origin.
SpatialVec constraint_on(const Constraint &con, const State &s, const MobilizedBody &b)
{
    Vector_<SpatialVec> bf;
    Vector mf;
    con.getConstraintForcesAsVectors(s, bf, mf);
    for (int i = 0; i < con.getNumConstrainedBodies(); i++) {
        const MobilizedBody &mb = con.getMobilizedBodyFromConstrainedBody(ConstrainedBodyIndex(i));
        if (mb.getMobilizedBodyIndex() == b.getMobilizedBodyIndex())
            return -bf[i];
    }
    return SpatialVec(Vec3(0), Vec3(0));
}

// A vector spanning the null space of the m x n matrix a of rank n - 1 (Gaussian
// elimination with complete pivoting, the free column set to 1); false for another rank.
bool null_vector(Matrix a, Vector *x)
{
    const int rows = a.nrow(), n = a.ncol();
    std::vector<int> col(static_cast<size_t>(n));
    for (int j = 0; j < n; j++)
        col[static_cast<size_t>(j)] = j;
    double scale = 0.0;
    for (int i = 0; i < rows; i++)
        for (int j = 0; j < n; j++)
            scale = std::max(scale, std::fabs(a(i, j)));
    int rank = 0;
    for (int k = 0; k < std::min(rows, n); k++, rank++) {
        int pi = k, pj = k;
        double big = 0.0;
        for (int i = k; i < rows; i++)
            for (int j = k; j < n; j++)
                if (std::fabs(a(i, j)) > big) {
                    big = std::fabs(a(i, j));
                    pi = i;
                    pj = j;
                }
        if (!(big > 1e-11 * scale))
            break;
        for (int j = 0; j < n; j++)
            std::swap(a(k, j), a(pi, j));
        for (int i = 0; i < rows; i++)
            std::swap(a(i, k), a(i, pj));
        std::swap(col[static_cast<size_t>(k)], col[static_cast<size_t>(pj)]);
        for (int i = k + 1; i < rows; i++) {
            const double f = a(i, k) / a(k, k);
            for (int j = k; j < n; j++)
                a(i, j) -= f * a(k, j);
        }
    }
    if (rank != n - 1)
        return false;
    Vector y(n, 0.0);
    y[n - 1] = 1.0; // the free column (the last after pivoting)
    for (int k = n - 2; k >= 0; k--) {
        double sum = a(k, n - 1);
        for (int j = k + 1; j < n - 1; j++)
            sum += a(k, j) * y[j];
        y[k] = -sum / a(k, k);
    }
    x->resize(n);
    for (int j = 0; j < n; j++)
        (*x)[col[static_cast<size_t>(j)]] = y[j];
    return true;
}

// The input's rate at the bodies' spatial velocities v (multiplyBySystemJacobian's).
double input_rate_at(const Model &m, const State &s, const Vector_<SpatialVec> &v)
{
    const sx_link_input &in = m.L->input;
    auto omega = [&](int b) { return v[m.mb(b).getMobilizedBodyIndex()][0][2]; };
    if (in.kind == SX_INPUT_BODY_ANGLE)
        return omega(in.index);
    const sx_link_joint &j = m.L->joints[in.index];
    if (in.kind == SX_INPUT_JOINT_ANGLE)
        return omega(j.body[0]) - omega(j.body[1]);
    auto station_velocity = [&](int b, int p) {
        const SpatialVec &vb = v[m.mb(b).getMobilizedBodyIndex()];
        return vb[1] + vb[0] % (m.mb(b).getBodyRotation(s) * local3(m.point(p).local));
    };
    const Vec3 d = m.point_at(s, j.point[0]) - m.point_at(s, j.point[1]);
    const Vec3 e = m.axis_of(s, j);
    const Vec3 dv = station_velocity(j.body[0], j.point[0]) - station_velocity(j.body[1], j.point[1]);
    const Vec3 w1 = v[m.mb(j.body[1]).getMobilizedBodyIndex()][0];
    return ~dv * e + ~d * (w1 % e);
}

// Q, the generalized force of every load on the input (the drive's too): the power of the
// applied body forces (gravity and the loads) and, in motion mode, of the drive's constraint
// force, at the speeds u_J of a unit input rate (the null vector of the closures' G scaled
// by the input's rate). NaN where the closures' Jacobian has not rank n - 1.
double input_force(const Model &m, const State &s)
{
    Matrix g;
    m.matter.calcG(s, g);
    if (m.motion) { // the input constraint, created last, is G's last row: drop it
        Matrix closures(g.nrow() - 1, g.ncol());
        for (int i = 0; i + 1 < g.nrow(); i++)
            for (int j = 0; j < g.ncol(); j++)
                closures(i, j) = g(i, j);
        g = closures;
    }
    Vector u;
    if (!null_vector(g, &u))
        return NAN;
    Vector_<SpatialVec> v;
    m.matter.multiplyBySystemJacobian(s, u, v);
    const double rate = input_rate_at(m, s, v);
    if (!(std::fabs(rate) > 0.0))
        return NAN;
    const Vector_<SpatialVec> &f = m.system.getRigidBodyForces(s, Stage::Dynamics);
    double p = 0.0;
    for (int b = 0; b < f.size(); b++)
        p += ~f[b][0] * v[b][0] + ~f[b][1] * v[b][1];
    if (m.motion) {
        Vector_<SpatialVec> bf;
        Vector mf;
        m.input.getConstraintForcesAsVectors(s, bf, mf);
        for (int i = 0; i < m.input.getNumConstrainedBodies(); i++) {
            const MobilizedBodyIndex b =
                m.input.getMobilizedBodyFromConstrainedBody(ConstrainedBodyIndex(i)).getMobilizedBodyIndex();
            p -= ~bf[i][0] * v[b][0] + ~bf[i][1] * v[b][1];
        }
    }
    return p / rate;
}

struct Ledger {
    double e0 = 0, v0 = 0, max_res = 0, max_kin = 0, max_work = 0;
    bool started = false;
};

// The pass-through body b is, or nullptr.
const PassThrough *pass_at(const Model &m, int b)
{
    const int i = m.pass[static_cast<size_t>(b)];
    return i < 0 ? nullptr : &m.passes[static_cast<size_t>(i)];
}

// Every joint's reaction (on body[0] by body[1] at point[0]) of row k; rf the mobilizers'
// reactions, drive the drive's magnitude.
void fill_reactions(const Model &m, const State &s, const Vector_<SpatialVec> &rf, double drive,
                    sx_linkage_result *r, size_t k)
{
    const sx_linkage *L = m.L;
    auto pass_of = [&](int b) { return pass_at(m, b); };
    for (int jk = 0; jk < L->joint_count; jk++) {
        const sx_link_joint &j = L->joints[jk];
        const JointMap &jm = m.joint[static_cast<size_t>(jk)];
        const PassThrough *ps = pass_of(j.body[0]) ? pass_of(j.body[0]) : pass_of(j.body[1]);
        if (ps != nullptr) { // M's balance: the line's force f_c on X, the drive D at X's point
            const Vec3 fc = constraint_on(ps->line, s, m.mb(ps->x))[1];
            const sx_link_drive &d = L->drive;
            const Vec3 dv = d.site == SX_DRIVE_SITE_POINT && L->points[d.point].body == ps->body
                                ? Vec3(drive * d.direction[0], drive * d.direction[1], 0)
                                : Vec3(0);
            double *o = sx_linkage_result_reaction(r, k, jk);
            if (jk == ps->joint_r) { // on X by M: f_c + D; on M by X: minus it
                const Vec3 f = (j.body[0] == ps->x ? 1.0 : -1.0) * (fc + dv);
                o[SX_LJ_FX] = f[0], o[SX_LJ_FY] = f[1], o[SX_LJ_MZ] = 0.0;
            } else { // on M by Y: f_c, about X's point no moment; on Y by M: minus it
                const Vec3 f = (j.body[0] == ps->body ? 1.0 : -1.0) * fc;
                const Vec3 xq = m.point_at(s, ps->x_point);
                Vec3 p0;
                if (j.body[0] == ps->body)
                    pass_point(m, s, *ps, local3(m.point(j.point[0]).local), &p0, nullptr, nullptr,
                               body_phi(m, s, ps->y) + ps->sign * ps->held);
                else
                    p0 = m.point_at(s, j.point[0]);
                o[SX_LJ_FX] = f[0], o[SX_LJ_FY] = f[1], o[SX_LJ_MZ] = ((xq - p0) % f)[2];
            }
            continue;
        }
        const MobilizedBody &b0 = m.mb(j.body[0]);
        const Vec3 p0 = m.point_at(s, j.point[0]);
        Vec3 f(0), mz(0);
        if (jm.tree != TreeKind::None) { // on the child at its M frame (its joint point)
            const MobilizedBody &c = m.mb(jm.child);
            const bool child_first = j.body[0] == jm.child;
            const int pc = j.point[child_first ? 0 : 1];
            const Vec3 mo = c.findStationLocationInGround(s, local3(m.point(pc).local));
            const SpatialVec w = rf[c.getMobilizedBodyIndex()];
            const double sg = child_first ? 1.0 : -1.0;
            f += sg * w[1];
            mz += sg * w[0] + (mo - p0) % (sg * w[1]);
        }
        for (const Constraint &con : jm.closure) { // on body[0] at its origin
            const SpatialVec w = constraint_on(con, s, b0);
            f += w[1];
            mz += w[0] + (b0.getBodyOriginLocation(s) - p0) % w[1];
        }
        double *o = sx_linkage_result_reaction(r, k, jk);
        o[SX_LJ_FX] = f[0], o[SX_LJ_FY] = f[1], o[SX_LJ_MZ] = mz[2];
    }
}

// One row of a state realized to Acceleration into r (row k).
void fill_row(const Model &m, const State &s, double t, const Vector_<SpatialVec> &rf,
              sx_linkage_result *r, size_t k, Ledger *led)
{
    const sx_linkage *L = m.L;
    r->t[k] = t;
    input_of(m, s, 2, r->input + 3 * k);
    auto pass_of = [&](int b) { return pass_at(m, b); };
    for (int b = 1; b < L->body_count; b++) {
        const Vec3 com(L->bodies[b].com[0], L->bodies[b].com[1], 0);
        if (const PassThrough *pt = pass_of(b)) { // turned with Y, carried by X's point
            const double phi = body_phi(m, s, pt->y) + pt->sign * pt->held;
            Vec3 x, v, a;
            pass_point(m, s, *pt, com, &x, &v, &a, phi);
            double *o = sx_linkage_result_body(r, k, b);
            o[SX_LB_X] = x[0], o[SX_LB_Y] = x[1], o[SX_LB_PHI] = phi;
            o[SX_LB_VX] = v[0], o[SX_LB_VY] = v[1], o[SX_LB_OMEGA] = body_omega(m, s, pt->y);
            o[SX_LB_AX] = a[0], o[SX_LB_AY] = a[1];
            o[SX_LB_ALPHA] = pt->y == 0 ? 0.0 : m.mb(pt->y).getBodyAngularAcceleration(s)[2];
            continue;
        }
        const MobilizedBody &mb = m.mb(b);
        const Vec3 x = mb.findStationLocationInGround(s, com);
        const Vec3 v = mb.findStationVelocityInGround(s, com);
        const Vec3 a = mb.findStationAccelerationInGround(s, com);
        double *o = sx_linkage_result_body(r, k, b);
        o[SX_LB_X] = x[0], o[SX_LB_Y] = x[1], o[SX_LB_PHI] = body_phi(m, s, b);
        o[SX_LB_VX] = v[0], o[SX_LB_VY] = v[1], o[SX_LB_OMEGA] = body_omega(m, s, b);
        o[SX_LB_AX] = a[0], o[SX_LB_AY] = a[1];
        o[SX_LB_ALPHA] = mb.getBodyAngularAcceleration(s)[2];
    }
    for (int p = 0; p < L->point_count; p++) {
        const sx_link_point &pt = L->points[p];
        const Vec3 lp = local3(pt.local);
        Vec3 x, v, a;
        if (const PassThrough *ps = pass_of(pt.body)) {
            pass_point(m, s, *ps, lp, &x, &v, &a, body_phi(m, s, ps->y) + ps->sign * ps->held);
        } else {
            const MobilizedBody &mb = m.mb(pt.body);
            x = mb.findStationLocationInGround(s, lp);
            v = mb.findStationVelocityInGround(s, lp);
            a = mb.findStationAccelerationInGround(s, lp);
        }
        double *o = sx_linkage_result_point(r, k, p);
        o[SX_HX] = x[0], o[SX_HY] = x[1], o[SX_HVX] = v[0], o[SX_HVY] = v[1];
        o[SX_HAX] = a[0], o[SX_HAY] = a[1];
    }
    double drive = 0.0;
    if (L->drive.site != SX_DRIVE_SITE_NONE) {
        drive = m.motion ? -m.input.getMultipliersAsVector(s)[0] : m.loads->applied_drive(t);
    }
    fill_reactions(m, s, rf, drive, r, k);
    r->drive[k] = drive;
    r->input_force[k] = m.case_run != nullptr && m.case_run->skip_input_force ? NAN : input_force(m, s);
    // E = T + V - W (V: gravity and springs; W: the other loads' work, a state variable)
    const double kin = m.system.calcKineticEnergy(s), pot = m.system.calcPotentialEnergy(s);
    const double work = m.loads->work(s);
    const double e = kin + pot - work;
    if (!led->started) {
        led->started = true;
        led->e0 = e;
        led->v0 = pot;
    }
    r->energy[k] = m.motion ? NAN : e - led->e0; // motion: the drive's work is a constraint's
    led->max_res = std::max(led->max_res, std::fabs(e - led->e0));
    led->max_kin = std::max(led->max_kin, kin);
    led->max_work = std::max({led->max_work, std::fabs(pot - led->v0), std::fabs(work)});
    if (m.case_run != nullptr && m.case_run->ledger != nullptr)
        sx_energy_ledger_balance(m.case_run->ledger, kin, pot, work);
}

double violation(const Model &m, const State &s)
{
    m.system.realize(s, Stage::Position);
    const Vector &qerr = s.getQErr();
    double v = 0;
    for (int i = 0; i < qerr.size(); i++)
        v = std::max(v, std::fabs(qerr[i]));
    return v;
}

struct Run {
    Model *m;
    const sx_simbody_options *opt;
    sx_linkage_result *r;
    sx_simbody_linkage_stats *stats;
    Ledger led;
};

sx_status append_row(Run &R, State &s, double t, char *err, size_t errlen)
{
    if (R.r->rows >= R.r->capacity) {
        snprintf(err, errlen, "simbody: internal: more rows than reserved (%zu)", R.r->capacity);
        return SX_ERR_NUMERIC;
    }
    const Model &m = *R.m;
    Vector_<SpatialVec> rf;
    if (m.motion) {
        // the row realized again with the drive at its site, in place (a State copy and
        // its cache cost a motion run 20 %): a u set to itself invalidates the velocity
        // stage. The integrator's state stays realized so: its next step starts from these
        // accelerations (the same motion: equal to the gradient's to rounding). Realizing
        // it back along the gradient kept the rows bit-identical but cost one more
        // realization a row (paper-smooth.ini: 12.1G instructions, the builder 11.8G, this
        // 10.4G; simbody/README.md).
        const MobilizedBody &b = m.mb(m.order.front());
        b.setOneU(s, MobilizerUIndex(0), b.getOneU(s, MobilizerUIndex(0)));
        m.drive_at_site = true;
        m.system.realize(s, Stage::Acceleration);
        m.matter.calcMobilizerReactionForces(s, rf);
        fill_row(m, s, t, rf, R.r, R.r->rows, &R.led);
        m.drive_at_site = false;
    } else {
        m.system.realize(s, Stage::Acceleration);
        m.matter.calcMobilizerReactionForces(s, rf);
        fill_row(m, s, t, rf, R.r, R.r->rows, &R.led);
    }
    R.r->rows++;
    return SX_OK;
}

// The last sample row's state, kept as its time and variables: a State copy (its cache
// included) cost 630k instructions a row, 13 % of the paper case's run (callgrind); the
// State is made again only for the stop's refinement (restore).
struct Kept {
    double t = 0.0, work = 0.0;
    std::vector<double> q, u; // by the mobilizers in tree order
};

// (q and u through the mobilizers, z through the loads: State's own inline accessors
// instantiate Simbody header code that differs from the installed library's and crash it)
void keep(const Model &m, const State &s, Kept *k)
{
    k->t = s.getTime();
    k->q.clear();
    k->u.clear();
    for (int c : m.order) {
        const MobilizedBody &b = m.mb(c);
        for (int i = 0; i < b.getNumQ(s); i++)
            k->q.push_back(b.getOneQ(s, MobilizerQIndex(i)));
        for (int i = 0; i < b.getNumU(s); i++)
            k->u.push_back(b.getOneU(s, MobilizerUIndex(i)));
    }
    k->work = m.loads->work(s);
}

// The kept variables (q, u, the work variable) into s (time unchanged).
void put_kept(const Model &m, State &s, const Kept &k)
{
    size_t iq = 0, iu = 0;
    for (int c : m.order) {
        const MobilizedBody &b = m.mb(c);
        for (int i = 0; i < b.getNumQ(s); i++)
            b.setOneQ(s, MobilizerQIndex(i), k.q[iq++]);
        for (int i = 0; i < b.getNumU(s); i++)
            b.setOneU(s, MobilizerUIndex(i), k.u[iu++]);
    }
    m.loads->set_work(s, k.work);
}

// The kept state: a copy of `like` (a state of the same model and run: the same enabled
// constraints) at the kept time and variables.
State restore(const Model &m, const State &like, const Kept &k)
{
    State s = like;
    s.setTime(k.t);
    put_kept(m, s, k);
    return s;
}

// The integrator started at s itself. Integrator::initialize projects the state it is
// given, forced and by full Newton (Simbody's IntegratorRep::initialize), even one that is
// on the constraint manifold to rounding: on the paper chain it moved the assembled theta0
// by 40 ulps (1.8e-14 rad: a 3e-16 m closure residual through the closures' Jacobian near
// the folded start), and theta's sensitivity to theta0 grows to 108 by the stop (1.9e-12
// rad of the 3.7e-12 at accuracy 1e-12). s, the assembled start, is on the manifold to
// rounding (3e-16 m), so its variables are put back into the integrator's state before the
// first step (which saves that state as its restart point).
void initialize_at(const Model &m, Integrator &in, const State &s)
{
    in.initialize(s);
    Kept k;
    keep(m, s, &k);
    State &a = in.updAdvancedState();
    put_kept(m, a, k);
    m.system.realize(a, Stage::Acceleration);
}

double input_value(const Model &m, const State &s)
{
    m.system.realize(s, Stage::Position);
    double v[3];
    input_of(m, s, 0, v);
    return v[0];
}

// The stop in [ta, tb] (s - s_stop changes sign): safeguarded Newton on g(t) = s(t) -
// s_stop with g' = s', each g a re-integration from the state at ta (the last sample row).
sx_status refine_stop(Run &R, const State &from, double ta, double ga, double tb, double gb,
                      State *stop, long *steps, char *err, size_t errlen)
{
    auto in = make_integrator(*R.m, R.opt);
    double t = ta + (tb - ta) * (ga / (ga - gb));
    const double stop_value = R.m->L->input.stop;
    for (int it = 0; it < 100; it++) {
        in->initialize(from); // projected (see initialize_at): kept, it made the stop rows better
        for (int calls = 0; in->getTime() < t; calls++) {
            if (calls > 2 || in->stepTo(t) == Integrator::EndOfSimulation) {
                snprintf(err, errlen, "simbody: no step to t = %.17g s", t);
                return SX_ERR_SOLVER;
            }
        }
        *steps += in->getNumStepsTaken();
        R.stats->refine_iterations++;
        const State &s = in->getState();
        R.m->system.realize(s, Stage::Velocity);
        double v[3];
        input_of(*R.m, s, 1, v);
        const double g = v[0] - stop_value, w = v[1];
        if (g == 0.0 || (ga < 0) == (g < 0)) {
            ta = t;
            ga = g;
        } else {
            tb = t;
            gb = g;
        }
        double next = w != 0.0 ? t - g / w : 0.5 * (ta + tb);
        if (!(next > ta && next < tb))
            next = 0.5 * (ta + tb);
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

void finish_stats(Run &R)
{
    sx_run_stats &st = R.stats->run;
    const sx_linkage_result *r = R.r;
    const size_t last = r->rows - 1;
    st.t_stop = r->t[last];
    st.theta_stop = r->input[3 * last];
    st.omega_stop = r->input[3 * last + 1];
    st.delta_stop = r->input[3 * last + 2];
    st.peak_force = 0.0;
    st.peak_force_joint = -1;
    for (size_t k = 0; k < r->rows; k++) {
        for (int j = 0; j < r->joint_count; j++) {
            const double *f = sx_linkage_result_reaction(r, k, j);
            const double mag = std::hypot(f[SX_LJ_FX], f[SX_LJ_FY]);
            if (mag > st.peak_force) {
                st.peak_force = mag;
                st.peak_force_joint = j;
                st.peak_force_t = r->t[k];
            }
        }
    }
    st.max_kinetic = R.led.max_kin;
    const double scale = std::max(R.led.max_kin, R.led.max_work);
    st.energy_residual =
        R.m->motion ? NAN : (scale > 0.0 ? R.led.max_res / scale : R.led.max_res);
}

sx_status run(const sx_linkage *L, const sx_simbody_options *opt, const sx_simbody_case_run *cr,
              sx_linkage_result **out, sx_simbody_linkage_stats *stats, char *err, size_t errlen)
{
    std::unique_ptr<Model> m;
    sx_status st = build(L, &m, err, errlen);
    if (st != SX_OK)
        return st;
    m->case_run = cr;
    stats->mobilities = m->mobilities;
    stats->constraint_equations = m->equations;
    stats->tree_joints = m->tree_joints;
    snprintf(stats->tree, sizeof stats->tree, "%s", m->tree_text.c_str());
    State s0;
    if ((st = initial_state(*m, &s0, err, errlen)) != SX_OK)
        return st;
    const sx_case *dc = m->dc.get();
    const double t_end = sx_run_end_time(dc);
    const size_t rows = static_cast<size_t>(std::ceil(t_end / L->sample_interval)) + 2;
    sx_linkage_result *r = sx_linkage_result_create(L, rows);
    if (r == nullptr) {
        snprintf(err, errlen, "simbody: out of memory");
        return SX_ERR_NOMEM;
    }
    *out = r;
    Run R{m.get(), opt, r, stats, Ledger()};
    auto in = make_integrator(*m, opt);
    in->setReturnEveryInternalStep(true); // the interrupt and the stop, every step
    m->drive_at_site = !m->motion;        // integrated along the gradient (Model)
    initialize_at(*m, *in, s0);
    Kept sample; // the last sample row's state
    keep(*m, in->getState(), &sample);
    double t_sample = 0.0;
    if ((st = append_row(R, in->updAdvancedState(), 0.0, err, errlen)) != SX_OK)
        return st;
    stats->run.max_separation = violation(*m, in->getState());
    double t_prev = 0.0;
    long refine_steps = 0;
    sx_run_poll poll = {};
    for (long k = 1;;) {
        const double tk = sx_sample_time(dc, k), target = std::min(tk, t_end);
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
        if (t <= t_prev && status != Integrator::ReachedReportTime)
            continue;
        stats->run.max_separation = std::max(stats->run.max_separation, violation(*m, s));
        const double value = input_value(*m, s);
        if (sx_run_crossed(dc, value)) { // crossed in (t_prev, t]: from the last sample
            State stop;
            const double ga = r->input[3 * (r->rows - 1)] - L->input.stop; // the sample row's
            st = refine_stop(R, restore(*m, s, sample), t_sample, ga, t, value - L->input.stop, &stop,
                             &refine_steps, err, errlen);
            if (st == SX_OK)
                st = append_row(R, stop, stop.getTime(), err, errlen);
            if (st != SX_OK)
                return st;
            stats->run.stop_reason = SX_STOP_THETA;
            stats->run.max_separation = std::max(stats->run.max_separation, violation(*m, stop));
            break;
        }
        t_prev = t;
        if (status != Integrator::ReachedReportTime)
            continue;
        if ((st = append_row(R, in->updAdvancedState(), target, err, errlen)) != SX_OK)
            return st;
        if (target >= t_end) {
            stats->run.stop_reason = sx_stop_reason_of(dc, 0, t_end);
            break;
        }
        keep(*m, s, &sample);
        t_sample = target;
        k++;
    }
    stats->run.steps = in->getNumStepsTaken() + refine_steps;
    finish_stats(R);
    return SX_OK;
}

} // namespace

extern "C" {

void sx_simbody_version(char *buf, size_t n)
{
    int major = 0, minor = 0, build_no = 0;
    SimTK_version_simbody(&major, &minor, &build_no);
    snprintf(buf, n, "Simbody %d.%d.%d", major, minor, build_no);
}

sx_status sx_simbody_linkage_run(const sx_linkage *L, const sx_simbody_options *opt,
                                 sx_linkage_result **out, sx_simbody_linkage_stats *stats,
                                 char *err, size_t errlen)
{
    return sx_simbody_linkage_run_case(L, opt, nullptr, out, stats, err, errlen);
}

sx_status sx_simbody_linkage_run_case(const sx_linkage *L, const sx_simbody_options *opt,
                                      const sx_simbody_case_run *cr, sx_linkage_result **out,
                                      sx_simbody_linkage_stats *stats, char *err, size_t errlen)
{
    *out = nullptr;
    std::memset(stats, 0, sizeof *stats);
    stats->run.energy_residual = NAN;
    stats->run.max_separation_joint = -1;
    stats->run.peak_force_joint = -1;
    sx_simbody_version(stats->version, sizeof stats->version);
    sx_status st = sx_simbody_options_validate(opt, err, errlen);
    if (st == SX_OK)
        st = sx_linkage_check(L, err, errlen);
    if (st != SX_OK)
        return st;
    sx_run_clock clock;
    sx_run_clock_start(&clock);
    st = sx_simbody_guarded([&] { return run(L, opt, cr, out, stats, err, errlen); }, err, errlen);
    sx_run_clock_stop(&clock, &stats->run);
    if (st != SX_OK) {
        sx_linkage_result_destroy(*out);
        *out = nullptr;
    }
    return st;
}

} // extern "C"
