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

/* ---------------------------------------------------------------- engines
 *
 * An engine is one adapter of this shape plus one row of the registry (models.c).
 * setting: the fixed step dt (s) for fixed-step engines, the accuracy for Simbody.
 * variant: the engine's integrator/settings ("rkm"|"cpodes" for Simbody; "rk4"|"euler"|
 * "implicit"|"defaults" for MuJoCo; for ODE "world"|"quick"). Fills info (label, dt (0 for
 * adaptive), wall_time, t_stop, stopped_at_theta, constraint_separation, energy_residual,
 * steps, settings) and *summary (may be NULL). SX_ERR_INPUT with a one-line message when
 * the engine does not support the case (a key it cannot model). The study replaces the
 * label by its own (sx_compare_engine_label: a unique directory name). */
typedef sx_status (*sx_compare_engine_fn)(const sx_case *c, const sx_topology *topo,
        double setting, const char *variant, sx_result *out, sx_compare_run_info *info,
        struct cJSON **summary, char *err, size_t errlen);

/* The ODE multibody model at step `setting` (variant "world": dWorldStep, "quick":
 * dWorldQuickStep) with its default (measured) ERP and CFM. */
sx_status sx_compare_engine_ode(const sx_case *c, const sx_topology *topo, double setting,
                                const char *variant, sx_result *out, sx_compare_run_info *info,
                                struct cJSON **summary, char *err, size_t errlen);

/* The analytic equation of motion by classical RK4 at step `setting` (variant "rk4"):
 * the self-check of the study machinery. */
sx_status sx_compare_engine_rk4(const sx_case *c, const sx_topology *topo, double setting,
                                const char *variant, sx_result *out, sx_compare_run_info *info,
                                struct cJSON **summary, char *err, size_t errlen);

/* One row of the registry: an engine and its default ladder (rungs in the order they
 * are reported: the main variant from coarse to fine first, then any extra runs). */
typedef struct sx_compare_engine {
    const char *name;        /* --engines name and the run directories' prefix */
    const char *title;       /* in the report: "ODE", "Simbody", "MuJoCo" */
    sx_compare_engine_fn run;/* NULL: not built into this binary */
    int in_default_list;     /* 1: run by compare without --engines */
    int fixed_step;          /* 1: setting is a step dt (s); 0: an accuracy */
    const char *main_variant;/* the variant of the ladder's main line */
    size_t rung_count;
    sx_compare_rung rungs[SX_COMPARE_MAX_LEVELS];
} sx_compare_engine;

/* The registry, in the order of the default list. */
extern const sx_compare_engine sx_compare_engines[];
extern const size_t sx_compare_engine_count;

/* The registry row of `name`; NULL if there is none. */
const sx_compare_engine *sx_compare_engine_find(const char *name);

/* The run directory's name of one rung: "ode-dt0.001" (the main variant) or
 * "mujoco-defaults-dt0.002", "simbody-acc1e-08". */
void sx_compare_engine_label(const sx_compare_engine *e, const char *variant, double setting,
                             char *buf, size_t len);

/* One rung of engine e in this process: the adapter, then the study's label. */
sx_status sx_compare_engine_run_one(const sx_compare_engine *e, const sx_case *c,
                                    const sx_topology *topo, const sx_compare_rung *rung,
                                    sx_result *out, sx_compare_run_info *info,
                                    struct cJSON **summary, char *err, size_t errlen);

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

/* The pool of runs (compare/worker.c): with jobs >= 2 and an output directory, every
 * run in a forked worker process (at most `jobs` at a time; each writes DIR/<label>/,
 * the parent reads the result back, a %.17g round trip: the same tables as in-process);
 * otherwise one after the other in this process. */
typedef struct sx_compare_job {
    const sx_compare_engine *engine;
    sx_compare_rung rung;
    /* filled by sx_compare_pool_run: */
    sx_status status;          /* the run's (SX_ERR_INPUT: the engine refuses the case) */
    char msg[SX_ERRLEN];       /* its message when status != SX_OK */
    sx_compare_run_info info;
    sx_result *result;         /* owned by the caller afterwards (NULL on failure) */
} sx_compare_job;

/* Run jobs[0..count) (workers take them in order). A model's failure is recorded in
 * its job and does not stop the others; the return value is for the pool's own failures
 * (fork, pipe, I/O, interrupt: SX_ERR_INTERRUPTED after SIGINT/SIGTERM, every worker
 * signalled and waited for). on_done (may be NULL) is called in the parent as each job
 * ends. */
sx_status sx_compare_pool_run(const sx_case *c, const sx_topology *topo,
                              const sx_compare_study_options *opt, sx_compare_job *jobs,
                              size_t count, void (*on_done)(const sx_compare_job *job,
                                                            const sx_compare_study_options *opt),
                              char *err, size_t errlen);

/* A foreign run directory (compare/external.c): read into *out (its own topology
 * checked against topo), info filled (label, t_stop, wall_time and steps from its
 * summary.json when it has them, else NaN and -1). Absent quantities are NaN columns:
 * every error computation of the study skips them. */
sx_status sx_compare_external_read(const char *dir, const char *label, const sx_topology *topo,
                                   sx_result **out, sx_compare_run_info *info, char *err,
                                   size_t errlen);

/* The run info of a foreign run r: label (NULL or empty: dir's last name, else
 * "external"), t_stop its last row's t, wall time, separation and energy NaN, steps -1. */
void sx_compare_external_info(const sx_result *r, const char *label, const char *dir,
                              sx_compare_run_info *info);

/* Monotonic clock, s. */
double sx_compare_seconds(void);

#endif
