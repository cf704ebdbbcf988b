# DEM twin verification: closed forms, conserved quantities and bit-identity against the
# stored curves in data/ (golden_test.cpp). Long physics runs are in test_sim_slow (label "slow").
file(GLOB SRC CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
add_executable(test_sim ${SRC})
target_include_directories(test_sim PRIVATE ${CMAKE_SOURCE_DIR}/sim/src)
target_compile_definitions(test_sim PRIVATE RIG_SIM_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")
target_link_libraries(test_sim PRIVATE rig::sim rig::common GTest::gtest_main)
gtest_discover_tests(test_sim PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)

file(GLOB SLOW_SRC CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_slow.cpp)
add_executable(test_sim_slow ${SLOW_SRC})
target_include_directories(test_sim_slow PRIVATE ${CMAKE_SOURCE_DIR}/sim/src)
target_link_libraries(test_sim_slow PRIVATE rig::sim rig::common GTest::gtest_main)
gtest_discover_tests(test_sim_slow PROPERTIES LABELS slow TIMEOUT 900 DISCOVERY_TIMEOUT 60)

# The `rig sim contact` curves, compared byte for byte with the stored ones.
if(TARGET rig)
  foreach(pair particle_particle particle_container particle_tool)
    add_test(NAME SimContactGolden.${pair}
             COMMAND ${CMAKE_COMMAND} -DRIG=$<TARGET_FILE:rig> -DPAIR=${pair}
                     -DGOLDEN=${CMAKE_CURRENT_SOURCE_DIR}/data/contact_${pair}.csv
                     -P ${CMAKE_CURRENT_SOURCE_DIR}/contact_golden.cmake)
    set_tests_properties(SimContactGolden.${pair} PROPERTIES LABELS unit)
  endforeach()
endif()

# `rig sim bed --height-mm` keeps the specimen's water content (the water mass scales with
# the dry mass): the override used to fail the specimen's own mass check.
if(TARGET rig)
  add_test(NAME SimCli.HeightOverrideKeepsTheWaterContent
           COMMAND rig sim bed --texture "sandy loam" --water 15 --height-mm 35 --seed 1)
  set_tests_properties(SimCli.HeightOverrideKeepsTheWaterContent PROPERTIES LABELS unit
                       PASS_REGULAR_EXPRESSION "\"water_content_pct\":15\\.0,\"height_mm\":35\\.0")
endif()
