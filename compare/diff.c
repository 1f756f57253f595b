/* diff.c -- column-by-column diff of two results of the common format. */
#include "compare.h"

#include <fnmatch.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

void sx_compare_diff_default_options(sx_compare_diff_options *opt)
{
    memset(opt, 0, sizeof *opt);
    opt->abs_tol = 1e-12;
    opt->rel_tol = 1e-9;
    opt->floor_frac = 0.01;
    opt->time_tol = 1e-9;
}

static const char *const group_names[SX_COMPARE_GROUP_COUNT][2] = {
    {"theta", "rad"},       {"omega", "rad/s"},    {"delta", "rad/s^2"},
    {"t_stop", "s"},        {"position", "m"},     {"velocity", "m/s"},
    {"acceleration", "m/s^2"}, {"force", "N"},       {"drive_force", "N"},
    {"base_force", "N"},    {"base_moment", "N m"}};

const char *sx_compare_group_name(sx_compare_group g)
{
    return g < SX_COMPARE_GROUP_COUNT ? group_names[g][0] : "?";
}

const char *sx_compare_group_unit(sx_compare_group g)
{
    return g < SX_COMPARE_GROUP_COUNT ? group_names[g][1] : "?";
}

/* The group of a column of this kind and field. */
static sx_compare_group column_group(sx_compare_kind kind, int field)
{
    switch (kind) {
    case SX_COMPARE_KIND_THETA:
        return SX_COMPARE_GROUP_THETA;
    case SX_COMPARE_KIND_OMEGA:
        return SX_COMPARE_GROUP_OMEGA;
    case SX_COMPARE_KIND_DELTA:
        return SX_COMPARE_GROUP_DELTA;
    case SX_COMPARE_KIND_STOP_TIME:
        return SX_COMPARE_GROUP_TIME;
    case SX_COMPARE_KIND_HINGE: /* x, y | vx, vy | ax, ay */
        return (sx_compare_group)(SX_COMPARE_GROUP_POSITION + field / 2);
    case SX_COMPARE_KIND_DRIVE:
        return SX_COMPARE_GROUP_DRIVE;
    case SX_COMPARE_KIND_BASE:
        return field == SX_BASE_MZ ? SX_COMPARE_GROUP_BASE_MOMENT : SX_COMPARE_GROUP_BASE_FORCE;
    case SX_COMPARE_KIND_FORCE:
    case SX_COMPARE_KIND_PRISM:
        break;
    }
    return SX_COMPARE_GROUP_FORCE;
}

int sx_compare_glob_match(const char *globs, const char *name)
{
    if (globs == NULL || *globs == '\0') {
        return 1;
    }
    const char *p = globs;
    while (*p) {
        const char *comma = strchr(p, ',');
        size_t len = comma ? (size_t)(comma - p) : strlen(p);
        char pat[128];
        if (len > 0 && len < sizeof pat) {
            memcpy(pat, p, len);
            pat[len] = '\0';
            if (fnmatch(pat, name, 0) == 0) {
                return 1;
            }
        }
        p += len;
        if (*p == ',') {
            p++;
        }
    }
    return 0;
}

double sx_compare_value(const sx_result *r, const sx_compare_column *col, size_t row)
{
    switch (col->kind) {
    case SX_COMPARE_KIND_THETA:
        return r->theta[row];
    case SX_COMPARE_KIND_OMEGA:
        return r->omega[row];
    case SX_COMPARE_KIND_DELTA:
        return r->delta[row];
    case SX_COMPARE_KIND_HINGE:
        return sx_result_hinge(r, row, col->index)[col->field];
    case SX_COMPARE_KIND_FORCE: {
        const double *f = sx_result_force(r, row, col->index);
        return col->field == SX_FORCE_MAG ? hypot(f[0], f[1]) : f[col->field];
    }
    case SX_COMPARE_KIND_PRISM:
        return r->prism_x[row];
    case SX_COMPARE_KIND_STOP_TIME:
        return r->t[r->rows - 1];
    case SX_COMPARE_KIND_DRIVE:
        return r->drive_force[row];
    case SX_COMPARE_KIND_BASE:
        return sx_result_base(r, row)[col->field];
    }
    return NAN;
}

/* Every column of the three files, in file order, plus t_stop after drive_force. */
static size_t list_columns(const sx_topology *topo, sx_compare_column *cols)
{
    size_t n = 0;
#define ADD(nm_fmt, file_, kind_, index_, field_, ...)                                    \
    do {                                                                                 \
        if (cols != NULL) {                                                              \
            memset(&cols[n], 0, sizeof cols[n]);                                         \
            snprintf(cols[n].name, sizeof cols[n].name, nm_fmt, __VA_ARGS__);            \
            cols[n].file = file_;                                                        \
            cols[n].kind = kind_;                                                        \
            cols[n].index = index_;                                                      \
            cols[n].field = field_;                                                      \
            cols[n].group = column_group(kind_, field_);                                 \
        }                                                                                \
        n++;                                                                             \
    } while (0)
    ADD("%s", SX_COMPARE_TRAJECTORY, SX_COMPARE_KIND_THETA, 0, 0, sx_trajectory_column_names[1]);
    ADD("%s", SX_COMPARE_TRAJECTORY, SX_COMPARE_KIND_OMEGA, 0, 0, sx_trajectory_column_names[2]);
    ADD("%s", SX_COMPARE_TRAJECTORY, SX_COMPARE_KIND_DELTA, 0, 0, sx_trajectory_column_names[3]);
    ADD("%s", SX_COMPARE_TRAJECTORY, SX_COMPARE_KIND_DRIVE, 0, 0, sx_trajectory_column_names[4]);
    ADD("%s", SX_COMPARE_TRAJECTORY, SX_COMPARE_KIND_STOP_TIME, 0, 0, "t_stop");
    for (int p = 0; p < topo->point_count; p++) {
        for (int q = 0; q < SX_HINGE_FIELDS; q++) {
            ADD("%s_%s", SX_COMPARE_HINGES, SX_COMPARE_KIND_HINGE, p, q, topo->points[p].name,
                sx_hinge_field_names[q]);
        }
    }
    for (int j = 0; j < topo->joint_count; j++) {
        for (int q = 0; q < SX_FORCE_FIELDS; q++) {
            ADD("%s_%s", SX_COMPARE_FORCES, SX_COMPARE_KIND_FORCE, j, q, topo->joints[j].name,
                sx_force_field_names[q]);
        }
    }
    ADD("%s", SX_COMPARE_FORCES, SX_COMPARE_KIND_PRISM, 0, 0, SX_PRISM_COLUMN);
    for (int q = 0; q < SX_BASE_FIELDS; q++) {
        ADD("%s", SX_COMPARE_FORCES, SX_COMPARE_KIND_BASE, 0, q, sx_base_column_names[q]);
    }
#undef ADD
    return n;
}

void sx_compare_diff_destroy(sx_compare_diff *d)
{
    if (d == NULL) {
        return;
    }
    free(d->pair_a);
    free(d->pair_b);
    free(d->columns);
    free(d);
}

/* Check every value of a result is finite; names the first offender. */
static sx_status check_finite(const sx_result *r, const sx_topology *topo, const char *label,
                              const sx_compare_column *all, size_t n, char *err, size_t errlen)
{
    for (size_t k = 0; k < r->rows; k++) {
        if (!isfinite(r->t[k])) {
            snprintf(err, errlen, "%s: row %zu: t is not finite", label, k + 1);
            return SX_ERR_INPUT;
        }
        for (size_t c = 0; c < n; c++) {
            double v = sx_compare_value(r, &all[c], k);
            if (!isfinite(v)) {
                snprintf(err, errlen, "%s: %s row %zu (t = %.17g): %s = %g; expected a finite number",
                         label, sx_result_file_names[all[c].file], k + 1, r->t[k], all[c].name, v);
                return SX_ERR_INPUT;
            }
        }
    }
    (void)topo;
    return SX_OK;
}

/* Match rows; fills d->pair_a/pair_b, d->matched and the unmatched counts. */
static sx_status match_rows(const sx_result *a, const sx_result *b,
                            const sx_compare_diff_options *opt, sx_compare_diff *d, char *err,
                            size_t errlen)
{
    size_t na = a->rows - 1, nb = b->rows - 1; /* regular rows */
    double stop_a = a->t[a->rows - 1], stop_b = b->t[b->rows - 1];
    size_t cap = (na < nb ? na : nb) + 1;
    d->pair_a = malloc(cap * sizeof *d->pair_a);
    d->pair_b = malloc(cap * sizeof *d->pair_b);
    if (d->pair_a == NULL || d->pair_b == NULL) {
        snprintf(err, errlen, "out of memory");
        return SX_ERR_NOMEM;
    }
    size_t i = 0, j = 0, m = 0;
    const double tol = opt->time_tol;
    while (i < na || j < nb) {
        if (i < na && j < nb && fabs(a->t[i] - b->t[j]) <= tol) {
            d->pair_a[m] = i++;
            d->pair_b[m] = j++;
            m++;
            continue;
        }
        /* The earlier of the two rows has no partner. */
        int take_a = j >= nb || (i < na && a->t[i] < b->t[j]);
        if (take_a) {
            if (!opt->subset && a->t[i] < stop_b - tol) {
                snprintf(err, errlen,
                         "grid mismatch: run A has a row at t = %.17g (row %zu), run B has none "
                         "within %g s (B stops at t = %.17g)",
                         a->t[i], i + 1, tol, stop_b);
                return SX_ERR_INPUT;
            }
            d->unmatched_a++;
            i++;
        } else {
            if (b->t[j] < stop_a - tol) {
                snprintf(err, errlen,
                         "grid mismatch: run B has a row at t = %.17g (row %zu), run A has none "
                         "within %g s (A stops at t = %.17g)",
                         b->t[j], j + 1, tol, stop_a);
                return SX_ERR_INPUT;
            }
            d->unmatched_b++;
            j++;
        }
    }
    d->pair_a[m] = a->rows - 1;
    d->pair_b[m] = b->rows - 1;
    d->matched = m + 1;
    return SX_OK;
}

static const sx_compare_tolerance *find_tolerance(const sx_compare_diff_options *opt,
                                                  const char *name)
{
    for (size_t k = 0; k < opt->tolerance_count; k++) {
        if (fnmatch(opt->tolerances[k].glob, name, 0) == 0) {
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
    col->max_t = a->t[0];
    col->max_theta = a->theta[0];
    col->worst_t = a->t[0];
    col->fail_count = 0;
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
        if (k == d->matched - 1) {
            col->stop_err = vb - va;
        }
    }
    col->rms = sqrt(sum2 / (double)samples);
    col->max_rel_peak = col->peak > 0.0 ? col->max_abs / col->peak : 0.0;
    col->pass = col->fail_count == 0;
}

sx_status sx_compare_diff_results(const sx_result *a, const sx_result *b,
                                  const sx_topology *topo, const sx_compare_diff_options *opt,
                                  sx_compare_diff **out, char *err, size_t errlen)
{
    *out = NULL;
    if (a->units != b->units || a->units != topo->units) {
        snprintf(err, errlen, "run A has %d units, run B has %d; expected the same mechanism",
                 a->units, b->units);
        return SX_ERR_INPUT;
    }
    if (a->rows < 1 || b->rows < 1) {
        snprintf(err, errlen, "run %s has no rows", a->rows < 1 ? "A" : "B");
        return SX_ERR_INPUT;
    }
    if (!(opt->abs_tol >= 0.0) || !(opt->rel_tol >= 0.0) || !(opt->time_tol >= 0.0) ||
        !(opt->floor_frac >= 0.0 && opt->floor_frac <= 1.0)) {
        snprintf(err, errlen, "tolerances must be >= 0 and the floor in [0, 1] (abs %g, rel %g, "
                 "time %g, floor %g)", opt->abs_tol, opt->rel_tol, opt->time_tol, opt->floor_frac);
        return SX_ERR_INPUT;
    }
    size_t total = list_columns(topo, NULL);
    sx_compare_column *all = calloc(total, sizeof *all);
    sx_compare_diff *d = calloc(1, sizeof *d);
    if (all == NULL || d == NULL) {
        free(all);
        free(d);
        snprintf(err, errlen, "out of memory");
        return SX_ERR_NOMEM;
    }
    list_columns(topo, all);
    sx_status st = check_finite(a, topo, "run A", all, total, err, errlen);
    if (st == SX_OK) {
        st = check_finite(b, topo, "run B", all, total, err, errlen);
    }
    for (size_t k = 1; st == SX_OK && k < a->rows; k++) {
        if (!(a->t[k] > a->t[k - 1])) {
            snprintf(err, errlen, "run A: row %zu: t = %.17g; expected times increasing", k + 1,
                     a->t[k]);
            st = SX_ERR_INPUT;
        }
    }
    for (size_t k = 1; st == SX_OK && k < b->rows; k++) {
        if (!(b->t[k] > b->t[k - 1])) {
            snprintf(err, errlen, "run B: row %zu: t = %.17g; expected times increasing", k + 1,
                     b->t[k]);
            st = SX_ERR_INPUT;
        }
    }
    d->units = topo->units;
    d->rows_a = a->rows;
    d->rows_b = b->rows;
    d->t_stop_a = a->t[a->rows - 1];
    d->t_stop_b = b->t[b->rows - 1];
    d->theta_stop_a = a->theta[a->rows - 1];
    d->theta_stop_b = b->theta[b->rows - 1];
    if (st == SX_OK) {
        st = match_rows(a, b, opt, d, err, errlen);
    }
    if (st == SX_OK) {
        /* The groups' peaks over every column, selected or not: the floors do not
         * depend on --columns. */
        d->floor_frac = opt->floor_frac;
        for (size_t c = 0; c < total; c++) {
            double *peak = &d->group_peak[all[c].group];
            size_t first = all[c].kind == SX_COMPARE_KIND_STOP_TIME ? d->matched - 1 : 0;
            for (size_t k = first; k < d->matched; k++) {
                *peak = fmax(*peak, fmax(fabs(sx_compare_value(a, &all[c], d->pair_a[k])),
                                         fabs(sx_compare_value(b, &all[c], d->pair_b[k]))));
            }
        }
        /* Select columns; every glob must select at least one column. */
        size_t n = 0;
        for (size_t c = 0; c < total; c++) {
            if (sx_compare_glob_match(opt->columns, all[c].name)) {
                all[n++] = all[c];
            }
        }
        if (opt->columns != NULL && *opt->columns) {
            const char *p = opt->columns;
            while (*p && st == SX_OK) {
                const char *comma = strchr(p, ',');
                size_t len = comma ? (size_t)(comma - p) : strlen(p);
                char pat[128];
                if (len == 0 || len >= sizeof pat) {
                    snprintf(err, errlen, "--columns: empty or over-long glob in '%s'",
                             opt->columns);
                    st = SX_ERR_INPUT;
                    break;
                }
                memcpy(pat, p, len);
                pat[len] = '\0';
                int hit = 0;
                for (size_t c = 0; c < n && !hit; c++) {
                    hit = fnmatch(pat, all[c].name, 0) == 0;
                }
                if (!hit) {
                    snprintf(err, errlen,
                             "--columns: '%s' matches no column; expected e.g. theta, "
                             "i_12_x, k_1_fy, *_mag, prism_x, drive_force, base_*, t_stop",
                             pat);
                    st = SX_ERR_INPUT;
                }
                p += len + (comma != NULL);
            }
        }
        d->columns = all;
        d->column_count = n;
        all = NULL;
    }
    free(all);
    if (st != SX_OK) {
        sx_compare_diff_destroy(d);
        return st;
    }
    d->pass = 1;
    for (size_t c = 0; c < d->column_count; c++) {
        sx_compare_column *col = &d->columns[c];
        const sx_compare_tolerance *tol = find_tolerance(opt, col->name);
        col->abs_tol = tol ? tol->abs_tol : opt->abs_tol;
        col->rel_tol = tol ? tol->rel_tol : opt->rel_tol;
        col->floor = opt->floor_frac * d->group_peak[col->group];
        column_stats(a, b, d, col);
        if (!col->pass) {
            d->pass = 0;
            d->failed_columns++;
        }
    }
    *out = d;
    return SX_OK;
}

sx_status sx_compare_diff_dirs(const char *dir_a, const char *dir_b,
                               const sx_compare_diff_options *opt, sx_compare_diff **out,
                               char *err, size_t errlen)
{
    *out = NULL;
    sx_result *a = NULL, *b = NULL;
    sx_topology *ta = NULL, *tb = NULL;
    sx_status st = sx_result_read(dir_a, &a, &ta, err, errlen);
    if (st == SX_OK) {
        st = sx_result_read(dir_b, &b, &tb, err, errlen);
    }
    if (st == SX_OK && ta->units != tb->units) {
        snprintf(err, errlen, "%s has %d units, %s has %d; expected the same mechanism", dir_a,
                 ta->units, dir_b, tb->units);
        st = SX_ERR_INPUT;
    }
    if (st == SX_OK) {
        st = sx_compare_diff_results(a, b, ta, opt, out, err, errlen);
    }
    sx_result_destroy(a);
    sx_result_destroy(b);
    sx_topology_destroy(ta);
    sx_topology_destroy(tb);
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

void sx_compare_diff_print(const sx_compare_diff *d, FILE *out, size_t top)
{
    fprintf(out,
            "%s: %zu of %zu columns out of tolerance; %zu matched rows (A %zu rows, B %zu rows, "
            "%zu + %zu unmatched after the other's stop)\n",
            d->pass ? "PASS" : "FAIL", d->failed_columns, d->column_count, d->matched, d->rows_a,
            d->rows_b, d->unmatched_a, d->unmatched_b);
    fprintf(out, "stop: A t = %.10g theta = %.10g, B t = %.10g theta = %.10g, dt_stop = %.3e s\n",
            d->t_stop_a, d->theta_stop_a, d->t_stop_b, d->theta_stop_b, d->t_stop_b - d->t_stop_a);
    if (top == 0) {
        return;
    }
    fprintf(out, "floors (rel applies to at least %g of the group's peak):", d->floor_frac);
    for (int g = 0; g < SX_COMPARE_GROUP_COUNT; g++) {
        fprintf(out, " %s %.3g %s%s", group_names[g][0], d->floor_frac * d->group_peak[g],
                group_names[g][1], g + 1 < SX_COMPARE_GROUP_COUNT ? "," : "\n");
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
    fprintf(out, "%-12s %-4s %10s %10s %9s %9s %10s %10s %10s %9s %6s\n", "column", "ok",
            "max_abs", "rel_peak", "t_max", "theta_max", "rms", "stop_err", "peak", "ratio",
            "fails");
    for (size_t k = 0; k < top; k++) {
        const sx_compare_column *c = order[k];
        fprintf(out, "%-12s %-4s %10.3e %10.3e %9.5f %9.5f %10.3e %10.3e %10.3e %9.3g %6zu\n",
                c->name, c->pass ? "ok" : "FAIL", c->max_abs, c->max_rel_peak, c->max_t,
                c->max_theta, c->rms, c->stop_err, c->peak, c->worst_ratio, c->fail_count);
    }
    free(order);
}

sx_status sx_compare_diff_write_csv(const sx_compare_diff *d, const char *dir, const char *name,
                                    char *err, size_t errlen)
{
    size_t cap = 512 + d->column_count * 400, len = 0;
    char *buf = malloc(cap);
    if (buf == NULL) {
        snprintf(err, errlen, "out of memory");
        return SX_ERR_NOMEM;
    }
    len += (size_t)snprintf(buf + len, cap - len,
                            "column,file,max_abs,t_at_max,theta_at_max,peak,max_rel_peak,rms,"
                            "stop_err,abs_tol,rel_tol,floor,worst_ratio,fail_count,pass\n");
    for (size_t c = 0; c < d->column_count && len < cap; c++) {
        const sx_compare_column *col = &d->columns[c];
        len += (size_t)snprintf(buf + len, cap - len,
                                "%s,%s,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,"
                                "%.17g,%.17g,%zu,%d\n",
                                col->name, sx_result_file_names[col->file], col->max_abs, col->max_t,
                                col->max_theta, col->peak, col->max_rel_peak, col->rms,
                                col->stop_err, col->abs_tol, col->rel_tol, col->floor,
                                col->worst_ratio,
                                col->fail_count, col->pass);
    }
    sx_status st = sx_write_file_atomic(dir, name, buf, err, errlen);
    free(buf);
    return st;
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
