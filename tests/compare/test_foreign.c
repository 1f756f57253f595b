/* test_foreign.c -- diff on another tool's results: foreign-style files generated here
 * from two analytic runs of a case (1 ms and 0.5 ms grids) -- columns dropped, reordered,
 * comments, spaces, blank lines, CRLF, an extra column, files missing, no stop flag, a
 * coarser grid either way -- each diffed and its numbers checked against a direct
 * computation; the glob rule; --require; the per-group floors; the resampler against a
 * known smooth function. usage: test_foreign CASE.ini TMPDIR */
#include "analytic.h"
#include "compare.h"
#include "sx_test.h"

#include <fnmatch.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

/* How a foreign file set is written. */
typedef struct fspec {
    const char *keep; /* fnmatch globs of the columns written, NULL: all */
    int reverse;      /* columns in reverse order, t last */
    int decorate;     /* '#' lines, spaces around names and numbers, blank lines, CRLF */
    int extra;        /* one column "energy" more in each file */
    int no_hinges, no_forces;
    int stop_flag;     /* summary.json {"stop": {"t": last t}} */
    size_t every;      /* rows kept: every n-th and the last */
    double theta_bump; /* added to theta at every row: b - a known */
} fspec;

static int keep(const fspec *s, const char *name)
{
    if (s->keep == NULL) {
        return 1;
    }
    char globs[256];
    snprintf(globs, sizeof globs, "%s", s->keep);
    for (char *save = NULL, *g = strtok_r(globs, ",", &save); g; g = strtok_r(NULL, ",", &save)) {
        if (fnmatch(g, name, 0) == 0) {
            return 1;
        }
    }
    return 0;
}

static void write_foreign(const sx_result *r, const sx_topology *topo, const char *dir,
                          const fspec *s)
{
    mkdir(dir, 0777);
    size_t n = sx_compare_columns(topo, NULL);
    sx_compare_column *all = calloc(n, sizeof *all);
    sx_compare_columns(topo, all);
    const char *eol = s->decorate ? "\r\n" : "\n";
    for (int f = 0; f < SX_RESULT_FILES; f++) {
        char path[4200];
        snprintf(path, sizeof path, "%s/%s", dir, sx_result_file_names[f]);
        remove(path);
        if ((f == SX_FILE_HINGES && s->no_hinges) || (f == SX_FILE_FORCES && s->no_forces)) {
            continue;
        }
        size_t cols[256], m = 0;
        for (size_t c = 0; c < n; c++) {
            if ((int)all[c].file == f && all[c].kind != SX_COMPARE_KIND_STOP_TIME &&
                keep(s, all[c].name)) {
                cols[m++] = c;
            }
        }
        FILE *out = fopen(path, "w");
        if (s->decorate) {
            fprintf(out, "# written by another tool%s#%s", eol, eol);
        }
        /* header: t first, or last when reversed */
        const char *sep = s->decorate ? " , " : ",";
        if (!s->reverse) {
            fprintf(out, "%st", s->decorate ? "  " : "");
        }
        for (size_t k = 0; k < m; k++) {
            size_t c = cols[s->reverse ? m - 1 - k : k];
            fprintf(out, "%s%s", (k > 0 || !s->reverse) ? sep : "", all[c].name);
        }
        fprintf(out, "%s%s%s", s->reverse ? sep : "", s->reverse ? "t" : "",
                s->extra ? ",energy" : "");
        fputs(eol, out);
        for (size_t row = 0; row < r->rows; row++) {
            if (row % s->every != 0 && row != r->rows - 1) {
                continue;
            }
            if (s->decorate && row % 7 == 3) {
                fprintf(out, "%s# a comment between rows%s", eol, eol);
            }
            if (!s->reverse) {
                fprintf(out, "%.17g", r->t[row]);
            }
            for (size_t k = 0; k < m; k++) {
                size_t c = cols[s->reverse ? m - 1 - k : k];
                double v = sx_compare_value(r, &all[c], row);
                if (all[c].kind == SX_COMPARE_KIND_THETA) {
                    v += s->theta_bump * sin(10.0 * r->t[row]);
                }
                fprintf(out, "%s%s%.17g", (k > 0 || !s->reverse) ? "," : "",
                        s->decorate ? "  " : "", v);
            }
            if (s->reverse) {
                fprintf(out, ",%.17g", r->t[row]);
            }
            fprintf(out, "%s%s", s->extra ? ",1.5" : "", eol);
        }
        fclose(out);
    }
    char path[4200];
    snprintf(path, sizeof path, "%s/summary.json", dir);
    remove(path);
    if (s->stop_flag) {
        FILE *out = fopen(path, "w");
        fprintf(out, "{\"stop\": {\"t\": %.17g}}\n", r->t[r->rows - 1]);
        fclose(out);
    }
    free(all);
}

static sx_result *analytic(const char *case_path, double sample, sx_topology **topo)
{
    sx_case c;
    char err[SX_ERRLEN];
    if (sx_case_read(case_path, &c, err, sizeof err) != SX_OK) {
        fprintf(stderr, "%s\n", err);
        exit(1);
    }
    c.sample_interval = sample;
    *topo = sx_topology_create(c.units);
    sx_result *r = sx_result_create(*topo);
    sx_analytic_options opt = sx_analytic_default_options(&c);
    sx_analytic_stats stats;
    if (sx_analytic_run(&c, *topo, &opt, r, &stats, err, sizeof err) != SX_OK) {
        fprintf(stderr, "%s\n", err);
        exit(1);
    }
    return r;
}

static sx_compare_diff *diff_dirs(const char *a, const char *b, const sx_compare_diff_options *opt,
                                  sx_status expect, char *err)
{
    sx_compare_diff *d = NULL;
    err[0] = '\0';
    sx_status st = sx_compare_diff_dirs(a, b, opt, &d, err, SX_ERRLEN);
    sx_test_true(st == expect, "diff %s %s: status %d (%s), expected %d", a, b, st, err, expect);
    return d;
}

/* max |theta_b - theta_a| over the rows of a with a row of b at the same time (within
 * 1e-9 s), the stop rows left out or paired: the direct computation. */
static double direct_theta(const sx_result *a, const sx_result *b, int pair_stops, double bump)
{
    double worst = 0.0;
    size_t na = a->rows - (size_t)pair_stops, nb = b->rows - (size_t)pair_stops;
    for (size_t i = 0; i < na; i++) {
        for (size_t j = 0; j < nb; j++) {
            if (fabs(a->t[i] - b->t[j]) <= 1e-9) {
                double vb = b->theta[j] + bump * sin(10.0 * b->t[j]);
                worst = fmax(worst, fabs(vb - a->theta[i]));
            }
        }
    }
    if (pair_stops) {
        double vb = b->theta[b->rows - 1] + bump * sin(10.0 * b->t[b->rows - 1]);
        worst = fmax(worst, fabs(vb - a->theta[a->rows - 1]));
    }
    return worst;
}

static int notes_have(const sx_compare_diff *d, const char *text)
{
    return d != NULL && d->notes != NULL && strstr(d->notes, text) != NULL;
}

static void test_files(const sx_result *r1, const sx_result *r05, const sx_topology *topo,
                       const char *tmp)
{
    char ours[4200], f[4200], err[SX_ERRLEN];
    snprintf(ours, sizeof ours, "%s/ours", tmp);
    snprintf(f, sizeof f, "%s/foreign", tmp);
    sx_test_true(sx_result_write(r1, topo, ours, err, sizeof err) == SX_OK, "ours written");
    sx_compare_diff_options opt;
    sx_compare_diff_default_options(&opt);
    const size_t total = sx_compare_columns(topo, NULL);

    /* 1. only theta and omega in trajectory.csv, no hinges.csv, forces with k_1_fx only;
     * theta bumped by 1e-7 sin(10 t); no stop flag */
    fspec s = {.keep = "theta,omega,k_1_fx", .no_hinges = 1, .every = 1, .theta_bump = 1e-7};
    write_foreign(r1, topo, f, &s);
    sx_compare_diff *d = diff_dirs(ours, f, &opt, SX_OK, err);
    if (d != NULL) {
        sx_test_true(d->column_count == 3, "three common columns, got %zu", d->column_count);
        /* delta, drive_force and t_stop (no stop flag), 30 of hinges.csv, 12 of
         * forces.csv's 13: the diff fails on them */
        sx_test_true(d->missing_columns == 2 + 1 + 30 + 12 && !d->pass,
                     "the missing columns (%zu) fail the diff", d->missing_columns);
        const sx_compare_column *th = sx_compare_diff_find(d, "theta");
        sx_test_close(th ? th->max_abs : -1.0, direct_theta(r1, r1, 0, 1e-7), 1e-15, 0.0,
                      "theta max_abs against the direct computation");
        sx_test_true(th != NULL && !th->pass && isnan(th->stop_err), "theta fails, no stop_err");
        sx_test_true(sx_compare_diff_find(d, "delta") == NULL &&
                         sx_compare_diff_find(d, "t_stop") == NULL,
                     "delta and t_stop not compared");
        sx_test_true(!d->stop_pair && d->stop_a && !d->stop_b && d->matched == r1->rows,
                     "no stop pair; every row matched by time (%zu of %zu)", d->matched, r1->rows);
        sx_test_true(notes_have(d, "trajectory.csv: delta drive_force") &&
                         notes_have(d, "hinges.csv: all 30 columns") &&
                         notes_have(d, "no stop row flagged"),
                     "notes: %s", d->notes ? d->notes : "(none)");
    }
    sx_compare_diff_destroy(d);
    /* --columns theta alone, and --require */
    opt.columns = "theta";
    d = diff_dirs(ours, f, &opt, SX_OK, err);
    sx_test_true(d != NULL && d->column_count == 1, "--columns theta: one column");
    sx_compare_diff_destroy(d);
    opt.columns = NULL;
    opt.require = "theta,omega";
    d = diff_dirs(f, ours, &opt, SX_OK, err);
    sx_compare_diff_destroy(d);
    opt.require = "theta,*_x";
    d = diff_dirs(f, ours, &opt, SX_ERR_INPUT, err);
    sx_test_true(d == NULL && strstr(err, "lacks i_11_x i_12_x j_11_x j_12_x k_1_x") != NULL,
                 "--require names the missing columns: %s", err);
    opt.require = NULL;

    /* 2. every column, reversed order, decorated, an extra column, stop flagged, no bump */
    s = (fspec){.reverse = 1, .decorate = 1, .extra = 1, .stop_flag = 1, .every = 1};
    write_foreign(r1, topo, f, &s);
    opt.abs_tol = 0.0;
    opt.rel_tol = 0.0;
    d = diff_dirs(ours, f, &opt, SX_OK, err);
    sx_test_true(d != NULL && d->pass && d->stop_pair && d->column_count == total,
                 "reordered, decorated: every column (%zu of %zu) identical, stops paired",
                 d ? d->column_count : 0, total);
    sx_test_true(notes_have(d, "trajectory.csv: energy, hinges.csv: energy, forces.csv: energy"),
                 "the extra columns listed by file: %s", d && d->notes ? d->notes : "(none)");
    sx_compare_diff_destroy(d);
    /* the reader itself: present columns, the stop flag, NaN where absent */
    s = (fspec){.keep = "theta,k_*", .decorate = 1, .every = 1, .no_forces = 1};
    write_foreign(r1, topo, f, &s);
    unsigned char *present = calloc(total, 1);
    sx_result *fr = NULL;
    int stop = -1;
    sx_test_true(sx_compare_foreign_read(f, topo, &fr, present, &stop, NULL, 0, err, sizeof err) ==
                     SX_OK,
                 "foreign_read: %s", err);
    if (fr != NULL) {
        size_t count = 0;
        for (size_t c = 0; c < total; c++) {
            count += present[c];
        }
        sx_test_true(count == 1 + 6 && stop == 0 && fr->rows == r1->rows,
                     "theta and k_1's six hinge fields present (%zu), no stop flag", count);
        sx_test_true(isnan(fr->omega[5]) && fr->theta[5] == r1->theta[5] &&
                         sx_result_hinge(fr, 5, 4)[SX_HAY] == sx_result_hinge(r1, 5, 4)[SX_HAY],
                     "NaN where absent, the values where present");
    }
    sx_result_destroy(fr);
    /* a topology of more units than the run's columns name: read (a run may give some
     * units' columns only), the other units' columns absent */
    sx_topology *t3 = sx_topology_create(3);
    const size_t n3 = sx_compare_columns(t3, NULL);
    unsigned char *p3 = calloc(n3, 1);
    sx_test_true(sx_compare_foreign_read(f, t3, &fr, p3, &stop, NULL, 0, err, sizeof err) ==
                         SX_OK && fr != NULL,
                 "fewer units than the topology's: read (%s)", err);
    size_t count3 = 0;
    for (size_t c = 0; c < n3; c++) {
        count3 += p3[c];
    }
    sx_test_true(count3 == 1 + 6, "the same seven columns present of 3 units' (%zu)", count3);
    sx_result_destroy(fr);
    fr = NULL;
    free(p3);
    sx_topology_destroy(t3);
    free(present);

    /* 3. a 0.5 ms grid against a 1 ms one, either first: a mismatch without
     * --common-times; with it, the 1 ms rows matched, the numbers those of a direct
     * computation */
    char fine[4200];
    snprintf(fine, sizeof fine, "%s/fine", tmp);
    s = (fspec){.decorate = 1, .stop_flag = 1, .every = 1};
    write_foreign(r05, topo, fine, &s);
    sx_compare_diff_default_options(&opt);
    d = diff_dirs(ours, fine, &opt, SX_ERR_INPUT, err);
    sx_test_true(strstr(err, "grid mismatch") != NULL, "grid mismatch: %s", err);
    opt.common_times = 1;
    for (int order = 0; order < 2; order++) {
        d = diff_dirs(order ? fine : ours, order ? ours : fine, &opt, SX_OK, err);
        if (d != NULL) {
            const sx_result *a = order ? r05 : r1, *b = order ? r1 : r05;
            const sx_compare_column *th = sx_compare_diff_find(d, "theta");
            sx_test_true(d->matched == r1->rows && d->stop_pair,
                         "order %d: the 1 ms rows and the stop pair matched (%zu)", order,
                         d->matched);
            sx_test_close(th ? th->max_abs : -1.0, direct_theta(a, b, 1, 0.0), 1e-16, 0.0,
                          "order %d: theta max_abs against the direct computation", order);
            sx_test_true((order ? d->unmatched_a : d->unmatched_b) == r05->rows - r1->rows,
                         "order %d: the 0.5 ms run's extra rows without a partner", order);
        }
        sx_compare_diff_destroy(d);
    }
    /* the reverse: a coarse foreign file (every 2nd row of 0.5 ms = 1 ms) against it */
    s = (fspec){.every = 2, .stop_flag = 1};
    write_foreign(r05, topo, f, &s);
    d = diff_dirs(fine, f, &opt, SX_OK, err);
    sx_test_true(d != NULL && d->pass && d->unmatched_a == (r05->rows - 1) / 2,
                 "0.5 ms against its own every 2nd row: identical, the odd rows unmatched");
    sx_compare_diff_destroy(d);
    /* --interpolate: the 0.5 ms run resampled onto the 1 ms times: knots there, so the
     * same numbers as at common times */
    opt.common_times = 0;
    opt.interpolate = 1;
    d = diff_dirs(ours, fine, &opt, SX_OK, err);
    if (d != NULL) {
        const sx_compare_column *th = sx_compare_diff_find(d, "theta");
        sx_test_true(d->resampled == 2 && d->matched == r1->rows, "B resampled onto A's rows");
        sx_test_close(th ? th->max_abs : -1.0, direct_theta(r1, r05, 1, 0.0), 1e-14, 0.0,
                      "interpolated at the knots: the common-times figure");
        sx_test_true(th != NULL && th->interp_est >= 0.0 && th->interp_est < 1e-6,
                     "an estimate of the added error (%g rad)", th ? th->interp_est : -1.0);
    }
    sx_compare_diff_destroy(d);

    /* 4. bad input: one line FILE:LINE: column 'X': what was expected */
    s = (fspec){.keep = "theta,omega", .every = 1};
    write_foreign(r1, topo, f, &s);
    char path[4300];
    snprintf(path, sizeof path, "%s/trajectory.csv", f);
    FILE *out = fopen(path, "a");
    fputs("0.9, 1.0, x\n", out);
    fclose(out);
    sx_compare_diff_default_options(&opt);
    d = diff_dirs(ours, f, &opt, SX_ERR_INPUT, err);
    char want[4400];
    snprintf(want, sizeof want, "%s:%zu: column 'omega': expected a finite number, got 'x'", path,
             r1->rows + 2);
    sx_test_true(strcmp(err, want) == 0, "bad cell: '%s', expected '%s'", err, want);
    out = fopen(path, "w");
    fputs("t,theta,theta\n0,1,1\n", out);
    fclose(out);
    d = diff_dirs(ours, f, &opt, SX_ERR_INPUT, err);
    snprintf(want, sizeof want,
             "%s:1: column 'theta': expected once per run (a second time "
             "here)",
             path);
    sx_test_true(strcmp(err, want) == 0, "duplicate: '%s'", err);
}

/* The glob rule: a literal field after a wildcard keeps to its unit. */
static void test_globs(const sx_topology *topo)
{
    sx_test_true(!sx_compare_glob_match("*_x", "prism_x"), "*_x does not match prism_x");
    sx_test_true(sx_compare_glob_match("*_x", "i_12_x") && sx_compare_glob_match("k_*_x", "k_1_x"),
                 "*_x matches the hinges' x");
    sx_test_true(sx_compare_glob_match("prism_x", "prism_x") &&
                     sx_compare_glob_match("prism_*", "prism_x") &&
                     sx_compare_glob_match("*", "prism_x"),
                 "prism_x by name, prism_*, *");
    sx_test_true(sx_compare_glob_match("*_fy", "base_fy") &&
                     sx_compare_glob_match("*_fy", "k_1_fy"),
                 "*_fy: joints and base (N)");
    sx_test_true(sx_compare_glob_match("*_mz", "base_mz") &&
                     !sx_compare_glob_match("*_y", "base_fy"),
                 "*_mz, *_y");
    /* in a tolerance file: '*_x' loose does not loosen prism_x */
    sx_result *a = sx_result_create(topo), *b = sx_result_create(topo);
    size_t row = 0;
    for (int k = 0; k < 3; k++) {
        sx_result_append(a, &row);
        sx_result_append(b, &row);
        a->t[row] = b->t[row] = 0.001 * k;
        a->theta[row] = b->theta[row] = 1.0;
        sx_result_hinge(b, row, 1)[SX_HX] = 1e-3;
        b->prism_x[row] = 1e-3;
    }
    sx_compare_tolerance tol[1] = {{"*_x", 1e-2, 0.0, 0}};
    sx_compare_diff_options opt;
    sx_compare_diff_default_options(&opt);
    opt.tolerances = tol;
    opt.tolerance_count = 1;
    opt.columns = "*_x,prism_x";
    sx_compare_diff *d = NULL;
    char err[SX_ERRLEN];
    sx_test_true(sx_compare_diff_results(a, b, topo, &opt, &d, err, sizeof err) == SX_OK, "%s",
                 err);
    if (d != NULL) {
        const sx_compare_column *px = sx_compare_diff_find(d, "prism_x");
        const sx_compare_column *hx = sx_compare_diff_find(d, "i_12_x");
        sx_test_true(px && !px->pass && px->abs_tol == 1e-12, "prism_x keeps --abs and fails");
        sx_test_true(hx && hx->pass && hx->abs_tol == 1e-2, "i_12_x gets the '*_x' line");
        sx_test_true(d->column_count == (size_t)topo->point_count + 1, "the x columns and prism_x");
    }
    sx_compare_diff_destroy(d);
    /* per-group floors: 1e-3 m passes with position = 2e-3, prism_x (N) still fails */
    sx_compare_diff_default_options(&opt);
    opt.group_abs[SX_COMPARE_GROUP_POSITION] = 2e-3;
    opt.columns = "*_x,prism_x";
    sx_test_true(sx_compare_diff_results(a, b, topo, &opt, &d, err, sizeof err) == SX_OK, "%s",
                 err);
    if (d != NULL) {
        const sx_compare_column *px = sx_compare_diff_find(d, "prism_x");
        const sx_compare_column *hx = sx_compare_diff_find(d, "i_12_x");
        sx_test_true(hx && hx->pass && px && !px->pass && d->failed_columns == 1,
                     "the position floor covers metres only");
    }
    sx_compare_diff_destroy(d);
    sx_result_destroy(a);
    sx_result_destroy(b);
}

/* The resampler against a known smooth function: theta = sin(20 t + 0.3) and a hinge
 * x = cos(15 t) sampled every h on [0, 0.2] s, resampled onto times between the knots:
 * inside [0.02, 0.18] the error falls as h^4 and is below the estimate; with the ends
 * too. */
static double resample_case(const sx_topology *topo, double h, double lo, double hi,
                            double *estimate)
{
    const size_t total = sx_compare_columns(topo, NULL);
    sx_compare_column *all = calloc(total, sizeof *all);
    sx_compare_columns(topo, all);
    double *est = calloc(total, sizeof *est);
    unsigned char *present = calloc(total, 1);
    for (size_t c = 0; c < total; c++) {
        present[c] =
            all[c].kind == SX_COMPARE_KIND_THETA ||
            (all[c].kind == SX_COMPARE_KIND_HINGE && all[c].index == 2 && all[c].field == SX_HX);
    }
    sx_result *in = sx_result_create(topo);
    size_t row = 0;
    for (size_t k = 0; (double)k * h <= 0.2 + 1e-12; k++) {
        sx_result_append(in, &row);
        in->t[row] = (double)k * h;
        in->theta[row] = sin(20.0 * in->t[row] + 0.3);
        sx_result_hinge(in, row, 2)[SX_HX] = cos(15.0 * in->t[row]);
    }
    enum { M = 400 };
    double t[M];
    for (size_t k = 0; k < M; k++) {
        t[k] = lo + (hi - lo) * ((double)k + 0.37) / M; /* off the knots */
    }
    sx_result *out = NULL;
    char err[SX_ERRLEN];
    sx_test_true(sx_compare_resample(in, topo, present, t, M, &out, est, err, sizeof err) == SX_OK,
                 "resample: %s", err);
    double actual = 0.0;
    for (size_t k = 0; out != NULL && k < M; k++) {
        actual = fmax(actual, fabs(out->theta[k] - sin(20.0 * t[k] + 0.3)));
        actual = fmax(actual, fabs(sx_result_hinge(out, k, 2)[SX_HX] - cos(15.0 * t[k])));
    }
    sx_test_true(out != NULL && isnan(out->omega[3]), "absent columns stay NaN");
    *estimate = 0.0;
    for (size_t c = 0; c < total; c++) {
        if (present[c]) {
            *estimate = fmax(*estimate, est[c]);
        }
    }
    sx_test_true(actual > 0.0 && actual <= *estimate,
                 "h = %g on [%g, %g]: actual error %.3e <= the estimate %.3e", h, lo, hi, actual,
                 *estimate);
    /* a time outside the run is bad input */
    t[0] = -1e-3;
    sx_result *bad = NULL;
    sx_test_true(sx_compare_resample(in, topo, present, t, M, &bad, NULL, err, sizeof err) ==
                         SX_ERR_INPUT &&
                     bad == NULL,
                 "a time outside is refused");
    sx_result_destroy(in);
    sx_result_destroy(out);
    free(present);
    free(est);
    free(all);
    return actual;
}

static void test_resample(const sx_topology *topo)
{
    double e1, e2, est1, est2;
    e1 = resample_case(topo, 1e-3, 0.02, 0.18, &est1);
    e2 = resample_case(topo, 5e-4, 0.02, 0.18, &est2);
    /* fourth order inside: halving h divides the error by ~16 (at least 12 allowed) */
    sx_test_true(e1 / e2 > 12.0, "error ratio %.2f at h / 2, expected ~16", e1 / e2);
    sx_test_true(e2 < 1e-10 && est2 < 1e-9, "inside at 0.5 ms: error %.3e, estimate %.3e", e2,
                 est2);
    /* the whole span, the ends included: still below the estimate, and the ghost knots
     * keep the natural end condition out (measured 6.5e-8; 4.5e-6 without them) */
    e1 = resample_case(topo, 5e-4, 0.0, 0.2, &est1);
    sx_test_true(e1 < 2e-7, "with the ends at 0.5 ms: error %.3e", e1);
}

int main(int argc, char **argv)
{
    if (argc != 3) {
        fprintf(stderr, "usage: test_foreign CASE.ini TMPDIR\n");
        return 2;
    }
    mkdir(argv[2], 0777);
    sx_topology *topo = NULL, *topo2 = NULL;
    sx_result *r1 = analytic(argv[1], 1e-3, &topo);
    sx_result *r05 = analytic(argv[1], 5e-4, &topo2);
    test_files(r1, r05, topo, argv[2]);
    test_globs(topo);
    test_resample(topo);
    sx_result_destroy(r1);
    sx_result_destroy(r05);
    sx_topology_destroy(topo);
    sx_topology_destroy(topo2);
    return sx_test_summary("test_foreign");
}
