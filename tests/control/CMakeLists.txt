# rig::control: rigd's configuration and the control protocol's messages (pure), and the
# one JSON form of a trial through its three readers.
add_executable(test_control config_test.cpp control_protocol_test.cpp)
target_link_libraries(test_control PRIVATE rig::control GTest::gtest_main)
target_compile_definitions(test_control PRIVATE RIG_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
gtest_discover_tests(test_control PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)

# The same trial, from a real SQLite file, through `rig trials --json` (its function and the
# binary), rigd's control-socket "finished" event and the browser API's documents
# (rigd_daemon's builders).
if(TARGET rigd_daemon)
  add_executable(test_control_trial_json trial_json_test.cpp)
  target_include_directories(test_control_trial_json PRIVATE ${CMAKE_SOURCE_DIR}/tests/db)  # synthetic_trial.hpp
  target_link_libraries(test_control_trial_json PRIVATE rigd_daemon rig::control rig::db rig::test_support
                                                        GTest::gtest_main)
  if(TARGET rig)
    target_compile_definitions(test_control_trial_json PRIVATE RIG_BIN="$<TARGET_FILE:rig>")
    add_dependencies(test_control_trial_json rig)
  endif()
  gtest_discover_tests(test_control_trial_json PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)
endif()
