find_package(GTest REQUIRED)
include(GoogleTest)

# Unit tests mirror lib/: one binary, one ctest entry per test case.
file(GLOB_RECURSE GF_UNIT_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/unit/*.cpp)
add_executable(unit_tests ${GF_UNIT_TESTS})
target_link_libraries(unit_tests PRIVATE gestalt_forest GTest::gtest_main)
target_compile_definitions(unit_tests PRIVATE GF_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")
gtest_discover_tests(unit_tests DISCOVERY_TIMEOUT 60)

# CLI tests run the real binaries on real files (tests/cli/*.sh).
set(GF_SHARED_DATA "${PROJECT_SOURCE_DIR}/../shared/data" CACHE PATH "Shared test data (optional)")
file(GLOB GF_CLI_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_*.sh)
foreach(script ${GF_CLI_TESTS})
  get_filename_component(name ${script} NAME_WE)
  add_test(NAME cli.${name} COMMAND bash ${script})
  set_tests_properties(cli.${name} PROPERTIES
    ENVIRONMENT "GF_BIN=$<TARGET_FILE_DIR:ppm-place>;GF_TEST_DATA=${CMAKE_CURRENT_SOURCE_DIR}/data;GF_SHARED_DATA=${GF_SHARED_DATA};GF_CONFIG_DIR=${PROJECT_SOURCE_DIR}/configs"
    SKIP_RETURN_CODE 77
    TIMEOUT 300)
endforeach()
