/* diff.c -- column-by-column diff of two results of the common format. */
#include "diff_internal.h"
#include "compare_foreign.h"

#include <fnmatch.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#define DIFF_MAX_UNITS 4096 /* as a case file allows ([mechanism] units) */

void sx_compare_diff_default_options(sx_compare_diff_options *opt)
{
    memset(opt, 0, sizeof *opt);
    opt->abs_tol = 1e-12;
    opt->rel_tol = 1e-9;
    opt->floor_frac = 0.01;
    opt->time_tol = 1e-9;
    opt->t_min = opt->t_max = NAN;
    for (int g = 0; g < SX_COMPARE_GROUP_COUNT; g++) {
        opt->group_abs[g] = NAN;
    }
}

void sx_compare_diff_destroy(sx_compare_diff *d)
{
    if (d == NULL) {
        return;
    }
    free(d->pair_a);
    free(d->pair_b);
    free(d->columns);
    free(d->notes);
    free(d);
}

static int has_column(const sx_compare_input *in, size_t c)
{
    return in->present == NULL || in->present[c];
}

/* Check every value of a run's columns and times is finite and the times increase;
 * names the first offender. */
static sx_status check_run(const sx_compare_input *in, const sx_compare_column *all, size_t n,
                           char *err, size_t errlen)
{
    const sx_result *r = in->result;
    for (size_t k = 0; k < r->rows; k++) {
        if (!isfinite(r->t[k])) {
            snprintf(err, errlen, "%s: row %zu: t is not finite", in->label, k + 1);
            return SX_ERR_INPUT;
        }
        if (k > 0 && !(r->t[k] > r->t[k - 1])) {
            snprintf(err, errlen, "%s: row %zu: t = %.17g; expected times increasing", in->label,
                     k + 1, r->t[k]);
            return SX_ERR_INPUT;
        }
        for (size_t c = 0; c < n; c++) {
            if (!has_column(in, c) || all[c].kind == SX_COMPARE_KIND_STOP_TIME) {
                continue;
            }
            double v = sx_compare_value(r, &all[c], k);
            if (!isfinite(v)) {
                snprintf(err, errlen,
                         "%s: %s row %zu (t = %.17g): %s = %g; expected a finite number",
                         in->label, sx_result_file_names[all[c].file], k + 1, r->t[k],
                         all[c].name, v);
                return SX_ERR_INPUT;
            }
        }
    }
    return SX_OK;
}

static const sx_compare_tolerance *find_tolerance(const sx_compare_diff_options *opt,
                                                  const char *name)
{
    for (size_t k = 0; k < opt->tolerance_count; k++) {
        if (sx_compare_glob_one(opt->tolerances[k].glob, name)) {
            return &opt->tolerances[k];
        }
    }
    return NULL;
}

static void column_stats(const sx_result *a, const sx_result *b, const sx_compare_diff *d,
                         sx_compare_column *col)
{
    double sum2 = 0.0;
    size_t samples = 0;
    col->max_abs = 0.0;
    col->peak = 0.0;
    col->worst_ratio = 0.0;
    col->max_t = a->t[d->pair_a[0]];
    col->max_theta = a->theta[d->pair_a[0]];
    col->worst_t = col->max_t;
    col->fail_count = 0;
    col->stop_err = NAN;
    size_t first = col->kind == SX_COMPARE_KIND_STOP_TIME ? d->matched - 1 : 0;
    for (size_t k = first; k < d->matched; k++) {
        size_t ia = d->pair_a[k], ib = d->pair_b[k];
        double va = sx_compare_value(a, col, ia);
        double vb = sx_compare_value(b, col, ib);
        double e = fabs(vb - va);
        double mag = fmax(fabs(va), fabs(vb));
        double allowed = fmax(col->abs_tol, col->rel_tol * fmax(mag, col->floor));
        double ratio = e == 0.0 ? 0.0 : (allowed > 0.0 ? e / allowed : INFINITY);
        if (e > col->max_abs) {
            col->max_abs = e;
            col->max_t = a->t[ia];
            col->max_theta = a->theta[ia];
        }
        if (mag > col->peak) {
            col->peak = mag;
        }
        if (ratio > col->worst_ratio) {
            col->worst_ratio = ratio;
            col->worst_t = a->t[ia];
        }
        /* numdiff semantics: pass if within abs OR within rel of the larger magnitude
         * (at least the group's floor) */
        if (!(e <= col->abs_tol || e <= col->rel_tol * fmax(mag, col->floor))) {
            col->fail_count++;
        }
        sum2 += e * e;
        samples++;
        if (d->stop_pair && k == d->matched - 1) {
            col->stop_err = vb - va;
        }
    }
    col->rms = sqrt(sum2 / (double)samples);
    col->max_rel_peak = col->peak > 0.0 ? col->max_abs / col->peak : 0.0;
    col->pass = col->fail_count == 0;
}

/* Each comma-separated glob of `globs` (option `what`) must match a column name of ours. */
static sx_status check_globs(const char *what, const char *globs, const sx_compare_column *all,
                             size_t n, char *err, size_t errlen)
{
    const char *p = globs;
    while (p != NULL && *p) {
        const char *comma = strchr(p, ',');
        size_t len = comma ? (size_t)(comma - p) : strlen(p);
        char pat[128];
        if (len == 0 || len >= sizeof pat) {
            snprintf(err, errlen, "%s: empty or over-long glob in '%s'", what, globs);
            return SX_ERR_INPUT;
        }
        memcpy(pat, p, len);
        pat[len] = '\0';
        int hit = 0;
        for (size_t c = 0; c < n && !hit; c++) {
            hit = sx_compare_glob_one(pat, all[c].name);
        }
        if (!hit) {
            snprintf(err, errlen,
                     "%s: '%s' matches no column; expected e.g. theta, i_12_x, k_1_fy, *_mag, "
                     "prism_x, drive_force, base_*, t_stop", what, pat);
            return SX_ERR_INPUT;
        }
        p += len + (comma != NULL);
    }
    return SX_OK;
}

/* Notes: the selected columns a run lacks, by file ("hinges.csv: every column" when
 * it has none of that file). */
static void note_missing(sx_text *notes, const sx_compare_input *in, const sx_compare_column *all,
                         size_t n, const char *columns)
{
    for (int f = 0; f < SX_RESULT_FILES && in->present != NULL; f++) {
        sx_text line = {0};
        if (sx_compare_missing_in_file(&line, in->present, all, n, columns, f) > 0) {
            sx_text_printf(notes, "missing in %s: %s (not compared)\n", in->label,
                           line.s != NULL ? line.s : "");
        }
        notes->failed |= line.failed;
        free(line.s);
    }
    if (in->extra != NULL && in->extra[0] != '\0') {
        sx_text_printf(notes, "extra in %s (no column of ours, not compared): %s\n", in->label,
                       in->extra);
    }
}

/* --require: every column matching opt->require present in both runs. */
static sx_status check_required(const sx_compare_input *const in[2], const sx_compare_column *all,
                                size_t n, const char *require, char *err, size_t errlen)
{
    if (require == NULL || *require == '\0') {
        return SX_OK;
    }
    sx_status st = check_globs("--require", require, all, n, err, errlen);
    for (int r = 0; r < 2 && st == SX_OK; r++) {
        size_t used = 0, count = 0;
        for (size_t c = 0; c < n; c++) {
            if (sx_compare_glob_match(require, all[c].name) && !has_column(in[r], c)) {
                if (count++ == 0) {
                    used = (size_t)snprintf(err, errlen, "--require '%s': %s lacks", require,
                                            in[r]->label);
                }
                if (used < errlen) {
                    used += (size_t)snprintf(err + used, errlen - used, " %s", all[c].name);
                }
            }
        }
        st = count > 0 ? SX_ERR_INPUT : SX_OK;
    }
    return st;
}

/* Every glob of the tolerance file must match a column of ours (a glob matching nothing
 * is a typo that would leave its columns on the defaults). */
static sx_status check_tolerances(const sx_compare_diff_options *opt, const sx_compare_column *all,
                                  size_t n, char *err, size_t errlen)
{
    for (size_t k = 0; k < opt->tolerance_count; k++) {
        const sx_compare_tolerance *t = &opt->tolerances[k];
        int hit = 0;
        for (size_t c = 0; c < n && !hit; c++) {
            hit = sx_compare_glob_one(t->glob, all[c].name);
        }
        if (!hit) {
            snprintf(err, errlen,
                     "%s:%d: column '%s' matches no column; expected e.g. theta, i_12_x, k_1_fy, "
                     "*_mag, prism_x, drive_force, base_*, t_stop",
                     opt->tolerances_path ? opt->tolerances_path : "--tolerances", t->line,
                     t->glob);
            return SX_ERR_INPUT;
        }
    }
    return SX_OK;
}

/* S_g, the case's kinematic scales: a quantity that is zero in both runs up to numerical
 * noise (every velocity of a static case) is judged against what the motion's scales
 * make of it, not against its own noise. An error below R * S_omega = R * theta_peak / T
 * in omega sustained over the run moves theta by less than R * theta_peak, which the
 * theta column allows anyway; likewise delta (theta_peak / T^2), the hinge velocities
 * (position peak / T) and accelerations (position peak / T^2). */
static void group_scales(sx_compare_diff *d)
{
    const double T = d->duration, th = d->group_peak[SX_COMPARE_GROUP_THETA];
    const double L = d->group_peak[SX_COMPARE_GROUP_POSITION];
    if (T > 0.0) {
        d->group_scale[SX_COMPARE_GROUP_OMEGA] = th / T;
        d->group_scale[SX_COMPARE_GROUP_DELTA] = th / (T * T);
        d->group_scale[SX_COMPARE_GROUP_VELOCITY] = L / T;
        d->group_scale[SX_COMPARE_GROUP_ACCELERATION] = L / (T * T);
    }
}

/* A note naming the compared groups (compared[g]) whose floor comes from S_g. */
static void note_zero_quantities(sx_text *notes, const sx_compare_diff *d,
                                 const int compared[SX_COMPARE_GROUP_COUNT])
{
    const char *sep = NULL;
    for (int g = 0; g < SX_COMPARE_GROUP_COUNT; g++) {
        if (compared[g] && d->group_scale[g] > d->group_peak[g]) {
            if (sep == NULL) {
                sx_text_printf(notes, "peak below the case's kinematic scale S_g (T = %.6g s, "
                               "the longer run's duration), floor F * S_g:", d->duration);
            }
            sx_text_printf(notes, "%s %s (peak %.3g, S_g %.3g %s)", sep ? sep : "",
                           sx_compare_group_name(g), d->group_peak[g], d->group_scale[g],
                           sx_compare_group_unit(g));
            sep = ",";
        }
    }
    if (sep != NULL) {
        sx_text_printf(notes, "\n");
    }
}

/* The finer run (more regular rows; B on a tie) resampled onto the other's regular
 * times inside its span and the window; its own rows outside the other's span kept as
 * they are (so that sx_compare_match_rows counts them: a finer run that goes on after the coarser
 * ends is not silently cut), its stop row kept: *fine_out replaces it in the diff. */
static sx_status resample_finer(const sx_compare_input *in[2], const sx_topology *topo,
                                const sx_compare_diff_options *opt, sx_compare_input *fine_out,
                                sx_result **made, double *est, sx_compare_diff *d, char *err,
                                size_t errlen)
{
    size_t reg[2];
    for (int r = 0; r < 2; r++) {
        reg[r] = in[r]->result->rows - (size_t)in[r]->has_stop_row;
    }
    const int fi = reg[0] > reg[1] ? 0 : 1;
    const sx_result *f = in[fi]->result, *c = in[1 - fi]->result;
    const double lo = f->t[0], hi = f->t[f->rows - 1], tol = opt->time_tol;
    const double stop = in[fi]->has_stop_row ? hi - tol : INFINITY;
    double cspan[2] = {0.0, 0.0};
    sx_compare_window_span(c, opt, cspan);
    double *t = malloc((c->rows + 1) * sizeof *t);
    const size_t n = sx_compare_columns(topo, NULL);
    sx_compare_column *all = calloc(n, sizeof *all);
    if (t == NULL || all == NULL) {
        free(t);
        free(all);
        snprintf(err, errlen, "out of memory");
        return SX_ERR_NOMEM;
    }
    sx_compare_columns(topo, all);
    size_t m = 0;
    for (size_t k = 0; k < reg[1 - fi]; k++) {
        double tk = c->t[k];
        if (tk >= lo - tol && tk <= hi + tol && tk < stop && sx_compare_in_window(opt, tk)) {
            t[m++] = fmin(fmax(tk, lo), hi);
        }
    }
    sx_result *r = NULL, *o = NULL;
    sx_status st = SX_OK;
    if (m == 0) {
        snprintf(err, errlen, "--interpolate: %s has no regular row inside %s's span [%.17g, "
                 "%.17g] s", in[1 - fi]->label, in[fi]->label, lo, hi);
        st = SX_ERR_INPUT;
    } else {
        st = sx_compare_resample(f, topo, in[fi]->present, t, m, &r, est, err, errlen);
    }
    if (st == SX_OK) {
        o = sx_result_create(topo);
        st = o == NULL ? SX_ERR_NOMEM : f->unit_angles ? sx_result_unit_angles_enable(o) : SX_OK;
        st = st == SX_OK ? sx_result_reserve(o, f->rows + m) : st;
        for (size_t k = 0; st == SX_OK && k < reg[fi] && f->t[k] < cspan[0] - tol; k++) {
            st = sx_compare_in_window(opt, f->t[k]) ? sx_compare_row_append(o, f, k, all, n) : SX_OK;
        }
        for (size_t k = 0; st == SX_OK && k < m; k++) {
            st = sx_compare_row_append(o, r, k, all, n);
        }
        for (size_t k = 0; st == SX_OK && k < reg[fi]; k++) {
            if (f->t[k] > cspan[1] + tol && sx_compare_in_window(opt, f->t[k])) {
                st = sx_compare_row_append(o, f, k, all, n);
            }
        }
        if (st == SX_OK && in[fi]->has_stop_row) {
            st = sx_compare_row_append(o, f, f->rows - 1, all, n);
        }
        if (st != SX_OK) {
            snprintf(err, errlen, "out of memory");
        }
    }
    sx_result_destroy(r);
    free(t);
    free(all);
    if (st != SX_OK) {
        sx_result_destroy(o);
        return st;
    }
    *fine_out = *in[fi];
    fine_out->result = o;
    *made = o;
    d->resampled = fi + 1;
    d->resampled_rows = m;
    return SX_OK;
}

/* The options' numbers: tolerances >= 0, the floor in [0, 1], t_min < t_max. */
static sx_status check_options(const sx_compare_diff_options *opt, char *err, size_t errlen)
{
    int bad_abs = 0;
    for (int g = 0; g < SX_COMPARE_GROUP_COUNT; g++) {
        bad_abs |= !isnan(opt->group_abs[g]) && !(opt->group_abs[g] >= 0.0);
    }
    if (!(opt->abs_tol >= 0.0) || !(opt->rel_tol >= 0.0) || !(opt->time_tol >= 0.0) ||
        !(opt->floor_frac >= 0.0 && opt->floor_frac <= 1.0) || bad_abs) {
        snprintf(err, errlen, "tolerances must be >= 0 and the floor in [0, 1] (abs %g, rel %g, "
                 "time %g, floor %g)", opt->abs_tol, opt->rel_tol, opt->time_tol, opt->floor_frac);
        return SX_ERR_INPUT;
    }
    if (!isnan(opt->t_min) && !isnan(opt->t_max) && !(opt->t_min < opt->t_max)) {
        snprintf(err, errlen, "--t-min %g, --t-max %g: expected t_min < t_max", opt->t_min,
                 opt->t_max);
        return SX_ERR_INPUT;
    }
    return SX_OK;
}

/* What the diff records of the two runs as they are: units, rows, the rows outside the
 * window, the duration, the stop rows. */
static void diff_runs(sx_compare_diff *d, const sx_compare_input *const in[2],
                      const sx_compare_diff_options *opt, int units)
{
    const sx_result *a = in[0]->result, *b = in[1]->result;
    d->units = units;
    d->allow_missing = opt->allow_missing;
    for (int r = 0; r < 2; r++) {
        const sx_result *x = in[r]->result;
        for (size_t k = 0; k < x->rows; k++) {
            d->outside_window[r] += !sx_compare_in_window(opt, x->t[k]);
        }
        d->duration = fmax(d->duration, x->t[x->rows - 1] - x->t[0]);
    }
    d->rows_a = a->rows;
    d->rows_b = b->rows;
    d->stop_a = in[0]->has_stop_row;
    d->stop_b = in[1]->has_stop_row;
    d->t_stop_a = a->t[a->rows - 1];
    d->t_stop_b = b->t[b->rows - 1];
    d->theta_stop_a = a->theta[a->rows - 1];
    d->theta_stop_b = b->theta[b->rows - 1];
}

/* The groups' peaks over the matched rows of every column both runs have, selected or
 * not (the floors do not depend on --columns); compared[g]: a selected column of group g
 * is compared. */
static void group_peaks(sx_compare_diff *d, const sx_compare_input *const in[2],
                        const sx_compare_column *all, size_t total,
                        const sx_compare_diff_options *opt, int *compared)
{
    const sx_result *a = in[0]->result, *b = in[1]->result;
    for (size_t c = 0; c < total; c++) {
        if (!has_column(in[0], c) || !has_column(in[1], c) ||
            (all[c].kind == SX_COMPARE_KIND_STOP_TIME && !d->stop_pair)) {
            continue;
        }
        compared[all[c].group] |= sx_compare_glob_match(opt->columns, all[c].name);
        double *peak = &d->group_peak[all[c].group];
        size_t first = all[c].kind == SX_COMPARE_KIND_STOP_TIME ? d->matched - 1 : 0;
        for (size_t k = first; k < d->matched; k++) {
            *peak = fmax(*peak, fmax(fabs(sx_compare_value(a, &all[c], d->pair_a[k])),
                                     fabs(sx_compare_value(b, &all[c], d->pair_b[k]))));
        }
    }
}

/* The notes: the columns each run lacks, the stop rows not compared, the zero quantities. */
static void diff_notes(sx_text *notes, const sx_compare_diff *d,
                       const sx_compare_input *const in[2], const sx_compare_column *all,
                       size_t total, const sx_compare_diff_options *opt, const int *compared)
{
    note_missing(notes, in[0], all, total, opt->columns);
    note_missing(notes, in[1], all, total, opt->columns);
    if (!d->stop_pair && d->stop_a && d->stop_b) {
        sx_text_printf(notes, "the stop rows lie outside --t-min/--t-max: not compared "
                       "(t_stop left out, stop_err nan)\n");
    } else if (!d->stop_pair) {
        sx_text_printf(notes, "no stop row flagged in %s: the stop rows are not compared "
                       "(t_stop left out, stop_err nan)\n",
                       !d->stop_a && !d->stop_b ? "either run"
                       : !d->stop_a           ? in[0]->label
                                              : in[1]->label);
    }
    note_zero_quantities(notes, d, compared);
}

/* The selected columns both runs have, moved to the front of all (their resampling
 * estimates from est); the selected ones a run lacks counted in d->missing_columns
 * (t_stop: a run flags no stop row; left out by the window it is not missing). */
static size_t select_columns(sx_compare_diff *d, const sx_compare_input *const in[2],
                             sx_compare_column *all, size_t total, const double *est,
                             const sx_compare_diff_options *opt)
{
    size_t n = 0;
    for (size_t c = 0; c < total; c++) {
        if (!sx_compare_glob_match(opt->columns, all[c].name)) {
            continue;
        }
        const int is_stop = all[c].kind == SX_COMPARE_KIND_STOP_TIME;
        if (!has_column(in[0], c) || !has_column(in[1], c) ||
            (is_stop && !(d->stop_a && d->stop_b))) {
            d->missing_columns++;
        } else if (!is_stop || d->stop_pair) {
            all[c].interp_est = est[c];
            all[n++] = all[c];
        }
    }
    return n;
}

/* Each selected column's tolerances, floor and statistics; d->pass falls with any that
 * fails. */
static void judge_columns(sx_compare_diff *d, const sx_result *a, const sx_result *b,
                          const sx_compare_diff_options *opt)
{
    for (size_t c = 0; c < d->column_count; c++) {
        sx_compare_column *col = &d->columns[c];
        const sx_compare_tolerance *tol = find_tolerance(opt, col->name);
        col->abs_tol = tol ? tol->abs_tol : d->group_abs[col->group];
        col->rel_tol = tol ? tol->rel_tol : opt->rel_tol;
        /* a tolerance-file entry sizes its own abs for the zero crossings (golden data):
         * the floor of its group's peak alone */
        const double scale = tol ? 0.0 : d->group_scale[col->group];
        col->floor = opt->floor_frac * fmax(d->group_peak[col->group], scale);
        column_stats(a, b, d, col);
        if (!col->pass) {
            d->pass = 0;
            d->failed_columns++;
        }
    }
}

/* The columns of this diff: every column of the topology but the units' own angles that
 * neither run has (runs of equal units); *pres ([2][full]) each run's mask of the kept
 * columns (a unit angle only where the result keeps them), *map their indices in the full
 * list (resample.c's estimates). Compacts all in place; returns the count. */
static size_t diff_column_set(const sx_compare_input *const in[2], sx_compare_column *all,
                              size_t full, unsigned char *pres, size_t *map)
{
    for (int r = 0; r < 2; r++) {
        for (size_t c = 0; c < full; c++) {
            pres[(size_t)r * full + c] = (unsigned char)sx_compare_has_column(
                in[r]->result, in[r]->present, &all[c], c);
        }
    }
    size_t n = 0;
    for (size_t c = 0; c < full; c++) {
        if (all[c].kind == SX_COMPARE_KIND_UNIT_ANGLE && !pres[c] && !pres[full + c]) {
            continue;
        }
        all[n] = all[c];
        pres[n] = pres[c];
        pres[full + n] = pres[full + c];
        map[n++] = c;
    }
    return n;
}

/* The two runs of one mechanism, with rows, and the options' numbers. */
static sx_status check_pair(const sx_compare_input *ina, const sx_compare_input *inb,
                            const sx_topology *topo, const sx_compare_diff_options *opt,
                            char *err, size_t errlen)
{
    const sx_result *a = ina->result, *b = inb->result;
    if (a->units != b->units || a->units != topo->units) {
        snprintf(err, errlen, "%s has %d units, %s has %d; expected the same mechanism",
                 ina->label, a->units, inb->label, b->units);
        return SX_ERR_INPUT;
    }
    if (a->rows < 1 || b->rows < 1) {
        snprintf(err, errlen, "%s has no rows", a->rows < 1 ? ina->label : inb->label);
        return SX_ERR_INPUT;
    }
    return check_options(opt, err, errlen);
}

/* The groups' peaks, absolute floors and kinematic scales, and the notes. */
static void diff_floors(sx_compare_diff *d, const sx_compare_input *const in[2],
                        const sx_compare_column *all, size_t total,
                        const sx_compare_diff_options *opt, sx_text *notes)
{
    d->floor_frac = opt->floor_frac;
    d->rel_tol = opt->rel_tol;
    int compared[SX_COMPARE_GROUP_COUNT] = {0};
    group_peaks(d, in, all, total, opt, compared);
    for (int g = 0; g < SX_COMPARE_GROUP_COUNT; g++) {
        d->group_abs[g] = isnan(opt->group_abs[g]) ? opt->abs_tol : opt->group_abs[g];
    }
    group_scales(d);
    diff_notes(notes, d, in, all, total, opt, compared);
}

sx_status sx_compare_diff_inputs(const sx_compare_input *ina, const sx_compare_input *inb,
                                 const sx_topology *topo, const sx_compare_diff_options *opt,
                                 sx_compare_diff **out, char *err, size_t errlen)
{
    *out = NULL;
    const sx_result *a = ina->result, *b = inb->result;
    sx_status opt_st = check_pair(ina, inb, topo, opt, err, errlen);
    if (opt_st != SX_OK) {
        return opt_st;
    }
    const size_t full = sx_compare_columns(topo, NULL);
    sx_compare_column *all = calloc(full, sizeof *all);
    double *est = calloc(2 * full, sizeof *est); /* [full]: resample.c's, then the kept */
    unsigned char *pres = malloc(2 * full);
    size_t *map = malloc(full * sizeof *map);
    sx_compare_diff *d = calloc(1, sizeof *d);
    if (all == NULL || d == NULL || est == NULL || pres == NULL || map == NULL) {
        free(all);
        free(est);
        free(pres);
        free(map);
        free(d);
        snprintf(err, errlen, "out of memory");
        return SX_ERR_NOMEM;
    }
    sx_compare_columns(topo, all);
    const sx_compare_input *orig[2] = {ina, inb};
    const size_t total = diff_column_set(orig, all, full, pres, map);
    sx_compare_input local[2] = {*ina, *inb};
    local[0].present = pres;
    local[1].present = pres + full;
    const sx_compare_input *in[2] = {&local[0], &local[1]};
    sx_compare_input fine;
    sx_result *made = NULL;
    sx_text notes = {0};
    sx_status st = check_run(in[0], all, total, err, errlen);
    st = st == SX_OK ? check_run(in[1], all, total, err, errlen) : st;
    st = st == SX_OK ? check_globs("--columns", opt->columns, all, total, err, errlen) : st;
    st = st == SX_OK ? check_required(in, all, total, opt->require, err, errlen) : st;
    st = st == SX_OK ? check_tolerances(opt, all, total, err, errlen) : st;
    diff_runs(d, in, opt, topo->units);
    for (size_t c = 0; c < 2 * full; c++) {
        est[c] = NAN;
    }
    if (st == SX_OK && opt->interpolate) {
        st = resample_finer(orig, topo, opt, &fine, &made, est, d, err, errlen);
        if (st == SX_OK) {
            fine.present = local[d->resampled - 1].present;
            in[d->resampled - 1] = &fine;
            sx_text_printf(&notes, "%s resampled (GSL cspline) onto %zu times of %s\n",
                           in[d->resampled - 1]->label, d->resampled_rows,
                           in[2 - d->resampled]->label);
        }
    }
    a = in[0]->result;
    b = in[1]->result;
    if (st == SX_OK) {
        st = sx_compare_match_rows(in[0], in[1], opt, d, err, errlen);
    }
    if (st == SX_OK) {
        diff_floors(d, in, all, total, opt, &notes);
        for (size_t c = 0; c < total; c++) {
            est[full + c] = est[map[c]];
        }
        size_t n = select_columns(d, in, all, total, est + full, opt);
        d->columns = all;
        d->column_count = n;
        all = NULL;
        if (n == 0) {
            snprintf(err, errlen, "%s and %s have no selected column in common", in[0]->label,
                     in[1]->label);
            st = SX_ERR_INPUT;
        }
    }
    free(all);
    free(est);
    free(pres);
    free(map);
    d->notes = notes.s;
    if (notes.failed && st == SX_OK) {
        snprintf(err, errlen, "out of memory");
        st = SX_ERR_NOMEM;
    }
    if (st != SX_OK) {
        sx_result_destroy(made);
        sx_compare_diff_destroy(d);
        return st;
    }
    /* What was asked for and not compared fails the diff. */
    d->pass = d->not_compared[0] == 0 && d->not_compared[1] == 0 &&
              (d->missing_columns == 0 || opt->allow_missing);
    judge_columns(d, a, b, opt);
    sx_result_destroy(made);
    *out = d;
    return SX_OK;
}

sx_status sx_compare_diff_results(const sx_result *a, const sx_result *b,
                                  const sx_topology *topo, const sx_compare_diff_options *opt,
                                  sx_compare_diff **out, char *err, size_t errlen)
{
    const sx_compare_input ia = {a, NULL, 1, "run A", NULL}, ib = {b, NULL, 1, "run B", NULL};
    return sx_compare_diff_inputs(&ia, &ib, topo, opt, out, err, errlen);
}

sx_status sx_compare_diff_dirs(const char *dir_a, const char *dir_b,
                               const sx_compare_diff_options *opt, sx_compare_diff **out,
                               char *err, size_t errlen)
{
    *out = NULL;
    /* The unit count N (one rule with compare --external): --units N; else that of a
     * result of ours (its headers say it exactly); else the largest either run's columns
     * name. A run naming more units than N is bad input, one naming fewer a run with
     * the columns of some units only (the others missing). */
    const char *dirs[2] = {dir_a, dir_b};
    int u[2], own[2];
    char file[2][4200];
    for (int k = 0; k < 2; k++) {
        u[k] = sx_compare_run_units(dirs[k], &own[k], file[k], sizeof file[k]);
    }
    if (opt->units < 0 || opt->units > DIFF_MAX_UNITS) {
        snprintf(err, errlen, "--units %d: expected 1 to %d", opt->units, DIFF_MAX_UNITS);
        return SX_ERR_INPUT;
    }
    if (opt->units == 0 && own[0] && own[1] && u[0] != u[1]) {
        snprintf(err, errlen, "%s has %d units, %s has %d; expected the same mechanism", dir_a,
                 u[0], dir_b, u[1]);
        return SX_ERR_INPUT;
    }
    const int units = opt->units > 0 ? opt->units
                      : own[0]       ? u[0]
                      : own[1]       ? u[1]
                                     : (u[0] > u[1] ? u[0] : u[1] > 0 ? u[1] : 1);
    const char *source = opt->units > 0 ? "--units" : own[0] ? dir_a : own[1] ? dir_b : NULL;
    for (int k = 0; k < 2; k++) {
        if (own[k] && u[k] != units) {
            snprintf(err, errlen, "%s: a result of %d units; expected %d (%s%s)", dirs[k], u[k],
                     units, opt->units > 0 ? "" : "as ", source);
            return SX_ERR_INPUT;
        }
        if (u[k] > units) {
            snprintf(err, errlen, "%s: %d units (%s names k_%d); expected %d (%s%s)", dirs[k],
                     u[k], file[k], u[k], units, opt->units > 0 ? "" : "as ", source);
            return SX_ERR_INPUT;
        }
    }
    sx_topology *topo = sx_topology_create(units);
    const size_t n = topo != NULL ? sx_compare_columns(topo, NULL) : 0;
    unsigned char *present = topo != NULL ? malloc(2 * n) : NULL;
    if (present == NULL) {
        sx_topology_destroy(topo);
        snprintf(err, errlen, "out of memory");
        return SX_ERR_NOMEM;
    }
    sx_result *r[2] = {NULL, NULL};
    char extra[2][1024];
    sx_compare_input in[2];
    sx_status st = SX_OK;
    for (int k = 0; k < 2 && st == SX_OK; k++) {
        int stop = 0;
        st = sx_compare_foreign_read(dirs[k], topo, &r[k], present + k * n, &stop, extra[k],
                                     sizeof extra[k], err, errlen);
        in[k] = (sx_compare_input){r[k], present + k * n, stop, dirs[k], extra[k]};
    }
    if (st == SX_OK) {
        st = sx_compare_diff_inputs(&in[0], &in[1], topo, opt, out, err, errlen);
    }
    sx_result_destroy(r[0]);
    sx_result_destroy(r[1]);
    sx_topology_destroy(topo);
    free(present);
    return st;
}

const sx_compare_column *sx_compare_diff_find(const sx_compare_diff *d, const char *name)
{
    for (size_t c = 0; c < d->column_count; c++) {
        if (strcmp(d->columns[c].name, name) == 0) {
            return &d->columns[c];
        }
    }
    return NULL;
}

static int by_ratio_desc(const void *x, const void *y)
{
    const sx_compare_column *a = *(const sx_compare_column *const *)x;
    const sx_compare_column *b = *(const sx_compare_column *const *)y;
    if (a->worst_ratio != b->worst_ratio) {
        return a->worst_ratio < b->worst_ratio ? 1 : -1;
    }
    if (a->max_rel_peak != b->max_rel_peak) {
        return a->max_rel_peak < b->max_rel_peak ? 1 : -1;
    }
    return strcmp(a->name, b->name);
}

/* "A" / "B" and the other's label for the summary lines. */
static const char *const run_names[2] = {"A", "B"};

/* The summary lines of what was not compared and what was left out (allowed). */
static void print_coverage(const sx_compare_diff *d, FILE *out)
{
    for (int r = 0; r < 2; r++) {
        const char *me = run_names[r], *other = run_names[1 - r];
        if (d->not_compared[r] == 0) {
            continue;
        }
        const double *span = d->span_t[1 - r], *t = d->not_compared_t[r];
        const int after = t[0] >= span[1];
        fprintf(out,
                "not compared: %zu rows of %s, t = %.10g .. %.10g s, %s %s's %s row (t = %.10g "
                "s)%s: narrow the comparison with %s %.10g%s\n",
                d->not_compared[r], me, t[0], t[1], after ? "after" : "before", other,
                after ? "last" : "first", after ? span[1] : span[0],
                after && d->stop_pair ? " and t_stop is not selected" : "",
                after ? "--t-max" : "--t-min", after ? span[1] : span[0],
                r == 0 ? " (or --subset: B holds a subset of A's times)" : "");
    }
    if (d->missing_columns > 0) {
        fprintf(out, "%s: %zu selected columns that a run lacks (notes below)%s\n",
                d->allow_missing ? "left out (--allow-missing)" : "not compared",
                d->missing_columns,
                d->allow_missing ? ""
                                 : ": deselect them with --columns, or compare the columns "
                                   "both runs have with --allow-missing");
    }
    const size_t allowed[4][2] = {{d->finer[0], d->finer[1]},
                                  {d->after_stop[0], d->after_stop[1]},
                                  {d->subset_outside[0], d->subset_outside[1]},
                                  {d->outside_window[0], d->outside_window[1]}};
    const char *const why[4] = {"between the other's rows (the finer run)",
                                "after the other's stop (t_stop compares the stop times)",
                                "outside B's span (--subset)", "outside --t-min/--t-max"};
    const char *sep = "left out:";
    for (int k = 0; k < 4; k++) {
        if (allowed[k][0] + allowed[k][1] == 0) {
            continue;
        }
        fprintf(out, "%s %zu + %zu rows %s", sep, allowed[k][0], allowed[k][1], why[k]);
        sep = ";";
    }
    if (sep[0] == ';') {
        fputc('\n', out);
    }
}

void sx_compare_diff_print(const sx_compare_diff *d, FILE *out, size_t top)
{
    const size_t rows_out = d->not_compared[0] + d->not_compared[1];
    const size_t cols_out = d->allow_missing ? 0 : d->missing_columns;
    fprintf(out, "%s: %zu of %zu columns out of tolerance; %zu matched rows (A %zu rows, B %zu "
            "rows)", d->pass ? "PASS" : "FAIL", d->failed_columns, d->column_count, d->matched,
            d->rows_a, d->rows_b);
    if (rows_out > 0 || cols_out > 0) {
        fprintf(out, "; NOT COMPARED:");
        if (rows_out > 0) {
            fprintf(out, " %zu rows (A %zu, B %zu) outside the other run's span", rows_out,
                    d->not_compared[0], d->not_compared[1]);
        }
        if (cols_out > 0) {
            fprintf(out, "%s %zu columns a run lacks", rows_out > 0 ? "," : "", cols_out);
        }
    }
    fputc('\n', out);
    print_coverage(d, out);
    if (d->stop_pair) {
        fprintf(out,
                "stop: A t = %.10g theta = %.10g, B t = %.10g theta = %.10g, dt_stop = %.3e s\n",
                d->t_stop_a, d->theta_stop_a, d->t_stop_b, d->theta_stop_b,
                d->t_stop_b - d->t_stop_a);
    } else {
        fprintf(out, "stop: not compared (A %s, B %s); last rows A t = %.10g, B t = %.10g\n",
                d->stop_a ? "flags its stop row" : "flags none",
                d->stop_b ? "flags its stop row" : "flags none", d->t_stop_a, d->t_stop_b);
    }
    for (const char *p = d->notes; p != NULL && *p;) {
        size_t len = strcspn(p, "\n");
        fprintf(out, "note: %.*s\n", (int)len, p);
        p += len + (p[len] == '\n');
    }
    if (top == 0) {
        return;
    }
    fprintf(out, "verdict: |a-b| <= max(ABS_g, R * max(|a|, |b|, F * max(P_g, S_g))), R = %g, "
            "F = %g\n", d->rel_tol, d->floor_frac);
    fprintf(out, "floors F * max(P_g, S_g):");
    for (int g = 0; g < SX_COMPARE_GROUP_COUNT; g++) {
        fprintf(out, " %s %.3g %s%s", sx_compare_group_name(g),
                d->floor_frac * fmax(d->group_peak[g], d->group_scale[g]), sx_compare_group_unit(g),
                g + 1 < SX_COMPARE_GROUP_COUNT ? "," : "\n");
    }
    fprintf(out, "ABS_g (tolerance-file entries aside):");
    for (int g = 0; g < SX_COMPARE_GROUP_COUNT; g++) {
        fprintf(out, " %s %.3g %s%s", sx_compare_group_name(g), d->group_abs[g], sx_compare_group_unit(g),
                g + 1 < SX_COMPARE_GROUP_COUNT ? "," : "\n");
    }
    const sx_compare_column **order = malloc(d->column_count * sizeof *order);
    if (order == NULL) {
        return;
    }
    for (size_t c = 0; c < d->column_count; c++) {
        order[c] = &d->columns[c];
    }
    qsort(order, d->column_count, sizeof *order, by_ratio_desc);
    if (top > d->column_count) {
        top = d->column_count;
    }
    fprintf(out, "%-12s %-4s %10s %10s %9s %9s %10s %10s %10s %9s %6s%s\n", "column", "ok",
            "max_abs", "rel_peak", "t_max", "theta_max", "rms", "stop_err", "peak", "ratio",
            "fails", d->resampled ? "     interp" : "");
    for (size_t k = 0; k < top; k++) {
        const sx_compare_column *c = order[k];
        fprintf(out, "%-12s %-4s %10.3e %10.3e %9.5f %9.5f %10.3e %10.3e %10.3e %9.3g %6zu",
                c->name, c->pass ? "ok" : "FAIL", c->max_abs, c->max_rel_peak, c->max_t,
                c->max_theta, c->rms, c->stop_err, c->peak, c->worst_ratio, c->fail_count);
        if (d->resampled) {
            fprintf(out, " %10.3e", c->interp_est);
        }
        fputc('\n', out);
    }
    free(order);
}

sx_status sx_compare_diff_write_csv(const sx_compare_diff *d, const char *dir, const char *name,
                                    char *err, size_t errlen)
{
    sx_text b = {0};
    sx_text_printf(&b, "column,file,max_abs,t_at_max,theta_at_max,peak,max_rel_peak,rms,"
                       "stop_err,abs_tol,rel_tol,floor,worst_ratio,fail_count,pass,"
                       "interp_est\n");
    for (size_t c = 0; c < d->column_count; c++) {
        const sx_compare_column *col = &d->columns[c];
        const double v[12] = {col->max_abs, col->max_t, col->max_theta, col->peak,
                              col->max_rel_peak, col->rms, col->stop_err, col->abs_tol,
                              col->rel_tol, col->floor, col->worst_ratio, col->interp_est};
        char num[12][32]; /* the shortest text that reads back, as every other CSV */
        for (int k = 0; k < 12; k++) {
            sx_format_double(v[k], num[k], sizeof num[k]);
        }
        sx_text_printf(&b, "%s,%s,%s,%s,%s,%s,%s,%s,%s,%s,%s,%s,%s,%zu,%d,%s\n", col->name,
                       sx_result_file_names[col->file], num[0], num[1], num[2], num[3], num[4],
                       num[5], num[6], num[7], num[8], num[9], num[10], col->fail_count,
                       col->pass, num[11]);
    }
    return sx_text_write(&b, dir, name, err, errlen);
}

sx_status sx_compare_tolerances_read(const char *path, sx_compare_tolerance **out, size_t *count,
                                     char *err, size_t errlen)
{
    *out = NULL;
    *count = 0;
    FILE *f = fopen(path, "r");
    if (f == NULL) {
        snprintf(err, errlen, "%s:0: cannot open tolerance file", path);
        return SX_ERR_INPUT;
    }
    char line[512];
    int lineno = 0, header = 0;
    size_t cap = 0, n = 0;
    sx_compare_tolerance *tol = NULL;
    sx_status st = SX_OK;
    while (fgets(line, sizeof line, f) != NULL) {
        lineno++;
        line[strcspn(line, "\r\n")] = '\0';
        const char *p = line + strspn(line, " \t");
        if (*p == '\0' || *p == '#') {
            continue;
        }
        if (!header) {
            if (strcmp(p, "column,abs,rel") != 0) {
                snprintf(err, errlen, "%s:%d: expected the header 'column,abs,rel'", path,
                         lineno);
                st = SX_ERR_INPUT;
                break;
            }
            header = 1;
            continue;
        }
        char glob[128];
        double abs_tol = 0.0, rel_tol = 0.0;
        char tail = 0;
        if (sscanf(p, "%127[^,],%lf,%lf %c", glob, &abs_tol, &rel_tol, &tail) != 3 ||
            !(abs_tol >= 0.0) || !(rel_tol >= 0.0) || !isfinite(abs_tol) || !isfinite(rel_tol) ||
            strlen(glob) >= sizeof tol->glob) {
            snprintf(err, errlen, "%s:%d: expected GLOB,ABS,REL with ABS, REL >= 0, got '%s'",
                     path, lineno, p);
            st = SX_ERR_INPUT;
            break;
        }
        if (n == cap) {
            cap = cap ? 2 * cap : 16;
            sx_compare_tolerance *nt = realloc(tol, cap * sizeof *nt);
            if (nt == NULL) {
                snprintf(err, errlen, "out of memory");
                st = SX_ERR_NOMEM;
                break;
            }
            tol = nt;
        }
        memcpy(tol[n].glob, glob, strlen(glob) + 1); /* length checked above */
        tol[n].abs_tol = abs_tol;
        tol[n].rel_tol = rel_tol;
        tol[n].line = lineno;
        n++;
    }
    fclose(f);
    if (st == SX_OK && !header) {
        snprintf(err, errlen, "%s:%d: no header 'column,abs,rel'", path, lineno);
        st = SX_ERR_INPUT;
    }
    if (st != SX_OK) {
        free(tol);
        return st;
    }
    *out = tol;
    *count = n;
    return SX_OK;
}
