# Tests of gui/: renderer pixels (OSMesa), the GUI driven by synthetic ImGui input, the
# --screenshot command, and the real-window smoke test under xvfb-run.
if(NOT TARGET mapstation_gui)
  message(STATUS "tests/gui: skipped (gui/ was not built)")
  return()
endif()

add_library(mapstation_gui_test_session STATIC gui_test_session.cpp)
target_link_libraries(mapstation_gui_test_session PUBLIC mapstation_session mapstation_io)
target_compile_options(mapstation_gui_test_session PRIVATE ${MAPSTATION_WARNINGS})
# The headless GUI test driver: a GuiApp on OSMesa with synthetic ImGui input (gui_test_driver.hpp).
add_library(mapstation_gui_test_driver STATIC gui_test_driver.cpp)
target_link_libraries(mapstation_gui_test_driver PUBLIC mapstation_gui mapstation_gui_test_session
  mapstation_imgui_backends GTest::gtest)
target_compile_options(mapstation_gui_test_driver PRIVATE ${MAPSTATION_WARNINGS})

mapstation_add_test(gui_render_tests SOURCES render_pixel_test.cpp LIBS mapstation_gui)
mapstation_add_test(gui_interaction_tests SOURCES gui_interaction_test.cpp LIBS mapstation_gui_test_driver)
# Controls that do what they say (#18): key taps, top view, framing, zoom, job guards, layouts.
mapstation_add_test(gui_controls_tests SOURCES gui_controls_test.cpp
  gui_job_inputs_test.cpp  # a job refused only when what it read changed; the grid lock (#18)
  gui_cost_plot_test.cpp   # the cost plot's label and curve on the screen (#18)
  LIBS mapstation_gui_test_driver)
target_include_directories(gui_controls_tests PRIVATE ${PROJECT_SOURCE_DIR}/gui/src)  # window_pixels.hpp
# A randomized interaction (fixed seed; MAPSTATION_SOAK_ACTIONS / MAPSTATION_SOAK_SEED for longer runs),
# the seeds that found bugs, and the replay of issue #18's crash sequence.
mapstation_add_test(gui_soak_tests SOURCES gui_soak_test.cpp gui_soak_replay_test.cpp gui_soak_actions.cpp gui_soak_session.cpp
  gui_soak_input.cpp gui_soak_steps.cpp gui_soak_loops.cpp gui_soak_editor.cpp gui_soak_session_panel.cpp gui_soak_view.cpp
  gui_soak_crop.cpp gui_soak_export.cpp
  LIBS mapstation_gui_test_driver mapstation_planning TIMEOUT 900)
mapstation_add_test(gui_step_views_tests SOURCES step_views_test.cpp
  LIBS mapstation_gui_test_driver mapstation_planning)
# The pick display and the loop workbench (#18).
mapstation_add_test(gui_loop_workbench_tests SOURCES loop_workbench_test.cpp loop_workbench_handle_test.cpp LIBS mapstation_gui_test_driver)
# The loop workbench's move / rotate handle (#18): its hit testing and drag math, no GL.
mapstation_add_test(gui_loop_workbench_gizmo_tests SOURCES loop_workbench_gizmo_test.cpp LIBS mapstation_gui)
mapstation_add_test(gui_map_editor_tests SOURCES map_editor_editing_test.cpp map_editor_unsaved_test.cpp LIBS mapstation_gui_test_driver)
# The operator workflow on the real BALM keyframes (../shared/data; skipped when missing).
mapstation_add_test(gui_balm_workflow_tests SOURCES balm_workflow_test.cpp LIBS mapstation_gui_test_driver)
# A session with odometry imported from another system (simulated drive, drifted odometry): loops,
# their automatic acceptance in the loop table, pose graph, reject and undo.
mapstation_add_test(gui_imported_odometry_tests SOURCES imported_odometry_test.cpp
  LIBS mapstation_gui_test_driver mapstation_simulation TIMEOUT 1200)
mapstation_add_test(gui_render_on_demand_tests SOURCES render_on_demand_test.cpp
  LIBS mapstation_gui mapstation_gui_test_session mapstation_imgui_backends)
# The notes' pixels are read with OpenCV (#18).
find_package(OpenCV REQUIRED COMPONENTS core imgcodecs)
mapstation_add_test(gui_screenshot_cli_tests SOURCES screenshot_cli_test.cpp LIBS mapstation_gui_test_session
  opencv_core opencv_imgcodecs)
add_dependencies(gui_screenshot_cli_tests mapstation)

add_executable(gui_make_test_session make_test_session.cpp)
target_link_libraries(gui_make_test_session PRIVATE mapstation_gui_test_session)
# The window smoke test: xvfb-run + xdotool; ctest shows it as skipped when they are missing, and
# as failed when MAPSTATION_REQUIRE_GUI is on (CI), which the test reads from its environment.
add_test(NAME gui_window_smoke
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/window_smoke_test.sh $<TARGET_FILE:mapstation>
          $<TARGET_FILE:gui_make_test_session> ${CMAKE_CURRENT_BINARY_DIR}/window_smoke)
set_tests_properties(gui_window_smoke PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 120 LABELS gui_window_smoke)
if(MAPSTATION_REQUIRE_GUI)
  set_tests_properties(gui_window_smoke PROPERTIES ENVIRONMENT MAPSTATION_REQUIRE_GUI=1)
endif()
add_dependencies(gui_make_test_session mapstation)

if(MAPSTATION_BUILD_BENCHMARKS)
  add_executable(gui_bench gui_bench.cpp gui_bench_response.cpp)
  target_link_libraries(gui_bench PRIVATE mapstation_gui mapstation_imgui_backends)
  target_compile_options(gui_bench PRIVATE ${MAPSTATION_WARNINGS})
  # What a Measure click costs (#18): point picking over the drawn points.
  add_executable(point_pick_bench point_pick_bench.cpp)
  target_link_libraries(point_pick_bench PRIVATE mapstation_gui)
  target_compile_options(point_pick_bench PRIVATE ${MAPSTATION_WARNINGS})
endif()
# The option widgets drawn from the steps' option tables, on a headless ImGui context.
mapstation_add_test(gui_option_widgets_tests SOURCES option_widgets_test.cpp LIBS mapstation_gui mapstation_imgui_backends)
# Overlay toggles, the colour legend, the stale plan label, the backup prompt and recovery (#18).
mapstation_add_test(gui_overlays_tests SOURCES gui_overlays_test.cpp LIBS mapstation_gui_test_driver)
target_include_directories(gui_overlays_tests PRIVATE ${PROJECT_SOURCE_DIR}/gui/src)  # legend.hpp, window_pixels.hpp
# Measure (point picking, coordinates, distance) and per-scan show / hide / isolate (#18).
mapstation_add_test(gui_measure_tests SOURCES measure_test.cpp LIBS mapstation_gui_test_driver)
mapstation_add_test(gui_scan_visibility_tests SOURCES scan_visibility_test.cpp LIBS mapstation_gui_test_driver)
# Export panel and file dialog (GUI issue #18): compared with `mapstation export`'s files.
mapstation_add_test(gui_export_panel_tests SOURCES export_panel_test.cpp LIBS mapstation_gui_test_driver)
add_dependencies(gui_export_panel_tests mapstation)
mapstation_add_test(gui_file_dialog_tests SOURCES file_dialog_test.cpp LIBS mapstation_gui_test_driver)
# Select and crop (#18): box selection in the 3D view, delete, undo, save + reopen, export.
mapstation_add_test(gui_crop_tests SOURCES crop_test.cpp LIBS mapstation_gui_test_driver)
# Step parameters as widgets, the last run as a table, the session panel's one Open / Save as (#18).
mapstation_add_test(gui_step_parameters_tests SOURCES step_parameters_test.cpp LIBS mapstation_gui_test_driver)
