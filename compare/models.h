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

/* One run of simbody for compare's ladders. setting: the relative accuracy (1e-6 ...
 * 1e-12). variant: "rkm" (RungeKuttaMersonIntegrator) or "cpodes"; NULL: rkm.
 * Fills info (memset first): label ("simbody-rkm-acc1e-10"), dt (0: adaptive), wall_time
 * (s, the run alone), t_stop, stopped_at_theta, constraint_separation (m: the largest
 * position constraint error), energy_residual (NaN where not computed), steps, settings;
 * *summary (may be NULL) from sx_simbody_summary_json with tool "scissor-xval compare". */
sx_status sx_compare_model_simbody(const sx_case *c, const sx_topology *topo,
                                   double setting, const char *variant, sx_result *out,
                                   sx_compare_run_info *info, struct cJSON **summary,
                                   char *err, size_t errlen);

/* One run of mujoco for compare's ladders. setting: the fixed step dt, s. variant: "rk4",
 * "euler", "implicit" (the tuned settings) or "defaults" (MuJoCo's own settings, Euler).
 * Fills info (memset first): label ("mujoco-rk4-dt0.00025"), dt, wall_time (the run
 * alone), t_stop, stopped_at_theta, constraint_separation (largest connect violation,
 * m), energy_residual, steps, settings (one line); *summary (may be NULL) from
 * sx_mujoco_summary_json with tool "scissor-xval compare". */
sx_status sx_compare_model_mujoco(const sx_case *c, const sx_topology *topo,
                                  double setting, const char *variant, sx_result *out,
                                  sx_compare_run_info *info, struct cJSON **summary,
                                  char *err, size_t errlen);

/* Write a run's directory under opt->output_dir (nothing without one): the result
 * files and its summary.json (the model's own builder, plus opt->decorate_summary's
 * blocks). Takes (frees) the summary. */
sx_status sx_compare_run_write(const sx_case *c, const sx_topology *topo, const sx_result *r,
                               const sx_compare_run_info *info, struct cJSON *summary,
                               const sx_compare_study_options *opt, char *err, size_t errlen);

/* The finest rung in a worker process (compare/worker.c). */
typedef struct sx_compare_worker {
    int pid; /* > 0 while running */
    int fd;  /* the report pipe */
} sx_compare_worker;

/* Fork the worker for opt->dt[level]; it writes DIR/<label>/ and reports. */
sx_status sx_compare_worker_start(const sx_case *c, const sx_topology *topo,
                                  const sx_compare_study_options *opt, size_t level,
                                  sx_compare_worker *job, char *err, size_t errlen);

/* Wait for the worker (forwarding SIGTERM after a SIGINT/SIGTERM of ours), take its
 * figures into lv and its result, read back from its directory, into *result. */
sx_status sx_compare_worker_finish(sx_compare_worker *job, const sx_compare_study_options *opt,
                                   sx_compare_level *lv, sx_result **result, char *err,
                                   size_t errlen);

/* After a failure: SIGTERM to a running worker, then wait for it (no-op if none). */
void sx_compare_worker_stop(sx_compare_worker *job);

/* Monotonic clock, s. */
double sx_compare_seconds(void);

#endif
