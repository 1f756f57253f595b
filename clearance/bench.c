/* bench.c -- time the full clearance sweep of a case (default 1000 angles, all pairs).
 * usage: sx-clearance-bench CASE [SAMPLES] [REPEATS]; prints the best and mean wall time. */
#include "clearance.h"

#include <stdio.h>
#include <stdlib.h>
#include <time.h>

static double seconds_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

int main(int argc, char **argv)
{
    if (argc < 2) {
        fprintf(stderr, "usage: sx-clearance-bench CASE [SAMPLES] [REPEATS]\n");
        return 2;
    }
    size_t samples = argc > 2 ? (size_t)strtoul(argv[2], NULL, 10) : SX_CLEARANCE_DEFAULT_SAMPLES;
    int repeats = argc > 3 ? atoi(argv[3]) : 5;
    if (samples < 1 || repeats < 1) {
        fprintf(stderr, "sx-clearance-bench: SAMPLES and REPEATS must be >= 1\n");
        return 2;
    }
    char err[SX_ERRLEN];
    sx_case c;
    if (sx_case_read(argv[1], &c, err, sizeof err) != SX_OK) {
        fprintf(stderr, "%s\n", err);
        return 2;
    }
    sx_clearance_model *m = NULL;
    if (sx_clearance_create(&c, &m, err, sizeof err) != SX_OK) {
        fprintf(stderr, "%s\n", err);
        return 2;
    }
    sx_clearance_sample *rows = malloc(samples * sizeof *rows);
    if (rows == NULL) {
        sx_clearance_destroy(m);
        return 1;
    }
    double best = 1e300, total = 0.0;
    sx_clearance_range range;
    for (int r = 0; r < repeats; r++) {
        sx_clearance_destroy(m); /* fresh model: no placement cached */
        m = NULL;
        if (sx_clearance_create(&c, &m, err, sizeof err) != SX_OK) {
            free(rows);
            return 1;
        }
        double t0 = seconds_now();
        sx_status st = sx_clearance_sweep(m, samples, rows, &range);
        double dt = seconds_now() - t0;
        if (st != SX_OK) {
            fprintf(stderr, "sweep failed: %s\n", sx_status_message(st));
            free(rows);
            sx_clearance_destroy(m);
            return 1;
        }
        total += dt;
        if (dt < best) {
            best = dt;
        }
    }
    printf("case %s: %d solids, %d checked pairs, %zu angles\n", c.path,
           sx_clearance_solid_count(m), sx_clearance_pair_count(m), samples);
    printf("usable range [%.15g, %.15g] rad, limited by %s (x%d) and %s (x%d)\n", range.theta_min,
           range.theta_max, sx_clearance_pair_name(m, range.pair_min), range.ties_min,
           sx_clearance_pair_name(m, range.pair_max), range.ties_max);
    printf("sweep time: best %.4f s, mean %.4f s over %d runs\n", best, total / repeats, repeats);
    free(rows);
    sx_clearance_destroy(m);
    return 0;
}
