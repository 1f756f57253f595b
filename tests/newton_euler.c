/* newton_euler.c -- see newton_euler.h. */
#include "newton_euler.h"

#include <gsl/gsl_blas.h>
#include <gsl/gsl_linalg.h>
#include <math.h>
#include <stdlib.h>

#define FD_STEP 1e-4 /* second differences: truncation ~ l h^2/48 ~ 1e-10 */

static void reference_derivatives(const sx_case *c, const sx_topology *topo, double theta,
                                  int point, double r[2], double j[2], double h[2])
{
    double rp[2], rm[2];
    sx_reference_point(c, topo, theta, point, r);
    sx_reference_point(c, topo, theta + FD_STEP, point, rp);
    sx_reference_point(c, topo, theta - FD_STEP, point, rm);
    for (int d = 0; d < 2; d++) {
        j[d] = (rp[d] - rm[d]) / (2 * FD_STEP);
        h[d] = (rp[d] - 2 * r[d] + rm[d]) / (FD_STEP * FD_STEP);
    }
}

double sx_test_newton_euler(const sx_case *c, const sx_topology *topo, double theta,
                            double omega, double delta, double *force, double *prism_x)
{
    double drive = 0.0;
    return sx_test_newton_euler_at(c, topo, 0.0, theta, omega, delta, force, prism_x, &drive);
}

double sx_test_newton_euler_at(const sx_case *c, const sx_topology *topo, double t,
                               double theta, double omega, double delta, double *force,
                               double *prism_x, double *drive)
{
    const int n = topo->units;
    const int motion = c->drive_mode == SX_DRIVE_MOTION; /* F is an unknown */
    const size_t rows = (size_t)(6 * n + 2);
    const size_t cols = (size_t)(2 * topo->joint_count + 1 + motion);
    const size_t col_prism = (size_t)(2 * topo->joint_count);
    /* the pivot torque on a_t by b_t (-tau on b_t), here from its definition */
    const double tau =
        -c->pivot_stiffness * (theta - c->pivot_free_angle) - c->pivot_damping * omega;
    const double *g = c->gravity;
    gsl_matrix *a = gsl_matrix_calloc(rows, cols);
    gsl_vector *b = gsl_vector_calloc(rows);
    gsl_vector *qr_tau = gsl_vector_alloc(cols);
    gsl_vector *x = gsl_vector_alloc(cols);
    gsl_vector *resid = gsl_vector_alloc(rows);
    const double inertia = c->pole_mass * (c->pole_length * c->pole_length / 12.0 +
                                           c->pole_radius * c->pole_radius / 4.0);
    double com[64][2];
    /* right-hand sides: m a_c - external, I alpha - external moments */
    for (int p = 0; p < topo->pole_count; p++) {
        const sx_pole *pole = &topo->poles[p];
        double r[2], j[2], h[2];
        reference_derivatives(c, topo, theta, pole->middle, r, j, h);
        com[p % 64][0] = r[0];
        com[p % 64][1] = r[1];
        const double alpha = (pole->family == SX_POLE_A ? 0.5 : -0.5) * delta;
        gsl_vector_set(b, (size_t)(3 * p),
                       c->pole_mass * (j[0] * delta + h[0] * omega * omega - g[0]));
        gsl_vector_set(b, (size_t)(3 * p + 1),
                       c->pole_mass * (j[1] * delta + h[1] * omega * omega - g[1]));
        gsl_vector_set(b, (size_t)(3 * p + 2),
                       inertia * alpha - (pole->family == SX_POLE_A ? tau : -tau));
        /* tip loads act on the poles whose end is the free hinge */
        const double *load = NULL;
        if (pole->end == sx_point_top(n, n)) {
            load = c->tip_force_i;
        } else if (pole->end == sx_point_bottom(n, n)) {
            load = c->tip_force_j;
        }
        if (load != NULL) {
            double e[2];
            sx_reference_point(c, topo, theta, pole->end, e);
            const double arm[2] = {e[0] - r[0], e[1] - r[1]};
            gsl_vector_set(b, (size_t)(3 * p), gsl_vector_get(b, (size_t)(3 * p)) - load[0]);
            gsl_vector_set(b, (size_t)(3 * p + 1), gsl_vector_get(b, (size_t)(3 * p + 1)) - load[1]);
            gsl_vector_set(b, (size_t)(3 * p + 2), gsl_vector_get(b, (size_t)(3 * p + 2)) -
                                                       (arm[0] * load[1] - arm[1] * load[0]));
        }
    }
    /* each joint force acts +f on its first member and -f on its second */
    for (int jn = 0; jn < topo->joint_count; jn++) {
        const sx_joint *joint = &topo->joints[jn];
        double pt[2];
        sx_reference_point(c, topo, theta, joint->point, pt);
        const int members[2] = {joint->first, joint->second};
        for (int s = 0; s < 2; s++) {
            const double sign = s == 0 ? 1.0 : -1.0;
            const int m = members[s];
            if (m >= 0) {
                const double arm[2] = {pt[0] - com[m % 64][0], pt[1] - com[m % 64][1]};
                gsl_matrix_set(a, (size_t)(3 * m), (size_t)(2 * jn), sign);
                gsl_matrix_set(a, (size_t)(3 * m + 1), (size_t)(2 * jn + 1), sign);
                gsl_matrix_set(a, (size_t)(3 * m + 2), (size_t)(2 * jn), -sign * arm[1]);
                gsl_matrix_set(a, (size_t)(3 * m + 2), (size_t)(2 * jn + 1), sign * arm[0]);
            } else if (m == SX_MEMBER_SLIDER) {
                gsl_matrix_set(a, rows - 2, (size_t)(2 * jn), sign);
                gsl_matrix_set(a, rows - 1, (size_t)(2 * jn + 1), sign);
            }
        }
    }
    /* K0: m_K0 a = F e_y + prism_x e_x + m_K0 g - f(i_11) */
    double r[2], j[2], h[2];
    reference_derivatives(c, topo, theta, sx_point_top(n, 0), r, j, h);
    gsl_matrix_set(a, rows - 2, col_prism, 1.0);
    gsl_vector_set(b, rows - 2, c->slider_mass * (j[0] * delta + h[0] * omega * omega - g[0]));
    double k0_y = c->slider_mass * (j[1] * delta + h[1] * omega * omega - g[1]);
    if (motion) {
        gsl_matrix_set(a, rows - 1, col_prism + 1, 1.0);
    } else {
        *drive = sx_drive_force(c, t);
        k0_y -= *drive;
    }
    gsl_vector_set(b, rows - 1, k0_y);
    double norm = -1.0;
    if (gsl_linalg_QR_decomp(a, qr_tau) == 0 &&
        gsl_linalg_QR_lssolve(a, qr_tau, b, x, resid) == 0) {
        for (size_t k = 0; k < col_prism; k++) {
            force[k] = gsl_vector_get(x, k);
        }
        *prism_x = gsl_vector_get(x, col_prism);
        if (motion) {
            *drive = gsl_vector_get(x, col_prism + 1);
        }
        norm = gsl_blas_dnrm2(resid);
    }
    gsl_matrix_free(a);
    gsl_vector_free(b);
    gsl_vector_free(qr_tau);
    gsl_vector_free(x);
    gsl_vector_free(resid);
    return norm;
}
