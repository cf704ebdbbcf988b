# rig: the technician's command-line tool. Each command group lives in its own
# cmd_<group>.cpp and registers itself (command_registry.hpp), so adding a group is
# adding a file.
file(GLOB RIG_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(rig ${RIG_CLI_SOURCES})
target_include_directories(rig PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(rig PRIVATE rig::common rig::cli_docs CLI11::CLI11 spdlog::spdlog nlohmann_json::nlohmann_json Threads::Threads)
# rig::control: `rig --config` reads rigd's TOML with rigd's own parser, and the --json
# outputs are the records' one JSON form (control/README.md).
target_link_libraries(rig PRIVATE rig::db rig::daq rig::sim rig::report rig::campaign rig::calibration rig::control)
install(TARGETS rig RUNTIME DESTINATION bin)
