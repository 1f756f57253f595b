/* main.c -- scissor-xval: a thin command-line layer over the libraries. */
#include "commands.h"

#include <string.h>

typedef struct command {
    const char *name;
    int (*run)(int argc, char **argv);
    const char *summary;
} command;

/* One line per subcommand. */
static const command commands[] = {
    {"analytic", sx_cmd_analytic, "solve a case with the influence-coefficient method"},
    {"ode", sx_cmd_ode, "solve a case with the ODE multibody model"},
    {"simbody", sx_cmd_simbody, "solve a case with the Simbody multibody model"},
    {"mujoco", sx_cmd_mujoco, "solve a case with the MuJoCo model"},
    {"clearance", sx_cmd_clearance, "pole interference and hinge clearance (libccd)"},
    {"sweep", sx_cmd_sweep, "run a parameter sweep (jobs, shards, resumable)"},
    {"merge", sx_cmd_merge, "join sweep results into one table"},
    {"diff", sx_cmd_diff, "compare two result directories column by column"},
    {"compare", sx_cmd_compare, "run both models over a dt ladder and write the report"},
};
#define COMMAND_COUNT (sizeof commands / sizeof commands[0])

static void usage(FILE *out)
{
    fputs("usage: scissor-xval COMMAND [OPTIONS] ...\n\n"
          "Cross-validation harness for the dynamics of planar scissor chains.\n\n"
          "commands:\n",
          out);
    for (size_t i = 0; i < COMMAND_COUNT; i++) {
        fprintf(out, "  %-10s %s\n", commands[i].name, commands[i].summary);
    }
    fputs("\n'scissor-xval COMMAND --help' describes each command.\n", out);
}

int main(int argc, char **argv)
{
    if (argc < 2) {
        usage(stderr);
        return 2;
    }
    if (strcmp(argv[1], "--help") == 0 || strcmp(argv[1], "-h") == 0 ||
        strcmp(argv[1], "help") == 0) {
        usage(stdout);
        return 0;
    }
    if (strcmp(argv[1], "--version") == 0) {
        printf("scissor-xval %s\n", SX_VERSION);
        return 0;
    }
    for (size_t i = 0; i < COMMAND_COUNT; i++) {
        if (strcmp(argv[1], commands[i].name) == 0) {
            return commands[i].run(argc - 1, argv + 1);
        }
    }
    sx_cli_error("unknown command '%s'; expected one of the commands below", argv[1]);
    usage(stderr);
    return 2;
}
