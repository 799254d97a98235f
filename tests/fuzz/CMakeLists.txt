# libFuzzer harnesses, one per parser (GF_FUZZ=ON; scripts/fuzz builds and runs them).
# The library is built with -fsanitize=fuzzer-no-link (top level); each
# harness links libFuzzer's main. `cmake --build build-fuzz --target fuzz`
# builds them all and nothing else (no tools, no tests).
file(GLOB GF_FUZZ_HARNESSES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_*.cpp)
add_custom_target(fuzz)
foreach(source ${GF_FUZZ_HARNESSES})
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source})
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_libraries(${name} PRIVATE gestalt_forest)
  add_dependencies(fuzz ${name})
endforeach()
