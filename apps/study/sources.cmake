# The sources of the study's library soaring_study, also compiled into the
# Python module (python/CMakeLists.txt) so that soaring.study.run is this
# library whether or not apps/ is built.
set(SOARING_STUDY_SOURCES
  src/catalogue.cpp src/catalogue_sailplane.cpp src/config.cpp src/files.cpp src/run.cpp src/summary.cpp src/tasks.cpp)
list(TRANSFORM SOARING_STUDY_SOURCES PREPEND "${CMAKE_CURRENT_LIST_DIR}/")
# The study program itself (soaring::study::cli, soaring/study/cli.hpp): it
# needs CLI11, and MPI in study_mpi, so it is compiled into each program and
# into the Python module rather than into soaring_study.
set(SOARING_STUDY_CLI_SOURCES "${CMAKE_CURRENT_LIST_DIR}/src/cli.cpp")
set(SOARING_STUDY_INCLUDE_DIR "${CMAKE_CURRENT_LIST_DIR}/include")
# The catalogue's three extension examples (docs/concepts.md#extending-the-catalogue:
# a kernel, a glider kind, a dynamics model, each one file that registers
# itself), compiled into study_extended and into the test-only Python module
# of python/tests/test_extending.py; not into the study program or the module.
set(SOARING_EXTENDING_SOURCES
  "${CMAKE_CURRENT_LIST_DIR}/../../examples/extending/von_karman.cpp"
  "${CMAKE_CURRENT_LIST_DIR}/../../examples/extending/persistence.cpp"
  "${CMAKE_CURRENT_LIST_DIR}/../../examples/extending/agile_glider.cpp")
