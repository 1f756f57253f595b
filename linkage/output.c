/* output.c -- a general linkage run's files: the general CSVs of
 * mechanism/mechanism_linkage_result.h,
 * then summary.json last (written to a temporary file and renamed into place). */
#include "linkage_solver.h"

#include "json_write.h"

#include <cjson/cJSON.h>
#include <math.h>
#include <stdlib.h>
#include <stdio.h>
#include <string.h>

cJSON *sx_linkage_summary_json(const sx_linkage *L, const sx_linkage_result *r,
                               const sx_linkage_stats *s)
{
    cJSON *o = sx_summary_create("scissor-xval " SX_LINKAGE_VERSION, "linkage");
    if (o == NULL)
        return NULL;
    sx_linkage_summary_add_result(o, L, r);
    cJSON *set = cJSON_AddObjectToObject(o, "settings");
    cJSON_AddStringToObject(set, "integrator", "rk8pd");
    cJSON_AddNumberToObject(set, "tolerance", s->tolerance);
    cJSON_AddNumberToObject(set, "sample_interval", L->sample_interval);
    cJSON_AddNumberToObject(set, "t_end", L->t_end);
    sx_linkage_summary_stop(o, s->stop_reason, s->t_stop, r);
    cJSON *steps = cJSON_AddObjectToObject(o, "steps");
    cJSON_AddNumberToObject(steps, "taken", (double)s->steps);
    cJSON_AddNumberToObject(steps, "rejected", (double)s->rejected);
    cJSON_AddNumberToObject(steps, "rhs_evaluations", (double)s->evaluations);
    cJSON_AddNumberToObject(steps, "newton_iterations", (double)s->newton_iterations);
    cJSON_AddNumberToObject(steps, "rows", (double)r->rows);
    cJSON *chk = cJSON_AddObjectToObject(o, "checks");
    cJSON_AddNumberToObject(chk, "energy_residual", s->energy_residual);
    cJSON_AddNumberToObject(chk, "energy_scale", s->energy_scale);
    cJSON_AddNumberToObject(chk, "max_constraint_residual", s->max_constraint_residual);
    cJSON_AddNumberToObject(chk, "constraint_rank", s->constraint_rank);
    cJSON_AddNumberToObject(chk, "degrees_of_freedom", s->degrees_of_freedom);
    cJSON_AddBoolToObject(chk, "redundant", s->redundant);
    cJSON *timing = cJSON_AddObjectToObject(o, "wall_time_s");
    cJSON_AddNumberToObject(timing, "solve", s->wall_seconds);
    cJSON *warn = cJSON_AddArrayToObject(o, "warnings");
    if (s->redundant) {
        char msg[256];
        snprintf(msg, sizeof msg,
                 "redundant joints: the constraint Jacobian has rank %d; the reactions are not "
                 "unique and reactions.csv holds the minimum-norm solution",
                 s->constraint_rank);
        cJSON_AddItemToArray(warn, cJSON_CreateString(msg));
    }
    return o;
}

/* summary.json last: not after a signal during the CSVs (no summary.json says
 * "complete"). */
static sx_status summary_write(const sx_linkage *L, const sx_linkage_result *r,
                               const sx_linkage_stats *stats, const char *dir, char *err,
                               size_t errlen)
{
    if (sx_interrupted()) {
        snprintf(err, errlen, "interrupted by signal %d while writing %s; summary.json not "
                 "written", sx_interrupted(), dir);
        return SX_ERR_INTERRUPTED;
    }
    cJSON *summary = sx_linkage_summary_json(L, r, stats);
    if (summary == NULL) {
        snprintf(err, errlen, "summary.json: out of memory");
        return SX_ERR_NOMEM;
    }
    const sx_status st = sx_json_write(summary, dir, SX_SUMMARY_FILE, err, errlen);
    cJSON_Delete(summary);
    return st;
}

sx_status sx_linkage_result_write(const sx_linkage *L, const sx_linkage_result *r,
                                  const sx_linkage_stats *stats, const char *dir, char *err,
                                  size_t errlen)
{
    if (r == NULL || r->rows == 0) {
        snprintf(err, errlen, "no rows to write");
        return SX_ERR_NUMERIC;
    }
    sx_status st = sx_mkdir_p(dir, err, errlen);
    if (st == SX_OK)
        st = sx_linkage_result_write_csv(L, r, dir, err, errlen);
    if (st != SX_OK)
        return st;
    return summary_write(L, r, stats, dir, err, errlen);
}
