# The command-line programs. Each subcommand lives in its own file; every module is
# always built. scissor-xval (the front end users call) has every command but hands
# simbody, mujoco and compare to scissor-xval-engines, the same program with Simbody and
# MuJoCo linked (cli/main.c): analytic, ode, diff, ... start without loading those.
set(sx_cli_sources main.c options.c clearance_summary.c cmd_analytic.c cmd_ode.c cmd_clearance.c
                   cmd_diff.c cmd_compare.c cmd_sweep.c cmd_drives.c)
set(sx_cli_libraries sx_mechanism sx_analytic sx_odesim sx_clearance sx_compare sx_sweep sx_drives)

add_executable(scissor-xval-engines ${sx_cli_sources} cmd_simbody.c cmd_mujoco.c)
target_link_libraries(scissor-xval-engines PRIVATE ${sx_cli_libraries} sx_simbody sx_mujoco
                                                   sx_compare_engines)
target_compile_definitions(scissor-xval-engines PRIVATE SX_VERSION="${PROJECT_VERSION}"
                                                        SX_ENGINES_BUILT=1)

add_executable(scissor-xval ${sx_cli_sources})
target_link_libraries(scissor-xval PRIVATE ${sx_cli_libraries})
target_compile_definitions(scissor-xval PRIVATE SX_VERSION="${PROJECT_VERSION}"
                                                SX_ENGINES_BUILT=0)
add_dependencies(scissor-xval scissor-xval-engines) # it execs the engine build
