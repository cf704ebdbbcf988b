# rig-emulate: the pure parts (rig_emulate_core) directly, and the real executable over
# pseudo-terminals opened with plain POSIX termios (no rig::daq: independent on purpose).
if(NOT TARGET rig-emulate)
  return()
endif()
file(GLOB SRC CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(test_emulate ${SRC})
target_link_libraries(test_emulate PRIVATE rig_emulate_core rig::test_support nlohmann_json::nlohmann_json GTest::gtest_main)
target_compile_definitions(test_emulate PRIVATE RIG_EMULATE_EXE="$<TARGET_FILE:rig-emulate>")
add_dependencies(test_emulate rig-emulate)
gtest_discover_tests(test_emulate PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)
