# The command-line programs. Each subcommand lives in its own file; ode, simbody and
# mujoco fill engine_command.c's skeleton with their own parts. scissor-xval (the
# front end users call) has every command but hands simbody, mujoco and compare to
# scissor-xval-engines, the same program with Simbody and MuJoCo linked (cli/main.c):
# analytic, ode, diff, ... start without loading those. An engine configured off
# (SX_WITH_*) leaves its command saying so (exit 2).
set(sx_cli_sources main.c options.c run_output.c engine_command.c cmd_analytic.c cmd_linkage.c cmd_benchmark.c
                   benchmark_models.c
                   cmd_clearance.c
                   cmd_diff.c cmd_compare.c cmd_sweep.c cmd_drives.c)
set(sx_cli_libraries sx_mechanism sx_analytic sx_linkage_ic sx_benchmark
                     sx_clearance sx_compare sx_sweep sx_drives)
if(SX_WITH_ODE)
  list(APPEND sx_cli_sources cmd_ode.c)
  list(APPEND sx_cli_libraries sx_odesim)
endif()
set(sx_cli_definitions SX_VERSION="${PROJECT_VERSION}" SX_HAVE_ODE=$<BOOL:${SX_WITH_ODE}>
                       SX_HAVE_SIMBODY=$<BOOL:${SX_WITH_SIMBODY}>
                       SX_HAVE_MUJOCO=$<BOOL:${SX_WITH_MUJOCO}>)

set(sx_engine_sources)
set(sx_engine_libraries)
if(SX_WITH_SIMBODY)
  list(APPEND sx_engine_sources cmd_simbody.c)
  list(APPEND sx_engine_libraries sx_simbody)
endif()
if(SX_WITH_MUJOCO)
  list(APPEND sx_engine_sources cmd_mujoco.c)
  list(APPEND sx_engine_libraries sx_mujoco)
endif()
add_executable(scissor-xval-engines ${sx_cli_sources} ${sx_engine_sources})
target_link_libraries(scissor-xval-engines PRIVATE ${sx_cli_libraries} ${sx_engine_libraries})
set_target_properties(scissor-xval-engines PROPERTIES SX_ALL_ENGINES ON) # compare's registry
target_compile_definitions(scissor-xval-engines PRIVATE ${sx_cli_definitions} SX_ENGINES_BUILT=1)

# Installed, the front end finds the engine build at bin/../libexec/scissor-xval/.
file(RELATIVE_PATH sx_engines_from_bin /${CMAKE_INSTALL_BINDIR}
     /${CMAKE_INSTALL_LIBEXECDIR}/scissor-xval)
add_executable(scissor-xval ${sx_cli_sources})
target_link_libraries(scissor-xval PRIVATE ${sx_cli_libraries})
target_compile_definitions(scissor-xval PRIVATE ${sx_cli_definitions} SX_ENGINES_BUILT=0
                                                SX_ENGINES_FROM_BIN="${sx_engines_from_bin}")
add_dependencies(scissor-xval scissor-xval-engines) # it execs the engine build

install(TARGETS scissor-xval RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS scissor-xval-engines RUNTIME DESTINATION ${CMAKE_INSTALL_LIBEXECDIR}/scissor-xval)
