find_package(benchmark REQUIRED)
find_package(GTest REQUIRED)  # support/traces.hpp uses gtest macros

function(sketch_bench name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE sketch_model benchmark::benchmark sketch_warnings)
  target_include_directories(${name} PRIVATE ${CMAKE_SOURCE_DIR}/tests)
endfunction()

sketch_bench(bench_inflate bench_inflate.cpp)
# Measured as the programs run: with their huge-page allocation functions.
target_sources(bench_inflate PRIVATE $<TARGET_OBJECTS:sketch_huge_pages_new>)
sketch_bench(bench_decode bench_decode.cpp)
target_link_libraries(bench_decode PRIVATE sketch_hid GTest::gtest)
target_compile_definitions(bench_decode PRIVATE SKETCH_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
                           SKETCH_SHARED_TRACES="${SKETCH_SHARED_TRACES}")
sketch_bench(bench_shading bench_shading.cpp)
sketch_bench(bench_sketchd bench_sketchd.cpp)
target_link_libraries(bench_sketchd PRIVATE sketch_proto)
target_compile_definitions(bench_sketchd PRIVATE SKETCH_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
                           SKETCHD_BINARY="$<TARGET_FILE:sketchd>")
add_dependencies(bench_sketchd sketchd)
sketch_bench(bench_export bench_export.cpp)
target_sources(bench_export PRIVATE $<TARGET_OBJECTS:sketch_huge_pages_new>)
target_compile_definitions(bench_export PRIVATE SKETCH_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
sketch_bench(bench_live bench_live.cpp)
target_sources(bench_live PRIVATE $<TARGET_OBJECTS:sketch_huge_pages_new>)
target_link_libraries(bench_live PRIVATE nlohmann_json::nlohmann_json)
target_compile_definitions(bench_live PRIVATE SKETCH_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
sketch_bench(bench_canvas bench_canvas.cpp)
target_sources(bench_canvas PRIVATE $<TARGET_OBJECTS:sketch_huge_pages_new>)
target_compile_definitions(bench_canvas PRIVATE SKETCH_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
# The machine's floor for fresh memory (docs/performance.md): no library, one pass.
add_executable(bench_fresh_memory bench_fresh_memory.cpp)
target_link_libraries(bench_fresh_memory PRIVATE sketch_warnings)
