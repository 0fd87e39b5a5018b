# FindFFTW3.cmake -- find FFTW 3 (double and single precision: fftw3 and
# fftw3f, both in Debian's libfftw3-dev) through pkg-config.
#
# FFTW's own CMake package files are broken on Debian (FFTW3Config.cmake is
# not shipped for the autotools build, or points at missing files), so soaring
# ships this pkg-config based module and installs it beside soaringConfig.cmake.
#
# Result variables:
#   FFTW3_FOUND          TRUE if fftw3 was found
#   FFTW3_VERSION        version reported by pkg-config (e.g. 3.3.10)
#   FFTW3_INCLUDE_DIRS   include directories (may be empty: /usr/include)
#   FFTW3_LIBRARIES      libraries to link (full paths; fftw3 and fftw3f)
#
# Imported target:
#   FFTW3::fftw3         INTERFACE IMPORTED target wrapping PkgConfig::FFTW3 and
#                        PkgConfig::FFTW3F (the lattice's float transforms)
#
# Honours find_package(FFTW3 [version] [REQUIRED] [QUIET]).

include(FindPackageHandleStandardArgs)

if(FFTW3_FIND_QUIETLY)
  set(_fftw3_quiet QUIET)
else()
  set(_fftw3_quiet "")
endif()

find_package(PkgConfig ${_fftw3_quiet})

if(PkgConfig_FOUND)
  # Not REQUIRED here: find_package_handle_standard_args below turns a miss
  # into a clear error when the caller asked for REQUIRED.
  pkg_check_modules(FFTW3 ${_fftw3_quiet} IMPORTED_TARGET fftw3)
  pkg_check_modules(FFTW3F ${_fftw3_quiet} IMPORTED_TARGET fftw3f)
endif()

if(FFTW3_FOUND AND FFTW3F_FOUND)
  # *_LINK_LIBRARIES hold full paths resolved by pkg_check_modules.
  set(FFTW3_LIBRARIES "${FFTW3_LINK_LIBRARIES};${FFTW3F_LINK_LIBRARIES}")
else()
  set(FFTW3_LIBRARIES "")
endif()

set(_fftw3_reason "")
if(NOT PkgConfig_FOUND)
  set(_fftw3_reason "pkg-config was not found (apt-get install pkg-config).")
elseif(NOT FFTW3_FOUND)
  set(_fftw3_reason "pkg-config has no module 'fftw3' (apt-get install libfftw3-dev).")
elseif(NOT FFTW3F_FOUND)
  set(_fftw3_reason "pkg-config has no module 'fftw3f' (apt-get install libfftw3-dev).")
endif()

find_package_handle_standard_args(FFTW3
  REQUIRED_VARS FFTW3_LIBRARIES
  VERSION_VAR FFTW3_VERSION
  REASON_FAILURE_MESSAGE "${_fftw3_reason}")

if(FFTW3_FOUND AND TARGET PkgConfig::FFTW3 AND TARGET PkgConfig::FFTW3F
   AND NOT TARGET FFTW3::fftw3)
  add_library(FFTW3::fftw3 INTERFACE IMPORTED)
  set_target_properties(FFTW3::fftw3 PROPERTIES
    INTERFACE_LINK_LIBRARIES "PkgConfig::FFTW3;PkgConfig::FFTW3F")
endif()

unset(_fftw3_quiet)
unset(_fftw3_reason)
