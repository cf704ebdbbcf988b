file(GLOB RIG_COMMON_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(rig_common ${RIG_COMMON_SOURCES})
add_library(rig::common ALIAS rig_common)
target_include_directories(rig_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                      PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_compile_definitions(rig_common PRIVATE RIG_BUILD_ID="${RIG_GIT_DESCRIBE}"
                                              RIG_VERSION="${PROJECT_VERSION}")
target_link_libraries(rig_common PRIVATE Boost::boost nlohmann_json::nlohmann_json)
