cmake_minimum_required(VERSION 3.25)
project(delam VERSION 0.1.0 LANGUAGES C CXX
        DESCRIPTION "Coarse-grained vs atomistic (LAMMPS) graphene delamination harness")

option(DELAM_BUILD_TESTS "Build the ctest suite (unit, xval, smoke)" ON)
option(DELAM_BUILD_BENCH "Build the benchmarks in bench/" ON)
option(DELAM_WARNINGS_AS_ERRORS "Treat compiler warnings as errors" OFF)
option(DELAM_NATIVE_ARCH "Compile the coarse-model kernels for this CPU (-march=native)" ON)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(DelamWarnings)

set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

find_package(fmt CONFIG REQUIRED)
find_package(tomlplusplus CONFIG REQUIRED)
find_package(nlohmann_json CONFIG REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(Eigen3 CONFIG REQUIRED)
find_package(Threads REQUIRED)

add_subdirectory(common)
add_subdirectory(scenario)
add_subdirectory(io)
add_subdirectory(coarse)
add_subdirectory(compare)
add_subdirectory(atomistic)
add_subdirectory(study)
add_subdirectory(cli)

if(DELAM_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(DELAM_BUILD_BENCH)
  add_subdirectory(bench)
endif()
