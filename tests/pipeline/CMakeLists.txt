# Pipeline, console progress, voxel downsampling, the exports, and the --batch / export commands
# run as the built binary (tests/support/run_mapstation).
mapstation_add_test(pipeline_tests
  SOURCES
    tiny_session.cpp
    pipeline_test.cpp
    console_progress_test.cpp
    pose_export_test.cpp
    map_export_test.cpp
    session_file_export_test.cpp
    session_export_test.cpp
    cli_test.cpp
  LIBS mapstation_pipeline)
add_dependencies(pipeline_tests mapstation)
