/* cmd_simbody.c -- scissor-xval simbody: solve a case or a linkage with the Simbody model;
 * the command's steps are engine_command.c's, the parts below are Simbody's own. */
#include "engine_command.h"
#include "mechanism.h"
#include "simbodysim.h"

#include <cjson/cJSON.h>
#include <stdio.h>

/* The command's state: its options and the run's stats. */
typedef struct simbody_command {
    sx_simbody_options opt;
    int accuracy_given;
    sx_simbody_stats stats;          /* a case's run */
    sx_simbody_linkage_stats lstats; /* a linkage's run */
} simbody_command;

static void simbody_usage(FILE *out)
{
    fputs("usage: scissor-xval simbody CASE|LINKAGE_FILE [-o DIR] [--accuracy A]\n"
          "                             [--integrator rkm|cpodes] [--no-write]\n"
          "                             [--no-clearance] [-q]\n\n"
          "Simulate a scissor case file (docs/model.md) or a linkage file (docs/linkage.md)\n"
          "with the Simbody model (a tree of mobilizers in joint coordinates, the loops\n"
          "closed by constraints with Lagrange multipliers, an error-controlled integrator).\n"
          "A case is built from its linkage (the chain's poles, K0 and joints) and writes\n"
          "trajectory.csv, hinges.csv, forces.csv and summary.json into DIR (default\n"
          "out/simbody); with units of their own ([unit.T] values that differ)\n"
          "trajectory.csv gains theta_2..theta_N. A linkage file\n"
          "(one without [mechanism]) is built from its bodies and joints (a spanning tree of\n"
          "Pin, Slider, Planar, Weld mobilizers chosen from the joint graph, the other joints\n"
          "closed by constraints) and writes bodies.csv, points.csv, reactions.csv (fx, fy,\n"
          "mz on each joint's first member by its second, at its first point), input.csv\n"
          "(t, s, s_rate, s_accel, drive, input_force, energy) and summary.json.\n\n"
          "options:\n"
          "  -o, --output DIR     output directory (default out/simbody)\n"
          "                       (without -o: refused when it holds an earlier run)\n"
          "  --accuracy A         relative accuracy of the integrator and the constraint\n"
          "                       tolerance, in [1e-14, 1) (default 1e-10 for a case file,\n"
          "                       1e-11 for a linkage file: simbody/README.md, \"Any\n"
          "                       linkage\")\n"
          "  --integrator I       rkm (Runge-Kutta-Merson, default) or cpodes (BDF)\n"
          "  --no-write           solve but write nothing\n"
          "  --no-clearance       no clearance block in summary.json (usable theta range,\n"
          "                       minimum clearance along the run: computed by default for a\n"
          "                       case of equal units and a failure to compute it is exit 1;\n"
          "                       `scissor-xval clearance` gives them on its own)\n"
          "  -q, --quiet          no summary on stdout\n"
          "  -h, --help           this text\n\n"
          "Every row is a state the integrator stepped to (no interpolation); the stop at\n"
          "theta_stop (a linkage's [input] stop) is located to 1e-12 s. Every key of both\n"
          "formats is modelled; in [drive] mode = motion the drive force is a constraint's\n"
          "multiplier and the run ends at motion_time. A linkage Simbody cannot build (a\n"
          "massless body with no massive body outboard in the tree, a body not joined to the\n"
          "ground, not one degree of freedom) is refused with one line naming it (exit 2).\n\n"
          "exit status: 0 ok, 1 solver or output failure, 2 bad input or usage, 130\n"
          "interrupted (SIGINT/SIGTERM; nothing half-written; then killed by that signal:\n"
          "a shell shows 130 or 143).\n",
          out);
}

/* ---------------------------------------------------------------- options */

enum { OPT_ACCURACY = SX_CLI_OPT_OWN, OPT_INTEGRATOR };
static const struct option simbody_longopts[] = {
    SX_CLI_ENGINE_LONGOPTS,
    {"accuracy", required_argument, NULL, OPT_ACCURACY},
    {"integrator", required_argument, NULL, OPT_INTEGRATOR},
    {NULL, 0, NULL, 0}};

static const char *integrator_name(int k)
{
    return sx_simbody_integrator_name((sx_simbody_integrator)k);
}

static int simbody_option(void *self, int ch, const char *arg)
{
    simbody_command *b = self;
    int k;
    switch (ch) {
    case OPT_ACCURACY:
        if (!sx_cli_parse_positive("--accuracy", arg, &b->opt.accuracy)) {
            return 2;
        }
        if (!(b->opt.accuracy >= SX_SIMBODY_MIN_ACCURACY && b->opt.accuracy < 1.0)) {
            sx_cli_error("--accuracy: expected a number in [%g, 1), got '%s'",
                         SX_SIMBODY_MIN_ACCURACY, arg);
            return 2;
        }
        b->accuracy_given = 1;
        return 0;
    case OPT_INTEGRATOR:
        if ((k = sx_cli_parse_choice("--integrator", arg, integrator_name, 2)) < 0) {
            return 2;
        }
        b->opt.integrator = (sx_simbody_integrator)k;
        return 0;
    default:
        return -1;
    }
}

/* A linkage file's default accuracy is its own (SX_SIMBODY_LINKAGE_DEFAULT_ACCURACY). */
static int simbody_ready(void *self, int linkage_file)
{
    simbody_command *b = self;
    if (linkage_file && !b->accuracy_given) {
        b->opt.accuracy = SX_SIMBODY_LINKAGE_DEFAULT_ACCURACY;
    }
    return 0;
}

/* "simbody PATH: Simbody 3.7.0, RK-Merson accuracy 1e-10" */
static void simbody_settings(const simbody_command *b, const char *path, const char *version)
{
    printf("simbody %s: %s, %s accuracy %g\n", path, version,
           b->opt.integrator == SX_SIMBODY_CPODES ? "CPodes" : "RK-Merson", b->opt.accuracy);
}

/* ---------------------------------------------------------------- a case */

static int simbody_check_case(void *self, const char *path, const sx_case *c)
{
    (void)self;
    char err[SX_ERRLEN];
    if (sx_simbody_check_case(c, err, sizeof err) != SX_OK) {
        sx_cli_error("%s: %s", path, err);
        return 2;
    }
    return 0;
}

static sx_status simbody_run_case(void *self, const sx_case *c, const sx_topology *topo,
                                  sx_result *res, char *err, size_t errlen)
{
    simbody_command *b = self;
    return sx_simbody_run(c, topo, &b->opt, res, &b->stats, err, errlen);
}

static cJSON *simbody_case_summary(void *self, const sx_case *c, const sx_topology *topo,
                                   const sx_result *res)
{
    simbody_command *b = self;
    return sx_simbody_summary_json("scissor-xval " SX_VERSION, c, topo, &b->opt, &b->stats, res);
}

static void simbody_case_print(void *self, const char *path, const sx_topology *topo,
                               const sx_result *res, const sx_cli_common *co)
{
    (void)res;
    const simbody_command *b = self;
    const sx_run_stats *run = &b->stats.run;
    simbody_settings(b, path, b->stats.version);
    sx_cli_print_case_stop(run, 12);
    sx_cli_print_peak_force(run, topo->joints[run->peak_force_joint].name);
    printf("  checks: constraint violation %.3g m, energy residual %.3g\n", run->max_separation,
           run->energy_residual);
    sx_cli_print_steps(run, 1, co);
}

/* ---------------------------------------------------------------- a linkage */

static sx_status simbody_run_linkage(void *self, const sx_linkage *L, sx_linkage_result **res,
                                     char *err, size_t errlen)
{
    simbody_command *b = self;
    return sx_simbody_linkage_run(L, &b->opt, res, &b->lstats, err, errlen);
}

static cJSON *simbody_linkage_summary(void *self, const sx_linkage *L,
                                      const sx_linkage_result *res)
{
    simbody_command *b = self;
    return sx_simbody_linkage_summary_json("scissor-xval " SX_VERSION, L, &b->opt, &b->lstats,
                                           res);
}

static void simbody_linkage_print(void *self, const char *path, const sx_linkage *L,
                                  const sx_linkage_result *res, const sx_cli_common *co)
{
    const simbody_command *b = self;
    const sx_simbody_linkage_stats *stats = &b->lstats;
    const size_t last = res->rows - 1;
    char counts[96];
    simbody_settings(b, path, stats->version);
    printf("  linkage %s (%s): %d mobilities, %d closure equations\n  tree: %s\n",
           L->name[0] ? L->name : path, sx_cli_linkage_counts(L, counts, sizeof counts),
           stats->mobilities, stats->constraint_equations, stats->tree);
    sx_cli_print_input_stop(stats->run.stop_reason, stats->run.t_stop, res->input[3 * last],
                            res->input[3 * last + 1] + 0.0, 12);
    if (stats->run.peak_force_joint >= 0) {
        sx_cli_print_peak_force(&stats->run, L->joints[stats->run.peak_force_joint].name);
    }
    printf("  checks: constraint violation %.3g, energy residual %.3g\n",
           stats->run.max_separation, stats->run.energy_residual);
    sx_cli_print_steps(&stats->run, 1, co);
}

static const sx_cli_engine simbody_engine = {
    .name = "simbody",
    .default_output = "out/simbody",
    .usage = simbody_usage,
    .longopts = simbody_longopts,
    .option = simbody_option,
    .ready = simbody_ready,
    .own_units_as_linkage = 0,
    .check_case = simbody_check_case,
    .run_case = simbody_run_case,
    .case_summary = simbody_case_summary,
    .case_print = simbody_case_print,
    .run_linkage = simbody_run_linkage,
    .linkage_summary = simbody_linkage_summary,
    .linkage_print = simbody_linkage_print,
};

int sx_cmd_simbody(int argc, char **argv)
{
    simbody_command b = {.opt = sx_simbody_default_options()};
    return sx_cli_engine_command(&simbody_engine, &b, argc, argv);
}
