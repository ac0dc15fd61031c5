# udev rules, generated from the device table at build time by `sketch devices
# --udev-rules` (hid::udev_rules): never maintained by hand.
add_custom_command(
  OUTPUT ${SKETCH_UDEV_RULES}
  COMMAND $<TARGET_FILE:sketch_cli> devices --udev-rules -o ${SKETCH_UDEV_RULES}
  DEPENDS sketch_cli ${SKETCH_DEVICE_TABLE}
  COMMENT "Generating 70-sketchd.rules from the device table")
add_custom_target(udev_rules ALL DEPENDS ${SKETCH_UDEV_RULES})
install(FILES ${SKETCH_UDEV_RULES} DESTINATION ${CMAKE_INSTALL_LIBDIR_BASE}/udev/rules.d)
