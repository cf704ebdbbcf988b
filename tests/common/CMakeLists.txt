file(GLOB SRC CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(test_common ${SRC})
target_link_libraries(test_common PRIVATE rig::common GTest::gtest_main)
gtest_discover_tests(test_common PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)
