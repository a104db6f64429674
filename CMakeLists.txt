# graintrace: quasi-static DEM pipeline for dense granular materials.
# Libraries live in libs/<module>, one thin program per stage in apps/<stage>,
# one GoogleTest binary per library in tests/<module>.
cmake_minimum_required(VERSION 3.25)
project(graintrace LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(GRAINTRACE_BUILD_TESTS "Build the GoogleTest suites" ON)
option(GRAINTRACE_BUILD_BENCH "Build the benchmarks in bench/" ON)
set(GRAINTRACE_EXCLUDE "" CACHE STRING "Module, app or test folder names to leave out of this build (developer aid)")

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(yaml-cpp REQUIRED)
find_package(spdlog REQUIRED)
find_package(CLI11 REQUIRED)
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(OpenSSL REQUIRED COMPONENTS Crypto)

# Warnings apply to our own targets only.
add_library(graintrace_warnings INTERFACE)
target_compile_options(graintrace_warnings INTERFACE -Wall -Wextra -Wpedantic)
# Same bits in every SIMD width (core/simd.hpp): never fuse a multiply and an add.
add_compile_options(-ffp-contract=off)
# sqrt and friends need not set errno (nothing reads it): the compiler may then inline them
# as single instructions and share repeated ones. Results are the same bits (IEEE sqrt is
# correctly rounded either way).
add_compile_options(-fno-math-errno)

include(cmake/version.cmake)

add_subdirectory(libs)
add_subdirectory(apps)

if(GRAINTRACE_BUILD_TESTS)
  find_package(GTest REQUIRED)
  enable_testing()
  include(GoogleTest)
  add_subdirectory(tests)
endif()
if(GRAINTRACE_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
