# rig::campaign: a twin run as a self-contained task (one JSON file in, one out) and the
# executors that run rounds of tasks: this process's threads, or a Slurm cluster through
# sbatch/squeue/scancel on a shared campaign folder. Depends on common and sim; the
# calibration hands its per-seed runs to it (calibration/src/twin_setup.cpp).
file(GLOB RIG_CAMPAIGN_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(rig_campaign ${RIG_CAMPAIGN_SOURCES})
add_library(rig::campaign ALIAS rig_campaign)
target_include_directories(rig_campaign PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(rig_campaign PUBLIC rig::common rig::sim
                                   PRIVATE nlohmann_json::nlohmann_json spdlog::spdlog Threads::Threads)
