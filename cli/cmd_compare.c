/* cmd_compare.c -- scissor-xval compare CASE: the analytic reference against every engine's
 * ladder (ODE, Simbody, MuJoCo, the general IC solver). */
#include "commands.h"
#include "compare_linkage.h"
#include "compare_run.h"

#include <getopt.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

/* compare LINKAGE_FILE in --help. */
static void compare_usage_linkage(FILE *out)
{
    fputs("LINKAGE_FILE: a linkage file (docs/linkage.md; a file without [mechanism]): the\n"
          "reference is then the general IC solver at the linkage's tolerance (DIR/linkage/:\n"
          "bodies.csv, points.csv, reactions.csv, input.csv, summary.json), and every built\n"
          "engine runs the linkage over a small ladder (ode: dt 1e-3,5e-4,2.5e-4; simbody:\n"
          "accuracy 1e-8,1e-10,1e-12; mujoco: tuned rk4 dt 1e-3,5e-4,2.5e-4; --engines and\n"
          "--ladder ENGINE=LIST as above), each into DIR/<run>/ with the same files. DIR gets\n"
          "errors.csv (one row per run: rows compared, max abs error of s and s_rate, the\n"
          "worst point position error (m), the worst joint reaction error over the peak\n"
          "reaction and its joint, t_stop difference, energy residual, wall and CPU s; a\n"
          "skipped or failed run with its one line), convergence.csv (observed order\n"
          "between successive rungs), plots/ (gnuplot PNG + SVG: work-precision.png, the\n"
          "input's and the worst reaction's error against CPU time per engine over its\n"
          "ladder; input-error.png, the input's error over time per run; --no-plots: none)\n"
          "and report.md. Rows are matched by time on the sample grid; the verdict passes\n"
          "when every run asked for completed and matched every reference row (a run with\n"
          "fewer rows fails it); engine accuracy is reported, not judged. --dt, --ladder\n"
          "ode|rk4, --external, --label and --jobs N (N != 2) are refused for a linkage\n"
          "file (it runs in this process); the audit, probe and clearance options have\n"
          "nothing to skip there.\n\n",
          out);
}

static void compare_usage(FILE *out)
{
    fputs("usage: scissor-xval compare CASE|LINKAGE_FILE [-o DIR] [--engines LIST]\n"
          "                               [--dt LIST] [--ladder ENGINE=LIST]\n"
          "                               [--external DIR [--label NAME]] [--jobs N]\n"
          "                               [--no-plots] [--no-audit] [--no-probe]\n"
          "                               [--no-clearance] [--fresh] [-q]\n\n"
          "Run the analytic solver (the reference) and every engine over its ladder of\n"
          "settings and write into DIR: analytic/, one directory per run (ode-dt*/, ...),\n"
          "errors.csv (the first engine's ladder, one row per dt: theta, omega, delta, worst\n"
          "hinge position/velocity/acceleration, worst joint force, as max abs and relative\n"
          "to peak; constraint separation, energy residual, wall time), errors-ENGINE.csv\n"
          "(the same for every other engine and the external run), work-precision.csv (one\n"
          "row per run of every engine: engine, setting, wall_s, steps, theta_err,\n"
          "force_rel_err, ...), engines.csv (engine against engine, finest runs),\n"
          "convergence.csv (observed order between successive dt), joints.csv (per-joint\n"
          "force errors at the finest dt), theta-bins.csv (errors by theta), errors.json\n"
          "(all tables, Richardson estimate, verdict), report.md and plots/ (gnuplot PNG +\n"
          "SVG, plots/work-precision.png among them; a missing gnuplot is a warning).\n"
          "The reference is the analytic solver (the closed form) when its method represents\n"
          "the case (equal units), else, on a case with units of their own ([unit.T]), the\n"
          "general IC solver (linkage/, rk8pd at the case's tolerance) in DIR/linkage/, and\n"
          "the default list's primary is the general solver's ladder (the engines that\n"
          "refuse such a case are skipped and listed; no paper audit, no clearance block).\n\n",
          out);
    fputs(
          "  -o, --output DIR   output directory (default out/compare/<case name>)\n"
          "                     (without -o: refused when it holds an earlier run)\n"
          "  --engines LIST     comma-separated engines (ode, simbody, mujoco as built;\n"
          "                     linkage: the general IC solver, rk8pd tolerances 1e-8,\n"
          "                     1e-10, 1e-12; rk4: the analytic equation by fixed-step RK4,\n"
          "                     the self-check);\n"
          "                     default: every built engine of the default list. The first\n"
          "                     is the primary: its ladder gives the convergence study and\n"
          "                     the verdict (its main variant alone: MuJoCo's run at its\n"
          "                     defaults joins only as a second engine). A named engine that\n"
          "                     cannot model the case is an error (exit 2); from the default\n"
          "                     list it is skipped (stderr and report.md say why)\n"
          "  --dt LIST          the ode (and rk4) ladder: comma-separated decreasing steps in\n"
          "                     s, each dividing the sample interval (default\n"
          "                     1e-3,5e-4,...,3.125e-5)\n"
          "  --ladder ENGINE=LIST  an engine's ladder: comma-separated [VARIANT:]SETTING\n"
          "                     (dt in s, Simbody's accuracy, the general solver's rk8pd\n"
          "                     tolerance), e.g. mujoco=rk4:1e-3,\n"
          "                     defaults:2e-3; repeatable. --ladder ode|rk4 (no '='): the\n"
          "                     old form, the primary engine alone\n"
          "  --external DIR     another tool's results (read as diff reads them: columns by\n"
          "                     name, absent ones n/a; any time grid, resampled by cubic\n"
          "                     spline) as one more model in the tables and report.md;\n"
          "                     read before any model runs; one that ends before the\n"
          "                     reference without a flagged stop row fails the verdict\n"
          "                     (external_span)\n"
          "  --label NAME       its name in the tables (default: the directory's name)\n"
          "  --jobs N           1: run everything in this process; N >= 2 (default 2): the\n"
          "                     runs of every engine in up to N worker processes (read back\n"
          "                     from their files: the same tables)\n"
          "  --no-plots         skip the plots\n"
          "  --no-probe         skip the force probe (probe.md, probe.csv: one ODE step from\n"
          "                     exact states vs the analytic forces)\n"
          "  --no-audit         skip the paper audit (audit.md, audit.json: eq. 35 as\n"
          "                     printed vs the IC solution and the ODE model)\n"
          "  --no-clearance     no clearance block in the runs' summary.json (computed by\n"
          "                     default; a failure to compute it is exit 1)\n"
          "  --fresh            run everything again (default: reuse the run directories\n"
          "                     of an earlier study in DIR made from the same case and\n"
          "                     settings, see below)\n"
          "  -q, --quiet        no tables or progress (the findings and the verdict line,\n"
          "                     PASS or FAIL with the failing checks, are still printed)\n"
          "  -h, --help         this help\n\n",
          out);
    compare_usage_linkage(out);
    fputs("The verdict checks the [tolerances] section of the case file at the primary\n"
          "engine's finest rung: theta_rel, omega_rel, delta_rel, position_rel,\n"
          "velocity_rel, acceleration_rel, force_rel, drive_rel, base_force_rel,\n"
          "base_moment_rel (max abs error / peak), stop_time_abs (s), order_min (observed\n"
          "order of theta and of every joint force between the two finest dt; one dt: not\n"
          "measured, a fail; an order from errors at rounding, 1e3 eps of the quantity's\n"
          "scale, is \"at rounding\" and holds; with order_min, order_floor fails a primary\n"
          "whose theta or force error stops falling). A ladder of any engine whose error\n"
          "stops falling with dt is a finding (\"Ladders:\"). A quantity zero in the\n"
          "reference (at rest) is relative to its scale from the case, not to its peak.\n\n"
          "DIR may hold an earlier study (its .incomplete or errors.json), finished or\n"
          "interrupted: a run directory of it that is complete and was made from the same\n"
          "case and settings (summary.json's fingerprint: the case file's text, force\n"
          "table, engine, variant, setting, sample interval, clearance, scissor-xval's\n"
          "version; each result file as written) is reused, its progress line says\n"
          "\"reused\"; everything else of it is removed first (with --fresh: everything).\n"
          "A DIR holding anything a study does not write is refused (exit 2, nothing\n"
          "removed).\n\n"
          "A progress line per run (model, setting, steps, seconds; a reused run its own, and\n"
          "\"reused\") goes to stderr (-q: none).\n"
          "DIR holds a file .incomplete until the whole study is written: a directory\n"
          "with it (after a failure or an interrupt) is not a finished study.\n\n"
          "exit status: 0 pass, 1 fail (or a model failed), 2 bad input, 130 interrupted\n"
          "(SIGINT/SIGTERM; the worker processes are stopped too, .incomplete stays; then\n"
          "killed by that signal, so a shell shows 130 or 143).\n",
          out);
}

/* --engines a,b,c */
static int parse_engines(const char *text, sx_compare_study_options *opt)
{
    opt->engine_count = 0;
    const char *p = text;
    while (*p) {
        size_t n = strcspn(p, ",");
        if (n == 0 || n >= sizeof opt->engines[0]) {
            sx_cli_error("--engines: expected comma-separated engine names, got '%s'", text);
            return 0;
        }
        if (opt->engine_count == SX_COMPARE_MAX_ENGINES) {
            sx_cli_error("--engines: at most %d engines", SX_COMPARE_MAX_ENGINES);
            return 0;
        }
        snprintf(opt->engines[opt->engine_count++], sizeof opt->engines[0], "%.*s", (int)n, p);
        p += n + (p[n] == ',');
    }
    if (opt->engine_count == 0) {
        sx_cli_error("--engines: empty list");
        return 0;
    }
    opt->engines_explicit = 1;
    return 1;
}

/* --ladder ENGINE=[VARIANT:]SETTING,... */
static int parse_ladder(const char *text, sx_compare_study_options *opt)
{
    const char *eq = strchr(text, '=');
    size_t n = (size_t)(eq - text);
    sx_compare_ladder_spec spec;
    memset(&spec, 0, sizeof spec);
    if (n == 0 || n >= sizeof spec.engine) {
        sx_cli_error("--ladder: expected ENGINE=LIST, got '%s'", text);
        return 0;
    }
    snprintf(spec.engine, sizeof spec.engine, "%.*s", (int)n, text);
    const char *p = eq + 1;
    while (*p) {
        if (spec.count == SX_COMPARE_MAX_LEVELS) {
            sx_cli_error("--ladder: at most %d settings", SX_COMPARE_MAX_LEVELS);
            return 0;
        }
        sx_compare_rung *r = &spec.rungs[spec.count];
        size_t item = strcspn(p, ",");
        const char *colon = memchr(p, ':', item);
        if (colon != NULL) {
            size_t vn = (size_t)(colon - p);
            if (vn == 0 || vn >= sizeof r->variant) {
                sx_cli_error("--ladder: expected [VARIANT:]SETTING, got '%.*s'", (int)item, p);
                return 0;
            }
            snprintf(r->variant, sizeof r->variant, "%.*s", (int)vn, p);
            p = colon + 1;
        }
        const char *end = NULL;
        r->setting = sx_cli_positive_item(p, &end);
        if (isnan(r->setting)) {
            sx_cli_error("--ladder: expected comma-separated [VARIANT:]SETTING with positive "
                         "settings, got '%s'", text);
            return 0;
        }
        spec.count++;
        p = end + (*end == ',');
    }
    if (spec.count == 0) {
        sx_cli_error("--ladder: empty list for %s", spec.engine);
        return 0;
    }
    for (size_t k = 0; k < opt->ladder_count; k++) {
        if (strcmp(opt->ladders[k].engine, spec.engine) == 0) {
            opt->ladders[k] = spec; /* the last one wins */
            return 1;
        }
    }
    if (opt->ladder_count == SX_COMPARE_MAX_ENGINES) {
        sx_cli_error("--ladder: at most %d engines", SX_COMPARE_MAX_ENGINES);
        return 0;
    }
    opt->ladders[opt->ladder_count++] = spec;
    return 1;
}

static int parse_dt_list(const char *text, sx_compare_study_options *opt)
{
    opt->dt_count = 0;
    const char *p = text;
    while (*p) {
        const char *end = NULL;
        const double v = sx_cli_positive_item(p, &end);
        if (isnan(v)) {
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

/* The options of compare into co, opt and the --no-plots, --no-audit, --no-probe flags:
 * -1, or the exit code (a bad option, --help). */
static int compare_options(int argc, char **argv, sx_cli_common *co, sx_compare_study_options *opt,
                           int *no_plots, int *no_audit, int *no_probe)
{
    enum { OPT_DT = SX_CLI_OPT_OWN, OPT_LADDER, OPT_NO_PLOTS, OPT_NO_AUDIT, OPT_JOBS,
           OPT_NO_PROBE, OPT_ENGINES, OPT_EXTERNAL, OPT_LABEL, OPT_FRESH };
    static const struct option longopts[] = {
        SX_CLI_COMMON_LONGOPTS,
        SX_CLI_NO_CLEARANCE_LONGOPT,
        {"dt", required_argument, NULL, OPT_DT},
        {"ladder", required_argument, NULL, OPT_LADDER},
        {"no-plots", no_argument, NULL, OPT_NO_PLOTS},
        {"no-audit", no_argument, NULL, OPT_NO_AUDIT},
        {"jobs", required_argument, NULL, OPT_JOBS},
        {"no-probe", no_argument, NULL, OPT_NO_PROBE},
        {"engines", required_argument, NULL, OPT_ENGINES},
        {"external", required_argument, NULL, OPT_EXTERNAL},
        {"label", required_argument, NULL, OPT_LABEL},
        {"fresh", no_argument, NULL, OPT_FRESH},
        {NULL, 0, NULL, 0}};
    int ch;
    optind = 1;
    while ((ch = sx_cli_next_option(argc, argv, SX_CLI_COMMON_SHORTOPTS, longopts, co)) != -1) {
        switch (ch) {
        case OPT_DT:
            if (!parse_dt_list(optarg, opt)) {
                return 2;
            }
            break;
        case OPT_LADDER:
            if (strchr(optarg, '=') != NULL) {
                if (!parse_ladder(optarg, opt)) {
                    return 2;
                }
            } else if (strcmp(optarg, "ode") == 0) {
                opt->ladder = SX_COMPARE_LADDER_ODE;
            } else if (strcmp(optarg, "rk4") == 0) {
                opt->ladder = SX_COMPARE_LADDER_RK4;
            } else {
                sx_cli_error("--ladder: expected ENGINE=LIST, ode or rk4, got '%s'", optarg);
                return 2;
            }
            break;
        case OPT_ENGINES:
            if (!parse_engines(optarg, opt)) {
                return 2;
            }
            break;
        case OPT_EXTERNAL:
            opt->external_dir = optarg;
            break;
        case OPT_LABEL:
            if (optarg[0] == '\0' || strlen(optarg) >= 32 || strpbrk(optarg, "/,\n") != NULL) {
                sx_cli_error("--label: expected a name of 1 to 31 characters without '/' or "
                             "',', got '%s'", optarg);
                return 2;
            }
            opt->external_label = optarg;
            break;
        case OPT_NO_PLOTS:
            *no_plots = 1;
            break;
        case OPT_NO_AUDIT:
            *no_audit = 1;
            break;
        case OPT_NO_PROBE:
            *no_probe = 1;
            break;
        case OPT_FRESH:
            opt->resume = 0;
            break;
        case OPT_JOBS:
            if (!sx_cli_parse_jobs(optarg, &opt->jobs)) {
                return 2;
            }
            break;
        case 'h':
            compare_usage(stdout);
            return 0;
        default:
            compare_usage(stderr);
            return 2;
        }
    }
    return -1;
}

/* compare LINKAGE_FILE (compare_linkage.h): the options a linkage file's compare has no
 * use for refused (given: differ from the defaults in def). */
static int compare_linkage_file(const char *path, const sx_cli_common *co,
                                const sx_compare_study_options *opt,
                                const sx_compare_study_options *def, int plots)
{
    const char *refused = NULL;
    if (opt->dt_count != def->dt_count ||
        memcmp(opt->dt, def->dt, sizeof opt->dt[0] * opt->dt_count) != 0) {
        refused = "--dt (give --ladder ode=LIST)";
    } else if (opt->ladder != def->ladder) {
        refused = "--ladder ode|rk4 (give --ladder ENGINE=LIST)";
    } else if (opt->external_dir != NULL || opt->external_label != NULL) {
        refused = "--external and --label";
    } else if (opt->jobs != def->jobs) {
        refused = "--jobs (its runs are made in this process)";
    }
    if (refused != NULL) {
        sx_cli_error("compare %s: a linkage file's compare does not take %s", path, refused);
        return 2;
    }
    char err[SX_ERRLEN];
    sx_linkage *L = NULL;
    if (sx_linkage_read(path, &L, err, sizeof err) != SX_OK) {
        fprintf(stderr, "%s\n", err);
        return 2;
    }
    char defdir[4096];
    const char *outdir = co->output;
    if (outdir == NULL) {
        const char *base = strrchr(path, '/');
        base = base ? base + 1 : path;
        snprintf(defdir, sizeof defdir, "out/compare/%.*s", (int)strcspn(base, "."), base);
        outdir = defdir;
    }
    int rc = sx_cli_output_check(co, outdir);
    if (rc == 0) {
        sx_compare_study_options o = *opt;
        o.output_dir = outdir;
        o.progress = co->quiet ? NULL : stderr;
        sx_interrupt_install();
        int pass = 0;
        const sx_status st = sx_compare_linkage_run(path, L, &o, plots,
                                                    co->quiet ? NULL : stdout, &pass, err,
                                                    sizeof err);
        if (st != SX_OK) {
            sx_cli_error("compare %s: %s", path, err);
        }
        rc = st != SX_OK ? sx_status_exit_code(st) : pass ? 0 : 1;
        if (st == SX_OK && co->quiet) { /* the verdict, also with -q */
            printf("Verdict: %s (%s/report.md)\n", pass ? "PASS" : "FAIL", outdir);
        }
    }
    sx_linkage_destroy(L);
    return rc;
}

int sx_cmd_compare(int argc, char **argv)
{
    sx_compare_run_options run;
    sx_compare_run_default_options(&run);
    sx_compare_study_options opt = run.study;
    sx_cli_common co = {.output = NULL};
    int no_plots = 0, no_audit = 0, no_probe = 0;
    int code = compare_options(argc, argv, &co, &opt, &no_plots, &no_audit, &no_probe);
    if (code >= 0) {
        return code;
    }
    if (opt.external_label != NULL && opt.external_dir == NULL) {
        sx_cli_error("--label: needs --external DIR");
        return 2;
    }
    if (optind != argc - 1) {
        sx_cli_error("compare: expected exactly one CASE or LINKAGE_FILE");
        compare_usage(stderr);
        return 2;
    }
    const char *case_path = argv[optind], *outdir = co.output;
    if (!sx_cli_is_case_file(case_path)) {
        return compare_linkage_file(case_path, &co, &opt, &run.study, !no_plots);
    }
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
    if ((rc = sx_cli_output_check(&co, outdir)) != 0) {
        return rc;
    }
    opt.decorate_summary = co.no_clearance ? NULL : sx_cli_clearance_block;
    if (opt.decorate_summary != NULL && !sx_case_units_equal(&c, NULL, NULL)) {
        /* clearance places the solids of equal units only: said once, not a failure */
        fprintf(stderr, "scissor-xval: note: no clearance block in the runs' summary.json: "
                        "clearance places the solids of equal units only, this case has units "
                        "of their own ([unit.T])\n");
        opt.decorate_summary = NULL;
    }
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
