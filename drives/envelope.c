/* envelope.c -- joint force magnitude against theta, binned: the largest |F| of each
 * joint in each theta bin, over one run or (the envelope) over several, with the run
 * that sets it. */
#include "drives.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

sx_status sx_drives_envelope_init(sx_drives_envelope *env, const sx_topology *topo,
                                  size_t bins, double theta_lo, double theta_hi)
{
    memset(env, 0, sizeof *env);
    size_t n = (size_t)topo->joint_count * bins;
    env->bins = bins;
    env->theta_lo = theta_lo;
    env->theta_hi = theta_hi;
    env->force = malloc(n * sizeof *env->force);
    env->drive = malloc(n * sizeof *env->drive);
    env->t = malloc(n * sizeof *env->t);
    if (env->force == NULL || env->drive == NULL || env->t == NULL) {
        sx_drives_envelope_free(env);
        return SX_ERR_NOMEM;
    }
    for (size_t k = 0; k < n; k++) {
        env->force[k] = NAN;
        env->drive[k] = -1;
        env->t[k] = NAN;
    }
    return SX_OK;
}

void sx_drives_envelope_add(sx_drives_envelope *env, const sx_topology *topo,
                            const sx_result *r, int drive_index)
{
    const double width = (env->theta_hi - env->theta_lo) / (double)env->bins;
    for (size_t row = 0; row < r->rows; row++) {
        double u = (r->theta[row] - env->theta_lo) / width;
        size_t b = u <= 0.0 || !isfinite(u) ? 0 : (size_t)u;
        if (b >= env->bins) {
            b = env->bins - 1;
        }
        for (int j = 0; j < topo->joint_count; j++) {
            const double *f = sx_result_force(r, row, j);
            double mag = hypot(f[0], f[1]);
            size_t k = (size_t)j * env->bins + b;
            if (isnan(env->force[k]) || mag > env->force[k]) {
                env->force[k] = mag;
                env->drive[k] = drive_index;
                env->t[k] = r->t[row];
            }
        }
    }
}

void sx_drives_envelope_free(sx_drives_envelope *env)
{
    free(env->force);
    free(env->drive);
    free(env->t);
    env->force = NULL;
    env->drive = NULL;
    env->t = NULL;
}
