# udev rules: udev/70-sketchd.rules is what `sketch devices --udev-rules` makes of the
# device table, committed so a change of the table shows in review as the rules it
# changes; tests/install/udev_rules_test.cpp fails when the two differ. Regenerate with
#   build/release/tools/sketch devices --udev-rules -o udev/70-sketchd.rules
install(FILES ${SKETCH_UDEV_RULES} DESTINATION ${CMAKE_INSTALL_LIBDIR_BASE}/udev/rules.d)
