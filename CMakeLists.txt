cmake_minimum_required(VERSION 3.20)
# The version is set in one place, include/shimmy.h ("Version"); read it from there.
file(STRINGS ${CMAKE_CURRENT_SOURCE_DIR}/include/shimmy.h SHIMMY_VERSION_LINES
     REGEX "^#define SHIMMY_VERSION_(MAJOR|MINOR|PATCH) +[0-9]+ *$")
foreach(part MAJOR MINOR PATCH)
  set(SHIMMY_VERSION_${part} "")
  foreach(line IN LISTS SHIMMY_VERSION_LINES)
    if(line MATCHES "^#define SHIMMY_VERSION_${part} +([0-9]+)")
      set(SHIMMY_VERSION_${part} ${CMAKE_MATCH_1})
    endif()
  endforeach()
  if(SHIMMY_VERSION_${part} STREQUAL "")
    message(FATAL_ERROR "include/shimmy.h: no '#define SHIMMY_VERSION_${part} N' line")
  endif()
endforeach()
project(shimmy VERSION ${SHIMMY_VERSION_MAJOR}.${SHIMMY_VERSION_MINOR}.${SHIMMY_VERSION_PATCH}
        LANGUAGES C)
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(CMAKE_C_STANDARD 17)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()
set(CMAKE_C_FLAGS_RELWITHDEBINFO "-O2 -g")

option(SHIMMY_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(SHIMMY_MPI "Share sweep cases among MPI ranks" OFF)
option(SHIMMY_FUZZ "Build the libFuzzer harnesses of fuzz/ (clang; scripts/fuzz.sh)" OFF)

add_compile_options(-Wall -Wextra -Wpedantic -Wshadow -Wstrict-prototypes -Wmissing-prototypes
                    -Wno-unused-parameter -Werror -D_XOPEN_SOURCE=700)
set(SHIMMY_SANITIZE_FLAGS "")
if(SHIMMY_SANITIZE)
  set(SHIMMY_SANITIZE_FLAGS -fsanitize=address,undefined)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()

# Dependencies, found as an installed shimmyConfig.cmake finds them (cmake/).
set(SHIMMY_BUILDING ON)
include(${CMAKE_SOURCE_DIR}/cmake/shimmyDependencies.cmake)
if(NOT shimmy_dependency_error STREQUAL "")
  message(FATAL_ERROR "${shimmy_dependency_error}")
endif()
message(STATUS "SUNDIALS ${shimmy_sundials_version} (${SHIMMY_SUNDIALS_INCLUDE_DIR})")
# LAPACKE is opened at its first use (src/lapack.c): its header at build time, no link.
set(SHIMMY_DEPS PkgConfig::INIH PkgConfig::CJSON PkgConfig::MINIZIP OpenMP::OpenMP_C
    shimmy_deps::sundials shimmy_deps::m ${CMAKE_DL_LIBS})
if(SHIMMY_MPI)
  find_package(MPI REQUIRED COMPONENTS C)
  list(APPEND SHIMMY_DEPS MPI::MPI_C)
endif()

# RG-1 is compiled in from examples/rg1.ini: one source of truth.
file(READ ${CMAKE_SOURCE_DIR}/examples/rg1.ini SHIMMY_RG1_TEXT)
string(REPLACE "\\" "\\\\" SHIMMY_RG1_TEXT "${SHIMMY_RG1_TEXT}")
string(REPLACE "\"" "\\\"" SHIMMY_RG1_TEXT "${SHIMMY_RG1_TEXT}")
string(REPLACE "\n" "\\n\"\n\"" SHIMMY_RG1_TEXT "${SHIMMY_RG1_TEXT}")
configure_file(${CMAKE_SOURCE_DIR}/src/rg1_text.c.in ${CMAKE_BINARY_DIR}/rg1_text.c @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/examples/rg1.ini)

file(GLOB SHIMMY_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/*.c)
# Compiled once, position-independent, with only include/shimmy.h's declarations visible
# (its visibility pragma); then linked both as libshimmy.so and libshimmy.a.
add_library(shimmy_objects OBJECT ${SHIMMY_SOURCES} ${CMAKE_BINARY_DIR}/rg1_text.c)
set_target_properties(shimmy_objects PROPERTIES POSITION_INDEPENDENT_CODE ON
                      C_VISIBILITY_PRESET hidden)
target_include_directories(shimmy_objects PRIVATE ${CMAKE_SOURCE_DIR}/include ${CMAKE_SOURCE_DIR}/src)
target_link_libraries(shimmy_objects PRIVATE ${SHIMMY_DEPS})
target_include_directories(shimmy_objects PRIVATE
                           $<TARGET_PROPERTY:PkgConfig::LAPACKE,INTERFACE_INCLUDE_DIRECTORIES>)
if(SHIMMY_MPI)
  target_compile_definitions(shimmy_objects PRIVATE SHIMMY_HAVE_MPI=1)
endif()
# Where shimmy_fmu_binary() finds the FMI 2.0 binary when it is not beside the library.
set(SHIMMY_FMU_DEFINITIONS
    SHIMMY_FMU_BINARY_INSTALL="${CMAKE_INSTALL_FULL_LIBDIR}/shimmy/fmi2/shimmy_fmi2.so"
    SHIMMY_FMU_BINARY_FROM_BIN="../${CMAKE_INSTALL_LIBDIR}/shimmy/fmi2/shimmy_fmi2.so")
target_compile_definitions(shimmy_objects PRIVATE ${SHIMMY_FMU_DEFINITIONS}
    SHIMMY_AUTO_PROGRAM_INSTALL="${CMAKE_INSTALL_FULL_LIBDIR}/shimmy/shimmy-auto"
    SHIMMY_AUTO_PROGRAM_FROM_BIN="../${CMAKE_INSTALL_LIBDIR}/shimmy/shimmy-auto")

# The static library: what the CLI, tests and benchmarks link (tests call internal functions).
# In-tree it is `shimmy`; installed, shimmy::shimmy_static.
add_library(shimmy STATIC $<TARGET_OBJECTS:shimmy_objects>)
set_target_properties(shimmy PROPERTIES EXPORT_NAME shimmy_static)
target_include_directories(shimmy PUBLIC $<BUILD_INTERFACE:${CMAKE_SOURCE_DIR}/include>
                           $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(shimmy PUBLIC ${SHIMMY_DEPS})
if(SHIMMY_MPI)
  target_compile_definitions(shimmy PUBLIC $<BUILD_INTERFACE:SHIMMY_HAVE_MPI=1>)
endif()

# The shared library: libshimmy.so.MAJOR; its dependencies are its own (DT_NEEDED).
add_library(shimmy_shared SHARED $<TARGET_OBJECTS:shimmy_objects>)
set_target_properties(shimmy_shared PROPERTIES OUTPUT_NAME shimmy EXPORT_NAME shimmy
                      VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR})
target_include_directories(shimmy_shared PUBLIC $<BUILD_INTERFACE:${CMAKE_SOURCE_DIR}/include>
                           $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(shimmy_shared PRIVATE ${SHIMMY_DEPS})
target_link_options(shimmy_shared PRIVATE LINKER:--no-undefined
                    LINKER:--version-script=${CMAKE_SOURCE_DIR}/cmake/libshimmy.map)
set_property(TARGET shimmy_shared APPEND PROPERTY LINK_DEPENDS ${CMAKE_SOURCE_DIR}/cmake/libshimmy.map)
# The names an installed package gives, for projects that add this tree as a subdirectory.
add_library(shimmy::shimmy ALIAS shimmy_shared)
add_library(shimmy::shimmy_static ALIAS shimmy)

# The FMI 2.0 binary of every FMU (docs/fmu.md): the library's code compiled once more, without
# OpenMP (an FMU runs in its importer's threads), into an archive so that the binary takes only
# what the FMI functions (src/fmu/) reach; SUNDIALS and inih from their static archives. The
# binary needs nothing but the C library and libm; it exports the fmi2 functions alone.
set(SHIMMY_FMU_CORE_SOURCES ${SHIMMY_SOURCES})
list(FILTER SHIMMY_FMU_CORE_SOURCES EXCLUDE REGEX "/sweep_[a-z]+\\.c$") # OpenMP's runtime
add_library(shimmy_fmu_core STATIC ${SHIMMY_FMU_CORE_SOURCES} ${CMAKE_BINARY_DIR}/rg1_text.c)
set_target_properties(shimmy_fmu_core PROPERTIES POSITION_INDEPENDENT_CODE ON
                      C_VISIBILITY_PRESET hidden)
target_compile_options(shimmy_fmu_core PRIVATE -Wno-unknown-pragmas)
target_compile_definitions(shimmy_fmu_core PRIVATE ${SHIMMY_FMU_DEFINITIONS})
target_include_directories(shimmy_fmu_core PRIVATE ${CMAKE_SOURCE_DIR}/include ${CMAKE_SOURCE_DIR}/src)
foreach(dep PkgConfig::INIH PkgConfig::CJSON PkgConfig::MINIZIP PkgConfig::LAPACKE shimmy_deps::sundials)
  target_include_directories(shimmy_fmu_core PRIVATE
                             $<TARGET_PROPERTY:${dep},INTERFACE_INCLUDE_DIRECTORIES>)
endforeach()
set(SHIMMY_FMU_STATIC "")
foreach(lib sundials_cvode sundials_nvecserial sundials_sunlinsoldense sundials_sunmatrixdense
            sundials_generic inih)
  find_library(SHIMMY_STATIC_${lib} NAMES lib${lib}.a)
  if(NOT SHIMMY_STATIC_${lib})
    message(FATAL_ERROR "lib${lib}.a not found: the FMU binary links it statically "
                        "(Debian: libsundials-dev, libinih-dev)")
  endif()
  list(APPEND SHIMMY_FMU_STATIC ${SHIMMY_STATIC_${lib}})
endforeach()
file(GLOB SHIMMY_FMU_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/fmu/*.c)
add_library(shimmy_fmi2 MODULE ${SHIMMY_FMU_SOURCES})
set_target_properties(shimmy_fmi2 PROPERTIES PREFIX "" OUTPUT_NAME shimmy_fmi2
                      C_VISIBILITY_PRESET hidden)
target_include_directories(shimmy_fmi2 PRIVATE ${CMAKE_SOURCE_DIR}/include ${CMAKE_SOURCE_DIR}/src
                           $<TARGET_PROPERTY:PkgConfig::INIH,INTERFACE_INCLUDE_DIRECTORIES>)
target_link_libraries(shimmy_fmi2 PRIVATE shimmy_fmu_core ${SHIMMY_FMU_STATIC} m)
target_link_options(shimmy_fmi2 PRIVATE LINKER:--no-undefined LINKER:--exclude-libs,ALL
                    LINKER:--version-script=${CMAKE_SOURCE_DIR}/cmake/fmi2.map)
set_property(TARGET shimmy_fmi2 APPEND PROPERTY LINK_DEPENDS ${CMAKE_SOURCE_DIR}/cmake/fmi2.map)

# shimmy-auto: AUTO-07p's main program (the Debian package's compiled objects) with shimmy's
# equations (auto/shimmy_auto.c); the bifurcation analysis runs it (docs/bifurcation.md).
# Debian's scripts take AUTO's place from AUTO_DIR and default to /usr/lib/auto-07p, but keep
# its headers in /usr/include, not $AUTO_DIR/include: both places are looked in.
set(_shimmy_auto_default /usr/lib/auto-07p)
if(DEFINED ENV{AUTO_DIR} AND EXISTS "$ENV{AUTO_DIR}/lib/libauto_c.a")
  set(_shimmy_auto_default "$ENV{AUTO_DIR}")
endif()
set(SHIMMY_AUTO_DIR ${_shimmy_auto_default} CACHE PATH "AUTO-07p's directory (lib/*.o, lib/libauto_c.a)")
file(GLOB SHIMMY_AUTO_OBJECTS ${SHIMMY_AUTO_DIR}/lib/*.o)
find_path(SHIMMY_AUTO_INCLUDE_DIR auto_f2c.h HINTS ${SHIMMY_AUTO_DIR}/include)
find_library(SHIMMY_GFORTRAN NAMES gfortran libgfortran.so.5)
if(NOT SHIMMY_AUTO_OBJECTS OR NOT EXISTS ${SHIMMY_AUTO_DIR}/lib/libauto_c.a
   OR NOT SHIMMY_AUTO_INCLUDE_DIR OR NOT SHIMMY_GFORTRAN)
  message(FATAL_ERROR "AUTO-07p not found (${SHIMMY_AUTO_DIR}/lib/*.o, libauto_c.a, auto_f2c.h, "
                      "libgfortran): Debian's auto-07p and gfortran; scripts/deps.sh installs them")
endif()
add_executable(shimmy_auto ${CMAKE_SOURCE_DIR}/auto/shimmy_auto.c)
set_target_properties(shimmy_auto PROPERTIES OUTPUT_NAME shimmy-auto)
# auto_f2c.h declares the user functions without prototypes, as AUTO's C interface does
target_compile_options(shimmy_auto PRIVATE -Wno-strict-prototypes -Wno-missing-prototypes)
target_include_directories(shimmy_auto SYSTEM PRIVATE ${SHIMMY_AUTO_INCLUDE_DIR})
target_link_libraries(shimmy_auto PRIVATE shimmy ${SHIMMY_AUTO_OBJECTS}
                      ${SHIMMY_AUTO_DIR}/lib/libauto_c.a ${SHIMMY_GFORTRAN})

file(GLOB SHIMMY_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/cli/*.c)
add_executable(shimmy_cli ${SHIMMY_CLI_SOURCES})
set_target_properties(shimmy_cli PROPERTIES OUTPUT_NAME shimmy)
target_include_directories(shimmy_cli PRIVATE ${CMAKE_SOURCE_DIR}/cli ${CMAKE_SOURCE_DIR}/src)
target_link_libraries(shimmy_cli PRIVATE shimmy)
add_dependencies(shimmy_cli shimmy_fmi2 shimmy_auto) # `shimmy fmu` packs it; bifurcation runs it

enable_testing()
file(GLOB SHIMMY_TESTS CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/tests/test_*.c)
foreach(src ${SHIMMY_TESTS})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_include_directories(${name} PRIVATE ${CMAKE_SOURCE_DIR}/tests ${CMAKE_SOURCE_DIR}/src)
  target_link_libraries(${name} PRIVATE shimmy PkgConfig::LAPACKE) # tests check against LAPACK
  add_test(NAME ${name} COMMAND ${name})
  set_tests_properties(${name} PROPERTIES
    ENVIRONMENT "SHIMMY_BIN=$<TARGET_FILE:shimmy_cli>;SHIMMY_SOURCE_DIR=${CMAKE_SOURCE_DIR};OMP_NUM_THREADS=2"
    TIMEOUT 900)
endforeach()
include(${CMAKE_SOURCE_DIR}/tests/fmu.cmake)
# Shell-level tests of the CLI (exit codes, messages, files), one script each.
file(GLOB SHIMMY_CLI_TESTS CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/tests/cli_*.sh)
list(FILTER SHIMMY_CLI_TESTS EXCLUDE REGEX "/cli_(install|symbols)\\.sh$")
foreach(script ${SHIMMY_CLI_TESTS})
  get_filename_component(name ${script} NAME_WE)
  add_test(NAME ${name} COMMAND bash ${script} $<TARGET_FILE:shimmy_cli> ${CMAKE_SOURCE_DIR})
  set_tests_properties(${name} PROPERTIES TIMEOUT 900)
endforeach()
# The shared library exports include/shimmy.h's functions and nothing else.
add_test(NAME cli_symbols COMMAND bash ${CMAKE_SOURCE_DIR}/tests/cli_symbols.sh
         $<TARGET_FILE:shimmy_shared> $<TARGET_FILE:shimmy> ${CMAKE_SOURCE_DIR}/include/shimmy.h)
# Install this build into a temporary prefix and build an outside program against it, with
# pkg-config and with find_package. Sanitized builds pass their flags on to that program
# (an instrumented library needs the sanitizer runtime in the program that loads it).
add_test(NAME cli_install COMMAND bash ${CMAKE_SOURCE_DIR}/tests/cli_install.sh
         ${CMAKE_BINARY_DIR} ${CMAKE_SOURCE_DIR} "${SHIMMY_SANITIZE_FLAGS}")
set_tests_properties(cli_symbols cli_install PROPERTIES TIMEOUT 300)
# The steppable-API example, driven like a co-simulation: its spin-up time against the same
# touchdown with the load as a configured ramp.
add_executable(example_step_loop ${CMAKE_SOURCE_DIR}/examples/step_loop.c)
target_link_libraries(example_step_loop PRIVATE shimmy)
add_test(NAME example_step_loop COMMAND bash -c
  "out=$($<TARGET_FILE:example_step_loop>) || exit 1; echo \"$out\"; echo \"$out\" | awk '/stepped/ {a=$3} /configured/ {b=$4} END {d=a-b; if (d<0) d=-d; if (a>0 && d < 1e-5) {print \"1 passed, 0 failed\"; exit 0} print \"0 passed, 1 failed\"; exit 1}'")
# The library's files call each other without cycles; no file or function past the house sizes.
add_test(NAME layers COMMAND python3 ${CMAKE_SOURCE_DIR}/tests/layers.py
         ${CMAKE_BINARY_DIR}/CMakeFiles/shimmy_objects.dir/src)

file(GLOB SHIMMY_BENCH CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/bench/bench_*.c)
foreach(src ${SHIMMY_BENCH})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_include_directories(${name} PRIVATE ${CMAKE_SOURCE_DIR}/src ${CMAKE_SOURCE_DIR}/tests ${CMAKE_SOURCE_DIR}/bench)
  target_link_libraries(${name} PRIVATE shimmy)
endforeach()
# bench_fmu drives the FMU through the tests' importer.
target_sources(bench_fmu PRIVATE ${CMAKE_SOURCE_DIR}/tests/fmi_import.c
                                 ${CMAKE_SOURCE_DIR}/tests/fmi_common.c)
target_link_libraries(bench_fmu PRIVATE PkgConfig::LIBXML2 PkgConfig::MINIZIP ${CMAKE_DL_LIBS})
add_dependencies(bench_fmu shimmy_fmi2)
# The C side of bench/bench_python.py: linked to libshimmy.so, the library pyshimmy loads.
add_executable(friction_loop ${CMAKE_SOURCE_DIR}/bench/friction_loop.c)
target_include_directories(friction_loop PRIVATE ${CMAKE_SOURCE_DIR}/bench)
target_link_libraries(friction_loop PRIVATE shimmy_shared)
if(SHIMMY_FUZZ) # the library once more, instrumented, and the harnesses (fuzz/README.md)
  add_subdirectory(fuzz)
endif()

# ---- Install: cmake --install BUILD --prefix P ---------------------------------------------
install(TARGETS shimmy_shared shimmy EXPORT shimmyTargets
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(FILES ${CMAKE_SOURCE_DIR}/include/shimmy.h DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS shimmy_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS shimmy_fmi2 LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/shimmy/fmi2)
install(TARGETS shimmy_auto RUNTIME DESTINATION ${CMAKE_INSTALL_LIBDIR}/shimmy)
install(FILES ${CMAKE_SOURCE_DIR}/docs/shimmy.1 DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)
file(GLOB SHIMMY_EXAMPLES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/examples/*.ini)
install(FILES ${SHIMMY_EXAMPLES} DESTINATION ${CMAKE_INSTALL_DATADIR}/shimmy/examples)
file(GLOB SHIMMY_DOCS CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/docs/*.md)
install(FILES ${SHIMMY_DOCS} ${CMAKE_SOURCE_DIR}/README.md ${CMAKE_SOURCE_DIR}/CHANGELOG.md
              ${CMAKE_SOURCE_DIR}/LICENSE DESTINATION ${CMAKE_INSTALL_DOCDIR})
# the pages show these figures
install(DIRECTORY ${CMAKE_SOURCE_DIR}/docs/img DESTINATION ${CMAKE_INSTALL_DOCDIR})

# pkg-config: relocatable (prefix from the .pc file's own place), so --prefix at install time
# is honoured. Libs.private lists what a static link of libshimmy.a needs.
if(IS_ABSOLUTE "${CMAKE_INSTALL_LIBDIR}")
  message(FATAL_ERROR "shimmy.pc needs a relative CMAKE_INSTALL_LIBDIR (got ${CMAKE_INSTALL_LIBDIR})")
endif()
string(REGEX MATCHALL "/" SHIMMY_PC_SLASHES "${CMAKE_INSTALL_LIBDIR}/pkgconfig")
set(SHIMMY_PC_UP "..")
foreach(slash IN LISTS SHIMMY_PC_SLASHES)
  string(APPEND SHIMMY_PC_UP "/..")
endforeach()
set(SHIMMY_PC_LIBS_PRIVATE "")
get_filename_component(SHIMMY_SUNDIALS_LIBDIR "${SHIMMY_SUNDIALS_CVODE_LIBRARY}" DIRECTORY)
if(NOT SHIMMY_SUNDIALS_LIBDIR IN_LIST CMAKE_C_IMPLICIT_LINK_DIRECTORIES)
  string(APPEND SHIMMY_PC_LIBS_PRIVATE "-L${SHIMMY_SUNDIALS_LIBDIR} ")
endif()
string(APPEND SHIMMY_PC_LIBS_PRIVATE "-lsundials_cvode -lsundials_nvecserial "
       "-lsundials_sunlinsoldense -lsundials_sunmatrixdense ${OpenMP_C_FLAGS}")
if(SHIMMY_MPI)
  foreach(lib IN LISTS MPI_C_LIBRARIES)
    string(APPEND SHIMMY_PC_LIBS_PRIVATE " ${lib}")
  endforeach()
endif()
string(APPEND SHIMMY_PC_LIBS_PRIVATE " -lm")
configure_file(${CMAKE_SOURCE_DIR}/cmake/shimmy.pc.in ${CMAKE_BINARY_DIR}/shimmy.pc @ONLY)
install(FILES ${CMAKE_BINARY_DIR}/shimmy.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)

# CMake package: find_package(shimmy) gives shimmy::shimmy and shimmy::shimmy_static.
set(SHIMMY_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/shimmy)
install(EXPORT shimmyTargets NAMESPACE shimmy:: DESTINATION ${SHIMMY_CMAKEDIR})
configure_package_config_file(${CMAKE_SOURCE_DIR}/cmake/shimmyConfig.cmake.in
                              ${CMAKE_BINARY_DIR}/shimmyConfig.cmake
                              INSTALL_DESTINATION ${SHIMMY_CMAKEDIR})
# Same major version: the soname's promise (SOVERSION is the major version).
write_basic_package_version_file(${CMAKE_BINARY_DIR}/shimmyConfigVersion.cmake
                                 COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_BINARY_DIR}/shimmyConfig.cmake ${CMAKE_BINARY_DIR}/shimmyConfigVersion.cmake
              ${CMAKE_SOURCE_DIR}/cmake/shimmyDependencies.cmake
        DESTINATION ${SHIMMY_CMAKEDIR})
