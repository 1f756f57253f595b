/* engine_command.h -- the one skeleton of the engine commands (scissor-xval ode, simbody,
 * mujoco): the options, the CASE|LINKAGE_FILE operand, which file it is (a case of equal
 * units, a case with units of their own, a linkage), the output directory's check, the
 * buffers, the progress line on a terminal, the interrupt, the run, its exit status, the
 * files with summary.json last, the lines on stdout and the warnings on stderr. Each engine
 * fills a table of its own parts (sx_cli_engine) and keeps only those. */
#ifndef SX_CLI_ENGINE_COMMAND_H
#define SX_CLI_ENGINE_COMMAND_H

#include "commands.h"
#include "mechanism_linkage.h"
#include "mechanism_linkage_result.h"

struct cJSON;

/* The options every engine command takes (its getopt_long table starts with them). */
#define SX_CLI_ENGINE_LONGOPTS                                                        \
    SX_CLI_COMMON_LONGOPTS, SX_CLI_NO_WRITE_LONGOPT, SX_CLI_NO_CLEARANCE_LONGOPT

/* The progress display an engine's options take (called from its stepping loop). */
typedef void (*sx_cli_progress_fn)(void *ctx, double t, long steps);

/* An engine's parts. self (sx_cli_engine_command's) is the engine's own state: its
 * options and its run's stats. Hooks that print return 0 or the exit code with their
 * one line printed; NULL optional hooks do nothing. */
typedef struct sx_cli_engine {
    const char *name;              /* "ode": the command, its messages, its progress line */
    const char *default_output;    /* "out/ode" */
    void (*usage)(FILE *out);      /* --help */
    const struct option *longopts; /* getopt_long's table, SX_CLI_ENGINE_LONGOPTS first */
    /* one of its own options (sx_cli_options' own) */
    int (*option)(void *self, int ch, const char *arg);
    /* the options are read and the operand is a linkage file or not (optional) */
    int (*ready)(void *self, int linkage_file);
    /* 1: a case with units of their own runs as its linkage (sx_linkage_from_case) and
     * writes both sets of files; 0: it runs as a case, without the clearance block */
    int own_units_as_linkage;
    /* with own_units_as_linkage, 1: such a case in motion mode runs as a case all the same
     * (the engine's case run has the drive's servo, its linkage run has not) */
    int own_units_motion_as_case;
    /* such a case, refused before its linkage is built (optional) */
    int (*check_own_units)(void *self, const char *path, const sx_case *c);
    /* the progress display into the engine's options (optional: none shown) */
    void (*set_progress)(void *self, sx_cli_progress_fn fn, void *ctx);

    /* a case: checked before any output exists, run into res, judged (optional: a run that is no result, refused), its
     * summary.json (NULL: out of memory), its lines on stdout, its own warnings after the
     * case's (optional) */
    int (*check_case)(void *self, const char *path, const sx_case *c);
    sx_status (*run_case)(void *self, const sx_case *c, const sx_topology *topo, sx_result *res,
                          char *err, size_t errlen);
    int (*judge_case)(void *self, const char *path, const sx_case *c, const sx_topology *topo);
    struct cJSON *(*case_summary)(void *self, const sx_case *c, const sx_topology *topo,
                                  const sx_result *res);
    void (*case_print)(void *self, const char *path, const sx_topology *topo,
                       const sx_result *res, const sx_cli_common *co);
    void (*case_warnings)(void *self, const char *path, const sx_case *c,
                          const sx_topology *topo);

    /* a linkage (a linkage file, or the linkage of a case with units of their own): the
     * same parts */
    int (*check_linkage)(void *self, const char *path, const sx_linkage *L);
    sx_status (*run_linkage)(void *self, const sx_linkage *L, sx_linkage_result **res,
                             char *err, size_t errlen);
    int (*judge_linkage)(void *self, const char *path, const sx_linkage *L);
    struct cJSON *(*linkage_summary)(void *self, const sx_linkage *L,
                                     const sx_linkage_result *res);
    void (*linkage_print)(void *self, const char *path, const sx_linkage *L,
                          const sx_linkage_result *res, const sx_cli_common *co);
    void (*linkage_warnings)(void *self, const char *path, const sx_linkage *L);
} sx_cli_engine;

/* `scissor-xval NAME CASE|LINKAGE_FILE [options]` for engine e: the exit status (0 ok, 1 a
 * failed run or output, 2 bad input or usage, 130 interrupted). */
int sx_cli_engine_command(const sx_cli_engine *e, void *self, int argc, char **argv);

/* The lines the engines' summaries share on stdout. */
/* "  stop: REASON at t = T s, theta = TH rad, omega = W rad/s" (t and theta to digits) */
void sx_cli_print_case_stop(const sx_run_stats *s, int digits);
/* "  stop: REASON at t = T s, input = S, rate = R" (t and s to digits) */
void sx_cli_print_input_stop(sx_stop_reason reason, double t, double s, double rate, int digits);
/* "  largest joint force: F N at JOINT, t = T s" */
void sx_cli_print_peak_force(const sx_run_stats *s, const char *joint);
/* "  N steps, U us/step[, W s][; wrote DIR]" (with_wall: the run's wall time) */
void sx_cli_print_steps(const sx_run_stats *s, int with_wall, const sx_cli_common *co);
/* "N moving bod(y|ies), M joint(s)" into buf */
const char *sx_cli_linkage_counts(const sx_linkage *L, char *buf, size_t len);

#endif
