# What `cmake --install` puts where, and the Debian package CPack makes of it (tools/package).
# Paths are Debian's: the system unit in /lib/systemd/system (Debian 12), the user unit in
# /usr/lib/systemd/user, the system user from /usr/lib/sysusers.d. The maintainer scripts
# and the files only the package has are in packaging/.

# `cmake --install` (and so cpack) needs only what it installs built, not the tests.
set(CMAKE_SKIP_INSTALL_ALL_DEPENDENCY ON)
include(GNUInstallDirs)

set(CURTAIN_PACKAGING_DIR ${PROJECT_SOURCE_DIR}/packaging)
set(CURTAIN_DOC_DIR share/doc/curtain)

install(TARGETS curtain RUNTIME DESTINATION bin)
install(FILES ${CURTAIN_PACKAGING_DIR}/curtain.toml DESTINATION /etc/curtain)
install(FILES ${CURTAIN_PACKAGING_DIR}/curtain.service DESTINATION /lib/systemd/system)
install(FILES ${CURTAIN_PACKAGING_DIR}/curtain-kiosk.service DESTINATION lib/systemd/user)
install(FILES ${CURTAIN_PACKAGING_DIR}/sysusers.conf DESTINATION lib/sysusers.d RENAME curtain.conf)
install(FILES ${CURTAIN_PACKAGING_DIR}/copyright DESTINATION ${CURTAIN_DOC_DIR})

# Debian wants the man page and the changelog gzipped with -9n (no name or time in them).
# A native package's changelog is in Debian's format; the project's is CHANGELOG.md.
set(CURTAIN_GZ_DIR ${PROJECT_BINARY_DIR}/packaging)
string(TIMESTAMP CURTAIN_PACKAGE_DATE "%a, %d %b %Y %H:%M:%S +0000" UTC)
file(WRITE ${CURTAIN_GZ_DIR}/changelog
     "curtain (${PROJECT_VERSION}) unstable; urgency=medium\n\n"
     "  * Built from the curtain repository; what changed is in its CHANGELOG.md.\n\n"
     " -- curtain maintainers <maintainers@users.noreply.curtain.example>  ${CURTAIN_PACKAGE_DATE}\n")
add_custom_command(
  OUTPUT ${CURTAIN_GZ_DIR}/curtain.1.gz ${CURTAIN_GZ_DIR}/changelog.gz
  COMMAND gzip -9n -c ${CURTAIN_PACKAGING_DIR}/curtain.1 > ${CURTAIN_GZ_DIR}/curtain.1.gz
  COMMAND gzip -9n -c ${CURTAIN_GZ_DIR}/changelog > ${CURTAIN_GZ_DIR}/changelog.gz
  DEPENDS ${CURTAIN_PACKAGING_DIR}/curtain.1 ${CURTAIN_GZ_DIR}/changelog
  VERBATIM)
add_custom_target(curtain_package_files ALL DEPENDS ${CURTAIN_GZ_DIR}/curtain.1.gz ${CURTAIN_GZ_DIR}/changelog.gz)
add_dependencies(curtain curtain_package_files)
install(FILES ${CURTAIN_GZ_DIR}/curtain.1.gz DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)
install(FILES ${CURTAIN_GZ_DIR}/changelog.gz DESTINATION ${CURTAIN_DOC_DIR})

# The docs (their figures too) and the example configs, as the repository has them.
install(FILES
  ${PROJECT_SOURCE_DIR}/README.md
  ${PROJECT_SOURCE_DIR}/docs/architecture.md
  ${PROJECT_SOURCE_DIR}/docs/bridges.md
  ${PROJECT_SOURCE_DIR}/docs/calibration.md
  ${PROJECT_SOURCE_DIR}/docs/commands.md
  ${PROJECT_SOURCE_DIR}/docs/config.md
  ${PROJECT_SOURCE_DIR}/docs/configuration.md
  ${PROJECT_SOURCE_DIR}/docs/installation.md
  ${PROJECT_SOURCE_DIR}/docs/original.md
  ${PROJECT_SOURCE_DIR}/docs/performance.md
  ${PROJECT_SOURCE_DIR}/docs/security.md
  ${PROJECT_SOURCE_DIR}/docs/testing.md
  DESTINATION ${CURTAIN_DOC_DIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/docs/images DESTINATION ${CURTAIN_DOC_DIR})
install(FILES
  ${PROJECT_SOURCE_DIR}/config/backdrop.png
  ${PROJECT_SOURCE_DIR}/config/custom-max.toml
  ${PROJECT_SOURCE_DIR}/config/custom-mediapipe-hands.toml
  ${PROJECT_SOURCE_DIR}/config/custom-touchdesigner.toml
  ${PROJECT_SOURCE_DIR}/config/default.toml
  ${PROJECT_SOURCE_DIR}/config/multi-bridge.toml
  ${PROJECT_SOURCE_DIR}/config/synapse-wall.toml
  ${PROJECT_SOURCE_DIR}/config/textured.png
  ${PROJECT_SOURCE_DIR}/config/textured.toml
  ${PROJECT_SOURCE_DIR}/config/tuio-table.toml
  DESTINATION ${CURTAIN_DOC_DIR}/examples)

set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME curtain)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_CONTACT "curtain maintainers <maintainers@users.noreply.curtain.example>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "interactive Verlet-cloth curtain driven by tracked hands over OSC")
set(CPACK_PACKAGE_DESCRIPTION
    "curtain shows a cloth that visitors move with their hands, tracked by a
Kinect, TUIO or MediaPipe bridge sending OSC, or with the mouse. It runs
unattended for a season as a systemd service with a watchdog, records what
visitors did, and replays it.")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)  # curtain_<version>_<arch>.deb
set(CPACK_DEBIAN_PACKAGE_SECTION misc)
set(CPACK_DEBIAN_PACKAGE_PRIORITY optional)
# dpkg-shlibdeps: the libraries the executable links, as Debian packages them.
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
# systemd-sysusers in postinst (deb-systemd-helper's init-system-helpers is essential);
# libgl1: SDL opens libGL.so.1 with dlopen, which dpkg-shlibdeps cannot see.
set(CPACK_DEBIAN_PACKAGE_DEPENDS "systemd, libgl1")
# With no X server curtain runs headless (or waits, render.window = "required").
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "libgl1-mesa-dri")
set(CPACK_DEBIAN_PACKAGE_CONTROL_EXTRA
    ${CURTAIN_PACKAGING_DIR}/conffiles ${CURTAIN_PACKAGING_DIR}/postinst
    ${CURTAIN_PACKAGING_DIR}/prerm ${CURTAIN_PACKAGING_DIR}/postrm)
set(CPACK_DEBIAN_PACKAGE_CONTROL_STRICT_PERMISSION ON)
set(CPACK_STRIP_FILES ON)
include(CPack)
