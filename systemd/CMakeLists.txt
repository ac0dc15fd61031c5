# systemd units: a user pair (socket activation under $XDG_RUNTIME_DIR) and a system pair
# for kiosks. The services name the installed sketchd, so they are configured at install
# time with the prefix actually used (cmake --install --prefix, or /usr in the .deb).
set(SKETCH_DOCDIR ${CMAKE_INSTALL_FULL_DOCDIR})
set(SKETCH_BINDIR ${CMAKE_INSTALL_FULL_BINDIR})  # the build-tree copies (for the tests)
foreach(unit sketchd.socket sketchd-kiosk.socket)
  configure_file(${unit} ${CMAKE_CURRENT_BINARY_DIR}/${unit} @ONLY)
endforeach()
foreach(unit sketchd.service sketchd-kiosk.service sketch-osc.service sketch-ws.service sketch-serve.service)
  configure_file(${unit}.in ${CMAKE_CURRENT_BINARY_DIR}/${unit} @ONLY)
endforeach()
set(staged ${CMAKE_CURRENT_BINARY_DIR}/installed)
install(CODE "
  set(SKETCH_BINDIR \"\${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_BINDIR}\")
  set(SKETCH_DOCDIR \"\${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_DOCDIR}\")
  foreach(unit sketchd.service sketchd-kiosk.service sketch-osc.service sketch-ws.service sketch-serve.service)
    configure_file(\"${CMAKE_CURRENT_SOURCE_DIR}/\${unit}.in\" \"${staged}/\${unit}\" @ONLY)
  endforeach()
  foreach(unit sketchd.socket sketchd-kiosk.socket)
    configure_file(\"${CMAKE_CURRENT_SOURCE_DIR}/\${unit}\" \"${staged}/\${unit}\" @ONLY)
  endforeach()
")
install(FILES ${staged}/sketchd.socket ${staged}/sketchd.service ${staged}/sketch-osc.service ${staged}/sketch-ws.service ${staged}/sketch-serve.service
        DESTINATION ${CMAKE_INSTALL_LIBDIR_BASE}/systemd/user)
install(FILES ${staged}/sketchd-kiosk.socket ${staged}/sketchd-kiosk.service
        DESTINATION ${CMAKE_INSTALL_LIBDIR_BASE}/systemd/system)
