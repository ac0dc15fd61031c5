# sketch_session: the session record set (no geometry); the daemon links only this.
add_library(sketch_session
  src/session.cpp
  src/wire.cpp
  src/client.cpp)
target_compile_definitions(sketch_session PRIVATE SKETCH_VERSION="${PROJECT_VERSION}")
target_include_directories(sketch_session PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(sketch_session PUBLIC fmt::fmt PRIVATE nlohmann_json::nlohmann_json sketch_warnings)

# sketch_model: silhouette → mesh → shading → model, on OpenMesh.
add_library(sketch_model
  src/polygon.cpp
  src/silhouette.cpp
  src/inflate.cpp
  src/indexed_mesh.cpp
  src/trimesh.cpp
  src/image.cpp
  src/shading/canvas.cpp
  src/shading/sfs.cpp
  src/shading/heightfield.cpp
  src/model.cpp)
# The SFS kernel: sqrt without errno so the row loop vectorizes (results are unchanged), and
# no FMA contraction, so every clone (AVX-512, AVX2, SSE2) gives bit-identical depth.
set_source_files_properties(src/shading/sfs.cpp PROPERTIES COMPILE_OPTIONS "-fno-math-errno;-ffp-contract=off")
pkg_check_modules(STB REQUIRED IMPORTED_TARGET stb)
pkg_check_modules(PNG REQUIRED IMPORTED_TARGET libpng)
target_include_directories(sketch_model PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_definitions(sketch_model PUBLIC _USE_MATH_DEFINES)
target_link_libraries(sketch_model PUBLIC sketch_session OpenMeshCore
                      PRIVATE PkgConfig::STB PkgConfig::PNG sketch_warnings)
