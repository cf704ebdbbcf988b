# End-to-end tests: real rig-emulate, real rigd, real SQLite, over pseudo-terminals
# (the fixture is rig::test_rig, tests/support/); custom_method_e2e_test.cpp and the
# exclusion check also run the rig executable (RIG_BIN).
if(TARGET rig::test_rig AND TARGET rig)
  add_executable(test_e2e trial_e2e_test.cpp faults_e2e_test.cpp custom_method_e2e_test.cpp
                          stand_e2e_test.cpp)
  target_link_libraries(test_e2e PRIVATE rig::test_rig GTest::gtest_main)
  target_compile_definitions(test_e2e PRIVATE RIG_BIN="$<TARGET_FILE:rig>")  # rig trial exclude, rig series
  add_dependencies(test_e2e rig)
  gtest_discover_tests(test_e2e PROPERTIES LABELS e2e TIMEOUT 180 DISCOVERY_TIMEOUT 60)
endif()
# The rig executable itself against rigd and the emulator (Ctrl-C, --detach, watch, status).
if(TARGET rig::test_rig AND TARGET rig)
  add_executable(test_rig_cli_e2e rig_cli_e2e_test.cpp)
  target_link_libraries(test_rig_cli_e2e PRIVATE rig::test_rig GTest::gtest_main)
  target_compile_definitions(test_rig_cli_e2e PRIVATE RIG_BIN="$<TARGET_FILE:rig>")
  add_dependencies(test_rig_cli_e2e rig)
  gtest_discover_tests(test_rig_cli_e2e TEST_PREFIX RigCliE2e. PROPERTIES LABELS e2e TIMEOUT 120 DISCOVERY_TIMEOUT 60)
endif()
