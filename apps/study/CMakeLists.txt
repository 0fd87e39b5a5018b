# The study application (docs/reproducing.md): not part of the header-only
# core. What it builds:
#   soaring_study (soaring::study)  the study's compiled library: configuration,
#                    glider kinds, tasks, task files and resume, summary and
#                    tables (include/soaring/study/, src/ but src/cli.cpp);
#   soaring_study_tests             its doctest suite (with SOARING_BUILD_TESTS);
#   soaring_study_cli  the program, soaring::study::cli (src/cli.cpp: the keys,
#                    the config file, --status, --dry-run, the run), for the
#                    programs without MPI;
#   study            the driver: one process, OpenMP over the gliders of a task;
#   study_mpi        the same under MPI (tasks spread over the ranks with
#                    dynamic load balancing), when MPI is found;
#   study_custom_kind  the driver with one more glider kind registered
#                    (custom_kind.cpp, docs/reproducing.md#adding-a-glider-kind);
#   study_extended   the driver with the catalogue's three extension examples
#                    (examples/extending/, docs/concepts.md#extending-the-catalogue);
# the programs with SOARING_BUILD_EXAMPLES (they need CLI11), and their
# program-level tests (label "study") with SOARING_BUILD_TESTS as well.

include("${CMAKE_CURRENT_SOURCE_DIR}/sources.cmake")
add_library(soaring_study STATIC ${SOARING_STUDY_SOURCES})
add_library(soaring::study ALIAS soaring_study)
target_include_directories(soaring_study PUBLIC "${SOARING_STUDY_INCLUDE_DIR}")
target_link_libraries(soaring_study PUBLIC soaring::soaring PRIVATE soaring_dev_flags)

if(SOARING_BUILD_TESTS)
  find_package(doctest REQUIRED)
  include(doctest)
  set(_DOCTEST_DISCOVER_TESTS_SCRIPT "${PROJECT_SOURCE_DIR}/cmake/soaringDoctestAddTests.cmake")
  add_executable(soaring_study_tests tests/test_study.cpp tests/test_catalogue.cpp)
  target_include_directories(soaring_study_tests PRIVATE "${PROJECT_SOURCE_DIR}/tests")
  # soaring_doctest_main: the doctest main of tests/CMakeLists.txt, compiled once.
  target_link_libraries(soaring_study_tests PRIVATE soaring_doctest_main soaring::study
    doctest::doctest soaring_dev_flags)
  doctest_discover_tests(soaring_study_tests
    WORKING_DIRECTORY "${CMAKE_CURRENT_BINARY_DIR}"
    PROPERTIES LABELS unit)
endif()

if(NOT SOARING_BUILD_EXAMPLES)
  return()
endif()

find_package(CLI11 CONFIG REQUIRED)
# soaring::study::cli (src/cli.cpp) for one process, shared by the programs
# without MPI; a program with MPI compiles it again with SOARING_HAVE_MPI.
add_library(soaring_study_cli STATIC ${SOARING_STUDY_CLI_SOURCES})
target_link_libraries(soaring_study_cli PUBLIC soaring::study PRIVATE CLI11::CLI11 soaring_dev_flags)
function(soaring_add_study_program name)
  cmake_parse_arguments(PARSE_ARGV 1 arg "MPI" "" "SOURCES")
  if(arg_MPI)
    find_package(MPI COMPONENTS CXX)
    if(NOT MPI_CXX_FOUND)
      message(STATUS "soaring: MPI not found, '${name}' not built")
      return()
    endif()
  endif()
  add_executable(${name} ${arg_SOURCES})
  target_link_libraries(${name} PRIVATE soaring_dev_flags)
  if(arg_MPI)
    target_sources(${name} PRIVATE ${SOARING_STUDY_CLI_SOURCES})
    target_link_libraries(${name} PRIVATE soaring::study CLI11::CLI11 MPI::MPI_CXX)
    target_compile_definitions(${name} PRIVATE SOARING_HAVE_MPI=1)
  else()
    target_link_libraries(${name} PRIVATE soaring_study_cli)
  endif()
endfunction()
soaring_add_study_program(study SOURCES main.cpp)
soaring_add_study_program(study_mpi SOURCES main.cpp MPI)
soaring_add_study_program(study_custom_kind SOURCES custom_kind.cpp)
# The driver with the catalogue extended by the three examples of
# docs/concepts.md#extending-the-catalogue (SOARING_EXTENDING_SOURCES).
soaring_add_study_program(study_extended SOURCES main.cpp ${SOARING_EXTENDING_SOURCES})

if(NOT SOARING_BUILD_TESTS)
  return()
endif()

# The command line read and checked without a run (read_command_line), and
# the fuzz targets' seeds replayed (tests/fuzz/replay.cpp; libFuzzer runs
# them in .ci/run): a broken invariant on a seed fails here too.
add_executable(soaring_study_cli_tests tests/test_cli.cpp)
target_include_directories(soaring_study_cli_tests PRIVATE "${PROJECT_SOURCE_DIR}/tests")
target_link_libraries(soaring_study_cli_tests PRIVATE soaring_doctest_main soaring_study_cli
  doctest::doctest soaring_dev_flags)
doctest_discover_tests(soaring_study_cli_tests
  WORKING_DIRECTORY "${CMAKE_CURRENT_BINARY_DIR}"
  PROPERTIES LABELS study)
add_executable(soaring_fuzz_replay_cli "${PROJECT_SOURCE_DIR}/tests/fuzz/cli_fuzz.cpp"
  "${PROJECT_SOURCE_DIR}/tests/fuzz/replay.cpp")
target_link_libraries(soaring_fuzz_replay_cli PRIVATE soaring_study_cli soaring_dev_flags)
add_executable(soaring_fuzz_replay_config "${PROJECT_SOURCE_DIR}/tests/fuzz/config_fuzz.cpp"
  "${PROJECT_SOURCE_DIR}/tests/fuzz/replay.cpp")
target_link_libraries(soaring_fuzz_replay_config PRIVATE soaring::study soaring_dev_flags)
add_test(NAME fuzz.cli_seeds COMMAND soaring_fuzz_replay_cli "${PROJECT_SOURCE_DIR}/tests/fuzz/seeds-cli"
  WORKING_DIRECTORY "${PROJECT_SOURCE_DIR}")
add_test(NAME fuzz.config_seeds COMMAND soaring_fuzz_replay_config "${PROJECT_SOURCE_DIR}/tests/fuzz/seeds")
set_tests_properties(fuzz.cli_seeds fuzz.config_seeds PROPERTIES LABELS study)

# ---------------------------------------------------------------------------
# Program-level tests (label "study"), driven by study_test.cmake. A tiny
# sweep: N = 8, 2 tau_c x (random, partial x 2 memories, full) x 2 fields =
# 16 tasks of 2 gliders, 12 s of flight with the fit window 4-12 s, 50
# playouts of depth 4: a few seconds per run.
# ---------------------------------------------------------------------------
set(_study_tiny
  --n 8 --gliders 2 --fields 2 --duration 12 --t0 4 --t1 12 --playouts 50 --depth 4
  --tau-c 16,inf --memory 2,5 --kinds random,partial,full --seed 3 --threads 1)
# ';' would split the add_test() argument: pass the lists '|'-separated.
string(REPLACE ";" "|" _study_tiny_arg "${_study_tiny}")
set(_study_script "${CMAKE_CURRENT_SOURCE_DIR}/study_test.cmake")
set(_study_work "${CMAKE_CURRENT_BINARY_DIR}/test_runs")

# (a) A sweep run once vs. the same sweep stopped after 2 tasks and resumed:
# identical summary, gliders and tables bytes; each task run exactly once.
add_test(NAME study.resume
  COMMAND "${CMAKE_COMMAND}" -DMODE=resume "-DSTUDY=$<TARGET_FILE:study>"
    "-DARGS=${_study_tiny_arg}" "-DWORK_DIR=${_study_work}/resume" -P "${_study_script}")
set_tests_properties(study.resume PROPERTIES LABELS study TIMEOUT 300)

# (a') The same with sailplanes (--dynamics sailplane): the dynamics keys are
# recorded in config.toml and a stopped sailplane sweep resumes identically.
string(REPLACE ";" "|" _study_sail_arg "${_study_tiny};--dynamics;sailplane")
add_test(NAME study.resume_sailplane
  COMMAND "${CMAKE_COMMAND}" -DMODE=resume "-DSTUDY=$<TARGET_FILE:study>"
    "-DARGS=${_study_sail_arg}" "-DWORK_DIR=${_study_work}/resume_sailplane"
    -DEXPECT_CONFIG=dynamics=sailplane -P "${_study_script}")
set_tests_properties(study.resume_sailplane PROPERTIES LABELS study TIMEOUT 300)

# (a1) The planner's options (the move taken, subtree reuse): recorded in
# config.toml, and a stopped sweep resumes identically.
string(REPLACE ";" "|" _study_planner_arg "${_study_tiny};--choice;most-visited;--reuse-subtree;true")
add_test(NAME study.resume_planner_options
  COMMAND "${CMAKE_COMMAND}" -DMODE=resume "-DSTUDY=$<TARGET_FILE:study>"
    "-DARGS=${_study_planner_arg}" "-DWORK_DIR=${_study_work}/resume_planner"
    -DEXPECT_CONFIG=choice=most-visited -P "${_study_script}")
set_tests_properties(study.resume_planner_options PROPERTIES LABELS study TIMEOUT 300)

# (a1') The tree policy: written to config.toml and read back from it by a
# fresh clone's --config config.toml --resume (the clone mode below), which
# refuses a configuration whose keys differ and must give the uninterrupted
# run's files.
string(REPLACE ";" "|" _study_policy_arg
  "${_study_tiny};--series;false;--tree-policy;proportional-flt-min")
add_test(NAME study.resume_tree_policy
  COMMAND "${CMAKE_COMMAND}" -DMODE=clone "-DSTUDY=$<TARGET_FILE:study>"
    "-DARGS=${_study_policy_arg}" "-DWORK_DIR=${_study_work}/resume_tree_policy"
    -DEXPECT_CONFIG=tree-policy=proportional-flt-min -P "${_study_script}")
set_tests_properties(study.resume_tree_policy PROPERTIES LABELS study TIMEOUT 300)

# (a2) A kind registered by a program of its own (custom_kind.cpp): the same
# sweep with the kind partial-se beside the built-in kinds runs, stops and
# resumes identically (its tasks, tau16_partial-se_tm2_f0 ..., run once each).
string(REPLACE ";" "|" _study_custom_arg
  "--n;8;--gliders;2;--fields;2;--duration;12;--t0;4;--t1;12;--playouts;50;--depth;4;--tau-c;16;--memory;2,5;--kinds;random,partial-se,full;--seed;3;--threads;1")
add_test(NAME study.custom_kind
  COMMAND "${CMAKE_COMMAND}" -DMODE=resume "-DSTUDY=$<TARGET_FILE:study_custom_kind>"
    "-DARGS=${_study_custom_arg}" "-DWORK_DIR=${_study_work}/custom_kind" -P "${_study_script}")
set_tests_properties(study.custom_kind PROPERTIES LABELS study TIMEOUT 300)

# (a2') The catalogue's extension examples (examples/extending/), test-only
# registrations of the program study_extended: a dynamics model and a
# kernel, recorded in config.toml and read back from it by a fresh clone's
# resume (the uninterrupted run's files); and a glider kind beside the
# built-in ones, stopped and resumed.
string(REPLACE ";" "|" _study_ext_arg
  "${_study_tiny};--series;false;--dynamics;agile-glider;--kernel;von-karman")
add_test(NAME study.extended_model_kernel
  COMMAND "${CMAKE_COMMAND}" -DMODE=clone "-DSTUDY=$<TARGET_FILE:study_extended>"
    "-DARGS=${_study_ext_arg}" "-DWORK_DIR=${_study_work}/extended_model_kernel"
    -DEXPECT_CONFIG=kernel=von-karman -P "${_study_script}")
set_tests_properties(study.extended_model_kernel PROPERTIES LABELS study TIMEOUT 300)
string(REPLACE ";" "|" _study_ext_kind_arg
  "--n;8;--gliders;2;--fields;2;--duration;12;--t0;4;--t1;12;--playouts;50;--depth;4;--tau-c;16,inf;--kinds;random,persistence,full;--seed;3;--threads;1")
add_test(NAME study.extended_kind
  COMMAND "${CMAKE_COMMAND}" -DMODE=resume "-DSTUDY=$<TARGET_FILE:study_extended>"
    "-DARGS=${_study_ext_kind_arg}" "-DWORK_DIR=${_study_work}/extended_kind" -P "${_study_script}")
set_tests_properties(study.extended_kind PROPERTIES LABELS study TIMEOUT 300)

# (a3) A sweep continued on a fresh clone from its committed files (config.toml,
# finished task files, runs.log; no time series): the uninterrupted summary.
string(REPLACE ";" "|" _study_clone_arg "${_study_tiny};--series;false")
add_test(NAME study.resume_from_committed
  COMMAND "${CMAKE_COMMAND}" -DMODE=clone "-DSTUDY=$<TARGET_FILE:study>"
    "-DARGS=${_study_clone_arg}" "-DWORK_DIR=${_study_work}/clone" -P "${_study_script}")
set_tests_properties(study.resume_from_committed PROPERTIES LABELS study TIMEOUT 300)

# (a4) The same with the Euler-Maruyama field update: config.toml records
# field-update, and the clone resumed from it alone gives the uninterrupted
# run's files (an exact-update resume would not).
string(REPLACE ";" "|" _study_em_arg "${_study_tiny};--series;false;--field-update;euler-maruyama")
add_test(NAME study.resume_from_committed_field_update
  COMMAND "${CMAKE_COMMAND}" -DMODE=clone "-DSTUDY=$<TARGET_FILE:study>"
    "-DARGS=${_study_em_arg}" "-DWORK_DIR=${_study_work}/clone_field_update" -P "${_study_script}")
set_tests_properties(study.resume_from_committed_field_update PROPERTIES LABELS study TIMEOUT 300)

# (a5) --status: finished and remaining tasks of a stopped sweep, nothing
# written, another configuration refused.
add_test(NAME study.status
  COMMAND "${CMAKE_COMMAND}" -DMODE=status "-DSTUDY=$<TARGET_FILE:study>"
    "-DARGS=${_study_tiny_arg}" "-DWORK_DIR=${_study_work}/status" -P "${_study_script}")
set_tests_properties(study.status PROPERTIES LABELS study TIMEOUT 300)

# (a6) The committed sweeps of docs/results/queue.txt: each one is resumable
# by today's program on a fresh clone, and each finished one's committed
# summary and tables are what its committed task files give.
if(EXISTS "${PROJECT_SOURCE_DIR}/docs/results/queue.txt")
  add_test(NAME study.committed_results
    COMMAND "${CMAKE_COMMAND}" -DMODE=committed "-DSTUDY=$<TARGET_FILE:study>" "-DARGS="
      "-DSOURCE_DIR=${PROJECT_SOURCE_DIR}" "-DQUEUE=${PROJECT_SOURCE_DIR}/docs/results/queue.txt"
      "-DWORK_DIR=${_study_work}/committed" -P "${_study_script}")
  set_tests_properties(study.committed_results PROPERTIES LABELS study TIMEOUT 300)
endif()

# (b) With MPI: 2 ranks give the 1-process files byte for byte (also after a
# --stop-after / --resume cycle under MPI).
find_package(MPI QUIET COMPONENTS CXX)
if(TARGET study_mpi AND MPIEXEC_EXECUTABLE)
  string(REPLACE ";" "|" _study_mpi_pre "${MPIEXEC_PREFLAGS}")
  add_test(NAME study.mpi
    COMMAND "${CMAKE_COMMAND}" -DMODE=mpi "-DSTUDY=$<TARGET_FILE:study>"
      "-DSTUDY_MPI=$<TARGET_FILE:study_mpi>" "-DMPIEXEC=${MPIEXEC_EXECUTABLE}"
      "-DNP_FLAG=${MPIEXEC_NUMPROC_FLAG}" "-DMPI_PREFLAGS=${_study_mpi_pre}"
      "-DARGS=${_study_tiny_arg}" "-DWORK_DIR=${_study_work}/mpi" -P "${_study_script}")
  set_tests_properties(study.mpi PROPERTIES
    LABELS study TIMEOUT 300 PROCESSORS 2
    # OpenMPI refuses root (CI) unless told; 2 ranks on any core count.
    ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMPI_MCA_rmaps_base_oversubscribe=1")
endif()

# (c) Bad configurations: exit code 2, a message naming the key, no task run.
# No unbalanced '[' in an entry ("<LB>" stands for it): CMake would merge the
# entries up to the next ']' into one.
#   name            expected key   arguments ('|'-separated; CONFIG: the config file's lines)
set(_study_bad_cases
  "unknown_config_key|bogus-key|CONFIG=fields = 2|CONFIG=bogus-key = 3"
  "fields_zero|fields|--fields|0"
  "gliders_negative|gliders|--gliders|-1"
  "memory_empty|memory|--memory="
  "memory_empty_in_config|memory|CONFIG=memory = []"
  "preset_unknown|preset|--preset|nonsense"
  "out_unwritable|out|--out|/proc/forbidden"
  "duration_zero|duration|--duration|0"
  "tau_c_word|tau-c|--tau-c|16,soon"
  "kinds_unknown|kinds|--kinds|random,greedy"
  "fit_window_outside|t1|--t1|20"
  "dynamics_unknown|dynamics|--dynamics|balloon"
  "dynamics_unknown_in_config|dynamics|CONFIG=dynamics = balloon"
  "sailplane_k_negative|sailplane-k|--dynamics|sailplane|--sailplane-k|-0.01"
  "wing_loading_zero|wing-loading|--dynamics|sailplane|--wing-loading|0"
  "config_key_twice|fields|CONFIG=fields = 2|CONFIG=gliders = 2|CONFIG=fields = 3"
  "config_unclosed_list|tau-c|CONFIG=tau-c = <LB>16, 32"
  "config_malformed_line|just words|CONFIG=just words"
  "fields_exponent|1000000|--fields|1e3"
  "gliders_beyond_long|100000|--gliders|99999999999"
  "threads_huge|threads|--threads|100000"
  "threads_int_max|threads|--threads|2147483647"
  "playouts_huge|playouts|--playouts|5000000"
  "wind_grid_tiny|wind-grid|--wind-grid|1e-3"
  "sigma_huge|sigma|--sigma|1e300"
  "tau_c_empty_item|tau-c|--tau-c|16,,32"
  "tau_c_trailing_comma|tau-c|--tau-c|16,"
  "memory_empty_item|memory|--memory|1,,2"
  "kinds_empty_item|kinds|--kinds|random,,full"
  "config_device|config|--config|/dev/zero"
  "flag_twice|fields|--fields|2|--fields|3"
  "config_double_equals|line 1|CONFIG=fields = = 1"
  "series_two|series|--series|2"
  "series_negative|series|--series|-1"
  "kernel_unknown|kernel|--kernel|von-karman-x"
  "playouts_beyond_int|playouts|--playouts|99999999999"
  "duration_huge|duration|--duration|1e12"
  "choice_unknown|choice|--choice|greedy"
  "reuse_subtree_word|reuse-subtree|--reuse-subtree|sometimes"
  "tree_policy_unknown|tree-policy|--tree-policy|greedy"
  "tree_policy_unknown_in_config|tree-policy|CONFIG=tree-policy = flt-min"
  "field_update_unknown|field-update|--field-update|milstein"
  "field_update_unknown_in_config|field-update|CONFIG=field-update = euler"
  "field_update_tau_too_short|field-update|--field-update|euler-maruyama|--tau-c|16,0.3"
  "planner_seed_negative|planner-seed|--planner-seed|-1"
  "planner_seed_not_integer_in_config|planner-seed|CONFIG=planner-seed = 2.5")
foreach(_case IN LISTS _study_bad_cases)
  string(REPLACE "|" ";" _parts "${_case}")
  list(POP_FRONT _parts _name _key)
  string(REPLACE ";" "|" _bad_args "${_parts}")
  add_test(NAME study.bad.${_name}
    COMMAND "${CMAKE_COMMAND}" -DMODE=bad "-DSTUDY=$<TARGET_FILE:study>"
      "-DARGS=${_study_tiny_arg}" "-DBAD_ARGS=${_bad_args}" "-DKEY=${_key}"
      "-DWORK_DIR=${_study_work}/bad_${_name}" -P "${_study_script}")
  set_tests_properties(study.bad.${_name} PROPERTIES LABELS study TIMEOUT 60)
endforeach()

# (d) --dry-run: the task list, a projected CPU time and disk; exit 0 and
# nothing written to --out.
add_test(NAME study.dry_run
  COMMAND "${CMAKE_COMMAND}" -DMODE=dry "-DSTUDY=$<TARGET_FILE:study>"
    "-DARGS=${_study_tiny_arg}" "-DWORK_DIR=${_study_work}/dry" -P "${_study_script}")
set_tests_properties(study.dry_run PROPERTIES LABELS study TIMEOUT 120)

# (e) Faults: SIGKILL at pseudo-random moments with --resume each time; a
# failing write (file size limit). The kill test uses a slower sweep (2000
# playouts of depth 8, ~1.5 s) so that kills land inside tasks.
set(_study_slow
  --n 8 --gliders 2 --fields 2 --duration 12 --t0 4 --t1 12 --playouts 2000 --depth 8
  --tau-c 16,inf --memory 2,5 --kinds random,partial,full --seed 3 --threads 1)
string(REPLACE ";" "|" _study_slow_arg "${_study_slow}")
add_test(NAME study.kill_resume
  COMMAND "${CMAKE_COMMAND}" -DMODE=kill "-DSTUDY=$<TARGET_FILE:study>"
    "-DARGS=${_study_slow_arg}" "-DWORK_DIR=${_study_work}/kill" -P "${_study_script}")
set_tests_properties(study.kill_resume PROPERTIES LABELS study TIMEOUT 300)
add_test(NAME study.write_failure
  COMMAND "${CMAKE_COMMAND}" -DMODE=write_failure "-DSTUDY=$<TARGET_FILE:study>"
    "-DARGS=${_study_tiny_arg}" "-DWORK_DIR=${_study_work}/write_failure" -P "${_study_script}")
set_tests_properties(study.write_failure PROPERTIES LABELS study TIMEOUT 120)
