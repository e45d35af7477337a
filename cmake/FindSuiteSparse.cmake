# FindSuiteSparse: SPQR and CHOLMOD from SuiteSparse 5.x, which ships no CMake package.
# Defines SuiteSparse_FOUND and the imported targets SuiteSparse::SPQR and SuiteSparse::CHOLMOD.
find_path(SuiteSparse_INCLUDE_DIR SuiteSparseQR.hpp PATH_SUFFIXES suitesparse)
find_library(SuiteSparse_SPQR_LIBRARY spqr)
find_library(SuiteSparse_CHOLMOD_LIBRARY cholmod)
find_library(SuiteSparse_CONFIG_LIBRARY suitesparseconfig)

include(FindPackageHandleStandardArgs)
find_package_handle_standard_args(SuiteSparse
  REQUIRED_VARS SuiteSparse_INCLUDE_DIR SuiteSparse_SPQR_LIBRARY SuiteSparse_CHOLMOD_LIBRARY
                SuiteSparse_CONFIG_LIBRARY)

if(SuiteSparse_FOUND)
  if(NOT TARGET SuiteSparse::CHOLMOD)
    add_library(SuiteSparse::CHOLMOD UNKNOWN IMPORTED)
    set_target_properties(SuiteSparse::CHOLMOD PROPERTIES
      IMPORTED_LOCATION "${SuiteSparse_CHOLMOD_LIBRARY}"
      INTERFACE_INCLUDE_DIRECTORIES "${SuiteSparse_INCLUDE_DIR}"
      INTERFACE_LINK_LIBRARIES "${SuiteSparse_CONFIG_LIBRARY}")
  endif()
  if(NOT TARGET SuiteSparse::SPQR)
    add_library(SuiteSparse::SPQR UNKNOWN IMPORTED)
    set_target_properties(SuiteSparse::SPQR PROPERTIES
      IMPORTED_LOCATION "${SuiteSparse_SPQR_LIBRARY}"
      INTERFACE_INCLUDE_DIRECTORIES "${SuiteSparse_INCLUDE_DIR}"
      INTERFACE_LINK_LIBRARIES "SuiteSparse::CHOLMOD")
  endif()
endif()
mark_as_advanced(SuiteSparse_INCLUDE_DIR SuiteSparse_SPQR_LIBRARY SuiteSparse_CHOLMOD_LIBRARY
                 SuiteSparse_CONFIG_LIBRARY)
