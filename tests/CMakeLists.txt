# Unit and regression tests (CTest). Each test program prints "N passed, N failed".
set(SX_DATA_DIR ${PROJECT_SOURCE_DIR}/data)

# Labels and timeouts of every test of the calling directory (each tests/ CMakeLists.txt
# calls it last; README "Tests" lists the labels): `unit` a C test program linked with
# the libraries, `cli` a script running the scissor-xval program, `golden` the golden
# regression entries (also `cli`), `fuzz` the corpus replays (also `unit`), `slow` over
# ~15 s on the 2-core CI machine (measured; `ctest -LE slow` skips them). TIMEOUT: 900 s
# for `slow`, 300 s otherwise (~10x the slowest measured under load, ASan builds ~3x).
set(SX_SLOW_TESTS compare.paper cli_sweep cli_analytic compare.findings test_simbody_runs
    cli_sweep_interrupt test_mujoco_runs)
set(SX_UNIT_TESTS compare.diff.library compare.diff.foreign compare.study.rk4 compare.probe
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
sx_add_test(test_ic)
sx_add_test(test_eom)
sx_add_test(test_forces newton_euler.c)
sx_add_test(test_run newton_euler.c)
sx_add_test(test_drive newton_euler.c)

# The command line: exit statuses, messages, atomic outputs.
add_test(NAME cli_analytic COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.sh
         $<TARGET_FILE:scissor-xval> ${SX_DATA_DIR})

add_subdirectory(fuzz)

foreach(module odesim simbody clearance compare)
  add_subdirectory(${module})
endforeach()
add_subdirectory(mujoco)

add_test(NAME cli_sweep COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/sweep_test.sh
         $<TARGET_FILE:scissor-xval> ${SX_DATA_DIR})
add_test(NAME cli_sweep_interrupt COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/sweep_interrupt_test.sh
         $<TARGET_FILE:scissor-xval> ${SX_DATA_DIR})
sx_test_properties()
