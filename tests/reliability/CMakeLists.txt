# Reliability suites: the crash loop, storage faults, serial faults by kind, the control
# socket's access rules, the systemd notifications. Real rig-emulate, real rigd, real
# SQLite, over pseudo-terminals, with the rig fixture of tests/support (rig::test_rig).
# Label "reliability" (CI runs every label); each test is bounded in time.
if(TARGET rig::test_rig)
  file(GLOB RIG_RELIABILITY_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
  add_executable(test_reliability reliability.cpp ${RIG_RELIABILITY_TESTS})
  target_link_libraries(test_reliability PRIVATE rig::test_rig GTest::gtest_main)
  if(TARGET rig)  # `rig status` as the technician sees a storage failure
    target_compile_definitions(test_reliability PRIVATE RIG_BIN="$<TARGET_FILE:rig>")
    add_dependencies(test_reliability rig)
  endif()
  gtest_discover_tests(test_reliability PROPERTIES LABELS reliability TIMEOUT 600 DISCOVERY_TIMEOUT 60)
endif()
