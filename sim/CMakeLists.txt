# rig::sim — the DEM twin (sim/README.md). Sources under src/, public headers
# under include/rig/sim/. Depends on rig::common only.
file(GLOB RIG_SIM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/src/contact/*.cpp)
add_library(rig_sim ${RIG_SIM_SOURCES})
add_library(rig::sim ALIAS rig_sim)
target_include_directories(rig_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                   PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(rig_sim PUBLIC rig::common
                              PRIVATE nlohmann_json::nlohmann_json tomlplusplus::tomlplusplus
                                      spdlog::spdlog Threads::Threads)

# The contact loop is arithmetic-bound: -march=native (FMA, AVX) gives ~10 % (bench_sim:
# 12.7 -> 14.0 M particle-steps/s). The twin is built where it runs (README set-up), so it is
# on by default; turn it off for binaries meant for other machines. Results are
# deterministic per binary either way.
option(RIG_SIM_NATIVE "Build rig_sim with -march=native" ON)
if(RIG_SIM_NATIVE AND CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(rig_sim PRIVATE -march=native)
endif()
# No floating-point contraction (a*b+c fused into one FMA) in the twin or in code that
# inlines its contact laws (rig sim contact, the tests): with contraction the compiler
# decides per inlining context where to fuse, so moving a line of the force code between
# functions changes the rounding and, over a few thousand steps of a chaotic granular
# bed, the curve (-0.8 % on a compressive peak). Without it a seed's result depends only
# on the source's arithmetic, which tests/sim/golden_test.cpp pins bit for bit. The inner
# loop's multiply-adds are fused by hand instead (rig/sim/contact/fused.hpp, std::fma),
# which keeps contraction's speed.
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(rig_sim PUBLIC -ffp-contract=off)
endif()
