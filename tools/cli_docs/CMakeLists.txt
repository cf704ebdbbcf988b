# Man pages and bash completion generated at build time from the executables' own CLI11
# apps (their hidden --generate-man / --generate-completion, cli_docs.hpp), installed to
# share/man/man1 (gzip -9n, as Debian ships man pages) and share/bash-completion/completions.
find_program(RIG_GZIP gzip REQUIRED)
add_library(rig_cli_docs STATIC cli_docs.cpp)
add_library(rig::cli_docs ALIAS rig_cli_docs)
target_include_directories(rig_cli_docs PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(rig_cli_docs PUBLIC CLI11::CLI11)

set(RIG_DOC_DIR ${PROJECT_BINARY_DIR}/doc)
set(RIG_DOC_OUTPUTS)
foreach(program rig rigd rig-emulate)
  set(man ${RIG_DOC_DIR}/man1/${program}.1)
  set(completion ${RIG_DOC_DIR}/completions/${program})
  # The tools run from the build tree with no RIG_HOME: the system config (rig) is not read.
  add_custom_command(
    OUTPUT ${man} ${man}.gz ${completion}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${RIG_DOC_DIR}/man1 ${RIG_DOC_DIR}/completions
    COMMAND ${CMAKE_COMMAND} -E env RIG_SYSTEM_CONFIG= $<TARGET_FILE:${program}> --generate-man ${man}
    COMMAND ${CMAKE_COMMAND} -E env RIG_SYSTEM_CONFIG= $<TARGET_FILE:${program}> --generate-completion ${completion}
    COMMAND ${RIG_GZIP} -9nkf ${man}
    DEPENDS ${program}
    COMMENT "man page and bash completion of ${program}"
    VERBATIM)
  list(APPEND RIG_DOC_OUTPUTS ${man} ${man}.gz ${completion})
  install(FILES ${man}.gz DESTINATION share/man/man1)
  install(FILES ${completion} DESTINATION share/bash-completion/completions)
endforeach()
add_custom_target(cli_docs ALL DEPENDS ${RIG_DOC_OUTPUTS})
