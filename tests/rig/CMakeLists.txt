# The rig executable's command-line conventions: --version, exit status, "rig: " messages.
if(TARGET rig)
  add_test(NAME RigCli.VersionExitStatusAndMessages
           COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/rig_cli_test.sh $<TARGET_FILE:rig> ${PROJECT_VERSION})
  set_tests_properties(RigCli.VersionExitStatusAndMessages PROPERTIES LABELS unit TIMEOUT 60)
endif()
