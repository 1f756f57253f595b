/* solve.c -- the run: assembly and the degree-of-freedom check at t = 0, the equation of
 * motion integrated by GSL's rk8pd (the state s, s', the drive's work of a force table
 * and the dampers' loss), the input's stop located by Brent on the step fraction as
 * analytic/ does, restarts at a force table's kinks, the prescribed motion's inverse
 * dynamics, and one result row per sample plus the stop row. */
#include "linkage_internal.h"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_odeiv2.h>
#include <gsl/gsl_roots.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#define EVENT_TIME_TOL 1e-15 /* s: the stop instant's bracket (as analytic/) */
#define EVENT_MAX_ITER 200
/* A step the right-hand side refuses (Newton fails or A is singular at a trial stage) is
 * retried at half its length; below this fraction of the sample interval the run stops
 * with the singular-configuration event. */
#define STEP_FLOOR 1e-9
#define ROW_VALUES_MAX 1e8 /* doubles kept in memory, as the case files' limit */
/* The energy balance a run must hold to be a solution: this fraction of its energy scale,
 * or 1e3 times the integrator's tolerance if that is looser (the shipped linkages hold
 * 3e-13 at 1e-12). A run that breaks it crossed a singular configuration between samples
 * (a dead point where the input's generalized mass grows without bound) or was
 * integrated too loosely: an error, not a result. */
#define ENERGY_ALARM 1e-6

enum { Y_S, Y_RATE, Y_DRIVE_WORK, Y_DAMPER_LOSS, Y_DIM };

sx_linkage_options sx_linkage_options_default(void)
{
    sx_linkage_options o = {NAN, 0, NULL, NULL, 0};
    return o;
}


/* ---------------------------------------------------------------- the run's context */

typedef struct run {
    lk_model model;
    const sx_linkage *L;
    lk_state anchor;   /* the last converged state: the Newton guess (Taylor from it) */
    double *H_prev;    /* [n]: H of the state before the anchor, at s_prev (have_prev) */
    double s_prev;
    int have_prev, anchored; /* H_prev is set; the anchor is a solved state */
    lk_state work;
    lk_state node[6];  /* a bridged state's nodes (state_bridged) */
    int bridged;       /* 1: work was interpolated across a singular configuration */
    double ratio0;     /* the banded LU's pivot ratio at the assembled configuration */
    double *wrench;
    int motion, table, has_damping;
    long evaluations, newton_iterations;
    int failed;        /* the right-hand side's last failure: SX_ERR_SINGULAR / NUMERIC */
    int failed_row;
    double failed_s, failed_t;
    double t_end;
} run;

static void state_copy(lk_state *dst, const lk_state *src, int n)
{
    memcpy(dst->q, src->q, (size_t)n * sizeof(double));
    memcpy(dst->J, src->J, (size_t)n * sizeof(double));
    memcpy(dst->H, src->H, (size_t)n * sizeof(double));
    dst->s = src->s;
}

/* Singular configurations on the way (the parallelogram chain horizontal: Phi_q loses N
 * ranks, the mobility jumps from 1 to N+1 for an instant; A02). There the input
 * no longer determines the pose and near them [Phi_q; e_in] is ill-conditioned (J's error
 * ~ eps / the pivot ratio), while the motion's branch is smooth through them. So where the
 * banded LU's pivot ratio falls below BRIDGE_RATIO of its value at the assembled
 * configuration (a well-conditioned linkage's ratio depends on its size and scaling: the
 * 11-unit scissor chain runs far below 1e-2), or Newton fails, the state at s is not
 * solved but interpolated along the branch: q, J, H solved at the six nodes
 * s + {-3, -2, -1, 1, 2, 3} BRIDGE_STEP (each by Newton from the Taylor guess of the node
 * before, the anchor for the first, in the anchor's direction: the branch followed by
 * continuity, steps whose guess errors ~ BRIDGE_STEP^3 stay far below the branches'
 * separation ~ BRIDGE_STEP) and combined by the quintic Lagrange weights at s (1/20,
 * -3/10, 3/4, 3/4, -3/10, 1/20): an error ~ BRIDGE_STEP^6 times the sixth derivative.
 * The nodes must be well away from the singular point: H's error there grows like
 * 1 / the distance^2 (measured: 5e-7 at 1e-3 rad on the double four-bar, so BRIDGE_STEP
 * 1e-3 with four nodes broke the energy balance by 3e-4). BRIDGE_RATIO and BRIDGE_STEP
 * are the measured best of a small grid (docs/benchmarks-problems.md): the double
 * four-bar at 1e-12, 10 s: energy residual 2.5e-11, B0 within 8.6e-10 m of the
 * reference. The joint reactions of such a state (not unique at the singular instant) are
 * the same interpolation of the nodes' reactions: the branch's continuous limit. A true
 * dead point (no configuration beyond it) fails at a node and stays an error. */
/* Newton's guess at s: the anchor's Taylor series to the third order, the third
 * derivative from the H of the anchor and of the state before it, (H_a - H_prev) /
 * (s_a - s_prev), used where the two lie at least PREDICT_SPAN_MIN |s - s_a| apart
 * (closer, the difference's rounding would be amplified into the guess). Paper case:
 * Newton iterations 11041 -> 1208 of 34906 evaluations (0.25: 2471; 0.5: 5219; the
 * second order alone: 11041). */
#define PREDICT_SPAN_MIN 0.1
#define BRIDGE_RATIO 1e-2
#define BRIDGE_STEP 3e-2 /* rad or m of the input */
#define BRIDGE_NODES 6
static const double bridge_offset[BRIDGE_NODES] = {-3.0, -2.0, -1.0, 1.0, 2.0, 3.0};
static const double bridge_weight[BRIDGE_NODES] = {1.0 / 20, -3.0 / 10, 3.0 / 4,
                                                   3.0 / 4,  -3.0 / 10, 1.0 / 20};

static sx_status state_bridged(run *R, double s, int *worst_row)
{
    const int n = R->model.n;
    const int forward = R->anchor.s <= s;
    const lk_state *from = &R->anchor;
    for (int j = 0; j < BRIDGE_NODES; j++) {
        const int i = forward ? j : BRIDGE_NODES - 1 - j;
        lk_state *nd = &R->node[i];
        const double si = s + bridge_offset[i] * BRIDGE_STEP, ds = si - from->s;
        for (int k = 0; k < n; k++)
            nd->q[k] = from->q[k] + ds * (from->J[k] + 0.5 * ds * from->H[k]);
        sx_status st = lk_state_eval(&R->model, nd, si, worst_row);
        R->newton_iterations += nd->newton_iterations;
        if (st != SX_OK)
            return st;
        nd->s = si;
        from = nd;
    }
    for (int k = 0; k < n; k++) {
        double q = 0.0, J = 0.0, H = 0.0;
        for (int i = 0; i < BRIDGE_NODES; i++) {
            q += bridge_weight[i] * R->node[i].q[k];
            J += bridge_weight[i] * R->node[i].J[k];
            H += bridge_weight[i] * R->node[i].H[k];
        }
        R->work.q[k] = q;
        R->work.J[k] = J;
        R->work.H[k] = H;
    }
    R->work.s = s;
    lk_rows_eval(&R->model, R->work.q, NULL, s); /* the constraint residual of this q */
    R->bridged = 1;
    return SX_OK;
}

/* The state at s into R->work: Newton from the anchor's third-order Taylor guess; near a
 * singular configuration, interpolated along the branch (state_bridged). */
static sx_status state_at(run *R, double s, int *worst_row)
{
    const int n = R->model.n;
    const double ds = s - R->anchor.s, span = R->anchor.s - R->s_prev;
    if (R->have_prev && fabs(span) >= PREDICT_SPAN_MIN * fabs(ds) && span != 0.0) {
        const double c3 = ds / (6.0 * span);
        for (int k = 0; k < n; k++)
            R->work.q[k] = R->anchor.q[k] +
                           ds * (R->anchor.J[k] + ds * (0.5 * R->anchor.H[k] +
                                                        c3 * (R->anchor.H[k] - R->H_prev[k])));
    } else {
        for (int k = 0; k < n; k++)
            R->work.q[k] = R->anchor.q[k] + ds * (R->anchor.J[k] + 0.5 * ds * R->anchor.H[k]);
    }
    sx_status st = lk_state_eval(&R->model, &R->work, s, worst_row);
    R->newton_iterations += R->work.newton_iterations;
    R->bridged = 0;
    if (R->ratio0 == 0.0 && st == SX_OK) /* the assembly (assemble's call) */
        R->ratio0 = R->model.solver.pivot_ratio;
    if (R->model.solver.banded && R->ratio0 > 0.0 &&
        (st != SX_OK || R->model.solver.pivot_ratio < BRIDGE_RATIO * R->ratio0)) {
        /* a failed Newton too: near a singular configuration its region of convergence
         * shrinks. A bridge that fails (a dead point: no configuration beyond) keeps the
         * direct result, its rows and factorization restored, or its error */
        int bridge_row = 0;
        const sx_status bs = state_bridged(R, s, &bridge_row);
        if (bs == SX_OK) {
            st = SX_OK;
            *worst_row = bridge_row;
        } else if (st == SX_OK) {
            st = lk_state_eval(&R->model, &R->work, s, worst_row);
        }
    }
    if (st == SX_OK) {
        if (R->anchored) {
            memcpy(R->H_prev, R->anchor.H, (size_t)n * sizeof(double));
            R->s_prev = R->anchor.s;
            R->have_prev = 1;
        }
        state_copy(&R->anchor, &R->work, n);
        R->anchored = 1;
    }
    return st;
}

/* dy/dt at (t, y): the equation of motion for s'' (GSL callback shape). */
static int rhs(double t, const double y[], double dydt[], void *params)
{
    run *R = params;
    R->evaluations++;
    if (!isfinite(y[Y_S]) || !isfinite(y[Y_RATE]))
        return GSL_EBADFUNC;
    int worst = 0;
    sx_status st = state_at(R, y[Y_S], &worst);
    if (st != SX_OK) {
        R->failed = st;
        R->failed_row = worst;
        R->failed_s = y[Y_S];
        R->failed_t = t;
        return GSL_EBADFUNC;
    }
    const double drive = lk_drive_magnitude(&R->model, t);
    lk_eom_terms e;
    lk_eom_eval(&R->model, &R->work, y[Y_RATE], t, drive, &e);
    dydt[Y_S] = y[Y_RATE];
    dydt[Y_RATE] = (e.force - e.convective * y[Y_RATE] * y[Y_RATE]) / e.mass;
    if (R->table) {
        dydt[Y_DRIVE_WORK] = drive * e.lever * y[Y_RATE];
        dydt[Y_DAMPER_LOSS] = e.damper_loss;
    } else if (R->has_damping) {
        dydt[Y_DRIVE_WORK] = 0.0;
        dydt[Y_DAMPER_LOSS] = e.damper_loss;
    }
    return isfinite(dydt[Y_RATE]) ? GSL_SUCCESS : GSL_EBADFUNC;
}

/* ---------------------------------------------------------------- the stop event */

typedef struct event_ctx {
    gsl_odeiv2_step *step;
    gsl_odeiv2_system *sys;
    double t0, y0[Y_DIM], target;
    double y[Y_DIM];
    int failed;
} event_ctx;

static double event_function(double tau, void *params)
{
    event_ctx *e = params;
    double y[Y_DIM], yerr[Y_DIM];
    memcpy(y, e->y0, sizeof y);
    if (tau <= 0.0)
        return y[Y_S] - e->target;
    gsl_odeiv2_step_reset(e->step);
    if (gsl_odeiv2_step_apply(e->step, e->t0, tau, y, yerr, NULL, NULL, e->sys) != GSL_SUCCESS) {
        e->failed = 1;
        return NAN;
    }
    memcpy(e->y, y, sizeof y);
    return y[Y_S] - e->target;
}

/* Root of s(t0 + tau) = target on [0, h] (Brent, GSL): the state there into y_out. */
static sx_status locate_event(event_ctx *e, double h, double *tau_out, double y_out[Y_DIM])
{
    gsl_function fn = {event_function, e};
    const double f_hi = event_function(h, e), f_lo = e->y0[Y_S] - e->target;
    if (e->failed || !isfinite(f_hi))
        return SX_ERR_NUMERIC;
    if (f_hi == 0.0 || f_lo * f_hi > 0.0) {
        *tau_out = h;
        memcpy(y_out, e->y, sizeof e->y);
        return SX_OK;
    }
    gsl_root_fsolver *s = gsl_root_fsolver_alloc(gsl_root_fsolver_brent);
    if (s == NULL)
        return SX_ERR_NOMEM;
    gsl_root_fsolver_set(s, &fn, 0.0, h);
    double tau = 0.5 * h;
    int status = GSL_CONTINUE;
    for (int it = 0; it < EVENT_MAX_ITER && status == GSL_CONTINUE; it++) {
        if (gsl_root_fsolver_iterate(s) != GSL_SUCCESS || e->failed) {
            gsl_root_fsolver_free(s);
            return SX_ERR_NUMERIC;
        }
        tau = gsl_root_fsolver_root(s);
        status = gsl_root_test_interval(gsl_root_fsolver_x_lower(s), gsl_root_fsolver_x_upper(s),
                                        EVENT_TIME_TOL, 0.0);
    }
    gsl_root_fsolver_free(s);
    event_function(tau, e);
    *tau_out = tau;
    memcpy(y_out, e->y, sizeof e->y);
    return e->failed ? SX_ERR_NUMERIC : SX_OK;
}

/* ---------------------------------------------------------------- messages */

static const char *row_joint_name(const lk_model *M, int row)
{
    if (row < 0 || row >= M->m)
        return "the input";
    return M->L->joints[M->row_joint[row]].name;
}

/* "t = ..., input = ..., rank r of n": the singular-configuration event. */
static sx_status singular_event(run *R, double t, double s, char *err, size_t errlen)
{
    int rank_phi = -1, rank_a = -1;
    lk_model *M = &R->model;
    lk_rows_eval(M, R->work.q, NULL, s); /* at the last Newton iterate */
    lk_ranks(M, &rank_phi, &rank_a);
    if (R->failed == SX_ERR_SINGULAR) {
        snprintf(err, errlen,
                 "singular configuration at t = %.17g s, input = %.17g: the Jacobian [Phi_q; "
                 "e_in] has rank %d of %d (joints' rank %d of %d equations): the input no longer "
                 "determines the pose (a dead point or a change of assembly branch)",
                 t, s, rank_a, M->n, rank_phi, M->m);
        return SX_ERR_SINGULAR;
    }
    snprintf(err, errlen,
             "lost the assembly branch at t = %.17g s, input = %.17g: Newton did not close "
             "joint '%s' from the previous configuration (Jacobian rank %d of %d, joints' rank "
             "%d of %d equations)",
             t, s, row_joint_name(M, R->failed_row), rank_a, M->n, rank_phi, M->m);
    return SX_ERR_SINGULAR;
}

/* ---------------------------------------------------------------- recording */

typedef struct recorder {
    run *R;
    sx_linkage_result *out;
    const sx_linkage_options *opt; /* its row_sink takes every row recorded */
    sx_linkage_stats *stats;
    double energy0, potential0, kinetic_max, work_max;
    double drive_const;
} recorder;

/* Row `row`'s bodies (centre of mass, angle, rates, accelerations) and points
 * (position, velocity, acceleration) from the influence coefficients at state S. */
static void record_kinematics(run *R, const lk_state *S, sx_linkage_result *r, size_t row,
                              double rate, double accel)
{
    lk_model *M = &R->model;
    const sx_linkage *L = R->L;
    row = sx_linkage_result_kinematics_row(r, row);
    /* bodies: centre of mass, angle, their rates and accelerations */
    for (int b = 1; b < L->body_count; b++) {
        double Jc[3], Hc[3], rc[2];
        lk_com_ic(M, S, b, Jc, Hc);
        lk_com_position(M, S->q, b, rc);
        double *o = sx_linkage_result_body(r, row, b);
        o[SX_LB_X] = rc[0];
        o[SX_LB_Y] = rc[1];
        o[SX_LB_PHI] = S->q[3 * (b - 1) + 2];
        for (int c = 0; c < 3; c++) {
            o[SX_LB_VX + c] = Jc[c] * rate;
            o[SX_LB_AX + c] = Jc[c] * accel + Hc[c] * rate * rate;
        }
    }
    for (int p = 0; p < L->point_count; p++) {
        double pos[2], v[2], Jp[2], Hp[2];
        lk_point_world(M, S->q, p, pos, v);
        lk_point_ic(M, S, p, Jp, Hp);
        double *o = sx_linkage_result_point(r, row, p);
        o[SX_HX] = pos[0];
        o[SX_HY] = pos[1];
        o[SX_HVX] = Jp[0] * rate;
        o[SX_HVY] = Jp[1] * rate;
        o[SX_HAX] = Jp[0] * accel + Hp[0] * rate * rate;
        o[SX_HAY] = Jp[1] * accel + Hp[1] * rate * rate;
    }
}

/* Row `row`'s joint reactions; on a bridged stretch interpolated from the nodes'
 * reactions (state_bridged). */
static sx_status record_reactions(run *R, const lk_state *S, sx_linkage_result *r, size_t row,
                                  double t, double rate, double accel, double drive)
{
    lk_model *M = &R->model;
    const sx_linkage *L = R->L;
    sx_status st;
    double residual = 0.0;
    double *reaction = sx_linkage_result_reaction(r, row, 0);
    if (!R->bridged) {
        st = lk_reactions(M, S, rate, accel, t, drive, reaction, &residual);
    } else { /* the nodes' reactions, interpolated (state_bridged) */
        const size_t nr = (size_t)L->joint_count * SX_LJ_FIELDS;
        double *node_reaction = malloc((nr ? nr : 1) * sizeof *node_reaction);
        st = node_reaction ? SX_OK : SX_ERR_NOMEM;
        memset(reaction, 0, nr * sizeof *reaction);
        for (int i = 0; i < BRIDGE_NODES && st == SX_OK; i++) {
            const lk_state *nd = &R->node[i];
            lk_rows_eval(M, nd->q, nd->J, nd->s); /* the rows of this node (as lk_state_eval) */
            st = lk_reactions(M, nd, rate, accel, t, drive, node_reaction, &residual);
            for (size_t k = 0; k < nr && st == SX_OK; k++)
                reaction[k] += bridge_weight[i] * node_reaction[k];
        }
        free(node_reaction);
        lk_rows_eval(M, S->q, NULL, S->s);
    }
    return st;
}

/* One row at time t and state y (motion mode: s'' prescribed, the drive from the
 * inverse dynamics). */
static sx_status record_row(recorder *rec, double t, const double y[Y_DIM], double accel_given,
                            char *err, size_t errlen)
{
    run *R = rec->R;
    lk_model *M = &R->model;
    const sx_linkage *L = R->L;
    sx_linkage_result *r = rec->out;
    if (r->rows >= r->capacity) {
        snprintf(err, errlen, "internal: more rows than reserved (%zu)", r->capacity);
        return SX_ERR_NUMERIC;
    }
    int worst = 0;
    M->newton_polish = 1; /* a written row: its loops closed to rounding (lk_position) */
    sx_status st = state_at(R, y[Y_S], &worst);
    M->newton_polish = 0;
    if (st != SX_OK) {
        R->failed = st;
        R->failed_row = worst;
        return singular_event(R, t, y[Y_S], err, errlen);
    }
    const lk_state *S = &R->work;
    const double rate = y[Y_RATE];
    lk_eom_terms e;
    double drive, accel;
    if (R->motion) {
        lk_eom_eval(M, S, rate, t, 0.0, &e);
        accel = accel_given;
        drive = (e.mass * accel + e.convective * rate * rate - e.force) / e.lever;
        e.force += drive * e.lever;
    } else {
        drive = lk_drive_magnitude(M, t);
        lk_eom_eval(M, S, rate, t, drive, &e);
        accel = (e.force - e.convective * rate * rate) / e.mass;
    }
    const size_t row = r->rows++;
    r->t[row] = t;
    r->input[3 * row] = y[Y_S];
    r->input[3 * row + 1] = rate;
    r->input[3 * row + 2] = accel;
    r->drive[row] = L->drive.site == SX_DRIVE_SITE_NONE ? 0.0 : drive;
    r->input_force[row] = e.force;
    /* the constraint residual of this configuration */
    for (int k = 0; k < M->m; k++)
        rec->stats->max_constraint_residual =
            fmax(rec->stats->max_constraint_residual, fabs(M->rows[k].value));
    record_kinematics(R, S, r, row, rate, accel);
    st = record_reactions(R, S, r, row, t, rate, accel, drive);
    if (st != SX_OK) {
        snprintf(err, errlen, "reactions: singular system at t = %.17g s, input = %.17g", t,
                 y[Y_S]);
        return st;
    }
    /* energy: kinetic + springs + the constant loads' potential + the dampers' loss -
     * the drive's integrated work: constant for an exact solution */
    double T, V, P;
    lk_energy(M, S, rate, rec->drive_const, &T, &V, &P);
    const double energy = T + V + P + y[Y_DAMPER_LOSS] - y[Y_DRIVE_WORK];
    if (row == 0)
        rec->energy0 = energy;
    r->energy[row] = energy - rec->energy0;
    if (row == 0)
        rec->potential0 = V + P;
    rec->kinetic_max = fmax(rec->kinetic_max, T);
    rec->work_max = fmax(rec->work_max, fabs(V + P - rec->potential0));
    rec->work_max = fmax(rec->work_max, fmax(fabs(y[Y_DRIVE_WORK]), fabs(y[Y_DAMPER_LOSS])));
    return rec->opt->row_sink != NULL ? rec->opt->row_sink(rec->opt->sink_ctx, r, row, err, errlen)
                                      : SX_OK;
}

/* ---------------------------------------------------------------- stepping */

typedef struct stepper {
    run *R;
    gsl_odeiv2_system sys;
    gsl_odeiv2_step *step;
    gsl_odeiv2_control *control;
    gsl_odeiv2_evolve *evolve;
    double h, side, stop;
    const double *breaks;
    int break_count, next_break;
    long steps_before, failed_before;
} stepper;

/* Advance (t, y) to t_target within one smooth piece of the drive, or to the input's
 * stop (*stopped = 1). */
static sx_status advance_piece(stepper *s, double t_target, double *t, double y[], int *stopped,
                               char *err, size_t errlen)
{
    run *R = s->R;
    while (*t < t_target) {
        const double t_prev = *t;
        double y_prev[Y_DIM];
        memcpy(y_prev, y, sizeof y_prev);
        R->failed = SX_OK;
        const int gs =
            gsl_odeiv2_evolve_apply(s->evolve, s->control, s->step, &s->sys, t, t_target, &s->h, y);
        if (gs == GSL_EBADFUNC && R->failed != SX_OK) {
            /* a trial stage the position analysis refused: a shorter step, or the event */
            *t = t_prev;
            memcpy(y, y_prev, sizeof y_prev);
            s->h *= 0.5;
            if (s->h < STEP_FLOOR * R->L->sample_interval)
                return singular_event(R, R->failed_t, R->failed_s, err, errlen);
            gsl_odeiv2_evolve_reset(s->evolve);
            continue;
        }
        if (gs != GSL_SUCCESS || !isfinite(y[Y_S]) || !isfinite(y[Y_RATE])) {
            snprintf(err, errlen,
                     "integrator failed after t = %.17g s, input = %.17g, rate = %.17g (GSL "
                     "status %d: %s)",
                     t_prev, y_prev[Y_S], y_prev[Y_RATE], gs, gsl_strerror(gs));
            return SX_ERR_NUMERIC;
        }
        if (isfinite(s->stop) && (y[Y_S] - s->stop) * s->side <= 0.0) {
            event_ctx ev = {s->step, &s->sys, t_prev, {0}, s->stop, {0}, 0};
            memcpy(ev.y0, y_prev, sizeof y_prev);
            memcpy(ev.y, y, sizeof ev.y);
            double tau = 0.0, y_at[Y_DIM] = {0};
            if (locate_event(&ev, *t - t_prev, &tau, y_at) != SX_OK) {
                snprintf(err, errlen, "input stop: event location failed near t = %.17g s", t_prev);
                return SX_ERR_NUMERIC;
            }
            *t = t_prev + tau;
            memcpy(y, y_at, sizeof y_at);
            *stopped = 1;
            return SX_OK;
        }
    }
    return SX_OK;
}

static sx_status advance(stepper *s, double t_target, double *t, double y[], int *stopped,
                         char *err, size_t errlen)
{
    while (*t < t_target && !*stopped) {
        while (s->next_break < s->break_count && s->breaks[s->next_break] <= *t)
            s->next_break++;
        double end = t_target;
        int at_break = 0;
        if (s->next_break < s->break_count && s->breaks[s->next_break] <= t_target) {
            end = s->breaks[s->next_break];
            at_break = 1;
        }
        sx_status st = advance_piece(s, end, t, y, stopped, err, errlen);
        if (st != SX_OK)
            return st;
        if (at_break && !*stopped) { /* a kink of F(t): a fresh start (as analytic/) */
            s->steps_before += (long)s->evolve->count;
            s->failed_before += (long)s->evolve->failed_steps;
            gsl_odeiv2_evolve_reset(s->evolve);
            gsl_odeiv2_step_reset(s->step);
            s->h = fmin(s->h, 1e-4);
        }
    }
    return SX_OK;
}

static const double gauss_x[4] = {-0.86113631159405257522, -0.33998104358485626480,
                                  0.33998104358485626480, 0.86113631159405257522};
static const double gauss_w[4] = {0.34785484513745385737, 0.65214515486254614263,
                                  0.65214515486254614263, 0.34785484513745385737};

/* Motion mode: the prescribed state at t_target; the drive's work and the dampers' loss
 * over [t, t_target] by 4-point Gauss-Legendre on the smooth profile. */
static sx_status advance_motion(run *R, double t_target, double *t, double y[], double *accel,
                                char *err, size_t errlen)
{
    const double half = 0.5 * (t_target - *t), mid = 0.5 * (t_target + *t);
    for (int k = 0; k < 4 && half > 0.0; k++) {
        const double tk = mid + half * gauss_x[k];
        double s, rate, acc;
        sx_motion_eval(R->model.drive_case, tk, &s, &rate, &acc);
        int worst = 0;
        if (state_at(R, s, &worst) != SX_OK) {
            R->failed = SX_ERR_NUMERIC;
            R->failed_row = worst;
            return singular_event(R, tk, s, err, errlen);
        }
        lk_eom_terms e;
        lk_eom_eval(&R->model, &R->work, rate, tk, 0.0, &e);
        const double drive = (e.mass * acc + e.convective * rate * rate - e.force) / e.lever;
        y[Y_DRIVE_WORK] += half * gauss_w[k] * drive * e.lever * rate;
        y[Y_DAMPER_LOSS] += half * gauss_w[k] * e.damper_loss;
    }
    *t = t_target;
    sx_motion_eval(R->model.drive_case, t_target, &y[Y_S], &y[Y_RATE], accel);
    return SX_OK;
}

/* ---------------------------------------------------------------- assembly */

static const char *linkage_label(const sx_linkage *L)
{
    return L->path[0] ? L->path : (L->name[0] ? L->name : "linkage");
}

/* Assemble at t = 0, check one degree of freedom; the state into R->anchor. */
static sx_status assemble(run *R, sx_linkage_stats *stats, char *err, size_t errlen)
{
    lk_model *M = &R->model;
    const sx_linkage *L = R->L;
    const char *label = linkage_label(L);
    double *q = R->anchor.q;
    for (int b = 1; b < L->body_count; b++)
        memcpy(q + 3 * (b - 1), L->bodies[b].pose, 3 * sizeof(double));
    const double s0 = L->input.value;
    int rank_phi = -1, rank_a = -1;
    lk_rows_eval(M, q, NULL, s0);
    if (M->n - M->m > 1) { /* Gruebler: fewer equations than a 1-DOF mechanism needs */
        lk_ranks(M, &rank_phi, &rank_a);
        snprintf(err, errlen,
                 "%s: not one degree of freedom: %d moving bodies have %d coordinates and the "
                 "joints give %d equations (Jacobian rank %d at the initial poses): %d degrees "
                 "of freedom; expected 1 (add a joint, or fix a body)",
                 label, M->nb, M->n, M->m, rank_phi, M->n - rank_phi);
        stats->degrees_of_freedom = M->n - rank_phi;
        stats->constraint_rank = rank_phi;
        return SX_ERR_INPUT;
    }
    int worst = 0, iterations = 0;
    memcpy(R->work.q, q, (size_t)M->n * sizeof(double));
    sx_status st = lk_position(M, R->work.q, s0, &iterations, &worst);
    R->newton_iterations += iterations;
    if (st != SX_OK) {
        /* the ranks at the initial poses only for the message (a dense decomposition: cubic
         * in the bodies, so not for a start that assembles) */
        const double open = fabs(M->rows[worst].value);
        lk_rows_eval(M, q, NULL, s0);
        lk_ranks(M, &rank_phi, &rank_a);
        if (M->n - rank_phi != 1 && rank_phi >= 0) {
            snprintf(err, errlen,
                     "%s: not one degree of freedom: %d coordinates, %d joint equations, "
                     "Jacobian rank %d at the initial poses: %d degrees of freedom; expected 1",
                     label, M->n, M->m, rank_phi, M->n - rank_phi);
            stats->degrees_of_freedom = M->n - rank_phi;
            stats->constraint_rank = rank_phi;
            return SX_ERR_INPUT;
        }
        snprintf(err, errlen,
                 "%s: cannot assemble the initial configuration at input = %.17g: joint '%s' "
                 "stays open by %.3g after %d Newton iterations from the given poses (the loop "
                 "through it does not close: check the lengths, the input's value and the "
                 "bodies' pose guesses)",
                 label, s0, row_joint_name(M, worst), open, iterations);
        return SX_ERR_INPUT;
    }
    lk_rows_eval(M, R->work.q, NULL, s0);
    lk_ranks(M, &rank_phi, &rank_a);
    stats->constraint_rank = rank_phi;
    stats->degrees_of_freedom = M->n - rank_phi;
    stats->redundant = rank_phi < M->m;
    if (M->n - rank_phi != 1) {
        snprintf(err, errlen,
                 "%s: not one degree of freedom: %d coordinates, %d joint equations, Jacobian "
                 "rank %d at the assembled configuration: %d degrees of freedom; expected 1",
                 label, M->n, M->m, rank_phi, M->n - rank_phi);
        return SX_ERR_INPUT;
    }
    if (rank_a < M->n) {
        snprintf(err, errlen,
                 "%s: the initial configuration is singular: the input does not determine the "
                 "pose there ([Phi_q; e_in] rank %d of %d); choose another input value",
                 label, rank_a, M->n);
        return SX_ERR_INPUT;
    }
    st = state_at(R, s0, &worst);
    if (st != SX_OK) {
        R->failed = st;
        R->failed_row = worst;
        return singular_event(R, 0.0, s0, err, errlen);
    }
    return SX_OK;
}

static double seconds_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static sx_status check_run(const sx_linkage *L, char *err, size_t errlen)
{
    const char *label = linkage_label(L);
    if (isfinite(L->input.stop) && L->input.stop == L->input.value) {
        snprintf(err, errlen, "%s: input: stop: expected a value different from value (%.17g)",
                 label, L->input.value);
        return SX_ERR_INPUT;
    }
    if (L->drive.mode == SX_DRIVE_MOTION && L->input.rate != 0.0) {
        snprintf(err, errlen, "%s: input: rate: expected 0 with [drive] mode = motion (the "
                 "profile starts at rest)", label);
        return SX_ERR_INPUT;
    }
    if (L->drive.mode == SX_DRIVE_MOTION && L->drive.site == SX_DRIVE_SITE_NONE) {
        snprintf(err, errlen, "%s: drive: mode = motion needs a drive site (at, joint or body) "
                 "for the inverse dynamics' force", label);
        return SX_ERR_INPUT;
    }
    return SX_OK;
}

/* The run's state buffers (anchor, work, wrench in *buf; the bridge nodes in *nodes)
 * and its mode flags. */
static sx_status run_setup(run *R, double **buf, double **nodes, char *err, size_t errlen)
{
    const sx_linkage *L = R->L;
    const int n = R->model.n;
    *buf = calloc((size_t)(6 * n + 3 * n + 1 + n), sizeof **buf);
    *nodes = *buf ? calloc((size_t)(3 * BRIDGE_NODES * n + 1), sizeof **nodes) : NULL;
    if (*nodes == NULL) {
        free(*buf);
        *buf = NULL;
        snprintf(err, errlen, "out of memory");
        return SX_ERR_NOMEM;
    }
    double *b = *buf;
    R->anchor.q = b, R->anchor.J = b + n, R->anchor.H = b + 2 * n;
    R->work.q = b + 3 * n, R->work.J = b + 4 * n, R->work.H = b + 5 * n;
    R->wrench = b + 6 * n;
    R->H_prev = b + 9 * n + 1;
    for (int i = 0; i < BRIDGE_NODES; i++) {
        R->node[i].q = *nodes + (size_t)(3 * i) * (size_t)n;
        R->node[i].J = R->node[i].q + n;
        R->node[i].H = R->node[i].q + 2 * n;
    }
    R->motion = L->drive.mode == SX_DRIVE_MOTION;
    R->table = L->drive.mode == SX_DRIVE_TABLE && L->drive.site != SX_DRIVE_SITE_NONE;
    for (int k = 0; k < L->load_count; k++)
        R->has_damping |=
            (L->loads[k].type == SX_LOAD_TORSION || L->loads[k].type == SX_LOAD_SPRING) &&
            L->loads[k].damping > 0.0;
    R->t_end = R->motion ? fmin(L->drive.motion_time, L->t_end) : L->t_end;
    return SX_OK;
}

/* At the assembled start: a positive generalized mass, a drive lever for motion mode,
 * and the rows up to t_end (*rows_d) within ROW_VALUES_MAX. */
static sx_status check_start(run *R, double *rows_d, char *err, size_t errlen)
{
    const sx_linkage *L = R->L;
    lk_eom_terms e0;
    lk_eom_eval(&R->model, &R->anchor, L->input.rate, 0.0, 0.0, &e0);
    if (!(e0.mass > 0.0)) {
        snprintf(err, errlen, "%s: the generalized mass of the input is %g at t = 0: every body "
                 "that moves with the input is massless; expected a mass or inertia > 0",
                 linkage_label(L), e0.mass);
        return SX_ERR_INPUT;
    }
    if (R->motion && !(fabs(e0.lever) > 0.0)) {
        snprintf(err, errlen, "%s: drive: the drive site does not move with the input (lever 0 "
                 "at t = 0): mode = motion cannot find its force", linkage_label(L));
        return SX_ERR_INPUT;
    }
    const size_t row_values = 4 + (size_t)L->body_count * SX_LB_FIELDS +
                              (size_t)L->point_count * SX_HINGE_FIELDS +
                              (size_t)L->joint_count * SX_LJ_FIELDS + 3;
    *rows_d = ceil(R->t_end / L->sample_interval) + 2.0;
    if (*rows_d * (double)row_values > ROW_VALUES_MAX) {
        snprintf(err, errlen,
                 "%s: run: sample_interval: %.3g samples up to t_end of %zu values "
                 "each exceed the %.0f values kept in memory; raise sample_interval or lower "
                 "t_end",
                 linkage_label(L), *rows_d, row_values, ROW_VALUES_MAX);
        return SX_ERR_INPUT;
    }
    return SX_OK;
}

/* The GSL rk8pd stepper with the y-error control at `tolerance`, its stop and the
 * drive table's breakpoints. */
static sx_status stepper_init(stepper *s, run *R, double tolerance, char *err, size_t errlen)
{
    const sx_linkage *L = R->L;
    const size_t dim = R->table || R->has_damping ? Y_DIM : 2;
    s->R = R;
    s->sys = (gsl_odeiv2_system){rhs, NULL, dim, R};
    s->stop = L->input.stop;
    s->side = L->input.value > L->input.stop ? 1.0 : -1.0;
    if (L->drive.mode == SX_DRIVE_TABLE)
        s->break_count = sx_drive_breakpoints(R->model.drive_case, &s->breaks);
    s->step = gsl_odeiv2_step_alloc(gsl_odeiv2_step_rk8pd, dim);
    s->control = gsl_odeiv2_control_y_new(tolerance, tolerance);
    s->evolve = gsl_odeiv2_evolve_alloc(dim);
    if (!s->step || !s->control || !s->evolve) {
        snprintf(err, errlen, "out of memory");
        return SX_ERR_NOMEM;
    }
    s->h = fmin(L->sample_interval, 1e-4);
    return SX_OK;
}

/* Every sample from t = 0 to the stop (t_end, the input's stop or the motion's end),
 * each recorded; the stop reason in stats. */
static sx_status sample_run(run *R, stepper *s, recorder *rec, int progress,
                            sx_linkage_stats *stats, char *err, size_t errlen)
{
    const sx_linkage *L = R->L;
    const sx_linkage_result *res = rec->out;
    double t = 0.0, y[Y_DIM] = {L->input.value, L->input.rate, 0.0, 0.0};
    double accel = 0.0;
    if (R->motion)
        sx_motion_eval(R->model.drive_case, 0.0, &y[Y_S], &y[Y_RATE], &accel);
    sx_status st = record_row(rec, t, y, accel, err, errlen);
    int stopped = 0;
    double next_progress = 0.1;
    for (long k = 1; st == SX_OK && !stopped; k++) {
        if (sx_interrupted()) {
            snprintf(err, errlen, "interrupted by signal %d at t = %.9g s", sx_interrupted(), t);
            st = SX_ERR_INTERRUPTED;
            break;
        }
        double t_target = sx_sample_time(R->model.drive_case, k);
        const int last = t_target >= R->t_end;
        if (last)
            t_target = R->t_end;
        if (R->motion) {
            st = advance_motion(R, t_target, &t, y, &accel, err, errlen);
            stopped = last && R->t_end == L->drive.motion_time;
        } else {
            st = advance(s, t_target, &t, y, &stopped, err, errlen);
        }
        if (st != SX_OK)
            break;
        if (stopped) {
            stats->stop_reason = R->motion ? SX_STOP_MOTION_TIME : SX_STOP_THETA;
        } else {
            t = t_target;
            if (last) {
                stats->stop_reason = SX_STOP_T_END;
                stopped = 1;
            }
        }
        st = record_row(rec, t, y, accel, err, errlen);
        if (progress && t >= next_progress * R->t_end) {
            fprintf(stderr, "linkage: t = %.6g s of %.6g (%.0f%%), %zu rows\n", t, R->t_end,
                    100.0 * t / R->t_end, res->rows);
            next_progress += 0.1;
        }
    }
    return st;
}

/* The run's statistics and its energy balance: a residual beyond the alarm fails,
 * naming the first row beyond it and the Jacobian's rank there. */
static sx_status energy_verdict(run *R, const stepper *s, const recorder *rec, double tolerance,
                                sx_linkage_stats *stats, char *err, size_t errlen)
{
    const sx_linkage *L = R->L;
    const sx_linkage_result *res = rec->out;
    const int n = R->model.n;
    stats->t_stop = res->t[res->rows - 1];
    stats->steps = R->motion ? 0 : s->steps_before + (long)s->evolve->count;
    stats->rejected = R->motion ? 0 : s->failed_before + (long)s->evolve->failed_steps;
    double drift = 0.0;
    for (size_t k = 0; k < res->rows; k++)
        drift = fmax(drift, fabs(res->energy[k]));
    stats->energy_scale = fmax(rec->kinetic_max, rec->work_max);
    stats->energy_residual = stats->energy_scale > 0.0 ? drift / stats->energy_scale : drift;
    const double alarm = fmax(ENERGY_ALARM, 1e3 * tolerance);
    if (stats->energy_residual > alarm) {
        size_t k = 0;
        while (k + 1 < res->rows && !(fabs(res->energy[k]) > alarm * stats->energy_scale))
            k++;
        int rank_phi = -1, rank_a = -1;
        memcpy(R->work.q, R->anchor.q, (size_t)n * sizeof(double));
        lk_rows_eval(&R->model, R->work.q, NULL, res->input[3 * k]);
        lk_ranks(&R->model, &rank_phi, &rank_a);
        snprintf(err, errlen,
                 "%s: the energy balance broke: residual %.3g of the energy scale %.3g J "
                 "(at most %.3g holds a solution), first beyond it at t = %.17g s, input = "
                 "%.17g; near a singular configuration (a dead point: the Jacobian [Phi_q; "
                 "e_in] at the end has rank %d of %d, singular value ratio %.3g) or a "
                 "tolerance too loose",
                 linkage_label(L), stats->energy_residual, stats->energy_scale, alarm, res->t[k],
                 res->input[3 * k], rank_a, n, R->model.condition);
        return SX_ERR_SINGULAR;
    }
    return SX_OK;
}

sx_status sx_linkage_solve(const sx_linkage *L, const sx_linkage_options *opt,
                           sx_linkage_result **out, sx_linkage_stats *stats, char *err,
                           size_t errlen)
{
    const double wall0 = seconds_now();
    memset(stats, 0, sizeof *stats);
    *out = NULL;
    gsl_set_error_handler_off();
    sx_status st = sx_linkage_check(L, err, errlen);
    if (st == SX_OK)
        st = check_run(L, err, errlen);
    if (st != SX_OK)
        return st;
    sx_linkage_options o = opt ? *opt : sx_linkage_options_default();
    const double tolerance = isfinite(o.tolerance) ? o.tolerance : L->tolerance;
    stats->tolerance = tolerance;
    run R;
    memset(&R, 0, sizeof R);
    R.L = L;
    st = lk_model_init(&R.model, L, err, errlen);
    if (st != SX_OK)
        return st;
    double *buf = NULL, *nodes = NULL;
    st = run_setup(&R, &buf, &nodes, err, errlen);
    if (st != SX_OK) {
        lk_model_free(&R.model);
        return st;
    }
    stepper s;
    memset(&s, 0, sizeof s);
    sx_linkage_result *res = NULL;
    double rows_d = 0.0;
    st = assemble(&R, stats, err, errlen);
    if (st == SX_OK)
        st = check_start(&R, &rows_d, err, errlen);
    if (st != SX_OK)
        goto done;
    res = o.last_kinematics ? sx_linkage_result_create_last(L, (size_t)rows_d)
                            : sx_linkage_result_create(L, (size_t)rows_d);
    if (res == NULL) {
        snprintf(err, errlen, "out of memory for %.0f rows", rows_d);
        st = SX_ERR_NOMEM;
        goto done;
    }
    st = stepper_init(&s, &R, tolerance, err, errlen);
    if (st != SX_OK)
        goto done;
    recorder rec = {
        &R,    res, &o,
        stats, 0.0, 0.0,
        0.0,   0.0, L->drive.mode == SX_DRIVE_FORCE ? lk_drive_magnitude(&R.model, 0.0) : 0.0};
    st = sample_run(&R, &s, &rec, o.progress, stats, err, errlen);
    if (st == SX_OK)
        st = energy_verdict(&R, &s, &rec, tolerance, stats, err, errlen);
done:
    stats->evaluations = R.evaluations;
    stats->newton_iterations = R.newton_iterations;
    if (s.evolve) gsl_odeiv2_evolve_free(s.evolve);
    if (s.control) gsl_odeiv2_control_free(s.control);
    if (s.step) gsl_odeiv2_step_free(s.step);
    free(buf);
    free(nodes);
    lk_model_free(&R.model);
    if (st != SX_OK) {
        sx_linkage_result_destroy(res);
        res = NULL;
    }
    *out = res;
    stats->wall_seconds = seconds_now() - wall0;
    return st;
}
