# The FMU tests: tests/test_fmu.c (FMI 2.0) and tests/test_fmu3.c (FMI 3.0, which also loads the
# FMI 2.0 twin of each FMU), through the project's own importers, tests/fmi_import.c and
# tests/fmi3_import.c with tests/fmi_common.c: they unzip with minizip (Debian:
# libminizip-dev), read modelDescription.xml with libxml2 (libxml2-dev) and dlopen the FMU's
# binary; their Model Exchange loops integrate with CVODE (tests/fmu_testing.c). Included by
# CMakeLists.txt after the loop over tests/test_*.c, which made the targets (linked to shimmy,
# registered with SHIMMY_BIN and SHIMMY_SOURCE_DIR).
find_package(PkgConfig REQUIRED)
if(NOT TARGET PkgConfig::LIBXML2)
  pkg_check_modules(LIBXML2 REQUIRED IMPORTED_TARGET libxml-2.0)
endif()
if(NOT TARGET PkgConfig::MINIZIP)
  pkg_check_modules(MINIZIP REQUIRED IMPORTED_TARGET minizip)
endif()

target_sources(test_fmu3 PRIVATE ${CMAKE_SOURCE_DIR}/tests/fmi3_import.c)
foreach(t test_fmu test_fmu3)
  target_sources(${t} PRIVATE ${CMAKE_SOURCE_DIR}/tests/fmi_import.c
                              ${CMAKE_SOURCE_DIR}/tests/fmi_common.c
                              ${CMAKE_SOURCE_DIR}/tests/fmu_testing.c)
  target_link_libraries(${t} PRIVATE PkgConfig::LIBXML2 PkgConfig::MINIZIP
                        shimmy_deps::sundials shimmy_deps::m ${CMAKE_DL_LIBS})
  # `shimmy fmu` packs the binary of shimmy_fmi2 (the fmi2 and fmi3 functions)
  add_dependencies(${t} shimmy_fmi2 shimmy_cli)
endforeach()
