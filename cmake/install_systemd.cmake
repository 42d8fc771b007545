# Run by `cmake --install` (cmake/install.cmake): orientd.service and its flags file, with paths
# for the prefix this installation is made for, known only now (`--prefix`, or /usr when cpack
# builds the .deb). A /usr prefix keeps its configuration in /etc, as GNUInstallDirs does.
#   ORIENT_SYSTEMD_SOURCE   deploy/systemd
#   ORIENT_SYSTEMD_STAGING  a build directory for the configured unit
if(CMAKE_INSTALL_PREFIX STREQUAL "/usr")
  set(_etc /etc)
else()
  set(_etc ${CMAKE_INSTALL_PREFIX}/etc)
endif()
set(ORIENT_BIN_DIR ${CMAKE_INSTALL_PREFIX}/bin)
set(ORIENT_FLAGS_FILE ${_etc}/orient/orientd.flags)
set(ORIENT_DOC_DIR ${CMAKE_INSTALL_PREFIX}/share/doc/orient)
configure_file(${ORIENT_SYSTEMD_SOURCE}/orientd.service.in
               ${ORIENT_SYSTEMD_STAGING}/orientd.service @ONLY)
file(INSTALL ${ORIENT_SYSTEMD_STAGING}/orientd.service
     DESTINATION ${CMAKE_INSTALL_PREFIX}/lib/systemd/system)
file(INSTALL ${ORIENT_SYSTEMD_SOURCE}/orientd.flags DESTINATION ${_etc}/orient)
