/* options.c -- what every command shares: the common options (-o/--output, -q/--quiet,
 * --no-write; -h/--help is each command's own text), the CASE operand, reading the case
 * (exit 2 for any case that cannot be used, a missing file included), the command-line
 * ranges of case keys. A model run's output directory and files: run_output.c. */
#include "commands.h"

#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>

void sx_cli_error(const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    fputs("scissor-xval: ", stderr);
    vfprintf(stderr, fmt, ap);
    fputc('\n', stderr);
    va_end(ap);
}

double sx_cli_positive_item(const char *text, const char **end)
{
    char *stop = NULL;
    errno = 0;
    const double v = strtod(text, &stop);
    *end = stop;
    if (stop == text || (*stop != ',' && *stop != '\0') || errno == ERANGE || !isfinite(v) ||
        !(v > 0.0)) {
        return NAN;
    }
    return v;
}

int sx_cli_parse_positive(const char *option, const char *text, double *out)
{
    const char *end = NULL;
    const double v = sx_cli_positive_item(text, &end);
    if (isnan(v) || *end != '\0') {
        sx_cli_error("%s: expected a positive number, got '%s'", option, text);
        return 0;
    }
    *out = v;
    return 1;
}

int sx_cli_parse_choice(const char *option, const char *text, const char *(*name)(int),
                        int count)
{
    for (int k = 0; k < count; k++) {
        if (strcmp(text, name(k)) == 0) {
            return k;
        }
    }
    char list[256] = "";
    size_t n = 0;
    for (int k = 0; k < count && n < sizeof list; k++) {
        n += (size_t)snprintf(list + n, sizeof list - n, "%s%s",
                              k == 0 ? "" : k == count - 1 ? " or " : ", ", name(k));
    }
    sx_cli_error("%s: expected %s, got '%s'", option, list, text);
    return -1;
}

int sx_cli_options(int argc, char **argv, const struct option *longopts, sx_cli_common *co,
                   int (*own)(void *self, int ch, const char *arg), void *self,
                   void (*usage)(FILE *out))
{
    int ch;
    optind = 1;
    while ((ch = sx_cli_next_option(argc, argv, SX_CLI_COMMON_SHORTOPTS, longopts, co)) != -1) {
        const int rc = ch == 'h' ? -1 : own(self, ch, optarg);
        if (rc < 0) {
            return sx_cli_usage_exit(ch, usage);
        }
        if (rc > 0) {
            return rc;
        }
    }
    return -1;
}

int sx_cli_parse_jobs(const char *text, int *jobs)
{
    char *end = NULL;
    errno = 0;
    long j = strtol(text, &end, 10);
    if (end == text || *end != '\0' || errno == ERANGE || j < 1 || j > SX_CLI_MAX_JOBS) {
        sx_cli_error("--jobs: expected a whole number of worker processes from 1 to %d, got '%s'",
                     SX_CLI_MAX_JOBS, text);
        return 0;
    }
    *jobs = (int)j;
    return 1;
}

int sx_cli_next_option(int argc, char **argv, const char *shortopts,
                       const struct option *longopts, sx_cli_common *co)
{
    /* getopt's own messages off and ':' first, so that a missing value ('?' otherwise)
     * is told apart from an unknown option; either gets one line here, not the help */
    char opts[128];
    snprintf(opts, sizeof opts, "%s%s", shortopts[0] == ':' ? "" : ":", shortopts);
    opterr = 0;
    int ch;
    while ((ch = getopt_long(argc, argv, opts, longopts, NULL)) != -1 &&
           sx_cli_common_option(ch, optarg, co)) {
    }
    if (ch == '?' || ch == ':') {
        const char *arg = optind >= 1 && optind <= argc ? argv[optind - 1] : "";
        char shown[8];
        if (strncmp(arg, "--", 2) != 0) { /* a short option, perhaps inside a cluster */
            snprintf(shown, sizeof shown, "-%c", optopt > ' ' && optopt < 127 ? optopt : '?');
            arg = shown;
        }
        const char *what = ch == ':'                     ? "missing value for option"
                           : optopt != 0 && arg != shown ? "no value expected for option"
                                                         : "unknown option";
        fprintf(stderr, "scissor-xval %s: %s '%s'; see 'scissor-xval %s --help'\n", argv[0], what,
                arg, argv[0]);
        exit(2);
    }
    return ch;
}

int sx_cli_common_option(int ch, const char *arg, sx_cli_common *co)
{
    switch (ch) {
    case 'o':
        co->output = arg;
        co->output_given = 1;
        return 1;
    case 'q':
        co->quiet = 1;
        return 1;
    case SX_CLI_OPT_NO_WRITE:
        co->no_write = 1;
        return 1;
    case SX_CLI_OPT_NO_CLEARANCE:
        co->no_clearance = 1;
        return 1;
    default:
        return 0;
    }
}

void sx_cli_case_warnings(const char *model, const char *case_path, const sx_case *c)
{
    char msg[512];
    if (sx_motion_cut_short(c, msg, sizeof msg)) {
        sx_cli_error("warning: %s %s: %s", model, case_path, msg);
    }
}

int sx_cli_usage_exit(int ch, void (*usage)(FILE *out))
{
    usage(ch == 'h' ? stdout : stderr);
    return ch == 'h' ? 0 : 2;
}

const char *sx_cli_case_operand(int argc, char **argv, const char *command,
                                void (*usage)(FILE *out))
{
    if (optind != argc - 1) {
        sx_cli_error("%s: expected exactly one CASE file", command);
        usage(stderr);
        return NULL;
    }
    return argv[optind];
}

/* 1 when a line of the file at path starts (after blanks) with one of the section heads
 * given (NULL-terminated). */
static int file_has_section(const char *path, const char *const *heads)
{
    FILE *f = fopen(path, "r");
    if (f == NULL)
        return 0;
    char line[512];
    int found = 0;
    while (!found && fgets(line, sizeof line, f) != NULL) {
        const char *p = line + strspn(line, " \t");
        for (int k = 0; !found && heads[k] != NULL; k++)
            found = strncmp(p, heads[k], strlen(heads[k])) == 0;
    }
    fclose(f);
    return found;
}

int sx_cli_is_case_file(const char *path)
{
    static const char *const heads[] = {"[mechanism]", NULL};
    return file_has_section(path, heads);
}

/* 1 when path reads as a linkage file (docs/linkage.md): a [linkage] or [body NAME]
 * section and no [mechanism]. */
static int is_linkage_file(const char *path)
{
    static const char *const heads[] = {"[linkage]", "[body ", NULL};
    return file_has_section(path, heads) && !sx_cli_is_case_file(path);
}

int sx_cli_read_case(const char *path, sx_case *c)
{
    char err[SX_ERRLEN];
    if (is_linkage_file(path)) { /* not a case with a misspelt section: say what it is */
        fprintf(stderr, "%s: a linkage file (docs/linkage.md: no [mechanism] section), and this "
                "command takes a scissor case file (docs/model.md); a linkage runs in "
                "`scissor-xval linkage`, `ode`, `simbody`, `mujoco` or `compare`\n", path);
        return 2;
    }
    if (sx_case_read(path, c, err, sizeof err) != SX_OK) {
        fprintf(stderr, "%s\n", err);
        return 2; /* bad input, whether unreadable or invalid */
    }
    return 0;
}

int sx_cli_require_equal_units(const sx_case *c, const char *model)
{
    char err[SX_ERRLEN];
    if (sx_case_require_equal_units(c, model, err, sizeof err) != SX_OK) {
        fprintf(stderr, "%s\n", err); /* "FILE:LINE: [unit.T] KEY: ...", like a case error */
        return 2;
    }
    return 0;
}

int sx_cli_case_value(sx_case *c, const char *option, size_t offset, double value)
{
    /* set in place and validated; the old value back on failure (no copy of the case,
     * ~132 KB with its force table) */
    double *field = (double *)((char *)c + offset);
    const double old = *field;
    *field = value;
    char err[SX_ERRLEN];
    if (sx_case_validate(c, err, sizeof err) != SX_OK) {
        *field = old;
        /* the case's message "FILE:LINE: key: expected ..." without its location */
        const char *what = strstr(err, ": expected");
        sx_cli_error("%s: %s", option, what != NULL ? what + 2 : err);
        return 2;
    }
    return 0;
}
