/* linkage_assemble.c -- the configuration and the velocities of a linkage at t = 0 for
 * its ODE world: Newton on the joints' equations and the input's, [Phi(q); q_in(q) - s] = 0,
 * from the given poses, then [Phi_q; e_in] q' = [0; s']. The equations are those of
 * docs/linkage.md (revolute r_p0 - r_p1 = 0; prismatic n . (r_p0 - r_p1) = 0 with n the
 * line's normal, and phi0 - phi1 = angle with keep_angle; fixed both); the Jacobian is
 * analytic. Least squares by GSL's complete orthogonal decomposition, so that redundant
 * joints (rank below the equations) still assemble. */
#include "odesim_linkage_internal.h"

#include <gsl/gsl_linalg.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define NEWTON_MAX 50

/* The pose (x, y, phi) of body b's frame in q (the ground's is 0). */
static void pose_of(const double *q, int b, double p[3])
{
    if (b == SX_LINK_GROUND) {
        p[0] = p[1] = p[2] = 0.0;
    } else {
        memcpy(p, q + 3 * (b - 1), 3 * sizeof *p);
    }
}

/* Point pt's world position and R l (its offset from its body's frame origin). */
static void point_at(const sx_linkage *L, const double *q, int pt, double r[2], double rl[2])
{
    const sx_link_point *P = &L->points[pt];
    double p[3];
    pose_of(q, P->body, p);
    const double c = cos(p[2]), s = sin(p[2]);
    rl[0] = c * P->local[0] - s * P->local[1];
    rl[1] = s * P->local[0] + c * P->local[1];
    r[0] = p[0] + rl[0];
    r[1] = p[1] + rl[1];
}

/* Add sign * d(point)/dq . g to row (g a world vector): the point's Jacobian. */
static void add_point_row(double *row, int body, const double rl[2], const double g[2],
                          double sign)
{
    if (body == SX_LINK_GROUND)
        return;
    double *r = row + 3 * (body - 1);
    r[0] += sign * g[0];
    r[1] += sign * g[1];
    r[2] += sign * (-rl[1] * g[0] + rl[0] * g[1]);
}

static void add_angle_row(double *row, int body, double sign)
{
    if (body != SX_LINK_GROUND)
        row[3 * (body - 1) + 2] += sign;
}

/* The joint's line direction e (world) and normal n = k x e, with body[1]'s angle. */
static void joint_line(const double *q, const sx_link_joint *j, double e[2], double n[2])
{
    double p[3];
    pose_of(q, j->body[1], p);
    const double c = cos(p[2]), s = sin(p[2]);
    e[0] = c * j->axis[0] - s * j->axis[1];
    e[1] = s * j->axis[0] + c * j->axis[1];
    n[0] = -e[1];
    n[1] = e[0];
}

/* Row k of a projection g . (r_p0 - r_p1) where g turns with body[1] (dg/dphi1 = k x g). */
static double projected_row(const sx_linkage *L, const double *q, const sx_link_joint *j,
                            const double g[2], double *row)
{
    double r0[2], rl0[2], r1[2], rl1[2];
    point_at(L, q, j->point[0], r0, rl0);
    point_at(L, q, j->point[1], r1, rl1);
    const double d[2] = {r0[0] - r1[0], r0[1] - r1[1]};
    add_point_row(row, j->body[0], rl0, g, 1.0);
    add_point_row(row, j->body[1], rl1, g, -1.0);
    if (j->body[1] != SX_LINK_GROUND)
        row[3 * (j->body[1] - 1) + 2] += -g[1] * d[0] + g[0] * d[1];
    return g[0] * d[0] + g[1] * d[1];
}

/* The equations' residuals f and Jacobian A (rows m, columns n, row-major) at q; the
 * input's equation last. Returns the number of rows. */
static int equations(const lo_world *w, const double *q, double s, double *f, double *A)
{
    const sx_linkage *L = w->L;
    const int n = w->n;
    int m = 0;
    for (int k = 0; k < L->joint_count; k++) {
        const sx_link_joint *j = &L->joints[k];
        double r0[2], rl0[2], r1[2], rl1[2], e[2], nn[2], p0[3], p1[3];
        point_at(L, q, j->point[0], r0, rl0);
        point_at(L, q, j->point[1], r1, rl1);
        if (j->type != SX_LINK_PRISMATIC) { /* revolute, fixed: r_p0 = r_p1 */
            for (int i = 0; i < 2; i++, m++) {
                double *row = A + (size_t)m * n;
                memset(row, 0, (size_t)n * sizeof *row);
                const double g[2] = {i == 0, i == 1};
                add_point_row(row, j->body[0], rl0, g, 1.0);
                add_point_row(row, j->body[1], rl1, g, -1.0);
                f[m] = r0[i] - r1[i];
            }
        } else {
            double *row = A + (size_t)m * n;
            memset(row, 0, (size_t)n * sizeof *row);
            joint_line(q, j, e, nn);
            f[m++] = projected_row(L, q, j, nn, row);
        }
        if (j->type == SX_LINK_FIXED || (j->type == SX_LINK_PRISMATIC && j->keep_angle)) {
            double *row = A + (size_t)m * n;
            memset(row, 0, (size_t)n * sizeof *row);
            add_angle_row(row, j->body[0], 1.0);
            add_angle_row(row, j->body[1], -1.0);
            pose_of(q, j->body[0], p0);
            pose_of(q, j->body[1], p1);
            f[m++] = p0[2] - p1[2] - w->angle0[k];
        }
    }
    double *row = A + (size_t)m * n;
    memset(row, 0, (size_t)n * sizeof *row);
    const sx_link_input *in = &L->input;
    double p0[3], p1[3];
    if (in->kind == SX_INPUT_BODY_ANGLE) {
        add_angle_row(row, in->index, 1.0);
        pose_of(q, in->index, p0);
        f[m] = p0[2] - s;
    } else {
        const sx_link_joint *j = &L->joints[in->index];
        if (in->kind == SX_INPUT_JOINT_ANGLE) {
            add_angle_row(row, j->body[0], 1.0);
            add_angle_row(row, j->body[1], -1.0);
            pose_of(q, j->body[0], p0);
            pose_of(q, j->body[1], p1);
            f[m] = p0[2] - p1[2] - s;
        } else {
            double e[2], nn[2];
            joint_line(q, j, e, nn);
            f[m] = projected_row(L, q, j, e, row) - s;
        }
    }
    return m + 1;
}

/* Rows of the equations (joints + the input). */
static int equation_count(const sx_linkage *L)
{
    int m = 1;
    for (int k = 0; k < L->joint_count; k++)
        m += sx_link_joint_equations(&L->joints[k]);
    return m;
}

typedef struct lsq {
    gsl_matrix *A;
    gsl_vector *tau_q, *tau_z, *work, *b, *x, *res;
    gsl_permutation *perm;
    size_t rank;
} lsq;

static void lsq_free(lsq *s)
{
    gsl_matrix_free(s->A);
    gsl_vector_free(s->tau_q);
    gsl_vector_free(s->tau_z);
    gsl_vector_free(s->work);
    gsl_vector_free(s->b);
    gsl_vector_free(s->x);
    gsl_vector_free(s->res);
    gsl_permutation_free(s->perm);
}

static int lsq_alloc(lsq *s, int m, int n)
{
    const size_t mn = (size_t)(m < n ? m : n);
    s->A = gsl_matrix_alloc((size_t)m, (size_t)n);
    s->tau_q = gsl_vector_alloc(mn);
    s->tau_z = gsl_vector_alloc(mn);
    s->work = gsl_vector_alloc((size_t)n);
    s->b = gsl_vector_alloc((size_t)m);
    s->x = gsl_vector_alloc((size_t)n);
    s->res = gsl_vector_alloc((size_t)m);
    s->perm = gsl_permutation_alloc((size_t)n);
    return s->A && s->tau_q && s->tau_z && s->work && s->b && s->x && s->res && s->perm;
}

/* Factor A (m x n, row-major) and solve A x = b in the least-squares, minimum-norm sense. */
static void lsq_solve(lsq *s, const double *A, const double *b, double *x)
{
    memcpy(s->A->data, A, s->A->size1 * s->A->size2 * sizeof *A); /* tda = n */
    gsl_linalg_COD_decomp(s->A, s->tau_q, s->tau_z, s->perm, &s->rank, s->work);
    memcpy(s->b->data, b, s->b->size * sizeof *b);
    gsl_linalg_COD_lssolve(s->A, s->tau_q, s->tau_z, s->perm, s->rank, s->b, s->x, s->res);
    memcpy(x, s->x->data, s->x->size * sizeof *x);
}

static double max_abs(const double *v, int n)
{
    double m = 0.0;
    for (int i = 0; i < n; i++)
        m = fmax(m, fabs(v[i]));
    return m;
}

/* Newton from the given poses to 1e-14 of the length scale, then the rates. */
static sx_status newton(lo_world *w, lsq *s, double *f, double *A, int m,
                        sx_odesim_linkage_stats *stats, char *err, size_t errlen)
{
    const sx_linkage *L = w->L;
    const int n = w->n;
    double *dq = calloc((size_t)n, sizeof *dq);
    if (dq == NULL) {
        snprintf(err, errlen, "ode: out of memory");
        return SX_ERR_NOMEM;
    }
    const double tol = 1e-14 * w->length_scale;
    double resid = INFINITY;
    for (int it = 0; it < NEWTON_MAX; it++) {
        equations(w, w->q, L->input.value, f, A);
        resid = max_abs(f, m);
        if (resid <= tol && it > 0)
            break;
        lsq_solve(s, A, f, dq);
        for (int i = 0; i < n; i++)
            w->q[i] -= dq[i];
    }
    equations(w, w->q, L->input.value, f, A);
    resid = max_abs(f, m);
    stats->assembly_residual = resid;
    free(dq);
    if (!(resid <= 1e-10 * w->length_scale)) {
        snprintf(err, errlen,
                 "ode: %s: cannot assemble the initial configuration at input = %.9g: the "
                 "equations stay open by %.3g m after %d Newton iterations from the given poses",
                 L->name[0] ? L->name : L->path, L->input.value, resid, NEWTON_MAX);
        return SX_ERR_INPUT;
    }
    /* the velocities: [Phi_q; e_in] q' = [0; s'] at the assembled configuration */
    memset(f, 0, (size_t)m * sizeof *f);
    f[m - 1] = L->input.rate;
    lsq_solve(s, A, f, w->qdot);
    stats->constraint_rank = (int)s->rank;
    if ((int)s->rank < n) {
        snprintf(err, errlen,
                 "ode: %s: not one degree of freedom at t = 0: %d moving bodies have %d "
                 "coordinates and [Phi_q; e_in] has rank %d (%d equations): the input does not "
                 "determine the pose",
                 L->name[0] ? L->name : L->path, L->body_count - 1, n, (int)s->rank, m);
        return SX_ERR_INPUT;
    }
    return SX_OK;
}

/* The held angles, the length scale, then the configuration and its rates in w->q, w->qdot. */
sx_status lo_assemble(lo_world *w, sx_odesim_linkage_stats *stats, char *err, size_t errlen);
sx_status lo_assemble(lo_world *w, sx_odesim_linkage_stats *stats, char *err, size_t errlen)
{
    const sx_linkage *L = w->L;
    const int n = w->n, m = equation_count(L);
    for (int k = 0; k < L->joint_count; k++) {
        const sx_link_joint *j = &L->joints[k];
        w->angle0[k] = isnan(j->angle) ? L->bodies[j->body[0]].pose[2] - L->bodies[j->body[1]].pose[2]
                                       : j->angle;
    }
    for (int b = 1; b < L->body_count; b++)
        memcpy(w->q + 3 * (b - 1), L->bodies[b].pose, 3 * sizeof(double));
    if (m < n) {
        snprintf(err, errlen,
                 "ode: %s: not one degree of freedom: %d moving bodies have %d coordinates and "
                 "the joints give %d equations; expected 1 degree of freedom",
                 L->name[0] ? L->name : L->path, L->body_count - 1, n, m - 1);
        return SX_ERR_INPUT;
    }
    lsq s = {0};
    double *f = calloc((size_t)m, sizeof *f), *A = calloc((size_t)m * (size_t)n, sizeof *A);
    sx_status st = SX_OK;
    if (f == NULL || A == NULL || !lsq_alloc(&s, m, n)) {
        snprintf(err, errlen, "ode: out of memory");
        st = SX_ERR_NOMEM;
    }
    if (st == SX_OK)
        st = newton(w, &s, f, A, m, stats, err, errlen);
    lsq_free(&s);
    free(f);
    free(A);
    return st;
}
