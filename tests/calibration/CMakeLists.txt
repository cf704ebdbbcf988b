# rig::calibration: the pure search and calibration record (unit/), the use cases against
# a real store and the twin (replay/), and the whole chain through the `rig` executable on
# a fresh database (e2e/, label slow).
file(GLOB SRC_UNIT CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/unit/*.cpp)
add_executable(test_calibration ${SRC_UNIT})
target_link_libraries(test_calibration PRIVATE rig::calibration GTest::gtest_main)
gtest_discover_tests(test_calibration PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)

file(GLOB SRC_REPLAY CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/replay/*.cpp)
add_executable(test_replay ${SRC_REPLAY})
target_link_libraries(test_replay PRIVATE rig::calibration GTest::gtest_main nlohmann_json::nlohmann_json)
target_include_directories(test_replay PRIVATE ${CMAKE_SOURCE_DIR}/tests/db)  # synthetic_trial.hpp
gtest_discover_tests(test_replay PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)

file(GLOB SRC_E2E CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/e2e/*.cpp)
add_executable(test_calibration_e2e ${SRC_E2E})
target_link_libraries(test_calibration_e2e PRIVATE rig::calibration rig::test_support GTest::gtest_main)
target_compile_definitions(test_calibration_e2e PRIVATE RIG_EXE="$<TARGET_FILE:rig>")
add_dependencies(test_calibration_e2e rig)
# The bar test calibrates twelve conditions at the real extraction speed: about 20 min on
# 2 cores (e2e/e2e_calibration_test.cpp), so it needs more than test.sh's default 1200 s.
# One label only: a ";" list inside gtest_discover_tests' PROPERTIES is flattened into
# key/value pairs, which silently dropped this TIMEOUT before.
gtest_discover_tests(test_calibration_e2e PROPERTIES LABELS slow TIMEOUT 3600 DISCOVERY_TIMEOUT 60)
