# rigd: the acquisition daemon. The pure parts (config, control protocol) are a library
# so tests and fuzzers reach them, and so `rig --config` reads rigd's TOML with the
# parser rigd uses (tools/rig links rigd_core). The config holds daq's enums (frame
# format, indicator mode) and parses them with daq's functions: it links rig::daq.
add_library(rigd_core STATIC config.cpp control_protocol.cpp)
target_include_directories(rigd_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(rigd_core PUBLIC rig::common rig::daq PRIVATE tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json)

add_executable(rigd main.cpp rigd_main.cpp daemon.cpp instance_lock.cpp instruments.cpp trial.cpp control_handlers.cpp
                    stand_control.cpp control_server.cpp notify.cpp storage.cpp)
target_link_libraries(rigd PRIVATE rigd_core rig::daq rig::db rig::cli_docs CLI11::CLI11 spdlog::spdlog
                      nlohmann_json::nlohmann_json PkgConfig::LIBSYSTEMD Threads::Threads)
install(TARGETS rigd RUNTIME DESTINATION bin)
