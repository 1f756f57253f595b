/* cmd_compare.c -- scissor-xval compare CASE: the analytic-vs-ODE dt-ladder study. */
#include "commands.h"
#include "compare.h"

int sx_cmd_compare(int argc, char **argv)
{
    (void)argc;
    (void)argv;
    sx_cli_error("compare: this build lacks the analytic and ODE models");
    return 2;
}
