# The browser view's routing (pure) and the log throttle; rigd's config and control protocol
# are rig::control's (tests/control).
add_executable(test_rigd web_routes_test.cpp log_throttle_test.cpp)
target_link_libraries(test_rigd PRIVATE rigd_servers GTest::gtest_main)
target_compile_definitions(test_rigd PRIVATE RIG_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
gtest_discover_tests(test_rigd PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)

# rig --config: the rig binary reading rigd's TOML (no daemon needed).
if(TARGET rig)
  add_test(NAME RigConfig.PathsComeFromRigdToml
           COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/rig_config_test.sh $<TARGET_FILE:rig>)
  set_tests_properties(RigConfig.PathsComeFromRigdToml PROPERTIES LABELS unit TIMEOUT 60)
endif()

# The control socket server against real Unix-socket clients (rigd_servers, the library
# rigd links).
add_executable(test_rigd_control_server control_server_test.cpp)
target_link_libraries(test_rigd_control_server PRIVATE rigd_servers GTest::gtest_main)
gtest_discover_tests(test_rigd_control_server PROPERTIES LABELS unit TIMEOUT 120 DISCOVERY_TIMEOUT 60)

# The browser view's live stream against real WebSocket clients (rigd_servers, as above).
add_executable(test_rigd_web_live web_live_test.cpp)
target_link_libraries(test_rigd_web_live PRIVATE rigd_servers GTest::gtest_main)
gtest_discover_tests(test_rigd_web_live PROPERTIES LABELS unit TIMEOUT 120 DISCOVERY_TIMEOUT 60)

# rigd's objects without its sockets (rigd_daemon): the idle watch (pure), and the trial and
# motion sessions with the instruments and the storage against the real rig-emulate (the rig
# fixture of tests/support, without rigd) or a pty the test plays the stand on.
add_executable(test_rigd_idle_watch idle_watch_test.cpp)
target_link_libraries(test_rigd_idle_watch PRIVATE rigd_daemon GTest::gtest_main)
gtest_discover_tests(test_rigd_idle_watch PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)
if(TARGET rig::test_rig)
  add_executable(test_rigd_sessions sessions_test.cpp)
  target_include_directories(test_rigd_sessions PRIVATE ${CMAKE_SOURCE_DIR}/tests/daq)  # pty_pair.hpp
  target_link_libraries(test_rigd_sessions PRIVATE rigd_daemon rig::test_rig GTest::gtest_main)
  gtest_discover_tests(test_rigd_sessions PROPERTIES LABELS unit TIMEOUT 120 DISCOVERY_TIMEOUT 60)
endif()
