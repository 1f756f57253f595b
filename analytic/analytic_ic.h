/* analytic_ic.h -- private to analytic/ (and its tests): the influence coefficients
 * (ic.c), the equation of motion built from them (eom.c) and the hinge forces
 * (forces.c). Dependencies run one way: ic <- eom, ic <- forces; the solver and the
 * public evaluator (analytic.h) use all three. Physics and checks: analytic.h.
 */
#ifndef SX_ANALYTIC_IC_H
#define SX_ANALYTIC_IC_H

#include "analytic.h"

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

/* Which point of a unit, in the unit's own frame (origin at j_t1, eq. 19). */
enum { SX_UNIT_J1 = 0, SX_UNIT_I1 = 1, SX_UNIT_K = 2, SX_UNIT_I2 = 3, SX_UNIT_J2 = 4 };

/* The same point as computed from unit `unit`'s frame (a shared hinge belongs to two
 * units): which = SX_UNIT_J1..SX_UNIT_J2 for j_t1, i_t1, k_t, i_t2, j_t2 of that unit. */
void sx_ic_unit_point(const sx_ic *ic, int unit, int which, sx_ic_vec *out);

/* Kinetic energy from the bodies' velocities at the ICs' theta and omega:
 * sum of 1/2 m v_c^2 + 1/2 I phidot^2, plus the slider's 1/2 m_K0 v^2. */
double sx_kinetic_energy(const sx_ic *ic, double omega);

/* Work done by the conservative loads from the configuration of `from` to that of `to`
 * (both evaluated, at least by sx_ic_eval_bodies): the constant slider force (force
 * mode), the tip loads, gravity on the centres and K0, and the pivot springs (minus the
 * change of their energy, over the relative rotations phi_a - phi_b). */
double sx_load_work(const sx_ic *from, const sx_ic *to);

/* Hinge kinematics row (x, y, vx, vy, ax, ay for every point) from (theta, omega,
 * delta), eqs. 22-23. ic is evaluated at theta. */
void sx_kinematics_eval(sx_ic *ic, double theta, double omega, double delta, double *hinge_row);

/* Eq. 33's form for a case, built once from the ICs (eom.c).
 * Gram form: every IC is a fixed combination of the three basis ICs (T_o, l u_a,
 * l u_b), so M = sum_kl mass[k][l] J_k.J_l + spin, C = sum_kl mass[k][l] J_k.H_l + spin',
 * Q = F (sum_k k0[k] J_k)_y + P_i.(sum_k tip_i[k] J_k) + P_j.(...).
 * Trig form: the basis ICs are linear in q = (sin theta/2, cos theta/2) (all poles at
 * +-theta/2), so M = spin_M + sum_i trig_inertia[i] q2_i with q2 = (q0^2, q0 q1, q1^2),
 * C likewise, Q = trig_force . q; read off the Gram form at q = (1,0), (0,1), (1,1).
 * The case must not change afterwards. */
typedef struct sx_eom {
    const sx_case *mech;
    double mass[3][3];                /* sum over bodies of m c_k c_l (with K0) */
    double k0[3], tip_i[3], tip_j[3]; /* coefficients of i_11, i_N2, j_N2 */
    int poles_a, poles_b;             /* pole counts per family (spin terms) */
    double weight[3];                 /* gravity: sum of m c_k over the bodies (with K0) */
    int pivots;                       /* pivot count N (spring and damper terms) */
    double trig_inertia[3], trig_velocity[3], trig_force[2], spin_inertia, spin_velocity;
    double trig_lever[2];             /* J_i11,y = trig_lever . q */
    double pivot_lever;               /* N (G_a - G_b): IC of the pivots' relative rotation */
} sx_eom;

/* The slider force in Q at t: F(t) of the force and table modes, 0 in motion mode
 * (where Q is Q_rest and F comes from sx_eom_inverse_drive). */
double sx_eom_drive(const sx_case *c, double t);
/* The torque on a_t by b_t at every pivot: -k_p (theta - theta_free) - c_p omega. */
double sx_eom_pivot_torque(const sx_case *c, double theta, double omega);

/* Build the Gram and trig forms from the ICs of the case (ic need not be evaluated). */
void sx_eom_init(sx_eom *e, const sx_ic *ic);

/* Terms of eq. 33 at the ICs' current theta and (t, omega), summed body by body (ic
 * evaluated by sx_ic_eval or sx_ic_eval_bodies). */
void sx_eom_terms_eval(const sx_ic *ic, double t, double omega, sx_eom_terms *terms);

/* The same terms from the Gram form (O(1) in N); needs only the basis ICs of ic. */
void sx_eom_terms_eval_gram(const sx_eom *e, const sx_ic *ic, double t, double omega,
                            sx_eom_terms *terms);

/* The terms from the trig form at (t, theta, omega) (the solver's right-hand side: one
 * sine and one cosine, O(1) in N). */
void sx_eom_terms_at(const sx_eom *e, double t, double theta, double omega,
                     sx_eom_terms *terms);

/* Angular acceleration delta at (t, theta, omega) by the given method. */
double sx_eom_delta(const sx_eom *e, sx_eom_method method, double t, double theta,
                    double omega);

/* Inverse dynamics: the slider force that gives delta at (t, theta, omega),
 * F = (M delta + C omega^2 - Q_rest) / J_i11,y. */
double sx_eom_inverse_drive(const sx_eom *e, double t, double theta, double omega,
                            double delta);

/* Forces: recursive dynamic-static solve (eqs. 36-38). Fill force_row
 * ([joint_count][2]) and *prism_x at the ICs' theta with (omega, delta); the ICs must be
 * evaluated at least by sx_ic_eval_bodies. *k0_residual gets the K0 equation's Y
 * residual m_K0 a_y - F - m_K0 g_y - f_y(on K0), N, with F = drive. Gravity acts on
 * every pole centre and K0, the pivot torques (at theta, omega) on both poles. Returns SX_ERR_SINGULAR when a unit's system
 * is singular (theta within 1e-12 of 0 or pi). */
sx_status sx_forces_eval(const sx_ic *ic, double omega, double delta, double drive,
                         double *force_row, double *prism_x, double *k0_residual);

#endif /* SX_ANALYTIC_IC_H */
