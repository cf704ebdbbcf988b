# The shipped unit must pass `systemd-analyze verify` (with ExecStart pointing at the
# binary built here, since verify checks that it exists) and keep a low exposure in
# `systemd-analyze security --offline`.
find_program(SYSTEMD_ANALYZE systemd-analyze)
if(SYSTEMD_ANALYZE)
  add_test(NAME systemd_unit_verify
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/verify_unit.sh ${SYSTEMD_ANALYZE}
                   ${CMAKE_SOURCE_DIR}/systemd $<TARGET_FILE:rigd> ${CMAKE_CURRENT_BINARY_DIR}/unit)
  set_tests_properties(systemd_unit_verify PROPERTIES LABELS unit)
endif()

# Documentation= points at installed files; rigd's exit 2 is the unit's
# RestartPreventExitStatus= (unit_contract.sh).
add_test(NAME systemd_unit_contract
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/unit_contract.sh ${CMAKE_COMMAND} ${CMAKE_BINARY_DIR}
                 ${CMAKE_SOURCE_DIR}/systemd $<TARGET_FILE:rigd> ${CMAKE_CURRENT_BINARY_DIR}/contract)
set_tests_properties(systemd_unit_contract PROPERTIES LABELS unit)
