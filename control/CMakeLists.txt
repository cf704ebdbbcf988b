# rig::control — what rigd and rig share (README.md here): rigd's configuration schema and
# parser, the control protocol's messages, and the one JSON form of each record (trial,
# specimen, method, calibration). Depends on rig::common, rig::daq (the config holds daq's
# frame format and indicator mode) and rig::db (the records). Public headers under
# include/rig/control/, sources under src/.
file(GLOB RIG_CONTROL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(rig_control ${RIG_CONTROL_SOURCES})
add_library(rig::control ALIAS rig_control)
target_include_directories(rig_control PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                       PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
# nlohmann-json is PUBLIC: records_json.hpp hands out nlohmann::ordered_json.
target_link_libraries(rig_control PUBLIC rig::common rig::daq rig::db nlohmann_json::nlohmann_json
                                  PRIVATE tomlplusplus::tomlplusplus)
