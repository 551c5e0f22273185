cmake_minimum_required(VERSION 3.25)
project(bipedgen VERSION 0.1.0 LANGUAGES CXX
  DESCRIPTION "Symbolic balance equations, singularity-free kernels and sway optimization for a 12-DOF biped")

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(BIPEDGEN_BUILD_TESTS "Build the test suite" ON)
option(BIPEDGEN_BUILD_BENCH "Build the benchmarks" ON)
# scripts/fuzz: only the libFuzzer targets of fuzz/ and the libraries they read with.
option(BIPEDGEN_FUZZ "Build only the libFuzzer targets (fuzz/); needs clang" OFF)
# scripts/test-sanitize: e.g. address,undefined, for every target of the project.
set(BIPEDGEN_SANITIZE "" CACHE STRING "Sanitizers to build with (-fsanitize=...), empty for none")
# The Python module (python/, docs/python.md). Off for the sanitizer build: an
# instrumented extension cannot be loaded by an uninstrumented python3.
option(BIPEDGEN_PYTHON "Build the Python module bipedgen (pybind11, NumPy)" ON)

if(BIPEDGEN_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "BIPEDGEN_FUZZ needs clang (libFuzzer), not ${CMAKE_CXX_COMPILER_ID}: "
                        "configure with -DCMAKE_CXX_COMPILER=clang++-14 (scripts/fuzz does)")
  endif()
  if(NOT BIPEDGEN_SANITIZE)
    set(BIPEDGEN_SANITIZE address,undefined)
  endif()
endif()

include(cmake/BipedgenWarnings.cmake)
include(cmake/BipedgenHeaders.cmake)
include(cmake/BipedgenSanitize.cmake)
include(cmake/BipedgenDependencies.cmake)

if(BIPEDGEN_FUZZ)
  # The readers under test and nothing else: no kernels, derivation, tests or
  # install. All of it instrumented for libFuzzer's coverage feedback.
  add_compile_options(-fsanitize=fuzzer-no-link)
  add_subdirectory(model)
  add_subdirectory(fuzz)
  return()
endif()

# The Python module is a shared object that links the static libraries.
if(BIPEDGEN_PYTHON)
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)
endif()

# Data flows one way (docs/architecture.md): model -> symbolic -> derive -> generated
# (kernels) -> runtime -> optimize -> app. Each folder defines its own target.
# The shipped robots and gaits, laid out in the build tree as in an installed
# one (<prefix>/share/bipedgen), where the tools find them beside themselves.
set(BIPEDGEN_DATA_BUILD_DIR "${PROJECT_BINARY_DIR}/share/bipedgen")
add_subdirectory(model)
add_subdirectory(derive)
add_subdirectory(generated)
add_subdirectory(runtime)
add_subdirectory(optimize)
add_subdirectory(simulate)
add_subdirectory(app)

if(BIPEDGEN_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(BIPEDGEN_BUILD_BENCH)
  add_subdirectory(bench)
endif()
# After enable_testing(): its tests are registered in ctest.
if(BIPEDGEN_PYTHON)
  add_subdirectory(python)
endif()

include(cmake/BipedgenInstall.cmake)
