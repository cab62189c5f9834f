# libFuzzer targets (clang only): cmake -DFB_FUZZ=ON -DCMAKE_C_COMPILER=clang
# Each target compiles the library sources itself, instrumented for coverage and sanitizers.
file(GLOB FB_FUZZ_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_*.c)
foreach(src ${FB_FUZZ_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src} ${FB_SOURCES_ABS})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/include
    ${PROJECT_BINARY_DIR}/include ${FB_PRIVATE_INCLUDE_DIRS})
  target_compile_definitions(${name} PRIVATE FB_STATIC)
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_libraries(${name} PRIVATE ${FB_DEPS} m)
endforeach()
