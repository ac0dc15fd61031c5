cmake_minimum_required(VERSION 3.25)
project(Sketchform VERSION 0.1.0 LANGUAGES C CXX
        DESCRIPTION "Pen strokes on a graphics tablet into 3D models")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

option(SKETCH_WERROR "Treat compiler warnings as errors" OFF)
option(SKETCH_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(SKETCH_BUILD_TESTS "Build the GoogleTest suites" ON)
option(SKETCH_BUILD_BENCH "Build the Google Benchmark programs" ON)
option(SKETCH_BUILD_VIEWER "Build sketch-viewer (GLFW/OpenGL)" ON)
option(SKETCH_BUILD_FUZZERS "Build libFuzzer targets (needs clang)" OFF)

include(GNUInstallDirs)
# udev rules and systemd units live in <prefix>/lib, never in the multiarch libdir.
set(CMAKE_INSTALL_LIBDIR_BASE lib)
# Installed programs find libsketch.so beside them (prefix installs and /usr alike).
set(CMAKE_INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
set(SKETCH_DEVICE_TABLE ${CMAKE_SOURCE_DIR}/hid/data/devices.json)
set(SKETCH_UDEV_RULES ${CMAKE_SOURCE_DIR}/udev/70-sketchd.rules)

# Warnings apply to our targets only, through this interface library.
add_library(sketch_warnings INTERFACE)
target_compile_options(sketch_warnings INTERFACE -Wall -Wextra -Wpedantic
                       $<$<BOOL:${SKETCH_WERROR}>:-Werror>)

if(SKETCH_SANITIZE)
  # GCC 12's -Wmaybe-uninitialized misfires under -fsanitize on OpenMesh's property
  # containers (std::vector<VectorT>::push_back(T())); it stays on in the other builds.
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    target_compile_options(sketch_warnings INTERFACE -Wno-maybe-uninitialized)
  endif()
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  # What the code and the tests ask where the sanitizers' allocator replaces glibc's (one
  # name for GCC's __SANITIZE_ADDRESS__ and clang's __has_feature(address_sanitizer)).
  add_compile_definitions(SKETCH_SANITIZED)
  add_link_options(-fsanitize=address,undefined)
endif()

# Under the sanitizers the programs' front ends (command lines, UI, test drivers that
# mostly start processes and compare files) compile at -O0: CLI11's and GoogleTest's
# headers take 2.5× longer to compile instrumented at -O1, and the work these files do is
# in the libraries, which keep -O1. (-O0 hides nothing from ASan or UBSan.)
function(sketch_front_end)
  if(SKETCH_SANITIZE)
    foreach(t ${ARGN})
      target_compile_options(${t} PRIVATE -O0)
    endforeach()
  endif()
endfunction()

if(SKETCH_BUILD_FUZZERS)
  # Every library a fuzz target links is instrumented for coverage, so that libFuzzer sees
  # the parsers' branches (the targets themselves add -fsanitize=fuzzer).
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

find_package(PkgConfig REQUIRED)
find_package(OpenMesh REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)
find_package(Threads REQUIRED)

# Tests read the shared recordings through this path when it exists.
set(SKETCH_SHARED_TRACES "${CMAKE_SOURCE_DIR}/../shared/traces" CACHE PATH
    "Folder with the shared HID recordings (tests skip what is missing)")

enable_testing()
# One layer per folder, every arrow pointing one way (docs/architecture.md):
#   proto ← hid ← daemon;  proto ← libsketch;  {hid, libsketch} ← tools;  libsketch ← viewer
add_subdirectory(proto)
add_subdirectory(hid)
add_subdirectory(daemon)
add_subdirectory(libsketch)
add_subdirectory(cli)
add_subdirectory(tools)
add_subdirectory(bridges)
if(SKETCH_BUILD_VIEWER)
  add_subdirectory(viewer)
endif()
add_subdirectory(udev)
add_subdirectory(systemd)
include(cmake/Packaging.cmake)
if(SKETCH_BUILD_TESTS)
  add_subdirectory(tests)
endif()

if(SKETCH_BUILD_FUZZERS)
  add_subdirectory(tests/fuzz)
endif()
if(SKETCH_BUILD_BENCH)
  add_subdirectory(bench)
endif()
