# cli/: what the programs' command lines share (sketch, sketch-viewer, the bridges): the
# model's options and their text forms, and sketchd's clients' --socket. Not installed:
# the library (libsketch) takes parameters, not text.
add_library(sketch_cli_options STATIC src/parse.cpp src/model_options.cpp)
target_include_directories(sketch_cli_options PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(sketch_cli_options PUBLIC sketch_model CLI11::CLI11 PRIVATE sketch_warnings)
sketch_front_end(sketch_cli_options)

add_library(sketch_socket_option INTERFACE)
target_include_directories(sketch_socket_option INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(sketch_socket_option INTERFACE CLI11::CLI11)
