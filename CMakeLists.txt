cmake_minimum_required(VERSION 3.25)

project(soaring
  VERSION 0.1.0
  DESCRIPTION "Header-only C++20 library of policies for autonomous soaring in turbulent wind"
  LANGUAGES CXX)

# Our own find modules (FindFFTW3, FindRandom123). Directory-scoped: a parent
# project that add_subdirectory()s us does not see this change.
list(PREPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

# ---------------------------------------------------------------------------
# Options. Tests and examples default ON only when soaring is the top-level
# project, so a consumer using add_subdirectory()/FetchContent builds nothing
# but what it asks for.
# ---------------------------------------------------------------------------
option(SOARING_BUILD_TESTS "Build the doctest suite and the packaging tests" ${PROJECT_IS_TOP_LEVEL})
option(SOARING_BUILD_EXAMPLES "Build the example programs under examples/" ${PROJECT_IS_TOP_LEVEL})
option(SOARING_BUILD_BENCHMARKS "Build the Google Benchmark micro-benchmarks under bench/" OFF)
option(SOARING_BUILD_APPS "Build the study application under apps/study (its library, tests and, with SOARING_BUILD_EXAMPLES, its programs)" ${PROJECT_IS_TOP_LEVEL})
option(SOARING_BUILD_PYTHON "Build the Python module soaring (pybind11) under python/; skipped with a warning if pybind11 or Python is missing" OFF)
option(SOARING_BUILD_HEADER_CHECKS "Compile every public header on its own (self-containment check)" OFF)
option(SOARING_WARNINGS_AS_ERRORS "Add -Werror to soaring's own targets (tests, examples, benches)" OFF)
option(SOARING_NATIVE "Add -march=native to soaring's own targets (tests, examples, benches)" OFF)
option(SOARING_USE_OPENMP "Use OpenMP if it is available" ON)
option(SOARING_INSTALL "Generate the install rules" ${PROJECT_IS_TOP_LEVEL})

set(SOARING_INSTALL_CMAKEDIR "${CMAKE_INSTALL_DATADIR}/cmake/soaring"
  CACHE STRING "Install directory (relative to the prefix) of soaringConfig.cmake")

if(PROJECT_IS_TOP_LEVEL)
  # Default build type for single-config generators when the user gives none.
  if(NOT CMAKE_CONFIGURATION_TYPES AND NOT CMAKE_BUILD_TYPE)
    set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
    message(STATUS "soaring: no CMAKE_BUILD_TYPE given, using RelWithDebInfo")
  endif()
  # Our own targets compile as strict -std=c++20 (no GNU extensions). This is
  # a directory default only: consumers' targets are not affected.
  if(NOT DEFINED CMAKE_CXX_EXTENSIONS)
    set(CMAKE_CXX_EXTENSIONS OFF)
  endif()
endif()

# ---------------------------------------------------------------------------
# Dependencies (all Debian packages, installed by .ci/install-deps).
# ---------------------------------------------------------------------------
find_package(Eigen3 3.4 REQUIRED NO_MODULE)   # Eigen3::Eigen
find_package(Boost 1.74 REQUIRED)             # Boost::headers (Boost.Math)
find_package(FFTW3 REQUIRED)                  # FFTW3::fftw3 (cmake/FindFFTW3.cmake)
find_package(Random123 REQUIRED)              # Random123::Random123 (cmake/FindRandom123.cmake)

set(SOARING_HAVE_OPENMP OFF)
if(SOARING_USE_OPENMP)
  find_package(OpenMP COMPONENTS CXX)
  if(OpenMP_CXX_FOUND)
    set(SOARING_HAVE_OPENMP ON)
  else()
    message(STATUS "soaring: OpenMP not found, building without it (SOARING_HAVE_OPENMP undefined)")
  endif()
endif()

# ---------------------------------------------------------------------------
# The library: header-only INTERFACE target soaring::soaring.
# ---------------------------------------------------------------------------
add_library(soaring INTERFACE)
add_library(soaring::soaring ALIAS soaring)

target_compile_features(soaring INTERFACE cxx_std_20)
target_include_directories(soaring INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(soaring INTERFACE
  Eigen3::Eigen
  Boost::headers
  FFTW3::fftw3
  Random123::Random123)
if(SOARING_HAVE_OPENMP)
  target_link_libraries(soaring INTERFACE OpenMP::OpenMP_CXX)
  target_compile_definitions(soaring INTERFACE SOARING_HAVE_OPENMP=1)
endif()

# ---------------------------------------------------------------------------
# Flags for soaring's OWN targets only (tests, examples, benches). This target
# is never installed or exported: consumers of soaring::soaring get no
# warning, -Werror or -march flags from us.
# ---------------------------------------------------------------------------
add_library(soaring_dev_flags INTERFACE)
target_compile_options(soaring_dev_flags INTERFACE
  $<$<CXX_COMPILER_ID:GNU,Clang,AppleClang>:-Wall -Wextra -Wpedantic>
  $<$<CXX_COMPILER_ID:MSVC>:/W4 /permissive->)
if(SOARING_WARNINGS_AS_ERRORS)
  target_compile_options(soaring_dev_flags INTERFACE
    $<$<CXX_COMPILER_ID:GNU,Clang,AppleClang>:-Werror>
    $<$<CXX_COMPILER_ID:MSVC>:/WX>)
endif()
if(SOARING_NATIVE)
  include(CheckCXXCompilerFlag)
  check_cxx_compiler_flag(-march=native SOARING_COMPILER_HAS_MARCH_NATIVE)
  if(SOARING_COMPILER_HAS_MARCH_NATIVE)
    target_compile_options(soaring_dev_flags INTERFACE -march=native)
  else()
    message(WARNING "soaring: SOARING_NATIVE=ON but the compiler rejects -march=native; ignored")
  endif()
endif()

# ---------------------------------------------------------------------------
# Optional: compile each public header alone, to catch missing includes.
# ---------------------------------------------------------------------------
if(SOARING_BUILD_HEADER_CHECKS)
  file(GLOB_RECURSE _soaring_headers CONFIGURE_DEPENDS
    RELATIVE "${CMAKE_CURRENT_SOURCE_DIR}/include"
    "${CMAKE_CURRENT_SOURCE_DIR}/include/soaring/*.hpp")
  set(_soaring_header_tus "")
  foreach(_h IN LISTS _soaring_headers)
    string(MAKE_C_IDENTIFIER "${_h}" _id)
    set(_tu "${CMAKE_CURRENT_BINARY_DIR}/header_checks/${_id}.cpp")
    # Included twice on purpose: checks #pragma once as well.
    file(CONFIGURE OUTPUT "${_tu}" CONTENT "#include <${_h}>\n#include <${_h}>\n" @ONLY)
    list(APPEND _soaring_header_tus "${_tu}")
  endforeach()
  if(_soaring_header_tus)
    add_library(soaring_header_checks OBJECT ${_soaring_header_tus})
    target_link_libraries(soaring_header_checks PRIVATE soaring::soaring soaring_dev_flags)
  endif()
endif()

# ---------------------------------------------------------------------------
# Subprojects.
# ---------------------------------------------------------------------------
if(SOARING_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(SOARING_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
if(SOARING_BUILD_APPS)
  add_subdirectory(apps/study)
endif()
if(SOARING_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
set(SOARING_HAVE_PYTHON OFF)   # set by python/ when the module is built
if(SOARING_BUILD_PYTHON)
  add_subdirectory(python)
endif()

# ---------------------------------------------------------------------------
# Install: headers, exported target, package config + version + find modules.
#   <prefix>/include/soaring/...
#   <prefix>/share/cmake/soaring/{soaringConfig,soaringConfigVersion,
#                                 soaringTargets,FindFFTW3,FindRandom123}.cmake
#   <prefix>/share/doc/soaring/LICENSE
# ---------------------------------------------------------------------------
if(SOARING_INSTALL)
  install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  install(TARGETS soaring EXPORT soaringTargets)
  install(EXPORT soaringTargets
    NAMESPACE soaring::
    DESTINATION ${SOARING_INSTALL_CMAKEDIR})

  configure_package_config_file(
    "${CMAKE_CURRENT_SOURCE_DIR}/cmake/soaringConfig.cmake.in"
    "${CMAKE_CURRENT_BINARY_DIR}/soaringConfig.cmake"
    INSTALL_DESTINATION ${SOARING_INSTALL_CMAKEDIR})
  write_basic_package_version_file(
    "${CMAKE_CURRENT_BINARY_DIR}/soaringConfigVersion.cmake"
    VERSION ${PROJECT_VERSION}
    COMPATIBILITY SameMajorVersion
    ARCH_INDEPENDENT)
  install(FILES
    "${CMAKE_CURRENT_BINARY_DIR}/soaringConfig.cmake"
    "${CMAKE_CURRENT_BINARY_DIR}/soaringConfigVersion.cmake"
    "${CMAKE_CURRENT_SOURCE_DIR}/cmake/FindFFTW3.cmake"
    "${CMAKE_CURRENT_SOURCE_DIR}/cmake/FindRandom123.cmake"
    DESTINATION ${SOARING_INSTALL_CMAKEDIR})
  install(FILES LICENSE DESTINATION ${CMAKE_INSTALL_DOCDIR})   # share/doc/soaring
endif()

if(PROJECT_IS_TOP_LEVEL)
  message(STATUS "soaring ${PROJECT_VERSION}: tests=${SOARING_BUILD_TESTS} "
    "examples=${SOARING_BUILD_EXAMPLES} apps=${SOARING_BUILD_APPS} benchmarks=${SOARING_BUILD_BENCHMARKS} "
    "python=${SOARING_HAVE_PYTHON} "
    "openmp=${SOARING_HAVE_OPENMP} native=${SOARING_NATIVE} werror=${SOARING_WARNINGS_AS_ERRORS}")
endif()
