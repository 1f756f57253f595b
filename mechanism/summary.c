/* summary.c -- the parts of a run's summary.json that the models share: the head, the
 * case echo, the per-joint peak table, the drive and base peaks and the stop row, read
 * from the result itself. */
#include "mechanism.h"

#include <cjson/cJSON.h>
#include <math.h>
#include <stdlib.h>

cJSON *sx_summary_create(const char *tool, const char *model)
{
    cJSON *o = cJSON_CreateObject();
    if (o == NULL) {
        return NULL;
    }
    cJSON_AddStringToObject(o, "tool", tool);
    cJSON_AddStringToObject(o, "model", model);
    return o;
}

void sx_summary_case(cJSON *summary, const sx_case *c)
{
    cJSON *echo = sx_case_to_json(c);
    cJSON *run = cJSON_GetObjectItem(echo, "run");
    for (const char *const *k = (const char *const[]){"integrator", "tolerance", "rk4_step", NULL};
         *k != NULL; k++) {
        cJSON_DeleteItemFromObject(run, *k); /* the analytic solver's settings */
    }
    cJSON_AddItemToObject(summary, "case", echo);
}

void sx_summary_force_peaks(cJSON *summary, const sx_result *r, const sx_topology *topo,
                            int peak_joint, double peak, double peak_t)
{
    cJSON *o = cJSON_AddObjectToObject(summary, "peak_force");
    cJSON_AddStringToObject(o, "joint", topo->joints[peak_joint].name);
    cJSON_AddNumberToObject(o, "magnitude", peak);
    cJSON_AddNumberToObject(o, "t", peak_t);
    cJSON_AddItemToObject(summary, "joints", sx_summary_joint_peaks(r, topo));
    sx_summary_drive_peaks(summary, r); /* drive force and base wrench peaks */
}

cJSON *sx_summary_joint_peaks(const sx_result *r, const sx_topology *topo)
{
    cJSON *list = cJSON_CreateArray();
    for (int j = 0; list != NULL && j < topo->joint_count; j++) {
        size_t best = 0;
        double mag = -1.0;
        for (size_t k = 0; k < r->rows; k++) {
            const double *f = sx_result_force(r, k, j);
            const double m = hypot(f[0], f[1]);
            if (m > mag) {
                mag = m;
                best = k;
            }
        }
        cJSON *o = cJSON_CreateObject();
        cJSON_AddStringToObject(o, "joint", topo->joints[j].name);
        if (r->rows > 0) {
            const double *f = sx_result_force(r, best, j);
            cJSON_AddNumberToObject(o, "magnitude", mag);
            cJSON_AddNumberToObject(o, "fx", f[0]);
            cJSON_AddNumberToObject(o, "fy", f[1]);
            cJSON_AddNumberToObject(o, "t", r->t[best]);
            cJSON_AddNumberToObject(o, "theta", r->theta[best]);
            cJSON_AddNumberToObject(o, "row", (double)best);
        }
        cJSON_AddItemToArray(list, o);
    }
    return list;
}

cJSON *sx_summary_stop(cJSON *summary, sx_stop_reason reason, double t, double theta, double omega,
                       double delta, size_t rows)
{
    cJSON *stop = cJSON_AddObjectToObject(summary, "stop");
    cJSON_AddStringToObject(stop, "reason", sx_stop_reason_name(reason));
    cJSON_AddNumberToObject(stop, "t", t);
    cJSON_AddNumberToObject(stop, "theta", theta);
    cJSON_AddNumberToObject(stop, "omega", omega);
    cJSON_AddNumberToObject(stop, "delta", delta);
    cJSON_AddNumberToObject(stop, "row", rows > 0 ? (double)(rows - 1) : 0.0);
    return stop;
}

cJSON *sx_summary_warnings(cJSON *summary, const sx_case *c)
{
    cJSON *warnings = cJSON_AddArrayToObject(summary, "warnings");
    char msg[512];
    if (warnings != NULL && sx_motion_cut_short(c, msg, sizeof msg)) {
        cJSON_AddItemToArray(warnings, cJSON_CreateString(msg));
    }
    return warnings;
}

/* {"value", "t"} of the sample of largest |v| (signed; the first on a tie), or of the
 * smallest / largest v (sign -1 / +1 with signed = 1). */
static void add_extreme(cJSON *o, const char *name, const sx_result *r, size_t stride,
                        const double *v, int mode)
{
    size_t best = 0;
    double key = -INFINITY;
    for (size_t k = 0; k < r->rows; k++) {
        const double x = v[k * stride];
        const double score = mode == 0 ? fabs(x) : mode * x;
        if (score > key) {
            key = score;
            best = k;
        }
    }
    cJSON *e = cJSON_AddObjectToObject(o, name);
    if (r->rows > 0) {
        cJSON_AddNumberToObject(e, "value", v[best * stride]);
        cJSON_AddNumberToObject(e, "t", r->t[best]);
    }
}

cJSON *sx_summary_drive_peaks(cJSON *summary, const sx_result *r)
{
    cJSON *drive = cJSON_AddObjectToObject(summary, "drive_force");
    add_extreme(drive, "peak", r, 1, r->drive_force, 0);
    add_extreme(drive, "min", r, 1, r->drive_force, -1);
    add_extreme(drive, "max", r, 1, r->drive_force, 1);
    cJSON *base = cJSON_AddObjectToObject(summary, "base");
    double *mag = malloc((r->rows ? r->rows : 1) * sizeof *mag);
    if (mag != NULL) {
        for (size_t k = 0; k < r->rows; k++) {
            mag[k] = hypot(sx_result_base(r, k)[SX_BASE_FX], sx_result_base(r, k)[SX_BASE_FY]);
        }
        add_extreme(base, "force", r, 1, mag, 0);
        free(mag);
    }
    for (int q = 0; q < SX_BASE_FIELDS; q++) {
        add_extreme(base, sx_base_column_names[q] + 5, r, SX_BASE_FIELDS, r->base + q, 0);
    }
    return base;
}
