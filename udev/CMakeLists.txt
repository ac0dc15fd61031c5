# udev rules, generated from the device table at build time.
add_custom_command(
  OUTPUT ${SKETCH_UDEV_RULES}
  COMMAND ${CMAKE_COMMAND} -DTABLE=${SKETCH_DEVICE_TABLE} -DOUT=${SKETCH_UDEV_RULES}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/generate-rules.cmake
  DEPENDS ${SKETCH_DEVICE_TABLE} ${CMAKE_CURRENT_SOURCE_DIR}/generate-rules.cmake
  COMMENT "Generating 70-sketchd.rules from the device table")
add_custom_target(udev_rules ALL DEPENDS ${SKETCH_UDEV_RULES})
install(FILES ${SKETCH_UDEV_RULES} DESTINATION ${CMAKE_INSTALL_LIBDIR_BASE}/udev/rules.d)
