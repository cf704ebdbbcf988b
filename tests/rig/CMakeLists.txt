# The rig executable's command-line conventions: --version, exit status, "rig: " messages.
if(TARGET rig)
  add_test(NAME RigCli.VersionExitStatusAndMessages
           COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/rig_cli_test.sh $<TARGET_FILE:rig> ${PROJECT_VERSION})
  set_tests_properties(RigCli.VersionExitStatusAndMessages PROPERTIES LABELS unit TIMEOUT 60)
endif()

# rig validate --csv -: runs a one-seed calibration first (about 10 s of CPU).
if(TARGET rig)
  add_test(NAME RigCli.ValidateCsvToStdout
           COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/rig_validate_csv_test.sh $<TARGET_FILE:rig>)
  set_tests_properties(RigCli.ValidateCsvToStdout PROPERTIES LABELS e2e TIMEOUT 300)
endif()

# rig specimen add: input checked against itself, errors named by flag.
if(TARGET rig)
  add_test(NAME RigCli.SpecimenInputIsCheckedAgainstItself
           COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/rig_specimen_input_test.sh $<TARGET_FILE:rig>)
  set_tests_properties(RigCli.SpecimenInputIsCheckedAgainstItself PROPERTIES LABELS unit TIMEOUT 60)
endif()

# rig plot and rig report --measured on trials stored through db::Store (no emulated rig):
# valid SVG (xmllint), the measured tables' "–" / empty SD and CV at n = 1.
add_executable(rig_test_make_trials make_trial_db.cpp)
target_link_libraries(rig_test_make_trials PRIVATE rig::db rig::common)
find_program(RIG_XMLLINT xmllint)
if(TARGET rig AND RIG_XMLLINT)
  add_test(NAME RigCli.PlotAndMeasuredReport
           COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/rig_plot_report_test.sh $<TARGET_FILE:rig>
                   $<TARGET_FILE:rig_test_make_trials> ${RIG_XMLLINT})
  set_tests_properties(RigCli.PlotAndMeasuredReport PROPERTIES LABELS unit TIMEOUT 120)
endif()

# rig without RIG_HOME finds the installed rig's database and socket in the system config.
if(TARGET rig)
  add_test(NAME RigCli.SystemConfigGivesTheDefaultPaths
           COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/rig_system_config_test.sh $<TARGET_FILE:rig>)
  set_tests_properties(RigCli.SystemConfigGivesTheDefaultPaths PROPERTIES LABELS unit TIMEOUT 60)
endif()

# rig ports: its table lines up and agrees with --json, by-id links included.
if(TARGET rig)
  add_test(NAME RigCli.PortsTableAndJson COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/rig_ports_test.sh $<TARGET_FILE:rig>)
  set_tests_properties(RigCli.PortsTableAndJson PROPERTIES LABELS unit TIMEOUT 60)
endif()

# The man pages and bash completion the build generates (tools/cli_docs, target cli_docs).
if(TARGET cli_docs)
  add_test(NAME RigCli.ManPagesAndCompletionFromTheCommandLine
           COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/rig_docs_test.sh $<TARGET_FILE:rig> ${PROJECT_BINARY_DIR}/doc)
  set_tests_properties(RigCli.ManPagesAndCompletionFromTheCommandLine PROPERTIES LABELS unit TIMEOUT 60 SKIP_RETURN_CODE 77)
endif()

# rig specimen edit, rig trial exclude|include, and the values that were not measured in
# rig trials / show / series: the rig executable on a database filled through db::Store.
if(TARGET rig)
  add_executable(test_rig_records rig_records_test.cpp)
  target_link_libraries(test_rig_records PRIVATE rig::db rig::common rig::test_support nlohmann_json::nlohmann_json
                                                 GTest::gtest_main)
  target_include_directories(test_rig_records PRIVATE ${CMAKE_SOURCE_DIR}/tests/db)  # synthetic_trial.hpp
  target_compile_definitions(test_rig_records PRIVATE RIG_EXE="$<TARGET_FILE:rig>")
  add_dependencies(test_rig_records rig)
  gtest_discover_tests(test_rig_records PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)
endif()

# rig backup --to FILE | --dir DIR --keep N: what it prints, which database it copies, the
# pruning through the executable, exit 1 and 2 with their messages.
if(TARGET rig)
  add_executable(test_rig_backup rig_backup_test.cpp)
  target_link_libraries(test_rig_backup PRIVATE rig::db rig::common rig::test_support GTest::gtest_main)
  target_include_directories(test_rig_backup PRIVATE ${CMAKE_SOURCE_DIR}/tests/db)  # synthetic_trial.hpp
  target_compile_definitions(test_rig_backup PRIVATE RIG_EXE="$<TARGET_FILE:rig>")
  add_dependencies(test_rig_backup rig)
  gtest_discover_tests(test_rig_backup PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)
endif()

# rig sim run: the per-seed summary, curve and metadata files; the pore field's columns.
if(TARGET rig)
  add_test(NAME RigCli.SimRunSummaryAndPoreColumns
           COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/rig_sim_run_test.sh $<TARGET_FILE:rig>)
  set_tests_properties(RigCli.SimRunSummaryAndPoreColumns PROPERTIES LABELS unit TIMEOUT 120)
endif()

# The web page's Start refuses an operator with control characters or over 100 characters
# (rigd's Daemon::start_trial, the check the control socket's parser also makes).
find_package(Python3 COMPONENTS Interpreter)
if(Python3_FOUND AND TARGET rigd AND TARGET rig AND TARGET rig-emulate)
  add_test(NAME Web.StartRefusesControlCharactersInTheOperator
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/web_start_text_test.py ${CMAKE_BINARY_DIR}/tools)
  set_tests_properties(Web.StartRefusesControlCharactersInTheOperator PROPERTIES LABELS e2e TIMEOUT 120)
endif()

# rig probe on rig-emulate's pseudo-terminals and a silent one: the table, the TOML sections,
# --json, --write (backup, other sections and comments kept, rigd loads it) and its refusal.
if(TARGET rig AND TARGET rig-emulate AND TARGET rigd)
  add_test(NAME RigCli.ProbeFindsTheEmulatedInstruments
           COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/rig_probe_test.sh $<TARGET_FILE:rig> $<TARGET_FILE:rig-emulate>
                   $<TARGET_FILE:rigd> ${CMAKE_SOURCE_DIR}/systemd/rigd.toml)
  set_tests_properties(RigCli.ProbeFindsTheEmulatedInstruments PROPERTIES LABELS e2e TIMEOUT 60)
endif()

# rig probe --write's text edit of rigd's TOML, on its own (the source compiled again here).
add_executable(test_probe_config_text probe_config_text_test.cpp ${CMAKE_SOURCE_DIR}/tools/rig/probe_config_text.cpp)
target_include_directories(test_probe_config_text PRIVATE ${CMAKE_SOURCE_DIR}/tools/rig)
target_link_libraries(test_probe_config_text PRIVATE GTest::gtest_main)
gtest_discover_tests(test_probe_config_text PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)
