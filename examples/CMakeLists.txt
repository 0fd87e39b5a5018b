# Examples: every directory examples/<name>/ that contains a main.cpp becomes
# an executable target <name> (binary at build/<preset>/examples/<name>/<name>),
# built from all *.cpp in that directory and linked to soaring::soaring,
# CLI11::CLI11 and soaring_dev_flags. The glob re-runs on each build, so a new
# example directory appears without touching this file. Directories without a
# main.cpp (e.g. examples/plots/, Python scripts) are ignored.
#
# An example that needs more (e.g. MPI for the sweep driver) puts its own
# CMakeLists.txt in its directory; that file is add_subdirectory()'d instead
# and can call
#   soaring_add_example(<name> SOURCES main.cpp ... [MPI])
# where MPI links MPI::MPI_CXX and defines SOARING_HAVE_MPI=1 (the example is
# skipped with a message if MPI is not found).

find_package(CLI11 CONFIG REQUIRED)

function(soaring_add_example name)
  cmake_parse_arguments(PARSE_ARGV 1 arg "MPI" "" "SOURCES")
  if(NOT arg_SOURCES)
    message(FATAL_ERROR "soaring_add_example(${name}): no SOURCES")
  endif()
  if(arg_MPI)
    find_package(MPI COMPONENTS CXX)
    if(NOT MPI_CXX_FOUND)
      message(STATUS "soaring: MPI not found, example '${name}' not built")
      return()
    endif()
  endif()
  add_executable(${name} ${arg_SOURCES})
  # Binary at <build>/examples/<name>/<name>, whichever way it was added.
  set_target_properties(${name} PROPERTIES
    RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}/examples/${name}")
  target_link_libraries(${name} PRIVATE soaring::soaring CLI11::CLI11 soaring_dev_flags)
  if(arg_MPI)
    target_link_libraries(${name} PRIVATE MPI::MPI_CXX)
    target_compile_definitions(${name} PRIVATE SOARING_HAVE_MPI=1)
  endif()
endfunction()

file(GLOB soaring_example_mains CONFIGURE_DEPENDS
  "${CMAKE_CURRENT_SOURCE_DIR}/*/main.cpp"
  "${CMAKE_CURRENT_SOURCE_DIR}/*/CMakeLists.txt")
set(_soaring_example_dirs "")
foreach(_file IN LISTS soaring_example_mains)
  get_filename_component(_dir "${_file}" DIRECTORY)
  list(APPEND _soaring_example_dirs "${_dir}")
endforeach()
list(REMOVE_DUPLICATES _soaring_example_dirs)
list(SORT _soaring_example_dirs)

foreach(_dir IN LISTS _soaring_example_dirs)
  get_filename_component(_name "${_dir}" NAME)
  if(EXISTS "${_dir}/CMakeLists.txt")
    add_subdirectory("${_dir}")
  else()
    file(GLOB _sources CONFIGURE_DEPENDS "${_dir}/*.cpp")
    soaring_add_example(${_name} SOURCES ${_sources})
  endif()
endforeach()
