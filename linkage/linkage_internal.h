/* linkage_internal.h -- shared by the files of linkage/ only: the model (coordinates,
 * constraint rows), the linear solver of the constraint Jacobian, the state's
 * influence coefficients, the loads.
 *
 * Coordinates q: (x, y, phi) of the frame of every moving body b = 1..nb, at columns
 * 3 (b - 1) .. 3 (b - 1) + 2. The ground (body 0) has no columns.
 * Rows: the joints' equations in joint order (revolute x, y; prismatic line (, angle);
 * fixed x, y, angle), then the input's equation q_in(q) - s = 0 as the last row. Every row
 * touches at most two bodies: it is kept as its value, its six coefficients and the
 * convective term gamma (Phi_q q'' = -gamma for the velocities given). */
#ifndef SX_LINKAGE_INTERNAL_H
#define SX_LINKAGE_INTERNAL_H

#include "linkage_solver.h"

#include <gsl/gsl_linalg.h>
#include <gsl/gsl_matrix.h>
#include <gsl/gsl_permutation.h>
#include <gsl/gsl_vector.h>
#include <math.h>

/* One constraint row: value, d value / d q of its two bodies, gamma. */
typedef struct lk_row {
    int body[2];     /* the two bodies (0: the ground, no columns) */
    double c[2][3];  /* coefficients of (x, y, phi) of body[0], body[1] */
    double value;    /* Phi_i(q) (the input row: q_in(q) - s) */
    double gamma;    /* (Phi_q q')_q q' for the velocities given (0 if none) */
    /* kept by lk_rows_eval for lk_rows_gamma at the same q (no second pass over the
     * points): the offsets R(phi) u of the row's two points, and a projection row's
     * direction c = R(phi_1) c_local and separation d = r_p0 - r_p1 */
    double v[2][2], dir[2], d[2];
} lk_row;

/* The linear solver of A = [Phi_q; e_in] (square: banded LU, the rows ordered by the
 * bodies they touch; redundant joints: dense complete orthogonal decomposition, the
 * minimum-norm least-squares solution). */
typedef struct lk_solver {
    int n, rows;        /* columns 3 nb, rows m + 1 */
    int banded;         /* 1: square, banded LU */
    int lb, ub;         /* band widths in the row order */
    int *order;         /* banded: row position k holds constraint row order[k] */
    int input_pos;      /* banded: the input row's position (order[input_pos] = m) */
    int *body_pos;      /* banded: [body_count]: body b's columns are 3 body_pos[b] .. + 2
                         * in the band (reverse Cuthill-McKee, position.c); the ground -1 */
    int width;          /* 2 lb + ub + 1: a row's stored columns i - lb .. i + lb + ub */
    double *lu;         /* n x width, row-wise band storage of the LU (band_lu in position.c) */
    int *ipiv;          /* [n]: the row swapped with row j at step j */
    double *bx;         /* [n]: the right-hand side in row order */
    int *row_end;       /* [n]: the last nonzero column of row i (of U after band_lu) */
    int *fill_src, *fill_dst, *fill_count; /* [6 n], [6 n], [n]: row k's structurally
                         * nonzero coefficients c[fill_src] go to lu[fill_dst] (position.c) */
    int *fill_end;      /* [n]: row_end before the factorization (the rows' own extents) */
    unsigned char *pattern; /* [n x width]: the LU's structural pattern for pattern_ipiv */
    int *pattern_ipiv;  /* [n]: the interchanges that pattern and the lists are for */
    int pattern_valid;
    long patterns;      /* patterns made so far (band_pattern: a change of interchanges) */
    int *l_start, *l_row, *l_off;    /* L's columns: rows and band indices */
    int *u_start, *u_row, *u_off;    /* U's columns above the diagonal */
    int *urow_start, *urow_k;        /* U's rows right of the diagonal: offsets */
    int *piv_start, *piv_row;        /* column j's rows below the diagonal before step j's
                                      * interchange: band_lu's pivot candidates */
    int *zero_off, zero_count;       /* the pattern's entries (band indices): fill_band's */
    int lu_in_pattern;  /* 1: the last band_lu kept the pattern's interchanges, so every
                         * entry of lu outside the pattern is zero */
    double *inv_pivot;  /* [n]: 1 / U_jj */
    int *col_map;       /* [n]: q's coordinate k is the solver's column col_map[k] */
    gsl_matrix *dense;  /* redundant: (m + 1) x n for J, H; n x m (A^T without e_in) */
    gsl_matrix *dense_t;
    gsl_vector *tau_q, *tau_z, *work, *tau_q_t, *tau_z_t, *work_t;
    gsl_permutation *perm, *perm_t;
    size_t rank, rank_t;
    gsl_vector *rhs, *x, *res, *rhs_t, *x_t, *res_t;
    double pivot_ratio; /* banded: min |U_ii| / max |U_ii| of the last factorization */
    long factorizations; /* banded LUs so far (the cost's count: one per state) */
    int factored;       /* 1: lu is the factorization of the current rows (lk_factor; any
                         * lk_rows_eval clears it): A^T solves reuse it */
} lk_solver;

typedef struct lk_model {
    const sx_linkage *L;
    int nb;           /* moving bodies */
    int n;            /* coordinates 3 nb */
    int m;            /* constraint equations (the input's not counted) */
    int *row_joint;   /* [m]: the joint of each row */
    int *row_part;    /* [m]: 0, 1, 2: which equation of its joint */
    int *joint_row;   /* [joint_count]: its first row */
    double *angle0;   /* [joint_count]: held relative angle (prismatic keep_angle, fixed) */
    double length_scale; /* m: the largest point offset, for the Newton tolerance */
    lk_row *rows;     /* [m + 1] */
    lk_solver solver;
    double *phi_seen, *cos_phi, *sin_phi; /* [body_count]: the last angle each body's
                                * rotation was computed for (lk_rotation: one sincos per body
                                * and configuration, not one per point and use) */
    double *scratch;  /* [n + 1]: the wrenches of lk_eom_eval */
    double *work;     /* [3 n + 2 (m + 1)]: right-hand sides of lk_position, lk_state_eval and
                       * lk_reactions (no allocation per state) */
    double condition; /* sigma_min / sigma_max of A at the last lk_ranks */
    int newton_polish; /* 1: lk_position takes at least one Newton step from a guess that
                        * is not exact (the rows written: closed to rounding, not only to
                        * the tolerance that the right-hand side's states need) */
    /* the drive law's shim: the case reader's table and profile functions (drive.c) */
    sx_case *drive_case;
} lk_model;

/* The state of one configuration: q, J = dq/ds, H = d2q/ds2 (paper eqs. 24-25). */
typedef struct lk_state {
    double s;
    double *q, *J, *H; /* [n] each */
    int newton_iterations;
} lk_state;

/* ---------------------------------------------------------------- constraints.c */
sx_status lk_model_init(lk_model *M, const sx_linkage *L, char *err, size_t errlen);
void lk_model_free(lk_model *M);
/* cos and sin of body b's angle in q (the ground: 1, 0), remembered for the next call
 * (inline: called for every point of every row, load and centre of mass). */
static inline void lk_rotation(const lk_model *M, const double *q, int b, double *c, double *s)
{
    if (b == SX_LINK_GROUND) {
        *c = 1.0, *s = 0.0;
        return;
    }
    const double phi = q[3 * (b - 1) + 2];
    if (phi != M->phi_seen[b]) { /* (a NaN never matches) */
        M->phi_seen[b] = phi;
        M->cos_phi[b] = cos(phi);
        M->sin_phi[b] = sin(phi);
    }
    *c = M->cos_phi[b], *s = M->sin_phi[b];
}
/* The pose (x, y, phi) of body b in q (the ground: 0). */
void lk_body_pose(const lk_model *M, const double *q, int b, double pose[3]);
/* A point's world position r and its offset v = R(phi) u from its body's origin. */
static inline void lk_point_world(const lk_model *M, const double *q, int p, double r[2],
                                  double v[2])
{
    const sx_link_point *pt = &M->L->points[p];
    const int b = pt->body;
    double c, s;
    lk_rotation(M, q, b, &c, &s);
    v[0] = c * pt->local[0] - s * pt->local[1];
    v[1] = s * pt->local[0] + c * pt->local[1];
    const double x = b == SX_LINK_GROUND ? 0.0 : q[3 * (b - 1)];
    const double y = b == SX_LINK_GROUND ? 0.0 : q[3 * (b - 1) + 1];
    r[0] = x + v[0];
    r[1] = y + v[1];
}
/* Every row at q for input value s: values and coefficients, and gamma when qdot is
 * given (NULL: gamma = 0). */
void lk_rows_eval(lk_model *M, const double *q, const double *qdot, double s);
/* Only the rows' gamma for qdot at q, after lk_rows_eval at the same q (values and
 * coefficients, and so the factorization of A, stay): the same bits as lk_rows_eval with
 * qdot. */
void lk_rows_gamma(lk_model *M, const double *q, const double *qdot);
/* Which of row r's six coefficients can be nonzero (by the row's kind: a coincidence
 * row's x row has no y coefficients, an angle row only the angles', a coincidence row
 * no angle coefficient for a point at its body's frame origin): nz[body][x, y, phi]. */
void lk_row_structure(const lk_model *M, int r, int nz[2][3]);
/* The input coordinate q_in(q) (joint angle, slide or body angle). */
double lk_input_value(const lk_model *M, const double *q);
/* The world velocity (and, with qdd, the acceleration) of a point for q', q''. */
void lk_point_motion(const lk_model *M, const double *q, const double *qd, const double *qdd,
                     int p, double v_out[2], double a_out[2]);

/* ---------------------------------------------------------------- position.c */
/* Factor A = [Phi_q; e_in] of the current rows. SX_ERR_SINGULAR when it is rank deficient
 * (the rank in M->solver.rank). */
sx_status lk_factor(lk_model *M);
/* Solve A x = b (b: m + 1 values in row order, x: n values). */
void lk_solve(lk_model *M, const double *b, double *x);
/* J's system: A x = e_in, the input row's unit vector (the forward pass from its row). */
void lk_solve_input(lk_model *M, double *x);
/* Factor A^T and solve A^T y = b (b: n, y: m + 1); redundant: the minimum-norm
 * solution of Phi_q^T y = b (y's last value 0) with its rank in M->solver.rank_t. */
sx_status lk_solve_transposed(lk_model *M, const double *b, double *y);
/* Rank of Phi_q (the joints' rows only) and of A at the current rows, by a dense
 * rank-revealing decomposition (for checks and messages; not per step). */
void lk_ranks(lk_model *M, int *rank_phi, int *rank_a);
/* Newton on [Phi(q); q_in(q) - s] = 0 from q (in place), to 1e-14 of the length scale.
 * SX_ERR_SINGULAR (a singular A) or SX_ERR_NUMERIC (no convergence); the worst row in
 * *worst_row. */
sx_status lk_position(lk_model *M, double *q, double s, int *iterations, int *worst_row);

/* ---------------------------------------------------------------- ic.c */
/* The state at s from a guess q (in place in st->q): position, J, H. */
sx_status lk_state_eval(lk_model *M, lk_state *st, double s, int *worst_row);
/* A point's first- and second-order coefficients from its body's (J_p, H_p: 2 each). */
void lk_point_ic(const lk_model *M, const lk_state *st, int p, double Jp[2], double Hp[2]);
/* The same for a body's centre of mass and angle (3 each). */
void lk_com_ic(const lk_model *M, const lk_state *st, int b, double Jc[3], double Hc[3]);
void lk_com_position(const lk_model *M, const double *q, int b, double rc[2]);

/* ---------------------------------------------------------------- eom.c */
/* The external wrenches (x, y forces and the moment about the body frame's origin) of
 * every load at q, q' = J s', t, the drive at `drive` (N or N m); [n] values. */
void lk_wrenches(const lk_model *M, const lk_state *st, double rate, double t, double drive,
                 double *w);
/* D = d(drive coordinate)/ds: the drive's generalized force per unit magnitude. */
double lk_drive_lever(const lk_model *M, const lk_state *st);
/* The drive's magnitude at t (force, table modes; NaN in motion mode). */
double lk_drive_magnitude(const lk_model *M, double t);
typedef struct lk_eom_terms {
    double mass, convective, force; /* M, C, Q of M s'' + C s'^2 = Q */
    double lever;                   /* the drive's D */
    double damper_loss;             /* rate of the dampers' dissipation, W */
} lk_eom_terms;
void lk_eom_eval(const lk_model *M, const lk_state *st, double rate, double t, double drive,
                 lk_eom_terms *out);
/* Kinetic energy, spring energy, and the potential of the constant loads (-their work
 * from the origin of every coordinate): the drive in force mode included. */
void lk_energy(const lk_model *M, const lk_state *st, double rate, double drive_const,
               double *kinetic, double *spring, double *potential);

/* ---------------------------------------------------------------- reactions.c */
/* Every joint's reaction (joint_count x 3) at the state with s', s''; the input row's
 * multiplier (the generalized force left on the input: ~0) in *residual. */
sx_status lk_reactions(lk_model *M, const lk_state *st, double rate, double accel, double t,
                       double drive, double *reaction, double *residual);

#endif /* SX_LINKAGE_INTERNAL_H */
