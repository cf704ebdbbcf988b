cmake_minimum_required(VERSION 3.25)
project(SoilRig VERSION 0.1.0 LANGUAGES CXX)

# SoilRig: acquisition daemon, DEM twin and technician tools for a soil-metal adhesion
# rig. Dependency direction: common <- db, daq, sim, report <- campaign (sim) <- calibration <- tools,
# and common, db, daq <- control (rigd's and rig's shared parts) <- tools (README.md, Layout).

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

option(RIG_BUILD_TESTS "Build the GoogleTest suites" ON)
option(RIG_BUILD_BENCH "Build the benchmark executables" ON)
option(RIG_SANITIZE "Build everything with ASan+UBSan" OFF)
option(RIG_FUZZ "Build the libFuzzer targets (clang only)" OFF)

if(RIG_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

add_compile_options(-Wall -Wextra -Wpedantic)

# RelWithDebInfo (the README's build and CI's) keeps line tables and function names (gcc
# -g1, clang -gline-tables-only: backtraces, perf, sanitizer reports with file:line), not
# full debug info: that is 25-40 % of the compile time of a file that includes Asio, Beast,
# nlohmann-json or CLI11 (measured on tools/rig/cmd_trials.cpp and
# tools/rigd/control_server.cpp, README "Figures"). -DRIG_FULL_DEBUG_INFO=ON for gdb's locals.
option(RIG_FULL_DEBUG_INFO "RelWithDebInfo with full -g (locals for gdb) instead of line tables" OFF)
if(NOT RIG_FULL_DEBUG_INFO)
  if(CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    add_compile_options($<$<CONFIG:RelWithDebInfo>:-gline-tables-only>)
  else()
    add_compile_options($<$<CONFIG:RelWithDebInfo>:-g1>)
  endif()
endif()

find_package(Threads REQUIRED)
find_package(PkgConfig REQUIRED)
find_package(Boost 1.74 REQUIRED)
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(spdlog REQUIRED)
find_package(SQLiteCpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(tomlplusplus REQUIRED)
pkg_check_modules(LIBSERIALPORT REQUIRED IMPORTED_TARGET libserialport)
pkg_check_modules(LIBSYSTEMD IMPORTED_TARGET libsystemd)

# Build identity recorded with every simulation and trial (run metadata).
execute_process(COMMAND git describe --always --dirty --tags
  WORKING_DIRECTORY ${CMAKE_SOURCE_DIR} OUTPUT_VARIABLE RIG_GIT_DESCRIBE
  OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT RIG_GIT_DESCRIBE)
  set(RIG_GIT_DESCRIBE "unknown")
endif()

if(RIG_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
endif()

add_subdirectory(common)
add_subdirectory(db)
add_subdirectory(daq)
add_subdirectory(sim)
add_subdirectory(report)
add_subdirectory(campaign)
add_subdirectory(calibration)
add_subdirectory(control)
add_subdirectory(tools)
add_subdirectory(systemd)
if(RIG_BUILD_TESTS)
  add_subdirectory(tests)
endif()

# The Debian package (cpack -G DEB; tools/scripts/package.sh).
include(cmake/Packaging.cmake)
