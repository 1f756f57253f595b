/* model_linkage.c -- the general influence-coefficient solver (linkage/, any planar linkage
 * of one degree of freedom) as one more model of compare: a scissor case built as its
 * linkage (sx_linkage_from_case), solved (sx_linkage_solve, rk8pd at the rung's tolerance)
 * and mapped onto the common result files (sx_linkage_scissor_result: analytic's columns,
 * with the units' own angles when the units differ). Through linkage_solver.h and
 * mechanism/'s linkage headers only. */
#include "models.h"

#include "mechanism_linkage_scissor.h"
#include "linkage_solver.h"

#include <cjson/cJSON.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#define TOOL "scissor-xval compare"

/* summary.json of the run: tool and model, the linkage's (counts, joints' peaks, drive),
 * the settings, the stop, steps and checks, the case echo. */
static cJSON *linkage_summary(const sx_case *c, const sx_linkage *L, const sx_linkage_result *lr,
                              const sx_linkage_stats *st)
{
    cJSON *o = sx_summary_create(TOOL, "linkage");
    if (o == NULL) {
        return NULL;
    }
    sx_linkage_summary_add_result(o, L, lr);
    cJSON *set = cJSON_AddObjectToObject(o, "settings");
    cJSON_AddStringToObject(set, "integrator", "rk8pd");
    cJSON_AddNumberToObject(set, "tolerance", st->tolerance);
    const size_t last = lr->rows - 1;
    sx_summary_stop(o, st->stop_reason, st->t_stop, lr->input[3 * last], lr->input[3 * last + 1],
                    lr->input[3 * last + 2], lr->rows);
    cJSON *steps = cJSON_AddObjectToObject(o, "steps");
    cJSON_AddNumberToObject(steps, "taken", (double)st->steps);
    cJSON_AddNumberToObject(steps, "rejected", (double)st->rejected);
    cJSON_AddNumberToObject(steps, "rhs_evaluations", (double)st->evaluations);
    cJSON_AddNumberToObject(steps, "newton_iterations", (double)st->newton_iterations);
    cJSON *chk = cJSON_AddObjectToObject(o, "checks");
    cJSON_AddNumberToObject(chk, "energy_residual", st->energy_residual);
    cJSON_AddNumberToObject(chk, "max_constraint_residual", st->max_constraint_residual);
    cJSON_AddNumberToObject(chk, "constraint_rank", st->constraint_rank);
    sx_summary_case(o, c);
    return o;
}

sx_status sx_compare_linkage_rung_check(const char *variant, double setting, char *err,
                                        size_t errlen)
{
    if (strcmp(variant, "rk8pd") != 0) {
        snprintf(err, errlen, "linkage: variant: expected rk8pd, got '%s'", variant);
        return SX_ERR_INPUT;
    }
    if (!(setting >= 1e-15 && setting <= 1e-3)) { /* as `linkage --tolerance` */
        snprintf(err, errlen, "linkage: tolerance %g: expected one in [1e-15, 1e-3]", setting);
        return SX_ERR_INPUT;
    }
    return SX_OK;
}

sx_status sx_compare_engine_linkage(const sx_case *c, const sx_topology *topo, double setting,
                                    const char *variant, sx_result *out,
                                    sx_compare_run_info *info, cJSON **summary, char *err,
                                    size_t errlen)
{
    memset(info, 0, sizeof *info);
    if (summary != NULL) {
        *summary = NULL;
    }
    sx_status st = sx_compare_linkage_rung_check(variant, setting, err, errlen);
    if (st != SX_OK) {
        return st;
    }
    sx_linkage *L = NULL;
    st = sx_linkage_from_case(c, &L, err, errlen);
    if (st != SX_OK) {
        return st;
    }
    sx_linkage_options opt = sx_linkage_options_default();
    opt.tolerance = setting;
    sx_linkage_result *lr = NULL;
    sx_linkage_stats stats;
    const double t0 = sx_compare_seconds();
    st = sx_linkage_solve(L, &opt, &lr, &stats, err, errlen);
    if (st == SX_OK) {
        st = sx_linkage_scissor_result(c, topo, L, lr, out, err, errlen);
    }
    info->wall_time_s = sx_compare_seconds() - t0;
    if (st == SX_OK) {
        info->t_stop = stats.t_stop;
        info->stopped_at_theta = stats.stop_reason != SX_STOP_T_END;
        info->constraint_separation = stats.max_constraint_residual; /* |Phi|, m */
        info->energy_residual = stats.energy_residual;
        info->steps = stats.steps;
        snprintf(info->settings, sizeof info->settings, "general IC rk8pd tolerance %g",
                 stats.tolerance);
        if (summary != NULL) {
            *summary = linkage_summary(c, L, lr, &stats);
        }
    }
    sx_linkage_result_destroy(lr);
    sx_linkage_destroy(L);
    return st;
}
