# rig probe against the real rig-emulate over pseudo-terminals: the daq probe at every rate
# and frame format the emulator offers (--line-check: a reader at another rate gets
# garbage, as on a real line), and the rig executable's table, TOML sections and --write.
if(NOT TARGET rig-emulate)
  return()
endif()
add_executable(test_probe probe_emulator_test.cpp)
target_include_directories(test_probe PRIVATE ${CMAKE_SOURCE_DIR}/tests/emulate)  # emulator_process.hpp
target_link_libraries(test_probe PRIVATE rig::daq rig::test_support nlohmann_json::nlohmann_json GTest::gtest_main)
target_compile_definitions(test_probe PRIVATE RIG_EMULATE_EXE="$<TARGET_FILE:rig-emulate>")
add_dependencies(test_probe rig-emulate)
gtest_discover_tests(test_probe PROPERTIES LABELS e2e TIMEOUT 120 DISCOVERY_TIMEOUT 60)
