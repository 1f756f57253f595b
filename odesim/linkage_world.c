/* linkage_world.c -- a linkage's ODE world (odesim_linkage.h): what ODE can represent,
 * the bodies and joints at the assembled configuration, the loads and the per-step rows
 * applied every step, the leapfrog start. */
#include "odesim_linkage_internal.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

sx_status lo_assemble(lo_world *w, sx_odesim_linkage_stats *stats, char *err, size_t errlen);

/* The per-step rows' normal direction is switched off as world.c's i_11 row is. */
#define ROW_NORMAL_OFF_VELOCITY (-1.0e3)

static const char *label(const sx_linkage *L)
{
    return L->name[0] ? L->name : L->path;
}

/* 1 unless point pt is on body b away from its point pp. */
static int at_point(const sx_linkage *L, int pt, int b, int pp)
{
    return L->points[pt].body != b || (L->points[pt].local[0] == L->points[pp].local[0] &&
                                       L->points[pt].local[1] == L->points[pp].local[1]);
}

/* A massless block b (mass and inertia 0): one revolute joint to another body and one
 * keep_angle prismatic guide with b its first member, at the same point of b; its loads
 * only point forces at that point. 1 and w's tables set, or 0 with the reason in err. */
static int slide_block(lo_world *w, int b, char *err, size_t errlen)
{
    const sx_linkage *L = w->L;
    int pin = -1, guide = -1, count = 0;
    for (int k = 0; k < L->joint_count; k++) {
        const sx_link_joint *j = &L->joints[k];
        if (j->body[0] != b && j->body[1] != b)
            continue;
        count++;
        if (j->type == SX_LINK_REVOLUTE)
            pin = k;
        else if (j->type == SX_LINK_PRISMATIC && j->keep_angle && j->body[0] == b)
            guide = k;
    }
    const char *why = NULL;
    if (count != 2 || pin < 0 || guide < 0) {
        why = "a massless body is taken only as a slide block: exactly one revolute joint and "
              "one keep_angle prismatic guide whose first member it is";
    } else {
        const int pp = L->joints[pin].point[L->joints[pin].body[0] == b ? 0 : 1];
        const int pg = L->joints[guide].point[0];
        if (L->points[pp].local[0] != L->points[pg].local[0] ||
            L->points[pp].local[1] != L->points[pg].local[1])
            why = "a slide block's revolute joint and guide must be at the same point";
        for (int k = 0; why == NULL && k < L->load_count; k++) {
            const sx_link_load *ld = &L->loads[k];
            const sx_link_joint *jt = ld->type == SX_LOAD_TORSION ? &L->joints[ld->joint] : NULL;
            if ((ld->type == SX_LOAD_BODY_TORQUE && ld->body == b) ||
                (jt != NULL && (jt->body[0] == b || jt->body[1] == b)))
                why = "a slide block takes no torque";
            for (int e = 0; e < 2 && why == NULL; e++) {
                const int pt = ld->point[e];
                const int used = ld->type == SX_LOAD_SPRING || (ld->type == SX_LOAD_POINT_FORCE && e == 0);
                if (used && !at_point(L, pt, b, pp))
                    why = "a slide block takes forces only at its joint's point";
            }
        }
        const sx_link_drive *d = &L->drive;
        if (why == NULL && ((d->site == SX_DRIVE_SITE_BODY && d->body == b) ||
                            (d->site == SX_DRIVE_SITE_JOINT && d->joint == pin)))
            why = "a slide block takes no torque";
        if (why == NULL && d->site == SX_DRIVE_SITE_POINT && !at_point(L, d->point, b, pp))
            why = "a slide block takes forces only at its joint's point";
    }
    if (why != NULL) {
        snprintf(err, errlen, "ode: %s: body '%s': mass and inertia 0: ODE needs a positive "
                 "mass; %s", label(L), L->bodies[b].name, why);
        return 0;
    }
    w->pin_of[b] = pin;
    w->guide_of[b] = guide;
    const sx_link_joint *jp = &L->joints[pin];
    w->partner_of[b] = jp->body[0] == b ? jp->body[1] : jp->body[0];
    w->kind[pin] = LO_MERGED_PIN;
    w->kind[guide] = LO_MERGED_GUIDE;
    return 1;
}

/* 1 when a keep_angle prismatic or fixed joint holds body b's angle to the ground. */
static int angle_held_by_ground(const sx_linkage *L, int b)
{
    for (int k = 0; k < L->joint_count; k++) {
        const sx_link_joint *j = &L->joints[k];
        const int held = j->type == SX_LINK_FIXED || (j->type == SX_LINK_PRISMATIC && j->keep_angle);
        if (held && ((j->body[0] == b && j->body[1] == SX_LINK_GROUND) ||
                     (j->body[1] == b && j->body[0] == SX_LINK_GROUND)))
            return 1;
    }
    return 0;
}

/* Motion mode at a point drive with a servo (w->servo): the drive's body held to the ground
 * by a keep_angle prismatic joint along the drive's direction (its first member the body: a
 * slider, or a massless block's guide row), which carries the servo. 1 and w->servo_joint,
 * w->servo_sign set, or 0. */
static int servo_site(lo_world *w)
{
    const sx_linkage *L = w->L;
    const sx_link_drive *d = &L->drive;
    if (w->servo == NULL || d->site != SX_DRIVE_SITE_POINT)
        return 0;
    const int b = L->points[d->point].body;
    for (int k = 0; b != SX_LINK_GROUND && k < L->joint_count; k++) {
        const sx_link_joint *j = &L->joints[k];
        const int carrier = w->kind[k] == LO_SLIDER || w->kind[k] == LO_MERGED_GUIDE;
        const double along = j->axis[0] * d->direction[0] + j->axis[1] * d->direction[1];
        const double across = j->axis[0] * d->direction[1] - j->axis[1] * d->direction[0];
        if (carrier && j->body[0] == b && j->body[1] == SX_LINK_GROUND &&
            fabs(across) <= 1e-12 * fabs(along) && along != 0.0) {
            w->servo_joint = k;
            w->servo_sign = along > 0.0 ? 1.0 : -1.0;
            return 1;
        }
    }
    return 0;
}

/* What ODE can represent: the joints' kinds, the massless blocks, the drive. */
static sx_status classify(lo_world *w, char *err, size_t errlen)
{
    const sx_linkage *L = w->L;
    for (int k = 0; k < L->joint_count; k++) {
        const sx_link_joint *j = &L->joints[k];
        w->kind[k] = j->type == SX_LINK_REVOLUTE ? LO_HINGE
                     : j->type == SX_LINK_FIXED  ? LO_FIXED
                     : j->keep_angle             ? LO_SLIDER
                                                 : LO_SLOT;
        w->swapped[k] = j->body[0] == SX_LINK_GROUND;
    }
    for (int b = 1; b < L->body_count; b++) {
        const sx_link_body *B = &L->bodies[b];
        if (B->mass == 0.0 && B->inertia == 0.0) {
            if (!slide_block(w, b, err, errlen))
                return SX_ERR_INPUT;
        } else if (!(B->mass > 0.0)) {
            snprintf(err, errlen, "ode: %s: body '%s': mass 0 with inertia %g: ODE needs a "
                     "positive mass", label(L), B->name, B->inertia);
            return SX_ERR_INPUT;
        } else if (!(B->inertia > 0.0) && !angle_held_by_ground(L, b)) {
            snprintf(err, errlen, "ode: %s: body '%s': inertia 0: ODE needs a positive inertia "
                     "for a body that turns (only one whose angle a prismatic or fixed joint "
                     "holds to the ground may have none)", label(L), B->name);
            return SX_ERR_INPUT;
        }
    }
    for (int b = 1; b < L->body_count; b++) { /* two blocks pinned together: no body left */
        if (w->pin_of[b] >= 0 && w->pin_of[w->partner_of[b]] >= 0) {
            snprintf(err, errlen, "ode: %s: body '%s': a slide block pinned to another massless "
                     "block", label(L), L->bodies[b].name);
            return SX_ERR_INPUT;
        }
    }
    const sx_link_drive *d = &L->drive;
    if (d->mode == SX_DRIVE_MOTION && d->site != SX_DRIVE_SITE_NONE) {
        const int ok = (d->site == SX_DRIVE_SITE_JOINT && L->input.kind == SX_INPUT_JOINT_ANGLE &&
                        d->joint == L->input.index && w->kind[d->joint] == LO_HINGE) ||
                       servo_site(w);
        if (!ok) {
            snprintf(err, errlen, "ode: %s: drive: motion mode is built only on the input's own "
                     "revolute joint (a hinge motor) or, for a scissor case run as a case "
                     "(sx_odesim_run: compare, sweep), on K0 (its servo); this drive acts "
                     "elsewhere (use force or table mode, or `scissor-xval linkage`)", label(L));
            return SX_ERR_INPUT;
        }
    }
    return SX_OK;
}

/* The drive law, stop and sample grid as a case, for drive.c's functions. */
static sx_status make_law(lo_world *w, char *err, size_t errlen)
{
    sx_case *c = w->law = calloc(1, sizeof *w->law);
    if (c == NULL) {
        snprintf(err, errlen, "ode: out of memory");
        return SX_ERR_NOMEM;
    }
    return sx_linkage_drive_case(w->L, c, err, errlen);
}

/* Body b's centre of mass offset R com at angle phi. */
static void com_offset(const sx_link_body *B, double phi, double out[2])
{
    const double c = cos(phi), s = sin(phi);
    out[0] = c * B->com[0] - s * B->com[1];
    out[1] = s * B->com[0] + c * B->com[1];
}

/* The ODE bodies at the assembled configuration with its velocities. */
static void create_bodies(lo_world *w)
{
    const sx_linkage *L = w->L;
    for (int b = 1; b < L->body_count; b++) {
        if (w->pin_of[b] >= 0)
            continue;
        const sx_link_body *B = &L->bodies[b];
        const double *q = w->q + 3 * (b - 1), *qd = w->qdot + 3 * (b - 1);
        double rc[2];
        com_offset(B, q[2], rc);
        const double held = 1e-2 * w->length_scale; /* angle held by the ground: never acts */
        const double I = B->inertia > 0.0 ? B->inertia : B->mass * held * held;
        dBodyID id = dBodyCreate(w->world);
        dMass mass;
        dMassSetParameters(&mass, B->mass, 0.0, 0.0, 0.0, I, I, I, 0.0, 0.0, 0.0);
        dBodySetMass(id, &mass);
        dMatrix3 R;
        dRFromAxisAndAngle(R, 0.0, 0.0, 1.0, q[2]);
        dBodySetPosition(id, q[0] + rc[0], q[1] + rc[1], 0.0);
        dBodySetRotation(id, R);
        dBodySetLinearVel(id, qd[0] - qd[2] * rc[1], qd[1] + qd[2] * rc[0], 0.0);
        dBodySetAngularVel(id, 0.0, 0.0, qd[2]);
        dBodySetFiniteRotationMode(id, 1);
        dBodySetGyroscopicMode(id, 1);
        w->body[b] = id;
    }
}

/* A point's world position at the assembled configuration. */
static void point_world0(const lo_world *w, int pt, double r[2])
{
    const sx_link_point *P = &w->L->points[pt];
    double p[3] = {0.0, 0.0, 0.0};
    if (P->body != SX_LINK_GROUND)
        memcpy(p, w->q + 3 * (P->body - 1), sizeof p);
    const double c = cos(p[2]), s = sin(p[2]);
    r[0] = p[0] + c * P->local[0] - s * P->local[1];
    r[1] = p[1] + s * P->local[0] + c * P->local[1];
}

/* The joints: hinges, sliders, fixed joints (the slots and guides are per-step rows). */
static void create_joints(lo_world *w)
{
    const sx_linkage *L = w->L;
    for (int k = 0; k < L->joint_count; k++) {
        const sx_link_joint *j = &L->joints[k];
        dBodyID b1 = w->body[j->body[w->swapped[k] ? 1 : 0]];
        dBodyID b2 = w->swapped[k] ? NULL : w->body[j->body[1]];
        double r[2];
        point_world0(w, j->point[0], r);
        dJointID id = NULL;
        if (w->kind[k] == LO_HINGE) {
            id = dJointCreateHinge(w->world, 0);
            dJointAttach(id, b1, b2);
            dJointSetHingeAnchor(id, r[0], r[1], 0.0);
            dJointSetHingeAxis(id, 0.0, 0.0, 1.0);
            if (L->drive.mode == SX_DRIVE_MOTION && L->drive.site == SX_DRIVE_SITE_JOINT &&
                L->drive.joint == k)
                dJointSetHingeParam(id, dParamFMax, dInfinity);
        } else if (w->kind[k] == LO_SLIDER) {
            const double phi1 = j->body[1] == SX_LINK_GROUND ? 0.0 : w->q[3 * (j->body[1] - 1) + 2];
            const double c = cos(phi1), s = sin(phi1);
            id = dJointCreateSlider(w->world, 0);
            dJointAttach(id, b1, b2);
            dJointSetSliderAxis(id, c * j->axis[0] - s * j->axis[1], s * j->axis[0] + c * j->axis[1],
                                0.0);
            if (w->servo != NULL && L->drive.mode == SX_DRIVE_MOTION && w->servo_joint == k)
                dJointSetSliderParam(id, dParamFMax, dInfinity); /* the servo's motor */
        } else if (w->kind[k] == LO_FIXED) {
            id = dJointCreateFixed(w->world, 0);
            dJointAttach(id, b1, b2);
            dJointSetFixed(id);
        }
        if (id != NULL)
            dJointSetFeedback(id, &w->fb[k]);
        w->joint[k] = id;
    }
}

void lo_world_destroy(lo_world *w)
{
    if (w == NULL)
        return;
    if (!w->broken) {
        if (w->rows != NULL)
            dJointGroupDestroy(w->rows);
        if (w->world != NULL)
            dWorldDestroy(w->world);
        if (w->library_open)
            sx_odesim_library_close();
    }
    free(w->law);
    free(w->body);
    free(w->kind);
    free(w->joint);
    free(w->fb);
    free(w->swapped);
    free(w->angle0);
    free(w->pin_of);
    free(w->guide_of);
    free(w->partner_of);
    free(w->block_force);
    free(w->rate_prev);
    free(w->q);
    free(w->qdot);
    free(w->servo_q);
    free(w);
}

static int alloc_tables(lo_world *w)
{
    const sx_linkage *L = w->L;
    const size_t nb = (size_t)L->body_count, nj = (size_t)(L->joint_count ? L->joint_count : 1);
    w->n = 3 * (L->body_count - 1);
    w->body = calloc(nb, sizeof *w->body);
    w->kind = calloc(nj, sizeof *w->kind);
    w->joint = calloc(nj, sizeof *w->joint);
    w->fb = calloc(nj, sizeof *w->fb);
    w->swapped = calloc(nj, sizeof *w->swapped);
    w->angle0 = calloc(nj, sizeof *w->angle0);
    w->pin_of = malloc(nb * sizeof *w->pin_of);
    w->guide_of = malloc(nb * sizeof *w->guide_of);
    w->partner_of = malloc(nb * sizeof *w->partner_of);
    w->block_force = calloc(2 * nb, sizeof *w->block_force);
    w->rate_prev = calloc((size_t)(L->load_count ? L->load_count : 1), sizeof *w->rate_prev);
    w->q = calloc((size_t)w->n + 1, sizeof *w->q);
    w->qdot = calloc((size_t)w->n + 1, sizeof *w->qdot);
    w->servo_q = calloc(3 * (size_t)w->n + 1, sizeof *w->servo_q); /* the start's three */
    w->servo_joint = -1;
    if (!w->body || !w->kind || !w->joint || !w->fb || !w->swapped || !w->angle0 || !w->pin_of ||
        !w->guide_of || !w->partner_of || !w->block_force || !w->rate_prev || !w->q || !w->qdot ||
        !w->servo_q)
        return 0;
    for (size_t b = 0; b < nb; b++)
        w->pin_of[b] = w->guide_of[b] = w->partner_of[b] = -1;
    double scale = 0.0;
    for (int p = 0; p < L->point_count; p++)
        scale = fmax(scale, hypot(L->points[p].local[0], L->points[p].local[1]));
    for (int b = 1; b < L->body_count; b++)
        scale = fmax(scale, hypot(L->bodies[b].pose[0], L->bodies[b].pose[1]));
    w->length_scale = scale > 0.0 ? scale : 1.0;
    return 1;
}

sx_status lo_world_create(const sx_linkage *L, const sx_odesim_options *opt,
                          const lo_point_servo *servo, lo_world **out,
                          sx_odesim_linkage_stats *stats, char *err, size_t errlen)
{
    *out = NULL;
    sx_status st = sx_odesim_options_validate(opt, err, errlen);
    if (st == SX_OK)
        st = sx_linkage_check(L, err, errlen);
    if (st != SX_OK)
        return st;
    lo_world *w = calloc(1, sizeof *w);
    if (w == NULL || (w->L = L, w->opt = *opt, w->servo = servo, !alloc_tables(w))) {
        lo_world_destroy(w);
        snprintf(err, errlen, "ode: out of memory");
        return SX_ERR_NOMEM;
    }
    st = classify(w, err, errlen);
    if (st == SX_OK)
        st = make_law(w, err, errlen);
    if (st == SX_OK)
        st = lo_assemble(w, stats, err, errlen);
    if (st == SX_OK && (st = sx_odesim_library_open(err, errlen)) == SX_OK)
        w->library_open = 1;
    if (st != SX_OK) {
        lo_world_destroy(w);
        return st;
    }
    w->messages_at_create = sx_odesim_message_count();
    w->world = dWorldCreate();
    w->rows = dJointGroupCreate(0);
    dWorldSetGravity(w->world, L->gravity[0], L->gravity[1], 0.0);
    dWorldSetERP(w->world, opt->erp);
    dWorldSetCFM(w->world, sx_odesim_effective_cfm(opt, opt->dt));
    dWorldSetQuickStepNumIterations(w->world, opt->quick_iterations);
    dWorldSetAutoDisableFlag(w->world, 0);
    create_bodies(w);
    create_joints(w);
    *out = w;
    return SX_OK;
}

double sx_odesim_motion_input(const sx_case *law, double t)
{
    double s, rate, acc;
    if (t < 0.0) {
        const double u = t / law->motion_time;
        const double p = law->motion_profile == SX_MOTION_QUINTIC
                             ? u * u * u * (10.0 + u * (-15.0 + 6.0 * u))
                             : u - sin(2.0 * M_PI * u) / (2.0 * M_PI);
        return law->theta0 + (law->theta_stop - law->theta0) * p;
    }
    if (t > law->motion_time) {
        sx_motion_eval(law, 2.0 * law->motion_time - t, &s, &rate, &acc);
        return 2.0 * law->theta_stop - s;
    }
    sx_motion_eval(law, t, &s, &rate, &acc);
    return s;
}

/* ------------------------------------------------------------------ every step */

/* Point pt's current world position and velocity (a massless block's point: its pin's
 * partner's point there). */
static void point_now(const lo_world *w, int pt, double r[3], double v[3])
{
    const sx_linkage *L = w->L;
    const sx_link_point *P = &L->points[pt];
    int b = P->body;
    double l[2] = {P->local[0], P->local[1]};
    if (b != SX_LINK_GROUND && w->pin_of[b] >= 0) { /* the block's point is its pin's */
        const sx_link_joint *j = &L->joints[w->pin_of[b]];
        const int other = j->body[0] == b ? j->point[1] : j->point[0];
        b = L->points[other].body;
        l[0] = L->points[other].local[0];
        l[1] = L->points[other].local[1];
    }
    if (b == SX_LINK_GROUND) {
        r[0] = l[0], r[1] = l[1], r[2] = 0.0;
        v[0] = v[1] = v[2] = 0.0;
        return;
    }
    const sx_link_body *B = &L->bodies[b];
    dVector3 p, pv;
    dBodyGetRelPointPos(w->body[b], l[0] - B->com[0], l[1] - B->com[1], 0.0, p);
    dBodyGetRelPointVel(w->body[b], l[0] - B->com[0], l[1] - B->com[1], 0.0, pv);
    for (int i = 0; i < 3; i++)
        r[i] = p[i], v[i] = pv[i];
}

/* The ODE body that carries a force at point pt (a block's: its partner). */
static dBodyID force_body(const lo_world *w, int pt, int *block)
{
    const int b = w->L->points[pt].body;
    *block = -1;
    if (b == SX_LINK_GROUND)
        return NULL;
    if (w->pin_of[b] >= 0) {
        *block = b;
        return w->body[w->partner_of[b]];
    }
    return w->body[b];
}

static void add_force_at(lo_world *w, int pt, double fx, double fy)
{
    int block;
    dBodyID id = force_body(w, pt, &block);
    if (block >= 0) {
        w->block_force[2 * block] += fx;
        w->block_force[2 * block + 1] += fy;
    }
    if (id == NULL)
        return;
    double r[3], v[3];
    point_now(w, pt, r, v);
    dBodyAddForceAtPos(id, fx, fy, 0.0, r[0], r[1], 0.0);
}

static void add_torque(lo_world *w, int b, double tau)
{
    if (b != SX_LINK_GROUND && w->body[b] != NULL)
        dBodyAddTorque(w->body[b], 0.0, 0.0, tau);
}

static double body_angle_now(const lo_world *w, int b)
{
    if (b == SX_LINK_GROUND)
        return 0.0;
    const dReal *R = dBodyGetRotation(w->body[b]);
    return atan2(R[4], R[0]);
}

static double body_spin_now(const lo_world *w, int b)
{
    return b == SX_LINK_GROUND ? 0.0 : dBodyGetAngularVel(w->body[b])[2];
}

double lo_damper_rate(const lo_world *w, int k)
{
    const sx_link_load *ld = &w->L->loads[k];
    if (ld->type == SX_LOAD_TORSION) {
        const sx_link_joint *j = &w->L->joints[ld->joint];
        return body_spin_now(w, j->body[0]) - body_spin_now(w, j->body[1]);
    }
    if (ld->type != SX_LOAD_SPRING)
        return 0.0;
    double r0[3], v0[3], r1[3], v1[3];
    point_now(w, ld->point[0], r0, v0);
    point_now(w, ld->point[1], r1, v1);
    const double d[2] = {r0[0] - r1[0], r0[1] - r1[1]}, len = hypot(d[0], d[1]);
    return len > 0.0 ? (d[0] * (v0[0] - v1[0]) + d[1] * (v0[1] - v1[1])) / len : 0.0;
}

/* The angle of revolute joint j now, near ref (unwrapped to it). */
static double joint_angle_near(const lo_world *w, const sx_link_joint *j, double ref)
{
    const double a = body_angle_now(w, j->body[0]) - body_angle_now(w, j->body[1]);
    return a + 2.0 * M_PI * nearbyint((ref - a) / (2.0 * M_PI));
}

/* Torsion and point-to-point springs-dampers at the step's position instant t_n: the
 * rates extrapolated 3/2 r(n-1/2) - 1/2 r(n-3/2) (as world.c's pivot_torques). A torsion
 * spring's angle is unwrapped near its free angle plus the input's travel. */
static void spring_loads(lo_world *w, const double *angle_ref)
{
    const sx_linkage *L = w->L;
    for (int k = 0; k < L->load_count; k++) {
        const sx_link_load *ld = &L->loads[k];
        if (ld->type != SX_LOAD_TORSION && ld->type != SX_LOAD_SPRING)
            continue;
        const double now = lo_damper_rate(w, k);
        const double rate = w->rate_history ? 1.5 * now - 0.5 * w->rate_prev[k] : now;
        w->rate_prev[k] = now;
        if (ld->type == SX_LOAD_TORSION) {
            const sx_link_joint *j = &L->joints[ld->joint];
            const double angle = joint_angle_near(w, j, angle_ref[ld->joint]);
            const double tau = -ld->stiffness * (angle - ld->free_value) - ld->damping * rate;
            add_torque(w, j->body[0], tau);
            add_torque(w, j->body[1], -tau);
        } else {
            double r0[3], v0[3], r1[3], v1[3];
            point_now(w, ld->point[0], r0, v0);
            point_now(w, ld->point[1], r1, v1);
            const double d[2] = {r0[0] - r1[0], r0[1] - r1[1]}, len = hypot(d[0], d[1]);
            if (!(len > 0.0))
                continue;
            const double T = ld->stiffness * (len - ld->free_value) + ld->damping * rate;
            add_force_at(w, ld->point[0], -T * d[0] / len, -T * d[1] / len);
            add_force_at(w, ld->point[1], T * d[0] / len, T * d[1] / len);
        }
    }
    w->rate_history = 1;
}

/* The drive at magnitude f (force, table modes) at its site. */
static void drive_load(lo_world *w, double f)
{
    const sx_linkage *L = w->L;
    const sx_link_drive *d = &L->drive;
    if (d->site == SX_DRIVE_SITE_POINT) {
        add_force_at(w, d->point, f * d->direction[0], f * d->direction[1]);
    } else if (d->site == SX_DRIVE_SITE_BODY) {
        add_torque(w, d->body, f);
    } else if (d->site == SX_DRIVE_SITE_JOINT) {
        const sx_link_joint *j = &L->joints[d->joint];
        if (j->type == SX_LINK_REVOLUTE) {
            add_torque(w, j->body[0], f);
            add_torque(w, j->body[1], -f);
        } else { /* along the line on body[0] at its point, the reaction on body[1] there */
            const double phi1 = body_angle_now(w, j->body[1]);
            const double c = cos(phi1), s = sin(phi1);
            const double e[2] = {c * j->axis[0] - s * j->axis[1], s * j->axis[0] + c * j->axis[1]};
            add_force_at(w, j->point[0], f * e[0], f * e[1]);
            double r[3], v[3];
            point_now(w, j->point[0], r, v);
            const int b1 = j->body[1];
            if (b1 != SX_LINK_GROUND && w->body[b1] != NULL)
                dBodyAddForceAtPos(w->body[b1], -f * e[0], -f * e[1], 0.0, r[0], r[1], 0.0);
        }
    }
}

/* The hinge motor of motion mode: deadbeat onto the profile s(t + dt). */
static void drive_motor(lo_world *w, double dt, const double *angle_ref)
{
    const sx_link_joint *j = &w->L->joints[w->L->drive.joint];
    const double s_now = joint_angle_near(w, j, angle_ref[w->L->drive.joint]);
    double s1, rate, acc;
    sx_motion_eval(w->law, w->t + dt, &s1, &rate, &acc);
    const double vel = (s1 - s_now) / dt; /* ODE's hinge rate: body1 relative to body2 */
    dJointSetHingeParam(w->joint[w->L->drive.joint], dParamVel, w->swapped[w->L->drive.joint] ? -vel : vel);
}

/* A pin on a line (a slot, or a massless block's pin on its guide's line) as a bilateral
 * row at the pin: a contact whose first friction direction is the line's normal. The pin
 * point pin (on body bp, the row's body1) runs on the line through lp of body bl along
 * axis. ERP by the row's target velocity. */
static void line_row(lo_world *w, int k, int pin, int line_pt, const double axis[2], double dt)
{
    const sx_linkage *L = w->L;
    const int bp = L->points[pin].body, bl = L->points[line_pt].body;
    double rp[3], vp[3], rl[3], vl[3];
    point_now(w, pin, rp, vp);
    point_now(w, line_pt, rl, vl);
    const double phi = body_angle_now(w, bl), c = cos(phi), s = sin(phi);
    const double n[2] = {-(s * axis[0] + c * axis[1]), c * axis[0] - s * axis[1]};
    const double offset = n[0] * (rp[0] - rl[0]) + n[1] * (rp[1] - rl[1]);
    dContact ct;
    memset(&ct, 0, sizeof ct);
    ct.surface.mode = dContactMu2 | dContactFDir1 | dContactMotion1 | dContactMotionN;
    ct.surface.mu = dInfinity;
    ct.surface.mu2 = 0.0;
    ct.surface.motionN = ROW_NORMAL_OFF_VELOCITY;
    ct.geom.pos[0] = rp[0];
    ct.geom.pos[1] = rp[1];
    ct.geom.normal[2] = 1.0;
    ct.fdir1[0] = n[0];
    ct.fdir1[1] = n[1];
    dBodyID b1 = w->body[bp], b2 = bl == SX_LINK_GROUND ? NULL : w->body[bl];
    double sign = 1.0;
    if (b1 == NULL) { /* the pin is the ground's: the row on the line's body */
        b1 = b2;
        b2 = NULL;
        sign = -1.0;
    }
    ct.surface.motion1 = -sign * w->opt.erp * offset / dt;
    if (k == w->servo_joint && w->L->drive.mode == SX_DRIVE_MOTION) {
        /* the servo: the second friction direction Z x fdir1 (along the line), unbounded,
         * at the target rate (world.c's i_11 row likewise) */
        const double f2[2] = {-n[1], n[0]}, along =
            f2[0] * w->L->drive.direction[0] + f2[1] * w->L->drive.direction[1];
        ct.surface.mode |= dContactMotion2;
        ct.surface.mu2 = dInfinity;
        ct.surface.motion2 = sign * along * w->servo_rate;
    }
    dJointID id = dJointCreateContact(w->world, w->rows, &ct);
    dJointAttach(id, b1, b2);
    memset(&w->fb[k], 0, sizeof w->fb[k]);
    dJointSetFeedback(id, &w->fb[k]);
    w->joint[k] = id;
}

static void build_rows(lo_world *w, double dt)
{
    const sx_linkage *L = w->L;
    dJointGroupEmpty(w->rows);
    for (int k = 0; k < L->joint_count; k++) {
        const sx_link_joint *j = &L->joints[k];
        if (w->kind[k] == LO_SLOT) {
            line_row(w, k, j->point[0], j->point[1], j->axis, dt);
        } else if (w->kind[k] == LO_MERGED_GUIDE) {
            /* the block's pin point on its partner runs on the guide's line */
            const int b = j->body[0];
            const sx_link_joint *jp = &L->joints[w->pin_of[b]];
            const int pin = jp->body[0] == b ? jp->point[1] : jp->point[0];
            line_row(w, k, pin, j->point[1], j->axis, dt);
        }
    }
}

/* The loads of step n (ODE clears the accumulators after a step). */
static void apply_loads(lo_world *w, double dt, const double *angle_ref)
{
    const sx_linkage *L = w->L;
    memset(w->block_force, 0, 2 * (size_t)L->body_count * sizeof *w->block_force);
    for (int k = 0; k < L->load_count; k++) {
        const sx_link_load *ld = &L->loads[k];
        if (ld->type == SX_LOAD_POINT_FORCE)
            add_force_at(w, ld->point[0], ld->value[0], ld->value[1]);
        else if (ld->type == SX_LOAD_BODY_TORQUE)
            add_torque(w, ld->body, ld->value[0]);
    }
    spring_loads(w, angle_ref);
    w->drive_applied = 0.0;
    if (L->drive.site != SX_DRIVE_SITE_NONE) {
        if (L->drive.mode == SX_DRIVE_MOTION) {
            if (w->servo_joint >= 0 && w->kind[w->servo_joint] == LO_SLIDER)
                dJointSetSliderParam(w->joint[w->servo_joint], dParamVel,
                                     w->servo_sign * w->servo_rate);
            else if (w->servo_joint < 0)
                drive_motor(w, dt, angle_ref);
        } else {
            w->drive_applied = sx_drive_force(w->law, w->t);
            drive_load(w, w->drive_applied);
        }
    }
}

/* The drive point's coordinate along the drive's direction in the poses q. */
static double servo_coordinate(const lo_world *w, const double *q)
{
    const sx_link_drive *d = &w->L->drive;
    const sx_link_point *P = &w->L->points[d->point];
    const double *p = q + 3 * (P->body - 1), c = cos(p[2]), s = sin(p[2]);
    const double r[2] = {p[0] + c * P->local[0] - s * P->local[1],
                         p[1] + s * P->local[0] + c * P->local[1]};
    return d->direction[0] * r[0] + d->direction[1] * r[1];
}

/* The servo's target rate of the step (w->servo_rate): deadbeat onto the profile, (y(s(t +
 * dt)) - y_now) / dt with y the drive point's coordinate along the drive, so that every step
 * lands on the profile and the servo's reaction is the inverse dynamics at t_n, O(dt^2). */
static sx_status servo_target(lo_world *w, double dt, char *err, size_t errlen)
{
    const double s1 = sx_odesim_motion_input(w->law, w->t + dt);
    sx_status st = w->servo->poses(w->servo->ctx, s1, w->servo_q, err, errlen);
    if (st != SX_OK)
        return st;
    double r[3], v[3];
    point_now(w, w->L->drive.point, r, v);
    const double *e = w->L->drive.direction;
    w->servo_rate = (servo_coordinate(w, w->servo_q) - (e[0] * r[0] + e[1] * r[1])) / dt;
    return SX_OK;
}

void lo_joint_force(const lo_world *w, int k, double out[2])
{
    const sx_link_joint *j = &w->L->joints[k];
    if (w->kind[k] == LO_MERGED_PIN || w->kind[k] == LO_MERGED_GUIDE) {
        const int b = w->kind[k] == LO_MERGED_GUIDE ||
                              (j->body[0] != SX_LINK_GROUND && w->pin_of[j->body[0]] == k)
                          ? j->body[0] : j->body[1];
        const dJointFeedback *g = &w->fb[w->guide_of[b]];
        const double *lf = w->block_force + 2 * b;
        double f[2] = {g->f1[0], g->f1[1]}; /* on the block by its guide */
        if (w->kind[k] == LO_MERGED_PIN) {  /* on the partner by the block */
            f[0] += lf[0], f[1] += lf[1];
            if (j->body[0] == b)
                f[0] = -f[0], f[1] = -f[1];
        }
        out[0] = f[0], out[1] = f[1];
        return;
    }
    const double sign = w->swapped[k] ? -1.0 : 1.0;
    out[0] = sign * w->fb[k].f1[0];
    out[1] = sign * w->fb[k].f1[1];
}

double lo_servo_force(const lo_world *w)
{
    const double *f = w->fb[w->servo_joint].f1, *e = w->L->drive.direction;
    return e[0] * f[0] + e[1] * f[1];
}

sx_status lo_world_step_ref(lo_world *w, double dt, const double *angle_ref, char *err,
                            size_t errlen)
{
    if (w->servo_joint >= 0 && w->L->drive.mode == SX_DRIVE_MOTION) {
        sx_status st = servo_target(w, dt, err, errlen);
        if (st != SX_OK)
            return st;
    }
    build_rows(w, dt);
    apply_loads(w, dt, angle_ref);
    dWorldSetCFM(w->world, sx_odesim_effective_cfm(&w->opt, dt));
    char inner[SX_ERRLEN];
    sx_status st = sx_odesim_guarded_step(w->world, dt, w->opt.stepper == SX_ODESIM_STEPPER_QUICK,
                                          inner, sizeof inner);
    w->steps++;
    w->t += dt;
    if (st != SX_OK) {
        w->broken = st == SX_ERR_SOLVER;
        snprintf(err, errlen, "ode: solver breakdown at step %ld, t = %.9g s (dt %g, erp %g, "
                 "cfm %g): %s", w->steps, w->t, dt, w->opt.erp,
                 sx_odesim_effective_cfm(&w->opt, dt), inner);
        return st;
    }
    for (int b = 1; b < w->L->body_count; b++) {
        if (w->body[b] == NULL)
            continue;
        const dReal *p = dBodyGetPosition(w->body[b]), *v = dBodyGetLinearVel(w->body[b]);
        const dReal *a = dBodyGetAngularVel(w->body[b]);
        if (!isfinite(p[0] + p[1] + p[2] + v[0] + v[1] + v[2] + a[0] + a[1] + a[2])) {
            snprintf(err, errlen, "ode: solver breakdown: non-finite state of body '%s' after "
                     "step %ld (dt %g, stepper %s, erp %g, cfm %g)", w->L->bodies[b].name,
                     w->steps, dt, sx_odesim_stepper_name(w->opt.stepper), w->opt.erp,
                     sx_odesim_effective_cfm(&w->opt, dt));
            return SX_ERR_SOLVER;
        }
    }
    return SX_OK;
}

sx_status lo_world_step_erp(lo_world *w, double dt, double erp, const double *angle_ref,
                            char *err, size_t errlen)
{
    const double erp0 = w->opt.erp;
    w->opt.erp = erp; /* the joints' (the world's) and the per-step rows' (by hand) */
    dWorldSetERP(w->world, erp);
    sx_status st = lo_world_step_ref(w, dt, angle_ref, err, errlen);
    w->opt.erp = erp0;
    if (!w->broken)
        dWorldSetERP(w->world, erp0);
    return st;
}

void lo_world_restore(lo_world *w, const sx_odesim_body_state *s, double t)
{
    for (int b = 1; b < w->L->body_count; b++) {
        if (w->body[b] == NULL)
            continue;
        const sx_odesim_body_state *x = &s[b];
        dQuaternion q = {x->quat[0], x->quat[1], x->quat[2], x->quat[3]};
        dBodySetPosition(w->body[b], x->pos[0], x->pos[1], x->pos[2]);
        dBodySetQuaternion(w->body[b], q);
        dBodySetLinearVel(w->body[b], x->lvel[0], x->lvel[1], x->lvel[2]);
        dBodySetAngularVel(w->body[b], x->avel[0], x->avel[1], x->avel[2]);
    }
    w->t = t;
}

sx_status lo_world_stagger(lo_world *w, double dt, const double *angle_ref, char *err,
                           size_t errlen)
{
    const sx_linkage *L = w->L;
    const int nb = L->body_count, nl = L->load_count;
    double *saved = calloc((size_t)nb * 13 + (size_t)nl + 1, sizeof *saved);
    if (saved == NULL) {
        snprintf(err, errlen, "ode: out of memory");
        return SX_ERR_NOMEM;
    }
    double *rate0 = saved + (size_t)nb * 13;
    for (int b = 1; b < nb; b++) {
        if (w->body[b] == NULL)
            continue;
        double *s = saved + 13 * b;
        memcpy(s, dBodyGetPosition(w->body[b]), 3 * sizeof *s);
        memcpy(s + 3, dBodyGetQuaternion(w->body[b]), 4 * sizeof *s);
        memcpy(s + 7, dBodyGetLinearVel(w->body[b]), 3 * sizeof *s);
        memcpy(s + 10, dBodyGetAngularVel(w->body[b]), 3 * sizeof *s);
    }
    for (int k = 0; k < nl; k++)
        rate0[k] = lo_damper_rate(w, k);
    const double t0 = w->t;
    w->rate_history = 0; /* the half step's dampers see the state's own rates */
    sx_status st = lo_world_step_ref(w, 0.5 * dt, angle_ref, err, errlen);
    w->t = t0;
    for (int k = 0; st == SX_OK && k < nl; k++) /* the history on the same linear rate */
        w->rate_prev[k] = 3.0 * lo_damper_rate(w, k) - 2.0 * rate0[k];
    for (int b = 1; st == SX_OK && b < nb; b++) {
        if (w->body[b] == NULL)
            continue;
        const double *s = saved + 13 * b;
        const dReal *vh = dBodyGetLinearVel(w->body[b]), *ah = dBodyGetAngularVel(w->body[b]);
        const double nv[3] = {2 * s[7] - vh[0], 2 * s[8] - vh[1], 2 * s[9] - vh[2]};
        const double na[3] = {2 * s[10] - ah[0], 2 * s[11] - ah[1], 2 * s[12] - ah[2]};
        dQuaternion q = {s[3], s[4], s[5], s[6]};
        dBodySetPosition(w->body[b], s[0], s[1], s[2]);
        dBodySetQuaternion(w->body[b], q);
        dBodySetLinearVel(w->body[b], nv[0], nv[1], nv[2]);
        dBodySetAngularVel(w->body[b], na[0], na[1], na[2]);
    }
    w->rate_history = 1;
    free(saved);
    return st;
}

/* Every ODE body at the poses qa with the secants (qa - qb) / dt as velocities. */
static void set_secant(lo_world *w, const double *qa, const double *qb, double dt)
{
    for (int b = 1; b < w->L->body_count; b++) {
        if (w->body[b] == NULL)
            continue;
        const sx_link_body *B = &w->L->bodies[b];
        const double *pa = qa + 3 * (b - 1), *pb = qb + 3 * (b - 1);
        double ra[2], rb[2];
        com_offset(B, pa[2], ra);
        com_offset(B, pb[2], rb);
        dMatrix3 R;
        dRFromAxisAndAngle(R, 0.0, 0.0, 1.0, pa[2]);
        dBodySetPosition(w->body[b], pa[0] + ra[0], pa[1] + ra[1], 0.0);
        dBodySetRotation(w->body[b], R);
        dBodySetLinearVel(w->body[b], (pa[0] + ra[0] - pb[0] - rb[0]) / dt,
                          (pa[1] + ra[1] - pb[1] - rb[1]) / dt, 0.0);
        dBodySetAngularVel(w->body[b], 0.0, 0.0, (pa[2] - pb[2]) / dt);
    }
}

sx_status lo_world_motion_start(lo_world *w, double dt, const double *angle_ref, char *err,
                                size_t errlen)
{
    const double t0 = w->t, ts = t0 - LO_MOTION_WARMUP * dt;
    double *q[3] = {w->servo_q, w->servo_q + w->n, w->servo_q + 2 * w->n};
    sx_status st = SX_OK;
    for (int i = 0; i < 3 && st == SX_OK; i++)
        st = w->servo->poses(w->servo->ctx, sx_odesim_motion_input(w->law, ts - i * dt), q[i],
                             err, errlen);
    if (st != SX_OK)
        return st;
    set_secant(w, q[1], q[2], dt); /* the dampers' rates the step before */
    for (int k = 0; k < w->L->load_count; k++)
        w->rate_prev[k] = lo_damper_rate(w, k);
    set_secant(w, q[0], q[1], dt);
    w->rate_history = 1;
    w->t = ts;
    for (int k = 0; k < LO_MOTION_WARMUP && st == SX_OK; k++)
        st = lo_world_step_ref(w, dt, angle_ref, err, errlen);
    w->t = t0;
    w->steps = 0;
    return st;
}

/* Point pt's body and offset from its centre of mass (a massless block's point: its pin's
 * partner's point; a ground point: body 0, its fixed coordinates). */
static void point_site(const lo_world *w, int pt, int *body, double u[2])
{
    const sx_linkage *L = w->L;
    int b = L->points[pt].body;
    const double *l = L->points[pt].local;
    if (b != SX_LINK_GROUND && w->pin_of[b] >= 0) { /* the block's point is its pin's */
        const sx_link_joint *j = &L->joints[w->pin_of[b]];
        const int other = j->body[0] == b ? j->point[1] : j->point[0];
        b = L->points[other].body;
        l = L->points[other].local;
    }
    *body = b;
    const double *com = b == SX_LINK_GROUND ? (const double[2]){0.0, 0.0} : L->bodies[b].com;
    u[0] = l[0] - com[0];
    u[1] = l[1] - com[1];
}

int lo_separation_pairs(const lo_world *w, lo_sep_pair *out)
{
    const sx_linkage *L = w->L;
    int n = 0;
    for (int k = 0; k < L->joint_count; k++) {
        const sx_link_joint *j = &L->joints[k];
        if (w->kind[k] == LO_MERGED_PIN)
            continue; /* the block's point is its partner's by construction */
        int p0 = j->point[0];
        if (w->kind[k] == LO_MERGED_GUIDE) { /* the partner's pin point */
            const sx_link_joint *jp = &L->joints[w->pin_of[j->body[0]]];
            p0 = jp->body[0] == j->body[0] ? jp->point[1] : jp->point[0];
        }
        lo_sep_pair *q = &out[n++];
        q->joint = k;
        point_site(w, p0, &q->body[0], q->u[0]);
        point_site(w, j->point[1], &q->body[1], q->u[1]);
        q->line_body = j->type == SX_LINK_PRISMATIC ? j->body[1] : -1;
        q->axis[0] = j->axis[0];
        q->axis[1] = j->axis[1];
    }
    return n;
}

/* A site's world position in the captured state s; the body's Y axis is Z x X there. */
static void site_pos(const sx_odesim_body_state *s, int b, const double u[2], double r[3])
{
    if (b == SX_LINK_GROUND) {
        r[0] = u[0], r[1] = u[1], r[2] = 0.0;
        return;
    }
    const double *x = s[b].axis, *z = s[b].zaxis;
    const double y[3] = {z[1] * x[2] - z[2] * x[1], z[2] * x[0] - z[0] * x[2],
                         z[0] * x[1] - z[1] * x[0]};
    for (int i = 0; i < 3; i++)
        r[i] = s[b].pos[i] + x[i] * u[0] + y[i] * u[1];
}

double lo_separation(const lo_sep_pair *pairs, int count, const sx_odesim_body_state *s,
                     int *joint)
{
    double worst = 0.0;
    for (int i = 0; i < count; i++) {
        const lo_sep_pair *q = &pairs[i];
        double r0[3], r1[3];
        site_pos(s, q->body[0], q->u[0], r0);
        site_pos(s, q->body[1], q->u[1], r1);
        const double d[3] = {r0[0] - r1[0], r0[1] - r1[1], r0[2] - r1[2]};
        double sep = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
        if (q->line_body >= 0) {
            double c = 1.0, sn = 0.0; /* the line's body's rotation, as its X axis */
            if (q->line_body != SX_LINK_GROUND) {
                const double *x = s[q->line_body].axis, h = sqrt(x[0] * x[0] + x[1] * x[1]);
                c = x[0] / h, sn = x[1] / h;
            }
            const double n[2] = {-(sn * q->axis[0] + c * q->axis[1]),
                                 c * q->axis[0] - sn * q->axis[1]};
            sep = hypot(n[0] * d[0] + n[1] * d[1], d[2]);
        }
        if (sep > worst) {
            worst = sep;
            *joint = q->joint;
        }
    }
    return worst;
}
