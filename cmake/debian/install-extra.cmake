# Run by cpack (CPACK_INSTALL_SCRIPTS, cmake/Packaging.cmake) into the package's staging
# tree before the project's own install rules, with the CPack variables set: the files
# only the Debian package ships, which `cmake --install` leaves alone (it never writes
# /etc): /etc/soilrig/rigd.toml and backup.env, the package's conffiles (cmake/debian/
# conffiles), and /usr/share/doc/soilrig/copyright and changelog.Debian.gz, the latter
# for the version being packaged (cpack -D CPACK_PACKAGE_VERSION=... gives another).
# file(INSTALL) puts an absolute DESTINATION under $DESTDIR, the staging tree.
if(NOT CPACK_PACKAGING_INSTALL_PREFIX STREQUAL "/usr")
  message(FATAL_ERROR "the Debian package needs a build configured with -DCMAKE_INSTALL_PREFIX=/usr "
                      "(this one: ${CPACK_PACKAGING_INSTALL_PREFIX}): the units name /usr/bin/rigd "
                      "(tools/scripts/package.sh configures it)")
endif()
set(src "${CPACK_SOILRIG_SOURCE_DIR}")
# Where the conffiles come from: systemd/, unless cpack -D CPACK_SOILRIG_CONFIG_DIR=DIR
# names another folder (the package test's upgrade ships a changed rigd.toml that way).
if(NOT CPACK_SOILRIG_CONFIG_DIR)
  set(CPACK_SOILRIG_CONFIG_DIR "${src}/systemd")
endif()
file(INSTALL "${CPACK_SOILRIG_CONFIG_DIR}/rigd.toml" "${CPACK_SOILRIG_CONFIG_DIR}/backup.env" DESTINATION /etc/soilrig
     FILE_PERMISSIONS OWNER_READ OWNER_WRITE GROUP_READ WORLD_READ)
file(INSTALL "${src}/cmake/debian/copyright" DESTINATION /usr/share/doc/soilrig
     FILE_PERMISSIONS OWNER_READ OWNER_WRITE GROUP_READ WORLD_READ)

set(version "${CPACK_PACKAGE_VERSION}-${CPACK_DEBIAN_PACKAGE_RELEASE}")
set(work "${CPACK_TEMPORARY_DIRECTORY}/../soilrig-changelog")
file(MAKE_DIRECTORY "${work}")
file(WRITE "${work}/changelog.Debian"
"soilrig (${version}) unstable; urgency=medium

  * SoilRig ${CPACK_PACKAGE_VERSION} built from git ${CPACK_SOILRIG_GIT_DESCRIBE} with CPack
    (tools/scripts/package.sh).

 -- ${CPACK_PACKAGE_CONTACT}  ${CPACK_SOILRIG_DATE}
")
execute_process(COMMAND gzip -9nf "${work}/changelog.Debian" RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "gzip of ${work}/changelog.Debian failed")
endif()
file(INSTALL "${work}/changelog.Debian.gz" DESTINATION /usr/share/doc/soilrig
     FILE_PERMISSIONS OWNER_READ OWNER_WRITE GROUP_READ WORLD_READ)
