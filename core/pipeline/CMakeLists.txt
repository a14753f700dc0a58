# core/pipeline: runs the processing steps on a session (Step, Pipeline, Progress) and exports
# what a session holds (pose sets, the merged map, the grid map, the plan). No PCL here: point
# clouds go through mapstation_io.
add_library(mapstation_pipeline STATIC
  src/format_duration.cpp
  src/console_progress.cpp
  src/step_registry.cpp
  src/pipeline.cpp
  src/pipeline_report.cpp
  src/voxel_downsample.cpp
  src/pose_export.cpp
  src/map_export.cpp
  src/session_file_export.cpp
  # Steps: one adapter per algorithm library, registered in StepRegistry::standard().
  src/steps/odometry_step.cpp
)
target_include_directories(mapstation_pipeline PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(mapstation_pipeline PUBLIC mapstation_session mapstation_io mapstation_geometry
  PRIVATE mapstation_odometry)
target_compile_options(mapstation_pipeline PRIVATE ${MAPSTATION_WARNINGS})
