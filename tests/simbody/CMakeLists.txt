# Tests of the Simbody model. test_simbody_runs links sx_analytic (the reference, in the test
# only); the module itself never does.
add_executable(test_simbody test_simbody.c)
target_link_libraries(test_simbody PRIVATE sx_simbody sx_compare sx_mechanism)
set_target_properties(test_simbody PROPERTIES SX_ALL_ENGINES ON) # compare's registry with the adapters
target_include_directories(test_simbody PRIVATE ${PROJECT_SOURCE_DIR}/compare) # models.h
add_executable(test_simbody_runs test_simbody_runs.c)
target_link_libraries(test_simbody_runs PRIVATE sx_simbody sx_analytic sx_mechanism)
# Simbody from any linkage against the general IC solver (linked in the test only)
add_executable(test_simbody_linkage test_simbody_linkage.c)
target_link_libraries(test_simbody_linkage PRIVATE sx_simbody sx_linkage_ic sx_mechanism)
foreach(name test_simbody test_simbody_runs test_simbody_linkage)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/tests)
  target_compile_definitions(${name} PRIVATE SX_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
  add_test(NAME ${name} COMMAND ${name})
endforeach()

# The command line: exit statuses, outputs, the refusal of an unsupported key, SIGINT.
add_test(NAME cli_simbody COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_simbody_test.sh
         $<TARGET_FILE:scissor-xval> ${PROJECT_SOURCE_DIR}/data)
sx_test_properties()
