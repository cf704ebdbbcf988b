# rig::daq — instrument wire formats (pure), serial transport (libserialport + Boost.Asio)
# and the asynchronous drivers of the CI-600A indicator and the ESM303 stand (README.md
# here gives the wire formats). Depends on rig::common only.
file(GLOB RIG_DAQ_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(rig_daq ${RIG_DAQ_SOURCES})
add_library(rig::daq ALIAS rig_daq)
target_include_directories(rig_daq PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                   PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
# Asio is used header-only (Boost 1.74); the public driver headers take an io_context.
# BOOST_ASIO_NO_DEPRECATED keeps us off the pre-Networking-TS names.
target_compile_definitions(rig_daq PUBLIC BOOST_ASIO_NO_DEPRECATED)
target_link_libraries(rig_daq
  PUBLIC rig::common Boost::boost spdlog::spdlog Threads::Threads
  PRIVATE PkgConfig::LIBSERIALPORT)

# The pure wire-format sources, listed for the fuzz targets (tests/fuzz), which compile
# them again with coverage instrumentation.
set(RIG_DAQ_WIRE_SOURCES
  ${CMAKE_CURRENT_SOURCE_DIR}/src/errors.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/weight.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/ci600_frame.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/ci600_command.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/ci600_framer.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/line_framer.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/esm303_protocol.cpp
  CACHE INTERNAL "rig::daq pure wire-format sources")
