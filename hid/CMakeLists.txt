# sketch_hid: raw HID bytes in, the event vocabulary (sketch/events.hpp) out — traces,
# report descriptors, the device table, one parser per protocol family, strokes, decode.
# Used by sketchd, the sketch tool and the tests; it never touches meshes.
pkg_check_modules(LIBWACOM REQUIRED IMPORTED_TARGET libwacom)

# The device table is data: embed hid/data/devices.json (re-generated when it changes).
file(READ ${SKETCH_DEVICE_TABLE} SKETCH_DEVICE_TABLE_JSON)
configure_file(src/device_table_data.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/device_table_data.cpp @ONLY)
# One raw string literal of the whole table (~240 kB): beyond the 64 K that -Wpedantic
# (clang) warns about, and every compiler we build with takes it.
set_source_files_properties(${CMAKE_CURRENT_BINARY_DIR}/device_table_data.cpp PROPERTIES COMPILE_OPTIONS
                            "-Wno-overlength-strings")
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${SKETCH_DEVICE_TABLE})

add_library(sketch_hid
  src/trace.cpp
  src/descriptor.cpp
  src/device_table.cpp
  src/device_docs.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/device_table_data.cpp
  src/parsers/registry.cpp
  src/parsers/generic.cpp
  src/parsers/frame.cpp
  src/parsers/wacom.cpp
  src/parsers/uclogic.cpp
  src/parsers/xppen.cpp
  src/parsers/kye.cpp
  src/parsers/veikk.cpp
  src/parsers/others.cpp
  src/strokes.cpp
  src/settings.cpp
  src/decode.cpp
  src/libwacom.cpp
  src/usb_id.cpp)
target_include_directories(sketch_hid PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(sketch_hid
  PUBLIC sketch_proto fmt::fmt
  PRIVATE nlohmann_json::nlohmann_json PkgConfig::LIBWACOM sketch_warnings)
