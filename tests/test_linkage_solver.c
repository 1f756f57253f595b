/* test_linkage_solver.c -- the general IC solver (linkage/) on the shipped linkages
 * against closed forms: the pendulum's quarter period (complete elliptic integral K),
 * its energy and pin force; Freudenstein's position equation of the four-bar at every
 * sample and its energy; the slider-crank's exact slider position at every sample, its J
 * and H against the analytic derivatives of that closed form, its energy; the banded LU's
 * solves A x = b and A^T y = c against the products with the constraint rows. The measured
 * errors are printed (one line each) for the record. */
#include "linkage_chain.h"
#include "linkage_internal.h"
#include "mechanism_linkage_scissor.h"
#include "sx_test.h"

#include <gsl/gsl_sf_ellint.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const double pi = 3.14159265358979323846;

/* Tolerances: ~10x the error measured on this machine (RelWithDebInfo, rk8pd 1e-12). */
#define PERIOD_TOL 1e-14       /* s: quarter period, measured 5.6e-17 (event bracket 1e-15 s) */
#define PIN_FORCE_TOL 2e-13    /* of m g: measured 1.7e-14 */
#define ENERGY_TOL 3e-12       /* of the energy scale: measured 2.3e-14 .. 2.7e-13 */
#define FREUDENSTEIN_TOL 2e-14 /* measured 1.9e-15 */
#define SLIDER_X_TOL 2e-14     /* m: measured 1.6e-15 (Newton closes to 1e-14 of 0.48 m) */
#define IC_TOL 2e-15           /* of the crank radius: measured 1.4e-16 (J and H) */

static sx_linkage *read_linkage(const char *name)
{
    char path[1024], err[SX_ERRLEN];
    snprintf(path, sizeof path, "%s/linkages/%s", SX_DATA_DIR, name);
    sx_linkage *L = NULL;
    sx_status st = sx_linkage_read(path, &L, err, sizeof err);
    sx_test_true(st == SX_OK, "read %s: %s", name, err);
    return L;
}

static sx_linkage_result *solve(const sx_linkage *L, sx_linkage_stats *stats)
{
    char err[SX_ERRLEN] = "";
    sx_linkage_result *r = NULL;
    sx_status st = sx_linkage_solve(L, NULL, &r, stats, err, sizeof err);
    sx_test_true(st == SX_OK && r != NULL, "solve %s: %s", L->name, err);
    return r;
}

/* A compound pendulum: T/4 = K(sin(theta0/2)) sqrt(I_O / (m g d)); the pin force on the
 * rod F = m a_c - m g with alpha and omega^2 from the closed forms at the sampled angle. */
static void test_pendulum(void)
{
    sx_linkage *L = read_linkage("pendulum.ini");
    if (L == NULL)
        return;
    const double m = L->bodies[1].mass, d = L->bodies[1].com[0], g = -L->gravity[1];
    const double I_O = L->bodies[1].inertia + m * d * d, phi0 = L->input.value;
    const double theta0 = phi0 + pi / 2; /* from the vertical */
    const double quarter = gsl_sf_ellint_Kcomp(sin(theta0 / 2), GSL_PREC_DOUBLE) *
                           sqrt(I_O / (m * g * d));
    L->input.stop = -pi / 2; /* the bottom: a quarter period from rest */
    sx_linkage_stats stats;
    sx_linkage_result *r = solve(L, &stats);
    if (r != NULL) {
        sx_test_true(stats.stop_reason == SX_STOP_THETA, "stops at the input's stop");
        sx_test_abs(stats.t_stop, quarter, PERIOD_TOL, "pendulum quarter period (s)");
        printf("pendulum: quarter period %.17g s vs K form %.17g s: error %.3g s\n", stats.t_stop,
               quarter, fabs(stats.t_stop - quarter));
    }
    sx_linkage_result_destroy(r);
    L->input.stop = NAN; /* the whole file's run: energy and the pin force */
    r = solve(L, &stats);
    if (r != NULL) {
        sx_test_abs(stats.energy_residual, 0.0, ENERGY_TOL, "pendulum energy residual");
        double worst = 0.0;
        for (size_t k = 0; k < r->rows; k++) {
            const double phi = sx_linkage_result_body(r, k, 1)[SX_LB_PHI];
            const double w2 = 2 * m * g * d * (sin(phi0) - sin(phi)) / I_O;
            const double alpha = -m * g * d * cos(phi) / I_O;
            const double e[2] = {cos(phi), sin(phi)}, en[2] = {-sin(phi), cos(phi)};
            const double F[2] = {m * d * (alpha * en[0] - w2 * e[0]),
                                 m * d * (alpha * en[1] - w2 * e[1]) + m * g};
            const double *f = sx_linkage_result_reaction(r, k, 0);
            worst = fmax(worst, hypot(f[0] - F[0], f[1] - F[1]) / (m * g));
        }
        sx_test_abs(worst, 0.0, PIN_FORCE_TOL, "pendulum pin force vs m (g cos + d w^2), of m g");
        printf("pendulum: energy residual %.3g, pin force error %.3g of m g over %zu rows\n",
               stats.energy_residual, worst, r->rows);
    }
    sx_linkage_result_destroy(r);
    sx_linkage_destroy(L);
}

/* Freudenstein: K1 cos t4 - K2 cos t2 + K3 = cos(t2 - t4), K1 = d/a, K2 = d/c,
 * K3 = (a^2 - b^2 + c^2 + d^2) / (2 a c). */
static void test_four_bar(void)
{
    sx_linkage *L = read_linkage("four-bar.ini");
    if (L == NULL)
        return;
    const double a = 1.0, b = 2.5, c = 2.0, d = 2.0;
    const double K1 = d / a, K2 = d / c, K3 = (a * a - b * b + c * c + d * d) / (2 * a * c);
    sx_linkage_stats stats;
    sx_linkage_result *r = solve(L, &stats);
    if (r != NULL) {
        double worst = 0.0;
        for (size_t k = 0; k < r->rows; k++) {
            const double t2 = sx_linkage_result_body(r, k, 1)[SX_LB_PHI];
            const double t4 = sx_linkage_result_body(r, k, 3)[SX_LB_PHI];
            worst = fmax(worst, fabs(K1 * cos(t4) - K2 * cos(t2) + K3 - cos(t2 - t4)));
            sx_test_abs(t2, r->input[3 * k], 1e-15 * fmax(1.0, fabs(t2)), "crank = input");
        }
        sx_test_abs(worst, 0.0, FREUDENSTEIN_TOL, "Freudenstein residual over %zu rows", r->rows);
        sx_test_abs(stats.energy_residual, 0.0, ENERGY_TOL, "four-bar energy residual");
        sx_test_true(stats.degrees_of_freedom == 1 && stats.constraint_rank == 8 && !stats.redundant,
                     "four-bar: rank 8, 1 DOF");
        printf("four-bar: Freudenstein residual %.3g, energy residual %.3g, %zu rows, crank "
               "turns %.2f\n", worst, stats.energy_residual, r->rows,
               (r->input[3 * (r->rows - 1)] - r->input[0]) / (2 * pi));
    }
    sx_linkage_result_destroy(r);
    sx_linkage_destroy(L);
}

/* x = r cos t + S, S = sqrt(l^2 - r^2 sin^2 t), and its derivatives. */
static void slider_closed_form(double t, double *x, double *dx, double *ddx)
{
    const double r = 0.1, l = 0.4, sn = sin(t), cs = cos(t);
    const double S = sqrt(l * l - r * r * sn * sn);
    *x = r * cs + S;
    *dx = -r * sn - r * r * sn * cs / S;
    *ddx = -r * cs - r * r * cos(2 * t) / S - pow(r, 4) * sn * sn * cs * cs / (S * S * S);
}

static void test_slider_crank(void)
{
    sx_linkage *L = read_linkage("slider-crank.ini");
    if (L == NULL)
        return;
    const int slider = sx_linkage_find_body(L, "slider");
    sx_linkage_stats stats;
    sx_linkage_result *r = solve(L, &stats);
    if (r != NULL) {
        double worst = 0.0;
        for (size_t k = 0; k < r->rows; k++) {
            double x, dx, ddx;
            slider_closed_form(r->input[3 * k], &x, &dx, &ddx);
            worst = fmax(worst, fabs(sx_linkage_result_body(r, k, slider)[SX_LB_X] - x));
        }
        sx_test_abs(worst, 0.0, SLIDER_X_TOL, "slider x vs closed form over %zu rows", r->rows);
        sx_test_abs(stats.energy_residual, 0.0, ENERGY_TOL, "slider-crank energy residual");
        printf("slider-crank: slider x error %.3g m, energy residual %.3g\n", worst,
               stats.energy_residual);
    }
    sx_linkage_result_destroy(r);
    /* J and H of the slider's x at angles around the circle, through the model itself */
    lk_model M;
    char err[SX_ERRLEN];
    if (lk_model_init(&M, L, err, sizeof err) != SX_OK) {
        sx_test_true(0, "model: %s", err);
        sx_linkage_destroy(L);
        return;
    }
    double q[9], J[9], H[9];
    lk_state st = {0.0, q, J, H, 0};
    for (int b = 1; b < L->body_count; b++)
        memcpy(q + 3 * (b - 1), L->bodies[b].pose, sizeof(double) * 3);
    double worst_J = 0.0, worst_H = 0.0;
    for (int k = 0; k <= 64; k++) {
        const double t = 0.5 + 2 * pi * k / 64;
        int row = 0;
        sx_status s = lk_state_eval(&M, &st, t, &row);
        sx_test_true(s == SX_OK, "state at %g", t);
        double x, dx, ddx;
        slider_closed_form(t, &x, &dx, &ddx);
        const int col = 3 * (slider - 1);
        worst_J = fmax(worst_J, fabs(J[col] - dx) / 0.1);
        worst_H = fmax(worst_H, fabs(H[col] - ddx) / 0.1);
        for (int i = 0; i < 9; i++) /* the next angle from this one's Taylor guess */
            q[i] += (2 * pi / 64) * (J[i] + 0.5 * (2 * pi / 64) * H[i]);
    }
    sx_test_abs(worst_J, 0.0, IC_TOL, "slider J = dx/dt vs closed form, of r");
    sx_test_abs(worst_H, 0.0, IC_TOL, "slider H = d2x/dt2 vs closed form, of r");
    printf("slider-crank: J error %.3g r, H error %.3g r (65 angles)\n", worst_J, worst_H);
    lk_model_free(&M);
    sx_linkage_destroy(L);
}

/* The other loads and inputs: a point-to-point spring-damper, a body torque, a drive on a
 * prismatic joint, a body-angle input and a slide input -- each by a conservation law or a
 * second derivation. */
static void test_loads_and_inputs(void)
{
    sx_linkage *L = read_linkage("pendulum.ini");
    if (L == NULL)
        return;
    sx_linkage_stats stats, stats_body;
    /* the pendulum by its body angle: the same run as by the pin's angle */
    L->input.stop = -pi / 2;
    sx_linkage_result *r = solve(L, &stats);
    L->input.kind = SX_INPUT_BODY_ANGLE;
    L->input.index = 1;
    sx_linkage_result *rb = solve(L, &stats_body);
    if (r && rb)
        sx_test_abs(stats_body.t_stop, stats.t_stop, 1e-15, "body-angle input = joint-angle input");
    sx_linkage_result_destroy(r);
    sx_linkage_result_destroy(rb);
    L->input.stop = NAN;
    L->t_end = 1.0; /* a second is enough for the balances (valgrind runs this too) */
    /* a spring from the tip to a ground point, a torque on the rod: T + V conserved */
    const int anchor = sx_linkage_add_point(L, SX_LINK_GROUND, "P", 1.0, 1.0);
    sx_link_load spring = {"spring", SX_LOAD_SPRING, {sx_linkage_find_point(L, 1, "tip"), anchor},
                           -1, -1, {0, 0}, 50.0, 0.5, 0.0};
    sx_link_load torque = {"torque", SX_LOAD_BODY_TORQUE, {-1, -1}, 1, -1, {1.5, 0}, 0, 0, 0};
    sx_linkage_add_load(L, &spring);
    sx_linkage_add_load(L, &torque);
    r = solve(L, &stats);
    if (r)
        sx_test_abs(stats.energy_residual, 0.0, ENERGY_TOL, "spring + torque: energy residual");
    printf("loads: spring + torque energy residual %.3g\n", stats.energy_residual);
    sx_linkage_result_destroy(r);
    /* with damping the balance holds with the integrated loss, and energy is lost */
    L->loads[0].damping = 0.8;
    r = solve(L, &stats);
    if (r) {
        sx_test_abs(stats.energy_residual, 0.0, ENERGY_TOL, "damped spring: energy balance");
        printf("loads: damped spring energy residual %.3g\n", stats.energy_residual);
    }
    sx_linkage_result_destroy(r);
    sx_linkage_destroy(L);

    /* the slider-crank driven along its guide (a prismatic joint's force): energy */
    L = read_linkage("slider-crank.ini");
    if (L == NULL)
        return;
    L->drive.joint = sx_linkage_find_joint(L, "guide");
    L->drive.magnitude = -3.0;
    r = solve(L, &stats);
    if (r)
        sx_test_abs(stats.energy_residual, 0.0, ENERGY_TOL, "guide drive: energy residual");
    printf("loads: prismatic drive energy residual %.3g\n", stats.energy_residual);
    sx_linkage_result_destroy(r);
    /* the slide as the input: d(crank angle)/dx = 1 / (dx/dt) at the same configuration */
    L->input.kind = SX_INPUT_JOINT_SLIDE;
    L->input.index = sx_linkage_find_joint(L, "guide");
    lk_model M;
    char err[SX_ERRLEN];
    if (lk_model_init(&M, L, err, sizeof err) == SX_OK) {
        double q[9], J[9], H[9], x, dx, ddx;
        lk_state st = {0.0, q, J, H, 0};
        for (int b = 1; b < L->body_count; b++)
            memcpy(q + 3 * (b - 1), L->bodies[b].pose, sizeof(double) * 3);
        slider_closed_form(0.5, &x, &dx, &ddx);
        int row = 0;
        sx_test_true(lk_state_eval(&M, &st, x, &row) == SX_OK, "slide input state");
        sx_test_rel(q[2], 0.5, 1e-14, "crank angle at x(0.5)");
        sx_test_rel(J[2], 1.0 / dx, 1e-13, "slide input: dt/dx = 1 / (dx/dt)");
        sx_test_rel(H[2], -ddx / (dx * dx * dx), 1e-12, "slide input: d2t/dx2 = -x'' / x'^3");
        lk_model_free(&M);
    }
    sx_linkage_destroy(L);
}

/* A parallelogram with a third parallel bar: 4 bodies, 12 coordinates, 6 revolute joints,
 * 12 equations of rank 11 -- one redundant joint, one degree of freedom. The reactions
 * are not unique (the minimum-norm ones are reported); whatever their split, the ground's
 * reactions must balance the bodies' motion: sum F_ground = sum m a_c - sum m g. */
static void test_redundant(void)
{
    sx_linkage *L = sx_linkage_create("parallelogram");
    const double m[4] = {1.0, 2.0, 1.5, 0.7};
    const char *names[4] = {"crank", "coupler", "rocker", "third"};
    int body[4];
    for (int k = 0; k < 4; k++) {
        const double len = k == 1 ? 2.0 : 1.0;
        body[k] = sx_linkage_add_body(L, names[k], m[k], m[k] * len * len / 12, len / 2, 0);
    }
    const double th = 1.0;
    const double pose[4][3] = {{0, 0, th}, {cos(th), sin(th), 0}, {2, 0, th}, {1, 0, th}};
    for (int k = 0; k < 4; k++)
        memcpy(L->bodies[body[k]].pose, pose[k], sizeof pose[k]);
    int gO = sx_linkage_add_point(L, 0, "O", 0, 0), gD = sx_linkage_add_point(L, 0, "D", 2, 0);
    int gE = sx_linkage_add_point(L, 0, "E", 1, 0);
    int cO = sx_linkage_add_point(L, body[0], "O", 0, 0), cA = sx_linkage_add_point(L, body[0], "A", 1, 0);
    int kA = sx_linkage_add_point(L, body[1], "A", 0, 0), kB = sx_linkage_add_point(L, body[1], "B", 2, 0);
    int kC = sx_linkage_add_point(L, body[1], "C", 1, 0);
    int rD = sx_linkage_add_point(L, body[2], "D", 0, 0), rB = sx_linkage_add_point(L, body[2], "B", 1, 0);
    int tE = sx_linkage_add_point(L, body[3], "E", 0, 0), tC = sx_linkage_add_point(L, body[3], "C", 1, 0);
    sx_linkage_add_revolute(L, "O", cO, gO);
    sx_linkage_add_revolute(L, "A", kA, cA);
    sx_linkage_add_revolute(L, "B", rB, kB);
    sx_linkage_add_revolute(L, "D", rD, gD);
    sx_linkage_add_revolute(L, "E", tE, gE);
    sx_linkage_add_revolute(L, "C", tC, kC);
    L->gravity[1] = -9.81;
    L->input.kind = SX_INPUT_JOINT_ANGLE;
    L->input.index = 0;
    L->input.value = th;
    L->input.rate = 1.0;
    L->input.stop = NAN;
    L->drive.site = SX_DRIVE_SITE_JOINT;
    L->drive.joint = 0;
    L->drive.mode = SX_DRIVE_FORCE;
    L->drive.magnitude = 30.0;
    L->t_end = 0.5;
    sx_linkage_stats stats;
    sx_linkage_result *r = solve(L, &stats);
    if (r != NULL) {
        sx_test_true(stats.redundant && stats.constraint_rank == 11 && stats.degrees_of_freedom == 1,
                     "redundant: rank %d, %d DOF", stats.constraint_rank, stats.degrees_of_freedom);
        sx_test_abs(stats.energy_residual, 0.0, ENERGY_TOL, "redundant: energy residual");
        double worst = 0.0, scale = 0.0;
        for (size_t row = 0; row < r->rows; row++) {
            double sum[2] = {0, 0}, inertial[2] = {0, 0};
            static const int ground_joints[3] = {0, 3, 4}; /* O, D, E: on a body by the ground */
            for (int k = 0; k < 3; k++) {
                const double *f = sx_linkage_result_reaction(r, row, ground_joints[k]);
                sum[0] += f[0], sum[1] += f[1];
            }
            for (int k = 0; k < 4; k++) {
                const double *b = sx_linkage_result_body(r, row, body[k]);
                inertial[0] += m[k] * b[SX_LB_AX];
                inertial[1] += m[k] * (b[SX_LB_AY] + 9.81);
            }
            worst = fmax(worst, hypot(sum[0] - inertial[0], sum[1] - inertial[1]));
            scale = fmax(scale, hypot(inertial[0], inertial[1]));
        }
        sx_test_abs(worst / scale, 0.0, 1e-12, "redundant: ground reactions balance the motion");
        printf("redundant: rank %d of 12 equations, energy residual %.3g, ground balance %.3g of "
               "%.4g N\n", stats.constraint_rank, stats.energy_residual, worst / scale, scale);
    }
    sx_linkage_result_destroy(r);
    sx_linkage_destroy(L);
}

/* The hand-written banded LU (position.c): x = A^-1 b and y = A^-T c for a 16-unit
 * scissor chain (99 columns, row interchanges, the bodies reordered for the band),
 * checked by multiplying back with the constraint rows' coefficients (independent of the
 * factors); the band's width independent of the chain's length. */
static void test_band_solves(void)
{
    chain_spec c;
    memset(&c, 0, sizeof c);
    c.units = 16, c.pole_length = 0.5, c.pole_mass = 1.0, c.pole_inertia = 0.02;
    c.slider_force = -40.0, c.theta0 = 2.0, c.theta_stop = 0.1, c.t_end = 1.0;
    c.sample_interval = 0.01, c.tolerance = 1e-12;
    sx_linkage *L = chain_build(&c);
    lk_model M;
    char err[SX_ERRLEN];
    sx_test_true(L != NULL && lk_model_init(&M, L, err, sizeof err) == SX_OK, "chain model");
    const int n = M.n;
    double q[3 * 33], b[3 * 33], x[3 * 33], y[3 * 33], ax[3 * 33], aty[3 * 33];
    for (int k = 1; k < L->body_count; k++)
        memcpy(q + 3 * (k - 1), L->bodies[k].pose, sizeof L->bodies[k].pose);
    int iterations = 0, worst_row = 0;
    sx_test_true(lk_position(&M, q, c.theta0, &iterations, &worst_row) == SX_OK &&
                     lk_factor(&M) == SX_OK && M.m + 1 == n,
                 "chain: assembled and factored");
    for (int k = 0; k < n; k++)
        b[k] = sin(1.0 + 0.7 * k) + (k % 5 == 0 ? 3.0 : 0.0);
    lk_solve(&M, b, x);
    sx_test_true(lk_solve_transposed(&M, b, y) == SX_OK, "chain: A^T solve");
    memset(ax, 0, sizeof ax);
    memset(aty, 0, sizeof aty);
    double xmax = 0.0, ymax = 0.0;
    for (int r = 0; r <= M.m; r++)
        for (int e = 0; e < 2; e++) {
            const int body = M.rows[r].body[e];
            if (body == SX_LINK_GROUND)
                continue;
            for (int d = 0; d < 3; d++) {
                const int col = 3 * (body - 1) + d;
                ax[r] += M.rows[r].c[e][d] * x[col];
                aty[col] += M.rows[r].c[e][d] * y[r];
            }
        }
    double rx = 0.0, ry = 0.0;
    for (int k = 0; k < n; k++) {
        rx = fmax(rx, fabs(ax[k] - b[k]));
        ry = fmax(ry, fabs(aty[k] - b[k]));
        xmax = fmax(xmax, fabs(x[k]));
        ymax = fmax(ymax, fabs(y[k]));
    }
    sx_test_abs(rx / (1.0 + xmax), 0.0, 1e-14, "chain: A x = b residual");
    sx_test_abs(ry / (1.0 + ymax), 0.0, 1e-14, "chain: A^T y = b residual");
    printf("band LU: n = %d, lb %d ub %d: |A x - b| %.3g, |A^T y - b| %.3g (|x| %.3g, |y| %.3g)\n",
           n, M.solver.lb, M.solver.ub, rx, ry, xmax, ymax);
    sx_test_true(M.solver.lb + M.solver.ub <= 12,
                 "chain: band of at most 4 bodies (lb + ub <= 12)");
    lk_model_free(&M);
    sx_linkage_destroy(L);
}

/* The band of the scissor chain as sx_linkage_from_case numbers it (K0 last, coupled to
 * b_1 at i_11): the same few bodies wide for 4, 16 and 64 units (the body order of
 * position.c; in the given numbering lb was n - 6: 21, 93, 381), so that a state costs a
 * time linear in the bodies. */
static void test_case_band(void)
{
    sx_case *c = malloc(sizeof *c);
    char err[SX_ERRLEN];
    sx_test_true(c != NULL &&
                     sx_case_read(SX_DATA_DIR "/cases/paper.ini", c, err, sizeof err) == SX_OK,
                 "paper.ini read");
    static const int units[] = {4, 16, 64};
    for (size_t k = 0; k < sizeof units / sizeof units[0]; k++) {
        c->units = units[k];
        sx_linkage *L = NULL;
        lk_model M;
        sx_test_true(sx_linkage_from_case(c, &L, err, sizeof err) == SX_OK &&
                         lk_model_init(&M, L, err, sizeof err) == SX_OK,
                     "case chain built");
        double *q = calloc(3 * (size_t)M.n, sizeof *q);
        for (int b = 1; b < L->body_count; b++)
            memcpy(q + 3 * (b - 1), L->bodies[b].pose, sizeof L->bodies[b].pose);
        lk_rows_eval(&M, q, NULL, c->theta0);
        sx_test_true(lk_factor(&M) == SX_OK, "case chain factored");
        /* one factorization per state: lk_state_eval's (the assembled poses close the
         * loops: no Newton step), which the reactions' A^T solve reuses */
        lk_state st = {0.0, q, q + M.n, q + 2 * M.n, 0};
        double *reaction = calloc(3 * (size_t)L->joint_count, sizeof *reaction);
        int row = 0;
        double residual = 0.0;
        const long f0 = M.solver.factorizations;
        sx_test_true(lk_state_eval(&M, &st, c->theta0, &row) == SX_OK &&
                         lk_reactions(&M, &st, -1.0, 2.0, 0.0, c->slider_force, reaction,
                                      &residual) == SX_OK,
                     "case chain: state and reactions");
        sx_test_true(st.newton_iterations == 0 && M.solver.factorizations - f0 == 1,
                     "case chain: one factorization for J, H and the reactions (%ld, %d Newton "
                     "iterations)", M.solver.factorizations - f0, st.newton_iterations);
        free(reaction);
        printf("case chain, %d units: n = %d, lb %d ub %d\n", units[k], M.n, M.solver.lb,
               M.solver.ub);
        sx_test_true(M.solver.lb + M.solver.ub <= 12,
                     "case chain: band of at most 4 bodies (lb + ub <= 12) at any length");
        free(q);
        lk_model_free(&M);
        sx_linkage_destroy(L);
    }
    free(c);
}

/* The LU's pattern (position.c: band_lu's updates and the solves over the structural
 * pattern of its interchanges, made anew when they change) on the scissor chain along
 * its deployment: at every configuration the solves of A x = b and A^T y = b close to
 * rounding and give the same bits as a fresh model's (the band loops, then a new
 * pattern); the interchanges change on the way (a pattern made again at least once) and
 * a pattern serves most factorizations. */
static void test_band_pattern(void)
{
    sx_case *c = malloc(sizeof *c);
    char err[SX_ERRLEN];
    sx_test_true(c != NULL &&
                     sx_case_read(SX_DATA_DIR "/cases/paper.ini", c, err, sizeof err) == SX_OK,
                 "paper.ini read");
    sx_linkage *L = NULL;
    lk_model M, F;
    sx_test_true(sx_linkage_from_case(c, &L, err, sizeof err) == SX_OK &&
                     lk_model_init(&M, L, err, sizeof err) == SX_OK,
                 "pattern: case chain built");
    const int n = M.n;
    double *q = calloc(6 * (size_t)n, sizeof *q);
    double *b = q + n, *x = b + n, *y = x + n, *xf = y + n, *yf = xf + n;
    for (int k = 1; k < L->body_count; k++)
        memcpy(q + 3 * (k - 1), L->bodies[k].pose, sizeof L->bodies[k].pose);
    for (int k = 0; k < n; k++)
        b[k] = sin(1.0 + 0.7 * k) + (k % 5 == 0 ? 3.0 : 0.0);
    int states = 0, same_bits = 1, iterations = 0, worst = 0;
    int coefficients_zero = 1, input_bits = 1;
    long structural_zeros = 0;
    double worst_residual = 0.0;
    for (double theta = c->theta0; theta > c->theta_stop; theta -= 0.01, states++) {
        if (lk_position(&M, q, theta, &iterations, &worst) != SX_OK || lk_factor(&M) != SX_OK ||
            lk_solve_transposed(&M, b, y) != SX_OK) {
            sx_test_true(0, "pattern: state at theta %.3f", theta);
            break;
        }
        lk_solve(&M, b, x);
        /* J's system from the input row on: the bits of the whole solve with e_in */
        {
            double e_in[3 * 64] = {0}, j_whole[3 * 64], j_input[3 * 64];
            e_in[M.m] = 1.0;
            lk_solve(&M, e_in, j_whole);
            lk_solve_input(&M, j_input);
            input_bits = input_bits && memcmp(j_whole, j_input, (size_t)n * sizeof(double)) == 0;
        }
        /* the rows' structure (lk_row_structure): every coefficient it calls zero is zero
         * here; the pivots' points at their poles' frame origins make angle coefficients
         * of the coincidence rows structural zeros */
        for (int r = 0; r <= M.m; r++) {
            int nz[2][3];
            lk_row_structure(&M, r, nz);
            for (int e = 0; e < 2; e++)
                for (int d = 0; d < 3; d++)
                    if (!nz[e][d] && M.rows[r].body[e] != SX_LINK_GROUND) {
                        structural_zeros += d == 2;
                        coefficients_zero = coefficients_zero && M.rows[r].c[e][d] == 0.0;
                    }
        }
        /* the residuals, from the rows themselves */
        double ax[3 * 64] = {0}, aty[3 * 64] = {0}, scale = 1.0;
        for (int r = 0; r <= M.m; r++)
            for (int e = 0; e < 2; e++) {
                const int body = M.rows[r].body[e];
                for (int d = 0; d < 3 && body != SX_LINK_GROUND; d++) {
                    const int col = 3 * (body - 1) + d;
                    ax[r] += M.rows[r].c[e][d] * x[col];
                    aty[col] += M.rows[r].c[e][d] * y[r];
                }
            }
        for (int k = 0; k < n; k++)
            scale = fmax(scale, fmax(fabs(x[k]), fabs(y[k])));
        for (int k = 0; k < n; k++)
            worst_residual = fmax(worst_residual, fmax(fabs(ax[k] - b[k]), fabs(aty[k] - b[k])) / scale);
        /* a fresh model at the same rows: the band loops and a pattern of its own */
        if (lk_model_init(&F, L, err, sizeof err) == SX_OK) {
            lk_rows_eval(&F, q, NULL, theta);
            const int fresh = lk_factor(&F) == SX_OK && lk_solve_transposed(&F, b, yf) == SX_OK;
            if (fresh) /* (a solve needs the factorization's setup) */
                lk_solve(&F, b, xf);
            same_bits = same_bits && fresh && memcmp(x, xf, (size_t)n * sizeof *x) == 0 &&
                        memcmp(y, yf, (size_t)n * sizeof *y) == 0;
            lk_model_free(&F);
        }
    }
    sx_test_abs(worst_residual, 0.0, 1e-14, "pattern: A x = b and A^T y = b residuals");
    sx_test_true(same_bits, "pattern: the same bits as a fresh factorization at every state");
    sx_test_true(input_bits, "pattern: A x = e_in from the input row's position (%d of %d) "
                 "has the bits of the whole solve", M.solver.input_pos, n);
    sx_test_true(coefficients_zero && structural_zeros >= 4L * c->units * states,
                 "pattern: the structurally zero coefficients are zero (%ld angle coefficients "
                 "over %d states, expected 4 per unit at least: the pivots)",
                 structural_zeros, states);
    sx_test_true(M.solver.patterns >= 2 && M.solver.patterns <= states / 4,
                 "pattern: made again when the interchanges change (%ld patterns, %ld "
                 "factorizations, %d states)",
                 M.solver.patterns, M.solver.factorizations, states);
    printf("pattern: %d states, %ld factorizations, %ld patterns, residual %.3g\n", states,
           M.solver.factorizations, M.solver.patterns, worst_residual);
    free(q);
    lk_model_free(&M);
    sx_linkage_destroy(L);
    free(c);
}

int main(void)
{
    test_band_solves();
    test_case_band();
    test_band_pattern();
    test_redundant();
    test_loads_and_inputs();
    test_pendulum();
    test_four_bar();
    test_slider_crank();
    return sx_test_summary("test_linkage_solver");
}
