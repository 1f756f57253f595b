/* run.c -- a whole MuJoCo run of a scissor case: the case's linkage
 * (sx_linkage_from_case) through the linkage model (linkage_model.c, linkage_run.c), its
 * rows mapped onto the scissor result, equal units or units of their own alike; and the
 * MJCF of that model. */
#include "mujoco_internal.h"
#include "mujoco_linkage.h"            /* lm_run */
#include "mechanism_linkage_scissor.h" /* sx_linkage_from_case */

#include <stdlib.h>
#include <string.h>

/* A case: its linkage (sx_linkage_from_case) built and run by the linkage model (lm_run),
 * its samples mapped onto the scissor result (sx_linkage_scissor_result: theta_2..theta_N
 * included when the units differ). */
static sx_status run_case_linkage(const sx_case *c, const sx_topology *topo,
                                  const sx_mujoco_options *opt, sx_result *out,
                                  sx_mujoco_stats *stats, char *err, size_t errlen)
{
    sx_linkage *L = NULL;
    sx_status st = sx_linkage_from_case(c, &L, err, errlen);
    if (st != SX_OK) {
        return st;
    }
    sx_linkage_result *lr = NULL;
    st = lm_run(L, opt, 1, &lr, stats, err, errlen); /* the scissor result reads no Q */
    if (st == SX_OK) {
        st = sx_linkage_scissor_result(c, topo, L, lr, out, err, errlen);
    }
    if (st == SX_OK) {
        const int worst = sx_linkage_scissor_joint(topo, L, stats->run.max_separation_joint);
        sx_run_stats_finish(&stats->run, out, topo); /* the stop row, forces.csv's peaks */
        stats->run.max_separation_joint = worst;
    }
    sx_linkage_result_destroy(lr);
    sx_linkage_destroy(L);
    return st;
}

sx_status sx_mujoco_run(const sx_case *c, const sx_topology *topo, const sx_mujoco_options *opt,
                        sx_result *out, sx_mujoco_stats *stats, char *err, size_t errlen)
{
    memset(stats, 0, sizeof *stats);
    sx_status st = sx_mujoco_options_validate(opt, err, errlen);
    if (st == SX_OK) {
        st = sx_mujoco_check_case(c, err, errlen); /* [drive] mode = motion */
    }
    return st != SX_OK ? st : run_case_linkage(c, topo, opt, out, stats, err, errlen);
}

char *sx_mujoco_mjcf(const sx_case *c, const sx_mujoco_options *opt)
{
    char err[SX_ERRLEN];
    sx_linkage *L = NULL;
    if (sx_mujoco_options_validate(opt, err, sizeof err) != SX_OK ||
        sx_mujoco_check_case(c, err, sizeof err) != SX_OK ||
        sx_linkage_from_case(c, &L, err, sizeof err) != SX_OK) {
        return NULL;
    }
    lm_world *w = NULL;
    char *text = NULL;
    if (lm_world_create(L, opt, &w, err, sizeof err) == SX_OK) {
        text = w->mjcf; /* the model the run loads, built and assembled as lm_run does */
        w->mjcf = NULL;
    }
    lm_world_destroy(w);
    sx_linkage_destroy(L);
    return text;
}
