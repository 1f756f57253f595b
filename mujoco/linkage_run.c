/* linkage_run.c -- a MuJoCo run of any planar linkage: at every step instant t_n = n dt,
 * mj_forward at the state, the step row (every body's centre of mass from the bodies'
 * accelerations of qvel and qacc, every point, the input, every joint's reaction, the
 * input force Q when asked for), then the integrator; the
 * sample rows by linear interpolation between step rows, the stop row a state of its own
 * (one step from the state before the crossing, refined as the scissor run does). */
#include "mujoco_linkage.h"

#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* A step row: these values, then bodies [bodies][SX_LB_FIELDS], points
 * [points][SX_HINGE_FIELDS], reactions [joints][SX_LJ_FIELDS]. */
enum {
    R_T, R_S, R_RATE, R_ACCEL, R_DRIVE, R_QIN, R_ENERGY,
    R_PDRIVE, R_PDAMP, /* the drive's power (table mode), the dampers' dissipation */
    R_WDRIVE, R_DLOSS, /* their integrals since t = 0 (trapezoid over the steps) */
    R_FIXED
};

typedef struct lrun {
    lm_world *w;
    const sx_linkage *L;
    size_t row_len, off_point, off_react;
    double *f_parent; /* [bodies][3] force and moment about the origin on each body by its parent */
    double *acc;      /* [nbody][6] MuJoCo's bodies' spatial accelerations (com-based) */
    int for_case;     /* 1: a case's scissor result: no Q (NaN), rows grown as needed */
    double slide_residual; /* largest axial force of a prismatic tree joint (a free slide) */
    double energy0, kinetic_max, work_max, potential0;
    double *save_qpos, *save_qvel, *save_act, *save_warm, save_time;
    sx_mujoco_stats *stats;
    sx_linkage_result *out;
    long next_sample;
} lrun;

static double *row_body(const lrun *r, double *row, int b)
{
    (void)r;
    return row + R_FIXED + (size_t)b * SX_LB_FIELDS;
}
static double *row_point(const lrun *r, double *row, int p)
{
    return row + r->off_point + (size_t)p * SX_HINGE_FIELDS;
}
static double *row_react(const lrun *r, double *row, int j)
{
    return row + r->off_react + (size_t)j * SX_LJ_FIELDS;
}

/* A prismatic joint's slide s = e . (x0 - x1), e = R(phi1) axis, and its rates, from the
 * row's points and bodies. */
static void joint_slide(const lrun *r, double *row, const sx_link_joint *J, double out[3])
{
    const double *b1 = row_body(r, row, J->body[1]);
    const double *p0 = row_point(r, row, J->point[0]), *p1 = row_point(r, row, J->point[1]);
    const double phi = b1[SX_LB_PHI], om = b1[SX_LB_OMEGA], al = b1[SX_LB_ALPHA];
    const double e[2] = {cos(phi) * J->axis[0] - sin(phi) * J->axis[1],
                         sin(phi) * J->axis[0] + cos(phi) * J->axis[1]};
    const double ke[2] = {-e[1], e[0]};
    double d[3][2];
    for (int c = 0; c < 2; c++) {
        d[0][c] = p0[SX_HX + c] - p1[SX_HX + c];
        d[1][c] = p0[SX_HVX + c] - p1[SX_HVX + c];
        d[2][c] = p0[SX_HAX + c] - p1[SX_HAX + c];
    }
#define DOT(a, b) ((a)[0] * (b)[0] + (a)[1] * (b)[1])
    out[0] = DOT(e, d[0]);
    out[1] = DOT(e, d[1]) + om * DOT(ke, d[0]);
    out[2] = DOT(e, d[2]) + 2.0 * om * DOT(ke, d[1]) + al * DOT(ke, d[0]) - om * om * DOT(e, d[0]);
#undef DOT
}

/* The coordinate (value, rate, acceleration) of a joint: a revolute's angle, a
 * prismatic's slide. */
static void joint_coordinate(const lrun *r, double *row, int j, double out[3])
{
    const sx_link_joint *J = &r->L->joints[j];
    if (J->type == SX_LINK_PRISMATIC) {
        joint_slide(r, row, J, out);
        return;
    }
    const double *b0 = row_body(r, row, J->body[0]), *b1 = row_body(r, row, J->body[1]);
    out[0] = b0[SX_LB_PHI] - b1[SX_LB_PHI];
    out[1] = b0[SX_LB_OMEGA] - b1[SX_LB_OMEGA];
    out[2] = b0[SX_LB_ALPHA] - b1[SX_LB_ALPHA];
}

/* The bodies' spatial accelerations (MuJoCo's com-based layout [angular; linear]) from
 * the world out: acc_b = acc_parent + cdof_dot qvel + cdof qacc, what
 * mj_rnePostConstraint's cacc is without its -g at the world (so these are a, not a - g)
 * and without its cfrc_int and cfrc_ext, which nothing here reads (0.09 of the paper
 * case's instructions). */
static void body_accelerations(const mjModel *m, const mjData *d, double *acc)
{
    mju_zero(acc, 6);
    for (int b = 1; b < m->nbody; b++) {
        double *a = acc + 6 * b;
        mju_copy(a, acc + 6 * m->body_parentid[b], 6);
        for (int k = 0; k < m->body_dofnum[b]; k++) {
            const int j = m->body_dofadr[b] + k;
            mju_addToScl(a, d->cdof_dot + 6 * j, d->qvel[j], 6);
            mju_addToScl(a, d->cdof + 6 * j, d->qacc[j], 6);
        }
    }
}

/* Bodies and points: positions from MuJoCo's sites, angles unwrapped from ref's,
 * velocities and accelerations from the bodies' (body_accelerations). */
static void read_kinematics(lrun *r, const double *ref, double *row)
{
    const lm_world *w = r->w;
    const sx_linkage *L = r->L;
    const mjData *d = w->d;
    body_accelerations(w->m, d, r->acc);
    for (int b = 1; b < L->body_count; b++) {
        double *o = row_body(r, row, b);
        const int mb = w->body_id[b];
        const double *xc = d->xipos + 3 * mb; /* the centre of mass (the inertial frame) */
        o[SX_LB_X] = xc[0];
        o[SX_LB_Y] = xc[1];
        o[SX_LB_PHI] = lm_body_phi(w, d, b, ref[R_FIXED + (size_t)b * SX_LB_FIELDS + SX_LB_PHI]);
        double v[3], a[3];
        lm_point_motion(w->m, d, r->acc + 6 * mb, mb, xc, v, a);
        o[SX_LB_VX] = v[0];
        o[SX_LB_VY] = v[1];
        o[SX_LB_OMEGA] = d->cvel[6 * mb + 2];
        o[SX_LB_AX] = a[0];
        o[SX_LB_AY] = a[1];
        o[SX_LB_ALPHA] = r->acc[6 * mb + 2];
    }
    for (int p = 0; p < L->point_count; p++) {
        double *o = row_point(r, row, p);
        const int s = w->point_site[p];
        o[SX_HX] = d->site_xpos[3 * s];
        o[SX_HY] = d->site_xpos[3 * s + 1];
        if (L->points[p].body == SX_LINK_GROUND) {
            o[SX_HVX] = o[SX_HVY] = o[SX_HAX] = o[SX_HAY] = 0.0;
            continue;
        }
        /* rigid body in the plane from its centre c: v = v_c + omega z x r,
         * a = a_c + alpha z x r - omega^2 r, r = p - c (MuJoCo's two object calls per
         * point gave the same to rounding at twice the cost) */
        const double *c = row_body(r, row, L->points[p].body);
        const double rx = o[SX_HX] - c[SX_LB_X], ry = o[SX_HY] - c[SX_LB_Y];
        const double om = c[SX_LB_OMEGA], al = c[SX_LB_ALPHA];
        o[SX_HVX] = c[SX_LB_VX] - om * ry;
        o[SX_HVY] = c[SX_LB_VY] + om * rx;
        o[SX_HAX] = c[SX_LB_AX] - al * ry - om * om * rx;
        o[SX_HAY] = c[SX_LB_AY] + al * rx - om * om * ry;
    }
    const sx_link_input *in = &L->input;
    double q[3];
    if (in->kind == SX_INPUT_BODY_ANGLE) {
        const double *o = row_body(r, row, in->index);
        q[0] = o[SX_LB_PHI], q[1] = o[SX_LB_OMEGA], q[2] = o[SX_LB_ALPHA];
    } else {
        joint_coordinate(r, row, in->index, q);
    }
    row[R_S] = q[0];
    row[R_RATE] = q[1];
    row[R_ACCEL] = q[2];
}

/* Every joint's reaction (on its first member by its second, at its first point): the
 * connects' efc_force (ON body1 BY body2, world frame), the tree joints by Newton-Euler
 * from the leaves back to the ground with the model's masses, the loads of lm_loads and
 * MuJoCo's gravity. Also the connects' violation into the stats. */
static void read_reactions(lrun *r, double *row)
{
    lm_world *w = r->w;
    const sx_linkage *L = r->L;
    const mjData *d = w->d;
    const int nb = L->body_count;
    double damp;
    lm_loads(w, d, d->time, &damp);
    double *F = r->f_parent;
    /* start from inertia - gravity - loads */
    for (int b = 1; b < nb; b++) {
        const double *o = row_body(r, row, b);
        const double mass = w->mass[b];
        const double fx = mass * (o[SX_LB_AX] - L->gravity[0]);
        const double fy = mass * (o[SX_LB_AY] - L->gravity[1]);
        const double ma[2] = {mass * o[SX_LB_AX], mass * o[SX_LB_AY]};
        double *f = F + 3 * b;
        f[0] = fx - w->wrench[3 * b];
        f[1] = fy - w->wrench[3 * b + 1];
        /* moment about the origin: r x m a + I alpha - r x m g - loads' */
        f[2] = o[SX_LB_X] * ma[1] - o[SX_LB_Y] * ma[0] + w->inertia[b] * o[SX_LB_ALPHA] -
               (o[SX_LB_X] * mass * L->gravity[1] - o[SX_LB_Y] * mass * L->gravity[0]) -
               w->wrench[3 * b + 2];
    }
    for (int i = 0; i < d->nefc; i++) {
        if (d->efc_type[i] != mjCNSTR_EQUALITY ||
            (i > 0 && d->efc_type[i - 1] == mjCNSTR_EQUALITY && d->efc_id[i - 1] == d->efc_id[i])) {
            continue; /* not the first row of a connect */
        }
        const int e = d->efc_id[i], j = w->eq_joint[e];
        const sx_link_joint *J = &L->joints[j];
        const double f[2] = {d->efc_force[i], d->efc_force[i + 1]};
        const int k1 = w->eq_flip[e]; /* MJCF body1 is the joint's member k1 */
        const int b1 = J->body[k1], b2 = J->body[1 - k1];
        const double *x1 = d->site_xpos + 3 * w->point_site[J->point[k1]];
        const double *x2 = d->site_xpos + 3 * w->point_site[J->point[1 - k1]];
        F[3 * b1] -= f[0];
        F[3 * b1 + 1] -= f[1];
        F[3 * b1 + 2] -= x1[0] * f[1] - x1[1] * f[0];
        if (b2 != SX_LINK_GROUND) {
            F[3 * b2] += f[0];
            F[3 * b2 + 1] += f[1];
            F[3 * b2 + 2] += x2[0] * f[1] - x2[1] * f[0];
        }
        double *o = row_react(r, row, j);
        o[SX_LJ_FX] = k1 ? -f[0] : f[0];
        o[SX_LJ_FY] = k1 ? -f[1] : f[1];
        o[SX_LJ_MZ] = 0.0;
        const double viol = sqrt(d->efc_pos[i] * d->efc_pos[i] + d->efc_pos[i + 1] * d->efc_pos[i + 1] +
                                 d->efc_pos[i + 2] * d->efc_pos[i + 2]);
        if (viol > r->stats->run.max_separation) {
            r->stats->run.max_separation = viol;
            r->stats->run.max_separation_joint = j;
            r->stats->run.max_separation_t = row[R_T];
        }
    }
    /* from the leaves back: f_parent[b] = inertia - external + sum of the children's */
    for (int i = nb - 2; i >= 0; i--) {
        const int b = w->order[i], p = w->parent[b];
        if (p != SX_LINK_GROUND) {
            for (int k = 0; k < 3; k++) {
                F[3 * p + k] += F[3 * b + k];
            }
        }
        const int j = w->tree_joint[b];
        const sx_link_joint *J = &L->joints[j];
        const double sign = J->body[0] == b ? 1.0 : -1.0; /* on the first member */
        const double *x = row_point(r, row, J->point[0]);
        double *o = row_react(r, row, j);
        o[SX_LJ_FX] = sign * F[3 * b];
        o[SX_LJ_FY] = sign * F[3 * b + 1];
        o[SX_LJ_MZ] = J->type == SX_LINK_REVOLUTE
                          ? 0.0 /* a hinge transmits no moment about Z */
                          : sign * (F[3 * b + 2] - (x[SX_HX] * F[3 * b + 1] - x[SX_HY] * F[3 * b]));
        if (J->type == SX_LINK_PRISMATIC) {
            /* a slide carries no force along its axis: what it does is the equation's
             * residual along it with the real masses (a stand-in's inertia counts in it,
             * as in a case's K0 equation) */
            const double phi = row_body(r, row, J->body[1])[SX_LB_PHI];
            const double e[2] = {cos(phi) * J->axis[0] - sin(phi) * J->axis[1],
                                 sin(phi) * J->axis[0] + cos(phi) * J->axis[1]};
            const double *ob = row_body(r, row, b), dm = w->mass[b] - L->bodies[b].mass;
            const double axial = (F[3 * b] - dm * ob[SX_LB_AX]) * e[0] +
                                 (F[3 * b + 1] - dm * ob[SX_LB_AY]) * e[1];
            r->slide_residual = fmax(r->slide_residual, fabs(axial));
        }
    }
    row[R_PDAMP] = damp;
}

/* The energy balance's terms of the row (real masses): kinetic + potential (gravity,
 * constant loads, springs, a constant drive) + dampers' loss - the table drive's work. */
static void account_energy(lrun *r, const double *prev, double *row, double h)
{
    const sx_linkage *L = r->L;
    double T = 0.0, V = 0.0;
    for (int b = 1; b < L->body_count; b++) {
        const double *o = row_body(r, row, b);
        const double mass = L->bodies[b].mass;
        T += 0.5 * mass * (o[SX_LB_VX] * o[SX_LB_VX] + o[SX_LB_VY] * o[SX_LB_VY]) +
             0.5 * L->bodies[b].inertia * o[SX_LB_OMEGA] * o[SX_LB_OMEGA];
        V -= mass * (L->gravity[0] * o[SX_LB_X] + L->gravity[1] * o[SX_LB_Y]);
    }
    for (int k = 0; k < L->load_count; k++) {
        const sx_link_load *ld = &L->loads[k];
        double q[3];
        switch (ld->type) {
        case SX_LOAD_POINT_FORCE: {
            const double *p = row_point(r, row, ld->point[0]);
            V -= ld->value[0] * p[SX_HX] + ld->value[1] * p[SX_HY];
            break;
        }
        case SX_LOAD_BODY_TORQUE:
            V -= ld->value[0] * row_body(r, row, ld->body)[SX_LB_PHI];
            break;
        case SX_LOAD_TORSION:
            joint_coordinate(r, row, ld->joint, q);
            V += 0.5 * ld->stiffness * (q[0] - ld->free_value) * (q[0] - ld->free_value);
            break;
        case SX_LOAD_SPRING: {
            const double *p0 = row_point(r, row, ld->point[0]), *p1 = row_point(r, row, ld->point[1]);
            const double len = hypot(p0[SX_HX] - p1[SX_HX], p0[SX_HY] - p1[SX_HY]);
            V += 0.5 * ld->stiffness * (len - ld->free_value) * (len - ld->free_value);
            break;
        }
        }
    }
    const sx_link_drive *dr = &L->drive;
    double q[3] = {0.0, 0.0, 0.0}; /* the drive's coordinate and rate */
    if (dr->site == SX_DRIVE_SITE_POINT) {
        const double *p = row_point(r, row, dr->point);
        q[0] = dr->direction[0] * p[SX_HX] + dr->direction[1] * p[SX_HY];
        q[1] = dr->direction[0] * p[SX_HVX] + dr->direction[1] * p[SX_HVY];
    } else if (dr->site == SX_DRIVE_SITE_BODY) {
        q[0] = row_body(r, row, dr->body)[SX_LB_PHI];
        q[1] = row_body(r, row, dr->body)[SX_LB_OMEGA];
    } else if (dr->site == SX_DRIVE_SITE_JOINT) {
        joint_coordinate(r, row, dr->joint, q);
    }
    if (dr->mode == SX_DRIVE_FORCE) {
        V -= row[R_DRIVE] * q[0];
        row[R_PDRIVE] = 0.0;
    } else {
        row[R_PDRIVE] = row[R_DRIVE] * q[1];
    }
    row[R_WDRIVE] = prev == NULL ? 0.0 : prev[R_WDRIVE] + 0.5 * h * (prev[R_PDRIVE] + row[R_PDRIVE]);
    row[R_DLOSS] = prev == NULL ? 0.0 : prev[R_DLOSS] + 0.5 * h * (prev[R_PDAMP] + row[R_PDAMP]);
    const double E = T + V + row[R_DLOSS] - row[R_WDRIVE];
    if (prev == NULL) {
        r->energy0 = E;
        r->potential0 = V;
    }
    row[R_ENERGY] = E - r->energy0;
    r->kinetic_max = fmax(r->kinetic_max, T);
    r->work_max = fmax(r->work_max, fmax(fabs(V - r->potential0),
                                         fmax(fabs(row[R_WDRIVE]), fabs(row[R_DLOSS]))));
}

/* Evaluate the state at t and fill its row (ref: the row before, for the angles and the
 * integrals; NULL at t = 0). */
static sx_status evaluate(lrun *r, double t, const double *ref, double *row, char *err,
                          size_t errlen)
{
    lm_world *w = r->w;
    w->d->time = t;
    sx_status st = sx_mujoco_guarded_call(w->m, w->d, 0, SX_MUJOCO_RK4, err, errlen);
    if (st == SX_OK && w->d->solver_iter == 0 && w->d->nefc > 0) {
        /* the warm start (the last stage's acceleration) accepted at 0 Newton iterations
         * left 1e-4 N in a static case's 40 N (test_mujoco's static case): the row's
         * solve again from MuJoCo's smooth acceleration */
        const int flags = w->m->opt.disableflags;
        w->m->opt.disableflags |= mjDSBL_WARMSTART;
        st = sx_mujoco_guarded_call(w->m, w->d, 0, SX_MUJOCO_RK4, err, errlen);
        w->m->opt.disableflags = flags;
    }
    if (st != SX_OK) {
        return st;
    }
    for (int i = 0; i < w->m->nv; i++) {
        if (!isfinite(w->d->qpos[i]) || !isfinite(w->d->qvel[i]) || !isfinite(w->d->qacc[i])) {
            snprintf(err, errlen, "mujoco: non-finite state at step %ld, t = %.9g s",
                     r->stats->run.steps, t);
            return SX_ERR_SOLVER;
        }
    }
    row[R_T] = t;
    if (ref == NULL) { /* the built poses */
        for (int b = 1; b < r->L->body_count; b++) {
            row_body(r, row, b)[SX_LB_PHI] = w->phi_ref[b];
        }
        ref = row;
    }
    read_kinematics(r, ref, row);
    for (int b = 1; b < r->L->body_count; b++) { /* the callback's angles continue from here */
        w->phi_ref[b] = row_body(r, row, b)[SX_LB_PHI];
    }
    row[R_DRIVE] = r->L->drive.site == SX_DRIVE_SITE_NONE ? 0.0 : sx_drive_force(w->drive_case, t);
    read_reactions(r, row);
    row[R_QIN] = r->for_case ? NAN : lm_input_force(w); /* after read_reactions: its loads */
    account_energy(r, ref == row ? NULL : ref, row, ref == row ? 0.0 : t - ref[R_T]);
    r->stats->max_solver_iterations = fmax(r->stats->max_solver_iterations, w->d->solver_iter);
    return SX_OK;
}

/* One step of the run's integrator from the data's state (mj_forward done). The implicit
 * one (mj_step2) solves the constraints again, without the warm start: warm-started,
 * its Newton solve accepted a stale start at one step of the paper case (t = 1.87025 s)
 * and left i_11 0.145 m open there and an energy residual of 0.30 (without: 1.3e-4 m,
 * 1.1e-3, the former chain builder's 2.2e-5 m, 1.1e-3). */
static sx_status integrator_step(lm_world *w, sx_mujoco_integrator integ, char *err,
                                 size_t errlen)
{
    const int flags = w->m->opt.disableflags;
    if (integ == SX_MUJOCO_IMPLICIT) {
        w->m->opt.disableflags |= mjDSBL_WARMSTART;
    }
    sx_status st = sx_mujoco_guarded_call(w->m, w->d, 1, integ, err, errlen);
    w->m->opt.disableflags = flags;
    return st;
}

static void save_state(lrun *r, double t)
{
    const mjModel *m = r->w->m;
    const mjData *d = r->w->d;
    memcpy(r->save_qpos, d->qpos, (size_t)m->nq * sizeof(double));
    memcpy(r->save_qvel, d->qvel, (size_t)m->nv * sizeof(double));
    memcpy(r->save_act, d->act, (size_t)m->na * sizeof(double));
    memcpy(r->save_warm, d->qacc_warmstart, (size_t)m->nv * sizeof(double));
    r->save_time = t;
}

/* The row at save_time + tau: ONE step of tau from the saved state (a: its row). */
static sx_status step_from_saved(lrun *r, sx_mujoco_integrator integ, double tau, const double *a,
                                 double *row, char *err, size_t errlen)
{
    mjModel *m = r->w->m;
    mjData *d = r->w->d;
    memcpy(d->qpos, r->save_qpos, (size_t)m->nq * sizeof(double));
    memcpy(d->qvel, r->save_qvel, (size_t)m->nv * sizeof(double));
    memcpy(d->act, r->save_act, (size_t)m->na * sizeof(double));
    memcpy(d->qacc_warmstart, r->save_warm, (size_t)m->nv * sizeof(double));
    for (int b = 1; b < r->L->body_count; b++) {
        r->w->phi_ref[b] = a[R_FIXED + (size_t)b * SX_LB_FIELDS + SX_LB_PHI];
    }
    d->time = r->save_time;
    sx_status st = sx_mujoco_guarded_call(m, d, 0, integ, err, errlen);
    if (st == SX_OK && tau > 0.0) {
        const double dt = m->opt.timestep;
        m->opt.timestep = tau;
        st = integrator_step(r->w, integ, err, errlen);
        m->opt.timestep = dt;
    }
    r->stats->stop_steps++;
    return st != SX_OK ? st : evaluate(r, r->save_time + tau, a, row, err, errlen);
}

/* The root in [0, 1] of the cubic Hermite through (0, ya, ha) and (1, yb, hb). */
static double hermite_root(double ya, double yb, double ha, double hb)
{
    double lo = 0.0, hi = 1.0;
    for (int i = 0; i < 60 && hi - lo > DBL_EPSILON; i++) {
        const double s = 0.5 * (lo + hi), s2 = s * s, s3 = s2 * s;
        const double y = (2.0 * s3 - 3.0 * s2 + 1.0) * ya + (s3 - 2.0 * s2 + s) * ha +
                         (3.0 * s2 - 2.0 * s3) * yb + (s3 - s2) * hb;
        if ((y > 0.0) == (ya > 0.0) && y != 0.0) {
            lo = s;
        } else {
            hi = s;
        }
    }
    return 0.5 * (lo + hi);
}

#define STOP_ITERATIONS 4
#define ROW_VALUES_MAX 1e8 /* doubles kept in memory, as the case files' limit */
#define CASE_ROWS0 4096.0  /* a case's first room for rows (grown by doubling) */

/* The input's stop between step rows a (the saved state) and b, into row. */
static sx_status locate_stop(lrun *r, const sx_mujoco_options *opt, const double *a,
                             const double *b, double *row, char *err, size_t errlen)
{
    const double ts = r->L->input.stop, h = b[R_T] - a[R_T];
    const double s = hermite_root(a[R_S] - ts, b[R_S] - ts, h * a[R_RATE], h * b[R_RATE]);
    double tau = s * h, tau_prev = NAN, y_prev = NAN;
    const double tol = 4.0 * DBL_EPSILON * fmax(fabs(ts), fabs(r->L->input.value));
    const double dtau_min = 4.0 * DBL_EPSILON * b[R_T];
    for (int i = 0;; i++) {
        sx_status st = step_from_saved(r, opt->integrator, tau, a, row, err, errlen);
        if (st != SX_OK) {
            return st;
        }
        const double y = row[R_S] - ts;
        const double slope =
            i > 0 && tau != tau_prev && y != y_prev ? (y - y_prev) / (tau - tau_prev) : row[R_RATE];
        const double dtau = slope != 0.0 ? -y / slope : 0.0;
        if (fabs(y) <= tol || fabs(dtau) <= dtau_min || i == STOP_ITERATIONS || !isfinite(dtau)) {
            return SX_OK;
        }
        tau_prev = tau;
        y_prev = y;
        tau = fmin(fmax(tau + dtau, 0.0), h);
    }
}

/* One result row from a step row. */
static void append_row(lrun *r, const double *row)
{
    sx_linkage_result *o = r->out;
    const sx_linkage *L = r->L;
    const size_t k = o->rows++;
    o->t[k] = row[R_T];
    o->input[3 * k] = row[R_S];
    o->input[3 * k + 1] = row[R_RATE];
    o->input[3 * k + 2] = row[R_ACCEL];
    o->drive[k] = row[R_DRIVE];
    o->input_force[k] = row[R_QIN];
    o->energy[k] = row[R_ENERGY];
    memcpy(sx_linkage_result_body(o, k, 0), row + R_FIXED,
           (size_t)L->body_count * SX_LB_FIELDS * sizeof(double));
    memcpy(sx_linkage_result_point(o, k, 0), row + r->off_point,
           (size_t)L->point_count * SX_HINGE_FIELDS * sizeof(double));
    memcpy(sx_linkage_result_reaction(o, k, 0), row + r->off_react,
           (size_t)L->joint_count * SX_LJ_FIELDS * sizeof(double));
}

/* The rows' room doubled (a case's run: its rows are not bounded by t_end's grid, which
 * a case may set far beyond its stop). */
static sx_status grow_rows(lrun *r)
{
    const sx_linkage_result *o = r->out;
    sx_linkage_result *g = sx_linkage_result_create(r->L, 2 * o->capacity);
    if (g == NULL) {
        return SX_ERR_NOMEM;
    }
    const size_t n = o->rows;
    memcpy(g->t, o->t, n * sizeof *o->t);
    memcpy(g->input, o->input, 3 * n * sizeof *o->input);
    memcpy(g->body, o->body, n * (size_t)o->body_count * SX_LB_FIELDS * sizeof *o->body);
    memcpy(g->point, o->point, n * (size_t)o->point_count * SX_HINGE_FIELDS * sizeof *o->point);
    memcpy(g->reaction, o->reaction,
           n * (size_t)o->joint_count * SX_LJ_FIELDS * sizeof *o->reaction);
    memcpy(g->drive, o->drive, n * sizeof *o->drive);
    memcpy(g->input_force, o->input_force, n * sizeof *o->input_force);
    memcpy(g->energy, o->energy, n * sizeof *o->energy);
    g->rows = n;
    sx_linkage_result_destroy(r->out);
    r->out = g;
    return SX_OK;
}

/* The sample rows t_k < limit between step rows a and b (linear interpolation). */
static sx_status emit_until(lrun *r, const double *a, const double *b, double limit,
                            double *scratch)
{
    for (;;) {
        const double tk = sx_sample_time(r->w->drive_case, r->next_sample);
        if (!(tk < limit) || tk > b[R_T]) {
            return SX_OK;
        }
        if (r->out->rows + 1 >= r->out->capacity) {
            sx_status st = r->for_case ? grow_rows(r) : SX_ERR_NOMEM;
            if (st != SX_OK) {
                return st;
            }
        }
        const double h = b[R_T] - a[R_T];
        const double f = h > 0.0 ? (tk - a[R_T]) / h : 0.0;
        for (size_t i = 0; i < r->row_len; i++) {
            scratch[i] = f == 0.0 ? a[i] : a[i] + f * (b[i] - a[i]);
        }
        scratch[R_T] = tk;
        append_row(r, scratch);
        r->next_sample++;
    }
}

/* The stop after the step from a to b into stop (*t_stop INFINITY when none). */
static sx_status find_stop(lrun *r, const sx_mujoco_options *opt, const double *a, const double *b,
                           double *stop, double *t_stop, int *by_input, char *err, size_t errlen)
{
    const sx_linkage *L = r->L;
    const double t_end = L->t_end;
    *t_stop = INFINITY;
    *by_input = 0;
    const double side = L->input.value > L->input.stop ? 1.0 : -1.0;
    if (isfinite(L->input.stop) && (b[R_S] - L->input.stop) * side <= 0.0) {
        sx_status st = locate_stop(r, opt, a, b, stop, err, errlen);
        if (st != SX_OK) {
            return st;
        }
        *t_stop = stop[R_T];
        *by_input = 1;
    }
    if (b[R_T] >= t_end && t_end < *t_stop) {
        *t_stop = t_end;
        *by_input = 0;
        if (b[R_T] - t_end <= 1e-9 * opt->dt) {
            memcpy(stop, b, r->row_len * sizeof *stop);
        } else {
            sx_status st = step_from_saved(r, opt->integrator, t_end - a[R_T], a, stop, err, errlen);
            if (st != SX_OK) {
                return st;
            }
        }
        stop[R_T] = t_end;
    }
    return SX_OK;
}

static sx_status step_run(lrun *r, const sx_mujoco_options *opt, double **rows, char *err,
                          size_t errlen)
{
    const double dt = opt->dt;
    double *a = rows[0], *b = rows[1], *stop = rows[2], *scratch = rows[3];
    sx_status st = evaluate(r, 0.0, NULL, b, err, errlen);
    if (st != SX_OK) {
        return st;
    }
    sx_run_poll poll = {.progress = opt->progress, .progress_ctx = opt->progress_ctx};
    const long max_steps = sx_run_max_steps(r->L->t_end, dt);
    for (long n = 1;; n++) {
        st = sx_run_poll_step(&poll, (double)(n - 1) * dt, n, err, errlen);
        if (st != SX_OK) {
            return st;
        }
        save_state(r, b[R_T]);
        st = integrator_step(r->w, opt->integrator, err, errlen);
        if (st != SX_OK) {
            return st;
        }
        r->stats->run.steps++;
        double *tmp = a;
        a = b;
        b = tmp;
        st = evaluate(r, (double)n * dt, a, b, err, errlen);
        double t_stop = INFINITY;
        int by_input = 0;
        if (st == SX_OK) {
            st = find_stop(r, opt, a, b, stop, &t_stop, &by_input, err, errlen);
        }
        if (st != SX_OK) {
            return st;
        }
        st = emit_until(r, a, b, isfinite(t_stop) ? t_stop : b[R_T] + 0.5 * dt, scratch);
        if (st == SX_OK && isfinite(t_stop)) {
            append_row(r, stop);
            r->stats->run.stop_reason = by_input ? SX_STOP_THETA : SX_STOP_T_END;
            return SX_OK;
        }
        if (st != SX_OK) {
            snprintf(err, errlen, "mujoco: internal error: more rows than reserved");
            return st;
        }
        if (n > max_steps) {
            return sx_run_no_stop("mujoco", n, err, errlen);
        }
    }
}

/* The stop row's and the peaks' figures into the stats. */
static void finish_stats(lrun *r)
{
    const sx_linkage_result *o = r->out;
    sx_run_stats *s = &r->stats->run;
    const size_t last = o->rows - 1;
    s->t_stop = o->t[last];
    s->theta_stop = o->input[3 * last];
    s->omega_stop = o->input[3 * last + 1];
    s->delta_stop = o->input[3 * last + 2];
    s->peak_force = 0.0;
    for (size_t k = 0; k < o->rows; k++) {
        for (int j = 0; j < o->joint_count; j++) {
            const double *f = sx_linkage_result_reaction(o, k, j);
            const double mag = hypot(f[SX_LJ_FX], f[SX_LJ_FY]);
            if (mag > s->peak_force) {
                s->peak_force = mag;
                s->peak_force_joint = j;
                s->peak_force_t = o->t[k];
            }
        }
    }
    double drift = 0.0;
    for (size_t k = 0; k < o->rows; k++) {
        drift = fmax(drift, fabs(o->energy[k]));
    }
    const double scale = fmax(r->kinetic_max, r->work_max);
    s->energy_residual = scale > 0.0 ? drift / scale : drift;
    s->max_kinetic = r->kinetic_max;
    s->k0_residual_max = NAN; /* a case's K0 equation: its guide's axial force */
    for (int j = 0; j < r->L->joint_count; j++) {
        if (r->L->joints[j].type == SX_LINK_PRISMATIC && !r->w->closure[j]) {
            s->k0_residual_max = r->slide_residual;
        }
    }
}

sx_status sx_mujoco_linkage_run(const sx_linkage *L, const sx_mujoco_options *opt,
                                sx_linkage_result **out, sx_mujoco_stats *stats, char *err,
                                size_t errlen)
{
    return lm_run(L, opt, 0, out, stats, err, errlen);
}

sx_status lm_run(const sx_linkage *L, const sx_mujoco_options *opt, int for_case,
                 sx_linkage_result **out, sx_mujoco_stats *stats, char *err, size_t errlen)
{
    memset(stats, 0, sizeof *stats);
    *out = NULL;
    snprintf(stats->version, sizeof stats->version, "%s", sx_mujoco_engine_version());
    stats->run.energy_residual = NAN;
    stats->run.max_separation_joint = -1;
    sx_run_clock clock;
    sx_run_clock_start(&clock);
    lrun r = {.L = L, .stats = stats, .for_case = for_case};
    sx_status st = lm_world_create(L, opt, &r.w, err, errlen);
    if (st != SX_OK) {
        return st;
    }
    const long warnings0 = sx_mujoco_warning_count();
    r.off_point = R_FIXED + (size_t)L->body_count * SX_LB_FIELDS;
    r.off_react = r.off_point + (size_t)L->point_count * SX_HINGE_FIELDS;
    r.row_len = r.off_react + (size_t)L->joint_count * SX_LJ_FIELDS;
    const double rows_d = ceil(L->t_end / L->sample_interval) + 3.0;
    double *rows[4] = {NULL, NULL, NULL, NULL};
    if (!for_case && rows_d * (double)r.row_len > ROW_VALUES_MAX) {
        snprintf(err, errlen,
                 "mujoco: %s: run: sample_interval: %.3g samples up to t_end of %zu values each "
                 "exceed the %.0f values kept in memory; raise sample_interval or lower t_end",
                 lm_label(L), rows_d, r.row_len, ROW_VALUES_MAX);
        lm_world_destroy(r.w);
        return SX_ERR_INPUT;
    }
    int ok = 1;
    for (int i = 0; i < 4 && ok; i++) {
        rows[i] = calloc(r.row_len, sizeof(double));
        ok = rows[i] != NULL;
    }
    const mjModel *m = r.w->m;
    r.save_qpos = calloc((size_t)m->nq + 1, sizeof(double));
    r.save_qvel = calloc((size_t)m->nv + 1, sizeof(double));
    r.save_act = calloc((size_t)m->na + 1, sizeof(double));
    r.save_warm = calloc((size_t)m->nv + 1, sizeof(double));
    r.f_parent = calloc(3 * (size_t)L->body_count, sizeof(double));
    r.acc = calloc(6 * (size_t)m->nbody, sizeof(double));
    r.out = ok ? sx_linkage_result_create(L, (size_t)(for_case ? fmin(rows_d, CASE_ROWS0) : rows_d))
               : NULL;
    if (r.out == NULL || !r.save_qpos || !r.save_qvel || !r.save_act || !r.save_warm ||
        !r.f_parent || !r.acc) {
        snprintf(err, errlen, "mujoco: out of memory for %.0f rows", rows_d);
        st = SX_ERR_NOMEM;
    }
    clock.cpu0 = sx_cpu_seconds(); /* us_per_step: the stepping loop's */
    if (st == SX_OK) {
        st = step_run(&r, opt, rows, err, errlen);
    }
    if (st == SX_OK) {
        finish_stats(&r);
    }
    stats->warnings = sx_mujoco_warning_count() - warnings0;
    for (int i = 0; i < mjNWARNING; i++) {
        stats->warnings += r.w->d->warning[i].number;
    }
    sx_run_clock_stop(&clock, &stats->run);
    lm_world_destroy(r.w);
    for (int i = 0; i < 4; i++) {
        free(rows[i]);
    }
    free(r.save_qpos);
    free(r.save_qvel);
    free(r.save_act);
    free(r.save_warm);
    free(r.f_parent);
    free(r.acc);
    if (st != SX_OK) {
        sx_linkage_result_destroy(r.out);
        r.out = NULL;
    }
    *out = r.out;
    return st;
}
