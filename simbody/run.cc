// run.cc -- a scissor case in Simbody (simbodysim.h, sx_simbody_run): the case's linkage
// (sx_linkage_from_case) built and run by the linkage model (linkage_run.cc) and mapped onto
// the scissor result (sx_linkage_scissor_result). Equal units and units of their own alike:
// the depth-first spanning tree is the chain a_1 - b_1 - a_2 - ... - b_N of docs/model.md,
// the top hinges i_t2 close the loops, and the slide block K0 (massless) is no body.
#include <cstddef>
#include <cstdio>

#include "simbody_internal.h"
extern "C" {
#include "mechanism_linkage_scissor.h" // sx_linkage_from_case
}

#include <Simbody.h>

#include <cmath>
#include <cstring>
#include <exception>
#include <new>

using SimTK::NaN;

extern "C" {

sx_status sx_simbody_check_case(const sx_case *c, char *err, size_t errlen)
{
    /* every key of the case format is modelled; units of their own through the case's
     * linkage (sx_simbody_run) */
    (void)c;
    (void)err;
    (void)errlen;
    return SX_OK;
}

// The case's linkage (sx_linkage_from_case) run by the linkage model (without the input's
// generalized force, which the scissor files do not carry; the case's energy ledger), its
// rows mapped onto the scissor result (sx_linkage_scissor_result: theta_2..theta_N too when
// the units differ).
static sx_status run_case_linkage(const sx_case *c, const sx_topology *topo,
                                  const sx_simbody_options *opt, sx_result *out,
                                  sx_simbody_stats *stats, char *err, size_t errlen)
{
    sx_linkage *L = nullptr;
    sx_status st = sx_linkage_from_case(c, &L, err, errlen);
    if (st != SX_OK) {
        return st;
    }
    sx_linkage_result *lr = nullptr;
    sx_simbody_linkage_stats *ls = new sx_simbody_linkage_stats;
    sx_energy_ledger energy = {};
    const sx_simbody_case_run cr = {1, &energy};
    st = sx_simbody_linkage_run_case(L, opt, &cr, &lr, ls, err, errlen);
    if (st == SX_OK) {
        st = sx_linkage_scissor_result(c, topo, L, lr, out, err, errlen);
    }
    stats->run = ls->run;
    stats->refine_iterations = ls->refine_iterations;
    stats->linkage_model = 1;
    std::snprintf(stats->tree, sizeof stats->tree, "%s", ls->tree);
    if (st == SX_OK) {
        sx_run_stats_finish(&stats->run, out, topo); // the stop row and peaks in forces.csv's joints
        stats->run.max_separation_joint = -1;     // the constraint error of the whole state
        stats->run.max_kinetic = energy.max_kin;
        // motion mode: the drive's work is the constraint's, not in the work variable
        stats->run.energy_residual = c->drive_mode == SX_DRIVE_MOTION
                                         ? NaN
                                         : sx_energy_ledger_residual(&energy, c);
    }
    delete ls;
    sx_linkage_result_destroy(lr);
    sx_linkage_destroy(L);
    return st;
}

sx_status sx_simbody_run(const sx_case *c, const sx_topology *topo,
                         const sx_simbody_options *opt, sx_result *out, sx_simbody_stats *stats,
                         char *err, size_t errlen)
{
    std::memset(stats, 0, sizeof *stats);
    stats->run.energy_residual = NaN;
    stats->run.max_separation_joint = -1;
    sx_simbody_version(stats->version, sizeof stats->version);
    sx_run_clock clock;
    sx_status st = sx_run_begin("simbody", out, &clock, err, errlen);
    if (st == SX_OK) {
        st = sx_simbody_options_validate(opt, err, errlen);
    }
    if (st == SX_OK) {
        st = sx_simbody_check_case(c, err, errlen);
    }
    if (st != SX_OK) {
        return st;
    }
    sx_run_clock_start(&clock); // the whole run: the linkage, its model, the mapping
    st = sx_simbody_guarded([&] { return run_case_linkage(c, topo, opt, out, stats, err, errlen); },
                            err, errlen);
    sx_run_clock_stop(&clock, &stats->run);
    return st;
}

} // extern "C"
