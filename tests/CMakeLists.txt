# Unit and regression tests (CTest). Each test program prints "N passed, N failed".
set(SX_DATA_DIR ${PROJECT_SOURCE_DIR}/data)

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
