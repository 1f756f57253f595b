cmake_minimum_required(VERSION 3.25)
project(scissor-xval VERSION 0.1.0 DESCRIPTION "Cross-validation of planar scissor-chain dynamics" LANGUAGES C CXX)

option(SX_WERROR "Treat compiler warnings as errors (CI turns this on)" OFF)
option(SX_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
option(SX_BUILD_TESTS "Build the CTest suite" ON)
option(SX_FUZZ "Build libFuzzer harnesses (needs clang)" OFF)

set(CMAKE_C_STANDARD 17)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

# Floating point: never the fast-math flags; no FMA contraction, so results do not depend on
# the compiler's choice to fuse operations.
add_compile_options(-ffp-contract=off)
add_compile_options(-Wall -Wextra -Wpedantic -Wshadow -Wvla -Wpointer-arith -Wcast-qual
                    -Wundef -Wformat=2
                    $<$<COMPILE_LANGUAGE:C>:-Wmissing-prototypes>
                    $<$<COMPILE_LANGUAGE:C>:-Wstrict-prototypes>
                    $<$<COMPILE_LANGUAGE:C>:-Wold-style-definition>)
if(SX_WERROR)
  add_compile_options(-Werror)
endif()
if(SX_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
if(SX_FUZZ)
  # coverage instrumentation for the libraries under test, sanitizers everywhere
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
add_compile_definitions(_POSIX_C_SOURCE=200809L _XOPEN_SOURCE=700)

find_package(PkgConfig REQUIRED)
pkg_check_modules(GSL REQUIRED IMPORTED_TARGET gsl)
pkg_check_modules(INIH REQUIRED IMPORTED_TARGET inih)
pkg_check_modules(CJSON REQUIRED IMPORTED_TARGET libcjson)
pkg_check_modules(ODE REQUIRED IMPORTED_TARGET ode)
pkg_check_modules(CCD REQUIRED IMPORTED_TARGET ccd)
pkg_check_modules(FMT REQUIRED IMPORTED_TARGET fmt)
find_library(MATH_LIBRARY m REQUIRED)
find_package(Threads REQUIRED)

add_subdirectory(mechanism)
foreach(module analytic odesim clearance compare sweep)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt)
    add_subdirectory(${module})
  endif()
endforeach()
add_subdirectory(cli)
add_subdirectory(bench)

if(SX_BUILD_TESTS)
  enable_testing()
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/tests/CMakeLists.txt)
    add_subdirectory(tests)
  endif()
endif()
