# Executables: rigd (daemon), rig (technician's CLI), rig-emulate (instrument
# emulators), benchmarks. Each lives in its own folder.
file(GLOB RIG_TOOL_DIRS LIST_DIRECTORIES true CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(dir ${RIG_TOOL_DIRS})
  if(IS_DIRECTORY ${dir} AND EXISTS ${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
