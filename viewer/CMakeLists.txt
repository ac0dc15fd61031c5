# sketch-viewer: GLFW window, OpenGL 3.3 core through libepoxy.
pkg_check_modules(GLFW REQUIRED IMPORTED_TARGET glfw3)
pkg_check_modules(EPOXY REQUIRED IMPORTED_TARGET epoxy)
pkg_check_modules(STB_VIEWER REQUIRED IMPORTED_TARGET stb)
# Dear ImGui from Debian (libimgui-dev: the library with its GLFW and OpenGL 3 backends).
pkg_check_modules(IMGUI REQUIRED IMPORTED_TARGET imgui)
# The kiosk's take-home QR codes (libqrencode-dev).
pkg_check_modules(QRENCODE REQUIRED IMPORTED_TARGET libqrencode)

# core/: the window-free part (document, pen input, replay, camera, layout), unit-tested
# directly. render/ draws; the app ties them to a window.
add_library(viewer_core core/document.cpp core/pen_input.cpp core/replay.cpp core/camera.cpp core/layout.cpp
            core/guide.cpp core/gizmo.cpp core/files.cpp core/scheduler.cpp core/take_home.cpp)
target_include_directories(viewer_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(viewer_core PUBLIC sketch_model Threads::Threads PRIVATE sketch_hid PkgConfig::QRENCODE
                      nlohmann_json::nlohmann_json sketch_warnings)

add_executable(sketch_viewer main.cpp app.cpp headless.cpp window.cpp render/renderer.cpp)
if(SKETCH_SANITIZE)
  set_source_files_properties(main.cpp PROPERTIES COMPILE_OPTIONS -O0)  # its command line (see sketch_front_end)
endif()
set_target_properties(sketch_viewer PROPERTIES OUTPUT_NAME sketch-viewer)
if(NOT SKETCH_SANITIZE)
  target_sources(sketch_viewer PRIVATE $<TARGET_OBJECTS:sketch_huge_pages_new>)
endif()
target_link_libraries(sketch_viewer PRIVATE viewer_core sketch_cli_options PkgConfig::IMGUI PkgConfig::GLFW PkgConfig::EPOXY
                      PkgConfig::STB_VIEWER CLI11::CLI11 Threads::Threads sketch_warnings)
target_compile_definitions(sketch_viewer PRIVATE GLFW_INCLUDE_NONE)  # GL comes from libepoxy
install(TARGETS sketch_viewer RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
