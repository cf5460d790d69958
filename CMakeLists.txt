cmake_minimum_required(VERSION 3.20)
project(hjtab VERSION 0.1.0 LANGUAGES C CXX)

# Value-function tables for attainable-set MPC: offline solvers, compression, onboard runtime.

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_C_STANDARD 99)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")

option(HJTAB_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(HJTAB_BUILD_TESTS "Build the Catch2 test suite" ON)
option(HJTAB_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(HJTAB_SLOW_TESTS "Register tests tagged [slow] with ctest" OFF)
option(HJTAB_NATIVE "Optimise for the build machine's CPU (-march=native)" OFF)
option(HJTAB_WITH_MPI "Distributed builds over MPI (distributed/), when MPI is found" ON)

find_program(HJTAB_CCACHE ccache)
if(HJTAB_CCACHE)
  set(CMAKE_C_COMPILER_LAUNCHER "${HJTAB_CCACHE}")
  set(CMAKE_CXX_COMPILER_LAUNCHER "${HJTAB_CCACHE}")
endif()

include(GNUInstallDirs)
include(HjtabWarnings)

if(HJTAB_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(HJTAB_NATIVE)
  add_compile_options(-march=native)
endif()

# Third-party packages (all Debian 12). Each module links only what DESIGN.md allows it.
find_package(nlohmann_json 3 CONFIG REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_path(XXHASH_INCLUDE_DIR xxhash.h REQUIRED)
find_library(XXHASH_LIBRARY xxhash REQUIRED)

configure_file(cmake/version.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/hjtab/version.hpp @ONLY)

# Modules in dependency order (DESIGN.md); a module folder without a CMakeLists.txt is skipped.
if(HJTAB_WITH_MPI)
  find_package(MPI COMPONENTS CXX)
  if(NOT MPI_CXX_FOUND)
    message(STATUS "hjtab: MPI not found, building without distributed/ (mpirun hjtab build)")
  endif()
endif()
set(HJTAB_MPI ${MPI_CXX_FOUND})
foreach(module runtime tables hjb compress formats pipeline sim distributed cli)
  if(module STREQUAL "distributed" AND NOT HJTAB_MPI)
    continue()
  endif()
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt)
    add_subdirectory(${module})
  endif()
endforeach()

# Python bindings (python/): on when pybind11 is found, built for Debian's /usr/bin/python3
# unless -DPYTHON_EXECUTABLE= names another interpreter. Not in sanitizer builds: python3 cannot
# load an ASan extension (without LD_PRELOAD), so its tests would not run there anyway.
option(HJTAB_BUILD_PYTHON "Build the hjtab Python module (pybind11)" ON)
if(HJTAB_BUILD_PYTHON AND NOT HJTAB_SANITIZE AND TARGET hjtab_hjb AND TARGET hjtab_compress)
  if(NOT PYTHON_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(PYTHON_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python the hjtab module is built for")
  endif()
  set(Python_EXECUTABLE ${PYTHON_EXECUTABLE})
  find_package(pybind11 2.6 CONFIG QUIET)
  if(pybind11_FOUND)
    add_subdirectory(python)
  else()
    message(STATUS "pybind11 not found: the hjtab Python module is not built")
  endif()
endif()

if(HJTAB_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(HJTAB_BUILD_BENCHMARKS)
  find_package(benchmark CONFIG)
  if(benchmark_FOUND)
    add_subdirectory(benchmarks)
  endif()
endif()

include(HjtabInstall)
