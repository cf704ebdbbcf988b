# DEM twin verification (issue 2): closed forms and conserved quantities. Long physics runs
# are in test_sim_slow (label "slow").
file(GLOB SRC CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
add_executable(test_sim ${SRC})
target_include_directories(test_sim PRIVATE ${CMAKE_SOURCE_DIR}/sim/src)
target_link_libraries(test_sim PRIVATE rig::sim rig::common GTest::gtest_main)
gtest_discover_tests(test_sim PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)

file(GLOB SLOW_SRC CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_slow.cpp)
add_executable(test_sim_slow ${SLOW_SRC})
target_include_directories(test_sim_slow PRIVATE ${CMAKE_SOURCE_DIR}/sim/src)
target_link_libraries(test_sim_slow PRIVATE rig::sim rig::common GTest::gtest_main)
gtest_discover_tests(test_sim_slow PROPERTIES LABELS slow TIMEOUT 900 DISCOVERY_TIMEOUT 60)
