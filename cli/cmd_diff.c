/* cmd_diff.c -- scissor-xval diff DIR_A DIR_B: column-by-column diff of two runs. */
#include "commands.h"
#include "compare.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

static void diff_usage(FILE *out)
{
    fputs("usage: scissor-xval diff DIR_A DIR_B [--abs A] [--rel R] [--floor F] [--columns GLOBS]\n"
          "                         [--tolerances FILE] [--subset] [--top N] [--csv FILE] [-q]\n\n"
          "Compare two result directories (trajectory.csv, hinges.csv, forces.csv) column by\n"
          "column. A pseudo-column t_stop compares the two stop times.\n\n"
          "Rows are matched by time within 1e-9 s; the last rows (stop instants) are matched\n"
          "with each other (theta_stop, t_end, or the motion time T in motion mode). Rows\n"
          "after the other run's stop time are left out (counted);\n"
          "any other row without a partner is a grid mismatch (exit 2).\n\n"
          "A value pair a, b passes when\n"
          "    |a-b| <= A   or   |a-b| <= R * max(|a|, |b|, F * P)\n"
          "(numdiff-style: abs OR rel), P the peak |value| of the column's quantity group over\n"
          "both runs: theta (rad), omega (rad/s), delta (rad/s^2), t_stop (s), hinge positions\n"
          "x, y (m), velocities vx, vy (m/s), accelerations ax, ay (m/s^2), joint forces fx,\n"
          "fy, mag, prism_x (N), drive_force (N), base force base_fx, base_fy (N), base moment\n"
          "base_mz (N m). The floor F * P keeps the relative test meaningful near 0: a hinge\n"
          "pinned at x = 0 in one run and at 1e-8 m in the other is 1e-8 m off, compared with\n"
          "R * F * P (1e-3 * 0.01 * 2 m = 2e-5 m at --rel 1e-3, paper case), not 100 % off.\n"
          "The diff passes when every pair of every selected column passes.\n\n"
          "options:\n"
          "  --abs A            absolute tolerance, unit of each column (default 1e-12)\n"
          "  --rel R            relative tolerance (default 1e-9)\n"
          "  --floor F          magnitude floor of the relative test, a fraction of the\n"
          "                     group's peak, in [0, 1] (default 0.01; 0: plain numdiff)\n"
          "  --columns GLOBS    comma-separated fnmatch globs, e.g. 'theta,*_fx,*_fy'\n"
          "                     (default: every column); a glob matching nothing is an error\n"
          "  --tolerances FILE  per-column tolerances: header 'column,abs,rel', then lines\n"
          "                     'GLOB,ABS,REL' (first match wins; others use --abs/--rel;\n"
          "                     the floor applies to all)\n"
          "  --subset           DIR_A may hold rows DIR_B lacks (DIR_B decimated, e.g. golden)\n"
          "  --top N            print the N worst columns (default 12; 0: all)\n"
          "  --csv FILE         also write every column's statistics to FILE\n"
          "  -q, --quiet        print only the two summary lines\n"
          "  -h, --help         this help\n\n"
          "output: 'PASS'/'FAIL' with the count of columns out of tolerance and of matched\n"
          "rows; 'stop:' the stop rows of both runs and their time difference; 'floors:' F * P\n"
          "of each group; then the worst columns (largest ratio first):\n"
          "  column     the column name (the pseudo-column t_stop: the stop times)\n"
          "  ok         ok, or FAIL when a pair is out of tolerance\n"
          "  max_abs    max |b-a| over the matched rows (unit of the column)\n"
          "  rel_peak   max_abs / peak (0 when both columns are identically 0)\n"
          "  t_max      t of the row of max_abs (run A's time, s)\n"
          "  theta_max  theta of that row (run A, rad)\n"
          "  rms        root mean square of b-a over the matched rows\n"
          "  stop_err   b-a at the stop rows (signed)\n"
          "  peak       max(|a|, |b|) of the column over the matched rows\n"
          "  ratio      max over the rows of |b-a| / max(A, R * max(|a|, |b|, F * P)): the\n"
          "             error in units of what the tolerance allows there; <= 1 passes\n"
          "  fails      matched pairs out of tolerance\n"
          "--csv writes the same per column, with the file, abs_tol, rel_tol, floor and pass.\n\n"
          "exit status: 0 pass; 1 fail (a column out of tolerance) or the --csv file could\n"
          "not be written; 2 bad input (unreadable or mismatched directories, a grid\n"
          "mismatch, a non-finite value, a glob matching nothing, a bad option).\n",
          out);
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
                   strcmp(a, "--top") == 0 || strcmp(a, "--csv") == 0) {
            if (!has_value) {
                sx_cli_error("%s: missing value", a);
                return 2;
            }
            const char *v = argv[++i];
            if (strcmp(a, "--abs") == 0 && !parse_nonnegative(a, v, &opt.abs_tol)) {
                return 2;
            }
            if (strcmp(a, "--rel") == 0 && !parse_nonnegative(a, v, &opt.rel_tol)) {
                return 2;
            }
            if (strcmp(a, "--floor") == 0) {
                if (!parse_nonnegative(a, v, &opt.floor_frac)) {
                    return 2;
                }
                if (opt.floor_frac > 1.0) {
                    sx_cli_error("--floor: expected a fraction in [0, 1], got '%s'", v);
                    return 2;
                }
            }
            if (strcmp(a, "--columns") == 0) {
                opt.columns = v;
            }
            if (strcmp(a, "--tolerances") == 0) {
                tol_path = v;
            }
            if (strcmp(a, "--csv") == 0) {
                csv_path = v;
            }
            if (strcmp(a, "--top") == 0) {
                double n = 0.0;
                if (!parse_nonnegative(a, v, &n) || n != floor(n)) {
                    sx_cli_error("--top: expected a whole number >= 0, got '%s'", v);
                    return 2;
                }
                top = n == 0.0 ? (size_t)-1 : (size_t)n;
            }
        } else if (strcmp(a, "--subset") == 0) {
            opt.subset = 1;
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
        st = sx_compare_diff_write_csv(d, dir[0] ? dir : "/", name, err, sizeof err);
        if (st != SX_OK) {
            sx_cli_error("%s", err);
            rc = sx_status_exit_code(st);
        }
    }
    sx_compare_diff_destroy(d);
    return rc;
}
