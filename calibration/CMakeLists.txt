# rig::calibration: the twin against the lab's measurements -- where db meets sim.
# Replay a stored trial in the twin, calibrate the twin's contact parameters (paper eq. 6),
# validate it, and assemble the report. The search and the calibration record are pure
# (common only); the use cases read the store, run the twin and return structs; the files
# named render_* turn those structs into text, CSV and figures (through rig::report).
file(GLOB RIG_CALIBRATION_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(rig_calibration ${RIG_CALIBRATION_SOURCES})
add_library(rig::calibration ALIAS rig_calibration)
target_include_directories(rig_calibration PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                           PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(rig_calibration PUBLIC rig::common rig::db rig::sim rig::report rig::campaign
                                      PRIVATE nlohmann_json::nlohmann_json spdlog::spdlog Threads::Threads)
