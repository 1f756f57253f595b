/* test_linkage_compare.c FOUR_BAR.ini -- the row matching of `compare LINKAGE_FILE`
 * (sx_compare_linkage_diff): the four-bar's general solution against copies of itself:
 * - itself: every row compared, every error 0, complete;
 * - a point moved by 1e-3 m on one row and a joint force changed by half the peak on
 *   another: exactly those errors, that point and that joint;
 * - a run cut after half its rows (fewer rows than the reference): the missing rows
 *   counted, not complete (the verdict fails), also as a run stopped at the input;
 * - a run whose input stop fell before the reference's last sample: complete only when
 *   it stopped at the input (one row allowed after its own stop), not at t_end. */
#include "compare_linkage.h"
#include "linkage_solver.h"
#include "sx_test.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

/* A copy of r's first rows rows (its last one then the copy's stop row). */
static sx_linkage_result *copy_rows(const sx_linkage *L, const sx_linkage_result *r, size_t rows)
{
    sx_linkage_result *c = sx_linkage_result_create(L, r->rows);
    if (c == NULL) {
        return NULL;
    }
    const size_t nb = (size_t)r->body_count * SX_LB_FIELDS, np = (size_t)r->point_count * SX_HINGE_FIELDS;
    const size_t nj = (size_t)r->joint_count * SX_LJ_FIELDS;
    memcpy(c->t, r->t, rows * sizeof *c->t);
    memcpy(c->input, r->input, 3 * rows * sizeof *c->input);
    memcpy(c->body, r->body, nb * rows * sizeof *c->body);
    memcpy(c->point, r->point, np * rows * sizeof *c->point);
    memcpy(c->reaction, r->reaction, nj * rows * sizeof *c->reaction);
    memcpy(c->drive, r->drive, rows * sizeof *c->drive);
    memcpy(c->input_force, r->input_force, rows * sizeof *c->input_force);
    memcpy(c->energy, r->energy, rows * sizeof *c->energy);
    c->rows = rows;
    return c;
}

int main(int argc, char **argv)
{
    if (argc != 2) {
        fprintf(stderr, "usage: test_linkage_compare FOUR_BAR.ini\n");
        return 2;
    }
    char err[SX_ERRLEN];
    sx_linkage *L = NULL;
    if (sx_linkage_read(argv[1], &L, err, sizeof err) != SX_OK) {
        fprintf(stderr, "%s\n", err);
        return 2;
    }
    sx_linkage_options opt = sx_linkage_options_default();
    sx_linkage_result *ref = NULL;
    sx_linkage_stats stats;
    sx_status st = sx_linkage_solve(L, &opt, &ref, &stats, err, sizeof err);
    sx_test_true(st == SX_OK && ref->rows > 100, "four-bar solved: %s", st == SX_OK ? "" : err);
    if (st != SX_OK) {
        return sx_test_summary("test_linkage_compare");
    }
    const size_t n = ref->rows - 1; /* sample rows */
    double peak = 0.0;
    for (size_t i = 0; i < ref->rows; i++)
        for (int j = 0; j < ref->joint_count; j++) {
            const double *f = sx_linkage_result_reaction(ref, i, j);
            peak = fmax(peak, hypot(f[SX_LJ_FX], f[SX_LJ_FY]));
        }
    sx_compare_linkage_errors e;

    /* itself */
    sx_linkage_result *run = copy_rows(L, ref, ref->rows);
    st = sx_compare_linkage_diff(L, ref, run, 0, &e, err, sizeof err);
    sx_test_true(st == SX_OK && e.complete, "itself: complete");
    sx_test_true(e.rows_compared == n && e.rows_reference == n && e.rows_missing == 0,
                 "itself: %zu of %zu rows compared, %zu missing", e.rows_compared, n, e.rows_missing);
    sx_test_true(e.s_err == 0 && e.s_rate_err == 0 && e.point_err == 0 && e.reaction_rel_err == 0,
                 "itself: errors 0");
    sx_test_rel(e.peak_reaction, peak, 1e-15, "itself: the peak reaction");

    /* a known perturbation */
    sx_linkage_result_point(run, 500, 2)[0] += 3e-3;
    sx_linkage_result_point(run, 500, 2)[1] -= 4e-3; /* |(3, -4)| 1e-3 = 5e-3 m */
    sx_linkage_result_reaction(run, 7, 1)[SX_LJ_FY] += 0.5 * peak;
    run->input[3 * 9] += 1e-6;
    st = sx_compare_linkage_diff(L, ref, run, 0, &e, err, sizeof err);
    sx_test_rel(e.point_err, 5e-3, 1e-9, "perturbed: the point error");
    sx_test_true(e.point_worst == 2, "perturbed: its point %d", e.point_worst);
    sx_test_rel(e.reaction_rel_err, 0.5, 1e-12, "perturbed: the reaction error over the peak");
    sx_test_true(e.reaction_worst == 1, "perturbed: its joint %d", e.reaction_worst);
    sx_test_rel(e.s_err, 1e-6, 1e-6, "perturbed: the input error");
    sx_test_true(e.complete, "perturbed: complete");
    sx_linkage_result_destroy(run);

    /* fewer rows */
    run = copy_rows(L, ref, ref->rows / 2);
    for (int stopped = 0; stopped <= 1; stopped++) {
        st = sx_compare_linkage_diff(L, ref, run, stopped, &e, err, sizeof err);
        const size_t missing = n - (run->rows - 1) - (size_t)stopped;
        sx_test_true(st == SX_OK && !e.complete, "cut (stopped %d): not complete", stopped);
        sx_test_true(e.rows_missing == missing && e.rows_compared == run->rows - 1,
                     "cut (stopped %d): %zu missing (expected %zu), %zu compared", stopped,
                     e.rows_missing, missing, e.rows_compared);
    }
    sx_linkage_result_destroy(run);

    /* the input stop just before the reference's last sample: the last sample row is the
     * run's stop row (its time moved a little earlier) */
    run = copy_rows(L, ref, ref->rows - 1);
    run->t[run->rows - 1] -= 0.25 * L->sample_interval;
    st = sx_compare_linkage_diff(L, ref, run, 1, &e, err, sizeof err);
    sx_test_true(e.complete && e.rows_missing == 0 && e.rows_compared == n - 1,
                 "earlier input stop: complete, %zu compared", e.rows_compared);
    st = sx_compare_linkage_diff(L, ref, run, 0, &e, err, sizeof err);
    sx_test_true(!e.complete && e.rows_missing == 1, "earlier stop at t_end: 1 row missing (%zu)",
                 e.rows_missing);
    sx_linkage_result_destroy(run);

    sx_linkage_result_destroy(ref);
    sx_linkage_destroy(L);
    return sx_test_summary("test_linkage_compare");
}
