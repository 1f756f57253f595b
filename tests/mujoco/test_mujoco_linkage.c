/* test_mujoco_linkage.c -- MuJoCo built from any linkage (sx_mujoco_linkage_run) against
 * the general IC solver (sx_linkage_solve, linked in the test only) on the shipped
 * pendulum, four-bar and slider-crank, on the scissor cases with units of their own
 * (tapered boom, scissor arch) and on the paper case, through sx_linkage_from_case, with
 * tighter targets of their own, and on the benchmark double four-bar (its input only):
 * the input and every joint's
 * reaction on the common sample rows (the stop row apart: its instant is each model's own)
 * and the input force Q within the targets for tuned RK4 at dt 2.5e-4 (mujoco/README.md, "Any linkage",
 * has the measured figures); the refusals, one line each.
 * Printed: per mechanism the input's error, the worst reaction error over the peak and the
 * CPU seconds of each model.
 * SX_VALGRIND_SKIP: about 2e5 MuJoCo steps, too slow for memcheck. */
#include "mujoco_static_case.h"
#include "benchmark.h"
#include "mechanism_linkage_scissor.h"
#include "linkage_solver.h"
#include "mujocosim.h"
#include "sx_test.h"

#include <mujoco/mujoco.h> /* the process-global hooks, to check they are restored */

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#define TARGET_INPUT 1e-6 /* rad or m */
#define TARGET_FORCE 1e-4 /* of the peak joint force */

/* `test_mujoco_linkage DT [rk4|euler|implicit|defaults]`: the table of mujoco/README.md at
 * that setting, printed only (no targets asserted). */
static sx_mujoco_options run_options;
static int measure_only;

static double cpu_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* Errors of run b against reference a on their common grid rows. */
/* A mechanism's own targets, tighter than the engine's (0: the engine's; a force target
 * < 0: the reactions not compared): what the
 * tree with the massless slider block as a leaf, invweight0 x 1e-7 and the exact
 * convective term reach (mujoco/README.md, "Any linkage"). */
static double case_target_input, case_target_force;

static void compare(const char *label, const sx_linkage *L, const sx_linkage_result *a,
                    const sx_linkage_result *b, double cpu_ref, double cpu_mj, double t_end_cap)
{
    size_t n = a->rows < b->rows ? a->rows : b->rows;
    n = n > 0 ? n - 1 : 0; /* the stop rows' instants differ */
    double peak = 0.0, input_err = 0.0, force_err = 0.0;
    int worst_joint = -1;
    double worst_t = NAN;
    for (size_t k = 0; k < a->rows; k++) {
        for (int j = 0; j < L->joint_count; j++) {
            const double *f = sx_linkage_result_reaction(a, k, j);
            peak = fmax(peak, hypot(f[SX_LJ_FX], f[SX_LJ_FY]));
        }
    }
    size_t compared = 0;
    double q_peak = 0.0, q_err = 0.0;
    for (size_t k = 0; k < a->rows; k++) {
        q_peak = fmax(q_peak, fabs(a->input_force[k]));
    }
    for (size_t k = 0; k < n; k++) {
        if (a->t[k] != b->t[k] || a->t[k] > t_end_cap) {
            continue;
        }
        compared++;
        input_err = fmax(input_err, fabs(a->input[3 * k] - b->input[3 * k]));
        q_err = fmax(q_err, fabs(a->input_force[k] - b->input_force[k]));
        if (isnan(b->input_force[k])) {
            q_err = INFINITY;
        }
        for (int j = 0; j < L->joint_count; j++) {
            const double *fa = sx_linkage_result_reaction(a, k, j);
            const double *fb = sx_linkage_result_reaction(b, k, j);
            for (int c = 0; c < SX_LJ_FIELDS; c++) {
                const double e = fabs(fa[c] - fb[c]);
                if (e > force_err) {
                    force_err = e;
                    worst_joint = j;
                    worst_t = a->t[k];
                }
            }
        }
    }
    printf("%-14s rows %5zu  input err %.2e  reaction err / peak %.2e (%s at t = %.4g s, peak %.4g N)  CPU "
           "linkage %.3f s, mujoco %.3f s\n",
           label, compared, input_err, force_err / peak,
           worst_joint >= 0 ? L->joints[worst_joint].name : "-", worst_t, peak, cpu_ref, cpu_mj);
    printf("%-14s input_force err / peak %.2e (peak %.4g)\n", label, q_err / q_peak, q_peak);
    if (measure_only) {
        return;
    }
    sx_test_abs(q_err / q_peak, 0.0, TARGET_FORCE, "%s: input_force / peak", label);
    sx_test_true(compared + 5 > n && compared > 100, "%s: rows compared %zu of %zu", label,
                 compared, n);
    sx_test_abs(input_err, 0.0, case_target_input > 0.0 ? case_target_input : TARGET_INPUT,
                "%s: input", label);
    if (case_target_force >= 0.0) { /* < 0: reactions not determined (a redundant closure) */
        sx_test_abs(force_err / peak, 0.0,
                    case_target_force > 0.0 ? case_target_force : TARGET_FORCE,
                    "%s: reactions / peak", label);
    }
}

static void run_both(const char *label, sx_linkage *L, double dt)
{
    sx_mujoco_options o = run_options;
    if (!measure_only) {
        o.dt = dt;
    }
    sx_linkage_result *ref = NULL, *mj = NULL;
    sx_linkage_stats ls;
    sx_mujoco_stats ms;
    char err[1024] = "";
    double c0 = cpu_now();
    sx_status st = sx_linkage_solve(L, NULL, &ref, &ls, err, sizeof err);
    double c1 = cpu_now();
    sx_test_true(st == SX_OK, "%s: linkage solve: %s", label, err);
    st = sx_mujoco_linkage_run(L, &o, &mj, &ms, err, sizeof err);
    double c2 = cpu_now();
    printf("%-14s violation %.2e m, energy residual %.2e, steps %ld, t_stop %.9g (linkage %.9g)\n",
           label, ms.run.max_separation, ms.run.energy_residual, ms.run.steps, ms.run.t_stop,
           ls.t_stop);
    sx_test_true(st == SX_OK, "%s: mujoco: %s", label, err);
    if (ref != NULL && mj != NULL) {
        compare(label, L, ref, mj, c1 - c0, c2 - c1, INFINITY);
    }
    if (ref != NULL && mj != NULL && !measure_only) {
        /* the stop: the same reason; t_stop close */
        sx_test_true(ms.run.stop_reason == ls.stop_reason, "%s: stop reason", label);
        sx_test_abs(ms.run.t_stop, ls.t_stop, 1e-6, "%s: t_stop", label);
        sx_test_abs(ms.run.energy_residual, 0.0, 1e-3, "%s: energy residual", label);
    }
    sx_linkage_result_destroy(ref);
    sx_linkage_result_destroy(mj);
}

static void linkage_file(const char *name, double dt)
{
    char path[512];
    snprintf(path, sizeof path, "%s/linkages/%s.ini", SX_DATA_DIR, name);
    sx_linkage *L = NULL;
    char err[1024];
    sx_status st = sx_linkage_read(path, &L, err, sizeof err);
    sx_test_true(st == SX_OK, "%s: %s", path, err);
    if (L != NULL) {
        run_both(name, L, dt);
    }
    sx_linkage_destroy(L);
}

static void case_file(const char *name, double target_input, double target_force)
{
    case_target_input = target_input;
    case_target_force = target_force;
    char path[512];
    snprintf(path, sizeof path, "%s/cases/%s.ini", SX_DATA_DIR, name);
    sx_case *c = malloc(sizeof *c);
    char err[1024];
    sx_status st = sx_case_read(path, c, err, sizeof err);
    sx_test_true(st == SX_OK, "%s: %s", path, err);
    sx_linkage *L = NULL;
    if (st == SX_OK) {
        st = sx_linkage_from_case(c, &L, err, sizeof err);
        sx_test_true(st == SX_OK, "%s: %s", path, err);
    }
    if (L != NULL) {
        run_both(name, L, 2.5e-4);
    }
    sx_linkage_destroy(L);
    free(c);
    case_target_input = case_target_force = 0.0;
}

/* A refusal: SX_ERR_INPUT, one line containing want. */
static void refused(const char *label, const char *text, const char *want)
{
    sx_linkage *L = NULL;
    char err[1024] = "";
    sx_status st = sx_linkage_parse_text(label, text, strlen(text), &L, err, sizeof err);
    sx_test_true(st == SX_OK, "%s: parse: %s", label, err);
    if (L == NULL) {
        return;
    }
    sx_linkage_result *r = NULL;
    sx_mujoco_stats ms;
    sx_mujoco_options o = sx_mujoco_default_options();
    st = sx_mujoco_linkage_run(L, &o, &r, &ms, err, sizeof err);
    sx_test_true(st == SX_ERR_INPUT && r == NULL, "%s: status %d, expected SX_ERR_INPUT", label,
                 (int)st);
    sx_test_true(strstr(err, want) != NULL && strchr(err, '\n') == NULL,
                 "%s: message '%s' lacks '%s'", label, err, want);
    sx_linkage_result_destroy(r);
    sx_linkage_destroy(L);
}

/* Linkages written here for what the shipped ones lack. A crank's pin A in the slot of a
 * rocker pivoted at C (a prismatic joint without keep_angle): with O before C the tree is
 * ground-crank-rocker (the rocker, which carries the slot, turns about the pin and slides),
 * with C first ground-rocker-crank (the crank slides along the slot and turns). */
#define SLOT_BODIES                                                                        \
    "[linkage]\nname = slotted\ngravity_y = -9.81\n"                                       \
    "[ground]\npoint.O = 0 0\npoint.C = 0 -1.5\n"                                           \
    "[body crank]\nmass = 1\ninertia = 0.02\ncom = 0.25 0\npose = 0 0 0.3\n"               \
    "point.O = 0 0\npoint.A = 0.5 0\n"                                                     \
    "[body rocker]\nmass = 2\ninertia = 0.6\ncom = 1 0\npose = 0 -1.5 1.3\npoint.C = 0 0\n" \
    "[joint slot]\ntype = prismatic\nfirst = crank.A\nsecond = rocker.C\naxis = 1 0\n"     \
    "keep_angle = no\n"
#define SLOT_O "[joint O]\ntype = revolute\nfirst = crank.O\nsecond = ground.O\n"
#define SLOT_C "[joint C]\ntype = revolute\nfirst = rocker.C\nsecond = ground.C\n"
#define SLOT_RUN                                                                           \
    "[input]\njoint = O\nvalue = 0.3\nrate = 3\n[drive]\njoint = O\nmagnitude = 5\n"       \
    "[run]\nt_end = 1\n"
static const char *const slot_crank_first = SLOT_BODIES SLOT_O SLOT_C SLOT_RUN;
static const char *const slot_rocker_first = SLOT_BODIES SLOT_C SLOT_O SLOT_RUN;

/* A pendulum of two halves welded (a fixed joint in the tree). */
static const char *const welded =
    "[linkage]\nname = welded\ngravity_y = -9.81\n[ground]\npoint.O = 0 0\n"
    "[body upper]\nmass = 1\ninertia = 0.020833333333333332\ncom = 0.25 0\n"
    "pose = 0 0 -0.5235987755982988\npoint.O = 0 0\npoint.M = 0.5 0\n"
    "[body lower]\nmass = 1.5\ninertia = 0.03125\ncom = 0.25 0.05\npose = 0.4 -0.2 -0.5\n"
    "point.M = 0 0\n"
    "[joint pin]\ntype = revolute\nfirst = upper.O\nsecond = ground.O\n"
    "[joint weld]\ntype = fixed\nfirst = lower.M\nsecond = upper.M\n"
    "[input]\njoint = pin\nvalue = -0.5235987755982988\n[run]\nt_end = 1\n";

/* The four-bar with every kind of load: a spring-damper, a torsion spring-damper, a point
 * force, a body torque, and a force table on the crank (TABLE: the file's folder). */
static const char *const loaded_four_bar =
    "[linkage]\nname = loaded\ngravity_y = -9.81\n[ground]\npoint.O = 0 0\npoint.D = 2 0\n"
    "[body crank]\nmass = 1\ninertia = 0.08333333333333333\ncom = 0.5 0\npose = 0 0 1.0\n"
    "point.O = 0 0\npoint.A = 1 0\n"
    "[body coupler]\nmass = 2.5\ninertia = 1.3020833333333333\ncom = 1.25 0\n"
    "pose = 0.54 0.84 0.4\npoint.A = 0 0\npoint.B = 2.5 0\npoint.P = 1.25 0.3\n"
    "[body rocker]\nmass = 2\ninertia = 0.6666666666666666\ncom = 1 0\npose = 2 0 1.1\n"
    "point.D = 0 0\npoint.B = 2 0\n"
    "[joint O]\ntype = revolute\nfirst = crank.O\nsecond = ground.O\n"
    "[joint A]\ntype = revolute\nfirst = coupler.A\nsecond = crank.A\n"
    "[joint B]\ntype = revolute\nfirst = rocker.B\nsecond = coupler.B\n"
    "[joint D]\ntype = revolute\nfirst = rocker.D\nsecond = ground.D\n"
    "[load spring]\ntype = spring\nfirst = coupler.P\nsecond = ground.D\nstiffness = 40\n"
    "rest_length = 1\ndamping = 0.5\n"
    "[load tors]\ntype = torsion\njoint = B\nstiffness = 3\nfree_angle = 0.5\ndamping = 0.2\n"
    "[load push]\ntype = force\nat = coupler.P\nforce = 2 -3\n"
    "[load twist]\ntype = torque\nbody = rocker\ntorque = 1.5\n"
    "[input]\njoint = O\nvalue = 1.0\nrate = 2.0\n"
    "[drive]\nmode = table\njoint = O\ntable = table.csv\n[run]\nt_end = 1\n";

/* Refused: a loop of prismatic joints only (the third must close it), two degrees of
 * freedom, a prescribed motion, a body not joined to the ground. */
static const char *const prismatic_loop =
    "[ground]\npoint.O = 0 0\n"
    "[body s1]\nmass = 1\ninertia = 0.1\npose = 0 0 0\npoint.P = 0 0\n"
    "[body s2]\nmass = 1\ninertia = 0.1\npose = 0 0 0\npoint.Q = 0 0\n"
    "[joint g1]\ntype = prismatic\nfirst = s1.P\nsecond = ground.O\naxis = 1 0\n"
    "[joint g2]\ntype = prismatic\nfirst = s2.Q\nsecond = s1.P\naxis = 0 1\n"
    "[joint g3]\ntype = prismatic\nfirst = s2.Q\nsecond = ground.O\naxis = 1 1\n"
    "keep_angle = no\n"
    "[input]\njoint = g1\nvalue = 0\n[run]\nt_end = 0.01\n";

static const char *const double_pendulum =
    "[ground]\npoint.O = 0 0\n"
    "[body a]\nmass = 1\ninertia = 0.1\npose = 0 0 0\npoint.O = 0 0\npoint.E = 1 0\n"
    "[body b]\nmass = 1\ninertia = 0.1\npose = 1 0 0\npoint.E = 0 0\n"
    "[joint pin]\ntype = revolute\nfirst = a.O\nsecond = ground.O\n"
    "[joint elbow]\ntype = revolute\nfirst = b.E\nsecond = a.E\n"
    "[input]\njoint = pin\nvalue = 0\n[run]\nt_end = 0.01\n";

static const char *const motion =
    "[ground]\npoint.O = 0 0\n"
    "[body rod]\nmass = 1\ninertia = 0.1\npose = 0 0 0\npoint.O = 0 0\n"
    "[joint pin]\ntype = revolute\nfirst = rod.O\nsecond = ground.O\n"
    "[input]\njoint = pin\nvalue = 0\nstop = 1\n"
    "[drive]\njoint = pin\nmode = motion\nmotion_time = 1\n[run]\nt_end = 1\n";

static const char *const floating =
    "[ground]\npoint.O = 0 0\n"
    "[body rod]\nmass = 1\ninertia = 0.1\npose = 0 0 0\npoint.O = 0 0\n"
    "[body free]\nmass = 1\ninertia = 0.1\npose = 3 0 0\npoint.P = 0 0\n"
    "[joint pin]\ntype = revolute\nfirst = rod.O\nsecond = ground.O\n"
    "[input]\njoint = pin\nvalue = 0\n[run]\nt_end = 0.01\n";

/* MuJoCo's global callbacks are the caller's again after a linkage run and a refusal. */
static void caller_callback(const mjModel *m, mjData *d)
{
    (void)m;
    (void)d;
}

static void test_hooks_restored(void)
{
    mjcb_passive = caller_callback;
    mjcb_control = caller_callback;
    const char *texts[2] = {welded, prismatic_loop};
    for (int i = 0; i < 2; i++) {
        sx_linkage *L = NULL;
        char err[1024] = "";
        sx_linkage_parse_text("hooks", texts[i], strlen(texts[i]), &L, err, sizeof err);
        sx_linkage_result *r = NULL;
        sx_mujoco_stats ms;
        sx_mujoco_options o = sx_mujoco_default_options();
        const sx_status st = L != NULL ? sx_mujoco_linkage_run(L, &o, &r, &ms, err, sizeof err)
                                       : SX_ERR_INPUT;
        sx_test_true(st == (i == 0 ? SX_OK : SX_ERR_INPUT), "hooks run %d: %s", i, err);
        sx_test_true(mjcb_passive == caller_callback && mjcb_control == caller_callback,
                     "after linkage run %d the callbacks are the caller's", i);
        sx_linkage_result_destroy(r);
        sx_linkage_destroy(L);
    }
    mjcb_passive = NULL;
    mjcb_control = NULL;
}

static void text_linkage(const char *label, const char *name, const char *text)
{
    sx_linkage *L = NULL;
    char err[1024] = "";
    sx_status st = sx_linkage_parse_text(name, text, strlen(text), &L, err, sizeof err);
    sx_test_true(st == SX_OK, "%s: parse: %s", label, err);
    if (L != NULL) {
        run_both(label, L, 2.5e-4);
    }
    sx_linkage_destroy(L);
}

/* The paper case through its linkage with the implicit integrator at dt 2.5e-4: every
 * connect within 1e-3 m and the energy residual below 1e-2 (measured 1.25e-4 m, 1.09e-3;
 * warm-started, mj_step2's solve left i_11 0.145 m open at t = 1.87025 s and the residual
 * at 0.30). */
static void paper_implicit(void)
{
    char path[512], err[1024];
    snprintf(path, sizeof path, "%s/cases/paper.ini", SX_DATA_DIR);
    sx_case *c = malloc(sizeof *c);
    sx_linkage *L = NULL;
    sx_linkage_result *r = NULL;
    sx_mujoco_stats s;
    sx_mujoco_options o = sx_mujoco_default_options();
    o.integrator = SX_MUJOCO_IMPLICIT;
    sx_status st = sx_case_read(path, c, err, sizeof err);
    if (st == SX_OK) {
        st = sx_linkage_from_case(c, &L, err, sizeof err);
    }
    if (st == SX_OK) {
        st = sx_mujoco_linkage_run(L, &o, &r, &s, err, sizeof err);
    }
    sx_test_true(st == SX_OK, "paper, implicit: %s", err);
    if (st == SX_OK) {
        printf("paper, implicit: violation %.3g m, energy residual %.3g\n", s.run.max_separation,
               s.run.energy_residual);
        sx_test_true(s.run.max_separation < 1e-3 && s.run.energy_residual < 1e-2,
                     "paper, implicit: violation %.3g m, energy residual %.3g",
                     s.run.max_separation, s.run.energy_residual);
    }
    sx_linkage_result_destroy(r);
    sx_linkage_destroy(L);
    free(c);
}

/* A case with units of their own through sx_mujoco_run with t_end far beyond its stop
 * (800 s: 8e5 samples of 302 values): the rows grow as the run needs them and the result
 * is the one of t_end = 10 s row for row (they were reserved up to t_end, and refused
 * past 1e8 values: "exceed the 100000000 values kept in memory"). */
static void case_far_t_end(void)
{
    char path[512], err[1024];
    snprintf(path, sizeof path, "%s/cases/tapered-boom.ini", SX_DATA_DIR);
    sx_case *c = malloc(sizeof *c);
    sx_status st = sx_case_read(path, c, err, sizeof err);
    sx_test_true(st == SX_OK, "%s: %s", path, err);
    if (st != SX_OK) {
        free(c);
        return;
    }
    sx_topology *topo = sx_topology_create(c->units);
    sx_result *r[2] = {sx_result_create(topo), sx_result_create(topo)};
    sx_mujoco_stats s;
    for (int k = 0; k < 2; k++) {
        c->t_end = k == 0 ? 10.0 : 800.0;
        st = sx_mujoco_run(c, topo, &run_options, r[k], &s, err, sizeof err);
        sx_test_true(st == SX_OK, "tapered boom, t_end %g s: %s", c->t_end, err);
    }
    sx_test_true(r[0]->rows == r[1]->rows && r[0]->rows > 0 &&
                     memcmp(r[0]->theta, r[1]->theta, r[0]->rows * sizeof *r[0]->theta) == 0,
                 "tapered boom: t_end 800 s gives t_end 10 s's rows (%zu, %zu)", r[0]->rows,
                 r[1]->rows);
    sx_result_destroy(r[0]);
    sx_result_destroy(r[1]);
    sx_topology_destroy(topo);
    free(c);
}

/* test_mujoco's static case (one unit at theta = pi/2 held by F = -40 N on K0 and
 * P_i = (-40, 0) N at i_12, its forces derived by hand there) through its linkage: every
 * row's k_1 (40, -40), i_11 (40, -40) and j_11 (0, 40) N within 1e-6 N. A row whose
 * solve accepted the last stage's warm start at 0 Newton iterations had them 1.1e-4 N
 * off (t = 0.048 s) before such a row was solved again. */
static void static_case_linkage(void)
{
    static const char text[] = SX_MUJOCO_STATIC_CASE;
    sx_case c;
    char err[SX_ERRLEN];
    sx_test_true(sx_case_parse_text("static", text, sizeof text - 1, &c, err, sizeof err) == SX_OK,
                 "static case: %s", err);
    sx_linkage *L = NULL;
    sx_linkage_result *r = NULL;
    sx_mujoco_stats s;
    sx_test_true(sx_linkage_from_case(&c, &L, err, sizeof err) == SX_OK &&
                     sx_mujoco_linkage_run(L, &run_options, &r, &s, err, sizeof err) == SX_OK,
                 "static case's linkage: %s", err);
    const struct {
        const char *joint;
        double fx, fy;
    } want[] = {{"k_1", 40.0, -40.0}, {"i_11", 40.0, -40.0}, {"j_11", 0.0, 40.0}};
    double worst = 0.0;
    for (size_t i = 0; r != NULL && i < 3; i++) {
        const int j = sx_linkage_find_joint(L, want[i].joint);
        sx_test_true(j >= 0, "static case's linkage: joint %s", want[i].joint);
        for (size_t k = 0; j >= 0 && k < r->rows; k++) {
            const double *f = sx_linkage_result_reaction(r, k, j);
            worst = fmax(worst, fmax(fabs(f[SX_LJ_FX] - want[i].fx), fabs(f[SX_LJ_FY] - want[i].fy)));
        }
    }
    printf("static case's linkage: %zu rows, forces within %.3g N of the hand solution\n",
           r != NULL ? r->rows : 0, worst);
    sx_test_true(r != NULL && r->rows == 51 && worst <= 1e-6,
                 "static case's linkage: forces %.3g N off the hand solution", worst);
    sx_linkage_result_destroy(r);
    sx_linkage_destroy(L);
}

int main(int argc, char **argv)
{
    run_options = sx_mujoco_default_options();
    if (argc > 1) {
        measure_only = 1;
        run_options.dt = atof(argv[1]);
        if (argc > 3) {
            run_options.timeconst = atof(argv[3]);
        }
        if (argc > 2 && strcmp(argv[2], "defaults") == 0) {
            run_options.settings = SX_MUJOCO_DEFAULTS;
            run_options.integrator = SX_MUJOCO_EULER;
        } else if (argc > 2 && !sx_mujoco_integrator_parse(argv[2], &run_options.integrator)) {
            fprintf(stderr, "usage: test_mujoco_linkage [DT [rk4|euler|implicit|defaults [TIMECONST]]]\n");
            return 2;
        }
    }
    linkage_file("pendulum", 2.5e-4);
    linkage_file("four-bar", 2.5e-4);
    /* the crank reaches 73 rad/s: at 2.5e-4 RK4's own error is 2.1e-6 rad (it falls as
     * dt^3.2 with the time constant held), at 1e-4 1.8e-7 (mujoco/README.md) */
    linkage_file("slider-crank", 1e-4);
    /* tuned RK4 at dt 2.5e-4 (input / reactions over the peak): the boom 2.2e-10 / 1.4e-8,
     * the arch 7.0e-12 / 1.0e-7, the paper case (equal units, its linkage) 1.9e-10 /
     * 1.2e-8; with the chain hung from the slider block's stand-in and invweight0 x 1e-4
     * they were 1.5e-8 / 5.3e-6, 5.4e-11 / 8.9e-7, 2.2e-8 / 1.1e-5 */
    case_file("tapered-boom", 1e-9, 1e-7);
    case_file("scissor-arch", 3e-11, 3e-7);
    case_file("paper", 1e-9, 1e-7);
    /* the IFToMM double four-bar (benchmark/) at dt 5e-4 over 10 s, through singular
     * configurations: the input within 1e-5 rad (measured 4.8e-9) with the connects'
     * convective term exact from cdof_dot (by central difference the benchmark's point
     * was 1.5e-2 m off at t = 10 s). Its reactions are not compared: the third link of
     * the parallelogram makes a redundant closure, whose forces no model determines (the
     * IC solver's and MuJoCo's differ by twice the peak at t = 4.6 s, both valid). */
    sx_linkage *dfb = NULL;
    sx_test_true(sx_benchmark_double_four_bar(&dfb) == SX_OK, "double four-bar: built");
    if (dfb != NULL) {
        case_target_input = 1e-5;
        case_target_force = -1.0;
        run_both("double four-bar", dfb, 5e-4);
        case_target_input = case_target_force = 0.0;
    }
    sx_linkage_destroy(dfb);
    text_linkage("slot, crank", "slot-crank-first", slot_crank_first);
    text_linkage("slot, rocker", "slot-rocker-first", slot_rocker_first);
    text_linkage("welded", "welded", welded);
    char dir[] = "/tmp/sx-mujoco-linkage-XXXXXX";
    if (mkdtemp(dir) != NULL) {
        char table[sizeof dir + 16], name[sizeof dir + 16];
        snprintf(table, sizeof table, "%s/table.csv", dir);
        snprintf(name, sizeof name, "%s/loaded.ini", dir);
        FILE *f = fopen(table, "w");
        if (f != NULL) {
            fputs("t,F\n0,20\n0.4,35\n1,10\n", f);
            fclose(f);
            text_linkage("loaded four-bar", name, loaded_four_bar);
        }
        remove(table);
        rmdir(dir);
    }
    if (measure_only) {
        return 0;
    }
    static_case_linkage();
    case_far_t_end();
    paper_implicit();
    refused("motion", motion, "[drive] mode = motion is not supported");
    refused("floating", floating, "body 'free' is not joined to the ground");
    refused("prismatic loop", prismatic_loop, "joint 'g3' (prismatic) closes a loop");
    refused("double pendulum", double_pendulum, "2 degrees of freedom; expected 1");
    test_hooks_restored();
    return sx_test_summary("test_mujoco_linkage");
}
