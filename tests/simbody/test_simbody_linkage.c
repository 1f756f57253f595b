/* test_simbody_linkage.c -- Simbody built from any linkage (sx_simbody_linkage_run) against
 * the general IC solver (sx_linkage_solve, linked here only: the engine never links it) on
 * the shipped pendulum, four-bar and slider-crank and on the tapered boom and the scissor
 * arch (units of their own, through sx_linkage_from_case): the input within 1e-9 (rad or m)
 * and every reaction (fx, fy; mz over the peak force times the linkage's length) within
 * 1e-8 of the peak force at the command's defaults (1e-11 for a linkage file, 1e-10 for a
 * case), row by row on the same grid, the
 * stop time within 1e-9 s. A body's inertia off by 1e-3 in the engine's model breaks the
 * reaction bound (the test can fail); input_force (Q) within 1e-8 of its peak; a
 * prescribed motion's drive and reactions; the
 * refusals (one line each).
 * SX_VALGRIND_SKIP: whole runs, about 3e4 Simbody steps (checked clean under ASan + UBSan).
 *
 *   test_simbody_linkage            the checks (a few seconds)
 *   test_simbody_linkage --table [A...]  the measured table of simbody/README.md (no
 *                                   checks): every mechanism at each accuracy A (default:
 *                                   1e-10, the linkage default 1e-11 and 1e-12), CPU s;
 *                                   also the paper case's linkage and the two synthetic
 *                                   linkages */
#include "mechanism_linkage.h"
#include "mechanism_linkage_result.h"
#include "mechanism_linkage_scissor.h"
#include "linkage_solver.h"
#include "simbodysim.h"
#include "sx_test.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

typedef struct errors {
    double input;    /* max |ds| over the rows, rad or m */
    double reaction; /* max |dfx|, |dfy|, |dmz| / L over the rows and joints / peak |F| */
    double t_stop;   /* |dt| of the last rows */
    double drive;    /* max |d drive| / peak |drive| */
    double input_force; /* max |dQ| / peak |Q| */
    size_t rows, rows_ref;
    double cpu;      /* Simbody's run, CPU s */
    int worst_joint; /* of the reaction error */
    long steps;
} errors;

static double cpu_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* The linkage's length scale: the largest point distance from its body's origin. */
static double length_scale(const sx_linkage *L)
{
    double s = 0.0;
    for (int p = 0; p < L->point_count; p++)
        if (L->points[p].body != SX_LINK_GROUND)
            s = fmax(s, hypot(L->points[p].local[0], L->points[p].local[1]));
    return s > 0.0 ? s : 1.0;
}

static sx_linkage_result *solve_ref(const sx_linkage *L)
{
    sx_linkage_options o = sx_linkage_options_default();
    sx_linkage_result *r = NULL;
    sx_linkage_stats st;
    char err[SX_ERRLEN];
    if (sx_linkage_solve(L, &o, &r, &st, err, sizeof err) != SX_OK) {
        fprintf(stderr, "linkage solve failed: %s\n", err);
        exit(1);
    }
    return r;
}

/* Simbody at accuracy acc (the engine model's linkage E may differ from the reference's). */
static errors compare(const sx_linkage *E, const sx_linkage_result *ref, double acc)
{
    errors e = {0};
    sx_simbody_options o = sx_simbody_default_options();
    o.accuracy = acc;
    sx_linkage_result *r = NULL;
    sx_simbody_linkage_stats st;
    char err[SX_ERRLEN];
    const double c0 = cpu_now();
    if (sx_simbody_linkage_run(E, &o, &r, &st, err, sizeof err) != SX_OK) {
        fprintf(stderr, "simbody linkage run failed: %s\n", err);
        exit(1);
    }
    e.cpu = cpu_now() - c0;
    e.steps = st.run.steps;
    e.rows = r->rows;
    e.rows_ref = ref->rows;
    const size_t n = r->rows < ref->rows ? r->rows : ref->rows;
    double peak = 0.0, peak_drive = 0.0, peak_q = 0.0;
    for (size_t k = 0; k < ref->rows; k++) {
        for (int j = 0; j < ref->joint_count; j++) {
            const double *f = sx_linkage_result_reaction(ref, k, j);
            peak = fmax(peak, hypot(f[SX_LJ_FX], f[SX_LJ_FY]));
        }
        peak_drive = fmax(peak_drive, fabs(ref->drive[k]));
        peak_q = fmax(peak_q, fabs(ref->input_force[k]));
    }
    const double len = length_scale(E);
    for (size_t k = 0; k < n; k++) {
        e.input = fmax(e.input, fabs(r->input[3 * k] - ref->input[3 * k]));
        for (int j = 0; j < ref->joint_count; j++) {
            const double *a = sx_linkage_result_reaction(r, k, j);
            const double *b = sx_linkage_result_reaction(ref, k, j);
            const double d = fmax(fmax(fabs(a[0] - b[0]), fabs(a[1] - b[1])) / peak,
                                  fabs(a[2] - b[2]) / (peak * len));
            if (d > e.reaction) {
                e.reaction = d;
                e.worst_joint = j;
            }
        }
        if (peak_drive > 0.0)
            e.drive = fmax(e.drive, fabs(r->drive[k] - ref->drive[k]) / peak_drive);
        const double dq = fabs(r->input_force[k] - ref->input_force[k]) / (peak_q > 0.0 ? peak_q : 1.0);
        e.input_force = isnan(dq) || isnan(e.input_force) ? NAN : fmax(e.input_force, dq);
    }
    e.t_stop = fabs(r->t[r->rows - 1] - ref->t[ref->rows - 1]);
    sx_linkage_result_destroy(r);
    return e;
}

static sx_linkage *read_linkage(const char *name)
{
    char path[1024], err[SX_ERRLEN];
    snprintf(path, sizeof path, "%s/linkages/%s", SX_DATA_DIR, name);
    sx_linkage *L = NULL;
    if (sx_linkage_read(path, &L, err, sizeof err) != SX_OK) {
        fprintf(stderr, "%s\n", err);
        exit(1);
    }
    return L;
}

static sx_linkage *case_linkage(const char *name, sx_case *c)
{
    char path[1024], err[SX_ERRLEN];
    snprintf(path, sizeof path, "%s/cases/%s", SX_DATA_DIR, name);
    sx_linkage *L = NULL;
    if (sx_case_read(path, c, err, sizeof err) != SX_OK ||
        sx_linkage_from_case(c, &L, err, sizeof err) != SX_OK) {
        fprintf(stderr, "%s\n", err);
        exit(1);
    }
    return L;
}

static sx_linkage *parse_named(const char *name, const char *text)
{
    sx_linkage *L = NULL;
    char err[SX_ERRLEN];
    if (sx_linkage_parse_text(name, text, strlen(text), &L, err, sizeof err) != SX_OK) {
        fprintf(stderr, "%s\n", err);
        exit(1);
    }
    return L;
}

static sx_linkage *parse(const char *text)
{
    sx_linkage *L = NULL;
    char err[SX_ERRLEN];
    if (sx_linkage_parse_text("test.ini", text, strlen(text), &L, err, sizeof err) != SX_OK) {
        fprintf(stderr, "%s\n", err);
        exit(1);
    }
    return L;
}

/* The slider-crank with its input prescribed (cycloidal from 0.5 to 2.5 rad in 0.5 s),
 * the crank's torque its inverse dynamics. */
static const char *slider_crank_motion =
    "[linkage]\nname = slider-crank-motion\ngravity_y = -9.81\n"
    "[ground]\npoint.O = 0 0\n"
    "[body crank]\nmass = 0.3\ninertia = 0.00025\ncom = 0.05 0\npose = 0 0 0.5\n"
    "point.O = 0 0\npoint.A = 0.1 0\n"
    "[body rod]\nmass = 0.6\ninertia = 0.008\ncom = 0.2 0\npose = 0.088 0.048 -0.12\n"
    "point.A = 0 0\npoint.B = 0.4 0\n"
    "[body slider]\nmass = 0.5\ninertia = 0.0001\npose = 0.48 0 0\npoint.B = 0 0\n"
    "[joint O]\ntype = revolute\nfirst = crank.O\nsecond = ground.O\n"
    "[joint A]\ntype = revolute\nfirst = rod.A\nsecond = crank.A\n"
    "[joint B]\ntype = revolute\nfirst = slider.B\nsecond = rod.B\n"
    "[joint guide]\ntype = prismatic\nfirst = slider.B\nsecond = ground.O\naxis = 1 0\n"
    "[load spring]\ntype = spring\nfirst = slider.B\nsecond = ground.O\nstiffness = 50\n"
    "rest_length = 0.4\ndamping = 0.5\n"
    "[input]\njoint = O\nvalue = 0.5\nstop = 2.5\n"
    "[drive]\njoint = O\nmode = motion\nprofile = cycloidal\nmotion_time = 0.5\n"
    "[run]\nt_end = 1\n";

/* A Scotch yoke: the crank's pin A in the yoke's vertical slot (a pin in a slot, closed by
 * a PointInPlane), the yoke on a ground guide (a Slider), a weight welded to it at an angle
 * of 0.3 (a Weld); the input the guide's slide, the drive a force along the guide; a torsion
 * spring-damper at O, a point-to-point spring-damper from the weight to the ground, a body
 * torque and a point force, gravity. */
static const char *scotch_yoke =
    "[linkage]\nname = scotch-yoke\ngravity_y = -9.81\n"
    "[ground]\npoint.O = 0 0\npoint.R = 0.5 0.2\n"
    "[body crank]\nmass = 0.5\ninertia = 0.002\ncom = 0.05 0\npose = 0 0 0.4\n"
    "point.O = 0 0\npoint.A = 0.1 0\n"
    "[body yoke]\nmass = 1\ninertia = 0.02\ncom = 0 0.01\npose = 0.0921060994 0 0\n"
    "point.S = 0 0\npoint.W = 0.2 0\n"
    "[body weight]\nmass = 0.8\ninertia = 0.001\ncom = 0.02 0\npose = 0.2921060994 0 0.3\n"
    "point.W = 0 0\n"
    "[joint O]\ntype = revolute\nfirst = crank.O\nsecond = ground.O\n"
    "[joint guide]\ntype = prismatic\nfirst = yoke.S\nsecond = ground.O\naxis = 1 0\n"
    "[joint slot]\ntype = prismatic\nfirst = crank.A\nsecond = yoke.S\naxis = 0 1\n"
    "keep_angle = no\n"
    "[joint weld]\ntype = fixed\nfirst = weight.W\nsecond = yoke.W\nangle = 0.3\n"
    "[load tors]\ntype = torsion\njoint = O\nstiffness = 0.5\nfree_angle = 0.2\ndamping = 0.01\n"
    "[load spring]\ntype = spring\nfirst = weight.W\nsecond = ground.R\nstiffness = 20\n"
    "rest_length = 0.25\ndamping = 0.3\n"
    "[load twist]\ntype = torque\nbody = crank\ntorque = 0.05\n"
    "[load push]\ntype = force\nat = weight.W\nforce = 0 -2\n"
    "[input]\njoint = guide\nvalue = 0.0921060994\nstop = 0.01\n"
    "[drive]\njoint = guide\nmagnitude = -20\n"
    "[run]\nt_end = 0.5\n";

/* A falling ladder: the rod's foot A in a horizontal ground slot, a plate welded to its
 * top with its point C in a vertical ground slot: both bodies on Planar mobilizers (their
 * slots PointInPlanes), the weld a loop closure (PointOnLine + ConstantAngle); the input the
 * rod's angle, the drive a force table at the rod's middle. */
static const char *ladder =
    "[linkage]\nname = ladder\ngravity_y = -9.81\n"
    "[ground]\npoint.O = 0 0\n"
    "[body rod]\nmass = 1\ninertia = 0.08333333333333333\ncom = 0.5 0\n"
    "pose = 0.4161468365 0 2.0\npoint.A = 0 0\npoint.M = 0.5 0\npoint.W = 1 0\n"
    "[body plate]\nmass = 0.5\ninertia = 0.01\ncom = 0.1 0.05\npose = 0 0.9092974268 2.5\n"
    "point.W = 0 0\npoint.C = 0 0\n"
    "[joint footA]\ntype = prismatic\nfirst = rod.A\nsecond = ground.O\naxis = 1 0\n"
    "keep_angle = no\n"
    "[joint slotC]\ntype = prismatic\nfirst = plate.C\nsecond = ground.O\naxis = 0 1\n"
    "keep_angle = no\n"
    "[joint weld]\ntype = fixed\nfirst = plate.W\nsecond = rod.W\nangle = 0.5\n"
    "[input]\nbody = rod\nvalue = 2.0\nstop = 2.6\n"
    "[drive]\nat = rod.M\ndirection = 1 0\nmode = table\ntable = ladder-push.csv\n"
    "[run]\nt_end = 2\n";

/* A massless block at the end of a pendulum: a leaf in any tree. */
static const char *massless_leaf =
    "[ground]\npoint.O = 0 0\n"
    "[body rod]\nmass = 1\ninertia = 0.1\ncom = 0.5 0\npoint.O = 0 0\npoint.tip = 1 0\n"
    "[body block]\nmass = 0\ninertia = 0\npose = 1 0 0\npoint.P = 0 0\n"
    "[joint pin]\ntype = revolute\nfirst = rod.O\nsecond = ground.O\n"
    "[joint weld]\ntype = fixed\nfirst = block.P\nsecond = rod.tip\n"
    "[input]\njoint = pin\nvalue = 0.3\n[run]\nt_end = 0.1\n";

/* The synthetic linkages (scotch yoke, ladder) read as files of a temporary directory that
 * holds the ladder's force table; dir is filled, *name the linkage's path there. */
static int synthetic_dir(char dir[32], char name[512])
{
    char table_path[512];
    snprintf(dir, 32, "/tmp/sx-simbody-linkage-XXXXXX");
    if (mkdtemp(dir) == NULL)
        return 0;
    snprintf(table_path, sizeof table_path, "%s/ladder-push.csv", dir);
    FILE *f = fopen(table_path, "w");
    if (f == NULL)
        return 0;
    fputs("t,F\n0,0\n0.1,3\n0.3,-1\n", f);
    fclose(f);
    snprintf(name, 512, "%s/ladder.ini", dir);
    return 1;
}

static void synthetic_remove(const char *dir)
{
    char table_path[512];
    snprintf(table_path, sizeof table_path, "%s/ladder-push.csv", dir);
    remove(table_path);
    rmdir(dir);
}

static void table(int n_acc, const double *acc)
{
    static const char *files[] = {"pendulum.ini", "four-bar.ini", "slider-crank.ini"};
    static const char *cases[] = {"tapered-boom.ini", "scissor-arch.ini", "paper.ini"};
    static sx_case c;
    static const char *synthetic[] = {"scotch yoke (test)", "ladder (test)"};
    char dir[32], name[512];
    if (!synthetic_dir(dir, name))
        return;
    printf("| mechanism | accuracy | steps | max input error | max reaction error / peak (joint) | "
           "stop time error (s) | CPU s |\n|---|---|---|---|---|---|---|\n");
    for (int i = 0; i < 8; i++) {
        sx_linkage *L = i < 3   ? read_linkage(files[i])
                        : i < 6 ? case_linkage(cases[i - 3], &c)
                                : parse_named(name, i == 6 ? scotch_yoke : ladder);
        sx_linkage_result *ref = solve_ref(L);
        for (int a = 0; a < n_acc; a++) {
            const errors e = compare(L, ref, acc[a]);
            printf("| %s | %g | %ld | %.2g | %.2g (%s) | %.2g | %.3f |\n",
                   i < 3 ? files[i] : i < 6 ? cases[i - 3] : synthetic[i - 6], acc[a], e.steps,
                   e.input, e.reaction, L->joints[e.worst_joint].name, e.t_stop, e.cpu);
        }
        sx_linkage_result_destroy(ref);
        sx_linkage_destroy(L);
    }
    synthetic_remove(dir);
}

int main(int argc, char **argv)
{
    if (argc > 1 && strcmp(argv[1], "--table") == 0) {
        double acc[16] = {1e-10, SX_SIMBODY_LINKAGE_DEFAULT_ACCURACY, 1e-12};
        int n = 3;
        if (argc > 2)
            for (n = 0; n < 16 && n + 2 < argc; n++)
                acc[n] = strtod(argv[n + 2], NULL);
        table(n, acc);
        return 0;
    }
    static sx_case c;
    /* the targets at the default accuracy */
    static const char *files[] = {"pendulum.ini", "four-bar.ini", "slider-crank.ini"};
    static const char *cases[] = {"tapered-boom.ini", "scissor-arch.ini"};
    for (int i = 0; i < 5; i++) {
        const char *name = i < 3 ? files[i] : cases[i - 3];
        sx_linkage *L = i < 3 ? read_linkage(files[i]) : case_linkage(cases[i - 3], &c);
        /* the four-bar's and the slider-crank's first second and 0.4 s (their full runs,
         * 2 s and 1 s, in --table): the test's time; the crank turns 1.2 and 1.6 times */
        if (i == 1)
            L->t_end = 1.0;
        if (i == 2)
            L->t_end = 0.4;
        sx_linkage_result *ref = solve_ref(L);
        /* the defaults the command uses: a linkage file's, a case's */
        const errors e = compare(L, ref, i < 3 ? SX_SIMBODY_LINKAGE_DEFAULT_ACCURACY
                                               : SX_SIMBODY_DEFAULT_ACCURACY);
        sx_test_true(e.rows == e.rows_ref, "%s: rows %zu vs the solver's %zu", name, e.rows,
                     e.rows_ref);
        sx_test_abs(e.input, 0.0, 1e-9, "%s: max input error", name);
        sx_test_abs(e.reaction, 0.0, 1e-8, "%s: max reaction error / peak force", name);
        sx_test_abs(e.input_force, 0.0, 1e-8, "%s: max input_force error / its peak", name);
        sx_test_abs(e.t_stop, 0.0, 1e-9, "%s: stop time", name);
        if (i == 1) {
            /* the coupler's inertia off by 1e-3 in the engine's model: the reactions leave
             * the bound (so the bound checks the mass properties) */
            const int b = sx_linkage_find_body(L, "coupler");
            L->t_end = 0.3;
            sx_linkage_result *ref_short = solve_ref(L);
            L->bodies[b].inertia *= 1.001;
            const errors bad = compare(L, ref_short, SX_SIMBODY_LINKAGE_DEFAULT_ACCURACY);
            sx_test_true(bad.reaction > 1e-6, "four-bar, coupler inertia +1e-3: reaction error "
                         "%.3g should exceed the bound", bad.reaction);
            sx_linkage_result_destroy(ref_short);
        }
        sx_linkage_result_destroy(ref);
        sx_linkage_destroy(L);
    }
    /* a prescribed motion: the drive is the inverse dynamics' torque at the crank */
    {
        sx_linkage *L = parse(slider_crank_motion);
        sx_linkage_result *ref = solve_ref(L);
        const errors e = compare(L, ref, SX_SIMBODY_LINKAGE_DEFAULT_ACCURACY);
        sx_test_true(e.rows == e.rows_ref, "motion: rows %zu vs %zu", e.rows, e.rows_ref);
        sx_test_abs(e.input, 0.0, 1e-9, "motion: max input error");
        sx_test_abs(e.reaction, 0.0, 1e-8, "motion: max reaction error / peak force");
        sx_test_abs(e.input_force, 0.0, 1e-8, "motion: max input_force error / its peak");
        sx_test_abs(e.drive, 0.0, 1e-8, "motion: max drive error / peak drive");
        sx_linkage_result_destroy(ref);
        sx_linkage_destroy(L);
    }
    /* every joint kind, input kind, load and drive site: against the solver */
    {
        char dir[32], name[512];
        sx_test_true(synthetic_dir(dir, name), "temporary directory with the force table");
        const char *texts[] = {scotch_yoke, ladder};
        const char *names[] = {"scotch-yoke", "ladder"};
        for (int i = 0; i < 2; i++) {
            sx_linkage *L = parse_named(name, texts[i]);
            sx_linkage_result *ref = solve_ref(L);
            const errors e = compare(L, ref, SX_SIMBODY_LINKAGE_DEFAULT_ACCURACY);
            sx_test_true(e.rows == e.rows_ref && e.rows > 10, "%s: rows %zu vs %zu", names[i],
                         e.rows, e.rows_ref);
            sx_test_abs(e.input, 0.0, 1e-9, "%s: max input error", names[i]);
            sx_test_abs(e.reaction, 0.0, 1e-8, "%s: max reaction error / peak force", names[i]);
            sx_test_abs(e.input_force, 0.0, 1e-8, "%s: max input_force error / its peak", names[i]);
            sx_test_abs(e.drive, 0.0, 1e-12, "%s: drive", names[i]);
            sx_test_abs(e.t_stop, 0.0, 1e-9, "%s: stop time", names[i]);
            sx_linkage_result_destroy(ref);
            sx_linkage_destroy(L);
        }
        synthetic_remove(dir);
    }
    /* refusals: one line naming what and why */
    {
        sx_linkage *L = parse(massless_leaf);
        sx_simbody_options o = sx_simbody_default_options();
        sx_linkage_result *r = (sx_linkage_result *)1;
        sx_simbody_linkage_stats st;
        char err[SX_ERRLEN] = "";
        const sx_status s = sx_simbody_linkage_run(L, &o, &r, &st, err, sizeof err);
        sx_test_true(s == SX_ERR_INPUT && r == NULL, "massless leaf: status %d", (int)s);
        sx_test_true(strstr(err, "body 'block' has no mass") != NULL && strchr(err, '\n') == NULL,
                     "massless leaf: message '%s'", err);
        sx_linkage_destroy(L);
    }
    return sx_test_summary("test_simbody_linkage");
}
