# Tests of the ODE model alone (never linked with analytic/).
foreach(name test_odesim test_odesim_runs test_odesim_drive)
  add_executable(${name} ${name}.c)
  target_link_libraries(${name} PRIVATE sx_odesim sx_mechanism)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/.. ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE SX_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
  add_test(NAME ${name} COMMAND ${name})
endforeach()

# Any linkage in ODE against the general IC solver (the test may link both; the engine never).
# test_ode_linkage_short: the same source on 0.1 s at one step (the one memcheck runs).
foreach(name test_ode_linkage test_ode_linkage_short)
  add_executable(${name} test_ode_linkage.c)
  target_link_libraries(${name} PRIVATE sx_odesim sx_linkage_ic sx_mechanism)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  target_compile_definitions(${name} PRIVATE SX_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
  add_test(NAME ${name} COMMAND ${name})
endforeach()
target_compile_definitions(test_ode_linkage_short PRIVATE SX_ODE_LINKAGE_SHORT)

# Motion mode of a scissor case on the linkage's world (K0's servo) against the IC solver.
add_executable(test_ode_servo test_ode_servo.c)
target_link_libraries(test_ode_servo PRIVATE sx_odesim sx_linkage_ic sx_mechanism)
target_include_directories(test_ode_servo PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_compile_definitions(test_ode_servo PRIVATE SX_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
add_test(NAME test_ode_servo COMMAND test_ode_servo)

# The command line: exit statuses and outputs of scissor-xval ode.
add_test(NAME cli_ode COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_ode_test.sh
         $<TARGET_FILE:scissor-xval> ${PROJECT_SOURCE_DIR}/data)

# scissor-xval ode on a linkage file: outputs, refusals, bad input, Ctrl-C.
add_test(NAME cli_ode_linkage COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_ode_linkage_test.sh
         $<TARGET_FILE:scissor-xval> ${PROJECT_SOURCE_DIR}/data)

# The drive laws against the analytic model: the ODE servo's inverse dynamics, a table.
add_test(NAME drive_vs_analytic COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/drive_vs_analytic_test.sh
         $<TARGET_FILE:scissor-xval> ${PROJECT_SOURCE_DIR}/data)

# Motion mode's start against the analytic inverse dynamics: the first rows and the order.
add_test(NAME motion_start COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/motion_start_test.sh
         $<TARGET_FILE:scissor-xval> ${PROJECT_SOURCE_DIR}/data)
# The stop row, an ODE state at theta_stop, against the analytic model's.
add_test(NAME ode_stop_row COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/stop_row_test.sh
         $<TARGET_FILE:scissor-xval> ${PROJECT_SOURCE_DIR}/data)
sx_test_properties()
