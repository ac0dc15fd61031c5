# sketchd: tablets (or a replayed trace) → the event stream on local sockets.
pkg_check_modules(HIDAPI REQUIRED IMPORTED_TARGET hidapi-hidraw)
pkg_check_modules(LIBUSB REQUIRED IMPORTED_TARGET libusb-1.0)
pkg_check_modules(LIBUDEV REQUIRED IMPORTED_TARGET libudev)
pkg_check_modules(LIBSYSTEMD REQUIRED IMPORTED_TARGET libsystemd)
add_library(sketchd_core
  loop.cpp
  log.cpp
  publisher.cpp
  replay.cpp
  live.cpp
  settings.cpp
  recorder.cpp)
target_include_directories(sketchd_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(sketchd_core
  PUBLIC sketch_hid sketch_proto
  PRIVATE PkgConfig::HIDAPI PkgConfig::LIBUSB PkgConfig::LIBUDEV PkgConfig::LIBSYSTEMD sketch_warnings)
add_executable(sketchd main.cpp)
sketch_front_end(sketchd)
target_link_libraries(sketchd PRIVATE sketchd_core PkgConfig::LIBSYSTEMD CLI11::CLI11 sketch_warnings)
target_compile_definitions(sketchd PRIVATE SKETCH_VERSION="${PROJECT_VERSION}")
install(TARGETS sketchd RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
