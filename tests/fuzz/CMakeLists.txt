# libFuzzer targets for the pure wire formats (rig::daq). Built only with
# -DRIG_FUZZ=ON and clang (e.g. CXX=clang++ cmake -S . -B build-fuzz -DRIG_FUZZ=ON).
# The parsers are compiled again into each target so that libFuzzer's coverage
# instrumentation sees them. Each target also gets a ctest entry (label "fuzz") that
# fuzzes for RIG_FUZZ_SECONDS seconds from the seed corpus in corpus/<target>/; new inputs
# go to the build tree, never into the source tree.
if(NOT RIG_FUZZ)
  return()
endif()
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(WARNING "RIG_FUZZ=ON needs clang (libFuzzer); fuzz targets skipped with ${CMAKE_CXX_COMPILER_ID}")
  return()
endif()

set(RIG_FUZZ_SECONDS 5 CACHE STRING "Seconds each fuzz ctest entry runs")
set(RIG_FUZZ_TARGETS fuzz_cas22 fuzz_cas10 fuzz_and18 fuzz_ci600_reply fuzz_indicator_framer fuzz_esm303_reply)

set(RIG_FUZZ_FLAGS -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
# The wire sources once, with coverage instrumentation but without libFuzzer's main.
add_library(rig_daq_wire_fuzz STATIC ${RIG_DAQ_WIRE_SOURCES})
target_include_directories(rig_daq_wire_fuzz PUBLIC
  ${CMAKE_SOURCE_DIR}/daq/include $<TARGET_PROPERTY:rig_common,INTERFACE_INCLUDE_DIRECTORIES>)
target_compile_options(rig_daq_wire_fuzz PRIVATE -fsanitize=fuzzer-no-link ${RIG_FUZZ_FLAGS})

foreach(t ${RIG_FUZZ_TARGETS})
  add_executable(${t} ${CMAKE_CURRENT_SOURCE_DIR}/${t}.cpp)
  target_link_libraries(${t} PRIVATE rig_daq_wire_fuzz)
  target_compile_options(${t} PRIVATE -fsanitize=fuzzer ${RIG_FUZZ_FLAGS})
  target_link_options(${t} PRIVATE -fsanitize=fuzzer,address,undefined)
  set(work ${CMAKE_CURRENT_BINARY_DIR}/corpus/${t})
  file(MAKE_DIRECTORY ${work})
  add_test(NAME ${t}
           COMMAND ${t} -max_total_time=${RIG_FUZZ_SECONDS} -print_final_stats=1
                   ${work} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${t})
  set_tests_properties(${t} PROPERTIES LABELS fuzz TIMEOUT 300)
endforeach()
