/* test_mujoco.c -- the MuJoCo model on short runs: the sign convention against a static
 * case solved by hand, the rows of a run (grid, stop row, a t_end between steps), the
 * refusals (case keys, options, the step rule), each integrator, determinism, the MJCF
 * of the model that runs and summary.json's settings, MuJoCo's process-global hooks,
 * the interrupt. */
#include "mujoco_static_case.h"
#include "mujoco_test_util.h"
#include "mechanism_linkage_scissor.h" /* the bodies of a case's linkage */

#include <cjson/cJSON.h>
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
    static const char text[] = SX_MUJOCO_STATIC_CASE;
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
    sx_case boom;
    sx_test_load_case("tapered-boom.ini", &boom);
    sx_test_true(sx_mujoco_check_case(&boom, err, sizeof err) == SX_OK,
                 "units of their own accepted (the run models them): %s", err);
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

/* MJCF text loaded as a caller would load it (MuJoCo's own loader, a virtual file). */
static mjModel *load_mjcf(const char *text)
{
    mjVFS *vfs = malloc(sizeof *vfs);
    mjModel *m = NULL;
    if (vfs == NULL) {
        return NULL;
    }
    mj_defaultVFS(vfs);
    const int len = (int)strlen(text);
    if (mj_makeEmptyFileVFS(vfs, "model.xml", len) == 0) {
        memcpy(vfs->filedata[mj_findFileVFS(vfs, "model.xml")], text, (size_t)len);
        char msg[1000] = "";
        m = mj_loadXML("model.xml", vfs, msg, (int)sizeof msg);
        sx_test_true(m != NULL, "the MJCF loads: %s", msg);
    }
    mj_deleteVFS(vfs);
    free(vfs);
    return m;
}

/* MuJoCo's process-global hooks are the caller's again after a run (ours only while a
 * world lives): a program embedding the adapter keeps its own error handler and callbacks.
 * While a run of ours is in progress, our model's evaluations reach none of the caller's
 * hooks, and the caller's own MuJoCo calls (here from the progress callback: two steps of
 * its own model, an error and a warning of its own) reach every one of them, not the
 * run's figures. */
static int caller_errors, caller_warnings, caller_passive_calls, caller_control_calls;
static void caller_error(const char *msg)
{
    (void)msg;
    caller_errors++;
}
static void caller_warning(const char *msg)
{
    (void)msg;
    caller_warnings++;
}
static void caller_passive(const mjModel *m, mjData *d)
{
    (void)m;
    (void)d;
    caller_passive_calls++;
}
static void caller_control(const mjModel *m, mjData *d)
{
    (void)m;
    (void)d;
    caller_control_calls++;
}

typedef struct caller_model {
    mjModel *m;
    mjData *d;
    int progress_calls;
} caller_model;

static void caller_steps(void *ctx, double t, long steps)
{
    (void)t;
    (void)steps;
    caller_model *cm = ctx;
    cm->progress_calls++;
    mj_step(cm->m, cm->d);
    mj_step(cm->m, cm->d);
    mju_error("the caller's own error"); /* outside our guards: the caller's handler */
    mju_warning("the caller's own warning"); /* the caller's, not one of the run's */
}

static void test_hooks_restored(void)
{
    sx_case c;
    sx_topology *topo;
    sx_result *ref = short_paper(&c, 0.01, &topo);
    mju_user_error = caller_error;
    mju_user_warning = caller_warning;
    mjcb_passive = caller_passive;
    mjcb_control = caller_control;
    caller_model cm = {0};
    cm.m = load_mjcf("<mujoco><worldbody><body><joint type=\"hinge\" axis=\"0 1 0\"/>"
                     "<inertial pos=\"0 0 -1\" mass=\"1\" diaginertia=\"1 1 1\"/></body>"
                     "</worldbody></mujoco>");
    cm.d = cm.m != NULL ? mj_makeData(cm.m) : NULL;
    if (cm.d == NULL) {
        return;
    }
    caller_errors = caller_warnings = caller_passive_calls = caller_control_calls = 0;
    for (int i = 0; i < 4; i++) {
        sx_mujoco_options o = sx_mujoco_default_options();
        o.integrator = (sx_mujoco_integrator)(i % 3);
        sx_case run = c;
        if (i == 3) { /* the first progress call comes at step 1024 */
            run.t_end = 0.26;
            o.progress = caller_steps;
            o.progress_ctx = &cm;
        }
        sx_mujoco_stats s;
        sx_result *r = run_mujoco(&run, topo, &o, &s);
        sx_test_true(r != NULL && s.warnings == 0, "%s run with the caller's hooks set: "
                     "%ld MuJoCo warnings of its own", sx_mujoco_integrator_name(o.integrator),
                     s.warnings);
        sx_result_destroy(r);
        sx_test_true(mju_user_error == caller_error && mju_user_warning == caller_warning,
                     "after a %s run: mju_user_error and mju_user_warning are the caller's",
                     sx_mujoco_integrator_name(o.integrator));
        sx_test_true(mjcb_passive == caller_passive && mjcb_control == caller_control,
                     "after a %s run: mjcb_passive and mjcb_control are the caller's",
                     sx_mujoco_integrator_name(o.integrator));
    }
    sx_test_true(cm.progress_calls == 1, "the progress callback ran once (%d)",
                 cm.progress_calls);
    sx_test_true(caller_passive_calls == 2 * cm.progress_calls &&
                     caller_control_calls == 2 * cm.progress_calls,
                 "during our runs the caller's %d steps of its own model reached its passive "
                 "and control callbacks: %d, %d calls (and none of our model's)",
                 2 * cm.progress_calls, caller_passive_calls, caller_control_calls);
    sx_test_true(caller_errors == cm.progress_calls && caller_warnings == cm.progress_calls,
                 "the caller's own errors and warnings reached its handlers: %d, %d of %d",
                 caller_errors, caller_warnings, cm.progress_calls);
    /* a refused case (no world built) leaves them too */
    sx_case bad = c;
    bad.drive_mode = SX_DRIVE_MOTION;
    bad.motion_time = 1.0;
    sx_mujoco_options o = sx_mujoco_default_options();
    sx_mujoco_stats s;
    char err[SX_ERRLEN] = "";
    sx_result *r = sx_result_create(topo);
    sx_test_true(sx_mujoco_run(&bad, topo, &o, r, &s, err, sizeof err) != SX_OK &&
                     mju_user_error == caller_error && mjcb_passive == caller_passive &&
                     mjcb_control == caller_control,
                 "after a refused run the hooks are the caller's (%s)", err);
    sx_result_destroy(r);
    mj_deleteData(cm.d);
    mj_deleteModel(cm.m);
    mju_user_error = NULL;
    mju_user_warning = NULL;
    mjcb_passive = NULL;
    mjcb_control = NULL;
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

/* sx_mujoco_mjcf is the model that runs, the case's linkage (tree and loop closures),
 * checked against facts of the case and the options: every pole's mass and inertia about
 * Z from the case's units (sx_case_unit), K0's mass (or its 1e-9 kg stand-in), the tree of 2N hinges and
 * K0's slide (2N + 1 DOFs), N connects closing the loops (2N rows: 1 DOF), the closures
 * holding at qpos = 0 with the poles at theta0, the integrator, timestep and gravity of
 * the options and case, the connects' tuned solref (16 dt) and solimp, none of those with
 * MuJoCo's defaults. */
static void check_mjcf(const char *file, sx_mujoco_integrator integ, int integ_mj)
{
    sx_case c;
    sx_test_load_case(file, &c);
    sx_mujoco_options o = sx_mujoco_default_options();
    o.integrator = integ;
    char *x = sx_mujoco_mjcf(&c, &o);
    sx_test_true(x != NULL, "%s: the MJCF", file);
    mjModel *m = x != NULL ? load_mjcf(x) : NULL;
    free(x);
    if (m == NULL) {
        return;
    }
    const int N = c.units;
    sx_test_true(m->nbody == 2 * N + 2 && m->njnt == 2 * N + 1 && m->nv == 2 * N + 1,
                 "%s: world, 2N poles and K0 (%d bodies), 2N + 1 tree joints (%d, %d dofs)",
                 file, m->nbody, m->njnt, m->nv);
    int hinges = 0, slides = 0;
    for (int j = 0; j < m->njnt; j++) {
        hinges += m->jnt_type[j] == mjJNT_HINGE;
        slides += m->jnt_type[j] == mjJNT_SLIDE;
    }
    sx_test_true(hinges == 2 * N && slides == 1, "%s: %d hinges, %d slide", file, hinges, slides);
    int connects = 0;
    for (int e = 0; e < m->neq; e++) {
        connects += m->eq_type[e] == mjEQ_CONNECT;
        sx_test_rel(m->eq_solref[mjNREF * e], 16.0 * o.dt, 1e-15, "%s: connect %d: solref", file,
                    e);
        sx_test_abs(m->eq_solimp[mjNIMP * e], 0.9999, 0.0, "%s: connect %d: solimp", file, e);
    }
    sx_test_true(m->neq == N && connects == N, "%s: %d connects (N = %d)", file, connects, N);
    sx_test_abs(m->opt.timestep, o.dt, 0.0, "%s: timestep", file);
    sx_test_true(m->opt.integrator == integ_mj, "%s: integrator %d", file, m->opt.integrator);
    sx_test_abs(m->opt.gravity[1], c.gravity[1], 0.0, "%s: gravity", file);
    sx_test_true((m->opt.disableflags & mjDSBL_REFSAFE) != 0, "%s: refsafe off", file);
    char name[16];
    for (int t = 1; t <= N; t++) {
        sx_unit_geometry g;
        sx_case_unit(&c, t, &g);
        for (int f = 0; f < 2; f++) {
            const int lb = sx_scissor_body_pole(t, f == 0 ? SX_POLE_A : SX_POLE_B);
            snprintf(name, sizeof name, "b%d", lb);
            const int b = mj_name2id(m, mjOBJ_BODY, name);
            sx_test_true(b > 0, "%s: pole %d of unit %d in the model", file, f, t);
            if (b > 0) {
                sx_test_abs(m->body_mass[b], f == 0 ? g.a_mass : g.b_mass, 0.0,
                            "%s: unit %d pole %d mass", file, t, f);
                sx_test_abs(m->body_inertia[3 * b + 2], f == 0 ? g.a_inertia : g.b_inertia, 0.0,
                            "%s: unit %d pole %d inertia about Z", file, t, f);
            }
        }
    }
    snprintf(name, sizeof name, "b%d", sx_scissor_body_slider(N));
    const int k0 = mj_name2id(m, mjOBJ_BODY, name);
    sx_test_true(k0 > 0 && m->body_mass[k0] == (c.slider_mass > 0.0 ? c.slider_mass
                                                                   : SX_MUJOCO_K0_MASS),
                 "%s: K0 the slider mass or its 1e-9 kg stand-in", file);
    /* built assembled: the closures hold at qpos = 0, a_1 and b_1 at theta0 */
    mjData *d = mj_makeData(m);
    mj_forward(m, d);
    double open = 0.0;
    for (int i = 0; i < d->nefc; i++) {
        open = fmax(open, fabs(d->efc_pos[i]));
    }
    sx_test_true(d->nefc == 3 * N && open < 1e-12, "%s: %d closure rows open by %g m", file,
                 d->nefc, open);
    snprintf(name, sizeof name, "b%d", sx_scissor_body_pole(1, SX_POLE_A));
    const double *xa = d->xmat + 9 * mj_name2id(m, mjOBJ_BODY, name);
    snprintf(name, sizeof name, "b%d", sx_scissor_body_pole(1, SX_POLE_B));
    const double *xb = d->xmat + 9 * mj_name2id(m, mjOBJ_BODY, name);
    sx_test_abs(atan2(xa[3], xa[0]) - atan2(xb[3], xb[0]), c.theta0, 1e-12,
                "%s: theta between a_1 and b_1", file);
    mj_deleteData(d);
    mj_deleteModel(m);
}

static void test_mjcf(void)
{
    check_mjcf("paper.ini", SX_MUJOCO_RK4, mjINT_RK4);
    check_mjcf("tapered-boom.ini", SX_MUJOCO_EULER, mjINT_EULER); /* units of their own */
    check_mjcf("springs-gravity.ini", SX_MUJOCO_IMPLICIT, mjINT_IMPLICIT);
    sx_case c;
    sx_test_load_case("paper.ini", &c);
    sx_mujoco_options o = sx_mujoco_default_options();
    o.settings = SX_MUJOCO_DEFAULTS;
    char *x = sx_mujoco_mjcf(&c, &o);
    mjModel *m = x != NULL ? load_mjcf(x) : NULL;
    sx_test_true(m != NULL && m->neq == c.units && m->eq_solref[0] == 0.02 &&
                     m->eq_solimp[0] == 0.9 && (m->opt.disableflags & mjDSBL_REFSAFE) == 0,
                 "defaults: MuJoCo's solref, solimp and refsafe");
    mj_deleteModel(m);
    free(x);
    c.drive_mode = SX_DRIVE_MOTION;
    c.motion_time = 1.0;
    sx_test_true(sx_mujoco_mjcf(&c, &o) == NULL, "no MJCF for a case the run refuses");
    sx_test_true(strncmp(sx_mujoco_engine_version(), "MuJoCo 2.", 9) == 0, "version %s",
                 sx_mujoco_engine_version());
}

/* summary.json's settings are those of the model that runs: a case's solref time
 * constant that of its MJCF's connects (16 dt, not the former builder's 2 dt), its
 * invweight0 factor and convective term those its linkage's summary gives. */
static void test_summary_settings(void)
{
    sx_case c;
    sx_topology *topo;
    sx_result *ref = short_paper(&c, 0.01, &topo);
    sx_mujoco_options o = sx_mujoco_default_options();
    sx_mujoco_stats s;
    sx_result *r = run_mujoco(&c, topo, &o, &s);
    cJSON *j = sx_mujoco_summary_json("test", &c, topo, &o, &s, r);
    char *x = sx_mujoco_mjcf(&c, &o);
    mjModel *m = x != NULL ? load_mjcf(x) : NULL;
    sx_linkage *L = NULL;
    char err[SX_ERRLEN] = "";
    sx_test_true(sx_linkage_from_case(&c, &L, err, sizeof err) == SX_OK, "linkage: %s", err);
    sx_linkage_result *lr = NULL;
    sx_mujoco_stats ls;
    sx_test_true(sx_mujoco_linkage_run(L, &o, &lr, &ls, err, sizeof err) == SX_OK, "run: %s", err);
    cJSON *lj = sx_mujoco_linkage_summary_json("test", L, &o, &ls, lr);
    const cJSON *set = cJSON_GetObjectItem(j, "settings");
    const cJSON *lset = cJSON_GetObjectItem(lj, "settings");
    sx_test_true(set != NULL && lset != NULL && m != NULL, "summaries and model");
    if (set != NULL && lset != NULL && m != NULL) {
        sx_test_abs(cJSON_GetObjectItem(set, "solref_timeconst")->valuedouble, m->eq_solref[0],
                    0.0, "summary.json solref_timeconst: the connects' solref");
        static const char *const same[] = {"solref_timeconst", "invweight0_scale", "solimp",
                                           "solref_dampratio", "tolerance", "convective_term",
                                           "line"};
        for (size_t k = 0; k < sizeof same / sizeof same[0]; k++) {
            const cJSON *a = cJSON_GetObjectItem(set, same[k]);
            const cJSON *b = cJSON_GetObjectItem(lset, same[k]);
            sx_test_true(a != NULL && b != NULL &&
                             (cJSON_IsString(a) ? strcmp(a->valuestring, b->valuestring) == 0
                                                : a->valuedouble == b->valuedouble),
                         "summary.json settings.%s: the case's as its linkage's", same[k]);
        }
    }
    cJSON_Delete(j);
    cJSON_Delete(lj);
    mj_deleteModel(m);
    free(x);
    sx_linkage_result_destroy(lr);
    sx_linkage_destroy(L);
    sx_result_destroy(r);
    sx_result_destroy(ref);
    sx_topology_destroy(topo);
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
    test_summary_settings();
    test_hooks_restored();
    test_linkage_short();
    test_interrupt(); /* last: the flag stays set */
    return sx_test_summary("test_mujoco");
}
