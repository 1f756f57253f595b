# A downstream project using an installed scissor-xval through its CMake package:
#   cmake -S examples/downstream -B build-downstream -DCMAKE_PREFIX_PATH=PREFIX
#   cmake --build build-downstream && build-downstream/peak_force data/cases/paper.ini
cmake_minimum_required(VERSION 3.25)
# CXX: the static libraries hold C++ (fmt, Simbody), so the link is a C++ one
project(scissor_xval_downstream LANGUAGES C CXX)

find_package(scissor_xval 0.1 REQUIRED)

add_executable(peak_force peak_force.c)
target_link_libraries(peak_force PRIVATE scissor_xval::analytic)
