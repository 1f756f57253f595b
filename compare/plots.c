/* plots.c -- gnuplot figures of the study (PNG + SVG) into DIR/plots.
 *
 * compare writes compact data files (plots/figs-analytic.csv, plots/figs-<model>.csv:
 * t, theta, omega, delta and the paper's hinges; force-error.csv) and a gnuplot script
 * plots/plots.gp that is kept (re-run by hand: cd DIR && gnuplot plots/plots.gp), then
 * runs gnuplot on it. A missing gnuplot or a failing run is a warning, never an error:
 * the report is written either way. */
#include "compare.h"

#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

/* The paper's Figs. 5-8 name i11, i12 (= i21), i22, j32 (j21) and j22; in our names
 * i_11, i_12, i_22, j_12 (= the paper's j21), j_32 and j_22 (docs/model.md numbering). */
static const char *const paper_hinges[] = {"i_11", "i_12", "i_22", "j_12", "j_22", "j_32"};
#define PAPER_HINGE_COUNT (sizeof paper_hinges / sizeof paper_hinges[0])

/* Points per curve in the figures: gnuplot's time grows with the points drawn, and
 * 800 per curve is finer than the pixels of the figures. The time histories keep
 * every n-th row (and the stop row); the force error keeps the max of each window. */
#define PLOT_POINTS 800

static int find_point(const sx_topology *topo, const char *name)
{
    for (int p = 0; p < topo->point_count; p++) {
        if (strcmp(topo->points[p].name, name) == 0) {
            return p;
        }
    }
    return -1;
}

static int find_joint(const sx_topology *topo, const char *name)
{
    for (int j = 0; j < topo->joint_count; j++) {
        if (strcmp(topo->joints[j].name, name) == 0) {
            return j;
        }
    }
    return -1;
}

/* Compact data of one run for the figures: t, theta, omega, delta, then for every
 * paper hinge that exists in this chain x, y, vx, vy, ax, ay, fx, fy. */
static sx_status write_fig_data(const sx_result *r, const sx_topology *topo, const char *dir,
                                const char *name, char *err, size_t errlen)
{
    static const char *const suffix[SX_HINGE_FIELDS] = {"x", "y", "vx", "vy", "ax", "ay"};
    sx_text b = {0};
    sx_text_printf(&b, "t,theta,omega,delta");
    for (size_t h = 0; h < PAPER_HINGE_COUNT; h++) {
        if (find_point(topo, paper_hinges[h]) < 0 || find_joint(topo, paper_hinges[h]) < 0) {
            continue;
        }
        for (int f = 0; f < SX_HINGE_FIELDS; f++) {
            sx_text_printf(&b, ",%s_%s", paper_hinges[h], suffix[f]);
        }
        sx_text_printf(&b, ",%s_fx,%s_fy", paper_hinges[h], paper_hinges[h]);
    }
    sx_text_printf(&b, "\n");
    size_t every = (r->rows + PLOT_POINTS - 1) / PLOT_POINTS;
    for (size_t k = 0; k < r->rows; k++) {
        if (k % every != 0 && k != r->rows - 1) {
            continue;
        }
        sx_text_printf(&b, "%.17g,%.17g,%.17g,%.17g", r->t[k], r->theta[k], r->omega[k],
                   r->delta[k]);
        for (size_t h = 0; h < PAPER_HINGE_COUNT; h++) {
            int p = find_point(topo, paper_hinges[h]);
            int j = find_joint(topo, paper_hinges[h]);
            if (p < 0 || j < 0) {
                continue;
            }
            const double *hv = sx_result_hinge(r, k, p);
            const double *fv = sx_result_force(r, k, j);
            for (int f = 0; f < SX_HINGE_FIELDS; f++) {
                sx_text_printf(&b, ",%.17g", hv[f]);
            }
            sx_text_printf(&b, ",%.17g,%.17g", fv[0], fv[1]);
        }
        sx_text_printf(&b, "\n");
    }
    return sx_text_write(&b, dir, name, err, errlen);
}

/* Per-row joint force error |F_model - F_ref| at the finest dt, by the reference theta. */
static sx_status write_force_error(const sx_compare_study *s, const char *dir,
                                   const char *plots, char *err, size_t errlen)
{
    sx_compare_diff_options opt;
    sx_compare_diff_default_options(&opt);
    opt.columns = "theta";
    sx_compare_diff *d = NULL;
    sx_status st = sx_compare_diff_results(s->reference_result, s->finest_result, s->topo, &opt,
                                           &d, err, errlen);
    if (st != SX_OK) {
        return st;
    }
    const sx_topology *topo = s->topo;
    size_t nj = (size_t)topo->joint_count;
    double *row = calloc(nj + 2, sizeof *row);  /* this row: max, rel, joints */
    double *win = calloc(nj + 2, sizeof *win);  /* window maxima */
    sx_text full = {0}, dec = {0};
    if (row == NULL || win == NULL) {
        free(row);
        free(win);
        sx_compare_diff_destroy(d);
        snprintf(err, errlen, "out of memory");
        return SX_ERR_NOMEM;
    }
    sx_text *outs[2] = {&full, &dec};
    for (int o = 0; o < 2; o++) {
        sx_text_printf(outs[o], "t,theta,max_err,max_rel");
        for (size_t j = 0; j < nj; j++) {
            sx_text_printf(outs[o], ",%s_err", topo->joints[j].name);
        }
        sx_text_printf(outs[o], "\n");
    }
    size_t every = (d->matched + PLOT_POINTS - 1) / PLOT_POINTS, in_window = 0;
    for (size_t k = 0; k < d->matched; k++) {
        size_t ia = d->pair_a[k], ib = d->pair_b[k];
        double worst = 0.0, peak = 0.0;
        for (size_t j = 0; j < nj; j++) {
            const double *fa = sx_result_force(s->reference_result, ia, (int)j);
            const double *fb = sx_result_force(s->finest_result, ib, (int)j);
            row[2 + j] = hypot(fb[0] - fa[0], fb[1] - fa[1]);
            worst = fmax(worst, row[2 + j]);
            peak = fmax(peak, hypot(fa[0], fa[1]));
        }
        row[0] = worst;
        row[1] = peak > 0.0 ? worst / peak : 0.0;
        double t = s->reference_result->t[ia], theta = s->reference_result->theta[ia];
        sx_text_printf(&full, "%.17g,%.17g", t, theta);
        for (size_t i = 0; i < nj + 2; i++) {
            sx_text_printf(&full, ",%.17g", row[i]);
            win[i] = in_window ? fmax(win[i], row[i]) : row[i];
        }
        sx_text_printf(&full, "\n");
        in_window++;
        if (in_window == every || k == d->matched - 1) {
            sx_text_printf(&dec, "%.17g,%.17g", t, theta);
            for (size_t i = 0; i < nj + 2; i++) {
                sx_text_printf(&dec, ",%.17g", win[i]);
            }
            sx_text_printf(&dec, "\n");
            in_window = 0;
        }
    }
    free(row);
    free(win);
    sx_compare_diff_destroy(d);
    st = sx_text_write(&full, dir, "force-error.csv", err, errlen);
    if (st == SX_OK) {
        st = sx_text_write(&dec, plots, "force-error.csv", err, errlen);
    } else {
        free(dec.s);
    }
    return st;
}

/* One figure in both formats (each if FORMATS asks for it). body uses the gnuplot
 * variables A (analytic data), M (model data), E (errors.csv), FE (force error). */
static void figure(sx_text *g, const char *name, const char *size, const char *body)
{
    sx_text_printf(g, "if (strstrt(FORMATS, 'png') > 0) {\n"
                  "set terminal pngcairo size %s noenhanced font ',10'\n"
                  "set output 'plots/%s.png'\n%s\nset output\n}\n"
                  "if (strstrt(FORMATS, 'svg') > 0) {\n"
                  "set terminal svg size %s noenhanced dynamic\n"
                  "set output 'plots/%s.svg'\n%s\nset output\n}\n\n",
               size, name, body, size, name, body);
}

static void paper_figure(sx_text *g, const sx_topology *topo, const char *name,
                         const char *title, const char *fx, const char *fy, const char *unit,
                         const char *model_label)
{
    sx_text body = {0};
    sx_text_printf(&body, "set multiplot layout 1,2 title '%s (lines: analytic, dashed: %s)'\n"
                      "set xrange [0:T_STOP]\n",
               title, model_label);
    for (int panel = 0; panel < 2; panel++) {
        const char *field = panel == 0 ? fx : fy;
        sx_text_printf(&body, "set xlabel 't (s)'\nset ylabel '%s (%s)'\nset key left top\n"
                          "plot ",
                   field, unit);
        int first = 1;
        for (size_t h = 0; h < PAPER_HINGE_COUNT; h++) {
            if (find_point(topo, paper_hinges[h]) < 0 || find_joint(topo, paper_hinges[h]) < 0) {
                continue;
            }
            sx_text_printf(&body,
                       "%sA using 't':'%s_%s' with lines lw 1.5 lc %zu title '%s', "
                       "M using 't':'%s_%s' with lines dt 2 lw 1.5 lc %zu notitle",
                       first ? "" : ", ", paper_hinges[h], field, h + 1, paper_hinges[h],
                       paper_hinges[h], field, h + 1);
            first = 0;
        }
        sx_text_printf(&body, "\n");
    }
    sx_text_printf(&body, "unset multiplot\nset autoscale x");
    if (!body.failed && body.s != NULL) {
        figure(g, name, "1400,560", body.s);
    } else {
        g->failed = 1;
    }
    free(body.s);
}

/* Start gnuplot in dir on plots/plots.gp for one format; output to
 * plots/gnuplot-FORMAT.log. Returns the child's pid, or -1. */
static pid_t start_gnuplot(const char *dir, const char *format)
{
    pid_t pid = fork();
    if (pid != 0) {
        return pid;
    }
    if (chdir(dir) != 0) {
        _exit(126);
    }
    char log[64], expr[64];
    snprintf(log, sizeof log, "plots/gnuplot-%s.log", format);
    snprintf(expr, sizeof expr, "FORMATS='%s'", format);
    int fd = open(log, O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd >= 0) {
        dup2(fd, 2);
        dup2(fd, 1);
        close(fd);
    }
    execlp("gnuplot", "gnuplot", "-e", expr, "plots/plots.gp", (char *)NULL);
    _exit(127);
}

/* Exit status of a child, 127 if gnuplot could not be started. */
static int wait_child(pid_t pid)
{
    if (pid < 0) {
        return -1;
    }
    int status = 0;
    while (waitpid(pid, &status, 0) < 0) {
        if (errno != EINTR) {
            return -1;
        }
    }
    if (WIFEXITED(status)) {
        return WEXITSTATUS(status);
    }
    return 128 + (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
}

/* The PNG and SVG figures in two gnuplot processes side by side. */
static int run_gnuplot(const char *dir, char *failed_format, size_t len)
{
    static const char *const formats[2] = {"png", "svg"};
    pid_t pid[2];
    for (int i = 0; i < 2; i++) {
        pid[i] = start_gnuplot(dir, formats[i]);
    }
    int rc = 0;
    for (int i = 0; i < 2; i++) {
        int r = wait_child(pid[i]);
        if (r != 0 && rc == 0) {
            rc = r;
            snprintf(failed_format, len, "%s", formats[i]);
        }
    }
    return rc;
}

sx_status sx_compare_plots_make(const sx_compare_study *s, const char *dir, int *made,
                                char *warning, size_t warnlen)
{
    *made = 0;
    char plots[4096];
    snprintf(plots, sizeof plots, "%s/plots", dir);
    char err[SX_ERRLEN];
    const char *model = s->ladder == SX_COMPARE_LADDER_ODE ? "ode" : "rk4";
    char model_file[64], model_label[96];
    snprintf(model_file, sizeof model_file, "figs-%s.csv", model);
    snprintf(model_label, sizeof model_label, "%s dt = %g s",
             s->ladder == SX_COMPARE_LADDER_ODE ? "ODE" : "RK4",
             s->levels[s->level_count - 1].run.dt);
    sx_status st = write_fig_data(s->reference_result, s->topo, plots, "figs-analytic.csv", err,
                                  sizeof err);
    if (st == SX_OK) {
        st = write_fig_data(s->finest_result, s->topo, plots, model_file, err, sizeof err);
    }
    if (st == SX_OK) {
        st = write_force_error(s, dir, plots, err, sizeof err);
    }
    if (st != SX_OK) {
        snprintf(warning, warnlen, "plots not made: %s", err);
        return SX_OK;
    }
    sx_text g = {0};
    sx_text_printf(&g, "# Figures of scissor-xval compare; run from the study directory:\n"
                   "#   gnuplot plots/plots.gp       (or -e \"FORMATS='png'\" for one format)\n"
                   "if (!exists('FORMATS')) FORMATS = 'png svg'\n"
                   "set datafile separator comma\nset grid\n"
                   "A = 'plots/figs-analytic.csv'\nM = 'plots/%s'\n"
                   "E = 'errors.csv'\nFE = 'plots/force-error.csv'\nT_STOP = %.17g\n\n",
               model_file, fmax(s->reference.t_stop, s->levels[s->level_count - 1].run.t_stop));
    paper_figure(&g, s->topo, "fig5-displacement", "Paper Fig. 5: hinge displacement", "x", "y",
                 "m", model_label);
    paper_figure(&g, s->topo, "fig6-velocity", "Paper Fig. 6: hinge velocity", "vx", "vy",
                 "m/s", model_label);
    paper_figure(&g, s->topo, "fig7-acceleration", "Paper Fig. 7: hinge acceleration", "ax",
                 "ay", "m/s^2", model_label);
    paper_figure(&g, s->topo, "fig8-force", "Paper Fig. 8: constraint force (on the first member)",
                 "fx", "fy", "N", model_label);
    {
        sx_text body = {0};
        sx_text_printf(&body,
                   "set multiplot layout 1,3 title 'theta, omega, delta (lines: analytic, "
                   "dashed: %s)'\nset xlabel 't (s)'\nunset key\nset xrange [0:T_STOP]\n",
                   model_label);
        static const char *const q[3][2] = {
            {"theta", "rad"}, {"omega", "rad/s"}, {"delta", "rad/s^2"}};
        for (int i = 0; i < 3; i++) {
            sx_text_printf(&body,
                       "set ylabel '%s (%s)'\nplot A using 't':'%s' with lines lw 1.5 lc 1, "
                       "M using 't':'%s' with lines dt 2 lw 1.5 lc 2\n",
                       q[i][0], q[i][1], q[i][0], q[i][0]);
        }
        sx_text_printf(&body, "unset multiplot\nset autoscale x\nset key");
        if (body.s != NULL && !body.failed) {
            figure(&g, "trajectory", "1500,480", body.s);
        } else {
            g.failed = 1;
        }
        free(body.s);
    }
    {
        /* error vs dt, log-log, reference slopes 1 and 2 through the coarsest theta and
         * force errors */
        const sx_compare_level *c0 = &s->levels[0];
        double dt0 = c0->run.dt;
        double e_theta = c0->err_grid[SX_COMPARE_Q_THETA].max_abs;
        double e_force = c0->err_grid[SX_COMPARE_Q_FORCE].max_abs;
        sx_text body = {0};
        sx_text_printf(&body,
                   "set logscale xy\nset format x '%%.0e'\nset format y '%%.0e'\n"
                   "set xrange [%.17g:%.17g]\n"
                   "set xlabel 'dt (s)'\nset ylabel 'max abs error (unit of each quantity)'\n"
                   "set key outside right\nset title 'Error vs dt (%s vs analytic), max over the sample grid'\n"
                   "plot E using 'dt':'theta_grid_max_abs' with linespoints lw 1.5 title 'theta (rad)', "
                   "E using 'dt':'omega_grid_max_abs' with linespoints lw 1.5 title 'omega (rad/s)', "
                   "E using 'dt':'delta_grid_max_abs' with linespoints lw 1.5 title 'delta (rad/s^2)', "
                   "E using 'dt':'position_grid_max_abs' with linespoints lw 1.5 title 'hinge position (m)', "
                   "E using 'dt':'velocity_grid_max_abs' with linespoints lw 1.5 title 'hinge velocity (m/s)', "
                   "E using 'dt':'acceleration_grid_max_abs' with linespoints lw 1.5 title 'hinge accel. (m/s^2)', "
                   "E using 'dt':'force_grid_max_abs' with linespoints lw 1.5 title 'joint force (N)', "
                   "E using 'dt':'force_max_abs' with linespoints dt 2 lw 1 title 'joint force, stop rows incl. (N)', "
                   "%.17g*(x/%.17g)**2 with lines dt 3 lc rgb 'black' title 'slope 2 (x3 offset)', "
                   "%.17g*(x/%.17g)**1 with lines dt 4 lc rgb 'gray40' title 'slope 1 (x3 offset)'",
                   0.7 * s->levels[s->level_count - 1].run.dt, 1.4 * dt0,
                   s->ladder == SX_COMPARE_LADDER_ODE ? "ODE" : "RK4",
                   3.0 * (e_theta > 0.0 ? e_theta : 1e-12), dt0,
                   3.0 * (e_force > 0.0 ? e_force : 1e-12), dt0);
        if (s->ladder == SX_COMPARE_LADDER_RK4) {
            sx_text_printf(&body, ", %.17g*(x/%.17g)**4 with lines dt 5 lc rgb 'gray60' title 'slope 4'",
                       e_theta > 0.0 ? e_theta : 1e-12, dt0);
        }
        sx_text_printf(&body, "\nunset logscale\nset autoscale x\nset format x '%%g'\n"
                          "set format y '%%g'\nunset title");
        if (body.s != NULL && !body.failed) {
            figure(&g, "convergence", "1100,650", body.s);
        } else {
            g.failed = 1;
        }
        free(body.s);
    }
    {
        sx_text body = {0};
        sx_text_printf(&body,
                   "set logscale y\nset format y '%%.0e'\nset xlabel 'theta (rad)'\n"
                   "set ylabel '|F_model - F_ref| (N)'\nset key outside right\n"
                   "set title 'Joint force error vs theta at dt = %g s (theta decreases "
                   "as the chain deploys)'\nplot FE using 'theta':'max_err' with lines lw 2 "
                   "lc rgb 'black' title 'worst joint'",
                   s->levels[s->level_count - 1].run.dt);
        for (int j = 0; j < s->topo->joint_count; j++) {
            sx_text_printf(&body, ", FE using 'theta':'%s_err' with lines lw 1 title '%s'",
                       s->topo->joints[j].name, s->topo->joints[j].name);
        }
        sx_text_printf(&body, "\nunset logscale\nset format y '%%g'\nunset title");
        if (body.s != NULL && !body.failed) {
            figure(&g, "force-error-theta", "1100,650", body.s);
        } else {
            g.failed = 1;
        }
        free(body.s);
    }
    st = sx_text_write(&g, plots, "plots.gp", err, sizeof err);
    if (st != SX_OK) {
        snprintf(warning, warnlen, "plots not made: %s", err);
        return SX_OK;
    }
    char failed_format[8] = "";
    int rc = run_gnuplot(dir, failed_format, sizeof failed_format);
    if (rc == 127) {
        snprintf(warning, warnlen,
                 "plots not made: gnuplot not found (install gnuplot; the script is kept in "
                 "%s/plots/plots.gp)",
                 dir);
    } else if (rc != 0) {
        snprintf(warning, warnlen,
                 "plots not made: gnuplot exited with status %d (see %s/plots/gnuplot-%s.log)",
                 rc, dir, failed_format);
    } else {
        *made = 1;
    }
    return SX_OK;
}
