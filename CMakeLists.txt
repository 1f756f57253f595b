cmake_minimum_required(VERSION 3.25)
project(scissor-xval VERSION 0.1.0 DESCRIPTION "Cross-validation of planar scissor-chain dynamics" LANGUAGES C CXX)

option(SX_WERROR "Treat compiler warnings as errors (CI turns this on)" OFF)
option(SX_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
option(SX_BUILD_TESTS "Build the CTest suite" ON)
option(SX_FUZZ "Build libFuzzer harnesses (needs clang)" OFF)
# The three multibody engines. Off: the engine's module, its command, its adapter in
# compare's registry and its tests are not built; the analytic solver, diff, compare (rk4)
# and clearance are.
option(SX_WITH_ODE "Build the ODE model (odesim/, scissor-xval ode)" ON)
option(SX_WITH_SIMBODY "Build the Simbody model (simbody/, scissor-xval simbody)" ON)
option(SX_WITH_MUJOCO "Build the MuJoCo model (mujoco/, scissor-xval mujoco)" ON)

set(CMAKE_C_STANDARD 17)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

# Flags of the project's own code, on every target of the tree (sx_apply_flags at the end),
# not on anything configured globally. Floating point: never the fast-math flags; no FMA
# contraction, so results do not depend on the compiler's choice to fuse operations.
add_library(sx_flags INTERFACE)
target_compile_options(sx_flags INTERFACE
                       -ffp-contract=off
                       -Wall -Wextra -Wpedantic -Wshadow -Wvla -Wpointer-arith -Wcast-qual
                       -Wundef -Wformat=2
                       $<$<COMPILE_LANGUAGE:C>:-Wmissing-prototypes>
                       $<$<COMPILE_LANGUAGE:C>:-Wstrict-prototypes>
                       $<$<COMPILE_LANGUAGE:C>:-Wold-style-definition>
                       $<$<BOOL:${SX_WERROR}>:-Werror>)
target_compile_definitions(sx_flags INTERFACE _POSIX_C_SOURCE=200809L _XOPEN_SOURCE=700)

# Sanitizers and fuzzing instrument everything that is linked together, so they stay global.
if(SX_SANITIZE)
  # -O1 after the build type's flags (a Debug build's -O0): ASan's recommended level, the
  # sanitized test suite ~20 % faster, and GCC's format-truncation analysis sees more
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer -O1)
  add_link_options(-fsanitize=address,undefined)
endif()
if(SX_FUZZ)
  # coverage instrumentation for the libraries under test, sanitizers everywhere
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(PkgConfig REQUIRED)
pkg_check_modules(GSL REQUIRED IMPORTED_TARGET gsl)
pkg_check_modules(INIH REQUIRED IMPORTED_TARGET inih)
pkg_check_modules(CJSON REQUIRED IMPORTED_TARGET libcjson)
if(SX_WITH_ODE)
  pkg_check_modules(ODE REQUIRED IMPORTED_TARGET ode)
endif()
pkg_check_modules(CCD REQUIRED IMPORTED_TARGET ccd)
pkg_check_modules(FMT REQUIRED IMPORTED_TARGET fmt)
find_library(MATH_LIBRARY m REQUIRED)
find_package(Threads REQUIRED)

include(GNUInstallDirs)
# sx_library_headers(TARGET HEADER...): HEADERs (in the current source directory) are the
# library's public headers, installed as include/scissor_xval/HEADER (consumers write
# #include <scissor_xval/analytic.h>). In the build tree the target's PUBLIC include
# directory is build/public/TARGET/, holding links to these headers only: the module's
# private headers (*_internal.h, models.h, ...) stay on its own PRIVATE path, never on a
# consumer's, and a module sees another's public headers only if it links that module.
function(sx_library_headers target)
  set(stage ${PROJECT_BINARY_DIR}/public/${target})
  file(REMOVE_RECURSE ${stage})
  file(MAKE_DIRECTORY ${stage})
  set(files)
  foreach(header ${ARGN})
    file(CREATE_LINK ${CMAKE_CURRENT_SOURCE_DIR}/${header} ${stage}/${header} SYMBOLIC)
    list(APPEND files ${CMAKE_CURRENT_SOURCE_DIR}/${header})
  endforeach()
  target_include_directories(${target} PUBLIC $<BUILD_INTERFACE:${stage}>
                                              $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
                                       PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  install(FILES ${files} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/scissor_xval)
endfunction()

# The modules: the engines as configured (SX_WITH_*), the rest always.
set(sx_modules mechanism analytic linkage)
foreach(engine ODE SIMBODY MUJOCO)
  string(TOLOWER ${engine} module)
  if(module STREQUAL "ode")
    set(module odesim)
  endif()
  if(SX_WITH_${engine})
    list(APPEND sx_modules ${module})
  endif()
endforeach()
list(APPEND sx_modules clearance benchmark compare drives sweep cli)
if(SX_WITH_ODE AND SX_WITH_SIMBODY AND SX_WITH_MUJOCO)
  list(APPEND sx_modules bench) # sx-bench times every engine
endif()
foreach(module ${sx_modules})
  add_subdirectory(${module})
endforeach()
include(cmake/install.cmake)

if(SX_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

# sx_flags on every library and executable defined in the tree, PRIVATE (not passed on).
function(sx_apply_flags dir)
  get_property(targets DIRECTORY ${dir} PROPERTY BUILDSYSTEM_TARGETS)
  foreach(target ${targets})
    get_target_property(type ${target} TYPE)
    if(type MATCHES "^(STATIC_LIBRARY|SHARED_LIBRARY|OBJECT_LIBRARY|EXECUTABLE)$")
      target_link_libraries(${target} PRIVATE $<BUILD_INTERFACE:sx_flags>) # not exported
    endif()
  endforeach()
  get_property(subdirs DIRECTORY ${dir} PROPERTY SUBDIRECTORIES)
  foreach(sub ${subdirs})
    sx_apply_flags(${sub})
  endforeach()
endfunction()
sx_apply_flags(${CMAKE_CURRENT_SOURCE_DIR})
