# Reliability suites (issue 4): the crash loop, storage faults, serial faults by kind,
# the control socket's access rules, the systemd notifications. Real rig-emulate, real
# rigd, real SQLite, over pseudo-terminals, with the end-to-end fixture of tests/e2e.
# Label "reliability" (CI runs every label); each test is bounded in time.
if(TARGET rigd AND TARGET rig-emulate)
  file(GLOB RIG_RELIABILITY_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
  add_executable(test_reliability reliability.cpp ${RIG_RELIABILITY_TESTS}
                 ${CMAKE_SOURCE_DIR}/tests/e2e/process.cpp ${CMAKE_SOURCE_DIR}/tests/e2e/rig_fixture.cpp
                 ${CMAKE_SOURCE_DIR}/tools/rig/control_client.cpp)
  target_include_directories(test_reliability PRIVATE ${CMAKE_SOURCE_DIR}/tests/e2e ${CMAKE_SOURCE_DIR}/tools/rig)
  target_link_libraries(test_reliability PRIVATE rig::db rig::common GTest::gtest_main nlohmann_json::nlohmann_json)
  target_compile_definitions(test_reliability PRIVATE RIGD_BIN="$<TARGET_FILE:rigd>"
                                                      RIG_EMULATE_BIN="$<TARGET_FILE:rig-emulate>")
  add_dependencies(test_reliability rigd rig-emulate)
  if(TARGET rig)  # `rig status` as the technician sees a storage failure
    target_compile_definitions(test_reliability PRIVATE RIG_BIN="$<TARGET_FILE:rig>")
    add_dependencies(test_reliability rig)
  endif()
  gtest_discover_tests(test_reliability PROPERTIES LABELS reliability TIMEOUT 600 DISCOVERY_TIMEOUT 60)
endif()
