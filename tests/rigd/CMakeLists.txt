add_executable(test_rigd config_test.cpp control_protocol_test.cpp)
target_link_libraries(test_rigd PRIVATE rigd_core GTest::gtest_main)
target_compile_definitions(test_rigd PRIVATE RIG_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
gtest_discover_tests(test_rigd PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)

# rig --config: the rig binary reading rigd's TOML (no daemon needed).
if(TARGET rig)
  add_test(NAME RigConfig.PathsComeFromRigdToml
           COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/rig_config_test.sh $<TARGET_FILE:rig>)
  set_tests_properties(RigConfig.PathsComeFromRigdToml PROPERTIES LABELS unit TIMEOUT 60)
endif()
