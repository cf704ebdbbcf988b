# bench_calibrate: wall time, simulations and fit of a full twelve-condition calibration
# (goal: under 2 h on 2 cores with 10 seeds).
if(RIG_BUILD_BENCH)
  add_executable(bench_calibrate main.cpp)
  target_link_libraries(bench_calibrate PRIVATE rig::calibration CLI11::CLI11 spdlog::spdlog)
endif()
