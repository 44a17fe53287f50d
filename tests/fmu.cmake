# The FMI 2.0 export's test (tests/test_fmu.c): the project's own importer, tests/fmi_import.c,
# which unzips with minizip (Debian: libminizip-dev), reads modelDescription.xml with libxml2
# (libxml2-dev) and dlopens the FMU's binary; its Model Exchange loop integrates with CVODE.
# Included by CMakeLists.txt after the loop over tests/test_*.c, which made the target test_fmu
# (linked to shimmy, registered with SHIMMY_BIN and SHIMMY_SOURCE_DIR).
find_package(PkgConfig REQUIRED)
if(NOT TARGET PkgConfig::LIBXML2)
  pkg_check_modules(LIBXML2 REQUIRED IMPORTED_TARGET libxml-2.0)
endif()
if(NOT TARGET PkgConfig::MINIZIP)
  pkg_check_modules(MINIZIP REQUIRED IMPORTED_TARGET minizip)
endif()

target_sources(test_fmu PRIVATE ${CMAKE_SOURCE_DIR}/tests/fmi_import.c
                                ${CMAKE_SOURCE_DIR}/tests/fmi_common.c
                                ${CMAKE_SOURCE_DIR}/tests/fmu_testing.c)
target_link_libraries(test_fmu PRIVATE PkgConfig::LIBXML2 PkgConfig::MINIZIP
                      shimmy_deps::sundials shimmy_deps::m ${CMAKE_DL_LIBS})
# `shimmy fmu` packs the FMU's binary, built by the target shimmy_fmi2.
if(TARGET shimmy_fmi2)
  add_dependencies(test_fmu shimmy_fmi2 shimmy_cli)
else()
  add_dependencies(test_fmu shimmy_cli)
endif()
