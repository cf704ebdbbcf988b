# rig-emulate: CI-600A indicator and ESM303 stand emulators on pseudo-terminals.
# rig_emulate_core holds the pure parts (wire formats, soil law, stand kinematics,
# config) so the tests can check them directly; the executable adds the I/O.
# Deliberately independent of rig::daq: the daemon's parsers are tested against this.
file(GLOB RIG_EMULATE_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(rig_emulate_core STATIC ${RIG_EMULATE_CORE_SOURCES})
add_library(rig::emulate_core ALIAS rig_emulate_core)
target_include_directories(rig_emulate_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(rig_emulate_core PUBLIC rig::common PRIVATE tomlplusplus::tomlplusplus)

file(GLOB RIG_EMULATE_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/app/*.cpp)
add_executable(rig-emulate ${RIG_EMULATE_APP_SOURCES})
target_link_libraries(rig-emulate PRIVATE rig_emulate_core rig::cli_docs CLI11::CLI11 spdlog::spdlog
                                          nlohmann_json::nlohmann_json Threads::Threads)
install(TARGETS rig-emulate RUNTIME DESTINATION bin)
