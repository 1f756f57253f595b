/* cmd_diff.c -- scissor-xval diff DIR_A DIR_B: column-by-column diff of two runs. */
#include "commands.h"
#include "compare_diff.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

/* diff --help: the synopsis, what is compared, another tool's directories. */
static const char diff_help_usage[] =
    "usage: scissor-xval diff DIR_A DIR_B [--abs A] [--rel R] [--floor F] [--peak]\n"
    "                         [--floor GROUP=V] [--columns GLOBS] [--require GLOBS]\n"
    "                         [--allow-missing] [--tolerances FILE] [--time-tol S]\n"
    "                         [--t-min T] [--t-max T] [--subset] [--common-times]\n"
    "                         [--interpolate] [--units N] [--top N] [--csv FILE] [-q]\n\n"
    "Compare two result directories column by column: ours (trajectory.csv, hinges.csv,\n"
    "forces.csv) or another tool's. A pseudo-column t_stop compares the two stop times.\n"
    "With units of their own, trajectory.csv's theta_2..theta_N, omega_2..omega_N are\n"
    "columns too (theta's and omega's groups); a run without them lacks them.\n\n"
    "Another tool's directory: trajectory.csv with t and any of theta, omega, delta,\n"
    "drive_force; hinges.csv and forces.csv optional. Columns by name (ours, e.g. i_12_x,\n"
    "k_1_fy), in any order and file, each file with its own t on trajectory.csv's times;\n"
    "'#' comment lines, blank lines and spaces around names and numbers are accepted.\n"
    "The diff passes only what it compared: a selected column that a run lacks (listed:\n"
    "'note: missing in DIR: FILE: NAMES') fails it (exit 1) unless deselected with\n"
    "--columns or allowed with --allow-missing (then the columns both runs have are\n"
    "compared); t_stop is lacking when a run flags no stop row. Columns of no name of\n"
    "ours are listed ('note: extra in DIR'); a misspelt name of ours (i_11_vz) is bad\n"
    "input. Units N: --units N, else that of a result of ours among the two, else the\n"
    "largest the names give (k_N, i_N2, j_N2); a run whose names give more is bad input,\n"
    "one with the columns of some units only lacks the others (as compare --external\n"
    "reads it). Directories only, no single CSV.\n\n"
    "Stop rows: a directory in our format (exact headers) ends with its stop row; another\n"
    "flags its last row as its stop instant with summary.json {\"stop\": {\"t\": T}}, T the\n"
    "last row's t. Only when both runs flag one are the stop rows paired (whatever their\n"
    "times) and t_stop compared; else a note says the stop-row comparison is skipped.\n\n"
    "Rows: the regular rows are matched by time within --time-tol S (default 1e-9 s). A\n"
    "row without a partner between the other's rows is a grid mismatch (exit 2) unless\n"
    "its run may be the finer: A with --subset, the run with more rows with\n"
    "--common-times (e.g. a 0.5 ms grid against a 1 ms one, either first). A row before\n"
    "the other run's first or after its last row is not compared and fails the diff\n"
    "(exit 1; 'not compared: N rows of A, t = .. s'): a run that stopped early never\n"
    "passes, whatever the grid options. Allowed are the rows after the other's stop row\n"
    "when the stop rows are paired and t_stop is selected (its verdict judges the stop\n"
    "times), A's rows with --subset, and rows outside --t-min/--t-max, which narrow the\n"
    "comparison to a time window (rows outside it left out and counted; stop rows\n"
    "outside it not paired). --interpolate instead resamples the finer run onto the\n"
    "other's times inside its span with GSL's cubic spline, 3 extrapolated knots beyond\n"
    "each end keeping the natural end condition out (on sin(20 t) at h = 0.5 ms: error\n"
    "2.6e-11 inside, O(h^4), 6.5e-8 at the ends; exact at the knots; Steffen's method,\n"
    "2e-6, is too coarse); the 'interp' column estimates the error it adds, max |I_h -\n"
    "I_2h| against the spline on every other row (an over-estimate: ~16x inside).\n\n";

/* diff --help: the pass rule. */
static const char diff_help_rule[] =
    "A value pair a, b passes when\n"
    "    |a-b| <= ABS_g   or   |a-b| <= R * max(|a|, |b|, F * max(P_g, S_g))\n"
    "(numdiff-style: abs OR rel), P_g the peak |value| of the column's quantity group g\n"
    "over both runs (S_g below): theta (rad), omega (rad/s), delta (rad/s^2), t_stop (s),\n"
    "position: hinge x, y (m), velocity: vx, vy (m/s), acceleration: ax, ay (m/s^2),\n"
    "force: joint fx, fy, mag, prism_x (N), drive_force (N), base_force: base_fx, base_fy\n"
    "(N), base_moment: base_mz (N m). ABS_g is --floor GROUP=V when given, else --abs.\n"
    "The floor F * P_g keeps the relative test meaningful near 0: a hinge pinned at x = 0\n"
    "in one run and at 1e-8 m in the other is 1e-8 m off, compared with R * F * P (1e-3 *\n"
    "0.01 * 2 m = 2e-5 m at --rel 1e-3, paper case), not 100 % off. --peak (F = 1) makes\n"
    "the test relative to each group's peak: 'diff A B --peak --rel 1e-4 --floor rad=1e-9\n"
    "--floor N=1e-6' allows 1e-4 of each peak, at least 1e-9 rad in theta and 1e-6 N in a\n"
    "force. Zero quantities: S_g, the case's kinematic scale, is theta's peak / T for\n"
    "omega, / T^2 for delta, the positions' peak / T and / T^2 for the hinge velocities\n"
    "and accelerations (T the longer run's duration; 0 for the other groups). It matters\n"
    "where P_g is below it, as for every velocity of a static case (static-equilibrium:\n"
    "the ODE run's noise, 7e-11 m/s, is judged against S_g = 5.66 m/s, not against\n"
    "itself); an omega error below R * S_g over the run moves theta by less than R *\n"
    "theta's peak, which theta allows anyway. Every moving case of data/cases has P_g >=\n"
    "1.06 S_g (its verdicts unchanged). A tolerance-file entry sizes its own ABS for\n"
    "values at 0 and keeps F * P_g. The diff passes when every pair of every compared\n"
    "column passes and nothing asked for was left uncompared.\n\n"
    "Globs (--columns, --require, tolerance files): fnmatch patterns; a glob with a\n"
    "wildcard whose last '_' part is a literal field (x, y, vx, vy, ax, ay, fx, fy, mag,\n"
    "mz) matches only columns of that field's unit: '*_x' the hinges' x (m), not prism_x\n"
    "(N); '*_fy' the joints' and the base's fy (N). 'prism_x', 'prism_*' name it.\n\n";

/* diff --help: the options. */
static const char diff_help_options[] =
    "options:\n"
    "  --abs A            absolute tolerance of every group without its own (default 1e-12)\n"
    "  --rel R            relative tolerance (default 1e-9)\n"
    "  --floor F          magnitude floor of the relative test, a fraction of the\n"
    "                     group's peak, in [0, 1] (default 0.01; 0: plain numdiff)\n"
    "  --peak             the same as --floor 1: relative to each group's peak\n"
    "  --floor GROUP=V    absolute floor ABS_g of a group (name above) or of every group\n"
    "                     of a unit (rad, rad/s, rad/s^2, s, m, m/s, m/s^2, N, 'N m'),\n"
    "                     in its unit; repeatable, or comma-separated\n"
    "  --columns GLOBS    comma-separated globs, e.g. 'theta,*_fx,*_fy' (default: every\n"
    "                     column); a glob matching no column of ours is an error\n"
    "  --require GLOBS    columns both runs must have: exit 2 naming the missing ones\n"
    "  --allow-missing    compare the selected columns both runs have; the others are\n"
    "                     listed, not a failure\n"
    "  --tolerances FILE  per-column tolerances: header 'column,abs,rel', then lines\n"
    "                     'GLOB,ABS,REL' (first match wins; others use ABS_g and --rel;\n"
    "                     the floor F * P_g applies to all); a glob matching no column\n"
    "                     is an error (FILE:LINE)\n"
    "  --time-tol S       row matching tolerance, s (default 1e-9)\n"
    "  --t-min T, --t-max T  compare the rows with T_MIN <= t <= T_MAX only (s)\n"
    "  --subset           DIR_A may hold rows DIR_B lacks (DIR_B decimated, e.g. golden,\n"
    "                     or covering part of A's span)\n"
    "  --common-times     either run may hold rows the other lacks (the one with more)\n"
    "  --interpolate      resample the finer run onto the other's times (see above)\n"
    "  --units N          the mechanism's unit count (default: inferred, see above)\n"
    "  --top N            print the N worst columns (default 12; 0: all)\n"
    "  --csv FILE         also write every column's statistics to FILE\n"
    "  -q, --quiet        print only the summary lines and notes\n"
    "  -h, --help         this help\n\n";

/* diff --help: the output and the exit status. */
static const char diff_help_output[] =
    "output: 'PASS'/'FAIL' with the count of columns out of tolerance and of matched\n"
    "rows, and 'NOT COMPARED:' the rows and columns that fail the diff uncompared; 'not\n"
    "compared:' lines saying which and how to narrow or allow them; 'left out:' the rows\n"
    "without a partner that are allowed, by reason (A + B); 'stop:' the stop rows of both\n"
    "runs and their time difference (or why they are not compared); 'note:' lines\n"
    "(columns missing or extra, resampling, the groups floored by S_g); 'verdict:' R and\n"
    "F; 'floors' F * max(P_g, S_g) and 'ABS_g' of each group; then the worst columns\n"
    "(largest ratio first):\n"
    "  column     the column name (the pseudo-column t_stop: the stop times)\n"
    "  ok         ok, or FAIL when a pair is out of tolerance\n"
    "  max_abs    max |b-a| over the matched rows (unit of the column)\n"
    "  rel_peak   max_abs / peak (0 when both columns are identically 0)\n"
    "  t_max      t of the row of max_abs (run A's time, s)\n"
    "  theta_max  theta of that row (run A, rad)\n"
    "  rms        root mean square of b-a over the matched rows\n"
    "  stop_err   b-a at the stop rows (signed; nan when they are not compared)\n"
    "  peak       max(|a|, |b|) of the column over the matched rows\n"
    "  ratio      max over the rows of |b-a| / max(ABS_g, R * max(|a|, |b|, F * P_g)):\n"
    "             the error in units of what the tolerance allows there; <= 1 passes\n"
    "  fails      matched pairs out of tolerance\n"
    "  interp     (--interpolate) the resampling's error estimate, unit of the column\n"
    "--csv writes the same per column, with the file, abs_tol, rel_tol, floor, pass and\n"
    "interp_est (the interp column; nan without --interpolate), each number the shortest\n"
    "text that reads back to the same double, as in the result files.\n\n"
    "exit status: 0 pass; 1 fail (a column out of tolerance, rows or columns not\n"
    "compared) or the --csv file could not be written; 2 bad input (unreadable or\n"
    "mismatched directories, 'FILE:LINE: column 'X': what was expected', a grid\n"
    "mismatch, a non-finite value, a glob of --columns, --require or --tolerances\n"
    "matching nothing, a --require column missing, no column in common, an empty time\n"
    "window, a bad option).\n";

static void diff_usage(FILE *out)
{
    fputs(diff_help_usage, out);
    fputs(diff_help_rule, out);
    fputs(diff_help_options, out);
    fputs(diff_help_output, out);
}

static int parse_nonnegative(const char *option, const char *text, double *out);

/* --floor GROUP=V[,GROUP=V...]: a group's name or a unit (every group of that unit). */
static int parse_group_floors(const char *text, sx_compare_diff_options *opt)
{
    const char *p = text;
    while (*p) {
        const char *comma = strchr(p, ',');
        size_t len = comma ? (size_t)(comma - p) : strlen(p);
        char item[64];
        const char *eq = memchr(p, '=', len);
        if (len >= sizeof item || eq == NULL) {
            sx_cli_error("--floor: expected GROUP=VALUE, got '%.*s'", (int)len, p);
            return 0;
        }
        memcpy(item, p, len);
        item[len] = '\0';
        item[eq - p] = '\0';
        double v = 0.0;
        if (!parse_nonnegative("--floor", item + (eq - p) + 1, &v)) {
            return 0;
        }
        int hit = 0;
        for (int g = 0; g < SX_COMPARE_GROUP_COUNT; g++) {
            if (strcmp(item, sx_compare_group_name((sx_compare_group)g)) == 0 ||
                strcmp(item, sx_compare_group_unit((sx_compare_group)g)) == 0) {
                opt->group_abs[g] = v;
                hit = 1;
            }
        }
        if (!hit) {
            sx_cli_error("--floor: '%s' is no group; expected theta, omega, delta, t_stop, "
                         "position, velocity, acceleration, force, drive_force, base_force, "
                         "base_moment or a unit (rad, rad/s, rad/s^2, s, m, m/s, m/s^2, N, N m)",
                         item);
            return 0;
        }
        p += len + (comma != NULL);
    }
    return 1;
}

static int parse_nonnegative(const char *option, const char *text, double *out)
{
    char *end = NULL;
    errno = 0;
    double v = strtod(text, &end);
    if (end == text || *end != '\0' || errno == ERANGE || !isfinite(v) || !(v >= 0.0)) {
        sx_cli_error("%s: expected a number >= 0, got '%s'", option, text);
        return 0;
    }
    *out = v;
    return 1;
}

/* A time in s (any finite number). */
static int parse_time(const char *option, const char *text, double *out)
{
    char *end = NULL;
    errno = 0;
    double v = strtod(text, &end);
    if (end == text || *end != '\0' || errno == ERANGE || !isfinite(v)) {
        sx_cli_error("%s: expected a time in s, got '%s'", option, text);
        return 0;
    }
    *out = v;
    return 1;
}

/* The last value given to `option` (for messages). */
static const char *argv_value(int argc, char **argv, const char *option)
{
    const char *v = "";
    for (int i = 1; i + 1 < argc; i++) {
        if (strcmp(argv[i], option) == 0) {
            v = argv[i + 1];
        }
    }
    return v;
}

/* The value of a diff option that takes one (a: the option, v: its value) into opt,
 * *tol_path, *csv_path, *top: 0, or 2 with the message printed. */
static int diff_value_option(const char *a, const char *v, sx_compare_diff_options *opt,
                             const char **tol_path, const char **csv_path, size_t *top)
{
    if (strcmp(a, "--abs") == 0 && !parse_nonnegative(a, v, &opt->abs_tol)) {
        return 2;
    }
    if (strcmp(a, "--rel") == 0 && !parse_nonnegative(a, v, &opt->rel_tol)) {
        return 2;
    }
    if (strcmp(a, "--floor") == 0 && strchr(v, '=') != NULL) {
        if (!parse_group_floors(v, opt)) {
            return 2;
        }
    } else if (strcmp(a, "--floor") == 0) {
        if (!parse_nonnegative(a, v, &opt->floor_frac)) {
            return 2;
        }
        if (opt->floor_frac > 1.0) {
            sx_cli_error("--floor: expected a fraction in [0, 1], got '%s'", v);
            return 2;
        }
    }
    if (strcmp(a, "--columns") == 0) {
        opt->columns = v;
    }
    if (strcmp(a, "--require") == 0) {
        opt->require = v;
    }
    if (strcmp(a, "--time-tol") == 0 && !parse_nonnegative(a, v, &opt->time_tol)) {
        return 2;
    }
    if ((strcmp(a, "--t-min") == 0 || strcmp(a, "--t-max") == 0) &&
        !parse_time(a, v, strcmp(a, "--t-min") == 0 ? &opt->t_min : &opt->t_max)) {
        return 2;
    }
    if (strcmp(a, "--units") == 0) {
        char *end = NULL;
        const long n = strtol(v, &end, 10);
        if (end == v || *end != '\0' || n < 1 || n > 4096) {
            sx_cli_error("--units: expected a whole number from 1 to 4096, got '%s'", v);
            return 2;
        }
        opt->units = (int)n;
    }
    if (strcmp(a, "--tolerances") == 0) {
        *tol_path = v;
    }
    if (strcmp(a, "--csv") == 0) {
        *csv_path = v;
    }
    if (strcmp(a, "--top") == 0) {
        double n = 0.0;
        if (!parse_nonnegative(a, v, &n) || n != floor(n)) {
            sx_cli_error("--top: expected a whole number >= 0, got '%s'", v);
            return 2;
        }
        *top = n == 0.0 ? (size_t)-1 : (size_t)n;
    }
    return 0;
}

/* --csv FILE: every column's figures (sx_compare_diff_write_csv): 0, or the exit code
 * with the message printed. */
static int diff_csv(const sx_compare_diff *d, const char *csv_path)
{
    char err[SX_ERRLEN] = "";
    char dir[4096];
    snprintf(dir, sizeof dir, "%s", csv_path);
    char *slash = strrchr(dir, '/');
    const char *name = csv_path;
    if (slash != NULL) {
        *slash = '\0';
        name = slash + 1;
    } else {
        snprintf(dir, sizeof dir, ".");
    }
    sx_status st = sx_compare_diff_write_csv(d, dir[0] ? dir : "/", name, err, sizeof err);
    if (st != SX_OK) {
        sx_cli_error("%s", err);
        return sx_status_exit_code(st);
    }
    return 0;
}

int sx_cmd_diff(int argc, char **argv)
{
    sx_compare_diff_options opt;
    sx_compare_diff_default_options(&opt);
    const char *dirs[2] = {NULL, NULL};
    const char *tol_path = NULL, *csv_path = NULL;
    int ndirs = 0, quiet = 0;
    size_t top = 12;
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        int has_value = i + 1 < argc;
        if (strcmp(a, "--help") == 0 || strcmp(a, "-h") == 0) {
            diff_usage(stdout);
            return 0;
        } else if (strcmp(a, "--abs") == 0 || strcmp(a, "--rel") == 0 ||
                   strcmp(a, "--floor") == 0 ||
                   strcmp(a, "--columns") == 0 || strcmp(a, "--tolerances") == 0 ||
                   strcmp(a, "--top") == 0 || strcmp(a, "--csv") == 0 ||
                   strcmp(a, "--require") == 0 || strcmp(a, "--time-tol") == 0 ||
                   strcmp(a, "--t-min") == 0 || strcmp(a, "--t-max") == 0 ||
                   strcmp(a, "--units") == 0) {
            if (!has_value) {
                sx_cli_error("%s: missing value", a);
                return 2;
            }
            const char *v = argv[++i];
            const int code = diff_value_option(a, v, &opt, &tol_path, &csv_path, &top);
            if (code != 0) {
                return code;
            }
        } else if (strcmp(a, "--allow-missing") == 0) {
            opt.allow_missing = 1;
        } else if (strcmp(a, "--subset") == 0) {
            opt.subset = 1;
        } else if (strcmp(a, "--common-times") == 0) {
            opt.common_times = 1;
        } else if (strcmp(a, "--interpolate") == 0) {
            opt.interpolate = 1;
        } else if (strcmp(a, "--peak") == 0) {
            opt.floor_frac = 1.0;
        } else if (strcmp(a, "--quiet") == 0 || strcmp(a, "-q") == 0) {
            quiet = 1;
        } else if (a[0] == '-' && a[1] != '\0') {
            sx_cli_error("diff: unknown option '%s'; see 'scissor-xval diff --help'", a);
            return 2;
        } else if (ndirs < 2) {
            dirs[ndirs++] = a;
        } else {
            sx_cli_error("diff: expected two result directories, got a third: '%s'", a);
            return 2;
        }
    }
    if (ndirs != 2) {
        sx_cli_error("diff: expected two result directories DIR_A DIR_B");
        diff_usage(stderr);
        return 2;
    }
    char err[SX_ERRLEN] = "";
    sx_compare_tolerance *tol = NULL;
    if (tol_path != NULL) {
        sx_status st = sx_compare_tolerances_read(tol_path, &tol, &opt.tolerance_count, err,
                                                  sizeof err);
        if (st != SX_OK) {
            sx_cli_error("%s", err);
            return 2;
        }
        opt.tolerances = tol;
        opt.tolerances_path = tol_path;
    }
    if (!isnan(opt.t_min) && !isnan(opt.t_max) && !(opt.t_min < opt.t_max)) {
        sx_cli_error("--t-min %s, --t-max %s: expected T_MIN < T_MAX", argv_value(argc, argv, "--t-min"),
                     argv_value(argc, argv, "--t-max"));
        free(tol);
        return 2;
    }
    sx_compare_diff *d = NULL;
    sx_status st = sx_compare_diff_dirs(dirs[0], dirs[1], &opt, &d, err, sizeof err);
    free(tol);
    if (st != SX_OK) {
        sx_cli_error("diff %s %s: %s", dirs[0], dirs[1], err);
        return st == SX_ERR_INPUT ? 2 : sx_status_exit_code(st);
    }
    sx_compare_diff_print(d, stdout, quiet ? 0 : top);
    int rc = d->pass ? 0 : 1;
    if (csv_path != NULL) {
        const int code = diff_csv(d, csv_path);
        rc = code != 0 ? code : rc;
    }
    sx_compare_diff_destroy(d);
    return rc;
}
