/* cmd_mujoco.c -- scissor-xval mujoco: solve a case or a linkage with the MuJoCo model;
 * the command's steps are engine_command.c's, the parts below are MuJoCo's own. */
#include "engine_command.h"
#include "mechanism.h"
#include "mujocosim.h"

#include <cjson/cJSON.h>
#include <stdio.h>

/* The command's state: its options and the run's stats. */
typedef struct mujoco_command {
    sx_mujoco_options opt;
    sx_mujoco_stats stats;
} mujoco_command;

static void mujoco_usage(FILE *out)
{
    fputs("usage: scissor-xval mujoco CASE|LINKAGE_FILE [-o DIR] [--dt DT]\n"
          "                            [--integrator rk4|euler|implicit]\n"
          "                            [--settings tuned|defaults] [--no-write]\n"
          "                            [--no-clearance] [-q]\n\n"
          "Simulate a scissor case file (docs/model.md) or a linkage file (docs/linkage.md)\n"
          "with MuJoCo: a kinematic tree of the bodies, the loops closed by connect equality\n"
          "constraints (mujoco/README.md); a case file (one with [mechanism]) as its\n"
          "linkage. A case of equal units writes trajectory.csv, hinges.csv, forces.csv and\n"
          "summary.json into DIR (default out/mujoco). A linkage file writes bodies.csv,\n"
          "points.csv, reactions.csv (every joint: fx, fy, mz on its first member by its\n"
          "second, at its first point), input.csv (t, s, s_rate, s_accel, drive,\n"
          "input_force, energy) and summary.json. A case with units of their own ([unit.T])\n"
          "writes both sets (no clearance block: clearance places equal units only).\n\n"
          "options:\n"
          "  -o, --output DIR   output directory (default out/mujoco)\n"
          "                     (without -o: refused when it holds an earlier run)\n"
          "  --dt DT            fixed step, s (default 2.5e-4)\n"
          "  --integrator I     rk4 (default), euler (MuJoCo's default) or implicit\n"
          "  --settings S       tuned (default: nearly hard constraints, Newton at tolerance\n"
          "                     1e-14) or defaults (MuJoCo's own solref/solimp/solver: what\n"
          "                     a plain model gets; the motion is visibly wrong)\n"
          "  --no-write         solve but write nothing\n"
          "  --no-clearance     no clearance block in summary.json (usable theta range,\n"
          "                     minimum clearance along the run: computed by default and\n"
          "                     a failure to compute it is exit 1; `scissor-xval\n"
          "                     clearance` gives them on its own)\n"
          "  -q, --quiet        no summary on stdout\n"
          "  -h, --help         this text\n\n"
          "DT must divide the sample interval into whole steps or be a whole multiple of it,\n"
          "and the run may take at most 1e9 steps. Refused (exit 2, one line): [drive] mode =\n"
          "motion; in a linkage, a prismatic or fixed joint that must close a loop (the tree\n"
          "takes fixed, then prismatic joints first), a body not joined to the ground.\n\n"
          "exit status: 0 ok, 1 solver or output failure, 2 bad input or usage (a case key\n"
          "the engine does not model included), 130 interrupted (SIGINT/SIGTERM; nothing\n"
          "half-written; then killed by that signal: a shell shows 130 or 143).\n",
          out);
}

/* ---------------------------------------------------------------- options */

enum { OPT_DT = SX_CLI_OPT_OWN, OPT_INTEGRATOR, OPT_SETTINGS };
static const struct option mujoco_longopts[] = {
    SX_CLI_ENGINE_LONGOPTS,
    {"dt", required_argument, NULL, OPT_DT},
    {"integrator", required_argument, NULL, OPT_INTEGRATOR},
    {"settings", required_argument, NULL, OPT_SETTINGS},
    {NULL, 0, NULL, 0}};

static const char *integrator_name(int k)
{
    return sx_mujoco_integrator_name((sx_mujoco_integrator)k);
}

static const char *settings_name(int k)
{
    return sx_mujoco_settings_name((sx_mujoco_settings)k);
}

static int mujoco_option(void *self, int ch, const char *arg)
{
    mujoco_command *m = self;
    int k;
    switch (ch) {
    case OPT_DT:
        return sx_cli_parse_positive("--dt", arg, &m->opt.dt) ? 0 : 2;
    case OPT_INTEGRATOR:
        if ((k = sx_cli_parse_choice("--integrator", arg, integrator_name, 3)) < 0) {
            return 2;
        }
        m->opt.integrator = (sx_mujoco_integrator)k;
        return 0;
    case OPT_SETTINGS:
        if ((k = sx_cli_parse_choice("--settings", arg, settings_name, 2)) < 0) {
            return 2;
        }
        m->opt.settings = (sx_mujoco_settings)k;
        return 0;
    default:
        return -1;
    }
}

static void mujoco_set_progress(void *self, sx_cli_progress_fn fn, void *ctx)
{
    mujoco_command *m = self;
    m->opt.progress = fn;
    m->opt.progress_ctx = ctx;
}

/* A case with units of their own runs as its linkage, which takes no motion drive. */
static int mujoco_check_own_units(void *self, const char *path, const sx_case *c)
{
    (void)self;
    if (c->drive_mode == SX_DRIVE_MOTION) {
        sx_cli_error("%s: mujoco: [drive] mode = motion is not supported by this engine", path);
        return 2;
    }
    return 0;
}

/* ---------------------------------------------------------------- a case */

static int mujoco_check_case(void *self, const char *path, const sx_case *c)
{
    mujoco_command *m = self;
    char err[SX_ERRLEN];
    if (sx_mujoco_check_case(c, err, sizeof err) != SX_OK ||
        sx_mujoco_dt_check(c, m->opt.dt, err, sizeof err) != SX_OK) {
        sx_cli_error("%s: %s", path, err);
        return 2;
    }
    return 0;
}

static sx_status mujoco_run_case(void *self, const sx_case *c, const sx_topology *topo,
                                 sx_result *res, char *err, size_t errlen)
{
    mujoco_command *m = self;
    return sx_mujoco_run(c, topo, &m->opt, res, &m->stats, err, errlen);
}

static cJSON *mujoco_case_summary(void *self, const sx_case *c, const sx_topology *topo,
                                  const sx_result *res)
{
    mujoco_command *m = self;
    return sx_mujoco_summary_json("scissor-xval " SX_VERSION, c, topo, &m->opt, &m->stats, res);
}

/* The run in lines on stdout (without -q). */
static void mujoco_case_print(void *self, const char *path, const sx_topology *topo,
                              const sx_result *res, const sx_cli_common *co)
{
    (void)res;
    const mujoco_command *m = self;
    const sx_mujoco_stats *stats = &m->stats;
    char line[256];
    sx_mujoco_settings_line(&m->opt, line, sizeof line);
    printf("mujoco %s: %s, %s\n", path, stats->version, line);
    sx_cli_print_case_stop(&stats->run, 9);
    sx_cli_print_peak_force(&stats->run, topo->joints[stats->run.peak_force_joint].name);
    printf("  checks: constraint violation %.3g m (%s), energy residual %.3g, K0 residual "
           "%.3g N, MuJoCo warnings %ld\n",
           stats->run.max_separation, topo->joints[stats->run.max_separation_joint].name,
           stats->run.energy_residual, stats->run.k0_residual_max, stats->warnings);
    sx_cli_print_steps(&stats->run, 0, co);
}

static void mujoco_case_warnings(void *self, const char *path, const sx_case *c,
                                 const sx_topology *topo)
{
    const mujoco_command *m = self;
    char warning[256];
    sx_mujoco_run_warning(c, topo, &m->stats, warning, sizeof warning);
    if (warning[0] != '\0') {
        sx_cli_error("warning: mujoco %s: %s", path, warning);
    }
}

/* ---------------------------------------------------------------- a linkage */

static sx_status mujoco_run_linkage(void *self, const sx_linkage *L, sx_linkage_result **res,
                                    char *err, size_t errlen)
{
    mujoco_command *m = self;
    return sx_mujoco_linkage_run(L, &m->opt, res, &m->stats, err, errlen);
}

static cJSON *mujoco_linkage_summary(void *self, const sx_linkage *L, const sx_linkage_result *res)
{
    mujoco_command *m = self;
    return sx_mujoco_linkage_summary_json("scissor-xval " SX_VERSION, L, &m->opt, &m->stats, res);
}

static void mujoco_linkage_print(void *self, const char *path, const sx_linkage *L,
                                 const sx_linkage_result *res, const sx_cli_common *co)
{
    (void)res;
    const mujoco_command *m = self;
    const sx_mujoco_stats *stats = &m->stats;
    char line[256], counts[96];
    sx_mujoco_linkage_settings_line(&m->opt, line, sizeof line);
    printf("mujoco %s: %s, %s\n", path, stats->version, line);
    printf("  linkage %s: %s\n", L->name[0] ? L->name : path,
           sx_cli_linkage_counts(L, counts, sizeof counts));
    sx_cli_print_input_stop(stats->run.stop_reason, stats->run.t_stop, stats->run.theta_stop,
                            stats->run.omega_stop, 9);
    if (L->joint_count > 0) {
        sx_cli_print_peak_force(&stats->run, L->joints[stats->run.peak_force_joint].name);
    }
    printf("  checks: constraint violation %.3g m%s%s%s, energy residual %.3g, MuJoCo warnings "
           "%ld\n",
           stats->run.max_separation, stats->run.max_separation_joint >= 0 ? " (" : "",
           stats->run.max_separation_joint >= 0 ? L->joints[stats->run.max_separation_joint].name
                                                : "",
           stats->run.max_separation_joint >= 0 ? ")" : "", stats->run.energy_residual,
           stats->warnings);
    sx_cli_print_steps(&stats->run, 0, co);
}

static void mujoco_linkage_warnings(void *self, const char *path, const sx_linkage *L)
{
    (void)L;
    const mujoco_command *m = self;
    if (m->stats.warnings > 0) {
        sx_cli_error("warning: mujoco %s: MuJoCo raised %ld warnings", path, m->stats.warnings);
    }
}

static const sx_cli_engine mujoco_engine = {
    .name = "mujoco",
    .default_output = "out/mujoco",
    .usage = mujoco_usage,
    .longopts = mujoco_longopts,
    .option = mujoco_option,
    .own_units_as_linkage = 1,
    .check_own_units = mujoco_check_own_units,
    .set_progress = mujoco_set_progress,
    .check_case = mujoco_check_case,
    .run_case = mujoco_run_case,
    .case_summary = mujoco_case_summary,
    .case_print = mujoco_case_print,
    .case_warnings = mujoco_case_warnings,
    .run_linkage = mujoco_run_linkage,
    .linkage_summary = mujoco_linkage_summary,
    .linkage_print = mujoco_linkage_print,
    .linkage_warnings = mujoco_linkage_warnings,
};

int sx_cmd_mujoco(int argc, char **argv)
{
    mujoco_command m = {.opt = sx_mujoco_default_options()};
    return sx_cli_engine_command(&mujoco_engine, &m, argc, argv);
}
