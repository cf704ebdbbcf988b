# libFuzzer targets for the pure wire formats (rig::daq). Built only with
# -DRIG_FUZZ=ON and clang (e.g. CXX=clang++ cmake -S . -B build-fuzz -DRIG_FUZZ=ON).
# The parsers are compiled again into each target so that libFuzzer's coverage
# instrumentation sees them. Each target also gets a ctest entry (label "fuzz") that
# fuzzes for RIG_FUZZ_SECONDS seconds from the seed corpus in corpus/<target>/; new inputs
# go to the build tree, never into the source tree.

# Replays of the seed corpora and of regressions/<target>/ (inputs that once crashed a
# target, kept forever) through replay_main.cpp: ordinary tests in every build (label
# unit), so the sanitizer preset runs them too. The wire targets link rig::daq, the config
# and control-request ones rig::control, the web routes one rigd_servers, the method and
# force-table ones rig::common.
set(RIG_FUZZ_REPLAY_WIRE fuzz_cas22 fuzz_cas10 fuzz_and18 fuzz_ci600_reply fuzz_indicator_framer fuzz_esm303_reply)
set(RIG_FUZZ_REPLAY_CONTROL fuzz_rigd_config fuzz_control_request)
set(RIG_FUZZ_REPLAY_COMMON fuzz_method_json fuzz_force_table)
function(rig_fuzz_replay t lib)
  add_executable(${t}_replay ${CMAKE_CURRENT_SOURCE_DIR}/${t}.cpp ${CMAKE_CURRENT_SOURCE_DIR}/replay_main.cpp)
  target_link_libraries(${t}_replay PRIVATE ${lib})
  add_test(NAME ${t}_replay COMMAND ${t}_replay ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${t}
                                                ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${t})
  set_tests_properties(${t}_replay PROPERTIES LABELS unit TIMEOUT 120)
endfunction()
if(TARGET rig_daq)
  foreach(t ${RIG_FUZZ_REPLAY_WIRE})
    rig_fuzz_replay(${t} rig::daq)
  endforeach()
endif()
foreach(t ${RIG_FUZZ_REPLAY_CONTROL})
  rig_fuzz_replay(${t} rig::control)
endforeach()
if(TARGET rigd_servers)
  rig_fuzz_replay(fuzz_web_routes rigd_servers)
endif()
foreach(t ${RIG_FUZZ_REPLAY_COMMON})
  rig_fuzz_replay(${t} rig::common)
endforeach()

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

# The readers of rig::control (config, control protocol), rigd's web routes and the method
# JSON reader, likewise instrumented (they are small: compiled again rather than
# instrumenting all of common).
add_library(rig_readers_fuzz STATIC
  ${CMAKE_SOURCE_DIR}/control/src/config.cpp ${CMAKE_SOURCE_DIR}/control/src/control_protocol.cpp
  ${CMAKE_SOURCE_DIR}/control/src/web_access.cpp
  ${CMAKE_SOURCE_DIR}/tools/rigd/web_routes.cpp
  ${CMAKE_SOURCE_DIR}/common/src/method.cpp ${CMAKE_SOURCE_DIR}/common/src/method_io.cpp
  ${CMAKE_SOURCE_DIR}/common/src/paths.cpp
  ${CMAKE_SOURCE_DIR}/common/src/text.cpp)  # the operator/reason checks of the control requests and the config's numbers
target_include_directories(rig_readers_fuzz PUBLIC ${CMAKE_SOURCE_DIR}/control/include ${CMAKE_SOURCE_DIR}/tools/rigd
                                                    ${CMAKE_SOURCE_DIR}/common/include)
# The config parses the frame format and indicator mode with daq's wire functions.
target_link_libraries(rig_readers_fuzz PUBLIC rig_daq_wire_fuzz tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json)
target_compile_options(rig_readers_fuzz PRIVATE -fsanitize=fuzzer-no-link ${RIG_FUZZ_FLAGS})
set(RIG_FUZZ_READER_TARGETS fuzz_rigd_config fuzz_method_json fuzz_control_request fuzz_web_routes)
# The CSV reader and the force-table parser (rig import-reference --forces), instrumented;
# the embedded reference tables and the specimen code come from rig::common.
add_library(rig_reference_fuzz STATIC ${CMAKE_SOURCE_DIR}/common/src/csv.cpp ${CMAKE_SOURCE_DIR}/common/src/reference.cpp)
target_link_libraries(rig_reference_fuzz PUBLIC rig::common)
target_compile_options(rig_reference_fuzz PRIVATE -fsanitize=fuzzer-no-link ${RIG_FUZZ_FLAGS})
set(RIG_FUZZ_COMMON_TARGETS fuzz_force_table)

foreach(t ${RIG_FUZZ_TARGETS} ${RIG_FUZZ_READER_TARGETS} ${RIG_FUZZ_COMMON_TARGETS})
  add_executable(${t} ${CMAKE_CURRENT_SOURCE_DIR}/${t}.cpp)
  if(t IN_LIST RIG_FUZZ_COMMON_TARGETS)
    target_link_libraries(${t} PRIVATE rig_reference_fuzz)
  elseif(t IN_LIST RIG_FUZZ_READER_TARGETS)
    target_link_libraries(${t} PRIVATE rig_readers_fuzz)
  else()
    target_link_libraries(${t} PRIVATE rig_daq_wire_fuzz)
  endif()
  target_compile_options(${t} PRIVATE -fsanitize=fuzzer ${RIG_FUZZ_FLAGS})
  target_link_options(${t} PRIVATE -fsanitize=fuzzer,address,undefined)
  set(work ${CMAKE_CURRENT_BINARY_DIR}/corpus/${t})
  file(MAKE_DIRECTORY ${work})
  add_test(NAME ${t}
           COMMAND ${t} -max_total_time=${RIG_FUZZ_SECONDS} -print_final_stats=1
                   ${work} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${t} ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${t})
  set_tests_properties(${t} PROPERTIES LABELS fuzz TIMEOUT 300)
endforeach()
