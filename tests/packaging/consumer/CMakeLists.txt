# A minimal downstream project, built by tests/packaging/run_consumer.cmake.
#   SOARING_CONSUMER_MODE=find_package (default): find_package(soaring CONFIG)
#                                       (point CMAKE_PREFIX_PATH at the install)
#   SOARING_CONSUMER_MODE=subdir:       add_subdirectory(${SOARING_SOURCE_DIR})
cmake_minimum_required(VERSION 3.25)
project(soaring_consumer LANGUAGES CXX)

set(SOARING_CONSUMER_MODE "find_package" CACHE STRING "find_package or subdir")
set_property(CACHE SOARING_CONSUMER_MODE PROPERTY STRINGS find_package subdir)

if(SOARING_CONSUMER_MODE STREQUAL "find_package")
  find_package(soaring 0.1 CONFIG REQUIRED)
elseif(SOARING_CONSUMER_MODE STREQUAL "subdir")
  if(NOT EXISTS "${SOARING_SOURCE_DIR}/CMakeLists.txt")
    message(FATAL_ERROR "SOARING_CONSUMER_MODE=subdir needs -DSOARING_SOURCE_DIR=<soaring source tree>")
  endif()
  add_subdirectory("${SOARING_SOURCE_DIR}" soaring_build)
else()
  message(FATAL_ERROR "SOARING_CONSUMER_MODE must be find_package or subdir, not '${SOARING_CONSUMER_MODE}'")
endif()

if(NOT TARGET soaring::soaring)
  message(FATAL_ERROR "soaring::soaring is not defined")
endif()

add_executable(soaring_consumer main.cpp)
target_link_libraries(soaring_consumer PRIVATE soaring::soaring)
