# End-to-end tests: real rig-emulate, real rigd, real SQLite, over pseudo-terminals
# (the fixture is rig::test_rig, tests/support/).
if(TARGET rig::test_rig)
  add_executable(test_e2e trial_e2e_test.cpp faults_e2e_test.cpp stand_e2e_test.cpp)
  target_link_libraries(test_e2e PRIVATE rig::test_rig GTest::gtest_main)
  gtest_discover_tests(test_e2e PROPERTIES LABELS e2e TIMEOUT 180 DISCOVERY_TIMEOUT 60)
endif()
