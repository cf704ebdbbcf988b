# One GoogleTest suite per library (tests/<lib>/) plus end-to-end tests (tests/e2e/) and
# the reliability suites (tests/reliability/), on the shared fixtures of tests/support/.
# Labels: "unit", "e2e", "reliability", "slow" (long physics runs; CI runs them too), "slurm"
# (a local Slurm cluster: tools/scripts/slurm-local.sh start; .ci/run starts one).
add_subdirectory(support)
file(GLOB RIG_TEST_DIRS LIST_DIRECTORIES true CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(dir ${RIG_TEST_DIRS})
  if(IS_DIRECTORY ${dir} AND EXISTS ${dir}/CMakeLists.txt AND NOT dir STREQUAL ${CMAKE_CURRENT_SOURCE_DIR}/support)
    add_subdirectory(${dir})
  endif()
endforeach()
