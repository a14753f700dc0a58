# core/mapping: the no-go mask layer, flatten, grid edits and their undo (as session Commands).
find_package(OpenCV REQUIRED COMPONENTS core imgcodecs)
mapstation_add_test(mapping_tests
  SOURCES
    nogo_mask_test.cpp
    flatten_test.cpp
    grid_edits_test.cpp
    grid_edits_real_maps_test.cpp
  LIBS mapstation_mapping mapstation_session opencv_core opencv_imgcodecs)

# Grid edits as session Commands (core/session/src/grid_commands.cpp) and the session's grid part.
mapstation_add_test(grid_command_tests SOURCES grid_command_test.cpp LIBS mapstation_session mapstation_mapping)

# The pipeline step adapter (core/pipeline/src/steps/flatten_step.cpp, in mapstation_pipeline).
mapstation_add_test(flatten_step_tests SOURCES flatten_step_test.cpp
  LIBS mapstation_pipeline mapstation_mapping mapstation_session mapstation_io)
target_include_directories(flatten_step_tests PRIVATE ${PROJECT_SOURCE_DIR}/core/pipeline/src)

# The simulated garage scored against its world file (simulates a 10 s drive once, cached in
# the temp folder).
add_library(mapstation_garage_truth STATIC garage_truth.cpp)
target_link_libraries(mapstation_garage_truth PUBLIC mapstation_simulation mapstation_session mapstation_io)
target_compile_options(mapstation_garage_truth PRIVATE ${MAPSTATION_WARNINGS})
mapstation_add_test(mapping_garage_tests SOURCES garage_flatten_test.cpp
  LIBS mapstation_garage_truth mapstation_pipeline mapstation_mapping)

if(MAPSTATION_BUILD_BENCHMARKS)
  add_executable(flatten_garage_bench flatten_garage_bench.cpp)
  target_link_libraries(flatten_garage_bench PRIVATE mapstation_garage_truth mapstation_pipeline mapstation_mapping)
  target_compile_options(flatten_garage_bench PRIVATE ${MAPSTATION_WARNINGS})
endif()
