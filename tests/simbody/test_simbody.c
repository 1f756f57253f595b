/* test_simbody.c -- the Simbody model on short runs: the sign convention of every joint
 * force against a static case derived by hand, K0's equation, the paper chain's spanning tree
 * and its start at theta0 to the ulp, a fast prescribed motion (Y momentum balance), the
 * options, compare's adapter (both integrators) and summary.json. */
#include "models.h"
#include "simbody_test_util.h"

#include <cjson/cJSON.h>

/* data/cases/static-equilibrium.ini: N = 4, l = 0.5, theta = pi/2, F = -40 N on K0 along
 * Y, P_i = (-10, 0) N at i_42; at rest, so statics alone (h = l sin(theta/2)):
 *  - whole chain, Y: the ground pin's force on a_1 balances F: j_11 = (0, 40) N;
 *  - moments about O: the guide's X force on K0 at (0, h), -h prism_x, and the tip load
 *    at (4p, h), -h (-10) = 10 h: prism_x = 10 N; whole chain, X: j_11_x = 10 - 10 = 0;
 *  - massless K0 passes the guide and F: i_11 (on b_1 by K0) = (10, -40) N;
 *  - b_4 carries forces at i_41 and k_4 only, so k_4 lies along b_4, direction
 *    (cos 45, -sin 45); a_4's moments about j_41: 10 l sin 45 (tip) - (l/2) s = 0, s =
 *    20 sin 45: k_4 (on a_4 by b_4) = (10, -10) N. */
static void test_statics(void)
{
    sx_case c;
    sx_test_load_case("static-equilibrium.ini", &c);
    sx_topology *topo = sx_topology_create(c.units);
    sx_simbody_stats s;
    sx_result *r = run_simbody(&c, topo, 0.0, &s);
    const int n = c.units;
    sx_test_true(s.run.stop_reason == SX_STOP_T_END, "statics: runs to t_end");
    sx_test_true(r->rows == 251, "statics: %zu rows (250 samples and the stop)", r->rows);
    sx_test_abs(r->t[r->rows - 1], c.t_end, 0.0, "statics: stop row at t_end");
    const double tol = 1e-9; /* N */
    for (size_t k = 0; k < r->rows; k++) {
        sx_test_abs(r->theta[k], c.theta0, 1e-12, "statics row %zu: theta", k);
        sx_test_abs(r->omega[k], 0.0, 1e-12, "statics row %zu: omega", k);
        const double *f = sx_result_force(r, k, sx_joint_ground(n));
        sx_test_abs(f[0], 0.0, tol, "statics row %zu: j_11 fx", k);
        sx_test_abs(f[1], 40.0, tol, "statics row %zu: j_11 fy", k);
        f = sx_result_force(r, k, sx_joint_slider(n));
        sx_test_abs(f[0], 10.0, tol, "statics row %zu: i_11 fx", k);
        sx_test_abs(f[1], -40.0, tol, "statics row %zu: i_11 fy", k);
        sx_test_abs(r->prism_x[k], 10.0, tol, "statics row %zu: prism_x", k);
        f = sx_result_force(r, k, sx_joint_pivot(n, 4));
        sx_test_abs(f[0], 10.0, tol, "statics row %zu: k_4 fx", k);
        sx_test_abs(f[1], -10.0, tol, "statics row %zu: k_4 fy", k);
        sx_test_abs(r->drive_force[k], -40.0, 0.0, "statics row %zu: drive_force", k);
        /* at rest the mechanism passes the tip load to its base (F is the base's own:
         * the drive's mount): base = P_i = (-10, 0) N, moment about O that of P_i at
         * (4p, h), 10 h */
        const double *b = sx_result_base(r, k);
        sx_test_abs(b[SX_BASE_FX], -10.0, tol, "statics row %zu: base_fx", k);
        sx_test_abs(b[SX_BASE_FY], 0.0, tol, "statics row %zu: base_fy", k);
        sx_test_abs(b[SX_BASE_MZ], 10.0 * c.pole_length * sin(0.25 * M_PI), tol,
                    "statics row %zu: base_mz", k);
    }
    sx_result_destroy(r);
    sx_topology_destroy(topo);
}

/* A massive K0 under gravity along -Y (the slider mobilizer and the K0 closure): K0's
 * equation along Y, m_K0 a_y = F + m_K0 g_y + f_y(on K0 by b_1) = F + m_K0 g_y - i_11_y,
 * on every row (i_11's acceleration is K0's). */
static void test_k0_equation(void)
{
    sx_case c;
    sx_test_load_case("slider-mass.ini", &c);
    c.gravity[1] = -9.81;
    c.t_end = 0.05;
    sx_topology *topo = sx_topology_create(c.units);
    sx_simbody_stats s;
    sx_result *r = run_simbody(&c, topo, 0.0, &s);
    for (size_t k = 0; k < r->rows; k++) {
        const double ay = sx_result_hinge(r, k, sx_point_top(c.units, 0))[SX_HAY];
        const double fy = sx_result_force(r, k, sx_joint_slider(c.units))[1];
        sx_test_abs(c.slider_mass * ay, c.slider_force + c.slider_mass * c.gravity[1] - fy,
                    1e-8, "K0 row %zu: m a_y = F + m g - i_11_y", k);
    }
    sx_test_true(s.run.max_separation <= 1e-10, "K0: constraint violation %g m",
                 s.run.max_separation);
    sx_result_destroy(r);
    sx_topology_destroy(topo);
}

/* Every key of the case format is modelled (motion mode included): nothing to refuse; bad
 * options are. */
static void test_options(void)
{
    sx_case c;
    sx_test_load_case("paper.ini", &c);
    char err[SX_ERRLEN] = "";
    sx_test_true(sx_simbody_check_case(&c, err, sizeof err) == SX_OK, "paper case supported");
    sx_test_load_case("paper-smooth.ini", &c);
    sx_test_true(sx_simbody_check_case(&c, err, sizeof err) == SX_OK, "motion mode supported");
    sx_simbody_options o = sx_simbody_default_options();
    sx_test_abs(o.accuracy, 1e-10, 0.0, "default accuracy");
    sx_test_true(o.integrator == SX_SIMBODY_RKM, "default integrator rkm");
    const double bad[] = {0.0, -1e-8, 1e-15, 1.0, NAN, INFINITY};
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        o.accuracy = bad[i];
        sx_test_true(sx_simbody_options_validate(&o, err, sizeof err) == SX_ERR_INPUT,
                     "accuracy %g refused", bad[i]);
    }
    sx_topology *topo = sx_topology_create(c.units);
    sx_result *r = sx_result_create(topo);
    sx_simbody_stats s;
    sx_test_true(sx_simbody_run(&c, topo, &o, r, &s, err, sizeof err) == SX_ERR_INPUT &&
                     r->rows == 0 && strstr(err, "accuracy") != NULL,
                 "a run with a bad accuracy refused, no row: %s", err);
    sx_simbody_integrator in;
    sx_test_true(sx_simbody_integrator_parse("cpodes", &in) && in == SX_SIMBODY_CPODES, "cpodes");
    sx_test_true(!sx_simbody_integrator_parse("euler", &in), "euler unknown");
    sx_result_destroy(r);
    sx_topology_destroy(topo);
}

/* compare's adapter on a short N = 1 run, both integrators: its info and summary.json;
 * CPodes within its looser accuracy of RK-Merson. */
static void test_compare_adapter(void)
{
    sx_case c;
    sx_test_load_case("units-1.ini", &c);
    c.t_end = 0.1;
    sx_topology *topo = sx_topology_create(c.units);
    sx_result *rk = sx_result_create(topo), *cp = sx_result_create(topo);
    sx_compare_run_info info;
    cJSON *summary = NULL;
    char err[SX_ERRLEN];
    sx_status st = sx_compare_model_simbody(&c, topo, 1e-10, "rkm", rk, &info, &summary, err,
                                            sizeof err);
    sx_test_true(st == SX_OK, "adapter rkm: %s", st == SX_OK ? "" : err);
    sx_test_true(info.label[0] == '\0', "the adapter leaves the label to the study: '%s'",
                 info.label);
    sx_test_abs(info.dt, 0.0, 0.0, "adaptive: dt 0");
    sx_test_abs(info.t_stop, 0.1, 0.0, "t_stop = t_end");
    sx_test_true(!info.stopped_at_theta && info.steps > 0 && info.wall_time_s > 0.0,
                 "stopped at t_end after %ld steps", info.steps);
    sx_test_true(info.constraint_separation <= 1e-10, "separation %g", info.constraint_separation);
    sx_test_true(info.energy_residual <= 1e-9, "energy residual %g", info.energy_residual);
    const cJSON *model = cJSON_GetObjectItem(summary, "model");
    sx_test_true(cJSON_IsString(model) && strcmp(model->valuestring, "simbody") == 0,
                 "summary model");
    const cJSON *stop = cJSON_GetObjectItem(summary, "stop");
    sx_test_true(cJSON_GetObjectItem(stop, "row") != NULL &&
                     cJSON_GetObjectItem(stop, "row")->valuedouble == (double)(rk->rows - 1),
                 "summary stop row");
    cJSON_Delete(summary);
    st = sx_compare_model_simbody(&c, topo, 1e-8, "cpodes", cp, &info, NULL, err, sizeof err);
    sx_test_true(st == SX_OK, "adapter cpodes: %s", st == SX_OK ? "" : err);
    {   /* the study's label of a variant other than the main one (rkm) */
        const sx_compare_rung rung = {"cpodes", 1e-8};
        sx_compare_run_info ri;
        sx_result *again = sx_result_create(topo);
        sx_status s2 = sx_compare_engine_run_one(sx_compare_engine_find("simbody"), &c, topo,
                                                 &rung, again, &ri, NULL, err, sizeof err);
        sx_test_true(s2 == SX_OK && strcmp(ri.label, "simbody-cpodes-acc1e-08") == 0,
                     "run_one label %s", ri.label);
        sx_result_destroy(again);
    }
    sx_test_true(cp->rows == rk->rows, "cpodes rows %zu vs %zu", cp->rows, rk->rows);
    for (size_t k = 0; k < cp->rows && k < rk->rows; k++) {
        sx_test_abs(cp->theta[k], rk->theta[k], 1e-5, "cpodes row %zu theta", k);
    }
    sx_test_true(sx_compare_model_simbody(&c, topo, 1e-8, "euler", cp, &info, NULL, err,
                                          sizeof err) == SX_ERR_INPUT,
                 "unknown variant refused");
    sx_result_destroy(rk);
    sx_result_destroy(cp);
    sx_topology_destroy(topo);
}

/* Every case is the case's linkage: the paper chain's spanning tree is the chain of
 * docs/model.md (a_1 on the ground at j_11, b_t on a_t at k_t, a_(t+1) on b_t at j_t2; the
 * top hinges i_t2 close the loops; the massless K0 no body), written out here by hand. */
static void test_chain_tree(void)
{
    sx_case c;
    sx_test_load_case("paper.ini", &c);
    c.t_end = 0.01;
    sx_topology *topo = sx_topology_create(c.units);
    sx_simbody_stats s;
    sx_result *r = run_simbody(&c, topo, 0.0, &s);
    sx_test_true(s.linkage_model == 1, "paper case: built from its linkage (%d)", s.linkage_model);
    const char *chain = "a_1 on ground: Pin(j_11); b_1 on a_1: Pin(k_1); a_2 on b_1: Pin(j_12); "
                        "b_2 on a_2: Pin(k_2); a_3 on b_2: Pin(j_22); b_3 on a_3: Pin(k_3); "
                        "a_4 on b_3: Pin(j_32); b_4 on a_4: Pin(k_4); K0 not a body: b_1's "
                        "i_11 on ground's line (PointInPlane)";
    sx_test_true(strcmp(s.tree, chain) == 0, "paper case tree: '%s'", s.tree);
    /* the first row is the assembled start, theta0 to the ulp: Integrator::initialize's
     * forced projection had moved it by 40 ulps (1.8e-14 rad), which grew to 1.9e-12 rad by
     * the stop at accuracy 1e-12 */
    sx_test_true(fabs(r->theta[0] - c.theta0) <= nextafter(c.theta0, 4.0) - c.theta0,
                 "paper case: theta(0) = theta0 to 1 ulp (off by %.3g rad)",
                 r->theta[0] - c.theta0);
    sx_result_destroy(r);
    sx_topology_destroy(topo);
}

/* A fast prescribed motion (the paper chain closed in T = 0.04 s, cycloidal: up to
 * 147 rad/s), with units of their own (unit 4's poles 1e-6 lighter) and equal ones: theta
 * follows the profile (sx_motion_eval), and on every row the chain's Y momentum balance
 * holds: j_11_fy + F = sum (m_a + m_b) a_y(k_t) (the pivots are the poles' centres of mass;
 * the guide pushes along X only), which ties the drive force and the ground's reaction
 * of the drive at its site to the kinematics. Integrated with the drive's force at its site,
 * the steps shrank without end near t = 0.01 s (SX_ERR_SOLVER). */
static void test_fast_motion(void)
{
    /* under memcheck the units of their own alone: every case runs the same linkage model */
    for (int own = sx_test_under_valgrind() ? 1 : 0; own <= 1; own++) {
        sx_case c;
        sx_test_load_case("paper.ini", &c);
        c.drive_mode = SX_DRIVE_MOTION;
        c.motion_profile = SX_MOTION_CYCLOIDAL;
        c.motion_time = 0.04;
        c.slider_force = 0.0;
        if (own) {
            struct sx_unit_section *u = &c.unit_sections[c.unit_section_count++];
            memset(u, 0, sizeof *u);
            u->unit = 4;
            u->given = (1u << SX_UNIT_KEY_A_MASS) | (1u << SX_UNIT_KEY_B_MASS);
            u->value[SX_UNIT_KEY_A_MASS] = u->value[SX_UNIT_KEY_B_MASS] = 1.0 - 1e-6;
        }
        sx_topology *topo = sx_topology_create(c.units);
        sx_simbody_options o = sx_simbody_default_options();
        sx_simbody_stats s;
        sx_result *r = sx_result_create(topo);
        char err[SX_ERRLEN] = "";
        const sx_status st = sx_simbody_run(&c, topo, &o, r, &s, err, sizeof err);
        sx_test_true(st == SX_OK, "fast motion (%s units): %s", own ? "own" : "equal", err);
        sx_test_true(st != SX_OK || r->rows == 41, "fast motion: %zu rows", r->rows);
        double peak = 0.0;
        for (size_t k = 0; st == SX_OK && k < r->rows; k++) {
            peak = fmax(peak, fabs(r->drive_force[k]));
        }
        for (size_t k = 0; st == SX_OK && k < r->rows; k++) {
            double th, w, d;
            sx_motion_eval(&c, r->t[k], &th, &w, &d);
            sx_test_abs(r->theta[k], th, 1e-9, "fast motion row %zu: theta on the profile", k);
            double may = 0.0;
            for (int t = 1; t <= c.units; t++) {
                sx_unit_geometry g;
                sx_case_unit(&c, t, &g);
                may += (g.a_mass + g.b_mass) * sx_result_hinge(r, k, sx_point_pivot(c.units, t))[SX_HAY];
            }
            const double fy = sx_result_force(r, k, sx_joint_ground(c.units))[1];
            sx_test_abs(fy + r->drive_force[k], may, 1e-8 * peak,
                        "fast motion row %zu: j_11_fy + F = sum m a_y", k);
        }
        sx_test_true(st != SX_OK || peak > 1.0, "fast motion: drive force %g N", peak);
        sx_result_destroy(r);
        sx_topology_destroy(topo);
    }
}

int main(void)
{
    test_statics();
    test_k0_equation();
    test_chain_tree();
    test_fast_motion();
    test_options();
    test_compare_adapter();
    return sx_test_summary("test_simbody");
}
