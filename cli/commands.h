/* commands.h -- the subcommands of scissor-xval; each returns the process exit code
 * (0 ok, 1 failure or verdict "fail", 2 bad input or usage). */
#ifndef SX_CLI_COMMANDS_H
#define SX_CLI_COMMANDS_H

#include <stdio.h>

#include "mechanism.h"

int sx_cmd_analytic(int argc, char **argv);
int sx_cmd_ode(int argc, char **argv);
int sx_cmd_clearance(int argc, char **argv);
int sx_cmd_diff(int argc, char **argv);
int sx_cmd_compare(int argc, char **argv);
int sx_cmd_sweep(int argc, char **argv);
int sx_cmd_merge(int argc, char **argv);

/* Print "scissor-xval: " + message + newline on stderr. */
void sx_cli_error(const char *fmt, ...) __attribute__((format(printf, 1, 2)));

/* Parse a positive finite number from an option argument; 0 on failure (message
 * printed naming the option). */
int sx_cli_parse_positive(const char *option, const char *text, double *out);

struct cJSON;
/* Add the "clearance" block (usable range, trajectory minimum, warnings) to a run's
 * summary.json and print its warnings; nothing when the clearance module is not built. */
void sx_cli_clearance_summary(struct cJSON *summary, const sx_case *c, const sx_result *r);

#endif
