# The FMI 3.0 export's test (tests/test_fmu3.c): the project's FMI 3.0 importer,
# tests/fmi3_import.c (minizip, libxml2, dlopen), and the FMI 2.0 one, tests/fmi_import.c, for
# the comparisons of the two versions of the same FMU; its Model Exchange loop integrates with
# CVODE. Included by CMakeLists.txt after tests/fmu.cmake (which found libxml2 and minizip); the
# loop over tests/test_*.c made the target test_fmu3 and registered it with SHIMMY_BIN and
# SHIMMY_SOURCE_DIR.
find_package(PkgConfig REQUIRED)
if(NOT TARGET PkgConfig::LIBXML2)
  pkg_check_modules(LIBXML2 REQUIRED IMPORTED_TARGET libxml-2.0)
endif()
if(NOT TARGET PkgConfig::MINIZIP)
  pkg_check_modules(MINIZIP REQUIRED IMPORTED_TARGET minizip)
endif()

target_sources(test_fmu3 PRIVATE ${CMAKE_SOURCE_DIR}/tests/fmi3_import.c
                                 ${CMAKE_SOURCE_DIR}/tests/fmi_import.c
                                 ${CMAKE_SOURCE_DIR}/tests/fmi_common.c
                                 ${CMAKE_SOURCE_DIR}/tests/fmu_testing.c)
target_link_libraries(test_fmu3 PRIVATE PkgConfig::LIBXML2 PkgConfig::MINIZIP
                      shimmy_deps::sundials shimmy_deps::m ${CMAKE_DL_LIBS})
# `shimmy fmu --fmi 3` packs the binary of shimmy_fmi2, which exports the fmi3 functions too.
if(TARGET shimmy_fmi2)
  add_dependencies(test_fmu3 shimmy_fmi2 shimmy_cli)
else()
  add_dependencies(test_fmu3 shimmy_cli)
endif()
