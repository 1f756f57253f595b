/* summary.c -- the parts of a run's summary.json that both models share: the
 * per-joint peak table and the stop row, read from the result itself. */
#include "mechanism.h"

#include <cjson/cJSON.h>
#include <math.h>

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

cJSON *sx_summary_stop(cJSON *summary, int by_theta, double t, double theta, double omega,
                       double delta, size_t rows)
{
    cJSON *stop = cJSON_AddObjectToObject(summary, "stop");
    cJSON_AddStringToObject(stop, "reason", by_theta ? "theta_stop" : "t_end");
    cJSON_AddNumberToObject(stop, "t", t);
    cJSON_AddNumberToObject(stop, "theta", theta);
    cJSON_AddNumberToObject(stop, "omega", omega);
    cJSON_AddNumberToObject(stop, "delta", delta);
    cJSON_AddNumberToObject(stop, "row", rows > 0 ? (double)(rows - 1) : 0.0);
    return stop;
}
