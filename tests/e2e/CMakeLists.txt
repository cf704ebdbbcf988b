# End-to-end tests: real rig-emulate, real rigd, real SQLite, over pseudo-terminals.
if(TARGET rigd AND TARGET rig-emulate)
  add_executable(test_e2e process.cpp rig_fixture.cpp trial_e2e_test.cpp faults_e2e_test.cpp
                          ${CMAKE_SOURCE_DIR}/tools/rig/control_client.cpp)
  target_include_directories(test_e2e PRIVATE ${CMAKE_SOURCE_DIR}/tools/rig)
  target_link_libraries(test_e2e PRIVATE rig::db rig::common GTest::gtest_main nlohmann_json::nlohmann_json)
  target_compile_definitions(test_e2e PRIVATE RIGD_BIN="$<TARGET_FILE:rigd>"
                                              RIG_EMULATE_BIN="$<TARGET_FILE:rig-emulate>")
  add_dependencies(test_e2e rigd rig-emulate)
  gtest_discover_tests(test_e2e PROPERTIES LABELS e2e TIMEOUT 180 DISCOVERY_TIMEOUT 60)
endif()
