# Installation to the FHS places (docs/deployment.md) and the Debian package:
#   bin/                          the mrac-* tools (mrac_add_executable, one component each)
#   share/mrac-arm/deploy/        DDS profiles, robots, control gains, launch files: the tools'
#                                 root, found from bin/../share/mrac-arm without --root
#   lib/systemd/system/           the units; lib/systemd/system-generators/ their RT limits
#   share/doc/mrac-arm/           docs, the host.env example
#   cmake --build build --target mrac_tools && cmake --install build --prefix /usr
#   cpack --config build/CPackConfig.cmake (after mrac_tools), or --component deploy / mrac_<tool>
set(CMAKE_INSTALL_DOCDIR "share/doc/mrac-arm" CACHE PATH "Documentation (FHS)")
include(GNUInstallDirs)
set(CMAKE_SKIP_INSTALL_ALL_DEPENDENCY ON)  # install what is built: mrac_tools, or components
set(MRAC_SHARE_DIR ${CMAKE_INSTALL_DATADIR}/mrac-arm)
install(DIRECTORY deploy/dds deploy/robots deploy/control deploy/launch
        DESTINATION ${MRAC_SHARE_DIR}/deploy COMPONENT deploy)
install(FILES deploy/systemd/mrac-joint@.service deploy/systemd/mrac-gateway.service
              deploy/systemd/mrac-supervisor.service deploy/systemd/mrac-planner.service
              deploy/systemd/mrac-recorder.service deploy/systemd/mrac.target
        DESTINATION lib/systemd/system COMPONENT deploy)
install(FILES deploy/systemd/mrac.sysusers DESTINATION lib/sysusers.d RENAME mrac.conf
        COMPONENT deploy)
install(PROGRAMS deploy/systemd/mrac-host-generator
        DESTINATION lib/systemd/system-generators COMPONENT deploy)
install(FILES deploy/systemd/host.env.example README.md
        DESTINATION ${CMAKE_INSTALL_DOCDIR} COMPONENT deploy)
install(DIRECTORY docs/ DESTINATION ${CMAKE_INSTALL_DOCDIR} COMPONENT deploy)

set(CPACK_PACKAGE_NAME mrac-arm)
set(CPACK_PACKAGE_VENDOR "mrac-arm")
set(CPACK_PACKAGE_CONTACT "mrac-arm maintainers <mrac-arm@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "Distributed MRAC joint control of a 4-joint arm over Fast DDS")
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)  # mrac-arm_<version>_amd64.deb
set(CPACK_DEBIAN_PACKAGE_SECTION misc)
# The shared libraries' packages (libfastrtps2.9, libfastcdr1, libyaml-cpp0.7, libspdlog1.10,
# libfmt9, libstdc++6, ...) from dpkg-shlibdeps; plus the tools the deployment runs.
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_DEPENDS "iproute2")
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "fastdds-tools, chrony | linuxptp")
set(CPACK_DEBIAN_PACKAGE_SUGGESTS "tshark")
set(CPACK_DEBIAN_PACKAGE_CONTROL_EXTRA ${CMAKE_CURRENT_LIST_DIR}/deb/postinst)
include(CPack)
