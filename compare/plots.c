/* plots.c -- gnuplot figures of the study (PNG + SVG) into DIR/plots.
 *
 * compare writes compact data files (plots/figs-analytic.csv, plots/figs-<model>-marks.csv
 * (the rows drawn as markers): t, theta, omega, delta and the paper's hinges;
 * figs-error.csv: model minus analytic of the same; force-error.csv) and a gnuplot script
 * plots/plots.gp that is kept (re-run by hand: cd DIR && gnuplot plots/plots.gp), then
 * runs gnuplot on it. A missing gnuplot or a failing run is a warning, never an error:
 * the report is written either way. */
#include "compare_report.h"
#include "compare_diff.h"
#include "study_internal.h"

#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <poll.h>
#include <signal.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

/* The paper's Figs. 5-8 name i11, i12 (= i21), i22, j32 (j21) and j22; in our names
 * i_11, i_12, i_22, j_12 (= the paper's j21), j_32 and j_22 (docs/model.md numbering). */
/* The reference in the figures' keys and titles: the closed form's "analytic", or the
 * general IC solver's on units of their own (sx_compare_reference_name); set by
 * sx_compare_plots_make. */
static const char *ref_word = "analytic", *ref_long = "analytic (IC)";

static const char *const paper_hinges[] = {"i_11", "i_12", "i_22", "j_12", "j_22", "j_32"};
#define PAPER_HINGE_COUNT (sizeof paper_hinges / sizeof paper_hinges[0])
/* Fig. 8 covers every joint group: beside the paper's hinges (the top i_t2, the bottom
 * j_t2, the slider's i_11) the ground pin j_11 and the first pivots k_1..k_3, the
 * joints with the largest forces (the data files carry their fx, fy after the hinges). */
static const char *const force_extra[] = {"j_11", "k_1", "k_2", "k_3"};
#define FORCE_EXTRA_COUNT (sizeof force_extra / sizeof force_extra[0])
/* Point types of the models' markers: the primary engine's circles, then squares,
 * triangles, diamonds, inverted triangles (one per engine, keyed). */
static const int model_points[] = {6, 4, 8, 12, 10, 14, 2, 1, 3};
static const char *const model_point_names[] = {"circles", "squares", "triangles", "diamonds",
                                                "inverted triangles", "pentagons", "crosses",
                                                "pluses", "stars"};
#define MODEL_POINT_COUNT (sizeof model_points / sizeof model_points[0])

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

/* Line styles: distinct colours (none black: black is kept for the envelope and the
 * reference slopes) times dash types, PLOT_STYLES distinct lines in one plot. */
static const char *const palette[] = {"#1f77b4", "#d62728", "#2ca02c", "#ff7f0e",
                                      "#9467bd", "#8c564b", "#e377c2", "#17becf",
                                      "#7f7f7f", "#bcbd22", "#ff9896", "#aec7e8"};
#define PALETTE_COUNT (sizeof palette / sizeof palette[0])
#define DASH_COUNT 5
#define PLOT_STYLES (PALETTE_COUNT * DASH_COUNT)

/* "lc rgb '#...' dt N" of line style k < PLOT_STYLES. */
static void line_style(sx_text *b, size_t k)
{
    sx_text_printf(b, "lc rgb '%s' dt %zu", palette[k % PALETTE_COUNT],
                   1 + (k / PALETTE_COUNT) % DASH_COUNT);
}

/* The paper hinges that exist in this chain (point and joint), their count. */
static size_t paper_hinges_present(const sx_topology *topo, int *point, int *joint)
{
    size_t n = 0;
    for (size_t h = 0; h < PAPER_HINGE_COUNT; h++) {
        int p = find_point(topo, paper_hinges[h]), j = find_joint(topo, paper_hinges[h]);
        point[h] = p;
        joint[h] = j;
        n += p >= 0 && j >= 0;
    }
    return n;
}

/* The joints of force_extra in this chain (-1: absent). */
static void force_extra_present(const sx_topology *topo, int *extra)
{
    for (size_t e = 0; e < FORCE_EXTRA_COUNT; e++) {
        extra[e] = find_joint(topo, force_extra[e]);
    }
}

/* The figures' values of row k of r: theta, omega, delta, then x, y, vx, vy, ax, ay,
 * fx, fy of every paper hinge present, then fx, fy of every force_extra joint present
 * (extra NULL: none); returns the count. */
static size_t fig_values(const sx_result *r, size_t k, const int *point, const int *joint,
                         const int *extra, double *v)
{
    size_t n = 0;
    v[n++] = r->theta[k];
    v[n++] = r->omega[k];
    v[n++] = r->delta[k];
    for (size_t h = 0; h < PAPER_HINGE_COUNT; h++) {
        if (point[h] < 0 || joint[h] < 0) {
            continue;
        }
        const double *hv = sx_result_hinge(r, k, point[h]);
        const double *fv = sx_result_force(r, k, joint[h]);
        for (int f = 0; f < SX_HINGE_FIELDS; f++) {
            v[n++] = hv[f];
        }
        v[n++] = fv[0];
        v[n++] = fv[1];
    }
    for (size_t e = 0; extra != NULL && e < FORCE_EXTRA_COUNT; e++) {
        if (extra[e] >= 0) {
            const double *fv = sx_result_force(r, k, extra[e]);
            v[n++] = fv[0];
            v[n++] = fv[1];
        }
    }
    return n;
}

/* Header of the figures' columns after t (and theta): prefix "" or "d_". */
static void fig_header(sx_text *b, const int *point, const int *joint, const int *extra,
                       const char *prefix)
{
    sx_text_printf(b, ",%stheta,%somega,%sdelta", prefix, prefix, prefix);
    for (size_t h = 0; h < PAPER_HINGE_COUNT; h++) {
        if (point[h] < 0 || joint[h] < 0) {
            continue;
        }
        for (int f = 0; f < SX_HINGE_FIELDS; f++) {
            sx_text_printf(b, ",%s%s_%s", prefix, paper_hinges[h], sx_hinge_field_names[f]);
        }
        for (int f = SX_FORCE_FX; f <= SX_FORCE_FY; f++) {
            sx_text_printf(b, ",%s%s_%s", prefix, paper_hinges[h], sx_force_field_names[f]);
        }
    }
    for (size_t e = 0; e < FORCE_EXTRA_COUNT; e++) {
        for (int f = SX_FORCE_FX; extra[e] >= 0 && f <= SX_FORCE_FY; f++) {
            sx_text_printf(b, ",%s%s_%s", prefix, force_extra[e], sx_force_field_names[f]);
        }
    }
    sx_text_printf(b, "\n");
}

enum { FIG_VALUES = 3 + PAPER_HINGE_COUNT * (SX_HINGE_FIELDS + 2) + FORCE_EXTRA_COUNT * 2 };

/* Markers of the model's curves: a row is marked when t and theta together have
 * moved on by 1/PLOT_MARKS of their ranges since the last mark (|dt|/T + |dtheta|/range),
 * so that the marks are spread both over t and over theta (the end of the run, a few
 * ms, spans most of theta). */
#define PLOT_MARKS 40

/* Compact data of one run for the figures: t, theta, omega, delta, then for every
 * paper hinge that exists in this chain x, y, vx, vy, ax, ay, fx, fy; every n-th row
 * (marks = 0) or the marked rows (marks = 1). */
static sx_status write_fig_data(const sx_result *r, const sx_topology *topo, const char *dir,
                                const char *name, int marks, char *err, size_t errlen)
{
    int point[PAPER_HINGE_COUNT], joint[PAPER_HINGE_COUNT], extra[FORCE_EXTRA_COUNT];
    paper_hinges_present(topo, point, joint);
    force_extra_present(topo, extra);
    sx_text b = {0};
    sx_text_printf(&b, "t");
    fig_header(&b, point, joint, extra, "");
    size_t every = (r->rows + PLOT_POINTS - 1) / PLOT_POINTS;
    double t_span = fabs(r->t[r->rows - 1] - r->t[0]);
    double th_span = fabs(r->theta[r->rows - 1] - r->theta[0]);
    double v[FIG_VALUES], t_mark = 0.0, th_mark = 0.0;
    for (size_t k = 0; k < r->rows; k++) {
        if (marks) {
            double moved = (t_span > 0.0 ? fabs(r->t[k] - t_mark) / t_span : 0.0) +
                           (th_span > 0.0 ? fabs(r->theta[k] - th_mark) / th_span : 0.0);
            if (k != 0 && k != r->rows - 1 && moved < 1.0 / PLOT_MARKS) {
                continue;
            }
            t_mark = r->t[k];
            th_mark = r->theta[k];
        } else if (k % every != 0 && k != r->rows - 1) {
            continue;
        }
        size_t n = fig_values(r, k, point, joint, extra, v);
        sx_text_printf(&b, "%.17g", r->t[k]);
        for (size_t i = 0; i < n; i++) {
            sx_text_printf(&b, ",%.17g", v[i]);
        }
        sx_text_printf(&b, "\n");
    }
    return sx_text_write(&b, dir, name, err, errlen);
}

/* The error panels' data: on the rows matched by the diff, model minus reference of
 * every figure value, as d_<column>, against the reference t and theta. Each of the
 * PLOT_POINTS windows keeps, per column, the signed error of largest magnitude. */
static sx_status write_fig_errors(const sx_compare_study *s, const sx_compare_diff *d,
                                  const char *dir, char *err, size_t errlen)
{
    int point[PAPER_HINGE_COUNT], joint[PAPER_HINGE_COUNT], extra[FORCE_EXTRA_COUNT];
    paper_hinges_present(s->topo, point, joint);
    force_extra_present(s->topo, extra);
    sx_text b = {0};
    sx_text_printf(&b, "t,theta");
    fig_header(&b, point, joint, extra, "d_");
    size_t every = (d->matched + PLOT_POINTS - 1) / PLOT_POINTS, in_window = 0, n = 0;
    double va[FIG_VALUES], vb[FIG_VALUES], win[FIG_VALUES];
    for (size_t k = 0; k < d->matched; k++) {
        size_t ia = d->pair_a[k];
        n = fig_values(s->reference_result, ia, point, joint, extra, va);
        fig_values(s->finest_result, d->pair_b[k], point, joint, extra, vb);
        for (size_t i = 0; i < n; i++) {
            double e = vb[i] - va[i];
            win[i] = in_window == 0 || fabs(e) > fabs(win[i]) ? e : win[i];
        }
        if (++in_window == every || k == d->matched - 1) {
            sx_text_printf(&b, "%.17g,%.17g", s->reference_result->t[ia],
                           s->reference_result->theta[ia]);
            for (size_t i = 0; i < n; i++) {
                sx_text_printf(&b, ",%.17g", win[i]);
            }
            sx_text_printf(&b, "\n");
            in_window = 0;
        }
    }
    return sx_text_write(&b, dir, "figs-error.csv", err, errlen);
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
    if (st == SX_OK) {
        st = write_fig_errors(s, d, plots, err, errlen);
    }
    if (st != SX_OK) {
        sx_compare_diff_destroy(d);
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

/* The figures' bodies (each drawn in both formats by sx_compare_gnuplot_figure) use the
 * gnuplot variables A (analytic data), M (model data), D (model minus analytic), E
 * (errors.csv), FE (force error), T_STOP, THETA_FROM, THETA_TO (theta at the start and
 * the end of the run: the range of the data). */

/* A model drawn as markers in the figures: its gnuplot variable (its data file), its
 * label and its marker. */
typedef struct fig_model {
    char var[8];       /* "M" (the primary engine), "M1", "M2", ... */
    char file[64];     /* figs-<engine>-marks.csv */
    char label[96];    /* "ODE dt = 3.125e-05 s", "Simbody rkm acc 1e-12" */
    char title[32];    /* in the keys: "ODE", "Simbody" */
    const sx_result *run;
} fig_model;

/* Key entries that name the line styles: the reference as a line, each model by its
 * marker (NaN: drawn in the key only). */
static void style_key(sx_text *b, const fig_model *models, size_t count)
{
    sx_text_printf(b, ", NaN with lines lw 1.5 lc rgb 'black' dt 1 title '%s: lines'", ref_long);
    for (size_t m = 0; m < count; m++) {
        sx_text_printf(b, ", NaN with points pt %d ps 0.7 lc rgb 'black' title '%s: %s'",
                       model_points[m % MODEL_POINT_COUNT], models[m].title,
                       model_point_names[m % MODEL_POINT_COUNT]);
    }
}

/* The paper's figure for the two components fx, fy: one column each; rows: both
 * models vs t, both vs theta (the end of the run, where everything happens, spread
 * out), model minus analytic vs theta. Hinges by colour, models by line style. */
/* "set yrange" for the values of field f (0..5 hinge x..ay, 6 fx, 7 fy) of the paper
 * hinges in both runs: autoscaled, unless they are constant to rounding (a span below
 * 1e-9 of their magnitude: gnuplot would spread the last bits over the axis with
 * every tick labelled alike), then centred on the value. */
static void value_range(sx_text *b, const sx_compare_study *s, const int *point,
                        const int *joint, int f)
{
    double lo = INFINITY, hi = -INFINITY;
    int extra[FORCE_EXTRA_COUNT];
    force_extra_present(s->topo, extra);
    size_t hinges = 0, extras = 0;
    for (size_t h = 0; h < PAPER_HINGE_COUNT; h++) {
        hinges += point[h] >= 0 && joint[h] >= 0;
    }
    for (size_t e = 0; e < FORCE_EXTRA_COUNT; e++) {
        extras += extra[e] >= 0;
    }
    const size_t n_hinges = 3 + hinges * (SX_HINGE_FIELDS + 2);
    const sx_result *runs[SX_COMPARE_MAX_ENGINES + 2] = {s->reference_result, s->finest_result};
    size_t nr = 2;
    for (size_t e = 1; e < s->engine_count; e++) {
        if (s->engine_results[e] != NULL) {
            runs[nr++] = s->engine_results[e];
        }
    }
    double v[FIG_VALUES];
    for (size_t r = 0; r < nr; r++) {
        for (size_t k = 0; k < runs[r]->rows; k++) {
            fig_values(runs[r], k, point, joint, extra, v);
            for (size_t i = 3 + (size_t)f; i < n_hinges; i += SX_HINGE_FIELDS + 2) {
                lo = fmin(lo, v[i]);
                hi = fmax(hi, v[i]);
            }
            for (size_t e = 0; f >= SX_HINGE_FIELDS && e < extras; e++) {
                double x = v[n_hinges + 2 * e + (size_t)(f - SX_HINGE_FIELDS)];
                lo = fmin(lo, x);
                hi = fmax(hi, x);
            }
        }
    }
    double mag = fmax(fabs(lo), fabs(hi));
    if (isfinite(mag) && hi - lo <= 1e-9 * mag) {
        double half = mag > 0.0 ? 0.1 * mag : 1.0;
        sx_text_printf(b, "set yrange [%.17g:%.17g]\n", 0.5 * (lo + hi) - half,
                       0.5 * (lo + hi) + half);
    } else {
        sx_text_printf(b, "set autoscale y\n");
    }
}

/* Name of a hinge's field i in fig_values' order: the hinge fields, then fx, fy. */
static const char *fig_field_name(int i)
{
    return i < SX_HINGE_FIELDS ? sx_hinge_field_names[i]
                               : sx_force_field_names[i - SX_HINGE_FIELDS];
}

static void paper_figure(sx_text *g, const sx_compare_study *s, const char *name,
                         const char *title, int fx_index, const char *unit,
                         const fig_model *models, size_t nmodels)
{
    int point[PAPER_HINGE_COUNT], joint[PAPER_HINGE_COUNT], extra[FORCE_EXTRA_COUNT];
    paper_hinges_present(s->topo, point, joint);
    force_extra_present(s->topo, extra);
    const int force = fx_index >= SX_HINGE_FIELDS;
    const char *fx = fig_field_name(fx_index), *fy = fig_field_name(fx_index + 1);
    /* the curves: the paper's hinges, and for the force the extra joints */
    const char *names[PAPER_HINGE_COUNT + FORCE_EXTRA_COUNT];
    size_t count = 0;
    for (size_t h = 0; h < PAPER_HINGE_COUNT; h++) {
        if (point[h] >= 0 && joint[h] >= 0) {
            names[count++] = paper_hinges[h];
        }
    }
    for (size_t e = 0; force && e < FORCE_EXTRA_COUNT; e++) {
        if (extra[e] >= 0) {
            names[count++] = force_extra[e];
        }
    }
    sx_text body = {0};
    /* the title's second, empty line leaves room for the keys above the top row */
    sx_text_printf(&body, "set multiplot layout 3,2 title \"%s; colours: %s; bottom row: "
                          "%s - %s\\n%s (lines), ", title,
                   force ? "joints (top, bottom hinges, ends i_11 j_11, pivots)" : "hinges",
                   models[0].label, ref_word, ref_word);
    for (size_t m = 0; m < nmodels; m++) {
        sx_text_printf(&body, "%s%s (%s)", m == 0 ? "" : ", ", models[m].label,
                       model_point_names[m % MODEL_POINT_COUNT]);
    }
    sx_text_printf(&body, "\\n\"\n");
    static const char *const rows[3][3] = {
        {"'t'", "set xrange [0:T_STOP]\nset xlabel 't (s)'", "A"},
        {"'theta'", "set xrange [THETA_FROM:THETA_TO]\nset xlabel 'theta (rad), the chain "
                    "deploying left to right'", "A"},
        {"'theta'", "set xrange [THETA_FROM:THETA_TO]\nset xlabel 'theta (rad), the chain "
                    "deploying left to right'", "D"},
    };
    for (int row = 0; row < 3; row++) {
        for (int panel = 0; panel < 2; panel++) {
            const char *field = panel == 0 ? fx : fy;
            sx_text_printf(&body, "%s\n", rows[row][1]);
            if (row < 2) {
                sx_text_printf(&body, "set ylabel '%s (%s)'\n", field, unit);
                value_range(&body, s, point, joint, fx_index + panel);
            } else {
                sx_text_printf(&body, "set ylabel '%s: %s - %s (%s)'\nset autoscale y\n",
                               field, models[0].label, ref_word, unit);
            }
            sx_text_printf(&body, row == 0 ? "set key outside top center horizontal font ',9'\n"
                                           : "unset key\n");
            sx_text_printf(&body, "plot ");
            for (size_t k = 0; k < count; k++) {
                const char *hn = names[k];
                if (row < 2) {
                    sx_text_printf(&body, "%sA using %s:'%s_%s' with lines lw 1.5 ",
                                   k ? ", " : "", rows[row][0], hn, field);
                    line_style(&body, k);
                    sx_text_printf(&body, " title '%s'", hn);
                    for (size_t m = 0; m < nmodels; m++) {
                        sx_text_printf(&body, ", %s using %s:'%s_%s' with points pt %d ps 0.7 "
                                              "lc rgb '%s' notitle",
                                       models[m].var, rows[row][0], hn, field,
                                       model_points[m % MODEL_POINT_COUNT],
                                       palette[k % PALETTE_COUNT]);
                    }
                } else {
                    sx_text_printf(&body, "%sD using 'theta':'d_%s_%s' with lines lw 1.2 ",
                                   k ? ", " : "", hn, field);
                    line_style(&body, k);
                    sx_text_printf(&body, " title '%s'", hn);
                }
            }
            if (row == 0) {
                style_key(&body, models, nmodels);
            }
            sx_text_printf(&body, "\n");
        }
    }
    sx_text_printf(&body, "unset multiplot\nset autoscale xy\nset key default");
    if (!body.failed && body.s != NULL) {
        sx_compare_gnuplot_figure(g, name, "1400,1250", body.s);
    } else {
        g->failed = 1;
    }
    free(body.s);
}

/* Work-precision: plots/work-precision.dat, one block per engine and variant (gnuplot
 * `index`), rows in the ladder's order: wall_s theta_err force_rel_err; and the figure's body
 * (two panels: worst hinge-force error / peak and theta error against wall time,
 * log-log). Returns the block count (0: no run with a wall time). */
static size_t work_precision(const sx_compare_study *s, const char *plots, sx_text *body,
                             char *err, size_t errlen, sx_status *st)
{
    sx_text d = {0};
    char titles[SX_COMPARE_MAX_ENGINES * SX_COMPARE_MAX_LEVELS + 1][64];
    size_t blocks = 0;
    int positive[2] = {0, 0}; /* a panel with an error above 0 (else no log axis for it) */
    sx_text_printf(&d, "# wall_s theta_err force_rel_err (one block per engine and variant)\n");
    for (size_t e = 0; e < s->engine_count; e++) {
        const sx_compare_engine_runs *er = &s->engines[e];
        for (size_t k = 0; k < er->count; k++) {
            int first = 1; /* variant k's block starts at its first rung */
            for (size_t i = 0; i < k; i++) {
                first = first && strcmp(er->rungs[i].variant, er->rungs[k].variant) != 0;
            }
            if (!first) {
                continue;
            }
            size_t idx[SX_COMPARE_MAX_LEVELS], n = 0; /* the ladder's order of settings */
            for (size_t i = k; i < er->count; i++) {
                if (strcmp(er->rungs[i].variant, er->rungs[k].variant) == 0 &&
                    isfinite(er->levels[i].run.wall_time_s)) {
                    idx[n++] = i;
                }
            }
            if (n == 0) {
                continue;
            }
            sx_text_printf(&d, "%s# %s %s\n", blocks ? "\n\n" : "", er->name, er->rungs[k].variant);
            for (size_t i = 0; i < n; i++) {
                const sx_compare_level *lv = &er->levels[idx[i]];
                positive[0] |= lv->err[SX_COMPARE_Q_FORCE].rel > 0.0;
                positive[1] |= lv->err[SX_COMPARE_Q_THETA].max_abs > 0.0;
                sx_text_printf(&d, "%.17g %.17g %.17g\n", lv->run.wall_time_s,
                               lv->err[SX_COMPARE_Q_THETA].max_abs,
                               lv->err[SX_COMPARE_Q_FORCE].rel);
            }
            if (er->external || strcmp(er->rungs[k].variant, er->main_variant) == 0) {
                snprintf(titles[blocks], sizeof titles[0], "%s%s", er->title,
                         er->external ? " (external)" : "");
            } else {
                snprintf(titles[blocks], sizeof titles[0], "%s %s", er->title,
                         er->rungs[k].variant);
            }
            if (!er->external && strcmp(er->rungs[k].variant, er->main_variant) == 0 &&
                strcmp(er->name, "ode") != 0 && strcmp(er->name, "rk4") != 0) {
                size_t n0 = strlen(titles[blocks]); /* "Simbody rkm": the integrator too */
                snprintf(titles[blocks] + n0, sizeof titles[0] - n0, " %s", er->main_variant);
            }
            blocks++;
        }
    }
    *st = sx_text_write(&d, plots, "work-precision.dat", err, errlen);
    if (*st != SX_OK || blocks == 0) {
        return 0;
    }
    /* filled and open markers, the palette's colours */
    static const int markers[] = {7, 5, 9, 11, 13, 6, 4, 8, 10, 12};
    const size_t nm = sizeof markers / sizeof markers[0];
    sx_text_printf(body, "set multiplot layout 1,2 title 'Work-precision: error against the "
                         "%s reference vs wall time (%s)'\n"
                         "set logscale xy\nset format x '%%.0e'\nset format y '%%.0e'\n"
                         "set xlabel 'wall time of the run (s)'\nset key below maxrows 3\n"
                         "set bmargin 9\n"
                         "WP = 'plots/work-precision.dat'\nset datafile separator whitespace\n",
                   ref_word, s->mech.path);
    for (int panel = 0; panel < 2; panel++) {
        if (!positive[panel]) { /* every run the reference's own method: errors 0 */
            sx_text_printf(body, "unset logscale y\nset format y '%%g'\nset yrange [-1:1]\n");
        }
        sx_text_printf(body, "set ylabel '%s'\nplot ",
                       panel == 0 ? "worst hinge-force error / its peak"
                                  : "max theta error (rad)");
        for (size_t k = 0; k < blocks; k++) {
            sx_text_printf(body, "%sWP index %zu using 1:%d with linespoints lw 2 pt %d ps 1.6 "
                                 "lc rgb '%s' title '%s'",
                           k ? ", " : "", k, panel == 0 ? 3 : 2, markers[k % nm],
                           palette[k % PALETTE_COUNT], titles[k]);
        }
        if (panel == 1) {
            sx_text_printf(body, ", %g with lines lc rgb 'black' dt 2 title 'wrong motion above "
                                 "%g rad'", SX_COMPARE_WRONG_MOTION_RAD,
                           SX_COMPARE_WRONG_MOTION_RAD);
        }
        sx_text_printf(body, "\n");
    }
    sx_text_printf(body, "unset multiplot\nset datafile separator comma\nunset logscale\n"
                         "set format x '%%g'\nset format y '%%g'\nset key default\nset bmargin%s",
                   positive[0] && positive[1] ? "" : "\nset autoscale y");
    return blocks;
}

/* The PNG and SVG figures in two gnuplot processes side by side. */
static int run_gnuplot(const char *dir, char *failed_format, size_t len)
{
    static const char *const formats[2] = {"png", "svg"};
    pid_t pid[2];
    for (int i = 0; i < 2; i++) {
        pid[i] = sx_compare_gnuplot_start(dir, "FORMATS", formats[i], "plots/plots.gp", "plots");
    }
    int rc = 0;
    for (int i = 0; i < 2; i++) {
        int r = sx_compare_gnuplot_wait(pid[i]);
        if (r != 0 && rc == 0) {
            rc = r;
            snprintf(failed_format, len, "%s", formats[i]);
        }
    }
    return rc;
}

/* Every engine that ran, for the figures: the primary (its finest run), then the
 * others' finest; returns how many (into models). */
static size_t figure_models(const sx_compare_study *s, fig_model *models)
{
    size_t nmodels = 0;
    for (size_t e = 0; e < s->engine_count; e++) {
        const sx_compare_engine_runs *er = &s->engines[e];
        const sx_result *run = e == 0 ? s->finest_result : s->engine_results[e];
        if (run == NULL || run->rows == 0) {
            continue;
        }
        fig_model *fm = &models[nmodels];
        fm->run = run;
        snprintf(fm->title, sizeof fm->title, "%s",
                 strcmp(er->name, "rk4") == 0 ? "RK4" : er->title);
        snprintf(fm->var, sizeof fm->var, nmodels == 0 ? "M" : "M%zu", nmodels);
        snprintf(fm->file, sizeof fm->file, "figs-%s-marks.csv", er->name);
        if (e == 0 && !er->fixed_step) { /* an accuracy ladder: its finest setting */
            snprintf(fm->label, sizeof fm->label, "%s acc %g", s->primary_title,
                     er->rungs[er->finest].setting);
        } else if (e == 0) {
            snprintf(fm->label, sizeof fm->label, "%s dt = %g s",
                     strcmp(s->primary, "rk4") == 0 ? "RK4" : s->primary_title,
                     s->levels[s->level_count - 1].run.dt);
        } else {
            const sx_compare_rung *r = &er->rungs[er->finest];
            snprintf(fm->label, sizeof fm->label, er->fixed_step ? "%s %s dt = %g s" : "%s %s acc %g",
                     er->title, r->variant, r->setting);
        }
        nmodels++;
    }
    return nmodels;
}

/* The theta range of the data, oriented from the start of the run to its end. */
static void theta_span(const sx_compare_study *s, double *theta_from, double *theta_to)
{
    double lo = INFINITY, hi = -INFINITY;
    const sx_result *runs[2] = {s->reference_result, s->finest_result};
    for (int r = 0; r < 2; r++) {
        for (size_t k = 0; k < runs[r]->rows; k++) {
            lo = fmin(lo, runs[r]->theta[k]);
            hi = fmax(hi, runs[r]->theta[k]);
        }
    }
    const sx_result *ref = s->reference_result;
    int falling = ref->theta[ref->rows - 1] < ref->theta[0];
    *theta_from = falling ? hi : lo;
    *theta_to = falling ? lo : hi;
}

/* theta, omega, delta vs t, and model minus analytic vs theta below each. */
static void figure_trajectory(sx_text *g, const fig_model *models, size_t nmodels,
                              const char *model_label)
{
    sx_text body = {0};
    sx_text_printf(&body, "set multiplot layout 2,3 title 'theta, omega, delta: %s "
                          "(line) and every engine (markers); bottom row: %s - %s'\n"
                          "set xlabel 't (s)'\nset xrange [0:T_STOP]\n", ref_word, model_label,
                   ref_word);
    static const char *const q[3][2] = {
        {"theta", "rad"}, {"omega", "rad/s"}, {"delta", "rad/s^2"}};
    for (int i = 0; i < 3; i++) {
        sx_text_printf(&body, "set ylabel '%s (%s)'\nset key left bottom opaque box\n"
                              "plot A using 't':'%s' with lines lw 1.5 ",
                       q[i][0], q[i][1], q[i][0]);
        line_style(&body, 0);
        sx_text_printf(&body, " title '%s: line'", ref_long);
        for (size_t m = 0; m < nmodels; m++) {
            sx_text_printf(&body, ", %s using 't':'%s' with points pt %d ps 0.7 lc rgb '%s' "
                                  "title '%s: %s'", models[m].var, q[i][0],
                           model_points[m % MODEL_POINT_COUNT], palette[1 + m % (PALETTE_COUNT - 1)],
                           models[m].label, model_point_names[m % MODEL_POINT_COUNT]);
        }
        sx_text_printf(&body, "\n");
    }
    sx_text_printf(&body, "set xrange [THETA_FROM:THETA_TO]\nset xlabel 'theta (rad), the "
                          "chain deploying left to right'\n");
    for (int i = 0; i < 3; i++) {
        sx_text_printf(&body, "set ylabel '%s: %s - %s (%s)'\nunset key\n"
                              "plot D using 'theta':'d_%s' with lines lw 1.2 ",
                       q[i][0], model_label, ref_word, q[i][1], q[i][0]);
        line_style(&body, 1);
        sx_text_printf(&body, " title '%s - %s'\n", model_label, ref_word);
    }
    sx_text_printf(&body, "unset multiplot\nset autoscale x\nset key default");
    if (body.s != NULL && !body.failed) {
        sx_compare_gnuplot_figure(g, "trajectory", "1500,800", body.s);
    } else {
        g->failed = 1;
    }
    free(body.s);
}

/* Error vs dt, log-log, reference slopes 1 and 2 through the coarsest theta and force
 * errors. */
static void figure_convergence(sx_text *g, const sx_compare_study *s)
{
    const sx_compare_level *c0 = &s->levels[0];
    double dt0 = c0->run.dt;
    if (!(dt0 > 0.0)) { /* an accuracy ladder (Simbody, the general IC solver): no dt axis */
        sx_text_printf(g, "# convergence.png: not drawn: the primary's ladder (%s) is of "
                          "accuracy settings, not time steps (errors.csv has its errors)\n",
                       s->primary_title);
        return;
    }
    double e_theta = c0->err_grid[SX_COMPARE_Q_THETA].max_abs;
    double e_force = c0->err_grid[SX_COMPARE_Q_FORCE].max_abs;
    static const char *const cols[][2] = {
        {"theta_grid_max_abs", "theta (rad)"},
        {"omega_grid_max_abs", "omega (rad/s)"},
        {"delta_grid_max_abs", "delta (rad/s^2)"},
        {"position_grid_max_abs", "hinge position (m)"},
        {"velocity_grid_max_abs", "hinge velocity (m/s)"},
        {"acceleration_grid_max_abs", "hinge accel. (m/s^2)"},
        {"force_grid_max_abs", "joint force (N)"},
    };
    sx_text body = {0};
    sx_text_printf(&body,
               "set logscale xy\nset format x '%%.0e'\nset format y '%%.0e'\n"
               "set xrange [%.17g:%.17g]\n"
               "set xlabel 'dt (s)'\nset ylabel 'max abs error (unit of each quantity)'\n"
               "set key outside right\nset title 'Error vs dt (%s vs analytic), max over the "
               "sample grid'\nplot ",
               0.7 * s->levels[s->level_count - 1].run.dt, 1.4 * dt0,
               strcmp(s->primary, "rk4") == 0 ? "RK4" : s->primary_title);
    size_t nq = sizeof cols / sizeof cols[0];
    for (size_t k = 0; k < nq; k++) {
        sx_text_printf(&body, "%sE using 'dt':'%s' with linespoints lw 1.5 pt %zu ",
                       k ? ", " : "", cols[k][0], k + 1);
        line_style(&body, k);
        sx_text_printf(&body, " title '%s'", cols[k][1]);
    }
    /* the force with the stop rows: the force's colour, dashed */
    sx_text_printf(&body, ", E using 'dt':'force_max_abs' with linespoints lw 1 pt %zu ",
                   nq);
    line_style(&body, nq - 1 + PALETTE_COUNT);
    sx_text_printf(&body,
               " title 'joint force; stop rows incl. (N)', "
               "%.17g*(x/%.17g)**2 with lines lc rgb 'black' dt 3 title 'slope 2 (x3 offset)', "
               "%.17g*(x/%.17g)**1 with lines lc rgb 'black' dt 4 title 'slope 1 (x3 offset)'",
               3.0 * (e_theta > 0.0 ? e_theta : 1e-12), dt0,
               3.0 * (e_force > 0.0 ? e_force : 1e-12), dt0);
    if (s->ladder == SX_COMPARE_LADDER_RK4) {
        sx_text_printf(&body, ", %.17g*(x/%.17g)**4 with lines lc rgb 'black' dt 5 title "
                              "'slope 4'", e_theta > 0.0 ? e_theta : 1e-12, dt0);
    }
    sx_text_printf(&body, "\nunset logscale\nset autoscale x\nset format x '%%g'\n"
                      "set format y '%%g'\nunset title");
    if (body.s != NULL && !body.failed) {
        sx_compare_gnuplot_figure(g, "convergence", "1100,650", body.s);
    } else {
        g->failed = 1;
    }
    free(body.s);
}

/* The joint force error vs theta: the worst joint as a black envelope, every joint in
 * its own style (at most PLOT_STYLES of them: the largest errors). */
static void figure_force_error(sx_text *g, const sx_compare_study *s)
{
    size_t nj = (size_t)s->topo->joint_count, shown = nj < PLOT_STYLES ? nj : PLOT_STYLES;
    size_t *order = malloc(nj * sizeof *order);
    if (order == NULL) {
        g->failed = 1;
        shown = 0;
    }
    for (size_t j = 0; order != NULL && j < nj; j++) {
        order[j] = j;
    }
    for (size_t a = 0; order != NULL && nj > PLOT_STYLES && a < shown; a++) {
        for (size_t b = a + 1; b < nj; b++) { /* selection of the largest */
            if (s->joints[order[b]].max_abs > s->joints[order[a]].max_abs) {
                size_t t = order[a];
                order[a] = order[b];
                order[b] = t;
            }
        }
    }
    char note[96] = "";
    if (shown < nj) {
        snprintf(note, sizeof note, "; the %zu of %zu joints with the largest error", shown,
                 nj);
    }
    double worst = 0.0; /* no error at all (the reference's own method): a linear axis */
    for (size_t j = 0; j < nj; j++) {
        worst = fmax(worst, s->joints[j].max_abs);
    }
    const sx_compare_level *fin = &s->levels[s->level_count - 1];
    char at[64];
    if (fin->run.dt > 0.0) {
        snprintf(at, sizeof at, "dt = %g s", fin->run.dt);
    } else {
        snprintf(at, sizeof at, "%s", fin->run.label);
    }
    sx_text body = {0};
    sx_text_printf(&body,
               "%s\nset xrange [THETA_FROM:THETA_TO]\n"
               "set xlabel 'theta (rad), the chain deploying left to right'\n"
               "set ylabel '|F_model - F_ref| (N)'\nset key outside right\n"
               "set title 'Joint force error vs theta at %s (max of each of %d "
               "windows%s)'\nplot FE using 'theta':'max_err' with lines lw 2.5 "
               "lc rgb 'black' dt 1 title 'worst joint'",
               worst > 0.0 ? "set logscale y\nset format y '%.0e'" : "set yrange [-1:1]", at,
               PLOT_POINTS, note);
    for (size_t k = 0; k < shown; k++) {
        const char *jn = s->topo->joints[order[k]].name;
        sx_text_printf(&body, ", FE using 'theta':'%s_err' with lines lw 1 ", jn);
        line_style(&body, k);
        sx_text_printf(&body, " title '%s'", jn);
    }
    free(order);
    sx_text_printf(&body, "\nunset logscale\nset autoscale %s\nset format y '%%g'\nunset title",
                   worst > 0.0 ? "x" : "xy");
    if (body.s != NULL && !body.failed) {
        sx_compare_gnuplot_figure(g, "force-error-theta", "1100,650", body.s);
    } else {
        g->failed = 1;
    }
    free(body.s);
}

/* gnuplot run on dir/plots/plots.gp: *made = 1, or the warning saying why not. */
static void plots_run(const char *dir, int *made, char *warning, size_t warnlen)
{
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
}

sx_status sx_compare_plots_make(const sx_compare_study *s, const char *dir, int *made,
                                char *warning, size_t warnlen)
{
    *made = 0;
    const int general = strcmp(s->reference.label, "linkage") == 0;
    ref_word = general ? "general IC" : "analytic";
    ref_long = general ? "general IC (linkage)" : "analytic (IC)";
    char plots[4096];
    snprintf(plots, sizeof plots, "%s/plots", dir);
    char err[SX_ERRLEN];
    /* every engine that ran: the primary (its finest run), then the others' finest */
    fig_model models[SX_COMPARE_MAX_ENGINES + 1];
    size_t nmodels = figure_models(s, models);
    const char *model_file = models[0].file, *model_label = models[0].label;
    sx_status st = write_fig_data(s->reference_result, s->topo, plots, "figs-analytic.csv", 0,
                                  err, sizeof err);
    for (size_t m = 0; m < nmodels && st == SX_OK; m++) {
        st = write_fig_data(models[m].run, s->topo, plots, models[m].file, 1, err, sizeof err);
    }
    if (st == SX_OK) {
        st = write_force_error(s, dir, plots, err, sizeof err);
    }
    if (st != SX_OK) {
        snprintf(warning, warnlen, "plots not made: %s", err);
        return SX_OK;
    }
    double theta_from, theta_to;
    theta_span(s, &theta_from, &theta_to);
    sx_text g = {0};
    sx_text_printf(&g, "# Figures of scissor-xval compare; run from the study directory:\n"
                   "#   gnuplot plots/plots.gp       (or -e \"FORMATS='png'\" for one format)\n"
                   "if (!exists('FORMATS')) FORMATS = 'png svg'\n"
                   "set datafile separator comma\nset grid\n"
                   "A = 'plots/figs-analytic.csv'\nM = 'plots/%s'\nD = 'plots/figs-error.csv'\n"
                   "E = 'errors.csv'\nFE = 'plots/force-error.csv'\nT_STOP = %.17g\n"
                   "THETA_FROM = %.17g\nTHETA_TO = %.17g\n",
               model_file, fmax(s->reference.t_stop, s->levels[s->level_count - 1].run.t_stop),
               theta_from, theta_to);
    for (size_t m = 1; m < nmodels; m++) {
        sx_text_printf(&g, "%s = 'plots/%s'\n", models[m].var, models[m].file);
    }
    sx_text_printf(&g, "\n");
    paper_figure(&g, s, "fig5-displacement", "Paper Fig. 5: hinge displacement", SX_HX, "m",
                 models, nmodels);
    paper_figure(&g, s, "fig6-velocity", "Paper Fig. 6: hinge velocity", SX_HVX, "m/s",
                 models, nmodels);
    paper_figure(&g, s, "fig7-acceleration", "Paper Fig. 7: hinge acceleration", SX_HAX,
                 "m/s^2", models, nmodels);
    paper_figure(&g, s, "fig8-force", "Paper Fig. 8: constraint force (on the first member)",
                 SX_HINGE_FIELDS, "N", models, nmodels);
    figure_trajectory(&g, models, nmodels, model_label);
    figure_convergence(&g, s);
    figure_force_error(&g, s);
    {
        sx_text body = {0};
        if (work_precision(s, plots, &body, err, sizeof err, &st) > 0 && body.s != NULL &&
            !body.failed) {
            sx_compare_gnuplot_figure(&g, "work-precision", "1500,650", body.s);
        } else if (st == SX_OK && body.failed) {
            g.failed = 1;
        }
        free(body.s);
        if (st != SX_OK) {
            snprintf(warning, warnlen, "plots not made: %s", err);
            free(g.s);
            return SX_OK;
        }
    }
    st = sx_text_write(&g, plots, "plots.gp", err, sizeof err);
    if (st != SX_OK) {
        snprintf(warning, warnlen, "plots not made: %s", err);
        return SX_OK;
    }
    plots_run(dir, made, warning, warnlen);
    return SX_OK;
}
