/* cmd_benchmark.c -- `scissor-xval benchmark`: the published benchmark problems
 * (benchmark/, docs/benchmarks-problems.md) run in every model that can represent them
 * (today the general IC solver, `linkage`), at a small work-precision ladder of the
 * solver's tolerance, scored as their authors score them.
 *
 * The verdict (exit 1 when it fails): at the tightest rung of the ladder, for the models
 * that ran,
 * - andrews: >= 10 significant correct digits (the test set's scd) in each of the seven
 *   angles, seven rates and six multipliers at t = 0.03;
 * - A01, A02, double_four_bar: the A Coruna error within the high-precision acceptance
 *   (1e-3);
 * - double_four_bar also: the energy residual (linkage's, max |E - E0| / the energy scale)
 *   below 1e-10 and B0 at t = 10 s within 5e-9 m of the reference in x and y (its eight
 *   printed decimals);
 * and every run of the ladder completed (a run the solver refuses is not done). The looser
 * rungs are reported, not claimed. Models not built from linkages yet are listed as such
 * (not run, not failed). */
#include "benchmark.h"
#include "commands.h"
#include "compare.h"
#include "linkage_solver.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <time.h>

static void benchmark_usage(FILE *out)
{
    fputs("usage: scissor-xval benchmark [NAME ...] [--models LIST] [--ladder quick|full]\n"
          "                              [-o DIR] [-q]\n\n"
          "Run the published benchmark problems (docs/benchmarks-problems.md) in every model\n"
          "that can represent them, at a work-precision ladder of the solver's tolerance,\n"
          "and score them as their authors do. NAME: andrews (Andrews' squeezing mechanism,\n"
          "Bari test set), A01 (simple pendulum), A02 (N four-bar chain, N = 40),\n"
          "double_four_bar (the IFToMM double four-bar); default all four.\n\n"
          "  --models LIST         comma-separated, from linkage, ode, simbody, mujoco\n"
          "                        (default all; today only linkage, the general IC solver,\n"
          "                        is built from a linkage: the others are listed in the\n"
          "                        report as not yet built)\n"
          "  --ladder quick|full   the solver tolerances: quick 1e-8, 1e-12; full (default)\n"
          "                        1e-6, 1e-8, 1e-10, 1e-12\n"
          "  -o, --output DIR      output directory (default out/benchmark)\n"
          "  -q, --quiet           no summary on stdout, no progress lines on stderr\n"
          "  -h, --help            this help\n\n"
          "Writes DIR/benchmark.csv (benchmark,model,setting,quantity,t,value,reference,\n"
          "abs_err,rel_err,digits,cpu_s: andrews' 27 quantities at t = 0.03 and its scd,\n"
          "mescd; for A01, A02, double_four_bar the reference variables at the last output\n"
          "step, the A Coruna error, the energy residual), DIR/results/NAME_MODEL_TOL.txt\n"
          "(each run in the library's results-file layout: t then the reference variables),\n"
          "DIR/benchmark.md (accuracy by each problem's definition, CPU time, acceptance,\n"
          "beside the published figures) and DIR/plots/NAME.png (work-precision, gnuplot).\n\n"
          "Verdict, at the tightest rung: andrews >= 10 digits in the angles, rates and\n"
          "multipliers; A01, A02, double_four_bar within the high-precision acceptance\n"
          "(1e-3); double_four_bar's energy residual < 1e-10 and B0(10 s) within 5e-9 m of\n"
          "the reference; and every run completed.\n\n"
          "Exit status: 0 every run done and the verdict holds, 1 a run failed or the verdict\n"
          "does not hold (benchmark.md says which), 2 bad input, 130 interrupted\n"
          "(SIGINT/SIGTERM; no file is left half-written, benchmark.csv and .md not written).\n",
          out);
}

enum { MODEL_LINKAGE, MODEL_ODE, MODEL_SIMBODY, MODEL_MUJOCO, MODEL_COUNT };
static const char *const model_names[MODEL_COUNT] = {"linkage", "ode", "simbody", "mujoco"};
#define PROBLEM_COUNT 4
#define LADDER_MAX 4
static const double ladder_full[] = {1e-6, 1e-8, 1e-10, 1e-12};
static const double ladder_quick[] = {1e-8, 1e-12};

/* The verdict's limits (the header comment). */
#define ANDREWS_DIGITS 10.0
#define DFB_ENERGY 1e-10
#define DFB_POSITION 5e-9
#define DFB_T 10.0

/* The 20 components of the Andrews target: angles 0..6, rates 7..13, multipliers 21..26. */
static int andrews_targeted(int i)
{
    return i < 14 || i >= 21;
}

typedef struct run {
    double tolerance;
    int done;              /* the solver finished */
    char error[SX_ERRLEN]; /* its message otherwise */
    double cpu_s;
    long steps, rejected;
    double energy_residual;
    /* andrews */
    double y[SX_ANDREWS_COMPONENTS];
    double scd_target, scd_all, mescd;
    /* A Coruna problems */
    sx_bench_error err;
    sx_bench_acceptance accept;
    double b0_end[4]; /* the reference variables at the last output step */
} run;

typedef struct problem_runs {
    sx_bench_problem p;
    int runs;
    run r[LADDER_MAX];
    sx_bench_history ref; /* A Coruna problems */
    int plot_made;
} problem_runs;

static double cpu_seconds(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static sx_status build_problem(sx_bench_problem p, sx_linkage **L)
{
    switch (p) {
    case SX_BENCH_ANDREWS:
        return sx_benchmark_andrews(L);
    case SX_BENCH_A01:
        return sx_benchmark_pendulum(L);
    case SX_BENCH_A02:
        return sx_benchmark_four_bar_chain(SX_BENCH_A02_WINDOWS, L);
    case SX_BENCH_DOUBLE_FOUR_BAR:
        return sx_benchmark_double_four_bar(L);
    }
    return SX_ERR_INPUT;
}

/* The reported point: A01's P1 on the pendulum, the chains' B0 (crank0's tip). */
static int reported_point(const sx_linkage *L, sx_bench_problem p)
{
    if (p == SX_BENCH_A01)
        return sx_linkage_find_point(L, sx_linkage_find_body(L, "pendulum"), "P1");
    return sx_linkage_find_point(L, sx_linkage_find_body(L, "crank0"), "B");
}

/* Andrews: the 27 quantities at the last row (t = 0.03) and the scores. */
static sx_status score_andrews(const sx_linkage *L, const sx_linkage_result *res, run *r, char *err,
                               size_t errlen)
{
    const size_t last = res->rows - 1;
    if (fabs(res->t[last] - SX_ANDREWS_T_END) > 1e-12) {
        snprintf(err, errlen, "andrews: the run ends at t = %.17g s, not at 0.03", res->t[last]);
        return SX_ERR_NUMERIC;
    }
    double phi[8] = {0}, omega[8] = {0}, alpha[8] = {0}, reaction[3][2];
    for (int b = 1; b <= 7; b++) {
        const double *q = sx_linkage_result_body(res, last, b);
        phi[b] = q[SX_LB_PHI];
        omega[b] = q[SX_LB_OMEGA];
        alpha[b] = q[SX_LB_ALPHA];
    }
    static const char *const e_joints[3] = {"E3", "E4", "E6"};
    for (int k = 0; k < 3; k++) {
        const int j = sx_linkage_find_joint(L, e_joints[k]);
        if (j < 0) {
            snprintf(err, errlen, "andrews: no joint %s in the built linkage", e_joints[k]);
            return SX_ERR_INPUT;
        }
        const double *f = sx_linkage_result_reaction(res, last, j);
        reaction[k][0] = f[SX_LJ_FX];
        reaction[k][1] = f[SX_LJ_FY];
    }
    sx_benchmark_andrews_quantities(phi, omega, alpha, (const double(*)[2])reaction, r->y);
    double ty[20], tref[20];
    int n = 0;
    for (int i = 0; i < SX_ANDREWS_COMPONENTS; i++)
        if (andrews_targeted(i)) {
            ty[n] = r->y[i];
            tref[n++] = sx_andrews_reference[i];
        }
    r->scd_target = sx_bench_scd(ty, tref, (size_t)n);
    r->scd_all = sx_bench_scd(r->y, sx_andrews_reference, SX_ANDREWS_COMPONENTS);
    r->mescd = sx_bench_mescd(r->y, sx_andrews_reference, SX_ANDREWS_COMPONENTS, r->tolerance,
                              r->tolerance);
    return SX_OK;
}

/* A Coruna problems: the run on the reference's grid (row times matched to 1e-9 s). */
static sx_status run_history(const sx_linkage *L, sx_bench_problem p, const sx_linkage_result *res,
                             const sx_bench_history *ref, sx_bench_history *out, char *err,
                             size_t errlen)
{
    const int pt = reported_point(L, p);
    if (pt < 0) {
        snprintf(err, errlen, "%s: the reported point is not in the built linkage",
                 sx_bench_problem_name(p));
        return SX_ERR_INPUT;
    }
    out->rows = ref->rows;
    out->columns = ref->columns;
    out->names = ref->names;
    out->values = malloc(ref->rows * ref->columns * sizeof *out->values);
    if (!out->values)
        return SX_ERR_NOMEM;
    size_t j = 0;
    for (size_t k = 0; k < ref->rows; k++) {
        const double t = ref->values[k * ref->columns];
        while (j < res->rows && res->t[j] < t - 1e-9)
            j++;
        if (j == res->rows || fabs(res->t[j] - t) > 1e-9) {
            snprintf(err, errlen, "%s: the run has no sample at the output time t = %.17g s",
                     sx_bench_problem_name(p), t);
            sx_bench_history_free(out);
            return SX_ERR_NUMERIC;
        }
        const double *q = sx_linkage_result_point(res, j, pt);
        double *row = out->values + k * ref->columns;
        row[0] = res->t[j];
        for (size_t c = 1; c < ref->columns; c++)
            row[c] = q[c - 1]; /* x, y, vx, vy: the hinge fields' order */
    }
    return SX_OK;
}

/* One run of problem p at tolerance tol; SX_OK also when the solver refused (r->done = 0);
 * SX_ERR_INTERRUPTED or a failure of ours (writing) otherwise. */
static sx_status run_one(problem_runs *pr, run *r, const char *dir, char *err, size_t errlen)
{
    sx_linkage *L = NULL;
    sx_status st = build_problem(pr->p, &L);
    if (st != SX_OK) {
        snprintf(err, errlen, "%s: the problem could not be built", sx_bench_problem_name(pr->p));
        return st;
    }
    sx_linkage_options opt = sx_linkage_options_default();
    opt.tolerance = r->tolerance;
    sx_linkage_result *res = NULL;
    sx_linkage_stats stats;
    const double c0 = cpu_seconds();
    st = sx_linkage_solve(L, &opt, &res, &stats, r->error, sizeof r->error);
    r->cpu_s = cpu_seconds() - c0;
    if (st == SX_ERR_INTERRUPTED || sx_interrupted()) {
        sx_linkage_result_destroy(res);
        sx_linkage_destroy(L);
        snprintf(err, errlen, "interrupted");
        return SX_ERR_INTERRUPTED;
    }
    if (st != SX_OK) {
        sx_linkage_destroy(L);
        return SX_OK; /* a run not done: reported, fails the verdict */
    }
    r->steps = stats.steps;
    r->rejected = stats.rejected;
    r->energy_residual = stats.energy_residual;
    char name[128];
    snprintf(name, sizeof name, "%s_linkage_%.0e.txt", sx_bench_problem_name(pr->p), r->tolerance);
    if (pr->p == SX_BENCH_ANDREWS) {
        st = score_andrews(L, res, r, r->error, sizeof r->error);
        if (st == SX_OK) {
            /* no results-file layout in the test set: one line, t then its 27 components */
            double row[1 + SX_ANDREWS_COMPONENTS];
            row[0] = SX_ANDREWS_T_END;
            memcpy(row + 1, r->y, sizeof r->y);
            sx_bench_history h = {.rows = 1, .columns = 1 + SX_ANDREWS_COMPONENTS, .values = row};
            st = sx_bench_results_write(&h, dir, name, err, errlen);
            if (st != SX_OK) {
                sx_linkage_result_destroy(res);
                sx_linkage_destroy(L);
                return st;
            }
            r->done = 1;
        }
    } else {
        sx_bench_history h = {0};
        st = run_history(L, pr->p, res, &pr->ref, &h, r->error, sizeof r->error);
        if (st == SX_OK)
            st = sx_bench_acoruna_error(&h, &pr->ref, SX_BENCH_ACORUNA_THRESHOLD, &r->err, r->error,
                                        sizeof r->error);
        if (st == SX_OK) {
            r->accept = sx_bench_acoruna_accept(r->err.error);
            memcpy(r->b0_end, h.values + (h.rows - 1) * h.columns + 1,
                   (h.columns - 1) * sizeof *r->b0_end);
            st = sx_bench_results_write(&h, dir, name, err, errlen);
            sx_bench_history_free(&h);
            if (st != SX_OK) {
                sx_linkage_result_destroy(res);
                sx_linkage_destroy(L);
                return st;
            }
            r->done = 1;
        }
        sx_bench_history_free(&h);
    }
    sx_linkage_result_destroy(res);
    sx_linkage_destroy(L);
    return SX_OK;
}

/* The claims of the verdict for one run (the tightest rung); a reason into why when not. */
static int run_holds(const problem_runs *pr, const run *r, char *why, size_t len)
{
    why[0] = '\0';
    if (!r->done) {
        snprintf(why, len, "run not done: %s", r->error);
        return 0;
    }
    if (pr->p == SX_BENCH_ANDREWS) {
        if (!(r->scd_target >= ANDREWS_DIGITS)) {
            snprintf(why, len,
                     "%.2f significant digits in the angles, rates and multipliers "
                     "(target >= 10)",
                     r->scd_target);
            return 0;
        }
        return 1;
    }
    if (r->accept != SX_BENCH_HIGH) {
        snprintf(why, len, "A Coruna error %.3g above the high-precision acceptance 1e-3",
                 r->err.error);
        return 0;
    }
    if (pr->p == SX_BENCH_DOUBLE_FOUR_BAR) {
        const size_t last = pr->ref.rows - 1;
        const double *ref = pr->ref.values + last * pr->ref.columns;
        if (!(r->energy_residual < DFB_ENERGY)) {
            snprintf(why, len, "energy residual %.3g (target < 1e-10)", r->energy_residual);
            return 0;
        }
        if (!(fabs(ref[0] - DFB_T) < 1e-9 && fabs(r->b0_end[0] - ref[1]) <= DFB_POSITION &&
              fabs(r->b0_end[1] - ref[2]) <= DFB_POSITION)) {
            snprintf(why, len, "B0(10 s) = (%.10f, %.10f), reference (%.10f, %.10f): beyond 5e-9",
                     r->b0_end[0], r->b0_end[1], ref[1], ref[2]);
            return 0;
        }
    }
    return 1;
}

static void csv_row(sx_text *t, const char *bench, const char *model, double tol,
                    const char *quantity, double time, double value, double reference, double cpu)
{
    const double abs_err = fabs(value - reference);
    const double rel_err = reference != 0.0 ? abs_err / fabs(reference) : NAN;
    const double digits = sx_bench_scd_component(value, reference);
    sx_text_printf(t, "%s,%s,tolerance=%.0e,%s,%.17g,%.17g,%.17g,%.6e,%.6e,%.4f,%.6f\n", bench,
                   model, tol, quantity, time, value, reference, abs_err, rel_err, digits, cpu);
}

/* A score row: no reference, its value the score itself. */
static void csv_score(sx_text *t, const char *bench, const char *model, double tol,
                      const char *quantity, double time, double value, double cpu)
{
    sx_text_printf(t, "%s,%s,tolerance=%.0e,%s,%.17g,%.17g,,,,,%.6f\n", bench, model, tol, quantity,
                   time, value, cpu);
}

static void write_csv_rows(sx_text *t, const problem_runs *pr)
{
    const char *b = sx_bench_problem_name(pr->p);
    for (int k = 0; k < pr->runs; k++) {
        const run *r = &pr->r[k];
        if (!r->done)
            continue;
        if (pr->p == SX_BENCH_ANDREWS) {
            for (int i = 0; i < SX_ANDREWS_COMPONENTS; i++)
                csv_row(t, b, "linkage", r->tolerance, sx_andrews_component_names[i],
                        SX_ANDREWS_T_END, r->y[i], sx_andrews_reference[i], r->cpu_s);
            csv_score(t, b, "linkage", r->tolerance, "scd_target", SX_ANDREWS_T_END, r->scd_target,
                      r->cpu_s);
            csv_score(t, b, "linkage", r->tolerance, "scd", SX_ANDREWS_T_END, r->scd_all, r->cpu_s);
            csv_score(t, b, "linkage", r->tolerance, "mescd", SX_ANDREWS_T_END, r->mescd, r->cpu_s);
        } else {
            const size_t last = pr->ref.rows - 1;
            const double *ref = pr->ref.values + last * pr->ref.columns;
            for (size_t c = 1; c < pr->ref.columns; c++)
                csv_row(t, b, "linkage", r->tolerance, pr->ref.names[c], ref[0], r->b0_end[c - 1],
                        ref[c], r->cpu_s);
            csv_score(t, b, "linkage", r->tolerance, "acoruna_error",
                      pr->ref.values[r->err.row * pr->ref.columns], r->err.error, r->cpu_s);
        }
        csv_score(t, b, "linkage", r->tolerance, "energy_residual", NAN, r->energy_residual,
                  r->cpu_s);
        csv_score(t, b, "linkage", r->tolerance, "steps", NAN, (double)r->steps, r->cpu_s);
    }
}

/* The work-precision plot of one problem: DIR/plots/NAME.dat, .gp, .png. */
static sx_status write_plot(problem_runs *pr, const char *dir, char *err, size_t errlen)
{
    char plots[1024];
    snprintf(plots, sizeof plots, "%s/plots", dir);
    sx_status st = sx_mkdir_p(plots, err, errlen);
    if (st != SX_OK)
        return st;
    const char *b = sx_bench_problem_name(pr->p);
    const int andrews = pr->p == SX_BENCH_ANDREWS;
    sx_text dat = {0}, gp = {0};
    sx_text_printf(&dat, "# %s, model linkage: tolerance cpu_s %s\n", b,
                   andrews ? "scd_target scd mescd" : "acoruna_error");
    int points = 0;
    for (int k = 0; k < pr->runs; k++) {
        const run *r = &pr->r[k];
        if (!r->done)
            continue;
        points++;
        if (andrews)
            sx_text_printf(&dat, "%.0e %.6e %.4f %.4f %.4f\n", r->tolerance, r->cpu_s,
                           r->scd_target, r->scd_all, r->mescd);
        else
            sx_text_printf(&dat, "%.0e %.6e %.6e\n", r->tolerance, r->cpu_s, r->err.error);
    }
    char dname[160];
    snprintf(dname, sizeof dname, "%s.dat", b);
    st = sx_text_write(&dat, plots, dname, err, errlen);
    if (st != SX_OK || points == 0)
        return st;
    sx_text_printf(
        &gp,
        "# work-precision of %s (scissor-xval benchmark): gnuplot -e \"fmt='png'\" %s.gp\n"
        "if (!exists('fmt')) fmt = 'png'\n"
        "set terminal pngcairo size 800,560 font ',11'\n"
        "set output '%s.png'\n"
        "set title '%s: work-precision, general IC solver (linkage), rk8pd tolerance "
        "ladder' noenhanced\n"
        "set xlabel 'CPU time (s)'\nset logscale x\nset grid\nset key bottom right\n"
        "set offsets graph 0.05, graph 0.05, graph 0.05, graph 0.05\n",
        b, b, b, b);
    if (andrews)
        sx_text_printf(&gp,
                       "set ylabel 'significant correct digits at t = 0.03'\n"
                       "plot '%s.dat' u 2:3 w lp pt 7 t 'scd, angles/rates/multipliers', "
                       "'' u 2:4 w lp pt 5 t 'scd, all 27', '' u 2:5 w lp pt 9 t 'mescd', "
                       "10 w l dt 2 lc rgb 'black' t 'target 10 digits', "
                       "'' u 2:3:1 w labels offset 0,1 notitle\n",
                       b);
    else
        sx_text_printf(&gp,
                       "set ylabel 'A Coruna error'\nset logscale y\nset format y '%%.0e'\n"
                       "plot '%s.dat' u 2:3 w lp pt 7 t 'linkage', "
                       "1e-3 w l dt 2 lc rgb 'black' t 'high precision 1e-3', "
                       "1e-1 w l dt 3 lc rgb 'gray40' t 'low precision 1e-1', "
                       "'' u 2:3:1 w labels offset 0,1 notitle\n",
                       b);
    char gname[160];
    snprintf(gname, sizeof gname, "%s.gp", b);
    st = sx_text_write(&gp, plots, gname, err, errlen);
    if (st != SX_OK)
        return st;
    pid_t pid = sx_compare_gnuplot_start(plots, "fmt", "png", gname, ".");
    const int rc = pid > 0 ? sx_compare_gnuplot_wait(pid) : 127;
    pr->plot_made = rc == 0;
    return sx_interrupted() ? SX_ERR_INTERRUPTED : SX_OK;
}

static const char *acceptance_mark(sx_bench_acceptance a, sx_bench_acceptance level)
{
    return a >= level ? "pass" : "fail";
}

/* The published figures of a problem, beside ours (other machines). */
static void md_published(sx_text *m, sx_bench_problem p)
{
    sx_text_printf(m, "\nPublished figures (another machine):\n\n");
    switch (p) {
    case SX_BENCH_ANDREWS:
        sx_text_printf(m, "- PSIDE (test set reference run, rtol = atol = 1e-14, Cray C90): 1112 "
                          "steps (1022 accepted), 26000 f evaluations, 173 Jacobians, 2056 LU "
                          "decompositions, 56.74 s CPU.\n"
                          "- OpenSim 3.2 (A03, Andrews): 0.384 s CPU, another machine: i5-4570 "
                          "3.2 GHz, Windows 8.1.\n");
        break;
    case SX_BENCH_A01:
        sx_text_printf(m, "- OpenSim 3.2: 0.637 s CPU, another machine: i5-4570 3.2 GHz, Windows "
                          "8.1 (its accuracy not stated with the time).\n");
        break;
    case SX_BENCH_A02:
        sx_text_printf(m, "- OpenSim 3.2: 0.455 s CPU, another machine: i5-4570 3.2 GHz; its A02 "
                          "run had N = 2 for 10 s (our double_four_bar), not N = 40 for 20 s.\n");
        break;
    case SX_BENCH_DOUBLE_FOUR_BAR:
        sx_text_printf(m, "- OpenSim 3.2's A02 with N = 2, 10 s: 0.455 s CPU, another machine: "
                          "i5-4570 3.2 GHz.\n- Exudyn (generalized-alpha, h = 1.25e-4): B0(10 s) "
                          "= (0.3284573768, 0.9445187937).\n");
        break;
    }
}

static void write_md_problem(sx_text *m, const problem_runs *pr, const int *models, int *verdict_ok)
{
    const char *b = sx_bench_problem_name(pr->p);
    sx_text_printf(m, "\n## %s\n\n", b);
    if (pr->p == SX_BENCH_ANDREWS) {
        sx_text_printf(m, "Accuracy: the test set's significant correct digits at t = 0.03 against "
                          "its PSIDE reference (rtol = atol = 1e-14): scd over the 20 targeted "
                          "components (7 angles, 7 rates, 6 multipliers), scd over all 27 "
                          "(accelerations included), mescd (atol = rtol = the tolerance).\n\n"
                          "| model | setting | scd (target 20) | scd (27) | mescd | CPU s | steps "
                          "(rejected) | >= 10 digits |\n|---|---|---|---|---|---|---|---|\n");
    } else {
        sx_text_printf(m,
                       "Accuracy: the A Coruna error (max over the output grid and the "
                       "variables x, y%s of |x - x_ref| / max(|x_ref|, 1e-3)) against the "
                       "reference history (%s).\n\n"
                       "| model | setting | error | at t (s) | energy residual | CPU s | steps "
                       "(rejected) | low 1e-1 | high 1e-3 |\n|---|---|---|---|---|---|---|---|"
                       "---|\n",
                       pr->p == SX_BENCH_A01 ? "" : ", vx, vy",
                       pr->p == SX_BENCH_A01 ? "closed form, Jacobi elliptic functions"
                                             : "the parallelogram's energy integral, quadrature");
    }
    for (int k = 0; k < pr->runs; k++) {
        const run *r = &pr->r[k];
        if (!r->done) {
            sx_text_printf(m, "| linkage | tolerance=%.0e | not done: %s | | | %.3f | | | |\n",
                           r->tolerance, r->error, r->cpu_s);
            continue;
        }
        if (pr->p == SX_BENCH_ANDREWS)
            sx_text_printf(m,
                           "| linkage | tolerance=%.0e | %.2f | %.2f | %.2f | %.4f | %ld (%ld) "
                           "| %s |\n",
                           r->tolerance, r->scd_target, r->scd_all, r->mescd, r->cpu_s, r->steps,
                           r->rejected, r->scd_target >= ANDREWS_DIGITS ? "pass" : "fail");
        else
            sx_text_printf(m,
                           "| linkage | tolerance=%.0e | %.3e | %.4g | %.2e | %.4f | %ld (%ld) "
                           "| %s | %s |\n",
                           r->tolerance, r->err.error, pr->ref.values[r->err.row * pr->ref.columns],
                           r->energy_residual, r->cpu_s, r->steps, r->rejected,
                           acceptance_mark(r->accept, SX_BENCH_LOW),
                           acceptance_mark(r->accept, SX_BENCH_HIGH));
    }
    for (int mo = MODEL_ODE; mo < MODEL_COUNT; mo++)
        if (models[mo])
            sx_text_printf(m, "| %s | | not yet built from linkages | | | | | |%s\n",
                           model_names[mo], pr->p == SX_BENCH_ANDREWS ? "" : " |");
    if (pr->p == SX_BENCH_DOUBLE_FOUR_BAR && pr->runs > 0 && pr->r[pr->runs - 1].done) {
        const run *r = &pr->r[pr->runs - 1];
        const double *ref = pr->ref.values + (pr->ref.rows - 1) * pr->ref.columns;
        sx_text_printf(m,
                       "\nB0 at t = %.4g s, tightest rung: (%.10f, %.10f); reference (%.10f, "
                       "%.10f), difference (%.2e, %.2e). Exudyn's printed "
                       "(0.32845738, 0.94451879) is its generalized-alpha result at h = "
                       "1.25e-4, %.2e from the reference in x (its step-size error; "
                       "docs/benchmarks-problems.md).\n",
                       ref[0], r->b0_end[0], r->b0_end[1], ref[1], ref[2], r->b0_end[0] - ref[1],
                       r->b0_end[1] - ref[2], 0.32845738 - ref[1]);
    }
    md_published(m, pr->p);
    if (pr->plot_made)
        sx_text_printf(m, "\n![work-precision %s](plots/%s.png)\n", b, b);
    else
        sx_text_printf(m, "\nNo plot (gnuplot missing or failed; the data: plots/%s.dat).\n", b);
    char why[2 * SX_ERRLEN];
    if (pr->runs > 0) {
        const int ok = run_holds(pr, &pr->r[pr->runs - 1], why, sizeof why);
        sx_text_printf(m, "\nVerdict (tightest rung, tolerance=%.0e): %s%s%s\n",
                       pr->r[pr->runs - 1].tolerance, ok ? "holds" : "FAILS", ok ? "" : ": ", why);
        *verdict_ok &= ok;
        for (int k = 0; k < pr->runs - 1; k++)
            if (!pr->r[k].done) {
                sx_text_printf(m, "Rung tolerance=%.0e not done: FAILS (%s)\n", pr->r[k].tolerance,
                               pr->r[k].error);
                *verdict_ok = 0;
            }
    }
}

/* Parse the --models list into models[]; 0 with the message printed. */
static int parse_models(const char *list, int *models)
{
    memset(models, 0, MODEL_COUNT * sizeof *models);
    char buf[256];
    if (strlen(list) >= sizeof buf || list[0] == '\0') {
        sx_cli_error("--models: expected a comma-separated list of linkage, ode, simbody, "
                     "mujoco, got '%s'",
                     list);
        return 0;
    }
    strcpy(buf, list);
    char *save = NULL;
    int any = 0;
    for (char *tok = strtok_r(buf, ",", &save); tok; tok = strtok_r(NULL, ",", &save)) {
        int found = -1;
        for (int m = 0; m < MODEL_COUNT; m++)
            if (strcmp(tok, model_names[m]) == 0)
                found = m;
        if (found < 0) {
            sx_cli_error("--models: unknown model '%s' (expected linkage, ode, simbody, mujoco)",
                         tok);
            return 0;
        }
        models[found] = 1;
        any = 1;
    }
    if (!any) {
        sx_cli_error("--models: expected at least one model, got '%s'", list);
        return 0;
    }
    return 1;
}

/* What the command line asks for. */
typedef struct benchmark_args {
    sx_cli_common co;
    int models[MODEL_COUNT];
    int wanted[PROBLEM_COUNT];
    const double *ladder;
    int rungs;
    const char *ladder_name;
    int first_problem; /* argv index of the first problem name */
} benchmark_args;

/* Parse the options and problem names into a; 0 on success, else the exit code. */
static int parse_args(int argc, char **argv, benchmark_args *a)
{
    enum { OPT_MODELS = SX_CLI_OPT_OWN, OPT_LADDER };
    static const struct option longopts[] = {SX_CLI_COMMON_LONGOPTS,
                                             {"models", required_argument, NULL, OPT_MODELS},
                                             {"ladder", required_argument, NULL, OPT_LADDER},
                                             {NULL, 0, NULL, 0}};
    *a = (benchmark_args){.co = {.output = "out/benchmark"},
                          .models = {1, 1, 1, 1},
                          .ladder = ladder_full,
                          .rungs = 4,
                          .ladder_name = "full"};
    int ch;
    optind = 1;
    while ((ch = sx_cli_next_option(argc, argv, SX_CLI_COMMON_SHORTOPTS, longopts, &a->co)) != -1) {
        switch (ch) {
        case OPT_MODELS:
            if (!parse_models(optarg, a->models))
                return 2;
            break;
        case OPT_LADDER:
            if (strcmp(optarg, "quick") == 0) {
                a->ladder = ladder_quick;
                a->rungs = 2;
            } else if (strcmp(optarg, "full") == 0) {
                a->ladder = ladder_full;
                a->rungs = 4;
            } else {
                sx_cli_error("--ladder: expected quick or full, got '%s'", optarg);
                return 2;
            }
            a->ladder_name = optarg;
            break;
        default:
            return sx_cli_usage_exit(ch, benchmark_usage);
        }
    }
    a->first_problem = optind;
    int any = 0;
    for (int k = optind; k < argc; k++) {
        int found = -1;
        for (int p = 0; p < PROBLEM_COUNT; p++)
            if (strcasecmp(argv[k], sx_bench_problem_name((sx_bench_problem)p)) == 0)
                found = p;
        if (found < 0) {
            sx_cli_error("benchmark: unknown problem '%s' (expected andrews, A01, A02, "
                         "double_four_bar)",
                         argv[k]);
            return 2;
        }
        a->wanted[found] = 1;
        any = 1;
    }
    if (!any)
        for (int p = 0; p < PROBLEM_COUNT; p++)
            a->wanted[p] = 1;
    return 0;
}

/* One progress line after a rung. */
static void print_rung(const problem_runs *pr, const run *r)
{
    const char *name = sx_bench_problem_name(pr->p);
    if (!r->done)
        fprintf(stderr, "benchmark: %s linkage tolerance=%.0e: not done: %s\n", name, r->tolerance,
                r->error);
    else if (pr->p == SX_BENCH_ANDREWS)
        fprintf(stderr, "benchmark: %s linkage tolerance=%.0e: scd %.2f, %.3f s\n", name,
                r->tolerance, r->scd_target, r->cpu_s);
    else
        fprintf(stderr, "benchmark: %s linkage tolerance=%.0e: error %.3g, %.3f s\n", name,
                r->tolerance, r->err.error, r->cpu_s);
}

/* Run every wanted problem at every rung into prs (*nprs of them). */
static sx_status run_problems(const benchmark_args *a, problem_runs *prs, int *nprs,
                              const char *results_dir, char *err, size_t errlen)
{
    sx_status st = SX_OK;
    for (int p = 0; p < PROBLEM_COUNT && st == SX_OK; p++) {
        if (!a->wanted[p])
            continue;
        problem_runs *pr = &prs[(*nprs)++];
        pr->p = (sx_bench_problem)p;
        if (pr->p != SX_BENCH_ANDREWS) {
            st = sx_bench_reference_history(pr->p, &pr->ref);
            if (st != SX_OK) {
                snprintf(err, errlen, "%s: the reference history could not be computed",
                         sx_bench_problem_name(pr->p));
                break;
            }
        }
        if (!a->models[MODEL_LINKAGE])
            continue;
        for (int k = 0; k < a->rungs && st == SX_OK; k++) {
            run *r = &pr->r[pr->runs++];
            r->tolerance = a->ladder[k];
            if (!a->co.quiet)
                fprintf(stderr, "benchmark: %s linkage tolerance=%.0e ...\n",
                        sx_bench_problem_name(pr->p), r->tolerance);
            st = run_one(pr, r, results_dir, err, errlen);
            if (st == SX_OK && !a->co.quiet)
                print_rung(pr, r);
        }
        if (st == SX_OK && pr->runs > 0)
            st = write_plot(pr, a->co.output, err, errlen);
    }
    if (st == SX_OK && sx_interrupted())
        st = SX_ERR_INTERRUPTED;
    return st;
}

/* benchmark.csv and benchmark.md (the csv first; the md only when it is written and no
 * interrupt came); *verdict_ok cleared where a problem fails. */
static sx_status write_outputs(const benchmark_args *a, int argc, char **argv,
                               const problem_runs *prs, int nprs, int *verdict_ok, char *err,
                               size_t errlen)
{
    sx_text csv = {0}, md = {0};
    sx_text_printf(&csv, "benchmark,model,setting,quantity,t,value,reference,abs_err,rel_err,"
                         "digits,cpu_s\n");
    sx_text_printf(&md, "# scissor-xval benchmark\n\nGenerated by `scissor-xval benchmark");
    for (int k = a->first_problem; k < argc; k++)
        sx_text_printf(&md, " %s", argv[k]);
    sx_text_printf(&md, " --ladder %s` (models: ", a->ladder_name);
    for (int m = 0, first = 1; m < MODEL_COUNT; m++)
        if (a->models[m]) {
            sx_text_printf(&md, "%s%s", first ? "" : ", ", model_names[m]);
            first = 0;
        }
    sx_text_printf(&md, "). Problems, references and scoring: docs/benchmarks-problems.md. "
                        "CPU s: this process's CPU time for the solver run (this machine). "
                        "Setting: the general IC solver's rk8pd tolerance (absolute and "
                        "relative). The verdict is claimed at the tightest rung only.\n");
    for (int k = 0; k < nprs; k++) {
        write_csv_rows(&csv, &prs[k]);
        write_md_problem(&md, &prs[k], a->models, verdict_ok);
    }
    sx_text_printf(&md, "\nOverall verdict: %s\n", *verdict_ok ? "holds" : "FAILS");
    sx_status st = sx_text_write(&csv, a->co.output, "benchmark.csv", err, errlen);
    if (st == SX_OK && sx_interrupted())
        st = SX_ERR_INTERRUPTED;
    if (st == SX_OK)
        st = sx_text_write(&md, a->co.output, "benchmark.md", err, errlen);
    else
        free(md.s); /* not written: the csv failed or an interrupt came */
    return st;
}

/* The verdict of each problem's tightest rung on stdout. */
static void print_summary(const problem_runs *prs, int nprs, const char *output)
{
    for (int k = 0; k < nprs; k++) {
        const problem_runs *pr = &prs[k];
        char why[2 * SX_ERRLEN];
        if (pr->runs == 0) {
            printf("%s: no model run\n", sx_bench_problem_name(pr->p));
            continue;
        }
        const run *r = &pr->r[pr->runs - 1];
        const int ok = run_holds(pr, r, why, sizeof why);
        printf("%s: linkage at tolerance=%.0e: %s%s%s\n", sx_bench_problem_name(pr->p),
               r->tolerance, ok ? "holds" : "FAILS", ok ? "" : ": ", why);
    }
    printf("written to %s (benchmark.csv, benchmark.md, results/, plots/)\n", output);
}

int sx_cmd_benchmark(int argc, char **argv)
{
    benchmark_args a;
    int code = parse_args(argc, argv, &a);
    if (code == 0)
        code = sx_cli_output_check(&a.co, a.co.output);
    if (code != 0)
        return code;
    char results_dir[1024], err[SX_ERRLEN] = "";
    snprintf(results_dir, sizeof results_dir, "%s/results", a.co.output);
    sx_status st = sx_mkdir_p(results_dir, err, sizeof err);
    if (st != SX_OK) {
        sx_cli_error("%s", err);
        return 1;
    }
    sx_interrupt_install();
    problem_runs prs[PROBLEM_COUNT];
    memset(prs, 0, sizeof prs);
    int nprs = 0, verdict_ok = 1;
    st = run_problems(&a, prs, &nprs, results_dir, err, sizeof err);
    if (st == SX_OK)
        st = write_outputs(&a, argc, argv, prs, nprs, &verdict_ok, err, sizeof err);
    if (st == SX_OK && !a.co.quiet)
        print_summary(prs, nprs, a.co.output);
    for (int k = 0; k < nprs; k++) /* after the summary, which reads them */
        sx_bench_history_free(&prs[k].ref);
    if (st != SX_OK) {
        if (st == SX_ERR_INTERRUPTED && (err[0] == '\0' || !strstr(err, "signal")))
            snprintf(err, sizeof err, "interrupted by signal %d: benchmark.csv and "
                     "benchmark.md not written", sx_interrupted());
        sx_cli_error("benchmark: %s", err);
        if (st == SX_ERR_INTERRUPTED)
            sx_interrupt_reraise(); /* dies of the signal, as every command */
        return sx_status_exit_code(st);
    }
    return verdict_ok ? 0 : 1;
}
