# FindSuiteSparse: SuiteSparseQR (SPQR), CHOLMOD and SuiteSparse_config, with the BLAS and LAPACK
# they need. Debian 12's libsuitesparse-dev ships neither a CMake config nor a pkg-config file.
#
#   find_package(SuiteSparse [REQUIRED] [COMPONENTS SPQR CHOLMOD])
#
# Defines SuiteSparse_FOUND, SuiteSparse_<C>_FOUND and the imported targets SuiteSparse::Config,
# SuiteSparse::CHOLMOD and SuiteSparse::SPQR (each linking what it depends on).

include(FindPackageHandleStandardArgs)
include(CMakeFindDependencyMacro)

find_path(SuiteSparse_INCLUDE_DIR NAMES SuiteSparse_config.h PATH_SUFFIXES suitesparse)
find_library(SuiteSparse_Config_LIBRARY NAMES suitesparseconfig)
find_library(SuiteSparse_CHOLMOD_LIBRARY NAMES cholmod)
find_library(SuiteSparse_SPQR_LIBRARY NAMES spqr)
find_path(SuiteSparse_SPQR_INCLUDE_DIR NAMES SuiteSparseQR.hpp PATH_SUFFIXES suitesparse)
find_path(SuiteSparse_CHOLMOD_INCLUDE_DIR NAMES cholmod.h PATH_SUFFIXES suitesparse)
mark_as_advanced(SuiteSparse_INCLUDE_DIR SuiteSparse_Config_LIBRARY SuiteSparse_CHOLMOD_LIBRARY
                 SuiteSparse_SPQR_LIBRARY SuiteSparse_SPQR_INCLUDE_DIR
                 SuiteSparse_CHOLMOD_INCLUDE_DIR)

if(NOT SuiteSparse_FIND_COMPONENTS)
  set(SuiteSparse_FIND_COMPONENTS SPQR CHOLMOD)
endif()
foreach(component IN ITEMS CHOLMOD SPQR)
  if(SuiteSparse_${component}_LIBRARY AND SuiteSparse_${component}_INCLUDE_DIR)
    set(SuiteSparse_${component}_FOUND TRUE)
  else()
    set(SuiteSparse_${component}_FOUND FALSE)
  endif()
endforeach()

find_dependency(BLAS)
find_dependency(LAPACK)

find_package_handle_standard_args(SuiteSparse
  REQUIRED_VARS SuiteSparse_INCLUDE_DIR SuiteSparse_Config_LIBRARY
  HANDLE_COMPONENTS)

if(SuiteSparse_FOUND AND NOT TARGET SuiteSparse::Config)
  add_library(SuiteSparse::Config UNKNOWN IMPORTED)
  set_target_properties(SuiteSparse::Config PROPERTIES
    IMPORTED_LOCATION "${SuiteSparse_Config_LIBRARY}"
    INTERFACE_INCLUDE_DIRECTORIES "${SuiteSparse_INCLUDE_DIR}")
  if(SuiteSparse_CHOLMOD_FOUND)
    add_library(SuiteSparse::CHOLMOD UNKNOWN IMPORTED)
    set_target_properties(SuiteSparse::CHOLMOD PROPERTIES
      IMPORTED_LOCATION "${SuiteSparse_CHOLMOD_LIBRARY}"
      INTERFACE_INCLUDE_DIRECTORIES "${SuiteSparse_CHOLMOD_INCLUDE_DIR}"
      INTERFACE_LINK_LIBRARIES "SuiteSparse::Config;LAPACK::LAPACK;BLAS::BLAS")
  endif()
  if(SuiteSparse_SPQR_FOUND AND SuiteSparse_CHOLMOD_FOUND)
    add_library(SuiteSparse::SPQR UNKNOWN IMPORTED)
    set_target_properties(SuiteSparse::SPQR PROPERTIES
      IMPORTED_LOCATION "${SuiteSparse_SPQR_LIBRARY}"
      INTERFACE_INCLUDE_DIRECTORIES "${SuiteSparse_SPQR_INCLUDE_DIR}"
      INTERFACE_LINK_LIBRARIES "SuiteSparse::CHOLMOD;SuiteSparse::Config;LAPACK::LAPACK;BLAS::BLAS")
  endif()
endif()
