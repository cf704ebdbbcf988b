# The shipped units (rigd's, and the backup's service and timer) must pass
# `systemd-analyze verify` (with ExecStart pointing at the binaries built here, since
# verify checks that they exist) and keep a low exposure in `systemd-analyze security
# --offline` (verify_unit.sh).
find_program(SYSTEMD_ANALYZE systemd-analyze)
if(SYSTEMD_ANALYZE)
  add_test(NAME systemd_unit_verify
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/verify_unit.sh ${SYSTEMD_ANALYZE}
                   ${CMAKE_SOURCE_DIR}/systemd $<TARGET_FILE:rigd> $<TARGET_FILE:rig>
                   ${CMAKE_CURRENT_BINARY_DIR}/unit)
  set_tests_properties(systemd_unit_verify PROPERTIES LABELS unit)
endif()

# Documentation= points at installed files; rigd's exit 2 is the unit's
# RestartPreventExitStatus=; the backup unit's command line runs with rig (unit_contract.sh).
add_test(NAME systemd_unit_contract
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/unit_contract.sh ${CMAKE_COMMAND} ${CMAKE_BINARY_DIR}
                 ${CMAKE_SOURCE_DIR}/systemd $<TARGET_FILE:rigd> $<TARGET_FILE:rig>
                 ${CMAKE_CURRENT_BINARY_DIR}/contract)
set_tests_properties(systemd_unit_contract PROPERTIES LABELS unit)

# The udev rule (60-soilrig.rules) parses and gives group soilrig the four USB-serial
# vendors' adapters (udev_rule.sh; the package test runs udevadm test on it installed).
add_test(NAME systemd_udev_rule COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/udev_rule.sh ${CMAKE_SOURCE_DIR}/systemd)
set_tests_properties(systemd_udev_rule PROPERTIES LABELS unit)
