/* forces.c -- hinge constraint forces by the recursive D'Alembert dynamic-static
 * method (paper eqs. 36-38), generalized to any N, slider mass and tip loads. */
#include "analytic_ic.h"

#include <assert.h>
#include <math.h>

/* A unit is refused as singular when |sin| of the angle between its two poles, the
 * determinant ratio of the reduced 2x2 system below, falls under this: theta within
 * 1e-12 rad of 0 or pi, where the hinge forces are not determined. */
#define SINGULAR_RATIO 1e-12

/* 2D cross product d x f (moment about the centre of mass). */
static double cross2(const double d[2], const double f[2])
{
    return d[0] * f[1] - d[1] * f[0];
}

/* Arms from each pole's centre of mass (the pivot k_t, where K acts) to its hinges: the
 * units are translated copies of one another (eq. 19, T_ot = (t-1) T_o), so the arms
 * are the same in every unit; taken from unit 1's frame. */
typedef struct unit_arms {
    double a_left[2], a_right[2], b_left[2], b_right[2];
} unit_arms;

static void arms_eval(const sx_ic *ic, unit_arms *arms)
{
    sx_ic_vec pt[5];
    for (int q = 0; q < 5; q++) {
        sx_ic_unit_point(ic, 1, q, &pt[q]);
    }
    const double *centre = pt[SX_UNIT_K].r;
    for (int d = 0; d < 2; d++) {
        arms->a_left[d] = pt[SX_UNIT_J1].r[d] - centre[d];
        arms->a_right[d] = pt[SX_UNIT_I2].r[d] - centre[d];
        arms->b_left[d] = pt[SX_UNIT_I1].r[d] - centre[d];
        arms->b_right[d] = pt[SX_UNIT_J2].r[d] - centre[d];
    }
}

/* One unit's two poles (eq. 36) with the inertia forces qa, qb and torques ta, tb
 * (eqs. 26-27) and the loads right_a, right_b on their right ends. Unknowns: A (on a_t
 * at j_t1), B (on b_t at i_t1), K (on a_t by b_t at k_t, the centre of mass of both
 * poles: no moment about it).
 *   Pole a_t:  A + K = ra,   arm_a_left x A = ma
 *   Pole b_t:  B - K = rb,   arm_b_left x B = mb
 * with ra = -R_a - Q_Fa, ma = -arm_a_right x R_a - Q_Ta (and so for b). Returns 0 when
 * the unit is singular. */
static int solve_unit(const unit_arms *arms, const double qa[2], const double qb[2], double ta,
                      double tb, const double right_a[2], const double right_b[2],
                      double left_a[2], double left_b[2], double pivot[2])
{
    double ra[2], rb[2];
    for (int d = 0; d < 2; d++) {
        ra[d] = -right_a[d] - qa[d];
        rb[d] = -right_b[d] - qb[d];
    }
    const double ma = -cross2(arms->a_right, right_a) - ta;
    const double mb = -cross2(arms->b_right, right_b) - tb;
    /* Eliminate K = ra - A and B = ra + rb - A (the reduction behind eq. 36's J and q):
     * two moment equations u x A = e1, v x A = e2 remain. */
    double v[2], rab[2];
    const double *u = arms->a_left; /* pivot -> j_t1, along a_t */
    for (int d = 0; d < 2; d++) {
        v[d] = -arms->b_left[d]; /* i_t1 -> pivot, along b_t */
        rab[d] = ra[d] + rb[d];
    }
    const double e1 = ma;
    const double e2 = mb - cross2(arms->b_left, rab);
    const double det = cross2(u, v); /* (l/2)^2 sin(angle between the poles) */
    const double ratio =
        fabs(det) / sqrt((u[0] * u[0] + u[1] * u[1]) * (v[0] * v[0] + v[1] * v[1]));
    if (!(ratio > SINGULAR_RATIO)) {
        return 0;
    }
    /* u x A = u0 A1 - u1 A0: Cramer's rule on [[-u1, u0], [-v1, v0]] A = [e1, e2] */
    left_a[0] = (e1 * v[0] - u[0] * e2) / det;
    left_a[1] = (e1 * v[1] - u[1] * e2) / det;
    for (int d = 0; d < 2; d++) {
        pivot[d] = ra[d] - left_a[d];
        left_b[d] = rab[d] - left_a[d];
    }
    return 1;
}

sx_status sx_forces_eval(const sx_ic *ic, double omega, double delta, double drive,
                         double *force_row, double *prism_x, double *k0_residual)
{
    assert(ic->level >= SX_IC_BODIES && "evaluate the ICs (sx_ic_eval) before the forces");
    const sx_case *c = ic->mech;
    const sx_topology *topo = ic->topo;
    const int n = topo->units;
    const double m = c->pole_mass;
    const double inertia = sx_case_pole_inertia(c);
    const double w2 = omega * omega;
    const double *g = c->gravity;
    const double tau = sx_eom_pivot_torque(c, ic->theta, omega); /* on a_t by b_t */
    /* Loads on the right end of the current unit: L^t of eq. 36 (tip loads at t = N). */
    double right_a[2] = {c->tip_force_i[0], c->tip_force_i[1]}; /* on a_t at i_t2 */
    double right_b[2] = {c->tip_force_j[0], c->tip_force_j[1]}; /* on b_t at j_t2 */
    double left_a[2] = {0.0, 0.0}, left_b[2] = {0.0, 0.0};
    unit_arms arms;
    arms_eval(ic, &arms);
    for (int t = n; t >= 1; t--) {
        const int pa = sx_pole_index(t, SX_POLE_A), pb = sx_pole_index(t, SX_POLE_B);
        const sx_ic_vec *ca = &ic->com[pa], *cb = &ic->com[pb];
        /* D'Alembert (eqs. 26-27): Q_F = -m (J delta + H omega^2), Q_T = -J_pole alpha,
         * with the weight m g at the centre and the pivot torque +-tau (the pivot is the
         * centre: a pure torque on each pole). */
        double qa[2], qb[2];
        for (int d = 0; d < 2; d++) {
            qa[d] = -m * (ca->J[d] * delta + ca->H[d] * w2) + m * g[d];
            qb[d] = -m * (cb->J[d] * delta + cb->H[d] * w2) + m * g[d];
        }
        const double ta = -inertia * (ic->angle[pa].G * delta + ic->angle[pa].H * w2) + tau;
        const double tb = -inertia * (ic->angle[pb].G * delta + ic->angle[pb].H * w2) - tau;
        /* pivot k_t: on a_t by b_t */
        if (!solve_unit(&arms, qa, qb, ta, tb, right_a, right_b, left_a, left_b,
                        &force_row[2 * (t - 1)])) {
            return SX_ERR_SINGULAR;
        }
        if (t > 1) {
            /* eq. 37, L^(t-1) = -F^t: unit t-1's right loads are the reactions. */
            const int top = n + (t - 2);              /* joint i_(t-1)2: on a_(t-1) by b_t */
            const int bottom = n + (n - 1) + (t - 2); /* joint j_(t-1)2: on b_(t-1) by a_t */
            for (int d = 0; d < 2; d++) {
                right_a[d] = -left_b[d];
                right_b[d] = -left_a[d];
                force_row[2 * top + d] = right_a[d];
                force_row[2 * bottom + d] = right_b[d];
            }
        }
    }
    /* Unit 1's left hinges: i_11 (on b_1 by K0) and j_11 (on a_1 by the ground). */
    const int j_i11 = 3 * n - 2, j_j11 = 3 * n - 1;
    for (int d = 0; d < 2; d++) {
        force_row[2 * j_i11 + d] = left_b[d];
        force_row[2 * j_j11 + d] = left_a[d];
    }
    /* K0: m_K0 a = F e_y + prism_x e_x + m_K0 g + (force on K0 by b_1 = -left_b). */
    const sx_ic_vec *k0 = &ic->point[sx_point_top(n, 0)];
    const double ax = k0->J[0] * delta + k0->H[0] * w2;
    const double ay = k0->J[1] * delta + k0->H[1] * w2;
    *prism_x = c->slider_mass * (ax - g[0]) + left_b[0];
    *k0_residual = c->slider_mass * (ay - g[1]) - drive + left_b[1];
    return SX_OK;
}
