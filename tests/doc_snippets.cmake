# doc_snippets.cmake -- the C++ code blocks of README.md and docs/*.md as
# translation units, which the test docs.cpp_snippets compiles against
# soaring::soaring (and the study's headers), so that the documented code
# keeps compiling as the library changes.
#
#   cmake -DSOURCE_DIR=<repository root> -DOUTPUT_DIR=<dir> -DPROGRAMS=<n>
#         [-DSTUDY=ON|OFF] -P tests/doc_snippets.cmake
#
# writes <dir>/fragments.cpp (every fragment) and <dir>/program_1.cpp ...
# program_<n>.cpp (one whole program each; the slots beyond the programs
# found hold a comment only, and more programs than slots is an error: the
# build must know its sources before the docs are read).
#
# Every ```cpp fenced block is taken (other fences, ```python included, are
# not; the Python blocks run in python/tests/test_doc_snippets.py). The
# convention (docs/contributing.md):
#   - a block with no marker is a whole program: a translation unit of its
#     own, compiled as written (its #include lines, a main(), ...);
#   - a block right after the line <!-- snippet: fragment --> is a sequence
#     of statements: it is compiled as the body of a function, after
#     #include <soaring/soaring.hpp>;
#   - a block right after <!-- snippet: continued --> goes on in the same
#     function body as the fragment before it in the same file;
#   - a marker comment may span lines: "<!-- snippet: fragment", then lines
#     of code that the block assumes (declarations the page does not show),
#     then "-->" on the line right before the fence. They are compiled
#     before the block.
# The fragments of all files share one translation unit: their #include
# lines are moved to its top and each fragment's function lives in a
# namespace of its own, so the names of two blocks do not clash. #line
# directives make the compiler's messages name the Markdown file and line.
# With STUDY=OFF (no CLI11) blocks that include a soaring/study/ header are
# left out.

cmake_minimum_required(VERSION 3.20)

foreach(_var IN ITEMS SOURCE_DIR OUTPUT_DIR PROGRAMS)
  if(NOT ${_var})
    message(FATAL_ERROR "doc_snippets.cmake: pass -D${_var}=...")
  endif()
endforeach()
if(NOT DEFINED STUDY)
  set(STUDY ON)
endif()
get_filename_component(SOURCE_DIR "${SOURCE_DIR}" ABSOLUTE)
include("${CMAKE_CURRENT_LIST_DIR}/markdown.cmake")  # _read_lines, _restore

file(GLOB _markdown "${SOURCE_DIR}/docs/*.md")
list(SORT _markdown)
list(PREPEND _markdown "${SOURCE_DIR}/README.md")

# Appends the current line to `var`, after a #line directive naming it.
macro(_append_line var)
  string(APPEND ${var} "#line ${_number} \"${_rel}\"\n${_line}\n")
endmacro()

set(_includes "")     # the fragments' #include lines, with their #line
set(_body "")         # the fragments
set(_programs 0)      # whole programs: _program_<k> their text
set(_failures "")
set(_count 0)
set(_skipped 0)

foreach(_md IN LISTS _markdown)
  file(RELATIVE_PATH _rel "${SOURCE_DIR}" "${_md}")
  _read_lines("${_md}" _lines)
  set(_number 0)
  set(_fence "")          # "": outside a fence; cpp; other
  set(_marker "")         # the marker whose comment ended on the line before
  set(_in_comment FALSE)  # inside a multi-line marker comment
  set(_given "")          # its lines of code
  set(_open_fragment FALSE)  # a fragment's function is open (continued may follow)
  foreach(_line IN LISTS _lines)
    math(EXPR _number "${_number} + 1")
    _restore(_line)
    if(_in_comment)
      if(_line MATCHES "^[ ]*-->[ ]*$")
        set(_in_comment FALSE)
      else()
        _append_line(_given)
      endif()
      continue()
    endif()
    if(_fence STREQUAL "")
      # A marker comment ends on the line right before its fence.
      set(_this_marker "${_marker}")
      if(NOT _marker STREQUAL "")
        set(_marker "")
        if(NOT _line MATCHES "^[ ]*```")
          string(APPEND _failures "  ${_rel}:${_number}: the line after <!-- snippet: "
            "${_this_marker} --> is not a code fence\n")
          set(_this_marker "")
        endif()
      endif()
      if(_line MATCHES "^[ ]*<!-- snippet: ([a-z]+)[ ]*(-->)?[ ]*$")
        set(_marker "${CMAKE_MATCH_1}")
        set(_closed "${CMAKE_MATCH_2}")
        set(_given "")
        if(NOT _marker MATCHES "^(fragment|continued)$")
          string(APPEND _failures "  ${_rel}:${_number}: unknown marker '${_marker}' (fragment "
            "or continued)\n")
        endif()
        if(_closed STREQUAL "")
          set(_in_comment TRUE)
        endif()
      elseif(_line MATCHES "^[ ]*```cpp[ ]*$")
        set(_fence cpp)
        set(_kind "${_this_marker}")
        set(_start ${_number})
        set(_block "")
        set(_program_block "")
        set(_block_includes "")
      elseif(_line MATCHES "^[ ]*```")
        set(_fence other)
      endif()
      continue()
    endif()
    if(NOT _line MATCHES "^[ ]*```[ ]*$")
      if(_fence STREQUAL "cpp")
        string(APPEND _program_block "${_line}\n")
        if(_line MATCHES "^[ ]*#[ ]*include")
          _append_line(_block_includes)
          set(_line "")  # keeps the numbering of the lines below
        endif()
        string(APPEND _block "${_line}\n")
      endif()
      continue()
    endif()
    # The end of a fence.
    if(_fence STREQUAL "cpp")
      math(EXPR _first "${_start} + 1")
      set(_where "${_rel}:${_first}")
      if(NOT STUDY AND _block_includes MATCHES "soaring/study/")
        string(APPEND _body "\n// ${_where}: left out (it needs the study's headers and CLI11)\n")
        math(EXPR _skipped "${_skipped} + 1")
        set(_fence "")
        set(_given "")
        continue()
      endif()
      math(EXPR _count "${_count} + 1")
      if(NOT _kind STREQUAL "continued" AND _open_fragment)
        string(APPEND _body "}\n}  // namespace\n")
        set(_open_fragment FALSE)
      endif()
      if(_kind STREQUAL "")
        # A whole program, as written (its #include lines in place).
        math(EXPR _programs "${_programs} + 1")
        set(_program_${_programs} "// ${_where}\n${_given}#line ${_first} \"${_rel}\"\n${_program_block}")
        set(_fence "")
        set(_given "")
        continue()
      endif()
      string(APPEND _includes "${_block_includes}")
      set(_code "${_given}#line ${_first} \"${_rel}\"\n${_block}")
      if(_kind STREQUAL "continued")
        if(NOT _open_fragment)
          string(APPEND _failures "  ${_where}: a continued block with no fragment before it in "
            "${_rel}\n")
        endif()
        string(APPEND _body "  // ${_where} (continued)\n${_code}")
      else()
        string(APPEND _body "\n// ${_where}\nnamespace soaring_doc_snippet_${_count} {\n")
        string(APPEND _body "void fragment() {\n${_code}")
        set(_open_fragment TRUE)
      endif()
    endif()
    set(_fence "")
    set(_given "")
  endforeach()
  if(_open_fragment)
    string(APPEND _body "}\n}  // namespace\n")
  endif()
  if(NOT _fence STREQUAL "" OR _in_comment)
    string(APPEND _failures "  ${_rel}: a code fence or a marker comment is not closed\n")
  endif()
  if(NOT _marker STREQUAL "")
    string(APPEND _failures "  ${_rel}: <!-- snippet: ${_marker} --> at the end of the file\n")
  endif()
endforeach()

if(_programs GREATER PROGRAMS)
  string(APPEND _failures "  ${_programs} whole programs, more than the ${PROGRAMS} translation "
    "units the build has for them (SOARING_DOC_PROGRAMS in tests/CMakeLists.txt)\n")
endif()
if(NOT _failures STREQUAL "")
  message(FATAL_ERROR "doc_snippets.cmake: bad code blocks:\n${_failures}")
endif()
if(_count EQUAL 0)
  message(FATAL_ERROR "doc_snippets.cmake: no ```cpp block found under ${SOURCE_DIR}")
endif()

# Writes a file only when its text changes, so that an edit elsewhere in
# the docs recompiles nothing.
function(_write_if_changed file text)
  set(_old "")
  if(EXISTS "${file}")
    file(READ "${file}" _old)
  endif()
  if(NOT _old STREQUAL text)
    file(WRITE "${file}" "${text}")
  endif()
endfunction()

set(_header "// Generated by tests/doc_snippets.cmake from the ```cpp blocks of README.md and\n")
string(APPEND _header "// docs/*.md; do not edit.\n")
math(EXPR _fragments "${_count} - ${_programs}")
_write_if_changed("${OUTPUT_DIR}/fragments.cpp"
  "${_header}// ${_fragments} fragments, ${_skipped} blocks left out.\n#include <soaring/soaring.hpp>\n${_includes}${_body}")
foreach(_k RANGE 1 ${PROGRAMS})
  if(_k GREATER _programs)
    set(_program_${_k} "// (no whole program for this slot)\n")
  endif()
  _write_if_changed("${OUTPUT_DIR}/program_${_k}.cpp" "${_header}${_program_${_k}}")
endforeach()
message(STATUS "doc_snippets.cmake: ${_count} C++ blocks of README.md and docs/*.md "
  "(${_fragments} fragments, ${_programs} whole programs) in ${OUTPUT_DIR}")
