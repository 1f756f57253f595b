/* test_ode_linkage.c -- any linkage in ODE (sx_odesim_linkage_run) against the general
 * IC solver (sx_linkage_solve, rk8pd at 1e-12): the shipped pendulum, four-bar and
 * slider-crank, the tapered boom and the scissor arch (scissor chains with units of their
 * own, sx_linkage_from_case). Over compare's ODE ladder (dt 1e-3, 5e-4, 2.5e-4) the errors
 * of the input s and of every joint's reaction (relative to the reference's peak |F|) fall
 * with an observed order >= 1.8 (the target for ODE); a body's inertia off by 1e-3
 * in the engine's model breaks it (the errors stop falling). Also: the refusals of what
 * ODE cannot represent, one line each. `test_ode_linkage table` prints the README's table.
 * SX_VALGRIND_SKIP: ~2e5 steps; test_ode_linkage_short (this file with SX_ODE_LINKAGE_SHORT:
 * every mechanism for 0.1 s at dt 1e-3 against loose bounds, and the refusals) is the one
 * memcheck runs. */
#include "mechanism_linkage_scissor.h"
#include "linkage_solver.h"
#include "odesim.h"
#include "odesim_linkage.h"
#include "sx_test.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#ifdef SX_ODE_LINKAGE_SHORT
#define RUNGS 1
static const double ladder[RUNGS] = {1e-3};
#else
#define RUNGS 3
static const double ladder[RUNGS] = {1e-3, 5e-4, 2.5e-4};
#endif

typedef struct errors {
    double input;    /* max |s - s_ref| over the common sample rows */
    double reaction; /* max over joints and rows of |F - F_ref| / peak |F_ref| (fx, fy; mz
                        over the peak times the length scale) */
    double *joint;   /* per joint, the same */
    double drive;    /* max |drive - drive_ref| / peak |drive_ref| (0 without a drive) */
    double cpu;      /* s */
    double energy;   /* the run's energy residual (of its energy scale) */
    double t_stop;   /* |t_stop - t_stop_ref|, s */
} errors;

/* Linkages that exercise what the shipped ones do not: a table drive, a torsion
 * spring-damper, a point force and a body torque (loaded-pendulum); a pin in a slot and a
 * point-to-point spring-damper (a Scotch yoke); a motion drive (servo-pendulum). */
static const char loaded_pendulum[] =
    "[linkage]\nname = loaded-pendulum\ngravity_y = -9.81\n[ground]\npoint.O = 0 0\n"
    "[body rod]\nmass = 2\ninertia = 0.16666666666666666\ncom = 0.5 0\npose = 0 0 -0.5\n"
    "point.O = 0 0\npoint.tip = 1 0\n"
    "[joint pin]\ntype = revolute\nfirst = rod.O\nsecond = ground.O\n"
    "[input]\njoint = pin\nvalue = -0.5\nrate = 1\n"
    "[drive]\nmode = table\njoint = pin\ntable = force-table.csv\n"
    "[load spring]\ntype = torsion\njoint = pin\nstiffness = 30\nfree_angle = 0.2\ndamping = 0.4\n"
    "[load push]\ntype = force\nat = rod.tip\nforce = 3 -1\n"
    "[load twist]\ntype = torque\nbody = rod\ntorque = 2\n"
    "[run]\nt_end = 1\n";
static const char scotch_yoke[] =
    "[linkage]\nname = scotch-yoke\ngravity_y = -9.81\n[ground]\npoint.O = 0 0\npoint.anchor = -0.5 0\n"
    "[body crank]\nmass = 0.5\ninertia = 0.002\ncom = 0.05 0\npose = 0 0 0.3\npoint.O = 0 0\npoint.A = 0.1 0\n"
    "[body yoke]\nmass = 1\ninertia = 0.01\ncom = 0.02 0.01\npose = 0.09 0 0\npoint.S = 0 0\n"
    "[joint O]\ntype = revolute\nfirst = crank.O\nsecond = ground.O\n"
    "[joint guide]\ntype = prismatic\nfirst = yoke.S\nsecond = ground.O\naxis = 1 0\n"
    "[joint slot]\ntype = prismatic\nfirst = crank.A\nsecond = yoke.S\naxis = 0 1\nkeep_angle = no\n"
    "[load spring]\ntype = spring\nfirst = yoke.S\nsecond = ground.anchor\nstiffness = 200\n"
    "rest_length = 0.5\ndamping = 2\n"
    "[input]\njoint = O\nvalue = 0.3\nrate = 5\n"
    "[drive]\njoint = O\nmagnitude = 0.2\n"
    "[run]\nt_end = 1\n";
static const char servo_pendulum[] =
    "[linkage]\nname = servo-pendulum\ngravity_y = -9.81\n[ground]\npoint.O = 0 0\n"
    "[body rod]\nmass = 2\ninertia = 0.16666666666666666\ncom = 0.5 0\npose = 0 0 -0.5\n"
    "point.O = 0 0\n"
    "[joint pin]\ntype = revolute\nfirst = rod.O\nsecond = ground.O\n"
    "[input]\njoint = pin\nvalue = -0.5\nstop = 1\n"
    "[drive]\nmode = motion\njoint = pin\nmotion_time = 0.8\n"
    "[run]\nt_end = 1\n";

/* text with from replaced by to (in a static buffer), for the variants below. */
static const char *edited(const char *text, const char *from, const char *to)
{
    static char out[4096];
    const char *at = strstr(text, from);
    snprintf(out, sizeof out, "%.*s%s%s", (int)(at - text), text, to, at + strlen(from));
    return out;
}

/* A fixed joint: a bar welded across the pendulum's tip at 0.7 rad. */
static const char welded_pendulum[] =
    "[linkage]\nname = welded-pendulum\ngravity_y = -9.81\n[ground]\npoint.O = 0 0\n"
    "[body rod]\nmass = 2\ninertia = 0.16666666666666666\ncom = 0.5 0\npose = 0 0 -0.5\n"
    "point.O = 0 0\npoint.tip = 1 0\n"
    "[body bar]\nmass = 0.7\ninertia = 0.02\ncom = 0.1 0.05\npose = 0.8 -0.5 0.2\npoint.W = 0 0\n"
    "[joint pin]\ntype = revolute\nfirst = rod.O\nsecond = ground.O\n"
    "[joint weld]\ntype = fixed\nfirst = bar.W\nsecond = rod.tip\nangle = 0.7\n"
    "[input]\njoint = pin\nvalue = -0.5\nrate = 1\n"
    "[run]\nt_end = 1\n";

static sx_linkage *parse(const char *name, const char *text)
{
    char path[512], err[SX_ERRLEN];
    snprintf(path, sizeof path, "%s/cases/%s.ini", SX_DATA_DIR, name); /* the table's folder */
    sx_linkage *L = NULL;
    const sx_status st = sx_linkage_parse_text(path, text, strlen(text), &L, err, sizeof err);
    sx_test_true(st == SX_OK, "%s parses: %s", name, st == SX_OK ? "" : err);
    return L;
}

static sx_linkage *load(const char *name, sx_case *c)
{
    if (strcmp(name, "loaded-pendulum") == 0)
        return parse(name, loaded_pendulum);
    if (strcmp(name, "scotch-yoke") == 0)
        return parse(name, scotch_yoke);
    if (strcmp(name, "servo-pendulum") == 0)
        return parse(name, servo_pendulum);
    if (strcmp(name, "welded-pendulum") == 0)
        return parse(name, welded_pendulum);
    if (strcmp(name, "reversed-pendulum") == 0) { /* the ground the pin's first member */
        char text[4096];
        snprintf(text, sizeof text, "%s", edited(loaded_pendulum, "first = rod.O\nsecond = ground.O",
                                                 "first = ground.O\nsecond = rod.O"));
        snprintf(text, sizeof text, "%s", edited(text, "value = -0.5\nrate = 1", "value = 0.5\nrate = -1"));
        return parse(name, edited(text, "free_angle = 0.2", "free_angle = -0.2"));
    }
    char path[512], err[SX_ERRLEN];
    /* "+massive": a massive K0 (no inertia: its angle held by the guide), gravity and
     * pivot springs-dampers */
    const char *plus = strchr(name, '+');
    snprintf(path, sizeof path, "%s/%.*s", SX_DATA_DIR, plus ? (int)(plus - name) : (int)strlen(name),
             name);
    sx_linkage *L = NULL;
    sx_status st;
    if (strstr(name, "cases/") != NULL) {
        st = sx_case_read(path, c, err, sizeof err);
        if (plus != NULL) {
            c->slider_mass = 0.5;
            c->gravity[1] = -9.81;
            c->pivot_stiffness = 2.0;
            c->pivot_damping = 0.05;
        }
        if (st == SX_OK)
            st = sx_linkage_from_case(c, &L, err, sizeof err);
    } else {
        st = sx_linkage_read(path, &L, err, sizeof err);
    }
    sx_test_true(st == SX_OK, "%s loads: %s", name, st == SX_OK ? "" : err);
    return L;
}

static double length_scale(const sx_linkage *L)
{
    double s = 0.0;
    for (int p = 0; p < L->point_count; p++)
        s = fmax(s, hypot(L->points[p].local[0], L->points[p].local[1]));
    return s > 0.0 ? s : 1.0;
}

/* The errors of r against ref on their common sample rows (the stop rows differ). */
static void compare(const sx_linkage *L, const sx_linkage_result *ref, const sx_linkage_result *r,
                    errors *e)
{
    double peak = 0.0;
    for (size_t k = 0; k < ref->rows; k++)
        for (int j = 0; j < L->joint_count; j++) {
            const double *f = sx_linkage_result_reaction(ref, k, j);
            peak = fmax(peak, hypot(f[SX_LJ_FX], f[SX_LJ_FY]));
        }
    double drive_peak = 0.0;
    for (size_t k = 0; k < ref->rows; k++)
        drive_peak = fmax(drive_peak, fabs(ref->drive[k]));
    const double scale = length_scale(L);
    e->drive = 0.0;
    const size_t rows = (ref->rows < r->rows ? ref->rows : r->rows) - 1;
    e->input = e->reaction = 0.0;
    for (int j = 0; j < L->joint_count; j++)
        e->joint[j] = 0.0;
    for (size_t k = 0; k < rows; k++) {
        if (ref->t[k] != r->t[k])
            break;
        e->input = fmax(e->input, fabs(r->input[3 * k] - ref->input[3 * k]));
        if (drive_peak > 0.0)
            e->drive = fmax(e->drive, fabs(r->drive[k] - ref->drive[k]) / drive_peak);
        for (int j = 0; j < L->joint_count; j++) {
            const double *a = sx_linkage_result_reaction(r, k, j);
            const double *b = sx_linkage_result_reaction(ref, k, j);
            const double d = fmax(fmax(fabs(a[0] - b[0]), fabs(a[1] - b[1])),
                                  fabs(a[2] - b[2]) / scale) / peak;
            e->joint[j] = fmax(e->joint[j], d);
            e->reaction = fmax(e->reaction, d);
        }
    }
}

/* ODE over the ladder against ref: errors per rung; 0 if a run failed. */
static int ladder_errors(const sx_linkage *L, const sx_linkage_result *ref, errors *e)
{
    for (int i = 0; i < RUNGS; i++) {
        sx_odesim_options opt = sx_odesim_default_options();
        opt.dt = ladder[i];
        sx_linkage_result *r = NULL;
        sx_odesim_linkage_stats st;
        char err[SX_ERRLEN];
        const sx_status s = sx_odesim_linkage_run(L, &opt, &r, &st, err, sizeof err);
        sx_test_true(s == SX_OK, "%s: ode at dt %g: %s", L->name, ladder[i], s == SX_OK ? "" : err);
        if (s != SX_OK)
            return 0;
        compare(L, ref, r, &e[i]);
        e[i].cpu = st.run.us_per_step * 1e-6 * (double)st.run.steps;
        e[i].energy = st.run.energy_residual;
        e[i].t_stop = fabs(r->t[r->rows - 1] - ref->t[ref->rows - 1]);
        sx_linkage_result_destroy(r);
    }
    return 1;
}

/* An error at rounding (below ROUNDING: the deadbeat servo's s, a table's drive) has no
 * order to observe: it counts as converged. */
#define ROUNDING 1e-10
static double order(double coarse, double fine, double ratio)
{
    return fine < ROUNDING ? INFINITY : log(coarse / fine) / log(ratio);
}

/* The observed orders of s and of every joint over the ladder: their smallest. */
static double min_order(const sx_linkage *L, const errors *e, int *worst_joint)
    __attribute__((unused)); /* not in the short variant */
static double min_order(const sx_linkage *L, const errors *e, int *worst_joint)
{
    double worst = INFINITY;
    *worst_joint = -1;
    for (int i = 0; i + 1 < RUNGS; i++) {
        const double r = ladder[i] / ladder[i + 1];
        worst = fmin(worst, order(e[i].input, e[i + 1].input, r));
        worst = fmin(worst, order(e[i].drive, e[i + 1].drive, r));
        worst = fmin(worst, order(e[i].energy, e[i + 1].energy, r)); /* the balance, too */
        worst = fmin(worst, order(e[i].t_stop, e[i + 1].t_stop, r));
        for (int j = 0; j < L->joint_count; j++) {
            const double o = order(e[i].joint[j], e[i + 1].joint[j], r);
            if (o < worst) {
                worst = o;
                *worst_joint = j;
            }
        }
    }
    return worst;
}

static void one_mechanism(const char *name, int table)
{
    sx_case *c = calloc(1, sizeof *c);
    sx_linkage *L = load(name, c);
    if (L == NULL) {
        free(c);
        return;
    }
#ifdef SX_ODE_LINKAGE_SHORT
    L->t_end = fmin(L->t_end, 0.1);
#endif
    sx_linkage_options lo = sx_linkage_options_default();
    sx_linkage_result *ref = NULL;
    sx_linkage_stats ls;
    char err[SX_ERRLEN];
    sx_status st = sx_linkage_solve(L, &lo, &ref, &ls, err, sizeof err);
    sx_test_true(st == SX_OK, "%s: reference: %s", name, st == SX_OK ? "" : err);
    errors e[RUNGS];
    for (int i = 0; i < RUNGS; i++)
        e[i].joint = calloc((size_t)L->joint_count, sizeof(double));
#ifdef SX_ODE_LINKAGE_SHORT
    if (st == SX_OK && ladder_errors(L, ref, e))
        sx_test_true(e[0].input < 1e-2 && e[0].reaction < 5e-2,
                     "%s: 0.1 s at dt 1e-3: input error %.3g < 1e-2, reaction error %.3g < 5e-2",
                     name, e[0].input, e[0].reaction);
    (void)table;
#else
    if (st == SX_OK && ladder_errors(L, ref, e)) {
        int wj;
        const double o = min_order(L, e, &wj);
        sx_test_true(o >= 1.8, "%s: observed order %.3g >= 1.8 (worst: %s)", name, o,
                     wj < 0 ? "the input" : L->joints[wj].name);
        for (int i = 0; table && i < RUNGS; i++)
            printf("| %s | dt %g | %.2e | %.2e | %.2e | %.2e | %.2e | %.3f |\n", name, ladder[i],
                   e[i].input, e[i].reaction, e[i].drive, e[i].energy, e[i].t_stop, e[i].cpu);
        if (table)
            printf("|   | observed order (smallest of s, drive, energy, t_stop and every joint: %s) | %.2f | | | | | |\n",
                   wj < 0 ? "s, drive, energy or t_stop" : L->joints[wj].name, o);
        /* an inertia off by 1e-3 in the model: the errors stop falling */
        if (strstr(name, "four-bar") != NULL) {
            L->bodies[2].inertia *= 1.001;
            if (ladder_errors(L, ref, e)) {
                const double bad = min_order(L, e, &wj);
                sx_test_true(bad < 1.8, "%s: the coupler's inertia off by 1e-3 is seen: order %.3g < 1.8",
                             name, bad);
            }
        }
    }
#endif
    for (int i = 0; i < RUNGS; i++)
        free(e[i].joint);
    sx_linkage_result_destroy(ref);
    sx_linkage_destroy(L);
    free(c);
}

/* What ODE cannot represent is refused in one line naming it (SX_ERR_INPUT). */
static void refused(const char *what, const char *from, const char *to, const char *expect)
{
    char text[sizeof servo_pendulum + 256];
    const char *at = strstr(servo_pendulum, from);
    snprintf(text, sizeof text, "%.*s%s%s", (int)(at - servo_pendulum), servo_pendulum, to,
             at + strlen(from));
    sx_linkage *L = parse(what, text);
    if (L == NULL)
        return;
    sx_odesim_options opt = sx_odesim_default_options();
    sx_linkage_result *r = NULL;
    sx_odesim_linkage_stats st;
    char err[SX_ERRLEN] = "";
    const sx_status s = sx_odesim_linkage_run(L, &opt, &r, &st, err, sizeof err);
    sx_test_true(s == SX_ERR_INPUT && r == NULL, "%s: refused (status %d)", what, (int)s);
    sx_test_true(strstr(err, expect) != NULL && strchr(err, '\n') == NULL,
                 "%s: one line naming '%s': %s", what, expect, err);
    sx_linkage_destroy(L);
}

int main(int argc, char **argv)
{
    refused("massless rod", "mass = 2\ninertia = 0.16666666666666666", "mass = 0\ninertia = 0",
            "body 'rod': mass and inertia 0: ODE needs a positive mass; a massless body is taken "
            "only as a slide block");
    refused("rod without inertia", "inertia = 0.16666666666666666", "inertia = 0",
            "body 'rod': inertia 0: ODE needs a positive inertia for a body that turns");
    refused("motion on a body", "joint = pin\nmotion_time", "body = rod\nmotion_time",
            "drive: motion mode is built only on the input's own revolute joint");
    const int table = argc > 1 && strcmp(argv[1], "table") == 0;
    const char *names[] = {"linkages/pendulum.ini", "linkages/four-bar.ini",
                           "linkages/slider-crank.ini", "cases/tapered-boom.ini",
                           "cases/scissor-arch.ini", "cases/tapered-boom.ini+massive", "loaded-pendulum", "scotch-yoke",
                           "servo-pendulum", "reversed-pendulum", "welded-pendulum"};
    for (size_t i = 0; i < sizeof names / sizeof *names; i++)
        one_mechanism(names[i], table);
    return sx_test_summary("test_ode_linkage");
}
