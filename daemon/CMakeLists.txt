# The HID core shared by sketchd, the sketch tool and the tests: raw HID bytes in,
# normalized pen samples and strokes out.
pkg_check_modules(LIBWACOM REQUIRED IMPORTED_TARGET libwacom)

# The device table is data: embed daemon/data/devices.json (re-generated when it changes).
file(READ ${SKETCH_DEVICE_TABLE} SKETCH_DEVICE_TABLE_JSON)
configure_file(hid/device_table_data.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/device_table_data.cpp @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${SKETCH_DEVICE_TABLE})

add_library(sketch_hid
  hid/trace.cpp
  hid/descriptor.cpp
  hid/device_table.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/device_table_data.cpp
  hid/pen.cpp
  hid/strokes.cpp
  hid/decode.cpp)
target_include_directories(sketch_hid PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(sketch_hid
  PUBLIC sketch_session fmt::fmt
  PRIVATE nlohmann_json::nlohmann_json PkgConfig::LIBWACOM sketch_warnings)

# sketchd
pkg_check_modules(HIDAPI REQUIRED IMPORTED_TARGET hidapi-hidraw)
pkg_check_modules(LIBUSB REQUIRED IMPORTED_TARGET libusb-1.0)
pkg_check_modules(LIBUDEV REQUIRED IMPORTED_TARGET libudev)
pkg_check_modules(LIBSYSTEMD REQUIRED IMPORTED_TARGET libsystemd)
add_library(sketchd_core
  sketchd/loop.cpp
  sketchd/publisher.cpp
  sketchd/replay.cpp
  sketchd/live.cpp)
target_include_directories(sketchd_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(sketchd_core
  PUBLIC sketch_hid sketch_session
  PRIVATE PkgConfig::HIDAPI PkgConfig::LIBUSB PkgConfig::LIBUDEV PkgConfig::LIBSYSTEMD sketch_warnings)
add_executable(sketchd sketchd/main.cpp)
target_link_libraries(sketchd PRIVATE sketchd_core PkgConfig::LIBSYSTEMD CLI11::CLI11 sketch_warnings)
target_compile_definitions(sketchd PRIVATE SKETCH_VERSION="${PROJECT_VERSION}")
install(TARGETS sketchd RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
