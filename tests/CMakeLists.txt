find_package(GTest REQUIRED)
include(GoogleTest)

add_library(sketch_test_support INTERFACE)
target_include_directories(sketch_test_support INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(sketch_test_support INTERFACE
  SKETCH_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
  SKETCH_SHARED_TRACES="${SKETCH_SHARED_TRACES}")

# One executable per layer; the folders mirror the code they test (proto, hid, daemon,
# libsketch, tools, viewer, live, fuzz).
function(sketch_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE sketch_model sketch_test_support GTest::gtest_main
                        GTest::gmock sketch_warnings)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endfunction()

sketch_test(proto_tests
  proto/events_test.cpp
  proto/session_test.cpp
  proto/wire_test.cpp)

sketch_test(libsketch_tests
  libsketch/polygon_test.cpp
  libsketch/inflate_test.cpp
  libsketch/inflate_general_test.cpp
  libsketch/adaptive_test.cpp
  libsketch/drawings_test.cpp
  libsketch/live_test.cpp
  libsketch/huge_pages_test.cpp
  libsketch/trimesh_test.cpp
  libsketch/indexed_mesh_test.cpp
  libsketch/budget_test.cpp
  libsketch/print_test.cpp)

# The programs' operator new, linked in as into the programs (not under the sanitizers,
# which bring their own allocator).
if(NOT SKETCH_SANITIZE)
  sketch_test(huge_pages_new_tests libsketch/huge_pages_new_test.cpp $<TARGET_OBJECTS:sketch_huge_pages_new>)
endif()

sketch_test(shading_tests
  libsketch/shading/sfs_test.cpp
  libsketch/shading/canvas_test.cpp
  libsketch/shading/heightfield_test.cpp
  libsketch/shading/image_test.cpp)
pkg_check_modules(STB_TEST REQUIRED IMPORTED_TARGET stb)
target_link_libraries(shading_tests PRIVATE PkgConfig::STB_TEST)

sketch_test(cli_tests cli/parse_test.cpp)
target_link_libraries(cli_tests PRIVATE sketch_cli_options)

sketch_test(hid_tests
  hid/trace_test.cpp
  hid/descriptor_test.cpp
  hid/parser_test.cpp
  hid/pad_test.cpp
  hid/frame_test.cpp
  hid/kernel_tablet_test.cpp
  hid/kernel_wacom_test.cpp
  hid/settings_test.cpp
  hid/usb_id_test.cpp
  hid/pen_interface_test.cpp
  hid/device_table_test.cpp
  hid/every_model_test.cpp
  hid/recordings_test.cpp)
target_link_libraries(hid_tests PRIVATE sketch_hid nlohmann_json::nlohmann_json)

sketch_test(sketchd_tests daemon/sketchd_test.cpp daemon/recorder_test.cpp)
target_link_libraries(sketchd_tests PRIVATE sketch_hid sketchd_core)
target_compile_definitions(sketchd_tests PRIVATE SKETCHD_BINARY="$<TARGET_FILE:sketchd>")
# The daemon's soak: clients churn around a healthy one (SKETCH_SOAK_SECONDS, default 20).
# Under the sanitizers without ASan's quarantine of freed memory, which would read as growth.
add_executable(daemon_soak_tests daemon/soak_test.cpp)
target_link_libraries(daemon_soak_tests PRIVATE sketch_test_support sketch_proto GTest::gtest_main sketch_warnings)
target_compile_definitions(daemon_soak_tests PRIVATE SKETCHD_BINARY="$<TARGET_FILE:sketchd>")
add_dependencies(daemon_soak_tests sketchd)
gtest_discover_tests(daemon_soak_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600 RUN_SERIAL TRUE
                     ENVIRONMENT "ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:quarantine_size_mb=0")
add_dependencies(sketchd_tests sketchd)

sketch_test(install_tests install/udev_rules_test.cpp)
target_link_libraries(install_tests PRIVATE sketch_hid nlohmann_json::nlohmann_json)
target_compile_definitions(install_tests PRIVATE SKETCH_UDEV_RULES="${SKETCH_UDEV_RULES}"
                           SKETCH_SYSTEMD_DIR="${CMAKE_BINARY_DIR}/systemd")
if(NOT SKETCH_SANITIZE)  # the consumer is built without the sanitizers' runtime
  add_test(NAME install.consumer COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install/consumer_test.sh
           ${CMAKE_BINARY_DIR} ${CMAKE_SOURCE_DIR})
  set_tests_properties(install.consumer PROPERTIES TIMEOUT 300)
endif()

if(SKETCH_BUILD_VIEWER)
  sketch_test(viewer_tests viewer/core_test.cpp viewer/scheduler_test.cpp)
  target_link_libraries(viewer_tests PRIVATE viewer_core)
  add_executable(viewer_render_tests viewer/render_test.cpp)
  target_link_libraries(viewer_render_tests PRIVATE sketch_test_support GTest::gtest_main sketch_warnings)
  gtest_discover_tests(viewer_render_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 900
                       ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0:abort_on_error=1:quarantine_size_mb=0")
  target_link_libraries(viewer_render_tests PRIVATE PkgConfig::STB_TEST)
  # Under the sanitizers the soak runs a fifth of the drawings (ASan is ~10× slower), the
  # kiosk soak a fiftieth of its visitors (the viewer's own code runs at -O0 there), and
  # the viewer processes run without LeakSanitizer (Mesa and X11 keep allocations to exit)
  # and without ASan's quarantine of freed memory, which would read as growth.
  target_compile_definitions(viewer_render_tests PRIVATE SKETCH_VIEWER_BINARY="$<TARGET_FILE:sketch_viewer>"
                             SKETCH_SOAK_DIVISOR=$<IF:$<BOOL:${SKETCH_SANITIZE}>,5,1>
                             SKETCH_KIOSK_SOAK_DIVISOR=$<IF:$<BOOL:${SKETCH_SANITIZE}>,50,1>)
  add_dependencies(viewer_render_tests sketch_viewer)
  # The real window under Xvfb, driven with synthesized mouse and keys (xdotool).
  add_test(NAME viewer.window_driven_by_mouse_and_keys
           COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/viewer/window_test.py $<TARGET_FILE:sketch_viewer>
                   $<TARGET_FILE:sketch_cli> ${CMAKE_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/window)
  set_tests_properties(viewer.window_driven_by_mouse_and_keys PROPERTIES TIMEOUT 600 SKIP_REGULAR_EXPRESSION "^SKIP:"
                       ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0:abort_on_error=1")
  # A canvas larger than the live model's: the lift on the live grid, then the refine.
  add_test(NAME viewer.large_canvas_refines
           COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/viewer/large_canvas_test.py $<TARGET_FILE:sketch_viewer>
                   $<TARGET_FILE:sketch_cli> ${CMAKE_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/large-canvas)
  set_tests_properties(viewer.large_canvas_refines PROPERTIES TIMEOUT 600 SKIP_REGULAR_EXPRESSION "^SKIP:"
                       ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0:abort_on_error=1")
  # The kiosk's take-home: the window, zbarimg on its screenshot, sketch serve, Chromium.
  add_test(NAME viewer.take_home_qr_to_phone
           COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/viewer/take_home_test.py $<TARGET_FILE:sketch_viewer>
                   $<TARGET_FILE:sketch_cli> ${CMAKE_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/take-home)
  set_tests_properties(viewer.take_home_qr_to_phone PROPERTIES TIMEOUT 900 SKIP_REGULAR_EXPRESSION "^SKIP:"
                       ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0:abort_on_error=1")
  # The names a pen display's "monitor" setting takes, as GLFW (and xrandr) say them.
  # Passes only when the viewer exits 0 and its first line names the screen.
  add_test(NAME viewer.monitors_by_name
           COMMAND bash -c "set -o pipefail; xvfb-run -a -s '-screen 0 1600x900x24' \"$0\" --monitors | tee /dev/stderr | sed -n 1p | grep -qx 'screen  1600x900 at 0,0  (primary)'"
                   $<TARGET_FILE:sketch_viewer>)
  set_tests_properties(viewer.monitors_by_name PROPERTIES ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0")
endif()

sketch_test(e2e_tests tools/e2e_test.cpp)
target_link_libraries(e2e_tests PRIVATE sketch_hid nlohmann_json::nlohmann_json)
target_compile_definitions(e2e_tests PRIVATE SKETCHD_BINARY="$<TARGET_FILE:sketchd>"
                           SKETCH_BINARY="$<TARGET_FILE:sketch_cli>")
add_dependencies(e2e_tests sketchd sketch_cli)

# The live path through a real kernel: QEMU boots Debian's kernel, uhid-replay makes
# virtual tablets from traces (tests/live). Skipped where QEMU or the guest kernel is
# missing, unless SKETCH_REQUIRE_LIVE=1.
add_executable(uhid-replay live/uhid_replay.cpp)
target_link_libraries(uhid-replay PRIVATE sketch_hid CLI11::CLI11 sketch_warnings)
add_executable(usbip-tablet live/usbip_tablet.cpp)
target_link_libraries(usbip-tablet PRIVATE sketch_hid CLI11::CLI11 sketch_warnings)
# Alone (RUN_SERIAL): the guest's emulated CPUs must not be starved by other tests, or a
# reader falls behind the kernel's hidraw buffer (64 reports), which drops what overflows.
add_executable(live_tests live/live_test.cpp)
target_link_libraries(live_tests PRIVATE sketch_model sketch_test_support GTest::gtest_main sketch_warnings
                      sketch_hid nlohmann_json::nlohmann_json)
gtest_discover_tests(live_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 900 RUN_SERIAL TRUE)
target_compile_definitions(live_tests PRIVATE SKETCHD_BINARY="$<TARGET_FILE:sketchd>"
                           SKETCH_BINARY="$<TARGET_FILE:sketch_cli>" UHID_REPLAY_BINARY="$<TARGET_FILE:uhid-replay>"
                           USBIP_TABLET_BINARY="$<TARGET_FILE:usbip-tablet>")
add_dependencies(live_tests sketchd sketch_cli uhid-replay usbip-tablet)

# glTF/GLB against the Khronos validator (npm, tests/npm).
add_test(NAME tools.gltf_validator COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tools/gltf_validator_test.sh
         $<TARGET_FILE:sketch_cli> ${CMAKE_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/gltf)
set_tests_properties(tools.gltf_validator PROPERTIES TIMEOUT 300 SKIP_REGULAR_EXPRESSION "^SKIP:")

# sketch serve: what it serves and refuses over real sockets, and its pages in Chromium.
add_test(NAME tools.serve COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/tools/serve_test.py $<TARGET_FILE:sketch_cli>
         ${CMAKE_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/serve)
# Its batch renders posters with the viewer: without LeakSanitizer, as in the render tests
# (Mesa keeps allocations to exit).
set_tests_properties(tools.serve PROPERTIES TIMEOUT 600 ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0:abort_on_error=1")

# The shading's detail in a budgeted GLB's normal maps, rendered by <model-viewer>.
add_test(NAME tools.normal_maps_keep_the_detail COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/tools/normal_map_test.py
         $<TARGET_FILE:sketch_cli> ${CMAKE_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/normal-maps)
set_tests_properties(tools.normal_maps_keep_the_detail PROPERTIES TIMEOUT 1200 SKIP_REGULAR_EXPRESSION "^SKIP:")

# sketch mesh --print: admesh and PrusaSlicer's command line on its STL and 3MF.
add_test(NAME tools.print_admesh_and_slicer COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tools/print_test.sh
         $<TARGET_FILE:sketch_cli> ${CMAKE_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/print)
set_tests_properties(tools.print_admesh_and_slicer PROPERTIES TIMEOUT 1200 SKIP_REGULAR_EXPRESSION "^SKIP:")

# sketch batch + sketch gallery, the page in headless Chromium.
add_test(NAME tools.batch_and_gallery COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tools/gallery_test.sh
         $<TARGET_FILE:sketch_cli> ${CMAKE_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/gallery)
# The viewer that renders the PNGs runs without LeakSanitizer, as in the render tests (Mesa
# keeps allocations to exit).
set_tests_properties(tools.batch_and_gallery PROPERTIES TIMEOUT 300 SKIP_REGULAR_EXPRESSION "^SKIP:" RUN_SERIAL TRUE
                     ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0:abort_on_error=1")

# The bridges against real receivers: oscdump (liblo-tools) for OSC and TUIO 2.0, a page in
# headless Chromium and a Python websockets client for the WebSocket stream.
add_test(NAME bridges.osc_and_tuio
         COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/bridges/osc_test.py $<TARGET_FILE:sketchd> $<TARGET_FILE:sketch_cli>
                 $<TARGET_FILE:sketch_osc> ${CMAKE_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/bridges-osc)
add_test(NAME bridges.websocket
         COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/bridges/websocket_test.py $<TARGET_FILE:sketchd>
                 $<TARGET_FILE:sketch_cli> $<TARGET_FILE:sketch_ws> ${CMAKE_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/bridges-ws)
set_tests_properties(bridges.osc_and_tuio bridges.websocket PROPERTIES TIMEOUT 300 SKIP_REGULAR_EXPRESSION "^SKIP:")

# The command-line tool: exit codes, one-line errors, summaries.
set(CLI_OUT ${CMAKE_CURRENT_BINARY_DIR}/cli)
file(MAKE_DIRECTORY ${CLI_OUT})
function(sketch_cli_test name rc)
  cmake_parse_arguments(A "" "OUT;ERR" "ARGS" ${ARGN})
  set(defs -DRC=${rc})
  if(A_OUT)
    list(APPEND defs "-DOUT_REGEX=${A_OUT}")
  endif()
  if(A_ERR)
    list(APPEND defs "-DERR_REGEX=${A_ERR}")
  endif()
  string(REPLACE ";" "|" cmd "$<TARGET_FILE:sketch_cli>;${A_ARGS}")
  add_test(NAME sketch_cli.${name} COMMAND ${CMAKE_COMMAND} "-DCMD=${cmd}" ${defs}
           -P ${CMAKE_CURRENT_SOURCE_DIR}/tools/cli/expect.cmake)
endfunction()

set(EX ${CMAKE_SOURCE_DIR}/examples)
sketch_cli_test(mesh_example 0 ARGS mesh ${EX}/almond.jsonl -o ${CLI_OUT}/almond.obj --sls 2 --tec 2 --ic 0.6
                OUT "closed manifold \\(euler 2, 1 part\\).*shading strokes moved")
sketch_cli_test(mesh_every_format 0 ARGS mesh ${EX}/disk.jsonl -o ${CLI_OUT}/disk.stl --sls 4 --tec 4 --ic 1
                OUT "disk.stl: .*closed manifold")
sketch_cli_test(mesh_glb_for_sharing 0 ARGS mesh ${EX}/fish.jsonl -o ${CLI_OUT}/fish.glb --sls 2 --quantize --texture
                --max-bytes 2000000 OUT "fish.glb: .*closed manifold.*simplify")
sketch_cli_test(mesh_cannot_fit 1 ARGS mesh ${EX}/disk.jsonl -o ${CLI_OUT}/x.glb --sls 4 --max-bytes 100
                ERR "cannot fit the model into 100 bytes")
sketch_cli_test(mesh_heightfield 0 ARGS mesh ${EX}/almond.jsonl -o ${CLI_OUT}/a.ply --sls 3 --tec 3
                --heightfield ${CLI_OUT}/a.pfm --emboss --displace normal --both-sides --brush large
                OUT "closed manifold")
sketch_cli_test(mesh_missing_file 1 ARGS mesh ${CLI_OUT}/does-not-exist.jsonl -o ${CLI_OUT}/x.obj
                ERR "cannot open file")
sketch_cli_test(mesh_bad_extension 1 ARGS mesh ${EX}/disk.jsonl -o ${CLI_OUT}/x.fbx ERR "must end in")
sketch_cli_test(mesh_bad_light 1 ARGS mesh ${EX}/disk.jsonl -o ${CLI_OUT}/x.obj --light 1,2 ERR "light")
sketch_cli_test(mesh_bad_session 1 ARGS mesh ${CMAKE_CURRENT_SOURCE_DIR}/tools/cli/bad.jsonl -o ${CLI_OUT}/x.obj
                ERR "bad.jsonl:3: \"x\" = 1.5 is outside")
sketch_cli_test(mesh_not_monotone 1 ARGS mesh ${CMAKE_CURRENT_SOURCE_DIR}/tools/cli/c_shape.jsonl -o ${CLI_OUT}/x.obj
                --inflate sweep ERR "not monotone")
sketch_cli_test(mesh_any_shape 0 ARGS mesh ${CMAKE_CURRENT_SOURCE_DIR}/tools/cli/c_shape.jsonl -o ${CLI_OUT}/c.obj --sls 2
                OUT "closed manifold \\(euler 2, 1 part\\).*general method")
sketch_cli_test(usage_error 2 ARGS mesh)
sketch_cli_test(sfs_pgm 0 ARGS sfs ${CMAKE_CURRENT_SOURCE_DIR}/tools/cli/ramp.pgm -o ${CLI_OUT}/ramp.pfm
                --png ${CLI_OUT}/ramp.png --light 1,1,1 --iterations 5 OUT "8x4 depth after 5 sweeps")
sketch_cli_test(sfs_not_an_image 1 ARGS sfs ${CMAKE_CURRENT_SOURCE_DIR}/tools/cli/bad.jsonl -o ${CLI_OUT}/x.pfm
                ERR "not a PGM or PNG")
sketch_cli_test(decode_bundled 0 ARGS decode ${CMAKE_SOURCE_DIR}/tests/data/traces/recordings/Wacom_PenPartner__hidrecord.hid.txt
                -o ${CLI_OUT}/penpartner.jsonl OUT "wacom-graphire\\): 874 reports, 746 samples, 3 strokes")
sketch_cli_test(decode_needs_protocol 1 ARGS decode ${CMAKE_CURRENT_SOURCE_DIR}/tools/cli/no_descriptor.txt
                ERR "no_descriptor.txt: nothing decoded: no report descriptor and no device ids \\(I: line\\): give --device VID:PID or --protocol NAME")
sketch_cli_test(decode_forced 0 ARGS decode ${CMAKE_CURRENT_SOURCE_DIR}/tools/cli/no_descriptor.txt --protocol wacom-bpt
                --device 056a:037a -o ${CLI_OUT}/bpt.jsonl OUT "wacom-bpt\\): 3 reports, 2 samples, 1 strokes")

# Test drivers that start processes and compare files (see sketch_front_end).
sketch_front_end(hid_tests sketchd_tests install_tests e2e_tests)
if(TARGET live_tests)
  sketch_front_end(live_tests uhid-replay usbip-tablet)
endif()
