# soaringDoctestAddTests.cmake -- drop-in replacement for doctest's
# doctestAddTests.cmake (the POST_BUILD script behind doctest_discover_tests),
# selected in tests/CMakeLists.txt through _DOCTEST_DISCOVER_TESTS_SCRIPT.
#
# Why: the script shipped with doctest 2.4.9 (Debian 12) splits the output of
# --list-test-cases as a CMake list, so a TEST_CASE name containing '[', ']'
# or ';' (e.g. "matches std::log on (0, 1]") corrupts the generated CTest file
# and ctest aborts. Here the listing is protected before splitting, every name
# is written as a bracket argument, and commas are escaped for doctest's
# --test-case filter. Same inputs (-D variables) as the original script.

set(prefix "${TEST_PREFIX}")
set(suffix "${TEST_SUFFIX}")
set(spec ${TEST_SPEC})
set(extra_args ${TEST_EXTRA_ARGS})
set(properties ${TEST_PROPERTIES})
set(add_labels ${TEST_ADD_LABELS})
set(junit_output_dir "${TEST_JUNIT_OUTPUT_DIR}")
set(script "")
set(test_names "")

# Placeholders for the characters that CMake's list splitting interprets.
set(_lb "@SOARING_LBRACKET@")
set(_rb "@SOARING_RBRACKET@")
set(_sc "@SOARING_SEMICOLON@")

# bracket(<out-var> <text>): <text> as a CMake bracket argument [=*[...]=*].
function(bracket out text)
  set(eq "=")
  while(text MATCHES "\\]${eq}\\]" OR text MATCHES "\\]${eq}$")
    string(APPEND eq "=")
  endwhile()
  set(${out} "[${eq}[${text}]${eq}]" PARENT_SCOPE)
endfunction()

# add_command(<name> <arg>...): append "<name>(<bracketed args>)" to script.
# Arguments arrive with placeholders and are restored inside the brackets.
function(add_command name)
  set(args "")
  foreach(arg IN LISTS ARGN)
    string(REPLACE "${_lb}" "[" arg "${arg}")
    string(REPLACE "${_rb}" "]" arg "${arg}")
    string(REPLACE "${_sc}" ";" arg "${arg}")
    bracket(quoted "${arg}")
    string(APPEND args " ${quoted}")
  endforeach()
  set(script "${script}${name}(${args})\n" PARENT_SCOPE)
endfunction()

# list_lines(<out-var> <args>...): run the test executable with <args> and
# return the names it lists, one list element each, with placeholders.
function(list_lines out)
  execute_process(
    COMMAND ${TEST_EXECUTOR} "${TEST_EXECUTABLE}" ${ARGN}
    OUTPUT_VARIABLE output
    RESULT_VARIABLE result
    WORKING_DIRECTORY "${TEST_WORKING_DIR}")
  if(NOT result EQUAL 0)
    message(FATAL_ERROR
      "Error running test executable '${TEST_EXECUTABLE}':\n"
      "  Result: ${result}\n"
      "  Output: ${output}\n")
  endif()
  string(REPLACE "[" "${_lb}" output "${output}")
  string(REPLACE "]" "${_rb}" output "${output}")
  string(REPLACE ";" "${_sc}" output "${output}")
  string(REPLACE "\r" "" output "${output}")
  string(REPLACE "\n" ";" lines "${output}")
  set(names "")
  foreach(line IN LISTS lines)
    if(line STREQUAL "" OR line MATCHES "^=+$" OR line MATCHES "^${_lb}doctest${_rb} ")
      continue()
    endif()
    list(APPEND names "${line}")
  endforeach()
  set(${out} "${names}" PARENT_SCOPE)
endfunction()

# filter_for(<out-var> <name>): a --test-case filter matching exactly <name>.
# doctest separates filters with ',' (escape: '\,').
function(filter_for out name)
  string(REPLACE "," "\\," name "${name}")
  set(${out} "${name}" PARENT_SCOPE)
endfunction()

if(NOT EXISTS "${TEST_EXECUTABLE}")
  message(FATAL_ERROR "Specified test executable '${TEST_EXECUTABLE}' does not exist")
endif()

if("${spec}" MATCHES .)
  set(spec "--test-case=${spec}")
endif()

list_lines(tests ${spec} --list-test-cases)

foreach(test IN LISTS tests)
  # The name as doctest prints it (placeholders restored) is the filter.
  set(plain "${test}")
  string(REPLACE "${_lb}" "[" plain "${plain}")
  string(REPLACE "${_rb}" "]" plain "${plain}")
  string(REPLACE "${_sc}" ";" plain "${plain}")
  filter_for(filter "${plain}")
  string(REPLACE "[" "${_lb}" filter "${filter}")
  string(REPLACE "]" "${_rb}" filter "${filter}")
  string(REPLACE ";" "${_sc}" filter "${filter}")

  set(labels "")
  if(add_labels)
    # The test suite(s) a test belongs to become its labels.
    filter_for(suite_filter "${plain}")
    list_lines(labels "--test-case=${suite_filter}" --list-test-suites)
  endif()

  set(junit_args "")
  if(NOT junit_output_dir STREQUAL "")
    string(REGEX REPLACE "[^-._a-zA-Z0-9]" "-" test_filename "${plain}")
    set(junit_args "--reporters=junit" "--out=${junit_output_dir}/${prefix}${test_filename}${suffix}.xml")
  endif()

  add_command(add_test
    "${prefix}${test}${suffix}"
    ${TEST_EXECUTOR}
    "${TEST_EXECUTABLE}"
    "--test-case=${filter}"
    ${junit_args}
    ${extra_args})
  # PROPERTIES come as key/value pairs; LABELS given there are merged with
  # the suite labels rather than overwritten by them.
  set(props WORKING_DIRECTORY "${TEST_WORKING_DIR}")
  list(LENGTH properties n_props)
  set(i 0)
  while(i LESS n_props)
    list(GET properties ${i} key)
    math(EXPR j "${i} + 1")
    set(value "")
    if(j LESS n_props)
      list(GET properties ${j} value)
    endif()
    if(key STREQUAL "LABELS")
      list(PREPEND labels "${value}")
    else()
      list(APPEND props "${key}" "${value}")
    endif()
    math(EXPR i "${i} + 2")
  endwhile()
  if(labels)
    list(REMOVE_DUPLICATES labels)
    list(JOIN labels "${_sc}" labels_joined)
    list(APPEND props LABELS "${labels_joined}")
  endif()
  add_command(set_tests_properties "${prefix}${test}${suffix}" PROPERTIES ${props})
  list(APPEND test_names "${prefix}${test}${suffix}")
endforeach()

# The list of discovered test names, for whoever includes the CTest file.
list(JOIN test_names "${_sc}" test_names_joined)
add_command(set "${TEST_LIST}" "${test_names_joined}")

file(WRITE "${CTEST_FILE}" "${script}")
