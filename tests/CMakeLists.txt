# One GoogleTest suite per library (tests/<lib>/) plus end-to-end tests (tests/e2e/).
# Labels: "unit", "e2e", "slow" (long physics runs; CI runs them too).
file(GLOB RIG_TEST_DIRS LIST_DIRECTORIES true CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(dir ${RIG_TEST_DIRS})
  if(IS_DIRECTORY ${dir} AND EXISTS ${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
