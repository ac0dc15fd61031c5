# `sketch`: mesh, decode, sfs, listen, run, devices — one file per subcommand.
add_executable(sketch_cli main.cpp mesh.cpp decode.cpp sfs.cpp listen.cpp run.cpp devices.cpp)
if(NOT SKETCH_SANITIZE)
  target_sources(sketch_cli PRIVATE $<TARGET_OBJECTS:sketch_huge_pages_new>)
endif()
set_target_properties(sketch_cli PROPERTIES OUTPUT_NAME sketch)
target_link_libraries(sketch_cli PRIVATE sketch_model sketch_model_cli sketch_hid CLI11::CLI11 sketch_warnings)
target_compile_definitions(sketch_cli PRIVATE SKETCH_VERSION="${PROJECT_VERSION}")
install(TARGETS sketch_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
