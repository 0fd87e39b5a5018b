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
# (c) Every citation of a section, `docs/<file>.md#<anchor>` or
#     `<file>.md#<anchor>`, in the text files under include/, apps/, python/,
#     examples/, bench/ and tests/ (code comments, help strings, tests)
#     names an existing file and one of its headings, by the slug rule of
#     (b). A path with a '/' is relative to the repository root; a bare file
#     name is docs/<file>.md, or <file>.md at the root (README.md).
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

include("${CMAKE_CURRENT_LIST_DIR}/markdown.cmake")  # _read_lines, _markdown_anchors, ...

# The text files (by their extension) under the directories ARGN of
# SOURCE_DIR.
function(_text_files out)
  set(_all "")
  foreach(_dir IN LISTS ARGN)
    file(GLOB_RECURSE _found LIST_DIRECTORIES false "${SOURCE_DIR}/${_dir}/*")
    foreach(_file IN LISTS _found)
      get_filename_component(_ext "${_file}" LAST_EXT)
      string(TOLOWER "${_ext}" _ext)
      if(_ext IN_LIST _text_extensions)
        list(APPEND _all "${_file}")
      endif()
    endforeach()
  endforeach()
  set(${out} "${_all}" PARENT_SCOPE)
endfunction()

# ---- (a) citations of documents outside the repository ----------------------
_text_files(_files include docs examples tests bench cmake)
list(APPEND _files "${SOURCE_DIR}/README.md" "${SOURCE_DIR}/CMakeLists.txt")
list(LENGTH _files _checked)
foreach(_file IN LISTS _files)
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

# ---- (c) sections cited in code ----------------------------------------------
_text_files(_code_files include apps python examples bench tests)
set(_citations 0)
foreach(_file IN LISTS _code_files)
  file(READ "${_file}" _content)
  string(REGEX MATCHALL "[A-Za-z0-9_./-]*[.]md#[A-Za-z0-9_-]+" _found "${_content}")
  if(NOT _found)
    continue()
  endif()
  file(RELATIVE_PATH _rel "${SOURCE_DIR}" "${_file}")
  list(LENGTH _found _n)
  math(EXPR _citations "${_citations} + ${_n}")
  list(REMOVE_DUPLICATES _found)
  foreach(_citation IN LISTS _found)
    string(REGEX MATCH "^(.*)#(.*)$" _parts "${_citation}")
    set(_cited "${CMAKE_MATCH_1}")
    set(_anchor "${CMAKE_MATCH_2}")
    if(_cited MATCHES "/")
      set(_candidates "${SOURCE_DIR}/${_cited}")
    else()
      set(_candidates "${SOURCE_DIR}/docs/${_cited}" "${SOURCE_DIR}/${_cited}")
    endif()
    set(_resolved "")
    foreach(_candidate IN LISTS _candidates)
      if(EXISTS "${_candidate}" AND _resolved STREQUAL "")
        set(_resolved "${_candidate}")
      endif()
    endforeach()
    set(_problem "")
    if(_resolved STREQUAL "")
      set(_problem "a missing file")
    else()
      # The anchors of each cited file, read once.
      string(MAKE_C_IDENTIFIER "${_resolved}" _key)
      if(NOT DEFINED _anchors_of_${_key})
        _markdown_anchors("${_resolved}" _anchors_of_${_key})
      endif()
      if(NOT _anchor IN_LIST _anchors_of_${_key})
        set(_problem "a missing heading")
      endif()
    endif()
    if(NOT _problem STREQUAL "")
      # Reported at its first line in the file.
      string(FIND "${_content}" "${_citation}" _at)
      string(SUBSTRING "${_content}" 0 ${_at} _before)
      string(REGEX MATCHALL "\n" _newlines "${_before}")
      list(LENGTH _newlines _number)
      math(EXPR _number "${_number} + 1")
      string(APPEND _failures "  ${_rel}:${_number}: cites ${_problem}: ${_citation}\n")
    endif()
  endforeach()
endforeach()

if(NOT _failures STREQUAL "")
  message(FATAL_ERROR "check_docs.cmake: the repository is not self-contained:\n${_failures}")
endif()
message(STATUS "check_docs.cmake: ${_checked} files free of outside citations, ${_links} relative "
  "Markdown links and ${_citations} sections cited in code resolve")
