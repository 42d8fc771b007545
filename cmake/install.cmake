# What `cmake --install` puts where, in Debian's layout (GNUInstallDirs: on a /usr prefix the
# libraries go to lib/<multiarch>), and the packages a consumer finds it by:
#
#   bin/                          orientd, orient
#   include/orient/{base,core,client}/   the public headers, spelled as in the tree
#   include/orient/v1/            the generated orient.v1 headers (Orient::proto)
#   include/orient/grpc_health/   root of the generated grpc/health/v1/ headers (Orient::proto
#                                 carries grpc.health.v1; kept out of include/grpc/, gRPC's own)
#   LIBDIR/liborient_*.a          static: base, core, proto, client
#   LIBDIR/cmake/Orient/          find_package(Orient CONFIG [COMPONENTS core client])
#   LIBDIR/pkgconfig/             orient-core.pc, orient-client.pc
#   lib/python3/dist-packages/orient/   the Python package (Debian's place for python3 modules)
#   share/doc/orient/             README and docs/
#   lib/systemd/system/orientd.service, etc/orient/orientd.flags (/etc/orient/ on a /usr prefix)
#
# Only what a consumer needs crosses: the include roots, the libraries and their link
# dependencies. Our warnings, -ffp-contract=off and the sanitizers are PRIVATE or directory
# options and appear in neither package (tests/install checks both).
include(CMakePackageConfigHelpers)

set(ORIENT_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/Orient CACHE STRING
    "where OrientConfig.cmake is installed, relative to the prefix")
set(ORIENT_INSTALL_PYTHONDIR lib/python3/dist-packages CACHE STRING
    "where the orient Python package is installed, relative to the prefix")
set(_health_include ${CMAKE_INSTALL_INCLUDEDIR}/orient/grpc_health)

# A consumer compiles as C++17 at least, as the public headers need (a requirement, not a flag
# of ours).
foreach(_lib orient_base orient_core orient_proto orient_client)
  if(TARGET ${_lib})
    target_compile_features(${_lib} PUBLIC cxx_std_17)
  endif()
endforeach()

# The core (no gRPC): Orient::base and Orient::core.
install(TARGETS orient_base orient_core EXPORT OrientCoreTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT dev
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/base/include/orient ${PROJECT_SOURCE_DIR}/core/include/orient
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} COMPONENT dev FILES_MATCHING PATTERN "*.h")
install(EXPORT OrientCoreTargets NAMESPACE Orient:: DESTINATION ${ORIENT_INSTALL_CMAKEDIR}
  COMPONENT dev)
set_target_properties(orient_base PROPERTIES EXPORT_NAME base)
set_target_properties(orient_core PROPERTIES EXPORT_NAME core)

set(_components core)
if(TARGET orient_client)
  list(APPEND _components client)
  set_target_properties(orient_proto PROPERTIES EXPORT_NAME proto)
  set_target_properties(orient_client PROPERTIES EXPORT_NAME client)
  target_include_directories(orient_proto INTERFACE
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}> $<INSTALL_INTERFACE:${_health_include}>)
  install(TARGETS orient_proto orient_client EXPORT OrientClientTargets
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT dev
    INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/client/cpp/include/orient
    DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} COMPONENT dev FILES_MATCHING PATTERN "*.h")
  install(DIRECTORY ${ORIENT_PROTO_GEN_DIR}/orient/v1
    DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/orient COMPONENT dev FILES_MATCHING PATTERN "*.h")
  install(DIRECTORY ${ORIENT_PROTO_GEN_DIR}/grpc
    DESTINATION ${_health_include} COMPONENT dev FILES_MATCHING PATTERN "*.h")
  install(FILES ${ORIENT_PROTO_ROOT}/orient/v1/spec.proto ${ORIENT_PROTO_ROOT}/orient/v1/convert.proto
                ${ORIENT_PROTO_ROOT}/orient/v1/describe.proto ${ORIENT_PROTO_ROOT}/orient/v1/detect.proto
                ${ORIENT_PROTO_ROOT}/orient/v1/orient_service.proto
    DESTINATION ${CMAKE_INSTALL_DATADIR}/orient/proto/orient/v1 COMPONENT dev)
  install(EXPORT OrientClientTargets NAMESPACE Orient:: DESTINATION ${ORIENT_INSTALL_CMAKEDIR}
    COMPONENT dev)
endif()

# A stripped installation (`cmake --install --strip`, and the .deb) keeps the archives' symbols,
# which a consumer links by, and drops only their debug sections (4/5 of their size).
install(CODE "if(CMAKE_INSTALL_DO_STRIP)
  foreach(_lib base core proto client)
    set(_a \"\$ENV{DESTDIR}\${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_LIBDIR}/liborient_\${_lib}.a\")
    if(EXISTS \"\${_a}\")
      execute_process(COMMAND \"${CMAKE_STRIP}\" --strip-debug \"\${_a}\" COMMAND_ERROR_IS_FATAL ANY)
    endif()
  endforeach()
endif()" COMPONENT dev)

configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/OrientConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/OrientConfig.cmake
  INSTALL_DESTINATION ${ORIENT_INSTALL_CMAKEDIR})
# 0.x: a new minor version may change the API.
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/OrientConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/OrientConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/OrientConfigVersion.cmake
  DESTINATION ${ORIENT_INSTALL_CMAKEDIR} COMPONENT dev)

# pkg-config: the prefix is computed from the .pc file's place, so that an installation moved
# as a whole (a package, a temporary prefix) still works.
file(RELATIVE_PATH ORIENT_PC_TO_PREFIX
     ${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_LIBDIR}/pkgconfig ${CMAKE_INSTALL_PREFIX})
foreach(_pc IN LISTS _components)
  configure_file(${PROJECT_SOURCE_DIR}/cmake/orient-${_pc}.pc.in ${CMAKE_CURRENT_BINARY_DIR}/orient-${_pc}.pc @ONLY)
  install(FILES ${CMAKE_CURRENT_BINARY_DIR}/orient-${_pc}.pc
    DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig COMPONENT dev)
endforeach()

# The programs, and orientd as a systemd service (deploy/systemd: the unit, configured for the
# install prefix, and its flags file).
foreach(_program orientd orient_cli)
  if(TARGET ${_program})
    install(TARGETS ${_program} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT runtime)
  endif()
endforeach()
if(TARGET orientd AND EXISTS ${PROJECT_SOURCE_DIR}/deploy/systemd)
  install(CODE "set(ORIENT_SYSTEMD_SOURCE \"${PROJECT_SOURCE_DIR}/deploy/systemd\")
set(ORIENT_SYSTEMD_STAGING \"${CMAKE_BINARY_DIR}/systemd\")" COMPONENT runtime)
  install(SCRIPT ${PROJECT_SOURCE_DIR}/cmake/install_systemd.cmake COMPONENT runtime)
endif()

# The Python package as the build assembled it (its generated stubs included).
if(TARGET orient_python)
  install(DIRECTORY ${ORIENT_PYTHON_DIR}/orient DESTINATION ${ORIENT_INSTALL_PYTHONDIR}
    COMPONENT python PATTERN "__pycache__" EXCLUDE)
endif()

# (The image's build stage has no docs: .dockerignore keeps them out.)
if(EXISTS ${PROJECT_SOURCE_DIR}/docs)
  install(FILES ${PROJECT_SOURCE_DIR}/README.md DESTINATION ${CMAKE_INSTALL_DOCDIR} COMPONENT runtime)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/docs/ DESTINATION ${CMAKE_INSTALL_DOCDIR} COMPONENT runtime)
endif()
