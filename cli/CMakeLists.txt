# The thin command-line program. Each subcommand lives in its own file; every module is
# always built (no optional-module branches).
add_executable(scissor-xval main.c options.c clearance_summary.c cmd_analytic.c cmd_ode.c
                            cmd_simbody.c cmd_mujoco.c cmd_clearance.c cmd_diff.c cmd_compare.c
                            cmd_sweep.c)
target_link_libraries(scissor-xval PRIVATE sx_mechanism sx_analytic sx_odesim sx_simbody sx_mujoco
                                           sx_clearance sx_compare sx_sweep)
target_compile_definitions(scissor-xval PRIVATE SX_VERSION="${PROJECT_VERSION}")
