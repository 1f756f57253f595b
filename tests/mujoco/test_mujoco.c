/* test_mujoco.c -- the MuJoCo model on short runs: the sign convention against a static
 * case solved by hand, the rows of a run (grid, stop row, a t_end between steps), the
 * refusals (case keys, options, the step rule), each integrator, determinism, the
 * interrupt. */
#include "mujoco_test_util.h"

#include <mujoco/mujoco.h> /* the process-global hooks, to check they are restored */
#include <signal.h>

/* One unit (N = 1, l = 0.5 m) at theta = pi/2, F = -40 N on K0 and P_i = (-40, 0) N at
 * i_12, no gravity: Q = F (l/2) cos(theta/2) - P_ix N (l/2) sin(theta/2) = 0, at rest.
 * By hand, with p = h = l / sqrt(2):
 *  K0 (massless): F e_y + (prism_x, 0) - f_i11 = 0, so f_i11 = (prism_x, F).
 *  b_1 (forces: f_i11 at i_11, -f_k1 at k_1; j_12 free), moments about k_1:
 *    r = i_11 - k_1 = (-p/2, h/2): r_x f_y - r_y f_x = (p/2) 40 - (h/2) f_x = 0,
 *    f_x = 40 p / h = 40 N; forces: f_k1 = f_i11 = (40, -40) N (on a_1 by b_1).
 *  a_1 (f_j11 at j_11, f_k1, P_i at i_12): f_j11 = -f_k1 - P_i = (0, 40) N; moments
 *    about k_1: (-p/2) 40 + (h/2) 40 = 0, as it must.
 *  prism_x = f_i11_x = 40 N. */
static void test_static_by_hand(void)
{
    static const char text[] = "[mechanism]\nunits = 1\npole_length = 0.5\npole_radius = 0.002\n"
                               "pole_mass = 1.0\n[load]\nslider_force = -40\ntip_force_i_x = -40\n"
                               "[initial]\ntheta = 1.5707963267948966\n[run]\ntheta_stop = 0.1\n"
                               "t_end = 0.05\n";
    sx_case c;
    char err[SX_ERRLEN];
    sx_test_true(sx_case_parse_text("static", text, sizeof text - 1, &c, err, sizeof err) == SX_OK,
                 "static case: %s", err);
    sx_topology *topo = sx_topology_create(1);
    sx_mujoco_options o = sx_mujoco_default_options();
    sx_mujoco_stats s;
    sx_result *r = run_mujoco(&c, topo, &o, &s);
    const struct {
        int joint;
        double fx, fy;
    } want[] = {{sx_joint_pivot(1, 1), 40.0, -40.0},
                {sx_joint_slider(1), 40.0, -40.0},
                {sx_joint_ground(1), 0.0, 40.0}};
    double worst_theta = 0.0;
    for (size_t k = 0; k < r->rows; k++) {
        worst_theta = fmax(worst_theta, fabs(r->theta[k] - c.theta0));
        for (size_t i = 0; i < 3; i++) {
            const double *f = sx_result_force(r, k, want[i].joint);
            sx_test_abs(f[0], want[i].fx, 1e-6, "static row %zu: %s fx", k,
                        topo->joints[want[i].joint].name);
            sx_test_abs(f[1], want[i].fy, 1e-6, "static row %zu: %s fy", k,
                        topo->joints[want[i].joint].name);
        }
        sx_test_abs(r->prism_x[k], 40.0, 1e-6, "static row %zu: prism_x", k);
        sx_test_abs(r->drive_force[k], -40.0, 0.0, "static row %zu: drive_force", k);
    }
    sx_test_true(worst_theta < 1e-10, "static: theta stays, off by %g rad", worst_theta);
    sx_test_true(s.run.stop_reason == SX_STOP_T_END && r->rows == 51,
                 "static: 50 grid rows and the t_end row, got %zu", r->rows);
    sx_result_destroy(r);
    sx_topology_destroy(topo);
}

/* The paper case up to t_end, its topology and the analytic reference. */
static sx_result *short_paper(sx_case *c, double t_end, sx_topology **topo)
{
    sx_test_load_case("paper.ini", c);
    c->t_end = t_end;
    *topo = sx_topology_create(c->units);
    return run_analytic(c, *topo);
}

/* The rows of a short run: the sample grid, then the stop row at t_end; one run per
 * integrator, each deterministic; a step of several sample intervals interpolates. */
static void test_rows_and_integrators(void)
{
    sx_case c;
    sx_topology *topo;
    sx_result *ref = short_paper(&c, 0.02, &topo);
    for (int i = 0; i < 3; i++) {
        sx_mujoco_options o = sx_mujoco_default_options();
        o.integrator = (sx_mujoco_integrator)i;
        sx_mujoco_stats s1, s2;
        sx_result *a = run_mujoco(&c, topo, &o, &s1), *b = run_mujoco(&c, topo, &o, &s2);
        const char *name = sx_mujoco_integrator_name(o.integrator);
        sx_test_true(a->rows == 21 && s1.run.steps == 80, "%s: %zu rows, %ld steps", name, a->rows,
                     s1.run.steps);
        sx_test_true(s1.stop_steps == 0, "%s: t_end on a step is that step's row (%ld more)",
                     name, s1.stop_steps);
        for (size_t k = 0; k + 1 < a->rows; k++) {
            sx_test_abs(a->t[k], sx_sample_time(&c, (long)k), 0.0, "%s: row %zu time", name, k);
        }
        sx_test_abs(a->t[a->rows - 1], 0.02, 0.0, "%s: stop row at t_end", name);
        sx_test_true(memcmp(a->force, b->force, a->rows * (size_t)topo->joint_count * 2 *
                                                    sizeof(double)) == 0 &&
                         memcmp(a->theta, b->theta, a->rows * sizeof(double)) == 0,
                     "%s: two runs agree bit for bit", name);
        /* early in the run every integrator is close (the stiff end separates them) */
        const run_errors e = errors_against(ref, a, topo);
        sx_test_true(e.theta < 1e-6 && e.force < 1e-3, "%s: theta %g rad, forces %g of peak",
                     name, e.theta, e.force);
        sx_result_destroy(a);
        sx_result_destroy(b);
    }
    /* dt = 2 sample intervals: the odd rows are interpolated halfway */
    sx_mujoco_options o = sx_mujoco_default_options();
    o.dt = 2e-3;
    sx_mujoco_stats s;
    sx_result *r = run_mujoco(&c, topo, &o, &s);
    sx_test_true(r->rows == 21 && s.run.steps == 10, "dt 2e-3: %zu rows, %ld steps", r->rows,
                 s.run.steps);
    sx_test_abs(r->theta[1], 0.5 * (r->theta[0] + r->theta[2]), 1e-15, "dt 2e-3: row 1 halfway");
    sx_result_destroy(r);
    sx_result_destroy(ref);
    sx_topology_destroy(topo);
}

/* t_end between two steps (dt 1e-3, t_end 20.5 ms): the stop row is one step of 0.5 ms
 * from the state at 20 ms, not an interpolation. Against the analytic row at t_end, RK4:
 * theta 9e-12 rad, positions 5e-12 of peak (linear interpolation: 2.4e-8, 4.6e-8); Euler
 * and implicit as good as their own grid rows (1.9e-6 rad). */
static void test_stop_between_steps(void)
{
    sx_case c;
    sx_topology *topo;
    sx_result *ref = short_paper(&c, 0.0205, &topo);
    const double theta_tol[3] = {1e-10, 1e-5, 1e-5}, kin_tol[3] = {1e-10, 1e-4, 1e-4};
    for (int i = 0; i < 3; i++) {
        sx_mujoco_options o = sx_mujoco_default_options();
        o.dt = 1e-3;
        o.integrator = (sx_mujoco_integrator)i;
        const char *name = sx_mujoco_integrator_name(o.integrator);
        sx_mujoco_stats s;
        sx_result *r = run_mujoco(&c, topo, &o, &s);
        const run_errors e = stop_row_errors(ref, r, topo);
        sx_test_true(s.run.stop_reason == SX_STOP_T_END && r->rows == 22 && s.run.steps == 21 &&
                         s.stop_steps == 1,
                     "%s t_end 20.5 ms: %zu rows, %ld steps, %ld to the stop", name, r->rows,
                     s.run.steps, s.stop_steps);
        sx_test_abs(r->t[r->rows - 1], 0.0205, 0.0, "%s: the stop row at t_end", name);
        sx_test_true(e.theta <= theta_tol[i] && e.position <= kin_tol[i],
                     "%s: the t_end row off the analytic one by %g rad, positions %g of peak",
                     name, e.theta, e.position);
        sx_result_destroy(r);
    }
    sx_result_destroy(ref);
    sx_topology_destroy(topo);
}

/* Refusals: a case key the engine does not model, options out of range, the step rule. */
static void test_refusals(void)
{
    sx_case c;
    sx_test_load_case("paper.ini", &c);
    sx_topology *topo = sx_topology_create(c.units);
    char err[SX_ERRLEN] = "";
    sx_mujoco_options o = sx_mujoco_default_options();
    sx_mujoco_stats s;
    sx_case m = c;
    m.drive_mode = SX_DRIVE_MOTION;
    m.motion_time = 1.0;
    sx_test_true(sx_mujoco_check_case(&m, err, sizeof err) == SX_ERR_INPUT &&
                     strcmp(err, "mujoco: [drive] mode = motion is not supported by this engine") == 0,
                 "motion mode refused: %s", err);
    sx_result *r = sx_result_create(topo);
    sx_test_true(sx_mujoco_run(&m, topo, &o, r, &s, err, sizeof err) == SX_ERR_INPUT && r->rows == 0,
                 "the run refuses motion mode too: %s", err);
    sx_test_true(sx_mujoco_check_case(&c, err, sizeof err) == SX_OK, "force mode accepted");
    o.dt = -1.0;
    sx_test_true(sx_mujoco_run(&c, topo, &o, r, &s, err, sizeof err) == SX_ERR_INPUT &&
                     strstr(err, "mujoco: dt") != NULL,
                 "dt < 0 refused: %s", err);
    o = sx_mujoco_default_options();
    o.integrator = (sx_mujoco_integrator)7;
    sx_test_true(sx_mujoco_options_validate(&o, err, sizeof err) == SX_ERR_INPUT,
                 "integrator 7 refused: %s", err);
    sx_test_true(sx_mujoco_dt_check(&c, 3e-4, err, sizeof err) == SX_ERR_INPUT &&
                     strstr(err, "--dt: 0.0003 s does not divide") != NULL,
                 "dt 3e-4 breaks the step rule: %s", err);
    sx_test_true(sx_mujoco_dt_check(&c, 2.5e-4, err, sizeof err) == SX_OK &&
                     sx_mujoco_dt_check(&c, 2e-3, err, sizeof err) == SX_OK,
                 "dt 2.5e-4 and 2e-3 keep it");
    sx_mujoco_integrator in;
    sx_mujoco_settings se;
    sx_test_true(sx_mujoco_integrator_parse("implicit", &in) && in == SX_MUJOCO_IMPLICIT &&
                     !sx_mujoco_integrator_parse("rk45", &in) &&
                     sx_mujoco_settings_parse("defaults", &se) && se == SX_MUJOCO_DEFAULTS &&
                     !sx_mujoco_settings_parse("tight", &se),
                 "name parsers");
    sx_result_destroy(r);
    sx_topology_destroy(topo);
}

/* MuJoCo's process-global hooks are the caller's again after a run (ours only while a
 * world lives): a program embedding the adapter keeps its own error handler and passive
 * callback. And a run's MuJoCo error reaches ours, not the caller's, during the run. */
static int caller_errors, caller_passive_calls;
static void caller_error(const char *msg)
{
    (void)msg;
    caller_errors++;
}
static void caller_warning(const char *msg)
{
    (void)msg;
}
static void caller_passive(const mjModel *m, mjData *d)
{
    (void)m;
    (void)d;
    caller_passive_calls++;
}

static void test_hooks_restored(void)
{
    sx_case c;
    sx_topology *topo;
    sx_result *ref = short_paper(&c, 0.01, &topo);
    mju_user_error = caller_error;
    mju_user_warning = caller_warning;
    mjcb_passive = caller_passive;
    for (int i = 0; i < 3; i++) {
        sx_mujoco_options o = sx_mujoco_default_options();
        o.integrator = (sx_mujoco_integrator)i;
        sx_mujoco_stats s;
        sx_result *r = run_mujoco(&c, topo, &o, &s);
        sx_test_true(r != NULL, "%s run with the caller's hooks set",
                     sx_mujoco_integrator_name(o.integrator));
        sx_result_destroy(r);
        sx_test_true(mju_user_error == caller_error && mju_user_warning == caller_warning,
                     "after a %s run: mju_user_error and mju_user_warning are the caller's",
                     sx_mujoco_integrator_name(o.integrator));
        sx_test_true(mjcb_passive == caller_passive, "after a %s run: mjcb_passive is the caller's",
                     sx_mujoco_integrator_name(o.integrator));
    }
    /* a refused case (no world built) leaves them too */
    sx_case bad = c;
    bad.drive_mode = SX_DRIVE_MOTION;
    bad.motion_time = 1.0;
    sx_mujoco_options o = sx_mujoco_default_options();
    sx_mujoco_stats s;
    char err[SX_ERRLEN] = "";
    sx_result *r = sx_result_create(topo);
    sx_test_true(sx_mujoco_run(&bad, topo, &o, r, &s, err, sizeof err) != SX_OK &&
                     mju_user_error == caller_error && mjcb_passive == caller_passive,
                 "after a refused run the hooks are the caller's (%s)", err);
    sx_test_true(caller_errors == 0 && caller_passive_calls == 0,
                 "the caller's handler and callback were not called by our runs (%d, %d)",
                 caller_errors, caller_passive_calls);
    sx_result_destroy(r);
    mju_user_error = NULL;
    mju_user_warning = NULL;
    mjcb_passive = NULL;
    sx_result_destroy(ref);
    sx_topology_destroy(topo);
}

/* A pending SIGINT ends the run at its first step with SX_ERR_INTERRUPTED. */
static void test_interrupt(void)
{
    sx_case c;
    sx_test_load_case("paper.ini", &c);
    sx_topology *topo = sx_topology_create(c.units);
    sx_interrupt_install();
    raise(SIGINT);
    sx_mujoco_options o = sx_mujoco_default_options();
    sx_mujoco_stats s;
    char err[SX_ERRLEN] = "";
    sx_result *r = sx_result_create(topo);
    const sx_status st = sx_mujoco_run(&c, topo, &o, r, &s, err, sizeof err);
    sx_test_true(st == SX_ERR_INTERRUPTED && strcmp(err, "interrupted by signal 2 at t = 0 s") == 0,
                 "interrupted: %d %s", (int)st, err);
    sx_result_destroy(r);
    sx_topology_destroy(topo);
}

/* The MJCF names the version's settings: tuned ones only in tuned mode. */
static void test_mjcf(void)
{
    sx_case c;
    sx_test_load_case("springs-gravity.ini", &c);
    sx_mujoco_options o = sx_mujoco_default_options();
    char *x = sx_mujoco_mjcf(&c, &o);
    sx_test_true(x != NULL && strstr(x, "refsafe=\"disable\"") != NULL &&
                     strstr(x, "solimp=\"0.9999 0.9999") != NULL &&
                     strstr(x, "stiffness=\"0.80000000000000004\"") != NULL &&
                     strstr(x, "gravity=\"0 -9.8100000000000005 0\"") != NULL,
                 "tuned MJCF: refsafe, solimp, springs, gravity");
    free(x);
    o.settings = SX_MUJOCO_DEFAULTS;
    x = sx_mujoco_mjcf(&c, &o);
    sx_test_true(x != NULL && strstr(x, "solimp") == NULL && strstr(x, "refsafe") == NULL &&
                     strstr(x, "solver") == NULL,
                 "defaults MJCF: none of the tuned settings");
    free(x);
    sx_test_true(strncmp(sx_mujoco_engine_version(), "MuJoCo 2.", 9) == 0, "version %s",
                 sx_mujoco_engine_version());
}

/* A short linkage run (the four-bar, 0.05 s; test_mujoco_linkage, too slow for memcheck,
 * compares whole runs with the IC solver): the grid and the stop row, finite reactions,
 * the energy balance, bit-for-bit repeatable. */
static void test_linkage_short(void)
{
    sx_linkage *L = NULL;
    char err[1024] = "";
    sx_status st = sx_linkage_read(SX_DATA_DIR "/linkages/four-bar.ini", &L, err, sizeof err);
    sx_test_true(st == SX_OK, "four-bar: %s", err);
    if (L == NULL) {
        return;
    }
    L->t_end = 0.05;
    sx_linkage_result *r[2] = {NULL, NULL};
    sx_mujoco_stats ms;
    for (int i = 0; i < 2; i++) {
        sx_mujoco_options o = sx_mujoco_default_options();
        st = sx_mujoco_linkage_run(L, &o, &r[i], &ms, err, sizeof err);
        sx_test_true(st == SX_OK, "four-bar run: %s", err);
    }
    if (r[0] != NULL && r[1] != NULL) {
        sx_test_true(r[0]->rows == 51 && ms.run.stop_reason == SX_STOP_T_END, "rows %zu",
                     r[0]->rows);
        sx_test_abs(r[0]->t[r[0]->rows - 1], 0.05, 0.0, "stop row at t_end");
        sx_test_abs(ms.run.energy_residual, 0.0, 1e-5, "energy residual");
        int same = 1, finite = 1;
        for (size_t k = 0; k < r[0]->rows; k++) {
            for (int j = 0; j < L->joint_count; j++) {
                const double *a = sx_linkage_result_reaction(r[0], k, j);
                const double *b = sx_linkage_result_reaction(r[1], k, j);
                for (int c = 0; c < SX_LJ_FIELDS; c++) {
                    finite = finite && isfinite(a[c]);
                    same = same && a[c] == b[c];
                }
            }
            same = same && r[0]->input[3 * k] == r[1]->input[3 * k];
        }
        sx_test_true(finite && same, "linkage rows finite (%d) and repeatable (%d)", finite, same);
    }
    sx_linkage_result_destroy(r[0]);
    sx_linkage_result_destroy(r[1]);
    sx_linkage_destroy(L);
}

int main(void)
{
    test_static_by_hand();
    test_rows_and_integrators();
    test_stop_between_steps();
    test_refusals();
    test_mjcf();
    test_hooks_restored();
    test_linkage_short();
    test_interrupt(); /* last: the flag stays set */
    return sx_test_summary("test_mujoco");
}
