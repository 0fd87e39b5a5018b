# The sources of the study's library soaring_study, also compiled into the
# Python module (python/CMakeLists.txt) so that soaring.study.run is this
# library whether or not apps/ is built.
set(SOARING_STUDY_SOURCES
  src/config.cpp src/files.cpp src/kinds.cpp src/run.cpp src/summary.cpp src/tasks.cpp)
list(TRANSFORM SOARING_STUDY_SOURCES PREPEND "${CMAKE_CURRENT_LIST_DIR}/")
set(SOARING_STUDY_INCLUDE_DIR "${CMAKE_CURRENT_LIST_DIR}/include")
