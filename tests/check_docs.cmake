# check_docs.cmake -- keeps the repository self-contained (ctest: docs.self_contained).
#
#   cmake -DSOURCE_DIR=<repository root> -P tests/check_docs.cmake
#
# (a) No file under include/, docs/, examples/, tests/, bench/, cmake/, nor
#     README.md or the top-level CMakeLists.txt, cites the design briefing
#     documents that are not part of the repository: the upper-case word
#     S-P-E-C (as a whole word only: doctest's TEST_ + S-P-E-C variable is fine) and the
#     file name D-E-S-I-G-N.md. The model they described is docs/model.md.
#     The patterns below are spelled with character classes so that this
#     script does not match itself.
# (b) Every relative Markdown link or image, `](path)` or `](path#anchor)`, in
#     README.md and docs/*.md points to an existing file, and an anchor points
#     to a heading of the target Markdown file (GitHub's slug: lower case,
#     punctuation removed, spaces to hyphens). Links to URLs are not checked.
#
# Fails (FATAL_ERROR) listing every offending file and line.

cmake_minimum_required(VERSION 3.20)

if(NOT SOURCE_DIR)
  message(FATAL_ERROR "check_docs.cmake: pass -DSOURCE_DIR=<repository root>")
endif()
get_filename_component(SOURCE_DIR "${SOURCE_DIR}" ABSOLUTE)

set(_word_pattern "[^A-Za-z0-9_]SP[E]C[^A-Za-z0-9_]")
set(_file_pattern "DESIG[N][.]md")
set(_text_extensions .hpp .h .cpp .cc .md .txt .cmake .in .py .toml .json .csv .log .sh)

set(_failures "")

# The lines of a file as a CMake list. ';', '[' and ']' are swapped for
# control characters first (CMake lists split at ';' and do not split inside
# square brackets); _restore() turns one line back.
string(ASCII 1 _semicolon)
string(ASCII 2 _open)
string(ASCII 3 _close)
function(_read_lines file out)
  file(READ "${file}" _text)
  string(REPLACE ";" "${_semicolon}" _text "${_text}")
  string(REPLACE "[" "${_open}" _text "${_text}")
  string(REPLACE "]" "${_close}" _text "${_text}")
  string(REPLACE "\n" ";" _text "${_text}")
  set(${out} "${_text}" PARENT_SCOPE)
endfunction()
macro(_restore var)
  string(REPLACE "${_semicolon}" ";" ${var} "${${var}}")
  string(REPLACE "${_open}" "[" ${var} "${${var}}")
  string(REPLACE "${_close}" "]" ${var} "${${var}}")
endmacro()

# ---- (a) citations of documents outside the repository ----------------------
set(_files "${SOURCE_DIR}/README.md" "${SOURCE_DIR}/CMakeLists.txt")
foreach(_dir IN ITEMS include docs examples tests bench cmake)
  file(GLOB_RECURSE _found LIST_DIRECTORIES false "${SOURCE_DIR}/${_dir}/*")
  list(APPEND _files ${_found})
endforeach()

set(_checked 0)
foreach(_file IN LISTS _files)
  get_filename_component(_ext "${_file}" LAST_EXT)
  string(TOLOWER "${_ext}" _ext)
  if(NOT _ext IN_LIST _text_extensions)
    continue()
  endif()
  math(EXPR _checked "${_checked} + 1")
  file(READ "${_file}" _content)
  # Pad so that a word at the very start or end of the file is seen too.
  set(_content "\n${_content}\n")
  if(NOT _content MATCHES "${_word_pattern}" AND NOT _content MATCHES "${_file_pattern}")
    continue()
  endif()
  # Report the offending lines.
  file(RELATIVE_PATH _rel "${SOURCE_DIR}" "${_file}")
  _read_lines("${_file}" _file_lines)
  set(_number 0)
  foreach(_line IN LISTS _file_lines)
    math(EXPR _number "${_number} + 1")
    _restore(_line)
    set(_padded " ${_line} ")
    if(_padded MATCHES "${_word_pattern}" OR _padded MATCHES "${_file_pattern}")
      string(APPEND _failures "  ${_rel}:${_number}: cites a document outside the repository: ${_line}\n")
    endif()
  endforeach()
endforeach()

if(_checked LESS 50)
  message(FATAL_ERROR "check_docs.cmake: only ${_checked} text files found under ${SOURCE_DIR}; wrong SOURCE_DIR?")
endif()

# ---- (b) relative Markdown links --------------------------------------------

# Slugs of the headings of a Markdown file (outside fenced code blocks).
# Code fences of a Markdown file: in_fence (a variable, FALSE at the start)
# follows the ``` lines; skip is TRUE for a fence line or a line inside one.
macro(_skip_fenced line_var in_fence skip)
  set(${skip} ${${in_fence}})
  if(${line_var} MATCHES "^[ ]*```")
    if(${in_fence})
      set(${in_fence} FALSE)
    else()
      set(${in_fence} TRUE)
    endif()
    set(${skip} TRUE)
  endif()
endmacro()

function(_markdown_anchors file out)
  _read_lines("${file}" _text_lines)
  set(_anchors "")
  set(_in_fence FALSE)
  foreach(_line IN LISTS _text_lines)
    _restore(_line)
    _skip_fenced(_line _in_fence _skip)
    if(_skip)
      continue()
    endif()
    if(_line MATCHES "^#+[ ]+(.*)$")
      string(STRIP "${CMAKE_MATCH_1}" _title)
      string(TOLOWER "${_title}" _slug)
      string(REGEX REPLACE "[^a-z0-9 _-]" "" _slug "${_slug}")
      string(REPLACE " " "-" _slug "${_slug}")
      list(APPEND _anchors "${_slug}")
    endif()
  endforeach()
  set(${out} "${_anchors}" PARENT_SCOPE)
endfunction()

file(GLOB _markdown "${SOURCE_DIR}/docs/*.md")
list(APPEND _markdown "${SOURCE_DIR}/README.md")
set(_links 0)
foreach(_md IN LISTS _markdown)
  get_filename_component(_md_dir "${_md}" DIRECTORY)
  file(RELATIVE_PATH _rel "${SOURCE_DIR}" "${_md}")
  _read_lines("${_md}" _text_lines)
  set(_number 0)
  set(_in_fence FALSE)
  foreach(_line IN LISTS _text_lines)
    math(EXPR _number "${_number} + 1")
    _restore(_line)
    _skip_fenced(_line _in_fence _skip)
    if(_skip)
      continue()
    endif()
    # One link after the other (not a list: a target may hold brackets).
    set(_rest "${_line}")
    while(_rest MATCHES "\\]\\(([^) ]+)\\)(.*)$")
      set(_target "${CMAKE_MATCH_1}")
      set(_rest "${CMAKE_MATCH_2}")
      if(_target MATCHES "^[a-zA-Z][a-zA-Z0-9+.-]*:")  # http:, https:, mailto:
        continue()
      endif()
      math(EXPR _links "${_links} + 1")
      set(_path "${_target}")
      set(_anchor "")
      if(_target MATCHES "^([^#]*)#(.*)$")
        set(_path "${CMAKE_MATCH_1}")
        set(_anchor "${CMAKE_MATCH_2}")
      endif()
      if(_path STREQUAL "")
        set(_resolved "${_md}")
      elseif(IS_ABSOLUTE "${_path}")
        string(APPEND _failures "  ${_rel}:${_number}: absolute link ${_target}\n")
        continue()
      else()
        get_filename_component(_resolved "${_md_dir}/${_path}" ABSOLUTE)
      endif()
      if(NOT EXISTS "${_resolved}")
        string(APPEND _failures "  ${_rel}:${_number}: link to a missing file: ${_target}\n")
        continue()
      endif()
      if(NOT _anchor STREQUAL "" AND _resolved MATCHES "[.]md$")
        _markdown_anchors("${_resolved}" _anchors)
        if(NOT _anchor IN_LIST _anchors)
          string(APPEND _failures "  ${_rel}:${_number}: link to a missing heading: ${_target}\n")
        endif()
      endif()
    endwhile()
  endforeach()
endforeach()

if(NOT _failures STREQUAL "")
  message(FATAL_ERROR "check_docs.cmake: the repository is not self-contained:\n${_failures}")
endif()
message(STATUS "check_docs.cmake: ${_checked} files free of outside citations, ${_links} relative Markdown links resolve")
