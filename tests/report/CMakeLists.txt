# rig_report (figures, calibration search, reference data) and rig_replay (import,
# calibrate, validate, report against the store and the twin).
file(GLOB SRC CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/unit/*.cpp)
add_executable(test_report ${SRC})
target_link_libraries(test_report PRIVATE rig::report GTest::gtest_main)
gtest_discover_tests(test_report PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)

find_program(XMLLINT xmllint)
if(XMLLINT)
  # An independent XML parser over a figure the unit test writes (well-formedness).
  add_test(NAME report_svg_xmllint
           COMMAND ${CMAKE_COMMAND} -E env RIG_SVG_OUT=${CMAKE_CURRENT_BINARY_DIR}/xmllint_check.svg
                   $<TARGET_FILE:test_report> --gtest_filter=Svg.WritesFigureForXmllint)
  add_test(NAME report_svg_xmllint_parse COMMAND ${XMLLINT} --noout ${CMAKE_CURRENT_BINARY_DIR}/xmllint_check.svg)
  set_tests_properties(report_svg_xmllint PROPERTIES LABELS unit FIXTURES_SETUP svgfile)
  set_tests_properties(report_svg_xmllint_parse PROPERTIES LABELS unit FIXTURES_REQUIRED svgfile)
endif()

if(TARGET rig_replay)
  file(GLOB SRC_REPLAY CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/replay/*.cpp)
  if(SRC_REPLAY)
    add_executable(test_replay ${SRC_REPLAY})
    target_link_libraries(test_replay PRIVATE rig::replay GTest::gtest_main nlohmann_json::nlohmann_json)
    gtest_discover_tests(test_replay PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)
  endif()
  if(TARGET rig)
    # The whole chain through the `rig` executable on a fresh database (label slow).
    file(GLOB SRC_E2E CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/e2e/*.cpp)
    add_executable(test_report_e2e ${SRC_E2E})
    target_link_libraries(test_report_e2e PRIVATE rig::replay GTest::gtest_main)
    target_compile_definitions(test_report_e2e PRIVATE RIG_EXE="$<TARGET_FILE:rig>")
    add_dependencies(test_report_e2e rig)
    # The bar test calibrates twelve conditions at the real extraction speed: about 30 min
    # on 2 cores (tests/report/e2e/e2e_calibration_test.cpp).
    gtest_discover_tests(test_report_e2e PROPERTIES LABELS "slow;e2e" TIMEOUT 3600 DISCOVERY_TIMEOUT 60)
  endif()
endif()
