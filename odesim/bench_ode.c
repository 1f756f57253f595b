/* bench_ode.c -- cost of the harness on the same case, dt and number of steps:
 *   bare:   dWorldStep(world, dt) alone in a loop on the built world with the same
 *           constraint rows (the massless K0's guide row built once by a first
 *           model step and then kept; no loads): ODE's own cost for this mechanism;
 *   model:  sx_odesim_world_step (loads, the guide row, the finite-state check);
 *   run:    sx_odesim_run (all of the above plus the per-step rows, health figures and
 *           the resampling onto the grid).
 * Best of REPEAT runs each.
 * usage: sx_odesim_bench CASE [DT [REPEAT]]   (a benchmark, not a test) */
#include "odesim_internal.h"

#include <stdio.h>
#include <stdlib.h>

int main(int argc, char **argv)
{
    if (argc < 2) {
        fprintf(stderr, "usage: %s CASE [DT [REPEAT]]\n", argv[0]);
        return 2;
    }
    char err[SX_ERRLEN];
    sx_case c;
    if (sx_case_read(argv[1], &c, err, sizeof err) != SX_OK) {
        fprintf(stderr, "%s\n", err);
        return 2;
    }
    sx_odesim_options opt = sx_odesim_default_options();
    if (argc > 2) {
        opt.dt = atof(argv[2]);
    }
    int repeat = argc > 3 ? atoi(argv[3]) : 3;
    sx_topology *topo = sx_topology_create(c.units);
    double best_run = 1e300, best_bare = 1e300, best_model = 1e300;
    long steps = 0;
    for (int r = 0; r < repeat; r++) {
        sx_result *res = sx_result_create(topo);
        sx_odesim_stats stats;
        if (sx_odesim_run(&c, topo, &opt, res, &stats, err, sizeof err) != SX_OK) {
            fprintf(stderr, "%s\n", err);
            return 1;
        }
        steps = stats.run.steps;
        if (stats.run.us_per_step < best_run) {
            best_run = stats.run.us_per_step;
        }
        sx_result_destroy(res);

        sx_odesim_world *w = NULL;
        if (sx_odesim_world_create(&c, topo, &opt, c.theta0, c.omega0, &w, err, sizeof err) !=
            SX_OK) {
            fprintf(stderr, "%s\n", err);
            return 1;
        }
        double t0 = sx_cpu_seconds(); /* CPU time: robust to a shared machine */
        for (long n = 0; n < steps; n++) {
            if (sx_odesim_world_step(w, opt.dt, err, sizeof err) != SX_OK) {
                fprintf(stderr, "%s\n", err);
                return 1;
            }
        }
        double us = 1e6 * (sx_cpu_seconds() - t0) / (double)steps;
        if (us < best_model) {
            best_model = us;
        }
        sx_odesim_world_destroy(w);

        if (sx_odesim_world_create(&c, topo, &opt, c.theta0, c.omega0, &w, err, sizeof err) !=
            SX_OK) {
            fprintf(stderr, "%s\n", err);
            return 1;
        }
        /* one model step builds the axis row (a contact joint kept until the next model
         * step): the bare loop then solves exactly the model's rows */
        if (sx_odesim_world_step(w, opt.dt, err, sizeof err) != SX_OK) {
            fprintf(stderr, "%s\n", err);
            return 1;
        }
        dWorldSetCFM(sx_odesim_world_ode(w), sx_odesim_effective_cfm(&opt, opt.dt));
        t0 = sx_cpu_seconds();
        for (long n = 0; n < steps; n++) {
            dWorldStep(sx_odesim_world_ode(w), opt.dt);
        }
        us = 1e6 * (sx_cpu_seconds() - t0) / (double)steps;
        if (us < best_bare) {
            best_bare = us;
        }
        sx_odesim_world_destroy(w);
    }
    printf("case %s dt %g steps %ld: bare dWorldStep %.3f us/step, model step %.3f us/step, "
           "whole run %.3f us/step; run over bare %+.1f %%, run over model %+.1f %%\n",
           argv[1], opt.dt, steps, best_bare, best_model, best_run,
           100.0 * (best_run / best_bare - 1.0), 100.0 * (best_run / best_model - 1.0));
    sx_topology_destroy(topo);
    return 0;
}
