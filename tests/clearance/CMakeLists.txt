# Clearance module tests: closed-form distances, the paper case's usable range,
# symmetry, jointed pairs, trajectories, [geometry] case keys.
add_executable(test_clearance test_clearance.c)
target_link_libraries(test_clearance PRIVATE sx_clearance sx_mechanism)
target_include_directories(test_clearance PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/.. # sx_test.h
                                         ${PROJECT_SOURCE_DIR}/clearance) # clearance_internal.h
target_compile_definitions(test_clearance PRIVATE SX_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
add_test(NAME test_clearance COMMAND test_clearance)

# The command line: exit statuses, outputs.
add_test(NAME cli_clearance COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_clearance.sh
         $<TARGET_FILE:scissor-xval> ${PROJECT_SOURCE_DIR}/data)

# Long chains (100 and 4096 units) and the broad phase against the all-pairs reference.
add_executable(test_broad_phase test_broad_phase.c)
target_link_libraries(test_broad_phase PRIVATE sx_clearance sx_mechanism)
target_include_directories(test_broad_phase PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/.. # sx_test.h
                                         ${PROJECT_SOURCE_DIR}/clearance) # clearance_internal.h
target_compile_definitions(test_broad_phase PRIVATE SX_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
add_test(NAME test_broad_phase COMMAND test_broad_phase)
# cli_clearance also runs ode, simbody, mujoco and compare: "Disabled" without them
if(NOT SX_WITH_ODE OR NOT SX_WITH_SIMBODY OR NOT SX_WITH_MUJOCO)
  set_tests_properties(cli_clearance PROPERTIES DISABLED TRUE)
endif()
sx_test_properties()
