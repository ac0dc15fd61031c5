# sketch_proto: the contract between sketchd and its clients — the event vocabulary, the
# session file format, the binary wire encoding, the socket path and the C client API.
# Everything downstream (hid, daemon, libsketch, tools, viewer) speaks these types.
add_library(sketch_proto
  src/events.cpp
  src/session.cpp
  src/wire.cpp
  src/socket_path.cpp
  src/client.cpp)
target_compile_definitions(sketch_proto PRIVATE SKETCH_VERSION="${PROJECT_VERSION}")
# include/ is the public API (installed); internal/ is for the project's own targets only
# (the wire encoding, the socket path), never installed.
target_include_directories(sketch_proto PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/internal>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(sketch_proto PUBLIC fmt::fmt PRIVATE nlohmann_json::nlohmann_json sketch_warnings)
install(DIRECTORY include/sketch DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} COMPONENT dev)
