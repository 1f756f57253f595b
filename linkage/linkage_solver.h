/* linkage_solver.h -- the influence-coefficient (IC) method for any planar linkage of
 * one degree of freedom (mechanism/mechanism_linkage.h): the general solver beside analytic/,
 * which stays the paper's closed form for the scissor chain.
 *
 * Coordinates: the absolute pose q_b = (x_b, y_b, phi_b) of every moving body b, the
 * constraint equations Phi(q) = 0 of its joints and the input q_in = s (one coordinate).
 * - Position analysis: Newton on [Phi(q); q_in(q) - s] = 0 from the previous
 *   configuration (to 1e-14 relative); a singular configuration or a lost branch stops the
 *   run with an event (t, s, the rank).
 * - First-order ICs (the paper's J, eq. 24, generalised): dq/ds, the null space of Phi_q
 *   along the input: [Phi_q; e_in] J = [0; 1]. Second-order ICs (eq. 25): from the
 *   differentiated constraints, [Phi_q; e_in] H = -[(Phi_q J)_q J; 0]: no finite
 *   differences. A point's ICs follow from its body's.
 * - Equation of motion by virtual work (eq. 33, generalised):
 *   M(s) s'' + C(s) s'^2 = Q(s, s', t), M = J^T M_b J, C = J^T M_b H, Q = J^T f(q, q', t),
 *   integrated by GSL's rk8pd with the events (input stop, t_end), restarts at a force
 *   table's kinks and the stop row located as analytic/ does.
 * - Joint reactions: the planar Newton-Euler equations of every body with the
 *   accelerations a = J s'' + H s'^2; where the joints are redundant the reactions are not
 *   unique: the rank and the minimum-norm solution are reported.
 */
#ifndef SX_LINKAGE_SOLVER_H
#define SX_LINKAGE_SOLVER_H

#include "mechanism_linkage.h"
#include "mechanism_linkage_result.h"
#include "mechanism.h"

typedef struct sx_linkage_options {
    double tolerance;   /* NaN: the linkage's */
    int progress;       /* 1: progress lines on stderr for long runs */
    /* A consumer of every row as it is recorded (NULL: none), e.g.
     * sx_linkage_scissor_sink_row; an error from it ends the run with it. With
     * last_kinematics the result keeps the last row's bodies and points only
     * (sx_linkage_result_create_last: the run's memory without them, ~2/3 of it on the
     * paper case), the sink having taken each row's. */
    sx_status (*row_sink)(void *ctx, const sx_linkage_result *r, size_t row, char *err,
                          size_t errlen);
    void *sink_ctx;
    int last_kinematics;
} sx_linkage_options;

/* NaN tolerance, no progress. */
sx_linkage_options sx_linkage_options_default(void);

typedef struct sx_linkage_stats {
    sx_stop_reason stop_reason;  /* theta_stop (the input's stop), t_end, motion_time */
    double t_stop;
    long steps, rejected, evaluations;
    long newton_iterations;
    double max_constraint_residual; /* max |Phi| over the samples, m */
    double energy_residual;         /* max |energy - energy(0)| / the energy scale */
    double energy_scale;            /* J: max(kinetic energy, work of the loads, load scale) */
    int constraint_rank;            /* rank of Phi_q (equations - redundant ones) */
    int redundant;                  /* 1 when the reactions are the minimum-norm solution */
    int degrees_of_freedom;         /* 3 (bodies - 1) - rank: 1 for a valid linkage */
    double wall_seconds;
    double tolerance;               /* rk8pd's tolerance used (options, else the linkage's) */
} sx_linkage_stats;

/* Assemble the linkage at t = 0 (input.value), check that it has one degree of freedom
 * (counts and rank: SX_ERR_INPUT with the numbers otherwise; an initial configuration
 * that cannot be assembled names the loop/joint), run it to its stop and return the
 * samples (one row per sample time, plus the exact stop row). */
sx_status sx_linkage_solve(const sx_linkage *L, const sx_linkage_options *opt,
                           sx_linkage_result **out, sx_linkage_stats *stats, char *err,
                           size_t errlen);

/* Write the general outputs into dir: bodies.csv (t, then BODY_x, BODY_y, BODY_phi, ..._vx,
 * _vy, _omega, _ax, _ay, _alpha per moving body), points.csv (t, POINT@BODY_x ... per point),
 * reactions.csv (t, JOINT_fx, JOINT_fy, JOINT_mz per joint), input.csv (t, s, s_rate,
 * s_accel, drive, input_force, energy) and summary.json. */
sx_status sx_linkage_result_write(const sx_linkage *L, const sx_linkage_result *r,
                                  const sx_linkage_stats *stats, const char *dir, char *err,
                                  size_t errlen);

/* The run's summary.json as sx_linkage_result_write writes it (NULL: out of memory), for
 * a caller that adds to it (a scissor case's run: the case's echo). */
cJSON *sx_linkage_summary_json(const sx_linkage *L, const sx_linkage_result *r,
                               const sx_linkage_stats *stats);

#endif /* SX_LINKAGE_SOLVER_H */
