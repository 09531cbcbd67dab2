cmake_minimum_required(VERSION 3.25)
project(formfactor VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS ON)  # __float128 (quadmath) in the closed-form catalogue
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(FF_WARNINGS_AS_ERRORS "Treat compiler warnings as errors (on in CI)" OFF)
option(FF_SANITIZE "Build with AddressSanitizer and UBSan" OFF)
option(FF_BUILD_TESTS "Build the GoogleTest suites" ON)
option(FF_BUILD_BENCH "Build the benchmarks in bench/" ON)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(FFWarnings)
include(FFDependencies)

add_subdirectory(src)
if(FF_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(FF_BUILD_BENCH)
  add_subdirectory(bench)
endif()
