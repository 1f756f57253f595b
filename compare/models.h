/* models.h -- private: how compare runs the models (through their public APIs only). */
#ifndef SX_COMPARE_MODELS_H
#define SX_COMPARE_MODELS_H

#include "compare_study.h"
#include "compare_foreign.h"

#include <stdint.h>

struct cJSON;

/* The reference of a study of case c: "analytic" (the closed-form IC solution,
 * analytic/) when its method represents the case (equal units), else "linkage" (the
 * general IC solver, linkage/: units of their own, which the closed form refuses). Its
 * run directory is DIR/<name>. */
const char *sx_compare_reference_name(const sx_case *c);

/* The reference run (sx_compare_reference_name) with the case's integrator settings
 * (the general solver: rk8pd at the case's [run] tolerance). *summary (may be NULL) gets
 * the run's summary.json from the model's own builder. */
sx_status sx_compare_model_reference(const sx_case *c, const sx_topology *topo, sx_result *out,
                                     sx_compare_run_info *info, struct cJSON **summary,
                                     char *err, size_t errlen);

/* The figures every engine's run shares (mechanism_run.h) into info: t_stop,
 * stopped_at_theta, constraint_separation (run->max_separation), energy_residual, steps. */
void sx_compare_info_from_run(sx_compare_run_info *info, const sx_run_stats *run);

/* ---------------------------------------------------------------- engines
 *
 * An engine is one adapter of this shape plus one row of the registry (models.c).
 * setting: the fixed step dt (s) for fixed-step engines, the accuracy for Simbody.
 * variant: the engine's integrator/settings ("rkm"|"cpodes" for Simbody; "rk4"|"euler"|
 * "implicit"|"defaults" for MuJoCo; for ODE "world"|"quick"). Fills info (label, dt (0 for
 * adaptive), wall_time_s, t_stop, stopped_at_theta, constraint_separation, energy_residual,
 * steps, settings) and *summary (may be NULL). SX_ERR_INPUT with a one-line message when
 * the engine does not support the case (a key it cannot model). The label is not the
 * adapter's: sx_compare_engine_run_one sets it (sx_compare_engine_label: a unique
 * directory name). */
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

/* The general influence-coefficient solver (linkage_solver.h) on the case's linkage
 * (sx_linkage_from_case) with rk8pd at tolerance `setting` (variant "rk8pd"); any case,
 * units of their own included (trajectory.csv then with the units' own angles). */
sx_status sx_compare_engine_linkage(const sx_case *c, const sx_topology *topo, double setting,
                                    const char *variant, sx_result *out,
                                    sx_compare_run_info *info, struct cJSON **summary,
                                    char *err, size_t errlen);

/* A rung of the general solver's ladder: variant rk8pd, a tolerance in [1e-15, 1e-3]
 * (as `linkage --tolerance`); SX_ERR_INPUT with the message otherwise (the study checks
 * it before anything runs). */
sx_status sx_compare_linkage_rung_check(const char *variant, double setting, char *err,
                                        size_t errlen);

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

/* The study's bad input before anything runs or is written: the engines and their
 * ladders (as sx_compare_study_run plans them) and an --external directory that is not
 * there. SX_ERR_INPUT with the one-line message. */
sx_status sx_compare_study_check(const sx_case *c, const sx_compare_study_options *opt,
                                 char *err, size_t errlen);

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
 * Fills info (memset first): label ("simbody-rkm-acc1e-10"), dt (0: adaptive), wall_time_s
 * (s, the run alone), t_stop, stopped_at_theta, constraint_separation (m: the largest
 * position constraint error), energy_residual (NaN where not computed), steps, settings;
 * *summary (may be NULL) from sx_simbody_summary_json with tool "scissor-xval compare". */
sx_status sx_compare_model_simbody(const sx_case *c, const sx_topology *topo,
                                   double setting, const char *variant, sx_result *out,
                                   sx_compare_run_info *info, struct cJSON **summary,
                                   char *err, size_t errlen);

/* One run of mujoco for compare's ladders. setting: the fixed step dt, s. variant: "rk4",
 * "euler", "implicit" (the tuned settings) or "defaults" (MuJoCo's own settings, Euler).
 * Fills info (memset first): label ("mujoco-rk4-dt0.00025"), dt, wall_time_s (the run
 * alone), t_stop, stopped_at_theta, constraint_separation (largest connect violation,
 * m), energy_residual, steps, settings (one line); *summary (may be NULL) from
 * sx_mujoco_summary_json with tool "scissor-xval compare". */
sx_status sx_compare_model_mujoco(const sx_case *c, const sx_topology *topo,
                                  double setting, const char *variant, sx_result *out,
                                  sx_compare_run_info *info, struct cJSON **summary,
                                  char *err, size_t errlen);

/* Write a run's directory under opt->output_dir (nothing without one): the result
 * files and its summary.json (the model's own builder, plus opt->decorate_summary's
 * blocks, plus with a fingerprint (not NULL or "") the resume block,
 * sx_compare_resume_block). Takes (frees) the summary. */
sx_status sx_compare_run_write(const sx_case *c, const sx_topology *topo, const sx_result *r,
                               const sx_compare_run_info *info, struct cJSON *summary,
                               const char *fingerprint, const sx_compare_study_options *opt,
                               char *err, size_t errlen);

/* ---------------------------------------------------------------- resume (resume.c)
 *
 * A run's fingerprint: FNV-1a 64 of the scissor-xval version, the case file's text (and
 * in table mode the force table's text and values), the engine's name, variant and
 * setting, the sample interval and whether the summary is decorated (clearance). */

/* The case's part, read from c->path (and c->force_table_path): 0 when there is no file
 * to read (a case made in memory): its runs get no fingerprint and are never reused. */
int sx_compare_case_hash(const sx_case *c, uint64_t *hash);

/* "0123456789abcdef" (16 hex digits) into out. The reference is engine "analytic",
 * variant "", setting 0. */
void sx_compare_fingerprint(uint64_t case_hash, const char *engine, const char *variant,
                            double setting, const sx_case *c, int decorated, char *out,
                            size_t len);

/* Add summary.json's "compare_resume" block for the run written in dir: the
 * fingerprint, the version, each result file's size and FNV-1a 64, the run info (doubles
 * exact, NaN as null). */
sx_status sx_compare_resume_block(struct cJSON *summary, const char *dir,
                                  const char *fingerprint, const sx_compare_run_info *info,
                                  char *err, size_t errlen);

/* 1 when dir is a complete run of this fingerprint: summary.json parses, its
 * compare_resume block has the fingerprint and the run info, and each result file is
 * there with the size and hash it was written with (so a truncated or rewritten file,
 * a run of an older version, a run whose write was interrupted never match); *info
 * (may be NULL) gets the stored run info. */
int sx_compare_run_reusable(const char *dir, const char *fingerprint, sx_compare_run_info *info);

/* 1 when the study (c, opt, as sx_compare_study_run plans it) would reuse the run
 * directory opt->output_dir/name (the reference's or one of its rungs'), with
 * opt->resume; the earlier study's clean-up keeps exactly these. */
int sx_compare_study_reusable(const sx_case *c, const sx_compare_study_options *opt,
                              const char *name);

/* The pool of runs (compare/worker.c): with jobs >= 2 and an output directory, every
 * run in a forked worker process (at most `jobs` at a time; each writes DIR/<label>/,
 * the parent reads the result back, a %.17g round trip: the same tables as in-process);
 * otherwise one after the other in this process. */
typedef struct sx_compare_job {
    const sx_compare_engine *engine;
    sx_compare_rung rung;
    char fingerprint[24];      /* "" : none (never reused, none stored) */
    /* filled by sx_compare_pool_run: */
    int reused;                /* 1: read back from its complete directory, not run */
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

/* A foreign run (compare/external.c): its rows on its own times (NaN in the columns it
 * lacks), which columns it has, whether its last row is its stop instant, its columns
 * of no name of ours, and its run info (label; t_stop NaN without a stop row; wall time
 * and steps from its summary.json when it has them, else NaN and -1). */
typedef struct sx_compare_external {
    const sx_result *run;
    sx_result *owned;           /* run when read from a directory */
    unsigned char *present;     /* [sx_compare_columns(topo)] */
    int has_stop_row;
    char extra[1024];           /* "FILE: NAME, ..." */
    sx_compare_run_info info;
} sx_compare_external;

/* Read DIR with the tolerant reader (sx_compare_foreign_read). SX_ERR_INPUT, one line
 * naming the file: not a result directory, unreadable, columns of another unit count. */
sx_status sx_compare_external_read(const char *dir, const char *label, const sx_topology *topo,
                                   sx_compare_external *x, char *err, size_t errlen);

/* A caller's result in memory (not copied) as the foreign run: the columns its first
 * row has, its last row its stop instant. */
sx_status sx_compare_external_of(const sx_result *r, const char *label, const sx_topology *topo,
                                 sx_compare_external *x, char *err, size_t errlen);

void sx_compare_external_free(sx_compare_external *x);

/* How a foreign run was brought onto common times with a run of ours. */
enum { SX_ALIGN_SAME = 0, SX_ALIGN_EXT_RESAMPLED = 1, SX_ALIGN_REF_RESAMPLED = 2 };
typedef struct sx_compare_alignment {
    int mode;          /* SAME: its regular rows on ref's sample times (no resampling);
                        * EXT_RESAMPLED: another grid as fine as ref's: it is resampled
                        * onto ref's regular times inside its span; REF_RESAMPLED: a
                        * coarser grid: ref resampled onto its regular times */
    double h_ref, h_ext; /* mean sample spacing of the regular rows, s */
    size_t compared;   /* regular rows compared */
    size_t left_out;   /* times outside the other run's span */
    int stop_pair;     /* 1: the last rows of *a, *b are the two stop instants */
    double estimate[SX_COMPARE_Q_COUNT]; /* the resampling's error estimate (sx_compare_resample)
                                          * of the worst column per quantity; NaN: none */
} sx_compare_alignment;

/* ref (the reference or an engine's run, ending with its stop row) and x on common
 * times: *a ref's values, *b x's, row k of both at the same time, the stop pair last
 * when x flags its stop row. Resampling with GSL's cubic spline (sx_compare_resample). */
sx_status sx_compare_external_align(const sx_result *ref, const sx_compare_external *x,
                                    const sx_topology *topo, sx_result **a, sx_result **b,
                                    sx_compare_alignment *al, char *err, size_t errlen);

/* report.md's paragraph and table on the foreign run (malloc'ed markdown; NULL: out of
 * memory): where it was read from, its columns (absent, partly there, extra), its stop
 * row, its grid and how it was compared, its errors lv beside the resampling estimate. */
char *sx_compare_external_notes(const sx_compare_external *x, const sx_compare_alignment *al,
                                const sx_compare_level *lv, const sx_topology *topo,
                                const char *dir);

/* The run info of a foreign run r: label (NULL or empty: dir's last name, else
 * "external"), t_stop its last row's t, wall time, separation and energy NaN, steps -1. */
void sx_compare_external_info(const sx_result *r, const char *label, const char *dir,
                              sx_compare_run_info *info);

/* Monotonic clock, s. */
double sx_compare_seconds(void);

#endif
