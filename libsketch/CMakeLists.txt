# sketch_model: session → silhouette → mesh → shading → model → files, on OpenMesh.
add_library(sketch_model
  src/budget.cpp
  src/huge_pages.cpp
  src/polygon.cpp
  src/quickdraw.cpp
  src/silhouette.cpp
  src/inflate.cpp
  src/general/grid.cpp
  src/general/poisson.cpp
  src/general/mesher.cpp
  src/general/adaptive.cpp
  src/inflate_general.cpp
  src/indexed_mesh.cpp
  src/trimesh.cpp
  src/export.cpp
  src/gltf.cpp
  src/simplify.cpp
  src/normal_map.cpp
  src/threemf.cpp
  src/print.cpp
  src/image.cpp
  src/shading/canvas.cpp
  src/shading/sfs.cpp
  src/shading/heightfield.cpp
  src/model.cpp
  src/live.cpp)
# The SFS kernel: sqrt without errno so the row loop vectorizes (results are unchanged), and
# no FMA contraction, so every clone (AVX-512, AVX2, SSE2) gives bit-identical depth.
set_source_files_properties(src/shading/sfs.cpp PROPERTIES COMPILE_OPTIONS "-fno-math-errno;-ffp-contract=off")
pkg_check_modules(STB REQUIRED IMPORTED_TARGET stb)
pkg_check_modules(PNG REQUIRED IMPORTED_TARGET libpng)
# lib3mf: its pkg-config file asks for -lzip, which only a static link needs (and
# libzip-dev is not among its dependencies): the shared library and its headers directly.
find_library(LIB3MF_LIBRARY 3MF REQUIRED)
find_path(LIB3MF_INCLUDE_DIR Model/COM/NMR_DLLInterfaces.h PATH_SUFFIXES lib3mf REQUIRED)
add_library(sketch_lib3mf INTERFACE)
target_link_libraries(sketch_lib3mf INTERFACE ${LIB3MF_LIBRARY})
target_include_directories(sketch_lib3mf SYSTEM INTERFACE ${LIB3MF_INCLUDE_DIR})
target_include_directories(sketch_model PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_definitions(sketch_model PUBLIC _USE_MATH_DEFINES)
find_package(TinyGLTF REQUIRED)
find_package(meshoptimizer REQUIRED)
target_link_libraries(sketch_model PUBLIC sketch_proto OpenMeshCore
                      PRIVATE PkgConfig::STB PkgConfig::PNG sketch_lib3mf TinyGLTF::TinyGLTF meshoptimizer::meshoptimizer
                      nlohmann_json::nlohmann_json sketch_warnings)

# The programs' global allocation functions: large blocks through the same huge-page
# allocator as the mesh buffers (sketch/huge_pages.hpp). Linked into executables only,
# never into the library, and not under the sanitizers (which bring their own allocator).
add_library(sketch_huge_pages_new OBJECT src/huge_pages_new.cpp)
target_link_libraries(sketch_huge_pages_new PRIVATE sketch_model sketch_warnings)

# libsketch: the installed shared library (libsketch.so) — both static parts whole, with
# their private dependencies resolved inside it. find_package(libsketch) gives
# libsketch::libsketch; pkg-config gives libsketch.pc.
add_library(libsketch SHARED)
set_target_properties(libsketch PROPERTIES OUTPUT_NAME sketch VERSION ${PROJECT_VERSION}
                      SOVERSION ${PROJECT_VERSION_MAJOR} EXPORT_NAME libsketch)
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/libsketch_so.cpp "// libsketch.so is the two static parts, whole.\n")
target_sources(libsketch PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/libsketch_so.cpp)
target_link_libraries(libsketch PRIVATE -Wl,--whole-archive sketch_model sketch_proto -Wl,--no-whole-archive)
target_include_directories(libsketch INTERFACE $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
install(TARGETS libsketch EXPORT libsketchTargets
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT runtime)
install(DIRECTORY include/sketch DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} COMPONENT dev)
install(EXPORT libsketchTargets NAMESPACE libsketch:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/libsketch)
include(CMakePackageConfigHelpers)
configure_package_config_file(libsketchConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/libsketchConfig.cmake
                              INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/libsketch)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/libsketchConfigVersion.cmake
                                 COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/libsketchConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/libsketchConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/libsketch)
# Relocatable: the prefix is found from where the .pc file lies (any --prefix, the .deb).
file(RELATIVE_PATH SKETCH_PC_TO_PREFIX "${CMAKE_INSTALL_FULL_LIBDIR}/pkgconfig" "${CMAKE_INSTALL_PREFIX}")
configure_file(libsketch.pc.in ${CMAKE_CURRENT_BINARY_DIR}/libsketch.pc @ONLY)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/libsketch.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
