/* test_odesim.c -- the ODE multibody model on its own: joints hold, i_11 stays on the Y
 * axis, the K0 equation, statics, every N from 1 to 8, determinism, self-convergence.
 * Nothing here uses the analytic solver (that comparison is the compare module's). */
#include "odesim.h"
#include "sx_test.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* Joint separation: the one-step drift of the hinge points before ERP pulls them back,
 * O(dt^2) (measured 1.4e-5 m at dt = 1e-3, 8.6e-7 m at 2.5e-4 on the paper case):
 * bound SEPARATION_PER_DT2 * dt^2 with 40 % headroom. */
#define SEPARATION_PER_DT2 20.0 /* m/s^2: 2e-5 m at dt = 1e-3 */
/* Massive K0: F + f_y(on K0 by b_1) - m_K0 a_y is exact in one ODE step up to the
 * CFM slip and rounding; forces here reach 7e3 N. */
#define K0_RESIDUAL_TOL 1e-6 /* N */
/* Statics: the chain at rest must keep theta to rounding of a 0.25 s run. */
#define STATIC_THETA_TOL 1e-10 /* rad */
#define STATIC_OMEGA_TOL 1e-8  /* rad/s */
/* Statics forces of 10-40 N: the CFM warm-up transient (1e-7 N at steps 3-4) times the
 * factor 4 of the warm-up extrapolation to row 0 (measured 1.07e-6 N there). */
#define STATIC_FORCE_TOL 1e-5 /* N */
/* Energy: the work of the loads against the kinetic energy, leapfrog-read; measured
 * 3e-6 on the paper case at dt = 1e-4 (the stiff last millisecond), O(dt^2). */
#define ENERGY_TOL 2e-5
/* Self-convergence: observed order of theta and of |f_k1| between dt, dt/2, dt/4;
 * second order expected, measured 1.99-2.00. */
#define ORDER_MIN 1.85

static void load_case(const char *name, sx_case *c)
{
    char path[1024], err[SX_ERRLEN];
    snprintf(path, sizeof path, "%s/cases/%s", SX_DATA_DIR, name);
    if (sx_case_read(path, c, err, sizeof err) != SX_OK) {
        fprintf(stderr, "%s\n", err);
        exit(1);
    }
}

static sx_result *run(const sx_case *c, const sx_topology *topo, const sx_odesim_options *o,
                      sx_odesim_stats *stats)
{
    char err[SX_ERRLEN];
    sx_result *r = sx_result_create(topo);
    sx_status st = sx_odesim_run(c, topo, o, r, stats, err, sizeof err);
    if (st != SX_OK) {
        fprintf(stderr, "%s: %s\n", c->path, err);
        exit(1);
    }
    return r;
}

static int joint_index(const sx_topology *topo, const char *name)
{
    for (int j = 0; j < topo->joint_count; j++) {
        if (strcmp(topo->joints[j].name, name) == 0) {
            return j;
        }
    }
    fprintf(stderr, "no joint %s\n", name);
    exit(1);
}

/* Every joint holds and i_11 stays on the Y axis, both K0 variants, three dt. */
static void test_joints_hold(const char *name)
{
    sx_case c;
    load_case(name, &c);
    sx_topology *topo = sx_topology_create(c.units);
    const double dts[] = {1e-3, 2.5e-4, 1e-4};
    for (size_t i = 0; i < sizeof dts / sizeof dts[0]; i++) {
        sx_odesim_options o = sx_odesim_default_options();
        o.dt = dts[i];
        sx_odesim_stats s;
        sx_result *r = run(&c, topo, &o, &s);
        const double bound = SEPARATION_PER_DT2 * o.dt * o.dt;
        sx_test_true(s.max_separation <= bound, "%s dt %g: separation %g m (%s) <= %g", name,
                     o.dt, s.max_separation, topo->joints[s.max_separation_joint].name, bound);
        sx_test_true(s.max_axis_offset <= bound, "%s dt %g: i_11 off the Y axis by %g m <= %g",
                     name, o.dt, s.max_axis_offset, bound);
        double worst_x = 0.0; /* also from the written rows */
        for (size_t k = 0; k < r->rows; k++) {
            worst_x = fmax(worst_x, fabs(sx_result_hinge(r, k, sx_point_top(c.units, 0))[SX_HX]));
        }
        sx_test_true(worst_x <= bound, "%s dt %g: hinges.csv i_11_x up to %g", name, o.dt, worst_x);
        sx_test_abs(s.max_z, 0.0, 1e-12, "%s dt %g: out-of-plane drift", name, o.dt);
        sx_test_abs(s.max_tilt, 0.0, 1e-12, "%s dt %g: tilt", name, o.dt);
        sx_test_true(s.messages == 0, "%s dt %g: %ld ODE messages (%s)", name, o.dt, s.messages,
                     s.last_message);
        sx_test_true(s.stop_reason == SX_ODESIM_STOP_THETA, "%s: stops at theta_stop", name);
        sx_test_abs(r->theta[r->rows - 1], c.theta_stop, 1e-15, "%s: stop row theta", name);
        sx_result_destroy(r);
    }
    sx_topology_destroy(topo);
}

/* Massive K0: the Y force on K0 by b_1 is m_K0 a_y - F, i.e. the force on b_1 by K0 is
 * F - m_K0 a_y (checked inside every step, and on the written rows with a_y of i_11). */
static void test_k0_equation(void)
{
    sx_case c;
    load_case("slider-mass.ini", &c);
    sx_topology *topo = sx_topology_create(c.units);
    sx_odesim_options o = sx_odesim_default_options();
    sx_odesim_stats s;
    sx_result *r = run(&c, topo, &o, &s);
    sx_test_abs(s.k0_residual_max, 0.0, K0_RESIDUAL_TOL, "K0: F + f_y - m a_y per step");
    const int i11 = joint_index(topo, "i_11");
    double worst = 0.0;
    for (size_t k = 0; k < r->rows; k++) {
        /* K0 moves with i_11; on the grid the interpolation is exact for this identity */
        double ay = sx_result_hinge(r, k, sx_point_top(c.units, 0))[SX_HAY];
        double fy = sx_result_force(r, k, i11)[1];
        worst = fmax(worst, fabs(fy - (c.slider_force - c.slider_mass * ay)));
    }
    /* i_11's acceleration is b_1's point's, K0's only to O(dt^2) joint drift: looser */
    sx_test_true(worst <= 1e-3, "K0 on the grid: |f_y - (F - m a_y)| = %g N <= 1e-3", worst);
    sx_result_destroy(r);

    /* massless K0: the force on b_1 at i_11 has y = F exactly */
    load_case("paper.ini", &c);
    r = run(&c, topo, &o, &s);
    worst = 0.0;
    for (size_t k = 0; k < r->rows; k++) {
        worst = fmax(worst, fabs(sx_result_force(r, k, i11)[1] - c.slider_force));
    }
    sx_test_abs(worst, 0.0, 1e-9, "massless K0: f_y(i_11) = F");
    sx_result_destroy(r);
    sx_topology_destroy(topo);
}

/* Static equilibrium (theta = pi/2, F = -40 N on K0, P_i = (-10, 0) at i_42). Free-body
 * diagram of the whole chain, moments about O = j_11: the K0 force on b_1 at i_11 (0, h)
 * is (Kx, F) (massless K0: its Y balance), so -h Kx - h P_ix = 0 -> Kx = -P_ix = 10 N;
 * forces: j_11 (on a_1 by ground) = (-Kx - P_ix, -F) = (0, 40) N; prism_x = Kx = 10 N.
 * Pole b_4 carries loads only at k_4 and i_32 (j_42 is free): a two-force member, so
 * the pivot force on a_4 by b_4 lies along b_4 (-45 deg); moments of a_4 about j_32:
 * (l/2) u_a x f_k + l u_a x P_i = 0 gives f_k4 = (10, -10) N. */
static void test_statics(void)
{
    sx_case c;
    load_case("static-equilibrium.ini", &c);
    sx_topology *topo = sx_topology_create(c.units);
    sx_odesim_options o = sx_odesim_default_options();
    sx_odesim_stats s;
    sx_result *r = run(&c, topo, &o, &s);
    sx_test_true(s.stop_reason == SX_ODESIM_STOP_T_END, "statics: runs to t_end");
    const int j11 = joint_index(topo, "j_11"), i11 = joint_index(topo, "i_11"),
              k4 = joint_index(topo, "k_4");
    for (size_t k = 0; k < r->rows; k++) {
        sx_test_abs(r->theta[k], c.theta0, STATIC_THETA_TOL, "statics row %zu: theta", k);
        sx_test_abs(r->omega[k], 0.0, STATIC_OMEGA_TOL, "statics row %zu: omega", k);
        const double *f = sx_result_force(r, k, j11);
        sx_test_abs(f[0], 0.0, STATIC_FORCE_TOL, "statics row %zu: j_11 fx", k);
        sx_test_abs(f[1], -c.slider_force, STATIC_FORCE_TOL, "statics row %zu: j_11 fy", k);
        f = sx_result_force(r, k, i11);
        sx_test_abs(f[0], -c.tip_force_i[0], STATIC_FORCE_TOL, "statics row %zu: i_11 fx", k);
        sx_test_abs(f[1], c.slider_force, STATIC_FORCE_TOL, "statics row %zu: i_11 fy", k);
        sx_test_abs(r->prism_x[k], -c.tip_force_i[0], STATIC_FORCE_TOL, "statics row %zu: prism_x", k);
        f = sx_result_force(r, k, k4);
        sx_test_abs(f[0], 10.0, STATIC_FORCE_TOL, "statics row %zu: k_4 fx", k);
        sx_test_abs(f[1], -10.0, STATIC_FORCE_TOL, "statics row %zu: k_4 fy", k);
    }
    sx_result_destroy(r);
    sx_topology_destroy(topo);
}

/* N = 1..8 build and run (a short piece of the paper's motion), joints hold, energy. */
static void test_units(void)
{
    for (int n = 1; n <= 8; n++) {
        sx_case c;
        load_case("paper.ini", &c);
        c.units = n;
        c.theta0 = 2.5;
        c.omega0 = -1.0;
        c.t_end = 0.1;
        char err[SX_ERRLEN];
        if (sx_case_validate(&c, err, sizeof err) != SX_OK) {
            fprintf(stderr, "%s\n", err);
            exit(1);
        }
        sx_topology *topo = sx_topology_create(n);
        sx_odesim_options o = sx_odesim_default_options();
        sx_odesim_stats s;
        sx_result *r = run(&c, topo, &o, &s);
        sx_test_true(r->rows == 101 || (s.stop_reason == SX_ODESIM_STOP_THETA && r->rows > 10),
                     "N = %d: %zu rows (100 samples + t_end, or an earlier theta_stop)", n,
                     r->rows);
        /* short chains spin faster (N = 1 reaches theta_stop at 11 rad/s): 2x the bound */
        const double bound = 2.0 * SEPARATION_PER_DT2 * o.dt * o.dt;
        sx_test_true(s.max_separation <= bound, "N = %d: separation %g <= %g", n,
                     s.max_separation, bound);
        sx_test_abs(s.energy_residual, 0.0, ENERGY_TOL, "N = %d: energy residual", n);
        sx_test_true(r->theta[r->rows - 1] < c.theta0, "N = %d: deploys", n);
        sx_result_destroy(r);
        sx_topology_destroy(topo);
    }
}

/* Two runs give bit-identical results. */
static void test_determinism(void)
{
    sx_case c;
    load_case("tip-load.ini", &c);
    c.t_end = 0.5;
    sx_topology *topo = sx_topology_create(c.units);
    sx_odesim_options o = sx_odesim_default_options();
    sx_odesim_stats s1, s2;
    sx_result *a = run(&c, topo, &o, &s1);
    sx_result *b = run(&c, topo, &o, &s2);
    sx_test_true(a->rows == b->rows, "determinism: %zu vs %zu rows", a->rows, b->rows);
    if (a->rows == b->rows) {
        size_t n = a->rows;
        size_t hp = (size_t)topo->point_count * SX_HINGE_FIELDS, fj = (size_t)topo->joint_count * 2;
        int same = memcmp(a->t, b->t, n * sizeof(double)) == 0 &&
                   memcmp(a->theta, b->theta, n * sizeof(double)) == 0 &&
                   memcmp(a->omega, b->omega, n * sizeof(double)) == 0 &&
                   memcmp(a->delta, b->delta, n * sizeof(double)) == 0 &&
                   memcmp(a->hinge, b->hinge, n * hp * sizeof(double)) == 0 &&
                   memcmp(a->force, b->force, n * fj * sizeof(double)) == 0 &&
                   memcmp(a->prism_x, b->prism_x, n * sizeof(double)) == 0;
        sx_test_true(same, "determinism: bit-identical (last theta %.17g vs %.17g)",
                     a->theta[n - 1], b->theta[n - 1]);
    }
    sx_result_destroy(a);
    sx_result_destroy(b);
    sx_topology_destroy(topo);
}

/* Max over common grid rows (without the stop rows) of |theta| and |f_k1| differences. */
static void differences(const sx_result *a, const sx_result *b, int joint, double *dtheta,
                        double *dforce)
{
    size_t n = (a->rows < b->rows ? a->rows : b->rows) - 1;
    *dtheta = *dforce = 0.0;
    for (size_t k = 0; k < n; k++) {
        *dtheta = fmax(*dtheta, fabs(a->theta[k] - b->theta[k]));
        const double *fa = sx_result_force(a, k, joint), *fb = sx_result_force(b, k, joint);
        *dforce = fmax(*dforce, hypot(fa[0] - fb[0], fa[1] - fb[1]));
    }
}

/* Self-convergence at dt, dt/2, dt/4: order log2(|q_dt - q_dt/2| / |q_dt/2 - q_dt/4|). */
static void test_self_convergence(const char *name)
{
    sx_case c;
    load_case(name, &c);
    /* The whole run: in its slow first half the forces' truncation error is below the
     * model's noise floor (~1e-6 of the force, README-odesim.md), so only the full run
     * up to the stiff end near theta_stop measures an order. */
    sx_topology *topo = sx_topology_create(c.units);
    sx_result *r[3];
    const int k1 = joint_index(topo, "k_1");
    for (int i = 0; i < 3; i++) {
        sx_odesim_options o = sx_odesim_default_options();
        o.dt = 4e-4 / (double)(1 << i);
        sx_odesim_stats s;
        r[i] = run(&c, topo, &o, &s);
    }
    double th01, f01, th12, f12;
    differences(r[0], r[1], k1, &th01, &f01);
    differences(r[1], r[2], k1, &th12, &f12);
    const double order_theta = log2(th01 / th12), order_force = log2(f01 / f12);
    sx_test_true(order_theta >= ORDER_MIN, "%s: theta order %.3f (%g, %g) >= %g", name,
                 order_theta, th01, th12, ORDER_MIN);
    sx_test_true(order_force >= ORDER_MIN, "%s: k_1 force order %.3f (%g, %g) >= %g", name,
                 order_force, f01, f12, ORDER_MIN);
    for (int i = 0; i < 3; i++) {
        sx_result_destroy(r[i]);
    }
    sx_topology_destroy(topo);
}

/* A solver breakdown is an error return with step and time, never an abort. */
static void test_breakdown(void)
{
    sx_case c;
    load_case("paper.ini", &c);
    sx_topology *topo = sx_topology_create(c.units);
    sx_odesim_options o = sx_odesim_default_options();
    sx_result *r;
    sx_odesim_stats s;
    char err[SX_ERRLEN] = "";
    sx_status st;
#ifndef __SANITIZE_ADDRESS__
    /* (Under ASan skipped: after an ODE error the world is leaked on purpose, see
     * README-odesim.md; the CLI test still checks the exit status.) */
    o.cfm = 0.0; /* singular: the planar hinges' out-of-plane rows are redundant */
    r = sx_result_create(topo);
    st = sx_odesim_run(&c, topo, &o, r, &s, err, sizeof err);
    sx_test_true(st == SX_ERR_SOLVER, "cfm = 0: status %d (%s)", (int)st, err);
    sx_test_true(strstr(err, "step") != NULL && strstr(err, "t = ") != NULL,
                 "cfm = 0: message names step and time: %s", err);
    sx_result_destroy(r);
#endif
    /* options out of range */
    o = sx_odesim_default_options();
    o.erp = 1.5;
    r = sx_result_create(topo);
    st = sx_odesim_run(&c, topo, &o, r, &s, err, sizeof err);
    sx_test_true(st == SX_ERR_INPUT, "erp 1.5: SX_ERR_INPUT (%s)", err);
    sx_result_destroy(r);
    sx_topology_destroy(topo);
}

int main(void)
{
    test_joints_hold("paper.ini");
    test_joints_hold("slider-mass.ini");
    test_k0_equation();
    test_statics();
    test_units();
    test_determinism();
    test_self_convergence("paper.ini");
    test_self_convergence("paper-omega0.ini");
    test_breakdown();
    return sx_test_summary("test_odesim");
}
