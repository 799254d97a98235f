find_package(GTest REQUIRED)
include(GoogleTest)

# Unit tests mirror lib/: one binary, one ctest entry per test case.
file(GLOB_RECURSE GF_UNIT_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/unit/*.cpp)
add_executable(unit_tests ${GF_UNIT_TESTS})
target_link_libraries(unit_tests PRIVATE gestalt_forest GTest::gtest_main)
target_compile_definitions(unit_tests PRIVATE GF_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")
gtest_discover_tests(unit_tests DISCOVERY_TIMEOUT 60)

# CLI tests run the real binaries on real files and check their outputs.
set(GF_SHARED_DATA "${PROJECT_SOURCE_DIR}/../shared/data" CACHE PATH "Shared test data (optional; tests skip without it)")
file(GLOB_RECURSE GF_CLI_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cpp)
if(GF_CLI_TESTS)
add_executable(cli_tests ${GF_CLI_TESTS})
target_link_libraries(cli_tests PRIVATE gestalt_forest GTest::gtest_main)
add_dependencies(cli_tests ppm-place coverage-infer grow-trees gestalt-group abstract lod-chain)
target_compile_definitions(cli_tests PRIVATE
  GF_BIN_DIR="$<TARGET_FILE_DIR:ppm-place>"
  GF_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
  GF_SHARED_DATA="${GF_SHARED_DATA}"
  GF_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  GF_CONFIG_DIR="${PROJECT_SOURCE_DIR}/configs")
gtest_discover_tests(cli_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
endif()

# Benchmarks are programs, never tests (scripts/bench runs them).
add_executable(ppm_bench bench/ppm_bench.cpp)
target_link_libraries(ppm_bench PRIVATE gestalt_forest)
add_executable(coverage_bench bench/coverage_bench.cpp)
target_link_libraries(coverage_bench PRIVATE gestalt_forest)
add_executable(growth_bench bench/growth_bench.cpp)
target_link_libraries(growth_bench PRIVATE gestalt_forest)
add_executable(gestalt_bench bench/gestalt_bench.cpp)
target_link_libraries(gestalt_bench PRIVATE gestalt_forest)
add_executable(city_bench bench/city_bench.cpp)
add_dependencies(city_bench ppm-place)
add_executable(abstract_bench bench/abstract_bench.cpp)
target_link_libraries(abstract_bench PRIVATE gestalt_forest)
target_compile_definitions(abstract_bench PRIVATE GF_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
