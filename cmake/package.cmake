# `make package` (cpack in the build directory): Debian packages for bookworm, made from the
# install rules (cmake/install.cmake) for the /usr prefix:
#   orient          orientd, orient, orientd.service, /etc/orient/orientd.flags (a conffile),
#                   the docs; Depends computed by dpkg-shlibdeps from the binaries
#   orient-dev      the static libraries, headers, CMake and pkg-config packages, .proto files
#   python3-orient  the Python package, in /usr/lib/python3/dist-packages
# tests/package builds them the same way and checks their contents, dependencies, install and
# unit. See docs/deploy.md, "Debian package and systemd".
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME orient)
set(CPACK_PACKAGE_VENDOR "Orient")
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_CONTACT "Orient maintainers <orient@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY
    "orientation conversion between representations and frames, as a gRPC service")
set(CPACK_PACKAGE_DESCRIPTION
    "orientd converts 3-D orientations between quaternions, Euler angles in every sequence, \
rotation matrices, axis-angle, rotation vectors and MRPs, and between frames (ROS ENU/FLU, \
PX4 NED/FRD, Unity, Unreal), over gRPC; orient is its command-line client.")
# The whole installation under /usr, with DESTDIR, so that cmake/install_systemd.cmake sees
# the real prefix and puts the flags file in /etc.
set(CPACK_SET_DESTDIR ON)
set(CPACK_INSTALL_PREFIX /usr)
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_STRIP_FILES ON)
set(CPACK_DEB_COMPONENT_INSTALL ON)
set(CPACK_COMPONENTS_ALL runtime dev python)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_RELEASE 1)
set(CPACK_DEBIAN_PACKAGE_SECTION net)
set(CPACK_DEBIAN_PACKAGE_PRIORITY optional)
set(CPACK_DEBIAN_PACKAGE_CONTROL_STRICT_PERMISSION ON)
set(_version "${PROJECT_VERSION}-${CPACK_DEBIAN_PACKAGE_RELEASE}")

set(CPACK_DEBIAN_RUNTIME_PACKAGE_NAME orient)
set(CPACK_DEBIAN_RUNTIME_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_RUNTIME_PACKAGE_CONTROL_EXTRA
    ${PROJECT_SOURCE_DIR}/deploy/debian/conffiles ${PROJECT_SOURCE_DIR}/deploy/debian/postinst
    ${PROJECT_SOURCE_DIR}/deploy/debian/prerm ${PROJECT_SOURCE_DIR}/deploy/debian/postrm)

set(CPACK_DEBIAN_DEV_PACKAGE_NAME orient-dev)
set(CPACK_DEBIAN_DEV_PACKAGE_SECTION libdevel)
# What a consumer's compiler and linker need besides our libraries (the headers include
# Abseil's, gRPC's and protobuf's); orientd itself is not needed to build against them.
set(CPACK_DEBIAN_DEV_PACKAGE_DEPENDS "libabsl-dev, libgrpc++-dev, libprotobuf-dev")
set(CPACK_DEBIAN_DEV_PACKAGE_SUGGESTS "orient (= ${_version}), pkg-config")
set(CPACK_DEBIAN_DEV_DESCRIPTION "Orient's C++ libraries: rotation math and orientd client
 The rotation math (Orient::core, Abseil only) and the C++ client of orientd (Orient::client),
 static, with headers, a find_package(Orient) package and pkg-config files.")

set(CPACK_DEBIAN_PYTHON_PACKAGE_NAME python3-orient)
set(CPACK_DEBIAN_PYTHON_PACKAGE_SECTION python)
set(CPACK_DEBIAN_PYTHON_PACKAGE_ARCHITECTURE all)
# The one list of what the package needs at run time (scripts/install-deps.sh).
execute_process(COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/install-deps.sh --python-runtime --list
                OUTPUT_VARIABLE _python_deps OUTPUT_STRIP_TRAILING_WHITESPACE
                COMMAND_ERROR_IS_FATAL ANY)
string(REPLACE "\n" ", " _python_deps "${_python_deps}")
set(CPACK_DEBIAN_PYTHON_PACKAGE_DEPENDS "${_python_deps}")
set(CPACK_DEBIAN_PYTHON_PACKAGE_SUGGESTS "orient")
set(CPACK_DEBIAN_PYTHON_DESCRIPTION "Python client of orientd, the orientation-conversion service
 The orient package: conversions and checked streams with numpy arrays in and out.")
set(CPACK_DEBIAN_RUNTIME_DESCRIPTION "Orientation-conversion gRPC server (orientd) and its CLI
 orientd converts 3-D orientations between quaternions, Euler angles in every sequence,
 rotation matrices, axis-angle, rotation vectors and MRPs, and between frames (ROS ENU/FLU,
 PX4 NED/FRD, Unity, Unreal), over gRPC; orient is its command-line client. Runs as the
 systemd service orientd.service, on loopback by default (/etc/orient/orientd.flags).")

include(CPack)
