/* analytic.h -- the influence-coefficient (IC) method of Li et al. (2017), done right.
 *
 * Problem: the 1-DOF planar scissor chain of docs/model.md, generalized coordinate
 * theta (angle between the poles of a unit across the opening facing +X).
 *
 * Kinematics (paper eqs. 11-25): every unit t has a frame translated by
 *   T_ot = (t-1) T_o,  T_o = [l cos(theta/2), 0]^T      (eq. 14, with docs/model.md's pitch
 *                                                       l cos(theta/2), not 2l cos(theta)),
 * with R_ot = I (eq. 11). A point M of unit t is r_M = T_ot + r^t_M (eq. 19), its local
 * vector r^t_M built from the unit's pole vectors l u(phi), phi = +-theta/2. First- and
 * second-order influence coefficients J = dr/dtheta, H = d2r/dtheta2 (eqs. 24-25) follow
 * from the derivatives of the pole directions; velocity v = J omega (eq. 22) and
 * acceleration a = J delta + H omega^2 (eq. 23). Pole angles have G = +-1/2, H_phi = 0.
 *
 * Dynamics (eq. 33, virtual work, generalized): M(theta) delta + C(theta) omega^2 = Q(theta)
 *   M = sum_poles (m J_c.J_c + I G^2) + m_K0 J_K0.J_K0      (generalized inertia)
 *   C = sum_poles (m J_c.H_c + I G H_phi) + m_K0 J_K0.H_K0   (velocity term, C = M'/2)
 *   Q = F J_i11,y + P_i.J_iN2 + P_j.J_jN2                    (generalized force)
 * The paper's printed eq. 35 (long and short forms) is available as a method for the
 * audit; kinematics and forces are then computed from its delta.
 *
 * Constraint forces (eqs. 36-38, recursive D'Alembert dynamic-static method): from the
 * free end (tip loads) to unit 1, each unit's two poles in Newton-Euler form with the
 * inertia force -m a_c and torque -I alpha (eqs. 26-27) are solved for the left-hinge and
 * pivot forces; eq. 37 (L^(t-1) = -F^t) hands them to the next unit. Signs: docs/model.md
 * (force on the first-named member by the other). prism_x is the ground's X reaction on K0.
 *
 * Checked against (tests/): central finite differences of positions (ICs), a brute-force
 * kinetic-energy sum (M), the energy balance (work of the loads = kinetic energy), a
 * global Newton-Euler solve of all bodies (forces), statics, RK4's order, golden data.
 */
#ifndef SX_ANALYTIC_H
#define SX_ANALYTIC_H

#include "mechanism.h"

/* Position and its first- and second-order influence coefficients. */
typedef struct sx_ic_vec {
    double r[2]; /* position in the fixed frame, m */
    double J[2]; /* dr/dtheta, first-order IC, m/rad */
    double H[2]; /* d2r/dtheta2, second-order IC, m/rad^2 */
} sx_ic_vec;

/* Angle and its ICs. */
typedef struct sx_ic_angle {
    double phi; /* angle from +X, rad */
    double G;   /* dphi/dtheta */
    double H;   /* d2phi/dtheta2 */
} sx_ic_angle;

/* ICs of every point and pole of the chain at one theta. */
typedef struct sx_ic {
    const sx_case *mech;
    const sx_topology *topo;
    double theta;
    sx_ic_vec *point;   /* [point_count] in hinges.csv order */
    sx_ic_vec *com;     /* [pole_count] centres of mass */
    sx_ic_angle *angle; /* [pole_count] */
    sx_ic_vec pole_a;   /* l u_a: vector of an a-pole, j_t1 -> i_t2 (unit frame) */
    sx_ic_vec pole_b;   /* l u_b: vector of a b-pole, i_t1 -> j_t2 (unit frame) */
    sx_ic_vec pitch;    /* T_o = [l cos(theta/2), 0]: unit-to-unit translation (eq. 14) */
    sx_ic_angle angle_a, angle_b; /* pole-angle ICs of the a- and b-poles */
    int level;          /* what is evaluated at theta: SX_IC_BASIS, _BODIES or _ALL */
    /* Eq. 33 in Gram form, assembled once from the unit-frame structure: every IC is
     * a fixed combination of the three basis ICs (T_o, l u_a, l u_b), so
     * M = sum_kl mass[k][l] J_k.J_l + spin, C = sum_kl mass[k][l] J_k.H_l + spin',
     * Q = F (sum_k k0[k] J_k)_y + P_i.(sum_k tip_i[k] J_k) + P_j.(...). */
    double mass[3][3];  /* sum over bodies of m c_k c_l (with K0) */
    double k0[3], tip_i[3], tip_j[3]; /* coefficients of i_11, i_N2, j_N2 */
    int poles_a, poles_b;             /* pole counts per family (spin terms) */
    /* The same on q = (sin theta/2, cos theta/2): the basis ICs are linear in q (all
     * poles at +-theta/2), so M = spin_M + sum_i trig_inertia[i] q2_i with
     * q2 = (q0^2, q0 q1, q1^2), C likewise, Q = trig_force . q. Read off the Gram form
     * at q = (1,0), (0,1), (1,1) by sx_eom_trig_form when the ICs are created; the
     * case must not change afterwards. */
    double trig_inertia[3], trig_velocity[3], trig_force[2], spin_inertia, spin_velocity;
} sx_ic;

/* Levels of evaluation (sx_ic.level). */
enum { SX_IC_NONE = 0, SX_IC_BASIS = 1, SX_IC_BODIES = 2, SX_IC_ALL = 3 };

sx_ic *sx_ic_create(const sx_case *c, const sx_topology *topo);
void sx_ic_destroy(sx_ic *ic); /* NULL is a no-op */

/* Evaluate every IC at theta (eqs. 11-25). */
void sx_ic_eval(sx_ic *ic, double theta);

/* Evaluate only what the forces need: pole vectors, T_o, centres of mass, pole angles,
 * and the loaded points i_11, i_N2, j_N2. */
void sx_ic_eval_bodies(sx_ic *ic, double theta);

/* The basis ICs (pole vectors, T_o, pole-angle ICs: what the Gram form needs) at a given q = (sin theta/2, cos theta/2), not necessarily of unit
 * length (they are linear in q); the pole angles are those of theta = 2 atan2(q0, q1). */
void sx_ic_eval_basis_trig(sx_ic *ic, double sin_half, double cos_half);

/* The same point as computed from unit `unit`'s frame (a shared hinge belongs to two
 * units): which = 0..4 for j_t1, i_t1, k_t, i_t2, j_t2 of that unit. */
void sx_ic_unit_point(const sx_ic *ic, int unit, int which, sx_ic_vec *out);

/* Equation-of-motion method. */
typedef enum sx_eom_method {
    SX_EOM_IC = 0,          /* eq. 33 assembled from the ICs (correct, general) */
    SX_EOM_PAPER_LONG = 1,  /* eq. 35 as printed, long form */
    SX_EOM_PAPER_SHORT = 2  /* eq. 35 as printed, short form with A, B as printed */
} sx_eom_method;

const char *sx_eom_method_name(sx_eom_method m);
/* Parse "ic", "paper-long", "paper-short"; returns 0 if unknown. */
int sx_eom_method_parse(const char *text, sx_eom_method *out);

/* Terms of eq. 33 at the ICs' current theta. */
typedef struct sx_eom_terms {
    double inertia;  /* M, kg m^2 */
    double velocity; /* C, kg m^2 (per rad) */
    double force;    /* Q, N m */
} sx_eom_terms;

void sx_eom_terms_eval(const sx_ic *ic, sx_eom_terms *terms);

/* The same terms from the Gram form (O(1) in N). Needs only the basis ICs (any
 * evaluation level). */
void sx_eom_terms_eval_gram(const sx_ic *ic, sx_eom_terms *terms);

/* Fill the ICs' trig form (sx_ic.trig_*) from the Gram form; sx_ic_create calls it. */
void sx_eom_trig_form(sx_ic *ic);

/* The terms from the trig form at theta (the solver's right-hand side: one sine and
 * one cosine, O(1) in N); needs no evaluation of the ICs. */
void sx_eom_terms_at(const sx_ic *ic, double theta, sx_eom_terms *terms);

/* Angular acceleration delta at (theta, omega) by the given method. Does not evaluate
 * the ICs (call sx_ic_eval before kinematics and forces). */
double sx_eom_delta(const sx_ic *ic, sx_eom_method method, double theta, double omega);

/* Kinetic energy from the bodies' velocities at the ICs' theta and omega:
 * sum of 1/2 m v_c^2 + 1/2 I phidot^2, plus the slider's 1/2 m_K0 v^2. */
double sx_kinetic_energy(const sx_ic *ic, double omega);

/* Work done by the (constant) slider force and tip loads from the configuration of
 * `from` to that of `to` (both evaluated, at least by sx_ic_eval_bodies). */
double sx_load_work(const sx_ic *from, const sx_ic *to);

/* Hinge kinematics row (x, y, vx, vy, ax, ay for every point) from (theta, omega,
 * delta), eqs. 22-23. ic is evaluated at theta. */
void sx_kinematics_eval(sx_ic *ic, double theta, double omega, double delta, double *hinge_row);

/* Forces: recursive dynamic-static solve (eqs. 36-38). */
typedef struct sx_forces_work sx_forces_work;
sx_forces_work *sx_forces_work_create(const sx_topology *topo);
void sx_forces_work_destroy(sx_forces_work *w); /* NULL is a no-op */

/* Fill force_row ([joint_count][2]) and *prism_x at the ICs' theta with (omega, delta);
 * the ICs must be evaluated at least by sx_ic_eval_bodies.
 * *k0_residual gets the K0 equation's Y residual m_K0 a_y - F - f_y(on K0), N.
 * Returns SX_ERR_SINGULAR when a unit's system is singular (theta within 1e-12 of 0
 * or pi). */
sx_status sx_forces_eval(const sx_ic *ic, sx_forces_work *w, double omega, double delta,
                         double *force_row, double *prism_x, double *k0_residual);

/* The smallest |sin(angle between a unit's poles)| met by sx_forces_eval so far. */
double sx_forces_min_ratio(const sx_forces_work *w);

/* Options of a run. */
typedef struct sx_analytic_options {
    sx_eom_method method;
    sx_integrator integrator;
    double tolerance; /* rk8pd abs and rel tolerance */
    double rk4_step;  /* fixed step of rk4, s */
    int kinematics;   /* compute hinge rows and forces (1) or only the trajectory (0) */
} sx_analytic_options;

/* Options from the case (integrator, tolerance, rk4_step), method ic, kinematics on. */
sx_analytic_options sx_analytic_default_options(const sx_case *c);

typedef enum sx_stop_reason { SX_STOP_THETA = 0, SX_STOP_T_END = 1 } sx_stop_reason;

/* Figures of a run, for summary.json and the tests. */
typedef struct sx_analytic_stats {
    sx_stop_reason stop_reason;
    double t_stop, theta_stop, omega_stop, delta_stop;
    double event_residual;     /* |theta(t_stop) - theta_stop| at the located event, rad */
    long steps, failed_steps;  /* accepted steps, rejected trials */
    long rhs_evals;
    double energy_residual;    /* max |T - T0 - W| / max(|W|, T, (|F|+|P_i|+|P_j|) l) */
    double k0_residual_max;    /* max |K0 equation residual|, N */
    double peak_force;         /* largest |joint force| over the run, N */
    int peak_force_joint;      /* its joint index */
    double peak_force_t;       /* and time */
} sx_analytic_stats;

/* Integrate the case from t = 0 to the theta_stop crossing or t_end and fill `out`
 * (which must be empty) with one row per sample plus the stop instant. */
sx_status sx_analytic_run(const sx_case *c, const sx_topology *topo,
                          const sx_analytic_options *opt, sx_result *out,
                          sx_analytic_stats *stats, char *err, size_t errlen);

#endif /* SX_ANALYTIC_H */
