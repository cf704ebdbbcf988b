# The Debian package soilrig_<version>-<release>_amd64.deb: `cpack -G DEB` in a build
# configured with -DCMAKE_INSTALL_PREFIX=/usr (tools/scripts/package.sh does both). It
# holds what `cmake --install` installs (rig, rigd, rig-emulate, their man pages and bash
# completion, the browser view, the reference tables, the units, the sysusers, tmpfiles
# and udev files, README.md) under /usr, and what only the package ships
# (cmake/debian/install-extra.cmake): /etc/soilrig/rigd.toml and backup.env as conffiles,
# the copyright and changelog.Debian.gz. Maintainer scripts: cmake/debian/postinst, prerm,
# postrm (users and folders made, nothing enabled or started, data kept on purge).
# Another version without reconfiguring: cpack -G DEB -D CPACK_PACKAGE_VERSION=0.1.1.
set(SOILRIG_PACKAGE_CONTACT "SoilRig maintainers <maintainers@users.noreply.soilrig.example>"
    CACHE STRING "Maintainer: of the Debian package (name <address>)")
set(SOILRIG_PACKAGE_RELEASE 1 CACHE STRING "Debian revision of the package (soilrig_<version>-<this>)")

set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME soilrig)
set(CPACK_PACKAGE_VENDOR SoilRig)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_CONTACT ${SOILRIG_PACKAGE_CONTACT})
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "acquisition daemon and tools for a soil-metal adhesion test rig")
set(CPACK_DEBIAN_PACKAGE_DESCRIPTION "rigd reads a CAS CI-600A weighing indicator and drives a motorized stand
over serial lines, runs the cone penetration-extraction protocol safely and
logs every sample to SQLite; rig is the technician's tool (specimens, trials,
export, plots, reports, replay in the DEM twin); rig-emulate plays both
instruments on pseudo-terminals. Ships the systemd units (rigd, the daily
backup), the soilrig user, its folders under /var/lib/soilrig and a udev rule
for USB-serial adapters.")
set(CPACK_PACKAGING_INSTALL_PREFIX ${CMAKE_INSTALL_PREFIX})
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_RELEASE ${SOILRIG_PACKAGE_RELEASE})
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_PRIORITY optional)
# Depends: the shared libraries' packages (dpkg-shlibdeps), and systemd for
# systemd-sysusers and systemd-tmpfiles in postinst.
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_DEPENDS "systemd")
# sqlite3: the stock reader the README's checks use; rsvg-convert: rig plot --out x.png.
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "sqlite3")
set(CPACK_DEBIAN_PACKAGE_SUGGESTS "librsvg2-bin")
set(CPACK_STRIP_FILES ON)
set(CPACK_DEBIAN_PACKAGE_CONTROL_EXTRA
    ${CMAKE_CURRENT_LIST_DIR}/debian/conffiles ${CMAKE_CURRENT_LIST_DIR}/debian/postinst
    ${CMAKE_CURRENT_LIST_DIR}/debian/prerm ${CMAKE_CURRENT_LIST_DIR}/debian/postrm)
set(CPACK_DEBIAN_PACKAGE_CONTROL_STRICT_PERMISSION ON)
set(CPACK_INSTALL_SCRIPTS ${CMAKE_CURRENT_LIST_DIR}/debian/install-extra.cmake)
# For install-extra.cmake: the sources, the build's identity and the changelog's date
# (the commit's, so that the same commit gives the same changelog).
set(CPACK_SOILRIG_SOURCE_DIR ${PROJECT_SOURCE_DIR})
set(CPACK_SOILRIG_GIT_DESCRIBE ${RIG_GIT_DESCRIBE})
execute_process(COMMAND git log -1 --format=%cD WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
  OUTPUT_VARIABLE CPACK_SOILRIG_DATE OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT CPACK_SOILRIG_DATE)
  string(TIMESTAMP CPACK_SOILRIG_DATE "%a, %d %b %Y %H:%M:%S +0000" UTC)
endif()
set(CPACK_SOURCE_GENERATOR "")
include(CPack)
