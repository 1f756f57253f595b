/* models.h -- private: how compare runs the models (through their public APIs only). */
#ifndef SX_COMPARE_MODELS_H
#define SX_COMPARE_MODELS_H

#include "compare.h"

struct cJSON;

/* The analytic IC solution with the case's integrator settings: the reference.
 * *summary (may be NULL) gets the run's summary.json from the model's own builder. */
sx_status sx_compare_model_reference(const sx_case *c, const sx_topology *topo, sx_result *out,
                                     sx_compare_run_info *info, struct cJSON **summary,
                                     char *err, size_t errlen);

/* One ladder run at fixed step dt; *summary as above. */
sx_status sx_compare_model_ladder(sx_compare_ladder ladder, const sx_case *c,
                                  const sx_topology *topo, double dt, sx_result *out,
                                  sx_compare_run_info *info, struct cJSON **summary,
                                  char *err, size_t errlen);

/* 1 if the ODE model is built in. */
int sx_compare_model_have_ode(void);

/* Monotonic clock, s. */
double sx_compare_seconds(void);

#endif
