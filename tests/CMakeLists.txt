find_package(GTest REQUIRED)
include(GoogleTest)

add_library(sketch_test_support INTERFACE)
target_include_directories(sketch_test_support INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(sketch_test_support INTERFACE
  SKETCH_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
  SKETCH_SHARED_TRACES="${SKETCH_SHARED_TRACES}")

# One executable per area; test files mirror the code they test.
function(sketch_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE sketch_model sketch_test_support GTest::gtest_main
                        GTest::gmock sketch_warnings)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endfunction()

sketch_test(libsketch_tests
  session/session_test.cpp
  mesh/polygon_test.cpp
  mesh/inflate_test.cpp
  mesh/trimesh_test.cpp)

sketch_test(shading_tests
  shading/sfs_test.cpp
  shading/canvas_test.cpp
  shading/heightfield_test.cpp
  shading/image_test.cpp)
pkg_check_modules(STB_TEST REQUIRED IMPORTED_TARGET stb)
target_link_libraries(shading_tests PRIVATE PkgConfig::STB_TEST)

sketch_test(hid_tests
  hid/trace_test.cpp
  hid/descriptor_test.cpp
  hid/pen_test.cpp
  hid/device_table_test.cpp
  hid/recordings_test.cpp)
target_link_libraries(hid_tests PRIVATE sketch_hid)

# The command-line tool: exit codes and one-line errors.
add_test(NAME sketch_cli.mesh_example
  COMMAND $<TARGET_FILE:sketch_cli> mesh ${CMAKE_SOURCE_DIR}/examples/almond.jsonl
          -o ${CMAKE_CURRENT_BINARY_DIR}/cli/almond.obj --sls 2 --tec 2)
set_tests_properties(sketch_cli.mesh_example PROPERTIES
  PASS_REGULAR_EXPRESSION "closed manifold \\(euler 2, 1 part\\)")
add_test(NAME sketch_cli.mesh_bad_file
  COMMAND $<TARGET_FILE:sketch_cli> mesh ${CMAKE_CURRENT_BINARY_DIR}/does-not-exist.jsonl
          -o ${CMAKE_CURRENT_BINARY_DIR}/cli/x.obj)
set_tests_properties(sketch_cli.mesh_bad_file PROPERTIES WILL_FAIL TRUE)
