/* external.c -- a foreign run (another tool's result directory) as one more model of
 * the study: read through this one function (the common format, sx_result_read, for
 * now; a tolerant reader with absent columns as NaN replaces it), its cost from its
 * summary.json when it has one. */
#include "models.h"

#include <cjson/cJSON.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

/* summary.json's wall_time_s.solve and steps.taken; NaN and -1 when absent. */
static void read_cost(const char *dir, double *wall, long *steps)
{
    *wall = NAN;
    *steps = -1;
    char path[4200];
    snprintf(path, sizeof path, "%.4000s/%s", dir, SX_SUMMARY_FILE);
    FILE *f = fopen(path, "rb");
    if (f == NULL) {
        return;
    }
    char *text = NULL;
    size_t len = 0, cap = 0;
    for (;;) {
        if (len + 4096 + 1 > cap) {
            cap = 2 * cap + 8192;
            char *p = realloc(text, cap);
            if (p == NULL) {
                break;
            }
            text = p;
        }
        size_t n = fread(text + len, 1, 4096, f);
        len += n;
        if (n == 0) {
            break;
        }
    }
    fclose(f);
    if (text == NULL) {
        return;
    }
    text[len < cap ? len : cap - 1] = '\0';
    cJSON *o = cJSON_Parse(text);
    free(text);
    const cJSON *w = cJSON_GetObjectItemCaseSensitive(cJSON_GetObjectItemCaseSensitive(o, "wall_time_s"), "solve");
    const cJSON *s = cJSON_GetObjectItemCaseSensitive(cJSON_GetObjectItemCaseSensitive(o, "steps"), "taken");
    if (cJSON_IsNumber(w)) {
        *wall = w->valuedouble;
    }
    if (cJSON_IsNumber(s)) {
        *steps = (long)s->valuedouble;
    }
    cJSON_Delete(o);
}

sx_status sx_compare_external_read(const char *dir, const char *label, const sx_topology *topo,
                                   sx_result **out, sx_compare_run_info *info, char *err,
                                   size_t errlen)
{
    *out = NULL;
    memset(info, 0, sizeof *info);
    sx_topology *t = NULL;
    char msg[SX_ERRLEN];
    sx_status st = sx_result_read(dir, out, &t, msg, sizeof msg);
    if (st != SX_OK) {
        snprintf(err, errlen, "--external %s: %s", dir, msg);
        return st == SX_ERR_IO ? SX_ERR_INPUT : st;
    }
    int units = t->units;
    sx_topology_destroy(t);
    if (units != topo->units) {
        snprintf(err, errlen, "--external %s: %d units, the case has %d", dir, units, topo->units);
        sx_result_destroy(*out);
        *out = NULL;
        return SX_ERR_INPUT;
    }
    sx_compare_external_info(*out, label, dir, info);
    read_cost(dir, &info->wall_time, &info->steps);
    return SX_OK;
}

void sx_compare_external_info(const sx_result *r, const char *label, const char *dir,
                              sx_compare_run_info *info)
{
    memset(info, 0, sizeof *info);
    if (label == NULL || label[0] == '\0') { /* the directory's own name */
        size_t n = dir != NULL ? strlen(dir) : 0;
        while (n > 1 && dir[n - 1] == '/') {
            n--;
        }
        size_t b = n;
        while (b > 0 && dir[b - 1] != '/') {
            b--;
        }
        snprintf(info->label, sizeof info->label, "%.*s", (int)(n - b), n > 0 ? dir + b : "");
        if (info->label[0] == '\0') {
            snprintf(info->label, sizeof info->label, "external");
        }
    } else {
        snprintf(info->label, sizeof info->label, "%s", label);
    }
    info->t_stop = r->rows > 0 ? r->t[r->rows - 1] : NAN;
    info->stopped_at_theta = 1;
    info->constraint_separation = info->energy_residual = info->wall_time = NAN;
    info->steps = -1;
    snprintf(info->settings, sizeof info->settings, "external run %.100s",
             dir != NULL ? dir : "(in memory)");
}
