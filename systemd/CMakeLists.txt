# COMPONENT systemd: what the unit needs and points at (tests/systemd installs just this).
install(FILES soilrig-rigd.service DESTINATION lib/systemd/system COMPONENT systemd)
install(FILES soilrig.sysusers DESTINATION lib/sysusers.d RENAME soilrig.conf COMPONENT systemd)
install(FILES soilrig.tmpfiles DESTINATION lib/tmpfiles.d RENAME soilrig.conf COMPONENT systemd)
install(FILES rigd.toml DESTINATION share/soilrig COMPONENT systemd)
# The unit's Documentation= (with rigd.toml above).
install(FILES ${CMAKE_SOURCE_DIR}/README.md DESTINATION share/doc/soilrig COMPONENT systemd)
