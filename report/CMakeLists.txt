# rig::report: rendering only -- SVG axes, ticks, legends, series, bands and peak marks
# (svg_plot.hpp; titles fitted by text_fit.hpp) and the product's figures (figures.hpp:
# force-displacement overlays, one trial with its peaks and an extraction zoom, replicates
# with their mean ± SD from series_band.hpp, peak force against water content). Takes plain data; depends on rig::common only, so any tool can draw a figure
# without the database or the twin.
file(GLOB RIG_REPORT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(rig_report ${RIG_REPORT_SOURCES})
add_library(rig::report ALIAS rig_report)
target_include_directories(rig_report PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                      PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(rig_report PUBLIC rig::common)
