/* run.c -- a whole ODE run of a scissor case: the case's linkage (sx_linkage_from_case:
 * every pole a body, K0 a slide block or a body on its guide) built, stepped and read by the
 * linkage's world and run (linkage_world.c, linkage_run.c; odesim/README.md "A scissor case
 * on the linkage's world"), its samples written straight into the scissor result; in
 * motion mode K0's servo with the closed-form poses as its position analysis. */
#include "odesim_internal.h"
#include "odesim_linkage_internal.h"
#include "mechanism_linkage_scissor.h" /* sx_linkage_from_case, sx_scissor_linkage_poses */

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* A scissor case: its linkage (sx_linkage_from_case) built and run by the linkage's run,
 * its samples mapped onto the scissor result as sx_linkage_scissor_result maps them
 * (theta_2..theta_N included for units of their own), the scissor run's figures: the shared
 * ones, i_11's distance from its axis, the peak's interpolation error, the energy residual
 * over the scissor ledger's scale. */
static sx_status run_case(const sx_case *c, const sx_topology *topo,
                                  const sx_odesim_options *opt, sx_result *out,
                                  sx_odesim_stats *stats, char *err, size_t errlen)
{
    sx_linkage *L = NULL;
    sx_status st = sx_linkage_from_case(c, &L, err, errlen);
    if (st != SX_OK) {
        return st;
    }
    /* the samples straight into out, mapped as sx_linkage_scissor_result maps them: only
     * the scissor points' copies, the poles' rows for the unit angles of units of their own */
    int *point_of = calloc((size_t)topo->point_count + 1, sizeof *point_of);
    int *joint_of = calloc((size_t)topo->joint_count + 1, sizeof *joint_of);
    unsigned char *used = calloc((size_t)L->point_count + 1, 1);
    const lo_point_servo servo = sx_odesim_scissor_servo(c);
    double axis_offset = 0.0, peak_interp = 0.0, k0_residual = 0.0;
    lo_outputs outs = {.bodies = !sx_case_units_equal(c, NULL, NULL),
                       .k0_body = c->slider_mass > 0.0 ? sx_scissor_body_slider(c->units) : -1,
                       .k0_residual = &k0_residual,
                       .axis_offset = &axis_offset,
                       .peak_interp = &peak_interp,
                       .servo = c->drive_mode == SX_DRIVE_MOTION ? &servo : NULL,
                       .scissor = out,
                       .topo = topo,
                       .point_of = point_of,
                       .joint_of = joint_of};
    st = point_of && joint_of && used ? SX_OK : SX_ERR_NOMEM;
    if (st == SX_ERR_NOMEM) {
        snprintf(err, errlen, "ode: out of memory");
    }
    if (st == SX_OK) {
        st = sx_linkage_scissor_map(topo, L, point_of, joint_of, &outs.guide, err, errlen);
    }
    if (st == SX_OK && outs.bodies) {
        st = sx_result_unit_angles_enable(out);
    }
    for (int p = 0; st == SX_OK && p < topo->point_count; p++) {
        used[point_of[p]] = 1;
    }
    outs.point_used = used;
    sx_linkage_result *lr = NULL;
    sx_odesim_linkage_stats ls;
    memset(&ls, 0, sizeof ls);
    if (st == SX_OK) {
        st = lo_linkage_run(L, opt, &outs, &lr, &ls, err, errlen);
    }
    free(used);
    free(point_of);
    free(joint_of);
    stats->run = ls.run;
    stats->run.k0_residual_max = k0_residual;
    stats->max_axis_offset = axis_offset;
    stats->max_z = ls.max_z;
    stats->max_tilt = ls.max_tilt;
    stats->peak_force_interp = peak_interp;
    stats->messages = ls.messages;
    snprintf(stats->last_message, sizeof stats->last_message, "%s", ls.last_message);
    stats->stop_exact = ls.stop_exact;
    stats->stop_step = ls.stop_step;
    stats->stop_trials = ls.stop_trials;
    stats->stop_theta_residual = ls.stop_input_residual;
    if (st == SX_OK) {
        /* the residual over the scissor ledger's scale (sx_energy_ledger_residual): the
         * loads' scale too, so that a chain at rest (no kinetic energy, no work) is judged
         * against the work its loads would do, not against zero */
        const double drift = ls.run.energy_residual * (ls.energy_scale > 0.0 ? ls.energy_scale : 1.0);
        stats->run.energy_residual =
            drift / fmax(fmax(ls.energy_scale, sx_case_load_scale(c)), 1e-300);
        const int worst = sx_linkage_scissor_joint(topo, L, stats->run.max_separation_joint);
        sx_run_stats_finish(&stats->run, out, topo); /* the stop row, forces.csv's peaks */
        stats->run.max_separation_joint = worst;
    }
    sx_linkage_result_destroy(lr);
    sx_linkage_destroy(L);
    return st;
}

sx_status sx_odesim_run(const sx_case *c, const sx_topology *topo, const sx_odesim_options *opt,
                        sx_result *out, sx_odesim_stats *stats, char *err, size_t errlen)
{
    memset(stats, 0, sizeof *stats);
    sx_run_clock clock;
    sx_status st = sx_run_begin("ode", out, &clock, err, errlen);
    if (st == SX_OK) {
        st = run_case(c, topo, opt, out, stats, err, errlen);
    }
    sx_run_clock_stop(&clock, &stats->run);
    return st;
}
