/* linkage_run.c -- a whole ODE run of a linkage (odesim_linkage.h): the step rows at
 * their own instants (run.c's reading of the leapfrog: positions x_n, velocities the mean
 * of those before and after step n, accelerations their difference / dt, reactions step
 * n's feedback), the warm-up rows extrapolated, the sample rows interpolated linearly
 * between two steps, the stop row at the input's stop the state of a stop step (run.c's
 * exact_stop; odesim/README.md "The stop row"). */
#include "odesim_linkage_internal.h"
#include "mechanism_linkage_scissor.h" /* sx_scissor_body_pole (emit_scissor) */

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define WARMUP 3 /* steps whose accelerations and forces are extrapolated (run.c) */
#define RING (WARMUP + 2)
#define STOP_SETTLE 2   /* the stop step's settling steps (run.c) */
#define SNAPS (RING + 3) /* the states before the last steps (run.c) */

/* A step row: these, then bodies [body_count][SX_LB_FIELDS], points
 * [point_count][SX_HINGE_FIELDS], reactions [joint_count][SX_LJ_FIELDS]. */
enum { ROW_T, ROW_S, ROW_RATE, ROW_ACC, ROW_DRIVE, ROW_ENERGY, ROW_FIXED };

typedef struct lrun {
    const sx_linkage *L;
    lo_world *w;
    double dt;
    size_t row_len, body_off, point_off, reaction_off;
    double *rows[RING];
    long computed;
    sx_odesim_body_state *before, *after; /* [body_count]: around the step being read */
    sx_odesim_body_state *snaps[SNAPS];   /* snaps[n % SNAPS]: the state before step n */
    double *rates[SNAPS];                 /* [load_count]: the dampers' history then */
    sx_odesim_body_state *trial;          /* [2 body_count]: the stop step's start, end */
    double *stop_row;                     /* [row_len] */
    lo_kin *kin;                          /* [body_count] at the row being filled */
    double *phi_prev;                     /* [body_count] unwrapped angles of the last row */
    double *angle_ref;                    /* [joint_count] joints' angles of the last row */
    double *block_rot;                    /* [body_count][2]: a block's cos, sin of angle0 */
    int *point_emit, point_emits;         /* the points written into the result */
    int *point_fill, point_fills;         /* the points a step row computes: those, the
                                             joints' first points, the loads' and drive's */
    int *fill_body;                       /* [point_fills]: their bodies, and */
    double *fill_u;                       /* [point_fills][2] local - com (compact: the
                                             linkage's point and body records are wide) */
    int bodies_out;                       /* the bodies written into the result */
    lo_sep_pair *sep;                     /* [joint_count]: health_update's pairs */
    int sep_count;
    const lo_outputs *sink;               /* a scissor result's mapping, or NULL */
    int axis_pair;                        /* sep[] index of the sink's guide, -1 */
    const double *prev;                   /* the step row before the sampled a (NULL: none) */
    double peak_seen;                     /* the largest scissor joint force emitted, N */
    double *sink_hinges, *sink_forces;    /* a scissor row being appended */
    sx_status sink_status;
    unsigned char *phi_used;              /* [body_count]: the angles a row needs (the
                                             input's, torsion's, the motor's, a guide's) */
    int *angle_joints, angle_joint_count; /* the joints whose angle_ref the steps read */
    /* the energy balance */
    double energy0, loss, work, prev_loss_rate, prev_power, max_kin, max_work;
    sx_linkage_result *out;
    long next_sample;
    sx_odesim_linkage_stats *stats;
    sx_run_poll poll;
} lrun;

static double cross2(const double a[2], const double b[2])
{
    return a[0] * b[1] - a[1] * b[0];
}

/* A point at u = local - com of a body with kinematics k (lo_point_kin). */
static void point_kin_u(const lo_kin *k, const double u[2], double out[6])
{
    const double rho[2] = {k->R[0] * u[0] + k->R[1] * u[1], k->R[2] * u[0] + k->R[3] * u[1]};
    const double w2 = k->omega * k->omega;
    out[SX_HX] = k->c[0] + rho[0];
    out[SX_HY] = k->c[1] + rho[1];
    out[SX_HVX] = k->v[0] - k->omega * rho[1];
    out[SX_HVY] = k->v[1] + k->omega * rho[0];
    out[SX_HAX] = k->a[0] - k->alpha * rho[1] - w2 * rho[0];
    out[SX_HAY] = k->a[1] + k->alpha * rho[0] - w2 * rho[1];
}

void lo_point_kin(const sx_linkage *L, const lo_kin *k, int b, const double l[2], double out[6])
{
    const double *com = L->bodies[b].com;
    const double u[2] = {l[0] - com[0], l[1] - com[1]};
    point_kin_u(k, u, out);
}

/* The moving bodies' kinematics at t_n from the snapshots around step n. */
static void ode_body_kin(lrun *rs, int b)
{
    const sx_odesim_body_state *s0 = &rs->before[b], *s1 = &rs->after[b];
    lo_kin *k = &rs->kin[b];
    if (rs->phi_used[b]) {
        const double raw = atan2(s0->axis[1], s0->axis[0]);
        k->phi = raw + 2.0 * M_PI * nearbyint((rs->phi_prev[b] - raw) / (2.0 * M_PI));
    }
    /* the rotation from the body's own X axis (cos phi, sin phi), not a sincos of phi */
    const double r = sqrt(s0->axis[0] * s0->axis[0] + s0->axis[1] * s0->axis[1]);
    const double c = s0->axis[0] / r, s = s0->axis[1] / r;
    k->R[0] = c, k->R[1] = -s, k->R[2] = s, k->R[3] = c;
    for (int i = 0; i < 2; i++) {
        k->c[i] = s0->pos[i];
        k->v[i] = 0.5 * (s0->lvel[i] + s1->lvel[i]);
        k->a[i] = (s1->lvel[i] - s0->lvel[i]) / rs->dt;
    }
    k->omega = 0.5 * (s0->avel[2] + s1->avel[2]);
    k->alpha = (s1->avel[2] - s0->avel[2]) / rs->dt;
}

/* A massless block's kinematics: its pin point on its partner, its angle its guide's. */
static void block_kin(lrun *rs, int b)
{
    const sx_linkage *L = rs->L;
    const lo_world *w = rs->w;
    const sx_link_joint *jp = &L->joints[w->pin_of[b]], *jg = &L->joints[w->guide_of[b]];
    const int mine = jp->body[0] == b ? jp->point[0] : jp->point[1];
    const int theirs = jp->body[0] == b ? jp->point[1] : jp->point[0];
    double pin[6];
    lo_point_kin(L, &rs->kin[w->partner_of[b]], w->partner_of[b], L->points[theirs].local, pin);
    const lo_kin *y = &rs->kin[jg->body[1]];
    lo_kin *k = &rs->kin[b];
    k->phi = y->phi + w->angle0[w->guide_of[b]];
    k->omega = y->omega;
    k->alpha = y->alpha;
    const double *r0 = rs->block_rot + 2 * b; /* R(phi) = R(phi_guide) R(angle0) */
    k->R[0] = y->R[0] * r0[0] + y->R[1] * r0[1];
    k->R[1] = y->R[1] * r0[0] - y->R[0] * r0[1];
    k->R[2] = y->R[2] * r0[0] + y->R[3] * r0[1];
    k->R[3] = y->R[3] * r0[0] - y->R[2] * r0[1];
    const double *l = L->points[mine].local, *com = L->bodies[b].com;
    const double u[2] = {com[0] - l[0], com[1] - l[1]};
    const double rho[2] = {k->R[0] * u[0] + k->R[1] * u[1], k->R[2] * u[0] + k->R[3] * u[1]};
    const double w2 = k->omega * k->omega;
    k->c[0] = pin[SX_HX] + rho[0];
    k->c[1] = pin[SX_HY] + rho[1];
    k->v[0] = pin[SX_HVX] - k->omega * rho[1];
    k->v[1] = pin[SX_HVY] + k->omega * rho[0];
    k->a[0] = pin[SX_HAX] - k->alpha * rho[1] - w2 * rho[0];
    k->a[1] = pin[SX_HAY] + k->alpha * rho[0] - w2 * rho[1];
}

/* The slide of prismatic joint j (s, s', s'') from its points' kinematics. */
static void slide_of(const lrun *rs, const sx_link_joint *j, double out[3])
{
    double p0[6], p1[6];
    lo_point_kin(rs->L, &rs->kin[j->body[0]], j->body[0], rs->L->points[j->point[0]].local, p0);
    lo_point_kin(rs->L, &rs->kin[j->body[1]], j->body[1], rs->L->points[j->point[1]].local, p1);
    const lo_kin *k1 = &rs->kin[j->body[1]];
    const double e[2] = {k1->R[0] * j->axis[0] + k1->R[1] * j->axis[1],
                         k1->R[2] * j->axis[0] + k1->R[3] * j->axis[1]};
    const double ke[2] = {-e[1], e[0]};
    const double d[2] = {p0[SX_HX] - p1[SX_HX], p0[SX_HY] - p1[SX_HY]};
    const double v[2] = {p0[SX_HVX] - p1[SX_HVX], p0[SX_HVY] - p1[SX_HVY]};
    const double a[2] = {p0[SX_HAX] - p1[SX_HAX], p0[SX_HAY] - p1[SX_HAY]};
    const double w = k1->omega;
    out[0] = e[0] * d[0] + e[1] * d[1];
    out[1] = e[0] * v[0] + e[1] * v[1] + w * (ke[0] * d[0] + ke[1] * d[1]);
    out[2] = e[0] * a[0] + e[1] * a[1] + 2.0 * w * (ke[0] * v[0] + ke[1] * v[1]) +
             k1->alpha * (ke[0] * d[0] + ke[1] * d[1]) - w * w * out[0];
}

/* The input s, s', s'' of the row. */
static void input_of(const lrun *rs, double out[3])
{
    const sx_link_input *in = &rs->L->input;
    if (in->kind == SX_INPUT_BODY_ANGLE) {
        const lo_kin *k = &rs->kin[in->index];
        out[0] = k->phi, out[1] = k->omega, out[2] = k->alpha;
        return;
    }
    const sx_link_joint *j = &rs->L->joints[in->index];
    if (in->kind == SX_INPUT_JOINT_SLIDE) {
        slide_of(rs, j, out);
        return;
    }
    const lo_kin *k0 = &rs->kin[j->body[0]], *k1 = &rs->kin[j->body[1]];
    out[0] = k0->phi - k1->phi;
    out[1] = k0->omega - k1->omega;
    out[2] = k0->alpha - k1->alpha;
}

/* Reaction of joint k on body[0] by body[1] at point[0] (fixed frame) from step n's
 * feedback; *motor gets a motor's torque (motion mode) taken out of mz. */
static void reaction_of(const lrun *rs, int k, const double *points, double out[3], double *motor)
{
    const sx_linkage *L = rs->L;
    const lo_world *w = rs->w;
    const sx_link_joint *j = &L->joints[k];
    const dJointFeedback *fb = &w->fb[k];
    const double *p0 = points + (size_t)j->point[0] * SX_HINGE_FIELDS;
    if (w->kind[k] == LO_MERGED_PIN || w->kind[k] == LO_MERGED_GUIDE) {
        lo_joint_force(w, k, out); /* through the block: no moment */
        out[2] = 0.0;
        return;
    }
    const int att = w->swapped[k] ? j->body[1] : j->body[0];
    const double f[2] = {fb->f1[0], fb->f1[1]};
    const double arm[2] = {rs->kin[att].c[0] - p0[SX_HX], rs->kin[att].c[1] - p0[SX_HY]};
    const double m = fb->t1[2] + cross2(arm, f), sign = w->swapped[k] ? -1.0 : 1.0;
    out[0] = sign * f[0], out[1] = sign * f[1], out[2] = sign * m;
    if (L->drive.mode == SX_DRIVE_MOTION && L->drive.site == SX_DRIVE_SITE_JOINT &&
        L->drive.joint == k) {
        *motor = out[2]; /* a hinge carries no moment about its axis but the motor's */
        out[2] -= *motor;
    }
}

/* The drive's power at the row: magnitude times the rate of its site's coordinate. */
static double drive_power(const lrun *rs, const double *row)
{
    const sx_linkage *L = rs->L;
    const sx_link_drive *d = &L->drive;
    const double f = row[ROW_DRIVE];
    if (d->site == SX_DRIVE_SITE_POINT) {
        const double *p = row + rs->point_off + (size_t)d->point * SX_HINGE_FIELDS;
        return f * (d->direction[0] * p[SX_HVX] + d->direction[1] * p[SX_HVY]);
    }
    if (d->site == SX_DRIVE_SITE_BODY)
        return f * rs->kin[d->body].omega;
    if (d->site == SX_DRIVE_SITE_JOINT) {
        const sx_link_joint *j = &L->joints[d->joint];
        if (j->type == SX_LINK_REVOLUTE)
            return f * (rs->kin[j->body[0]].omega - rs->kin[j->body[1]].omega);
        double sl[3];
        slide_of(rs, j, sl);
        return f * sl[1];
    }
    return 0.0;
}

/* T + V + the constant loads' potential at the row; *loss_rate the dampers' power. */
static double mechanical_energy(lrun *rs, const double *row, double *loss_rate)
{
    const sx_linkage *L = rs->L;
    double T = 0.0, V = 0.0;
    *loss_rate = 0.0;
    for (int b = 1; b < L->body_count; b++) {
        const sx_link_body *B = &L->bodies[b];
        const lo_kin *k = &rs->kin[b];
        T += 0.5 * B->mass * (k->v[0] * k->v[0] + k->v[1] * k->v[1]) +
             0.5 * B->inertia * k->omega * k->omega;
        V -= B->mass * (L->gravity[0] * k->c[0] + L->gravity[1] * k->c[1]);
    }
    rs->max_kin = fmax(rs->max_kin, T);
    for (int i = 0; i < L->load_count; i++) {
        const sx_link_load *ld = &L->loads[i];
        const double *p0 = row + rs->point_off + (size_t)ld->point[0] * SX_HINGE_FIELDS;
        const double *p1 = row + rs->point_off + (size_t)ld->point[1] * SX_HINGE_FIELDS;
        if (ld->type == SX_LOAD_POINT_FORCE) {
            V -= ld->value[0] * p0[SX_HX] + ld->value[1] * p0[SX_HY];
        } else if (ld->type == SX_LOAD_BODY_TORQUE) {
            V -= ld->value[0] * (ld->body == SX_LINK_GROUND ? 0.0 : rs->kin[ld->body].phi);
        } else if (ld->type == SX_LOAD_TORSION) {
            const sx_link_joint *j = &L->joints[ld->joint];
            const double e = rs->kin[j->body[0]].phi - rs->kin[j->body[1]].phi - ld->free_value;
            const double r = rs->kin[j->body[0]].omega - rs->kin[j->body[1]].omega;
            V += 0.5 * ld->stiffness * e * e;
            *loss_rate += ld->damping * r * r;
        } else {
            const double d[2] = {p0[SX_HX] - p1[SX_HX], p0[SX_HY] - p1[SX_HY]};
            const double len = hypot(d[0], d[1]), e = len - ld->free_value;
            const double r = len > 0.0 ? (d[0] * (p0[SX_HVX] - p1[SX_HVX]) +
                                          d[1] * (p0[SX_HVY] - p1[SX_HVY])) / len : 0.0;
            V += 0.5 * ld->stiffness * e * e;
            *loss_rate += ld->damping * r * r;
        }
    }
    return T + V;
}

/* Row n's energy: the drive's work and the dampers' loss by the trapezoid rule. */
static void account_energy(lrun *rs, long n, double *row)
{
    double loss_rate;
    const double E = mechanical_energy(rs, row, &loss_rate);
    const double power = drive_power(rs, row);
    if (n > 0) {
        rs->loss += 0.5 * rs->dt * (loss_rate + rs->prev_loss_rate);
        rs->work += 0.5 * rs->dt * (power + rs->prev_power);
    }
    rs->prev_loss_rate = loss_rate;
    rs->prev_power = power;
    rs->max_work = fmax(rs->max_work, fabs(rs->work));
    const double total = E + rs->loss - rs->work;
    if (n == 0)
        rs->energy0 = total;
    row[ROW_ENERGY] = total - rs->energy0;
}

/* The bodies' kinematics (rs->kin) from the snapshots rs->before, rs->after. */
static void fill_kin(lrun *rs)
{
    const sx_linkage *L = rs->L;
    const lo_world *w = rs->w;
    memset(&rs->kin[0], 0, sizeof rs->kin[0]);
    rs->kin[0].R[0] = rs->kin[0].R[3] = 1.0; /* the ground */
    for (int b = 1; b < L->body_count; b++)
        if (w->body[b] != NULL)
            ode_body_kin(rs, b);
    for (int b = 1; b < L->body_count; b++)
        if (w->pin_of[b] >= 0)
            block_kin(rs, b);
}

/* Row n at t_n from the snapshots before and after step n and step n's feedback (n < 0:
 * the stop step's row at t, its energy the caller's). */
static void fill_row_at(lrun *rs, long n, double t, double *row);
static void fill_row(lrun *rs, long n, double *row)
{
    fill_row_at(rs, n, (double)n * rs->dt, row);
}

static void fill_row_at(lrun *rs, long n, double t, double *row)
{
    const sx_linkage *L = rs->L;
    const lo_world *w = rs->w;
    fill_kin(rs); /* every field but the ground body's (0 from calloc) is written below */
    row[ROW_T] = t;
    for (int b = 1; b < L->body_count; b++) {
        const lo_kin *k = &rs->kin[b];
        double *o = row + rs->body_off + (size_t)b * SX_LB_FIELDS;
        o[SX_LB_X] = k->c[0], o[SX_LB_Y] = k->c[1], o[SX_LB_PHI] = k->phi;
        o[SX_LB_VX] = k->v[0], o[SX_LB_VY] = k->v[1], o[SX_LB_OMEGA] = k->omega;
        o[SX_LB_AX] = k->a[0], o[SX_LB_AY] = k->a[1], o[SX_LB_ALPHA] = k->alpha;
        if (rs->phi_used[b])
            rs->phi_prev[b] = k->phi;
    }
    double *points = row + rs->point_off;
    for (int i = 0; i < rs->point_fills; i++)
        point_kin_u(&rs->kin[rs->fill_body[i]], rs->fill_u + 2 * i,
                    points + (size_t)rs->point_fill[i] * SX_HINGE_FIELDS);
    input_of(rs, row + ROW_S);
    double motor = 0.0;
    for (int k = 0; k < L->joint_count; k++)
        reaction_of(rs, k, points, row + rs->reaction_off + (size_t)k * SX_LJ_FIELDS, &motor);
    for (int i = 0; i < rs->angle_joint_count; i++) {
        const sx_link_joint *j = &L->joints[rs->angle_joints[i]];
        rs->angle_ref[rs->angle_joints[i]] = rs->kin[j->body[0]].phi - rs->kin[j->body[1]].phi;
    }
    row[ROW_DRIVE] = L->drive.mode != SX_DRIVE_MOTION ? w->drive_applied
                     : w->servo_joint >= 0            ? lo_servo_force(w)
                                                      : motor;
    const lo_outputs *sk = rs->sink;
    if (n >= 0 && sk != NULL && sk->k0_residual != NULL && sk->k0_body >= 0 &&
        w->body[sk->k0_body] != NULL) { /* K0's equation along Y (the scissor run's check) */
        const double m = L->bodies[sk->k0_body].mass;
        const int i11 = sk->joint_of[sx_odesim_joint_i11(sk->topo)];
        const double fy_on_b1 = row[rs->reaction_off + (size_t)i11 * SX_LJ_FIELDS + SX_LJ_FY];
        const double res = row[ROW_DRIVE] + m * L->gravity[1] - fy_on_b1 -
                           m * rs->kin[sk->k0_body].a[1];
        *sk->k0_residual = fmax(*sk->k0_residual, fabs(res));
    }
    if (n >= 0)
        account_energy(rs, n, row);
}

static void capture(const lo_world *w, sx_odesim_body_state *s)
{
    for (int b = 1; b < w->L->body_count; b++) {
        if (w->body[b] == NULL)
            continue;
        const dReal *p = dBodyGetPosition(w->body[b]), *R = dBodyGetRotation(w->body[b]);
        const dReal *v = dBodyGetLinearVel(w->body[b]), *a = dBodyGetAngularVel(w->body[b]);
        for (int i = 0; i < 3; i++) {
            s[b].pos[i] = p[i];
            s[b].lvel[i] = v[i];
            s[b].avel[i] = a[i];
            s[b].axis[i] = R[4 * i];
            s[b].zaxis[i] = R[4 * i + 2];
        }
        memcpy(s[b].quat, dBodyGetQuaternion(w->body[b]), sizeof s[b].quat);
    }
}

static void health_update(lrun *rs, double t)
{
    sx_odesim_linkage_stats *st = rs->stats;
    for (int b = 1; b < rs->L->body_count; b++) {
        if (rs->w->body[b] == NULL)
            continue;
        const sx_odesim_body_state *s = &rs->after[b];
        st->max_z = fmax(st->max_z, fabs(s->pos[2]));
        st->max_tilt = fmax(st->max_tilt, atan2(hypot(s->zaxis[0], s->zaxis[1]), s->zaxis[2]));
    }
    int joint = -1;
    if (rs->axis_pair >= 0) /* i_11's distance from its axis (the scissor summary's) */
        *rs->sink->axis_offset = fmax(*rs->sink->axis_offset,
                                      lo_separation(rs->sep + rs->axis_pair, 1, rs->after, &joint));
    const double sep = lo_separation(rs->sep, rs->sep_count, rs->after, &joint);
    if (sep > st->run.max_separation) {
        st->run.max_separation = sep;
        st->run.max_separation_joint = joint;
        st->run.max_separation_t = t;
    }
}

/* Take step n and compute its row into the ring. */
static sx_status advance(lrun *rs, char *err, size_t errlen)
{
    const long n = rs->computed;
    sx_status st = sx_run_poll_step(&rs->poll, (double)n * rs->dt, n, err, errlen);
    if (rs->L->load_count > 0)
        memcpy(rs->rates[n % SNAPS], rs->w->rate_prev, (size_t)rs->L->load_count * sizeof(double));
    if (st == SX_OK)
        st = lo_world_step_ref(rs->w, rs->dt, rs->angle_ref, err, errlen);
    if (st != SX_OK)
        return st;
    rs->before = rs->snaps[n % SNAPS];
    rs->after = rs->snaps[(n + 1) % SNAPS];
    capture(rs->w, rs->after);
    fill_row(rs, n, rs->rows[n % RING]);
    health_update(rs, (double)(n + 1) * rs->dt);
    rs->computed++;
    return SX_OK;
}

/* Steps 0..WARMUP-1's accelerations, reactions (and a motor's torque) extrapolated
 * linearly from steps WARMUP and WARMUP + 1 (run.c's warm-up, O(dt^2)); the energy is
 * re-accounted from the rows' velocities, which are kept. */
static void warmup_extrapolate(lrun *rs)
{
    const sx_linkage *L = rs->L;
    const double *ra = rs->rows[WARMUP], *rb = rs->rows[WARMUP + 1];
    for (long n = 0; n < WARMUP; n++) {
        double *r = rs->rows[n];
        const double f = (double)(n - WARMUP);
#define EXTRAP(i) (r[i] = ra[i] + f * (rb[i] - ra[i]))
        EXTRAP(ROW_ACC);
        if (L->drive.mode == SX_DRIVE_MOTION)
            EXTRAP(ROW_DRIVE);
        for (int b = 1; b < L->body_count; b++) {
            const size_t o = rs->body_off + (size_t)b * SX_LB_FIELDS;
            EXTRAP(o + SX_LB_AX), EXTRAP(o + SX_LB_AY), EXTRAP(o + SX_LB_ALPHA);
        }
        for (int p = 0; p < L->point_count; p++) {
            const size_t o = rs->point_off + (size_t)p * SX_HINGE_FIELDS;
            EXTRAP(o + SX_HAX), EXTRAP(o + SX_HAY);
        }
        for (size_t i = rs->reaction_off; i < rs->row_len; i++)
            EXTRAP(i);
#undef EXTRAP
    }
}

#define AT(i) (a[i] + f * (b[i] - a[i]))
/* The row a + f (b - a) at time t appended to the scissor result (rs->sink), as
 * sx_linkage_scissor_result appends a linkage result's row. */
static void emit_scissor(lrun *rs, const double *a, const double *b, double f, double t)
{
    const lo_outputs *s = rs->sink;
    const sx_topology *topo = s->topo;
    for (int p = 0; p < topo->point_count; p++)
        for (int i = 0; i < SX_HINGE_FIELDS; i++)
            rs->sink_hinges[p * SX_HINGE_FIELDS + i] =
                AT(rs->point_off + (size_t)s->point_of[p] * SX_HINGE_FIELDS + i);
    for (int j = 0; j < topo->joint_count; j++) {
        const size_t o = rs->reaction_off + (size_t)s->joint_of[j] * SX_LJ_FIELDS;
        const double fx = rs->sink_forces[2 * j] = AT(o + SX_LJ_FX);
        const double fy = rs->sink_forces[2 * j + 1] = AT(o + SX_LJ_FY);
        /* the largest |force| so far and the error of reading it by linear interpolation,
         * f (1 - f)/2 times the second difference of the steps prev, a, b (run stats'
         * peak_force_interp, odesim/README.md "Peak-force error") */
        const double mag = hypot(fx, fy);
        if (!(mag > rs->peak_seen))
            continue;
        rs->peak_seen = mag;
        double interp = 0.0;
        const double *p = rs->prev;
        if (p != NULL && f > 0.0 && f < 1.0) {
            const double w = 0.5 * f * (1.0 - f);
            const size_t x = o + SX_LJ_FX, y = o + SX_LJ_FY;
            interp = mag - hypot(fx - w * (b[x] - 2.0 * a[x] + p[x]), fy - w * (b[y] - 2.0 * a[y] + p[y]));
        }
        if (s->peak_interp != NULL)
            *s->peak_interp = interp;
    }
    const sx_row_values v = {.t = t,
                             .theta = AT(ROW_S),
                             .omega = AT(ROW_RATE),
                             .delta = AT(ROW_ACC),
                             .prism_x = AT(rs->reaction_off + (size_t)s->guide * SX_LJ_FIELDS + SX_LJ_FX),
                             .drive_force = AT(ROW_DRIVE),
                             .hinges = rs->sink_hinges,
                             .forces = rs->sink_forces};
    sx_result *out = s->scissor;
    sx_status st = sx_result_append_values(out, topo, &v);
    for (int u = 2; st == SX_OK && out->unit_angles && u <= topo->units; u++) {
        const size_t pa = rs->body_off + (size_t)sx_scissor_body_pole(u, SX_POLE_A) * SX_LB_FIELDS;
        const size_t pb = rs->body_off + (size_t)sx_scissor_body_pole(u, SX_POLE_B) * SX_LB_FIELDS;
        double *w = sx_result_unit_angle(out, out->rows - 1, u);
        w[0] = AT(pa + SX_LB_PHI) - AT(pb + SX_LB_PHI);
        w[1] = AT(pa + SX_LB_OMEGA) - AT(pb + SX_LB_OMEGA);
    }
    if (st != SX_OK && rs->sink_status == SX_OK)
        rs->sink_status = st;
}

/* Append the row a + f (b - a) at time t to the result. */
static void emit(lrun *rs, const double *a, const double *b, double f, double t)
{
    sx_linkage_result *o = rs->out;
    const size_t k = o->rows++;
    const sx_linkage *L = rs->L;
    double v[3];
    o->t[k] = t;
    for (int i = 0; i < 3; i++)
        v[i] = AT(ROW_S + i);
    memcpy(o->input + 3 * k, v, sizeof v);
    o->drive[k] = AT(ROW_DRIVE);
    o->input_force[k] = NAN;
    o->energy[k] = AT(ROW_ENERGY);
    if (rs->sink != NULL) {
        emit_scissor(rs, a, b, f, t);
        return;
    }
    for (int q = 0; rs->bodies_out && q < L->body_count; q++)
        for (int i = 0; i < SX_LB_FIELDS; i++)
            sx_linkage_result_body(o, k, q)[i] = AT(rs->body_off + (size_t)q * SX_LB_FIELDS + i);
    for (int e = 0; e < rs->point_emits; e++) {
        const int p = rs->point_emit[e];
        for (int i = 0; i < SX_HINGE_FIELDS; i++)
            sx_linkage_result_point(o, k, p)[i] = AT(rs->point_off + (size_t)p * SX_HINGE_FIELDS + i);
    }
    for (int j = 0; j < L->joint_count; j++)
        for (int i = 0; i < SX_LJ_FIELDS; i++)
            sx_linkage_result_reaction(o, k, j)[i] =
                AT(rs->reaction_off + (size_t)j * SX_LJ_FIELDS + i);
}
#undef AT

/* v0 + f (v1 - v0) of every ODE body's velocities into s. */
static void velocities_between(const lrun *rs, sx_odesim_body_state *s,
                               const sx_odesim_body_state *s0, const sx_odesim_body_state *s1,
                               double f)
{
    for (int b = 1; b < rs->L->body_count; b++) {
        for (int i = 0; i < 3; i++) {
            s[b].lvel[i] = s0[b].lvel[i] + f * (s1[b].lvel[i] - s0[b].lvel[i]);
            s[b].avel[i] = s0[b].avel[i] + f * (s1[b].avel[i] - s0[b].avel[i]);
        }
    }
}

/* The input s of a state (its positions). */
static double state_input(lrun *rs, sx_odesim_body_state *s)
{
    rs->before = rs->after = s;
    fill_kin(rs);
    double in[3];
    input_of(rs, in);
    return in[0];
}

/* run.c's stop_trial for a linkage: from the state before step k = n - STOP_SETTLE one step
 * of h at ERP e (h/dt)^2 from the velocities v_(k-1/2) + (dt - h)/(2 dt) (v_(k+1/2) -
 * v_(k-1/2)), the dampers at step k's rate; the staggered velocities and the dampers'
 * history then between the steps' at h/dt, and STOP_SETTLE steps of dt. The state before
 * the reading step into rs->trial, its input out. */
static sx_status stop_trial(lrun *rs, long n, double h, double *input, char *err,
                            size_t errlen)
{
    const sx_linkage *L = rs->L;
    lo_world *w = rs->w;
    const long k = n - STOP_SETTLE;
    const sx_odesim_body_state *s0 = rs->snaps[k % SNAPS], *s1 = rs->snaps[(k + 1) % SNAPS];
    const double *r_old = rs->rates[k % SNAPS], *r_new = rs->rates[(k + 1) % SNAPS];
    const size_t nb = (size_t)L->body_count;
    memcpy(rs->trial, s0, nb * sizeof *rs->trial);
    velocities_between(rs, rs->trial, s0, s1, 0.5 * (rs->dt - h) / rs->dt);
    lo_world_restore(w, rs->trial, (double)k * rs->dt);
    for (int l = 0; l < L->load_count; l++) /* step k's 3/2 r_(k-1/2) - 1/2 r_(k-3/2) */
        w->rate_prev[l] = 3.0 * (lo_damper_rate(w, l) - r_new[l]) + r_old[l];
    w->rate_history = 1;
    sx_status st = lo_world_step_erp(w, h, w->opt.erp * (h / rs->dt) * (h / rs->dt),
                                     rs->angle_ref, err, errlen);
    if (st != SX_OK)
        return st;
    capture(w, rs->trial);
    const double g = h / rs->dt;
    velocities_between(rs, rs->trial, s0, s1, g);
    lo_world_restore(w, rs->trial, (double)k * rs->dt + h);
    for (int l = 0; l < L->load_count; l++)
        w->rate_prev[l] = r_old[l] + g * (r_new[l] - r_old[l]);
    for (int i = 0; i < STOP_SETTLE && st == SX_OK; i++)
        st = lo_world_step_ref(w, rs->dt, rs->angle_ref, err, errlen);
    if (st == SX_OK) {
        capture(w, rs->trial);
        *input = state_input(rs, rs->trial);
    }
    return st;
}

/* run.c's exact_stop for a linkage: the input's stop between steps n and n + 1 (rows a,
 * b); the stop row into rs->stop_row (its energy column interpolated: the ledger runs per
 * step), t_s in *t_stop. */
typedef struct stop_ctx { /* stop_trial's arguments for sx_odesim_stop_secant */
    lrun *rs;
    long n;
} stop_ctx;

static sx_status input_trial(void *ctx, double h, double *input, char *err, size_t errlen)
{
    const stop_ctx *sc = ctx;
    return stop_trial(sc->rs, sc->n, h, input, err, errlen);
}

static sx_status exact_stop(lrun *rs, long n, const double *a, const double *b, double *t_stop,
                            char *err, size_t errlen)
{
    const double dt = rs->dt, target = rs->w->law->theta_stop;
    const sx_odesim_stop_search q = {.dt = dt,
                                     .target = target,
                                     .value_a = a[ROW_S],
                                     .value_b = b[ROW_S],
                                     .t_a = a[ROW_T],
                                     .t_b = b[ROW_T],
                                     .reach = "the input's stop",
                                     .residual = "s - stop",
                                     .unit = ""};
    stop_ctx sc = {rs, n};
    double h;
    int trials;
    sx_status st = sx_odesim_stop_secant(&q, input_trial, &sc, &h, &trials, err, errlen);
    if (st != SX_OK)
        return st;
    const double ts = a[ROW_T] + h;
    sx_odesim_body_state *start = rs->trial, *end = rs->trial + rs->L->body_count;
    st = lo_world_step_ref(rs->w, dt, rs->angle_ref, err, errlen);
    if (st != SX_OK)
        return st;
    capture(rs->w, end);
    rs->before = start;
    rs->after = end;
    fill_row_at(rs, -1, ts, rs->stop_row);
    rs->stop_row[ROW_ENERGY] = a[ROW_ENERGY] + (h / dt) * (b[ROW_ENERGY] - a[ROW_ENERGY]);
    health_update(rs, ts + dt);
    rs->stats->stop_exact = 1;
    rs->stats->stop_step = h;
    rs->stats->stop_trials = trials;
    rs->stats->stop_input_residual = fabs(rs->stop_row[ROW_S] - target);
    *t_stop = ts;
    return SX_OK;
}

/* The sample rows t_k < t_stop and the stop row: the input's crossing of its stop between
 * two steps (the stop step's state, exact_stop), t_end, or the profile's end in motion
 * mode (linear interpolation). */
static sx_status sample_run(lrun *rs, char *err, size_t errlen)
{
    const sx_case *law = rs->w->law;
    const double t_end = sx_run_end_time(law);
    const long max_steps = sx_run_max_steps(t_end, rs->dt);
    for (long n = 0;; n++) {
        const double *a = rs->rows[n % RING], *b = rs->rows[(n + 1) % RING];
        rs->prev = n >= 1 ? rs->rows[(n - 1) % RING] : NULL;
        double t_stop = INFINITY;
        int by_input = 0;
        if (sx_run_crossed(law, b[ROW_S])) {
            const double da = a[ROW_S] - law->theta_stop, db = b[ROW_S] - law->theta_stop;
            t_stop = a[ROW_T] + (b[ROW_T] - a[ROW_T]) * (da / (da - db));
            by_input = 1;
        }
        if (b[ROW_T] >= t_end && t_end < t_stop) {
            t_stop = t_end;
            by_input = 0;
        }
        const double *stop_a = a, *stop_b = b;
        if (by_input && n >= WARMUP + STOP_SETTLE) {
            sx_status sst = exact_stop(rs, n, a, b, &t_stop, err, errlen);
            if (sst != SX_OK)
                return sst;
            stop_a = stop_b = rs->stop_row;
        }
        const double limit = isfinite(t_stop) ? t_stop : b[ROW_T];
        for (double tk; (tk = sx_sample_time(law, rs->next_sample)) <= limit; rs->next_sample++) {
            if (tk >= t_stop || rs->out->rows + 1 >= rs->out->capacity)
                break;
            emit(rs, a, b, (tk - a[ROW_T]) / (b[ROW_T] - a[ROW_T]), tk);
        }
        if (isfinite(t_stop)) {
            if (stop_a == stop_b) {
                emit(rs, stop_a, stop_b, 0.0, t_stop);
            } else {
                emit(rs, a, b, (t_stop - a[ROW_T]) / (b[ROW_T] - a[ROW_T]), t_stop);
                if (by_input)
                    rs->out->input[3 * (rs->out->rows - 1)] = law->theta_stop;
                if (by_input && rs->sink != NULL && rs->sink->scissor->rows > 0)
                    rs->sink->scissor->theta[rs->sink->scissor->rows - 1] = law->theta_stop;
            }
            if (rs->sink_status != SX_OK) {
                snprintf(err, errlen, "ode: out of memory (%zu rows)", rs->out->rows);
                return rs->sink_status;
            }
            sx_run_stats *s = &rs->stats->run;
            s->stop_reason = sx_stop_reason_of(law, by_input, t_stop);
            return SX_OK;
        }
        if (rs->computed > max_steps)
            return sx_run_no_stop("ode", rs->computed, err, errlen);
        if (rs->computed < n + 3) {
            sx_status st = advance(rs, err, errlen);
            if (st != SX_OK)
                return st;
        }
    }
}

/* The stop row's figures and the peak force into the stats. */
static void finish_stats(lrun *rs)
{
    const sx_linkage_result *o = rs->out;
    sx_odesim_linkage_stats *s = rs->stats;
    const size_t last = o->rows - 1;
    s->run.t_stop = o->t[last];
    s->run.theta_stop = o->input[3 * last];
    s->run.omega_stop = o->input[3 * last + 1];
    s->run.delta_stop = o->input[3 * last + 2];
    double drift = 0.0;
    for (size_t k = 0; k < o->rows; k++) {
        drift = fmax(drift, fabs(o->energy[k]));
        for (int j = 0; rs->sink == NULL && j < o->joint_count; j++) {
            const double *f = sx_linkage_result_reaction(o, k, j);
            const double mag = hypot(f[SX_LJ_FX], f[SX_LJ_FY]);
            if (mag > s->run.peak_force) {
                s->run.peak_force = mag;
                s->run.peak_force_joint = j;
                s->run.peak_force_t = o->t[k];
            }
        }
    }
    s->energy_scale = fmax(rs->max_kin, rs->max_work);
    s->run.energy_residual = s->energy_scale > 0.0 ? drift / s->energy_scale : drift;
    s->run.max_kinetic = rs->max_kin;
}

/* The points to emit (outs) and to compute per row (those and the rows' own uses). */
static int point_lists(lrun *rs, const lo_outputs *outs)
{
    const sx_linkage *L = rs->L;
    const size_t np = (size_t)L->point_count;
    unsigned char *fill = calloc(np + 1, 1);
    rs->point_emit = calloc(np + 1, sizeof *rs->point_emit);
    rs->point_fill = calloc(np + 1, sizeof *rs->point_fill);
    if (!fill || !rs->point_emit || !rs->point_fill) {
        free(fill);
        return 0;
    }
    for (int p = 0; p < L->point_count; p++) {
        if (outs == NULL || outs->point_used == NULL || outs->point_used[p]) {
            rs->point_emit[rs->point_emits++] = p;
            fill[p] = 1;
        }
    }
    for (int k = 0; k < L->joint_count; k++)
        fill[L->joints[k].point[0]] = 1; /* reaction_of's moment arm */
    for (int i = 0; i < L->load_count; i++) { /* mechanical_energy */
        const sx_link_load *ld = &L->loads[i];
        if (ld->type == SX_LOAD_POINT_FORCE || ld->type == SX_LOAD_SPRING)
            fill[ld->point[0]] = 1;
        if (ld->type == SX_LOAD_SPRING)
            fill[ld->point[1]] = 1;
    }
    if (L->drive.site == SX_DRIVE_SITE_POINT) /* drive_power */
        fill[L->drive.point] = 1;
    rs->fill_body = calloc(np + 1, sizeof *rs->fill_body);
    rs->fill_u = calloc(2 * np + 1, sizeof *rs->fill_u);
    if (!rs->fill_body || !rs->fill_u) {
        free(fill);
        return 0;
    }
    for (int p = 0; p < L->point_count; p++) {
        if (fill[p]) {
            const int i = rs->point_fills++, b = L->points[p].body;
            rs->point_fill[i] = p;
            rs->fill_body[i] = b;
            rs->fill_u[2 * i] = L->points[p].local[0] - L->bodies[b].com[0];
            rs->fill_u[2 * i + 1] = L->points[p].local[1] - L->bodies[b].com[1];
        }
    }
    free(fill);
    rs->bodies_out = outs == NULL || outs->bodies;
    rs->sink = outs != NULL && outs->scissor != NULL ? outs : NULL;
    if (rs->sink != NULL) {
        rs->point_emits = 0; /* emit_scissor reads the step rows directly */
        rs->sink_hinges = calloc((size_t)outs->topo->point_count * SX_HINGE_FIELDS + 1,
                                 sizeof *rs->sink_hinges);
        rs->sink_forces = calloc((size_t)outs->topo->joint_count * 2 + 1, sizeof *rs->sink_forces);
        if (!rs->sink_hinges || !rs->sink_forces)
            return 0;
    }
    return 1;
}

/* The bodies whose angle a row computes (an atan2 each) and the joints whose unwrapped
 * angle the steps read (torsion springs, the motor). */
static int angle_lists(lrun *rs)
{
    const sx_linkage *L = rs->L;
    rs->phi_used = calloc((size_t)L->body_count, 1);
    rs->angle_joints = calloc((size_t)L->joint_count + 1, sizeof *rs->angle_joints);
    unsigned char *joint_used = calloc((size_t)L->joint_count + 1, 1);
    if (!rs->phi_used || !rs->angle_joints || !joint_used) {
        free(joint_used);
        return 0;
    }
    const sx_link_input *in = &L->input;
    if (in->kind == SX_INPUT_BODY_ANGLE)
        rs->phi_used[in->index] = 1;
    else if (in->kind != SX_INPUT_JOINT_SLIDE)
        joint_used[in->index] = 1;
    for (int i = 0; i < L->load_count; i++) {
        if (L->loads[i].type == SX_LOAD_TORSION)
            joint_used[L->loads[i].joint] = 1;
        else if (L->loads[i].type == SX_LOAD_BODY_TORQUE && L->loads[i].body != SX_LINK_GROUND)
            rs->phi_used[L->loads[i].body] = 1;
    }
    if (L->drive.mode == SX_DRIVE_MOTION && L->drive.site == SX_DRIVE_SITE_JOINT)
        joint_used[L->drive.joint] = 1;
    for (int b = 1; b < L->body_count; b++) {
        if (rs->bodies_out)
            rs->phi_used[b] = 1;
        if (rs->w->pin_of[b] >= 0) /* block_kin: the guide's line body */
            rs->phi_used[L->joints[rs->w->guide_of[b]].body[1]] = 1;
    }
    for (int k = 0; k < L->joint_count; k++) {
        if (joint_used[k]) {
            rs->angle_joints[rs->angle_joint_count++] = k;
            rs->phi_used[L->joints[k].body[0]] = rs->phi_used[L->joints[k].body[1]] = 1;
        }
    }
    rs->phi_used[0] = 0; /* the ground's angle is 0 (fill_kin) */
    free(joint_used);
    return 1;
}

static sx_status run_alloc(lrun *rs, const lo_outputs *outs, char *err, size_t errlen)
{
    const sx_linkage *L = rs->L;
    const size_t nb = (size_t)L->body_count, nj = (size_t)L->joint_count;
    rs->body_off = ROW_FIXED;
    rs->point_off = rs->body_off + nb * SX_LB_FIELDS;
    rs->reaction_off = rs->point_off + (size_t)L->point_count * SX_HINGE_FIELDS;
    rs->row_len = rs->reaction_off + nj * SX_LJ_FIELDS;
    int ok = 1;
    for (int i = 0; i < RING; i++)
        ok = ok && (rs->rows[i] = calloc(rs->row_len, sizeof(double))) != NULL;
    for (int i = 0; i < SNAPS; i++) {
        ok = ok && (rs->snaps[i] = calloc(nb, sizeof *rs->snaps[i])) != NULL;
        ok = ok && (rs->rates[i] = calloc((size_t)L->load_count + 1, sizeof(double))) != NULL;
    }
    rs->before = rs->snaps[0];
    rs->after = rs->snaps[1];
    rs->trial = calloc(2 * nb, sizeof *rs->trial);
    rs->stop_row = calloc(rs->row_len, sizeof *rs->stop_row);
    rs->kin = calloc(nb, sizeof *rs->kin);
    rs->phi_prev = calloc(nb, sizeof *rs->phi_prev);
    rs->angle_ref = calloc(nj + 1, sizeof *rs->angle_ref);
    rs->block_rot = calloc(2 * nb, sizeof *rs->block_rot);
    rs->sep = calloc(nj + 1, sizeof *rs->sep);
    const double t_end = sx_run_end_time(rs->w->law);
    const size_t rows = (size_t)(t_end / L->sample_interval) + 4;
    rs->out = sx_linkage_result_create(L, rows);
    if (!ok || !rs->trial || !rs->stop_row || !rs->kin || !rs->phi_prev || !rs->angle_ref ||
        !rs->block_rot || !rs->sep || !rs->out || !point_lists(rs, outs) ||
        !angle_lists(rs)) {
        snprintf(err, errlen, "ode: out of memory");
        return SX_ERR_NOMEM;
    }
    rs->sep_count = lo_separation_pairs(rs->w, rs->sep);
    rs->axis_pair = -1;
    for (int i = 0; rs->sink != NULL && rs->sink->axis_offset != NULL && i < rs->sep_count; i++)
        if (rs->sep[i].joint == rs->sink->guide)
            rs->axis_pair = i;
    for (int b = 1; b < L->body_count; b++) {
        if (rs->w->pin_of[b] >= 0) {
            const double a0 = rs->w->angle0[rs->w->guide_of[b]];
            rs->block_rot[2 * b] = cos(a0);
            rs->block_rot[2 * b + 1] = sin(a0);
        }
    }
    for (int b = 1; b < L->body_count; b++)
        rs->phi_prev[b] = rs->w->q[3 * (b - 1) + 2];
    for (int k = 0; k < L->joint_count; k++) {
        const sx_link_joint *j = &L->joints[k];
        rs->angle_ref[k] = rs->phi_prev[j->body[0]] - rs->phi_prev[j->body[1]];
    }
    return SX_OK;
}

static void run_free(lrun *rs)
{
    for (int i = 0; i < RING; i++)
        free(rs->rows[i]);
    for (int i = 0; i < SNAPS; i++) {
        free(rs->snaps[i]);
        free(rs->rates[i]);
    }
    free(rs->trial);
    free(rs->stop_row);
    free(rs->kin);
    free(rs->phi_prev);
    free(rs->angle_ref);
    free(rs->block_rot);
    free(rs->sep);
    free(rs->point_emit);
    free(rs->point_fill);
    free(rs->fill_body);
    free(rs->fill_u);
    free(rs->phi_used);
    free(rs->sink_hinges);
    free(rs->sink_forces);
    free(rs->angle_joints);
    sx_linkage_result_destroy(rs->out);
}

sx_status sx_odesim_linkage_dt_check(const sx_linkage *L, double dt, char *err, size_t errlen)
{
    sx_case *c = calloc(1, sizeof *c);
    if (c == NULL) {
        snprintf(err, errlen, "ode: out of memory");
        return SX_ERR_NOMEM;
    }
    sx_status st = sx_linkage_drive_case(L, c, err, errlen);
    if (st == SX_OK)
        st = sx_odesim_dt_check(c, dt, err, errlen);
    free(c);
    return st;
}

sx_status sx_odesim_linkage_check(const sx_linkage *L, const sx_odesim_options *opt, char *err,
                                  size_t errlen)
{
    sx_odesim_linkage_stats stats;
    memset(&stats, 0, sizeof stats);
    lo_world *w = NULL;
    sx_status st = sx_odesim_linkage_dt_check(L, opt->dt, err, errlen);
    if (st == SX_OK)
        st = lo_world_create(L, opt, NULL, &w, &stats, err, errlen);
    lo_world_destroy(w);
    return st;
}

sx_status sx_odesim_linkage_run(const sx_linkage *L, const sx_odesim_options *opt,
                                sx_linkage_result **out, sx_odesim_linkage_stats *stats,
                                char *err, size_t errlen)
{
    return lo_linkage_run(L, opt, NULL, out, stats, err, errlen);
}

sx_status lo_linkage_run(const sx_linkage *L, const sx_odesim_options *opt,
                         const lo_outputs *outs, sx_linkage_result **out,
                         sx_odesim_linkage_stats *stats, char *err, size_t errlen)
{
    *out = NULL;
    memset(stats, 0, sizeof *stats);
    stats->run.max_separation_joint = -1;
    sx_run_clock clock;
    sx_run_clock_start(&clock);
    lrun rs = {.L = L, .dt = opt->dt, .stats = stats,
               .poll = {.progress = opt->progress, .progress_ctx = opt->progress_ctx}};
    /* a scissor case's run takes any step, as sx_odesim_run always did (the rows are
     * interpolated wherever they fall; the command checks the rule, sx_odesim_dt_check) */
    sx_status st = outs != NULL && outs->scissor != NULL
                       ? sx_odesim_options_validate(opt, err, errlen)
                       : sx_odesim_linkage_dt_check(L, opt->dt, err, errlen);
    if (st == SX_OK)
        st = lo_world_create(L, opt, outs != NULL ? outs->servo : NULL, &rs.w, stats, err,
                             errlen);
    if (st != SX_OK)
        return st;
    st = run_alloc(&rs, outs, err, errlen);
    /* the servo starts on the profile before t = 0 and every step is read as it is (run.c's
     * motion start); else the leapfrog's half step and the warm-up rows extrapolated */
    const int servo_start = rs.w->servo_joint >= 0 && L->drive.mode == SX_DRIVE_MOTION;
    if (st == SX_OK)
        st = servo_start ? lo_world_motion_start(rs.w, opt->dt, rs.angle_ref, err, errlen)
                         : lo_world_stagger(rs.w, opt->dt, rs.angle_ref, err, errlen);
    if (st == SX_OK)
        capture(rs.w, rs.snaps[0]);
    for (int i = 0; st == SX_OK && i < RING; i++)
        st = advance(&rs, err, errlen);
    if (st == SX_OK) {
        if (!servo_start)
            warmup_extrapolate(&rs);
        st = sample_run(&rs, err, errlen);
    }
    if (st == SX_OK)
        finish_stats(&rs);
    stats->run.steps = rs.w->steps;
    stats->messages = sx_odesim_message_count() - rs.w->messages_at_create;
    snprintf(stats->last_message, sizeof stats->last_message, "%s",
             stats->messages > 0 ? sx_odesim_last_message() : "");
    sx_run_clock_stop(&clock, &stats->run);
    if (st == SX_OK) {
        *out = rs.out;
        rs.out = NULL;
    }
    run_free(&rs);
    lo_world_destroy(rs.w);
    return st;
}
