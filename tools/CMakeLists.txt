# `sketch`: mesh, decode, sfs, listen, run, devices, batch, gallery, serve — one file per
# subcommand (pages.cpp: the gallery's and the server's web pages).
pkg_check_modules(LWS REQUIRED IMPORTED_TARGET libwebsockets)
add_executable(sketch_cli main.cpp mesh.cpp decode.cpp sfs.cpp listen.cpp run.cpp devices.cpp batch.cpp gallery.cpp pages.cpp serve.cpp)
sketch_front_end(sketch_cli)
if(NOT SKETCH_SANITIZE)
  target_sources(sketch_cli PRIVATE $<TARGET_OBJECTS:sketch_huge_pages_new>)
endif()
set_target_properties(sketch_cli PROPERTIES OUTPUT_NAME sketch)
target_link_libraries(sketch_cli PRIVATE sketch_model sketch_cli_options sketch_hid CLI11::CLI11 nlohmann_json::nlohmann_json
                      PkgConfig::LWS sketch_warnings)
target_compile_definitions(sketch_cli PRIVATE SKETCH_VERSION="${PROJECT_VERSION}" SKETCH_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
                           SKETCH_DATA_DIR="${CMAKE_INSTALL_FULL_DATADIR}/sketchform")
install(TARGETS sketch_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# <model-viewer> for `sketch gallery`, when the tests' npm packages are there at configure
# time (Apache-2.0; its licence beside it).
set(MODEL_VIEWER ${CMAKE_SOURCE_DIR}/tests/npm/node_modules/@google/model-viewer)
if(EXISTS ${MODEL_VIEWER}/dist/model-viewer-umd.min.js)
  install(FILES ${MODEL_VIEWER}/dist/model-viewer-umd.min.js DESTINATION ${CMAKE_INSTALL_DATADIR}/sketchform)
  install(FILES ${MODEL_VIEWER}/LICENSE DESTINATION ${CMAKE_INSTALL_DATADIR}/sketchform RENAME model-viewer.LICENSE)
endif()
