/* forces.c -- hinge constraint forces by the recursive D'Alembert dynamic-static
 * method (paper eqs. 36-38), generalized to any N, slider mass and tip loads. */
#include "analytic.h"

#include <gsl/gsl_blas.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_linalg.h>
#include <math.h>
#include <stdlib.h>

/* A unit's system is refused as singular below this Hadamard ratio. It behaves like
 * sin(theta) times a constant of order one: theta within ~1e-12 of 0 or pi. */
#define SINGULAR_RATIO 1e-12

enum { UNIT_J1 = 0, UNIT_I1 = 1, UNIT_K = 2, UNIT_I2 = 3, UNIT_J2 = 4 };

struct sx_forces_work {
    gsl_matrix *a;
    gsl_vector *b, *x;
    gsl_permutation *perm;
};

sx_forces_work *sx_forces_work_create(const sx_topology *topo)
{
    (void)topo;
    sx_forces_work *w = calloc(1, sizeof *w);
    if (w == NULL) {
        return NULL;
    }
    w->a = gsl_matrix_alloc(6, 6);
    w->b = gsl_vector_alloc(6);
    w->x = gsl_vector_alloc(6);
    w->perm = gsl_permutation_alloc(6);
    if (w->a == NULL || w->b == NULL || w->x == NULL || w->perm == NULL) {
        sx_forces_work_destroy(w);
        return NULL;
    }
    return w;
}

void sx_forces_work_destroy(sx_forces_work *w)
{
    if (w == NULL) {
        return;
    }
    if (w->a) gsl_matrix_free(w->a);
    if (w->b) gsl_vector_free(w->b);
    if (w->x) gsl_vector_free(w->x);
    if (w->perm) gsl_permutation_free(w->perm);
    free(w);
}

/* 2D cross product d x f (moment about the centre of mass). */
static double cross2(const double d[2], const double f[2])
{
    return d[0] * f[1] - d[1] * f[0];
}

/* Newton-Euler of one pole with D'Alembert's inertia terms (eqs. 26-27):
 * sum of the hinge forces + Q_F = 0 and their moments about the centre + Q_T = 0.
 * Row layout: rows r, r+1 force (x, y), row r+2 moment. Unknowns x = [A, B, K]
 * (left-bottom, left-top, pivot). coef_* tell how each unknown acts on this pole. */
typedef struct pole_rows {
    int row;
    double arm_left[2];  /* from the centre to the left hinge */
    double arm_pivot[2]; /* from the centre to the pivot */
    double arm_right[2]; /* from the centre to the right hinge */
    int left_unknown;    /* column of the left hinge force (0: A, 2: B) */
    double pivot_sign;   /* +1 on a_t (K), -1 on b_t (-K) */
    double right_force[2];
    double inertia_force[2]; /* Q_F = -m a_c */
    double inertia_torque;   /* Q_T = -I alpha */
} pole_rows;

static void fill_pole(gsl_matrix *a, gsl_vector *b, const pole_rows *p)
{
    for (int d = 0; d < 2; d++) {
        gsl_matrix_set(a, (size_t)(p->row + d), (size_t)(p->left_unknown + d), 1.0);
        gsl_matrix_set(a, (size_t)(p->row + d), (size_t)(4 + d), p->pivot_sign);
        gsl_vector_set(b, (size_t)(p->row + d), -p->right_force[d] - p->inertia_force[d]);
    }
    /* moment: d_left x F_left + s d_pivot x K = -(d_right x R) - Q_T */
    gsl_matrix_set(a, (size_t)(p->row + 2), (size_t)p->left_unknown, -p->arm_left[1]);
    gsl_matrix_set(a, (size_t)(p->row + 2), (size_t)(p->left_unknown + 1), p->arm_left[0]);
    gsl_matrix_set(a, (size_t)(p->row + 2), 4, -p->pivot_sign * p->arm_pivot[1]);
    gsl_matrix_set(a, (size_t)(p->row + 2), 5, p->pivot_sign * p->arm_pivot[0]);
    gsl_vector_set(b, (size_t)(p->row + 2),
                   -cross2(p->arm_right, p->right_force) - p->inertia_torque);
}

sx_status sx_forces_eval(const sx_ic *ic, sx_forces_work *w, double omega, double delta,
                         double *force_row, double *prism_x, double *k0_residual)
{
    const sx_case *c = ic->mech;
    const sx_topology *topo = ic->topo;
    const int n = topo->units;
    const double m = c->pole_mass;
    const double inertia = sx_case_pole_inertia(c);
    const double w2 = omega * omega;
    /* Loads on the right end of the current unit: L^t of eq. 36 (tip loads at t = N). */
    double right_a[2] = {c->tip_force_i[0], c->tip_force_i[1]}; /* on a_t at i_t2 */
    double right_b[2] = {c->tip_force_j[0], c->tip_force_j[1]}; /* on b_t at j_t2 */
    double left_a[2] = {0.0, 0.0}, left_b[2] = {0.0, 0.0};

    for (int t = n; t >= 1; t--) {
        sx_ic_vec pt[5];
        for (int q = 0; q < 5; q++) {
            sx_ic_unit_point(ic, t, q, &pt[q]);
        }
        const int pa = sx_pole_index(t, SX_POLE_A), pb = sx_pole_index(t, SX_POLE_B);
        pole_rows rows[2];
        for (int s = 0; s < 2; s++) {
            const int pole = s == 0 ? pa : pb;
            const sx_ic_vec *com = &ic->com[pole];
            const sx_ic_angle *ang = &ic->angle[pole];
            const int left = s == 0 ? UNIT_J1 : UNIT_I1;
            const int right = s == 0 ? UNIT_I2 : UNIT_J2;
            pole_rows *p = &rows[s];
            p->row = 3 * s;
            p->left_unknown = s == 0 ? 0 : 2;
            p->pivot_sign = s == 0 ? 1.0 : -1.0;
            for (int d = 0; d < 2; d++) {
                p->arm_left[d] = pt[left].r[d] - com->r[d];
                p->arm_pivot[d] = pt[UNIT_K].r[d] - com->r[d];
                p->arm_right[d] = pt[right].r[d] - com->r[d];
                p->right_force[d] = s == 0 ? right_a[d] : right_b[d];
                /* eq. 26 with eq. 23: Q_F = -m (J delta + H omega^2) */
                p->inertia_force[d] = -m * (com->J[d] * delta + com->H[d] * w2);
            }
            /* eq. 27: Q_T = -J_pole (G delta + H_phi omega^2) */
            p->inertia_torque = -inertia * (ang->G * delta + ang->H * w2);
        }
        gsl_matrix_set_zero(w->a);
        fill_pole(w->a, w->b, &rows[0]);
        fill_pole(w->a, w->b, &rows[1]);
        /* Hadamard ratio |det A| / prod ||row_i|| in [0, 1]: a cheap, scale-free
         * singularity test for the unit system (0 at theta = 0 or pi). */
        double row_norms = 1.0;
        for (size_t i = 0; i < 6; i++) {
            gsl_vector_const_view row = gsl_matrix_const_row(w->a, i);
            row_norms *= gsl_blas_dnrm2(&row.vector);
        }
        int signum = 0;
        if (gsl_linalg_LU_decomp(w->a, w->perm, &signum) != GSL_SUCCESS) {
            return SX_ERR_SINGULAR;
        }
        const double ratio = fabs(gsl_linalg_LU_det(w->a, signum)) / row_norms;
        if (!(ratio > SINGULAR_RATIO)) {
            return SX_ERR_SINGULAR;
        }
        if (gsl_linalg_LU_solve(w->a, w->perm, w->b, w->x) != GSL_SUCCESS) {
            return SX_ERR_SINGULAR;
        }
        for (int d = 0; d < 2; d++) {
            left_a[d] = gsl_vector_get(w->x, (size_t)d);     /* on a_t at j_t1 */
            left_b[d] = gsl_vector_get(w->x, (size_t)(2 + d)); /* on b_t at i_t1 */
            force_row[2 * (t - 1) + d] = gsl_vector_get(w->x, (size_t)(4 + d)); /* k_t */
        }
        if (t > 1) {
            /* eq. 37, L^(t-1) = -F^t: unit t-1's right loads are the reactions. */
            const int top = n + (t - 2);          /* joint i_(t-1)2: on a_(t-1) by b_t */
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
    /* K0: m_K0 a = F e_y + prism_x e_x + (force on K0 by b_1 = -left_b). */
    const sx_ic_vec *k0 = &ic->point[sx_point_top(n, 0)];
    const double ax = k0->J[0] * delta + k0->H[0] * w2;
    const double ay = k0->J[1] * delta + k0->H[1] * w2;
    *prism_x = c->slider_mass * ax + left_b[0];
    *k0_residual = c->slider_mass * ay - c->slider_force + left_b[1];
    return SX_OK;
}
