# cmake --install: the libraries (static) with their public headers in
# include/scissor_xval/ (sx_library_headers), a CMake package (find_package(scissor_xval):
# imported targets scissor_xval::mechanism, ::analytic, ...), a pkg-config file
# (scissor_xval.pc), scissor-xval in bin/ and scissor-xval-engines in
# libexec/scissor-xval/ (cli/CMakeLists.txt).
include(CMakePackageConfigHelpers)

# Exported as scissor_xval::<name>: the library target and its name in the package.
set(sx_export_libraries mechanism analytic linkage_ic clearance compare_diff
                        compare sweep)
set(sx_pc_libraries -lsx_sweep -lsx_compare -lsx_compare_registry_engines -lsx_compare_diff
                    -lsx_clearance -lsx_analytic -lsx_linkage_ic)
set(sx_pc_requires "gsl inih libcjson fmt ccd")
set(sx_pc_private_libs)
set(sx_config_dependencies)
if(SX_WITH_ODE)
  list(APPEND sx_export_libraries odesim)
  list(APPEND sx_pc_libraries -lsx_odesim)
  string(APPEND sx_pc_requires " ode")
  string(APPEND sx_config_dependencies "pkg_check_modules(ODE REQUIRED IMPORTED_TARGET ode)\n")
endif()
if(SX_WITH_SIMBODY)
  list(APPEND sx_export_libraries simbody)
  list(APPEND sx_pc_libraries -lsx_simbody)
  # Simbody's libraries, not simbody.pc: its Cflags carry -std=c++11, wrong for a C consumer
  list(APPEND sx_pc_private_libs -lSimTKsimbody -lSimTKmath -lSimTKcommon)
  string(APPEND sx_config_dependencies "find_dependency(Simbody CONFIG)\n")
endif()
if(SX_WITH_MUJOCO)
  list(APPEND sx_export_libraries mujoco)
  list(APPEND sx_pc_libraries -lsx_mujoco)
  list(APPEND sx_pc_private_libs -lmujoco) # libmujoco-dev has no .pc
  string(APPEND sx_config_dependencies "find_dependency(mujoco CONFIG)\n")
endif()
list(APPEND sx_pc_libraries -lsx_mechanism)

set(sx_export_targets)
foreach(name ${sx_export_libraries})
  set_target_properties(sx_${name} PROPERTIES EXPORT_NAME ${name})
  list(APPEND sx_export_targets sx_${name})
endforeach()
# the registry with every engine configured (compare/CMakeLists.txt), under compare
set_target_properties(sx_compare_registry_engines PROPERTIES EXPORT_NAME compare_registry)
list(APPEND sx_export_targets sx_compare_registry_engines)

install(TARGETS ${sx_export_targets} EXPORT scissor_xvalTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}) # headers: sx_library_headers
set(sx_cmake_dir ${CMAKE_INSTALL_LIBDIR}/cmake/scissor_xval)
install(EXPORT scissor_xvalTargets NAMESPACE scissor_xval:: DESTINATION ${sx_cmake_dir})
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/scissor_xvalConfig.cmake.in
                              ${PROJECT_BINARY_DIR}/scissor_xvalConfig.cmake
                              INSTALL_DESTINATION ${sx_cmake_dir})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/scissor_xvalConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/scissor_xvalConfig.cmake
              ${PROJECT_BINARY_DIR}/scissor_xvalConfigVersion.cmake
        DESTINATION ${sx_cmake_dir})

# scissor_xval.pc: static libraries, so consumers link with `pkg-config --static`.
# fmt (mechanism/format.cc) and Simbody are C++: -lstdc++ for a C program's link.
list(JOIN sx_pc_libraries " " SX_PC_LIBS)
list(APPEND sx_pc_private_libs -lstdc++ -lm -pthread)
list(JOIN sx_pc_private_libs " " SX_PC_LIBS_PRIVATE)
set(SX_PC_REQUIRES_PRIVATE "${sx_pc_requires}")
# prefix relative to the .pc file: right for any `cmake --install --prefix`
file(RELATIVE_PATH SX_PC_PREFIX_FROM_PCFILEDIR /${CMAKE_INSTALL_LIBDIR}/pkgconfig /)
string(REGEX REPLACE "/$" "" SX_PC_PREFIX_FROM_PCFILEDIR "${SX_PC_PREFIX_FROM_PCFILEDIR}")
configure_file(${PROJECT_SOURCE_DIR}/cmake/scissor_xval.pc.in ${PROJECT_BINARY_DIR}/scissor_xval.pc
               @ONLY)
install(FILES ${PROJECT_BINARY_DIR}/scissor_xval.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
