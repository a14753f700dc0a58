# gui/: the operator GUI library. Three parts (see README.md): the renderer (GL 3.3 core, draws a
# Scene into a framebuffer; OSMesa reuses it for --screenshot and tests), the views (3D map with
# camera and picking) and the panels (free functions over the session that start steps and push
# commands). Depends on core/, never the reverse.
find_package(glfw3 QUIET)
find_path(MAPSTATION_IMGUI_INCLUDE imgui.h PATHS /usr/include/imgui)
find_library(MAPSTATION_IMGUI_LIBRARY imgui)
find_library(MAPSTATION_STB_LIBRARY stb)
find_path(MAPSTATION_OSMESA_INCLUDE GL/osmesa.h)
set(MAPSTATION_IMGUI_BACKENDS /usr/share/doc/libimgui-dev/examples/backends)

set(_mapstation_gui_missing "")
if(NOT glfw3_FOUND)
  list(APPEND _mapstation_gui_missing "GLFW (libglfw3-dev)")
endif()
if(NOT MAPSTATION_IMGUI_INCLUDE OR NOT MAPSTATION_IMGUI_LIBRARY)
  list(APPEND _mapstation_gui_missing "Dear ImGui (libimgui-dev)")
endif()
if(NOT EXISTS ${MAPSTATION_IMGUI_BACKENDS}/imgui_impl_opengl3.cpp)
  list(APPEND _mapstation_gui_missing "the ImGui backend sources (${MAPSTATION_IMGUI_BACKENDS}, libimgui-dev)")
endif()
if(NOT MAPSTATION_STB_LIBRARY)
  list(APPEND _mapstation_gui_missing "stb (libstb-dev)")
endif()
if(NOT MAPSTATION_OSMESA_INCLUDE)
  list(APPEND _mapstation_gui_missing "OSMesa (libosmesa6-dev)")
endif()
# Whether gui/ was built, for tests/ci/check_test_floors.py (the GUI suites' floors apply only then).
if(_mapstation_gui_missing)
  list(JOIN _mapstation_gui_missing ", " _mapstation_gui_missing_text)
  set(MAPSTATION_GUI_BUILT OFF CACHE INTERNAL "gui/ and its tests were built")
  if(MAPSTATION_REQUIRE_GUI)
    message(FATAL_ERROR "gui/: missing ${_mapstation_gui_missing_text}; MAPSTATION_REQUIRE_GUI is on (CI), "
                        "so the GUI and its test suites must build (scripts/common.sh installs them)")
  endif()
  message(WARNING "gui/: missing ${_mapstation_gui_missing_text}, so mapstation is built without its GUI "
                  "and --screenshot, and the GUI test suites are left out")
  return()
endif()
set(MAPSTATION_GUI_BUILT ON CACHE INTERNAL "gui/ and its tests were built")

# The shaders are embedded at build time, so the executable never searches for shaders/.
file(GLOB MAPSTATION_SHADER_FILES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/shaders/*.vert
     ${PROJECT_SOURCE_DIR}/shaders/*.frag ${PROJECT_SOURCE_DIR}/shaders/*.glsl)
set(MAPSTATION_EMBEDDED_SHADERS ${CMAKE_CURRENT_BINARY_DIR}/embedded_shaders.cpp)
add_custom_command(OUTPUT ${MAPSTATION_EMBEDDED_SHADERS}
  COMMAND ${CMAKE_COMMAND} -DSHADER_DIR=${PROJECT_SOURCE_DIR}/shaders -DOUTPUT=${MAPSTATION_EMBEDDED_SHADERS}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_shaders.cmake
  DEPENDS ${MAPSTATION_SHADER_FILES} ${CMAKE_CURRENT_SOURCE_DIR}/embed_shaders.cmake
  COMMENT "Embedding shaders/")

# Debian's libimgui.a carries an OpenGL3 backend that loads libGL itself (and aborts under
# OSMesa): the backend sources are compiled here against our loader (src/gl_functions.hpp).
# The archive's own backend objects are then never pulled in, since ours define the symbols.
add_library(mapstation_imgui_backends STATIC
  ${MAPSTATION_IMGUI_BACKENDS}/imgui_impl_opengl3.cpp
  ${MAPSTATION_IMGUI_BACKENDS}/imgui_impl_glfw.cpp)
target_include_directories(mapstation_imgui_backends PUBLIC ${MAPSTATION_IMGUI_INCLUDE}
  ${MAPSTATION_IMGUI_INCLUDE}/backends PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_compile_definitions(mapstation_imgui_backends PRIVATE IMGUI_IMPL_OPENGL_LOADER_CUSTOM GLFW_INCLUDE_NONE)
target_compile_options(mapstation_imgui_backends PRIVATE -include ${CMAKE_CURRENT_SOURCE_DIR}/src/gl_functions.hpp -w)
target_link_libraries(mapstation_imgui_backends PUBLIC ${MAPSTATION_IMGUI_LIBRARY} ${MAPSTATION_STB_LIBRARY} glfw)

add_library(mapstation_gui STATIC
  src/gl_functions.cpp
  src/osmesa_context.cpp
  src/glfw_context.cpp
  src/camera.cpp
  src/scene.cpp
  src/renderer.cpp
  src/gl_program.cpp
  src/gpu_buffer.cpp
  src/render_signature.cpp
  src/png_image.cpp
  src/display_clouds.cpp
  src/session_scene.cpp
  src/session_files.cpp
  src/screenshot.cpp
  src/job_runner.cpp
  src/step_inputs.cpp  # what each step reads: the stale-result check and the grid lock (#18)
  src/panel_state.cpp
  src/panels.cpp
  src/option_widgets.cpp
  src/loop_panel.cpp
  src/loop_workbench.cpp
  src/loop_workbench_view.cpp
  src/loop_workbench_pick.cpp
  src/loop_workbench_gizmo.cpp  # the loop workbench's move / rotate handle (#18)
  src/shortcuts_panel.cpp
  src/prompt_panels.cpp
  src/posegraph_panel.cpp
  src/plan_panel.cpp
  src/map_view.cpp
  src/map_editor.cpp
  src/map_editor_panel.cpp
  src/gui_app.cpp
  src/gui_app_frame.cpp
  src/gui_window.cpp
  src/headless_keys.cpp
  src/view_note.cpp
  src/gui_app_prompts.cpp
  src/gui_app_autosave.cpp
  # Overlay toggles and the colour legend (#18).
  src/overlay_panel.cpp
  src/legend.cpp
  # Measure and per-scan show / hide / isolate (#18).
  src/point_pick.cpp
  src/measure_tool.cpp
  src/measure_tool_panel.cpp
  src/scan_visibility.cpp
  src/scan_visibility_panel.cpp
  # Export panel and file dialog (GUI issue #18).
  src/export_panel.cpp
  src/file_dialog.cpp
  src/file_dialog_panel.cpp
  # Select and crop.
  src/crop_tool.cpp
  src/crop_tool_panel.cpp
  # Step parameters as widgets and the last run as a table (#18).
  src/step_parameters.cpp
  src/run_summary_table.cpp
  ${MAPSTATION_EMBEDDED_SHADERS})
target_include_directories(mapstation_gui PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src ${MAPSTATION_OSMESA_INCLUDE})
target_link_libraries(mapstation_gui
  PUBLIC mapstation_pipeline mapstation_session mapstation_io mapstation_geometry Eigen3::Eigen Threads::Threads
  PRIVATE mapstation_imgui_backends ${CMAKE_DL_LIBS})
target_compile_options(mapstation_gui PRIVATE ${MAPSTATION_WARNINGS})
# The grid editor: core/mapping's edits as session Commands (public: map_editor.hpp uses them).
target_link_libraries(mapstation_gui PUBLIC mapstation_session mapstation_mapping)
# The Plan panel times the path with core/planning's time model; "Align" registers with
# core/registration; the map editor's operations are core/mapping's.
target_link_libraries(mapstation_gui PUBLIC mapstation_planning PRIVATE mapstation_registration mapstation_mapping)
