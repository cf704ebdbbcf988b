install(FILES soilrig-rigd.service DESTINATION lib/systemd/system)
install(FILES soilrig.sysusers DESTINATION lib/sysusers.d RENAME soilrig.conf)
install(FILES soilrig.tmpfiles DESTINATION lib/tmpfiles.d RENAME soilrig.conf)
install(FILES rigd.toml DESTINATION share/soilrig)
