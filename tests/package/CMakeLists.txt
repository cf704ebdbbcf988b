# The Debian package installed, upgraded, removed and purged on this machine
# (package_test.sh, label package): root only, and alone (RUN_SERIAL: it puts
# /etc/soilrig/rigd.toml, which a bare `rig` reads, and the soilrig user on the machine for
# its run). Skipped without root (exit 77), failed then under RIG_REQUIRE_ALL=1. .ci/run
# runs it as its own step; `ctest -L package` runs it alone.
add_test(NAME package_install_upgrade_remove
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/package_test.sh ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR})
set_tests_properties(package_install_upgrade_remove PROPERTIES
                     LABELS package RUN_SERIAL TRUE SKIP_RETURN_CODE 77 TIMEOUT 900)
