/* ic.c -- the influence coefficients of a configuration (the paper's eqs. 24-25 for any
 * linkage): the position q(s) by Newton, J = dq/ds from [Phi_q; e_in] J = [0; 1], H =
 * d2q/ds2 from [Phi_q; e_in] H = -gamma(q, J) -- the differentiated constraints, no finite
 * differences. A point's and a centre of mass's coefficients follow from their body's:
 * J_p = J_r + (k x v) J_phi, H_p = H_r + (k x v) H_phi - v J_phi^2. */
#include "linkage_internal.h"

#include <math.h>
#include <stdlib.h>

sx_status lk_state_eval(lk_model *M, lk_state *st, double s, int *worst_row)
{
    int iterations = 0;
    sx_status status = lk_position(M, st->q, s, &iterations, worst_row);
    st->newton_iterations = iterations;
    if (status != SX_OK)
        return status;
    status = lk_factor(M); /* at the solution */
    if (status != SX_OK)
        return status;
    const int rows = M->m + 1;
    double *b = M->work;
    lk_solve_input(M, st->J);
    lk_rows_gamma(M, st->q, st->J); /* gamma with q' = J (s' = 1); A and its LU stay */
    for (int k = 0; k < rows; k++)
        b[k] = -M->rows[k].gamma;
    lk_solve(M, b, st->H);
    st->s = s;
    return SX_OK;
}

void lk_point_ic(const lk_model *M, const lk_state *st, int p, double Jp[2], double Hp[2])
{
    double r[2], v[2];
    lk_point_world(M, st->q, p, r, v);
    const int b = M->L->points[p].body;
    if (b == SX_LINK_GROUND) {
        Jp[0] = Jp[1] = Hp[0] = Hp[1] = 0.0;
        return;
    }
    const double *J = st->J + 3 * (b - 1), *H = st->H + 3 * (b - 1);
    Jp[0] = J[0] - v[1] * J[2];
    Jp[1] = J[1] + v[0] * J[2];
    Hp[0] = H[0] - v[1] * H[2] - v[0] * J[2] * J[2];
    Hp[1] = H[1] + v[0] * H[2] - v[1] * J[2] * J[2];
}

/* The centre of mass's offset from the frame origin, world axes. */
static void com_offset(const lk_model *M, const double *q, int b, double v[2])
{
    const sx_link_body *body = &M->L->bodies[b];
    double c, s;
    lk_rotation(M, q, b, &c, &s);
    v[0] = c * body->com[0] - s * body->com[1];
    v[1] = s * body->com[0] + c * body->com[1];
}

void lk_com_position(const lk_model *M, const double *q, int b, double rc[2])
{
    double v[2], pose[3];
    com_offset(M, q, b, v);
    lk_body_pose(M, q, b, pose);
    rc[0] = pose[0] + v[0];
    rc[1] = pose[1] + v[1];
}

void lk_com_ic(const lk_model *M, const lk_state *st, int b, double Jc[3], double Hc[3])
{
    if (b == SX_LINK_GROUND) {
        Jc[0] = Jc[1] = Jc[2] = Hc[0] = Hc[1] = Hc[2] = 0.0;
        return;
    }
    double v[2];
    com_offset(M, st->q, b, v);
    const double *J = st->J + 3 * (b - 1), *H = st->H + 3 * (b - 1);
    Jc[0] = J[0] - v[1] * J[2];
    Jc[1] = J[1] + v[0] * J[2];
    Jc[2] = J[2];
    Hc[0] = H[0] - v[1] * H[2] - v[0] * J[2] * J[2];
    Hc[1] = H[1] + v[0] * H[2] - v[1] * J[2] * J[2];
    Hc[2] = H[2];
}
