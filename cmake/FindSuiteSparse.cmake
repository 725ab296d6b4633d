# FindSuiteSparse
# ---------------
# Debian 12 ships SuiteSparse 5.x without CMake package files, so this module finds
# the headers and libraries itself.
#
#   find_package(SuiteSparse [REQUIRED] [COMPONENTS cholmod umfpack ...])
#
# Always finds SuiteSparse_config. Imported targets:
#   SuiteSparse::config            (SuiteSparse_config)
#   SuiteSparse::<component>       (for each requested component, e.g. SuiteSparse::cholmod)
# Variables: SuiteSparse_FOUND, SuiteSparse_INCLUDE_DIR, SuiteSparse_<component>_LIBRARY,
#            SuiteSparse_VERSION.
include(FindPackageHandleStandardArgs)

find_path(SuiteSparse_INCLUDE_DIR NAMES SuiteSparse_config.h
          PATH_SUFFIXES suitesparse include/suitesparse)
find_library(SuiteSparse_config_LIBRARY NAMES suitesparseconfig)

if(SuiteSparse_INCLUDE_DIR AND EXISTS "${SuiteSparse_INCLUDE_DIR}/SuiteSparse_config.h")
  file(STRINGS "${SuiteSparse_INCLUDE_DIR}/SuiteSparse_config.h" _ss_ver
       REGEX "^#define SUITESPARSE_(MAIN|SUB)_VERSION[ \t]+[0-9]+")
  string(REGEX REPLACE ".*MAIN_VERSION[ \t]+([0-9]+).*" "\\1" _ss_major "${_ss_ver}")
  string(REGEX REPLACE ".*SUB_VERSION[ \t]+([0-9]+).*" "\\1" _ss_minor "${_ss_ver}")
  set(SuiteSparse_VERSION "${_ss_major}.${_ss_minor}")
endif()

set(_ss_required_vars SuiteSparse_INCLUDE_DIR SuiteSparse_config_LIBRARY)
foreach(_comp IN LISTS SuiteSparse_FIND_COMPONENTS)
  find_library(SuiteSparse_${_comp}_LIBRARY NAMES ${_comp})
  if(SuiteSparse_${_comp}_LIBRARY)
    set(SuiteSparse_${_comp}_FOUND TRUE)
  else()
    set(SuiteSparse_${_comp}_FOUND FALSE)
  endif()
endforeach()

find_package_handle_standard_args(SuiteSparse
  REQUIRED_VARS ${_ss_required_vars}
  VERSION_VAR SuiteSparse_VERSION
  HANDLE_COMPONENTS)

if(SuiteSparse_FOUND)
  if(NOT TARGET SuiteSparse::config)
    add_library(SuiteSparse::config UNKNOWN IMPORTED)
    set_target_properties(SuiteSparse::config PROPERTIES
      IMPORTED_LOCATION "${SuiteSparse_config_LIBRARY}"
      INTERFACE_INCLUDE_DIRECTORIES "${SuiteSparse_INCLUDE_DIR}")
  endif()
  foreach(_comp IN LISTS SuiteSparse_FIND_COMPONENTS)
    if(SuiteSparse_${_comp}_FOUND AND NOT TARGET SuiteSparse::${_comp})
      add_library(SuiteSparse::${_comp} UNKNOWN IMPORTED)
      set_target_properties(SuiteSparse::${_comp} PROPERTIES
        IMPORTED_LOCATION "${SuiteSparse_${_comp}_LIBRARY}"
        INTERFACE_INCLUDE_DIRECTORIES "${SuiteSparse_INCLUDE_DIR}"
        INTERFACE_LINK_LIBRARIES SuiteSparse::config)
    endif()
  endforeach()
endif()
mark_as_advanced(SuiteSparse_INCLUDE_DIR SuiteSparse_config_LIBRARY)
