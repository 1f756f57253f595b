/* andrews_ode.c -- an independent reference for Andrews' mechanism (benchmark.h): the test
 * set's OWN equations (Ex_andrews.f andfunc: M(q), f(q, q'), g(q) in its seven relative
 * angles) reduced to an ODE, integrated with GSL's rk8pd. It shares nothing with the
 * linkage built by sx_benchmark_andrews or with linkage/: its parameters are a separate
 * transcription of the test set's common block andcom, in its order.
 *
 * The index-3 DAE  M q'' = f - G^T lambda, g(q) = 0  (G = dg/dq) is differentiated twice:
 *     [M  G^T] [q''   ]   [f                 ]
 *     [G   0 ] [lambda] = [-(d^2 g)(q', q')  ]
 * (Hairer & Wanner VII.7). Each g_i is a sum of terms c cos(a.q) or c sin(a.q) with a an
 * integer vector (a.q = beta, beta + Theta, Phi + delta, ...): then dg/dq = -c sin(a.q) a
 * (resp. c cos(a.q) a) and the second derivative along q' is -(term) (a.q')^2, so
 * -(d^2 g)(q', q') = sum over the terms of term (a.q')^2 -- analytic, no differences. */
#include "benchmark.h"

#include <math.h>
#include <string.h>

#include <gsl/gsl_errno.h>
#include <gsl/gsl_linalg.h>
#include <gsl/gsl_odeiv2.h>

/* Ex_andrews.f andcom, in its order (SI): m1..m7, xa ya xb yb xc yc, c0, i1..i7, d da e ea rr
 * ra l0, ss sa sb sc sd ta tb u ua ub zf zt fa mom. */
/* clang-format off */
static const double andcom[42] = {
    .04325, .00365, .02373, .00706, .07050, .00706, .05498,
    -.06934, -.00227, -0.03635, .03273, .014, .072, 4530,
    2.194e-6, 4.410e-7, 5.255e-6, 5.667e-7, 1.169e-5, 5.667e-7, 1.912e-5,
    28e-3, 115e-4, 2e-2, 1421e-5, 7e-3, 92e-5, 7785e-5,
    35e-3, 1874e-5, 1043e-5, 18e-3, 2e-2, 2308e-5, 916e-5, 4e-2, 1228e-5, 449e-5, 2e-2, 4e-2,
    1421e-5, 33e-3};
enum {
    M1, M2, M3, M4, M5, M6, M7, XA, YA, XB, YB, XC, YC, C0,
    I1, I2, I3, I4, I5, I6, I7, D, DA, E, EA, RR, RA, L0,
    SS, SA, SB, SC, SD, TA, TB, U, UA, UB, ZF, ZT, FA, MOM
};
/* clang-format on */
#define P(k) (andcom[k])

/* the relative angles: beta, Theta, gamma, Phi, delta, Omega, epsilon */
enum { BE, TH, GA, PH, DE, OM, EP };

/* One term of a constraint: coef * (cos or sin)(q[a0] + q[a1]) (a1 < 0: q[a0] alone). */
typedef struct trig_term {
    int row, is_sin, a0, a1, coef;
    double sign;
} trig_term;

/* g1..g6 of andfunc, term by term (coef: an index into andcom). */
/* clang-format off */
static const trig_term terms[] = {
    {0, 0, BE, -1, RR, +1}, {0, 0, BE, TH, D, -1}, {0, 1, GA, -1, SS, -1},
    {1, 1, BE, -1, RR, +1}, {1, 1, BE, TH, D, -1}, {1, 0, GA, -1, SS, +1},
    {2, 0, BE, -1, RR, +1}, {2, 0, BE, TH, D, -1}, {2, 1, PH, DE, E, -1}, {2, 0, DE, -1, ZT, -1},
    {3, 1, BE, -1, RR, +1}, {3, 1, BE, TH, D, -1}, {3, 0, PH, DE, E, +1}, {3, 1, DE, -1, ZT, -1},
    {4, 0, BE, -1, RR, +1}, {4, 0, BE, TH, D, -1}, {4, 0, OM, EP, ZF, -1}, {4, 1, EP, -1, U, -1},
    {5, 1, BE, -1, RR, +1}, {5, 1, BE, TH, D, -1}, {5, 1, OM, EP, ZF, -1}, {5, 0, EP, -1, U, +1},
};
/* clang-format on */
#define TERMS (sizeof terms / sizeof terms[0])
/* the constant of each g_i: -xb, -yb, -xa, -ya, -xa, -ya */
static const int g_const[6] = {XB, YB, XA, YA, XA, YA};

/* g(q), G = dg/dq and gamma = -(d^2 g)(q', q'). */
static void constraints(const double q[7], const double v[7], double g[6], double G[6][7],
                        double gamma[6])
{
    memset(G, 0, 6 * sizeof G[0]);
    for (int i = 0; i < 6; i++) {
        g[i] = -P(g_const[i]);
        gamma[i] = 0;
    }
    for (size_t k = 0; k < TERMS; k++) {
        const trig_term *t = &terms[k];
        const double c = t->sign * P(t->coef);
        const double arg = q[t->a0] + (t->a1 >= 0 ? q[t->a1] : 0);
        const double w = v[t->a0] + (t->a1 >= 0 ? v[t->a1] : 0); /* a.q' */
        const double value = c * (t->is_sin ? sin(arg) : cos(arg));
        const double slope = t->is_sin ? c * cos(arg) : -c * sin(arg);
        g[t->row] += value;
        G[t->row][t->a0] += slope;
        if (t->a1 >= 0)
            G[t->row][t->a1] += slope;
        gamma[t->row] += value * w * w;
    }
}

/* andfunc's M(q) and f(q, q'). */
static void mass_and_forces(const double q[7], const double v[7], double M[7][7], double f[7])
{
    memset(M, 0, 7 * sizeof M[0]);
    const double e_ea = P(E) - P(EA), zf_fa = P(ZF) - P(FA);
    const double coth = cos(q[TH]), sith = sin(q[TH]), siph = sin(q[PH]), coph = cos(q[PH]);
    const double siom = sin(q[OM]), coom = cos(q[OM]), coga = cos(q[GA]), siga = sin(q[GA]);
    const double da = P(DA), rr = P(RR), zt = P(ZT), u = P(U);
    M[0][0] =
        P(M1) * P(RA) * P(RA) + P(M2) * (rr * rr - 2 * da * rr * coth + da * da) + P(I1) + P(I2);
    M[1][0] = P(M2) * (da * da - da * rr * coth) + P(I2);
    M[1][1] = P(M2) * da * da + P(I2);
    M[2][2] = P(M3) * (P(SA) * P(SA) + P(SB) * P(SB)) + P(I3);
    M[3][3] = P(M4) * e_ea * e_ea + P(I4);
    M[4][3] = P(M4) * (e_ea * e_ea + zt * e_ea * siph) + P(I4);
    M[4][4] = P(M4) * (zt * zt + 2 * zt * e_ea * siph + e_ea * e_ea) +
              P(M5) * (P(TA) * P(TA) + P(TB) * P(TB)) + P(I4) + P(I5);
    M[5][5] = P(M6) * zf_fa * zf_fa + P(I6);
    M[6][5] = P(M6) * (zf_fa * zf_fa - u * zf_fa * siom) + P(I6);
    M[6][6] = P(M6) * (zf_fa * zf_fa - 2 * u * zf_fa * siom + u * u) +
              P(M7) * (P(UA) * P(UA) + P(UB) * P(UB)) + P(I6) + P(I7);
    for (int i = 0; i < 7; i++)
        for (int j = i + 1; j < 7; j++)
            M[i][j] = M[j][i];
    /* the spring from D (on gamma's body) to C */
    const double xd = P(SD) * coga + P(SC) * siga + P(XB), yd = P(SD) * siga - P(SC) * coga + P(YB);
    const double len = hypot(xd - P(XC), yd - P(YC));
    const double force = -P(C0) * (len - P(L0)) / len;
    const double fx = force * (xd - P(XC)), fy = force * (yd - P(YC));
    const double bep = v[BE], thp = v[TH], php = v[PH], dep = v[DE], omp = v[OM], epp = v[EP];
    f[0] = P(MOM) - P(M2) * da * rr * thp * (thp + 2 * bep) * sith;
    f[1] = P(M2) * da * rr * bep * bep * sith;
    f[2] = fx * (P(SC) * coga - P(SD) * siga) + fy * (P(SD) * coga + P(SC) * siga);
    f[3] = P(M4) * zt * e_ea * dep * dep * coph;
    f[4] = -P(M4) * zt * e_ea * php * (php + 2 * dep) * coph;
    f[5] = -P(M6) * u * zf_fa * epp * epp * coom;
    f[6] = P(M6) * u * zf_fa * omp * (omp + 2 * epp) * coom;
}

sx_status sx_andrews_accelerations(const double qv[14], double acc[7], double lambda[6])
{
    double M[7][7], f[7], g[6], G[6][7], gamma[6];
    mass_and_forces(qv, qv + 7, M, f);
    constraints(qv, qv + 7, g, G, gamma);
    double a[13 * 13], b[13], x[13];
    size_t perm_data[13];
    memset(a, 0, sizeof a);
    for (int i = 0; i < 7; i++) {
        for (int j = 0; j < 7; j++)
            a[i * 13 + j] = M[i][j];
        for (int k = 0; k < 6; k++)
            a[i * 13 + 7 + k] = G[k][i]; /* G^T */
        b[i] = f[i];
    }
    for (int k = 0; k < 6; k++) {
        for (int j = 0; j < 7; j++)
            a[(7 + k) * 13 + j] = G[k][j];
        b[7 + k] = gamma[k];
    }
    gsl_matrix_view A = gsl_matrix_view_array(a, 13, 13);
    gsl_vector_view B = gsl_vector_view_array(b, 13), X = gsl_vector_view_array(x, 13);
    gsl_permutation perm = {13, perm_data};
    int sign;
    gsl_error_handler_t *old = gsl_set_error_handler_off();
    int st = gsl_linalg_LU_decomp(&A.matrix, &perm, &sign);
    if (st == GSL_SUCCESS)
        st = gsl_linalg_LU_solve(&A.matrix, &perm, &B.vector, &X.vector);
    gsl_set_error_handler(old);
    if (st != GSL_SUCCESS)
        return SX_ERR_NUMERIC;
    memcpy(acc, x, 7 * sizeof *acc);
    memcpy(lambda, x + 7, 6 * sizeof *lambda);
    return SX_OK;
}

/* the 14-state ODE (q, q')' = (q', q'') */
static int andrews_rhs(double t, const double y[], double dydt[], void *params)
{
    (void)t;
    (void)params;
    double lambda[6];
    memcpy(dydt, y + 7, 7 * sizeof *dydt);
    return sx_andrews_accelerations(y, dydt + 7, lambda) == SX_OK ? GSL_SUCCESS : GSL_EBADFUNC;
}

/* the largest |row| / the sum of its terms' magnitudes, over the rows */
static double scaled_max(const double *value, const double *scale, int n)
{
    double worst = 0;
    for (int i = 0; i < n; i++) {
        const double r = scale[i] > 0 ? fabs(value[i]) / scale[i] : fabs(value[i]);
        if (!(r <= worst)) /* NaN propagates */
            worst = r;
    }
    return worst;
}

void sx_andrews_residuals(const double y[SX_ANDREWS_COMPONENTS], sx_andrews_residual *out)
{
    const double *q = y, *v = y + 7, *acc = y + 14, *lambda = y + 21;
    double M[7][7], f[7], g[6], G[6][7], gamma[6];
    mass_and_forces(q, v, M, f);
    constraints(q, v, g, G, gamma);
    double r[7], s[7];
    /* positions: |g_i| in m (its terms are lengths of ~0.03 m) */
    out->position = 0;
    for (int i = 0; i < 6; i++)
        if (!(fabs(g[i]) <= out->position))
            out->position = fabs(g[i]);
    for (int i = 0; i < 6; i++) { /* velocities: G q' */
        r[i] = s[i] = 0;
        for (int j = 0; j < 7; j++) {
            r[i] += G[i][j] * v[j];
            s[i] += fabs(G[i][j] * v[j]);
        }
    }
    out->velocity = scaled_max(r, s, 6);
    for (int i = 0; i < 6; i++) { /* accelerations: G q'' - gamma */
        r[i] = -gamma[i];
        s[i] = fabs(gamma[i]);
        for (int j = 0; j < 7; j++) {
            r[i] += G[i][j] * acc[j];
            s[i] += fabs(G[i][j] * acc[j]);
        }
    }
    out->acceleration = scaled_max(r, s, 6);
    for (int i = 0; i < 7; i++) { /* dynamics: M q'' + G^T lambda - f */
        r[i] = -f[i];
        s[i] = fabs(f[i]);
        for (int j = 0; j < 7; j++) {
            r[i] += M[i][j] * acc[j];
            s[i] += fabs(M[i][j] * acc[j]);
        }
        for (int k = 0; k < 6; k++) {
            r[i] += G[k][i] * lambda[k];
            s[i] += fabs(G[k][i] * lambda[k]);
        }
    }
    out->dynamics = scaled_max(r, s, 7);
}

sx_status sx_andrews_integrate(double tolerance, double t_end, double y[SX_ANDREWS_COMPONENTS],
                               long *steps)
{
    if (!(tolerance >= 1e-15 && tolerance <= 1e-3) || !(t_end >= 0 && t_end <= 1))
        return SX_ERR_INPUT;
    double state[14];
    memcpy(state, sx_andrews_y0, sizeof state); /* the test set's y0: angles, rates 0 */
    gsl_odeiv2_system sys = {andrews_rhs, NULL, 14, NULL};
    gsl_odeiv2_driver *drv = gsl_odeiv2_driver_alloc_standard_new(&sys, gsl_odeiv2_step_rk8pd, 1e-6,
                                                                  tolerance, tolerance, 1.0, 1.0);
    if (!drv)
        return SX_ERR_NOMEM;
    gsl_error_handler_t *old = gsl_set_error_handler_off();
    double t = 0;
    int st = t_end > 0 ? gsl_odeiv2_driver_apply(drv, &t, t_end, state) : GSL_SUCCESS;
    gsl_set_error_handler(old);
    if (steps)
        *steps = (long)drv->n;
    gsl_odeiv2_driver_free(drv);
    if (st != GSL_SUCCESS)
        return SX_ERR_NUMERIC;
    memcpy(y, state, sizeof state);
    return sx_andrews_accelerations(state, y + 14, y + 21);
}
