# Unit and regression tests (CTest). Each test program prints "N passed, N failed".
set(SX_DATA_DIR ${PROJECT_SOURCE_DIR}/data)

# Labels and timeouts of every test of the calling directory (each tests/ CMakeLists.txt
# calls it last; README "Tests and CI" lists the labels): `unit` a C test program linked with
# the libraries, `cli` a script running the scissor-xval program, `golden` the golden
# regression entries (also `cli`), `fuzz` the corpus replays (also `unit`), `slow` over
# ~15 s on the 2-core CI machine (measured; `ctest -LE slow` skips them), `heavy` (also
# `slow`) the end-to-end runs that the sanitized CI pass leaves out (each over 50 s under
# ASan; their code is the unit tests' and the other cli tests', which it runs). TIMEOUT:
# 900 s for `slow`, 300 s otherwise (~10x the slowest measured under load, ASan ~3x).
set(SX_HEAVY_TESTS compare.paper cli_sweep cli_benchmark)
set(SX_SLOW_TESTS ${SX_HEAVY_TESTS} cli_analytic compare.findings test_simbody_runs
    cli_sweep_interrupt test_mujoco_runs stop_reason compare.figures cli_sweep_keep)
set(SX_UNIT_TESTS bench.report compare.diff.library compare.diff.foreign compare.study.rk4 compare.probe
    compare.engines)
function(sx_test_properties)
  get_property(tests DIRECTORY PROPERTY TESTS)
  foreach(t ${tests})
    if(t MATCHES "^fuzz_")
      set(labels unit fuzz)
    elseif(t MATCHES "^golden\\.")
      set(labels cli golden)
    elseif(t MATCHES "^test_" OR t IN_LIST SX_UNIT_TESTS)
      set(labels unit)
    else()
      set(labels cli)
    endif()
    set(timeout 300)
    if(t IN_LIST SX_SLOW_TESTS)
      list(APPEND labels slow)
      set(timeout 900)
    endif()
    if(t IN_LIST SX_HEAVY_TESTS)
      list(APPEND labels heavy)
    endif()
    get_test_property(${t} LABELS own) # a label set at registration (install) is kept
    if(own)
      list(APPEND labels ${own})
    endif()
    set_tests_properties(${t} PROPERTIES LABELS "${labels}" TIMEOUT ${timeout})
  endforeach()
endfunction()

function(sx_add_test name)
  add_executable(${name} ${name}.c ${ARGN})
  target_link_libraries(${name} PRIVATE sx_analytic sx_mechanism PkgConfig::GSL)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE SX_DATA_DIR="${SX_DATA_DIR}")
  add_test(NAME ${name} COMMAND ${name})
endfunction()

sx_add_test(test_sx_test)
sx_add_test(test_case)
sx_add_test(test_format)
sx_add_test(test_atomic)
sx_add_test(test_result_read)
target_link_options(test_atomic PRIVATE -Wl,--wrap=rename)
sx_add_test(test_topology)
sx_add_test(test_linkage_desc)
sx_add_test(test_linkage_read)
sx_add_test(test_linkage_solver)
target_link_libraries(test_linkage_solver PRIVATE sx_linkage_ic)
target_include_directories(test_linkage_solver PRIVATE ${PROJECT_SOURCE_DIR}/linkage) # linkage_internal.h, linkage_chain.h (here)
sx_add_test(test_linkage_scissor)
target_link_libraries(test_linkage_scissor PRIVATE sx_linkage_ic)
sx_add_test(test_linkage_from_case)
sx_add_test(test_linkage_scissor_out)
sx_add_test(test_linkage_case)
target_link_libraries(test_linkage_case PRIVATE sx_linkage_ic)
# the published benchmark problems (benchmark/): builders, references, scoring
foreach(name test_benchmark_problems test_benchmark_reference test_benchmark_score
             test_benchmark_andrews test_linkage_singular)
  sx_add_test(${name})
  target_link_libraries(${name} PRIVATE sx_benchmark)
endforeach()
target_link_libraries(test_linkage_singular PRIVATE sx_linkage_ic)
target_link_libraries(test_benchmark_andrews PRIVATE sx_linkage_ic) # the solver vs the independent reference
sx_add_test(test_ic)
sx_add_test(test_eom)
sx_add_test(test_forces newton_euler.c)
sx_add_test(test_run newton_euler.c)
sx_add_test(test_drive newton_euler.c)
sx_add_test(test_run_skeleton)
if(SX_WITH_ODE)
  # the ODE run's peak-force error estimate and dt advice against the analytic peak
  sx_add_test(test_odesim_advice)
  target_link_libraries(test_odesim_advice PRIVATE sx_odesim)
endif()
foreach(name test_ic test_eom test_forces)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/analytic) # analytic_ic.h
endforeach()

# The command line: exit statuses, messages, atomic outputs.
add_test(NAME cli_analytic COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.sh
         $<TARGET_FILE:scissor-xval> ${SX_DATA_DIR})
add_test(NAME cli_messages COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_messages_test.sh
         $<TARGET_FILE:scissor-xval> ${SX_DATA_DIR})
# every command's --help against what it takes: LINKAGE_FILE named = a linkage file runs
add_test(NAME cli_help_files COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/help_files_test.sh
         $<TARGET_FILE:scissor-xval> ${SX_DATA_DIR})
# scripts/bench-report's tables from a canned sx-bench output (docs/benchmarks.md).
add_test(NAME bench.report COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/bench_report_test.sh
         ${PROJECT_SOURCE_DIR})
# A run without -o never replaces an earlier run in its default directory.
add_test(NAME cli_default_output COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/default_output_test.sh
         $<TARGET_FILE:scissor-xval> ${SX_DATA_DIR})
add_test(NAME cli_linkage COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/linkage_cli_test.sh
         $<TARGET_FILE:scissor-xval> ${SX_DATA_DIR})
add_test(NAME cli_benchmark COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/benchmark_cli_test.sh
         $<TARGET_FILE:scissor-xval> ${SX_WITH_ODE} ${SX_WITH_SIMBODY} ${SX_WITH_MUJOCO})
set_tests_properties(cli_benchmark PROPERTIES TIMEOUT 600) # every model's quick ladder
add_test(NAME stop_reason COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/stop_reason_test.sh
         $<TARGET_FILE:scissor-xval> ${SX_DATA_DIR})
# a case with units of their own refused by every model of equal units
add_test(NAME cli_units_refused COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/units_refusal_test.sh
         $<TARGET_FILE:scissor-xval> ${SX_DATA_DIR} ${SX_WITH_ODE} ${SX_WITH_SIMBODY}
         ${SX_WITH_MUJOCO})

add_subdirectory(fuzz)

# The engines' tests where the engine is built (SX_WITH_*).
foreach(engine ODE SIMBODY MUJOCO)
  string(TOLOWER ${engine} module)
  if(module STREQUAL "ode")
    set(module odesim)
  endif()
  if(SX_WITH_${engine})
    add_subdirectory(${module})
  endif()
endforeach()
foreach(module clearance compare)
  add_subdirectory(${module})
endforeach()

# The installed library (cmake --install into a temporary prefix, examples/downstream
# through find_package and pkg-config). Not in sanitizer or fuzz builds: their libraries
# need the sanitizer runtime in every consumer's link.
if(NOT SX_SANITIZE AND NOT SX_FUZZ)
  add_test(NAME install COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install_test.sh ${PROJECT_SOURCE_DIR}
                                ${PROJECT_BINARY_DIR})
  set_tests_properties(install PROPERTIES LABELS install TIMEOUT 300)
endif()

add_test(NAME cli_sweep COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/sweep_test.sh
         $<TARGET_FILE:scissor-xval> ${SX_DATA_DIR})
add_test(NAME cli_sweep_interrupt COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/sweep_interrupt_test.sh
         $<TARGET_FILE:scissor-xval> ${SX_DATA_DIR})
# each case's case file (always) and result directory (--keep-runs) kept
add_test(NAME cli_sweep_keep COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/sweep_keep_test.sh
         $<TARGET_FILE:scissor-xval> ${SX_DATA_DIR})
# models = linkage: the general IC solver in every case, against the closed form
add_test(NAME cli_sweep_linkage COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/sweep_linkage_test.sh
         $<TARGET_FILE:scissor-xval> ${SX_DATA_DIR})
# a base case with units of their own: the general IC solver as the reference, ODE beside
add_test(NAME cli_sweep_units COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/sweep_units_test.sh
         $<TARGET_FILE:scissor-xval> ${SX_DATA_DIR})

# Without ODE the CLI scripts that also run `ode` or `compare` over it are reported as
# "Disabled"; cli_no_engine checks what such a build says instead.
if(NOT SX_WITH_ODE)
  set_tests_properties(cli_analytic cli_sweep_interrupt cli_sweep_units PROPERTIES DISABLED TRUE)
endif()
if(NOT SX_WITH_ODE OR NOT SX_WITH_SIMBODY OR NOT SX_WITH_MUJOCO)
  add_test(NAME cli_no_engine COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/no_engine_test.sh
           $<TARGET_FILE:scissor-xval> ${SX_DATA_DIR} ${SX_WITH_ODE} ${SX_WITH_SIMBODY}
           ${SX_WITH_MUJOCO})
endif()
add_test(NAME cli_sweep_slurm_scripts COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/sweep_slurm_script_test.sh
         $<TARGET_FILE:scissor-xval> ${SX_DATA_DIR})
add_test(NAME cli_sweep_parallel COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/sweep_parallel_test.sh
         $<TARGET_FILE:scissor-xval> ${SX_DATA_DIR})
set_tests_properties(cli_sweep_parallel PROPERTIES LABELS parallel SKIP_RETURN_CODE 77 TIMEOUT 120)

# sweep --slurm on a real one-node Slurm cluster the test starts (slurm-wlm, munge; as
# root); 77 = skipped where the daemons cannot start. Label slurm: `ctest -L slurm`.
add_test(NAME sweep_slurm COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slurm/slurm_test.sh
         $<TARGET_FILE:scissor-xval> ${SX_DATA_DIR})
set_tests_properties(sweep_slurm PROPERTIES LABELS slurm SKIP_RETURN_CODE 77 TIMEOUT 180)
# Tests that run every engine (stop names, CLI messages in ode/simbody/mujoco) or the
# ODE check of a sweep: "Disabled" in a build with one of them off.
if(NOT SX_WITH_ODE OR NOT SX_WITH_SIMBODY OR NOT SX_WITH_MUJOCO)
  # cli_default_output and cli_units_refused run ode, simbody, mujoco and compare too
  set_tests_properties(cli_messages stop_reason cli_default_output cli_units_refused
                       cli_help_files PROPERTIES DISABLED TRUE)
endif()
if(NOT SX_WITH_ODE)
  set_tests_properties(cli_sweep_slurm_scripts cli_sweep_parallel sweep_slurm
                       PROPERTIES DISABLED TRUE)
endif()
sx_test_properties()
