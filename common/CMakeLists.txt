# rig::common: units, the test protocol, curves and their analysis, statistics, CSV, and
# the paper's reference tables (common/reference/*.csv, compiled in so a fresh install
# needs no data files; regenerated when a CSV changes). Depends on nothing of ours.
set(RIG_REFERENCE_DIR ${CMAKE_CURRENT_SOURCE_DIR}/reference)
file(GLOB RIG_REFERENCE_CSV CONFIGURE_DEPENDS ${RIG_REFERENCE_DIR}/*.csv)
set(RIG_REFERENCE_CPP ${CMAKE_CURRENT_BINARY_DIR}/reference_embedded.cpp)
string(REPLACE ";" "|" RIG_REFERENCE_CSV_ARG "${RIG_REFERENCE_CSV}")
add_custom_command(
  OUTPUT ${RIG_REFERENCE_CPP}
  COMMAND ${CMAKE_COMMAND} -DOUT=${RIG_REFERENCE_CPP} "-DFILES=${RIG_REFERENCE_CSV_ARG}"
          -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_reference.cmake
  DEPENDS ${RIG_REFERENCE_CSV} ${CMAKE_CURRENT_SOURCE_DIR}/embed_reference.cmake
  COMMENT "Embedding reference tables" VERBATIM)

file(GLOB RIG_COMMON_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(rig_common ${RIG_COMMON_SOURCES} ${RIG_REFERENCE_CPP})
add_library(rig::common ALIAS rig_common)
target_include_directories(rig_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                      PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_compile_definitions(rig_common PRIVATE RIG_BUILD_ID="${RIG_GIT_DESCRIBE}"
                                              RIG_VERSION="${PROJECT_VERSION}")
target_link_libraries(rig_common PRIVATE Boost::boost nlohmann_json::nlohmann_json tomlplusplus::tomlplusplus)
install(FILES ${RIG_REFERENCE_CSV} ${RIG_REFERENCE_DIR}/README.md DESTINATION share/soilrig/reference)
