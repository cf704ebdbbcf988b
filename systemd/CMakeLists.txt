# COMPONENT systemd: what the units need and point at (tests/systemd installs just this).
# The units name the installed rigd, rig and documents by absolute path: the files here
# are written for the default prefix /usr/local, and the installed copies have the build's
# CMAKE_INSTALL_PREFIX in its place (/usr for the Debian package, cmake/Packaging.cmake).
set(RIG_UNITS soilrig-rigd.service soilrig-backup.service soilrig-backup.timer)
set(RIG_UNITS_OUT)
foreach(unit ${RIG_UNITS})
  file(READ ${unit} text)
  string(REPLACE "/usr/local/" "${CMAKE_INSTALL_PREFIX}/" text "${text}")
  file(GENERATE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/units/${unit} CONTENT "${text}")
  list(APPEND RIG_UNITS_OUT ${CMAKE_CURRENT_BINARY_DIR}/units/${unit})
endforeach()
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${RIG_UNITS})
install(FILES ${RIG_UNITS_OUT} DESTINATION lib/systemd/system COMPONENT systemd)
install(FILES soilrig.sysusers DESTINATION lib/sysusers.d RENAME soilrig.conf COMPONENT systemd)
install(FILES soilrig.tmpfiles DESTINATION lib/tmpfiles.d RENAME soilrig.conf COMPONENT systemd)
# Group soilrig reads and writes the USB-serial adapters (FTDI, Prolific, CH340, CP210x).
install(FILES 60-soilrig.rules DESTINATION lib/udev/rules.d COMPONENT systemd)
# References to copy to /etc/soilrig/ (each also its unit's Documentation=); the Debian
# package ships them there as conffiles as well (cmake/debian/install-extra.cmake).
install(FILES rigd.toml backup.env DESTINATION share/soilrig COMPONENT systemd)
# The units' first Documentation= (with rigd.toml and backup.env above).
install(FILES ${CMAKE_SOURCE_DIR}/README.md DESTINATION share/doc/soilrig COMPONENT systemd)
