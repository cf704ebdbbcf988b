# rig::sim — the DEM twin (DESIGN.md "The DEM twin"). Sources under src/, public headers
# under include/rig/sim/. Depends on rig::common only.
file(GLOB RIG_SIM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(rig_sim ${RIG_SIM_SOURCES})
add_library(rig::sim ALIAS rig_sim)
target_include_directories(rig_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                   PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(rig_sim PUBLIC rig::common
                              PRIVATE nlohmann_json::nlohmann_json tomlplusplus::tomlplusplus
                                      spdlog::spdlog Threads::Threads)
