# Tests of the ODE model alone (never linked with analytic/).
add_executable(test_odesim test_odesim.c)
target_link_libraries(test_odesim PRIVATE sx_odesim sx_mechanism)
target_include_directories(test_odesim PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_compile_definitions(test_odesim PRIVATE SX_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
add_test(NAME test_odesim COMMAND test_odesim)
set_tests_properties(test_odesim PROPERTIES TIMEOUT 120)

# The command line: exit statuses and outputs of scissor-xval ode.
add_test(NAME cli_ode COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_ode_test.sh
         $<TARGET_FILE:scissor-xval> ${PROJECT_SOURCE_DIR}/data)
