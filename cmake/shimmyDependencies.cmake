# What libshimmy is built with and what libshimmy.a needs at link time, found the same way by
# the build (CMakeLists.txt) and by an installed shimmyConfig.cmake. Defines the imported targets
# PkgConfig::INIH, PkgConfig::CJSON, PkgConfig::MINIZIP, OpenMP::OpenMP_C, shimmy_deps::sundials and
# shimmy_deps::m, and for the build alone (SHIMMY_BUILDING: the header of LAPACKE, which the
# library opens at run time, src/lapack.c) PkgConfig::LAPACKE. Never fails by itself: on a missing piece it sets
# shimmy_dependency_error to a message for the includer to report.
set(shimmy_dependency_error "")

find_package(PkgConfig QUIET)
if(NOT PKG_CONFIG_FOUND)
  string(APPEND shimmy_dependency_error "pkg-config not found (Debian: pkg-config). ")
else()
  set(_shimmy_pcs "INIH|inih|libinih-dev" "CJSON|libcjson|libcjson-dev"
                  "MINIZIP|minizip|libminizip-dev")
  if(SHIMMY_BUILDING)
    list(APPEND _shimmy_pcs "LAPACKE|lapacke|liblapacke-dev")
  endif()
  foreach(_shimmy_entry IN LISTS _shimmy_pcs)
    string(REPLACE "|" ";" _shimmy_pc "${_shimmy_entry}")
    list(GET _shimmy_pc 0 _shimmy_prefix)
    list(GET _shimmy_pc 1 _shimmy_module)
    list(GET _shimmy_pc 2 _shimmy_debian)
    if(NOT TARGET PkgConfig::${_shimmy_prefix})
      pkg_check_modules(${_shimmy_prefix} QUIET IMPORTED_TARGET ${_shimmy_module})
    endif()
    if(NOT TARGET PkgConfig::${_shimmy_prefix})
      string(APPEND shimmy_dependency_error
             "pkg-config module ${_shimmy_module} not found (Debian: ${_shimmy_debian}). ")
    endif()
  endforeach()
endif()

if(NOT TARGET OpenMP::OpenMP_C)
  find_package(OpenMP QUIET COMPONENTS C)
endif()
if(NOT TARGET OpenMP::OpenMP_C)
  string(APPEND shimmy_dependency_error "OpenMP for C not found (Debian: gcc, libgomp1). ")
endif()

# SUNDIALS: the CVODE calls are those of the 6.x API (SUNContext_Create(NULL, ...), ...);
# 5.x lacks them and 7.x changed them, so any other major version is refused here, with the
# version found, rather than failing later in the compiler.
find_path(SHIMMY_SUNDIALS_INCLUDE_DIR sundials/sundials_config.h)
find_path(SHIMMY_CVODE_INCLUDE_DIR cvode/cvode.h HINTS ${SHIMMY_SUNDIALS_INCLUDE_DIR})
set(shimmy_sundials_version "")
if(SHIMMY_SUNDIALS_INCLUDE_DIR)
  file(STRINGS "${SHIMMY_SUNDIALS_INCLUDE_DIR}/sundials/sundials_config.h" _shimmy_sundials_lines
       REGEX "^#define SUNDIALS_VERSION_(MAJOR|MINOR|PATCH) +[0-9]+")
  foreach(_shimmy_part MAJOR MINOR PATCH)
    set(_shimmy_sundials_${_shimmy_part} "")
    foreach(_shimmy_line IN LISTS _shimmy_sundials_lines)
      if(_shimmy_line MATCHES "^#define SUNDIALS_VERSION_${_shimmy_part} +([0-9]+)")
        set(_shimmy_sundials_${_shimmy_part} "${CMAKE_MATCH_1}")
      endif()
    endforeach()
  endforeach()
  set(shimmy_sundials_version
      "${_shimmy_sundials_MAJOR}.${_shimmy_sundials_MINOR}.${_shimmy_sundials_PATCH}")
endif()
if(NOT SHIMMY_SUNDIALS_INCLUDE_DIR OR NOT SHIMMY_CVODE_INCLUDE_DIR)
  string(APPEND shimmy_dependency_error
         "shimmy needs the SUNDIALS 6 API (Debian 12: libsundials-dev 6.4.1); found no "
         "sundials/sundials_config.h and cvode/cvode.h. ")
elseif(NOT _shimmy_sundials_MAJOR STREQUAL "6")
  if(_shimmy_sundials_MAJOR STREQUAL "")
    set(shimmy_sundials_version "no SUNDIALS_VERSION_MAJOR")
  endif()
  string(APPEND shimmy_dependency_error
         "shimmy needs the SUNDIALS 6 API (Debian 12: libsundials-dev 6.4.1); found "
         "${shimmy_sundials_version} in ${SHIMMY_SUNDIALS_INCLUDE_DIR}/sundials/sundials_config.h. ")
endif()
set(_shimmy_sundials_libs "")
foreach(_shimmy_lib IN ITEMS cvode nvecserial sunlinsoldense sunmatrixdense)
  string(TOUPPER ${_shimmy_lib} _shimmy_upper)
  find_library(SHIMMY_SUNDIALS_${_shimmy_upper}_LIBRARY sundials_${_shimmy_lib})
  if(SHIMMY_SUNDIALS_${_shimmy_upper}_LIBRARY)
    list(APPEND _shimmy_sundials_libs "${SHIMMY_SUNDIALS_${_shimmy_upper}_LIBRARY}")
  else()
    string(APPEND shimmy_dependency_error
           "library sundials_${_shimmy_lib} not found (Debian: libsundials-dev). ")
  endif()
endforeach()
if(NOT TARGET shimmy_deps::sundials AND shimmy_dependency_error STREQUAL "")
  add_library(shimmy_deps::sundials INTERFACE IMPORTED)
  set_target_properties(shimmy_deps::sundials PROPERTIES
    INTERFACE_INCLUDE_DIRECTORIES "${SHIMMY_CVODE_INCLUDE_DIR}"
    INTERFACE_LINK_LIBRARIES "${_shimmy_sundials_libs}")
endif()

find_library(SHIMMY_M_LIBRARY m)
if(NOT TARGET shimmy_deps::m)
  add_library(shimmy_deps::m INTERFACE IMPORTED)
  if(SHIMMY_M_LIBRARY)
    set_target_properties(shimmy_deps::m PROPERTIES INTERFACE_LINK_LIBRARIES "${SHIMMY_M_LIBRARY}")
  endif()
endif()
