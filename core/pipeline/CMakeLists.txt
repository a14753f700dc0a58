# core/pipeline: runs the processing steps on a session (Step, Pipeline, Progress) and exports
# what a session holds (pose sets, the merged map, the grid map, the plan). No PCL here: point
# clouds go through mapstation_io.
file(GLOB MAPSTATION_STEP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/steps/*.cpp)
add_library(mapstation_pipeline STATIC
  src/format_duration.cpp
  src/console_progress.cpp
  src/step_registry.cpp
  src/pipeline.cpp
  src/pipeline_report.cpp
  src/pose_export.cpp
  src/map_export.cpp
  src/session_file_export.cpp
  # One export of any part (mapstation export and the GUI's Export panel) and the plan's derived files.
  src/session_export.cpp
  src/plan_export.cpp
  src/plan_options.cpp
  src/console_runner.cpp
  src/registration_report.cpp
  src/plan_map_file.cpp
  # Steps: one adapter per algorithm library (src/steps/<name>_step.cpp), registered in
  # StepRegistry::standard().
  ${MAPSTATION_STEP_SOURCES}
)
target_include_directories(mapstation_pipeline PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(mapstation_pipeline PUBLIC mapstation_options mapstation_session mapstation_io mapstation_geometry
  mapstation_planning mapstation_posegraph mapstation_registration
  PRIVATE mapstation_odometry mapstation_refine mapstation_mapping)
target_compile_options(mapstation_pipeline PRIVATE ${MAPSTATION_WARNINGS})
# Progress / iterations / cancel and the shared result vocabulary (core/common).
target_link_libraries(mapstation_pipeline PUBLIC mapstation_common)
