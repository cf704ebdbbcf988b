file(GLOB SRC CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(test_db ${SRC})
target_link_libraries(test_db PRIVATE rig::db rig::common rig::test_support nlohmann_json::nlohmann_json GTest::gtest_main)
gtest_discover_tests(test_db PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)
