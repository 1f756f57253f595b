/* cmd_diff.c -- scissor-xval diff DIR_A DIR_B: column-by-column diff of two runs. */
#include "commands.h"
#include "compare.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

static void diff_usage(FILE *out)
{
    fputs("usage: scissor-xval diff DIR_A DIR_B [--abs A] [--rel R] [--columns GLOBS]\n"
          "                         [--tolerances FILE] [--subset] [--top N] [--csv FILE]\n\n"
          "Compare two result directories (trajectory.csv, hinges.csv, forces.csv) column by\n"
          "column: max abs error (and the t and theta where it occurs), max error relative to\n"
          "the column's peak magnitude, RMS, and the error at the stop instant (last rows).\n"
          "A pseudo-column t_stop compares the two stop times.\n\n"
          "Rows are matched by time within 1e-9 s; the last rows (stop instants) are matched\n"
          "with each other. Rows after the other run's stop time are left out (counted);\n"
          "any other row without a partner is a grid mismatch (exit 2).\n\n"
          "A value pair passes when |a-b| <= A  or  |a-b| <= R * max(|a|,|b|)\n"
          "(numdiff-style: abs OR rel). The diff passes when every pair of every selected\n"
          "column passes.\n\n"
          "options:\n"
          "  --abs A            absolute tolerance, unit of each column (default 1e-12)\n"
          "  --rel R            relative tolerance (default 1e-9)\n"
          "  --columns GLOBS    comma-separated fnmatch globs, e.g. 'theta,*_fx,*_fy'\n"
          "                     (default: every column); a glob matching nothing is an error\n"
          "  --tolerances FILE  per-column tolerances: header 'column,abs,rel', then lines\n"
          "                     'GLOB,ABS,REL' (first match wins; others use --abs/--rel)\n"
          "  --subset           DIR_A may hold rows DIR_B lacks (DIR_B decimated, e.g. golden)\n"
          "  --top N            print the N worst columns (default 12; 0: all)\n"
          "  --csv FILE         also write every column's statistics to FILE\n"
          "  --quiet            print only the PASS/FAIL summary lines\n\n"
          "exit status: 0 pass, 1 fail (out of tolerance), 2 bad input or usage.\n",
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
        } else if (strcmp(a, "--quiet") == 0) {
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
