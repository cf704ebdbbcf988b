add_executable(test_rigd config_test.cpp control_protocol_test.cpp)
target_link_libraries(test_rigd PRIVATE rigd_core GTest::gtest_main)
target_compile_definitions(test_rigd PRIVATE RIG_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
gtest_discover_tests(test_rigd PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)
