# Huge-page allocation functions for the programs (not under the sanitizers, which bring
# their own allocator).
add_library(sketch_huge_pages OBJECT huge_pages.cpp)
target_link_libraries(sketch_huge_pages PRIVATE sketch_warnings)

add_executable(sketch_cli sketch.cpp)
if(NOT SKETCH_SANITIZE)
  target_sources(sketch_cli PRIVATE $<TARGET_OBJECTS:sketch_huge_pages>)
endif()
set_target_properties(sketch_cli PROPERTIES OUTPUT_NAME sketch)
target_link_libraries(sketch_cli PRIVATE sketch_model sketch_hid CLI11::CLI11 sketch_warnings)
install(TARGETS sketch_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
target_compile_definitions(sketch_cli PRIVATE SKETCH_VERSION="${PROJECT_VERSION}")
