# soaring_tests: one doctest executable built from every tests/test_*.cpp
# (globbed, so a new test_<area>.cpp is picked up on the next build) plus
# main.cpp, which holds the doctest main. Each TEST_CASE becomes one ctest test
# through doctest_discover_tests. The packaging tests below carry the label
# "packaging".

find_package(doctest REQUIRED)   # its config also puts doctest.cmake on CMAKE_MODULE_PATH
include(doctest)
# doctest 2.4.9's discovery script breaks on test names containing '[', ']'
# or ';'; use our robust drop-in (same interface) instead.
set(_DOCTEST_DISCOVER_TESTS_SCRIPT "${PROJECT_SOURCE_DIR}/cmake/soaringDoctestAddTests.cmake")

file(GLOB soaring_test_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp")

# The doctest main (its implementation, ~15 s to compile) is compiled once and
# linked into every doctest executable: soaring_tests, soaring_long_tests and
# apps/study's soaring_study_tests.
add_library(soaring_doctest_main OBJECT main.cpp)
target_link_libraries(soaring_doctest_main PUBLIC doctest::doctest PRIVATE soaring_dev_flags)
target_compile_features(soaring_doctest_main PRIVATE cxx_std_20)

add_executable(soaring_tests ${soaring_test_sources})
# Unity build: the test files are compiled in batches of 5 per translation
# unit, so soaring.hpp, Eigen and Boost are parsed, and the shared templates
# instantiated, once per batch instead of once per file (CI time). Test files
# must therefore not define clashing names in their anonymous namespaces:
# shared helpers go in support.hpp. SOARING_UNITY_TESTS=OFF compiles one
# file per unit (faster rebuilds while editing a single test file).
option(SOARING_UNITY_TESTS "Compile tests/test_*.cpp as a unity build (batches of 5)" ON)
if(SOARING_UNITY_TESTS)
  set_target_properties(soaring_tests PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 5)
endif()
target_link_libraries(soaring_tests PRIVATE soaring_doctest_main soaring::soaring doctest::doctest
  soaring_dev_flags)

doctest_discover_tests(soaring_tests
  WORKING_DIRECTORY "${CMAKE_CURRENT_BINARY_DIR}"
  PROPERTIES LABELS unit)

# Long tests (label "long"): their own executable, run by
# `ctest --test-dir <build> -L long`; the presets' test runs exclude them.
# SOARING_BUILD_LONG_TESTS=OFF skips building them (the asan preset).
option(SOARING_BUILD_LONG_TESTS "Build the long tests (label long)" ON)
if(SOARING_BUILD_LONG_TESTS)
  add_executable(soaring_long_tests long/woodbury_slides.cpp)
  target_link_libraries(soaring_long_tests PRIVATE soaring_doctest_main soaring::soaring
    doctest::doctest soaring_dev_flags)
  doctest_discover_tests(soaring_long_tests
    WORKING_DIRECTORY "${CMAKE_CURRENT_BINARY_DIR}"
    TEST_PREFIX "long."
    PROPERTIES LABELS long TIMEOUT 1800)
endif()

# ---------------------------------------------------------------------------
# Packaging tests: a tiny consumer project built against (1) an installed
# soaring found with find_package(soaring CONFIG) and (2) the source tree via
# add_subdirectory. Each configures and builds other CMake projects, so they
# run one at a time (RUN_SERIAL).
# ---------------------------------------------------------------------------
set(_soaring_pkg_common_args
  "-DSOARING_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
  "-DCONSUMER_SOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/packaging/consumer"
  "-DGENERATOR=${CMAKE_GENERATOR}"
  "-DCXX_COMPILER=${CMAKE_CXX_COMPILER}")
if(CMAKE_MAKE_PROGRAM)
  list(APPEND _soaring_pkg_common_args "-DMAKE_PROGRAM=${CMAKE_MAKE_PROGRAM}")
endif()
if(CMAKE_PREFIX_PATH)
  # ';' would split the add_test() argument: pass the list '|'-separated.
  string(REPLACE ";" "|" _soaring_pkg_prefix_path "${CMAKE_PREFIX_PATH}")
  list(APPEND _soaring_pkg_common_args "-DEXTRA_PREFIX_PATH=${_soaring_pkg_prefix_path}")
endif()

foreach(_mode IN ITEMS find_package add_subdirectory)
  add_test(NAME packaging.${_mode}
    COMMAND "${CMAKE_COMMAND}"
      ${_soaring_pkg_common_args}
      "-DMODE=${_mode}"
      "-DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/packaging/${_mode}"
      -P "${CMAKE_CURRENT_SOURCE_DIR}/packaging/run_consumer.cmake")
  set_tests_properties(packaging.${_mode} PROPERTIES
    LABELS packaging
    TIMEOUT 300
    RUN_SERIAL TRUE)
endforeach()

# ---------------------------------------------------------------------------
# Self-containedness of the sources and docs: no citation of documents that
# are not in the repository, and every relative Markdown link resolves
# (tests/check_docs.cmake).
# ---------------------------------------------------------------------------
add_test(NAME docs.self_contained
  COMMAND "${CMAKE_COMMAND}" "-DSOURCE_DIR=${PROJECT_SOURCE_DIR}"
    -P "${CMAKE_CURRENT_SOURCE_DIR}/check_docs.cmake")
set_tests_properties(docs.self_contained PROPERTIES LABELS docs)
# The source files the docs show whole (the catalogue's extension examples of
# docs/concepts.md) are those files, within the line counts stated.
add_test(NAME docs.extending_examples
  COMMAND "${CMAKE_COMMAND}" "-DSOURCE_DIR=${PROJECT_SOURCE_DIR}"
    -P "${CMAKE_CURRENT_SOURCE_DIR}/check_examples.cmake")
set_tests_properties(docs.extending_examples PROPERTIES LABELS docs)

# ---------------------------------------------------------------------------
# The C++ code blocks of README.md and docs/*.md compile
# (tests/doc_snippets.cmake; the convention is in docs/contributing.md).
# The generator writes the translation units at build time, from the
# Markdown files as they are; the test docs.cpp_snippets builds the target
# soaring_doc_snippets (not part of `all`), so a block that no longer
# compiles fails that test with the compiler's message naming the Markdown
# file and line. Compiled without optimisation (nothing runs) and without
# the unused-variable warnings (a block shows values it does not use).
# ---------------------------------------------------------------------------
set(SOARING_DOC_PROGRAMS 8 CACHE STRING
  "Translation units for the whole-program code blocks of the docs (tests/doc_snippets.cmake)")
mark_as_advanced(SOARING_DOC_PROGRAMS)
file(GLOB _soaring_doc_markdown CONFIGURE_DEPENDS "${PROJECT_SOURCE_DIR}/docs/*.md")
list(APPEND _soaring_doc_markdown "${PROJECT_SOURCE_DIR}/README.md")
set(_soaring_doc_dir "${CMAKE_CURRENT_BINARY_DIR}/doc_snippets")
set(_soaring_doc_sources "${_soaring_doc_dir}/fragments.cpp")
foreach(_k RANGE 1 ${SOARING_DOC_PROGRAMS})
  list(APPEND _soaring_doc_sources "${_soaring_doc_dir}/program_${_k}.cpp")
endforeach()
# The study's headers (docs/reproducing.md adds a glider kind) are compiled
# against without building its library; cli.hpp needs CLI11.
include("${PROJECT_SOURCE_DIR}/apps/study/sources.cmake")
find_package(CLI11 CONFIG QUIET)
if(CLI11_FOUND)
  set(_soaring_doc_study ON)
else()
  set(_soaring_doc_study OFF)
endif()
add_custom_command(
  OUTPUT ${_soaring_doc_sources}
  COMMAND "${CMAKE_COMMAND}" -E make_directory "${_soaring_doc_dir}"
  COMMAND "${CMAKE_COMMAND}" "-DSOURCE_DIR=${PROJECT_SOURCE_DIR}" "-DOUTPUT_DIR=${_soaring_doc_dir}"
    "-DPROGRAMS=${SOARING_DOC_PROGRAMS}" "-DSTUDY=${_soaring_doc_study}"
    -P "${CMAKE_CURRENT_SOURCE_DIR}/doc_snippets.cmake"
  DEPENDS ${_soaring_doc_markdown} "${CMAKE_CURRENT_SOURCE_DIR}/doc_snippets.cmake"
    "${CMAKE_CURRENT_SOURCE_DIR}/markdown.cmake"
  COMMENT "soaring: the C++ code blocks of README.md and docs/*.md"
  VERBATIM)
add_library(soaring_doc_snippets OBJECT EXCLUDE_FROM_ALL ${_soaring_doc_sources})
target_include_directories(soaring_doc_snippets PRIVATE "${SOARING_STUDY_INCLUDE_DIR}")
target_link_libraries(soaring_doc_snippets PRIVATE soaring::soaring soaring_dev_flags
  $<$<BOOL:${CLI11_FOUND}>:CLI11::CLI11>)
target_compile_options(soaring_doc_snippets PRIVATE
  $<$<CXX_COMPILER_ID:GNU,Clang,AppleClang>:-O0 -g0 -Wno-unused-variable -Wno-unused-but-set-variable>)
add_test(NAME docs.cpp_snippets
  COMMAND "${CMAKE_COMMAND}" --build "${PROJECT_BINARY_DIR}" --target soaring_doc_snippets)
set_tests_properties(docs.cpp_snippets PROPERTIES LABELS docs TIMEOUT 600)
