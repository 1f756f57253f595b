/* commands.h -- the subcommands of scissor-xval; each returns the process exit code
 * (0 ok, 1 failure or verdict "fail", 2 bad input or usage). */
#ifndef SX_CLI_COMMANDS_H
#define SX_CLI_COMMANDS_H

#include <getopt.h>
#include <stdio.h>

#include "mechanism.h"

int sx_cmd_analytic(int argc, char **argv);
int sx_cmd_linkage(int argc, char **argv);
int sx_cmd_benchmark(int argc, char **argv);
int sx_cmd_ode(int argc, char **argv);
int sx_cmd_simbody(int argc, char **argv);
int sx_cmd_mujoco(int argc, char **argv);
int sx_cmd_clearance(int argc, char **argv);
int sx_cmd_diff(int argc, char **argv);
int sx_cmd_compare(int argc, char **argv);
int sx_cmd_sweep(int argc, char **argv);
int sx_cmd_merge(int argc, char **argv);
int sx_cmd_drives(int argc, char **argv);
int sx_cmd_envelope(int argc, char **argv);

/* ---------------------------------------------------------------- cli/options.c */

/* Print "scissor-xval: " + message + newline on stderr. */
void sx_cli_error(const char *fmt, ...) __attribute__((format(printf, 1, 2)));

/* Parse a positive finite number from an option argument; 0 on failure (message
 * printed naming the option). */
int sx_cli_parse_positive(const char *option, const char *text, double *out);
/* A positive finite number at the start of text, ended by ',' or the string's end: the
 * number (*end at what ended it), or NaN (nothing printed); the items of a LIST. */
double sx_cli_positive_item(const char *text, const char **end);
/* An option's value that names one of count choices, name(0) .. name(count - 1) (the
 * engine's own names): its index, or -1 with "OPTION: expected A, B or C, got 'TEXT'"
 * printed. */
int sx_cli_parse_choice(const char *option, const char *text, const char *(*name)(int),
                        int count);

/* Parse --jobs (compare, sweep): a whole number of worker processes from 1 to
 * SX_CLI_MAX_JOBS; 0 on failure (one message printed). */
#define SX_CLI_MAX_JOBS 64
int sx_cli_parse_jobs(const char *text, int *jobs);

/* The options every command takes: -o/--output DIR, -q/--quiet, --no-write (where it
 * makes sense), -h/--help (each command prints its own help). A command's getopt_long
 * table starts with SX_CLI_COMMON_LONGOPTS (and SX_CLI_NO_WRITE_LONGOPT); its own
 * option codes start at SX_CLI_OPT_OWN. */
typedef struct sx_cli_common {
    const char *output; /* the command's default until -o */
    int output_given;   /* -o given: the directory is the user's choice */
    int quiet;          /* nothing on stdout */
    int no_write;       /* compute, write nothing */
    int no_clearance;   /* model runs: no clearance block in summary.json */
} sx_cli_common;

enum { SX_CLI_OPT_NO_WRITE = 0x100, SX_CLI_OPT_NO_CLEARANCE = 0x101, SX_CLI_OPT_OWN = 0x110 };
#define SX_CLI_COMMON_SHORTOPTS "o:qh"
#define SX_CLI_COMMON_LONGOPTS                                                       \
    {"output", required_argument, NULL, 'o'}, {"quiet", no_argument, NULL, 'q'},     \
        {"help", no_argument, NULL, 'h'}
#define SX_CLI_NO_WRITE_LONGOPT {"no-write", no_argument, NULL, SX_CLI_OPT_NO_WRITE}
/* The model runs' --no-clearance (analytic, ode, simbody, mujoco). */
#define SX_CLI_NO_CLEARANCE_LONGOPT {"no-clearance", no_argument, NULL, SX_CLI_OPT_NO_CLEARANCE}
/* 1 if getopt's ch is a common option (stored into co), 0 otherwise. */
int sx_cli_common_option(int ch, const char *arg, sx_cli_common *co);

/* getopt_long with the common options taken into co: the next other option code (its
 * argument in optarg), or -1. Set optind = 1 before the first call. An unknown option or
 * a missing value ends the process here with exit status 2 and one line on stderr:
 * "scissor-xval CMD: unknown option '--foo'; see 'scissor-xval CMD --help'" (argv[0] is
 * the command's name), not the whole help. */
int sx_cli_next_option(int argc, char **argv, const char *shortopts,
                       const struct option *longopts, sx_cli_common *co);

/* A command's options (optind reset): the common ones into co, -h/--help and a refused
 * option by sx_cli_usage_exit, every other by own(self, ch, optarg): 0 taken, > 0 the exit
 * code (its message printed), < 0 not an option of the command. -1 when all are read,
 * else the exit code. */
int sx_cli_options(int argc, char **argv, const struct option *longopts, sx_cli_common *co,
                   int (*own)(void *self, int ch, const char *arg), void *self,
                   void (*usage)(FILE *out));

/* Read a case file; 0, or 2 (message printed) for any case that cannot be used: a
 * missing file, a directory, a bad key. */
int sx_cli_read_case(const char *path, sx_case *c);

/* 1 if the file has a [mechanism] section (a scissor case file), 0 otherwise: a linkage
 * file (docs/linkage.md), or a file that cannot be read (its reader then says why). */
int sx_cli_is_case_file(const char *path);

/* A model that builds only equal units (analytic's closed form, the engines until they
 * build from linkages): 0, or 2 with "FILE:LINE: [unit.T] KEY: MODEL models equal units
 * ...; run this case with `scissor-xval linkage FILE`" printed. */
int sx_cli_require_equal_units(const sx_case *c, const char *model);

/* Set the double at offset (offsetof(sx_case, member)) of *c from the command line with
 * the case file's range (sx_case_validate); 0, or 2 with "OPTION: expected ..." printed
 * and *c unchanged. */
int sx_cli_case_value(sx_case *c, const char *option, size_t offset, double value);

/* The case's own warnings about a finished run on stderr ("scissor-xval: warning: MODEL
 * CASE: ..."): a motion profile cut short by t_end (sx_motion_cut_short). */
void sx_cli_case_warnings(const char *model, const char *case_path, const sx_case *c);

/* A command's -h/--help (ch 'h': usage on stdout, 0) or any other option getopt
 * refused (usage on stderr, 2): the exit code. */
int sx_cli_usage_exit(int ch, void (*usage)(FILE *out));

/* The one CASE operand left after the options (argv[optind]), or NULL with
 * "COMMAND: expected exactly one CASE file" and the usage printed on stderr (exit 2). */
const char *sx_cli_case_operand(int argc, char **argv, const char *command,
                                void (*usage)(FILE *out));

/* ---------------------------------------------------------------- cli/run_output.c */

/* Create the output directory and check that a file can be created in it, before the
 * work; 0, or 1 with the message printed. */
int sx_cli_output_ready(const char *dir);

/* sx_cli_output_ready for a command's output directory dir, which is the default (no
 * -o, co->output_given 0) or the user's: a default directory that exists and holds
 * anything (an earlier run) is refused, so that a run without -o never replaces an
 * earlier run silently; `-o DIR` naming it replaces it (compare: reuses its matching
 * runs). 0, or 2 with "DIR holds an earlier run (N entries); ..." printed, or
 * sx_cli_output_ready's 1. */
int sx_cli_output_check(const sx_cli_common *co, const char *dir);

/* The start of a model run once its case is checked: the output directory co->output
 * ready (sx_cli_output_ready; skipped with --no-write), then the topology and result
 * buffers for case c. 0, or the exit code with the message printed (nothing left
 * allocated). */
int sx_cli_run_buffers(const sx_cli_common *co, const sx_case *c, sx_topology **topo,
                       sx_result **res);

struct cJSON;
/* Write a model run into co->output: first the clearance block into summary (unless
 * co->no_clearance; a failure writes nothing), then trajectory.csv, hinges.csv,
 * forces.csv, and summary (the engine's summary.json, NULL on allocation failure; freed
 * here) last (sx_cli_write_summary). 0, or the exit code with the message printed. */
int sx_cli_write_run(const sx_cli_common *co, const sx_case *c, const sx_topology *topo,
                     const sx_result *res, struct cJSON *summary);

/* Add the "clearance" block (usable range, trajectory minimum, warnings) to a run's
 * summary.json and print its warnings: 0, or 1 with "clearance block not computed: ..."
 * printed when it cannot be computed (the run then writes nothing and exits 1:
 * --no-clearance is the way to a summary without the block). The _block variant, for
 * compare's run directories (whose command prints the warnings once), prints no
 * warnings. */
int sx_cli_clearance_summary(struct cJSON *summary, const sx_case *c, const sx_result *r);
int sx_cli_clearance_block(struct cJSON *summary, const sx_case *c, const sx_result *r);

/* Write a run's summary.json into dir, last: after a SIGINT/SIGTERM (one that came while
 * the CSVs were written or the clearance block computed) it is not written and
 * SX_ERR_INTERRUPTED says so, so that the command exits 130. */
sx_status sx_cli_write_summary(struct cJSON *summary, const char *dir, char *err, size_t errlen);

#endif
