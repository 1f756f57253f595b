/* test_study.c -- the dt-ladder machinery on the RK4 self-check ladder, where the
 * answer is known: classical RK4 against the rk8pd reference converges at order 4,
 * and the Richardson estimate from the RK4 runs alone predicts the actual error. */
#include "compare.h"
#include "sx_check.h"

#include <math.h>
#include <string.h>

/* RK4 steps of 20, 10, 5 ms are coarse enough for the truncation error (~1e-6 of
 * theta's peak) to dominate the reference's 1e-12 tolerance by far. */
#define ORDER_TOL 0.35      /* observed order of RK4 within 4 +- 0.35 (pre-asymptotic) */
#define RICHARDSON_TOL 0.35 /* estimate within 35 % of the actual error */

int main(int argc, char **argv)
{
    if (argc < 2) {
        fprintf(stderr, "usage: test_study CASE\n");
        return 2;
    }
    char err[SX_ERRLEN];
    sx_case c;
    if (sx_case_read(argv[1], &c, err, sizeof err) != SX_OK) {
        fprintf(stderr, "%s\n", err);
        return 1;
    }
    c.sample_interval = 0.02;
    c.rk4_step = 0.02;
    sx_compare_study_options opt;
    sx_compare_study_default_options(&opt);
    opt.ladder = SX_COMPARE_LADDER_RK4;
    opt.dt_count = 4;
    opt.dt[0] = 0.02;
    opt.dt[1] = 0.01;
    opt.dt[2] = 0.005;
    opt.dt[3] = 0.0025;
    /* only the two checks of this test: clear the case's own [tolerances] */
    c.tolerances.theta_rel = c.tolerances.omega_rel = c.tolerances.delta_rel = NAN;
    c.tolerances.position_rel = c.tolerances.velocity_rel = NAN;
    c.tolerances.acceleration_rel = c.tolerances.force_rel = NAN;
    c.tolerances.stop_time_abs = c.tolerances.order_min = NAN;
    c.tolerances.theta_rel = 1.0; /* loose: must pass */
    c.tolerances.order_min = 3.5;
    sx_compare_study *s = NULL;
    sx_status st = sx_compare_study_run(&c, &opt, &s, err, sizeof err);
    SX_CHECK(st == SX_OK);
    if (st != SX_OK) {
        fprintf(stderr, "%s\n", err);
        return 1;
    }
    sx_compare_study_print(s, stderr);
    for (size_t k = 0; k + 1 < s->level_count; k++) {
        SX_CHECK_CLOSE(s->order[k][SX_COMPARE_Q_THETA], 4.0, ORDER_TOL, 0.0);
    }
    /* forces are pre-asymptotic at 20 ms near theta_stop; the finest pair is not */
    SX_CHECK_CLOSE(s->order[s->level_count - 2][SX_COMPARE_Q_FORCE], 4.0, ORDER_TOL, 0.0);
    double actual = s->levels[s->level_count - 1].err[SX_COMPARE_Q_THETA].max_abs;
    SX_CHECK_CLOSE(s->richardson[SX_COMPARE_Q_THETA], actual, 0.0, RICHARDSON_TOL);
    SX_CHECK(s->pass && s->check_count == 2);
    /* the joint table covers every joint and the bins every matched row */
    size_t rows = 0;
    for (int i = 0; i < SX_COMPARE_THETA_BINS; i++) {
        rows += s->bins[i].rows;
    }
    SX_CHECK(rows == s->reference_result->rows);
    SX_CHECK(strcmp(s->joints[0].joint, "k_1") == 0);
    sx_compare_study_destroy(s);

    /* a tight tolerance fails the verdict */
    c.tolerances.theta_rel = 1e-12;
    st = sx_compare_study_run(&c, &opt, &s, err, sizeof err);
    SX_CHECK(st == SX_OK && !s->pass);
    sx_compare_study_destroy(s);

    /* a step that does not divide the sample interval is bad input */
    opt.dt[1] = 0.007;
    st = sx_compare_study_run(&c, &opt, &s, err, sizeof err);
    SX_CHECK(st == SX_ERR_INPUT && s == NULL);
    if (sx_check_failures) {
        fprintf(stderr, "test_study: %d failures\n", sx_check_failures);
        return 1;
    }
    return 0;
}
