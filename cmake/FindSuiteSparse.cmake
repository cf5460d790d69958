# FindSuiteSparse: Debian's SuiteSparse 5.12 ships no CMake config; this finds UMFPACK and friends.
# Provides SuiteSparse::umfpack (with amd, cholmod, suitesparseconfig) and SuiteSparse_INCLUDE_DIR.
# The include folder itself goes on the path: Eigen's UmfPackSupport includes <umfpack.h>.
find_path(SuiteSparse_INCLUDE_DIR umfpack.h PATH_SUFFIXES suitesparse)
foreach(lib umfpack amd cholmod suitesparseconfig)
  find_library(SuiteSparse_${lib}_LIBRARY ${lib})
endforeach()
include(FindPackageHandleStandardArgs)
find_package_handle_standard_args(SuiteSparse REQUIRED_VARS SuiteSparse_INCLUDE_DIR
  SuiteSparse_umfpack_LIBRARY SuiteSparse_amd_LIBRARY SuiteSparse_cholmod_LIBRARY
  SuiteSparse_suitesparseconfig_LIBRARY)
if(SuiteSparse_FOUND)
  foreach(lib suitesparseconfig amd cholmod umfpack)
    if(NOT TARGET SuiteSparse::${lib})
      add_library(SuiteSparse::${lib} UNKNOWN IMPORTED)
      set_target_properties(SuiteSparse::${lib} PROPERTIES IMPORTED_LOCATION "${SuiteSparse_${lib}_LIBRARY}"
        INTERFACE_INCLUDE_DIRECTORIES "${SuiteSparse_INCLUDE_DIR}")
    endif()
  endforeach()
  set_property(TARGET SuiteSparse::amd PROPERTY INTERFACE_LINK_LIBRARIES SuiteSparse::suitesparseconfig)
  set_property(TARGET SuiteSparse::cholmod PROPERTY INTERFACE_LINK_LIBRARIES SuiteSparse::suitesparseconfig)
  set_property(TARGET SuiteSparse::umfpack PROPERTY INTERFACE_LINK_LIBRARIES
    SuiteSparse::amd SuiteSparse::cholmod SuiteSparse::suitesparseconfig)
endif()
mark_as_advanced(SuiteSparse_INCLUDE_DIR)
