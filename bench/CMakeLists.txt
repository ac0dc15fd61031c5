find_package(benchmark REQUIRED)

function(sketch_bench name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE sketch_model benchmark::benchmark sketch_warnings)
  target_include_directories(${name} PRIVATE ${CMAKE_SOURCE_DIR}/tests)
endfunction()

sketch_bench(bench_inflate bench_inflate.cpp)
