# rig::report: the SVG plot and the figures, and an independent XML parser over one.
file(GLOB SRC CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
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
else()
  # No xmllint (libxml2-utils, installed by tools/scripts/install-deps.sh): the check is
  # skipped on a developer's machine and fails under RIG_REQUIRE_ALL=1 (CI), so it cannot
  # pass there without running.
  add_test(NAME report_svg_xmllint_parse
           COMMAND sh -c "echo 'xmllint (libxml2-utils) not found at configure time'; [ \"$RIG_REQUIRE_ALL\" != 1 ] || exit 1; exit 77")
  set_tests_properties(report_svg_xmllint_parse PROPERTIES LABELS unit SKIP_RETURN_CODE 77)
endif()
