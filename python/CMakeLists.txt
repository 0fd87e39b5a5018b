# The Python module `soaring` (docs/python.md): a pybind11 extension
# soaring._soaring plus the pure-Python package files (soaring/__init__.py,
# soaring/env.py, ...).
#
# Build tree: <build>/python/soaring/ holds the extension and copies of the
# package files, so `PYTHONPATH=<build>/python python3 -c "import soaring"`
# works without installing (the tests do this).
#
# Install: `cmake --install <build>` puts the package into
# <prefix>/${SOARING_PYTHON_INSTALL_DIR}. The default is the interpreter's
# platlib relative to the prefix when the platlib lies under it (Debian's
# python3 with the default prefix /usr/local: lib/python3.11/dist-packages,
# which is on its sys.path), and lib/python3.X/site-packages (the
# posix_prefix scheme) otherwise; set SOARING_PYTHON_INSTALL_DIR to choose.
#
# Interpreter: Python3_EXECUTABLE if given; otherwise the first of the
# python3 on PATH and /usr/bin/python3 that can import numpy (a python3
# without NumPy earlier on PATH, e.g. a pyenv shim, is skipped).
#
# Flags: the module is compiled with soaring_dev_flags, i.e. with the same
# -march=native as the tests and the C++ oracle (python/tests/oracle.cpp), so
# that both paths give the same floating-point results.

if(NOT DEFINED Python3_EXECUTABLE)
  find_program(_soaring_path_python3 NAMES python3 NO_CACHE)
  foreach(_candidate IN ITEMS "${_soaring_path_python3}" /usr/bin/python3)
    if(_candidate AND EXISTS "${_candidate}")
      execute_process(COMMAND "${_candidate}" -c "import numpy"
        RESULT_VARIABLE _soaring_numpy_rc OUTPUT_QUIET ERROR_QUIET)
      if(_soaring_numpy_rc EQUAL 0)
        set(Python3_EXECUTABLE "${_candidate}" CACHE FILEPATH
          "Python interpreter the soaring module is built for")
        break()
      endif()
    endif()
  endforeach()
endif()

find_package(Python3 COMPONENTS Interpreter Development.Module)
if(NOT Python3_FOUND)
  message(WARNING "soaring: SOARING_BUILD_PYTHON=ON but no Python 3 interpreter with headers "
    "(Debian: python3-dev) was found; the Python module is not built")
  return()
endif()
execute_process(COMMAND "${Python3_EXECUTABLE}" -c "import numpy; print(numpy.__version__)"
  RESULT_VARIABLE _soaring_numpy_rc OUTPUT_VARIABLE _soaring_numpy_version
  OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT _soaring_numpy_rc EQUAL 0)
  message(WARNING "soaring: ${Python3_EXECUTABLE} cannot import numpy (Debian: python3-numpy); "
    "the Python module is not built")
  return()
endif()
find_package(pybind11 2.6 CONFIG)
if(NOT pybind11_FOUND)
  message(WARNING "soaring: SOARING_BUILD_PYTHON=ON but pybind11 was not found "
    "(Debian: pybind11-dev); the Python module is not built")
  return()
endif()
find_package(CLI11 CONFIG)
if(NOT CLI11_FOUND)
  message(WARNING "soaring: SOARING_BUILD_PYTHON=ON but CLI11 was not found (Debian: "
    "libcli11-dev; soaring.study.run is the study program); the Python module is not built")
  return()
endif()
set(SOARING_HAVE_PYTHON ON PARENT_SCOPE)
message(STATUS "soaring: Python module for ${Python3_EXECUTABLE} (${Python3_VERSION}, "
  "NumPy ${_soaring_numpy_version}, pybind11 ${pybind11_VERSION})")

set(SOARING_PYTHON_PACKAGE_DIR "${CMAKE_CURRENT_BINARY_DIR}/soaring")

# The module's objects, compiled once: the bindings and the study's library
# (soaring.study.run is the study program's own code; position-independent
# here, so not the static library of the programs). They make the module
# soaring._soaring and, for the tests, a second module with the catalogue's
# extension examples (soaring_python_extending, below).
# -fno-semantic-interposition keeps GCC's inlining, and so the floating-point
# results, those of the programs.
include("${PROJECT_SOURCE_DIR}/apps/study/sources.cmake")
add_library(soaring_python_objects OBJECT
  src/module.cpp
  src/helpers.cpp
  src/wind.cpp
  src/kernels.cpp
  src/dynamics.cpp
  src/flight.cpp
  src/env.cpp
  src/study.cpp
  ${SOARING_STUDY_SOURCES} ${SOARING_STUDY_CLI_SOURCES})
target_include_directories(soaring_python_objects PRIVATE "${SOARING_STUDY_INCLUDE_DIR}")
# The interpreter named when NumPy cannot be imported (module.cpp).
target_compile_definitions(soaring_python_objects PRIVATE
  "SOARING_PYTHON_BUILT_FOR=\"${Python3_EXECUTABLE} (Python ${Python3_VERSION}, NumPy ${_soaring_numpy_version})\"")
target_link_libraries(soaring_python_objects PRIVATE pybind11::module soaring::soaring CLI11::CLI11
  soaring_dev_flags)
target_compile_options(soaring_python_objects PRIVATE
  $<$<CXX_COMPILER_ID:GNU,Clang>:-fno-semantic-interposition>)
# The library's thread-local scratch of the mode sum (FourierWind, 176 bytes)
# through the general-dynamic TLS model of shared objects (__tls_get_addr)
# made velocities() ~8% slower than in an executable; the initial-exec model
# is what executables use, and glibc's static TLS surplus for dlopen'ed
# objects (512 bytes by default) holds it.
target_compile_options(soaring_python_objects PRIVATE
  $<$<CXX_COMPILER_ID:GNU,Clang,AppleClang>:-ftls-model=initial-exec>)
set_target_properties(soaring_python_objects PROPERTIES
  POSITION_INDEPENDENT_CODE ON
  CXX_VISIBILITY_PRESET hidden)

# A module soaring._soaring in `dir` from the objects and `extra` sources
# (registrations of the catalogue). NO_EXTRAS: no link-time optimisation and
# no stripping, so the module's code is compiled exactly as the C++ programs
# it is compared with.
function(soaring_python_module target dir)
  pybind11_add_module(${target} MODULE NO_EXTRAS $<TARGET_OBJECTS:soaring_python_objects> ${ARGN})
  target_include_directories(${target} PRIVATE "${SOARING_STUDY_INCLUDE_DIR}")
  target_link_libraries(${target} PRIVATE soaring::soaring CLI11::CLI11 soaring_dev_flags)
  target_compile_options(${target} PRIVATE
    $<$<CXX_COMPILER_ID:GNU,Clang>:-fno-semantic-interposition>
    $<$<CXX_COMPILER_ID:GNU,Clang,AppleClang>:-ftls-model=initial-exec>)
  set_target_properties(${target} PROPERTIES
    OUTPUT_NAME _soaring
    LIBRARY_OUTPUT_DIRECTORY "${dir}"
    CXX_VISIBILITY_PRESET hidden)
endfunction()
soaring_python_module(soaring_python "${SOARING_PYTHON_PACKAGE_DIR}")

# The pure-Python files, copied next to an extension at build time:
# soaring_python_files(<target> <dir>) for the module `target` in `dir`.
set(_soaring_python_files __init__.py env.py spaces.py study.py)
function(soaring_python_files target dir)
  set(_copies "")
  foreach(_f IN LISTS _soaring_python_files)
    add_custom_command(
      OUTPUT "${dir}/${_f}"
      COMMAND "${CMAKE_COMMAND}" -E copy_if_different
        "${CMAKE_CURRENT_SOURCE_DIR}/soaring/${_f}" "${dir}/${_f}"
      DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/soaring/${_f}"
      COMMENT "soaring: python/soaring/${_f}"
      VERBATIM)
    list(APPEND _copies "${dir}/${_f}")
  endforeach()
  add_custom_target(${target}_files ALL DEPENDS ${_copies})
  add_dependencies(${target} ${target}_files)
endfunction()
soaring_python_files(soaring_python "${SOARING_PYTHON_PACKAGE_DIR}")

# ---------------------------------------------------------------------------
# Install into site-packages (see the top of this file).
# ---------------------------------------------------------------------------
if(NOT DEFINED SOARING_PYTHON_INSTALL_DIR)
  execute_process(
    COMMAND "${Python3_EXECUTABLE}" -c
      "import sysconfig; print(sysconfig.get_path('platlib'))"
    OUTPUT_VARIABLE _soaring_platlib OUTPUT_STRIP_TRAILING_WHITESPACE)
  file(RELATIVE_PATH _soaring_rel "${CMAKE_INSTALL_PREFIX}" "${_soaring_platlib}")
  if(_soaring_platlib AND NOT _soaring_rel MATCHES "^\\.\\.")
    set(_soaring_default "${_soaring_rel}")
  else()
    set(_soaring_default
      "lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/site-packages")
  endif()
  set(SOARING_PYTHON_INSTALL_DIR "${_soaring_default}" CACHE STRING
    "Install directory of the Python package soaring, relative to the prefix")
endif()
if(SOARING_INSTALL)
  install(TARGETS soaring_python
    LIBRARY DESTINATION "${SOARING_PYTHON_INSTALL_DIR}/soaring" COMPONENT python)
  list(TRANSFORM _soaring_python_files PREPEND "${CMAKE_CURRENT_SOURCE_DIR}/soaring/"
    OUTPUT_VARIABLE _soaring_python_sources)
  install(FILES ${_soaring_python_sources}
    DESTINATION "${SOARING_PYTHON_INSTALL_DIR}/soaring" COMPONENT python)
endif()

# ---------------------------------------------------------------------------
# Tests: one ctest per python/tests/test_*.py (pytest, label "python"), with
# the build tree's package on PYTHONPATH, the C++ oracle's path in
# SOARING_PY_ORACLE and one OpenMP thread (the results do not depend on it;
# test_wind.py runs the oracle on two).
# ---------------------------------------------------------------------------
if(SOARING_BUILD_TESTS)
  # The oracle flies the study's gliders through the catalogue, the study's
  # library compiled in (as the module has it).
  add_executable(soaring_py_oracle tests/oracle.cpp)
  if(TARGET soaring_study)
    target_link_libraries(soaring_py_oracle PRIVATE soaring_study)
  else()
    target_sources(soaring_py_oracle PRIVATE ${SOARING_STUDY_SOURCES})
    target_include_directories(soaring_py_oracle PRIVATE "${SOARING_STUDY_INCLUDE_DIR}")
  endif()
  target_link_libraries(soaring_py_oracle PRIVATE soaring::soaring soaring_dev_flags)

  # A second package, <build>/python/extending/soaring, whose module also
  # holds the catalogue's three extension examples (test-only registrations:
  # python/tests/test_extending.py flies them from Python).
  set(_soaring_extending_dir "${CMAKE_CURRENT_BINARY_DIR}/extending/soaring")
  soaring_python_module(soaring_python_extending "${_soaring_extending_dir}"
    ${SOARING_EXTENDING_SOURCES})
  soaring_python_files(soaring_python_extending "${_soaring_extending_dir}")

  execute_process(COMMAND "${Python3_EXECUTABLE}" -c "import pytest"
    RESULT_VARIABLE _soaring_pytest_rc OUTPUT_QUIET ERROR_QUIET)
  if(NOT _soaring_pytest_rc EQUAL 0)
    message(WARNING "soaring: ${Python3_EXECUTABLE} cannot import pytest (Debian: "
      "python3-pytest); the Python tests are not registered")
  else()
    set(_soaring_install_env "")
    if(SOARING_INSTALL)  # test_install.py installs the component python
      set(_soaring_install_env "SOARING_BUILD_DIR=${PROJECT_BINARY_DIR};SOARING_PYTHON_INSTALL_DIR=${SOARING_PYTHON_INSTALL_DIR};SOARING_CMAKE=${CMAKE_COMMAND};")
    endif()
    set(_soaring_study_program "")
    if(TARGET study)  # the C++ program soaring.study.run is compared with
      set(_soaring_study_program "SOARING_STUDY_PROGRAM=$<TARGET_FILE:study>;")
    endif()
    file(GLOB _soaring_py_tests CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/tests/test_*.py")
    foreach(_test IN LISTS _soaring_py_tests)
      get_filename_component(_name "${_test}" NAME_WE)
      add_test(NAME python.${_name}
        COMMAND "${Python3_EXECUTABLE}" -m pytest -q -p no:cacheprovider "${_test}"
        WORKING_DIRECTORY "${CMAKE_CURRENT_BINARY_DIR}")
      set_tests_properties(python.${_name} PROPERTIES
        LABELS python
        TIMEOUT 300
        ENVIRONMENT
          "PYTHONPATH=${CMAKE_CURRENT_BINARY_DIR};SOARING_PY_EXTENDING=${CMAKE_CURRENT_BINARY_DIR}/extending;SOARING_PY_ORACLE=$<TARGET_FILE:soaring_py_oracle>;SOARING_SOURCE_DIR=${PROJECT_SOURCE_DIR};${_soaring_install_env}${_soaring_study_program}PYTHONDONTWRITEBYTECODE=1;OMP_NUM_THREADS=1;MPLBACKEND=Agg")
    endforeach()
  endif()
endif()
