/* test_diff.c -- the diff engine on synthetic results with known differences. */
#include "compare.h"
#include "sx_test.h"

#include <stdlib.h>
#include <string.h>

/* Exact arithmetic expectations (the perturbations are sums of a few doubles). */
#define EXACT_TOL 1e-15 /* differences of O(1) values formed in double precision */

enum { UNITS = 2 };

/* A synthetic run: rows at k * 0.001 for k < regular, plus a stop row at t_stop.
 * Every column is a smooth function of t offset by its column position. */
static sx_result *synthetic(const sx_topology *topo, size_t regular, double t_stop)
{
    sx_result *r = sx_result_create(topo);
    for (size_t k = 0; k <= regular; k++) {
        size_t row = 0;
        if (sx_result_append(r, &row) != SX_OK) {
            abort();
        }
        double t = k < regular ? (double)k * 0.001 : t_stop;
        r->t[row] = t;
        r->theta[row] = 3.0 - t;
        r->omega[row] = -1.0 - t;
        r->delta[row] = -1.0;
        double *h = sx_result_hinge(r, row, 0);
        for (int i = 0; i < topo->point_count * SX_HINGE_FIELDS; i++) {
            h[i] = 0.1 * i + t * t;
        }
        double *f = sx_result_force(r, row, 0);
        for (int i = 0; i < topo->joint_count * 2; i++) {
            f[i] = 10.0 - i + t;
        }
        r->prism_x[row] = 5.0 * t;
        r->drive_force[row] = -40.0 + 100.0 * t;
        double *w = sx_result_base(r, row);
        w[SX_BASE_FX] = 2.0 * t;
        w[SX_BASE_FY] = 30.0 - t;
        w[SX_BASE_MZ] = 0.5 + t;
    }
    return r;
}

static sx_compare_diff *run(const sx_result *a, const sx_result *b, const sx_topology *topo,
                            const sx_compare_diff_options *opt, sx_status expect)
{
    sx_compare_diff *d = NULL;
    char err[SX_ERRLEN] = "";
    sx_status st = sx_compare_diff_results(a, b, topo, opt, &d, err, sizeof err);
    sx_test_true(st == expect, "status %d (%s), expected %d", st, err, expect);
    sx_test_true(st == SX_OK || err[0] != '\0', "an error has a message");
    return d;
}

static void test_identical(const sx_topology *topo)
{
    sx_result *a = synthetic(topo, 100, 0.0995);
    sx_compare_diff_options opt;
    sx_compare_diff_default_options(&opt);
    opt.abs_tol = 0.0;
    opt.rel_tol = 0.0;
    sx_compare_diff *d = run(a, a, topo, &opt, SX_OK);
    sx_test_true(d != NULL && d->pass, "d != NULL && d->pass");
    sx_test_true(d != NULL && d->matched == 101, "d != NULL && d->matched == 101");
    /* 5 trajectory (incl. drive_force, t_stop) + 6 per point + 3 per joint + prism_x +
     * the base wrench (3) */
    sx_test_true(d != NULL && d->column_count ==
                                  (size_t)(5 + 6 * topo->point_count + 3 * topo->joint_count + 4),
                 "d != NULL && d->column_count == (size_t)(5 + 6 * topo->point_count + 3 * "
                 "topo->joint_count + 4)");
    for (size_t c = 0; d != NULL && c < d->column_count; c++) {
        sx_test_close(d->columns[c].max_abs, 0.0, 0.0, 0.0, "d->columns[c].max_abs");
    }
    sx_compare_diff_destroy(d);
    sx_result_destroy(a);
}

static void test_perturbed(const sx_topology *topo)
{
    sx_result *a = synthetic(topo, 100, 0.0995);
    sx_result *b = synthetic(topo, 100, 0.0995);
    /* theta off by 1e-6 at row 40, by 2e-7 at the stop row */
    b->theta[40] += 1e-6;
    b->theta[100] -= 2e-7;
    /* force of joint 1, fy, off by 0.5 at row 10 */
    sx_result_force(b, 10, 1)[1] += 0.5;
    sx_compare_diff_options opt;
    sx_compare_diff_default_options(&opt);
    opt.abs_tol = 1e-7;
    opt.rel_tol = 0.0;
    sx_compare_diff *d = run(a, b, topo, &opt, SX_OK);
    sx_test_true(d != NULL && !d->pass, "d != NULL && !d->pass");
    if (d != NULL) {
        const sx_compare_column *th = sx_compare_diff_find(d, "theta");
        sx_test_true(th != NULL, "th != NULL");
        sx_test_close(th->max_abs, 1e-6, 1e-15, 1e-9, "th->max_abs");
        sx_test_close(th->max_t, 0.040, EXACT_TOL, 0.0, "th->max_t");
        sx_test_close(th->max_theta, 3.0 - 0.040, EXACT_TOL, 0.0, "th->max_theta");
        sx_test_close(th->stop_err, -2e-7, 1e-15, 1e-9, "th->stop_err");
        sx_test_close(th->rms, sqrt((1e-12 + 4e-14) / 101.0), 0.0, 1e-6, "th->rms");
        sx_test_close(th->peak, 3.0, EXACT_TOL, 0.0, "th->peak");
        sx_test_close(th->max_rel_peak, 1e-6 / 3.0, 0.0, 1e-6, "th->max_rel_peak");
        sx_test_true(th->fail_count == 2 && !th->pass, "th->fail_count == 2 && !th->pass");
        sx_test_close(th->worst_ratio, 10.0, 0.0, 1e-6, "th->worst_ratio");
        const sx_compare_column *fy = sx_compare_diff_find(d, "k_2_fy");
        sx_test_true(fy != NULL && fy->index == 1 && !fy->pass,
                     "fy != NULL && fy->index == 1 && !fy->pass");
        sx_test_true(fy != NULL && fabs(fy->max_abs - 0.5) < 1e-12 && fy->max_t == 0.010,
                     "fy != NULL && fabs(fy->max_abs - 0.5) < 1e-12 && fy->max_t == 0.010");
        const sx_compare_column *mag = sx_compare_diff_find(d, "k_2_mag");
        sx_test_true(mag != NULL && !mag->pass, "mag != NULL && !mag->pass");
        sx_test_true(d->failed_columns == 3, "d->failed_columns == 3");
        const sx_compare_column *ok = sx_compare_diff_find(d, "k_1_fx");
        sx_test_true(ok != NULL && ok->pass && ok->max_abs == 0.0,
                     "ok != NULL && ok->pass && ok->max_abs == 0.0");
    }
    sx_compare_diff_destroy(d);

    /* relative tolerance alone: 0.5 on a force of ~9 fails at rel 1e-2, passes at 0.1 */
    opt.abs_tol = 0.0;
    opt.rel_tol = 0.1;
    opt.columns = "*_fy"; /* the joints' fy and base_fy */
    d = run(a, b, topo, &opt, SX_OK);
    sx_test_true(d != NULL && d->pass && d->column_count == (size_t)topo->joint_count + 1,
                 "d != NULL && d->pass && d->column_count == (size_t)topo->joint_count + 1");
    sx_compare_diff_destroy(d);
    opt.rel_tol = 1e-2;
    d = run(a, b, topo, &opt, SX_OK);
    sx_test_true(d != NULL && !d->pass && d->failed_columns == 1,
                 "d != NULL && !d->pass && d->failed_columns == 1");
    sx_compare_diff_destroy(d);

    /* per-column override: theta loose, everything else default */
    sx_compare_tolerance tol[2] = {{"theta", 1e-5, 0.0, 0}, {"*_fy", 1.0, 0.0, 0}};
    sx_compare_diff_default_options(&opt);
    opt.columns = "theta,*_fy";
    opt.tolerances = tol;
    opt.tolerance_count = 2;
    d = run(a, b, topo, &opt, SX_OK);
    sx_test_true(d != NULL && d->pass, "d != NULL && d->pass");
    sx_compare_diff_destroy(d);

    /* a glob that selects nothing is bad input */
    opt.columns = "theta,nosuch*";
    d = run(a, b, topo, &opt, SX_ERR_INPUT);
    sx_test_true(d == NULL, "d == NULL");
    sx_result_destroy(a);
    sx_result_destroy(b);
}

static void test_stop_rows(const sx_topology *topo)
{
    /* A stops at 0.0995 (rows to 0.099), B at 0.1013 (rows to 0.101): B's rows 0.100
     * and 0.101 lie after A's stop and are left out; stop rows are matched. */
    sx_result *a = synthetic(topo, 100, 0.0995);
    sx_result *b = synthetic(topo, 102, 0.1013);
    sx_compare_diff_options opt;
    sx_compare_diff_default_options(&opt);
    sx_compare_diff *d = run(a, b, topo, &opt, SX_OK);
    sx_test_true(d != NULL && d->matched == 101 && d->unmatched_b == 2 && d->unmatched_a == 0,
                 "d != NULL && d->matched == 101 && d->unmatched_b == 2 && d->unmatched_a == 0");
    if (d != NULL) {
        const sx_compare_column *ts = sx_compare_diff_find(d, "t_stop");
        sx_test_close(ts->max_abs, 0.1013 - 0.0995, 1e-15, 0.0, "ts->max_abs");
        sx_test_close(ts->stop_err, 0.1013 - 0.0995, 1e-15, 0.0, "ts->stop_err");
        const sx_compare_column *th = sx_compare_diff_find(d, "theta");
        sx_test_close(th->stop_err, -(0.1013 - 0.0995), 1e-15, 0.0, "th->stop_err");
        sx_test_true(!d->pass, "!d->pass");
    }
    sx_compare_diff_destroy(d);
    /* and symmetrically */
    d = run(b, a, topo, &opt, SX_OK);
    sx_test_true(d != NULL && d->matched == 101 && d->unmatched_a == 2,
                 "d != NULL && d->matched == 101 && d->unmatched_a == 2");
    sx_compare_diff_destroy(d);
    sx_result_destroy(a);
    sx_result_destroy(b);
}

static void test_bad_input(const sx_topology *topo)
{
    sx_compare_diff_options opt;
    sx_compare_diff_default_options(&opt);
    sx_result *a = synthetic(topo, 100, 0.0995);
    sx_result *b = synthetic(topo, 100, 0.0995);
    /* a row shifted off the grid by 1e-6 s */
    b->t[50] += 1e-6;
    sx_compare_diff *d = run(a, b, topo, &opt, SX_ERR_INPUT);
    sx_test_true(d == NULL, "d == NULL");
    /* within the matching tolerance it is accepted */
    b->t[50] = a->t[50] + 5e-10;
    d = run(a, b, topo, &opt, SX_OK);
    sx_test_true(d != NULL, "d != NULL");
    sx_compare_diff_destroy(d);
    b->t[50] = a->t[50];
    /* NaN in a hinge column */
    sx_result_hinge(b, 20, 3)[SX_HVY] = NAN;
    d = run(a, b, topo, &opt, SX_ERR_INPUT);
    sx_test_true(d == NULL, "d == NULL");
    sx_result_hinge(b, 20, 3)[SX_HVY] = 0.0;
    /* a missing row inside the common span */
    sx_result *c = synthetic(topo, 100, 0.0995);
    memmove(&c->t[30], &c->t[31], (c->rows - 31) * sizeof(double));
    c->rows--;
    d = run(a, c, topo, &opt, SX_ERR_INPUT);
    sx_test_true(d == NULL, "d == NULL");
    /* different unit count */
    sx_topology *t3 = sx_topology_create(3);
    sx_result *e = synthetic(t3, 100, 0.0995);
    d = run(a, e, topo, &opt, SX_ERR_INPUT);
    sx_test_true(d == NULL, "d == NULL");
    sx_result_destroy(e);
    sx_topology_destroy(t3);
    sx_result_destroy(a);
    sx_result_destroy(b);
    sx_result_destroy(c);
}

static void test_subset(const sx_topology *topo)
{
    /* B keeps every 20th regular row plus the stop row (golden decimation). */
    sx_result *a = synthetic(topo, 100, 0.0995);
    sx_result *b = sx_result_create(topo);
    for (size_t k = 0; k < a->rows; k++) {
        if (k % 20 != 0 && k != a->rows - 1) {
            continue;
        }
        size_t row = 0;
        sx_result_append(b, &row);
        b->t[row] = a->t[k];
        b->theta[row] = a->theta[k];
        b->omega[row] = a->omega[k];
        b->delta[row] = a->delta[k];
        memcpy(sx_result_hinge(b, row, 0), sx_result_hinge(a, k, 0),
               (size_t)topo->point_count * SX_HINGE_FIELDS * sizeof(double));
        memcpy(sx_result_force(b, row, 0), sx_result_force(a, k, 0),
               (size_t)topo->joint_count * 2 * sizeof(double));
        b->prism_x[row] = a->prism_x[k];
        b->drive_force[row] = a->drive_force[k];
        memcpy(sx_result_base(b, row), sx_result_base(a, k), SX_BASE_FIELDS * sizeof(double));
    }
    sx_compare_diff_options opt;
    sx_compare_diff_default_options(&opt);
    sx_compare_diff *d = run(a, b, topo, &opt, SX_ERR_INPUT); /* not without --subset */
    sx_test_true(d == NULL, "d == NULL");
    opt.subset = 1;
    d = run(a, b, topo, &opt, SX_OK);
    sx_test_true(d != NULL && d->pass && d->matched == 6 && d->unmatched_a == 95,
                 "d != NULL && d->pass && d->matched == 6 && d->unmatched_a == 95");
    sx_compare_diff_destroy(d);
    /* the other way round, A decimated, is still a mismatch */
    d = run(b, a, topo, &opt, SX_ERR_INPUT);
    sx_test_true(d == NULL, "d == NULL");
    sx_result_destroy(a);
    sx_result_destroy(b);
}

/* The magnitude floor: a hinge pinned at x = 0 in one run and 1e-8 m off in the
 * other passes a relative test at 1e-3 with the default floor (0.01 of the position
 * group's peak) and fails it without; a column 1 % off fails either way; the groups'
 * peaks are the max |value| over their columns, whatever --columns selects. */
static void test_floors(const sx_topology *topo)
{
    sx_result *a = synthetic(topo, 100, 0.0995);
    sx_result *b = synthetic(topo, 100, 0.0995);
    for (size_t k = 0; k < a->rows; k++) {
        sx_result_hinge(a, k, 0)[SX_HX] = 0.0;
        sx_result_hinge(b, k, 0)[SX_HX] = 1e-8;
    }
    /* the position group's peak, independently: |x|, |y| of every point, both runs */
    double p_pos = 0.0, p_force = 0.0;
    for (size_t k = 0; k < a->rows; k++) {
        for (int p = 0; p < topo->point_count; p++) {
            for (int f = SX_HX; f <= SX_HY; f++) {
                p_pos = fmax(p_pos, fmax(fabs(sx_result_hinge(a, k, p)[f]),
                                         fabs(sx_result_hinge(b, k, p)[f])));
            }
        }
        for (int j = 0; j < topo->joint_count; j++) {
            const double *f = sx_result_force(a, k, j);
            p_force = fmax(p_force, fmax(fmax(fabs(f[0]), fabs(f[1])), hypot(f[0], f[1])));
        }
        p_force = fmax(p_force, fabs(a->prism_x[k]));
    }
    const char *pinned = topo->points[0].name;
    char name[64];
    snprintf(name, sizeof name, "%s_x", pinned);
    sx_compare_diff_options opt;
    sx_compare_diff_default_options(&opt);
    sx_test_close(opt.floor_frac, 0.01, 0.0, 0.0, "opt.floor_frac");
    opt.abs_tol = 0.0;
    opt.rel_tol = 1e-3;
    sx_compare_diff *d = run(a, b, topo, &opt, SX_OK);
    sx_test_true(d != NULL && d->pass, "d != NULL && d->pass");
    if (d != NULL) {
        sx_test_close(d->group_peak[SX_COMPARE_GROUP_POSITION], p_pos, 0.0, 0.0,
                      "d->group_peak[SX_COMPARE_GROUP_POSITION]");
        sx_test_close(d->group_peak[SX_COMPARE_GROUP_FORCE], p_force, 0.0, 0.0,
                      "d->group_peak[SX_COMPARE_GROUP_FORCE]");
        sx_test_close(d->group_peak[SX_COMPARE_GROUP_TIME], 0.0995, 0.0, 0.0,
                      "d->group_peak[SX_COMPARE_GROUP_TIME]");
        const sx_compare_column *c = sx_compare_diff_find(d, name);
        sx_test_true(c != NULL && c->pass && c->group == SX_COMPARE_GROUP_POSITION,
                     "c != NULL && c->pass && c->group == SX_COMPARE_GROUP_POSITION");
        if (c != NULL) {
            sx_test_close(c->floor, 0.01 * p_pos, 0.0, 1e-15, "c->floor");
            sx_test_close(c->max_rel_peak, 1.0, 0.0, 1e-15,
                          "c->max_rel_peak"); /* 100 % of its own peak */
            sx_test_close(c->worst_ratio, 1e-8 / (1e-3 * 0.01 * p_pos), 0.0, 1e-12,
                          "c->worst_ratio");
        }
    }
    sx_compare_diff_destroy(d);
    /* the floors do not depend on the selection */
    opt.columns = "theta";
    d = run(a, b, topo, &opt, SX_OK);
    sx_test_true(d != NULL && d->group_peak[SX_COMPARE_GROUP_POSITION] == p_pos,
                 "d != NULL && d->group_peak[SX_COMPARE_GROUP_POSITION] == p_pos");
    sx_compare_diff_destroy(d);
    opt.columns = NULL;
    /* without the floor: the plain relative test fails the pinned column */
    opt.floor_frac = 0.0;
    d = run(a, b, topo, &opt, SX_OK);
    sx_test_true(d != NULL && !d->pass && d->failed_columns == 1,
                 "d != NULL && !d->pass && d->failed_columns == 1");
    if (d != NULL) {
        const sx_compare_column *c = sx_compare_diff_find(d, name);
        sx_test_true(c != NULL && !c->pass && c->fail_count == a->rows,
                     "c != NULL && !c->pass && c->fail_count == a->rows");
        sx_test_true(c != NULL && fabs(c->worst_ratio - 1e3) < 1e-6,
                     "c != NULL && fabs(c->worst_ratio - 1e3) < 1e-6");
    }
    sx_compare_diff_destroy(d);
    /* a column genuinely 1 % off fails with the floor */
    opt.floor_frac = 0.01;
    for (size_t k = 0; k < b->rows; k++) {
        sx_result_force(b, k, 0)[0] *= 1.01;
    }
    d = run(a, b, topo, &opt, SX_OK);
    sx_test_true(d != NULL && !d->pass, "d != NULL && !d->pass");
    if (d != NULL) {
        const sx_compare_column *fx = sx_compare_diff_find(d, "k_1_fx");
        sx_test_true(fx != NULL && !fx->pass && fx->fail_count == a->rows,
                     "fx != NULL && !fx->pass && fx->fail_count == a->rows");
        sx_test_true(fx != NULL && fx->worst_ratio > 9.0,
                     "fx != NULL && fx->worst_ratio > 9.0"); /* 1e-2 / 1e-3, less rounding */
    }
    sx_compare_diff_destroy(d);
    /* a floor outside [0, 1] is bad input */
    opt.floor_frac = 1.5;
    d = run(a, b, topo, &opt, SX_ERR_INPUT);
    sx_test_true(d == NULL, "d == NULL");
    sx_result_destroy(a);
    sx_result_destroy(b);
}

/* A copy of r's first `rows` rows. */
static sx_result *head_rows(const sx_topology *topo, const sx_result *r, size_t rows)
{
    sx_result *o = sx_result_create(topo);
    for (size_t k = 0; k < rows; k++) {
        size_t row = 0;
        sx_result_append(o, &row);
        o->t[row] = r->t[k];
        o->theta[row] = r->theta[k];
        o->omega[row] = r->omega[k];
        o->delta[row] = r->delta[k];
        memcpy(sx_result_hinge(o, row, 0), sx_result_hinge(r, k, 0),
               (size_t)topo->point_count * SX_HINGE_FIELDS * sizeof(double));
        memcpy(sx_result_force(o, row, 0), sx_result_force(r, k, 0),
               (size_t)topo->joint_count * 2 * sizeof(double));
        o->prism_x[row] = r->prism_x[k];
        o->drive_force[row] = r->drive_force[k];
        memcpy(sx_result_base(o, row), sx_result_base(r, k), SX_BASE_FIELDS * sizeof(double));
    }
    return o;
}

static sx_compare_diff *run_inputs(const sx_compare_input *a, const sx_compare_input *b,
                                   const sx_topology *topo, const sx_compare_diff_options *opt,
                                   sx_status expect, char *err)
{
    sx_compare_diff *d = NULL;
    err[0] = '\0';
    sx_status st = sx_compare_diff_inputs(a, b, topo, opt, &d, err, SX_ERRLEN);
    sx_test_true(st == expect, "status %d (%s), expected %d", st, err, expect);
    return d;
}

/* Rows outside the other run's span: B stops early (rows t = 0, 0.001, 0.002
 * of A's, no stop flag). A's 97 regular rows after 0.002 and its stop row are not
 * compared: the diff fails unless narrowed (t_max, subset); common times and the
 * resampler do not hide them; with both stop rows flagged they are after B's stop, left
 * to t_stop's verdict, and not compared when t_stop is not selected. */
static void test_coverage(const sx_topology *topo)
{
    sx_result *a = synthetic(topo, 100, 0.0995);
    sx_result *b = head_rows(topo, a, 3);
    sx_compare_input ia = {a, NULL, 1, "A", NULL}, ib = {b, NULL, 0, "B", NULL};
    sx_compare_diff_options opt;
    sx_compare_diff_default_options(&opt);
    opt.columns = "theta";
    char err[SX_ERRLEN];
    sx_compare_diff *d = run_inputs(&ia, &ib, topo, &opt, SX_OK, err);
    sx_test_true(d != NULL && !d->pass && d->failed_columns == 0 && d->matched == 3 &&
                     d->not_compared[0] == 98 && d->not_compared[1] == 0,
                 "stopped early: fails, 98 rows of A not compared (%zu)",
                 d ? d->not_compared[0] : 0);
    sx_test_true(d != NULL && d->not_compared_t[0][0] == 0.003 &&
                     d->not_compared_t[0][1] == 0.0995 && d->span_t[1][1] == 0.002,
                 "their times 0.003 .. 0.0995 s, B ends at 0.002 s");
    sx_compare_diff_destroy(d);
    ia.has_stop_row = 0; /* either order, no flag at all */
    d = run_inputs(&ib, &ia, topo, &opt, SX_OK, err);
    sx_test_true(d != NULL && !d->pass && d->not_compared[1] == 98, "B first: the same");
    sx_compare_diff_destroy(d);
    ia.has_stop_row = 1;
    opt.t_max = 0.002;
    d = run_inputs(&ia, &ib, topo, &opt, SX_OK, err);
    sx_test_true(d != NULL && d->pass && d->outside_window[0] == 98 && d->matched == 3,
                 "--t-max 0.002: passes, 98 rows outside the window");
    sx_compare_diff_destroy(d);
    opt.t_max = NAN;
    opt.t_min = 0.001; /* the start narrowed, not the end */
    d = run_inputs(&ia, &ib, topo, &opt, SX_OK, err);
    sx_test_true(d != NULL && !d->pass && d->outside_window[0] == 1 && d->outside_window[1] == 1,
                 "--t-min alone: still fails");
    sx_compare_diff_destroy(d);
    opt.t_min = NAN;
    opt.subset = 1;
    d = run_inputs(&ia, &ib, topo, &opt, SX_OK, err);
    sx_test_true(d != NULL && d->pass && d->subset_outside[0] == 97,
                 "--subset: passes, 97 rows outside B's span left out");
    sx_compare_diff_destroy(d);
    opt.subset = 0;
    opt.common_times = 1;
    d = run_inputs(&ia, &ib, topo, &opt, SX_OK, err);
    sx_test_true(d != NULL && !d->pass && d->not_compared[0] == 98, "--common-times: fails");
    sx_compare_diff_destroy(d);
    opt.common_times = 0;
    opt.interpolate = 1;
    d = run_inputs(&ia, &ib, topo, &opt, SX_OK, err);
    sx_test_true(d != NULL && !d->pass && d->resampled == 1 && d->not_compared[0] == 98,
                 "--interpolate: A's rows after B's end kept and not compared (%zu)",
                 d ? d->not_compared[0] : 0);
    sx_compare_diff_destroy(d);
    opt.interpolate = 0;
    /* both flag their stop rows: B stopped at 0.002 (its row there its stop row: A's
     * 0.002 .. 0.099 after it) */
    ib.has_stop_row = 1;
    opt.columns = "theta,t_stop";
    d = run_inputs(&ia, &ib, topo, &opt, SX_OK, err);
    sx_test_true(d != NULL && !d->pass && d->stop_pair && d->after_stop[0] == 98 &&
                     d->not_compared[0] == 0 && !sx_compare_diff_find(d, "t_stop")->pass,
                 "stop rows paired: the rows after B's stop left to t_stop, which fails");
    sx_compare_diff_destroy(d);
    opt.columns = "theta";
    d = run_inputs(&ia, &ib, topo, &opt, SX_OK, err);
    sx_test_true(d != NULL && !d->pass && d->not_compared[0] == 98,
                 "t_stop not selected: those rows not compared");
    sx_compare_diff_destroy(d);
    /* a window that cuts the stop rows: no stop pair, t_stop not missing */
    opt.columns = NULL;
    opt.t_max = 0.002;
    sx_result *c = synthetic(topo, 100, 0.0995);
    d = run(a, c, topo, &opt, SX_OK);
    sx_test_true(d != NULL && d->pass && !d->stop_pair && d->missing_columns == 0 &&
                     sx_compare_diff_find(d, "t_stop") == NULL && d->matched == 3,
                 "window before the stops: passes on 3 rows, t_stop left out");
    sx_compare_diff_destroy(d);
    opt.t_min = 0.005; /* empty window */
    d = run(a, c, topo, &opt, SX_ERR_INPUT);
    sx_compare_diff_destroy(d);
    sx_result_destroy(c);
    sx_result_destroy(a);
    sx_result_destroy(b);
}

/* Columns one run lacks fail the diff unless allow_missing or deselected. */
static void test_missing_columns(const sx_topology *topo)
{
    sx_result *a = synthetic(topo, 100, 0.0995), *b = synthetic(topo, 100, 0.0995);
    const size_t n = sx_compare_columns(topo, NULL);
    sx_compare_column *all = calloc(n, sizeof *all);
    unsigned char *present = malloc(n);
    sx_compare_columns(topo, all);
    size_t lack = 0, unit_angles = 0; /* the units' own angles: columns of neither run */
    for (size_t c = 0; c < n; c++) { /* point 1's six hinge fields missing */
        present[c] = !(all[c].kind == SX_COMPARE_KIND_HINGE && all[c].index == 1);
        lack += !present[c];
        unit_angles += all[c].kind == SX_COMPARE_KIND_UNIT_ANGLE;
    }
    sx_compare_input ia = {a, NULL, 1, "A", NULL}, ib = {b, present, 1, "B", NULL};
    sx_compare_diff_options opt;
    sx_compare_diff_default_options(&opt);
    char err[SX_ERRLEN];
    sx_compare_diff *d = run_inputs(&ia, &ib, topo, &opt, SX_OK, err);
    sx_test_true(lack == 6 && d != NULL && !d->pass && d->missing_columns == 6 &&
                     d->failed_columns == 0 && d->column_count == n - 6 - unit_angles,
                 "six columns missing: fails (%zu)", d ? d->missing_columns : 0);
    sx_compare_diff_destroy(d);
    opt.allow_missing = 1;
    d = run_inputs(&ia, &ib, topo, &opt, SX_OK, err);
    sx_test_true(d != NULL && d->pass && d->missing_columns == 6, "allow_missing: passes");
    sx_compare_diff_destroy(d);
    opt.allow_missing = 0;
    opt.columns = "theta,*_fx";
    d = run_inputs(&ia, &ib, topo, &opt, SX_OK, err);
    sx_test_true(d != NULL && d->pass && d->missing_columns == 0, "deselected: passes");
    sx_compare_diff_destroy(d);
    /* t_stop: a run that flags no stop row lacks it */
    opt.columns = "theta,t_stop";
    ib.present = NULL;
    ib.has_stop_row = 0;
    d = run_inputs(&ia, &ib, topo, &opt, SX_OK, err);
    sx_test_true(d != NULL && !d->pass && d->missing_columns == 1, "t_stop missing: fails");
    sx_compare_diff_destroy(d);
    free(present);
    free(all);
    sx_result_destroy(a);
    sx_result_destroy(b);
}

/* A tolerance glob that matches no column is bad input, FILE:LINE. */
static void test_tolerance_globs(const sx_topology *topo)
{
    sx_result *a = synthetic(topo, 100, 0.0995);
    sx_compare_tolerance tol[2] = {{"theta", 1e-5, 0.0, 2}, {"i_99_*", 1.0, 0.0, 3}};
    sx_compare_diff_options opt;
    sx_compare_diff_default_options(&opt);
    opt.tolerances = tol;
    opt.tolerance_count = 2;
    opt.tolerances_path = "tol.csv";
    sx_compare_diff *d = NULL;
    char err[SX_ERRLEN] = "";
    sx_test_true(sx_compare_diff_results(a, a, topo, &opt, &d, err, sizeof err) == SX_ERR_INPUT &&
                     d == NULL && strncmp(err, "tol.csv:3: column 'i_99_*' matches no column",
                                          44) == 0,
                 "a tolerance glob matching nothing: %s", err);
    opt.tolerance_count = 1;
    sx_test_true(sx_compare_diff_results(a, a, topo, &opt, &d, err, sizeof err) == SX_OK,
                 "the matching one alone: %s", err);
    sx_compare_diff_destroy(d);
    sx_result_destroy(a);
}

/* Zero quantities (a run at rest): omega, delta, the hinge velocities and
 * accelerations 0 in A, numerical noise (1e-10) in B. With --peak --rel 1e-3 each is
 * judged against the kinematic scale S_g (theta peak / T, position peak / T, ...), not
 * its noise: passes; 1e-2 S_g off fails; a tolerance-file entry keeps F * P_g. */
static void test_zero_quantities(const sx_topology *topo)
{
    sx_result *a = synthetic(topo, 100, 0.0995), *b = synthetic(topo, 100, 0.0995);
    for (size_t k = 0; k < a->rows; k++) {
        const double noise = 1e-10 * (double)((int)(k % 3) - 1);
        a->omega[k] = a->delta[k] = 0.0;
        b->omega[k] = b->delta[k] = noise;
        for (int p = 0; p < topo->point_count; p++) {
            for (int q = SX_HVX; q < SX_HINGE_FIELDS; q++) {
                sx_result_hinge(a, k, p)[q] = 0.0;
                sx_result_hinge(b, k, p)[q] = noise;
            }
        }
    }
    sx_compare_diff_options opt;
    sx_compare_diff_default_options(&opt);
    opt.floor_frac = 1.0;
    opt.rel_tol = 1e-3;
    sx_compare_diff *d = run(a, b, topo, &opt, SX_OK);
    sx_test_true(d != NULL && d->pass, "at rest, noise 1e-10: passes (%zu columns fail)",
                 d ? d->failed_columns : 0);
    if (d != NULL) {
        const double T = 0.0995, L = d->group_peak[SX_COMPARE_GROUP_POSITION];
        sx_test_close(d->group_scale[SX_COMPARE_GROUP_OMEGA], 3.0 / T, EXACT_TOL, 0.0,
                      "S_omega = theta peak / T");
        sx_test_close(d->group_scale[SX_COMPARE_GROUP_ACCELERATION], L / (T * T), EXACT_TOL,
                      0.0, "S_acceleration = position peak / T^2");
        const sx_compare_column *w = sx_compare_diff_find(d, "omega");
        sx_test_close(w ? w->floor : 0.0, 3.0 / T, EXACT_TOL, 0.0, "omega's floor F * S");
        sx_test_true(d->group_scale[SX_COMPARE_GROUP_THETA] == 0.0 &&
                         d->group_scale[SX_COMPARE_GROUP_FORCE] == 0.0,
                     "no scale for theta and forces");
    }
    sx_compare_diff_destroy(d);
    b->omega[40] = 1e-2 * 3.0 / 0.0995; /* 10x what rel 1e-3 of S allows */
    d = run(a, b, topo, &opt, SX_OK);
    sx_test_true(d != NULL && !d->pass && d->failed_columns == 1 &&
                     !sx_compare_diff_find(d, "omega")->pass,
                 "omega 1e-2 S off: fails");
    sx_compare_diff_destroy(d);
    b->omega[40] = 0.0;
    sx_compare_tolerance tol[1] = {{"*_vx", 0.0, 1e-3, 1}};
    opt.tolerances = tol;
    opt.tolerance_count = 1;
    d = run(a, b, topo, &opt, SX_OK);
    sx_test_true(d != NULL && !d->pass &&
                     d->failed_columns == (size_t)topo->point_count &&
                     !sx_compare_diff_find(d, "k_1_vx")->pass,
                 "a tolerance-file entry: its own abs, the floor F * P_g alone: the vx fail");
    sx_compare_diff_destroy(d);
    sx_result_destroy(a);
    sx_result_destroy(b);
}

static void test_files(const sx_topology *topo, const char *dir)
{
    /* Round trip through the CSV files; leaves fixtures for the CLI tests:
     * DIR/same-a, DIR/same-b (identical), DIR/off (theta off by 1e-6 at one row),
     * DIR/grid (a shifted row), DIR/dec (decimated). */
    char err[SX_ERRLEN];
    char path[4096];
    sx_result *a = synthetic(topo, 100, 0.0995);
    const char *names[] = {"same-a", "same-b", "off", "grid"};
    for (int i = 0; i < 4; i++) {
        sx_result *r = synthetic(topo, 100, 0.0995);
        if (i == 2) {
            r->theta[40] += 1e-6;
        }
        if (i == 3) {
            r->t[50] += 1e-6;
        }
        snprintf(path, sizeof path, "%s/%s", dir, names[i]);
        sx_test_true(sx_result_write(r, topo, path, err, sizeof err) == SX_OK,
                     "sx_result_write(r, topo, path, err, sizeof err) == SX_OK");
        sx_result_destroy(r);
    }
    sx_compare_diff_options opt;
    sx_compare_diff_default_options(&opt);
    char pa[4096], pb[4096];
    snprintf(pa, sizeof pa, "%s/same-a", dir);
    snprintf(pb, sizeof pb, "%s/off", dir);
    sx_compare_diff *d = NULL;
    sx_test_true(sx_compare_diff_dirs(pa, pb, &opt, &d, err, sizeof err) == SX_OK,
                 "sx_compare_diff_dirs(pa, pb, &opt, &d, err, sizeof err) == SX_OK");
    sx_test_true(d != NULL && !d->pass && d->failed_columns == 1,
                 "d != NULL && !d->pass && d->failed_columns == 1");
    if (d != NULL) {
        sx_test_close(sx_compare_diff_find(d, "theta")->max_abs, 1e-6, 1e-15, 1e-9,
                      "sx_compare_diff_find(d, \"theta\")->max_abs");
        sx_test_true(
            sx_compare_diff_write_csv(d, dir, "off-diff.csv", err, sizeof err) == SX_OK,
            "sx_compare_diff_write_csv(d, dir, \"off-diff.csv\", err, sizeof err) == SX_OK");
    }
    /* --csv: every number the shortest text that reads back (sx_format_double), as the
     * other CSVs (%.17g wrote 1e-12 as 9.9999999999999998e-13) */
    snprintf(path, sizeof path, "%s/off-diff.csv", dir);
    FILE *csv = fopen(path, "r");
    char line[2048];
    size_t fields = 0, shortest = 0, lines = 0;
    while (csv != NULL && fgets(line, sizeof line, csv) != NULL) {
        if (lines++ == 0) {
            continue; /* header */
        }
        line[strcspn(line, "\n")] = '\0';
        int col = 0;
        for (char *save = NULL, *f = strtok_r(line, ",", &save); f; f = strtok_r(NULL, ",", &save)) {
            if (col++ < 2) {
                continue; /* column, file */
            }
            char text[32];
            sx_format_double(strtod(f, NULL), text, sizeof text);
            fields++;
            shortest += strcmp(text, f) == 0;
        }
    }
    if (csv != NULL) {
        fclose(csv);
    }
    sx_test_true(lines > 10 && fields > 0 && shortest == fields,
                 "--csv: %zu of %zu numbers the shortest text", shortest, fields);
    sx_compare_diff_destroy(d);
    sx_result_destroy(a);

    /* DIR/badcol: hinges.csv with a misnamed column; DIR/nan: forces.csv with a NaN
     * (printf writes it as "nan") */
    const char *bad[2] = {"badcol", "nan"};
    for (int i = 0; i < 2; i++) {
        sx_result *r = synthetic(topo, 100, 0.0995);
        if (i == 1) {
            sx_result_force(r, 7, 2)[1] = NAN;
        }
        snprintf(path, sizeof path, "%s/%s", dir, bad[i]);
        sx_test_true(sx_result_write(r, topo, path, err, sizeof err) == SX_OK,
                     "sx_result_write(r, topo, path, err, sizeof err) == SX_OK");
        sx_result_destroy(r);
        if (i == 0) {
            char file[4200];
            snprintf(file, sizeof file, "%s/%s", path, sx_result_file_names[SX_FILE_HINGES]);
            FILE *f = fopen(file, "r+b");
            sx_test_true(f != NULL, "f != NULL");
            if (f != NULL) {
                char header[4096];
                sx_test_true(fgets(header, sizeof header, f) != NULL,
                             "fgets(header, sizeof header, f) != NULL");
                char *hit = strstr(header, "i_11_vx");
                sx_test_true(hit != NULL, "hit != NULL");
                if (hit != NULL) {
                    hit[6] = 'z'; /* same length: rewrite the header in place */
                    rewind(f);
                    fputs(header, f);
                }
                fclose(f);
            }
        }
        snprintf(pa, sizeof pa, "%s/same-a", dir);
        d = NULL;
        sx_test_true(sx_compare_diff_dirs(pa, path, &opt, &d, err, sizeof err) == SX_ERR_INPUT,
                     "sx_compare_diff_dirs(pa, path, &opt, &d, err, sizeof err) == SX_ERR_INPUT");
        sx_test_true(d == NULL && strstr(err, i == 0 ? "i_11_vx" : "finite") != NULL,
                     "d == NULL && strstr(err, i == 0 ? \"i_11_vx\" : \"finite\") != NULL");
        if (d != NULL || strstr(err, i == 0 ? "i_11_vx" : "finite") == NULL) {
            fprintf(stderr, "message: %s\n", err);
        }
    }
}

/* drive_force and the base wrench: their own groups (N, N, N m), their floors, their
 * values and the stop-row error, in a motion-mode-like run whose last row (t = T) lies
 * on the sample grid. */
static void test_drive_and_base(const sx_topology *topo)
{
    sx_result *a = synthetic(topo, 100, 0.1); /* stop row at T = 0.1 = grid row 100 */
    sx_result *b = synthetic(topo, 100, 0.1);
    b->drive_force[30] += 0.02;            /* 2e-4 of the drive's peak |F| = 40 */
    sx_result_base(b, 100)[SX_BASE_MZ] += 3e-3; /* at the stop row */
    sx_compare_diff_options opt;
    sx_compare_diff_default_options(&opt);
    opt.abs_tol = 0.0;
    opt.rel_tol = 1e-3;
    sx_compare_diff *d = run(a, b, topo, &opt, SX_OK);
    sx_test_true(d != NULL && !d->pass && d->failed_columns == 1 && d->matched == 101,
                 "d != NULL && !d->pass && d->failed_columns == 1 && d->matched == 101");
    if (d != NULL) {
        sx_test_close(d->group_peak[SX_COMPARE_GROUP_DRIVE], 40.0, EXACT_TOL, 0.0,
                      "drive group peak");
        sx_test_close(d->group_peak[SX_COMPARE_GROUP_BASE_FORCE], 30.0, EXACT_TOL, 0.0,
                      "base force group peak (base_fy at t = 0)");
        sx_test_close(d->group_peak[SX_COMPARE_GROUP_BASE_MOMENT], 0.6 + 3e-3, EXACT_TOL, 0.0,
                      "base moment group peak");
        const sx_compare_column *f = sx_compare_diff_find(d, "drive_force");
        sx_test_true(f != NULL && f->file == SX_COMPARE_TRAJECTORY &&
                         f->group == SX_COMPARE_GROUP_DRIVE && f->max_t == 0.030,
                     "drive_force: trajectory.csv, its group, the worst row");
        /* 0.02 N on |F| = 37 at t = 0.03: 0.02 / (1e-3 * 37) = 0.54, passes */
        sx_test_true(f != NULL && f->pass, "drive_force passes at rel 1e-3");
        sx_test_close(f ? f->max_abs : 0.0, 0.02, 1e-14, 0.0, "drive_force max_abs");
        const sx_compare_column *mz = sx_compare_diff_find(d, "base_mz");
        sx_test_true(mz != NULL && mz->group == SX_COMPARE_GROUP_BASE_MOMENT && !mz->pass &&
                         mz->fail_count == 1,
                     "base_mz: its group, fails once (the stop row)");
        sx_test_close(mz ? mz->stop_err : 0.0, 3e-3, 1e-15, 0.0, "base_mz stop_err");
        const sx_compare_column *fx = sx_compare_diff_find(d, "base_fx");
        sx_test_true(fx != NULL && fx->group == SX_COMPARE_GROUP_BASE_FORCE && fx->pass &&
                         fx->max_abs == 0.0 && fx->floor == 0.01 * 30.0,
                     "base_fx: the base force group's floor, identical");
        sx_test_true(strcmp(sx_compare_group_unit(SX_COMPARE_GROUP_BASE_MOMENT), "N m") == 0,
                     "base moment unit");
    }
    sx_compare_diff_destroy(d);
    /* the drive error fails at rel 1e-4 */
    opt.rel_tol = 1e-4;
    opt.columns = "drive_force";
    d = run(a, b, topo, &opt, SX_OK);
    sx_test_true(d != NULL && !d->pass && d->column_count == 1,
                 "drive_force fails at rel 1e-4");
    sx_compare_diff_destroy(d);
    sx_result_destroy(a);
    sx_result_destroy(b);
}

int main(int argc, char **argv)
{
    sx_topology *topo = sx_topology_create(UNITS);
    test_identical(topo);
    test_perturbed(topo);
    test_stop_rows(topo);
    test_bad_input(topo);
    test_subset(topo);
    test_floors(topo);
    test_drive_and_base(topo);
    test_coverage(topo);
    test_missing_columns(topo);
    test_tolerance_globs(topo);
    test_zero_quantities(topo);
    if (argc > 1) {
        test_files(topo, argv[1]);
    }
    sx_topology_destroy(topo);
    return sx_test_summary("test_diff");
}
