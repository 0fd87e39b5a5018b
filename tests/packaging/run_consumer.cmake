# Packaging test driver, run as
#   cmake -DMODE=find_package|add_subdirectory -DSOARING_SOURCE_DIR=... \
#         -DCONSUMER_SOURCE_DIR=... -DWORK_DIR=... [-DGENERATOR=...] \
#         [-DCXX_COMPILER=...] [-DMAKE_PROGRAM=...] [-DEXTRA_PREFIX_PATH=a|b] \
#         -P run_consumer.cmake
#
# find_package:     configure soaring (tests, examples, benchmarks, the study
#                   application and the Python module OFF: the header library
#                   alone, which is what is installed), install
#                   it into WORK_DIR/prefix, then configure, build and run the
#                   consumer with CMAKE_PREFIX_PATH=WORK_DIR/prefix. Also checks
#                   that the exported target carries no warning/-march flags
#                   and that the LICENSE is installed (share/doc/soaring).
# add_subdirectory: configure, build and run the consumer with soaring added
#                   via add_subdirectory() of the source tree.
# Any failing step (nonzero exit) fails the test.

cmake_minimum_required(VERSION 3.25)

foreach(_var IN ITEMS MODE SOARING_SOURCE_DIR CONSUMER_SOURCE_DIR WORK_DIR)
  if(NOT DEFINED ${_var} OR "${${_var}}" STREQUAL "")
    message(FATAL_ERROR "run_consumer.cmake: -D${_var}=... is required")
  endif()
endforeach()

set(_gen_args "")
if(GENERATOR)
  list(APPEND _gen_args -G "${GENERATOR}")
endif()
if(CXX_COMPILER)
  list(APPEND _gen_args "-DCMAKE_CXX_COMPILER=${CXX_COMPILER}")
endif()
if(MAKE_PROGRAM)
  list(APPEND _gen_args "-DCMAKE_MAKE_PROGRAM=${MAKE_PROGRAM}")
endif()

set(_prefix_path "")
if(EXTRA_PREFIX_PATH)
  string(REPLACE "|" ";" _prefix_path "${EXTRA_PREFIX_PATH}")
endif()

# run(<step name> <command...>): echo, execute, fail on nonzero exit.
function(run step)
  string(JOIN " " _pretty ${ARGN})
  message(STATUS "[${MODE}] ${step}: ${_pretty}")
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE _rc)
  if(NOT _rc EQUAL 0)
    message(FATAL_ERROR "[${MODE}] ${step} failed (exit ${_rc})")
  endif()
endfunction()

file(REMOVE_RECURSE "${WORK_DIR}")
file(MAKE_DIRECTORY "${WORK_DIR}")

set(_consumer_build "${WORK_DIR}/consumer-build")

if(MODE STREQUAL "find_package")
  set(_soaring_build "${WORK_DIR}/soaring-build")
  set(_prefix "${WORK_DIR}/prefix")

  run("configure soaring" "${CMAKE_COMMAND}" ${_gen_args}
    -S "${SOARING_SOURCE_DIR}" -B "${_soaring_build}"
    -DCMAKE_BUILD_TYPE=Release
    "-DCMAKE_PREFIX_PATH=${_prefix_path}"
    -DSOARING_BUILD_TESTS=OFF
    -DSOARING_BUILD_EXAMPLES=OFF
    -DSOARING_BUILD_BENCHMARKS=OFF
    -DSOARING_BUILD_APPS=OFF
    -DSOARING_BUILD_PYTHON=OFF
    -DSOARING_INSTALL=ON)
  run("build soaring" "${CMAKE_COMMAND}" --build "${_soaring_build}" --config Release --parallel 2)
  run("install soaring" "${CMAKE_COMMAND}" --install "${_soaring_build}" --config Release --prefix "${_prefix}")

  # The exported target must not impose our development flags on consumers.
  file(GLOB_RECURSE _targets_files "${_prefix}/*/soaringTargets.cmake")
  if(NOT _targets_files)
    message(FATAL_ERROR "[${MODE}] no soaringTargets.cmake under ${_prefix}")
  endif()
  foreach(_f IN LISTS _targets_files)
    file(READ "${_f}" _content)
    foreach(_flag IN ITEMS -Werror -Wall -Wextra -Wpedantic -march soaring_dev_flags)
      string(FIND "${_content}" "${_flag}" _pos)
      if(NOT _pos EQUAL -1)
        message(FATAL_ERROR "[${MODE}] ${_f} exports '${_flag}': dev flags leak to consumers")
      endif()
    endforeach()
  endforeach()
  message(STATUS "[${MODE}] exported target is free of dev flags: ${_targets_files}")
  if(NOT EXISTS "${_prefix}/share/doc/soaring/LICENSE")
    message(FATAL_ERROR "[${MODE}] the licence is not installed: no ${_prefix}/share/doc/soaring/LICENSE")
  endif()

  list(PREPEND _prefix_path "${_prefix}")
  run("configure consumer" "${CMAKE_COMMAND}" ${_gen_args}
    -S "${CONSUMER_SOURCE_DIR}" -B "${_consumer_build}"
    -DCMAKE_BUILD_TYPE=Release
    -DSOARING_CONSUMER_MODE=find_package
    "-DCMAKE_PREFIX_PATH=${_prefix_path}")
elseif(MODE STREQUAL "add_subdirectory")
  run("configure consumer" "${CMAKE_COMMAND}" ${_gen_args}
    -S "${CONSUMER_SOURCE_DIR}" -B "${_consumer_build}"
    -DCMAKE_BUILD_TYPE=Release
    -DSOARING_CONSUMER_MODE=subdir
    "-DSOARING_SOURCE_DIR=${SOARING_SOURCE_DIR}"
    "-DCMAKE_PREFIX_PATH=${_prefix_path}")
else()
  message(FATAL_ERROR "run_consumer.cmake: MODE must be find_package or add_subdirectory, not '${MODE}'")
endif()

run("build consumer" "${CMAKE_COMMAND}" --build "${_consumer_build}" --config Release --parallel 2)

# Single-config generators put the binary at the top; multi-config ones in <Config>/.
set(_exe "${_consumer_build}/soaring_consumer")
if(NOT EXISTS "${_exe}" AND EXISTS "${_consumer_build}/Release/soaring_consumer")
  set(_exe "${_consumer_build}/Release/soaring_consumer")
endif()
run("run consumer" "${_exe}")
message(STATUS "[${MODE}] OK")
