# Test support shared by the suites (headers under include/rig/test/):
#   rig::test_support: TempDir / TempDirTest, Child (a spawned process with its stdout on a
#     pipe), unix_request (rig-emulate's control socket), read_file / write_file.
#   rig::test_rig: the emulator + rigd + SQLite fixture (RigTest) of tests/e2e and
#     tests/reliability; only where rigd and rig-emulate are built.
add_library(rig_test_support STATIC src/temp_dir.cpp src/child_process.cpp src/line_socket.cpp src/files.cpp)
add_library(rig::test_support ALIAS rig_test_support)
target_include_directories(rig_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(rig_test_support PUBLIC GTest::gtest)

if(TARGET rigd AND TARGET rig-emulate)
  add_library(rig_test_rig STATIC src/rig_fixture.cpp ${CMAKE_SOURCE_DIR}/tools/rig/control_client.cpp)
  add_library(rig::test_rig ALIAS rig_test_rig)
  # control_client.hpp: the rig CLI's client for rigd's control socket, used as rig uses it.
  target_include_directories(rig_test_rig PUBLIC ${CMAKE_SOURCE_DIR}/tools/rig)
  target_link_libraries(rig_test_rig PUBLIC rig::test_support rig::db rig::common nlohmann_json::nlohmann_json)
  target_compile_definitions(rig_test_rig PUBLIC RIGD_BIN="$<TARGET_FILE:rigd>"
                                                 RIG_EMULATE_BIN="$<TARGET_FILE:rig-emulate>")
  add_dependencies(rig_test_rig rigd rig-emulate)
endif()
