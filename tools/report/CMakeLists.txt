# rig_report: figures (SVG), the calibration search, the shipped reference data and the
# report tables -- depends on rig::common only, so it is unit-testable on its own.
# rig_replay: where db meets sim (DESIGN.md): replay, calibration driver, validation and
# report assembly for the `rig` CLI and the calibration benchmark. Built when rig_db and
# rig_sim exist.

# The paper's tables (tools/data/reference/*.csv) compiled in, so a fresh install needs no
# data files (issue 3 §3). Regenerated when a CSV changes.
set(RIG_REFERENCE_DIR ${CMAKE_CURRENT_SOURCE_DIR}/../data/reference)
file(GLOB RIG_REFERENCE_CSV CONFIGURE_DEPENDS ${RIG_REFERENCE_DIR}/*.csv)
set(RIG_REFERENCE_CPP ${CMAKE_CURRENT_BINARY_DIR}/reference_embedded.cpp)
string(REPLACE ";" "|" RIG_REFERENCE_CSV_ARG "${RIG_REFERENCE_CSV}")
add_custom_command(
  OUTPUT ${RIG_REFERENCE_CPP}
  COMMAND ${CMAKE_COMMAND} -DOUT=${RIG_REFERENCE_CPP} "-DFILES=${RIG_REFERENCE_CSV_ARG}"
          -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_reference.cmake
  DEPENDS ${RIG_REFERENCE_CSV} ${CMAKE_CURRENT_SOURCE_DIR}/embed_reference.cmake
  COMMENT "Embedding reference tables" VERBATIM)

file(GLOB RIG_REPORT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(rig_report ${RIG_REPORT_SOURCES} ${RIG_REFERENCE_CPP})
add_library(rig::report ALIAS rig_report)
target_include_directories(rig_report PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                      PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(rig_report PUBLIC rig::common PRIVATE nlohmann_json::nlohmann_json)
install(FILES ${RIG_REFERENCE_CSV} ${RIG_REFERENCE_DIR}/README.md DESTINATION share/soilrig/reference)

file(GLOB RIG_REPLAY_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/replay/*.cpp)
if(TARGET rig_db AND TARGET rig_sim AND RIG_REPLAY_SOURCES)
  add_library(rig_replay ${RIG_REPLAY_SOURCES})
  add_library(rig::replay ALIAS rig_replay)
  target_include_directories(rig_replay PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                        PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/replay)
  target_link_libraries(rig_replay PUBLIC rig_report rig_db rig_sim
                                   PRIVATE nlohmann_json::nlohmann_json spdlog::spdlog Threads::Threads)
  # The `rig` CLI (tools/rig/CMakeLists.txt, not ours) links rig_db/rig_sim/... when they
  # exist but does not know rig_replay; its cmd_replay/calibrate/validate/report/reference
  # files need it. `rig` is defined after this directory (alphabetical), so link at the end
  # of the top-level configure. (Asked the lead to add rig_replay to that list instead.)
  cmake_language(DEFER DIRECTORY ${CMAKE_SOURCE_DIR} CALL _rig_link_replay_into_cli)
  function(_rig_link_replay_into_cli)
    if(TARGET rig)
      target_link_libraries(rig PRIVATE rig_replay)
    endif()
  endfunction()
endif()
