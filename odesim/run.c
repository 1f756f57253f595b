/* run.c -- a whole ODE run: stepping, the per-step values at their own instants, and
 * the resampling onto the common sample grid (odesim/README.md, "Which instant").
 *
 * Step n goes from the positions x_n at t_n = n dt with the velocities v_(n-1/2) (the
 * bodies' velocities before the step) to x_(n+1) with v_(n+1/2); its joint feedback is
 * the force over [t_n - dt/2, t_n + dt/2]. So, for step n, at t_n:
 *   positions, theta          from x_n
 *   velocities, omega         (v_(n-1/2) + v_(n+1/2)) / 2
 *   accelerations, delta      (v_(n+1/2) - v_(n-1/2)) / dt  (+ the centripetal term of
 *                             each hinge point about its pole's centre, omega^2 r)
 *   joint forces, prism_x     step n's feedback
 * and each grid row is the linear interpolation of two neighbouring step rows.
 */
#include "odesim_internal.h"
#include "odesim_linkage_internal.h"
#include "mechanism_linkage_scissor.h" /* sx_linkage_from_case (units of their own) */

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* The step row (mechanism_run.h's layout): SX_STEP_* at t_n, no values of its own, then
 * the hinges and the joint forces (a flat array, so that interpolation is one loop). */
#define ROW_EXTRA 0

/* Steps whose accelerations and forces are replaced by extrapolation (see below), and
 * the ring of step rows kept (rows 0..WARMUP+1 must all be alive at once). */
#define WARMUP 3
#define RING (WARMUP + 2)
/* The ring of the bodies' states before each step: the stop step (exact_stop) between
 * steps n and n + 1 restarts from the state before step n - 2 and reads those before steps
 * n - 3 and n - 1, while the run has stepped up to three steps past n. */
#define SNAPS (RING + 3)
/* The steps of dt between the stop step and the step that reads the stop row (stop_trial). */
#define STOP_SETTLE 2

typedef struct run_state {
    const sx_case *c;
    const sx_topology *topo;
    sx_odesim_world *w;
    double dt;
    sx_grid_sampler grid;
    const double *prev; /* the step row before the sampler's row a (NULL: none) */
    double peak_seen;   /* the largest |joint force| emitted so far, N */
    double peak_interp; /* its linear interpolation's error, N (peak_force_interp) */
    int bodies;
    sx_odesim_body_state *before, *after; /* around the step being taken: snaps[] */
    sx_odesim_body_state *snaps[SNAPS];   /* snaps[n % SNAPS]: the state before step n */
    sx_odesim_body_state *trial;          /* [2 bodies]: the stop step's start and end */
    double *pivot_prev;                   /* [units]: the stop step's dampers' history */
    double *stop_row;                     /* [row_len]: the stop row of the stop step */
    double *rows[RING]; /* ring of step rows */
    long computed;      /* step rows computed so far */
    sx_energy_ledger energy;
    /* per joint: the two members' bodies (state index; GROUND / AXIS below) and the
     * body-frame X coordinate of the joint point on each */
    int *sep_body1, *sep_body2;
    double *sep_lx1, *sep_lx2;
    sx_odesim_stats *stats;
    sx_run_poll poll;
} run_state;

static void cross(const double a[3], const double b[3], double out[3])
{
    out[0] = a[1] * b[2] - a[2] * b[1];
    out[1] = a[2] * b[0] - a[0] * b[2];
    out[2] = a[0] * b[1] - a[1] * b[0];
}

/* Position of a hinge point from a snapshot (owner pole's copy). */
static void state_point(const run_state *rs, const sx_odesim_body_state *s, int point,
                        double out[2])
{
    int pole;
    double lx;
    sx_odesim_point_owner(rs->c, rs->topo, point, &pole, &lx);
    out[0] = s[pole].pos[0] + lx * s[pole].axis[0];
    out[1] = s[pole].pos[1] + lx * s[pole].axis[1];
}

/* The angle of pivot k_t in a snapshot: from pole b_t's direction to a_t's, rad. */
static double pivot_theta(const sx_odesim_body_state *s, int unit)
{
    const double *ua = s[sx_pole_index(unit, SX_POLE_A)].axis;
    const double *ub = s[sx_pole_index(unit, SX_POLE_B)].axis;
    return atan2(ub[0] * ua[1] - ub[1] * ua[0], ub[0] * ua[0] + ub[1] * ua[1]);
}

/* theta of a snapshot: pivot k_1's angle, rad. */
static double state_theta(const sx_odesim_body_state *s)
{
    return pivot_theta(s, 1);
}

#define SEP_GROUND (-1) /* the fixed point O */
#define SEP_AXIS (-2)   /* the Y axis (massless K0) */

/* Which bodies and body points each joint's separation compares. */
static int separation_setup(run_state *rs)
{
    const sx_topology *topo = rs->topo;
    const size_t n = (size_t)topo->joint_count;
    rs->sep_body1 = calloc(n, sizeof *rs->sep_body1);
    rs->sep_body2 = calloc(n, sizeof *rs->sep_body2);
    rs->sep_lx1 = calloc(n, sizeof *rs->sep_lx1);
    rs->sep_lx2 = calloc(n, sizeof *rs->sep_lx2);
    if (rs->sep_body1 == NULL || rs->sep_body2 == NULL || rs->sep_lx1 == NULL ||
        rs->sep_lx2 == NULL) {
        return 0;
    }
    for (int j = 0; j < topo->joint_count; j++) {
        const sx_joint *jt = &topo->joints[j];
        rs->sep_body1[j] = jt->first;
        rs->sep_lx1[j] = sx_odesim_pole_local_x(rs->c, &topo->poles[jt->first], jt->point);
        if (jt->second >= 0) {
            rs->sep_body2[j] = jt->second;
            rs->sep_lx2[j] = sx_odesim_pole_local_x(rs->c, &topo->poles[jt->second], jt->point);
        } else if (jt->second == SX_MEMBER_GROUND) {
            rs->sep_body2[j] = SEP_GROUND;
        } else if (rs->c->slider_mass > 0.0) {
            rs->sep_body2[j] = topo->pole_count; /* K0's centre is the hinge point */
            rs->sep_lx2[j] = 0.0;
        } else {
            rs->sep_body2[j] = SEP_AXIS;
        }
    }
    return 1;
}

/* Largest distance between the two members' copies of a joint point in a snapshot. */
static double separation(const run_state *rs, const sx_odesim_body_state *s, int *joint)
{
    double worst = 0.0;
    for (int j = 0; j < rs->topo->joint_count; j++) {
        const sx_odesim_body_state *b1 = &s[rs->sep_body1[j]];
        double d[3];
        for (int i = 0; i < 3; i++) {
            d[i] = b1->pos[i] + rs->sep_lx1[j] * b1->axis[i];
        }
        if (rs->sep_body2[j] >= 0) {
            const sx_odesim_body_state *b2 = &s[rs->sep_body2[j]];
            for (int i = 0; i < 3; i++) {
                d[i] -= b2->pos[i] + rs->sep_lx2[j] * b2->axis[i];
            }
        } else if (rs->sep_body2[j] == SEP_AXIS) {
            d[1] = 0.0; /* distance from the Y axis */
        }
        const double dist = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
        if (dist > worst) {
            worst = dist;
            *joint = j;
        }
    }
    return worst;
}

/* Health of a snapshot: off-axis distance of i_11, out-of-plane drift and tilt. */
static void health_update(run_state *rs, const sx_odesim_body_state *s, double t)
{
    sx_odesim_stats *st = rs->stats;
    for (int b = 0; b < rs->bodies; b++) {
        double z = fabs(s[b].pos[2]);
        if (z > st->max_z) {
            st->max_z = z;
        }
        double tilt = atan2(hypot(s[b].zaxis[0], s[b].zaxis[1]), s[b].zaxis[2]);
        if (tilt > st->max_tilt) {
            st->max_tilt = tilt;
        }
    }
    double axis_x;
    if (rs->c->slider_mass > 0.0) {
        axis_x = fabs(s[rs->topo->pole_count].pos[0]);
    } else {
        double p[2];
        state_point(rs, s, sx_point_top(rs->topo->units, 0), p);
        axis_x = fabs(p[0]);
    }
    if (axis_x > st->max_axis_offset) {
        st->max_axis_offset = axis_x;
    }
    int joint = 0;
    double sep = separation(rs, s, &joint);
    if (sep > st->run.max_separation) {
        st->run.max_separation = sep;
        st->run.max_separation_joint = joint;
        st->run.max_separation_t = t;
    }
}

/* The kinematics of step row n at t_n from the snapshots before and after step n: theta,
 * omega, delta and every hinge point's position, velocity and acceleration. */
static void fill_kinematics(const run_state *rs, const sx_odesim_body_state *s0,
                            const sx_odesim_body_state *s1, double t, double *row)
{
    const sx_case *c = rs->c;
    const sx_topology *topo = rs->topo;
    const double dt = rs->dt;
    row[SX_STEP_T] = t;
    row[SX_STEP_THETA] = state_theta(s0);
    const int a1 = sx_pole_index(1, SX_POLE_A), b1 = sx_pole_index(1, SX_POLE_B);
    row[SX_STEP_OMEGA] =
        0.5 * ((s0[a1].avel[2] + s1[a1].avel[2]) - (s0[b1].avel[2] + s1[b1].avel[2]));
    row[SX_STEP_DELTA] =
        ((s1[a1].avel[2] - s0[a1].avel[2]) - (s1[b1].avel[2] - s0[b1].avel[2])) / dt;

    double *hinge = row + rs->grid.hinge_off;
    for (int p = 0; p < topo->point_count; p++) {
        int pole;
        double lx;
        sx_odesim_point_owner(c, topo, p, &pole, &lx);
        const sx_odesim_body_state *b0 = &s0[pole], *bb1 = &s1[pole];
        double r[3], vbar[3], wbar[3], alpha[3], wr[3], wwr[3], alr[3];
        for (int i = 0; i < 3; i++) {
            r[i] = lx * b0->axis[i];
            vbar[i] = 0.5 * (b0->lvel[i] + bb1->lvel[i]);
            wbar[i] = 0.5 * (b0->avel[i] + bb1->avel[i]);
            alpha[i] = (bb1->avel[i] - b0->avel[i]) / dt;
        }
        cross(wbar, r, wr);
        cross(wbar, wr, wwr);
        cross(alpha, r, alr);
        double *h = hinge + (size_t)p * SX_HINGE_FIELDS;
        h[SX_HX] = b0->pos[0] + r[0];
        h[SX_HY] = b0->pos[1] + r[1];
        h[SX_HVX] = vbar[0] + wr[0];
        h[SX_HVY] = vbar[1] + wr[1];
        /* a = a_c + alpha x r + omega x (omega x r) */
        h[SX_HAX] = (bb1->lvel[0] - b0->lvel[0]) / dt + alr[0] + wwr[0];
        h[SX_HAY] = (bb1->lvel[1] - b0->lvel[1]) / dt + alr[1] + wwr[1];
    }
}

/* Step row n's energy into the ledger (T from the mean velocities; V of gravity on every
 * centre of mass, K0's when it is a body, and of the pivot springs; the dampers' power from
 * the mean spins) and K0's equation F + m_K0 g_y - f_y(on b_1 by K0) - m_K0 a_y. */
static void account_energy(run_state *rs, const double *row)
{
    const sx_case *c = rs->c;
    const sx_topology *topo = rs->topo;
    const sx_odesim_body_state *s0 = rs->before, *s1 = rs->after;
    const double m = c->pole_mass, inertia = sx_case_pole_inertia(c);
    sx_energy_instant x = {.drive = row[SX_STEP_DRIVE]};
    for (int p = 0; p < topo->pole_count; p++) {
        double v2 = 0.0, w2 = 0.0;
        for (int i = 0; i < 3; i++) {
            double v = 0.5 * (s0[p].lvel[i] + s1[p].lvel[i]);
            double w = 0.5 * (s0[p].avel[i] + s1[p].avel[i]);
            v2 += v * v;
            w2 += w * w;
        }
        x.kinetic += 0.5 * m * v2 + 0.5 * inertia * w2;
    }
    const int gravity = c->gravity[0] != 0.0 || c->gravity[1] != 0.0;
    const int pivots = c->pivot_stiffness != 0.0 || c->pivot_damping != 0.0;
    for (int b = 0; gravity && b < rs->bodies; b++) {
        const double mb = b < topo->pole_count ? m : c->slider_mass;
        x.potential -= mb * (c->gravity[0] * s0[b].pos[0] + c->gravity[1] * s0[b].pos[1]);
    }
    for (int t = 1; pivots && t <= topo->units; t++) {
        const double dth = pivot_theta(s0, t) - c->pivot_free_angle;
        const int a = sx_pole_index(t, SX_POLE_A), bb = sx_pole_index(t, SX_POLE_B);
        const double spin =
            0.5 * ((s0[a].avel[2] + s1[a].avel[2]) - (s0[bb].avel[2] + s1[bb].avel[2]));
        x.potential += 0.5 * c->pivot_stiffness * dth * dth;
        x.damping += c->pivot_damping * spin * spin;
    }
    if (c->slider_mass > 0.0) {
        const sx_odesim_body_state *k0 = &s0[topo->pole_count], *k1 = &s1[topo->pole_count];
        double v2 = 0.0;
        for (int i = 0; i < 3; i++) {
            double v = 0.5 * (k0->lvel[i] + k1->lvel[i]);
            v2 += v * v;
        }
        x.kinetic += 0.5 * c->slider_mass * v2;
        const double ay = (k1->lvel[1] - k0->lvel[1]) / rs->dt;
        const double fy_on_b1 =
            row[rs->grid.force_off + 2 * (size_t)sx_odesim_joint_i11(topo) + 1];
        const double k0_res =
            row[SX_STEP_DRIVE] + c->slider_mass * c->gravity[1] - fy_on_b1 - c->slider_mass * ay;
        rs->stats->run.k0_residual_max = fmax(rs->stats->run.k0_residual_max, fabs(k0_res));
    }
    const double *hinge = row + rs->grid.hinge_off;
    const double *i11 = hinge + (size_t)sx_point_top(topo->units, 0) * SX_HINGE_FIELDS;
    const double *in2 = hinge + (size_t)sx_point_top(topo->units, topo->units) * SX_HINGE_FIELDS;
    const double *jn2 =
        hinge + (size_t)sx_point_bottom(topo->units, topo->units) * SX_HINGE_FIELDS;
    x.drive_y = i11[SX_HY];
    memcpy(x.tip_i, in2 + SX_HX, sizeof x.tip_i);
    memcpy(x.tip_j, jn2 + SX_HX, sizeof x.tip_j);
    sx_energy_ledger_step(&rs->energy, c, rs->dt, &x);
}

/* out[i] = a[i] + f (b[i] - a[i]), i < n: the warm-up steps' values (f < 0) extrapolated
 * linearly from two later steps (error O(dt^2); odesim/README.md). */
static void extrapolate(const double *a, const double *b, double f, double *out, size_t n)
{
    for (size_t i = 0; i < n; i++) {
        out[i] = a[i] + f * (b[i] - a[i]);
    }
}

/* Take step n and compute its row into the ring. */
static sx_status advance(run_state *rs, char *err, size_t errlen)
{
    const long n = rs->computed;
    sx_status st = sx_run_poll_step(&rs->poll, (double)n * rs->dt, n, err, errlen);
    if (st == SX_OK) {
        st = sx_odesim_world_step(rs->w, rs->dt, err, errlen);
    }
    if (st != SX_OK) {
        return st;
    }
    rs->before = rs->snaps[n % SNAPS];
    rs->after = rs->snaps[(n + 1) % SNAPS];
    sx_odesim_world_capture(rs->w, rs->after);
    double *row = rs->rows[n % RING];
    fill_kinematics(rs, rs->before, rs->after, (double)n * rs->dt, row);
    sx_odesim_world_forces(rs->w, row + rs->grid.force_off, &row[SX_STEP_PRISM_X]);
    row[SX_STEP_DRIVE] = sx_odesim_world_drive_force(rs->w);
    account_energy(rs, row);
    health_update(rs, rs->after, (double)(n + 1) * rs->dt);
    rs->computed++;
    return SX_OK;
}

/* The sampler's hook on every emitted row: the largest |joint force| so far, its value
 * and the error of reading it by linear interpolation between steps A and B at fraction
 * f, f (1 - f)/2 |F''| dt^2 with dt^2 F'' the second difference of the steps PREV, A, B
 * (PREV NULL: none; odesim/README.md "Peak-force error"). */
static void track_peak(void *ctx, const double *a, const double *b, double f, const double *row)
{
    run_state *rs = ctx;
    const double *prev = rs->prev;
    for (int j = 0; j < rs->topo->joint_count; j++) {
        const size_t o = rs->grid.force_off + 2 * (size_t)j;
        const double *v = row + o;
        const double mag = hypot(v[0], v[1]);
        if (!(mag > rs->peak_seen)) {
            continue;
        }
        rs->peak_seen = mag;
        rs->peak_interp = 0.0;
        if (prev != NULL && f > 0.0 && f < 1.0) {
            const double w = 0.5 * f * (1.0 - f);
            const double qx = v[0] - w * (b[o] - 2.0 * a[o] + prev[o]);
            const double qy = v[1] - w * (b[o + 1] - 2.0 * a[o + 1] + prev[o + 1]);
            rs->peak_interp = mag - hypot(qx, qy); /* linear minus quadratic reading */
        }
    }
}

/* Warm-up rows: the constraint solver starts cold (no joint error yet to balance the CFM
 * slip, and the first step from the staggered start lacks the velocity-dependent joint
 * forces), so the accelerations and forces of steps 0..WARMUP-1 carry a transient that
 * decays within a few steps. Replace them by the linear extrapolation from steps WARMUP
 * and WARMUP+1 (error O(dt^2); odesim/README.md). Motion mode: none, every step is read as
 * it is (the stagger's warm-up steps before t = 0 along the profile, motion_stagger in
 * world.c, make step 0 like the others). */
static void warmup_extrapolate(run_state *rs)
{
    const size_t hinge_off = rs->grid.hinge_off, force_off = rs->grid.force_off;
    for (long n = 0; !rs->grid.motion && n < WARMUP; n++) {
        double *rn = rs->rows[n];
        const double *ra = rs->rows[WARMUP], *rb = rs->rows[WARMUP + 1];
        const double f = (double)(n - WARMUP);
        extrapolate(ra + SX_STEP_DELTA, rb + SX_STEP_DELTA, f, rn + SX_STEP_DELTA, 1);
        extrapolate(ra + SX_STEP_PRISM_X, rb + SX_STEP_PRISM_X, f, rn + SX_STEP_PRISM_X, 1);
        for (int p = 0; p < rs->topo->point_count; p++) {
            size_t o = hinge_off + (size_t)p * SX_HINGE_FIELDS + SX_HAX; /* ax, ay */
            extrapolate(ra + o, rb + o, f, rn + o, 2);
        }
        extrapolate(ra + force_off, rb + force_off, f, rn + force_off,
                    rs->grid.row_len - force_off);
    }
}

/* a_t's spin minus b_t's in a snapshot: pivot k_t's rate, rad/s. */
static double pivot_spin(const sx_odesim_body_state *s, int unit)
{
    return s[sx_pole_index(unit, SX_POLE_A)].avel[2] - s[sx_pole_index(unit, SX_POLE_B)].avel[2];
}

/* The state before step n (the ring keeps the last SNAPS of them). */
#define SNAP(rs, n) ((const sx_odesim_body_state *)(rs)->snaps[(n) % SNAPS])

/* v0 + f (v1 - v0) of every body's velocities into s (its positions kept). */
static void velocities_between(run_state *rs, sx_odesim_body_state *s,
                               const sx_odesim_body_state *s0, const sx_odesim_body_state *s1,
                               double f)
{
    for (int b = 0; b < rs->bodies; b++) {
        for (int i = 0; i < 3; i++) {
            s[b].lvel[i] = s0[b].lvel[i] + f * (s1[b].lvel[i] - s0[b].lvel[i]);
            s[b].avel[i] = s0[b].avel[i] + f * (s1[b].avel[i] - s0[b].avel[i]);
        }
    }
}

/* The stop step's trial of length h in (0, dt]: the world at t_s = t_n + h, ready for the
 * step that reads the stop row. From the state before step k = n - STOP_SETTLE (positions
 * x_k at t_k), one step of h as a leapfrog step of variable length takes it:
 * - the kick to the midpoint t_k + h/2 is (dt + h)/2 a_k from v_(k-1/2), so the step
 *   starts from v_(k-1/2) + (dt - h)/(2 dt) (v_(k+1/2) - v_(k-1/2)) and ODE's step adds
 *   h a_k: its positions are x(t_k + h) to O(h dt^2), where the linear interpolation
 *   between x_k and x_(k+1) is off by h (dt - h)/2 a_k;
 * - the joint error: a step of dt at ERP e leaves C' = (1 - e) C + dt^2 Q/2 (Q the
 *   constraints' curvature along the motion), steady at C = dt^2 Q/(2 e); the step of h
 *   at ERP e (h/dt)^2 leaves the same C, so the next steps see the joint error of every
 *   step (at ERP e the stop row's forces were off by 7.0e-4 of the peak, paper case at
 *   dt 2.5e-4);
 * - the dampers see step k's rate.
 * Then the staggered velocities are set to v(t_k + h - dt/2), between v_(k-1/2) and
 * v_(k+1/2) at h/dt, the dampers' history likewise, and STOP_SETTLE steps of dt follow
 * (the constraint impulse of the first corrects that velocity's joint-normal part, the
 * second is a step like every other: read right after the step of h, the stop row's
 * forces were off by 8.3e-4 of the peak, 1.0e-6 after two). The state before the reading
 * step into rs->trial, its theta out. */
static sx_status stop_trial(run_state *rs, long n, double h, double *theta, char *err,
                            size_t errlen)
{
    const long k = n - STOP_SETTLE;
    const sx_odesim_body_state *sm = SNAP(rs, k - 1), *s0 = SNAP(rs, k), *s1 = SNAP(rs, k + 1);
    memcpy(rs->trial, s0, (size_t)rs->bodies * sizeof *rs->trial);
    velocities_between(rs, rs->trial, s0, s1, 0.5 * (rs->dt - h) / rs->dt);
    for (int t = 1; t <= rs->topo->units; t++) {
        /* the history that gives step k's damper rate 3/2 s_(k-1/2) - 1/2 s_(k-3/2) from
         * the start's spin (world.c, pivot_torques) */
        rs->pivot_prev[t - 1] =
            3.0 * (pivot_spin(rs->trial, t) - pivot_spin(s0, t)) + pivot_spin(sm, t);
    }
    const double tk = (double)k * rs->dt;
    sx_odesim_world_restore(rs->w, rs->trial, rs->pivot_prev, tk);
    const double erp = rs->w->opt.erp * (h / rs->dt) * (h / rs->dt);
    sx_status st = sx_odesim_world_step_erp(rs->w, h, erp, err, errlen);
    if (st != SX_OK) {
        return st;
    }
    sx_odesim_world_capture(rs->w, rs->trial);
    const double g = h / rs->dt;
    velocities_between(rs, rs->trial, s0, s1, g);
    for (int t = 1; t <= rs->topo->units; t++) {
        rs->pivot_prev[t - 1] = pivot_spin(sm, t) + g * (pivot_spin(s0, t) - pivot_spin(sm, t));
    }
    sx_odesim_world_restore(rs->w, rs->trial, rs->pivot_prev, tk + h);
    for (int i = 0; i < STOP_SETTLE && st == SX_OK; i++) {
        st = sx_odesim_world_step(rs->w, rs->dt, err, errlen);
    }
    if (st == SX_OK) {
        sx_odesim_world_capture(rs->w, rs->trial);
        *theta = state_theta(rs->trial);
    }
    return st;
}

/* The stop row as a state of the ODE model (odesim/README.md "The stop row"): theta_stop's
 * crossing lies between steps n and n + 1 (step rows a, b). The stop step's length h is
 * found by the secant method on theta(t_n + h) - theta_stop, starting from the linear
 * interpolation's h (stop_trial, sx_odesim_stop_secant); from the
 * converged trial's state at t_s = t_n + h, one step of dt is read as every step is
 * (fill_kinematics, the feedback): the stop row in rs->stop_row, t_s in *t_stop. */
typedef struct stop_ctx { /* stop_trial's arguments for sx_odesim_stop_secant */
    run_state *rs;
    long n;
} stop_ctx;

static sx_status theta_trial(void *ctx, double h, double *theta, char *err, size_t errlen)
{
    const stop_ctx *sc = ctx;
    return stop_trial(sc->rs, sc->n, h, theta, err, errlen);
}

static sx_status exact_stop(run_state *rs, long n, const double *a, const double *b,
                            double *t_stop, char *err, size_t errlen)
{
    const double dt = rs->dt, target = rs->c->theta_stop;
    const sx_odesim_stop_search q = {.dt = dt,
                                     .target = target,
                                     .value_a = a[SX_STEP_THETA],
                                     .value_b = b[SX_STEP_THETA],
                                     .t_a = a[SX_STEP_T],
                                     .t_b = b[SX_STEP_T],
                                     .reach = "theta_stop =",
                                     .residual = "theta - theta_stop",
                                     .unit = " rad"};
    stop_ctx sc = {rs, n};
    double h;
    int trials;
    sx_status st = sx_odesim_stop_secant(&q, theta_trial, &sc, &h, &trials, err, errlen);
    if (st != SX_OK) {
        return st;
    }
    /* rs->trial holds the converged trial's state */
    const double ts = a[SX_STEP_T] + h;
    sx_odesim_body_state *start = rs->trial, *end = rs->trial + rs->bodies;
    st = sx_odesim_world_step(rs->w, dt, err, errlen);
    if (st != SX_OK) {
        return st;
    }
    sx_odesim_world_capture(rs->w, end);
    double *row = rs->stop_row;
    fill_kinematics(rs, start, end, ts, row);
    sx_odesim_world_forces(rs->w, row + rs->grid.force_off, &row[SX_STEP_PRISM_X]);
    row[SX_STEP_DRIVE] = sx_odesim_world_drive_force(rs->w);
    health_update(rs, start, ts);
    rs->stats->stop_exact = 1;
    rs->stats->stop_step = h;
    rs->stats->stop_trials = trials;
    rs->stats->stop_theta_residual = fabs(row[SX_STEP_THETA] - target);
    *t_stop = ts;
    return SX_OK;
}

/* The sample rows and the stop row from the step rows, stepping on as the grid needs
 * (two rows ahead of the interval being sampled, for the peak's error estimate). The stop:
 * theta_stop's crossing between two steps, located by linear interpolation, or t_end. */
static sx_status sample_run(run_state *rs, char *err, size_t errlen)
{
    sx_grid_sampler *g = &rs->grid;
    const long max_steps = sx_run_max_steps(g->t_end, rs->dt);
    for (long n = 0;; n++) {
        const double *a = rs->rows[n % RING];
        const double *b = rs->rows[(n + 1) % RING];
        rs->prev = n >= 1 ? rs->rows[(n - 1) % RING] : NULL;
        double t_stop = INFINITY;
        int by_theta = 0;
        if (sx_run_crossed(rs->c, b[SX_STEP_THETA])) {
            const double da = a[SX_STEP_THETA] - rs->c->theta_stop;
            const double db = b[SX_STEP_THETA] - rs->c->theta_stop;
            t_stop = a[SX_STEP_T] + (b[SX_STEP_T] - a[SX_STEP_T]) * (da / (da - db));
            by_theta = 1;
        }
        if (b[SX_STEP_T] >= g->t_end && g->t_end < t_stop) {
            t_stop = g->t_end;
            by_theta = 0;
        }
        const double *stop_a = a, *stop_b = b; /* the stop row: interpolated ... */
        if (by_theta && n >= WARMUP + STOP_SETTLE) { /* ... or the stop step's state (past the warm-up) */
            sx_status sst = exact_stop(rs, n, a, b, &t_stop, err, errlen);
            if (sst != SX_OK) {
                return sst;
            }
            stop_a = stop_b = rs->stop_row;
        }
        sx_status st = sx_grid_emit_until(g, a, b, isfinite(t_stop) ? t_stop : b[SX_STEP_T]);
        if (st == SX_OK && isfinite(t_stop)) {
            st = sx_grid_emit_stop(g, stop_a, stop_b, t_stop, by_theta, &rs->stats->run);
            if (st == SX_OK) {
                return SX_OK;
            }
        }
        if (st != SX_OK) {
            snprintf(err, errlen, "ode: out of memory");
            return st;
        }
        if (rs->computed > max_steps) {
            return sx_run_no_stop("ode", rs->computed, err, errlen);
        }
        if (rs->computed < n + 3) {
            st = advance(rs, err, errlen); /* row n + 2 */
            if (st != SX_OK) {
                return st;
            }
        }
    }
}

/* The run's buffers: body snapshots, the ring of step rows, the separation's tables. */
static sx_status run_alloc(run_state *rs, sx_result *out, char *err, size_t errlen)
{
    sx_status st = sx_grid_sampler_init(&rs->grid, rs->c, rs->topo, out, ROW_EXTRA, "ode", err,
                                        errlen);
    if (st != SX_OK) {
        return st;
    }
    rs->grid.on_row = track_peak;
    rs->grid.ctx = rs;
    rs->bodies = sx_odesim_world_body_count(rs->w);
    int ring_ok = 1;
    for (int i = 0; i < SNAPS; i++) {
        rs->snaps[i] = calloc((size_t)rs->bodies, sizeof *rs->snaps[i]);
        ring_ok = ring_ok && rs->snaps[i] != NULL;
    }
    rs->before = rs->snaps[0];
    rs->after = rs->snaps[1];
    rs->trial = calloc(2 * (size_t)rs->bodies, sizeof *rs->trial);
    rs->pivot_prev = calloc((size_t)rs->topo->units, sizeof *rs->pivot_prev);
    rs->stop_row = calloc(rs->grid.row_len, sizeof *rs->stop_row);
    for (int i = 0; i < RING; i++) {
        rs->rows[i] = calloc(rs->grid.row_len, sizeof *rs->rows[i]);
        ring_ok = ring_ok && rs->rows[i] != NULL;
    }
    if (!ring_ok || rs->trial == NULL || rs->pivot_prev == NULL || rs->stop_row == NULL ||
        !separation_setup(rs)) {
        snprintf(err, errlen, "ode: out of memory");
        return SX_ERR_NOMEM;
    }
    return SX_OK;
}

static void run_free(run_state *rs)
{
    sx_odesim_world_destroy(rs->w);
    sx_grid_sampler_free(&rs->grid);
    for (int i = 0; i < SNAPS; i++) {
        free(rs->snaps[i]);
    }
    free(rs->trial);
    free(rs->pivot_prev);
    free(rs->stop_row);
    free(rs->sep_body1);
    free(rs->sep_body2);
    free(rs->sep_lx1);
    free(rs->sep_lx2);
    for (int i = 0; i < RING; i++) {
        free(rs->rows[i]);
    }
}

/* The scissor case's position analysis for K0's servo (lo_point_servo): every body's pose
 * at theta_1 = theta in closed form (sx_scissor_linkage_poses). */
static sx_status scissor_poses(const void *ctx, double theta, double *q, char *err, size_t errlen)
{
    return sx_scissor_linkage_poses(ctx, theta, q, err, errlen);
}

/* A case with units of their own: its linkage (sx_linkage_from_case) built and run by
 * sx_odesim_linkage_run, its samples mapped onto the scissor result
 * (sx_linkage_scissor_result: theta_2..theta_N included), the shared figures copied. */
static sx_status run_case_linkage(const sx_case *c, const sx_topology *topo,
                                  const sx_odesim_options *opt, sx_result *out,
                                  sx_odesim_stats *stats, char *err, size_t errlen)
{
    sx_linkage *L = NULL;
    sx_status st = sx_linkage_from_case(c, &L, err, errlen);
    if (st != SX_OK) {
        return st;
    }
    /* the samples straight into out, mapped as sx_linkage_scissor_result maps them: only
     * the scissor points' copies, the poles' rows for the unit angles of units of their own */
    int *point_of = calloc((size_t)topo->point_count + 1, sizeof *point_of);
    int *joint_of = calloc((size_t)topo->joint_count + 1, sizeof *joint_of);
    unsigned char *used = calloc((size_t)L->point_count + 1, 1);
    const lo_point_servo servo = {.poses = scissor_poses, .ctx = c};
    double axis_offset = 0.0, peak_interp = 0.0, k0_residual = 0.0;
    lo_outputs outs = {.bodies = !sx_case_units_equal(c, NULL, NULL),
                       .axis_offset = &axis_offset,
                       .peak_interp = &peak_interp,
                       .k0_body = c->slider_mass > 0.0 ? sx_scissor_body_slider(c->units) : -1,
                       .k0_residual = &k0_residual,
                       .servo = c->drive_mode == SX_DRIVE_MOTION ? &servo : NULL,
                       .scissor = out,
                       .topo = topo,
                       .point_of = point_of,
                       .joint_of = joint_of};
    st = point_of && joint_of && used ? SX_OK : SX_ERR_NOMEM;
    if (st == SX_ERR_NOMEM) {
        snprintf(err, errlen, "ode: out of memory");
    }
    if (st == SX_OK) {
        st = sx_linkage_scissor_map(topo, L, point_of, joint_of, &outs.guide, err, errlen);
    }
    if (st == SX_OK && outs.bodies) {
        st = sx_result_unit_angles_enable(out);
    }
    for (int p = 0; st == SX_OK && p < topo->point_count; p++) {
        used[point_of[p]] = 1;
    }
    outs.point_used = used;
    sx_linkage_result *lr = NULL;
    sx_odesim_linkage_stats ls;
    memset(&ls, 0, sizeof ls);
    if (st == SX_OK) {
        st = lo_linkage_run(L, opt, &outs, &lr, &ls, err, errlen);
    }
    free(used);
    free(point_of);
    free(joint_of);
    stats->run = ls.run;
    stats->run.k0_residual_max = k0_residual;
    stats->max_axis_offset = axis_offset;
    stats->max_z = ls.max_z;
    stats->max_tilt = ls.max_tilt;
    stats->peak_force_interp = peak_interp;
    stats->messages = ls.messages;
    snprintf(stats->last_message, sizeof stats->last_message, "%s", ls.last_message);
    stats->stop_exact = ls.stop_exact;
    stats->stop_step = ls.stop_step;
    stats->stop_trials = ls.stop_trials;
    stats->stop_theta_residual = ls.stop_input_residual;
    if (st == SX_OK) {
        /* the residual over the scissor ledger's scale (sx_energy_ledger_residual): the
         * loads' scale too, so that a chain at rest (no kinetic energy, no work) is judged
         * against the work its loads would do, not against zero */
        const double drift = ls.run.energy_residual * (ls.energy_scale > 0.0 ? ls.energy_scale : 1.0);
        stats->run.energy_residual =
            drift / fmax(fmax(ls.energy_scale, sx_case_load_scale(c)), 1e-300);
        const int worst = sx_linkage_scissor_joint(topo, L, stats->run.max_separation_joint);
        sx_run_stats_finish(&stats->run, out, topo); /* the stop row, forces.csv's peaks */
        stats->run.max_separation_joint = worst;
    }
    sx_linkage_result_destroy(lr);
    sx_linkage_destroy(L);
    return st;
}

sx_status sx_odesim_run(const sx_case *c, const sx_topology *topo, const sx_odesim_options *opt,
                        sx_result *out, sx_odesim_stats *stats, char *err, size_t errlen)
{
    memset(stats, 0, sizeof *stats);
    if (!sx_case_units_equal(c, NULL, NULL)) { /* units of their own: the linkage's model */
        return run_case_linkage(c, topo, opt, out, stats, err, errlen);
    }
    sx_run_clock clock;
    sx_status st = sx_run_begin("ode", out, &clock, err, errlen);
    if (st != SX_OK) {
        return st;
    }
    run_state rs = {.c = c,
                    .topo = topo,
                    .dt = opt->dt,
                    .stats = stats,
                    .poll = {.progress = opt->progress, .progress_ctx = opt->progress_ctx}};
    st = sx_odesim_world_create(c, topo, opt, c->theta0, c->omega0, &rs.w, err, errlen);
    if (st != SX_OK) {
        return st;
    }
    st = run_alloc(&rs, out, err, errlen);
    /* Leapfrog start: v(-dt/2) = 2 v(0) - v(dt/2) from a half step (odesim/README.md). */
    if (st == SX_OK) {
        st = sx_odesim_world_stagger(rs.w, opt->dt, err, errlen);
    }
    if (st == SX_OK) {
        sx_odesim_world_capture(rs.w, rs.before);
        health_update(&rs, rs.before, 0.0);
    }
    for (int i = 0; st == SX_OK && i < RING; i++) {
        st = advance(&rs, err, errlen);
    }
    if (st == SX_OK) {
        warmup_extrapolate(&rs);
        st = sample_run(&rs, err, errlen);
    }
    if (st == SX_OK) {
        stats->peak_force_interp = rs.peak_interp;
        stats->run.energy_residual = sx_energy_ledger_residual(&rs.energy, c);
        stats->run.max_kinetic = rs.energy.max_kin;
    }
    stats->run.steps = sx_odesim_world_steps(rs.w);
    stats->messages = sx_odesim_world_messages(rs.w);
    snprintf(stats->last_message, sizeof stats->last_message, "%s",
             stats->messages > 0 ? sx_odesim_last_message() : "");
    sx_run_clock_stop(&clock, &stats->run);
    run_free(&rs);
    return st;
}

sx_status sx_odesim_probe_forces(const sx_case *c, const sx_topology *topo,
                                 const sx_odesim_options *opt, double theta, double omega,
                                 double *force_row, double *prism_x, double *delta, char *err,
                                 size_t errlen)
{
    sx_odesim_world *w = NULL;
    sx_status st = sx_odesim_world_create(c, topo, opt, theta, omega, &w, err, errlen);
    if (st != SX_OK) {
        return st;
    }
    const size_t nf = (size_t)topo->joint_count * 2;
    double *fa = calloc(nf, sizeof *fa), *fb = calloc(nf, sizeof *fb);
    if (fa == NULL || fb == NULL) {
        snprintf(err, errlen, "ode: out of memory");
        st = SX_ERR_NOMEM;
        goto done;
    }
    st = sx_odesim_world_stagger(w, opt->dt, err, errlen);
    double pa = 0.0, pb = 0.0, omega_before = 0.0, da = 0.0, db = 0.0;
    for (int n = 0; st == SX_OK && n < WARMUP + 2; n++) {
        omega_before = sx_odesim_world_omega(w);
        st = sx_odesim_world_step(w, opt->dt, err, errlen);
        if (st == SX_OK && n == WARMUP) {
            sx_odesim_world_forces(w, fa, &pa);
            da = (sx_odesim_world_omega(w) - omega_before) / opt->dt;
        } else if (st == SX_OK && n == WARMUP + 1) {
            sx_odesim_world_forces(w, fb, &pb);
            db = (sx_odesim_world_omega(w) - omega_before) / opt->dt;
        }
    }
    if (st == SX_OK) {
        const double f = (double)(0 - WARMUP); /* linear extrapolation to step 0 */
        extrapolate(fa, fb, f, force_row, nf);
        extrapolate(&pa, &pb, f, prism_x, 1);
        if (delta != NULL) {
            extrapolate(&da, &db, f, delta, 1);
        }
    }
done:
    free(fa);
    free(fb);
    sx_odesim_world_destroy(w);
    return st;
}
