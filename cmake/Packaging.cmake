# CPack: a Debian package of everything `cmake --install` lays out.
install(FILES README.md docs/session-format.md docs/protocol.md docs/hid.md docs/mesh.md docs/sfs.md docs/bridges.md
              docs/take-home.md docs/to-a-phone.md docs/to-the-web.md docs/to-a-printer.md docs/viewer.md
              docs/performance.md
        DESTINATION ${CMAKE_INSTALL_DOCDIR})
# The pictures those pages show, where their links look for them.
install(DIRECTORY docs/take-home docs/mesh DESTINATION ${CMAKE_INSTALL_DOCDIR})
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME sketchform)
set(CPACK_PACKAGE_VENDOR "Sketchform")
set(CPACK_PACKAGE_CONTACT "Sketchform developers <dev@sketchform.invalid>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "Pen strokes on a graphics tablet into 3D models")
set(CPACK_DEBIAN_PACKAGE_DESCRIPTION "Pen strokes on a graphics tablet into 3D models
 sketchd reads Wacom-class pen tablets and publishes their samples on local sockets;
 sketch turns drawing sessions into closed meshes with shaded surface detail.")
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_SECTION graphics)
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_DEBIAN_PACKAGE_GENERATE_SHLIBS ON)
include(CPack)
