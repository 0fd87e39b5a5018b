# Program-level tests of the study driver (cmake -P), registered in
# apps/study/CMakeLists.txt.
#
#   -DMODE=resume  STUDY, ARGS, WORK_DIR [, EXPECT_CONFIG=key=value]
#       the sweep ARGS once (out A) and again with --stop-after 2 (exit 3),
#       refused without --resume (exit 2), then --resume (out B): the same
#       summary.csv, gliders.csv, tables.md and per-task files byte for byte,
#       and each task id exactly once in B's runs.log (every line with its
#       machine); a second --resume runs nothing.
#   -DMODE=mpi     also STUDY_MPI, MPIEXEC, NP_FLAG, MPI_PREFLAGS
#       the same sweep on 1 process and on 2 MPI ranks: identical files; and
#       a --stop-after 1 / --resume cycle under MPI.
#   -DMODE=kill    the sweep ARGS killed by SIGKILL at pseudo-random moments
#       and resumed each time: the uninterrupted run's files, byte for byte.
#   -DMODE=write_failure  the sweep with every file limited to 4 KiB (a
#       failing write): exit 1, nothing marked finished; then --resume.
#   -DMODE=clone   STUDY, ARGS, WORK_DIR [, EXPECT_CONFIG=key=value]
#       the sweep ARGS (with --series false, as a committed sweep)
#       stopped after 3 tasks; its config.toml and finished task files copied
#       to a new directory, as a fresh clone has them, with its runs.log in
#       the format of the committed sweeps (no machine column), and resumed
#       there with --config <dir>/config.toml --resume: the uninterrupted
#       run's summary, tables and task files byte for byte, each task run
#       once, each resumed run's line naming its machine.
#   -DMODE=dry     the sweep ARGS with --dry-run: exit 0, the task list and
#       the projections printed, nothing written to the output directory.
#   -DMODE=status  the sweep ARGS stopped after 3 tasks: --status prints
#       "3 of 16 tasks finished, 13 to run", the unfinished configurations and
#       the logged wall time by kind (a runs.log of known times: medians and
#       the time to go at them), and writes nothing; it exits 2 naming "resume" for another
#       configuration, and reports 0 finished for a directory that does not
#       exist (without creating it).
#   -DMODE=committed  also SOURCE_DIR, QUEUE (ARGS unused)
#       every sweep of QUEUE ("<config> <out dir>" per line, relative to
#       SOURCE_DIR): --status accepts its committed directory (the recorded
#       configuration is the one the file gives today, so a fresh clone can
#       resume it); a finished sweep's committed task files, resumed in a
#       copy, give its committed summary.csv, gliders.csv and tables.md byte
#       for byte.
#   -DMODE=bad     also BAD_ARGS, KEY
#       a bad configuration exits with code 2, a one-line message naming KEY,
#       and no task run. BAD_ARGS items "CONFIG=<line>" go to a --config file
#       ("<LB>" in a line: an unbalanced '[');
#       ARGS flags that BAD_ARGS (or the file) set are dropped from ARGS.
# Lists arrive '|'-separated.

cmake_minimum_required(VERSION 3.25)

function(require_defined)
  foreach(_v IN LISTS ARGN)
    if(NOT DEFINED ${_v})
      message(FATAL_ERROR "study_test.cmake: -D${_v}=... missing")
    endif()
  endforeach()
endfunction()
require_defined(MODE STUDY ARGS WORK_DIR)
string(REPLACE "|" ";" ARGS "${ARGS}")

file(REMOVE_RECURSE "${WORK_DIR}")
file(MAKE_DIRECTORY "${WORK_DIR}")

# Runs a command; sets <prefix>_rc, <prefix>_out, <prefix>_err, <prefix>_s (seconds).
function(run prefix)
  string(TIMESTAMP _t0 "%s")
  execute_process(COMMAND ${ARGN}
    RESULT_VARIABLE _rc OUTPUT_VARIABLE _out ERROR_VARIABLE _err)
  string(TIMESTAMP _t1 "%s")
  math(EXPR _s "${_t1} - ${_t0}")
  set(${prefix}_rc "${_rc}" PARENT_SCOPE)
  set(${prefix}_out "${_out}" PARENT_SCOPE)
  set(${prefix}_err "${_err}" PARENT_SCOPE)
  set(${prefix}_s "${_s}" PARENT_SCOPE)
  message(STATUS "[${_s} s, exit ${_rc}] ${ARGN}")
endfunction()

function(expect_rc prefix want)
  if(NOT "${${prefix}_rc}" STREQUAL "${want}")
    message(FATAL_ERROR "expected exit code ${want}, got ${${prefix}_rc}\n"
      "stdout:\n${${prefix}_out}\nstderr:\n${${prefix}_err}")
  endif()
endfunction()

# The ids in <dir>/tasks/runs.log (header skipped), in order. A log has the
# header task,rank,wall_s,machine and lines of four fields, the machine not
# empty; one started before the machine column existed keeps the header
# task,rank,wall_s, its lines of three fields, and has four-field lines
# below them.
function(run_log_ids dir outvar)
  set(_ids "")
  if(EXISTS "${dir}/tasks/runs.log")
    file(STRINGS "${dir}/tasks/runs.log" _lines)
    list(POP_FRONT _lines _header)
    if(_header STREQUAL "task,rank,wall_s,machine")
      set(_fields 4)
    elseif(_header STREQUAL "task,rank,wall_s")
      set(_fields 3)
    else()
      message(FATAL_ERROR "${dir}/tasks/runs.log: unexpected header '${_header}'")
    endif()
    foreach(_l IN LISTS _lines)
      string(REPLACE "," ";" _cells "${_l}")
      list(LENGTH _cells _n)
      if(_n EQUAL 3 AND _fields EQUAL 3)
        # a line of the earlier format
      elseif(_n EQUAL 4 AND _l MATCHES ",[^,]+$")
        set(_fields 4)  # from here on, every line names its machine
      else()
        message(FATAL_ERROR "${dir}/tasks/runs.log: a line of ${_n} fields under the header "
          "'${_header}' (expected task,rank,wall_s,machine): '${_l}'")
      endif()
      list(GET _cells 0 _id)
      list(APPEND _ids "${_id}")
    endforeach()
  endif()
  set(${outvar} "${_ids}" PARENT_SCOPE)
endfunction()

# Finished task files (<id>.csv, not the series) in <dir>/tasks.
function(finished_tasks dir outvar)
  file(GLOB _all RELATIVE "${dir}/tasks" "${dir}/tasks/*.csv")
  list(FILTER _all EXCLUDE REGEX "\\.series\\.csv$")
  list(SORT _all)
  set(${outvar} "${_all}" PARENT_SCOPE)
endfunction()

function(expect_each_once dir want_count)
  run_log_ids("${dir}" _ids)
  list(LENGTH _ids _n)
  set(_unique ${_ids})
  list(REMOVE_DUPLICATES _unique)
  list(LENGTH _unique _u)
  if(NOT _n EQUAL _u)
    message(FATAL_ERROR "${dir}: a task ran twice (runs.log: ${_ids})")
  endif()
  if(NOT _n EQUAL want_count)
    message(FATAL_ERROR "${dir}: ${_n} tasks ran, expected ${want_count} (runs.log: ${_ids})")
  endif()
endfunction()

function(expect_same_files a b)
  finished_tasks("${a}" _ta)
  finished_tasks("${b}" _tb)
  if(NOT _ta STREQUAL _tb)
    message(FATAL_ERROR "different task files:\n${a}: ${_ta}\n${b}: ${_tb}")
  endif()
  set(_files summary.csv gliders.csv tables.md)
  foreach(_t IN LISTS _ta)
    list(APPEND _files "tasks/${_t}")
    string(REGEX REPLACE "\\.csv$" ".series.csv" _s "${_t}")
    if(EXISTS "${a}/tasks/${_s}" OR EXISTS "${b}/tasks/${_s}")  # none with series = false
      list(APPEND _files "tasks/${_s}")
    endif()
  endforeach()
  foreach(_f IN LISTS _files)
    if(NOT EXISTS "${a}/${_f}" OR NOT EXISTS "${b}/${_f}")
      message(FATAL_ERROR "missing ${_f} in ${a} or ${b}")
    endif()
    file(SHA256 "${a}/${_f}" _ha)
    file(SHA256 "${b}/${_f}" _hb)
    if(NOT _ha STREQUAL _hb)
      message(FATAL_ERROR "${_f} differs between ${a} and ${b}")
    endif()
  endforeach()
  list(LENGTH _files _nf)
  message(STATUS "${_nf} files identical in ${a} and ${b}")
endfunction()

# EXPECT_CONFIG=key=value: a key the run in `dir` must record in its
# config.toml (string values are quoted there).
function(expect_config dir)
  if(NOT DEFINED EXPECT_CONFIG)
    return()
  endif()
  string(REPLACE "=" ";" _kv "${EXPECT_CONFIG}")
  list(GET _kv 0 _key)
  list(GET _kv 1 _value)
  file(STRINGS "${dir}/config.toml" _line REGEX "^${_key} = \"?${_value}\"?$")
  if(NOT _line)
    file(READ "${dir}/config.toml" _cfg)
    message(FATAL_ERROR "config.toml does not record ${_key} = ${_value}:\n${_cfg}")
  endif()
endfunction()

# <outvar> = "file=sha256" for every file under dir, sorted.
function(dir_hashes dir outvar)
  file(GLOB_RECURSE _files RELATIVE "${dir}" "${dir}/*")
  list(SORT _files)
  set(_hashes "")
  foreach(_f IN LISTS _files)
    file(SHA256 "${dir}/${_f}" _h)
    list(APPEND _hashes "${_f}=${_h}")
  endforeach()
  set(${outvar} "${_hashes}" PARENT_SCOPE)
endfunction()

# The run <prefix>'s stdout (or stderr, where = err) contains the regex.
function(expect_output prefix where regex)
  string(REGEX MATCH "${regex}" _at "${${prefix}_${where}}")
  if(NOT _at)
    message(FATAL_ERROR "the ${where} of run '${prefix}' lacks '${regex}':\n${${prefix}_${where}}")
  endif()
endfunction()

if(MODE STREQUAL "resume")
  set(A "${WORK_DIR}/once")
  set(B "${WORK_DIR}/resumed")
  run(once "${STUDY}" ${ARGS} --out "${A}")
  expect_rc(once 0)
  file(READ "${A}/tables.md" _tables)
  if(NOT once_out STREQUAL _tables)
    message(FATAL_ERROR "stdout is not tables.md:\n${once_out}")
  endif()
  finished_tasks("${A}" _all)
  list(LENGTH _all _total)
  expect_each_once("${A}" ${_total})
  expect_config("${A}")

  run(stop "${STUDY}" ${ARGS} --out "${B}" --stop-after 2)
  expect_rc(stop 3)
  finished_tasks("${B}" _done)
  list(LENGTH _done _n)
  if(NOT _n EQUAL 2)
    message(FATAL_ERROR "after --stop-after 2: ${_n} finished tasks (${_done})")
  endif()
  if(EXISTS "${B}/summary.csv")
    message(FATAL_ERROR "a stopped run wrote a summary")
  endif()
  expect_each_once("${B}" 2)

  run(again "${STUDY}" ${ARGS} --out "${B}")
  expect_rc(again 2)
  if(NOT again_err MATCHES "--resume")
    message(FATAL_ERROR "the refusal does not suggest --resume: ${again_err}")
  endif()
  expect_each_once("${B}" 2)

  run(resume "${STUDY}" ${ARGS} --out "${B}" --resume)
  expect_rc(resume 0)
  expect_each_once("${B}" ${_total})
  expect_same_files("${A}" "${B}")

  run(noop "${STUDY}" ${ARGS} --out "${B}" --resume)
  expect_rc(noop 0)
  expect_each_once("${B}" ${_total})
  expect_same_files("${A}" "${B}")
  message(STATUS "resume: ${_total} tasks; one run ${once_s} s, stopped run ${stop_s} s, "
    "resumed ${resume_s} s")

elseif(MODE STREQUAL "mpi")
  require_defined(STUDY_MPI MPIEXEC NP_FLAG)
  string(REPLACE "|" ";" MPI_PREFLAGS "${MPI_PREFLAGS}")
  set(_launch "${MPIEXEC}" ${NP_FLAG} 2)
  execute_process(COMMAND "${MPIEXEC}" --version OUTPUT_VARIABLE _ver ERROR_VARIABLE _ver)
  if(_ver MATCHES "Open MPI|OpenRTE")
    list(APPEND _launch --oversubscribe)
  endif()
  list(APPEND _launch ${MPI_PREFLAGS})

  set(A "${WORK_DIR}/one_process")
  set(B "${WORK_DIR}/two_ranks")
  set(C "${WORK_DIR}/two_ranks_resumed")
  run(one "${STUDY}" ${ARGS} --out "${A}")
  expect_rc(one 0)
  finished_tasks("${A}" _all)
  list(LENGTH _all _total)

  run(two ${_launch} "${STUDY_MPI}" ${ARGS} --out "${B}")
  expect_rc(two 0)
  expect_each_once("${B}" ${_total})
  expect_same_files("${A}" "${B}")
  file(STRINGS "${B}/tasks/runs.log" _log REGEX "^[^,]*,1,")
  list(LENGTH _log _on1)
  message(STATUS "mpi: ${_total} tasks, ${_on1} of them on rank 1; "
    "1 process ${one_s} s, 2 ranks ${two_s} s")

  run(stop ${_launch} "${STUDY_MPI}" ${ARGS} --out "${C}" --stop-after 1)
  if(stop_rc EQUAL 0)
    message(FATAL_ERROR "--stop-after 1 under MPI exited 0:\n${stop_err}")
  endif()
  if(EXISTS "${C}/summary.csv")
    message(FATAL_ERROR "a stopped MPI run wrote a summary")
  endif()
  run(resume ${_launch} "${STUDY_MPI}" ${ARGS} --out "${C}" --resume)
  expect_rc(resume 0)
  expect_each_once("${C}" ${_total})
  expect_same_files("${A}" "${C}")

elseif(MODE STREQUAL "bad")
  require_defined(BAD_ARGS KEY)
  string(REPLACE "|" ";" BAD_ARGS "${BAD_ARGS}")
  set(_cli "")
  set(_config "")
  set(_set_flags "")
  foreach(_a IN LISTS BAD_ARGS)
    if(_a MATCHES "^CONFIG=(.*)$")
      # "<LB>" stands for an unbalanced '[' (CMake lists group what follows
      # a '[' up to its ']' into one element).
      string(REPLACE "<LB>" "[" _line "${CMAKE_MATCH_1}")
      string(APPEND _config "${_line}\n")
      if(CMAKE_MATCH_1 MATCHES "^ *([A-Za-z0-9_-]+) *=")
        list(APPEND _set_flags "--${CMAKE_MATCH_1}")
      endif()
    else()
      list(APPEND _cli "${_a}")
      if(_a MATCHES "^(--[A-Za-z0-9_-]+)")
        list(APPEND _set_flags "${CMAKE_MATCH_1}")
      endif()
    endif()
  endforeach()
  # The tiny sweep's flags (all "--flag value" pairs), minus those the case sets.
  set(_args "")
  list(LENGTH ARGS _n)
  set(_i 0)
  while(_i LESS _n)
    list(GET ARGS ${_i} _flag)
    math(EXPR _j "${_i} + 1")
    list(GET ARGS ${_j} _value)
    if(NOT _flag IN_LIST _set_flags)
      list(APPEND _args "${_flag}" "${_value}")
    endif()
    math(EXPR _i "${_i} + 2")
  endwhile()
  if(NOT "--out" IN_LIST _set_flags)
    list(APPEND _args --out "${WORK_DIR}/out")
  endif()
  if(_config)
    file(WRITE "${WORK_DIR}/bad.toml" "${_config}")
    list(APPEND _args --config "${WORK_DIR}/bad.toml")
  endif()
  run(bad "${STUDY}" ${_args} ${_cli})
  expect_rc(bad 2)
  string(STRIP "${bad_err}" _msg)
  message(STATUS "message: ${_msg}")
  if(_msg MATCHES "\n")
    message(FATAL_ERROR "not a one-line message:\n${bad_err}")
  endif()
  string(FIND "${_msg}" "${KEY}" _at)
  if(_at LESS 0)
    message(FATAL_ERROR "the message does not name '${KEY}': ${_msg}")
  endif()
  finished_tasks("${WORK_DIR}/out" _done)
  run_log_ids("${WORK_DIR}/out" _ran)
  if(_done OR _ran)
    message(FATAL_ERROR "tasks ran despite the bad configuration: ${_done} ${_ran}")
  endif()
elseif(MODE STREQUAL "kill")
  # Killed (SIGKILL, coreutils timeout) at pseudo-random moments and resumed
  # until it finishes: the same files as an uninterrupted run, no task logged
  # twice, and at least two kills landed while work remained.
  find_program(TIMEOUT timeout REQUIRED)
  set(A "${WORK_DIR}/once")
  set(B "${WORK_DIR}/killed")
  run(once "${STUDY}" ${ARGS} --out "${A}")
  expect_rc(once 0)
  set(_kills 0)
  set(_resume "")
  foreach(_i RANGE 1 30)
    string(RANDOM LENGTH 2 ALPHABET 0123456789 RANDOM_SEED ${_i} _hundredths)
    math(EXPR _ms "100 + 3 * ${_hundredths} + 20 * ${_i}")  # 0.12 .. 1.0 s
    math(EXPR _s "${_ms} / 1000")
    math(EXPR _frac "${_ms} % 1000")
    string(LENGTH "${_frac}" _len)
    if(_len EQUAL 1)
      set(_frac "00${_frac}")
    elseif(_len EQUAL 2)
      set(_frac "0${_frac}")
    endif()
    run(part "${TIMEOUT}" -s KILL "${_s}.${_frac}" "${STUDY}" ${ARGS} --out "${B}" ${_resume})
    set(_resume --resume)
    if(part_rc EQUAL 0)
      break()
    elseif(part_rc EQUAL 137 OR part_rc MATCHES "killed")  # timeout's own exit, or killed with it
      math(EXPR _kills "${_kills} + 1")
    else()
      message(FATAL_ERROR "exit ${part_rc} (expected 0 or 137 from SIGKILL):\n${part_err}")
    endif()
  endforeach()
  if(_kills LESS 2)
    message(FATAL_ERROR "only ${_kills} kill(s) landed before the run finished: the test is void")
  endif()
  run(last "${STUDY}" ${ARGS} --out "${B}" --resume)
  expect_rc(last 0)
  message(STATUS "${_kills} kills")
  expect_same_files("${A}" "${B}")
  run_log_ids("${B}" _ids)
  set(_unique ${_ids})
  list(REMOVE_DUPLICATES _unique)
  if(NOT _ids STREQUAL _unique)
    message(FATAL_ERROR "a task was logged twice: ${_ids}")
  endif()
elseif(MODE STREQUAL "write_failure")
  # A write that fails (files limited to 4 KiB, SIGXFSZ ignored: write()
  # returns EFBIG, as on a full disk): exit 1, no task marked finished;
  # --resume without the limit then gives the uninterrupted run's files.
  find_program(SH sh REQUIRED)
  set(A "${WORK_DIR}/once")
  set(B "${WORK_DIR}/failed")
  run(once "${STUDY}" ${ARGS} --out "${A}")
  expect_rc(once 0)
  file(WRITE "${WORK_DIR}/limited.sh" "trap '' XFSZ\nulimit -f 4\nexec \"$@\"\n")
  run(full "${SH}" "${WORK_DIR}/limited.sh" "${STUDY}" ${ARGS} --out "${B}")
  expect_rc(full 1)
  if(NOT full_err MATCHES "error while writing")
    message(FATAL_ERROR "no write error reported:\n${full_err}")
  endif()
  finished_tasks("${B}" _done)
  if(_done)
    message(FATAL_ERROR "tasks marked finished after a failed write: ${_done}")
  endif()
  run(again "${STUDY}" ${ARGS} --out "${B}" --resume)
  expect_rc(again 0)
  expect_same_files("${A}" "${B}")
elseif(MODE STREQUAL "dry")
  run(dry "${STUDY}" ${ARGS} --out "${WORK_DIR}/out" --dry-run)
  expect_rc(dry 0)
  foreach(_want IN ITEMS "16 tasks = 8 configurations x 2 fields" "tau16_partial_tm5_f0 .. tau16_partial_tm5_f1"
                         "frozen_full_f0 .. frozen_full_f1" "projected CPU time" "projected disk")
    string(FIND "${dry_out}" "${_want}" _at)
    if(_at LESS 0)
      message(FATAL_ERROR "--dry-run output lacks '${_want}':\n${dry_out}")
    endif()
  endforeach()
  if(EXISTS "${WORK_DIR}/out")
    message(FATAL_ERROR "--dry-run wrote ${WORK_DIR}/out")
  endif()
elseif(MODE STREQUAL "clone")
  set(A "${WORK_DIR}/once")
  set(B "${WORK_DIR}/stopped")
  set(C "${WORK_DIR}/clone")
  run(once "${STUDY}" ${ARGS} --out "${A}")
  expect_rc(once 0)
  expect_config("${A}")
  finished_tasks("${A}" _all)
  list(LENGTH _all _total)
  run(stopped "${STUDY}" ${ARGS} --out "${B}" --stop-after 3)
  expect_rc(stopped 3)
  # What is committed: config.toml, the finished <id>.csv and runs.log.
  finished_tasks("${B}" _done)
  list(LENGTH _done _n_done)
  if(NOT _n_done EQUAL 3)
    message(FATAL_ERROR "expected 3 finished tasks in ${B}, found ${_done}")
  endif()
  file(MAKE_DIRECTORY "${C}/tasks")
  file(COPY "${B}/config.toml" DESTINATION "${C}")
  foreach(_t IN LISTS _done)
    file(COPY "${B}/tasks/${_t}" DESTINATION "${C}/tasks")
  endforeach()
  # runs.log as the committed sweeps have it, from before the machine
  # column: header task,rank,wall_s and three fields a line. The resumed
  # runs append lines with their machine below (run_log_ids checks).
  file(STRINGS "${B}/tasks/runs.log" _log_lines)
  list(POP_FRONT _log_lines)
  set(_old_log "task,rank,wall_s\n")
  foreach(_l IN LISTS _log_lines)
    string(REGEX REPLACE ",[^,]*$" "" _l "${_l}")
    string(APPEND _old_log "${_l}\n")
  endforeach()
  file(WRITE "${C}/tasks/runs.log" "${_old_log}")
  # The documented procedure: the recorded configuration, --resume (--out C
  # overrides the recorded out, a comment in config.toml).
  run(clone "${STUDY}" --config "${C}/config.toml" --out "${C}" --resume)
  expect_rc(clone 0)
  expect_same_files("${A}" "${C}")
  expect_each_once("${C}" ${_total})
  file(STRINGS "${C}/tasks/runs.log" _with_machine REGEX "^[^,]*,[^,]*,[^,]*,[^,]+$")
  list(LENGTH _with_machine _n_machine)
  math(EXPR _n_resumed "${_total} - 3")
  if(NOT _n_machine EQUAL _n_resumed)
    message(FATAL_ERROR "${C}/tasks/runs.log: ${_n_machine} lines name a machine, expected "
      "the ${_n_resumed} resumed runs")
  endif()
elseif(MODE STREQUAL "status")
  set(B "${WORK_DIR}/stopped")
  run(stopped "${STUDY}" ${ARGS} --out "${B}" --stop-after 3)
  expect_rc(stopped 3)
  # The run log replaced by known wall times: random 10, 30 and 1000 s (a
  # run beside other work), partial 100 s, and a task of another
  # configuration, which is not counted. Medians 30 and 100 s, so the time
  # to go is 2 x 30 + 7 x 100 = 760 s = 0:12:40 (at the means it would be
  # 2 x 347 + 700 = 1393 s).
  file(WRITE "${B}/tasks/runs.log"
       "task,rank,wall_s\ntau16_random_f0,0,10\ntau16_random_f1,0,1000\n"
       "tau16_random_f0,0,30\ntau16_partial_tm2_f0,0,100\ntau99_random_f0,0,5000\n")
  dir_hashes("${B}" _hash_before)
  run(status "${STUDY}" ${ARGS} --out "${B}" --status)
  expect_rc(status 0)
  foreach(_want IN ITEMS "3 of 16 tasks finished, 13 to run" "tau16_partial_tm2 +1 of 2 fields finished"
                         "frozen_full +0 of 2 fields finished"
                         "wall time of the task runs in tasks/runs.log: 0:19:00 over 4 runs"
                         "random +3 runs, 0:17:20, median 30 s, mean 347 s per task; 2 to run"
                         "partial +1 runs, 0:01:40, median 100 s, mean 100 s per task; 7 to run"
                         "to go at those medians: 0:12:40 and the tasks of kinds without a run yet: full")
    expect_output(status out "${_want}")
  endforeach()
  # tau16_random is finished (both fields): not listed.
  string(FIND "${status_out}" "tau16_random " _at)
  if(NOT _at LESS 0)
    message(FATAL_ERROR "--status lists a finished configuration:\n${status_out}")
  endif()
  dir_hashes("${B}" _hash_after)
  if(NOT _hash_before STREQUAL _hash_after)
    message(FATAL_ERROR "--status changed ${B}:\nbefore: ${_hash_before}\nafter: ${_hash_after}")
  endif()
  # Another configuration (seed) in the same directory: refused, naming resume.
  list(FIND ARGS "--seed" _seed_at)
  math(EXPR _seed_value_at "${_seed_at} + 1")
  set(_other ${ARGS})
  list(REMOVE_AT _other ${_seed_value_at})
  list(INSERT _other ${_seed_value_at} 4)
  run(other "${STUDY}" ${_other} --out "${B}" --status)
  expect_rc(other 2)
  expect_output(other err "resume")
  run(fresh "${STUDY}" ${ARGS} --out "${WORK_DIR}/none" --status)
  expect_rc(fresh 0)
  expect_output(fresh out "0 of 16 tasks finished, 16 to run")
  if(EXISTS "${WORK_DIR}/none")
    message(FATAL_ERROR "--status created ${WORK_DIR}/none")
  endif()
  run(both "${STUDY}" ${ARGS} --out "${B}" --status --dry-run)
  expect_rc(both 2)
  # Lines of runs.log that do not parse, or name no task of this sweep, are
  # not counted.
  file(APPEND "${B}/tasks/runs.log" "a line without commas\ntau16_random_f0,0,soon\nother_task_f9,0,12.5\n")
  run(torn "${STUDY}" ${ARGS} --out "${B}" --status)
  expect_rc(torn 0)
  expect_output(torn out " over 4 runs")
elseif(MODE STREQUAL "committed")
  require_defined(SOURCE_DIR QUEUE)
  file(STRINGS "${QUEUE}" _lines REGEX "^[^#]")
  set(_k 0)
  set(_checked 0)
  foreach(_line IN LISTS _lines)
    string(REGEX REPLACE " +" ";" _parts "${_line}")
    list(GET _parts 0 _cfg)
    list(GET _parts 1 _dir)
    set(_cfg "${SOURCE_DIR}/${_cfg}")
    set(_dir "${SOURCE_DIR}/${_dir}")
    run(status_${_k} "${STUDY}" --config "${_cfg}" --out "${_dir}" --status)
    expect_rc(status_${_k} 0)
    string(FIND "${status_${_k}_out}" ", 0 to run" _complete)
    if(NOT _complete LESS 0)
      set(_copy "${WORK_DIR}/sweep${_k}")
      file(MAKE_DIRECTORY "${_copy}/tasks")
      file(COPY "${_dir}/config.toml" DESTINATION "${_copy}")
      file(COPY "${_dir}/tasks/runs.log" DESTINATION "${_copy}/tasks")
      finished_tasks("${_dir}" _done)
      foreach(_t IN LISTS _done)
        file(COPY "${_dir}/tasks/${_t}" DESTINATION "${_copy}/tasks")
      endforeach()
      run(resumed_${_k} "${STUDY}" --config "${_cfg}" --out "${_copy}" --resume --threads 1)
      expect_rc(resumed_${_k} 0)
      foreach(_f IN ITEMS summary.csv gliders.csv tables.md)
        file(SHA256 "${_dir}/${_f}" _ha)
        file(SHA256 "${_copy}/${_f}" _hb)
        if(NOT _ha STREQUAL _hb)
          message(FATAL_ERROR "${_dir}/${_f}: the committed task files give another ${_f} today "
            "(see ${_copy}/${_f})")
        endif()
      endforeach()
      math(EXPR _checked "${_checked} + 1")
    endif()
    math(EXPR _k "${_k} + 1")
  endforeach()
  message(STATUS "${_k} committed sweeps resumable, ${_checked} finished ones reproduced")
else()
  message(FATAL_ERROR "study_test.cmake: unknown MODE '${MODE}'")
endif()
