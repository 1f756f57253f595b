# The thin command-line program. Each subcommand lives in its own file.
add_executable(scissor-xval main.c clearance_summary.c cmd_analytic.c cmd_ode.c cmd_clearance.c
               cmd_diff.c cmd_compare.c cmd_sweep.c)
target_link_libraries(scissor-xval PRIVATE sx_mechanism sx_analytic sx_odesim sx_clearance
                      sx_compare sx_sweep)
# Every module is always built; SX_HAVE_* stay defined until cli/ drops its #ifdefs.
target_compile_definitions(scissor-xval PRIVATE SX_VERSION="${PROJECT_VERSION}" SX_HAVE_ANALYTIC
                           SX_HAVE_ODESIM SX_HAVE_CLEARANCE SX_HAVE_COMPARE SX_HAVE_SWEEP)
