# The bridges: clients of sketchd's socket that speak what kiosk tools speak — OSC and
# TUIO 2.0 over UDP (liblo), and the JSON event stream over WebSocket (libwebsockets).
pkg_check_modules(LIBLO REQUIRED IMPORTED_TARGET liblo)

add_executable(sketch_osc osc.cpp)
set_target_properties(sketch_osc PROPERTIES OUTPUT_NAME sketch-osc)
target_link_libraries(sketch_osc PRIVATE sketch_proto sketch_socket_option PkgConfig::LIBLO CLI11::CLI11 fmt::fmt sketch_warnings)
install(TARGETS sketch_osc RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

pkg_check_modules(LWS REQUIRED IMPORTED_TARGET libwebsockets)
add_executable(sketch_ws websocket.cpp)
sketch_front_end(sketch_osc sketch_ws)
set_target_properties(sketch_ws PROPERTIES OUTPUT_NAME sketch-ws)
target_link_libraries(sketch_ws PRIVATE sketch_proto sketch_socket_option sketch_cli_options PkgConfig::LWS CLI11::CLI11 fmt::fmt nlohmann_json::nlohmann_json
                      Threads::Threads sketch_warnings)
install(TARGETS sketch_ws RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
