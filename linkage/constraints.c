/* constraints.c -- the constraint equations Phi(q) = 0 of the joints and the input row,
 * their Jacobian Phi_q and the convective terms gamma = (Phi_q q')_q q' (the paper's
 * loop equations, eqs. 11-23, written for any planar joint in absolute coordinates).
 *
 * A point p of body b at local u is at r = r_b + R(phi_b) u = r_b + v; dr/dphi = k x v,
 * d2r/dphi2 = -v. A revolute joint: r_p0 - r_p1 = 0. A prismatic joint: c . d = 0 with
 * d = r_p0 - r_p1 and c = R(phi_1) perp(axis) the line's normal (and phi_0 - phi_1 =
 * angle with keep_angle). A fixed joint: r_p0 - r_p1 = 0, phi_0 - phi_1 = angle. */
#include "linkage_internal.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

void lk_body_pose(const lk_model *M, const double *q, int b, double pose[3])
{
    (void)M;
    if (b == SX_LINK_GROUND) {
        pose[0] = pose[1] = pose[2] = 0.0;
        return;
    }
    const double *p = q + 3 * (b - 1);
    pose[0] = p[0];
    pose[1] = p[1];
    pose[2] = p[2];
}

/* Body b's velocity (vx, vy, omega) in qd (the ground: 0). */
static void body_rate(const double *qd, int b, double out[3])
{
    if (b == SX_LINK_GROUND || qd == NULL) {
        out[0] = out[1] = out[2] = 0.0;
        return;
    }
    memcpy(out, qd + 3 * (b - 1), 3 * sizeof(double));
}

void lk_point_motion(const lk_model *M, const double *q, const double *qd, const double *qdd,
                     int p, double v_out[2], double a_out[2])
{
    double r[2], v[2], rate[3], acc[3];
    lk_point_world(M, q, p, r, v);
    const int b = M->L->points[p].body;
    body_rate(qd, b, rate);
    v_out[0] = rate[0] - v[1] * rate[2];
    v_out[1] = rate[1] + v[0] * rate[2];
    if (a_out != NULL) {
        body_rate(qdd, b, acc);
        a_out[0] = acc[0] - v[1] * acc[2] - v[0] * rate[2] * rate[2];
        a_out[1] = acc[1] + v[0] * acc[2] - v[1] * rate[2] * rate[2];
    }
}

/* The row's bodies, zero coefficients and gamma (the kept offsets are the row kind's to
 * set: not cleared, a memset of the whole row per row and state was measurable). */
static void row_clear(lk_row *r, int b0, int b1)
{
    r->body[0] = b0;
    r->body[1] = b1;
    for (int b = 0; b < 2; b++)
        r->c[b][0] = r->c[b][1] = r->c[b][2] = 0.0;
    r->value = r->gamma = 0.0;
}

/* Rows of r_p0 - r_p1 (x, y). */
static void coincidence_rows(const lk_model *M, const double *q, const double *qd, int p0,
                             int p1, lk_row *rx, lk_row *ry)
{
    const int b0 = M->L->points[p0].body, b1 = M->L->points[p1].body;
    double r0[2], v0[2], r1[2], v1[2], w0[3], w1[3];
    lk_point_world(M, q, p0, r0, v0);
    lk_point_world(M, q, p1, r1, v1);
    body_rate(qd, b0, w0);
    body_rate(qd, b1, w1);
    row_clear(rx, b0, b1);
    row_clear(ry, b0, b1);
    rx->value = r0[0] - r1[0];
    ry->value = r0[1] - r1[1];
    memcpy(rx->v[0], v0, sizeof v0), memcpy(rx->v[1], v1, sizeof v1);
    rx->c[0][0] = 1.0, rx->c[0][2] = -v0[1];
    rx->c[1][0] = -1.0, rx->c[1][2] = v1[1];
    ry->c[0][1] = 1.0, ry->c[0][2] = v0[0];
    ry->c[1][1] = -1.0, ry->c[1][2] = -v1[0];
    /* gamma: the centripetal terms -v0 w0^2 + v1 w1^2 */
    rx->gamma = -v0[0] * w0[2] * w0[2] + v1[0] * w1[2] * w1[2];
    ry->gamma = -v0[1] * w0[2] * w0[2] + v1[1] * w1[2] * w1[2];
}

/* The row of c . d, c = R(phi_1) c_local, d = r_p0 - r_p1 (a prismatic joint's line
 * equation with c the normal; a slide input with c the axis), minus s. */
static void projection_row(const lk_model *M, const double *q, const double *qd, int p0, int p1,
                           const double c_local[2], double s, lk_row *row)
{
    const int b0 = M->L->points[p0].body, b1 = M->L->points[p1].body;
    double r0[2], v0[2], r1[2], v1[2], w0[3], w1[3];
    lk_point_world(M, q, p0, r0, v0);
    lk_point_world(M, q, p1, r1, v1);
    body_rate(qd, b0, w0);
    body_rate(qd, b1, w1);
    double cs, sn;
    lk_rotation(M, q, b1, &cs, &sn);
    const double c[2] = {cs * c_local[0] - sn * c_local[1], sn * c_local[0] + cs * c_local[1]};
    const double kc[2] = {-c[1], c[0]}; /* k x c = dc/dphi_1 */
    const double d[2] = {r0[0] - r1[0], r0[1] - r1[1]};
    row_clear(row, b0, b1);
    memcpy(row->v[0], v0, sizeof v0), memcpy(row->v[1], v1, sizeof v1);
    memcpy(row->dir, c, sizeof c), memcpy(row->d, d, sizeof d);
    row->value = c[0] * d[0] + c[1] * d[1] - s;
    row->c[0][0] = c[0];
    row->c[0][1] = c[1];
    row->c[0][2] = c[0] * -v0[1] + c[1] * v0[0];                   /* c . (k x v0) */
    row->c[1][0] = -c[0];
    row->c[1][1] = -c[1];
    row->c[1][2] = kc[0] * d[0] + kc[1] * d[1] - (c[0] * -v1[1] + c[1] * v1[0]);
    /* gamma = c'' . d + 2 c' . d' + c . d'' without the second derivatives of q */
    const double dd[2] = {(w0[0] - v0[1] * w0[2]) - (w1[0] - v1[1] * w1[2]),
                          (w0[1] + v0[0] * w0[2]) - (w1[1] + v1[0] * w1[2])};
    const double wa = w0[2] * w0[2], wb = w1[2] * w1[2];
    row->gamma = -(c[0] * d[0] + c[1] * d[1]) * wb +
                 2.0 * w1[2] * (kc[0] * dd[0] + kc[1] * dd[1]) +
                 c[0] * (-v0[0] * wa + v1[0] * wb) + c[1] * (-v0[1] * wa + v1[1] * wb);
}

/* phi_b0 - phi_b1 - held = 0 (linear, gamma 0). */
static void angle_row(const double *q, int b0, int b1, double held, lk_row *row)
{
    row_clear(row, b0, b1);
    const double phi0 = b0 == SX_LINK_GROUND ? 0.0 : q[3 * (b0 - 1) + 2];
    const double phi1 = b1 == SX_LINK_GROUND ? 0.0 : q[3 * (b1 - 1) + 2];
    row->value = phi0 - phi1 - held;
    row->c[0][2] = 1.0;
    row->c[1][2] = -1.0;
}

void lk_rows_eval(lk_model *M, const double *q, const double *qdot, double s)
{
    const sx_linkage *L = M->L;
    M->solver.factored = 0; /* new coefficients: the factorization no longer is A's */
    for (int k = 0; k < L->joint_count; k++) {
        const sx_link_joint *j = &L->joints[k];
        lk_row *row = &M->rows[M->joint_row[k]];
        switch (j->type) {
        case SX_LINK_REVOLUTE:
            coincidence_rows(M, q, qdot, j->point[0], j->point[1], &row[0], &row[1]);
            break;
        case SX_LINK_PRISMATIC: {
            const double normal[2] = {-j->axis[1], j->axis[0]};
            projection_row(M, q, qdot, j->point[0], j->point[1], normal, 0.0, &row[0]);
            if (j->keep_angle)
                angle_row(q, j->body[0], j->body[1], M->angle0[k], &row[1]);
            break;
        }
        case SX_LINK_FIXED:
            coincidence_rows(M, q, qdot, j->point[0], j->point[1], &row[0], &row[1]);
            angle_row(q, j->body[0], j->body[1], M->angle0[k], &row[2]);
            break;
        }
    }
    lk_row *in = &M->rows[M->m];
    const sx_link_input *input = &L->input;
    if (input->kind == SX_INPUT_BODY_ANGLE) {
        angle_row(q, input->index, SX_LINK_GROUND, s, in);
    } else {
        const sx_link_joint *j = &L->joints[input->index];
        if (input->kind == SX_INPUT_JOINT_ANGLE)
            angle_row(q, j->body[0], j->body[1], s, in);
        else
            projection_row(M, q, qdot, j->point[0], j->point[1], j->axis, s, in);
    }
}

/* gamma of r_p0 - r_p1 (x, y): coincidence_rows' terms alone, from the offsets that
 * lk_rows_eval kept in rx. */
static void coincidence_gamma(const double *qd, lk_row *rx, lk_row *ry)
{
    double w0[3], w1[3];
    body_rate(qd, rx->body[0], w0);
    body_rate(qd, rx->body[1], w1);
    const double *v0 = rx->v[0], *v1 = rx->v[1];
    rx->gamma = -v0[0] * w0[2] * w0[2] + v1[0] * w1[2] * w1[2];
    ry->gamma = -v0[1] * w0[2] * w0[2] + v1[1] * w1[2] * w1[2];
}

/* gamma of projection_row alone (the same expressions from the same kept values: the
 * same bits). */
static void projection_gamma(const double *qd, lk_row *row)
{
    double w0[3], w1[3];
    body_rate(qd, row->body[0], w0);
    body_rate(qd, row->body[1], w1);
    const double *v0 = row->v[0], *v1 = row->v[1], *c = row->dir, *d = row->d;
    const double kc[2] = {-c[1], c[0]};
    const double dd[2] = {(w0[0] - v0[1] * w0[2]) - (w1[0] - v1[1] * w1[2]),
                          (w0[1] + v0[0] * w0[2]) - (w1[1] + v1[0] * w1[2])};
    const double wa = w0[2] * w0[2], wb = w1[2] * w1[2];
    row->gamma = -(c[0] * d[0] + c[1] * d[1]) * wb + 2.0 * w1[2] * (kc[0] * dd[0] + kc[1] * dd[1]) +
                 c[0] * (-v0[0] * wa + v1[0] * wb) + c[1] * (-v0[1] * wa + v1[1] * wb);
}

void lk_rows_gamma(lk_model *M, const double *q, const double *qdot)
{
    (void)q; /* the rows' kept offsets are those of q (lk_rows_eval at q) */
    const sx_linkage *L = M->L;
    for (int k = 0; k < L->joint_count; k++) {
        const sx_link_joint *j = &L->joints[k];
        lk_row *row = &M->rows[M->joint_row[k]];
        switch (j->type) {
        case SX_LINK_REVOLUTE:
        case SX_LINK_FIXED: /* the angle row's gamma stays 0 */
            coincidence_gamma(qdot, &row[0], &row[1]);
            break;
        case SX_LINK_PRISMATIC:
            projection_gamma(qdot, &row[0]);
            break;
        }
    }
    const sx_link_input *input = &L->input;
    if (input->kind != SX_INPUT_BODY_ANGLE && input->kind != SX_INPUT_JOINT_ANGLE)
        projection_gamma(qdot, &M->rows[M->m]);
}

void lk_row_structure(const lk_model *M, int r, int nz[2][3])
{
    enum { X_ROW, Y_ROW, ANGLE_ROW, FULL_ROW } kind = FULL_ROW; /* projection: x, y, phi */
    if (r == M->m) {
        const sx_link_input *input = &M->L->input;
        if (input->kind == SX_INPUT_BODY_ANGLE || input->kind == SX_INPUT_JOINT_ANGLE)
            kind = ANGLE_ROW;
    } else {
        const sx_link_joint *j = &M->L->joints[M->row_joint[r]];
        const int part = M->row_part[r];
        switch (j->type) {
        case SX_LINK_REVOLUTE:
            kind = part == 0 ? X_ROW : Y_ROW;
            break;
        case SX_LINK_FIXED:
            kind = part == 0 ? X_ROW : part == 1 ? Y_ROW : ANGLE_ROW;
            break;
        case SX_LINK_PRISMATIC:
            kind = part == 0 ? FULL_ROW : ANGLE_ROW;
            break;
        }
    }
    for (int b = 0; b < 2; b++) {
        nz[b][0] = kind == X_ROW || kind == FULL_ROW;
        nz[b][1] = kind == Y_ROW || kind == FULL_ROW;
        nz[b][2] = 1;
        if ((kind == X_ROW || kind == Y_ROW) && r < M->m) {
            /* a coincidence row's angle coefficient is -v_y or v_x, v = R(phi) u: zero at
             * every configuration for a point at its body's frame origin (a scissor pole's
             * pivot k_t) */
            const sx_link_point *pt = &M->L->points[M->L->joints[M->row_joint[r]].point[b]];
            nz[b][2] = !(pt->local[0] == 0.0 && pt->local[1] == 0.0);
        }
    }
}

double lk_input_value(const lk_model *M, const double *q)
{
    lk_row row;
    const sx_link_input *input = &M->L->input;
    if (input->kind == SX_INPUT_BODY_ANGLE) {
        angle_row(q, input->index, SX_LINK_GROUND, 0.0, &row);
    } else {
        const sx_link_joint *j = &M->L->joints[input->index];
        if (input->kind == SX_INPUT_JOINT_ANGLE)
            angle_row(q, j->body[0], j->body[1], 0.0, &row);
        else
            projection_row(M, q, NULL, j->point[0], j->point[1], j->axis, 0.0, &row);
    }
    return row.value;
}

/* ---------------------------------------------------------------- the model */

sx_status lk_model_init(lk_model *M, const sx_linkage *L, char *err, size_t errlen)
{
    memset(M, 0, sizeof *M);
    M->L = L;
    M->nb = L->body_count - 1;
    M->n = 3 * M->nb;
    for (int k = 0; k < L->joint_count; k++)
        M->m += sx_link_joint_equations(&L->joints[k]);
    M->row_joint = calloc((size_t)M->m + 1, sizeof *M->row_joint);
    M->row_part = calloc((size_t)M->m + 1, sizeof *M->row_part);
    M->joint_row = calloc((size_t)L->joint_count + 1, sizeof *M->joint_row);
    M->angle0 = calloc((size_t)L->joint_count + 1, sizeof *M->angle0);
    M->rows = calloc((size_t)M->m + 1, sizeof *M->rows);
    M->drive_case = calloc(1, sizeof *M->drive_case);
    M->phi_seen = malloc((size_t)L->body_count * sizeof *M->phi_seen);
    M->cos_phi = malloc((size_t)L->body_count * sizeof *M->cos_phi);
    M->sin_phi = malloc((size_t)L->body_count * sizeof *M->sin_phi);
    M->scratch = calloc((size_t)M->n + 1, sizeof *M->scratch);
    M->work = calloc(3 * (size_t)M->n + 2 * ((size_t)M->m + 1), sizeof *M->work);
    if (!M->row_joint || !M->row_part || !M->joint_row || !M->angle0 || !M->rows ||
        !M->drive_case || !M->phi_seen || !M->cos_phi || !M->sin_phi || !M->scratch || !M->work) {
        lk_model_free(M);
        snprintf(err, errlen, "out of memory");
        return SX_ERR_NOMEM;
    }
    for (int b = 0; b < L->body_count; b++) /* no rotation computed yet */
        M->phi_seen[b] = NAN, M->cos_phi[b] = 1.0, M->sin_phi[b] = 0.0;
    int row = 0;
    for (int k = 0; k < L->joint_count; k++) {
        const sx_link_joint *j = &L->joints[k];
        M->joint_row[k] = row;
        for (int e = 0; e < sx_link_joint_equations(j); e++) {
            M->row_joint[row] = k;
            M->row_part[row] = e;
            row++;
        }
        /* the held relative angle: the joint's own, else that of the initial poses */
        const double phi0 = L->bodies[j->body[0]].pose[2], phi1 = L->bodies[j->body[1]].pose[2];
        M->angle0[k] = isnan(j->angle) ? phi0 - phi1 : j->angle;
    }
    M->row_joint[M->m] = -1;
    double scale = 0.0;
    for (int p = 0; p < L->point_count; p++)
        scale = fmax(scale, hypot(L->points[p].local[0], L->points[p].local[1]));
    for (int b = 1; b < L->body_count; b++)
        scale = fmax(scale, hypot(L->bodies[b].pose[0], L->bodies[b].pose[1]));
    M->length_scale = scale > 0.0 ? scale : 1.0;
    /* the drive law through the case reader's functions (drive.c) */
    sx_status st = sx_linkage_drive_case(L, M->drive_case, err, errlen);
    if (st != SX_OK) {
        lk_model_free(M);
        return st;
    }
    return SX_OK;
}

void lk_model_free(lk_model *M)
{
    lk_solver *s = &M->solver;
    free(s->order);
    free(s->body_pos);
    free(s->lu);
    free(s->ipiv);
    free(s->row_end);
    free(s->fill_src);
    free(s->fill_dst);
    free(s->fill_count);
    free(s->pattern);
    free(s->pattern_ipiv);
    free(s->l_start);
    free(s->l_row);
    free(s->l_off);
    free(s->u_start);
    free(s->u_row);
    free(s->u_off);
    free(s->urow_start);
    free(s->urow_k);
    free(s->piv_start);
    free(s->piv_row);
    free(s->zero_off);
    free(s->fill_end);
    free(s->inv_pivot);
    free(s->col_map);
    free(s->bx);
    gsl_matrix_free(s->dense);
    gsl_matrix_free(s->dense_t);
    gsl_vector_free(s->tau_q);
    gsl_vector_free(s->tau_z);
    gsl_vector_free(s->work);
    gsl_vector_free(s->tau_q_t);
    gsl_vector_free(s->tau_z_t);
    gsl_vector_free(s->work_t);
    gsl_permutation_free(s->perm);
    gsl_permutation_free(s->perm_t);
    gsl_vector_free(s->rhs);
    gsl_vector_free(s->x);
    gsl_vector_free(s->res);
    gsl_vector_free(s->rhs_t);
    gsl_vector_free(s->x_t);
    gsl_vector_free(s->res_t);
    free(M->row_joint);
    free(M->row_part);
    free(M->joint_row);
    free(M->angle0);
    free(M->rows);
    free(M->drive_case);
    free(M->phi_seen);
    free(M->cos_phi);
    free(M->sin_phi);
    free(M->scratch);
    free(M->work);
    memset(M, 0, sizeof *M);
}
