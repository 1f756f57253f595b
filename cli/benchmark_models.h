/* benchmark_models.h -- the models `scissor-xval benchmark` runs a problem in (the general
 * IC solver and the three engines, each through its linkage run), their work-precision
 * ladders and one run at one setting. Used by cmd_benchmark.c only. */
#ifndef SX_CLI_BENCHMARK_MODELS_H
#define SX_CLI_BENCHMARK_MODELS_H

#include "benchmark.h"
#include "mechanism_linkage.h"
#include "mechanism_linkage_result.h"

enum { SX_BM_LINKAGE, SX_BM_ODE, SX_BM_SIMBODY, SX_BM_MUJOCO, SX_BM_COUNT };
extern const char *const sx_bm_model_names[SX_BM_COUNT]; /* linkage, ode, simbody, mujoco */

/* One rung of a model's ladder. */
typedef struct sx_bm_setting {
    int model;
    double value;   /* linkage: rk8pd tolerance; ode, mujoco: the step dt (s); simbody: its
                       relative accuracy */
    int defaults;   /* mujoco: MuJoCo's own solver settings and Euler (a row shown for what
                       they give; not on the ladder) */
    char label[48]; /* benchmark.csv's setting: tolerance=1e-08, dt=5e-04, accuracy=1e-10,
                       rk4_dt=5e-04, defaults_euler_dt=2.5e-04 */
    char
        tag[48]; /* the results file's: 1e-08, dt5e-04, acc1e-10, rk4-dt5e-04, defaults-dt2.5e-04 */
    char skipped[192]; /* non-empty: the rung is listed, not run, and this says why (its
                          measured cost beyond the quick ladder's budget) */
} sx_bm_setting;

/* The ladder of model for problem p (quick: the reduced one), loosest first, into out (at
 * most max); its length. The steps: ode and mujoco 1e-3, 5e-4, 2.5e-4 s (andrews, 0.03 s
 * long: 1e-5, 5e-6, 2.5e-6 s, dividing its output interval 3e-4 s); quick the first two;
 * simbody 1e-6, 1e-8, 1e-10 and its tightest SX_SIMBODY_MIN_ACCURACY (quick: 1e-6, 1e-10);
 * mujoco also its defaults row at the finest step. Quick skips (s.skipped) the rungs that
 * cost more than ~10 s CPU (measured, docs/benchmarks-problems.md): A02 in ODE (198 s at
 * dt 1e-3), A02's Simbody 1e-10 (42 s, then fails), A01's Simbody 1e-10 (27 s: 1e-8 instead) and
 * MuJoCo 5e-4 on A01 (11 s) and on A02 (11 s at 1e-3, twice that at 5e-4). */
int sx_bm_ladder(int model, sx_bench_problem p, int quick, sx_bm_setting *out, int max);

/* Whether this build has model (1), else 0 and why ("this build has no Simbody engine
 * (configure with -DSX_WITH_SIMBODY=ON)"). */
int sx_bm_available(int model, char *why, size_t len);

/* What a run gives beside its samples. */
typedef struct sx_bm_figures {
    long steps, rejected;   /* integrator steps; rejected: the IC solver's only (else 0) */
    double energy_residual; /* the model's own (max |E - E0| over its scale; NaN if none) */
} sx_bm_figures;

/* Run L at setting s: *res (sx_linkage_result_destroy) and fig. The model's own status and
 * its one line in err: SX_ERR_INPUT is its refusal, SX_ERR_INTERRUPTED an interrupt. */
sx_status sx_bm_run(const sx_bm_setting *s, const sx_linkage *L, sx_linkage_result **res,
                    sx_bm_figures *fig, char *err, size_t errlen);

#endif /* SX_CLI_BENCHMARK_MODELS_H */
