# libFuzzer harnesses (fuzz/README.md; scripts/fuzz.sh runs them). Added by the top level with
# -DSHIMMY_FUZZ=ON and clang as the C compiler:
#   cmake -S . -B build-fuzz -DCMAKE_C_COMPILER=clang -DSHIMMY_FUZZ=ON
#   cmake --build build-fuzz --target fuzz
# The library is compiled once more from shimmy_objects' sources, with its definitions, with
# coverage for libFuzzer and ASan+UBSan (shimmy_fuzz_lib); the rest of the tree is left as it
# is. Each harness links it with the libFuzzer runtime. The harnesses may call internal
# functions (src/*.h), as the tests do.
if(NOT CMAKE_C_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "SHIMMY_FUZZ needs clang (libFuzzer): configure with -DCMAKE_C_COMPILER=clang "
                      "(Debian: clang, libclang-rt-14-dev)")
endif()

set(SHIMMY_FUZZ_SANITIZERS address,undefined)
set(SHIMMY_FUZZ_COMMON_FLAGS -fno-omit-frame-pointer -fno-sanitize-recover=all -g)

get_target_property(SHIMMY_FUZZ_LIB_SOURCES shimmy_objects SOURCES)
add_library(shimmy_fuzz_lib STATIC ${SHIMMY_FUZZ_LIB_SOURCES})
target_compile_options(shimmy_fuzz_lib PRIVATE
                       -fsanitize=fuzzer-no-link,${SHIMMY_FUZZ_SANITIZERS} ${SHIMMY_FUZZ_COMMON_FLAGS})
target_compile_definitions(shimmy_fuzz_lib PRIVATE
                           $<TARGET_PROPERTY:shimmy_objects,COMPILE_DEFINITIONS>)
target_include_directories(shimmy_fuzz_lib PUBLIC ${CMAKE_SOURCE_DIR}/include ${CMAKE_SOURCE_DIR}/src)
target_include_directories(shimmy_fuzz_lib PRIVATE
                           $<TARGET_PROPERTY:PkgConfig::LAPACKE,INTERFACE_INCLUDE_DIRECTORIES>)
target_link_libraries(shimmy_fuzz_lib PUBLIC ${SHIMMY_DEPS})
target_link_options(shimmy_fuzz_lib INTERFACE -fsanitize=fuzzer,${SHIMMY_FUZZ_SANITIZERS})

set(SHIMMY_FUZZ_TARGETS fuzz_config fuzz_contact_csv fuzz_journal fuzz_table fuzz_friction)
foreach(name ${SHIMMY_FUZZ_TARGETS})
  add_executable(${name} ${CMAKE_CURRENT_SOURCE_DIR}/${name}.c
                         ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_common.c)
  target_compile_options(${name} PRIVATE
                         -fsanitize=fuzzer,${SHIMMY_FUZZ_SANITIZERS} ${SHIMMY_FUZZ_COMMON_FLAGS})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE shimmy_fuzz_lib)
endforeach()
add_custom_target(fuzz DEPENDS ${SHIMMY_FUZZ_TARGETS})
