/* world.c -- building the ODE world of the chain, stepping it, reading it back. */
#include "odesim_internal.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* i_11's axis row (massless K0): a contact joint whose normal row is switched off by
 * demanding a separating velocity no body here reaches, so that only its first friction
 * direction remains: world X, infinite friction = a bilateral row on b_1's point i_11,
 * with ERP done by hand through the row's target velocity. */
#define AXIS_ROW_NORMAL_OFF_VELOCITY (-1.0e3) /* m/s along Z: never active */

int sx_odesim_world_body_count(const sx_odesim_world *w)
{
    return w->topo->pole_count + (w->slider != NULL ? 1 : 0);
}

double sx_odesim_pole_local_x(const sx_case *c, const sx_pole *pole, int point)
{
    if (point == pole->start) {
        return -0.5 * c->pole_length;
    }
    return point == pole->end ? 0.5 * c->pole_length : 0.0;
}

void sx_odesim_point_owner(const sx_case *c, const sx_topology *topo, int point, int *pole,
                           double *local_x)
{
    const sx_point *pt = &topo->points[point];
    switch (pt->kind) {
    case SX_POINT_TOP: /* i_11 is the start of b_1, i_c2 the end of a_c */
        *pole = pt->column == 0 ? sx_pole_index(1, SX_POLE_B) : sx_pole_index(pt->column, SX_POLE_A);
        break;
    case SX_POINT_BOTTOM: /* j_11 is the start of a_1, j_c2 the end of b_c */
        *pole = pt->column == 0 ? sx_pole_index(1, SX_POLE_A) : sx_pole_index(pt->column, SX_POLE_B);
        break;
    default: /* pivot k_t: centre of a_t */
        *pole = sx_pole_index(pt->column, SX_POLE_A);
        break;
    }
    *local_x = sx_odesim_pole_local_x(c, &topo->poles[*pole], point);
}

/* d/dtheta of the closed-form positions of docs/model.md (pitch p = l cos(theta/2),
 * height h = l sin(theta/2)): the initial velocities are omega times these. */
static void reference_point_rate(const sx_case *c, const sx_topology *topo, double theta,
                                 int point, double dxy[2])
{
    const double dp = -0.5 * c->pole_length * sin(0.5 * theta);
    const double dh = 0.5 * c->pole_length * cos(0.5 * theta);
    const sx_point *pt = &topo->points[point];
    switch (pt->kind) {
    case SX_POINT_TOP:
        dxy[0] = pt->column * dp;
        dxy[1] = dh;
        break;
    case SX_POINT_BOTTOM:
        dxy[0] = pt->column * dp;
        dxy[1] = 0.0;
        break;
    default:
        dxy[0] = (pt->column - 0.5) * dp;
        dxy[1] = 0.5 * dh;
        break;
    }
}

static dBodyID member_body(const sx_odesim_world *w, int member)
{
    if (member >= 0) {
        return w->pole[member];
    }
    return member == SX_MEMBER_SLIDER ? w->slider : NULL;
}

void sx_odesim_world_destroy(sx_odesim_world *w)
{
    if (w == NULL) {
        return;
    }
    if (w->broken) {
        /* A longjmp left ODE's step half done (its job lists are not empty and its
         * destructors would abort): leave the world and the library as they are. */
        free(w->pole);
        free(w->joint);
        free(w->feedback);
        free(w->pivot_omega_prev);
        free(w);
        return;
    }
    if (w->axis_group != NULL) {
        dJointGroupDestroy(w->axis_group);
    }
    if (w->world != NULL) {
        dWorldDestroy(w->world); /* destroys bodies and joints */
    }
    free(w->pole);
    free(w->joint);
    free(w->feedback);
    free(w->pivot_omega_prev);
    if (w->ode_initialised) {
        sx_odesim_library_close();
    }
    free(w);
}

/* A pole's pose at theta, the closed-form geometry (docs/model.md): centre, rotation. */
static void pose_pole(dBodyID b, const sx_case *c, const sx_topology *topo, const sx_pole *pole,
                      double theta)
{
    double xy[2];
    sx_reference_point(c, topo, theta, pole->middle, xy);
    dMatrix3 R;
    dRFromAxisAndAngle(R, 0.0, 0.0, 1.0, sx_reference_pole_angle(pole, theta));
    dBodySetPosition(b, xy[0], xy[1], 0.0);
    dBodySetRotation(b, R);
}

/* The poles: docs/model.md mass properties, body X axis along the pole, on the
 * closed-form geometry at theta with the velocities of omega. */
static void create_poles(sx_odesim_world *w, double theta, double omega)
{
    const sx_case *c = w->c;
    const sx_topology *topo = w->topo;
    const double m = c->pole_mass;
    const double axial = 0.5 * m * c->pole_radius * c->pole_radius;
    const double transverse = sx_case_pole_inertia(c);
    for (int p = 0; p < topo->pole_count; p++) {
        const sx_pole *pole = &topo->poles[p];
        dBodyID b = dBodyCreate(w->world);
        dMass mass;
        dMassSetParameters(&mass, m, 0.0, 0.0, 0.0, axial, transverse, transverse, 0.0, 0.0,
                           0.0);
        dBodySetMass(b, &mass);
        double vxy[2];
        pose_pole(b, c, topo, pole, theta);
        reference_point_rate(c, topo, theta, pole->middle, vxy);
        dBodySetLinearVel(b, omega * vxy[0], omega * vxy[1], 0.0);
        /* dphi/dtheta = +-1/2 */
        dBodySetAngularVel(b, 0.0, 0.0, pole->family == SX_POLE_A ? 0.5 * omega : -0.5 * omega);
        dBodySetFiniteRotationMode(b, 1); /* exact rotation for the planar spin */
        dBodySetGyroscopicMode(b, 1);
        w->pole[p] = b;
    }
}

/* K0 (slider_mass > 0): a body at i_11 on a slider joint along Y (the servo's motor in
 * motion mode). */
static void create_slider(sx_odesim_world *w, double theta, double omega)
{
    const sx_case *c = w->c;
    const sx_topology *topo = w->topo;
    const int top0 = sx_point_top(topo->units, 0);
    /* K0: a body at i_11; its rotation is locked by the slider, so its inertia only
     * has to be positive: a small sphere's. */
    dBodyID k0 = dBodyCreate(w->world);
    dMass mass;
    dMassSetSphereTotal(&mass, c->slider_mass, c->pole_radius);
    dBodySetMass(k0, &mass);
    double xy[2], vxy[2];
    sx_reference_point(c, topo, theta, top0, xy);
    reference_point_rate(c, topo, theta, top0, vxy);
    dBodySetPosition(k0, 0.0, xy[1], 0.0);
    dBodySetLinearVel(k0, 0.0, omega * vxy[1], 0.0);
    w->slider = k0;
    w->slider_joint = dJointCreateSlider(w->world, 0);
    dJointAttach(w->slider_joint, k0, 0); /* body1 = K0: f1 is the ground's force on K0 */
    dJointSetSliderAxis(w->slider_joint, 0.0, 1.0, 0.0);
    dJointSetFeedback(w->slider_joint, &w->slider_feedback);
    if (c->drive_mode == SX_DRIVE_MOTION) {
        /* the servo: the slider's motor row, unbounded, its velocity set every step */
        dJointSetSliderParam(w->slider_joint, dParamFMax, dInfinity);
    }
}

/* The hinges at theta (the massless K0's i_11 is a per-step axis row instead). */
static void create_hinges(sx_odesim_world *w, double theta)
{
    const sx_case *c = w->c;
    const sx_topology *topo = w->topo;
    /* Hinges with body1 = the first member, so ODE's f1 is the docs/model.md force. */
    const int i11 = sx_odesim_joint_i11(topo);
    for (int j = 0; j < topo->joint_count; j++) {
        const sx_joint *jt = &topo->joints[j];
        if (j == i11 && w->slider == NULL) {
            continue; /* the per-step axis row, see step() */
        }
        double xy[2];
        sx_reference_point(c, topo, theta, jt->point, xy);
        dJointID h = dJointCreateHinge(w->world, 0);
        dJointAttach(h, member_body(w, jt->first), member_body(w, jt->second));
        dJointSetHingeAnchor(h, xy[0], xy[1], 0.0);
        dJointSetHingeAxis(h, 0.0, 0.0, 1.0);
        dJointSetFeedback(h, &w->feedback[j]);
        w->joint[j] = h;
    }
}

sx_status sx_odesim_world_create(const sx_case *c, const sx_topology *topo,
                                 const sx_odesim_options *opt, double theta, double omega,
                                 sx_odesim_world **out, char *err, size_t errlen)
{
    *out = NULL;
    sx_status st = sx_odesim_options_validate(opt, err, errlen);
    if (st == SX_OK) { /* the bodies are built for equal units (a later issue: from linkages) */
        st = sx_case_require_equal_units(c, "ode", err, errlen);
    }
    if (st != SX_OK) {
        return st;
    }
    if (topo->units != c->units) {
        snprintf(err, errlen, "ode: topology has %d units, case %d", topo->units, c->units);
        return SX_ERR_INPUT;
    }
    if (!isfinite(theta) || !(theta > 0.0 && theta < M_PI) || !isfinite(omega)) {
        snprintf(err, errlen, "ode: state theta = %g, omega = %g out of range", theta, omega);
        return SX_ERR_INPUT;
    }
    sx_odesim_world *w = calloc(1, sizeof *w);
    if (w == NULL) {
        snprintf(err, errlen, "ode: out of memory");
        return SX_ERR_NOMEM;
    }
    w->c = c;
    w->topo = topo;
    w->opt = *opt;
    st = sx_odesim_library_open(err, errlen);
    if (st != SX_OK) {
        free(w);
        return st;
    }
    w->ode_initialised = 1;
    w->messages_at_create = sx_odesim_message_count();
    w->pole = calloc((size_t)topo->pole_count, sizeof *w->pole);
    w->joint = calloc((size_t)topo->joint_count, sizeof *w->joint);
    w->feedback = calloc((size_t)topo->joint_count, sizeof *w->feedback);
    w->pivot_omega_prev = calloc((size_t)topo->units, sizeof *w->pivot_omega_prev);
    w->world = dWorldCreate();
    w->axis_group = dJointGroupCreate(0);
    if (w->pole == NULL || w->joint == NULL || w->feedback == NULL ||
        w->pivot_omega_prev == NULL || w->world == NULL || w->axis_group == NULL) {
        sx_odesim_world_destroy(w);
        snprintf(err, errlen, "ode: out of memory");
        return SX_ERR_NOMEM;
    }
    /* on every body's centre of mass: the poles' k_t and K0 (the massless K0 has no
     * body and carries no weight); 0 in orbit (docs/model.md) */
    dWorldSetGravity(w->world, c->gravity[0], c->gravity[1], 0.0);
    dWorldSetERP(w->world, opt->erp);
    dWorldSetCFM(w->world, sx_odesim_effective_cfm(opt, opt->dt));
    dWorldSetQuickStepNumIterations(w->world, opt->quick_iterations);
    dWorldSetAutoDisableFlag(w->world, 0);

    create_poles(w, theta, omega);
    if (c->slider_mass > 0.0) {
        create_slider(w, theta, omega);
    }
    create_hinges(w, theta);
    *out = w;
    return SX_OK;
}

/* Where a hinge point is now, on the pole that carries it in the output
 * (sx_odesim_point_owner); *body gets that pole. */
static void body_point(const sx_odesim_world *w, int point, dBodyID *body, double out[3])
{
    int pole;
    double lx;
    sx_odesim_point_owner(w->c, w->topo, point, &pole, &lx);
    *body = w->pole[pole];
    dVector3 p;
    dBodyGetRelPointPos(*body, lx, 0.0, 0.0, p);
    out[0] = p[0];
    out[1] = p[1];
    out[2] = p[2];
}

/* The pivots' springs and dampers : on a_t by b_t tau = -k (theta_t - theta_free)
 * - c omega_t, -tau on b_t (dJointAddHingeTorque: body1 = a_t). The leapfrog wants the
 * load at the step's position instant t_n: theta_t from the positions x_n is exact there,
 * but the bodies' spins before the step belong to t_n - dt/2, so omega_t is extrapolated
 * from the last two steps, 3/2 omega_(n-1/2) - 1/2 omega_(n-3/2) (O(dt^2); the spin before
 * the step alone is first order: measured in odesim/README.md). A fresh world's spins
 * are those of its state (no history needed); the stagger sets the history. */
static void pivot_torques(sx_odesim_world *w)
{
    const sx_case *c = w->c;
    if (c->pivot_stiffness == 0.0 && c->pivot_damping == 0.0) {
        return;
    }
    for (int t = 1; t <= w->topo->units; t++) {
        dBodyID a = w->pole[sx_pole_index(t, SX_POLE_A)], b = w->pole[sx_pole_index(t, SX_POLE_B)];
        const dReal *ra = dBodyGetRotation(a), *rb = dBodyGetRotation(b);
        /* body X axes: the first column of R */
        const double theta = atan2(rb[0] * ra[4] - rb[4] * ra[0], rb[0] * ra[0] + rb[4] * ra[4]);
        const double spin = dBodyGetAngularVel(a)[2] - dBodyGetAngularVel(b)[2];
        const double omega =
            w->pivot_history ? 1.5 * spin - 0.5 * w->pivot_omega_prev[t - 1] : spin;
        w->pivot_omega_prev[t - 1] = spin;
        const double tau =
            -c->pivot_stiffness * (theta - c->pivot_free_angle) - c->pivot_damping * omega;
        dJointAddHingeTorque(w->joint[sx_joint_pivot(w->topo->units, t)], tau);
    }
    w->pivot_history = 1;
}

/* Motion mode: the servo's target velocity of K0 along Y for a step of dt from the
 * current height y_now (the profile's y = l sin(theta/2)): deadbeat, (y(t + dt) - y_now) / dt, so the next positions are on
 * the profile (its feedback is then the central second difference of the motion, the
 * inverse dynamics at t_n, O(dt^2); step 0 too, from motion_stagger's start). */
static double servo_velocity(const sx_odesim_world *w, double dt, double y_now)
{
    const double y1 = w->c->pole_length * sin(0.5 * sx_odesim_motion_input(w->c, w->t + dt));
    return (y1 - y_now) / dt;
}

/* Loads of docs/model.md (drive laws, springs, gravity), every step (ODE clears the accumulators after a
 * step): F(t_n) on K0 at the step's position instant (force and table modes), the tip
 * loads, the pivot torques; gravity is the world's. */
static void apply_loads(sx_odesim_world *w, double dt)
{
    const sx_case *c = w->c;
    const int n = w->topo->units;
    dBodyID b;
    double p[3];
    if (c->drive_mode == SX_DRIVE_MOTION) {
        w->drive_applied = 0.0;
        if (w->slider != NULL) {
            const double y = dBodyGetPosition(w->slider)[1];
            dJointSetSliderParam(w->slider_joint, dParamVel, servo_velocity(w, dt, y));
        }
    } else {
        const double f = sx_drive_force(c, w->t);
        w->drive_applied = f;
        if (w->slider != NULL) {
            dBodyAddForce(w->slider, 0.0, f, 0.0);
        } else {
            /* massless K0: F passes through it to b_1 at i_11 */
            body_point(w, sx_point_top(n, 0), &b, p);
            dBodyAddForceAtPos(b, 0.0, f, 0.0, p[0], p[1], p[2]);
        }
    }
    pivot_torques(w);
    if (c->tip_force_i[0] != 0.0 || c->tip_force_i[1] != 0.0) {
        body_point(w, sx_point_top(n, n), &b, p); /* i_N2: end of a_N */
        dBodyAddForceAtPos(b, c->tip_force_i[0], c->tip_force_i[1], 0.0, p[0], p[1], p[2]);
    }
    if (c->tip_force_j[0] != 0.0 || c->tip_force_j[1] != 0.0) {
        body_point(w, sx_point_bottom(n, n), &b, p); /* j_N2: end of b_N */
        dBodyAddForceAtPos(b, c->tip_force_j[0], c->tip_force_j[1], 0.0, p[0], p[1], p[2]);
    }
}

/* Massless K0: rebuild i_11's axis row at the current position of b_1's point i_11.
 * Its Jacobian is that of "i_11 moves along Y only"; the target velocity -erp x / dt
 * pulls the point back onto x = 0 as ERP does for the hinges. In motion mode the
 * contact's second friction direction (normal x fdir1 = world Y), also unbounded, is
 * the servo: its target velocity is servo_velocity's, its reaction the drive force. */
static void build_axis_row(sx_odesim_world *w, double dt)
{
    dJointGroupEmpty(w->axis_group);
    w->axis_joint = NULL;
    if (w->slider != NULL) {
        return;
    }
    dBodyID b1;
    double p[3];
    body_point(w, sx_point_top(w->topo->units, 0), &b1, p); /* i_11 on b_1 */
    dContact ct;
    memset(&ct, 0, sizeof ct);
    ct.surface.mode = dContactMu2 | dContactFDir1 | dContactMotion1 | dContactMotionN;
    ct.surface.mu = dInfinity; /* first friction direction: bilateral, unbounded */
    ct.surface.mu2 = 0.0;      /* no second friction row */
    if (w->c->drive_mode == SX_DRIVE_MOTION) {
        ct.surface.mode |= dContactMotion2;
        ct.surface.mu2 = dInfinity;
        ct.surface.motion2 = servo_velocity(w, dt, p[1]);
    }
    ct.surface.motion1 = -w->opt.erp * p[0] / dt;
    ct.surface.motionN = AXIS_ROW_NORMAL_OFF_VELOCITY;
    ct.geom.pos[0] = p[0];
    ct.geom.pos[1] = p[1];
    ct.geom.pos[2] = p[2];
    ct.geom.normal[2] = 1.0;
    ct.geom.depth = 0.0;
    ct.fdir1[0] = 1.0;
    dJointID j = dJointCreateContact(w->world, w->axis_group, &ct);
    dJointAttach(j, b1, 0); /* body1 = b_1: f1 is the force on b_1 */
    memset(&w->axis_feedback, 0, sizeof w->axis_feedback);
    dJointSetFeedback(j, &w->axis_feedback);
    w->axis_joint = j;
}

static int body_finite(dBodyID b)
{
    const dReal *p = dBodyGetPosition(b);
    const dReal *q = dBodyGetQuaternion(b);
    const dReal *v = dBodyGetLinearVel(b);
    const dReal *a = dBodyGetAngularVel(b);
    for (int i = 0; i < 3; i++) {
        if (!isfinite(p[i]) || !isfinite(v[i]) || !isfinite(a[i])) {
            return 0;
        }
    }
    for (int i = 0; i < 4; i++) {
        if (!isfinite(q[i])) {
            return 0;
        }
    }
    return 1;
}

sx_status sx_odesim_world_step(sx_odesim_world *w, double dt, char *err, size_t errlen)
{
    if (!isfinite(dt) || !(dt > 0.0)) {
        snprintf(err, errlen, "ode: step size %g is not positive", dt);
        return SX_ERR_INPUT;
    }
    build_axis_row(w, dt);
    apply_loads(w, dt);
    dWorldSetCFM(w->world, sx_odesim_effective_cfm(&w->opt, dt)); /* the step's own dt */
    char inner[SX_ERRLEN];
    sx_status st = sx_odesim_guarded_step(w->world, dt,
                                          w->opt.stepper == SX_ODESIM_STEPPER_QUICK, inner,
                                          sizeof inner);
    w->steps++;
    w->t += dt;
    if (st != SX_OK) {
        w->broken = st == SX_ERR_SOLVER;
        snprintf(err, errlen, "ode: solver breakdown at step %ld, t = %.9g s (dt %g, erp %g, cfm %g): %s",
                 w->steps, (double)w->steps * dt, dt, w->opt.erp,
                 sx_odesim_effective_cfm(&w->opt, dt), inner);
        return st;
    }
    for (int p = 0; p < w->topo->pole_count; p++) {
        if (!body_finite(w->pole[p])) {
            snprintf(err, errlen,
                     "ode: solver breakdown: non-finite state of pole %s after step %ld "
                     "(dt %g, stepper %s, erp %g, cfm %g)",
                     w->topo->poles[p].name, w->steps, dt, sx_odesim_stepper_name(w->opt.stepper),
                     w->opt.erp, sx_odesim_effective_cfm(&w->opt, dt));
            return SX_ERR_SOLVER;
        }
    }
    if (w->slider != NULL && !body_finite(w->slider)) {
        snprintf(err, errlen, "ode: solver breakdown: non-finite state of K0 after step %ld",
                 w->steps);
        return SX_ERR_SOLVER;
    }
    return SX_OK;
}

sx_status sx_odesim_world_step_erp(sx_odesim_world *w, double dt, double erp, char *err,
                                   size_t errlen)
{
    const double erp0 = w->opt.erp;
    w->opt.erp = erp; /* the hinges' (the world's) and the axis row's (by hand) */
    dWorldSetERP(w->world, erp);
    sx_status st = sx_odesim_world_step(w, dt, err, errlen);
    w->opt.erp = erp0;
    if (!w->broken) {
        dWorldSetERP(w->world, erp0);
    }
    return st;
}

void sx_odesim_world_forces(const sx_odesim_world *w, double *force_row, double *prism_x)
{
    const sx_topology *topo = w->topo;
    const int i11 = sx_odesim_joint_i11(topo);
    for (int j = 0; j < topo->joint_count; j++) {
        if (j == i11 && w->slider == NULL) {
            /* on b_1 by the massless K0: the axis row's X reaction plus F itself (in
             * motion mode the row's Y reaction is the servo's force) */
            force_row[2 * j] = w->axis_feedback.f1[0];
            force_row[2 * j + 1] = w->axis_feedback.f1[1] + w->drive_applied;
            continue;
        }
        force_row[2 * j] = w->feedback[j].f1[0];
        force_row[2 * j + 1] = w->feedback[j].f1[1];
    }
    if (w->slider != NULL) {
        *prism_x = w->slider_feedback.f1[0];
    } else {
        /* K0 massless: ground X reaction on K0 = - (force on K0 by b_1)_x = f_i11,x */
        *prism_x = w->axis_feedback.f1[0];
    }
}

double sx_odesim_world_drive_force(const sx_odesim_world *w)
{
    if (w->c->drive_mode != SX_DRIVE_MOTION) {
        return w->drive_applied;
    }
    /* the servo row's reaction along Y: on K0 by the ground (its slider's motor), or on
     * b_1 by the massless K0, which passes the drive's force on unchanged */
    return w->slider != NULL ? w->slider_feedback.f1[1] : w->axis_feedback.f1[1];
}

double sx_odesim_world_omega(const sx_odesim_world *w)
{
    const dReal *wa = dBodyGetAngularVel(w->pole[sx_pole_index(1, SX_POLE_A)]);
    const dReal *wb = dBodyGetAngularVel(w->pole[sx_pole_index(1, SX_POLE_B)]);
    return wa[2] - wb[2];
}

long sx_odesim_world_steps(const sx_odesim_world *w)
{
    return w->steps;
}

long sx_odesim_world_messages(const sx_odesim_world *w)
{
    return sx_odesim_message_count() - w->messages_at_create;
}

static void capture_body(dBodyID b, sx_odesim_body_state *s)
{
    const dReal *p = dBodyGetPosition(b);
    const dReal *R = dBodyGetRotation(b);
    const dReal *q = dBodyGetQuaternion(b);
    const dReal *v = dBodyGetLinearVel(b);
    const dReal *a = dBodyGetAngularVel(b);
    for (int i = 0; i < 3; i++) {
        s->pos[i] = p[i];
        s->lvel[i] = v[i];
        s->avel[i] = a[i];
        s->axis[i] = R[4 * i];
        s->zaxis[i] = R[4 * i + 2];
    }
    for (int i = 0; i < 4; i++) {
        s->quat[i] = q[i];
    }
}

/* Body i of the snapshot order: poles, then K0. */
static dBodyID body_at(const sx_odesim_world *w, int i)
{
    return i < w->topo->pole_count ? w->pole[i] : w->slider;
}

void sx_odesim_world_capture(const sx_odesim_world *w, sx_odesim_body_state *states)
{
    const int n = sx_odesim_world_body_count(w);
    for (int i = 0; i < n; i++) {
        capture_body(body_at(w, i), &states[i]);
    }
}

void sx_odesim_world_restore(sx_odesim_world *w, const sx_odesim_body_state *states,
                             const double *pivot_prev, double t)
{
    const int n = sx_odesim_world_body_count(w);
    for (int i = 0; i < n; i++) {
        const sx_odesim_body_state *s = &states[i];
        dBodyID b = body_at(w, i);
        dQuaternion q = {s->quat[0], s->quat[1], s->quat[2], s->quat[3]};
        dBodySetPosition(b, s->pos[0], s->pos[1], s->pos[2]);
        dBodySetQuaternion(b, q);
        dBodySetLinearVel(b, s->lvel[0], s->lvel[1], s->lvel[2]);
        dBodySetAngularVel(b, s->avel[0], s->avel[1], s->avel[2]);
    }
    memcpy(w->pivot_omega_prev, pivot_prev, (size_t)w->topo->units * sizeof *pivot_prev);
    w->pivot_history = 1;
    w->t = t;
}

/* Motion mode: the start is known exactly. The world (created at theta0) is put at
 * theta(-MOTION_WARMUP dt) of the profile continued before t = 0, with the leapfrog's
 * staggered velocities, the secants of the closed-form geometry over the step before
 * (and the dampers' history the secant before that), and steps to t = 0 under the servo:
 * the constraint solver is then warm (its joint errors balance the CFM slip, as on every
 * later step) and step 0 is the central second difference of the motion like every other
 * step, its feedback the inverse dynamics at t = 0, O(dt^2) (odesim/README.md). */
#define MOTION_WARMUP 3
static sx_status motion_stagger(sx_odesim_world *w, double dt, char *err, size_t errlen)
{
    const sx_case *c = w->c;
    const sx_topology *topo = w->topo;
    const double t0 = w->t, ts = t0 - MOTION_WARMUP * dt;
    const double th0 = sx_odesim_motion_input(c, ts), th1 = sx_odesim_motion_input(c, ts - dt);
    const double th2 = sx_odesim_motion_input(c, ts - 2.0 * dt);
    for (int p = 0; p < topo->pole_count; p++) {
        const sx_pole *pole = &topo->poles[p];
        double x0[2], x1[2];
        sx_reference_point(c, topo, th0, pole->middle, x0);
        sx_reference_point(c, topo, th1, pole->middle, x1);
        pose_pole(w->pole[p], c, topo, pole, th0);
        const double dphi = sx_reference_pole_angle(pole, th0) - sx_reference_pole_angle(pole, th1);
        dBodySetLinearVel(w->pole[p], (x0[0] - x1[0]) / dt, (x0[1] - x1[1]) / dt, 0.0);
        dBodySetAngularVel(w->pole[p], 0.0, 0.0, dphi / dt);
    }
    if (w->slider != NULL) {
        const int top0 = sx_point_top(topo->units, 0);
        double x0[2], x1[2];
        sx_reference_point(c, topo, th0, top0, x0);
        sx_reference_point(c, topo, th1, top0, x1);
        dBodySetPosition(w->slider, 0.0, x0[1], 0.0);
        dBodySetLinearVel(w->slider, 0.0, (x0[1] - x1[1]) / dt, 0.0);
    }
    for (int t = 1; t <= topo->units; t++) { /* a_t's spin minus b_t's: dtheta/dt */
        w->pivot_omega_prev[t - 1] = (th1 - th2) / dt;
    }
    w->pivot_history = 1;
    w->t = ts;
    sx_status st = SX_OK;
    for (int k = 0; k < MOTION_WARMUP && st == SX_OK; k++) {
        st = sx_odesim_world_step(w, dt, err, errlen);
    }
    w->t = t0;
    w->steps = 0;
    return st;
}

sx_status sx_odesim_world_stagger(sx_odesim_world *w, double dt, char *err, size_t errlen)
{
    if (w->c->drive_mode == SX_DRIVE_MOTION) {
        return motion_stagger(w, dt, err, errlen);
    }
    const int n = sx_odesim_world_body_count(w);
    sx_odesim_body_state *saved = calloc((size_t)n, sizeof *saved);
    if (saved == NULL) {
        snprintf(err, errlen, "ode: out of memory");
        return SX_ERR_NOMEM;
    }
    sx_odesim_world_capture(w, saved);
    const double t0 = w->t;
    w->pivot_history = 0; /* the half step's dampers see the state's own spins */
    sx_status st = sx_odesim_world_step(w, 0.5 * dt, err, errlen);
    w->t = t0;
    for (int i = 0; st == SX_OK && i < n; i++) {
        /* back to the start with v(-dt/2) = 2 v(0) - v(dt/2) */
        dBodyID b = body_at(w, i);
        const dReal *vh = dBodyGetLinearVel(b);
        const dReal *ah = dBodyGetAngularVel(b);
        double nv[3], na[3];
        for (int k = 0; k < 3; k++) {
            nv[k] = 2.0 * saved[i].lvel[k] - vh[k];
            na[k] = 2.0 * saved[i].avel[k] - ah[k];
        }
        dQuaternion q = {saved[i].quat[0], saved[i].quat[1], saved[i].quat[2], saved[i].quat[3]};
        dBodySetPosition(b, saved[i].pos[0], saved[i].pos[1], saved[i].pos[2]);
        dBodySetQuaternion(b, q);
        dBodySetLinearVel(b, nv[0], nv[1], nv[2]);
        dBodySetAngularVel(b, na[0], na[1], na[2]);
    }
    /* the dampers' history: the spin "before the previous step" on the same linear
     * history, 3 omega(-dt/2) - 2 omega(0), so that step 0 extrapolates to omega(0) */
    for (int t = 1; st == SX_OK && t <= w->topo->units; t++) {
        const int a = sx_pole_index(t, SX_POLE_A), b = sx_pole_index(t, SX_POLE_B);
        const double spin0 = saved[a].avel[2] - saved[b].avel[2];
        const double spin_half = dBodyGetAngularVel(w->pole[a])[2] - dBodyGetAngularVel(w->pole[b])[2];
        w->pivot_omega_prev[t - 1] = 3.0 * spin_half - 2.0 * spin0;
    }
    w->pivot_history = 1;
    free(saved);
    return st;
}
