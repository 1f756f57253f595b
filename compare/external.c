/* external.c -- a foreign run (another tool's result directory) as one more model of
 * the study: read with the tolerant reader (sx_compare_foreign_read: any column order,
 * comments, absent columns NaN, the stop row only where flagged), its cost from its
 * summary.json when it has one, and brought onto common times with a run of ours
 * (sx_compare_external_align: the same grid, or GSL's cubic spline, as diff
 * --interpolate). */
#include "diff_internal.h"
#include "models.h"

#include <cjson/cJSON.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
/* summary.json's wall_time_s.solve and steps.taken; NaN and -1 when absent. */
static void read_cost(const char *dir, double *wall, long *steps)
{
    *wall = NAN;
    *steps = -1;
    char path[4200];
    snprintf(path, sizeof path, "%.4000s/%s", dir, SX_SUMMARY_FILE);
    FILE *f = fopen(path, "rb");
    if (f == NULL) {
        return;
    }
    char *text = NULL;
    size_t len = 0, cap = 0;
    for (;;) {
        if (len + 4096 + 1 > cap) {
            cap = 2 * cap + 8192;
            char *p = realloc(text, cap);
            if (p == NULL) {
                break;
            }
            text = p;
        }
        size_t n = fread(text + len, 1, 4096, f);
        len += n;
        if (n == 0) {
            break;
        }
    }
    fclose(f);
    if (text == NULL) {
        return;
    }
    text[len < cap ? len : cap - 1] = '\0';
    cJSON *o = cJSON_Parse(text);
    free(text);
    const cJSON *w = cJSON_GetObjectItemCaseSensitive(cJSON_GetObjectItemCaseSensitive(o, "wall_time_s"), "solve");
    const cJSON *s = cJSON_GetObjectItemCaseSensitive(cJSON_GetObjectItemCaseSensitive(o, "steps"), "taken");
    if (cJSON_IsNumber(w)) {
        *wall = w->valuedouble;
    }
    if (cJSON_IsNumber(s)) {
        *steps = (long)s->valuedouble;
    }
    cJSON_Delete(o);
}

/* present[c] = 1 where r's first row has a value (the columns a run of ours or a caller's
 * result in memory has; absent ones are NaN throughout). */
static void present_of(const sx_result *r, const sx_compare_column *all, size_t n,
                       unsigned char *present)
{
    for (size_t c = 0; c < n; c++) {
        present[c] = all[c].kind != SX_COMPARE_KIND_STOP_TIME && r->rows > 0 &&
                     !isnan(sx_compare_value(r, &all[c], 0));
    }
}

void sx_compare_external_free(sx_compare_external *x)
{
    sx_result_destroy(x->owned);
    free(x->present);
    memset(x, 0, sizeof *x);
}

sx_status sx_compare_external_read(const char *dir, const char *label, const sx_topology *topo,
                                   sx_compare_external *x, char *err, size_t errlen)
{
    memset(x, 0, sizeof *x);
    const size_t n = sx_compare_columns(topo, NULL);
    x->present = calloc(n, 1);
    if (x->present == NULL) {
        snprintf(err, errlen, "out of memory");
        return SX_ERR_NOMEM;
    }
    char file[4200];
    int units = sx_compare_run_units(dir, NULL, file, sizeof file); /* the rule of diff */
    if (units > topo->units) { /* fewer is fine: a run with some units' columns */
        snprintf(err, errlen, "--external %s: %d units, the case has %d (%s names k_%d)", dir,
                 units, topo->units, file[0] ? file : dir, units);
        sx_compare_external_free(x);
        return SX_ERR_INPUT;
    }
    char msg[SX_ERRLEN];
    sx_status st = sx_compare_foreign_read(dir, topo, &x->owned, x->present, &x->has_stop_row,
                                           x->extra, sizeof x->extra, msg, sizeof msg);
    if (st != SX_OK) {
        snprintf(err, errlen, "--external %s: %s", dir, msg);
        sx_compare_external_free(x);
        return st == SX_ERR_IO ? SX_ERR_INPUT : st;
    }
    x->run = x->owned;
    sx_compare_external_info(x->run, label, dir, &x->info);
    x->info.stopped_at_theta = x->has_stop_row;
    if (!x->has_stop_row) {
        x->info.t_stop = NAN;
    }
    read_cost(dir, &x->info.wall_time_s, &x->info.steps);
    return SX_OK;
}

sx_status sx_compare_external_of(const sx_result *r, const char *label, const sx_topology *topo,
                                 sx_compare_external *x, char *err, size_t errlen)
{
    memset(x, 0, sizeof *x);
    const size_t n = sx_compare_columns(topo, NULL);
    sx_compare_column *all = calloc(n, sizeof *all);
    x->present = calloc(n, 1);
    if (all == NULL || x->present == NULL || r->units != topo->units) {
        snprintf(err, errlen, r->units != topo->units ? "--external: %d units, the case has %d"
                                                      : "out of memory",
                 r->units, topo->units);
        free(all);
        sx_compare_external_free(x);
        return r->units != topo->units ? SX_ERR_INPUT : SX_ERR_NOMEM;
    }
    sx_compare_columns(topo, all);
    present_of(r, all, n, x->present);
    free(all);
    x->run = r;
    x->has_stop_row = 1; /* a result of ours ends with its stop row */
    sx_compare_external_info(r, label, NULL, &x->info);
    return SX_OK;
}

/* A new result of rows idx[0..m) of r. */
static sx_result *pick_rows(const sx_result *r, const size_t *idx, size_t m,
                            const sx_topology *topo, const sx_compare_column *all, size_t n)
{
    double *t = calloc(m ? m : 1, sizeof *t);
    for (size_t k = 0; t != NULL && k < m; k++) {
        t[k] = r->t[idx[k]];
    }
    sx_result *o = t != NULL ? sx_compare_nan_result(topo, t, m, r->unit_angles) : NULL;
    free(t);
    for (size_t k = 0; o != NULL && k < m; k++) {
        for (size_t c = 0; c < n; c++) {
            double *v = sx_compare_slot(o, &all[c], k);
            if (v != NULL) {
                *v = sx_compare_value(r, &all[c], idx[k]);
            }
        }
    }
    return o;
}

/* The study's quantity of a stored column (-1: none, e.g. a magnitude or prism_x). */
static int column_quantity(const sx_compare_column *c)
{
    switch (c->kind) {
    case SX_COMPARE_KIND_THETA:
        return SX_COMPARE_Q_THETA;
    case SX_COMPARE_KIND_OMEGA:
        return SX_COMPARE_Q_OMEGA;
    case SX_COMPARE_KIND_DELTA:
        return SX_COMPARE_Q_DELTA;
    case SX_COMPARE_KIND_HINGE:
        return SX_COMPARE_Q_POSITION + c->field / 2; /* x y, vx vy, ax ay */
    case SX_COMPARE_KIND_FORCE:
        return c->field == SX_FORCE_MAG ? -1 : SX_COMPARE_Q_FORCE;
    case SX_COMPARE_KIND_DRIVE:
        return SX_COMPARE_Q_DRIVE;
    case SX_COMPARE_KIND_BASE:
        return c->field == SX_BASE_MZ ? SX_COMPARE_Q_BASE_MOMENT : SX_COMPARE_Q_BASE_FORCE;
    default:
        return -1;
    }
}

#define ALIGN_TOL 1e-9 /* s: rows at the same time (the study's and the diff's default) */

/* The same grid (SX_ALIGN_SAME): ref's rows idx[k] and x's rows tt[k] (as doubles) of
 * the m pairs picked into *a, *b; al->left_out the reference rows after x's end. */
static sx_status align_same(const sx_result *ref, const sx_compare_external *x,
                            const sx_topology *topo, const sx_compare_column *all, size_t n,
                            const double *tt, const size_t *idx, size_t m, sx_result **a,
                            sx_result **b, sx_compare_alignment *al, char *err, size_t errlen)
{
    const sx_result *e = x->run;
    const size_t nr = ref->rows;
    const double r_end = ref->t[nr - 1], e_end = e->t[e->rows - 1];
    for (size_t k = 0; k + 1 < nr; k++) {
        al->left_out += ref->t[k] > e_end + ALIGN_TOL;
    }
    size_t *jdx = calloc(m ? m : 1, sizeof *jdx);
    for (size_t k = 0; jdx != NULL && k < m; k++) {
        jdx[k] = (size_t)tt[k];
    }
    *a = jdx != NULL ? pick_rows(ref, idx, m, topo, all, n) : NULL;
    *b = jdx != NULL ? pick_rows(e, jdx, m, topo, all, n) : NULL;
    free(jdx);
    sx_status st = *a != NULL && *b != NULL ? SX_OK : SX_ERR_NOMEM;
    if (st != SX_OK) {
        snprintf(err, errlen, "out of memory");
    } else if (m == 0 && !x->has_stop_row) {
        snprintf(err, errlen, "no row before the reference's stop (t = %.17g s)", r_end);
        st = SX_ERR_INPUT;
    }
    return st;
}

/* Another grid: the finer run resampled onto the coarser's regular times inside its span
 * (its last row a knot, stop row or not): the foreign run when it is as fine as the
 * reference, else the reference (smooth and accurate) onto the foreign times; *m the
 * times compared, al->estimate the resampling's estimate per quantity. */
static sx_status align_resampled(const sx_result *ref, const sx_compare_external *x,
                                 const sx_topology *topo, const sx_compare_column *all, size_t n,
                                 double *tt, size_t *idx, size_t *m_out, unsigned char *ref_present,
                                 double *est, sx_result **a, sx_result **b,
                                 sx_compare_alignment *al, char *err, size_t errlen)
{
    const sx_result *e = x->run;
    const size_t nr = ref->rows, ne = e->rows, ner = ne - (size_t)(x->has_stop_row && ne > 0);
    const int ext_fine = al->mode == SX_ALIGN_EXT_RESAMPLED;
    const sx_result *fine = ext_fine ? e : ref, *coarse = ext_fine ? ref : e;
    const size_t nc = ext_fine ? nr - 1 : ner;
    const double lo = fine->t[0], hi = fine->t[fine->rows - 1];
    size_t m = 0;
    al->left_out = 0;
    for (size_t k = 0; k < nc; k++) {
        double tk = coarse->t[k];
        if (tk >= lo - ALIGN_TOL && tk <= hi + ALIGN_TOL && (m == 0 || tk > tt[m - 1])) {
            tt[m] = fmin(fmax(tk, lo), hi);
            idx[m++] = k;
        } else {
            al->left_out++;
        }
    }
    sx_result *r = NULL;
    sx_status st = SX_OK;
    if (m == 0) {
        snprintf(err, errlen, "no sample time of %s inside %s's span [%.17g, %.17g] s",
                 ext_fine ? "the reference" : "the run", ext_fine ? "the run" : "the reference",
                 lo, hi);
        st = SX_ERR_INPUT;
    } else {
        if (!ext_fine) {
            present_of(ref, all, n, ref_present);
        }
        st = sx_compare_resample(fine, topo, ext_fine ? x->present : ref_present, tt, m, &r,
                                 est, err, errlen);
    }
    sx_result *picked = st == SX_OK ? pick_rows(coarse, idx, m, topo, all, n) : NULL;
    if (st == SX_OK && picked == NULL) {
        snprintf(err, errlen, "out of memory");
        st = SX_ERR_NOMEM;
    }
    *a = ext_fine ? picked : r;
    *b = ext_fine ? r : picked;
    for (size_t c = 0; st == SX_OK && c < n; c++) {
        int q = column_quantity(&all[c]);
        if (q >= 0 && !isnan(est[c])) {
            al->estimate[q] = isnan(al->estimate[q]) ? est[c] : fmax(al->estimate[q], est[c]);
        }
    }
    *m_out = m;
    return st;
}

sx_status sx_compare_external_align(const sx_result *ref, const sx_compare_external *x,
                                    const sx_topology *topo, sx_result **a, sx_result **b,
                                    sx_compare_alignment *al, char *err, size_t errlen)
{
    *a = *b = NULL;
    memset(al, 0, sizeof *al);
    for (int q = 0; q < SX_COMPARE_Q_COUNT; q++) {
        al->estimate[q] = NAN;
    }
    const sx_result *e = x->run;
    const size_t nr = ref->rows, ne = e->rows, ner = ne - (size_t)(x->has_stop_row && ne > 0);
    if (nr < 3 || ner < 1) {
        snprintf(err, errlen, "%zu and %zu rows: too few to compare", nr, ne);
        return SX_ERR_INPUT;
    }
    const size_t n = sx_compare_columns(topo, NULL);
    sx_compare_column *all = calloc(n, sizeof *all);
    unsigned char *ref_present = calloc(n, 1);
    double *est = calloc(n, sizeof *est);
    double *tt = malloc((nr + ne) * sizeof *tt);
    size_t *idx = malloc((nr + ne) * sizeof *idx);
    sx_status st = all && ref_present && est && tt && idx ? SX_OK : SX_ERR_NOMEM;
    if (st != SX_OK) {
        snprintf(err, errlen, "out of memory");
        goto done;
    }
    sx_compare_columns(topo, all);
    const double r_end = ref->t[nr - 1];
    al->h_ref = (ref->t[nr - 2] - ref->t[0]) / (double)(nr - 2);
    /* the last row left out (a stop row, flagged or not, falls between grid times) */
    al->h_ext = ne > 2 ? (e->t[ne - 2] - e->t[0]) / (double)(ne - 2) : NAN;
    /* the same grid: each regular row of x at a regular time of ref or after ref's stop */
    size_t m = 0, i = 0;
    al->mode = SX_ALIGN_SAME;
    for (size_t j = 0; j < ner; j++) {
        while (i + 1 < nr && ref->t[i] < e->t[j] - ALIGN_TOL) {
            i++;
        }
        if (i + 1 < nr && fabs(ref->t[i] - e->t[j]) <= ALIGN_TOL) {
            tt[m] = (double)j; /* x's row, ref's in idx */
            idx[m++] = i++;
        } else if (e->t[j] >= r_end - ALIGN_TOL) {
            continue; /* after ref's stop: no time of ref there */
        } else {
            al->mode = al->h_ext > al->h_ref * (1.0 + 1e-6) ? SX_ALIGN_REF_RESAMPLED
                                                           : SX_ALIGN_EXT_RESAMPLED;
            break;
        }
    }
    if (al->mode == SX_ALIGN_SAME) {
        st = align_same(ref, x, topo, all, n, tt, idx, m, a, b, al, err, errlen);
    } else {
        st = align_resampled(ref, x, topo, all, n, tt, idx, &m, ref_present, est, a, b, al, err,
                             errlen);
    }
    al->compared = m;
    if (st == SX_OK && x->has_stop_row) { /* the stop instants paired */
        st = sx_compare_row_append(*a, ref, nr - 1, all, n);
        st = st == SX_OK ? sx_compare_row_append(*b, e, ne - 1, all, n) : st;
        al->stop_pair = 1;
        if (st != SX_OK) {
            snprintf(err, errlen, "out of memory");
        }
    }
done:
    if (st != SX_OK) {
        sx_result_destroy(*a);
        sx_result_destroy(*b);
        *a = *b = NULL;
    }
    free(all);
    free(ref_present);
    free(est);
    free(tt);
    free(idx);
    return st;
}

void sx_compare_external_info(const sx_result *r, const char *label, const char *dir,
                              sx_compare_run_info *info)
{
    memset(info, 0, sizeof *info);
    if (label == NULL || label[0] == '\0') { /* the directory's own name */
        size_t n = dir != NULL ? strlen(dir) : 0;
        while (n > 1 && dir[n - 1] == '/') {
            n--;
        }
        size_t b = n;
        while (b > 0 && dir[b - 1] != '/') {
            b--;
        }
        snprintf(info->label, sizeof info->label, "%.*s", (int)(n - b), n > 0 ? dir + b : "");
        if (info->label[0] == '\0') {
            snprintf(info->label, sizeof info->label, "external");
        }
    } else {
        snprintf(info->label, sizeof info->label, "%s", label);
    }
    info->t_stop = r->rows > 0 ? r->t[r->rows - 1] : NAN;
    info->stopped_at_theta = 1;
    info->constraint_separation = info->energy_residual = info->wall_time_s = NAN;
    info->steps = -1;
    snprintf(info->settings, sizeof info->settings, "external run %.100s",
             dir != NULL ? dir : "(in memory)");
}

/* "1.2e-05" or "n/a" */
static const char *num(double v, char *buf, size_t len)
{
    snprintf(buf, len, isnan(v) ? "n/a" : "%.3e", v);
    return buf;
}

/* The notes' columns: how many of ours it has, the quantities absent or partly there,
 * the columns it lacks by file, its extra ones. */
static void notes_columns(sx_text *t, const sx_compare_external *x, const sx_compare_column *all,
                          size_t n)
{
    size_t have[SX_COMPARE_Q_COUNT] = {0}, total[SX_COMPARE_Q_COUNT] = {0}, got = 0, stored = 0;
    for (size_t c = 0; c < n; c++) {
        int q = column_quantity(&all[c]);
        if (q >= 0) {
            total[q]++;
            have[q] += x->present[c];
            stored++;
            got += x->present[c];
        }
    }
    sx_text_printf(t, "- Columns: %zu of the %zu of ours", got, stored);
    const char *sep = ". Absent (n/a in every table):";
    for (int q = 0; q < SX_COMPARE_Q_COUNT; q++) {
        if (have[q] == 0) {
            sx_text_printf(t, "%s %s", sep, sx_compare_quantity_name((sx_compare_quantity)q));
            sep = ",";
        }
    }
    sep = ". Partly there (the columns it has compared):";
    for (int q = 0; q < SX_COMPARE_Q_COUNT; q++) {
        if (have[q] > 0 && have[q] < total[q]) {
            sx_text_printf(t, "%s %s %zu of %zu", sep,
                           sx_compare_quantity_name((sx_compare_quantity)q), have[q], total[q]);
            sep = ",";
        }
    }
    sx_text_printf(t, ".\n");
    sx_text lack = {0}; /* by file, as diff's notes list them */
    for (int f = 0; f < SX_RESULT_FILES; f++) {
        sx_text one = {0};
        if (sx_compare_missing_in_file(&one, x->present, all, n, NULL, f) > 0) {
            sx_text_printf(&lack, "%s%s", lack.len > 0 ? "; " : "", one.s ? one.s : "");
        }
        lack.failed |= one.failed;
        free(one.s);
    }
    sx_text_printf(t, "- Columns it does not have (n/a, not compared): %s.\n",
                   lack.len > 0 && lack.s != NULL ? lack.s : "none");
    t->failed |= lack.failed;
    free(lack.s);
    sx_text_printf(t, "- Extra columns (no name of ours, not compared): %s.\n",
                   x->extra[0] ? x->extra : "none");
}

/* The notes' stop row and grid: how the run was brought onto common times. */
static void notes_grid(sx_text *t, const sx_compare_external *x, const sx_compare_alignment *al)
{
    const double t_last = x->run->t[x->run->rows - 1];
    if (x->has_stop_row) {
        sx_text_printf(t, "- Stop row: its last row (t = %.10g s) is flagged as its stop "
                           "instant, paired with the reference's.\n", t_last);
    } else {
        sx_text_printf(t, "- Stop row: none flagged (a run of another tool flags its last row "
                           "with `summary.json` `{\"stop\": {\"t\": T}}`): its last row (t = "
                           "%.10g s) is an ordinary row; the stop-row figures (t_stop err, "
                           "the errors at the stop) are n/a.\n", t_last);
    }
    if (al->mode == SX_ALIGN_SAME) {
        sx_text_printf(t, "- Grid: the reference's sample times; %zu rows compared at common "
                           "times", al->compared);
    } else if (al->mode == SX_ALIGN_EXT_RESAMPLED) {
        sx_text_printf(t, "- Grid: another one (every %.6g s; the reference's: %.6g s): the "
                           "run resampled onto the reference's %zu sample times inside its "
                           "span by GSL's cubic spline (as `diff --interpolate`)",
                       al->h_ext, al->h_ref, al->compared);
    } else {
        sx_text_printf(t, "- Grid: coarser than the reference's (every %.6g s against %.6g "
                           "s): compared at the run's own %zu times with the reference "
                           "resampled there by GSL's cubic spline (the reference is smooth and "
                           "accurate; resampling the run onto the finer grid would add its "
                           "interpolation error to its own)",
                       al->h_ext, al->h_ref, al->compared);
    }
    sx_text_printf(t, "; %zu %s outside the %s's span left out.\n", al->left_out,
                   al->mode == SX_ALIGN_REF_RESAMPLED ? "of its times" : "reference times",
                   al->mode == SX_ALIGN_REF_RESAMPLED ? "reference" : "run");
}

/* The notes' table: its errors beside the resampling's estimate. */
static void notes_errors(sx_text *t, const sx_compare_alignment *al, const sx_compare_level *lv)
{
    static const char *const units[SX_COMPARE_Q_COUNT] = {
        "rad", "rad/s", "rad/s^2", "m", "m/s", "m/s^2", "N", "N", "N", "N m"};
    sx_text_printf(t, "\nIts errors against the reference (max over the compared rows; the "
                       "finest run of each engine against it: engines.csv and the table above)"
                       "%s\n\n| quantity | max abs error | / peak | resampling estimate | "
                       "at the stop |\n|---|---|---|---|---|\n",
                   al->mode == SX_ALIGN_SAME
                       ? ", no resampling:"
                       : " beside the resampling's own error estimate (max |I_h - I_2h| over "
                         "the worst column of the quantity, the one `diff --interpolate` "
                         "prints: an over-estimate where the spline converges):");
    for (int q = 0; q < SX_COMPARE_Q_COUNT; q++) {
        char e[24], r[24], s[24], z[24];
        sx_text_printf(t, "| %s (%s) | %s | %s | %s | %s |\n",
                       sx_compare_quantity_name((sx_compare_quantity)q), units[q],
                       num(lv->err[q].max_abs, e, sizeof e), num(lv->err[q].rel, r, sizeof r),
                       num(al->estimate[q], s, sizeof s), num(lv->stop_err[q], z, sizeof z));
    }
    int zero = 0;
    for (int q = 0; q < SX_COMPARE_Q_COUNT; q++) {
        zero |= al->estimate[q] == 0.0;
    }
    if (zero) {
        sx_text_printf(t, "\nAn estimate of 0: every compared time is a knot of the "
                           "resampled run and of its every-other-row interpolant (their values "
                           "are the run's own).\n");
    }
}

char *sx_compare_external_notes(const sx_compare_external *x, const sx_compare_alignment *al,
                                const sx_compare_level *lv, const sx_topology *topo,
                                const char *dir)
{
    const size_t n = sx_compare_columns(topo, NULL);
    sx_compare_column *all = calloc(n, sizeof *all);
    if (all == NULL) {
        return NULL;
    }
    sx_compare_columns(topo, all);
    sx_text t = {0};
    sx_text_printf(&t, "### The external run: %s\n\n", x->info.label);
    if (dir != NULL) {
        sx_text_printf(&t, "- Read from `%s` by the tolerant reader (columns by name in any "
                           "order, `#` comments; a missing column or file is n/a in every "
                           "table, never an error).\n", dir);
    }
    notes_columns(&t, x, all, n);
    notes_grid(&t, x, al);
    if (isnan(x->info.wall_time_s)) {
        sx_text_printf(&t, "- Cost: no wall time (its `summary.json` has no "
                           "`wall_time_s.solve`): in the tables and engines.csv, not in the "
                           "work-precision plot.\n");
    }
    notes_errors(&t, al, lv);
    sx_text_printf(&t, "\n");
    free(all);
    if (t.failed) {
        free(t.s);
        return NULL;
    }
    return t.s;
}
