# bench_sim: speed figures of the DEM twin. Prints, never asserts.
if(TARGET rig_sim)
  add_executable(bench_sim main.cpp)  # public headers only (rig/sim/twin.hpp's bed_simulation)
  target_link_libraries(bench_sim PRIVATE rig::sim rig::common CLI11::CLI11)
endif()

# bench_extraction_window: the adhesion peak over the first X mm of the extraction vs the
# whole stroke, at real speed over seeds (the justification of replay.extraction_window_mm).
if(TARGET rig_sim)
  add_executable(bench_extraction_window window_study.cpp)
  target_link_libraries(bench_extraction_window PRIVATE rig::sim rig::common CLI11::CLI11)
endif()

# bench_rate: compressive and adhesive peaks against the penetration speed on the same beds
# (the twin's rate behaviour; sim/README.md "Rate behaviour").
if(TARGET rig_sim AND TARGET rig_calibration)
  add_executable(bench_rate rate_study.cpp)
  target_link_libraries(bench_rate PRIVATE rig::calibration rig::db rig::sim rig::common rig::report CLI11::CLI11)
endif()
