# sketch_session: the session record set (no geometry); the daemon links only this.
add_library(sketch_session
  src/session.cpp)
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
  src/model.cpp)
target_include_directories(sketch_model PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_definitions(sketch_model PUBLIC _USE_MATH_DEFINES)
target_link_libraries(sketch_model PUBLIC sketch_session OpenMeshCore PRIVATE sketch_warnings)
