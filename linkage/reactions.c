/* reactions.c -- every joint's reaction by the planar Newton-Euler equations of every
 * body (paper eqs. 36-38, generalised), with the accelerations from the coefficients
 * (q'' = J s'' + H s'^2): for each body, in the coordinates of its frame origin,
 *   m a_c = F + sum of joint forces,  I alpha + c x m a_c = M_O + sum of joint moments,
 * i.e. Phi_q^T mu = (inertial forces) - (loads). The system has the columns of A^T: the
 * input row's multiplier is what the equation of motion leaves on the input (~0). With
 * redundant joints the reactions are not unique: the minimum-norm mu (its rank in the
 * stats). A row's multiplier is the reaction on the joint's first member: a revolute
 * joint's (fx, fy), a prismatic joint's force along the line's normal (and its moment
 * with keep_angle), a fixed joint's (fx, fy, mz), all at the joint's point[0]. */
#include "linkage_internal.h"

#include <math.h>
#include <stdlib.h>

sx_status lk_reactions(lk_model *M, const lk_state *st, double rate, double accel, double t,
                       double drive, double *reaction, double *residual)
{
    const sx_linkage *L = M->L;
    const int n = M->n;
    double *w = M->work; /* [n], b [n], mu [m + 1]: lk_state_eval's are done with */
    double *b = w + n, *mu = b + n;
    lk_wrenches(M, st, rate, t, drive, w);
    for (int body = 1; body < L->body_count; body++) {
        double Jc[3], Hc[3], rc[2], pose[3];
        lk_com_ic(M, st, body, Jc, Hc);
        lk_com_position(M, st->q, body, rc);
        lk_body_pose(M, st->q, body, pose);
        const double m = L->bodies[body].mass, I = L->bodies[body].inertia;
        const double ax = Jc[0] * accel + Hc[0] * rate * rate;
        const double ay = Jc[1] * accel + Hc[1] * rate * rate;
        const double alpha = Jc[2] * accel + Hc[2] * rate * rate;
        const double cx = rc[0] - pose[0], cy = rc[1] - pose[1];
        double *bb = b + 3 * (body - 1);
        const double *wb = w + 3 * (body - 1);
        bb[0] = m * ax - wb[0];
        bb[1] = m * ay - wb[1];
        bb[2] = I * alpha + m * (cx * ay - cy * ax) - wb[2];
    }
    /* the rows must be those of this state (lk_state_eval leaves them so) */
    sx_status status = lk_solve_transposed(M, b, mu);
    if (status == SX_OK) {
        for (int k = 0; k < L->joint_count; k++) {
            const sx_link_joint *j = &L->joints[k];
            const double *y = mu + M->joint_row[k];
            double *out = reaction + 3 * k;
            switch (j->type) {
            case SX_LINK_REVOLUTE:
                out[0] = y[0], out[1] = y[1], out[2] = 0.0;
                break;
            case SX_LINK_PRISMATIC: {
                const double phi = j->body[1] == SX_LINK_GROUND ? 0.0 : st->q[3 * (j->body[1] - 1) + 2];
                const double nx = -j->axis[1], ny = j->axis[0];
                const double cxw = cos(phi) * nx - sin(phi) * ny, cyw = sin(phi) * nx + cos(phi) * ny;
                out[0] = y[0] * cxw, out[1] = y[0] * cyw, out[2] = j->keep_angle ? y[1] : 0.0;
                break;
            }
            case SX_LINK_FIXED:
                out[0] = y[0], out[1] = y[1], out[2] = y[2];
                break;
            }
        }
        *residual = mu[M->m];
    }
    return status;
}
