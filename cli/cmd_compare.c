/* cmd_compare.c -- scissor-xval compare CASE: the analytic-vs-ODE dt-ladder study. */
#include "commands.h"
#include "compare.h"

#include <errno.h>
#include <getopt.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

static void compare_usage(FILE *out)
{
    fputs("usage: scissor-xval compare CASE [-o DIR] [--dt LIST] [--ladder ode|rk4]\n"
          "                               [--jobs N] [--no-plots] [--no-audit] [--no-probe] [-q]\n\n"
          "Run the analytic solver (the reference) and the ODE model over a ladder of time\n"
          "steps and write into DIR: analytic/, ode-dt*/ (result files), errors.csv (one row\n"
          "per dt: theta, omega, delta, worst hinge position/velocity/acceleration, worst\n"
          "joint force, as max abs and relative to peak; constraint separation, energy\n"
          "residual, wall time), convergence.csv (observed order between successive dt),\n"
          "joints.csv (per-joint force errors at the finest dt), theta-bins.csv (errors by\n"
          "theta), errors.json (all tables, Richardson estimate, verdict), report.md and\n"
          "plots/ (gnuplot PNG + SVG; a missing gnuplot is a warning).\n\n"
          "  -o, --output DIR   output directory (default out/compare/<case name>)\n"
          "  --dt LIST          comma-separated decreasing steps in s, each dividing the\n"
          "                     sample interval (default 1e-3,5e-4,...,3.125e-5)\n"
          "  --ladder M         ode (default): the ODE multibody model; rk4: the analytic\n"
          "                     equation with fixed-step RK4 (self-check of the study)\n"
          "  --jobs N           1: run everything in this process; 2 (default): the finest\n"
          "                     dt in a second process (read back from its files)\n"
          "  --no-plots         skip the plots\n"
          "  --no-probe         skip the force probe (probe.md, probe.csv: one ODE step from\n"
          "                     exact states vs the analytic forces)\n"
          "  --no-audit         skip the paper audit (audit.md, audit.json: eq. 35 as\n"
          "                     printed vs the IC solution and the ODE model)\n"
          "  -q, --quiet        no tables or progress (the findings are still printed)\n"
          "  -h, --help         this help\n\n"
          "The verdict checks the [tolerances] section of the case file at the finest dt:\n"
          "theta_rel, omega_rel, delta_rel, position_rel, velocity_rel, acceleration_rel,\n"
          "force_rel (max abs error / peak), stop_time_abs (s), order_min (observed order of\n"
          "theta and of every joint force between the two finest dt).\n\n"
          "A progress line per run (model, dt, steps, seconds) goes to stderr (-q: none).\n"
          "DIR holds a file .incomplete until the whole study is written: a directory\n"
          "with it (after a failure or an interrupt) is not a finished study.\n\n"
          "exit status: 0 pass, 1 fail (or a model failed), 2 bad input, 130 interrupted\n"
          "(SIGINT/SIGTERM; the worker process is stopped too, .incomplete stays).\n",
          out);
}

static int parse_dt_list(const char *text, sx_compare_study_options *opt)
{
    opt->dt_count = 0;
    const char *p = text;
    while (*p) {
        char *end = NULL;
        errno = 0;
        double v = strtod(p, &end);
        if (end == p || (*end != ',' && *end != '\0') || errno == ERANGE || !isfinite(v) ||
            !(v > 0.0)) {
            sx_cli_error("--dt: expected comma-separated positive numbers, got '%s'", text);
            return 0;
        }
        if (opt->dt_count == SX_COMPARE_MAX_LEVELS) {
            sx_cli_error("--dt: at most %d time steps", SX_COMPARE_MAX_LEVELS);
            return 0;
        }
        opt->dt[opt->dt_count++] = v;
        p = end + (*end == ',');
    }
    if (opt->dt_count == 0) {
        sx_cli_error("--dt: empty list");
        return 0;
    }
    return 1;
}

int sx_cmd_compare(int argc, char **argv)
{
    enum { OPT_DT = SX_CLI_OPT_OWN, OPT_LADDER, OPT_NO_PLOTS, OPT_NO_AUDIT, OPT_JOBS,
           OPT_NO_PROBE };
    static const struct option longopts[] = {
        SX_CLI_COMMON_LONGOPTS,
        {"dt", required_argument, NULL, OPT_DT},
        {"ladder", required_argument, NULL, OPT_LADDER},
        {"no-plots", no_argument, NULL, OPT_NO_PLOTS},
        {"no-audit", no_argument, NULL, OPT_NO_AUDIT},
        {"jobs", required_argument, NULL, OPT_JOBS},
        {"no-probe", no_argument, NULL, OPT_NO_PROBE},
        {NULL, 0, NULL, 0}};
    sx_compare_run_options run;
    sx_compare_run_default_options(&run);
    sx_compare_study_options opt = run.study;
    sx_cli_common co = {.output = NULL};
    int no_plots = 0, no_audit = 0, no_probe = 0, ch;
    optind = 1;
    while ((ch = sx_cli_next_option(argc, argv, SX_CLI_COMMON_SHORTOPTS, longopts, &co)) != -1) {
        switch (ch) {
        case OPT_DT:
            if (!parse_dt_list(optarg, &opt)) {
                return 2;
            }
            break;
        case OPT_LADDER:
            if (strcmp(optarg, "ode") == 0) {
                opt.ladder = SX_COMPARE_LADDER_ODE;
            } else if (strcmp(optarg, "rk4") == 0) {
                opt.ladder = SX_COMPARE_LADDER_RK4;
            } else {
                sx_cli_error("--ladder: expected ode or rk4, got '%s'", optarg);
                return 2;
            }
            break;
        case OPT_NO_PLOTS:
            no_plots = 1;
            break;
        case OPT_NO_AUDIT:
            no_audit = 1;
            break;
        case OPT_NO_PROBE:
            no_probe = 1;
            break;
        case OPT_JOBS: {
            double jobs = 0.0;
            if (!sx_cli_parse_positive("--jobs", optarg, &jobs) || jobs != floor(jobs)) {
                sx_cli_error("--jobs: expected 1 or 2, got '%s'", optarg);
                return 2;
            }
            opt.jobs = jobs >= 2.0 ? 2 : 1;
            break;
        }
        case 'h':
            compare_usage(stdout);
            return 0;
        default:
            compare_usage(stderr);
            return 2;
        }
    }
    if (optind != argc - 1) {
        sx_cli_error("compare: expected exactly one CASE file");
        compare_usage(stderr);
        return 2;
    }
    const char *case_path = argv[optind], *outdir = co.output;
    const int quiet = co.quiet;
    char err[SX_ERRLEN];
    sx_case c;
    int rc = sx_cli_read_case(case_path, &c);
    if (rc != 0) {
        return rc;
    }
    char defdir[4096];
    if (outdir == NULL) {
        const char *base = strrchr(case_path, '/');
        base = base ? base + 1 : case_path;
        size_t n = strcspn(base, ".");
        snprintf(defdir, sizeof defdir, "out/compare/%.*s", (int)n, base);
        outdir = defdir;
    }
    opt.output_dir = outdir;
    opt.progress = quiet ? NULL : stderr;
    run.plots = !no_plots;
    run.audit = !no_audit;
    run.probe = !no_probe;
    if ((rc = sx_cli_output_ready(outdir)) != 0) {
        return rc;
    }
    opt.decorate_summary = sx_cli_clearance_block;
    run.study = opt;
    run.out = quiet ? NULL : stdout;
    run.findings = stdout; /* the findings, also with -q */
    sx_interrupt_install();
    int pass = 0;
    sx_status st = sx_compare_run(&c, &run, &pass, err, sizeof err);
    if (st != SX_OK) {
        sx_cli_error("compare %s: %s", case_path, err);
        return sx_status_exit_code(st);
    }
    return pass ? 0 : 1;
}
