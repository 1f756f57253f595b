/* cmd_ode.c -- scissor-xval ode: solve a case or a linkage with the ODE multibody model;
 * the command's steps are engine_command.c's, the parts below are ODE's own. */
#include "engine_command.h"
#include "mechanism.h"
#include "odesim.h"
#include "odesim_linkage.h"

#include <cjson/cJSON.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

/* The command's state: its options, the run's stats and the verdict on them. */
typedef struct ode_command {
    sx_odesim_options opt;
    int allow_coarse, estimate;
    sx_odesim_stats stats;          /* a case's run */
    sx_odesim_linkage_stats lstats; /* a linkage's run */
    sx_odesim_health verdict;
    sx_odesim_force_error fe, at_ok; /* the peak-force error and that of the advised dt */
    double dt_ok;                    /* the advised dt (NaN: none) */
    char health_line[900], force_line[900]; /* the warnings ("": none) */
} ode_command;

static void ode_usage(FILE *out)
{
    fputs("usage: scissor-xval ode CASE|LINKAGE_FILE [-o DIR] [--dt DT]\n"
          "                         [--stepper world|quick] [--erp E] [--cfm C]\n"
          "                         [--allow-coarse] [--no-estimate]\n"
          "                         [--no-write] [--no-clearance] [-q]\n\n"
          "Simulate a scissor case (docs/model.md) with the Open Dynamics Engine multibody\n"
          "model (every pole a rigid body, every hinge an ODE joint) and write\n"
          "trajectory.csv, hinges.csv, forces.csv and summary.json into DIR (default\n"
          "out/ode).\n"
          "LINKAGE_FILE: a linkage file (docs/linkage.md; a file without [mechanism]):\n"
          "every body an ODE body, every joint an ODE joint (odesim/README.md, \"Any\n"
          "linkage\"), written as bodies.csv, points.csv, reactions.csv (on each joint's\n"
          "first member by its second, at its first point), input.csv (input_force is NaN:\n"
          "ODE gives no generalized force) and summary.json. A scissor case whose units\n"
          "differ ([unit.T]) runs the same way as its linkage and writes both sets of files\n"
          "(trajectory.csv with theta_2..theta_N; no clearance block, no peak-force\n"
          "estimate; in motion mode the scissor files only, K0 driven by its servo). What\n"
          "ODE cannot represent (a massless body other than a slide block, a motion drive\n"
          "off the input's revolute joint, ...) is refused in one line, exit 2.\n\n"
          "options:\n"
          "  -o, --output DIR   output directory (default out/ode)\n"
          "                     (without -o: refused when it holds an earlier run)\n"
          "  --dt DT            fixed step, s (default 1e-4)\n"
          "  --stepper S        world (dWorldStep, default) or quick (dWorldQuickStep)\n"
          "  --erp E            error reduction parameter in [0, 1] (default 1)\n"
          "  --cfm C            constraint force mixing >= 0 (default 1e-8 * dt)\n"
          "  --allow-coarse     write the results even when the run's health figures are\n"
          "                     past the hard limits (see below)\n"
          "  --no-estimate      skip the second run at 2 dt that estimates the peak-force\n"
          "                     error (it adds ~1/2 of the run's stepping)\n"
          "  --no-write         solve (health figures included) but write nothing\n"
          "  --no-clearance     no clearance block in summary.json (usable theta range,\n"
          "                     minimum clearance along the run: computed by default and\n"
          "                     a failure to compute it is exit 1; `scissor-xval\n"
          "                     clearance` gives them on its own)\n"
          "  -q, --quiet        no summary on stdout\n"
          "  -h, --help         this text\n\n"
          "DT must divide the sample interval into whole steps or be a whole multiple of it,\n"
          "and the run may take at most 1e9 steps.\n"
          "Health: a joint separation above 1e-3 of the pole length or an energy residual\n"
          "above 1e-2 is a warning (in summary.json \"warnings\"); above 1e-2 of the pole\n"
          "length or 5e-2 the run is no result: nothing is written, exit 1 (unless\n"
          "--allow-coarse).\n"
          "Peak-force error: a second run at 2 dt; each run's peak read on the quadratic\n"
          "through the steps around it, then Richardson for order 2 (summary.json\n"
          "\"force_error\"). Above 1 % of the peak it is a warning. A warned run names a\n"
          "--dt that should do: the largest step sample_interval * 2^k below DT whose run\n"
          "is healthy with an estimated error under 1 %, found by running them.\n\n"
          "exit status: 0 ok, 1 solver or output failure or a run past the health limits,\n"
          "2 bad input or usage, 130 interrupted (SIGINT/SIGTERM; nothing half-written).\n",
          out);
}


/* ---------------------------------------------------------------- options */

enum { OPT_DT = SX_CLI_OPT_OWN, OPT_STEPPER, OPT_ERP, OPT_CFM, OPT_ALLOW_COARSE,
       OPT_NO_ESTIMATE };
static const struct option ode_longopts[] = {
    SX_CLI_ENGINE_LONGOPTS,
    {"dt", required_argument, NULL, OPT_DT},
    {"stepper", required_argument, NULL, OPT_STEPPER},
    {"erp", required_argument, NULL, OPT_ERP},
    {"cfm", required_argument, NULL, OPT_CFM},
    {"allow-coarse", no_argument, NULL, OPT_ALLOW_COARSE},
    {"no-estimate", no_argument, NULL, OPT_NO_ESTIMATE},
    {NULL, 0, NULL, 0}};

static const char *stepper_name(int k)
{
    return sx_odesim_stepper_name((sx_odesim_stepper)k);
}

static int parse_nonnegative(const char *option, const char *text, double *out)
{
    char *end = NULL;
    double v = strtod(text, &end);
    if (end == text || *end != '\0' || !(v >= 0.0) || v > 1e300) {
        sx_cli_error("%s: expected a number >= 0, got '%s'", option, text);
        return 0;
    }
    *out = v;
    return 1;
}

static int ode_option(void *self, int ch, const char *arg)
{
    ode_command *o = self;
    int k;
    switch (ch) {
    case OPT_DT:
        return sx_cli_parse_positive("--dt", arg, &o->opt.dt) ? 0 : 2;
    case OPT_STEPPER:
        if ((k = sx_cli_parse_choice("--stepper", arg, stepper_name, 2)) < 0) {
            return 2;
        }
        o->opt.stepper = (sx_odesim_stepper)k;
        return 0;
    case OPT_ERP:
        return parse_nonnegative("--erp", arg, &o->opt.erp) ? 0 : 2;
    case OPT_CFM:
        return parse_nonnegative("--cfm", arg, &o->opt.cfm) ? 0 : 2;
    case OPT_ALLOW_COARSE:
        o->allow_coarse = 1;
        return 0;
    case OPT_NO_ESTIMATE:
        o->estimate = 0;
        return 0;
    default:
        return -1;
    }
}

static int ode_ready(void *self, int linkage_file)
{
    (void)linkage_file;
    ode_command *o = self;
    char err[SX_ERRLEN];
    if (sx_odesim_options_validate(&o->opt, err, sizeof err) != SX_OK) {
        sx_cli_error("%s", err);
        return 2;
    }
    return 0;
}

static void ode_set_progress(void *self, sx_cli_progress_fn fn, void *ctx)
{
    ode_command *o = self;
    o->opt.progress = fn;
    o->opt.progress_ctx = ctx;
}

/* A run past the health limits is no result: refused unless --allow-coarse. */
static int ode_refuse_hopeless(const ode_command *o, const char *path)
{
    if (o->verdict == SX_ODESIM_HEALTH_HOPELESS && !o->allow_coarse) {
        sx_cli_error("ode %s: %s; nothing written (--allow-coarse writes it anyway)", path,
                     o->health_line);
        return 1;
    }
    return 0;
}

/* The health and peak-force warnings of a finished run on stderr. */
static void ode_warnings(const ode_command *o, const char *path)
{
    if (o->verdict != SX_ODESIM_HEALTH_OK) {
        sx_cli_error("warning: ode %s: %s", path, o->health_line);
    }
    if (o->force_line[0] != '\0') {
        sx_cli_error("warning: ode %s: %s", path, o->force_line);
    }
}

/* ---------------------------------------------------------------- a case */

static int ode_check_case(void *self, const char *path, const sx_case *c)
{
    ode_command *o = self;
    char err[SX_ERRLEN];
    if (sx_odesim_dt_check(c, o->opt.dt, err, sizeof err) != SX_OK) {
        sx_cli_error("ode %s: %s", path, err);
        return 2;
    }
    return 0;
}

static sx_status ode_run_case(void *self, const sx_case *c, const sx_topology *topo,
                              sx_result *res, char *err, size_t errlen)
{
    ode_command *o = self;
    return sx_odesim_run(c, topo, &o->opt, res, &o->stats, err, errlen);
}

/* The run's health (sx_odesim_health_check) and its peak-force error (one more run at
 * 2 dt, odesim/README.md; none with !estimate or a hopeless run), the advice of a step
 * that should do when either is bad: the warning lines health_line and force_line ("":
 * none; line_len each). A failure of the extra runs: its status, err. */
static sx_status ode_judge(const sx_case *c, const sx_topology *topo, const sx_odesim_options *opt,
                           const sx_odesim_stats *stats, int estimate,
                           sx_odesim_health *verdict_out, sx_odesim_force_error *fe,
                           double *dt_ok, sx_odesim_force_error *at_ok, char *health_line,
                           char *force_line, size_t line_len, char *err, size_t errlen)
{
    /* a run that holds its joints this badly is no result: refused, or flagged */
    char health[512];
    sx_odesim_health verdict = sx_odesim_health_check(c, opt, stats, health, sizeof health);
    *verdict_out = verdict;
    /* the peak-force error, from one more run at 2 dt (odesim/README.md) */
    *fe = (sx_odesim_force_error){.dt = opt->dt, .coarse_dt = NAN};
    sx_status st = SX_OK;
    if (verdict == SX_ODESIM_HEALTH_HOPELESS) {
        snprintf(fe->note, sizeof fe->note, "not estimated: the run is past the health limits");
    } else if (!estimate) {
        snprintf(fe->note, sizeof fe->note, "not estimated (--no-estimate)");
    } else if ((st = sx_odesim_force_error_estimate(c, topo, opt, stats, fe, err, errlen)) !=
               SX_OK) {
        return st;
    }
    const int force_bad = fe->estimated && fe->rel_error > SX_ODESIM_FORCE_ERROR_WARN;
    *dt_ok = NAN;
    *at_ok = (sx_odesim_force_error){0};
    char advice[320] = "";
    if (verdict != SX_ODESIM_HEALTH_OK || force_bad) {
        if ((st = sx_odesim_suggest_dt(c, topo, opt, stats, dt_ok, at_ok, err, errlen)) !=
            SX_OK) {
            return st;
        }
        if (isfinite(*dt_ok)) {
            snprintf(advice, sizeof advice,
                     "; --dt %g should do (its estimated peak-force error %.2g %%, from runs at "
                     "%g and %g s)",
                     *dt_ok, 100.0 * at_ok->rel_error, *dt_ok, at_ok->coarse_dt);
        } else {
            snprintf(advice, sizeof advice,
                     "; no step down to %g s brought the estimated peak-force error under 1 %%",
                     opt->dt / 65536.0);
        }
    }
    if (verdict != SX_ODESIM_HEALTH_OK) {
        snprintf(health_line, line_len, "%s%s", health, advice);
    }
    if (force_bad) {
        snprintf(force_line, line_len,
                 "estimated peak-force error %.2g %% of the peak (%.6g N against %.6g N "
                 "extrapolated from this run and one at dt %g s; above %g %%%s)%s",
                 100.0 * fe->rel_error, fe->peak_force, fe->peak_extrapolated, fe->coarse_dt,
                 100.0 * SX_ODESIM_FORCE_ERROR_WARN,
                 fe->reliable ? "" : "; indicative only: a run is past the health warning levels",
                 verdict == SX_ODESIM_HEALTH_OK ? advice : "");
    } else if (!fe->estimated && verdict != SX_ODESIM_HEALTH_HOPELESS && estimate) {
        snprintf(force_line, line_len, "peak-force error %s", fe->note);
    }
    return SX_OK;
}

static int ode_judge_case(void *self, const char *path, const sx_case *c,
                          const sx_topology *topo)
{
    ode_command *o = self;
    char err[SX_ERRLEN];
    const sx_status st = ode_judge(c, topo, &o->opt, &o->stats, o->estimate, &o->verdict, &o->fe,
                                   &o->dt_ok, &o->at_ok, o->health_line, o->force_line,
                                   sizeof o->health_line, err, sizeof err);
    if (st != SX_OK) {
        fprintf(stderr, "%s: %s\n", c->path, err);
        return sx_status_exit_code(st);
    }
    return ode_refuse_hopeless(o, path);
}

static cJSON *ode_case_summary(void *self, const sx_case *c, const sx_topology *topo,
                               const sx_result *res)
{
    ode_command *o = self;
    cJSON *summary = sx_odesim_summary_json("scissor-xval " SX_VERSION, c, topo, &o->opt,
                                            &o->stats, res, o->health_line);
    if (summary != NULL) {
        sx_odesim_summary_force_error(summary, &o->fe, o->dt_ok, &o->at_ok);
        if (o->force_line[0] != '\0') {
            cJSON_AddItemToArray(cJSON_GetObjectItem(summary, "warnings"),
                                 cJSON_CreateString(o->force_line));
        }
    }
    return summary;
}

/* The run in lines on stdout (without -q). */
static void ode_case_print(void *self, const char *path, const sx_topology *topo,
                           const sx_result *res, const sx_cli_common *co)
{
    (void)res;
    const ode_command *o = self;
    const sx_odesim_stats *stats = &o->stats;
    const sx_odesim_force_error *fe = &o->fe;
    printf("ode %s: %s dt %g erp %g cfm %g\n", path, sx_odesim_stepper_name(o->opt.stepper),
           o->opt.dt, o->opt.erp, sx_odesim_effective_cfm(&o->opt, o->opt.dt));
    sx_cli_print_case_stop(&stats->run, 9);
    sx_cli_print_peak_force(&stats->run, topo->joints[stats->run.peak_force_joint].name);
    if (fe->estimated) {
        printf("  peak-force error: estimated %.2g %% (%.6g N extrapolated from this run and "
               "one at dt %g s)%s\n",
               100.0 * fe->rel_error, fe->peak_extrapolated, fe->coarse_dt,
               fe->reliable ? "" : ", indicative only");
    } else {
        printf("  peak-force error: %s\n", fe->note);
    }
    printf("  health: separation %.3g m (%s), i_11 off axis %.3g m, z %.3g m, tilt %.3g rad, "
           "energy residual %.3g, ODE messages %ld\n",
           stats->run.max_separation, topo->joints[stats->run.max_separation_joint].name,
           stats->max_axis_offset, stats->max_z, stats->max_tilt, stats->run.energy_residual,
           stats->messages);
    sx_cli_print_steps(&stats->run, 0, co);
}

static void ode_case_warnings(void *self, const char *path, const sx_case *c,
                              const sx_topology *topo)
{
    (void)c;
    (void)topo;
    ode_warnings(self, path);
}

/* ---------------------------------------------------------------- a linkage */

static int ode_check_linkage(void *self, const char *path, const sx_linkage *L)
{
    ode_command *o = self;
    char err[SX_ERRLEN];
    sx_status st = sx_odesim_linkage_dt_check(L, o->opt.dt, err, sizeof err);
    if (st != SX_OK) {
        sx_cli_error("ode %s: %s", path, err);
        return 2;
    }
    if ((st = sx_odesim_linkage_check(L, &o->opt, err, sizeof err)) != SX_OK) {
        fprintf(stderr, "%s: %s\n", path, err); /* refused before any output exists */
        return sx_status_exit_code(st);
    }
    return 0;
}

static sx_status ode_run_linkage(void *self, const sx_linkage *L, sx_linkage_result **res,
                                 char *err, size_t errlen)
{
    ode_command *o = self;
    return sx_odesim_linkage_run(L, &o->opt, res, &o->lstats, err, errlen);
}

static int ode_judge_linkage(void *self, const char *path, const sx_linkage *L)
{
    ode_command *o = self;
    o->verdict = sx_odesim_linkage_health(L, &o->opt, &o->lstats, o->health_line,
                                          sizeof o->health_line);
    return ode_refuse_hopeless(o, path);
}

static cJSON *ode_linkage_summary(void *self, const sx_linkage *L, const sx_linkage_result *res)
{
    ode_command *o = self;
    return sx_odesim_linkage_summary_json("scissor-xval " SX_VERSION, L, &o->opt, &o->lstats, res,
                                          o->health_line);
}

/* The linkage run in lines on stdout (without -q). */
static void ode_linkage_print(void *self, const char *path, const sx_linkage *L,
                              const sx_linkage_result *res, const sx_cli_common *co)
{
    (void)res;
    const ode_command *o = self;
    const sx_odesim_linkage_stats *s = &o->lstats;
    char counts[96];
    printf("ode %s (%s: %s): %s dt %g erp %g cfm %g\n", path, L->name[0] ? L->name : "linkage",
           sx_cli_linkage_counts(L, counts, sizeof counts), sx_odesim_stepper_name(o->opt.stepper),
           o->opt.dt, o->opt.erp, sx_odesim_effective_cfm(&o->opt, o->opt.dt));
    sx_cli_print_input_stop(s->run.stop_reason, s->run.t_stop, s->run.theta_stop,
                            s->run.omega_stop, 9);
    if (L->joint_count > 0)
        sx_cli_print_peak_force(&s->run, L->joints[s->run.peak_force_joint].name);
    printf("  health: separation %.3g m (%s), z %.3g m, tilt %.3g rad, energy residual %.3g, "
           "ODE messages %ld\n",
           s->run.max_separation,
           s->run.max_separation_joint >= 0 ? L->joints[s->run.max_separation_joint].name : "-",
           s->max_z, s->max_tilt, s->run.energy_residual, s->messages);
    sx_cli_print_steps(&s->run, 0, co);
}

static void ode_linkage_warnings(void *self, const char *path, const sx_linkage *L)
{
    (void)L;
    ode_warnings(self, path);
}

static const sx_cli_engine ode_engine = {
    .name = "ode",
    .default_output = "out/ode",
    .usage = ode_usage,
    .longopts = ode_longopts,
    .option = ode_option,
    .ready = ode_ready,
    .own_units_as_linkage = 1,
    .own_units_motion_as_case = 1, /* K0's servo: sx_odesim_run */
    .set_progress = ode_set_progress,
    .check_case = ode_check_case,
    .run_case = ode_run_case,
    .judge_case = ode_judge_case,
    .case_summary = ode_case_summary,
    .case_print = ode_case_print,
    .case_warnings = ode_case_warnings,
    .check_linkage = ode_check_linkage,
    .run_linkage = ode_run_linkage,
    .judge_linkage = ode_judge_linkage,
    .linkage_summary = ode_linkage_summary,
    .linkage_print = ode_linkage_print,
    .linkage_warnings = ode_linkage_warnings,
};

int sx_cmd_ode(int argc, char **argv)
{
    ode_command o = {.opt = sx_odesim_default_options(), .estimate = 1};
    return sx_cli_engine_command(&ode_engine, &o, argc, argv);
}
