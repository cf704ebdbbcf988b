# bench_calibrate: wall time and number of simulations of a full twelve-condition
# calibration (issue 3 "How we will check"; goal < 2 h on 2 cores with 10 seeds).
# rig_replay is defined in tools/report (after this folder): linked by name.
if(RIG_BUILD_BENCH AND TARGET rig_db AND TARGET rig_sim AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/../report/replay/calibrate.cpp)
  add_executable(bench_calibrate main.cpp)
  target_link_libraries(bench_calibrate PRIVATE rig_replay CLI11::CLI11 spdlog::spdlog)
endif()
