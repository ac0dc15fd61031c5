# libFuzzer targets (clang only): configure with the `fuzz` preset. Each runs under CTest
# for a bounded time, growing a corpus in the build tree from the checked-in seeds.
set(SKETCH_FUZZ_SECONDS 30 CACHE STRING "Seconds each fuzz target runs under ctest")
foreach(target descriptor pen trace)
  add_executable(fuzz_${target} fuzz_${target}.cpp)
  target_link_libraries(fuzz_${target} PRIVATE sketch_hid sketch_warnings)
  target_compile_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
  target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
  set(work ${CMAKE_CURRENT_BINARY_DIR}/corpus/${target})
  file(MAKE_DIRECTORY ${work})
  add_test(NAME fuzz.${target}
    COMMAND fuzz_${target} -max_total_time=${SKETCH_FUZZ_SECONDS} -timeout=10 -rss_limit_mb=2048
            -print_final_stats=1 ${work} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${target})
  set_tests_properties(fuzz.${target} PROPERTIES TIMEOUT 600)
endforeach()
