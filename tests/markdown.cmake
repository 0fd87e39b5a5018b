# markdown.cmake -- helpers of the scripts that read the repository's text
# files line by line (tests/check_docs.cmake, tests/doc_snippets.cmake);
# include() it.
#
#   _read_lines(file out)            the lines of a file as a CMake list
#   _restore(var)                    one such line back as it is in the file
#   _skip_fenced(line in_fence skip) Markdown code fences
#   _markdown_anchors(file out)      the anchors of a Markdown file's headings

# CMake lists split at ';' (unless escaped by a backslash) and do not split
# inside square brackets: ';', '[', ']' and '\' are swapped for control
# characters first, and _restore() turns one line back.
string(ASCII 1 _semicolon)
string(ASCII 2 _open)
string(ASCII 3 _close)
string(ASCII 4 _backslash)
function(_read_lines file out)
  file(READ "${file}" _text)
  string(REPLACE "\\" "${_backslash}" _text "${_text}")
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
  string(REPLACE "${_backslash}" "\\" ${var} "${${var}}")
endmacro()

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

# Slugs of the headings of a Markdown file (outside fenced code blocks), by
# GitHub's rule: lower case, punctuation removed, spaces to hyphens.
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
