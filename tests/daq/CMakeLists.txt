# rig::daq tests: wire formats (pure), transport and drivers over real pseudo-terminals.
file(GLOB SRC CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(test_daq ${SRC})
target_include_directories(test_daq PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(test_daq PRIVATE rig::daq GTest::gtest_main GTest::gmock)
gtest_discover_tests(test_daq PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)
