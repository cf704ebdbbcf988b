# rig::campaign: task files, results, the in-process run against the `rig sim task` worker,
# the manifest, status and the Slurm executor's rounds against a fake sbatch/squeue/scancel
# (campaign_round_test.cpp) (unit); the Slurm executor against a real local cluster (label slurm: .ci/run starts one
# with tools/scripts/slurm-local.sh).
add_executable(test_campaign campaign_task_test.cpp campaign_round_test.cpp)
target_link_libraries(test_campaign PRIVATE rig::campaign rig::test_support GTest::gtest_main)
target_compile_definitions(test_campaign PRIVATE RIG_EXE="$<TARGET_FILE:rig>")
add_dependencies(test_campaign rig)
gtest_discover_tests(test_campaign PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)

add_test(NAME campaign_slurm COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/campaign_slurm_test.sh $<TARGET_FILE:rig>)
set_tests_properties(campaign_slurm PROPERTIES LABELS slurm SKIP_RETURN_CODE 77 TIMEOUT 600)
