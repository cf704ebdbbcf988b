# rigd: the acquisition daemon. Its configuration, the control protocol's messages and the
# JSON form of the records are rig::control's (control/README.md), shared with `rig`.

# The control socket's and the browser view's servers (Boost.Asio, Beast) and the browser
# view's routing (pure, web_routes.hpp: the tests and the fuzzer drive it directly): their
# own library because the tests drive them with real clients, and compiled once for rigd
# and the tests (the servers are the slowest files of the build).
add_library(rigd_servers STATIC control_server.cpp web_server.cpp web_routes.cpp)
target_include_directories(rigd_servers PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(rigd_servers PUBLIC rig::control spdlog::spdlog nlohmann_json::nlohmann_json Threads::Threads)

# The daemon's objects (daemon.hpp lists them): a library so that tests/rigd drives the
# sessions, the instruments and the storage on an io_context of its own, without sockets.
add_library(rigd_daemon STATIC daemon.cpp instance_lock.cpp instruments.cpp session_wiring.cpp storage.cpp ticker.cpp idle_watch.cpp
                               trial_session.cpp trial_start.cpp trial_end_event.cpp motion_session.cpp status.cpp control_front_end.cpp
                               web_front_end.cpp web_documents.cpp notify.cpp)
target_include_directories(rigd_daemon PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(rigd_daemon PUBLIC rigd_servers rig::control rig::daq rig::db spdlog::spdlog nlohmann_json::nlohmann_json
                      Threads::Threads PRIVATE rig::report PkgConfig::LIBSYSTEMD)

add_executable(rigd main.cpp rigd_main.cpp)
target_link_libraries(rigd PRIVATE rigd_daemon rig::cli_docs CLI11::CLI11 spdlog::spdlog)
install(TARGETS rigd RUNTIME DESTINATION bin)

# The browser view's files beside the rigd binary (where rigd looks by default, and
# installed to share/soilrig/web): the pages (web/static) and uPlot's dist files from
# `npm ci` of web/package-lock.json (the browser fetches nothing from outside).
find_program(RIG_NPM npm)
set(RIGD_WEB_OUT ${CMAKE_CURRENT_BINARY_DIR}/web)
set(RIGD_NPM_DIR ${CMAKE_CURRENT_BINARY_DIR}/web-npm)
file(GLOB RIGD_WEB_STATIC CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/web/static/*)
if(RIG_NPM)
  add_custom_command(
    OUTPUT ${RIGD_WEB_OUT}/uPlot.iife.min.js ${RIGD_WEB_OUT}/uPlot.min.css
    COMMAND ${CMAKE_COMMAND} -E make_directory ${RIGD_NPM_DIR} ${RIGD_WEB_OUT}
    COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_CURRENT_SOURCE_DIR}/web/package.json
            ${CMAKE_CURRENT_SOURCE_DIR}/web/package-lock.json ${RIGD_NPM_DIR}
    COMMAND ${RIG_NPM} ci --no-audit --no-fund --silent --prefix ${RIGD_NPM_DIR}
    COMMAND ${CMAKE_COMMAND} -E copy ${RIGD_NPM_DIR}/node_modules/uplot/dist/uPlot.iife.min.js
            ${RIGD_NPM_DIR}/node_modules/uplot/dist/uPlot.min.css ${RIGD_WEB_OUT}
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/web/package-lock.json
    COMMENT "npm ci: uPlot for rigd's browser view")
  set(RIGD_UPLOT ${RIGD_WEB_OUT}/uPlot.iife.min.js ${RIGD_WEB_OUT}/uPlot.min.css)
else()
  message(WARNING "npm not found: rigd's browser view is built without its plots (install-deps.sh installs npm)")
endif()
add_custom_target(rigd_web ALL
  COMMAND ${CMAKE_COMMAND} -E make_directory ${RIGD_WEB_OUT}
  COMMAND ${CMAKE_COMMAND} -E copy_if_different ${RIGD_WEB_STATIC} ${RIGD_WEB_OUT}
  DEPENDS ${RIGD_UPLOT} ${RIGD_WEB_STATIC})
add_dependencies(rigd rigd_web)
install(DIRECTORY ${RIGD_WEB_OUT}/ DESTINATION share/soilrig/web)
