# FindRandom123.cmake -- find the header-only Random123 library (Philox).
#
# Random123 ships headers only (Debian: librandom123-dev, <Random123/philox.h>)
# and no CMake or pkg-config files, so soaring ships this module and installs
# it beside soaringConfig.cmake.
#
# Result variables:
#   Random123_FOUND        TRUE if <Random123/philox.h> was found
#   Random123_INCLUDE_DIR  directory containing Random123/philox.h (cache)
#
# Imported target:
#   Random123::Random123   INTERFACE IMPORTED target (include dir set only if
#                          it is not one of the compiler's implicit ones, so
#                          that /usr/include never becomes -isystem)

include(FindPackageHandleStandardArgs)

find_path(Random123_INCLUDE_DIR
  NAMES Random123/philox.h
  DOC "Directory containing Random123/philox.h")
mark_as_advanced(Random123_INCLUDE_DIR)

find_package_handle_standard_args(Random123
  REQUIRED_VARS Random123_INCLUDE_DIR
  REASON_FAILURE_MESSAGE
    "<Random123/philox.h> not found: install librandom123-dev, or set Random123_INCLUDE_DIR.")

if(Random123_FOUND AND NOT TARGET Random123::Random123)
  add_library(Random123::Random123 INTERFACE IMPORTED)
  if(NOT Random123_INCLUDE_DIR IN_LIST CMAKE_CXX_IMPLICIT_INCLUDE_DIRECTORIES)
    set_target_properties(Random123::Random123 PROPERTIES
      INTERFACE_INCLUDE_DIRECTORIES "${Random123_INCLUDE_DIR}")
  endif()
endif()
